//! Unit tests of global assembly against a dense reference.

use super::*;
use crate::material::{Isotropic, Material};
use crate::mesh::Mesh;

/// Dense K and M (consistent) over all DOFs of several bodies.
fn dense(bodies: &[BodyRef<'_>]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n: usize = bodies.iter().map(|b| 2 * b.mesh.node_count()).sum();
    let mut k = vec![vec![0.0; n]; n];
    let mut m = vec![vec![0.0; n]; n];
    let mut offset = 0;
    for b in bodies {
        for conn in b.mesh.elements() {
            let coords: [[f64; 2]; 4] = std::array::from_fn(|a| b.mesh.nodes()[conn[a]]);
            let ke = element_stiffness(&coords, b.material).unwrap();
            let me = element_consistent_mass(&coords, b.material).unwrap();
            for p in 0..8 {
                for q in 0..8 {
                    let gp = 2 * (offset + conn[p / 2]) + p % 2;
                    let gq = 2 * (offset + conn[q / 2]) + q % 2;
                    k[gp][gq] += ke[p][q];
                    m[gp][gq] += me[p][q];
                }
            }
        }
        offset += b.mesh.node_count();
    }
    (k, m)
}

fn to_dense(a: faer::sparse::SparseColMatRef<'_, usize, f64>) -> Vec<Vec<f64>> {
    let mut out = vec![vec![0.0; a.ncols()]; a.nrows()];
    for j in 0..a.ncols() {
        for (i, v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
            out[i][j] += *v;
        }
    }
    out
}

fn max_abs(a: &[Vec<f64>]) -> f64 {
    a.iter().flatten().fold(0.0, |m, v| m.max(v.abs()))
}

fn fixture() -> (Mesh, Mesh, Material, Material) {
    let a = Mesh::mapped(
        3,
        2,
        |s| [3.0 * s, 0.3 * s * (1.0 - s)],
        |s| [3.0 * s + 0.2, 2.0],
    )
    .unwrap();
    let b = Mesh::rectangle([4.0, 0.0], [1.0, 1.0], 1, 2).unwrap();
    let ma = Material::plane_stress(
        Isotropic {
            youngs_modulus: 10.0,
            poissons_ratio: 0.3,
            density: 2.0,
        },
        0.5,
    )
    .unwrap();
    let mb = Material::plane_strain(
        Isotropic {
            youngs_modulus: 3.0,
            poissons_ratio: 0.2,
            density: 1.0,
        },
        1.5,
    )
    .unwrap();
    (a, b, ma, mb)
}

#[test]
fn assembled_matrices_match_dense_reference_with_prescribed_dofs() {
    let (a, b, ma, mb) = fixture();
    let bodies = [BodyRef::new(&a, &ma), BodyRef::new(&b, &mb)];
    let mut dofs = DofMap::new(&[a.node_count(), b.node_count()]);
    dofs.prescribe(0, 0, 0, 0.1).unwrap();
    dofs.prescribe(0, 0, 1, -0.2).unwrap();
    dofs.prescribe(0, 4, 1, 0.3).unwrap();
    dofs.prescribe(1, 5, 0, 0.05).unwrap();
    let sys = SystemMatrices::assemble(&bodies, &dofs, MassMatrix::Consistent).unwrap();
    let (kd, md) = dense(&bodies);
    let (ks, ms) = (to_dense(sys.stiffness()), to_dense(sys.mass()));
    let n = dofs.free_dof_count();
    let (kscale, mscale) = (max_abs(&kd), max_abs(&md));
    for i in 0..n {
        for j in 0..n {
            let (gi, gj) = (dofs.global_of_free(i), dofs.global_of_free(j));
            assert!((ks[i][j] - kd[gi][gj]).abs() <= 1e-14 * kscale);
            assert!((ms[i][j] - md[gi][gj]).abs() <= 1e-14 * mscale);
        }
    }
    // the pattern is the node adjacency: no coupling between the two bodies
    let body0_free = (0..n)
        .filter(|&f| dofs.global_of_free(f) < 2 * a.node_count())
        .count();
    assert!(ks[0][body0_free] == 0.0 && sys.stiffness().get(0, body0_free).is_none());

    // prescribed load -K_fp u_p and the energy over all DOFs
    let mut u_all: Vec<f64> = (0..dofs.dof_count())
        .map(|g| (g as f64 * 0.37).sin())
        .collect();
    for (g, v) in dofs.prescribed() {
        u_all[g] = v;
    }
    let mut u_free = vec![0.0; n];
    dofs.gather(&u_all, &mut u_free);
    for i in 0..n {
        let gi = dofs.global_of_free(i);
        let expected: f64 = -dofs.prescribed().map(|(g, v)| kd[gi][g] * v).sum::<f64>();
        assert!((sys.prescribed_load()[i] - expected).abs() <= 1e-13 * kscale);
    }
    let mut energy = 0.0;
    for (i, row) in kd.iter().enumerate() {
        for (j, k) in row.iter().enumerate() {
            energy += 0.5 * u_all[i] * k * u_all[j];
        }
    }
    let e = sys.elastic_energy(&u_free);
    assert!((e - energy).abs() <= 1e-13 * energy.abs());

    // mat-vec products
    let mut y = vec![0.0; n];
    sys.stiffness_times(&u_free, &mut y);
    let mut z = vec![0.0; n];
    sys.mass_times(&u_free, &mut z);
    for i in 0..n {
        let gi = dofs.global_of_free(i);
        let ky: f64 = (0..n)
            .map(|j| kd[gi][dofs.global_of_free(j)] * u_free[j])
            .sum();
        let mz: f64 = (0..n)
            .map(|j| md[gi][dofs.global_of_free(j)] * u_free[j])
            .sum();
        assert!((y[i] - ky).abs() <= 1e-13 * kscale);
        assert!((z[i] - mz).abs() <= 1e-13 * mscale);
    }
}

#[test]
fn lumped_mass_is_row_sum_on_the_diagonal() {
    let (a, _, ma, _) = fixture();
    let bodies = [BodyRef::new(&a, &ma)];
    let mut dofs = DofMap::new(&[a.node_count()]);
    dofs.prescribe(0, 2, 1, 0.0).unwrap();
    let sys = SystemMatrices::assemble(&bodies, &dofs, MassMatrix::Lumped).unwrap();
    assert_eq!(sys.mass_kind(), MassMatrix::Lumped);
    let (_, md) = dense(&bodies);
    let diag = sys.lumped_mass_diagonal().unwrap();
    let ms = to_dense(sys.mass());
    for i in 0..sys.free_dof_count() {
        let gi = dofs.global_of_free(i);
        let row_sum: f64 = md[gi].iter().sum();
        assert!((diag[i] - row_sum).abs() <= 1e-14 * row_sum);
        for j in 0..sys.free_dof_count() {
            assert_eq!(ms[i][j], if i == j { diag[i] } else { 0.0 });
        }
    }
    let x: Vec<f64> = (0..sys.free_dof_count()).map(|i| i as f64).collect();
    let mut y = vec![0.0; x.len()];
    sys.mass_times(&x, &mut y);
    assert!(y.iter().zip(diag).zip(&x).all(|((y, d), x)| *y == d * x));
    assert!(
        SystemMatrices::assemble(&bodies, &dofs, MassMatrix::default())
            .unwrap()
            .lumped_mass_diagonal()
            .is_none()
    );
}

#[test]
fn reassemble_and_combinations() {
    let (a, _, ma, _) = fixture();
    let dofs = DofMap::new(&[a.node_count()]);
    let mut sys =
        SystemMatrices::assemble(&[BodyRef::new(&a, &ma)], &dofs, MassMatrix::Consistent).unwrap();
    let k0 = sys.stiffness_values().to_vec();
    let m0 = sys.mass_values().to_vec();
    let stiffer = Material::plane_stress(
        Isotropic {
            youngs_modulus: 30.0,
            poissons_ratio: 0.3,
            density: 4.0,
        },
        0.5,
    )
    .unwrap();
    sys.reassemble(&[BodyRef::new(&a, &stiffer)]).unwrap();
    for (k, k0) in sys.stiffness_values().iter().zip(&k0) {
        assert!((k - 3.0 * k0).abs() <= 1e-14 * k0.abs().max(1.0));
    }
    for (m, m0) in sys.mass_values().iter().zip(&m0) {
        assert!((m - 2.0 * m0).abs() <= 1e-14 * m0.abs().max(1.0));
    }
    let c = sys.combination(2.0, -0.5);
    let mut out = sys.combination(0.0, 0.0);
    sys.combination_into(2.0, -0.5, &mut out);
    assert_eq!(c.val(), out.val());
    for ((c, m), k) in c
        .val()
        .iter()
        .zip(sys.mass_values())
        .zip(sys.stiffness_values())
    {
        assert_eq!(*c, 2.0 * m - 0.5 * k);
    }

    // errors
    let other = Mesh::rectangle([0.0, 0.0], [1.0, 1.0], 3, 2).unwrap(); // same node count
    assert_eq!(other.node_count(), a.node_count());
    let mut swapped = other.clone();
    swapped = Mesh::from_elements(swapped.nodes().to_vec(), {
        let mut e = other.elements().to_vec();
        e.swap(0, 1);
        e
    })
    .unwrap();
    assert_eq!(
        sys.reassemble(&[BodyRef::new(&swapped, &ma)]),
        Err(AssemblyError::PatternMismatch { body: 0 })
    );
    // same connectivity, moved nodes: fine
    sys.reassemble(&[BodyRef::new(&other, &ma)]).unwrap();
    let small = Mesh::rectangle([0.0, 0.0], [1.0, 1.0], 1, 1).unwrap();
    assert_eq!(
        sys.reassemble(&[BodyRef::new(&small, &ma)]),
        Err(AssemblyError::NodeCountMismatch {
            body: 0,
            expected: 12,
            found: 4
        })
    );
    assert!(matches!(
        sys.reassemble(&[]),
        Err(AssemblyError::SizeMismatch {
            expected: 1,
            found: 0,
            ..
        })
    ));
    assert!(matches!(
        SystemMatrices::assemble(&[BodyRef::new(&small, &ma)], &dofs, MassMatrix::Lumped),
        Err(AssemblyError::NodeCountMismatch { .. })
    ));
}

#[test]
fn everything_prescribed_gives_empty_matrices() {
    let small = Mesh::rectangle([0.0, 0.0], [1.0, 1.0], 1, 1).unwrap();
    let mat = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0,
            poissons_ratio: 0.0,
            density: 1.0,
        },
        1.0,
    )
    .unwrap();
    let mut dofs = DofMap::new(&[4]);
    for n in 0..4 {
        dofs.prescribe(0, n, 0, small.nodes()[n][0]).unwrap();
        dofs.prescribe(0, n, 1, 0.0).unwrap();
    }
    let sys =
        SystemMatrices::assemble(&[BodyRef::new(&small, &mat)], &dofs, MassMatrix::Consistent)
            .unwrap();
    assert_eq!(sys.free_dof_count(), 0);
    assert_eq!(sys.stiffness().compute_nnz(), 0);
    // u_x = x: uniform strain eps_xx = 1, energy = D11 / 2 * area * t = 0.5
    assert!((sys.elastic_energy(&[]) - 0.5).abs() < 1e-15);
}

