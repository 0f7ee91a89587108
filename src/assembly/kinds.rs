//! Element matrices of every element kind: stiffness, consistent mass,
//! lumped mass (row sums for linear kinds, HRZ for quadratic ones) and the
//! stress at the centroid.
//!
//! The bilinear quadrilateral goes through the kernels of `element.rs`
//! unchanged, so its results are those of [`super::element_stiffness`] and
//! the other Q4 functions bit for bit; the other kinds use the same
//! formulas with their own shape functions and quadrature
//! ([`ElementKind::quadrature`]).
//!
//! # Lumped mass
//!
//! For T3 and Q4 the row sums of the consistent mass, `rho t integral N_a`,
//! which are positive because the shape functions are. For the quadratic
//! kinds the row sums are not all positive (zero or negative at the
//! corners of T6 and Q8), so the lumped mass is the HRZ lumping (Hinton,
//! Rock and Zienkiewicz, 1976): the diagonal of the consistent mass scaled
//! to the element's mass,
//!
//! ```text
//! m_a = M_aa  (rho t A) / (sum_b M_bb),
//! ```
//!
//! positive for every node because every diagonal entry is.

use super::element::{
    add_node_pair_stiffness, check, element_consistent_mass, element_lumped_mass, element_stress,
    selective_stiffness_and_mass, stiffness_and_mass,
};
use super::AssemblyError;
use crate::element::{check_element, kind_gradients, ElementKind, GeometryDefect, MAX_NODES};
use crate::material::Material;

/// The largest number of element degrees of freedom.
pub(crate) const MAX_DOFS: usize = 2 * MAX_NODES;

/// Map an element geometry defect of any kind to the public error.
fn check_kind(kind: ElementKind, coords: &[[f64; 2]]) -> Result<(), AssemblyError> {
    if coords.len() != kind.node_count() {
        return Err(AssemblyError::SizeMismatch {
            what: "element coordinates",
            expected: kind.node_count(),
            found: coords.len(),
        });
    }
    if kind == ElementKind::Quadrilateral4 {
        return check(&[coords[0], coords[1], coords[2], coords[3]]);
    }
    check_element(kind, coords).map_err(|d| match d {
        GeometryDefect::NonFinite => AssemblyError::NonFinite {
            what: "element coordinates",
        },
        GeometryDefect::Jacobian(jacobian) => AssemblyError::InvalidElement { jacobian },
        GeometryDefect::Unevaluable(u) => AssemblyError::UnevaluableElement {
            size: u.size,
            position: u.position,
            reason: u.reason,
        },
    })
}

/// What an element's stiffness and mass take from its body's material,
/// evaluated once per body.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ElementProperties {
    /// The constitutive matrix `D`.
    pub(crate) d: [[f64; 3]; 3],
    pub(crate) thickness: f64,
    pub(crate) density: f64,
    /// Whether the Q4's volumetric part is integrated at the centroid.
    pub(crate) selective: bool,
}

impl ElementProperties {
    pub(crate) fn of(material: &Material) -> ElementProperties {
        ElementProperties {
            d: material.constitutive_matrix(),
            thickness: material.thickness(),
            density: material.density(),
            selective: material.integrates_volume_selectively(),
        }
    }
}

