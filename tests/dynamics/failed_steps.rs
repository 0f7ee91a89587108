//! A failed step changes nothing and says what failed and where: the last
//! good report survives it, a non-finite state or load is refused with the
//! step, time, body, node and component, a solver that returns `Ok` with
//! something that is not a solution is named, and the requests a running
//! simulation cannot carry out (a past or non-finite end time, a checkpoint
//! of another problem) are refused before anything changes.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use contact2d::integrator::{IntegratorError, StepError, StepOutcome};
use contact2d::lcp::{Lcp, LcpError, LcpSolution, LcpSolver};
use contact2d::paper;
use contact2d::prelude::*;
use contact2d::problem::SimulationError;

fn plate_body(y0: f64) -> Body {
    let mesh = Mesh::rectangle([0.0, y0], [0.08, 0.04], 4, 2).unwrap();
    Body::new(
        mesh,
        Material::plane_stress(
            Isotropic {
                youngs_modulus: 1.0e4,
                poissons_ratio: 0.0,
                density: 1.0e4,
            },
            0.01,
        )
        .unwrap(),
    )
}

/// Lemke, or a failure on request (the flag is shared with the test once
/// the solver is inside the simulation).
#[derive(Debug)]
struct FailOnRequest {
    lemke: Lemke,
    fail: Arc<AtomicBool>,
}

impl LcpSolver for FailOnRequest {
    fn name(&self) -> &'static str {
        "fail-on-request"
    }

    fn solve_into(
        &mut self,
        lcp: &Lcp,
        solution: &mut LcpSolution,
        warm_start: bool,
    ) -> Result<(), LcpError> {
        if self.fail.load(Ordering::Relaxed) {
            return Err(LcpError::IterationLimit {
                iterations: 0,
                residual: f64::INFINITY,
            });
        }
        self.lemke.solve_into(lcp, solution, warm_start)
    }

    fn reserve(&mut self, dim: usize) {
        self.lemke.reserve(dim);
    }
}

/// Every field of a report, bit for bit (`StepOutcome` has no `PartialEq`).
fn report_bits(o: &StepOutcome) -> Vec<u64> {
    let c = &o.contact;
    let mut bits: Vec<u64> = [
        &c.normal_force,
        &c.tangential_force,
        &c.gap,
        &c.slip,
        &o.normal_impulse,
        &o.tangential_impulse,
    ]
    .iter()
    .flat_map(|v| v.iter().map(|x| x.to_bits()))
    .collect();
    bits.extend(c.status.iter().map(|s| *s as u64));
    bits.extend(
        [
            o.impulse_energy_change,
            o.contact_work,
            o.external_work,
            o.kinetic_energy,
            o.elastic_energy,
            o.lcp_residual,
        ]
        .map(f64::to_bits),
    );
    bits.extend(
        [
            o.lcp_solves,
            o.lcp_pivots,
            o.lcp_iterations,
            o.lcp_dimension,
            o.operators_rebuilt as usize,
        ]
        .map(|x| x as u64),
    );
    bits
}

