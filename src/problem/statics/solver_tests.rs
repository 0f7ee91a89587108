//! Tests of the static solver on a settled block: the recovery of spoiled
//! amplitudes, the balance check, and the restore after a failed solve.

use super::super::balance;
use super::super::{StaticError, StaticSolution};
use super::StaticSolver;
use crate::prelude::*;
use crate::problem::simulation::statics::solver_for;

/// A steel block 1 um above a floor with friction, under gravity with a
/// sideways part that friction holds, settled by one static solve: a
/// rigid motion and three free modes.
fn settled_block() -> (Simulation, StaticSolver) {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.1], 8, 4).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let steel = Material::plane_strain(
        Isotropic {
            youngs_modulus: 2.0e11,
            poissons_ratio: 0.3,
            density: 7800.0,
        },
        1.0,
    )
    .unwrap();
    let mut builder = DynamicContactProblem::builder();
    let block = builder.add_body(Body::new(mesh, steel));
    let mut simulation = builder
        .rigid_obstacle(Obstacle::floor(-1e-6).unwrap(), block, bottom, 0.5)
        .with_gravity([1.0, -9.81])
        .with_time_step(1e-4)
        .build()
        .unwrap();
    let mut solver = solver_for(&simulation).unwrap();
    let velocity = vec![0.0; simulation.dof_map.free_dof_count()];
    let mut solution = StaticSolution::default();
    simulation
        .settle(&mut solver, 0.0, &velocity, &mut solution)
        .unwrap();
    (simulation, solver)
}

/// The fallback of a static solve whose rigid-mode amplitudes were lost
/// (`a` is a difference of terms of the transformed LCP's solution;
/// when Lemke's method returns an open exchanged pair's `Sp` and `Sm`
/// at 1e29 it has no digit left, and the statics fuzz found an `Ok`
/// with a 1.3 % penetration before the pairs' check was added; that
/// input was not kept). Here the amplitudes are spoiled by hand after
/// an exact solve: the pairs' check sees it, and the least squares over
/// the rows that carry a force gives them back.
#[test]
fn spoiled_amplitudes_are_seen_and_recovered_from_the_loaded_rows() {
    let (_simulation, mut solver) = settled_block();
    let g = &solver.g;
    let lcp = &mut solver.lcp;
    assert_eq!(lcp.amplitude.len(), 3);
    let exact = lcp.amplitude.clone();
    let size = exact.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    assert!(size > 0.0);
    let residual = lcp.pair_residual(g);
    assert!(residual < 1e-12, "{residual}");
    for (k, a) in lcp.amplitude.iter_mut().enumerate() {
        *a += [1e-2, -3e-3, 5e-3][k] * size;
    }
    let residual = lcp.pair_residual(g);
    assert!(residual > 1e-4, "{residual}");
    lcp.amplitudes_from_loaded_rows(g);
    let residual = lcp.pair_residual(g);
    assert!(residual < 1e-12, "{residual}");
    for (a, b) in lcp.amplitude.iter().zip(&exact) {
        assert!((a - b).abs() <= 1e-9 * size, "{a:e} vs {b:e}");
    }
}

/// The balance check on a real solution: the solved forces balance the
/// three free modes to round-off; the same forces with a relative error
/// of 1e-6 (what a recovery spoiled by round-off leaves) fail it, and
/// that failure is reported as numerical, not as a motion of the body.
#[test]
fn a_solution_spoiled_by_round_off_is_a_numerical_imbalance() {
    let (_simulation, solver) = settled_block();
    let (work, out) = (&solver.work, &solver.increment.contact);
    let check = |normal: &[f64]| {
        balance::modal_imbalance(
            &work.h,
            &work.h_size,
            &solver.g,
            normal,
            &out.tangential_force,
        )
    };
    assert_eq!(check(&out.normal_force), None);
    let spoiled: Vec<f64> = out
        .normal_force
        .iter()
        .enumerate()
        .map(|(j, p)| p * (1.0 + 1e-6 * (1.0 + j as f64 / 8.0)))
        .collect();
    let imbalance = check(&spoiled).expect("a 1e-6 error in the forces is seen");
    assert!(
        imbalance.residual > balance::BALANCE_TOLERANCE && imbalance.residual < 1e-5,
        "{imbalance:?}"
    );
    let error = balance::numerical_imbalance(
        0.0,
        &solver.modes,
        imbalance,
        Box::new(solver.lcp.lcp().clone()),
    );
    let StaticError::NumericalImbalance {
        body,
        residual,
        tolerance,
        ..
    } = &error
    else {
        panic!("{error:?}");
    };
    assert_eq!(
        (*body, *residual, *tolerance),
        (0, imbalance.residual, 1e-8)
    );
    assert!(error.to_string().contains("numerical failure"), "{error}");
    assert!(error.lcp().is_some());
}

