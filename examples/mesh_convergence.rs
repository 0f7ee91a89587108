//! # Mesh convergence of Examples 1 and 2 against bar theory
//!
//! ```text
//! cargo run --release --example mesh_convergence [-- --out DIR] [--impact ...] [--mass ...] [--refine RMAX]
//! ```
//!
//! Runs Example 1 (two rods, mu = 0.1, trapezoidal rule) and Example 2
//! (the plate on a rigid wall, mu = 0) on the paper's mesh and refined
//! R = 2, 4, ... up to RMAX (default 4) times in each direction with
//! dt / R (the paper's Courant number; `contact2d::paper::rod_impact_refined`
//! and `oblique_plate_refined`), with the scheme the options choose (the
//! paper's by default), and prints per R what `docs/validation.md`
//! tabulates: for Example 1 the mean contact stress over [0, 2 L2/c0], the
//! first release (all pairs open) and the time the total contact force
//! falls below half of bar theory's plateau; for Example 2 the mean
//! contact pressure over [0, 2H/c] and the rebound velocity.
//!
//! Figures, in `out/mesh_convergence/`: `rods_contact_stress` (the mean
//! contact stress of the face, total normal force over the face area,
//! against time, per R, with bar theory) and `plate_contact_pressure`
//! (Example 2's mean pressure, total normal force and impulses over the
//! bottom area, per R, with bar theory's 1000 Pa until 2H/c). R = 8 takes
//! a few minutes for Example 1.

mod common;

use std::error::Error;

use common::model::Options;
use common::plot::{line_chart, LineChart, LineStyle, Series};
use contact2d::output::Progress;
use contact2d::paper::{self, plate, rods};
use contact2d::prelude::*;

/// A curve of (time, value) and the run's summary numbers.
type Run<const N: usize> = Result<(Vec<(f64, f64)>, [f64; N]), Box<dyn Error>>;

fn main() -> std::process::ExitCode {
    common::model::exit_code(run())
}

/// Example 1 with Poisson's ratio `nu` (the paper's 0.3, or 0: no lateral
/// coupling, the rods are then exactly one-dimensional bars), refined `r`
/// times, frictionless when `nu = 0`.
fn rods(
    nu: f64,
    r: usize,
) -> Result<contact2d::problem::DynamicContactProblemBuilder, Box<dyn Error>> {
    if nu == rods::POISSONS_RATIO {
        return Ok(paper::rod_impact_refined(KimKwak::trapezoidal(), r)?);
    }
    let h = rods::ELEMENT_SIZE / r as f64;
    let (n1, n2, ny) = (
        rods::ELEMENTS_1.0 * r,
        rods::ELEMENTS_2.0 * r,
        rods::ELEMENTS_1.1 * r,
    );
    let dy = rods::WIDTH / ny as f64;
    let rod1 = Mesh::structured(n1, ny, |i, j| [(i as f64 - n1 as f64) * h, j as f64 * dy])?;
    let rod2 = Mesh::structured(n2, ny, |i, j| [i as f64 * h, j as f64 * dy])?;
    let steel = Material::plane_stress(
        Isotropic {
            youngs_modulus: rods::YOUNGS_MODULUS,
            poissons_ratio: nu,
            density: rods::DENSITY,
        },
        rods::THICKNESS,
    )?;
    let pairs = rod1
        .edge_nodes(Edge::Right)?
        .into_iter()
        .zip(rod2.edge_nodes(Edge::Left)?)
        .collect();
    let mut builder = DynamicContactProblem::builder();
    let a = builder
        .add_body(Body::new(rod1, steel).with_initial_velocity([rods::INITIAL_VELOCITY, 0.0]));
    let b = builder.add_body(Body::new(rod2, steel));
    // One element crossed per step at the bar speed, as the paper's dt.
    let c = (rods::YOUNGS_MODULUS / ((1.0 - nu * nu) * rods::DENSITY)).sqrt();
    Ok(builder
        .node_to_node(a, b, pairs, [-1.0, 0.0], 0.0)
        .with_time_step(h / c))
}

