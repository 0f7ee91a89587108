//! `contact2d.Simulation`: a built problem that steps, with the
//! interpreter lock released while it does.

use std::ops::ControlFlow;
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

use contact2d::contact::{ContactSolution, Counterpart, PairStatus};
use contact2d::problem::{Checkpoint, Simulation};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};

use crate::arrays;
use crate::errors::{input_error, OrRaise};

/// How long a run between two checks for Ctrl-C may take at most.
const SIGNAL_CHECK_INTERVAL: Duration = Duration::from_millis(50);

/// A simulation built by ``Problem.build()``: the state at the current
/// time, stepped by ``step()`` or ``run_until(t)``.
///
/// Steps run in Rust with the interpreter lock released, so other Python
/// threads run meanwhile (a second thread that uses the same simulation
/// waits for the step to end). A failed step raises a
/// ``contact2d.StepError`` and leaves the simulation exactly as before
/// it: read it, change something (or ``restore`` a checkpoint) and go on.
/// All arrays returned are copies.
#[pyclass(name = "Simulation", module = "contact2d", frozen)]
pub struct PySimulation {
    inner: Mutex<Simulation>,
}

/// A saved state of a simulation, from ``Simulation.checkpoint()``, to go
/// back to with ``Simulation.restore(checkpoint)``.
#[pyclass(name = "Checkpoint", module = "contact2d", frozen)]
pub struct PyCheckpoint {
    inner: Checkpoint,
}

#[pymethods]
impl PyCheckpoint {
    /// The step count of the saved state.
    #[getter]
    fn step_count(&self) -> usize {
        self.inner.step_count()
    }

    fn __repr__(&self) -> String {
        format!("Checkpoint(step_count={})", self.inner.step_count())
    }
}

/// The status codes of ``last_step()["status"]``.
pub const OPEN: i8 = 0;
/// In contact without slip.
pub const STICK: i8 = 1;
/// In contact, slipping.
pub const SLIP: i8 = 2;

fn status_code(status: PairStatus) -> i8 {
    match status {
        PairStatus::Open => OPEN,
        PairStatus::Stick => STICK,
        PairStatus::Slip => SLIP,
    }
}

/// The per-pair arrays of a contact solution into `dict`.
fn contact_arrays(
    py: Python<'_>,
    contact: &ContactSolution,
    dict: &Bound<'_, PyDict>,
) -> PyResult<()> {
    dict.set_item(
        "normal_force",
        arrays::vector_array(py, &contact.normal_force),
    )?;
    dict.set_item(
        "tangential_force",
        arrays::vector_array(py, &contact.tangential_force),
    )?;
    dict.set_item("gap", arrays::vector_array(py, &contact.gap))?;
    dict.set_item("slip", arrays::vector_array(py, &contact.slip))?;
    let status: Vec<i8> = contact.status.iter().map(|&s| status_code(s)).collect();
    dict.set_item("status", numpy::IntoPyArray::into_pyarray(status, py))?;
    Ok(())
}

impl PySimulation {
    pub fn new(simulation: Simulation) -> Self {
        PySimulation {
            inner: Mutex::new(simulation),
        }
    }

    /// The simulation. Nothing panics while holding the lock, but a
    /// poisoned lock is taken over rather than turned into a panic.
    pub fn lock(&self) -> MutexGuard<'_, Simulation> {
        self.inner
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    fn body_index(simulation: &Simulation, body: i64) -> PyResult<usize> {
        let index = arrays::natural(body, "body")?;
        if index >= simulation.bodies().len() {
            return Err(input_error(format!(
                "body {index} does not exist (the simulation has {} bodies, 0 to {})",
                simulation.bodies().len(),
                simulation.bodies().len() - 1
            )));
        }
        Ok(index)
    }
}

