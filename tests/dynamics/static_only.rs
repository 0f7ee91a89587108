//! Problems built without a time step, for static solves only: they solve
//! as the same problem with a time step does (bit for bit), refuse to
//! step, and refuse `start_from_equilibrium()`, naming both fixes. Also
//! the build's judgement of initial penetration against the round-off of
//! the coordinates (a generator's 1e-11 m on elements of 1e-4 m is
//! touching, a depth a model would feel is refused), and the LCP a failed
//! static solve keeps: the one the solver failed on (it replays the
//! failure), printed by `Debug` as its size alone.

use contact2d::lcp::LcpError;
use contact2d::prelude::*;
use contact2d::problem::{
    DynamicContactProblemBuilder, PenetratedCounterpart, ProblemError, QuasiStatic,
    SimulationError, StaticError,
};
use contact2d::Error;

fn steel() -> Material {
    let steel = Isotropic {
        youngs_modulus: 2e11,
        poissons_ratio: 0.3,
        density: 7800.0,
    };
    Material::plane_stress(steel, 0.01).unwrap()
}

/// A steel block on a sticking floor and a second block on it (surface
/// contact), under gravity and a sideways load on the upper block (a
/// quarter of what friction holds); no time step.
fn stacked_blocks() -> DynamicContactProblemBuilder {
    let lower = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 6, 3).unwrap();
    let bottom = lower.edge_nodes(Edge::Bottom).unwrap();
    let upper = Mesh::rectangle([0.02, 0.05], [0.05, 0.03], 5, 3).unwrap();
    let mut builder = DynamicContactProblem::builder();
    let lower = builder.add_body(Body::new(lower, steel()));
    let upper = builder
        .add_body(Body::new(upper, steel()).with_load(Load::traction(Edge::Left, [5e2, 0.0])));
    builder
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), lower, bottom, 0.5)
        .surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            0.5,
            SurfaceMethod::NodeToSegment,
        )
        .with_gravity([0.0, -9.81])
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn a_problem_without_a_time_step_solves_as_the_same_problem_with_one() {
    let mut static_only = stacked_blocks().build().unwrap();
    let mut dynamic = stacked_blocks().with_time_step(1e-5).build().unwrap();
    assert!(static_only.is_static_only() && !dynamic.is_static_only());
    assert_eq!(static_only.time_step(), 0.0);
    assert_eq!(static_only.time(), 0.0);
    // No dynamics matrix was factored.
    assert_eq!(static_only.integrator().effective_factor_nnz(), 0);
    assert!(dynamic.integrator().effective_factor_nnz() > 0);
    // The mass is assembled: the mass properties and energies work.
    for body in 0..2 {
        assert_eq!(
            static_only.body_mass(body).unwrap().to_bits(),
            dynamic.body_mass(body).unwrap().to_bits()
        );
        assert_eq!(static_only.body_momentum(body), Some([0.0, 0.0]));
    }
    let a = static_only.solve_static().unwrap();
    let b = dynamic.solve_static().unwrap();
    assert_eq!(bits(&a.displacement), bits(&b.displacement));
    assert_eq!(bits(&a.contact.normal_force), bits(&b.contact.normal_force));
    assert_eq!(
        bits(&a.contact.tangential_force),
        bits(&b.contact.tangential_force)
    );
    assert!(a.contact.normal_force.iter().any(|&p| p > 0.0));
    assert_eq!(a.elastic_energy.to_bits(), b.elastic_energy.to_bits());
    let (ea, eb) = (static_only.energies(), dynamic.energies());
    assert_eq!(ea.elastic.to_bits(), eb.elastic.to_bits());
    assert_eq!(ea.kinetic, 0.0);
    // The weight of both blocks is carried by the floor.
    let weight = 7800.0 * 0.01 * 9.81 * (0.1 * 0.05 + 0.05 * 0.03);
    let floor: f64 = a.contact.normal_force[..7].iter().sum();
    assert!((floor - weight).abs() < 1e-9 * weight, "{floor} {weight}");
}

#[test]
fn quasi_static_increments_run_without_a_time_step() {
    let simulation = stacked_blocks().build().unwrap();
    let mut steps = QuasiStatic::new(simulation).unwrap();
    steps.run(&[0.0, 0.5, 1.0], |_| ()).unwrap();
    assert_eq!(steps.time(), 1.0);
    let mut dynamic =
        QuasiStatic::new(stacked_blocks().with_time_step(1e-5).build().unwrap()).unwrap();
    dynamic.run(&[0.0, 0.5, 1.0], |_| ()).unwrap();
    assert_eq!(
        bits(&steps.solution().displacement),
        bits(&dynamic.solution().displacement)
    );
}

