//! # A half cylinder meshed in Gmsh, dropped on a rigid floor under gravity
//!
//! ```text
//! cargo run --release --example gmsh_drop [-- --out DIR] [--mesh FILE]
//! ```
//!
//! ## The model
//!
//! `examples/data/half_disk.msh` (made by Gmsh from `half_disk.geo`: a half
//! disk of radius 1, flat side up, recombined into quadrilaterals, with the
//! physical curves "contact" (the arc) and "top" (the flat side)) is scaled
//! to a radius of 5 cm and placed 0.1 mm above the floor y = 0. Rubber-like
//! material, plane strain, 1 cm thick: E = 1e6 Pa, nu = 0.3,
//! rho = 1000 kg/m^3. Gravity (9.81 m/s^2) pulls it down; the nodes of the
//! arc are frictional (mu = 0.3) node-to-floor pairs. A small pressure on
//! the flat top (100 Pa, ramped in over 20 ms) adds to the weight.
//! Trapezoidal rule, dt = 0.2 ms, 0.3 s.
//!
//! ## Another mesh: `--mesh FILE`
//!
//! Any Gmsh mesh (MSH 2.2, 4.0 or 4.1; linear or quadratic triangles and
//! quadrilaterals, mixed or not) of the same half disk: radius 1, flat
//! side up on y = 0, physical curves "contact" and "top".
//! `examples/data/half_disk_triangles.msh` is one, made from
//! `half_disk_triangles.geo` with Gmsh's default settings (linear
//! triangles):
//!
//! ```text
//! cargo run --release --example gmsh_drop -- --mesh examples/data/half_disk_triangles.msh
//! ```
//!
//! Results then go to `out/gmsh_drop/<file stem>/`, beside those of the
//! default mesh; the weight and the pressure's resultant the floor must
//! carry are then those of the mesh (its area, the width of its "top").
//!
//! ## What to expect
//!
//! The body falls 0.1 mm (about 4.5 ms), hits at about 0.044 m/s and then
//! rocks on its contact patch without bouncing off. Averaged over time the
//! floor must carry the weight plus the pressure's resultant, `m g + p w t`
//! (w = 0.1 m): over the last 0.1 s the mean contact force is within a few
//! per cent of it (the body keeps vibrating a little, so the average is not
//! exact). The energy balance, kinetic + elastic = initial + work of the
//! loads + work of the contact forces + impulses + work of the default
//! integrator's high-frequency damping ([`Energies::residual`]), closes to
//! round-off.
//!
//! ## What it writes
//!
//! `out/gmsh_drop/` (`out/gmsh_drop/<file stem>/` with `--mesh`): `force.csv` (time, total contact force, weight plus
//! pressure) and the figure `force` (SVG and PNG).

mod common;

use std::error::Error;
use std::io::Write;
use std::path::PathBuf;

use common::model::Options;
use common::plot::{line_chart, LineChart, LineStyle, Series};
use contact2d::prelude::*;

const RADIUS: f64 = 0.05;
const LIFT: f64 = 1e-4;
const PRESSURE: f64 = 100.0;
const T_END: f64 = 0.3;

fn main() -> std::process::ExitCode {
    common::model::exit_code(run())
}

/// `--mesh FILE` taken out of the command line; the rest is the examples'
/// common options.
fn mesh_option() -> Result<(Option<PathBuf>, Options), String> {
    let mut rest = Vec::new();
    let mut mesh = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        if arg == "--mesh" {
            let file = args
                .next()
                .ok_or("--mesh needs a Gmsh file (a half disk of radius 1, flat side up, with physical curves \"contact\" and \"top\")")?;
            mesh = Some(PathBuf::from(file));
        } else {
            rest.push(arg);
        }
    }
    Ok((mesh, Options::from_arg_list(rest)?))
}

