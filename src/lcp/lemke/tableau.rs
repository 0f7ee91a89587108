//! The dense basis representation ([`LemkeVariant::Dense`](super::LemkeVariant::Dense)):
//! the explicit `n x n` inverse `B^-1`, updated by a Gauss–Jordan pivot.
//! Keys of the ratio test are the rows of the tableau.

use super::factor::SharedFactor;
use super::path::{BasisRepresentation, Terminal};
use super::ratio::{inverse_column_magnitudes, ratio_test, RatioTolerances, Ties};
use super::scaling::ScaledProblem;
use super::storage::{grow_square, NONE};
use crate::kernels;

/// The classic tableau: `B^-1`, the basic variable of each row and the
/// basic values.
#[derive(Clone, Default)]
pub(super) struct Tableau {
    /// The dimension of the problem.
    n: usize,
    /// `B^-1` (column-major, leading dimension `n`); grown when this
    /// representation first runs.
    inverse: Vec<f64>,
    /// `head[r]`: the basic variable of row `r`.
    head: Vec<usize>,
    /// `w_row[i]`: the row of the basic `w_i`, or `NONE`.
    w_row: Vec<usize>,
    /// Basic values, by row.
    x: Vec<f64>,
    /// The entering column, by row, and the magnitudes of its terms.
    d: Vec<f64>,
    dabs: Vec<f64>,
}

impl Tableau {
    pub(super) fn reserve(&mut self, cap: usize) {
        for v in [&mut self.x, &mut self.d, &mut self.dabs] {
            v.resize(cap + 1, 0.0);
        }
        for v in [&mut self.head, &mut self.w_row] {
            v.resize(cap + 1, 0);
        }
    }

    /// Grow the `cap x cap` inverse now rather than at the first run (see
    /// `Lemke::reserve`).
    pub(super) fn reserve_square(&mut self, cap: usize) {
        grow_square(&mut self.inverse, cap);
    }

    /// The basis of the cold start: every `w_i` basic, `x = q`.
    pub(super) fn start(&mut self, problem: &ScaledProblem, cap: usize) {
        let n = problem.n;
        self.n = n;
        grow_square(&mut self.inverse, cap);
        let inverse = &mut self.inverse[..n * n];
        inverse.fill(0.0);
        for i in 0..n {
            inverse[i + i * n] = 1.0;
            self.head[i] = i;
            self.w_row[i] = i;
            self.x[i] = problem.q[i];
        }
    }
}

impl BasisRepresentation for Tableau {
    fn entering_column(
        &mut self,
        problem: &ScaledProblem,
        entering: usize,
        tolerances: &RatioTolerances,
    ) {
        let n = problem.n;
        let z0 = 2 * n;
        let d = &mut self.d[..n];
        let dabs = &mut self.dabs[..n];
        if entering < n {
            d.copy_from_slice(&self.inverse[entering * n..(entering + 1) * n]);
            inverse_column_magnitudes(dabs, d, &self.inverse, n, n, tolerances.row_relative);
        } else {
            d.fill(0.0);
            dabs.fill(0.0);
            let col = if entering == z0 {
                &problem.cover[..n]
            } else {
                &problem.a[(entering - n) * n..(entering - n + 1) * n]
            };
            for (k, &ak) in col.iter().enumerate() {
                if ak != 0.0 {
                    let bk = &self.inverse[k * n..(k + 1) * n];
                    kernels::axpy_abs(d, dabs, bk, -ak, ak.abs());
                }
            }
        }
    }

    fn ratio_test(
        &self,
        tied: &mut Vec<(usize, f64)>,
        first: bool,
        tolerances: &RatioTolerances,
    ) -> bool {
        let candidates = (0..self.n).map(|i| (i, self.x[i], self.d[i], self.dabs[i]));
        ratio_test(tied, candidates, first, tolerances)
    }

    fn artificial_key(&self, tied: &[(usize, f64)], n: usize) -> Option<usize> {
        tied.iter().find(|t| self.head[t.0] == 2 * n).map(|t| t.0)
    }

    fn lexicographic(&self, problem: &ScaledProblem, ties: &mut Ties) -> usize {
        let n = problem.n;
        let (inverse, w_row) = (&self.inverse, &self.w_row);
        ties.lexicographic(
            n,
            |j| (w_row[j] != NONE).then(|| w_row[j]),
            |j| {
                inverse[j * n..(j + 1) * n]
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.abs()))
            },
            |row, j, cs| (inverse[row + j * n], cs),
        )
    }

    fn pivot(
        &mut self,
        problem: &ScaledProblem,
        entering: usize,
        r: usize,
        tied: &[(usize, f64)],
    ) -> usize {
        let n = problem.n;
        let dr = self.d[r];
        let theta = self.x[r] / dr;
        kernels::axpy(&mut self.x[..n], &self.d[..n], -theta);
        // The other tied rows are degenerate now: make them exactly so.
        for t in tied {
            self.x[t.0] = 0.0;
        }
        self.x[r] = theta;
        // Gauss–Jordan update of B^-1 on pivot row r.
        let d = &self.d[..n];
        for k in 0..n {
            let col = &mut self.inverse[k * n..(k + 1) * n];
            let p = col[r];
            if p != 0.0 {
                let p = p / dr;
                kernels::axpy(col, d, -p);
                col[r] = p;
            }
        }
        let leaving = self.head[r];
        self.head[r] = entering;
        if leaving < n {
            self.w_row[leaving] = NONE;
        }
        if entering < n {
            self.w_row[entering] = r;
        }
        leaving
    }

    fn keep_accurate(&mut self, _: &ScaledProblem, _: &mut SharedFactor, _: usize) -> bool {
        // The Gauss–Jordan update is not checked (the verification of the
        // result is).
        true
    }

    fn collect(&self, n: usize, terminal: &mut Terminal) {
        terminal.set.clear();
        for i in 0..n {
            let h = self.head[i];
            if h >= n && h < 2 * n {
                terminal.set.push(h - n);
                terminal.values[h - n] = self.x[i];
            }
        }
    }
}
