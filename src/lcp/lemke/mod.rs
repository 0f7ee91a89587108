//! Lemke's complementary pivoting method with a lexicographic ratio test.
//!
//! See the [module documentation](super) for the method. This folder holds
//! the solver object, its settings and the order of its attempts (here);
//! the workspace and the runs it makes, with the repair of a terminal
//! basis that fails verification (`work.rs`); the verification of a
//! terminal basis (`verify.rs`); the path of almost complementary bases,
//! written once for both basis representations (`path.rs`); the
//! representations themselves ([`LemkeVariant`]: `tableau.rs`,
//! `block_basis.rs`); the ratio test and its lexicographic rule
//! (`ratio.rs`); the equilibration of the problem (`scaling.rs`); the
//! dense factorization that the verification and the block basis share
//! (`factor.rs`); and the conventions of the dense workspaces
//! (`storage.rs`).
//!
//! The files import one another along a DAG, in layers: a file imports
//! only files of the layers below its own, and no file imports this one.
//!
//! ```text
//! mod.rs                                   (the solver, its attempts)
//! work.rs                                  (the runs, the repair)
//! verify.rs                                (the verification)
//! tableau.rs, block_basis.rs               (the representations)
//! path.rs                                  (the path)
//! ratio.rs, scaling.rs, factor.rs, storage.rs   (leaves)
//! ```
//!
//! In full: `path` uses `ratio`, `scaling`, `factor`; `tableau` and
//! `block_basis` use `path`, `ratio`, `scaling`, `factor`, `storage`;
//! `verify` uses `block_basis`, `path`, `scaling`, `factor`; `work` uses
//! all of these but `storage`; `mod.rs` uses `work`, `path`, `ratio`, `block_basis`.

mod block_basis;
mod factor;
mod path;
mod ratio;
mod scaling;
mod storage;
mod tableau;
mod verify;
mod work;

use std::fmt;

use super::{Lcp, LcpError, LcpSolution, LcpSolver};
use block_basis::WarmCover;
use path::{Options, Outcome};
use ratio::RatioTolerances;
use work::Work;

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
/// ([`with_retry`](Self::with_retry)). Each `with_*` returns the solver
/// and never fails; every setting has a getter of its bare name, and the
/// values are checked by [`check_settings`](LcpSolver::check_settings) and
/// at the start of every solve ([`LcpError::InvalidParameter`], which names
/// the setting and its value).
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

