//! Rayleigh damping `C = a M + b K` (`Body::with_rayleigh_damping`): a free
//! bar vibrating in its first and second axial modes decays at the modal
//! damping ratio `a / (2 omega) + b omega / 2`; the damping work closes the
//! energy balance to round-off, with and without contact; every step
//! satisfies the damped scheme's equations (also for `gamma > 1/2`, the
//! lumped mass and with impulses); `a = b = 0` is the undamped run bit for
//! bit; invalid coefficients are refused, naming the body.

use contact2d::assembly::{BodyRef, DofMap, SystemMatrices};
use contact2d::integrator::{ImpactCorrection, IntegratorError, RayleighDamping};
use contact2d::prelude::*;
use contact2d::problem::{Motion, ProblemError};
use std::f64::consts::PI;

const LENGTH: f64 = 1.0;
const HEIGHT: f64 = 0.05;
const NX: usize = 20;

fn steel() -> Material {
    Material::plane_stress(
        Isotropic {
            youngs_modulus: 2.0e11,
            poissons_ratio: 0.0,
            density: 7800.0,
        },
        0.01,
    )
    .unwrap()
}

fn bar() -> Mesh {
    Mesh::rectangle([0.0, 0.0], [LENGTH, HEIGHT], NX, 1).unwrap()
}

/// Frequency of the free bar's axial mode `k` in the discrete model (linear
/// elements, consistent mass: `u_j = cos(k pi j / N)` is an exact
/// eigenvector with `omega^2 = (c/h)^2 6 (1 - cos theta) / (2 + cos theta)`,
/// `theta = k pi / N`), checked against `K` and `M` themselves.
fn axial_mode(k: usize) -> (f64, Vec<f64>) {
    let mesh = bar();
    let c = steel().bar_wave_speed();
    let h = LENGTH / NX as f64;
    let theta = k as f64 * PI / NX as f64;
    let omega = (c / h) * (6.0 * (1.0 - theta.cos()) / (2.0 + theta.cos())).sqrt();
    let mut shape = vec![0.0; 2 * mesh.node_count()];
    for (node, x) in mesh.nodes().iter().enumerate() {
        shape[2 * node] = (k as f64 * PI * x[0] / LENGTH).cos();
    }
    let dofs = DofMap::new(&[mesh.node_count()]);
    let material = steel();
    let matrices = SystemMatrices::assemble(
        &[BodyRef::new(&mesh, &material)],
        &dofs,
        MassMatrix::Consistent,
    )
    .unwrap();
    let (mut k_shape, mut m_shape) = (vec![0.0; shape.len()], vec![0.0; shape.len()]);
    matrices.stiffness_and_mass_times(&shape, &mut k_shape, &shape, &mut m_shape);
    let scale = k_shape.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for (kx, mx) in k_shape.iter().zip(&m_shape) {
        assert!(
            (kx - omega * omega * mx).abs() <= 1e-10 * scale,
            "mode {k}: not an eigenvector"
        );
    }
    (omega, shape)
}

/// The decay rate of the peaks of `y` (sampled every `dt`): parabolic
/// interpolation of each maximum, then a least-squares line through
/// `ln(peak)` against the peak's time.
fn peak_decay_rate(y: &[f64], dt: f64) -> f64 {
    let mut points = Vec::new();
    for n in 1..y.len() - 1 {
        let (a, b, c) = (y[n - 1], y[n], y[n + 1]);
        if b > a && b >= c && b > 0.0 {
            let curvature = a - 2.0 * b + c;
            let offset = 0.5 * (a - c) / curvature;
            let peak = b - 0.25 * (a - c) * offset;
            points.push(((n as f64 + offset) * dt, peak.ln()));
        }
    }
    assert!(points.len() >= 5, "too few peaks: {}", points.len());
    let m = points.len() as f64;
    let (st, sl) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mt, ml) = (st / m, sl / m);
    let (mut num, mut den) = (0.0, 0.0);
    for &(t, l) in &points {
        num += (t - mt) * (l - ml);
        den += (t - mt) * (t - mt);
    }
    -num / den
}

