//! Every invalid problem description is an error that says what is wrong;
//! a failed step names the step and carries the LCP, and the simulation
//! stays at its last good state.

use contact2d::integrator::{IntegratorError, StepError};
use contact2d::paper;
use contact2d::prelude::*;
use contact2d::problem::ProblemError;

fn plate_body() -> Body {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.08, 0.04], 4, 2).unwrap();
    Body::new(
        mesh,
        Material::plane_stress(
            Isotropic {
                youngs_modulus: 1.0e4,
                poissons_ratio: 0.0,
                density: 1.0e4,
            },
            0.01,
        )
        .unwrap(),
    )
}

fn build(
    f: impl FnOnce(
        contact2d::problem::DynamicContactProblemBuilder,
    ) -> contact2d::problem::DynamicContactProblemBuilder,
) -> Result<Simulation, Error> {
    f(DynamicContactProblem::builder().with_time_step(1e-3)).build()
}

#[test]
fn invalid_descriptions_are_errors() {
    assert!(matches!(
        build(|b| b),
        Err(Error::Problem(ProblemError::NoBodies))
    ));
    // A body with no elements cannot even be meshed.
    assert!(Mesh::new(vec![[0.0, 0.0]], vec![]).is_err());
    // Without a time step the problem is for static solves only; starting
    // its dynamics from equilibrium needs one.
    assert!(DynamicContactProblem::builder()
        .body(plate_body())
        .build()
        .unwrap()
        .is_static_only());
    assert!(matches!(
        DynamicContactProblem::builder()
            .body(plate_body())
            .start_from_equilibrium()
            .build(),
        Err(Error::Problem(ProblemError::MissingTimeStep))
    ));
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            build(|b| b.body(plate_body()).with_time_step(dt)),
            Err(Error::Integrator(IntegratorError::InvalidTimeStep(_)))
        ));
    }
    // A candidate node that does not exist (the 4 x 2 mesh has 15 nodes).
    let err = build(|b| {
        b.body(plate_body())
            .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, [0, 99], 0.1)
    });
    assert!(matches!(
        err,
        Err(Error::Problem(ProblemError::InvalidContactRequest {
            request: 0,
            error: contact2d::contact::ContactError::UnknownNode { node: 99, .. },
            ..
        }))
    ));
    // A candidate on a body that does not exist.
    let err = build(|b| {
        b.body(plate_body())
            .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 3, [0], 0.1)
    });
    assert!(matches!(
        err,
        Err(Error::Problem(ProblemError::InvalidContactRequest {
            request: 0,
            error: contact2d::contact::ContactError::UnknownBody { body: 3, .. },
            ..
        }))
    ));
    // Negative or non-finite friction.
    for mu in [-0.1, f64::NAN] {
        let err = build(|b| {
            b.body(plate_body())
                .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, [0], mu)
        });
        assert!(matches!(
            err,
            Err(Error::Problem(ProblemError::InvalidContactRequest {
                request: 0,
                method: "rigid_obstacle",
                error: contact2d::contact::ContactError::InvalidFriction(_),
            }))
        ));
    }
    // A pair between two nodes of the same body.
    let err = build(|b| {
        b.body(plate_body())
            .node_to_node(0, 0, vec![(0, 1)], [0.0, 1.0], 0.0)
    });
    assert!(matches!(
        err,
        Err(Error::Problem(ProblemError::InvalidContactRequest {
            error: contact2d::contact::ContactError::SameBody { .. },
            ..
        }))
    ));
    // A zero normal.
    let err = build(|b| {
        b.body(plate_body())
            .body(plate_body())
            .node_to_node(0, 1, vec![(0, 1)], [0.0, 0.0], 0.0)
    });
    assert!(matches!(
        err,
        Err(Error::Problem(ProblemError::InvalidContactRequest {
            error: contact2d::contact::ContactError::ZeroNormal { .. },
            ..
        }))
    ));
    // Mismatched and non-finite initial fields.
    let err = build(|b| b.body(plate_body().with_initial_velocity_field(vec![0.0; 7])));
    assert!(matches!(
        err,
        Err(Error::Problem(ProblemError::FieldLength {
            found: 7,
            expected: 30,
            ..
        }))
    ));
    let err = build(|b| b.body(plate_body().with_initial_velocity([f64::NAN, 0.0])));
    assert!(matches!(
        err,
        Err(Error::Problem(ProblemError::NonFinite { .. }))
    ));
    let err =
        build(|b| b.body(plate_body().with_initial_displacement_field(vec![f64::INFINITY; 30])));
    assert!(matches!(
        err,
        Err(Error::Problem(ProblemError::NonFinite { .. }))
    ));
    // Gravity that is not finite: a body's names the body, the builder's
    // names none.
    let err = build(|b| b.body(plate_body().with_gravity([0.0, f64::NAN])));
    assert!(
        matches!(
            &err,
            Err(Error::Problem(ProblemError::InvalidGravity {
                body: Some(0),
                ..
            }))
        ),
        "{err:?}"
    );
    assert!(err
        .unwrap_err()
        .to_string()
        .starts_with("body 0: the gravity"));
    let err = build(|b| b.body(plate_body()).with_gravity([f64::INFINITY, 0.0]));
    assert!(
        matches!(
            &err,
            Err(Error::Problem(ProblemError::InvalidGravity {
                body: None,
                ..
            }))
        ),
        "{err:?}"
    );
    let message = err.unwrap_err().to_string();
    assert!(!message.contains("body"), "{message}");
    // A prescribed displacement of a node that does not exist, or of a third component.
    let err = build(|b| b.body(plate_body().with_prescribed_displacement(15, 0, 0.0)));
    assert!(matches!(
        err,
        Err(Error::Problem(ProblemError::InvalidPrescription {
            node: 15,
            ..
        }))
    ));
    let err = build(|b| b.body(plate_body().with_prescribed_displacement(0, 2, 0.0)));
    assert!(matches!(
        err,
        Err(Error::Problem(ProblemError::InvalidPrescription {
            component: 2,
            ..
        }))
    ));
    // No coincident nodes between two bodies far apart.
    let far = Body::new(
        Mesh::rectangle([1.0, 1.0], [0.08, 0.04], 4, 2).unwrap(),
        Material::plane_stress(
            Isotropic {
                youngs_modulus: 1.0e4,
                poissons_ratio: 0.0,
                density: 1.0e4,
            },
            0.01,
        )
        .unwrap(),
    );
    let err = build(|b| {
        b.body(plate_body())
            .body(far)
            .coincident_nodes(0, 1, [1.0, 0.0], 0.0)
    });
    assert!(matches!(
        err,
        Err(Error::Problem(ProblemError::NoCoincidentNodes { .. }))
    ));
    // Unstable integrator parameters are refused where they are made.
    assert!(KimKwak::new(0.2, 0.5).is_err());
    assert!(KimKwak::new(0.25, 0.4).is_err());
    // Loads that return non-finite values are refused at the step that sees them.
    let mut sim = build(|b| {
        b.body(plate_body())
            .with_load(|t, f| f[1] = if t > 0.0 { f64::NAN } else { 0.0 })
    })
    .unwrap();
    assert!(matches!(
        sim.step(),
        Err(Error::Step(e)) if matches!(*e, StepError::NonFiniteLoad { step: 1, .. })
    ));
    assert_eq!(sim.step_count(), 0);
}

