//! The problem data of a linear complementarity problem.

use faer::{Col, ColRef, Mat, MatRef};

use super::LcpError;

/// A linear complementarity problem: find `z` with
///
/// ```text
/// w = A z + q,   z >= 0,   w >= 0,   z . w = 0.
/// ```
///
/// `A` is a dense `n x n` matrix and `q` a vector of length `n`; both are
/// checked to be finite on construction. Optional *block sizes* partition the
/// unknowns into consecutive groups (for example the three unknowns of one
/// frictional contact pair); the block projected Gauss–Seidel solver
/// ([`Pgs`](super::Pgs)) solves each diagonal block exactly.
#[derive(Clone, Debug)]
pub struct Lcp {
    pub(crate) matrix: Mat<f64>,
    pub(crate) q: Col<f64>,
    pub(crate) blocks: Option<Vec<usize>>,
    pub(crate) covering: Option<Vec<f64>>,
    /// Identifies the content of `matrix`: a fresh value whenever the
    /// matrix is built or changed (a clone shares it, having the same
    /// matrix), so a solver can keep what it derived from the matrix while
    /// only `q` changes. See [`next_matrix_version`].
    pub(crate) matrix_version: u64,
    /// The [`matrix_version`](Self::matrix_version) of the matrix this one
    /// is a small change of (the same unknowns), if declared
    /// ([`Lcp::continuing`]): a solver may then use what it derived from
    /// that matrix to solve this one (and must verify the result as always).
    pub(crate) continues: Option<u64>,
}

/// A value never handed out before, for [`Lcp::matrix_version`].
pub(crate) fn next_matrix_version() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl Lcp {
    /// A new problem `w = A z + q`.
    ///
    /// # Errors
    /// [`LcpError::InvalidProblem`] if `matrix` is not square, if its size
    /// differs from the length of `q`, or if any entry is not finite.
    pub fn new(matrix: Mat<f64>, q: Col<f64>) -> Result<Lcp, LcpError> {
        validate(matrix.as_ref(), q.as_ref())?;
        Ok(Lcp {
            matrix,
            q,
            blocks: None,
            covering: None,
            matrix_version: next_matrix_version(),
            continues: None,
        })
    }

    /// The same problem, declared a *continuation* of `previous`: its
    /// matrix is a small change of `previous`'s, with the same unknowns
    /// (for example the contact LCP of the next time step after the
    /// contact rows moved a little). On a warm start from `previous`'s
    /// solution, [`Lemke`](super::Lemke) then keeps the equilibration and
    /// the factorization of the previous basis and solves the new basis
    /// system by iterative refinement with that factorization, `O(n^2)`
    /// per step instead of a fresh `O(n^3)` factorization, falling back to
    /// the ordinary warm start when the refinement does not converge to
    /// round-off; the result is verified like any other (see
    /// `docs/lcp.md`). A declaration that is wrong (a large change) costs
    /// time, never accuracy.
    ///
    /// # Errors
    /// [`LcpError::InvalidProblem`] if the dimensions differ.
    pub fn continuing(mut self, previous: &Lcp) -> Result<Lcp, LcpError> {
        if previous.dim() != self.dim() {
            return Err(LcpError::InvalidProblem {
                reason: format!(
                    "a continuation has the dimension of the problem it continues: {} vs {}",
                    self.dim(),
                    previous.dim()
                ),
            });
        }
        self.continues = Some(previous.matrix_version);
        Ok(self)
    }

    /// Whether the problem was declared a continuation of another
    /// ([`continuing`](Self::continuing),
    /// [`FrictionalContactLcp::reassemble`](crate::contact::FrictionalContactLcp::reassemble)).
    pub fn is_continuation(&self) -> bool {
        self.continues.is_some()
    }

    /// The same problem with its unknowns grouped in consecutive blocks of
    /// the given sizes.
    ///
    /// # Errors
    /// [`LcpError::InvalidProblem`] if a size is zero or the sizes do not add
    /// up to [`dim`](Self::dim).
    pub fn with_blocks(mut self, block_sizes: Vec<usize>) -> Result<Lcp, LcpError> {
        validate_blocks(&block_sizes, self.dim())?;
        self.blocks = Some(block_sizes);
        Ok(self)
    }

    /// The same problem without block structure.
    pub fn without_blocks(mut self) -> Lcp {
        self.blocks = None;
        self
    }

    /// The same problem with a recommended covering vector for Lemke's
    /// method (used when the solver has none of its own), in the units of
    /// `q`.
    ///
    /// # Errors
    /// [`LcpError::InvalidProblem`] if the length differs from `n` or an
    /// entry is not finite and positive.
    pub fn with_covering_vector(mut self, covering: Vec<f64>) -> Result<Lcp, LcpError> {
        validate_covering(&covering, self.dim())?;
        self.covering = Some(covering);
        Ok(self)
    }

    /// The recommended covering vector, if any.
    pub fn covering_vector(&self) -> Option<&[f64]> {
        self.covering.as_deref()
    }

    /// The dimension `n`.
    pub fn dim(&self) -> usize {
        self.q.nrows()
    }

    /// The matrix `A`.
    pub fn matrix(&self) -> MatRef<'_, f64> {
        self.matrix.as_ref()
    }

    /// The vector `q`.
    pub fn q(&self) -> ColRef<'_, f64> {
        self.q.as_ref()
    }

    /// The block sizes, if the problem has a block structure.
    pub fn block_sizes(&self) -> Option<&[usize]> {
        self.blocks.as_deref()
    }

    /// `w = A z + q` for a given `z`, written into `w`.
    ///
    /// # Errors
    /// [`LcpError::InvalidProblem`] if `z` or `w` does not have length `n`.
    pub fn compute_w(&self, z: &[f64], w: &mut [f64]) -> Result<(), LcpError> {
        let n = self.dim();
        if z.len() != n || w.len() != n {
            return Err(LcpError::InvalidProblem {
                reason: format!(
                    "z and w must have length {n}, got {} and {}",
                    z.len(),
                    w.len()
                ),
            });
        }
        compute_w(self.matrix(), self.q(), z, w);
        Ok(())
    }
}

