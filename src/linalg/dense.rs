//! A small dense LU factorization with partial pivoting that keeps its
//! storage between uses (faer's in-place kernels on a reusable buffer):
//! the basis blocks of Lemke's method and the impulse system of
//! eqs. 65-67 with its low-rank corrections.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, inverse, solve};
use faer::perm::PermRef;
use faer::{Conj, MatMut, MatRef, Par};

/// `P A = L U` of an `m x m` matrix, stored column-major and compact in a
/// grow-only buffer: factorizations up to the largest size reserved need
/// no allocation.
#[derive(Default)]
pub(crate) struct DenseLu {
    lu: Vec<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    scratch: Option<MemBuffer>,
    scratch_dim: usize,
    m: usize,
}

/// A copy with the same factor (and scratch of the same size, so that the
/// copy solves and factors without allocating as the original does).
impl Clone for DenseLu {
    fn clone(&self) -> Self {
        let mut copy = DenseLu {
            lu: self.lu.clone(),
            perm: self.perm.clone(),
            perm_inv: self.perm_inv.clone(),
            scratch: None,
            scratch_dim: 0,
            m: self.m,
        };
        if self.scratch.is_some() {
            copy.reserve(self.scratch_dim);
        }
        copy
    }

    fn clone_from(&mut self, source: &Self) {
        self.lu.clone_from(&source.lu);
        self.perm.clone_from(&source.perm);
        self.perm_inv.clone_from(&source.perm_inv);
        self.m = source.m;
        if source.scratch.is_some() {
            self.reserve(source.scratch_dim);
        }
    }
}

impl std::fmt::Debug for DenseLu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DenseLu")
            .field("capacity", &self.perm.len())
            .field("m", &self.m)
            .finish()
    }
}

impl DenseLu {
    /// Storage for systems of size up to `capacity`.
    pub(crate) fn with_capacity(capacity: usize) -> DenseLu {
        let mut lu = DenseLu::default();
        lu.reserve(capacity);
        lu
    }

    /// Make sure that factorizations of size up to `cap` need no allocation.
    pub(crate) fn reserve(&mut self, cap: usize) {
        if self.lu.len() < cap * cap {
            self.lu.resize(cap * cap, 0.0);
        }
        if self.perm.len() < cap {
            self.perm.resize(cap, 0);
            self.perm_inv.resize(cap, 0);
        }
        if self.scratch.is_none() || self.scratch_dim < cap {
            let req = StackReq::any_of(&[
                factor::lu_in_place_scratch::<usize, f64>(cap, cap, Par::Seq, Default::default()),
                solve::solve_in_place_scratch::<usize, f64>(cap, 1, Par::Seq),
                inverse::inverse_scratch::<usize, f64>(cap, Par::Seq),
            ]);
            self.scratch = Some(MemBuffer::new(req));
            self.scratch_dim = cap;
        }
    }

