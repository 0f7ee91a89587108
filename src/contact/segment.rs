//! Surface contacts: the geometry of a slave chain against a master chain,
//! recomputed on the current configuration at every step.
//!
//! # Segments
//!
//! A chain is a list of boundary nodes ordered with its body on the left.
//! On a linear mesh (T3, Q4) its segments are **straight**: segment `k`
//! joins chain nodes `k` and `k + 1`, `x(xi) = (1 - xi) x_a + xi x_b`. On
//! a quadratic mesh (T6, Q8, Q9) the chain lists each edge's middle node
//! between its corners, and segment `k` is the **curved** three-node
//! segment of chain nodes `2k` (corner `a`), `2k + 1` (middle `m`) and
//! `2k + 2` (corner `b`), the element edge itself:
//!
//! ```text
//! x(xi) = N_a x_a + N_m x_m + N_b x_b,   xi in [0, 1],
//! N_a = (1 - xi)(1 - 2 xi),  N_m = 4 xi (1 - xi),  N_b = xi (2 xi - 1)
//! ```
//!
//! Either way the outward normal at `xi` is the tangent `x'(xi)` turned by
//! -90 degrees and normalized. [`Segment`] is this geometry, shared by the
//! contact search (bounding boxes), the node-to-segment rows, the mortar
//! integrals and the build's facing and penetration checks.
//!
//! # Node-to-segment rows
//!
//! Each slave node `s` (middle nodes included) is a pair. Its counterpart
//! is the closest point `x_m = x(xi)` of the master chain's segments in
//! the current configuration `X + U1`; with the master's outward normal
//! `n` there,
//!
//! ```text
//! gap0 = n . (x_s - x_m)
//! Dn row = +n on s,  -N_k(xi) n on the segment's nodes k      (Dt: t = (n_y, -n_x))
//! ```
//!
//! (for a straight segment `-(1 - xi) n` on `a` and `-xi n` on `b`;
//! entries with a zero coefficient are left out, so a slave node on a
//! master node gives the node-to-node row).
//!
//! - **Projection onto a curved segment**: the stationary points of the
//!   squared distance, the roots of the cubic
//!   `f(xi) = (x(xi) - x_s) . x'(xi)`. Its derivative is a quadratic, so
//!   the roots of `f'` split `[0, 1]` into pieces on which `f` is
//!   monotone; on each piece where `f` rises through zero (a minimum of the
//!   distance) Newton's method converges, safeguarded by bisection of the
//!   bracket, to a relative tolerance in `xi`. The closest of these minima
//!   and the two ends is the projection (exact to round-off for a node on
//!   the curve). A projection clamped at an end is extrapolated by one
//!   Newton step from it, `raw = xi_end - f(xi_end) / |x'(xi_end)|^2`,
//!   which for a straight segment is the usual orthogonal projection.
//! - **Search radius** `R`: the longest segment (between its end nodes) of
//!   either chain in the reference configuration. Only master segments
//!   within `R` of the slave node are candidates (the `search` module's grid); a
//!   slave node farther than `R` from the master chain is *inactive*: not
//!   in contact, no row, never in the LCP. Its gap is reported as `+inf`.
//!   (A node cannot cross `R`, one element, within one step in a resolved
//!   simulation.)
//! - **Beyond the ends** of the master chain the closest point would be an
//!   end node while the slave node projects outside the segment: such a
//!   node is inactive (not in contact). A projection outside by at most
//!   [`END_TOLERANCE`] of the segment's parameter still counts as on it, so
//!   that a slave node on the master's end node (matched corners, strained
//!   alike) does not flicker in and out of contact with round-off.
//! - **Convex corner** (the slave node projects outside both segments at
//!   an interior master node `v`): the closest point is `v` itself
//!   (`xi = 0` or `1`, a row on `v` only) and the normal is the normalized
//!   **average** of the two segments' normals at `v`. The direction from
//!   `v` to the slave node is not used: it is undefined when the node
//!   touches `v` and flips when it penetrates, while the average is fixed
//!   by the master and continuous as the node passes from one segment to
//!   the next.
//! - **Concave corner** (the node projects inside both segments): the
//!   closer of the two segments is taken.

use super::vector::{dot, sub, CANCELLED_NORMALS};

/// A projection outside a master chain's end segment by at most this
/// fraction of the segment's parameter range (its length, for a straight
/// segment) counts as on the segment.
pub const END_TOLERANCE: f64 = 1e-3;

