//! Static and quasi-static contact, and dynamics started from equilibrium
//! (issue 12): the incline, the block on a floor, the cantilever against a
//! stop, failures that name the body and the motion.

use contact2d::assembly::element_stress;
use contact2d::prelude::*;
use contact2d::problem::{DynamicContactProblemBuilder, QuasiStatic, RigidMode, StaticError};

const RHO: f64 = 2000.0;
const G: f64 = 9.81;
const THICKNESS: f64 = 0.01;

fn rubber(nu: f64) -> Isotropic {
    Isotropic {
        youngs_modulus: 1e7,
        poissons_ratio: nu,
        density: RHO,
    }
}

/// A block `w x h` on the floor `y = 0` with gravity tilted by `angle`:
/// the same mechanics as a block on an incline of that angle (the x axis
/// along the slope, downhill positive).
fn block_on_slope(
    angle_degrees: f64,
    mu: f64,
    size: [f64; 2],
    divisions: [usize; 2],
) -> DynamicContactProblemBuilder {
    block_on_slope_nu(angle_degrees, mu, size, divisions, 0.3)
}

fn block_on_slope_nu(
    angle_degrees: f64,
    mu: f64,
    size: [f64; 2],
    divisions: [usize; 2],
    nu: f64,
) -> DynamicContactProblemBuilder {
    let mesh = Mesh::rectangle([0.0, 0.0], size, divisions[0], divisions[1]).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let a = angle_degrees.to_radians();
    let body = Body::new(mesh, Material::plane_stress(rubber(nu), THICKNESS).unwrap());
    let mut builder = DynamicContactProblem::builder();
    let block = builder.add_body(body);
    builder
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), block, bottom, mu)
        .with_gravity([G * a.sin(), -G * a.cos()])
        .with_time_step(1e-3)
}

fn weight(size: [f64; 2]) -> f64 {
    RHO * size[0] * size[1] * THICKNESS * G
}

#[test]
fn incline_mu_08_sticks_and_forces_balance_gravity() {
    let size = [0.1, 0.05];
    let mut simulation = block_on_slope(30.0, 0.8, size, [8, 4]).build().unwrap();
    let solution = simulation.solve_static().unwrap();
    let w = weight(size);
    let a = 30f64.to_radians();
    let [fx, fy] = solution.contact_resultant(&simulation);
    assert!((fx + w * a.sin()).abs() < 1e-9 * w, "fx = {fx}");
    assert!((fy - w * a.cos()).abs() < 1e-9 * w, "fy = {fy}");
    // No rigid sliding: the downhill half of the contact sticks (slip
    // below 1e-9 of the block length); the uphill edge, where the normal
    // force is smallest, shows the micro-slip of an elastic block (partial
    // slip, of the size of the elastic deformation), with |Pt| = mu Pn.
    let c = &solution.contact;
    let n = c.status.len();
    let mut sticking = 0;
    for j in 0..n {
        match c.status[j] {
            PairStatus::Stick => {
                sticking += 1;
                assert!(
                    c.slip[j].abs() < 1e-9 * size[0],
                    "pair {j}: slip {}",
                    c.slip[j]
                );
                assert!(c.tangential_force[j].abs() <= 0.8 * c.normal_force[j]);
            }
            PairStatus::Slip => {
                assert!(j < n / 2, "pair {j} slips on the downhill half");
                assert!((c.tangential_force[j].abs() - 0.8 * c.normal_force[j]).abs() < 1e-9 * w);
                // Against the slip (downhill, +x, friction pointing uphill).
                assert!(c.slip[j] > 0.0 && c.tangential_force[j] < 0.0);
            }
            PairStatus::Open => assert!(j == 0, "only the uphill corner may lift: pair {j}"),
        }
    }
    assert!(sticking > n / 2, "{:?}", c.status);
    let deformation = simulation
        .displacement()
        .iter()
        .fold(0.0f64, |m, u| m.max(u.abs()));
    let slip = c.slip.iter().fold(0.0f64, |m, s| m.max(s.abs()));
    assert!(
        slip < deformation,
        "slip {slip:e}, deformation {deformation:e}"
    );
    assert!(solution.elastic_energy > 0.0);
}

