//! Helpers that turn a simulation's state into figure data, and the
//! command line shared by the paper examples.

use std::path::PathBuf;

use contact2d::assembly::{element_stress_at_centroid, von_mises};
use contact2d::prelude::*;
use contact2d::problem::DynamicContactProblemBuilder;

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

/// The usage line of the paper examples.
const USAGE: &str = "usage: [--out DIR] [--impact paper|none|complementarity] [--mass consistent|lumped|redistributed] [--damping a,b] [--refine R] [--refine-mesh R] [--refine-time R] [--quiet]   (results go to DIR/<example>/<run>/, default out/)";

/// The command line of the examples: where results go and which scheme
/// runs (the paper's by default).
#[derive(Clone, Debug)]
pub struct Options {
    /// `--out DIR` (default `out`).
    pub root: PathBuf,
    /// `--impact paper|none|complementarity` (default `paper`).
    pub impact: ImpactCorrection,
    /// `--mass consistent|lumped|redistributed` (default `consistent`).
    pub mass: MassMatrix,
    /// `--damping a,b`: Rayleigh damping `C = a M + b K` for every body.
    pub damping: Option<(f64, f64)>,
    /// `--refine R` (both below) or `--refine-mesh R`: R times the paper's
    /// elements in each direction (default 1, the paper's mesh).
    pub mesh_refinement: usize,
    /// `--quiet`: no progress reports on stderr.
    pub quiet: bool,
    /// `--refine R` or `--refine-time R`: the paper's time step over R
    /// (default 1). `--refine R` keeps the Courant number of the paper.
    pub time_refinement: usize,
}

impl Options {
    /// Parse the command line; any other argument is an error.
    pub fn from_args() -> Result<Options, String> {
        Options::from_arg_list(std::env::args().skip(1))
    }

    /// Parse these arguments (the command line without the program name,
    /// less any an example parses itself); any other argument is an error.
    pub fn from_arg_list(args: impl IntoIterator<Item = String>) -> Result<Options, String> {
        let mut args = args.into_iter();
        let mut options = Options {
            root: PathBuf::from("out"),
            impact: ImpactCorrection::Paper,
            mass: MassMatrix::Consistent,
            damping: None,
            mesh_refinement: 1,
            time_refinement: 1,
            quiet: false,
        };
        while let Some(arg) = args.next() {
            let mut value = |what: &str| args.next().ok_or(format!("{arg} needs {what}; {USAGE}"));
            match arg.as_str() {
                "--out" => options.root = PathBuf::from(value("a directory")?),
                "--impact" => {
                    options.impact = match value("paper, none or complementarity")?.as_str() {
                        "paper" => ImpactCorrection::Paper,
                        "none" => ImpactCorrection::None,
                        "complementarity" => ImpactCorrection::Complementarity,
                        other => {
                            return Err(format!("unknown impact correction {other:?}; {USAGE}"))
                        }
                    }
                }
                "--mass" => {
                    options.mass = match value("consistent, lumped or redistributed")?.as_str() {
                        "consistent" => MassMatrix::Consistent,
                        "lumped" => MassMatrix::Lumped,
                        "redistributed" => MassMatrix::Redistributed,
                        other => return Err(format!("unknown mass matrix {other:?}; {USAGE}")),
                    }
                }
                "--damping" => {
                    let text = value("two numbers a,b")?;
                    let parsed: Vec<f64> = text
                        .split(',')
                        .map(|x| x.trim().parse::<f64>())
                        .collect::<Result<_, _>>()
                        .map_err(|e| format!("--damping {text:?}: {e}; {USAGE}"))?;
                    match parsed.as_slice() {
                        &[a, b] if a.is_finite() && b.is_finite() && a >= 0.0 && b >= 0.0 => {
                            options.damping = Some((a, b))
                        }
                        _ => {
                            return Err(format!(
                                "--damping needs two non-negative numbers a,b, got {text:?}"
                            ))
                        }
                    }
                }
                "--refine" | "--refine-mesh" | "--refine-time" => {
                    let text = value("a positive integer R")?;
                    let r = match text.parse::<usize>() {
                        Ok(r) if r >= 1 => r,
                        _ => {
                            return Err(format!(
                                "{arg} needs a positive integer, got {text:?}; {USAGE}"
                            ))
                        }
                    };
                    if arg != "--refine-time" {
                        options.mesh_refinement = r;
                    }
                    if arg != "--refine-mesh" {
                        options.time_refinement = r;
                    }
                }
                "--quiet" => options.quiet = true,
                "-h" | "--help" => return Err(USAGE.into()),
                other => return Err(format!("unknown argument {other:?}; {USAGE}")),
            }
        }
        Ok(options)
    }

