//! Meshes of triangles and quadrilaterals, linear or quadratic.
//!
//! A [`Mesh`] is a list of node coordinates and a list of [`Element`]s, each
//! element of one [`ElementKind`](crate::element::ElementKind) (T3, Q4, T6, Q8, Q9) with its node numbers,
//! corners in **counter-clockwise** order. A mesh mixes kinds of one order
//! only: T3 with Q4, or T6 with Q8 and Q9. Node `i` of a
//! mesh carries the degrees of freedom `2 i` (x) and `2 i + 1` (y) of its
//! body (see [`crate::assembly::DofMap`] for several bodies).
//!
//! # Building a mesh
//!
//! - [`Mesh::rectangle`]: a structured `nx x ny` grid on an axis-aligned
//!   rectangle.
//! - [`Mesh::mapped`]: a structured `nx x ny` grid between a bottom and a
//!   top curve, node `(i, j)` on the straight line between the curves' points
//!   at `s = i / nx`, a fraction `j / ny` of the way up:
//!
//!   ```text
//!   x(i, j) = (1 - j/ny) bottom(i/nx) + (j/ny) top(i/nx)
//!   ```
//!
//!   (a transfinite map linear in the second direction). Example 3's plate
//!   with a circular-arc bottom is such a mesh.
//! - [`Mesh::structured`]: a structured `nx x ny` grid with node `(i, j)`
//!   wherever a given function of `i` and `j` puts it (the two generators
//!   above are special cases).
//! - [`Mesh::new`]: any nodes and Q4 connectivity; [`Mesh::from_elements`]:
//!   any nodes and elements of any kinds of one order.
//! - [`Mesh::from_gmsh`] and [`Mesh::from_gmsh_bytes`]: the triangles and
//!   quadrilaterals (linear or quadratic) of a Gmsh `.msh` file (MSH 2.2, 4.0
//!   or 4.1), with its physical groups as node sets and its
//!   physical curves also as edge sets ([`Mesh::edge_set`]).
//! - [`Mesh::translated`], [`Mesh::rotated`], [`Mesh::scaled`],
//!   [`Mesh::stretched`] and [`Mesh::mirrored`]: a moved copy of a mesh.
//!
//! In the structured generators node `(i, j)`, `0 <= i <= nx`,
//! `0 <= j <= ny`, is number `j (nx + 1) + i` and element `(i, j)`,
//! `0 <= i < nx`, `0 <= j < ny`, is number `j nx + i` with corners
//! `(i, j), (i+1, j), (i+1, j+1), (i, j+1)`. The four edges are available
//! through [`Mesh::edge_nodes`] and as the node sets `"bottom"`, `"right"`,
//! `"top"` and `"left"`.
//!
//! # Validation
//!
//! Every constructor checks the whole mesh and returns a [`MeshError`]
//! naming the first problem: no nodes or elements, non-finite coordinates,
//! node numbers out of range, a node repeated within an element, a node used
//! by no element, and an element whose Jacobian determinant is not positive
//! at one of the 2x2 Gauss points (relative to the element's size; see
//! [`crate::element::JACOBIAN_TOLERANCE`]). An element numbered clockwise has
//! a negative Jacobian and is rejected: there is no silent reordering. A
//! `Mesh` that exists is valid, so assembly never meets a bad element.
//!
//! # Several bodies
//!
//! Each body has its own mesh. Two bodies whose faces touch share
//! coordinates but not nodes; [`coincident_boundary_nodes`] finds the pairs
//! of boundary nodes at the same place (Example 1's contact pairs).
//!
//! ```
//! use contact2d::mesh::{coincident_boundary_nodes, Edge, Mesh};
//! # fn main() -> Result<(), contact2d::mesh::MeshError> {
//! let h = 0.1 / 30.0;
//! let rod1 = Mesh::rectangle([-0.2, 0.0], [0.2, 0.02], 60, 6)?;
//! let rod2 = Mesh::rectangle([0.0, 0.0], [0.1, 0.02], 30, 6)?;
//! let pairs = coincident_boundary_nodes(&rod1, &rod2, 1e-6);
//! assert_eq!(pairs.len(), 7);
//! assert_eq!(pairs[0], (60, 0));
//! assert_eq!(rod1.edge_nodes(Edge::Right)?, pairs.iter().map(|p| p.0).collect::<Vec<_>>());
//! assert!((rod1.characteristic_length() - h).abs() < 1e-12 * h);
//! # Ok(()) }
//! ```

