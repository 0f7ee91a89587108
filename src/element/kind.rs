//! The element kinds: their nodes, edges, quadrature and VTK cell types.

use super::quadrature::{GAUSS_3X3, TRIANGLE_3, TRIANGLE_6};
use super::GAUSS_2X2;

/// The largest number of nodes of an element of any kind (the 9-node
/// quadrilateral), the size of the fixed arrays the element kernels use.
pub const MAX_NODES: usize = 9;

/// The kind of a finite element: its shape, its number of nodes and its
/// polynomial order.
///
/// Nodes are numbered as Gmsh and VTK number them: the corners first,
/// counter-clockwise, then (quadratic kinds) the middle node of each edge
/// in the order of the edges (`0-1`, `1-2`, ...), then (the 9-node
/// quadrilateral) the centre. On the reference element
///
/// ```text
///  eta                                   eta
///   ^  3----6----2                        ^  2
///   |  |         |                        |  | \
///   |  7    8    5     (-1,-1) .. (1,1)   |  5   4      (0,0), (1,0), (0,1)
///   |  |         |                        |  |     \
///   |  0----4----1 --> xi                 |  0--3---1 --> xi
/// ```
///
/// A mesh may mix kinds of the same [order](ElementKind::order): triangles
/// with quadrilaterals.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ElementKind {
    /// The linear triangle (T3, constant strain): 3 nodes.
    Triangle3,
    /// The bilinear quadrilateral (Q4): 4 nodes.
    Quadrilateral4,
    /// The quadratic triangle (T6): 3 corners and 3 edge middles.
    Triangle6,
    /// The serendipity quadratic quadrilateral (Q8): 4 corners and 4 edge
    /// middles.
    Quadrilateral8,
    /// The biquadratic (Lagrange) quadrilateral (Q9): 4 corners, 4 edge
    /// middles and the centre.
    Quadrilateral9,
}

/// Local nodes of the edges of each kind: `[start, end, middle]`; the
/// middle is unused for linear kinds.
const TRIANGLE_EDGES: [[usize; 3]; 3] = [[0, 1, 3], [1, 2, 4], [2, 0, 5]];
const QUADRILATERAL_EDGES: [[usize; 3]; 4] = [[0, 1, 4], [1, 2, 5], [2, 3, 6], [3, 0, 7]];

/// Reference coordinates of the nodes of each kind.
const TRIANGLE_NODES: [[f64; 2]; 6] = [
    [0.0, 0.0],
    [1.0, 0.0],
    [0.0, 1.0],
    [0.5, 0.0],
    [0.5, 0.5],
    [0.0, 0.5],
];
const QUADRILATERAL_NODES: [[f64; 2]; 9] = [
    [-1.0, -1.0],
    [1.0, -1.0],
    [1.0, 1.0],
    [-1.0, 1.0],
    [0.0, -1.0],
    [1.0, 0.0],
    [0.0, 1.0],
    [-1.0, 0.0],
    [0.0, 0.0],
];

impl ElementKind {
    /// Every kind, linear ones first.
    pub const ALL: [ElementKind; 5] = [
        ElementKind::Triangle3,
        ElementKind::Quadrilateral4,
        ElementKind::Triangle6,
        ElementKind::Quadrilateral8,
        ElementKind::Quadrilateral9,
    ];

    /// The number of nodes: 3, 4, 6, 8 or 9.
    pub const fn node_count(self) -> usize {
        match self {
            ElementKind::Triangle3 => 3,
            ElementKind::Quadrilateral4 => 4,
            ElementKind::Triangle6 => 6,
            ElementKind::Quadrilateral8 => 8,
            ElementKind::Quadrilateral9 => 9,
        }
    }

    /// The number of corners, which is also the number of edges: 3 or 4.
    pub const fn corner_count(self) -> usize {
        match self {
            ElementKind::Triangle3 | ElementKind::Triangle6 => 3,
            _ => 4,
        }
    }

    /// The polynomial order along an edge: 1 (linear) or 2 (quadratic).
    pub const fn order(self) -> usize {
        match self {
            ElementKind::Triangle3 | ElementKind::Quadrilateral4 => 1,
            _ => 2,
        }
    }

    /// Whether the reference element is the triangle (else the square).
    pub const fn is_triangle(self) -> bool {
        self.corner_count() == 3
    }

