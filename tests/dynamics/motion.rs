//! Prescribed motion: a bar whose end is driven at constant speed against
//! bar theory (the wave front at `c t`, the stress `rho c v` behind it, the
//! work `rho c v^2 A t`), the energy balance over all degrees of freedom
//! with impacts, prescribed displacements followed exactly, bad motions.

use contact2d::prelude::*;
use contact2d::problem::{Motion, ProblemError, TimeFunction};

const LENGTH: f64 = 1.0;
const HEIGHT: f64 = 0.05;
const THICKNESS: f64 = 0.01;
const NX: usize = 100;

fn bar_material() -> Material {
    Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0e4,
            poissons_ratio: 0.0,
            density: 1.0,
        },
        THICKNESS,
    )
    .unwrap()
}

fn residual(sim: &Simulation) -> f64 {
    let e = sim.energies();
    let by_hand = e.total()
        - sim.initial_energy()
        - e.external_work
        - e.contact_work
        - e.impulse_energy_change
        - e.prescribed_work;
    // `Energies::residual` is the same balance, the prescribed work included.
    // (summed in another order: equal to round-off of the terms).
    assert!(
        (e.residual() - by_hand).abs() <= 1e-12 * e.scale().max(f64::MIN_POSITIVE),
        "{} {} {} {} {:?}",
        e.residual(),
        by_hand,
        e.initial,
        sim.initial_energy(),
        e
    );
    by_hand
}

#[test]
fn a_bar_end_driven_at_constant_speed_follows_bar_theory() {
    let material = bar_material();
    let (c, rho, v) = (material.bar_wave_speed(), material.density(), 0.01);
    let h = LENGTH / NX as f64;
    for mass in [MassMatrix::Consistent, MassMatrix::Lumped] {
        let mesh = Mesh::rectangle([0.0, 0.0], [LENGTH, HEIGHT], NX, 1).unwrap();
        let body = Body::new(mesh, material)
            .with_prescribed_motion(Motion::velocity(Edge::Left, [v, 0.0]).only_x());
        let mut sim = DynamicContactProblem::builder()
            .body(body)
            .with_integrator(KimKwak::trapezoidal().with_mass_matrix(mass))
            .with_time_step(0.5 * h / c)
            .build()
            .unwrap();
        let t_end = 0.6 * LENGTH / c;
        let mut largest = 0.0_f64;
        sim.run_until(t_end, |s| {
            largest = largest.max(residual(s).abs());
        })
        .unwrap();
        let t = sim.time();
        // The driven end is where it was sent, moving at v.
        let end = sim.node_displacement(0, 0).unwrap();
        assert!(
            (end[0] - v * t).abs() <= 1e-12 * v * t,
            "{mass:?}: end at {}",
            end[0]
        );
        assert!((sim.node_velocity(0, 0).unwrap()[0] - v).abs() <= 1e-12 * v);
        // Stress of the bottom row, element by element.
        let u = sim.body_displacement(0).expect("body 0 exists");
        let stress: Vec<f64> = (0..NX)
            .map(|i| material.youngs_modulus() * (u[2 * (i + 1)] - u[2 * i]) / h)
            .collect();
        let sigma = -rho * c * v;
        let behind: Vec<f64> = stress[5..(0.75 * c * t / h) as usize].to_vec();
        let mean = behind.iter().sum::<f64>() / behind.len() as f64;
        assert!(
            (mean - sigma).abs() <= 0.01 * sigma.abs(),
            "{mass:?}: mean stress {mean} vs {sigma}"
        );
        // The front: where the stress first falls below half the plateau.
        let front = stress.iter().position(|&s| s > 0.5 * sigma).unwrap() as f64 * h;
        assert!(
            (front - c * t).abs() <= 3.0 * h,
            "{mass:?}: front at {front}, c t = {}",
            c * t
        );
        // Work of the driven end: the force rho c v A times v t.
        let work = rho * c * v * v * HEIGHT * THICKNESS * t;
        let e = sim.energies();
        assert!(
            (e.prescribed_work - work).abs() <= 0.01 * work,
            "{mass:?}: W_p {} vs {work}",
            e.prescribed_work
        );
        // Half kinetic, half elastic, as in bar theory.
        assert!(
            (e.kinetic - 0.5 * work).abs() <= 0.03 * work,
            "{mass:?}: kinetic {}",
            e.kinetic
        );
        assert!(
            largest <= 1e-11 * work,
            "{mass:?}: balance off by {largest:e} of {work:e}"
        );
    }
}

#[test]
fn energy_balance_closes_with_a_driven_column_hitting_the_floor() {
    let material = bar_material();
    for mass in [MassMatrix::Consistent, MassMatrix::Lumped] {
        let mesh = Mesh::rectangle([0.0, 2e-4], [0.02, 0.1], 2, 10).unwrap();
        let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
        let body = Body::new(mesh, material)
            .with_gravity([0.0, -9.81])
            .with_prescribed_motion(
                Motion::velocity("top", [0.0, -0.05])
                    .only_y()
                    .smooth_step(0.0, 2e-3),
            );
        let mut sim = DynamicContactProblem::builder()
            .body(body)
            .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, bottom, 0.0)
            .with_integrator(KimKwak::trapezoidal().with_mass_matrix(mass))
            .with_time_step(2e-5)
            .build()
            .unwrap();
        let (mut largest, mut scale, mut impulses, mut contact) = (0.0_f64, 0.0_f64, 0, 0);
        for _ in 0..600 {
            let o = sim.step().unwrap();
            impulses += o.normal_impulse.iter().any(|&x| x != 0.0) as usize;
            contact += o.contact.normal_force.iter().any(|&x| x > 0.0) as usize;
            scale = scale
                .max(sim.energies().total().abs())
                .max(sim.energies().prescribed_work.abs());
            largest = largest.max(residual(&sim).abs());
        }
        assert!(
            impulses > 0 && contact > 0,
            "{mass:?}: the column must hit the floor"
        );
        assert!(sim.energies().prescribed_work > 0.0);
        assert!(
            largest <= 1e-10 * scale,
            "{mass:?}: balance off by {largest:e} of {scale:e}"
        );
    }
}

