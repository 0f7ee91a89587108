//! Lemke's method: random SPD and P-matrix problems, classic hard cases,
//! scale invariance, warm start.

use crate::support::*;
use contact2d::lcp::{Lcp, LcpError, LcpSolution, LcpSolver, Lemke, LemkeVariant};
use faer::{Col, Mat};
use proptest::prelude::*;

const VARIANTS: [LemkeVariant; 2] = [LemkeVariant::Dense, LemkeVariant::Basis];

fn lcp_from(a: &[&[f64]], q: &[f64]) -> Lcp {
    let n = q.len();
    Lcp::new(
        Mat::from_fn(n, n, |i, j| a[i][j]),
        Col::from_fn(n, |i| q[i]),
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn lemke_solves_random_spd(n in 1usize..=40, seed in any::<u64>()) {
        let mut rng = Rng(seed);
        let lcp = lcp_with(spd(n, &mut rng, 0.01), &mut rng);
        for v in VARIANTS {
            let sol = Lemke::new().with_variant(v).solve(&lcp, None).unwrap();
            assert_solves(&lcp, &sol, 1e-10);
        }
    }

    #[test]
    fn lemke_solves_random_nonsymmetric_p_matrices(n in 1usize..=40, seed in any::<u64>()) {
        let mut rng = Rng(seed);
        let lcp = lcp_with(p_matrix(n, &mut rng), &mut rng);
        let mut z = Vec::new();
        for v in VARIANTS {
            let sol = Lemke::new().with_variant(v).solve(&lcp, None).unwrap();
            assert_solves(&lcp, &sol, 1e-10);
            z.push(sol.z().to_vec());
        }
        // P-matrix: the solution is unique, so both variants agree.
        prop_assert!(rel_diff(&z[0], &z[1]) < 1e-9);
    }

    #[test]
    fn lemke_solves_random_frictional(nc in 1usize..=13, seed in any::<u64>()) {
        solves_random_frictional(nc, seed);
    }
}

/// The acceptance of the random frictional LCPs is the solver's own
/// verification, relative to the terms of each row (see `docs/lcp.md`,
/// "Tolerances"): a test stricter than the solver (`1e-10` against the
/// default `1e-9`) failed on results the solver rightly accepts.
fn solves_random_frictional(nc: usize, seed: u64) {
    let mut rng = Rng(seed);
    let f = frictional(nc, &mut rng, 0.5);
    for v in VARIANTS {
        let mut lemke = Lemke::new().with_variant(v);
        let tol = lemke.tolerance();
        let sol = lemke.solve(f.lcp(), None).unwrap();
        assert_solves(f.lcp(), &sol, tol);
        let r = f.residual(&sol);
        assert!(r <= tol, "{v:?}: frictional residual {r:e}");
    }
}

/// The case of the proptest above that gave `w = -1.3e-11` in a row of
/// scale `0.1`: a relative `1.3e-10`, within the solver's `1e-9`.
#[test]
fn random_frictional_regression_nc8() {
    solves_random_frictional(8, 14255516909164627070);
}

/// Murty's example: `M` lower triangular with 1 on the diagonal and 2
/// below, `q = -1`: Lemke's method with the covering vector of ones and the
/// lexicographic rule makes `2^n` pivots.
fn murty(n: usize) -> Lcp {
    let m = Mat::from_fn(n, n, |i, j| {
        if i == j {
            1.0
        } else if j < i {
            2.0
        } else {
            0.0
        }
    });
    Lcp::new(m, Col::from_fn(n, |_| -1.0)).unwrap()
}

#[test]
fn murty_exponential_example() {
    for v in VARIANTS {
        let lcp = murty(8);
        // The default covering vector of ones takes the exponential path.
        let sol = Lemke::new().with_variant(v).solve(&lcp, None).unwrap();
        assert_solves(&lcp, &sol, 1e-12);
        // The unique solution is z = e_1.
        let mut expect = vec![0.0; 8];
        expect[0] = 1.0;
        assert!(rel_diff(sol.z(), &expect) < 1e-14, "{:?}", sol.z());
        assert_eq!(sol.pivots(), 256, "{v:?}");
        // The path does not depend on units.
        let s = 3.7e-9;
        let scaled = Lcp::new(
            Mat::from_fn(8, 8, |i, j| s * lcp.matrix()[(i, j)]),
            Col::from_fn(8, |i| s * lcp.q()[i]),
        )
        .unwrap();
        let sol = Lemke::new().with_variant(v).solve(&scaled, None).unwrap();
        assert_eq!(sol.pivots(), 256, "{v:?}");
        // Another covering vector finds it at once.
        let lcp2 = lcp
            .clone()
            .with_covering_vector(vec![1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 10.0])
            .unwrap();
        let sol = Lemke::new().with_variant(v).solve(&lcp2, None).unwrap();
        assert_solves(&lcp2, &sol, 1e-12);
        assert!(sol.pivots() < 256);
    }
}

#[test]
fn murty_file_matches() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/murty8.json");
    let lcp = contact2d::lcp::read_lcp_json(std::fs::File::open(path).unwrap()).unwrap();
    let m = murty(8);
    assert_eq!(lcp.dim(), 8);
    for i in 0..8 {
        assert_eq!(lcp.q()[i], m.q()[i]);
        for j in 0..8 {
            assert_eq!(lcp.matrix()[(i, j)], m.matrix()[(i, j)]);
        }
    }
}

