//! Hertz as a user writes it: a Gmsh half cylinder (radius 20 mm, quads
//! refined towards the contact, `tests/data/gmsh/hertz_arc.py`) pressed
//! by a uniform traction on its top onto a Gmsh elastic block fixed at its
//! bottom, the WHOLE arc the slave surface (most of its nodes far from the
//! block, with no master point), the cylinder held by nothing but the
//! contact. Node-to-segment and mortar, frictionless and with friction:
//! the static solve succeeds, `a` and `p0` come within 3 % of Hertz, the
//! displacement is the elastic one (a frictionless cylinder's rotation
//! about its centre is indeterminate: zero amplitude, reported), the pairs
//! stay in contact after the solve, and dynamics started from the
//! equilibrium stays in contact.

use contact2d::prelude::*;
use contact2d::problem::{
    DynamicContactProblemBuilder, IndeterminateMode, StaticError, StaticSolution,
    GEOMETRY_ITERATION_LIMIT,
};

/// Cylinder radius (m).
const R: f64 = 0.02;
/// Steel, both bodies.
const E: f64 = 2.0e11;
const NU: f64 = 0.3;
/// Hertz's half-width the load is chosen for (m).
const A: f64 = 1.0e-3;

fn e_star() -> f64 {
    0.5 * E / (1.0 - NU * NU)
}

/// The load per unit length that gives `a = A`.
fn load() -> f64 {
    A * A * std::f64::consts::PI * e_star() / (4.0 * R)
}

fn p0() -> f64 {
    2.0 * load() / (std::f64::consts::PI * A)
}

fn steel() -> Material {
    Material::plane_strain(
        Isotropic {
            youngs_modulus: E,
            poissons_ratio: NU,
            density: 7800.0,
        },
        1.0,
    )
    .unwrap()
}

fn mesh(name: &str) -> Mesh {
    let path = format!("{}/tests/data/gmsh/{name}", env!("CARGO_MANIFEST_DIR"));
    Mesh::from_gmsh(path).unwrap()
}

/// The model: cylinder (body 0) on the block (body 1), the arc the slave
/// surface, the top of the block the master; `load_factor` times the
/// Hertz load on the top, and a horizontal traction `push` (Pa) on it.
fn model(
    method: SurfaceMethod,
    friction: f64,
    push: f64,
    fine: bool,
) -> (DynamicContactProblemBuilder, BodyId) {
    let suffix = if fine { "_fine" } else { "" };
    let cylinder_mesh = mesh(&format!("hertz_cylinder{suffix}.msh"));
    let block_mesh = mesh(&format!("hertz_block{suffix}.msh"));
    let fixed = block_mesh.node_set("bottom").unwrap().to_vec();
    let pressure = load() / (2.0 * R);
    let cylinder =
        Body::new(cylinder_mesh, steel()).with_load(Load::traction("top", [push, -pressure]));
    let block = Body::new(block_mesh, steel()).with_fixed_nodes(fixed);
    let mut builder = DynamicContactProblem::builder();
    let cylinder = builder.add_body(cylinder);
    let block = builder.add_body(block);
    let builder = builder
        .surface_contact(
            Surface::node_set(cylinder, "arc"),
            Surface::node_set(block, "top"),
            friction,
            method,
        )
        .with_time_step(1e-7);
    (builder, cylinder)
}

/// What a static solve of the model gives.
#[derive(Debug)]
struct Measured {
    a: f64,
    p0: f64,
    error_a: f64,
    error_p0: f64,
    /// The largest displacement of the cylinder (m).
    largest_displacement: f64,
    loaded_pairs: usize,
    geometry_iterations: usize,
    indeterminate: Vec<IndeterminateMode>,
    vertical_resultant: f64,
}

/// `a` and `p0` from `p^2 = p0^2 (1 - x^2 / a^2)` fitted over the slave
/// nodes with `|x| < 0.8 A` (reference x); only `p0` is used.
fn fit(points: &[(f64, f64)]) -> (f64, f64) {
    let points: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, _)| x.abs() < 0.8 * A)
        .map(|(x, p)| (x * x, p * p))
        .collect();
    let m = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / m, sy / m);
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    ((intercept / -slope).sqrt(), intercept.sqrt())
}

