//! Lemke's complementary pivoting method with a lexicographic ratio test.
//!
//! See the [module documentation](super) for the method. This folder holds
//! the solver object and its attempts (here), the equilibration of the
//! problem (`scaling.rs`), the ratio test and its lexicographic rule
//! (`ratio.rs`), the path of almost complementary bases written once for
//! both basis representations (`path.rs`), the representations themselves
//! ([`LemkeVariant`]: `tableau.rs`, `block_basis.rs`), and the polish,
//! verification and repair of a terminal basis (`verify.rs`).

mod block_basis;
mod path;
mod ratio;
mod scaling;
mod tableau;
mod verify;

use std::fmt;

use super::{Lcp, LcpError, LcpSolution, LcpSolver};
use block_basis::{BlockBasis, WarmCover};
use path::{follow_path, BasisRepresentation, Options, Outcome, Terminal};
use ratio::{RatioTolerances, Ties};
use scaling::ScaledProblem;
use tableau::Tableau;
use verify::{SharedFactor, Verification};

/// "No position": a variable that is not in a list.
const NONE: usize = usize::MAX;

/// How Lemke's method represents the basis inverse.
///
/// Both variants make the same pivot choices in exact arithmetic; they
/// differ in cost per pivot and in how round-off is controlled. Both are
/// followed by the same verification (see `docs/lcp.md`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum LemkeVariant {
    /// The explicit `n x n` basis inverse `B^-1`, updated by a rank-one
    /// (Gauss–Jordan) pivot: the classic tableau method, `O(n^2)` per pivot.
    Dense,
    /// The basis as identity columns (the basic `w_i`) plus the `m` columns
    /// of the basic `z_j` (and the artificial `z0`), with the explicit
    /// inverse of the `m x m` block `F = -A[R, S]` updated per pivot and a
    /// compact copy of `G = A[R^c, S]`: `O((n - m) m + m^2)` per pivot,
    /// periodically checked and refactorized.
    #[default]
    Basis,
}

/// Lemke's complementary pivoting method (scheme I, with an artificial
/// variable `z0` and a covering vector `d > 0`).
///
/// Options (builder style): the covering vector, the pivot limit (default
/// `max(1000, 50 n)`), the verification tolerance on the
/// [residual](super::residual) (default `1e-9`), the relative pivot and
/// degeneracy tolerances (both `1e-11` by default), the basis
/// representation ([`LemkeVariant`]) and whether failed runs are retried
/// ([`with_retry`](Self::with_retry)).
///
/// The solver keeps its workspace between calls; it allocates only when a
/// problem is larger than every problem it has been
/// [reserved](LcpSolver::reserve) for, or, without a reserve, than every
/// problem it has solved before, or when a basis representation runs for
/// the first time (each holds its own `n x n` arrays; `reserve` grows
/// both, since the other than the configured one runs on a retry).
///
/// # The covering vector
/// The solver's own ([`with_covering_vector`](Self::with_covering_vector)),
/// else the problem's ([`Lcp::with_covering_vector`]; the frictional
/// contact LCP sets one in its natural length and force scales), else all
/// ones, as in the textbook method. All three are in the units of `q`.
/// Lemke's method terminates for any positive covering vector on the
/// problems of interest (P-matrices, copositive-plus), but on the
/// frictional contact LCP the choice matters: ones in physically
/// consistent units work, while ones after an arbitrary equilibration
/// often end on a ray.
///
/// # Scaling
/// Before pivoting, `A` is equilibrated with row and column factors
/// (`D1 A D2`, at most two sweeps of Ruiz's iteration, which bring the
/// largest entry of every row and column close to 1) and `q` is divided by
/// its largest entry. Every
/// tolerance compares quantities of the same units, so none depends on the
/// scaling of the problem; multiplying `(A, q)` by any `s > 0` does not
/// change the pivot sequence.
///
/// # Verification and repair
/// Every result is verified with the [residual](super::residual) before it
/// is returned. The pivoting tolerances are relative to the quantities of
/// each pivot, the residual to the terms of each row at the solution, so a
/// row whose whole content is below the resolution of the path (a
/// round-off entry of `q`) can end with the wrong member of its pair in
/// the basis. A terminal basis that fails verification is therefore
/// repaired first: Lemke's method continues from it, with `z0` entering
/// only the rows of its negative basic values (recomputed from a fresh
/// factorization), and the result is verified again; on a ray, the two
/// complementary bases next to its start are tried the same way. Only then
/// do the retries run (`docs/lcp.md` has the details).
pub struct Lemke {
    covering: Option<Vec<f64>>,
    pivot_limit: Option<usize>,
    tolerance: f64,
    pivot_tolerance: f64,
    degeneracy_tolerance: f64,
    variant: LemkeVariant,
    retry: bool,
    warm_pivoting: bool,
    work: Work,
}

