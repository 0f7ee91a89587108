//! # Two blocks with non-matching meshes pressed together: the contact patch test
//!
//! ```text
//! cargo run --release --example block_on_block [-- --out DIR]
//! ```
//!
//! ## The model
//!
//! A lower block `[0, 1] x [-0.4, 0]` m (5 x 2 elements) on rollers, its
//! bottom-left node pinned, and an upper block `[0, 1] x [0, 0.3]` m
//! (7 x 2 elements) on it, held horizontally at its top-left node only;
//! a uniform pressure p = 100 kPa on the upper block's top. Plane strain,
//! 0.1 m thick, E = 10 MPa, nu = 0.3. The interface is frictionless, the
//! upper block's bottom the slave surface and the lower block's top the
//! master: 5 and 7 elements across, no node in common but the corners.
//! Solved statically (`Simulation::solve_static`), once with
//! `SurfaceMethod::NodeToSegment` and once with `SurfaceMethod::Mortar`.
//!
//! ## What to expect
//!
//! This is Taylor and Papadopoulos's contact patch test: the exact
//! solution is a uniform stress `sigma_yy = -p` in both blocks, which
//! bilinear elements represent exactly, so a consistent contact
//! discretization reproduces it to round-off. With `Mortar` the contact
//! pressure at every slave node, `Pn_j / (w_j t)` (`w_j` the node's
//! tributary length), equals p to about 1e-14, and so does every element
//! stress. With `NodeToSegment` the slave nodes' forces are those of a
//! point-wise constraint, not of a uniform pressure: the interface
//! pressure is off by about 7 % and the stress field by about 3 %.
//!
//! ## What it writes
//!
//! `out/block_on_block/`: `pressure.csv` (slave node x, pressure for both
//! methods, p), the figures `pressure` (interface pressure against p) and
//! `deformed` (both blocks at true scale, coloured by von Mises stress,
//! slave nodes coloured by contact status), SVG and PNG.

mod common;

use std::error::Error;
use std::io::Write;

use common::model::{contact_marks, element_outlines, von_mises_field, Options};
use common::plot::{line_chart, mesh_panels, LineChart, LineStyle, MeshFigure, MeshPanel, Series};
use contact2d::prelude::*;

const PRESSURE: f64 = 1.0e5;
const THICKNESS: f64 = 0.1;

fn main() -> std::process::ExitCode {
    common::model::exit_code(run())
}

/// The two blocks, solved statically with `method`.
fn solve(options: &Options, method: SurfaceMethod) -> Result<Simulation, Box<dyn Error>> {
    let material = Material::plane_strain(
        Isotropic {
            youngs_modulus: 1.0e7,
            poissons_ratio: 0.3,
            density: 1000.0,
        },
        THICKNESS,
    )?;
    let lower_mesh = Mesh::rectangle([0.0, -0.4], [1.0, 0.4], 5, 2)?;
    let upper_mesh = Mesh::rectangle([0.0, 0.0], [1.0, 0.3], 7, 2)?;
    let bottom = lower_mesh.edge_nodes(Edge::Bottom)?;
    let top_left = upper_mesh
        .edge_nodes(Edge::Top)?
        .into_iter()
        .find(|&n| upper_mesh.nodes()[n][0] == 0.0)
        .ok_or("the upper block has no top-left node")?;
    // Rollers under the lower block, one node pinned; the upper block
    // held in x at one node (the frictionless interface does not hold it).
    let mut lower = Body::new(lower_mesh, material).with_prescribed_displacement(bottom[0], 0, 0.0);
    for &n in &bottom {
        lower = lower.with_prescribed_displacement(n, 1, 0.0);
    }
    let upper = Body::new(upper_mesh, material)
        .with_prescribed_displacement(top_left, 0, 0.0)
        .with_load(Load::pressure(Edge::Top, PRESSURE));
    let mut builder = DynamicContactProblem::builder();
    let lower = builder.add_body(lower);
    let upper = builder.add_body(upper);
    let builder = builder
        .surface_contact(
            Surface::edge(upper, Edge::Bottom),
            Surface::edge(lower, Edge::Top),
            Friction::frictionless(),
            method,
        )
        .with_time_step(1e-3);
    let mut simulation = options.apply(builder)?.build()?;
    simulation.solve_static()?;
    Ok(simulation)
}

