//! Errors from element computations, loads, the DOF map and global assembly.

/// A failure while computing element matrices or loads, numbering degrees of
/// freedom, or assembling the global matrices.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum AssemblyError {
    /// The element's Jacobian determinant is not positive (relative to its
    /// size, see [`crate::element::JACOBIAN_TOLERANCE`]) at one of the 2x2
    /// Gauss points: the corners are clockwise, collapsed or too distorted.
    #[error("invalid element: Jacobian determinant {jacobian} at a Gauss point")]
    InvalidElement {
        /// The smallest Gauss-point Jacobian determinant.
        jacobian: f64,
    },
    /// The element has a valid shape but its matrices cannot be computed
    /// in `f64`: too small, or too far from the origin for its size (see
    /// [`crate::mesh::MeshError::UnevaluableElement`]).
    #[error(
        "element of longest edge {size:e} with its first corner at ({x:e}, {y:e}) cannot be \
         computed: {reason}",
        x = position[0],
        y = position[1]
    )]
    UnevaluableElement {
        /// Its longest edge.
        size: f64,
        /// Its first corner.
        position: [f64; 2],
        /// Why it cannot be computed, and what is likely meant.
        reason: &'static str,
    },
    /// With [`MassMatrix::Redistributed`](super::MassMatrix::Redistributed),
    /// all four nodes of an element are contact nodes, so no node of it can
    /// carry its mass: refine the mesh next to the contact surface (or
    /// choose fewer contact nodes).
    #[error("element {element} of body {body} has all four nodes in contact pairs: the redistributed mass has no node to carry its mass (refine the mesh next to the contact surface)")]
    MasslessElement {
        /// The body (`usize::MAX` from a single-element function).
        body: usize,
        /// The element within the body's mesh.
        element: usize,
    },
    /// The redistributed mass is defined for bilinear quadrilaterals only.
    #[error("element {element} of body {body} is a {kind} element: the redistributed mass is defined for bilinear quadrilaterals (Q4) only; use the lumped or the consistent mass")]
    RedistributedNeedsQuadrilaterals {
        /// The body.
        body: usize,
        /// The element.
        element: usize,
        /// Its kind.
        kind: crate::element::ElementKind,
    },
    /// [`MassMatrix::Redistributed`](super::MassMatrix::Redistributed)
    /// asked of [`SystemMatrices::assemble`](super::SystemMatrices::assemble),
    /// which does not know the contact nodes.
    #[error("the redistributed mass needs the contact nodes: use SystemMatrices::assemble_redistributed")]
    RedistributedNeedsContactNodes,
    /// An element of a body in global assembly has an invalid geometry.
    /// Meshes are validated when built, so this does not happen with a
    /// [`crate::mesh::Mesh`] from this crate.
    #[error("element {element} of body {body} is invalid: Jacobian determinant {jacobian}")]
    InvalidMeshElement {
        /// The body.
        body: usize,
        /// The element within the body's mesh.
        element: usize,
        /// The smallest Gauss-point Jacobian determinant.
        jacobian: f64,
    },
    /// An input number (named by `what`) is NaN or infinite.
    #[error("{what} must be finite")]
    NonFinite {
        /// What was not finite.
        what: &'static str,
    },
    /// A body number that does not exist.
    #[error("unknown body {body}: there are {body_count} bodies")]
    UnknownBody {
        /// The offending body number.
        body: usize,
        /// The number of bodies.
        body_count: usize,
    },
    /// A node number that does not exist in its body (`body` is 0 for
    /// functions that take a single mesh).
    #[error("unknown node {node} of body {body}: it has {node_count} nodes")]
    UnknownNode {
        /// The body.
        body: usize,
        /// The offending node number.
        node: usize,
        /// The number of nodes in that body.
        node_count: usize,
    },
    /// A displacement component other than 0 (x) or 1 (y).
    #[error("component {component} does not exist: use 0 (x) or 1 (y)")]
    BadComponent {
        /// The offending component.
        component: usize,
    },
    /// A slice or list has the wrong length.
    #[error("{what} has length {found}, expected {expected}")]
    SizeMismatch {
        /// Which input.
        what: &'static str,
        /// The length required.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A body's mesh has a different number of nodes than the DOF map was
    /// built for.
    #[error("body {body}: the DOF map expects {expected} nodes, the mesh has {found}")]
    NodeCountMismatch {
        /// The body.
        body: usize,
        /// Nodes in the DOF map.
        expected: usize,
        /// Nodes in the mesh.
        found: usize,
    },
    /// [`crate::assembly::SystemMatrices::reassemble`] was given a mesh whose
    /// connectivity differs from the one assembled first, so the stored
    /// sparsity pattern does not fit.
    #[error("body {body}: the connectivity differs from the assembled one; assemble anew")]
    PatternMismatch {
        /// The body.
        body: usize,
    },
    /// An edge chain for a traction needs at least two nodes.
    #[error("an edge chain needs at least two nodes, got {found}")]
    EdgeTooShort {
        /// The number of nodes given.
        found: usize,
    },
    /// Two consecutive nodes of an edge chain do not form a boundary edge of
    /// the mesh.
    #[error("nodes {first} and {second} do not form a boundary edge")]
    NotABoundaryEdge {
        /// The first node of the pair.
        first: usize,
        /// The second node of the pair.
        second: usize,
    },
    /// The global matrices would have more nonzeros than the 32-bit element
    /// scatter map can address.
    #[error("the global matrices would have {nnz} nonzeros, more than supported")]
    TooLarge {
        /// The number of nonzeros.
        nnz: usize,
    },
}
