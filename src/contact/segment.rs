//! Surface contacts: the geometry of a slave chain against a master chain,
//! recomputed on the current configuration at every step.
//!
//! # Node-to-segment rows
//!
//! Each slave node `s` is a pair. Its counterpart is the closest point
//! `x_m = (1 - xi) x_a + xi x_b` of the master chain's segments `a -> b`
//! in the current configuration `X + U1`; with the segment's outward
//! normal `n = (b - a)` turned by -90 degrees (the master body lies to the
//! left of `a -> b`),
//!
//! ```text
//! gap0 = n . (x_s - x_m)
//! Dn row = +n on s,  -(1 - xi) n on a,  -xi n on b      (Dt: t = (n_y, -n_x))
//! ```
//!
//! (entries with a zero coefficient are left out, so a slave node on a
//! master node gives the node-to-node row).
//!
//! - **Search radius** `R`: the longest segment of either chain in the
//!   reference configuration. Only master segments within `R` of the slave
//!   node are candidates ([`SegmentGrid`]); a slave node farther than `R`
//!   from the master chain is *inactive*: not in contact, no row, never in
//!   the LCP. Its gap is reported as `+inf`. (A node cannot cross `R`, one
//!   element, within one step in a resolved simulation.)
//! - **Beyond the ends** of the master chain the closest point would be an
//!   end node while the slave node projects outside the segment: such a
//!   node is inactive (not in contact). A projection outside by at most
//!   [`END_TOLERANCE`] of the segment's length still counts as on it, so
//!   that a slave node on the master's end node (matched corners, strained
//!   alike) does not flicker in and out of contact with round-off.
//! - **Convex corner** (the slave node projects outside both segments at
//!   an interior master node `v`): the closest point is `v` itself
//!   (`xi = 0` or `1`, a row on `v` only) and the normal is the normalized
//!   **average** of the two segments' normals. The direction from `v` to
//!   the slave node is not used: it is undefined when the node touches `v`
//!   and flips when it penetrates, while the average is fixed by the master
//!   and continuous as the node passes from one segment to the next.
//! - **Concave corner** (the node projects inside both segments): the
//!   closer of the two segments is taken.

use super::mortar::MortarRows;
use super::search::SegmentGrid;
use super::vector::CANCELLED_NORMALS;
use super::{Friction, NodeDofs, SurfaceMethod};

/// A projection outside a master chain's end segment by at most this
/// fraction of the segment's length counts as on the segment.
pub const END_TOLERANCE: f64 = 1e-3;

/// A surface contact as the contact set receives it: two resolved chains
/// (ordered counterclockwise) of two bodies.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SurfacePairing {
    pub(crate) slave_body: usize,
    pub(crate) slave: Vec<usize>,
    pub(crate) master_body: usize,
    pub(crate) master: Vec<usize>,
    pub(crate) friction: Friction,
    pub(crate) method: SurfaceMethod,
}

/// Where a slave node touches the master chain: the segment `a -> b`
/// (master chain nodes `segment`, `segment + 1`), the local coordinate
/// `xi` of the closest point, the normal and the gap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MasterPoint {
    /// The segment, by its first node's position in the master chain.
    pub segment: usize,
    /// `0` at the segment's first node, `1` at its second.
    pub xi: f64,
    /// Unit normal, out of the master body.
    pub normal: [f64; 2],
    /// `n . (x_s - x_m)`.
    pub gap: f64,
}

/// The outward normal of the segment `a -> b` (body on the left).
fn segment_normal(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l = d[0].hypot(d[1]);
    [d[1] / l, -d[0] / l]
}

