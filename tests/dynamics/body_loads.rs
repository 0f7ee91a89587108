//! Loads given per body: gravity (`Body::with_gravity`, the builder's
//! `gravity`), pressures, tractions, body and nodal forces, each with a time
//! function, computed once at build.

use contact2d::assembly::add_body_force;
use contact2d::prelude::*;
use contact2d::problem::{Load, ProblemError, TimeFunction};

const G: f64 = -9.81;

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

fn mass(material: &Material) -> f64 {
    material.density() * 0.08 * 0.04 * material.thickness()
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale
}

#[test]
fn body_gravity_changes_momentum_by_m_g_t() {
    let (mesh, material) = plate(10.0);
    let m = mass(&material);
    let mut sim = DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_gravity([0.5, G]))
        .with_time_step(1e-3)
        .build()
        .unwrap();
    for _ in 0..200 {
        sim.step().unwrap();
        let (t, p) = (sim.time(), sim.momentum());
        assert!(
            close(p[1], m * G * t, m * G.abs() * t),
            "p_y {} at t {t}",
            p[1]
        );
        assert!(
            close(p[0], m * 0.5 * t, m * G.abs() * t),
            "p_x {} at t {t}",
            p[0]
        );
    }
}

#[test]
fn builder_gravity_is_the_manual_body_force_and_a_body_gravity_overrides_it() {
    let (mesh, material) = plate(10.0);
    let mut weight = vec![0.0; 2 * mesh.node_count()];
    add_body_force(&mesh, &material, [0.0, material.density() * G], &mut weight).unwrap();
    let n = weight.len();
    let manual = DynamicContactProblem::builder()
        .body(Body::new(mesh.clone(), material))
        .body(Body::new(mesh.clone(), material))
        .with_load(move |_, f| {
            f[..n].copy_from_slice(&weight);
            f[n..].copy_from_slice(&weight);
        });
    let builder = DynamicContactProblem::builder()
        .with_gravity([0.0, G])
        .body(Body::new(mesh.clone(), material))
        // Its own gravity replaces the builder's: here the same value.
        .body(Body::new(mesh.clone(), material).with_gravity([0.0, G]));
    let moon = DynamicContactProblem::builder()
        .with_gravity([0.0, G])
        .body(Body::new(mesh.clone(), material).with_gravity([0.0, -1.62]));
    let mut manual = manual.with_time_step(1e-3).build().unwrap();
    let mut builder = builder.with_time_step(1e-3).build().unwrap();
    let mut moon = moon.with_time_step(1e-3).build().unwrap();
    for _ in 0..50 {
        manual.step().unwrap();
        builder.step().unwrap();
        moon.step().unwrap();
    }
    let scale = manual
        .displacement()
        .iter()
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(scale > 0.0);
    for (a, b) in manual.displacement().iter().zip(builder.displacement()) {
        assert!((a - b).abs() <= 1e-14 * scale);
    }
    let m = mass(&material);
    assert!(close(moon.momentum()[1], m * -1.62 * moon.time(), m * 1.62));
}

#[test]
fn a_ramped_pressure_on_an_edge_gives_its_resultant_times_the_ramp_integral() {
    let (mesh, material) = plate(0.0);
    let (p, t1) = (2.0e3, 0.05);
    let thickness = material.thickness();
    let mut sim = DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_load(Load::pressure(Edge::Top, p).ramped(0.0, t1)))
        .with_time_step(1e-3)
        .build()
        .unwrap();
    // Resultant: -p times the top's length 0.08 times the thickness, in y.
    let resultant = -p * 0.08 * thickness;
    for _ in 0..100 {
        sim.step().unwrap();
        let t = sim.time();
        // The integral of the ramp; the trapezoidal F* integrates it exactly
        // (its corner at t1 falls on a step).
        let ramp_integral = if t <= t1 {
            t * t / (2.0 * t1)
        } else {
            t - t1 / 2.0
        };
        let expected = resultant * ramp_integral;
        let py = sim.momentum()[1];
        assert!(
            close(py, expected, resultant.abs() * t),
            "{py} vs {expected}"
        );
        assert!(sim.momentum()[0].abs() <= 1e-12 * resultant.abs() * t);
    }
    // A pressure on the right edge pushes in -x.
    let (mesh, material) = plate(0.0);
    let mut sim = DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_load(Load::pressure("right", p)))
        .with_time_step(1e-3)
        .build()
        .unwrap();
    sim.step().unwrap();
    let expected = -p * 0.04 * thickness * 1e-3;
    assert!(close(sim.momentum()[0], expected, expected.abs()));
}

