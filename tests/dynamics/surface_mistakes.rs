//! The mistakes a newcomer makes with surface contacts, refused at build
//! with a message that says what is wrong and what is likely meant:
//! surfaces on the wrong sides of their bodies (back to back, or facing the
//! same way), and a body that starts deeper inside the other than the
//! contact search reaches (it fell through the other body silently before
//! the slave nodes were located against the master body). Also the hints
//! of the initial-penetration message per kind of pair.

use crate::two_blocks::stacked;
use contact2d::contact::ContactError;
use contact2d::prelude::*;
use contact2d::problem::{PenetratedCounterpart, ProblemError};

fn build_stacked(
    slave: Edge,
    master: Edge,
    upper_offset: f64,
) -> Result<Simulation, contact2d::Error> {
    // The upper block is [0.3, 0.6] x [0, 0.3] on the lower [0, 1] x [-0.5, 0],
    // moved down by `upper_offset`; elements of 1/7 x 1/8 and 0.06 x 0.1.
    let (builder, lower, upper) = stacked(0.3, 0.3);
    let mut bodies = builder.bodies().to_vec();
    let moved = bodies[1].mesh().translated([0.0, -upper_offset]).unwrap();
    bodies[1] = Body::new(moved, *bodies[1].material());
    let mut builder = DynamicContactProblem::builder();
    for body in bodies {
        builder.add_body(body);
    }
    builder
        .surface_contact(
            Surface::edge(upper, slave),
            Surface::edge(lower, master),
            0.3,
            SurfaceMethod::Mortar,
        )
        .with_gravity([0.0, -9.81])
        .with_time_step(1e-3)
        .build()
}

#[test]
fn the_right_surfaces_build() {
    let simulation = build_stacked(Edge::Bottom, Edge::Top, 0.0).unwrap();
    let contact = simulation.contact();
    assert!((0..contact.len()).any(|j| contact.is_active(j)));
}

#[test]
fn surfaces_back_to_back_are_refused_with_the_other_sides() {
    // The upper block's top against the lower block's bottom: each lies
    // behind the other, outside it.
    let error = build_stacked(Edge::Top, Edge::Bottom, 0.0).unwrap_err();
    let contact2d::Error::Problem(ProblemError::InvalidContactRequest {
        request: 0,
        error:
            ContactError::SurfacesBackToBack {
                slave_body: 1,
                master_body: 0,
                distance,
                ..
            },
        ..
    }) = &error
    else {
        panic!("{error:?}");
    };
    // The upper block's top (y = 0.3) is 0.3 above the lower's bottom face
    // (y = -0.5) measured along that face's outward normal -y: 0.8 behind.
    assert!((distance - 0.8).abs() < 1e-12, "{distance}");
    let message = error.to_string();
    assert!(message.contains("face away"), "{message}");
    assert!(
        message.contains("Surface::edge(1, Edge::Bottom)"),
        "{message}"
    );
    assert!(message.contains("Surface::edge(0, Edge::Top)"), "{message}");
}

#[test]
fn surfaces_facing_the_same_way_are_refused() {
    // Both tops: outward normals +y on both.
    let error = build_stacked(Edge::Top, Edge::Top, 0.0).unwrap_err();
    let contact2d::Error::Problem(ProblemError::InvalidContactRequest {
        error:
            ContactError::SurfacesFaceSameWay {
                slave_normal,
                master_normal,
                ..
            },
        ..
    }) = &error
    else {
        panic!("{error:?}");
    };
    assert!((slave_normal[1] - 1.0).abs() < 1e-12 && (master_normal[1] - 1.0).abs() < 1e-12);
    let message = error.to_string();
    assert!(
        message.contains("Surface::edge(1, Edge::Bottom)"),
        "{message}"
    );
}

