//! External loads: F* = (1 - gamma) F(t_n) + gamma F(t_n + dt) drives the
//! momentum exactly, its work closes the energy balance, and a body
//! settling on a wall under gravity ends up carried by the contact forces.

use contact2d::assembly::add_body_force;
use contact2d::prelude::*;

const GRAVITY: f64 = -9.81;

fn plate(y0: f64) -> (Mesh, Material) {
    let mesh = Mesh::rectangle([0.0, y0], [0.08, 0.04], 8, 4).unwrap();
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0e4,
            poissons_ratio: 0.2,
            density: 1.0e3,
        },
        0.01,
    )
    .unwrap();
    (mesh, material)
}

fn weight_vector(mesh: &Mesh, material: &Material) -> Vec<f64> {
    let mut load = vec![0.0; 2 * mesh.node_count()];
    add_body_force(
        mesh,
        material,
        [0.0, material.density() * GRAVITY],
        &mut load,
    )
    .unwrap();
    load
}

#[test]
fn gravity_in_free_flight_changes_momentum_exactly() {
    let (mesh, material) = plate(10.0);
    let weight = weight_vector(&mesh, &material);
    let mass = material.density() * 0.08 * 0.04 * material.thickness();
    // A load that grows linearly in time, to exercise F* = (F_n + F_n+1) / 2.
    let ramp = 0.5;
    let mut sim = DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_initial_velocity([0.3, 0.0]))
        .with_load(move |t, f| {
            for (fi, wi) in f.iter_mut().zip(&weight) {
                *fi = wi * (1.0 + ramp * t);
            }
        })
        .with_time_step(1e-3)
        .build()
        .unwrap();
    let p0 = sim.momentum();
    for _ in 0..500 {
        sim.step().unwrap();
        let t = sim.time();
        // p_y(t) = m g (t + ramp t^2 / 2): the trapezoidal average of a linear
        // load is exact.
        let expected = mass * GRAVITY * (t + 0.5 * ramp * t * t);
        let p = sim.momentum();
        assert!(
            (p[1] - expected).abs() <= 1e-10 * expected.abs(),
            "t = {t}: {} vs {expected}",
            p[1]
        );
        assert!((p[0] - p0[0]).abs() <= 1e-12 * p0[0]);
        let e = sim.energies();
        let balance = e.total() - sim.initial_energy() - e.external_work;
        assert!(
            balance.abs() <= 1e-10 * e.external_work.abs(),
            "energy imbalance {balance:e}"
        );
    }
}

#[test]
fn a_block_settles_on_the_wall_and_the_contact_carries_its_weight() {
    let (mesh, material) = plate(0.0);
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let weight = weight_vector(&mesh, &material);
    let total_weight: f64 = -weight.iter().skip(1).step_by(2).sum::<f64>();
    let mut sim = DynamicContactProblem::builder()
        .body(Body::new(mesh, material))
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, bottom.clone(), 0.3)
        .with_load(move |_, f| f.copy_from_slice(&weight))
        // Numerical damping removes the vibration the sudden load starts; with
        // dt near a tenth of the lowest period (about 0.05 s) it acts fast.
        .with_integrator(KimKwak::new(0.3025, 0.6).unwrap())
        .with_time_step(1e-2)
        .build()
        .unwrap();
    sim.run_until(4.0, |_| {}).unwrap();
    let step = sim.last_step();
    let carried: f64 = step.contact.normal_force.iter().sum();
    assert!(
        (carried - total_weight).abs() < 1e-6 * total_weight,
        "{carried} vs {total_weight}"
    );
    // With nu = 0.2 the bottom wants to spread under the weight and friction
    // holds it: tangential forces antisymmetric about the centre, summing to
    // zero, within the Coulomb cone.
    let pt = &step.contact.tangential_force;
    let n = pt.len();
    assert!(pt.iter().sum::<f64>().abs() <= 1e-9 * total_weight);
    for j in 0..n {
        assert!(
            (pt[j] + pt[n - 1 - j]).abs() <= 1e-9 * total_weight,
            "pair {j}"
        );
        assert!(pt[j].abs() <= 0.3 * step.contact.normal_force[j] * (1.0 + 1e-9));
    }
    assert!(pt[0] > 0.0, "friction pulls the left corner inwards (+x)");
    assert!(step.contact.status.iter().all(|s| *s != PairStatus::Open));
    // At rest: the velocity has died out.
    let v_max = sim.velocity().iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(v_max < 1e-6, "residual velocity {v_max:e}");
}

