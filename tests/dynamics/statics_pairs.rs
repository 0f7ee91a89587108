//! Statics with every kind of pair and a partial support (issue 12): two
//! stacked blocks with node-to-node pairs on a floor, a block pinned at one
//! node whose rotation only contact holds, and the surface contacts solved
//! twice.

use contact2d::prelude::*;

use crate::patch_contact::patch_test;

const RHO: f64 = 2000.0;
const G: f64 = 9.81;

fn material() -> Material {
    let rubber = Isotropic {
        youngs_modulus: 1e7,
        poissons_ratio: 0.3,
        density: RHO,
    };
    Material::plane_strain(rubber, 1.0).unwrap()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// A block 0.2 x 0.05 m on a floor and a block 0.2 x 0.04 m on it, with
/// matching meshes: node-to-node pairs at the interface, no support (six
/// rigid modes held only by contact).
#[test]
fn stacked_blocks_interface_forces_carry_the_upper_weight() {
    for mu in [0.0, 0.5] {
        let lower_mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.05], 10, 3).unwrap();
        let upper_mesh = Mesh::rectangle([0.0, 0.05], [0.2, 0.04], 10, 2).unwrap();
        let bottom = lower_mesh.edge_nodes(Edge::Bottom).unwrap();
        let mut builder = DynamicContactProblem::builder();
        let lower = builder.add_body(Body::new(lower_mesh, material()));
        let upper = builder.add_body(Body::new(upper_mesh, material()));
        let mut simulation = builder
            .rigid_obstacle(Obstacle::floor(0.0).unwrap(), lower, bottom, mu)
            .coincident_nodes(upper, lower, [0.0, 1.0], mu)
            .with_gravity([0.0, -G])
            .with_time_step(1e-3)
            .build()
            .unwrap();
        let solution = simulation.solve_static().unwrap();
        let contact = simulation.contact();
        let (mut normal, mut tangential, mut pairs) = (0.0, 0.0, 0);
        for j in 0..contact.len() {
            if contact.second_node_dofs(j).is_some() {
                normal += solution.contact.normal_force[j];
                tangential += solution.contact.tangential_force[j];
                pairs += 1;
            }
        }
        assert_eq!(pairs, 11);
        let upper_weight = RHO * 0.2 * 0.04 * G;
        assert!(
            (normal - upper_weight).abs() <= 1e-12 * upper_weight,
            "mu {mu}: interface {normal}, weight {upper_weight}"
        );
        assert!(tangential.abs() <= 1e-12 * upper_weight, "{tangential:e}");
        let total = upper_weight + RHO * 0.2 * 0.05 * G;
        let [fx, fy] = solution.contact_resultant(&simulation);
        assert!((fy - total).abs() <= 1e-12 * total && fx.abs() <= 1e-12 * total);
        // And again from there: nothing moves.
        let again = simulation.solve_static().unwrap();
        let du = max_diff(&solution.displacement, &again.displacement);
        assert!(du <= 1e-12 * max_abs(&solution.displacement), "{du:e}");
    }
}

/// A block 0.2 x 0.05 m pinned at its top-left corner and resting on a
/// floor: only its rotation about the pin is free, and only the floor
/// holds it. The moment of the contact forces about the pin balances that
/// of the weight.
#[test]
fn a_pinned_block_has_its_rotation_held_by_contact() {
    for mu in [0.0, 0.3] {
        let (l, h) = (0.2, 0.05);
        let mesh = Mesh::rectangle([0.0, 0.0], [l, h], 8, 2).unwrap();
        let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
        let pin = (0..mesh.node_count())
            .find(|&n| mesh.nodes()[n] == [0.0, h])
            .unwrap();
        let xs: Vec<f64> = bottom.iter().map(|&n| mesh.nodes()[n][0]).collect();
        let mut builder = DynamicContactProblem::builder();
        let block = builder.add_body(Body::new(mesh, material()).with_fixed_nodes([pin]));
        let mut simulation = builder
            .rigid_obstacle(Obstacle::floor(0.0).unwrap(), block, bottom, mu)
            .with_gravity([0.0, -G])
            .with_time_step(1e-3)
            .build()
            .unwrap();
        let solution = simulation.solve_static().unwrap();
        let c = &solution.contact;
        // About the pin (0, h): a floor force (Pt, Pn) at (x, 0) has the
        // moment x Pn + h Pt; the weight at (l/2, h/2), -W l/2.
        let weight = RHO * l * h * G;
        let moment: f64 = (0..xs.len())
            .map(|j| xs[j] * c.normal_force[j] + h * c.tangential_force[j])
            .sum();
        assert!(
            (moment - weight * l / 2.0).abs() <= 1e-12 * weight * l,
            "mu {mu}: moment {moment}, weight's {}",
            weight * l / 2.0
        );
        assert!(c.normal_force.iter().any(|&p| p > 0.0));
        let again = simulation.solve_static().unwrap();
        let du = max_diff(&solution.displacement, &again.displacement);
        assert!(du <= 1e-12 * max_abs(&solution.displacement), "{du:e}");
    }
}

/// The contact patch test's static solve (a block held by a surface
/// contact) repeated from its solution. Mortar: nothing changes. Node to
/// segment: the rows are found again in the deformed configuration (the
/// slave nodes project at new points of the deformed master segments), so
/// a repeated solve is a new linearization, not the same problem; the
/// repeated solves converge, each change about a tenth of the previous
/// one (measured: 2.4e-5, 2.2e-6, 2.1e-7 m on |u| = 6.5e-3 m).
#[test]
fn surface_contacts_solved_again_stay_or_converge() {
    let (mut simulation, _, _) = patch_test(SurfaceMethod::Mortar);
    let first = simulation.last_step().contact.clone();
    let u = simulation.displacement().to_vec();
    let again = simulation.solve_static().unwrap();
    let du = max_diff(&u, &again.displacement);
    assert!(du <= 1e-12 * max_abs(&u), "mortar: {du:e}");
    let p = max_abs(&first.normal_force);
    let dp = max_diff(&first.normal_force, &again.contact.normal_force);
    assert!(dp <= 1e-11 * p, "mortar: {dp:e}");

    let (mut simulation, _, _) = patch_test(SurfaceMethod::NodeToSegment);
    let mut previous = simulation.displacement().to_vec();
    let mut change = f64::INFINITY;
    for k in 0..3 {
        let next = simulation.solve_static().unwrap();
        let d = max_diff(&previous, &next.displacement);
        assert!(
            d <= 0.2 * change,
            "solve {k}: change {d:e} after {change:e}"
        );
        assert!(d <= 1e-2 * max_abs(&previous), "solve {k}: change {d:e}");
        change = d;
        previous = next.displacement;
    }
}
