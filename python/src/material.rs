//! `contact2d.Material`: linear elastic isotropic, plane stress or strain.

use contact2d::material::{Isotropic, Material, PlaneCondition};
use pyo3::prelude::*;

use crate::errors::{input_error, OrRaise};

/// A linear elastic isotropic material in plane stress or plane strain,
/// with the thickness of the body. Build it with
/// ``Material.plane_stress(...)`` or ``Material.plane_strain(...)``;
/// units are the caller's (the library assumes none).
#[pyclass(name = "Material", module = "contact2d", frozen)]
#[derive(Clone)]
pub struct PyMaterial {
    pub inner: Material,
}

fn made(
    condition: &str,
    youngs_modulus: f64,
    poissons_ratio: f64,
    density: f64,
    thickness: f64,
) -> PyResult<PyMaterial> {
    let parameters = Isotropic {
        youngs_modulus,
        poissons_ratio,
        density,
    };
    let inner = match condition {
        "plane_stress" => Material::plane_stress(parameters, thickness),
        "plane_strain" => Material::plane_strain(parameters, thickness),
        other => {
            return Err(input_error(format!(
                "unknown plane condition {other:?}: expected \"plane_stress\" or \"plane_strain\""
            )))
        }
    }
    .or_raise()?;
    Ok(PyMaterial { inner })
}

#[pymethods]
impl PyMaterial {
    /// Material.plane_stress(*, youngs_modulus, poissons_ratio, density, thickness)
    ///
    /// Plane stress (thin plates). Raises ``contact2d.MaterialError``
    /// for a modulus, density or thickness that is not positive and
    /// finite, or a Poisson's ratio outside (-1, 0.5).
    #[staticmethod]
    #[pyo3(signature = (*, youngs_modulus, poissons_ratio, density, thickness))]
    fn plane_stress(
        youngs_modulus: f64,
        poissons_ratio: f64,
        density: f64,
        thickness: f64,
    ) -> PyResult<Self> {
        made(
            "plane_stress",
            youngs_modulus,
            poissons_ratio,
            density,
            thickness,
        )
    }

    /// Material.plane_strain(*, youngs_modulus, poissons_ratio, density, thickness)
    ///
    /// Plane strain (long bodies); ``thickness`` is the length the
    /// forces and masses are per.
    #[staticmethod]
    #[pyo3(signature = (*, youngs_modulus, poissons_ratio, density, thickness))]
    fn plane_strain(
        youngs_modulus: f64,
        poissons_ratio: f64,
        density: f64,
        thickness: f64,
    ) -> PyResult<Self> {
        made(
            "plane_strain",
            youngs_modulus,
            poissons_ratio,
            density,
            thickness,
        )
    }

    /// Young's modulus.
    #[getter]
    fn youngs_modulus(&self) -> f64 {
        self.inner.youngs_modulus()
    }

    /// Poisson's ratio.
    #[getter]
    fn poissons_ratio(&self) -> f64 {
        self.inner.poissons_ratio()
    }

    /// Mass density.
    #[getter]
    fn density(&self) -> f64 {
        self.inner.density()
    }

    /// Thickness.
    #[getter]
    fn thickness(&self) -> f64 {
        self.inner.thickness()
    }

    /// "plane_stress" or "plane_strain".
    #[getter]
    fn condition(&self) -> &'static str {
        match self.inner.condition() {
            PlaneCondition::PlaneStrain => "plane_strain",
            _ => "plane_stress",
        }
    }

    /// The bar wave speed sqrt(E / rho).
    #[getter]
    fn bar_wave_speed(&self) -> f64 {
        self.inner.bar_wave_speed()
    }

    /// The dilatational (P) wave speed.
    #[getter]
    fn dilatational_wave_speed(&self) -> f64 {
        self.inner.dilatational_wave_speed()
    }

    /// The shear (S) wave speed.
    #[getter]
    fn shear_wave_speed(&self) -> f64 {
        self.inner.shear_wave_speed()
    }

    /// Pickle support: a material is rebuilt from its five numbers.
    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (String, f64, f64, f64, f64))> {
        let this = slf.get();
        let rebuild = slf.get_type().getattr("_rebuild")?;
        Ok((
            rebuild,
            (
                this.condition().to_owned(),
                this.youngs_modulus(),
                this.poissons_ratio(),
                this.density(),
                this.thickness(),
            ),
        ))
    }

    /// Rebuild a pickled material.
    #[staticmethod]
    fn _rebuild(
        condition: &str,
        youngs_modulus: f64,
        poissons_ratio: f64,
        density: f64,
        thickness: f64,
    ) -> PyResult<Self> {
        made(
            condition,
            youngs_modulus,
            poissons_ratio,
            density,
            thickness,
        )
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        format!(
            "Material.{}(youngs_modulus={:?}, poissons_ratio={:?}, density={:?}, thickness={:?})",
            self.condition(),
            self.youngs_modulus(),
            self.poissons_ratio(),
            self.density(),
            self.thickness()
        )
    }
}
