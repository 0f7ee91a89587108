//! The static frictional contact solve (`docs/theory.md`, "Static
//! contact"): one factorization of the stiffness with the rigid-body modes
//! of the unsupported bodies pinned, and one mixed LCP per increment whose
//! free unknowns are the amplitudes of those modes.
//!
//! An increment runs in stages: the out-of-balance load and its free
//! solution, the modal loads and the check that the pairs can act on them,
//! the LCP ([`ReducedLcp`]), the increment recovered from its forces, and
//! the check that they balance the modes ([`balance`](super::balance)).

use faer::Mat;

use crate::assembly::SystemMatrices;
use crate::contact::{ContactRow, ContactSet, ContactSolution, PairStatus};
use crate::integrator::Factorization;
use crate::lcp::LcpSolver;
use crate::linalg::{ContactOrderedCholesky, Solves};

use super::balance::{self, UnbalancedLoad};
use super::reduced_lcp::{empty_lcp, ReducedLcp};
use super::rigid_modes::{pinned_dofs, remove_rigid_motion, Mode};
use super::{RigidMotion, StaticError};

/// The part of the modal load no pair can act on, relative to the terms it
/// is made of, above which it is a load and not round-off.
const UNREACHABLE_LOAD: f64 = 1e-10;

/// The result of one static increment, in the solver's storage.
#[derive(Clone, Debug, Default)]
pub(crate) struct Increment {
    /// `dU` on the free DOFs.
    pub(crate) displacement: Vec<f64>,
    /// `U0 + dU` on the free DOFs: the state after the increment.
    pub(crate) state: Vec<f64>,
    /// Per pair: force, gap after the increment, slip of the increment,
    /// status.
    pub(crate) contact: ContactSolution,
    pub(crate) lcp_pivots: usize,
    pub(crate) lcp_residual: f64,
    pub(crate) lcp_dimension: usize,
}

/// `K` factored with the free rigid-body modes pinned (`K+`), with the
/// contact DOFs last.
#[derive(Debug)]
struct PinnedStiffness {
    factor: ContactOrderedCholesky,
    is_pinned: Vec<bool>,
    contact_dofs: Vec<usize>,
    /// The right-hand side of a solve.
    rhs: Vec<f64>,
}

impl PinnedStiffness {
    /// `out = K+ (f + E_c forces)` (`forces` on the contact DOFs, if any),
    /// pinned entries zero.
    fn apply_inverse(&mut self, f: &[f64], forces: Option<&[f64]>, out: &mut [f64]) {
        self.rhs.copy_from_slice(f);
        if let Some(forces) = forces {
            for (&d, &g) in self.contact_dofs.iter().zip(forces) {
                self.rhs[d] += g;
            }
        }
        for (r, &p) in self.rhs.iter_mut().zip(&self.is_pinned) {
            if p {
                *r = 0.0;
            }
        }
        self.factor.forward(&self.rhs);
        self.factor.backward(out);
        for (x, &p) in out.iter_mut().zip(&self.is_pinned) {
            if p {
                *x = 0.0;
            }
        }
    }
}

/// The vectors of one increment, recomputed by every solve.
#[derive(Debug)]
struct IncrementWork {
    /// `u0` without the rigid-body motion of the free modes.
    elastic: Vec<f64>,
    /// The out-of-balance load `f0 = F - K u0` and its free solution
    /// `x0 = K+ f0` (free DOFs).
    out_of_balance: Vec<f64>,
    free_solution: Vec<f64>,
    /// `|F| + |K| |u0|` per free DOF: the size of the terms of `f0`.
    term_size: Vec<f64>,
    /// The pairs' right-hand side `r` (gaps then slips of `x0`).
    r: faer::Col<f64>,
    /// Per mode, the modal load `h = R^T f0` and `sum |R_i| (|F_i| + (|K|
    /// |u0|)_i)`, the size of its terms.
    h: Vec<f64>,
    h_size: Vec<f64>,
    /// `D^T P` on the contact DOFs.
    forces: Vec<f64>,
}

