//! The three answers to a body that starts inside an obstacle: refused
//! (the default), adjusted (`adjust_initial_penetration`: the nodes'
//! reference coordinates move onto the obstacle, no strain, no energy) and
//! allowed (`allow_initial_penetration`: the first step pushes the nodes
//! out, with energy gained).

use contact2d::assembly::MassMatrix;
use contact2d::problem::{DynamicContactProblemBuilder, ProblemError};
use contact2d::{prelude::*, Error};

const SUNK: f64 = 0.002;

/// A plate 8 cm x 4 cm (4 x 2 elements, E = rho = 1e4, nu = 0) whose
/// bottom is `depth` below the floor `y = 0`, moving at `velocity`;
/// frictionless, trapezoidal rule with `mass`, dt = 1 ms.
fn sunk_plate(depth: f64, velocity: [f64; 2], mass: MassMatrix) -> DynamicContactProblemBuilder {
    let mesh = Mesh::rectangle([0.0, -depth], [0.08, 0.04], 4, 2).unwrap();
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0e4,
            poissons_ratio: 0.0,
            density: 1.0e4,
        },
        0.01,
    )
    .unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_initial_velocity(velocity))
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, bottom, 0.0)
        .with_integrator(KimKwak::trapezoidal().with_mass_matrix(mass))
        .with_time_step(1e-3)
}

/// The largest `|E(t) / E(0) - 1|` over `steps` steps (E = kinetic +
/// elastic; frictionless, no loads: the total energy of the exact motion).
fn largest_energy_change(simulation: &mut Simulation, steps: usize) -> f64 {
    let initial = simulation.initial_energy();
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        simulation.step().unwrap();
        let e = simulation.energies();
        worst = worst.max(((e.kinetic + e.elastic) / initial - 1.0).abs());
    }
    worst
}

#[test]
fn adjusted_nodes_touch_the_floor_and_gain_no_energy() {
    // Sliding along the floor (the paper's scheme) and falling onto it
    // (redistributed mass, whose impacts conserve energy).
    for (velocity, mass) in [
        ([0.1, 0.0], MassMatrix::Consistent),
        ([0.1, -0.1], MassMatrix::Redistributed),
    ] {
        let mut simulation = sunk_plate(SUNK, velocity, mass)
            .adjust_initial_penetration()
            .build()
            .unwrap();
        // The five bottom nodes moved up by 2 mm onto y = 0, nothing else.
        let moved = simulation.initial_adjustments().to_vec();
        let nodes: Vec<usize> = moved.iter().map(|m| m.node.node).collect();
        assert_eq!(nodes, vec![0, 1, 2, 3, 4], "{moved:?}");
        for m in &moved {
            assert_eq!(m.node.body, 0);
            assert!((m.distance - SUNK).abs() <= 1e-12 * SUNK, "{m:?}");
            assert_eq!(m.to[0], m.from[0]);
            assert!(m.to[1].abs() <= 1e-12 * SUNK, "{m:?}");
            let mesh = simulation.bodies()[0].mesh();
            assert_eq!(mesh.nodes()[m.node.node], m.to);
        }
        // No pair penetrates at t = 0; the body is unstrained.
        let gaps = simulation.contact().gap0().to_vec();
        assert!(gaps.iter().all(|&g| g >= -1e-12 * SUNK), "{gaps:?}");
        assert_eq!(simulation.energies().elastic, 0.0);
        let change = largest_energy_change(&mut simulation, 100);
        eprintln!(
            "adjusted, {velocity:?}, {mass:?}: largest |E/E0 - 1| over 100 steps {change:.2e}"
        );
        assert!(change <= 1e-12, "{velocity:?}, {mass:?}: {change:e}");
    }
}

#[test]
fn allowed_penetration_is_pushed_out_with_energy_gained() {
    // The same plate, allowed in: the first LCP closes the 2 mm overlap in
    // one step, and the contact force that does it does work.
    let mut simulation = sunk_plate(SUNK, [0.1, -0.1], MassMatrix::Redistributed)
        .allow_initial_penetration()
        .build()
        .unwrap();
    assert!(simulation.initial_adjustments().is_empty());
    let gaps = simulation.contact().gap0().to_vec();
    assert!(gaps.iter().all(|&g| (g + SUNK).abs() < 1e-12), "{gaps:?}");
    let change = largest_energy_change(&mut simulation, 100);
    eprintln!("allowed: largest |E/E0 - 1| over 100 steps {change:.2e}");
    // Measured: 29 % of the initial energy (with the consistent mass the
    // same plate gains 228 times it, tests/dynamics/impact_laws.rs).
    assert!(change > 0.1, "{change:e}");
    // And the default still refuses it, naming the deepest pairs.
    let refused = sunk_plate(SUNK, [0.1, -0.1], MassMatrix::Consistent).build();
    assert!(
        matches!(
            refused,
            Err(Error::Problem(ProblemError::InitialPenetration { ref pairs })) if pairs.len() == 5
        ),
        "{refused:?}"
    );
}

#[test]
fn an_adjustment_that_inverts_an_element_is_refused() {
    // 30 mm deep with elements 20 mm tall: the bottom nodes would move
    // above the middle row.
    let result = sunk_plate(0.03, [0.0, 0.0], MassMatrix::Consistent)
        .adjust_initial_penetration()
        .build();
    match result {
        Err(Error::Problem(ProblemError::AdjustmentInvalidatesMesh {
            body, node, depth, ..
        })) => {
            assert_eq!(body, 0);
            assert!(node <= 4, "a bottom node, got {node}");
            assert!((depth - 0.03).abs() < 1e-12, "{depth}");
            let message = result.unwrap_err().to_string();
            assert!(
                message.contains("body 0") && message.contains("node"),
                "{message}"
            );
        }
        other => panic!("expected AdjustmentInvalidatesMesh, got {other:?}"),
    }
}

#[test]
fn a_node_to_node_pair_is_adjusted_onto_its_partner() {
    // Two 2 x 1 blocks side by side, the left one 1 mm into the right one
    // along x; the left block's right nodes move back onto the right
    // block's left nodes (normal (-1, 0), the right block's outward).
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0e4,
            poissons_ratio: 0.0,
            density: 1.0e4,
        },
        0.01,
    )
    .unwrap();
    let left = Mesh::rectangle([-0.039, 0.0], [0.04, 0.02], 2, 1).unwrap();
    let right = Mesh::rectangle([0.0, 0.0], [0.04, 0.02], 2, 1).unwrap();
    let pairs: Vec<(usize, usize)> = left
        .edge_nodes(Edge::Right)
        .unwrap()
        .into_iter()
        .zip(right.edge_nodes(Edge::Left).unwrap())
        .collect();
    let mut builder = DynamicContactProblem::builder();
    let a = builder.add_body(Body::new(left, material).with_initial_velocity([0.1, 0.0]));
    let b = builder.add_body(Body::new(right, material));
    let simulation = builder
        .node_to_node(a, b, pairs, [-1.0, 0.0], 0.0)
        .with_time_step(1e-3)
        .adjust_initial_penetration()
        .build()
        .unwrap();
    let moved = simulation.initial_adjustments();
    assert_eq!(moved.len(), 2, "{moved:?}");
    for m in moved {
        assert_eq!(m.node.body, 0);
        assert!((m.distance - 0.001).abs() < 1e-12, "{m:?}");
        assert!(m.to[0].abs() < 1e-15, "{m:?}");
    }
    let gaps = simulation.contact().gap0();
    assert!(gaps.iter().all(|&g| g.abs() < 1e-15), "{gaps:?}");
}
