//! The minimum ratio test and its lexicographic tie-break, as functions on
//! slices and closures, independent of how the basis is represented.

/// The relative tolerances of the ratio test (see
/// [`Lemke::with_pivot_tolerance`](super::Lemke::with_pivot_tolerance) and
/// [`Lemke::with_degeneracy_tolerance`](super::Lemke::with_degeneracy_tolerance)).
#[derive(Clone, Copy, Debug)]
pub(super) struct RatioTolerances {
    /// An entry `d` of the entering column is a pivot candidate only if
    /// `d > pivot_tolerance * dabs`.
    pub(super) pivot_tolerance: f64,
    /// Ratios within a relative `degeneracy_tolerance` of the minimum tie.
    pub(super) degeneracy_tolerance: f64,
    /// How the round-off of an entering column copied from the basis
    /// inverse (a `w` enters) is measured: see [`inverse_column_magnitudes`].
    pub(super) row_relative: bool,
}

/// The magnitudes `dabs` against which the pivot tolerance judges the
/// entries `d` of an entering column that is a column of the basis inverse
/// (a `w` enters). Its entries are not sums of terms computed here but the
/// results of every update so far. With `row_relative`, the round-off of
/// an entry is taken relative to the largest entry of its row of the
/// inverse (`inverse` column-major with leading dimension `ld`, `cols`
/// columns): an entry that is zero in exact arithmetic comes out as
/// `1e-16` next to entries of size 1 in its row, and in a row whose basic
/// value is exactly degenerate (a tied row that did not leave) it would be
/// a pivot of ratio 0 that the lexicographic rule cannot sort out (on
/// `lcp_tobenna` the path then leaves the exact one at pivot 26 and never
/// ends). The row, not the column: the rows are in the units of their
/// basic variables (`z0`'s differs). Without it, `dabs = |d|` (every
/// nonzero entry counts), the retry when entries of wildly different
/// magnitudes (`1e-300` next to `1e300`) defeat the row measure.
pub(super) fn inverse_column_magnitudes(
    dabs: &mut [f64],
    d: &[f64],
    inverse: &[f64],
    ld: usize,
    cols: usize,
    row_relative: bool,
) {
    if row_relative {
        dabs.fill(0.0);
        for p in 0..cols {
            let col = &inverse[p * ld..p * ld + dabs.len()];
            for (da, v) in dabs.iter_mut().zip(col) {
                *da = crate::kernels::fmax(*da, v.abs());
            }
        }
    } else {
        for (da, v) in dabs.iter_mut().zip(d) {
            *da = v.abs();
        }
    }
}

/// The rows that tie in a ratio test and the workspace of the
/// lexicographic rule that separates them. Grows to the largest dimension.
#[derive(Clone, Default)]
pub(super) struct Ties {
    /// `(key, |d|)` of the rows attaining the minimum ratio.
    pub(super) tied: Vec<(usize, f64)>,
    /// The candidates the lexicographic rule narrows down (a copy of `tied`,
    /// which the pivot still needs whole).
    candidates: Vec<(usize, f64)>,
    /// The entries of one column of `B^-1 / d` over the candidates.
    values: Vec<f64>,
}

impl Ties {
    pub(super) fn reserve(&mut self, cap: usize) {
        self.tied.reserve(cap + 1);
        self.candidates.reserve(cap + 1);
        self.values.reserve(cap + 1);
    }

    /// [`lexicographic_rule`] on a copy of the tied rows.
    pub(super) fn lexicographic(
        &mut self,
        n: usize,
        unit: impl FnMut(usize) -> Option<usize>,
        column_scale: impl FnMut(usize) -> f64,
        entry: impl FnMut(usize, usize, f64) -> (f64, f64),
    ) -> usize {
        self.candidates.clear();
        self.candidates.extend_from_slice(&self.tied);
        lexicographic_rule(
            &mut self.candidates,
            &mut self.values,
            n,
            unit,
            column_scale,
            entry,
        )
    }
}

