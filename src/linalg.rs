//! Sparse Cholesky factorization with the contact unknowns ordered last,
//! the symbolic analysis kept and the solve workspace preallocated.
//!
//! The integrator factors `M* = (2 / dt^2) M + 2 beta K` once (and the mass
//! matrix `M` once) and then solves with it at every step. faer's
//! high-level `solve_in_place` allocates its scratch space on every call;
//! this wrapper keeps its buffer, so a step does not allocate. The
//! fill-reducing ordering is faer's AMD on the unknowns that no contact pair
//! touches, followed by the contact unknowns; everything runs sequentially
//! (`Par::Seq`), which measures faster than faer's rayon backend on two
//! cores (see `docs/performance.md`).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::SparseColMatRef;
use faer::{Conj, MatMut, Par, Side};

/// Why a factorization failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FactorizationError {
    /// The matrix is not symmetric positive definite (a pivot was not
    /// positive): typically a body that is not a valid elastic body, or a
    /// mass matrix that is singular.
    #[error("the {matrix} matrix is not positive definite")]
    NotPositiveDefinite {
        /// Which matrix (for the message).
        matrix: &'static str,
    },
    /// faer reported an out-of-memory or index-overflow condition.
    #[error("factorization of the {matrix} matrix failed: {reason}")]
    Failed {
        /// Which matrix.
        matrix: &'static str,
        /// faer's description.
        reason: String,
    },
}

/// A sparse Cholesky factor with a chosen set of "contact" unknowns
/// ordered last, so that the solve can be split around them.
///
/// With the ordering `P` (the other unknowns by AMD, then the contact
/// unknowns `c` in the order given), `P A P^T = L L^T` with
///
/// ```text
/// L = | L11   0  |        (A^-1)_cc = L22^-T L22^-1
///     | L21  L22 |
/// ```
///
/// so the contact block of the inverse comes from the dense `m x m`
/// trailing factor alone, and a solve `A x = b + E_c f` with a right-hand
/// side correction `f` on the contact unknowns splits into a forward
/// substitution `y = L^-1 P b`, whose trailing part gives
/// `x_c = L22^-T y_c` before `f` is known, the update `y_c += L22^-1 f`,
/// and one backward substitution `x = P^T L^-T y`: the cost of one solve.
pub(crate) struct ContactOrderedCholesky {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    /// `forward[k]`: the original index at position `k`.
    forward: Vec<usize>,
    /// The dense lower-triangular `L22` (`m x m`).
    trailing: faer::Mat<f64>,
    /// The permuted work vector `y`.
    work: Vec<f64>,
    /// A small work vector of the contact size.
    small: Vec<f64>,
    scratch: MemBuffer,
    contact: usize,
    name: &'static str,
}

impl std::fmt::Debug for ContactOrderedCholesky {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ContactOrderedCholesky")
            .field("matrix", &self.name)
            .field("dim", &self.work.len())
            .field("contact", &self.contact)
            .field("factor_nnz", &self.symbolic.len_val())
            .finish()
    }
}

/// The ordering of [`ContactOrderedCholesky`]: AMD on the pattern of the
/// unknowns not in `contact`, then `contact`. Returns (forward, inverse).
fn contact_last_ordering(
    pattern: faer::sparse::SymbolicSparseColMatRef<'_, usize>,
    contact: &[usize],
) -> Result<(Vec<usize>, Vec<usize>), String> {
    let n = pattern.nrows();
    let mut is_contact = vec![false; n];
    for &c in contact {
        is_contact[c] = true;
    }
    let interior: Vec<usize> = (0..n).filter(|&i| !is_contact[i]).collect();
    let mut interior_index = vec![usize::MAX; n];
    for (k, &i) in interior.iter().enumerate() {
        interior_index[i] = k;
    }
    // The pattern restricted to the interior unknowns.
    let mut col_ptr = Vec::with_capacity(interior.len() + 1);
    let mut row_idx = Vec::with_capacity(pattern.compute_nnz());
    col_ptr.push(0);
    for &j in &interior {
        for &i in pattern.row_idx_of_col_raw(j) {
            if interior_index[i] != usize::MAX {
                row_idx.push(interior_index[i]);
            }
        }
        row_idx[*col_ptr.last().unwrap()..].sort_unstable();
        col_ptr.push(row_idx.len());
    }
    let ni = interior.len();
    let sub = faer::sparse::SymbolicSparseColMatRef::new_checked(ni, ni, &col_ptr, None, &row_idx);
    let mut perm = vec![0usize; ni];
    let mut perm_inv = vec![0usize; ni];
    if ni > 0 {
        let mut mem = MemBuffer::try_new(faer::sparse::linalg::amd::order_scratch::<usize>(
            ni,
            row_idx.len(),
        ))
        .map_err(|_| "out of memory for the ordering".to_string())?;
        faer::sparse::linalg::amd::order(
            &mut perm,
            &mut perm_inv,
            sub,
            Default::default(),
            MemStack::new(&mut mem),
        )
        .map_err(|e| format!("{e:?}"))?;
    }
    let forward: Vec<usize> = perm
        .iter()
        .map(|&k| interior[k])
        .chain(contact.iter().copied())
        .collect();
    let mut inverse = vec![0usize; n];
    for (k, &i) in forward.iter().enumerate() {
        inverse[i] = k;
    }
    Ok((forward, inverse))
}