/// Stiffness (`2n x 2n`, upper-left block of `k`) and scalar consistent
/// mass (`n x n`, per direction) of a valid element with `n` nodes; entries
/// outside those blocks are zero. Q4 by [`stiffness_and_mass`], bit for bit,
/// or by [`selective_stiffness_and_mass`] if `selective`.
pub(crate) fn kind_stiffness_and_mass(
    kind: ElementKind,
    coords: &[[f64; 2]],
    properties: &ElementProperties,
    k: &mut [[f64; MAX_DOFS]; MAX_DOFS],
    m: &mut [[f64; MAX_NODES]; MAX_NODES],
) {
    let ElementProperties {
        d,
        thickness,
        density,
        selective,
    } = properties;
    let (thickness, density, selective) = (*thickness, *density, *selective);
    *k = [[0.0; MAX_DOFS]; MAX_DOFS];
    *m = [[0.0; MAX_NODES]; MAX_NODES];
    if kind == ElementKind::Quadrilateral4 {
        let corners = [coords[0], coords[1], coords[2], coords[3]];
        let (mut k4, mut m4) = ([[0.0; 8]; 8], [[0.0; 4]; 4]);
        let kernel = if selective {
            selective_stiffness_and_mass
        } else {
            stiffness_and_mass
        };
        kernel(&corners, d, thickness, density, &mut k4, &mut m4);
        for p in 0..8 {
            k[p][..8].copy_from_slice(&k4[p]);
        }
        for a in 0..4 {
            m[a][..4].copy_from_slice(&m4[a]);
        }
        return;
    }
    let n = kind.node_count();
    for &([xi, eta], w) in kind.quadrature() {
        let (g, det) = kind_gradients(kind, coords, xi, eta);
        let f = det * w * thickness;
        let shape = kind.shape_functions(xi, eta);
        let fm = f * density;
        for a in 0..n {
            let (ax, ay) = (g[0][a] * f, g[1][a] * f);
            for b in a..n {
                add_node_pair_stiffness(k, d, a, b, [ax, ay], [g[0][b], g[1][b]]);
                m[a][b] += fm * shape[a] * shape[b];
            }
        }
    }
    for a in 0..n {
        for b in 0..a {
            m[a][b] = m[b][a];
        }
    }
    for p in 0..2 * n {
        for q in 0..p {
            k[p][q] = k[q][p];
        }
    }
}

/// The lumped scalar mass of an element from its scalar consistent mass
/// `m` (`n x n`): row sums for linear kinds (summed in the order the Q4
/// kernels always summed them), HRZ for quadratic ones (see the module
/// documentation).
pub(crate) fn lumped_diagonal(
    kind: ElementKind,
    m: &[[f64; MAX_NODES]; MAX_NODES],
) -> [f64; MAX_NODES] {
    let n = kind.node_count();
    let mut out = [0.0; MAX_NODES];
    if kind.order() == 1 {
        for a in 0..n {
            out[a] = m[a][..n].iter().sum();
        }
        return out;
    }
    let total: f64 = m[..n].iter().map(|row| row[..n].iter().sum::<f64>()).sum();
    let diagonal: f64 = (0..n).map(|a| m[a][a]).sum();
    for a in 0..n {
        out[a] = m[a][a] * (total / diagonal);
    }
    out
}

/// The stiffness matrix (`2n x 2n`, DOFs node by node, x before y) of an
/// element of any kind with nodes at `coords` (in the kind's node order),
/// by the kind's quadrature ([`ElementKind::quadrature`]); for Q4 the
/// matrix of [`super::element_stiffness`].
///
/// ```
/// use contact2d::assembly::element_stiffness_matrix;
/// use contact2d::element::ElementKind;
/// use contact2d::material::{Isotropic, Material};
/// let steel = Isotropic { youngs_modulus: 210e9, poissons_ratio: 0.3, density: 7800.0 };
/// let material = Material::plane_stress(steel, 0.01).unwrap();
/// let t3 = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
/// let k = element_stiffness_matrix(ElementKind::Triangle3, &t3, &material).unwrap();
/// assert_eq!((k.len(), k[0].len()), (6, 6));
/// // A rigid translation stores no energy.
/// assert!(k.iter().all(|row| row.iter().step_by(2).sum::<f64>().abs() < 1e-3));
/// ```
///
/// # Errors
/// [`AssemblyError::SizeMismatch`] if `coords` does not have
/// `kind.node_count()` points; as [`super::element_stiffness`] for a bad
/// geometry.
pub fn element_stiffness_matrix(
    kind: ElementKind,
    coords: &[[f64; 2]],
    material: &Material,
) -> Result<Vec<Vec<f64>>, AssemblyError> {
    check_kind(kind, coords)?;
    let (k, _) = matrices(kind, coords, material);
    let size = 2 * kind.node_count();
    Ok(k[..size].iter().map(|row| row[..size].to_vec()).collect())
}

