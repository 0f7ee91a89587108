//! The mortar integrals: weighted gaps and the rows of `Dn`, `Dt` of one
//! slave chain against one master chain (segment-to-segment contact).
//!
//! This is a purely geometric kernel: it knows positions of chain nodes,
//! not bodies or degrees of freedom. The derivation is in `docs/theory.md`,
//! section "Mortar contact rows"; in short:
//!
//! * Both chains are ordered with their body on the left (counterclockwise
//!   boundary), so segment `a -> b` has the outward normal `(b - a)` turned
//!   by -90 degrees. Segment `s` joins chain nodes `s` and `s + 1`.
//! * Each slave node `j` carries a *nodal* slave normal `nu_j`: the
//!   normalized sum of the unit normals of its (one or two) segments; at a
//!   chain end it is the end segment's normal. Along a slave segment the
//!   normal field is interpolated linearly, `nu(xi) = N1 nu_a + N2 nu_b`
//!   (not normalized), and the overlap of a slave and a master segment is
//!   found by projecting along it (Yang, Laursen and Meng 2005; Popp, Gee
//!   and Wall 2009): slave end nodes onto the master segment along their
//!   nodal normals, master end nodes onto the slave segment along the
//!   interpolated field (a quadratic in the slave coordinate).
//! * The Lagrange multiplier is interpolated with *dual* shape functions
//!   (Wohlmuth 2000), biorthogonal to the slave shape functions over the
//!   part of each slave segment that overlaps the master (adapted to that
//!   part when it is not the whole segment, as in Popp, Seitz, Gee and Wall
//!   2013), so that the mortar matrix `D` is diagonal: row `j` has the
//!   coefficient 1 on slave node `j` only, and the force `Pn_j` of the row
//!   acts on slave node `j` alone, as for a node-to-node pair.
//! * Row `j` is normalized by `w_j = D_jj`, the integral of `N_j` over the
//!   overlapping part of its support: `Pn_j` stays a nodal force and
//!   `gap_j` a length, the mortar average of the gap around node `j`.
//! * Each overlap sub-segment is integrated with the 2-point Gauss-Legendre
//!   rule in the slave coordinate, exact for polynomials of degree 3 and so
//!   for the products of two linear functions in `D` and (when the chains
//!   are straight and parallel, where the projection is affine) in `M`.
//!
//! * When either chain has curved three-node segments (quadratic meshes),
//!   the same construction is written for segments of two or three nodes
//!   and integrated over the overlaps of the curved segments with the
//!   3-point rule (`curved.rs`); straight chains keep the kernel above.
//!
//! [`MortarRows::compute`] allocates nothing once [`MortarRows::new`] has
//! reserved its storage for the bound documented there.

use super::segment::SegmentKind;
use super::vector::{cross, dot, sub, CANCELLED_NORMALS};

/// Gauss-Legendre abscissa of the 2-point rule on `[-1, 1]` (`1 / sqrt 3`).
const GAUSS: f64 = 0.577_350_269_189_625_8;

/// Overlaps shorter than this fraction of their slave segment (in the
/// segment coordinate `xi in [-1, 1]`, so relative to its length) are
/// below round-off and dropped.
const MIN_OVERLAP: f64 = 4.0 * f64::EPSILON;

/// How far outside a segment (relative to its length) a projection may
/// fall by round-off and still count as inside it.
const INSIDE: f64 = 64.0 * f64::EPSILON;

/// A slave node is active when its weight exceeds this fraction of the
/// weight it would have in full overlap. Below it the row would carry less
/// than `1e-10` of a full node's force, and its coefficients would be an
/// extrapolation from a sliver whose round-off grows like
/// `eps / (sliver length)` (see `docs/theory.md`).
const MIN_WEIGHT_FRACTION: f64 = 1e-10;

