//! Small dense systems solved directly, without a workspace: Gaussian
//! elimination with partial pivoting for `A x = b` and Gauss-Jordan
//! elimination for `A^-1`, both with a singularity test relative to the
//! largest entry of `A` (the sizes here are a few unknowns: the rigid-body
//! modes of a body, the basis of a small LCP block).

use faer::Mat;

/// Solve the `n x n` system `a x = b` in place by Gaussian elimination with
/// partial pivoting: `a` is row-major (`a[i * n + j]`), `b` becomes `x`.
///
/// The pivot of each column is the entry of largest magnitude on or below
/// the diagonal (the last one on a tie), rows are swapped only when it is
/// not on the diagonal, and every row below is eliminated (a zero
/// multiplier included); back substitution runs from the last unknown,
/// subtracting the known ones in increasing order. `false` if every entry
/// of `a` is zero or a pivot is at most `relative_pivot_tolerance` times
/// the largest entry of `a` (numerically singular); `a` and `b` are then
/// partly eliminated and must not be used.
///
/// # Panics
/// If `a` has fewer than `n * n` entries or `b` fewer than `n`.
#[must_use]
pub(crate) fn solve_small_system(
    a: &mut [f64],
    b: &mut [f64],
    n: usize,
    relative_pivot_tolerance: f64,
) -> bool {
    let a = &mut a[..n * n];
    let b = &mut b[..n];
    let largest = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if largest == 0.0 {
        return false;
    }
    for col in 0..n {
        let p = (col..n)
            .max_by(|&x, &y| a[x * n + col].abs().total_cmp(&a[y * n + col].abs()))
            .unwrap_or(col);
        if a[p * n + col].abs() <= relative_pivot_tolerance * largest {
            return false;
        }
        if p != col {
            for j in 0..n {
                a.swap(p * n + j, col * n + j);
            }
            b.swap(p, col);
        }
        for i in col + 1..n {
            let f = a[i * n + col] / a[col * n + col];
            for j in col..n {
                a[i * n + j] -= f * a[col * n + j];
            }
            b[i] -= f * b[col];
        }
    }
    for col in (0..n).rev() {
        let mut x = b[col];
        for j in col + 1..n {
            x -= a[col * n + j] * b[j];
        }
        b[col] = x / a[col * n + col];
    }
    true
}

