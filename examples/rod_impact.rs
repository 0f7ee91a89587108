//! # Example 1 of Kim & Kwak (1996): longitudinal impact of two elastic rods
//!
//! ```text
//! cargo run --release --example rod_impact [-- --out DIR] [--impact paper|none|complementarity] [--mass consistent|lumped|redistributed] [--damping a,b] [--refine R] [--refine-mesh R] [--refine-time R]
//! ```
//!
//! `--refine R` runs the mesh-convergence study of `docs/validation.md`:
//! R times the elements in each direction and dt / R (the paper's Courant
//! number; `contact2d::paper::rod_impact_refined`); `--refine-mesh R` and
//! `--refine-time R` refine only the mesh or only the time step. Without
//! them the run is the paper's, bit for bit.
//!
//! ## The model
//!
//! Two steel rods, 0.02 m wide and 1 mm thick (plane stress, E = 205.8 GPa,
//! nu = 0.3, rho = 7850 kg/m^3), lie on the x axis: rod 1 (0.2 m long, body
//! 0) on `[-0.2, 0]` moving at +1 m/s, rod 2 (0.1 m, body 1) on `[0, 0.1]`
//! at rest. Both are meshed with square Q4 elements of side h = 0.1/30 m
//! (60 x 6 and 30 x 6). Their faces at x = 0 touch with zero gap: the 7
//! coincident node pairs are node-to-node contact pairs with the outward
//! normal of rod 2, n = (-1, 0), and Coulomb friction mu = 0.1. The time
//! step is the paper's dt = h / c = 0.621 us (c = sqrt(E / ((1 - nu^2) rho)),
//! the plane-stress wave speed), 242 steps to t = 150 us. The whole set-up
//! is `contact2d::paper::rod_impact`, which the tests and benchmarks use too.
//!
//! Two runs: the trapezoidal rule (gamma, beta) = (0.5, 0.25), no numerical
//! damping ("undamped"), and (0.6, 0.3025), slight damping ("damped").
//!
//! ## The physics, and what to expect
//!
//! Bar theory (one-dimensional, no friction) predicts a contact stress
//! rho c0 v0 / 2 = 20.10 MPa (c0 = sqrt(E / rho) = 5120 m/s) until the
//! unloading wave reflected at the free end of the short rod returns to the
//! interface at 2 L2 / c0 = 39.06 us. Then the interface carries no stress,
//! the faces move together until 4 L2 / c0 = 78.12 us and separate for good.
//! The exact bar solution is computed here by the method of characteristics
//! (`contact2d::reference::two_bars`) and drawn over the finite-element
//! result.
//!
//! The 2D model oscillates about the plateau (the mesh cannot carry the
//! sharp wave front; the damped run smooths it), the stress at the edge
//! node is noisier than at the centre, and, as the paper notes, "the first
//! release comes a little later and the second impact a little earlier"
//! than bar theory: the literal scheme's first impact step is perfectly
//! inelastic at the contact row. The status map (the paper's Fig. 5) shows
//! the pairs sticking during most of the contact, slipping near release.
//!
//! ## What it writes
//!
//! `out/rod_impact/<run>/`: `history.csv`, `pairs.csv`, `probes.csv`
//! (probes `b2_centre` and `b2_edge`: rod 2's face nodes at y = 0.01 and
//! y = 0), a ParaView series `rods.pvd` (every 4th step), and the figures
//! `contact_stress.{svg,png}` (Figs. 3 and 4) and `status_map.{svg,png}`
//! (Fig. 5).

mod common;

use std::error::Error;
use std::time::Instant;

use common::model::{energy_imbalance, Options};
use common::plot::{line_chart, status_map, LineChart, LineStyle, Series, StatusMap};
use contact2d::output::{Probe, Recorder, VtkOutput};
use contact2d::paper::{self, rods};
use contact2d::prelude::*;
use contact2d::reference::{two_bars, Bar, TwoBarImpactFacts};

/// Pair 0 is the face node at y = 0 (the edge), pair 3 the one at y = 0.01
/// (the centre line), on the paper's mesh; pair `3 R` on a mesh refined R
/// times.
const EDGE_PAIR: usize = 0;
const CENTRE_PAIR: usize = 3;

fn main() -> std::process::ExitCode {
    common::model::exit_code(run())
}