    /// A progress reporter towards `end_time` (every 2 s of wall-clock
    /// time), unless `--quiet`; [`report`] shows its reports on stderr.
    pub fn progress(&self, end_time: f64) -> Option<contact2d::output::Progress> {
        (!self.quiet).then(|| {
            contact2d::output::Progress::new(end_time)
                .with_interval(std::time::Duration::from_secs(2))
        })
    }

    /// The builder with the chosen impact correction and mass on its
    /// integrator (the builder's own settings when the options are the
    /// defaults, so that the default runs are the paper's, bit for bit).
    pub fn apply(
        &self,
        builder: DynamicContactProblemBuilder,
    ) -> Result<DynamicContactProblemBuilder, String> {
        let settings = builder
            .integrator_settings()
            .with_impact_correction(self.impact)
            .with_mass_matrix(self.mass);
        let builder = match self.damping {
            Some((a, b)) => builder.with_rayleigh_damping(a, b),
            None => builder,
        };
        Ok(builder.with_integrator(settings))
    }

    /// The time step of a run refined by the options: `paper_dt / R_time`
    /// (exactly `paper_dt` without refinement).
    pub fn time_step(&self, paper_dt: f64) -> f64 {
        paper_dt / self.time_refinement as f64
    }

    /// Refuse `--refine*` in an example that has no refined variant (it
    /// would otherwise be ignored silently).
    pub fn without_refinement(self, example: &str) -> Result<Options, String> {
        if self.unrefined() {
            Ok(self)
        } else {
            Err(format!(
                "{example} has no refined variant: --refine, --refine-mesh and --refine-time apply to rod_impact, oblique_plate and mesh_convergence"
            ))
        }
    }

    /// Whether the run is the paper's resolution (no `--refine*`).
    pub fn unrefined(&self) -> bool {
        self.mesh_refinement == 1 && self.time_refinement == 1
    }

    /// The resolution that runs, for the summary line.
    pub fn resolution(&self) -> String {
        format!(
            "resolution: {} x the paper's elements in each direction, dt = the paper's / {}{}",
            self.mesh_refinement,
            self.time_refinement,
            if self.unrefined() {
                " (the paper's)"
            } else {
                ""
            }
        )
    }

    /// The scheme that runs, for the summary line.
    pub fn scheme(&self) -> String {
        let impact = match self.impact {
            ImpactCorrection::Paper => "paper",
            ImpactCorrection::None => "none",
            ImpactCorrection::Complementarity => "complementarity",
            _ => "other",
        };
        let mass = match self.mass {
            MassMatrix::Consistent => "consistent",
            MassMatrix::Lumped => "lumped",
            MassMatrix::Redistributed => "redistributed",
        };
        let damping = self.damping.map_or("none".to_string(), |(a, b)| {
            format!("Rayleigh a = {a}, b = {b}")
        });
        let paper = self.impact == ImpactCorrection::Paper
            && self.mass == MassMatrix::Consistent
            && self.damping.is_none();
        format!(
            "scheme: impact correction {impact}, mass {mass}, damping {damping}{}",
            if paper { " (the paper's)" } else { "" }
        )
    }
}

/// The root directory for results: `--out DIR` on the command line, or
/// `out` (see [`Options`]).
pub fn output_root() -> Result<PathBuf, String> {
    Ok(Options::from_args()?.root)
}

/// The elements of a body as quadrilaterals of their corners (a
/// triangle's last corner repeated), displaced by `displacement` (two
/// values per node) times `scale`.
pub fn element_outlines(mesh: &Mesh, displacement: &[f64], scale: f64) -> Vec<[[f64; 2]; 4]> {
    mesh.elements()
        .iter()
        .map(|element| {
            let corners = element.corners();
            std::array::from_fn(|a| {
                let n = corners[a.min(corners.len() - 1)];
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
    (0..mesh.element_count())
        .map(|e| {
            let coords = mesh.element_coordinates(e).expect("element exists");
            let element = mesh.elements()[e];
            let local: Vec<f64> = element
                .nodes()
                .iter()
                .flat_map(|&n| [displacement[2 * n], displacement[2 * n + 1]])
                .collect();
            element_stress_at_centroid(element.kind(), &coords, material, &local)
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
    let u = simulation.body_displacement(0).expect("body 0 exists");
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

/// The energy balance of a trapezoidal run, relative to its largest term
/// (for these impacts, the initial energy): `(kinetic + elastic) -
/// initial - works`, which is zero to round-off for the trapezoidal rule.
pub fn energy_imbalance(simulation: &Simulation) -> f64 {
    simulation.energies().relative_residual()
}

/// Show `progress`'s report of `simulation` on stderr when one is due
/// (nothing with `--quiet`, where `progress` is `None`).
pub fn report(
    progress: &mut Option<contact2d::output::Progress>,
    name: &str,
    simulation: &contact2d::problem::Simulation,
) {
    if let Some(report) = progress.as_mut().and_then(|p| p.update(simulation)) {
        eprintln!("{name}: {report}");
    }
}
