//! One time step of the Kim–Kwak scheme, the solution procedure's steps 1
//! to 4, put together from the parts that own their data: the state
//! ([`State`]), the operators ([`Operators`]), the free motion
//! ([`FreeMotion`]), the contact LCP ([`ActiveSet`]) and the impact
//! correction ([`ImpactLaws`]), each given the step's read-only data as
//! one [`StepContext`].

use std::cell::RefCell;

use faer::Mat;

use crate::assembly::SystemMatrices;
use crate::contact::ContactSet;
use crate::contact::ContactSolution;
use crate::lcp::{Lcp, LcpSolver};

use super::active_set::ActiveSet;
use super::context::StepContext;
use super::correction::{ImpactLaws, SavedImpactLaw};
use super::error::Failure;
use super::free_motion::FreeMotion;
use super::operators::{MassInverse, Operators};
use super::outcome::StepOutcome;
use super::state::{dot, SavedState, State};
use super::{Factorization, IntegratorError, KimKwak, RayleighDamping, StepError};

/// The Kim–Kwak integrator for one structure: factored `M*` and `M`, the
/// cached contact operators, the current state on the free degrees of
/// freedom, and every workspace a step needs, each in the part that uses
/// it.
#[derive(Debug)]
pub struct Integrator {
    /// Identifies this integrator among all, for the checkpoints of its
    /// state ([`Integrator::save`]).
    identity: u64,
    /// The [`ContactSet::identity`] of the set it was built with.
    contact_identity: u64,
    params: KimKwak,
    dt: f64,
    matrices: SystemMatrices,
    /// Energy of the prescribed displacements alone, `u_p^T K_pp u_p / 2`.
    prescribed_energy: f64,
    /// `M*`, `M^-1` and the contact operators; `None` for an integrator of
    /// static solves only ([`Integrator::static_only`]), which factors
    /// neither and cannot step.
    operators: Option<Operators>,
    state: State,
    free: FreeMotion,
    active_set: ActiveSet,
    /// Steps 2-3: the impact correction.
    impact: ImpactLaws,
    /// The report of the step being computed; swapped with the caller's
    /// on success, so that a failed step leaves the last good report as
    /// it leaves the state.
    scratch: StepOutcome,
    /// The end-of-step displacement over all degrees of freedom, for the
    /// check that it inverts no element: the prescribed values in place,
    /// and those of driven degrees of freedom as last set
    /// ([`Integrator::set_driven_displacement`]).
    deformed: Vec<f64>,
    /// Whether some degree of freedom is driven: the elastic energy of a
    /// step (with driven degrees of freedom at zero) then bounds nothing.
    driven: bool,
}

impl Integrator {
    /// Factor `M*` (and `M` for a consistent mass), compute the contact
    /// operators for the pairs of `contact` (whose geometry must have been
    /// updated once), and start from `displacement`, `velocity` (free
    /// degrees of freedom) at step 0.
    pub fn new(
        params: KimKwak,
        dt: f64,
        matrices: SystemMatrices,
        contact: &ContactSet,
        displacement: Vec<f64>,
        velocity: Vec<f64>,
    ) -> Result<Integrator, IntegratorError> {
        Integrator::new_with_damping(params, dt, matrices, None, contact, displacement, velocity)
    }

