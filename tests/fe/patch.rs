//! Patch tests: on a distorted mesh, a linear displacement field imposed on
//! the boundary (or the constant stress it produces, imposed as a traction)
//! must be reproduced exactly inside, with the same constant stress in every
//! element.

// Element matrices are index arithmetic; index loops read best.
#![allow(clippy::needless_range_loop)]

use crate::support::{max_abs, solve_static};
use contact2d::assembly::{
    add_edge_traction, element_stress, BodyRef, DofMap, MassMatrix, SystemMatrices,
};
use contact2d::material::{Isotropic, Material};
use contact2d::mesh::Mesh;
use proptest::prelude::*;

/// The MacNeal–Harder patch: the rectangle `a x b` (`a = 0.24 L`,
/// `b = 0.12 L`) split into five distorted quadrilaterals around four
/// interior nodes.
fn macneal_harder(scale: f64) -> Mesh {
    let p = |x: f64, y: f64| [x * scale, y * scale];
    let nodes = vec![
        p(0.0, 0.0),
        p(0.24, 0.0),
        p(0.24, 0.12),
        p(0.0, 0.12),
        p(0.04, 0.02),
        p(0.18, 0.03),
        p(0.16, 0.08),
        p(0.08, 0.08),
    ];
    let elements = vec![
        [0, 1, 5, 4],
        [1, 2, 6, 5],
        [2, 3, 7, 6],
        [3, 0, 4, 7],
        [4, 5, 6, 7],
    ];
    Mesh::new(nodes, elements).unwrap()
}

/// Impose `u(x) = u0 + G x` (G a 2x2 gradient) on the boundary nodes, solve,
/// and return the relative nodal error and the element stresses.
fn displacement_patch(
    mesh: &Mesh,
    mat: &Material,
    u0: [f64; 2],
    g: [[f64; 2]; 2],
) -> (f64, Vec<[f64; 3]>) {
    let exact = |p: [f64; 2]| {
        [
            u0[0] + g[0][0] * p[0] + g[0][1] * p[1],
            u0[1] + g[1][0] * p[0] + g[1][1] * p[1],
        ]
    };
    let mut dofs = DofMap::new(&[mesh.node_count()]);
    for n in mesh.boundary_nodes() {
        let u = exact(mesh.nodes()[n]);
        dofs.prescribe(0, n, 0, u[0]).unwrap();
        dofs.prescribe(0, n, 1, u[1]).unwrap();
    }
    let sys = SystemMatrices::assemble(&[BodyRef::new(mesh, mat)], &dofs, MassMatrix::Consistent)
        .unwrap();
    let u_free = solve_static(&sys, sys.prescribed_load());
    let mut u = vec![0.0; dofs.dof_count()];
    dofs.scatter(&u_free, &mut u);
    let expected: Vec<f64> = mesh.nodes().iter().flat_map(|&p| exact(p)).collect();
    let err: Vec<f64> = u.iter().zip(&expected).map(|(a, b)| a - b).collect();
    let stresses = mesh
        .elements()
        .iter()
        .map(|conn| {
            let coords: [[f64; 2]; 4] = std::array::from_fn(|a| mesh.nodes()[conn[a]]);
            let mut ue = [0.0; 8];
            for a in 0..4 {
                ue[2 * a] = u[2 * conn[a]];
                ue[2 * a + 1] = u[2 * conn[a] + 1];
            }
            element_stress(&coords, mat, &ue).unwrap()
        })
        .collect();
    (max_abs(&err) / max_abs(&expected), stresses)
}

fn expected_stress(mat: &Material, g: [[f64; 2]; 2]) -> [f64; 3] {
    let d = mat.constitutive_matrix();
    let eps = [g[0][0], g[1][1], g[0][1] + g[1][0]];
    [0, 1, 2].map(|r| (0..3).map(|c| d[r][c] * eps[c]).sum())
}

fn assert_constant_stress(stresses: &[[f64; 3]], expected: [f64; 3]) {
    let scale = max_abs(&expected);
    for s in stresses {
        for c in 0..3 {
            assert!(
                (s[c] - expected[c]).abs() <= 1e-10 * scale,
                "stress {s:?}, expected {expected:?}"
            );
        }
    }
}

