//! # How the cost of a contact step grows with the mesh
//!
//! ```text
//! cargo run --release --example scaling [-- MAX_REFINEMENT] [--surface R1,R2,..] [--mortar]
//! ```
//!
//! **Node-to-node pairs.** Example 2 (the oblique plate, mu = 0.4) refined `r` times in each
//! direction, `r = 1, 2, 4, ...` up to `MAX_REFINEMENT` (default 32: about
//! 2.6e5 DOFs; 64 gives about 1e6 DOFs and needs several GB of memory and
//! minutes; 0 skips this table), with the time step scaled with the element size
//! (`contact2d::paper::oblique_plate_refined`). For each size it prints:
//! DOFs and pairs, the set-up time (assembly, the two factorizations with
//! the contact DOFs ordered last, the contact operators), the median and
//! the mean time of a step over the contact phase (t from 0.01 to 0.07 s,
//! every bottom pair in contact), the same for a plain step of the plate in
//! free flight (no pair), their ratio, Lemke pivots per step and the peak
//! memory of the process so far.
//!
//! **Surface contact.** With `--surface 3,6,12` (refinements; none by
//! default): a block sliding on a longer block with non-matching meshes
//! (`examples/common/sliding.rs`: about `1090 r^2` DOFs and `32 r + 1`
//! slave nodes, so `r = 3` is 1e4 DOFs and `r = 30` about 1e6 DOFs with
//! 961 slave nodes), node-to-segment (or mortar with `--mortar`), over
//! `SURFACE_STEPS` steps of sliding contact (default 30, after
//! `SURFACE_SETTLE` steps of settling, default 10: at `r = 30` ten steps are
//! a third of a millisecond, before the block has felt its own weight, so
//! give it about `3 r` there). For each size: the mean contact step, the mean plain step
//! of the same two blocks without the pair, their ratio, and the contact
//! search and row update (`ContactSet::update`, timed on a copy of the
//! contact set fed the same displacements) as a fraction of the plain step;
//! also the pairs in contact, the pairs whose rows changed, the steps
//! that rebuilt the operators, and the Lemke pivots and dense
//! factorizations (LCP bases and impulse system, `StepOutcome::factorizations`)
//! per step.
//!
//! The output is Markdown tables, ready for `docs/performance.md`. Take
//! the ratios, not the times, from them: the machine is shared.

use std::time::Instant;

use contact2d::paper::{self, plate};
use contact2d::prelude::*;

#[path = "common/sliding.rs"]
mod sliding;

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
        .with_time_step(plate::TIME_STEP / refinement as f64)
        .build()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut max: usize = 32;
    let mut surface: Vec<usize> = Vec::new();
    let mut method = SurfaceMethod::NodeToSegment;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--surface" => {
                let list = args.next().ok_or("--surface needs a list like 3,6,12")?;
                surface = list
                    .split(',')
                    .map(|x| x.trim().parse())
                    .collect::<Result<_, _>>()
                    .map_err(|_| {
                        format!("--surface takes refinements like 3,6,12, got {list:?}")
                    })?;
            }
            "--mortar" => method = SurfaceMethod::Mortar,
            _ => {
                max = arg
                    .parse()
                    .map_err(|_| format!("MAX_REFINEMENT must be a number, got {arg:?}"))?
            }
        }
    }
    if max > 0 {
        node_to_node(max)?;
    }
    if !surface.is_empty() {
        let steps = match std::env::var("SURFACE_STEPS") {
            Ok(s) => s
                .parse()
                .map_err(|_| format!("SURFACE_STEPS must be a number, got {s:?}"))?,
            Err(_) => 30,
        };
        let settle = match std::env::var("SURFACE_SETTLE") {
            Ok(s) => s
                .parse()
                .map_err(|_| format!("SURFACE_SETTLE must be a number, got {s:?}"))?,
            Err(_) => 10,
        };
        surface_contact(&surface, method, settle, steps)?;
    }
    Ok(())
}

/// Mean time of `steps` steps after `settle` steps, and for each timed
/// step the time of `ContactSet::update` on a copy of the contact set
/// given the same displacement (zero without pairs); pairs in contact and
/// rows changed, summed, and the steps that rebuilt the operators.
struct SurfaceRun {
    step: f64,
    update: f64,
    in_contact: usize,
    changed: usize,
    rebuilt: usize,
    pivots: usize,
    factorizations: usize,
}

fn surface_run(
    simulation: &mut Simulation,
    settle: usize,
    steps: usize,
) -> Result<SurfaceRun, Error> {
    for _ in 0..settle {
        simulation.step()?;
    }
    let mut probe = simulation.contact().clone();
    let mut run = SurfaceRun {
        step: 0.0,
        update: 0.0,
        in_contact: 0,
        changed: 0,
        rebuilt: 0,
        pivots: 0,
        factorizations: 0,
    };
    for _ in 0..steps {
        if !probe.is_empty() {
            let started = Instant::now();
            probe.update(simulation.displacement());
            run.update += started.elapsed().as_secs_f64();
            run.changed += (0..probe.len()).filter(|&j| probe.row_changed(j)).count();
        }
        let started = Instant::now();
        let step = simulation.step()?;
        run.step += started.elapsed().as_secs_f64();
        run.in_contact += step
            .contact
            .status
            .iter()
            .filter(|s| **s != PairStatus::Open)
            .count();
        run.rebuilt += usize::from(step.operators_rebuilt);
        run.pivots += step.lcp_pivots;
        run.factorizations += step.factorizations;
    }
    let n = steps as f64;
    run.step /= n;
    run.update /= n;
    Ok(run)
}

fn surface_contact(
    refinements: &[usize],
    method: SurfaceMethod,
    settle: usize,
    steps: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    println!();
    println!(
        "Surface contact ({}), mean over {steps} steps of sliding after {settle} steps of settling:",
        method.name()
    );
    println!();
    println!("| r | DOFs | slave nodes | set-up (s) | in contact | rows changed per step | rebuilt | contact step (ms) | plain step (ms) | ratio | update / plain | pivots per step | factorizations per step | peak memory (MB) |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for &r in refinements {
        let started = Instant::now();
        let mut contact = sliding::sliding_blocks(r, method, true)?;
        let setup = started.elapsed().as_secs_f64();
        let dofs = contact.displacement().len();
        let pairs = contact.contact().len();
        let with = surface_run(&mut contact, settle, steps)?;
        drop(contact);
        let mut plain = sliding::sliding_blocks(r, method, false)?;
        let without = surface_run(&mut plain, settle, steps)?;
        drop(plain);
        let n = steps as f64;
        println!(
            "| {r} | {dofs} | {pairs} | {setup:.2} | {:.0} | {:.0} | {} of {steps} | {:.2} | {:.2} | {:.2} | {:.1} % | {:.1} | {:.2} | {} |",
            with.in_contact as f64 / n,
            with.changed as f64 / n,
            with.rebuilt,
            with.step * 1e3,
            without.step * 1e3,
            with.step / without.step,
            100.0 * with.update / without.step,
            with.pivots as f64 / n,
            with.factorizations as f64 / n,
            peak_memory_mb().map_or("-".into(), |m| format!("{m:.0}")),
        );
    }
    Ok(())
}

fn node_to_node(max: usize) -> Result<(), Box<dyn std::error::Error>> {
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