#[test]
fn a_failed_step_keeps_the_last_good_report_and_a_retry_continues_bit_identically() {
    let fail = Arc::new(AtomicBool::new(false));
    let solver = FailOnRequest {
        lemke: Lemke::new(),
        fail: fail.clone(),
    };
    let mut sim = paper::oblique_plate(0.4)
        .unwrap()
        .with_solver(solver)
        .build()
        .unwrap();
    let mut twin = paper::oblique_plate(0.4).unwrap().build().unwrap();
    // Into the impact: forces, impulses and LCP counts are nonzero.
    let mut impact = false;
    for _ in 0..40 {
        let o = sim.step().unwrap();
        impact |= o.normal_impulse.iter().any(|&x| x != 0.0);
        twin.step().unwrap();
        if impact && o.contact.normal_force.iter().any(|&p| p > 0.0) {
            break;
        }
    }
    assert!(impact, "the run reaches the impact");
    let report = report_bits(sim.last_step());
    assert!(sim.last_step().lcp_solves > 0);
    let (energies, u, steps) = (
        sim.energies(),
        sim.displacement().to_vec(),
        sim.step_count(),
    );

    fail.store(true, Ordering::Relaxed);
    let err = sim.step().unwrap_err();
    assert!(
        matches!(&err, Error::Step(e) if matches!(**e, StepError::Lcp { .. })),
        "{err}"
    );
    assert_eq!(report_bits(sim.last_step()), report, "the report survives");
    assert_eq!(sim.energies(), energies);
    assert_eq!(sim.displacement(), u.as_slice());
    assert_eq!(sim.step_count(), steps);

    // A retry with a solver that works continues exactly as a run that
    // never failed.
    fail.store(false, Ordering::Relaxed);
    for _ in 0..20 {
        sim.step().unwrap();
        twin.step().unwrap();
        assert_eq!(report_bits(sim.last_step()), report_bits(twin.last_step()));
        assert_eq!(sim.displacement(), twin.displacement());
        assert_eq!(sim.velocity(), twin.velocity());
        assert_eq!(sim.energies(), twin.energies());
    }
}

#[test]
fn a_state_that_overflows_is_an_error_and_the_last_good_state_stays() {
    // No contact pair: nothing but the energies can see the blow-up.
    let mut sim = DynamicContactProblem::builder()
        .body(plate_body(0.0))
        .with_time_step(1e-3)
        .with_load(|_, f| f[1] = 1e300)
        .build()
        .unwrap();
    let mut last_good = None;
    let err = loop {
        match sim.step() {
            Ok(_) => {
                assert!(sim.step_count() < 10, "no error after 10 steps");
                let e = sim.energies();
                assert!(e.kinetic.is_finite() && e.elastic.is_finite());
                last_good = Some((sim.step_count(), sim.displacement().to_vec(), e));
            }
            Err(err) => break err,
        }
    };
    let Error::Step(step_error) = &err else {
        panic!("expected a step error, got {err}")
    };
    let StepError::NonFiniteState {
        step,
        time,
        quantity,
        value,
        ..
    } = **step_error
    else {
        panic!("expected a non-finite state, got {step_error}")
    };
    assert!(!value.is_finite());
    assert_eq!(step, sim.step_count() + 1);
    assert_eq!(time, sim.time());
    let message = err.to_string();
    assert!(
        message.contains(&format!("step {step} ")) && message.contains(quantity),
        "{message}"
    );
    if let Some((steps, u, e)) = last_good {
        assert_eq!(sim.step_count(), steps);
        assert_eq!(sim.displacement(), u.as_slice());
        assert_eq!(sim.energies(), e);
    }
    assert!(sim.displacement().iter().all(|x| x.is_finite()));
    assert!(sim.velocity().iter().all(|x| x.is_finite()));
    // Trying again fails the same way.
    let again = sim.step().unwrap_err().to_string();
    assert_eq!(again, message);
}

#[test]
fn a_non_finite_entry_of_the_state_is_located_by_body_node_and_component() {
    // A displacement that overflows at one node (the load is finite, the
    // step is not): the message names where.
    let mut sim = DynamicContactProblem::builder()
        .body(plate_body(0.0))
        .body(plate_body(1.0))
        .with_time_step(1.0)
        .with_load(|_, f| f[30 + 2 * 7] = 1e308)
        .build()
        .unwrap();
    let err = (0..10)
        .find_map(|_| sim.step().err())
        .expect("the state overflows");
    let Error::Step(step_error) = &err else {
        panic!("expected a step error, got {err}")
    };
    let StepError::NonFiniteState {
        entry: Some(entry), ..
    } = **step_error
    else {
        panic!("expected a located non-finite entry, got {step_error}")
    };
    let (body, node, component) = entry.node.expect("the simulation locates the entry");
    assert_eq!(body, 1, "{err}");
    assert!(node < 15 && component < 2);
    assert!(err.to_string().contains("body 1, node"), "{err}");
}

/// A solver that returns `Ok` and leaves the solution as it was.
#[derive(Debug)]
struct Lazy;