/// The largest `sum_l |b_jl|` of an active row. In full overlap the sum is
/// at most 5/3 (`int |Phi_j| / int Phi_j` on a whole segment); it grows as
/// the distance from node `j` to its overlap over the overlap's length, so
/// this bound leaves out nodes whose overlap is less than about 1 % of
/// their support, and keeps the entries of `Dn`, `Dt` within 100.
const MAX_COEFFICIENTS: f64 = 100.0;

/// The overlap of one slave segment with one master segment.
#[derive(Clone, Copy, Debug)]
struct Overlap {
    slave_segment: usize,
    master_segment: usize,
    /// The overlap `[lo, hi]` in the slave segment coordinate.
    lo: f64,
    hi: f64,
    /// Master segment coordinate `t in [0, 1]` (from node `m` to `m + 1`)
    /// of the projections of the two Gauss points of `[lo, hi]`.
    master_t: [f64; 2],
}

/// Mortar rows of one slave chain against one master chain: the workspace
/// and the result of [`compute`](Self::compute).
///
/// Row `j` (slave node `j`) reads, on the current positions `x`,
///
/// ```text
/// gap_j(x) = n_j . (sum_k a_jk x_k^s - sum_l b_jl x_l^m)
/// ```
///
/// with the coefficients `a_jk` ([`slave_coefficients`](Self::slave_coefficients),
/// just `a_jj = 1`), `b_jl` ([`master_coefficients`](Self::master_coefficients))
/// and the unit normal `n_j` ([`normal`](Self::normal)) held fixed: row `j`
/// of `Dn` is `+a_jk n_j` on the slave nodes and `-b_jl n_j` on the master
/// nodes, `Dt` the same with `t_j = (n_y, -n_x)`.
#[derive(Clone, Debug)]
pub(crate) struct MortarRows {
    /// Per slave segment: length and outward unit normal (zero if the
    /// segment has zero length).
    segment_length: Vec<f64>,
    segment_normal: Vec<[f64; 2]>,
    /// Per slave node: the nodal slave normal `nu_j` (out of the slave).
    slave_normal: Vec<[f64; 2]>,
    /// Per slave node: `w_j = D_jj`, and its value in full overlap.
    weight: Vec<f64>,
    full_weight: Vec<f64>,
    gap: Vec<f64>,
    active: Vec<bool>,
    /// `(j, 1.0)` for every slave node (the diagonal of `D / w`).
    slave_coefficient: Vec<(usize, f64)>,
    /// Per slave node: its range in `master_entries`.
    master_range: Vec<(usize, usize)>,
    master_entries: Vec<(usize, f64)>,
    overlaps: Vec<Overlap>,
    /// `(slave node, master node, M_jl)` contributions before merging.
    triplets: Vec<(usize, usize, f64)>,
    /// The overlaps when a chain has curved segments (`curved.rs`).
    curved_overlaps: Vec<curved::CurvedOverlap>,
    /// The chains' segments.
    slave_kind: SegmentKind,
    master_kind: SegmentKind,
}

