//! Every public constructor that takes user numbers: an error or a usable
//! value, never a panic; a usable value answers further calls with finite
//! numbers.

use contact2d::assembly::{
    add_body_force, element_consistent_mass, element_lumped_mass, element_stiffness,
    element_stiffness_matrix, element_stress, von_mises,
};
use contact2d::contact::FrictionalContactLcp;
use contact2d::lcp::{Lcp, LcpError, LemkeVariant};
use contact2d::mesh::Edge;
use contact2d::prelude::*;
use faer::{Col, Mat};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::support::{count, finite, number};

/// What a valid mesh must answer without panicking, with finite numbers.
pub fn usable_mesh(mesh: &Mesh) -> Result<(), TestCaseError> {
    finite("node", mesh.nodes().iter().flatten().copied())?;
    let h = mesh.characteristic_length();
    finite("characteristic length", [h])?;
    prop_assert!(h > 0.0, "characteristic length {h}");
    prop_assert!(!mesh.boundary_edges().is_empty());
    prop_assert!(!mesh.boundary_nodes().is_empty());
    let p = mesh.nodes()[0];
    prop_assert!(mesh.closest_node(p) < mesh.node_count());
    prop_assert!(!mesh.nodes_near(p, h).is_empty());
    for edge in Edge::ALL {
        let _ = mesh.edge_nodes(edge);
    }
    for e in 0..mesh.element_count() {
        let coords = mesh.element_coordinates(e).unwrap();
        let material = steel();
        let kind = mesh.elements()[e].kind();
        let k = element_stiffness_matrix(kind, &coords, &material)
            .map_err(|e| TestCaseError::fail(format!("valid element refused: {e}")))?;
        finite("element stiffness", k.iter().flatten().copied())?;
    }
    let mut load = vec![0.0; 2 * mesh.node_count()];
    add_body_force(mesh, &steel(), [0.0, -9.81], &mut load)
        .map_err(|e| TestCaseError::fail(format!("body force refused: {e}")))?;
    finite("body force", load)?;
    Ok(())
}

fn steel() -> Material {
    Material::plane_stress(
        Isotropic {
            youngs_modulus: 2.0e11,
            poissons_ratio: 0.3,
            density: 7850.0,
        },
        0.01,
    )
    .unwrap()
}

fn point() -> impl Strategy<Value = [f64; 2]> {
    [number(), number()]
}

/// Nodes at distinct points of a grid (perturbed by a thousandth of any
/// number, so some meshes are valid; distinct so that no two nodes fall on
/// one point, see [`coordinate`]) and elements with any indices.
fn mesh_input() -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<[usize; 4]>)> {
    let nodes = prop::collection::vec((number(), number(), any::<bool>()), 0..8).prop_map(|list| {
        let base = [
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [3.0, 0.0],
            [3.0, 1.0],
        ];
        list.into_iter()
            .enumerate()
            .map(|(k, (dx, dy, perturb))| {
                let b = base[k];
                if perturb {
                    [b[0] + 1e-3 * dx, b[1] + 1e-3 * dy]
                } else {
                    b
                }
            })
            .collect()
    });
    let elements = prop::collection::vec(
        prop_oneof![
            4 => Just([0, 1, 2, 3]),
            2 => [0..8usize, 0..8usize, 0..8usize, 0..8usize],
            1 => (any::<usize>(), 0..4usize, 0..4usize, 0..4usize).prop_map(|(a, b, c, d)| [a, b, c, d]),
        ],
        0..4,
    );
    (nodes, elements)
}

fuzz!(mesh_new, mesh_new_long, 64, mesh_input(), |(
    nodes,
    elements,
)| {
    if let Ok(mesh) = Mesh::new(nodes, elements) {
        usable_mesh(&mesh)?;
    }
    Ok(())
});

fuzz!(
    mesh_rectangle,
    mesh_rectangle_long,
    64,
    (point(), point(), count(), count()),
    |(origin, size, nx, ny)| {
        if let Ok(mesh) = Mesh::rectangle(origin, size, nx, ny) {
            usable_mesh(&mesh)?;
        }
        Ok(())
    }
);

fuzz!(
    mesh_structured,
    mesh_structured_long,
    64,
    (
        count(),
        count(),
        [number(), number(), number(), number(), number(), number()]
    ),
    |(nx, ny, a)| {
        // An affine map of the index grid, with any coefficients.
        let map = |i: usize, j: usize| {
            let (i, j) = (i as f64, j as f64);
            [a[0] * i + a[1] * j + a[2], a[3] * i + a[4] * j + a[5]]
        };
        if let Ok(mesh) = Mesh::structured(nx, ny, map) {
            usable_mesh(&mesh)?;
        }
        if let Ok(mesh) = Mesh::mapped(
            nx,
            ny,
            |s| [a[0] * s, a[1]],
            |s| [a[2] * s + a[3], a[4] + a[5]],
        ) {
            usable_mesh(&mesh)?;
        }
        Ok(())
    }
);

