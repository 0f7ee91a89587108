//! The block basis representation ([`LemkeVariant::Basis`](super::LemkeVariant::Basis)).
//!
//! The basis is made of identity columns (the basic `w_i`) and the columns
//! of `-A` (and `-cover` for `z0`) of the basic z. Only the inverse of the
//! `m x m` block `F = -A[R, S]` is stored (`S` the basic z in the order of
//! `slist`, `R` the rows whose `w` is nonbasic in the order of `rlist`),
//! updated per pivot in one of four ways (border, replace a column, replace
//! a row, delete a row and a column), with a compact copy of
//! `G = A[R^c, S]`. Keys of the ratio test are variables: `i < n` the basic
//! `w_i`, `n + j` the basic `z_j`, `2n` the artificial `z0`.

use super::factor::SharedFactor;
use super::path::{BasisRepresentation, Terminal};
use super::ratio::{inverse_column_magnitudes, ratio_test, RatioTolerances, Ties};
use super::scaling::ScaledProblem;
use super::storage::{grow_square, NONE};
use crate::kernels;

/// At most this many rank-one updates of the basis inverse before a warm
/// start computes it afresh from a factorization.
const INVERSE_UPDATE_LIMIT: usize = 64;

/// The residual of `B x = q` is checked every this many pivots.
const CHECK_EVERY: usize = 32;

/// The covering vector of a run from a given basis `B`
/// ([`BlockBasis::start_warm`]).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum WarmCover {
    /// `d = B 1`: every basic value is lifted by `z0` (the warm start).
    All,
    /// `d = B e_V`: only the negative basic values `V` are (the repair).
    Negative,
}

/// The block basis and its basic values.
#[derive(Clone, Default)]
pub(super) struct BlockBasis {
    /// The dimension of the problem.
    n: usize,
    /// The number of basic z (the size of `F`).
    m: usize,
    /// `F^-1` (column-major, leading dimension `n`).
    inverse: Vec<f64>,
    /// Whether `inverse` is the inverse of `F` for the current `rlist`,
    /// `slist` (kept through every pivot).
    inverse_current: bool,
    /// Rank-one updates of `inverse` since it was last computed from a
    /// factorization (a warm start re-factors beyond `INVERSE_UPDATE_LIMIT`).
    inverse_updates: usize,
    /// The basic z (variable ids `n + j`, or `2n` for `z0`), by column of `F`.
    slist: Vec<usize>,
    /// The rows of `F` (rows whose `w` is nonbasic).
    rlist: Vec<usize>,
    /// `pos_r[i]`: the position of row `i` in `rlist`, or `NONE` (`w_i` basic).
    pos_r: Vec<usize>,
    /// `pos_s[j]`: the position of `z_j` (`j = n`: `z0`) in `slist`, or `NONE`.
    pos_s: Vec<usize>,
    /// `G = A[R^c, S]` compact (column-major, leading dimension `n`): the
    /// rows of the basic `w` (`gl`, positions `pos_g`, `nw` of them) and
    /// the columns of the basic z in the order of `slist`. The entering
    /// column is needed on these rows only.
    gmat: Vec<f64>,
    gl: Vec<usize>,
    pos_g: Vec<usize>,
    nw: usize,
    /// Basic values: `x[i]` of the basic `w_i` (by row), `xs[k]` of the
    /// basic z of `slist[k]`.
    x: Vec<f64>,
    xs: Vec<f64>,
    /// The entering column: on the basic z (`ds`, by position in `slist`)
    /// and on the basic w (`d`, by row), with the magnitudes of their terms.
    ds: Vec<f64>,
    dsabs: Vec<f64>,
    d: Vec<f64>,
    dabs: Vec<f64>,
    /// The entering column of `A` on the rows `R` (by position in `rlist`).
    entering_rows: Vec<f64>,
    /// The basic-w part of the entering column on the rows of `G`, and the
    /// magnitudes of its terms.
    acc: Vec<f64>,
    acc_abs: Vec<f64>,
    /// `A[i, S]` of one row `i` (a row that enters or leaves `R`).
    row: Vec<f64>,
    /// `B x` and the magnitudes of its terms, row by row (the drift check
    /// and the basic values).
    row_sums: Vec<f64>,
    row_magnitudes: Vec<f64>,
}

