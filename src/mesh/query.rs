//! Geometric and topological queries: nearest nodes, boundary, coincident nodes.

use super::Mesh;

fn distance_sq(p: [f64; 2], q: [f64; 2]) -> f64 {
    let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
    dx * dx + dy * dy
}

impl Mesh {
    /// The node closest to `point` (the lowest-numbered one on ties), by a
    /// linear scan. For a non-finite `point` the answer is some valid node.
    pub fn closest_node(&self, point: [f64; 2]) -> usize {
        let mut best = (0, f64::INFINITY);
        for (n, &p) in self.nodes.iter().enumerate() {
            let d = distance_sq(p, point);
            if d < best.1 {
                best = (n, d);
            }
        }
        best.0
    }

    /// All nodes within distance `radius` of `point` (boundary included), in
    /// increasing order. Empty for a negative or NaN radius.
    pub fn nodes_near(&self, point: [f64; 2], radius: f64) -> Vec<usize> {
        let r2 = radius * radius;
        if radius.is_nan() || radius < 0.0 {
            return Vec::new();
        }
        (0..self.nodes.len())
            .filter(|&n| distance_sq(self.nodes[n], point) <= r2)
            .collect()
    }

    /// The boundary edges: element edges used by exactly one element, each
    /// as `[first, second]` (its end nodes; [`Mesh::edge_middle`] gives the
    /// middle node of a quadratic edge) in its element's counter-clockwise
    /// orientation (so the body lies to the left of `first -> second` and
    /// the outward normal points to the right), ordered by element and then
    /// by local edge (`0-1, 1-2, 2-3, 3-0`).
    pub fn boundary_edges(&self) -> Vec<[usize; 2]> {
        // (min, max, element, local edge) sorted, then runs of length one.
        let mut edges: Vec<(usize, usize, usize, usize)> =
            Vec::with_capacity(4 * self.elements.len());
        for (e, conn) in self.elements.iter().enumerate() {
            let corners = conn.corners();
            let n = corners.len();
            for k in 0..n {
                let (a, b) = (corners[k], corners[(k + 1) % n]);
                edges.push((a.min(b), a.max(b), e, k));
            }
        }
        edges.sort_unstable();
        let mut boundary = Vec::new();
        let mut start = 0;
        while start < edges.len() {
            let mut end = start + 1;
            while end < edges.len()
                && (edges[end].0, edges[end].1) == (edges[start].0, edges[start].1)
            {
                end += 1;
            }
            if end - start == 1 {
                boundary.push((edges[start].2, edges[start].3));
            }
            start = end;
        }
        boundary.sort_unstable();
        boundary
            .into_iter()
            .map(|(e, k)| self.elements[e].edge(k).ends())
            .collect()
    }

    /// Nodes on the boundary (on an edge of [`Mesh::boundary_edges`],
    /// middle nodes of quadratic edges included), in increasing order.
    pub fn boundary_nodes(&self) -> Vec<usize> {
        let mut on = vec![false; self.nodes.len()];
        for [a, b] in self.boundary_edges() {
            on[a] = true;
            on[b] = true;
            if let Some(m) = self.edge_middle(a, b) {
                on[m] = true;
            }
        }
        (0..on.len()).filter(|&n| on[n]).collect()
    }
}

/// Pairs `(node of a, node of b)` of coincident boundary nodes of two meshes,
/// sorted by the node of `a`.
///
/// Two boundary nodes coincide when their distance is at most
/// `relative_tolerance` times the smaller of the two meshes'
/// [`Mesh::characteristic_length`]s. Each boundary node of `a` is paired with
/// the closest boundary node of `b` within that distance, if any; with
/// `relative_tolerance < 0.5` no node of `b` can be claimed twice. A
/// negative or NaN tolerance finds nothing.
///
/// Sorting `b`'s boundary nodes by `x` makes the search `O(n log n)` in the
/// number of boundary nodes.
pub fn coincident_boundary_nodes(
    a: &Mesh,
    b: &Mesh,
    relative_tolerance: f64,
) -> Vec<(usize, usize)> {
    let tol = relative_tolerance * a.characteristic_length().min(b.characteristic_length());
    if tol.is_nan() || tol < 0.0 {
        return Vec::new();
    }
    let tol_sq = tol * tol;
    let mut candidates: Vec<(f64, usize)> = b
        .boundary_nodes()
        .into_iter()
        .map(|n| (b.nodes[n][0], n))
        .collect();
    candidates.sort_unstable_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
    let mut pairs = Vec::new();
    for na in a.boundary_nodes() {
        let p = a.nodes[na];
        let first = candidates.partition_point(|c| c.0 < p[0] - tol);
        let mut best: Option<(usize, f64)> = None;
        for &(x, nb) in &candidates[first..] {
            if x > p[0] + tol {
                break;
            }
            let d = distance_sq(p, b.nodes[nb]);
            if d <= tol_sq && best.is_none_or(|(_, bd)| d < bd) {
                best = Some((nb, d));
            }
        }
        if let Some((nb, _)) = best {
            pairs.push((na, nb));
        }
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundary_of_a_grid() {
        let m = Mesh::rectangle([0.0, 0.0], [3.0, 2.0], 3, 2).unwrap();
        // 12 nodes, only node 5 (1,1) and 6 (2,1) are interior
        assert_eq!(m.boundary_nodes(), vec![0, 1, 2, 3, 4, 7, 8, 9, 10, 11]);
        let edges = m.boundary_edges();
        assert_eq!(edges.len(), 10);
        assert_eq!(edges[0], [0, 1]); // element 0, bottom, counter-clockwise
        assert!(edges.contains(&[4, 0]));
        assert!(edges.contains(&[11, 10]));
    }

    #[test]
    fn nearest_nodes() {
        let m = Mesh::rectangle([0.0, 0.0], [1.0, 1.0], 2, 2).unwrap();
        assert_eq!(m.closest_node([0.49, 0.52]), 4);
        assert_eq!(m.closest_node([9.0, -9.0]), 2);
        assert!(m.closest_node([f64::NAN, 0.0]) < m.node_count());
        assert_eq!(m.nodes_near([0.0, 0.0], 0.5), vec![0, 1, 3]);
        assert!(m.nodes_near([0.0, 0.0], -1.0).is_empty());
        assert!(m.nodes_near([0.0, 0.0], f64::NAN).is_empty());
    }

    #[test]
    fn coincident_nodes_between_rods() {
        let a = Mesh::rectangle([-0.2, 0.0], [0.2, 0.02], 60, 6).unwrap();
        let b = Mesh::rectangle([0.0, 0.0], [0.1, 0.02], 30, 6).unwrap();
        let pairs = coincident_boundary_nodes(&a, &b, 1e-6);
        let expected: Vec<(usize, usize)> = (0..7).map(|j| (j * 61 + 60, j * 31)).collect();
        assert_eq!(pairs, expected);
        assert!(coincident_boundary_nodes(&a, &b, -1.0).is_empty());
        let far = Mesh::rectangle([0.5, 0.0], [0.1, 0.02], 3, 1).unwrap();
        assert!(coincident_boundary_nodes(&a, &far, 1e-6).is_empty());
    }
}
