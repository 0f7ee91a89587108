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

/// `sqrt(3/5)`, the abscissa of the three-point Gauss rule.
const GAUSS_3_ABSCISSA: f64 = 0.774_596_669_241_483_377_035_853_079_956;
const W5: f64 = 5.0 / 9.0;
const W8: f64 = 8.0 / 9.0;

/// The three-point Gauss rule on `[-1, 1]` (points `0, ±sqrt(3/5)`, weights
/// `8/9, 5/9`): exact for polynomials of degree five. Used on quadratic edges.
pub const GAUSS_LINE_3: [(f64, f64); 3] =
    [(-GAUSS_3_ABSCISSA, W5), (0.0, W8), (GAUSS_3_ABSCISSA, W5)];

/// The 3x3 Gauss rule on the reference square, the tensor product of
/// [`GAUSS_LINE_3`]: exact for polynomials of degree five in each of `xi`
/// and `eta`, hence for the stiffness and the consistent mass of an
/// undistorted (parallelogram, straight-sided) 8- or 9-node quadrilateral.
pub const GAUSS_3X3: [([f64; 2], f64); 9] = {
    let mut rule = [([0.0, 0.0], 0.0); 9];
    let mut k = 0;
    while k < 9 {
        let (xi, wx) = GAUSS_LINE_3[k % 3];
        let (eta, wy) = GAUSS_LINE_3[k / 3];
        rule[k] = ([xi, eta], wx * wy);
        k += 1;
    }
    rule
};

/// The three-point rule on the reference triangle `(0,0), (1,0), (0,1)`
/// (points `(1/6, 1/6), (2/3, 1/6), (1/6, 2/3)`, weights `1/6`): exact
/// for polynomials of degree two, hence for the consistent mass of the
/// linear triangle.
pub const TRIANGLE_3: [([f64; 2], f64); 3] = [
    ([1.0 / 6.0, 1.0 / 6.0], 1.0 / 6.0),
    ([2.0 / 3.0, 1.0 / 6.0], 1.0 / 6.0),
    ([1.0 / 6.0, 2.0 / 3.0], 1.0 / 6.0),
];

/// Strang and Fix's six-point rule on the reference triangle (Dunavant's
/// degree-4 rule): exact for polynomials of degree four, hence for the
/// consistent mass (`N_a N_b`, degree four) of a straight-sided quadratic
/// triangle.
pub const TRIANGLE_6: [([f64; 2], f64); 6] = {
    const A: f64 = 0.445_948_490_915_964_886_318_329_253_883;
    const B: f64 = 0.091_576_213_509_770_743_459_571_463_402_2;
    const WA: f64 = 0.5 * 0.223_381_589_678_011_47;
    const WB: f64 = 0.5 * 0.109_951_743_655_321_87;
    [
        ([A, A], WA),
        ([1.0 - 2.0 * A, A], WA),
        ([A, 1.0 - 2.0 * A], WA),
        ([B, B], WB),
        ([1.0 - 2.0 * B, B], WB),
        ([B, 1.0 - 2.0 * B], WB),
    ]
};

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

    #[test]
    fn triangle_rules_are_exact_to_their_degree() {
        // integral over the reference triangle of xi^p eta^q = p! q! / (p + q + 2)!
        let factorial = |n: i32| (1..=n).map(f64::from).product::<f64>();
        for (rule, degree) in [(&TRIANGLE_3[..], 2), (&TRIANGLE_6[..], 4)] {
            for p in 0..=degree {
                for q in 0..=(degree - p) {
                    let s: f64 = rule
                        .iter()
                        .map(|&([x, y], w)| w * x.powi(p) * y.powi(q))
                        .sum();
                    let exact = factorial(p) * factorial(q) / factorial(p + q + 2);
                    assert!((s - exact).abs() < 1e-15, "p={p} q={q}: {s} vs {exact}");
                }
            }
        }
    }

    #[test]
    fn three_by_three_rule_is_exact_for_biquintics() {
        let exact = |p: i32| {
            if p % 2 == 1 {
                0.0
            } else {
                2.0 / f64::from(p + 1)
            }
        };
        for p in 0..6 {
            for q in 0..6 {
                let s: f64 = GAUSS_3X3
                    .iter()
                    .map(|&([x, y], w)| w * x.powi(p) * y.powi(q))
                    .sum();
                assert!((s - exact(p) * exact(q)).abs() < 1e-15, "p={p} q={q}");
            }
        }
    }
}
