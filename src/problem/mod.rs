//! The high-level API: describe bodies, obstacles, contact pairs, loads and
//! the integrator with [`DynamicContactProblem::builder`], then drive the
//! [`Simulation`] it builds.
//!
//! ```no_run
//! use contact2d::prelude::*;
//!
//! # fn main() -> Result<(), contact2d::Error> {
//! // Example 2 of the paper: a plate falling obliquely on a rigid wall.
//! let mesh = Mesh::rectangle([0.0, 0.0], [0.08, 0.04], 16, 8)?;
//! let bottom = mesh.edge_nodes(Edge::Bottom)?;
//! let material = Isotropic { youngs_modulus: 1.0e4, poissons_ratio: 0.0, density: 1.0e4 };
//! let plate = Body::new(mesh, Material::plane_stress(material, 0.01)?) // 1 cm thick
//!     .with_initial_velocity([0.1, -0.1]);
//!
//! let mut builder = DynamicContactProblem::builder();
//! let plate = builder.add_body(plate);
//! let mut simulation = builder
//!     .rigid_obstacle(Obstacle::floor(0.0)?, plate, bottom, Friction::coulomb(0.4)?)
//!     .integrator(KimKwak::trapezoidal())
//!     .time_step(0.005)
//!     .build()?;
//!
//! simulation.run_until(0.2, |s| {
//!     let energy = s.energies();
//!     println!("t = {:.3}  kinetic = {:.3e}", s.time(), energy.kinetic);
//! })?;
//! # Ok(()) }
//! ```

mod adjust;
mod body;
mod energies;
mod loads;
mod motion;
mod observation;
pub mod results;
mod simulation;
mod statics;
mod validate;

pub use crate::contact::BodyId;
pub use adjust::InitialAdjustment;
pub use body::Body;
pub use energies::Energies;
pub use loads::{Load, Motion, MotionKind, Region, TimeFunction};
pub use observation::Observation;
pub use results::{wave_transit_time, WaveTransit};
pub use simulation::{Checkpoint, Simulation, SimulationError};
pub use statics::{QuasiStatic, RigidMode, RigidMotion, StaticError, StaticSolution};
pub use validate::Penetration;

use crate::assembly::{BodyRef, DofMap, MassMatrix, SystemMatrices};
use crate::contact::{ContactError, Counterpart, Obstacle, Surface, SurfaceMethod};
use crate::integrator::{Integrator, KimKwak, RayleighDamping};
use crate::lcp::{LcpSolver, Lemke};
use crate::mesh::MeshError;
use crate::Error;

