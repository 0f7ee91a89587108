//! An elastic body of a problem: its mesh, material, initial conditions,
//! loads and prescribed displacements or motions.

use crate::material::Material;
use crate::mesh::Mesh;

use super::loads::{Load, Motion};
use super::ProblemError;
use crate::integrator::IntegratorError;
use crate::Error;

#[derive(Clone, Debug, PartialEq)]
enum NodalField {
    Uniform([f64; 2]),
    PerNode(Vec<f64>),
}

impl NodalField {
    fn to_vec(&self, nodes: usize) -> Vec<f64> {
        match self {
            NodalField::Uniform(v) => v.repeat(nodes),
            NodalField::PerNode(values) => values.clone(),
        }
    }

    fn write_into(&self, out: &mut [f64]) {
        match self {
            NodalField::Uniform(v) => {
                for pair in out.chunks_exact_mut(2) {
                    pair.copy_from_slice(v);
                }
            }
            NodalField::PerNode(values) => out.copy_from_slice(values),
        }
    }

    fn validate(&self, body: usize, nodes: usize, field: &'static str) -> Result<(), ProblemError> {
        let values: &[f64] = match self {
            NodalField::Uniform(v) => v,
            NodalField::PerNode(values) => {
                if values.len() != 2 * nodes {
                    return Err(ProblemError::FieldLength {
                        body,
                        field,
                        found: values.len(),
                        expected: 2 * nodes,
                    });
                }
                values
            }
        };
        if values.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(ProblemError::NonFinite { body, field })
        }
    }
}

/// An elastic body: a mesh with a material, initial displacement and
/// velocity, prescribed (fixed or imposed) displacements and motions
/// ([`Motion`]), gravity and loads ([`Load`]).
///
/// ```
/// use contact2d::prelude::*;
/// # fn main() -> Result<(), contact2d::Error> {
/// let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.02], 60, 6)?;
/// let steel = Isotropic { youngs_modulus: 2.058e11, poissons_ratio: 0.3, density: 7850.0 };
/// let rod = Body::new(mesh, Material::plane_stress(steel, 0.001)?) // 1 mm thick
///     .with_initial_velocity([1.0, 0.0]);
/// # let _ = rod; Ok(()) }
/// ```
#[derive(Clone, Debug)]
pub struct Body {
    mesh: Mesh,
    material: Material,
    initial_displacement: NodalField,
    initial_velocity: NodalField,
    prescribed: Vec<(usize, usize, f64)>,
    gravity: Option<[f64; 2]>,
    loads: Vec<Load>,
    motions: Vec<Motion>,
    rayleigh_damping: Option<[f64; 2]>,
}

impl Body {
    /// A body at rest, undeformed, with no prescribed displacement.
    pub fn new(mesh: Mesh, material: Material) -> Body {
        Body {
            mesh,
            material,
            initial_displacement: NodalField::Uniform([0.0, 0.0]),
            initial_velocity: NodalField::Uniform([0.0, 0.0]),
            prescribed: Vec::new(),
            gravity: None,
            loads: Vec::new(),
            motions: Vec::new(),
            rayleigh_damping: None,
        }
    }

    /// Rayleigh damping `C = a M + b K` on this body (`a` in 1/time, `b` in
    /// time): the equation of motion becomes `M U'' + C U' + K U = F + D^T P`
    /// (`docs/theory.md`, section 3). A mode of frequency `omega` is damped
    /// at the ratio `zeta = a / (2 omega) + b omega / 2`; for the ratio
    /// `zeta` at `omega1` and `omega2` take `a = 2 zeta omega1 omega2 /
    /// (omega1 + omega2)`, `b = 2 zeta / (omega1 + omega2)`. The work of the
    /// damping forces enters the energy balance
    /// ([`Energies::damping_work`](super::Energies::damping_work)).
    /// `a = b = 0` is the undamped body, bit for bit. Checked by
    /// [`build`](super::DynamicContactProblemBuilder::build): `a` and `b`
    /// finite and non-negative ([`IntegratorError::InvalidRayleighDamping`]).
    ///
    /// ```
    /// use contact2d::prelude::*;
    /// # fn main() -> Result<(), contact2d::Error> {
    /// let mesh = Mesh::rectangle([0.0, 0.0], [1.0, 0.05], 20, 1)?;
    /// let steel = Isotropic { youngs_modulus: 2.0e11, poissons_ratio: 0.0, density: 7800.0 };
    /// let material = Material::plane_stress(steel, 0.01)?;
    /// // 2 % of critical damping at the first two axial modes of the free bar
    /// let c = (2.0e11_f64 / 7800.0).sqrt();
    /// let (w1, w2) = (std::f64::consts::PI * c, 2.0 * std::f64::consts::PI * c);
    /// let (a, b) = (2.0 * 0.02 * w1 * w2 / (w1 + w2), 2.0 * 0.02 / (w1 + w2));
    /// let bar = Body::new(mesh.clone(), material).with_rayleigh_damping(a, b);
    /// let mut simulation = DynamicContactProblem::builder()
    ///     .body(bar)
    ///     .with_time_step(1e-6)
    ///     .build()?;
    /// simulation.step()?;
    /// assert_eq!(simulation.energies().damping_work, 0.0); // at rest
    ///
    /// let bad = Body::new(mesh, material).with_rayleigh_damping(-1.0, 0.0);
    /// let error = DynamicContactProblem::builder().body(bad).with_time_step(1e-6).build();
    /// assert!(error.unwrap_err().to_string().contains("body 0"));
    /// # Ok(()) }
    /// ```
    pub fn with_rayleigh_damping(mut self, a: f64, b: f64) -> Body {
        self.rayleigh_damping = Some([a, b]);
        self
    }

