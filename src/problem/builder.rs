//! [`DynamicContactProblemBuilder`]: the description of a problem, its
//! settings and parts; [`build`](DynamicContactProblemBuilder::build)
//! validates it and returns the [`Simulation`] at `t = 0`, in the stages of
//! `setup.rs`.
//!
//! Settings are `with_*` calls that take the value and never fail: build
//! checks them all, and its error names the setting (the crate's one
//! naming rule for settings, shared by [`Body`], [`KimKwak`] and the LCP
//! solvers). Parts are added by what they are (`body`, `rigid_obstacle`,
//! `surface_contact`, ...), switches by what they do
//! (`start_from_equilibrium`).

use super::results::wave_transit_time;
use super::simulation::SimulationParts;
use super::{facing, penetration, setup, Body, BodyId, ProblemError, Simulation};
use crate::contact::{Obstacle, Surface, SurfaceMethod};
use crate::integrator::{Integrator, KimKwak};
use crate::lcp::{LcpSolver, Lemke};
use crate::Error;

/// A load: fills the external force vector `F(t)`, over all degrees of
/// freedom in the global numbering (body after body, two per node: x then
/// y; see [`Simulation::global_dof`]). The vector is zeroed before each
/// call.
pub type LoadFunction = Box<dyn FnMut(f64, &mut [f64]) + Send>;

#[derive(Debug, Clone)]
pub(super) enum PairRequest {
    Obstacle {
        obstacle: usize,
        body: usize,
        nodes: Vec<usize>,
        friction: f64,
    },
    Nodes {
        first: usize,
        second: usize,
        pairs: Vec<(usize, usize)>,
        normal: [f64; 2],
        friction: f64,
    },
    Coincident {
        first: usize,
        second: usize,
        normal: [f64; 2],
        friction: f64,
    },
    Surface {
        slave: Surface,
        master: Surface,
        friction: f64,
        method: SurfaceMethod,
    },
}

/// Describes a problem; [`build`](DynamicContactProblemBuilder::build)
/// validates it and returns a ready [`Simulation`].
#[derive(Default)]
pub struct DynamicContactProblemBuilder {
    bodies: Vec<Body>,
    obstacles: Vec<Obstacle>,
    pairs: Vec<PairRequest>,
    loads: Vec<LoadFunction>,
    gravity: Option<[f64; 2]>,
    rayleigh_damping: Option<[f64; 2]>,
    integrator: KimKwak,
    time_step: Option<f64>,
    solver: Option<Box<dyn LcpSolver>>,
    allow_initial_penetration: bool,
    adjust_initial_penetration: bool,
    start_from_equilibrium: bool,
}

impl std::fmt::Debug for DynamicContactProblemBuilder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DynamicContactProblemBuilder")
            .field("bodies", &self.bodies.len())
            .field("obstacles", &self.obstacles)
            .field("pairs", &self.pairs)
            .field("loads", &self.loads.len())
            .field("gravity", &self.gravity)
            .field("rayleigh_damping", &self.rayleigh_damping)
            .field("integrator", &self.integrator)
            .field("time_step", &self.time_step)
            .field("solver", &self.solver)
            .field("allow_initial_penetration", &self.allow_initial_penetration)
            .field(
                "adjust_initial_penetration",
                &self.adjust_initial_penetration,
            )
            .field("start_from_equilibrium", &self.start_from_equilibrium)
            .finish()
    }
}

impl DynamicContactProblemBuilder {
    /// Add a body and return its id, by which contact pairs and the
    /// simulation's per-body queries name it. Bodies are numbered 0, 1, ...
    /// in the order added.
    pub fn add_body(&mut self, body: Body) -> BodyId {
        self.bodies.push(body);
        BodyId::new(self.bodies.len() - 1)
    }

    /// Add a body, in a chain of calls; its id is its number in the order
    /// added (0, 1, ...). See [`add_body`](Self::add_body) to get the id.
    pub fn body(mut self, body: Body) -> Self {
        self.add_body(body);
        self
    }

    /// A rigid obstacle, with the nodes of `body` that may touch it (one
    /// pair per node, numbered in the order given) and their friction: a
    /// [`Friction`](crate::contact::Friction) or a bare coefficient, checked by
    /// [`build`](Self::build).
    pub fn rigid_obstacle(
        mut self,
        obstacle: Obstacle,
        body: impl Into<BodyId>,
        nodes: impl IntoIterator<Item = usize>,
        friction: impl Into<f64>,
    ) -> Self {
        self.obstacles.push(obstacle);
        self.pairs.push(PairRequest::Obstacle {
            obstacle: self.obstacles.len() - 1,
            body: body.into().index(),
            nodes: nodes.into_iter().collect(),
            friction: friction.into(),
        });
        self
    }

