//! Checkpoints: a saved state of a simulation and the way back to it, bit
//! for bit.

use crate::contact::ContactSet;
use crate::integrator::{SavedIntegrator, StepOutcome};
use crate::lcp::SolverState;
use crate::Error;

use super::super::Energies;
use super::{Simulation, SimulationError};

/// A saved state of a [`Simulation`], to go back to with
/// [`Simulation::restore`]: everything the next steps depend on, so that
/// a run continued from it repeats the steps that followed it bit for
/// bit. That is the state (displacement and velocity, in the
/// representation the steps keep them in), the products with it that the
/// steps update, the loads at the current time, the energies and works,
/// the last step's report, the contact geometry, the pair filter's memory,
/// the LCPs as last assembled with their warm starts, the impulse
/// system's factor and what the LCP solver keeps between solves
/// ([`LcpSolver::save_state`](crate::lcp::LcpSolver::save_state)). Its size is that of a few vectors of the
/// degrees of freedom and of the dense contact data (the LCPs of the
/// pairs); the matrices of the bodies are not copied.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    displacement: Vec<f64>,
    /// The velocity of all DOFs, if it had been formed.
    velocity: Option<Vec<f64>>,
    load_start: Vec<f64>,
    motion: Option<(Vec<f64>, Vec<f64>)>,
    outcome: StepOutcome,
    energies: Energies,
    time_step: f64,
    contact: ContactSet,
    integrator: SavedIntegrator,
    solver: Option<SolverState>,
}

impl Checkpoint {
    /// The number of steps completed when the state was saved.
    pub fn step_count(&self) -> usize {
        self.integrator.step_count()
    }
}

impl Simulation {
    /// Save the current state (see [`Checkpoint`]); nothing is formed or
    /// changed, so a run that takes checkpoints is the run that does not.
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            displacement: self.displacement.clone(),
            velocity: self.velocity.is_formed().then(|| self.velocity().to_vec()),
            load_start: self.load_start.clone(),
            motion: self.motion.as_ref().map(|m| (m.u.clone(), m.v.clone())),
            outcome: self.outcome.clone(),
            energies: self.energies,
            time_step: self.time_step(),
            contact: self.contact.clone(),
            integrator: self.integrator.save(),
            solver: self.solver.save_state(),
        }
    }

    /// Go back to a state of this simulation saved by
    /// [`checkpoint`](Self::checkpoint): the steps that follow are those
    /// that followed the checkpoint, bit for bit (the loads are evaluated
    /// again from their functions, so a load with internal state of its
    /// own is not rewound). This is also the way to continue after a
    /// failed [`step`](Self::step) from a state before the failure.
    ///
    /// # Errors
    /// [`SimulationError::ForeignCheckpoint`] if the checkpoint comes from
    /// a simulation of another problem (another number of degrees of
    /// freedom, free degrees of freedom or contact pairs, or another time
    /// step), [`SimulationError::CheckpointOfAnotherSimulation`] if it
    /// comes from another simulation of the same problem (what that one
    /// kept between steps is not this one's); the simulation is then
    /// unchanged.
    pub fn restore(&mut self, checkpoint: &Checkpoint) -> Result<(), Error> {
        let checks = [
            (
                "number of degrees of freedom",
                checkpoint.displacement.len(),
                self.displacement.len(),
            ),
            (
                "number of free degrees of freedom",
                checkpoint.load_start.len(),
                self.load_start.len(),
            ),
            (
                "number of contact pairs",
                checkpoint.contact.len(),
                self.contact.len(),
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
        if !checkpoint.integrator.is_of(&self.integrator) {
            return Err(SimulationError::CheckpointOfAnotherSimulation {
                step: checkpoint.step_count(),
            }
            .into());
        }
        self.contact.clone_from(&checkpoint.contact);
        self.integrator
            .restore(&checkpoint.integrator, &self.contact);
        if let Some(state) = &checkpoint.solver {
            self.solver.restore_state(state);
        }
        self.displacement.copy_from_slice(&checkpoint.displacement);
        match &checkpoint.velocity {
            Some(velocity) => self.velocity.set(velocity),
            None => self.velocity.forget(),
        }
        self.load_start.copy_from_slice(&checkpoint.load_start);
        if let (Some(motion), Some((u, v))) = (&mut self.motion, &checkpoint.motion) {
            motion.u.copy_from_slice(u);
            motion.v.copy_from_slice(v);
        }
        self.outcome.clone_from(&checkpoint.outcome);
        self.energies = checkpoint.energies;
        Ok(())
    }
}
