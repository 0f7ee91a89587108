//! The verification of a terminal basis: its solution from a fresh
//! factorization (the polish), or refined from the factor of an earlier
//! matrix (a continuation), unscaled into a candidate `(z, w)` of the
//! original problem and checked with the [residual](super::super::residual).
//!
//! [`Verification`] owns only its buffers: the problem, the terminal basis,
//! the shared factor and the block basis it reads are arguments, so it
//! decides nothing about which basis to try (the repair of a basis that
//! fails is the workspace's, `work.rs`).

use super::super::problem::compute_w;
use super::super::solution::ResidualWork;
use super::super::{Lcp, LcpSolution};
use super::block_basis::BlockBasis;
use super::factor::SharedFactor;
use super::path::Terminal;
use super::scaling::ScaledProblem;
use crate::kernels;

/// The buffers of the verification and the candidate it last computed.
/// Grow to the largest dimension.
#[derive(Clone, Default)]
pub(super) struct Verification {
    /// The right-hand side and solution of the polish, and its refinement.
    rhs: Vec<f64>,
    refinement: Vec<f64>,
    /// The iterate of [`refine_previous`](Self::refine_previous), and its
    /// `A[S,S]` (column-major, `m x m`).
    iterate: Vec<f64>,
    basis_block: Vec<f64>,
    /// The polished basic values (indexed by variable).
    polished_values: Vec<f64>,
    /// The candidate solution in the original problem.
    z: Vec<f64>,
    w: Vec<f64>,
    basic: Vec<bool>,
    residual: ResidualWork,
    /// A candidate with finite `z` whose `w = A z + q` or residual on the
    /// original data overflowed (set by `candidate`, cleared per solve):
    /// the failure is reported as [`LcpError::Overflow`](super::super::LcpError::Overflow).
    pub(super) overflowed: bool,
}

impl Verification {
    /// Grow the buffers for problems of dimension up to `cap`.
    pub(super) fn reserve(&mut self, cap: usize) {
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
        self.basic.resize(cap + 1, false);
        self.residual.reserve(cap);
    }

    /// The candidate `z = 0` of a problem of dimension `n` (for `q >= 0`):
    /// `w = q` and its residual.
    pub(super) fn zero_solution(&mut self, lcp: &Lcp, n: usize) -> f64 {
        self.z[..n].fill(0.0);
        self.basic[..n].fill(false);
        compute_w(lcp.matrix(), lcp.q(), &self.z[..n], &mut self.w[..n]);
        self.residual
            .residual(lcp.matrix(), lcp.q(), &self.z[..n], &self.w[..n])
    }

    /// Write the last candidate (of dimension `n`, verified) into `sol`.
    pub(super) fn write(
        &self,
        sol: &mut LcpSolution,
        n: usize,
        pivots: usize,
        residual: f64,
        warm: bool,
        factorizations: usize,
    ) {
        sol.resize(n);
        sol.z.copy_from_slice(&self.z[..n]);
        sol.w.copy_from_slice(&self.w[..n]);
        sol.basic.copy_from_slice(&self.basic[..n]);
        sol.pivots = pivots;
        sol.iterations = 0;
        sol.residual = residual;
        sol.warm_started = warm;
        sol.factorizations = factorizations;
    }

    /// Unscale the equilibrated basic values of `terminal` (those of the
    /// path with `from_path`, else the polished ones) into `z`, clamp
    /// negative round-off, and compute `w` and the residual.
    pub(super) fn candidate(
        &mut self,
        lcp: &Lcp,
        problem: &ScaledProblem,
        terminal: &Terminal,
        from_path: bool,
    ) -> f64 {
        let n = problem.n;
        self.z[..n].fill(0.0);
        self.basic[..n].fill(false);
        let mut scaled_finite = true;
        for &j in &terminal.set {
            let v = if from_path {
                terminal.values[j]
            } else {
                self.polished_values[j]
            };
            scaled_finite &= v.is_finite();
            self.z[j] = (problem.sigma * problem.column_factors[j] * v).max(0.0);
            self.basic[j] = true;
        }
        compute_w(lcp.matrix(), lcp.q(), &self.z[..n], &mut self.w[..n]);
        let r = self
            .residual
            .residual(lcp.matrix(), lcp.q(), &self.z[..n], &self.w[..n]);
        // The data are finite (`Lcp::new` checks), so an infinite residual
        // of values that are finite in the equilibrated problem means that
        // scaling them back, `A z + q` or the sums of the residual left the
        // floating-point range.
        if r == f64::INFINITY && scaled_finite {
            self.overflowed = true;
        }
        r
    }

