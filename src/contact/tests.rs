//! Unit tests of the contact set: rows, gaps, validation.
use super::*;

fn dofs(node: BodyNode, coords: &[[f64; 2]], offset: usize) -> NodeDofs {
    let g = 2 * (offset + node.node);
    NodeDofs {
        reference: coords[node.node],
        global: [g, g + 1],
        free: [Some(g), Some(g + 1)],
    }
}

#[test]
fn rows_signs_and_gaps() {
    // Body 0: one node at (0, 0.1) above a floor; body 1: one node at
    // (0.05, 0) touching body 0's... only geometry matters here.
    let coords0 = [[0.0, 0.1]];
    let coords1 = [[0.0, 0.0]];
    let pairs = vec![
        ContactPair {
            node: BodyNode { body: 0, node: 0 },
            counterpart: Counterpart::Obstacle(0),
            friction: Friction::coulomb(0.3).unwrap(),
        },
        ContactPair {
            node: BodyNode { body: 0, node: 0 },
            counterpart: Counterpart::Node {
                node: BodyNode { body: 1, node: 0 },
                normal: [0.0, 2.0],
            },
            friction: Friction::frictionless(),
        },
    ];
    let mut set = ContactSet::new(
        pairs,
        vec![Obstacle::floor(0.0).unwrap()],
        |b| (b < 2).then_some(1),
        |n| {
            if n.body == 0 {
                dofs(n, &coords0, 0)
            } else {
                dofs(n, &coords1, 1)
            }
        },
    )
    .unwrap();
    assert_eq!(set.contact_dofs(), &[0, 1, 2, 3]);
    let mut u = vec![0.0; 4];
    let before = set.rows_version();
    assert!(set.update(&u));
    let version = set.rows_version();
    assert_ne!(version, before);
    assert_eq!(set.gap0(), &[0.1, 0.1]);
    assert_eq!(set.normal_row(0).entries(), &[(1, 1.0)]);
    // t = (n_y, -n_x) = (1, 0): +1 on the node's x DOF.
    assert_eq!(set.tangent_row(0).entries(), &[(0, 1.0)]);
    assert_eq!(set.normal_row(1).entries(), &[(1, 1.0), (3, -1.0)]);
    // Moving the node down by 0.04 reduces both gaps; rows unchanged.
    u[1] = -0.04;
    assert!(!set.update(&u));
    assert_eq!(set.rows_version(), version);
    assert!((set.gap0()[0] - 0.06).abs() < 1e-15);
    assert!((set.gap0()[1] - 0.06).abs() < 1e-15);
}

#[test]
fn invalid_pairs_are_errors() {
    let coords = [[0.0, 0.0], [1.0, 0.0]];
    let make = |pair: ContactPair| {
        ContactSet::new(
            vec![pair],
            vec![Obstacle::floor(0.0).unwrap()],
            |b| (b < 2).then_some(2),
            |n| dofs(n, &coords, 2 * n.body),
        )
    };
    let node = BodyNode { body: 0, node: 0 };
    let base = ContactPair {
        node,
        counterpart: Counterpart::Obstacle(0),
        friction: Friction::frictionless(),
    };
    assert!(make(base).is_ok());
    let bad_node = ContactPair {
        node: BodyNode { body: 0, node: 5 },
        ..base
    };
    assert!(matches!(
        make(bad_node),
        Err(ContactError::UnknownNode { node: 5, .. })
    ));
    let bad_body = ContactPair {
        node: BodyNode { body: 7, node: 0 },
        ..base
    };
    assert!(matches!(
        make(bad_body),
        Err(ContactError::UnknownBody {
            body: 7,
            bodies: 2,
            ..
        })
    ));
    let bad_obstacle = ContactPair {
        counterpart: Counterpart::Obstacle(3),
        ..base
    };
    assert!(matches!(
        make(bad_obstacle),
        Err(ContactError::UnknownObstacle { .. })
    ));
    let surface_pair = ContactPair {
        counterpart: Counterpart::Surface { surface: 0 },
        ..base
    };
    let error = make(surface_pair).unwrap_err();
    assert_eq!(
        error,
        ContactError::SurfacePairGiven {
            pair: 0,
            surface: 0
        }
    );
    assert!(error.to_string().contains("surface_contact"), "{error}");
    let same_body = ContactPair {
        counterpart: Counterpart::Node {
            node: BodyNode { body: 0, node: 1 },
            normal: [1.0, 0.0],
        },
        ..base
    };
    assert!(matches!(
        make(same_body),
        Err(ContactError::SameBody { .. })
    ));
    assert!(Friction::coulomb(-0.1).is_err());
    assert!(Friction::coulomb(f64::NAN).is_err());
}

