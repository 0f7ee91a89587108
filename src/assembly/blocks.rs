//! The stiffness matrix in 2 x 2 node blocks, for a faster product.
//!
//! A compressed-column product reads, per stored entry, a row index, a
//! value and one entry of `x`: three loads for one multiply-add, which
//! bounds its speed. When every node has both of its degrees of freedom
//! free (numbered `2 k`, `2 k + 1`: no support, the common case in contact
//! problems) the pattern consists of 2 x 2 blocks, one per pair of nodes
//! that share an element. Stored by blocks, four multiply-adds need one
//! block index, one load of four values and one of two entries of `x`:
//! about half the time per product on Example 1's mesh (measured in
//! `docs/performance.md`). The integrator does one product with `K` per
//! step, so this is worth its memory (one more copy of `K`'s values).

use faer::sparse::SymbolicSparseColMat;

/// `K` by 2 x 2 blocks: block column `J` holds the blocks of rows
/// `rows[p]` for `p` in `col_ptr[J]..col_ptr[J + 1]`, block `p` being
/// `[K(2I, 2J), K(2I+1, 2J), K(2I, 2J+1), K(2I+1, 2J+1)]` with `I = rows[p]`.
#[derive(Clone, Debug)]
pub(crate) struct PairedBlocks {
    col_ptr: Vec<usize>,
    rows: Vec<u32>,
    blocks: Vec<[f64; 4]>,
}

impl PairedBlocks {
    /// The block structure of `pattern`, if it has one: an even order,
    /// columns `2J` and `2J + 1` with the same rows, in pairs `2I, 2I + 1`.
    pub(crate) fn detect(pattern: &SymbolicSparseColMat<usize>) -> Option<PairedBlocks> {
        let n = pattern.ncols();
        if n % 2 != 0 || n / 2 > u32::MAX as usize {
            return None;
        }
        let mut col_ptr = Vec::with_capacity(n / 2 + 1);
        col_ptr.push(0);
        let mut rows = Vec::with_capacity(pattern.compute_nnz() / 4);
        for jb in 0..n / 2 {
            let left = pattern.row_idx_of_col_raw(2 * jb);
            let right = pattern.row_idx_of_col_raw(2 * jb + 1);
            if left != right || left.len() % 2 != 0 {
                return None;
            }
            for pair in left.chunks_exact(2) {
                if pair[0] % 2 != 0 || pair[1] != pair[0] + 1 {
                    return None;
                }
                rows.push((pair[0] / 2) as u32);
            }
            col_ptr.push(rows.len());
        }
        Some(PairedBlocks {
            col_ptr,
            blocks: vec![[0.0; 4]; rows.len()],
            rows,
        })
    }

    /// Copy the values of the compressed-column matrix `values` on
    /// `pattern` (the one given to [`detect`](Self::detect)) into the blocks.
    pub(crate) fn refill(&mut self, pattern: &SymbolicSparseColMat<usize>, values: &[f64]) {
        let col_ptr = pattern.col_ptr();
        for jb in 0..self.col_ptr.len() - 1 {
            let (left, right) = (col_ptr[2 * jb], col_ptr[2 * jb + 1]);
            for (k, p) in (self.col_ptr[jb]..self.col_ptr[jb + 1]).enumerate() {
                self.blocks[p] = [
                    values[left + 2 * k],
                    values[left + 2 * k + 1],
                    values[right + 2 * k],
                    values[right + 2 * k + 1],
                ];
            }
        }
    }

    /// `y = K x`.
    pub(crate) fn times(&self, x: &[f64], y: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if let Some(simd) = crate::kernels::fused() {
            return simd.vectorize(
                #[inline(always)]
                move || times_impl(self, x, y, f64::mul_add),
            );
        }
        times_impl(self, x, y, |a, b, c| a * b + c);
    }
}

#[inline(always)]
fn times_impl(
    matrix: &PairedBlocks,
    x: &[f64],
    y: &mut [f64],
    fma: impl Fn(f64, f64, f64) -> f64 + Copy,
) {
    for (jb, out) in y.chunks_exact_mut(2).enumerate() {
        let range = matrix.col_ptr[jb]..matrix.col_ptr[jb + 1];
        // Two blocks at a time into two sets of sums, so that consecutive
        // multiply-adds do not wait on each other.
        let mut acc = [0.0f64; 8];
        let rows = &matrix.rows[range.clone()];
        let blocks = &matrix.blocks[range];
        let (rc, bc) = (rows.chunks_exact(2), blocks.chunks_exact(2));
        let (rr, br) = (rc.remainder(), bc.remainder());
        for (r, b) in rc.zip(bc) {
            for h in 0..2 {
                let i = 2 * r[h] as usize;
                let (x0, x1) = (x[i], x[i + 1]);
                let v = &b[h];
                acc[4 * h] = fma(v[0], x0, acc[4 * h]);
                acc[4 * h + 1] = fma(v[1], x1, acc[4 * h + 1]);
                acc[4 * h + 2] = fma(v[2], x0, acc[4 * h + 2]);
                acc[4 * h + 3] = fma(v[3], x1, acc[4 * h + 3]);
            }
        }
        for (r, v) in rr.iter().zip(br) {
            let i = 2 * *r as usize;
            let (x0, x1) = (x[i], x[i + 1]);
            acc[0] = fma(v[0], x0, acc[0]);
            acc[1] = fma(v[1], x1, acc[1]);
            acc[2] = fma(v[2], x0, acc[2]);
            acc[3] = fma(v[3], x1, acc[3]);
        }
        out[0] = (acc[0] + acc[4]) + (acc[1] + acc[5]);
        out[1] = (acc[2] + acc[6]) + (acc[3] + acc[7]);
    }
}
