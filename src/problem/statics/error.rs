//! Why a static solve failed: [`StaticError`], one variant per failure.

use crate::lcp::{Lcp, LcpError};
use crate::linalg::FactorizationError;
use crate::Error;

use super::super::BodyId;
use super::RigidMotion;
use crate::contact::BodyNode;

/// Why a static solve failed; the simulation (or quasi-static driver) is
/// unchanged.
///
/// The LCP a variant keeps ([`StaticError::lcp`]) is the one the solver
/// was given, as it was given (the transformed LCP of the increment, the
/// free rigid-mode amplitudes eliminated): a first solve gives it to the
/// solver cold, so the same solver fails on it again the same way, and
/// another solver can be tried on it (a repeat solve or a
/// [`QuasiStatic`](super::QuasiStatic) increment warm-starts it from the
/// previous solution). Its `Debug` output gives the LCP's dimension, not
/// its entries (write it with [`write_lcp_json`](crate::lcp::write_lcp_json)
/// to look at them).
#[derive(thiserror::Error)]
#[non_exhaustive]
pub enum StaticError {
    /// A body has a rigid-body motion that no support and no contact pair
    /// restrains at all: its equilibrium is not defined. Fix a node, add
    /// contact pairs, or use the dynamics.
    #[error("static solve: body {body} is held by no support and no contact pair against {motion}; fix nodes or add contact pairs")]
    Unsupported {
        /// The body.
        body: usize,
        /// The motion nothing restrains.
        motion: RigidMotion,
    },
    /// The loads on a body have a resultant that no contact forces inside
    /// the friction cones balance (a block on an incline steeper than its
    /// friction angle, a load along a frictionless support): there is no
    /// static solution, the body would move.
    #[error("static solve at t = {time:e}: body {body} is not in equilibrium: an unbalanced force ({:.4e}, {:.4e}) and moment {unbalanced_moment:.4e} (about the body's centroid) remain that no contact forces within the friction cones can balance; it would move: {motion}", unbalanced_force[0], unbalanced_force[1])]
    NotInEquilibrium {
        /// The (pseudo-)time of the loads.
        time: f64,
        /// The body.
        body: usize,
        /// The motion the unbalanced load drives.
        motion: RigidMotion,
        /// The unbalanced force resultant.
        unbalanced_force: [f64; 2],
        /// The unbalanced moment about the body's centroid.
        unbalanced_moment: f64,
        /// The LCP of the solve (the free rigid-mode amplitudes eliminated).
        lcp: Option<Box<Lcp>>,
    },
    /// A numerical failure, not a property of the model: the LCP was
    /// solved, but the contact forces recovered from its solution leave a
    /// free rigid-body mode of a body out of balance by more than the
    /// solver's own tolerance. The transformed LCP holds that equilibrium
    /// exactly, so the loads can be balanced and round-off has spoiled the
    /// recovery (badly scaled units, slender or stretched elements, an
    /// ill-conditioned choice of the pairs that eliminate the rigid-body
    /// amplitudes). Try the other LCP solver, reach the load in
    /// [`QuasiStatic`](super::QuasiStatic) increments, or rescale the
    /// model; the LCP is kept for replay.
    #[error("static solve at t = {time:e}: numerical failure (round-off, not a motion of the body): the contact forces of the solution leave body {body}'s free rigid-body {motion} out of balance by {residual:.3e} of the load and force terms, above the tolerance {tolerance:.0e}; the loads can be balanced, so try the other LCP solver (Lemke or Pgs), QuasiStatic increments towards the load, or units that bring the stiffness and the lengths nearer 1")]
    NumericalImbalance {
        /// The (pseudo-)time of the loads.
        time: f64,
        /// The body whose mode is out of balance.
        body: usize,
        /// The mode out of balance.
        motion: RigidMotion,
        /// The imbalance, relative to the terms of the mode's load and of
        /// the contact forces on it.
        residual: f64,
        /// The largest relative imbalance accepted.
        tolerance: f64,
        /// The LCP of the solve (the free rigid-mode amplitudes
        /// eliminated).
        lcp: Box<Lcp>,
    },
    /// The solver failed on a problem that has a solution (rigidly the
    /// loads can be balanced), or whose lack of one could not be confirmed
    /// (the distance of the loads to the friction cones could not be
    /// measured), or the LCP could not be formed (an entry of its data that
    /// is not finite: `error` names it).
    #[error("static solve at t = {time:e}: the LCP solver failed: {error}")]
    Lcp {
        /// The (pseudo-)time of the loads.
        time: f64,
        /// The solver's error, or why the LCP could not be formed.
        error: LcpError,
        /// The LCP the solver failed on, to replay; `None` when no LCP
        /// could be formed (nothing was given to the solver).
        lcp: Option<Box<Lcp>>,
    },
    /// The stiffness with the rigid-body modes pinned could not be factored.
    #[error("static solve: {0}")]
    Factorization(FactorizationError),
    /// A pair would enter the static LCP with a value that is not finite
    /// (its gap, its slip under the out-of-balance load, or its compliance):
    /// the pair, its node and the likely cause are named.
    #[error("static solve at t = {time:e}: pair {pair} (body {}, node {}) would enter the LCP with a {quantity} of {value}: {cause}", node.body, node.node)]
    NonFiniteContact {
        /// The (pseudo-)time of the loads.
        time: f64,
        /// The pair.
        pair: usize,
        /// The pair's (slave) node.
        node: BodyNode,
        /// What is not finite: "gap", "slip" or "compliance".
        quantity: &'static str,
        /// The value.
        value: f64,
        /// The likely cause.
        cause: &'static str,
    },
    /// The contact geometry of a static solve with surface contacts did not
    /// converge: after the most solves allowed, the solution still misses
    /// the contact conditions on its own geometry (the rows evaluated at
    /// the solved state) by more than the tolerance. The active set may
    /// cycle (a load at the edge of a contact) or the displacement be too
    /// large for the small-strain rows; reach the load in
    /// [`QuasiStatic`](super::QuasiStatic) increments.
    #[error("static solve at t = {time:e}: the contact geometry did not converge in {iterations} solves: the nodal contact forces on the rows of the solved state differ by {force_residual:.3e} (relative) and the gaps miss by {gap_residual:.3e} of the displacement{}, above the tolerance {tolerance:.0e}; reach the load in QuasiStatic increments, or use SurfaceMethod::Mortar (node-to-segment rows jump between master segments, and a fine mesh can cycle between them)", pair.map_or(String::new(), |j| format!(" (worst at pair {j})")))]
    GeometryNotConverged {
        /// The (pseudo-)time of the loads.
        time: f64,
        /// The solves made.
        iterations: usize,
        /// The relative change of the nodal contact forces.
        force_residual: f64,
        /// The relative gap violation.
        gap_residual: f64,
        /// The pair of the largest gap violation, if any.
        pair: Option<usize>,
        /// The tolerance of both residuals.
        tolerance: f64,
    },
    /// A load is not finite at the time of the solve.
    #[error("static solve at t = {time:e}: the load is {value} at global DOF {dof}")]
    NonFiniteLoad {
        /// The (pseudo-)time.
        time: f64,
        /// The degree of freedom.
        dof: usize,
        /// The value.
        value: f64,
    },
    /// The static solution turns an element inside out:
    /// `det(I + grad u) <= 0` at a quadrature point of its stiffness rule.
    /// Small-strain theory cannot describe such a state (`docs/theory.md`,
    /// "Limits of the small-strain theory"); the usual causes are loads in
    /// the wrong units (pascals for megapascals, newtons for kilonewtons)
    /// or a support missing, so that a soft path carries the whole load.
    /// The simulation is unchanged.
    #[error(
        "static solve at t = {time:e}: the solution turns element {element} ({kind}, centroid ({:.4e}, {:.4e})) of body {body} inside out: det(I + grad u) = {determinant:.4e} at its quadrature point {point}{}; the small-strain theory means nothing there. Likely causes: loads or a modulus in the wrong units (Pa for MPa, N for kN) or a missing support",
        centroid[0], centroid[1], crate::assembly::inverted_others(*inverted_elements)
    )]
    InvertedElement {
        /// The (pseudo-)time of the loads.
        time: f64,
        /// The body.
        body: usize,
        /// The element of the body with the smallest determinant.
        element: usize,
        /// Its kind.
        kind: crate::element::ElementKind,
        /// The quadrature point (of
        /// [`ElementKind::quadrature`](crate::element::ElementKind::quadrature))
        /// where the determinant is smallest.
        point: usize,
        /// `det(I + grad u)` there (not positive, or NaN).
        determinant: f64,
        /// The element's centroid in the reference configuration.
        centroid: [f64; 2],
        /// How many elements the solution inverts, this one included.
        inverted_elements: usize,
    },
    /// A pseudo-time that is not finite or goes back.
    #[error("quasi-static step_to({time}): the time must be finite and not before the current time {current}")]
    InvalidTime {
        /// The time asked for.
        time: f64,
        /// The driver's current time.
        current: f64,
    },
}

