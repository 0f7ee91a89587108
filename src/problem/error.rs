//! [`ProblemError`]: a problem description that
//! [`DynamicContactProblemBuilder::build`](super::DynamicContactProblemBuilder::build)
//! refuses.

use super::penetration::{self, Penetration};
use crate::contact::ContactError;
use crate::mesh::MeshError;

/// A problem definition that is not valid, found by
/// [`DynamicContactProblemBuilder::build`](super::DynamicContactProblemBuilder::build).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ProblemError {
    /// No body was added.
    #[error("the problem has no body")]
    NoBodies,
    /// [`start_from_equilibrium`](super::DynamicContactProblemBuilder::start_from_equilibrium)
    /// without a time step: it starts the dynamics from the static
    /// solution, and dynamics need a time step (a problem without one is
    /// for static solves only).
    #[error("start_from_equilibrium() starts the dynamics, which need a time step: add with_time_step(dt), or, for the static solution alone, build without start_from_equilibrium() and call solve_static()")]
    MissingTimeStep,
    /// A nodal field (initial displacement or velocity) has the wrong length.
    #[error("body {body}: the {field} has {found} values, expected {expected} (two per node)")]
    FieldLength {
        /// The body.
        body: usize,
        /// Which field.
        field: &'static str,
        /// Values given.
        found: usize,
        /// Values needed.
        expected: usize,
    },
    /// A nodal field (initial displacement or velocity) or a prescribed
    /// displacement of a body contains a value that is not finite.
    #[error("body {body}: the {field} contains a value that is not finite")]
    NonFinite {
        /// The body.
        body: usize,
        /// Which field.
        field: &'static str,
    },
    /// A gravity acceleration that is not finite: of one body
    /// ([`Body::with_gravity`](super::Body::with_gravity), `body` is `Some`) or of every body that has
    /// none of its own ([`DynamicContactProblemBuilder::with_gravity`](super::DynamicContactProblemBuilder::with_gravity),
    /// `body` is `None`).
    #[error("{}the gravity [{}, {}] is not finite", match body { Some(b) => format!("body {b}: "), None => String::new() }, acceleration[0], acceleration[1])]
    InvalidGravity {
        /// The body whose gravity it is, or `None` for the builder's.
        body: Option<usize>,
        /// The acceleration given.
        acceleration: [f64; 2],
    },
    /// A prescribed displacement names a node that does not exist, or a
    /// component other than 0 (x) or 1 (y).
    #[error("body {body}: cannot prescribe component {component} of node {node}")]
    InvalidPrescription {
        /// The body.
        body: usize,
        /// The node.
        node: usize,
        /// The component.
        component: usize,
    },
    /// A [`Load`](super::Load) of a body that cannot be applied: `load` counts the
    /// body's [`Body::with_load`](super::Body::with_load) calls from 0; `message` says what is
    /// wrong (an unknown set name lists the names the mesh has).
    #[error("body {body}, load {load}: {message}")]
    InvalidLoad {
        /// The body.
        body: usize,
        /// Which of its loads, counted from 0.
        load: usize,
        /// What is wrong.
        message: String,
    },
    /// A [`Motion`](super::Motion) of a body that cannot be applied: `motion` counts the
    /// body's [`Body::with_prescribed_motion`](super::Body::with_prescribed_motion) calls from 0.
    #[error("body {body}, prescribed motion {motion}: {message}")]
    InvalidMotion {
        /// The body.
        body: usize,
        /// Which of its motions, counted from 0.
        motion: usize,
        /// What is wrong.
        message: String,
    },
    /// A degree of freedom prescribed twice (by two motions, or by a
    /// motion and a fixed or prescribed displacement).
    #[error(
        "body {body}: component {component} of node {node} is prescribed twice \
         (by a motion and another motion or prescribed displacement); keep one"
    )]
    ConflictingPrescription {
        /// The body.
        body: usize,
        /// The node.
        node: usize,
        /// The component (0 = x, 1 = y).
        component: usize,
    },
    /// Node-to-node pairing found no coincident nodes.
    #[error("bodies {first} and {second} have no coincident boundary nodes")]
    NoCoincidentNodes {
        /// First body.
        first: usize,
        /// Second body.
        second: usize,
    },
    /// A contact request that is invalid: its bare friction coefficient
    /// (found by [`Friction::coulomb`](crate::contact::Friction::coulomb)), its obstacle, bodies, normal or
    /// nodes, or a pair it makes (the error then names the pair, numbered
    /// over all requests, and its node). `request` counts the builder's
    /// calls of `rigid_obstacle`, `node_to_node`, `coincident_nodes` and `surface_contact`
    /// from 0, in the order they were made; `method` names the call.
    #[error("contact request {request} ({method}): {error}")]
    InvalidContactRequest {
        /// Which request, counted from 0.
        request: usize,
        /// The builder method that made it.
        method: &'static str,
        /// What is wrong.
        error: ContactError,
    },
    /// Contact pairs that start inside their counterpart deeper than
    /// round-off: a gap at `t = 0` below `-max(1e-9 h, min(1e-8 X, 1e-6 h))`,
    /// `h` the smaller element size of the pair's bodies and `X` the
    /// largest magnitude of their coordinates (shallower gaps are the
    /// round-off of the arithmetic, or of coordinates placed touching by a
    /// mesh generator; `docs/theory.md`, section 2). Refused unless
    /// [`DynamicContactProblemBuilder::allow_initial_penetration`](super::DynamicContactProblemBuilder::allow_initial_penetration) is called.
    #[error("{}", penetration::penetration_message(pairs))]
    InitialPenetration {
        /// Every penetrating pair, in pair order.
        pairs: Vec<Penetration>,
    },
    /// [`DynamicContactProblemBuilder::adjust_initial_penetration`](super::DynamicContactProblemBuilder::adjust_initial_penetration) would
    /// move a node onto its counterpart so far that an element of its body
    /// inverts or collapses (the penetration is deeper than the element is
    /// thick there).
    #[error(
        "adjusting the initial penetration of body {body}: moving node {node} (pair {pair}) \
         by {depth:.3e} onto its counterpart makes the mesh invalid ({error}); the node is \
         deeper inside than its element is thick: move the body out before building, or \
         use a finer mesh near the contact"
    )]
    AdjustmentInvalidatesMesh {
        /// The body whose mesh the move invalidates.
        body: usize,
        /// The moved node of the offending element (the deepest, if
        /// several of its nodes moved).
        node: usize,
        /// The pair that asked for the move.
        pair: usize,
        /// How far the node would move (its penetration depth).
        depth: f64,
        /// What the mesh check found.
        error: MeshError,
    },
}
