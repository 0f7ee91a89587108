//! Surface contacts (node-to-segment and mortar): non-matching meshes
//! under gravity (against hand-made nearest-node pairs), Example 1 with
//! its node pairs replaced by a surface contact, large sliding, and bad
//! surfaces. The two-block models are `tests/support/two_blocks.rs`.

use contact2d::paper::{self, rods};
use contact2d::prelude::*;
use contact2d::problem::{DynamicContactProblemBuilder, ProblemError};

use crate::two_blocks::{self, soft, stacked, stacked_meshes, G};

/// The y of the master's top surface (its deformed top edge) at `x`.
fn master_height(sim: &Simulation, lower: BodyId, x: f64) -> Option<f64> {
    let mesh = sim.body(lower).unwrap().mesh();
    let top = mesh.edge_nodes(Edge::Top).unwrap();
    let pos = |n: usize| {
        let u = sim.node_displacement(lower, n).unwrap();
        let p = mesh.nodes()[n];
        [p[0] + u[0], p[1] + u[1]]
    };
    top.windows(2).find_map(|w| {
        let (a, b) = (pos(w[0]), pos(w[1]));
        (a[0] <= x && x <= b[0]).then(|| a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]))
    })
}

#[test]
fn stacked_blocks_with_non_matching_meshes_carry_the_weight_without_penetrating() {
    let (sim, upper, r) = settled_stack(Interface::Surface(SurfaceMethod::NodeToSegment));
    assert_eq!(sim.contact().len(), 6, "one pair per slave node");
    eprintln!(
        "stacked blocks: kinetic energy {:.3e} J, elastic {:.3e} J",
        sim.energies().kinetic,
        sim.energies().elastic
    );
    eprintln!(
        "stacked blocks: interface force off the weight by {:.2e}; deepest penetration {:.3e} h",
        r.force_error, r.penetration
    );
    assert!(
        r.force_error < 1e-6,
        "interface force off by {:e}",
        r.force_error
    );
    // Penetration of the slave nodes into the deformed master surface.
    assert!(r.penetration <= 1e-6, "penetration {:e} h", r.penetration);
    // The block did settle by a visible amount (the test is not vacuous).
    let settled = sim.node_displacement(upper, 0).unwrap()[1];
    assert!(settled < -1e-4, "{settled}");
}

#[test]
fn stacked_blocks_with_mortar_carry_the_weight_with_zero_weighted_gaps() {
    let (sim, upper, r) = settled_stack(Interface::Surface(SurfaceMethod::Mortar));
    let contact = sim.contact();
    let c = &sim.last_step().contact;
    // The weighted gaps at the end of the last step, relative to the
    // element size, over the pairs that carry load.
    let h = 1.0 / 7.0;
    let loaded: Vec<usize> = (0..contact.len())
        .filter(|&j| c.normal_force[j] > 0.0)
        .collect();
    let worst_gap = loaded
        .iter()
        .map(|&j| c.gap[j].abs())
        .fold(0.0_f64, f64::max);
    eprintln!(
        "stacked blocks, Mortar: interface force off the weight by {:.2e}; {} of {} pairs \
         loaded, largest weighted gap {worst_gap:.2e} m = {:.2e} h; deepest nodal penetration \
         {:.3e} h",
        r.force_error,
        loaded.len(),
        contact.len(),
        worst_gap / h,
        r.penetration
    );
    assert!(
        r.force_error < 1e-6,
        "interface force off by {:e}",
        r.force_error
    );
    assert_eq!(loaded.len(), contact.len(), "every slave node carries load");
    assert!(worst_gap < 1e-12 * h, "weighted gap {worst_gap:e}");
    let settled = sim.node_displacement(upper, 0).unwrap()[1];
    assert!(settled < -1e-4, "{settled}");
}

/// How a stacked-blocks model joins its two blocks.
#[derive(Clone, Copy, Debug)]
enum Interface {
    /// Each bottom node of the upper block paired with the nearest top
    /// node of the lower block (`node_to_node`, normal `+y`).
    NearestNodes,
    /// A surface contact of the upper block's bottom on the lower's top.
    Surface(SurfaceMethod),
}

