//! Linear complementarity problems (LCPs) and their solvers.
//!
//! # The problem
//!
//! Given a real `n x n` matrix `A` and a vector `q`, the LCP asks for `z`
//! such that
//!
//! ```text
//! w = A z + q,    z >= 0,    w >= 0,    z_i w_i = 0 for every i.
//! ```
//!
//! Each pair `(z_i, w_i)` is *complementary*: at most one of the two is
//! nonzero. [`Lcp`] holds the data (validated: square, matching sizes,
//! finite) and optional block sizes; [`LcpSolution`] holds `z`, `w`, how
//! the solution was obtained and what a warm start needs. Every solver
//! implements [`LcpSolver`], an object-safe trait (a simulation holds a
//! `Box<dyn LcpSolver>`).
//!
//! ```
//! use contact2d::lcp::{Lcp, LcpSolution, LcpSolver, Lemke, Pgs};
//! use faer::{Col, Mat};
//!
//! // A = [[2, 1], [1, 2]], q = (-5, -6): z = (4/3, 7/3), w = 0.
//! let a = Mat::from_fn(2, 2, |i, j| if i == j { 2.0 } else { 1.0 });
//! let lcp = Lcp::new(a, Col::from_fn(2, |i| [-5.0, -6.0][i]))?;
//! let mut solvers: Vec<Box<dyn LcpSolver>> = vec![Box::new(Lemke::new()), Box::new(Pgs::new())];
//! let mut sol = LcpSolution::new();
//! for s in &mut solvers {
//!     s.solve_into(&lcp, &mut sol, false)?;
//!     assert!((sol.z()[0] - 4.0 / 3.0).abs() < 1e-9 && (sol.z()[1] - 7.0 / 3.0).abs() < 1e-9);
//!     assert!(sol.residual() < 1e-9);
//! }
//! # Ok::<(), contact2d::lcp::LcpError>(())
//! ```
//!
//! # The residual, and what "solved" means
//!
//! A solver never returns `Ok` for something that is not a solution: before
//! returning, it recomputes `w = A z + q` from the problem data and checks
//! the dimensionless [`residual`]
//!
//! ```text
//! s_i = |q_i| + sum_j |A_ij z_j|          t_j = max_{k: s_k > 0} |A_kj| / s_k
//! residual = max_i max( |min(t_i z_i, w_i / s_i)|, |w_i - (A z + q)_i| / s_i )
//! ```
//!
//! `w_i / s_i` compares `w_i` with the terms that make it up, and `t_i z_i`
//! is the largest relative contribution of `z_i` to any row (bounded to
//! `[-1, 1]`); both are at most about 1 in magnitude. The residual is zero exactly for a solution,
//! and it does not change when `(A, q)` is multiplied by `s > 0` or
//! replaced by `(D1 A D2, D1 q)` with positive diagonal `D1, D2` (and `z`
//! by `D2^-1 z`): it does not depend on units. Contact matrices are about
//! `1e-8` m/N while gaps are metres; an absolute tolerance would be
//! meaningless, so none is used anywhere in this module.
//!
//! # Lemke's method ([`Lemke`])
//!
//! Lemke's complementary pivoting method adds an artificial variable `z0`
//! and a *covering vector* `d > 0`:
//!
//! ```text
//! w = A z + q + d z0,    z, w, z0 >= 0,    z . w = 0.
//! ```
//!
//! With `z = 0` and `z0 = max_i(-q_i / d_i)`, `w = q + d z0 >= 0` is a
//! feasible *almost complementary* point: the row `r` attaining the maximum
//! has `w_r = 0`, so `w_r` leaves the basis and `z0` enters. From then on
//! the *complement* of the variable that just left enters (`z_i` after
//! `w_i`, `w_i` after `z_i`), and the ordinary minimum ratio test of the
//! simplex method picks the basic variable that leaves. The path of
//! almost complementary bases ends either when `z0` leaves (then `z0 = 0`
//! and the basis is complementary: a solution) or when the entering column
//! has no positive entry (*ray termination*: the path goes to infinity).
//! For the matrix classes of interest (P-matrices, positive semidefinite
//! matrices with a feasible problem, copositive-plus matrices, and the
//! frictional contact matrix with small friction) the path ends in a
//! solution, and for copositive-plus `A` ray termination proves that the
//! LCP has no solution.
//!
//! **The lexicographic ratio test.** When several rows attain the minimum
//! ratio (degeneracy: `q` has zeros, as every frictional contact LCP has),
//! a naive choice can revisit a basis and cycle forever. The rule used here
//! breaks ties by comparing the rows of `[x_B, B^-1] / d_i` lexicographically
//! (column by column, the smallest leaves). Since `B^-1` is nonsingular no
//! two rows are equal, the choice is unique, the rows of the tableau stay
//! lexicographically positive, and no basis can repeat: the method
//! terminates. If `z0` is among the tied rows it leaves at once.
//! Tolerances: an entry `d_i` of the entering column takes part in the
//! ratio test only if `d_i > 1e-11 sum_k |B^-1_ik a_k|` (it is not
//! cancellation noise), and rows tie when their ratios agree to a relative
//! `1e-11`; the tied rows that do not leave are set to exactly zero, so a
//! degenerate basis stays exactly degenerate. Each test compares numbers of
//! the same units, so neither depends on the scaling of the problem.
//!
//! **Scaling.** Before pivoting `A` is equilibrated by row and column
//! factors (`D1 A D2`, at most two sweeps of Ruiz's iteration, which bring
//! the largest entry of every row and column close to 1) and `q` is divided
//! by its largest entry; this
//! conditions the factorizations, while the tolerances above are relative
//! by construction.
//!
//! **Covering vector.** The solver's, else the problem's
//! ([`Lcp::with_covering_vector`]), else all ones. The frictional contact
//! LCP sets `d = (s_L, s_L, s_F)` per pair (its natural length and force
//! scales), which makes the method independent of the units chosen for
//! lengths and forces. On a ray (or a numerical failure) the solver retries
//! with the other basis representation and then with ones in the
//! equilibrated problem; for copositive-plus `A` a ray with any `d > 0`
//! proves that no solution exists.
//!
//! **Basis representation.** The basis `B` is made of identity columns
//! (the basic `w_i`) and the columns of `-A` (and `-d`) of the basic `z`.
//! [`LemkeVariant::Basis`] (the default) stores only the inverse of the
//! `m x m` block `F = -A[R, S]` (`S` the basic z, `R` the rows whose `w`
//! is nonbasic) and updates it per pivot in one of four ways (border,
//! replace a column, replace a row, delete a row and a column), keeps
//! `G = A[R^c, S]` compact, and costs `O((n - m) m + m^2)` per pivot; the
//! residual of `B x = q` is checked every
//! 32 pivots and `F` refactorized when it has drifted.
//! [`LemkeVariant::Dense`] keeps the full `n x n` inverse (the classic
//! tableau, `O(n^2)` per pivot). See `docs/performance.md` for the numbers.
//!
//! **Verification and warm start.** When `z0` leaves, the basic set `S`
//! determines the solution: `A[S,S] z_S = -q_S`, `z_i = 0` elsewhere. It is
//! recomputed from a fresh LU factorization (with one step of iterative
//! refinement) and verified with the residual. A warm start does the same
//! with the basic set of the previous solution: if that verifies, the
//! solution is returned after one factorization and zero pivots;
//! otherwise Lemke's method pivots from the previous basis, with the
//! covering vector `d = B 1` (so `B^-1 d = 1` and the first pivot makes
//! every basic value nonnegative), which takes a few pivots when the active
//! set changes a little; if that fails the solver starts cold. `q >= 0`
//! returns `z = 0` without a pivot.
//!
//! # Projected Gauss–Seidel ([`Pgs`])
//!
//! PGS sweeps over the unknowns and solves each row for its unknown,
//! projecting onto `z_i >= 0`, with over- or under-relaxation `omega` in
//! `(0, 2)`:
//!
//! ```text
//! z_i <- max(0, z_i - omega (A z + q)_i / A_ii).
//! ```
//!
//! It converges for symmetric positive definite `A`, needs `A_ii > 0` (a
//! non-positive diagonal entry is an error, not a silent failure), and
//! stops when the residual falls below its tolerance, or fails with
//! [`LcpError::IterationLimit`] and the residual reached. In *block mode*
//! (when the problem has block sizes) each diagonal block is solved exactly
//! as a small LCP, by enumerating its complementary bases in a fixed order
//! and taking the first whose solution verifies; this is what makes PGS
//! usable on the frictional LCP, whose scalar diagonal has zeros.
//!
//! # Files
//!
//! [`read_lcp_json`] and [`write_lcp_json`] read and write an LCP as
//! `{"M": [[row], ...], "q": [...]}` (optionally `"blocks": [...]`), so a
//! failing problem can be saved and replayed; [`read_lcp_siconos`] and
//! [`read_fc2d_siconos`] read the text files of Siconos's test collection.
//! Every reader checks the sizes it is given before it allocates, and
//! refuses problems larger than [`DEFAULT_MAX_DIM`] unless given a larger
//! limit (the `_with_limit` variants).

