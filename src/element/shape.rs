//! The bilinear reference quadrilateral (Q4) and its isoparametric map.
//!
//! The reference element is the square `[-1, 1] x [-1, 1]` with corners
//! numbered counter-clockwise,
//!
//! ```text
//!   eta
//!    ^
//!  3 +-------+ 2        corner a   (xi_a, eta_a)
//!    |       |             0        (-1, -1)
//!    |   +---|--> xi       1        (+1, -1)
//!    |       |             2        (+1, +1)
//!  0 +-------+ 1           3        (-1, +1)
//! ```
//!
//! with the shape functions
//!
//! ```text
//! N_a(xi, eta) = (1 + xi_a xi) (1 + eta_a eta) / 4 .
//! ```
//!
//! They interpolate (`N_a` is one at corner `a`, zero at the others), sum to
//! one, and reproduce every linear field, which is what makes the element
//! pass the patch test. The isoparametric map sends the reference square to
//! the physical element with corners `x_a`,
//!
//! ```text
//! x(xi, eta) = sum_a N_a(xi, eta) x_a ,
//! ```
//!
//! and its Jacobian matrix (rows: derivatives with respect to `xi` and
//! `eta`; columns: `x` and `y`)
//!
//! ```text
//!     | dx/dxi   dy/dxi  |
//! J = |                  | ,     det J = x_xi y_eta - y_xi x_eta ,
//!     | dx/deta  dy/deta |
//! ```
//!
//! turns reference gradients into physical ones,
//! `(dN/dx, dN/dy) = J^-1 (dN/dxi, dN/deta)`, and reference areas into
//! physical ones, `dA = det J dxi deta`. For a parallelogram `det J` is
//! constant and equal to a quarter of the area.

/// Reference coordinates `(xi_a, eta_a)` of the four corners, counter-clockwise.
pub const CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];

/// The smallest Jacobian determinant accepted, relative to the square of the
/// longest edge: an element is valid when `det J > JACOBIAN_TOLERANCE * l^2`
/// at every Gauss point, `l` its longest edge.
///
/// For a parallelogram `det J = area / 4`, so this rejects elements that are
/// inverted, collapsed to a line, or so thin (aspect ratio above about
/// `10^11`) that their stiffness would be dominated by round-off.
pub const JACOBIAN_TOLERANCE: f64 = 1.0e-12;

/// The four bilinear shape functions `N_a(xi, eta)` at a point of the
/// reference square, in the corner order of [`CORNERS`].
///
/// ```
/// use contact2d::element::shape_functions;
/// let n = shape_functions(0.0, 0.0);
/// assert_eq!(n, [0.25; 4]);
/// assert_eq!(shape_functions(1.0, -1.0), [0.0, 1.0, 0.0, 0.0]);
/// ```
#[inline]
pub fn shape_functions(xi: f64, eta: f64) -> [f64; 4] {
    let (xm, xp) = (1.0 - xi, 1.0 + xi);
    let (em, ep) = (1.0 - eta, 1.0 + eta);
    [
        0.25 * xm * em,
        0.25 * xp * em,
        0.25 * xp * ep,
        0.25 * xm * ep,
    ]
}

/// Derivatives of the shape functions with respect to the reference
/// coordinates: row 0 holds `dN_a/dxi`, row 1 holds `dN_a/deta`.
///
/// ```
/// use contact2d::element::shape_function_derivatives;
/// let d = shape_function_derivatives(0.0, 0.0);
/// assert_eq!(d[0], [-0.25, 0.25, 0.25, -0.25]);
/// assert_eq!(d[1], [-0.25, -0.25, 0.25, 0.25]);
/// ```
#[inline]
pub fn shape_function_derivatives(xi: f64, eta: f64) -> [[f64; 4]; 2] {
    let (xm, xp) = (1.0 - xi, 1.0 + xi);
    let (em, ep) = (1.0 - eta, 1.0 + eta);
    [
        [-0.25 * em, 0.25 * em, 0.25 * ep, -0.25 * ep],
        [-0.25 * xm, -0.25 * xp, 0.25 * xp, 0.25 * xm],
    ]
}

/// The Jacobian matrix `J` of the isoparametric map of an element with
/// corners `coords` at the reference point `(xi, eta)`:
/// `J[0] = (dx/dxi, dy/dxi)`, `J[1] = (dx/deta, dy/deta)`.
#[inline]
pub fn jacobian(coords: &[[f64; 2]; 4], xi: f64, eta: f64) -> [[f64; 2]; 2] {
    let d = shape_function_derivatives(xi, eta);
    let mut j = [[0.0; 2]; 2];
    for a in 0..4 {
        for r in 0..2 {
            j[r][0] += d[r][a] * coords[a][0];
            j[r][1] += d[r][a] * coords[a][1];
        }
    }
    j
}