/// What [`settled_stack`] measures.
#[derive(Clone, Copy, Debug)]
struct Settled {
    /// The interface's vertical force against the upper block's weight.
    force_error: f64,
    /// The deepest penetration of the upper block's bottom nodes into the
    /// lower block's deformed top edge, over the lower element size `h`.
    penetration: f64,
    /// The widest gap of those nodes above that edge, over `h`.
    separation: f64,
}

impl Settled {
    /// How far the slave nodes are off the master surface, either side.
    fn off_surface(&self) -> f64 {
        self.penetration.max(self.separation)
    }
}

/// The stacked blocks of [`stacked`] settled under gravity over 5 s (a
/// damped integrator) with `interface`, the upper block, and what they
/// measure.
fn settled_stack(interface: Interface) -> (Simulation, BodyId, Settled) {
    let (builder, lower, upper) = stacked(0.2, 0.6);
    let builder = match interface {
        Interface::NearestNodes => {
            let (lower_mesh, upper_mesh) = stacked_meshes(0.2, 0.6);
            let tops = lower_mesh.edge_nodes(Edge::Top).unwrap();
            let pairs = upper_mesh
                .edge_nodes(Edge::Bottom)
                .unwrap()
                .into_iter()
                .map(|s| {
                    let x = upper_mesh.nodes()[s][0];
                    let nearest = tops
                        .iter()
                        .copied()
                        .min_by(|&a, &b| {
                            let da = (lower_mesh.nodes()[a][0] - x).abs();
                            let db = (lower_mesh.nodes()[b][0] - x).abs();
                            da.total_cmp(&db)
                        })
                        .unwrap();
                    (s, nearest)
                })
                .collect();
            builder.node_to_node(upper, lower, pairs, [0.0, 1.0], 0.5)
        }
        Interface::Surface(method) => builder.surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            0.5,
            method,
        ),
    };
    let mut sim = builder
        .with_gravity([0.0, -G])
        .with_integrator(KimKwak::numerically_damped(0.9).unwrap())
        .with_time_step(1e-2)
        .build()
        .unwrap();
    sim.run_until(5.0, |_| {}).unwrap();
    let weight = 1000.0 * 0.6 * 0.3 * G;
    let contact = sim.contact();
    let c = &sim.last_step().contact;
    let force: f64 = (0..contact.len())
        .map(|j| {
            let n = contact.normals()[j];
            c.normal_force[j] * n[1] + c.tangential_force[j] * contact.tangent(j)[1]
        })
        .sum();
    let h = 1.0 / 7.0;
    let mesh = sim.body(upper).unwrap().mesh();
    let mut deepest: f64 = 0.0;
    let mut widest: f64 = 0.0;
    for n in mesh.edge_nodes(Edge::Bottom).unwrap() {
        let u = sim.node_displacement(upper, n).unwrap();
        let p = mesh.nodes()[n];
        let top = master_height(&sim, lower, p[0] + u[0]).unwrap();
        deepest = deepest.max(top - (p[1] + u[1]));
        widest = widest.max((p[1] + u[1]) - top);
    }
    let settled = Settled {
        force_error: (force - weight).abs() / weight,
        penetration: deepest / h,
        separation: widest / h,
    };
    (sim, upper, settled)
}

/// Issue 11: hand-made nearest-node pairs carry the weight but put the
/// forces at the wrong points, so the upper block's nodes end off the
/// lower block's surface; node-to-segment holds every slave node on the
/// surface, and mortar holds the surfaces together on average over each
/// node's support.
#[test]
fn nearest_node_pairs_leave_the_slave_nodes_off_the_master_surface() {
    let nearest = settled_stack(Interface::NearestNodes).2;
    let nts = settled_stack(Interface::Surface(SurfaceMethod::NodeToSegment)).2;
    let mortar = settled_stack(Interface::Surface(SurfaceMethod::Mortar)).2;
    for (name, r) in [
        ("nearest-node pairs", nearest),
        ("node-to-segment", nts),
        ("mortar", mortar),
    ] {
        eprintln!(
            "stacked blocks, {name}: interface force off the weight by {:.2e}; slave nodes \
             into the master surface by {:.3e} h at most, above it by {:.3e} h at most",
            r.force_error, r.penetration, r.separation
        );
    }
    // All three carry the weight.
    for r in [nearest, nts, mortar] {
        assert!(r.force_error < 1e-6, "{r:?}");
    }
    // The node pairs hold each slave node at the height of a master node
    // it is not over: off the surface by a visible fraction of h (measured
    // 5.8e-4 h, above it: the master dents most under the paired nodes).
    // Node-to-segment holds every node on the surface, to round-off (3e-18
    // h), many orders of magnitude closer; mortar holds the surfaces
    // together on average over each node's support, its nodes sinking
    // 1.5e-4 h between the master's nodes.
    assert!(nearest.off_surface() > 1e-4, "{nearest:?}");
    assert!(
        nts.off_surface() < 1e-6 * nearest.off_surface(),
        "{nts:?} {nearest:?}"
    );
    assert!(
        mortar.off_surface() < nearest.off_surface(),
        "{mortar:?} {nearest:?}"
    );
}

