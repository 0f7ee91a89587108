//! # How the cost of a contact step grows with the mesh
//!
//! ```text
//! cargo run --release --example scaling [-- MAX_REFINEMENT]
//! ```
//!
//! Example 2 (the oblique plate, mu = 0.4) refined `r` times in each
//! direction, `r = 1, 2, 4, ...` up to `MAX_REFINEMENT` (default 32: about
//! 2.6e5 DOFs; 64 gives about 1e6 DOFs and needs several GB of memory and
//! minutes), with the time step scaled with the element size
//! (`contact2d::paper::oblique_plate_refined`). For each size it prints:
//! DOFs and pairs, the set-up time (assembly, the two factorizations with
//! the contact DOFs ordered last, the contact operators), the median and
//! the mean time of a step over the contact phase (t from 0.01 to 0.07 s,
//! every bottom pair in contact), the same for a plain step of the plate in
//! free flight (no pair), their ratio, Lemke pivots per step and the peak
//! memory of the process so far. The output is a Markdown table, ready
//! for `docs/performance.md`.

use std::time::Instant;

use contact2d::paper::{self, plate};
use contact2d::prelude::*;

fn peak_memory_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(|a, b| a.total_cmp(b));
    values[values.len() / 2]
}

/// Step from t = 0 to 0.07 s, timing every step after 0.01 s.
fn step_times(simulation: &mut Simulation) -> Result<(Vec<f64>, usize), Error> {
    let dt = simulation.time_step();
    let (start, end) = ((0.01 / dt).round() as usize, (0.07 / dt).round() as usize);
    simulation.run_until(start as f64 * dt, |_| {})?;
    let mut times = Vec::with_capacity(end - start);
    let mut pivots = 0;
    while simulation.step_count() < end {
        let started = Instant::now();
        let step = simulation.step()?;
        times.push(started.elapsed().as_secs_f64());
        pivots += step.lcp_pivots;
    }
    Ok((times, pivots))
}

fn free_plate(refinement: usize) -> Result<Simulation, Error> {
    let (nx, ny) = plate::ELEMENTS;
    let mesh = Mesh::rectangle(
        [0.0, 0.0],
        [plate::WIDTH, plate::HEIGHT],
        nx * refinement,
        ny * refinement,
    )?;
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: plate::YOUNGS_MODULUS,
            poissons_ratio: plate::POISSONS_RATIO,
            density: plate::DENSITY,
        },
        plate::THICKNESS,
    )?;
    DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_initial_velocity(plate::INITIAL_VELOCITY))
        .time_step(plate::TIME_STEP / refinement as f64)
        .build()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let max: usize = match std::env::args().nth(1) {
        Some(arg) => arg
            .parse()
            .map_err(|_| format!("MAX_REFINEMENT must be a number, got {arg:?}"))?,
        None => 32,
    };
    println!("| r | DOFs | pairs | set-up (s) | nnz(L) of M* | contact step, median (ms) | mean (ms) | plain step, median (ms) | ratio of medians | ratio of means | pivots per step | peak memory (MB) |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut r = 1;
    while r <= max {
        let started = Instant::now();
        let mut contact = paper::oblique_plate_refined(0.4, r)?.build()?;
        let setup = started.elapsed().as_secs_f64();
        let dofs = contact.displacement().len();
        let pairs = contact.contact().len();
        let nnz = contact.integrator().effective_factor_nnz();
        let (mut times, pivots) = step_times(&mut contact)?;
        let steps = times.len();
        let contact_mean = times.iter().sum::<f64>() / steps as f64;
        let contact_median = median(&mut times);
        drop(contact);
        let mut plain = free_plate(r)?;
        let (mut plain_times, _) = step_times(&mut plain)?;
        let plain_mean = plain_times.iter().sum::<f64>() / plain_times.len() as f64;
        let plain_median = median(&mut plain_times);
        drop(plain);
        println!(
            "| {r} | {dofs} | {pairs} | {setup:.3} | {nnz} | {:.3} | {:.3} | {:.3} | {:.2} | {:.2} | {:.2} | {} |",
            contact_median * 1e3,
            contact_mean * 1e3,
            plain_median * 1e3,
            contact_median / plain_median,
            contact_mean / plain_mean,
            pivots as f64 / steps as f64,
            peak_memory_mb().map_or("-".into(), |m| format!("{m:.0}")),
        );
        r *= 2;
    }
    Ok(())
}