#[test]
fn incline_mu_02_is_not_in_equilibrium_and_the_state_is_unchanged() {
    let size = [0.1, 0.05];
    let mut simulation = block_on_slope(30.0, 0.2, size, [8, 4]).build().unwrap();
    let before = simulation.displacement().to_vec();
    let report = simulation.last_step().clone();
    let error = simulation.solve_static().unwrap_err();
    let Error::Static(error) = error else {
        panic!("{error}")
    };
    let StaticError::NotInEquilibrium {
        body,
        motion,
        unbalanced_force,
        ..
    } = &*error
    else {
        panic!("{error}")
    };
    assert_eq!(*body, 0);
    assert_eq!(motion.dominant(), RigidMode::TranslationX);
    // The unbalanced force is the distance from the weight to the friction
    // cone: w sin(30 deg - atan mu), perpendicular to the cone's edge, so
    // the motion is downhill tilted by atan mu; no moment.
    let w = weight(size);
    let phi = 0.2f64.atan();
    let expected = w * (30f64.to_radians() - phi).sin();
    let magnitude = unbalanced_force[0].hypot(unbalanced_force[1]);
    assert!(
        (magnitude - expected).abs() < 1e-9 * w,
        "{unbalanced_force:?} vs {expected}"
    );
    assert!(
        (motion.translation[0] - phi.cos()).abs() < 1e-9,
        "{motion:?}"
    );
    assert!(
        (motion.translation[1] - phi.sin()).abs() < 1e-9,
        "{motion:?}"
    );
    assert!(error.lcp().is_some());
    assert!(error.to_string().contains("body 0"), "{error}");
    assert_eq!(simulation.displacement(), &before[..]);
    assert_eq!(
        simulation.last_step().contact.normal_force,
        report.contact.normal_force
    );
}

#[test]
fn incline_from_equilibrium_stays_at_rest_for_one_second() {
    let size = [0.1, 0.05];
    let mut simulation = block_on_slope(30.0, 0.8, size, [4, 2])
        .start_from_equilibrium()
        .build()
        .unwrap();
    let start = simulation.displacement().to_vec();
    let w = weight(size);
    let pn: f64 = simulation.last_step().contact.normal_force.iter().sum();
    assert!((pn - w * 30f64.to_radians().cos()).abs() < 1e-9 * w);
    let mut worst: f64 = 0.0;
    simulation
        .run_until(1.0, |s| {
            let e = s.energies();
            worst = worst.max(e.kinetic / e.elastic);
        })
        .unwrap();
    assert!(worst < 1e-12, "kinetic / elastic reached {worst:e}");
    let moved = simulation
        .displacement()
        .iter()
        .zip(&start)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(moved < 1e-9 * size[0], "moved {moved:e}");
}

/// `sigma_yy` at every element centre of a block on a floor.
fn stresses(simulation: &Simulation) -> Vec<([f64; 2], [f64; 3])> {
    let body = simulation.body(0).unwrap();
    let u = simulation.body_displacement(0).unwrap();
    let mesh = body.mesh();
    mesh.elements()
        .iter()
        .map(|e| {
            let coords: [[f64; 2]; 4] = std::array::from_fn(|a| mesh.nodes()[e[a]]);
            let mut ue = [0.0; 8];
            for (a, &n) in e.nodes().iter().enumerate() {
                ue[2 * a] = u[2 * n];
                ue[2 * a + 1] = u[2 * n + 1];
            }
            let centre = [
                coords.iter().map(|c| c[0]).sum::<f64>() / 4.0,
                coords.iter().map(|c| c[1]).sum::<f64>() / 4.0,
            ];
            (
                centre,
                element_stress(&coords, body.material(), &ue).unwrap(),
            )
        })
        .collect()
}