    /// Node-to-node pairs between body `first` and body `second`:
    /// `(node of first, node of second)`, with `normal` the outward normal
    /// of `second` at its nodes (`docs/theory.md`: a compressive force
    /// pushes the first body's node along `+normal`), and their friction:
    /// a [`Friction`](crate::contact::Friction) or a bare coefficient, checked by
    /// [`build`](Self::build).
    pub fn node_to_node(
        mut self,
        first: impl Into<BodyId>,
        second: impl Into<BodyId>,
        pairs: Vec<(usize, usize)>,
        normal: [f64; 2],
        friction: impl Into<f64>,
    ) -> Self {
        self.pairs.push(PairRequest::Nodes {
            first: first.into().index(),
            second: second.into().index(),
            pairs,
            normal,
            friction: friction.into(),
        });
        self
    }

    /// Node-to-node pairs between all coincident boundary nodes of two
    /// bodies (found at build time, within a relative tolerance of 1e-6 of
    /// the element size), numbered in the order of the first body's nodes;
    /// `friction` as in [`node_to_node`](Self::node_to_node).
    pub fn coincident_nodes(
        mut self,
        first: impl Into<BodyId>,
        second: impl Into<BodyId>,
        normal: [f64; 2],
        friction: impl Into<f64>,
    ) -> Self {
        self.pairs.push(PairRequest::Coincident {
            first: first.into().index(),
            second: second.into().index(),
            normal,
            friction: friction.into(),
        });
        self
    }

    /// Contact between two surfaces of two bodies, on any meshes: every
    /// node of `slave` is a pair against the closest point of `master`'s
    /// segments (for [`SurfaceMethod::NodeToSegment`]; see
    /// `docs/theory.md`, "Node-to-segment rows"), or against the master
    /// nodes under its support through the mortar integrals (for
    /// [`SurfaceMethod::Mortar`], which transmits a uniform pressure exactly
    /// across non-matching meshes; `docs/theory.md`, section 8), found
    /// again at every step in the current configuration, so the bodies may
    /// slide over many elements. The normal is the master surface's outward
    /// normal, from its mesh (for `Mortar`, minus the slave surface's
    /// averaged nodal normal). `friction` as in [`rigid_obstacle`](Self::rigid_obstacle).
    ///
    /// The pairs of all surface contacts are numbered after the pairs of
    /// the other requests, slave node after slave node in the
    /// counterclockwise order of the slave surface. Every node of both
    /// surfaces is a contact degree of freedom from the start, so the
    /// factorization does not change as the pairs move. A slave node with
    /// no master point within the search radius (or beyond the master
    /// surface's ends) is simply not in contact
    /// ([`ContactSet::is_active`](crate::contact::ContactSet::is_active)).
    ///
    /// Errors at [`build`](Self::build): a surface that is not a chain of
    /// consecutive boundary nodes, unknown bodies or nodes, both surfaces
    /// on one body (self-contact is not supported).
    pub fn surface_contact(
        mut self,
        slave: Surface,
        master: Surface,
        friction: impl Into<f64>,
        method: SurfaceMethod,
    ) -> Self {
        self.pairs.push(PairRequest::Surface {
            slave,
            master,
            friction: friction.into(),
            method,
        });
        self
    }

    /// Add an external load `F(t)` (see [`LoadFunction`]); several loads add up.
    pub fn with_load(mut self, load: impl FnMut(f64, &mut [f64]) + Send + 'static) -> Self {
        self.loads.push(Box::new(load));
        self
    }

    /// Gravity on every body that has none of its own
    /// ([`Body::with_gravity`]): the acceleration `[gx, gy]`, a body force
    /// `rho g`, constant in time, computed once at build (which refuses
    /// one that is not finite, [`ProblemError::InvalidGravity`]).
    pub fn with_gravity(mut self, acceleration: [f64; 2]) -> Self {
        self.gravity = Some(acceleration);
        self
    }

    /// Rayleigh damping `C = a M + b K` on every body that has none of its
    /// own ([`Body::with_rayleigh_damping`], which explains `a` and `b`);
    /// checked at build, the error naming the body.
    pub fn with_rayleigh_damping(mut self, a: f64, b: f64) -> Self {
        self.rayleigh_damping = Some([a, b]);
        self
    }

