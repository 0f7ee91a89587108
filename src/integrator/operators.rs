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
//! The operators remember the [`ContactSet::rows_version`] they were built
//! for, and rebuild themselves when it changes.

use std::cell::RefCell;

use faer::Mat;

use crate::assembly::SystemMatrices;
use crate::contact::ContactSet;
use crate::linalg::{ContactOrderedCholesky, FactorizationError, Solves};

use super::damping::{Damping, RayleighDamping};
use super::pair_operators::{ContactDofBlocks, PairOperators};
use super::{IntegratorError, KimKwak};

/// The factored `M*` and `M^-1` (numeric work done once, at set-up), the
/// blocks of their inverses on the contact DOFs, and the pair operators
/// `Q`, `W`, `H` for the current rows of the contact set.
#[derive(Debug)]
pub(crate) struct Operators {
    /// `M*`, factored with the contact DOFs last.
    pub(crate) effective: ContactOrderedCholesky,
    /// `M^-1` (a factor of `M` with the contact DOFs last, or a lumped
    /// inverse); in a cell, because the velocity is formed from it on
    /// request ([`Integrator::velocity`](super::Integrator::velocity)
    /// takes `&self`).
    pub(crate) mass_inverse: RefCell<MassInverse>,
    /// The free DOFs any pair touches, sorted (`E_c`).
    pub(crate) contact_dofs: Vec<usize>,
    pub(crate) blocks: ContactDofBlocks,
    pub(crate) pairs: PairOperators,
    /// The damped scheme's coefficients (`None` without damping: the
    /// undamped scheme, bit for bit).
    pub(crate) damping: Option<Damping>,
    /// The [`ContactSet::rows_version`] `pairs` were built for.
    rows_version: u64,
}

impl Operators {
    /// Factor `M*` (and `M` for a consistent mass) with the contact DOFs of
    /// `contact` last, and build the pair operators for its current rows.
    pub(crate) fn new(
        params: &KimKwak,
        dt: f64,
        matrices: &SystemMatrices,
        contact: &ContactSet,
        damping: Option<&RayleighDamping>,
    ) -> Result<Operators, IntegratorError> {
        check_scales(matrices, dt)?;
        let contact_dofs = contact.contact_dofs().to_vec();
        let damping = damping
            .filter(|d| !d.is_zero())
            .map(|d| Damping::new(d, params, dt, &contact_dofs));
        let mut effective_matrix = matrices.combination(2.0 / (dt * dt), 2.0 * params.beta());
        if let Some(damping) = &damping {
            // M* = CM M + CK K with per-DOF coefficients: M and K are block
            // diagonal by body, so a column's coefficients are its body's.
            let col_ptr = matrices.pattern().col_ptr().to_vec();
            let (mass, stiffness) = (matrices.mass_values(), matrices.stiffness_values());
            let values = effective_matrix.val_mut();
            for j in 0..col_ptr.len() - 1 {
                let (cm, ck) = (damping.effective_mass[j], damping.effective_stiffness[j]);
                for p in col_ptr[j]..col_ptr[j + 1] {
                    values[p] = cm * mass[p] + ck * stiffness[p];
                }
            }
        }
        first_non_finite(effective_matrix.as_ref()).map_or(Ok(()), |(row, col, value)| {
            Err(IntegratorError::NonFiniteMatrix {
                matrix: "effective (M* = (2/dt^2) M + (2 gamma/dt) C + 2 beta K)",
                row,
                col,
                value,
                hint: if damping.is_some() {
                    "the time step is too small, or the material's scale or a Rayleigh damping \
                     coefficient too large for f64"
                } else {
                    "the time step is too small or the material's scale too large for f64"
                },
            })
        })?;
        let effective = ContactOrderedCholesky::with_kind(
            effective_matrix.as_ref(),
            &contact_dofs,
            "effective (M*)",
            params.factorization(),
            // Solved with at every step.
            Solves::Many,
        )?;
        let redistributed = matrices.mass_kind() == crate::assembly::MassMatrix::Redistributed;
        let mass_inverse = match matrices.lumped_mass_diagonal() {
            // The contact nodes carry no mass: `M^-1` does not exist there,
            // and the step never needs it (no impulses, no lazy velocity).
            None if redistributed => MassInverse::Massless,
            Some(diagonal) => {
                if diagonal.iter().any(|&m| m.is_nan() || m <= 0.0) {
                    return Err(FactorizationError::NotPositiveDefinite { matrix: "mass" }.into());
                }
                MassInverse::Diagonal(diagonal.iter().map(|m| 1.0 / m).collect())
            }
            // The same pattern: the ordering and symbolic analysis of M*.
            None => MassInverse::Factor(Box::new(ContactOrderedCholesky::with_structure_of(
                &effective,
                matrices.mass(),
                "mass",
            )?)),
        };
        let blocks = ContactDofBlocks {
            effective: effective.contact_block_of_inverse(),
            mass: mass_inverse.contact_block(&contact_dofs),
        };
        let mut pairs = PairOperators::new(contact.len());
        pairs.recompute(contact, &blocks, params, dt, damping.as_ref());
        Ok(Operators {
            effective,
            mass_inverse: RefCell::new(mass_inverse),
            contact_dofs,
            blocks,
            pairs,
            damping,
            rows_version: contact.rows_version(),
        })
    }

