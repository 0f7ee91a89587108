//! Random LCPs from fixed seeds, shared by the LCP tests (through
//! `tests/lcp_support`) and the benchmarks (`benches/lemke.rs`, with
//! `#[path = "../tests/support/random_lcp.rs"]`): one generator, so that a
//! seed gives the same problem everywhere.
#![allow(dead_code)]

use contact2d::contact::FrictionalContactLcp;
use contact2d::lcp::Lcp;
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

/// A random symmetric positive definite matrix `B B^T / n + delta I`, `B`
/// uniform in [-1, 1), each entry of `B B^T` summed in order.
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

/// [`spd`] with `B B^T` computed by faer's matrix product, as the
/// benchmarks always have (it rounds differently from the sum in order, so
/// the two give different problems from one seed).
pub fn spd_by_product(n: usize, rng: &mut Rng, delta: f64) -> Mat<f64> {
    let b = Mat::from_fn(n, n, |_, _| rng.range(-1.0, 1.0));
    let mut a = &b * b.transpose();
    for j in 0..n {
        for i in 0..n {
            a[(i, j)] /= n as f64;
        }
        a[(j, j)] += delta;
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

/// `n` values uniform in [a, b).
pub fn vector(n: usize, rng: &mut Rng, a: f64, b: f64) -> Col<f64> {
    Col::from_fn(n, |_| rng.range(a, b))
}

/// A random LCP with the given matrix and `q` uniform in [-1, 1).
pub fn lcp_with(a: Mat<f64>, rng: &mut Rng) -> Lcp {
    let n = a.nrows();
    Lcp::new(a, vector(n, rng, -1.0, 1.0)).unwrap()
}

/// The gaps `Rn` of a random frictional LCP.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Gaps {
    /// Uniform in [-1e-3, 1e-3) m: some pairs penetrate, some are open.
    Mixed,
    /// Uniform in [1e-4, 1e-3) m: every pair is open.
    Open,
}

/// The data of a frictional contact LCP: `Q` (`2nc x 2nc`), `r = (Rn, Rt)`
/// and the friction coefficients.
#[derive(Clone, Debug)]
pub struct FrictionalData {
    pub q: Mat<f64>,
    pub r: Col<f64>,
    pub mu: Vec<f64>,
}

impl FrictionalData {
    /// The number of pairs.
    pub fn pairs(&self) -> usize {
        self.mu.len()
    }

    /// The LCP of these data.
    pub fn lcp(&self) -> FrictionalContactLcp {
        FrictionalContactLcp::new(self.q.as_ref(), self.r.as_ref(), &self.mu).unwrap()
    }
}

/// Random frictional data from `spd`, a random SPD `2nc x 2nc` matrix (of
/// size about 1, drawn before): `Q = 1e-8 spd` (m/N), `Rn` as `gaps` says,
/// `Rt` uniform in [-1e-3, 1e-3) m with `roundoff_rt` of its entries (at
/// random, with repetition) replaced by round-off-size values
/// `+-10^-e max |r|`, `e` in [14, 20], and `mu` uniform in [0, mu_max).
pub fn frictional_data_from(
    spd: Mat<f64>,
    rng: &mut Rng,
    mu_max: f64,
    gaps: Gaps,
    roundoff_rt: usize,
) -> FrictionalData {
    let nc = spd.nrows() / 2;
    let q = Mat::from_fn(2 * nc, 2 * nc, |i, j| 1e-8 * spd[(i, j)]);
    let rn = match gaps {
        Gaps::Mixed => vector(nc, rng, -1e-3, 1e-3),
        Gaps::Open => vector(nc, rng, 1e-4, 1e-3),
    };
    let rt = vector(nc, rng, -1e-3, 1e-3);
    let mut r = Col::from_fn(2 * nc, |i| if i < nc { rn[i] } else { rt[i - nc] });
    let rmax = (0..2 * nc).fold(0.0f64, |m, i| m.max(r[i].abs()));
    for _ in 0..roundoff_rt {
        let j = (rng.next_u64() % nc as u64) as usize;
        let sign = if rng.next_u64() % 2 == 0 { 1.0 } else { -1.0 };
        r[nc + j] = sign * 10f64.powf(-rng.range(14.0, 20.0)) * rmax;
    }
    let mu: Vec<f64> = (0..nc).map(|_| rng.range(0.0, mu_max)).collect();
    FrictionalData { q, r, mu }
}

/// Random frictional data for `nc` pairs: `Q` from [`spd`] (`delta = 0.5`),
/// mixed gaps, no round-off `Rt` (see [`frictional_data_from`]).
pub fn frictional_data(nc: usize, rng: &mut Rng, mu_max: f64) -> FrictionalData {
    let q = spd(2 * nc, rng, 0.5);
    frictional_data_from(q, rng, mu_max, Gaps::Mixed, 0)
}

/// The LCP of [`frictional_data`].
pub fn frictional(nc: usize, rng: &mut Rng, mu_max: f64) -> FrictionalContactLcp {
    frictional_data(nc, rng, mu_max).lcp()
}