    /// As [`Integrator::new`], for `M U'' + C U' + K U = F + D^T P` with
    /// the Rayleigh damping `C` of `damping` (`None`, or `C = 0`: the
    /// undamped scheme, bit for bit). `M*` becomes
    /// `(2/dt^2) M + (2 gamma/dt) C + 2 beta K`, factored once as before;
    /// each step reports the damping forces' work
    /// ([`StepOutcome::damping_work`]). See `docs/theory.md`, section 3.
    /// The settings' high-frequency damping
    /// ([`KimKwak::with_high_frequency_damping`], on in
    /// [`KimKwak::default`]) is added to `C` as `ratio dt K`, here as in
    /// [`Integrator::new`].
    ///
    /// # Errors
    /// [`IntegratorError::InvalidSetting`] if that ratio is negative or
    /// not finite; as [`Integrator::new`], and
    /// [`IntegratorError::RayleighDampingLength`] if `damping` is not for
    /// `matrices`' free degrees of freedom.
    pub fn new_with_damping(
        params: KimKwak,
        dt: f64,
        matrices: SystemMatrices,
        damping: Option<&RayleighDamping>,
        contact: &ContactSet,
        displacement: Vec<f64>,
        velocity: Vec<f64>,
    ) -> Result<Integrator, IntegratorError> {
        if let Some(damping) = damping {
            let found = damping.mass_coefficients().len();
            if found != matrices.free_dof_count() {
                return Err(IntegratorError::RayleighDampingLength {
                    what: "free degrees of freedom",
                    found,
                    expected: matrices.free_dof_count(),
                });
            }
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(IntegratorError::InvalidTimeStep(dt));
        }
        let n = matrices.free_dof_count();
        // The scheme's own stiffness-proportional damping joins the
        // bodies' Rayleigh damping: one C, one M*, one reported work.
        let ratio = params.high_frequency_damping();
        if !(ratio.is_finite() && ratio >= 0.0) {
            return Err(IntegratorError::InvalidSetting {
                name: "high_frequency_damping",
                value: ratio,
                hint: "the ratio must be finite and non-negative (0: none; the default is 0.1)",
            });
        }
        let combined =
            (ratio > 0.0).then(|| RayleighDamping::with_added_stiffness(damping, ratio * dt, n));
        let damping = combined.as_ref().or(damping);
        for (what, found) in [
            ("initial displacement", displacement.len()),
            ("initial velocity", velocity.len()),
        ] {
            if found != n {
                return Err(IntegratorError::StateLength {
                    what,
                    found,
                    expected: n,
                });
            }
        }
        let operators = Operators::new(&params, dt, &matrices, contact, damping)?;
        let nc = contact.len();
        let m = operators.contact_dofs.len();
        let prescribed_energy = matrices.elastic_energy(&vec![0.0; n]);
        // The velocity is kept lazily for the trapezoidal rule with a
        // consistent mass: then nothing else in a step needs the full
        // velocity jump `M^-1 D^T I` of the impulses.
        // With damping, also for `gamma = 1/2` or without stiffness damping
        // (the coefficient of `M^-1 D^T I` in `U3` vanishes then too).
        let needs_stiffness_velocity = match &operators.damping {
            Some(damping) => damping.needs_stiffness_velocity(&params),
            None => params.needs_stiffness_velocity(),
        };
        let no_mass_term = operators
            .damping
            .as_ref()
            .is_none_or(|d| d.no_impulse_mass_term());
        // The lazy velocity is formed with M^-1: only for the consistent mass
        // (a lumped mass gives M V directly; a redistributed one is singular).
        let lazy = !needs_stiffness_velocity
            && no_mass_term
            && matrices.mass_kind() == crate::assembly::MassMatrix::Consistent;
        let damped = operators.damping.is_some();
        let mut state = State::new(
            displacement,
            velocity,
            m,
            lazy,
            needs_stiffness_velocity,
            damped,
        );
        state.exact_products(&matrices);
        let active_set = ActiveSet::new(nc, &operators.pairs.q)?;
        // Massless contact nodes (the redistributed mass) take no impulse.
        let massless = matrices.mass_kind() == crate::assembly::MassMatrix::Redistributed;
        let impact = ImpactLaws::new(nc, &operators.pairs.w, params.impact_correction(), massless)?;
        let mut deformed = vec![0.0; matrices.dofs().dof_count()];
        matrices.dofs().scatter(&vec![0.0; n], &mut deformed);
        Ok(Integrator {
            identity: next_identity(),
            contact_identity: contact.identity(),
            params,
            dt,
            prescribed_energy,
            state,
            free: FreeMotion::new(n, m, nc),
            active_set,
            impact,
            scratch: StepOutcome::with_pairs(nc),
            operators: Some(operators),
            matrices,
            deformed,
            driven: false,
        })
    }

