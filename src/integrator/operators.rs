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
//! Q = D_c (E_c^T M*^-1 E_c) D_c^T        W = D_c (E_c^T M^-1 E_c) D_c^T
//! ```
//!
//! `M*` and `M` are factored with the contact degrees of freedom ordered
//! last (see `linalg::ContactOrderedCholesky`), so the `m x m` blocks
//! `E_c^T M*^-1 E_c` and `E_c^T M^-1 E_c` come from the dense trailing
//! blocks of the factors, without any solve. They do not depend on the
//! pairs' normals: when the rows change, only `Q`, `W` and `H` are rebuilt.

use faer::Mat;

use crate::contact::ContactSet;
use crate::linalg::ContactOrderedCholesky;

use super::KimKwak;

/// How `M^-1` is applied.
#[derive(Debug)]
pub(crate) enum MassInverse {
    /// Consistent mass: a sparse Cholesky factor of `M`, contact DOFs last.
    Factor(Box<ContactOrderedCholesky>),
    /// Lumped mass: the inverse of the diagonal.
    Diagonal(Vec<f64>),
}

impl MassInverse {
    /// `out = M^-1 E_c g` (`g` on the contact DOFs `contact_dofs`).
    pub(crate) fn apply_to_contact(&mut self, contact_dofs: &[usize], g: &[f64], out: &mut [f64]) {
        match self {
            MassInverse::Factor(factor) => {
                factor.start_contact_only(g);
                factor.backward(out);
            }
            MassInverse::Diagonal(inverse) => {
                out.iter_mut().for_each(|x| *x = 0.0);
                for (&d, &gl) in contact_dofs.iter().zip(g) {
                    out[d] = inverse[d] * gl;
                }
            }
        }
    }

    /// `E_c^T M^-1 E_c` (set-up only).
    pub(crate) fn contact_block(&self, contact_dofs: &[usize]) -> Mat<f64> {
        match self {
            MassInverse::Factor(factor) => factor.contact_block_of_inverse(),
            MassInverse::Diagonal(inverse) => {
                let m = contact_dofs.len();
                Mat::from_fn(m, m, |k, l| {
                    if k == l {
                        inverse[contact_dofs[k]]
                    } else {
                        0.0
                    }
                })
            }
        }
    }
}

/// `E_c^T M*^-1 E_c` and `E_c^T M^-1 E_c`.
#[derive(Debug)]
pub(crate) struct ContactDofBlocks {
    pub(crate) effective: Mat<f64>,
    pub(crate) mass: Mat<f64>,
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
        blocks: &ContactDofBlocks,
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
                let q = quadratic_form(&blocks.effective, a, b);
                let w = quadratic_form(&blocks.mass, a, b);
                self.q[(a, b)] = q;
                self.w[(a, b)] = w;
                self.h[(a, b)] = h_mass * w + h_effective * q;
            }
        }
    }
}
