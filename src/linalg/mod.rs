//! Cholesky factorizations with the contact unknowns ordered last, the
//! symbolic analysis kept and the solve workspace preallocated.
//!
//! The integrator factors `M* = (2 / dt^2) M + 2 beta K` once (and the mass
//! matrix `M` once, with the same ordering) and then solves with it at
//! every step. Two factorizations hold the part before the contact
//! unknowns ([`Factorization`]):
//!
//! - faer's sparse Cholesky (simplicial or supernodal) with an AMD
//!   ordering that leaves the contact unknowns last ([`ordering`]: AMD on
//!   the other unknowns alone, or on the whole pattern with cliques over the
//!   contact unknowns so that AMD sees what eliminating next to them costs;
//!   the one whose factor stores the fewest entries is kept): the choice for
//!   large meshes. faer's high-level `solve_in_place` allocates its scratch
//!   space on every call; this wrapper keeps its buffer, so a step does not
//!   allocate.
//! - the envelope factorization of [`envelope`] (reverse Cuthill–McKee):
//!   the choice for small and slender meshes.
//!
//! Everything runs sequentially (`Par::Seq`), which measures faster than
//! faer's rayon backend on two cores (see `docs/performance.md`).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::SparseColMatRef;
use faer::{Conj, MatMut, Par, Side};

mod dense;
mod envelope;
mod factorization;
mod ordering;
mod small;
mod symmetric_eigen;

use std::sync::Arc;

pub(crate) use dense::DenseLu;
pub use factorization::{Factorization, FactorizationError};
pub(crate) use small::{invert_small, solve_small_system};
pub(crate) use symmetric_eigen::symmetric_eigen_3x3;

use envelope::{EnvelopeFactor, EnvelopeLayout};
use ordering::{contact_last_ordering, ContactOrdering};

/// A Cholesky factor with a chosen set of "contact" unknowns
/// ordered last, so that the solve can be split around them.
///
/// With the ordering `P` (the other unknowns by AMD or reverse
/// Cuthill–McKee, then the contact unknowns `c` in the order given),
/// `P A P^T = L L^T` with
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
    backend: Backend,
    /// `forward[k]`: the original index at position `k`.
    forward: Vec<usize>,
    /// The dense lower-triangular `L22` (`m x m`).
    trailing: faer::Mat<f64>,
    /// The permuted work vector `y`.
    work: Vec<f64>,
    /// A small work vector of the contact size.
    small: Vec<f64>,
    contact: usize,
    name: &'static str,
}

/// Which factorization holds `L11` and `L21`.
enum Backend {
    /// faer's general sparse Cholesky (simplicial or supernodal), with
    /// the ordering of [`ordering`].
    Sparse {
        /// Shared by the factors of `M*` and `M` (same pattern).
        symbolic: Arc<SymbolicCholesky<usize>>,
        values: Vec<f64>,
        scratch: MemBuffer,
    },
    /// The envelope factor of [`envelope`] (reverse Cuthill–McKee).
    Envelope(Box<EnvelopeFactor>),
}

impl std::fmt::Debug for ContactOrderedCholesky {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ContactOrderedCholesky")
            .field("matrix", &self.name)
            .field("dim", &self.work.len())
            .field("contact", &self.contact)
            .field("envelope", &self.is_envelope())
            .field("factor_nnz", &self.factor_nnz())
            .finish()
    }
}

/// The envelope factor is chosen when it stores at most this many times
/// the entries of the sparse (AMD) factor: its contiguous rows are about
/// twice as fast per entry (measured in `docs/performance.md`).
const ENVELOPE_ENTRY_RATIO: f64 = 1.7;

/// Below this average row length of the envelope the sparse factor cannot
/// win and is not even analysed.
const ENVELOPE_CERTAIN_ROW: usize = 40;

/// Above this average row length the envelope factor cannot win (and its
/// size grows like `n^1.5` on a 2D mesh): not even laid out in full.
const ENVELOPE_HOPELESS_ROW: usize = 160;