fn run() -> Result<(), Box<dyn Error>> {
    let options = Options::from_args()?;
    let root = options.root.join("rod_impact");
    let refinement = options.mesh_refinement;
    let centre_pair = CENTRE_PAIR * refinement;
    let dt = options.time_step(rods::TIME_STEP);
    let runs = [
        ("undamped", KimKwak::trapezoidal()),
        (
            "damped",
            KimKwak::new(rods::DAMPED_BETA, rods::DAMPED_GAMMA)?,
        ),
    ];

    // The exact bar solution (60 characteristic cells in rod 1, 30 in rod 2:
    // the same resolution as the mesh, and exact at every sample time).
    let long = Bar::new(
        rods::LENGTH_1,
        rods::YOUNGS_MODULUS,
        rods::DENSITY,
        rods::INITIAL_VELOCITY,
    )?;
    let short = Bar::new(rods::LENGTH_2, rods::YOUNGS_MODULUS, rods::DENSITY, 0.0)?;
    let facts = TwoBarImpactFacts::of(&long, &short).ok_or("bar theory applies to these rods")?;
    let t_end = rods::STEPS as f64 * rods::TIME_STEP;
    let bar = two_bars(&long, &short, rods::ELEMENTS_1.0, t_end)?;

    for (run, integrator) in runs {
        let directory = root.join(run);
        let builder = paper::rod_impact_refined(integrator, refinement)?.with_time_step(dt);
        let mut simulation = options.apply(builder)?.build()?;

        // Rod 2's (body 1) face node (0, j) is the partner of pair j.
        let rod2 = simulation.bodies()[1].mesh();
        let face_node = |j| {
            rod2.structured_node(0, j)
                .ok_or("rod 2 is a structured mesh")
        };
        let probes = vec![
            Probe::new("b2_centre", rods::ROD_2, face_node(centre_pair)?),
            Probe::new("b2_edge", rods::ROD_2, face_node(EDGE_PAIR)?),
        ];
        let mut recorder = Recorder::new(&directory, &simulation, probes)?
            .with_vtk(VtkOutput::named("rods").with_step_interval(4 * options.time_refinement))?;
        recorder.record(&simulation);

        // What the figures and the summary need, collected per step.
        let face_height = rods::WIDTH / (rods::ELEMENTS_1.1 * refinement) as f64;
        let area = rods::WIDTH * rods::THICKNESS;
        let mut times = vec![];
        let mut centre_stress = vec![];
        let mut edge_stress = vec![];
        let mut statuses = vec![];
        let mut plateau_impulse = 0.0;
        let mut first_release = None;
        // The middle of the unloading: the total contact force falls below
        // half of bar theory's plateau (after the first 20 us, which the
        // force takes to build up and settle).
        let half_plateau = 0.5 * facts.contact_stress * area;
        let mut half_unloaded = None;
        let mut gap_opening = None;
        let mut separation = None;
        let mut previous_gap = 0.0;
        let mut reclosure = None;
        let mut worst_residual: f64 = 0.0;
        let mut pivots = 0;
        let opening_threshold = 1e-3 * rods::INITIAL_VELOCITY * dt;
        let mut output_time = std::time::Duration::ZERO;

        let started = Instant::now();
        let mut progress = options.progress(t_end);
        simulation.run_until(t_end, |s| {
            common::model::report(&mut progress, "rod_impact", s);
            let writing = Instant::now();
            recorder.record(s);
            output_time += writing.elapsed();
            let step = s.last_step();
            let (t, dt) = (s.time(), s.time_step());
            let pn = &step.contact.normal_force;
            // Nodal contact stress: the centre node carries a face height of
            // h_y, the edge node half of it (nodal forces of a uniform pressure).
            times.push(t);
            centre_stress.push(pn[centre_pair] / (face_height * rods::THICKNESS));
            edge_stress.push(pn[EDGE_PAIR] / (0.5 * face_height * rods::THICKNESS));
            statuses.push(step.contact.status.clone());

            // Mean stress over the plateau [0, 2 L2 / c0]: forces over the
            // step plus the impact impulses applied at its start.
            let overlap = (t.min(facts.release_time) - (t - dt)).max(0.0);
            if overlap > 0.0 {
                let phi: f64 = step.normal_impulse.iter().sum();
                plateau_impulse += (pn.iter().sum::<f64>() * overlap + phi * overlap / dt) / area;
            }
            let in_contact = step.contact.status.iter().any(|&p| p != PairStatus::Open);
            if first_release.is_none() && !in_contact {
                first_release = Some(t - dt);
            }
            if half_unloaded.is_none() && t - dt > 20e-6 && pn.iter().sum::<f64>() < half_plateau {
                half_unloaded = Some(t - dt);
            }
            let opened = step.contact.gap.iter().any(|&g| g > opening_threshold);
            if gap_opening.is_none() && opened {
                gap_opening = Some(t - dt);
            }
            if gap_opening.is_some() && reclosure.is_none() && in_contact {
                reclosure = Some(t - dt);
            }
            // The faces separate for good when they move apart at more than
            // half the impact speed (before that they creep apart slowly).
            let gap = step.contact.gap[centre_pair];
            if separation.is_none() && (gap - previous_gap) / dt > 0.5 * rods::INITIAL_VELOCITY {
                separation = Some(t - dt);
            }
            previous_gap = gap;
            worst_residual = worst_residual.max(step.lcp_residual);
            pivots += step.lcp_pivots;
        })?;
        let wall_time = started.elapsed() - output_time;
        recorder.finish()?;

        // Figures 3 and 4: contact stress of rod 2 at the centre and at the edge.
        let micro = |t: f64| t * 1e6;
        let mega = |s: f64| s * 1e-6;
        let series = |values: &[f64]| -> Vec<(f64, f64)> {
            std::iter::once((0.0, 0.0))
                .chain(times.iter().zip(values).map(|(&t, &v)| (micro(t), mega(v))))
                .collect()
        };
        // Bar theory is piecewise constant over its characteristic steps.
        let bar_curve: Vec<(f64, f64)> = bar
            .times
            .windows(2)
            .zip(&bar.contact_pressure[1..])
            .flat_map(|(w, &p)| [(micro(w[0]), mega(p)), (micro(w[1]), mega(p))])
            .collect();
        let title = format!(
            "Normal contact stress of rod 2 (gamma = {}, beta = {})",
            integrator.gamma(),
            integrator.beta()
        );
        println!("  {}", options.scheme());
        if !options.unrefined() {
            println!("  {}", options.resolution());
        }
        line_chart(
            &directory.join("contact_stress"),
            &LineChart {
                labels: [&title, "time (us)", "normal contact stress (MPa)"],
                series: vec![
                    Series::new(
                        "centre, y = 0.01 m",
                        series(&centre_stress),
                        LineStyle::Solid,
                    ),
                    Series::new("edge, y = 0", series(&edge_stress), LineStyle::Dotted),
                    Series::new("bar theory", bar_curve, LineStyle::Dashed),
                ],
            },
        )?;
        // Figure 5: status of every contact pair over time.
        let pairs = simulation.contact().pairs().len();
        let map_title = format!("Contact status of the {pairs} face pairs ({run})");
        let map_axis = format!("contact pair (0: y = 0 ... {}: y = 0.02 m)", pairs - 1);
        let times_us: Vec<f64> = times.iter().map(|&t| micro(t)).collect();
        status_map(
            &directory.join("status_map"),
            &StatusMap {
                labels: [&map_title, "time (us)", &map_axis],
                start_time: 0.0,
                times: &times_us,
                status: &statuses,
            },
        )?;

        // The summary.
        let theory = facts.contact_stress;
        let plateau = plateau_impulse / facts.release_time;
        let damping = if integrator.gamma() == 0.5 {
            "no numerical damping"
        } else {
            "slight numerical damping"
        };
        println!(
            "Example 1 of Kim & Kwak (1996): two steel rods in longitudinal impact (0.2 m long at 1 m/s onto 0.1 m at rest), mu = {}, {damping} (gamma = {}, beta = {})",
            rods::FRICTION,
            integrator.gamma(),
            integrator.beta()
        );
        println!(
            "  mean contact stress over [0, 2 L2/c0]: {:.3} MPa   bar theory {:.3} MPa   ({:+.2} %)",
            plateau * 1e-6,
            theory * 1e-6,
            100.0 * (plateau - theory) / theory
        );
        let us = |t: Option<f64>| t.map_or("never".to_string(), |t| format!("{:.2} us", t * 1e6));
        println!(
            "  first release (all pairs open): {}   bar theory {:.2} us",
            us(first_release),
            facts.release_time * 1e6
        );
        println!(
            "  force below half the plateau:   {}   bar theory {:.2} us",
            us(half_unloaded),
            facts.release_time * 1e6
        );
        println!("  gap starts to grow:             {}", us(gap_opening));
        println!(
            "  faces separate (> v0/2 apart):  {}   bar theory {:.2} us",
            us(separation),
            facts.separation_time * 1e6
        );
        println!(
            "  contact closes again:           {}   bar theory: never",
            us(reclosure)
        );
        // With the trapezoidal rule the energy balance closes to round-off;
        // with gamma > 1/2 the difference is the integrator's dissipation.
        let balance = if integrator.gamma() == 0.5 {
            "balance error"
        } else {
            "numerical dissipation"
        };
        println!(
            "  energy: initial {:.6e} J, final kinetic {:.6e} J + elastic {:.6e} J; {balance} {:.1e} of the initial energy",
            simulation.initial_energy(),
            simulation.energies().kinetic,
            simulation.energies().elastic,
            energy_imbalance(&simulation)
        );
        let p = simulation.momentum();
        println!(
            "  momentum x: {:.12e} kg m/s (initial {:.12e})",
            p[0],
            rods::DENSITY * rods::LENGTH_1 * area
        );
        println!(
            "  {} steps in {:.1} ms ({:.1} us/step; writing results took {:.1} ms more), {} Lemke pivots, largest LCP residual {:.1e}",
            simulation.step_count(),
            wall_time.as_secs_f64() * 1e3,
            wall_time.as_secs_f64() * 1e6 / simulation.step_count() as f64,
            output_time.as_secs_f64() * 1e3,
            pivots,
            worst_residual
        );
        println!("  results in {}", directory.display());
    }
    Ok(())
}