impl MortarRows {
    /// Storage for a slave chain of `slave_nodes` nodes against a master
    /// chain of `master_nodes` nodes.
    ///
    /// Bound: where the projection along the slave normals is monotone (no
    /// folds, the chains facing each other), the overlapping pairs form a
    /// merge of the two chains' partitions, at most `ns + nm - 1` for `ns`
    /// slave and `nm` master segments. Twice that is reserved for the
    /// overlaps (concave corners cover some slave segments twice), four
    /// contributions per overlap (nine between curved segments), and as
    /// many master entries. `compute`
    /// grows a vector, and then allocates, only beyond this bound.
    pub(crate) fn new(
        slave_nodes: usize,
        master_nodes: usize,
        slave_kind: SegmentKind,
        master_kind: SegmentKind,
    ) -> MortarRows {
        let segments = slave_nodes.saturating_sub(1) + master_nodes.saturating_sub(1);
        let overlaps = 2 * segments + 4;
        let straight = slave_kind == SegmentKind::Straight && master_kind == SegmentKind::Straight;
        MortarRows {
            segment_length: Vec::with_capacity(slave_nodes),
            segment_normal: Vec::with_capacity(slave_nodes),
            slave_normal: Vec::with_capacity(slave_nodes),
            weight: Vec::with_capacity(slave_nodes),
            full_weight: Vec::with_capacity(slave_nodes),
            gap: Vec::with_capacity(slave_nodes),
            active: Vec::with_capacity(slave_nodes),
            slave_coefficient: Vec::with_capacity(slave_nodes),
            master_range: Vec::with_capacity(slave_nodes),
            master_entries: Vec::with_capacity(if straight { 4 } else { 9 } * overlaps),
            overlaps: Vec::with_capacity(overlaps),
            // Four contributions per overlap, nine between curved segments.
            triplets: Vec::with_capacity(if straight { 4 } else { 9 } * overlaps),
            curved_overlaps: if straight {
                Vec::new()
            } else {
                Vec::with_capacity(overlaps)
            },
            slave_kind,
            master_kind,
        }
    }

    /// Recompute on the current positions of the chains' nodes.
    /// `segment_pairs` are candidate (slave segment, master segment) pairs
    /// from the contact search; a superset is fine (pairs that do not
    /// overlap, repeated pairs and segments past a chain's end are
    /// ignored). Segment `s` joins chain nodes `s` and `s + 1`.
    pub(crate) fn compute(
        &mut self,
        slave: &[[f64; 2]],
        master: &[[f64; 2]],
        segment_pairs: &[(usize, usize)],
    ) {
        let ns = slave.len();
        if self.slave_kind == SegmentKind::Straight && self.master_kind == SegmentKind::Straight {
            self.slave_geometry(slave);
            self.find_overlaps(slave, master, segment_pairs);

            // Mortar integrals, one slave segment (with all its overlaps)
            // at a time: the dual basis of a segment depends on all of them.
            self.weight.clear();
            self.weight.resize(ns, 0.0);
            self.triplets.clear();
            let mut first = 0;
            while first < self.overlaps.len() {
                let e = self.overlaps[first].slave_segment;
                let mut last = first + 1;
                while last < self.overlaps.len() && self.overlaps[last].slave_segment == e {
                    last += 1;
                }
                self.integrate_segment(first, last);
                first = last;
            }
        } else {
            self.integrate_curved(slave, master, segment_pairs);
        }
        // Generated slave segment by slave segment, so nearly sorted.
        sort_nearly_sorted(&mut self.triplets, |t| (t.0, t.1));

        // Merge into rows, normalized by the weights.
        self.gap.clear();
        self.active.clear();
        self.master_range.clear();
        self.master_entries.clear();
        let mut k = 0;
        for j in 0..ns {
            let active = self.weight[j] > MIN_WEIGHT_FRACTION * self.full_weight[j];
            let start = self.master_entries.len();
            while k < self.triplets.len() && self.triplets[k].0 == j {
                let (_, l, value) = self.triplets[k];
                k += 1;
                if !active {
                    continue;
                }
                let coefficient = value / self.weight[j];
                let end = self.master_entries.len();
                if end > start && self.master_entries[end - 1].0 == l {
                    self.master_entries[end - 1].1 += coefficient;
                } else {
                    self.master_entries.push((l, coefficient));
                }
            }
            let size: f64 = self.master_entries[start..].iter().map(|e| e.1.abs()).sum();
            // An overlap far smaller than its distance to the node makes
            // the row an extrapolation with large coefficients of both
            // signs (a lever): ill-conditioned, and carrying a small share
            // of the node's force; such a node is left out of contact.
            let active = active && size <= MAX_COEFFICIENTS;
            if !active {
                self.master_entries.truncate(start);
                self.weight[j] = 0.0;
            }
            let end = self.master_entries.len();
            self.master_range.push((start, end));
            self.active.push(active);
            let n = self.normal(j);
            let gap = if active {
                let mut averaged = [0.0, 0.0];
                for &(l, b) in &self.master_entries[start..end] {
                    averaged[0] += b * master[l][0];
                    averaged[1] += b * master[l][1];
                }
                dot(n, sub(slave[j], averaged))
            } else {
                f64::INFINITY
            };
            self.gap.push(gap);
        }
    }

