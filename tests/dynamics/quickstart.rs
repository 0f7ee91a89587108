//! The quickstart model of `docs/quickstart.md` (a Gmsh mesh with gravity
//! and a ramped load, in under 20 lines), compiled and run.

use contact2d::prelude::*;

#[test]
fn the_quickstart_model_runs_and_balances_its_energy() -> Result<(), contact2d::Error> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/half_disk.msh");
    // --- the quickstart's code, with the path above and the printing replaced by checks
    let mesh = Mesh::from_gmsh(path)?
        .scaled(0.05)?
        .translated([0.0, 0.0501])?;
    let arc = mesh
        .node_set("contact")
        .expect("physical curve \"contact\"")
        .to_vec();
    let rubber = Isotropic {
        youngs_modulus: 1e6,
        poissons_ratio: 0.3,
        density: 1000.0,
    };
    let body = Body::new(mesh, Material::plane_strain(rubber, 0.01)?)
        .with_gravity([0.0, -9.81])
        .with_load(Load::pressure("top", 100.0).ramped(0.0, 0.02));
    let mut simulation = DynamicContactProblem::builder()
        .body(body)
        .rigid_obstacle(Obstacle::floor(0.0)?, 0, arc, 0.3)
        .with_time_step(2e-4)
        .build()?;
    let mut touched = false;
    let mut worst: f64 = 0.0;
    simulation.run_until(0.1, |s| {
        let force: f64 = s.last_step().total_normal_force.iter().sum();
        touched |= force > 0.0;
        let e = s.energies();
        let residual = e.total()
            - s.initial_energy()
            - e.external_work
            - e.contact_work
            - e.impulse_energy_change
            - e.prescribed_work
            - e.damping_work;
        worst = worst.max(residual.abs() / e.external_work.abs().max(1e-300));
    })?;
    // ---
    assert!(touched, "the body reaches the floor");
    assert!(
        worst <= 1e-9,
        "energy balance off by {worst:e} of the loads' work"
    );
    Ok(())
}
