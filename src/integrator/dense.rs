//! A small dense linear solve in preallocated storage, for the impulse
//! system of eqs. 65-67 (a few unknowns per pair in contact).

/// Gaussian elimination with partial pivoting, in place and without
/// allocation. `matrix` is `n x n` column-major (`matrix[i + n * j]`),
/// `rhs` has length `n` and receives the solution.
///
/// Returns `Err(column)` if the matrix is singular to working precision:
/// a pivot below `n * eps` times the largest entry of the matrix.
pub(crate) fn solve_in_place(matrix: &mut [f64], rhs: &mut [f64]) -> Result<(), usize> {
    let n = rhs.len();
    debug_assert_eq!(matrix.len(), n * n);
    let scale = matrix.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    let threshold = (n as f64) * f64::EPSILON * scale;
    if !(scale.is_finite()) {
        return Err(0);
    }
    for k in 0..n {
        // Pivot: the largest entry of column k at or below the diagonal.
        let (p, pivot) =
            (k..n)
                .map(|i| (i, matrix[i + n * k].abs()))
                .fold(
                    (k, -1.0),
                    |best, cur| if cur.1 > best.1 { cur } else { best },
                );
        // Also catches a NaN pivot.
        if pivot.is_nan() || pivot <= threshold {
            return Err(k);
        }
        if p != k {
            for j in 0..n {
                matrix.swap(k + n * j, p + n * j);
            }
            rhs.swap(k, p);
        }
        let diagonal = matrix[k + n * k];
        for i in k + 1..n {
            let factor = matrix[i + n * k] / diagonal;
            if factor != 0.0 {
                for j in k + 1..n {
                    matrix[i + n * j] -= factor * matrix[k + n * j];
                }
                rhs[i] -= factor * rhs[k];
            }
        }
    }
    for k in (0..n).rev() {
        let mut sum = rhs[k];
        for j in k + 1..n {
            sum -= matrix[k + n * j] * rhs[j];
        }
        rhs[k] = sum / matrix[k + n * k];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_with_pivoting() {
        // [[0, 2], [3, 1]] x = [4, 5] -> x = [1, 2]
        let mut a = vec![0.0, 3.0, 2.0, 1.0];
        let mut b = vec![4.0, 5.0];
        solve_in_place(&mut a, &mut b).unwrap();
        assert!((b[0] - 1.0).abs() < 1e-15 && (b[1] - 2.0).abs() < 1e-15);
    }

    #[test]
    fn scale_free_and_singular_detection() {
        for s in [1e-12, 1.0, 1e12] {
            let mut a = vec![2.0 * s, 1.0 * s, 1.0 * s, 3.0 * s];
            let mut b = vec![3.0 * s, 4.0 * s];
            solve_in_place(&mut a, &mut b).unwrap();
            assert!((b[0] - 1.0).abs() < 1e-14 && (b[1] - 1.0).abs() < 1e-14);
        }
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        let mut b = vec![1.0, 1.0];
        assert!(solve_in_place(&mut a, &mut b).is_err());
        let mut empty: Vec<f64> = vec![];
        assert!(solve_in_place(&mut empty, &mut []).is_ok());
    }
}
