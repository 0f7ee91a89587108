//! The builder's default integrator ([`KimKwak::default`]) against what
//! users expect of it: a body that should come to rest after an impact
//! comes to rest (issue 23, item 6: with the paper's undamped trapezoidal
//! rule the block below creeps down the incline at 0.7 mm/s, its contact
//! chattering open and shut four times a step); no impulse adds energy
//! and a step whose pairs all stay closed solves one LCP (item 8: the
//! paper's impulses of a sliding block pull, add 0.14 J and run at 96 %
//! of the steps). The measurements are in `docs/validation.md`, "The
//! builder's defaults".

use contact2d::integrator::ImpactCorrection;
use contact2d::prelude::*;
use contact2d::problem::DynamicContactProblemBuilder;

use crate::two_blocks;

/// A 4 cm x 2 cm block (8 x 4 elements, E = 100 MPa, nu = 0.3,
/// rho = 1000 kg/m^3, plane strain 1 cm) dropped from 1 mm onto a 10
/// degree incline with mu = 0.2 (tan 10 deg = 0.176 < mu: it must stop),
/// dt = 0.1 ms: the time step resolves none of the block's vibration
/// modes, which only the scheme's damping can remove. `None`: the
/// builder's default integrator.
fn incline(integrator: Option<KimKwak>) -> (Simulation, [f64; 2]) {
    let (builder, down) = incline_builder(integrator);
    (builder.build().unwrap(), down)
}

fn incline_builder(integrator: Option<KimKwak>) -> (DynamicContactProblemBuilder, [f64; 2]) {
    let angle = 10f64.to_radians();
    let (s, c) = angle.sin_cos();
    let mesh = Mesh::rectangle([0.0, 0.0], [0.04, 0.02], 8, 4).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let mesh = mesh
        .translated([0.0, 0.001])
        .unwrap()
        .rotated(angle, [0.0, 0.0])
        .unwrap();
    let material = Isotropic {
        youngs_modulus: 1e8,
        poissons_ratio: 0.3,
        density: 1000.0,
    };
    let body = Body::new(mesh, Material::plane_strain(material, 0.01).unwrap());
    let mut builder = DynamicContactProblem::builder()
        .body(body)
        .rigid_obstacle(
            Obstacle::half_plane([0.0, 0.0], [-s, c]).unwrap(),
            0,
            bottom,
            0.2,
        )
        .with_gravity([0.0, -9.81])
        .with_time_step(1e-4);
    if let Some(integrator) = integrator {
        builder = builder.with_integrator(integrator);
    }
    (builder, [-c, -s])
}

/// From 0.3 s to 0.5 s: the centre of mass's mean speed down the slope,
/// the pairs that open or close per step, and the largest relative
/// energy residual of the whole run.
fn settle(integrator: Option<KimKwak>) -> (f64, f64, f64) {
    let (mut sim, down) = incline(integrator);
    sim.run_until(0.3, |_| {}).unwrap();
    let start = sim.body_centre_of_mass(0).unwrap();
    let mut closed: Vec<bool> = Vec::new();
    let (mut changes, mut steps, mut residual) = (0usize, 0usize, 0.0f64);
    sim.run_until(0.5, |s| {
        let now: Vec<bool> = s
            .last_step()
            .contact
            .status
            .iter()
            .map(|status| *status != PairStatus::Open)
            .collect();
        if !closed.is_empty() {
            changes += now.iter().zip(&closed).filter(|(a, b)| a != b).count();
        }
        closed = now;
        steps += 1;
        residual = residual.max(s.energies().relative_residual().abs());
    })
    .unwrap();
    let end = sim.body_centre_of_mass(0).unwrap();
    let drift = ((end[0] - start[0]) * down[0] + (end[1] - start[1]) * down[1]) / 0.2;
    (drift, changes as f64 / steps as f64, residual)
}

#[test]
fn a_block_dropped_on_an_incline_below_the_friction_angle_comes_to_rest_with_the_defaults() {
    let (drift, chatter, residual) = settle(None);
    let (paper_drift, paper_chatter, _) = settle(Some(KimKwak::trapezoidal()));
    eprintln!(
        "incline: defaults drift {drift:.2e} m/s, {chatter:.3} status changes per step; \
         the paper's trapezoidal rule {paper_drift:.2e} m/s, {paper_chatter:.3}"
    );
    // At rest: not a micrometre in 0.2 s, and the contact no longer chatters.
    assert!(drift.abs() < 5e-6, "the block creeps at {drift:e} m/s");
    assert_eq!(chatter, 0.0, "pairs still open and close");
    // The damping's work is reported: the balance closes.
    assert!(residual < 1e-9, "energy residual {residual:e}");
    // The undamped scheme keeps the vibration the step cannot resolve.
    assert!(paper_drift > 1e-4, "{paper_drift:e}");
    assert!(paper_chatter > 1.0, "{paper_chatter}");
}

