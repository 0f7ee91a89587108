//! A step or static solution that turns an element inside out
//! (`det(I + grad u) <= 0`) is an error naming the body, the element, the
//! step and the time, with the likely cause; the same model under a
//! physical load runs. Regression tests of a user's first rubber model
//! with the load in the wrong units (1e9 Pa on a 1 cm block), which ran to
//! `Ok` with |u| = 9.4 m and the block's centre 4.2 m below the floor.

use contact2d::integrator::StepError;
use contact2d::prelude::*;
use contact2d::problem::{DynamicContactProblemBuilder, StaticError};

/// Rubber, plane strain (nearly incompressible: the Q4's selective
/// integration, so the energy screen is off and every step checks every
/// element), or plane stress (the screen on).
fn rubber(plane_strain: bool) -> Material {
    let rubber = Isotropic {
        youngs_modulus: 5e6,
        poissons_ratio: 0.45,
        density: 1100.0,
    };
    if plane_strain {
        Material::plane_strain(rubber, 0.01).unwrap()
    } else {
        Material::plane_stress(rubber, 0.01).unwrap()
    }
}

/// A 1 cm rubber block on a floor, pressed on its top by `pressure`
/// (reached at t = 2 ms if `ramped`).
fn pressed_block(pressure: f64, plane_strain: bool, ramped: bool) -> DynamicContactProblemBuilder {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.01, 0.01], 4, 4).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let load = Load::pressure(Edge::Top, pressure);
    let load = if ramped { load.ramped(0.0, 2e-3) } else { load };
    let body = Body::new(mesh, rubber(plane_strain)).with_load(load);
    let mut builder = DynamicContactProblem::builder();
    let block = builder.add_body(body);
    builder
        .rigid_obstacle(
            Obstacle::floor(0.0).unwrap(),
            block,
            bottom,
            Friction::coulomb(0.5).unwrap(),
        )
        .with_time_step(1e-5)
}