#[test]
fn node_block_product_matches_the_dense_product() {
    // Every node free: K is also stored by 2 x 2 node blocks, and the
    // product uses them; with a support it cannot (checked above).
    let (a, b, ma, mb) = fixture();
    let stiffer = Material::plane_stress(
        Isotropic {
            youngs_modulus: 25.0,
            poissons_ratio: 0.1,
            density: 2.0,
        },
        0.5,
    )
    .unwrap();
    let dofs = DofMap::new(&[a.node_count(), b.node_count()]);
    let mut sys = SystemMatrices::assemble(
        &[BodyRef::new(&a, &ma), BodyRef::new(&b, &mb)],
        &dofs,
        MassMatrix::Consistent,
    )
    .unwrap();
    assert!(sys.has_node_blocks());
    for material in [&ma, &stiffer] {
        let bodies = [BodyRef::new(&a, material), BodyRef::new(&b, &mb)];
        sys.reassemble(&bodies).unwrap();
        let (kd, _) = dense(&bodies);
        let n = dofs.free_dof_count();
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.61).cos()).collect();
        let mut y = vec![0.0; n];
        sys.stiffness_times(&x, &mut y);
        let scale = max_abs(&kd);
        for i in 0..n {
            let expected: f64 = (0..n).map(|j| kd[i][j] * x[j]).sum();
            assert!((y[i] - expected).abs() <= 1e-13 * scale, "{i}");
        }
    }
    let mut supported = DofMap::new(&[a.node_count(), b.node_count()]);
    supported.prescribe(1, 5, 0, 0.0).unwrap();
    let sys = SystemMatrices::assemble(
        &[BodyRef::new(&a, &ma), BodyRef::new(&b, &mb)],
        &supported,
        MassMatrix::Consistent,
    )
    .unwrap();
    assert!(!sys.has_node_blocks());
}