/// The closest point of the master chain `master` to `p` among the
/// `candidates` segments, by the rules of the [module docs](self); `None`
/// if the node is not in contact (farther than `radius`, or beyond an
/// end of the chain).
pub(crate) fn closest_point(
    p: [f64; 2],
    master: &[[f64; 2]],
    candidates: &[usize],
    radius: f64,
) -> Option<MasterPoint> {
    let mut best: Option<(usize, f64, f64)> = None; // (segment, raw xi, distance)
    for &s in candidates {
        let (a, b) = (master[s], master[s + 1]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let l2 = d[0] * d[0] + d[1] * d[1];
        let raw = ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2;
        let t = raw.clamp(0.0, 1.0);
        let q = [a[0] + t * d[0], a[1] + t * d[1]];
        let dist = (p[0] - q[0]).hypot(p[1] - q[1]);
        // Ties (a vertex shared by two segments): prefer the projection
        // inside its segment.
        let inside = (0.0..=1.0).contains(&raw);
        let better = match best {
            None => true,
            Some((bs, braw, bd)) => {
                dist < bd
                    || (dist == bd && inside && !(0.0..=1.0).contains(&braw))
                    || (dist == bd && inside == (0.0..=1.0).contains(&braw) && s < bs)
            }
        };
        if better {
            best = Some((s, raw, dist));
        }
    }
    let (s, raw, dist) = best?;
    if dist > radius {
        return None;
    }
    let segments = master.len() - 1;
    let normal_of = |s: usize| segment_normal(master[s], master[s + 1]);
    let on_segment = |xi: f64, normal: [f64; 2], vertex: [f64; 2]| MasterPoint {
        segment: s,
        xi,
        normal,
        gap: normal[0] * (p[0] - vertex[0]) + normal[1] * (p[1] - vertex[1]),
    };
    if (0.0..=1.0).contains(&raw) {
        let n = normal_of(s);
        return Some(on_segment(raw, n, master[s]));
    }
    let at_end = if raw < 0.0 { 0.0 } else { 1.0 };
    let vertex = s + at_end as usize;
    let neighbour = if raw < 0.0 {
        s.checked_sub(1)
    } else {
        (s + 1 < segments).then_some(s + 1)
    };
    match neighbour {
        None => {
            // Beyond an end of the chain.
            let outside = if raw < 0.0 { -raw } else { raw - 1.0 };
            (outside <= END_TOLERANCE).then(|| on_segment(at_end, normal_of(s), master[s]))
        }
        Some(other) => {
            // Convex corner: the vertex, with the averaged normal.
            let (n1, n2) = (normal_of(s), normal_of(other));
            let sum = [n1[0] + n2[0], n1[1] + n2[1]];
            let l = sum[0].hypot(sum[1]);
            // Two unit normals cancel only at a corner that folds back.
            let n = if l > CANCELLED_NORMALS {
                [sum[0] / l, sum[1] / l]
            } else {
                n1
            };
            Some(on_segment(at_end, n, master[vertex]))
        }
    }
}

/// A surface contact's data inside the contact set.
#[derive(Clone, Debug)]
pub(crate) struct SurfaceGeometry {
    pub(crate) pairing: SurfacePairing,
    pub(crate) slave_dofs: Vec<NodeDofs>,
    pub(crate) master_dofs: Vec<NodeDofs>,
    /// Contact-DOF positions (x, y) of each master chain node.
    pub(crate) master_local: Vec<[Option<usize>; 2]>,
    /// The first pair (slave node 0); the slave nodes are consecutive pairs.
    pub(crate) first_pair: usize,
    slave_x: Vec<[f64; 2]>,
    master_x: Vec<[f64; 2]>,
    grid: SegmentGrid,
    candidates: Vec<usize>,
    /// Candidate (slave segment, master segment) pairs of the last update
    /// (for the mortar kernel; computed for `Mortar` only).
    pub(crate) segment_pairs: Vec<(usize, usize)>,
    /// Per slave node: where it touches the master, if it does. For a
    /// mortar contact: the master node of largest coefficient of the row
    /// (`xi` 0 or 1), the row's normal and weighted gap.
    pub(crate) points: Vec<Option<MasterPoint>>,
    /// The mortar rows (`Mortar` only), recomputed at every update.
    pub(crate) mortar: Option<MortarRows>,
}

impl SurfaceGeometry {
    pub(crate) fn new(
        pairing: SurfacePairing,
        slave_dofs: Vec<NodeDofs>,
        master_dofs: Vec<NodeDofs>,
        master_local: Vec<[Option<usize>; 2]>,
        first_pair: usize,
    ) -> SurfaceGeometry {
        let longest = |chain: &[NodeDofs]| {
            chain
                .windows(2)
                .map(|w| {
                    let (a, b) = (w[0].reference, w[1].reference);
                    (b[0] - a[0]).hypot(b[1] - a[1])
                })
                .fold(0.0_f64, f64::max)
        };
        let radius = longest(&slave_dofs).max(longest(&master_dofs));
        let (ns, nm) = (slave_dofs.len(), master_dofs.len());
        let segment_pairs = if pairing.method == SurfaceMethod::Mortar {
            Vec::with_capacity(8 * (ns + nm))
        } else {
            Vec::new()
        };
        let mortar = (pairing.method == SurfaceMethod::Mortar).then(|| MortarRows::new(ns, nm));
        SurfaceGeometry {
            mortar,
            pairing,
            slave_x: vec![[0.0; 2]; ns],
            master_x: vec![[0.0; 2]; nm],
            grid: SegmentGrid::new(nm - 1, radius),
            candidates: Vec::with_capacity(nm),
            segment_pairs,
            points: vec![None; ns],
            slave_dofs,
            master_dofs,
            master_local,
            first_pair,
        }
    }

    /// The search radius.
    pub(crate) fn radius(&self) -> f64 {
        self.grid.radius()
    }

    /// The current positions of the slave and master chains' nodes (after
    /// [`update`](Self::update)).
    pub(crate) fn positions(&self) -> (&[[f64; 2]], &[[f64; 2]]) {
        (&self.slave_x, &self.master_x)
    }

    /// The geometric gap of slave node `i` against the master chain on
    /// `X + displacement` (over all DOFs): the signed distance along the
    /// master normal at its closest point, whatever the search radius and
    /// the pair method (`None` beyond the ends of the master chain).
    /// Allocates the master chain's positions: a query, not for the step.
    pub(crate) fn geometric_gap(&self, i: usize, displacement: &[f64]) -> Option<f64> {
        let position = |d: &NodeDofs| {
            [
                d.reference[0] + displacement[d.global[0]],
                d.reference[1] + displacement[d.global[1]],
            ]
        };
        let master: Vec<[f64; 2]> = self.master_dofs.iter().map(position).collect();
        let segments: Vec<usize> = (0..master.len().saturating_sub(1)).collect();
        closest_point(
            position(&self.slave_dofs[i]),
            &master,
            &segments,
            f64::INFINITY,
        )
        .map(|p| p.gap)
    }

    /// Positions on `X + u`, the grid, and every slave node's closest
    /// master point (no allocation).
    pub(crate) fn update(&mut self, displacement: &[f64]) {
        let position = |d: &NodeDofs| {
            [
                d.reference[0] + displacement[d.global[0]],
                d.reference[1] + displacement[d.global[1]],
            ]
        };
        for (x, d) in self.slave_x.iter_mut().zip(&self.slave_dofs) {
            *x = position(d);
        }
        for (x, d) in self.master_x.iter_mut().zip(&self.master_dofs) {
            *x = position(d);
        }
        self.grid.rebuild(&self.master_x);
        let radius = self.grid.radius();
        // Mortar pairs take their points from the mortar rows below: the
        // closest points would be overwritten (they were a third of a
        // mortar contact's update at 1e4 DOFs).
        if self.mortar.is_none() {
            for j in 0..self.slave_x.len() {
                let p = self.slave_x[j];
                self.grid
                    .candidates([p[0], p[1], p[0], p[1]], &mut self.candidates);
                self.points[j] = closest_point(p, &self.master_x, &self.candidates, radius);
            }
        }
        if self.pairing.method == SurfaceMethod::Mortar {
            self.segment_pairs.clear();
            for s in 0..self.slave_x.len() - 1 {
                let (a, b) = (self.slave_x[s], self.slave_x[s + 1]);
                let bbox = [
                    a[0].min(b[0]),
                    a[1].min(b[1]),
                    a[0].max(b[0]),
                    a[1].max(b[1]),
                ];
                self.grid.candidates(bbox, &mut self.candidates);
                self.segment_pairs
                    .extend(self.candidates.iter().map(|&m| (s, m)));
            }
            if let Some(mortar) = &mut self.mortar {
                mortar.compute(&self.slave_x, &self.master_x, &self.segment_pairs);
                let last_segment = self.master_x.len() - 2;
                for (j, point) in self.points.iter_mut().enumerate() {
                    *point = mortar.is_active(j).then(|| {
                        // The master node that carries most of the row
                        // (what pairs.csv and the VTK files name).
                        let (node, _) = mortar.master_coefficients(j).iter().copied().fold(
                            (0, f64::NEG_INFINITY),
                            |best, (l, b)| {
                                if b > best.1 {
                                    (l, b)
                                } else {
                                    best
                                }
                            },
                        );
                        let segment = node.min(last_segment);
                        MasterPoint {
                            segment,
                            xi: if node == segment { 0.0 } else { 1.0 },
                            normal: mortar.normal(j),
                            gap: mortar.gap(j),
                        }
                    });
                }
            }
        }
    }

    /// The reserve of row entries of one pair of this surface contact: the
    /// node-to-segment rows hold three nodes (six entries); a mortar row
    /// holds its slave node and the master nodes under its support, at
    /// most `ceil(2 Ls / hm) + 2` of them for the longest slave segment
    /// `Ls` and the shortest master segment `hm` (reference
    /// configuration), of which twice are reserved (strains, concave
    /// corners covering a slave segment twice), never more than the
    /// master chain. A row that outgrows it is stored all the same, after
    /// one allocation.
    pub(crate) fn row_capacity(&self) -> usize {
        if self.mortar.is_none() {
            return 6;
        }
        fn lengths(chain: &[NodeDofs]) -> impl Iterator<Item = f64> + '_ {
            chain.windows(2).map(|w| {
                let (a, b) = (w[0].reference, w[1].reference);
                (b[0] - a[0]).hypot(b[1] - a[1])
            })
        }
        let longest_slave = lengths(&self.slave_dofs).fold(0.0_f64, f64::max);
        let shortest_master = lengths(&self.master_dofs).fold(f64::INFINITY, f64::min);
        let nm = self.master_dofs.len();
        let reach = (2.0 * longest_slave / shortest_master).ceil();
        let nodes = if reach.is_finite() && reach < nm as f64 {
            (2 * (reach as usize + 2)).min(nm)
        } else {
            nm
        };
        2 * (1 + nodes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A master chain with a flat part and a convex corner.
    #[test]
    fn projections_corners_and_ends() {
        // Body below the chain: walk right to left along its top.
        // Convex corner at (1, 0): segments (2,-1)->(1,0) and (1,0)->(0,0).
        let master = [[2.0, -1.0], [1.0, 0.0], [0.0, 0.0]];
        let all = [0, 1];
        // Above the flat part.
        let p = closest_point([0.5, 0.1], &master, &all, 1.0).unwrap();
        assert_eq!(p.segment, 1);
        assert!((p.xi - 0.5).abs() < 1e-15);
        assert_eq!(p.normal, [0.0, 1.0]);
        assert!((p.gap - 0.1).abs() < 1e-15);
        // Above the corner, in the cone: the vertex, averaged normal.
        let p = closest_point([1.05, 0.1], &master, &all, 1.0).unwrap();
        assert!(p.xi == 0.0 || p.xi == 1.0);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let n = p.normal;
        // The average of (0, 1) and (s, s), normalized.
        let avg = [s, 1.0 + s];
        let l = avg[0].hypot(avg[1]);
        assert!((n[0] - avg[0] / l).abs() < 1e-15 && (n[1] - avg[1] / l).abs() < 1e-15);
        // Beyond the end (left of x = 0): not in contact.
        assert!(closest_point([-0.1, 0.05], &master, &all, 1.0).is_none());
        // Within the end tolerance: on the segment, xi clamped.
        let p = closest_point([-1e-4, 0.05], &master, &all, 1.0).unwrap();
        assert_eq!(p.xi, 1.0);
        // Too far: not in contact.
        assert!(closest_point([0.5, 2.0], &master, &all, 1.0).is_none());
        // Penetrating: negative gap.
        let p = closest_point([0.25, -0.1], &master, &all, 1.0).unwrap();
        assert!((p.gap + 0.1).abs() < 1e-15);
    }

    #[test]
    fn concave_corner_takes_the_closer_segment() {
        // A valley: body below, chain right to left through (1, 0).
        let master = [[2.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        let all = [0, 1];
        let p = closest_point([0.8, 0.3], &master, &all, 2.0).unwrap();
        assert_eq!(p.segment, 1);
        let p = closest_point([1.2, 0.3], &master, &all, 2.0).unwrap();
        assert_eq!(p.segment, 0);
    }
}
