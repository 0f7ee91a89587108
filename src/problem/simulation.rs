//! A running simulation: state, stepping, energies.

use crate::assembly::DofMap;
use crate::contact::ContactSet;
use crate::integrator::state::FormedOnRequest;
use crate::integrator::{Integrator, StepError, StepOutcome};
use crate::lcp::LcpSolver;
use crate::Error;

use super::results::BodyMass;
use super::{Body, BodyId, Energies, LoadFunction, Observation};

/// A request to a running [`Simulation`] that cannot be carried out; the
/// simulation is unchanged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimulationError {
    /// [`Simulation::run_until`] with an end time that is not finite.
    #[error("run_until: the end time {t_end} is not finite")]
    NonFiniteEndTime {
        /// The end time given.
        t_end: f64,
    },
    /// [`Simulation::run_until`] with an end time before the current time
    /// (by more than round-off): the simulation cannot go back; restore a
    /// [`Checkpoint`] for that.
    #[error("run_until: the end time {t_end:e} is before the current time {time:e} (step {step}); restore a checkpoint to go back")]
    EndTimeBeforeNow {
        /// The end time given.
        t_end: f64,
        /// The current time.
        time: f64,
        /// The current step count.
        step: usize,
    },
    /// [`Simulation::restore`] with a checkpoint of a simulation of another
    /// problem: another number of degrees of freedom (all, or free), of
    /// contact pairs, or another time step.
    #[error("restore: the checkpoint comes from another problem: its {what} is {found}, this simulation's is {expected}")]
    ForeignCheckpoint {
        /// What differs (`"number of degrees of freedom"`, `"time step"`, ...).
        what: &'static str,
        /// The checkpoint's.
        found: f64,
        /// This simulation's.
        expected: f64,
    },
    /// A load returned a value that is not finite at `t = 0`, when the
    /// simulation was built (at a later time the step reports it:
    /// [`StepError::NonFiniteLoad`]).
    #[error("the load at t = 0 is {value} at body {body}, node {node}, {} component (global DOF {dof})", if *.component == 0 { "x" } else { "y" })]
    NonFiniteInitialLoad {
        /// The body.
        body: usize,
        /// The node of the body.
        node: usize,
        /// The component (0 = x, 1 = y).
        component: usize,
        /// The degree of freedom in the global numbering.
        dof: usize,
        /// The value.
        value: f64,
    },
    /// The energy of the initial state is not finite (its kinetic or
    /// elastic energy, or the momentum, overflows): initial velocities or
    /// displacements far out of scale. Found by the long fuzz run
    /// (a velocity of 1.8e308 built and gave infinite energies).
    #[error("the initial state's energy is not finite (kinetic {kinetic:e}, elastic {elastic:e}): initial velocities or displacements far out of scale (wrong units?)")]
    NonFiniteInitialEnergy {
        /// The kinetic energy at t = 0.
        kinetic: f64,
        /// The elastic energy at t = 0.
        elastic: f64,
    },
}

/// Where a non-finite load value was found: `(global DOF, value)`.
pub(super) struct NonFiniteLoadValue(pub(super) usize, pub(super) f64);

use super::loads::CompiledLoad;
use super::motion::MotionDriver;

/// A saved state of a [`Simulation`], to go back to with
/// [`Simulation::restore`]: the step count, displacement and velocity, the
/// loads at the current time, the energies and works, and the last step's
/// report.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    step_index: usize,
    displacement: Vec<f64>,
    velocity: Vec<f64>,
    free_displacement: Vec<f64>,
    free_velocity: Vec<f64>,
    load_start: Vec<f64>,
    motion: Option<(Vec<f64>, Vec<f64>)>,
    outcome: StepOutcome,
    energies: Energies,
    time_step: f64,
}

impl Checkpoint {
    /// The time of the saved state.
    pub fn step_count(&self) -> usize {
        self.step_index
    }
}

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
    load_all: Vec<f64>,
    pub(super) load_start: Vec<f64>,
    pub(super) load_end: Vec<f64>,
    pub(super) outcome: StepOutcome,
    pub(super) energies: Energies,
    pub(super) initial_energy: f64,
    /// Per-body nodal masses and mass matrices, for the per-body results.
    body_masses: Vec<BodyMass>,
    /// The nodes the builder moved onto their counterparts.
    pub(super) initial_adjustments: Vec<super::InitialAdjustment>,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("step", &self.step_count())
            .field("time", &self.time())
            .field("bodies", &self.bodies.len())
            .field("pairs", &self.contact.len())
            .field("dofs", &self.dof_map.num_dofs())
            .field("solver", &self.solver)
            .finish()
    }
}