/// The contact pressure at every slave node of the solved simulation:
/// `Pn_j / w_j` for mortar pairs, else the force over the tributary
/// length along x (half the distances to the neighbours in x).
fn pressures(simulation: &Simulation, normal_force: &[f64]) -> Vec<(f64, f64)> {
    let contact = simulation.contact();
    let mut nodes: Vec<(f64, usize)> = (0..contact.len())
        .map(|j| (contact.first_node_dofs(j).reference[0], j))
        .collect();
    nodes.sort_by(|a, b| a.0.total_cmp(&b.0));
    (0..nodes.len())
        .map(|k| {
            let (x, j) = nodes[k];
            let p = match contact.mortar_weight(j) {
                Some(w) if w > 0.0 => normal_force[j] / w,
                Some(_) => 0.0,
                None => {
                    let left = if k > 0 { x - nodes[k - 1].0 } else { 0.0 };
                    let right = nodes.get(k + 1).map_or(0.0, |n| n.0 - x);
                    normal_force[j] / (0.5 * (left + right))
                }
            };
            (x, p)
        })
        .collect()
}

fn measure(simulation: &Simulation, solution: &StaticSolution) -> Measured {
    let forces = &solution.contact.normal_force;
    let profile = pressures(simulation, forces);
    if std::env::var_os("C2D_PROFILE").is_some() {
        for (x, p) in profile.iter().filter(|(_, p)| *p > 0.0) {
            eprintln!("profile {x:.5e} {:.4}", p / p0());
        }
    }
    let (_, p0_fit) = fit(&profile);
    // The half-width from the second moment of the contact forces about
    // the axis (for Hertz's pressure `<x^2> = a^2 / 4`), robust to the
    // nodal noise of non-matching node-to-segment pairs, which the fit's
    // slope is not.
    let contact = simulation.contact();
    let (mut f0, mut f2) = (0.0, 0.0);
    for (j, &f) in forces.iter().enumerate() {
        let x = contact.first_node_dofs(j).reference[0];
        f0 += f;
        f2 += f * x * x;
    }
    let a = 2.0 * (f2 / f0).sqrt();
    let cylinder = solution.body_displacement(0).unwrap();
    let largest_displacement = cylinder
        .chunks(2)
        .map(|u| u[0].hypot(u[1]))
        .fold(0.0, f64::max);
    let [_, fy] = solution.contact_resultant(simulation);
    Measured {
        a,
        p0: p0_fit,
        error_a: (a - A).abs() / A,
        error_p0: (p0_fit - p0()).abs() / p0(),
        largest_displacement,
        loaded_pairs: forces.iter().filter(|&&f| f > 0.0).count(),
        geometry_iterations: solution.geometry_iterations,
        indeterminate: solution.indeterminate_modes.clone(),
        vertical_resultant: fy,
    }
}

/// The elastic approach scale `a^2 / R` (50 um here; the cylinder's
/// largest displacement, its top's approach, is of that order).
fn approach() -> f64 {
    A * A / R
}

fn check_static(method: SurfaceMethod, friction: f64) -> Measured {
    let (builder, _) = model(method, friction, 0.0, false);
    let mut simulation = builder.build().unwrap();
    let solution = simulation.solve_static().unwrap();
    let m = measure(&simulation, &solution);
    println!("{} mu = {friction}: {m:?}", method.name());
    // The node-to-segment pairs of an elastic block are the slave nodes'
    // (the block's top carries the opposite forces): the cylinder's
    // resultant is the load.
    // (To 1e-5: the equilibrium along an indeterminate direction, which
    // the weakly tilted normals would hold, is not imposed: 1.4e-6 for
    // the frictionless node-to-segment cylinder.)
    assert!(
        (m.vertical_resultant - load()).abs() < 1e-5 * load(),
        "{m:?}"
    );
    assert!(m.a > 0.0 && m.p0 > 0.0, "{m:?}");
    assert!(m.error_a < 0.03 && m.error_p0 < 0.03, "{m:?}");
    // A physical displacement: the order of the elastic approach, not a
    // rigid rotation of millimetres.
    assert!(
        m.largest_displacement > 0.1 * approach() && m.largest_displacement < 10.0 * approach(),
        "{m:?}"
    );
    // The pairs of the solution stay in contact on the solved geometry.
    let contact = simulation.contact();
    assert!(m.loaded_pairs >= 8, "{m:?}");
    for (j, &force) in solution.contact.normal_force.iter().enumerate() {
        if force > 0.0 {
            assert!(
                contact.is_active(j),
                "pair {j} carries {force} but is inactive"
            );
            if method == SurfaceMethod::Mortar {
                assert!(contact.mortar_weight(j).unwrap() > 0.0, "pair {j}");
            }
        }
    }
    m
}