fuzz!(
    mesh_transforms,
    mesh_transforms_long,
    64,
    (
        point(),
        number(),
        point(),
        number(),
        point(),
        point(),
        point()
    ),
    |(offset, angle, centre, factor, factors, mirror_point, direction)| {
        let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.02], 3, 2).unwrap();
        for moved in [
            mesh.translated(offset),
            mesh.rotated(angle, centre),
            mesh.scaled(factor),
            mesh.stretched(factors),
            mesh.mirrored(mirror_point, direction),
        ]
        .into_iter()
        .flatten()
        {
            usable_mesh(&moved)?;
        }
        Ok(())
    }
);

fuzz!(
    materials,
    materials_long,
    64,
    (
        number(),
        number(),
        number(),
        number(),
        any::<bool>(),
        prop::collection::vec(number(), 8)
    ),
    |(youngs_modulus, poissons_ratio, density, thickness, strain, u)| {
        let parameters = Isotropic {
            youngs_modulus,
            poissons_ratio,
            density,
        };
        let material = if strain {
            Material::plane_strain(parameters, thickness)
        } else {
            Material::plane_stress(parameters, thickness)
        };
        let Ok(material) = material else {
            return Ok(());
        };
        finite("shear modulus", [material.shear_modulus()])?;
        finite(
            "constitutive matrix",
            material.constitutive_matrix().iter().flatten().copied(),
        )?;
        finite(
            "wave speeds",
            [
                material.bar_wave_speed(),
                material.dilatational_wave_speed(),
                material.shear_wave_speed(),
            ],
        )?;
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let k = element_stiffness(&square, &material)
            .map_err(|e| TestCaseError::fail(format!("stiffness: {e}")))?;
        finite("element stiffness", k.iter().flatten().copied())?;
        let m = element_consistent_mass(&square, &material)
            .map_err(|e| TestCaseError::fail(format!("mass: {e}")))?;
        finite("element mass", m.iter().flatten().copied())?;
        let lumped = element_lumped_mass(&square, &material)
            .map_err(|e| TestCaseError::fail(format!("lumped mass: {e}")))?;
        finite("lumped mass", lumped)?;
        // Any displacement: a stress or an error, never a panic.
        let u: [f64; 8] = u.try_into().unwrap();
        if let Ok(stress) = element_stress(&square, &material, &u) {
            let _ = von_mises(stress, &material);
        }
        Ok(())
    }
);

fuzz!(
    obstacles_and_friction,
    obstacles_and_friction_long,
    64,
    (
        point(),
        point(),
        number(),
        prop::collection::vec(point(), 0..5),
        number(),
        [-10.0..10.0f64, -10.0..10.0f64]
    ),
    |(p, n, height, points, mu, query)| {
        // The enum variants built directly bypass these checks (issue 14
        // defect 1, W1's): only the constructors are fuzzed here.
        for obstacle in [
            Obstacle::half_plane(p, n),
            Obstacle::floor(height),
            Obstacle::polyline(points),
        ]
        .into_iter()
        .flatten()
        {
            let projection = obstacle.project(query);
            if p.iter().chain(&[height]).all(|v| v.abs() < 1e300) {
                finite("projection", [projection.gap])?;
            }
            finite("projection normal", projection.normal)?;
        }
        if let Ok(friction) = Friction::coulomb(mu) {
            let c = friction.coefficient();
            prop_assert!(
                c.is_finite() && (0.0..=Friction::MAX_COEFFICIENT).contains(&c),
                "friction {c}"
            );
        }
        Ok(())
    }
);

fuzz!(
    integrator_settings,
    integrator_settings_long,
    64,
    (number(), number()),
    |(beta, gamma)| {
        for k in [
            KimKwak::new(beta, gamma),
            KimKwak::numerically_damped(gamma),
        ]
        .into_iter()
        .flatten()
        {
            finite("beta, gamma", [k.beta(), k.gamma()])?;
        }
        Ok(())
    }
);

/// A dense matrix of any numbers, or a diagonally dominant one (so that
/// some solves succeed), `n x n`.
fn matrix(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        prop::collection::vec(number(), n * n),
        prop::collection::vec(-1.0..1.0f64, n * n).prop_map(move |mut a| {
            for i in 0..n {
                a[i * n + i] = n as f64 + 1.0;
            }
            a
        }),
    ]
}

fn lcp_input() -> impl Strategy<Value = (usize, Vec<f64>, Vec<f64>, Vec<usize>, Vec<f64>)> {
    (0..6usize).prop_flat_map(|n| {
        (
            Just(n),
            matrix(n),
            prop::collection::vec(number(), n),
            prop::collection::vec(0..4usize, 0..4),
            prop::collection::vec(number(), 0..6),
        )
    })
}

fn solver_options() -> impl Strategy<Value = ([f64; 6], [usize; 2], [bool; 4])> {
    (
        [number(), number(), number(), number(), number(), number()],
        [0..3000usize, 0..3000usize],
        [any::<bool>(); 4],
    )
}