#[test]
fn bodies_and_friction_by_name_or_by_number_give_the_same_problem() {
    let falling = || plate_body().with_initial_velocity([0.1, -0.1]);
    let bottom = falling().mesh().edge_nodes(Edge::Bottom).unwrap();
    let mut builder = DynamicContactProblem::builder().with_time_step(1e-3);
    let plate = builder.add_body(falling());
    assert_eq!(plate, BodyId::new(0));
    let mut named = builder
        .rigid_obstacle(
            Obstacle::floor(0.0).unwrap(),
            plate,
            bottom.clone(),
            Friction::coulomb(0.3).unwrap(),
        )
        .build()
        .unwrap();
    let mut numbered = build(|b| {
        b.body(falling())
            .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, bottom, 0.3)
    })
    .unwrap();
    for _ in 0..50 {
        named.step().unwrap();
        numbered.step().unwrap();
    }
    assert!(named
        .last_step()
        .contact
        .normal_force
        .iter()
        .any(|&p| p > 0.0));
    assert_eq!(named.displacement(), numbered.displacement());
    assert_eq!(named.body_velocity(plate), numbered.body_velocity(0));
    assert!(named.body_velocity(plate).is_some());
    assert_eq!(
        named.node_displacement(plate, 3),
        numbered.node_displacement(0, 3)
    );
    // A bare coefficient is checked by `build`, which names the request.
    let err = build(|b| {
        b.body(plate_body())
            .body(plate_body())
            .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, [0], 0.1)
            .node_to_node(BodyId::new(0), 1, vec![(1, 1)], [0.0, 1.0], -0.5)
    });
    let message = err.as_ref().map(|_| ()).unwrap_err().to_string();
    assert!(matches!(
        err,
        Err(Error::Problem(ProblemError::InvalidContactRequest {
            request: 1,
            method: "node_to_node",
            error: contact2d::contact::ContactError::InvalidFriction(mu),
        })) if mu == -0.5
    ));
    assert!(
        message.starts_with("contact request 1 (node_to_node): "),
        "{message}"
    );
}

