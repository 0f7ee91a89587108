//! Nearly incompressible materials: the thick-walled cylinder under
//! internal pressure in plane strain (Lame's solution) with the default
//! (automatic) volumetric integration and with the standard Q4, and the
//! selectively integrated Q4's patch test.

use crate::kinds::{grid, Fill};
use crate::support::solve_static;
use contact2d::assembly::{
    add_edge_traction_field, element_stiffness, element_stress, BodyRef, DofMap, MassMatrix,
    SystemMatrices,
};
use contact2d::element::ElementKind;
use contact2d::material::{Isotropic, Material, VolumetricIntegration};
use contact2d::mesh::{Edge, Mesh};

const A: f64 = 1.0;
const B: f64 = 2.0;
const PRESSURE: f64 = 1.0;
const E: f64 = 1000.0;

/// Lame: `u_r(a) = (1 + nu)/E ((1 - 2 nu) C1 a + C2 / a)` with
/// `C1 = p a^2 / (b^2 - a^2)`, `C2 = p a^2 b^2 / (b^2 - a^2)` (plane strain).
fn exact_inner_displacement(nu: f64) -> f64 {
    let c1 = PRESSURE * A * A / (B * B - A * A);
    let c2 = PRESSURE * A * A * B * B / (B * B - A * A);
    (1.0 + nu) / E * ((1.0 - 2.0 * nu) * c1 * A + c2 / A)
}

/// The quarter ring on 8 (radial) x 16 (circumferential) Q4 elements; the
/// mean radial displacement of the inner surface relative to Lame's.
fn cylinder_error(material: &Material) -> f64 {
    let (nr, nt) = (8, 16);
    let mesh = Mesh::structured(nr, nt, |i, j| {
        let r = A + (B - A) * i as f64 / nr as f64;
        let theta = std::f64::consts::FRAC_PI_2 * j as f64 / nt as f64;
        [r * theta.cos(), r * theta.sin()]
    })
    .unwrap();
    let mut dofs = DofMap::new(&[mesh.node_count()]);
    // Symmetry: no normal displacement on the two straight edges.
    for n in mesh.edge_nodes(Edge::Bottom).unwrap() {
        dofs.prescribe(0, n, 1, 0.0).unwrap();
    }
    for n in mesh.edge_nodes(Edge::Top).unwrap() {
        dofs.prescribe(0, n, 0, 0.0).unwrap();
    }
    let sys = SystemMatrices::assemble(&[BodyRef::new(&mesh, material)], &dofs, MassMatrix::Lumped)
        .unwrap();
    let inner = mesh.edge_nodes(Edge::Left).unwrap();
    let mut load = vec![0.0; 2 * mesh.node_count()];
    let push = |x: [f64; 2]| {
        let r = x[0].hypot(x[1]);
        [PRESSURE * x[0] / r, PRESSURE * x[1] / r]
    };
    add_edge_traction_field(&mesh, material, &inner, push, &mut load).unwrap();
    let mut f = vec![0.0; sys.free_dof_count()];
    dofs.gather(&load, &mut f);
    let u_free = solve_static(&sys, &f);
    let mut u = vec![0.0; dofs.dof_count()];
    dofs.scatter(&u_free, &mut u);
    let radial: f64 = inner
        .iter()
        .map(|&n| {
            let x = mesh.nodes()[n];
            (u[2 * n] * x[0] + u[2 * n + 1] * x[1]) / x[0].hypot(x[1])
        })
        .sum::<f64>()
        / inner.len() as f64;
    let exact = exact_inner_displacement(material.poissons_ratio());
    (radial - exact) / exact
}

fn plane_strain(nu: f64) -> Material {
    Material::plane_strain(
        Isotropic {
            youngs_modulus: E,
            poissons_ratio: nu,
            density: 1.0,
        },
        1.0,
    )
    .unwrap()
}