    /// Whether slave node `j` has a row: its support overlaps some master
    /// segment by more than `1e-10` of its weight in full overlap, and its
    /// master coefficients stay within [`MAX_COEFFICIENTS`] (an overlap
    /// not much smaller than its distance to the node).
    pub(crate) fn is_active(&self, j: usize) -> bool {
        self.active[j]
    }

    /// The row's unit normal, pointing out of the master (towards the
    /// slave): minus the nodal slave normal. Zero only if every segment at
    /// node `j` has zero length (the node is then inactive).
    pub(crate) fn normal(&self, j: usize) -> [f64; 2] {
        let nu = self.slave_normal[j];
        [-nu[0], -nu[1]]
    }

    /// The normalized weighted gap of slave node `j` (a length, positive
    /// when the chains are apart) on the positions last given to
    /// [`compute`](Self::compute); `f64::INFINITY` for an inactive node.
    pub(crate) fn gap(&self, j: usize) -> f64 {
        self.gap[j]
    }

    /// `(slave chain node, coefficient)` of row `j`: `[(j, 1.0)]` (the dual
    /// shape functions make `D` diagonal), empty for an inactive node.
    pub(crate) fn slave_coefficients(&self, j: usize) -> &[(usize, f64)] {
        if self.active[j] {
            std::slice::from_ref(&self.slave_coefficient[j])
        } else {
            &[]
        }
    }

    /// `(master chain node, coefficient)` of row `j`, sorted by node; they
    /// sum to 1 (the slave coefficient) to round-off. Empty for an inactive
    /// node.
    pub(crate) fn master_coefficients(&self, j: usize) -> &[(usize, f64)] {
        let (start, end) = self.master_range[j];
        &self.master_entries[start..end]
    }

    /// `w_j`: the integral of slave node `j`'s shape function over the part
    /// of its support that overlaps the master (a length; the whole
    /// support in full overlap; zero for an inactive node). The row's force
    /// `Pn_j` is `w_j` times the multiplier (the pressure) at node `j`.
    pub(crate) fn weight(&self, j: usize) -> f64 {
        self.weight[j]
    }

    /// Segment lengths and normals, nodal normals and full weights of the
    /// slave chain.
    fn slave_geometry(&mut self, slave: &[[f64; 2]]) {
        let ns = slave.len();
        self.segment_length.clear();
        self.segment_normal.clear();
        for e in 0..ns.saturating_sub(1) {
            let d = sub(slave[e + 1], slave[e]);
            let length = d[0].hypot(d[1]);
            self.segment_length.push(length);
            // A zero-length (or non-finite) segment has no normal and no
            // overlap; its neighbours define the nodal normals.
            let normal = if length > 0.0 && length.is_finite() {
                [d[1] / length, -d[0] / length]
            } else {
                [0.0, 0.0]
            };
            self.segment_normal.push(normal);
        }
        self.slave_normal.clear();
        self.full_weight.clear();
        self.slave_coefficient.clear();
        for j in 0..ns {
            let before = j.checked_sub(1);
            let after = (j + 1 < ns).then_some(j);
            let mut sum = [0.0, 0.0];
            let mut full = 0.0;
            for e in before.into_iter().chain(after) {
                sum[0] += self.segment_normal[e][0];
                sum[1] += self.segment_normal[e][1];
                if self.segment_normal[e] != [0.0, 0.0] {
                    full += 0.5 * self.segment_length[e];
                }
            }
            let length = sum[0].hypot(sum[1]);
            // Two unit normals cancel only where the chain folds back on
            // itself (a 180 degree corner): no direction is preferred, take
            // the first segment's.
            let normal = if length > CANCELLED_NORMALS {
                [sum[0] / length, sum[1] / length]
            } else {
                before
                    .into_iter()
                    .chain(after)
                    .map(|e| self.segment_normal[e])
                    .find(|n| *n != [0.0, 0.0])
                    .unwrap_or([0.0, 0.0])
            };
            self.slave_normal.push(normal);
            self.full_weight.push(full);
            self.slave_coefficient.push((j, 1.0));
        }
    }

