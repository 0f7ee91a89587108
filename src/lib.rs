//! # contact2d
//!
//! Dynamic analysis of two-dimensional frictional contact between elastic
//! bodies: finite elements in space, the Kim–Kwak quadratic-in-time
//! integrator, and one linear complementarity problem (LCP) per time step
//! that decides, for every contact pair, whether it is open, sticking or
//! slipping (J. O. Kim and B. M. Kwak, *Computers & Structures*, 1996).
//!
//! ## A first model
//!
//! A soft plate, 8 cm x 4 cm, thrown obliquely at (0.1, -0.1) m/s onto the
//! rigid floor `y = 0` that its bottom edge touches at `t = 0`, with
//! Coulomb friction mu = 0.4 between its 17 bottom nodes and the floor (the
//! paper's Example 2):
//!
//! ```
//! use contact2d::prelude::*;
//!
//! # fn main() -> Result<(), contact2d::Error> {
//! // Geometry and material, in SI units (the library assumes none).
//! let mesh = Mesh::rectangle([0.0, 0.0], [0.08, 0.04], 16, 8)?;
//! let bottom = mesh.edge_nodes(Edge::Bottom)?;
//! let rubber = Isotropic { youngs_modulus: 1.0e4, poissons_ratio: 0.0, density: 1.0e4 };
//! let plate = Body::new(mesh, Material::plane_stress(rubber, 0.01)?) // 1 cm thick
//!     .with_initial_velocity([0.1, -0.1]);
//!
//! // The problem: bodies, contact, time integration, LCP solver.
//! let mut builder = DynamicContactProblem::builder();
//! let plate = builder.add_body(plate);
//! let mut simulation = builder
//!     .rigid_obstacle(Obstacle::floor(0.0)?, plate, bottom, Friction::coulomb(0.4)?)
//!     .with_integrator(KimKwak::trapezoidal()) // beta = 1/4, gamma = 1/2
//!     .with_time_step(0.005)
//!     .with_solver(Lemke::default())
//!     .build()?;
//!
//! // 40 steps; the observer sees the simulation after each one.
//! let mut slipping_steps = 0;
//! simulation.run_until(0.2, |s| {
//!     slipping_steps += usize::from(s.last_step().contact.status.contains(&PairStatus::Slip));
//! })?;
//!
//! // The plate has bounced off (upward momentum) and slid under friction.
//! assert!(simulation.momentum()[1] > 0.0);
//! assert!(slipping_steps > 0);
//! // The trapezoidal rule conserves energy up to the works of the contact
//! // forces and impulses: the balance closes to round-off.
//! let e = simulation.energies();
//! let residual = e.total() - simulation.initial_energy()
//!     - e.external_work - e.contact_work - e.impulse_energy_change;
//! assert!(residual.abs() <= 1e-10 * simulation.initial_energy());
//! # Ok(())
//! # }
//! ```
//!
//! ## Where to start
//!
//! - [`prelude`]: `use contact2d::prelude::*;` brings in the names above.
//! - [`DynamicContactProblem::builder`](problem::DynamicContactProblem::builder):
//!   bodies ([`Body`](problem::Body): a [`Mesh`](mesh::Mesh), a
//!   [`Material`](material::Material), initial velocity, fixed or prescribed
//!   nodes), contact ([`rigid_obstacle`](problem::DynamicContactProblemBuilder::rigid_obstacle),
//!   [`node_to_node`](problem::DynamicContactProblemBuilder::node_to_node),
//!   [`coincident_nodes`](problem::DynamicContactProblemBuilder::coincident_nodes),
//!   [`surface_contact`](problem::DynamicContactProblemBuilder::surface_contact)
//!   between [`Surface`](contact::Surface)s on any meshes),
//!   loads, the integrator ([`KimKwak`](integrator::KimKwak)), the time step
//!   and the LCP solver ([`Lemke`](lcp::Lemke) or [`Pgs`](lcp::Pgs)).
//! - [`Simulation`](problem::Simulation): `step()` or `run_until(t, observer)`;
//!   then displacements, velocities, per-pair forces, gaps and status
//!   ([`last_step`](problem::Simulation::last_step)), energies and works,
//!   momentum, checkpoints. A failed step is an [`Error`] that says why and
//!   leaves the simulation at its last good state.
//! - Statics: [`Simulation::solve_static`](problem::Simulation::solve_static)
//!   (the static frictional contact solution under the current loads),
//!   [`QuasiStatic`](problem::QuasiStatic) (load steps through
//!   pseudo-times) and
//!   [`start_from_equilibrium`](problem::DynamicContactProblemBuilder::start_from_equilibrium)
//!   (dynamics that start from the static state at `t = 0`).
//! - [`output::Recorder`]: `history.csv`, `pairs.csv`, `probes.csv` and a
//!   ParaView (`.vtu` + `.pvd`) series, one record per step.
//! - The examples (`cargo run --release --example oblique_plate`, and
//!   `rod_impact`, `round_plate`) are narrated programs that rebuild the
//!   paper's three problems ([`paper`]) and draw its figures.
//! - From Python: `pip install ./python` ([docs/python.md](https://github.com/contact2d/contact2d/blob/main/docs/python.md)).
//!
//! ## Limitations
//!
//! - Two dimensions only: plane stress or plane strain.
//! - Small strains (linear elasticity, no geometric stiffness): large
//!   rotations of a body are not represented. The contact geometry is
//!   updated at the start of each step on the current configuration: surface
//!   contacts search their pairs anew every step, so bodies may slide along
//!   each other over many elements; rigid-obstacle and node-to-node pairs are
//!   fixed when the problem is built, and node-to-node pairs keep their given
//!   normal.
//! - Linear elastic isotropic materials (nearly incompressible ones in
//!   plane strain without locking: the Q4's volumetric part is integrated
//!   selectively by default); linear and quadratic triangles and
//!   quadrilaterals (T3, Q4, T6, Q8, Q9), mixed within one order; meshes from
//!   the structured and mapped generators, their transforms, or Gmsh `.msh`
//!   files of versions 2.2, 4.0 and 4.1 ([`Mesh::from_gmsh`](mesh::Mesh::from_gmsh)).
//!   Surface contact takes linear edges only (quadratic meshes: obstacles
//!   and node-to-node pairs).
//! - Contact kinds: a node against a rigid obstacle (a half-plane or a
//!   polyline, [`Obstacle`](contact::Obstacle)); node-to-node between bodies
//!   with matching nodes; and surface contact between bodies with any meshes
//!   ([`Surface`](contact::Surface), node-to-segment or mortar rows,
//!   `surface_contact` on the builder). Self-contact (two surfaces of one
//!   body) is refused. The surfaces are open chains of boundary nodes.
//! - Friction is Coulomb's law with one coefficient per pair; no other
//!   friction law (rate- or state-dependent, anisotropic) is offered.
//! - Dynamics (the Kim–Kwak scheme, the paper's impact correction or the
//!   complementarity law, consistent, lumped or redistributed mass, Rayleigh
//!   damping), static and quasi-static analysis
//!   ([`Simulation::solve_static`](problem::Simulation::solve_static),
//!   [`QuasiStatic`](problem::QuasiStatic)); no modal or frequency-domain
//!   analysis, no thermal coupling.
//!
//! ## The crate's modules
//!
//! The crate is a pipeline of small modules, each with one job:
//!
//! | module | job |
//! |---|---|
//! | [`element`] | the element kinds (T3, Q4, T6, Q8, Q9): shape functions, Jacobian, quadrature, edges, validity check |
//! | [`mesh`] | nodes, elements of any kind, generators, transforms, Gmsh import, node sets |
//! | [`material`] | linear elastic isotropic material (plane stress / strain) |
//! | [`assembly`] | element matrices and global sparse `K`, `M`, loads, DOF map |
//! | [`contact`] | contact pairs, obstacles, the rows of `Dn`, `Dt`, the gaps, the frictional contact LCP |
//! | [`lcp`] | linear complementarity problems: Lemke, projected Gauss–Seidel, LCP files |
//! | [`integrator`] | the Kim–Kwak scheme with the impact correction |
//! | [`problem`] | the builder and the running [`Simulation`](problem::Simulation) |
//! | [`output`] | CSV time histories and VTK series for ParaView |
//! | [`paper`] | the paper's three benchmark problems, exactly as specified |
//! | [`reference`](mod@reference) | exact one-dimensional solutions (bars in unilateral contact) |
//!
//! ## Guides
//!
//! The [`docs`] module holds the crate's guides: [the formulation](docs::theory)
//! with the paper's equation numbers, [the validation](docs::validation)
//! against the paper and exact solutions, [the LCP solvers](docs::lcp),
//! [the finite elements](docs::finite_elements) and
//! [the benchmarks](docs::performance). Equation numbers in the
//! documentation, "(eq. N)", refer to the paper as corrected in
//! [`docs::theory`].

