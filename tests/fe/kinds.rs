//! Every element kind (T3, Q4, T6, Q8, Q9, and meshes mixing kinds of one
//! order): the patch test on distorted (for quadratic kinds curved) meshes,
//! the cantilever's L2 convergence rates, and the lumped masses.

// Element matrices are index arithmetic; index loops read best.
#![allow(clippy::needless_range_loop)]

use crate::support::solve_static;
use contact2d::assembly::{
    add_body_force, add_edge_traction_field, element_stress_at_centroid, BodyRef, DofMap,
    MassMatrix, SystemMatrices,
};
use contact2d::element::{ElementKind, GAUSS_3X3, TRIANGLE_6};
use contact2d::material::{Isotropic, Material};
use contact2d::mesh::{Element, Mesh};

/// What fills each cell of a structured grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fill {
    /// One element of this kind per cell (a triangle kind: two per cell).
    Only(ElementKind),
    /// Quadrilaterals of the first kind in even columns, two triangles of
    /// the second in odd ones.
    Mixed(ElementKind, ElementKind),
}

impl Fill {
    fn order(self) -> usize {
        match self {
            Fill::Only(k) | Fill::Mixed(k, _) => k.order(),
        }
    }
}

/// An `nx x ny` grid of cells on the unit square, node `(s, t)` of the
/// lattice (spacing `1 / nx`, or `1 / (2 nx)` for quadratic kinds) at
/// `map(s, t)`; the nodes no element uses (the centres of Q8 cells) are
/// left out.
pub fn grid(fill: Fill, nx: usize, ny: usize, map: impl Fn([f64; 2]) -> [f64; 2]) -> Mesh {
    let r = fill.order();
    let (mx, my) = (r * nx, r * ny);
    let lattice = |i: usize, j: usize| j * (mx + 1) + i;
    let mut elements: Vec<(ElementKind, Vec<usize>)> = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let kind = match fill {
                Fill::Only(k) => k,
                Fill::Mixed(quad, tri) => {
                    if i % 2 == 0 {
                        quad
                    } else {
                        tri
                    }
                }
            };
            let (i0, j0) = (r * i, r * j);
            let c = [
                lattice(i0, j0),
                lattice(i0 + r, j0),
                lattice(i0 + r, j0 + r),
                lattice(i0, j0 + r),
            ];
            if r == 1 {
                match kind {
                    ElementKind::Quadrilateral4 => elements.push((kind, c.to_vec())),
                    _ => {
                        elements.push((kind, vec![c[0], c[1], c[2]]));
                        elements.push((kind, vec![c[0], c[2], c[3]]));
                    }
                }
                continue;
            }
            let mid = [
                lattice(i0 + 1, j0),
                lattice(i0 + 2, j0 + 1),
                lattice(i0 + 1, j0 + 2),
                lattice(i0, j0 + 1),
            ];
            let centre = lattice(i0 + 1, j0 + 1);
            match kind {
                ElementKind::Quadrilateral9 => {
                    let mut nodes = c.to_vec();
                    nodes.extend(mid);
                    nodes.push(centre);
                    elements.push((kind, nodes));
                }
                ElementKind::Quadrilateral8 => {
                    let mut nodes = c.to_vec();
                    nodes.extend(mid);
                    elements.push((kind, nodes));
                }
                _ => {
                    elements.push((kind, vec![c[0], c[1], c[2], mid[0], mid[1], centre]));
                    elements.push((kind, vec![c[0], c[2], c[3], centre, mid[2], mid[3]]));
                }
            }
        }
    }
    let mut number = vec![usize::MAX; (mx + 1) * (my + 1)];
    let mut nodes = Vec::new();
    for j in 0..=my {
        for i in 0..=mx {
            let k = lattice(i, j);
            if elements.iter().any(|(_, e)| e.contains(&k)) {
                number[k] = nodes.len();
                nodes.push(map([i as f64 / mx as f64, j as f64 / my as f64]));
            }
        }
    }
    let elements = elements
        .into_iter()
        .map(|(kind, e)| {
            let local: Vec<usize> = e.iter().map(|&k| number[k]).collect();
            Element::new(kind, &local).unwrap()
        })
        .collect();
    Mesh::from_elements(nodes, elements).unwrap()
}

