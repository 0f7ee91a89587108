//! The solution of an LCP and its dimensionless residual.

use faer::{ColRef, MatRef};

use super::Lcp;

/// The solution of a linear complementarity problem, as returned by an
/// [`LcpSolver`](super::LcpSolver).
///
/// Besides `z` and `w = A z + q` it records how the solution was obtained
/// (pivots for [`Lemke`](super::Lemke), sweeps for [`Pgs`](super::Pgs)),
/// the verified [`residual`](Self::residual), and the *active set*
/// ([`basic_z`](Self::basic_z)), which is what a warm start needs.
///
/// A solution object is also the workspace of
/// [`LcpSolver::solve_into`](super::LcpSolver::solve_into): its vectors grow
/// to the largest dimension seen and are reused afterwards.
#[derive(Clone, Debug, Default)]
pub struct LcpSolution {
    pub(crate) z: Vec<f64>,
    pub(crate) w: Vec<f64>,
    pub(crate) basic: Vec<bool>,
    pub(crate) pivots: usize,
    pub(crate) iterations: usize,
    pub(crate) residual: f64,
    pub(crate) warm_started: bool,
    pub(crate) factorizations: usize,
}

impl LcpSolution {
    /// An empty solution of dimension 0 (the same as [`Default`]).
    pub fn new() -> Self {
        Self::default()
    }

    /// The dimension of the solved problem (0 for an empty solution).
    pub fn dim(&self) -> usize {
        self.z.len()
    }

    /// The unknowns `z`.
    pub fn z(&self) -> &[f64] {
        &self.z
    }

    /// `w = A z + q`, recomputed from the problem data (not taken from a
    /// tableau).
    pub fn w(&self) -> &[f64] {
        &self.w
    }

    /// The number of complementary pivots Lemke's method made, including
    /// the first pivot of the artificial variable (0 for [`Pgs`](super::Pgs),
    /// for `q >= 0` and for a successful warm start).
    pub fn pivots(&self) -> usize {
        self.pivots
    }

    /// The number of Gauss–Seidel sweeps (0 for [`Lemke`](super::Lemke)).
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The dimensionless residual of `(z, w)`, see [`residual`].
    pub fn residual(&self) -> f64 {
        self.residual
    }

    /// `true` if the solver started from the previous solution and that
    /// start was used (Lemke: the previous basis solved the new problem;
    /// PGS: the sweeps started from the previous `z`).
    pub fn warm_started(&self) -> bool {
        self.warm_started
    }

    /// The number of dense factorizations (of a basis block) the solve
    /// made: 0 for [`Pgs`](super::Pgs), for `q >= 0`, for a warm start
    /// that reused the factor of the previous solve of the same matrix or,
    /// on a [continuation](Lcp::continuing), refined with the factor kept
    /// from an earlier matrix.
    pub fn factorizations(&self) -> usize {
        self.factorizations
    }

    /// The active set: `basic_z()[i]` is `true` when `z_i` is a basic
    /// variable of the final basis (so `w_i = 0` is imposed and `z_i` is
    /// solved for) and `false` when `z_i = 0` is imposed. PGS reports
    /// `z_i > 0`.
    pub fn basic_z(&self) -> &[bool] {
        &self.basic
    }

    /// Make room for solutions of dimension up to `n` without changing
    /// this one.
    pub(crate) fn reserve(&mut self, n: usize) {
        self.z.reserve(n.saturating_sub(self.z.len()));
        self.w.reserve(n.saturating_sub(self.w.len()));
        self.basic.reserve(n.saturating_sub(self.basic.len()));
    }

    /// Resize the vectors to `n` (allocates only when `n` exceeds the
    /// capacity).
    pub(crate) fn resize(&mut self, n: usize) {
        self.z.resize(n, 0.0);
        self.w.resize(n, 0.0);
        self.basic.resize(n, false);
    }
}

