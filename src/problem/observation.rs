//! What an observer of a run returns: go on, stop, or an error.

use std::ops::ControlFlow;

use crate::Error;

/// What an observer of [`Simulation::run_until`](super::Simulation::run_until) may return after each
/// step: nothing (`()`, go on), [`ControlFlow`] (`Break(())` stops the run
/// after this step), or either in a `Result` whose error stops the run and
/// is returned by `run_until`.
///
/// In the `Result` forms the error type `E` is the run's error type, so it
/// must hold the crate's errors too (a failed step): [`Error`] itself,
/// `Box<dyn std::error::Error>` or any `E: From<Error>`. An output writer's
/// `Result<(), OutputError>` converts with `.map_err(Error::from)` or `?`
/// inside a closure returning `Result<(), Error>`.
pub trait Observation {
    /// The error type of the run.
    type Error: From<Error>;

    /// Whether to go on, or the observer's error.
    fn into_flow(self) -> Result<ControlFlow<()>, Self::Error>;
}

impl Observation for () {
    type Error = Error;
    fn into_flow(self) -> Result<ControlFlow<()>, Error> {
        Ok(ControlFlow::Continue(()))
    }
}

impl Observation for ControlFlow<()> {
    type Error = Error;
    fn into_flow(self) -> Result<ControlFlow<()>, Error> {
        Ok(self)
    }
}

impl<E: From<Error>> Observation for Result<(), E> {
    type Error = E;
    fn into_flow(self) -> Result<ControlFlow<()>, E> {
        self.map(|()| ControlFlow::Continue(()))
    }
}

impl<E: From<Error>> Observation for Result<ControlFlow<()>, E> {
    type Error = E;
    fn into_flow(self) -> Result<ControlFlow<()>, E> {
        self
    }
}
