//! The static methods of [`Simulation`]: [`solve_static`](Simulation::solve_static),
//! the settling of an increment that [`QuasiStatic`](crate::problem::QuasiStatic)
//! drives, and the start of dynamics from equilibrium. The static problem
//! itself is solved by `problem::statics` (`docs/theory.md`, "Static
//! contact").

use super::Simulation;
use crate::problem::statics::{
    free_rigid_modes, StaticError, StaticSolution, StaticSolver, GEOMETRY_ITERATION_LIMIT,
    GEOMETRY_TOLERANCE,
};
use crate::Error;

/// A static solver for the simulation's structure and contact set.
pub(in crate::problem) fn solver_for(simulation: &Simulation) -> Result<StaticSolver, StaticError> {
    let coordinates: Vec<Vec<[f64; 2]>> = simulation
        .bodies
        .iter()
        .map(|b| b.mesh().nodes().to_vec())
        .collect();
    let modes = free_rigid_modes(&coordinates, &simulation.dof_map);
    let mut solver =
        StaticSolver::new(simulation.integrator.matrices(), &simulation.contact, modes)?;
    // From a previous solution (a repeat solve, a static solve after
    // dynamic steps): its loaded pairs hold the free modes.
    solver.prefer_loaded_pairs(
        &simulation.contact,
        &simulation.last_step().contact.normal_force,
    );
    // A body nothing at all can hold: no pair touches one of its free modes.
    if let Some(mode) = solver.unreachable_mode() {
        return Err(StaticError::Unsupported {
            body: mode.0,
            motion: mode.1,
        });
    }
    Ok(solver)
}

/// Loads at `time` (free DOFs, the prescribed displacements' load
/// included) into `out`.
pub(in crate::problem) fn loads_at(
    simulation: &mut Simulation,
    time: f64,
    out: &mut Vec<f64>,
) -> Result<(), StaticError> {
    let saved = std::mem::take(&mut simulation.load_end);
    simulation.load_end = std::mem::take(out);
    let result = simulation.evaluate_loads(time, false);
    *out = std::mem::replace(&mut simulation.load_end, saved);
    if let Err(super::NonFiniteLoadValue(dof, value)) = result {
        return Err(StaticError::NonFiniteLoad { time, dof, value });
    }
    let prescribed = simulation.integrator.matrices().prescribed_load();
    for (f, p) in out.iter_mut().zip(prescribed) {
        *f += p;
    }
    Ok(())
}

/// Friction's work over the solver's increment, on the load path of
/// [`Simulation::load_work`]: the force at its end for a first solve, else
/// the mean of the forces at its ends (`solution`'s are the previous
/// increment's: the tangential forces grow with the loads, as the loads
/// do; with the end force alone the work of a slipping pair is twice what
/// the elastic energy misses).
fn friction_work(solver: &StaticSolver, solution: &StaticSolution, first: bool) -> f64 {
    let contact = &solver.increment.contact;
    let previous_force = &solution.contact.tangential_force;
    (0..contact.slip.len())
        .map(|j| {
            let p1 = contact.tangential_force[j];
            let p = match previous_force.get(j) {
                Some(&p0) if !first => 0.5 * (p0 + p1),
                _ => p1,
            };
            p * contact.slip[j]
        })
        .sum()
}

