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
//!     .with_integrator(KimKwak::trapezoidal())
//!     .with_time_step(0.005)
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
mod builder;
mod contact_results;
mod energies;
mod error;
mod facing;
mod loads;
mod motion;
mod observation;
mod penetration;
mod reactions;
pub mod results;
mod setup;
mod simulation;
mod statics;
mod validate;

pub use crate::contact::BodyId;
pub use adjust::InitialAdjustment;
pub use body::Body;
use builder::PairRequest;
pub use builder::{DynamicContactProblemBuilder, LoadFunction};
pub use contact_results::ContactResultant;
pub use energies::Energies;
pub use error::ProblemError;
pub use loads::{Load, Motion, MotionKind, Region, TimeFunction};
pub use observation::Observation;
pub use penetration::{PenetratedCounterpart, Penetration};
pub use reactions::Reactions;
pub use results::{wave_transit_time, WaveTransit};
pub use simulation::{Checkpoint, Simulation, SimulationError};
pub use statics::{QuasiStatic, RigidMode, RigidMotion, StaticError, StaticSolution};

/// The entry point of the high-level API; see the [module documentation](self).
#[derive(Debug)]
pub struct DynamicContactProblem;

impl DynamicContactProblem {
    /// Start describing a problem.
    pub fn builder() -> DynamicContactProblemBuilder {
        DynamicContactProblemBuilder::default()
    }
}