mod edge_sets;
mod element;
mod error;
mod generate;
mod gmsh;
mod query;
mod transform;

use std::collections::BTreeMap;

pub use element::{EdgeNodes, Element};
pub use error::MeshError;
pub use gmsh::GmshError;
pub use query::coincident_boundary_nodes;

use crate::element::{check_element, GeometryDefect, MAX_NODES};

/// An element edge shorter than this fraction of the element's longest
/// edge means two corners coincide (see [`MeshError::CollapsedEdge`]).
const COLLAPSED_EDGE: f64 = 1e-8;

/// One of the four edges of a structured mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edge {
    /// `j = 0`.
    Bottom,
    /// `i = nx`.
    Right,
    /// `j = ny`.
    Top,
    /// `i = 0`.
    Left,
}

impl Edge {
    /// The name of the node set holding this edge in structured meshes:
    /// `"bottom"`, `"right"`, `"top"` or `"left"`.
    pub fn name(self) -> &'static str {
        match self {
            Edge::Bottom => "bottom",
            Edge::Right => "right",
            Edge::Top => "top",
            Edge::Left => "left",
        }
    }

    /// All four edges, counter-clockwise from the bottom.
    pub const ALL: [Edge; 4] = [Edge::Bottom, Edge::Right, Edge::Top, Edge::Left];
}

/// A validated mesh: nodes, counter-clockwise elements of one order (see
/// [`Element`] and [`ElementKind`](crate::element::ElementKind)), named node sets, and the grid size of
/// structured meshes.
///
/// See the [module documentation](self) for numbering and validation.
#[derive(Clone, Debug)]
pub struct Mesh {
    nodes: Vec<[f64; 2]>,
    elements: Vec<Element>,
    node_sets: BTreeMap<String, Vec<usize>>,
    /// Named ordered chains of element edges (see [`Mesh::edge_set`]).
    edge_sets: BTreeMap<String, Vec<[usize; 2]>>,
    structured: Option<(usize, usize)>,
    characteristic_length: f64,
    /// `(min end, max end, middle)` of every quadratic edge, sorted: the
    /// middle node of an edge given by its ends (empty for linear meshes).
    middles: Vec<(usize, usize, usize)>,
}

/// Refuse two elements that traverse an edge in the same direction (a
/// duplicated element has every edge interior, no boundary at all).
/// Sorting the directed edges is `O(E log E)`, once per mesh.
fn overlapping_elements(elements: &[Element]) -> Result<(), MeshError> {
    let mut edges: Vec<(usize, usize, usize)> = elements
        .iter()
        .enumerate()
        .flat_map(|(e, c)| {
            let corners = c.corners();
            let n = corners.len();
            (0..n).map(move |k| (corners[k], corners[(k + 1) % n], e))
        })
        .collect();
    edges.sort_unstable();
    for pair in edges.windows(2) {
        if (pair[0].0, pair[0].1) == (pair[1].0, pair[1].1) {
            return Err(MeshError::OverlappingElements {
                first: pair[0].2,
                second: pair[1].2,
                from: pair[0].0,
                to: pair[0].1,
            });
        }
    }
    Ok(())
}

