//! Static solves from an equilibrium (issue 12, the second solve): a block
//! held only by contact, solved twice, or load-stepped at constant load,
//! stays where it is, with the same forces, in few pivots; first solves
//! take O(pairs) pivots (the free rigid-mode amplitudes are eliminated
//! from the LCP, not split as `a+ - a-`).

use contact2d::prelude::*;
use contact2d::problem::{QuasiStatic, StaticError, StaticSolution};

/// A steel block 0.2 x 0.1 m (plane strain) on a floor under gravity, no
/// support.
fn block(nx: usize, mu: f64) -> Simulation {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.1], nx, nx / 2).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let steel = Isotropic {
        youngs_modulus: 2e11,
        poissons_ratio: 0.3,
        density: 7800.0,
    };
    let body = Body::new(mesh, Material::plane_strain(steel, 1.0).unwrap());
    let mut builder = DynamicContactProblem::builder();
    let id = builder.add_body(body);
    builder
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), id, bottom, mu)
        .with_gravity([0.0, -9.81])
        .with_time_step(1e-5)
        .build()
        .unwrap()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// `second` is `first` to round-off: displacement to 1e-12 of its size,
/// forces to 1e-11 of the largest.
fn assert_unchanged(first: &StaticSolution, second: &StaticSolution) {
    let du = max_diff(&first.displacement, &second.displacement);
    let u = max_abs(&first.displacement);
    assert!(
        du <= 1e-12 * u,
        "displacement changed by {du:e} (|u| {u:e})"
    );
    let p = max_abs(&first.contact.normal_force);
    for (a, b) in [
        (&first.contact.normal_force, &second.contact.normal_force),
        (
            &first.contact.tangential_force,
            &second.contact.tangential_force,
        ),
    ] {
        let d = max_diff(a, b);
        assert!(d <= 1e-11 * p, "a force changed by {d:e} (max {p:e})");
    }
}

/// Was "unverified solution: residual 1e0" at the second solve (mu = 0)
/// and a pivot limit on repeated solves (mu = 0.5, larger meshes).
#[test]
fn solving_twice_from_an_equilibrium_changes_nothing() {
    for mu in [0.0, 0.5] {
        let mut simulation = block(30, mu);
        let first = simulation.solve_static().unwrap();
        let second = simulation.solve_static().unwrap();
        assert_unchanged(&first, &second);
        let pairs = simulation.contact().len();
        // Each pair pivots in once (twice with friction: Pn and Tp).
        let bound = if mu > 0.0 { 2 * pairs + 3 } else { pairs + 3 };
        assert!(
            second.lcp_pivots <= bound,
            "mu {mu}: {} pivots",
            second.lcp_pivots
        );
        assert!(
            first.lcp_pivots <= bound,
            "mu {mu}: {} pivots",
            first.lcp_pivots
        );
        let weight = 7800.0 * 0.2 * 0.1 * 9.81;
        let [_, fy] = second.contact_resultant(&simulation);
        assert!((fy - weight).abs() <= 1e-12 * weight, "{fy} {weight}");
    }
}

#[test]
fn quasi_static_increments_at_constant_load_stay_put() {
    let mut steps = QuasiStatic::new(block(30, 0.5)).unwrap();
    steps.step_to(0.0).unwrap();
    let first = steps.solution().clone();
    for k in 1..5 {
        steps.step_to(0.1 * k as f64).unwrap();
        assert_unchanged(&first, steps.solution());
        // Warm started from the previous basis: no pivot.
        assert_eq!(steps.solution().lcp_pivots, 0, "increment {k}");
        let slip = max_abs(&steps.solution().contact.slip);
        assert!(
            slip <= 1e-12 * max_abs(&first.displacement),
            "slip {slip:e}"
        );
    }
}