fn run() -> Result<(), Box<dyn Error>> {
    let (mesh_file, options) = mesh_option()?;
    let options = options.without_refinement("gmsh_drop")?;
    let mut root = options.root.join("gmsh_drop");
    println!(
        "gmsh_drop: a Gmsh-meshed rubber half cylinder (R = 5 cm) dropped 0.1 mm onto a rigid floor under gravity"
    );
    let default_path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/half_disk.msh");
    let path = match &mesh_file {
        Some(file) => {
            root = root.join(file.file_stem().ok_or("--mesh: the path names no file")?);
            file.clone()
        }
        None => PathBuf::from(default_path),
    };
    // The arc's lowest point is at y = -1 before scaling.
    let mesh = Mesh::from_gmsh(&path)?
        .scaled(RADIUS)?
        .translated([0.0, RADIUS + LIFT])?;
    let arc = mesh
        .node_set("contact")
        .ok_or("the mesh has no \"contact\" set")?
        .to_vec();
    let top_width = {
        let top = mesh.node_set("top").ok_or("the mesh has no \"top\" set")?;
        let xs = top.iter().map(|&n| mesh.nodes()[n][0]);
        xs.clone().fold(f64::MIN, f64::max) - xs.fold(f64::MAX, f64::min)
    };
    if mesh_file.is_some() {
        let mut kinds: Vec<&str> = mesh.elements().iter().map(|e| e.kind().name()).collect();
        kinds.sort_unstable();
        kinds.dedup();
        println!(
            "mesh {}: {} nodes, {} elements ({}), {} contact nodes",
            path.display(),
            mesh.node_count(),
            mesh.element_count(),
            kinds.join(", "),
            arc.len()
        );
    }
    let rubber = Isotropic {
        youngs_modulus: 1e6,
        poissons_ratio: 0.3,
        density: 1000.0,
    };
    let material = Material::plane_strain(rubber, 0.01)?;
    let body = Body::new(mesh, material)
        .with_gravity([0.0, -9.81])
        .with_load(Load::pressure("top", PRESSURE).ramped(0.0, 0.02));
    let builder = DynamicContactProblem::builder()
        .body(body)
        .rigid_obstacle(Obstacle::floor(0.0)?, 0, arc, Friction::coulomb(0.3)?)
        .with_time_step(2e-4);
    let mut simulation = options.apply(builder)?.build()?;
    // The half disk's weight and the pressure's resultant; for another
    // mesh, those of the mesh (its polygonal area, its top's width).
    let (mass, width) = match &mesh_file {
        None => (
            material.density()
                * 0.5
                * std::f64::consts::PI
                * RADIUS
                * RADIUS
                * material.thickness(),
            2.0 * RADIUS,
        ),
        Some(_) => (
            simulation
                .body_mass(0)
                .ok_or("the simulation has no body 0")?,
            top_width,
        ),
    };
    let carried = mass * 9.81 + PRESSURE * width * material.thickness();
    let mut force = vec![];
    let mut worst: f64 = 0.0;
    let mut progress = options.progress(T_END);
    simulation.run_until(T_END, |s| {
        common::model::report(&mut progress, "gmsh_drop", s);
        let total: f64 = s.last_step().contact.normal_force.iter().sum();
        force.push((s.time(), total));
        // Relative to the loads' work: the body starts at rest, with no energy.
        // Every work term, the default integrator's damping included.
        let e = s.energies();
        worst = worst.max(e.residual().abs() / e.external_work.abs().max(f64::MIN_POSITIVE));
    })?;
    let late: Vec<f64> = force
        .iter()
        .filter(|(t, _)| *t > T_END - 0.1)
        .map(|p| p.1)
        .collect();
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    println!(
        "mean contact force over the last 0.1 s: {mean:.4} N; weight + pressure resultant: {carried:.4} N ({:+.2} %)",
        100.0 * (mean / carried - 1.0)
    );
    println!(
        "largest energy balance error, relative to the work of gravity and pressure: {worst:.1e}"
    );

    std::fs::create_dir_all(&root)?;
    let mut csv = std::io::BufWriter::new(std::fs::File::create(root.join("force.csv"))?);
    writeln!(csv, "time,contact_force,weight_plus_pressure")?;
    for (t, f) in &force {
        writeln!(csv, "{t:.6e},{f:.6e},{carried:.6e}")?;
    }
    csv.flush()?;
    let ms = |points: &[(f64, f64)]| {
        points
            .iter()
            .map(|&(t, f)| (1e3 * t, f))
            .collect::<Vec<_>>()
    };
    line_chart(
        &root.join("force"),
        &LineChart {
            labels: [
                "half cylinder on a floor: total contact force",
                "time (ms)",
                "force (N)",
            ],
            series: vec![
                Series::new("contact force", ms(&force), LineStyle::Solid),
                Series::new(
                    "m g + p w t (static)",
                    ms(&[(0.0, carried), (T_END, carried)]),
                    LineStyle::Dashed,
                ),
            ],
        },
    )?;
    println!("{}", options.scheme());
    println!("wrote {}", root.display());
    Ok(())
}
