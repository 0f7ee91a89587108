//! # Example 2 of Kim & Kwak (1996): oblique impact of a plate on a rigid wall
//!
//! ```text
//! cargo run --release --example oblique_plate [-- --out DIR] [--impact paper|none|complementarity] [--mass consistent|lumped|redistributed] [--damping a,b] [--refine R] [--refine-mesh R] [--refine-time R]
//! ```
//!
//! `--refine R` runs the mesh-convergence study of `docs/validation.md`:
//! R times the elements in each direction and dt / R (the paper's Courant
//! number; `contact2d::paper::oblique_plate_refined`); `--refine-mesh R`
//! and `--refine-time R` refine only the mesh or only the time step.
//! Without them the run is the paper's, bit for bit.
//!
//! ## The model
//!
//! A soft plate, 8 cm x 4 cm x 1 cm (plane stress, E = 1e4 Pa, nu = 0,
//! rho = 1e4 kg/m^3, so the wave speed is c = 1 m/s), meshed with 16 x 8
//! square Q4 elements, falls obliquely at (0.1, -0.1) m/s onto the rigid
//! wall y = 0, which its bottom edge touches at t = 0. The 17 bottom nodes
//! are node-to-wall contact pairs (numbered left to right); point A is the
//! bottom-centre node (0.04, 0). Trapezoidal rule, dt = dx / c = 5 ms, 40
//! steps to 0.2 s; three runs with mu = 0, 0.1 and 0.4. The set-up is
//! `contact2d::paper::oblique_plate(mu)`.
//!
//! ## The physics, and what to expect
//!
//! With mu = 0 and nu = 0 nothing acts horizontally and nothing couples the
//! directions: every node moves horizontally by exactly 0.1 t, and the
//! vertical motion is that of a bar of height H = 0.04 m hitting a wall at
//! 0.1 m/s. Bar theory gives a contact pressure rho c v = 1000 Pa for
//! 2 H / c = 0.08 s, then separation with the velocity reversed. The
//! literal scheme's first impact step is perfectly inelastic at the bottom
//! row, so the rebound is a few per cent slower (about 0.092 m/s).
//!
//! With friction the bottom is held back: U_x(A) is smaller the larger mu,
//! the plate tilts (more with larger mu, the paper's Fig. 9) and, with
//! mu = 0.4, parts of the contact stick while others slip (Fig. 10). Point A
//! still separates near t = 0.08 s, when the wave reflected from the top
//! arrives; the friction work stored as elastic energy comes back as
//! kinetic energy, so larger mu gives a larger rebound (Fig. 8).
//!
//! ## What it writes
//!
//! `out/oblique_plate/mu<mu>/`: `history.csv`, `pairs.csv`, `probes.csv`
//! (probe `A`), `plate.pvd` (every step); and in `out/oblique_plate/`:
//! `ux_A` and `uy_A` (Figs. 7 and 8), `deformed_t0.05` (Fig. 9, the three
//! mu at t = 0.05 s on one scale) and `snapshots_mu0.4` (Fig. 10), each as
//! SVG and PNG.

mod common;

use std::error::Error;
use std::time::Instant;

use common::model::{energy_imbalance, floor_panel, Options};
use common::plot::{line_chart, mesh_panels, LineChart, LineStyle, MeshFigure, MeshPanel, Series};
use contact2d::output::{Probe, Recorder, VtkOutput};
use contact2d::paper::{self, plate};
use contact2d::prelude::*;

/// Times of the deformed-shape figures.
const SHAPE_TIME: f64 = 0.05;
const SNAPSHOT_TIMES: [f64; 6] = [0.0, 0.02, 0.04, 0.06, 0.08, 0.12];

/// A deformed shape kept for the figures.
struct Snapshot {
    time: f64,
    panel: MeshPanel,
}

fn main() -> std::process::ExitCode {
    common::model::exit_code(run())
}