/// Example 1 refined `r` times: (times, mean face stress) and the summary
/// numbers (mean stress over the plateau, first release, half unloaded).
fn rods_run(options: &Options, nu: f64, r: usize) -> Run<3> {
    let builder = rods(nu, r)?;
    let mut simulation = options.apply(builder)?.build()?;
    let area = rods::WIDTH * rods::THICKNESS;
    let release = rods::bar_theory_release();
    let half = 0.5 * rods::bar_theory_stress() * area;
    let (mut curve, mut plateau_impulse) = (vec![(0.0, 0.0)], 0.0);
    let (mut first_release, mut half_unloaded) = (f64::NAN, f64::NAN);
    // To 60 us: past the release, before the faces separate. Long runs
    // (R = 8 takes minutes) report their progress on stderr.
    let mut progress = Progress::new(60e-6).with_interval(std::time::Duration::from_secs(5));
    simulation.run_until(60e-6, |s| {
        if let Some(report) = progress.update(s) {
            eprintln!("Example 1, R = {r}: {report}");
        }
        let step = s.last_step();
        let (t, dt) = (s.time(), s.time_step());
        let force: f64 = step.contact.normal_force.iter().sum();
        let phi: f64 = step.normal_impulse.iter().sum();
        // The impulses act at the step's start; drawn as a force over it.
        curve.push((t * 1e6, (force + phi / dt) / area * 1e-6));
        let overlap = (t.min(release) - (t - dt)).max(0.0);
        plateau_impulse += (force * overlap + phi * overlap / dt) / area;
        let open = step.contact.status.iter().all(|&p| p == PairStatus::Open);
        if first_release.is_nan() && open {
            first_release = t - dt;
        }
        if half_unloaded.is_nan() && t - dt > 20e-6 && force < half {
            half_unloaded = t - dt;
        }
    })?;
    Ok((
        curve,
        [plateau_impulse / release, first_release, half_unloaded],
    ))
}

/// Example 2 (mu = 0) refined `r` times: (times, mean pressure) and the
/// summary numbers (mean pressure over [0, 2H/c], rebound velocity).
fn plate_run(options: &Options, r: usize) -> Run<2> {
    let builder = paper::oblique_plate_refined(0.0, r)?;
    let mut simulation = options.apply(builder)?.build()?;
    let mass = simulation.momentum()[0] / plate::INITIAL_VELOCITY[0];
    let area = plate::WIDTH * plate::THICKNESS;
    let (mut curve, mut impulse) = (vec![(0.0, 0.0)], 0.0);
    let t_end = plate::STEPS as f64 * plate::TIME_STEP;
    let mut progress = Progress::new(t_end).with_interval(std::time::Duration::from_secs(5));
    simulation.run_until(t_end, |s| {
        if let Some(report) = progress.update(s) {
            eprintln!("Example 2, R = {r}: {report}");
        }
        let step = s.last_step();
        let force: f64 = step.contact.normal_force.iter().sum();
        let phi: f64 = step.normal_impulse.iter().sum();
        curve.push((s.time(), (force + phi / s.time_step()) / area));
        if s.time() <= 0.08 + 1e-9 {
            impulse += force * s.time_step() + phi;
        }
    })?;
    let pressure = impulse / (0.08 * area);
    Ok((curve, [pressure, simulation.momentum()[1] / mass]))
}

