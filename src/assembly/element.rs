//! Element matrices of the bilinear quadrilateral: stiffness, consistent
//! and lumped mass, and the stress at the centroid.
//!
//! Element degrees of freedom are ordered node by node, x before y:
//! `u_e = (u_0x, u_0y, u_1x, u_1y, u_2x, u_2y, u_3x, u_3y)`.

use super::AssemblyError;
use crate::element::{
    check_geometry, jacobian_determinant, physical_gradients, shape_functions, GeometryDefect,
    GAUSS_2X2,
};
use crate::material::{Material, PlaneCondition};

/// Map an element geometry defect to the public error.
pub(crate) fn check(coords: &[[f64; 2]; 4]) -> Result<(), AssemblyError> {
    check_geometry(coords).map_err(|d| match d {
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

/// Stiffness (8x8) and scalar consistent mass (4x4, per direction) of a
/// valid element, both by 2x2 Gauss quadrature; the stiffness is built on
/// its upper triangle and mirrored, so it is exactly symmetric.
pub(crate) fn stiffness_and_mass(
    coords: &[[f64; 2]; 4],
    d: &[[f64; 3]; 3],
    thickness: f64,
    density: f64,
    k: &mut [[f64; 8]; 8],
    m: &mut [[f64; 4]; 4],
) {
    *k = [[0.0; 8]; 8];
    *m = [[0.0; 4]; 4];
    for &([xi, eta], w) in &GAUSS_2X2 {
        let (g, det) = physical_gradients(coords, xi, eta);
        let f = det * w * thickness;
        let n = shape_functions(xi, eta);
        let fm = f * density;
        for a in 0..4 {
            let (ax, ay) = (g[0][a] * f, g[1][a] * f);
            for b in a..4 {
                add_node_pair_stiffness(k, d, a, b, [ax, ay], [g[0][b], g[1][b]]);
                m[a][b] += fm * n[a] * n[b];
            }
        }
    }
    for a in 0..4 {
        for b in 0..a {
            m[a][b] = m[b][a];
        }
    }
    for p in 0..8 {
        for q in 0..p {
            k[p][q] = k[q][p];
        }
    }
}

/// As [`stiffness_and_mass`], with the volumetric part of the stiffness
/// (`lambda' m m^T`, `lambda' = D_12`, `m = (1, 1, 0)`) integrated by the
/// one-point rule at the centroid and the rest by 2x2 Gauss: selective
/// reduced integration (see [`crate::material::VolumetricIntegration`]).
pub(crate) fn selective_stiffness_and_mass(
    coords: &[[f64; 2]; 4],
    d: &[[f64; 3]; 3],
    thickness: f64,
    density: f64,
    k: &mut [[f64; 8]; 8],
    m: &mut [[f64; 4]; 4],
) {
    let lambda = d[0][1];
    let mut shear = *d;
    for row in shear.iter_mut().take(2) {
        row[0] -= lambda;
        row[1] -= lambda;
    }
    stiffness_and_mass(coords, &shear, thickness, density, k, m);
    // lambda' (div u)^2 at the centroid, weight 4 (the reference area):
    // K_pq += 4 t det J lambda' dN_a/dx_i dN_b/dx_j for p = 2a + i, q = 2b + j.
    let (g, det) = physical_gradients(coords, 0.0, 0.0);
    let f = 4.0 * det * thickness * lambda;
    for p in 0..8 {
        for q in p..8 {
            let v = f * g[p % 2][p / 2] * g[q % 2][q / 2];
            k[p][q] += v;
            if q != p {
                k[q][p] += v;
            }
        }
    }
}

/// The element stiffness matrix
///
/// ```text
/// K_e = t  integral over the element of  B^T D B dA
///     ~ t  sum_g  w_g  B(xi_g)^T D B(xi_g)  det J(xi_g)
/// ```
///
/// by 2x2 Gauss quadrature (full integration; for a material that
/// [integrates the volume selectively](Material::integrates_volume_selectively),
/// the volumetric part at the centroid), with `t` the thickness, `D`
/// the [constitutive matrix](Material::constitutive_matrix) and the
/// strain–displacement matrix `B = [B_0 B_1 B_2 B_3]`,
///
/// ```text
///       | dN_a/dx     0    |
/// B_a = |    0     dN_a/dy |     eps = B u_e  (engineering shear strain).
///       | dN_a/dy  dN_a/dx |
/// ```
///
/// The result is symmetric positive semidefinite with exactly three zero
/// eigenvalues (the rigid motions) for any valid element.
///
/// # Errors
/// [`AssemblyError::NonFinite`] for NaN or infinite corners,
/// [`AssemblyError::InvalidElement`] if `det J` is not positive at a Gauss
/// point (clockwise, collapsed or badly distorted element).
pub fn element_stiffness(
    coords: &[[f64; 2]; 4],
    material: &Material,
) -> Result<[[f64; 8]; 8], AssemblyError> {
    check(coords)?;
    let (mut k, mut m) = ([[0.0; 8]; 8], [[0.0; 4]; 4]);
    let kernel = if material.integrates_volume_selectively() {
        selective_stiffness_and_mass
    } else {
        stiffness_and_mass
    };
    kernel(
        coords,
        &material.constitutive_matrix(),
        material.thickness(),
        material.density(),
        &mut k,
        &mut m,
    );
    Ok(k)
}

/// Expand a scalar 4x4 mass matrix to the 8x8 element matrix `m ⊗ I_2`.
pub(crate) fn expand_mass(m: &[[f64; 4]; 4]) -> [[f64; 8]; 8] {
    let mut out = [[0.0; 8]; 8];
    for a in 0..4 {
        for b in 0..4 {
            out[2 * a][2 * b] = m[a][b];
            out[2 * a + 1][2 * b + 1] = m[a][b];
        }
    }
    out
}

/// The scalar (one direction) consistent element mass.
pub(crate) fn scalar_mass(
    coords: &[[f64; 2]; 4],
    material: &Material,
) -> Result<[[f64; 4]; 4], AssemblyError> {
    check(coords)?;
    let mut m = [[0.0; 4]; 4];
    let f0 = material.density() * material.thickness();
    for &([xi, eta], w) in &GAUSS_2X2 {
        let det = jacobian_determinant(coords, xi, eta);
        let n = shape_functions(xi, eta);
        let f = f0 * det * w;
        for a in 0..4 {
            for b in a..4 {
                m[a][b] += f * n[a] * n[b];
            }
        }
    }
    for a in 0..4 {
        for b in 0..a {
            m[a][b] = m[b][a];
        }
    }
    Ok(m)
}

/// The consistent element mass matrix
///
/// ```text
/// M_e[2a + i][2b + j] = delta_ij  rho t  integral of N_a N_b dA
/// ```
///
/// by 2x2 Gauss quadrature, which is exact on parallelograms. Its entries in
/// each direction sum to the element mass `rho t A`; for a rectangle the
/// scalar block is `rho t A / 36 [[4 2 1 2] [2 4 2 1] [1 2 4 2] [2 1 2 4]]`.
///
/// # Errors
/// As [`element_stiffness`].
pub fn element_consistent_mass(
    coords: &[[f64; 2]; 4],
    material: &Material,
) -> Result<[[f64; 8]; 8], AssemblyError> {
    Ok(expand_mass(&scalar_mass(coords, material)?))
}

/// The lumped (row-sum) element mass: the diagonal of the lumped matrix,
/// entry `2a + i` equal to the sum of row `2a + i` of
/// [`element_consistent_mass`], i.e. `rho t integral of N_a dA` (a quarter
/// of the element mass for a parallelogram). Because the shape functions
/// are non-negative, every entry is positive for a valid element.
///
/// # Errors
/// As [`element_stiffness`].
pub fn element_lumped_mass(
    coords: &[[f64; 2]; 4],
    material: &Material,
) -> Result<[f64; 8], AssemblyError> {
    let m = scalar_mass(coords, material)?;
    let mut out = [0.0; 8];
    for a in 0..4 {
        let s: f64 = m[a].iter().sum();
        out[2 * a] = s;
        out[2 * a + 1] = s;
    }
    Ok(out)
}

/// The stress `sigma = D B(0, 0) u_e = (sigma_xx, sigma_yy, sigma_xy)` at the
/// element centroid (`xi = eta = 0`), the point where the bilinear element's
/// stress is most accurate. For a displacement field linear in `x` and `y`
/// the stress is constant and this is exact.
///
/// # Errors
/// As [`element_stiffness`], plus [`AssemblyError::NonFinite`] for a
/// non-finite displacement.
pub fn element_stress(
    coords: &[[f64; 2]; 4],
    material: &Material,
    displacement: &[f64; 8],
) -> Result<[f64; 3], AssemblyError> {
    check(coords)?;
    if displacement.iter().any(|v| !v.is_finite()) {
        return Err(AssemblyError::NonFinite {
            what: "element displacement",
        });
    }
    let (g, _) = physical_gradients(coords, 0.0, 0.0);
    let mut eps = [0.0; 3];
    for a in 0..4 {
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

/// The von Mises equivalent stress of an in-plane stress state
/// `(sigma_xx, sigma_yy, sigma_xy)`,
///
/// ```text
/// sigma_vm = sqrt( ((sxx - syy)^2 + (syy - szz)^2 + (szz - sxx)^2) / 2 + 3 sxy^2 ),
/// ```
///
/// with `szz = 0` in plane stress and `szz = nu (sxx + syy)` in plane strain.
pub fn von_mises(stress: [f64; 3], material: &Material) -> f64 {
    let [sxx, syy, sxy] = stress;
    let szz = match material.condition() {
        PlaneCondition::PlaneStress => 0.0,
        PlaneCondition::PlaneStrain => material.poissons_ratio() * (sxx + syy),
    };
    let (a, b, c) = (sxx - syy, syy - szz, szz - sxx);
    (0.5 * (a * a + b * b + c * c) + 3.0 * sxy * sxy).sqrt()
}

/// `B_a^T D B_b` of the node pair `a <= b` at one quadrature point, added
/// into the upper triangle of `k` (the lower-left entry of the diagonal
/// block `a == b` is its mirror, left out): `weighted_a` is node `a`'s
/// shape-function gradient times the point's weight, `gradient_b` node
/// `b`'s. Every element kind's stiffness is summed by this one kernel.
#[inline]
pub(crate) fn add_node_pair_stiffness<const N: usize>(
    k: &mut [[f64; N]; N],
    d: &[[f64; 3]; 3],
    a: usize,
    b: usize,
    weighted_a: [f64; 2],
    gradient_b: [f64; 2],
) {
    let [ax, ay] = weighted_a;
    let [bx, by] = gradient_b;
    // D B_b, columns for u_bx and u_by
    let c0 = [
        d[0][0] * bx + d[0][2] * by,
        d[1][0] * bx + d[1][2] * by,
        d[2][0] * bx + d[2][2] * by,
    ];
    let c1 = [
        d[0][1] * by + d[0][2] * bx,
        d[1][1] * by + d[1][2] * bx,
        d[2][1] * by + d[2][2] * bx,
    ];
    // B_a^T rows: (ax, 0, ay) and (0, ay, ax)
    k[2 * a][2 * b] += ax * c0[0] + ay * c0[2];
    k[2 * a][2 * b + 1] += ax * c1[0] + ay * c1[2];
    k[2 * a + 1][2 * b + 1] += ay * c1[1] + ax * c1[2];
    if b != a {
        k[2 * a + 1][2 * b] += ay * c0[1] + ax * c0[2];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::Isotropic;

    fn steel() -> Material {
        Material::plane_stress(
            Isotropic {
                youngs_modulus: 200.0,
                poissons_ratio: 0.3,
                density: 2.0,
            },
            0.5,
        )
        .unwrap()
    }

    #[test]
    fn rectangle_mass_is_the_textbook_one() {
        let coords = [[0.0, 0.0], [2.0, 0.0], [2.0, 3.0], [0.0, 3.0]];
        let m = element_consistent_mass(&coords, &steel()).unwrap();
        let total = 2.0 * 0.5 * 6.0;
        let pattern = [
            [4.0, 2.0, 1.0, 2.0],
            [2.0, 4.0, 2.0, 1.0],
            [1.0, 2.0, 4.0, 2.0],
            [2.0, 1.0, 2.0, 4.0],
        ];
        for a in 0..4 {
            for b in 0..4 {
                let expected = total / 36.0 * pattern[a][b];
                assert!((m[2 * a][2 * b] - expected).abs() < 1e-14 * total);
                assert!((m[2 * a + 1][2 * b + 1] - expected).abs() < 1e-14 * total);
                assert_eq!(m[2 * a][2 * b + 1], 0.0);
            }
        }
        let lumped = element_lumped_mass(&coords, &steel()).unwrap();
        assert!(lumped
            .iter()
            .all(|&v| (v - total / 4.0).abs() < 1e-14 * total));
    }

    #[test]
    fn square_stiffness_matches_the_closed_form() {
        // Unit square, E = 1, nu = 0, t = 1: k_00 = (D11 + D33) / 3 = 1/3 + 1/6 = 1/2
        let mat = Material::plane_stress(
            Isotropic {
                youngs_modulus: 1.0,
                poissons_ratio: 0.0,
                density: 1.0,
            },
            1.0,
        )
        .unwrap();
        let coords = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let k = element_stiffness(&coords, &mat).unwrap();
        assert!((k[0][0] - 0.5).abs() < 1e-15);
        // k between u_0x and u_0y: (nu + (1 - nu)/2) / 4 = 1/8
        assert!((k[0][1] - 0.125).abs() < 1e-15);
        // k between u_0x and u_2x (opposite corner): -(D11 + D33)/6 = -1/4
        assert!((k[0][4] + 0.25).abs() < 1e-15);
        for p in 0..8 {
            for q in 0..8 {
                assert_eq!(k[p][q], k[q][p]);
            }
        }
    }

    #[test]
    fn element_functions_reject_bad_geometry() {
        let cw = [[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]];
        let m = steel();
        assert!(matches!(
            element_stiffness(&cw, &m),
            Err(AssemblyError::InvalidElement { .. })
        ));
        assert!(matches!(
            element_consistent_mass(&cw, &m),
            Err(AssemblyError::InvalidElement { .. })
        ));
        assert!(matches!(
            element_lumped_mass(&cw, &m),
            Err(AssemblyError::InvalidElement { .. })
        ));
        assert!(matches!(
            element_stress(&cw, &m, &[0.0; 8]),
            Err(AssemblyError::InvalidElement { .. })
        ));
        let nan = [[0.0, 0.0], [1.0, 0.0], [1.0, f64::NAN], [0.0, 1.0]];
        assert!(matches!(
            element_stiffness(&nan, &m),
            Err(AssemblyError::NonFinite { .. })
        ));
        let ok = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let mut u = [0.0; 8];
        u[3] = f64::INFINITY;
        assert!(matches!(
            element_stress(&ok, &m, &u),
            Err(AssemblyError::NonFinite { .. })
        ));
    }

    #[test]
    fn von_mises_of_simple_states() {
        let ps = steel();
        assert!((von_mises([1.0, 0.0, 0.0], &ps) - 1.0).abs() < 1e-15);
        assert!((von_mises([0.0, 0.0, 1.0], &ps) - 3f64.sqrt()).abs() < 1e-15);
        let pe = Material::plane_strain(
            Isotropic {
                youngs_modulus: 200.0,
                poissons_ratio: 0.25,
                density: 2.0,
            },
            1.0,
        )
        .unwrap();
        // sxx = syy = 1, szz = 0.5: sqrt((0 + 0.25 + 0.25)/2) = 0.5
        assert!((von_mises([1.0, 1.0, 0.0], &pe) - 0.5).abs() < 1e-15);
    }
}
