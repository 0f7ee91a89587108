//! `contact2d.Problem`: the description of a problem, built into a
//! `Simulation` by `build()` (as many times as wanted: each build starts
//! from the description anew).

use contact2d::contact::{Obstacle, Surface, SurfaceMethod};
use contact2d::integrator::KimKwak;
use contact2d::problem::{Body, DynamicContactProblem, DynamicContactProblemBuilder};
use pyo3::prelude::*;

use crate::arrays;
use crate::body::PyBody;
use crate::contact::{PyObstacle, PySurface};
use crate::errors::{input_error, OrRaise};
use crate::settings::{PyKimKwak, PyLemke, PyPgs, SolverSettings};
use crate::simulation::PySimulation;

/// One contact request, in the order given (pairs are numbered in it).
#[derive(Clone, Debug)]
pub enum Request {
    Obstacle {
        obstacle: Obstacle,
        body: usize,
        nodes: Vec<usize>,
        friction: f64,
    },
    Nodes {
        first: usize,
        second: usize,
        pairs: Vec<(usize, usize)>,
        normal: [f64; 2],
        friction: f64,
    },
    Coincident {
        first: usize,
        second: usize,
        normal: [f64; 2],
        friction: f64,
    },
    Surface {
        slave: Surface,
        master: Surface,
        friction: f64,
        method: SurfaceMethod,
    },
}

/// A dynamic contact problem: bodies, contact, the integrator, the time
/// step and the LCP solver, as the Rust ``DynamicContactProblemBuilder``.
///
/// Problem(time_step=None, integrator=None, gravity=None, solver=None)
///
/// Without ``time_step``, ``build`` makes a problem for static solves
/// only (``solve_static``; no dynamics matrix is factored, so the set-up
/// is about the assembly alone; ``step`` and ``run_until`` raise
/// ``SimulationError``, and ``build(start_from_equilibrium=True)`` raises
/// ``ProblemError``, since it starts dynamics); ``integrator`` is a
/// ``KimKwak`` (default ``KimKwak.trapezoidal()``); ``gravity`` (gx, gy)
/// acts on every body without its own; ``solver`` a ``Lemke`` (default)
/// or ``Pgs``. The description is only checked by ``build()``, which
/// raises the library's error (naming the body, node or pair) and can be
/// called again after a change.
#[pyclass(name = "Problem", module = "contact2d")]
#[derive(Clone, Debug)]
pub struct PyProblem {
    pub bodies: Vec<Body>,
    pub requests: Vec<Request>,
    pub gravity: Option<[f64; 2]>,
    pub rayleigh_damping: Option<[f64; 2]>,
    pub integrator: KimKwak,
    pub time_step: Option<f64>,
    pub solver: Option<SolverSettings>,
    pub allow_initial_penetration: bool,
    pub adjust_initial_penetration: bool,
}

impl Default for PyProblem {
    fn default() -> Self {
        PyProblem {
            bodies: Vec::new(),
            requests: Vec::new(),
            gravity: None,
            rayleigh_damping: None,
            integrator: KimKwak::trapezoidal(),
            time_step: None,
            solver: None,
            allow_initial_penetration: false,
            adjust_initial_penetration: false,
        }
    }
}

impl PyProblem {
    /// The library's builder for this description.
    pub fn builder(&self) -> PyResult<DynamicContactProblemBuilder> {
        let mut builder = DynamicContactProblem::builder();
        for body in &self.bodies {
            builder.add_body(body.clone());
        }
        for request in &self.requests {
            builder = match request.clone() {
                Request::Obstacle {
                    obstacle,
                    body,
                    nodes,
                    friction,
                } => builder.rigid_obstacle(obstacle, body, nodes, friction),
                Request::Nodes {
                    first,
                    second,
                    pairs,
                    normal,
                    friction,
                } => builder.node_to_node(first, second, pairs, normal, friction),
                Request::Coincident {
                    first,
                    second,
                    normal,
                    friction,
                } => builder.coincident_nodes(first, second, normal, friction),
                Request::Surface {
                    slave,
                    master,
                    friction,
                    method,
                } => builder.surface_contact(slave, master, friction, method),
            };
        }
        if let Some(g) = self.gravity {
            builder = builder.with_gravity(g);
        }
        if let Some([a, b]) = self.rayleigh_damping {
            builder = builder.with_rayleigh_damping(a, b);
        }
        builder = builder.with_integrator(self.integrator);
        if let Some(dt) = self.time_step {
            builder = builder.with_time_step(dt);
        }
        if let Some(solver) = &self.solver {
            builder = builder.with_boxed_solver(solver.boxed()?);
        }
        if self.allow_initial_penetration {
            builder = builder.allow_initial_penetration();
        }
        if self.adjust_initial_penetration {
            builder = builder.adjust_initial_penetration();
        }
        Ok(builder)
    }

    fn body_index(&self, body: i64, what: &str) -> PyResult<usize> {
        arrays::natural(body, what)
    }

