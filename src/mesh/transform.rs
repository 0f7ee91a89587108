//! Rigid motions, scalings and mirror images of a mesh.
//!
//! Each transform returns a new, validated [`Mesh`] with the same node and
//! element numbering, the same node sets and edge sets (same names, same
//! nodes, same order), and moved coordinates. The characteristic length is
//! recomputed from the new coordinates.
//!
//! | transform | node `p` goes to | structured size |
//! |---|---|---|
//! | [`Mesh::translated`] | `p + d` | kept |
//! | [`Mesh::rotated`] | `c + R(angle) (p - c)` | kept |
//! | [`Mesh::scaled`] | `factor p` | kept |
//! | [`Mesh::stretched`] | `(sx p.x, sy p.y)` | kept if `sx sy > 0` |
//! | [`Mesh::mirrored`] | its mirror image in a line | dropped |
//!
//! A mirror image (and a stretch with `sx sy < 0`) reverses every
//! element's corner order, so elements stay counter-clockwise: see
//! [`Mesh::mirrored`].
//!
//! ```
//! use contact2d::mesh::Mesh;
//! # fn main() -> Result<(), contact2d::mesh::MeshError> {
//! let plate = Mesh::rectangle([0.0, 0.0], [2.0, 1.0], 4, 2)?;
//! // The plate tilted by 30 degrees about its lower-left corner and lifted.
//! let tilted = plate
//!     .rotated(30f64.to_radians(), [0.0, 0.0])?
//!     .translated([0.0, 0.5])?;
//! assert_eq!(tilted.element_count(), 8);
//! assert_eq!(tilted.node_set("bottom"), plate.node_set("bottom"));
//! # Ok(()) }
//! ```

use super::{Element, Mesh, MeshError};

fn finite(argument: &'static str, values: &[f64]) -> Result<(), MeshError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(MeshError::InvalidTransform {
            argument,
            requirement: "finite",
        })
    }
}

impl Mesh {
    /// A copy with every node moved to `map(node)`; `reflects` says whether
    /// the map reverses orientation (then every element and edge set is
    /// reversed and the structured size dropped).
    fn transformed(
        &self,
        map: impl Fn([f64; 2]) -> [f64; 2],
        reflects: bool,
    ) -> Result<Mesh, MeshError> {
        let nodes = self.nodes.iter().map(|&p| map(p)).collect();
        let (elements, structured) = if reflects {
            let reversed = self.elements.iter().map(Element::reversed);
            (reversed.collect(), None)
        } else {
            (self.elements.clone(), self.structured)
        };
        let mut mesh = Mesh::validated(nodes, elements, structured)?;
        mesh.node_sets = self.node_sets.clone();
        mesh.edge_sets = self.edge_sets.clone();
        if reflects {
            for edges in mesh.edge_sets.values_mut() {
                edges.reverse();
                for edge in edges.iter_mut() {
                    edge.reverse();
                }
            }
        }
        Ok(mesh)
    }

    /// A copy with the given nodes at new coordinates (`(node, position)`,
    /// node numbers valid), everything else kept, validated again: the
    /// strain-free adjustment of initially penetrating contact nodes
    /// (`DynamicContactProblemBuilder::adjust_initial_penetration`) moves
    /// a few boundary nodes this way.
    pub(crate) fn with_nodes_at(&self, moved: &[(usize, [f64; 2])]) -> Result<Mesh, MeshError> {
        let mut nodes = self.nodes.clone();
        for &(node, position) in moved {
            nodes[node] = position;
        }
        let mut mesh = Mesh::validated(nodes, self.elements.clone(), self.structured)?;
        mesh.node_sets = self.node_sets.clone();
        mesh.edge_sets = self.edge_sets.clone();
        Ok(mesh)
    }

    /// The mesh moved by `offset`.
    ///
    /// # Errors
    /// [`MeshError::InvalidTransform`] for a non-finite offset; a
    /// [`MeshError`] from validation if the moved mesh is not valid (an
    /// offset so large that round-off collapses elements).
    pub fn translated(&self, offset: [f64; 2]) -> Result<Mesh, MeshError> {
        finite("offset", &offset)?;
        self.transformed(|p| [p[0] + offset[0], p[1] + offset[1]], false)
    }

    /// The mesh rotated counter-clockwise by `angle` (radians) about
    /// `centre`.
    ///
    /// # Errors
    /// [`MeshError::InvalidTransform`] for a non-finite angle or centre; a
    /// [`MeshError`] from validation if the rotated mesh is not valid.
    pub fn rotated(&self, angle: f64, centre: [f64; 2]) -> Result<Mesh, MeshError> {
        finite("angle", &[angle])?;
        finite("centre", &centre)?;
        let (sin, cos) = angle.sin_cos();
        self.transformed(
            |p| {
                let (x, y) = (p[0] - centre[0], p[1] - centre[1]);
                [centre[0] + cos * x - sin * y, centre[1] + sin * x + cos * y]
            },
            false,
        )
    }