fn run() -> Result<(), Box<dyn Error>> {
    let options = Options::from_args()?;
    if options.mesh_refinement != options.time_refinement {
        return Err(
            "mesh_convergence refines the mesh and the time step together: use --refine RMAX"
                .into(),
        );
    }
    // `--refine RMAX` is the finest level here (default 4).
    let finest = if options.mesh_refinement > 1 {
        options.mesh_refinement
    } else {
        4
    };
    let levels: Vec<usize> = std::iter::successors(Some(1), |r| Some(2 * r))
        .take_while(|&r| r <= finest)
        .collect();
    let root = options.root.join("mesh_convergence");
    std::fs::create_dir_all(&root)?;
    println!(
        "Mesh convergence of Examples 1 and 2 (R x the elements, dt / R); {}",
        options.scheme()
    );
    let style = |k: usize| [LineStyle::Dotted, LineStyle::Dashed, LineStyle::Solid][k.min(2)];

    let theory = (rods::bar_theory_stress(), rods::bar_theory_release());
    println!(
        "Example 1 (bar theory: {:.3} MPa, release {:.2} us)",
        theory.0 * 1e-6,
        theory.1 * 1e6
    );
    let mut curves = vec![];
    for &r in &levels {
        let (curve, [stress, release, half]) = rods_run(&options, rods::POISSONS_RATIO, r)?;
        let error = |x: f64, reference: f64| 100.0 * (x - reference) / reference;
        println!(
            "  R = {r}: mean stress {:.3} MPa ({:+.2} %), first release {:.2} us ({:+.1} %), half unloaded {:.2} us ({:+.1} %)",
            stress * 1e-6,
            error(stress, theory.0),
            release * 1e6,
            error(release, theory.1),
            half * 1e6,
            error(half, theory.1)
        );
        curves.push((format!("R = {r}"), curve));
    }
    let bar = vec![
        (0.0, theory.0 * 1e-6),
        (theory.1 * 1e6, theory.0 * 1e-6),
        (theory.1 * 1e6, 0.0),
        (60.0, 0.0),
    ];
    line_chart(
        &root.join("rods_contact_stress"),
        &LineChart {
            labels: [
                "Example 1: mean contact stress of the face (total normal force / area), refined R times",
                "time (us)",
                "mean contact stress (MPa)",
            ],
            series: curves
                .iter()
                .enumerate()
                .map(|(k, (name, points))| Series::new(name, points.clone(), style(k)))
                .chain([Series::new("bar theory", bar, LineStyle::Solid)])
                .collect(),
        },
    )?;

    // With nu = 0 (and mu = 0) nothing couples the directions: the rods
    // are one-dimensional bars, and bar theory is the continuum limit.
    println!("Example 1 with nu = 0 and mu = 0 (exactly one-dimensional rods):");
    for &r in &levels {
        let (_, [stress, release, half]) = rods_run(&options, 0.0, r)?;
        let error = |x: f64, reference: f64| 100.0 * (x - reference) / reference;
        println!(
            "  R = {r}: mean stress {:.3} MPa ({:+.2} %), first release {:.2} us ({:+.1} %), half unloaded {:.2} us ({:+.1} %)",
            stress * 1e-6,
            error(stress, theory.0),
            release * 1e6,
            error(release, theory.1),
            half * 1e6,
            error(half, theory.1)
        );
    }

    println!("Example 2, mu = 0 (bar theory: 1000 Pa over [0, 2H/c = 0.08 s], rebound 0.1 m/s)");
    let mut curves = vec![];
    for &r in &levels {
        let (curve, [pressure, rebound]) = plate_run(&options, r)?;
        println!(
            "  R = {r}: mean pressure {pressure:.1} Pa ({:+.2} %), rebound {rebound:.4} m/s ({:+.1} %)",
            0.1 * (pressure - 1000.0),
            100.0 * (rebound - 0.1) / 0.1
        );
        curves.push((format!("R = {r}"), curve));
    }
    let bar = vec![(0.0, 1000.0), (0.08, 1000.0), (0.08, 0.0), (0.2, 0.0)];
    line_chart(
        &root.join("plate_contact_pressure"),
        &LineChart {
            labels: [
                "Example 2 (mu = 0): mean contact pressure (total normal force / area), refined R times",
                "time (s)",
                "mean contact pressure (Pa)",
            ],
            series: curves
                .iter()
                .enumerate()
                .map(|(k, (name, points))| Series::new(name, points.clone(), style(k)))
                .chain([Series::new("bar theory", bar, LineStyle::Solid)])
                .collect(),
        },
    )?;
    println!("figures in {}", root.display());
    Ok(())
}
