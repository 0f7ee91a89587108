//! The check that a displacement does not turn an element inside out:
//! `det(I + grad u) > 0` at every quadrature point of every element's
//! stiffness rule (`docs/theory.md`, "Limits of the small-strain theory").
//!
//! The shape-function gradients of every element at its stiffness rule's
//! points are computed once, when the matrices are assembled; a check is
//! then one pass over the elements with no allocation. Before that pass a
//! screen on the elastic energy alone (which every step computes anyway)
//! proves most states sound at no cost: the energy bounds the linear
//! strain at every quadrature point, and a small strain cannot invert an
//! element (see [`DeformationCheck::energy_limit`]).

use super::{AssemblyError, BodyRef, DofMap};
use crate::element::{kind_gradients, ElementKind, MAX_NODES};
use crate::linalg::symmetric_eigen_3x3;

/// Where a displacement turns an element inside out: the element of the
/// smallest `det(I + grad u)` among those where it is not positive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InvertedElement {
    /// The body.
    pub body: usize,
    /// The element of the body.
    pub element: usize,
    /// The element's kind.
    pub kind: ElementKind,
    /// The quadrature point of the element's stiffness rule
    /// ([`ElementKind::quadrature`]) where the determinant is smallest.
    pub point: usize,
    /// `det(I + grad u)` there: not positive (or NaN).
    pub determinant: f64,
    /// The element's centroid in the reference configuration (the mean
    /// of its nodes), to find it in a picture of the mesh.
    pub centroid: [f64; 2],
    /// How many elements the displacement inverts, this one included.
    pub inverted_elements: usize,
}

/// Where one element's data are in [`DeformationCheck`]'s stores.
#[derive(Clone, Copy, Debug)]
struct CheckedElement {
    body: usize,
    element: usize,
    kind: ElementKind,
    /// First of its nodes (global node numbers) in `nodes`.
    node_start: usize,
    /// First of its gradients (point by point, node by node) in
    /// `gradients`.
    gradient_start: usize,
    centroid: [f64; 2],
}

/// The deformation gradients `I + grad u` of every element at its
/// stiffness rule's quadrature points, for the meshes of one structure:
/// built once from the reference configuration, evaluated for any
/// displacement over all degrees of freedom without allocating.
///
/// ```
/// use contact2d::assembly::{BodyRef, DeformationCheck, DofMap};
/// use contact2d::material::{Isotropic, Material};
/// use contact2d::mesh::Mesh;
/// # fn main() -> Result<(), contact2d::Error> {
/// let mesh = Mesh::rectangle([0.0, 0.0], [2.0, 1.0], 4, 2)?;
/// let rubber = Isotropic { youngs_modulus: 1e6, poissons_ratio: 0.3, density: 1e3 };
/// let rubber = Material::plane_stress(rubber, 0.01)?;
/// let dofs = DofMap::new(&[mesh.node_count()]);
/// let check = DeformationCheck::new(&[BodyRef::new(&mesh, &rubber)], &dofs)?;
/// // u = A x with A = [[-2, 0], [0, 0]]: det(I + A) = -1, every element inverted.
/// let u: Vec<f64> = mesh.nodes().iter().flat_map(|p| [-2.0 * p[0], 0.0]).collect();
/// let inverted = check.first_inversion(&u).expect("inverted");
/// assert!((inverted.determinant + 1.0).abs() < 1e-12);
/// assert_eq!(inverted.inverted_elements, 8);
/// // Half that stretch (det = 0.5) inverts nothing.
/// let u: Vec<f64> = mesh.nodes().iter().flat_map(|p| [-0.5 * p[0], 0.0]).collect();
/// assert_eq!(check.first_inversion(&u), None);
/// # Ok(()) }
/// ```
#[derive(Clone, Debug, Default)]
pub struct DeformationCheck {
    elements: Vec<CheckedElement>,
    /// The global node numbers of every element, element by element.
    nodes: Vec<usize>,
    /// `(dN_a/dx, dN_a/dy)` of every element at every point of its
    /// stiffness rule, point by point, node by node.
    gradients: Vec<[f64; 2]>,
    /// The number of degrees of freedom (the length of a displacement).
    dof_count: usize,
    energy_limit: f64,
}

