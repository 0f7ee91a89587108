//! The surface-contact cost case shared by `examples/scaling.rs` and
//! `benches/step.rs`: a block sliding on a longer block, non-matching
//! meshes, one pair per slave node.
//!
//! At refinement `r`: the lower (master) block `[0, 2] x [-0.25, 0]` with
//! `48 r x 6 r` elements, its bottom fixed; the upper (slave) block
//! `[0.1, 1.1] x [0, 0.25]` with `32 r x 8 r` elements (element sizes 1/24 r
//! and 1/32 r along the interface: no node of one surface meets one of the
//! other), launched at 1 m/s along the lower one, under gravity, with
//! `mu = 0.2`. About `1090 r^2` DOFs and `32 r + 1` slave nodes: `r = 3`
//! gives 1e4 DOFs, `r = 30` about 1e6 DOFs and 961 slave nodes. The time
//! step is `1e-3 / r` s, so the slave nodes cross a master segment about
//! every 40 steps at every size.
//!
//! `contact = false` builds the same two bodies with no pair (the upper
//! block falls freely): the plain step of the same model.

#![allow(dead_code)]

use contact2d::prelude::*;

/// Sliding speed (m/s).
pub const SPEED: f64 = 1.0;
/// Friction coefficient.
pub const FRICTION: f64 = 0.2;

/// The two blocks at refinement `r`, with a surface contact of `method`
/// when `contact` is true.
pub fn sliding_blocks(r: usize, method: SurfaceMethod, contact: bool) -> Result<Simulation, Error> {
    let material = Material::plane_strain(
        Isotropic {
            youngs_modulus: 1.0e7,
            poissons_ratio: 0.3,
            density: 1000.0,
        },
        1.0,
    )?;
    let lower_mesh = Mesh::rectangle([0.0, -0.25], [2.0, 0.25], 48 * r, 6 * r)?;
    let fixed = lower_mesh.edge_nodes(Edge::Bottom)?;
    let upper_mesh = Mesh::rectangle([0.1, 0.0], [1.0, 0.25], 32 * r, 8 * r)?;
    let mut builder = DynamicContactProblem::builder();
    let lower = builder.add_body(Body::new(lower_mesh, material).with_fixed_nodes(fixed));
    let upper =
        builder.add_body(Body::new(upper_mesh, material).with_initial_velocity([SPEED, 0.0]));
    if contact {
        builder = builder.surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            FRICTION,
            method,
        );
    }
    builder
        .with_gravity([0.0, -9.81])
        .with_time_step(1e-3 / r as f64)
        .build()
}