fn solve_all(lcp: &Lcp, options: &([f64; 6], [usize; 2], [bool; 4])) -> Result<(), TestCaseError> {
    let (x, limits, flags) = options;
    let base = || {
        Lemke::new()
            .with_retry(flags[1])
            .with_warm_pivoting(flags[2])
            .with_variant(if flags[3] {
                LemkeVariant::Dense
            } else {
                LemkeVariant::Basis
            })
    };
    // The solvers are not `Clone`: each option is tried on a fresh one,
    // the accepted ones are applied together, and a solver given every
    // option, accepted or not, must refuse to solve if one was refused.
    let n = lcp.dim();
    let lemke_options: [&dyn Fn(Lemke) -> Lemke; 5] = [
        &|l| l.with_pivot_limit(flags[0].then_some(limits[0])),
        &|l| l.with_tolerance(x[0]),
        &|l| l.with_pivot_tolerance(x[1]),
        &|l| l.with_degeneracy_tolerance(x[2]),
        &|l| l.with_covering_vector(vec![x[3]; n]),
    ];
    let (mut lemke, mut lemke_refused) = (base(), false);
    let mut lemke_all = base();
    for option in lemke_options {
        match option(base()).check_settings() {
            Ok(()) => lemke = option(lemke),
            Err(LcpError::InvalidParameter { .. }) => lemke_refused = true,
            Err(e) => return Err(TestCaseError::fail(format!("not InvalidParameter: {e}"))),
        }
        lemke_all = option(lemke_all);
    }
    prop_assert!(lemke.check_settings().is_ok());
    let pgs_options: [&dyn Fn(Pgs) -> Pgs; 3] = [
        &|p| p.with_relaxation(x[4]),
        &|p| p.with_tolerance(x[5]),
        &|p| p.with_max_iterations(limits[1]),
    ];
    let (mut pgs, mut pgs_refused) = (Pgs::new(), false);
    let mut pgs_all = Pgs::new();
    for option in pgs_options {
        match option(Pgs::new()).check_settings() {
            Ok(()) => pgs = option(pgs),
            Err(LcpError::InvalidParameter { .. }) => pgs_refused = true,
            Err(e) => return Err(TestCaseError::fail(format!("not InvalidParameter: {e}"))),
        }
        pgs_all = option(pgs_all);
    }
    prop_assert!(pgs.check_settings().is_ok());
    let refusing: [(&mut dyn LcpSolver, bool); 2] =
        [(&mut lemke_all, lemke_refused), (&mut pgs_all, pgs_refused)];
    for (solver, refused) in refusing {
        if refused {
            prop_assert!(
                matches!(
                    solver.solve(lcp, None),
                    Err(LcpError::InvalidParameter { .. })
                ),
                "a solver with a refused setting solved"
            );
        }
    }
    let solvers: [&mut dyn LcpSolver; 2] = [&mut lemke, &mut pgs];
    for solver in solvers {
        if let Ok(solution) = solver.solve(lcp, None) {
            prop_assert_eq!(solution.z().len(), lcp.dim());
            finite("z", solution.z().iter().copied())?;
            finite("w", solution.w().iter().copied())?;
            // A warm start from it: again an answer or an error.
            let _ = solver.solve(lcp, Some(&solution));
        }
    }
    Ok(())
}

fuzz!(lcps, lcps_long, 64, (lcp_input(), solver_options()), |(
    (n, m, q, blocks, covering),
    options,
)| {
    let matrix = Mat::from_fn(n, n, |i, j| m[i * n + j]);
    let q = Col::from_fn(n, |i| q[i]);
    let Ok(mut lcp) = Lcp::new(matrix, q) else {
        return Ok(());
    };
    if let Ok(with) = lcp.clone().with_blocks(blocks) {
        lcp = with;
    }
    if let Ok(with) = lcp.clone().with_covering_vector(covering) {
        lcp = with;
    }
    let z = vec![1.0; n];
    let mut w = vec![0.0; n];
    let _ = lcp.compute_w(&z, &mut w);
    solve_all(&lcp, &options)
});

fuzz!(
    frictional_lcps,
    frictional_lcps_long,
    64,
    (0..4usize).prop_flat_map(|nc| (
        Just(nc),
        matrix(2 * nc),
        prop::collection::vec(number(), 2 * nc),
        prop::collection::vec(prop_oneof![number(), 0.0..1.0f64], 0..4),
        number(),
        solver_options(),
    )),
    |(nc, m, r, mu, tol, options)| {
        let n = 2 * nc;
        let q = Mat::from_fn(n, n, |i, j| m[i * n + j]);
        let r = Col::from_fn(n, |i| r[i]);
        let Ok(mut lcp) = FrictionalContactLcp::new(q.as_ref(), r.as_ref(), &mu) else {
            return Ok(());
        };
        let _ = lcp.set_status_tolerance(tol);
        finite(
            "scales",
            [
                lcp.length_scale(),
                lcp.force_scale(),
                lcp.status_tolerance(),
            ],
        )?;
        solve_all(lcp.lcp(), &options)?;
        if let Ok(solution) = Lemke::new().solve(lcp.lcp(), None) {
            finite("frictional residual", [lcp.residual(&solution)])?;
        }
        Ok(())
    }
);
