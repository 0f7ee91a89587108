//! Surface contact on every element kind: quadratic edges are curved
//! three-node segments whose middle nodes are slave nodes. Node-to-segment
//! on a curved master, a block pressed on a quadratic block, and a disk of
//! quadratic elements dropped on a floor through surface contact with its
//! energy balance closed.

use contact2d::assembly::element_stress_at_centroid;
use contact2d::element::ElementKind;
use contact2d::mesh::Element;
use contact2d::prelude::*;
use contact2d::problem::GEOMETRY_TOLERANCE;

/// A rectangle `[x0, x0 + width] x [y0, y0 + height]` of `nx x ny` cells
/// of `kind` (a triangle kind: two per cell), each node `(s, t)` of the
/// lattice at `map` of its position (the identity for a straight-sided
/// mesh), with the node sets `bottom`, `right`, `top`, `left` (middle
/// nodes included).
pub(crate) fn block(
    kind: ElementKind,
    corner: [f64; 2],
    size: [f64; 2],
    cells: [usize; 2],
    map: impl Fn([f64; 2]) -> [f64; 2],
) -> Mesh {
    let r = kind.order();
    let [nx, ny] = cells;
    let (mx, my) = (r * nx, r * ny);
    let lattice = |i: usize, j: usize| j * (mx + 1) + i;
    let mut elements: Vec<Vec<usize>> = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (i0, j0) = (r * i, r * j);
            let c = [
                lattice(i0, j0),
                lattice(i0 + r, j0),
                lattice(i0 + r, j0 + r),
                lattice(i0, j0 + r),
            ];
            match kind {
                ElementKind::Quadrilateral4 => elements.push(c.to_vec()),
                ElementKind::Triangle3 => {
                    elements.push(vec![c[0], c[1], c[2]]);
                    elements.push(vec![c[0], c[2], c[3]]);
                }
                _ => {
                    let mid = [
                        lattice(i0 + 1, j0),
                        lattice(i0 + 2, j0 + 1),
                        lattice(i0 + 1, j0 + 2),
                        lattice(i0, j0 + 1),
                    ];
                    let centre = lattice(i0 + 1, j0 + 1);
                    let mut nodes = c.to_vec();
                    match kind {
                        ElementKind::Quadrilateral9 => {
                            nodes.extend(mid);
                            nodes.push(centre);
                        }
                        ElementKind::Quadrilateral8 => nodes.extend(mid),
                        _ => {
                            elements.push(vec![c[0], c[1], c[2], mid[0], mid[1], centre]);
                            nodes = vec![c[0], c[2], c[3], centre, mid[2], mid[3]];
                        }
                    }
                    elements.push(nodes);
                }
            }
        }
    }
    let mut number = vec![usize::MAX; (mx + 1) * (my + 1)];
    let mut nodes = Vec::new();
    let mut sets: [Vec<usize>; 4] = Default::default();
    for j in 0..=my {
        for i in 0..=mx {
            let k = lattice(i, j);
            if elements.iter().any(|e| e.contains(&k)) {
                number[k] = nodes.len();
                let (s, t) = (i as f64 / mx as f64, j as f64 / my as f64);
                let [u, v] = map([s, t]);
                nodes.push([corner[0] + size[0] * u, corner[1] + size[1] * v]);
                for (set, on) in sets.iter_mut().zip([j == 0, i == mx, j == my, i == 0]) {
                    if on {
                        set.push(number[k]);
                    }
                }
            }
        }
    }
    let elements = elements
        .into_iter()
        .map(|e| {
            let local: Vec<usize> = e.iter().map(|&k| number[k]).collect();
            Element::new(kind, &local).unwrap()
        })
        .collect();
    let mut mesh = Mesh::from_elements(nodes, elements).unwrap();
    for (name, set) in ["bottom", "right", "top", "left"].into_iter().zip(sets) {
        mesh.add_node_set(name, set).unwrap();
    }
    mesh
}