/// The factored stiffness (rigid modes pinned), the contact operators and
/// the workspaces of the static increments.
#[derive(Debug)]
pub(crate) struct StaticSolver {
    stiffness: PinnedStiffness,
    modes: Vec<Mode>,
    /// `(K+)_cc` on the contact DOFs, pinned rows and columns zero.
    block: Mat<f64>,
    /// `Q = D K+ D^T` and `G = D R` for the rows of `rows_version`.
    q: Mat<f64>,
    g: Mat<f64>,
    rows_version: u64,
    /// `|K|` in compressed columns: the size of the terms of `K u0`, which
    /// decides whether a modal load no pair acts on is round-off.
    abs_stiffness: (Vec<usize>, Vec<usize>, Vec<f64>),
    lcp: ReducedLcp,
    work: IncrementWork,
    /// The load of the next increment (free DOFs, the prescribed
    /// displacements' load included), written by the caller.
    pub(crate) load: Vec<f64>,
    pub(crate) increment: Increment,
}

impl StaticSolver {
    /// Factor `K` with the free rigid-body modes of `modes` pinned and the
    /// contact DOFs of `contact` last.
    pub(crate) fn new(
        matrices: &SystemMatrices,
        contact: &ContactSet,
        modes: Vec<Mode>,
    ) -> Result<StaticSolver, StaticError> {
        let n = matrices.free_dof_count();
        let pinned = pinned_dofs(&modes);
        let mut is_pinned = vec![false; n];
        for &p in &pinned {
            is_pinned[p] = true;
        }
        let mut k = matrices.combination(0.0, 1.0);
        // |K| (full pattern, symmetric): the size of the terms of K u0.
        let abs_stiffness = (
            k.symbolic().col_ptr().to_vec(),
            k.symbolic().row_idx().to_vec(),
            k.val().iter().map(|v| v.abs()).collect::<Vec<f64>>(),
        );
        let diagonal_scale = {
            let (cp, ri, v) = (&abs_stiffness.0, &abs_stiffness.1, k.val());
            let mut largest: f64 = 0.0;
            for j in 0..n {
                for p in cp[j]..cp[j + 1] {
                    if ri[p] == j {
                        largest = largest.max(v[p].abs());
                    }
                }
            }
            if largest > 0.0 {
                largest
            } else {
                1.0
            }
        };
        {
            let (cp, ri) = (&abs_stiffness.0, &abs_stiffness.1);
            let values = k.val_mut();
            for j in 0..n {
                for p in cp[j]..cp[j + 1] {
                    let i = ri[p];
                    if is_pinned[i] || is_pinned[j] {
                        values[p] = if i == j { diagonal_scale } else { 0.0 };
                    }
                }
            }
        }
        let contact_dofs = contact.contact_dofs().to_vec();
        let factor = ContactOrderedCholesky::with_kind(
            k.as_ref(),
            &contact_dofs,
            "stiffness (K, rigid-body modes pinned)",
            Factorization::Auto,
            // One factorization and a few solves: the search over orderings
            // costs more set-up than it saves here.
            Solves::Few,
        )
        .map_err(StaticError::Factorization)?;
        let mut block = factor.contact_block_of_inverse();
        for (l, &d) in contact_dofs.iter().enumerate() {
            if is_pinned[d] {
                for m in 0..contact_dofs.len() {
                    block[(l, m)] = 0.0;
                    block[(m, l)] = 0.0;
                }
            }
        }
        let nc = contact.len();
        let nm = modes.len();
        let lcp = ReducedLcp::new(nm, nc).map_err(|error| StaticError::Lcp {
            time: 0.0,
            error,
            lcp: Box::new(empty_lcp()),
        })?;
        let mut solver = StaticSolver {
            stiffness: PinnedStiffness {
                factor,
                is_pinned,
                rhs: vec![0.0; n],
                contact_dofs,
            },
            block,
            q: Mat::zeros(2 * nc, 2 * nc),
            g: Mat::zeros(2 * nc, nm),
            rows_version: 0,
            abs_stiffness,
            lcp,
            work: IncrementWork {
                elastic: vec![0.0; n],
                out_of_balance: vec![0.0; n],
                free_solution: vec![0.0; n],
                term_size: vec![0.0; n],
                r: faer::Col::zeros(2 * nc),
                h: vec![0.0; nm],
                h_size: vec![0.0; nm],
                forces: Vec::new(),
            },
            load: vec![0.0; n],
            increment: Increment {
                displacement: vec![0.0; n],
                state: vec![0.0; n],
                ..Increment::default()
            },
            modes,
        };
        solver.work.forces = vec![0.0; solver.stiffness.contact_dofs.len()];
        solver.rebuild(contact);
        Ok(solver)
    }