/// An LCP solver that accepts any problem with a made-up solution
/// (every unknown 1, every `z` basic): the static solve's own check of
/// the pairs' conditions refuses it after it has been written.
#[derive(Debug)]
struct MadeUp;

impl crate::lcp::LcpSolver for MadeUp {
    fn name(&self) -> &'static str {
        "made-up"
    }

    fn solve_into(
        &mut self,
        lcp: &crate::lcp::Lcp,
        solution: &mut crate::lcp::LcpSolution,
        _warm_start: bool,
    ) -> Result<(), crate::lcp::LcpError> {
        let n = lcp.q.nrows();
        solution.z = vec![1.0; n];
        solution.w = vec![1.0; n];
        solution.basic = vec![true; n];
        solution.pivots = 7;
        Ok(())
    }
}

/// A solve that fails after its LCP solver wrote a solution (here one
/// the pairs' check refuses) leaves the static solver as it was: the
/// repeat solve that follows (warm started from the last good
/// solution) is bit for bit that of a solver that never failed. Without
/// the restore, it is warm started from the refused solution, and its
/// displacement differs in the last bits.
#[test]
fn a_solve_that_fails_after_its_lcp_leaves_the_solver_as_it_was() {
    let (mut never_failed, mut solver) = settled_block();
    let (mut failed, mut failing) = settled_block();
    let error = failing
        .solve(
            failed.integrator.matrices(),
            &failed.contact,
            failed.integrator.displacement(),
            &mut MadeUp,
            0.0,
        )
        .unwrap_err();
    assert!(
        matches!(&error, StaticError::Lcp { error, .. }
            if matches!(error, crate::lcp::LcpError::Unverified { .. })),
        "{error:?}"
    );
    let velocity = vec![0.0; never_failed.dof_map.free_dof_count()];
    let (mut expected, mut after_failure) = (StaticSolution::default(), StaticSolution::default());
    never_failed
        .settle(&mut solver, 0.0, &velocity, &mut expected)
        .unwrap();
    failed
        .settle(&mut failing, 0.0, &velocity, &mut after_failure)
        .unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    assert_eq!(
        bits(&after_failure.displacement),
        bits(&expected.displacement)
    );
    assert_eq!(
        bits(&after_failure.contact.normal_force),
        bits(&expected.contact.normal_force)
    );
    assert_eq!(
        bits(&after_failure.contact.tangential_force),
        bits(&expected.contact.tangential_force)
    );
    assert_eq!(after_failure.lcp_pivots, expected.lcp_pivots);
    assert_eq!(
        after_failure.lcp_residual.to_bits(),
        expected.lcp_residual.to_bits()
    );
}