impl Default for Lemke {
    fn default() -> Self {
        Lemke {
            covering: None,
            pivot_limit: None,
            tolerance: 1e-9,
            pivot_tolerance: 1e-11,
            degeneracy_tolerance: 1e-11,
            variant: LemkeVariant::default(),
            retry: true,
            warm_pivoting: true,
            work: Work::default(),
        }
    }
}

impl fmt::Debug for Lemke {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Lemke")
            .field("covering", &self.covering.as_ref().map(Vec::len))
            .field("pivot_limit", &self.pivot_limit)
            .field("tolerance", &self.tolerance)
            .field("pivot_tolerance", &self.pivot_tolerance)
            .field("degeneracy_tolerance", &self.degeneracy_tolerance)
            .field("variant", &self.variant)
            .field("retry", &self.retry)
            .field("warm_pivoting", &self.warm_pivoting)
            .finish_non_exhaustive()
    }
}

fn check_tolerance(name: &str, tol: f64) -> Result<f64, LcpError> {
    if tol.is_finite() && tol > 0.0 && tol < 1.0 {
        Ok(tol)
    } else {
        Err(LcpError::InvalidParameter {
            reason: format!("{name} must be in (0, 1), got {tol}"),
        })
    }
}

impl Lemke {
    /// A solver with the default options.
    pub fn new() -> Self {
        Self::default()
    }

    /// Use the covering vector `d` (in the units of `q`; every entry finite
    /// and positive; its length must match the problems solved).
    ///
    /// # Errors
    /// [`LcpError::InvalidParameter`] if an entry is not finite and positive.
    pub fn with_covering_vector(mut self, d: Vec<f64>) -> Result<Self, LcpError> {
        if let Some(i) = d.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(LcpError::InvalidParameter {
                reason: format!(
                    "covering vector entries must be finite and positive, d[{i}] = {}",
                    d[i]
                ),
            });
        }
        self.covering = Some(d);
        Ok(self)
    }

    /// Use the default covering vector (all ones in the equilibrated problem).
    pub fn with_default_covering(mut self) -> Self {
        self.covering = None;
        self
    }

    /// Stop with [`LcpError::PivotLimit`] after `limit` pivots (`None`: the
    /// default `max(1000, 50 n)`). The limit applies to each attempt; a
    /// problem with `q >= 0`, or a warm start whose basis solves the new
    /// problem, needs no pivot.
    ///
    /// # Errors
    /// [`LcpError::InvalidParameter`] for `Some(0)`: every problem that
    /// needs a pivot would fail (as [`Pgs::with_max_iterations`](super::Pgs::with_max_iterations)
    /// refuses 0 sweeps).
    pub fn with_pivot_limit(mut self, limit: Option<usize>) -> Result<Self, LcpError> {
        if limit == Some(0) {
            return Err(LcpError::InvalidParameter {
                reason: "the pivot limit must be at least 1 (None: the default \
                         max(1000, 50 n))"
                    .into(),
            });
        }
        self.pivot_limit = limit;
        Ok(self)
    }

    /// The largest [residual](super::residual) accepted as a solution
    /// (default `1e-9`).
    ///
    /// # Errors
    /// [`LcpError::InvalidParameter`] unless `0 < tol < 1`.
    pub fn with_tolerance(mut self, tol: f64) -> Result<Self, LcpError> {
        self.tolerance = check_tolerance("tolerance", tol)?;
        Ok(self)
    }

    /// An entry `d_i` of the entering column takes part in the ratio test
    /// only if `d_i > tol * sum_k |terms of d_i|` (the magnitudes of the
    /// products that were added up to compute `d_i`; default `1e-11`).
    ///
    /// # Errors
    /// [`LcpError::InvalidParameter`] unless `0 < tol < 1`.
    pub fn with_pivot_tolerance(mut self, tol: f64) -> Result<Self, LcpError> {
        self.pivot_tolerance = check_tolerance("pivot tolerance", tol)?;
        Ok(self)
    }

    /// Rows whose ratio `x_i / d_i` is within a relative `tol` of the
    /// minimum tie in the ratio test and are separated by the
    /// lexicographic rule (default `1e-11`); the tied rows that do not
    /// leave are set to exactly zero, so the degeneracy stays exact.
    ///
    /// # Errors
    /// [`LcpError::InvalidParameter`] unless `0 < tol < 1`.
    pub fn with_degeneracy_tolerance(mut self, tol: f64) -> Result<Self, LcpError> {
        self.degeneracy_tolerance = check_tolerance("degeneracy tolerance", tol)?;
        Ok(self)
    }

    /// Choose the basis representation (default [`LemkeVariant::Basis`]).
    pub fn with_variant(mut self, variant: LemkeVariant) -> Self {
        self.variant = variant;
        self
    }

    /// Whether a failed run (a ray, a numerically singular basis or a
    /// result that fails verification) is retried with the other basis
    /// representation and then, unless the solver has its own covering
    /// vector, with both representations and all ones in the equilibrated
    /// problem; last, these runs again with every nonzero entry of a column
    /// of the basis inverse counted as a pivot candidate (for entries that
    /// span hundreds of orders of magnitude; see `docs/lcp.md`) (default
    /// `true`). The reported pivot count is the total over all runs.
    pub fn with_retry(mut self, retry: bool) -> Self {
        self.retry = retry;
        self
    }

    /// On a warm start whose previous basis does not solve the new problem,
    /// pivot from that basis (with the covering vector `d = B 1`, which
    /// makes `B^-1 d = 1`) before falling back to a cold start (default
    /// `true`). With `false` the solver starts cold at once. A result of
    /// such pivoting is verified like any other and reported with
    /// [`warm_started`](LcpSolution::warm_started) `true` and its pivots.
    pub fn with_warm_pivoting(mut self, warm_pivoting: bool) -> Self {
        self.warm_pivoting = warm_pivoting;
        self
    }

    /// The covering vector, if one was set (`None`: the default).
    pub fn covering_vector(&self) -> Option<&[f64]> {
        self.covering.as_deref()
    }

    /// The pivot limit for a problem of dimension `n`.
    pub fn pivot_limit(&self, n: usize) -> usize {
        self.pivot_limit
            .unwrap_or_else(|| 1000usize.max(n.saturating_mul(50)))
    }

    /// The verification tolerance.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The basis representation.
    pub fn variant(&self) -> LemkeVariant {
        self.variant
    }
}