#[test]
fn traction_nodal_force_and_body_force_on_named_sets_and_edge_sets() {
    let (mut mesh, material) = plate(0.0);
    // An edge set given against the element's orientation is reoriented.
    mesh.add_edge_set("base", vec![[2, 1], [3, 2]]).unwrap();
    let thickness = material.thickness();
    let h = 0.01; // element width
    let smooth = TimeFunction::smooth_step(0.0, 0.01);
    let body = Body::new(mesh, material)
        .with_load(Load::traction("base", [3.0, 0.0]))
        .with_load(Load::pressure("base", 10.0).with_time_function(smooth.clone()))
        // (A small force: 1 N at a node of this soft plate, a linear
        // strain of about 1000, turns its element inside out.)
        .with_load(Load::nodal_force(vec![0, 4], [0.0, 1e-4]))
        .with_load(
            Load::body_force([0.0, 100.0]).with_time_function(TimeFunction::custom(|t| 2.0 * t)),
        );
    let mut sim = DynamicContactProblem::builder()
        .body(body)
        .with_time_step(1e-3)
        .build()
        .unwrap();
    let mut expected = [0.0, 0.0];
    for step in 1..=20 {
        let (t0, t1) = ((step - 1) as f64 * 1e-3, step as f64 * 1e-3);
        let avg = |g: &dyn Fn(f64) -> f64| 0.5 * (g(t0) + g(t1)) * 1e-3;
        expected[0] += 3.0 * 2.0 * h * thickness * 1e-3;
        // The pressure on the bottom pushes up (+y).
        expected[1] += 10.0 * 2.0 * h * thickness * avg(&|t| smooth.value(t));
        expected[1] += 2.0 * 1e-4 * 1e-3;
        expected[1] += 100.0 * 0.08 * 0.04 * thickness * avg(&|t| 2.0 * t);
        sim.step().unwrap();
        let p = sim.momentum();
        for c in 0..2 {
            assert!(
                close(p[c], expected[c], expected[1].abs()),
                "{c}: {} vs {}",
                p[c],
                expected[c]
            );
        }
    }
    let e = sim.energies();
    // (The default integrator's high-frequency damping does work too.)
    let balance = e.total() - sim.initial_energy() - e.external_work - e.damping_work;
    assert!(balance.abs() <= 1e-12 * e.total().abs(), "{balance}");
}

#[test]
fn time_functions_have_their_shapes() {
    let ramp = TimeFunction::ramp(1.0, 3.0);
    assert_eq!(
        [ramp.value(0.0), ramp.value(2.0), ramp.value(4.0)],
        [0.0, 0.5, 1.0]
    );
    let c1 = TimeFunction::smooth_step(0.0, 1.0);
    let c2 = TimeFunction::smoother_step(0.0, 1.0);
    assert_eq!(
        [c1.value(-1.0), c1.value(0.5), c1.value(2.0)],
        [0.0, 0.5, 1.0]
    );
    assert_eq!(
        [c2.value(-1.0), c2.value(0.5), c2.value(2.0)],
        [0.0, 0.5, 1.0]
    );
    // C1: zero slope at both ends; C2: zero curvature too.
    let d = 1e-4;
    assert!(((c1.value(d) - c1.value(0.0)) / d).abs() < 1e-3);
    assert!(((c1.value(1.0) - c1.value(1.0 - d)) / d).abs() < 1e-3);
    let curvature =
        |f: &TimeFunction, t: f64| (f.value(t + d) - 2.0 * f.value(t) + f.value(t - d)) / (d * d);
    assert!(curvature(&c2, d).abs() < 1e-2 && curvature(&c1, d) > 5.0);
    assert_eq!(TimeFunction::constant().value(-5.0), 1.0);
}

#[test]
fn bad_loads_are_refused_with_what_and_where() {
    let build = |load: Load| {
        let (mesh, material) = plate(0.0);
        DynamicContactProblem::builder()
            .body(Body::new(mesh.clone(), material))
            .body(
                Body::new(mesh, material)
                    .with_load(Load::body_force([0.0, 1.0]))
                    .with_load(load),
            )
            .with_time_step(1e-3)
            .build()
            .unwrap_err()
    };
    let error = build(Load::pressure("topp", 1.0));
    let text = error.to_string();
    assert!(
        matches!(
            error,
            Error::Problem(ProblemError::InvalidLoad {
                body: 1,
                load: 1,
                ..
            })
        ),
        "{error:?}"
    );
    assert!(
        text.contains("\"topp\"") && text.contains("top") && text.contains("left"),
        "{text}"
    );
    let error = build(Load::pressure(Edge::Top, 1.0).ramped(0.01, 0.01));
    assert!(error.to_string().contains("t0 < t1"), "{error}");
    let error = build(Load::traction(vec![0], [1.0, 0.0]));
    assert!(error.to_string().contains("no boundary edge"), "{error}");
    let error = build(Load::nodal_force(vec![999], [1.0, 0.0]));
    assert!(error.to_string().contains("node 999"), "{error}");
    let error = build(Load::pressure(Edge::Top, f64::NAN));
    assert!(error.to_string().contains("not finite"), "{error}");
    let (mesh, material) = plate(0.0);
    let error = DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_gravity([0.0, f64::INFINITY]))
        .with_time_step(1e-3)
        .build()
        .unwrap_err();
    assert!(error.to_string().contains("gravity"), "{error}");
}

#[test]
fn a_time_function_that_returns_nan_fails_the_step_and_changes_nothing() {
    let (mesh, material) = plate(0.0);
    let load = Load::body_force([0.0, 1.0]).with_time_function(TimeFunction::custom(|t| {
        if t > 0.0025 {
            f64::NAN
        } else {
            1.0
        }
    }));
    let mut sim = DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_load(load))
        .with_time_step(1e-3)
        .build()
        .unwrap();
    sim.step().unwrap();
    sim.step().unwrap();
    let (u, e, steps) = (
        sim.displacement().to_vec(),
        sim.energies(),
        sim.step_count(),
    );
    let error = sim.step().unwrap_err();
    // The load's time function is NaN at t = 3 ms: the step names the time,
    // the body, node and component of the first non-finite load entry.
    assert!(
        error
            .to_string()
            .contains("the load at t = 3.000000e-3 is NaN at body 0"),
        "{error}"
    );
    assert_eq!(
        (sim.displacement(), sim.energies(), sim.step_count()),
        (&u[..], e, steps)
    );
}