impl ContactOrderedCholesky {
    /// Analyse and factor `matrix` (symmetric, lower triangle read) with the
    /// unknowns `contact` (distinct, in range) ordered last, in that order.
    pub(crate) fn new(
        matrix: SparseColMatRef<'_, usize, f64>,
        contact: &[usize],
        name: &'static str,
    ) -> Result<ContactOrderedCholesky, FactorizationError> {
        let failed = |reason: String| FactorizationError::Failed {
            matrix: name,
            reason,
        };
        let n = matrix.nrows();
        let (forward, inverse) =
            contact_last_ordering(matrix.symbolic(), contact).map_err(failed)?;
        // faer chooses between its simplicial (small problems) and
        // supernodal (large ones) factorizations; both have separate
        // forward and backward substitutions.
        let symbolic = factorize_symbolic_cholesky(
            matrix.symbolic(),
            Side::Lower,
            SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(&forward, &inverse, n)),
            Default::default(),
        )
        .map_err(|e| failed(format!("{e:?}")))?;
        let scratch = MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq))
            .map_err(|_| failed("out of memory for the solve workspace".into()))?;
        let m = contact.len();
        let mut factor = ContactOrderedCholesky {
            values: vec![0.0; symbolic.len_val()],
            symbolic,
            forward,
            trailing: faer::Mat::zeros(m, m),
            work: vec![0.0; n],
            small: vec![0.0; m],
            scratch,
            contact: m,
            name,
        };
        factor.refactor(matrix)?;
        Ok(factor)
    }

    /// Numeric factorization (same pattern), and the trailing block.
    pub(crate) fn refactor(
        &mut self,
        matrix: SparseColMatRef<'_, usize, f64>,
    ) -> Result<(), FactorizationError> {
        let name = self.name;
        let mut scratch = MemBuffer::try_new(
            self.symbolic
                .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
        )
        .map_err(|_| FactorizationError::Failed {
            matrix: name,
            reason: "out of memory for the factorization workspace".into(),
        })?;
        self.symbolic
            .factorize_numeric_llt::<f64>(
                &mut self.values,
                matrix,
                Side::Lower,
                LltRegularization::default(),
                Par::Seq,
                MemStack::new(&mut scratch),
                Default::default(),
            )
            .map(|_| ())
            .map_err(|_| FactorizationError::NotPositiveDefinite { matrix: name })?;
        self.extract_trailing();
        Ok(())
    }

    /// Copy the trailing `m x m` block of `L` into a dense matrix.
    fn extract_trailing(&mut self) {
        use faer::sparse::linalg::cholesky::{supernodal::SupernodalLltRef, SymbolicCholeskyRaw};
        let n = self.work.len();
        let m = self.contact;
        let first = n - m;
        let mut trailing = faer::Mat::<f64>::zeros(m, m);
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(symbolic) => {
                let l = SparseColMatRef::new(symbolic.factor(), &self.values);
                for column in first..n {
                    for (&row, &value) in l
                        .row_idx_of_col_raw(column)
                        .iter()
                        .zip(l.val_of_col(column))
                    {
                        if row >= column {
                            trailing[(row - first, column - first)] = value;
                        }
                    }
                }
            }
            SymbolicCholeskyRaw::Supernodal(symbolic) => {
                let factor = SupernodalLltRef::new(symbolic, &self.values);
                for s in (0..symbolic.n_supernodes()).rev() {
                    let node = factor.supernode(s);
                    let start = node.start();
                    let block = node.val();
                    let width = block.ncols();
                    if start + width <= first {
                        break;
                    }
                    for k in 0..width {
                        let column = start + k;
                        if column < first {
                            continue;
                        }
                        for r in 0..block.nrows() {
                            let row = if r < width {
                                start + r
                            } else {
                                node.pattern()[r - width]
                            };
                            if row >= column {
                                trailing[(row - first, column - first)] = block[(r, k)];
                            }
                        }
                    }
                }
            }
        }
        self.trailing = trailing;
    }

    /// `(A^-1)_cc = L22^-T L22^-1` (allocates: set-up only).
    pub(crate) fn contact_block_of_inverse(&self) -> faer::Mat<f64> {
        let m = self.contact;
        let mut x = faer::Mat::<f64>::identity(m, m);
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(
            self.trailing.as_ref(),
            x.as_mut(),
            Par::Seq,
        );
        let mut block = faer::Mat::<f64>::zeros(m, m);
        faer::linalg::matmul::matmul(
            block.as_mut(),
            faer::Accum::Replace,
            x.transpose(),
            x.as_ref(),
            1.0,
            Par::Seq,
        );
        block
    }

    /// Whether faer chose its supernodal factorization (else simplicial).
    #[cfg(test)]
    fn is_supernodal(&self) -> bool {
        matches!(
            self.symbolic.raw(),
            faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Supernodal(_)
        )
    }

    /// Number of stored entries of `L`.
    pub(crate) fn factor_nnz(&self) -> usize {
        self.symbolic.len_val()
    }

    /// Forward substitution: `y = L^-1 P b`, kept inside.
    pub(crate) fn forward(&mut self, rhs: &[f64]) {
        use faer::sparse::linalg::cholesky::{supernodal::SupernodalLltRef, SymbolicCholeskyRaw};
        let n = self.work.len();
        for (k, &i) in self.forward.iter().enumerate() {
            self.work[k] = rhs[i];
        }
        let work = MatMut::from_column_major_slice_mut(&mut self.work, n, 1);
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(symbolic) => {
                let l = SparseColMatRef::new(symbolic.factor(), &self.values);
                faer::sparse::linalg::triangular_solve::solve_lower_triangular_in_place(
                    l,
                    Conj::No,
                    work,
                    Par::Seq,
                );
            }
            SymbolicCholeskyRaw::Supernodal(symbolic) => {
                SupernodalLltRef::new(symbolic, &self.values).l_solve_with_conj(
                    Conj::No,
                    work,
                    Par::Seq,
                    MemStack::new(&mut self.scratch),
                );
            }
        }
    }

    /// After [`forward`](Self::forward): the contact unknowns of the
    /// solution without correction, `x_c = L22^-T y_c`, into `out`.
    pub(crate) fn contact_solution(&self, out: &mut [f64]) {
        let m = self.contact;
        let first = self.work.len() - m;
        out.copy_from_slice(&self.work[first..]);
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(
            self.trailing.transpose(),
            MatMut::from_column_major_slice_mut(out, m, 1),
            Par::Seq,
        );
    }

    /// After [`forward`](Self::forward): add a right-hand-side correction
    /// `E_c f` (`f` on the contact unknowns): `y_c += L22^-1 f`.
    pub(crate) fn add_contact_rhs(&mut self, f: &[f64]) {
        let m = self.contact;
        let first = self.work.len() - m;
        self.small.copy_from_slice(f);
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(
            self.trailing.as_ref(),
            MatMut::from_column_major_slice_mut(&mut self.small, m, 1),
            Par::Seq,
        );
        for (y, s) in self.work[first..].iter_mut().zip(&self.small) {
            *y += s;
        }
    }

    /// Start from a right-hand side that is zero except for `E_c f` (no
    /// forward substitution needed: `y = (0, L22^-1 f)`).
    pub(crate) fn start_contact_only(&mut self, f: &[f64]) {
        let m = self.contact;
        let first = self.work.len() - m;
        self.work[..first].iter_mut().for_each(|y| *y = 0.0);
        self.work[first..].iter_mut().for_each(|y| *y = 0.0);
        self.add_contact_rhs(f);
    }

    /// Backward substitution: `out = P^T L^-T y`.
    pub(crate) fn backward(&mut self, out: &mut [f64]) {
        use faer::sparse::linalg::cholesky::{supernodal::SupernodalLltRef, SymbolicCholeskyRaw};
        let n = self.work.len();
        let work = MatMut::from_column_major_slice_mut(&mut self.work, n, 1);
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(symbolic) => {
                let l = SparseColMatRef::new(symbolic.factor(), &self.values);
                faer::sparse::linalg::triangular_solve::solve_lower_triangular_transpose_in_place(
                    l,
                    Conj::No,
                    work,
                    Par::Seq,
                );
            }
            SymbolicCholeskyRaw::Supernodal(symbolic) => {
                SupernodalLltRef::new(symbolic, &self.values).l_transpose_solve_with_conj(
                    Conj::No,
                    work,
                    Par::Seq,
                    MemStack::new(&mut self.scratch),
                );
            }
        }
        for (k, &i) in self.forward.iter().enumerate() {
            out[i] = self.work[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    /// The 1D Laplacian plus a diagonal shift, n x n.
    fn laplacian(n: usize) -> SparseColMat<usize, f64> {
        let mut t = vec![];
        for i in 0..n {
            t.push(Triplet::new(i, i, 2.5));
            if i + 1 < n {
                t.push(Triplet::new(i, i + 1, -1.0));
                t.push(Triplet::new(i + 1, i, -1.0));
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    /// A plain solve by faer's high-level API, the reference.
    struct Plain(faer::sparse::linalg::solvers::Llt<usize, f64>);

    impl Plain {
        fn solve_in_place(&mut self, x: &mut [f64]) {
            use faer::linalg::solvers::SolveCore;
            let n = x.len();
            self.0
                .solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(x, n, 1));
        }
    }

    /// The 2D grid Laplacian (k x k nodes) plus a diagonal shift.
    fn grid_laplacian(k: usize) -> SparseColMat<usize, f64> {
        let mut t = vec![];
        let id = |i: usize, j: usize| i + k * j;
        for j in 0..k {
            for i in 0..k {
                t.push(Triplet::new(id(i, j), id(i, j), 4.5));
                for (di, dj) in [(1, 0), (0, 1)] {
                    if i + di < k && j + dj < k {
                        t.push(Triplet::new(id(i, j), id(i + di, j + dj), -1.0));
                        t.push(Triplet::new(id(i + di, j + dj), id(i, j), -1.0));
                    }
                }
            }
        }
        SparseColMat::try_new_from_triplets(k * k, k * k, &t).unwrap()
    }

    #[test]
    fn split_solve_matches_a_plain_solve_simplicial() {
        check_split_solve(laplacian(40), &[3, 17, 39, 0, 22], false);
    }

    #[test]
    fn split_solve_matches_a_plain_solve_supernodal() {
        // The bottom row of a 150 x 150 grid, plus two interior nodes
        // (large enough for faer to choose its supernodal factorization).
        let contact: Vec<usize> = (0..150).chain([11_325, 12_000]).collect();
        check_split_solve(grid_laplacian(150), &contact, true);
    }

    fn check_split_solve(a: SparseColMat<usize, f64>, contact: &[usize], supernodal: bool) {
        let n = a.nrows();
        let m = contact.len();
        let mut plain = Plain(a.as_ref().sp_cholesky(Side::Lower).unwrap());
        let mut split = ContactOrderedCholesky::new(a.as_ref(), contact, "test").unwrap();
        assert_eq!(split.is_supernodal(), supernodal);
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let f: Vec<f64> = (0..m).map(|l| (l as f64 * 1.3).cos() * 2.0).collect();
        // Reference: solve with b + E_c f.
        let mut full = b.clone();
        for (&c, &fc) in contact.iter().zip(&f) {
            full[c] += fc;
        }
        plain.solve_in_place(&mut full);
        // Without the correction, at the contact unknowns.
        let mut no_correction = b.clone();
        plain.solve_in_place(&mut no_correction);
        split.forward(&b);
        let mut xc = vec![0.0; m];
        split.contact_solution(&mut xc);
        for (l, &c) in contact.iter().enumerate() {
            assert!((xc[l] - no_correction[c]).abs() < 1e-13);
        }
        split.add_contact_rhs(&f);
        let mut x = vec![0.0; n];
        split.backward(&mut x);
        for i in 0..n {
            assert!(
                (x[i] - full[i]).abs() < 1e-13,
                "{i}: {} vs {}",
                x[i],
                full[i]
            );
        }
        // The contact block of the inverse.
        let block = split.contact_block_of_inverse();
        for (l, &c) in contact.iter().enumerate() {
            let mut e = vec![0.0; n];
            e[c] = 1.0;
            plain.solve_in_place(&mut e);
            for (k, &d) in contact.iter().enumerate() {
                assert!((block[(k, l)] - e[d]).abs() < 1e-13);
            }
        }
        // A right-hand side on the contact unknowns only.
        split.start_contact_only(&f);
        split.backward(&mut x);
        let mut only = vec![0.0; n];
        for (&c, &fc) in contact.iter().zip(&f) {
            only[c] = fc;
        }
        plain.solve_in_place(&mut only);
        for i in 0..n {
            assert!((x[i] - only[i]).abs() < 1e-13);
        }
    }
}