/// Run the free bar from mode `k` (amplitude 1e-5 m) with damping `a`,
/// `b` for `periods` periods at 100 steps each; returns the measured
/// damping ratio and checks the energy balance at every step.
fn measured_damping_ratio(k: usize, a: f64, b: f64, periods: usize) -> (f64, f64) {
    let (omega, shape) = axial_mode(k);
    let displacement: Vec<f64> = shape.iter().map(|s| 1e-5 * s).collect();
    let body = Body::new(bar(), steel())
        .with_initial_displacement_field(displacement)
        .with_rayleigh_damping(a, b);
    let dt = 2.0 * PI / omega / 100.0;
    let mut sim = DynamicContactProblem::builder()
        .body(body)
        .with_integrator(KimKwak::trapezoidal())
        .with_time_step(dt)
        .build()
        .unwrap();
    let mut end = vec![sim.displacement()[0]];
    let mut previous_work = 0.0;
    for step in 0..100 * periods {
        sim.step().unwrap();
        end.push(sim.displacement()[0]);
        let e = sim.energies();
        assert!(
            e.relative_residual().abs() < 1e-10,
            "mode {k}, step {step}: relative residual {:e} ({e:?})",
            e.relative_residual()
        );
        assert!(
            e.damping_work <= previous_work,
            "damping work must decrease"
        );
        previous_work = e.damping_work;
    }
    let zeta = peak_decay_rate(&end, dt) / omega;
    let expected = a / (2.0 * omega) + b * omega / 2.0;
    (zeta, expected)
}

#[test]
fn a_free_bar_decays_at_the_modal_damping_ratio_of_two_modes() {
    let (w1, w2) = (axial_mode(1).0, axial_mode(2).0);
    let zeta = 0.02;
    let cases = [
        (
            "Rayleigh, 2 % at both",
            2.0 * zeta * w1 * w2 / (w1 + w2),
            2.0 * zeta / (w1 + w2),
        ),
        ("mass-proportional", 2.0 * 0.03 * w1, 0.0),
        ("stiffness-proportional", 0.0, 2.0 * 0.03 / w2),
    ];
    for (name, a, b) in cases {
        for k in [1, 2] {
            let (measured, expected) = measured_damping_ratio(k, a, b, 12);
            println!(
                "{name}, mode {k}: zeta measured {measured:.6}, a/(2w) + bw/2 = {expected:.6}"
            );
            assert!(
                (measured - expected).abs() <= 0.02 * expected,
                "{name}, mode {k}: measured {measured}, expected {expected}"
            );
        }
    }
}

/// A bar at `v0` against a rigid wall at `x = 0` (touching at `t = 0`).
fn bar_on_wall(integrator: KimKwak, damping: Option<(f64, f64)>) -> Simulation {
    let mesh = bar();
    let left = mesh.edge_nodes(Edge::Left).unwrap();
    let mut body = Body::new(mesh, steel()).with_initial_velocity([-1.0, 0.0]);
    if let Some((a, b)) = damping {
        body = body.with_rayleigh_damping(a, b);
    }
    let wall = Obstacle::half_plane([0.0, 0.0], [1.0, 0.0]).unwrap();
    let dt = 0.5 * (LENGTH / NX as f64) / steel().bar_wave_speed();
    DynamicContactProblem::builder()
        .body(body)
        .rigid_obstacle(wall, 0, left, 0.2)
        .with_integrator(integrator)
        .with_time_step(dt)
        .build()
        .unwrap()
}

/// Damping that gives about 5 % at the first axial mode.
fn wall_damping() -> (f64, f64) {
    let (w1, w2) = (axial_mode(1).0, axial_mode(2).0);
    (2.0 * 0.05 * w1 * w2 / (w1 + w2), 2.0 * 0.05 / (w1 + w2))
}

#[test]
fn with_contact_the_damping_work_closes_the_balance() {
    for mass in [MassMatrix::Consistent, MassMatrix::Lumped] {
        let mut sim = bar_on_wall(
            KimKwak::trapezoidal().with_mass_matrix(mass),
            Some(wall_damping()),
        );
        let mut impulse_steps = 0;
        for step in 0..400 {
            let o = sim.step().unwrap();
            impulse_steps += o.normal_impulse.iter().any(|&x| x != 0.0) as usize;
            let e = sim.energies();
            assert!(
                e.relative_residual().abs() < 1e-10,
                "{mass:?}, step {step}: {:e} {e:?}",
                e.relative_residual()
            );
        }
        let e = sim.energies();
        assert!(impulse_steps > 0 && e.contact_work != 0.0);
        // Damping took a visible share of the initial energy.
        assert!(-e.damping_work > 1e-3 * e.initial, "{e:?}");
    }
}