/// `w = A z + q` (column-oriented, cache friendly for column-major `A`).
pub(crate) fn compute_w(a: MatRef<'_, f64>, q: ColRef<'_, f64>, z: &[f64], w: &mut [f64]) {
    let n = q.nrows();
    for (i, wi) in w.iter_mut().enumerate().take(n) {
        *wi = q[i];
    }
    for (j, &zj) in z.iter().enumerate().take(n) {
        if zj != 0.0 {
            match a.col(j).try_as_col_major() {
                Some(col) => crate::kernels::axpy(&mut w[..n], col.as_slice(), zj),
                None => {
                    let col = a.col(j);
                    for (i, wi) in w.iter_mut().enumerate().take(n) {
                        *wi += col[i] * zj;
                    }
                }
            }
        }
    }
}

pub(crate) fn validate(matrix: MatRef<'_, f64>, q: ColRef<'_, f64>) -> Result<(), LcpError> {
    let (r, c) = (matrix.nrows(), matrix.ncols());
    if r != c {
        return Err(LcpError::InvalidProblem {
            reason: format!("the matrix must be square, got {r} x {c}"),
        });
    }
    if q.nrows() != r {
        return Err(LcpError::InvalidProblem {
            reason: format!("the matrix is {r} x {r} but q has length {}", q.nrows()),
        });
    }
    for j in 0..c {
        for i in 0..r {
            let v = matrix[(i, j)];
            if !v.is_finite() {
                return Err(LcpError::InvalidProblem {
                    reason: format!("matrix entry ({i}, {j}) is not finite: {v}"),
                });
            }
        }
    }
    for i in 0..r {
        if !q[i].is_finite() {
            return Err(LcpError::InvalidProblem {
                reason: format!("q[{i}] is not finite: {}", q[i]),
            });
        }
    }
    Ok(())
}

pub(crate) fn validate_covering(c: &[f64], n: usize) -> Result<(), LcpError> {
    if c.len() != n {
        return Err(LcpError::InvalidProblem {
            reason: format!(
                "the covering vector has length {} but the problem has dimension {n}",
                c.len()
            ),
        });
    }
    if let Some(i) = c.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(LcpError::InvalidProblem {
            reason: format!(
                "covering vector entries must be finite and positive, d[{i}] = {}",
                c[i]
            ),
        });
    }
    Ok(())
}

pub(crate) fn validate_blocks(block_sizes: &[usize], n: usize) -> Result<(), LcpError> {
    if let Some(k) = block_sizes.iter().position(|&b| b == 0) {
        return Err(LcpError::InvalidProblem {
            reason: format!("block {k} has size zero"),
        });
    }
    let total = block_sizes
        .iter()
        .try_fold(0usize, |acc, &b| acc.checked_add(b));
    if total != Some(n) {
        return Err(LcpError::InvalidProblem {
            reason: format!(
                "block sizes add up to {} but the problem has dimension {n}",
                total.map_or_else(|| "more than usize::MAX".to_string(), |t| t.to_string())
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_shapes_and_values() {
        assert!(Lcp::new(Mat::zeros(2, 3), Col::zeros(2)).is_err());
        assert!(Lcp::new(Mat::zeros(2, 2), Col::zeros(3)).is_err());
        let mut m = Mat::<f64>::identity(2, 2);
        m[(1, 0)] = f64::NAN;
        assert!(Lcp::new(m, Col::zeros(2)).is_err());
        let q = Col::from_fn(2, |i| if i == 0 { f64::INFINITY } else { 0.0 });
        assert!(Lcp::new(Mat::identity(2, 2), q).is_err());
        let ok = Lcp::new(Mat::identity(0, 0), Col::zeros(0)).unwrap();
        assert_eq!(ok.dim(), 0);
    }

    #[test]
    fn validates_blocks() {
        let lcp = Lcp::new(Mat::identity(4, 4), Col::zeros(4)).unwrap();
        assert!(lcp.clone().with_blocks(vec![2, 0, 2]).is_err());
        assert!(lcp.clone().with_blocks(vec![2, 1]).is_err());
        assert!(lcp.clone().with_blocks(vec![usize::MAX, 5]).is_err());
        let b = lcp.with_blocks(vec![3, 1]).unwrap();
        assert_eq!(b.block_sizes(), Some(&[3usize, 1][..]));
        assert!(b.clone().with_covering_vector(vec![1.0; 3]).is_err());
        assert!(b
            .clone()
            .with_covering_vector(vec![1.0, 0.0, 1.0, 1.0])
            .is_err());
        let c = b.with_covering_vector(vec![2.0; 4]).unwrap();
        assert_eq!(c.covering_vector(), Some(&[2.0; 4][..]));
    }

    #[test]
    fn computes_w() {
        let m = Mat::from_fn(2, 2, |i, j| (i * 2 + j) as f64 + 1.0);
        let lcp = Lcp::new(m, Col::from_fn(2, |i| i as f64)).unwrap();
        let mut w = [0.0; 2];
        lcp.compute_w(&[1.0, 2.0], &mut w).unwrap();
        assert_eq!(w, [5.0, 12.0]);
        assert!(lcp.compute_w(&[1.0], &mut w).is_err());
    }
}