    /// The integrator and its settings (default: [`KimKwak::default`], the
    /// trapezoidal rule with a high-frequency damping and the
    /// complementarity impact law at impacts only, so that bodies come to
    /// rest and no impulse adds energy; [`KimKwak::trapezoidal`] is the
    /// paper's scheme): the scheme, the mass matrix, the factorization,
    /// warm starts and the pair filter.
    pub fn with_integrator(mut self, integrator: KimKwak) -> Self {
        self.integrator = integrator;
        self
    }

    /// The integrator settings given so far, for example to change one of
    /// them:
    ///
    /// ```
    /// # use contact2d::prelude::*;
    /// let builder = DynamicContactProblem::builder();
    /// let settings = builder.integrator_settings().with_warm_start(false);
    /// let builder = builder.with_integrator(settings);
    /// assert!(!builder.integrator_settings().warm_start());
    /// ```
    pub fn integrator_settings(&self) -> KimKwak {
        self.integrator
    }

    /// The time step (required; checked at build: finite and positive).
    pub fn with_time_step(mut self, dt: f64) -> Self {
        self.time_step = Some(dt);
        self
    }

    /// The time step given so far, if any.
    pub fn time_step_setting(&self) -> Option<f64> {
        self.time_step
    }

    /// The gravity given to the builder so far, if any (the bodies' own
    /// are [`Body::gravity`]).
    pub fn gravity_setting(&self) -> Option<[f64; 2]> {
        self.gravity
    }

    /// The Rayleigh damping `[a, b]` given to the builder so far, if any
    /// (the bodies' own are [`Body::rayleigh_damping`]).
    pub fn rayleigh_damping_setting(&self) -> Option<[f64; 2]> {
        self.rayleigh_damping
    }

    /// The bodies added so far, in the order added (their ids).
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The smallest element transit time of the bodies added so far,
    /// `h / c` (see [`wave_transit_time`]): the time step that resolves a
    /// stress wave, as Examples 1 and 2 of the paper use it; `None` before
    /// the first body.
    pub fn suggested_time_step(&self) -> Option<f64> {
        wave_transit_time(&self.bodies).map(|w| w.time)
    }

    /// The LCP solver of the contact LCPs (default: [`Lemke::default`]);
    /// its settings are checked at build. The impulse LCP of
    /// [`ImpactCorrection::Complementarity`](crate::integrator::ImpactCorrection::Complementarity)
    /// is solved by a [`Lemke`] of its own whatever solver is given here
    /// (it is small, and a solver of its own keeps this one's warm start
    /// for the contact LCP).
    pub fn with_solver(mut self, solver: impl LcpSolver + 'static) -> Self {
        self.solver = Some(Box::new(solver));
        self
    }

    /// The LCP solver, boxed.
    pub fn with_boxed_solver(mut self, solver: Box<dyn LcpSolver>) -> Self {
        self.solver = Some(solver);
        self
    }

    /// The LCP solver given so far, if any (`None`: [`Lemke::default`]).
    pub fn solver_setting(&self) -> Option<&dyn LcpSolver> {
        self.solver.as_deref()
    }

    /// Accept pairs that start inside their counterpart (by default
    /// [`build`](Self::build) refuses them with
    /// [`ProblemError::InitialPenetration`]): the first step pushes the
    /// nodes out with the paper's impact impulses, which may add energy
    /// (the impulses close the whole gap at once, so the body leaves with
    /// a velocity it did not have). Meant for meshes that overlap by
    /// round-off or by construction where that energy does not matter.
    /// To remove an overlap without adding energy, see
    /// [`adjust_initial_penetration`](Self::adjust_initial_penetration).
    pub fn allow_initial_penetration(mut self) -> Self {
        self.allow_initial_penetration = true;
        self
    }

