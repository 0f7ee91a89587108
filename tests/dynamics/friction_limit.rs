//! The measurement behind `Friction::MAX_COEFFICIENT` (`docs/theory.md`,
//! section 4, "How large `mu` may be"): for each model and impact law, the
//! smallest coefficient at which a run of 200 steps fails or its energy
//! diverges, and for static solves the smallest at which sticking pairs
//! are misread or the solve fails. These coefficients are above the limit,
//! so the measurement needs it lifted (a local edit of the constant); with
//! the limit in place the test only says so. Run with
//! `cargo test --release --test dynamics -- --ignored friction_thresholds --nocapture`.

use contact2d::prelude::*;
use contact2d::problem::DynamicContactProblemBuilder;

fn steel() -> Material {
    Material::plane_stress(
        Isotropic {
            youngs_modulus: 2.1e11,
            poissons_ratio: 0.3,
            density: 7800.0,
        },
        0.01,
    )
    .unwrap()
}

/// A body pressed by 1 MPa on its top, landing at (0.5, -0.5) m/s (under
/// gravity), or at rest and sheared by 0.1 MPa on its left edge for a
/// static solve (no gravity).
fn pressed(mesh: Mesh, dynamic: bool) -> Body {
    let body = Body::new(mesh, steel()).with_load(Load::pressure(Edge::Top, 1e6));
    if dynamic {
        body.with_initial_velocity([0.5, -0.5])
    } else {
        body.with_load(Load::traction(Edge::Left, [1e5, 0.0]))
    }
}

/// The models: a block 0.2 x 0.1 (8 x 4) on a floor; an upper block
/// 0.15 x 0.1 (5 x 3) on a lower 0.4 x 0.1 (8 x 2, bottom fixed) by a
/// surface contact; two stacked blocks with coincident nodes.
fn model(kind: usize, mu: f64, dynamic: bool) -> DynamicContactProblemBuilder {
    let mut b = DynamicContactProblem::builder();
    let lower = |b: &mut DynamicContactProblemBuilder, width: f64| {
        let mesh = Mesh::rectangle([0.0, -0.1], [width, 0.1], 8, 2).unwrap();
        let fixed = mesh.edge_nodes(Edge::Bottom).unwrap();
        b.add_body(Body::new(mesh, steel()).with_fixed_nodes(fixed))
    };
    let b = match kind {
        0 => {
            let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.1], 8, 4).unwrap();
            let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
            let block = b.add_body(pressed(mesh, dynamic));
            b.rigid_obstacle(Obstacle::floor(0.0).unwrap(), block, bottom, mu)
        }
        1 | 2 => {
            let lo = lower(&mut b, 0.4);
            let mesh = Mesh::rectangle([0.1, 0.0], [0.15, 0.1], 5, 3).unwrap();
            let up = b.add_body(pressed(mesh, dynamic));
            let method = [SurfaceMethod::NodeToSegment, SurfaceMethod::Mortar][kind - 1];
            b.surface_contact(
                Surface::edge(up, Edge::Bottom),
                Surface::edge(lo, Edge::Top),
                mu,
                method,
            )
        }
        _ => {
            let lo = lower(&mut b, 0.2);
            let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.1], 8, 4).unwrap();
            let up = b.add_body(pressed(mesh, dynamic));
            b.coincident_nodes(up, lo, [0.0, 1.0], mu)
        }
    };
    let b = b.time_step(1e-5);
    if dynamic {
        b.gravity([0.0, -9.81])
    } else {
        b
    }
}

const MODELS: [&str; 5] = [
    "block on a floor",
    "two blocks, node-to-segment",
    "two blocks, mortar",
    "coincident nodes",
    "Example 2",
];

/// 200 steps: the first that fails, or whose energy exceeds ten times what
/// the run was given.
fn dynamic_failure(kind: usize, mu: f64, law: ImpactCorrection) -> Option<String> {
    let integrator = KimKwak::trapezoidal().with_impact_correction(law);
    let builder = if kind == 4 {
        contact2d::paper::oblique_plate(mu).map(|b| b.integrator(integrator))
    } else {
        Ok(model(kind, mu, true).integrator(integrator))
    };
    let mut sim = match builder.and_then(|b| b.build()) {
        Ok(sim) => sim,
        Err(e) => return Some(format!("build: {e}")),
    };
    for k in 1..=200 {
        if let Err(e) = sim.step() {
            return Some(format!("step {k}: {e}"));
        }
        let e = sim.energies();
        if e.kinetic + e.elastic > 10.0 * (e.initial + e.external_work.abs()) {
            return Some(format!("step {k}: the energy diverges"));
        }
    }
    None
}

/// A static solve: the number of pairs labelled `Slip`, or the error.
fn static_solve(kind: usize, mu: f64) -> Result<usize, String> {
    let mut sim = model(kind, mu, false).build().map_err(|e| e.to_string())?;
    let solution = sim.solve_static().map_err(|e| e.to_string())?;
    Ok(solution
        .contact
        .status
        .iter()
        .filter(|s| **s == PairStatus::Slip)
        .count())
}

/// The first power of ten from 1 to 1e16 where `bad` holds, then bisected
/// to a factor 1.2.
fn threshold(bad: &dyn Fn(f64) -> bool) -> Option<(f64, f64)> {
    let first = (0..=16).map(|e| 10f64.powi(e)).find(|&mu| bad(mu))?;
    let (mut lo, mut hi) = (first / 10.0, first);
    while hi / lo > 1.2 {
        let mid = (lo * hi).sqrt();
        if bad(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some((lo, hi))
}

#[test]
#[ignore = "a measurement (about a minute); it needs the limit lifted"]
fn friction_thresholds() {
    let limit = Friction::MAX_COEFFICIENT;
    if Friction::coulomb(1e16).is_err() {
        println!(
            "Friction::MAX_COEFFICIENT = {limit} refuses the coefficients measured here; \
             lift it (a local edit) to measure"
        );
        return;
    }
    for (law, name) in [
        (ImpactCorrection::Paper, "paper"),
        (ImpactCorrection::Complementarity, "complementarity"),
    ] {
        for (kind, model) in MODELS.iter().enumerate() {
            let found = threshold(&|mu| dynamic_failure(kind, mu, law).is_some());
            let what = found.and_then(|(_, hi)| dynamic_failure(kind, hi, law));
            println!("{name}, {model}: first failure in {found:?}: {what:?}");
        }
    }
    for (kind, model) in MODELS.iter().enumerate().take(2) {
        let reference = static_solve(kind, 10.0).unwrap();
        let misread = threshold(&|mu| static_solve(kind, mu) != Ok(reference));
        let failure = threshold(&|mu| static_solve(kind, mu).is_err());
        println!("static, {model}: misread in {misread:?}, failure in {failure:?}");
    }
}