impl BlockBasis {
    pub(super) fn reserve(&mut self, cap: usize) {
        for v in [
            &mut self.x,
            &mut self.xs,
            &mut self.ds,
            &mut self.dsabs,
            &mut self.d,
            &mut self.dabs,
            &mut self.entering_rows,
            &mut self.acc,
            &mut self.acc_abs,
            &mut self.row,
            &mut self.row_sums,
            &mut self.row_magnitudes,
        ] {
            v.resize(cap + 1, 0.0);
        }
        for v in [
            &mut self.slist,
            &mut self.rlist,
            &mut self.pos_r,
            &mut self.pos_s,
            &mut self.gl,
            &mut self.pos_g,
        ] {
            v.resize(cap + 1, 0);
        }
    }

    /// Forget the inverse (another matrix, or another run changed the basis).
    pub(super) fn invalidate_inverse(&mut self) {
        self.inverse_current = false;
    }

    /// Grow the two `cap x cap` arrays (the inverse and `G`) now rather than
    /// at the first run, so that a time integrator that reserves for its
    /// largest LCP allocates nothing when its first contact comes.
    pub(super) fn reserve_squares(&mut self, cap: usize) {
        grow_square(&mut self.inverse, cap);
        grow_square(&mut self.gmat, cap);
    }

    /// The basis of the cold start: every `w_i` basic, `x = q`, `F` empty.
    pub(super) fn start_cold(&mut self, problem: &ScaledProblem, cap: usize) {
        let n = problem.n;
        self.n = n;
        grow_square(&mut self.inverse, cap);
        grow_square(&mut self.gmat, cap);
        self.m = 0;
        for i in 0..n {
            self.pos_r[i] = NONE;
            self.x[i] = problem.q[i];
            self.gl[i] = i;
            self.pos_g[i] = i;
        }
        self.nw = n;
        self.pos_s[..=n].fill(NONE);
        // F is empty: its inverse is current, and every pivot keeps it so.
        self.inverse_current = true;
        self.inverse_updates = 0;
    }

    /// Start from the complementary basis of `set` (the basic z of a
    /// previous solution or of a terminal basis) with the covering vector
    /// `d = B 1`, so that `B^-1 d = 1` and `z0 = max_i(-x_i)` makes every
    /// basic value nonnegative: Lemke's method from there usually needs a
    /// few pivots where the cold start needs about `m`. `d` may have
    /// entries of any sign, so a ray proves nothing here (the caller then
    /// starts cold).
    ///
    /// With `cover` [`WarmCover::Negative`], `d = B e_V` instead, where `V`
    /// are the basic variables whose values (computed afresh) are negative:
    /// `z0` then enters only those rows, and the basic values that are
    /// right are left exactly as they are (the repair of a terminal basis).
    ///
    /// Replaces the covering vector of `problem`. Returns `false` if the
    /// basis is numerically singular.
    pub(super) fn start_warm(
        &mut self,
        problem: &mut ScaledProblem,
        cap: usize,
        set: &[usize],
        factor: &mut SharedFactor,
        cover: WarmCover,
    ) -> bool {
        let n = problem.n;
        self.n = n;
        let m = set.len();
        // The inverse already inverts this basis (the last one of the
        // previous solve of the same matrix, or the one just polished with
        // it): keep it and its order, unless many updates have worn its
        // accuracy.
        let keep = self.inverse_current
            && self.inverse_updates <= INVERSE_UPDATE_LIMIT
            && m == self.m
            && self.slist[..m].iter().all(|&s| s - n < n)
            && set
                .iter()
                .all(|&j| self.pos_s[j] != NONE && self.pos_r[j] != NONE);
        if !keep {
            grow_square(&mut self.inverse, cap);
            self.pos_r[..n].fill(NONE);
            self.pos_s[..=n].fill(NONE);
            for (k, &j) in set.iter().enumerate() {
                self.slist[k] = n + j;
                self.pos_s[j] = k;
                self.rlist[k] = j;
                self.pos_r[j] = k;
            }
        }
        self.m = m;
        grow_square(&mut self.gmat, cap);
        self.nw = 0;
        for i in 0..n {
            if self.pos_r[i] == NONE {
                self.gl[self.nw] = i;
                self.pos_g[i] = self.nw;
                self.nw += 1;
            } else {
                self.pos_g[i] = NONE;
            }
        }
        for k in 0..m {
            self.g_set_col(problem, k, self.slist[k] - n);
        }
        // (The factorization does not involve the covering vector: `z0` is
        // not basic yet.)
        if keep {
            self.basic_values(problem, false);
        } else {
            self.inverse_current = false;
            if !self.refactor(problem, factor, false) {
                return false;
            }
            self.inverse_current = true;
        }
        // d = B u: the columns of B are e_i for a basic w_i and -A[:, j] for
        // a basic z_j; u = 1, or the indicator of the negative basic values.
        let all = cover == WarmCover::All;
        for i in 0..n {
            problem.cover[i] = if self.pos_r[i] == NONE && (all || self.x[i] < 0.0) {
                1.0
            } else {
                0.0
            };
        }
        for k in 0..m {
            if all || self.xs[k] < 0.0 {
                let j = self.slist[k] - n;
                kernels::axpy(
                    &mut problem.cover[..n],
                    &problem.a[j * n..(j + 1) * n],
                    -1.0,
                );
            }
        }
        true
    }

