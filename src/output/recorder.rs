//! Everything at once: the three tables and the VTK series in one directory.

use std::path::{Path, PathBuf};

use super::{HistoryWriter, OutputError, PairsWriter, Probe, ProbesWriter, VtkEncoding, VtkSeries};
use crate::problem::{QuasiStatic, Simulation};

/// Writes `history.csv` (with the resultant columns of every contact
/// request, [`HistoryWriter::create_for`]), `pairs.csv`, `probes.csv` and
/// (optionally, see [`Recorder::with_vtk`]) a VTK series
/// `<name>_NNNN.vtu` + `<name>.pvd` into one directory.
///
/// Call [`Recorder::record`] with the initial state and then from the
/// observer of [`Simulation::run_until`] (`|s| recorder.record(s)`); it
/// keeps the first write error and returns it from [`Recorder::finish`],
/// so that the run goes on to its end (an observer that should stop at a
/// write error returns the writers' `Result` instead: see
/// [`Observation`](crate::problem::Observation)).
///
/// ```no_run
/// use contact2d::output::{Probe, Recorder, VtkOutput};
/// use contact2d::paper::{self, plate};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let mut simulation = paper::oblique_plate(0.4)?.build()?;
/// let probes = vec![Probe::new("A", plate::BODY, plate::POINT_A)];
/// let mut recorder = Recorder::new("out/plate", &simulation, probes)?
///     .with_vtk(VtkOutput::named("plate").with_step_interval(4))?;
/// recorder.record(&simulation);
/// simulation.run_until(0.2, |s| recorder.record(s))?;
/// recorder.finish()?;
/// # Ok(()) }
/// ```
pub struct Recorder {
    directory: PathBuf,
    history: HistoryWriter,
    pairs: PairsWriter,
    probes: ProbesWriter,
    vtk: Option<(VtkSeries, usize)>,
    error: Option<OutputError>,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("directory", &self.directory)
            .field("probes", &self.probes.probes())
            .field(
                "vtk",
                &self
                    .vtk
                    .as_ref()
                    .map(|(s, every)| (s.entries().len(), every)),
            )
            .field("error", &self.error)
            .finish()
    }
}

/// Which VTK series a [`Recorder`] writes, and how often: the series
/// `<name>_NNNN.vtu` + `<name>.pvd`, at every `step_interval`-th step (and
/// the initial state).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VtkOutput {
    name: String,
    step_interval: usize,
    encoding: VtkEncoding,
}

impl VtkOutput {
    /// The series `<name>_NNNN.vtu` + `<name>.pvd`, written at every step.
    pub fn named(name: impl Into<String>) -> VtkOutput {
        VtkOutput {
            name: name.into(),
            step_interval: 1,
            encoding: VtkEncoding::default(),
        }
    }

    /// Write only every `steps`-th step (and the initial state); 0 is
    /// taken as 1.
    pub fn with_step_interval(mut self, steps: usize) -> VtkOutput {
        self.step_interval = steps.max(1);
        self
    }

    /// Write the arrays with `encoding` ([`VtkEncoding::Compressed`] by
    /// default; [`VtkEncoding::Ascii`] for text).
    pub fn with_encoding(mut self, encoding: VtkEncoding) -> VtkOutput {
        self.encoding = encoding;
        self
    }

    /// The encoding of the arrays.
    pub fn encoding(&self) -> VtkEncoding {
        self.encoding
    }

    /// The series name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Steps between two files of the series.
    pub fn step_interval(&self) -> usize {
        self.step_interval
    }
}

impl Recorder {
    /// Create the directory and the three tables (no VTK series: see
    /// [`Recorder::with_vtk`]).
    pub fn new(
        directory: impl AsRef<Path>,
        simulation: &Simulation,
        probes: Vec<Probe>,
    ) -> Result<Recorder, OutputError> {
        let directory = directory.as_ref().to_path_buf();
        Ok(Recorder {
            history: HistoryWriter::create_for(directory.join("history.csv"), simulation)?,
            pairs: PairsWriter::create(directory.join("pairs.csv"))?,
            probes: ProbesWriter::create(directory.join("probes.csv"), simulation, probes)?,
            vtk: None,
            directory,
            error: None,
        })
    }

    /// Also write the deformed bodies as a VTK series (replacing any series
    /// set before; call it before the first [`Recorder::record`]).
    pub fn with_vtk(mut self, vtk: VtkOutput) -> Result<Recorder, OutputError> {
        let series = VtkSeries::new(&self.directory, &vtk.name)?.with_encoding(vtk.encoding);
        self.vtk = Some((series, vtk.step_interval));
        Ok(self)
    }

    /// The output directory.
    pub fn directory(&self) -> &Path {
        &self.directory
    }

    /// Write the simulation's current state. After a first error nothing
    /// more is written; the error is returned by [`Recorder::finish`].
    pub fn record(&mut self, simulation: &Simulation) {
        self.record_state(simulation, simulation.time(), simulation.step_count());
    }

    /// Write the state of a quasi-static increment, with its pseudo-time
    /// ([`QuasiStatic::time`]) as the time column and the VTK series'
    /// step interval counted in increments
    /// ([`QuasiStatic::increments`]); call it from the observer of
    /// [`QuasiStatic::run`] (`|s| recorder.record_quasi_static(s)`). Before
    /// the first increment it writes the starting state at the
    /// simulation's time. The energy columns are the driver's balance
    /// since it started: `external_work` the work of the loads,
    /// `contact_work` the friction work, `energy_residual` what the
    /// increments' linear load paths do not account for (see
    /// [`QuasiStatic`]). Errors as for [`Recorder::record`].
    pub fn record_quasi_static(&mut self, steps: &QuasiStatic) {
        let simulation = steps.simulation();
        let time = if steps.increments() == 0 {
            simulation.time()
        } else {
            steps.time()
        };
        self.record_state(simulation, time, steps.increments());
    }

    /// One row (and maybe a VTK file) at `time`; `step` decides the VTK
    /// interval.
    fn record_state(&mut self, simulation: &Simulation, time: f64, step: usize) {
        if self.error.is_some() {
            return;
        }
        let result = (|| {
            self.history.write_at(simulation, time)?;
            self.pairs.write_at(simulation, time)?;
            self.probes.write_at(simulation, time)?;
            if let Some((series, every)) = &mut self.vtk {
                if step % *every == 0 {
                    series.write_at(simulation, time)?;
                }
            }
            Ok(())
        })();
        if let Err(e) = result {
            self.error = Some(e);
        }
    }

    /// Flush everything, write the `.pvd`, and report the first error.
    pub fn finish(self) -> Result<(), OutputError> {
        if let Some(e) = self.error {
            return Err(e);
        }
        self.history.finish()?;
        self.pairs.finish()?;
        self.probes.finish()?;
        if let Some((series, _)) = self.vtk {
            series.finish()?;
        }
        Ok(())
    }
}
