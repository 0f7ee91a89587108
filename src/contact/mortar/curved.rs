//! The mortar integrals when either chain has curved three-node segments
//! (quadratic meshes), or a straight chain meets a curved one.
//!
//! The same method as the straight kernel (`docs/theory.md`, "Mortar
//! contact rows", "Curved segments"), written for segments of two or three
//! nodes, `xi in [0, 1]` along each:
//!
//! * The slave nodal normals: at a corner the normalized sum of its
//!   segments' curve normals there, at a middle node the curve normal at
//!   `xi = 1/2`. Along a slave segment the normal field is interpolated
//!   with the segment's shape functions, `nu(xi) = sum_k N_k(xi) nu_k`.
//! * The overlap of a slave and a master segment is bounded by the images
//!   of the master segment's end nodes on the slave curve along that field
//!   (the roots of `(p - x(xi)) x nu(xi)`, a quartic on a curved slave
//!   segment: Newton's method from the chord's projection), clamped to the
//!   slave segment; its Gauss points are projected along `nu` onto the
//!   master curve (a quadratic in its parameter on a curved master).
//! * Each overlap is integrated with the 3-point Gauss rule in the slave
//!   coordinate, with the curve's metric `|x'(xi)|`; on straight-sided
//!   elements and a flat interface (where the projection is affine) the
//!   integrands are polynomials of degree at most 4, integrated exactly,
//!   which is what the contact patch test needs.
//! * The dual shape functions `Phi_a` (biorthogonal to the slave shape
//!   functions over the overlapping part of the segment) are found in the
//!   monomials of `u = (xi - xc) / h`, centred on that part (`xc` its
//!   middle, `h` its half-width): with the moments `G_pq = int u^(p+q)`,
//!   the shape functions' coefficients in `u`, `N_k = sum_p P_kp u^p`, and
//!   `D_k = int N_k`, the coefficients of `Phi_a` solve
//!   `(P G) f_a = D_a e_a`. `P` is the Taylor matrix of the shape
//!   functions at `xc` times `diag(1, h, h^2)`; the scaling is taken out
//!   exactly, so that a short overlap costs no accuracy beyond its genuine
//!   lever (which [`MAX_COEFFICIENTS`](super::MAX_COEFFICIENTS) bounds).

use super::{MortarRows, CANCELLED_NORMALS, MIN_OVERLAP};
use crate::contact::segment::Segment;
use crate::contact::vector::{cross, dot, sub};
use crate::linalg::solve_small_system;

/// The 3-point Gauss-Legendre rule on `[-1, 1]`: abscissae and weights.
const GAUSS_3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// How far outside a segment (in its parameter) a projection may fall by
/// round-off and still count as inside it.
const INSIDE: f64 = 64.0 * f64::EPSILON;

/// The largest last Newton step (relative to the parameter) of a
/// converged projection onto a slave curve: Newton's convergence is
/// quadratic, so a root whose step stalls above `4 eps` is at the round-off
/// of the residual, far below this; a projection that has not converged
/// after 50 steps has a step far above it.
const ROUND_OFF_STEP: f64 = 1e-10;

/// Pivots below this fraction of the largest entry make the small systems
/// of the dual basis singular (the overlap is then left out).
const PIVOT_TOLERANCE: f64 = 1e-13;

/// The overlap of one slave segment with one master segment, for curved
/// chains: `[lo, hi]` in the slave parameter and the master parameter of
/// the projection of each Gauss point.
#[derive(Clone, Copy, Debug)]
pub(super) struct CurvedOverlap {
    slave_segment: usize,
    master_segment: usize,
    lo: f64,
    hi: f64,
    master_t: [f64; 3],
}

/// A slave segment with its interpolated normal field.
struct SlaveCurve {
    segment: Segment,
    nodes: usize,
    normals: [[f64; 2]; 3],
}