/// nx = 70 (about 5e3 DOFs, 71 pairs) took 303 pivots, and its repeated
/// solve hit the pivot limit (11,471 pivots).
#[test]
fn a_larger_block_solves_in_few_pivots() {
    let mut simulation = block(70, 0.5);
    let pairs = simulation.contact().len();
    let first = simulation.solve_static().unwrap();
    assert!(
        first.lcp_pivots <= 2 * pairs + 3,
        "{} pivots",
        first.lcp_pivots
    );
    let second = simulation.solve_static().unwrap();
    assert!(
        second.lcp_pivots <= 2 * pairs + 3,
        "{} pivots",
        second.lcp_pivots
    );
    let du = max_diff(&first.displacement, &second.displacement);
    assert!(du <= 1e-11 * max_abs(&first.displacement), "{du:e}");
}

/// Found by the statics fuzz: a slender column (0.02 x 0.149 m, 6 x 1
/// elements) that settles onto a plane tilted by -0.194 rad through its
/// lower corner moves rigidly by millimetres. A second solve computed
/// `F - K u0` on that rigid motion, whose round-off (eps |K| |u0|) swamped
/// the elastic forces: it returned `Ok` with the contact forces out of
/// balance with the weight by 4e-6 (1.2e-4 N sideways). The rigid part of
/// `u0`, which K annihilates, is now removed first.
#[test]
fn a_second_solve_after_a_rigid_settling_still_balances_the_weight() {
    let (width, height, tilt, mu) = (
        0.02,
        0.149_301_029_807_962_92,
        -0.194_230_317_148_535_48,
        0.950_537_205_447_122_8,
    );
    let mesh = Mesh::rectangle([0.0, 0.0], [width, height], 6, 1).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let material = Isotropic {
        youngs_modulus: 201_441_433_679.640_2,
        poissons_ratio: 0.0,
        density: 1000.0,
    };
    let body = Body::new(mesh, Material::plane_strain(material, 1.0).unwrap());
    let mut builder = DynamicContactProblem::builder();
    let id = builder.add_body(body);
    // Through the lower bottom corner (the right one for a negative tilt).
    let plane = Obstacle::half_plane([width, 0.0], [f64::sin(tilt), f64::cos(tilt)]).unwrap();
    let mut simulation = builder
        .rigid_obstacle(plane, id, bottom, mu)
        .with_gravity([0.0, -9.81])
        .with_time_step(1e-4)
        .build()
        .unwrap();
    let weight = 1000.0 * width * height * 9.81;
    for solve in ["first", "second", "third"] {
        let solution = simulation.solve_static().unwrap();
        let [fx, fy] = solution.contact_resultant(&simulation);
        let unbalanced = fx.hypot(fy - weight);
        assert!(
            unbalanced <= 1e-9 * weight,
            "{solve} solve: resultant ({fx:e}, {fy:e}) against the weight {weight:e}"
        );
    }
}

/// A block (plane strain, density 1000) held only by its bottom pairs on a
/// plane through its bottom right corner tilted by `tilt`, under gravity
/// at `gravity_angle` from the vertical: the statics fuzz's model.
struct TiltedBlock {
    size: [f64; 2],
    divisions: [usize; 2],
    youngs_modulus: f64,
    poissons_ratio: f64,
    mu: f64,
    tilt: f64,
    gravity_angle: f64,
}

fn block_on_tilted_plane(b: TiltedBlock) -> Simulation {
    let mesh = Mesh::rectangle([0.0, 0.0], b.size, b.divisions[0], b.divisions[1]).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let material = Isotropic {
        youngs_modulus: b.youngs_modulus,
        poissons_ratio: b.poissons_ratio,
        density: 1000.0,
    };
    let body = Body::new(mesh, Material::plane_strain(material, 1.0).unwrap());
    let mut builder = DynamicContactProblem::builder();
    let id = builder.add_body(body);
    let normal = [b.tilt.sin(), b.tilt.cos()];
    let plane = Obstacle::half_plane([b.size[0], 0.0], normal).unwrap();
    let g = [9.81 * b.gravity_angle.sin(), -9.81 * b.gravity_angle.cos()];
    builder
        .rigid_obstacle(plane, id, bottom, b.mu)
        .with_gravity(g)
        .with_time_step(1e-4)
        .build()
        .unwrap()
}