/// The ratio test. Candidates are `(key, x, d, dabs)` where `dabs` is
/// the sum of the magnitudes of the terms that were added up to give
/// `d` (so `d` is round-off when `|d|` is tiny compared with `dabs`);
/// with `first` (the entering of `z0`) every row is a candidate with
/// `-d > 0` and `x` may be negative. Fills `tied` with the keys (and
/// `|d|`) of the rows that attain the minimum ratio within a relative
/// tolerance; returns `false` on ray termination. Both tests compare
/// quantities of the same units, so they do not depend on scaling.
pub(super) fn ratio_test<I>(
    tied: &mut Vec<(usize, f64)>,
    candidates: I,
    first: bool,
    tolerances: &RatioTolerances,
) -> bool
where
    I: Iterator<Item = (usize, f64, f64, f64)> + Clone,
{
    let sign = if first { -1.0 } else { 1.0 };
    let value = |x: f64| if first { x } else { x.max(0.0) };
    let mut ratio_min = f64::INFINITY;
    for (_, x, d, dabs) in candidates.clone() {
        let sd = sign * d;
        if sd > tolerances.pivot_tolerance * dabs {
            let r = value(x) / sd;
            if r < ratio_min {
                ratio_min = r;
            }
        }
    }
    tied.clear();
    if !ratio_min.is_finite() {
        return false;
    }
    let cut = ratio_min + tolerances.degeneracy_tolerance * ratio_min.abs();
    for (k, x, d, dabs) in candidates {
        let sd = sign * d;
        if sd > tolerances.pivot_tolerance * dabs && value(x) / sd <= cut {
            tied.push((k, sd));
        }
    }
    true
}