impl SlaveCurve {
    fn normal_field(&self, xi: f64) -> [f64; 2] {
        let n = self.segment.shape_functions(xi);
        let mut v = [0.0, 0.0];
        for k in 0..self.nodes {
            v[0] += n[k] * self.normals[k][0];
            v[1] += n[k] * self.normals[k][1];
        }
        v
    }

    fn normal_field_slope(&self, xi: f64) -> [f64; 2] {
        let d = shape_derivatives(self.nodes, xi);
        let mut v = [0.0, 0.0];
        for k in 0..self.nodes {
            v[0] += d[k] * self.normals[k][0];
            v[1] += d[k] * self.normals[k][1];
        }
        v
    }

    /// The slave parameter whose normal line passes through `p`: Newton's
    /// method on `(p - x(xi)) x nu(xi)` from the chord's projection.
    fn project(&self, p: [f64; 2]) -> Option<f64> {
        let [a, b] = self.segment.ends();
        let chord = sub(b, a);
        let mut xi = dot(sub(p, a), chord) / dot(chord, chord);
        let mut step = f64::INFINITY;
        for _ in 0..50 {
            let x = self.segment.point(xi);
            let nu = self.normal_field(xi);
            let f = cross(sub(p, x), nu);
            let slope = -cross(self.segment.tangent(xi), nu)
                + cross(sub(p, x), self.normal_field_slope(xi));
            if slope == 0.0 || !slope.is_finite() {
                return None;
            }
            step = (f / slope).clamp(-1.0, 1.0);
            xi -= step;
            if step.abs() <= 4.0 * f64::EPSILON * xi.abs().max(1.0) {
                break;
            }
        }
        // Newton's steps settle at the round-off of `f` (a few eps of the
        // segment's parameter), which may stay above the tolerance: such a
        // root is converged; a step still large is not.
        (step.abs() <= ROUND_OFF_STEP * xi.abs().max(1.0) && xi.is_finite()).then_some(xi)
    }
}

/// The derivatives of the shape functions of a segment of `nodes` nodes.
fn shape_derivatives(nodes: usize, xi: f64) -> [f64; 3] {
    if nodes == 2 {
        [-1.0, 1.0, 0.0]
    } else {
        [4.0 * xi - 3.0, 4.0 - 8.0 * xi, 4.0 * xi - 1.0]
    }
}

/// The shape functions' coefficients in powers of `xi`: `N_k = sum_p
/// c[k][p] xi^p`.
fn shape_powers(nodes: usize) -> [[f64; 3]; 3] {
    if nodes == 2 {
        [[1.0, -1.0, 0.0], [0.0, 1.0, 0.0], [0.0; 3]]
    } else {
        [[1.0, -3.0, 2.0], [0.0, 4.0, -4.0], [0.0, -1.0, 2.0]]
    }
}

/// The parameter `t` where the line through `x` along `n` crosses the
/// master segment's curve (or line), the root nearest the segment.
fn project_on_master_segment(x: [f64; 2], n: [f64; 2], master: &Segment) -> Option<f64> {
    if let Segment::Straight(pa, pb) = *master {
        return super::project_on_master(x, n, pa, pb);
    }
    // (x_m(t) - x) x n = 0 with x_m = c0 + c1 t + c2 t^2.
    let c0 = master.point(0.0);
    let c1 = master.tangent(0.0);
    let c2 = {
        let t1 = master.tangent(1.0);
        [0.5 * (t1[0] - c1[0]), 0.5 * (t1[1] - c1[1])]
    };
    let qa = cross(c2, n);
    let qb = cross(c1, n);
    let qc = cross(sub(c0, x), n);
    let scale = c1[0].abs().max(c1[1].abs()) * n[0].abs().max(n[1].abs());
    let t = if qa.abs() <= 8.0 * f64::EPSILON * scale {
        if qb.abs() <= 8.0 * f64::EPSILON * scale {
            return None;
        }
        -qc / qb
    } else {
        let discriminant = qb * qb - 4.0 * qa * qc;
        if discriminant < 0.0 {
            return None;
        }
        let q = -0.5 * (qb + qb.signum() * discriminant.sqrt());
        let far = q / qa;
        if q == 0.0 {
            far
        } else {
            let near = qc / q;
            if (near - 0.5).abs() <= (far - 0.5).abs() {
                near
            } else {
                far
            }
        }
    };
    t.is_finite().then_some(t)
}