/// The dimensionless residual of a candidate solution `(z, w)` of `lcp`.
///
/// With the row scales and column weights
///
/// ```text
/// s_i = |q_i| + sum_j |A_ij z_j|           (the size of the terms of row i)
/// t_j = max_{k: s_k > 0} |A_kj| / s_k      (the largest relative weight of z_j in a row)
/// ```
///
/// the scaled quantities are `w~_i = w_i / s_i` and `z~_j = t_j z_j`
/// (bounded to `[-1, 1]`, its range when `w = A z + q`; a `z_j` that appears
/// in no row with `s_k > 0` is weighted by its sign alone; a row with
/// `s_i = 0` likewise), and the residual is
///
/// ```text
/// max_i max( |min(z~_i, w~_i)|,  |w_i - (A z + q)_i| / s_i ).
/// ```
///
/// A row with `q_i = 0` whose terms are all round-off (`0 < s_i < 1e-14
/// n_i`, with `n_i = sum_j |A_ij| / a_j` its natural size and `a_j` the
/// weights `t_j` from the rows with `q_k != 0` alone) is measured against
/// `1e-14 n_i` and left out of the weights: an open pair's `Tm = mu Pn -
/// Tp` at 1e-35 is then round-off, not a violation (`docs/lcp.md`, "Rows
/// of round-off").
///
/// It is zero exactly when `z >= 0`, `w >= 0`, `z . w = 0` and
/// `w = A z + q`, and it is invariant under a change of units: multiplying
/// `(A, q)` by `s > 0`, or replacing them by `(D1 A D2, D1 q)` with positive
/// diagonal `D1`, `D2` and `z` by `D2^-1 z`, leaves it unchanged. Both scaled
/// quantities are at most about 1 in magnitude, so a residual of `1e-12`
/// means "twelve digits of every term cancel". Returns `+inf` if the lengths
/// do not match or any entry is not finite. Cost: two passes over `A`
/// (this function allocates three scratch vectors; the solvers keep theirs).
pub fn residual(lcp: &Lcp, z: &[f64], w: &[f64]) -> f64 {
    ResidualWork::default().residual(lcp.matrix(), lcp.q(), z, w)
}

/// `t z` bounded to `[-1, 1]` (its range for an exact `w`; the bound also
/// keeps `0 * inf` and overflow out), or the sign of `z` if `t = 0`.
pub(crate) fn scaled_z(z: f64, t: f64) -> f64 {
    if z == 0.0 {
        0.0
    } else if t > 0.0 {
        (z * t).clamp(-1.0, 1.0)
    } else {
        sign(z)
    }
}

pub(crate) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// A row all of whose terms are below this fraction of its natural size
/// (see [`residual`]) holds nothing but round-off.
const ROUND_OFF_ROW: f64 = 1e-14;

/// Scratch space for the residual of [`residual`] without allocation.
#[derive(Clone, Debug, Default)]
pub(crate) struct ResidualWork {
    s: Vec<f64>,
    v: Vec<f64>,
    t: Vec<f64>,
    /// The column weights from the rows with `q_i != 0` alone.
    anchored: Vec<f64>,
    /// The natural size of each row, when some row may be round-off
    /// (and scratch before).
    natural: Vec<f64>,
    /// Scratch: `1 / s_k` on the rows with `q_k != 0`.
    inverse_anchored: Vec<f64>,
}

impl ResidualWork {
    /// Grow the scratch to dimension `n`.
    pub(crate) fn reserve(&mut self, n: usize) {
        if self.s.len() < n {
            self.s.resize(n, 0.0);
            self.v.resize(n, 0.0);
            self.t.resize(n, 0.0);
            self.anchored.resize(n, 0.0);
            self.natural.resize(n, 0.0);
            self.inverse_anchored.resize(n, 0.0);
        }
    }

