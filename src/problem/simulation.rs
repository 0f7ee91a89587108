//! A running simulation: state, stepping, energies.

use crate::assembly::DofMap;
use crate::contact::ContactSet;
use crate::integrator::state::FormedOnRequest;
use crate::integrator::{Integrator, StepOutcome};
use crate::lcp::LcpSolver;
use crate::Error;

use super::loads::CompiledLoad;
use super::motion::MotionDriver;
use super::{Body, BodyId, LoadFunction, ProblemError};

/// Energies of the current state and the works accumulated since `t = 0`.
///
/// With the trapezoidal rule (`gamma = 1/2`, `beta = 1/4`) the scheme
/// satisfies, at every step and to round-off,
///
/// ```text
/// kinetic + elastic = initial + external_work + contact_work
///                    + impulse_energy_change + prescribed_work
/// ```
///
/// and with `gamma > 1/2` the difference is the numerical dissipation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energies {
    /// `V^T M V / 2`.
    pub kinetic: f64,
    /// `U^T K U / 2` over all degrees of freedom.
    pub elastic: f64,
    /// Work of the external loads since `t = 0`.
    pub external_work: f64,
    /// Work of the contact forces since `t = 0` (negative: contact
    /// absorbs energy).
    pub contact_work: f64,
    /// Kinetic energy change of all impact impulses since `t = 0`
    /// (negative when they removed energy).
    pub impulse_energy_change: f64,
    /// Work done on the bodies through their prescribed motions
    /// ([`Motion`](super::Motion)) since `t = 0`: by the supports that
    /// drive them, and by any load on the driven degrees of freedom (zero
    /// without motions; fixed and constant prescribed displacements do no
    /// work).
    pub prescribed_work: f64,
}

impl Energies {
    /// `kinetic + elastic`.
    pub fn total(&self) -> f64 {
        self.kinetic + self.elastic
    }
}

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
}

impl Checkpoint {
    /// The time of the saved state.
    pub fn step_count(&self) -> usize {
        self.step_index
    }
}

/// A simulation built by [`DynamicContactProblem::builder`](super::DynamicContactProblem::builder).
pub struct Simulation {
    bodies: Vec<Body>,
    dof_map: DofMap,
    contact: ContactSet,
    integrator: Integrator,
    solver: Box<dyn LcpSolver>,
    loads: Vec<LoadFunction>,
    /// The loads of [`Body::with_load`] and gravity: `g_k(t) f_k`.
    compiled: Vec<CompiledLoad>,
    motion: Option<MotionDriver>,
    displacement: Vec<f64>,
    /// The velocity of all DOFs, formed from the integrator's on the first
    /// request after a step (it may cost a solve with `M`; see
    /// [`Integrator::velocity`]).
    velocity: FormedOnRequest,
    load_all: Vec<f64>,
    load_start: Vec<f64>,
    load_end: Vec<f64>,
    outcome: StepOutcome,
    energies: Energies,
    initial_energy: f64,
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
        };
        simulation.evaluate_loads(0.0, true)?;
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

    /// Evaluate the loads at `t` into `load_start` (if `start`) or `load_end`.
    fn evaluate_loads(&mut self, t: f64, start: bool) -> Result<(), Error> {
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
            let scale = load.time.value(t);
            if !scale.is_finite() {
                return Err(ProblemError::NonFinite {
                    body: load.body,
                    field: "time function of a load",
                }
                .into());
            }
            for &(dof, force) in &load.forces {
                self.load_all[dof] += scale * force;
            }
        }
        if !self.load_all.iter().all(|x| x.is_finite()) {
            return Err(ProblemError::NonFinite {
                body: 0,
                field: "load",
            }
            .into());
        }
        self.dof_map.gather(&self.load_all, target);
        Ok(())
    }

    /// Advance one time step. On error the simulation stays where it was
    /// (the error says which step failed and carries a failed LCP).
    pub fn step(&mut self) -> Result<&StepOutcome, Error> {
        let t_start = self.time();
        let t_end = (self.step_count() + 1) as f64 * self.integrator.time_step();
        self.evaluate_loads(t_end, false)?;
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
        // the current state, the integrator kept its state, and the motion
        // driver only commits in `finish`.
        let load_end = match &self.motion {
            Some(motion) => &motion.pass_end,
            None => &self.load_end,
        };
        self.integrator.step(
            &self.contact,
            &self.load_start,
            load_end,
            self.solver.as_mut(),
            &mut self.outcome,
        )?;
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
        Ok(&self.outcome)
    }

    /// Step until `t_end` (the last step ends at the first multiple of the
    /// time step not before `t_end`, within round-off), calling `observer`
    /// after every completed step.
    pub fn run_until(
        &mut self,
        t_end: f64,
        mut observer: impl FnMut(&Simulation),
    ) -> Result<(), Error> {
        let dt = self.integrator.time_step();
        if !t_end.is_finite() {
            return Err(ProblemError::NonFinite {
                body: 0,
                field: "end time",
            }
            .into());
        }
        let last = (t_end / dt - 1e-9).ceil().max(0.0) as usize;
        while self.step_count() < last {
            self.step()?;
            observer(self);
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
        }
    }

    /// Go back to a saved state of this simulation (the loads are
    /// re-evaluated from their functions at later times, so a load with
    /// internal state of its own is not rewound).
    ///
    /// # Panics
    /// If the checkpoint comes from a simulation with a different number
    /// of degrees of freedom.
    pub fn restore(&mut self, checkpoint: &Checkpoint) {
        self.displacement.copy_from_slice(&checkpoint.displacement);
        self.velocity.set(&checkpoint.velocity);
        self.integrator.set_state(
            checkpoint.step_index,
            &checkpoint.free_displacement,
            &checkpoint.free_velocity,
        );
        self.load_start.copy_from_slice(&checkpoint.load_start);
        if let (Some(motion), Some((u, v))) = (&mut self.motion, &checkpoint.motion) {
            motion.u.copy_from_slice(u);
            motion.v.copy_from_slice(v);
        }
        self.outcome.clone_from(&checkpoint.outcome);
        self.energies = checkpoint.energies;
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

    /// Displacement of one body's nodes, `[ux0, uy0, ux1, ...]`.
    ///
    /// # Panics
    /// If `body` is not a body of the problem.
    pub fn body_displacement(&self, body: impl Into<BodyId>) -> &[f64] {
        &self.displacement[self.dof_map.body_dof_range(body.into().index())]
    }

    /// Velocity of one body's nodes.
    ///
    /// # Panics
    /// If `body` is not a body of the problem.
    pub fn body_velocity(&self, body: impl Into<BodyId>) -> &[f64] {
        &self.velocity()[self.dof_map.body_dof_range(body.into().index())]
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

    /// Linear momentum `sum over nodes of (M V)` in x and y (all bodies).
    pub fn momentum(&self) -> [f64; 2] {
        let mass_velocity = self.integrator.mass_velocity();
        let mut p = [0.0, 0.0];
        for (free, &mv) in mass_velocity.iter().enumerate() {
            p[self.dof_map.global_of_free(free) % 2] += mv;
        }
        p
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