impl DeformationCheck {
    /// The gradients of every element of `bodies` (body `b` numbered as
    /// body `b` of `dofs`) at its stiffness rule's points.
    ///
    /// # Errors
    /// [`AssemblyError::SizeMismatch`] if the number of bodies differs from
    /// `dofs.body_count()`, [`AssemblyError::NodeCountMismatch`] if a mesh
    /// has a different number of nodes than `dofs` expects.
    pub fn new(bodies: &[BodyRef<'_>], dofs: &DofMap) -> Result<DeformationCheck, AssemblyError> {
        super::system::check_bodies(bodies, dofs)?;
        let mut check = DeformationCheck {
            dof_count: dofs.dof_count(),
            ..DeformationCheck::default()
        };
        let mut offset = 0;
        for (body, b) in bodies.iter().enumerate() {
            for (element, conn) in b.mesh.elements().iter().enumerate() {
                let points = conn.kind().quadrature().len();
                check.elements.push(CheckedElement {
                    body,
                    element,
                    kind: conn.kind(),
                    node_start: check.nodes.len(),
                    gradient_start: check.gradients.len(),
                    centroid: [0.0; 2],
                });
                check.nodes.extend(conn.nodes().iter().map(|&n| offset + n));
                let gradients = points * conn.nodes().len();
                check
                    .gradients
                    .extend(std::iter::repeat_n([0.0; 2], gradients));
            }
            offset += b.mesh.node_count();
        }
        check.refill(bodies);
        Ok(check)
    }

    /// The gradients again for moved nodes or new materials (the same
    /// connectivity, checked by the caller), in place.
    pub(crate) fn refill(&mut self, bodies: &[BodyRef<'_>]) {
        let mut limit = f64::INFINITY;
        let mut element = 0;
        for b in bodies {
            let lowest = strain_energy_coefficient(&b.material.constitutive_matrix());
            let thickness = b.material.thickness();
            let selective = b.material.integrates_volume_selectively();
            for conn in b.mesh.elements() {
                let entry = &mut self.elements[element];
                element += 1;
                let kind = conn.kind();
                let count = conn.nodes().len();
                let mut coords = [[0.0; 2]; MAX_NODES];
                for (c, &n) in coords.iter_mut().zip(conn) {
                    *c = b.mesh.nodes()[n];
                }
                let coords = &coords[..count];
                let sum = coords
                    .iter()
                    .fold([0.0; 2], |s, p| [s[0] + p[0], s[1] + p[1]]);
                entry.centroid = [sum[0] / count as f64, sum[1] / count as f64];
                // A selectively integrated Q4 has only the deviatoric
                // stiffness at these points: its energy bounds no strain.
                let lowest = if selective && kind == ElementKind::Quadrilateral4 {
                    0.0
                } else {
                    lowest
                };
                let mut at = entry.gradient_start;
                for &([xi, eta], weight) in kind.quadrature() {
                    let (g, det) = kind_gradients(kind, coords, xi, eta);
                    for a in 0..count {
                        self.gradients[at] = [g[0][a], g[1][a]];
                        at += 1;
                    }
                    limit = limit.min(0.5 * thickness * weight * det * lowest);
                }
            }
        }
        // Energies below a quarter of the bound keep |eps| <= 1/2 at
        // every point, so det(I + grad u) >= 1/4: a margin far above the
        // round-off of the energy.
        self.energy_limit = if limit.is_finite() { 0.25 * limit } else { 0.0 };
    }

    /// An elastic energy (`U^T K U / 2` over every body, the `K` of
    /// [`SystemMatrices`](super::SystemMatrices)) below which no element
    /// can be inverted: at a quadrature point of weight `w` of an element
    /// with thickness `t`, `det J` and the constitutive matrix `D`, the
    /// element's own energy is at least `t w det J eps^T D eps / 2`, so an
    /// energy below a quarter of the smallest `t w det J lambda / 2`
    /// (`lambda` the smallest eigenvalue of `D` in the norm
    /// `|eps|^2 = e11^2 + e22^2 + 2 e12^2`) keeps the linear strain below
    /// `1/2` everywhere, and `det(I + grad u) >= det(I + eps) >= 1/4`
    /// whatever the rotation. Zero when a body integrates its Q4s'
    /// volumetric stiffness selectively (its energy bounds no strain at
    /// these points).
    pub fn energy_limit(&self) -> f64 {
        self.energy_limit
    }

    /// The number of elements checked.
    pub fn element_count(&self) -> usize {
        self.elements.len()
    }

    /// `det(I + grad u)` of element `index` (elements numbered body after
    /// body) at each point of its stiffness rule, for the displacement
    /// `displacement` over all degrees of freedom (the global numbering of
    /// the [`DofMap`]); `None` if there is no such element.
    ///
    /// # Panics
    /// If `displacement` is not as long as the number of degrees of
    /// freedom.
    pub fn determinants(&self, index: usize, displacement: &[f64]) -> Option<Vec<f64>> {
        self.check_length(displacement);
        let element = self.elements.get(index)?;
        let points = element.kind.quadrature().len();
        Some(
            (0..points)
                .map(|p| self.determinant(element, p, &|dof| displacement[dof]))
                .collect(),
        )
    }

    /// The element with the smallest `det(I + grad u)` among those where
    /// it is not positive at some quadrature point (NaN counts as not
    /// positive), and how many there are; `None` if no element is
    /// inverted. `displacement` is over all degrees of freedom (the global
    /// numbering of the [`DofMap`]).
    ///
    /// # Panics
    /// If `displacement` is not as long as the number of degrees of
    /// freedom.
    pub fn first_inversion(&self, displacement: &[f64]) -> Option<InvertedElement> {
        self.check_length(displacement);
        self.first_inversion_by(|dof| displacement[dof])
    }

    /// As [`first_inversion`](Self::first_inversion), with the
    /// displacement of global degree of freedom `dof` given by
    /// `displacement(dof)` (to read it from where it is kept, without
    /// gathering it into one vector).
    pub(crate) fn first_inversion_by(
        &self,
        displacement: impl Fn(usize) -> f64,
    ) -> Option<InvertedElement> {
        // NaN (a state that is not finite) counts as the worst value.
        let key = |det: f64| if det.is_nan() { f64::NEG_INFINITY } else { det };
        let mut worst: Option<InvertedElement> = None;
        let mut count = 0;
        for element in &self.elements {
            let mut smallest = (f64::INFINITY, 0);
            for point in 0..element.kind.quadrature().len() {
                let det = self.determinant(element, point, &displacement);
                if key(det) < key(smallest.0) {
                    smallest = (det, point);
                }
            }
            let (determinant, point) = smallest;
            if determinant > 0.0 {
                continue;
            }
            count += 1;
            if worst.is_none_or(|w| key(determinant) < key(w.determinant)) {
                worst = Some(InvertedElement {
                    body: element.body,
                    element: element.element,
                    kind: element.kind,
                    point,
                    determinant,
                    centroid: element.centroid,
                    inverted_elements: 0,
                });
            }
        }
        worst.map(|w| InvertedElement {
            inverted_elements: count,
            ..w
        })
    }

    fn check_length(&self, displacement: &[f64]) {
        assert_eq!(
            displacement.len(),
            self.dof_count,
            "the displacement must have one value per degree of freedom"
        );
    }

    /// `det(I + A)`, `A = sum_a u_a (grad N_a)^T`, at one point.
    fn determinant(
        &self,
        element: &CheckedElement,
        point: usize,
        u: &impl Fn(usize) -> f64,
    ) -> f64 {
        let count = element.kind.node_count();
        let nodes = &self.nodes[element.node_start..element.node_start + count];
        let start = element.gradient_start + point * count;
        let gradients = &self.gradients[start..start + count];
        let mut a = [0.0; 4];
        for (&node, g) in nodes.iter().zip(gradients) {
            let (ux, uy) = (u(2 * node), u(2 * node + 1));
            a[0] += ux * g[0];
            a[1] += ux * g[1];
            a[2] += uy * g[0];
            a[3] += uy * g[1];
        }
        (1.0 + a[0]) * (1.0 + a[3]) - a[1] * a[2]
    }
}

/// For the messages of an inversion: the other elements inverted, if any.
pub(crate) fn inverted_others(inverted_elements: usize) -> String {
    match inverted_elements {
        0 | 1 => String::new(),
        2 => " (one other element is inverted too)".to_string(),
        n => format!(" ({} other elements are inverted too)", n - 1),
    }
}

/// The smallest eigenvalue of `D` as a quadratic form on the strain
/// tensor: `eps^T D eps >= lambda (e11^2 + e22^2 + 2 e12^2)` with the
/// engineering shear `gamma = 2 e12` in `D`'s strain vector, i.e. of
/// `S^T D S`, `S = diag(1, 1, sqrt 2)`; zero if `D` is not positive
/// definite.
fn strain_energy_coefficient(d: &[[f64; 3]; 3]) -> f64 {
    let s = [1.0, 1.0, std::f64::consts::SQRT_2];
    let scaled = std::array::from_fn(|i| std::array::from_fn(|j| s[i] * d[i][j] * s[j]));
    let (values, _) = symmetric_eigen_3x3(scaled);
    let lowest = values.iter().copied().fold(f64::INFINITY, f64::min);
    if lowest.is_finite() && lowest > 0.0 {
        lowest
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Isotropic, Material};
    use crate::mesh::{Element, Mesh};

    fn material() -> Material {
        let rubber = Isotropic {
            youngs_modulus: 1e6,
            poissons_ratio: 0.3,
            density: 1e3,
        };
        Material::plane_stress(rubber, 0.01).unwrap()
    }

    /// One element of `kind` on its reference nodes, mapped by
    /// `x -> [[2, 0.3], [0.1, 1.5]] x + (0.2, -0.1)` so that its Jacobian
    /// is no identity.
    fn element(kind: ElementKind) -> Mesh {
        let nodes = kind
            .reference_nodes()
            .iter()
            .map(|p| [2.0 * p[0] + 0.3 * p[1] + 0.2, 0.1 * p[0] + 1.5 * p[1] - 0.1])
            .collect();
        let conn: Vec<usize> = (0..kind.node_count()).collect();
        let element = Element::new(kind, &conn).unwrap();
        Mesh::from_elements(nodes, vec![element]).unwrap()
    }

    /// `u = A x` on the mesh's nodes, over all its degrees of freedom.
    fn linear_field(mesh: &Mesh, a: [[f64; 2]; 2]) -> Vec<f64> {
        mesh.nodes()
            .iter()
            .flat_map(|p| {
                [
                    a[0][0] * p[0] + a[0][1] * p[1],
                    a[1][0] * p[0] + a[1][1] * p[1],
                ]
            })
            .collect()
    }

    #[test]
    fn the_determinant_of_a_linear_field_is_det_of_i_plus_a_for_every_kind() {
        let material = material();
        // det(I + A) = 1.2 * 0.7 - 0.4 * (-0.3) = 0.96; then -0.64 (a
        // stretch of -1.8 along x turns the element over); then a pure
        // rotation by 2 rad: det 1, though its linear strain is large.
        let (c, s) = (2.0_f64.cos(), 2.0_f64.sin());
        let cases = [
            ([[0.2, 0.4], [-0.3, -0.3]], 0.96),
            ([[-1.8, 0.0], [0.0, -0.2]], -0.64),
            ([[c - 1.0, -s], [s, c - 1.0]], 1.0),
        ];
        for kind in ElementKind::ALL {
            let mesh = element(kind);
            let dofs = DofMap::new(&[mesh.node_count()]);
            let check = DeformationCheck::new(&[BodyRef::new(&mesh, &material)], &dofs).unwrap();
            assert_eq!(check.element_count(), 1);
            for (a, expected) in cases {
                let u = linear_field(&mesh, a);
                let dets = check.determinants(0, &u).unwrap();
                assert_eq!(dets.len(), kind.quadrature().len());
                for det in &dets {
                    assert!(
                        (det - expected).abs() < 1e-12,
                        "{kind}: {det} != {expected}"
                    );
                }
                let inversion = check.first_inversion(&u);
                if expected > 0.0 {
                    assert_eq!(inversion, None, "{kind}");
                } else {
                    let inversion = inversion.expect("inverted");
                    assert_eq!((inversion.body, inversion.element), (0, 0));
                    assert_eq!(inversion.kind, kind);
                    assert_eq!(inversion.inverted_elements, 1);
                    assert!((inversion.determinant - expected).abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn a_bent_quadratic_element_inverts_at_some_points_only() {
        // A Q9 whose top-middle node is pushed down far below the bottom:
        // the element folds over near the middle of its top edge.
        let material = material();
        let mesh = element(ElementKind::Quadrilateral9);
        let dofs = DofMap::new(&[mesh.node_count()]);
        let check = DeformationCheck::new(&[BodyRef::new(&mesh, &material)], &dofs).unwrap();
        let mut u = vec![0.0; 2 * mesh.node_count()];
        // Node 6 is the middle of the top edge (Gmsh order).
        u[2 * 6 + 1] = -6.0;
        let dets = check.determinants(0, &u).unwrap();
        assert!(dets.iter().any(|&d| d <= 0.0) && dets.iter().any(|&d| d > 0.0));
        let inversion = check.first_inversion(&u).unwrap();
        let smallest = dets.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(inversion.determinant, smallest);
        assert_eq!(dets[inversion.point], smallest);
    }

    #[test]
    fn the_energy_limit_bounds_the_strain_at_every_point() {
        // The energy of a uniform strain is the sum over the element's
        // points of t w det J eps D eps / 2. A pure shear of |eps| = 1/2
        // strains along D's weakest direction (2 G = E / (1 + nu)): on a
        // triangle (three points of weight 1/6, det J constant) its energy
        // is three times the limit, on the other kinds more than the limit.
        let material = material();
        let shear = 1.0 / 8.0_f64.sqrt();
        for kind in ElementKind::ALL {
            let mesh = element(kind);
            let dofs = DofMap::new(&[mesh.node_count()]);
            let check = DeformationCheck::new(&[BodyRef::new(&mesh, &material)], &dofs).unwrap();
            let limit = check.energy_limit();
            let coords = mesh.element_coordinates(0).unwrap();
            let k = super::super::element_stiffness_matrix(kind, &coords, &material).unwrap();
            let u = linear_field(&mesh, [[0.0, shear], [shear, 0.0]]);
            let energy: f64 = 0.5
                * (0..u.len())
                    .map(|p| (0..u.len()).map(|q| u[p] * k[p][q] * u[q]).sum::<f64>())
                    .sum::<f64>();
            if kind == ElementKind::Triangle3 {
                // t w det J (2 G) / 8 with w = 1/6, det J = 2 * 1.5 - 0.3 * 0.1.
                let expected = 0.01 / 6.0 * 2.97 * (1e6 / 1.3) / 8.0;
                assert!((limit - expected).abs() < 1e-12 * expected, "{limit}");
                let three = 3.0 * limit;
                assert!(
                    (energy - three).abs() < 1e-12 * three,
                    "{energy} != {three}"
                );
            } else {
                assert!(energy > limit, "{kind}: {energy} <= {limit}");
            }
        }
        let selective =
            material.with_volumetric_integration(crate::material::VolumetricIntegration::Selective);
        let mesh = element(ElementKind::Quadrilateral4);
        let dofs = DofMap::new(&[mesh.node_count()]);
        let check = DeformationCheck::new(&[BodyRef::new(&mesh, &selective)], &dofs).unwrap();
        assert_eq!(check.energy_limit(), 0.0);
    }
}