#[test]
fn thick_cylinder_is_within_two_per_cent_with_the_defaults_and_the_standard_q4_locks() {
    let mut table = Vec::new();
    for nu in [0.3, 0.49, 0.4999] {
        let default = cylinder_error(&plane_strain(nu));
        let full = cylinder_error(
            &plane_strain(nu).with_volumetric_integration(VolumetricIntegration::Full),
        );
        let selective = cylinder_error(
            &plane_strain(nu).with_volumetric_integration(VolumetricIntegration::Selective),
        );
        table.push((nu, default, full, selective));
        assert!(default.abs() < 0.02, "nu = {nu}: default error {default}");
        assert!(
            selective.abs() < 0.02,
            "nu = {nu}: selective error {selective}"
        );
    }
    eprintln!("nu, default, standard Q4, selective: {table:?}");
    // nu = 0.3 keeps the standard element (bit for bit).
    assert_eq!(table[0].1, table[0].2);
    // The standard element locks at nu = 0.4999: far too stiff.
    assert!(table[2].2 < -0.2, "standard Q4 at 0.4999: {}", table[2].2);
}

#[test]
fn selective_q4_passes_the_patch_test_and_keeps_three_rigid_modes() {
    let material = plane_strain(0.4999);
    assert!(material.integrates_volume_selectively());
    let map = |[s, t]: [f64; 2]| {
        let bump = (std::f64::consts::PI * s).sin() * (std::f64::consts::PI * t).sin();
        [2.0 * s + 0.2 * bump, t + 0.1 * bump * (2.0 * s).cos()]
    };
    let mesh = grid(Fill::Only(ElementKind::Quadrilateral4), 4, 3, map);
    let exact = |p: [f64; 2]| [1e-3 + 2e-3 * p[0] - 1e-3 * p[1], 3e-3 * p[1] + 5e-4 * p[0]];
    let mut dofs = DofMap::new(&[mesh.node_count()]);
    for n in mesh.boundary_nodes() {
        let u = exact(mesh.nodes()[n]);
        dofs.prescribe(0, n, 0, u[0]).unwrap();
        dofs.prescribe(0, n, 1, u[1]).unwrap();
    }
    let sys =
        SystemMatrices::assemble(&[BodyRef::new(&mesh, &material)], &dofs, MassMatrix::Lumped)
            .unwrap();
    let u_free = solve_static(&sys, sys.prescribed_load());
    let mut u = vec![0.0; dofs.dof_count()];
    dofs.scatter(&u_free, &mut u);
    let d = material.constitutive_matrix();
    let strain = [2e-3, 3e-3, -1e-3 + 5e-4];
    let stress: Vec<f64> = (0..3)
        .map(|r| (0..3).map(|c| d[r][c] * strain[c]).sum())
        .collect();
    for (e, element) in mesh.elements().iter().enumerate() {
        let coords: [[f64; 2]; 4] = mesh.element_coordinates(e).unwrap().try_into().unwrap();
        for a in 0..4 {
            let x = exact(coords[a]);
            let n = element[a];
            assert!((u[2 * n] - x[0]).abs() < 1e-12 && (u[2 * n + 1] - x[1]).abs() < 1e-12);
        }
        let ue: [f64; 8] = std::array::from_fn(|i| u[2 * element[i / 2] + i % 2]);
        let s = element_stress(&coords, &material, &ue).unwrap();
        for c in 0..3 {
            assert!(
                (s[c] - stress[c]).abs() < 1e-8 * stress[0].abs(),
                "{s:?} vs {stress:?}"
            );
        }
        // Rank 5: the rigid motions are its only zero-energy modes.
        let k = element_stiffness(&coords, &material).unwrap();
        let eigenvalues = crate::support::eigenvalues8(&k);
        assert!(eigenvalues[2].abs() < 1e-9 * eigenvalues[7]);
        assert!(eigenvalues[3] > 1e-6 * eigenvalues[7], "{eigenvalues:?}");
    }
}