#[pymethods]
impl PySimulation {
    /// step() -> None
    ///
    /// One time step (the interpreter lock released). On failure raises
    /// ``contact2d.StepError`` (with the step, time and cause) and the
    /// simulation is unchanged.
    fn step(&self, py: Python<'_>) -> PyResult<()> {
        py.detach(|| self.lock().step().map(|_| ())).or_raise()
    }

    /// run_until(t, callback=None, every=1) -> None
    ///
    /// Step until time ``t`` (the last step ends at the first multiple of
    /// the time step not before ``t``). The loop runs in Rust with the
    /// interpreter lock released; ``callback(simulation)`` is called after
    /// every ``every`` steps, and a callback that returns ``False`` stops
    /// the run there. Ctrl-C stops the run at the next step with
    /// ``KeyboardInterrupt``, the simulation valid at its last step. A
    /// failed step raises ``contact2d.StepError``, with the simulation at
    /// its last good step (the callback has seen the steps before it).
    #[pyo3(signature = (t, callback = None, every = 1))]
    fn run_until(
        slf: &Bound<'_, Self>,
        t: f64,
        callback: Option<&Bound<'_, PyAny>>,
        every: i64,
    ) -> PyResult<()> {
        let py = slf.py();
        if every < 1 {
            return Err(input_error(format!(
                "run_until: every = {every}; expected 1 or more steps"
            )));
        }
        let every = every as usize;
        let this = slf.get();
        let mut since_callback = 0;
        loop {
            let chunk = if callback.is_some() {
                every - since_callback
            } else {
                usize::MAX
            };
            let (result, stopped, steps) = py.detach(|| {
                let mut simulation = this.lock();
                let started = Instant::now();
                let mut steps = 0;
                let mut stopped = false;
                let result = simulation.run_until(t, |_| {
                    steps += 1;
                    if steps >= chunk || started.elapsed() >= SIGNAL_CHECK_INTERVAL {
                        stopped = true;
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                });
                (result, stopped, steps)
            });
            result.or_raise()?;
            since_callback += steps;
            if let Some(callback) = callback {
                if since_callback >= every {
                    since_callback = 0;
                    let answer = callback.call1((slf,))?;
                    if answer.is_instance_of::<PyBool>() && !answer.is_truthy()? {
                        return Ok(());
                    }
                }
            }
            py.check_signals()?;
            if !stopped {
                return Ok(());
            }
        }
    }

    /// The current time.
    #[getter]
    fn time(&self) -> f64 {
        self.lock().time()
    }

    /// The number of completed steps.
    #[getter]
    fn step_count(&self) -> usize {
        self.lock().step_count()
    }

    /// The time step.
    #[getter]
    fn time_step(&self) -> f64 {
        self.lock().time_step()
    }

    /// The number of bodies.
    #[getter]
    fn body_count(&self) -> usize {
        self.lock().bodies().len()
    }

    /// The number of contact pairs.
    #[getter]
    fn pair_count(&self) -> usize {
        self.lock().last_step().contact.normal_force.len()
    }

    /// displacement(body=0) -> (n, 2) float64 array: the body's nodal displacements.
    #[pyo3(signature = (body = 0))]
    fn displacement<'py>(&self, py: Python<'py>, body: i64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let simulation = self.lock();
        let body = Self::body_index(&simulation, body)?;
        let u = simulation.body_displacement(body).expect("checked body");
        Ok(arrays::nodal_array(py, u))
    }