impl LcpSolver for Lemke {
    fn reserve(&mut self, dim: usize) {
        // Sets the workspace's current dimension too; every solve sets it
        // again before use.
        self.work.reserve(dim);
        // Both representations' n x n arrays too: otherwise they are grown
        // at their first run, which in a simulation is the step of the
        // first contact for the configured one and, for the other, the
        // first retry (which the complementarity impact law's LCPs meet
        // during an impact phase).
        let cap = self.work.cap;
        self.work.tableau.reserve_square(cap);
        self.work.block.reserve_squares(cap);
    }

    fn name(&self) -> &'static str {
        "lemke"
    }

    fn save_state(&self) -> Option<super::SolverState> {
        Some(super::SolverState::new(self.work.clone()))
    }

    fn restore_state(&mut self, state: &super::SolverState) -> bool {
        match state.downcast_ref::<Work>() {
            Some(work) => {
                self.work.clone_from(work);
                true
            }
            None => false,
        }
    }

    fn solve_into(
        &mut self,
        lcp: &Lcp,
        solution: &mut LcpSolution,
        warm_start: bool,
    ) -> Result<(), LcpError> {
        let n = lcp.dim();
        if let Some(c) = &self.covering {
            if c.len() != n {
                return Err(LcpError::InvalidProblem {
                    reason: format!(
                        "the covering vector has length {} but the problem has dimension {n}",
                        c.len()
                    ),
                });
            }
        }
        let limit = self.pivot_limit(n);
        let w = &mut self.work;
        w.reserve(n);
        w.factor.factorizations = 0;
        let q = lcp.q();
        // q >= 0: z = 0 solves the problem, no pivot.
        if (0..n).all(|i| q[i] >= 0.0) {
            let r = w.zero_solution(lcp);
            w.write(solution, 0, r, false);
            return Ok(());
        }
        // A warm start on a continuation keeps the equilibration (and then
        // refines with the factor it kept, below).
        let warm = warm_start && solution.dim() == n;
        w.scale(lcp, self.covering.as_deref(), warm);
        w.check.overflowed = false;
        let tol = self.tolerance;
        let opts = Options {
            pivot_limit: limit,
            tolerances: RatioTolerances {
                pivot_tolerance: self.pivot_tolerance,
                degeneracy_tolerance: self.degeneracy_tolerance,
                row_relative: true,
            },
        };
        let mut total = 0usize;
        if warm {
            // The previous basis: one factorization, and done if it solves
            // the new problem.
            w.terminal.set.clear();
            w.terminal.set.extend((0..n).filter(|&j| solution.basic[j]));
            if w.problem.carried {
                // A continuation: refine with the factor kept from an
                // earlier matrix; else start over with a fresh
                // equilibration (from here on the ordinary warm start).
                if let Ok(r) = w.refine_previous(lcp, tol) {
                    w.write(solution, 0, r, true);
                    return Ok(());
                }
                w.problem.forget();
                w.scale(lcp, self.covering.as_deref(), false);
            }
            if let Ok(r) = w.polish(lcp, tol) {
                w.write(solution, 0, r, true);
                return Ok(());
            }
            // Otherwise pivot from it (then, if that fails, start cold).
            if self.warm_pivoting {
                w.terminal.set.clear();
                w.terminal.set.extend((0..n).filter(|&j| solution.basic[j]));
                let outcome = w.run_block_warm(&opts, WarmCover::All);
                total = outcome.pivots();
                if let Outcome::Solved { pivots } = outcome {
                    if let Ok(r) = w.finish_or_repair(lcp, tol, &opts, pivots, &mut total) {
                        w.write(solution, total, r, true);
                        return Ok(());
                    }
                }
            }
        }
        // Attempts: the configured variant; on failure (a ray, a singular
        // basis or an unverified end, which for a solvable problem can only
        // come from round-off or from the covering vector) the other basis
        // representation; then, unless the solver has its own covering
        // vector, both again with the unit-free covering vector of ones in
        // the equilibrated problem; last, both with every nonzero entry of
        // a column of the inverse counted as a pivot candidate (see
        // `ratio::inverse_column_magnitudes`), for problems whose entries
        // span too many orders of magnitude for the row measure of
        // round-off. An attempt that ends in a basis that
        // fails verification first repairs it (`finish_or_repair`); one
        // that ends on a ray first tries the bases next to the ray's start
        // (`finish_at_ray`).
        let other = match self.variant {
            LemkeVariant::Dense => LemkeVariant::Basis,
            LemkeVariant::Basis => LemkeVariant::Dense,
        };
        // (variant, covering vector of ones in the equilibrated problem,
        // row-relative round-off of the columns of the inverse)
        let v = self.variant;
        let attempts: &[(LemkeVariant, bool, bool)] = if !self.retry {
            &[(v, false, true)]
        } else if self.covering.is_none() {
            &[
                (v, false, true),
                (other, false, true),
                (v, true, true),
                (other, true, true),
                (v, false, false),
                (other, false, false),
                (v, true, false),
                (other, true, false),
            ]
        } else {
            &[
                (v, false, true),
                (other, false, true),
                (v, false, false),
                (other, false, false),
            ]
        };
        // The first failure, made into an `LcpError` (whose message
        // allocates) only if no attempt succeeds.
        let mut first_err: Option<Failure> = None;
        for &(variant, fallback_cover, row_relative) in attempts {
            let opts = Options {
                tolerances: RatioTolerances {
                    row_relative,
                    ..opts.tolerances
                },
                ..opts
            };
            // (Warm pivoting and the repair of a terminal basis replace the
            // covering vector: set it for every attempt.)
            if fallback_cover {
                w.problem.cover_equilibrated_ones();
            } else {
                w.problem.set_cover(lcp, self.covering.as_deref());
            }
            let outcome = match variant {
                LemkeVariant::Dense => w.run_dense(&opts),
                LemkeVariant::Basis => w.run_block(&opts),
            };
            let err = match outcome {
                Outcome::Solved { pivots } => {
                    total += pivots;
                    match w.finish_or_repair(lcp, tol, &opts, pivots, &mut total) {
                        Ok(r) => {
                            w.write(solution, total, r, false);
                            return Ok(());
                        }
                        Err(residual) => Failure::Unverified { residual },
                    }
                }
                Outcome::Ray { pivots } => {
                    total += pivots;
                    if pivots > 0 {
                        if let Some(r) = w.finish_at_ray(lcp, tol, &opts, pivots, &mut total) {
                            w.write(solution, total, r, false);
                            return Ok(());
                        }
                    }
                    Failure::Ray { pivots: total }
                }
                // The pivot limit is final: retrying would exceed it.
                Outcome::Limit { pivots } => {
                    total += pivots;
                    let residual = w.unpolished_residual(lcp);
                    return Err(LcpError::PivotLimit {
                        pivots: total,
                        residual,
                    });
                }
                Outcome::Singular { pivots } => {
                    total += pivots;
                    Failure::Singular {
                        pivots,
                        residual: w.unpolished_residual(lcp),
                    }
                }
            };
            // Report the first failure, with the total pivot count for rays.
            first_err = Some(match (first_err, err) {
                (None, e) => e,
                (Some(Failure::Ray { .. }), Failure::Ray { pivots }) => Failure::Ray { pivots },
                (Some(e), _) => e,
            });
        }
        if w.check.overflowed {
            return Err(LcpError::Overflow {
                detail: format!(
                    "Lemke's method, after {total} pivots: computing w = A z + q or the \
                     residual on the original data left the floating-point range, so no \
                     candidate can be verified"
                ),
            });
        }
        Err(match first_err.expect("at least one attempt") {
            Failure::Ray { pivots } => LcpError::RayTermination { pivots },
            Failure::Unverified { residual } => Work::unverified(residual, tol),
            Failure::Singular { pivots, residual } => LcpError::Unverified {
                residual,
                tolerance: tol,
                detail: format!("the basis became numerically singular after {pivots} pivots"),
            },
        })
    }
}

