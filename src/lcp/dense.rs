//! A small dense LU factorization with partial pivoting that keeps its
//! storage between uses (faer's in-place kernels on a reusable buffer).

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, inverse, solve};
use faer::{Conj, MatMut, MatRef, Par};

/// An `m x m` LU factorization `P A = L U` stored in a grow-only buffer.
#[derive(Default)]
pub(crate) struct DenseLu {
    lu: Vec<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: Option<MemBuffer>,
    mem_dim: usize,
    m: usize,
}

impl DenseLu {
    /// Make sure that factorizations of size up to `cap` need no allocation.
    pub(crate) fn reserve(&mut self, cap: usize) {
        if self.lu.len() < cap * cap {
            self.lu.resize(cap * cap, 0.0);
        }
        if self.perm.len() < cap {
            self.perm.resize(cap, 0);
            self.perm_inv.resize(cap, 0);
        }
        if self.mem.is_none() || self.mem_dim < cap {
            let req = StackReq::any_of(&[
                factor::lu_in_place_scratch::<usize, f64>(cap, cap, Par::Seq, Default::default()),
                solve::solve_in_place_scratch::<usize, f64>(cap, 1, Par::Seq),
                inverse::inverse_scratch::<usize, f64>(cap, Par::Seq),
            ]);
            self.mem = Some(MemBuffer::new(req));
            self.mem_dim = cap;
        }
    }

    /// Factorize the `m x m` matrix whose entry `(i, j)` is `entry(i, j)`.
    /// Returns `false` if the matrix is numerically singular (a pivot that
    /// is not finite or below `m * eps` times the largest entry).
    pub(crate) fn factor(&mut self, m: usize, mut entry: impl FnMut(usize, usize) -> f64) -> bool {
        self.reserve(m);
        self.m = m;
        if m == 0 {
            return true;
        }
        let mut amax: f64 = 0.0;
        for j in 0..m {
            for i in 0..m {
                let v = entry(i, j);
                amax = amax.max(v.abs());
                self.lu[i + j * m] = v;
            }
        }
        if !amax.is_finite() || amax == 0.0 {
            return false;
        }
        let mem = self.mem.as_mut().expect("reserved");
        let stack = MemStack::new(mem);
        let a = MatMut::from_column_major_slice_mut(&mut self.lu[..m * m], m, m);
        factor::lu_in_place(
            a,
            &mut self.perm[..m],
            &mut self.perm_inv[..m],
            Par::Seq,
            stack,
            Default::default(),
        );
        let floor = m as f64 * f64::EPSILON * amax;
        (0..m).all(|k| {
            let u = self.lu[k + k * m];
            u.is_finite() && u.abs() > floor
        })
    }

    /// Solve `A x = b` in place (`rhs` has length `m`).
    pub(crate) fn solve(&mut self, rhs: &mut [f64]) {
        let m = self.m;
        if m == 0 {
            return;
        }
        let mem = self.mem.as_mut().expect("reserved");
        let stack = MemStack::new(mem);
        let lu = MatRef::from_column_major_slice(&self.lu[..m * m], m, m);
        // SAFETY-free construction: the permutation arrays were produced by
        // the factorization and are valid inverses of each other.
        let perm = faer::perm::PermRef::new_checked(&self.perm[..m], &self.perm_inv[..m], m);
        let b = MatMut::from_column_major_slice_mut(&mut rhs[..m], m, 1);
        solve::solve_in_place_with_conj(lu, lu, perm, Conj::No, b, Par::Seq, stack);
    }

    /// Write `A^-1` into the leading `m x m` block of `out` (column-major,
    /// leading dimension `ld`).
    pub(crate) fn inverse_into(&mut self, out: &mut [f64], ld: usize) {
        let m = self.m;
        if m == 0 {
            return;
        }
        let mem = self.mem.as_mut().expect("reserved");
        let stack = MemStack::new(mem);
        let lu = MatRef::from_column_major_slice(&self.lu[..m * m], m, m);
        let perm = faer::perm::PermRef::new_checked(&self.perm[..m], &self.perm_inv[..m], m);
        let len = (m - 1) * ld + m;
        let o = MatMut::from_column_major_slice_with_stride_mut(&mut out[..len], m, m, ld);
        inverse::inverse(o, lu, lu, perm, Par::Seq, stack);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_inverts() {
        let a = [[4.0, 1.0, 2.0], [1.0, 0.0, 3.0], [2.0, 5.0, 1.0]];
        let mut lu = DenseLu::default();
        assert!(lu.factor(3, |i, j| a[i][j]));
        let mut b = [1.0, 2.0, 3.0];
        lu.solve(&mut b);
        for (i, row) in a.iter().enumerate() {
            let r: f64 = row.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!((r - [1.0, 2.0, 3.0][i]).abs() < 1e-13);
        }
        let mut inv = vec![0.0; 4 * 3];
        lu.inverse_into(&mut inv, 4);
        for i in 0..3 {
            for j in 0..3 {
                let p: f64 = (0..3).map(|k| a[i][k] * inv[k + j * 4]).sum();
                assert!((p - f64::from(u8::from(i == j))).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn detects_singular() {
        let mut lu = DenseLu::default();
        assert!(!lu.factor(2, |i, _| if i == 0 { 1.0 } else { 2.0 }));
        assert!(!lu.factor(2, |_, _| 0.0));
        assert!(lu.factor(0, |_, _| 0.0));
    }
}
