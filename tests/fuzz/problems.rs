//! Whole problem descriptions, valid and invalid: one or two rectangular
//! bodies with random sizes, materials, initial fields, supports,
//! obstacles, pairs, loads, time steps, integrator settings and solvers,
//! built and run for a few steps. The build is a simulation or an error;
//! every `Ok` step leaves a finite state and a finite report; a failed
//! step leaves the state, the energies and the last step's report where
//! they were.
//!
//! Three more properties add one newer feature each to the same models:
//! surface contacts (`surfaces`), Rayleigh damping (`damping`) and the
//! impact options (`impacts`: the complementarity impact law and the
//! redistributed mass matrix).

use contact2d::assembly::MassMatrix;
use contact2d::integrator::{Factorization, ImpactCorrection};
use contact2d::output::{HistoryWriter, PairsWriter, Probe, ProbesWriter};
use contact2d::prelude::*;
use contact2d::problem::DynamicContactProblemBuilder;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::support::{finite, number};

/// A value of the model: in the CI strategy ordinary magnitudes, zero and
/// the non-finite values (which validation must refuse). Huge finite
/// magnitudes (1e300 loads, velocities, prescribed values) are left out:
/// nothing checks that the state a step produces is finite, so they give
/// infinite energies without an error (issue 14 defect 4, W2's). The
/// `problems_wild_long` run draws from [`number`] instead, for after that
/// fix.
fn value(wild: bool) -> BoxedStrategy<f64> {
    if wild {
        number().boxed()
    } else {
        prop_oneof![
            6 => -10.0..10.0f64,
            1 => prop::sample::select(vec![0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
        ]
        .boxed()
    }
}

/// A positive parameter over many decades, sometimes any value.
fn parameter(wild: bool) -> BoxedStrategy<f64> {
    prop_oneof![
        8 => (-6.0..6.0f64).prop_map(|e| 10f64.powf(e)),
        1 => value(wild),
    ]
    .boxed()
}

#[derive(Clone, Debug)]
struct BodySpec {
    origin: [f64; 2],
    size: [f64; 2],
    divisions: (usize, usize),
    material: (f64, f64, f64, f64, bool),
    velocity: [f64; 2],
    displacement_field: Option<Vec<f64>>,
    velocity_field: Option<Vec<f64>>,
    prescribed: Vec<(usize, usize, f64)>,
    fixed: Vec<usize>,
}

#[derive(Clone, Debug)]
enum ObstacleSpec {
    Floor(f64),
    HalfPlane([f64; 2], [f64; 2]),
    Polyline(Vec<[f64; 2]>),
}

#[derive(Clone, Debug)]
enum Nodes {
    /// The body's bottom edge.
    Bottom,
    /// Any indices (some out of range, some repeated).
    List(Vec<usize>),
}

#[derive(Clone, Debug)]
enum PairSpec {
    Obstacle(ObstacleSpec, usize, Nodes, f64),
    NodeToNode(usize, usize, Vec<(usize, usize)>, [f64; 2], f64),
    Coincident(usize, usize, [f64; 2], f64),
}

/// A chain of a surface: an edge of a body's mesh, or any node list
/// (valid, out of range, repeated, too short, not along the boundary).
#[derive(Clone, Debug)]
enum ChainSpec {
    Edge(Edge),
    Nodes(Vec<usize>),
}

#[derive(Clone, Debug)]
struct SurfaceSpec {
    slave: (usize, ChainSpec),
    master: (usize, ChainSpec),
    friction: f64,
    mortar: bool,
}

/// The newer features, added to a [`Model`] by the properties that fuzz
/// them (all off in `problems`).
#[derive(Clone, Debug, Default)]
struct Extras {
    surfaces: Vec<SurfaceSpec>,
    /// The builder's `rayleigh_damping(a, b)`.
    damping: Option<(f64, f64)>,
    /// Per body `with_rayleigh_damping(a, b)`.
    body_damping: Vec<Option<(f64, f64)>>,
    /// `(impact correction, mass matrix)`: 0 None / Consistent,
    /// 1 Paper / Lumped, 2 Complementarity / Redistributed; replaces the
    /// model's flags.
    impact: Option<(u8, u8)>,
}

#[derive(Clone, Debug)]
struct Model {
    bodies: Vec<BodySpec>,
    pairs: Vec<PairSpec>,
    /// `(dof, magnitude, angular frequency)`: `F_dof(t) = a cos(w t)`.
    loads: Vec<(usize, f64, f64)>,
    dt: f64,
    integrator: (Option<(f64, f64)>, [bool; 4], u8),
    pgs: bool,
    steps: usize,
    probes: Vec<(String, usize, usize)>,
}

fn body(index: usize, wild: bool) -> impl Strategy<Value = BodySpec> {
    let v = move || value(wild);
    (
        // Body 1 sits to the right of body 0 (touching when its origin
        // offset is zero and the heights match), body 0 just above y = 0.
        (
            prop_oneof![3 => Just(0.0), 1 => v()],
            prop_oneof![3 => Just(0.0), 1 => v()],
        ),
        (
            prop_oneof![4 => 0.01..1.0f64, 1 => v()],
            prop_oneof![4 => 0.01..1.0f64, 1 => v()],
        ),
        (prop_oneof![6 => 1..4usize, 1 => 0..1usize], 1..3usize),
        (
            parameter(wild),
            prop_oneof![4 => -0.9..0.49f64, 1 => v()],
            parameter(wild),
            parameter(wild),
            any::<bool>(),
        ),
        [v(), v()],
        prop::option::weighted(0.15, prop::collection::vec(v(), 0..40)),
        prop::option::weighted(0.15, prop::collection::vec(v(), 0..40)),
        prop::collection::vec((0..20usize, 0..3usize, v()), 0..3),
        prop::collection::vec(0..20usize, 0..3),
    )
        .prop_map(
            move |(offset, size, divisions, material, velocity, u, w, prescribed, fixed)| {
                let x0 = if index == 0 { 0.0 } else { 1.0 };
                BodySpec {
                    origin: [x0 + offset.0, offset.1],
                    size: [size.0, size.1],
                    divisions,
                    material,
                    velocity,
                    displacement_field: u,
                    velocity_field: w,
                    prescribed,
                    fixed,
                }
            },
        )
}

fn pair(wild: bool) -> impl Strategy<Value = PairSpec> {
    let v = move || value(wild);
    let friction = move || prop_oneof![4 => 0.0..1.0f64, 1 => v()];
    let normal =
        move || prop_oneof![3 => Just([-1.0, 0.0]), 1 => Just([1.0, 0.0]), 1 => [v(), v()]];
    let obstacle = prop_oneof![
        3 => prop_oneof![3 => Just(0.0), 1 => -0.01..0.01f64, 1 => v()].prop_map(ObstacleSpec::Floor),
        1 => ([v(), v()], [v(), v()]).prop_map(|(p, n)| ObstacleSpec::HalfPlane(p, n)),
        1 => prop::collection::vec([v(), v()], 0..4).prop_map(ObstacleSpec::Polyline),
    ];
    let nodes = prop_oneof![
        3 => Just(Nodes::Bottom),
        1 => prop::collection::vec(0..30usize, 0..5).prop_map(Nodes::List),
    ];
    prop_oneof![
        4 => (obstacle, 0..3usize, nodes, friction()).prop_map(|(o, b, n, f)| PairSpec::Obstacle(o, b, n, f)),
        1 => (0..3usize, 0..3usize, prop::collection::vec((0..20usize, 0..20usize), 0..4), normal(), friction())
            .prop_map(|(a, b, p, n, f)| PairSpec::NodeToNode(a, b, p, n, f)),
        1 => (0..3usize, 0..3usize, normal(), friction()).prop_map(|(a, b, n, f)| PairSpec::Coincident(a, b, n, f)),
    ]
}

fn model(wild: bool) -> impl Strategy<Value = Model> {
    let v = move || value(wild);
    (
        prop_oneof![3 => (body(0, wild), Just(None)), 1 => (body(0, wild), body(1, wild).prop_map(Some))],
        prop::collection::vec(pair(wild), 0..3),
        prop::collection::vec((0..60usize, v(), prop_oneof![Just(0.0), 0.0..1e4f64]), 0..3),
        prop_oneof![6 => (-7.0..-2.0f64).prop_map(|e| 10f64.powf(e)), 1 => v()],
        (
            prop::option::weighted(0.3, (prop_oneof![0.0..0.5f64, v()], prop_oneof![0.5..1.0f64, v()])),
            [any::<bool>(); 4],
            0..3u8,
        ),
        any::<bool>(),
        1..5usize,
        prop::collection::vec(("[a-z,\"]{0,4}", 0..3usize, 0..20usize), 0..3),
    )
        .prop_map(|((b0, b1), pairs, loads, dt, integrator, pgs, steps, probes)| Model {
            bodies: std::iter::once(b0).chain(b1).collect(),
            pairs,
            loads,
            dt,
            integrator,
            pgs,
            steps,
            probes,
        })
}

/// The builder for a model, or `None` if a mesh, material or obstacle
/// constructor already refused its numbers (that is their property, fuzzed
/// in `constructors`).
fn builder(m: &Model, x: &Extras) -> Option<DynamicContactProblemBuilder> {
    let mut b = DynamicContactProblem::builder().with_time_step(m.dt);
    let mut bottoms = Vec::new();
    for (index, s) in m.bodies.iter().enumerate() {
        let mesh = Mesh::rectangle(s.origin, s.size, s.divisions.0, s.divisions.1).ok()?;
        bottoms.push(mesh.edge_nodes(Edge::Bottom).ok()?);
        let (e, nu, rho, thickness, strain) = s.material;
        let parameters = Isotropic {
            youngs_modulus: e,
            poissons_ratio: nu,
            density: rho,
        };
        let material = if strain {
            Material::plane_strain(parameters, thickness)
        } else {
            Material::plane_stress(parameters, thickness)
        }
        .ok()?;
        let mut body = Body::new(mesh, material).with_initial_velocity(s.velocity);
        if let Some(u) = &s.displacement_field {
            body = body.with_initial_displacement_field(u.clone());
        }
        if let Some(w) = &s.velocity_field {
            body = body.with_initial_velocity_field(w.clone());
        }
        for &(node, component, value) in &s.prescribed {
            body = body.with_prescribed_displacement(node, component, value);
        }
        if let Some(Some((a, c))) = x.body_damping.get(index) {
            body = body.with_rayleigh_damping(*a, *c);
        }
        b = b.body(body.with_fixed_nodes(s.fixed.iter().copied()));
    }
    for surface in &x.surfaces {
        let chain = |(body, chain): &(usize, ChainSpec)| match chain {
            ChainSpec::Edge(edge) => Surface::edge(*body, *edge),
            ChainSpec::Nodes(nodes) => Surface::nodes(*body, nodes.iter().copied()),
        };
        let method = if surface.mortar {
            SurfaceMethod::Mortar
        } else {
            SurfaceMethod::NodeToSegment
        };
        b = b.surface_contact(
            chain(&surface.slave),
            chain(&surface.master),
            surface.friction,
            method,
        );
    }
    if let Some((a, c)) = x.damping {
        b = b.with_rayleigh_damping(a, c);
    }
    for p in &m.pairs {
        b = match p {
            PairSpec::Obstacle(o, body, nodes, friction) => {
                let obstacle = match o {
                    ObstacleSpec::Floor(h) => Obstacle::floor(*h),
                    ObstacleSpec::HalfPlane(p, n) => Obstacle::half_plane(*p, *n),
                    ObstacleSpec::Polyline(points) => Obstacle::polyline(points.clone()),
                }
                .ok()?;
                let nodes = match nodes {
                    Nodes::Bottom => bottoms.get(*body).cloned().unwrap_or_default(),
                    Nodes::List(list) => list.clone(),
                };
                b.rigid_obstacle(obstacle, *body, nodes, *friction)
            }
            PairSpec::NodeToNode(first, second, pairs, normal, friction) => {
                b.node_to_node(*first, *second, pairs.clone(), *normal, *friction)
            }
            PairSpec::Coincident(first, second, normal, friction) => {
                b.coincident_nodes(*first, *second, *normal, *friction)
            }
        };
    }
    for &(dof, a, w) in &m.loads {
        b = b.with_load(move |t, f| {
            let n = f.len();
            if n > 0 {
                f[dof % n] += a * (w * t).cos();
            }
        });
    }
    let (scheme, flags, correction) = m.integrator;
    let mut k = match scheme {
        Some((beta, gamma)) => KimKwak::new(beta, gamma).ok()?,
        None => KimKwak::trapezoidal(),
    };
    let (mass, impact) = match x.impact {
        None => (
            if flags[0] {
                MassMatrix::Lumped
            } else {
                MassMatrix::Consistent
            },
            if flags[3] {
                ImpactCorrection::None
            } else {
                ImpactCorrection::Paper
            },
        ),
        Some((correction, mass)) => (
            [
                MassMatrix::Consistent,
                MassMatrix::Lumped,
                MassMatrix::Redistributed,
            ][usize::from(mass % 3)],
            [
                ImpactCorrection::None,
                ImpactCorrection::Paper,
                ImpactCorrection::Complementarity,
            ][usize::from(correction % 3)],
        ),
    };
    k = k
        .with_mass_matrix(mass)
        .with_warm_start(flags[1])
        .with_pair_filter(flags[2])
        .with_impact_correction(impact)
        .with_factorization(match correction {
            0 => Factorization::Auto,
            1 => Factorization::Sparse,
            _ => Factorization::Envelope,
        });
    b = b.with_integrator(k);
    Some(if m.pgs { b.with_solver(Pgs::new()) } else { b })
}

fn finite_state(sim: &Simulation) -> Result<(), TestCaseError> {
    finite("displacement", sim.displacement().iter().copied())?;
    finite("velocity", sim.velocity().iter().copied())?;
    let e = sim.energies();
    finite(
        "energies",
        [
            e.kinetic,
            e.elastic,
            e.external_work,
            e.contact_work,
            e.impulse_energy_change,
        ],
    )?;
    finite("time", [sim.time()])?;
    let o = sim.last_step();
    finite(
        "last step",
        [
            o.impulse_energy_change,
            o.contact_work,
            o.external_work,
            o.kinetic_energy,
            o.elastic_energy,
        ],
    )?;
    finite(
        "impulses",
        o.normal_impulse
            .iter()
            .chain(&o.tangential_impulse)
            .copied(),
    )?;
    finite("momentum", sim.momentum())?;
    Ok(())
}

fn run(m: Model) -> Result<(), TestCaseError> {
    run_with((m, Extras::default()))
}

fn run_with((m, x): (Model, Extras)) -> Result<(), TestCaseError> {
    let Some(b) = builder(&m, &x) else {
        return Ok(());
    };
    let Ok(mut sim) = b.build() else {
        return Ok(());
    };
    finite_state(&sim)?;
    finite("initial energy", [sim.initial_energy()])?;
    let probes = m
        .probes
        .iter()
        .map(|(name, body, node)| Probe::new(name.clone(), *body, *node))
        .collect();
    let mut probes = ProbesWriter::new(Vec::new(), &sim, probes).ok();
    let mut history = HistoryWriter::new(Vec::new()).unwrap();
    let mut pairs = PairsWriter::new(Vec::new()).unwrap();
    for _ in 0..m.steps {
        let before = (
            sim.step_count(),
            sim.time(),
            sim.displacement().to_vec(),
            sim.velocity().to_vec(),
        );
        // The report and the energies, compared through their `Debug`
        // text (every field, NaN included).
        let report = format!("{:?} {:?}", sim.last_step(), sim.energies());
        match sim.step() {
            Ok(_) => {
                finite_state(&sim)?;
                history
                    .write(&sim)
                    .map_err(|e| TestCaseError::fail(format!("history: {e}")))?;
                pairs
                    .write(&sim)
                    .map_err(|e| TestCaseError::fail(format!("pairs: {e}")))?;
                if let Some(p) = probes.as_mut() {
                    p.write(&sim)
                        .map_err(|e| TestCaseError::fail(format!("probes: {e}")))?;
                }
            }
            Err(_) => {
                // A failed step keeps the state, the energies and the last
                // step's report (issue 14 defect 3).
                prop_assert_eq!(
                    &report,
                    &format!("{:?} {:?}", sim.last_step(), sim.energies()),
                    "a failed step changed the last step's report or the energies"
                );
                let after = (
                    sim.step_count(),
                    sim.time(),
                    sim.displacement().to_vec(),
                    sim.velocity().to_vec(),
                );
                prop_assert!(
                    before.0 == after.0
                        && before.1.to_bits() == after.1.to_bits()
                        && before
                            .2
                            .iter()
                            .zip(&after.2)
                            .all(|(a, b)| a.to_bits() == b.to_bits())
                        && before
                            .3
                            .iter()
                            .zip(&after.3)
                            .all(|(a, b)| a.to_bits() == b.to_bits()),
                    "a failed step changed the state"
                );
                break;
            }
        }
    }
    Ok(())
}

fuzz!(problems, problems_long, 200, model(false), run);

/// Huge finite magnitudes included (loads, velocities, coordinates near
/// `f64::MAX`): every step checks its new state, and a build whose initial
/// energy overflows is refused; a long run only, not in CI.
#[test]
#[ignore = "long fuzz run: FUZZ_CASES=100000 cargo test --release --test fuzz problems_wild -- --ignored"]
fn problems_wild_long() {
    crate::support::check(
        "fuzz::problems::problems_wild_long",
        crate::support::long_cases(),
        Some(crate::support::long_seed()),
        model(true),
        run,
    )
}

/// The base model of a feature's property, mostly made valid (four cases
/// in five), so that the feature is built and stepped rather than the
/// model refused for another reason: valid sizes, materials, time step and
/// scheme, finite velocities and loads, no initial fields or supports.
fn base_model() -> impl Strategy<Value = Model> {
    (model(false), prop::bool::weighted(0.8), 1e3..1e9f64).prop_map(|(mut m, tame, e)| {
        if tame {
            for (index, b) in m.bodies.iter_mut().enumerate() {
                b.origin = [if index == 0 { 0.0 } else { 1.0 }, 0.0];
                for (l, d) in b.size.iter_mut().zip([0.3, 0.1]) {
                    if !(0.01..=1.0).contains(l) {
                        *l = d;
                    }
                }
                b.divisions.0 = b.divisions.0.max(1);
                b.material = (e, 0.3, 1000.0, 0.01, b.material.4);
                for v in &mut b.velocity {
                    if !v.is_finite() {
                        *v = 0.0;
                    }
                }
                b.displacement_field = None;
                b.velocity_field = None;
                b.prescribed.clear();
                b.fixed.clear();
            }
            for load in &mut m.loads {
                if !load.1.is_finite() {
                    load.1 = 1.0;
                }
            }
            if !(1e-7..=1e-2).contains(&m.dt) {
                m.dt = 1e-4;
            }
            m.integrator.0 = None;
        }
        m
    })
}

/// A damping coefficient a user might pass: ordinary ones over many
/// decades, zero, negative ones, and any number (huge, NaN, infinite).
fn coefficient() -> BoxedStrategy<f64> {
    prop_oneof![
        4 => (-8.0..3.0f64).prop_map(|e| 10f64.powf(e)),
        1 => Just(0.0),
        1 => -10.0..0.0f64,
        2 => number(),
    ]
    .boxed()
}

fn chain() -> impl Strategy<Value = (usize, ChainSpec)> {
    (
        prop_oneof![8 => 0..2usize, 1 => 2..4usize],
        prop_oneof![
            3 => prop::sample::select(Edge::ALL.to_vec()).prop_map(ChainSpec::Edge),
            1 => prop::collection::vec(prop_oneof![6 => 0..12usize, 1 => any::<usize>()], 0..6)
                .prop_map(ChainSpec::Nodes),
        ],
    )
}

/// Two bodies (side by side; touching when body 1's offset is zero and
/// body 0 is one unit wide) and one or two surface contacts: most often
/// body 0's right edge against body 1's left edge, otherwise any chains.
fn surfaces() -> impl Strategy<Value = (Model, Extras)> {
    let surface = prop_oneof![
        2 => Just(((0, ChainSpec::Edge(Edge::Right)), (1, ChainSpec::Edge(Edge::Left)))),
        1 => Just(((1, ChainSpec::Edge(Edge::Left)), (0, ChainSpec::Edge(Edge::Right)))),
        2 => (chain(), chain()),
    ];
    let spec = (
        surface,
        prop_oneof![4 => 0.0..1.0f64, 1 => value(false)],
        any::<bool>(),
    )
        .prop_map(|((slave, master), friction, mortar)| SurfaceSpec {
            slave,
            master,
            friction,
            mortar,
        });
    (
        base_model(),
        body(1, false),
        prop_oneof![3 => Just(1.0), 1 => 0.01..1.0f64],
        prop::collection::vec(spec, 1..3),
        prop::option::of((0..3u8, 0..3u8)),
    )
        .prop_map(|(mut m, second, width, surfaces, impact)| {
            if m.bodies.len() < 2 {
                let mut second = second;
                if m.bodies[0].material.2 == 1000.0 {
                    // A tame model: a tame second body too.
                    second.origin = [1.0, 0.0];
                    second.size = m.bodies[0].size;
                    second.material = m.bodies[0].material;
                    second.velocity = [0.0, 0.0];
                    second.displacement_field = None;
                    second.velocity_field = None;
                    second.prescribed.clear();
                    second.fixed.clear();
                }
                m.bodies.push(second);
            }
            m.bodies[0].size[0] = width;
            // A push of body 0 towards body 1, so that the pairs close.
            m.bodies[0].velocity[0] = m.bodies[0].velocity[0].abs();
            (
                m,
                Extras {
                    surfaces,
                    impact,
                    ..Extras::default()
                },
            )
        })
}

fn damping() -> impl Strategy<Value = (Model, Extras)> {
    (
        base_model(),
        prop::option::of((coefficient(), coefficient())),
        prop::collection::vec(prop::option::of((coefficient(), coefficient())), 0..3),
    )
        .prop_map(|(m, damping, body_damping)| {
            (
                m,
                Extras {
                    damping,
                    body_damping,
                    ..Extras::default()
                },
            )
        })
}

fn impacts() -> impl Strategy<Value = (Model, Extras)> {
    (base_model(), 0..3u8, 0..3u8).prop_map(|(m, correction, mass)| {
        (
            m,
            Extras {
                impact: Some((correction, mass)),
                ..Extras::default()
            },
        )
    })
}

fuzz!(
    surface_contacts,
    surface_contacts_long,
    100,
    surfaces(),
    run_with
);
fuzz!(
    rayleigh_damping,
    rayleigh_damping_long,
    100,
    damping(),
    run_with
);
fuzz!(
    impact_options,
    impact_options_long,
    100,
    impacts(),
    run_with
);