/// The middle nodes of the quadratic edges, sorted by their ends; refuse
/// two elements that share an edge's ends but not its middle node.
fn edge_middles(elements: &[Element]) -> Result<Vec<(usize, usize, usize)>, MeshError> {
    let mut middles: Vec<(usize, usize, usize, usize)> = Vec::new();
    for (e, element) in elements.iter().enumerate() {
        for k in 0..element.corners().len() {
            let edge = element.edge(k);
            if let Some(m) = edge.middle() {
                let [a, b] = edge.ends();
                middles.push((a.min(b), a.max(b), m, e));
            }
        }
    }
    middles.sort_unstable_by_key(|&(a, b, _, e)| (a, b, e));
    for pair in middles.windows(2) {
        let ((a, b, m, e), (c, d, n, f)) = (pair[0], pair[1]);
        if (a, b) == (c, d) && m != n {
            return Err(MeshError::MismatchedMiddleNode {
                first: e,
                second: f,
                from: a,
                to: b,
                first_middle: m,
                second_middle: n,
            });
        }
    }
    let mut unique: Vec<(usize, usize, usize)> =
        middles.into_iter().map(|(a, b, m, _)| (a, b, m)).collect();
    unique.dedup();
    Ok(unique)
}

impl Mesh {
    /// A mesh of bilinear quadrilaterals (Q4) from node coordinates and
    /// counter-clockwise connectivity ([`Mesh::from_elements`] takes
    /// elements of any kind).
    ///
    /// # Errors
    /// The first problem found, in this order: [`MeshError::EmptyMesh`],
    /// [`MeshError::NonFiniteCoordinate`], then element by element
    /// [`MeshError::NodeOutOfRange`], [`MeshError::DuplicateNodeInElement`],
    /// [`MeshError::InvertedElement`], [`MeshError::UnevaluableElement`],
    /// [`MeshError::CollapsedEdge`];
    /// then [`MeshError::OverlappingElements`]; finally
    /// [`MeshError::UnreferencedNode`].
    ///
    /// ```
    /// use contact2d::mesh::{Mesh, MeshError};
    /// let nodes = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// assert!(Mesh::new(nodes.clone(), vec![[0, 1, 2, 3]]).is_ok());
    /// // clockwise
    /// assert!(matches!(
    ///     Mesh::new(nodes, vec![[0, 3, 2, 1]]),
    ///     Err(MeshError::InvertedElement { element: 0, .. })
    /// ));
    /// ```
    pub fn new(nodes: Vec<[f64; 2]>, elements: Vec<[usize; 4]>) -> Result<Mesh, MeshError> {
        let elements = elements.into_iter().map(Element::quadrilateral).collect();
        Mesh::validated(nodes, elements, None)
    }

    /// A mesh of elements of any kinds of one order: linear triangles and
    /// quadrilaterals (T3, Q4), or quadratic ones (T6, Q8, Q9).
    ///
    /// # Errors
    /// As [`Mesh::new`], and [`MeshError::MixedOrders`] for linear and
    /// quadratic elements together (after the element checks),
    /// [`MeshError::MismatchedMiddleNode`] for two quadratic elements that
    /// share an edge but not its middle node (after the overlap check).
    ///
    /// ```
    /// use contact2d::element::ElementKind;
    /// use contact2d::mesh::{Element, Mesh};
    /// // A unit square split into two linear triangles.
    /// let nodes = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// let mesh = Mesh::from_elements(
    ///     nodes,
    ///     vec![Element::triangle([0, 1, 2]), Element::triangle([0, 2, 3])],
    /// )
    /// .unwrap();
    /// assert_eq!(mesh.boundary_edges(), [[0, 1], [1, 2], [2, 3], [3, 0]]);
    /// assert_eq!(mesh.elements()[1].kind(), ElementKind::Triangle3);
    /// ```
    pub fn from_elements(nodes: Vec<[f64; 2]>, elements: Vec<Element>) -> Result<Mesh, MeshError> {
        Mesh::validated(nodes, elements, None)
    }