/// The quarter ring on `nr x nt` cells of `fill` (triangle kinds: two per
/// cell, one diagonal direction), the nodes of a quadratic kind on the
/// exact circles; the mean radial displacement of the inner surface
/// relative to Lame's, and the number of DOFs.
fn kind_cylinder_error(kind: ElementKind, material: &Material) -> (f64, usize) {
    let (nr, nt) = (8, 16);
    let map = |[s, t]: [f64; 2]| {
        let r = A + (B - A) * s;
        let theta = std::f64::consts::FRAC_PI_2 * t;
        [r * theta.cos(), r * theta.sin()]
    };
    let mesh = grid(Fill::Only(kind), nr, nt, map);
    let on = |x: f64, target: f64| (x - target).abs() < 1e-12 * B;
    let mut dofs = DofMap::new(&[mesh.node_count()]);
    let mut inner = Vec::new();
    for (n, &x) in mesh.nodes().iter().enumerate() {
        // Symmetry: no normal displacement on the two straight edges.
        if on(x[1], 0.0) {
            dofs.prescribe(0, n, 1, 0.0).unwrap();
        }
        if on(x[0], 0.0) {
            dofs.prescribe(0, n, 0, 0.0).unwrap();
        }
        // Node order is increasing angle along the inner arc.
        if on(x[0].hypot(x[1]), A) {
            inner.push(n);
        }
    }
    let sys = SystemMatrices::assemble(&[BodyRef::new(&mesh, material)], &dofs, MassMatrix::Lumped)
        .unwrap();
    let mut load = vec![0.0; 2 * mesh.node_count()];
    let push = |x: [f64; 2]| {
        let r = x[0].hypot(x[1]);
        [PRESSURE * x[0] / r, PRESSURE * x[1] / r]
    };
    add_edge_traction_field(&mesh, material, &inner, push, &mut load).unwrap();
    let mut f = vec![0.0; sys.free_dof_count()];
    dofs.gather(&load, &mut f);
    let u_free = solve_static(&sys, &f);
    let mut u = vec![0.0; dofs.dof_count()];
    dofs.scatter(&u_free, &mut u);
    let radial: f64 = inner
        .iter()
        .map(|&n| {
            let x = mesh.nodes()[n];
            (u[2 * n] * x[0] + u[2 * n + 1] * x[1]) / x[0].hypot(x[1])
        })
        .sum::<f64>()
        / inner.len() as f64;
    let exact = exact_inner_displacement(material.poissons_ratio());
    ((radial - exact) / exact, dofs.dof_count())
}

/// The table of docs/validation.md, "Nearly incompressible materials: every
/// element kind": the linear triangle has no element-level remedy (its
/// strain is constant, so there is nothing to integrate less), locks, and
/// the defaults leave it as it is; T6, Q9 and the default Q4 do not lock.
#[test]
fn thick_cylinder_on_every_kind_t3_locks_t6_q9_and_the_default_q4_do_not() {
    use ElementKind::*;
    let mut rows = Vec::new();
    for nu in [0.3, 0.49, 0.4999] {
        let material = plane_strain(nu);
        let full = material.with_volumetric_integration(VolumetricIntegration::Full);
        let t3 = kind_cylinder_error(Triangle3, &material);
        let t3_full = kind_cylinder_error(Triangle3, &full);
        let t6 = kind_cylinder_error(Triangle6, &material);
        let q4 = kind_cylinder_error(Quadrilateral4, &material);
        let q4_full = kind_cylinder_error(Quadrilateral4, &full);
        let q8 = kind_cylinder_error(Quadrilateral8, &material);
        let q9 = kind_cylinder_error(Quadrilateral9, &material);
        eprintln!(
            "nu = {nu}: T3 {:+.2} % (standard {:+.2} %, {} DOFs), T6 {:+.2} % ({} DOFs), Q4 default {:+.2} % (standard {:+.2} %, {} DOFs), Q8 {:+.2} % ({} DOFs), Q9 {:+.2} % ({} DOFs)",
            100.0 * t3.0, 100.0 * t3_full.0, t3.1, 100.0 * t6.0, t6.1, 100.0 * q4.0,
            100.0 * q4_full.0, q4.1, 100.0 * q8.0, q8.1, 100.0 * q9.0, q9.1
        );
        // The volumetric setting changes nothing for a triangle.
        assert_eq!(t3.0, t3_full.0);
        rows.push((nu, t3.0, t6.0, q4.0, q4_full.0, q8.0, q9.0));
    }
    for &(nu, t3, t6, q4, _, _, q9) in &rows {
        assert!(q4.abs() < 0.02, "nu = {nu}: default Q4 {q4}");
        assert!(t6.abs() < 0.02, "nu = {nu}: T6 {t6}");
        assert!(q9.abs() < 0.02, "nu = {nu}: Q9 {q9}");
        if nu < 0.4 {
            assert!(t3.abs() < 0.02, "nu = {nu}: T3 {t3}");
        }
    }
    // T3 locks at 0.4999: far too stiff.
    assert!(rows[2].1 < -0.2, "T3 at 0.4999: {}", rows[2].1);
}

