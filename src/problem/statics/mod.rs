//! Static and quasi-static frictional contact, and dynamics that start from
//! static equilibrium (`docs/theory.md`, "Static contact").
//!
//! The static problem `K U = F + Dn^T Pn + Dt^T Pt` with the unilateral
//! and Coulomb conditions is solved in increments from a known state `U0`:
//! `U = U0 + dU`, the gaps `gap0 + Dn dU` and the slips of the increment
//! `Dt dU` enter the frictional LCP of eq. 61 with `Q = D K^+ D^T` in place
//! of `D M*^-1 D^T` (Klarbring's form). Bodies that only contact holds
//! (`K` singular) keep their rigid-body modes as free unknowns, eliminated
//! from the LCP by one principal pivot, so that equilibrium comes out
//! exactly, or is reported as
//! [`StaticError::NotInEquilibrium`] naming the body, the motion and the
//! unbalanced load.
//!
//! - [`Simulation::solve_static`]: the static solution under the loads at
//!   the simulation's current time, and the simulation moved to it.
//! - [`QuasiStatic`]: load stepping through pseudo-times, friction history
//!   dependent.
//! - [`DynamicContactProblemBuilder::start_from_equilibrium`](super::DynamicContactProblemBuilder::start_from_equilibrium):
//!   the dynamics started from the static state under the loads at `t = 0`.

mod driver;
mod reduction;
mod solver;

pub use driver::QuasiStatic;
pub(crate) use solver::StaticSolver;

use crate::contact::ContactSolution;
use crate::lcp::{Lcp, LcpError};
use crate::linalg::FactorizationError;
use crate::Error;

use super::{BodyId, Simulation};

/// A rigid-body motion of one body, `u(x) = translation + rotation (-(y -
/// about_y), x - about_x)`, normalized so that `|translation|^2 + (rotation
/// size)^2 = 1` (`size` the body's radius about `about`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidMotion {
    /// Translation direction.
    pub translation: [f64; 2],
    /// Rotation rate (counter-clockwise positive), per unit of motion.
    pub rotation: f64,
    /// Centre of the rotation: the body's centroid of nodes.
    pub about: [f64; 2],
    /// The body's size (largest distance of a node from `about`), the
    /// length that compares rotation and translation.
    pub size: f64,
}

/// The largest component of a [`RigidMotion`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RigidMode {
    /// Translation along x.
    TranslationX,
    /// Translation along y.
    TranslationY,
    /// Rotation.
    Rotation,
}

impl RigidMotion {
    /// The motion along `e = (tx, ty, rotation * size)`.
    pub(crate) fn along(e: [f64; 3], about: [f64; 2], size: f64) -> RigidMotion {
        let norm = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        let norm = if norm > 0.0 { norm } else { 1.0 };
        RigidMotion {
            translation: [e[0] / norm, e[1] / norm],
            rotation: e[2] / norm / size,
            about,
            size,
        }
    }

    /// Which of translation x, translation y or rotation dominates.
    pub fn dominant(&self) -> RigidMode {
        let c = [
            self.translation[0].abs(),
            self.translation[1].abs(),
            (self.rotation * self.size).abs(),
        ];
        if c[2] >= c[0] && c[2] >= c[1] {
            RigidMode::Rotation
        } else if c[0] >= c[1] {
            RigidMode::TranslationX
        } else {
            RigidMode::TranslationY
        }
    }
}

impl std::fmt::Display for RigidMotion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.dominant() {
            RigidMode::Rotation => write!(
                f,
                "rotation ({}) about ({:.4e}, {:.4e})",
                if self.rotation > 0.0 {
                    "counter-clockwise"
                } else {
                    "clockwise"
                },
                self.about[0],
                self.about[1]
            ),
            _ => write!(
                f,
                "translation along ({:.3}, {:.3})",
                self.translation[0], self.translation[1]
            ),
        }
    }
}

