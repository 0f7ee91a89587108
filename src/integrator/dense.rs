//! A dense LU factorization in preallocated storage, for the impulse
//! system of eqs. 65-67 and its low-rank corrections (`impulse.rs`).

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{Mat, MatMut, Par};

/// `P A = L U` of an `n x n` matrix, `n` up to the capacity given at
/// construction, with storage and workspace allocated once.
pub(crate) struct DenseLu {
    lu: Mat<f64>,
    forward: Vec<usize>,
    inverse: Vec<usize>,
    scratch: MemBuffer,
    n: usize,
}

impl std::fmt::Debug for DenseLu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DenseLu")
            .field("capacity", &self.lu.nrows())
            .field("n", &self.n)
            .finish()
    }
}

impl DenseLu {
    /// Storage for systems of size up to `capacity`.
    pub(crate) fn with_capacity(capacity: usize) -> DenseLu {
        let req = StackReq::any_of(&[
            factor::lu_in_place_scratch::<usize, f64>(
                capacity,
                capacity,
                Par::Seq,
                Default::default(),
            ),
            solve::solve_in_place_scratch::<usize, f64>(capacity, 1, Par::Seq),
        ]);
        DenseLu {
            lu: Mat::zeros(capacity, capacity),
            forward: vec![0; capacity],
            inverse: vec![0; capacity],
            scratch: MemBuffer::new(req),
            n: 0,
        }
    }

    /// The `n x n` block to fill before [`DenseLu::factor`] (zeroed).
    pub(crate) fn matrix_mut(&mut self, n: usize) -> MatMut<'_, f64> {
        self.n = n;
        let mut block = self.lu.as_mut().submatrix_mut(0, 0, n, n);
        block.fill(0.0);
        block
    }

    /// Factor the block filled through [`DenseLu::matrix_mut`]. Returns
    /// `Err(k)` if the matrix is singular to working precision: a pivot of
    /// `U` below `n eps` times the largest entry of the matrix.
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let n = self.n;
        let block = self.lu.as_mut().submatrix_mut(0, 0, n, n);
        let mut scale: f64 = 0.0;
        for j in 0..n {
            for i in 0..n {
                scale = scale.max(block[(i, j)].abs());
            }
        }
        if !scale.is_finite() {
            return Err(0);
        }
        factor::lu_in_place(
            block,
            &mut self.forward[..n],
            &mut self.inverse[..n],
            Par::Seq,
            MemStack::new(&mut self.scratch),
            Default::default(),
        );
        let threshold = n as f64 * f64::EPSILON * scale;
        for k in 0..n {
            let pivot = self.lu[(k, k)].abs();
            // Also catches a NaN pivot.
            if pivot.is_nan() || pivot <= threshold {
                return Err(k);
            }
        }
        Ok(())
    }

    /// Solve `A x = b` in place with the current factor (`rhs` has length `n`).
    pub(crate) fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let n = self.n;
        debug_assert_eq!(rhs.len(), n);
        if n == 0 {
            return;
        }
        let lu = self.lu.as_ref().submatrix(0, 0, n, n);
        let perm = PermRef::new_checked(&self.forward[..n], &self.inverse[..n], n);
        solve::solve_in_place(
            lu,
            lu,
            perm,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            MemStack::new(&mut self.scratch),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solve(a: &[&[f64]], b: &[f64]) -> Result<Vec<f64>, usize> {
        let n = b.len();
        let mut lu = DenseLu::with_capacity(n + 3);
        let mut m = lu.matrix_mut(n);
        for i in 0..n {
            for j in 0..n {
                m[(i, j)] = a[i][j];
            }
        }
        lu.factor()?;
        let mut x = b.to_vec();
        lu.solve_in_place(&mut x);
        Ok(x)
    }

    #[test]
    fn solves_with_pivoting() {
        // [[0, 2], [3, 1]] x = [4, 5] -> x = [1, 2]
        let x = solve(&[&[0.0, 2.0], &[3.0, 1.0]], &[4.0, 5.0]).unwrap();
        assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 2.0).abs() < 1e-15);
    }

    #[test]
    fn scale_free_and_singular_detection() {
        for s in [1e-12, 1.0, 1e12] {
            let x = solve(
                &[&[2.0 * s, 1.0 * s], &[1.0 * s, 3.0 * s]],
                &[3.0 * s, 4.0 * s],
            )
            .unwrap();
            assert!((x[0] - 1.0).abs() < 1e-14 && (x[1] - 1.0).abs() < 1e-14);
        }
        assert!(solve(&[&[1.0, 2.0], &[2.0, 4.0]], &[1.0, 1.0]).is_err());
        assert!(solve(&[&[f64::NAN, 0.0], &[0.0, 1.0]], &[1.0, 1.0]).is_err());
        assert_eq!(solve(&[], &[]).unwrap(), Vec::<f64>::new());
    }

    #[test]
    fn refactors_smaller_systems_in_the_same_storage() {
        let mut lu = DenseLu::with_capacity(4);
        for n in [4, 2, 3, 1] {
            let mut m = lu.matrix_mut(n);
            for i in 0..n {
                m[(i, i)] = (i + 2) as f64;
                if i + 1 < n {
                    m[(i, i + 1)] = 1.0;
                }
            }
            lu.factor().unwrap();
            let mut x: Vec<f64> = (0..n)
                .map(|i| (i + 2) as f64 + if i + 1 < n { 1.0 } else { 0.0 })
                .collect();
            lu.solve_in_place(&mut x);
            assert!(x.iter().all(|v| (v - 1.0).abs() < 1e-14), "{n}: {x:?}");
        }
    }
}