/// A coefficient above the limit, where the frictional LCP no longer
/// resolves a sticking pair (`Friction::MAX_COEFFICIENT`), is refused with
/// the limit and the hint; the limit itself and physical coefficients are
/// accepted; negative and non-finite ones are still `InvalidFriction`.
#[test]
fn friction_above_the_limit_is_refused_with_the_limit() {
    let limit = Friction::MAX_COEFFICIENT;
    assert_eq!(limit, 100.0);
    for mu in [0.0, 0.4, 10.0, limit] {
        assert_eq!(Friction::coulomb(mu).unwrap().coefficient(), mu);
    }
    // The next coefficient above the limit, and what "never slips" is
    // typed as.
    let above = limit * (1.0 + f64::EPSILON);
    assert!(above > limit);
    for mu in [above, 1e3, 1e7, 1e10, f64::MAX] {
        let error = Friction::coulomb(mu).unwrap_err();
        assert_eq!(error, ContactError::FrictionTooLarge { mu, limit });
        let message = error.to_string();
        assert!(
            message.contains(&format!("{mu:e}")) && message.contains("above 100"),
            "{message}"
        );
        assert!(message.contains("such as 10"), "{message}");
    }
    for mu in [
        -0.1,
        -0.0 - 1e-300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ] {
        assert!(
            matches!(Friction::coulomb(mu), Err(ContactError::InvalidFriction(_))),
            "{mu}"
        );
    }
}

/// Obstacles written into the value directly (possible inside the
/// crate only) and repeated pairs are refused by the contact set itself.
#[test]
fn invalid_obstacles_and_repeated_pairs_are_errors() {
    let coords = [[0.0, 0.0], [1.0, 0.0]];
    let pair = |node: usize, obstacle: usize| ContactPair {
        node: BodyNode { body: 0, node },
        counterpart: Counterpart::Obstacle(obstacle),
        friction: Friction::frictionless(),
    };
    let make = |pairs: Vec<ContactPair>, obstacles: Vec<Obstacle>| {
        ContactSet::new(
            pairs,
            obstacles,
            |b| (b < 1).then_some(2),
            |n| dofs(n, &coords, 0),
        )
    };
    let bad = [
        Obstacle::Polyline {
            points: vec![[0.0, 0.0]],
        },
        Obstacle::HalfPlane {
            point: [0.0, 0.0],
            normal: [0.0, 0.0],
        },
        Obstacle::HalfPlane {
            point: [0.0, 0.0],
            normal: [0.0, 2.0],
        },
    ];
    for obstacle in bad {
        let floor = Obstacle::floor(0.0).unwrap();
        let err = make(vec![pair(0, 1)], vec![floor, obstacle]).unwrap_err();
        assert!(
            matches!(err, ContactError::InvalidObstacle { obstacle: 1, .. }),
            "{err:?}"
        );
    }
    let floor = || Obstacle::floor(0.0).unwrap();
    let err = make(vec![pair(0, 0), pair(1, 0), pair(0, 0)], vec![floor()]).unwrap_err();
    assert_eq!(err.pair(), Some(2));
    assert!(matches!(
        err,
        ContactError::DuplicatePair { earlier: 0, .. }
    ));
    // Equal obstacles are one counterpart.
    let err = make(vec![pair(0, 0), pair(0, 1)], vec![floor(), floor()]).unwrap_err();
    assert!(matches!(err, ContactError::DuplicatePair { pair: 1, .. }));
    assert!(make(vec![pair(0, 0), pair(1, 0)], vec![floor()]).is_ok());
}

#[test]
fn body_ids_and_friction_convert() {
    let plate = BodyId::new(3);
    assert_eq!(BodyId::from(3), plate);
    assert_eq!(usize::from(plate), 3);
    assert_eq!(plate.index(), 3);
    assert_eq!(plate.to_string(), "3");
    assert_eq!(f64::from(Friction::coulomb(0.4).unwrap()), 0.4);
    assert_eq!(f64::from(Friction::frictionless()), 0.0);
}

/// A slave chain (body 0, nodes in order) over a master chain (body 1),
/// one surface contact between them, every DOF free (the slave's DOFs
/// first). Shared with the tests of the integrator's pair operators.
pub(crate) fn chain_contact(
    slave: &[[f64; 2]],
    master: &[[f64; 2]],
    friction: Friction,
    method: SurfaceMethod,
) -> ContactSet {
    let (slave, master) = (slave.to_vec(), master.to_vec());
    let (ns, nm) = (slave.len(), master.len());
    let dofs = move |n: BodyNode| {
        let (offset, x) = if n.body == 0 {
            (0, slave[n.node])
        } else {
            (ns, master[n.node])
        };
        let g = 2 * (offset + n.node);
        NodeDofs {
            reference: x,
            global: [g, g + 1],
            free: [Some(g), Some(g + 1)],
        }
    };
    let surfaces = vec![SurfacePairing {
        slave_body: 0,
        slave: (0..ns).collect(),
        slave_kind: SegmentKind::Straight,
        master_body: 1,
        master: (0..nm).collect(),
        master_kind: SegmentKind::Straight,
        friction,
        method,
    }];
    ContactSet::with_surfaces(
        Vec::new(),
        surfaces,
        Vec::new(),
        |b| [ns, nm].get(b).copied(),
        dofs,
    )
    .unwrap()
}

