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

/// Surface contact between two Q9 plates of Gmsh (curved three-node
/// segments, middle nodes as slave nodes), both methods: the upper plate's
/// weight is carried by the contact forces.
#[test]
fn surface_contact_between_quadratic_meshes_carries_the_weight() {
    let (rho, g, thickness) = (1000.0, 9.81, 0.01);
    let path = format!(
        "{}/tests/data/gmsh/plate_q9.msh",
        env!("CARGO_MANIFEST_DIR")
    );
    for method in [SurfaceMethod::NodeToSegment, SurfaceMethod::Mortar] {
        let lower = Mesh::from_gmsh(&path).unwrap();
        // The plate is [0, 2] x [0, 1]: the upper one rests on the lower.
        let upper = lower.translated([0.0, 1.0]).unwrap();
        let corner = upper.closest_node([0.0, 2.0]);
        let rubber = Isotropic {
            youngs_modulus: 1e6,
            poissons_ratio: 0.3,
            density: rho,
        };
        let material = Material::plane_strain(rubber, thickness).unwrap();
        let mut lower_body = Body::new(lower.clone(), material);
        for &n in lower.node_set("bottom").unwrap() {
            lower_body = lower_body
                .with_prescribed_displacement(n, 0, 0.0)
                .with_prescribed_displacement(n, 1, 0.0);
        }
        let upper_body = Body::new(upper, material)
            .with_gravity([0.0, -g])
            .with_prescribed_displacement(corner, 0, 0.0);
        let mut builder = DynamicContactProblem::builder();
        let lower = builder.add_body(lower_body);
        let upper = builder.add_body(upper_body);
        let mut simulation = builder
            .surface_contact(
                Surface::node_set(upper, "bottom"),
                Surface::node_set(lower, "top"),
                Friction::frictionless(),
                method,
            )
            .with_time_step(1e-3)
            .build()
            .unwrap();
        simulation.solve_static().unwrap();
        // The contact's resultant on the upper body (the normals of the
        // solved state's rows, converged to the geometry's tolerance).
        let total = simulation.contact_resultant(0).unwrap().force[1].abs();
        let weight = rho * 2.0 * thickness * g;
        assert!(
            (total - weight).abs() < contact2d::problem::GEOMETRY_TOLERANCE * weight,
            "{method:?}: {total} vs {weight}"
        );
    }
}
