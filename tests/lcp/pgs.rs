//! Projected Gauss–Seidel: agreement with Lemke, block mode on frictional
//! LCPs, errors.

use crate::support::*;
use contact2d::contact::ContactSolution;
use contact2d::lcp::{Lcp, LcpError, LcpSolution, LcpSolver, Lemke, Pgs};
use faer::{Col, Mat};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn pgs_agrees_with_lemke_on_spd(n in 1usize..=40, seed in any::<u64>()) {
        let mut rng = Rng(seed);
        let lcp = lcp_with(spd(n, &mut rng, 0.5), &mut rng);
        let l = Lemke::new().solve(&lcp, None).unwrap();
        let p = Pgs::new().solve(&lcp, None).unwrap();
        assert_solves(&lcp, &p, 1e-10);
        prop_assert!(p.iterations() > 0 || lcp.q().iter().all(|&v| v >= 0.0));
        prop_assert_eq!(p.pivots(), 0);
        prop_assert!(rel_diff(l.z(), p.z()) < 1e-9, "{:e}", rel_diff(l.z(), p.z()));
    }

    #[test]
    fn block_pgs_agrees_with_lemke_on_frictional(nc in 1usize..=12, seed in any::<u64>()) {
        let mut rng = Rng(seed);
        let f = frictional(nc, &mut rng, 0.2);
        let l = Lemke::new().solve(f.lcp(), None).unwrap();
        match Pgs::new().with_max_iterations(2000).solve(f.lcp(), None) {
            Ok(p) => {
                assert_solves(f.lcp(), &p, 1e-10);
                let (mut cl, mut cp) = (ContactSolution::default(), ContactSolution::default());
                f.contact_solution(&l, &mut cl);
                f.contact_solution(&p, &mut cp);
                let (sl, sf) = (f.length_scale(), f.force_scale());
                for j in 0..nc {
                    prop_assert!((cl.normal_force[j] - cp.normal_force[j]).abs() <= 1e-7 * sf);
                    prop_assert!((cl.tangential_force[j] - cp.tangential_force[j]).abs() <= 1e-7 * sf);
                    prop_assert!((cl.gap[j] - cp.gap[j]).abs() <= 1e-7 * sl);
                    prop_assert!((cl.slip[j] - cp.slip[j]).abs() <= 1e-7 * sl);
                }
            }
            // Where it does not converge, it says so.
            Err(LcpError::IterationLimit { iterations, residual }) => {
                prop_assert_eq!(iterations, 2000);
                prop_assert!(residual > 1e-12);
            }
            Err(e) => prop_assert!(false, "unexpected error {e:?}"),
        }
    }
}

#[test]
fn block_pgs_usually_converges_on_frictional() {
    let mut rng = Rng(99);
    let mut ok = 0;
    for _ in 0..20 {
        let f = frictional(10, &mut rng, 0.2);
        if Pgs::new().solve(f.lcp(), None).is_ok() {
            ok += 1;
        }
    }
    assert!(ok >= 15, "block PGS converged on {ok} of 20");
}

#[test]
fn scalar_pgs_rejects_non_positive_diagonal() {
    let m = Mat::from_fn(3, 3, |i, j| if i == j { [2.0, 0.0, 1.0][i] } else { 0.1 });
    let lcp = Lcp::new(m, Col::from_fn(3, |_| -1.0)).unwrap();
    match Pgs::new().solve(&lcp, None) {
        Err(LcpError::NonPositiveDiagonal { index, value }) => {
            assert_eq!(index, 1);
            assert_eq!(value, 0.0);
        }
        r => panic!("unexpected {r:?}"),
    }
    // The frictional LCP has zeros on the scalar diagonal: scalar mode
    // refuses it, block mode solves it.
    let mut rng = Rng(1);
    let f = frictional(4, &mut rng, 0.1);
    let scalar = f.lcp().clone().without_blocks();
    assert!(matches!(
        Pgs::new().solve(&scalar, None),
        Err(LcpError::NonPositiveDiagonal { .. })
    ));
    assert!(Pgs::new().solve(f.lcp(), None).is_ok());
}