fn rods_with(surface: bool) -> Simulation {
    if !surface {
        return paper::rod_impact(KimKwak::trapezoidal())
            .unwrap()
            .build()
            .unwrap();
    }
    let h = rods::ELEMENT_SIZE;
    let (n1x, ny) = rods::ELEMENTS_1;
    let (n2x, _) = rods::ELEMENTS_2;
    let dy = rods::WIDTH / ny as f64;
    let rod1 =
        Mesh::structured(n1x, ny, |i, j| [(i as f64 - n1x as f64) * h, j as f64 * dy]).unwrap();
    let rod2 = Mesh::structured(n2x, ny, |i, j| [i as f64 * h, j as f64 * dy]).unwrap();
    let steel = Material::plane_stress(
        Isotropic {
            youngs_modulus: rods::YOUNGS_MODULUS,
            poissons_ratio: rods::POISSONS_RATIO,
            density: rods::DENSITY,
        },
        rods::THICKNESS,
    )
    .unwrap();
    let mut builder = DynamicContactProblem::builder();
    let rod_1 = builder
        .add_body(Body::new(rod1, steel).with_initial_velocity([rods::INITIAL_VELOCITY, 0.0]));
    let rod_2 = builder.add_body(Body::new(rod2, steel));
    builder
        .surface_contact(
            Surface::edge(rod_1, Edge::Right),
            Surface::edge(rod_2, Edge::Left),
            rods::FRICTION,
            SurfaceMethod::NodeToSegment,
        )
        // The paper's scheme, as `paper::rod_impact` is given above.
        .with_integrator(KimKwak::trapezoidal())
        .with_time_step(rods::TIME_STEP)
        .build()
        .unwrap()
}

#[test]
fn example_1_with_a_surface_contact_matches_the_node_pairs() {
    let stress = |s: &Simulation| {
        s.last_step().contact.normal_force.iter().sum::<f64>() / (rods::WIDTH * rods::THICKNESS)
    };
    let mut history = [Vec::new(), Vec::new()];
    for (k, surface) in [false, true].into_iter().enumerate() {
        let mut sim = rods_with(surface);
        assert_eq!(sim.contact().len(), 7);
        for _ in 0..rods::STEPS {
            sim.step().unwrap();
            history[k].push(stress(&sim));
            assert!((0..7).all(|j| sim.contact().is_active(j)));
        }
    }
    let peak = history[0].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let worst = history[0]
        .iter()
        .zip(&history[1])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0_f64, f64::max);
    eprintln!(
        "Example 1, node-to-segment vs node-to-node: largest difference of the contact stress {:.3e} Pa = {:.3e} of its peak {:.4e} Pa",
        worst,
        worst / peak,
        peak
    );
    assert!(peak > 1e7);
    assert!(
        worst <= 1e-5 * peak,
        "difference {:e} of the peak",
        worst / peak
    );
}

