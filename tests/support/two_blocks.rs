//! The two-block models of the surface-contact tests, shared by the test
//! binaries that use them (each includes this file by path, `#[path =
//! "../support/two_blocks.rs"] mod two_blocks;`), so that the dynamics
//! checks, the allocation counts and the output checks run on one model.

// Each binary uses a part of it.
#![allow(dead_code)]

use contact2d::prelude::*;
use contact2d::problem::DynamicContactProblemBuilder;

/// Gravity (m/s^2).
pub const G: f64 = 9.81;

/// The stacked blocks' material: plane strain, E = 1 MPa, nu = 0.3,
/// rho = 1000 kg/m^3, unit thickness.
pub fn soft() -> Material {
    Material::plane_strain(
        Isotropic {
            youngs_modulus: 1.0e6,
            poissons_ratio: 0.3,
            density: 1000.0,
        },
        1.0,
    )
    .unwrap()
}

/// The lower and upper meshes of [`stacked`].
pub fn stacked_meshes(x0: f64, w: f64) -> (Mesh, Mesh) {
    (
        Mesh::rectangle([0.0, -0.5], [1.0, 0.5], 7, 4).unwrap(),
        Mesh::rectangle([x0, 0.0], [w, 0.3], 5, 3).unwrap(),
    )
}

/// A lower block `[0, 1] x [-0.5, 0]` (7 x 4 elements, bottom fixed) and
/// an upper block `[x0, x0 + w] x [0, 0.3]` (5 x 3 elements) on it, both
/// [`soft`]; no contact yet.
pub fn stacked(x0: f64, w: f64) -> (DynamicContactProblemBuilder, BodyId, BodyId) {
    let (lower_mesh, upper_mesh) = stacked_meshes(x0, w);
    let fixed = lower_mesh.edge_nodes(Edge::Bottom).unwrap();
    let mut builder = DynamicContactProblem::builder();
    let lower = builder.add_body(Body::new(lower_mesh, soft()).with_fixed_nodes(fixed));
    let upper = builder.add_body(Body::new(upper_mesh, soft()));
    (builder, lower, upper)
}

/// A block `[0.1, 0.4] x [0, 0.15]` (6 x 3 elements) launched at `v0`
/// along a longer block `[0, 4] x [-0.2, 0]` (80 x 4 elements, 0.05 m
/// each, bottom fixed; E = 10 MPa, nu = 0.3, rho = 1000 kg/m^3, plane
/// strain) through a surface contact of `method` with friction `mu`, under
/// gravity, `dt = 1 ms`; the integrator is the caller's. Returns the
/// builder and the sliding block.
pub fn sliding_block(
    v0: f64,
    mu: f64,
    method: SurfaceMethod,
) -> (DynamicContactProblemBuilder, BodyId) {
    let stiff = Material::plane_strain(
        Isotropic {
            youngs_modulus: 1.0e7,
            poissons_ratio: 0.3,
            density: 1000.0,
        },
        1.0,
    )
    .unwrap();
    let lower_mesh = Mesh::rectangle([0.0, -0.2], [4.0, 0.2], 80, 4).unwrap();
    let fixed = lower_mesh.edge_nodes(Edge::Bottom).unwrap();
    let upper_mesh = Mesh::rectangle([0.1, 0.0], [0.3, 0.15], 6, 3).unwrap();
    let mut builder = DynamicContactProblem::builder();
    let lower = builder.add_body(Body::new(lower_mesh, stiff).with_fixed_nodes(fixed));
    let upper = builder.add_body(Body::new(upper_mesh, stiff).with_initial_velocity([v0, 0.0]));
    let builder = builder
        .surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            mu,
            method,
        )
        .with_gravity([0.0, -G])
        .with_time_step(1e-3);
    (builder, upper)
}
