//! Free flight: no contact is reached, so the scheme is plain linear
//! dynamics. The trapezoidal rule conserves kinetic + elastic energy; the
//! damped parameters dissipate it.

use contact2d::prelude::*;

/// A small plate spinning and stretching in free flight, with a floor far
/// below it so that the contact machinery runs (an LCP each step) without
/// ever closing.
fn tumbling_plate(integrator: KimKwak) -> Simulation {
    let mesh = Mesh::rectangle([0.0, 1.0], [0.08, 0.04], 4, 2).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    // Rigid translation + rotation about the centre + a stretching mode:
    // the stretching part makes the body vibrate.
    let centre = [0.04, 1.02];
    let velocity: Vec<f64> = mesh
        .nodes()
        .iter()
        .flat_map(|p| {
            let (dx, dy) = (p[0] - centre[0], p[1] - centre[1]);
            let omega = 0.5;
            [0.1 - omega * dy + 2.0 * dx, 0.05 + omega * dx - 1.0 * dy]
        })
        .collect();
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0e4,
            poissons_ratio: 0.25,
            density: 1.0e4,
        },
        0.01,
    )
    .unwrap();
    DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_initial_velocity_field(velocity))
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, bottom, 0.3)
        .with_integrator(integrator)
        .with_time_step(0.002)
        .build()
        .unwrap()
}

#[test]
fn trapezoidal_rule_conserves_energy_over_1000_steps() {
    let mut sim = tumbling_plate(KimKwak::trapezoidal());
    let initial = sim.energies().total();
    let mut worst: f64 = 0.0;
    let mut max_elastic: f64 = 0.0;
    for _ in 0..1000 {
        let step = sim.step().unwrap();
        assert_eq!(step.lcp_pivots, 0, "the floor is far away: q >= 0");
        assert!(step.contact.status.iter().all(|s| *s == PairStatus::Open));
        let e = sim.energies();
        max_elastic = max_elastic.max(e.elastic);
        worst = worst.max(((e.total() - initial) / initial).abs());
    }
    eprintln!("trapezoidal, 1000 steps: largest relative energy drift {worst:.2e}");
    assert!(max_elastic > 1e-3 * initial, "the body does vibrate");
    assert!(worst < 1e-10, "relative energy drift {worst:e}");
}

#[test]
fn numerical_damping_decreases_energy() {
    let mut sim = tumbling_plate(KimKwak::new(0.3025, 0.6).unwrap());
    let initial = sim.energies().total();
    let mut previous = initial;
    for _ in 0..1000 {
        sim.step().unwrap();
        let total = sim.energies().total();
        assert!(total <= previous * (1.0 + 1e-12), "energy must not grow");
        previous = total;
    }
    eprintln!("gamma = 0.6, 1000 steps: energy {previous:.6e} of {initial:.6e}");
    // The vibration is damped out, the rigid motion stays.
    assert!(previous < initial * (1.0 - 1e-3), "{previous} vs {initial}");
}
