//! A time step allocates nothing: a counting global allocator watches the
//! steps of the three paper examples after a short warm-up (the first
//! steps size the LCP solver's workspaces and the impulse system).

use contact2d::paper;
use contact2d::prelude::*;

use crate::allocations;

/// Allocations made by `steps` steps of `simulation` (in this thread,
/// where the steps run).
fn allocations_over(simulation: &mut Simulation, steps: usize) -> usize {
    let (count, result) = allocations(|| {
        for _ in 0..steps {
            simulation.step()?;
        }
        Ok::<(), Error>(())
    });
    result.unwrap();
    count
}

/// The example with the impact options of issue 13.
fn with(
    builder: contact2d::problem::DynamicContactProblemBuilder,
    impact: ImpactCorrection,
    mass: MassMatrix,
) -> Simulation {
    let settings = builder
        .integrator_settings()
        .with_impact_correction(impact)
        .with_mass_matrix(mass);
    builder.with_integrator(settings).build().unwrap()
}

#[test]
fn steps_do_not_allocate() {
    // First, the counter itself counts.
    let (count, probe) = allocations(|| std::hint::black_box(vec![1u8; 16]));
    drop(probe);
    assert_eq!(count, 1);
    let cases: Vec<(&str, Simulation, usize, usize)> = vec![
        (
            "oblique plate, mu = 0.4",
            paper::oblique_plate(0.4).unwrap().build().unwrap(),
            3,
            30,
        ),
        (
            "round plate",
            paper::round_plate().unwrap().build().unwrap(),
            60,
            200,
        ),
        (
            "rods",
            paper::rod_impact(KimKwak::trapezoidal())
                .unwrap()
                .build()
                .unwrap(),
            10,
            50,
        ),
        (
            "round plate, redistributed mass",
            with(
                paper::round_plate().unwrap(),
                ImpactCorrection::Paper,
                MassMatrix::Redistributed,
            ),
            60,
            200,
        ),
    ];
    for (name, mut simulation, warm_up, steps) in cases {
        for _ in 0..warm_up {
            simulation.step().unwrap();
        }
        let count = allocations_over(&mut simulation, steps);
        assert_eq!(count, 0, "{name}: {count} allocations in {steps} steps");
    }
}

/// Gravity, a ramped pressure and a prescribed motion with a contact: the
/// loads are `g(t) f` over precomputed vectors, the motion's coupling a
/// list kept from the build, so steps still allocate nothing.
#[test]
fn steps_with_body_loads_and_prescribed_motion_do_not_allocate() {
    let mesh = Mesh::rectangle([0.0, 2e-5], [0.02, 0.1], 2, 10).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0e4,
            poissons_ratio: 0.3,
            density: 1.0,
        },
        0.01,
    )
    .unwrap();
    let body = Body::new(mesh, material)
        .with_gravity([0.0, -9.81])
        .with_load(Load::pressure(Edge::Right, 1.0).ramped(0.0, 1e-3))
        .with_load(
            Load::traction("left", [0.0, 1.0])
                .with_time_function(TimeFunction::custom(|t| t.sin())),
        )
        .with_prescribed_motion(
            Motion::velocity("top", [0.0, -0.05])
                .only_y()
                .smooth_step(0.0, 1e-3),
        );
    let mut simulation = DynamicContactProblem::builder()
        .body(body)
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, bottom, 0.3)
        .with_time_step(2e-5)
        .build()
        .unwrap();
    for _ in 0..20 {
        simulation.step().unwrap();
    }
    let count = allocations_over(&mut simulation, 200);
    assert_eq!(count, 0, "{count} allocations in 200 steps");
    assert!(simulation
        .last_step()
        .contact
        .normal_force
        .iter()
        .any(|&f| f > 0.0));
}

