//! Dynamics on a triangle mesh: a disk meshed by Gmsh with its default
//! (linear triangle) elements falls onto a rigid floor, bounces and
//! closes its energy balance.

use contact2d::prelude::*;

#[test]
fn a_triangle_mesh_disk_dropped_on_a_floor_closes_its_energy_balance() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/gmsh/disk_msh41.msh"
    );
    // Radius 0.05 centred at y = 0.06: lowest point 0.1 mm above the floor.
    let mesh = Mesh::from_gmsh(path)
        .unwrap()
        .translated([0.0, -0.0099])
        .unwrap();
    let rim = mesh.node_set("rim").unwrap().to_vec();
    let rubber = Isotropic {
        youngs_modulus: 1e6,
        poissons_ratio: 0.3,
        density: 1000.0,
    };
    let material = Material::plane_strain(rubber, 0.01).unwrap();
    let body = Body::new(mesh, material).with_gravity([0.0, -9.81]);
    let mut simulation = DynamicContactProblem::builder()
        .body(body)
        .rigid_obstacle(
            Obstacle::floor(0.0).unwrap(),
            0,
            rim,
            Friction::coulomb(0.3).unwrap(),
        )
        .with_time_step(2e-4)
        .build()
        .unwrap();
    let mut worst: f64 = 0.0;
    let mut touched = false;
    simulation
        .run_until(0.04, |s| {
            let force: f64 = s.last_step().contact.normal_force.iter().sum();
            touched |= force > 0.0;
            let e = s.energies();
            let residual = e.total()
                - s.initial_energy()
                - e.external_work
                - e.contact_work
                - e.impulse_energy_change
                - e.prescribed_work;
            worst = worst.max(residual.abs() / e.external_work.abs().max(f64::MIN_POSITIVE));
        })
        .unwrap();
    assert!(touched, "the disk never reached the floor");
    assert!(
        worst < 1e-9,
        "energy balance error {worst:e} of the work of gravity"
    );
}
