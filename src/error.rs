//! The crate's error type.
//!
//! Every module that can fail on user input has its own error enum, so a
//! caller who works with one module alone sees only the failures that
//! module can produce. [`Error`] gathers them for the high-level API.

use thiserror::Error as ThisError;

/// Any failure a user of the crate can act on.
#[derive(Debug, ThisError)]
#[non_exhaustive]
pub enum Error {
    /// An invalid mesh: see [`crate::mesh::MeshError`].
    #[error(transparent)]
    Mesh(#[from] crate::mesh::MeshError),
    /// An invalid material: see [`crate::material::MaterialError`].
    #[error(transparent)]
    Material(#[from] crate::material::MaterialError),
    /// A failure while assembling matrices or loads: see [`crate::assembly::AssemblyError`].
    #[error(transparent)]
    Assembly(#[from] crate::assembly::AssemblyError),
    /// A complementarity problem that is invalid or could not be solved.
    #[error(transparent)]
    Lcp(#[from] crate::lcp::LcpError),
    /// An invalid contact pair or obstacle.
    #[error(transparent)]
    Contact(#[from] crate::contact::ContactError),
    /// Invalid integrator parameters, time step or initial state (a
    /// factorization failure of the integrator is reported as
    /// [`Error::Factorization`]).
    #[error(transparent)]
    Integrator(crate::integrator::IntegratorError),
    /// A matrix that could not be factored.
    #[error(transparent)]
    Factorization(#[from] crate::linalg::FactorizationError),
    /// An invalid problem description.
    #[error(transparent)]
    Problem(#[from] crate::problem::ProblemError),
    /// A request to a running simulation that cannot be carried out: see
    /// [`crate::problem::SimulationError`].
    #[error(transparent)]
    Simulation(#[from] crate::problem::SimulationError),
    /// Writing results failed.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    /// A static or quasi-static solve that failed: see
    /// [`crate::problem::StaticError`]; the simulation is unchanged.
    #[error(transparent)]
    Static(Box<crate::problem::StaticError>),
    /// A time step that failed; the simulation is still at its last good state.
    #[error(transparent)]
    Step(Box<crate::integrator::StepError>),
    /// An exact reference solution that cannot be set up: see
    /// [`crate::reference::ReferenceError`].
    #[error(transparent)]
    Reference(#[from] crate::reference::ReferenceError),
}

impl From<crate::integrator::IntegratorError> for Error {
    fn from(error: crate::integrator::IntegratorError) -> Self {
        match error {
            crate::integrator::IntegratorError::Factorization(e) => Error::Factorization(e),
            e => Error::Integrator(e),
        }
    }
}

impl From<crate::integrator::StepError> for Error {
    fn from(error: crate::integrator::StepError) -> Self {
        Error::Step(Box::new(error))
    }
}