impl Simulation {
    /// Solve the static contact problem under the loads at the current
    /// time, from the current displacement (friction is history dependent:
    /// the slips are measured from it), and move the simulation there: the
    /// displacement becomes the static one, the velocity zero, the
    /// [`last_step`](Self::last_step) report holds the static contact
    /// forces, gaps and status, and the energies restart from the static
    /// state. The step count and the time are unchanged.
    ///
    /// Costs one factorization of the stiffness and one LCP (use
    /// [`QuasiStatic`](crate::problem::QuasiStatic) for many solves on the same factorization).
    /// Degrees of freedom driven by a [`Motion`](crate::problem::Motion) are held
    /// where they are. Only the pairs that can touch their counterpart
    /// enter the LCP (a surface pair whose slave node has no master point
    /// never does). With surface contacts the contact geometry is
    /// converged: the rows are evaluated again at the solved state (a new
    /// search) and the increment solved again on them, on the same
    /// factorization, until the solution satisfies the contact conditions
    /// on its own geometry ([`StaticSolution::geometry_iterations`] solves
    /// in all); obstacles and node pairs take one solve. A free rigid motion
    /// that the loaded pairs do not restrain and the loads do not drive gets
    /// zero amplitude and is listed in
    /// [`StaticSolution::indeterminate_modes`].
    /// Afterwards [`contact`](Self::contact) keeps the rows the last solve
    /// used (their normals, master points and mortar weights go with the
    /// report's forces, as after a step); the report's and the solution's
    /// `contact_pressure` and `contact_shear` are the forces over those
    /// rows' areas.
    ///
    /// ```
    /// use contact2d::prelude::*;
    /// # fn main() -> Result<(), contact2d::Error> {
    /// // A block resting on a floor under gravity.
    /// let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 4, 2)?;
    /// let bottom = mesh.edge_nodes(Edge::Bottom)?;
    /// let steel = Isotropic { youngs_modulus: 2e11, poissons_ratio: 0.3, density: 7800.0 };
    /// let mut builder = DynamicContactProblem::builder();
    /// let block = builder.add_body(Body::new(mesh, Material::plane_stress(steel, 0.01)?));
    /// let mut simulation = builder
    ///     .rigid_obstacle(Obstacle::floor(0.0)?, block, bottom, Friction::coulomb(0.5)?)
    ///     .with_gravity([0.0, -9.81])
    ///     .with_time_step(1e-5)
    ///     .build()?;
    /// let solution = simulation.solve_static()?;
    /// let weight = 7800.0 * 0.1 * 0.05 * 0.01 * 9.81;
    /// let [_, fy] = solution.contact_resultant(&simulation);
    /// assert!((fy - weight).abs() < 1e-12 * weight);
    /// # Ok(()) }
    /// ```
    ///
    /// # Errors
    /// [`StaticError`] (as [`Error::Static`]): a body with a motion nothing
    /// restrains, loads that no contact forces balance (naming the body,
    /// the motion and the unbalanced resultant), a failed LCP (kept), a
    /// solution that round-off left out of balance
    /// ([`StaticError::NumericalImbalance`]), a pair whose LCP data are not
    /// finite ([`StaticError::NonFiniteContact`]), a contact geometry that
    /// did not converge ([`StaticError::GeometryNotConverged`]); the
    /// simulation is then unchanged.
    pub fn solve_static(&mut self) -> Result<StaticSolution, Error> {
        let mut solver = solver_for(self)?;
        let time = self.time();
        let mut solution = StaticSolution::default();
        let velocity = vec![0.0; self.dof_map.free_dof_count()];
        self.settle(&mut solver, time, &velocity, &mut solution)?;
        Ok(solution)
    }

    /// The static increment under the loads at `time`; on success the
    /// state moves there with velocity `velocity` (free DOFs) and
    /// `solution` is written; on error nothing changes (and `solver` goes
    /// on as if the increment had not been tried).
    pub(in crate::problem) fn settle(
        &mut self,
        solver: &mut StaticSolver,
        time: f64,
        velocity: &[f64],
        solution: &mut StaticSolution,
    ) -> Result<(), StaticError> {
        loads_at(self, time, &mut solver.load)?;
        self.contact.update(&self.displacement);
        solver.start_increment();
        solver.solve(
            self.integrator.matrices(),
            &self.contact,
            self.integrator.displacement(),
            self.solver.as_mut(),
            time,
        )?;
        // An increment that turns an element inside out is refused before
        // its geometry is iterated (which it would only confuse), and the
        // converged state is checked again before the commit.
        self.check_static_deformation(solver, time)?;
        let geometry_iterations = match self.converge_geometry(solver, time) {
            Ok(iterations) => iterations,
            Err(error) => {
                // The contact set back at the unchanged state.
                self.contact.update(&self.displacement);
                return Err(error);
            }
        };
        if geometry_iterations > 1 {
            if let Err(error) = self.check_static_deformation(solver, time) {
                self.contact.update(&self.displacement);
                return Err(error);
            }
        }
        let first = solution.displacement.is_empty();
        let work = self.load_work(solver, first);
        let friction = friction_work(solver, solution, first);
        self.commit_static_state(solver, velocity);
        let increment = &solver.increment;
        solution.time = time;
        solution.displacement.clone_from(&self.displacement);
        solution.contact.copy_from(&increment.contact);
        solution
            .contact_pressure
            .clone_from(&self.outcome.contact_pressure);
        solution
            .contact_shear
            .clone_from(&self.outcome.contact_shear);
        solution.elastic_energy = self.outcome.elastic_energy;
        solution.load_work += work;
        solution.friction_work += friction;
        solution.lcp_dimension = increment.lcp_dimension;
        solution.lcp_pivots = increment.lcp_pivots;
        solution.lcp_residual = increment.lcp_residual;
        solution.geometry_iterations = geometry_iterations;
        solution.indeterminate_modes.clear();
        solution
            .indeterminate_modes
            .extend(solver.indeterminate_modes());
        if solution.body_ranges.is_empty() {
            solution.body_ranges = (0..self.bodies.len())
                .map(|b| self.dof_map.body_dof_range(b))
                .collect();
        }
        Ok(())
    }

