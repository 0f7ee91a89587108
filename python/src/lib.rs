//! The Python extension module `contact2d._contact2d`: the classes of the
//! `contact2d` package, each a thin wrapper over the Rust crate's type of
//! the same name. The pure-Python part (`contact2d/`) re-exports them and
//! adds the sweeps on Dask and the exception hierarchy.

#![forbid(unsafe_code)]

mod arrays;
mod body;
mod checked;
mod contact;
mod errors;
mod material;
mod mesh;
mod paper;
mod problem;
mod recorder;
mod settings;
mod simulation;

use pyo3::prelude::*;

/// The compiled part of contact2d; import ``contact2d`` instead.
#[pymodule]
fn _contact2d(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<mesh::PyMesh>()?;
    module.add_class::<material::PyMaterial>()?;
    module.add_class::<body::PyLoad>()?;
    module.add_class::<body::PyMotion>()?;
    module.add_class::<body::PyBody>()?;
    module.add_class::<contact::PyObstacle>()?;
    module.add_class::<contact::PySurface>()?;
    module.add_class::<settings::PyKimKwak>()?;
    module.add_class::<settings::PyLemke>()?;
    module.add_class::<settings::PyPgs>()?;
    module.add_class::<problem::PyProblem>()?;
    module.add_class::<simulation::PySimulation>()?;
    module.add_class::<simulation::PyCheckpoint>()?;
    module.add_class::<recorder::PyRecorder>()?;
    module.add_function(wrap_pyfunction!(paper::rod_impact, module)?)?;
    module.add_function(wrap_pyfunction!(paper::oblique_plate, module)?)?;
    module.add_function(wrap_pyfunction!(paper::round_plate, module)?)?;
    module.add_function(wrap_pyfunction!(paper::_rust_paper_simulation, module)?)?;
    paper::constants(module)?;
    module.add("OPEN", simulation::OPEN)?;
    module.add("STICK", simulation::STICK)?;
    module.add("SLIP", simulation::SLIP)?;
    module.add("RUST_VERSION", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