    /// A short name: `"T3"`, `"Q4"`, `"T6"`, `"Q8"` or `"Q9"`.
    pub const fn name(self) -> &'static str {
        match self {
            ElementKind::Triangle3 => "T3",
            ElementKind::Quadrilateral4 => "Q4",
            ElementKind::Triangle6 => "T6",
            ElementKind::Quadrilateral8 => "Q8",
            ElementKind::Quadrilateral9 => "Q9",
        }
    }

    /// The number of nodes of an edge: `order() + 1`.
    pub const fn edge_node_count(self) -> usize {
        self.order() + 1
    }

    /// The local nodes of edge `edge` (`0 <= edge < corner_count()`):
    /// `[start, end]` for linear kinds, `[start, end, middle]` for quadratic
    /// ones, the edge running counter-clockwise around the element (the
    /// element on its left).
    ///
    /// # Panics
    /// If `edge >= corner_count()`.
    pub fn edge(self, edge: usize) -> &'static [usize] {
        let nodes = if self.is_triangle() {
            &TRIANGLE_EDGES[edge]
        } else {
            &QUADRILATERAL_EDGES[edge]
        };
        &nodes[..self.edge_node_count()]
    }

    /// The reference coordinates `(xi, eta)` of the nodes, in node order.
    pub fn reference_nodes(self) -> &'static [[f64; 2]] {
        if self.is_triangle() {
            &TRIANGLE_NODES[..self.node_count()]
        } else {
            &QUADRILATERAL_NODES[..self.node_count()]
        }
    }

    /// The quadrature rule of the element's integrals: pairs of a reference
    /// point and a weight (the weights sum to the reference area, 4 for the
    /// square and 1/2 for the triangle). Q4: 2x2 Gauss; Q8 and Q9: 3x3 Gauss;
    /// T3: the 3-point rule (degree 2); T6: the 6-point rule (degree 4).
    /// Each is exact for the consistent mass of an undistorted element (and
    /// for its stiffness).
    pub fn quadrature(self) -> &'static [([f64; 2], f64)] {
        match self {
            ElementKind::Triangle3 => &TRIANGLE_3,
            ElementKind::Quadrilateral4 => &GAUSS_2X2,
            ElementKind::Triangle6 => &TRIANGLE_6,
            ElementKind::Quadrilateral8 | ElementKind::Quadrilateral9 => &GAUSS_3X3,
        }
    }

    /// The reference point where element stresses are reported: the
    /// centroid, `(0, 0)` on the square and `(1/3, 1/3)` on the triangle.
    pub const fn centroid(self) -> [f64; 2] {
        if self.is_triangle() {
            [1.0 / 3.0, 1.0 / 3.0]
        } else {
            [0.0, 0.0]
        }
    }

    /// The VTK cell type: `VTK_TRIANGLE` 5, `VTK_QUAD` 9,
    /// `VTK_QUADRATIC_TRIANGLE` 22, `VTK_QUADRATIC_QUAD` 23 and
    /// `VTK_BIQUADRATIC_QUAD` 28 (VTK numbers the nodes as this crate does).
    pub const fn vtk_cell_type(self) -> u8 {
        match self {
            ElementKind::Triangle3 => 5,
            ElementKind::Quadrilateral4 => 9,
            ElementKind::Triangle6 => 22,
            ElementKind::Quadrilateral8 => 23,
            ElementKind::Quadrilateral9 => 28,
        }
    }

    /// The Gmsh element type: 2, 3, 9, 16 or 10 (Gmsh numbers the nodes as
    /// this crate does).
    pub const fn gmsh_type(self) -> i32 {
        match self {
            ElementKind::Triangle3 => 2,
            ElementKind::Quadrilateral4 => 3,
            ElementKind::Triangle6 => 9,
            ElementKind::Quadrilateral8 => 16,
            ElementKind::Quadrilateral9 => 10,
        }
    }

    /// The kind of a Gmsh element type, if it is one of this crate's.
    pub const fn from_gmsh_type(gmsh_type: i32) -> Option<ElementKind> {
        Some(match gmsh_type {
            2 => ElementKind::Triangle3,
            3 => ElementKind::Quadrilateral4,
            9 => ElementKind::Triangle6,
            16 => ElementKind::Quadrilateral8,
            10 => ElementKind::Quadrilateral9,
            _ => return None,
        })
    }
}

impl std::fmt::Display for ElementKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