#[test]
fn block_on_floor_frictionless_matches_the_uniaxial_field() {
    // sigma_yy = -rho g (H - y), sigma_xx = sigma_xy = 0 is the exact
    // solution on a rigid frictionless floor only for nu = 0: with nu > 0
    // it has u_y = nu rho g x^2 / (2E) + ..., a curved bottom face that a
    // flat floor does not allow. For nu = 0 the displacement is quadratic
    // in y alone and the bilinear elements give the exact stress at their
    // centres (the one-dimensional superconvergence of linear elements).
    let size = [0.1, 0.05];
    let h = size[1];
    let w = weight(size);
    let mut simulation = block_on_slope_nu(0.0, 0.0, size, [10, 8], 0.0)
        .build()
        .unwrap();
    let solution = simulation.solve_static().unwrap();
    let [fx, fy] = solution.contact_resultant(&simulation);
    assert!((fy - w).abs() < 1e-12 * w, "{fy} vs {w}");
    assert!(fx.abs() < 1e-12 * w, "fx = {fx}");
    let peak = RHO * G * h;
    let mut error: f64 = 0.0;
    for (centre, s) in stresses(&simulation) {
        let exact = -RHO * G * (h - centre[1]);
        error = error
            .max((s[1] - exact).abs())
            .max(s[0].abs())
            .max(s[2].abs());
    }
    assert!(error < 1e-9 * peak, "error {error:e} of {peak:e}");
}

#[test]
fn block_on_floor_frictionless_and_sticking_differ_near_the_floor() {
    let size = [0.1, 0.05];
    let h = size[1];
    let w = weight(size);
    let mut results = Vec::new();
    for mu in [0.0, 0.8] {
        let mut simulation = block_on_slope(0.0, mu, size, [10, 8]).build().unwrap();
        let solution = simulation.solve_static().unwrap();
        let [fx, fy] = solution.contact_resultant(&simulation);
        assert!((fy - w).abs() < 1e-12 * w, "mu {mu}: {fy} vs {w}");
        assert!(fx.abs() < 1e-12 * w, "mu {mu}: fx = {fx}");
        results.push(stresses(&simulation));
    }
    // Sticking holds the bottom face against its Poisson expansion: a
    // sigma_xx appears near the floor (and the frictionless block's own
    // is small); far from the floor the two fields agree (Saint-Venant).
    let peak = RHO * G * h;
    let near = |c: &[f64; 2]| c[1] < 0.2 * h;
    let max_sxx = |r: &Vec<([f64; 2], [f64; 3])>, pick: &dyn Fn(&[f64; 2]) -> bool| {
        r.iter()
            .filter(|(c, _)| pick(c))
            .map(|(_, s)| s[0].abs())
            .fold(0.0f64, f64::max)
    };
    let sticking = max_sxx(&results[1], &near);
    let frictionless = max_sxx(&results[0], &near);
    assert!(
        sticking > 2.0 * frictionless,
        "{sticking:e} vs {frictionless:e}"
    );
    for ((c, a), (_, b)) in results[0].iter().zip(&results[1]) {
        if c[1] > 0.7 * h && c[0] > 0.2 * size[0] && c[0] < 0.8 * size[0] {
            assert!(
                (a[1] - b[1]).abs() < 0.05 * peak,
                "at {c:?}: {a:?} vs {b:?}"
            );
        }
    }
}

