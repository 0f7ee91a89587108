//! A running simulation: the type, its construction and its stepping;
//! checkpoints (`checkpoint`), what it tells of its state (`queries`), the
//! requests it refuses (`error`).

mod checkpoint;
mod deformation;
mod error;
mod queries;
pub(in crate::problem) mod statics;

pub use checkpoint::Checkpoint;
pub use error::SimulationError;

use std::cell::OnceCell;

use crate::assembly::DofMap;
use crate::contact::ContactSet;
use crate::integrator::{FormedOnRequest, Integrator, StepError, StepOutcome};
use crate::lcp::LcpSolver;
use crate::Error;

use super::reactions::ReactionRows;
use super::results::BodyMass;
use super::{Body, Energies, InitialAdjustment, LoadFunction, Observation};

/// Where a non-finite load value was found: `(global DOF, value)`.
pub(super) struct NonFiniteLoadValue(pub(super) usize, pub(super) f64);

use super::loads::CompiledLoad;
use super::motion::MotionDriver;

/// A simulation built by [`DynamicContactProblem::builder`](super::DynamicContactProblem::builder).
pub struct Simulation {
    pub(super) bodies: Vec<Body>,
    pub(super) dof_map: DofMap,
    pub(super) contact: ContactSet,
    pub(super) integrator: Integrator,
    pub(super) solver: Box<dyn LcpSolver>,
    loads: Vec<LoadFunction>,
    /// The loads of [`Body::with_load`] and gravity: `g_k(t) f_k`.
    compiled: Vec<CompiledLoad>,
    motion: Option<MotionDriver>,
    pub(super) displacement: Vec<f64>,
    /// The velocity of all DOFs, formed from the integrator's on the first
    /// request after a step (it may cost a solve with `M`; see
    /// [`Integrator::velocity`]).
    pub(super) velocity: FormedOnRequest,
    pub(super) load_all: Vec<f64>,
    pub(super) load_start: Vec<f64>,
    pub(super) load_end: Vec<f64>,
    pub(super) outcome: StepOutcome,
    pub(super) energies: Energies,
    pub(super) initial_energy: f64,
    /// Per-body nodal masses and mass matrices, for the per-body results:
    /// formed on the first per-body query ([`Simulation::body_masses`]),
    /// since their assembly costs a tenth of a large model's set-up and
    /// neither a step nor a static solve needs them.
    body_masses: OnceCell<Vec<BodyMass>>,
    /// The nodes the builder moved onto their counterparts.
    pub(super) initial_adjustments: Vec<super::InitialAdjustment>,
    /// The builder's contact request of every pair, and each request's
    /// kind (its builder method).
    pub(super) request_of_pair: Vec<usize>,
    pub(super) request_kinds: Vec<&'static str>,
    /// The rows of `K` on the prescribed DOFs, for the reactions.
    pub(super) reaction_rows: ReactionRows,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("step", &self.step_count())
            .field("time", &self.time())
            .field("bodies", &self.bodies.len())
            .field("pairs", &self.contact.len())
            .field("dofs", &self.dof_map.dof_count())
            .field("solver", &self.solver)
            .finish()
    }
}

/// What the builder made a simulation from, at `t = 0`.
pub(in crate::problem) struct SimulationParts {
    pub(in crate::problem) bodies: Vec<Body>,
    pub(in crate::problem) dof_map: DofMap,
    pub(in crate::problem) contact: ContactSet,
    pub(in crate::problem) integrator: Integrator,
    pub(in crate::problem) solver: Box<dyn LcpSolver>,
    /// The builder's load functions.
    pub(in crate::problem) loads: Vec<LoadFunction>,
    /// The bodies' loads and gravity, compiled.
    pub(in crate::problem) compiled: Vec<CompiledLoad>,
    pub(in crate::problem) motion: Option<MotionDriver>,
    /// The displacement and velocity over all DOFs.
    pub(in crate::problem) displacement: Vec<f64>,
    pub(in crate::problem) velocity: Vec<f64>,
    pub(in crate::problem) initial_adjustments: Vec<InitialAdjustment>,
    /// The builder's contact request of every pair, and the kind (builder
    /// method) of every request.
    pub(in crate::problem) request_of_pair: Vec<usize>,
    pub(in crate::problem) request_kinds: Vec<&'static str>,
}

