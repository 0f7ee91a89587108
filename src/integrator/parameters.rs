//! The integrator's settings: the scheme's `beta` and `gamma`, the impact
//! correction, the mass matrix, the factorization, and how the contact LCP
//! is solved (warm starts, the pair filter).

use crate::assembly::MassMatrix;
/// Re-exported from the numerics layer, where the factorizations live.
pub use crate::linalg::Factorization;

use super::IntegratorError;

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
    /// The complementarity impact law: the impulses of the pairs in
    /// contact after the first LCP solved as a frictional LCP (eq. 61's
    /// form) on the impulse operator `W = D M^-1 D^T`: `Phi >= 0`
    /// complementary to `Dn V1+ + (2/dt) max(gap0, 0)` (the quantity the
    /// paper's eq. 65 sets to zero), `|Psi| <= mu Phi` with stick/slip
    /// complementarity on `Dt V1+`. It never pulls and never adds kinetic
    /// energy (`docs/theory.md`); then the second LCP, as for
    /// [`Paper`](Self::Paper).
    ///
    /// The impulse LCP is always solved by a [`Lemke`](crate::lcp::Lemke)
    /// of its own with the default settings, whatever solver was given to
    /// [`DynamicContactProblemBuilder::solver`](crate::problem::DynamicContactProblemBuilder::solver)
    /// or to [`Integrator::step`](super::Integrator::step) (which solves
    /// the contact LCPs): the impulse LCP is small and Lemke's method is
    /// exact, and the step's solver keeps what it derived from the contact
    /// LCP's matrix.
    Complementarity,
}

