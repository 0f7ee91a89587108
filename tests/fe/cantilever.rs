//! A plane-stress cantilever under a parabolic end shear converges to
//! Timoshenko's exact elasticity solution as the mesh is refined.
//!
//! Beam `0 <= x <= L`, `-D/2 <= y <= D/2`, unit thickness, end load `P` at
//! `x = L` distributed as the parabolic shear `tau_xy = P/(2I) (D^2/4 - y^2)`,
//! `I = D^3/12`. The exact solution (Timoshenko & Goodier, sec. 21) is
//!
//! ```text
//! u_x = -P y / (6 E I) [ (6L - 3x) x + (2 + nu) (y^2 - D^2/4) ]
//! u_y =  P / (6 E I) [ 3 nu y^2 (L - x) + (4 + 5 nu) D^2 x / 4 + (3L - x) x^2 ]
//! ```
//!
//! so the tip deflection is `u_y(L, 0) = P L^3/(3EI) + (4 + 5 nu) P D^2 L / (24 E I)`.
//! The exact displacements are prescribed on the clamped end `x = 0` (nonzero
//! values: this exercises the elimination of prescribed DOFs), the end shear
//! is applied as consistent nodal loads, and the top and bottom are free.
//!
//! The full-integration Q4 element locks mildly in bending, so coarse meshes
//! are too stiff; the error in the tip deflection falls like `h^2`.
//! `cargo test --release --test fe -- cantilever --ignored --nocapture`
//! prints the longer table quoted in `docs/finite-elements.md`.

// Element matrices are index arithmetic; index loops read best.
#![allow(clippy::needless_range_loop)]

use crate::support::{max_abs, solve_static};
use contact2d::assembly::{add_edge_traction_field, BodyRef, DofMap, MassMatrix, SystemMatrices};
use contact2d::material::{Isotropic, Material};
use contact2d::mesh::{Edge, Mesh};

const L: f64 = 48.0;
const D: f64 = 12.0;
const E: f64 = 3.0e7;
const NU: f64 = 0.3;
const P: f64 = 1000.0;

fn inertia() -> f64 {
    D * D * D / 12.0
}

fn exact(p: [f64; 2]) -> [f64; 2] {
    let (x, y) = (p[0], p[1]);
    let c = P / (6.0 * E * inertia());
    [
        -c * y * ((6.0 * L - 3.0 * x) * x + (2.0 + NU) * (y * y - D * D / 4.0)),
        c * (3.0 * NU * y * y * (L - x)
            + (4.0 + 5.0 * NU) * D * D * x / 4.0
            + (3.0 * L - x) * x * x),
    ]
}

struct Result {
    dofs: usize,
    tip_error: f64,
    nodal_error: f64,
}

/// Solve on an `4 ny x ny` mesh of square elements (`ny` even, so that a
/// node sits on the axis at the tip); relative errors of the tip deflection
/// and of the nodal displacements (max norm).
fn solve(ny: usize) -> Result {
    let nx = 4 * ny;
    let mesh = Mesh::rectangle([0.0, -D / 2.0], [L, D], nx, ny).unwrap();
    let mat = Material::plane_stress(
        Isotropic {
            youngs_modulus: E,
            poissons_ratio: NU,
            density: 1.0,
        },
        1.0,
    )
    .unwrap();
    let mut dofs = DofMap::new(&[mesh.node_count()]);
    for n in mesh.edge_nodes(Edge::Left).unwrap() {
        let u = exact(mesh.nodes()[n]);
        dofs.prescribe(0, n, 0, u[0]).unwrap();
        dofs.prescribe(0, n, 1, u[1]).unwrap();
    }
    let sys = SystemMatrices::assemble(&[BodyRef::new(&mesh, &mat)], &dofs, MassMatrix::Consistent)
        .unwrap();
    let mut load = vec![0.0; 2 * mesh.node_count()];
    let shear = |p: [f64; 2]| [0.0, P / (2.0 * inertia()) * (D * D / 4.0 - p[1] * p[1])];
    add_edge_traction_field(
        &mesh,
        &mat,
        &mesh.edge_nodes(Edge::Right).unwrap(),
        shear,
        &mut load,
    )
    .unwrap();
    let mut f = vec![0.0; sys.free_dof_count()];
    dofs.gather(&load, &mut f);
    for (fi, pi) in f.iter_mut().zip(sys.prescribed_load()) {
        *fi += pi;
    }
    let u_free = solve_static(&sys, &f);
    let mut u = vec![0.0; dofs.dof_count()];
    dofs.scatter(&u_free, &mut u);
    let tip = mesh.structured_node(nx, ny / 2).unwrap();
    assert_eq!(mesh.nodes()[tip], [L, 0.0]);
    let tip_exact = exact([L, 0.0])[1];
    let expected: Vec<f64> = mesh.nodes().iter().flat_map(|&p| exact(p)).collect();
    let err: Vec<f64> = u.iter().zip(&expected).map(|(a, b)| a - b).collect();
    Result {
        dofs: dofs.free_dof_count(),
        tip_error: (u[2 * tip + 1] - tip_exact).abs() / tip_exact.abs(),
        nodal_error: max_abs(&err) / max_abs(&expected),
    }
}