/// Every fill the tests run: each kind alone and the mixtures.
pub const FILLS: [Fill; 8] = [
    Fill::Only(ElementKind::Triangle3),
    Fill::Only(ElementKind::Quadrilateral4),
    Fill::Only(ElementKind::Triangle6),
    Fill::Only(ElementKind::Quadrilateral8),
    Fill::Only(ElementKind::Quadrilateral9),
    Fill::Mixed(ElementKind::Quadrilateral4, ElementKind::Triangle3),
    Fill::Mixed(ElementKind::Quadrilateral9, ElementKind::Triangle6),
    Fill::Mixed(ElementKind::Quadrilateral8, ElementKind::Triangle6),
];

fn material(nu: f64) -> Material {
    Material::plane_stress(
        Isotropic {
            youngs_modulus: 200.0,
            poissons_ratio: nu,
            density: 3.0,
        },
        0.5,
    )
    .unwrap()
}

/// The displacement of every element node, element by element.
fn element_displacement(element: &Element, u: &[f64]) -> Vec<f64> {
    element
        .nodes()
        .iter()
        .flat_map(|&n| [u[2 * n], u[2 * n + 1]])
        .collect()
}

#[test]
fn every_kind_passes_the_displacement_patch_test_on_distorted_meshes() {
    let mat = material(0.3);
    // A smooth distortion that leaves the boundary where it is: interior
    // nodes move, quadratic edges curve.
    let map = |[s, t]: [f64; 2]| {
        let bump = (std::f64::consts::PI * s).sin() * (std::f64::consts::PI * t).sin();
        [
            2.0 * s + 0.2 * bump * (3.0 * t).cos(),
            t + 0.12 * bump * (2.0 * s).sin(),
        ]
    };
    let (u0, g) = ([1e-3, -2e-3], [[2e-3, -1e-3], [0.5e-3, 3e-3]]);
    let exact = |p: [f64; 2]| {
        [
            u0[0] + g[0][0] * p[0] + g[0][1] * p[1],
            u0[1] + g[1][0] * p[0] + g[1][1] * p[1],
        ]
    };
    let d = mat.constitutive_matrix();
    let strain = [g[0][0], g[1][1], g[0][1] + g[1][0]];
    let stress: Vec<f64> = (0..3)
        .map(|r| (0..3).map(|c| d[r][c] * strain[c]).sum())
        .collect();
    for fill in FILLS {
        let mesh = grid(fill, 4, 3, map);
        let mut dofs = DofMap::new(&[mesh.node_count()]);
        let boundary = mesh.boundary_nodes();
        assert!(
            boundary.len() < mesh.node_count(),
            "{fill:?}: no interior node"
        );
        for n in boundary {
            let u = exact(mesh.nodes()[n]);
            dofs.prescribe(0, n, 0, u[0]).unwrap();
            dofs.prescribe(0, n, 1, u[1]).unwrap();
        }
        let sys =
            SystemMatrices::assemble(&[BodyRef::new(&mesh, &mat)], &dofs, MassMatrix::Consistent)
                .unwrap();
        let u_free = solve_static(&sys, sys.prescribed_load());
        let mut u = vec![0.0; dofs.dof_count()];
        dofs.scatter(&u_free, &mut u);
        for (n, &p) in mesh.nodes().iter().enumerate() {
            let e = exact(p);
            for c in 0..2 {
                assert!(
                    (u[2 * n + c] - e[c]).abs() < 1e-14,
                    "{fill:?} node {n}: {} vs {}",
                    u[2 * n + c],
                    e[c]
                );
            }
        }
        for (k, element) in mesh.elements().iter().enumerate() {
            let coords = mesh.element_coordinates(k).unwrap();
            let s = element_stress_at_centroid(
                element.kind(),
                &coords,
                &mat,
                &element_displacement(element, &u),
            )
            .unwrap();
            for c in 0..3 {
                assert!(
                    (s[c] - stress[c]).abs() < 1e-12 * stress[c].abs().max(1.0),
                    "{fill:?} element {k}: {s:?} vs {stress:?}"
                );
            }
        }
    }
}

