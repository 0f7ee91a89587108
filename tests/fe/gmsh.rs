//! Gmsh import against meshes made by the real Gmsh (4.15.2, files and
//! `.geo` scripts in `tests/data/gmsh/`), and mesh transforms of them.

use contact2d::element::ElementKind;
use contact2d::mesh::{GmshError, Mesh, MeshError};

/// The path of a test mesh.
fn mesh_path(name: &str) -> String {
    format!("{}/tests/data/gmsh/{name}.msh", env!("CARGO_MANIFEST_DIR"))
}

fn read(name: &str) -> Mesh {
    Mesh::from_gmsh(mesh_path(name)).unwrap()
}

fn bytes(name: &str) -> Vec<u8> {
    std::fs::read(mesh_path(name)).unwrap()
}

/// Twice the signed area of the corner polygon of element `e` (positive
/// counter-clockwise; the element's area if its edges are straight).
fn twice_area(mesh: &Mesh, e: usize) -> f64 {
    let p = mesh.element_coordinates(e).unwrap();
    let n = mesh.elements()[e].corners().len();
    (0..n)
        .map(|a| p[a][0] * p[(a + 1) % n][1] - p[(a + 1) % n][0] * p[a][1])
        .sum()
}

fn area(mesh: &Mesh) -> f64 {
    0.5 * (0..mesh.element_count())
        .map(|e| twice_area(mesh, e))
        .sum::<f64>()
}

/// Every corner of every element turns left.
fn all_counter_clockwise(mesh: &Mesh) -> bool {
    (0..mesh.element_count()).all(|e| {
        let p = mesh.element_coordinates(e).unwrap();
        let n = mesh.elements()[e].corners().len();
        (0..n).all(|a| {
            let (o, q, r) = (p[a], p[(a + 1) % n], p[(a + 2) % n]);
            (q[0] - o[0]) * (r[1] - q[1]) - (q[1] - o[1]) * (r[0] - q[0]) > 0.0
        })
    })
}

/// The edges follow one another and are all boundary edges of the mesh, in
/// its counter-clockwise orientation.
fn is_boundary_chain(mesh: &Mesh, edges: &[[usize; 2]]) -> bool {
    let boundary = mesh.boundary_edges();
    edges.windows(2).all(|w| w[0][1] == w[1][0]) && edges.iter().all(|e| boundary.contains(e))
}

/// The same nodes up to the 16 digits of an ASCII file.
fn same_nodes(a: &Mesh, b: &Mesh) -> bool {
    a.node_count() == b.node_count()
        && a.nodes().iter().zip(b.nodes()).all(|(p, q)| {
            (p[0] - q[0]).abs() <= 1e-15 * p[0].abs().max(1.0)
                && (p[1] - q[1]).abs() <= 1e-15 * p[1].abs().max(1.0)
        })
}

fn gmsh_error(result: Result<Mesh, MeshError>) -> GmshError {
    match result {
        Err(MeshError::Gmsh(e)) => e,
        other => panic!("expected a Gmsh error, got {other:?}"),
    }
}

#[test]
fn rectangle_counts_area_and_orientation() {
    let mesh = read("rectangle");
    assert_eq!(mesh.node_count(), 56);
    assert_eq!(mesh.element_count(), 43);
    assert!((area(&mesh) - 2.0).abs() < 1e-13);
    assert!(all_counter_clockwise(&mesh));
    assert_eq!(mesh.structured_size(), None);
    // The file's first node (Gmsh tag 1, point (0, 0)) is node 0.
    assert_eq!(mesh.nodes()[0], [0.0, 0.0]);
}