impl MortarRows {
    /// The slave chain's nodal normals and full weights, the overlaps, the
    /// weights and the `M` contributions, for chains with curved segments.
    pub(super) fn integrate_curved(
        &mut self,
        slave: &[[f64; 2]],
        master: &[[f64; 2]],
        segment_pairs: &[(usize, usize)],
    ) {
        let (slave_kind, master_kind) = (self.slave_kind, self.master_kind);
        let ns = slave.len();
        let stride = slave_kind.stride();
        let segments = slave_kind.segment_count(ns);
        // Per slave segment: its chord length (zero: no overlap) and the
        // chord's outward normal (for the facing test).
        self.segment_length.clear();
        self.segment_normal.clear();
        for e in 0..segments {
            let s = Segment::of_chain(slave, slave_kind, e);
            let length = s.chord_length();
            self.segment_length.push(length);
            let [a, b] = s.ends();
            let d = sub(b, a);
            self.segment_normal
                .push(if length > 0.0 && length.is_finite() {
                    [d[1] / length, -d[0] / length]
                } else {
                    [0.0, 0.0]
                });
        }
        // Nodal normals: corners from their segments' ends, middles from
        // the curve at xi = 1/2; full weights from the whole supports.
        self.slave_normal.clear();
        self.slave_normal.resize(ns, [0.0, 0.0]);
        self.full_weight.clear();
        self.full_weight.resize(ns, 0.0);
        self.slave_coefficient.clear();
        self.slave_coefficient.extend((0..ns).map(|j| (j, 1.0)));
        for e in 0..segments {
            if self.segment_length[e] == 0.0 || !self.segment_length[e].is_finite() {
                continue;
            }
            let s = Segment::of_chain(slave, slave_kind, e);
            let first = e * stride;
            for (k, xi) in [(0, 0.0), (stride, 1.0)] {
                let n = s.normal(xi);
                let v = &mut self.slave_normal[first + k];
                v[0] += n[0];
                v[1] += n[1];
            }
            if stride == 2 {
                self.slave_normal[first + 1] = s.normal(0.5);
            }
            for (g, w) in GAUSS_3 {
                let xi = 0.5 * (1.0 + g);
                let t = s.tangent(xi);
                let jacobian = 0.5 * w * t[0].hypot(t[1]);
                let shape = s.shape_functions(xi);
                for k in 0..=stride {
                    self.full_weight[first + k] += jacobian * shape[k];
                }
            }
        }
        for j in (0..ns).step_by(stride) {
            let sum = self.slave_normal[j];
            let length = sum[0].hypot(sum[1]);
            self.slave_normal[j] = if length > CANCELLED_NORMALS {
                [sum[0] / length, sum[1] / length]
            } else {
                // A fold (or an isolated zero-length segment): the first
                // segment's normal there.
                let before = (j >= stride).then(|| j / stride - 1);
                let after = (j / stride < segments).then_some(j / stride);
                before
                    .map(|e| (e, 1.0))
                    .into_iter()
                    .chain(after.map(|e| (e, 0.0)))
                    .filter(|&(e, _)| self.segment_length[e] > 0.0)
                    .map(|(e, xi)| Segment::of_chain(slave, slave_kind, e).normal(xi))
                    .next()
                    .unwrap_or([0.0, 0.0])
            };
        }

        // The overlaps.
        self.curved_overlaps.clear();
        for &(e, m) in segment_pairs {
            if e >= segments || m >= master_kind.segment_count(master.len()) {
                continue;
            }
            let master_segment = Segment::of_chain(master, master_kind, m);
            let [pa, pb] = master_segment.ends();
            let tangent = sub(pb, pa);
            let master_normal = [tangent[1], -tangent[0]];
            if self.segment_normal[e] == [0.0, 0.0]
                || dot(master_normal, self.segment_normal[e]) >= 0.0
            {
                continue;
            }
            let first = e * stride;
            let curve = SlaveCurve {
                segment: Segment::of_chain(slave, slave_kind, e),
                nodes: stride + 1,
                normals: std::array::from_fn(|k| {
                    if k <= stride {
                        self.slave_normal[first + k]
                    } else {
                        [0.0, 0.0]
                    }
                }),
            };
            if let Some(overlap) = curved_overlap(&curve, &master_segment) {
                self.curved_overlaps.push(CurvedOverlap {
                    slave_segment: e,
                    master_segment: m,
                    ..overlap
                });
            }
        }
        super::sort_nearly_sorted(&mut self.curved_overlaps, |o| {
            (o.slave_segment, o.master_segment)
        });
        self.curved_overlaps.dedup_by(|a, b| {
            a.slave_segment == b.slave_segment && a.master_segment == b.master_segment
        });

        // The integrals, one slave segment at a time.
        self.weight.clear();
        self.weight.resize(ns, 0.0);
        self.triplets.clear();
        let mut first = 0;
        while first < self.curved_overlaps.len() {
            let e = self.curved_overlaps[first].slave_segment;
            let mut last = first + 1;
            while last < self.curved_overlaps.len() && self.curved_overlaps[last].slave_segment == e
            {
                last += 1;
            }
            self.integrate_curved_segment(slave, master, first, last);
            first = last;
        }
    }