pub(crate) fn material() -> Material {
    Material::plane_strain(
        Isotropic {
            youngs_modulus: 1.0e7,
            poissons_ratio: 0.3,
            density: 1000.0,
        },
        0.1,
    )
    .unwrap()
}

/// The largest deviation of an element's centroid stress from
/// `(0, -pressure, 0)` relative to `pressure`, over every body.
pub(crate) fn field_error(sim: &Simulation, pressure: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for b in 0..sim.bodies().len() {
        let body = sim.body(b).unwrap();
        let u = sim.body_displacement(b).unwrap();
        let mesh = body.mesh();
        for (e, element) in mesh.elements().iter().enumerate() {
            let coords = mesh.element_coordinates(e).unwrap();
            let ue: Vec<f64> = element
                .nodes()
                .iter()
                .flat_map(|&n| [u[2 * n], u[2 * n + 1]])
                .collect();
            let s =
                element_stress_at_centroid(element.kind(), &coords, body.material(), &ue).unwrap();
            let d = [s[0], s[1] + pressure, s[2]];
            worst = worst.max(d.iter().fold(0.0_f64, |m, x| m.max(x.abs())) / pressure);
        }
    }
    worst
}

/// An upper block of `upper` elements pressed by `pressure` on a lower
/// block of `lower` elements (`[0, 1] x [-0.4, 0]` on rollers, its
/// bottom-left node pinned; the upper `[0, 1] x [0, 0.3]` held in x at its
/// top-left node), solved statically.
pub(crate) fn pressed_blocks(
    upper: (ElementKind, [usize; 2]),
    lower: (ElementKind, [usize; 2]),
    method: SurfaceMethod,
    pressure: f64,
) -> Simulation {
    let identity = |p: [f64; 2]| p;
    let lower_mesh = block(lower.0, [0.0, -0.4], [1.0, 0.4], lower.1, identity);
    let upper_mesh = block(upper.0, [0.0, 0.0], [1.0, 0.3], upper.1, identity);
    let bottom = lower_mesh.node_set("bottom").unwrap().to_vec();
    let top_left = upper_mesh
        .node_set("top")
        .unwrap()
        .iter()
        .copied()
        .find(|&n| upper_mesh.nodes()[n][0] == 0.0)
        .unwrap();
    let mut lower_body =
        Body::new(lower_mesh, material()).with_prescribed_displacement(bottom[0], 0, 0.0);
    for &n in &bottom {
        lower_body = lower_body.with_prescribed_displacement(n, 1, 0.0);
    }
    let upper_body = Body::new(upper_mesh, material())
        .with_prescribed_displacement(top_left, 0, 0.0)
        .with_load(Load::pressure("top", pressure));
    let mut builder = DynamicContactProblem::builder();
    let lower = builder.add_body(lower_body);
    let upper = builder.add_body(upper_body);
    let mut sim = builder
        .surface_contact(
            Surface::node_set(upper, "bottom"),
            Surface::node_set(lower, "top"),
            Friction::frictionless(),
            method,
        )
        .with_time_step(1e-3)
        .build()
        .unwrap();
    sim.solve_static().unwrap();
    sim
}

