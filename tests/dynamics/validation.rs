//! The builder's checks of contact requests: duplicate pairs, bodies that
//! start inside an obstacle, node-to-node normals that point the wrong way,
//! nodes off the boundary, empty requests; every error names the request,
//! the pair and the node. And the per-body accessors with an unknown body.

use contact2d::contact::ContactError;
use contact2d::paper;
use contact2d::prelude::*;
use contact2d::problem::{DynamicContactProblemBuilder, ProblemError};

fn plate_at(origin: [f64; 2]) -> Body {
    // 4 x 2 elements of 0.02 m: nodes numbered row by row, 5 per row.
    let mesh = Mesh::rectangle(origin, [0.08, 0.04], 4, 2).unwrap();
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

fn build(f: impl FnOnce(DynamicContactProblemBuilder) -> DynamicContactProblemBuilder) -> Error {
    f(DynamicContactProblem::builder().with_time_step(1e-3))
        .build()
        .expect_err("the description is invalid")
}

/// The request number, method and contact error of an invalid request.
fn request_error(error: &Error) -> (usize, &'static str, &ContactError) {
    match error {
        Error::Problem(ProblemError::InvalidContactRequest {
            request,
            method,
            error,
        }) => (*request, method, error),
        other => panic!("expected an invalid contact request, got {other:?}"),
    }
}

#[test]
fn repeated_nodes_and_pairs_are_refused_naming_the_node_and_the_request() {
    let floor = || Obstacle::floor(0.0).unwrap();
    // Node 1 twice in one request.
    let err = build(|b| {
        b.body(plate_at([0.0, 0.0]))
            .rigid_obstacle(floor(), 0, [0, 1, 2, 1], 0.1)
    });
    let (request, method, error) = request_error(&err);
    assert_eq!((request, method), (0, "rigid_obstacle"));
    assert_eq!(
        error,
        &ContactError::DuplicatePair {
            pair: 3,
            earlier: 1,
            node: contact2d::contact::BodyNode { body: 0, node: 1 }
        }
    );
    let message = err.to_string();
    assert!(
        message.contains("contact request 0 (rigid_obstacle)")
            && message.contains("node 1 of body 0"),
        "{message}"
    );
    // The same node against two equal obstacles (two identical floors).
    let err = build(|b| {
        b.body(plate_at([0.0, 0.0]))
            .rigid_obstacle(floor(), 0, [0, 1], 0.1)
            .rigid_obstacle(floor(), 0, [4, 1], 0.1)
    });
    let (request, _, error) = request_error(&err);
    assert_eq!(request, 1);
    assert!(matches!(
        error,
        ContactError::DuplicatePair {
            pair: 3,
            earlier: 1,
            ..
        }
    ));
    // A node against two different obstacles is a corner, not a duplicate.
    let wall = Obstacle::half_plane([0.0, 0.0], [1.0, 0.0]).unwrap();
    assert!(DynamicContactProblem::builder()
        .with_time_step(1e-3)
        .body(plate_at([0.0, 0.0]))
        .rigid_obstacle(floor(), 0, [0, 1], 0.1)
        .rigid_obstacle(wall, 0, [0], 0.1)
        .build()
        .is_ok());
    // Node-to-node: a pair repeated, and a pair given again in reverse.
    let side_by_side =
        |b: DynamicContactProblemBuilder| b.body(plate_at([0.0, 0.0])).body(plate_at([0.08, 0.0]));
    let err = build(|b| {
        side_by_side(b).node_to_node(0, 1, vec![(4, 0), (9, 5), (4, 0)], [-1.0, 0.0], 0.0)
    });
    let (request, method, error) = request_error(&err);
    assert_eq!((request, method), (0, "node_to_node"));
    assert!(matches!(
        error,
        ContactError::DuplicatePair {
            pair: 2,
            earlier: 0,
            ..
        }
    ));
    let err = build(|b| {
        side_by_side(b)
            .node_to_node(0, 1, vec![(4, 0)], [-1.0, 0.0], 0.0)
            .node_to_node(1, 0, vec![(0, 4)], [1.0, 0.0], 0.0)
    });
    let (request, _, error) = request_error(&err);
    assert_eq!(request, 1);
    assert!(matches!(
        error,
        ContactError::DuplicatePair {
            pair: 1,
            earlier: 0,
            ..
        }
    ));
}

#[test]
fn a_body_that_starts_inside_an_obstacle_is_refused_unless_allowed() {
    let floor = || Obstacle::floor(0.0).unwrap();
    // 2 mm below the floor: all five bottom nodes penetrate.
    let sunk = |b: DynamicContactProblemBuilder| {
        let plate = plate_at([0.0, -0.002]).with_initial_velocity([0.0, -0.1]);
        let bottom = plate.mesh().edge_nodes(Edge::Bottom).unwrap();
        b.body(plate).rigid_obstacle(floor(), 0, bottom, 0.1)
    };
    let err = build(sunk);
    let Error::Problem(ProblemError::InitialPenetration { pairs }) = &err else {
        panic!("expected an initial penetration, got {err:?}")
    };
    assert_eq!(pairs.len(), 5);
    for (j, p) in pairs.iter().enumerate() {
        assert_eq!((p.pair, p.request, p.node.body, p.node.node), (j, 0, 0, j));
        assert!((p.depth - 0.002).abs() <= 1e-12, "{p:?}");
    }
    let message = err.to_string();
    assert!(
        message.contains("pair 0 (request 0, node 0 of body 0) by 2.000e-3")
            && message.contains("allow_initial_penetration"),
        "{message}"
    );
    // Opting in builds it, and the first step pushes the nodes out.
    let mut sim = sunk(DynamicContactProblem::builder().with_time_step(1e-3))
        .allow_initial_penetration()
        .build()
        .unwrap();
    sim.step().unwrap();
    assert!(sim
        .last_step()
        .contact
        .gap
        .iter()
        .all(|&g| g >= -1e-9 * 0.002));
    // Round-off below the floor (1e-13 m on elements of 2 cm) is touching.
    let touching = |b: DynamicContactProblemBuilder| {
        let plate = plate_at([0.0, -1e-13]);
        let bottom = plate.mesh().edge_nodes(Edge::Bottom).unwrap();
        b.body(plate).rigid_obstacle(floor(), 0, bottom, 0.1)
    };
    assert!(
        touching(DynamicContactProblem::builder().with_time_step(1e-3))
            .build()
            .is_ok()
    );
    // An initial displacement field that pushes a node through counts too.
    let err = build(|b| {
        let mut u = vec![0.0; 30];
        u[2 * 2 + 1] = -0.001;
        b.body(plate_at([0.0, 0.0]).with_initial_displacement_field(u))
            .rigid_obstacle(floor(), 0, [0, 1, 2, 3, 4], 0.1)
    });
    let Error::Problem(ProblemError::InitialPenetration { pairs }) = &err else {
        panic!("expected an initial penetration, got {err:?}")
    };
    assert_eq!(pairs.len(), 1);
    assert_eq!(pairs[0].pair, 2);
    // The paper's examples start touching (gaps zero to round-off).
    paper::oblique_plate(0.4).unwrap().build().unwrap();
    paper::round_plate().unwrap().build().unwrap();
    paper::rod_impact(KimKwak::trapezoidal())
        .unwrap()
        .build()
        .unwrap();
}

#[test]
fn a_node_to_node_normal_must_point_out_of_the_second_body() {
    let side_by_side =
        |b: DynamicContactProblemBuilder| b.body(plate_at([0.0, 0.0])).body(plate_at([0.08, 0.0]));
    // Body 1 is on the right: its outward normal at the shared face is -x.
    // The first pair is the corner node, whose outward cone spans -x to
    // -y: (0.3, -1) lies within it, and is refused at the next node.
    for (flipped, first_refused) in [([1.0, 0.0], 0), ([0.0, 1.0], 0), ([0.3, -1.0], 1)] {
        let err = build(|b| side_by_side(b).coincident_nodes(0, 1, flipped, 0.1));
        let (request, method, error) = request_error(&err);
        assert_eq!((request, method), (0, "coincident_nodes"));
        let ContactError::NormalIntoBody {
            pair,
            node,
            outward,
            ..
        } = error
        else {
            panic!("expected a flipped normal, got {error:?}")
        };
        assert_eq!(*pair, first_refused);
        assert_eq!(node.body, 1);
        assert!(outward[0] < 0.0, "{outward:?}");
        let message = err.to_string();
        assert!(message.contains("points into body 1"), "{message}");
    }
    let mut sim = side_by_side(DynamicContactProblem::builder().with_time_step(1e-3))
        .coincident_nodes(0, 1, [-1.0, 0.0], 0.1)
        .build()
        .unwrap();
    sim.step().unwrap();
    // The same for explicit pairs: two rods end to end, the normal flipped.
    let rod = |x0: f64| {
        Body::new(
            Mesh::rectangle([x0, 0.0], [0.1, 0.02], 10, 2).unwrap(),
            Material::plane_stress(
                Isotropic {
                    youngs_modulus: 2.0e11,
                    poissons_ratio: 0.3,
                    density: 7800.0,
                },
                0.01,
            )
            .unwrap(),
        )
    };
    // Rod 0's right face (nodes 10, 21, 32) against rod 1's left face (0, 11, 22).
    let face = vec![(10, 0), (21, 11), (32, 22)];
    let err = DynamicContactProblem::builder()
        .with_time_step(1e-6)
        .body(rod(-0.1))
        .body(rod(0.0))
        .node_to_node(0, 1, face.clone(), [1.0, 0.0], 0.1)
        .build()
        .unwrap_err();
    let (_, _, error) = request_error(&err);
    assert!(
        matches!(error, ContactError::NormalIntoBody { pair: 0, outward, .. } if outward[0] < 0.0),
        "{error:?}"
    );
    assert!(DynamicContactProblem::builder()
        .with_time_step(1e-6)
        .body(rod(-0.1))
        .body(rod(0.0))
        .node_to_node(0, 1, face, [-1.0, 0.0], 0.1)
        .build()
        .is_ok());
}

#[test]
fn requests_are_named_in_every_error() {
    let floor = || Obstacle::floor(0.0).unwrap();
    // An unknown body in coincident_nodes names the request and the body.
    let err = build(|b| {
        b.body(plate_at([0.0, 0.0]))
            .rigid_obstacle(floor(), 0, [0], 0.1)
            .coincident_nodes(0, 5, [0.0, 1.0], 0.1)
    });
    let (request, method, error) = request_error(&err);
    assert_eq!((request, method), (1, "coincident_nodes"));
    assert!(matches!(
        error,
        ContactError::UnknownBody {
            body: 5,
            bodies: 1,
            ..
        }
    ));
    assert!(
        err.to_string()
            .starts_with("contact request 1 (coincident_nodes): "),
        "{err}"
    );
    // coincident_nodes of a body with itself.
    let err = build(|b| {
        b.body(plate_at([0.0, 0.0]))
            .coincident_nodes(0, 0, [0.0, 1.0], 0.1)
    });
    let (_, _, error) = request_error(&err);
    assert!(matches!(error, ContactError::SameBody { body: 0, .. }));
    // An empty node list (an edge with no nodes, a filter that kept none).
    let err = build(|b| {
        b.body(plate_at([0.0, 0.0]))
            .rigid_obstacle(floor(), 0, [], 0.1)
    });
    assert_eq!(
        request_error(&err),
        (0, "rigid_obstacle", &ContactError::NoNodes)
    );
    let err = build(|b| {
        b.body(plate_at([0.0, 0.0]))
            .body(plate_at([0.08, 0.0]))
            .node_to_node(0, 1, vec![], [-1.0, 0.0], 0.1)
    });
    assert_eq!(
        request_error(&err),
        (0, "node_to_node", &ContactError::NoNodes)
    );
    // An interior node (node 6 of the 4 x 2 mesh) can never touch.
    let err = build(|b| {
        b.body(plate_at([0.0, 0.0]))
            .rigid_obstacle(floor(), 0, [0, 6], 0.1)
    });
    let (_, _, error) = request_error(&err);
    assert!(matches!(error, ContactError::NotOnBoundary { pair: 1, node } if node.node == 6));
    let err = build(|b| {
        b.body(plate_at([0.0, 0.0]))
            .body(plate_at([0.08, 0.0]))
            .node_to_node(0, 1, vec![(4, 6)], [-1.0, 0.0], 0.1)
    });
    let (_, _, error) = request_error(&err);
    assert!(matches!(error, ContactError::NotOnBoundary { pair: 0, node } if node.body == 1));
    // A non-finite normal.
    let err = build(|b| {
        b.body(plate_at([0.0, 0.0]))
            .body(plate_at([0.08, 0.0]))
            .node_to_node(0, 1, vec![(4, 0)], [f64::NAN, 0.0], 0.1)
    });
    let (_, _, error) = request_error(&err);
    assert!(matches!(error, ContactError::NonFinite { .. }));
    // A pair whose node does not exist names the request and the pair.
    let err = build(|b| {
        b.body(plate_at([0.0, 0.0]))
            .rigid_obstacle(floor(), 0, [0], 0.1)
            .rigid_obstacle(floor(), 0, [1, 40], 0.1)
    });
    let (request, _, error) = request_error(&err);
    assert_eq!(request, 1);
    assert!(matches!(
        error,
        ContactError::UnknownNode {
            pair: 2,
            node: 40,
            ..
        }
    ));
}

#[test]
fn accessors_with_an_unknown_body_or_node_answer_none() {
    let sim = DynamicContactProblem::builder()
        .with_time_step(1e-3)
        .body(plate_at([0.0, 0.0]))
        .build()
        .unwrap();
    assert!(sim.body_displacement(99).is_none());
    assert!(sim.body_velocity(99).is_none());
    assert!(sim.body(1).is_none());
    assert_eq!(sim.body_displacement(0).map(<[f64]>::len), Some(30));
    assert_eq!(sim.body_velocity(0).map(<[f64]>::len), Some(30));
    assert_eq!(sim.body(0).map(|b| b.mesh().node_count()), Some(15));
    assert!(sim.node_displacement(99, 0).is_none());
    assert!(sim.node_displacement(0, 15).is_none());
    assert!(sim.node_velocity(0, 15).is_none());
    assert!(sim.global_dof(0, 15, 0).is_none());
    assert!(sim.global_dof(0, 0, 2).is_none());
}
