//! # Hertz: a plane-strain cylinder pressed on a rigid flat and on an elastic block, static
//!
//! ```text
//! cargo run --release --example hertz [-- --out DIR] [--fine] [--mortar] [--friction MU] [--quadratic]
//! ```
//!
//! ## The model
//!
//! A cylinder of radius R = 1 m (plane strain, E = 1 Pa, nu = 0.3) is
//! pressed by a uniform pressure on its mid-plane, the load P per unit
//! length chosen so that Hertz's half-width is `a = sqrt(4 P R / (pi E*)) =
//! 0.05 R`. Half model by symmetry (`x = 0` held in x): the lower half of
//! the cylinder's right half, truncated at `x = 0.8 R` (16 a wide, 20 a
//! tall, so that the body's difference from a half-space stays below the
//! mesh error). Uniform elements of side `h = a / n` up to 1.25 a, then
//! sizes growing by 1.1 per element (`examples/common/hertz.rs`, which the
//! test `tests/dynamics/hertz.rs` shares).
//!
//! Two foundations, both solved by one static solve
//! (`Simulation::solve_static`: one factorization, one LCP):
//! - a rigid flat (a rigid obstacle, `E* = E / (1 - nu^2)`);
//! - an elastic block of the same material, 0.8 R wide and deep, its bottom
//!   fixed, meshed 1.3 times coarser than the cylinder near the contact
//!   (non-matching nodes), surface contact with the cylinder's bottom the
//!   slave surface (`E* = E / (2 (1 - nu^2))`), node-to-segment, and with
//!   `--mortar` also mortar (`SurfaceMethod::Mortar`).
//!
//! Hertz: `p(x) = p0 sqrt(1 - x^2 / a^2)`, `p0 = 2 P / (pi a)`. The
//! computed a and p0 come from a least-squares fit of `p^2` against `x^2`
//! over the nodes with `x < 0.8 a`. The pressure at a slave node is its
//! force over its tributary length (half the neighbouring element lengths)
//! for node-to-segment and the rigid flat; a mortar pair's force is `Pn_j =
//! w_j lambda_j`, its weight `w_j` (the integral of the node's shape
//! function over its support, `ContactSet::mortar_weight`) times the
//! multiplier, so the pressure is `Pn_j / w_j`, with the weights of the
//! configuration its rows were built on (the reference one).
//!
//! Then the rigid-flat cylinder is started from equilibrium
//! (`start_from_equilibrium()`) and run dynamically under the same constant
//! load: it stays at rest (kinetic / elastic energy printed per step).
//!
//! ## What to expect
//!
//! Errors of a few 0.1 % at 10 elements on the half-width, falling to about
//! 0.03 % (a) at 40 elements on the rigid flat, where the truncated body's
//! own difference from Hertz's half-space (of order `(a / L)^2`) is reached;
//! the block (a smaller, clamped body) plateaus higher. Mortar on the block
//! is within 0.3 % from n = 10, where node-to-segment is off by 2.4 % in a
//! (its nodal pressures oscillate about Hertz's curve on the non-matching
//! mesh). Mortar n = 10 to 40 and node-to-segment n = 5 to 80 (`--fine`)
//! solve (they used to end on a ray from n = 20 with mortar, issue 12); a
//! failed solve would be printed and the example would go on. The
//! times are wall-clock on a machine shared with other jobs.
//!
//! `--friction MU` puts the friction coefficient `MU` on every contact.
//! Hertz's solution is frictionless. For two bodies of the same material
//! friction does not change it (the two surfaces' tangential displacements
//! match), and the block's a and p0 move by the discretization's 0.1 %
//! (`docs/validation.md`, "With friction"). On the rigid flat it does: the
//! cylinder's surface would slide outwards and friction holds it back (at
//! `MU = 0.1` and n = 40, a is 4.9 % and p0 2.8 % from Hertz's), so
//! there the comparison with Hertz measures friction, not the mesh.
//!
//! ## What it writes
//!
//! `out/hertz/`: `convergence.csv` (one line per foundation and mesh),
//! `pressure_rigid.csv` and `pressure_block.csv` (x, computed and Hertz
//! pressure at n = 10; `pressure_mortar.csv` with `--mortar`), `dynamics.csv` (step, time, kinetic and elastic
//! energy) and the figure `pressure.{svg,png}`.

mod common;

use std::error::Error;
use std::fmt::Write as _;
use std::path::PathBuf;

use common::hertz::{self, Elements, Foundation, HertzResult, A};
use common::plot::{line_chart, LineChart, LineStyle, Series};
use contact2d::prelude::*;

const USAGE: &str =
    "usage: [--out DIR] [--fine] [--mortar] [--friction MU] [--quadratic]   (results go to DIR/hertz/, default out/)";

fn main() -> std::process::ExitCode {
    common::model::exit_code(run())
}

/// The elastic block of the second case.
const BLOCK: Foundation = Foundation::ElasticBlock {
    method: SurfaceMethod::NodeToSegment,
    ratio: 1.3,
};

