//! The convergence of the contact geometry of a static solve
//! (`docs/theory.md`, "The contact geometry of a static solve").
//!
//! A static increment is solved on the rows of its starting state `u0`.
//! With surface contacts those rows depend on the configuration (normals,
//! closest points, mortar integrals), so the solution `u1` is checked
//! against the contact conditions on the geometry of `u1` itself: the rows
//! are evaluated there (a new search, which also finds the slave nodes the
//! solution brought within reach), and
//!
//! - the contact forces `D(u1)^T P` on the nodes must equal the forces
//!   `D(u0)^T P` the solution balanced, to [`GEOMETRY_TOLERANCE`] of the
//!   largest nodal contact force;
//! - the gaps `g(u1)` must vanish at the loaded pairs and not be negative
//!   at the others (in reach), to [`GEOMETRY_TOLERANCE`] of the largest
//!   displacement (of the increment or of the state) on the contact
//!   nodes.
//!
//! Otherwise the increment is solved again from `u0` with the geometry
//! linearised at `u1` (gaps `g(u1) + Dn(u1) (dU - dU1)`, slips still
//! measured from `u0`), the same factor of `K`, and so on, at most
//! [`GEOMETRY_ITERATION_LIMIT`] solves.

use crate::contact::{ContactSet, PairStatus};

use super::solver::Increment;

/// The largest relative residual of the contact conditions on the solved
/// state's own geometry that a static solution may keep (see the module
/// docs).
pub const GEOMETRY_TOLERANCE: f64 = 1e-6;

/// The largest number of solves of one static increment while its contact
/// geometry converges (the first on the rows of its starting state
/// included).
pub const GEOMETRY_ITERATION_LIMIT: usize = 50;

/// The cause of a non-finite gap in the static LCP.
pub(super) const CAUSE_GAP: &str = "its gap at the start of the solve is not finite (a slave \
    node with no master point is never in the static LCP, so the coordinates of the surface or \
    of the displacement are not finite)";

/// The cause of a non-finite displacement in the static LCP.
pub(super) const CAUSE_LOAD: &str = "the displacement under the out-of-balance load is not \
    finite at its nodes (check the loads and the prescribed displacements)";

/// The cause of a non-finite compliance in the static LCP.
pub(super) const CAUSE_STIFFNESS: &str = "the stiffness's compliance at its nodes is not \
    finite (check the material and the element shapes)";

/// How far a static solution is from the contact conditions on its own
/// geometry (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct GeometryResidual {
    /// `max |D(u1)^T P - D(u0)^T P| / max |D(u0)^T P|` over the contact
    /// DOFs.
    pub(crate) force: f64,
    /// The largest violation of the gaps at `u1`, over the largest
    /// displacement of the increment or of the state on the contact DOFs.
    pub(crate) gap: f64,
    /// The pair of the largest gap violation, if any.
    pub(crate) pair: Option<usize>,
}

impl GeometryResidual {
    /// Whether both parts are within [`GEOMETRY_TOLERANCE`].
    pub(crate) fn converged(&self) -> bool {
        self.force <= GEOMETRY_TOLERANCE && self.gap <= GEOMETRY_TOLERANCE
    }
}

/// The residual of `increment` (solved with the nodal contact forces
/// `forces` on the contact DOFs `contact_dofs`) on the rows of `contact`,
/// updated at the increment's state; `scratch` has the contact DOFs'
/// length.
pub(super) fn residual(
    contact: &ContactSet,
    contact_dofs: &[usize],
    forces: &[f64],
    increment: &Increment,
    scratch: &mut [f64],
) -> GeometryResidual {
    let out = &increment.contact;
    scratch.iter_mut().for_each(|f| *f = 0.0);
    for j in 0..contact.len() {
        let (pn, pt) = (out.normal_force[j], out.tangential_force[j]);
        if pn != 0.0 || pt != 0.0 {
            contact.normal_row(j).add_transpose_to(pn, scratch);
            contact.tangent_row(j).add_transpose_to(pt, scratch);
        }
    }
    let largest = forces.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    let change = forces
        .iter()
        .zip(scratch.iter())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let force = if largest > 0.0 { change / largest } else { 0.0 };
    let length = contact_dofs.iter().fold(0.0f64, |m, &d| {
        m.max(increment.displacement[d].abs())
            .max(increment.state[d].abs())
    });
    let mut gap = 0.0;
    let mut pair = None;
    if length > 0.0 {
        for j in (0..contact.len()).filter(|&j| contact.is_active(j)) {
            let g = contact.gap0()[j];
            let loaded = out.status.get(j).is_some_and(|s| *s != PairStatus::Open);
            let violation = if loaded { g.abs() } else { (-g).max(0.0) } / length;
            if violation > gap {
                gap = violation;
                pair = Some(j);
            }
        }
    }
    GeometryResidual { force, gap, pair }
}
