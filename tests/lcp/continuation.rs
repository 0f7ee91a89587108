//! Warm starts on a continuation (`Lcp::continuing`,
//! `FrictionalContactLcp::reassemble`): Lemke refines with the factor it
//! kept instead of factoring afresh, gives the solution of a cold solve to
//! the verification tolerance, and falls back to a fresh factorization
//! when the matrix changed too much.

use crate::support::*;
use contact2d::contact::FrictionalContactLcp;
use contact2d::lcp::{Lcp, LcpSolution, LcpSolver, Lemke};
use faer::{Col, Mat};

/// `Q` of `nc` pairs sliding along a surface, `t` the distance slid: a
/// symmetric positive definite matrix whose entries move smoothly with
/// `t` (the weights of the master nodes change with the slave nodes'
/// positions), in m/N.
fn sliding_q(nc: usize, t: f64) -> Mat<f64> {
    let size = 2 * nc;
    let b = Mat::from_fn(size, size, |i, j| {
        let (x, y) = (i as f64, j as f64);
        ((0.7 * x + 1.3 * y + t).sin() + 0.5 * (0.2 * x * y + 2.0 * t).cos()) / size as f64
    });
    let mut q = &b * b.transpose();
    for i in 0..size {
        q[(i, i)] += if i < nc { 2.0 } else { 3.0 };
    }
    q * faer::Scale(1e-8)
}

/// `r = (Rn, Rt)`: every pair pressed (negative gap) and pushed sideways
/// hard enough to slip.
fn sliding_r(nc: usize, t: f64) -> Col<f64> {
    Col::from_fn(2 * nc, |i| {
        let x = i as f64;
        if i < nc {
            -1e-4 * (1.0 + 0.3 * (0.5 * x + t).sin())
        } else {
            2e-3 * (1.0 + 0.2 * (0.3 * x - t).cos())
        }
    })
}

fn cold(lcp: &Lcp) -> LcpSolution {
    Lemke::new().solve(lcp, None).unwrap()
}

/// Steps of sliding: from the second on, every warm start refines with
/// the kept factor (no factorization), and the solution is a cold solve's.
#[test]
fn sliding_steps_refine_without_factoring_and_match_cold_solves() {
    let (nc, mu) = (24, vec![0.2; 24]);
    let mut f = FrictionalContactLcp::new(
        sliding_q(nc, 0.0).as_ref(),
        sliding_r(nc, 0.0).as_ref(),
        &mu,
    )
    .unwrap();
    let mut lemke = Lemke::new();
    let mut sol = LcpSolution::new();
    lemke.solve_into(f.lcp(), &mut sol, false).unwrap();
    assert!(!f.lcp().is_continuation());
    let mut refined = 0;
    for step in 1..=20 {
        let t = 0.002 * step as f64;
        f.reassemble(sliding_q(nc, t).as_ref(), sliding_r(nc, t).as_ref(), &mu)
            .unwrap();
        assert!(f.lcp().is_continuation());
        lemke.solve_into(f.lcp(), &mut sol, true).unwrap();
        assert_solves(f.lcp(), &sol, 1e-9);
        let reference = cold(f.lcp());
        let d = rel_diff(sol.z(), reference.z());
        assert!(
            d <= 1e-9,
            "step {step}: z differs from a cold solve by {d:e}"
        );
        assert_eq!(sol.pivots(), 0, "step {step}: the previous basis solves it");
        if sol.factorizations() == 0 {
            refined += 1;
        }
        // The second LCP of a step (only the right-hand side changes).
        f.set_rhs(sliding_r(nc, t + 1e-4).as_ref()).unwrap();
        lemke.solve_into(f.lcp(), &mut sol, true).unwrap();
        assert_solves(f.lcp(), &sol, 1e-9);
        assert!(rel_diff(sol.z(), cold(f.lcp()).z()) <= 1e-9);
        assert_eq!(sol.factorizations(), 0, "step {step}: the same matrix");
    }
    // Every step but the few where the kept factor has drifted too far.
    assert!(refined >= 16, "{refined} of 20 steps refined");
    // The same steps, not declared continuations: a factorization each.
    f.assemble(
        sliding_q(nc, 1.0).as_ref(),
        sliding_r(nc, 1.0).as_ref(),
        &mu,
    )
    .unwrap();
    assert!(!f.lcp().is_continuation());
    lemke.solve_into(f.lcp(), &mut sol, true).unwrap();
    assert!(sol.factorizations() >= 1);
}

/// A continuation whose matrix changed a lot: the refinement does not
/// converge, and the solver equilibrates and factors afresh and solves it.
#[test]
fn a_large_change_falls_back_to_a_fresh_factorization() {
    let (nc, mu) = (16, vec![0.3; 16]);
    let mut f = FrictionalContactLcp::new(
        sliding_q(nc, 0.0).as_ref(),
        sliding_r(nc, 0.0).as_ref(),
        &mu,
    )
    .unwrap();
    let mut lemke = Lemke::new();
    let mut sol = LcpSolution::new();
    lemke.solve_into(f.lcp(), &mut sol, false).unwrap();
    // Another matrix altogether, off-diagonal terms as large as the
    // diagonal, rows and columns scaled by 1e3.
    let mut q = sliding_q(nc, 2.5);
    let size = 2 * nc;
    for i in 0..size {
        for j in 0..size {
            let s = if (i % 5 == 0) != (j % 5 == 0) {
                1e3
            } else {
                1.0
            };
            q[(i, j)] *= s * if i == j { 1.0 } else { 8.0 };
        }
    }
    let q = (&q + q.transpose()) * faer::Scale(0.5);
    let q = &q * &q * faer::Scale(1e8);
    f.reassemble(q.as_ref(), sliding_r(nc, 0.0).as_ref(), &mu)
        .unwrap();
    assert!(f.lcp().is_continuation());
    lemke.solve_into(f.lcp(), &mut sol, true).unwrap();
    assert_solves(f.lcp(), &sol, 1e-9);
    assert!(sol.factorizations() >= 1, "fell back to a factorization");
    let d = rel_diff(sol.z(), cold(f.lcp()).z());
    assert!(d <= 1e-9, "z differs from a cold solve by {d:e}");
}

#[test]
fn a_continuation_has_the_dimension_of_the_problem_it_continues() {
    let a = Lcp::new(Mat::identity(2, 2), Col::from_fn(2, |_| -1.0)).unwrap();
    let b = Lcp::new(Mat::identity(3, 3), Col::from_fn(3, |_| -1.0)).unwrap();
    let err = b.clone().continuing(&a).unwrap_err().to_string();
    assert!(err.contains("dimension"), "{err}");
    let c = Lcp::new(
        Mat::from_fn(2, 2, |i, j| if i == j { 2.0 } else { 0.0 }),
        Col::from_fn(2, |_| -1.0),
    )
    .unwrap()
    .continuing(&a)
    .unwrap();
    assert!(c.is_continuation() && !a.is_continuation());
    // Solved like any problem (here without a warm start).
    let s = Lemke::new().solve(&c, None).unwrap();
    assert!((s.z()[0] - 0.5).abs() < 1e-15);
}
