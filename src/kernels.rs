//! The dense vector kernels of the pivoting loops and of the envelope
//! factorization (`linalg::envelope`), compiled twice: for the
//! baseline target and, on x86-64, for AVX2 with FMA (x86-64-v3), chosen at
//! run time.
//!
//! Every kernel is a plain loop that the compiler vectorizes, written once
//! and generic over its multiply-add: `a * b + c` in the baseline version,
//! the fused `f64::mul_add` in the AVX2 one, so results can differ in the
//! last bit between machines (every solution is verified anyway). The
//! run-time choice and the compilation for AVX2 are `pulp`'s (already in
//! the build through faer): [`fused`] returns its token for the CPU's
//! features (detected once, cached), and the token's `vectorize` runs a
//! closure compiled with those features enabled, with no `unsafe` here.
//!
//! The loops are deliberately not written with pulp's portable SIMD types:
//! their operation order (in [`dot_lanes`], eight partial sums combined
//! pairwise) fixes the results bit for bit, whatever the vector width, so
//! a change of machine or of pulp's preferred width (AVX-512) does not
//! change the numbers beyond the fused-or-not rounding above. Measured
//! against the hand-written `#[target_feature]` functions they replace:
//! bit-identical results for every length from 0 to 300, the same inner
//! loops in the generated code, and the same speed at n = 1e3 and 1e5
//! (within the noise of a shared machine).

/// The token of the CPU's AVX2 + FMA instruction set (x86-64-v3), if it
/// has one: code run through [`pulp::x86::V3::vectorize`] is compiled for
/// those features. The detection runs once; later calls read a cached byte.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn fused() -> Option<pulp::x86::V3> {
    pulp::x86::V3::try_new()
}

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
    #[inline(always)]
    fn kernel(y: &mut [f64], x: &[f64], a: f64, fma: impl Fn(f64, f64, f64) -> f64) {
        for (yi, xi) in y.iter_mut().zip(x) {
            *yi = fma(a, *xi, *yi);
        }
    }
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = fused() {
        return simd.vectorize(
            #[inline(always)]
            move || kernel(y, x, a, f64::mul_add),
        );
    }
    kernel(y, x, a, |a, b, c| a * b + c);
}

/// `y += a x` and `z += b x` in one pass over `x` (two rows' products
/// with the same column).
#[inline]
pub(crate) fn axpy2(y: &mut [f64], z: &mut [f64], x: &[f64], a: f64, b: f64) {
    #[inline(always)]
    fn kernel(
        y: &mut [f64],
        z: &mut [f64],
        x: &[f64],
        (a, b): (f64, f64),
        fma: impl Fn(f64, f64, f64) -> f64,
    ) {
        for ((yi, zi), xi) in y.iter_mut().zip(z.iter_mut()).zip(x) {
            *yi = fma(a, *xi, *yi);
            *zi = fma(b, *xi, *zi);
        }
    }
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = fused() {
        return simd.vectorize(
            #[inline(always)]
            move || kernel(y, z, x, (a, b), f64::mul_add),
        );
    }
    kernel(y, z, x, (a, b), |a, b, c| a * b + c);
}

/// `y += a x` and `ya += aa |x|` (with `aa >= |a|`: the magnitudes of the
/// terms).
#[inline]
pub(crate) fn axpy_abs(y: &mut [f64], ya: &mut [f64], x: &[f64], a: f64, aa: f64) {
    #[inline(always)]
    fn kernel(
        y: &mut [f64],
        ya: &mut [f64],
        x: &[f64],
        (a, aa): (f64, f64),
        fma: impl Fn(f64, f64, f64) -> f64,
    ) {
        for ((yi, ai), xi) in y.iter_mut().zip(ya.iter_mut()).zip(x) {
            *yi = fma(a, *xi, *yi);
            *ai = fma(aa, xi.abs(), *ai);
        }
    }
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = fused() {
        return simd.vectorize(
            #[inline(always)]
            move || kernel(y, ya, x, (a, aa), f64::mul_add),
        );
    }
    kernel(y, ya, x, (a, aa), |a, b, c| a * b + c);
}

/// `x . y`.
#[inline]
pub(crate) fn dot(x: &[f64], y: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = fused() {
        return simd.vectorize(
            #[inline(always)]
            move || dot_lanes(x, y, f64::mul_add),
        );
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
        // The fused pair is two single products, bit for bit.
        let (mut z, mut y2) = (ya.clone(), y.clone());
        let (mut z1, mut y3) = (ya.clone(), y.clone());
        axpy2(&mut y2, &mut z, &x, 0.7, -1.3);
        axpy(&mut y3, &x, 0.7);
        axpy(&mut z1, &x, -1.3);
        assert_eq!((y2, z), (y3, z1));
    }
}