impl Simulation {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new(
        bodies: Vec<Body>,
        dof_map: DofMap,
        contact: ContactSet,
        integrator: Integrator,
        solver: Box<dyn LcpSolver>,
        loads: Vec<LoadFunction>,
        compiled: Vec<CompiledLoad>,
        motion: Option<MotionDriver>,
        displacement: Vec<f64>,
        velocity: Vec<f64>,
    ) -> Result<Simulation, Error> {
        let mut solver = solver;
        // The largest LCP: three unknowns per pair.
        solver.reserve(3 * contact.len());
        let n_all = dof_map.num_dofs();
        let n_free = dof_map.num_free();
        let pairs = contact.len();
        let mass_kind = integrator.params().mass_matrix();
        let massless = integrator.matrices().massless_nodes();
        let body_masses = bodies
            .iter()
            .enumerate()
            .map(|(i, b)| BodyMass::new(b, mass_kind, massless.map(|m| m[i].as_slice())))
            .collect();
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
            body_masses,
            initial_adjustments: Vec::new(),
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
        c.kinetic_energy = simulation.energies.kinetic;
        c.elastic_energy = simulation.energies.elastic;
        Ok(simulation)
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

    /// Advance one time step and return its report (also
    /// [`last_step`](Self::last_step)).
    ///
    /// # Errors
    /// [`Error::Step`] with a [`StepError`] that names the step (its number
    /// and start time) and what failed: an LCP the solver could not solve
    /// (the LCP is attached, [`StepError::lcp`], so that it can be written
    /// with [`write_lcp_json`](crate::lcp::write_lcp_json) and replayed), a
    /// solver that returned something other than a solution, a singular
    /// impulse system, a load that is not finite (with the body, node and
    /// component), or a new state that is not finite (the first
    /// non-finite entry's body, node and component when there is one).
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
            motion.prepare(t_start, t_end, self.integrator.params(), &self.load_end)?;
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
    /// [`SimulationError::NonFiniteEndTime`] and
    /// [`SimulationError::EndTimeBeforeNow`] before any step; a failed step
    /// as [`step`](Self::step) (the simulation stays at the last good step,
    /// and the observer has seen every step before it); the observer's error.
    pub fn run_until<R: Observation>(
        &mut self,
        t_end: f64,
        mut observer: impl FnMut(&Simulation) -> R,
    ) -> Result<(), R::Error> {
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

    /// Save the current state.
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            step_index: self.step_count(),
            displacement: self.displacement.clone(),
            velocity: self.velocity().to_vec(),
            free_displacement: self.integrator.displacement().to_vec(),
            free_velocity: self.integrator.velocity().to_vec(),
            load_start: self.load_start.clone(),
            motion: self.motion.as_ref().map(|m| (m.u.clone(), m.v.clone())),
            outcome: self.outcome.clone(),
            energies: self.energies,
            time_step: self.time_step(),
        }
    }

    /// Go back to a saved state of this simulation (the loads are
    /// re-evaluated from their functions at later times, so a load with
    /// internal state of its own is not rewound). This is also the way to
    /// continue after a failed [`step`](Self::step) from a state before
    /// the failure.
    ///
    /// # Errors
    /// [`SimulationError::ForeignCheckpoint`] if the checkpoint comes from
    /// a simulation of another problem (another number of degrees of
    /// freedom, free degrees of freedom or contact pairs, or another time
    /// step); the simulation is then unchanged.
    pub fn restore(&mut self, checkpoint: &Checkpoint) -> Result<(), Error> {
        let checks = [
            (
                "number of degrees of freedom",
                checkpoint.displacement.len(),
                self.displacement.len(),
            ),
            (
                "number of free degrees of freedom",
                checkpoint.free_displacement.len(),
                self.integrator.displacement().len(),
            ),
            (
                "number of contact pairs",
                checkpoint.outcome.contact.normal_force.len(),
                self.outcome.contact.normal_force.len(),
            ),
        ];
        for (what, found, expected) in checks {
            if found != expected {
                return Err(SimulationError::ForeignCheckpoint {
                    what,
                    found: found as f64,
                    expected: expected as f64,
                }
                .into());
            }
        }
        if checkpoint.time_step != self.time_step() {
            return Err(SimulationError::ForeignCheckpoint {
                what: "time step",
                found: checkpoint.time_step,
                expected: self.time_step(),
            }
            .into());
        }
        // First, so that a checkpoint of the wrong size changes nothing.
        self.integrator.set_state(
            checkpoint.step_index,
            &checkpoint.free_displacement,
            &checkpoint.free_velocity,
        )?;
        self.displacement.copy_from_slice(&checkpoint.displacement);
        self.velocity.set(&checkpoint.velocity);
        self.load_start.copy_from_slice(&checkpoint.load_start);
        if let (Some(motion), Some((u, v))) = (&mut self.motion, &checkpoint.motion) {
            motion.u.copy_from_slice(u);
            motion.v.copy_from_slice(v);
        }
        self.integrator
            .set_contact_status(&checkpoint.outcome.contact.status);
        self.outcome.clone_from(&checkpoint.outcome);
        self.energies = checkpoint.energies;
        Ok(())
    }