impl Simulation {
    pub(in crate::problem) fn new(parts: SimulationParts) -> Result<Simulation, Error> {
        let SimulationParts {
            bodies,
            dof_map,
            contact,
            integrator,
            solver,
            loads,
            compiled,
            motion,
            displacement,
            velocity,
            initial_adjustments,
            request_of_pair,
            request_kinds,
        } = parts;
        let mut contact = contact;
        let tributary =
            super::contact_results::tributary_lengths(&bodies, &contact, &request_of_pair);
        contact.set_contact_lengths(|b| bodies[b].material().thickness(), &tributary);
        let reaction_rows = ReactionRows::new(&bodies, &dof_map);
        let mut solver = solver;
        // The largest LCP: three unknowns per pair.
        solver.reserve(3 * contact.len());
        let n_all = dof_map.dof_count();
        let n_free = dof_map.free_dof_count();
        let pairs = contact.len();
        let mut simulation = Simulation {
            bodies,
            dof_map,
            contact,
            integrator,
            solver,
            loads,
            compiled,
            motion,
            displacement,
            velocity: FormedOnRequest::formed(velocity),
            load_all: vec![0.0; n_all],
            load_start: vec![0.0; n_free],
            load_end: vec![0.0; n_free],
            outcome: StepOutcome::default(),
            energies: Energies::default(),
            initial_energy: 0.0,
            body_masses: OnceCell::new(),
            initial_adjustments,
            request_of_pair,
            request_kinds,
            reaction_rows,
        };
        if let Err(NonFiniteLoadValue(dof, value)) = simulation.evaluate_loads(0.0, true) {
            let (body, node, component) = simulation.locate(dof);
            return Err(SimulationError::NonFiniteInitialLoad {
                body,
                node,
                component,
                dof,
                value,
            }
            .into());
        }
        simulation.energies.kinetic = simulation.integrator.kinetic_energy();
        simulation.energies.elastic = simulation.integrator.elastic_energy();
        if let Some(motion) = &simulation.motion {
            let integrator = &simulation.integrator;
            let (elastic, kinetic) =
                motion.energy_terms(integrator.displacement(), integrator.velocity());
            simulation.energies.elastic += elastic;
            simulation.energies.kinetic += kinetic;
        }
        simulation.initial_energy = simulation.energies.total();
        simulation.energies.initial = simulation.initial_energy;
        if !simulation.initial_energy.is_finite()
            || !simulation.momentum().iter().all(|v| v.is_finite())
        {
            return Err(SimulationError::NonFiniteInitialEnergy {
                kinetic: simulation.energies.kinetic,
                elastic: simulation.energies.elastic,
            }
            .into());
        }
        // The state at t = 0: every pair open, no force, the initial gaps.
        let c = &mut simulation.outcome;
        c.contact.normal_force = vec![0.0; pairs];
        c.contact.tangential_force = vec![0.0; pairs];
        c.contact.slip = vec![0.0; pairs];
        c.contact.gap = simulation.contact.gap0().to_vec();
        c.contact.status = vec![crate::contact::PairStatus::Open; pairs];
        c.normal_impulse = vec![0.0; pairs];
        c.tangential_impulse = vec![0.0; pairs];
        c.total_normal_force = vec![0.0; pairs];
        c.total_tangential_force = vec![0.0; pairs];
        c.contact_pressure = vec![0.0; pairs];
        c.contact_shear = vec![0.0; pairs];
        c.kinetic_energy = simulation.energies.kinetic;
        c.elastic_energy = simulation.energies.elastic;
        Ok(simulation)
    }

    /// The per-body masses, formed on the first call from the bodies and
    /// the integrator's kind of mass matrix (and massless nodes).
    pub(super) fn body_masses(&self) -> &[BodyMass] {
        self.body_masses.get_or_init(|| {
            let mass_kind = self.integrator.params().mass_matrix();
            let massless = self.integrator.matrices().massless_nodes();
            self.bodies
                .iter()
                .enumerate()
                .map(|(i, b)| BodyMass::new(b, mass_kind, massless.map(|m| m[i].as_slice())))
                .collect()
        })
    }

