//! What a simulation tells of its state: time, displacement and velocity
//! (all, per body, per node), energies and momentum, per-body mass
//! properties, and its parts.

use crate::assembly::DofMap;
use crate::contact::ContactSet;
use crate::integrator::{Integrator, StepOutcome};
use crate::lcp::LcpSolver;

use super::super::contact_results::{resultant, ContactResultant};
use super::super::{Body, BodyId, Energies, Reactions};
use super::Simulation;

impl Simulation {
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
            velocity.resize(self.dof_map.dof_count(), 0.0);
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
        if body >= self.bodies.len() || node >= self.bodies[body].mesh().node_count() {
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
    /// entries in one direction; see [`results`](super::super::results)).
    /// `None` if `body` is not a body of the problem (as for every per-body
    /// accessor).
    pub fn body_mass(&self, body: impl Into<BodyId>) -> Option<f64> {
        let b = self.body_index(body.into())?;
        Some(self.body_masses[b].total())
    }

    /// The linear momentum of `body`, `integral rho t v dA`, kg m/s:
    /// `sum_b m_b v_b` with `m_b` the row sums of its mass matrix, exact
    /// for the consistent and the lumped mass (see
    /// [`results`](super::super::results)). Prescribed nodes count with their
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
    /// matrix (see [`results`](super::super::results)).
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

    /// Number of contact requests given to the builder (each
    /// `rigid_obstacle`, `node_to_node`, `coincident_nodes`,
    /// `surface_contact` call is one).
    pub fn contact_request_count(&self) -> usize {
        self.request_kinds.len()
    }

    /// The contact request each pair came from (by pair number).
    pub fn request_of_pair(&self) -> &[usize] {
        &self.request_of_pair
    }

    /// The resultant force and moment of contact request `request` (its
    /// number in the order the requests were added to the builder) at
    /// the last step, from its pairs' total forces
    /// ([`StepOutcome::total_normal_force`]; after a static solve, the
    /// static forces): see [`ContactResultant`]. `None` if there is no
    /// such request or it made no pair. Allocates nothing.
    pub fn contact_resultant(&self, request: usize) -> Option<ContactResultant> {
        let kind = *self.request_kinds.get(request)?;
        let o = &self.outcome;
        resultant(
            request,
            kind,
            &self.contact,
            &self.request_of_pair,
            [&o.total_normal_force, &o.total_tangential_force],
            |j| {
                let d = self.contact.first_node_dofs(j);
                [
                    d.reference[0] + self.displacement[d.global[0]],
                    d.reference[1] + self.displacement[d.global[1]],
                ]
            },
        )
    }

    /// The resultants of every contact request that made pairs
    /// ([`contact_resultant`](Self::contact_resultant)), in request order.
    pub fn contact_resultants(&self) -> Vec<ContactResultant> {
        (0..self.contact_request_count())
            .filter_map(|r| self.contact_resultant(r))
            .collect()
    }

    /// The reactions at the prescribed and fixed nodes of `body` in the
    /// current state: `R = K u + C v - f` on its prescribed degrees of
    /// freedom, per node and summed (see [`Reactions`] and
    /// `docs/theory.md`, "Resultants and reactions"), with `C` the body's
    /// Rayleigh damping plus the scheme's high-frequency damping
    /// ([`KimKwak::high_frequency_damping`](crate::integrator::KimKwak::high_frequency_damping)
    /// times the time step, times `K`) and `f` the loads at the current
    /// time. After [`solve_static`](Self::solve_static) (zero velocity) it
    /// is the static `R = K u - f`. The inertia of the prescribed DOFs'
    /// rows, `M a`, is not included (the scheme keeps no acceleration): in
    /// a dynamic run the reactions are those of the current displacement
    /// and velocity, exact at rest. `None` if `body` is not a body of the
    /// problem. Allocates its result.
    pub fn reactions(&self, body: impl Into<BodyId>) -> Option<Reactions> {
        let b = self.body_index(body.into())?;
        let range = self.dof_map.body_dof_range(b);
        let rayleigh = self.bodies[b].rayleigh_damping().unwrap_or([0.0, 0.0]);
        let scheme = self.integrator.params().high_frequency_damping() * self.time_step();
        let velocity = self.velocity();
        Some(self.reaction_rows.of_body(
            b,
            [
                &self.displacement[range.clone()],
                &velocity[range.clone()],
                &self.load_all[range],
            ],
            [rayleigh[0], rayleigh[1] + scheme],
            &self.body_masses[b],
        ))
    }
}