/// `Ok` if `value` is a tolerance, finite and in `(0, 1)`; else the error
/// that names the setting.
fn check_tolerance(name: &'static str, value: f64) -> Result<(), LcpError> {
    if value.is_finite() && value > 0.0 && value < 1.0 {
        Ok(())
    } else {
        Err(LcpError::InvalidParameter { name, value })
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
    /// The entries are checked by [`check_settings`](LcpSolver::check_settings)
    /// and by every solve ([`LcpError::InvalidParameter`] with
    /// `name = "Lemke::covering_vector"` and the first entry that is not
    /// finite and positive); the length by every solve
    /// ([`LcpError::InvalidProblem`]).
    pub fn with_covering_vector(mut self, d: Vec<f64>) -> Self {
        self.covering = Some(d);
        self
    }

    /// Use the default covering vector (all ones in the equilibrated problem).
    pub fn with_default_covering(mut self) -> Self {
        self.covering = None;
        self
    }

    /// Bound the pivots of each run of Lemke's method by `limit` (`None`:
    /// the default `max(1000, 50 n)` for a problem of dimension `n`, see
    /// [`pivot_limit_for`](Self::pivot_limit_for)).
    ///
    /// A run is either the pivoting from a warm start's basis (see
    /// [`with_warm_pivoting`](Self::with_warm_pivoting)) or one attempt from
    /// the cold start together with the repairs of its terminal basis,
    /// which share what is left of its limit. A cold attempt that reaches
    /// the limit ends the solve with [`LcpError::PivotLimit`]: the limit is
    /// final, and the remaining attempts of [`with_retry`](Self::with_retry)
    /// are not made (each would start over with as many pivots to make). A
    /// warm-start run that reaches it falls back to the cold start, as on
    /// any other failure of that run. The pivots reported (in the solution
    /// or in the error) are the total over all runs, so they exceed the
    /// limit when an earlier attempt ended on a ray or in a basis that
    /// failed verification. A problem with `q >= 0`, or a warm start whose
    /// basis solves the new problem, needs no pivot.
    ///
    /// `Some(0)` is refused by [`check_settings`](LcpSolver::check_settings)
    /// and by every solve ([`LcpError::InvalidParameter`] with
    /// `name = "Lemke::pivot_limit"`): every problem that needs a pivot
    /// would fail.
    pub fn with_pivot_limit(mut self, limit: Option<usize>) -> Self {
        self.pivot_limit = limit;
        self
    }

    /// The largest [residual](super::residual) accepted as a solution
    /// (default `1e-9`). Must be finite and in `(0, 1)`
    /// ([`LcpError::InvalidParameter`] with `name = "Lemke::tolerance"`
    /// from [`check_settings`](LcpSolver::check_settings) and every solve).
    pub fn with_tolerance(mut self, tol: f64) -> Self {
        self.tolerance = tol;
        self
    }

    /// An entry `d_i` of the entering column takes part in the ratio test
    /// only if `d_i > tol * sum_k |terms of d_i|` (the magnitudes of the
    /// products that were added up to compute `d_i`; default `1e-11`).
    /// Must be finite and in `(0, 1)` ([`LcpError::InvalidParameter`] with
    /// `name = "Lemke::pivot_tolerance"` from
    /// [`check_settings`](LcpSolver::check_settings) and every solve).
    pub fn with_pivot_tolerance(mut self, tol: f64) -> Self {
        self.pivot_tolerance = tol;
        self
    }

    /// Rows whose ratio `x_i / d_i` is within a relative `tol` of the
    /// minimum tie in the ratio test and are separated by the
    /// lexicographic rule (default `1e-11`); the tied rows that do not
    /// leave are set to exactly zero, so the degeneracy stays exact.
    /// Must be finite and in `(0, 1)` ([`LcpError::InvalidParameter`] with
    /// `name = "Lemke::degeneracy_tolerance"` from
    /// [`check_settings`](LcpSolver::check_settings) and every solve).
    pub fn with_degeneracy_tolerance(mut self, tol: f64) -> Self {
        self.degeneracy_tolerance = tol;
        self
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
    /// `true`). The reported pivot count is the total over all runs; a run
    /// that reaches the [pivot limit](Self::with_pivot_limit) is not
    /// retried.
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

    /// The pivot limit as set (`None`: the default, `max(1000, 50 n)`).
    pub fn pivot_limit(&self) -> Option<usize> {
        self.pivot_limit
    }

    /// The pivot limit applied to an LCP of dimension `n`.
    pub fn pivot_limit_for(&self, n: usize) -> usize {
        self.pivot_limit
            .unwrap_or_else(|| 1000usize.max(n.saturating_mul(50)))
    }

    /// The verification tolerance.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The relative pivot tolerance of the ratio test.
    pub fn pivot_tolerance(&self) -> f64 {
        self.pivot_tolerance
    }

    /// The relative degeneracy tolerance of the ratio test.
    pub fn degeneracy_tolerance(&self) -> f64 {
        self.degeneracy_tolerance
    }

    /// The basis representation.
    pub fn variant(&self) -> LemkeVariant {
        self.variant
    }

    /// Whether failed runs are retried.
    pub fn retry(&self) -> bool {
        self.retry
    }

    /// Whether a warm start pivots from the previous basis.
    pub fn warm_pivoting(&self) -> bool {
        self.warm_pivoting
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

    /// Every setting in its range: the three tolerances finite and in
    /// `(0, 1)`, the pivot limit not `Some(0)`, the covering vector's
    /// entries finite and positive.
    fn check_settings(&self) -> Result<(), LcpError> {
        check_tolerance("Lemke::tolerance", self.tolerance)?;
        check_tolerance("Lemke::pivot_tolerance", self.pivot_tolerance)?;
        check_tolerance("Lemke::degeneracy_tolerance", self.degeneracy_tolerance)?;
        if self.pivot_limit == Some(0) {
            return Err(LcpError::InvalidParameter {
                name: "Lemke::pivot_limit",
                value: 0.0,
            });
        }
        if let Some(&value) = self
            .covering
            .iter()
            .flatten()
            .find(|v| !(v.is_finite() && **v > 0.0))
        {
            return Err(LcpError::InvalidParameter {
                name: "Lemke::covering_vector",
                value,
            });
        }
        Ok(())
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
        self.check_settings()?;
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
        let limit = self.pivot_limit_for(n);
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
            Failure::Unverified { residual } => LcpError::Unverified {
                residual,
                tolerance: tol,
                detail: "Lemke's method terminated but the solution failed verification".into(),
            },
            Failure::Singular { pivots, residual } => LcpError::SingularBasis { pivots, residual },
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