#[test]
fn pivot_limit_reports_residual() {
    let err = Lemke::new()
        .with_pivot_limit(Some(10))
        .solve(&murty(8), None)
        .unwrap_err();
    match err {
        LcpError::PivotLimit { pivots, residual } => {
            assert_eq!(pivots, 10);
            assert!(residual.is_finite() && residual > 0.0);
        }
        e => panic!("unexpected {e:?}"),
    }
}

#[test]
fn degenerate_problem_does_not_cycle() {
    // Cycles under a naive (first index) ratio test.
    let lcp = lcp_from(
        &[&[2.0, 3.0, -1.0], &[-1.0, 1.0, 2.0], &[3.0, -1.0, 1.0]],
        &[-1.0, -1.0, -1.0],
    );
    for v in VARIANTS {
        let sol = Lemke::new().with_variant(v).solve(&lcp, None).unwrap();
        assert_solves(&lcp, &sol, 1e-12);
        assert!(sol.pivots() < 20);
    }
}

#[test]
fn highly_degenerate_problems_terminate() {
    // q with many zeros and repeated rows: every ratio test ties.
    let mut rng = Rng(7);
    for n in [5, 12, 30] {
        let base = spd(n, &mut rng, 0.1);
        let q = Col::from_fn(n, |i| if i % 3 == 0 { -1.0 } else { 0.0 });
        let lcp = Lcp::new(base, q).unwrap();
        for v in VARIANTS {
            let sol = Lemke::new().with_variant(v).solve(&lcp, None).unwrap();
            assert_solves(&lcp, &sol, 1e-10);
        }
    }
}

#[test]
fn infeasible_problem_is_ray_termination() {
    let lcp = lcp_from(&[&[-1.0, 0.0], &[0.0, -1.0]], &[-1.0, -1.0]);
    for v in VARIANTS {
        let e = Lemke::new().with_variant(v).solve(&lcp, None).unwrap_err();
        assert!(matches!(e, LcpError::RayTermination { .. }), "{e:?}");
    }
    let n = 10;
    let lcp = Lcp::new(-Mat::<f64>::identity(n, n), Col::from_fn(n, |_| -1.0)).unwrap();
    let e = Lemke::new().solve(&lcp, None).unwrap_err();
    assert!(matches!(e, LcpError::RayTermination { .. }), "{e:?}");
}

#[test]
fn nonnegative_q_takes_zero_pivots() {
    let mut rng = Rng(3);
    let a = p_matrix(6, &mut rng);
    let q = Col::from_fn(6, |i| i as f64 * 0.5);
    let lcp = Lcp::new(a, q).unwrap();
    for v in VARIANTS {
        let sol = Lemke::new().with_variant(v).solve(&lcp, None).unwrap();
        assert_eq!(sol.pivots(), 0);
        assert!(sol.z().iter().all(|&z| z == 0.0));
        assert_eq!(sol.w(), &[0.0, 0.5, 1.0, 1.5, 2.0, 2.5]);
    }
    // The empty problem.
    let lcp = Lcp::new(Mat::zeros(0, 0), Col::zeros(0)).unwrap();
    let sol = Lemke::new().solve(&lcp, None).unwrap();
    assert_eq!(sol.dim(), 0);
}