    /// The overlaps of the candidate pairs, sorted by slave then master
    /// segment, repeated pairs removed.
    fn find_overlaps(
        &mut self,
        slave: &[[f64; 2]],
        master: &[[f64; 2]],
        segment_pairs: &[(usize, usize)],
    ) {
        self.overlaps.clear();
        for &(e, m) in segment_pairs {
            if e + 1 >= slave.len() || m + 1 >= master.len() {
                continue;
            }
            // Only a master segment facing the slave segment (outward
            // normals opposed) can touch it; one behind it is crossed by
            // the normal lines too.
            let tangent = sub(master[m + 1], master[m]);
            let master_normal = [tangent[1], -tangent[0]];
            let facing = dot(master_normal, self.segment_normal[e]) < 0.0;
            if self.segment_normal[e] == [0.0, 0.0] || !facing {
                continue;
            }
            let segment = SlaveSegment::new(
                slave[e],
                slave[e + 1],
                self.slave_normal[e],
                self.slave_normal[e + 1],
            );
            if let Some((lo, hi, master_t)) = segment.overlap(master[m], master[m + 1]) {
                self.overlaps.push(Overlap {
                    slave_segment: e,
                    master_segment: m,
                    lo,
                    hi,
                    master_t,
                });
            }
        }
        // The candidate pairs come slave segment by slave segment (each
        // segment's masters in the search grid's order): nearly sorted.
        sort_nearly_sorted(&mut self.overlaps, |o| (o.slave_segment, o.master_segment));
        self.overlaps.dedup_by(|a, b| {
            a.slave_segment == b.slave_segment && a.master_segment == b.master_segment
        });
    }