/// Why an attempt failed, kept without allocating while later attempts run.
#[derive(Clone, Copy)]
enum Failure {
    /// A ray, after `pivots` pivots of all attempts so far.
    Ray { pivots: usize },
    /// A terminal basis that failed verification and repair.
    Unverified { residual: f64 },
    /// A numerically singular basis after `pivots` pivots of its attempt.
    Singular { pivots: usize, residual: f64 },
}

/// The solver's workspace, one part per concept; each grows to the
/// largest dimension seen.
#[derive(Clone, Default)]
struct Work {
    /// The dimension of the current problem.
    n: usize,
    /// The largest dimension reserved.
    cap: usize,
    problem: ScaledProblem,
    ties: Ties,
    tableau: Tableau,
    block: BlockBasis,
    terminal: Terminal,
    factor: SharedFactor,
    check: Verification,
}

/// Grow a square workspace to `cap x cap` (never shrinks).
fn grow_square(v: &mut Vec<f64>, cap: usize) {
    if v.len() < cap * cap {
        v.resize(cap * cap, 0.0);
    }
}

impl Work {
    fn reserve(&mut self, n: usize) {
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
        self.reserve_verification(cap);
    }

    /// Copy and equilibrate the problem; a new matrix invalidates what was
    /// derived from the previous one (the block basis's inverse and the
    /// polished factor).
    fn scale(&mut self, lcp: &Lcp, covering: Option<&[f64]>, carry: bool) {
        if self.problem.scale(lcp, covering, carry) {
            self.block.invalidate_inverse();
            self.factor.forget();
        }
    }

