//! Contact pairs and their geometry: normals, tangents, the rows of `Dn`
//! and `Dt`, and the initial gaps `gap0` (eqs. 23-27).
//!
//! A pair `j` couples a node `a1` of a body with either a rigid
//! [`Obstacle`] or a node `a2` of another body. Its normal `n_j` is the
//! outward normal of the second member (the obstacle, or body 2 at `a2`)
//! and its tangent is `t_j = (n_y, -n_x)`, `n_j` turned by -90 degrees.
//! Over a step, with `u` the displacement at the end of the step and `u1`
//! at its start,
//!
//! ```text
//! gap_j  = n_j . (u(a1) - u(a2)) - n_j . (u1(a1) - u1(a2)) + gap0_j      (eq. 23)
//! slip_j = t_j . (u(a1) - u(a2)) - t_j . (u1(a1) - u1(a2))               (eq. 24)
//! ```
//!
//! so row `j` of `Dn` holds `+n_j` on the degrees of freedom of `a1` and
//! `-n_j` on those of `a2` (and likewise `Dt` with `t_j`); a rigid obstacle
//! contributes no degrees of freedom. The contact force on the structure is
//! `Dn^T Pn + Dt^T Pt`: a compressive `Pn_j >= 0` pushes `a1` along `+n_j`.
//!
//! A surface contact ([`Surface`], [`SurfaceMethod`]) makes one pair per
//! node of its slave chain, whose counterpart is the closest point of the
//! master chain found again at every step: row `j` then holds `+n` on the
//! slave node and `-(1 - xi) n`, `-xi n` on the two nodes of the master
//! segment, with the segment's outward normal `n` (see the `segment`
//! module's docs and `docs/theory.md`, "Node-to-segment rows", for the
//! search radius, the chain ends and the corners). On a quadratic mesh
//! (T6, Q8, Q9) the segments are the curved three-node element edges, the
//! chains include their middle nodes (each a slave node with its pair), and
//! a row holds `-N_k(xi) n` on the three nodes of the curved master
//! segment. With
//! [`SurfaceMethod::Mortar`] row `j` holds `+n_j` on slave node `j` and
//! `-b_jl n_j` on the master nodes under its support, from the mortar
//! integrals (`docs/theory.md`, section 8), and `gap0` is the weighted gap.
//! A slave node with no master point (or no mortar row) is inactive
//! ([`ContactSet::is_active`]): no row, a gap of `+inf`, never in the LCP.
//! Rows are stored in place, six entries reserved per pair (a mortar pair:
//! room for the master nodes its support can reach, sized from the
//! chains), so updates allocate nothing.
//!
//! [`ContactSet::update`] evaluates all of this on the current
//! configuration `X + U1` at the start of each step (eqs. 25-26) and says
//! whether any row changed since the previous step: against a flat wall, or
//! between matched nodes with a given normal, the rows never change, and
//! the integrator keeps every operator it derived from them.
//!
//! # The frictional contact LCP ([`FrictionalContactLcp`])
//!
//! With the contact matrix `Q` (blocks `Qnn`, `Qnt`, `Qtt`), the right-hand
//! sides `Rn`, `Rt` (eqs. 52-54) and friction coefficients `mu_j`, the LCP
//! of eq. 61 has the unknowns `z = (Pn, Tp, Sm)` and `w = (gap3, Sp, Tm)`.
//! [`FrictionalContactLcp`] stores it as an [`Lcp`](crate::lcp::Lcp) in
//! *block order*, the three unknowns of a pair together, so that every
//! [`LcpSolver`](crate::lcp::LcpSolver) (and block PGS with blocks of 3)
//! accepts it. A solution maps back to `Pn`, `Pt = 2 Tp - mu Pn`, `gap3`,
//! `slip3 = Sp - Sm` and the pair status (open, stick, slip), see
//! [`ContactSolution`].

mod contact_set;
mod error;
mod friction;
mod frictional_lcp;
mod mortar;
mod obstacle;
mod search;
mod segment;
mod surface;
mod surface_geometry;
mod vector;

pub use error::ContactError;

pub use friction::Friction;

pub use obstacle::{Obstacle, Projection};