/// How a chain's segments are interpolated: straight two-node segments
/// (linear meshes) or curved three-node ones (quadratic meshes: corner,
/// middle, corner).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SegmentKind {
    /// Chain nodes `k`, `k + 1`.
    Straight,
    /// Chain nodes `2k`, `2k + 1` (the middle), `2k + 2`.
    Curved,
}

impl SegmentKind {
    /// The segments of a mesh of this order (1 or 2).
    pub(crate) fn of_order(order: usize) -> SegmentKind {
        if order > 1 {
            SegmentKind::Curved
        } else {
            SegmentKind::Straight
        }
    }

    /// The chain positions between one segment's first node and the next
    /// segment's: 1 or 2.
    pub(crate) fn stride(self) -> usize {
        match self {
            SegmentKind::Straight => 1,
            SegmentKind::Curved => 2,
        }
    }

    /// The number of nodes of a segment: 2 or 3.
    pub(crate) fn node_count(self) -> usize {
        self.stride() + 1
    }

    /// The number of segments of a chain of `nodes` nodes.
    pub(crate) fn segment_count(self, nodes: usize) -> usize {
        nodes.saturating_sub(1) / self.stride()
    }
}

/// One segment of a chain in the current configuration (see the
/// [module docs](self)); `xi in [0, 1]` runs from its first node to its
/// last.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Segment {
    /// `a -> b`.
    Straight([f64; 2], [f64; 2]),
    /// `a -> b` through the middle node `m`: `[a, m, b]`.
    Curved([[f64; 2]; 3]),
}

/// Where a point projects onto a segment: the parameter `raw` (outside
/// `[0, 1]` when the projection falls beyond an end), the closest point's
/// parameter `xi` (`raw` clamped) and the distance to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SegmentProjection {
    pub(crate) raw: f64,
    pub(crate) xi: f64,
    pub(crate) distance: f64,
}

impl Segment {
    /// Segment `k` of the chain `positions` of the given kind.
    pub(crate) fn of_chain(positions: &[[f64; 2]], kind: SegmentKind, k: usize) -> Segment {
        match kind {
            SegmentKind::Straight => Segment::Straight(positions[k], positions[k + 1]),
            SegmentKind::Curved => {
                Segment::Curved([positions[2 * k], positions[2 * k + 1], positions[2 * k + 2]])
            }
        }
    }

    /// The first and last nodes.
    pub(crate) fn ends(&self) -> [[f64; 2]; 2] {
        match *self {
            Segment::Straight(a, b) => [a, b],
            Segment::Curved([a, _, b]) => [a, b],
        }
    }

    /// The power form `x(xi) = c0 + c1 xi + c2 xi^2`.
    fn power_form(&self) -> [[f64; 2]; 3] {
        match *self {
            Segment::Straight(a, b) => [a, sub(b, a), [0.0, 0.0]],
            Segment::Curved([a, m, b]) => [
                a,
                [
                    4.0 * m[0] - 3.0 * a[0] - b[0],
                    4.0 * m[1] - 3.0 * a[1] - b[1],
                ],
                [
                    2.0 * (a[0] + b[0] - 2.0 * m[0]),
                    2.0 * (a[1] + b[1] - 2.0 * m[1]),
                ],
            ],
        }
    }

    /// The shape functions at `xi` (the first [`SegmentKind::node_count`]
    /// entries are used).
    pub(crate) fn shape_functions(&self, xi: f64) -> [f64; 3] {
        match self {
            Segment::Straight(..) => [1.0 - xi, xi, 0.0],
            Segment::Curved(_) => [
                (1.0 - xi) * (1.0 - 2.0 * xi),
                4.0 * xi * (1.0 - xi),
                xi * (2.0 * xi - 1.0),
            ],
        }
    }

    /// The integral of shape function `k` over the segment,
    /// `int_0^1 N_k |x'(xi)| dxi`, by the 3-point Gauss rule (exact for a
    /// straight-sided segment: `L / 6`, `2 L / 3`, `L / 6` for a curved
    /// one's nodes, `L / 2` each for a straight one's).
    pub(crate) fn shape_integral(&self, k: usize) -> f64 {
        const GAUSS_3: [(f64, f64); 3] = [
            (-0.774_596_669_241_483_4, 5.0 / 9.0),
            (0.0, 8.0 / 9.0),
            (0.774_596_669_241_483_4, 5.0 / 9.0),
        ];
        GAUSS_3
            .iter()
            .map(|&(g, w)| {
                let xi = 0.5 * (1.0 + g);
                let t = self.tangent(xi);
                0.5 * w * t[0].hypot(t[1]) * self.shape_functions(xi)[k]
            })
            .sum()
    }

