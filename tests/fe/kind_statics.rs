//! The static solve on meshes of every kind: a plate of Gmsh elements (T6,
//! Q8, Q9, T3 + Q4, T6 + Q9) resting on a rigid floor under gravity
//! carries its weight, the floor reaction balancing it.

use contact2d::prelude::*;

#[test]
fn plates_of_every_kind_rest_on_a_floor_in_equilibrium() {
    let (rho, g, thickness) = (1000.0, 9.81, 0.01);
    for file in [
        "plate_t6",
        "plate_q8",
        "plate_q9",
        "plate_t3_q4",
        "plate_t6_q9",
    ] {
        let path = format!("{}/tests/data/gmsh/{file}.msh", env!("CARGO_MANIFEST_DIR"));
        let mut mesh = Mesh::from_gmsh(path).unwrap();
        let lowest = mesh.nodes().iter().fold(f64::INFINITY, |m, p| m.min(p[1]));
        mesh = mesh.translated([0.0, -lowest]).unwrap();
        let bottom: Vec<usize> = mesh
            .boundary_nodes()
            .into_iter()
            .filter(|&n| mesh.nodes()[n][1] < 1e-9)
            .collect();
        let area: f64 = (0..mesh.element_count())
            .map(|e| {
                let p = mesh.element_coordinates(e).unwrap();
                let n = mesh.elements()[e].corners().len();
                0.5 * (0..n)
                    .map(|a| p[a][0] * p[(a + 1) % n][1] - p[(a + 1) % n][0] * p[a][1])
                    .sum::<f64>()
            })
            .sum();
        let rubber = Isotropic {
            youngs_modulus: 1e6,
            poissons_ratio: 0.3,
            density: rho,
        };
        let body = Body::new(mesh, Material::plane_strain(rubber, thickness).unwrap())
            .with_gravity([0.0, -g]);
        let mut simulation = DynamicContactProblem::builder()
            .body(body)
            .rigid_obstacle(
                Obstacle::floor(0.0).unwrap(),
                0,
                bottom,
                Friction::coulomb(0.8).unwrap(),
            )
            .with_time_step(1e-3)
            .build()
            .unwrap();
        let solution = simulation.solve_static().unwrap();
        let [fx, fy] = solution.contact_resultant(&simulation);
        let weight = rho * area * thickness * g;
        assert!(fx.abs() < 1e-9 * weight, "{file}: fx = {fx}");
        assert!(
            (fy - weight).abs() < 1e-9 * weight,
            "{file}: fy = {fy} vs {weight}"
        );
    }
}

#[test]
fn surface_contact_on_a_quadratic_mesh_is_refused_with_the_alternatives() {
    let path = format!(
        "{}/tests/data/gmsh/plate_q9.msh",
        env!("CARGO_MANIFEST_DIR")
    );
    let lower = Mesh::from_gmsh(&path).unwrap();
    let upper = lower.translated([0.0, 1.0]).unwrap();
    let rubber = Isotropic {
        youngs_modulus: 1e6,
        poissons_ratio: 0.3,
        density: 1000.0,
    };
    let material = Material::plane_strain(rubber, 0.01).unwrap();
    let mut builder = DynamicContactProblem::builder();
    let lower = builder.add_body(Body::new(lower, material));
    let upper = builder.add_body(Body::new(upper, material));
    let error = builder
        .surface_contact(
            Surface::node_set(upper, "bottom"),
            Surface::node_set(lower, "top"),
            Friction::coulomb(0.3).unwrap(),
            SurfaceMethod::Mortar,
        )
        .with_time_step(1e-3)
        .build()
        .err()
        .unwrap()
        .to_string();
    for part in ["quadratic meshes", "rigid obstacle", "node-to-node"] {
        assert!(error.contains(part), "{part} not in: {error}");
    }
}