/// Per step of the sliding block of the surface tests (0.6 s): the
/// impulses' energy change, the most tensile normal impulse, whether a
/// pair closed that was open, and the LCPs solved.
fn slide(integrator: Option<KimKwak>, method: SurfaceMethod) -> Vec<(f64, f64, bool, usize)> {
    let (mut builder, _) = two_blocks::sliding_block(3.0, 0.2, method);
    if let Some(integrator) = integrator {
        builder = builder.with_integrator(integrator);
    }
    let mut sim = builder.build().unwrap();
    let mut closed = vec![false; sim.contact().len()];
    let mut steps = Vec::new();
    sim.run_until(0.6, |s| {
        let step = s.last_step();
        let status = &step.contact.status;
        // (A pair that closes may, in a step with an impulse, be open
        // again at its end; the first LCP decides, but a closed final
        // status at an open pair is one too.)
        let closing = status
            .iter()
            .zip(&closed)
            .any(|(status, &was)| *status != PairStatus::Open && !was);
        let most_tensile = step.normal_impulse.iter().fold(0.0f64, |m, &p| m.min(p));
        steps.push((
            step.impulse_energy_change,
            most_tensile,
            closing,
            step.lcp_solves,
        ));
        for (was, status) in closed.iter_mut().zip(status) {
            *was = *status != PairStatus::Open;
        }
        let residual = s.energies().relative_residual().abs();
        assert!(residual < 1e-9, "energy residual {residual:e}");
    })
    .unwrap();
    steps
}

#[test]
fn a_sliding_block_gains_no_energy_from_the_impulses_with_the_defaults() {
    for method in [SurfaceMethod::NodeToSegment, SurfaceMethod::Mortar] {
        let steps = slide(None, method);
        let gained = steps.iter().map(|s| s.0).fold(f64::NEG_INFINITY, f64::max);
        let tensile = steps.iter().map(|s| s.1).fold(0.0f64, f64::min);
        let paper = slide(Some(KimKwak::trapezoidal()), method);
        let paper_gain: f64 = paper.iter().map(|s| s.0.max(0.0)).sum();
        let paper_tensile = paper.iter().map(|s| s.1).fold(0.0f64, f64::min);
        eprintln!(
            "sliding block, {}: largest impulse energy change {gained:.2e} J, most tensile impulse \
             {tensile:.2e}; the paper's law adds {paper_gain:.2e} J, pulls {paper_tensile:.2e}",
            method.name()
        );
        assert!(gained <= 0.0, "an impulse added {gained:e} J");
        assert!(tensile >= 0.0, "a normal impulse pulls: {tensile:e}");
        assert!(paper_gain > 1e-2 && paper_tensile < 0.0);
    }
}

#[test]
fn a_step_whose_pairs_all_stay_closed_solves_one_lcp_with_the_defaults() {
    for method in [SurfaceMethod::NodeToSegment, SurfaceMethod::Mortar] {
        let steps = slide(None, method);
        let persistent: Vec<_> = steps.iter().filter(|s| !s.2 && s.3 > 0).collect();
        let corrected = persistent.iter().filter(|s| s.3 > 1).count();
        let per_step = steps.iter().map(|s| s.3).sum::<usize>() as f64 / steps.len() as f64;
        eprintln!(
            "sliding block, {}: {} of {} steps without a closing pair, {corrected} corrected; \
             {per_step:.2} LCPs per step",
            method.name(),
            persistent.len(),
            steps.len()
        );
        assert!(persistent.len() > steps.len() / 2);
        assert_eq!(corrected, 0, "impact corrections without an impact");
        assert!(per_step < 1.2, "{per_step} LCPs per step");
        // The paper's procedure corrects most of them.
        let paper = slide(Some(KimKwak::trapezoidal()), method);
        let paper_corrected = paper.iter().filter(|s| !s.2 && s.3 > 1).count();
        assert!(paper_corrected > steps.len() / 2, "{paper_corrected}");
    }
}

/// The setting is checked where it is used, naming it.
#[test]
fn an_invalid_high_frequency_damping_is_refused_at_build() {
    for ratio in [-0.1, f64::NAN, f64::INFINITY] {
        let (builder, _) =
            incline_builder(Some(KimKwak::default().with_high_frequency_damping(ratio)));
        let message = match builder.build() {
            Ok(_) => panic!("high_frequency_damping = {ratio} was accepted"),
            Err(error) => error.to_string(),
        };
        assert!(message.contains("high_frequency_damping"), "{message}");
    }
}

/// The paper's examples keep the paper's scheme: their builders set it.
#[test]
fn the_paper_examples_keep_the_paper_scheme() {
    use contact2d::paper;
    for builder in [
        paper::rod_impact(KimKwak::trapezoidal()).unwrap(),
        paper::oblique_plate(0.1).unwrap(),
        paper::round_plate().unwrap(),
    ] {
        let settings = builder.integrator_settings();
        assert_eq!(settings, KimKwak::trapezoidal());
        assert_eq!(settings.impact_correction(), ImpactCorrection::Paper);
        assert_eq!(settings.high_frequency_damping(), 0.0);
        assert!(settings.persistent_contact_impulses());
    }
}