    /// Evaluate the loads at `t` into `load_start` (if `start`) or
    /// `load_end`; the first value that is not finite is an error (and the
    /// target keeps its values).
    pub(super) fn evaluate_loads(&mut self, t: f64, start: bool) -> Result<(), NonFiniteLoadValue> {
        let target = if start {
            &mut self.load_start
        } else {
            &mut self.load_end
        };
        if self.loads.is_empty() && self.compiled.is_empty() {
            return Ok(());
        }
        self.load_all.iter_mut().for_each(|x| *x = 0.0);
        for load in &mut self.loads {
            load(t, &mut self.load_all);
        }
        for load in &self.compiled {
            // A non-finite time function makes its forces non-finite: the
            // check below finds them.
            let scale = load.time.value(t);
            for &(dof, force) in &load.forces {
                self.load_all[dof] += scale * force;
            }
        }
        if let Some(dof) = self.load_all.iter().position(|x| !x.is_finite()) {
            return Err(NonFiniteLoadValue(dof, self.load_all[dof]));
        }
        self.dof_map.gather(&self.load_all, target);
        Ok(())
    }

    /// `(body, node, component)` of a global degree of freedom.
    fn locate(&self, dof: usize) -> (usize, usize, usize) {
        let body = (0..self.bodies.len())
            .find(|&b| self.dof_map.body_dof_range(b).contains(&dof))
            .unwrap_or(0);
        let local = dof - self.dof_map.body_dof_range(body).start;
        (body, local / 2, local % 2)
    }

    /// Whether the problem was built without a time step, for static solves
    /// only ([`DynamicContactProblemBuilder::build`](super::DynamicContactProblemBuilder::build)):
    /// then [`step`](Self::step) and [`run_until`](Self::run_until) are
    /// refused, and [`time_step`](Self::time_step) is 0.
    pub fn is_static_only(&self) -> bool {
        self.integrator.is_static_only()
    }