/// Mortar Hertz on the Gmsh half cylinder of `tests/dynamics/hertz_arc.rs`
/// (frictionless, the whole arc the slave surface): the half-width from
/// the converged contact geometry is closer to Hertz's than from one solve
/// on the rows of the reference configuration (the arc's normals tilt as
/// it flattens). `a = 2 sqrt(<x^2>)` from the second moment of the contact
/// forces.
#[test]
fn the_converged_geometry_brings_mortar_hertz_closer() {
    use crate::problem::statics::GEOMETRY_ITERATION_LIMIT;
    let (r, e, nu, a) = (0.02, 2.0e11, 0.3, 1.0e-3);
    let load = a * a * std::f64::consts::PI * 0.5 * e / (1.0 - nu * nu) / (4.0 * r);
    let steel = Material::plane_strain(
        Isotropic {
            youngs_modulus: e,
            poissons_ratio: nu,
            density: 7800.0,
        },
        1.0,
    )
    .unwrap();
    let mesh = |name: &str| {
        Mesh::from_gmsh(format!(
            "{}/tests/data/gmsh/{name}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    };
    let (cylinder_mesh, block_mesh) = (mesh("hertz_cylinder.msh"), mesh("hertz_block.msh"));
    let fixed = block_mesh.node_set("bottom").unwrap().to_vec();
    let mut builder = DynamicContactProblem::builder();
    let cylinder = builder.add_body(
        Body::new(cylinder_mesh, steel).with_load(Load::traction("top", [0.0, -load / (2.0 * r)])),
    );
    let block = builder.add_body(Body::new(block_mesh, steel).with_fixed_nodes(fixed));
    let mut simulation = builder
        .surface_contact(
            Surface::node_set(cylinder, "arc"),
            Surface::node_set(block, "top"),
            0.0,
            SurfaceMethod::Mortar,
        )
        .with_time_step(1e-7)
        .build()
        .unwrap();
    let half_width = |simulation: &Simulation, forces: &[f64]| {
        let (mut f0, mut f2) = (0.0, 0.0);
        for (j, &f) in forces.iter().enumerate() {
            let x = simulation.contact.first_node_dofs(j).reference[0];
            f0 += f;
            f2 += f * x * x;
        }
        2.0 * (f2 / f0).sqrt()
    };
    // One solve on the reference rows.
    let mut solver = solver_for(&simulation).unwrap();
    crate::problem::simulation::statics::loads_at(&mut simulation, 0.0, &mut solver.load).unwrap();
    solver
        .solve(
            simulation.integrator.matrices(),
            &simulation.contact,
            simulation.integrator.displacement(),
            simulation.solver.as_mut(),
            0.0,
        )
        .unwrap();
    let single = half_width(&simulation, &solver.increment.contact.normal_force);
    let solution = simulation.solve_static().unwrap();
    let converged = half_width(&simulation, &solution.contact.normal_force);
    let (single_error, converged_error) = ((single - a).abs() / a, (converged - a).abs() / a);
    println!(
        "mortar a: one solve {single_error:e}, converged {converged_error:e} ({} solves)",
        solution.geometry_iterations
    );
    assert!(
        solution.geometry_iterations > 1 && solution.geometry_iterations < GEOMETRY_ITERATION_LIMIT,
        "{}",
        solution.geometry_iterations
    );
    assert!(
        converged_error < 0.03 && converged_error < single_error,
        "a from one solve {single:e} ({single_error:e}), converged {converged:e} ({converged_error:e})"
    );
}

/// A value of the static LCP that is not finite is refused before the
/// solve, naming the pair, its node and the cause (here a gap poisoned by
/// hand: pairs that cannot touch never enter the LCP, so no model reaches
/// this with finite coordinates and loads).
#[test]
fn a_non_finite_lcp_entry_names_its_pair_node_and_cause() {
    let (simulation, mut solver) = settled_block();
    let nc = solver.pairs.len();
    assert_eq!(nc, simulation.contact.len());
    solver.work.r[nc + 2] = f64::NAN;
    let error = solver
        .non_finite_input(&simulation.contact, 0.5)
        .expect("a NaN slip is refused");
    let StaticError::NonFiniteContact {
        pair,
        node,
        quantity,
        ..
    } = &error
    else {
        panic!("{error:?}");
    };
    assert_eq!((*pair, *quantity), (2, "slip"));
    assert_eq!(*node, simulation.contact.pairs()[2].node);
    let message = error.to_string();
    assert!(
        message.contains("pair 2") && message.contains("out-of-balance load"),
        "{message}"
    );
}