#[test]
fn macneal_harder_displacement_patch() {
    // The classic data (E = 1e6, nu = 0.25, u = 1e-3 (x + y/2), v = 1e-3 (y + x/2)),
    // and the same in SI steel at millimetre size, to exercise relative tolerances.
    for (scale, e, nu) in [(1.0, 1.0e6, 0.25), (1.0e-3, 2.1e11, 0.3)] {
        for mat in [
            Material::plane_stress(
                Isotropic {
                    youngs_modulus: e,
                    poissons_ratio: nu,
                    density: 7850.0,
                },
                0.001,
            )
            .unwrap(),
            Material::plane_strain(
                Isotropic {
                    youngs_modulus: e,
                    poissons_ratio: nu,
                    density: 7850.0,
                },
                1.0,
            )
            .unwrap(),
        ] {
            let mesh = macneal_harder(scale);
            let g = [[1e-3, 0.5e-3], [0.5e-3, 1e-3]];
            let (err, stresses) = displacement_patch(&mesh, &mat, [0.0, 0.0], g);
            assert!(err <= 1e-12, "relative nodal error {err:e}");
            assert_constant_stress(&stresses, expected_stress(&mat, g));
        }
    }
}

#[test]
fn macneal_harder_traction_patch() {
    // Uniform tension s along x: left edge u_x = 0, node 0 fixed in y; the
    // right edge carries the traction (s, 0). Exact: u = s/E x, v = -nu s/E y.
    let mesh = macneal_harder(1.0);
    let (e, nu, s) = (1.0e6, 0.25, 1.0e3);
    let mat = Material::plane_stress(
        Isotropic {
            youngs_modulus: e,
            poissons_ratio: nu,
            density: 1.0,
        },
        0.01,
    )
    .unwrap();
    let mut dofs = DofMap::new(&[mesh.node_count()]);
    dofs.prescribe(0, 0, 0, 0.0).unwrap();
    dofs.prescribe(0, 0, 1, 0.0).unwrap();
    dofs.prescribe(0, 3, 0, 0.0).unwrap();
    let sys = SystemMatrices::assemble(&[BodyRef::new(&mesh, &mat)], &dofs, MassMatrix::Consistent)
        .unwrap();
    let mut load = vec![0.0; 2 * mesh.node_count()];
    add_edge_traction(&mesh, &mat, &[1, 2], [s, 0.0], &mut load).unwrap();
    let mut f = vec![0.0; sys.free_dof_count()];
    dofs.gather(&load, &mut f);
    let u_free = solve_static(&sys, &f);
    let mut u = vec![0.0; dofs.dof_count()];
    dofs.scatter(&u_free, &mut u);
    let scale = s / e * 0.24;
    for (n, p) in mesh.nodes().iter().enumerate() {
        assert!((u[2 * n] - s / e * p[0]).abs() <= 1e-12 * scale);
        assert!((u[2 * n + 1] + nu * s / e * p[1]).abs() <= 1e-12 * scale);
    }
    for conn in mesh.elements() {
        let coords: [[f64; 2]; 4] = std::array::from_fn(|a| mesh.nodes()[conn[a]]);
        let ue: [f64; 8] = std::array::from_fn(|k| u[2 * conn[k / 2] + k % 2]);
        let sigma = element_stress(&coords, &mat, &ue).unwrap();
        assert!((sigma[0] - s).abs() <= 1e-10 * s);
        assert!(sigma[1].abs() <= 1e-10 * s && sigma[2].abs() <= 1e-10 * s);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, failure_persistence: None, ..ProptestConfig::default() })]

    /// Any linear field on a randomly distorted 4x3 grid of a curved region.
    #[test]
    fn random_distorted_patch(
        jitter in prop::collection::vec(-0.3f64..0.3, 12),
        u0 in prop::array::uniform2(-1.0f64..1.0),
        grad in prop::array::uniform4(-1.0f64..1.0),
        nu in -0.5f64..0.45,
    ) {
        let base = Mesh::mapped(4, 3, |s| [4.0 * s, 0.5 * s * (1.0 - s)], |s| [4.0 * s, 3.0 + 0.3 * s]).unwrap();
        let mut nodes = base.nodes().to_vec();
        let mut k = 0;
        for j in 1..3 {
            for i in 1..4 {
                let n = base.structured_node(i, j).unwrap();
                nodes[n][0] += jitter[k];
                nodes[n][1] += jitter[k + 1];
                k += 2;
            }
        }
        let mesh = Mesh::from_elements(nodes, base.elements().to_vec()).unwrap();
        let mat = Material::plane_stress(Isotropic { youngs_modulus: 5.0e3, poissons_ratio: nu, density: 1.0 }, 0.2).unwrap();
        let g = [[grad[0], grad[1]], [grad[2], grad[3]]];
        let (err, stresses) = displacement_patch(&mesh, &mat, u0, g);
        prop_assert!(err <= 1e-11, "relative nodal error {:e}", err);
        // relative to the stress scale E |grad u| (the expected stress may vanish)
        let expected = expected_stress(&mat, g);
        let scale = mat.youngs_modulus() * max_abs(&grad);
        for s in &stresses {
            for c in 0..3 {
                prop_assert!((s[c] - expected[c]).abs() <= 1e-10 * scale);
            }
        }
    }
}