    /// The integrator, mutably (for tests).
    #[cfg(test)]
    pub(crate) fn integrator_mut(&mut self) -> &mut Integrator {
        &mut self.integrator
    }

    /// Number of completed steps.
    pub fn step_count(&self) -> usize {
        self.integrator.step_count()
    }

    /// Current time `n dt` (computed as a product, never accumulated).
    pub fn time(&self) -> f64 {
        self.integrator.time()
    }

    /// The time step.
    pub fn time_step(&self) -> f64 {
        self.integrator.time_step()
    }

    /// Displacement of all degrees of freedom (global numbering).
    pub fn displacement(&self) -> &[f64] {
        &self.displacement
    }

    /// Velocity of all degrees of freedom (global numbering).
    ///
    /// After a step with impact impulses this costs one backward
    /// substitution with the factor of `M` on the first call (see
    /// [`Integrator::velocity`]); it is free otherwise, and steps never
    /// form it unless asked.
    pub fn velocity(&self) -> &[f64] {
        self.velocity.get_or_form(|velocity| {
            velocity.resize(self.dof_map.num_dofs(), 0.0);
            self.dof_map
                .scatter_homogeneous(self.integrator.velocity(), velocity);
            if let Some(motion) = &self.motion {
                motion.write(&motion.v, velocity);
            }
        })
    }

    /// Displacement of one body's nodes, `[ux0, uy0, ux1, ...]`, or `None`
    /// if `body` is not a body of the problem.
    pub fn body_displacement(&self, body: impl Into<BodyId>) -> Option<&[f64]> {
        let range = self.body_range(body.into())?;
        Some(&self.displacement[range])
    }

    /// Velocity of one body's nodes, or `None` if `body` is not a body of
    /// the problem.
    pub fn body_velocity(&self, body: impl Into<BodyId>) -> Option<&[f64]> {
        let range = self.body_range(body.into())?;
        Some(&self.velocity()[range])
    }

    /// The global degrees of freedom of a body, if it exists.
    fn body_range(&self, body: BodyId) -> Option<std::ops::Range<usize>> {
        (body.index() < self.bodies.len()).then(|| self.dof_map.body_dof_range(body.index()))
    }

    /// One body of the problem, or `None` if it does not exist.
    pub fn body(&self, body: impl Into<BodyId>) -> Option<&Body> {
        self.bodies.get(body.into().index())
    }

    /// Displacement of a node, or `None` if it does not exist.
    pub fn node_displacement(&self, body: impl Into<BodyId>, node: usize) -> Option<[f64; 2]> {
        let x = self.global_dof(body, node, 0)?;
        Some([self.displacement[x], self.displacement[x + 1]])
    }

    /// Velocity of a node, or `None` if it does not exist.
    pub fn node_velocity(&self, body: impl Into<BodyId>, node: usize) -> Option<[f64; 2]> {
        let x = self.global_dof(body, node, 0)?;
        let velocity = self.velocity();
        Some([velocity[x], velocity[x + 1]])
    }

    /// Global degree-of-freedom number of a node's component (0 = x, 1 = y).
    pub fn global_dof(
        &self,
        body: impl Into<BodyId>,
        node: usize,
        component: usize,
    ) -> Option<usize> {
        let body = body.into().index();
        if body >= self.bodies.len() || node >= self.bodies[body].mesh().num_nodes() {
            return None;
        }
        self.dof_map.global_dof(body, node, component).ok()
    }

    /// The bodies.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The degree-of-freedom map.
    pub fn dof_map(&self) -> &DofMap {
        &self.dof_map
    }

    /// The contact pairs and their geometry at the start of the last step.
    pub fn contact(&self) -> &ContactSet {
        &self.contact
    }

    /// What the last step produced (before the first step: every pair
    /// open with its initial gap, no force).
    pub fn last_step(&self) -> &StepOutcome {
        &self.outcome
    }

    /// Energies of the current state and works since `t = 0`.
    pub fn energies(&self) -> Energies {
        self.energies
    }