    /// Solve `A[S,S] z_S = -q_S` for the basic set `S` of `terminal` (with
    /// one step of iterative refinement), and verify: `Ok` with the
    /// residual if it is at most `tol`, else `Err` with it. The factor of
    /// `S` comes from `factor` if it holds it (a warm start from the basis
    /// polished last time, of the same matrix), else from the inverse the
    /// pivots of `block` kept up to date, if refinement converges with it
    /// and the result verifies, else from a fresh factorization into
    /// `factor`.
    pub(super) fn polish(
        &mut self,
        lcp: &Lcp,
        problem: &ScaledProblem,
        terminal: &Terminal,
        factor: &mut SharedFactor,
        block: &mut BlockBasis,
        tol: f64,
    ) -> Result<f64, f64> {
        let n = problem.n;
        let m = terminal.set.len();
        let reuse = factor.holds_polished(lcp.matrix_version, &terminal.set) && problem.holds(lcp);
        if !reuse {
            // The inverse of the block basis gives the same polished values
            // for O(m^2) instead of a fresh O(m^3) factorization when it
            // inverts this basis; the fresh factorization decides otherwise.
            if block.solve_complementary(
                problem,
                &terminal.set,
                &mut self.rhs,
                &mut self.refinement,
                &mut self.polished_values,
            ) {
                let r = self.candidate(lcp, problem, terminal, false);
                if r <= tol {
                    return Ok(r);
                }
            }
            let (a, set) = (&problem.a, &terminal.set);
            if factor
                .factor_polished(
                    m,
                    |p, k| a[set[p] + set[k] * n],
                    lcp.matrix_version,
                    problem.equilibration,
                    set,
                )
                .is_err()
            {
                return Err(f64::INFINITY);
            }
        }
        let (a, q, set) = (&problem.a, &problem.q, &terminal.set);
        for p in 0..m {
            self.rhs[p] = -q[set[p]];
        }
        factor.solve_in_place(&mut self.rhs[..m]);
        // One step of iterative refinement.
        for p in 0..m {
            let i = set[p];
            let mut r = -q[i];
            for k in 0..m {
                r -= a[i + set[k] * n] * self.rhs[k];
            }
            self.refinement[p] = r;
        }
        factor.solve_in_place(&mut self.refinement[..m]);
        for p in 0..m {
            self.polished_values[set[p]] = self.rhs[p] + self.refinement[p];
        }
        let r = self.candidate(lcp, problem, terminal, false);
        if r <= tol {
            Ok(r)
        } else {
            Err(r)
        }
    }

    /// The fast path of a warm start on a [continuation](Lcp::continuing)
    /// whose equilibration was carried over: solve `A[S,S] z_S = -q_S` for
    /// the basic set `S` of `terminal` (the previous solution's basis) by
    /// iterative refinement preconditioned with the factor of the same
    /// basis of an earlier matrix of the chain held by `factor`,
    /// `z += LU^-1 (-q_S - A[S,S] z)`, `O(m^2)` per step, until the
    /// residual is at round-off (the criterion of
    /// [`BlockBasis::solve_complementary`]), then verify as the polish
    /// does. The contraction per step is the relative change of the matrix
    /// since that factorization, so a step that does not shrink the
    /// residual fourfold (or more than `REFINEMENT_STEPS` steps) ends the
    /// attempt: `Err`, and the caller equilibrates and factors afresh (the
    /// ordinary warm start).
    pub(super) fn refine_previous(
        &mut self,
        lcp: &Lcp,
        problem: &ScaledProblem,
        terminal: &Terminal,
        factor: &mut SharedFactor,
        tol: f64,
    ) -> Result<f64, f64> {
        const REFINEMENT_STEPS: usize = 12;
        let n = problem.n;
        let m = terminal.set.len();
        let usable = m > 0
            && problem.carried
            && factor.preconditions(
                lcp.matrix_version,
                lcp.continues,
                problem.equilibration,
                &terminal.set,
            );
        if !usable {
            return Err(f64::INFINITY);
        }
        let (a, q, set) = (&problem.a, &problem.q, &terminal.set);
        let terms = set.iter().fold(0.0f64, |t, &i| t.max(q[i].abs()));
        // A[S,S], gathered once: each step is then a contiguous product.
        let block = &mut self.basis_block[..m * m];
        for (k, &s) in set.iter().enumerate() {
            let column = &a[s * n..(s + 1) * n];
            for (b, &i) in block[k * m..(k + 1) * m].iter_mut().zip(set.iter()) {
                *b = column[i];
            }
        }
        let z = &mut self.iterate[..m];
        for (zp, &i) in z.iter_mut().zip(set.iter()) {
            *zp = -q[i];
        }
        factor.solve_in_place(z);
        let residual = &mut self.refinement[..m];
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
            factor.solve_in_place(residual);
            for (zp, r) in z.iter_mut().zip(residual.iter()) {
                *zp += r;
            }
        }
        if !converged {
            return Err(f64::INFINITY);
        }
        for (p, &j) in set.iter().enumerate() {
            self.polished_values[j] = self.iterate[p];
        }
        let r = self.candidate(lcp, problem, terminal, false);
        if r <= tol {
            factor.mark_preconditioned(lcp.matrix_version);
            Ok(r)
        } else {
            Err(r)
        }
    }
}