/// The same block with mortar contact (`--mortar`).
const BLOCK_MORTAR: Foundation = Foundation::ElasticBlock {
    method: SurfaceMethod::Mortar,
    ratio: 1.3,
};

fn run() -> Result<(), Box<dyn Error>> {
    let mut root = PathBuf::from("out");
    let mut fine = false;
    let mut mortar = false;
    let mut friction = 0.0;
    let mut quadratic = false;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => {
                root = PathBuf::from(
                    args.next()
                        .ok_or(format!("--out needs a directory; {USAGE}"))?,
                )
            }
            "--fine" => fine = true,
            "--mortar" => mortar = true,
            "--quadratic" => quadratic = true,
            "--friction" => {
                friction = args
                    .next()
                    .and_then(|v| v.parse::<f64>().ok())
                    .filter(|v| v.is_finite() && *v >= 0.0)
                    .ok_or(format!(
                        "--friction needs a coefficient (a number >= 0); {USAGE}"
                    ))?
            }
            other => return Err(format!("unknown argument {other}; {USAGE}").into()),
        }
    }
    if quadratic {
        return quadratic_comparison(&root.join("hertz"), friction);
    }
    println!(
        "Hertz contact of a plane-strain cylinder (R = 1 m, E = 1 Pa, nu = 0.3, a = 0.05 R), \
         static: on a rigid flat and on an elastic block (non-matching mesh, node-to-segment{}), \
         friction coefficient {friction}, against Hertz's a, p0 and p(x)",
        if mortar { " and mortar" } else { "" }
    );
    let directory = root.join("hertz");
    std::fs::create_dir_all(&directory)?;
    let (rigid_meshes, block_meshes): (&[usize], &[usize]) = if fine {
        (&[5, 10, 20, 40, 80], &[5, 10, 20, 40, 80])
    } else {
        (&[5, 10, 20, 40], &[10, 20])
    };
    let mortar_meshes: &[usize] = if fine { &[10, 20, 30, 40] } else { &[10, 20] };
    let mut cases = vec![
        ("rigid", Foundation::RigidFlat, rigid_meshes),
        ("block", BLOCK, block_meshes),
    ];
    if mortar {
        cases.push(("mortar", BLOCK_MORTAR, mortar_meshes));
    }
    let mut csv =
        String::from("foundation,n,dofs,elements,pairs,a,p0,error_a,error_p0,build_s,solve_s\n");
    let mut figure_data = Vec::new();
    for (name, foundation, meshes) in cases {
        println!(
            "\n{name}: Hertz a = {A:.4e} m, p0 = {:.4e} Pa (P = {:.4e} N/m, E* = {:.4e} Pa)",
            foundation.p0(),
            foundation.load(),
            foundation.e_star()
        );
        println!("   n   DOFs  elements pairs  error a   error p0   build (s)  solve (s)");
        for &n in meshes {
            let r = match hertz::solve_with_friction(n, foundation, friction) {
                Ok(r) => r,
                // A failed solve of the block (none is known) is
                // reported, and the other meshes go on.
                Err(error) if name != "rigid" => {
                    println!("{n:4}  the static solve failed: {error}");
                    continue;
                }
                Err(error) => return Err(error.into()),
            };
            println!(
                "{:4} {:6} {:8} {:5}  {:8.3} % {:8.3} %  {:9.3}  {:9.3}",
                n,
                r.dofs,
                r.elements,
                r.pairs,
                100.0 * r.error_a,
                100.0 * r.error_p0,
                r.build_seconds,
                r.solve_seconds
            );
            writeln!(
                csv,
                "{name},{n},{},{},{},{:.10e},{:.10e},{:.6e},{:.6e},{:.4},{:.4}",
                r.dofs,
                r.elements,
                r.pairs,
                r.a,
                r.p0,
                r.error_a,
                r.error_p0,
                r.build_seconds,
                r.solve_seconds
            )?;
            if n == 10 {
                write_pressure(
                    &directory.join(format!("pressure_{name}.csv")),
                    &r,
                    foundation,
                )?;
                figure_data.push((name, foundation, r));
            }
        }
    }
    std::fs::write(directory.join("convergence.csv"), csv)?;
    println!("(wall-clock times on a machine shared with other jobs)");

    // The figure: p / p0 against x / a, each case with its own Hertz p0.
    let hertz_curve: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let x = 1.2 * i as f64 / 200.0;
            (x, (1.0 - x * x).max(0.0).sqrt())
        })
        .collect();
    let mut series = Vec::new();
    let names: Vec<String> = figure_data
        .iter()
        .map(|(name, _, r)| match *name {
            "rigid" => format!(
                "rigid flat, n = {} (a {:.2} %, p0 {:.2} %)",
                r.n,
                100.0 * r.error_a,
                100.0 * r.error_p0
            ),
            "mortar" => format!(
                "elastic block, mortar, n = {} (a {:.2} %, p0 {:.2} %)",
                r.n,
                100.0 * r.error_a,
                100.0 * r.error_p0
            ),
            _ => format!(
                "elastic block, node-to-segment, n = {} (a {:.2} %, p0 {:.2} %)",
                r.n,
                100.0 * r.error_a,
                100.0 * r.error_p0
            ),
        })
        .collect();
    for ((_, foundation, r), label) in figure_data.iter().zip(&names) {
        let data = r
            .pressure
            .iter()
            .filter(|(x, _)| *x <= 1.2 * A)
            .map(|(x, p)| (x / A, p / foundation.p0()))
            .collect();
        series.push(Series::new(label, data, LineStyle::LineAndMarkers));
    }
    // Hertz last, dashed, so that it stays visible over the computed points.
    series.push(Series::new(
        "Hertz, p0 sqrt(1 - x^2/a^2)",
        hertz_curve,
        LineStyle::Dashed,
    ));
    // With friction the figure says so: Hertz's curve is the frictionless
    // solution (on the rigid flat friction changes it).
    let title = if friction > 0.0 {
        format!("Cylinder's contact pressure, friction {friction} (Hertz: frictionless)")
    } else {
        "Hertz: contact pressure of a plane-strain cylinder (n elements on a)".to_string()
    };
    line_chart(
        &directory.join("pressure"),
        &LineChart {
            labels: [
                &title,
                "x / a (a = 0.05 R, Hertz's half-width)",
                "contact pressure p / p0 (p0 = 2P / (pi a), per case)",
            ],
            series,
        },
    )?;

    // Static versus dynamic: started from equilibrium, the cylinder stays.
    let (builder, _) = hertz::builder(10, Foundation::RigidFlat);
    let dt = builder.suggested_time_step().ok_or("no body")?;
    let mut simulation = builder
        .with_time_step(dt)
        .start_from_equilibrium()
        .build()?;
    println!(
        "\ndynamics from equilibrium (rigid flat, n = 10, dt = {dt:.3e} s, the wave transit time \
         of the smallest element), constant load:"
    );
    let mut csv = String::from("step,time,kinetic,elastic\n");
    let mut worst: f64 = 0.0;
    for step in 1..=200 {
        simulation.step()?;
        let e = simulation.energies();
        worst = worst.max(e.kinetic / e.elastic);
        writeln!(
            csv,
            "{step},{:.6e},{:.6e},{:.6e}",
            simulation.time(),
            e.kinetic,
            e.elastic
        )?;
        if step <= 5 || step % 50 == 0 {
            println!(
                "  step {step:3}: kinetic / elastic = {:.3e} (elastic {:.6e} J/m)",
                e.kinetic / e.elastic,
                e.elastic
            );
        }
    }
    println!("  largest kinetic / elastic over 200 steps: {worst:.3e}");
    std::fs::write(directory.join("dynamics.csv"), csv)?;
    println!("\nwrote {}", directory.display());
    Ok(())
}