/// The cylinder on T3 with the averaged nodal volumetric strain of Bonet
/// and Burton (1998), assembled here (dense) to measure the remedy the
/// crate does not build in (`docs/finite-elements.md`, section 12): the
/// shear part per element, `K_e - lambda' t A_e b_e b_e^T` (`b_e^T u_e =
/// div u_e`), plus `sum_a lambda' t V_a theta_a theta_a^T` with the
/// nodal volume `V_a = sum_e A_e / 3` and `theta_a = sum_e (A_e / 3) b_e
/// / V_a` over the triangles around node `a`. Returns the error and the
/// number of node pairs the two stiffnesses couple.
fn averaged_nodal_t3_cylinder_error(material: &Material) -> (f64, usize, usize) {
    use contact2d::assembly::element_stiffness_matrix;
    let (nr, nt) = (8, 16);
    let map = |[s, t]: [f64; 2]| {
        let r = A + (B - A) * s;
        let theta = std::f64::consts::FRAC_PI_2 * t;
        [r * theta.cos(), r * theta.sin()]
    };
    let mesh = grid(Fill::Only(ElementKind::Triangle3), nr, nt, map);
    let n = 2 * mesh.node_count();
    let lambda = material.constitutive_matrix()[0][1];
    let t = material.thickness();
    let mut k = vec![vec![0.0; n]; n];
    let mut standard_pairs = std::collections::BTreeSet::new();
    let mut volume = vec![0.0; mesh.node_count()];
    let mut theta: Vec<std::collections::BTreeMap<usize, f64>> =
        vec![Default::default(); mesh.node_count()];
    for (e, element) in mesh.elements().iter().enumerate() {
        let nodes = element.nodes();
        let p = mesh.element_coordinates(e).unwrap();
        let twice_area =
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
        let area = 0.5 * twice_area;
        let b = [
            (p[1][1] - p[2][1]) / twice_area,
            (p[2][0] - p[1][0]) / twice_area,
            (p[2][1] - p[0][1]) / twice_area,
            (p[0][0] - p[2][0]) / twice_area,
            (p[0][1] - p[1][1]) / twice_area,
            (p[1][0] - p[0][0]) / twice_area,
        ];
        let ke = element_stiffness_matrix(ElementKind::Triangle3, &p, material).unwrap();
        for i in 0..6 {
            for j in 0..6 {
                let (gi, gj) = (2 * nodes[i / 2] + i % 2, 2 * nodes[j / 2] + j % 2);
                k[gi][gj] += ke[i][j] - lambda * t * area * b[i] * b[j];
                standard_pairs.insert((nodes[i / 2], nodes[j / 2]));
            }
        }
        for &a in nodes {
            volume[a] += area / 3.0;
            for (i, bi) in b.iter().enumerate() {
                *theta[a].entry(2 * nodes[i / 2] + i % 2).or_default() += area / 3.0 * bi;
            }
        }
    }
    let mut averaged_pairs = std::collections::BTreeSet::new();
    for a in 0..mesh.node_count() {
        for (&i, &ti) in &theta[a] {
            for (&j, &tj) in &theta[a] {
                k[i][j] += lambda * t * ti * tj / volume[a];
                averaged_pairs.insert((i / 2, j / 2));
            }
        }
    }
    let on = |x: f64, target: f64| (x - target).abs() < 1e-12 * B;
    let mut free = vec![true; n];
    let mut inner = Vec::new();
    for (node, &x) in mesh.nodes().iter().enumerate() {
        if on(x[1], 0.0) {
            free[2 * node + 1] = false;
        }
        if on(x[0], 0.0) {
            free[2 * node] = false;
        }
        if on(x[0].hypot(x[1]), A) {
            inner.push(node);
        }
    }
    let mut load = vec![0.0; n];
    let push = |x: [f64; 2]| {
        let r = x[0].hypot(x[1]);
        [PRESSURE * x[0] / r, PRESSURE * x[1] / r]
    };
    add_edge_traction_field(&mesh, material, &inner, push, &mut load).unwrap();
    let dofs: Vec<usize> = (0..n).filter(|&i| free[i]).collect();
    let kff = faer::Mat::from_fn(dofs.len(), dofs.len(), |i, j| k[dofs[i]][dofs[j]]);
    let f = faer::Mat::from_fn(dofs.len(), 1, |i, _| load[dofs[i]]);
    let x = faer::linalg::solvers::Solve::solve(
        &kff.llt(faer::Side::Lower).expect("positive definite"),
        &f,
    );
    let mut u = vec![0.0; n];
    for (i, &d) in dofs.iter().enumerate() {
        u[d] = x[(i, 0)];
    }
    let radial: f64 = inner
        .iter()
        .map(|&node| {
            let x = mesh.nodes()[node];
            (u[2 * node] * x[0] + u[2 * node + 1] * x[1]) / x[0].hypot(x[1])
        })
        .sum::<f64>()
        / inner.len() as f64;
    let exact = exact_inner_displacement(material.poissons_ratio());
    (
        (radial - exact) / exact,
        standard_pairs.len(),
        averaged_pairs.len(),
    )
}

