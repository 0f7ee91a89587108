//! The pair filter changes the cost, not the results: every run of the
//! three paper examples gives the same history with and without it (to
//! round-off: the LCPs differ in size, so their arithmetic does), and the
//! filtered LCPs are smaller.

use contact2d::paper::{self, plate, rods, round};
use contact2d::prelude::*;
use contact2d::problem::DynamicContactProblemBuilder;

struct Record {
    displacement: Vec<Vec<f64>>,
    normal_force: Vec<Vec<f64>>,
    tangential_force: Vec<Vec<f64>>,
    status: Vec<Vec<PairStatus>>,
    lcp_unknowns: usize,
}

fn record(builder: DynamicContactProblemBuilder, steps: usize, filter: bool) -> Record {
    let settings = builder.integrator_settings().with_pair_filter(filter);
    let mut simulation = builder.with_integrator(settings).build().unwrap();
    let t_end = steps as f64 * simulation.time_step();
    let mut r = Record {
        displacement: vec![],
        normal_force: vec![],
        tangential_force: vec![],
        status: vec![],
        lcp_unknowns: 0,
    };
    simulation
        .run_until(t_end, |s| {
            let step = s.last_step();
            r.displacement.push(s.displacement().to_vec());
            r.normal_force.push(step.contact.normal_force.clone());
            r.tangential_force
                .push(step.contact.tangential_force.clone());
            r.status.push(step.contact.status.clone());
            r.lcp_unknowns += step.lcp_dimension;
        })
        .unwrap();
    r
}

fn max_abs(v: &[Vec<f64>]) -> f64 {
    v.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()))
}

fn same_history(name: &str, builder: impl Fn() -> DynamicContactProblemBuilder, steps: usize) {
    let with = record(builder(), steps, true);
    let without = record(builder(), steps, false);
    let (u_scale, f_scale) = (
        max_abs(&without.displacement),
        max_abs(&without.normal_force),
    );
    for k in 0..steps {
        for (a, b) in with.displacement[k].iter().zip(&without.displacement[k]) {
            assert!(
                (a - b).abs() <= 1e-11 * u_scale,
                "{name}, step {k}: displacement {a} vs {b}"
            );
        }
        for (a, b) in with.normal_force[k].iter().zip(&without.normal_force[k]) {
            assert!(
                (a - b).abs() <= 1e-9 * f_scale,
                "{name}, step {k}: Pn {a} vs {b}"
            );
        }
        for (a, b) in with.tangential_force[k]
            .iter()
            .zip(&without.tangential_force[k])
        {
            assert!(
                (a - b).abs() <= 1e-9 * f_scale,
                "{name}, step {k}: Pt {a} vs {b}"
            );
        }
        assert_eq!(with.status[k], without.status[k], "{name}, step {k}");
    }
    eprintln!(
        "{name}: LCP unknowns summed over the steps: {} with the filter, {} without",
        with.lcp_unknowns, without.lcp_unknowns
    );
    assert!(with.lcp_unknowns <= without.lcp_unknowns);
}

#[test]
fn the_filter_does_not_change_the_histories() {
    same_history(
        "rods, undamped",
        || paper::rod_impact(KimKwak::trapezoidal()).unwrap(),
        rods::STEPS,
    );
    same_history(
        "rods, damped",
        || paper::rod_impact(KimKwak::new(rods::DAMPED_BETA, rods::DAMPED_GAMMA).unwrap()).unwrap(),
        rods::STEPS,
    );
    for mu in plate::FRICTIONS {
        same_history(
            &format!("plate, mu = {mu}"),
            || paper::oblique_plate(mu).unwrap(),
            plate::STEPS,
        );
    }
    same_history(
        "round plate",
        || paper::round_plate().unwrap(),
        round::STEPS,
    );
}
