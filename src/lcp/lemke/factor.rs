//! The dense LU factorization that the polish of a terminal basis and the
//! refactorization of the block basis share, with a record of what it
//! holds, so that a warm start can reuse it.
//!
//! A leaf: it knows nothing of the path, the representations or the
//! verification, which all borrow it.

use crate::linalg::DenseLu;

/// The dense LU factorization shared by the polish (the block `A[S, S]` of
/// a terminal basis) and the refactorization of the block basis (its `F`),
/// with what it holds: a warm start from the basis polished last time, of
/// the same matrix, reuses the factor.
#[derive(Clone, Default)]
pub(super) struct SharedFactor {
    lu: DenseLu,
    /// The matrix version of the basis whose block `lu` holds (factored by
    /// the polish), if it holds one.
    polished: Option<u64>,
    polished_basis: Vec<usize>,
    /// The matrix version (of a chain of
    /// [continuations](super::super::Lcp::continuing)) for which `lu`, a
    /// factor of the basis `polished_basis` of an earlier matrix of the
    /// chain, last served as a preconditioner (or was factored), and the
    /// equilibration it was factored in (see
    /// [`Verification::refine_previous`](super::verify::Verification::refine_previous)).
    preconditions: Option<u64>,
    equilibration: u64,
    /// Factorizations since the start of the solve (reported in the
    /// solution).
    pub(super) factorizations: usize,
}

impl SharedFactor {
    /// Room for any basis of dimension up to `cap`, so that remembering one
    /// never allocates.
    pub(super) fn reserve(&mut self, cap: usize) {
        self.polished = None;
        self.preconditions = None;
        self.polished_basis.clear();
        self.polished_basis.reserve(cap + 1);
        self.lu.reserve(cap);
    }

    /// The factorization, to hold another matrix than a polished basis.
    pub(super) fn take_for_other(&mut self) -> &mut DenseLu {
        self.polished = None;
        self.preconditions = None;
        self.factorizations += 1;
        &mut self.lu
    }

    /// Forget the polished basis (the matrix changed).
    pub(super) fn forget(&mut self) {
        self.polished = None;
    }

    /// Whether the factor holds the block of the basis `set` of the matrix
    /// of version `matrix_version`, as factored by a polish.
    pub(super) fn holds_polished(&self, matrix_version: u64, set: &[usize]) -> bool {
        self.polished == Some(matrix_version) && self.polished_basis == set
    }

    /// Whether the factor can precondition the basis `set` of the matrix
    /// `matrix_version` that continues `continues`, in the equilibration
    /// `equilibration`: it holds the block of that basis of this matrix or
    /// of the one it continues, factored in the same equilibration.
    pub(super) fn preconditions(
        &self,
        matrix_version: u64,
        continues: Option<u64>,
        equilibration: u64,
        set: &[usize],
    ) -> bool {
        let chained = self.preconditions.is_some()
            && (self.preconditions == Some(matrix_version) || self.preconditions == continues);
        chained && self.equilibration == equilibration && self.polished_basis == set
    }

    /// Record that the factor served as the preconditioner of the matrix
    /// `matrix_version` (the next continuation may use it too).
    pub(super) fn mark_preconditioned(&mut self, matrix_version: u64) {
        self.preconditions = Some(matrix_version);
    }

    /// Factor the block `entry(p, k)` (`m x m`) of the basis `set` of the
    /// matrix `matrix_version` in the equilibration `equilibration`, and
    /// remember it as polished. `Err` if the block is singular (then the
    /// factor holds nothing).
    pub(super) fn factor_polished(
        &mut self,
        m: usize,
        entry: impl FnMut(usize, usize) -> f64,
        matrix_version: u64,
        equilibration: u64,
        set: &[usize],
    ) -> Result<(), ()> {
        self.polished = None;
        self.preconditions = None;
        self.factorizations += 1;
        if self.lu.factor_from(m, entry).is_err() {
            return Err(());
        }
        self.polished = Some(matrix_version);
        self.preconditions = Some(matrix_version);
        self.equilibration = equilibration;
        self.polished_basis.clear();
        self.polished_basis.extend_from_slice(set);
        Ok(())
    }

    /// Solve with the factor in place (`x` of the length of the factor).
    pub(super) fn solve_in_place(&mut self, x: &mut [f64]) {
        self.lu.solve_in_place(x);
    }
}