mod io;
mod lemke;
mod pgs;
mod problem;
mod siconos;
mod solution;

pub use io::{read_lcp_json, read_lcp_json_with_limit, write_lcp_json, DEFAULT_MAX_DIM};
pub use lemke::{Lemke, LemkeVariant};
pub use pgs::Pgs;
pub(crate) use problem::next_matrix_version;
pub use problem::Lcp;
pub use siconos::{
    read_fc2d_siconos, read_fc2d_siconos_with_limit, read_lcp_siconos, read_lcp_siconos_with_limit,
    SiconosFc2d,
};
pub use solution::{residual, LcpSolution};

/// Errors from LCP construction and solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LcpError {
    /// The problem data are invalid (shapes, non-finite entries, blocks).
    #[error("invalid LCP: {reason}")]
    InvalidProblem {
        /// What is wrong.
        reason: String,
    },
    /// A solver setting is out of range (found by
    /// [`LcpSolver::check_settings`], which every solve of [`Lemke`] and
    /// [`Pgs`] runs first). The setting's `with_` method documents its range.
    #[error("invalid solver setting {name} = {value:e}: out of its range (see the documentation of its `with_` method)")]
    InvalidParameter {
        /// The setting, as `Type::setting` (`"Lemke::tolerance"`,
        /// `"Pgs::max_iterations"`, ...).
        name: &'static str,
        /// Its value (a count as `f64`; for a vector, its first entry out
        /// of range).
        value: f64,
    },
    /// Lemke's method ended on an unbounded ray: no solution is reachable
    /// (for copositive-plus `A`, the LCP has no solution).
    #[error("Lemke's method ended on a ray after {pivots} pivots: no solution reachable")]
    RayTermination {
        /// Pivots made before the ray was found.
        pivots: usize,
    },
    /// Lemke's method: the basis became numerically singular (the
    /// refactorization of the block basis failed), and every retry failed
    /// too, on a ray or in another singular basis. A round-off failure of
    /// the solver, not a property of the problem: the problem is usually
    /// degenerate or badly scaled: rescale it, or turn retries on if they
    /// are off ([`Lemke::with_retry`]).
    #[error("Lemke's method: the basis became numerically singular after {pivots} pivots (residual of the last point {residual:e}); the problem is likely degenerate or badly scaled")]
    SingularBasis {
        /// Pivots of the attempt that ended in the singular basis.
        pivots: usize,
        /// Residual of the last almost complementary point (ignoring `z0`).
        residual: f64,
    },
    /// Lemke's method reached its pivot limit.
    #[error("pivot limit reached after {pivots} pivots (residual {residual:e})")]
    PivotLimit {
        /// Pivots made.
        pivots: usize,
        /// Residual of the last almost complementary point (ignoring `z0`).
        residual: f64,
    },
    /// Projected Gauss–Seidel did not reach its tolerance.
    #[error("PGS did not converge in {iterations} sweeps (residual {residual:e})")]
    IterationLimit {
        /// Sweeps made.
        iterations: usize,
        /// Residual reached.
        residual: f64,
    },
    /// Scalar PGS needs `A_ii > 0`.
    #[error("PGS needs a positive diagonal, but A[{index}, {index}] = {value:e}")]
    NonPositiveDiagonal {
        /// The row.
        index: usize,
        /// The diagonal entry.
        value: f64,
    },
    /// Block PGS: every complementary basis of a diagonal block is singular.
    #[error("block PGS: every complementary basis of the diagonal block {block} (rows {start}..{end}) is singular")]
    SingularBlock {
        /// Index of the block.
        block: usize,
        /// First row of the block.
        start: usize,
        /// One past the last row of the block.
        end: usize,
    },
    /// The numbers of the problem overflow: from finite data, a pivot or
    /// the computation of `w = A z + q` or of the residual on the original
    /// problem gave an infinite or NaN value (typically entries near
    /// `f64::MAX`, about `1.8e308`, whose sums exceed the floating-point
    /// range). No solution is returned: the verification is made on the
    /// original data, which cannot be evaluated. Rescale the problem
    /// (divide `A` and `q` by a common factor, a power of two keeps every
    /// digit) so that its entries and their sums stay well inside the
    /// range, and solve again.
    #[error("the numbers of the LCP overflow ({detail}): rescale the problem (divide A and q by a common factor, such as a power of two) so that its entries and their sums stay well inside the floating-point range")]
    Overflow {
        /// What overflowed, and where.
        detail: String,
    },
    /// The solver finished, but its result failed the final check.
    #[error("unverified solution: residual {residual:e} exceeds {tolerance:e} ({detail})")]
    Unverified {
        /// Residual of the best candidate.
        residual: f64,
        /// The tolerance it had to meet.
        tolerance: f64,
        /// What happened.
        detail: String,
    },
}