impl StaticError {
    /// The LCP of the failed solve as the solver was given it, when one
    /// was formed (to write with [`write_lcp_json`](crate::lcp::write_lcp_json)
    /// and replay: the same solver fails on it the same way).
    pub fn lcp(&self) -> Option<&Lcp> {
        match self {
            StaticError::NotInEquilibrium { lcp, .. } | StaticError::Lcp { lcp, .. } => {
                lcp.as_deref()
            }
            StaticError::NumericalImbalance { lcp, .. } => Some(lcp),
            _ => None,
        }
    }

    /// The body the error is about, if any.
    pub fn body(&self) -> Option<BodyId> {
        match self {
            StaticError::Unsupported { body, .. }
            | StaticError::NotInEquilibrium { body, .. }
            | StaticError::NumericalImbalance { body, .. }
            | StaticError::InvertedElement { body, .. } => Some(BodyId::new(*body)),
            _ => None,
        }
    }

    /// The rigid motion the error is about, if any.
    pub fn motion(&self) -> Option<&RigidMotion> {
        match self {
            StaticError::Unsupported { motion, .. }
            | StaticError::NotInEquilibrium { motion, .. }
            | StaticError::NumericalImbalance { motion, .. } => Some(motion),
            _ => None,
        }
    }
}

/// A kept LCP in a `Debug` output: its dimension, not its `n x n` entries.
struct KeptLcp<'a>(Option<&'a Lcp>);

