//! # A rubber seal pressed onto a rigid flat: the locking-free Q4 against the standard one
//!
//! ```text
//! cargo run --release --example rubber_seal [-- --out DIR]
//! ```
//!
//! ## The model
//!
//! The cross-section of a rubber cord seal (an O-ring's cord, radius R =
//! 1 m, plane strain, E = 1 Pa, nearly incompressible) pressed by a uniform
//! pressure on its mid-plane onto a rigid flat, frictionless, solved
//! statically (`Simulation::solve_static`: one factorization, one LCP).
//! The mesh and the load are those of `examples/hertz.rs` (half model by
//! symmetry, bilinear quadrilaterals, 10 elements on the contact's
//! half-width, graded beyond; `examples/common/hertz.rs`), the load chosen
//! so that Hertz's half-width is `a = sqrt(4 P R / (pi E*)) = 0.05 R` with
//! `E* = E / (1 - nu^2)`: Hertz's solution holds for an incompressible
//! body too, so it is the reference at every nu.
//!
//! Each nu in 0.3, 0.49, 0.499 and 0.4999 is solved twice: with the
//! default material (`VolumetricIntegration::Automatic`: above nu = 0.4 in
//! plane strain, selective reduced integration of the Q4's volumetric
//! part), and with the standard, fully integrated Q4
//! (`VolumetricIntegration::Full`).
//!
//! ## What to expect
//!
//! At nu = 0.3 the two are the same element (bit for bit): +0.07 % in a,
//! -0.03 % in p0. As nu grows the standard Q4 locks: too stiff in volume
//! change, it carries the load on a narrower patch at a higher pressure
//! (a -2.2 % and p0 +8.4 % at nu = 0.499; a -26 % and p0 +53 % at
//! 0.4999), while the default element stays within 0.15 % of Hertz in
//! both up to nu = 0.4999. The vertical force balance is exact (to
//! round-off) for both: locking is an error of the stiffness, not of
//! equilibrium.
//!
//! ## What it writes
//!
//! `out/rubber_seal/`: `summary.csv` (nu, formulation, a / a_Hertz - 1,
//! p0 / p0_Hertz - 1, the vertical force balance), `pressure.csv` (x / a,
//! p / p0 of Hertz, and of both formulations at nu = 0.4999) and the
//! figure `pressure.{svg,png}`.

mod common;

use std::error::Error;
use std::fmt::Write as _;

use common::hertz::{cylinder_mesh, fit, nodal_pressure, A, E, R};
use common::model::Options;
use common::plot::{line_chart, LineChart, LineStyle, Series};
use contact2d::material::VolumetricIntegration;
use contact2d::prelude::*;

/// Elements on Hertz's half-width.
const ELEMENTS_ON_A: usize = 10;

/// One static solve: the nodal pressures `(x, p)` of the contact pairs,
/// and the vertical resultant over the applied load.
struct Solved {
    pressure: Vec<(f64, f64)>,
    force_balance: f64,
}

/// The load per unit length giving Hertz's half-width `A`, and Hertz's
/// peak pressure.
fn hertz_load(nu: f64) -> (f64, f64) {
    let e_star = E / (1.0 - nu * nu);
    let load = std::f64::consts::PI * A * A * e_star / (4.0 * R);
    (load, 2.0 * load / (std::f64::consts::PI * A))
}

fn solve(nu: f64, integration: VolumetricIntegration) -> Result<Solved, Box<dyn Error>> {
    let (mesh, candidates) = cylinder_mesh(ELEMENTS_ON_A);
    let rubber = Isotropic {
        youngs_modulus: E,
        poissons_ratio: nu,
        density: 1.0,
    };
    let material = Material::plane_strain(rubber, 1.0)?.with_volumetric_integration(integration);
    let (load, _) = hertz_load(nu);
    let width = 0.8 * R;
    let mut body = Body::new(mesh.clone(), material)
        .with_load(Load::traction(Edge::Top, [0.0, -0.5 * load / width]));
    // Symmetry: the mid-plane x = 0 moves only vertically.
    for k in mesh.edge_nodes(Edge::Left)? {
        body = body.with_prescribed_displacement(k, 0, 0.0);
    }
    let mut simulation = DynamicContactProblem::builder()
        .body(body)
        .rigid_obstacle(Obstacle::floor(0.0)?, 0, candidates, 0.0)
        .with_time_step(1.0)
        .build()?;
    let solution = simulation.solve_static()?;
    let contact = simulation.contact();
    let xs: Vec<f64> = (0..contact.len())
        .map(|j| contact.first_node_dofs(j).reference[0])
        .collect();
    let pn = &solution.contact.normal_force;
    Ok(Solved {
        pressure: nodal_pressure(&xs, pn),
        force_balance: pn.iter().sum::<f64>() / (0.5 * load),
    })
}

