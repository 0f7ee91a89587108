//! Shape functions of every element kind, the isoparametric map they
//! define, and the validity check of an element of any kind.
//!
//! - T3: `N = (L, xi, eta)` with `L = 1 - xi - eta`.
//! - T6: `N_a = L_a (2 L_a - 1)` at the corners and `4 L_a L_b` at the
//!   middle of edge `a-b`, `(L_0, L_1, L_2) = (L, xi, eta)`.
//! - Q4: `N_a = (1 + xi_a xi) (1 + eta_a eta) / 4` ([`super::shape_functions`]).
//! - Q8 (serendipity): `(1 + xi_a xi) (1 + eta_a eta) (xi_a xi + eta_a eta - 1) / 4`
//!   at the corners, `(1 - xi^2) (1 + eta_a eta) / 2` and
//!   `(1 + xi_a xi) (1 - eta^2) / 2` at the edge middles.
//! - Q9 (Lagrange): `N_a = l_{xi_a}(xi) l_{eta_a}(eta)` with the quadratic
//!   Lagrange polynomials `l_-1(s) = s (s - 1) / 2`, `l_0(s) = 1 - s^2`,
//!   `l_1(s) = s (s + 1) / 2`.

use super::kind::{ElementKind, MAX_NODES};
use super::shape::{
    check_geometry, physical_gradients, shape_function_derivatives, shape_functions,
    GeometryDefect, Unevaluable, TOO_FAR, TOO_SMALL,
};
use super::JACOBIAN_TOLERANCE;

/// Quadratic Lagrange polynomial of the node at `s_a` in {-1, 0, 1}, and its derivative.
fn lagrange(s_a: f64, s: f64) -> (f64, f64) {
    if s_a < 0.0 {
        (0.5 * s * (s - 1.0), s - 0.5)
    } else if s_a > 0.0 {
        (0.5 * s * (s + 1.0), s + 0.5)
    } else {
        (1.0 - s * s, -2.0 * s)
    }
}

impl ElementKind {
    /// The shape functions `N_a(xi, eta)` at a reference point, in node
    /// order; entries past [`node_count`](Self::node_count) are zero. For Q4
    /// they are [`super::shape_functions`], bit for bit.
    ///
    /// ```
    /// use contact2d::element::ElementKind;
    /// for kind in ElementKind::ALL {
    ///     let n = kind.shape_functions(0.2, 0.1);
    ///     assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    /// }
    /// ```
    pub fn shape_functions(self, xi: f64, eta: f64) -> [f64; MAX_NODES] {
        let mut n = [0.0; MAX_NODES];
        match self {
            ElementKind::Quadrilateral4 => n[..4].copy_from_slice(&shape_functions(xi, eta)),
            ElementKind::Triangle3 => {
                n[0] = 1.0 - xi - eta;
                n[1] = xi;
                n[2] = eta;
            }
            ElementKind::Triangle6 => {
                let l = 1.0 - xi - eta;
                n[0] = l * (2.0 * l - 1.0);
                n[1] = xi * (2.0 * xi - 1.0);
                n[2] = eta * (2.0 * eta - 1.0);
                n[3] = 4.0 * l * xi;
                n[4] = 4.0 * xi * eta;
                n[5] = 4.0 * eta * l;
            }
            ElementKind::Quadrilateral8 => {
                for (a, &[xa, ea]) in self.reference_nodes().iter().enumerate() {
                    n[a] = if a < 4 {
                        0.25 * (1.0 + xa * xi) * (1.0 + ea * eta) * (xa * xi + ea * eta - 1.0)
                    } else if xa == 0.0 {
                        0.5 * (1.0 - xi * xi) * (1.0 + ea * eta)
                    } else {
                        0.5 * (1.0 + xa * xi) * (1.0 - eta * eta)
                    };
                }
            }
            ElementKind::Quadrilateral9 => {
                for (a, &[xa, ea]) in self.reference_nodes().iter().enumerate() {
                    n[a] = lagrange(xa, xi).0 * lagrange(ea, eta).0;
                }
            }
        }
        n
    }