/// `det J` of the isoparametric map at `(xi, eta)` (see [`jacobian`]):
/// positive for a counter-clockwise element.
#[inline]
pub fn jacobian_determinant(coords: &[[f64; 2]; 4], xi: f64, eta: f64) -> f64 {
    let j = jacobian(coords, xi, eta);
    j[0][0] * j[1][1] - j[0][1] * j[1][0]
}

/// Physical shape-function gradients at `(xi, eta)`: row 0 holds `dN_a/dx`,
/// row 1 holds `dN_a/dy`; returned with `det J`. The caller checks that the
/// determinant is positive before using the gradients.
#[inline]
pub(crate) fn physical_gradients(
    coords: &[[f64; 2]; 4],
    xi: f64,
    eta: f64,
) -> ([[f64; 4]; 2], f64) {
    let d = shape_function_derivatives(xi, eta);
    let mut j = [[0.0; 2]; 2];
    for a in 0..4 {
        for r in 0..2 {
            j[r][0] += d[r][a] * coords[a][0];
            j[r][1] += d[r][a] * coords[a][1];
        }
    }
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let inv = 1.0 / det;
    let mut g = [[0.0; 4]; 2];
    for a in 0..4 {
        // J^-1 = (1 / det) [[ y_eta, -y_xi], [-x_eta, x_xi]]
        g[0][a] = inv * (j[1][1] * d[0][a] - j[0][1] * d[1][a]);
        g[1][a] = inv * (-j[1][0] * d[0][a] + j[0][0] * d[1][a]);
    }
    (g, det)
}

/// What is wrong with the geometry of one element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum GeometryDefect {
    /// A corner coordinate is NaN or infinite.
    NonFinite,
    /// `det J <= JACOBIAN_TOLERANCE l^2` at some Gauss point; the smallest
    /// Gauss-point determinant.
    Jacobian(f64),
    /// A valid shape (positive `det J`) that the element kernels cannot
    /// evaluate in `f64`: too small (`1 / det J` overflows) or too far from
    /// the origin for its size (the round-off of its absolute coordinates
    /// changes `det J`).
    Unevaluable(Unevaluable),
}

/// An element of a valid shape whose matrices cannot be computed in `f64`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Unevaluable {
    /// Its longest edge.
    pub size: f64,
    /// Its first corner.
    pub position: [f64; 2],
    /// Why it cannot be computed.
    pub reason: &'static str,
}

/// The reasons of [`Unevaluable`].
pub(crate) const TOO_SMALL: &str =
    "it is too small for f64: the inverse 1 / det J of its Jacobian overflows (below about 1e-154)";
pub(crate) const TOO_FAR: &str = "it is too far from the origin for its size: the round-off of \
     its absolute coordinates changes its Jacobian by more than 1e-6 (translate the mesh \
     towards the origin, or use coordinates relative to a local origin)";