    /// velocity(body=0) -> (n, 2) float64 array: the body's nodal velocities.
    #[pyo3(signature = (body = 0))]
    fn velocity<'py>(&self, py: Python<'py>, body: i64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let simulation = self.lock();
        let body = Self::body_index(&simulation, body)?;
        let v = simulation.body_velocity(body).expect("checked body");
        Ok(arrays::nodal_array(py, v))
    }

    /// positions(body=0) -> (n, 2) float64 array: reference coordinates plus displacements.
    #[pyo3(signature = (body = 0))]
    fn positions<'py>(&self, py: Python<'py>, body: i64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let simulation = self.lock();
        let body = Self::body_index(&simulation, body)?;
        let u = simulation.body_displacement(body).expect("checked body");
        let nodes = simulation.bodies()[body].mesh().nodes();
        let x: Vec<f64> = nodes.iter().flatten().zip(u).map(|(x, u)| x + u).collect();
        Ok(arrays::nodal_array(py, &x))
    }

    /// last_step() -> dict
    ///
    /// The report of the last step: per pair (numpy arrays, in pair order)
    /// ``normal_force``, ``tangential_force``, ``gap``, ``slip``,
    /// ``status`` (int8: 0 open, 1 stick, 2 slip; ``contact2d.OPEN``,
    /// ``STICK``, ``SLIP``), ``normal_impulse``, ``tangential_impulse``,
    /// ``total_normal_force``, ``total_tangential_force`` (the forces plus
    /// the impulses over the time step: what balances the loads; N),
    /// ``contact_pressure``, ``contact_shear`` (Pa, at each pair's slave
    /// node); and the step's scalars ``kinetic_energy``, ``elastic_energy``,
    /// ``external_work``, ``contact_work``, ``impulse_energy_change``,
    /// ``damping_work``, ``lcp_solves``, ``lcp_pivots``,
    /// ``lcp_iterations``, ``lcp_residual``, ``lcp_dimension``,
    /// ``operators_rebuilt``, ``factorizations``, with ``time`` and ``step``.
    fn last_step<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let simulation = self.lock();
        let o = simulation.last_step();
        let dict = PyDict::new(py);
        contact_arrays(py, &o.contact, &dict)?;
        dict.set_item(
            "normal_impulse",
            arrays::vector_array(py, &o.normal_impulse),
        )?;
        dict.set_item(
            "tangential_impulse",
            arrays::vector_array(py, &o.tangential_impulse),
        )?;
        for (name, values) in [
            ("total_normal_force", &o.total_normal_force),
            ("total_tangential_force", &o.total_tangential_force),
            ("contact_pressure", &o.contact_pressure),
            ("contact_shear", &o.contact_shear),
        ] {
            dict.set_item(name, arrays::vector_array(py, values))?;
        }
        dict.set_item("kinetic_energy", o.kinetic_energy)?;
        dict.set_item("elastic_energy", o.elastic_energy)?;
        dict.set_item("external_work", o.external_work)?;
        dict.set_item("contact_work", o.contact_work)?;
        dict.set_item("impulse_energy_change", o.impulse_energy_change)?;
        dict.set_item("damping_work", o.damping_work)?;
        dict.set_item("lcp_solves", o.lcp_solves)?;
        dict.set_item("lcp_pivots", o.lcp_pivots)?;
        dict.set_item("lcp_iterations", o.lcp_iterations)?;
        dict.set_item("lcp_residual", o.lcp_residual)?;
        dict.set_item("lcp_dimension", o.lcp_dimension)?;
        dict.set_item("operators_rebuilt", o.operators_rebuilt)?;
        dict.set_item("factorizations", o.factorizations)?;
        dict.set_item("time", simulation.time())?;
        dict.set_item("step", simulation.step_count())?;
        Ok(dict)
    }

    /// energies() -> dict
    ///
    /// ``initial``, ``kinetic``, ``elastic``, ``external_work``,
    /// ``contact_work``, ``impulse_energy_change``, ``prescribed_work``,
    /// ``damping_work``, ``total`` (kinetic + elastic), ``residual`` (the
    /// energy balance's error: total - initial - the works) and
    /// ``relative_residual``.
    fn energies<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = self.lock().energies();
        let dict = PyDict::new(py);
        dict.set_item("initial", e.initial)?;
        dict.set_item("kinetic", e.kinetic)?;
        dict.set_item("elastic", e.elastic)?;
        dict.set_item("external_work", e.external_work)?;
        dict.set_item("contact_work", e.contact_work)?;
        dict.set_item("impulse_energy_change", e.impulse_energy_change)?;
        dict.set_item("prescribed_work", e.prescribed_work)?;
        dict.set_item("damping_work", e.damping_work)?;
        dict.set_item("total", e.total())?;
        dict.set_item("residual", e.residual())?;
        dict.set_item("relative_residual", e.relative_residual())?;
        Ok(dict)
    }

    /// The kinetic plus elastic energy at t = 0.
    #[getter]
    fn initial_energy(&self) -> f64 {
        self.lock().initial_energy()
    }

    /// momentum() -> (2,) float64 array: the total linear momentum.
    fn momentum<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arrays::vector_array(py, &self.lock().momentum())
    }

    /// body_mass(body) -> float.
    fn body_mass(&self, body: i64) -> PyResult<f64> {
        let simulation = self.lock();
        let body = Self::body_index(&simulation, body)?;
        Ok(simulation.body_mass(body).expect("checked body"))
    }

    /// body_momentum(body) -> (2,) float64 array.
    fn body_momentum<'py>(
        &self,
        py: Python<'py>,
        body: i64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let simulation = self.lock();
        let body = Self::body_index(&simulation, body)?;
        let p = simulation.body_momentum(body).expect("checked body");
        Ok(arrays::vector_array(py, &p))
    }

    /// body_centre_of_mass(body) -> (2,) float64 array (in the current configuration).
    fn body_centre_of_mass<'py>(
        &self,
        py: Python<'py>,
        body: i64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let simulation = self.lock();
        let body = Self::body_index(&simulation, body)?;
        let c = simulation.body_centre_of_mass(body).expect("checked body");
        Ok(arrays::vector_array(py, &c))
    }

    /// body_angular_momentum(body) -> float: about the body's centre of mass.
    fn body_angular_momentum(&self, body: i64) -> PyResult<f64> {
        let simulation = self.lock();
        let body = Self::body_index(&simulation, body)?;
        Ok(simulation
            .body_angular_momentum(body)
            .expect("checked body"))
    }

    /// solve_static() -> dict
    ///
    /// The static frictional contact solution under the loads at the
    /// current time; the simulation moves there (at rest). Returns
    /// ``displacement`` (all DOFs, flat), the per-pair arrays as in
    /// ``last_step``, ``elastic_energy``, ``load_work``,
    /// ``friction_work``, ``lcp_pivots``, ``lcp_residual``, ``time`` and
    /// ``contact_pressure``, ``contact_shear`` (Pa, per pair).
    /// Raises ``contact2d.StaticError`` with the simulation unchanged.
    fn solve_static<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let solution = py.detach(|| self.lock().solve_static()).or_raise()?;
        let dict = PyDict::new(py);
        contact_arrays(py, &solution.contact, &dict)?;
        dict.set_item(
            "displacement",
            arrays::vector_array(py, &solution.displacement),
        )?;
        dict.set_item("elastic_energy", solution.elastic_energy)?;
        dict.set_item("load_work", solution.load_work)?;
        dict.set_item("friction_work", solution.friction_work)?;
        dict.set_item("lcp_dimension", solution.lcp_dimension)?;
        dict.set_item("lcp_pivots", solution.lcp_pivots)?;
        dict.set_item("lcp_residual", solution.lcp_residual)?;
        dict.set_item("time", solution.time)?;
        dict.set_item(
            "contact_pressure",
            arrays::vector_array(py, &solution.contact_pressure),
        )?;
        dict.set_item(
            "contact_shear",
            arrays::vector_array(py, &solution.contact_shear),
        )?;
        Ok(dict)
    }

    /// contact_resultants() -> list of dict
    ///
    /// Per contact request of the builder (in the order added), its
    /// resultant at the last step: ``request`` (its number), ``kind``
    /// (the builder method), ``body`` (the slave body), ``force`` ((2,)
    /// array, N, on the slave body), ``moment`` (N m, about ``point``) and
    /// ``point`` ((2,) array: the centroid of the request's slave nodes).
    fn contact_resultants<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let simulation = self.lock();
        let mut list = Vec::new();
        for r in simulation.contact_resultants() {
            let dict = PyDict::new(py);
            dict.set_item("request", r.request)?;
            dict.set_item("kind", r.kind)?;
            dict.set_item("body", r.body.index())?;
            dict.set_item("force", arrays::vector_array(py, &r.force))?;
            dict.set_item("moment", r.moment)?;
            dict.set_item("point", arrays::vector_array(py, &r.point))?;
            list.push(dict);
        }
        Ok(list)
    }

    /// reactions(body) -> dict
    ///
    /// The reactions at the body's prescribed and fixed nodes in the
    /// current state (``K u + C v - f`` on those DOFs): ``nodes`` (int64
    /// array), ``forces`` ((n, 2) array, N, the supports' force on the
    /// body) and ``resultant`` ((2,) array, their sum).
    fn reactions<'py>(&self, py: Python<'py>, body: i64) -> PyResult<Bound<'py, PyDict>> {
        let simulation = self.lock();
        let body = Self::body_index(&simulation, body)?;
        let r = simulation.reactions(body).expect("checked body");
        let dict = PyDict::new(py);
        let nodes: Vec<i64> = r.nodes.iter().map(|&n| n as i64).collect();
        dict.set_item("nodes", PyArray1::from_vec(py, nodes))?;
        let flat: Vec<f64> = r.forces.iter().flatten().copied().collect();
        dict.set_item("forces", arrays::nodal_array(py, &flat))?;
        dict.set_item("resultant", arrays::vector_array(py, &r.resultant))?;
        Ok(dict)
    }

    /// checkpoint() -> Checkpoint: the current state, to ``restore`` later.
    fn checkpoint(&self) -> PyCheckpoint {
        PyCheckpoint {
            inner: self.lock().checkpoint(),
        }
    }

    /// restore(checkpoint) -> None: go back to a saved state of this
    /// simulation (a run continued from it is the same, bit for bit).
    fn restore(&self, checkpoint: &PyCheckpoint) -> PyResult<()> {
        self.lock().restore(&checkpoint.inner).or_raise()
    }

    /// pairs() -> list of dict: what each contact pair joins, in pair order:
    /// ``kind`` ("obstacle", "node", "surface"), ``body``, ``node``,
    /// ``friction``, and the counterpart (``obstacle``; ``other_body``,
    /// ``other_node``, ``normal``; or ``surface``).
    fn pairs<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let simulation = self.lock();
        let contact = simulation.contact();
        let mut list = Vec::with_capacity(contact.len());
        for pair in contact.pairs() {
            let dict = PyDict::new(py);
            dict.set_item("body", pair.node.body)?;
            dict.set_item("node", pair.node.node)?;
            dict.set_item("friction", pair.friction.coefficient())?;
            match pair.counterpart {
                Counterpart::Obstacle(obstacle) => {
                    dict.set_item("kind", "obstacle")?;
                    dict.set_item("obstacle", obstacle)?;
                }
                Counterpart::Node { node, normal } => {
                    dict.set_item("kind", "node")?;
                    dict.set_item("other_body", node.body)?;
                    dict.set_item("other_node", node.node)?;
                    dict.set_item("normal", (normal[0], normal[1]))?;
                }
                Counterpart::Surface { surface } => {
                    dict.set_item("kind", "surface")?;
                    dict.set_item("surface", surface)?;
                }
            }
            list.push(dict);
        }
        Ok(list)
    }

    fn __repr__(&self) -> String {
        let simulation = self.lock();
        format!(
            "Simulation(step_count={}, time={:?}, bodies={}, pairs={})",
            simulation.step_count(),
            simulation.time(),
            simulation.bodies().len(),
            simulation.contact().len()
        )
    }
}