    /// The mesh scaled by `factor` about the origin (a negative factor is
    /// a scaling combined with a half turn, so elements stay
    /// counter-clockwise).
    ///
    /// # Errors
    /// [`MeshError::InvalidTransform`] for a factor that is zero or not
    /// finite; a [`MeshError`] from validation if the scaled mesh is not
    /// valid (a factor so small that elements underflow).
    pub fn scaled(&self, factor: f64) -> Result<Mesh, MeshError> {
        self.stretched([factor, factor])
    }

    /// The mesh scaled by `factors[0]` along x and `factors[1]` along y
    /// about the origin. Factors of opposite signs reflect the mesh: see
    /// [`Mesh::mirrored`] for what then happens to the elements, the edge
    /// sets and the structured size.
    ///
    /// # Errors
    /// [`MeshError::InvalidTransform`] for a factor that is zero or not
    /// finite; a [`MeshError`] from validation if the result is not valid.
    pub fn stretched(&self, factors: [f64; 2]) -> Result<Mesh, MeshError> {
        if factors.iter().any(|f| !f.is_finite() || *f == 0.0) {
            return Err(MeshError::InvalidTransform {
                argument: "scale factor",
                requirement: "finite and nonzero",
            });
        }
        let reflects = (factors[0] < 0.0) != (factors[1] < 0.0);
        self.transformed(|p| [factors[0] * p[0], factors[1] * p[1]], reflects)
    }