    /// Remove initial penetrations without strain or energy (the
    /// strain-free adjustment of Abaqus's `ADJUST`, LS-DYNA's initial
    /// penetration check): before assembly, the first node of every
    /// obstacle or node-to-node pair that starts inside its counterpart
    /// (as [`ProblemError::InitialPenetration`] counts it) moves along the
    /// pair's normal onto it. The mesh's reference coordinates move, not
    /// the displacement: the body starts unstrained, with its given
    /// velocity, touching instead of overlapping, so no energy is created.
    /// Matrices and loads are the adjusted mesh's;
    /// [`Simulation::initial_adjustments`] lists the moves. Surface pairs
    /// are not moved (still refused, or accepted with
    /// [`allow_initial_penetration`](Self::allow_initial_penetration)), and
    /// a prescribed [`Motion`](super::Motion)'s value at `t = 0` is not counted.
    ///
    /// ```
    /// use contact2d::prelude::*;
    /// # fn main() -> Result<(), contact2d::Error> {
    /// // A plate whose bottom is 2 mm below the floor y = 0.
    /// let mesh = Mesh::rectangle([0.0, -0.002], [0.08, 0.04], 4, 2)?;
    /// let bottom = mesh.edge_nodes(Edge::Bottom)?;
    /// let soft = Isotropic { youngs_modulus: 1e4, poissons_ratio: 0.0, density: 1e4 };
    /// let mut builder = DynamicContactProblem::builder();
    /// let plate = builder.add_body(Body::new(mesh, Material::plane_stress(soft, 0.01)?));
    /// let simulation = builder
    ///     .rigid_obstacle(Obstacle::floor(0.0)?, plate, bottom, 0.0)
    ///     .time_step(1e-3)
    ///     .adjust_initial_penetration()
    ///     .build()?;
    /// let moved = simulation.initial_adjustments();
    /// assert_eq!(moved.len(), 5);
    /// assert!(moved.iter().all(|m| (m.distance - 0.002).abs() < 1e-12 && m.to[1] == 0.0));
    /// # Ok(()) }
    /// ```
    ///
    /// # Errors (from [`build`](Self::build))
    /// [`ProblemError::AdjustmentInvalidatesMesh`] if a move inverts or
    /// collapses an element, naming the body, the node and its depth.
    pub fn adjust_initial_penetration(mut self) -> Self {
        self.adjust_initial_penetration = true;
        self
    }

    /// Start the dynamics from static equilibrium: before the first step,
    /// solve the static contact problem under the loads at `t = 0` (with
    /// contact and friction, see [`Simulation::solve_static`]) and start
    /// from that displacement, with the initial velocities given to the
    /// bodies (zero if none) superposed. The report of step 0
    /// ([`Simulation::last_step`]) then holds the static contact forces,
    /// and the energies start from the static elastic energy.
    ///
    /// ```
    /// use contact2d::prelude::*;
    /// # fn main() -> Result<(), contact2d::Error> {
    /// // A block resting on a floor: started from equilibrium it stays at rest.
    /// let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 4, 2)?;
    /// let bottom = mesh.edge_nodes(Edge::Bottom)?;
    /// let steel = Isotropic { youngs_modulus: 2e11, poissons_ratio: 0.3, density: 7800.0 };
    /// let mut builder = DynamicContactProblem::builder();
    /// let block = builder.add_body(Body::new(mesh, Material::plane_stress(steel, 0.01)?));
    /// let mut simulation = builder
    ///     .rigid_obstacle(Obstacle::floor(0.0)?, block, bottom, Friction::coulomb(0.5)?)
    ///     .gravity([0.0, -9.81])
    ///     .time_step(1e-5)
    ///     .start_from_equilibrium()
    ///     .build()?;
    /// assert!(simulation.last_step().contact.normal_force.iter().all(|&p| p > 0.0));
    /// simulation.run_until(1e-3, |_| ())?;
    /// let e = simulation.energies();
    /// assert!(e.kinetic < 1e-12 * e.elastic);
    /// # Ok(()) }
    /// ```
    ///
    /// # Errors (from [`build`](Self::build))
    /// The static solve's: [`StaticError`](super::StaticError) as [`Error::Static`].
    pub fn start_from_equilibrium(mut self) -> Self {
        self.start_from_equilibrium = true;
        self
    }