fn matrices(
    kind: ElementKind,
    coords: &[[f64; 2]],
    material: &Material,
) -> (
    Box<[[f64; MAX_DOFS]; MAX_DOFS]>,
    [[f64; MAX_NODES]; MAX_NODES],
) {
    let mut k = Box::new([[0.0; MAX_DOFS]; MAX_DOFS]);
    let mut m = [[0.0; MAX_NODES]; MAX_NODES];
    kind_stiffness_and_mass(
        kind,
        coords,
        &ElementProperties::of(material),
        &mut k,
        &mut m,
    );
    (k, m)
}

/// The consistent mass matrix (`2n x 2n`) of an element of any kind,
/// `rho t integral N_a N_b dA` in each direction; for Q4 the matrix of
/// [`super::element_consistent_mass`].
///
/// # Errors
/// As [`element_stiffness_matrix`].
pub fn element_consistent_mass_matrix(
    kind: ElementKind,
    coords: &[[f64; 2]],
    material: &Material,
) -> Result<Vec<Vec<f64>>, AssemblyError> {
    check_kind(kind, coords)?;
    if kind == ElementKind::Quadrilateral4 {
        let corners = [coords[0], coords[1], coords[2], coords[3]];
        let m = element_consistent_mass(&corners, material)?;
        return Ok(m.iter().map(|row| row.to_vec()).collect());
    }
    let (_, m) = matrices(kind, coords, material);
    let n = kind.node_count();
    let mut out = vec![vec![0.0; 2 * n]; 2 * n];
    for a in 0..n {
        for b in 0..n {
            out[2 * a][2 * b] = m[a][b];
            out[2 * a + 1][2 * b + 1] = m[a][b];
        }
    }
    Ok(out)
}

/// The lumped mass (the diagonal, `2n` entries) of an element of any kind:
/// row sums of the consistent mass for T3 and Q4 (for Q4 the values of
/// [`super::element_lumped_mass`]), HRZ lumping for T6, Q8 and Q9 (see the
/// module documentation). Every entry is positive for a valid element, and
/// the entries of each direction sum to the element's mass.
///
/// ```
/// use contact2d::assembly::element_lumped_mass_diagonal;
/// use contact2d::element::ElementKind;
/// use contact2d::material::{Isotropic, Material};
/// let rubber = Isotropic { youngs_modulus: 1e6, poissons_ratio: 0.45, density: 1000.0 };
/// let material = Material::plane_strain(rubber, 1.0).unwrap();
/// let kind = ElementKind::Triangle6;
/// let lumped = element_lumped_mass_diagonal(kind, kind.reference_nodes(), &material).unwrap();
/// // Row sums would give the corners nothing; HRZ gives them 1/19 of the mass each.
/// assert!(lumped.iter().all(|&m| m > 0.0));
/// assert!((lumped[0] - 500.0 / 19.0).abs() < 1e-9);
/// ```
///
/// # Errors
/// As [`element_stiffness_matrix`].
pub fn element_lumped_mass_diagonal(
    kind: ElementKind,
    coords: &[[f64; 2]],
    material: &Material,
) -> Result<Vec<f64>, AssemblyError> {
    check_kind(kind, coords)?;
    if kind == ElementKind::Quadrilateral4 {
        let corners = [coords[0], coords[1], coords[2], coords[3]];
        return Ok(element_lumped_mass(&corners, material)?.to_vec());
    }
    let (_, m) = matrices(kind, coords, material);
    let lumped = lumped_diagonal(kind, &m);
    Ok(lumped[..kind.node_count()]
        .iter()
        .flat_map(|&v| [v, v])
        .collect())
}