    pub(crate) fn validated(
        nodes: Vec<[f64; 2]>,
        elements: Vec<Element>,
        structured: Option<(usize, usize)>,
    ) -> Result<Mesh, MeshError> {
        if nodes.is_empty() || elements.is_empty() {
            return Err(MeshError::EmptyMesh);
        }
        if let Some(node) = nodes
            .iter()
            .position(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(MeshError::NonFiniteCoordinate { node });
        }
        let node_count = nodes.len();
        let mut referenced = vec![false; node_count];
        let mut shortest = f64::INFINITY;
        let mut collapsed = None;
        let mut coords = [[0.0; 2]; MAX_NODES];
        for (element, conn) in elements.iter().enumerate() {
            let all = conn.nodes();
            for (k, &node) in all.iter().enumerate() {
                if node >= node_count {
                    return Err(MeshError::NodeOutOfRange {
                        element,
                        node,
                        node_count,
                    });
                }
                if all[..k].contains(&node) {
                    return Err(MeshError::DuplicateNodeInElement { element, node });
                }
                coords[k] = nodes[node];
                referenced[node] = true;
            }
            match check_element(conn.kind(), &coords[..all.len()]) {
                Ok(()) => {}
                Err(GeometryDefect::Jacobian(jacobian)) => {
                    return Err(MeshError::InvertedElement { element, jacobian })
                }
                Err(GeometryDefect::Unevaluable(u)) => {
                    return Err(MeshError::UnevaluableElement {
                        element,
                        size: u.size,
                        position: u.position,
                        reason: u.reason,
                    })
                }
                // Coordinates were checked above; keep the mapping total anyway.
                Err(GeometryDefect::NonFinite) => {
                    return Err(MeshError::NonFiniteCoordinate { node: conn[0] })
                }
            }
            let corners = conn.corners();
            let n = corners.len();
            // `hypot`, not the sum of squares: an edge of 1e-160 must not
            // underflow to a zero length scale.
            let distance = |p: [f64; 2], q: [f64; 2]| (q[0] - p[0]).hypot(q[1] - p[1]);
            let mut lengths = [0.0; 4];
            for (a, l) in lengths.iter_mut().enumerate().take(n) {
                *l = distance(coords[a], coords[(a + 1) % n]);
            }
            let longest = lengths.iter().fold(0.0_f64, |m, &l| m.max(l));
            for a in 0..n {
                // det J > 0 at the Gauss points does not exclude two
                // coincident corners (a collapsed quadrilateral). Reported
                // after every element's Jacobian, so that curves that cross
                // still read as inverted elements.
                if collapsed.is_none() && lengths[a] <= COLLAPSED_EDGE * longest {
                    collapsed = Some(MeshError::CollapsedEdge {
                        element,
                        from: corners[a],
                        to: corners[(a + 1) % n],
                        length: lengths[a],
                        ratio: lengths[a] / longest,
                    });
                }
                // The node spacing: along a quadratic edge, the distances
                // to its middle node.
                let local = conn.kind().edge(a);
                shortest = match local.get(2) {
                    Some(&m) => shortest
                        .min(distance(coords[local[0]], coords[m]))
                        .min(distance(coords[m], coords[local[1]])),
                    None => shortest.min(lengths[a]),
                };
            }
        }
        if let Some(e) = collapsed {
            return Err(e);
        }
        let first = elements[0].kind();
        if let Some(element) = elements
            .iter()
            .position(|e| e.kind().order() != first.order())
        {
            return Err(MeshError::MixedOrders {
                element,
                kind: elements[element].kind(),
                first,
            });
        }
        overlapping_elements(&elements)?;
        let middles = edge_middles(&elements)?;
        if let Some(node) = referenced.iter().position(|&r| !r) {
            return Err(MeshError::UnreferencedNode { node });
        }
        let mut mesh = Mesh {
            nodes,
            elements,
            node_sets: BTreeMap::new(),
            edge_sets: BTreeMap::new(),
            structured,
            characteristic_length: shortest,
            middles,
        };
        if structured.is_some() {
            for edge in Edge::ALL {
                let nodes = mesh.edge_nodes(edge)?;
                mesh.node_sets.insert(edge.name().to_owned(), nodes);
            }
        }
        Ok(mesh)
    }