/// A problem definition that is not valid, found by
/// [`DynamicContactProblemBuilder::build`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ProblemError {
    /// No body was added.
    #[error("the problem has no body")]
    NoBodies,
    /// No time step was given.
    #[error("no time step was given")]
    MissingTimeStep,
    /// A nodal field (initial displacement or velocity) has the wrong length.
    #[error("body {body}: the {field} has {found} values, expected {expected} (two per node)")]
    FieldLength {
        /// The body.
        body: usize,
        /// Which field.
        field: &'static str,
        /// Values given.
        found: usize,
        /// Values needed.
        expected: usize,
    },
    /// A nodal field or load contains a value that is not finite.
    #[error("body {body}: the {field} contains a value that is not finite")]
    NonFinite {
        /// The body (or the first body for loads).
        body: usize,
        /// Which field.
        field: &'static str,
    },
    /// A prescribed displacement names a node that does not exist, or a
    /// component other than 0 (x) or 1 (y).
    #[error("body {body}: cannot prescribe component {component} of node {node}")]
    InvalidPrescription {
        /// The body.
        body: usize,
        /// The node.
        node: usize,
        /// The component.
        component: usize,
    },
    /// A [`Load`] of a body that cannot be applied: `load` counts the
    /// body's [`Body::with_load`] calls from 0; `message` says what is
    /// wrong (an unknown set name lists the names the mesh has).
    #[error("body {body}, load {load}: {message}")]
    InvalidLoad {
        /// The body.
        body: usize,
        /// Which of its loads, counted from 0.
        load: usize,
        /// What is wrong.
        message: String,
    },
    /// A [`Motion`] of a body that cannot be applied: `motion` counts the
    /// body's [`Body::with_prescribed_motion`] calls from 0.
    #[error("body {body}, prescribed motion {motion}: {message}")]
    InvalidMotion {
        /// The body.
        body: usize,
        /// Which of its motions, counted from 0.
        motion: usize,
        /// What is wrong.
        message: String,
    },
    /// A degree of freedom prescribed twice (by two motions, or by a
    /// motion and a fixed or prescribed displacement).
    #[error(
        "body {body}: component {component} of node {node} is prescribed twice \
         (by a motion and another motion or prescribed displacement); keep one"
    )]
    ConflictingPrescription {
        /// The body.
        body: usize,
        /// The node.
        node: usize,
        /// The component (0 = x, 1 = y).
        component: usize,
    },
    /// Node-to-node pairing found no coincident nodes.
    #[error("bodies {first} and {second} have no coincident boundary nodes")]
    NoCoincidentNodes {
        /// First body.
        first: usize,
        /// Second body.
        second: usize,
    },
    /// A contact request that is invalid: its bare friction coefficient
    /// (found by [`Friction::coulomb`](crate::contact::Friction::coulomb)), its obstacle, bodies, normal or
    /// nodes, or a pair it makes (the error then names the pair, numbered
    /// over all requests, and its node). `request` counts the builder's
    /// calls of `rigid_obstacle`, `node_to_node`, `coincident_nodes` and `surface_contact`
    /// from 0, in the order they were made; `method` names the call.
    #[error("contact request {request} ({method}): {error}")]
    InvalidContactRequest {
        /// Which request, counted from 0.
        request: usize,
        /// The builder method that made it.
        method: &'static str,
        /// What is wrong.
        error: ContactError,
    },
    /// A body's Rayleigh damping ([`Body::with_rayleigh_damping`]) that is
    /// not finite or negative.
    #[error("body {body}: Rayleigh damping a = {a:e}, b = {b:e} is invalid: {hint}")]
    InvalidRayleighDamping {
        /// The body.
        body: usize,
        /// The mass coefficient `a` given.
        a: f64,
        /// The stiffness coefficient `b` given.
        b: f64,
        /// What is wrong, and what is likely meant.
        hint: &'static str,
    },
    /// Contact pairs that start inside their counterpart: a gap at `t = 0`
    /// below `-1e-9` times the element size (smaller gaps are round-off of
    /// bodies placed touching). Refused unless
    /// [`DynamicContactProblemBuilder::allow_initial_penetration`] is called.
    #[error("{}", validate::penetration_message(pairs))]
    InitialPenetration {
        /// Every penetrating pair, in pair order.
        pairs: Vec<Penetration>,
    },
    /// [`DynamicContactProblemBuilder::adjust_initial_penetration`] would
    /// move a node onto its counterpart so far that an element of its body
    /// inverts or collapses (the penetration is deeper than the element is
    /// thick there).
    #[error(
        "adjusting the initial penetration of body {body}: moving node {node} (pair {pair}) \
         by {depth:.3e} onto its counterpart makes the mesh invalid ({error}); the node is \
         deeper inside than its element is thick: move the body out before building, or \
         use a finer mesh near the contact"
    )]
    AdjustmentInvalidatesMesh {
        /// The body whose mesh the move invalidates.
        body: usize,
        /// The moved node of the offending element (the deepest, if
        /// several of its nodes moved).
        node: usize,
        /// The pair that asked for the move.
        pair: usize,
        /// How far the node would move (its penetration depth).
        depth: f64,
        /// What the mesh check found.
        error: MeshError,
    },
}

/// The entry point of the high-level API; see the [module documentation](self).
#[derive(Debug)]
pub struct DynamicContactProblem;

impl DynamicContactProblem {
    /// Start describing a problem.
    pub fn builder() -> DynamicContactProblemBuilder {
        DynamicContactProblemBuilder::default()
    }
}

/// A load: fills the external force vector `F(t)`, over all degrees of
/// freedom in the global numbering (body after body, two per node: x then
/// y; see [`Simulation::global_dof`]). The vector is zeroed before each
/// call.
pub type LoadFunction = Box<dyn FnMut(f64, &mut [f64]) + Send>;

#[derive(Debug, Clone)]
enum PairRequest {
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
    pub fn load(mut self, load: impl FnMut(f64, &mut [f64]) + Send + 'static) -> Self {
        self.loads.push(Box::new(load));
        self
    }

    /// Gravity on every body that has none of its own
    /// ([`Body::with_gravity`]): the acceleration `[gx, gy]`, a body force
    /// `rho g`, constant in time, computed once at build.
    pub fn gravity(mut self, acceleration: [f64; 2]) -> Self {
        self.gravity = Some(acceleration);
        self
    }

    /// Rayleigh damping `C = a M + b K` on every body that has none of its
    /// own ([`Body::with_rayleigh_damping`], which explains `a` and `b`);
    /// checked at build, the error naming the body.
    pub fn rayleigh_damping(mut self, a: f64, b: f64) -> Self {
        self.rayleigh_damping = Some([a, b]);
        self
    }

    /// The integrator and its settings (default: [`KimKwak::trapezoidal`]):
    /// the scheme, the mass matrix, the factorization, warm starts and the
    /// pair filter.
    pub fn integrator(mut self, integrator: KimKwak) -> Self {
        self.integrator = integrator;
        self
    }