    /// Validate the description, assemble and factor the matrices, and
    /// return the simulation at `t = 0`.
    pub fn build(self) -> Result<Simulation, Error> {
        let DynamicContactProblemBuilder {
            bodies,
            obstacles,
            pairs,
            loads,
            gravity,
            rayleigh_damping,
            integrator,
            time_step,
            solver,
            allow_initial_penetration,
            adjust_initial_penetration,
            start_from_equilibrium,
        } = self;
        let (mut bodies, dt) = setup::checked_bodies(
            bodies,
            rayleigh_damping,
            time_step,
            gravity,
            solver.as_deref(),
        )?;
        let requests = setup::Requests {
            obstacles: &obstacles,
            pairs: &pairs,
            gravity,
        };
        let (dof_map, moving, times) = setup::degrees_of_freedom(&bodies)?;
        let mut products = setup::mesh_products(&bodies, &requests, &dof_map)?;
        let (mut displacement_all, mut velocity_all) = setup::initial_state(&bodies, &dof_map);
        let initial_adjustments = if adjust_initial_penetration {
            setup::adjust_initial_penetrations(
                &mut bodies,
                &requests,
                &dof_map,
                &displacement_all,
                &mut products,
            )?
        } else {
            Vec::new()
        };
        let mass = integrator.mass_matrix();
        let massless = setup::massless_nodes(&bodies, &products.contact, mass);
        let driver = setup::motion_driver(
            &bodies,
            &dof_map,
            mass,
            &massless,
            (moving, times),
            dt,
            (&mut displacement_all, &mut velocity_all),
        )?;

        // Geometry at t = 0; the integrator builds its operators from it (and
        // remembers the rows' version they are for).
        let setup::MeshProducts {
            mut contact,
            request_of_pair,
            loads: compiled,
        } = products;
        contact.update(&displacement_all);
        facing::check_facing(
            &bodies,
            &contact,
            &pairs,
            &request_of_pair,
            &dof_map,
            &displacement_all,
        )
        .map_err(|(request, error)| ProblemError::InvalidContactRequest {
            request,
            method: pairs[request].method(),
            error,
        })?;
        if !allow_initial_penetration {
            let penetrating = penetration::initial_penetrations(
                &bodies,
                &contact,
                &request_of_pair,
                &dof_map,
                &displacement_all,
            );
            if !penetrating.is_empty() {
                return Err(ProblemError::InitialPenetration { pairs: penetrating }.into());
            }
        }

        let (matrices, damping) = setup::matrices(&bodies, &dof_map, mass, &massless)?;
        let mut displacement = vec![0.0; dof_map.free_dof_count()];
        let mut velocity = vec![0.0; dof_map.free_dof_count()];
        dof_map.gather(&displacement_all, &mut displacement);
        dof_map.gather(&velocity_all, &mut velocity);
        let stepper = Integrator::new_with_damping(
            integrator,
            dt,
            matrices,
            Some(&damping),
            &contact,
            displacement,
            velocity,
        )?;
        let mut simulation = Simulation::new(SimulationParts {
            bodies,
            dof_map,
            contact,
            integrator: stepper,
            solver: solver.unwrap_or_else(|| Box::new(Lemke::default())),
            loads,
            compiled,
            motion: driver,
            displacement: displacement_all,
            velocity: velocity_all,
            initial_adjustments,
            request_of_pair,
            request_kinds: pairs.iter().map(PairRequest::method).collect(),
        })?;
        if start_from_equilibrium {
            simulation.start_from_equilibrium()?;
        }
        Ok(simulation)
    }
    /// Renamed [`with_load`](Self::with_load).
    #[deprecated(since = "0.2.0", note = "renamed `with_load`")]
    pub fn load(self, load: impl FnMut(f64, &mut [f64]) + Send + 'static) -> Self {
        self.with_load(load)
    }

    /// Renamed [`with_gravity`](Self::with_gravity).
    #[deprecated(since = "0.2.0", note = "renamed `with_gravity`")]
    pub fn gravity(self, acceleration: [f64; 2]) -> Self {
        self.with_gravity(acceleration)
    }

    /// Renamed [`with_rayleigh_damping`](Self::with_rayleigh_damping).
    #[deprecated(since = "0.2.0", note = "renamed `with_rayleigh_damping`")]
    pub fn rayleigh_damping(self, a: f64, b: f64) -> Self {
        self.with_rayleigh_damping(a, b)
    }

    /// Renamed [`with_integrator`](Self::with_integrator).
    #[deprecated(since = "0.2.0", note = "renamed `with_integrator`")]
    pub fn integrator(self, integrator: KimKwak) -> Self {
        self.with_integrator(integrator)
    }

    /// Renamed [`with_time_step`](Self::with_time_step).
    #[deprecated(since = "0.2.0", note = "renamed `with_time_step`")]
    pub fn time_step(self, dt: f64) -> Self {
        self.with_time_step(dt)
    }

    /// Renamed [`with_solver`](Self::with_solver).
    #[deprecated(since = "0.2.0", note = "renamed `with_solver`")]
    pub fn solver(self, solver: impl LcpSolver + 'static) -> Self {
        self.with_solver(solver)
    }

    /// Renamed [`with_boxed_solver`](Self::with_boxed_solver).
    #[deprecated(since = "0.2.0", note = "renamed `with_boxed_solver`")]
    pub fn boxed_solver(self, solver: Box<dyn LcpSolver>) -> Self {
        self.with_boxed_solver(solver)
    }
}

impl PairRequest {
    /// The builder method that made the request, for error messages.
    pub(super) fn method(&self) -> &'static str {
        match self {
            PairRequest::Obstacle { .. } => "rigid_obstacle",
            PairRequest::Nodes { .. } => "node_to_node",
            PairRequest::Coincident { .. } => "coincident_nodes",
            PairRequest::Surface { .. } => "surface_contact",
        }
    }
}
