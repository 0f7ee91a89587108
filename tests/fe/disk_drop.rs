//! Dynamics on a triangle mesh: a disk meshed by Gmsh with its default
//! (linear triangle) elements falls onto a rigid floor, bounces and
//! closes its energy balance.

use contact2d::element::ElementKind;
use contact2d::prelude::*;

#[test]
fn a_triangle_mesh_disk_dropped_on_a_floor_closes_its_energy_balance() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/gmsh/disk_msh41.msh"
    );
    // Radius 0.05 centred at y = 0.06: lowest point 0.1 mm above the floor.
    let mesh = Mesh::from_gmsh(path)
        .unwrap()
        .translated([0.0, -0.0099])
        .unwrap();
    let rim = mesh.node_set("rim").unwrap().to_vec();
    let rubber = Isotropic {
        youngs_modulus: 1e6,
        poissons_ratio: 0.3,
        density: 1000.0,
    };
    let material = Material::plane_strain(rubber, 0.01).unwrap();
    let body = Body::new(mesh, material).with_gravity([0.0, -9.81]);
    let mut simulation = DynamicContactProblem::builder()
        .body(body)
        .rigid_obstacle(
            Obstacle::floor(0.0).unwrap(),
            0,
            rim,
            Friction::coulomb(0.3).unwrap(),
        )
        .with_time_step(2e-4)
        .build()
        .unwrap();
    let mut worst: f64 = 0.0;
    let mut touched = false;
    simulation
        .run_until(0.04, |s| {
            let force: f64 = s.last_step().contact.normal_force.iter().sum();
            touched |= force > 0.0;
            // Every work term, the default integrator's damping included.
            let e = s.energies();
            worst = worst.max(e.residual().abs() / e.external_work.abs().max(f64::MIN_POSITIVE));
        })
        .unwrap();
    assert!(touched, "the disk never reached the floor");
    assert!(
        worst < 1e-9,
        "energy balance error {worst:e} of the work of gravity"
    );
}

/// The DataArray named `name` of a `.vtu` file, as numbers.
fn vtu_array(text: &str, name: &str) -> Vec<f64> {
    let start = text.find(&format!("Name=\"{name}\"")).unwrap();
    let body_start = start + text[start..].find('>').unwrap() + 1;
    let body_end = body_start + text[body_start..].find("</DataArray>").unwrap();
    text[body_start..body_end]
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect()
}

#[test]
fn vtk_cells_have_the_types_of_their_kinds() {
    use contact2d::output::VtkSeries;
    let dir = std::env::temp_dir().join(format!("contact2d-kinds-vtk-{}", std::process::id()));
    for (file, kinds) in [
        ("disk_msh41", &[ElementKind::Triangle3][..]),
        (
            "plate_t6_q9",
            &[ElementKind::Triangle6, ElementKind::Quadrilateral9],
        ),
        ("plate_q8", &[ElementKind::Quadrilateral8]),
        (
            "plate_t3_q4",
            &[ElementKind::Triangle3, ElementKind::Quadrilateral4],
        ),
    ] {
        let path = format!("{}/tests/data/gmsh/{file}.msh", env!("CARGO_MANIFEST_DIR"));
        let mesh = Mesh::from_gmsh(path)
            .unwrap()
            .translated([0.0, 1e-3])
            .unwrap();
        let bottom: Vec<usize> = mesh
            .boundary_nodes()
            .into_iter()
            .filter(|&n| mesh.nodes()[n][1] < 0.0111)
            .collect();
        let elements = mesh.elements().to_vec();
        let rubber = Isotropic {
            youngs_modulus: 1e6,
            poissons_ratio: 0.3,
            density: 1000.0,
        };
        let body = Body::new(mesh, Material::plane_strain(rubber, 0.01).unwrap());
        let mut simulation = DynamicContactProblem::builder()
            .body(body)
            .rigid_obstacle(
                Obstacle::floor(0.0).unwrap(),
                0,
                bottom,
                Friction::coulomb(0.3).unwrap(),
            )
            .with_time_step(1e-4)
            .build()
            .unwrap();
        simulation.step().unwrap();
        let mut series = VtkSeries::new(&dir, file)
            .unwrap()
            .with_encoding(contact2d::output::VtkEncoding::Ascii);
        let text = std::fs::read_to_string(series.write(&simulation).unwrap()).unwrap();
        let types = vtu_array(&text, "types");
        let offsets = vtu_array(&text, "offsets");
        let mut end = 0;
        for ((element, &t), &offset) in elements.iter().zip(&types).zip(&offsets) {
            assert!(kinds.contains(&element.kind()), "{file}");
            assert_eq!(t as u8, element.kind().vtk_cell_type(), "{file}");
            end += element.nodes().len();
            assert_eq!(offset as usize, end, "{file}");
        }
        assert_eq!(types.len(), elements.len());
        let sxx = vtu_array(&text, "sigma_xx");
        assert!(sxx.iter().all(|s| s.is_finite()), "{file}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