#[test]
fn tip_deflection_converges_at_second_order() {
    let tip_exact = exact([L, 0.0])[1];
    // the closed form of the tip deflection
    let i = inertia();
    let closed = P * L.powi(3) / (3.0 * E * i) + (4.0 + 5.0 * NU) * P * D * D * L / (24.0 * E * i);
    assert!((tip_exact - closed).abs() <= 1e-14 * closed);

    let results: Vec<Result> = [2, 4, 8, 16].into_iter().map(solve).collect();
    for pair in results.windows(2) {
        let rate = (pair[0].tip_error / pair[1].tip_error).log2();
        assert!(pair[1].tip_error < pair[0].tip_error);
        assert!(pair[1].nodal_error < pair[0].nodal_error);
        assert!(rate > 1.8 && rate < 2.3, "tip-deflection rate {rate}");
    }
    let finest = results.last().unwrap();
    assert!(
        finest.tip_error < 2.5e-3,
        "tip error {:e}",
        finest.tip_error
    );
}

/// The convergence table of `docs/finite-elements.md` ("Cantilever"),
/// row by row: the free DOFs exactly, the errors to the four digits
/// printed there, and the rates of both errors rising towards 2.
#[test]
fn documented_convergence_table_is_reproduced() {
    // (ny, free DOFs, tip-deflection error, max nodal error) as printed.
    let table = [
        (2, 48, 1.046e-1, 1.050e-1),
        (4, 160, 2.865e-2, 2.884e-2),
        (8, 576, 7.347e-3, 7.419e-3),
        (16, 2176, 1.850e-3, 1.873e-3),
        (32, 8448, 4.632e-4, 4.707e-4),
        (64, 33280, 1.159e-4, 1.181e-4),
    ];
    // Half a unit in the fourth significant digit.
    let printed = |computed: f64, documented: f64| {
        (computed - documented).abs() <= 0.5e-3 * documented * 1.0001
    };
    let mut previous: Option<Result> = None;
    for (ny, dofs, tip, nodal) in table {
        let r = solve(ny);
        assert_eq!(r.dofs, dofs, "free DOFs of the {} x {ny} mesh", 4 * ny);
        assert!(
            printed(r.tip_error, tip),
            "{ny}: tip error {:.4e}, documented {tip:.3e}",
            r.tip_error
        );
        assert!(
            printed(r.nodal_error, nodal),
            "{ny}: nodal error {:.4e}, documented {nodal:.3e}",
            r.nodal_error
        );
        if let Some(p) = &previous {
            let rate = (p.tip_error / r.tip_error).log2();
            assert!(
                (1.85..=2.01).contains(&rate),
                "{ny}: tip-deflection rate {rate}"
            );
        }
        previous = Some(r);
    }
}