/// Parameters of the Kim–Kwak integrator.
///
/// ```
/// use contact2d::integrator::{ImpactCorrection, KimKwak};
/// let undamped = KimKwak::trapezoidal();
/// let damped = KimKwak::numerically_damped(0.6).unwrap();
/// assert!((damped.beta() - 0.3025).abs() < 1e-15); // (0.6 + 0.5)^2 / 4, rounded
/// let paper = KimKwak::new(0.3025, 0.6).unwrap();  // the paper's numbers, exactly
/// assert!(KimKwak::new(0.2, 0.5).is_err()); // 2 beta < gamma
/// let cold = undamped.with_warm_start(false).with_impact_correction(ImpactCorrection::None);
/// assert!(!cold.warm_start() && cold.pair_filter());
/// # let _ = paper;
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KimKwak {
    beta: f64,
    gamma: f64,
    impact_correction: ImpactCorrection,
    mass_matrix: MassMatrix,
    factorization: Factorization,
    warm_start: bool,
    pair_filter: bool,
    high_frequency_damping: f64,
    persistent_contact_impulses: bool,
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
            mass_matrix: MassMatrix::default(),
            factorization: Factorization::default(),
            warm_start: true,
            pair_filter: true,
            high_frequency_damping: 0.0,
            persistent_contact_impulses: true,
        })
    }

    /// `beta = 1/4`, `gamma = 1/2`: the trapezoidal rule, energy conserving
    /// without contact, no numerical damping.
    pub fn trapezoidal() -> KimKwak {
        KimKwak::new(0.25, 0.5).expect("the trapezoidal rule is stable")
    }

    /// Numerical damping `gamma > 1/2` with `beta = (gamma + 1/2)^2 / 4`
    /// (for `gamma = 0.6`: `beta = 0.3025`, the paper's damped run).
    pub fn numerically_damped(gamma: f64) -> Result<KimKwak, IntegratorError> {
        let beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
        KimKwak::new(beta, gamma)
    }

    /// Renamed [`numerically_damped`](Self::numerically_damped): it is a
    /// constructor, not a setting.
    #[deprecated(since = "0.2.0", note = "renamed `numerically_damped`")]
    pub fn with_numerical_damping(gamma: f64) -> Result<KimKwak, IntegratorError> {
        KimKwak::numerically_damped(gamma)
    }

    /// Choose the impact correction (default: [`ImpactCorrection::Paper`]).
    pub fn with_impact_correction(mut self, correction: ImpactCorrection) -> KimKwak {
        self.impact_correction = correction;
        self
    }

    /// Choose consistent (default), lumped or redistributed mass. With
    /// [`MassMatrix::Redistributed`] the contact nodes carry no mass and
    /// the impact correction is skipped, whatever
    /// [`with_impact_correction`](Self::with_impact_correction) chose (an
    /// impulse on a massless node is the limit of zero impulse).
    pub fn with_mass_matrix(mut self, mass_matrix: MassMatrix) -> KimKwak {
        self.mass_matrix = mass_matrix;
        self
    }

    /// Choose how `M*` and `M` are factored (default:
    /// [`Factorization::Auto`]). The results agree to round-off whatever
    /// the choice; only the cost differs.
    pub fn with_factorization(mut self, factorization: Factorization) -> KimKwak {
        self.factorization = factorization;
        self
    }

    /// Warm-start each step's LCP from the previous step's solution
    /// (default `true`). Where the LCP has a unique solution this changes
    /// nothing but the cost. (The second LCP of a step with impulses
    /// always starts from the first one's solution.)
    pub fn with_warm_start(mut self, warm_start: bool) -> KimKwak {
        self.warm_start = warm_start;
        self
    }

    /// Solve each step's LCP only for the pairs that can close (default
    /// `true`).
    ///
    /// A pair enters the LCP if its gap at the end of the step without any
    /// contact force, `Rn_j`, is not positive, or if it was closed at the
    /// end of the previous step; while some pair can close, the pairs of the
    /// previous step's LCP stay in it, so that its matrix (and the solver's
    /// factorization) does not change as pairs at the edge of the contact
    /// open and close. After the solve, every other pair's
    /// end-of-step gap under the computed forces is checked; a pair that
    /// would penetrate is added and the LCP solved again. The result is
    /// therefore a solution of the LCP over all pairs (the excluded pairs
    /// get `Pn = Pt = 0` and their true `gap3`, `slip3`): the filter
    /// changes the cost, not the results.
    pub fn with_pair_filter(mut self, pair_filter: bool) -> KimKwak {
        self.pair_filter = pair_filter;
        self
    }

    /// Stiffness-proportional damping `C = ratio dt K` on every body, on
    /// top of any Rayleigh damping of its own (default of
    /// [`KimKwak::default`]: [`DEFAULT_HIGH_FREQUENCY_DAMPING`]; 0 for
    /// [`new`](Self::new), [`trapezoidal`](Self::trapezoidal) and
    /// [`numerically_damped`](Self::numerically_damped)).
    ///
    /// A mode of frequency `omega` gets the damping ratio
    /// `ratio omega dt / 2`: with `ratio = 0.1`, 1.6 % at 20 steps per
    /// period, 0.3 % at 100, so that the modes the time step cannot
    /// resolve (which the undamped trapezoidal rule keeps forever, and
    /// which make contacts chatter open and shut) die out in a few steps,
    /// while rigid-body motion and quasi-static deformation are untouched
    /// (`K` does not see them) and the rule stays second-order accurate
    /// for every fixed `C`. Its work is reported with the other damping
    /// forces' ([`StepOutcome::damping_work`](super::StepOutcome::damping_work)),
    /// so the energy balance closes. Checked when the integrator is built:
    /// a ratio that is negative or not finite is refused
    /// ([`IntegratorError::InvalidSetting`]). See `docs/theory.md`,
    /// "Chatter, creep and the defaults".
    pub fn with_high_frequency_damping(mut self, ratio: f64) -> KimKwak {
        self.high_frequency_damping = ratio;
        self
    }

    /// Whether a step in which no pair closes still computes the impact
    /// correction of the pairs in persistent contact (`true` for
    /// [`new`](Self::new), [`trapezoidal`](Self::trapezoidal) and
    /// [`numerically_damped`](Self::numerically_damped): the paper's
    /// procedure; `false` for [`KimKwak::default`]).
    ///
    /// With `false`, the correction (steps 2-3) runs only in a step where
    /// some pair that was open at the end of the previous step is in
    /// contact after the first LCP, i.e. at an impact; a step whose pairs
    /// all stay closed (or open) solves one LCP. In persistent contact the
    /// paper's correction only answers the normal velocity that the
    /// moving rows (sliding surfaces) and the trapezoidal rule leave at
    /// the pairs, with impulses that can pull and add energy
    /// (`docs/theory.md`, "Chatter, creep and the defaults").
    pub fn with_persistent_contact_impulses(mut self, persistent: bool) -> KimKwak {
        self.persistent_contact_impulses = persistent;
        self
    }

    /// The ratio of the stiffness-proportional damping `C = ratio dt K`
    /// (see [`with_high_frequency_damping`](Self::with_high_frequency_damping)).
    pub fn high_frequency_damping(&self) -> f64 {
        self.high_frequency_damping
    }

    /// Whether steps without a closing pair compute the impact correction
    /// (see [`with_persistent_contact_impulses`](Self::with_persistent_contact_impulses)).
    pub fn persistent_contact_impulses(&self) -> bool {
        self.persistent_contact_impulses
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
    pub fn impact_correction(&self) -> ImpactCorrection {
        self.impact_correction
    }

    /// The mass matrix in use.
    pub fn mass_matrix(&self) -> MassMatrix {
        self.mass_matrix
    }

    /// The factorization asked for (the one chosen is
    /// [`Integrator::factorization_used`](super::Integrator::factorization_used)).
    pub fn factorization(&self) -> Factorization {
        self.factorization
    }

    /// Whether each step's LCP is warm-started (see
    /// [`with_warm_start`](Self::with_warm_start)).
    pub fn warm_start(&self) -> bool {
        self.warm_start
    }

    /// Whether only the pairs that can close enter the LCP (see
    /// [`with_pair_filter`](Self::with_pair_filter)).
    pub fn pair_filter(&self) -> bool {
        self.pair_filter
    }

    /// Whether the right-hand side has a `K V1` term, `dt (2 beta - gamma)`
    /// (so that `K V` must be kept).
    pub(crate) fn needs_stiffness_velocity(&self) -> bool {
        2.0 * self.beta != self.gamma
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

/// The ratio of [`KimKwak::default`]'s stiffness-proportional damping
/// `C = ratio dt K` (see [`KimKwak::with_high_frequency_damping`]).
pub const DEFAULT_HIGH_FREQUENCY_DAMPING: f64 = 0.1;

/// The settings that serve users (the builder's): the trapezoidal rule
/// with
/// [`with_high_frequency_damping`](KimKwak::with_high_frequency_damping)`(`[`DEFAULT_HIGH_FREQUENCY_DAMPING`]`)`,
/// the [`ImpactCorrection::Complementarity`] law and no impact correction
/// in steps where no pair closes
/// ([`with_persistent_contact_impulses`](KimKwak::with_persistent_contact_impulses)`(false)`):
/// bodies come to rest after an impact where they should, and no impulse
/// adds energy. [`KimKwak::trapezoidal`] is the paper's scheme, exactly.
///
/// ```
/// use contact2d::integrator::{ImpactCorrection, KimKwak};
/// let default = KimKwak::default();
/// assert_eq!((default.beta(), default.gamma()), (0.25, 0.5));
/// assert_eq!(default.high_frequency_damping(), 0.1);
/// assert_eq!(default.impact_correction(), ImpactCorrection::Complementarity);
/// assert!(!default.persistent_contact_impulses());
/// let paper = KimKwak::trapezoidal();
/// assert_eq!(paper.high_frequency_damping(), 0.0);
/// assert_eq!(paper.impact_correction(), ImpactCorrection::Paper);
/// assert!(paper.persistent_contact_impulses());
/// ```
impl Default for KimKwak {
    fn default() -> Self {
        KimKwak::trapezoidal()
            .with_high_frequency_damping(DEFAULT_HIGH_FREQUENCY_DAMPING)
            .with_impact_correction(ImpactCorrection::Complementarity)
            .with_persistent_contact_impulses(false)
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
        assert!(KimKwak::numerically_damped(0.4).is_err());
    }

    #[test]
    fn impulse_coefficients_reduce_for_trapezoidal() {
        let k = KimKwak::trapezoidal();
        assert_eq!(k.impulse_mass_coefficient(0.1), 0.0);
        assert_eq!(k.impulse_effective_coefficient(0.1), 20.0);
    }
}
