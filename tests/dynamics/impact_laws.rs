//! The impact options of issue 13 (`ImpactCorrection::Complementarity`,
//! `MassMatrix::Redistributed`) against the exact bar solutions of
//! `contact2d::reference`.

use contact2d::assembly::MassMatrix;
use contact2d::integrator::ImpactCorrection;
use contact2d::prelude::*;
use contact2d::reference::{bar_against_wall, Bar, WallImpactFacts};

const LENGTH: f64 = 0.1;
const WIDTH: f64 = 0.01;
const E: f64 = 1.0e4;
const RHO: f64 = 1.0e4;
const V0: f64 = 0.1;
const CELLS: usize = 100;

/// A bar `[0, L] x [0, w]` (`CELLS x 1` elements, nu = 0) touching the
/// wall `x = 0` with its left nodes at `t = 0`, moving at `-V0`;
/// trapezoidal rule with one element crossed per step.
fn bar(impact: ImpactCorrection, mass: MassMatrix) -> Simulation {
    let mesh = Mesh::rectangle([0.0, 0.0], [LENGTH, WIDTH], CELLS, 1).unwrap();
    let left = mesh.edge_nodes(Edge::Left).unwrap();
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: E,
            poissons_ratio: 0.0,
            density: RHO,
        },
        1.0,
    )
    .unwrap();
    let wall = Obstacle::half_plane([0.0, 0.0], [1.0, 0.0]).unwrap();
    let dt = LENGTH / CELLS as f64 / (E / RHO).sqrt();
    DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_initial_velocity([-V0, 0.0]))
        .rigid_obstacle(wall, 0, left, 0.0)
        .with_integrator(
            KimKwak::trapezoidal()
                .with_impact_correction(impact)
                .with_mass_matrix(mass),
        )
        .with_time_step(dt)
        .build()
        .unwrap()
}

/// What a run of the bar measured.
#[derive(Debug)]
struct BarRun {
    /// Total energy after release relative to the initial, minus one.
    energy_change: f64,
    /// Largest energy gain of one step with a contact force or impulse,
    /// relative to the initial energy (the steps of free flight before and
    /// after show the trapezoidal rule's round-off, about 1e-12 over a few
    /// hundred steps, whatever the impact option).
    largest_gain: f64,
    /// Contact duration, s (first to last step with a contact force).
    duration: f64,
    /// Mean contact stress over [0, 2L/c], Pa.
    mean_stress: f64,
    /// Most tensile normal impulse (negative: tensile), N s.
    least_impulse: f64,
}

fn run_bar(impact: ImpactCorrection, mass: MassMatrix) -> BarRun {
    let mut sim = bar(impact, mass);
    let b = Bar::new(LENGTH, E, RHO, -V0).unwrap();
    let facts = WallImpactFacts::of(&b);
    let dt = sim.time_step();
    let initial = sim.initial_energy();
    let (mut last_total, mut largest_gain) = (initial, f64::NEG_INFINITY);
    let (mut first, mut last) = (None, None);
    let (mut integral, mut least_impulse) = (0.0, 0.0_f64);
    let steps = (3.0 * facts.contact_duration / dt).round() as usize;
    for _ in 0..steps {
        let outcome = sim.step().unwrap().clone();
        let force: f64 = outcome.contact.normal_force.iter().sum();
        let impulse: f64 = outcome.normal_impulse.iter().sum();
        least_impulse =
            least_impulse.min(outcome.normal_impulse.iter().copied().fold(0.0, f64::min));
        let t = sim.time();
        if force > 0.0 || impulse > 0.0 {
            first.get_or_insert(t - dt);
            last = Some(t);
        }
        if t <= facts.contact_duration + 1e-9 * dt {
            integral += (force * dt + impulse) / WIDTH;
        }
        let total = sim.energies().total();
        if std::env::var("IMPACT_DEBUG").is_ok() && (total - last_total) / initial > 1e-13 {
            let o = sim.last_step();
            eprintln!(
                "t = {t:.4}: gain {:e}, impulse dK {:e}, contact work {:e}, Pn {:?}, Phi {:?}",
                (total - last_total) / initial,
                o.impulse_energy_change / initial,
                o.contact_work / initial,
                o.contact.normal_force,
                o.normal_impulse
            );
        }
        if force > 0.0 || impulse != 0.0 {
            largest_gain = largest_gain.max((total - last_total) / initial);
        }
        last_total = total;
    }
    BarRun {
        energy_change: last_total / initial - 1.0,
        largest_gain,
        duration: last.unwrap() - first.unwrap(),
        mean_stress: integral / facts.contact_duration,
        least_impulse,
    }
}

fn facts() -> WallImpactFacts {
    WallImpactFacts::of(&Bar::new(LENGTH, E, RHO, -V0).unwrap())
}