    /// An integrator for static solves only: the state `displacement`,
    /// `velocity` (free degrees of freedom) at step 0 and time 0 on
    /// `matrices` (`K` and `M`, for the energies and the momentum), with
    /// no time step (its [`time_step`](Self::time_step) is 0), no `M*` and
    /// no factor of `M`: what a problem built without a time step keeps
    /// (`DynamicContactProblemBuilder::build`), whose set-up is then the
    /// assembly alone. [`step`](Self::step) refuses to step it
    /// ([`StepError::StaticOnly`]).
    ///
    /// # Errors
    /// [`IntegratorError::StateLength`] if a length differs from the
    /// number of free degrees of freedom.
    pub(crate) fn static_only(
        params: KimKwak,
        matrices: SystemMatrices,
        contact: &ContactSet,
        displacement: Vec<f64>,
        velocity: Vec<f64>,
    ) -> Result<Integrator, IntegratorError> {
        let n = matrices.free_dof_count();
        for (what, found) in [
            ("initial displacement", displacement.len()),
            ("initial velocity", velocity.len()),
        ] {
            if found != n {
                return Err(IntegratorError::StateLength {
                    what,
                    found,
                    expected: n,
                });
            }
        }
        let prescribed_energy = matrices.elastic_energy(&vec![0.0; n]);
        // No step, so no contact DOFs in the state, no lazy velocity and
        // no workspace of the free motion, the LCP or the impulses.
        let mut state = State::new(displacement, velocity, 0, false, false, false);
        state.exact_products(&matrices);
        let massless = matrices.mass_kind() == crate::assembly::MassMatrix::Redistributed;
        let none = Mat::<f64>::zeros(0, 0);
        let mut deformed = vec![0.0; matrices.dofs().dof_count()];
        matrices.dofs().scatter(&vec![0.0; n], &mut deformed);
        Ok(Integrator {
            identity: next_identity(),
            contact_identity: contact.identity(),
            params,
            dt: 0.0,
            prescribed_energy,
            state,
            free: FreeMotion::new(0, 0, 0),
            active_set: ActiveSet::new(0, &none)?,
            impact: ImpactLaws::new(0, &none, params.impact_correction(), massless)?,
            scratch: StepOutcome::with_pairs(contact.len()),
            operators: None,
            deformed,
            driven: false,
            matrices,
        })
    }

    /// Whether this integrator was built for static solves only (by a
    /// problem built without a time step): it has no time step and cannot
    /// [`step`](Self::step).
    pub fn is_static_only(&self) -> bool {
        self.operators.is_none()
    }

    /// The parameters.
    pub fn params(&self) -> &KimKwak {
        &self.params
    }

    /// The time step (0 for an integrator of static solves only,
    /// [`is_static_only`](Self::is_static_only)).
    pub fn time_step(&self) -> f64 {
        self.dt
    }

    /// Number of completed steps.
    pub fn step_count(&self) -> usize {
        self.state.step_count
    }

    /// Current time `n dt` (computed as a product, never accumulated).
    pub fn time(&self) -> f64 {
        self.state.step_count as f64 * self.dt
    }

    /// The assembled matrices.
    pub fn matrices(&self) -> &SystemMatrices {
        &self.matrices
    }

    /// Displacement of the free degrees of freedom.
    pub fn displacement(&self) -> &[f64] {
        &self.state.displacement
    }

    /// Velocity of the free degrees of freedom.
    ///
    /// With the trapezoidal rule (`2 beta = gamma`) and a consistent mass,
    /// the integrator keeps the velocity as `V = W - M^-1 E_c p`, where `p`
    /// (on the contact DOFs) collects the impulses since the last time `V`
    /// was formed: a step with impulses then costs no solve with `M`, since
    /// `M V`, the contact velocities and the kinetic energy follow from `W`,
    /// `p` and the block `(M^-1)_cc` (see the [module docs](super)). `V`
    /// itself is formed here, on the first call after such a step (one
    /// backward substitution with the factor of `M`, into storage kept for
    /// it), and kept until the next step.
    pub fn velocity(&self) -> &[f64] {
        match &self.operators {
            Some(operators) => self
                .state
                .velocity
                .get(&operators.mass_inverse, &operators.contact_dofs),
            // Without steps the velocity is never kept as `W`, `p`: it
            // needs no `M^-1`.
            None => self
                .state
                .velocity
                .get(&RefCell::new(MassInverse::Massless), &[]),
        }
    }

    /// Keep the velocity as `W`, `p` or form it at every step (for tests
    /// comparing the two; only before the first step).
    #[cfg(test)]
    pub(crate) fn set_lazy_velocity(&mut self, lazy: bool) {
        self.state.set_lazy_velocity(lazy);
    }

    /// Replace the state (free degrees of freedom) by the one after
    /// `step_count` steps; recomputes the products `K U` and `M V` (and
    /// `K V`) the next step needs.
    ///
    /// # Errors
    /// [`IntegratorError::StateLength`] if a length differs from the
    /// number of free degrees of freedom (nothing changes).
    pub fn set_state(
        &mut self,
        step_count: usize,
        displacement: &[f64],
        velocity: &[f64],
    ) -> Result<(), IntegratorError> {
        let n = self.state.displacement.len();
        for (what, found) in [
            ("displacement given to set_state", displacement.len()),
            ("velocity given to set_state", velocity.len()),
        ] {
            if found != n {
                return Err(IntegratorError::StateLength {
                    what,
                    found,
                    expected: n,
                });
            }
        }
        self.state
            .set(step_count, displacement, velocity, &self.matrices);
        Ok(())
    }