    /// Whether every basic value is nonnegative (possible on a warm start):
    /// then the basis is a solution, with nothing to pivot.
    pub(super) fn feasible(&self) -> bool {
        (0..self.n).all(|i| self.pos_r[i] != NONE || self.x[i] >= 0.0)
            && self.xs[..self.m].iter().all(|&v| v >= 0.0)
    }

    /// `row = A[i, S]`: row `i` of the columns of the basic z (so that
    /// `y = C[i, S] F^-1` has entries `-row . F^-1[:, p]`).
    fn gather_row(&mut self, problem: &ScaledProblem, i: usize) {
        let (n, m) = (self.n, self.m);
        for k in 0..m {
            let c = self.slist[k] - n;
            self.row[k] = if c < n {
                problem.a[i + c * n]
            } else {
                problem.cover[i]
            };
        }
    }

    /// `G[:, k] = A[rows of G, c]` (`c = n`: the covering vector).
    fn g_set_col(&mut self, problem: &ScaledProblem, k: usize, c: usize) {
        let (ld, nw) = (self.n, self.nw);
        let col = problem.col(c);
        let gcol = &mut self.gmat[k * ld..k * ld + nw];
        for (g, &i) in gcol.iter_mut().zip(&self.gl[..nw]) {
            *g = col[i];
        }
    }

    /// Row `i` leaves G (its `w` leaves the basis); `ncols` columns.
    fn g_remove_row(&mut self, i: usize, ncols: usize) {
        let ld = self.n;
        let pi = self.pos_g[i];
        let last = self.nw - 1;
        if pi != last {
            for k in 0..ncols {
                self.gmat[pi + k * ld] = self.gmat[last + k * ld];
            }
            self.gl[pi] = self.gl[last];
            self.pos_g[self.gl[pi]] = pi;
        }
        self.pos_g[i] = NONE;
        self.nw = last;
    }

    /// Write row `j` of A (on the columns of `slist[..ncols]`) into row
    /// position `pg` of G.
    fn g_write_row(&mut self, problem: &ScaledProblem, pg: usize, j: usize, ncols: usize) {
        let (n, ld) = (self.n, self.n);
        for k in 0..ncols {
            let c = self.slist[k] - n;
            self.gmat[pg + k * ld] = if c < n {
                problem.a[j + c * n]
            } else {
                problem.cover[j]
            };
        }
        self.gl[pg] = j;
        self.pos_g[j] = pg;
    }

    /// z-type `e` enters, `w_i` leaves: border the inverse. One pass over
    /// `F^-1`: for each column, `y_p = C[i, S] F^-1[:, p]` and the update.
    fn grow(&mut self, problem: &ScaledProblem, e: usize, i: usize, theta: f64) {
        self.inverse_updates += 1;
        let (n, m, ld) = (self.n, self.m, self.n);
        self.gather_row(problem, i);
        let delta = self.d[i];
        let (row, ds) = (&self.row[..m], &self.ds[..m]);
        for p in 0..m {
            let fcol = &mut self.inverse[p * ld..p * ld + m + 1];
            let y = -kernels::dot(&fcol[..m], row);
            let coef = y / delta;
            if coef != 0.0 {
                kernels::axpy(&mut fcol[..m], ds, coef);
            }
            fcol[m] = -coef;
        }
        for k in 0..m {
            self.inverse[k + m * ld] = -self.ds[k] / delta;
        }
        self.inverse[m + m * ld] = 1.0 / delta;
        self.slist[m] = e;
        self.pos_s[e - n] = m;
        self.rlist[m] = i;
        self.pos_r[i] = m;
        self.xs[m] = theta;
        self.m = m + 1;
        self.g_set_col(problem, m, e - n);
        self.g_remove_row(i, m + 1);
    }

