//! Problems whose numbers are near the ends of the floating-point range.
//!
//! The solvers compute sums of products of the problem's entries (`A z`,
//! the row scales of the residual), which overflow when the entries are
//! near `f64::MAX` (about `1.8e308`) although the problem itself is
//! harmless: `(A, q)` and `(s A, s q)` have the same solutions `z`, and
//! the [residual](super::residual) does not change with `s`. A solver that
//! failed on such a problem therefore retries once on a copy scaled by a
//! power of two (only if that is exact for every entry), and either returns that solution,
//! with `w` scaled back, or says that the numbers overflow. This costs
//! nothing on problems of ordinary magnitude: the check runs only after a
//! failure.

use faer::{Col, Mat};

use super::{Lcp, LcpError, LcpSolution};

/// Entries whose magnitude lies outside `[2^-RANGE, 2^RANGE]` (at the
/// extreme) trigger the rescaled retry.
const RANGE: i32 = 64;

/// After `first` failed on `lcp`: if the problem's largest entry is far
/// from 1, solve a copy scaled by a power of two with `solve` and map the
/// result back; otherwise return `first`. `solution` is changed only on
/// `Ok`.
pub(super) fn retry_rescaled(
    lcp: &Lcp,
    solution: &mut LcpSolution,
    first: LcpError,
    tolerance: f64,
    solve: impl FnOnce(&Lcp, &mut LcpSolution) -> Result<(), LcpError>,
) -> Result<(), LcpError> {
    if matches!(
        first,
        LcpError::InvalidProblem { .. } | LcpError::InvalidParameter { .. }
    ) {
        return Err(first);
    }
    let n = lcp.dim();
    let (a, q) = (lcp.matrix(), lcp.q());
    let mut big: f64 = 0.0;
    for j in 0..n {
        big = big.max(q[j].abs());
        for i in 0..n {
            big = big.max(a[(i, j)].abs());
        }
    }
    if big == 0.0 {
        return Err(first);
    }
    let e = big.log2().round() as i32;
    if e.abs() < RANGE {
        return Err(first);
    }
    // 2^-e, applied in two steps so that neither factor over- or
    // underflows.
    let (f1, f2) = (2f64.powi(-e / 2), 2f64.powi(-e + e / 2));
    let scale = |x: f64| x * f1 * f2;
    let (b1, b2) = (2f64.powi(e / 2), 2f64.powi(e - e / 2));
    let back = |x: f64| x * b1 * b2;
    // The scaling must be exact (no entry under- or overflows), else the
    // copy is another problem and its solution could be no solution of
    // this one (entries 1e-300 next to 1e300 would become 0).
    let exact = |x: f64| back(scale(x)) == x;
    if !(0..n).all(|j| exact(q[j]) && (0..n).all(|i| exact(a[(i, j)])))
        || !lcp
            .covering
            .as_ref()
            .is_none_or(|c| c.iter().all(|&x| exact(x)))
    {
        return Err(first);
    }
    let mut scaled = Lcp::new(
        Mat::from_fn(n, n, |i, j| scale(a[(i, j)])),
        Col::from_fn(n, |i| scale(q[i])),
    )?;
    scaled.blocks = lcp.blocks.clone();
    scaled.covering = lcp
        .covering
        .as_ref()
        .map(|c| c.iter().map(|&x| scale(x)).collect());
    let mut trial = LcpSolution::new();
    match solve(&scaled, &mut trial) {
        Ok(()) => {
            // w = 2^e w~, back in the two steps.
            for v in &mut trial.w {
                *v = back(*v);
            }
            if let Some(i) = trial.w.iter().position(|v| !v.is_finite()) {
                return Err(LcpError::Unverified {
                    residual: trial.residual,
                    tolerance,
                    detail: format!(
                        "the problem's numbers overflow: the solution z exists, but \
                         w[{i}] = (A z + q)[{i}] exceeds the floating-point range"
                    ),
                });
            }
            *solution = trial;
            Ok(())
        }
        Err(_) => Err(LcpError::Unverified {
            residual: f64::INFINITY,
            tolerance,
            detail: format!(
                "the problem's numbers are near the end of the floating-point range \
                 (largest magnitude {big:e}); it failed ({first}) and failed again after \
                 exact scaling by 2^{}: the arithmetic probably overflows",
                -e
            ),
        }),
    }
}
