//! # Example 3 of Kim & Kwak (1996): oblique impact of a plate with a round boundary
//!
//! ```text
//! cargo run --release --example round_plate [-- --out DIR]
//! ```
//!
//! ## The model
//!
//! A plate 0.1 m wide and 0.1 m high at its centre line, 1 cm thick (plane
//! stress, E = 1e7 Pa, nu = 0.25, rho = 1000 kg/m^3), whose bottom is a
//! circular arc of radius 0.25 m touching the rigid wall y = 0 at its
//! lowest point. The 8 x 8 Q4 mesh is mapped: node (i, j) at
//! x = -0.05 + 0.0125 i, y = (1 - j/8) y_arc(x) + (j/8) 0.1, so the 9 bottom
//! nodes (the paper's nodes 1 to 9, left to right; node 5 the lowest) are
//! equally spaced in x; they are the contact candidates, mu = 0.1. The
//! plate hits the wall at (3, -5) m/s. Trapezoidal rule, dt = 10 us, 300
//! steps to 3 ms. The set-up is `contact2d::paper::round_plate`.
//!
//! ## The physics, and what to expect
//!
//! Contact starts at node 5 and spreads outwards as the arc flattens
//! against the wall; the horizontal motion makes it spread unevenly. The
//! paper reports (for its differently meshed model) contact at node 5
//! first, then 6, 4, (7, 3), (8, 2), release at node 2 first, then 3, 8,
//! 4, 7, 5, 6; node 2 slipping throughout its contact. Kinetic energy turns
//! partly into elastic energy during compression and back during
//! restitution (Fig. 14); friction makes the body rotate (Fig. 15).
//!
//! ## What it writes
//!
//! `out/round_plate/mu0.1/`: `history.csv`, `pairs.csv`, `probes.csv`
//! (probes `node1` ... `node9`), `round.pvd` (every 5th step), and the
//! figures `normal_forces` and `tangential_forces` (Figs. 12 and 13, nodes
//! 2 to 8), `energies` (Fig. 14) and `shapes` (Fig. 15), as SVG and PNG.

mod common;

use std::error::Error;
use std::time::Instant;

use common::model::{energy_imbalance, floor_panel, Options};
use common::plot::{line_chart, mesh_panels, LineChart, LineStyle, MeshFigure, Series};
use contact2d::output::{Probe, Recorder, VtkOutput};
use contact2d::paper::{self, round};
use contact2d::prelude::*;

const SHAPE_TIMES_MS: [f64; 8] = [0.0, 0.4, 0.8, 1.2, 1.6, 2.0, 2.5, 3.0];
/// The paper's names of the contact nodes, left to right.
const NODE_NAMES: [&str; 9] = ["1", "2", "3", "4", "5", "6", "7", "8", "9"];

fn main() -> std::process::ExitCode {
    common::model::exit_code(run())
}