fn largest(values: &[f64]) -> f64 {
    values.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

#[test]
fn a_load_in_pascals_for_megapascals_is_an_inverted_element_in_dynamics() {
    for plane_strain in [true, false] {
        let mut simulation = pressed_block(1e9, plane_strain, true).build().unwrap();
        let error = loop {
            match simulation.step() {
                Ok(_) => assert!(simulation.step_count() < 200, "no error in 200 steps"),
                Err(error) => break error,
            }
        };
        let Error::Step(step_error) = &error else {
            panic!("expected a step error, got {error}")
        };
        let StepError::InvertedElement {
            step,
            time,
            body,
            element,
            determinant,
            inverted_elements,
            ..
        } = **step_error
        else {
            panic!("expected an inverted element, got {step_error}")
        };
        assert_eq!(step, simulation.step_count() + 1);
        assert_eq!(time, simulation.time());
        assert_eq!(body, 0);
        assert!(element < 16 && inverted_elements >= 1);
        assert!(determinant <= 0.0, "{determinant}");
        // The last good state is physical still: nothing near 9.4 m.
        assert!(largest(simulation.displacement()) < 0.01);
        let message = error.to_string();
        for part in [
            &format!("step {step} "),
            &format!("element {element} "),
            "of body 0",
            "det(I + grad u)",
            "wrong units",
            "time step",
            "missing support",
        ] {
            assert!(message.contains(part), "{part:?} not in {message}");
        }
    }
}

#[test]
fn a_load_in_pascals_for_megapascals_is_an_inverted_element_in_a_static_solve() {
    for plane_strain in [true, false] {
        let mut simulation = pressed_block(1e9, plane_strain, false).build().unwrap();
        let error = simulation.solve_static().unwrap_err();
        let Error::Static(static_error) = &error else {
            panic!("expected a static error, got {error}")
        };
        let StaticError::InvertedElement {
            time,
            body,
            element,
            determinant,
            ..
        } = **static_error
        else {
            panic!("expected an inverted element, got {static_error}")
        };
        assert_eq!((time, body), (0.0, 0));
        assert!(determinant <= 0.0, "{determinant}");
        assert_eq!(static_error.body().map(|b| b.index()), Some(0));
        let message = error.to_string();
        for part in [
            &format!("element {element} "),
            "of body 0",
            "det(I + grad u)",
            "wrong units",
            "missing support",
        ] {
            assert!(message.contains(part), "{part:?} not in {message}");
        }
        // Nothing moved.
        assert!(simulation.displacement().iter().all(|&u| u == 0.0));
        assert_eq!(simulation.step_count(), 0);
    }
}

#[test]
fn a_quasi_static_increment_that_inverts_an_element_leaves_the_driver_where_it_was() {
    let simulation = pressed_block(1e9, true, true).build().unwrap();
    let mut quasi = contact2d::problem::QuasiStatic::new(simulation).unwrap();
    // 1e6 Pa: a strain of about 0.2, no inversion yet.
    let u = largest(&quasi.step_to(2e-6).unwrap().displacement);
    assert!(u > 1e-4 && u < 5e-3, "|u| = {u}");
    let before = quasi.simulation().displacement().to_vec();
    let error = quasi.step_to(2e-3).unwrap_err();
    assert!(
        matches!(&error, Error::Static(e) if matches!(**e, StaticError::InvertedElement { time, .. } if time == 2e-3)),
        "{error}"
    );
    assert_eq!(quasi.simulation().displacement(), before.as_slice());
}

#[test]
fn the_same_block_under_a_physical_load_runs_and_solves() {
    for plane_strain in [true, false] {
        let mut simulation = pressed_block(1e5, plane_strain, true).build().unwrap();
        simulation.run_until(3e-3, |_| {}).unwrap();
        // A strain of a few per cent: tenths of a millimetre.
        let u = largest(simulation.displacement());
        assert!(u > 1e-5 && u < 1e-3, "|u| = {u}");
        let solution = simulation.solve_static().unwrap();
        let u = largest(&solution.displacement);
        assert!(u > 1e-5 && u < 1e-3, "|u| = {u}");
    }
}

#[test]
fn a_failed_step_leaves_the_state_and_the_last_report_as_they_were() {
    let mut simulation = pressed_block(1e9, false, true).build().unwrap();
    let mut good = 0;
    let error = loop {
        match simulation.step() {
            Ok(_) => good += 1,
            Err(error) => break error,
        }
    };
    assert!(good > 0, "the load ramps up: the first steps are fine");
    let (u, v) = (
        simulation.displacement().to_vec(),
        simulation.velocity().to_vec(),
    );
    let energies = simulation.energies();
    let report = simulation.last_step().clone();
    let again = simulation.step().unwrap_err();
    assert_eq!(again.to_string(), error.to_string());
    assert_eq!(simulation.step_count(), good);
    assert_eq!(simulation.displacement(), u.as_slice());
    assert_eq!(simulation.velocity(), v.as_slice());
    assert_eq!(simulation.energies(), energies);
    let last = simulation.last_step();
    assert_eq!(last.contact.normal_force, report.contact.normal_force);
    assert_eq!(last.contact.gap, report.contact.gap);
    assert_eq!(
        last.kinetic_energy.to_bits(),
        report.kinetic_energy.to_bits()
    );
    assert_eq!(
        last.elastic_energy.to_bits(),
        report.elastic_energy.to_bits()
    );
    assert_eq!(last.external_work.to_bits(), report.external_work.to_bits());
}

#[test]
fn a_body_carried_far_by_a_prescribed_motion_is_not_inverted() {
    // The bottom row is driven 5 cm down (five block heights): the block
    // follows rigidly. The driven nodes must count where the motion puts
    // them, not where the DofMap holds them (at zero).
    let mesh = Mesh::rectangle([0.0, 0.0], [0.01, 0.01], 4, 4).unwrap();
    let body = Body::new(mesh, rubber(false))
        .with_prescribed_motion(Motion::displacement(Edge::Bottom, [0.0, -0.05]).ramped(0.0, 0.05));
    let mut simulation = DynamicContactProblem::builder()
        .body(body)
        .with_time_step(1e-4)
        .build()
        .unwrap();
    simulation.run_until(0.06, |_| {}).unwrap();
    let uy: Vec<f64> = simulation
        .displacement()
        .iter()
        .skip(1)
        .step_by(2)
        .copied()
        .collect();
    assert!(uy.iter().all(|&u| (u + 0.05).abs() < 1e-3), "{uy:?}");
}

#[test]
fn a_prescribed_motion_that_crushes_a_block_is_an_inverted_element() {
    // The top row driven down through the fixed bottom row.
    let mesh = Mesh::rectangle([0.0, 0.0], [0.01, 0.01], 4, 4).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let body = Body::new(mesh, rubber(false))
        .with_fixed_nodes(bottom)
        .with_prescribed_motion(Motion::displacement(Edge::Top, [0.0, -0.02]).ramped(0.0, 0.02));
    let mut simulation = DynamicContactProblem::builder()
        .body(body)
        .with_time_step(1e-4)
        .build()
        .unwrap();
    let error = simulation.run_until(0.03, |_| {}).unwrap_err();
    assert!(
        matches!(&error, Error::Step(e) if matches!(**e, StepError::InvertedElement { .. })),
        "{error}"
    );
    // Before the top reaches the bottom (at half the ramp, t = 10 ms).
    assert!(
        simulation.time() > 0.0 && simulation.time() < 0.0101,
        "{}",
        simulation.time()
    );
}
