//! Rust errors as Python exceptions of the hierarchy in `contact2d/errors.py`.

use pyo3::prelude::*;
use pyo3::types::PyType;

/// The Python class that stands for a library error: one per module's
/// error enum, so that `except contact2d.MeshError` reads like the Rust.
fn class_of(error: &contact2d::Error) -> &'static str {
    use contact2d::integrator::StepError;
    use contact2d::problem::StaticError;
    use contact2d::Error as E;
    match error {
        E::Mesh(_) => "MeshError",
        E::Material(_) => "MaterialError",
        E::Assembly(_) => "AssemblyError",
        E::Lcp(contact2d::lcp::LcpError::InvalidParameter { .. })
        | E::Lcp(contact2d::lcp::LcpError::InvalidProblem { .. }) => "LcpSettingError",
        E::Lcp(_) => "LcpError",
        E::Contact(_) => "ContactError",
        E::Integrator(_) => "IntegratorError",
        E::Factorization(_) => "FactorizationError",
        E::Problem(_) => "ProblemError",
        E::Simulation(_) => "SimulationError",
        E::Output(_) => "OutputError",
        E::Static(error) if matches!(**error, StaticError::InvertedElement { .. }) => {
            "InvertedElementStaticError"
        }
        E::Static(_) => "StaticError",
        E::Step(error) if matches!(**error, StepError::InvertedElement { .. }) => {
            "InvertedElementStepError"
        }
        E::Step(_) => "StepError",
        _ => "Error",
    }
}

/// An exception of class `class` (a name in `contact2d.errors`) with `message`.
fn raise(class: &str, message: String) -> PyErr {
    Python::attach(|py| {
        let class = py
            .import("contact2d.errors")
            .and_then(|module| module.getattr(class))
            .and_then(|class| class.cast_into::<PyType>().map_err(PyErr::from));
        match class {
            Ok(class) => PyErr::from_type(class, message),
            Err(error) => error,
        }
    })
}

/// A library error as the exception of its kind, with the library's message.
pub fn library_error(error: impl Into<contact2d::Error>) -> PyErr {
    let error = error.into();
    raise(class_of(&error), error.to_string())
}

/// An argument refused by the binding itself (shape, type, range, name).
pub fn input_error(message: impl Into<String>) -> PyErr {
    raise("InputError", message.into())
}

/// `?` for library results.
pub trait OrRaise<T> {
    /// The value, or the error as its Python exception.
    fn or_raise(self) -> PyResult<T>;
}

impl<T, E: Into<contact2d::Error>> OrRaise<T> for Result<T, E> {
    fn or_raise(self) -> PyResult<T> {
        self.map_err(library_error)
    }
}
