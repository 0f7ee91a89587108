//! Reference elements: the element kinds ([`ElementKind`]: T3, Q4, T6, Q8,
//! Q9) with their shape functions, nodes, edges, quadrature and validity
//! check, and the bilinear quadrilateral's (Q4) free functions, which the
//! rest of this documentation describes.
//!
//! Every kind has, as methods of [`ElementKind`], its shape functions and
//! their derivatives ([`ElementKind::shape_functions`],
//! [`ElementKind::shape_function_derivatives`]), its nodes on the reference
//! element ([`ElementKind::reference_nodes`]; Gmsh's and VTK's numbering),
//! its edges and their local nodes ([`ElementKind::edge`]: two for linear
//! kinds, three for quadratic ones), its quadrature
//! ([`ElementKind::quadrature`]) and `det J` ([`ElementKind::jacobian_determinant`]).
//! For Q4 these are the functions below, bit for bit. The formulas are in
//! `docs/finite-elements.md`, section 11.
//!
//! This module is pure geometry and numerics on one element. It imports
//! nothing from the rest of the crate, so that both [`crate::mesh`] (which
//! rejects invalid elements when a mesh is built) and [`crate::assembly`]
//! (which integrates element matrices and loads) use the same code.
//!
//! # Shape functions
//!
//! The reference element is the square `[-1, 1] x [-1, 1]` with corners
//! `(xi_a, eta_a)` numbered counter-clockwise ([`CORNERS`]); the shape
//! functions ([`shape_functions`])
//!
//! ```text
//! N_a(xi, eta) = (1 + xi_a xi) (1 + eta_a eta) / 4
//! ```
//!
//! are one at their own corner and zero at the others, sum to one, and
//! reproduce every linear field (the patch test). Their derivatives with
//! respect to `xi` and `eta` are [`shape_function_derivatives`].
//!
//! # The isoparametric map
//!
//! The same functions interpolate the geometry: an element with physical
//! corners `x_a` is the image of the reference square under
//! `x(xi, eta) = sum_a N_a(xi, eta) x_a`. Its Jacobian matrix ([`jacobian`],
//! rows: `d/dxi`, `d/deta`; columns: `x`, `y`) turns reference gradients
//! into physical ones, `(dN/dx, dN/dy) = J^-1 (dN/dxi, dN/deta)`, and
//! reference areas into physical ones, `dA = det J dxi deta`
//! ([`jacobian_determinant`]). For a parallelogram `det J` is constant and
//! equal to a quarter of the area.
//!
//! # Quadrature
//!
//! Element integrals use the 2x2 Gauss rule ([`GAUSS_2X2`], points
//! `(±1/sqrt 3, ±1/sqrt 3)`, unit weights), the tensor product of the
//! two-point rule on `[-1, 1]` ([`GAUSS_LINE_2`], used for edge loads). The
//! two-point rule is exact for polynomials of degree three, so the 2x2 rule
//! integrates the stiffness (quadratic integrand) and the consistent mass
//! (`N_a N_b`, biquadratic) of a parallelogram exactly; on a general
//! quadrilateral it is the standard full integration, which keeps the
//! element's rank at `8 - 3 = 5`.
//!
//! # Validity
//!
//! An element is accepted when its corners are finite and
//! `det J > JACOBIAN_TOLERANCE l^2` at each of the four Gauss points, `l`
//! its longest edge ([`JACOBIAN_TOLERANCE`]). The test is relative to the
//! element's size, so it does not depend on the units; it rejects clockwise,
//! collapsed and self-intersecting elements.
//!
//! ```
//! use contact2d::element::{jacobian_determinant, GAUSS_2X2};
//! // A parallelogram of area 2: det J = 2 / 4 at every Gauss point.
//! let corners = [[0.0, 0.0], [2.0, 0.0], [3.0, 1.0], [1.0, 1.0]];
//! for ([xi, eta], _weight) in GAUSS_2X2 {
//!     assert!((jacobian_determinant(&corners, xi, eta) - 0.5).abs() < 1e-15);
//! }
//! ```

mod kind;
mod kind_shape;
mod quadrature;
mod shape;

pub use kind::{ElementKind, MAX_NODES};
pub(crate) use kind_shape::{check_element, kind_gradients};
pub use quadrature::{
    GAUSS_2X2, GAUSS_3X3, GAUSS_ABSCISSA, GAUSS_LINE_2, GAUSS_LINE_3, TRIANGLE_3, TRIANGLE_6,
};
pub(crate) use shape::{check_geometry, physical_gradients, GeometryDefect};
pub use shape::{
    jacobian, jacobian_determinant, shape_function_derivatives, shape_functions, CORNERS,
    JACOBIAN_TOLERANCE,
};