#[test]
fn stepping_a_static_only_problem_is_refused_and_changes_nothing() {
    let mut simulation = stacked_blocks().build().unwrap();
    simulation.solve_static().unwrap();
    let displacement = simulation.displacement().to_vec();
    let forces = simulation.last_step().contact.normal_force.clone();
    let energies = simulation.energies();
    let error = simulation.step().unwrap_err();
    assert!(
        matches!(
            error,
            Error::Simulation(SimulationError::StaticOnly { request: "step" })
        ),
        "{error:?}"
    );
    let message = error.to_string();
    assert!(message.contains("without a time step"), "{message}");
    assert!(message.contains("with_time_step(dt)"), "{message}");
    let error = simulation.run_until(1e-3, |_| ()).unwrap_err();
    assert!(
        matches!(
            error,
            Error::Simulation(SimulationError::StaticOnly {
                request: "run_until"
            })
        ),
        "{error:?}"
    );
    assert_eq!(simulation.step_count(), 0);
    assert_eq!(bits(simulation.displacement()), bits(&displacement));
    assert_eq!(
        bits(&simulation.last_step().contact.normal_force),
        bits(&forces)
    );
    assert_eq!(simulation.energies(), energies);
    // Still solvable after the refusals.
    simulation.solve_static().unwrap();
}

#[test]
fn start_from_equilibrium_without_a_time_step_is_refused_naming_both_fixes() {
    let error = stacked_blocks()
        .start_from_equilibrium()
        .build()
        .unwrap_err();
    assert!(
        matches!(error, Error::Problem(ProblemError::MissingTimeStep)),
        "{error:?}"
    );
    let message = error.to_string();
    for needed in [
        "start_from_equilibrium()",
        "with_time_step(dt)",
        "solve_static()",
    ] {
        assert!(message.contains(needed), "{needed}: {message}");
    }
    // With a time step it builds, at rest in equilibrium.
    let simulation = stacked_blocks()
        .with_time_step(1e-5)
        .start_from_equilibrium()
        .build()
        .unwrap();
    assert!(simulation
        .last_step()
        .contact
        .normal_force
        .iter()
        .any(|&p| p > 0.0));
}

/// A block of elements of 1e-4 m whose coordinates are of order 1e-2 m,
/// `depth` inside a floor (`surface: false`) or inside a lower block
/// (`surface: true`, node-to-segment), for static solves.
fn sunk_by(depth: f64, surface: bool) -> Result<Simulation, Error> {
    let upper = Mesh::rectangle([0.0102, -depth], [0.0004, 0.0004], 4, 4).unwrap();
    let mut builder = DynamicContactProblem::builder();
    if surface {
        let lower = Mesh::rectangle([0.01, -0.0004], [0.0008, 0.0004], 8, 4).unwrap();
        let fixed = lower.edge_nodes(Edge::Bottom).unwrap();
        let lower = builder.add_body(Body::new(lower, steel()).with_fixed_nodes(fixed));
        let upper = builder.add_body(Body::new(upper, steel()));
        builder = builder.surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            0.3,
            SurfaceMethod::NodeToSegment,
        );
    } else {
        let bottom = upper.edge_nodes(Edge::Bottom).unwrap();
        let upper = builder.add_body(Body::new(upper, steel()));
        builder = builder.rigid_obstacle(Obstacle::floor(0.0).unwrap(), upper, bottom, 0.3);
    }
    builder.with_gravity([0.0, -9.81]).build()
}

#[test]
fn round_off_of_the_coordinates_is_touching_and_a_physical_depth_is_penetration() {
    for surface in [false, true] {
        // 1e-11 m: 1e-7 of the elements, 1e-9 of the coordinates (a mesh
        // generator's round-off).
        let mut simulation = sunk_by(1e-11, surface).unwrap();
        assert!(
            simulation.contact().gap0().iter().any(|&g| g < 0.0),
            "the overlap is there"
        );
        simulation.solve_static().unwrap();
        // 1e-9 m, 1e-5 of the elements: penetration, whatever the
        // coordinates' magnitude; and well past it, of course.
        for depth in [1e-9, 1e-6] {
            let error = sunk_by(depth, surface).unwrap_err();
            let Error::Problem(ProblemError::InitialPenetration { pairs }) = &error else {
                panic!("{surface} {depth:e}: {error:?}");
            };
            let kind = if surface {
                PenetratedCounterpart::Surface
            } else {
                PenetratedCounterpart::Obstacle
            };
            assert_eq!(pairs.len(), 5, "{surface} {depth:e}: {pairs:?}");
            assert!(pairs
                .iter()
                .all(|p| p.counterpart == kind && (p.depth - depth).abs() < 1e-6 * depth));
        }
    }
}