    /// Node coordinates; node `i` is `nodes()[i]`.
    pub fn nodes(&self) -> &[[f64; 2]] {
        &self.nodes
    }

    /// The elements, each its kind and its node numbers (corners
    /// counter-clockwise first).
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// The order of the mesh's elements: 1 (T3, Q4) or 2 (T6, Q8, Q9).
    pub fn order(&self) -> usize {
        self.elements[0].kind().order()
    }

    /// The coordinates of the nodes of element `element`, in its node order,
    /// or `None` if it does not exist.
    pub fn element_coordinates(&self, element: usize) -> Option<Vec<[f64; 2]>> {
        self.elements
            .get(element)
            .map(|conn| conn.nodes().iter().map(|&n| self.nodes[n]).collect())
    }

    /// The middle node of the quadratic element edge with ends `a` and `b`
    /// (in either order); `None` for a linear mesh or if `a-b` is no edge.
    pub fn edge_middle(&self, a: usize, b: usize) -> Option<usize> {
        let key = (a.min(b), a.max(b));
        self.middles
            .binary_search_by(|&(p, q, _)| (p, q).cmp(&key))
            .ok()
            .map(|k| self.middles[k].2)
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Number of elements.
    pub fn element_count(&self) -> usize {
        self.elements.len()
    }

    /// Number of nodes (the name before 0.2; counts are now `*_count` across
    /// the crate).
    #[deprecated(since = "0.2.0", note = "renamed to `node_count`")]
    pub fn num_nodes(&self) -> usize {
        self.node_count()
    }

    /// Number of elements (the name before 0.2).
    #[deprecated(since = "0.2.0", note = "renamed to `element_count`")]
    pub fn num_elements(&self) -> usize {
        self.element_count()
    }

    /// `Some((nx, ny))` for a mesh made by a structured generator.
    pub fn structured_size(&self) -> Option<(usize, usize)> {
        self.structured
    }

    /// Node `(i, j)` of a structured mesh, `j (nx + 1) + i`; `None` if the
    /// mesh is not structured or the indices are out of range.
    pub fn structured_node(&self, i: usize, j: usize) -> Option<usize> {
        let (nx, ny) = self.structured?;
        (i <= nx && j <= ny).then(|| j * (nx + 1) + i)
    }

    /// Nodes of an edge of a structured mesh, ordered: `Bottom` and `Top` by
    /// increasing `i` (left to right), `Left` and `Right` by increasing `j`
    /// (bottom to top).
    ///
    /// # Errors
    /// [`MeshError::NotStructured`] for a mesh built by [`Mesh::new`].
    pub fn edge_nodes(&self, edge: Edge) -> Result<Vec<usize>, MeshError> {
        let (nx, ny) = self.structured.ok_or(MeshError::NotStructured)?;
        let row = nx + 1;
        Ok(match edge {
            Edge::Bottom => (0..=nx).collect(),
            Edge::Top => (0..=nx).map(|i| ny * row + i).collect(),
            Edge::Left => (0..=ny).map(|j| j * row).collect(),
            Edge::Right => (0..=ny).map(|j| j * row + nx).collect(),
        })
    }

    /// Store a named node set (kept in the order given; duplicates allowed).
    ///
    /// # Errors
    /// [`MeshError::UnknownNode`] if a node does not exist,
    /// [`MeshError::DuplicateNodeSet`] if the name is taken (structured
    /// meshes come with `"bottom"`, `"right"`, `"top"` and `"left"`).
    pub fn add_node_set(&mut self, name: &str, nodes: Vec<usize>) -> Result<(), MeshError> {
        if let Some(&node) = nodes.iter().find(|&&n| n >= self.nodes.len()) {
            return Err(MeshError::UnknownNode {
                node,
                node_count: self.nodes.len(),
            });
        }
        if self.node_sets.contains_key(name) {
            return Err(MeshError::DuplicateNodeSet {
                name: name.to_owned(),
            });
        }
        self.node_sets.insert(name.to_owned(), nodes);
        Ok(())
    }

    /// The node set called `name`, if any.
    pub fn node_set(&self, name: &str) -> Option<&[usize]> {
        self.node_sets.get(name).map(Vec::as_slice)
    }

    /// Names of all node sets, in lexicographic order.
    pub fn node_set_names(&self) -> impl Iterator<Item = &str> + '_ {
        self.node_sets.keys().map(String::as_str)
    }