/// A node of a block of Q9 elements, placed on a curved (bulged) edge of
/// a Q9 master, is on the master curve: its geometric gap is zero to
/// round-off, and so is the gap of a point of the curve between nodes.
#[test]
fn node_to_segment_projects_exactly_onto_a_curved_quadratic_master() {
    // The master's top bulges: y = 0.1 sin(pi x) (its nodes on that
    // curve, its edges the quadratics through them).
    let lower = block(
        ElementKind::Quadrilateral9,
        [0.0, -0.4],
        [1.0, 0.4],
        [3, 1],
        |p| {
            [
                p[0],
                p[1] + 0.25 * p[1] * (std::f64::consts::PI * p[0]).sin(),
            ]
        },
    );
    let top: Vec<[f64; 2]> = lower
        .node_set("top")
        .unwrap()
        .iter()
        .map(|&n| lower.nodes()[n])
        .collect();
    // A slave block whose bottom nodes are points of the master's curved
    // edges: the corners and middles of one curved edge, and points in
    // between on its quadratic interpolation.
    // The middle element's top edge: x = 1/3, 1/2 (its middle), 2/3.
    let edge = [top[2], top[3], top[4]];
    let on_curve = |xi: f64| {
        let n = [
            (1.0 - xi) * (1.0 - 2.0 * xi),
            4.0 * xi * (1.0 - xi),
            xi * (2.0 * xi - 1.0),
        ];
        [
            n[0] * edge[0][0] + n[1] * edge[1][0] + n[2] * edge[2][0],
            n[0] * edge[0][1] + n[1] * edge[1][1] + n[2] * edge[2][1],
        ]
    };
    let xs = [0.1, 0.35, 0.8];
    let bottom: Vec<[f64; 2]> = xs.iter().map(|&xi| on_curve(xi)).collect();
    // A Q9 slave element above those three points.
    let mid = |p: [f64; 2], q: [f64; 2]| [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
    let (top_right, top_left) = ([bottom[2][0], 0.3], [bottom[0][0], 0.3]);
    let top_middle = mid(top_left, top_right);
    let nodes = vec![
        bottom[0],
        bottom[2],
        top_right,
        top_left,
        bottom[1],
        mid(bottom[2], top_right),
        top_middle,
        mid(top_left, bottom[0]),
        mid(bottom[1], top_middle),
    ];
    let element = Element::new(ElementKind::Quadrilateral9, &[0, 1, 2, 3, 4, 5, 6, 7, 8]).unwrap();
    let upper = Mesh::from_elements(nodes, vec![element]).unwrap();
    let mut builder = DynamicContactProblem::builder();
    let lower_id = builder.add_body(Body::new(lower, material()));
    let upper_id = builder.add_body(Body::new(upper, material()));
    let sim = builder
        .surface_contact(
            Surface::nodes(upper_id, [0, 4, 1]),
            Surface::node_set(lower_id, "top"),
            Friction::frictionless(),
            SurfaceMethod::NodeToSegment,
        )
        .with_time_step(1e-3)
        .build()
        .unwrap();
    let contact = sim.contact();
    // One pair per slave node, the middle node included.
    assert_eq!(contact.len(), 3);
    let u = vec![0.0; 2 * (sim.body(0).unwrap().mesh().node_count() + 9)];
    for (j, &xi) in xs.iter().enumerate() {
        let gap = contact.geometric_gap(j, &u).unwrap();
        assert!(gap.abs() < 1e-15, "pair {j}: gap {gap:e}");
        let (point, _, master) = contact.master_point(j).unwrap();
        assert_eq!(point.segment_nodes, 3);
        // The master chain runs right to left along the top: its
        // parameter on that edge is 1 - xi, and the edge is its segment at
        // chain positions 2, 3, 4.
        assert_eq!(point.segment, 2);
        assert!(
            (point.xi - (1.0 - xi)).abs() < 1e-12,
            "pair {j}: xi {} vs {}",
            point.xi,
            1.0 - xi
        );
        let shares: Vec<(usize, f64)> = contact.master_shares(j).unwrap().collect();
        assert_eq!(shares.len(), 3);
        let nodes: Vec<usize> = shares.iter().map(|s| s.0).collect();
        assert_eq!(&master[2..5], &nodes[..]);
        let t = 1.0 - xi;
        let expected = [
            (1.0 - t) * (1.0 - 2.0 * t),
            4.0 * t * (1.0 - t),
            t * (2.0 * t - 1.0),
        ];
        for (share, e) in shares.iter().zip(expected) {
            assert!((share.1 - e).abs() < 1e-11, "{shares:?} vs {expected:?}");
        }
        assert!(contact.gap0()[j].abs() < 1e-15);
    }
}

/// A Q9 block pressed on a Q9 block (non-matching meshes) with
/// node-to-segment rows: every slave node (middles included) is a pair,
/// the contact forces carry the load exactly, and the block is in
/// equilibrium.
#[test]
fn a_quadratic_block_pressed_on_a_quadratic_block_carries_the_load() {
    let pressure = 1.0e5;
    for (upper, lower) in [
        (ElementKind::Quadrilateral9, ElementKind::Quadrilateral9),
        (ElementKind::Triangle6, ElementKind::Quadrilateral8),
        (ElementKind::Triangle3, ElementKind::Quadrilateral9),
        (ElementKind::Quadrilateral9, ElementKind::Quadrilateral4),
    ] {
        let sim = pressed_blocks(
            (upper, [5, 2]),
            (lower, [3, 2]),
            SurfaceMethod::NodeToSegment,
            pressure,
        );
        let slave_nodes = 5 * upper.order() + 1;
        assert_eq!(sim.contact().len(), slave_nodes, "{upper:?} on {lower:?}");
        // The contact's resultant on the slave body (its normals are those
        // of the solved state's rows, converged to the geometry's
        // tolerance) carries the load.
        let resultant = sim.contact_resultant(0).unwrap();
        let total = resultant.force[1].abs();
        let load = pressure * 1.0 * 0.1;
        assert!(
            (total - load).abs() < GEOMETRY_TOLERANCE * load,
            "{upper:?} on {lower:?}: {total} vs {load}"
        );
        assert!((0..slave_nodes).all(|j| sim.contact().is_active(j)));
        // The pairs' contact lengths: the integrals of the slave nodes'
        // shape functions (on a quadratic edge L/6, 2L/3, L/6), summing to
        // the interface's length (stretched by the lateral strain).
        let lengths: Vec<f64> = (0..slave_nodes)
            .map(|j| sim.contact().contact_length(j))
            .collect();
        let total_length: f64 = lengths.iter().sum();
        assert!((total_length - 1.0).abs() < 1e-2, "{lengths:?}");
        if upper.order() == 2 {
            let ratio = lengths[1] / lengths[0];
            assert!((ratio - 4.0).abs() < 1e-6, "{upper:?}: {lengths:?}");
        }
        let field = field_error(&sim, pressure);
        eprintln!("node-to-segment, {upper:?} on {lower:?}: stress field off by {field:.2e}");
    }
}

/// Dynamics through surface contact on quadratic meshes: a disk of
/// second-order triangles (T6, Gmsh) falls onto a block of Q9 elements,
/// both curved-edged surfaces (the disk's lower rim, corners and middles,
/// the slave; the block's top the master), bounces, and closes its energy
/// balance to 1e-9 of the work of gravity. Both methods.
#[test]
fn a_t6_disk_dropped_on_a_q9_block_through_surface_contact_closes_its_energy_balance() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/gmsh/disk_t6.msh");
    for method in [SurfaceMethod::NodeToSegment, SurfaceMethod::Mortar] {
        // Radius 0.05 centred at y = 0.06: lowest point 0.1 mm above the
        // block's top.
        let mut disk = Mesh::from_gmsh(path)
            .unwrap()
            .translated([0.0, -0.0099])
            .unwrap();
        assert_eq!(disk.order(), 2);
        // The rim's corners below the centre: an open chain (its middle
        // nodes are added by the surface).
        let middles: Vec<usize> = disk
            .boundary_edges()
            .iter()
            .filter_map(|&[a, b]| disk.edge_middle(a, b))
            .collect();
        let lower_rim: Vec<usize> = disk
            .node_set("rim")
            .unwrap()
            .iter()
            .copied()
            .filter(|n| !middles.contains(n) && disk.nodes()[*n][1] < 0.035)
            .collect();
        disk.add_node_set("lower_rim", lower_rim).unwrap();
        let floor = block(
            ElementKind::Quadrilateral9,
            [-0.1, -0.02],
            [0.2, 0.02],
            [6, 1],
            |p| p,
        );
        let rubber = Isotropic {
            youngs_modulus: 1e6,
            poissons_ratio: 0.3,
            density: 1000.0,
        };
        let material = Material::plane_strain(rubber, 0.01).unwrap();
        let mut floor_body = Body::new(floor.clone(), material);
        for &n in floor.node_set("bottom").unwrap() {
            floor_body = floor_body
                .with_prescribed_displacement(n, 0, 0.0)
                .with_prescribed_displacement(n, 1, 0.0);
        }
        let mut builder = DynamicContactProblem::builder();
        let floor_id = builder.add_body(floor_body);
        let disk_id = builder.add_body(Body::new(disk, material).with_gravity([0.0, -9.81]));
        let mut simulation = builder
            .surface_contact(
                Surface::node_set(disk_id, "lower_rim"),
                Surface::node_set(floor_id, "top"),
                Friction::coulomb(0.3).unwrap(),
                method,
            )
            .with_time_step(2e-4)
            .build()
            .unwrap();
        let mut worst: f64 = 0.0;
        let mut touched = false;
        simulation
            .run_until(0.03, |s| {
                let force: f64 = s.last_step().contact.normal_force.iter().sum();
                touched |= force > 0.0;
                let e = s.energies();
                worst =
                    worst.max(e.residual().abs() / e.external_work.abs().max(f64::MIN_POSITIVE));
            })
            .unwrap();
        assert!(touched, "{method:?}: the disk never reached the block");
        eprintln!("T6 disk on a Q9 block, {method:?}: energy balance within {worst:.2e}");
        assert!(
            worst < 1e-9,
            "{method:?}: energy balance error {worst:e} of the work of gravity"
        );
    }
}