    /// With surface contacts, the solves of the increment (the first one
    /// made) until its solution satisfies the contact conditions on the
    /// geometry of its own state (`statics/geometry.rs`): the rows
    /// evaluated there, the increment solved again from the same starting
    /// state on them. The contact set is left at the solved state; the
    /// number of solves is returned.
    fn converge_geometry(
        &mut self,
        solver: &mut StaticSolver,
        time: f64,
    ) -> Result<usize, StaticError> {
        if self.contact.surface_count() == 0 {
            // Obstacles and node pairs: rows that do not depend on where
            // the nodes are along them.
            return Ok(1);
        }
        let mut configuration = self.displacement.clone();
        let mut iterations = 1;
        loop {
            let rows_version = self.contact.rows_version();
            self.dof_map
                .scatter(&solver.increment.state, &mut configuration);
            self.contact.update(&configuration);
            if self.contact.rows_version() == rows_version {
                return Ok(iterations);
            }
            let residual = solver.geometry_residual(&self.contact);
            if residual.converged() {
                return Ok(iterations);
            }
            if iterations == GEOMETRY_ITERATION_LIMIT {
                return Err(StaticError::GeometryNotConverged {
                    time,
                    iterations,
                    force_residual: residual.force,
                    gap_residual: residual.gap,
                    pair: residual.pair,
                    tolerance: GEOMETRY_TOLERANCE,
                });
            }
            solver.linearise_at_last_state();
            solver.solve(
                self.integrator.matrices(),
                &self.contact,
                self.integrator.displacement(),
                self.solver.as_mut(),
                time,
            )?;
            iterations += 1;
        }
    }

    /// Work of the loads over the solver's increment: the load applied at
    /// once (`first`, one solve from rest: `F . dU`) or linearly over it
    /// (load steps: `(F0 + F1) / 2 . dU`, `F0` the loads of the previous
    /// increment).
    fn load_work(&self, solver: &StaticSolver, first: bool) -> f64 {
        let prescribed = self.integrator.matrices().prescribed_load();
        let (load, du) = (&solver.load, &solver.increment.displacement);
        (0..du.len())
            .map(|i| {
                let f1 = load[i] - prescribed[i];
                let f = if first {
                    f1
                } else {
                    0.5 * (self.load_start[i] + f1)
                };
                f * du[i]
            })
            .sum()
    }

    /// Commit the solver's increment: the state (with velocity
    /// `velocity`), the loads at its time, the last step's report and the
    /// energies, restarted from the static state.
    fn commit_static_state(&mut self, solver: &StaticSolver, velocity: &[f64]) {
        let increment = &solver.increment;
        // The state and `velocity` have the free-DOF length by
        // construction (`set_state` refuses any other, changing nothing).
        let committed = self
            .integrator
            .set_state(self.step_count(), &increment.state, velocity);
        debug_assert!(committed.is_ok(), "{committed:?}");
        self.dof_map
            .scatter(self.integrator.displacement(), &mut self.displacement);
        self.velocity.forget();
        let prescribed = self.integrator.matrices().prescribed_load();
        for ((s, &f), &p) in self.load_start.iter_mut().zip(&solver.load).zip(prescribed) {
            *s = f - p;
        }
        // The contact set keeps the rows the static forces were solved on
        // (as after a step, whose report goes with the rows of its start):
        // re-evaluated on the solved state, a mortar pair's weight, normal
        // and master points would belong to other rows than its force (a
        // node whose overlap shrank past the activity threshold reads a
        // weight of 0 under a force, an infinite pressure). The next step
        // or increment updates the geometry first.
        self.outcome.contact.copy_from(&increment.contact);
        // No impulse: the totals are the forces, the pressures on the
        // areas of the solve's rows.
        self.outcome.static_totals(&self.contact);
        self.outcome.kinetic_energy = self.integrator.kinetic_energy();
        self.outcome.elastic_energy = self.integrator.elastic_energy();
        self.outcome.lcp_solves = 1;
        self.outcome.lcp_dimension = increment.lcp_dimension;
        self.outcome.lcp_pivots = increment.lcp_pivots;
        self.outcome.lcp_residual = increment.lcp_residual;
        self.energies.kinetic = self.outcome.kinetic_energy;
        self.energies.elastic = self.outcome.elastic_energy;
        self.initial_energy = self.energies.total();
        self.energies.initial = self.initial_energy;
        self.energies.external_work = 0.0;
        self.energies.contact_work = 0.0;
        self.energies.impulse_energy_change = 0.0;
        self.energies.prescribed_work = 0.0;
    }

    /// Before the first step: the static state under the loads at `t = 0`,
    /// with the initial velocities superposed
    /// ([`start_from_equilibrium`](super::DynamicContactProblemBuilder::start_from_equilibrium)).
    pub(in crate::problem) fn start_from_equilibrium(&mut self) -> Result<(), Error> {
        let mut solver = solver_for(self)?;
        let velocity = self.integrator.velocity().to_vec();
        let mut solution = StaticSolution::default();
        self.settle(&mut solver, 0.0, &velocity, &mut solution)?;
        Ok(())
    }
}
