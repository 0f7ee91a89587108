//! The library's LCP solvers from the settings given in Python, checked
//! as the builder checks them (`LcpSolver::check_settings`), so that a bad
//! setting is refused where it is given.

use contact2d::integrator::{IntegratorError, KimKwak};
use contact2d::lcp::{LcpError, LcpSolver, Lemke, Pgs};

use crate::settings::{PyLemke, PyPgs};

/// `KimKwak` with numerical damping `gamma`.
pub fn numerically_damped(gamma: f64) -> Result<KimKwak, IntegratorError> {
    KimKwak::numerically_damped(gamma)
}

/// `lemke` with the numeric settings of `s`, checked.
pub fn lemke(mut lemke: Lemke, s: &PyLemke) -> Result<Lemke, LcpError> {
    lemke = lemke.with_pivot_limit(s.pivot_limit);
    if let Some(tol) = s.tolerance {
        lemke = lemke.with_tolerance(tol);
    }
    if let Some(tol) = s.pivot_tolerance {
        lemke = lemke.with_pivot_tolerance(tol);
    }
    if let Some(tol) = s.degeneracy_tolerance {
        lemke = lemke.with_degeneracy_tolerance(tol);
    }
    if let Some(d) = &s.covering_vector {
        lemke = lemke.with_covering_vector(d.clone());
    }
    lemke.check_settings()?;
    Ok(lemke)
}

/// `pgs` with the settings of `s`, checked.
pub fn pgs(mut pgs: Pgs, s: &PyPgs) -> Result<Pgs, LcpError> {
    if let Some(omega) = s.relaxation {
        pgs = pgs.with_relaxation(omega);
    }
    if let Some(tol) = s.tolerance {
        pgs = pgs.with_tolerance(tol);
    }
    if let Some(max) = s.max_iterations {
        pgs = pgs.with_max_iterations(max);
    }
    pgs.check_settings()?;
    Ok(pgs)
}