#[test]
fn a_failed_step_carries_its_lcp_and_keeps_the_last_good_state() {
    // PGS with one sweep cannot solve the frictional LCP of the impact.
    let solver = Pgs::default().with_max_iterations(1);
    let mut sim = paper::oblique_plate(0.4)
        .unwrap()
        .with_solver(solver)
        .build()
        .unwrap();
    let before = sim.displacement().to_vec();
    let velocity_before = sim.velocity().to_vec();
    let energies_before = sim.energies();
    let err = sim.step().unwrap_err();
    let Error::Step(step_error) = err else {
        panic!("expected a step error, got {err:?}")
    };
    assert_eq!(step_error.step(), 1);
    assert_eq!(step_error.time(), 0.0);
    let message = step_error.to_string();
    assert!(message.contains("step 1"), "{message}");
    let StepError::Lcp { lcp, .. } = &*step_error else {
        panic!("expected an LCP failure, got {step_error:?}")
    };
    assert_eq!(lcp.dim(), 3 * 17);
    // The LCP can be written and read back, and a better solver solves it.
    let mut json = Vec::new();
    contact2d::lcp::write_lcp_json(lcp, &mut json).unwrap();
    let replay = contact2d::lcp::read_lcp_json(json.as_slice()).unwrap();
    assert!(Lemke::default().solve(&replay, None).is_ok());
    // Nothing moved.
    assert_eq!(sim.step_count(), 0);
    assert_eq!(sim.displacement(), before.as_slice());
    assert_eq!(sim.velocity(), velocity_before.as_slice());
    assert_eq!(sim.energies(), energies_before);
    // And trying again fails the same way, from the same state.
    assert!(sim.step().is_err());
    assert_eq!(sim.step_count(), 0);
}

/// A friction coefficient above `Friction::MAX_COEFFICIENT` (what users
/// type for "never slips", 1e10, or just above the limit) is refused by
/// `build` for every kind of contact request, naming the request (its
/// number and builder method), the coefficient and the limit. Before the
/// limit, 1e10 was accepted and the first step failed ("the impulse
/// system is singular"), and 1e4 to 1e7 diverged or failed steps later.
#[test]
fn friction_above_the_limit_is_refused_naming_the_request() {
    let limit = Friction::MAX_COEFFICIENT;
    let floor = || Obstacle::floor(0.0).unwrap();
    let second = || {
        let mesh = Mesh::rectangle([0.0, 0.04], [0.08, 0.04], 4, 2).unwrap();
        Body::new(mesh, *plate_body().material())
    };
    type Request = fn(
        contact2d::problem::DynamicContactProblemBuilder,
        f64,
    ) -> contact2d::problem::DynamicContactProblemBuilder;
    let requests: [(&str, Request); 4] = [
        ("rigid_obstacle", |b, mu| {
            b.rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, [0], mu)
        }),
        ("node_to_node", |b, mu| {
            b.node_to_node(1, 0, vec![(0, 14)], [0.0, 1.0], mu)
        }),
        ("coincident_nodes", |b, mu| {
            b.coincident_nodes(1, 0, [0.0, 1.0], mu)
        }),
        ("surface_contact", |b, mu| {
            b.surface_contact(
                Surface::edge(BodyId::new(1), Edge::Bottom),
                Surface::edge(BodyId::new(0), Edge::Top),
                mu,
                SurfaceMethod::NodeToSegment,
            )
        }),
    ];
    for (method, request) in requests {
        // Request 0 is valid; the coefficient under test is request 1's.
        let with = |mu: f64| {
            build(|b| {
                request(
                    b.body(plate_body())
                        .body(second())
                        .rigid_obstacle(floor(), 0, [1], 0.3),
                    mu,
                )
            })
        };
        // The limit and a physical coefficient are accepted.
        for mu in [10.0, limit] {
            let simulation = with(mu).unwrap_or_else(|e| panic!("{method}, mu = {mu}: {e}"));
            assert!(simulation.contact().friction().contains(&mu), "{method}");
        }
        for mu in [limit * (1.0 + f64::EPSILON), 1e3, 1e10] {
            let err = with(mu);
            let message = err.as_ref().map(|_| ()).unwrap_err().to_string();
            assert!(
                matches!(
                    err,
                    Err(Error::Problem(ProblemError::InvalidContactRequest {
                        request: 1,
                        method: m,
                        error: contact2d::contact::ContactError::FrictionTooLarge { mu: got, limit: l },
                    })) if m == method && got == mu && l == limit
                ),
                "{method}, mu = {mu}: {message}"
            );
            assert!(
                message.starts_with(&format!(
                    "contact request 1 ({method}): friction coefficient {mu:e} is above 100"
                )),
                "{message}"
            );
            assert!(message.contains("such as 10"), "{message}");
        }
        // Negative and non-finite coefficients are still `InvalidFriction`.
        for mu in [-0.1, f64::NAN, f64::INFINITY] {
            assert!(
                matches!(
                    with(mu),
                    Err(Error::Problem(ProblemError::InvalidContactRequest {
                        request: 1,
                        error: contact2d::contact::ContactError::InvalidFriction(_),
                        ..
                    }))
                ),
                "{method}, mu = {mu}"
            );
        }
    }
}

