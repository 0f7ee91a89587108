//! The Rust side of `benchmarks/round_plate.py`: the paper's Example 3
//! (300 steps), built and run `REPEATS` times; prints the fastest and the
//! median wall times of the build and of the run, in seconds, as JSON.
//!
//! ```text
//! cargo run --release --example round_plate_timing [-- REPEATS]
//! ```

use std::time::Instant;

use contact2d::paper::{self, round};

fn main() -> Result<(), contact2d::Error> {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(30);
    let t_end = round::STEPS as f64 * round::TIME_STEP;
    let mut builds = Vec::with_capacity(repeats);
    let mut runs = Vec::with_capacity(repeats);
    let mut check = 0.0;
    for _ in 0..repeats {
        let started = Instant::now();
        let mut simulation = paper::round_plate()?.build()?;
        builds.push(started.elapsed().as_secs_f64());
        let started = Instant::now();
        simulation.run_until(t_end, |_| ())?;
        runs.push(started.elapsed().as_secs_f64());
        check = simulation.momentum()[1];
    }
    builds.sort_by(f64::total_cmp);
    runs.sort_by(f64::total_cmp);
    println!(
        "{{\"repeats\": {repeats}, \"build_min\": {:e}, \"build_median\": {:e}, \"run_min\": {:e}, \"run_median\": {:e}, \"momentum_y\": {check:e}}}",
        builds[0],
        builds[repeats / 2],
        runs[0],
        runs[repeats / 2]
    );
    Ok(())
}
