//! Linear elastic isotropic materials in plane stress or plane strain.
//!
//! A [`Material`] holds Young's modulus `E`, Poisson's ratio `nu`, the
//! density `rho` (given together, by name, as [`Isotropic`]) and the
//! out-of-plane thickness `t` of a two-dimensional body. Stresses and strains use Voigt notation with the *engineering*
//! shear strain,
//!
//! ```text
//! eps   = (eps_xx, eps_yy, gamma_xy),   gamma_xy = du_x/dy + du_y/dx,
//! sigma = (sigma_xx, sigma_yy, sigma_xy) = D eps,
//! ```
//!
//! and the constitutive matrix `D` depends on the plane condition:
//!
//! ```text
//!                   E     | 1   nu     0      |
//! plane stress: -------   | nu  1      0      |     (sigma_zz = 0)
//!               1 - nu^2  | 0   0  (1 - nu)/2 |
//!
//!                        E           | 1 - nu   nu        0       |
//! plane strain: -------------------  | nu     1 - nu      0       |   (eps_zz = 0)
//!               (1 + nu) (1 - 2 nu)  | 0        0    (1 - 2 nu)/2 |
//! ```
//!
//! Both have the shear entry `G = E / (2 (1 + nu))`. `D` is positive
//! definite exactly when `E > 0` and `-1 < nu < 1/2`, which the constructors
//! enforce (plane stress alone would allow `nu` up to 1, but a material with
//! `nu >= 1/2` is not a valid isotropic solid).
//!
//! The thickness `t` multiplies every area integral (stiffness, mass, loads),
//! so forces are forces and not forces per unit thickness; the density is
//! mass per unit *volume*.

/// The two-dimensional idealisation of a thin or a long body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaneCondition {
    /// Thin plate loaded in its plane: `sigma_zz = sigma_xz = sigma_yz = 0`.
    PlaneStress,
    /// Long prism loaded uniformly along its axis: `eps_zz = 0`, so
    /// `sigma_zz = nu (sigma_xx + sigma_yy)`.
    PlaneStrain,
}

/// The three bulk parameters of a linear elastic isotropic solid, by name,
/// so that a call site cannot swap two of them silently (Young's modulus
/// and the density are often numbers of similar size).
///
/// This is plain data; [`Material::plane_stress`] and
/// [`Material::plane_strain`] validate it together with the thickness.
///
/// ```
/// use contact2d::material::{Isotropic, Material};
/// # fn main() -> Result<(), contact2d::material::MaterialError> {
/// let steel = Isotropic { youngs_modulus: 2.058e11, poissons_ratio: 0.3, density: 7850.0 };
/// let plate = Material::plane_stress(steel, 0.001)?;
/// let slice = Material::plane_strain(steel, 1.0)?;
/// assert_eq!(plate.isotropic(), slice.isotropic());
/// # Ok(()) }
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Isotropic {
    /// Young's modulus `E` (force / area); finite and positive.
    pub youngs_modulus: f64,
    /// Poisson's ratio `nu`; finite and in the open interval `(-1, 0.5)`.
    pub poissons_ratio: f64,
    /// Density `rho`, mass per unit *volume*; finite and positive.
    pub density: f64,
}

/// Poisson's ratio above which a plane-strain material counts as nearly
/// incompressible: [`VolumetricIntegration::Automatic`] then integrates the
/// bilinear quadrilateral's volumetric stiffness selectively. At `nu = 0.4`
/// the standard element's error in a thick-walled cylinder is still about
/// one per cent on a modest mesh, and below it the two formulations differ
/// little; keeping the standard one there keeps the results of every
/// ordinary model as they always were.
pub const NEARLY_INCOMPRESSIBLE: f64 = 0.4;