    /// z-type `e` enters, z-type `l` leaves: replace a column of F.
    fn replace_col(&mut self, problem: &ScaledProblem, e: usize, l: usize, theta: f64) {
        self.inverse_updates += 1;
        let (n, m, ld) = (self.n, self.m, self.n);
        let k0 = self.pos_s[l - n];
        let delta = self.ds[k0];
        for p in 0..m {
            let fcol = &mut self.inverse[p * ld..p * ld + m];
            let t = fcol[k0];
            if t != 0.0 {
                let t = t / delta;
                kernels::axpy(fcol, &self.ds[..m], -t);
                fcol[k0] = t;
            }
        }
        self.pos_s[l - n] = NONE;
        self.slist[k0] = e;
        self.pos_s[e - n] = k0;
        self.xs[k0] = theta;
        self.g_set_col(problem, k0, e - n);
    }

    /// `w_j` enters, z-type `l` leaves: remove a row and a column of F.
    fn shrink(&mut self, problem: &ScaledProblem, j: usize, l: usize, theta: f64) {
        self.inverse_updates += 1;
        let (n, m, ld) = (self.n, self.m, self.n);
        let k0 = self.pos_s[l - n];
        let p0 = self.pos_r[j];
        let delta = self.ds[k0];
        for p in 0..m {
            if p == p0 {
                continue;
            }
            let fcol = &mut self.inverse[p * ld..p * ld + m];
            let t = fcol[k0];
            if t != 0.0 {
                let t = t / delta;
                kernels::axpy(fcol, &self.ds[..m], -t);
                fcol[k0] = t; // junk row k0, overwritten below
            }
        }
        let last = m - 1;
        if p0 != last {
            for k in 0..m {
                self.inverse[k + p0 * ld] = self.inverse[k + last * ld];
            }
            self.rlist[p0] = self.rlist[last];
            self.pos_r[self.rlist[p0]] = p0;
        }
        if k0 != last {
            for p in 0..last {
                self.inverse[k0 + p * ld] = self.inverse[last + p * ld];
            }
            self.slist[k0] = self.slist[last];
            self.pos_s[self.slist[k0] - n] = k0;
            self.xs[k0] = self.xs[last];
            let nw = self.nw;
            self.gmat.copy_within(last * ld..last * ld + nw, k0 * ld);
        }
        self.pos_r[j] = NONE;
        self.pos_s[l - n] = NONE;
        self.x[j] = theta;
        self.m = last;
        let pg = self.nw;
        self.nw += 1;
        self.g_write_row(problem, pg, j, last);
    }

    /// `w_j` enters, `w_i` leaves: replace a row of F (one pass over
    /// `F^-1` after the pivot column).
    fn replace_row(&mut self, problem: &ScaledProblem, j: usize, i: usize, theta: f64) {
        self.inverse_updates += 1;
        let (m, ld) = (self.m, self.n);
        let p0 = self.pos_r[j];
        self.gather_row(problem, i);
        let (row, u) = (&self.row[..m], &self.ds[..m]);
        // u = F^-1[:, p0] (the entering column), y_p0 = -row . u = -d_i.
        let yp0 = -kernels::dot(u, row);
        for p in 0..m {
            if p == p0 {
                continue;
            }
            let fcol = &mut self.inverse[p * ld..p * ld + m];
            let y = -kernels::dot(fcol, row);
            let t = y / yp0;
            if t != 0.0 {
                kernels::axpy(fcol, u, -t);
            }
        }
        for k in 0..m {
            self.inverse[k + p0 * ld] = self.ds[k] / yp0;
        }
        self.rlist[p0] = i;
        self.pos_r[i] = p0;
        self.pos_r[j] = NONE;
        self.x[j] = theta;
        let pg = self.pos_g[i];
        self.pos_g[i] = NONE;
        self.g_write_row(problem, pg, j, m);
    }

