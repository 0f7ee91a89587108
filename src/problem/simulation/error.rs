//! The requests to a running simulation that cannot be carried out.

/// A request to a running [`Simulation`](super::Simulation) that cannot be carried out; the
/// simulation is unchanged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimulationError {
    /// [`Simulation::step`](super::Simulation::step) or
    /// [`Simulation::run_until`](super::Simulation::run_until) on a
    /// simulation built without a time step: such a problem is for static
    /// solves only (no dynamics matrix was factored). Give the builder a
    /// time step with `with_time_step(dt)` to run dynamics.
    #[error("{request}: the problem was built without a time step, for static solves only (solve_static, QuasiStatic); build it with with_time_step(dt) to run dynamics")]
    StaticOnly {
        /// The request refused (`"step"` or `"run_until"`).
        request: &'static str,
    },
    /// [`Simulation::run_until`](super::Simulation::run_until) with an end time that is not finite.
    #[error("run_until: the end time {t_end} is not finite")]
    NonFiniteEndTime {
        /// The end time given.
        t_end: f64,
    },
    /// [`Simulation::run_until`](super::Simulation::run_until) with an end time before the current time
    /// (by more than round-off): the simulation cannot go back; restore a
    /// [`Checkpoint`](super::Checkpoint) for that.
    #[error("run_until: the end time {t_end:e} is before the current time {time:e} (step {step}); restore a checkpoint to go back")]
    EndTimeBeforeNow {
        /// The end time given.
        t_end: f64,
        /// The current time.
        time: f64,
        /// The current step count.
        step: usize,
    },
    /// [`Simulation::restore`](super::Simulation::restore) with a checkpoint of a simulation of another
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
    /// [`Simulation::restore`](super::Simulation::restore) with a checkpoint of another simulation of
    /// the same problem: a checkpoint holds what its simulation kept
    /// between steps (the LCPs' warm starts and factors), which another
    /// simulation's next steps do not start from; restore it into the
    /// simulation that took it.
    #[error("restore: the checkpoint (of step {step}) was taken by another simulation; restore it into the simulation that took it")]
    CheckpointOfAnotherSimulation {
        /// The step count of the checkpoint.
        step: usize,
    },
    /// A load returned a value that is not finite at `t = 0`, when the
    /// simulation was built (at a later time the step reports it:
    /// [`StepError::NonFiniteLoad`](crate::integrator::StepError::NonFiniteLoad)).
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
    /// displacements far out of scale (a velocity near `f64::MAX` is
    /// finite, its kinetic energy is not).
    #[error("the initial state's energy is not finite (kinetic {kinetic:e}, elastic {elastic:e}): initial velocities or displacements far out of scale (wrong units?)")]
    NonFiniteInitialEnergy {
        /// The kinetic energy at t = 0.
        kinetic: f64,
        /// The elastic energy at t = 0.
        elastic: f64,
    },
}