#[test]
fn redistributed_mass_conserves_the_energy_of_a_bar_on_a_wall() {
    let run = run_bar(ImpactCorrection::Paper, MassMatrix::Redistributed);
    eprintln!("redistributed: {run:?}");
    // The impact correction is skipped with massless contact nodes: the
    // complementarity law changes nothing.
    let combined = run_bar(ImpactCorrection::Complementarity, MassMatrix::Redistributed);
    assert_eq!(combined.energy_change, run.energy_change);
    assert_eq!(combined.mean_stress, run.mean_stress);
    let facts = facts();
    let exact = bar_against_wall(&Bar::new(LENGTH, E, RHO, -V0).unwrap(), CELLS, 0.5).unwrap();
    let exact_mean = exact.mean_pressure(0.0, facts.contact_duration);
    assert!(run.energy_change.abs() < 1e-4, "{run:?}");
    assert!(run.largest_gain <= 1e-12, "{run:?}");
    assert!(
        (run.duration - facts.contact_duration).abs() < 0.01 * facts.contact_duration,
        "{run:?} vs {}",
        facts.contact_duration
    );
    assert!(
        (run.mean_stress - exact_mean).abs() < 0.01 * exact_mean,
        "{run:?} vs {exact_mean}"
    );
}

#[test]
fn the_complementarity_law_never_pulls_nor_adds_energy() {
    for mass in [MassMatrix::Consistent, MassMatrix::Lumped] {
        let run = run_bar(ImpactCorrection::Complementarity, mass);
        let paper = run_bar(ImpactCorrection::Paper, mass);
        eprintln!("{mass:?}: complementarity {run:?}\n  paper {paper:?}");
        assert!(run.least_impulse >= 0.0, "{run:?}");
        assert!(run.largest_gain <= 1e-12, "{run:?}");
        assert!(run.energy_change < 0.0, "{run:?}");
    }
}

/// Example 1 with the given options: the first release (all pairs
/// open), the time the total contact force first falls below half of bar
/// theory's after the plateau (the middle of the unloading), and the
/// largest momentum change relative to the initial momentum.
fn rods_release(impact: ImpactCorrection, mass: MassMatrix) -> (f64, f64, f64) {
    use contact2d::paper::{self, rods};
    let builder = paper::rod_impact(KimKwak::trapezoidal()).unwrap();
    let settings = builder
        .integrator_settings()
        .with_impact_correction(impact)
        .with_mass_matrix(mass);
    let mut sim = builder.with_integrator(settings).build().unwrap();
    let p0 = sim.momentum()[0];
    let half = 0.5 * rods::bar_theory_stress() * rods::WIDTH * rods::THICKNESS;
    let (mut release, mut unloading, mut drift) = (None, None, 0.0_f64);
    // The release comes before 60 us: 100 steps of 0.621 us.
    for _ in 0..100 {
        sim.step().unwrap();
        drift = drift.max((sim.momentum()[0] - p0).abs() / p0);
        let step = sim.last_step();
        let open = step.contact.status.iter().all(|&s| s == PairStatus::Open);
        let force: f64 = step.contact.normal_force.iter().sum();
        let t = sim.time() - sim.time_step();
        if release.is_none() && open {
            release = Some(t);
        }
        if unloading.is_none() && t > 20e-6 && force < half {
            unloading = Some(t);
        }
    }
    (
        release.expect("the rods release"),
        unloading.expect("the rods unload"),
        drift,
    )
}

#[test]
fn example_1_release_and_momentum_with_each_option() {
    let theory = contact2d::paper::rods::bar_theory_release();
    let mut runs = vec![];
    for (impact, mass) in [
        (ImpactCorrection::Paper, MassMatrix::Consistent),
        (ImpactCorrection::None, MassMatrix::Consistent),
        (ImpactCorrection::Complementarity, MassMatrix::Consistent),
        (ImpactCorrection::Paper, MassMatrix::Redistributed),
    ] {
        let (release, unloading, drift) = rods_release(impact, mass);
        eprintln!(
            "{impact:?}, {mass:?}: first release {:.2} us, half unloaded {:.2} us (bar theory {:.2} us), momentum drift {drift:.1e}",
            release * 1e6,
            unloading * 1e6,
            theory * 1e6
        );
        assert!(
            drift < 1e-12,
            "{impact:?}, {mass:?}: momentum drift {drift:e}"
        );
        runs.push((release, unloading));
    }
    // The complementarity law's impulses are the paper's here (all
    // compressive).
    assert_eq!(runs[2], runs[0]);
    // Measured: every scheme with impulses (and the redistributed mass)
    // is half unloaded at 39.74 us, the last pair opening at the end of a
    // ramp of the force (42.85 us, 43.47 us redistributed); without
    // impulses the force chatters (all pairs open for a step at 39.12 us,
    // below half the plateau at 20.49 us).
    let (_, unloading) = runs[3];
    assert!((unloading - theory).abs() < 0.05 * theory, "{runs:?}");
}

