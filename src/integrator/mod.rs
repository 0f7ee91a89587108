//! The Kim–Kwak time integrator with the contact LCP and the impact
//! correction (eqs. 34-67).
//!
//! # The scheme
//!
//! Over a step `[t_n, t_n + dt]` the displacement is quadratic in time with
//! `U(0) = U1`, `U'(0) = V1` and `U(dt) = U3`. A weighted residual of the
//! equation of motion `M U'' + K U = F + Dn^T Pn + Dt^T Pt` (eq. 31) with a
//! weight `W(tau)` gives, with `gamma = <s>`, `beta = <s^2>/2` (`s = tau/dt`),
//!
//! ```text
//! M* = (2 / dt^2) M + 2 beta K
//! F* = (1 - gamma) F(t_n) + gamma F(t_n + dt)
//! M* U3 = (M* - K) U1 + F* + dt (M* - gamma K) V1+ + Dn^T Pn + Dt^T Pt     (eq. 41)
//! V3    = (2 / dt) (U3 - U1) - V1+                                          (eq. 43)
//! ```
//!
//! where `V1+ = V1 + M^-1 (Dn^T Phi + Dt^T Psi)` is the velocity just after
//! the impact impulses `Phi`, `Psi` applied at the start of the step
//! (eqs. 32, 39). `gamma = 1/2`, `beta = 1/4` is the trapezoidal rule: it
//! conserves energy without contact. Unconditional stability needs
//! `2 beta >= gamma >= 1/2`; `gamma > 1/2` damps high frequencies, and
//! `beta = (gamma + 1/2)^2 / 4` is the usual companion choice (the paper's
//! `gamma = 0.6`, `beta = 0.3025`).
//!
//! # The contact LCP
//!
//! With `G = M*^-1 [Dn^T Dt^T]`, `Q = [Dn; Dt] G` (blocks `Qnn`, `Qnt`,
//! `Qtt`), `W = [Dn; Dt] M^-1 [Dn^T Dt^T]` and
//! `H = dt [Dn; Dt] M*^-1 (M* - gamma K) M^-1 [Dn^T Dt^T]`, the end-of-step
//! gap and slip are affine in the contact forces (eqs. 52-54):
//!
//! ```text
//! r     = -K U1 + F* + dt (M* - gamma K) V1
//! gap3  = Qnn Pn + Qnt Pt + Rn + Hnn Phi + Hnt Psi,   Rn = Dn M*^-1 r + gap0
//! slip3 = Qtn Pn + Qtt Pt + Rt + Htn Phi + Htt Psi,   Rt = Dt M*^-1 r
//! ```
//!
//! and Coulomb's law turns them into the LCP of eq. 61, solved by any
//! [`LcpSolver`](crate::lcp::LcpSolver) (see [`crate::lcp`]).
//!
//! Two identities keep the step cheap. From the definition of `M*`,
//! `M*^-1 K = (I - (2/dt^2) M*^-1 M) / (2 beta)`, hence
//!
//! ```text
//! dt M*^-1 (M* - gamma K) M^-1 = dt (1 - gamma/(2 beta)) M^-1 + (gamma / (beta dt)) M*^-1
//! H = dt (1 - gamma/(2 beta)) W + (gamma / (beta dt)) Q
//! ```
//!
//! so `H` needs no solve of its own (for the trapezoidal rule `H = (2/dt) Q`),
//! and the end-of-step displacement is the free solution plus a correction
//! on the contact degrees of freedom:
//!
//! ```text
//! U3 = U1 + M*^-1 r + M*^-1 D^T (P + (gamma/(beta dt)) I) + dt (1 - gamma/(2 beta)) M^-1 D^T I
//! ```
//!
//! with `D = [Dn; Dt]`, `P = (Pn, Pt)` and `I = (Phi, Psi)`. `M*` and `M`
//! are factored with the contact degrees of freedom ordered last, so the
//! `m x m` blocks of `M*^-1` and `M^-1` on them come from the dense
//! trailing blocks of the factors, `D M*^-1 r` is known halfway through
//! the solve of `M* x = r`, and the contact term enters before its second
//! half: one sparse solve per step. While the pairs' rows do not change the
//! blocks and `Q`, `W`, `H` are reused; when the rows change (a body
//! sliding on a curved obstacle) only `Q`, `W`, `H` are rebuilt, without
//! any solve. Two factorizations are available ([`Factorization`]): faer's
//! sparse Cholesky with AMD for large meshes, and an envelope Cholesky with
//! reverse Cuthill–McKee, faster on small and slender meshes such as the
//! paper's; `Auto` chooses.
//!
//! # One product per step
//!
//! The next step needs `K U3` and `M V3` (and `K V3` when `2 beta != gamma`).
//! With `x = U3 - U1`, `f` the contact term of the solve, `M* x = r + E_c f`,
//! so `M x = (dt^2/2) (r + E_c f - 2 beta K x)`, and with eq. 43 one product
//! `q = K x` gives all three:
//!
//! ```text
//! K U3 = K U1 + q      M V3 = dt (r + E_c f - 2 beta q) - M V1 - E_c g      K V3 = (2/dt) q - K V1
//! ```
//!
//! (`g = D_c^T I` the impulses on the contact DOFs, `M M^-1 E_c g = E_c g`).
//! The products are recomputed every 64 steps, which bounds the round-off
//! of the updates.
//!
//! # The velocity jump, kept implicit
//!
//! For the trapezoidal rule (`2 beta = gamma`) with a consistent mass the
//! impulses' velocity jump `M^-1 D^T I` enters only `V3` (its coefficient
//! in `U3`, `dt (1 - gamma/(2 beta))`, is zero), and everything else a step
//! needs from the velocity is either `M V` (above) or its contact part. So
//! the velocity is kept as `V = W - M^-1 E_c p` with `p` on the contact
//! DOFs: `W3 = (2/dt) x - W1`, `p3 = g - p1`, the contact velocity is
//! `W_c - (M^-1)_cc p` and the kinetic energy `(W . M V - p . V_c) / 2`.
//! A step with impulses then needs no solve with `M`; `V` is formed only
//! when asked for ([`Integrator::velocity`]).
//!
//! # The impact correction (eqs. 62-67)
//!
//! After the first LCP, the pairs in contact `J_I` (`Pn > 0`) are split
//! into sticking `J_st` and slipping `J_sl` pairs, and the impulses solve
//!
//! ```text
//! (Wnn Phi + Wnt Psi)_j = -(Dn V1)_j - (2/dt) gap0_j     j in J_I     (eq. 65)
//! (Wtn Phi + Wtt Psi)_j = -(Dt V1)_j                     j in J_st    (eq. 66)
//! Psi_j = mu_j sgn(Pt_j) Phi_j                           j in J_sl    (eq. 67)
//! ```
//!
//! (zero for the other pairs); then the LCP is solved again with the new
//! right-hand side, and `U3`, `V3` follow. The system's factor is kept
//! across steps and corrected by low-rank updates when a few pairs change
//! class. As in the paper this is done
//! once per step. The paper's step 2 ("if Phi = Psi = 0, go to step 4") is
//! taken when the right-hand side of eqs. 65-67 is zero to the round-off of
//! the state, `1e3 eps (max |V1| + max |U1| / dt)` over the contact degrees
//! of freedom: in persistent contact the previous step made the normal
//! velocity of the pairs in contact vanish, and only round-off remains. Known properties of this literal scheme, kept because it
//! is the paper's method: eq. 65 has no sign condition on `Phi`, so when a
//! pair closes during a step (`gap0 > 0`) it may need a tensile impulse and
//! add energy; eq. 66 has no Coulomb bound on `Psi` when a slipping pair
//! turns to stick; and the first step of an impact is perfectly inelastic
//! at the contact row (Example 2's rebound velocity is about 0.092 m/s, not
//! 0.1). The energy the impulses change is reported at every step.

