//! [`Progress`]: how far a long run has come and how fast it goes, for an
//! observer to show (on a terminal, in a log, in a GUI's progress bar).
//! The library prints nothing: [`Progress::update`] returns a
//! [`ProgressReport`] when one is due, and the caller shows it.

use std::fmt;
use std::time::{Duration, Instant};

use crate::problem::Simulation;

/// Reports of a run's progress at most once per interval of wall-clock
/// time, for [`Simulation::run_until`]'s observer:
///
/// ```
/// use contact2d::output::Progress;
/// # fn main() -> Result<(), contact2d::Error> {
/// let mut simulation = contact2d::paper::oblique_plate(0.4)?.build()?;
/// let mut progress = Progress::new(0.2).with_interval(std::time::Duration::ZERO);
/// let mut reports = Vec::new();
/// simulation.run_until(0.2, |s| {
///     if let Some(report) = progress.update(s) {
///         reports.push(report); // or eprintln!("{report}")
///     }
/// })?;
/// let last = reports.last().unwrap();
/// assert_eq!(last.step, 40);
/// assert!((last.fraction - 1.0).abs() < 1e-12);
/// assert!(last.to_string().starts_with("step 40, t = 2.0000e-1 of 2.0000e-1 (100.0 %)"));
/// # Ok(()) }
/// ```
#[derive(Clone, Debug)]
pub struct Progress {
    end_time: f64,
    interval: Duration,
    started: Option<(Instant, usize, f64)>,
    last_report: Option<Instant>,
}

/// Where a run stands, from [`Progress::update`]; its `Display` is one
/// line: `step 1200, t = 1.2000e-1 of 5.0000e-1 (24.0 %), 850 steps/s,
/// 0.085 s simulated per s, about 4.5 s left`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProgressReport {
    /// Steps completed.
    pub step: usize,
    /// The simulation's time.
    pub time: f64,
    /// The end time of the run, as given to [`Progress::new`].
    pub end_time: f64,
    /// How far the run is from its start time to the end time, in `[0, 1]`.
    pub fraction: f64,
    /// Steps per second of wall-clock time since the first update
    /// (`None` before any time has passed).
    pub steps_per_second: Option<f64>,
    /// Simulated time per second of wall-clock time since the first update.
    pub simulated_per_second: Option<f64>,
    /// The wall-clock time left at that rate, if it is known.
    pub remaining: Option<Duration>,
}

impl Progress {
    /// Progress towards `end_time`, reported at most every second
    /// (see [`with_interval`](Self::with_interval)).
    pub fn new(end_time: f64) -> Progress {
        Progress {
            end_time,
            interval: Duration::from_secs(1),
            started: None,
            last_report: None,
        }
    }

    /// Report at most once per `interval` of wall-clock time (and always
    /// at the step that reaches the end time). `Duration::ZERO` reports
    /// every step.
    pub fn with_interval(mut self, interval: Duration) -> Progress {
        self.interval = interval;
        self
    }

    /// The end time given to [`new`](Self::new).
    pub fn end_time(&self) -> f64 {
        self.end_time
    }

    /// The interval between reports.
    pub fn interval(&self) -> Duration {
        self.interval
    }

    /// Look at the simulation after a step: a report if one is due (the
    /// interval has passed since the last, or the end time is reached).
    /// The rates are measured from the first call.
    pub fn update(&mut self, simulation: &Simulation) -> Option<ProgressReport> {
        self.update_at(simulation.step_count(), simulation.time(), Instant::now())
    }

    fn update_at(&mut self, step: usize, time: f64, now: Instant) -> Option<ProgressReport> {
        let (start, start_step, start_time) = *self.started.get_or_insert((now, step, time));
        let finished = time >= self.end_time;
        let due = match self.last_report {
            None => true,
            Some(last) => now.duration_since(last) >= self.interval,
        };
        if !(due || finished) {
            return None;
        }
        self.last_report = Some(now);
        let span = self.end_time - start_time;
        let fraction = if span > 0.0 {
            ((time - start_time) / span).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let elapsed = now.duration_since(start).as_secs_f64();
        let rate = |amount: f64| (elapsed > 0.0).then(|| amount / elapsed);
        let simulated_per_second = rate(time - start_time);
        let remaining = simulated_per_second
            .filter(|&r| r > 0.0)
            .map(|r| Duration::from_secs_f64(((self.end_time - time) / r).max(0.0)));
        Some(ProgressReport {
            step,
            time,
            end_time: self.end_time,
            fraction,
            steps_per_second: rate((step - start_step) as f64),
            simulated_per_second,
            remaining,
        })
    }
}

impl fmt::Display for ProgressReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "step {}, t = {:.4e} of {:.4e} ({:.1} %)",
            self.step,
            self.time,
            self.end_time,
            100.0 * self.fraction
        )?;
        if let (Some(steps), Some(simulated)) = (self.steps_per_second, self.simulated_per_second) {
            write!(f, ", {steps:.0} steps/s, {simulated:.3e} s simulated per s")?;
        }
        if let Some(left) = self.remaining {
            write!(f, ", about {:.1} s left", left.as_secs_f64())?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_are_spaced_by_the_interval_and_the_end_is_always_reported() {
        let mut progress = Progress::new(1.0).with_interval(Duration::from_secs(10));
        let t0 = Instant::now();
        let at = |s: u64| t0 + Duration::from_secs(s);
        // The first update reports (nothing measured yet).
        let first = progress.update_at(0, 0.0, at(0)).unwrap();
        assert_eq!(first.steps_per_second, None);
        assert_eq!(first.remaining, None);
        assert!(progress.update_at(10, 0.1, at(5)).is_none());
        let second = progress.update_at(20, 0.2, at(10)).unwrap();
        assert_eq!(second.steps_per_second, Some(2.0));
        assert_eq!(second.simulated_per_second, Some(0.02));
        // 0.8 s left to simulate at 0.02 per second.
        assert_eq!(second.remaining, Some(Duration::from_secs(40)));
        assert!((second.fraction - 0.2).abs() < 1e-15);
        assert!(progress.update_at(30, 0.3, at(11)).is_none());
        let last = progress.update_at(100, 1.0, at(12)).unwrap();
        assert_eq!(last.fraction, 1.0);
        assert_eq!(last.remaining, Some(Duration::ZERO));
        assert_eq!(
            last.to_string(),
            "step 100, t = 1.0000e0 of 1.0000e0 (100.0 %), 8 steps/s, 8.333e-2 s simulated per s, about 0.0 s left"
        );
    }
}