pub use frictional_lcp::{ContactSolution, FrictionalContactLcp, PairStatus};

pub use contact_set::{ContactSet, MasterShares};
pub use segment::{MasterPoint, END_TOLERANCE};
pub(crate) use segment::{Segment, SegmentKind};
pub use surface::{Surface, SurfaceMethod};
pub(crate) use surface_geometry::SurfacePairing;

pub(crate) use vector::unit as unit_normal;

/// A body of a problem, named by its index in the order the bodies were
/// added (the first body is 0).
///
/// The problem builder's `add_body` returns it, so that contact pairs and
/// per-body queries name the body they mean (`plate`, `rod_2`) rather
/// than a bare number; every method that takes a body takes
/// `impl Into<BodyId>`, so a plain `usize` index works as well.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct BodyId(usize);

impl BodyId {
    /// The body with index `index`.
    pub const fn new(index: usize) -> BodyId {
        BodyId(index)
    }

    /// The body's index, in the order the bodies were added.
    pub const fn index(self) -> usize {
        self.0
    }
}

impl From<usize> for BodyId {
    fn from(index: usize) -> BodyId {
        BodyId(index)
    }
}

impl From<BodyId> for usize {
    fn from(body: BodyId) -> usize {
        body.0
    }
}

impl std::fmt::Display for BodyId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// A node of a body: the body's index (in the order bodies were added) and
/// the node's index in the body's own mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BodyNode {
    /// Body index.
    pub body: usize,
    /// Body-local node index.
    pub node: usize,
}

/// What the first node of a pair can touch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Counterpart {
    /// A rigid obstacle, by its index in the problem's list of obstacles.
    Obstacle(usize),
    /// A node of another body, with the outward unit normal of that body at
    /// the node (kept fixed: the small-displacement assumption of the
    /// paper's Example 1).
    Node {
        /// The node of body 2.
        node: BodyNode,
        /// Outward unit normal of body 2 at the node.
        normal: [f64; 2],
    },
    /// The master chain of a surface contact: the pair's node is a slave
    /// node, its counterpart the closest point of the master chain in the
    /// current configuration ([`ContactSet::master_point`]).
    Surface {
        /// The surface contact, by its index in the order declared
        /// ([`ContactSet::surface_count`]).
        surface: usize,
    },
}

/// A contact pair: a node and its counterpart, with a friction coefficient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPair {
    /// The node `a1`.
    pub node: BodyNode,
    /// The obstacle or node `a2`.
    pub counterpart: Counterpart,
    /// Coulomb friction between them.
    pub friction: Friction,
}

/// Where a node is and which degrees of freedom move it: what the contact
/// geometry needs to know about a node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeDofs {
    /// Reference (undeformed) coordinates.
    pub reference: [f64; 2],
    /// Global degree-of-freedom numbers (x, y) in the all-DOF numbering.
    pub global: [usize; 2],
    /// Free degree-of-freedom numbers (x, y); `None` where prescribed.
    pub free: [Option<usize>; 2],
}

/// One row of `Dn` or `Dt`: its non-zero entries (two per node of the
/// pair: the node and the obstacle (two entries), two nodes (four), a
/// slave node and a master segment (six), a mortar row's slave node and
/// master nodes (two per node)). Entries are indexed by position
/// in [`ContactSet::contact_dofs`], the list of free degrees of freedom
/// that any pair touches. A row borrows the contact set's storage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactRow<'a> {
    entries: &'a [(usize, f64)],
}

impl<'a> ContactRow<'a> {
    /// The non-zero entries: (index into the contact DOFs, coefficient).
    pub fn entries(&self) -> &'a [(usize, f64)] {
        self.entries
    }

    /// The row times a vector indexed like the contact DOFs.
    pub fn dot(&self, contact_values: &[f64]) -> f64 {
        self.entries
            .iter()
            .map(|&(k, c)| c * contact_values[k])
            .sum()
    }

    /// `y += alpha * row^T` for `y` indexed like the contact DOFs.
    pub fn add_transpose_to(&self, alpha: f64, y: &mut [f64]) {
        for &(k, c) in self.entries {
            y[k] += alpha * c;
        }
    }
}

#[cfg(test)]
pub(crate) mod tests;
