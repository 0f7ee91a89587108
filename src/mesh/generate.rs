//! Structured mesh generators.

use super::{Element, Mesh, MeshError};

/// Check the divisions of a structured grid and return its node and element
/// counts: both at least one, and every count (including the 64-entry
/// element scatter map of assembly) representable.
fn divisions(nx: usize, ny: usize) -> Result<(usize, usize), MeshError> {
    let invalid = MeshError::InvalidDivisions { nx, ny };
    if nx == 0 || ny == 0 {
        return Err(invalid);
    }
    let node_count = nx
        .checked_add(1)
        .zip(ny.checked_add(1))
        .and_then(|(a, b)| a.checked_mul(b))
        .filter(|n| n.checked_mul(2 * std::mem::size_of::<[f64; 2]>()).is_some());
    let element_count = nx.checked_mul(ny).filter(|n| n.checked_mul(64).is_some());
    node_count.zip(element_count).ok_or(invalid)
}

/// A vector with room for `n` items, or `InvalidDivisions` if that much
/// memory cannot be had (instead of aborting).
fn reserve<T>(n: usize, nx: usize, ny: usize) -> Result<Vec<T>, MeshError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| MeshError::InvalidDivisions { nx, ny })?;
    Ok(v)
}

/// The structured `nx x ny` grid whose node `(i, j)` is at `position(i, j)`
/// (see [`Mesh::structured`]).
fn structured(
    nx: usize,
    ny: usize,
    mut position: impl FnMut(usize, usize) -> [f64; 2],
) -> Result<Mesh, MeshError> {
    let (node_count, element_count) = divisions(nx, ny)?;
    let mut nodes = reserve(node_count, nx, ny)?;
    for j in 0..=ny {
        for i in 0..=nx {
            nodes.push(position(i, j));
        }
    }
    let row = nx + 1;
    let mut elements = reserve(element_count, nx, ny)?;
    for j in 0..ny {
        for i in 0..nx {
            let n0 = j * row + i;
            elements.push(Element::quadrilateral([n0, n0 + 1, n0 + row + 1, n0 + row]));
        }
    }
    Mesh::validated(nodes, elements, Some((nx, ny)))
}

/// `k / n` as a fraction that is exactly 0 at `k = 0` and exactly 1 at `k = n`.
fn fraction(k: usize, n: usize) -> f64 {
    k as f64 / n as f64
}

impl Mesh {
    /// A structured `nx x ny` mesh whose node `(i, j)`, `0 <= i <= nx`,
    /// `0 <= j <= ny`, sits at `position(i, j)` and is number
    /// `j (nx + 1) + i`; element `(i, j)` is number `j nx + i` with corners
    /// `(i, j), (i+1, j), (i+1, j+1), (i, j+1)`.
    ///
    /// This is the generator behind [`Mesh::rectangle`] and [`Mesh::mapped`],
    /// for grids whose node positions are best written directly (a formula
    /// in `i` and `j` gives exactly the coordinates it computes, where an
    /// interpolation between curves would round differently). `position` is
    /// called once per node, row by row from `j = 0`; `i` must increase to
    /// the right and `j` upwards so that the elements are counter-clockwise.
    /// The mesh is structured: [`Mesh::structured_node`], [`Mesh::edge_nodes`]
    /// and the four edge node sets are available.
    ///
    /// ```
    /// use contact2d::mesh::{Edge, Mesh};
    /// # fn main() -> Result<(), contact2d::mesh::MeshError> {
    /// let h = 0.1 / 30.0;
    /// // Rod 2 of Example 1: square elements of side h, nodes at multiples of h.
    /// let rod = Mesh::structured(30, 6, |i, j| [i as f64 * h, j as f64 * h])?;
    /// assert_eq!(rod.nodes()[rod.structured_node(3, 2).unwrap()], [3.0 * h, 2.0 * h]);
    /// assert_eq!(rod.edge_nodes(Edge::Left)?, (0..7).map(|j| 31 * j).collect::<Vec<_>>());
    /// # Ok(()) }
    /// ```
    ///
    /// # Errors
    /// [`MeshError::InvalidDivisions`] if `nx` or `ny` is zero (or the mesh
    /// is too large to count or allocate), [`MeshError::NonFiniteCoordinate`]
    /// if a position is NaN or infinite, [`MeshError::InvertedElement`] if
    /// the positions make an element clockwise or degenerate.
    pub fn structured(
        nx: usize,
        ny: usize,
        position: impl FnMut(usize, usize) -> [f64; 2],
    ) -> Result<Mesh, MeshError> {
        structured(nx, ny, position)
    }

