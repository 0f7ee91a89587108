//! The end of a run: the solution of the terminal basis from a fresh
//! factorization (polish), its verification with the residual, and the
//! repair of a terminal basis that fails it.

use super::super::problem::compute_w;
use super::super::solution::ResidualWork;
use super::super::{Lcp, LcpError, LcpSolution};
use super::block_basis::WarmCover;
use super::path::{Options, Outcome};
use super::Work;
use crate::kernels;
use crate::linalg::DenseLu;

/// Rounds of repair of a terminal basis that fails verification (see
/// [`Work::finish_or_repair`]); one usually suffices.
const REPAIR_ROUNDS: usize = 3;

/// The dense LU factorization shared by the polish (the block `A[S, S]` of
/// a terminal basis) and the refactorization of the block basis (its `F`),
/// with what it holds: a warm start from the basis polished last time, of
/// the same matrix, reuses the factor.
#[derive(Clone, Default)]
pub(super) struct SharedFactor {
    lu: DenseLu,
    /// The matrix version of the basis whose block `lu` holds (factored by
    /// the polish), if it holds one.
    polished: Option<u64>,
    polished_basis: Vec<usize>,
    /// The matrix version (of a chain of [continuations](Lcp::continuing))
    /// for which `lu`, a factor of the basis `polished_basis` of an earlier
    /// matrix of the chain, last served as a preconditioner (or was
    /// factored), and the equilibration it was factored in (see
    /// [`Work::refine_previous`]).
    preconditions: Option<u64>,
    equilibration: u64,
    /// Factorizations since the start of the solve (reported in the
    /// solution).
    pub(super) factorizations: usize,
}

impl SharedFactor {
    fn reserve(&mut self, cap: usize) {
        // Room for any basis, so that remembering one never allocates.
        self.polished = None;
        self.preconditions = None;
        self.polished_basis.clear();
        self.polished_basis.reserve(cap + 1);
        self.lu.reserve(cap);
    }

    /// The factorization, to hold another matrix than a polished basis.
    pub(super) fn take_for_other(&mut self) -> &mut DenseLu {
        self.polished = None;
        self.preconditions = None;
        self.factorizations += 1;
        &mut self.lu
    }

    /// Forget the polished basis (the matrix changed).
    pub(super) fn forget(&mut self) {
        self.polished = None;
    }
}

/// The buffers of the verification. Grow to the largest dimension.
#[derive(Clone, Default)]
pub(super) struct Verification {
    /// The right-hand side and solution of the polish, and its refinement.
    rhs: Vec<f64>,
    refinement: Vec<f64>,
    /// The iterate of [`Work::refine_previous`], and its `A[S,S]`
    /// (column-major, `m x m`).
    iterate: Vec<f64>,
    basis_block: Vec<f64>,
    /// The polished basic values (indexed by variable).
    polished_values: Vec<f64>,
    /// The candidate solution in the original problem.
    z: Vec<f64>,
    w: Vec<f64>,
    basic: Vec<bool>,
    residual: ResidualWork,
    /// The basic set of a ray's start, while the other one is tried.
    set_backup: Vec<usize>,
    /// A candidate with finite `z` whose `w = A z + q` or residual on the
    /// original data overflowed (set by `candidate`, cleared per solve):
    /// the failure is reported as [`LcpError::Overflow`].
    pub(super) overflowed: bool,
}

impl Verification {
    fn reserve(&mut self, cap: usize) {
        for v in [
            &mut self.rhs,
            &mut self.refinement,
            &mut self.iterate,
            &mut self.polished_values,
            &mut self.z,
            &mut self.w,
        ] {
            v.resize(cap + 1, 0.0);
        }
        if self.basis_block.len() < cap * cap {
            self.basis_block.resize(cap * cap, 0.0);
        }
        self.set_backup.resize(cap + 1, 0);
        self.set_backup.clear();
        self.basic.resize(cap + 1, false);
        self.residual.reserve(cap);
    }
}

impl Work {
    /// Grow the verification's parts for problems of dimension up to `cap`.
    pub(super) fn reserve_verification(&mut self, cap: usize) {
        self.factor.reserve(cap);
        self.check.reserve(cap);
    }

    /// `z = 0` (for `q >= 0`): `w = q` and the residual.
    pub(super) fn zero_solution(&mut self, lcp: &Lcp) -> f64 {
        let n = self.n;
        let c = &mut self.check;
        c.z[..n].fill(0.0);
        c.basic[..n].fill(false);
        compute_w(lcp.matrix(), lcp.q(), &c.z[..n], &mut c.w[..n]);
        c.residual
            .residual(lcp.matrix(), lcp.q(), &c.z[..n], &c.w[..n])
    }