/// The stress `(sigma_xx, sigma_yy, sigma_xy)` at the centroid of an
/// element of any kind ([`ElementKind::centroid`]) for the element
/// displacement `displacement` (`2n` entries, node by node, x before y);
/// for Q4 the value of [`super::element_stress`]. Exact for a displacement
/// linear in `x` and `y`.
///
/// # Errors
/// As [`element_stiffness_matrix`], [`AssemblyError::SizeMismatch`] for a
/// displacement of the wrong length, [`AssemblyError::NonFinite`] for a
/// non-finite one.
pub fn element_stress_at_centroid(
    kind: ElementKind,
    coords: &[[f64; 2]],
    material: &Material,
    displacement: &[f64],
) -> Result<[f64; 3], AssemblyError> {
    check_kind(kind, coords)?;
    let n = kind.node_count();
    if displacement.len() != 2 * n {
        return Err(AssemblyError::SizeMismatch {
            what: "element displacement",
            expected: 2 * n,
            found: displacement.len(),
        });
    }
    if kind == ElementKind::Quadrilateral4 {
        let corners = [coords[0], coords[1], coords[2], coords[3]];
        let u: [f64; 8] = std::array::from_fn(|i| displacement[i]);
        return element_stress(&corners, material, &u);
    }
    if displacement.iter().any(|v| !v.is_finite()) {
        return Err(AssemblyError::NonFinite {
            what: "element displacement",
        });
    }
    let [xi, eta] = kind.centroid();
    let (g, _) = kind_gradients(kind, coords, xi, eta);
    let mut eps = [0.0; 3];
    for a in 0..n {
        let (ux, uy) = (displacement[2 * a], displacement[2 * a + 1]);
        eps[0] += g[0][a] * ux;
        eps[1] += g[1][a] * uy;
        eps[2] += g[1][a] * ux + g[0][a] * uy;
    }
    let d = material.constitutive_matrix();
    let mut sigma = [0.0; 3];
    for (r, s) in sigma.iter_mut().enumerate() {
        *s = d[r][0] * eps[0] + d[r][1] * eps[1] + d[r][2] * eps[2];
    }
    Ok(sigma)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::Isotropic;

    fn material() -> Material {
        Material::plane_stress(
            Isotropic {
                youngs_modulus: 100.0,
                poissons_ratio: 0.25,
                density: 3.0,
            },
            0.5,
        )
        .unwrap()
    }

    /// A distorted straight-sided element of each kind (middle nodes at
    /// the middles of straight edges), and its area.
    fn element(kind: ElementKind) -> (Vec<[f64; 2]>, f64) {
        let corners: &[[f64; 2]] = if kind.is_triangle() {
            &[[0.1, 0.0], [1.2, 0.3], [0.4, 0.9]]
        } else {
            &[[0.1, 0.0], [1.2, 0.3], [1.0, 1.1], [-0.1, 0.8]]
        };
        let map = |[xi, eta]: [f64; 2]| {
            let n = if kind.is_triangle() {
                ElementKind::Triangle3.shape_functions(xi, eta)
            } else {
                ElementKind::Quadrilateral4.shape_functions(xi, eta)
            };
            let mut p = [0.0; 2];
            for (a, c) in corners.iter().enumerate() {
                p[0] += n[a] * c[0];
                p[1] += n[a] * c[1];
            }
            p
        };
        let coords: Vec<[f64; 2]> = kind.reference_nodes().iter().map(|&r| map(r)).collect();
        let area = 0.5
            * (0..corners.len())
                .map(|a| {
                    let (p, q) = (corners[a], corners[(a + 1) % corners.len()]);
                    p[0] * q[1] - q[0] * p[1]
                })
                .sum::<f64>();
        (coords, area)
    }

    #[test]
    fn masses_sum_to_the_element_mass_and_lumped_masses_are_positive() {
        let mat = material();
        for kind in ElementKind::ALL {
            let (coords, area) = element(kind);
            let mass = mat.density() * mat.thickness() * area;
            let m = element_consistent_mass_matrix(kind, &coords, &mat).unwrap();
            let total: f64 = m.iter().flatten().sum::<f64>() / 2.0;
            assert!(
                (total - mass).abs() < 1e-13 * mass,
                "{kind}: {total} vs {mass}"
            );
            let lumped = element_lumped_mass_diagonal(kind, &coords, &mat).unwrap();
            assert!(lumped.iter().all(|&v| v > 0.0), "{kind}: {lumped:?}");
            let sum: f64 = lumped.iter().step_by(2).sum();
            assert!((sum - mass).abs() < 1e-13 * mass, "{kind}");
        }
    }

    #[test]
    fn hrz_of_the_reference_quadratic_elements_is_the_textbook_one() {
        let mat = material();
        let rho_t = mat.density() * mat.thickness();
        // T6: corners 3/57 and middles 16/57 of the mass (the diagonal of
        // the consistent mass is 6 at the corners and 32 at the middles).
        let kind = ElementKind::Triangle6;
        let l = element_lumped_mass_diagonal(kind, kind.reference_nodes(), &mat).unwrap();
        let mass = 0.5 * rho_t;
        assert!((l[0] - 3.0 / 57.0 * mass).abs() < 1e-14);
        assert!((l[6] - 16.0 / 57.0 * mass).abs() < 1e-14);
        // Q9: corner 1/36, middle 4/36, centre 16/36 (the row sums, all positive).
        let kind = ElementKind::Quadrilateral9;
        let l = element_lumped_mass_diagonal(kind, kind.reference_nodes(), &mat).unwrap();
        let mass = 4.0 * rho_t;
        assert!((l[0] - mass / 36.0).abs() < 1e-14);
        assert!((l[8] - 4.0 * mass / 36.0).abs() < 1e-14);
        assert!((l[16] - 16.0 * mass / 36.0).abs() < 1e-14);
    }

    #[test]
    fn stiffness_has_three_rigid_modes_and_q4_is_unchanged() {
        let mat = material();
        for kind in ElementKind::ALL {
            let (coords, _) = element(kind);
            let k = element_stiffness_matrix(kind, &coords, &mat).unwrap();
            // Rigid motions: translations and the rotation (-y, x).
            for mode in 0..3 {
                let u: Vec<f64> = coords
                    .iter()
                    .flat_map(|p| match mode {
                        0 => [1.0, 0.0],
                        1 => [0.0, 1.0],
                        _ => [-p[1], p[0]],
                    })
                    .collect();
                for row in &k {
                    let f: f64 = row.iter().zip(&u).map(|(a, b)| a * b).sum();
                    assert!(f.abs() < 1e-12 * 100.0, "{kind} mode {mode}: {f}");
                }
            }
        }
        let (coords, _) = element(ElementKind::Quadrilateral4);
        let q4: [[f64; 2]; 4] = std::array::from_fn(|a| coords[a]);
        let k = element_stiffness_matrix(ElementKind::Quadrilateral4, &coords, &mat).unwrap();
        let old = super::super::element_stiffness(&q4, &mat).unwrap();
        for p in 0..8 {
            assert_eq!(k[p], old[p]);
        }
    }

    #[test]
    fn wrong_sizes_are_errors() {
        let mat = material();
        assert!(matches!(
            element_stiffness_matrix(ElementKind::Triangle6, &[[0.0, 0.0]; 3], &mat),
            Err(AssemblyError::SizeMismatch {
                expected: 6,
                found: 3,
                ..
            })
        ));
        let kind = ElementKind::Triangle3;
        assert!(matches!(
            element_stress_at_centroid(kind, kind.reference_nodes(), &mat, &[0.0; 4]),
            Err(AssemblyError::SizeMismatch {
                expected: 6,
                found: 4,
                ..
            })
        ));
    }
}