impl std::fmt::Debug for KeptLcp<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(lcp) => write!(f, "Some(Lcp {{ dimension: {} }})", lcp.dim()),
            None => f.write_str("None"),
        }
    }
}

impl std::fmt::Debug for StaticError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StaticError::Unsupported { body, motion } => f
                .debug_struct("Unsupported")
                .field("body", body)
                .field("motion", motion)
                .finish(),
            StaticError::NotInEquilibrium {
                time,
                body,
                motion,
                unbalanced_force,
                unbalanced_moment,
                lcp,
            } => f
                .debug_struct("NotInEquilibrium")
                .field("time", time)
                .field("body", body)
                .field("motion", motion)
                .field("unbalanced_force", unbalanced_force)
                .field("unbalanced_moment", unbalanced_moment)
                .field("lcp", &KeptLcp(lcp.as_deref()))
                .finish(),
            StaticError::NumericalImbalance {
                time,
                body,
                motion,
                residual,
                tolerance,
                lcp,
            } => f
                .debug_struct("NumericalImbalance")
                .field("time", time)
                .field("body", body)
                .field("motion", motion)
                .field("residual", residual)
                .field("tolerance", tolerance)
                .field("lcp", &KeptLcp(Some(lcp)))
                .finish(),
            StaticError::Lcp { time, error, lcp } => f
                .debug_struct("Lcp")
                .field("time", time)
                .field("error", error)
                .field("lcp", &KeptLcp(lcp.as_deref()))
                .finish(),
            StaticError::Factorization(error) => {
                f.debug_tuple("Factorization").field(error).finish()
            }
            StaticError::NonFiniteContact {
                time,
                pair,
                node,
                quantity,
                value,
                cause,
            } => f
                .debug_struct("NonFiniteContact")
                .field("time", time)
                .field("pair", pair)
                .field("node", node)
                .field("quantity", quantity)
                .field("value", value)
                .field("cause", cause)
                .finish(),
            StaticError::GeometryNotConverged {
                time,
                iterations,
                force_residual,
                gap_residual,
                pair,
                tolerance,
            } => f
                .debug_struct("GeometryNotConverged")
                .field("time", time)
                .field("iterations", iterations)
                .field("force_residual", force_residual)
                .field("gap_residual", gap_residual)
                .field("pair", pair)
                .field("tolerance", tolerance)
                .finish(),
            StaticError::InvertedElement {
                time,
                body,
                element,
                kind,
                point,
                determinant,
                centroid,
                inverted_elements,
            } => f
                .debug_struct("InvertedElement")
                .field("time", time)
                .field("body", body)
                .field("element", element)
                .field("kind", kind)
                .field("point", point)
                .field("determinant", determinant)
                .field("centroid", centroid)
                .field("inverted_elements", inverted_elements)
                .finish(),
            StaticError::NonFiniteLoad { time, dof, value } => f
                .debug_struct("NonFiniteLoad")
                .field("time", time)
                .field("dof", dof)
                .field("value", value)
                .finish(),
            StaticError::InvalidTime { time, current } => f
                .debug_struct("InvalidTime")
                .field("time", time)
                .field("current", current)
                .finish(),
        }
    }
}

impl From<StaticError> for Error {
    fn from(error: StaticError) -> Error {
        Error::Static(Box::new(error))
    }
}
