//! Per-body results (mass, momentum, angular momentum, centre of mass),
//! the energy residual, the suggested time step and observers that stop a
//! run.

use std::ops::ControlFlow;

use contact2d::assembly::MassMatrix;
use contact2d::paper;
use contact2d::prelude::*;
use contact2d::problem::wave_transit_time;

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

const RHO: f64 = 7.0e3;
const THICKNESS: f64 = 0.02;
const SIZE: [f64; 2] = [0.3, 0.1];
const ORIGIN: [f64; 2] = [0.5, 0.2];
const VELOCITY: [f64; 2] = [1.5, -0.5];
const OMEGA: f64 = 3.0;

/// A free rectangle (no pair, no support) moving rigidly: translation
/// `VELOCITY` plus rotation `OMEGA` about its centre.
fn rigid_rectangle(mass: MassMatrix, rotating: bool) -> Simulation {
    let mesh = Mesh::rectangle(ORIGIN, SIZE, 6, 3).unwrap();
    let centre = [ORIGIN[0] + SIZE[0] / 2.0, ORIGIN[1] + SIZE[1] / 2.0];
    let omega = if rotating { OMEGA } else { 0.0 };
    let velocity: Vec<f64> = mesh
        .nodes()
        .iter()
        .flat_map(|p| {
            [
                VELOCITY[0] - omega * (p[1] - centre[1]),
                VELOCITY[1] + omega * (p[0] - centre[0]),
            ]
        })
        .collect();
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 2.0e9,
            poissons_ratio: 0.3,
            density: RHO,
        },
        THICKNESS,
    )
    .unwrap();
    DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_initial_velocity_field(velocity))
        .with_integrator(KimKwak::trapezoidal().with_mass_matrix(mass))
        .with_time_step(1e-4)
        .build()
        .unwrap()
}

#[test]
fn rigid_motion_gives_m_v_and_i_omega() {
    let mass = RHO * THICKNESS * SIZE[0] * SIZE[1];
    let centre = [ORIGIN[0] + SIZE[0] / 2.0, ORIGIN[1] + SIZE[1] / 2.0];
    for kind in [MassMatrix::Consistent, MassMatrix::Lumped] {
        // Translation only: m v, and no spin about the centre.
        let s = rigid_rectangle(kind, false);
        assert!(close(s.body_mass(0).unwrap(), mass, 1e-14), "{kind:?}");
        let p = s.body_momentum(0).unwrap();
        for i in 0..2 {
            assert!(close(p[i], mass * VELOCITY[i], 1e-14), "{kind:?} {p:?}");
        }
        let c = s.body_centre_of_mass(0).unwrap();
        assert!(close(c[0], centre[0], 1e-14) && close(c[1], centre[1], 1e-14));
        let spin = s.body_angular_momentum_about(0, centre).unwrap();
        assert!(spin.abs() <= 1e-14 * mass * SIZE[0] * VELOCITY[0], "{spin}");
        // About the origin: c × m v.
        let orbital = mass * (centre[0] * VELOCITY[1] - centre[1] * VELOCITY[0]);
        assert!(close(s.body_angular_momentum(0).unwrap(), orbital, 1e-13));
    }
    // Rotation: the consistent mass gives the exact I_c = m (a^2 + b^2) / 12.
    let s = rigid_rectangle(MassMatrix::Consistent, true);
    let inertia = mass * (SIZE[0] * SIZE[0] + SIZE[1] * SIZE[1]) / 12.0;
    let spin = s.body_angular_momentum_about(0, centre).unwrap();
    assert!(
        close(spin, inertia * OMEGA, 1e-13),
        "{spin} vs {}",
        inertia * OMEGA
    );
    let p = s.body_momentum(0).unwrap();
    let orbital = centre[0] * p[1] - centre[1] * p[0];
    assert!(close(
        s.body_angular_momentum(0).unwrap(),
        inertia * OMEGA + orbital,
        1e-13
    ));
    // The lumped mass concentrates it at the nodes: more than I_c (the
    // nodes are farther out on average), which is the inertia that scheme
    // integrates.
    let lumped = rigid_rectangle(MassMatrix::Lumped, true);
    assert!(lumped.body_angular_momentum_about(0, centre).unwrap() > spin * 1.01);
}

#[test]
fn free_body_momentum_is_conserved_and_agrees_with_the_total() {
    let mut s = rigid_rectangle(MassMatrix::Consistent, true);
    let p0 = s.body_momentum(0).unwrap();
    for _ in 0..20 {
        s.step().unwrap();
    }
    let p = s.body_momentum(0).unwrap();
    let total = s.momentum();
    let scale = p0[0].abs().max(p0[1].abs());
    for i in 0..2 {
        assert!((p[i] - p0[i]).abs() <= 1e-13 * scale, "{p:?} {p0:?}");
        assert!((p[i] - total[i]).abs() <= 1e-13 * scale, "{p:?} {total:?}");
    }
    // The centre of mass moves with the momentum: c(t) = c(0) + p t / m.
    let m = s.body_mass(0).unwrap();
    let c = s.body_centre_of_mass(0).unwrap();
    let expected = ORIGIN[0] + SIZE[0] / 2.0 + p0[0] / m * s.time();
    assert!(close(c[0], expected, 1e-12), "{c:?} {expected}");
}