    /// Start from a solution with these normal forces (per pair): the
    /// free amplitudes are then eliminated with pairs that carried a force
    /// in it where possible (see `Reduction::select`). Forces of another
    /// length, or none above round-off, change nothing.
    pub(crate) fn prefer_loaded_pairs(&mut self, contact: &ContactSet, normal_force: &[f64]) {
        let largest = normal_force.iter().fold(0.0f64, |m, p| m.max(p.abs()));
        if self.modes.is_empty() || normal_force.len() != contact.len() || largest == 0.0 {
            return;
        }
        self.lcp
            .prefer_loaded_pairs(&self.g, contact.friction(), normal_force);
    }

    /// A free rigid-body mode that no pair's row touches (body and
    /// motion): nothing can ever hold it.
    pub(crate) fn unreachable_mode(&self) -> Option<(usize, RigidMotion)> {
        let rows = self.g.nrows();
        self.modes.iter().enumerate().find_map(|(m, mode)| {
            let reached = (0..rows).any(|a| self.g[(a, m)] != 0.0);
            (!reached).then(|| (mode.body, mode.motion()))
        })
    }

    /// `Q` and `G` from the current rows of `contact`.
    fn rebuild(&mut self, contact: &ContactSet) {
        let nc = contact.len();
        let row = |a: usize| contact.stacked_row(a);
        for b in 0..2 * nc {
            for a in 0..2 * nc {
                let mut sum = 0.0;
                for &(k, ck) in row(a).entries() {
                    for &(l, cl) in row(b).entries() {
                        sum += ck * cl * self.block[(k, l)];
                    }
                }
                self.q[(a, b)] = sum;
            }
            for (m, mode) in self.modes.iter().enumerate() {
                self.g[(b, m)] = row(b)
                    .entries()
                    .iter()
                    .map(|&(k, c)| c * mode.value(self.stiffness.contact_dofs[k]))
                    .sum();
            }
        }
        self.lcp.select(&self.g, contact.friction());
        self.rows_version = contact.rows_version();
    }

    /// One static increment from `u0` (free DOFs) under
    /// [`load`](Self::load), with the geometry of `contact` evaluated at
    /// `u0`. On success the result is in [`increment`](Self::increment); on
    /// error the solver goes on as if the increment had not been tried (the
    /// warm start and the preferred pairs of the last successful one).
    pub(crate) fn solve(
        &mut self,
        matrices: &SystemMatrices,
        contact: &ContactSet,
        u0: &[f64],
        solver: &mut dyn LcpSolver,
        time: f64,
    ) -> Result<(), StaticError> {
        if contact.rows_version() != self.rows_version {
            self.rebuild(contact);
        }
        self.lcp.save();
        let result = self.increment_stages(matrices, contact, u0, solver, time);
        if result.is_err() {
            self.lcp.restore(&self.g, contact.friction());
        }
        result
    }

    /// After a successful [`solve`](Self::solve) whose increment the
    /// caller refuses (it inverts an element): go on as if it had not
    /// been tried, as after a failed one.
    pub(crate) fn forget_increment(&mut self, contact: &ContactSet) {
        self.lcp.restore(&self.g, contact.friction());
    }