#[test]
fn example_2_rebounds_faster_with_redistributed_mass() {
    use contact2d::paper::{self, plate};
    let rebound_and_pressure = |mass: MassMatrix| {
        let builder = paper::oblique_plate(0.0).unwrap();
        let settings = builder.integrator_settings().with_mass_matrix(mass);
        let mut sim = builder.with_integrator(settings).build().unwrap();
        let m = sim.momentum()[0] / plate::INITIAL_VELOCITY[0];
        let mut impulse = 0.0;
        for _ in 0..plate::STEPS {
            let outcome = sim.step().unwrap();
            let force: f64 = outcome.contact.normal_force.iter().sum();
            let phi: f64 = outcome.normal_impulse.iter().sum();
            if sim.time() <= 0.08 + 1e-9 {
                impulse += force * sim.time_step() + phi;
            }
        }
        let pressure = impulse / (0.08 * plate::WIDTH * plate::THICKNESS);
        (sim.momentum()[1] / m, pressure)
    };
    let (paper_rebound, paper_pressure) = rebound_and_pressure(MassMatrix::Consistent);
    let (rebound, pressure) = rebound_and_pressure(MassMatrix::Redistributed);
    eprintln!(
        "rebound: paper {paper_rebound:.4} m/s, redistributed {rebound:.4} m/s; mean pressure over [0, 2H/c]: paper {paper_pressure:.1} Pa, redistributed {pressure:.1} Pa"
    );
    assert!(rebound >= 0.095, "{rebound}");
    // 967.7 Pa: 3.2 % short of bar theory's 1000 Pa (GetFEM: 966 Pa).
    assert!(pressure > paper_pressure && (pressure - 1000.0).abs() < 0.04 * 1000.0);
}

/// Example 2 (mu = 0, the paper's scheme) refined `r` times in space and
/// time: the mean contact pressure over [0, 2H/c] and the rebound velocity.
fn refined_plate(r: usize) -> (f64, f64) {
    use contact2d::paper::{self, plate};
    let mut sim = paper::oblique_plate_refined(0.0, r)
        .unwrap()
        .build()
        .unwrap();
    let m = sim.momentum()[0] / plate::INITIAL_VELOCITY[0];
    let mut impulse = 0.0;
    for _ in 0..plate::STEPS * r {
        let outcome = sim.step().unwrap();
        let force: f64 = outcome.contact.normal_force.iter().sum();
        let phi: f64 = outcome.normal_impulse.iter().sum();
        if sim.time() <= 0.08 + 1e-9 {
            impulse += force * sim.time_step() + phi;
        }
    }
    let pressure = impulse / (0.08 * plate::WIDTH * plate::THICKNESS);
    (pressure, sim.momentum()[1] / m)
}

#[test]
fn example_2_converges_to_bar_theory_under_refinement() {
    // Measured (docs/validation.md): 959.8 Pa and 0.0920 m/s at R = 1,
    // 974.6 Pa and 0.0954 m/s at R = 2 (983.9 / 0.0972 at 4, 989.9 /
    // 0.0983 at 8): the shortfall is the discretization's.
    let (p1, v1) = refined_plate(1);
    let (p2, v2) = refined_plate(2);
    eprintln!("R = 1: {p1:.1} Pa, {v1:.4} m/s; R = 2: {p2:.1} Pa, {v2:.4} m/s");
    let (e1, e2) = ((p1 - 1000.0).abs(), (p2 - 1000.0).abs());
    assert!(e2 < 0.7 * e1, "pressure errors {e1} -> {e2}");
    let (r1, r2) = ((v1 - 0.1).abs(), (v2 - 0.1).abs());
    assert!(r2 < 0.7 * r1, "rebound errors {r1} -> {r2}");
}

#[test]
fn example_3_has_no_closing_spikes_with_redistributed_mass() {
    use contact2d::paper::{self, round};
    let builder = paper::round_plate().unwrap();
    let settings = builder
        .integrator_settings()
        .with_mass_matrix(MassMatrix::Redistributed);
    let mut sim = builder.with_integrator(settings).build().unwrap();
    let initial = sim.initial_energy();
    let mut forces: Vec<Vec<f64>> = vec![];
    let mut last_total = initial;
    for _ in 0..round::STEPS {
        let outcome = sim.step().unwrap();
        forces.push(outcome.contact.normal_force.clone());
        let total = sim.energies().total();
        assert!(total - last_total <= 1e-12 * initial, "t = {}", sim.time());
        last_total = total;
    }
    let mut spikes = 0;
    for j in 0..forces[0].len() {
        let Some(k) = forces.iter().position(|f| f[j] > 0.0) else {
            continue;
        };
        if k + 1 < forces.len() && forces[k][j] > 1.5 * forces[k + 1][j] {
            eprintln!("pair {j}: {} then {}", forces[k][j], forces[k + 1][j]);
            spikes += 1;
        }
    }
    assert_eq!(spikes, 0);
}