/// How many solves a factor serves: what its set-up may spend on the
/// ordering of the sparse factor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Solves {
    /// Thousands (the integrator's `M*`, one or more per step): every
    /// candidate ordering of [`ordering`] is analysed and the one whose
    /// factor stores the fewest entries is kept.
    Many,
    /// A few (the static solve): AMD on the other unknowns alone. Another
    /// candidate costs its AMD run and symbolic analysis, about 0.12 s at
    /// 1e5 unknowns (measured on the static benchmark's block, 100 806
    /// DOFs: 15 % of the whole static solve), more than its smaller factor
    /// saves in one numeric factorization and a few solves.
    Few,
}

impl ContactOrderedCholesky {
    /// Analyse and factor `matrix` (symmetric, both triangles stored) with
    /// the unknowns `contact` (distinct, in range) ordered last, in that
    /// order, choosing the factorization ([`Factorization::Auto`]).
    #[cfg(test)]
    pub(crate) fn new(
        matrix: SparseColMatRef<'_, usize, f64>,
        contact: &[usize],
        name: &'static str,
    ) -> Result<ContactOrderedCholesky, FactorizationError> {
        Self::with_kind(matrix, contact, name, Factorization::Auto, Solves::Many)
    }

    /// Analyse and factor `matrix` (symmetric, both triangles stored) with
    /// the unknowns `contact` (distinct, in range) ordered last, in that
    /// order, with the factorization `kind`, for `solves` solves.
    ///
    /// `Auto` lays out the envelope of the reverse Cuthill–McKee ordering
    /// (linear time). If its rows are short on average it is taken at once;
    /// if they are long the sparse factor is taken; in between, faer's
    /// symbolic analysis is run too and the envelope is taken if it stores
    /// at most `ENVELOPE_ENTRY_RATIO` times the sparse factor's entries.
    pub(crate) fn with_kind(
        matrix: SparseColMatRef<'_, usize, f64>,
        contact: &[usize],
        name: &'static str,
        kind: Factorization,
        solves: Solves,
    ) -> Result<ContactOrderedCholesky, FactorizationError> {
        let n = matrix.nrows();
        let envelope = match kind {
            Factorization::Sparse => None,
            Factorization::Envelope => Some(EnvelopeLayout::new(matrix.symbolic(), contact)),
            Factorization::Auto => {
                let layout = EnvelopeLayout::new(matrix.symbolic(), contact);
                let per_row = layout.entries() / n.max(1);
                if per_row <= ENVELOPE_CERTAIN_ROW {
                    Some(layout)
                } else if per_row > ENVELOPE_HOPELESS_ROW {
                    None
                } else {
                    let symbolic = sparse_symbolic(matrix, contact, name, solves)?;
                    if layout.entries() as f64 <= ENVELOPE_ENTRY_RATIO * symbolic.0.len_val() as f64
                    {
                        Some(layout)
                    } else {
                        return Self::from_parts(
                            Structure::Sparse(Arc::new(symbolic.0), symbolic.1),
                            matrix,
                            contact.len(),
                            name,
                        );
                    }
                }
            }
        };
        let structure = match envelope {
            Some(layout) => Structure::Envelope(layout),
            None => {
                let (symbolic, forward) = sparse_symbolic(matrix, contact, name, solves)?;
                Structure::Sparse(Arc::new(symbolic), forward)
            }
        };
        Self::from_parts(structure, matrix, contact.len(), name)
    }

    /// Factor another matrix with the same pattern and contact unknowns,
    /// reusing this factor's ordering and symbolic analysis.
    pub(crate) fn with_structure_of(
        other: &ContactOrderedCholesky,
        matrix: SparseColMatRef<'_, usize, f64>,
        name: &'static str,
    ) -> Result<ContactOrderedCholesky, FactorizationError> {
        let structure = match &other.backend {
            Backend::Sparse { symbolic, .. } => {
                Structure::Sparse(Arc::clone(symbolic), other.forward.clone())
            }
            Backend::Envelope(factor) => Structure::Envelope(factor.layout().clone()),
        };
        Self::from_parts(structure, matrix, other.contact, name)
    }