fn run() -> Result<(), Box<dyn Error>> {
    let options = Options::from_args()?.without_refinement("round_plate")?;
    let directory = options.root.join("round_plate").join("mu0.1");
    let mut simulation = options.apply(paper::round_plate()?)?.build()?;
    // The discrete model's mass: initial momentum over initial velocity.
    let mass = simulation.momentum()[0] / round::INITIAL_VELOCITY[0];
    let probes = (0..9)
        .map(|k| Probe::new(format!("node{}", k + 1), round::BODY, k))
        .collect();
    let mut recorder = Recorder::new(&directory, &simulation, probes)?
        .with_vtk(VtkOutput::named("round").with_step_interval(5))?;

    let mut normal: Vec<Vec<(f64, f64)>> = vec![vec![]; 9];
    let mut tangential: Vec<Vec<(f64, f64)>> = vec![vec![]; 9];
    let mut energies: [Vec<(f64, f64)>; 3] = Default::default();
    let mut first_contact = [None::<usize>; 9];
    let mut last_contact = [None::<usize>; 9];
    let mut slipped_throughout = [true; 9];
    let mut shapes = vec![];
    let mut worst_residual: f64 = 0.0;
    let mut pivots = 0;
    let mut output_time = std::time::Duration::ZERO;
    // The largest energy gain of one step (relative to the initial
    // energy) and the total of the previous step.
    let mut largest_gain = f64::NEG_INFINITY;
    let mut last_total = simulation.initial_energy();
    let mut progress = options.progress(round::STEPS as f64 * round::TIME_STEP);
    let mut observe = |s: &Simulation| {
        common::model::report(&mut progress, "round_plate", s);
        let total = s.energies().total();
        if s.step_count() > 0 {
            largest_gain = largest_gain.max((total - last_total) / s.initial_energy());
        }
        last_total = total;
        let writing = Instant::now();
        recorder.record(s);
        output_time += writing.elapsed();
        let t_ms = s.time() * 1e3;
        let c = &s.last_step().contact;
        for j in 0..9 {
            normal[j].push((t_ms, c.normal_force[j]));
            tangential[j].push((t_ms, c.tangential_force[j]));
            if c.status[j] != PairStatus::Open {
                first_contact[j].get_or_insert(s.step_count());
                last_contact[j] = Some(s.step_count());
                slipped_throughout[j] &= c.status[j] == PairStatus::Slip;
            }
        }
        let e = s.energies();
        energies[0].push((t_ms, e.kinetic));
        energies[1].push((t_ms, e.elastic));
        energies[2].push((t_ms, e.total()));
        worst_residual = worst_residual.max(s.last_step().lcp_residual);
        pivots += s.last_step().lcp_pivots;
        if SHAPE_TIMES_MS.iter().any(|&t| (t_ms - t).abs() < 1e-6) {
            let mut panel = floor_panel(s, format!("t = {t_ms:.1} ms"));
            // The first panel numbers the contact nodes as the summary does.
            if shapes.is_empty() {
                for (mark, label) in panel.nodes.iter_mut().zip(NODE_NAMES) {
                    mark.label = label;
                }
            }
            shapes.push(panel);
        }
    };
    // The clock starts before the first write, so that it spans every
    // interval counted in `output_time`.
    let started = Instant::now();
    observe(&simulation);
    simulation.run_until(round::STEPS as f64 * round::TIME_STEP, &mut observe)?;
    let wall_time = started.elapsed() - output_time;
    recorder.finish()?;

    // Figures 12 and 13: forces at nodes 2 to 8.
    let styles = [LineStyle::Solid, LineStyle::Dashed, LineStyle::Dotted];
    for (stem, title, label, data) in [
        (
            "normal_forces",
            "Contact normal force at nodes 2 to 8",
            "normal force Pn (N)",
            &normal,
        ),
        (
            "tangential_forces",
            "Contact tangential force at nodes 2 to 8",
            "tangential force Pt (N)",
            &tangential,
        ),
    ] {
        let names: Vec<String> = (2..=8).map(|k| format!("node {k}")).collect();
        line_chart(
            &directory.join(stem),
            &LineChart {
                labels: [title, "time (ms)", label],
                series: (1..=7)
                    .map(|j| Series::new(&names[j - 1], data[j].clone(), styles[(j - 1) % 3]))
                    .collect(),
            },
        )?;
    }
    // Figure 14: energies.
    line_chart(
        &directory.join("energies"),
        &LineChart {
            labels: [
                "Kinetic, elastic and total energy",
                "time (ms)",
                "energy (J)",
            ],
            series: vec![
                Series::new("kinetic", energies[0].clone(), LineStyle::Solid),
                Series::new("elastic", energies[1].clone(), LineStyle::Dashed),
                Series::new("kinetic + elastic", energies[2].clone(), LineStyle::Dotted),
            ],
        },
    )?;
    // Figure 15: a sequence of deformed shapes.
    mesh_panels(
        &directory.join("shapes"),
        &MeshFigure {
            labels: [
                "Transient response, mu = 0.1 (true scale; contact nodes 1-9 numbered at t = 0)",
                "x (m)",
                "y (m)",
                "von Mises stress (Pa)",
            ],
            panels: shapes,
            columns: 4,
        },
    )?;

    // The summary.
    let order = |steps: &[Option<usize>; 9], descending: bool| -> String {
        let mut nodes: Vec<(usize, usize)> = (0..9)
            .filter_map(|j| steps[j].map(|s| (s, j + 1)))
            .collect();
        nodes.sort();
        if descending {
            nodes.reverse();
        }
        let mut groups: Vec<(usize, Vec<usize>)> = vec![];
        for (step, node) in nodes {
            match groups.last_mut() {
                Some((s, g)) if *s == step => g.push(node),
                _ => groups.push((step, vec![node])),
            }
        }
        groups
            .iter()
            .map(|(_, g)| match g.as_slice() {
                [one] => one.to_string(),
                many => format!(
                    "({})",
                    many.iter()
                        .map(|n| n.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    // Release order: by the step after the last contact, earliest first.
    let release: [Option<usize>; 9] = last_contact.map(|s| s.map(|s| s + 1));
    println!(
        "Example 3 of Kim & Kwak (1996): an elastic plate with a round bottom (0.1 m wide, radius 0.25 m) hitting a rigid wall obliquely at (3, -5) m/s, mu = 0.1"
    );
    println!("  {}", options.scheme());
    println!(
        "  contact order (nodes 1-9): {}   (paper: 5, 6, 4, (7, 3), (8, 2))",
        order(&first_contact, false)
    );
    println!(
        "  release order:             {}   (paper: 2, 3, 8, 4, 7, 5, 6)",
        order(&release, false)
    );
    let never: Vec<String> = (0..9)
        .filter(|&j| first_contact[j].is_none())
        .map(|j| (j + 1).to_string())
        .collect();
    println!(
        "  never in contact: {}",
        if never.is_empty() {
            "none".into()
        } else {
            never.join(", ")
        }
    );
    let slip_only: Vec<String> = (0..9)
        .filter(|&j| first_contact[j].is_some() && slipped_throughout[j])
        .map(|j| (j + 1).to_string())
        .collect();
    println!(
        "  nodes slipping throughout their contact: {}   (paper: node 2)",
        slip_only.join(", ")
    );
    let contact_ms = |j: usize| -> String {
        match (first_contact[j], last_contact[j]) {
            (Some(a), Some(b)) => format!("{:.2}-{:.2} ms", (a - 1) as f64 * 1e-2, b as f64 * 1e-2),
            _ => "-".into(),
        }
    };
    println!(
        "  contact intervals: {}",
        (0..9)
            .map(|j| format!("{}: {}", j + 1, contact_ms(j)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    // Closing spikes: the normal force at a node's first contact step
    // over its value at the next step.
    let spikes: Vec<String> = (0..9)
        .filter_map(|j| {
            let k = first_contact[j]?;
            let (now, next) = (normal[j].get(k)?.1, normal[j].get(k + 1)?.1);
            Some(format!("{}: {:.2}", j + 1, now / next))
        })
        .collect();
    println!(
        "  closing spikes (force at first contact / next step): {}",
        spikes.join(", ")
    );
    println!("  largest energy gain of one step: {largest_gain:.2e} of the initial energy");
    let e = simulation.energies();
    println!(
        "  energy: initial {:.5} J, final kinetic {:.5} J + elastic {:.5} J, impulses {:+.3e} J; balance error {:.1e} of the initial energy",
        simulation.initial_energy(),
        e.kinetic,
        e.elastic,
        e.impulse_energy_change,
        energy_imbalance(&simulation)
    );
    let p = simulation.momentum();
    println!(
        "  velocity of the centre of mass at the end: ({:.3}, {:.3}) m/s (initial (3, -5))",
        p[0] / mass,
        p[1] / mass
    );
    println!(
        "  {} steps in {:.2} ms (writing results took {:.1} ms more), {} Lemke pivots, largest LCP residual {:.1e}",
        simulation.step_count(),
        wall_time.as_secs_f64() * 1e3,
        output_time.as_secs_f64() * 1e3,
        pivots,
        worst_residual
    );
    println!("  results in {}", directory.display());
    Ok(())
}