// Memory safety is the compiler's: the dense kernels reach AVX2 + FMA
// through pulp's safe dispatch (src/kernels.rs), and nothing else needs
// `unsafe`.
#![forbid(unsafe_code)]
#![deny(missing_docs)]
// Finite-element and LCP code is index arithmetic on several arrays at once
// (entry `2a + i` of an element matrix couples to `2b + j`; row `i` of a
// tableau against column `j` of the basis). Explicit index loops say that
// more plainly than zipped iterator chains, so the lint is off crate-wide
// rather than in each such file.
#![allow(clippy::needless_range_loop)]

pub mod assembly;
pub mod contact;
pub mod docs;
pub mod element;
pub mod error;
pub mod integrator;
mod kernels;
pub mod lcp;
mod linalg;
pub mod material;
pub mod mesh;
pub mod output;
pub mod paper;
pub mod problem;
pub mod reference;

pub use error::Error;
pub use linalg::FactorizationError;

/// The names most programs need.
pub mod prelude {
    pub use crate::assembly::MassMatrix;
    pub use crate::contact::{BodyId, Friction, Obstacle, PairStatus, Surface, SurfaceMethod};
    pub use crate::integrator::{Factorization, ImpactCorrection, KimKwak};
    pub use crate::lcp::{LcpSolver, Lemke, Pgs};
    pub use crate::material::{Isotropic, Material};
    pub use crate::mesh::{Edge, Mesh};
    pub use crate::problem::{
        Body, DynamicContactProblem, Energies, Load, Motion, Simulation, TimeFunction,
    };
    pub use crate::Error;
}

/// The README's Rust example, compiled and run as a doctest so that it
/// stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