#[test]
fn zero_damping_is_the_undamped_run_bit_for_bit() {
    for integrator in [KimKwak::trapezoidal(), KimKwak::new(0.3025, 0.6).unwrap()] {
        let mut plain = bar_on_wall(integrator, None);
        let mut zero = bar_on_wall(integrator, Some((0.0, 0.0)));
        for _ in 0..300 {
            plain.step().unwrap();
            zero.step().unwrap();
            assert_eq!(plain.displacement(), zero.displacement());
            assert_eq!(plain.velocity(), zero.velocity());
            assert_eq!(plain.energies(), zero.energies());
            assert_eq!(zero.energies().damping_work, 0.0);
        }
    }
}

/// Every step of the damped scheme, read back from the state:
/// with `V1+ = (2/dt)(U3 - U1) - V3` (eq. 43), the impulses' law
/// `M V1+ = M V1 + D^T I`, and the weighted residual
/// `M (V3 - V1+)/dt + C ((1 - gamma) V1+ + gamma V3)
///  + K (U1 + gamma dt V1+ + beta dt (V3 - V1+)) = D^T P`.
#[test]
fn every_step_satisfies_the_damped_scheme() {
    let (a, b) = wall_damping();
    let cases = [
        ("trapezoidal", KimKwak::trapezoidal(), a, b),
        (
            "paper's damped scheme",
            KimKwak::new(0.3025, 0.6).unwrap(),
            a,
            b,
        ),
        (
            "2 beta = gamma = 0.6, mass damping",
            KimKwak::new(0.3, 0.6).unwrap(),
            a,
            0.0,
        ),
        (
            "2 beta = gamma = 0.6",
            KimKwak::new(0.3, 0.6).unwrap(),
            a,
            b,
        ),
        (
            "lumped, gamma = 0.6",
            KimKwak::new(0.3025, 0.6)
                .unwrap()
                .with_mass_matrix(MassMatrix::Lumped),
            a,
            b,
        ),
        (
            "no impact correction",
            KimKwak::new(0.3025, 0.6)
                .unwrap()
                .with_impact_correction(ImpactCorrection::None),
            a,
            b,
        ),
    ];
    let max_abs = |x: &[f64]| x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for (name, integrator, a, b) in cases {
        let mut sim = bar_on_wall(integrator, Some((a, b)));
        let (beta, gamma, dt) = (integrator.beta(), integrator.gamma(), sim.time_step());
        let n = sim.integrator().displacement().len();
        let mut impulse_steps = 0;
        for step in 0..200 {
            let u1 = sim.integrator().displacement().to_vec();
            let v1 = sim.integrator().velocity().to_vec();
            let o = sim.step().unwrap().clone();
            impulse_steps += o.normal_impulse.iter().any(|&x| x != 0.0) as usize;
            let integrator = sim.integrator();
            let (u3, v3) = (integrator.displacement(), integrator.velocity());
            let matrices = integrator.matrices();
            let contact = sim.contact();
            let (mut dp, mut di) = (vec![0.0; n], vec![0.0; n]);
            for j in 0..contact.len() {
                for (row, p, i) in [
                    (
                        contact.normal_row(j),
                        o.contact.normal_force[j],
                        o.normal_impulse[j],
                    ),
                    (
                        contact.tangent_row(j),
                        o.contact.tangential_force[j],
                        o.tangential_impulse[j],
                    ),
                ] {
                    for &(l, c) in row.entries() {
                        let dof = contact.contact_dofs()[l];
                        dp[dof] += c * p;
                        di[dof] += c * i;
                    }
                }
            }
            let vp: Vec<f64> = (0..n)
                .map(|i| (2.0 / dt) * (u3[i] - u1[i]) - v3[i])
                .collect();
            let times = |x: &[f64]| {
                let (mut kx, mut mx) = (vec![0.0; n], vec![0.0; n]);
                matrices.stiffness_times(x, &mut kx);
                matrices.mass_times(x, &mut mx);
                (kx, mx)
            };
            let (_, mvp) = times(&vp);
            let (_, mv1) = times(&v1);
            let law: Vec<f64> = (0..n).map(|i| mvp[i] - mv1[i] - di[i]).collect();
            let scale = max_abs(&mv1) + max_abs(&di) + max_abs(&mvp);
            assert!(
                max_abs(&law) <= 1e-9 * scale,
                "{name}, step {step}: impulse law"
            );
            let acceleration: Vec<f64> = (0..n).map(|i| (v3[i] - vp[i]) / dt).collect();
            let weighted_velocity: Vec<f64> = (0..n)
                .map(|i| (1.0 - gamma) * vp[i] + gamma * v3[i])
                .collect();
            let weighted_displacement: Vec<f64> = (0..n)
                .map(|i| u1[i] + gamma * dt * vp[i] + beta * dt * (v3[i] - vp[i]))
                .collect();
            let (_, ma) = times(&acceleration);
            let (kv, mv) = times(&weighted_velocity);
            let (ku, _) = times(&weighted_displacement);
            // The largest term of the equation, the damping forces as they enter.
            let scale = [
                max_abs(&ma),
                a * max_abs(&mv),
                b * max_abs(&kv),
                max_abs(&ku),
                max_abs(&dp),
            ]
            .into_iter()
            .fold(0.0, f64::max);
            for i in 0..n {
                let residual = ma[i] + a * mv[i] + b * kv[i] + ku[i] - dp[i];
                assert!(
                    residual.abs() <= 1e-9 * scale,
                    "{name}, step {step}, DOF {i}: residual {residual:e} (scale {scale:e})"
                );
            }
        }
        if integrator.impact_correction() == ImpactCorrection::Paper {
            assert!(impulse_steps > 0, "{name}: the run has impulses");
        }
    }
}