    /// The derivatives of the shape functions with respect to the reference
    /// coordinates: row 0 `dN_a/dxi`, row 1 `dN_a/deta`.
    pub fn shape_function_derivatives(self, xi: f64, eta: f64) -> [[f64; MAX_NODES]; 2] {
        let mut d = [[0.0; MAX_NODES]; 2];
        match self {
            ElementKind::Quadrilateral4 => {
                let q = shape_function_derivatives(xi, eta);
                d[0][..4].copy_from_slice(&q[0]);
                d[1][..4].copy_from_slice(&q[1]);
            }
            ElementKind::Triangle3 => {
                d[0][..3].copy_from_slice(&[-1.0, 1.0, 0.0]);
                d[1][..3].copy_from_slice(&[-1.0, 0.0, 1.0]);
            }
            ElementKind::Triangle6 => {
                let l = 1.0 - xi - eta;
                d[0][..6].copy_from_slice(&[
                    1.0 - 4.0 * l,
                    4.0 * xi - 1.0,
                    0.0,
                    4.0 * (l - xi),
                    4.0 * eta,
                    -4.0 * eta,
                ]);
                d[1][..6].copy_from_slice(&[
                    1.0 - 4.0 * l,
                    0.0,
                    4.0 * eta - 1.0,
                    -4.0 * xi,
                    4.0 * xi,
                    4.0 * (l - eta),
                ]);
            }
            ElementKind::Quadrilateral8 => {
                for (a, &[xa, ea]) in self.reference_nodes().iter().enumerate() {
                    (d[0][a], d[1][a]) = if a < 4 {
                        (
                            0.25 * xa * (1.0 + ea * eta) * (2.0 * xa * xi + ea * eta),
                            0.25 * ea * (1.0 + xa * xi) * (xa * xi + 2.0 * ea * eta),
                        )
                    } else if xa == 0.0 {
                        (-xi * (1.0 + ea * eta), 0.5 * ea * (1.0 - xi * xi))
                    } else {
                        (0.5 * xa * (1.0 - eta * eta), -eta * (1.0 + xa * xi))
                    };
                }
            }
            ElementKind::Quadrilateral9 => {
                for (a, &[xa, ea]) in self.reference_nodes().iter().enumerate() {
                    let (lx, dx) = lagrange(xa, xi);
                    let (ly, dy) = lagrange(ea, eta);
                    d[0][a] = dx * ly;
                    d[1][a] = lx * dy;
                }
            }
        }
        d
    }

    /// `det J` of the isoparametric map of an element with nodes `coords`
    /// (in node order) at a reference point.
    pub fn jacobian_determinant(self, coords: &[[f64; 2]], xi: f64, eta: f64) -> f64 {
        let d = self.shape_function_derivatives(xi, eta);
        let mut j = [[0.0; 2]; 2];
        for (a, p) in coords.iter().enumerate().take(self.node_count()) {
            for r in 0..2 {
                j[r][0] += d[r][a] * p[0];
                j[r][1] += d[r][a] * p[1];
            }
        }
        j[0][0] * j[1][1] - j[0][1] * j[1][0]
    }
}

/// Physical gradients (row 0 `dN_a/dx`, row 1 `dN_a/dy`) and `det J` of an
/// element of any kind at a reference point; Q4 through
/// [`super::shape::physical_gradients`], bit for bit.
pub(crate) fn kind_gradients(
    kind: ElementKind,
    coords: &[[f64; 2]],
    xi: f64,
    eta: f64,
) -> ([[f64; MAX_NODES]; 2], f64) {
    let mut g = [[0.0; MAX_NODES]; 2];
    if kind == ElementKind::Quadrilateral4 {
        let corners = [coords[0], coords[1], coords[2], coords[3]];
        let (q, det) = physical_gradients(&corners, xi, eta);
        g[0][..4].copy_from_slice(&q[0]);
        g[1][..4].copy_from_slice(&q[1]);
        return (g, det);
    }
    let d = kind.shape_function_derivatives(xi, eta);
    let mut j = [[0.0; 2]; 2];
    for (a, p) in coords.iter().enumerate().take(kind.node_count()) {
        for r in 0..2 {
            j[r][0] += d[r][a] * p[0];
            j[r][1] += d[r][a] * p[1];
        }
    }
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let inv = 1.0 / det;
    for a in 0..kind.node_count() {
        g[0][a] = inv * (j[1][1] * d[0][a] - j[0][1] * d[1][a]);
        g[1][a] = inv * (-j[1][0] * d[0][a] + j[0][0] * d[1][a]);
    }
    (g, det)
}

