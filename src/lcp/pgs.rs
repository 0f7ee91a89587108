//! Projected Gauss–Seidel (SOR), scalar and block.

use faer::{Col, Mat};

use super::problem::compute_w;
use super::solution::ResidualWork;
use super::{Lcp, LcpError, LcpSolution, LcpSolver, Lemke};

/// Largest block solved by enumerating its complementary bases; larger
/// blocks are solved by a nested [`Lemke`].
const ENUM_MAX: usize = 4;

/// Relative size below which a computed block right-hand side is round-off.
const SNAP: f64 = 1e-13;

/// Projected Gauss–Seidel with relaxation (PSOR), in scalar or block mode.
///
/// * Scalar mode (the problem has no block sizes): one unknown at a time,
///   `z_i <- max(0, z_i - omega (A z + q)_i / A_ii)`; every `A_ii` must be
///   positive ([`LcpError::NonPositiveDiagonal`] otherwise).
/// * Block mode (the problem has [block sizes](Lcp::block_sizes)): one
///   block at a time, the small LCP of the diagonal block (with the other
///   unknowns fixed) is solved exactly and the block is relaxed towards its
///   solution, `z_b <- max(0, (1 - omega) z_b + omega z_b*)`. Blocks of up
///   to 4 unknowns are solved by enumerating their complementary bases in a
///   fixed order (by number of basic unknowns, then binary order) and
///   taking the first whose solution verifies (else the best one: the
///   final check decides); larger blocks by Lemke.
///
/// The iteration stops when the [residual](super::residual) is at most the
/// tolerance (checked on a freshly recomputed `w = A z + q`), or fails with
/// [`LcpError::IterationLimit`] and the residual reached. A warm start
/// starts the sweeps from the previous `z` (clamped to `z >= 0`).
///
/// Defaults: relaxation 1 (plain Gauss–Seidel), tolerance `1e-12`,
/// 10 000 sweeps. Each `with_*` returns the solver and never fails; every
/// setting has a getter of its bare name, and the values are checked by
/// [`check_settings`](LcpSolver::check_settings) and at the start of every
/// solve ([`LcpError::InvalidParameter`]).
pub struct Pgs {
    relaxation: f64,
    tolerance: f64,
    max_iterations: usize,
    work: PgsWork,
}

impl Default for Pgs {
    fn default() -> Self {
        Pgs {
            relaxation: 1.0,
            tolerance: 1e-12,
            max_iterations: 10_000,
            work: PgsWork::default(),
        }
    }
}

impl std::fmt::Debug for Pgs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pgs")
            .field("relaxation", &self.relaxation)
            .field("tolerance", &self.tolerance)
            .field("max_iterations", &self.max_iterations)
            .finish_non_exhaustive()
    }
}

impl Pgs {
    /// A solver with the default options.
    pub fn new() -> Self {
        Self::default()
    }

    /// The relaxation factor `omega` (default 1). Must be in `(0, 2)`
    /// ([`LcpError::InvalidParameter`] with `name = "Pgs::relaxation"` from
    /// [`check_settings`](LcpSolver::check_settings) and every solve).
    pub fn with_relaxation(mut self, omega: f64) -> Self {
        self.relaxation = omega;
        self
    }

    /// The tolerance on the [residual](super::residual) (default `1e-12`).
    /// Must be in `(0, 1)` ([`LcpError::InvalidParameter`] with
    /// `name = "Pgs::tolerance"` from
    /// [`check_settings`](LcpSolver::check_settings) and every solve).
    pub fn with_tolerance(mut self, tol: f64) -> Self {
        self.tolerance = tol;
        self
    }

    /// The largest number of sweeps (default 10 000). Must be positive
    /// ([`LcpError::InvalidParameter`] with `name = "Pgs::max_iterations"`
    /// from [`check_settings`](LcpSolver::check_settings) and every solve).
    pub fn with_max_iterations(mut self, max: usize) -> Self {
        self.max_iterations = max;
        self
    }

    /// The relaxation factor.
    pub fn relaxation(&self) -> f64 {
        self.relaxation
    }

    /// The tolerance on the residual.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The largest number of sweeps.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }
}

#[derive(Default)]
struct PgsWork {
    z: Vec<f64>,
    w: Vec<f64>,
    basic: Vec<bool>,
    res: ResidualWork,
    /// Nested solver for blocks larger than `ENUM_MAX`.
    sub: Option<Box<SubSolver>>,
}

struct SubSolver {
    lcp: Lcp,
    lemke: Lemke,
    sol: LcpSolution,
}

impl PgsWork {
    fn reserve(&mut self, n: usize) {
        if self.z.len() < n {
            self.z.resize(n, 0.0);
            self.w.resize(n, 0.0);
            self.basic.resize(n, false);
        }
        self.res.reserve(n);
    }
}