#[test]
fn a_start_deeper_than_the_search_radius_is_initial_penetration() {
    // 0.18 inside: beyond the search radius (the longest segment, 1/7),
    // where the search gives no gap: located against the lower body.
    let error = build_stacked(Edge::Bottom, Edge::Top, 0.18).unwrap_err();
    let contact2d::Error::Problem(ProblemError::InitialPenetration { pairs }) = &error else {
        panic!("{error:?}");
    };
    // The six bottom nodes of the upper block, 0.18 deep.
    assert_eq!(pairs.len(), 6, "{pairs:?}");
    for p in pairs {
        assert_eq!(p.counterpart, PenetratedCounterpart::Surface);
        assert!((p.depth - 0.18).abs() < 1e-12, "{p:?}");
        assert_eq!(p.node.body, 1);
    }
    let message = error.to_string();
    assert!(message.contains("wrong ones"), "{message}");
    // The adjustment does not move surface pairs: not suggested for them.
    assert!(!message.contains("adjust_initial_penetration"), "{message}");
    // A shallow start is found by the search's gaps, the same kind.
    let error = build_stacked(Edge::Bottom, Edge::Top, 0.01).unwrap_err();
    let contact2d::Error::Problem(ProblemError::InitialPenetration { pairs }) = &error else {
        panic!("{error:?}");
    };
    assert!(pairs
        .iter()
        .all(|p| p.counterpart == PenetratedCounterpart::Surface));
}

#[test]
fn a_reversed_obstacle_normal_is_named_in_the_penetration_message() {
    // A floor at y = 0 whose normal points down: the block above it is
    // "inside" the obstacle.
    let mesh = Mesh::rectangle([0.0, 0.001], [0.1, 0.05], 4, 2).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let rubber = Isotropic {
        youngs_modulus: 1e6,
        poissons_ratio: 0.3,
        density: 1000.0,
    };
    let body = Body::new(mesh, Material::plane_strain(rubber, 0.01).unwrap());
    let error = DynamicContactProblem::builder()
        .body(body)
        .rigid_obstacle(
            Obstacle::half_plane([0.0, 0.0], [0.0, -1.0]).unwrap(),
            0,
            bottom,
            0.3,
        )
        .with_time_step(1e-4)
        .build()
        .unwrap_err();
    let message = error.to_string();
    assert!(
        message.contains("normal may point the wrong way"),
        "{message}"
    );
    assert!(message.contains("adjust_initial_penetration"), "{message}");
}

/// The geometric gap of surface pairs: the distance a user sees, whatever
/// the method and the search radius (the rows' linearised gap of a loaded
/// pair is zero by construction).
#[test]
fn geometric_gap_measures_the_overlap_of_surface_pairs() {
    for method in [SurfaceMethod::Mortar, SurfaceMethod::NodeToSegment] {
        // The upper block 4 mm into the lower, by its initial displacement.
        let (builder, lower, upper) = stacked(0.3, 0.3);
        let mut bodies = builder.bodies().to_vec();
        let nodes = bodies[1].mesh().node_count();
        let down: Vec<f64> = (0..nodes).flat_map(|_| [0.0, -0.004]).collect();
        bodies[1] = bodies[1].clone().with_initial_displacement_field(down);
        let mut builder = DynamicContactProblem::builder();
        for body in bodies {
            builder.add_body(body);
        }
        let simulation = builder
            .surface_contact(
                Surface::edge(upper, Edge::Bottom),
                Surface::edge(lower, Edge::Top),
                0.0,
                method,
            )
            .with_time_step(1e-3)
            .allow_initial_penetration()
            .build()
            .unwrap();
        let contact = simulation.contact();
        for j in 0..contact.len() {
            let gap = contact.geometric_gap(j, simulation.displacement()).unwrap();
            assert!((gap + 0.004).abs() < 1e-15, "{method:?} pair {j}: {gap}");
        }
        assert_eq!(
            contact.geometric_gap(contact.len(), simulation.displacement()),
            None
        );
    }
}