/// Why a static solve failed; the simulation (or quasi-static driver) is
/// unchanged.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StaticError {
    /// A body has a rigid-body motion that no support and no contact pair
    /// restrains at all: its equilibrium is not defined. Fix a node, add
    /// contact pairs, or use the dynamics.
    #[error("static solve: body {body} is held by no support and no contact pair against {motion}; fix nodes or add contact pairs")]
    Unsupported {
        /// The body.
        body: usize,
        /// The motion nothing restrains.
        motion: RigidMotion,
    },
    /// The loads on a body have a resultant that no contact forces inside
    /// the friction cones balance (a block on an incline steeper than its
    /// friction angle, a load along a frictionless support): there is no
    /// static solution, the body would move.
    #[error("static solve at t = {time:e}: body {body} is not in equilibrium: an unbalanced force ({:.4e}, {:.4e}) and moment {unbalanced_moment:.4e} (about the body's centroid) remain that no contact forces within the friction cones can balance; it would move: {motion}", unbalanced_force[0], unbalanced_force[1])]
    NotInEquilibrium {
        /// The (pseudo-)time of the loads.
        time: f64,
        /// The body.
        body: usize,
        /// The motion the unbalanced load drives.
        motion: RigidMotion,
        /// The unbalanced force resultant.
        unbalanced_force: [f64; 2],
        /// The unbalanced moment about the body's centroid.
        unbalanced_moment: f64,
        /// The LCP of the solve (the free rigid-mode amplitudes eliminated).
        lcp: Option<Box<Lcp>>,
    },
    /// The solver failed on a problem that has a solution (rigidly the
    /// loads can be balanced); the LCP is kept for replay.
    #[error("static solve at t = {time:e}: the LCP solver failed: {error}")]
    Lcp {
        /// The (pseudo-)time of the loads.
        time: f64,
        /// The solver's error.
        error: LcpError,
        /// The LCP.
        lcp: Box<Lcp>,
    },
    /// The stiffness with the rigid-body modes pinned could not be factored.
    #[error("static solve: {0}")]
    Factorization(FactorizationError),
    /// A load is not finite at the time of the solve.
    #[error("static solve at t = {time:e}: the load is {value} at global DOF {dof}")]
    NonFiniteLoad {
        /// The (pseudo-)time.
        time: f64,
        /// The degree of freedom.
        dof: usize,
        /// The value.
        value: f64,
    },
    /// A pseudo-time that is not finite or goes back.
    #[error("quasi-static step_to({time}): the time must be finite and not before the current time {current}")]
    InvalidTime {
        /// The time asked for.
        time: f64,
        /// The driver's current time.
        current: f64,
    },
}

impl StaticError {
    /// The LCP of the failed solve, when one was formed (to write with
    /// [`write_lcp_json`](crate::lcp::write_lcp_json) and replay).
    pub fn lcp(&self) -> Option<&Lcp> {
        match self {
            StaticError::NotInEquilibrium { lcp, .. } => lcp.as_deref(),
            StaticError::Lcp { lcp, .. } => Some(lcp),
            _ => None,
        }
    }

    /// The body the error is about, if any.
    pub fn body(&self) -> Option<BodyId> {
        match self {
            StaticError::Unsupported { body, .. } | StaticError::NotInEquilibrium { body, .. } => {
                Some(BodyId::new(*body))
            }
            _ => None,
        }
    }

    /// The rigid motion the error is about, if any.
    pub fn motion(&self) -> Option<&RigidMotion> {
        match self {
            StaticError::Unsupported { motion, .. }
            | StaticError::NotInEquilibrium { motion, .. } => Some(motion),
            _ => None,
        }
    }
}

/// A static solution (or the result of one quasi-static increment).
#[derive(Clone, Debug, Default)]
pub struct StaticSolution {
    /// The (pseudo-)time of the loads.
    pub time: f64,
    /// Displacement of all degrees of freedom (global numbering).
    pub displacement: Vec<f64>,
    /// Per pair: normal and tangential force, gap, the slip of the
    /// increment and the status.
    pub contact: ContactSolution,
    /// Elastic energy `U^T K U / 2`.
    pub elastic_energy: f64,
    /// Work of the loads (for one solve from the unloaded state `F . U`;
    /// over quasi-static increments, the trapezoidal sum of
    /// `(F_n + F_n+1) / 2 . dU`).
    pub load_work: f64,
    /// Work of the friction forces over the increments (non-positive:
    /// friction dissipates): `sum Pt . slip` for one solve, over
    /// quasi-static increments the trapezoidal sum of
    /// `(Pt_n + Pt_n+1) / 2 . slip`, on the load path of
    /// [`load_work`](Self::load_work), so that
    /// `elastic_energy = load_work + friction_work` for loads ramped from
    /// zero.
    pub friction_work: f64,
    /// Unknowns of the LCP: three per pair (the amplitudes of the
    /// rigid-body modes held only by contact are eliminated from it).
    pub lcp_dimension: usize,
    /// Lemke pivots (or PGS sweeps) of the last increment.
    pub lcp_pivots: usize,
    /// The LCP's dimensionless residual.
    pub lcp_residual: f64,
    body_ranges: Vec<std::ops::Range<usize>>,
}

