//! `contact2d.Body`, `Load`, `Motion`: a mesh with its material, initial
//! state, supports, loads and prescribed motions.

use contact2d::problem::{Body, Load, Motion, Region};
use pyo3::prelude::*;

use crate::arrays::{self, NodalValues};
use crate::errors::input_error;
use crate::material::PyMaterial;
use crate::mesh::PyMesh;

/// A region of a body: a name (edge set, node set, or "bottom", "right",
/// "top", "left" of a structured mesh) or node numbers.
fn region(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Region> {
    if let Ok(name) = value.extract::<String>() {
        return Ok(Region::Named(name));
    }
    Ok(Region::Nodes(arrays::indices(value, None, what)?))
}

/// The time window (t0, t1) of a ramp or smooth step.
fn window(value: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; 2]> {
    arrays::pair(value, what)
}

/// The time variation of a load or motion: constant, or ramped / smoothly
/// stepped from 0 at t0 to 1 at t1.
fn timed<T>(
    item: T,
    ramp: Option<&Bound<'_, PyAny>>,
    smooth_step: Option<&Bound<'_, PyAny>>,
    ramped: impl Fn(T, f64, f64) -> T,
    smoothed: impl Fn(T, f64, f64) -> T,
) -> PyResult<T> {
    match (ramp, smooth_step) {
        (Some(_), Some(_)) => Err(input_error(
            "give either ramp=(t0, t1) or smooth_step=(t0, t1), not both",
        )),
        (Some(w), None) => {
            let [t0, t1] = window(w, "ramp")?;
            Ok(ramped(item, t0, t1))
        }
        (None, Some(w)) => {
            let [t0, t1] = window(w, "smooth_step")?;
            Ok(smoothed(item, t0, t1))
        }
        (None, None) => Ok(item),
    }
}

/// A load on a body, given to ``Body(..., loads=[...])``. Constant in
/// time unless ``ramp=(t0, t1)`` (linear from 0 at t0 to full at t1) or
/// ``smooth_step=(t0, t1)`` (a smooth step) is given. Checked when the
/// problem is built (the error names the body and the load).
#[pyclass(name = "Load", module = "contact2d", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyLoad {
    pub inner: Load,
}

fn load(
    inner: Load,
    ramp: Option<&Bound<'_, PyAny>>,
    smooth_step: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyLoad> {
    let inner = timed(inner, ramp, smooth_step, Load::ramped, Load::smooth_step)?;
    Ok(PyLoad { inner })
}

#[pymethods]
impl PyLoad {
    /// Load.pressure(region, value, ramp=None, smooth_step=None)
    ///
    /// A pressure (force per area, compressive positive) on the boundary
    /// segments of ``region`` (a name or node numbers).
    #[staticmethod]
    #[pyo3(signature = (region, value, ramp = None, smooth_step = None))]
    fn pressure(
        region: &Bound<'_, PyAny>,
        value: f64,
        ramp: Option<&Bound<'_, PyAny>>,
        smooth_step: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let value = arrays::number(value, "Load.pressure: value")?;
        load(
            Load::pressure(self::region(region, "Load.pressure: region")?, value),
            ramp,
            smooth_step,
        )
    }

    /// Load.traction(region, traction, ramp=None, smooth_step=None)
    ///
    /// A traction (tx, ty), force per area, on the boundary segments of ``region``.
    #[staticmethod]
    #[pyo3(signature = (region, traction, ramp = None, smooth_step = None))]
    fn traction(
        region: &Bound<'_, PyAny>,
        traction: &Bound<'_, PyAny>,
        ramp: Option<&Bound<'_, PyAny>>,
        smooth_step: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let traction = arrays::pair(traction, "Load.traction: traction")?;
        load(
            Load::traction(self::region(region, "Load.traction: region")?, traction),
            ramp,
            smooth_step,
        )
    }

    /// Load.nodal_force(region, force, ramp=None, smooth_step=None)
    ///
    /// The force (fx, fy) at every node of ``region``.
    #[staticmethod]
    #[pyo3(signature = (region, force, ramp = None, smooth_step = None))]
    fn nodal_force(
        region: &Bound<'_, PyAny>,
        force: &Bound<'_, PyAny>,
        ramp: Option<&Bound<'_, PyAny>>,
        smooth_step: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let force = arrays::pair(force, "Load.nodal_force: force")?;
        load(
            Load::nodal_force(self::region(region, "Load.nodal_force: region")?, force),
            ramp,
            smooth_step,
        )
    }

    /// Load.body_force(force, ramp=None, smooth_step=None)
    ///
    /// A body force (fx, fy) per volume over the whole body.
    #[staticmethod]
    #[pyo3(signature = (force, ramp = None, smooth_step = None))]
    fn body_force(
        force: &Bound<'_, PyAny>,
        ramp: Option<&Bound<'_, PyAny>>,
        smooth_step: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let force = arrays::pair(force, "Load.body_force: force")?;
        load(Load::body_force(force), ramp, smooth_step)
    }

    /// Load.acceleration(acceleration, ramp=None, smooth_step=None)
    ///
    /// A uniform acceleration field (ax, ay) (the body force rho a), like
    /// gravity but with a time variation.
    #[staticmethod]
    #[pyo3(signature = (acceleration, ramp = None, smooth_step = None))]
    fn acceleration(
        acceleration: &Bound<'_, PyAny>,
        ramp: Option<&Bound<'_, PyAny>>,
        smooth_step: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let acceleration = arrays::pair(acceleration, "Load.acceleration: acceleration")?;
        load(Load::acceleration(acceleration), ramp, smooth_step)
    }

    fn __repr__(&self) -> String {
        format!("{:?}", self.inner)
    }
}

/// A prescribed motion of nodes of a body, given to ``Body(...,
/// motions=[...])``: the displacement or velocity ``amplitude`` times the
/// time function (constant, ``ramp=(t0, t1)`` or ``smooth_step=(t0,
/// t1)``), on the components in ``components`` ("xy", "x" or "y").
#[pyclass(name = "Motion", module = "contact2d", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyMotion {
    pub inner: Motion,
}