    /// The point at `xi`.
    pub(crate) fn point(&self, xi: f64) -> [f64; 2] {
        let [c0, c1, c2] = self.power_form();
        [
            c0[0] + xi * (c1[0] + xi * c2[0]),
            c0[1] + xi * (c1[1] + xi * c2[1]),
        ]
    }

    /// The tangent `dx / dxi` at `xi` (not normalized).
    pub(crate) fn tangent(&self, xi: f64) -> [f64; 2] {
        let [_, c1, c2] = self.power_form();
        [c1[0] + 2.0 * xi * c2[0], c1[1] + 2.0 * xi * c2[1]]
    }

    /// The outward unit normal at `xi` (the tangent turned by -90
    /// degrees; the body lies on the left).
    pub(crate) fn normal(&self, xi: f64) -> [f64; 2] {
        match *self {
            Segment::Straight(a, b) => segment_normal(a, b),
            Segment::Curved(_) => {
                let d = self.tangent(xi);
                let l = d[0].hypot(d[1]);
                [d[1] / l, -d[0] / l]
            }
        }
    }

    /// The distance between the end nodes.
    pub(crate) fn chord_length(&self) -> f64 {
        let [a, b] = self.ends();
        (b[0] - a[0]).hypot(b[1] - a[1])
    }

    /// A box `[xmin, ymin, xmax, ymax]` holding the whole segment: for a
    /// curved one its ends and the extreme of each coordinate inside.
    pub(crate) fn bounding_box(&self) -> [f64; 4] {
        match *self {
            Segment::Straight(a, b) => [
                a[0].min(b[0]),
                a[1].min(b[1]),
                a[0].max(b[0]),
                a[1].max(b[1]),
            ],
            Segment::Curved([a, _, b]) => {
                let mut bbox = [
                    a[0].min(b[0]),
                    a[1].min(b[1]),
                    a[0].max(b[0]),
                    a[1].max(b[1]),
                ];
                let [c0, c1, c2] = self.power_form();
                for c in 0..2 {
                    if c2[c] != 0.0 {
                        let xi = -c1[c] / (2.0 * c2[c]);
                        if xi > 0.0 && xi < 1.0 {
                            let v = c0[c] + xi * (c1[c] + xi * c2[c]);
                            bbox[c] = bbox[c].min(v);
                            bbox[c + 2] = bbox[c + 2].max(v);
                        }
                    }
                }
                bbox
            }
        }
    }

    /// The closest point to `p` (see the [module docs](self)).
    pub(crate) fn project(&self, p: [f64; 2]) -> SegmentProjection {
        match *self {
            Segment::Straight(a, b) => {
                let d = [b[0] - a[0], b[1] - a[1]];
                let l2 = d[0] * d[0] + d[1] * d[1];
                let raw = ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2;
                let t = raw.clamp(0.0, 1.0);
                let q = [a[0] + t * d[0], a[1] + t * d[1]];
                SegmentProjection {
                    raw,
                    xi: t,
                    distance: (p[0] - q[0]).hypot(p[1] - q[1]),
                }
            }
            Segment::Curved(_) => self.project_on_curve(p),
        }
    }