    /// Largest relative residual of a row of `B x = q` for the current
    /// basic values (each row relative to the magnitudes of its terms).
    fn drift(&mut self, problem: &ScaledProblem) -> f64 {
        let (n, m) = (self.n, self.m);
        let acc = &mut self.row_sums[..n];
        let mag = &mut self.row_magnitudes[..n];
        acc.fill(0.0);
        mag.fill(0.0);
        for k in 0..m {
            let xk = self.xs[k];
            if xk != 0.0 {
                let col = problem.col(self.slist[k] - n);
                for ((ai, mi), v) in acc.iter_mut().zip(mag.iter_mut()).zip(col) {
                    let t = v * xk;
                    *ai += t;
                    *mi += t.abs();
                }
            }
        }
        let mut err: f64 = 0.0;
        for i in 0..n {
            let xi = if self.pos_r[i] == NONE {
                self.x[i]
            } else {
                0.0
            };
            // B x = x_w - sum_k xs_k col_k
            let scale = problem.q[i].abs() + xi.abs() + mag[i];
            let e = (problem.q[i] - xi + acc[i]).abs();
            if e > 0.0 {
                err = err.max(e / scale);
            }
        }
        if err.is_finite() {
            err
        } else {
            f64::INFINITY
        }
    }

    /// Refactorize F from the problem data and recompute the basic values
    /// (with `keep_zeros`, exactly zero basic values stay exactly zero).
    fn refactor(
        &mut self,
        problem: &ScaledProblem,
        factor: &mut SharedFactor,
        keep_zeros: bool,
    ) -> bool {
        self.inverse_updates = 0;
        let (n, m, ld) = (self.n, self.m, self.n);
        let (rl, sl) = (&self.rlist, &self.slist);
        let lu = factor.take_for_other();
        let factored = lu.factor_from(m, |p, k| -problem.col(sl[k] - n)[rl[p]]);
        if factored.is_err() {
            return false;
        }
        lu.inverse_into(&mut self.inverse, ld);
        self.basic_values(problem, keep_zeros);
        true
    }

    /// The basic values from the inverse: `xs = F^-1 q_R` and the basic `w`.
    fn basic_values(&mut self, problem: &ScaledProblem, keep_zeros: bool) {
        let (n, m, ld) = (self.n, self.m, self.n);
        // xs = F^-1 q_R, x_i = q_i + sum_k xs_k col_k[i]. Basic values that
        // are exactly zero (degenerate) stay exactly zero, so that the
        // lexicographic rule keeps seeing the degeneracy.
        for k in 0..m {
            let mut s = 0.0;
            for p in 0..m {
                s += self.inverse[k + p * ld] * problem.q[self.rlist[p]];
            }
            if !keep_zeros || self.xs[k] != 0.0 {
                self.xs[k] = s;
            }
        }
        let acc = &mut self.row_sums[..n];
        acc.copy_from_slice(&problem.q[..n]);
        for k in 0..m {
            let xk = self.xs[k];
            let col = problem.col(self.slist[k] - n);
            for (xi, v) in acc.iter_mut().zip(col) {
                *xi += v * xk;
            }
        }
        for i in 0..n {
            if self.pos_r[i] == NONE && (!keep_zeros || self.x[i] != 0.0) {
                self.x[i] = acc[i];
            }
        }
    }