/// What an [`LcpSolver`] keeps between solves, saved by
/// [`LcpSolver::save_state`] and given back to
/// [`LcpSolver::restore_state`]; opaque, and shared by its clones.
#[derive(Clone)]
pub struct SolverState(std::sync::Arc<dyn std::any::Any + Send + Sync>);

impl SolverState {
    /// Wrap a solver's own state (for implementors of [`LcpSolver`]).
    pub fn new<T: std::any::Any + Send + Sync>(state: T) -> SolverState {
        SolverState(std::sync::Arc::new(state))
    }

    /// The state, if it is a `T`.
    pub fn downcast_ref<T: std::any::Any>(&self) -> Option<&T> {
        self.0.downcast_ref::<T>()
    }
}

impl std::fmt::Debug for SolverState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SolverState").finish_non_exhaustive()
    }
}

/// A solver for linear complementarity problems.
///
/// The trait is object safe, so solvers can be chosen at run time and held
/// as `Box<dyn LcpSolver>`.
pub trait LcpSolver: std::fmt::Debug + Send {
    /// A short name (`"lemke"`, `"pgs"`).
    fn name(&self) -> &'static str;

    /// Solve `lcp`.
    ///
    /// If `warm_start` is true, `solution` holds on entry a previous
    /// solution (possibly of a different dimension: then it is ignored)
    /// used as a starting point. On `Ok`, `solution` holds the new,
    /// verified solution. On `Err`, `solution` is left unchanged.
    ///
    /// No allocation happens when `lcp.dim()` does not exceed the largest
    /// dimension this solver and this `solution` have seen before.
    ///
    /// # Errors
    /// See [`LcpError`]: every error means that no verified solution was
    /// found.
    fn solve_into(
        &mut self,
        lcp: &Lcp,
        solution: &mut LcpSolution,
        warm_start: bool,
    ) -> Result<(), LcpError>;