/// The lexicographic rule among the tied rows `tied` (`(key, |d|)`, at
/// least one): the lexicographically smallest row of `B^-1 / d_i`, column
/// by column. `unit(j)` returns `Some(key)` when column `j` of `B^-1` is
/// the unit vector of the row `key` (a basic `w_j`: then that row is not
/// the smallest and drops out); otherwise `column_scale(j)` is computed
/// once and `entry(key, j, column_scale)` returns the entry of `B^-1` and
/// the magnitude below which it is round-off. Entries that agree within
/// `1e-10` of the largest magnitude in the column are equal. `values` is
/// workspace. Returns the key of the leaving row.
pub(super) fn lexicographic_rule(
    tied: &mut Vec<(usize, f64)>,
    values: &mut Vec<f64>,
    n: usize,
    mut unit: impl FnMut(usize) -> Option<usize>,
    mut column_scale: impl FnMut(usize) -> f64,
    mut entry: impl FnMut(usize, usize, f64) -> (f64, f64),
) -> usize {
    const LEX_TOL: f64 = 1e-10;
    for j in 0..n {
        if tied.len() <= 1 {
            break;
        }
        if let Some(key) = unit(j) {
            if let Some(p) = tied.iter().position(|t| t.0 == key) {
                tied.swap_remove(p);
            }
            continue;
        }
        let cs = column_scale(j);
        let mut vmin = f64::INFINITY;
        let mut scale: f64 = 0.0;
        values.clear();
        for t in tied.iter() {
            let (v, mag) = entry(t.0, j, cs);
            let v = v / t.1;
            values.push(v);
            vmin = vmin.min(v);
            scale = scale.max(mag / t.1);
        }
        if scale == 0.0 {
            continue;
        }
        let cut = vmin + LEX_TOL * scale;
        if !cut.is_finite() {
            // Non-finite entries (a basis gone bad; the verification
            // will reject the result): keep the candidates as they are.
            break;
        }
        let mut keep = 0;
        for k in 0..tied.len() {
            if values[k] <= cut {
                tied[keep] = tied[k];
                keep += 1;
            }
        }
        tied.truncate(keep.max(1));
    }
    // Ties that survive every column (only through round-off): the
    // largest pivot is the most stable choice.
    let mut best = tied[0];
    for &t in tied.iter() {
        if t.1 > best.1 {
            best = t;
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: RatioTolerances = RatioTolerances {
        pivot_tolerance: 1e-11,
        degeneracy_tolerance: 1e-11,
        row_relative: true,
    };

    fn ties(candidates: &[(usize, f64, f64, f64)], first: bool) -> Option<Vec<usize>> {
        let mut tied = Vec::new();
        ratio_test(&mut tied, candidates.iter().copied(), first, &TOL)
            .then(|| tied.iter().map(|t| t.0).collect())
    }

    #[test]
    fn minimum_ratio_and_ties() {
        // Ratios 2, 1, 1 (to 1e-13), and a negative d that does not count.
        let c = [
            (0, 2.0, 1.0, 1.0),
            (1, 1.0, 1.0, 1.0),
            (2, 2.0 + 2e-13, 2.0, 2.0),
            (3, 0.0, -1.0, 1.0),
        ];
        assert_eq!(ties(&c, false), Some(vec![1, 2]));
        // A negative basic value counts as zero: it leaves first.
        let c = [(0, 1.0, 1.0, 1.0), (1, -1e-16, 1.0, 1.0)];
        assert_eq!(ties(&c, false), Some(vec![1]));
    }

    #[test]
    fn roundoff_entries_are_not_pivots_and_rays_are_reported() {
        // d = 1e-14 made of terms of size 1: cancellation noise.
        let c = [(0, 1.0, 1e-14, 1.0), (1, 1.0, -1.0, 1.0)];
        assert_eq!(ties(&c, false), None);
        // Without it, row 0 would be the pivot.
        let c = [(0, 1.0, 1e-14, 1e-14), (1, 1.0, -1.0, 1.0)];
        assert_eq!(ties(&c, false), Some(vec![0]));
    }

    #[test]
    fn first_pivot_takes_the_most_negative_value() {
        // z0 enters with d = -cover: the row of max(-x / cover) leaves.
        let c = [
            (0, -1.0, -1.0, 1.0),
            (1, -3.0, -1.0, 1.0),
            (2, 2.0, -1.0, 1.0),
        ];
        assert_eq!(ties(&c, true), Some(vec![1]));
    }

    #[test]
    fn ratio_test_does_not_depend_on_scale() {
        for s in [1e-30, 1.0, 1e30] {
            let c = [(0, 2.0 * s, 1.0, 1.0), (1, 1.0 * s, 1.0, 1.0)];
            assert_eq!(ties(&c, false), Some(vec![1]));
        }
    }

    #[test]
    fn lexicographic_rule_separates_ties() {
        // Rows 0 and 1 tie; column 0 of B^-1 is the unit vector of row 2
        // (not tied: nothing changes), column 1 has the entries 1 and 0.5
        // (divided by d = 1 and 1): row 1 is smaller.
        let inverse = [[0.0, 1.0], [0.0, 0.5], [1.0, 0.0]];
        let mut tied = vec![(0, 1.0), (1, 1.0)];
        let key = lexicographic_rule(
            &mut tied,
            &mut Vec::new(),
            2,
            |j| (j == 0).then_some(2),
            |_| 1.0,
            |row, j, cs| (inverse[row][j], cs),
        );
        assert_eq!(key, 1);
        // A unit column of a tied row removes it.
        let mut tied = vec![(0, 1.0), (2, 1.0)];
        let key = lexicographic_rule(
            &mut tied,
            &mut Vec::new(),
            2,
            |j| (j == 0).then_some(2),
            |_| 1.0,
            |row, j, cs| (inverse[row][j], cs),
        );
        assert_eq!(key, 0);
        // Rows equal in every column: the larger pivot leaves.
        let mut tied = vec![(0, 1.0), (1, 2.0)];
        let key = lexicographic_rule(
            &mut tied,
            &mut Vec::new(),
            2,
            |_| None,
            |_| 1.0,
            |_, _, cs| (0.0, cs),
        );
        assert_eq!(key, 1);
    }
}