mod impulse;
mod operators;
mod step;

pub use step::{Integrator, IntegratorFailure, StepFailure, StepOutcome};

use crate::assembly::MassMatrix;

/// Re-exported from the numerics layer, where the factorizations live.
pub use crate::linalg::Factorization;

/// Errors in the integrator's parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntegratorError {
    /// `beta` or `gamma` outside the unconditionally stable range
    /// `2 beta >= gamma >= 1/2`, or not finite.
    #[error("integrator parameters beta = {beta}, gamma = {gamma} are outside the stable range 2 beta >= gamma >= 1/2")]
    UnstableParameters {
        /// The `beta` given.
        beta: f64,
        /// The `gamma` given.
        gamma: f64,
    },
    /// The time step is not a finite positive number.
    #[error("time step must be finite and positive, got {0}")]
    InvalidTimeStep(f64),
    /// An initial displacement or velocity whose length is not the number
    /// of free degrees of freedom.
    #[error(
        "the initial {what} has {found} values, the system has {expected} free degrees of freedom"
    )]
    StateLength {
        /// Which vector.
        what: &'static str,
        /// Its length.
        found: usize,
        /// The number of free degrees of freedom.
        expected: usize,
    },
}

/// Whether and how the velocity jumps of an impact are computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum ImpactCorrection {
    /// The paper's procedure: impulses from eqs. 65-67 after the first LCP,
    /// then one more LCP (solution procedure, steps 2-3).
    #[default]
    Paper,
    /// No impulses: one LCP per step (for comparison).
    None,
}