#[test]
fn rectangle_physical_groups() {
    let mesh = read("rectangle");
    let names: Vec<&str> = mesh.node_set_names().collect();
    assert_eq!(
        names,
        ["body", "bottom", "corner", "physical curve 7", "top"]
    );
    let edge_names: Vec<&str> = mesh.edge_set_names().collect();
    assert_eq!(edge_names, ["bottom", "physical curve 7", "top"]);
    let p = mesh.nodes();
    let on = |test: &dyn Fn([f64; 2]) -> bool| -> Vec<usize> {
        (0..mesh.node_count()).filter(|&n| test(p[n])).collect()
    };
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;

    // Each curve's node set: exactly the nodes on that side, ordered
    // counter-clockwise around the body.
    let bottom = mesh.node_set("bottom").unwrap();
    let mut sorted = bottom.to_vec();
    sorted.sort_unstable();
    assert_eq!(sorted, on(&|q| close(q[1], 0.0)));
    assert_eq!(bottom.len(), 9);
    assert!(bottom.windows(2).all(|w| p[w[0]][0] < p[w[1]][0]));
    let top = mesh.node_set("top").unwrap();
    assert_eq!(top.len(), 9);
    assert!(top.iter().all(|&n| close(p[n][1], 1.0)));
    assert!(top.windows(2).all(|w| p[w[0]][0] > p[w[1]][0]));
    let left = mesh.node_set("physical curve 7").unwrap();
    assert_eq!(left.len(), on(&|q| close(q[0], 0.0)).len());
    assert!(left.windows(2).all(|w| p[w[0]][1] > p[w[1]][1]));
    assert_eq!(mesh.node_set("corner"), Some(&[0][..]));
    assert_eq!(mesh.node_set("body").unwrap(), (0..56).collect::<Vec<_>>());

    // Edge sets: ordered chains of boundary edges, body on the left, whose
    // nodes are the node sets'.
    for name in edge_names {
        let edges = mesh.edge_set(name).unwrap();
        assert!(is_boundary_chain(&mesh, edges), "{name}");
        let mut chain = vec![edges[0][0]];
        chain.extend(edges.iter().map(|e| e[1]));
        assert_eq!(mesh.node_set(name).unwrap(), chain);
    }
    let length: f64 = mesh
        .edge_set("bottom")
        .unwrap()
        .iter()
        .map(|&[a, b]| (p[b][0] - p[a][0]).hypot(p[b][1] - p[a][1]))
        .sum();
    assert!((length - 2.0).abs() < 1e-12);
}

#[test]
fn ascii_and_binary_give_the_same_mesh() {
    let ascii = read("rectangle");
    let binary = read("rectangle_binary");
    // Gmsh writes ASCII coordinates with 16 significant digits, binary ones
    // exactly: they agree to that precision.
    assert_eq!(ascii.node_count(), binary.node_count());
    for (p, q) in ascii.nodes().iter().zip(binary.nodes()) {
        for k in 0..2 {
            assert!((p[k] - q[k]).abs() <= 1e-15 * q[k].abs(), "{p:?} {q:?}");
        }
    }
    assert_eq!(ascii.elements(), binary.elements());
    assert!(ascii.node_set_names().eq(binary.node_set_names()));
    for name in ascii.node_set_names() {
        assert_eq!(ascii.node_set(name), binary.node_set(name));
    }
    assert!(ascii.edge_set_names().eq(binary.edge_set_names()));
    for name in ascii.edge_set_names() {
        assert_eq!(ascii.edge_set(name), binary.edge_set(name));
    }
    // From memory as from the file.
    let memory = Mesh::from_gmsh_bytes(&bytes("rectangle_binary")).unwrap();
    assert_eq!(memory.nodes(), binary.nodes());
}

