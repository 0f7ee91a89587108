//! The contact operators: blocks of `M*^-1` and `M^-1` on the contact
//! degrees of freedom, and the pair matrices `Q`, `W`, `H` built from them.
//!
//! Every row of `Dn` and `Dt` touches only the (at most four) degrees of
//! freedom of its pair's nodes. Let `c` be the sorted list of all free
//! degrees of freedom that any pair touches (`m` of them) and `E_c` the
//! `N x m` matrix of the corresponding unit columns, so that
//! `D = D_c E_c^T` with a small `D_c`. Then
//!
//! ```text
//! M*^-1 D^T = (M*^-1 E_c) D_c^T        Q = D_c (E_c^T M*^-1 E_c) D_c^T
//! M^-1  D^T = (M^-1  E_c) D_c^T        W = D_c (E_c^T M^-1  E_c) D_c^T
//! ```
//!
//! The `m` columns `M*^-1 E_c` (and `M^-1 E_c` for a consistent mass) are
//! computed once by a multi-right-hand-side solve. They do not depend on
//! the pairs' normals, so when the rows change only `Q`, `W` and `H` are
//! rebuilt, from the `m x m` blocks, with no solve.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, Par};

use crate::contact::ContactSet;
use crate::linalg::SparseCholesky;

use super::KimKwak;

/// How `M^-1` is applied.
#[derive(Debug)]
pub(crate) enum MassInverse {
    /// Consistent mass: a sparse Cholesky factor of `M`.
    Factor(Box<SparseCholesky>),
    /// Lumped mass: the inverse of the diagonal.
    Diagonal(Vec<f64>),
}

/// `M*^-1` and `M^-1` restricted to the contact degrees of freedom.
#[derive(Debug)]
pub(crate) struct ContactDofOperators {
    contact_dofs: Vec<usize>,
    /// `M*^-1 E_c`, `N x m`.
    effective_columns: Mat<f64>,
    /// `E_c^T M*^-1 E_c`, `m x m`.
    effective_block: Mat<f64>,
    /// `M^-1 E_c` (`N x m`) for a consistent mass; empty for a lumped one.
    mass_columns: Mat<f64>,
    /// `E_c^T M^-1 E_c`, `m x m`.
    mass_block: Mat<f64>,
    /// For a lumped mass, `1 / m_c` of each contact DOF.
    lumped_inverse: Option<Vec<f64>>,
}

impl ContactDofOperators {
    pub(crate) fn new(
        contact_dofs: &[usize],
        effective: &SparseCholesky,
        mass: &MassInverse,
    ) -> ContactDofOperators {
        let n = effective.dim();
        let m = contact_dofs.len();
        let unit_columns = || {
            let mut columns = Mat::<f64>::zeros(n, m);
            for (l, &d) in contact_dofs.iter().enumerate() {
                columns[(d, l)] = 1.0;
            }
            columns
        };
        let restrict =
            |columns: &Mat<f64>| Mat::<f64>::from_fn(m, m, |k, l| columns[(contact_dofs[k], l)]);
        let mut effective_columns = unit_columns();
        if m > 0 {
            effective.solve_columns_in_place(effective_columns.as_mut());
        }
        let effective_block = restrict(&effective_columns);
        let (mass_columns, mass_block, lumped_inverse) = match mass {
            MassInverse::Factor(factor) => {
                let mut columns = unit_columns();
                if m > 0 {
                    factor.solve_columns_in_place(columns.as_mut());
                }
                let block = restrict(&columns);
                (columns, block, None)
            }
            MassInverse::Diagonal(inverse) => {
                let local: Vec<f64> = contact_dofs.iter().map(|&d| inverse[d]).collect();
                let block = Mat::<f64>::from_fn(m, m, |k, l| if k == l { local[k] } else { 0.0 });
                (Mat::<f64>::zeros(0, 0), block, Some(local))
            }
        };
        ContactDofOperators {
            contact_dofs: contact_dofs.to_vec(),
            effective_columns,
            effective_block,
            mass_columns,
            mass_block,
            lumped_inverse,
        }
    }

    /// Number of contact degrees of freedom `m`.
    pub(crate) fn len(&self) -> usize {
        self.contact_dofs.len()
    }

    /// `y += alpha M*^-1 E_c b` (`b` of length `m`, `y` of length `N`).
    pub(crate) fn add_effective_inverse(&self, alpha: f64, b: &[f64], y: &mut [f64]) {
        add_columns(&self.effective_columns, alpha, b, y);
    }

    /// `y += alpha M^-1 E_c b`.
    pub(crate) fn add_mass_inverse(&self, alpha: f64, b: &[f64], y: &mut [f64]) {
        match &self.lumped_inverse {
            Some(inverse) => {
                for ((&d, &inv), &bk) in self.contact_dofs.iter().zip(inverse).zip(b) {
                    y[d] += alpha * inv * bk;
                }
            }
            None => add_columns(&self.mass_columns, alpha, b, y),
        }
    }
}

fn add_columns(columns: &Mat<f64>, alpha: f64, b: &[f64], y: &mut [f64]) {
    let m = columns.ncols();
    if m == 0 || alpha == 0.0 || b.iter().all(|&x| x == 0.0) {
        return;
    }
    let n = y.len();
    let rhs = faer::MatRef::from_column_major_slice(b, m, 1);
    let dst = MatMut::from_column_major_slice_mut(y, n, 1);
    matmul(dst, Accum::Add, columns.as_ref(), rhs, alpha, Par::Seq);
}

/// The dense pair operators for the current rows: `Q`, `W` and `H`, each
/// `2 nc x 2nc` with the normal rows first (`0..nc`) and the tangent rows
/// after (`nc..2nc`).
#[derive(Debug)]
pub(crate) struct PairOperators {
    pub(crate) q: Mat<f64>,
    pub(crate) w: Mat<f64>,
    pub(crate) h: Mat<f64>,
}

impl PairOperators {
    pub(crate) fn new(pairs: usize) -> PairOperators {
        let size = 2 * pairs;
        PairOperators {
            q: Mat::zeros(size, size),
            w: Mat::zeros(size, size),
            h: Mat::zeros(size, size),
        }
    }

    /// Rebuild from the current rows of `contact` (no allocation).
    pub(crate) fn recompute(
        &mut self,
        contact: &ContactSet,
        dofs: &ContactDofOperators,
        params: &KimKwak,
        dt: f64,
    ) {
        let nc = contact.len();
        let row = |a: usize| {
            if a < nc {
                contact.normal_row(a)
            } else {
                contact.tangent_row(a - nc)
            }
        };
        let quadratic_form = |block: &Mat<f64>, a: usize, b: usize| {
            let mut sum = 0.0;
            for &(k, ck) in row(a).entries() {
                for &(l, cl) in row(b).entries() {
                    sum += ck * cl * block[(k, l)];
                }
            }
            sum
        };
        let h_mass = params.impulse_mass_coefficient(dt);
        let h_effective = params.impulse_effective_coefficient(dt);
        for b in 0..2 * nc {
            for a in 0..2 * nc {
                let q = quadratic_form(&dofs.effective_block, a, b);
                let w = quadratic_form(&dofs.mass_block, a, b);
                self.q[(a, b)] = q;
                self.w[(a, b)] = w;
                self.h[(a, b)] = h_mass * w + h_effective * q;
            }
        }
    }
}