fn motion(
    inner: Motion,
    components: &str,
    ramp: Option<&Bound<'_, PyAny>>,
    smooth_step: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyMotion> {
    let inner = match components {
        "xy" => inner,
        "x" => inner.only_x(),
        "y" => inner.only_y(),
        other => {
            return Err(input_error(format!(
                "Motion: components {other:?}: expected \"xy\", \"x\" or \"y\""
            )))
        }
    };
    let inner = timed(
        inner,
        ramp,
        smooth_step,
        Motion::ramped,
        Motion::smooth_step,
    )?;
    Ok(PyMotion { inner })
}

#[pymethods]
impl PyMotion {
    /// Motion.displacement(region, amplitude, components="xy", ramp=None, smooth_step=None)
    ///
    /// Prescribe the displacement of the nodes of ``region``.
    #[staticmethod]
    #[pyo3(signature = (region, amplitude, components = "xy", ramp = None, smooth_step = None))]
    fn displacement(
        region: &Bound<'_, PyAny>,
        amplitude: &Bound<'_, PyAny>,
        components: &str,
        ramp: Option<&Bound<'_, PyAny>>,
        smooth_step: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let amplitude = arrays::pair(amplitude, "Motion.displacement: amplitude")?;
        let region = self::region(region, "Motion.displacement: region")?;
        motion(
            Motion::displacement(region, amplitude),
            components,
            ramp,
            smooth_step,
        )
    }

    /// Motion.velocity(region, amplitude, components="xy", ramp=None, smooth_step=None)
    ///
    /// Prescribe the velocity of the nodes of ``region``.
    #[staticmethod]
    #[pyo3(signature = (region, amplitude, components = "xy", ramp = None, smooth_step = None))]
    fn velocity(
        region: &Bound<'_, PyAny>,
        amplitude: &Bound<'_, PyAny>,
        components: &str,
        ramp: Option<&Bound<'_, PyAny>>,
        smooth_step: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let amplitude = arrays::pair(amplitude, "Motion.velocity: amplitude")?;
        let region = self::region(region, "Motion.velocity: region")?;
        motion(
            Motion::velocity(region, amplitude),
            components,
            ramp,
            smooth_step,
        )
    }

    fn __repr__(&self) -> String {
        format!("{:?}", self.inner)
    }
}

/// A deformable body: a mesh, its material, and what acts on it.
///
/// Body(mesh, material, gravity=None, initial_velocity=None,
///      initial_displacement=None, loads=(), motions=(), fixed_nodes=(),
///      prescribed=(), rayleigh_damping=None)
///
/// ``gravity`` is an acceleration (gx, gy) for this body (else the
/// problem's); ``initial_velocity`` and ``initial_displacement`` are two
/// numbers (the same at every node) or an (n, 2) array; ``fixed_nodes``
/// are clamped nodes; ``prescribed`` a list of (node, component,
/// value) constant displacements (component 0 = x, 1 = y);
/// ``rayleigh_damping`` is (a, b) for C = a M + b K.
#[pyclass(name = "Body", module = "contact2d", frozen)]
#[derive(Clone)]
pub struct PyBody {
    pub inner: Body,
}

#[pymethods]
impl PyBody {
    #[new]
    #[pyo3(signature = (
        mesh, material, gravity = None, initial_velocity = None, initial_displacement = None,
        loads = Vec::new(), motions = Vec::new(), fixed_nodes = None, prescribed = Vec::new(),
        rayleigh_damping = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        mesh: &PyMesh,
        material: &PyMaterial,
        gravity: Option<&Bound<'_, PyAny>>,
        initial_velocity: Option<&Bound<'_, PyAny>>,
        initial_displacement: Option<&Bound<'_, PyAny>>,
        loads: Vec<PyLoad>,
        motions: Vec<PyMotion>,
        fixed_nodes: Option<&Bound<'_, PyAny>>,
        prescribed: Vec<(i64, i64, f64)>,
        rayleigh_damping: Option<(f64, f64)>,
    ) -> PyResult<Self> {
        let nodes = mesh.inner.node_count();
        let mut body = Body::new(mesh.inner.clone(), material.inner);
        if let Some(g) = gravity {
            body = body.with_gravity(arrays::pair(g, "Body: gravity")?);
        }
        if let Some(v) = initial_velocity {
            body = match arrays::nodal_values(v, nodes, "Body: initial_velocity")? {
                NodalValues::Uniform(v) => body.with_initial_velocity(v),
                NodalValues::Field(v) => body.with_initial_velocity_field(v),
            };
        }
        if let Some(u) = initial_displacement {
            body = match arrays::nodal_values(u, nodes, "Body: initial_displacement")? {
                NodalValues::Uniform(u) => {
                    body.with_initial_displacement_field((0..nodes).flat_map(|_| u).collect())
                }
                NodalValues::Field(u) => body.with_initial_displacement_field(u),
            };
        }
        for load in loads {
            body = body.with_load(load.inner);
        }
        for motion in motions {
            body = body.with_prescribed_motion(motion.inner);
        }
        if let Some(fixed) = fixed_nodes {
            body = body.with_fixed_nodes(arrays::indices(fixed, Some(nodes), "Body: fixed_nodes")?);
        }
        for (node, component, value) in prescribed {
            let node = arrays::natural(node, "Body: prescribed node")?;
            if node >= nodes {
                return Err(input_error(format!(
                    "Body: prescribed node {node} does not exist (the mesh has {nodes} nodes)"
                )));
            }
            if component != 0 && component != 1 {
                return Err(input_error(format!(
                    "Body: prescribed component {component} of node {node}: expected 0 (x) or 1 (y)"
                )));
            }
            let value = arrays::number(value, "Body: prescribed value")?;
            body = body.with_prescribed_displacement(node, component as usize, value);
        }
        if let Some((a, b)) = rayleigh_damping {
            body = body.with_rayleigh_damping(a, b);
        }
        Ok(PyBody { inner: body })
    }

    /// The body's mesh.
    #[getter]
    fn mesh(&self) -> PyMesh {
        PyMesh {
            inner: self.inner.mesh().clone(),
        }
    }

    /// The body's material.
    #[getter]
    fn material(&self) -> PyMaterial {
        PyMaterial {
            inner: *self.inner.material(),
        }
    }

    /// The body's own gravity (gx, gy), or None.
    #[getter]
    fn gravity(&self) -> Option<(f64, f64)> {
        self.inner.gravity().map(|[x, y]| (x, y))
    }

    /// The body's Rayleigh damping (a, b), or None.
    #[getter]
    fn rayleigh_damping(&self) -> Option<(f64, f64)> {
        self.inner.rayleigh_damping().map(|[a, b]| (a, b))
    }

    fn __repr__(&self) -> String {
        format!(
            "Body({} nodes, {} elements, {} loads, {} motions)",
            self.inner.mesh().node_count(),
            self.inner.mesh().element_count(),
            self.inner.loads().len(),
            self.inner.motions().len()
        )
    }
}