    /// The length of the shortest element edge (for quadratic elements the
    /// shortest distance between an edge's middle node and an end, the node
    /// spacing). It is the mesh size that matters for tolerances (coincident nodes) and for explicit stability
    /// estimates; for Example 1's square elements it is `h = 0.1 / 30`.
    pub fn characteristic_length(&self) -> f64 {
        self.characteristic_length
    }
}

#[cfg(test)]
mod element_tests;

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_square() -> (Vec<[f64; 2]>, Vec<[usize; 4]>) {
        (
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            vec![[0, 1, 2, 3]],
        )
    }

    #[test]
    fn validation_errors() {
        let (nodes, elems) = unit_square();
        assert_eq!(Mesh::new(vec![], vec![]).unwrap_err(), MeshError::EmptyMesh);
        assert_eq!(
            Mesh::new(nodes.clone(), vec![]).unwrap_err(),
            MeshError::EmptyMesh
        );
        let mut bad = nodes.clone();
        bad[2][1] = f64::INFINITY;
        assert_eq!(
            Mesh::new(bad, elems.clone()).unwrap_err(),
            MeshError::NonFiniteCoordinate { node: 2 }
        );
        assert_eq!(
            Mesh::new(nodes.clone(), vec![[0, 1, 2, 7]]).unwrap_err(),
            MeshError::NodeOutOfRange {
                element: 0,
                node: 7,
                node_count: 4
            }
        );
        assert_eq!(
            Mesh::new(nodes.clone(), vec![[0, 1, 2, 1]]).unwrap_err(),
            MeshError::DuplicateNodeInElement {
                element: 0,
                node: 1
            }
        );
        // A duplicated element (found by the long fuzz run: no boundary
        // edge at all), and the same element listed from another corner.
        for second in [[0, 1, 2, 3], [2, 3, 0, 1]] {
            assert!(matches!(
                Mesh::new(nodes.clone(), vec![[0, 1, 2, 3], second]).unwrap_err(),
                MeshError::OverlappingElements {
                    first: 0,
                    second: 1,
                    ..
                }
            ));
        }
        let mut extra = nodes.clone();
        extra.push([5.0, 5.0]);
        assert_eq!(
            Mesh::new(extra, elems).unwrap_err(),
            MeshError::UnreferencedNode { node: 4 }
        );
    }

    #[test]
    fn node_sets() {
        let (nodes, elems) = unit_square();
        let mut mesh = Mesh::new(nodes, elems).unwrap();
        assert_eq!(mesh.edge_nodes(Edge::Top), Err(MeshError::NotStructured));
        mesh.add_node_set("base", vec![0, 1]).unwrap();
        assert_eq!(mesh.node_set("base"), Some(&[0, 1][..]));
        assert_eq!(
            mesh.add_node_set("base", vec![2]),
            Err(MeshError::DuplicateNodeSet {
                name: "base".into()
            })
        );
        assert_eq!(
            mesh.add_node_set("x", vec![4]),
            Err(MeshError::UnknownNode {
                node: 4,
                node_count: 4
            })
        );
        assert_eq!(mesh.node_set_names().collect::<Vec<_>>(), ["base"]);
        assert_eq!(mesh.characteristic_length(), 1.0);
        assert_eq!(mesh.structured_node(0, 0), None);
    }
}