    /// A structured `nx x ny` mesh of the rectangle
    /// `[x0, x0 + width] x [y0, y0 + height]`, `origin = (x0, y0)`,
    /// `size = (width, height)`. Node `(i, j)` sits at
    /// `(x0 + width i/nx, y0 + height j/ny)` and is number `j (nx + 1) + i`;
    /// the far edges land exactly on `x0 + width` and `y0 + height`.
    ///
    /// ```
    /// use contact2d::mesh::{Edge, Mesh};
    /// # fn main() -> Result<(), contact2d::mesh::MeshError> {
    /// let plate = Mesh::rectangle([0.0, 0.0], [0.08, 0.04], 16, 8)?; // Example 2
    /// assert_eq!((plate.node_count(), plate.element_count()), (153, 128));
    /// assert_eq!(plate.edge_nodes(Edge::Bottom)?.len(), 17);
    /// assert_eq!(plate.nodes()[plate.structured_node(8, 0).unwrap()], [0.04, 0.0]); // point A
    /// # Ok(()) }
    /// ```
    ///
    /// # Errors
    /// [`MeshError::InvalidDivisions`] if `nx` or `ny` is zero (or the mesh
    /// is too large to count or allocate), [`MeshError::InvalidRectangle`] unless the origin is
    /// finite and the size finite and positive.
    pub fn rectangle(
        origin: [f64; 2],
        size: [f64; 2],
        nx: usize,
        ny: usize,
    ) -> Result<Mesh, MeshError> {
        let finite = origin.iter().all(|v| v.is_finite());
        let positive = size.iter().all(|v| v.is_finite() && *v > 0.0);
        let far = [origin[0] + size[0], origin[1] + size[1]];
        if !(finite && positive && far.iter().all(|v| v.is_finite())) {
            return Err(MeshError::InvalidRectangle { origin, size });
        }
        divisions(nx, ny)?;
        structured(nx, ny, |i, j| {
            let x = if i == nx {
                far[0]
            } else {
                origin[0] + size[0] * fraction(i, nx)
            };
            let y = if j == ny {
                far[1]
            } else {
                origin[1] + size[1] * fraction(j, ny)
            };
            [x, y]
        })
    }

