//! One element of a mesh: its kind and its node numbers.

use crate::element::{ElementKind, MAX_NODES};

use super::MeshError;

/// One element of a [`Mesh`](super::Mesh): its [kind](ElementKind) and its
/// node numbers in the kind's order (corners counter-clockwise, then edge
/// middles, then the centre; see [`ElementKind`]).
///
/// An element compares equal to an array of node numbers with the same
/// nodes in the same order, so `mesh.elements()[0] == [0, 1, 5, 4]` reads
/// as it looks.
///
/// ```
/// use contact2d::element::ElementKind;
/// use contact2d::mesh::Element;
/// let t6 = Element::new(ElementKind::Triangle6, &[0, 1, 2, 3, 4, 5]).unwrap();
/// assert_eq!(t6.corners(), [0, 1, 2]);
/// assert_eq!(t6.edge(2), [2, 0, 5]);
/// assert_eq!(t6.reversed(), [0, 2, 1, 5, 4, 3]);
/// assert!(Element::new(ElementKind::Quadrilateral9, &[0, 1, 2]).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Element {
    kind: ElementKind,
    nodes: [usize; MAX_NODES],
}

impl Element {
    /// An element of `kind` with the given nodes.
    ///
    /// # Errors
    /// [`MeshError::WrongNodeCount`] if `nodes` does not have
    /// `kind.node_count()` entries.
    pub fn new(kind: ElementKind, nodes: &[usize]) -> Result<Element, MeshError> {
        if nodes.len() != kind.node_count() {
            return Err(MeshError::WrongNodeCount {
                kind,
                expected: kind.node_count(),
                found: nodes.len(),
            });
        }
        let mut all = [0; MAX_NODES];
        all[..nodes.len()].copy_from_slice(nodes);
        Ok(Element { kind, nodes: all })
    }

    /// A bilinear quadrilateral (Q4), corners counter-clockwise.
    pub const fn quadrilateral(corners: [usize; 4]) -> Element {
        let [a, b, c, d] = corners;
        Element {
            kind: ElementKind::Quadrilateral4,
            nodes: [a, b, c, d, 0, 0, 0, 0, 0],
        }
    }

    /// A linear triangle (T3), corners counter-clockwise.
    pub const fn triangle(corners: [usize; 3]) -> Element {
        let [a, b, c] = corners;
        Element {
            kind: ElementKind::Triangle3,
            nodes: [a, b, c, 0, 0, 0, 0, 0, 0],
        }
    }

    /// The element's kind.
    pub const fn kind(&self) -> ElementKind {
        self.kind
    }

    /// All its node numbers, in the kind's order.
    pub fn nodes(&self) -> &[usize] {
        &self.nodes[..self.kind.node_count()]
    }

    /// Its corner nodes, counter-clockwise.
    pub fn corners(&self) -> &[usize] {
        &self.nodes[..self.kind.corner_count()]
    }

    /// The nodes of its edge `edge` (`0 <= edge < corners().len()`),
    /// counter-clockwise: `[start, end]`, or `[start, end, middle]` for a
    /// quadratic element.
    ///
    /// # Panics
    /// If `edge` is not an edge of the element.
    pub fn edge(&self, edge: usize) -> EdgeNodes {
        let local = self.kind.edge(edge);
        let mut nodes = [0; 3];
        for (n, &a) in nodes.iter_mut().zip(local) {
            *n = self.nodes[a];
        }
        EdgeNodes {
            nodes,
            len: local.len(),
        }
    }

    /// The same element with its orientation reversed (what a mirror image
    /// needs to stay counter-clockwise): corners `[a, b, c, d]` become
    /// `[a, d, c, b]` and the edge middles follow their edges.
    pub fn reversed(&self) -> Element {
        let order: &[usize] = match self.kind {
            ElementKind::Triangle3 => &[0, 2, 1],
            ElementKind::Quadrilateral4 => &[0, 3, 2, 1],
            ElementKind::Triangle6 => &[0, 2, 1, 5, 4, 3],
            ElementKind::Quadrilateral8 => &[0, 3, 2, 1, 7, 6, 5, 4],
            ElementKind::Quadrilateral9 => &[0, 3, 2, 1, 7, 6, 5, 4, 8],
        };
        let mut nodes = [0; MAX_NODES];
        for (n, &a) in nodes.iter_mut().zip(order) {
            *n = self.nodes[a];
        }
        Element {
            kind: self.kind,
            nodes,
        }
    }
}

/// The nodes of one element edge: `[start, end]` or `[start, end, middle]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct EdgeNodes {
    nodes: [usize; 3],
    len: usize,
}

impl EdgeNodes {
    /// The nodes, start and end first.
    pub fn nodes(&self) -> &[usize] {
        &self.nodes[..self.len]
    }

    /// The two end nodes, in the edge's direction.
    pub fn ends(&self) -> [usize; 2] {
        [self.nodes[0], self.nodes[1]]
    }

    /// The middle node of a quadratic edge.
    pub fn middle(&self) -> Option<usize> {
        (self.len == 3).then_some(self.nodes[2])
    }
}

impl<const N: usize> PartialEq<[usize; N]> for EdgeNodes {
    fn eq(&self, other: &[usize; N]) -> bool {
        self.nodes() == other
    }
}

impl From<[usize; 4]> for Element {
    fn from(corners: [usize; 4]) -> Element {
        Element::quadrilateral(corners)
    }
}

impl From<[usize; 3]> for Element {
    fn from(corners: [usize; 3]) -> Element {
        Element::triangle(corners)
    }
}

impl<const N: usize> PartialEq<[usize; N]> for Element {
    fn eq(&self, other: &[usize; N]) -> bool {
        self.nodes() == other
    }
}

impl std::ops::Index<usize> for Element {
    type Output = usize;

    /// Node `a` of the element.
    fn index(&self, a: usize) -> &usize {
        &self.nodes()[a]
    }
}

impl<'a> IntoIterator for &'a Element {
    type Item = &'a usize;
    type IntoIter = std::slice::Iter<'a, usize>;

    fn into_iter(self) -> Self::IntoIter {
        self.nodes().iter()
    }
}