    /// The stages of [`solve`](Self::solve).
    fn increment_stages(
        &mut self,
        matrices: &SystemMatrices,
        contact: &ContactSet,
        u0: &[f64],
        solver: &mut dyn LcpSolver,
        time: f64,
    ) -> Result<(), StaticError> {
        self.out_of_balance_load(matrices, contact, u0);
        self.check_modal_loads(contact, time)?;
        self.solve_lcp(contact, solver, time)?;
        self.recover_increment(contact, u0);
        let out = &self.increment.contact;
        match balance::modal_imbalance(
            &self.work.h,
            &self.work.h_size,
            &self.g,
            &out.normal_force,
            &out.tangential_force,
        ) {
            Some(imbalance) => Err(balance::numerical_imbalance(
                time,
                &self.modes,
                imbalance,
                Box::new(self.lcp.lcp().clone()),
            )),
            None => Ok(()),
        }
    }

    /// The out-of-balance load `f0 = F - K u0`, `x0 = K+ f0`, the pairs'
    /// `r` from `x0`, and the modal loads `h = R^T f0` with the size of
    /// their terms.
    fn out_of_balance_load(&mut self, matrices: &SystemMatrices, contact: &ContactSet, u0: &[f64]) {
        let work = &mut self.work;
        // The free rigid-body modes are in the null space of K, so K u0 is
        // computed on u0 without them: on u0 itself its round-off is
        // eps |K| |u0|, which for a body that has moved rigidly (a block
        // settled onto a tilted plane) swamps the elastic forces and leaves
        // a repeat solve out of balance.
        remove_rigid_motion(&self.modes, u0, &mut work.elastic);
        matrices.stiffness_times(&work.elastic, &mut work.out_of_balance);
        for (r, &f) in work.out_of_balance.iter_mut().zip(&self.load) {
            *r = f - *r;
        }
        self.stiffness
            .apply_inverse(&work.out_of_balance, None, &mut work.free_solution);
        let nc = contact.len();
        let dofs = &self.stiffness.contact_dofs;
        for j in 0..nc {
            let gap0 = contact.gap0()[j];
            work.r[j] = gap0 + dot_free(contact.normal_row(j), dofs, &work.free_solution);
            work.r[nc + j] = dot_free(contact.tangent_row(j), dofs, &work.free_solution);
        }
        if !self.modes.is_empty() {
            let (cp, ri, av) = &self.abs_stiffness;
            for (j, t) in work.term_size.iter_mut().enumerate() {
                *t = self.load[j].abs()
                    + (cp[j]..cp[j + 1])
                        .map(|p| av[p] * work.elastic[ri[p]].abs())
                        .sum::<f64>();
            }
        }
        for (m, mode) in self.modes.iter().enumerate() {
            let (mut h, mut size) = (0.0, 0.0);
            for (i, v) in mode.values.iter().enumerate() {
                h += v * work.out_of_balance[mode.start + i];
                size += (v * work.term_size[mode.start + i]).abs();
            }
            work.h[m] = h;
            work.h_size[m] = size;
        }
    }

    /// The part of the modal loads that no pair can act on must vanish (a
    /// frictionless floor and a horizontal load), relative to the terms
    /// the modal loads are made of; and the amplitudes must be
    /// eliminable. Otherwise the loads drive a free rigid motion:
    /// [`StaticError::NotInEquilibrium`].
    fn check_modal_loads(&mut self, contact: &ContactSet, time: f64) -> Result<(), StaticError> {
        if self.modes.is_empty() {
            return Ok(());
        }
        let load_size = self
            .work
            .h_size
            .iter()
            .fold(0.0, |sum: f64, size| sum + size * size);
        let (unreachable, _) = self.lcp.unreachable_load(&self.work.h);
        if !self.lcp.is_reducible() || unreachable > UNREACHABLE_LOAD * load_size.sqrt() {
            // The pairs' own friction: the pairs' LCP of this increment is
            // not assembled yet.
            let unbalanced =
                UnbalancedLoad::of(&self.modes, &self.g, contact.friction(), &self.work.h);
            // No LCP of this increment was formed.
            return Err(unbalanced.not_in_equilibrium(time, None));
        }
        Ok(())
    }

