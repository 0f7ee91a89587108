//! Shared helpers for the LCP integration tests: a tiny deterministic RNG
//! and generators of random problems.
#![allow(dead_code)]

use contact2d::lcp::{FrictionalContactLcp, Lcp, LcpSolution};
use faer::{Col, Mat};

/// splitmix64: a small, deterministic generator.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
}

/// A random symmetric positive definite matrix `B B^T / n + delta I`.
pub fn spd(n: usize, rng: &mut Rng, delta: f64) -> Mat<f64> {
    let b = Mat::from_fn(n, n, |_, _| rng.range(-1.0, 1.0));
    let mut a = Mat::from_fn(n, n, |i, j| {
        (0..n).map(|k| b[(i, k)] * b[(j, k)]).sum::<f64>() / n as f64
    });
    for i in 0..n {
        a[(i, i)] += delta;
    }
    a
}

/// A random nonsymmetric P-matrix: SPD plus skew-symmetric (positive
/// definite, hence P) or, for odd seeds, a row diagonally dominant matrix
/// with positive diagonal.
pub fn p_matrix(n: usize, rng: &mut Rng) -> Mat<f64> {
    if rng.next_u64() % 2 == 0 {
        let s = spd(n, rng, 0.05);
        let k = Mat::from_fn(n, n, |_, _| rng.range(-1.0, 1.0));
        Mat::from_fn(n, n, |i, j| s[(i, j)] + k[(i, j)] - k[(j, i)])
    } else {
        let mut a = Mat::from_fn(n, n, |_, _| rng.range(-1.0, 1.0));
        for i in 0..n {
            let off: f64 = (0..n).filter(|&j| j != i).map(|j| a[(i, j)].abs()).sum();
            a[(i, i)] = off + rng.range(0.1, 1.0);
        }
        a
    }
}

pub fn vector(n: usize, rng: &mut Rng, a: f64, b: f64) -> Col<f64> {
    Col::from_fn(n, |_| rng.range(a, b))
}

/// A random LCP with the given matrix and `q` uniform in [-1, 1).
pub fn lcp_with(a: Mat<f64>, rng: &mut Rng) -> Lcp {
    let n = a.nrows();
    Lcp::new(a, vector(n, rng, -1.0, 1.0)).unwrap()
}

/// A random frictional contact LCP: `Q = [[Qnn, Qnt], [Qnt^T, Qtt]]` a
/// random SPD `2 nc x 2 nc` matrix of size about `1e-8` (m/N), `Rn, Rt`
/// about `1e-3` (m), `mu` in `[0, mu_max]`.
pub fn frictional(nc: usize, rng: &mut Rng, mu_max: f64) -> FrictionalContactLcp {
    let q = spd(2 * nc, rng, 0.5);
    let s = 1e-8;
    let qnn = Mat::from_fn(nc, nc, |i, j| s * q[(i, j)]);
    let qnt = Mat::from_fn(nc, nc, |i, j| s * q[(i, nc + j)]);
    let qtt = Mat::from_fn(nc, nc, |i, j| s * q[(nc + i, nc + j)]);
    let rn = vector(nc, rng, -1e-3, 1e-3);
    let rt = vector(nc, rng, -1e-3, 1e-3);
    let mu: Vec<f64> = (0..nc).map(|_| rng.range(0.0, mu_max)).collect();
    FrictionalContactLcp::new(
        qnn.as_ref(),
        qnt.as_ref(),
        qtt.as_ref(),
        rn.as_ref(),
        rt.as_ref(),
        &mu,
    )
    .unwrap()
}

/// Check that `sol` solves `lcp`: `z >= 0`, `w >= 0`, `w = A z + q` and
/// `z . w = 0`, each within a relative `tol` (relative to the size of the
/// terms that make up each row).
pub fn assert_solves(lcp: &Lcp, sol: &LcpSolution, tol: f64) {
    let n = lcp.dim();
    let (a, q) = (lcp.matrix(), lcp.q());
    let (z, w) = (sol.z(), sol.w());
    assert_eq!(z.len(), n);
    assert_eq!(w.len(), n);
    let mut zw = 0.0;
    let mut zs = 0.0;
    for i in 0..n {
        let mut s = q[i].abs();
        let mut v = q[i];
        for j in 0..n {
            s += (a[(i, j)] * z[j]).abs();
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
