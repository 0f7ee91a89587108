//! The solve of `M* x = r + E_c f` split around the contact problem, in
//! the order the types enforce: the forward half with `r`
//! ([`ForwardHalf`], made by the free motion), from which the contact
//! quantities are read while the contact forces are found; the contact
//! term `E_c f` ([`ForwardHalf::with_contact_term`], which consumes the
//! forward half); the backward half ([`CorrectedHalf::backward`], which
//! needs the corrected one). One sparse solve per step, and no way to run
//! the halves out of order or twice.

use crate::linalg::ContactOrderedCholesky;

/// The forward half of the solve of `M* x = r` done, holding the factor
/// of `M*` until the backward half.
#[must_use = "the backward half finishes the solve"]
pub(crate) struct ForwardHalf<'f> {
    effective: &'f mut ContactOrderedCholesky,
}

impl<'f> ForwardHalf<'f> {
    /// The forward substitution of `r` with `effective`.
    pub(crate) fn start(effective: &'f mut ContactOrderedCholesky, rhs: &[f64]) -> ForwardHalf<'f> {
        effective.forward(rhs);
        ForwardHalf { effective }
    }

    /// `out = x_c = (M*^-1 r)_c`, the contact part of the free solution,
    /// from the trailing block of the factor.
    pub(crate) fn contact_solution(&self, out: &mut [f64]) {
        self.effective.contact_solution(out);
    }

    /// The contact term `E_c f` enters (`None`: there is none, no pair).
    pub(crate) fn with_contact_term(self, contact_forces: Option<&[f64]>) -> CorrectedHalf<'f> {
        if let Some(f) = contact_forces {
            self.effective.add_contact_rhs(f);
        }
        CorrectedHalf {
            effective: self.effective,
        }
    }
}

/// The forward half with the contact term added: what the backward half
/// finishes.
#[must_use = "the backward half finishes the solve"]
pub(crate) struct CorrectedHalf<'f> {
    effective: &'f mut ContactOrderedCholesky,
}

impl CorrectedHalf<'_> {
    /// The backward half: `out = x = M*^-1 (r + E_c f)`.
    pub(crate) fn backward(self, out: &mut [f64]) {
        self.effective.backward(out);
    }
}