impl StaticSolution {
    /// The displacement of one body (its nodes' x, y).
    pub fn body_displacement(&self, body: impl Into<BodyId>) -> Option<&[f64]> {
        let range = self.body_ranges.get(body.into().index())?.clone();
        self.displacement.get(range)
    }

    /// The sum of the contact forces on the structure, `Dn^T Pn + Dt^T Pt`
    /// summed over the pairs: `[Fx, Fy]` (for pairs with a rigid obstacle
    /// the force on the body; node-to-node pairs contribute zero).
    pub fn contact_resultant(&self, simulation: &Simulation) -> [f64; 2] {
        let contact = simulation.contact();
        let mut sum = [0.0; 2];
        for j in 0..contact.len() {
            if contact.second_node_dofs(j).is_some() {
                continue;
            }
            let n = contact.normals()[j];
            let t = [n[1], -n[0]];
            let (pn, pt) = (
                self.contact.normal_force[j],
                self.contact.tangential_force[j],
            );
            sum[0] += pn * n[0] + pt * t[0];
            sum[1] += pn * n[1] + pt * t[1];
        }
        sum
    }
}

impl From<StaticError> for Error {
    fn from(error: StaticError) -> Error {
        Error::Static(Box::new(error))
    }
}

/// `dst = src` in `dst`'s storage (the derived `clone_from` of
/// [`ContactSolution`] allocates anew).
fn copy_contact(dst: &mut ContactSolution, src: &ContactSolution) {
    dst.normal_force.clone_from(&src.normal_force);
    dst.tangential_force.clone_from(&src.tangential_force);
    dst.gap.clone_from(&src.gap);
    dst.slip.clone_from(&src.slip);
    dst.status.clone_from(&src.status);
}