/// How the bilinear quadrilateral (Q4) integrates its stiffness: the
/// remedy for volumetric locking of nearly incompressible materials
/// (rubber: `nu = 0.49` to `0.4999`).
///
/// The stiffness splits as `D = lambda' m m^T + D_s` with `m = (1, 1, 0)`,
/// `lambda' = D_12` (Lame's `lambda` in plane strain) and `D_s = G diag(2, 2,
/// 1)`. Selective reduced integration integrates the shear part `D_s` with
/// the 2x2 rule and the volumetric part `lambda' m m^T` with the one-point
/// rule at the centroid, so the element has one volumetric constraint
/// instead of four and does not lock as `nu -> 1/2`; it still passes the
/// patch test and has no spurious zero-energy mode (the shear part alone
/// has rank 5). See `docs/theory.md` for the derivation. Other element
/// kinds are always integrated fully, whatever this setting: the quadratic
/// ones (T6, Q8, Q9) are the other remedy for locking (within 0.7 % in a
/// thick-walled cylinder at `nu = 0.4999`), but the linear triangle (T3)
/// has no element-level remedy (its strain is constant: there is nothing
/// to integrate less) and locks: 8 % too stiff at `nu = 0.49` and 26 % at
/// `0.4999` in that cylinder. **Mesh rubber with quadrilaterals or
/// quadratic elements, not linear triangles** (in Gmsh
/// `Mesh.RecombineAll = 1;` or `Mesh.ElementOrder = 2;`); the measurements
/// and the remedies that would couple elements are in
/// `docs/finite-elements.md`, section 12.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VolumetricIntegration {
    /// Selective in plane strain when `nu > NEARLY_INCOMPRESSIBLE` (0.4),
    /// full otherwise: the right choice without knowing the word "locking".
    #[default]
    Automatic,
    /// Full 2x2 integration of the whole stiffness: the standard Q4.
    Full,
    /// Selective reduced integration of the volumetric part, whatever the
    /// material (in plane stress the volumetric part is `E nu / (1 - nu^2)`,
    /// which does not grow, so there it changes little).
    Selective,
}

/// A validated linear elastic isotropic material with density and thickness.
///
/// ```
/// use contact2d::material::{Isotropic, Material};
/// # fn main() -> Result<(), contact2d::material::MaterialError> {
/// let steel = Material::plane_stress(
///     Isotropic { youngs_modulus: 2.058e11, poissons_ratio: 0.3, density: 7850.0 },
///     0.001,
/// )?;
/// assert!((steel.bar_wave_speed() - 5120.2).abs() < 0.1);
/// assert!((steel.dilatational_wave_speed() - 5367.4).abs() < 0.1);
/// # Ok(()) }
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    youngs_modulus: f64,
    poissons_ratio: f64,
    density: f64,
    thickness: f64,
    condition: PlaneCondition,
    volumetric_integration: VolumetricIntegration,
}

/// An invalid material parameter; each variant carries the rejected value.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum MaterialError {
    /// Young's modulus must be finite and positive.
    #[error("Young's modulus must be finite and positive, got {value}")]
    InvalidYoungsModulus {
        /// The rejected value.
        value: f64,
    },
    /// Poisson's ratio must be finite and in the open interval (-1, 0.5).
    #[error("Poisson's ratio must be finite and in (-1, 0.5), got {value}")]
    InvalidPoissonsRatio {
        /// The rejected value.
        value: f64,
    },
    /// The density must be finite and positive.
    #[error("density must be finite and positive, got {value}")]
    InvalidDensity {
        /// The rejected value.
        value: f64,
    },
    /// The thickness must be finite and positive.
    #[error("thickness must be finite and positive, got {value}")]
    InvalidThickness {
        /// The rejected value.
        value: f64,
    },
    /// Each parameter is valid, but a quantity derived from them (the
    /// constitutive matrix, a wave speed) overflows: the units are likely
    /// wrong (for example a modulus near 1e308, or a density near 1e-308).
    #[error(
        "the material's {quantity} is not finite (E = {youngs_modulus:e}, nu = {poissons_ratio}, \
         density = {density:e}): the parameters are out of range, wrong units?"
    )]
    Overflow {
        /// What overflowed.
        quantity: &'static str,
        /// Young's modulus given.
        youngs_modulus: f64,
        /// Poisson's ratio given.
        poissons_ratio: f64,
        /// The density given.
        density: f64,
    },
}

