//! Helpers that turn a simulation's state into figure data, and the
//! command line shared by the paper examples.

use std::path::PathBuf;

use contact2d::assembly::{element_stress, von_mises};
use contact2d::prelude::*;

use super::plot::{MeshPanel, NodeMark};

/// The exit status of an example: success, or the error printed (by its
/// message, not its debug form) and failure.
pub fn exit_code(result: Result<(), Box<dyn std::error::Error>>) -> std::process::ExitCode {
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// The root directory for results: `--out DIR` on the command line, or `out`.
/// Any other argument is an error.
pub fn output_root() -> Result<PathBuf, String> {
    let mut args = std::env::args().skip(1);
    let mut root = PathBuf::from("out");
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => root = PathBuf::from(args.next().ok_or("--out needs a directory")?),
            "-h" | "--help" => {
                return Err(
                    "usage: [--out DIR]   (results go to DIR/<example>/<run>/, default out/)"
                        .into(),
                )
            }
            other => return Err(format!("unknown argument {other:?}; usage: [--out DIR]")),
        }
    }
    Ok(root)
}

/// The elements of a body as quadrilaterals, displaced by `displacement`
/// (two values per node) times `scale`.
pub fn element_outlines(mesh: &Mesh, displacement: &[f64], scale: f64) -> Vec<[[f64; 2]; 4]> {
    mesh.elements()
        .iter()
        .map(|element| {
            element.map(|n| {
                let p = mesh.nodes()[n];
                [
                    p[0] + scale * displacement[2 * n],
                    p[1] + scale * displacement[2 * n + 1],
                ]
            })
        })
        .collect()
}

/// Von Mises stress at the centre of every element of a body.
pub fn von_mises_field(mesh: &Mesh, material: &Material, displacement: &[f64]) -> Vec<f64> {
    (0..mesh.num_elements())
        .map(|e| {
            let coords = mesh.element_coordinates(e).expect("element exists");
            let element = mesh.elements()[e];
            let mut local = [0.0; 8];
            for (a, &n) in element.iter().enumerate() {
                local[2 * a] = displacement[2 * n];
                local[2 * a + 1] = displacement[2 * n + 1];
            }
            element_stress(&coords, material, &local)
                .map(|s| von_mises(s, material))
                .unwrap_or(f64::NAN)
        })
        .collect()
}

/// The panel of a deformed-shape figure for body 0 of `simulation` on the
/// floor `y = 0`: the mesh at true scale, coloured by von Mises stress,
/// its contact nodes coloured by status.
pub fn floor_panel(simulation: &Simulation, title: String) -> MeshPanel {
    let body = &simulation.bodies()[0];
    let u = simulation.body_displacement(0);
    MeshPanel {
        title,
        elements: element_outlines(body.mesh(), u, 1.0),
        field: von_mises_field(body.mesh(), body.material(), u),
        nodes: contact_marks(simulation, 1.0),
        floor: Some(0.0),
    }
}

/// Contact nodes of body 0 (the first member of each pair), at their
/// displaced positions, coloured by the pairs' current status.
pub fn contact_marks(simulation: &Simulation, scale: f64) -> Vec<NodeMark> {
    let step = simulation.last_step();
    simulation
        .contact()
        .pairs()
        .iter()
        .enumerate()
        .map(|(j, pair)| {
            let p = simulation.bodies()[pair.node.body].mesh().nodes()[pair.node.node];
            let u = simulation
                .node_displacement(pair.node.body, pair.node.node)
                .expect("pair nodes exist");
            NodeMark::status(
                [p[0] + scale * u[0], p[1] + scale * u[1]],
                step.contact.status[j],
            )
        })
        .collect()
}

/// The energy balance of a trapezoidal run, relative to the initial
/// energy: `(kinetic + elastic) - initial - works`, which is zero to
/// round-off for the trapezoidal rule.
pub fn energy_imbalance(simulation: &Simulation) -> f64 {
    let e = simulation.energies();
    let initial = simulation.initial_energy();
    (e.total()
        - initial
        - e.external_work
        - e.contact_work
        - e.impulse_energy_change
        - e.prescribed_work)
        / initial
}