    fn nodes_of(&self, body: usize) -> Option<usize> {
        self.bodies.get(body).map(|b| b.mesh().node_count())
    }
}

fn surface_method(name: &str) -> PyResult<SurfaceMethod> {
    match name {
        "mortar" => Ok(SurfaceMethod::Mortar),
        "node_to_segment" => Ok(SurfaceMethod::NodeToSegment),
        other => Err(input_error(format!(
            "surface_contact: method {other:?}: expected \"mortar\" or \"node_to_segment\""
        ))),
    }
}

#[pymethods]
impl PyProblem {
    #[new]
    #[pyo3(signature = (time_step = None, integrator = None, gravity = None, solver = None))]
    fn new(
        time_step: Option<f64>,
        integrator: Option<PyKimKwak>,
        gravity: Option<&Bound<'_, PyAny>>,
        solver: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let mut problem = PyProblem {
            time_step,
            ..PyProblem::default()
        };
        if let Some(integrator) = integrator {
            problem.integrator = integrator.inner;
        }
        if let Some(g) = gravity {
            problem.gravity = Some(arrays::pair(g, "Problem: gravity")?);
        }
        if let Some(solver) = solver {
            problem.set_solver(solver)?;
        }
        Ok(problem)
    }

    /// add_body(body) -> int
    ///
    /// Add a body (a copy of it); returns its number (0, 1, ... in the
    /// order added), by which pairs, surfaces and results name it.
    fn add_body(&mut self, body: &PyBody) -> usize {
        self.bodies.push(body.inner.clone());
        self.bodies.len() - 1
    }