    /// `kinetic + elastic` at `t = 0`.
    pub fn initial_energy(&self) -> f64 {
        self.initial_energy
    }

    /// Linear momentum `sum over nodes of (M V)` in x and y (all bodies),
    /// over the free degrees of freedom: the momentum the scheme conserves.
    /// With prescribed nodes it leaves out their rows of `M V`; the
    /// momentum of each body as a whole, prescribed nodes included, is
    /// [`Simulation::body_momentum`].
    pub fn momentum(&self) -> [f64; 2] {
        let mass_velocity = self.integrator.mass_velocity();
        let mut p = [0.0, 0.0];
        for (free, &mv) in mass_velocity.iter().enumerate() {
            p[self.dof_map.global_of_free(free) % 2] += mv;
        }
        p
    }

    /// The index of `body`, if it is a body of the problem.
    fn body_index(&self, body: BodyId) -> Option<usize> {
        let index = body.index();
        (index < self.bodies.len()).then_some(index)
    }

    /// The mass of `body`, `rho t area`, kg (the sum of its mass matrix's
    /// entries in one direction; see [`results`](super::results)).
    /// `None` if `body` is not a body of the problem (as for every per-body
    /// accessor).
    pub fn body_mass(&self, body: impl Into<BodyId>) -> Option<f64> {
        let b = self.body_index(body.into())?;
        Some(self.body_masses[b].total())
    }

    /// The linear momentum of `body`, `integral rho t v dA`, kg m/s:
    /// `sum_b m_b v_b` with `m_b` the row sums of its mass matrix, exact
    /// for the consistent and the lumped mass (see
    /// [`results`](super::results)). Prescribed nodes count with their
    /// velocity, so for a free body without loads it is conserved.
    /// `None` if `body` is not a body of the problem (as for every per-body
    /// accessor).
    pub fn body_momentum(&self, body: impl Into<BodyId>) -> Option<[f64; 2]> {
        let b = self.body_index(body.into())?;
        let velocity = &self.velocity()[self.dof_map.body_dof_range(b)];
        Some(self.body_masses[b].momentum(velocity))
    }

    /// The centre of mass of `body` in the current configuration (nodes at
    /// `X + u`), m.
    /// `None` if `body` is not a body of the problem (as for every per-body
    /// accessor).
    pub fn body_centre_of_mass(&self, body: impl Into<BodyId>) -> Option<[f64; 2]> {
        let b = self.body_index(body.into())?;
        let displacement = &self.displacement[self.dof_map.body_dof_range(b)];
        Some(self.body_masses[b].centre_of_mass(self.bodies[b].mesh().nodes(), displacement))
    }

    /// The angular momentum of `body` about the origin, kg m^2/s
    /// (counter-clockwise positive): `integral rho t (x × v) dA` in the
    /// current configuration, `sum_ab M_ab (x_a × v_b)` over its mass
    /// matrix (see [`results`](super::results)).
    /// `None` if `body` is not a body of the problem (as for every per-body
    /// accessor).
    pub fn body_angular_momentum(&self, body: impl Into<BodyId>) -> Option<f64> {
        self.body_angular_momentum_about(body, [0.0, 0.0])
    }

    /// The angular momentum of `body` about `point`, kg m^2/s:
    /// `integral rho t ((x - point) × v) dA`; about the centre of mass
    /// ([`Simulation::body_centre_of_mass`]) it is the spin `I omega` of a
    /// rigid rotation.
    /// `None` if `body` is not a body of the problem (as for every per-body
    /// accessor).
    pub fn body_angular_momentum_about(
        &self,
        body: impl Into<BodyId>,
        point: [f64; 2],
    ) -> Option<f64> {
        let b = self.body_index(body.into())?;
        let range = self.dof_map.body_dof_range(b);
        Some(self.body_masses[b].angular_momentum(
            self.bodies[b].mesh().nodes(),
            &self.displacement[range.clone()],
            &self.velocity()[range],
            point,
        ))
    }

    /// The energy balance's residual now, J ([`Energies::residual`]).
    pub fn energy_residual(&self) -> f64 {
        self.energies.residual()
    }

    /// The last LCP the simulation solved (see [`Integrator::last_lcp`]).
    pub fn last_lcp(&self) -> Option<&crate::lcp::Lcp> {
        self.integrator.last_lcp()
    }

    /// The integrator (its parameters and factor statistics).
    pub fn integrator(&self) -> &Integrator {
        &self.integrator
    }

    /// The LCP solver.
    pub fn solver(&self) -> &dyn LcpSolver {
        self.solver.as_ref()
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