#[test]
fn non_finite_input_is_invalid() {
    let mut m = Mat::<f64>::identity(3, 3);
    m[(0, 2)] = f64::NAN;
    assert!(matches!(
        Lcp::new(m, Col::zeros(3)),
        Err(LcpError::InvalidProblem { .. })
    ));
    let q = Col::from_fn(3, |i| if i == 1 { f64::NEG_INFINITY } else { 1.0 });
    assert!(matches!(
        Lcp::new(Mat::identity(3, 3), q),
        Err(LcpError::InvalidProblem { .. })
    ));
}

fn scaled(lcp: &Lcp, d1: &[f64], d2: &[f64]) -> Lcp {
    let n = lcp.dim();
    let a = Mat::from_fn(n, n, |i, j| d1[i] * lcp.matrix()[(i, j)] * d2[j]);
    let q = Col::from_fn(n, |i| d1[i] * lcp.q()[i]);
    Lcp::new(a, q).unwrap()
}

#[test]
fn scale_invariance_uniform() {
    let mut rng = Rng(11);
    for (k, lcp) in [
        lcp_with(spd(25, &mut rng, 0.01), &mut rng),
        lcp_with(p_matrix(25, &mut rng), &mut rng),
        frictional(8, &mut rng, 0.2).lcp().clone().without_blocks(),
    ]
    .iter()
    .enumerate()
    {
        for v in VARIANTS {
            let base = Lemke::new().with_variant(v).solve(lcp, None).unwrap();
            for e in -12..=12 {
                let s = 10f64.powi(e);
                let d = vec![s; lcp.dim()];
                let one = vec![1.0; lcp.dim()];
                let sl = scaled(lcp, &d, &one);
                let sol = Lemke::new().with_variant(v).solve(&sl, None).unwrap();
                assert_solves(&sl, &sol, 1e-10);
                let diff = rel_diff(sol.z(), base.z());
                assert!(diff < 1e-9, "problem {k} {v:?} s = {s:e}: {diff:e}");
                assert_eq!(sol.pivots(), base.pivots(), "problem {k} s = {s:e}");
            }
        }
    }
}

#[test]
fn scale_invariance_diagonal() {
    let mut rng = Rng(12);
    for (k, lcp) in [
        lcp_with(spd(20, &mut rng, 0.01), &mut rng),
        lcp_with(p_matrix(20, &mut rng), &mut rng),
    ]
    .iter()
    .enumerate()
    {
        let n = lcp.dim();
        for v in VARIANTS {
            let base = Lemke::new().with_variant(v).solve(lcp, None).unwrap();
            for trial in 0..8 {
                let d1: Vec<f64> = (0..n).map(|_| 10f64.powf(rng.range(-6.0, 6.0))).collect();
                let d2: Vec<f64> = (0..n).map(|_| 10f64.powf(rng.range(-6.0, 6.0))).collect();
                let sl = scaled(lcp, &d1, &d2);
                let sol = Lemke::new().with_variant(v).solve(&sl, None).unwrap();
                assert_solves(&sl, &sol, 1e-10);
                let back: Vec<f64> = sol.z().iter().zip(&d2).map(|(z, d)| z * d).collect();
                let diff = rel_diff(&back, base.z());
                assert!(diff < 1e-8, "problem {k} {v:?} trial {trial}: {diff:e}");
            }
        }
    }
}