fn write_pressure(
    path: &std::path::Path,
    r: &HertzResult,
    foundation: Foundation,
) -> Result<(), Box<dyn Error>> {
    let mut csv = String::from("x,pressure,hertz\n");
    for &(x, p) in &r.pressure {
        let hertz = foundation.p0() * (1.0 - (x / A).powi(2)).max(0.0).sqrt();
        writeln!(csv, "{x:.10e},{p:.10e},{hertz:.10e}")?;
    }
    std::fs::write(path, csv)?;
    Ok(())
}

/// `--quadratic`: the cylinder on the block with mortar contact, both
/// bodies of Q9 elements (curved edges, the arc's middle nodes on the arc)
/// against Q4 on the same element edges, with the far field graded by 1.1
/// (the Q4 model) and by 1.5; `quadratic.csv`.
fn quadratic_comparison(directory: &std::path::Path, friction: f64) -> Result<(), Box<dyn Error>> {
    std::fs::create_dir_all(directory)?;
    println!(
        "Hertz, cylinder on an elastic block, mortar, friction {friction}: Q4 against Q9 \
         (a = {A:.4e} m, p0 = {:.4e} Pa)",
        BLOCK_MORTAR.p0()
    );
    println!("elements          n   DOFs  error a   error p0");
    let mut csv = String::from("elements,growth,n,dofs,error_a,error_p0\n");
    for (name, elements, growth) in [
        ("Q4", Elements::Q4, 1.1),
        ("Q4", Elements::Q4Graded { growth: 1.5 }, 1.5),
        ("Q9", Elements::Q9 { growth: 1.1 }, 1.1),
        ("Q9", Elements::Q9 { growth: 1.5 }, 1.5),
    ] {
        for n in 2..=8 {
            let r = match hertz::solve_of(n, BLOCK_MORTAR, friction, elements) {
                Ok(r) => r,
                Err(error) => {
                    println!("{name} (growth {growth}) {n:4}  the static solve failed: {error}");
                    continue;
                }
            };
            println!(
                "{name} (growth {growth}) {n:4} {:6}  {:7.3} % {:7.3} %",
                r.dofs,
                100.0 * r.error_a,
                100.0 * r.error_p0
            );
            writeln!(
                csv,
                "{name},{growth},{n},{},{:.6e},{:.6e}",
                r.dofs, r.error_a, r.error_p0
            )?;
        }
    }
    std::fs::write(directory.join("quadratic.csv"), csv)?;
    Ok(())
}