#[test]
fn half_disk_is_reoriented_and_its_arcs_are_one_chain() {
    // Gmsh numbered these quadrilaterals clockwise (the curve loop is).
    let mesh = read("half_disk");
    assert_eq!(mesh.node_count(), 297);
    assert_eq!(mesh.element_count(), 264);
    assert!(all_counter_clockwise(&mesh));
    // An inscribed polygon: a little less than pi / 2.
    let half_disk = std::f64::consts::FRAC_PI_2;
    let a = area(&mesh);
    assert!(a < half_disk && a > half_disk * (1.0 - 2e-3), "{a}");

    let p = mesh.nodes();
    let contact = mesh.edge_set("contact").unwrap();
    assert!(is_boundary_chain(&mesh, contact));
    // Counter-clockwise around the body: from (-1, 0) down to (1, 0).
    assert_eq!(p[contact[0][0]], [-1.0, 0.0]);
    assert_eq!(p[contact[contact.len() - 1][1]], [1.0, 0.0]);
    let on_circle = |n: usize| (p[n][0].hypot(p[n][1]) - 1.0).abs() < 1e-12;
    let nodes = mesh.node_set("contact").unwrap();
    assert_eq!(nodes.len(), contact.len() + 1);
    assert!(nodes.iter().all(|&n| on_circle(n)));
    assert_eq!(
        nodes.len(),
        (0..mesh.node_count()).filter(|&n| on_circle(n)).count()
    );
    let top = mesh.edge_set("top").unwrap();
    assert!(is_boundary_chain(&mesh, top));
    assert!(top.iter().flatten().all(|&n| p[n][1] == 0.0));
    assert_eq!(mesh.node_set("cylinder").unwrap().len(), 297);
}

#[test]
fn clockwise_square_and_unused_node() {
    // The file has 31 nodes; one (a free point) is used by no quadrilateral.
    let text = String::from_utf8(bytes("clockwise")).unwrap();
    assert!(text.contains("\n10 31 1 31\n"));
    let mesh = read("clockwise");
    assert_eq!(mesh.node_count(), 30);
    assert_eq!(mesh.element_count(), 21);
    assert!(mesh.nodes().iter().all(|q| q[1] <= 1.0));
    assert!((area(&mesh) - 1.0).abs() < 1e-14);
    assert!(all_counter_clockwise(&mesh));
    let bottom = mesh.edge_set("bottom").unwrap();
    assert!(is_boundary_chain(&mesh, bottom));
    assert!(bottom
        .windows(2)
        .all(|w| mesh.nodes()[w[0][0]][0] < mesh.nodes()[w[1][0]][0]));
}

#[test]
fn triangles_and_second_order_meshes_are_read() {
    let triangles = read("triangles");
    assert_eq!(triangles.element_count(), 14);
    assert!(triangles
        .elements()
        .iter()
        .all(|e| e.kind() == ElementKind::Triangle3));
    assert!((area(&triangles) - 1.0).abs() < 1e-12);
    assert!(all_counter_clockwise(&triangles));
    // A recombined second-order mesh: its boundary lines are 3-node lines
    // (type 8), which are read for the physical groups, not refused.
    let quad9 = read("quad9");
    assert_eq!(quad9.element_count(), 6);
    assert!(quad9
        .elements()
        .iter()
        .all(|e| e.kind() == ElementKind::Quadrilateral9));
    assert!((area(&quad9) - 1.0).abs() < 1e-12);
    assert!(all_counter_clockwise(&quad9));
}

#[test]
fn every_msh_version_ascii_and_binary_reads_the_same_disk() {
    let reference = read("disk_msh41");
    assert!(reference
        .elements()
        .iter()
        .all(|e| e.kind() == ElementKind::Triangle3));
    let rim = reference.edge_set("rim").unwrap();
    assert!(is_boundary_chain(&reference, rim));
    assert_eq!(rim.len(), reference.boundary_edges().len());
    assert_eq!(rim.first().unwrap()[0], rim.last().unwrap()[1]);
    // The inscribed polygon of the circle of radius 0.05.
    let polygon =
        0.5 * rim.len() as f64 * 0.05f64.powi(2) * (std::f64::consts::TAU / rim.len() as f64).sin();
    assert!(
        (area(&reference) - polygon).abs() < 1e-6 * polygon,
        "{}",
        area(&reference)
    );
    for name in [
        "disk_msh41_binary",
        "disk_msh40",
        "disk_msh40_binary",
        "disk_msh22",
        "disk_msh22_binary",
    ] {
        let mesh = read(name);
        assert!(same_nodes(&mesh, &reference), "{name}");
        assert_eq!(mesh.elements(), reference.elements(), "{name}");
        for set in ["rim", "disk"] {
            assert_eq!(mesh.node_set(set), reference.node_set(set), "{name} {set}");
        }
        assert_eq!(mesh.edge_set("rim"), Some(rim), "{name}");
    }
}