/// Found by the statics fuzz: a tall block held only by contact on a plane
/// tilted by -0.2 rad, gravity at -0.42 rad, comes to rest on its two
/// left-most pairs (one slipping on the cone). A second solve from there
/// ended on a ray after 243 pivots: its free modes were eliminated with
/// the two end pairs, one of them open at the solution. The pairs that
/// carried the weight are now taken first.
#[test]
fn a_second_solve_of_a_block_resting_on_its_corner_changes_nothing() {
    let mut simulation = block_on_tilted_plane(TiltedBlock {
        size: [0.06810676373158363, 0.15105759283595135],
        divisions: [6, 5],
        youngs_modulus: 15425519.053028123,
        poissons_ratio: 0.2554015617960094,
        mu: 0.7317579584585654,
        tilt: -0.19997114187233078,
        gravity_angle: -0.4225728974344906,
    });
    let first = simulation.solve_static().unwrap();
    let forces = &first.contact.normal_force;
    assert!(forces[0] > 80.0 && forces[1] > 0.5, "{forces:?}");
    assert!(
        forces[2..].iter().all(|p| p.abs() < 1e-9 * forces[0]),
        "{forces:?}"
    );
    let second = simulation.solve_static().unwrap();
    assert_unchanged(&first, &second);
}

/// Found by the statics fuzz (`statics_long`): a tall block (0.110 x
/// 0.246 m, 3 x 3 elements, E = 1.7e10, mu = 0.83) held only by its four
/// contact pairs settles onto a plane tilted by -0.127 rad (gravity at
/// -0.259 rad) and rests on three of them, two slipping. The first solve
/// exchanged the `Tp` of the fourth pair, open at the solution, whose `Sp`
/// and `Sm` Lemke's method returned at 2.2e8: the recovered solution left
/// the first pair 9.3e-12 m inside the plane (3e-10 of the rigid motion,
/// within the pairs' check), and the second solve closed that gap and
/// changed a force by 3.1e-2 N (the largest 112 N). The same increment is
/// now solved again with `S` among the loaded pairs: the gaps are 2e-18 m
/// (eps |u|), and the second solve changes the forces by 4e-8 N, the gaps'
/// round-off times the stiffness (`eps |u| E` is 1.1e-7 N).
#[test]
fn a_second_solve_of_a_tall_block_on_a_tilted_plane_changes_nothing() {
    let mut simulation = block_on_tilted_plane(TiltedBlock {
        size: [0.10999502123755882, 0.24636210533536596],
        divisions: [3, 3],
        youngs_modulus: 16891233395.024057,
        poissons_ratio: 0.44190441569496436,
        mu: 0.8332123737776188,
        tilt: -0.12717117181880166,
        gravity_angle: -0.25917133921144236,
    });
    let first = simulation.solve_static().unwrap();
    let c = &first.contact;
    // Resting on pairs 0 to 2, the outer two slipping on
    // the cone; the gaps of the loaded pairs closed to round-off of the
    // rigid motion.
    let u = max_abs(&first.displacement);
    let p = max_abs(&c.normal_force);
    assert!(c.normal_force[3].abs() <= 1e-12 * p, "{:?}", c.normal_force);
    for j in 0..3 {
        assert!(c.normal_force[j] > 20.0, "{:?}", c.normal_force);
        assert!(c.gap[j].abs() <= 1e-15 * u, "pair {j}: gap {:e}", c.gap[j]);
    }
    for j in [0, 2] {
        let (pt, pn) = (
            c.tangential_force[j].abs(),
            0.8332123737776188 * c.normal_force[j],
        );
        assert!((pt - pn).abs() <= 1e-12 * pn, "pair {j}: {pt} {pn}");
    }
    let second = simulation.solve_static().unwrap();
    for (a, b) in [
        (&c.normal_force, &second.contact.normal_force),
        (&c.tangential_force, &second.contact.tangential_force),
    ] {
        let d = max_diff(a, b);
        assert!(d <= 1e-9 * p, "a force changed by {d:e} (max {p:e})");
    }
    let du = max_diff(&first.displacement, &second.displacement);
    assert!(
        du <= 1e-12 * u,
        "displacement changed by {du:e} (|u| {u:e})"
    );
}