    /// Advance one time step and return its report (also
    /// [`last_step`](Self::last_step)).
    ///
    /// # Errors
    /// [`SimulationError::StaticOnly`] if the problem was built without a
    /// time step (for static solves only; nothing changes);
    /// [`Error::Step`] with a [`StepError`] that names the step (its number
    /// and start time) and what failed: an LCP the solver could not solve
    /// (the LCP is attached, [`StepError::lcp`], so that it can be written
    /// with [`write_lcp_json`](crate::lcp::write_lcp_json) and replayed), a
    /// solver that returned something other than a solution, a singular
    /// impulse system, a load that is not finite (with the body, node and
    /// component), a new state that is not finite (the first
    /// non-finite entry's body, node and component when there is one), or
    /// one that turns an element inside out
    /// ([`StepError::InvertedElement`]: the body, the element and the
    /// likely cause, such as loads in the wrong units).
    ///
    /// A failed step changes nothing: the step count, the time, the
    /// displacement and velocity, the energies and works, the
    /// [`last_step`](Self::last_step) report (of the last good step) and
    /// the loads at the current time are those before the call. So after
    /// an error one can read the last good state, write it out, and
    /// continue: try the step again with the same settings (it fails the
    /// same way), or [`restore`](Self::restore) a [`Checkpoint`] taken
    /// earlier and go on from there (a run continued from a checkpoint is
    /// the same, bit for bit, as one that never failed).
    pub fn step(&mut self) -> Result<&StepOutcome, Error> {
        if self.is_static_only() {
            return Err(SimulationError::StaticOnly { request: "step" }.into());
        }
        let t_start = self.time();
        let t_end = (self.step_count() + 1) as f64 * self.integrator.time_step();
        if let Err(NonFiniteLoadValue(dof, value)) = self.evaluate_loads(t_end, false) {
            let (body, node, component) = self.locate(dof);
            return Err(StepError::NonFiniteLoad {
                step: self.step_count() + 1,
                time: self.time(),
                load_time: t_end,
                body,
                node,
                component,
                dof,
                value,
            }
            .into());
        }
        if let Some(motion) = &mut self.motion {
            if let Err((dof, value)) =
                motion.prepare(t_start, t_end, self.integrator.params(), &self.load_end)
            {
                let (body, node, component) = self.locate(dof);
                return Err(StepError::NonFiniteMotion {
                    step: self.step_count() + 1,
                    time: t_start,
                    motion_time: t_end,
                    body,
                    node,
                    component,
                    value,
                }
                .into());
            }
            motion.drive(&mut self.integrator);
            motion
                .u_prev
                .copy_from_slice(self.integrator.displacement());
            motion.v_prev.copy_from_slice(self.integrator.velocity());
        }
        // The integrator rebuilds its contact operators if the rows changed
        // (it compares their version).
        self.contact.update(&self.displacement);
        // On error nothing was committed: the contact geometry is that of
        // the current state, the integrator kept its state and the last
        // good report, and the motion driver only commits in `finish`.
        let load_end = match &self.motion {
            Some(motion) => &motion.pass_end,
            None => &self.load_end,
        };
        if let Err(mut error) = self.integrator.step(
            &self.contact,
            &self.load_start,
            load_end,
            self.solver.as_mut(),
            &mut self.outcome,
        ) {
            if let StepError::NonFiniteState {
                entry: Some(entry), ..
            } = &mut error
            {
                entry.node = Some(self.locate(self.dof_map.global_of_free(entry.free_dof)));
            }
            return Err(error.into());
        }
        if let Some(motion) = &mut self.motion {
            self.energies.prescribed_work += motion.finish(
                &self.integrator,
                &self.load_start,
                &self.load_end,
                &mut self.outcome,
            );
        }
        std::mem::swap(&mut self.load_start, &mut self.load_end);
        self.dof_map
            .scatter(self.integrator.displacement(), &mut self.displacement);
        if let Some(motion) = &self.motion {
            motion.write(&motion.u, &mut self.displacement);
        }
        // The state changed: the velocity is formed again when asked for.
        self.velocity.forget();
        let o = &self.outcome;
        self.energies.kinetic = o.kinetic_energy;
        self.energies.elastic = o.elastic_energy;
        self.energies.external_work += o.external_work;
        self.energies.contact_work += o.contact_work;
        self.energies.impulse_energy_change += o.impulse_energy_change;
        self.energies.damping_work += o.damping_work;
        Ok(&self.outcome)
    }