    /// A cold run with the dense tableau.
    fn run_dense(&mut self, options: &Options) -> Outcome {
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
    fn run_block(&mut self, options: &Options) -> Outcome {
        self.block.start_cold(&self.problem, self.cap);
        self.follow_block(options)
    }

    /// A run of the block basis from the complementary basis of the
    /// terminal set (see [`BlockBasis::start_warm`]).
    fn run_block_warm(&mut self, options: &Options, cover: WarmCover) -> Outcome {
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{Col, Mat};

    fn solve(a: &[&[f64]], q: &[f64], variant: LemkeVariant) -> Result<LcpSolution, LcpError> {
        let n = q.len();
        let lcp = Lcp::new(
            Mat::from_fn(n, n, |i, j| a[i][j]),
            Col::from_fn(n, |i| q[i]),
        )
        .unwrap();
        Lemke::new().with_variant(variant).solve(&lcp, None)
    }

    #[test]
    fn small_problems_both_variants() {
        for v in [LemkeVariant::Dense, LemkeVariant::Basis] {
            let s = solve(&[&[2.0, 1.0], &[1.0, 2.0]], &[-5.0, -6.0], v).unwrap();
            assert!((s.z()[0] - 4.0 / 3.0).abs() < 1e-12, "{:?}", s.z());
            assert!((s.z()[1] - 7.0 / 3.0).abs() < 1e-12);
            let s = solve(&[&[2.0, 1.0], &[1.0, 2.0]], &[-1.0, 5.0], v).unwrap();
            assert!((s.z()[0] - 0.5).abs() < 1e-14 && s.z()[1] == 0.0);
            assert!(matches!(
                solve(&[&[-1.0, 0.0], &[0.0, -1.0]], &[-1.0, -1.0], v),
                Err(LcpError::RayTermination { .. })
            ));
        }
    }
}
