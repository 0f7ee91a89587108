//! Results a user can plot: time-history tables (CSV) and a VTK series for
//! ParaView, written from a [`Simulation`](crate::problem::Simulation)
//! inside an observer.
//!
//! | writer | file | one row per |
//! |---|---|---|
//! | [`HistoryWriter`] | `history.csv` | step: energies, total contact forces, pair counts, LCP statistics (and, from [`HistoryWriter::create_for`], each contact request's resultant) |
//! | [`PairsWriter`] | `pairs.csv` | pair per step: status, forces, gap, slip |
//! | [`ProbesWriter`] | `probes.csv` | probe node per step: displacement, velocity |
//! | [`VtkSeries`] | `<name>_NNNN.vtu`, `<name>.pvd` | saved step: the deformed bodies, contact forces, pressure and shear, reactions (binary by default, [`VtkEncoding`]) |
//! | [`Recorder`] | all of the above in one directory | |
//!
//! [`Progress`] reports how far a long run has come and how fast it goes
//! (steps, time, rate, time left) for the observer to show.
//!
//! Every writer takes the simulation *state*, so the natural use is to
//! write the initial state once and then every completed step:
//!
//! ```no_run
//! use contact2d::output::{HistoryWriter, PairsWriter};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let mut simulation = contact2d::paper::oblique_plate(0.4)?.build()?;
//! let mut history = HistoryWriter::create("out/history.csv")?;
//! let mut pairs = PairsWriter::create("out/pairs.csv")?;
//! history.write(&simulation)?;
//! pairs.write(&simulation)?;
//! // A write error stops the run and is returned by `run_until`.
//! simulation.run_until(0.2, |s| -> Result<(), contact2d::Error> {
//!     history.write(s)?;
//!     pairs.write(s)?;
//!     Ok(())
//! })?;
//! history.finish()?;
//! pairs.finish()?;
//! # Ok(()) }
//! ```
//!
//! Numbers are written so that they read back to the same `f64` (Rust's
//! shortest round-trip representation), and times exactly as the
//! simulation computes them (`n dt`, a product).

mod csv;
mod progress;
mod recorder;
mod vtk;

pub use csv::{HistoryWriter, PairsWriter, Probe, ProbesWriter};
pub use progress::{Progress, ProgressReport};
pub use recorder::{Recorder, VtkOutput};
pub use vtk::{VtkEncoding, VtkSeries};

use std::fmt::Write as _;

/// Errors of the output writers.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// Writing failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A probe names a node that does not exist.
    #[error("probe {name}: body {body} has no node {node}")]
    UnknownProbeNode {
        /// The probe's name.
        name: String,
        /// The body.
        body: usize,
        /// The node.
        node: usize,
    },
    /// A name that cannot be written into the file format (it contains a
    /// separator, a quote or a line break).
    #[error("name {0:?} cannot be used in an output file")]
    InvalidName(String),
}

/// Append `x` to `out` so that it parses back to the same value: plain
/// notation for moderate magnitudes, scientific otherwise (both shortest
/// round-trip).
pub(crate) fn push_number(out: &mut String, x: f64) {
    let magnitude = x.abs();
    if x == 0.0 || (1e-4..1e15).contains(&magnitude) || !x.is_finite() {
        let _ = write!(out, "{x}");
    } else {
        let _ = write!(out, "{x:e}");
    }
}

#[cfg(test)]
mod tests {
    use super::push_number;

    #[test]
    fn numbers_round_trip() {
        for x in [
            0.0,
            -0.0,
            1.0,
            0.1 * 3.0,
            1e-300,
            -2.5e-8,
            6.02214076e23,
            0.621e-6 * 242.0,
            f64::MAX,
            f64::MIN_POSITIVE,
            1.0 / 3.0,
        ] {
            let mut s = String::new();
            push_number(&mut s, x);
            assert_eq!(
                s.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{x} -> {s}"
            );
            assert!(s.len() < 30, "{s}");
        }
    }
}
