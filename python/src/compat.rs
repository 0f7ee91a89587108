//! The library's setters whose signatures the settings rename (0.2)
//! changes, in one place: here they return `Result`.

use contact2d::integrator::{IntegratorError, KimKwak};
use contact2d::lcp::{LcpError, Lemke, Pgs};

use crate::settings::{PyLemke, PyPgs};

/// `KimKwak` with numerical damping `gamma`.
pub fn numerically_damped(gamma: f64) -> Result<KimKwak, IntegratorError> {
    KimKwak::numerically_damped(gamma)
}

/// `lemke` with the numeric settings of `s`.
pub fn lemke(mut lemke: Lemke, s: &PyLemke) -> Result<Lemke, LcpError> {
    lemke = lemke.with_pivot_limit(s.pivot_limit)?;
    if let Some(tol) = s.tolerance {
        lemke = lemke.with_tolerance(tol)?;
    }
    if let Some(tol) = s.pivot_tolerance {
        lemke = lemke.with_pivot_tolerance(tol)?;
    }
    if let Some(tol) = s.degeneracy_tolerance {
        lemke = lemke.with_degeneracy_tolerance(tol)?;
    }
    if let Some(d) = &s.covering_vector {
        lemke = lemke.with_covering_vector(d.clone())?;
    }
    Ok(lemke)
}

/// `pgs` with the settings of `s`.
pub fn pgs(mut pgs: Pgs, s: &PyPgs) -> Result<Pgs, LcpError> {
    if let Some(omega) = s.relaxation {
        pgs = pgs.with_relaxation(omega)?;
    }
    if let Some(tol) = s.tolerance {
        pgs = pgs.with_tolerance(tol)?;
    }
    if let Some(max) = s.max_iterations {
        pgs = pgs.with_max_iterations(max)?;
    }
    Ok(pgs)
}