#[test]
fn unknown_body_is_none() {
    // As for every per-body accessor (`body_displacement`, ...).
    let s = rigid_rectangle(MassMatrix::Consistent, false);
    assert_eq!(s.body_mass(3), None);
    assert_eq!(s.body_momentum(3), None);
    assert_eq!(s.body_centre_of_mass(3), None);
    assert_eq!(s.body_angular_momentum(3), None);
    assert_eq!(s.body_angular_momentum_about(3, [0.0, 0.0]), None);
    assert_eq!(s.body_displacement(3), None);
}

#[test]
fn energy_residual_closes_the_balance() {
    let mut s = paper::oblique_plate(0.4).unwrap().build().unwrap();
    assert_eq!(s.energies().initial, s.initial_energy());
    assert_eq!(s.energy_residual(), 0.0);
    s.run_until(0.2, |_| ()).unwrap();
    let e = s.energies();
    let by_hand = (e.kinetic + e.elastic)
        - s.initial_energy()
        - (e.external_work + e.contact_work + e.impulse_energy_change);
    assert_eq!(e.residual(), by_hand);
    assert_eq!(s.energy_residual(), by_hand);
    assert!(e.contact_work < 0.0, "the wall took energy");
    assert_eq!(
        e.scale(),
        e.initial,
        "the initial energy is the largest term"
    );
    assert!(e.relative_residual().abs() < 1e-12, "{e:?}");
    // Numerical damping dissipates: a negative residual.
    let mut damped = paper::rod_impact(KimKwak::new(0.3025, 0.6).unwrap())
        .unwrap()
        .build()
        .unwrap();
    for _ in 0..60 {
        damped.step().unwrap();
    }
    assert!(damped.energies().relative_residual() < -1e-4);
    assert_eq!(Energies::default().relative_residual(), 0.0);
}

#[test]
fn suggested_time_step_of_the_paper_meshes() {
    // Example 2: h = 5 mm, c = 1 m/s: 5 ms, its time step.
    let plate = paper::oblique_plate(0.0).unwrap();
    let dt = plate.suggested_time_step().unwrap();
    assert!(close(dt, paper::plate::TIME_STEP, 1e-12), "{dt}");
    // Example 1: h = 0.1 / 30, the plane-stress plate speed: the paper's
    // 0.621 us is h / c rounded.
    let rods = paper::rod_impact(KimKwak::trapezoidal()).unwrap();
    let dt = rods.suggested_time_step().unwrap();
    assert!(close(dt, paper::rods::TIME_STEP, 1e-3), "{dt}");
    let simulation = rods.build().unwrap();
    let w = wave_transit_time(simulation.bodies()).unwrap();
    assert!(close(w.element_size, paper::rods::ELEMENT_SIZE, 1e-12));
    assert!(close(w.time, w.element_size / w.wave_speed, 1e-15));
    // Example 3 takes less than a tenth of it (h = 11.9 mm, c = 103 m/s).
    let round = paper::round_plate().unwrap().suggested_time_step().unwrap();
    let fraction = paper::round::TIME_STEP / round;
    assert!((0.085..0.09).contains(&fraction), "{round} {fraction}");
    assert_eq!(DynamicContactProblem::builder().suggested_time_step(), None);
}

#[test]
fn observer_can_stop_the_run() {
    // Break: the run ends after the step the observer saw.
    let mut s = paper::oblique_plate(0.4).unwrap().build().unwrap();
    let mut seen = 0;
    s.run_until(0.2, |s| {
        seen += 1;
        if s.step_count() == 7 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })
    .unwrap();
    assert_eq!((seen, s.step_count()), (7, 7));

    // An error: returned, and the run stops there.
    #[derive(Debug, PartialEq)]
    enum Mine {
        TooFast(usize),
        Crate(String),
    }
    impl From<contact2d::Error> for Mine {
        fn from(e: contact2d::Error) -> Mine {
            Mine::Crate(e.to_string())
        }
    }
    let mut s = paper::oblique_plate(0.4).unwrap().build().unwrap();
    let result = s.run_until(0.2, |s| {
        if s.step_count() >= 3 {
            Err(Mine::TooFast(s.step_count()))
        } else {
            Ok(())
        }
    });
    assert_eq!(result, Err(Mine::TooFast(3)));
    assert_eq!(s.step_count(), 3);
    // A crate error (here a bad end time) arrives in the observer's type.
    assert!(matches!(
        s.run_until(f64::NAN, |_| Ok::<(), Mine>(())),
        Err(Mine::Crate(_))
    ));

    // Both at once, and the crate's error type, boxed or not.
    let mut s = paper::oblique_plate(0.4).unwrap().build().unwrap();
    s.run_until(0.2, |s| -> Result<ControlFlow<()>, contact2d::Error> {
        Ok(if s.step_count() == 2 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        })
    })
    .unwrap();
    assert_eq!(s.step_count(), 2);
    let boxed: Result<(), Box<dyn std::error::Error>> = s.run_until(0.05, |_| Ok(()));
    boxed.unwrap();
    assert_eq!(s.step_count(), 10);
}
