//! Random static contact problems: a block of random size, mesh and
//! material on a floor or a tilted half-plane, under gravity in a random
//! direction, with friction in `[0, 1]`, with no support (held only by
//! contact), one pinned node, or a clamped side. `solve_static` never
//! panics; it returns a finite solution that satisfies equilibrium and the
//! contact conditions, or a typed error that leaves the state unchanged;
//! solving again from the solution changes nothing.

use contact2d::mesh::Edge;
use contact2d::prelude::*;
use contact2d::problem::StaticSolution;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::support::finite;

#[derive(Clone, Debug)]
struct Static {
    size: [f64; 2],
    divisions: [usize; 2],
    youngs: f64,
    nu: f64,
    mu: f64,
    gravity_angle: f64,
    tilt: Option<f64>,
    /// 0: none, 1: one node pinned (the bottom-left corner), 2: the left
    /// side clamped.
    support: u8,
}

fn model() -> impl Strategy<Value = Static> {
    (
        (0.02..0.5f64, 0.01..0.3f64),
        (1..10usize, 1..6usize),
        (6.0..11.5f64, 0.0..0.45f64),
        prop_oneof![1 => Just(0.0), 4 => 0.0..1.0f64],
        prop_oneof![2 => Just(0.0), 3 => -std::f64::consts::PI..std::f64::consts::PI],
        prop_oneof![1 => Just(None), 1 => (-0.2..0.2f64).prop_map(Some)],
        0..3u8,
    )
        .prop_map(
            |(size, divisions, (e, nu), mu, gravity_angle, tilt, support)| Static {
                size: [size.0, size.1],
                divisions: [divisions.0, divisions.1],
                youngs: 10f64.powf(e),
                nu,
                mu,
                gravity_angle,
                tilt,
                support,
            },
        )
}

fn build(m: &Static) -> Simulation {
    let mesh = Mesh::rectangle([0.0, 0.0], m.size, m.divisions[0], m.divisions[1]).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let material = Isotropic {
        youngs_modulus: m.youngs,
        poissons_ratio: m.nu,
        density: 1000.0,
    };
    let mut body = Body::new(mesh.clone(), Material::plane_strain(material, 1.0).unwrap());
    match m.support {
        1 => body = body.with_fixed_nodes([bottom[0]]),
        2 => body = body.with_fixed_nodes(mesh.edge_nodes(Edge::Left).unwrap()),
        _ => {}
    }
    let obstacle = match m.tilt {
        None => Obstacle::floor(0.0).unwrap(),
        // Through the lower bottom corner: no initial penetration.
        Some(t) => {
            let x = if t >= 0.0 { 0.0 } else { m.size[0] };
            Obstacle::half_plane([x, 0.0], [t.sin(), t.cos()]).unwrap()
        }
    };
    let mut builder = DynamicContactProblem::builder();
    let id = builder.add_body(body);
    // The clamped nodes are not contact nodes.
    let pairs: Vec<usize> = bottom
        .iter()
        .copied()
        .filter(|&n| m.support != 2 || mesh.nodes()[n][0] > 0.0)
        .filter(|&n| m.support != 1 || n != bottom[0])
        .collect();
    let g = 9.81;
    builder
        .rigid_obstacle(obstacle, id, pairs, m.mu)
        .with_gravity([g * m.gravity_angle.sin(), -g * m.gravity_angle.cos()])
        .with_time_step(1e-4)
        .build()
        .unwrap()
}