    fn project_on_curve(&self, p: [f64; 2]) -> SegmentProjection {
        let [c0, c1, c2] = self.power_form();
        let r0 = sub(c0, p);
        // f(xi) = (x - p) . x' = f0 + f1 xi + f2 xi^2 + f3 xi^3.
        let f = [
            dot(r0, c1),
            dot(c1, c1) + 2.0 * dot(r0, c2),
            3.0 * dot(c1, c2),
            2.0 * dot(c2, c2),
        ];
        let value = |x: f64| f[0] + x * (f[1] + x * (f[2] + x * f[3]));
        let slope = |x: f64| f[1] + x * (2.0 * f[2] + x * 3.0 * f[3]);
        // The roots of f' (a quadratic) inside (0, 1) split [0, 1] into
        // pieces on which f is monotone.
        let mut breaks = [0.0, 1.0, 1.0, 1.0];
        let mut count = 1;
        let (qa, qb, qc) = (3.0 * f[3], 2.0 * f[2], f[1]);
        let mut add = |x: f64| {
            if x > 0.0 && x < 1.0 {
                breaks[count] = x;
                count += 1;
            }
        };
        if qa != 0.0 {
            let discriminant = qb * qb - 4.0 * qa * qc;
            if discriminant > 0.0 {
                let q = -0.5 * (qb + qb.signum() * discriminant.sqrt());
                if q != 0.0 {
                    add(q / qa);
                    add(qc / q);
                }
            }
        } else if qb != 0.0 {
            add(-qc / qb);
        }
        breaks[count] = 1.0;
        let pieces = &mut breaks[..=count];
        pieces.sort_by(f64::total_cmp);
        let distance = |x: f64| {
            let q = self.point(x);
            (p[0] - q[0]).hypot(p[1] - q[1])
        };
        // The ends, then each interior minimum.
        let (d0, d1) = (distance(0.0), distance(1.0));
        let mut best = if d1 < d0 { (1.0, d1) } else { (0.0, d0) };
        for w in pieces.windows(2) {
            let (mut lo, mut hi) = (w[0], w[1]);
            if !(value(lo) < 0.0 && value(hi) > 0.0) {
                continue;
            }
            // Safeguarded Newton on the monotone piece.
            let mut x = 0.5 * (lo + hi);
            for _ in 0..100 {
                let fx = value(x);
                if fx == 0.0 {
                    break;
                }
                if fx < 0.0 {
                    lo = x;
                } else {
                    hi = x;
                }
                let d = slope(x);
                let newton = x - fx / d;
                let next = if d > 0.0 && newton > lo && newton < hi {
                    newton
                } else {
                    0.5 * (lo + hi)
                };
                let step = (next - x).abs();
                x = next;
                if step <= 4.0 * f64::EPSILON * x.abs().max(f64::MIN_POSITIVE)
                    || hi - lo <= 4.0 * f64::EPSILON * hi.abs()
                {
                    break;
                }
            }
            let d = distance(x);
            if d < best.1 {
                best = (x, d);
            }
        }
        let (xi, distance) = best;
        let raw = if xi == 0.0 || xi == 1.0 {
            // One Newton step from the end: outside when the distance
            // still decreases past it.
            let t = self.tangent(xi);
            let speed = dot(t, t);
            if speed > 0.0 {
                xi - value(xi) / speed
            } else {
                xi
            }
        } else {
            xi
        };
        SegmentProjection { raw, xi, distance }
    }
}

/// Where a slave node touches the master chain: the segment (its first
/// node's position in the master chain: nodes `segment`, `segment + 1`,
/// and for a curved segment `segment + 2`), the local coordinate `xi` of
/// the closest point, the normal and the gap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MasterPoint {
    /// The segment, by its first node's position in the master chain.
    pub segment: usize,
    /// `0` at the segment's first node, `1` at its last.
    pub xi: f64,
    /// Unit normal, out of the master body.
    pub normal: [f64; 2],
    /// `n . (x_s - x_m)`.
    pub gap: f64,
    /// The segment's number of nodes: 2 (straight) or 3 (curved: corner,
    /// middle, corner).
    pub segment_nodes: usize,
}

impl MasterPoint {
    /// The master chain position of the segment's node nearest the point
    /// (in the parameter `xi`).
    pub fn nearest_node(&self) -> usize {
        let intervals = (self.segment_nodes - 1) as f64;
        self.segment + (self.xi * intervals).round().clamp(0.0, intervals) as usize
    }
}

/// The outward normal of the segment `a -> b` (body on the left).
fn segment_normal(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l = d[0].hypot(d[1]);
    [d[1] / l, -d[0] / l]
}