    /// The pairs' LCP of eq. 61, the free amplitudes eliminated
    /// (`reduction.rs`): an ordinary LCP of dimension 3 nc, solved.
    fn solve_lcp(
        &mut self,
        contact: &ContactSet,
        solver: &mut dyn LcpSolver,
        time: f64,
    ) -> Result<(), StaticError> {
        let mu = contact.friction();
        if let Err(error) = self.lcp.assemble(self.q.as_ref(), self.work.r.as_ref(), mu) {
            return Err(StaticError::Lcp {
                time,
                error,
                lcp: Box::new(self.lcp.lcp().clone()),
            });
        }
        if let Err(error) = self.lcp.solve(&self.g, &self.work.h, mu, solver) {
            let (modes, g, h) = (&self.modes, &self.g, &self.work.h);
            let pairs = self.lcp.pairs_lcp();
            return Err(balance::lcp_failure(
                time,
                error,
                Box::new(self.lcp.lcp().clone()),
                || UnbalancedLoad::of(modes, g, pairs.mu(), h),
            ));
        }
        Ok(())
    }

    /// From the LCP's solution: the contact forces, the increment
    /// `dU = K+ (f0 + D^T P) + R a`, the state `u0 + dU`, the gaps after
    /// the increment and the slips of the increment, the pairs' status.
    fn recover_increment(&mut self, contact: &ContactSet, u0: &[f64]) {
        let nc = contact.len();
        let mu = contact.friction();
        let z = &self.lcp.zfull;
        let work = &mut self.work;
        work.forces.iter_mut().for_each(|g| *g = 0.0);
        let out = &mut self.increment.contact;
        for v in [
            &mut out.normal_force,
            &mut out.tangential_force,
            &mut out.gap,
            &mut out.slip,
        ] {
            v.resize(nc, 0.0);
        }
        out.status.resize(nc, PairStatus::Open);
        for j in 0..nc {
            let pn = z[3 * j];
            let pt = 2.0 * z[3 * j + 1] - mu[j] * pn;
            out.normal_force[j] = pn;
            out.tangential_force[j] = pt;
            contact.normal_row(j).add_transpose_to(pn, &mut work.forces);
            contact
                .tangent_row(j)
                .add_transpose_to(pt, &mut work.forces);
        }
        let du = &mut self.increment.displacement;
        self.stiffness
            .apply_inverse(&work.out_of_balance, Some(&work.forces), du);
        for (mode, &a) in self.modes.iter().zip(&self.lcp.amplitude) {
            for (i, v) in mode.values.iter().enumerate() {
                du[mode.start + i] += a * v;
            }
        }
        for ((x, a), d) in self.increment.state.iter_mut().zip(u0).zip(du.iter()) {
            *x = a + d;
        }
        // Gaps after the increment and slips of the increment, from dU.
        let pairs = self.lcp.pairs_lcp();
        let sl = pairs.length_scale();
        let sf = pairs.force_scale();
        let tol = pairs.status_tolerance();
        let dofs = &self.stiffness.contact_dofs;
        for j in 0..nc {
            let gap = contact.gap0()[j] + dot_free(contact.normal_row(j), dofs, du);
            let slip = dot_free(contact.tangent_row(j), dofs, du);
            out.gap[j] = gap;
            out.slip[j] = slip;
            let pn = out.normal_force[j];
            out.status[j] = if pn <= tol * sf {
                PairStatus::Open
            } else if slip.abs() > tol * sl || mu[j] == 0.0 {
                PairStatus::Slip
            } else {
                PairStatus::Stick
            };
        }
        let solution = self.lcp.solution();
        self.increment.lcp_pivots = solution.pivots();
        self.increment.lcp_residual = solution.residual();
        self.increment.lcp_dimension = 3 * nc;
    }
}

/// A contact row times a vector of the free DOFs (`contact_dofs[k]` the
/// free DOF of the row's entry `k`).
fn dot_free(row: ContactRow<'_>, contact_dofs: &[usize], x: &[f64]) -> f64 {
    row.entries()
        .iter()
        .map(|&(k, c)| c * x[contact_dofs[k]])
        .sum()
}

#[cfg(test)]
mod tests {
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
        let (mut expected, mut after_failure) =
            (StaticSolution::default(), StaticSolution::default());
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
}
