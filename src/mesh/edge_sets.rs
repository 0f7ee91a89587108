//! Named edge sets: ordered chains of element edges.
//!
//! A node set says *which* nodes carry a condition; an edge set also says
//! *which segments* of the boundary they span and in which direction, which
//! is what an edge traction (integrated along the segments) and a contact
//! surface (with its outward normal) need. [`Mesh::from_gmsh`] makes one per
//! physical curve; [`Mesh::add_edge_set`] stores any other.
//!
//! Each edge is `[first, second]`. On the boundary it is oriented like the
//! element that owns it, counter-clockwise, so the body lies to the left of
//! `first -> second` and the outward normal points to the right (as in
//! [`Mesh::boundary_edges`]).

use super::{Mesh, MeshError};

impl Mesh {
    /// Store a named edge set (kept in the order given).
    ///
    /// # Errors
    /// [`MeshError::UnknownEdgeNode`] if an edge refers to a node that does
    /// not exist, [`MeshError::DuplicateEdgeSet`] if the name is taken.
    ///
    /// ```
    /// use contact2d::mesh::Mesh;
    /// # fn main() -> Result<(), contact2d::mesh::MeshError> {
    /// let mut mesh = Mesh::rectangle([0.0, 0.0], [2.0, 1.0], 2, 1)?;
    /// mesh.add_edge_set("base", vec![[0, 1], [1, 2]])?;
    /// assert_eq!(mesh.edge_set("base"), Some(&[[0, 1], [1, 2]][..]));
    /// # Ok(()) }
    /// ```
    pub fn add_edge_set(&mut self, name: &str, edges: Vec<[usize; 2]>) -> Result<(), MeshError> {
        let node_count = self.nodes.len();
        if let Some(&edge) = edges.iter().find(|e| e.iter().any(|&n| n >= node_count)) {
            return Err(MeshError::UnknownEdgeNode {
                name: name.to_owned(),
                edge,
                node_count,
            });
        }
        if self.edge_sets.contains_key(name) {
            return Err(MeshError::DuplicateEdgeSet {
                name: name.to_owned(),
            });
        }
        self.edge_sets.insert(name.to_owned(), edges);
        Ok(())
    }

    /// The edge set called `name`, if any: its edges in order, each
    /// `[first, second]`. [`Mesh::from_gmsh`] makes one per physical curve,
    /// each boundary edge oriented like its element, counter-clockwise: the
    /// body lies to the left of `first -> second` and the outward normal
    /// points to the right (as in [`Mesh::boundary_edges`]).
    pub fn edge_set(&self, name: &str) -> Option<&[[usize; 2]]> {
        self.edge_sets.get(name).map(Vec::as_slice)
    }

    /// Names of all edge sets, in lexicographic order.
    pub fn edge_set_names(&self) -> impl Iterator<Item = &str> + '_ {
        self.edge_sets.keys().map(String::as_str)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_set_errors() {
        let mut mesh = Mesh::rectangle([0.0, 0.0], [1.0, 1.0], 1, 1).unwrap();
        assert_eq!(mesh.edge_set_names().count(), 0);
        assert_eq!(
            mesh.add_edge_set("a", vec![[0, 4]]),
            Err(MeshError::UnknownEdgeNode {
                name: "a".into(),
                edge: [0, 4],
                node_count: 4
            })
        );
        mesh.add_edge_set("a", vec![[0, 1]]).unwrap();
        assert_eq!(
            mesh.add_edge_set("a", vec![]),
            Err(MeshError::DuplicateEdgeSet { name: "a".into() })
        );
        assert_eq!(mesh.edge_set_names().collect::<Vec<_>>(), ["a"]);
        assert_eq!(mesh.edge_set("b"), None);
    }
}
