//! Rayleigh damping `C = a M + b K`, with its own `a`, `b` per body.
//!
//! `M` and `K` are block diagonal by body (bodies share no element), so
//! `C = A M + B K` with `A`, `B` diagonal and constant on each body's
//! degrees of freedom; they commute with `M`, `K`, `M*` and their inverses.
//! The scheme with `C` (`docs/theory.md`, section 3) then only needs
//! per-DOF coefficients:
//!
//! ```text
//! M*   = CM M + CK K,  CM = 2/dt^2 + 2 gamma A/dt,  CK = 2 beta + 2 gamma B/dt
//! r    = F* - K U1 + (2/dt) M V1 + (2 gamma - 1) C V1 + dt (2 beta - gamma) K V1
//! U3   = U1 + M*^-1 (r + D^T P + He D^T I) + Hm M^-1 D^T I
//! Hm   = dt ((2 beta - gamma) dt + (2 gamma - 1) B) / (2 beta dt + 2 gamma B)
//! He   = (B + gamma dt + A dt^2 (gamma^2 - beta)) / (dt (beta dt + gamma B))
//! ```
//!
//! (for `A = B = 0` the coefficients of the undamped scheme; for the
//! trapezoidal rule `Hm = 0` and `He = 2/dt` whatever `A`, `B`).

use crate::assembly::DofMap;

use super::{IntegratorError, KimKwak};

/// Rayleigh damping coefficients on the free degrees of freedom:
/// `C = A M + B K` with `A`, `B` diagonal, constant on each body's degrees
/// of freedom (`C = a_k M_k + b_k K_k` on body `k`).
///
/// [`Body::with_rayleigh_damping`](crate::problem::Body::with_rayleigh_damping)
/// is the usual way to set it; this type serves
/// [`Integrator::new_with_damping`](super::Integrator::new_with_damping).
///
/// ```
/// use contact2d::assembly::DofMap;
/// use contact2d::integrator::RayleighDamping;
/// let dofs = DofMap::new(&[4, 6]); // two bodies
/// let damping = RayleighDamping::per_body(&dofs, &[[0.0, 0.0], [10.0, 1e-6]]).unwrap();
/// assert_eq!(damping.mass_coefficients()[8], 10.0); // first DOF of body 1
/// assert!(RayleighDamping::per_body(&dofs, &[[0.0, 0.0], [-1.0, 0.0]]).is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct RayleighDamping {
    /// `a` of the body of each free DOF.
    mass: Vec<f64>,
    /// `b` of the body of each free DOF.
    stiffness: Vec<f64>,
}

impl RayleighDamping {
    /// `C = a_k M_k + b_k K_k` on body `k`, with `coefficients[k] = [a_k, b_k]`
    /// (`a` in 1/time, `b` in time).
    ///
    /// # Errors
    /// [`IntegratorError::InvalidRayleighDamping`] if a coefficient is not
    /// finite or negative (naming the body), and
    /// [`IntegratorError::RayleighDampingLength`] if there is not one pair of
    /// coefficients per body of `dofs`.
    pub fn per_body(
        dofs: &DofMap,
        coefficients: &[[f64; 2]],
    ) -> Result<RayleighDamping, IntegratorError> {
        if coefficients.len() != dofs.body_count() {
            return Err(IntegratorError::RayleighDampingLength {
                what: "pairs of coefficients (one per body)",
                found: coefficients.len(),
                expected: dofs.body_count(),
            });
        }
        for (body, &[a, b]) in coefficients.iter().enumerate() {
            check_coefficients(a, b).map_err(|hint| IntegratorError::InvalidRayleighDamping {
                body,
                a,
                b,
                hint,
            })?;
        }
        let n = dofs.free_dof_count();
        let (mut mass, mut stiffness) = (vec![0.0; n], vec![0.0; n]);
        for free in 0..n {
            let global = dofs.global_of_free(free);
            let body = (0..dofs.body_count())
                .find(|&k| dofs.body_dof_range(k).contains(&global))
                .unwrap_or(0);
            [mass[free], stiffness[free]] = coefficients[body];
        }
        Ok(RayleighDamping { mass, stiffness })
    }