    /// rigid_obstacle(obstacle, body, nodes, friction=0.0) -> Problem
    ///
    /// One pair per node of ``body`` in ``nodes`` against ``obstacle``
    /// (numbered in the order given), with Coulomb friction ``friction``.
    #[pyo3(signature = (obstacle, body, nodes, friction = 0.0))]
    fn rigid_obstacle<'py>(
        mut slf: PyRefMut<'py, Self>,
        obstacle: &PyObstacle,
        body: i64,
        nodes: &Bound<'_, PyAny>,
        friction: f64,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let body = slf.body_index(body, "rigid_obstacle: body")?;
        let nodes = arrays::indices(nodes, slf.nodes_of(body), "rigid_obstacle: nodes")?;
        slf.requests.push(Request::Obstacle {
            obstacle: obstacle.inner.clone(),
            body,
            nodes,
            friction,
        });
        Ok(slf)
    }

    /// node_to_node(first, second, pairs, normal, friction=0.0) -> Problem
    ///
    /// Pairs (node of ``first``, node of ``second``) given as a (k, 2)
    /// array; ``normal`` is the outward normal of ``second`` at its nodes.
    #[pyo3(signature = (first, second, pairs, normal, friction = 0.0))]
    fn node_to_node<'py>(
        mut slf: PyRefMut<'py, Self>,
        first: i64,
        second: i64,
        pairs: &Bound<'_, PyAny>,
        normal: &Bound<'_, PyAny>,
        friction: f64,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let first = slf.body_index(first, "node_to_node: first")?;
        let second = slf.body_index(second, "node_to_node: second")?;
        let pairs = arrays::rows::<2>(pairs, None, "node_to_node: pairs")?
            .into_iter()
            .map(|[a, b]| (a, b))
            .collect();
        let normal = arrays::pair(normal, "node_to_node: normal")?;
        slf.requests.push(Request::Nodes {
            first,
            second,
            pairs,
            normal,
            friction,
        });
        Ok(slf)
    }

    /// coincident_nodes(first, second, normal, friction=0.0) -> Problem
    ///
    /// Node-to-node pairs between all coincident boundary nodes of two
    /// bodies (found at build); ``normal`` as in ``node_to_node``.
    #[pyo3(signature = (first, second, normal, friction = 0.0))]
    fn coincident_nodes<'py>(
        mut slf: PyRefMut<'py, Self>,
        first: i64,
        second: i64,
        normal: &Bound<'_, PyAny>,
        friction: f64,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let first = slf.body_index(first, "coincident_nodes: first")?;
        let second = slf.body_index(second, "coincident_nodes: second")?;
        let normal = arrays::pair(normal, "coincident_nodes: normal")?;
        slf.requests.push(Request::Coincident {
            first,
            second,
            normal,
            friction,
        });
        Ok(slf)
    }

    /// surface_contact(slave, master, friction=0.0, method="mortar") -> Problem
    ///
    /// Contact between two ``Surface``s of two bodies on any meshes,
    /// searched anew every step: "mortar" (segment-to-segment, passes the
    /// patch test) or "node_to_segment".
    #[pyo3(signature = (slave, master, friction = 0.0, method = "mortar"))]
    fn surface_contact<'py>(
        mut slf: PyRefMut<'py, Self>,
        slave: &PySurface,
        master: &PySurface,
        friction: f64,
        method: &str,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let method = surface_method(method)?;
        slf.requests.push(Request::Surface {
            slave: slave.inner.clone(),
            master: master.inner.clone(),
            friction,
            method,
        });
        Ok(slf)
    }

    /// solver(solver) -> Problem: the LCP solver, a ``Lemke`` or a ``Pgs``.
    fn solver<'py>(
        mut slf: PyRefMut<'py, Self>,
        solver: &Bound<'_, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        slf.set_solver(solver)?;
        Ok(slf)
    }

    /// gravity(acceleration) -> Problem: gravity (gx, gy) on every body without its own.
    fn gravity<'py>(
        mut slf: PyRefMut<'py, Self>,
        acceleration: &Bound<'_, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        slf.gravity = Some(arrays::pair(acceleration, "gravity")?);
        Ok(slf)
    }

    /// rayleigh_damping(a, b) -> Problem: C = a M + b K on every body without its own.
    fn rayleigh_damping(mut slf: PyRefMut<'_, Self>, a: f64, b: f64) -> PyRefMut<'_, Self> {
        slf.rayleigh_damping = Some([a, b]);
        slf
    }

    /// allow_initial_penetration() -> Problem: accept pairs that start inside their counterpart.
    fn allow_initial_penetration(mut slf: PyRefMut<'_, Self>) -> PyRefMut<'_, Self> {
        slf.allow_initial_penetration = true;
        slf
    }

    /// adjust_initial_penetration() -> Problem: move penetrating nodes onto
    /// their counterparts before assembly, without strain or energy.
    fn adjust_initial_penetration(mut slf: PyRefMut<'_, Self>) -> PyRefMut<'_, Self> {
        slf.adjust_initial_penetration = true;
        slf
    }

    /// The time step (settable).
    #[getter]
    fn get_time_step(&self) -> Option<f64> {
        self.time_step
    }

    #[setter]
    fn set_time_step(&mut self, dt: Option<f64>) {
        self.time_step = dt;
    }

    /// The integrator, a ``KimKwak`` (settable).
    #[getter]
    fn get_integrator(&self) -> PyKimKwak {
        PyKimKwak {
            inner: self.integrator,
        }
    }

    #[setter]
    fn set_integrator(&mut self, integrator: PyKimKwak) {
        self.integrator = integrator.inner;
    }

    /// The number of bodies added.
    #[getter]
    fn body_count(&self) -> usize {
        self.bodies.len()
    }

    /// body(index) -> Body: a copy of a body added.
    fn body(&self, index: i64) -> PyResult<PyBody> {
        let i = arrays::natural(index, "body")?;
        self.bodies
            .get(i)
            .map(|b| PyBody { inner: b.clone() })
            .ok_or_else(|| {
                input_error(format!(
                    "body {i} does not exist (the problem has {} bodies)",
                    self.bodies.len()
                ))
            })
    }

    /// suggested_time_step() -> float | None: the smallest element
    /// transit time h / c of the bodies (what resolves a stress wave).
    fn suggested_time_step(&self) -> Option<f64> {
        contact2d::problem::wave_transit_time(&self.bodies).map(|w| w.time)
    }

    /// copy() -> Problem: an independent copy of the description.
    fn copy(&self) -> Self {
        self.clone()
    }

    /// build(start_from_equilibrium=False) -> Simulation
    ///
    /// Check the description, assemble and factor the matrices and return
    /// the simulation at t = 0 (with ``start_from_equilibrium``, from the
    /// static solution under the loads at t = 0; that needs a time step).
    /// Without a time step nothing is factored: the simulation is for
    /// static solves only (``Simulation.is_static_only``). The interpreter
    /// lock is released meanwhile. Raises a ``contact2d.Error`` subclass.
    #[pyo3(signature = (start_from_equilibrium = false))]
    fn build(&self, py: Python<'_>, start_from_equilibrium: bool) -> PyResult<PySimulation> {
        let mut builder = self.builder()?;
        if start_from_equilibrium {
            builder = builder.start_from_equilibrium();
        }
        let simulation = py.detach(move || builder.build()).or_raise()?;
        Ok(PySimulation::new(simulation))
    }

    fn __repr__(&self) -> String {
        format!(
            "Problem({} bodies, {} contact requests, time_step={})",
            self.bodies.len(),
            self.requests.len(),
            crate::settings::py_option(self.time_step)
        )
    }
}

impl PyProblem {
    fn set_solver(&mut self, solver: &Bound<'_, PyAny>) -> PyResult<()> {
        self.solver = Some(if let Ok(lemke) = solver.extract::<PyLemke>() {
            SolverSettings::Lemke(lemke)
        } else if let Ok(pgs) = solver.extract::<PyPgs>() {
            SolverSettings::Pgs(pgs)
        } else {
            return Err(input_error(format!(
                "solver: expected a contact2d.Lemke or contact2d.Pgs, got {}",
                solver.get_type().name()?
            )));
        });
        Ok(())
    }
}