/// A static solver for the simulation's structure and contact set.
fn solver_for(simulation: &Simulation) -> Result<StaticSolver, StaticError> {
    let coordinates: Vec<Vec<[f64; 2]>> = simulation
        .bodies
        .iter()
        .map(|b| b.mesh().nodes().to_vec())
        .collect();
    let modes = solver::free_rigid_modes(&coordinates, &simulation.dof_map);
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
fn loads_at(simulation: &mut Simulation, time: f64, out: &mut Vec<f64>) -> Result<(), StaticError> {
    let saved = std::mem::take(&mut simulation.load_end);
    simulation.load_end = std::mem::take(out);
    let result = simulation.evaluate_loads(time, false);
    *out = std::mem::replace(&mut simulation.load_end, saved);
    if let Err(super::simulation::NonFiniteLoadValue(dof, value)) = result {
        return Err(StaticError::NonFiniteLoad { time, dof, value });
    }
    let prescribed = simulation.integrator.matrices().prescribed_load();
    for (f, p) in out.iter_mut().zip(prescribed) {
        *f += p;
    }
    Ok(())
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
    /// [`QuasiStatic`] for many solves on the same factorization).
    /// Degrees of freedom driven by a [`Motion`](super::Motion) are held
    /// where they are; the contact geometry is that of the current state
    /// (small displacements).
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
    ///     .gravity([0.0, -9.81])
    ///     .time_step(1e-5)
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
    /// the motion and the unbalanced resultant), a failed LCP (kept); the
    /// simulation is then unchanged.
    pub fn solve_static(&mut self) -> Result<StaticSolution, Error> {
        let mut solver = solver_for(self)?;
        let time = self.time();
        let mut solution = StaticSolution::default();
        let velocity = vec![0.0; self.dof_map.num_free()];
        self.settle(&mut solver, time, &velocity, &mut solution)?;
        Ok(solution)
    }

    /// The static increment under the loads at `time`; on success the
    /// state moves there with velocity `velocity` (free DOFs) and
    /// `solution` is written; on error nothing changes.
    pub(super) fn settle(
        &mut self,
        solver: &mut StaticSolver,
        time: f64,
        velocity: &[f64],
        solution: &mut StaticSolution,
    ) -> Result<(), StaticError> {
        let [mut load, mut u0, mut u, mut prescribed] = std::mem::take(&mut solver.buffers);
        let result = self.increment(solver, time, &mut load, &mut u0);
        if let Err(error) = result {
            solver.buffers = [load, u0, u, prescribed];
            return Err(error);
        }
        let increment = &solver.increment;
        for ((x, a), d) in u.iter_mut().zip(&u0).zip(&increment.displacement) {
            *x = a + d;
        }
        prescribed.copy_from_slice(self.integrator.matrices().prescribed_load());
        // Work of the loads over the increment: the load applied at once
        // (one solve) or linearly over it (load steps): F . dU for a
        // first solve from rest, (F0 + F1)/2 . dU otherwise.
        let previous_load = &self.load_start;
        let first = solution.displacement.is_empty();
        let work: f64 = (0..u.len())
            .map(|i| {
                let f1 = load[i] - prescribed[i];
                let f = if first {
                    f1
                } else {
                    0.5 * (previous_load[i] + f1)
                };
                f * increment.displacement[i]
            })
            .sum();
        // Friction's work over the increment, on the same load path: the
        // force at its end for a first solve, else the mean of the forces
        // at its ends (the tangential forces grow with the loads, as the
        // loads do: with the end force alone the work of a slipping pair
        // is twice what the elastic energy misses).
        let previous_force = &solution.contact.tangential_force;
        let friction: f64 = (0..increment.contact.slip.len())
            .map(|j| {
                let p1 = increment.contact.tangential_force[j];
                let p = match previous_force.get(j) {
                    Some(&p0) if !first => 0.5 * (p0 + p1),
                    _ => p1,
                };
                p * increment.contact.slip[j]
            })
            .sum();
        // Commit: state, loads at `time`, report, energies.
        // `u` and `velocity` have the free-DOF length by construction
        // (`set_state` refuses any other, changing nothing).
        let committed = self.integrator.set_state(self.step_count(), &u, velocity);
        debug_assert!(committed.is_ok(), "{committed:?}");
        self.dof_map
            .scatter(self.integrator.displacement(), &mut self.displacement);
        self.velocity.forget();
        for ((s, &f), &p) in self.load_start.iter_mut().zip(&load).zip(&prescribed) {
            *s = f - p;
        }
        self.contact.update(&self.displacement);
        copy_contact(&mut self.outcome.contact, &increment.contact);
        self.outcome
            .normal_impulse
            .iter_mut()
            .for_each(|x| *x = 0.0);
        self.outcome
            .tangential_impulse
            .iter_mut()
            .for_each(|x| *x = 0.0);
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

        solution.time = time;
        solution.displacement.clone_from(&self.displacement);
        copy_contact(&mut solution.contact, &increment.contact);
        solution.elastic_energy = self.outcome.elastic_energy;
        solution.load_work += work;
        solution.friction_work += friction;
        solution.lcp_dimension = increment.lcp_dimension;
        solution.lcp_pivots = increment.lcp_pivots;
        solution.lcp_residual = increment.lcp_residual;
        if solution.body_ranges.is_empty() {
            solution.body_ranges = (0..self.bodies.len())
                .map(|b| self.dof_map.body_dof_range(b))
                .collect();
        }
        solver.buffers = [load, u0, u, prescribed];
        Ok(())
    }

    /// The loads at `time` into `load`, the current state into `u0`, and
    /// the solver's increment from them; nothing else changes.
    fn increment(
        &mut self,
        solver: &mut StaticSolver,
        time: f64,
        load: &mut Vec<f64>,
        u0: &mut [f64],
    ) -> Result<(), StaticError> {
        loads_at(self, time, load)?;
        self.contact.update(&self.displacement);
        u0.copy_from_slice(self.integrator.displacement());
        solver.solve(
            self.integrator.matrices(),
            &self.contact,
            u0,
            load,
            self.solver.as_mut(),
            time,
        )
    }

    /// Before the first step: the static state under the loads at `t = 0`,
    /// with the initial velocities superposed
    /// ([`start_from_equilibrium`](super::DynamicContactProblemBuilder::start_from_equilibrium)).
    pub(super) fn start_from_equilibrium(&mut self) -> Result<(), Error> {
        let mut solver = solver_for(self)?;
        let velocity = self.integrator.velocity().to_vec();
        let mut solution = StaticSolution::default();
        self.settle(&mut solver, 0.0, &velocity, &mut solution)?;
        Ok(())
    }
}
