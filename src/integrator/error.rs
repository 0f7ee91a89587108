//! The integrator's two errors: [`IntegratorError`] when it cannot be set
//! up, [`StepError`] when a step fails.

use crate::lcp::{Lcp, LcpError};
use crate::linalg::FactorizationError;

/// Why an integrator could not be set up: invalid parameters, time step or
/// initial state, or a matrix that could not be factored.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntegratorError {
    /// `beta` or `gamma` outside the unconditionally stable range
    /// `2 beta >= gamma >= 1/2`, or not finite.
    #[error("integrator parameters beta = {beta}, gamma = {gamma} are outside the stable range 2 beta >= gamma >= 1/2")]
    UnstableParameters {
        /// The `beta` given.
        beta: f64,
        /// The `gamma` given.
        gamma: f64,
    },
    /// The time step is not a finite positive number.
    #[error("time step must be finite and positive, got {0}")]
    InvalidTimeStep(f64),
    /// An initial displacement or velocity whose length is not the number
    /// of free degrees of freedom.
    #[error(
        "the initial {what} has {found} values, the system has {expected} free degrees of freedom"
    )]
    StateLength {
        /// Which vector.
        what: &'static str,
        /// Its length.
        found: usize,
        /// The number of free degrees of freedom.
        expected: usize,
    },
    /// `M*` or `M` could not be factored (or the contact operators could
    /// not be prepared). [`crate::Error`] reports it as
    /// [`crate::Error::Factorization`].
    #[error(transparent)]
    Factorization(#[from] FactorizationError),
}

/// A time step that failed: which step and when, and what went wrong. The
/// integrator's state (and a [`Simulation`](crate::problem::Simulation)'s)
/// is the one before the step.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StepError {
    /// The LCP could not be solved; the problem is attached so it can be
    /// written with [`crate::lcp::write_lcp_json`] and replayed.
    #[error("step {step} (from t = {time:.6e}) failed: {source}")]
    Lcp {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// The solver's error.
        source: LcpError,
        /// The LCP that failed.
        lcp: Box<Lcp>,
    },
    /// The LCP could not even be formed: its data are not finite (the
    /// simulation has blown up, or a load returned a non-finite value).
    #[error(
        "step {step} (from t = {time:.6e}) failed: the contact LCP could not be formed: {source}"
    )]
    InvalidLcp {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// The reason.
        source: LcpError,
    },
    /// The impulse system of eqs. 65-67 is singular.
    #[error("step {step} (from t = {time:.6e}) failed: the impulse system (eqs. 65-67) is singular for the {pairs} pairs in contact")]
    SingularImpulseSystem {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// Number of pairs in contact.
        pairs: usize,
    },
}

impl StepError {
    /// The number of the step that failed (1 for the first step).
    pub fn step(&self) -> usize {
        match self {
            StepError::Lcp { step, .. }
            | StepError::InvalidLcp { step, .. }
            | StepError::SingularImpulseSystem { step, .. } => *step,
        }
    }

    /// The time at the start of the failed step.
    pub fn time(&self) -> f64 {
        match self {
            StepError::Lcp { time, .. }
            | StepError::InvalidLcp { time, .. }
            | StepError::SingularImpulseSystem { time, .. } => *time,
        }
    }

    /// The LCP that could not be solved, if that is what failed.
    pub fn lcp(&self) -> Option<&Lcp> {
        match self {
            StepError::Lcp { lcp, .. } => Some(lcp),
            _ => None,
        }
    }
}

/// What went wrong in a part of a step, before the step says which step
/// it was ([`Failure::at`]).
#[derive(Debug)]
pub(super) enum Failure {
    Lcp { source: LcpError, lcp: Box<Lcp> },
    InvalidLcp { source: LcpError },
    SingularImpulseSystem { pairs: usize },
}

impl Failure {
    /// The failure of step number `step`, which started at `time`.
    pub(super) fn at(self, step: usize, time: f64) -> StepError {
        match self {
            Failure::Lcp { source, lcp } => StepError::Lcp {
                step,
                time,
                source,
                lcp,
            },
            Failure::InvalidLcp { source } => StepError::InvalidLcp { step, time, source },
            Failure::SingularImpulseSystem { pairs } => {
                StepError::SingularImpulseSystem { step, time, pairs }
            }
        }
    }
}