    /// Write the verified candidate into `sol`.
    pub(super) fn write(&self, sol: &mut LcpSolution, pivots: usize, residual: f64, warm: bool) {
        let n = self.n;
        sol.resize(n);
        sol.z.copy_from_slice(&self.check.z[..n]);
        sol.w.copy_from_slice(&self.check.w[..n]);
        sol.basic.copy_from_slice(&self.check.basic[..n]);
        sol.pivots = pivots;
        sol.iterations = 0;
        sol.residual = residual;
        sol.warm_started = warm;
        sol.factorizations = self.factor.factorizations;
    }

    /// Unscale the equilibrated basic values of the terminal basis (those
    /// of the path with `from_path`, else the polished ones) into `z`, clamp
    /// negative round-off, and compute `w` and the residual.
    fn candidate(&mut self, lcp: &Lcp, from_path: bool) -> f64 {
        let n = self.n;
        let c = &mut self.check;
        c.z[..n].fill(0.0);
        c.basic[..n].fill(false);
        let mut scaled_finite = true;
        for &j in &self.terminal.set {
            let v = if from_path {
                self.terminal.values[j]
            } else {
                c.polished_values[j]
            };
            scaled_finite &= v.is_finite();
            c.z[j] = (self.problem.sigma * self.problem.column_factors[j] * v).max(0.0);
            c.basic[j] = true;
        }
        compute_w(lcp.matrix(), lcp.q(), &c.z[..n], &mut c.w[..n]);
        let r = c
            .residual
            .residual(lcp.matrix(), lcp.q(), &c.z[..n], &c.w[..n]);
        // The data are finite (`Lcp::new` checks), so an infinite residual
        // of values that are finite in the equilibrated problem means that
        // scaling them back, `A z + q` or the sums of the residual left the
        // floating-point range.
        if r == f64::INFINITY && scaled_finite {
            c.overflowed = true;
        }
        r
    }

    /// Solve `A[S,S] z_S = -q_S` for the basic set `S` of the terminal
    /// basis from a fresh factorization (with one step of iterative
    /// refinement), and verify.
    pub(super) fn polish(&mut self, lcp: &Lcp, tol: f64) -> Result<f64, f64> {
        let n = self.n;
        let m = self.terminal.set.len();
        // A warm start from the basis polished last time, of the same
        // matrix (only q changed): its factor is still there.
        let reuse = self.factor.polished == Some(lcp.matrix_version)
            && self.problem.holds(lcp)
            && self.factor.polished_basis == self.terminal.set;
        if !reuse {
            // After pivoting, the inverse the pivots of the block basis kept
            // up to date gives the same polished values for O(m^2) instead
            // of a fresh O(m^3) factorization, when iterative refinement
            // converges with it and the result verifies (otherwise the fresh
            // factorization decides, as it always did).
            let c = &mut self.check;
            if self.block.solve_complementary(
                &self.problem,
                &self.terminal.set,
                &mut c.rhs,
                &mut c.refinement,
                &mut c.polished_values,
            ) {
                let r = self.candidate(lcp, false);
                if r <= tol {
                    return Ok(r);
                }
            }
            self.factor.polished = None;
            self.factor.preconditions = None;
            self.factor.factorizations += 1;
            let (a, set) = (&self.problem.a, &self.terminal.set);
            if self
                .factor
                .lu
                .factor_from(m, |p, k| a[set[p] + set[k] * n])
                .is_err()
            {
                return Err(f64::INFINITY);
            }
            self.factor.polished = Some(lcp.matrix_version);
            self.factor.preconditions = Some(lcp.matrix_version);
            self.factor.equilibration = self.problem.equilibration;
            self.factor.polished_basis.clone_from(&self.terminal.set);
        }
        let (a, q, set) = (&self.problem.a, &self.problem.q, &self.terminal.set);
        let c = &mut self.check;
        for p in 0..m {
            c.rhs[p] = -q[set[p]];
        }
        self.factor.lu.solve_in_place(&mut c.rhs[..m]);
        // One step of iterative refinement.
        for p in 0..m {
            let i = set[p];
            let mut r = -q[i];
            for k in 0..m {
                r -= a[i + set[k] * n] * c.rhs[k];
            }
            c.refinement[p] = r;
        }
        self.factor.lu.solve_in_place(&mut c.refinement[..m]);
        for p in 0..m {
            c.polished_values[set[p]] = c.rhs[p] + c.refinement[p];
        }
        let r = self.candidate(lcp, false);
        if r <= tol {
            Ok(r)
        } else {
            Err(r)
        }
    }