#[test]
fn slave_nodes_beyond_the_master_are_not_in_contact() {
    // The upper block overhangs the lower one on the right: [0.6, 1.4].
    let (builder, lower, upper) = stacked(0.6, 0.8);
    let mut sim = builder
        .surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            0.5,
            SurfaceMethod::NodeToSegment,
        )
        .with_gravity([0.0, -G])
        .with_time_step(2e-3)
        .build()
        .unwrap();
    // Slave nodes at x = 0.6, 0.76, 0.92 are over the master; 1.08.. not.
    let expected = [true, true, true, false, false, false];
    for step in 0..20 {
        sim.step().unwrap();
        let contact = sim.contact();
        let c = &sim.last_step().contact;
        for (j, &expected) in expected.iter().enumerate() {
            assert_eq!(contact.is_active(j), expected, "step {step}, pair {j}");
            if !expected {
                assert_eq!(c.normal_force[j], 0.0);
                assert_eq!(c.status[j], PairStatus::Open);
                assert!(contact.normal_row(j).entries().is_empty());
                assert_eq!(contact.gap0()[j], f64::INFINITY);
            }
        }
    }
    assert!(sim.last_step().contact.normal_force[..3]
        .iter()
        .any(|&p| p > 0.0));
}

fn build_error(builder: DynamicContactProblemBuilder) -> String {
    let err = builder.with_time_step(1e-3).build().unwrap_err();
    err.to_string()
}

#[test]
fn bad_surfaces_are_errors() {
    let surface = |builder: DynamicContactProblemBuilder, slave: Surface, master: Surface| {
        builder.surface_contact(slave, master, 0.0, SurfaceMethod::NodeToSegment)
    };
    let (b, lower, upper) = stacked(0.2, 0.6);
    // Node 7 of the upper block (5 x 3 elements: (1, 1)) is interior.
    let msg = build_error(surface(
        b,
        Surface::nodes(upper, [6, 7]),
        Surface::edge(lower, Edge::Top),
    ));
    assert!(
        msg.contains("surface_contact")
            && msg.contains("body 1")
            && msg.contains("nodes 6 and 7 are not joined by a boundary edge"),
        "{msg}"
    );
    let (b, lower, upper) = stacked(0.2, 0.6);
    let msg = build_error(surface(
        b,
        Surface::nodes(upper, [0, 2]),
        Surface::edge(lower, Edge::Top),
    ));
    assert!(msg.contains("nodes 0 and 2 are not joined"), "{msg}");
    let (b, lower, upper) = stacked(0.2, 0.6);
    let msg = build_error(surface(
        b,
        Surface::nodes(upper, [0, 1, 500]),
        Surface::edge(lower, Edge::Top),
    ));
    assert!(msg.contains("node 500 does not exist"), "{msg}");
    let (b, lower, _) = stacked(0.2, 0.6);
    let msg = build_error(surface(
        b,
        Surface::edge(5, Edge::Bottom),
        Surface::edge(lower, Edge::Top),
    ));
    assert!(msg.contains("body 5 does not exist"), "{msg}");
    let (b, lower, _) = stacked(0.2, 0.6);
    let msg = build_error(surface(
        b,
        Surface::edge(lower, Edge::Bottom),
        Surface::edge(lower, Edge::Top),
    ));
    assert!(msg.contains("self-contact is not supported"), "{msg}");
    let (b, lower, upper) = stacked(0.2, 0.6);
    let msg = build_error(surface(
        b,
        Surface::node_set(upper, "underside"),
        Surface::edge(lower, Edge::Top),
    ));
    assert!(msg.contains("no node set \"underside\""), "{msg}");
    // A bad friction coefficient names the request.
    let (b, lower, upper) = stacked(0.2, 0.6);
    let err = b
        .surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            -1.0,
            SurfaceMethod::NodeToSegment,
        )
        .with_time_step(1e-3)
        .build()
        .unwrap_err();
    assert!(
        matches!(
            err,
            Error::Problem(ProblemError::InvalidContactRequest {
                method: "surface_contact",
                ..
            })
        ),
        "{err:?}"
    );
}

/// The sliding block of the shared model with `integrator`.
fn sliding_block(
    integrator: KimKwak,
    v0: f64,
    mu: f64,
    method: SurfaceMethod,
) -> (Simulation, BodyId) {
    let (builder, upper) = two_blocks::sliding_block(v0, mu, method);
    (builder.with_integrator(integrator).build().unwrap(), upper)
}

#[test]
fn large_sliding_decelerates_at_mu_g_with_a_continuous_normal_force() {
    large_sliding(SurfaceMethod::NodeToSegment);
}

#[test]
fn large_sliding_with_mortar_decelerates_at_mu_g_with_a_continuous_normal_force() {
    large_sliding(SurfaceMethod::Mortar);
}