fn positive(value: f64) -> bool {
    value.is_finite() && value > 0.0
}

impl Material {
    fn new(
        parameters: Isotropic,
        thickness: f64,
        condition: PlaneCondition,
    ) -> Result<Material, MaterialError> {
        let Isotropic {
            youngs_modulus,
            poissons_ratio,
            density,
        } = parameters;
        if !positive(youngs_modulus) {
            return Err(MaterialError::InvalidYoungsModulus {
                value: youngs_modulus,
            });
        }
        if !(poissons_ratio > -1.0 && poissons_ratio < 0.5) {
            return Err(MaterialError::InvalidPoissonsRatio {
                value: poissons_ratio,
            });
        }
        if !positive(density) {
            return Err(MaterialError::InvalidDensity { value: density });
        }
        if !positive(thickness) {
            return Err(MaterialError::InvalidThickness { value: thickness });
        }
        let material = Material {
            youngs_modulus,
            poissons_ratio,
            density,
            thickness,
            condition,
            volumetric_integration: VolumetricIntegration::Automatic,
        };
        // Every derived quantity must be finite too, or the assembly and the
        // time step fail later with a message that does not say why.
        let derived = [
            (
                "constitutive matrix",
                material
                    .constitutive_matrix()
                    .iter()
                    .flatten()
                    .all(|v| v.is_finite()),
            ),
            ("bar wave speed", material.bar_wave_speed().is_finite()),
            (
                "dilatational wave speed",
                material.dilatational_wave_speed().is_finite(),
            ),
            ("shear wave speed", material.shear_wave_speed().is_finite()),
            // The thickness multiplies every area integral; an element's
            // stiffness sums a few products of `D t` with shape-function
            // gradients, so `D t` needs headroom (a factor 64) to stay
            // finite through assembly.
            (
                "stiffness per unit area (constitutive matrix times thickness)",
                material
                    .constitutive_matrix()
                    .iter()
                    .flatten()
                    .all(|v| (64.0 * v * material.thickness).is_finite()),
            ),
            (
                "mass per unit area (density times thickness)",
                (64.0 * material.density * material.thickness).is_finite(),
            ),
        ];
        if let Some((quantity, _)) = derived.iter().find(|(_, ok)| !ok) {
            return Err(MaterialError::Overflow {
                quantity,
                youngs_modulus,
                poissons_ratio,
                density,
            });
        }
        Ok(material)
    }

    /// A plane-stress material: a thin plate of the given out-of-plane
    /// `thickness`.
    ///
    /// # Errors
    /// [`MaterialError`] naming the first invalid parameter: `E > 0`,
    /// `-1 < nu < 0.5`, `density > 0`, `thickness > 0`, all finite.
    pub fn plane_stress(parameters: Isotropic, thickness: f64) -> Result<Material, MaterialError> {
        Material::new(parameters, thickness, PlaneCondition::PlaneStress)
    }

    /// A plane-strain material; `thickness` is the length of the slice
    /// modelled (use 1 for results per unit length). Nearly incompressible
    /// (`nu > 0.4`): the bilinear quadrilateral does not lock by default
    /// ([`VolumetricIntegration`]); linear triangles do (mesh rubber with
    /// quadrilaterals or quadratic elements).
    ///
    /// # Errors
    /// As [`Material::plane_stress`].
    pub fn plane_strain(parameters: Isotropic, thickness: f64) -> Result<Material, MaterialError> {
        Material::new(parameters, thickness, PlaneCondition::PlaneStrain)
    }

