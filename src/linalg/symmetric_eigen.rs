//! The eigenvalues and eigenvectors of a symmetric 3 x 3 matrix by cyclic
//! Jacobi rotations: exact to round-off for the small Gram matrices it is
//! used on (the rigid-body modes a body's supports hold), with no
//! iteration count to tune.

/// The largest number of Jacobi sweeps; a symmetric 3 x 3 matrix converges
/// quadratically, to round-off in a handful of sweeps.
const MAX_SWEEPS: usize = 50;

/// Eigenvalues and eigenvectors of the symmetric matrix `a` by Jacobi
/// rotations: `(values, vectors)` with eigenvector `k` in column `k`
/// (`vectors[i][k]`), orthonormal, in no particular order. Only the
/// symmetric part is meaningful (`a[i][j] = a[j][i]` is assumed).
pub(crate) fn symmetric_eigen_3x3(mut a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..MAX_SWEEPS {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        if off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    ([a[0][0], a[1][1], a[2][2]], v)
}

#[cfg(test)]
mod tests {
    use super::symmetric_eigen_3x3;

    #[test]
    fn finds_the_null_space_of_a_rank_two_matrix() {
        // Rank 2: rows (1, 0, 0) and (0, 1, 1).
        let a = [[1.0, 0.0, 0.0], [0.0, 1.0, 1.0], [0.0, 1.0, 1.0]];
        let (values, vectors) = symmetric_eigen_3x3(a);
        let k = (0..3).find(|&k| values[k].abs() < 1e-12).unwrap();
        let v = [vectors[0][k], vectors[1][k], vectors[2][k]];
        assert!(v[0].abs() < 1e-12);
        assert!((v[1] + v[2]).abs() < 1e-12);
    }

    #[test]
    fn the_decomposition_reproduces_a_full_matrix() {
        // A V = V diag(values), V orthonormal, for a matrix with three
        // distinct eigenvalues and no zero entry.
        let a = [[4.0, 1.0, -2.0], [1.0, 3.0, 0.5], [-2.0, 0.5, 5.0]];
        let (values, v) = symmetric_eigen_3x3(a);
        for k in 0..3 {
            for i in 0..3 {
                let av: f64 = (0..3).map(|j| a[i][j] * v[j][k]).sum();
                assert!((av - values[k] * v[i][k]).abs() < 1e-13, "{k} {i}");
            }
            for l in 0..3 {
                let d: f64 = (0..3).map(|i| v[i][k] * v[i][l]).sum();
                let want = if k == l { 1.0 } else { 0.0 };
                assert!((d - want).abs() < 1e-14);
            }
        }
        let trace: f64 = values.iter().sum();
        assert!((trace - 12.0).abs() < 1e-13);
    }

    #[test]
    fn a_diagonal_matrix_is_its_own_decomposition() {
        let (values, v) = symmetric_eigen_3x3([[2.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -1.0]]);
        assert_eq!(values, [2.0, 0.0, -1.0]);
        assert_eq!(v, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    }
}