/// A slave chain of three nodes at `y = 0.01` over a master chain (right
/// to left, body below) of `master.len()` nodes, as a mortar contact.
fn mortar_set(master: &[[f64; 2]]) -> ContactSet {
    let slave = [[0.1, 0.01], [0.5, 0.01], [0.9, 0.01]];
    chain_contact(
        &slave,
        master,
        Friction::frictionless(),
        SurfaceMethod::Mortar,
    )
}

#[test]
fn mortar_rows_hold_the_slave_node_and_the_master_nodes_under_it() {
    let master = [[1.2, 0.0], [0.8, 0.0], [0.4, 0.0], [0.0, 0.0]];
    let mut set = mortar_set(&master);
    let mut u = vec![0.0; 14];
    assert!(set.update(&u));
    for j in 0..3 {
        assert!(set.is_active(j));
        assert_eq!(set.normals()[j], [0.0, 1.0]);
        assert!((set.gap0()[j] - 0.01).abs() < 1e-15);
        // +n on the slave node's y DOF (contact DOF 2 j + 1), -b n on the
        // master nodes' y DOFs; the master coefficients sum to 1.
        let row = set.normal_row(j).entries();
        assert_eq!(row[0], (2 * j + 1, 1.0));
        let master_sum: f64 = row[1..].iter().map(|e| e.1).sum();
        assert!((master_sum + 1.0).abs() < 1e-14, "{row:?}");
        assert!(row[1..].iter().all(|e| e.0 >= 6 && e.0 % 2 == 1));
        // t = (n_y, -n_x) = (1, 0): the x DOFs.
        let t = set.tangent_row(j).entries();
        assert_eq!(t[0], (2 * j, 1.0));
        assert!(t[1..].iter().all(|e| e.0 % 2 == 0));
        let w = set.mortar_weight(j).unwrap();
        assert!((w - if j == 1 { 0.4 } else { 0.2 }).abs() < 1e-14, "{w}");
    }
    // The middle slave node's support [0.1, 0.9] reaches all four master nodes.
    assert_eq!(set.normal_row(1).entries().len(), 5);
    // The same configuration: no row changed (compared exactly).
    assert!(!set.update(&u));
    assert!((0..3).all(|j| !set.row_changed(j)));
    // Lifting the slave changes the gaps only, not the rows.
    for j in 0..3 {
        u[2 * j + 1] = 0.002;
    }
    assert!(!set.update(&u));
    assert!((set.gap0()[1] - 0.012).abs() < 1e-15);
    // Moving a master node along x changes the rows of the nodes above it.
    u[6 + 2 * 2] = 0.01;
    assert!(set.update(&u));
    assert!(set.row_changed(1));
}

#[test]
fn mortar_rows_longer_than_their_reserve_are_stored_whole() {
    // 21 master nodes, 2 m apart in the reference configuration (the
    // reserve: a row reaches a few of them), squeezed by the displacement
    // into [0, 1]: the middle slave node's support then covers 16 master
    // segments.
    let nm = 21;
    let reference: Vec<[f64; 2]> = (0..nm).map(|i| [2.0 * (nm - 1 - i) as f64, 0.0]).collect();
    let mut set = mortar_set(&reference);
    let mut u = vec![0.0; 2 * (3 + nm)];
    for (i, x) in reference.iter().enumerate() {
        let squeezed = 0.05 * (nm - 1 - i) as f64;
        u[6 + 2 * i] = squeezed - x[0];
    }
    assert!(set.update(&u));
    let row = set.normal_row(1).entries();
    assert!(row.len() > 12, "{}", row.len());
    let master_sum: f64 = row[1..].iter().map(|e| e.1).sum();
    assert!((master_sum + 1.0).abs() < 1e-13);
    // The other pairs' rows are intact.
    for j in [0, 2] {
        let row = set.normal_row(j).entries();
        assert_eq!(row[0], (2 * j + 1, 1.0));
        let sum: f64 = row[1..].iter().map(|e| e.1).sum();
        assert!((sum + 1.0).abs() < 1e-13);
    }
    assert!(!set.update(&u));
}
