//! A nearly incompressible seal pressed onto a rigid flat (the model of
//! `examples/rubber_seal.rs`: the Hertz example's mesh and load, 10 Q4 on
//! Hertz's half-width, frictionless, static): at `nu = 0.4999` the default
//! (selective) Q4 is on Hertz's half-width and peak pressure, the standard
//! Q4 locks.

#[allow(dead_code)]
#[path = "../../examples/common/hertz.rs"]
mod model;

use contact2d::material::VolumetricIntegration;
use contact2d::prelude::*;
use model::{cylinder_mesh, fit, nodal_pressure, A, E, R};

/// Errors of the fitted half-width and peak pressure against Hertz, and
/// the vertical force balance.
fn seal(nu: f64, integration: VolumetricIntegration) -> (f64, f64, f64) {
    let (mesh, candidates) = cylinder_mesh(10);
    let rubber = Isotropic {
        youngs_modulus: E,
        poissons_ratio: nu,
        density: 1.0,
    };
    let material = Material::plane_strain(rubber, 1.0)
        .unwrap()
        .with_volumetric_integration(integration);
    let e_star = E / (1.0 - nu * nu);
    let load = std::f64::consts::PI * A * A * e_star / (4.0 * R);
    let p0_hertz = 2.0 * load / (std::f64::consts::PI * A);
    let mut body = Body::new(mesh.clone(), material)
        .with_load(Load::traction(Edge::Top, [0.0, -0.5 * load / (0.8 * R)]));
    for k in mesh.edge_nodes(Edge::Left).unwrap() {
        body = body.with_prescribed_displacement(k, 0, 0.0);
    }
    let mut simulation = DynamicContactProblem::builder()
        .body(body)
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, candidates, 0.0)
        .with_time_step(1.0)
        .build()
        .unwrap();
    let solution = simulation.solve_static().unwrap();
    let contact = simulation.contact();
    let xs: Vec<f64> = (0..contact.len())
        .map(|j| contact.first_node_dofs(j).reference[0])
        .collect();
    let pn = &solution.contact.normal_force;
    let (a, p0) = fit(&nodal_pressure(&xs, pn));
    let balance = pn.iter().sum::<f64>() / (0.5 * load);
    (a / A - 1.0, p0 / p0_hertz - 1.0, balance)
}

#[test]
fn a_rubber_seal_on_a_flat_matches_hertz_by_default_and_the_standard_q4_locks() {
    let (a, p0, balance) = seal(0.4999, VolumetricIntegration::Automatic);
    assert!(
        a.abs() < 0.005 && p0.abs() < 0.005,
        "default: a {a}, p0 {p0}"
    );
    assert!((balance - 1.0).abs() < 1e-9, "{balance}");
    let (a, p0, balance) = seal(0.4999, VolumetricIntegration::Full);
    // Too stiff: a narrower patch at a higher pressure (-26 %, +53 %).
    assert!(a < -0.2 && p0 > 0.4, "standard: a {a}, p0 {p0}");
    assert!((balance - 1.0).abs() < 1e-9, "{balance}");
}