/// Rigid obstacles and node-to-node pairs on every kind: a block of each
/// kind pressed on a rigid floor, and on a block of its kind through the
/// coincident nodes of their interface (middle nodes included), carries
/// the load in a static solve.
#[test]
fn rigid_obstacles_and_node_to_node_pairs_work_on_every_kind() {
    let pressure = 1.0e5;
    let load = pressure * 1.0 * 0.1;
    for kind in [
        ElementKind::Triangle3,
        ElementKind::Quadrilateral4,
        ElementKind::Triangle6,
        ElementKind::Quadrilateral8,
        ElementKind::Quadrilateral9,
    ] {
        let upper = block(kind, [0.0, 0.0], [1.0, 0.3], [4, 2], |p| p);
        let top_left = upper.closest_node([0.0, 0.3]);
        let bottom = upper.node_set("bottom").unwrap().to_vec();
        assert_eq!(bottom.len(), 4 * kind.order() + 1);
        let pressed = Body::new(upper.clone(), material())
            .with_prescribed_displacement(top_left, 0, 0.0)
            .with_load(Load::pressure("top", pressure));
        // On a rigid floor.
        let mut sim = DynamicContactProblem::builder()
            .body(pressed.clone())
            .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, bottom, 0.0)
            .with_time_step(1e-3)
            .build()
            .unwrap();
        sim.solve_static().unwrap();
        let total: f64 = sim.last_step().contact.normal_force.iter().sum();
        assert!(
            (total - load).abs() < 1e-9 * load,
            "{kind:?} on a floor: {total}"
        );
        // The uniform stress, exactly: the floor's nodal forces are the
        // consistent ones.
        let field = field_error(&sim, pressure);
        assert!(field < 1e-8, "{kind:?} on a floor: stress off by {field:e}");
        // On a block of its kind, node to node.
        let lower = block(kind, [0.0, -0.3], [1.0, 0.3], [4, 2], |p| p);
        let mut lower_body = Body::new(lower.clone(), material());
        for &n in lower.node_set("bottom").unwrap() {
            lower_body = lower_body
                .with_prescribed_displacement(n, 0, 0.0)
                .with_prescribed_displacement(n, 1, 0.0);
        }
        let mut builder = DynamicContactProblem::builder();
        let upper_id = builder.add_body(pressed);
        let lower_id = builder.add_body(lower_body);
        let mut sim = builder
            .coincident_nodes(upper_id, lower_id, [0.0, 1.0], 0.0)
            .with_time_step(1e-3)
            .build()
            .unwrap();
        assert_eq!(sim.contact().len(), 4 * kind.order() + 1, "{kind:?}");
        sim.solve_static().unwrap();
        let total: f64 = sim.last_step().contact.normal_force.iter().sum();
        assert!(
            (total - load).abs() < 1e-9 * load,
            "{kind:?} node to node: {total}"
        );
    }
}