#[test]
fn an_unsupported_body_names_the_body_and_the_motion() {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 2, 2).unwrap();
    let floating = Body::new(
        mesh.clone(),
        Material::plane_stress(rubber(0.3), 0.01).unwrap(),
    );
    let held = Body::new(
        mesh.translated([0.0, 0.1]).unwrap(),
        Material::plane_stress(rubber(0.3), 0.01).unwrap(),
    )
    .with_fixed_nodes(0..3);
    let mut builder = DynamicContactProblem::builder();
    builder.add_body(held);
    builder.add_body(floating);
    let mut simulation = builder
        .with_gravity([0.0, -G])
        .with_time_step(1e-3)
        .build()
        .unwrap();
    let error = simulation.solve_static().unwrap_err();
    let Error::Static(error) = error else {
        panic!("{error}")
    };
    assert!(
        matches!(*error, StaticError::Unsupported { body: 1, .. }),
        "{error}"
    );
    assert!(error.motion().is_some());
    assert!(error.to_string().contains("body 1"), "{error}");
}

#[test]
fn quasi_static_push_sticks_then_slides() {
    // A block on a floor with mu = 0.5 pushed sideways by a load growing
    // with the pseudo-time: it sticks while the push is below mu times
    // the weight, and the driver reports the body sliding beyond.
    let size = [0.1, 0.05];
    let w = weight(size);
    let mesh = Mesh::rectangle([0.0, 0.0], size, 8, 4).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    // Traction on the left edge: resultant 2 w at t = 1.
    let push = 2.0 * w / (size[1] * THICKNESS);
    let body = Body::new(
        mesh,
        Material::plane_stress(rubber(0.3), THICKNESS).unwrap(),
    )
    .with_load(Load::traction(Edge::Left, [push, 0.0]).ramped(0.0, 1.0));
    let mut builder = DynamicContactProblem::builder();
    let block = builder.add_body(body);
    let simulation = builder
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), block, bottom, 0.5)
        .with_gravity([0.0, -G])
        .with_time_step(1e-3)
        .build()
        .unwrap();
    let mut steps = QuasiStatic::new(simulation).unwrap();
    let mut seen = 0;
    steps
        .run(&[0.0, 0.05, 0.1, 0.15, 0.2], |s| {
            let [fx, fy] = s.solution().contact_resultant(s.simulation());
            let t = s.time();
            assert!((fx + 2.0 * w * t).abs() < 1e-9 * w, "t {t}: fx {fx}");
            assert!((fy - w).abs() < 1e-9 * w);
            seen += 1;
        })
        .unwrap();
    assert_eq!(seen, 5);
    let work = steps.solution().load_work;
    assert!(work.is_finite());
    let before = steps.simulation().displacement().to_vec();
    // 2 w t = 0.6 w > mu w: no equilibrium.
    let error = steps.step_to(0.3).unwrap_err();
    assert!(
        matches!(&error, Error::Static(e) if matches!(**e, StaticError::NotInEquilibrium { body: 0, .. })),
        "{error}"
    );
    assert_eq!(steps.time(), 0.2);
    assert_eq!(steps.simulation().displacement(), &before[..]);
    assert!(steps.step_to(0.1).is_err(), "time cannot go back");
}

/// A cantilever `L x D` (plane stress, nu = 0) clamped at `x = 0` under
/// its weight, its bottom tip node over a rigid stop `gap` below it; the
/// static solution's tip deflection (no stop) or the stop's force.
fn cantilever(gap: Option<f64>, tip_force: f64) -> (f64, f64) {
    const L: f64 = 1.0;
    const D: f64 = 0.1;
    let mesh = Mesh::rectangle([0.0, -D / 2.0], [L, D], 40, 4).unwrap();
    let left = mesh.edge_nodes(Edge::Left).unwrap();
    let tip = mesh.closest_node([L, -D / 2.0]);
    let steel = Isotropic {
        youngs_modulus: 2e11,
        poissons_ratio: 0.0,
        density: 7800.0,
    };
    let body = Body::new(mesh, Material::plane_stress(steel, THICKNESS).unwrap())
        .with_fixed_nodes(left)
        .with_load(Load::nodal_force(vec![tip], [0.0, -tip_force]));
    let mut builder = DynamicContactProblem::builder();
    let beam = builder.add_body(body);
    if let Some(gap) = gap {
        let stop = Obstacle::floor(-D / 2.0 - gap).unwrap();
        builder = builder.rigid_obstacle(stop, beam, vec![tip], 0.0);
    }
    let mut simulation = builder
        .with_gravity([0.0, -G])
        .with_time_step(1e-4)
        .build()
        .unwrap();
    let solution = simulation.solve_static().unwrap();
    let deflection = -solution.body_displacement(0).unwrap()[2 * tip + 1];
    let force = solution
        .contact
        .normal_force
        .first()
        .copied()
        .unwrap_or(0.0);
    (deflection, force)
}

