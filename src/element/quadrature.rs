//! Gauss–Legendre quadrature rules on the reference square and segment.
//!
//! The two-point rule on `[-1, 1]` has points `±1/sqrt(3)` and unit weights
//! and integrates polynomials up to degree three exactly. Its tensor product,
//! the 2x2 rule on the reference square, integrates exactly every polynomial
//! of degree three or less in each of `xi` and `eta` separately. Hence, on a
//! parallelogram (constant `det J`), it is exact for the bilinear element's
//! stiffness (the integrand is quadratic) and consistent mass (the product
//! `N_a N_b` is biquadratic); on a general quadrilateral the stiffness
//! integrand is rational and the rule is the standard "full integration"
//! approximation, which keeps the element's rank at `8 - 3 = 5`.

/// `1 / sqrt(3)`, the positive abscissa of the two-point Gauss rule.
pub const GAUSS_ABSCISSA: f64 = 0.577_350_269_189_625_764_509_148_780_502;

/// The 2x2 Gauss rule on the reference square `[-1, 1]^2`: pairs of a point
/// `(xi, eta)` and its weight, counter-clockwise from `(-1/sqrt 3, -1/sqrt 3)`.
/// The weights sum to 4, the area of the reference square.
pub const GAUSS_2X2: [([f64; 2], f64); 4] = [
    ([-GAUSS_ABSCISSA, -GAUSS_ABSCISSA], 1.0),
    ([GAUSS_ABSCISSA, -GAUSS_ABSCISSA], 1.0),
    ([GAUSS_ABSCISSA, GAUSS_ABSCISSA], 1.0),
    ([-GAUSS_ABSCISSA, GAUSS_ABSCISSA], 1.0),
];

/// The two-point Gauss rule on the reference segment `[-1, 1]`: pairs of a
/// point and its weight. Used for edge tractions.
pub const GAUSS_LINE_2: [(f64, f64); 2] = [(-GAUSS_ABSCISSA, 1.0), (GAUSS_ABSCISSA, 1.0)];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn abscissa_is_one_over_sqrt_three() {
        assert!((GAUSS_ABSCISSA * GAUSS_ABSCISSA * 3.0 - 1.0).abs() < 4.0 * f64::EPSILON);
    }

    #[test]
    fn two_by_two_rule_is_exact_for_bicubics() {
        // integral over [-1,1]^2 of xi^p eta^q = (2/(p+1) or 0) (2/(q+1) or 0)
        let exact = |p: i32| {
            if p % 2 == 1 {
                0.0
            } else {
                2.0 / f64::from(p + 1)
            }
        };
        for p in 0..4 {
            for q in 0..4 {
                let s: f64 = GAUSS_2X2
                    .iter()
                    .map(|&([x, y], w)| w * x.powi(p) * y.powi(q))
                    .sum();
                assert!((s - exact(p) * exact(q)).abs() < 1e-15, "p={p} q={q}");
            }
        }
    }
}