    /// `a` of each free DOF (`A`'s diagonal).
    pub fn mass_coefficients(&self) -> &[f64] {
        &self.mass
    }

    /// `b` of each free DOF (`B`'s diagonal).
    pub fn stiffness_coefficients(&self) -> &[f64] {
        &self.stiffness
    }

    /// This damping with `extra` added to every `b` (`extra = 0`: a copy;
    /// `None`: `C = extra K` on `free` degrees of freedom).
    pub(crate) fn with_added_stiffness(
        damping: Option<&RayleighDamping>,
        extra: f64,
        free: usize,
    ) -> RayleighDamping {
        match damping {
            Some(d) => RayleighDamping {
                mass: d.mass.clone(),
                stiffness: d.stiffness.iter().map(|b| b + extra).collect(),
            },
            None => RayleighDamping {
                mass: vec![0.0; free],
                stiffness: vec![extra; free],
            },
        }
    }

    /// Whether `C = 0` (then the integrator runs the undamped scheme,
    /// bit for bit).
    pub fn is_zero(&self) -> bool {
        self.mass.iter().chain(&self.stiffness).all(|&x| x == 0.0)
    }
}

/// `Ok` if `a`, `b` are finite and non-negative; else what is wrong.
pub(crate) fn check_coefficients(a: f64, b: f64) -> Result<(), &'static str> {
    if !(a.is_finite() && b.is_finite()) {
        Err("the coefficients must be finite")
    } else if a < 0.0 || b < 0.0 {
        Err(
            "negative coefficients would feed energy in (C must be positive semi-definite); \
             for a modal damping ratio zeta at frequencies w1 < w2 take \
             a = 2 zeta w1 w2 / (w1 + w2), b = 2 zeta / (w1 + w2)",
        )
    } else {
        Ok(())
    }
}

/// The per-DOF coefficients of the damped scheme for one `dt`, `beta`,
/// `gamma` (see the module docs).
#[derive(Debug)]
pub(crate) struct Damping {
    /// `a` per free DOF.
    pub(crate) a: Vec<f64>,
    /// `b` per free DOF.
    pub(crate) b: Vec<f64>,
    /// `CM = 2/dt^2 + 2 gamma a / dt`.
    pub(crate) effective_mass: Vec<f64>,
    /// `CK = 2 beta + 2 gamma b / dt`.
    pub(crate) effective_stiffness: Vec<f64>,
    /// `(2/dt^2) / CM = 1 / (1 + gamma a dt)`: `M x = (dt^2/2) ratio (M* x - CK K x)`.
    pub(crate) mass_ratio: Vec<f64>,
    /// `Hm`, the coefficient of `M^-1 D^T I` in `U3`, per free DOF.
    pub(crate) impulse_mass: Vec<f64>,
    /// `He`, the coefficient of `M*^-1 D^T I`, per contact DOF.
    pub(crate) impulse_effective_contact: Vec<f64>,
    /// `Hm` per contact DOF.
    pub(crate) impulse_mass_contact: Vec<f64>,
    /// `2 gamma - 1`, the coefficient of `C V1` in `r`.
    pub(crate) velocity_coefficient: f64,
    /// Whether some `b` is nonzero.
    pub(crate) any_stiffness: bool,
}