    /// The same material with the bilinear quadrilateral's stiffness
    /// integrated as `choice` says (default [`VolumetricIntegration::Automatic`]).
    ///
    /// ```
    /// use contact2d::material::{Isotropic, Material, VolumetricIntegration};
    /// let rubber = Isotropic { youngs_modulus: 5e6, poissons_ratio: 0.499, density: 1100.0 };
    /// let seal = Material::plane_strain(rubber, 1.0).unwrap();
    /// assert!(seal.integrates_volume_selectively());
    /// let standard = seal.with_volumetric_integration(VolumetricIntegration::Full);
    /// assert!(!standard.integrates_volume_selectively());
    /// ```
    pub fn with_volumetric_integration(mut self, choice: VolumetricIntegration) -> Material {
        self.volumetric_integration = choice;
        self
    }

    /// The volumetric-integration setting.
    pub fn volumetric_integration(&self) -> VolumetricIntegration {
        self.volumetric_integration
    }

    /// Whether bilinear quadrilaterals of this material integrate their
    /// volumetric stiffness selectively: the setting, with `Automatic`
    /// resolved (plane strain and `nu > NEARLY_INCOMPRESSIBLE`).
    pub fn integrates_volume_selectively(&self) -> bool {
        match self.volumetric_integration {
            VolumetricIntegration::Full => false,
            VolumetricIntegration::Selective => true,
            VolumetricIntegration::Automatic => {
                self.condition == PlaneCondition::PlaneStrain
                    && self.poissons_ratio > NEARLY_INCOMPRESSIBLE
            }
        }
    }

    /// The bulk parameters `E`, `nu`, `rho` this material was built from.
    pub fn isotropic(&self) -> Isotropic {
        Isotropic {
            youngs_modulus: self.youngs_modulus,
            poissons_ratio: self.poissons_ratio,
            density: self.density,
        }
    }

    /// Young's modulus `E`.
    pub fn youngs_modulus(&self) -> f64 {
        self.youngs_modulus
    }

    /// Poisson's ratio `nu`.
    pub fn poissons_ratio(&self) -> f64 {
        self.poissons_ratio
    }

    /// Density `rho` (mass per unit volume).
    pub fn density(&self) -> f64 {
        self.density
    }

    /// Out-of-plane thickness `t`.
    pub fn thickness(&self) -> f64 {
        self.thickness
    }

    /// Plane stress or plane strain.
    pub fn condition(&self) -> PlaneCondition {
        self.condition
    }