    /// The `m x m` matrix to fill before [`DenseLu::factor`], zeroed.
    pub(crate) fn matrix_mut(&mut self, m: usize) -> MatMut<'_, f64> {
        self.reserve(m);
        self.m = m;
        let block = &mut self.lu[..m * m];
        block.fill(0.0);
        MatMut::from_column_major_slice_mut(block, m, m)
    }

    /// Fill the `m x m` matrix with `entry(i, j)` and factor it, as
    /// [`DenseLu::factor`].
    pub(crate) fn factor_from(
        &mut self,
        m: usize,
        mut entry: impl FnMut(usize, usize) -> f64,
    ) -> Result<(), usize> {
        self.reserve(m);
        self.m = m;
        for j in 0..m {
            for (i, v) in self.lu[j * m..(j + 1) * m].iter_mut().enumerate() {
                *v = entry(i, j);
            }
        }
        self.factor()
    }

    /// Factor the matrix filled through [`DenseLu::matrix_mut`] or
    /// [`DenseLu::factor_from`]. Returns `Err(k)` if it is singular to
    /// working precision: a pivot `k` of `U` that is not finite or not above
    /// `m eps` times the largest entry of the matrix (relative, so the test
    /// does not depend on units).
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let m = self.m;
        if m == 0 {
            return Ok(());
        }
        let block = &mut self.lu[..m * m];
        // (`f64::max` skips a NaN entry; the pivot test below catches it.)
        let scale = block.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        if !scale.is_finite() || scale == 0.0 {
            return Err(0);
        }
        let scratch = self.scratch.as_mut().expect("reserved");
        factor::lu_in_place(
            MatMut::from_column_major_slice_mut(block, m, m),
            &mut self.perm[..m],
            &mut self.perm_inv[..m],
            Par::Seq,
            MemStack::new(scratch),
            Default::default(),
        );
        let threshold = m as f64 * f64::EPSILON * scale;
        match (0..m).find(|&k| {
            let pivot = self.lu[k + k * m].abs();
            !(pivot.is_finite() && pivot > threshold)
        }) {
            Some(k) => Err(k),
            None => Ok(()),
        }
    }

    /// Solve `A x = b` in place with the current factor (`rhs` has length `m`).
    pub(crate) fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let m = self.m;
        debug_assert_eq!(rhs.len(), m);
        if m == 0 {
            return;
        }
        let scratch = self.scratch.as_mut().expect("reserved");
        let lu = MatRef::from_column_major_slice(&self.lu[..m * m], m, m);
        // The permutation arrays were produced by the factorization and are
        // inverses of each other.
        let perm = PermRef::new_checked(&self.perm[..m], &self.perm_inv[..m], m);
        let b = MatMut::from_column_major_slice_mut(&mut rhs[..m], m, 1);
        solve::solve_in_place_with_conj(
            lu,
            lu,
            perm,
            Conj::No,
            b,
            Par::Seq,
            MemStack::new(scratch),
        );
    }

    /// Write `A^-1` into the leading `m x m` block of `out` (column-major,
    /// leading dimension `ld`).
    pub(crate) fn inverse_into(&mut self, out: &mut [f64], ld: usize) {
        let m = self.m;
        if m == 0 {
            return;
        }
        let scratch = self.scratch.as_mut().expect("reserved");
        let lu = MatRef::from_column_major_slice(&self.lu[..m * m], m, m);
        let perm = PermRef::new_checked(&self.perm[..m], &self.perm_inv[..m], m);
        let len = (m - 1) * ld + m;
        let o = MatMut::from_column_major_slice_with_stride_mut(&mut out[..len], m, m, ld);
        inverse::inverse(o, lu, lu, perm, Par::Seq, MemStack::new(scratch));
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
    fn solves_and_inverts() {
        let a = [[4.0, 1.0, 2.0], [1.0, 0.0, 3.0], [2.0, 5.0, 1.0]];
        let mut lu = DenseLu::default();
        assert!(lu.factor_from(3, |i, j| a[i][j]).is_ok());
        let mut b = [1.0, 2.0, 3.0];
        lu.solve_in_place(&mut b);
        for (i, row) in a.iter().enumerate() {
            let r: f64 = row.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!((r - [1.0, 2.0, 3.0][i]).abs() < 1e-13);
        }
        let mut inv = vec![0.0; 4 * 3];
        lu.inverse_into(&mut inv, 4);
        for (i, row) in a.iter().enumerate() {
            for j in 0..3 {
                let p: f64 = (0..3).map(|k| row[k] * inv[k + j * 4]).sum();
                assert!((p - f64::from(u8::from(i == j))).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn solves_with_pivoting() {
        // [[0, 2], [3, 1]] x = [4, 5] -> x = [1, 2]
        let x = solve(&[&[0.0, 2.0], &[3.0, 1.0]], &[4.0, 5.0]).unwrap();
        assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 2.0).abs() < 1e-15);
    }

    #[test]
    fn detects_singular() {
        let mut lu = DenseLu::default();
        assert!(lu
            .factor_from(2, |i, _| if i == 0 { 1.0 } else { 2.0 })
            .is_err());
        assert!(lu.factor_from(2, |_, _| 0.0).is_err());
        assert!(lu.factor_from(0, |_, _| 0.0).is_ok());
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