    /// Everything the next steps depend on besides the matrices, which
    /// never change: the state as the steps keep it (see
    /// [`SavedState`]), the pair filter's memory of the contact episode,
    /// the LCPs as last assembled with their warm starts, and the impulse
    /// system's kept factor. The contact operators `Q`, `W`, `H` are not
    /// saved: [`restore`](Self::restore) forms them again from the contact
    /// rows (the same sums, so the same values).
    pub(crate) fn save(&self) -> SavedIntegrator {
        SavedIntegrator {
            integrator: self.identity,
            state: self.state.save(),
            active_set: self.active_set.clone(),
            impact: self.impact.save(),
        }
    }

    /// Go back to `saved` (of this integrator: see
    /// [`SavedIntegrator::is_of`]), with `contact` the contact set as it
    /// was then (its rows are those the saved LCPs were assembled from).
    pub(crate) fn restore(&mut self, saved: &SavedIntegrator, contact: &ContactSet) {
        debug_assert!(saved.is_of(self));
        if self.state.restore(&saved.state) {
            // The velocity had been formed: form it again, as the next
            // step continues from it.
            self.velocity();
        }
        self.active_set.clone_from(&saved.active_set);
        self.impact.restore(&saved.impact);
        if let Some(operators) = &mut self.operators {
            operators.rebuild_for(contact, &self.params, self.dt);
        }
    }

    /// The last LCP solved (after a step with impulses, the second one),
    /// for example to record the sequence of a run or to replay one with
    /// another solver; `None` before the first LCP.
    pub fn last_lcp(&self) -> Option<&Lcp> {
        self.active_set.last_lcp()
    }

    /// `M V` of the current state (free degrees of freedom).
    pub fn mass_velocity(&self) -> &[f64] {
        &self.state.mass_velocity
    }

    /// Kinetic energy of the current state.
    pub fn kinetic_energy(&self) -> f64 {
        self.state.kinetic_energy()
    }

    /// Elastic energy of the current state (all degrees of freedom).
    pub fn elastic_energy(&self) -> f64 {
        self.elastic_energy_of(&self.state.displacement, &self.state.stiffness_displacement)
    }

    fn elastic_energy_of(&self, u: &[f64], ku: &[f64]) -> f64 {
        // 0.5 U^T K U over all DOFs = 0.5 u K_ff u + u K_fp u_p + 0.5 u_p K_pp u_p,
        // and the prescribed load is -K_fp u_p.
        0.5 * dot(u, ku) - dot(u, self.matrices.prescribed_load()) + self.prescribed_energy
    }

    /// The displacement at the end of the next step of a degree of freedom
    /// that the caller drives (`global_dof` in the numbering of the
    /// matrices' [`DofMap`](crate::assembly::DofMap), prescribed there, its
    /// value changing in time, like the DOFs of a
    /// [`Motion`](crate::problem::Motion)): the check that a step inverts
    /// no element reads it (otherwise a prescribed DOF counts with its
    /// value in the `DofMap`). Once any is set, every step checks every
    /// element: the energy screen (`DeformationCheck::energy_limit`)
    /// no longer applies.
    ///
    /// # Panics
    /// If `global_dof` is not a degree of freedom of the matrices.
    pub fn set_driven_displacement(&mut self, global_dof: usize, value: f64) {
        self.deformed[global_dof] = value;
        self.driven = true;
    }

    /// The factorization used for `M*` and `M` (`Sparse` or `Envelope`;
    /// [`KimKwak::factorization`] is the one asked for, and what this
    /// returns for an integrator of static solves only, which factors
    /// neither).
    pub fn factorization_used(&self) -> Factorization {
        match &self.operators {
            Some(operators) if operators.effective.is_envelope() => Factorization::Envelope,
            Some(_) => Factorization::Sparse,
            None => self.params.factorization(),
        }
    }

    /// Number of stored entries of the Cholesky factor of `M*` (0 for an
    /// integrator of static solves only, which has none).
    pub fn effective_factor_nnz(&self) -> usize {
        self.operators
            .as_ref()
            .map_or(0, |operators| operators.effective.factor_nnz())
    }