impl LcpSolver for Lazy {
    fn name(&self) -> &'static str {
        "lazy"
    }

    fn solve_into(&mut self, _: &Lcp, _: &mut LcpSolution, _: bool) -> Result<(), LcpError> {
        Ok(())
    }
}

/// A solver that solves a smaller LCP than the one it was given.
#[derive(Debug)]
struct Truncating;

impl LcpSolver for Truncating {
    fn name(&self) -> &'static str {
        "truncating"
    }

    fn solve_into(&mut self, _: &Lcp, solution: &mut LcpSolution, _: bool) -> Result<(), LcpError> {
        let small = Lcp::new(
            faer::Mat::<f64>::identity(3, 3),
            faer::Col::from_fn(3, |_| -1.0),
        )?;
        Lemke::new().solve_into(&small, solution, false)
    }
}

#[test]
fn a_solver_that_returns_no_solution_is_named_and_nothing_moves() {
    for (name, found) in [("lazy", "0 values"), ("truncating", "3 values")] {
        let builder = paper::oblique_plate(0.4).unwrap();
        let builder = match name {
            "lazy" => builder.with_solver(Lazy),
            _ => builder.with_solver(Truncating),
        };
        let mut sim = builder.build().unwrap();
        let u = sim.displacement().to_vec();
        let err = sim.step().unwrap_err();
        let Error::Step(step_error) = &err else {
            panic!("expected a step error, got {err}")
        };
        assert!(
            matches!(
                **step_error,
                StepError::InvalidSolution {
                    step: 1,
                    solver,
                    expected: 51,
                    ..
                } if solver == name
            ),
            "{step_error}"
        );
        let message = err.to_string();
        assert!(
            message.contains(&format!("\"{name}\"")) && message.contains(found),
            "{message}"
        );
        assert_eq!(sim.step_count(), 0);
        assert_eq!(sim.displacement(), u.as_slice());
    }
}

#[test]
fn a_non_finite_load_names_the_step_time_body_node_and_component() {
    // Body 1's node 4, y: global DOF 30 + 9.
    let mut sim = DynamicContactProblem::builder()
        .body(plate_body(0.0))
        .body(plate_body(1.0))
        .with_time_step(1e-3)
        .with_load(|t, f| f[39] = if t > 2.5e-3 { f64::NAN } else { 1.0 })
        .build()
        .unwrap();
    sim.step().unwrap();
    sim.step().unwrap();
    let energies = sim.energies();
    let err = sim.step().unwrap_err();
    let Error::Step(step_error) = &err else {
        panic!("expected a step error, got {err}")
    };
    assert!(
        matches!(
            **step_error,
            StepError::NonFiniteLoad {
                step: 3,
                body: 1,
                node: 4,
                component: 1,
                dof: 39,
                ..
            }
        ),
        "{step_error}"
    );
    assert_eq!(step_error.time(), sim.time());
    let message = err.to_string();
    assert!(
        message.starts_with("step 3 (from t = 2.0")
            && message.contains("body 1, node 4, y component"),
        "{message}"
    );
    assert_eq!(sim.step_count(), 2);
    assert_eq!(sim.energies(), energies);
    // At t = 0, when the simulation is built.
    let err = DynamicContactProblem::builder()
        .body(plate_body(0.0))
        .with_time_step(1e-3)
        .with_load(|_, f| f[2] = f64::INFINITY)
        .build()
        .unwrap_err();
    assert!(
        matches!(
            err,
            Error::Simulation(SimulationError::NonFiniteInitialLoad {
                body: 0,
                node: 1,
                component: 0,
                ..
            })
        ),
        "{err}"
    );
    // An initial velocity whose kinetic energy overflows (found by the long
    // fuzz run: it built, with infinite energies).
    let err = DynamicContactProblem::builder()
        .body(plate_body(0.0).with_initial_velocity([f64::MAX, f64::MAX]))
        .with_time_step(1e-3)
        .build()
        .unwrap_err();
    assert!(
        matches!(
            err,
            Error::Simulation(SimulationError::NonFiniteInitialEnergy { .. })
        ),
        "{err}"
    );
    assert!(err.to_string().contains("far out of scale"), "{err}");
}