#[test]
fn a_prestretched_bar_at_its_static_solution_stays_at_rest() {
    // Clamp the left end (u = 0), pull the right end to u_x = delta: with
    // nu = 0 the linear field u_x = delta x / L is the exact static solution
    // (bilinear elements reproduce it), so nothing may move.
    let (length, delta) = (0.08, 1e-3);
    let mesh = Mesh::rectangle([0.0, 0.0], [length, 0.02], 8, 2).unwrap();
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0e4,
            poissons_ratio: 0.0,
            density: 1.0e3,
        },
        0.01,
    )
    .unwrap();
    let left = mesh.edge_nodes(Edge::Left).unwrap();
    let right = mesh.edge_nodes(Edge::Right).unwrap();
    let initial: Vec<f64> = mesh
        .nodes()
        .iter()
        .flat_map(|p| [delta * p[0] / length, 0.0])
        .collect();
    let mut body = Body::new(mesh, material)
        .with_fixed_nodes(left)
        .with_initial_displacement_field(initial.clone());
    for &n in &right {
        body = body.with_prescribed_displacement(n, 0, delta);
    }
    let mut sim = DynamicContactProblem::builder()
        .body(body)
        .with_time_step(1e-3)
        .build()
        .unwrap();
    let strain_energy = 0.5 * 1.0e4 * (delta / length).powi(2) * length * 0.02 * 0.01;
    assert!((sim.energies().elastic - strain_energy).abs() < 1e-12 * strain_energy);
    for _ in 0..100 {
        sim.step().unwrap();
    }
    for (u, u0) in sim.displacement().iter().zip(&initial) {
        assert!((u - u0).abs() < 1e-12 * delta, "{u} vs {u0}");
    }
    assert!(sim
        .velocity()
        .iter()
        .all(|v| v.abs() < 1e-12 * delta / 1e-3));
    assert!((sim.energies().elastic - strain_energy).abs() < 1e-10 * strain_energy);
}

#[test]
fn sliding_down_a_polyline_valley_rebuilds_operators_and_keeps_the_energy_balance() {
    // A small block released on the left flank of a frictionless V-shaped
    // valley slides down under gravity: its contact normals rotate where
    // the nodes pass the vertex, so the rows of Dn and Dt change.
    let mesh = Mesh::rectangle([-0.08, 0.0801], [0.04, 0.02], 4, 2).unwrap();
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0e5,
            poissons_ratio: 0.2,
            density: 1.0e3,
        },
        0.01,
    )
    .unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let weight = weight_vector(&mesh, &material);
    let valley = Obstacle::polyline(vec![[-2.0, 2.0], [0.0, 0.0], [2.0, 2.0]]).unwrap();
    let mut sim = DynamicContactProblem::builder()
        .body(Body::new(mesh, material))
        .rigid_obstacle(valley, 0, bottom, 0.0)
        .with_load(move |_, f| f.copy_from_slice(&weight))
        .with_time_step(1e-3)
        .build()
        .unwrap();
    let mut rebuilt = 0;
    let mut worst: f64 = 0.0;
    sim.run_until(0.3, |s| {
        rebuilt += usize::from(s.last_step().operators_rebuilt);
        let e = s.energies();
        let balance = e.total()
            - s.initial_energy()
            - e.external_work
            - e.contact_work
            - e.impulse_energy_change
            - e.damping_work;
        worst = worst.max(balance.abs() / e.external_work.abs().max(f64::MIN_POSITIVE));
        assert!(s.last_step().lcp_residual < 1e-9);
    })
    .unwrap();
    assert!(rebuilt > 0, "the normals must have changed");
    assert!(
        worst < 1e-9,
        "energy imbalance {worst:e} of the external work"
    );
    // It slid down and to the right.
    let u = sim.node_displacement(0, 0).unwrap();
    assert!(u[0] > 0.05 && u[1] < -0.05, "{u:?}");
}