    /// The fast path of a warm start on a [continuation](Lcp::continuing)
    /// whose equilibration was carried over: solve `A[S,S] z_S = -q_S` for
    /// the terminal set `S` (the previous solution's basis) by iterative
    /// refinement preconditioned with the factor of the same basis of an
    /// earlier matrix of the chain, `z += LU^-1 (-q_S - A[S,S] z)`, `O(m^2)`
    /// per step, until the residual is at round-off (the criterion of
    /// [`BlockBasis::solve_complementary`](super::block_basis::BlockBasis)),
    /// then verify as the polish does. The contraction per step is the
    /// relative change of the matrix since that factorization, so a step
    /// that does not shrink the residual fourfold (or more than
    /// `REFINEMENT_STEPS` steps) ends the attempt: `Err`, and the caller
    /// equilibrates and factors afresh (the ordinary warm start).
    pub(super) fn refine_previous(&mut self, lcp: &Lcp, tol: f64) -> Result<f64, f64> {
        const REFINEMENT_STEPS: usize = 12;
        let n = self.n;
        let m = self.terminal.set.len();
        let f = &self.factor;
        let chained = f.preconditions.is_some()
            && (f.preconditions == Some(lcp.matrix_version) || f.preconditions == lcp.continues);
        let usable = m > 0
            && self.problem.carried
            && chained
            && f.equilibration == self.problem.equilibration
            && f.polished_basis == self.terminal.set;
        if !usable {
            return Err(f64::INFINITY);
        }
        let (a, q, set) = (&self.problem.a, &self.problem.q, &self.terminal.set);
        let c = &mut self.check;
        let terms = set.iter().fold(0.0f64, |t, &i| t.max(q[i].abs()));
        // A[S,S], gathered once: each step is then a contiguous product.
        let block = &mut c.basis_block[..m * m];
        for (k, &s) in set.iter().enumerate() {
            let column = &a[s * n..(s + 1) * n];
            for (b, &i) in block[k * m..(k + 1) * m].iter_mut().zip(set.iter()) {
                *b = column[i];
            }
        }
        let z = &mut c.iterate[..m];
        for (zp, &i) in z.iter_mut().zip(set.iter()) {
            *zp = -q[i];
        }
        self.factor.lu.solve_in_place(z);
        let residual = &mut c.refinement[..m];
        let mut previous = f64::INFINITY;
        let mut converged = false;
        for step in 0..=REFINEMENT_STEPS {
            // residual = -q_S - A[S,S] z
            for (r, &i) in residual.iter_mut().zip(set.iter()) {
                *r = -q[i];
            }
            let mut size = 0.0f64;
            for (k, &zk) in z.iter().enumerate() {
                size = size.max(zk.abs());
                if zk != 0.0 {
                    kernels::axpy(residual, &block[k * m..(k + 1) * m], -zk);
                }
            }
            let largest = residual.iter().fold(0.0f64, |t, r| t.max(r.abs()));
            if largest <= 64.0 * f64::EPSILON * (terms + size) {
                converged = true;
                break;
            }
            // (A NaN fails this test too.)
            if step == REFINEMENT_STEPS || largest.is_nan() || largest > 0.25 * previous {
                break;
            }
            previous = largest;
            self.factor.lu.solve_in_place(residual);
            for (zp, r) in z.iter_mut().zip(residual.iter()) {
                *zp += r;
            }
        }
        if !converged {
            return Err(f64::INFINITY);
        }
        for (p, &j) in set.iter().enumerate() {
            c.polished_values[j] = c.iterate[p];
        }
        let r = self.candidate(lcp, false);
        if r <= tol {
            self.factor.preconditions = Some(lcp.matrix_version);
            Ok(r)
        } else {
            Err(r)
        }
    }

    /// After Lemke terminated: the polished solution if it verifies, else
    /// the values of the last basis if they verify, else the smaller of
    /// the two residuals. (Not an [`LcpError`]: its message is a `String`,
    /// and a failed finish that a repair then resolves must not allocate
    /// inside a time step.)
    fn finish(&mut self, lcp: &Lcp, tol: f64) -> Result<f64, f64> {
        let r1 = match self.polish(lcp, tol) {
            Ok(r) => return Ok(r),
            Err(r) => r,
        };
        let r2 = self.candidate(lcp, true);
        if r2 <= tol {
            return Ok(r2);
        }
        Err(r1.min(r2))
    }

