//! `contact2d.Recorder`: the Rust `Recorder`'s CSV tables and VTK series.

use std::path::PathBuf;
use std::sync::Mutex;

use contact2d::output::{Probe, Recorder, VtkOutput};
use pyo3::prelude::*;

use crate::errors::{input_error, OrRaise};
use crate::simulation::PySimulation;

/// Writes ``history.csv``, ``pairs.csv``, ``probes.csv`` and optionally a
/// ParaView series ``<vtk>_NNNN.vtu`` + ``<vtk>.pvd`` into ``directory``,
/// the same files as the Rust ``Recorder``.
///
/// Recorder(directory, simulation, probes=(), vtk=None, vtk_every=1)
///
/// ``probes`` is a list of (name, body, node). Call ``record(simulation)``
/// for the initial state and then as the callback of ``run_until``
/// (``simulation.run_until(t, callback=recorder.record)``), and
/// ``finish()`` at the end (or use it as a context manager). A write
/// error is kept and raised by ``finish()`` as ``contact2d.OutputError``.
#[pyclass(name = "Recorder", module = "contact2d", frozen)]
pub struct PyRecorder {
    inner: Mutex<Option<Recorder>>,
}

impl PyRecorder {
    fn with<T>(&self, f: impl FnOnce(&mut Recorder) -> T) -> PyResult<T> {
        let mut guard = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        match guard.as_mut() {
            Some(recorder) => Ok(f(recorder)),
            None => Err(input_error("this Recorder is finished; make a new one")),
        }
    }
}

#[pymethods]
impl PyRecorder {
    #[new]
    #[pyo3(signature = (directory, simulation, probes = Vec::new(), vtk = None, vtk_every = 1))]
    fn new(
        directory: PathBuf,
        simulation: &PySimulation,
        probes: Vec<(String, i64, i64)>,
        vtk: Option<String>,
        vtk_every: i64,
    ) -> PyResult<Self> {
        let mut list = Vec::with_capacity(probes.len());
        for (name, body, node) in probes {
            let body = crate::arrays::natural(body, "Recorder: probe body")?;
            let node = crate::arrays::natural(node, "Recorder: probe node")?;
            list.push(Probe::new(name, body, node));
        }
        let every = crate::arrays::natural(vtk_every, "Recorder: vtk_every")?;
        let simulation = simulation.lock();
        let mut recorder = Recorder::new(directory, &simulation, list).or_raise()?;
        if let Some(name) = vtk {
            recorder = recorder
                .with_vtk(VtkOutput::named(name).with_step_interval(every))
                .or_raise()?;
        }
        Ok(PyRecorder {
            inner: Mutex::new(Some(recorder)),
        })
    }

    /// record(simulation) -> None: write the simulation's current state.
    fn record(&self, simulation: &PySimulation) -> PyResult<()> {
        let simulation = simulation.lock();
        self.with(|recorder| recorder.record(&simulation))
    }

    /// The output directory.
    #[getter]
    fn directory(&self) -> PyResult<PathBuf> {
        self.with(|recorder| recorder.directory().to_path_buf())
    }

    /// finish() -> None: flush and close the files; raises the first
    /// write error as ``contact2d.OutputError``.
    fn finish(&self) -> PyResult<()> {
        let recorder = self.inner.lock().unwrap_or_else(|p| p.into_inner()).take();
        match recorder {
            Some(recorder) => recorder.finish().or_raise(),
            None => Ok(()),
        }
    }

    fn __enter__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    #[pyo3(signature = (*_args))]
    fn __exit__(&self, _args: &Bound<'_, pyo3::types::PyTuple>) -> PyResult<bool> {
        self.finish()?;
        Ok(false)
    }
}
