//! The solver's workspace and the runs it makes: a cold run of either
//! basis representation, a warm run of the block basis from a given basis,
//! and the end of a run, where the terminal basis is verified and, if it
//! fails, repaired.
//!
//! [`Lemke::solve_into`](super::Lemke) decides the order of the runs (its
//! attempts); this file makes each one.

use super::super::{Lcp, LcpSolution};
use super::block_basis::{BlockBasis, WarmCover};
use super::factor::SharedFactor;
use super::path::{follow_path, BasisRepresentation, Options, Outcome, Terminal};
use super::ratio::Ties;
use super::scaling::ScaledProblem;
use super::tableau::Tableau;
use super::verify::Verification;

/// Rounds of repair of a terminal basis that fails verification (see
/// [`Work::finish_or_repair`]); one usually suffices.
const REPAIR_ROUNDS: usize = 3;

/// The solver's workspace, one part per concept; each grows to the
/// largest dimension seen.
#[derive(Clone, Default)]
pub(super) struct Work {
    /// The dimension of the current problem.
    pub(super) n: usize,
    /// The largest dimension reserved.
    pub(super) cap: usize,
    pub(super) problem: ScaledProblem,
    ties: Ties,
    pub(super) tableau: Tableau,
    pub(super) block: BlockBasis,
    pub(super) terminal: Terminal,
    pub(super) factor: SharedFactor,
    pub(super) check: Verification,
    /// The basic set of a ray's start, while the other basis next to it
    /// is tried.
    ray_start: Vec<usize>,
}

impl Work {
    /// Set the current dimension to `n` and grow every part to it.
    pub(super) fn reserve(&mut self, n: usize) {
        self.n = n;
        self.problem.n = n;
        if n <= self.cap && self.cap > 0 {
            return;
        }
        let cap = n.max(self.cap);
        self.cap = cap;
        // The inverse of the representation in use is grown when it first
        // runs (`grow_square`), so that only one n x n inverse is held.
        self.problem.reserve(cap);
        self.ties.reserve(cap);
        self.tableau.reserve(cap);
        self.block.reserve(cap);
        self.terminal.reserve(cap);
        self.factor.reserve(cap);
        self.check.reserve(cap);
        self.ray_start.resize(cap + 1, 0);
        self.ray_start.clear();
    }

    /// Copy and equilibrate the problem; a new matrix invalidates what was
    /// derived from the previous one (the block basis's inverse and the
    /// polished factor).
    pub(super) fn scale(&mut self, lcp: &Lcp, covering: Option<&[f64]>, carry: bool) {
        if self.problem.scale(lcp, covering, carry) {
            self.block.invalidate_inverse();
            self.factor.forget();
        }
    }

    /// `z = 0` (for `q >= 0`): `w = q` and the residual.
    pub(super) fn zero_solution(&mut self, lcp: &Lcp) -> f64 {
        self.check.zero_solution(lcp, self.n)
    }

    /// Write the verified candidate into `sol`.
    pub(super) fn write(&self, sol: &mut LcpSolution, pivots: usize, residual: f64, warm: bool) {
        self.check.write(
            sol,
            self.n,
            pivots,
            residual,
            warm,
            self.factor.factorizations,
        );
    }

    /// Polish and verify the terminal basis (see [`Verification::polish`]).
    pub(super) fn polish(&mut self, lcp: &Lcp, tol: f64) -> Result<f64, f64> {
        self.check.polish(
            lcp,
            &self.problem,
            &self.terminal,
            &mut self.factor,
            &mut self.block,
            tol,
        )
    }

    /// Refine the terminal basis with the factor of an earlier matrix of a
    /// chain of continuations (see [`Verification::refine_previous`]).
    pub(super) fn refine_previous(&mut self, lcp: &Lcp, tol: f64) -> Result<f64, f64> {
        self.check
            .refine_previous(lcp, &self.problem, &self.terminal, &mut self.factor, tol)
    }

    /// The residual of the last basis of the path, unpolished.
    pub(super) fn unpolished_residual(&mut self, lcp: &Lcp) -> f64 {
        self.check
            .candidate(lcp, &self.problem, &self.terminal, true)
    }

    /// A cold run with the dense tableau.
    pub(super) fn run_dense(&mut self, options: &Options) -> Outcome {
        // The verification must not use the block basis's inverse after a
        // run that ended in another basis.
        self.block.invalidate_inverse();
        self.tableau.start(&self.problem, self.cap);
        follow_path(
            &mut self.tableau,
            &self.problem,
            &mut self.factor,
            &mut self.ties,
            &mut self.terminal,
            options,
        )
    }

    /// A cold run with the block basis.
    pub(super) fn run_block(&mut self, options: &Options) -> Outcome {
        self.block.start_cold(&self.problem, self.cap);
        self.follow_block(options)
    }

    /// A run of the block basis from the complementary basis of the
    /// terminal set (see [`BlockBasis::start_warm`]).
    pub(super) fn run_block_warm(&mut self, options: &Options, cover: WarmCover) -> Outcome {
        if !self.block.start_warm(
            &mut self.problem,
            self.cap,
            &self.terminal.set,
            &mut self.factor,
            cover,
        ) {
            return Outcome::Singular { pivots: 0 };
        }
        self.follow_block(options)
    }

    /// The path from the block basis as it stands; a feasible basis is a
    /// solution without a pivot.
    fn follow_block(&mut self, options: &Options) -> Outcome {
        if self.block.feasible() {
            self.block.collect(self.n, &mut self.terminal);
            return Outcome::Solved { pivots: 0 };
        }
        follow_path(
            &mut self.block,
            &self.problem,
            &mut self.factor,
            &mut self.ties,
            &mut self.terminal,
            options,
        )
    }

    /// After Lemke terminated: the polished solution if it verifies, else
    /// the values of the last basis if they verify, else the smaller of
    /// the two residuals. (A residual, not an
    /// [`LcpError`](super::super::LcpError): its message would allocate,
    /// and a failed finish that a repair then resolves must not allocate
    /// inside a time step.)
    fn finish(&mut self, lcp: &Lcp, tol: f64) -> Result<f64, f64> {
        let r1 = match self.polish(lcp, tol) {
            Ok(r) => return Ok(r),
            Err(r) => r,
        };
        let r2 = self.unpolished_residual(lcp);
        if r2 <= tol {
            return Ok(r2);
        }
        Err(r1.min(r2))
    }

    /// [`finish`](Self::finish), and if the terminal basis fails
    /// verification (the error is the smallest residual of the first
    /// finish), repair it: continue Lemke's method from that complementary
    /// basis (a warm run with `z0` entering only the rows of its negative
    /// basic values, [`WarmCover::Negative`]) and verify again, at most
    /// [`REPAIR_ROUNDS`] times. `used` is the number of pivots of the run
    /// that ended in this basis: the repairs share the rest of its pivot
    /// limit, and add theirs to `total`.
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
        self.ray_start.clear();
        self.ray_start.extend_from_slice(&self.terminal.set);
        if let Ok(v) = self.finish_or_repair(lcp, tol, options, used, total) {
            return Some(v);
        }
        self.terminal.set.clear();
        self.terminal.set.extend_from_slice(&self.ray_start);
        self.terminal.set.push(r);
        self.terminal.values[r] = 0.0;
        self.finish_or_repair(lcp, tol, options, used, total).ok()
    }
}
