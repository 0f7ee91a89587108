//! Properties of the Q4 element and of assembled matrices that must hold for
//! every valid element, material and mesh (proptest).

// Element matrices are index arithmetic; index loops read best.
#![allow(clippy::needless_range_loop)]

use crate::support::{eigenvalues8, max_abs, quad_area};
use contact2d::assembly::{
    element_consistent_mass, element_lumped_mass, element_stiffness, shape_function_derivatives,
    shape_functions, BodyRef, DofMap, MassMatrix, SystemMatrices,
};
use contact2d::material::{Isotropic, Material};
use contact2d::mesh::Mesh;
use proptest::prelude::*;

/// A random convex quadrilateral: four points at increasing angles on a
/// rotated ellipse (aspect ratio up to 4), with angular gaps of at least
/// 0.4 rad, centred anywhere, at a length scale from 1e-4 to 1e4.
fn convex_quad() -> impl Strategy<Value = [[f64; 2]; 4]> {
    (
        prop::array::uniform4(0.0f64..1.0),
        -4.0f64..4.0,
        1.0f64..4.0,
        0.0f64..std::f64::consts::PI,
        (-10.0f64..10.0, -10.0f64..10.0),
    )
        .prop_map(|(gaps, log_scale, aspect, rotation, (cx, cy))| {
            let min_gap = 0.4;
            let free = 2.0 * std::f64::consts::PI - 4.0 * min_gap;
            let total: f64 = gaps.iter().sum::<f64>() + 1e-12;
            let scale = 10f64.powf(log_scale);
            let (c, s) = (rotation.cos(), rotation.sin());
            let mut angle = gaps[0];
            let mut out = [[0.0; 2]; 4];
            for (a, p) in out.iter_mut().enumerate() {
                if a > 0 {
                    angle += min_gap + free * gaps[a] / total;
                }
                let (ex, ey) = (aspect * angle.cos(), angle.sin());
                *p = [
                    scale * (cx + c * ex - s * ey),
                    scale * (cy + s * ex + c * ey),
                ];
            }
            out
        })
}

/// A random valid material over many orders of magnitude.
fn material() -> impl Strategy<Value = Material> {
    (
        -3.0f64..12.0,
        -0.9f64..0.49,
        -1.0f64..5.0,
        -3.0f64..1.0,
        any::<bool>(),
    )
        .prop_map(|(log_e, nu, log_rho, log_t, stress)| {
            let (e, rho, t) = (10f64.powf(log_e), 10f64.powf(log_rho), 10f64.powf(log_t));
            if stress {
                Material::plane_stress(
                    Isotropic {
                        youngs_modulus: e,
                        poissons_ratio: nu,
                        density: rho,
                    },
                    t,
                )
                .unwrap()
            } else {
                Material::plane_strain(
                    Isotropic {
                        youngs_modulus: e,
                        poissons_ratio: nu,
                        density: rho,
                    },
                    t,
                )
                .unwrap()
            }
        })
}

/// Element DOF vector of a rigid motion `(tx, ty) + omega (-y, x)`.
fn rigid(coords: &[[f64; 2]; 4], tx: f64, ty: f64, omega: f64) -> [f64; 8] {
    let mut r = [0.0; 8];
    for a in 0..4 {
        r[2 * a] = tx - omega * coords[a][1];
        r[2 * a + 1] = ty + omega * coords[a][0];
    }
    r
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn stiffness_is_symmetric_psd_with_exactly_three_zero_eigenvalues(
        coords in convex_quad(),
        mat in material(),
    ) {
        let k = element_stiffness(&coords, &mat).unwrap();
        for p in 0..8 {
            for q in 0..8 {
                prop_assert_eq!(k[p][q], k[q][p]);
            }
        }
        let lambda = eigenvalues8(&k);
        let largest = lambda[7];
        prop_assert!(largest > 0.0);
        for (i, &l) in lambda.iter().enumerate() {
            if i < 3 {
                prop_assert!(l.abs() <= 1e-11 * largest, "zero eigenvalue {} = {:e} (max {:e})", i, l, largest);
            } else {
                prop_assert!(l >= 1e-6 * largest, "eigenvalue {} = {:e} too small (max {:e})", i, l, largest);
            }
        }
        // the null space is the rigid motions
        let centroid = [
            coords.iter().map(|p| p[0]).sum::<f64>() / 4.0,
            coords.iter().map(|p| p[1]).sum::<f64>() / 4.0,
        ];
        let size = (quad_area(&coords)).sqrt();
        for (tx, ty, w) in [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0 / size)] {
            let r = rigid(&coords, tx - w * -centroid[1], ty - w * centroid[0], w);
            let kr: Vec<f64> = (0..8).map(|p| (0..8).map(|q| k[p][q] * r[q]).sum()).collect();
            prop_assert!(max_abs(&kr) <= 1e-12 * largest * max_abs(&r));
        }
    }

    #[test]
    fn element_mass_sums_to_element_mass_and_lumped_is_row_sum(
        coords in convex_quad(),
        mat in material(),
    ) {
        let m = element_consistent_mass(&coords, &mat).unwrap();
        let lumped = element_lumped_mass(&coords, &mat).unwrap();
        let mass = mat.density() * mat.thickness() * quad_area(&coords);
        let sum_x: f64 = (0..4).flat_map(|a| (0..4).map(move |b| (a, b))).map(|(a, b)| m[2 * a][2 * b]).sum();
        let sum_y: f64 = (0..4).flat_map(|a| (0..4).map(move |b| (a, b))).map(|(a, b)| m[2 * a + 1][2 * b + 1]).sum();
        prop_assert!((sum_x - mass).abs() <= 1e-13 * mass);
        prop_assert!((sum_y - mass).abs() <= 1e-13 * mass);
        for p in 0..8 {
            let row: f64 = m[p].iter().sum();
            prop_assert!((lumped[p] - row).abs() <= 1e-14 * mass);
            prop_assert!(lumped[p] > 0.0);
            for q in 0..8 {
                prop_assert_eq!(m[p][q], m[q][p]);
                if p % 2 != q % 2 {
                    prop_assert_eq!(m[p][q], 0.0);
                }
            }
        }
        let lambda = eigenvalues8(&m);
        prop_assert!(lambda[0] > 0.0, "consistent mass is positive definite");
    }

    #[test]
    fn shape_functions_form_a_partition_of_unity(xi in -1.0f64..1.0, eta in -1.0f64..1.0) {
        let n = shape_functions(xi, eta);
        let d = shape_function_derivatives(xi, eta);
        prop_assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        prop_assert!(n.iter().all(|&v| v >= 0.0));
        prop_assert!(d[0].iter().sum::<f64>().abs() < 1e-15);
        prop_assert!(d[1].iter().sum::<f64>().abs() < 1e-15);
    }
}