/// Check an element of any kind: finite nodes, and
/// `det J > JACOBIAN_TOLERANCE l^2` (`l` the longest corner-to-corner
/// edge) at every quadrature point and, for quadratic kinds, at every node
/// too (a misplaced middle node makes `det J` negative near a corner first).
/// Q4 is checked by [`check_geometry`] exactly as before.
pub(crate) fn check_element(kind: ElementKind, coords: &[[f64; 2]]) -> Result<(), GeometryDefect> {
    let n = kind.node_count();
    let coords = &coords[..n];
    if kind == ElementKind::Quadrilateral4 {
        return check_geometry(&[coords[0], coords[1], coords[2], coords[3]]);
    }
    if coords.iter().flatten().any(|v| !v.is_finite()) {
        return Err(GeometryDefect::NonFinite);
    }
    let corners = kind.corner_count();
    let mut longest: f64 = 0.0;
    for a in 0..corners {
        let (p, q) = (coords[a], coords[(a + 1) % corners]);
        longest = longest.max((q[0] - p[0]).hypot(q[1] - p[1]));
    }
    let threshold = JACOBIAN_TOLERANCE * longest * longest;
    let mut local = [[0.0; 2]; MAX_NODES];
    for (l, p) in local.iter_mut().zip(coords) {
        *l = [p[0] - coords[0][0], p[1] - coords[0][1]];
    }
    let points = kind.quadrature().iter().map(|&(p, _)| p).chain(
        kind.reference_nodes()
            .iter()
            .copied()
            .filter(|_| kind.order() > 1),
    );
    let mut smallest = f64::INFINITY;
    for [xi, eta] in points.clone() {
        smallest = smallest.min(kind.jacobian_determinant(&local[..n], xi, eta));
    }
    if smallest <= threshold || smallest.is_nan() {
        return Err(GeometryDefect::Jacobian(smallest));
    }
    for [xi, eta] in points {
        let (g, det) = kind_gradients(kind, coords, xi, eta);
        let exact = kind.jacobian_determinant(&local[..n], xi, eta);
        let agrees = (det - exact).abs() <= 1e-6 * exact;
        let finite = g.iter().flatten().all(|v| v.is_finite());
        if !agrees || !finite {
            return Err(GeometryDefect::Unevaluable(Unevaluable {
                size: longest,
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

    #[test]
    fn shape_functions_interpolate_their_nodes() {
        for kind in ElementKind::ALL {
            for (a, &[xi, eta]) in kind.reference_nodes().iter().enumerate() {
                let n = kind.shape_functions(xi, eta);
                for (b, &nb) in n.iter().enumerate() {
                    let expected = if a == b { 1.0 } else { 0.0 };
                    assert!(
                        (nb - expected).abs() < 1e-15,
                        "{kind} node {a}: N_{b} = {nb}"
                    );
                }
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let (xi, eta, h) = (0.21, 0.17, 1e-6);
        for kind in ElementKind::ALL {
            let d = kind.shape_function_derivatives(xi, eta);
            let (np, nm) = (
                kind.shape_functions(xi + h, eta),
                kind.shape_functions(xi - h, eta),
            );
            let (ep, em) = (
                kind.shape_functions(xi, eta + h),
                kind.shape_functions(xi, eta - h),
            );
            for a in 0..kind.node_count() {
                assert!(
                    (d[0][a] - (np[a] - nm[a]) / (2.0 * h)).abs() < 1e-8,
                    "{kind} {a}"
                );
                assert!(
                    (d[1][a] - (ep[a] - em[a]) / (2.0 * h)).abs() < 1e-8,
                    "{kind} {a}"
                );
            }
        }
    }

    #[test]
    fn quadratic_fields_are_reproduced_by_quadratic_kinds() {
        let f = |p: [f64; 2]| {
            1.0 + 2.0 * p[0] - p[1] + 0.5 * p[0] * p[0] - p[0] * p[1] + 3.0 * p[1] * p[1]
        };
        for kind in [
            ElementKind::Triangle6,
            ElementKind::Quadrilateral8,
            ElementKind::Quadrilateral9,
        ] {
            let nodes = kind.reference_nodes();
            let n = kind.shape_functions(0.13, 0.29);
            let value: f64 = nodes.iter().zip(n).map(|(&p, na)| na * f(p)).sum();
            assert!((value - f([0.13, 0.29])).abs() < 1e-14, "{kind}");
        }
    }

    #[test]
    fn a_misplaced_middle_node_is_refused() {
        let kind = ElementKind::Triangle6;
        let mut coords: Vec<[f64; 2]> = kind.reference_nodes().to_vec();
        assert_eq!(check_element(kind, &coords), Ok(()));
        // The middle of edge 0-1 moved past the opposite corner's side.
        coords[3] = [0.5, 0.8];
        assert!(matches!(
            check_element(kind, &coords),
            Err(GeometryDefect::Jacobian(_))
        ));
        let clockwise = [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]];
        assert!(matches!(
            check_element(ElementKind::Triangle3, &clockwise),
            Err(GeometryDefect::Jacobian(_))
        ));
    }
}
