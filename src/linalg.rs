//! Sparse Cholesky factorization with the symbolic analysis kept and the
//! solve workspace preallocated.
//!
//! The integrator factors `M* = (2 / dt^2) M + 2 beta K` once (and the mass
//! matrix `M` once) and then solves with it at every step. faer's
//! high-level `solve_in_place` allocates its scratch space on every call;
//! this wrapper keeps one buffer per right-hand-side count, so a step does
//! not allocate. The fill-reducing ordering is faer's AMD; everything runs
//! sequentially (`Par::Seq`), which measures faster than faer's rayon
//! backend on two cores (see `docs/performance.md`).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering,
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

/// A sparse Cholesky factor `A = P^T L L^T P` with its solve workspace.
pub(crate) struct SparseCholesky {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    /// Workspace for solves with one right-hand side.
    single: MemBuffer,
    name: &'static str,
}

impl std::fmt::Debug for SparseCholesky {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SparseCholesky")
            .field("matrix", &self.name)
            .field("dim", &self.dim())
            .field("factor_nnz", &self.factor_nnz())
            .finish()
    }
}

impl SparseCholesky {
    /// Analyse and factor `matrix` (symmetric; its lower triangle is read).
    pub(crate) fn new(
        matrix: SparseColMatRef<'_, usize, f64>,
        name: &'static str,
    ) -> Result<SparseCholesky, FactorizationError> {
        let failed = |reason: String| FactorizationError::Failed {
            matrix: name,
            reason,
        };
        let symbolic = factorize_symbolic_cholesky(
            matrix.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .map_err(|e| failed(format!("{e:?}")))?;
        let single = MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq))
            .map_err(|_| failed("out of memory for the solve workspace".into()))?;
        let mut factor = SparseCholesky {
            values: vec![0.0; symbolic.len_val()],
            symbolic,
            single,
            name,
        };
        factor.refactor(matrix)?;
        Ok(factor)
    }

    /// Numeric factorization of a matrix with the pattern analysed in
    /// [`SparseCholesky::new`].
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
            // faer's only numeric failure: a pivot that is not positive.
            .map_err(|_| FactorizationError::NotPositiveDefinite { matrix: name })
    }

    /// Number of rows (and columns).
    pub(crate) fn dim(&self) -> usize {
        self.symbolic.nrows()
    }

    /// Number of stored entries of the factor `L`.
    pub(crate) fn factor_nnz(&self) -> usize {
        self.symbolic.len_val()
    }

    /// Solve `A x = b` in place: `rhs` holds `b` on entry and `x` on exit.
    /// Does not allocate.
    pub(crate) fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let n = rhs.len();
        debug_assert_eq!(n, self.dim());
        let rhs = MatMut::from_column_major_slice_mut(rhs, n, 1);
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            rhs,
            Par::Seq,
            MemStack::new(&mut self.single),
        );
    }

    /// Solve `A X = B` in place for several right-hand sides at once
    /// (allocates its workspace: for set-up, not for the time-step loop).
    pub(crate) fn solve_columns_in_place(&self, rhs: MatMut<'_, f64>) {
        let mut scratch = MemBuffer::new(
            self.symbolic
                .solve_in_place_scratch::<f64>(rhs.ncols(), Par::Seq),
        );
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            rhs,
            Par::Seq,
            MemStack::new(&mut scratch),
        );
    }
}