    /// [`finish`](Self::finish), and if the terminal basis fails
    /// verification (the error is the smallest residual of the first
    /// finish, see [`unverified`](Self::unverified)), repair it: continue Lemke's method from that
    /// complementary basis (a warm run with `z0` entering only the rows of
    /// its negative basic values, [`WarmCover::Negative`]) and verify
    /// again, at most [`REPAIR_ROUNDS`] times. `used` is the number of
    /// pivots of the run that ended in this basis: the repairs share the
    /// rest of its pivot limit, and add theirs to `total`.
    ///
    /// Why: every tolerance of the pivoting is relative to the quantities
    /// of the current pivot (the degeneracy tolerance to the step `theta`,
    /// so a tied row that does not leave may be off by `1e-11 theta d_i`,
    /// and is set to zero), while the verification measures each row
    /// against the terms of that row *at the solution*, which are known
    /// only at the end and can be arbitrarily smaller. A row whose whole
    /// content is below the resolution of the path (a round-off `Rt` of
    /// `-1e-20` next to lengths of `1e-8`) can thus end with the wrong
    /// member of its pair basic. The fresh factorization of the terminal
    /// basis resolves such rows at their own scale, and a warm run from
    /// the terminal basis starts with `z0` of that scale, so its ties are
    /// relative to it: each round resolves about eleven more digits.
    /// Whatever a repair returns is verified like any other result.
    pub(super) fn finish_or_repair(
        &mut self,
        lcp: &Lcp,
        tol: f64,
        options: &Options,
        used: usize,
        total: &mut usize,
    ) -> Result<f64, f64> {
        let residual = match self.finish(lcp, tol) {
            Ok(r) => return Ok(r),
            Err(r) => r,
        };
        let mut used = used;
        for _ in 0..REPAIR_ROUNDS {
            let pivot_limit = options.pivot_limit.saturating_sub(used);
            if pivot_limit == 0 {
                break;
            }
            let repair = Options {
                pivot_limit,
                ..*options
            };
            let outcome = self.run_block_warm(&repair, WarmCover::Negative);
            used += outcome.pivots();
            *total += outcome.pivots();
            match outcome {
                // Zero pivots: the basis is feasible as computed, and the
                // same basis would fail verification again.
                Outcome::Solved { pivots } if pivots > 0 => {
                    if let Ok(r) = self.finish(lcp, tol) {
                        return Ok(r);
                    }
                }
                _ => break,
            }
        }
        Err(residual)
    }

    /// After a ray: the two complementary bases next to the point where the
    /// ray starts (without `z0`; the pair of the entering variable with
    /// either member basic), each verified or repaired like a terminal
    /// basis. If `z0` had come down to round-off, one of them is usually a
    /// solution; otherwise neither verifies (`None`), and the ray stands.
    pub(super) fn finish_at_ray(
        &mut self,
        lcp: &Lcp,
        tol: f64,
        options: &Options,
        used: usize,
        total: &mut usize,
    ) -> Option<f64> {
        let r = self.terminal.ray_pair;
        let n = self.n;
        if r >= n {
            return None;
        }
        // (The terminal set holds the basic z without z0, so neither z_r
        // nor w_r.)
        self.check.set_backup.clear();
        self.check.set_backup.extend_from_slice(&self.terminal.set);
        if let Ok(v) = self.finish_or_repair(lcp, tol, options, used, total) {
            return Some(v);
        }
        self.terminal.set.clear();
        self.terminal.set.extend_from_slice(&self.check.set_backup);
        self.terminal.set.push(r);
        self.terminal.values[r] = 0.0;
        self.finish_or_repair(lcp, tol, options, used, total).ok()
    }

    /// The error of a terminal basis that failed verification and repair,
    /// with the residual [`finish_or_repair`](Self::finish_or_repair)
    /// returned.
    pub(super) fn unverified(residual: f64, tolerance: f64) -> LcpError {
        LcpError::Unverified {
            residual,
            tolerance,
            detail: "Lemke's method terminated but the solution failed verification".into(),
        }
    }

    /// The residual of the last basis of the path, unpolished.
    pub(super) fn unpolished_residual(&mut self, lcp: &Lcp) -> f64 {
        self.candidate(lcp, true)
    }
}