#[test]
fn quadratic_and_mixed_meshes_are_read_with_their_middle_nodes_in_the_groups() {
    use ElementKind::*;
    for (name, kinds) in [
        ("plate_t6", &[Triangle6][..]),
        ("plate_q9", &[Quadrilateral9]),
        ("plate_q8", &[Quadrilateral8]),
        ("plate_t3_q4", &[Triangle3, Quadrilateral4]),
        ("plate_t6_q9", &[Triangle6, Quadrilateral9]),
        ("plate_t6_msh22_binary", &[Triangle6]),
    ] {
        let mesh = read(name);
        let mut found: Vec<ElementKind> = mesh.elements().iter().map(|e| e.kind()).collect();
        found.sort();
        found.dedup();
        assert_eq!(found, kinds, "{name}");
        assert!((area(&mesh) - 2.0).abs() < 1e-12, "{name}");
        assert!(all_counter_clockwise(&mesh), "{name}");
        let bottom = mesh.edge_set("bottom").unwrap();
        assert!(is_boundary_chain(&mesh, bottom), "{name}");
        // The node set runs along the edge, middle nodes between the ends.
        let nodes = mesh.node_set("bottom").unwrap();
        assert_eq!(nodes.len(), mesh.order() * bottom.len() + 1, "{name}");
        assert!(nodes.iter().all(|&n| mesh.nodes()[n][1] == 0.0), "{name}");
        assert!(
            nodes
                .windows(2)
                .all(|w| mesh.nodes()[w[0]][0] < mesh.nodes()[w[1]][0]),
            "{name}"
        );
    }
    let ascii = read("plate_t6");
    let binary = read("plate_t6_msh22_binary");
    assert!(same_nodes(&ascii, &binary));
    assert_eq!(ascii.elements(), binary.elements());
}

#[test]
fn third_order_elements_are_refused_with_a_recipe() {
    let e = gmsh_error(Mesh::from_gmsh(mesh_path("plate_t10")));
    let GmshError::UnsupportedElements {
        name, gmsh_type, ..
    } = e.clone()
    else {
        panic!("{e:?}");
    };
    assert_eq!((name, gmsh_type), ("10-node third-order triangle", 21));
    let message = e.to_string();
    for recipe in [
        "10-node third-order triangle",
        "3- and 6-node triangles and 4-, 8- and 9-node quadrilaterals",
        "Mesh.ElementOrder = 1;",
        "-order 1",
        "gmsh.model.mesh.setOrder(1)",
    ] {
        assert!(message.contains(recipe), "{recipe} not in: {message}");
    }
}

/// A one-square ASCII file; `z` is the last node's z and `extra` goes into
/// the `$Elements` section as a second block.
fn square(z: &str, points: &str) -> String {
    format!(
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n\
         $PhysicalNames\n1\n0 1 \"far point\"\n$EndPhysicalNames\n\
         $Entities\n1 0 1 0\n9 5 5 0 1 1\n1 0 0 0 1 1 0 0 0\n$EndEntities\n\
         $Nodes\n2 5 1 5\n2 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n1 1 0\n0 1 {z}\n\
         0 9 0 1\n5\n5 5 0\n$EndNodes\n\
         $Elements\n2 2 1 2\n2 1 3 1\n1 1 2 3 4\n{points}$EndElements\n"
    )
}