    /// Advance one step. `contact` holds the geometry at the start of the
    /// step (its [`ContactSet::update`] called on the current displacement;
    /// the contact operators are rebuilt when its
    /// [`rows_version`](ContactSet::rows_version) changed); `load_start`
    /// and `load_end` are the external loads `F(t_n)`, `F(t_n + dt)` on the
    /// free degrees of freedom.
    ///
    /// On success `outcome` holds the step's report. The step is computed
    /// into storage of the integrator's and exchanged with `outcome` at
    /// the end (pass the same `outcome` at every step, and no step
    /// allocates). On error nothing changes: the state, the step count and
    /// `outcome` (the last good step's report) are those before the call,
    /// and the step can be tried again (for example with another solver).
    ///
    /// # Errors
    /// [`StepError`]: the LCP could not be formed or solved, the solver
    /// returned something that is not a solution, the impulse system is
    /// singular, the new state is not finite, or it turns an element
    /// inside out ([`StepError::InvertedElement`]); [`StepError::LoadLength`]
    /// if a load vector's length is not the number of free degrees of
    /// freedom; [`StepError::ForeignContactSet`] if `contact` is not the
    /// set the integrator was built with (or a clone of it);
    /// [`StepError::StaticOnly`] if the integrator was built for static
    /// solves only.
    pub fn step(
        &mut self,
        contact: &ContactSet,
        load_start: &[f64],
        load_end: &[f64],
        solver: &mut dyn LcpSolver,
        outcome: &mut StepOutcome,
    ) -> Result<(), StepError> {
        let (step, time) = (self.state.step_count + 1, self.time());
        if self.operators.is_none() {
            return Err(StepError::StaticOnly { step, time });
        }
        if contact.identity() != self.contact_identity {
            return Err(StepError::ForeignContactSet {
                step,
                time,
                found: contact.identity(),
                expected: self.contact_identity,
            });
        }
        let expected = self.state.displacement.len();
        for (which, found) in [("start", load_start.len()), ("end", load_end.len())] {
            if found != expected {
                return Err(StepError::LoadLength {
                    step,
                    time,
                    which,
                    found,
                    expected,
                });
            }
        }
        // The time at the end of the step (step count times dt) must exist:
        // a huge time step overflows it after a step or two.
        let end_time = (step as f64) * self.dt;
        if !end_time.is_finite() {
            return Err(StepError::NonFiniteState {
                step,
                time,
                quantity: "the time at the end of the step",
                value: end_time,
                entry: None,
            });
        }
        // Taken out for the step, so that the procedure borrows them apart
        // from the rest (a move of the struct, no allocation).
        let Some(mut operators) = self.operators.take() else {
            return Err(StepError::StaticOnly { step, time });
        };
        let mut scratch = std::mem::take(&mut self.scratch);
        let result = self.solution_procedure(
            &mut operators,
            contact,
            [load_start, load_end],
            solver,
            &mut scratch,
        );
        self.operators = Some(operators);
        if result.is_ok() {
            std::mem::swap(outcome, &mut scratch);
        }
        self.scratch = scratch;
        result.map_err(|failure| failure.at(step, time))
    }

    /// The solution procedure of the paper, steps 1 to 4, then the products
    /// and energies of the end of the step (`loads`: `F(t_n)`,
    /// `F(t_n + dt)`).
    fn solution_procedure(
        &mut self,
        operators: &mut Operators,
        contact: &ContactSet,
        loads: [&[f64]; 2],
        solver: &mut dyn LcpSolver,
        outcome: &mut StepOutcome,
    ) -> Result<(), Failure> {
        outcome.start(contact.len());
        self.state.settle_velocity();
        if operators.update(contact, &self.params, self.dt) {
            self.active_set.matrix_changed();
            self.impact.matrix_changed();
            outcome.operators_rebuilt = true;
        }
        let Integrator {
            params,
            dt,
            matrices,
            state,
            free,
            active_set,
            impact,
            ..
        } = self;
        let Operators {
            effective,
            mass_inverse,
            contact_dofs,
            blocks,
            pairs,
            damping,
            ..
        } = operators;
        let ctx = StepContext {
            contact,
            params,
            dt: *dt,
            damping: damping.as_ref(),
            contact_dofs,
            pairs,
        };

        // Step 1: the free motion, and the LCP of the contact forces.
        let half = free.solve(&ctx, state, matrices, loads, effective);
        if contact.is_empty() {
            outcome.contact.copy_from(&ContactSolution::default());
        } else {
            free.at_pairs(&ctx, &half, &blocks.mass, state);
            active_set.solve_first(&ctx, [&free.rn, &free.rt], solver, outcome)?;
            // Steps 2-3: the impulses and the second LCP.
            impact.correct(&ctx, active_set, free, &state.displacement, solver, outcome)?;
        }
        outcome.contact_totals(contact, *dt);

        // Step 4: U3 and V3, and the products the next step needs.
        let any_impulse = state.advance(&ctx, outcome, half, mass_inverse.get_mut());
        state.next_products(&ctx, matrices, &free.rhs, any_impulse);

        self.finish_report(operators, contact, any_impulse, outcome)?;
        self.state.commit();
        self.active_set.record_closed(&outcome.contact.status);
        Ok(())
    }

