//! The dense vector kernels of the pivoting loops and of the envelope
//! factorization (`linalg::envelope`), compiled twice: for the
//! baseline target and, on x86-64, for AVX2 with FMA, chosen at run time.
//!
//! Every kernel is a plain loop that the compiler vectorizes; the AVX2
//! versions use fused multiply-adds, so results can differ in the last bit
//! between machines (every solution is verified anyway).

/// `max(a, b)` for non-NaN inputs, written as a select so that loops over
/// it vectorize (`f64::max` has NaN semantics that get in the way).
#[inline(always)]
pub(crate) fn fmax(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

/// `y += a x`.
#[inline]
pub(crate) fn axpy(y: &mut [f64], x: &[f64], a: f64) {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU supports AVX2 and FMA (checked at run time).
        unsafe { avx::axpy(y, x, a) };
        return;
    }
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// `y += a x` and `ya += aa |x|` (with `aa >= |a|`: the magnitudes of the
/// terms).
#[inline]
pub(crate) fn axpy_abs(y: &mut [f64], ya: &mut [f64], x: &[f64], a: f64, aa: f64) {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU supports AVX2 and FMA (checked at run time).
        unsafe { avx::axpy_abs(y, ya, x, a, aa) };
        return;
    }
    for ((yi, ai), xi) in y.iter_mut().zip(ya.iter_mut()).zip(x) {
        *yi += a * xi;
        *ai += aa * xi.abs();
    }
}

/// `x . y`.
#[inline]
pub(crate) fn dot(x: &[f64], y: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU supports AVX2 and FMA (checked at run time).
        return unsafe { avx::dot(x, y) };
    }
    dot_lanes(x, y, |a, b, c| a * b + c)
}

/// A dot product with eight independent partial sums (vectorizable);
/// `fma(a, b, c)` is `a * b + c`, fused or not.
#[inline(always)]
pub(crate) fn dot_lanes(x: &[f64], y: &[f64], fma: impl Fn(f64, f64, f64) -> f64) -> f64 {
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    let mut acc = [0.0f64; 8];
    let xc = x.chunks_exact(8);
    let yc = y.chunks_exact(8);
    let (xr, yr) = (xc.remainder(), yc.remainder());
    for (a, b) in xc.zip(yc) {
        for k in 0..8 {
            acc[k] = fma(a[k], b[k], acc[k]);
        }
    }
    let mut s = 0.0;
    for (a, b) in xr.iter().zip(yr) {
        s = fma(*a, *b, s);
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + s
}

/// Whether the CPU has AVX2 and FMA (the result is cached by the standard
/// library).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

#[cfg(target_arch = "x86_64")]
mod avx {
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn axpy(y: &mut [f64], x: &[f64], a: f64) {
        for (yi, xi) in y.iter_mut().zip(x) {
            *yi = a.mul_add(*xi, *yi);
        }
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn axpy_abs(y: &mut [f64], ya: &mut [f64], x: &[f64], a: f64, aa: f64) {
        for ((yi, ai), xi) in y.iter_mut().zip(ya.iter_mut()).zip(x) {
            *yi = a.mul_add(*xi, *yi);
            *ai = aa.mul_add(xi.abs(), *ai);
        }
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn dot(x: &[f64], y: &[f64]) -> f64 {
        super::dot_lanes(x, y, f64::mul_add)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernels_agree_with_loops() {
        let x: Vec<f64> = (0..37).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut y: Vec<f64> = (0..37).map(|i| (i as f64 * 0.11).cos()).collect();
        let mut ya = vec![0.5; 37];
        let d: f64 = x.iter().zip(&y).map(|(a, b)| a * b).sum();
        assert!((dot(&x, &y) - d).abs() < 1e-13);
        let y0 = y.clone();
        axpy(&mut y, &x, -2.0);
        for i in 0..37 {
            assert!((y[i] - (y0[i] - 2.0 * x[i])).abs() < 1e-15);
        }
        let y1 = y.clone();
        axpy_abs(&mut y, &mut ya, &x, -3.0, 3.0);
        for i in 0..37 {
            assert!((y[i] - (y1[i] - 3.0 * x[i])).abs() < 1e-15);
            assert!((ya[i] - (0.5 + 3.0 * x[i].abs())).abs() < 1e-15);
        }
    }
}