/// `(3 n + 1) eps cond(K)`: the relative round-off of a displacement
/// solved with a Cholesky factor of the stiffness (`n` free DOFs; the
/// backward error of the solve is `gamma_{3n+1} |L| |L^T|`, Higham,
/// *Accuracy and Stability of Numerical Algorithms*, Thm. 10.4), the
/// condition number on the free DOFs without the body's free rigid modes
/// (its `free_modes` smallest eigenvalues are zero).
fn solve_resolution(sim: &Simulation, free_modes: usize) -> Result<f64, TestCaseError> {
    let k = sim.integrator().matrices().stiffness();
    let n = k.nrows();
    let mut dense = faer::Mat::<f64>::zeros(n, n);
    for j in 0..n {
        for (&i, &v) in k.row_idx_of_col_raw(j).iter().zip(k.val_of_col(j)) {
            dense[(i, j)] = v;
        }
    }
    let values = dense
        .self_adjoint_eigenvalues(faer::Side::Lower)
        .map_err(|e| TestCaseError::fail(format!("eigenvalues of K: {e:?}")))?;
    let largest = values.last().copied().unwrap_or(0.0);
    match values.get(free_modes) {
        Some(&smallest) if smallest > 0.0 => {
            Ok((3 * n + 1) as f64 * f64::EPSILON * largest / smallest)
        }
        other => Err(TestCaseError::fail(format!(
            "K is not positive definite beyond its {free_modes} rigid modes: {other:?}"
        ))),
    }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Equilibrium of an unsupported block: the contact forces carry the
/// weight.
fn balances_the_weight(
    m: &Static,
    sim: &Simulation,
    solution: &StaticSolution,
    solve: &str,
) -> Result<(), TestCaseError> {
    if m.support == 0 {
        let weight = 1000.0 * m.size[0] * m.size[1] * 9.81;
        let [fx, fy] = solution.contact_resultant(sim);
        let (gx, gy) = (m.gravity_angle.sin(), -m.gravity_angle.cos());
        prop_assert!(
            (fx + weight * gx).hypot(fy + weight * gy) <= 1e-9 * weight,
            "{solve} solve: resultant ({fx:e}, {fy:e}) against the weight {weight:e}"
        );
    }
    Ok(())
}

fn run(m: Static) -> Result<(), TestCaseError> {
    let mut sim = build(&m);
    // Displacements (and gaps) are resolved to (3 n + 1) eps cond(K) of
    // their size: 1e-13 on a square-element block, 1e-7 and more on the
    // slender clamped beams and stretched elements the generator makes
    // (measured: a gap of 1.2e-7 of the displacement where eps cond(K) is
    // 1.7e-9, with 48 DOFs).
    let free_modes = match m.support {
        0 => 3,
        1 => 1,
        _ => 0,
    };
    let resolution_u = solve_resolution(&sim, free_modes)?;
    let tol_u = 1e-7f64.max(resolution_u);
    let before = sim.displacement().to_vec();
    let first = match sim.solve_static() {
        Ok(s) => s,
        Err(e) => {
            prop_assert!(matches!(e, Error::Static(_)), "{e}");
            prop_assert!(
                sim.displacement() == before.as_slice(),
                "a failed solve changed the state"
            );
            return Ok(());
        }
    };
    finite("displacement", first.displacement.iter().copied())?;
    let c = &first.contact;
    finite(
        "forces",
        c.normal_force.iter().chain(&c.tangential_force).copied(),
    )?;
    finite("gaps", c.gap.iter().chain(&c.slip).copied())?;
    // The contact conditions, relative to the solution's own scales; the
    // forces' also to the weight, since a clamped block that hangs clear of
    // the plane has only round-off forces (`Pt = 4e-33` N with `Pn = 0`
    // against a weight of 47 N).
    let weight = 1000.0 * m.size[0] * m.size[1] * 9.81;
    let pmax = max_abs(&c.normal_force)
        .max(max_abs(&c.tangential_force))
        .max(weight);
    let lmax = max_abs(&first.displacement).max(max_abs(&c.gap));
    for j in 0..c.gap.len() {
        let (pn, pt, gap) = (c.normal_force[j], c.tangential_force[j], c.gap[j]);
        prop_assert!(pn >= -1e-9 * pmax, "pair {j}: Pn = {pn:e} (max {pmax:e})");
        // Gaps carry the round-off of the displacement (see below).
        prop_assert!(
            gap >= -tol_u * lmax,
            "pair {j}: gap = {gap:e} (scale {lmax:e}, resolution {tol_u:e})"
        );
        prop_assert!(
            pn == 0.0 || (gap / lmax).min(pn / pmax).abs() <= tol_u,
            "pair {j}: gap {gap:e} and Pn {pn:e} both nonzero (scale {lmax:e}, resolution {tol_u:e})"
        );
        prop_assert!(
            pt.abs() <= m.mu * pn + 1e-9 * pmax,
            "pair {j}: |Pt| = {:e} > mu Pn = {:e}",
            pt.abs(),
            m.mu * pn
        );
    }
    balances_the_weight(&m, &sim, &first, "first")?;
    // Solving again from the equilibrium changes nothing, to the round-off
    // of the first solve: `eps cond(K)` of the displacement, and the forces
    // to that resolution times the stiffness.
    let second = match sim.solve_static() {
        Ok(s) => s,
        Err(e) => return Err(TestCaseError::fail(format!("second solve: {e}"))),
    };
    balances_the_weight(&m, &sim, &second, "second")?;
    let umax = max_abs(&first.displacement);
    let du = first
        .displacement
        .iter()
        .zip(&second.displacement)
        .fold(0.0f64, |d, (a, b)| d.max((a - b).abs()));
    let dp = c
        .normal_force
        .iter()
        .zip(&second.contact.normal_force)
        .chain(
            c.tangential_force
                .iter()
                .zip(&second.contact.tangential_force),
        )
        .fold(0.0f64, |d, (a, b)| d.max((a - b).abs()));
    // The forces come from elastic deformations, which can be 1e-7 of a
    // rigid motion that closes an initial gap (a block settling on a tilted
    // plane): the round-off of the displacement, times the stiffness
    // (E per unit thickness), bounds their change.
    let resolution = resolution_u.max(1e-12) * m.youngs * lmax;
    let force_change = 1e-8 * pmax + resolution;
    prop_assert!(
        dp <= force_change,
        "second solve changed a force by {dp:e} (max {pmax:e}, resolution {resolution:e})"
    );
    // A sticking pair's force may change by the round-off allowed above,
    // which moves its node by that force times the node's compliance,
    // about 1/E per unit thickness (measured 3.6 / E: a slender pinned
    // beam whose sticking nodes moved 2e-18 m for 3e-8 N, against
    // |u| = 1.4e-11 m).
    let moved_by_forces = 10.0 * force_change / m.youngs;
    prop_assert!(
        du <= tol_u * umax + moved_by_forces,
        "second solve moved by {du:e} (|u| {umax:e}, resolution {tol_u:e}, by the force change {moved_by_forces:e})"
    );
    Ok(())
}

fuzz!(statics, statics_long, 60, model(), run);