/// A structured grid with its interior nodes jittered by up to `jitter`
/// times the local spacing, on a curved region.
fn jittered_mesh(nx: usize, ny: usize, jitter: &[f64]) -> Mesh {
    let base = Mesh::mapped(
        nx,
        ny,
        |s| [3.0 * s, 0.4 * (std::f64::consts::PI * s).sin()],
        |s| [3.0 * s + 0.5, 2.0 + 0.2 * s],
    )
    .unwrap();
    let (hx, hy) = (3.0 / nx as f64, 2.0 / ny as f64);
    let mut nodes = base.nodes().to_vec();
    let mut k = 0;
    for j in 1..ny {
        for i in 1..nx {
            let n = base.structured_node(i, j).unwrap();
            nodes[n][0] += jitter[k % jitter.len()] * hx;
            nodes[n][1] += jitter[(k + 1) % jitter.len()] * hy;
            k += 2;
        }
    }
    Mesh::from_elements(nodes, base.elements().to_vec()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn assembled_stiffness_annihilates_rigid_motions(
        nx in 1usize..7,
        ny in 1usize..7,
        jitter in prop::collection::vec(-0.25f64..0.25, 8),
        mat in material(),
        (tx, ty, w, ox, oy) in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -5.0f64..5.0, -5.0f64..5.0),
    ) {
        let mesh = jittered_mesh(nx, ny, &jitter);
        let dofs = DofMap::new(&[mesh.node_count()]);
        let sys = SystemMatrices::assemble(&[BodyRef::new(&mesh, &mat)], &dofs, MassMatrix::Consistent).unwrap();
        let mut r = vec![0.0; dofs.dof_count()];
        for (n, p) in mesh.nodes().iter().enumerate() {
            r[2 * n] = tx - w * (p[1] - oy);
            r[2 * n + 1] = ty + w * (p[0] - ox);
        }
        let mut kr = vec![0.0; r.len()];
        sys.stiffness_times(&r, &mut kr);
        let kmax = max_abs(sys.stiffness_values());
        prop_assert!(max_abs(&kr) <= 1e-12 * kmax * max_abs(&r));
        // and the rigid motion stores no energy
        let energy_scale = kmax * max_abs(&r).powi(2) * r.len() as f64;
        prop_assert!(sys.elastic_energy(&r).abs() <= 1e-13 * energy_scale);

        // consistent mass sums to rho t A in each direction; lumped is the row sum
        let area: f64 = (0..mesh.element_count())
            .map(|e| quad_area(&mesh.element_coordinates(e).unwrap().try_into().unwrap()))
            .sum();
        let total = mat.density() * mat.thickness() * area;
        let ones_x: Vec<f64> = (0..r.len()).map(|g| if g % 2 == 0 { 1.0 } else { 0.0 }).collect();
        let mut m1 = vec![0.0; r.len()];
        sys.mass_times(&ones_x, &mut m1);
        let sum_x: f64 = m1.iter().step_by(2).sum();
        let sum_cross: f64 = m1.iter().skip(1).step_by(2).sum();
        prop_assert!((sum_x - total).abs() <= 1e-13 * total);
        prop_assert!(sum_cross == 0.0);
        let lumped = SystemMatrices::assemble(&[BodyRef::new(&mesh, &mat)], &dofs, MassMatrix::Lumped).unwrap();
        let ones = vec![1.0; r.len()];
        let mut row_sums = vec![0.0; r.len()];
        sys.mass_times(&ones, &mut row_sums);
        let diag = lumped.lumped_mass_diagonal().unwrap();
        for (d, s) in diag.iter().zip(&row_sums) {
            prop_assert!((d - s).abs() <= 1e-13 * total);
        }
        prop_assert!((diag.iter().sum::<f64>() - 2.0 * total).abs() <= 1e-13 * total);
    }
}