    /// Step until `t_end` (the last step ends at the first multiple of the
    /// time step not before `t_end`, within round-off), calling `observer`
    /// after every completed step. A `t_end` at the current time (within
    /// round-off) takes no step.
    ///
    /// The observer may return nothing, or stop the run early (see
    /// [`Observation`]): after a [`ControlFlow::Break`](std::ops::ControlFlow::Break) `run_until` returns
    /// `Ok(())` with the simulation at the step the observer saw (compare
    /// [`Simulation::time`] with `t_end` to tell), after an error it returns
    /// that error; a failed step's error is returned as it is, with the
    /// simulation at its last good step.
    ///
    /// ```no_run
    /// use std::ops::ControlFlow;
    /// # fn main() -> Result<(), contact2d::Error> {
    /// let mut simulation = contact2d::paper::oblique_plate(0.4)?.build()?;
    /// // Stop at the first contact force.
    /// simulation.run_until(0.2, |s| {
    ///     if s.last_step().contact.normal_force.iter().any(|&p| p > 0.0) {
    ///         ControlFlow::Break(())
    ///     } else {
    ///         ControlFlow::Continue(())
    ///     }
    /// })?;
    /// # Ok(()) }
    /// ```
    ///
    /// # Errors
    /// [`SimulationError::StaticOnly`] (a problem built without a time
    /// step), [`SimulationError::NonFiniteEndTime`] and
    /// [`SimulationError::EndTimeBeforeNow`] before any step; a failed step
    /// as [`step`](Self::step) (the simulation stays at the last good step,
    /// and the observer has seen every step before it); the observer's error.
    pub fn run_until<R: Observation>(
        &mut self,
        t_end: f64,
        mut observer: impl FnMut(&Simulation) -> R,
    ) -> Result<(), R::Error> {
        if self.is_static_only() {
            return Err(Error::from(SimulationError::StaticOnly {
                request: "run_until",
            })
            .into());
        }
        let dt = self.integrator.time_step();
        if !t_end.is_finite() {
            return Err(Error::from(SimulationError::NonFiniteEndTime { t_end }).into());
        }
        // The same round-off allowance as the count of steps below.
        let steps_to_end = t_end / dt - 1e-9;
        if steps_to_end.ceil() < self.step_count() as f64 {
            return Err(Error::from(SimulationError::EndTimeBeforeNow {
                t_end,
                time: self.time(),
                step: self.step_count(),
            })
            .into());
        }
        let last = steps_to_end.ceil().max(0.0) as usize;
        while self.step_count() < last {
            self.step()?;
            if observer(self).into_flow()?.is_break() {
                break;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::paper;
    use crate::prelude::*;

    fn max_abs(x: &[f64]) -> f64 {
        x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    /// The velocity kept as `W - M^-1 E_c p` (trapezoidal rule) against the
    /// velocity formed at every step, over runs with impacts and friction:
    /// the same displacements, velocities, `M V` and energies to round-off,
    /// whether or not the lazy velocity is read in between.
    #[test]
    fn lazy_velocity_matches_the_velocity_formed_at_every_step() {
        type Build = fn() -> crate::problem::DynamicContactProblemBuilder;
        let cases: [(&str, Build, usize); 3] = [
            ("oblique plate", || paper::oblique_plate(0.4).unwrap(), 40),
            (
                "rods",
                || paper::rod_impact(KimKwak::trapezoidal()).unwrap(),
                120,
            ),
            ("round plate", || paper::round_plate().unwrap(), 300),
        ];
        for (name, build, steps) in cases {
            let mut eager = build().build().unwrap();
            eager.integrator_mut().set_lazy_velocity(false);
            let mut read_every_step = build().build().unwrap();
            let mut read_sometimes = build().build().unwrap();
            let mut impulse_steps = 0;
            for step in 1..=steps {
                let o = eager.step().unwrap();
                impulse_steps += o.normal_impulse.iter().any(|&x| x != 0.0) as usize;
                read_every_step.step().unwrap();
                read_sometimes.step().unwrap();
                let (u, v) = (eager.displacement(), eager.velocity());
                let (us, vs) = (max_abs(u).max(1e-300), max_abs(v).max(1e-300));
                let mut lazies = vec![&read_every_step];
                if step % 7 == 0 {
                    lazies.push(&read_sometimes);
                }
                for lazy in lazies {
                    for (a, b) in lazy.displacement().iter().zip(u) {
                        assert!((a - b).abs() <= 1e-11 * us, "{name}, step {step}: U");
                    }
                    for (a, b) in lazy.velocity().iter().zip(v) {
                        assert!((a - b).abs() <= 1e-11 * vs, "{name}, step {step}: V");
                    }
                    let (e, l) = (eager.energies(), lazy.energies());
                    let scale = e.kinetic.abs() + e.elastic.abs();
                    assert!((e.kinetic - l.kinetic).abs() <= 1e-11 * scale, "{name}: KE");
                    assert!((e.elastic - l.elastic).abs() <= 1e-11 * scale, "{name}: EE");
                    // M V as kept by the integrator is M times the velocity formed.
                    let integrator = lazy.integrator();
                    let mut mv = vec![0.0; integrator.velocity().len()];
                    integrator
                        .matrices()
                        .mass_times(integrator.velocity(), &mut mv);
                    let ms = max_abs(&mv);
                    for (a, b) in mv.iter().zip(integrator.mass_velocity()) {
                        assert!((a - b).abs() <= 1e-11 * ms, "{name}, step {step}: M V");
                    }
                    let ke = 0.5
                        * mv.iter()
                            .zip(integrator.velocity())
                            .map(|(a, b)| a * b)
                            .sum::<f64>();
                    assert!((ke - integrator.kinetic_energy()).abs() <= 1e-11 * scale);
                }
            }
            assert!(impulse_steps > 0, "{name}: the run has impulses");
        }
    }
}