fn main() -> std::process::ExitCode {
    common::model::exit_code(run())
}

fn run() -> Result<(), Box<dyn Error>> {
    let options = Options::from_args()?.without_refinement("rubber_seal")?;
    let root = options.root.join("rubber_seal");
    println!(
        "rubber_seal: a rubber cord (plane strain) pressed onto a rigid flat, static; Hertz's a = {A} R, {ELEMENTS_ON_A} Q4 on a"
    );
    let mut summary = String::from("nu,formulation,error_a,error_p0,force_balance\n");
    let mut at_limit = Vec::new();
    println!("    nu  formulation             a/a_H - 1   p0/p0_H - 1   force balance");
    for nu in [0.3, 0.49, 0.499, 0.4999] {
        let (_, p0_hertz) = hertz_load(nu);
        for (name, integration) in [
            ("default (automatic)", VolumetricIntegration::Automatic),
            ("standard (full)", VolumetricIntegration::Full),
        ] {
            let solved = solve(nu, integration)?;
            let (a, p0) = fit(&solved.pressure);
            let (error_a, error_p0) = (a / A - 1.0, p0 / p0_hertz - 1.0);
            println!(
                "{nu:>6}  {name:<22} {:>+9.2} % {:>+11.2} %   {:.12}",
                100.0 * error_a,
                100.0 * error_p0,
                solved.force_balance
            );
            writeln!(
                summary,
                "{nu},{name},{error_a:.6e},{error_p0:.6e},{:.12}",
                solved.force_balance
            )?;
            if nu == 0.4999 {
                let scaled: Vec<(f64, f64)> = solved
                    .pressure
                    .iter()
                    .map(|&(x, p)| (x / A, p / p0_hertz))
                    .collect();
                at_limit.push(scaled);
            }
        }
    }
    std::fs::create_dir_all(&root)?;
    std::fs::write(root.join("summary.csv"), summary)?;
    let hertz: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let s = 1.5 * i as f64 / 200.0;
            (s, (1.0 - s * s).max(0.0).sqrt())
        })
        .collect();
    let mut csv = String::from("x_over_a,formulation,p_over_p0_hertz\n");
    for (name, points) in ["default", "standard"].iter().zip(&at_limit) {
        for (s, p) in points {
            writeln!(csv, "{s:.6e},{name},{p:.6e}")?;
        }
    }
    std::fs::write(root.join("pressure.csv"), csv)?;
    let keep = |points: &[(f64, f64)]| -> Vec<(f64, f64)> {
        points.iter().copied().filter(|(s, _)| *s <= 1.5).collect()
    };
    line_chart(
        &root.join("pressure"),
        &LineChart {
            labels: [
                "rubber seal on a rigid flat, nu = 0.4999: contact pressure",
                "x / a (a: Hertz's half-width)",
                "p / p0 (p0: Hertz's peak pressure)",
            ],
            series: vec![
                Series::new("Hertz (exact)", hertz, LineStyle::Solid),
                Series::new(
                    "Q4 default (selective volumetric integration)",
                    keep(&at_limit[0]),
                    LineStyle::LineAndMarkers,
                ),
                Series::new(
                    "Q4 standard (full integration): locks",
                    keep(&at_limit[1]),
                    LineStyle::Dashed,
                ),
            ],
        },
    )?;
    println!("wrote {}", root.display());
    Ok(())
}
