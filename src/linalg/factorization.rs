//! Which Cholesky factorization holds a matrix, and why one failed.

/// How a Cholesky factorization with the contact unknowns ordered last
/// holds its matrix (the integrator's `M*` and `M`). Both ways order the contact
/// degrees of freedom last (see `docs/architecture.md`); they agree to
/// round-off and differ only in cost.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Factorization {
    /// The envelope factorization where the mesh is small or slender
    /// enough for it to be the faster (its rows short, or at most 1.7 times
    /// the entries of the sparse factor), the sparse one otherwise.
    #[default]
    Auto,
    /// faer's sparse Cholesky factorization with an AMD ordering
    /// (simplicial or supernodal): the choice for large meshes.
    Sparse,
    /// An envelope (profile) Cholesky factorization with a reverse
    /// Cuthill–McKee ordering, whose substitutions are one short dense dot
    /// product per row: the choice for small and slender meshes such as the
    /// paper's.
    Envelope,
}

/// Why a factorization failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FactorizationError {
    /// The matrix is not symmetric positive definite (a pivot was not
    /// positive): typically a body that is not a valid elastic body, or a
    /// mass matrix that is singular.
    #[error("the {matrix} matrix is not positive definite (a pivot of its Cholesky factorization was not positive){}", not_positive_definite_hint(.matrix))]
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

/// What is likely wrong when the integrator's matrices are not positive
/// definite (their names as the integrator gives them).
fn not_positive_definite_hint(matrix: &str) -> &'static str {
    if matrix.starts_with("effective") {
        ": every body needs a positive density and Young's modulus; \
         a time step so large that (2/dt^2) M is lost in round-off against 2 beta K, or \
         material scales many orders of magnitude apart, also make M* singular in f64"
    } else if matrix == "mass" {
        ": every body needs a positive density and thickness"
    } else {
        ""
    }
}