    /// The Rayleigh damping `[a, b]` set with
    /// [`with_rayleigh_damping`](Self::with_rayleigh_damping), if any.
    pub fn rayleigh_damping(&self) -> Option<[f64; 2]> {
        self.rayleigh_damping
    }

    /// Gravity on this body: the acceleration `[gx, gy]` (e.g.
    /// `[0.0, -9.81]`), a body force `rho g` over the body, constant in
    /// time. It replaces, for this body, the builder's
    /// [`gravity`](super::DynamicContactProblemBuilder::gravity). Its
    /// nodal forces are computed once, at build.
    pub fn with_gravity(mut self, acceleration: [f64; 2]) -> Body {
        self.gravity = Some(acceleration);
        self
    }

    /// Add a load (a pressure, a traction, a body force or nodal forces,
    /// each with a time function; see [`Load`]). Loads add up, with each
    /// other, with gravity and with the builder's
    /// [`load`](super::DynamicContactProblemBuilder::load) closures.
    ///
    /// ```
    /// use contact2d::prelude::*;
    /// # fn main() -> Result<(), contact2d::Error> {
    /// let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.01], 20, 2)?;
    /// let material = Material::plane_stress(
    ///     Isotropic { youngs_modulus: 7e10, poissons_ratio: 0.33, density: 2700.0 }, 0.01)?;
    /// let body = Body::new(mesh, material)
    ///     .with_fixed_nodes([0, 21, 42])
    ///     .with_load(Load::traction(Edge::Right, [0.0, -1e4]).smooth_step(0.0, 1e-3));
    /// # let _ = body; Ok(()) }
    /// ```
    pub fn with_load(mut self, load: Load) -> Body {
        self.loads.push(load);
        self
    }

    /// Prescribe the displacement or velocity of some nodes as a function
    /// of time (see [`Motion`]): a moving support, an indenter driven at a
    /// given speed. A degree of freedom can have one prescription only
    /// (this or [`with_prescribed_displacement`](Self::with_prescribed_displacement)).
    pub fn with_prescribed_motion(mut self, motion: Motion) -> Body {
        self.motions.push(motion);
        self
    }

    /// A uniform initial velocity (a rigid translation).
    pub fn with_initial_velocity(mut self, velocity: [f64; 2]) -> Body {
        self.initial_velocity = NodalField::Uniform(velocity);
        self
    }

    /// An initial velocity per node: `[vx0, vy0, vx1, vy1, ...]`.
    pub fn with_initial_velocity_field(mut self, velocity: Vec<f64>) -> Body {
        self.initial_velocity = NodalField::PerNode(velocity);
        self
    }

    /// An initial displacement per node: `[ux0, uy0, ux1, uy1, ...]`.
    pub fn with_initial_displacement_field(mut self, displacement: Vec<f64>) -> Body {
        self.initial_displacement = NodalField::PerNode(displacement);
        self
    }

    /// Prescribe component `component` (0 = x, 1 = y) of the displacement
    /// of `node` to `value`, constant in time (zero to fix it). The node's
    /// velocity in that direction is zero.
    pub fn with_prescribed_displacement(
        mut self,
        node: usize,
        component: usize,
        value: f64,
    ) -> Body {
        self.prescribed.push((node, component, value));
        self
    }

