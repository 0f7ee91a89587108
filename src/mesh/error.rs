//! Errors from mesh construction and queries.

/// An invalid mesh, an invalid generator input, or a query that does not
/// apply to this mesh.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum MeshError {
    /// The mesh has no nodes or no elements.
    #[error("the mesh has no nodes or no elements")]
    EmptyMesh,
    /// A node coordinate is NaN or infinite.
    #[error("node {node} has a non-finite coordinate")]
    NonFiniteCoordinate {
        /// The node.
        node: usize,
    },
    /// An element refers to a node that does not exist.
    #[error("element {element} refers to node {node}, but the mesh has {node_count} nodes")]
    NodeOutOfRange {
        /// The element.
        element: usize,
        /// The offending node number.
        node: usize,
        /// The number of nodes in the mesh.
        node_count: usize,
    },
    /// An element lists the same node twice.
    #[error("element {element} lists node {node} more than once")]
    DuplicateNodeInElement {
        /// The element.
        element: usize,
        /// The repeated node.
        node: usize,
    },
    /// The Jacobian determinant of an element is not positive (relative to
    /// its size, see [`crate::element::JACOBIAN_TOLERANCE`]) at one of its
    /// 2x2 Gauss points: the element is inverted, numbered clockwise,
    /// collapsed, or too distorted.
    #[error(
        "element {element} is inverted, clockwise or degenerate: \
         Jacobian determinant {jacobian} at a Gauss point"
    )]
    InvertedElement {
        /// The element.
        element: usize,
        /// The smallest Jacobian determinant over the Gauss points.
        jacobian: f64,
    },
    /// An element of a valid shape whose matrices cannot be computed in
    /// `f64`: smaller than about 1e-154 (the inverse of its Jacobian
    /// overflows), or so far from the origin for its size that the
    /// round-off of its coordinates changes its Jacobian.
    #[error(
        "element {element} (longest edge {size:e}, first corner at ({x:e}, {y:e})) cannot be \
         computed: {reason}",
        x = position[0],
        y = position[1]
    )]
    UnevaluableElement {
        /// The element.
        element: usize,
        /// Its longest edge.
        size: f64,
        /// Its first corner.
        position: [f64; 2],
        /// Why it cannot be computed, and what is likely meant.
        reason: &'static str,
    },
    /// Two corners of an element (almost) coincide: the element is a
    /// quadrilateral collapsed into a triangle, whose Jacobian can still be
    /// positive at the Gauss points but whose zero-length edge leaves the
    /// mesh without a length scale.
    #[error(
        "element {element}: its edge from node {from} to node {to} has length {length:e}, \
         {ratio:e} of its longest edge; two corners coincide (a quadrilateral collapsed \
         into a triangle, or coordinates too far from the origin for their spacing)"
    )]
    CollapsedEdge {
        /// The element.
        element: usize,
        /// The edge's first node.
        from: usize,
        /// The edge's second node.
        to: usize,
        /// Its length.
        length: f64,
        /// Its length over the element's longest edge.
        ratio: f64,
    },
    /// Two elements run along the same edge in the same direction: with
    /// counter-clockwise elements a shared edge is traversed once each
    /// way, so the two overlap (a duplicated element, or an element
    /// folded onto its neighbour) and the mesh has no well-defined
    /// boundary there.
    #[error(
        "elements {first} and {second} both run along the edge from node {from} to node {to} \
         in the same direction: they overlap (a duplicated element?); a shared edge must be \
         traversed once each way"
    )]
    OverlappingElements {
        /// The element listed first.
        first: usize,
        /// The element listed second.
        second: usize,
        /// The edge's first node (in both elements' order).
        from: usize,
        /// The edge's second node.
        to: usize,
    },
    /// A node is used by no element (it would have no stiffness and no mass).
    #[error("node {node} belongs to no element")]
    UnreferencedNode {
        /// The node.
        node: usize,
    },
    /// A structured generator was given zero divisions, or so many that the
    /// mesh cannot be counted or allocated.
    #[error("invalid number of divisions: nx = {nx}, ny = {ny} (each must be at least 1, and the mesh must fit in memory)")]
    InvalidDivisions {
        /// Divisions along the first direction.
        nx: usize,
        /// Divisions along the second direction.
        ny: usize,
    },
    /// A rectangle with a non-finite origin or a size that is not finite and
    /// positive.
    #[error(
        "invalid rectangle: origin {origin:?}, size {size:?} (size must be finite and positive)"
    )]
    InvalidRectangle {
        /// The origin given.
        origin: [f64; 2],
        /// The size given.
        size: [f64; 2],
    },
    /// The query needs a structured mesh (from [`crate::mesh::Mesh::rectangle`]
    /// or [`crate::mesh::Mesh::mapped`]).
    #[error("the mesh is not structured")]
    NotStructured,
    /// A node number that does not exist.
    #[error("unknown node {node}: the mesh has {node_count} nodes")]
    UnknownNode {
        /// The offending node number.
        node: usize,
        /// The number of nodes in the mesh.
        node_count: usize,
    },
    /// A node set of this name exists already.
    #[error("a node set named {name:?} exists already")]
    DuplicateNodeSet {
        /// The name.
        name: String,
    },
    /// A transform was given an argument it cannot use (see
    /// [`crate::mesh::Mesh::translated`] and the other transforms).
    #[error("invalid mesh transform: {argument} must be {requirement}")]
    InvalidTransform {
        /// The argument's name.
        argument: &'static str,
        /// What it must be.
        requirement: &'static str,
    },
    /// An edge set names an edge whose nodes do not exist.
    #[error("edge set {name:?}: edge {edge:?} refers to a node that does not exist (the mesh has {node_count} nodes)")]
    UnknownEdgeNode {
        /// The edge set.
        name: String,
        /// The offending edge.
        edge: [usize; 2],
        /// The number of nodes in the mesh.
        node_count: usize,
    },
    /// An edge set of this name exists already.
    #[error("an edge set named {name:?} exists already")]
    DuplicateEdgeSet {
        /// The name.
        name: String,
    },
    /// An element was given the wrong number of nodes for its kind.
    #[error("a {kind} element has {expected} nodes, but {found} were given")]
    WrongNodeCount {
        /// The element's kind.
        kind: crate::element::ElementKind,
        /// The kind's number of nodes.
        expected: usize,
        /// The number given.
        found: usize,
    },
    /// Linear and quadratic elements in one mesh: their shared edges would
    /// not be compatible (a quadratic edge's middle node would have no
    /// counterpart).
    #[error(
        "element {element} is a {kind} element, but element 0 is {first}: a mesh may mix \
         triangles and quadrilaterals of one order only (T3 with Q4, or T6 with Q8 and Q9); \
         convert the whole mesh to one order (in Gmsh `Mesh.ElementOrder`)"
    )]
    MixedOrders {
        /// The first element of the other order.
        element: usize,
        /// Its kind.
        kind: crate::element::ElementKind,
        /// The kind of element 0.
        first: crate::element::ElementKind,
    },
    /// Two quadratic elements share the corners of an edge but not its
    /// middle node: the displacement would not be continuous across it.
    #[error(
        "elements {first} and {second} share the edge from node {from} to node {to} but not \
         its middle node ({first_middle} and {second_middle}): quadratic elements must share \
         the middle nodes of their common edges"
    )]
    MismatchedMiddleNode {
        /// The element listed first.
        first: usize,
        /// The element listed second.
        second: usize,
        /// One end of the edge.
        from: usize,
        /// The other end.
        to: usize,
        /// The middle node in the first element.
        first_middle: usize,
        /// The middle node in the second element.
        second_middle: usize,
    },
    /// A Gmsh file could not be read or is not a mesh this crate accepts.
    #[error(transparent)]
    Gmsh(#[from] crate::mesh::GmshError),
}