/// `(x, pressure)` at every slave node: its force over its tributary
/// length (reference configuration, where the pressure is applied) and
/// the thickness.
fn interface_pressure(simulation: &Simulation) -> Vec<(f64, f64)> {
    let contact = simulation.contact();
    let mesh = simulation.bodies()[1].mesh();
    let x: Vec<f64> = contact
        .pairs()
        .iter()
        .map(|p| mesh.nodes()[p.node.node][0])
        .collect();
    (0..x.len())
        .map(|j| {
            let left = if j > 0 {
                0.5 * (x[j] - x[j - 1]).abs()
            } else {
                0.0
            };
            let right = if j + 1 < x.len() {
                0.5 * (x[j + 1] - x[j]).abs()
            } else {
                0.0
            };
            let force = simulation.last_step().contact.normal_force[j];
            (x[j], force / ((left + right) * THICKNESS))
        })
        .collect()
}

/// Both blocks, deformed at true scale, coloured by von Mises stress.
fn panel(simulation: &Simulation, title: String) -> MeshPanel {
    let mut panel = MeshPanel {
        title,
        nodes: contact_marks(simulation, 1.0),
        ..MeshPanel::default()
    };
    for (b, body) in simulation.bodies().iter().enumerate() {
        let u = simulation.body_displacement(b).expect("body exists");
        panel.elements.extend(element_outlines(body.mesh(), u, 1.0));
        panel
            .field
            .extend(von_mises_field(body.mesh(), body.material(), u));
    }
    panel
}

fn run() -> Result<(), Box<dyn Error>> {
    let options = Options::from_args()?.without_refinement("block_on_block")?;
    let root = options.root.join("block_on_block");
    println!(
        "block_on_block: two elastic blocks with non-matching meshes (5 and 7 elements across) pressed together by a uniform 100 kPa, solved statically: the contact patch test"
    );
    let methods = [SurfaceMethod::NodeToSegment, SurfaceMethod::Mortar];
    let mut results = Vec::new();
    for method in methods {
        let simulation = solve(&options, method)?;
        let pressure = interface_pressure(&simulation);
        let worst = pressure
            .iter()
            .map(|p| (p.1 / PRESSURE - 1.0).abs())
            .fold(0.0_f64, f64::max);
        println!(
            "{:>13}: interface pressure from {:.6} to {:.6} kPa, largest error {worst:.2e} of p",
            method.name(),
            pressure.iter().map(|p| p.1).fold(f64::INFINITY, f64::min) / 1e3,
            pressure
                .iter()
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max)
                / 1e3,
        );
        results.push((method, simulation, pressure));
    }

    std::fs::create_dir_all(&root)?;
    let mut csv = std::io::BufWriter::new(std::fs::File::create(root.join("pressure.csv"))?);
    writeln!(csv, "x,node_to_segment,mortar,applied")?;
    for (a, b) in results[0].2.iter().zip(&results[1].2) {
        writeln!(csv, "{:.6e},{:.12e},{:.12e},{PRESSURE:.6e}", a.0, a.1, b.1)?;
    }
    csv.flush()?;
    let kpa = |p: &[(f64, f64)]| p.iter().map(|&(x, p)| (x, p / 1e3)).collect::<Vec<_>>();
    line_chart(
        &root.join("pressure"),
        &LineChart {
            labels: [
                "contact pressure along the interface (patch test)",
                "x (m)",
                "pressure (kPa)",
            ],
            series: vec![
                Series::new("NodeToSegment", kpa(&results[0].2), LineStyle::Solid),
                // Markers: the Mortar line lies on the exact one.
                Series::new("Mortar", kpa(&results[1].2), LineStyle::LineAndMarkers),
                Series::new(
                    "applied p (exact)",
                    kpa(&[(0.0, PRESSURE), (1.0, PRESSURE)]),
                    LineStyle::Dashed,
                ),
            ],
        },
    )?;
    mesh_panels(
        &root.join("deformed"),
        &MeshFigure {
            labels: [
                "block on block, true scale",
                "x (m)",
                "y (m)",
                "von Mises (Pa)",
            ],
            panels: results
                .iter()
                .map(|(method, simulation, _)| panel(simulation, method.name().to_owned()))
                .collect(),
            columns: 2,
        },
    )?;
    println!("{}", options.scheme());
    println!("wrote {}", root.display());
    Ok(())
}