fn large_sliding(method: SurfaceMethod) {
    let (mu, v0) = (0.2, 3.0);
    let integrator = KimKwak::numerically_damped(0.9).unwrap();
    let (mut sim, upper) = sliding_block(integrator, v0, mu, method);
    let mass = sim.body_mass(upper).unwrap();
    let x_start = sim.body_centre_of_mass(upper).unwrap()[0];
    // (t, vx, total normal force) over the sliding phase.
    let mut samples = Vec::new();
    let mut rebuilt = 0;
    let stop = v0 / (mu * G);
    sim.run_until(0.9 * stop, |s| {
        let c = &s.last_step().contact;
        let normal: f64 = c.normal_force.iter().sum();
        samples.push((s.time(), s.body_momentum(upper).unwrap()[0] / mass, normal));
        rebuilt += usize::from(s.last_step().operators_rebuilt);
    })
    .unwrap();
    let travelled = sim.body_centre_of_mass(upper).unwrap()[0] - x_start;
    let segments = travelled / 0.05;
    // After the transient (the block settling on the surface).
    let steady: Vec<_> = samples.iter().filter(|s| s.0 > 0.2).collect();
    let n = steady.len() as f64;
    let (mt, mv) = (
        steady.iter().map(|s| s.0).sum::<f64>() / n,
        steady.iter().map(|s| s.1).sum::<f64>() / n,
    );
    let slope = steady.iter().map(|s| (s.0 - mt) * (s.1 - mv)).sum::<f64>()
        / steady.iter().map(|s| (s.0 - mt).powi(2)).sum::<f64>();
    let expected = -mu * G;
    let mean_normal = steady.iter().map(|s| s.2).sum::<f64>() / n;
    let spike = steady
        .iter()
        .map(|s| (s.2 - mean_normal).abs())
        .fold(0.0_f64, f64::max);
    eprintln!(
        "large sliding, {}: {segments:.1} master segments passed, deceleration {slope:.5} m/s^2 \
         (mu g = {:.5}, {:+.3}%), normal force {mean_normal:.4} N (weight {:.4} N), \
         largest deviation {:.3}% of the mean, operators rebuilt at {rebuilt} of {} steps",
        method.name(),
        -expected,
        100.0 * (slope - expected) / -expected,
        mass * G,
        100.0 * spike / mean_normal,
        samples.len()
    );
    assert!(segments >= 20.0, "{segments}");
    assert!((slope - expected).abs() < 0.01 * expected.abs(), "{slope}");
    assert!(spike < 0.05 * mean_normal, "{spike} of {mean_normal}");
}

#[test]
fn large_sliding_energy_balance_closes() {
    sliding_energy(SurfaceMethod::NodeToSegment);
}

#[test]
fn large_sliding_with_mortar_energy_balance_closes() {
    sliding_energy(SurfaceMethod::Mortar);
}

fn sliding_energy(method: SurfaceMethod) {
    // The trapezoidal rule: no numerical dissipation, so the balance
    // (kinetic + elastic = initial + work of loads + contact work +
    // impulses) closes to round-off while the block slides over segments.
    let (mut sim, upper) = sliding_block(KimKwak::trapezoidal(), 3.0, 0.2, method);
    let x_start = sim.body_centre_of_mass(upper).unwrap()[0];
    let mut worst: f64 = 0.0;
    sim.run_until(0.6, |s| {
        worst = worst.max(s.energy_residual().abs());
    })
    .unwrap();
    let travelled = sim.body_centre_of_mass(upper).unwrap()[0] - x_start;
    let scale = sim.initial_energy();
    eprintln!(
        "large sliding (trapezoidal, {}): travelled {travelled:.3} m, largest energy residual {worst:.3e} J = {:.3e} of the initial energy",
        method.name(),
        worst / scale
    );
    assert!(travelled > 1.0);
    assert!(worst < 1e-8 * scale, "{worst:e}");
}

