//! # What warm starts save: Lemke pivots per step, cold and warm
//!
//! ```text
//! cargo run --release --example warm_start
//! ```
//!
//! Every run of the paper's three examples, solved twice: with each step's
//! LCP warm-started from the previous solution (the default) and solved
//! from scratch. Prints, per run, the median and the largest number of
//! Lemke pivots per step (summed over the one or two LCPs of a step) and
//! the total, and checks that both give the same contact forces.

use contact2d::paper::{self, plate, rods, round};
use contact2d::prelude::*;
use contact2d::problem::DynamicContactProblemBuilder;

fn pivots(
    builder: DynamicContactProblemBuilder,
    steps: usize,
    warm: bool,
) -> Result<(Vec<usize>, Vec<f64>), Error> {
    let settings = builder.integrator_settings().with_warm_start(warm);
    let mut simulation = builder.with_integrator(settings).build()?;
    let t_end = steps as f64 * simulation.time_step();
    let mut per_step = Vec::with_capacity(steps);
    let mut forces = Vec::new();
    simulation.run_until(t_end, |s| {
        per_step.push(s.last_step().lcp_pivots);
        forces.extend_from_slice(&s.last_step().contact.normal_force);
    })?;
    Ok((per_step, forces))
}

fn summary(mut p: Vec<usize>) -> String {
    let total: usize = p.iter().sum();
    p.sort_unstable();
    format!("{} / {} / {}", p[p.len() / 2], p[p.len() - 1], total)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let damped = KimKwak::new(rods::DAMPED_BETA, rods::DAMPED_GAMMA)?;
    let runs: Vec<(
        String,
        DynamicContactProblemBuilder,
        DynamicContactProblemBuilder,
        usize,
    )> = vec![
        (
            "rods, undamped".into(),
            paper::rod_impact(KimKwak::trapezoidal())?,
            paper::rod_impact(KimKwak::trapezoidal())?,
            rods::STEPS,
        ),
        (
            "rods, damped".into(),
            paper::rod_impact(damped)?,
            paper::rod_impact(damped)?,
            rods::STEPS,
        ),
        (
            "plate, mu = 0".into(),
            paper::oblique_plate(0.0)?,
            paper::oblique_plate(0.0)?,
            plate::STEPS,
        ),
        (
            "plate, mu = 0.1".into(),
            paper::oblique_plate(0.1)?,
            paper::oblique_plate(0.1)?,
            plate::STEPS,
        ),
        (
            "plate, mu = 0.4".into(),
            paper::oblique_plate(0.4)?,
            paper::oblique_plate(0.4)?,
            plate::STEPS,
        ),
        (
            "round plate".into(),
            paper::round_plate()?,
            paper::round_plate()?,
            round::STEPS,
        ),
    ];
    println!("| run | steps | pivots per step, cold: median / max / total | warm: median / max / total | largest force difference |");
    println!("|---|---|---|---|---|");
    for (name, cold_builder, warm_builder, steps) in runs {
        let (cold, cold_forces) = pivots(cold_builder, steps, false)?;
        let (warm, warm_forces) = pivots(warm_builder, steps, true)?;
        let scale = cold_forces.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
        let difference = cold_forces
            .iter()
            .zip(&warm_forces)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "| {name} | {steps} | {} | {} | {:.1e} (relative) |",
            summary(cold),
            summary(warm),
            difference / scale
        );
    }
    Ok(())
}