#[test]
fn hand_written_files() {
    // The unused node 5 is dropped; the physical point on it is refused.
    let ok = square("0", "0 0 15 0\n");
    let mesh = Mesh::from_gmsh_bytes(ok.as_bytes()).unwrap();
    assert_eq!(mesh.node_count(), 4);
    assert_eq!(mesh.elements(), [[0, 1, 2, 3]]);
    let grouped = square("0", "0 9 15 1\n2 5\n");
    assert_eq!(
        gmsh_error(Mesh::from_gmsh_bytes(grouped.as_bytes())),
        GmshError::GroupOutsideMesh {
            group: "far point".into(),
            node_tag: 5
        }
    );
    let lifted = square("0.5", "0 0 15 0\n");
    assert!(matches!(
        gmsh_error(Mesh::from_gmsh_bytes(lifted.as_bytes())),
        GmshError::ThreeDimensional { .. }
    ));
    let old = ok.replace("4.1 0 8", "3.0 0 8");
    assert_eq!(
        gmsh_error(Mesh::from_gmsh_bytes(old.as_bytes())),
        GmshError::UnsupportedVersion {
            version: "3.0".into()
        }
    );
    let no_quads = ok.replace("2 1 3 1\n1 1 2 3 4\n", "2 1 1 1\n1 1 2\n");
    assert_eq!(
        gmsh_error(Mesh::from_gmsh_bytes(no_quads.as_bytes())),
        GmshError::NoSurfaceElements
    );
    let missing = gmsh_error(Mesh::from_gmsh(mesh_path("no such file")));
    assert!(matches!(missing, GmshError::Io { .. }));
    assert!(missing.to_string().contains("no such file.msh"));
    // A quadrilateral collapsed to a segment is a mesh error.
    let flat = ok.replace("1 1 0\n0 1 0\n", "2 0 0\n3 0 0\n");
    assert!(matches!(
        Mesh::from_gmsh_bytes(flat.as_bytes()),
        Err(MeshError::InvertedElement { .. })
    ));
}

#[test]
fn truncated_or_corrupted_files_are_errors_not_panics() {
    for name in ["rectangle", "rectangle_binary"] {
        let data = bytes(name);
        // Every prefix short of the last line's end is malformed.
        for len in 0..data.len() - 1 {
            assert!(
                Mesh::from_gmsh_bytes(&data[..len]).is_err(),
                "{name} cut at {len}"
            );
        }
        // Changed bytes give a mesh or an error, never a panic.
        let mut corrupted = data.clone();
        for at in (0..data.len()).step_by(3) {
            for value in [b'9', b'-', b' ', 0xff, 0x00] {
                corrupted[at] = value;
                let _ = Mesh::from_gmsh_bytes(&corrupted);
            }
            corrupted[at] = data[at];
        }
    }
}

#[test]
fn transforms_of_an_imported_mesh() {
    let mesh = read("half_disk");
    let a = area(&mesh);
    let moved = mesh
        .rotated(0.3, [0.0, 0.0])
        .unwrap()
        .translated([0.0, 1.0])
        .unwrap();
    assert!((area(&moved) - a).abs() < 1e-13);
    assert_eq!(moved.edge_set("contact"), mesh.edge_set("contact"));
    assert_eq!(moved.node_set("top"), mesh.node_set("top"));
    let image = mesh.mirrored([0.0, 0.0], [1.0, 0.0]).unwrap();
    assert!(all_counter_clockwise(&image));
    assert!((area(&image) - a).abs() < 1e-13);
    assert!(is_boundary_chain(
        &image,
        image.edge_set("contact").unwrap()
    ));
}