impl LcpSolver for Pgs {
    fn reserve(&mut self, dim: usize) {
        self.work.reserve(dim);
    }

    fn name(&self) -> &'static str {
        "pgs"
    }

    /// Every setting in its range: the relaxation in `(0, 2)`, the
    /// tolerance in `(0, 1)`, at least one sweep.
    fn check_settings(&self) -> Result<(), LcpError> {
        if !(self.relaxation > 0.0 && self.relaxation < 2.0) {
            return Err(LcpError::InvalidParameter {
                name: "Pgs::relaxation",
                value: self.relaxation,
            });
        }
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(LcpError::InvalidParameter {
                name: "Pgs::tolerance",
                value: self.tolerance,
            });
        }
        if self.max_iterations == 0 {
            return Err(LcpError::InvalidParameter {
                name: "Pgs::max_iterations",
                value: 0.0,
            });
        }
        Ok(())
    }

    fn solve_into(
        &mut self,
        lcp: &Lcp,
        solution: &mut LcpSolution,
        warm_start: bool,
    ) -> Result<(), LcpError> {
        self.check_settings()?;
        let n = lcp.dim();
        let a = lcp.matrix();
        let q = lcp.q();
        let blocks = lcp.block_sizes();
        if blocks.is_none() {
            for i in 0..n {
                let v = a[(i, i)];
                if v <= 0.0 {
                    return Err(LcpError::NonPositiveDiagonal { index: i, value: v });
                }
            }
        }
        let omega = self.relaxation;
        let work = &mut self.work;
        work.reserve(n);
        let warm =
            warm_start && solution.dim() == n && n > 0 && solution.z.iter().all(|v| v.is_finite());
        {
            let z = &mut work.z[..n];
            if warm {
                for (zi, &s) in z.iter_mut().zip(&solution.z) {
                    *zi = s.max(0.0);
                }
            } else {
                z.fill(0.0);
            }
        }
        compute_w(a, q, &work.z[..n], &mut work.w[..n]);
        let mut residual = work.res.residual(a, q, &work.z[..n], &work.w[..n]);
        let mut iterations = 0;
        while residual > self.tolerance {
            if iterations == self.max_iterations {
                // The data are finite (`Lcp::new` checks): an infinite
                // residual of a finite `z` is an overflow of `A z + q` or of
                // the residual's sums, not a lack of convergence.
                if residual == f64::INFINITY && work.z[..n].iter().all(|v| v.is_finite()) {
                    return Err(LcpError::Overflow {
                        detail: format!(
                            "PGS, after {iterations} sweeps: computing w = A z + q or the \
                             residual on the original data left the floating-point range, \
                             so no iterate can be verified"
                        ),
                    });
                }
                return Err(LcpError::IterationLimit {
                    iterations,
                    residual,
                });
            }
            iterations += 1;
            match blocks {
                None => {
                    let (z, w) = (&mut work.z[..n], &mut work.w[..n]);
                    for i in 0..n {
                        let zi = z[i];
                        let znew = (zi - omega * w[i] / a[(i, i)]).max(0.0);
                        let delta = znew - zi;
                        if delta != 0.0 {
                            z[i] = znew;
                            add_column(a, i, delta, w);
                        }
                    }
                }
                Some(bs) => {
                    let mut start = 0;
                    for (b, &k) in bs.iter().enumerate() {
                        block_step(work, lcp, b, start, k, omega)?;
                        start += k;
                    }
                }
            }
            // The residual is checked after sweeps 1, 2, 4, 8, 12, ... (and
            // the last) on a freshly recomputed w = A z + q (the running w
            // drifts, and an exact zero such as Tm of an open frictional
            // pair must be seen as zero).
            let check = iterations <= 2 || iterations % 4 == 0 || iterations == self.max_iterations;
            if check {
                compute_w(a, q, &work.z[..n], &mut work.w[..n]);
                residual = work.res.residual(a, q, &work.z[..n], &work.w[..n]);
            }
        }
        solution.resize(n);
        solution.z.copy_from_slice(&work.z[..n]);
        solution.w.copy_from_slice(&work.w[..n]);
        for (b, &zi) in solution.basic.iter_mut().zip(&work.z[..n]) {
            *b = zi > 0.0;
        }
        solution.pivots = 0;
        solution.factorizations = 0;
        solution.iterations = iterations;
        solution.residual = residual;
        solution.warm_started = warm;
        Ok(())
    }
}

/// `w += delta A[:, j]`.
fn add_column(a: faer::MatRef<'_, f64>, j: usize, delta: f64, w: &mut [f64]) {
    match a.col(j).try_as_col_major() {
        Some(col) => crate::kernels::axpy(w, col.as_slice(), delta),
        None => {
            let col = a.col(j);
            for (k, wk) in w.iter_mut().enumerate() {
                *wk += col[k] * delta;
            }
        }
    }
}