#[test]
fn iteration_limit_reports_residual() {
    let mut rng = Rng(4);
    let lcp = lcp_with(spd(30, &mut rng, 0.001), &mut rng);
    let mut s = Pgs::new().with_max_iterations(3);
    let mut sol = LcpSolution::new();
    match s.solve_into(&lcp, &mut sol, false) {
        Err(LcpError::IterationLimit {
            iterations,
            residual,
        }) => {
            assert_eq!(iterations, 3);
            assert!(residual > 1e-12 && residual.is_finite());
        }
        r => panic!("unexpected {r:?}"),
    }
    // Unchanged on error.
    assert_eq!(sol.dim(), 0);
}

#[test]
fn relaxation_and_options() {
    assert!(Pgs::new().with_relaxation(0.0).check_settings().is_err());
    assert!(Pgs::new().with_relaxation(2.0).check_settings().is_err());
    assert!(Pgs::new()
        .with_relaxation(f64::NAN)
        .check_settings()
        .is_err());
    assert!(Pgs::new().with_tolerance(0.0).check_settings().is_err());
    assert!(Pgs::new().with_max_iterations(0).check_settings().is_err());
    let mut rng = Rng(8);
    let lcp = lcp_with(spd(20, &mut rng, 0.5), &mut rng);
    let l = Lemke::new().solve(&lcp, None).unwrap();
    for omega in [0.6, 1.0, 1.4] {
        let p = Pgs::new().with_relaxation(omega).solve(&lcp, None).unwrap();
        assert!(rel_diff(l.z(), p.z()) < 1e-9, "omega {omega}");
    }
}

#[test]
fn pgs_scale_invariance() {
    let mut rng = Rng(17);
    let lcp = lcp_with(spd(15, &mut rng, 0.5), &mut rng);
    let base = Pgs::new().solve(&lcp, None).unwrap();
    for e in [-12, -6, 0, 6, 12] {
        let s = 10f64.powi(e);
        let sl = Lcp::new(
            Mat::from_fn(15, 15, |i, j| s * lcp.matrix()[(i, j)]),
            Col::from_fn(15, |i| s * lcp.q()[i]),
        )
        .unwrap();
        let p = Pgs::new().solve(&sl, None).unwrap();
        assert!(rel_diff(p.z(), base.z()) < 1e-10);
        assert_eq!(p.iterations(), base.iterations());
    }
}

#[test]
fn warm_start_takes_fewer_sweeps() {
    let mut rng = Rng(23);
    let n = 30;
    let a = spd(n, &mut rng, 0.3);
    let q0 = vector(n, &mut rng, -1.0, 1.0);
    let dq = vector(n, &mut rng, -1.0, 1.0);
    let mut warm = Pgs::new();
    let mut ws = LcpSolution::new();
    let (mut iw, mut ic) = (0, 0);
    for step in 0..10 {
        let q = Col::from_fn(n, |i| q0[i] + step as f64 * 1e-3 * dq[i]);
        let lcp = Lcp::new(a.clone(), q).unwrap();
        warm.solve_into(&lcp, &mut ws, step > 0).unwrap();
        assert_eq!(ws.warm_started(), step > 0);
        let c = Pgs::new().solve(&lcp, None).unwrap();
        assert!(rel_diff(ws.z(), c.z()) < 1e-9);
        iw += ws.iterations();
        ic += c.iterations();
    }
    assert!(iw < ic, "warm {iw} vs cold {ic}");
}

#[test]
fn large_blocks_use_nested_lemke() {
    let mut rng = Rng(31);
    let lcp = lcp_with(spd(24, &mut rng, 0.5), &mut rng)
        .with_blocks(vec![6, 2, 8, 1, 7])
        .unwrap();
    let l = Lemke::new().solve(&lcp, None).unwrap();
    let p = Pgs::new().solve(&lcp, None).unwrap();
    assert_solves(&lcp, &p, 1e-10);
    assert!(rel_diff(l.z(), p.z()) < 1e-9);
    let mut boxed: Box<dyn LcpSolver> = Box::new(Pgs::new());
    assert_eq!(boxed.name(), "pgs");
    assert!(boxed.solve(&lcp, None).is_ok());
}