    /// The solution of the complementary basis of `set` from the inverse
    /// the pivots kept up to date, instead of a fresh factorization:
    /// `z_S = F^-1 q_R` (`F = -A[R, S]`, `R = S` for the complementary
    /// basis) refined with the residual `q_R + A[R, S] z_S` until the
    /// correction is at round-off (at most `REFINEMENT_STEPS` times), into
    /// `out[j]` for `j` in `set`. `z` and `residual` are workspace of length
    /// at least `m`. Returns `false` if the inverse is not that of the basis
    /// of `set` or the refinement does not converge (then the caller
    /// factors afresh).
    pub(super) fn solve_complementary(
        &mut self,
        problem: &ScaledProblem,
        set: &[usize],
        z: &mut [f64],
        residual: &mut [f64],
        out: &mut [f64],
    ) -> bool {
        const REFINEMENT_STEPS: usize = 3;
        let (n, m, ld) = (self.n, self.m, self.n);
        if !self.inverse_current || m != set.len() {
            return false;
        }
        // The same set of basic z (no z0) and of nonbasic w as `set`.
        if set
            .iter()
            .any(|&j| self.pos_s[j] == NONE || self.pos_r[j] == NONE)
            || self.slist[..m].iter().any(|&s| s - n >= n)
        {
            return false;
        }
        let (inverse, a, q) = (&self.inverse, &problem.a, &problem.q);
        let (rlist, slist) = (&self.rlist[..m], &self.slist[..m]);
        let z = &mut z[..m];
        let residual = &mut residual[..m];
        // z = F^-1 q_R (column p of the inverse holds F^-1[:, p]).
        z.fill(0.0);
        for (p, &row) in rlist.iter().enumerate() {
            kernels::axpy(z, &inverse[p * ld..p * ld + m], q[row]);
        }
        let terms = rlist.iter().fold(0.0f64, |t, &row| t.max(q[row].abs()));
        let mut converged = false;
        for step in 0..=REFINEMENT_STEPS {
            // residual = q_R + A[R, S] z: zero to the round-off of its terms
            // (A is equilibrated: its entries are at most 1) when converged.
            for (p, &row) in rlist.iter().enumerate() {
                residual[p] = q[row];
            }
            let mut size = 0.0f64;
            for (k, &s) in slist.iter().enumerate() {
                let column = &a[(s - n) * n..(s - n + 1) * n];
                for (p, &row) in rlist.iter().enumerate() {
                    residual[p] += column[row] * z[k];
                }
                size = size.max(z[k].abs());
            }
            let largest = residual.iter().fold(0.0f64, |t, r| t.max(r.abs()));
            if largest <= 64.0 * f64::EPSILON * (terms + size) {
                converged = true;
                break;
            }
            if step == REFINEMENT_STEPS {
                break;
            }
            // z += F^-1 residual.
            for (p, &rp) in residual.iter().enumerate() {
                if rp != 0.0 {
                    kernels::axpy(z, &inverse[p * ld..p * ld + m], rp);
                }
            }
        }
        if !converged {
            // Worn by its updates: re-factor at the next warm start.
            self.inverse_current = false;
            return false;
        }
        for (k, &s) in slist.iter().enumerate() {
            out[s - n] = z[k];
        }
        true
    }
}

impl BasisRepresentation for BlockBasis {
    fn entering_column(&mut self, problem: &ScaledProblem, entering: usize, tol: &RatioTolerances) {
        let (n, m, ld) = (self.n, self.m, self.n);
        // The basic-z part `ds`.
        if entering < n {
            let p0 = self.pos_r[entering];
            self.ds[..m].copy_from_slice(&self.inverse[p0 * ld..p0 * ld + m]);
            let (ds, dsabs) = (&self.ds[..m], &mut self.dsabs[..m]);
            inverse_column_magnitudes(dsabs, ds, &self.inverse, ld, m, tol.row_relative);
        } else {
            let col = problem.col(entering - n); // (n: z0)
            for p in 0..m {
                self.entering_rows[p] = -col[self.rlist[p]];
            }
            let ds = &mut self.ds[..m];
            let dsabs = &mut self.dsabs[..m];
            ds.fill(0.0);
            dsabs.fill(0.0);
            for p in 0..m {
                let ap = self.entering_rows[p];
                if ap != 0.0 {
                    let fcol = &self.inverse[p * ld..p * ld + m];
                    kernels::axpy_abs(ds, dsabs, fcol, ap, ap.abs());
                }
            }
        }
        // The basic-w part on the rows of G only, then scattered to d and
        // dabs (indexed by row; rows in R are not used).
        let nw = self.nw;
        let acc = &mut self.acc[..nw];
        let acc_abs = &mut self.acc_abs[..nw];
        acc.fill(0.0);
        acc_abs.fill(0.0);
        for k in 0..m {
            let dk = self.ds[k];
            if dk != 0.0 {
                let gcol = &self.gmat[k * ld..k * ld + nw];
                kernels::axpy_abs(acc, acc_abs, gcol, dk, self.dsabs[k]);
            }
        }
        let (d, dabs, gl) = (&mut self.d[..n], &mut self.dabs[..n], &self.gl[..nw]);
        if entering < n {
            for (pg, &i) in gl.iter().enumerate() {
                d[i] = acc[pg];
                dabs[i] = acc_abs[pg];
            }
        } else {
            let col = problem.col(entering - n);
            for (pg, &i) in gl.iter().enumerate() {
                d[i] = acc[pg] - col[i];
                dabs[i] = acc_abs[pg] + col[i].abs();
            }
        }
    }