    /// The weights and the `M` contributions of slave segment `e`, whose
    /// overlaps are `self.overlaps[first..last]`.
    ///
    /// The dual shape functions are biorthogonal to `N1`, `N2` over the
    /// overlapping set `S` of the segment (all its overlaps): with the
    /// moments of `S` in the segment coordinate (`m0` its measure, `xc` its
    /// centroid, `m2` its second moment about `xc`),
    /// `Phi_a(xi) = N_a(xc) (1 + m0 (xi_a - xc) (xi - xc) / m2)` gives
    /// `int_S Phi_a N_b ds = delta_ab D_a`, `D_a = (L / 2) m0 N_a(xc)`, and
    /// `Phi_1 + Phi_2 = 1`. On the whole segment (`m0 = 2`, `xc = 0`,
    /// `m2 = 2/3`) it is the usual `(1 -+ 3 xi) / 2`. Written this way,
    /// centred on `S`, nothing is inverted and a sliver of a segment gives
    /// small, finite weights.
    fn integrate_segment(&mut self, first: usize, last: usize) {
        let e = self.overlaps[first].slave_segment;
        let length = self.segment_length[e];
        let mid = |o: &Overlap| 0.5 * (o.lo + o.hi);
        // Offsets from the first overlap's midpoint, so that a lone sliver
        // is centred exactly (its two Gauss points symmetric about the
        // centroid whatever its position): the weights of the dual basis
        // then sum to `D` to round-off, not to round-off over its length.
        let origin = mid(&self.overlaps[first]);
        let (mut m0, mut first_moment) = (0.0, 0.0);
        for o in &self.overlaps[first..last] {
            let h = o.hi - o.lo;
            m0 += h;
            first_moment += h * (mid(o) - origin);
        }
        let centroid = first_moment / m0;
        let xc = origin + centroid;
        let mut m2 = 0.0;
        for o in &self.overlaps[first..last] {
            let h = o.hi - o.lo;
            let offset = (mid(o) - origin) - centroid;
            m2 += h * (offset * offset + h * h / 12.0);
        }
        // Slave nodes e (xi = -1) and e + 1 (xi = +1).
        let nodes = [(e, -1.0, 0.5 * (1.0 - xc)), (e + 1, 1.0, 0.5 * (1.0 + xc))];
        for (node, xi_node, shape_at_centroid) in nodes {
            self.weight[node] += 0.5 * length * m0 * shape_at_centroid;
            let slope = shape_at_centroid * m0 * ((xi_node - origin) - centroid) / m2;
            for o in &self.overlaps[first..last] {
                let offset = (mid(o) - origin) - centroid;
                let half = 0.5 * (o.hi - o.lo);
                let m = o.master_segment;
                let (mut to_a, mut to_b) = (0.0, 0.0);
                for (g, t) in [-GAUSS, GAUSS].into_iter().zip(o.master_t) {
                    // xi - xc at the Gauss point; ds = (L / 2) dxi, and the
                    // 2-point rule weighs each point by half the piece's
                    // length in xi.
                    let from_centroid = offset + half * g;
                    let w = 0.5 * length * half * (shape_at_centroid + slope * from_centroid);
                    to_a += w * (1.0 - t);
                    to_b += w * t;
                }
                self.triplets.push((node, m, to_a));
                self.triplets.push((node, m + 1, to_b));
            }
        }
    }
}

/// A slave segment with its interpolated normal field: position
/// `c + d xi`, normal `nc + nd xi`, `xi in [-1, 1]`.
struct SlaveSegment {
    ends: [[f64; 2]; 2],
    end_normals: [[f64; 2]; 2],
    c: [f64; 2],
    d: [f64; 2],
    nc: [f64; 2],
    nd: [f64; 2],
}

impl SlaveSegment {
    fn new(a: [f64; 2], b: [f64; 2], na: [f64; 2], nb: [f64; 2]) -> SlaveSegment {
        let half =
            |p: [f64; 2], q: [f64; 2], s: f64| [0.5 * (q[0] + s * p[0]), 0.5 * (q[1] + s * p[1])];
        SlaveSegment {
            ends: [a, b],
            end_normals: [na, nb],
            c: half(a, b, 1.0),
            d: half(a, b, -1.0),
            nc: half(na, nb, 1.0),
            nd: half(na, nb, -1.0),
        }
    }

    fn at(&self, xi: f64) -> ([f64; 2], [f64; 2]) {
        (
            [self.c[0] + xi * self.d[0], self.c[1] + xi * self.d[1]],
            [self.nc[0] + xi * self.nd[0], self.nc[1] + xi * self.nd[1]],
        )
    }

