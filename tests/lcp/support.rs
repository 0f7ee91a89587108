//! Shared helpers for the LCP integration tests: the random problems of
//! `tests/support/random_lcp.rs` (shared with the benchmarks) and checks of
//! solutions.
#![allow(dead_code)]

use contact2d::lcp::{Lcp, LcpSolution};

#[path = "../support/random_lcp.rs"]
mod random_lcp;
pub use random_lcp::*;

/// Check that `sol` solves `lcp`: `z >= 0`, `w >= 0`, `w = A z + q` and
/// `z . w = 0`, each within a relative `tol` (relative to the size of the
/// terms that make up each row; for a row with `q_i = 0` whose terms are
/// all round-off, at least `1e-14` of its natural size
/// `sum_j |A_ij| / t_j`, `t_j = max |A_kj| / (terms of row k)` over the
/// rows with `q_k != 0`: see `contact2d::lcp::residual`).
pub fn assert_solves(lcp: &Lcp, sol: &LcpSolution, tol: f64) {
    let n = lcp.dim();
    let (a, q) = (lcp.matrix(), lcp.q());
    let (z, w) = (sol.z(), sol.w());
    assert_eq!(z.len(), n);
    assert_eq!(w.len(), n);
    let terms: Vec<f64> = (0..n)
        .map(|i| q[i].abs() + (0..n).map(|j| (a[(i, j)] * z[j]).abs()).sum::<f64>())
        .collect();
    let weight: Vec<f64> = (0..n)
        .map(|j| {
            (0..n)
                .filter(|&k| q[k] != 0.0 && terms[k] > 0.0)
                .map(|k| a[(k, j)].abs() / terms[k])
                .fold(0.0, f64::max)
        })
        .collect();
    let mut zw = 0.0;
    let mut zs = 0.0;
    for i in 0..n {
        let natural: f64 = (0..n)
            .filter(|&j| weight[j] > 0.0)
            .map(|j| a[(i, j)].abs() / weight[j])
            .sum();
        let mut s = terms[i];
        if q[i] == 0.0 && s < 1e-14 * natural {
            s = 1e-14 * natural;
        }
        let mut v = q[i];
        for j in 0..n {
            v += a[(i, j)] * z[j];
        }
        assert!(z[i] >= 0.0, "z[{i}] = {} < 0", z[i]);
        assert!(w[i] >= -tol * s, "w[{i}] = {} < 0 (scale {s})", w[i]);
        assert!((w[i] - v).abs() <= tol * s, "w[{i}] != (Az+q)[{i}]");
        zw += z[i] * w[i];
        zs += z[i] * s;
    }
    assert!(zw.abs() <= tol * zs, "z.w = {zw} vs scale {zs}");
    assert!(sol.residual() <= tol, "residual {}", sol.residual());
    let r = contact2d::lcp::residual(lcp, z, w);
    assert!(r <= tol, "recomputed residual {r}");
}

/// Largest absolute difference relative to the largest entry.
pub fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(0.0f64, |m, v| m.max(v.abs()));
    let d = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    if scale > 0.0 {
        d / scale
    } else {
        d
    }
}