/// A Gmsh mesh's physical curve as a contact surface: the arc of a half
/// disk (`Physical Curve("contact")` in `tests/data/gmsh/half_disk.geo`)
/// dropped on an elastic block through `Surface::node_set`. The chain is
/// ordered along the boundary from the node set alone, the disk touches
/// the block near its lowest point only, and the energy balance closes.
#[test]
fn a_gmsh_physical_curve_is_a_contact_surface() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/gmsh/half_disk.msh");
    // Radius 1 scaled to 0.1 m, its lowest point 1 mm above the block.
    let disk_mesh = Mesh::from_gmsh(path)
        .unwrap()
        .scaled(0.1)
        .unwrap()
        .translated([0.5, 0.101])
        .unwrap();
    let arc_nodes = disk_mesh.node_set("contact").unwrap().len();
    let block_mesh = Mesh::rectangle([0.0, -0.2], [1.0, 0.2], 20, 4).unwrap();
    let fixed = block_mesh.edge_nodes(Edge::Bottom).unwrap();
    let mut builder = DynamicContactProblem::builder();
    let block = builder.add_body(Body::new(block_mesh, soft()).with_fixed_nodes(fixed));
    let disk = builder.add_body(Body::new(disk_mesh, soft()));
    let mut sim = builder
        .surface_contact(
            Surface::node_set(disk, "contact"),
            Surface::edge(block, Edge::Top),
            0.3,
            SurfaceMethod::NodeToSegment,
        )
        .with_gravity([0.0, -G])
        .with_time_step(5e-4)
        .build()
        .unwrap();
    // One pair per node of the physical curve.
    assert_eq!(sim.contact().len(), arc_nodes);
    let mut touched = false;
    for _ in 0..100 {
        sim.step().unwrap();
        let forces = &sim.last_step().contact.normal_force;
        for (j, &force) in forces.iter().enumerate() {
            if force > 0.0 {
                touched = true;
                // Only nodes near the bottom of the arc carry force.
                let node = sim.contact().pairs()[j].node.node;
                let y = sim.body(disk).unwrap().mesh().nodes()[node][1];
                assert!(
                    y < 0.101 + 0.02,
                    "pair {j} (node {node} at y = {y}) carries {force} N"
                );
            }
        }
        let residual = sim.energies().relative_residual();
        assert!(residual < 1e-9, "energy residual {residual:e}");
    }
    assert!(touched, "the disk never touched the block");
}

/// While the block slides every row changes at every step; the LCPs are
/// then continuations, solved by refinement with the factor kept from an
/// earlier step (and the impulse system likewise): the forces are those of
/// a cold solve of the same LCP, with at most one factorization per step
/// on average instead of two or more.
#[test]
fn sliding_steps_refine_kept_factors_and_match_cold_solves() {
    use contact2d::lcp::{LcpSolver, Lemke};
    // As in the large sliding test: damping for the landing's transient,
    // then steady sliding (from t = 0.2 s).
    let integrator = KimKwak::numerically_damped(0.9).unwrap();
    let (mut sim, _) = sliding_block(integrator, 3.0, 0.2, SurfaceMethod::NodeToSegment);
    for _ in 0..200 {
        sim.step().unwrap();
    }
    let (mut steps, mut factorizations, mut rebuilt) = (0, 0, 0);
    for _ in 0..60 {
        sim.step().unwrap();
        let step = sim.last_step();
        steps += 1;
        factorizations += step.factorizations;
        rebuilt += usize::from(step.operators_rebuilt);
        let lcp = sim.last_lcp().expect("in contact");
        let cold = Lemke::new().solve(lcp, None).unwrap();
        let cold_normal: f64 = (0..lcp.dim() / 3).map(|k| cold.z()[3 * k]).sum();
        let normal: f64 = step.contact.normal_force.iter().sum();
        assert!(normal > 0.0);
        assert!(
            (normal - cold_normal).abs() <= 1e-9 * normal,
            "total normal force {normal} vs {cold_normal} from a cold solve"
        );
        let largest = step
            .contact
            .normal_force
            .iter()
            .fold(0.0f64, |m, v| m.max(*v));
        let cold_largest = (0..lcp.dim() / 3).fold(0.0f64, |m, k| m.max(cold.z()[3 * k]));
        assert!((largest - cold_largest).abs() <= 1e-9 * largest);
    }
    assert_eq!(rebuilt, steps, "every row changes while the block slides");
    // Without the refinement every step factors the first LCP's basis
    // and the impulse system (two or more); here the kept factors serve
    // while the rows move less than about a tenth of a segment per step.
    assert!(
        factorizations <= steps,
        "{factorizations} dense factorizations in {steps} sliding steps"
    );
}