/// Parameters of the Kim–Kwak integrator.
///
/// ```
/// use contact2d::integrator::KimKwak;
/// let undamped = KimKwak::trapezoidal();
/// let damped = KimKwak::with_numerical_damping(0.6).unwrap();
/// assert!((damped.beta() - 0.3025).abs() < 1e-15); // (0.6 + 0.5)^2 / 4, rounded
/// let paper = KimKwak::new(0.3025, 0.6).unwrap();  // the paper's numbers, exactly
/// assert!(KimKwak::new(0.2, 0.5).is_err()); // 2 beta < gamma
/// # let _ = undamped;
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KimKwak {
    beta: f64,
    gamma: f64,
    impact_correction: ImpactCorrection,
    mass: MassMatrix,
    factorization: Factorization,
}

impl KimKwak {
    /// The scheme with the given `beta` and `gamma`; an error unless
    /// `2 beta >= gamma >= 1/2` (unconditional stability).
    pub fn new(beta: f64, gamma: f64) -> Result<KimKwak, IntegratorError> {
        let stable = beta.is_finite() && gamma.is_finite() && gamma >= 0.5 && 2.0 * beta >= gamma;
        if !stable {
            return Err(IntegratorError::UnstableParameters { beta, gamma });
        }
        Ok(KimKwak {
            beta,
            gamma,
            impact_correction: ImpactCorrection::default(),
            mass: MassMatrix::default(),
            factorization: Factorization::default(),
        })
    }

    /// `beta = 1/4`, `gamma = 1/2`: the trapezoidal rule, energy conserving
    /// without contact, no numerical damping.
    pub fn trapezoidal() -> KimKwak {
        KimKwak::new(0.25, 0.5).expect("the trapezoidal rule is stable")
    }

    /// Numerical damping `gamma > 1/2` with `beta = (gamma + 1/2)^2 / 4`
    /// (for `gamma = 0.6`: `beta = 0.3025`, the paper's damped run).
    pub fn with_numerical_damping(gamma: f64) -> Result<KimKwak, IntegratorError> {
        let beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
        KimKwak::new(beta, gamma)
    }

    /// Choose the impact correction (default: [`ImpactCorrection::Paper`]).
    pub fn impact_correction(mut self, correction: ImpactCorrection) -> KimKwak {
        self.impact_correction = correction;
        self
    }

    /// Choose consistent (default) or lumped mass.
    pub fn mass_matrix(mut self, mass: MassMatrix) -> KimKwak {
        self.mass = mass;
        self
    }

    /// Choose how `M*` and `M` are factored (default:
    /// [`Factorization::Auto`]). The results agree to round-off whatever
    /// the choice; only the cost differs.
    pub fn factorization(mut self, factorization: Factorization) -> KimKwak {
        self.factorization = factorization;
        self
    }

    /// `beta`.
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// `gamma`.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// The impact correction in use.
    pub fn correction(&self) -> ImpactCorrection {
        self.impact_correction
    }

    /// The mass matrix in use.
    pub fn mass(&self) -> MassMatrix {
        self.mass
    }

    /// The factorization asked for (the one chosen is
    /// [`Integrator::factorization`]).
    pub fn requested_factorization(&self) -> Factorization {
        self.factorization
    }

    /// Coefficient of `M^-1 D^T I` in the displacement update,
    /// `dt (1 - gamma / (2 beta))`.
    pub(crate) fn impulse_mass_coefficient(&self, dt: f64) -> f64 {
        dt * (1.0 - self.gamma / (2.0 * self.beta))
    }

    /// Coefficient of `M*^-1 D^T I` in the displacement update,
    /// `gamma / (beta dt)`.
    pub(crate) fn impulse_effective_coefficient(&self, dt: f64) -> f64 {
        self.gamma / (self.beta * dt)
    }
}

impl Default for KimKwak {
    fn default() -> Self {
        KimKwak::trapezoidal()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stable_range() {
        assert!(KimKwak::new(0.25, 0.5).is_ok());
        assert!(KimKwak::new(0.3025, 0.6).is_ok());
        assert!(KimKwak::new(0.25, 0.49).is_err());
        assert!(KimKwak::new(0.24, 0.5).is_err());
        assert!(KimKwak::new(f64::NAN, 0.5).is_err());
        assert!(KimKwak::new(0.25, f64::INFINITY).is_err());
        assert!(KimKwak::with_numerical_damping(0.4).is_err());
    }

    #[test]
    fn impulse_coefficients_reduce_for_trapezoidal() {
        let k = KimKwak::trapezoidal();
        assert_eq!(k.impulse_mass_coefficient(0.1), 0.0);
        assert_eq!(k.impulse_effective_coefficient(0.1), 20.0);
    }
}