impl Damping {
    /// The coefficients for `damping` (not zero), `params` and `dt`, with
    /// the contact DOFs `contact_dofs`.
    pub(crate) fn new(
        damping: &RayleighDamping,
        params: &KimKwak,
        dt: f64,
        contact_dofs: &[usize],
    ) -> Damping {
        let (beta, gamma) = (params.beta(), params.gamma());
        let (a, b) = (damping.mass.clone(), damping.stiffness.clone());
        let effective_mass = a
            .iter()
            .map(|&a| 2.0 / (dt * dt) + 2.0 * gamma * a / dt)
            .collect();
        let effective_stiffness = b
            .iter()
            .map(|&b| 2.0 * beta + 2.0 * gamma * b / dt)
            .collect();
        let mass_ratio = a.iter().map(|&a| 1.0 / (1.0 + gamma * a * dt)).collect();
        let impulse_mass: Vec<f64> = b
            .iter()
            .map(|&b| {
                dt * ((2.0 * beta - gamma) * dt + (2.0 * gamma - 1.0) * b)
                    / (2.0 * beta * dt + 2.0 * gamma * b)
            })
            .collect();
        let impulse_effective = |i: usize| {
            (b[i] + gamma * dt + a[i] * dt * dt * (gamma * gamma - beta))
                / (dt * (beta * dt + gamma * b[i]))
        };
        Damping {
            impulse_effective_contact: contact_dofs.iter().map(|&d| impulse_effective(d)).collect(),
            impulse_mass_contact: contact_dofs.iter().map(|&d| impulse_mass[d]).collect(),
            velocity_coefficient: 2.0 * gamma - 1.0,
            any_stiffness: b.iter().any(|&b| b != 0.0),
            a,
            b,
            effective_mass,
            effective_stiffness,
            mass_ratio,
            impulse_mass,
        }
    }

    /// Whether the scheme needs `K V`: for its own `dt (2 beta - gamma) K V1`
    /// or for `(2 gamma - 1) B K V1` in `C V1`.
    pub(crate) fn needs_stiffness_velocity(&self, params: &KimKwak) -> bool {
        params.needs_stiffness_velocity()
            || (self.velocity_coefficient != 0.0 && self.any_stiffness)
    }

    /// Whether `U3` has no `M^-1 D^T I` term (so that the velocity can be
    /// kept lazily).
    pub(crate) fn no_impulse_mass_term(&self) -> bool {
        self.impulse_mass.iter().all(|&h| h == 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_reduce_to_the_undamped_and_trapezoidal_ones() {
        let dofs = DofMap::new(&[2]);
        let dt = 0.01;
        let zero = RayleighDamping::per_body(&dofs, &[[0.0, 0.0]]).unwrap();
        let paper = KimKwak::new(0.3025, 0.6).unwrap();
        let d = Damping::new(&zero, &paper, dt, &[0, 1]);
        let rel = |x: f64, y: f64| (x - y).abs() <= 1e-14 * y.abs().max(1e-300);
        assert!(rel(d.impulse_mass[0], paper.impulse_mass_coefficient(dt)));
        assert!(rel(
            d.impulse_effective_contact[0],
            paper.impulse_effective_coefficient(dt)
        ));
        let damped = RayleighDamping::per_body(&dofs, &[[30.0, 2e-3]]).unwrap();
        let d = Damping::new(&damped, &KimKwak::trapezoidal(), dt, &[0]);
        assert_eq!(d.impulse_mass[0], 0.0);
        assert!(rel(d.impulse_effective_contact[0], 2.0 / dt));
        assert!(d.no_impulse_mass_term());
    }

    #[test]
    fn invalid_coefficients_name_the_body() {
        let dofs = DofMap::new(&[2, 2]);
        for bad in [[-1.0, 0.0], [0.0, f64::NAN], [f64::INFINITY, 0.0]] {
            let error = RayleighDamping::per_body(&dofs, &[[0.0, 0.0], bad]).unwrap_err();
            assert!(
                matches!(
                    error,
                    IntegratorError::InvalidRayleighDamping { body: 1, .. }
                ),
                "{error}"
            );
            assert!(error.to_string().contains("body 1"), "{error}");
        }
        assert!(RayleighDamping::per_body(&dofs, &[[0.0, 0.0]]).is_err());
    }
}