    /// Shear modulus `G = E / (2 (1 + nu))`.
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poissons_ratio))
    }

    /// The constitutive matrix `D` (see the module documentation) in Voigt
    /// order `(xx, yy, xy)` with engineering shear strain: `sigma = D eps`.
    pub fn constitutive_matrix(&self) -> [[f64; 3]; 3] {
        let (e, nu) = (self.youngs_modulus, self.poissons_ratio);
        let g = self.shear_modulus();
        let (diag, off) = match self.condition {
            PlaneCondition::PlaneStress => {
                let c = e / (1.0 - nu * nu);
                (c, c * nu)
            }
            PlaneCondition::PlaneStrain => {
                let c = e / ((1.0 + nu) * (1.0 - 2.0 * nu));
                (c * (1.0 - nu), c * nu)
            }
        };
        [[diag, off, 0.0], [off, diag, 0.0], [0.0, 0.0, g]]
    }

    /// The bar (one-dimensional) wave speed `c0 = sqrt(E / rho)`.
    pub fn bar_wave_speed(&self) -> f64 {
        (self.youngs_modulus / self.density).sqrt()
    }

    /// The speed of longitudinal (dilatational) waves in the plane,
    /// `sqrt(D_11 / rho)`: `sqrt(E / ((1 - nu^2) rho))` in plane stress (the
    /// plate speed) and the P-wave speed
    /// `sqrt(E (1 - nu) / ((1 + nu) (1 - 2 nu) rho))` in plane strain.
    pub fn dilatational_wave_speed(&self) -> f64 {
        (self.constitutive_matrix()[0][0] / self.density).sqrt()
    }

    /// The shear wave speed `sqrt(G / rho)`.
    pub fn shear_wave_speed(&self) -> f64 {
        (self.shear_modulus() / self.density).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iso(youngs_modulus: f64, poissons_ratio: f64, density: f64) -> Isotropic {
        Isotropic {
            youngs_modulus,
            poissons_ratio,
            density,
        }
    }

    #[test]
    fn plane_stress_matrix() {
        let m = Material::plane_stress(iso(1.0, 0.25, 1.0), 1.0).unwrap();
        let d = m.constitutive_matrix();
        let c = 1.0 / (1.0 - 0.0625);
        assert!((d[0][0] - c).abs() < 1e-15 && (d[0][1] - 0.25 * c).abs() < 1e-15);
        assert!((d[2][2] - 0.4).abs() < 1e-15);
        assert_eq!(m.condition(), PlaneCondition::PlaneStress);
    }

    #[test]
    fn plane_strain_matrix_and_wave_speeds() {
        let m = Material::plane_strain(iso(2.0, 0.3, 4.0), 1.0).unwrap();
        let d = m.constitutive_matrix();
        let lambda = 2.0 * 0.3 / (1.3 * 0.4);
        let mu = 2.0 / 2.6;
        assert!((d[0][0] - (lambda + 2.0 * mu)).abs() < 1e-14);
        assert!((d[0][1] - lambda).abs() < 1e-14);
        assert!((d[2][2] - mu).abs() < 1e-15);
        assert!((m.dilatational_wave_speed() - ((lambda + 2.0 * mu) / 4.0).sqrt()).abs() < 1e-14);
        assert!((m.shear_wave_speed() - (mu / 4.0).sqrt()).abs() < 1e-15);
        assert!((m.bar_wave_speed() - 0.5f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn parameters_are_kept_by_name() {
        let p = iso(2.0, 0.3, 4.0);
        let m = Material::plane_strain(p, 0.5).unwrap();
        assert_eq!(m.isotropic(), p);
        assert_eq!(
            (
                m.youngs_modulus(),
                m.poissons_ratio(),
                m.density(),
                m.thickness()
            ),
            (2.0, 0.3, 4.0, 0.5)
        );
    }

    #[test]
    fn invalid_parameters_are_named() {
        use MaterialError::*;
        let ps = |e, nu, rho, t| Material::plane_stress(iso(e, nu, rho), t);
        assert_eq!(
            ps(0.0, 0.3, 1.0, 1.0),
            Err(InvalidYoungsModulus { value: 0.0 })
        );
        assert!(matches!(
            ps(f64::NAN, 0.3, 1.0, 1.0),
            Err(InvalidYoungsModulus { .. })
        ));
        assert!(matches!(
            ps(f64::INFINITY, 0.3, 1.0, 1.0),
            Err(InvalidYoungsModulus { .. })
        ));
        assert_eq!(
            ps(1.0, 0.5, 1.0, 1.0),
            Err(InvalidPoissonsRatio { value: 0.5 })
        );
        assert_eq!(
            ps(1.0, -1.0, 1.0, 1.0),
            Err(InvalidPoissonsRatio { value: -1.0 })
        );
        assert!(matches!(
            ps(1.0, f64::NAN, 1.0, 1.0),
            Err(InvalidPoissonsRatio { .. })
        ));
        assert_eq!(ps(1.0, 0.3, -1.0, 1.0), Err(InvalidDensity { value: -1.0 }));
        assert_eq!(ps(1.0, 0.3, 1.0, 0.0), Err(InvalidThickness { value: 0.0 }));
        assert!(matches!(
            Material::plane_strain(iso(1.0, 0.3, 1.0), f64::NAN),
            Err(InvalidThickness { .. })
        ));
    }
}