    /// The energies and works of the end of the step into `outcome`, and
    /// the check that the new state is finite.
    fn finish_report(
        &mut self,
        operators: &Operators,
        contact: &ContactSet,
        any_impulse: bool,
        outcome: &mut StepOutcome,
    ) -> Result<(), Failure> {
        let ctx = StepContext {
            contact,
            params: &self.params,
            dt: self.dt,
            damping: operators.damping.as_ref(),
            contact_dofs: &operators.contact_dofs,
            pairs: &operators.pairs,
        };
        outcome.kinetic_energy = self
            .state
            .next_kinetic_energy(ctx.contact_dofs, &operators.blocks.mass);
        let (u3, ku3) = self.state.next_displacement();
        outcome.elastic_energy = self.elastic_energy_of(u3, ku3);
        outcome.external_work = dot(&self.free.load_star, &self.state.increment);
        outcome.contact_work = self.state.contact_work(&ctx, outcome);
        outcome.damping_work = match ctx.damping {
            Some(damping) => self.state.damping_work(&ctx, damping, any_impulse),
            None => 0.0,
        };
        // A non-finite entry of U3 or V3 makes a dot product with it
        // non-finite (`inf * 0` is NaN), so these sums check the whole
        // new state at no cost of its own; a state whose energy overflows
        // is refused too.
        for (quantity, value) in [
            ("the kinetic energy", outcome.kinetic_energy),
            ("the elastic energy", outcome.elastic_energy),
            ("the work of the loads", outcome.external_work),
            ("the work of the contact forces", outcome.contact_work),
            ("the work of the damping forces", outcome.damping_work),
            (
                "the energy change of the impulses",
                outcome.impulse_energy_change,
            ),
        ] {
            if !value.is_finite() {
                return Err(Failure::NonFiniteState {
                    quantity,
                    value,
                    entry: self.state.first_non_finite(),
                });
            }
        }
        self.check_deformation(outcome.elastic_energy)
    }

    /// Refuse an end-of-step displacement that turns an element inside
    /// out. Free when the step's elastic energy proves that none can be
    /// ([`DeformationCheck::energy_limit`](crate::assembly::DeformationCheck::energy_limit)),
    /// else one pass over the elements.
    fn check_deformation(&mut self, elastic_energy: f64) -> Result<(), Failure> {
        let check = self.matrices.deformation();
        if !self.driven && elastic_energy < check.energy_limit() {
            return Ok(());
        }
        let (u3, _) = self.state.next_displacement();
        let dofs = self.matrices.dofs();
        for (free, &value) in u3.iter().enumerate() {
            self.deformed[dofs.global_of_free(free)] = value;
        }
        match check.first_inversion(&self.deformed) {
            Some(inverted) => Err(Failure::InvertedElement(inverted)),
            None => Ok(()),
        }
    }
}

/// A value never handed out before, for [`Integrator`]'s identity.
fn next_identity() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// What [`Integrator::save`] saves.
#[derive(Clone, Debug)]
pub(crate) struct SavedIntegrator {
    /// The identity of the integrator saved.
    integrator: u64,
    state: SavedState,
    active_set: ActiveSet,
    impact: SavedImpactLaw,
}

impl SavedIntegrator {
    /// Whether this is a state of `integrator`.
    pub(crate) fn is_of(&self, integrator: &Integrator) -> bool {
        self.integrator == integrator.identity
    }

    /// The step count saved.
    pub(crate) fn step_count(&self) -> usize {
        self.state.step_count()
    }
}