/// Rayleigh damping: the damped coefficients, the increment's products and
/// the damping work use storage made at build, for every branch of the
/// state update (lazy velocity, `gamma > 1/2` with `K V`, lumped mass).
#[test]
fn damped_steps_do_not_allocate() {
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 2.0e11,
            poissons_ratio: 0.0,
            density: 7800.0,
        },
        0.01,
    )
    .unwrap();
    let schemes = [
        KimKwak::trapezoidal(),
        KimKwak::new(0.3025, 0.6).unwrap(),
        KimKwak::new(0.3025, 0.6)
            .unwrap()
            .with_mass_matrix(MassMatrix::Lumped),
    ];
    for integrator in schemes {
        let mesh = Mesh::rectangle([0.0, 0.0], [1.0, 0.05], 20, 1).unwrap();
        let left = mesh.edge_nodes(Edge::Left).unwrap();
        let body = Body::new(mesh, material)
            .with_initial_velocity([-1.0, 0.0])
            .with_rayleigh_damping(300.0, 1e-6);
        let wall = Obstacle::half_plane([0.0, 0.0], [1.0, 0.0]).unwrap();
        let mut simulation = DynamicContactProblem::builder()
            .body(body)
            .rigid_obstacle(wall, 0, left, 0.2)
            .with_integrator(integrator)
            .with_time_step(5e-6)
            .build()
            .unwrap();
        for _ in 0..5 {
            simulation.step().unwrap();
        }
        // In contact (steps 6-70), the release (about step 79), then in
        // free flight (steps 91-240).
        let count = allocations_over(&mut simulation, 65);
        assert_eq!(count, 0, "{integrator:?}: {count} allocations in contact");
        assert!(simulation
            .last_step()
            .contact
            .normal_force
            .iter()
            .any(|&f| f > 0.0));
        let count = allocations_over(&mut simulation, 20);
        assert_eq!(
            count, 0,
            "{integrator:?}: {count} allocations at the release"
        );
        let count = allocations_over(&mut simulation, 150);
        assert_eq!(
            count, 0,
            "{integrator:?}: {count} allocations in free flight"
        );
        assert!(simulation.energies().damping_work < 0.0);
    }
}

/// The complementarity law's steps with impulses allocate nothing during
/// Example 3's impact phase. (They allocated about once each, 22 times in
/// 200 steps: Lemke's verification made the message of an `Unverified`
/// error whenever a terminal basis was repaired, before the repair
/// succeeded.)
#[test]
fn complementarity_steps_do_not_allocate() {
    let mut simulation = with(
        paper::round_plate().unwrap(),
        ImpactCorrection::Complementarity,
        MassMatrix::Consistent,
    );
    for _ in 0..60 {
        simulation.step().unwrap();
    }
    let count = allocations_over(&mut simulation, 200);
    assert_eq!(count, 0, "{count} allocations in 200 steps");
}

/// A block sliding along a longer one through a surface contact of
/// `method`: the contact search, the rows and the rebuilt `Q`, `W`, `H`
/// change at every step, and still nothing is allocated.
fn sliding_surface_contact_does_not_allocate(method: SurfaceMethod) {
    let (builder, _) = crate::two_blocks::sliding_block(3.0, 0.2, method);
    let mut simulation = builder.build().unwrap();
    for _ in 0..50 {
        simulation.step().unwrap();
    }
    let count = allocations_over(&mut simulation, 200);
    assert_eq!(count, 0, "{method:?}: {count} allocations in 200 steps");

    assert!(simulation.last_step().operators_rebuilt);
    assert!(simulation
        .last_step()
        .contact
        .normal_force
        .iter()
        .any(|&f| f > 0.0));
}

#[test]
fn surface_contact_steps_do_not_allocate() {
    sliding_surface_contact_does_not_allocate(SurfaceMethod::NodeToSegment);
}

/// Mortar rows reach several master nodes and their weights are
/// recomputed at every step.
#[test]
fn mortar_surface_contact_steps_do_not_allocate() {
    sliding_surface_contact_does_not_allocate(SurfaceMethod::Mortar);
}