    /// The residual of [`residual`] for `(z, w)`; allocation-free once the
    /// scratch has grown to `n`.
    pub(crate) fn residual(
        &mut self,
        a: MatRef<'_, f64>,
        q: ColRef<'_, f64>,
        z: &[f64],
        w: &[f64],
    ) -> f64 {
        let n = q.nrows();
        if z.len() != n || w.len() != n {
            return f64::INFINITY;
        }
        if z.iter().chain(w.iter()).any(|v| !v.is_finite()) {
            return f64::INFINITY;
        }
        self.reserve(n);
        let (s, v, t) = (&mut self.s[..n], &mut self.v[..n], &mut self.t[..n]);
        let (anchored, natural) = (&mut self.anchored[..n], &mut self.natural[..n]);
        let inverse_anchored = &mut self.inverse_anchored[..n];
        for i in 0..n {
            s[i] = q[i].abs();
            v[i] = q[i];
        }
        for (j, &zj) in z.iter().enumerate() {
            if zj != 0.0 {
                match a.col(j).try_as_col_major() {
                    Some(col) => crate::kernels::axpy_abs(v, s, col.as_slice(), zj, zj.abs()),
                    None => {
                        let col = a.col(j);
                        for i in 0..n {
                            let term = col[i] * zj;
                            s[i] += term.abs();
                            v[i] += term;
                        }
                    }
                }
            }
        }
        if s.iter().any(|x| !x.is_finite()) {
            return f64::INFINITY;
        }
        // v := w - (A z + q), the mismatch, for the end.
        for i in 0..n {
            v[i] = w[i] - v[i];
        }
        // The column weights t (rows with s > 0) and the anchored weights
        // (rows with q != 0 only), with `natural` holding 1 / s meanwhile.
        column_weights(a, q, s, [natural, inverse_anchored], t, anchored);
        // A row with q = 0 whose terms are all round-off (an open pair's
        // `Tm = mu Pn - Tp` with `Pn` and `Tp` at 1e-35 next to forces of
        // 1e-4) says nothing about the size of its unknowns, and its value
        // relative to its own terms is noise. It can only be such a row if
        // it set some column's weight far above the anchored one, so the
        // natural sizes are computed only then.
        let limit = 1.0 / (ROUND_OFF_ROW * n as f64);
        let suspect = t
            .iter()
            .zip(anchored.iter())
            .any(|(&tj, &aj)| aj > 0.0 && tj > aj * limit);
        let mut floored = false;
        if suspect {
            // natural_i = sum_j |A_ij| / anchored_j: the size of row i's
            // terms with every unknown at its natural size.
            natural.fill(0.0);
            for j in 0..n {
                if anchored[j] > 0.0 {
                    let inverse = 1.0 / anchored[j];
                    let col = a.col(j);
                    for i in 0..n {
                        natural[i] += col[i].abs() * inverse;
                    }
                }
            }
            for i in 0..n {
                if q[i] == 0.0 && s[i] > 0.0 && s[i] < ROUND_OFF_ROW * natural[i] {
                    // Measured against the resolution of its natural size.
                    s[i] = -ROUND_OFF_ROW * natural[i];
                    floored = true;
                }
            }
        }
        if floored {
            // The weights again, without the round-off rows (marked by a
            // negative s).
            column_weights(a, q, s, [natural, inverse_anchored], t, anchored);
            s.iter_mut().for_each(|x| *x = x.abs());
        }
        let mut res: f64 = 0.0;
        for i in 0..n {
            let mismatch = v[i];
            let e = if s[i] > 0.0 {
                mismatch.abs() / s[i]
            } else if mismatch != 0.0 {
                1.0
            } else {
                0.0
            };
            res = res.max(e);
            let ws = if s[i] > 0.0 { w[i] / s[i] } else { sign(w[i]) };
            let zs = scaled_z(z[i], t[i]);
            res = res.max(zs.min(ws).abs());
        }
        res
    }
}