    /// The overlap `[lo, hi]` (slave coordinate) with the master segment
    /// `pa -> pb`, and the master coordinates `t` of its two Gauss points;
    /// `None` if they do not overlap (or only in a point).
    fn overlap(&self, pa: [f64; 2], pb: [f64; 2]) -> Option<(f64, f64, [f64; 2])> {
        let (lo, hi) = match (self.project(pa), self.project(pb)) {
            // The usual case: the master ends' images bound the overlap.
            // Clamping (rather than asking whether each end projects
            // inside) keeps coincident nodes, whose images fall within
            // round-off either side of a slave end, from losing a side.
            (Some(a), Some(b)) => (a.min(b).max(-1.0), a.max(b).min(1.0)),
            // A master end whose normal line misses the slave's normal
            // field (strong curvature): the slave ends that project inside
            // the master segment bound the overlap instead.
            (a, b) => {
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                let mut include = |xi: f64| {
                    lo = lo.min(xi);
                    hi = hi.max(xi);
                };
                let inside = -INSIDE..=1.0 + INSIDE;
                for (k, xi) in [(0, -1.0), (1, 1.0)] {
                    let t = project_on_master(self.ends[k], self.end_normals[k], pa, pb);
                    if t.is_some_and(|t| inside.contains(&t)) {
                        include(xi);
                    }
                }
                for xi in [a, b].into_iter().flatten() {
                    if (-1.0 - INSIDE..=1.0 + INSIDE).contains(&xi) {
                        include(xi.clamp(-1.0, 1.0));
                    }
                }
                (lo, hi)
            }
        };
        if hi - lo <= MIN_OVERLAP {
            return None;
        }
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let mut master_t = [0.0; 2];
        for (t, g) in master_t.iter_mut().zip([-GAUSS, GAUSS]) {
            let (x, n) = self.at(mid + half * g);
            *t = project_on_master(x, n, pa, pb)?;
        }
        Some((lo, hi, master_t))
    }

    /// The slave coordinate `xi` whose normal line `c + d xi + s n(xi)`
    /// passes through `p`: the root of the quadratic
    /// `(p - x(xi)) x n(xi) = 0` nearest the segment, if any.
    fn project(&self, p: [f64; 2]) -> Option<f64> {
        let r = sub(p, self.c);
        let a = -cross(self.d, self.nd);
        let b = cross(r, self.nd) - cross(self.d, self.nc);
        let c = cross(r, self.nc);
        let xi = if a == 0.0 {
            if b == 0.0 {
                return None;
            }
            -c / b
        } else {
            let discriminant = b * b - 4.0 * a * c;
            if discriminant < 0.0 {
                return None;
            }
            // The stable pair of roots q / a, c / q (no cancellation).
            let q = -0.5 * (b + b.signum() * discriminant.sqrt());
            let far = q / a;
            if q == 0.0 {
                far
            } else {
                let near = c / q;
                if near.abs() <= far.abs() {
                    near
                } else {
                    far
                }
            }
        };
        xi.is_finite().then_some(xi)
    }
}

/// The coordinate `t` (0 at `pa`, 1 at `pb`) where the line through `x`
/// along `n` crosses the line of the master segment; `None` if they are
/// parallel to round-off.
fn project_on_master(x: [f64; 2], n: [f64; 2], pa: [f64; 2], pb: [f64; 2]) -> Option<f64> {
    let tangent = sub(pb, pa);
    let denominator = cross(tangent, n);
    // The lengths in the max norm (within a factor sqrt 2 of the
    // Euclidean ones, without the two `hypot` calls of every projection):
    // `8 eps |t|_inf |n|_inf` bounds `4 eps |t| |n|` from above.
    let scale = tangent[0].abs().max(tangent[1].abs()) * n[0].abs().max(n[1].abs());
    if denominator.abs() <= 8.0 * f64::EPSILON * scale {
        return None;
    }
    let t = cross(sub(x, pa), n) / denominator;
    t.is_finite().then_some(t)
}

/// Sort `items` by `key`, stably: an insertion sort, `O(n + inversions)`,
/// for the mortar's lists, which arrive ordered but for a few neighbours
/// (a general sort spent a fifth of the contact update at 1e4 DOFs on
/// them); a list found far from sorted (more than 8 moves per item) is
/// handed to the general stable sort instead.
fn sort_nearly_sorted<T: Copy, K: Ord>(items: &mut [T], key: impl Fn(&T) -> K) {
    let mut moves = 0usize;
    for i in 1..items.len() {
        let mut j = i;
        while j > 0 && key(&items[j - 1]) > key(&items[j]) {
            items.swap(j - 1, j);
            j -= 1;
            moves += 1;
        }
        if moves > 8 * items.len() {
            items.sort_by_key(key);
            return;
        }
    }
}

mod curved;

#[cfg(test)]
mod tests;