    /// The mirror image of the mesh in the line through `point` along
    /// `direction` (any nonzero length), with the element orientation fixed
    /// so every element is counter-clockwise.
    ///
    /// A mirror image (and a stretch with `sx sy < 0`) turns counter-clockwise
    /// elements clockwise. The element `[a, b, c, d]` becomes `[a, d, c, b]`,
    /// which is counter-clockwise again, and every edge of an edge set is
    /// reversed (`[p, q]` becomes `[q, p]`, and the set's order is reversed
    /// too, so it is still a chain with the body on its left). The node sets
    /// keep their nodes and order, so after a mirror image an edge listed
    /// left to right runs right to left. The structured size is dropped
    /// ([`Mesh::structured_size`] returns `None`): the reversed corner order no
    /// longer matches the `(i, j)` numbering of the structured generators, and
    /// [`Mesh::edge_nodes`] would name edges that have changed sides. The
    /// structured node sets `"bottom"`, `"right"`, `"top"` and `"left"` stay, with
    /// the same nodes.
    ///
    /// ```
    /// use contact2d::mesh::Mesh;
    /// # fn main() -> Result<(), contact2d::mesh::MeshError> {
    /// let right = Mesh::rectangle([0.0, 0.0], [1.0, 1.0], 2, 2)?;
    /// // Mirror in the y axis: the square now spans x in [-1, 0].
    /// let left = right.mirrored([0.0, 0.0], [0.0, 1.0])?;
    /// assert_eq!(left.nodes()[2], [-1.0, 0.0]);
    /// assert_eq!(left.elements()[0], [0, 3, 4, 1]);
    /// assert_eq!(left.structured_size(), None);
    /// # Ok(()) }
    /// ```
    ///
    /// # Errors
    /// [`MeshError::InvalidTransform`] for a non-finite point or direction
    /// or a zero direction; a [`MeshError`] from validation if the image is
    /// not valid.
    pub fn mirrored(&self, point: [f64; 2], direction: [f64; 2]) -> Result<Mesh, MeshError> {
        finite("point", &point)?;
        finite("direction", &direction)?;
        let length = direction[0].hypot(direction[1]);
        if !(length > 0.0 && length.is_finite()) {
            return Err(MeshError::InvalidTransform {
                argument: "direction",
                requirement: "nonzero, with a finite length",
            });
        }
        let t = [direction[0] / length, direction[1] / length];
        self.transformed(
            |p| {
                // Keep the component along the line, reverse the one across it.
                let (x, y) = (p[0] - point[0], p[1] - point[1]);
                let along = x * t[0] + y * t[1];
                [
                    point[0] + 2.0 * along * t[0] - x,
                    point[1] + 2.0 * along * t[1] - y,
                ]
            },
            true,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(mesh: &Mesh) -> f64 {
        (0..mesh.element_count())
            .map(|e| {
                let p = mesh.element_coordinates(e).unwrap();
                0.5 * (0..4)
                    .map(|a| {
                        let (q, r) = (p[a], p[(a + 1) % 4]);
                        q[0] * r[1] - r[0] * q[1]
                    })
                    .sum::<f64>()
            })
            .sum()
    }

    fn all_counter_clockwise(mesh: &Mesh) -> bool {
        (0..mesh.element_count()).all(|e| {
            let p = mesh.element_coordinates(e).unwrap();
            (0..4).all(|a| {
                let (o, q, r) = (p[a], p[(a + 1) % 4], p[(a + 2) % 4]);
                (q[0] - o[0]) * (r[1] - q[1]) - (q[1] - o[1]) * (r[0] - q[0]) > 0.0
            })
        })
    }

    fn plate() -> Mesh {
        let mut mesh = Mesh::mapped(
            5,
            3,
            |s| [2.0 * s, 0.1 * s * s],
            |s| [2.0 * s, 1.0 + 0.2 * s],
        )
        .unwrap();
        mesh.add_node_set("pin", vec![7, 3]).unwrap();
        let bottom: Vec<[usize; 2]> = (0..5).map(|i| [i, i + 1]).collect();
        mesh.add_edge_set("base", bottom).unwrap();
        mesh
    }

    fn close(a: &Mesh, b: &Mesh, tolerance: f64) -> bool {
        a.nodes()
            .iter()
            .zip(b.nodes())
            .all(|(p, q)| (p[0] - q[0]).abs() <= tolerance && (p[1] - q[1]).abs() <= tolerance)
    }

    #[test]
    fn areas_and_orientation() {
        let mesh = plate();
        let a = area(&mesh);
        let checks = [
            (mesh.translated([3.0, -1.0]).unwrap(), 1.0),
            (mesh.rotated(0.7, [1.0, 2.0]).unwrap(), 1.0),
            (mesh.scaled(-2.5).unwrap(), 6.25),
            (mesh.stretched([2.0, 0.5]).unwrap(), 1.0),
            (mesh.stretched([-2.0, 3.0]).unwrap(), 6.0),
            (mesh.mirrored([1.0, 1.0], [1.0, 2.0]).unwrap(), 1.0),
        ];
        for (moved, ratio) in checks {
            assert!((area(&moved) - ratio * a).abs() <= 1e-13 * ratio * a);
            assert!(all_counter_clockwise(&moved));
            assert_eq!(moved.node_count(), mesh.node_count());
            assert_eq!(moved.node_set("pin"), Some(&[7, 3][..]));
            assert_eq!(moved.node_set("left"), mesh.node_set("left"));
        }
    }

    #[test]
    fn structured_size_and_edge_sets() {
        let mesh = plate();
        assert_eq!(
            mesh.rotated(1.0, [0.0, 0.0]).unwrap().structured_size(),
            Some((5, 3))
        );
        assert_eq!(mesh.scaled(3.0).unwrap().structured_size(), Some((5, 3)));
        assert_eq!(
            mesh.translated([1.0, 0.0]).unwrap().edge_set("base"),
            mesh.edge_set("base")
        );
        let image = mesh.mirrored([0.0, 0.0], [1.0, 0.0]).unwrap();
        assert_eq!(image.structured_size(), None);
        let reversed: Vec<[usize; 2]> = (0..5).rev().map(|i| [i + 1, i]).collect();
        assert_eq!(image.edge_set("base"), Some(&reversed[..]));
        // The reversed edges are boundary edges of the image, body on the left.
        let boundary = image.boundary_edges();
        assert!(reversed.iter().all(|e| boundary.contains(e)));
        assert_eq!(mesh.stretched([-1.0, 1.0]).unwrap().structured_size(), None);
    }

    #[test]
    fn round_trips() {
        let mesh = plate();
        let back = mesh
            .rotated(0.9, [0.3, -0.2])
            .unwrap()
            .rotated(-0.9, [0.3, -0.2])
            .unwrap();
        assert!(close(&mesh, &back, 1e-14));
        let back = mesh
            .translated([1e3, -2.0])
            .unwrap()
            .translated([-1e3, 2.0])
            .unwrap();
        assert!(close(&mesh, &back, 1e-12));
        let twice = mesh
            .mirrored([0.5, 0.0], [1.0, 1.0])
            .unwrap()
            .mirrored([0.5, 0.0], [1.0, 1.0])
            .unwrap();
        assert!(close(&mesh, &twice, 1e-14));
        assert_eq!(twice.elements(), mesh.elements());
        assert_eq!(twice.edge_set("base"), mesh.edge_set("base"));
        let s = mesh.scaled(0.25).unwrap().scaled(4.0).unwrap();
        assert!(close(&mesh, &s, 0.0));
        assert_eq!(s.characteristic_length(), mesh.characteristic_length());
    }

    #[test]
    fn invalid_arguments() {
        let mesh = plate();
        let invalid =
            |r: Result<Mesh, MeshError>| matches!(r, Err(MeshError::InvalidTransform { .. }));
        assert!(invalid(mesh.translated([f64::NAN, 0.0])));
        assert!(invalid(mesh.rotated(f64::INFINITY, [0.0, 0.0])));
        assert!(invalid(mesh.rotated(1.0, [0.0, f64::NAN])));
        assert!(invalid(mesh.scaled(0.0)));
        assert!(invalid(mesh.scaled(f64::NAN)));
        assert!(invalid(mesh.stretched([1.0, -0.0])));
        assert!(invalid(mesh.mirrored([0.0, 0.0], [0.0, 0.0])));
        assert!(invalid(mesh.mirrored([0.0, 0.0], [f64::MAX, f64::MAX])));
        assert!(invalid(mesh.mirrored([f64::NAN, 0.0], [1.0, 0.0])));
        // A factor so small that the elements underflow is a validation error.
        assert!(matches!(
            mesh.scaled(1e-320),
            Err(MeshError::InvertedElement { .. })
        ));
    }
}