    /// A structured `nx x ny` mesh of the region between two curves
    /// parameterised by `s` in `[0, 1]`: node `(i, j)` sits at
    ///
    /// ```text
    /// (1 - j/ny) bottom(i/nx) + (j/ny) top(i/nx)
    /// ```
    ///
    /// and is number `j (nx + 1) + i`. Each curve is evaluated once per
    /// `i`. The curves should run left to right (increasing `s` moves
    /// counter-clockwise along the bottom) and must not cross, otherwise
    /// elements come out inverted.
    ///
    /// Example 3's plate, an arc of radius 0.25 at the bottom and the line
    /// `y = 0.1` at the top:
    ///
    /// ```
    /// use contact2d::mesh::Mesh;
    /// # fn main() -> Result<(), contact2d::mesh::MeshError> {
    /// let x = |s: f64| -0.05 + 0.1 * s;
    /// let arc = |x: f64| 0.25 - (0.0625 - x * x).sqrt();
    /// let plate = Mesh::mapped(8, 8, |s| [x(s), arc(x(s))], |s| [x(s), 0.1])?;
    /// assert_eq!(plate.nodes()[4], [0.0, 0.0]);              // bottom node 5, the lowest
    /// assert!((plate.nodes()[0][1] - 0.00505).abs() < 1e-5); // corners 5.05 mm up
    /// # Ok(()) }
    /// ```
    ///
    /// # Errors
    /// [`MeshError::InvalidDivisions`] if `nx` or `ny` is zero (or the mesh
    /// is too large to allocate), [`MeshError::NonFiniteCoordinate`] if a curve returns NaN or infinity,
    /// [`MeshError::InvertedElement`] if the curves cross or run right to
    /// left.
    pub fn mapped(
        nx: usize,
        ny: usize,
        bottom: impl Fn(f64) -> [f64; 2],
        top: impl Fn(f64) -> [f64; 2],
    ) -> Result<Mesh, MeshError> {
        divisions(nx, ny)?;
        let mut ends: Vec<([f64; 2], [f64; 2])> = reserve(nx + 1, nx, ny)?;
        for i in 0..=nx {
            let s = fraction(i, nx);
            ends.push((bottom(s), top(s)));
        }
        structured(nx, ny, |i, j| {
            let (b, t) = ends[i];
            if j == 0 {
                b
            } else if j == ny {
                t
            } else {
                let r = fraction(j, ny);
                [(1.0 - r) * b[0] + r * t[0], (1.0 - r) * b[1] + r * t[1]]
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Edge;

    #[test]
    fn rectangle_numbering_and_edges() {
        let m = Mesh::rectangle([-0.2, 0.0], [0.2, 0.02], 60, 6).unwrap();
        assert_eq!(m.node_count(), 61 * 7);
        assert_eq!(m.element_count(), 360);
        assert_eq!(m.structured_size(), Some((60, 6)));
        assert_eq!(m.structured_node(60, 6), Some(6 * 61 + 60));
        assert_eq!(m.structured_node(61, 0), None);
        let right = m.edge_nodes(Edge::Right).unwrap();
        assert!(right.iter().all(|&n| m.nodes()[n][0] == 0.0));
        assert_eq!(m.nodes()[right[6]], [0.0, 0.02]);
        let h = 0.1 / 30.0;
        for (n, p) in m.nodes().iter().enumerate() {
            let i = n % 61;
            assert!((p[0] - (i as f64 - 60.0) * h).abs() < 1e-15);
        }
        assert_eq!(m.elements()[61], [62, 63, 124, 123]);
        assert_eq!(
            m.node_set("left"),
            Some(&m.edge_nodes(Edge::Left).unwrap()[..])
        );
        assert_eq!(
            m.edge_nodes(Edge::Top).unwrap(),
            (6 * 61..7 * 61).collect::<Vec<_>>()
        );
    }

    #[test]
    fn generator_errors() {
        assert_eq!(
            Mesh::rectangle([0.0, 0.0], [1.0, 1.0], 0, 3).unwrap_err(),
            MeshError::InvalidDivisions { nx: 0, ny: 3 }
        );
        assert!(matches!(
            Mesh::rectangle([0.0, 0.0], [-1.0, 1.0], 2, 3),
            Err(MeshError::InvalidRectangle { .. })
        ));
        assert!(matches!(
            Mesh::rectangle([f64::NAN, 0.0], [1.0, 1.0], 2, 3),
            Err(MeshError::InvalidRectangle { .. })
        ));
        assert!(matches!(
            Mesh::rectangle([0.0, 0.0], [1.0, 1.0], usize::MAX, 3),
            Err(MeshError::InvalidDivisions { .. })
        ));
        assert!(matches!(
            Mesh::mapped(usize::MAX, 1, |s| [s, 0.0], |s| [s, 1.0]),
            Err(MeshError::InvalidDivisions { .. })
        ));
        // representable but far too large to allocate
        assert!(matches!(
            Mesh::rectangle([0.0, 0.0], [1.0, 1.0], 1 << 36, 1 << 20),
            Err(MeshError::InvalidDivisions { .. })
        ));
        assert!(matches!(
            Mesh::mapped(4, 0, |s| [s, 0.0], |s| [s, 1.0]),
            Err(MeshError::InvalidDivisions { .. })
        ));
        // top below bottom: inverted
        assert!(matches!(
            Mesh::mapped(4, 2, |s| [s, 1.0], |s| [s, 0.0]),
            Err(MeshError::InvertedElement { element: 0, .. })
        ));
        // right to left: inverted
        assert!(matches!(
            Mesh::mapped(4, 2, |s| [1.0 - s, 0.0], |s| [1.0 - s, 1.0]),
            Err(MeshError::InvertedElement { .. })
        ));
        assert!(matches!(
            Mesh::mapped(4, 2, |s| [s, f64::NAN], |s| [s, 1.0]),
            Err(MeshError::NonFiniteCoordinate { node: 0 })
        ));
    }

    #[test]
    fn mapped_mesh_matches_example_three() {
        let xs = |s: f64| -0.05 + 0.1 * s;
        let arc = |x: f64| 0.25 - (0.0625 - x * x).sqrt();
        let m = Mesh::mapped(8, 8, |s| [xs(s), arc(xs(s))], |s| [xs(s), 0.1]).unwrap();
        for j in 0..=8 {
            for i in 0..=8 {
                let p = m.nodes()[m.structured_node(i, j).unwrap()];
                let x = -0.05 + 0.0125 * i as f64;
                let r = j as f64 / 8.0;
                let y = (1.0 - r) * arc(x) + r * 0.1;
                assert!((p[0] - x).abs() < 1e-15 && (p[1] - y).abs() < 1e-15);
            }
        }
    }
}