/// A change of units of the frictional LCP: lengths in units of `lambda`
/// metres and forces in units of `phi` newtons (`Q` scales by
/// `phi / lambda`, `Rn, Rt` by `1 / lambda`), so `Pn, Tp` scale by
/// `1 / phi`.
#[test]
fn frictional_lcp_does_not_depend_on_units() {
    let mut rng = Rng(13);
    for nc in [3, 8, 15, 30] {
        let data = frictional_data(nc, &mut rng, 0.3);
        let f = data.lcp();
        let mu = &data.mu;
        for v in VARIANTS {
            let base = Lemke::new()
                .with_variant(v)
                .with_retry(false)
                .solve(f.lcp(), None)
                .unwrap();
            let zmax = base.z().iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for e1 in [-6, -3, 0, 3, 6] {
                for e2 in [-6, 0, 6] {
                    let (lambda, phi) = (10f64.powi(e1) * 1.7, 10f64.powi(e2) * 0.3);
                    let k = phi / lambda;
                    let g = contact2d::contact::FrictionalContactLcp::new(
                        (&data.q * k).as_ref(),
                        (&data.r / lambda).as_ref(),
                        mu,
                    )
                    .unwrap();
                    let sol = Lemke::new()
                        .with_variant(v)
                        .with_retry(false)
                        .solve(g.lcp(), None)
                        .unwrap();
                    assert_solves(g.lcp(), &sol, 1e-10);
                    assert_eq!(
                        sol.pivots(),
                        base.pivots(),
                        "nc {nc} {v:?} lambda {lambda:e} phi {phi:e}"
                    );
                    // Compare Pn and Tp (Sm is not unique).
                    for j in 0..nc {
                        for c in 0..2 {
                            let i = 3 * j + c;
                            assert!(
                                (sol.z()[i] * phi - base.z()[i]).abs() <= 1e-9 * zmax,
                                "nc {nc} {v:?} lambda {lambda:e} phi {phi:e}"
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn custom_covering_vector() {
    let mut rng = Rng(5);
    let lcp = lcp_with(spd(15, &mut rng, 0.05), &mut rng);
    let base = Lemke::new().solve(&lcp, None).unwrap();
    let d: Vec<f64> = (0..15).map(|_| rng.range(0.1, 10.0)).collect();
    for v in VARIANTS {
        let sol = Lemke::new()
            .with_covering_vector(d.clone())
            .with_variant(v)
            .solve(&lcp, None)
            .unwrap();
        assert_solves(&lcp, &sol, 1e-10);
        assert!(rel_diff(sol.z(), base.z()) < 1e-10);
    }
    assert!(Lemke::new()
        .with_covering_vector(vec![1.0, 0.0])
        .check_settings()
        .is_err());
    assert!(Lemke::new()
        .with_covering_vector(vec![1.0, f64::NAN])
        .check_settings()
        .is_err());
    let wrong = Lemke::new()
        .with_covering_vector(vec![1.0; 3])
        .solve(&lcp, None);
    assert!(matches!(wrong, Err(LcpError::InvalidProblem { .. })));
}

#[test]
fn warm_start_same_solution_fewer_pivots() {
    let mut rng = Rng(21);
    let n = 40;
    let a = spd(n, &mut rng, 0.05);
    let q0 = vector(n, &mut rng, -1.0, 1.0);
    let dq = vector(n, &mut rng, -1.0, 1.0);
    for v in VARIANTS {
        for pivoting in [false, true] {
            let mut warm = Lemke::new().with_variant(v).with_warm_pivoting(pivoting);
            let mut cold = Lemke::new().with_variant(v);
            let mut ws = LcpSolution::new();
            let (mut pw, mut pc, mut reused, mut changed) = (0, 0, 0, 0);
            for step in 0..40 {
                let t = step as f64 * 0.004;
                let q = Col::from_fn(n, |i| q0[i] + t * dq[i]);
                let lcp = Lcp::new(a.clone(), q).unwrap();
                let before = ws.basic_z().to_vec();
                warm.solve_into(&lcp, &mut ws, step > 0).unwrap();
                let cs = cold.solve(&lcp, None).unwrap();
                assert_solves(&lcp, &ws, 1e-10);
                assert!(rel_diff(ws.z(), cs.z()) < 1e-10, "step {step}");
                pw += ws.pivots();
                pc += cs.pivots();
                if step > 0 && before != ws.basic_z() {
                    changed += 1;
                }
                if ws.warm_started() {
                    reused += 1;
                    if !pivoting {
                        assert_eq!(ws.pivots(), 0);
                    }
                }
            }
            assert!(changed > 0, "the active set must change along the sequence");
            assert!(pw < pc, "{v:?} {pivoting}: warm {pw} vs cold {pc} pivots");
            assert!(reused >= 20, "{v:?}: warm start used {reused} times");
            if pivoting {
                // Every step after the first is warm: the active set changes
                // by a few unknowns, which takes a few pivots.
                assert_eq!(reused, 39);
                assert!(pw * 5 < pc, "{v:?}: warm {pw} vs cold {pc} pivots");
            }
        }
    }
}

/// A warm start from a basis far from the new solution still returns the
/// verified solution (pivoting from it, or cold).
#[test]
fn warm_start_from_a_distant_basis() {
    let mut rng = Rng(22);
    for n in [10, 40] {
        for v in VARIANTS {
            let a = spd(n, &mut rng, 0.05);
            let lcp1 = Lcp::new(a.clone(), vector(n, &mut rng, -1.0, 1.0)).unwrap();
            let lcp2 = Lcp::new(a, vector(n, &mut rng, -1.0, 1.0)).unwrap();
            let mut s = Lemke::new().with_variant(v);
            let mut sol = LcpSolution::new();
            s.solve_into(&lcp1, &mut sol, false).unwrap();
            s.solve_into(&lcp2, &mut sol, true).unwrap();
            assert_solves(&lcp2, &sol, 1e-10);
            let cold = Lemke::new().solve(&lcp2, None).unwrap();
            assert!(rel_diff(sol.z(), cold.z()) < 1e-10);
        }
    }
}

#[test]
fn warm_start_of_other_dimension_is_ignored() {
    let mut rng = Rng(2);
    let small = lcp_with(spd(5, &mut rng, 0.1), &mut rng);
    let big = lcp_with(spd(9, &mut rng, 0.1), &mut rng);
    let mut s = Lemke::new();
    let prev = s.solve(&small, None).unwrap();
    let sol = s.solve(&big, Some(&prev)).unwrap();
    assert!(!sol.warm_started());
    assert_solves(&big, &sol, 1e-10);
}

#[test]
fn error_leaves_solution_unchanged() {
    let mut rng = Rng(9);
    let good = lcp_with(spd(4, &mut rng, 0.1), &mut rng);
    let bad = lcp_from(
        &[
            &[-1.0, 0.0, 0.0, 0.0],
            &[0.0, -1.0, 0.0, 0.0],
            &[0.0, 0.0, -1.0, 0.0],
            &[0.0, 0.0, 0.0, -1.0],
        ],
        &[-1.0, -1.0, -1.0, -1.0],
    );
    let mut s = Lemke::new();
    let mut sol = LcpSolution::new();
    s.solve_into(&good, &mut sol, false).unwrap();
    let before = (sol.z().to_vec(), sol.w().to_vec(), sol.pivots());
    assert!(s.solve_into(&bad, &mut sol, true).is_err());
    assert_eq!((sol.z().to_vec(), sol.w().to_vec(), sol.pivots()), before);
}

#[test]
fn boxed_trait_object() {
    let mut solvers: Vec<Box<dyn LcpSolver>> = vec![
        Box::new(Lemke::new()),
        Box::new(Lemke::new().with_variant(LemkeVariant::Dense)),
    ];
    let lcp = murty(4);
    for s in &mut solvers {
        assert_eq!(s.name(), "lemke");
        let sol = s.solve(&lcp, None).unwrap();
        assert_solves(&lcp, &sol, 1e-12);
    }
    assert!(Lemke::new().with_tolerance(0.0).check_settings().is_err());
    assert!(Lemke::new()
        .with_pivot_tolerance(2.0)
        .check_settings()
        .is_err());
}

/// Positive semidefinite (rank-deficient, plus a skew part) problems with a
/// solution by construction (`q = w0 - A z0`, `z0 . w0 = 0`): Lemke must
/// find one (a ray would prove infeasibility for such matrices).
#[test]
fn feasible_semidefinite_problems_are_solved() {
    for seed in 0..80u64 {
        let mut rng = Rng(seed);
        let n = [5usize, 20, 60, 120][seed as usize % 4];
        let r = 1 + (rng.next_u64() as usize % n);
        let b = Mat::from_fn(n, r, |_, _| rng.range(-1.0, 1.0));
        let mut a = Mat::from_fn(n, n, |i, j| {
            (0..r).map(|k| b[(i, k)] * b[(j, k)]).sum::<f64>()
        });
        if seed % 3 == 0 {
            let k = Mat::from_fn(n, n, |_, _| rng.range(-1.0, 1.0));
            a = Mat::from_fn(n, n, |i, j| a[(i, j)] + k[(i, j)] - k[(j, i)]);
        }
        let z0: Vec<f64> = (0..n)
            .map(|_| {
                if rng.uniform() < 0.4 {
                    rng.range(0.0, 2.0)
                } else {
                    0.0
                }
            })
            .collect();
        let w0: Vec<f64> = (0..n)
            .map(|i| {
                if z0[i] == 0.0 && rng.uniform() < 0.5 {
                    rng.range(0.0, 1.0)
                } else {
                    0.0
                }
            })
            .collect();
        let q = Col::from_fn(n, |i| {
            w0[i] - (0..n).map(|j| a[(i, j)] * z0[j]).sum::<f64>()
        });
        let lcp = Lcp::new(a, q).unwrap();
        for v in VARIANTS {
            let sol = Lemke::new().with_variant(v).solve(&lcp, None).unwrap();
            assert_solves(&lcp, &sol, 1e-9);
        }
    }
}

/// Semidefinite problems with a zero row and `q_i < 0` there have no
/// solution: every one must be reported as a ray, never as solved.
#[test]
fn infeasible_semidefinite_problems_are_rays() {
    for seed in 0..60u64 {
        let mut rng = Rng(seed);
        let n = [5usize, 20, 60][seed as usize % 3];
        let mut a = Mat::<f64>::zeros(n, n);
        for i in 0..n / 2 {
            let (x, y) = (2 * i, 2 * i + 1);
            let s = rng.range(0.5, 2.0);
            a[(x, y)] = s;
            a[(y, x)] = -s;
        }
        for j in 0..n {
            a[(n - 1, j)] = 0.0;
        }
        let q = Col::from_fn(n, |i| {
            if i == n - 1 {
                -1.0
            } else {
                rng.range(-1.0, 1.0)
            }
        });
        let lcp = Lcp::new(a, q).unwrap();
        let r = Lemke::new().solve(&lcp, None);
        assert!(
            matches!(r, Err(LcpError::RayTermination { .. })),
            "seed {seed}: {r:?}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1024, ..ProptestConfig::default() })]

    /// Arbitrary matrices (most are not P-matrices; entries include 0 and
    /// values near 1e-300 and 1e300): whatever happens, no panic, and an
    /// `Ok` is a verified solution.
    #[test]
    fn never_ok_for_a_non_solution(n in 1usize..=10, seed in any::<u64>()) {
        let mut rng = crate::support::Rng(seed);
        let special = [0.0, 1.0, -1.0, 1e-300, -1e-300, 1e300, -1e300, 1e-8, -2.0];
        let pick = |rng: &mut crate::support::Rng| {
            if rng.uniform() < 0.3 {
                special[(rng.next_u64() % special.len() as u64) as usize]
            } else {
                rng.range(-2.0, 2.0)
            }
        };
        let a = Mat::from_fn(n, n, |_, _| pick(&mut rng));
        let q = Col::from_fn(n, |_| pick(&mut rng));
        let lcp = Lcp::new(a, q).unwrap();
        let solvers: Vec<Box<dyn LcpSolver>> = vec![
            Box::new(Lemke::new()),
            Box::new(Lemke::new().with_variant(LemkeVariant::Dense)),
            Box::new(contact2d::lcp::Pgs::new().with_max_iterations(100)),
        ];
        for mut s in solvers {
            if let Ok(sol) = s.solve(&lcp, None) {
                let r = contact2d::lcp::residual(&lcp, sol.z(), sol.w());
                prop_assert!(r <= 1e-9, "{}: residual {r}", s.name());
                prop_assert!(sol.z().iter().all(|&z| z >= 0.0));
            }
        }
    }
}