/// A rubber block on a sticking floor (mu = 0.8) pushed sideways by a
/// traction that grows with the pseudo-time: the friction limit is passed
/// after `t = 0.78`.
fn pushed_block() -> Simulation {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 8, 4).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let rubber = Isotropic {
        youngs_modulus: 1e7,
        poissons_ratio: 0.3,
        density: 2000.0,
    };
    // Weight 0.981 N, friction limit 0.785 N, push 2000 t Pa on 0.05 x
    // 0.01 m: 1 N at t = 1.
    let body = Body::new(mesh, Material::plane_stress(rubber, 0.01).unwrap())
        .with_load(Load::traction(Edge::Left, [2000.0, 0.0]).ramped(0.0, 1.0));
    let mut builder = DynamicContactProblem::builder();
    let block = builder.add_body(body);
    builder
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), block, bottom, 0.8)
        .gravity([0.0, -9.81])
        .time_step(1e-3)
        .build()
        .unwrap()
}

/// Every number of two static solutions, bit for bit.
fn assert_identical(a: &StaticSolution, b: &StaticSolution) {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    assert_eq!(bits(&a.displacement), bits(&b.displacement));
    for (x, y) in [
        (&a.contact.normal_force, &b.contact.normal_force),
        (&a.contact.tangential_force, &b.contact.tangential_force),
        (&a.contact.gap, &b.contact.gap),
        (&a.contact.slip, &b.contact.slip),
    ] {
        assert_eq!(bits(x), bits(y));
    }
    assert_eq!(a.contact.status, b.contact.status);
    assert_eq!(
        [
            a.elastic_energy,
            a.load_work,
            a.friction_work,
            a.lcp_residual
        ]
        .map(f64::to_bits),
        [
            b.elastic_energy,
            b.load_work,
            b.friction_work,
            b.lcp_residual
        ]
        .map(f64::to_bits)
    );
    assert_eq!(
        (a.lcp_dimension, a.lcp_pivots),
        (b.lcp_dimension, b.lcp_pivots)
    );
}

/// A failed increment leaves the quasi-static driver usable and as it was:
/// the next increment is bit for bit the one a driver that never failed
/// computes, after a good increment and on a fresh driver. (The solver's
/// buffers were once taken out and put back around a solve, where one
/// missed return path would have lost them; here the failures end on a
/// ray, which writes no LCP solution. A failure after the LCP's solution
/// was written, which must restore the warm start, is the unit test
/// `a_solve_that_fails_after_its_lcp_leaves_the_solver_as_it_was`.)
#[test]
fn a_failed_increment_leaves_the_solver_as_it_was() {
    let expect_not_in_equilibrium = |result: Result<&StaticSolution, Error>| match result {
        Err(Error::Static(e)) if matches!(*e, StaticError::NotInEquilibrium { .. }) => {}
        other => panic!("{other:?}"),
    };
    // After a good increment.
    let mut never_failed = QuasiStatic::new(pushed_block()).unwrap();
    never_failed.step_to(0.0).unwrap();
    let expected = never_failed.step_to(0.5).unwrap().clone();
    let mut failed = QuasiStatic::new(pushed_block()).unwrap();
    failed.step_to(0.0).unwrap();
    expect_not_in_equilibrium(failed.step_to(1.0));
    expect_not_in_equilibrium(failed.step_to(0.9));
    let after_failure = failed.step_to(0.5).unwrap();
    assert_identical(after_failure, &expected);
    assert_eq!(
        failed.simulation().displacement(),
        never_failed.simulation().displacement()
    );
    // On a fresh driver: the first increment fails.
    let mut fresh = QuasiStatic::new(pushed_block()).unwrap();
    let expected = fresh.step_to(0.5).unwrap().clone();
    let mut failed = QuasiStatic::new(pushed_block()).unwrap();
    expect_not_in_equilibrium(failed.step_to(1.0));
    assert_identical(failed.step_to(0.5).unwrap(), &expected);
}
