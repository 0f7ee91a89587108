//! Example 1 (longitudinal impact of two rods): momentum and bar theory.

use contact2d::paper::{self, rods};
use contact2d::prelude::*;

fn contact_stress(s: &Simulation) -> f64 {
    s.last_step().contact.normal_force.iter().sum::<f64>() / (rods::WIDTH * rods::THICKNESS)
}

#[test]
fn momentum_is_conserved_and_the_plateau_matches_bar_theory() {
    for integrator in [
        KimKwak::trapezoidal(),
        KimKwak::new(rods::DAMPED_BETA, rods::DAMPED_GAMMA).unwrap(),
    ] {
        let mut sim = paper::rod_impact(integrator).unwrap().build().unwrap();
        let p0 = sim.momentum();
        let expected =
            rods::DENSITY * rods::LENGTH_1 * rods::WIDTH * rods::THICKNESS * rods::INITIAL_VELOCITY;
        assert!((p0[0] - expected).abs() < 1e-12 * expected);
        let release = rods::bar_theory_release();
        let mut impulse_over_plateau = 0.0;
        let mut worst_momentum: f64 = 0.0;
        let mut worst_residual: f64 = 0.0;
        sim.run_until(rods::STEPS as f64 * rods::TIME_STEP, |s| {
            let p = s.momentum();
            worst_momentum = worst_momentum.max((p[0] - p0[0]).abs().max(p[1].abs()) / p0[0]);
            worst_residual = worst_residual.max(s.last_step().lcp_residual);
            // The impulse over a step is Pn dt plus the impact impulses.
            let t_start = s.time() - s.time_step();
            let overlap = (s.time().min(release) - t_start).max(0.0);
            let phi: f64 = s.last_step().normal_impulse.iter().sum();
            let area = rods::WIDTH * rods::THICKNESS;
            if overlap > 0.0 {
                impulse_over_plateau +=
                    contact_stress(s) * overlap + phi / area * (overlap / s.time_step());
            }
        })
        .unwrap();
        assert_eq!(sim.step_count(), rods::STEPS);
        assert!(worst_momentum < 1e-9, "momentum drift {worst_momentum:e}");
        assert!(worst_residual < 1e-9, "LCP residual {worst_residual:e}");
        let mean = impulse_over_plateau / release;
        let theory = rods::bar_theory_stress();
        eprintln!(
            "gamma = {}: mean contact stress over [0, 2 L2/c0] = {:.3} MPa (bar theory {:.3} MPa, {:+.2}%)",
            integrator.gamma(),
            mean / 1e6,
            theory / 1e6,
            100.0 * (mean - theory) / theory
        );
        assert!((mean - theory).abs() < 0.05 * theory);
    }
}