    /// Rebuild `Q`, `W`, `H` if the rows of `contact` changed since they
    /// were built (no solve, no allocation). Returns whether they were.
    pub(crate) fn update(&mut self, contact: &ContactSet, params: &KimKwak, dt: f64) -> bool {
        if contact.rows_version() == self.rows_version {
            return false;
        }
        let damping = self.damping.as_ref();
        if contact.previous_rows_version() == self.rows_version {
            // Built for the rows before the last update: only the pairs
            // that update changed need their rows and columns.
            self.pairs
                .recompute_changed(contact, &self.blocks, params, dt, damping);
        } else {
            self.pairs
                .recompute(contact, &self.blocks, params, dt, damping);
        }
        self.rows_version = contact.rows_version();
        true
    }

    /// Make `Q`, `W`, `H` those of `contact`'s rows if they are not (after
    /// going back to a checkpoint): formed afresh, which gives the values
    /// any sequence of partial rebuilds gives.
    pub(crate) fn rebuild_for(&mut self, contact: &ContactSet, params: &KimKwak, dt: f64) {
        if contact.rows_version() != self.rows_version {
            self.pairs
                .recompute(contact, &self.blocks, params, dt, self.damping.as_ref());
            self.rows_version = contact.rows_version();
        }
    }
}

/// Before `M*` is formed and factored: `K` and `M` finite, and `2/dt^2 M`
/// representable, so that an overflow is reported as what it is rather
/// than as a matrix that is not positive definite.
fn check_scales(matrices: &SystemMatrices, dt: f64) -> Result<(), IntegratorError> {
    for (matrix, values, hint) in [
        (
            "stiffness",
            matrices.stiffness(),
            "a Young's modulus (or thickness) too large for f64?",
        ),
        (
            "mass",
            matrices.mass(),
            "a density (or thickness) too large for f64?",
        ),
    ] {
        if let Some((row, col, value)) = first_non_finite(values) {
            return Err(IntegratorError::NonFiniteMatrix {
                matrix,
                row,
                col,
                value,
                hint,
            });
        }
    }
    let coefficient = 2.0 / (dt * dt);
    let largest_mass = matrices
        .mass()
        .val()
        .iter()
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    if !(coefficient * largest_mass).is_finite() || !coefficient.is_finite() {
        return Err(IntegratorError::TimeStepTooSmall {
            dt,
            coefficient,
            largest_mass,
        });
    }
    Ok(())
}

/// The first stored entry of `matrix` that is not finite: row, column,
/// value.
fn first_non_finite(
    matrix: faer::sparse::SparseColMatRef<'_, usize, f64>,
) -> Option<(usize, usize, f64)> {
    let (col_ptr, row_idx, values) = (
        matrix.symbolic().col_ptr(),
        matrix.symbolic().row_idx(),
        matrix.val(),
    );
    let k = values.iter().position(|x| !x.is_finite())?;
    let col = col_ptr.partition_point(|&p| p <= k) - 1;
    Some((row_idx[k], col, values[k]))
}

/// How `M^-1` is applied.
#[derive(Debug)]
pub(crate) enum MassInverse {
    /// Consistent mass: a sparse Cholesky factor of `M`, contact DOFs last.
    Factor(Box<ContactOrderedCholesky>),
    /// Lumped mass: the inverse of the diagonal.
    Diagonal(Vec<f64>),
    /// Redistributed mass: `M` is singular on the contact DOFs, so there
    /// is no `M^-1`; the impact correction, the only user of `M^-1 E_c`,
    /// is skipped, and `W = 0`.
    Massless,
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
            // Never called: no impulse is applied with massless contact
            // nodes (`Integrator` skips the impact correction).
            MassInverse::Massless => out.iter_mut().for_each(|x| *x = 0.0),
        }
    }

    /// `E_c^T M^-1 E_c` (set-up only).
    pub(crate) fn contact_block(&self, contact_dofs: &[usize]) -> Mat<f64> {
        match self {
            MassInverse::Factor(factor) => factor.contact_block_of_inverse(),
            MassInverse::Massless => Mat::zeros(contact_dofs.len(), contact_dofs.len()),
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
