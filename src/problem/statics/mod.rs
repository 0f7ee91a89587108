//! Static and quasi-static frictional contact, and dynamics that start from
//! static equilibrium (`docs/theory.md`, "Static contact").
//!
//! The static problem `K U = F + Dn^T Pn + Dt^T Pt` with the unilateral
//! and Coulomb conditions is solved in increments from a known state `U0`:
//! `U = U0 + dU`, the gaps `gap0 + Dn dU` and the slips of the increment
//! `Dt dU` enter the frictional LCP of eq. 61 with `Q = D K^+ D^T` in place
//! of `D M*^-1 D^T` (Klarbring's form). Bodies that only contact holds
//! (`K` singular) keep their rigid-body modes as free unknowns, eliminated
//! from the LCP by one principal pivot, so that equilibrium comes out
//! exactly, or is reported as
//! [`StaticError::NotInEquilibrium`] naming the body, the motion and the
//! unbalanced load (physics; a solution that round-off leaves out of
//! balance is [`StaticError::NumericalImbalance`] instead). A free motion
//! that the loaded pairs do not restrain and the loads do not drive (a
//! frictionless cylinder's rotation about its centre) is indeterminate:
//! it gets zero amplitude and is reported in
//! [`StaticSolution::indeterminate_modes`].
//!
//! Only the pairs that can touch their counterpart enter the LCP (a
//! surface pair's slave node with no master point never does). With
//! surface contacts the geometry is converged: the rows are evaluated
//! again at the solved state (a new contact search) and the increment
//! solved again on them, on the same factor of the stiffness, until the
//! solution satisfies the contact conditions on its own geometry
//! ([`GEOMETRY_TOLERANCE`], at most [`GEOMETRY_ITERATION_LIMIT`] solves;
//! [`StaticSolution::geometry_iterations`]).
//!
//! - [`Simulation::solve_static`]: the static solution under the loads at
//!   the simulation's current time, and the simulation moved to it.
//! - [`QuasiStatic`]: load stepping through pseudo-times, friction history
//!   dependent.
//! - [`DynamicContactProblemBuilder::start_from_equilibrium`](super::DynamicContactProblemBuilder::start_from_equilibrium):
//!   the dynamics started from the static state under the loads at `t = 0`.

mod balance;
mod driver;
mod error;
mod geometry;
mod indeterminate;
mod reduced_lcp;
mod reduction;
mod rigid_modes;
mod solution;
mod solver;

pub use driver::QuasiStatic;
pub use error::StaticError;
pub use geometry::{GEOMETRY_ITERATION_LIMIT, GEOMETRY_TOLERANCE};
pub(crate) use rigid_modes::free_rigid_modes;
pub use rigid_modes::{RigidMode, RigidMotion};
pub use solution::{IndeterminateMode, StaticSolution};
pub(crate) use solver::StaticSolver;