/// At the limit the frictional LCP still resolves sticking pairs: Example 2
/// with `mu = Friction::MAX_COEFFICIENT` steps through its impact with
/// verified LCPs whose residual is at round-off, its pairs stick and it
/// ends as with `mu = 10` (both stick everywhere the plate touches); a
/// static solve of a pressed, sheared steel block at the limit finds every
/// pair sticking, as at `mu = 10` (measured before the limit: from
/// `mu = 6.5e2` the round-off labelled pairs as slipping, from 1.0e4 the
/// static solve failed).
#[test]
fn friction_at_the_limit_sticks_in_dynamics_and_statics() {
    let limit = Friction::MAX_COEFFICIENT;
    let run = |mu: f64| {
        let mut sim = paper::oblique_plate(mu).unwrap().build().unwrap();
        let (mut contact_steps, mut stick) = (0, 0);
        for _ in 0..40 {
            let step = sim.step().unwrap();
            assert!(
                step.lcp_residual <= 1e-9,
                "mu = {mu}: {}",
                step.lcp_residual
            );
            let status = &step.contact.status;
            contact_steps += usize::from(status.iter().any(|s| *s != PairStatus::Open));
            stick += status.iter().filter(|s| **s == PairStatus::Stick).count();
        }
        assert!(
            contact_steps >= 10 && stick >= 10,
            "mu = {mu}: {contact_steps} {stick}"
        );
        assert!(sim.energies().kinetic + sim.energies().elastic <= sim.energies().initial);
        sim.displacement().to_vec()
    };
    let (at_limit, physical) = (run(limit), run(10.0));
    let scale = physical.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let difference = at_limit
        .iter()
        .zip(&physical)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    // Measured: 9.3e-3 (pairs slip briefly at the impact with mu = 10).
    assert!(difference <= 2e-2 * scale, "{difference:e} of {scale:e}");

    let statics = |mu: f64| {
        let (block, bottom) = crate::pressed_block::pressed_block();
        let block = block.with_load(Load::traction(Edge::Left, [1e5, 0.0]));
        let mut sim = build(|b| {
            b.body(block)
                .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, bottom, mu)
        })
        .unwrap();
        let solution = sim.solve_static().unwrap();
        let c = &solution.contact;
        assert!(
            c.status.iter().all(|s| *s == PairStatus::Stick),
            "mu = {mu}: {:?}",
            c.status
        );
        sim.displacement().to_vec()
    };
    let (at_limit, physical) = (statics(limit), statics(10.0));
    let scale = physical.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    // Both stick everywhere: the same solution, to the round-off friction
    // adds (measured 3.1e-10 of the largest displacement at the limit).
    for (a, b) in at_limit.iter().zip(&physical) {
        assert!((a - b).abs() <= 1e-9 * scale, "{a:e} against {b:e}");
    }
}

/// A solver setting out of range is refused when the problem is built,
/// naming the setting, not at the first step that solves an LCP.
#[test]
fn solver_settings_are_checked_at_build() {
    let error = build(|b| {
        b.body(plate_body())
            .with_solver(Lemke::new().with_tolerance(-1.0))
    })
    .unwrap_err();
    assert!(
        matches!(
            error,
            Error::Lcp(contact2d::lcp::LcpError::InvalidParameter {
                name: "Lemke::tolerance",
                ..
            })
        ),
        "{error:?}"
    );
    let error = build(|b| {
        b.body(plate_body())
            .with_solver(Pgs::new().with_max_iterations(0))
    })
    .unwrap_err();
    assert!(error.to_string().contains("Pgs::max_iterations"), "{error}");
}