#[test]
fn run_until_refuses_a_non_finite_or_past_end_time() {
    let mut sim = paper::oblique_plate(0.4).unwrap().build().unwrap();
    for t_end in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let err = sim.run_until(t_end, |_| {}).unwrap_err();
        assert!(
            matches!(
                err,
                Error::Simulation(SimulationError::NonFiniteEndTime { .. })
            ),
            "{err}"
        );
        assert!(
            err.to_string().starts_with("run_until: the end time"),
            "{err}"
        );
        assert!(!err.to_string().contains("body"), "{err}");
    }
    let dt = sim.time_step();
    sim.run_until(4.0 * dt, |_| {}).unwrap();
    assert_eq!(sim.step_count(), 4);
    // The current time again, within round-off: no step, no error.
    sim.run_until(4.0 * dt * (1.0 + 1e-14), |_| {}).unwrap();
    sim.run_until(4.0 * dt, |_| {}).unwrap();
    assert_eq!(sim.step_count(), 4);
    let err = sim.run_until(2.0 * dt, |_| {}).unwrap_err();
    assert!(
        matches!(
            err,
            Error::Simulation(SimulationError::EndTimeBeforeNow { step: 4, .. })
        ),
        "{err}"
    );
    assert_eq!(sim.step_count(), 4);
}

#[test]
fn restore_refuses_a_checkpoint_of_another_problem() {
    let mut plate = paper::oblique_plate(0.4).unwrap().build().unwrap();
    let mut finer = paper::oblique_plate_refined(0.4, 2)
        .unwrap()
        .build()
        .unwrap();
    plate.step().unwrap();
    let u = plate.displacement().to_vec();
    let err = plate.restore(&finer.checkpoint()).unwrap_err();
    assert!(
        matches!(
            err,
            Error::Simulation(SimulationError::ForeignCheckpoint {
                what: "number of degrees of freedom",
                ..
            })
        ),
        "{err}"
    );
    assert_eq!(plate.displacement(), u.as_slice());
    assert_eq!(plate.step_count(), 1);
    // The same mesh with another time step.
    let mut other_dt = paper::oblique_plate(0.4)
        .unwrap()
        .with_time_step(1e-4)
        .build()
        .unwrap();
    let err = other_dt.restore(&plate.checkpoint()).unwrap_err();
    assert!(
        matches!(
            err,
            Error::Simulation(SimulationError::ForeignCheckpoint {
                what: "time step",
                ..
            })
        ),
        "{err}"
    );
    assert_eq!(other_dt.step_count(), 0);
    // A checkpoint of another simulation of the same problem is refused
    // too: what that simulation kept between steps is not this one's.
    let saved = plate.checkpoint();
    finer.step().unwrap();
    let mut twin = paper::oblique_plate(0.4).unwrap().build().unwrap();
    let err = twin.restore(&saved).unwrap_err();
    assert!(
        matches!(
            err,
            Error::Simulation(SimulationError::CheckpointOfAnotherSimulation { step: 1 })
        ),
        "{err}"
    );
    assert!(err.to_string().contains("another simulation"), "{err}");
    assert_eq!(twin.step_count(), 0);
    // The simulation that took it restores it.
    plate.step().unwrap();
    plate.restore(&saved).unwrap();
    assert_eq!(plate.displacement(), u.as_slice());
    assert_eq!(plate.step_count(), 1);
}

#[test]
fn scales_that_overflow_say_what_is_likely_wrong() {
    let err = DynamicContactProblem::builder()
        .body(plate_body(0.0))
        .with_time_step(1e-300)
        .build()
        .unwrap_err();
    assert!(
        matches!(
            err,
            Error::Integrator(IntegratorError::TimeStepTooSmall { .. })
        ),
        "{err}"
    );
    let message = err.to_string();
    assert!(
        message.contains("dt = 1e-300") && message.contains("2/dt^2"),
        "{message}"
    );
    // A stiffness that overflows once multiplied by the thickness is refused
    // where it is made, by the material (before assembly could overflow),
    // with the quantity and the likely cause.
    let err = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0e308,
            poissons_ratio: 0.3,
            density: 1.0e4,
        },
        10.0,
    )
    .unwrap_err();
    let message = err.to_string();
    assert!(
        message.contains("stiffness per unit area") && message.contains("wrong units"),
        "{message}"
    );
}