#[test]
fn a_prescribed_displacement_is_followed_exactly_and_checkpoints_rewind_it() {
    let material = bar_material();
    let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.02], 10, 2).unwrap();
    let shape = TimeFunction::smooth_step(0.0, 0.01);
    let body = Body::new(mesh, material)
        .with_fixed_nodes([0, 11, 22])
        .with_prescribed_motion(
            Motion::displacement(Edge::Right, [1e-3, -2e-3]).with_time_function(shape.clone()),
        );
    let mut sim = DynamicContactProblem::builder()
        .body(body)
        .with_time_step(1e-4)
        .build()
        .unwrap();
    let mut checkpoint = None;
    for step in 1..=150 {
        sim.step().unwrap();
        let g = shape.value(sim.time());
        let u = sim.node_displacement(0, 32).unwrap();
        assert_eq!(u, [1e-3 * g, -2e-3 * g], "step {step}");
        if step == 50 {
            checkpoint = Some(sim.checkpoint());
        }
    }
    let (u, e) = (sim.displacement().to_vec(), sim.energies());
    assert!(e.prescribed_work != 0.0);
    sim.restore(checkpoint.as_ref().unwrap()).unwrap();
    for _ in 0..100 {
        sim.step().unwrap();
    }
    // Rewound to round-off (restoring recomputes the products K U, M V).
    for (a, b) in sim.displacement().iter().zip(&u) {
        assert!((a - b).abs() <= 1e-12 * 2e-3, "{a} vs {b}");
    }
    let rewound = sim.energies();
    assert!((rewound.prescribed_work - e.prescribed_work).abs() <= 1e-12 * e.prescribed_work);
    assert!((rewound.total() - e.total()).abs() <= 1e-12 * e.total());
}

#[test]
fn bad_motions_are_refused() {
    let material = bar_material();
    let build = |body: fn(Body) -> Body| {
        let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.02], 10, 2).unwrap();
        DynamicContactProblem::builder()
            .body(body(Body::new(mesh, material)))
            .with_time_step(1e-4)
            .build()
            .unwrap_err()
    };
    let error = build(|b| {
        b.with_fixed_nodes([0])
            .with_prescribed_motion(Motion::velocity(Edge::Left, [1.0, 0.0]))
    });
    assert!(
        matches!(
            error,
            Error::Problem(ProblemError::ConflictingPrescription {
                body: 0,
                node: 0,
                component: 0
            })
        ),
        "{error:?}"
    );
    let error = build(|b| {
        b.with_prescribed_motion(Motion::velocity(Edge::Left, [1.0, 0.0]).only_x())
            .with_prescribed_motion(Motion::displacement(vec![0], [0.0, 0.0]))
    });
    assert!(
        matches!(
            error,
            Error::Problem(ProblemError::ConflictingPrescription { .. })
        ),
        "{error:?}"
    );
    let error = build(|b| b.with_prescribed_motion(Motion::velocity("lft", [1.0, 0.0])));
    assert!(
        matches!(
            error,
            Error::Problem(ProblemError::InvalidMotion {
                body: 0,
                motion: 0,
                ..
            })
        ),
        "{error:?}"
    );
    assert!(error.to_string().contains("left"), "{error}");
    let error = build(|b| b.with_prescribed_motion(Motion::velocity("left", [f64::NAN, 0.0])));
    assert!(error.to_string().contains("not finite"), "{error}");
}

/// A motion whose time function is not finite during the run is a failed
/// step with its step, time, body and node, and the simulation keeps its
/// last good state (it was `ProblemError::NonFinite` with body only).
#[test]
fn a_motion_that_is_not_finite_during_the_run_is_a_failed_step() {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.02], 10, 2).unwrap();
    // Finite until t = 2.5e-4, then NaN.
    let shape = TimeFunction::custom(|t| if t < 2.5e-4 { t } else { f64::NAN });
    let body = Body::new(mesh, bar_material()).with_prescribed_motion(
        Motion::displacement(Edge::Right, [1e-3, 0.0]).with_time_function(shape),
    );
    let mut simulation = DynamicContactProblem::builder()
        .body(body)
        .with_time_step(1e-4)
        .build()
        .unwrap();
    simulation.step().unwrap();
    simulation.step().unwrap();
    let before = simulation.displacement().to_vec();
    let error = simulation.step().unwrap_err();
    let Error::Step(step_error) = &error else {
        panic!("{error:?}");
    };
    let contact2d::integrator::StepError::NonFiniteMotion {
        step,
        time,
        motion_time,
        body,
        node,
        component,
        value,
    } = **step_error
    else {
        panic!("{error:?}");
    };
    assert_eq!((step, body, component), (3, 0, 0));
    assert!((time - 2e-4).abs() < 1e-18 && (motion_time - 3e-4).abs() < 1e-18);
    assert!(value.is_nan());
    // The first driven node of the right edge (i = 10 on the bottom row).
    assert_eq!(node, 10);
    assert!(error.to_string().contains("prescribed motion"), "{error}");
    assert_eq!(simulation.step_count(), 2);
    assert_eq!(simulation.displacement(), &before[..]);
}