    /// Fix both components of the given nodes (a clamped support).
    pub fn with_fixed_nodes(mut self, nodes: impl IntoIterator<Item = usize>) -> Body {
        for node in nodes {
            self.prescribed.push((node, 0, 0.0));
            self.prescribed.push((node, 1, 0.0));
        }
        self
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Replace the mesh by one with the same numbering (the adjustment of
    /// initially penetrating nodes moves reference coordinates).
    pub(super) fn set_mesh(&mut self, mesh: Mesh) {
        debug_assert_eq!(mesh.node_count(), self.mesh.node_count());
        self.mesh = mesh;
    }

    /// The material.
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// Prescribed displacements: (node, component, value).
    pub fn prescribed(&self) -> &[(usize, usize, f64)] {
        &self.prescribed
    }

    /// The body's own gravity, if set with [`with_gravity`](Self::with_gravity).
    pub fn gravity(&self) -> Option<[f64; 2]> {
        self.gravity
    }

    /// The loads added with [`with_load`](Self::with_load).
    pub fn loads(&self) -> &[Load] {
        &self.loads
    }

    /// The motions added with [`with_prescribed_motion`](Self::with_prescribed_motion).
    pub fn motions(&self) -> &[Motion] {
        &self.motions
    }

    /// The initial velocity of every node, `[vx0, vy0, vx1, vy1, ...]`
    /// (zero unless set by [`with_initial_velocity`](Self::with_initial_velocity)
    /// or [`with_initial_velocity_field`](Self::with_initial_velocity_field);
    /// a field of the wrong length is returned as given, and refused by
    /// the build).
    pub fn initial_velocity(&self) -> Vec<f64> {
        self.initial_velocity.to_vec(self.mesh.node_count())
    }

    /// The initial displacement of every node, `[ux0, uy0, ...]` (zero
    /// unless set by [`with_initial_displacement_field`](Self::with_initial_displacement_field)).
    pub fn initial_displacement(&self) -> Vec<f64> {
        self.initial_displacement.to_vec(self.mesh.node_count())
    }

    /// The nodes whose both components are prescribed to zero (by
    /// [`with_fixed_nodes`](Self::with_fixed_nodes), or by two
    /// [`with_prescribed_displacement`](Self::with_prescribed_displacement)
    /// calls), in increasing order.
    pub fn fixed_nodes(&self) -> Vec<usize> {
        let mut fixed: Vec<usize> = self
            .prescribed
            .iter()
            .filter(|&&(node, component, value)| {
                component == 0 && value == 0.0 && self.prescribed.contains(&(node, 1, 0.0))
            })
            .map(|&(node, _, _)| node)
            .collect();
        fixed.sort_unstable();
        fixed.dedup();
        fixed
    }

    pub(crate) fn validate(&self, index: usize) -> Result<(), Error> {
        // A mesh always has elements: `Mesh::new` refuses an empty one.
        let nodes = self.mesh.node_count();
        self.initial_displacement
            .validate(index, nodes, "initial displacement")?;
        self.initial_velocity
            .validate(index, nodes, "initial velocity")?;
        for &(node, component, value) in &self.prescribed {
            if node >= nodes || component > 1 {
                return Err(ProblemError::InvalidPrescription {
                    body: index,
                    node,
                    component,
                }
                .into());
            }
            if !value.is_finite() {
                return Err(ProblemError::NonFinite {
                    body: index,
                    field: "prescribed displacement",
                }
                .into());
            }
        }
        if let Some([a, b]) = self.rayleigh_damping {
            crate::integrator::check_rayleigh_coefficients(a, b).map_err(|hint| {
                IntegratorError::InvalidRayleighDamping {
                    body: index,
                    a,
                    b,
                    hint,
                }
            })?;
            if a != 0.0 || b != 0.0 {
                if let Some(motion) = (0..self.motions.len()).next() {
                    return Err(Error::from(ProblemError::InvalidMotion {
                        body: index,
                        motion,
                        message: "a body with Rayleigh damping cannot have a prescribed \
                                  motion yet (the damping forces of the driven degrees of \
                                  freedom are not in the scheme); fix the nodes, or drop the \
                                  damping"
                            .into(),
                    }));
                }
            }
        }
        if let Some(acceleration) = self.gravity {
            if !acceleration.iter().all(|v| v.is_finite()) {
                return Err(ProblemError::InvalidGravity {
                    body: Some(index),
                    acceleration,
                }
                .into());
            }
        }
        Ok(())
    }

    pub(crate) fn initial_displacement_into(&self, out: &mut [f64]) {
        self.initial_displacement.write_into(out);
    }

    pub(crate) fn initial_velocity_into(&self, out: &mut [f64]) {
        self.initial_velocity.write_into(out);
    }
}