/// The bare integrator API (issue 14): load vectors or a state of the
/// wrong length are typed errors that name the vector and both lengths,
/// and nothing changes (they used to panic on an index out of bounds).
#[test]
fn the_bare_integrator_refuses_loads_and_states_of_the_wrong_length() {
    use contact2d::contact::ContactSet;
    use contact2d::integrator::{Integrator, KimKwak};
    use contact2d::lcp::Lemke;
    let (mesh, dofs, matrices) = bare_plate(0.0);
    let n = dofs.free_dof_count();
    let nodes = mesh.node_count();
    let contact = ContactSet::new(
        Vec::new(),
        Vec::new(),
        |b| (b == 0).then_some(nodes),
        |_| unreachable!("no pairs"),
    )
    .unwrap();
    let mut integ = Integrator::new(
        KimKwak::default(),
        1e-4,
        matrices,
        &contact,
        vec![0.0; n],
        vec![0.0; n],
    )
    .unwrap();
    let mut solver = Lemke::new();
    let mut outcome = StepOutcome::default();
    let good = vec![1.0; n];
    let short = vec![1.0; n - 1];
    for (start, end, which) in [(&short, &good, "start"), (&good, &short, "end")] {
        let err = integ
            .step(&contact, start, end, &mut solver, &mut outcome)
            .unwrap_err();
        match &err {
            StepError::LoadLength {
                step: 1,
                which: w,
                found,
                expected,
                ..
            } => {
                assert_eq!((*w, *found, *expected), (which, n - 1, n));
            }
            e => panic!("{e}"),
        }
        assert!(err.to_string().contains("load vector"), "{err}");
        assert_eq!(integ.step_count(), 0);
    }
    let err = integ.set_state(3, &short, &good).unwrap_err();
    assert!(
        matches!(err, IntegratorError::StateLength { found, expected, .. } if found == n - 1 && expected == n),
        "{err}"
    );
    assert!(integ.set_state(3, &good, &short).is_err());
    assert_eq!(integ.step_count(), 0);
    // The right lengths still step.
    integ
        .step(&contact, &good, &good, &mut solver, &mut outcome)
        .unwrap();
    assert_eq!(integ.step_count(), 1);
}

/// A time step so large that the time itself overflows after a step or two
/// (found by the long fuzz run `problems_wild`): the step whose end time is
/// not finite is refused, and the simulation stays at its last good time.
#[test]
fn a_time_that_overflows_is_an_error_and_the_last_good_time_stays() {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.1755, 0.655], 2, 1).unwrap();
    let material = Material::plane_strain(
        Isotropic {
            youngs_modulus: 0.073,
            poissons_ratio: 0.15,
            density: 1.0,
        },
        24286.0,
    )
    .unwrap();
    let left = mesh.edge_nodes(Edge::Left).unwrap();
    let body = Body::new(mesh, material)
        .with_fixed_nodes(left)
        .with_initial_velocity([f64::MIN_POSITIVE, 0.0]);
    // Undamped: the default high-frequency damping C = 0.1 dt K would
    // overflow at the first step, before the time does.
    let mut simulation = DynamicContactProblem::builder()
        .body(body)
        .with_integrator(KimKwak::trapezoidal())
        .with_time_step(f64::MAX)
        .build()
        .unwrap();
    let mut refused = None;
    for _ in 0..3 {
        let before = simulation.time();
        match simulation.step() {
            Ok(_) => assert!(simulation.time().is_finite()),
            Err(error) => {
                assert_eq!(simulation.time().to_bits(), before.to_bits());
                refused = Some(error.to_string());
                break;
            }
        }
    }
    let message = refused.expect("a step whose end time overflows was accepted");
    assert!(message.contains("time at the end of the step"), "{message}");
}