    /// Check every setting of the solver: `Ok` if each is in its range,
    /// else [`LcpError::InvalidParameter`] naming the first that is not.
    /// [`DynamicContactProblemBuilder::build`](crate::problem::DynamicContactProblemBuilder::build)
    /// calls it, so that a bad setting is refused before the first step,
    /// and the solvers of this crate call it at the start of every solve.
    /// The default (a solver without settings to check) is `Ok`.
    ///
    /// # Errors
    /// [`LcpError::InvalidParameter`].
    fn check_settings(&self) -> Result<(), LcpError> {
        Ok(())
    }

    /// Grow the solver's workspaces for problems of dimension up to `dim`,
    /// so that later solves of such problems do not allocate (a time
    /// integrator calls this once, for the largest LCP it can form). The
    /// default does nothing.
    fn reserve(&mut self, dim: usize) {
        let _ = dim;
    }

    /// What this solver keeps from one solve to the next and later solves
    /// depend on (beyond the [`LcpSolution`] they are warm started from),
    /// to go back to with [`restore_state`](Self::restore_state): a
    /// simulation's [`Checkpoint`](crate::problem::Checkpoint) holds it,
    /// so that a run continued from the checkpoint repeats the solves that
    /// followed it bit for bit. [`Lemke`] keeps its equilibration and
    /// factors across solves of the same matrix and of its continuations.
    /// `None` (the default): the solver keeps nothing a later result
    /// depends on.
    fn save_state(&self) -> Option<SolverState> {
        None
    }

    /// Go back to a state [`save_state`](Self::save_state) of a solver of
    /// the same type saved. Returns `false` (and changes nothing) if
    /// `state` is not one this solver saves; the default keeps nothing and
    /// returns `false`.
    fn restore_state(&mut self, state: &SolverState) -> bool {
        let _ = state;
        false
    }

    /// Solve `lcp` into a new [`LcpSolution`] (allocates), optionally warm
    /// started from a previous solution.
    ///
    /// # Errors
    /// As [`solve_into`](Self::solve_into).
    fn solve(
        &mut self,
        lcp: &Lcp,
        warm_start: Option<&LcpSolution>,
    ) -> Result<LcpSolution, LcpError> {
        let mut solution = warm_start.cloned().unwrap_or_default();
        self.solve_into(lcp, &mut solution, warm_start.is_some())?;
        Ok(solution)
    }
}