#[test]
fn gamma_above_one_half_still_dissipates_with_damping() {
    // The residual is the scheme's numerical dissipation: never positive.
    let mut sim = bar_on_wall(KimKwak::new(0.3025, 0.6).unwrap(), Some(wall_damping()));
    for step in 0..400 {
        sim.step().unwrap();
        let e = sim.energies();
        assert!(e.relative_residual() < 1e-10, "step {step}: {e:?}");
        assert!(e.damping_work <= 0.0);
    }
}

#[test]
fn invalid_damping_is_refused_naming_the_body() {
    for (a, b) in [
        (-1.0, 0.0),
        (0.0, -1e-9),
        (f64::NAN, 0.0),
        (0.0, f64::INFINITY),
    ] {
        let error = DynamicContactProblem::builder()
            .body(Body::new(bar(), steel()))
            .body(Body::new(bar(), steel()).with_rayleigh_damping(a, b))
            .with_time_step(1e-6)
            .build()
            .unwrap_err();
        assert!(
            matches!(
                error,
                contact2d::Error::Integrator(IntegratorError::InvalidRayleighDamping {
                    body: 1,
                    ..
                })
            ),
            "{error:?}"
        );
        assert!(error.to_string().contains("body 1"), "{error}");
    }
    // The coefficients are printed in scientific notation (a tiny negative
    // one was a 300-digit decimal).
    let error = DynamicContactProblem::builder()
        .body(Body::new(bar(), steel()).with_rayleigh_damping(-1e-300, 0.0))
        .with_time_step(1e-6)
        .build()
        .unwrap_err();
    assert!(error.to_string().contains("a = -1e-300"), "{error}");
    // A finite coefficient so large that M* overflows: the error says that
    // the damping may be the cause (it named only the time step and the
    // material).
    let error = DynamicContactProblem::builder()
        .body(Body::new(bar(), steel()).with_rayleigh_damping(0.0, 1e300))
        .with_time_step(1e-6)
        .build()
        .unwrap_err();
    assert!(
        error
            .to_string()
            .contains("Rayleigh damping coefficient too large"),
        "{error}"
    );
    // With a prescribed motion: refused (not in the scheme yet).
    let driven = Body::new(bar(), steel())
        .with_rayleigh_damping(10.0, 0.0)
        .with_prescribed_motion(Motion::velocity(Edge::Left, [1.0, 0.0]).only_x());
    let error = DynamicContactProblem::builder()
        .body(driven)
        .with_time_step(1e-6)
        .build()
        .unwrap_err();
    assert!(
        matches!(
            error,
            contact2d::Error::Problem(ProblemError::InvalidMotion { body: 0, .. })
        ),
        "{error:?}"
    );
    // The integrator's own type: one pair of coefficients per body.
    let dofs = DofMap::new(&[4]);
    assert!(matches!(
        RayleighDamping::per_body(&dofs, &[[1.0, 0.0], [1.0, 0.0]]),
        Err(IntegratorError::RayleighDampingLength {
            found: 2,
            expected: 1,
            ..
        })
    ));
}