/// A block on a sticking floor (5 pairs, an LCP of 15 unknowns that needs
/// several pivots), solved by `solver`, no time step.
fn block_on_floor(solver: Lemke) -> Simulation {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.05], 4, 2).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let mut builder = DynamicContactProblem::builder();
    let block = builder
        .add_body(Body::new(mesh, steel()).with_load(Load::traction(Edge::Left, [1e3, 0.0])));
    builder
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), block, bottom, 0.5)
        .with_gravity([0.0, -9.81])
        .with_solver(solver)
        .build()
        .unwrap()
}

#[test]
fn a_failed_static_solve_keeps_the_lcp_it_failed_on_and_prints_its_size_only() {
    let failing = || Lemke::default().with_pivot_limit(Some(1));
    let mut simulation = block_on_floor(failing());
    let before = simulation.displacement().to_vec();
    let Err(Error::Static(error)) = simulation.solve_static() else {
        panic!("a pivot limit of 1 fails");
    };
    assert_eq!(bits(simulation.displacement()), bits(&before));
    let StaticError::Lcp {
        error: LcpError::PivotLimit { .. },
        ..
    } = *error
    else {
        panic!("{error:?}");
    };
    let lcp = error.lcp().expect("the LCP the solver failed on is kept");
    assert_eq!(lcp.dim(), 15);
    let matrix = lcp.matrix();
    assert!(
        (0..15).any(|i| (0..15).any(|j| matrix[(i, j)] != 0.0)),
        "the kept LCP is the assembled one"
    );
    // Replayed by the same solver it fails the same way; the default
    // solver solves it as the static solve does, with as many pivots.
    let replay = failing().solve(lcp, None).unwrap_err();
    assert!(matches!(replay, LcpError::PivotLimit { .. }), "{replay:?}");
    let solved = Lemke::default().solve(lcp, None).unwrap();
    let mut good = block_on_floor(Lemke::default());
    let solution = good.solve_static().unwrap();
    assert_eq!(solution.lcp_dimension, 15);
    assert_eq!(solved.pivots(), solution.lcp_pivots);
    // Debug prints the LCP's size, not its 225 entries.
    let debug = format!("{error:?}");
    assert!(debug.contains("dimension: 15"), "{debug}");
    assert!(debug.len() < 400, "{} characters: {debug}", debug.len());
    let debug = format!("{:?}", Error::Static(error));
    assert!(debug.len() < 400, "{} characters: {debug}", debug.len());
}

/// The static model of `docs/quickstart.md` ("A static model: no time
/// step"): the floor carries the weight and the pressure's resultant.
#[test]
fn the_quickstart_static_model_solves_without_a_time_step() {
    let mesh = Mesh::from_gmsh("examples/data/half_disk.msh")
        .unwrap()
        .scaled(0.05)
        .unwrap()
        .translated([0.0, 0.05])
        .unwrap();
    let arc = mesh.node_set("contact").unwrap().to_vec();
    let rubber = Isotropic {
        youngs_modulus: 1e6,
        poissons_ratio: 0.3,
        density: 1000.0,
    };
    let body = Body::new(mesh, Material::plane_strain(rubber, 0.01).unwrap())
        .with_gravity([0.0, -9.81])
        .with_load(Load::pressure("top", 1000.0));
    let mut simulation = DynamicContactProblem::builder()
        .body(body)
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, arc, 0.3)
        .build()
        .unwrap();
    let solution = simulation.solve_static().unwrap();
    let force: f64 = solution.contact.normal_force.iter().sum();
    // The flat top is 0.1 m long, 1 cm thick: 1 N of pressure.
    let expected = simulation.body_mass(0).unwrap() * 9.81 + 1000.0 * 0.1 * 0.01;
    assert!(
        (force - expected).abs() < 1e-9 * expected,
        "{force} {expected}"
    );
    assert!(solution.elastic_energy > 0.0);
}
