//! A run continued from a [`Checkpoint`] is the same, bit for bit, as one
//! that never went back: every field of the state, of `last_step()` and
//! of `energies()` compared for equality of their bit patterns, over
//! hundreds of steps, on the paper's three examples, on surface contact
//! (node-to-segment and mortar) and on a start from static equilibrium.
//!
//! Regression: before the checkpoint held everything the next steps
//! depend on (the products `K U`, `M V` updated from step to step and the
//! count of steps since they were formed exactly, the velocity kept as
//! `W - M^-1 E_c p`, the pair filter's memory of the contact episode, the
//! LCPs' warm starts, the impulse system's kept factor, the contact rows
//! and their version), a checkpoint at step 6 (or 63-65) restored after
//! five more steps first differed from an uninterrupted run at step 7
//! (Example 2 at mu = 0.1: 1.8e-15 relative; Example 3: 3.0e-15, drifting
//! to 1.3e-12 by step 100); the test then compared 6 steps to 1e-12.

use contact2d::paper;
use contact2d::prelude::*;
use contact2d::problem::DynamicContactProblemBuilder;

use super::two_blocks;

/// Everything a step leaves that a user can read, as text: `{:?}` of an
/// `f64` is its shortest round-trip form, so two equal texts are two equal
/// bit patterns (`-0.0` and `0.0` differ; NaN would never be equal,
/// which a finite run never shows). The velocity is read on every third
/// step only, so that checkpoints are taken both with and without it
/// formed (forming it changes what the next step starts from).
fn observe(sim: &Simulation) -> String {
    let velocity = if sim.step_count() % 3 == 0 {
        format!("{:?}", sim.velocity())
    } else {
        String::new()
    };
    format!(
        "{} {:?} {velocity} {:?} {:?} {:?}",
        sim.step_count(),
        sim.displacement(),
        sim.last_step(),
        sim.energies(),
        sim.momentum(),
    )
}

/// Run `steps` steps straight, then again from a fresh build with a
/// detour at each of `checkpoints`: checkpoint, `ahead` steps on, restore;
/// every step of the second run after a restore must be the first run's.
fn replays(
    name: &str,
    build: impl Fn() -> DynamicContactProblemBuilder,
    checkpoints: &[usize],
    steps: usize,
) {
    let ahead = 5;
    let mut straight = build().build().unwrap();
    let mut expected = vec![observe(&straight)];
    for _ in 0..steps {
        straight.step().unwrap();
        expected.push(observe(&straight));
    }
    let mut sim = build().build().unwrap();
    assert_eq!(observe(&sim), expected[0], "{name}: the start");
    for step in 1..=steps {
        if checkpoints.contains(&(step - 1)) {
            let saved = sim.checkpoint();
            for _ in 0..ahead {
                sim.step().unwrap();
                observe(&sim);
            }
            sim.restore(&saved).unwrap();
            assert_eq!(sim.step_count(), step - 1);
            assert_eq!(
                observe(&sim),
                expected[step - 1],
                "{name}: restored at step {}",
                step - 1
            );
        }
        sim.step().unwrap();
        let seen = observe(&sim);
        if seen != expected[step] {
            let first = seen
                .split(' ')
                .zip(expected[step].split(' '))
                .position(|(a, b)| a != b);
            panic!(
                "{name}: step {step} differs from the straight run (first at token {first:?}):\n{seen}\n{}",
                expected[step]
            );
        }
    }
}

const CHECKPOINTS: [usize; 5] = [6, 63, 64, 65, 150];

#[test]
fn example_1_replays_from_checkpoints() {
    replays(
        "Example 1",
        || paper::rod_impact(KimKwak::trapezoidal()).unwrap(),
        &CHECKPOINTS,
        200,
    );
}

#[test]
fn example_2_replays_from_checkpoints() {
    for mu in [0.1, 0.4] {
        replays(
            &format!("Example 2, mu = {mu}"),
            || paper::oblique_plate(mu).unwrap(),
            &CHECKPOINTS,
            200,
        );
    }
}

#[test]
fn example_3_replays_from_checkpoints() {
    replays(
        "Example 3",
        || paper::round_plate().unwrap(),
        &CHECKPOINTS,
        200,
    );
}

#[test]
fn surface_contact_replays_from_checkpoints() {
    for method in [SurfaceMethod::NodeToSegment, SurfaceMethod::Mortar] {
        replays(
            method.name(),
            || {
                two_blocks::sliding_block(3.0, 0.2, method)
                    .0
                    .with_integrator(KimKwak::numerically_damped(0.9).unwrap())
            },
            &CHECKPOINTS,
            200,
        );
    }
}

#[test]
fn the_complementarity_impact_law_replays_from_checkpoints() {
    replays(
        "Example 2, complementarity impacts",
        || {
            let builder = paper::oblique_plate(0.4).unwrap();
            let settings = builder
                .integrator_settings()
                .with_impact_correction(ImpactCorrection::Complementarity);
            builder.with_integrator(settings)
        },
        &CHECKPOINTS,
        200,
    );
}

/// A block of rubber on a slope (mu = 0.8: it sticks) started from its
/// static equilibrium, and pushed by a load that grows from t = 0.05 s.
#[test]
fn a_start_from_equilibrium_replays_from_checkpoints() {
    let build = || {
        let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 8, 4).unwrap();
        let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
        let rubber = Isotropic {
            youngs_modulus: 1.0e7,
            poissons_ratio: 0.3,
            density: 2000.0,
        };
        let top = mesh.edge_nodes(Edge::Top).unwrap();
        let body = Body::new(mesh, Material::plane_stress(rubber, 0.01).unwrap());
        let mut builder = DynamicContactProblem::builder();
        let block = builder.add_body(body);
        let a = 30f64.to_radians();
        let g = 9.81;
        builder
            .rigid_obstacle(Obstacle::floor(0.0).unwrap(), block, bottom, 0.8)
            .with_gravity([g * a.sin(), -g * a.cos()])
            .with_load(move |t, f| {
                let push = 40.0 * (t - 0.05).max(0.0);
                for &node in &top {
                    f[2 * node] += push;
                }
            })
            .with_time_step(1e-3)
            .start_from_equilibrium()
    };
    replays("a block from equilibrium", build, &CHECKPOINTS, 200);
}