#[test]
fn cantilever_against_a_stop_matches_beam_theory() {
    const L: f64 = 1.0;
    const D: f64 = 0.1;
    let e = 2e11;
    let ei = e * THICKNESS * D.powi(3) / 12.0;
    let q = 7800.0 * G * D * THICKNESS;
    // Beam theory: free tip deflection q L^4 / (8 EI), tip compliance
    // L^3 / (3 EI); the stop at half the free deflection takes
    // R = (v_free - gap) 3 EI / L^3.
    let v_beam = q * L.powi(4) / (8.0 * ei);
    let (v_mesh, _) = cantilever(None, 0.0);
    let bending_error = (v_mesh - v_beam).abs() / v_beam;
    let gap = 0.5 * v_beam;
    let (v_stop, force) = cantilever(Some(gap), 0.0);
    assert!(
        (v_stop - gap).abs() < 1e-9 * gap,
        "the tip rests on the stop"
    );
    let r_beam = (v_beam - gap) * 3.0 * ei / L.powi(3);
    // The same mesh's own compliance: a unit tip load without the stop.
    let (v_unit, _) = cantilever(None, 1.0);
    let compliance = v_unit - v_mesh;
    let r_mesh = (v_mesh - gap) / compliance;
    assert!(
        (force - r_mesh).abs() < 1e-9 * r_mesh,
        "the LCP's force {force:e} vs the mesh's superposition {r_mesh:e}"
    );
    // Against beam theory: the force is a difference of two deflections
    // over a compliance, each with the mesh's bending error (Q4 locking
    // and shear, measured above): three times it bounds the force's.
    let error = (force - r_beam).abs() / r_beam;
    assert!(
        error < 3.0 * bending_error,
        "force {force:e}, beam theory {r_beam:e}: error {error:.3e}, mesh bending error {bending_error:.3e}"
    );
    assert!(
        bending_error < 0.05,
        "mesh bending error {bending_error:.3e}"
    );
}

/// Where the fully bonded solution is admissible (no tension, inside every
/// friction cone), the frictional solution is the bonded one: every pair
/// sticks. A low, wide block (0.4 x 0.01 m, 40 x 2 elements, nu = 0.3) on
/// the 30 degree incline with mu = 0.8: its bonded solution (the same
/// model with the bottom nodes fixed) has the normal force positive at
/// every bottom node and |Pt| / (mu Pn) at most 0.95 (the uphill corner;
/// 0.78 elsewhere), while the tall test block's bonded solution pulls on
/// its uphill corner (Pn = -1.1e-2 N) and so must lift and micro-slip
/// there (`docs/validation.md`).
#[test]
fn incline_mu_08_where_the_bonded_solution_is_admissible_every_pair_sticks() {
    let size = [0.4, 0.01];
    let mut simulation = block_on_slope_nu(30.0, 0.8, size, [40, 2], 0.3)
        .build()
        .unwrap();
    let solution = simulation.solve_static().unwrap();
    let w = weight(size);
    let a = 30f64.to_radians();
    let [fx, fy] = solution.contact_resultant(&simulation);
    assert!((fx + w * a.sin()).abs() < 1e-9 * w, "fx = {fx}");
    assert!((fy - w * a.cos()).abs() < 1e-9 * w, "fy = {fy}");
    let c = &solution.contact;
    for j in 0..c.status.len() {
        assert!(
            c.slip[j].abs() < 1e-9 * size[0],
            "pair {j}: slip {:e}",
            c.slip[j]
        );
        assert!(c.normal_force[j] > 0.0, "pair {j} open");
        assert!(
            c.tangential_force[j].abs() < 0.8 * c.normal_force[j],
            "pair {j}"
        );
    }
}