    fn ratio_test(
        &self,
        tied: &mut Vec<(usize, f64)>,
        first: bool,
        tolerances: &RatioTolerances,
    ) -> bool {
        let m = self.m;
        let (x, d, dabs, gl) = (&self.x, &self.d, &self.dabs, &self.gl[..self.nw]);
        let (xs, ds, dsabs, sl) = (
            &self.xs[..m],
            &self.ds[..m],
            &self.dsabs[..m],
            &self.slist[..m],
        );
        // Over the basic w (key: the row) and the basic z (key: the variable).
        let basic_w = gl.iter().map(move |&i| (i, x[i], d[i], dabs[i]));
        let basic_z = (0..m).map(move |k| (sl[k], xs[k], ds[k], dsabs[k]));
        ratio_test(tied, basic_w.chain(basic_z), first, tolerances)
    }

    fn artificial_key(&self, tied: &[(usize, f64)], n: usize) -> Option<usize> {
        tied.iter().any(|t| t.0 == 2 * n).then_some(2 * n)
    }

    fn lexicographic(&self, problem: &ScaledProblem, ties: &mut Ties) -> usize {
        let (n, m, ld) = (self.n, self.m, self.n);
        let (pos_r, pos_s, sl) = (&self.pos_r, &self.pos_s, &self.slist[..m]);
        let (inverse, a, cover) = (&self.inverse, &problem.a, &problem.cover);
        ties.lexicographic(
            n,
            |j| (pos_r[j] == NONE).then_some(j),
            |j| {
                let p = pos_r[j];
                inverse[p * ld..p * ld + m]
                    .iter()
                    .fold(0.0f64, |mx, v| mx.max(v.abs()))
            },
            |key, j, cs| {
                let p = pos_r[j];
                if key >= n {
                    (inverse[pos_s[key - n] + p * ld], cs)
                } else {
                    let (mut s, mut mag) = (0.0, 0.0);
                    for (k, &v) in sl.iter().enumerate() {
                        let c = v - n;
                        let aik = if c < n { a[key + c * n] } else { cover[key] };
                        let t = aik * inverse[k + p * ld];
                        s += t;
                        mag += t.abs();
                    }
                    (s, mag)
                }
            },
        )
    }

    fn pivot(
        &mut self,
        problem: &ScaledProblem,
        entering: usize,
        leaving: usize,
        tied: &[(usize, f64)],
    ) -> usize {
        let (n, m) = (self.n, self.m);
        let (lx, ld) = if leaving >= n {
            let k0 = self.pos_s[leaving - n];
            (self.xs[k0], self.ds[k0])
        } else {
            (self.x[leaving], self.d[leaving])
        };
        let theta = lx / ld;
        for &i in &self.gl[..self.nw] {
            self.x[i] -= theta * self.d[i];
        }
        kernels::axpy(&mut self.xs[..m], &self.ds[..m], -theta);
        // The other tied rows are degenerate now: make them exactly so.
        for t in tied {
            if t.0 >= n {
                self.xs[self.pos_s[t.0 - n]] = 0.0;
            } else {
                self.x[t.0] = 0.0;
            }
        }
        match (entering >= n, leaving >= n) {
            (true, false) => self.grow(problem, entering, leaving, theta),
            (true, true) => self.replace_col(problem, entering, leaving, theta),
            (false, true) => self.shrink(problem, entering, leaving, theta),
            (false, false) => self.replace_row(problem, entering, leaving, theta),
        }
        leaving
    }

    fn keep_accurate(
        &mut self,
        problem: &ScaledProblem,
        factor: &mut SharedFactor,
        pivots: usize,
    ) -> bool {
        !(pivots % CHECK_EVERY == 0
            && self.drift(problem) > 1e-10
            && !self.refactor(problem, factor, true))
    }

    fn collect(&self, n: usize, terminal: &mut Terminal) {
        terminal.set.clear();
        for k in 0..self.m {
            let j = self.slist[k] - n;
            if j < n {
                terminal.set.push(j);
                terminal.values[j] = self.xs[k];
            }
        }
    }
}