/// A plate 2 mm inside the floor, moving down at 0.1 m/s: the energy
/// (kinetic + elastic) after the overlap is removed, relative to the
/// initial energy.
fn sunk_plate_energy(impact: ImpactCorrection) -> (f64, f64) {
    let mesh = Mesh::rectangle([0.0, -0.002], [0.08, 0.04], 4, 2).unwrap();
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0e4,
            poissons_ratio: 0.0,
            density: 1.0e4,
        },
        0.01,
    )
    .unwrap();
    let plate = Body::new(mesh, material).with_initial_velocity([0.0, -0.1]);
    let bottom = plate.mesh().edge_nodes(Edge::Bottom).unwrap();
    let mut sim = DynamicContactProblem::builder()
        .body(plate)
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, bottom, 0.0)
        .with_integrator(KimKwak::trapezoidal().with_impact_correction(impact))
        .with_time_step(1e-3)
        .allow_initial_penetration()
        .build()
        .unwrap();
    let initial = sim.initial_energy();
    sim.step().unwrap();
    let gap = sim
        .last_step()
        .contact
        .gap
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    (sim.energies().total() / initial - 1.0, gap)
}

#[test]
fn a_penetrating_body_with_each_impact_law() {
    for impact in [
        ImpactCorrection::Paper,
        ImpactCorrection::Complementarity,
        ImpactCorrection::None,
    ] {
        let (gain, gap) = sunk_plate_energy(impact);
        eprintln!("{impact:?}: energy gain of the first step {gain:+.3e} of the initial, smallest gap {gap:e}");
        // Every law pushes the nodes out in the first step (the LCP asks
        // gap3 >= 0).
        assert!(gap >= -1e-9 * 0.002, "{impact:?}: {gap}");
    }
}

/// A steel block (0.2 x 0.1 m, 8 x 4 elements) pressed by 1 MPa, landing
/// at (0.5, -0.5) m/s on a rigid floor with friction `mu`, under gravity
/// (the block of the friction thresholds, `docs/theory.md` section 4), with
/// the complementarity law.
fn landing_block(mu: f64) -> Simulation {
    let (block, bottom) = crate::pressed_block::pressed_block();
    let block = block.with_initial_velocity([0.5, -0.5]);
    DynamicContactProblem::builder()
        .body(block)
        .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, bottom, mu)
        .with_integrator(
            KimKwak::trapezoidal().with_impact_correction(ImpactCorrection::Complementarity),
        )
        .with_time_step(1e-5)
        .with_gravity([0.0, -9.81])
        .build()
        .unwrap()
}

#[test]
fn the_complementarity_law_lands_a_sliding_block_at_every_friction() {
    // Before the fix, steps failed ("unverified solution: residual 1")
    // at step 171 for mu = 0.2, 2 for 0.5, 133 for 1: the impulse LCP of
    // pairs in persistent contact had normal rows of round-off (1e-16
    // m/s) next to sliding velocities of 0.1 m/s, and Lemke's method
    // could not resolve the sign of the round-off. Skipping the LCP only
    // when every normal row is round-off is not enough: mu = 0.5 then
    // fails at step 124, an LCP with approaching pairs and pairs of
    // round-off rows together.
    for mu in [0.2, 0.5, 1.0] {
        let mut sim = landing_block(mu);
        let initial = sim.initial_energy();
        let (mut impulses, mut largest_gain) = (0, f64::NEG_INFINITY);
        for k in 1..=200 {
            let outcome = sim
                .step()
                .unwrap_or_else(|e| panic!("mu = {mu}, step {k}: {e}"));
            assert!(
                outcome.normal_impulse.iter().all(|&phi| phi >= 0.0),
                "mu = {mu}, step {k}: {:?}",
                outcome.normal_impulse
            );
            if outcome.normal_impulse.iter().any(|&phi| phi != 0.0) {
                impulses += 1;
            }
            largest_gain = largest_gain.max(outcome.impulse_energy_change / initial);
        }
        eprintln!(
            "mu = {mu}: {impulses} steps with impulses, largest impulse energy change {largest_gain:e} of the initial energy"
        );
        assert!(largest_gain <= 1e-12, "mu = {mu}: {largest_gain:e}");
    }
}