    fn from_parts(
        structure: Structure,
        matrix: SparseColMatRef<'_, usize, f64>,
        m: usize,
        name: &'static str,
    ) -> Result<ContactOrderedCholesky, FactorizationError> {
        let failed = |reason: String| FactorizationError::Failed {
            matrix: name,
            reason,
        };
        let n = matrix.nrows();
        let (backend, forward) = match structure {
            Structure::Sparse(symbolic, forward) => {
                let scratch =
                    MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq))
                        .map_err(|_| failed("out of memory for the solve workspace".into()))?;
                (
                    Backend::Sparse {
                        values: vec![0.0; symbolic.len_val()],
                        symbolic,
                        scratch,
                    },
                    forward,
                )
            }
            Structure::Envelope(layout) => {
                let forward = layout.forward.clone();
                let factor = EnvelopeFactor::new(layout).ok_or_else(|| {
                    failed(
                        "out of memory for the envelope factor (use Factorization::Sparse)".into(),
                    )
                })?;
                (Backend::Envelope(Box::new(factor)), forward)
            }
        };
        let mut factor = ContactOrderedCholesky {
            backend,
            forward,
            trailing: faer::Mat::zeros(m, m),
            work: vec![0.0; n],
            small: vec![0.0; m],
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
        match &mut self.backend {
            Backend::Sparse {
                symbolic, values, ..
            } => {
                let mut scratch = MemBuffer::try_new(
                    symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
                )
                .map_err(|_| FactorizationError::Failed {
                    matrix: name,
                    reason: "out of memory for the factorization workspace".into(),
                })?;
                symbolic
                    .factorize_numeric_llt::<f64>(
                        values,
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
            }
            Backend::Envelope(factor) => factor
                .factor(matrix, &mut self.trailing)
                .map_err(|_| FactorizationError::NotPositiveDefinite { matrix: name })?,
        }
        Ok(())
    }

    /// Copy the trailing `m x m` block of faer's `L` into a dense matrix.
    fn extract_trailing(&mut self) {
        use faer::sparse::linalg::cholesky::{supernodal::SupernodalLltRef, SymbolicCholeskyRaw};
        let Backend::Sparse {
            symbolic, values, ..
        } = &self.backend
        else {
            return;
        };
        let n = self.work.len();
        let m = self.contact;
        let first = n - m;
        let mut trailing = faer::Mat::<f64>::zeros(m, m);
        match symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(symbolic) => {
                let l = SparseColMatRef::new(symbolic.factor(), values);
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
                let factor = SupernodalLltRef::new(symbolic, values);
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

    /// Whether faer chose its supernodal factorization.
    #[cfg(test)]
    fn is_supernodal(&self) -> bool {
        matches!(
            &self.backend,
            Backend::Sparse { symbolic, .. } if matches!(
                symbolic.raw(),
                faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Supernodal(_)
            )
        )
    }

    /// Whether this is the envelope factor.
    pub(crate) fn is_envelope(&self) -> bool {
        matches!(self.backend, Backend::Envelope(_))
    }

    /// Number of stored entries of `L`.
    pub(crate) fn factor_nnz(&self) -> usize {
        match &self.backend {
            Backend::Sparse { symbolic, .. } => symbolic.len_val(),
            Backend::Envelope(factor) => factor.layout().entries(),
        }
    }

    /// Forward substitution: `y = L^-1 P b`, kept inside.
    pub(crate) fn forward(&mut self, rhs: &[f64]) {
        let n = self.work.len();
        for (k, &i) in self.forward.iter().enumerate() {
            self.work[k] = rhs[i];
        }
        match &mut self.backend {
            Backend::Sparse {
                symbolic,
                values,
                scratch,
            } => sparse_substitution(
                symbolic,
                values,
                scratch,
                MatMut::from_column_major_slice_mut(&mut self.work, n, 1),
                Substitution::Forward,
            ),
            Backend::Envelope(factor) => {
                factor.forward(&mut self.work);
                let m = self.contact;
                if m > 0 {
                    faer::linalg::triangular_solve::solve_lower_triangular_in_place(
                        self.trailing.as_ref(),
                        MatMut::from_column_major_slice_mut(&mut self.work[n - m..], m, 1),
                        Par::Seq,
                    );
                }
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
        let n = self.work.len();
        match &mut self.backend {
            Backend::Sparse {
                symbolic,
                values,
                scratch,
            } => sparse_substitution(
                symbolic,
                values,
                scratch,
                MatMut::from_column_major_slice_mut(&mut self.work, n, 1),
                Substitution::Backward,
            ),
            Backend::Envelope(factor) => {
                let m = self.contact;
                if m > 0 {
                    faer::linalg::triangular_solve::solve_upper_triangular_in_place(
                        self.trailing.transpose(),
                        MatMut::from_column_major_slice_mut(&mut self.work[n - m..], m, 1),
                        Par::Seq,
                    );
                }
                factor.backward(&mut self.work);
            }
        }
        for (k, &i) in self.forward.iter().enumerate() {
            out[i] = self.work[k];
        }
    }
}

/// Which substitution with the sparse factor `L`.
#[derive(Clone, Copy)]
enum Substitution {
    /// `y = L^-1 y`.
    Forward,
    /// `y = L^-T y`.
    Backward,
}

/// One substitution with faer's sparse factor, whichever of its simplicial
/// (small problems) and supernodal (large ones) forms the analysis chose.
fn sparse_substitution(
    symbolic: &SymbolicCholesky<usize>,
    values: &[f64],
    scratch: &mut MemBuffer,
    work: MatMut<'_, f64>,
    substitution: Substitution,
) {
    use faer::sparse::linalg::cholesky::{supernodal::SupernodalLltRef, SymbolicCholeskyRaw};
    use faer::sparse::linalg::triangular_solve;
    match symbolic.raw() {
        SymbolicCholeskyRaw::Simplicial(symbolic) => {
            let l = SparseColMatRef::new(symbolic.factor(), values);
            match substitution {
                Substitution::Forward => {
                    triangular_solve::solve_lower_triangular_in_place(l, Conj::No, work, Par::Seq)
                }
                Substitution::Backward => {
                    triangular_solve::solve_lower_triangular_transpose_in_place(
                        l,
                        Conj::No,
                        work,
                        Par::Seq,
                    )
                }
            }
        }
        SymbolicCholeskyRaw::Supernodal(symbolic) => {
            let l = SupernodalLltRef::new(symbolic, values);
            let stack = MemStack::new(scratch);
            match substitution {
                Substitution::Forward => l.l_solve_with_conj(Conj::No, work, Par::Seq, stack),
                Substitution::Backward => {
                    l.l_transpose_solve_with_conj(Conj::No, work, Par::Seq, stack)
                }
            }
        }
    }
}

/// An ordering and symbolic analysis, before the numeric factorization.
enum Structure {
    Sparse(Arc<SymbolicCholesky<usize>>, Vec<usize>),
    Envelope(EnvelopeLayout),
}

/// faer's symbolic analysis with the contact unknowns last: of the
/// orderings of [`ordering`] that `solves` allows, the one whose factor
/// stores the fewest entries (the first on a tie). Returns the analysis and
/// the ordering (`forward`).
fn sparse_symbolic(
    matrix: SparseColMatRef<'_, usize, f64>,
    contact: &[usize],
    name: &'static str,
    solves: Solves,
) -> Result<(SymbolicCholesky<usize>, Vec<usize>), FactorizationError> {
    let failed = |reason: String| FactorizationError::Failed {
        matrix: name,
        reason,
    };
    let n = matrix.nrows();
    let analyse = |forward: &[usize], inverse: &[usize]| {
        // faer chooses between its simplicial (small problems) and
        // supernodal (large ones) factorizations; both have separate
        // forward and backward substitutions.
        factorize_symbolic_cholesky(
            matrix.symbolic(),
            Side::Lower,
            SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(forward, inverse, n)),
            Default::default(),
        )
        .map_err(|e| failed(format!("{e:?}")))
    };
    let mut best: Option<(SymbolicCholesky<usize>, Vec<usize>)> = None;
    let candidates: &[ContactOrdering] = match solves {
        Solves::Many => &ContactOrdering::ALL,
        Solves::Few => &[ContactOrdering::Interior],
    };
    for &strategy in candidates {
        let Some((forward, inverse)) =
            contact_last_ordering(matrix.symbolic(), contact, strategy).map_err(failed)?
        else {
            continue;
        };
        let symbolic = analyse(&forward, &inverse)?;
        match &best {
            Some((kept, _)) if kept.len_val() <= symbolic.len_val() => {}
            _ => best = Some((symbolic, forward)),
        }
    }
    best.ok_or_else(|| failed("no ordering applies".into()))
}

#[cfg(test)]
mod tests;