/// The closest point of the master chain `master` (segments of `kind`) to
/// `p` among the `candidates` segments (by segment number), by the rules
/// of the [module docs](self); `None` if the node is not in contact
/// (farther than `radius`, or beyond an end of the chain).
pub(crate) fn closest_point(
    p: [f64; 2],
    master: &[[f64; 2]],
    kind: SegmentKind,
    candidates: &[usize],
    radius: f64,
) -> Option<MasterPoint> {
    let mut best: Option<(usize, SegmentProjection)> = None;
    for &s in candidates {
        let projection = Segment::of_chain(master, kind, s).project(p);
        let (raw, dist) = (projection.raw, projection.distance);
        // Ties (a vertex shared by two segments): prefer the projection
        // inside its segment.
        let inside = (0.0..=1.0).contains(&raw);
        let better = match best {
            None => true,
            Some((bs, b)) => {
                let (braw, bd) = (b.raw, b.distance);
                dist < bd
                    || (dist == bd && inside && !(0.0..=1.0).contains(&braw))
                    || (dist == bd && inside == (0.0..=1.0).contains(&braw) && s < bs)
            }
        };
        if better {
            best = Some((s, projection));
        }
    }
    let (s, projection) = best?;
    let (raw, dist) = (projection.raw, projection.distance);
    if dist > radius {
        return None;
    }
    let segments = kind.segment_count(master.len());
    let segment = Segment::of_chain(master, kind, s);
    let first = s * kind.stride();
    let at = |xi: f64, normal: [f64; 2], gap: f64| MasterPoint {
        segment: first,
        xi,
        normal,
        gap,
        segment_nodes: kind.node_count(),
    };
    // The gap on the segment: a straight segment's normal is the same
    // everywhere, so it is measured from its first node.
    let on_segment = |xi: f64| {
        let n = segment.normal(xi);
        let from = match segment {
            Segment::Straight(a, _) => a,
            Segment::Curved(_) => segment.point(xi),
        };
        at(xi, n, dot(n, sub(p, from)))
    };
    if (0.0..=1.0).contains(&raw) {
        return Some(on_segment(if kind == SegmentKind::Straight {
            raw
        } else {
            projection.xi
        }));
    }
    let at_end = if raw < 0.0 { 0.0 } else { 1.0 };
    let vertex = first + at_end as usize * kind.stride();
    let neighbour = if raw < 0.0 {
        s.checked_sub(1)
    } else {
        (s + 1 < segments).then_some(s + 1)
    };
    match neighbour {
        None => {
            // Beyond an end of the chain.
            let outside = if raw < 0.0 { -raw } else { raw - 1.0 };
            (outside <= END_TOLERANCE).then(|| on_segment(at_end))
        }
        Some(other) => {
            // Convex corner: the vertex, with the averaged normal.
            let (n1, n2) = (
                segment.normal(at_end),
                Segment::of_chain(master, kind, other).normal(1.0 - at_end),
            );
            let sum = [n1[0] + n2[0], n1[1] + n2[1]];
            let l = sum[0].hypot(sum[1]);
            // Two unit normals cancel only at a corner that folds back.
            let n = if l > CANCELLED_NORMALS {
                [sum[0] / l, sum[1] / l]
            } else {
                n1
            };
            Some(at(at_end, n, dot(n, sub(p, master[vertex]))))
        }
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
        let p = closest_point([0.5, 0.1], &master, SegmentKind::Straight, &all, 1.0).unwrap();
        assert_eq!(p.segment, 1);
        assert!((p.xi - 0.5).abs() < 1e-15);
        assert_eq!(p.normal, [0.0, 1.0]);
        assert!((p.gap - 0.1).abs() < 1e-15);
        // Above the corner, in the cone: the vertex, averaged normal.
        let p = closest_point([1.05, 0.1], &master, SegmentKind::Straight, &all, 1.0).unwrap();
        assert!(p.xi == 0.0 || p.xi == 1.0);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let n = p.normal;
        // The average of (0, 1) and (s, s), normalized.
        let avg = [s, 1.0 + s];
        let l = avg[0].hypot(avg[1]);
        assert!((n[0] - avg[0] / l).abs() < 1e-15 && (n[1] - avg[1] / l).abs() < 1e-15);
        // Beyond the end (left of x = 0): not in contact.
        assert!(closest_point([-0.1, 0.05], &master, SegmentKind::Straight, &all, 1.0).is_none());
        // Within the end tolerance: on the segment, xi clamped.
        let p = closest_point([-1e-4, 0.05], &master, SegmentKind::Straight, &all, 1.0).unwrap();
        assert_eq!(p.xi, 1.0);
        // Too far: not in contact.
        assert!(closest_point([0.5, 2.0], &master, SegmentKind::Straight, &all, 1.0).is_none());
        // Penetrating: negative gap.
        let p = closest_point([0.25, -0.1], &master, SegmentKind::Straight, &all, 1.0).unwrap();
        assert!((p.gap + 0.1).abs() < 1e-15);
    }

    #[test]
    fn concave_corner_takes_the_closer_segment() {
        // A valley: body below, chain right to left through (1, 0).
        let master = [[2.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        let all = [0, 1];
        let p = closest_point([0.8, 0.3], &master, SegmentKind::Straight, &all, 2.0).unwrap();
        assert_eq!(p.segment, 1);
        let p = closest_point([1.2, 0.3], &master, SegmentKind::Straight, &all, 2.0).unwrap();
        assert_eq!(p.segment, 0);
    }

    /// A curved segment: three nodes on the unit circle's upper arc
    /// (body inside, so the chain runs clockwise seen from outside, right
    /// to left over the top).
    fn arc() -> [[f64; 2]; 3] {
        let at = |degrees: f64| {
            let t = degrees.to_radians();
            [t.cos(), t.sin()]
        };
        [at(60.0), at(90.0), at(120.0)]
    }

    #[test]
    fn a_node_on_a_curved_segment_projects_onto_itself() {
        let chain = arc();
        let segment = Segment::of_chain(&chain, SegmentKind::Curved, 0);
        for xi in [0.0, 0.1, 0.3, 0.5, 0.77, 1.0] {
            let on = segment.point(xi);
            let n = segment.normal(xi);
            // The normal points out of the disk (up, near the top).
            assert!(n[1] > 0.4, "{n:?}");
            let p = closest_point(on, &chain, SegmentKind::Curved, &[0], 1.0).unwrap();
            assert_eq!(p.segment, 0);
            assert_eq!(p.segment_nodes, 3);
            assert!((p.xi - xi).abs() < 1e-12, "xi {} vs {xi}", p.xi);
            assert!(p.gap.abs() < 1e-15, "gap {}", p.gap);
            // Off the curve along its normal, inside and out: the same
            // point, the signed distance.
            for d in [0.05, -0.05] {
                let q = [on[0] + d * n[0], on[1] + d * n[1]];
                let p = closest_point(q, &chain, SegmentKind::Curved, &[0], 1.0).unwrap();
                assert!((p.xi - xi).abs() < 1e-12, "xi {} vs {xi} at {d}", p.xi);
                assert!((p.gap - d).abs() < 1e-14, "gap {} vs {d}", p.gap);
                let nn = p.normal;
                assert!((nn[0] - n[0]).abs() < 1e-12 && (nn[1] - n[1]).abs() < 1e-12);
            }
        }
        // The shape functions interpolate the nodes and sum to one.
        for xi in [0.0, 0.25, 0.5, 1.0] {
            let w = segment.shape_functions(xi);
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        }
        assert_eq!(segment.shape_functions(0.5), [0.0, 1.0, 0.0]);
    }

    #[test]
    fn curved_segments_have_ends_corners_and_boxes() {
        // Two curved segments on the arc from 40 to 140 degrees.
        let at = |degrees: f64| {
            let t = degrees.to_radians();
            [t.cos(), t.sin()]
        };
        let chain = [at(40.0), at(65.0), at(90.0), at(115.0), at(140.0)];
        let all = [0, 1];
        // The middle corner node, from above: on it, in either segment,
        // with the curve's normal (the radius), gap 0.2.
        let p = closest_point([0.0, 1.2], &chain, SegmentKind::Curved, &all, 1.0).unwrap();
        assert_eq!(p.nearest_node(), 2);
        assert!((p.gap - 0.2).abs() < 1e-3, "{}", p.gap);
        // Beyond the end at 140 degrees (the chain's last node), outside
        // the arc: not in contact.
        assert!(closest_point(at(150.0), &chain, SegmentKind::Curved, &all, 1.0).is_none());
        // The box holds the arc's top (y = 1 at 90 degrees, a middle of
        // neither segment but the end of both).
        let b = Segment::of_chain(&chain, SegmentKind::Curved, 0).bounding_box();
        for k in 0..=20 {
            let q = Segment::of_chain(&chain, SegmentKind::Curved, 0).point(k as f64 / 20.0);
            // To the round-off of the power form at the ends.
            let slack = 4.0 * f64::EPSILON;
            assert!(
                q[0] >= b[0] - slack
                    && q[0] <= b[2] + slack
                    && q[1] >= b[1] - slack
                    && q[1] <= b[3] + slack,
                "{q:?} outside {b:?}"
            );
        }
        // A bulging segment's box reaches beyond its nodes' box.
        let bulge = Segment::Curved([[1.0, 0.0], [0.0, 0.5], [-1.0, 0.0]]);
        let b = bulge.bounding_box();
        assert_eq!(b, [-1.0, 0.0, 1.0, 0.5]);
        // Straight chains are unchanged: the same point as a straight
        // segment's orthogonal projection.
        let straight = Segment::Curved([[1.0, 0.0], [0.0, 0.0], [-1.0, 0.0]]);
        let p = straight.project([0.3, 0.4]);
        assert!((p.xi - 0.35).abs() < 1e-15 && (p.distance - 0.4).abs() < 1e-15);
    }
}