/// `t_j = max_k |A_kj| / s_k` over the rows `k` with `s_k > 0` (a
/// round-off row is marked by a negative `s_k`), and `anchored_j` the same
/// over those rows with `q_k != 0`; `inverse` is scratch.
fn column_weights(
    a: MatRef<'_, f64>,
    q: ColRef<'_, f64>,
    s: &[f64],
    inverse: [&mut [f64]; 2],
    t: &mut [f64],
    anchored: &mut [f64],
) {
    let n = s.len();
    let [inverse, inverse_anchored] = inverse;
    for i in 0..n {
        inverse[i] = if s[i] > 0.0 { 1.0 / s[i] } else { 0.0 };
        inverse_anchored[i] = if q[i] != 0.0 { inverse[i] } else { 0.0 };
    }
    for j in 0..n {
        let (mut m, mut m_anchored) = (0.0f64, 0.0f64);
        let col = a.col(j);
        match col.try_as_col_major() {
            Some(col) => {
                for ((c, vk), uk) in col
                    .as_slice()
                    .iter()
                    .zip(inverse.iter())
                    .zip(inverse_anchored.iter())
                {
                    m = crate::kernels::fmax(m, c.abs() * vk);
                    m_anchored = crate::kernels::fmax(m_anchored, c.abs() * uk);
                }
            }
            None => {
                for k in 0..n {
                    m = crate::kernels::fmax(m, col[k].abs() * inverse[k]);
                    m_anchored =
                        crate::kernels::fmax(m_anchored, col[k].abs() * inverse_anchored[k]);
                }
            }
        }
        t[j] = m;
        anchored[j] = m_anchored;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{Col, Mat};

    fn lcp2() -> Lcp {
        let m = Mat::from_fn(2, 2, |i, j| if i == j { 2.0 } else { 1.0 });
        Lcp::new(m, Col::from_fn(2, |i| if i == 0 { -2.0 } else { 3.0 })).unwrap()
    }

    #[test]
    fn zero_for_exact_solution() {
        let lcp = lcp2();
        // z = (1, 0): w = (0, 4)
        assert_eq!(residual(&lcp, &[1.0, 0.0], &[0.0, 4.0]), 0.0);
        let mut work = ResidualWork::default();
        assert_eq!(
            work.residual(lcp.matrix(), lcp.q(), &[1.0, 0.0], &[0.0, 4.0]),
            0.0
        );
    }

    #[test]
    fn positive_for_non_solutions() {
        let lcp = lcp2();
        // z = 0, w = q: w_0 < 0
        let r = residual(&lcp, &[0.0, 0.0], &[-2.0, 3.0]);
        assert!((r - 1.0).abs() < 1e-15);
        // complementarity violated
        let r = residual(&lcp, &[1.0, 1.0], &[1.0, 6.0]);
        assert!(r > 0.1);
        // w inconsistent with z
        let r = residual(&lcp, &[1.0, 0.0], &[0.0, 5.0]);
        assert!(r > 0.1);
        assert_eq!(residual(&lcp, &[f64::NAN, 0.0], &[0.0, 4.0]), f64::INFINITY);
        assert_eq!(residual(&lcp, &[1.0], &[0.0, 4.0]), f64::INFINITY);
    }

    #[test]
    fn no_overflow_for_extreme_entries() {
        // z = 0, w = q >= 0 solves it, although |A_kj| / s_k overflows.
        let m = Mat::from_fn(1, 1, |_, _| 1e300);
        let lcp = Lcp::new(m, Col::from_fn(1, |_| 1e-300)).unwrap();
        assert_eq!(residual(&lcp, &[0.0], &[1e-300]), 0.0);
        assert_eq!(scaled_z(2.0, f64::INFINITY), 1.0);
        assert_eq!(scaled_z(-2.0, 0.0), -1.0);
    }

    #[test]
    fn invariant_under_scalings() {
        let lcp = lcp2();
        let z = [0.9, 0.05];
        let mut w = [0.0; 2];
        lcp.compute_w(&z, &mut w).unwrap();
        let r0 = residual(&lcp, &z, &w);
        let d1 = [1e-6, 3e4];
        let d2 = [7e3, 2e-5];
        let m = Mat::from_fn(2, 2, |i, j| d1[i] * lcp.matrix()[(i, j)] * d2[j]);
        let q = Col::from_fn(2, |i| d1[i] * lcp.q()[i]);
        let scaled = Lcp::new(m, q).unwrap();
        let zs = [z[0] / d2[0], z[1] / d2[1]];
        let mut ws = [0.0; 2];
        scaled.compute_w(&zs, &mut ws).unwrap();
        let r1 = residual(&scaled, &zs, &ws);
        assert!((r0 - r1).abs() <= 1e-12 * r0, "{r0} vs {r1}");
        let mut work = ResidualWork::default();
        let r2 = work.residual(scaled.matrix(), scaled.q(), &zs, &ws);
        assert!((r0 - r2).abs() <= 1e-12 * r0, "{r0} vs {r2}");
    }

    /// The rows of a carried force `z0` (`w0 = z0 - 1`) and of one pair
    /// of the frictional LCP: `Sp = 2 Tp + Sm + q1`, `Tm = mu Pn - Tp`
    /// (`q2 = 0`), `gap = Pn + q3`, with `z = (z0, Tp, Sm, Pn)`.
    fn one_pair(q: [f64; 4]) -> Lcp {
        let a = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 2.0, 1.0, 0.0],
            [0.0, -1.0, 0.0, 1e-3],
            [0.0, 0.0, 0.0, 1.0],
        ];
        Lcp::new(
            Mat::from_fn(4, 4, |i, j| a[i][j]),
            Col::from_fn(4, |i| q[i]),
        )
        .unwrap()
    }

    /// Issue 12: a row with `q = 0` whose terms are all round-off (an open
    /// pair's `Tm = mu Pn - Tp` with `Pn`, `Tp` at 1e-35 next to forces
    /// of 1) was judged against those terms alone, and gave its unknowns
    /// weights of 1e35: the residual was 0.5 for a solution exact to
    /// round-off, and Lemke's solutions of the Hertz cylinder on a block
    /// with friction were all rejected (then a ray after 878 pivots).
    #[test]
    fn a_row_of_round_off_terms_does_not_count_as_a_violation() {
        // The pair is open (gap 1, slip 1): Tp = Pn = 0 up to round-off.
        let lcp = one_pair([-1.0, 1.0, 0.0, 1.0]);
        let z = [1.0, 1.01e-38, 0.0, 1e-35];
        let mut w = [0.0; 4];
        lcp.compute_w(&z, &mut w).unwrap();
        assert!(w[2] < 0.0, "{w:?}");
        let r = residual(&lcp, &z, &w);
        assert!(r < 1e-15, "{r}");
        // Unchanged by units: rows and columns scaled.
        let d1 = [1e-6, 3e4, 2e2, 5e-3];
        let d2 = [7e3, 2e-5, 1e-4, 1e8];
        let m = Mat::from_fn(4, 4, |i, j| d1[i] * lcp.matrix()[(i, j)] * d2[j]);
        let q = Col::from_fn(4, |i| d1[i] * lcp.q()[i]);
        let scaled = Lcp::new(m, q).unwrap();
        let zs: Vec<f64> = (0..4).map(|j| z[j] / d2[j]).collect();
        let mut ws = [0.0; 4];
        scaled.compute_w(&zs, &mut ws).unwrap();
        assert!(residual(&scaled, &zs, &ws) < 1e-15);
    }

    /// The same row with terms of physical size that do not cancel is
    /// still a violation, and an exact solution is still exact.
    #[test]
    fn a_row_of_real_terms_with_q_zero_is_still_checked() {
        // A sticking pair whose friction force exceeds the cone:
        // Tm = 1e-3 * 1e-3 - 2e-6 < 0, every other row satisfied.
        let lcp = one_pair([-1.0, -4e-6, 0.0, -1e-3]);
        let z = [1.0, 2e-6, 0.0, 1e-3];
        let mut w = [0.0; 4];
        lcp.compute_w(&z, &mut w).unwrap();
        assert!(w[0] == 0.0 && w[1] == 0.0 && w[3] == 0.0, "{w:?}");
        let r = residual(&lcp, &z, &w);
        assert!(r > 0.1, "{r}");
        // The solution: sliding on the cone (Tp = mu Pn, Sm = 2e-6).
        let sliding = [1.0, 1e-6, 2e-6, 1e-3];
        lcp.compute_w(&sliding, &mut w).unwrap();
        let r = residual(&lcp, &sliding, &w);
        assert!(r < 1e-15, "{r} {w:?}");
    }
}