/// The refusals name what the file has: every surface element type with
/// its count beside the one refused, both orders of a mixed-order mesh,
/// and the version a malformed file was read as (Gmsh writes "4" for 4.0).
#[test]
fn refusals_name_what_the_file_has() {
    // A quadrilateral and a third-order incomplete triangle.
    let cubic = square("0", "2 1 20 1\n2 1 2 3 4 1 2 3 4 1\n");
    let e = gmsh_error(Mesh::from_gmsh_bytes(cubic.as_bytes()));
    let GmshError::UnsupportedElements {
        name, count, found, ..
    } = e.clone()
    else {
        panic!("{e:?}");
    };
    assert_eq!((name, count), ("9-node third-order incomplete triangle", 1));
    assert_eq!(
        found,
        "1 4-node quadrilateral and 1 9-node third-order incomplete triangle"
    );
    assert!(e.to_string().contains(&found), "{e}");
    // A quadrilateral and a second-order triangle.
    let mixed = square("0", "2 1 9 1\n2 1 2 3 1 2 3\n");
    let e = gmsh_error(Mesh::from_gmsh_bytes(mixed.as_bytes()));
    assert_eq!(
        e,
        GmshError::MixedOrders {
            found: "1 4-node quadrilateral and 1 6-node second-order triangle".into()
        }
    );
    let message = e.to_string();
    for part in [
        "mixes element orders",
        "1 4-node quadrilateral and 1 6-node second-order triangle",
        "Mesh.ElementOrder",
    ] {
        assert!(message.contains(part), "{part} not in: {message}");
    }
    // The T10 plate: its count in the list.
    let e = gmsh_error(Mesh::from_gmsh(mesh_path("plate_t10")));
    let GmshError::UnsupportedElements { count, found, .. } = e else {
        panic!("{e:?}");
    };
    assert_eq!(found, format!("{count} 10-node third-order triangles"));
    // MSH 4.0 (header "4") and 2.2, truncated inside $Nodes.
    for (name, version) in [("disk_msh40", "4.0"), ("disk_msh22", "2.2")] {
        let data = bytes(name);
        let text = String::from_utf8(data).unwrap();
        let cut = text.find("$EndNodes").unwrap();
        let e = gmsh_error(Mesh::from_gmsh_bytes(&text.as_bytes()[..cut - 10]));
        assert!(matches!(e, GmshError::Malformed { .. }), "{e:?}");
        let read_as = format!("read as MSH {version} ASCII");
        assert!(e.to_string().contains(&read_as), "{name}: {e}");
    }
    let binary = gmsh_error(Mesh::from_gmsh_bytes(&bytes("disk_msh40_binary")[..2000]));
    assert!(
        binary.to_string().contains("read as MSH 4.0 binary"),
        "{binary}"
    );
}

/// `examples/data/half_disk_triangles.msh`, Gmsh's default mesh of the half
/// disk for `gmsh_drop --mesh`: linear triangles only, with the example's
/// node sets, the flat side on y = 0 and the arc down to y = -1.
#[test]
fn gmsh_default_half_disk_is_a_triangle_mesh_with_the_examples_sets() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/data/half_disk_triangles.msh"
    );
    let mesh = Mesh::from_gmsh(path).unwrap();
    assert!(mesh
        .elements()
        .iter()
        .all(|e| e.kind() == ElementKind::Triangle3));
    assert!(all_counter_clockwise(&mesh));
    for n in mesh.node_set("top").unwrap() {
        assert!(mesh.nodes()[*n][1].abs() < 1e-12);
    }
    let arc = mesh.node_set("contact").unwrap();
    for n in arc {
        let [x, y] = mesh.nodes()[*n];
        assert!((x.hypot(y) - 1.0).abs() < 1e-9 && y <= 1e-12);
    }
    let lowest = mesh.nodes().iter().map(|p| p[1]).fold(f64::MAX, f64::min);
    assert!((lowest + 1.0).abs() < 1e-12);
    // The half disk's area less the polygon's sagitta segments.
    let area = area(&mesh);
    assert!(area < 0.5 * std::f64::consts::PI && area > 0.99 * 0.5 * std::f64::consts::PI);
}