/// What the averaged nodal volumetric strain would give T3, and at what
/// cost in the stiffness's sparsity (`docs/finite-elements.md`, section 12).
#[test]
fn averaged_nodal_volumetric_strain_unlocks_t3_at_a_wider_pattern() {
    let mut rows = Vec::new();
    for nu in [0.3, 0.49, 0.4999] {
        let (error, standard_pairs, averaged_pairs) =
            averaged_nodal_t3_cylinder_error(&plane_strain(nu));
        eprintln!(
            "nu = {nu}: averaged nodal T3 {:+.2} %; node pairs coupled {standard_pairs} (standard) -> {averaged_pairs}",
            100.0 * error
        );
        rows.push((nu, error, standard_pairs, averaged_pairs));
    }
    // The Q4 mesh of the same nodes couples the nine nodes around each.
    let q4 = grid(Fill::Only(ElementKind::Quadrilateral4), 8, 16, |p| p);
    let mut q4_pairs = std::collections::BTreeSet::new();
    for element in q4.elements() {
        for &a in element.nodes() {
            for &b in element.nodes() {
                q4_pairs.insert((a, b));
            }
        }
    }
    eprintln!("Q4 on the same nodes: {} node pairs", q4_pairs.len());
    for &(nu, error, standard_pairs, averaged_pairs) in &rows {
        assert!(error.abs() < 0.02, "nu = {nu}: {error}");
        // Two elements apart: 2.5 times the standard T3's couplings, about
        // twice the Q4's.
        assert!(averaged_pairs > 2 * standard_pairs);
        assert!(averaged_pairs > q4_pairs.len() * 3 / 2);
    }
}