    /// The weights and `M` contributions of slave segment `e`, whose
    /// overlaps are `self.curved_overlaps[first..last]` (see the module
    /// docs for the dual basis).
    fn integrate_curved_segment(
        &mut self,
        slave: &[[f64; 2]],
        master: &[[f64; 2]],
        first: usize,
        last: usize,
    ) {
        let (slave_kind, master_kind) = (self.slave_kind, self.master_kind);
        let e = self.curved_overlaps[first].slave_segment;
        let segment = Segment::of_chain(slave, slave_kind, e);
        let nodes = slave_kind.node_count();
        let overlaps = &self.curved_overlaps[first..last];
        let lo = overlaps.iter().map(|o| o.lo).fold(f64::INFINITY, f64::min);
        let hi = overlaps
            .iter()
            .map(|o| o.hi)
            .fold(f64::NEG_INFINITY, f64::max);
        let (centre, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        // Each Gauss point: u, its weight times the metric.
        let point = |o: &CurvedOverlap, g: usize| {
            let (abscissa, w) = GAUSS_3[g];
            let h = 0.5 * (o.hi - o.lo);
            let xi = 0.5 * (o.lo + o.hi) + h * abscissa;
            let t = segment.tangent(xi);
            (xi, (xi - centre) / half, w * h * t[0].hypot(t[1]))
        };
        // Moments of u^p, p = 0..4.
        let mut moments = [0.0; 5];
        for o in overlaps {
            for g in 0..3 {
                let (_, u, w) = point(o, g);
                let mut power = w;
                for m in &mut moments {
                    *m += power;
                    power *= u;
                }
            }
        }
        // The shape functions in powers of u, with the scaling h^p kept
        // apart: N_k = sum_p taylor[k][p] (h u)^p.
        let powers = shape_powers(nodes);
        let mut taylor = [[0.0; 3]; 3];
        for k in 0..nodes {
            let c = powers[k];
            taylor[k] = [
                c[0] + centre * (c[1] + centre * c[2]),
                c[1] + 2.0 * c[2] * centre,
                c[2],
            ];
        }
        let scale = [1.0, half, half * half];
        let mut d = [0.0; 3];
        for k in 0..nodes {
            d[k] = (0..nodes)
                .map(|p| taylor[k][p] * scale[p] * moments[p])
                .sum();
        }
        // The dual basis: (P G) f_a = D_a e_a, P = taylor diag(scale), as
        // taylor y = D_a e_a, z = y / scale, G f_a = z.
        let mut dual = [[0.0; 3]; 3];
        for a in 0..nodes {
            let mut matrix = [0.0; 9];
            for k in 0..nodes {
                for p in 0..nodes {
                    matrix[k * nodes + p] = taylor[k][p];
                }
            }
            let mut y = [0.0; 3];
            y[a] = d[a];
            if !solve_small_system(&mut matrix, &mut y, nodes, PIVOT_TOLERANCE) {
                return;
            }
            let mut gram = [0.0; 9];
            for p in 0..nodes {
                for q in 0..nodes {
                    gram[p * nodes + q] = moments[p + q];
                }
                y[p] /= scale[p];
            }
            if !solve_small_system(&mut gram, &mut y, nodes, PIVOT_TOLERANCE) {
                return;
            }
            dual[a] = y;
        }
        let base = e * slave_kind.stride();
        for (a, &weight) in d.iter().enumerate().take(nodes) {
            self.weight[base + a] += weight;
        }
        let master_nodes = master_kind.node_count();
        for o in &self.curved_overlaps[first..last] {
            let master_segment = Segment::of_chain(master, master_kind, o.master_segment);
            let master_base = o.master_segment * master_kind.stride();
            for a in 0..nodes {
                let mut to = [0.0; 3];
                for g in 0..3 {
                    let (_, u, w) = point(o, g);
                    let phi = dual[a][0] + u * (dual[a][1] + u * dual[a][2]);
                    let shape = master_segment.shape_functions(o.master_t[g]);
                    for l in 0..master_nodes {
                        to[l] += w * phi * shape[l];
                    }
                }
                for (l, &value) in to.iter().enumerate().take(master_nodes) {
                    self.triplets.push((base + a, master_base + l, value));
                }
            }
        }
    }
}

/// The overlap `[lo, hi]` of a slave curve with a master segment and the
/// master parameters of its Gauss points; `None` if they do not overlap
/// (or only in a point).
fn curved_overlap(curve: &SlaveCurve, master: &Segment) -> Option<CurvedOverlap> {
    let [pa, pb] = master.ends();
    let (lo, hi) = match (curve.project(pa), curve.project(pb)) {
        (Some(a), Some(b)) => (a.min(b).max(0.0), a.max(b).min(1.0)),
        // A master end whose normal line misses the slave's normal field:
        // the slave ends that project inside the master segment bound the
        // overlap instead.
        (a, b) => {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            let mut include = |xi: f64| {
                lo = lo.min(xi);
                hi = hi.max(xi);
            };
            let inside = -INSIDE..=1.0 + INSIDE;
            for xi in [0.0, 1.0] {
                let x = curve.segment.point(xi);
                let t = project_on_master_segment(x, curve.normal_field(xi), master);
                if t.is_some_and(|t| inside.contains(&t)) {
                    include(xi);
                }
            }
            for xi in [a, b].into_iter().flatten() {
                if inside.contains(&xi) {
                    include(xi.clamp(0.0, 1.0));
                }
            }
            (lo, hi)
        }
    };
    if hi - lo <= MIN_OVERLAP {
        return None;
    }
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let mut master_t = [0.0; 3];
    for (t, (g, _)) in master_t.iter_mut().zip(GAUSS_3) {
        let xi = mid + half * g;
        *t = project_on_master_segment(curve.segment.point(xi), curve.normal_field(xi), master)?;
    }
    Some(CurvedOverlap {
        slave_segment: 0,
        master_segment: 0,
        lo,
        hi,
        master_t,
    })
}
