//! A quasi-static increment allocates nothing once the driver's
//! workspaces have grown (the first increment sizes the LCP solver's).

use contact2d::prelude::*;
use contact2d::problem::QuasiStatic;

use crate::allocations;

/// (The last allocation per increment was Lemke's: the message of an
/// `Unverified` error made before the repair of the terminal basis that
/// then succeeded.)
#[test]
fn quasi_static_increments_do_not_allocate() {
    // A block on a sticking floor (free rigid modes: a mixed LCP), pushed
    // sideways by a ramped traction below the friction limit.
    let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 8, 4).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let rubber = Isotropic {
        youngs_modulus: 1e7,
        poissons_ratio: 0.3,
        density: 2000.0,
    };
    let body = Body::new(mesh, Material::plane_stress(rubber, 0.01).unwrap())
        .with_load(Load::traction(Edge::Left, [500.0, 0.0]).ramped(0.0, 1.0));
    let mut builder = DynamicContactProblem::builder();
    let block = builder.add_body(body);
    let simulation = builder
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), block, bottom, 0.8)
        .with_gravity([0.0, -9.81])
        .with_time_step(1e-3)
        .build()
        .unwrap();
    let mut steps = QuasiStatic::new(simulation).unwrap();
    steps.step_to(0.0).unwrap();
    steps.step_to(0.1).unwrap();
    let (count, result) = allocations(|| {
        for k in 2..8 {
            steps.step_to(0.1 * k as f64)?;
        }
        Ok::<(), Error>(())
    });
    result.unwrap();
    assert_eq!(count, 0, "{count} allocations in 6 quasi-static increments");
}