/// One block step: solve the diagonal block's LCP exactly and relax.
fn block_step(
    work: &mut PgsWork,
    lcp: &Lcp,
    b: usize,
    start: usize,
    k: usize,
    omega: f64,
) -> Result<(), LcpError> {
    let a = lcp.matrix();
    let n = lcp.dim();
    let end = start + k;
    let mut znew = [0.0f64; ENUM_MAX];
    let ok = if k <= ENUM_MAX {
        let mut ab = [0.0f64; ENUM_MAX * ENUM_MAX];
        let mut qb = [0.0f64; ENUM_MAX];
        for i in 0..k {
            let wi = work.w[start + i];
            let (mut s, mut mag) = (wi, wi.abs());
            for j in 0..k {
                let v = a[(start + i, start + j)];
                ab[i + j * k] = v;
                let t = v * work.z[start + j];
                s -= t;
                mag += t.abs();
            }
            // q_b = w_b - A_bb z_b cancels: a value within round-off of
            // zero is zero (the Tm rows of a frictional block are exactly
            // zero, and a negative round-off there makes the block
            // infeasible).
            qb[i] = if s.abs() <= SNAP * mag { 0.0 } else { s };
        }
        solve_small(k, &ab[..k * k], &qb[..k], &mut znew[..k])
    } else {
        let sub = work.sub.get_or_insert_with(|| {
            Box::new(SubSolver {
                lcp: Lcp {
                    matrix: Mat::zeros(k, k),
                    q: Col::zeros(k),
                    blocks: None,
                    covering: None,
                    matrix_version: super::problem::next_matrix_version(),
                    continues: None,
                },
                lemke: Lemke::default(),
                sol: LcpSolution::default(),
            })
        });
        sub.lcp.matrix.resize_with(k, k, |_, _| 0.0);
        sub.lcp.matrix_version = super::problem::next_matrix_version();
        sub.lcp.continues = None;
        sub.lcp.q.resize_with(k, |_| 0.0);
        for i in 0..k {
            let mut s = work.w[start + i];
            for j in 0..k {
                let v = a[(start + i, start + j)];
                sub.lcp.matrix[(i, j)] = v;
                s -= v * work.z[start + j];
            }
            sub.lcp.q[i] = s;
        }
        let ok = sub.lemke.solve_into(&sub.lcp, &mut sub.sol, false).is_ok();
        if ok {
            // Relax directly from the sub-solution.
            for i in 0..k {
                let zi = work.z[start + i];
                let zr = ((1.0 - omega) * zi + omega * sub.sol.z[i]).max(0.0);
                let delta = zr - zi;
                if delta != 0.0 {
                    work.z[start + i] = zr;
                    add_column(a, start + i, delta, &mut work.w[..n]);
                }
            }
            return Ok(());
        }
        false
    };
    if !ok {
        return Err(LcpError::SingularBlock {
            block: b,
            start,
            end,
        });
    }
    for (i, &zn) in znew.iter().enumerate().take(k) {
        let zi = work.z[start + i];
        let zr = ((1.0 - omega) * zi + omega * zn).max(0.0);
        let delta = zr - zi;
        if delta != 0.0 {
            work.z[start + i] = zr;
            add_column(a, start + i, delta, &mut work.w[..n]);
        }
    }
    Ok(())
}

/// Solve the LCP `(A, q)` of dimension `k <= 4` exactly by enumerating
/// complementary bases: by number of basic `z`, then in binary order; the
/// first basis whose solution has a dimensionless residual below `1e-12`
/// wins; failing that, the one with the smallest residual. Returns `false`
/// only if every basis is singular. `A` is column-major.
pub(crate) fn solve_small(k: usize, a: &[f64], q: &[f64], z: &mut [f64]) -> bool {
    debug_assert!(k <= ENUM_MAX);
    if q[..k].iter().all(|&v| v >= 0.0) {
        z[..k].fill(0.0);
        return true;
    }
    let mut best = f64::INFINITY;
    let mut best_z = [0.0f64; ENUM_MAX];
    for count in 1..=k {
        for mask in 0u32..(1u32 << k) {
            if mask.count_ones() as usize != count {
                continue;
            }
            let mut cand = [0.0f64; ENUM_MAX];
            if !basis_solution(k, a, q, mask, &mut cand) {
                continue;
            }
            let r = small_residual(k, a, q, &cand);
            if r <= 1e-12 {
                z[..k].copy_from_slice(&cand[..k]);
                return true;
            }
            if r < best {
                best = r;
                best_z = cand;
            }
        }
    }
    // No basis verifies (possible only through round-off, or for a block
    // whose LCP has no solution): take the best candidate and let the sweeps
    // and the final verification decide.
    if best.is_finite() {
        z[..k].copy_from_slice(&best_z[..k]);
        return true;
    }
    false
}