fn run() -> Result<(), Box<dyn Error>> {
    let options = Options::from_args()?;
    let root = options.root.join("oblique_plate");
    let t_end = plate::STEPS as f64 * plate::TIME_STEP;
    let refinement = options.mesh_refinement;
    // Point A, the bottom-centre node, is node (and pair) 8 R.
    let point_a = plate::POINT_A * refinement;
    let dt = options.time_step(plate::TIME_STEP);
    let mut ux_curves = vec![];
    let mut uy_curves = vec![];
    let mut shapes = vec![];
    let mut snapshots_last = vec![];

    for mu in plate::FRICTIONS {
        let run = format!("mu{mu:.1}");
        let directory = root.join(&run);
        let builder = paper::oblique_plate_refined(mu, refinement)?.with_time_step(dt);
        let mut simulation = options.apply(builder)?.build()?;
        let mass = simulation.momentum()[0] / plate::INITIAL_VELOCITY[0];
        let mut recorder = Recorder::new(
            &directory,
            &simulation,
            vec![Probe::new("A", plate::BODY, point_a)],
        )?
        .with_vtk(VtkOutput::named("plate"))?;

        let mut ux = vec![];
        let mut uy = vec![];
        let mut snapshots: Vec<Snapshot> = vec![];
        let mut contact_of_a = (None, None);
        let mut worst_residual: f64 = 0.0;
        let mut pivots = 0;
        let mut output_time = std::time::Duration::ZERO;
        // The contact impulse over [0, 2H/c] (bar theory: 1000 Pa over
        // 0.08 s) and the largest energy gain of one step.
        let mut pressure_impulse = 0.0;
        let mut largest_gain = f64::NEG_INFINITY;
        let mut last_total = simulation.initial_energy();
        let mut progress = options.progress(t_end);
        let mut observe = |s: &Simulation| {
            common::model::report(&mut progress, "oblique_plate", s);
            if s.step_count() > 0 {
                let step = s.last_step();
                if s.time() <= 0.08 + 1e-9 {
                    let force: f64 = step.contact.normal_force.iter().sum();
                    let impulse: f64 = step.normal_impulse.iter().sum();
                    pressure_impulse += force * s.time_step() + impulse;
                }
                let total = s.energies().total();
                largest_gain = largest_gain.max((total - last_total) / s.initial_energy());
                last_total = total;
            }
            let writing = Instant::now();
            recorder.record(s);
            output_time += writing.elapsed();
            let a = s.node_displacement(plate::BODY, point_a).expect("A exists");
            ux.push((s.time(), a[0] * 1e3));
            uy.push((s.time(), a[1] * 1e3));
            let a_in_contact = s.last_step().contact.status[point_a] != PairStatus::Open;
            if a_in_contact && contact_of_a.0.is_none() {
                contact_of_a.0 = Some(s.time() - s.time_step());
            }
            if !a_in_contact && contact_of_a.0.is_some() && contact_of_a.1.is_none() {
                contact_of_a.1 = Some(s.time() - s.time_step());
            }
            worst_residual = worst_residual.max(s.last_step().lcp_residual);
            pivots += s.last_step().lcp_pivots;
            let wanted = SNAPSHOT_TIMES.iter().chain([&SHAPE_TIME]);
            if wanted.clone().any(|&t| (s.time() - t).abs() < 1e-9) {
                let mut panel = floor_panel(s, String::new());
                // Pair j is bottom node j, so A's mark is that of its pair.
                panel.nodes[point_a].label = "A";
                snapshots.push(Snapshot {
                    time: s.time(),
                    panel,
                });
            }
        };
        // The clock starts before the first write, so that it spans every
        // interval counted in `output_time`.
        let started = Instant::now();
        observe(&simulation);
        simulation.run_until(t_end, &mut observe)?;
        let wall_time = started.elapsed() - output_time;
        recorder.finish()?;

        // The summary for this mu.
        let a = simulation
            .node_displacement(plate::BODY, point_a)
            .expect("A exists");
        // The rebound: vertical momentum over mass (the mass: initial
        // momentum over initial velocity).
        let rebound = simulation.momentum()[1] / mass;
        println!(
            "Example 2 of Kim & Kwak (1996): an elastic plate (8 x 4 cm) falling obliquely at (0.1, -0.1) m/s on a rigid wall, mu = {mu}"
        );
        println!(
            "  point A: contact from {} to {}  (bar theory: separation at 0.080 s)",
            fmt_time(contact_of_a.0),
            fmt_time(contact_of_a.1)
        );
        println!(
            "  U_x(A) at t = {t_end} s: {:.4} mm (rigid sliding without friction: {:.4} mm); U_y(A): {:.4} mm",
            a[0] * 1e3,
            0.1 * t_end * 1e3,
            a[1] * 1e3
        );
        println!("  {}", options.scheme());
        if !options.unrefined() {
            println!("  {}", options.resolution());
        }
        println!("  rebound velocity (momentum / mass): {rebound:.4} m/s (continuum without friction: 0.1000)");
        println!(
            "  mean contact pressure over [0, 2H/c = 0.08 s]: {:.1} Pa (bar theory 1000 Pa); largest energy gain of one step {largest_gain:.2e} of the initial energy",
            pressure_impulse / (0.08 * plate::WIDTH * plate::THICKNESS)
        );
        println!(
            "  energy: initial {:.4e} J, final kinetic {:.4e} J, elastic {:.4e} J, contact work {:.4e} J, impulses {:.4e} J",
            simulation.initial_energy(),
            simulation.energies().kinetic,
            simulation.energies().elastic,
            simulation.energies().contact_work,
            simulation.energies().impulse_energy_change,
        );
        println!(
            "  energy balance error {:.1e} of the initial energy (kinetic + elastic - initial - works, over initial)",
            energy_imbalance(&simulation)
        );
        println!(
            "  {} steps in {:.2} ms (writing results took {:.1} ms more), {} Lemke pivots, largest LCP residual {:.1e}",
            simulation.step_count(),
            wall_time.as_secs_f64() * 1e3,
            output_time.as_secs_f64() * 1e3,
            pivots,
            worst_residual
        );

        let style = if mu == 0.0 {
            LineStyle::Solid
        } else if mu < 0.2 {
            LineStyle::Dashed
        } else {
            LineStyle::LineAndMarkers
        };
        let name = format!("mu = {mu}");
        ux_curves.push((name.clone(), ux, style));
        uy_curves.push((name.clone(), uy, style));
        for s in snapshots
            .iter()
            .filter(|s| (s.time - SHAPE_TIME).abs() < 1e-9)
        {
            let mut panel = s.panel.clone();
            panel.title = format!("mu = {mu}");
            shapes.push(panel);
        }
        if mu == 0.4 {
            snapshots_last = snapshots
                .into_iter()
                .filter(|s| SNAPSHOT_TIMES.iter().any(|&t| (s.time - t).abs() < 1e-9))
                .map(|mut s| {
                    s.panel.title = format!("t = {:.2} s", s.time);
                    s.panel
                })
                .collect();
        }
    }

    // Figures 7 and 8: displacements of point A, with the exact mu = 0
    // answers: every node slides at 0.1 m/s, and the bottom of a bar that
    // hits the wall at 0.1 m/s rests on it for 2 H / c = 0.08 s and then
    // leaves at 0.1 m/s (the literal scheme's rebound is slower, see above).
    let times = (0..=plate::STEPS * options.time_refinement).map(|i| i as f64 * dt);
    let sliding: Vec<_> = times.clone().map(|t| (t, 0.1 * t * 1e3)).collect();
    let rebound = |t: f64| 0.1 * (t - 0.08).max(0.0) * 1e3;
    let bar: Vec<_> = times.map(|t| (t, rebound(t))).collect();
    let ux_reference = Series::new("mu = 0, exact: 0.1 t", sliding, LineStyle::Dotted);
    let uy_reference = Series::new("mu = 0, bar theory", bar, LineStyle::Dotted);
    for (stem, title, label, curves, reference) in [
        (
            "ux_A",
            "Horizontal displacement U_x of point A (exact for mu = 0: rigid sliding)",
            "U_x(A) (mm)",
            &ux_curves,
            ux_reference,
        ),
        (
            "uy_A",
            "Vertical displacement U_y of point A (bar theory: at rest until 2H/c, then 0.1 m/s)",
            "U_y(A) (mm)",
            &uy_curves,
            uy_reference,
        ),
    ] {
        line_chart(
            &root.join(stem),
            &LineChart {
                labels: [title, "time (s)", label],
                series: curves
                    .iter()
                    .map(|(name, points, style)| Series::new(name, points.clone(), *style))
                    .chain([reference])
                    .collect(),
            },
        )?;
    }
    // Figure 9: deformed shapes at t = 0.05 s, one scale.
    mesh_panels(
        &root.join("deformed_t0.05"),
        &MeshFigure {
            labels: [
                "Deformed shape at t = 0.05 s (true scale; A: the bottom-centre node)",
                "x (m)",
                "y (m)",
                "von Mises stress (Pa)",
            ],
            panels: shapes,
            columns: 3,
        },
    )?;
    // Figure 10: snapshots for mu = 0.4.
    mesh_panels(
        &root.join("snapshots_mu0.4"),
        &MeshFigure {
            labels: [
                "Transient response for mu = 0.4 (true scale; A: the bottom-centre node)",
                "x (m)",
                "y (m)",
                "von Mises stress (Pa)",
            ],
            panels: snapshots_last,
            columns: 3,
        },
    )?;
    println!("figures in {}", root.display());
    Ok(())
}

fn fmt_time(t: Option<f64>) -> String {
    t.map_or("never".into(), |t| format!("{t:.3} s"))
}