    /// The integrator settings given so far, for example to change one of
    /// them: `builder.integrator(builder.integrator_settings().with_warm_start(false))`.
    pub fn integrator_settings(&self) -> KimKwak {
        self.integrator
    }

    /// The time step (required).
    pub fn time_step(mut self, dt: f64) -> Self {
        self.time_step = Some(dt);
        self
    }

    /// The smallest element transit time of the bodies added so far,
    /// `h / c` (see [`wave_transit_time`]): the time step that resolves a
    /// stress wave, as Examples 1 and 2 of the paper use it; `None` before
    /// the first body.
    pub fn suggested_time_step(&self) -> Option<f64> {
        wave_transit_time(&self.bodies).map(|w| w.time)
    }

    /// The LCP solver (default: [`Lemke::default`]).
    pub fn solver(mut self, solver: impl LcpSolver + 'static) -> Self {
        self.solver = Some(Box::new(solver));
        self
    }

    /// The LCP solver, boxed.
    pub fn boxed_solver(mut self, solver: Box<dyn LcpSolver>) -> Self {
        self.solver = Some(solver);
        self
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
    /// a prescribed [`Motion`]'s value at `t = 0` is not counted.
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
    /// The static solve's: [`StaticError`] as [`Error::Static`].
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
        let mut bodies: Vec<Body> = bodies
            .into_iter()
            .map(|body| match (body.rayleigh_damping(), rayleigh_damping) {
                (None, Some([a, b])) => body.with_rayleigh_damping(a, b),
                _ => body,
            })
            .collect();
        if bodies.is_empty() {
            return Err(ProblemError::NoBodies.into());
        }
        let dt = time_step.ok_or(ProblemError::MissingTimeStep)?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(crate::integrator::IntegratorError::InvalidTimeStep(dt).into());
        }
        for (b, body) in bodies.iter().enumerate() {
            body.validate(b)?;
        }
        if let Some(g) = gravity {
            if !g.iter().all(|v| v.is_finite()) {
                return Err(ProblemError::NonFinite {
                    body: 0,
                    field: "builder gravity",
                }
                .into());
            }
        }

        // Degrees of freedom and prescribed displacements.
        let nodes_per_body: Vec<usize> = bodies.iter().map(|b| b.mesh().num_nodes()).collect();
        let mut dof_map = DofMap::new(&nodes_per_body);
        for (b, body) in bodies.iter().enumerate() {
            for &(node, component, value) in body.prescribed() {
                dof_map.prescribe(b, node, component, value)?;
            }
        }
        // Moving DOFs are eliminated like fixed ones, at zero; the motion
        // driver carries their values (see `motion.rs`).
        let mut moving = Vec::new();
        let mut times = Vec::new();
        for (b, body) in bodies.iter().enumerate() {
            for (index, motion) in body.motions().iter().enumerate() {
                let nodes = motion.resolve(b, index, body.mesh())?;
                times.push(motion.time.clone());
                for node in nodes {
                    for component in (0..2).filter(|&c| motion.components[c]) {
                        let global = dof_map.global_dof(b, node, component)?;
                        if dof_map.free_index(global).is_none() {
                            return Err(ProblemError::ConflictingPrescription {
                                body: b,
                                node,
                                component,
                            }
                            .into());
                        }
                        dof_map.prescribe(b, node, component, 0.0)?;
                        let amplitude = motion.amplitude[component];
                        moving.push((b, node, component, amplitude, motion.kind, times.len() - 1));
                    }
                }
            }
        }
        // Loads: their nodal forces once, here (again if the adjustment
        // below moves nodes: areas and edge lengths change).
        let compile_loads = |bodies: &[Body]| -> Result<Vec<_>, Error> {
            let mut compiled = Vec::new();
            for (b, body) in bodies.iter().enumerate() {
                let offset = dof_map.body_dof_range(b).start;
                let (mesh, material) = (body.mesh(), body.material());
                if let Some(g) = body.gravity().or(gravity) {
                    let weight = Load::acceleration(g);
                    compiled.push(loads::compile_load(
                        &weight,
                        b,
                        usize::MAX,
                        mesh,
                        material,
                        offset,
                    )?);
                }
                for (index, load) in body.loads().iter().enumerate() {
                    compiled.push(loads::compile_load(load, b, index, mesh, material, offset)?);
                }
            }
            Ok(compiled)
        };
        let mut compiled = compile_loads(&bodies)?;

        // Contact pairs (made again from the adjusted meshes).
        let make_contact =
            |bodies: &[Body]| validate::contact_set(bodies, &obstacles, &pairs, &dof_map);
        let (mut contact, mut request_of_pair) = make_contact(&bodies)?;

