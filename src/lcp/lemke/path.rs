//! The path of almost complementary bases, followed once for every basis
//! representation ([`BasisRepresentation`]).
//!
//! Variables are numbered `w_i = i`, `z_j = n + j` and `z0 = 2n`; the
//! complement of `w_i` is `z_i` and vice versa.

use super::factor::SharedFactor;
use super::ratio::{RatioTolerances, Ties};
use super::scaling::ScaledProblem;

/// The options of one run.
#[derive(Clone, Copy)]
pub(super) struct Options {
    /// The pivot limit of the run.
    pub(super) pivot_limit: usize,
    pub(super) tolerances: RatioTolerances,
}

/// How a run ended.
pub(super) enum Outcome {
    /// `z0` left the basis: the basis is complementary.
    Solved { pivots: usize },
    /// The entering column has no pivot: the path goes to infinity.
    Ray { pivots: usize },
    /// The pivot limit was reached.
    Limit { pivots: usize },
    /// The basis became numerically singular.
    Singular { pivots: usize },
}

impl Outcome {
    pub(super) fn pivots(&self) -> usize {
        match *self {
            Outcome::Solved { pivots }
            | Outcome::Ray { pivots }
            | Outcome::Limit { pivots }
            | Outcome::Singular { pivots } => pivots,
        }
    }
}

/// Where a run ended: the basic z (without `z0`) and their values in the
/// equilibrated problem, for the verification.
#[derive(Clone, Default)]
pub(super) struct Terminal {
    /// The indices `j` of the basic `z_j`.
    pub(super) set: Vec<usize>,
    /// `values[j]`: the value of the basic `z_j` (indexed by `j`).
    pub(super) values: Vec<f64>,
    /// After a ray: the pair whose two members are both nonbasic (the
    /// entering variable's), or `n` for the first pivot.
    pub(super) ray_pair: usize,
}

impl Terminal {
    pub(super) fn reserve(&mut self, cap: usize) {
        self.set.resize(cap + 1, 0);
        self.set.clear();
        self.values.resize(cap + 1, 0.0);
    }
}

/// A representation of the basis `B` and of the basic values `x = B^-1 q`:
/// what the pivoting loop [`follow_path`] needs of it. A *key* names a
/// basic variable in the ratio test (a row of the tableau, or a variable).
pub(super) trait BasisRepresentation {
    /// Compute the column `B^-1 a_entering` of the entering variable and
    /// the magnitudes of the terms that make up each entry (for a column
    /// of the inverse, see [`inverse_column_magnitudes`](super::ratio::inverse_column_magnitudes)).
    fn entering_column(
        &mut self,
        problem: &ScaledProblem,
        entering: usize,
        tolerances: &RatioTolerances,
    );

    /// The ratio test over the basic variables (see
    /// [`ratio_test`](super::ratio::ratio_test)); `false` on a ray.
    fn ratio_test(
        &self,
        tied: &mut Vec<(usize, f64)>,
        first: bool,
        tolerances: &RatioTolerances,
    ) -> bool;

    /// The key of `z0` if it is among the tied rows (then it leaves at once).
    fn artificial_key(&self, tied: &[(usize, f64)], n: usize) -> Option<usize>;

    /// The lexicographic rule among the tied rows.
    fn lexicographic(&self, problem: &ScaledProblem, ties: &mut Ties) -> usize;

    /// Pivot: `entering` enters, the basic variable of `key` leaves; the
    /// other tied rows become exactly degenerate. Returns the variable that
    /// left.
    fn pivot(
        &mut self,
        problem: &ScaledProblem,
        entering: usize,
        key: usize,
        tied: &[(usize, f64)],
    ) -> usize;

    /// After pivot number `pivots`: check the accuracy of the
    /// representation and restore it if needed; `false` if the basis is
    /// numerically singular.
    fn keep_accurate(
        &mut self,
        problem: &ScaledProblem,
        factor: &mut SharedFactor,
        pivots: usize,
    ) -> bool;

    /// Write the current basic z (without `z0`) and their values.
    fn collect(&self, n: usize, terminal: &mut Terminal);
}

/// Lemke's method from the current basis of `basis`, with `z0` entering
/// first, until `z0` leaves, a ray, the pivot limit or a singular basis.
pub(super) fn follow_path<B: BasisRepresentation>(
    basis: &mut B,
    problem: &ScaledProblem,
    factor: &mut SharedFactor,
    ties: &mut Ties,
    terminal: &mut Terminal,
    options: &Options,
) -> Outcome {
    let n = problem.n;
    let z0 = 2 * n;
    let mut entering = z0;
    let mut pivots = 0usize;
    loop {
        // Checked before the pivot, so that a run never makes more than
        // its limit (the limit of a repair can be what is left of the
        // solver's).
        if pivots >= options.pivot_limit {
            basis.collect(n, terminal);
            return Outcome::Limit { pivots };
        }
        let first = pivots == 0;
        basis.entering_column(problem, entering, &options.tolerances);
        if !basis.ratio_test(&mut ties.tied, first, &options.tolerances) {
            basis.collect(n, terminal);
            terminal.ray_pair = if entering < n { entering } else { entering - n };
            return Outcome::Ray { pivots };
        }
        let key = match basis.artificial_key(&ties.tied, n) {
            Some(key) => key,
            None if ties.tied.len() == 1 => ties.tied[0].0,
            None => basis.lexicographic(problem, ties),
        };
        let leaving = basis.pivot(problem, entering, key, &ties.tied);
        pivots += 1;
        if leaving == z0 {
            basis.collect(n, terminal);
            return Outcome::Solved { pivots };
        }
        if !basis.keep_accurate(problem, factor, pivots) {
            basis.collect(n, terminal);
            return Outcome::Singular { pivots };
        }
        entering = if leaving < n {
            leaving + n
        } else {
            leaving - n
        };
    }
}