/// A frictionless floor and gravity tilted by 10 degrees: the downhill
/// part of the weight is a load that no pair can act on, the physics of
/// `NotInEquilibrium` (decided before any LCP is formed, so none is
/// attached), never the numerical `NumericalImbalance`.
#[test]
fn a_load_along_a_frictionless_floor_drives_a_rigid_motion() {
    let size = [0.1, 0.05];
    let mut simulation = block_on_slope(10.0, 0.0, size, [8, 4]).build().unwrap();
    let before = simulation.displacement().to_vec();
    let Error::Static(error) = simulation.solve_static().unwrap_err() else {
        panic!()
    };
    let StaticError::NotInEquilibrium {
        body,
        motion,
        unbalanced_force,
        unbalanced_moment,
        ..
    } = &*error
    else {
        panic!("{error}")
    };
    assert_eq!(*body, 0);
    assert_eq!(motion.dominant(), RigidMode::TranslationX);
    // No contact force has a part along the floor: the whole downhill
    // weight w sin(10 deg) is unbalanced.
    let w = weight(size);
    let expected = w * 10f64.to_radians().sin();
    assert!(
        (unbalanced_force[0] - expected).abs() < 1e-9 * w,
        "{unbalanced_force:?} vs {expected}"
    );
    assert!(unbalanced_force[1].abs() < 1e-9 * w, "{unbalanced_force:?}");
    assert!(
        unbalanced_moment.abs() < 1e-9 * w * size[0],
        "{unbalanced_moment}"
    );
    assert!(error.lcp().is_none());
    assert!(error.to_string().contains("would move"), "{error}");
    assert_eq!(simulation.displacement(), &before[..]);
}

/// A block pressed on a frictionless floor: its horizontal sliding is
/// indeterminate (no pair can act on it, the loads do not drive it): zero
/// amplitude, reported with the body; an obstacle's static solve is one
/// solve (no contact geometry to converge).
#[test]
fn a_free_sliding_on_a_frictionless_floor_is_reported() {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 4, 2).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let steel = Isotropic {
        youngs_modulus: 2e11,
        poissons_ratio: 0.3,
        density: 7800.0,
    };
    let body = Body::new(mesh, Material::plane_stress(steel, 0.01).unwrap())
        .with_load(Load::pressure(Edge::Top, 1e6));
    let mut builder = DynamicContactProblem::builder();
    let block = builder.add_body(body);
    let mut simulation = builder
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), block, bottom, 0.0)
        .with_time_step(1e-5)
        .build()
        .unwrap();
    let solution = simulation.solve_static().unwrap();
    assert_eq!(solution.geometry_iterations, 1);
    assert_eq!(solution.indeterminate_modes.len(), 1, "{solution:?}");
    let mode = solution.indeterminate_modes[0];
    assert_eq!(mode.body, block.index());
    assert!(
        (mode.motion.translation[0].abs() - 1.0).abs() < 1e-9,
        "{mode:?}"
    );
    // Zero amplitude: the block slides no more than its elastic
    // displacement (measured from its pinned node).
    let u = solution.body_displacement(block).unwrap();
    let mean_x = u.iter().step_by(2).sum::<f64>() / (u.len() / 2) as f64;
    let largest = u
        .iter()
        .skip(1)
        .step_by(2)
        .fold(0.0f64, |m, y| m.max(y.abs()));
    assert!(mean_x.abs() <= largest, "{mean_x:e} against {largest:e}");
}