        // Initial state.
        let mut displacement_all = vec![0.0; dof_map.num_dofs()];
        let mut velocity_all = vec![0.0; dof_map.num_dofs()];
        for (b, body) in bodies.iter().enumerate() {
            let range = dof_map.body_dof_range(b);
            body.initial_displacement_into(&mut displacement_all[range.clone()]);
            body.initial_velocity_into(&mut velocity_all[range]);
        }
        for (dof, value) in dof_map.prescribed().collect::<Vec<_>>() {
            displacement_all[dof] = value;
            velocity_all[dof] = 0.0;
        }

        // The strain-free adjustment: the gaps of a throw-away contact set
        // updated to the initial displacement say which nodes to move;
        // the meshes change, and with them the contact set and the loads.
        let mut initial_adjustments = Vec::new();
        if adjust_initial_penetration {
            contact.update(&displacement_all);
            let penetrating = validate::initial_penetrations(&bodies, &contact, &request_of_pair);
            initial_adjustments = adjust::adjust_penetrations(&mut bodies, &contact, &penetrating)?;
            (contact, request_of_pair) = make_contact(&bodies)?;
            if !initial_adjustments.is_empty() {
                compiled = compile_loads(&bodies)?;
            }
        }

        // The redistributed mass takes the mass off the contact nodes: the
        // first node of every pair, and both nodes of a node-to-node pair.
        let mass: MassMatrix = integrator.mass_matrix();
        let mut massless: Vec<Vec<bool>> = bodies
            .iter()
            .map(|b| vec![false; b.mesh().num_nodes()])
            .collect();
        if mass == MassMatrix::Redistributed {
            for pair in contact.pairs() {
                massless[pair.node.body][pair.node.node] = true;
                if let Counterpart::Node { node, .. } = pair.counterpart {
                    massless[node.body][node.node] = true;
                }
            }
        }
        let driver = if moving.is_empty() {
            None
        } else {
            let d =
                motion::MotionDriver::new(&bodies, &dof_map, mass, &massless, &moving, times, dt)?;
            d.write(&d.u, &mut displacement_all);
            d.write(&d.v, &mut velocity_all);
            Some(d)
        };
        let mut displacement = vec![0.0; dof_map.num_free()];
        let mut velocity = vec![0.0; dof_map.num_free()];
        dof_map.gather(&displacement_all, &mut displacement);
        dof_map.gather(&velocity_all, &mut velocity);

        // Geometry at t = 0; the integrator builds its operators from it (and
        // remembers the rows' version they are for).
        contact.update(&displacement_all);
        if !allow_initial_penetration {
            let penetrating = validate::initial_penetrations(&bodies, &contact, &request_of_pair);
            if !penetrating.is_empty() {
                return Err(ProblemError::InitialPenetration { pairs: penetrating }.into());
            }
        }

        // Matrices and the integrator.
        let body_refs: Vec<BodyRef<'_>> = bodies
            .iter()
            .map(|b| BodyRef {
                mesh: b.mesh(),
                material: b.material(),
            })
            .collect();
        let matrices = if mass == MassMatrix::Redistributed {
            let contact_nodes: Vec<(usize, usize)> = massless
                .iter()
                .enumerate()
                .flat_map(|(b, nodes)| {
                    nodes
                        .iter()
                        .enumerate()
                        .filter(|(_, &m)| m)
                        .map(move |(n, _)| (b, n))
                })
                .collect();
            SystemMatrices::assemble_redistributed(&body_refs, &dof_map, &contact_nodes)?
        } else {
            SystemMatrices::assemble(&body_refs, &dof_map, mass)?
        };
        let coefficients: Vec<[f64; 2]> = bodies
            .iter()
            .map(|b| b.rayleigh_damping().unwrap_or([0.0, 0.0]))
            .collect();
        let damping = RayleighDamping::per_body(&dof_map, &coefficients)?;
        let stepper = Integrator::new_with_damping(
            integrator,
            dt,
            matrices,
            Some(&damping),
            &contact,
            displacement,
            velocity,
        )?;
        let solver = solver.unwrap_or_else(|| Box::new(Lemke::default()));
        let mut simulation = Simulation::new(
            bodies,
            dof_map,
            contact,
            stepper,
            solver,
            loads,
            compiled,
            driver,
            displacement_all,
            velocity_all,
        )?;
        simulation.initial_adjustments = initial_adjustments;
        if start_from_equilibrium {
            simulation.start_from_equilibrium()?;
        }
        Ok(simulation)
    }
}

impl PairRequest {
    /// The builder method that made the request, for error messages.
    fn method(&self) -> &'static str {
        match self {
            PairRequest::Obstacle { .. } => "rigid_obstacle",
            PairRequest::Nodes { .. } => "node_to_node",
            PairRequest::Coincident { .. } => "coincident_nodes",
            PairRequest::Surface { .. } => "surface_contact",
        }
    }
}