use crate::hertz::model as hertz_model;

const MORTAR_BLOCK: hertz_model::Foundation = hertz_model::Foundation::ElasticBlock {
    method: SurfaceMethod::Mortar,
    ratio: 1.3,
};

/// The table of `docs/validation.md` ("Hertz on quadratic meshes"): `cargo
/// test --release --test dynamics hertz_quadratic_table -- --ignored
/// --nocapture`.
#[test]
#[ignore]
fn hertz_quadratic_table() {
    use hertz_model::{solve_of, Elements};
    for (elements, sizes) in [
        (Elements::Q4, &[3usize, 4, 5, 6][..]),
        (Elements::Q4Graded { growth: 1.5 }, &[3, 4, 5, 6][..]),
        (Elements::Q9 { growth: 1.1 }, &[2, 3, 4][..]),
        (Elements::Q9 { growth: 1.5 }, &[2, 3, 4][..]),
    ] {
        for &n in sizes {
            match solve_of(n, MORTAR_BLOCK, 0.0, elements) {
                Ok(r) => println!(
                    "hertz mortar {elements:?} n={n}: {} DOFs, a {:.3} %, p0 {:.3} %, balance {:.2e}",
                    r.dofs,
                    100.0 * r.error_a,
                    100.0 * r.error_p0,
                    r.force_balance - 1.0
                ),
                Err(e) => println!("hertz mortar {elements:?} n={n}: {e}"),
            }
        }
    }
}