/// Invert the leading `k x k` block of `a` in place by Gauss-Jordan
/// elimination with partial pivoting on `[A | I]` in `scratch` (at least
/// `k x 2k`). `false` if a pivot is at most `relative_pivot_tolerance`
/// times the largest entry of the block (numerically singular; `a` is then
/// unchanged); an all-zero block is singular unless `k = 0`.
///
/// # Panics
/// If `a` is smaller than `k x k` or `scratch` than `k x 2k`.
#[must_use]
pub(crate) fn invert_small(
    a: &mut Mat<f64>,
    k: usize,
    scratch: &mut Mat<f64>,
    relative_pivot_tolerance: f64,
) -> bool {
    let largest = (0..k)
        .flat_map(|i| (0..k).map(move |j| (i, j)))
        .fold(0.0f64, |m, (i, j)| m.max(a[(i, j)].abs()));
    if largest == 0.0 {
        return k == 0;
    }
    for i in 0..k {
        for j in 0..k {
            scratch[(i, j)] = a[(i, j)];
            scratch[(i, k + j)] = if i == j { 1.0 } else { 0.0 };
        }
    }
    for col in 0..k {
        let p = (col..k)
            .max_by(|&x, &y| scratch[(x, col)].abs().total_cmp(&scratch[(y, col)].abs()))
            .unwrap_or(col);
        if scratch[(p, col)].abs() <= relative_pivot_tolerance * largest {
            return false;
        }
        if p != col {
            for j in 0..2 * k {
                let t = scratch[(p, j)];
                scratch[(p, j)] = scratch[(col, j)];
                scratch[(col, j)] = t;
            }
        }
        let d = scratch[(col, col)];
        for j in 0..2 * k {
            scratch[(col, j)] /= d;
        }
        for i in 0..k {
            if i != col {
                let f = scratch[(i, col)];
                if f != 0.0 {
                    for j in 0..2 * k {
                        scratch[(i, j)] -= f * scratch[(col, j)];
                    }
                }
            }
        }
    }
    for i in 0..k {
        for j in 0..k {
            a[(i, j)] = scratch[(i, k + j)];
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::{invert_small, solve_small_system};
    use faer::Mat;

    /// `|A x - b|_inf / (|A| |x| + |b|)_inf` for a row-major `A`.
    fn relative_residual(a: &[f64], x: &[f64], b: &[f64]) -> f64 {
        let n = b.len();
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        for i in 0..n {
            let (mut r, mut s) = (-b[i], b[i].abs());
            for j in 0..n {
                r += a[i * n + j] * x[j];
                s += (a[i * n + j] * x[j]).abs();
            }
            worst = worst.max(r.abs());
            scale = scale.max(s);
        }
        worst / scale
    }

    #[test]
    fn solves_a_system_that_needs_a_row_exchange() {
        // A zero first pivot: without the exchange the elimination divides
        // by zero.
        let a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 4.0, 0.0, 3.0];
        let x = [1.0, -2.0, 3.0];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum())
            .collect();
        let rhs = b.clone();
        let mut lu = a;
        assert!(solve_small_system(&mut lu, &mut b, 3, 1e-12));
        for (got, want) in b.iter().zip(&x) {
            assert!(
                (got - want).abs() <= 4.0 * f64::EPSILON * 3.0,
                "{got} vs {want}"
            );
        }
        assert!(relative_residual(&a, &b, &rhs) <= 2.0 * f64::EPSILON);
    }

    #[test]
    fn the_singularity_test_is_relative_to_the_largest_entry() {
        // The same nearly singular matrix at two scales: the decision does
        // not depend on the units.
        for scale in [1e-30, 1.0, 1e30] {
            let mut a = [1.0 * scale, 1.0 * scale, 1.0 * scale, (1.0 + 1e-14) * scale];
            let mut b = [scale, scale];
            assert!(!solve_small_system(&mut a, &mut b, 2, 1e-12), "{scale:e}");
            let mut a = [1.0 * scale, 1.0 * scale, 1.0 * scale, (1.0 + 1e-6) * scale];
            let mut b = [2.0 * scale, (2.0 + 1e-6) * scale];
            assert!(solve_small_system(&mut a, &mut b, 2, 1e-12), "{scale:e}");
            assert!(
                (b[0] - 1.0).abs() < 1e-8 && (b[1] - 1.0).abs() < 1e-8,
                "{b:?}"
            );
        }
    }

    #[test]
    fn a_zero_matrix_or_an_exactly_singular_one_is_refused() {
        let mut a = [0.0; 4];
        assert!(!solve_small_system(&mut a, &mut [1.0, 1.0], 2, 1e-12));
        let mut a = [1.0, 2.0, 2.0, 4.0];
        assert!(!solve_small_system(&mut a, &mut [1.0, 2.0], 2, 1e-12));
    }

    #[test]
    fn pivoting_keeps_a_badly_scaled_system_accurate() {
        // Without partial pivoting the multiplier 1e20 destroys the second
        // row; with it the solution is exact to round-off.
        let a = [1e-20, 1.0, 1.0, 1.0];
        let x = [1.0, 1.0];
        let rhs = [1.0 + 1e-20, 2.0];
        let (mut lu, mut b) = (a, rhs);
        assert!(solve_small_system(&mut lu, &mut b, 2, 1e-30));
        for (got, want) in b.iter().zip(&x) {
            assert!((got - want).abs() <= 2.0 * f64::EPSILON, "{got} vs {want}");
        }
    }

    #[test]
    fn only_the_leading_n_by_n_block_is_used() {
        // The normal equations of a body with fewer free modes than the
        // storage holds: the trailing entries are ignored.
        let mut a = [2.0, 0.0, 7.0, 7.0];
        let mut b = [4.0, 9.0];
        assert!(solve_small_system(&mut a, &mut b, 1, 1e-12));
        assert_eq!(b, [2.0, 9.0]);
    }

    #[test]
    fn inverts_a_matrix_that_needs_a_row_exchange() {
        let entries = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [4.0, 0.0, 3.0]];
        let original = Mat::from_fn(3, 3, |i, j| entries[i][j]);
        let mut a = original.clone();
        let mut scratch = Mat::zeros(3, 6);
        assert!(invert_small(&mut a, 3, &mut scratch, 1e-12));
        let product = &original * &a;
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((product[(i, j)] - want).abs() <= 8.0 * f64::EPSILON);
            }
        }
    }

    #[test]
    fn a_singular_block_is_refused_and_left_unchanged() {
        let mut a = Mat::from_fn(2, 2, |i, j| [[1.0, 2.0], [2.0, 4.0 + 1e-15]][i][j]);
        let before = a.clone();
        let mut scratch = Mat::zeros(2, 4);
        assert!(!invert_small(&mut a, 2, &mut scratch, 1e-12));
        assert_eq!(a, before);
        let mut empty = Mat::<f64>::zeros(2, 2);
        assert!(!invert_small(&mut empty, 2, &mut scratch, 1e-12));
        assert!(invert_small(&mut empty, 0, &mut scratch, 1e-12));
    }
}