/// `Integrator::step` refuses a contact set other than the one it was
/// built with, even one of the same size (the same count of contact DOFs:
/// the old blocks would give a wrong `Q` without a word), and accepts a
/// clone of it. Regression: the docs said it panics; nothing checked it.
#[test]
fn the_bare_integrator_refuses_another_contact_set() {
    use contact2d::contact::{BodyNode, ContactPair, ContactSet, Counterpart, NodeDofs};
    use contact2d::integrator::{Integrator, KimKwak};
    use contact2d::lcp::Lemke;
    let (mesh, dofs, matrices) = bare_plate(0.001);
    let n = dofs.free_dof_count();
    let nodes = mesh.node_count();
    let coordinates = mesh.nodes().to_vec();
    // One node on a floor: node 0, or node 1 (two contact DOFs each).
    let on_floor = |node: usize| {
        let mut set = ContactSet::new(
            vec![ContactPair {
                node: BodyNode { body: 0, node },
                counterpart: Counterpart::Obstacle(0),
                friction: Friction::coulomb(0.3).unwrap(),
            }],
            vec![Obstacle::floor(0.0).unwrap()],
            |b| (b == 0).then_some(nodes),
            |n| NodeDofs {
                reference: coordinates[n.node],
                global: [2 * n.node, 2 * n.node + 1],
                free: [Some(2 * n.node), Some(2 * n.node + 1)],
            },
        )
        .unwrap();
        set.update(&vec![0.0; n]);
        set
    };
    let (own, other) = (on_floor(0), on_floor(1));
    assert_eq!(own.contact_dofs().len(), other.contact_dofs().len());
    assert_ne!(own.identity(), other.identity());
    let mut integ = Integrator::new(
        KimKwak::default(),
        1e-4,
        matrices,
        &own,
        vec![0.0; n],
        vec![0.0; n],
    )
    .unwrap();
    let (mut solver, mut outcome) = (Lemke::new(), StepOutcome::default());
    let loads = vec![0.0; n];
    let err = integ
        .step(&other, &loads, &loads, &mut solver, &mut outcome)
        .unwrap_err();
    let StepError::ForeignContactSet {
        step: 1,
        found,
        expected,
        ..
    } = err
    else {
        panic!("{err}")
    };
    assert_eq!((found, expected), (other.identity(), own.identity()));
    assert!(
        err.to_string()
            .contains("not the one the integrator was built with"),
        "{err}"
    );
    assert_eq!(integ.step_count(), 0);
    // The set it was built with, and a clone of it, step.
    integ
        .step(&own, &loads, &loads, &mut solver, &mut outcome)
        .unwrap();
    integ
        .step(&own.clone(), &loads, &loads, &mut solver, &mut outcome)
        .unwrap();
    assert_eq!(integ.step_count(), 2);
}

/// The bare integrator tests' structure: a 1 x 0.5 plate of 2 x 1 Q4
/// elements, its bottom at `y0`, soft and light (E = 1 MPa, nu = 0.25,
/// rho = 1000, 1 cm thick), nothing prescribed; its DOF map and matrices.
fn bare_plate(
    y0: f64,
) -> (
    contact2d::mesh::Mesh,
    contact2d::assembly::DofMap,
    contact2d::assembly::SystemMatrices,
) {
    use contact2d::assembly::{BodyRef, DofMap, MassMatrix, SystemMatrices};
    use contact2d::material::{Isotropic, Material};
    use contact2d::mesh::Mesh;
    let mesh = Mesh::rectangle([0.0, y0], [1.0, 0.5], 2, 1).unwrap();
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1e6,
            poissons_ratio: 0.25,
            density: 1000.0,
        },
        0.01,
    )
    .unwrap();
    let dofs = DofMap::new(&[mesh.node_count()]);
    let body = BodyRef::new(&mesh, &material);
    let matrices = SystemMatrices::assemble(&[body], &dofs, MassMatrix::Consistent).unwrap();
    (mesh, dofs, matrices)
}