#[test]
fn lumped_masses_are_positive_and_sum_to_the_mass_for_every_kind() {
    let mat = material(0.3);
    for fill in FILLS {
        let mesh = grid(fill, 3, 2, |[s, t]| [2.0 * s + 0.3 * t, t + 0.1 * s]);
        let dofs = DofMap::new(&[mesh.node_count()]);
        let sys = SystemMatrices::assemble(&[BodyRef::new(&mesh, &mat)], &dofs, MassMatrix::Lumped)
            .unwrap();
        let lumped = sys.lumped_mass_diagonal().unwrap();
        assert!(lumped.iter().all(|&m| m > 0.0), "{fill:?}: {lumped:?}");
        // The map's image is a parallelogram of area 2 - 0.03.
        let mass = mat.density() * mat.thickness() * 1.97;
        let total: f64 = lumped.iter().step_by(2).sum();
        assert!(
            (total - mass).abs() < 1e-12 * mass,
            "{fill:?}: {total} vs {mass}"
        );
    }
}

#[test]
fn body_forces_sum_to_the_weight_and_edge_chains_may_list_middle_nodes() {
    let mat = material(0.3);
    for fill in FILLS {
        let mesh = grid(fill, 3, 2, |[s, t]| [2.0 * s + 0.3 * t, t + 0.1 * s]);
        let mut load = vec![0.0; 2 * mesh.node_count()];
        add_body_force(&mesh, &mat, [1.0, -2.0], &mut load).unwrap();
        let volume = mat.thickness() * 1.97;
        let fx: f64 = load.iter().step_by(2).sum();
        let fy: f64 = load.iter().skip(1).step_by(2).sum();
        assert!(
            (fx - volume).abs() < 1e-13 && (fy + 2.0 * volume).abs() < 1e-13,
            "{fill:?}"
        );
        // The bottom edge (t = 0), with and without its middle nodes.
        let mut bottom: Vec<usize> = (0..mesh.node_count())
            .filter(|&n| (mesh.nodes()[n][1] - 0.05 * mesh.nodes()[n][0]).abs() < 1e-14)
            .collect();
        bottom.sort_by(|&a, &b| mesh.nodes()[a][0].total_cmp(&mesh.nodes()[b][0]));
        let ends: Vec<usize> = bottom.iter().copied().step_by(fill.order()).collect();
        let traction = |x: [f64; 2]| [x[0], 1.0];
        let mut all = vec![0.0; 2 * mesh.node_count()];
        add_edge_traction_field(&mesh, &mat, &bottom, traction, &mut all).unwrap();
        let mut corners = vec![0.0; 2 * mesh.node_count()];
        add_edge_traction_field(&mesh, &mat, &ends, traction, &mut corners).unwrap();
        assert_eq!(all, corners, "{fill:?}");
        // The resultant of ts = (x, 1) along the chord from (0, 0) to (2, 0.1).
        let length = 2.0f64.hypot(0.1);
        let fy: f64 = all.iter().skip(1).step_by(2).sum();
        let fx: f64 = all.iter().step_by(2).sum();
        assert!((fy - mat.thickness() * length).abs() < 1e-13, "{fill:?}");
        assert!((fx - mat.thickness() * length).abs() < 1e-13, "{fill:?}");
    }
}