/// Hertz on quadratic meshes: the cylinder of Q9 elements (curved edges,
/// the arc's middle nodes on the arc) on a Q9 block, mortar contact, static
/// solve: within 1 % of Hertz's a and p0 at 4 elements on the half-width
/// (measured 0.12 % and 0.20 %, 2624 DOFs with the far field graded by
/// 1.5). The Q4 model on the same grading reaches 1 % at n = 5 with 936
/// DOFs (`docs/validation.md`, "Hertz on quadratic meshes": the contact
/// edge's square-root pressure, not the element order, limits the
/// accuracy, so Q9 does not need fewer DOFs here).
#[test]
fn hertz_on_q9_meshes_within_one_percent() {
    use hertz_model::{solve_of, Elements};
    let q9 = solve_of(4, MORTAR_BLOCK, 0.0, Elements::Q9 { growth: 1.5 }).unwrap();
    assert!(
        // Read on the solved state's rows: to the geometry's tolerance.
        (q9.force_balance - 1.0).abs() < GEOMETRY_TOLERANCE,
        "{}",
        q9.force_balance
    );
    assert!(q9.error_a < 0.01 && q9.error_p0 < 0.01, "{q9:?}");
    // A master node whose projection onto a curved slave segment stalled
    // at round-off above Newton's tolerance left a middle node without a
    // row inside the contact zone, and the static solve with it (at n = 8).
    let q9_fine = solve_of(8, MORTAR_BLOCK, 0.0, Elements::Q9 { growth: 1.5 }).unwrap();
    assert!(
        q9_fine.error_a < 0.01 && q9_fine.error_p0 < 0.01,
        "{q9_fine:?}"
    );
    let q4 = solve_of(5, MORTAR_BLOCK, 0.0, Elements::Q4Graded { growth: 1.5 }).unwrap();
    assert!(q4.error_a < 0.01 && q4.error_p0 < 0.01, "{q4:?}");
    println!(
        "hertz mortar Q9 n=4: {} DOFs, a {:.3} %, p0 {:.3} %; Q4 n=5: {} DOFs, a {:.3} %, p0 {:.3} %",
        q9.dofs,
        100.0 * q9.error_a,
        100.0 * q9.error_p0,
        q4.dofs,
        100.0 * q4.error_a,
        100.0 * q4.error_p0
    );
}
