//! Example 2 (oblique impact of a plate on a rigid wall): exact facts.

use contact2d::paper::{self, plate};
use contact2d::prelude::*;
use contact2d::reference::{bar_against_wall, Bar, WallImpactFacts};

fn run(mu: f64, mut each: impl FnMut(&Simulation)) -> Simulation {
    let mut sim = paper::oblique_plate(mu).unwrap().build().unwrap();
    each(&sim);
    sim.run_until(plate::STEPS as f64 * plate::TIME_STEP, &mut each)
        .unwrap();
    assert_eq!(sim.step_count(), plate::STEPS);
    sim
}

#[test]
fn frictionless_plate_is_one_dimensional() {
    let bottom: Vec<usize> = (0..=16).collect();
    let mut contact_end = None;
    let mut impulse = 0.0;
    let mut was_in_contact = false;
    run(0.0, |s| {
        let t = s.time();
        let u = s.displacement();
        // Horizontal displacement of every node is the rigid 0.1 t.
        for node in 0..u.len() / 2 {
            let expected = 0.1 * t;
            let ux = u[2 * node];
            assert!(
                (ux - expected).abs() <= 1e-9 * expected.max(1e-300),
                "node {node} at t = {t}: ux = {ux:e}, expected {expected:e}"
            );
        }
        // No bottom node below the wall beyond round-off.
        for &node in &bottom {
            let uy = u[2 * node + 1];
            assert!(uy >= -1e-12 * 0.04, "node {node} penetrates: {uy:e}");
        }
        let step = s.last_step();
        let a_in = step.contact.status[plate::POINT_A] != PairStatus::Open;
        if was_in_contact && !a_in && contact_end.is_none() {
            contact_end = Some(t - s.time_step());
        }
        was_in_contact |= a_in;
        let dt = s.time_step();
        impulse += step.contact.normal_force.iter().sum::<f64>() * dt;
        impulse += step.normal_impulse.iter().sum::<f64>();
        assert!(step.lcp_residual < 1e-9, "residual {:e}", step.lcp_residual);
    });
    let end = contact_end.expect("A separates");
    assert!(
        (end - 0.08).abs() <= 2.0 * plate::TIME_STEP + 1e-12,
        "contact at A ends at {end}"
    );
    // Continuum impulse: rho c v * width * thickness * 2H/c = 0.8 N x 0.08 s.
    let bar = Bar::new(plate::HEIGHT, plate::YOUNGS_MODULUS, plate::DENSITY, -0.1).unwrap();
    let facts = WallImpactFacts::of(&bar);
    let continuum =
        facts.contact_pressure * plate::WIDTH * plate::THICKNESS * facts.contact_duration;
    assert!((continuum - 0.064).abs() < 1e-12);
    let relative = (impulse - continuum) / continuum;
    eprintln!("total normal impulse {impulse:.6e} N s, continuum {continuum:.6e}, relative {relative:+.4}");
    assert!(relative.abs() < 0.05, "impulse {impulse} vs {continuum}");
}

#[test]
fn frictionless_plate_follows_bar_theory_on_average() {
    // The mean contact pressure over the contact phase against the exact
    // bar solution (method of characteristics, 8 cells = the mesh rows).
    let bar = Bar::new(plate::HEIGHT, plate::YOUNGS_MODULUS, plate::DENSITY, -0.1).unwrap();
    let reference = bar_against_wall(&bar, 8, 0.2).unwrap();
    let facts = WallImpactFacts::of(&bar);
    let exact_mean = reference.mean_pressure(0.0, facts.contact_duration);
    assert!((exact_mean - 1000.0).abs() < 1e-9);
    let mut pressure_integral = 0.0;
    run(0.0, |s| {
        if s.step_count() > 0 && s.time() <= facts.contact_duration + 1e-12 {
            let force: f64 = s.last_step().contact.normal_force.iter().sum::<f64>();
            let impulse: f64 = s.last_step().normal_impulse.iter().sum::<f64>();
            pressure_integral +=
                (force * s.time_step() + impulse) / (plate::WIDTH * plate::THICKNESS);
        }
    });
    let mean = pressure_integral / facts.contact_duration;
    eprintln!("mean contact pressure over [0, 2H/c]: {mean:.2} Pa (bar theory {exact_mean:.2})");
    assert!((mean - exact_mean).abs() < 0.05 * exact_mean);
}

#[test]
fn friction_obeys_coulomb_at_every_pair_and_step() {
    for mu in [0.1, 0.4] {
        let mut slipping_seen = 0;
        let mut sticking_seen = 0;
        let sim = run(mu, |s| {
            let c = &s.last_step().contact;
            let force_scale = c.normal_force.iter().fold(0.0_f64, |m, p| m.max(p.abs()));
            for j in 0..c.status.len() {
                let (pn, pt) = (c.normal_force[j], c.tangential_force[j]);
                assert!(pn >= -1e-9 * force_scale);
                assert!(
                    pt.abs() <= mu * pn + 1e-9 * force_scale.max(f64::MIN_POSITIVE),
                    "mu = {mu}, pair {j}, t = {}: |Pt| = {} > mu Pn = {}",
                    s.time(),
                    pt.abs(),
                    mu * pn
                );
                match c.status[j] {
                    PairStatus::Slip => {
                        slipping_seen += 1;
                        assert!(
                            (pt.abs() - mu * pn).abs() <= 1e-9 * force_scale,
                            "slipping pair {j}: |Pt| = {}, mu Pn = {}",
                            pt.abs(),
                            mu * pn
                        );
                        // Pt opposes the slip.
                        assert!(
                            pt * c.slip[j] <= 0.0,
                            "pair {j}: Pt {pt:e} slip {:e}",
                            c.slip[j]
                        );
                    }
                    PairStatus::Stick => sticking_seen += 1,
                    PairStatus::Open => {
                        assert!(pn.abs() <= 1e-9 * force_scale.max(f64::MIN_POSITIVE))
                    }
                }
            }
            assert!(s.last_step().lcp_residual < 1e-9);
        });
        // With mu = 0.1 the largest friction impulse, mu x 0.064 N s, cannot stop
        // the tangential momentum 0.32 kg x 0.1 m/s: every pair slips. With
        // mu = 0.4 parts of the contact stick (the paper's Fig. 10).
        eprintln!("mu = {mu}: {slipping_seen} slipping and {sticking_seen} sticking pair-steps");
        assert!(slipping_seen > 0);
        assert_eq!(
            sticking_seen > 0,
            mu > 0.2,
            "mu = {mu}: {sticking_seen} sticking pair-steps"
        );
        // Friction slows the horizontal motion of A.
        let ux = sim.node_displacement(0, plate::POINT_A).unwrap()[0];
        assert!(ux < 0.1 * 0.2, "mu = {mu}: U_x(A) = {ux}");
    }
}

#[test]
fn energy_balance_holds_at_every_step() {
    // Trapezoidal rule: kinetic + elastic - initial = contact work + impulse
    // energy change (no external load), to round-off, with and without friction.
    for mu in plate::FRICTIONS {
        let mut initial = None;
        run(mu, |s| {
            let e = s.energies();
            let e0 = *initial.get_or_insert(e.total());
            let balance =
                e.total() - e0 - e.contact_work - e.impulse_energy_change - e.external_work;
            assert!(
                balance.abs() < 1e-10 * e0,
                "mu = {mu}, t = {}: imbalance {balance:e}",
                s.time()
            );
        });
    }
}
