//! The quasi-static driver: load steps through pseudo-times on one
//! factorization.

use crate::Error;

use super::super::{Observation, Simulation};
use super::{StaticError, StaticSolution, StaticSolver};
use crate::problem::simulation::statics::solver_for;

/// Quasi-static load stepping: the loads of the problem evaluated at a
/// sequence of pseudo-times `t_0 < t_1 < ...`, one static increment per
/// time, friction history dependent (the slips of an increment are
/// measured from the state of the previous one). The stiffness is factored
/// once, when the driver is made.
///
/// After each increment the simulation's [`energies`](Simulation::energies)
/// are the balance since the driver was made: `initial` the total energy
/// then, `elastic` the current elastic energy, `external_work` the work of
/// the loads and `contact_work` the friction work of the
/// [`solution`](Self::solution) (the normal forces do no work: they act
/// only where the gap is closed). For loads that grow linearly over every
/// increment from the starting state's, the residual is zero to
/// round-off; a load applied at once in the first increment leaves in it
/// the energy a sudden load would dissipate (its work is `F . dU`, twice
/// the elastic energy it stores). [`Recorder::record_quasi_static`](crate::output::Recorder::record_quasi_static)
/// writes these per increment.
///
/// ```
/// use contact2d::prelude::*;
/// use contact2d::problem::QuasiStatic;
/// # fn main() -> Result<(), contact2d::Error> {
/// // A block pressed on a sticking floor, then pushed sideways by a load
/// // that grows with the pseudo-time, staying below the friction limit.
/// let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 4, 2)?;
/// let bottom = mesh.edge_nodes(Edge::Bottom)?;
/// let steel = Isotropic { youngs_modulus: 2e11, poissons_ratio: 0.3, density: 7800.0 };
/// let block = Body::new(mesh, Material::plane_stress(steel, 0.01)?)
///     .with_load(Load::traction(Edge::Top, [0.0, -1e5]))
///     .with_load(Load::traction(Edge::Left, [1e4, 0.0]).ramped(0.0, 1.0));
/// let mut builder = DynamicContactProblem::builder();
/// let block = builder.add_body(block);
/// let simulation = builder
///     .rigid_obstacle(Obstacle::floor(0.0)?, block, bottom, Friction::coulomb(0.5)?)
///     .with_time_step(1e-5)
///     .build()?;
/// let mut steps = QuasiStatic::new(simulation)?;
/// steps.run(&[0.0, 0.5, 1.0], |_| ())?;
/// assert_eq!(steps.time(), 1.0);
/// assert!(steps.solution().contact.status.iter().all(|s| *s != PairStatus::Slip));
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct QuasiStatic {
    simulation: Simulation,
    solver: StaticSolver,
    velocity: Vec<f64>,
    time: Option<f64>,
    increments: usize,
    /// The simulation's total energy when the driver was made: the start
    /// of the energy balance of the increments.
    initial_energy: f64,
    solution: StaticSolution,
}

impl QuasiStatic {
    /// The driver for `simulation`'s structure, contact and loads, starting
    /// from its current state (factors the stiffness once).
    ///
    /// # Errors
    /// [`StaticError::Unsupported`] for a body that nothing restrains in
    /// some rigid-body motion; a factorization failure.
    pub fn new(simulation: Simulation) -> Result<QuasiStatic, Error> {
        let solver = solver_for(&simulation)?;
        let velocity = vec![0.0; simulation.dof_map.free_dof_count()];
        let initial_energy = simulation.energies.total();
        Ok(QuasiStatic {
            simulation,
            solver,
            velocity,
            time: None,
            increments: 0,
            initial_energy,
            solution: StaticSolution::default(),
        })
    }

    /// One increment: the static state under the loads at pseudo-time `t`.
    ///
    /// # Errors
    /// [`StaticError::InvalidTime`] for a time that is not finite or before
    /// the current one; the errors of [`Simulation::solve_static`]. The
    /// driver is then unchanged.
    pub fn step_to(&mut self, t: f64) -> Result<&StaticSolution, Error> {
        let current = self.time.unwrap_or(f64::NEG_INFINITY);
        if !t.is_finite() || t < current {
            return Err(StaticError::InvalidTime {
                time: t,
                current: self.time.unwrap_or(f64::NAN),
            }
            .into());
        }
        let mut solution = std::mem::take(&mut self.solution);
        let result = self
            .simulation
            .settle(&mut self.solver, t, &self.velocity, &mut solution);
        match result {
            Ok(()) => {
                // The simulation's energies as the balance of the driver
                // since it started (what `Recorder::record_quasi_static`
                // writes), not of this increment alone.
                let e = &mut self.simulation.energies;
                e.initial = self.initial_energy;
                e.external_work = solution.load_work;
                e.contact_work = solution.friction_work;
                self.simulation.initial_energy = self.initial_energy;
                self.solution = solution;
                self.time = Some(t);
                self.increments += 1;
                Ok(&self.solution)
            }
            Err(error) => {
                // `settle` wrote nothing on error.
                self.solution = solution;
                Err(error.into())
            }
        }
    }

    /// Step through `times`, calling `observer` after each increment (see
    /// [`Observation`] for stopping early).
    ///
    /// # Errors
    /// The first failed increment (the driver stays at the last good one)
    /// or the observer's error.
    pub fn run<R: Observation>(
        &mut self,
        times: &[f64],
        mut observer: impl FnMut(&QuasiStatic) -> R,
    ) -> Result<(), R::Error> {
        for &t in times {
            self.step_to(t)?;
            if observer(self).into_flow()?.is_break() {
                break;
            }
        }
        Ok(())
    }

    /// The number of increments done.
    pub fn increments(&self) -> usize {
        self.increments
    }

    /// The pseudo-time of the last increment (`NaN` before the first).
    pub fn time(&self) -> f64 {
        self.time.unwrap_or(f64::NAN)
    }

    /// The solution of the last increment; its works are summed over the
    /// increments.
    pub fn solution(&self) -> &StaticSolution {
        &self.solution
    }

    /// The simulation, at the state of the last increment (its
    /// [`last_step`](Simulation::last_step) report holds the static
    /// contact forces).
    pub fn simulation(&self) -> &Simulation {
        &self.simulation
    }

    /// The simulation, to go on with the dynamics from the last increment.
    pub fn into_simulation(self) -> Simulation {
        self.simulation
    }
}