/// Solve `A[S,S] z_S = -q_S` (S given by `mask`) by Gaussian elimination
/// with partial pivoting; `z_i = max(z_i, 0)` clamps round-off. Returns
/// `false` if the block is numerically singular or `z_S` has a clearly
/// negative entry.
fn basis_solution(k: usize, a: &[f64], q: &[f64], mask: u32, z: &mut [f64; ENUM_MAX]) -> bool {
    let mut idx = [0usize; ENUM_MAX];
    let mut m = 0;
    for (i, slot) in (0..k).filter(|&i| mask & (1 << i) != 0).zip(0..) {
        idx[slot] = i;
        m += 1;
    }
    let mut f = [[0.0f64; ENUM_MAX + 1]; ENUM_MAX];
    let mut amax: f64 = 0.0;
    for r in 0..m {
        for c in 0..m {
            f[r][c] = a[idx[r] + idx[c] * k];
            amax = amax.max(f[r][c].abs());
        }
        f[r][m] = -q[idx[r]];
    }
    if amax == 0.0 {
        return false;
    }
    let floor = 16.0 * f64::EPSILON * amax;
    for c in 0..m {
        let p = (c..m)
            .max_by(|&x, &y| f[x][c].abs().total_cmp(&f[y][c].abs()))
            .unwrap_or(c);
        if f[p][c].abs() <= floor {
            return false;
        }
        f.swap(c, p);
        for r in (c + 1)..m {
            let l = f[r][c] / f[c][c];
            if l != 0.0 {
                for cc in c..=m {
                    f[r][cc] -= l * f[c][cc];
                }
            }
        }
    }
    let mut sol = [0.0f64; ENUM_MAX];
    for r in (0..m).rev() {
        let mut s = f[r][m];
        for c in (r + 1)..m {
            s -= f[r][c] * sol[c];
        }
        sol[r] = s / f[r][r];
    }
    *z = [0.0; ENUM_MAX];
    for r in 0..m {
        if !sol[r].is_finite() {
            return false;
        }
        z[idx[r]] = sol[r].max(0.0);
    }
    true
}

/// The residual of [`super::residual`] for a small dense problem.
fn small_residual(k: usize, a: &[f64], q: &[f64], z: &[f64; ENUM_MAX]) -> f64 {
    let mut s = [0.0f64; ENUM_MAX];
    let mut w = [0.0f64; ENUM_MAX];
    for i in 0..k {
        s[i] = q[i].abs();
        w[i] = q[i];
        for j in 0..k {
            let t = a[i + j * k] * z[j];
            s[i] += t.abs();
            w[i] += t;
        }
    }
    let mut res: f64 = 0.0;
    for j in 0..k {
        let mut t: f64 = 0.0;
        for i in 0..k {
            if s[i] > 0.0 {
                t = t.max(a[i + j * k].abs() / s[i]);
            }
        }
        let zs = super::solution::scaled_z(z[j], t);
        let ws = if s[j] > 0.0 { w[j] / s[j] } else { 0.0 };
        res = res.max(zs.min(ws).abs());
    }
    res
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_enumeration() {
        // 2x2 SPD: z = (4/3, 7/3) for q = (-5, -6)
        let a = [2.0, 1.0, 1.0, 2.0];
        let mut z = [0.0; 2];
        assert!(solve_small(2, &a, &[-5.0, -6.0], &mut z));
        assert!((z[0] - 4.0 / 3.0).abs() < 1e-14 && (z[1] - 7.0 / 3.0).abs() < 1e-14);
        assert!(solve_small(2, &a, &[-1.0, 5.0], &mut z));
        assert!((z[0] - 0.5).abs() < 1e-15 && z[1] == 0.0);
        // every basis singular: A = 0, q = -1
        let a = [0.0, 0.0, 0.0, 0.0];
        assert!(!solve_small(2, &a, &[-1.0, -1.0], &mut z));
    }

    #[test]
    fn frictional_block_with_zero_diagonal() {
        // One pair: [[a - mu c, 2c, 0], [c - mu b, 2b, 1], [mu, -1, 0]]
        let (an, c, b, mu) = (2.0, 0.3, 1.5, 0.2);
        let m = [
            [an - mu * c, 2.0 * c, 0.0],
            [c - mu * b, 2.0 * b, 1.0],
            [mu, -1.0, 0.0],
        ];
        let mut a = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                a[i + j * 3] = m[i][j];
            }
        }
        let q = [-1.0, 0.5, 0.0];
        let mut z = [0.0; 3];
        assert!(solve_small(3, &a, &q, &mut z));
        let mut zz = [0.0; ENUM_MAX];
        zz[..3].copy_from_slice(&z);
        assert!(small_residual(3, &a, &q, &zz) < 1e-12);
    }
}