/// Dynamics started from the equilibrium keep the contact: a few steps
/// later the cylinder still rests on the block with the load's force.
fn check_dynamics(method: SurfaceMethod, friction: f64) {
    let (builder, _) = model(method, friction, 0.0, false);
    let mut simulation = builder.start_from_equilibrium().build().unwrap();
    for _ in 0..5 {
        simulation.step().unwrap();
    }
    let forces = &simulation.last_step().contact.normal_force;
    let loaded = forces.iter().filter(|&&f| f > 0.0).count();
    let contact = simulation.contact();
    let fy: f64 = (0..contact.len())
        .map(|j| forces[j] * contact.normals()[j][1])
        .sum();
    println!(
        "{} mu = {friction}: dynamics: {loaded} loaded pairs, Fy {fy:e} of {:e}",
        method.name(),
        load()
    );
    assert!(loaded >= 8, "{loaded}");
    assert!((fy - load()).abs() < 0.05 * load(), "{fy:e}");
}

#[test]
fn node_to_segment_frictionless_whole_arc() {
    let m = check_static(SurfaceMethod::NodeToSegment, 0.0);
    // The block's flat top holds no sliding of a frictionless cylinder:
    // indeterminate, zero amplitude, reported.
    assert!(!m.indeterminate.is_empty(), "{m:?}");
    assert!(m.indeterminate.iter().all(|i| i.body == 0), "{m:?}");
    check_dynamics(SurfaceMethod::NodeToSegment, 0.0);
}

#[test]
fn node_to_segment_with_friction_whole_arc() {
    check_static(SurfaceMethod::NodeToSegment, 0.1);
    check_dynamics(SurfaceMethod::NodeToSegment, 0.1);
}

#[test]
fn mortar_frictionless_whole_arc() {
    let m = check_static(SurfaceMethod::Mortar, 0.0);
    // The mortar normals (the arc's, flattened by the contact) hold
    // neither the cylinder's sliding nor its rotation about its centre
    // well: the combination they hold least is indeterminate, reported.
    assert!(!m.indeterminate.is_empty(), "{m:?}");
    assert!(m.indeterminate.iter().all(|i| i.body == 0), "{m:?}");
    check_dynamics(SurfaceMethod::Mortar, 0.0);
}

#[test]
fn mortar_with_friction_whole_arc() {
    check_static(SurfaceMethod::Mortar, 0.1);
    check_dynamics(SurfaceMethod::Mortar, 0.1);
}

/// The geometry iterations of mortar: the rows of the solved state differ
/// from the reference's (the arc flattens, its normals tilt by about
/// x / R), and the solve converges in a few more solves. (That `a` comes
/// out closer to Hertz than from the one solve on the reference rows is
/// checked in `src/problem/statics/solver_tests.rs`, which can stop after
/// that solve.)
#[test]
fn mortar_geometry_converges_in_a_few_solves() {
    let (builder, _) = model(SurfaceMethod::Mortar, 0.0, 0.0, false);
    let mut simulation = builder.build().unwrap();
    let solution = simulation.solve_static().unwrap();
    let m = measure(&simulation, &solution);
    assert!(
        m.geometry_iterations >= 2 && m.geometry_iterations < GEOMETRY_ITERATION_LIMIT,
        "{m:?}"
    );
}

/// A horizontal load on the frictionless cylinder drives its free sliding
/// (node-to-segment: the block's flat top cannot hold it): refused as
/// `NotInEquilibrium`, naming the cylinder.
#[test]
fn a_load_that_drives_the_free_sliding_is_refused() {
    let (builder, cylinder) = model(SurfaceMethod::NodeToSegment, 0.0, 1e4, false);
    let mut simulation = builder.build().unwrap();
    let error = simulation.solve_static().unwrap_err();
    let Error::Static(error) = &error else {
        panic!("{error}")
    };
    assert!(
        matches!(**error, StaticError::NotInEquilibrium { body, .. } if body == cylinder.index()),
        "{error}"
    );
}