/// The cantilever of `cantilever.rs` (Timoshenko's solution) on `4 ny x ny`
/// cells; the relative L2 error of the displacement and the number of free
/// DOFs.
fn cantilever_l2_error(fill: Fill, ny: usize) -> (f64, usize) {
    const L: f64 = 48.0;
    const D: f64 = 12.0;
    const P: f64 = 1000.0;
    const E: f64 = 3.0e7;
    const NU: f64 = 0.3;
    let inertia = D * D * D / 12.0;
    let exact = |p: [f64; 2]| {
        let (x, y) = (p[0], p[1]);
        let c = P / (6.0 * E * inertia);
        [
            -c * y * ((6.0 * L - 3.0 * x) * x + (2.0 + NU) * (y * y - D * D / 4.0)),
            c * (3.0 * NU * y * y * (L - x)
                + (4.0 + 5.0 * NU) * D * D * x / 4.0
                + (3.0 * L - x) * x * x),
        ]
    };
    let mat = Material::plane_stress(
        Isotropic {
            youngs_modulus: E,
            poissons_ratio: NU,
            density: 1.0,
        },
        1.0,
    )
    .unwrap();
    let mesh = grid(fill, 4 * ny, ny, |[s, t]| [L * s, D * (t - 0.5)]);
    let mut dofs = DofMap::new(&[mesh.node_count()]);
    let mut tip: Vec<usize> = Vec::new();
    for (n, &p) in mesh.nodes().iter().enumerate() {
        if p[0] == 0.0 {
            let u = exact(p);
            dofs.prescribe(0, n, 0, u[0]).unwrap();
            dofs.prescribe(0, n, 1, u[1]).unwrap();
        } else if p[0] == L {
            tip.push(n);
        }
    }
    tip.sort_by(|&a, &b| mesh.nodes()[a][1].total_cmp(&mesh.nodes()[b][1]));
    let sys = SystemMatrices::assemble(&[BodyRef::new(&mesh, &mat)], &dofs, MassMatrix::Consistent)
        .unwrap();
    let mut load = vec![0.0; 2 * mesh.node_count()];
    let shear = |p: [f64; 2]| [0.0, P / (2.0 * inertia) * (D * D / 4.0 - p[1] * p[1])];
    add_edge_traction_field(&mesh, &mat, &tip, shear, &mut load).unwrap();
    let mut f = vec![0.0; sys.free_dof_count()];
    dofs.gather(&load, &mut f);
    for (fi, pi) in f.iter_mut().zip(sys.prescribed_load()) {
        *fi += pi;
    }
    let u_free = solve_static(&sys, &f);
    let mut u = vec![0.0; dofs.dof_count()];
    dofs.scatter(&u_free, &mut u);
    // L2 norms by a rule finer than the elements' own.
    let (mut error, mut norm) = (0.0, 0.0);
    for (k, element) in mesh.elements().iter().enumerate() {
        let kind = element.kind();
        let coords = mesh.element_coordinates(k).unwrap();
        let ue = element_displacement(element, &u);
        let rule: &[([f64; 2], f64)] = if kind.is_triangle() {
            &TRIANGLE_6
        } else {
            &GAUSS_3X3
        };
        for &([xi, eta], w) in rule {
            let n = kind.shape_functions(xi, eta);
            let (mut x, mut uh) = ([0.0; 2], [0.0; 2]);
            for a in 0..kind.node_count() {
                for c in 0..2 {
                    x[c] += n[a] * coords[a][c];
                    uh[c] += n[a] * ue[2 * a + c];
                }
            }
            let dv = w * kind.jacobian_determinant(&coords, xi, eta);
            let ux = exact(x);
            error += dv * ((uh[0] - ux[0]).powi(2) + (uh[1] - ux[1]).powi(2));
            norm += dv * (ux[0] * ux[0] + ux[1] * ux[1]);
        }
    }
    ((error / norm).sqrt(), dofs.free_dof_count())
}

/// The rates of the L2 error between the meshes `ny` and `2 ny`.
fn rates(fill: Fill, sizes: &[usize]) -> Vec<(usize, usize, f64, f64)> {
    let errors: Vec<(usize, f64, usize)> = sizes
        .iter()
        .map(|&ny| {
            let (e, dofs) = cantilever_l2_error(fill, ny);
            (ny, e, dofs)
        })
        .collect();
    errors
        .windows(2)
        .map(|w| (w[1].0, w[1].2, w[1].1, (w[0].1 / w[1].1).log2()))
        .collect()
}

#[test]
fn cantilever_l2_rates_are_two_for_linear_and_three_for_quadratic_kinds() {
    for fill in FILLS {
        // Linear kinds reach their rate later (T3 and the mixed mesh are
        // at 1.94 and 1.88 between 8 and 16 cells across); the T6 meshes
        // are still above theirs between 4 and 8 (3.57, falling: 3.44
        // between 8 and 16), their h^4 term not yet negligible.
        let sizes: &[usize] = if fill.order() == 1 { &[8, 16] } else { &[4, 8] };
        let table = rates(fill, sizes);
        let expected = (fill.order() + 1) as f64;
        let (_, _, _, rate) = *table.last().unwrap();
        assert!(
            rate > expected - 0.15 && rate < expected + 0.6,
            "{fill:?}: L2 rate {rate}, expected {expected} ({table:?})"
        );
    }
}

/// The table of `docs/finite-elements.md` and `docs/validation.md`:
/// `cargo test --release --test fe -- kinds --ignored --nocapture`.
#[test]
#[ignore = "prints the documented table"]
fn print_the_l2_convergence_table() {
    for fill in FILLS {
        let sizes: &[usize] = &[1, 2, 4, 8, 16];
        for (ny, dofs, error, rate) in rates(fill, sizes) {
            println!("{fill:?} ny {ny:2} dofs {dofs:5} L2 error {error:.3e} rate {rate:.2}");
        }
    }
}