/// Check an element: finite corners and `det J > JACOBIAN_TOLERANCE l^2`
/// at the four 2x2 Gauss points.
pub(crate) fn check_geometry(coords: &[[f64; 2]; 4]) -> Result<(), GeometryDefect> {
    if coords.iter().flatten().any(|v| !v.is_finite()) {
        return Err(GeometryDefect::NonFinite);
    }
    let mut longest_sq: f64 = 0.0;
    for a in 0..4 {
        let b = (a + 1) % 4;
        let dx = coords[b][0] - coords[a][0];
        let dy = coords[b][1] - coords[a][1];
        longest_sq = longest_sq.max(dx * dx + dy * dy);
    }
    let threshold = JACOBIAN_TOLERANCE * longest_sq;
    // det J from the corners relative to the first one: it does not depend
    // on where the element is, and far from the origin (y = 1e300, corners
    // that round-off has collapsed) the absolute coordinates would leave
    // cancellation noise in dx/dxi, which can make det J positive.
    let local = coords.map(|p| [p[0] - coords[0][0], p[1] - coords[0][1]]);
    let mut smallest = f64::INFINITY;
    for &([xi, eta], _) in &super::GAUSS_2X2 {
        smallest = smallest.min(jacobian_determinant(&local, xi, eta));
    }
    // The NaN test catches overflow of huge (but finite) coordinates.
    if smallest <= threshold || smallest.is_nan() {
        return Err(GeometryDefect::Jacobian(smallest));
    }
    // The element kernels evaluate J from the absolute coordinates. Far
    // from the origin for its size (corners at x = 1.8e15 with edges of
    // 0.25) their round-off changes det J or
    // makes it vanish, and for an element smaller than about 1e-154 the
    // inverse 1 / det J overflows: both gave NaN stiffnesses. Refuse what
    // the kernels cannot evaluate: their gradients must be finite and
    // their det J agree with the translation-invariant one to a relative
    // 1e-6.
    for &([xi, eta], _) in &super::GAUSS_2X2 {
        let (g, det) = physical_gradients(coords, xi, eta);
        let exact = jacobian_determinant(&local, xi, eta);
        // (Written so that a NaN difference is refused too.)
        let agrees = (det - exact).abs() <= 1e-6 * exact;
        let finite = g.iter().flatten().all(|v| v.is_finite());
        if !agrees || !finite {
            // An element whose inverse Jacobian overflows is too small,
            // one whose determinant the absolute coordinates change is too
            // far off; both were reported as inverted before.
            return Err(GeometryDefect::Unevaluable(Unevaluable {
                // By `hypot`: the square root of `longest_sq` loses the
                // last digits of a tiny element's size.
                size: (0..4).fold(0.0, |m: f64, a| {
                    let (p, q) = (coords[a], coords[(a + 1) % 4]);
                    m.max((q[0] - p[0]).hypot(q[1] - p[1]))
                }),
                position: coords[0],
                reason: if finite { TOO_FAR } else { TOO_SMALL },
            }));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found by the long fuzz run: elements the translation-invariant
    /// check accepts but whose stiffness the kernels computed as NaN.
    #[test]
    fn elements_the_kernels_cannot_evaluate_are_refused() {
        // Far from the origin for its size: det J from the absolute
        // coordinates is round-off.
        let x0 = 1814257246402884.8;
        let far = [[x0, 0.0], [x0 + 0.25, 0.0], [x0 + 0.25, 0.27], [x0, 0.27]];
        assert!(matches!(
            check_geometry(&far),
            Err(GeometryDefect::Unevaluable(Unevaluable {
                reason: TOO_FAR,
                ..
            }))
        ));
        // Tiny: 1 / det J overflows.
        let h = 2.87e-157;
        let tiny = [[0.0, 0.0], [h, 0.0], [h, h], [0.0, h]];
        assert!(matches!(
            check_geometry(&tiny),
            Err(GeometryDefect::Unevaluable(Unevaluable {
                reason: TOO_SMALL,
                ..
            }))
        ));
        // The same shapes near the origin at ordinary sizes pass.
        let unit = [[0.0, 0.0], [0.25, 0.0], [0.25, 0.27], [0.0, 0.27]];
        assert_eq!(check_geometry(&unit), Ok(()));
        let small = unit.map(|p| [p[0] * 1e-150, p[1] * 1e-150]);
        assert_eq!(check_geometry(&small), Ok(()));
    }

    #[test]
    fn shape_functions_interpolate_corners() {
        for (a, &[xi, eta]) in CORNERS.iter().enumerate() {
            let n = shape_functions(xi, eta);
            for (b, &nb) in n.iter().enumerate() {
                assert_eq!(nb, if a == b { 1.0 } else { 0.0 });
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let (xi, eta, h) = (0.3, -0.7, 1e-6);
        let d = shape_function_derivatives(xi, eta);
        let (np, nm) = (shape_functions(xi + h, eta), shape_functions(xi - h, eta));
        let (ep, em) = (shape_functions(xi, eta + h), shape_functions(xi, eta - h));
        for a in 0..4 {
            assert!((d[0][a] - (np[a] - nm[a]) / (2.0 * h)).abs() < 1e-9);
            assert!((d[1][a] - (ep[a] - em[a]) / (2.0 * h)).abs() < 1e-9);
        }
    }

    #[test]
    fn jacobian_of_a_parallelogram_is_a_quarter_of_its_area() {
        let coords = [[0.0, 0.0], [2.0, 0.0], [3.0, 1.0], [1.0, 1.0]];
        for &([xi, eta], _) in &super::super::GAUSS_2X2 {
            assert!((jacobian_determinant(&coords, xi, eta) - 0.5).abs() < 1e-15);
        }
        assert_eq!(check_geometry(&coords), Ok(()));
    }

    #[test]
    fn clockwise_and_collapsed_elements_are_rejected() {
        let cw = [[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]];
        assert!(matches!(check_geometry(&cw), Err(GeometryDefect::Jacobian(j)) if j < 0.0));
        let line = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]];
        assert!(matches!(
            check_geometry(&line),
            Err(GeometryDefect::Jacobian(_))
        ));
        let nan = [[0.0, 0.0], [1.0, f64::NAN], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(check_geometry(&nan), Err(GeometryDefect::NonFinite));
    }

    #[test]
    fn physical_gradients_of_a_linear_field_are_exact() {
        let coords = [[0.1, -0.2], [1.3, 0.1], [1.1, 0.9], [-0.2, 1.2]];
        let f = |p: [f64; 2]| 2.0 * p[0] - 3.0 * p[1] + 0.5;
        for &([xi, eta], _) in &super::super::GAUSS_2X2 {
            let (g, det) = physical_gradients(&coords, xi, eta);
            assert!(det > 0.0);
            let gx: f64 = (0..4).map(|a| g[0][a] * f(coords[a])).sum();
            let gy: f64 = (0..4).map(|a| g[1][a] * f(coords[a])).sum();
            assert!((gx - 2.0).abs() < 1e-13 && (gy + 3.0).abs() < 1e-13);
        }
    }
}
