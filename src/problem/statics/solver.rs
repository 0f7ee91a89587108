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
use super::geometry::{self, GeometryResidual};
use super::indeterminate::{
    drop_balanced_loads, find_indeterminate, remove_directions, IndeterminateDirection,
};
use super::reduced_lcp::ReducedLcp;
use super::rigid_modes::{pinned_dofs, remove_rigid_motion, Mode};
use super::solution::IndeterminateMode;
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
    /// The modal loads as computed, before `check_modal_loads` drops the
    /// parts weak levers balance.
    h_computed: Vec<f64>,
    /// Whether `out_of_balance`, `free_solution`, `h_computed` and
    /// `h_size` are those of the current increment: they depend on `u0`
    /// and the loads only, not on the rows, so the geometry iteration's
    /// solves reuse them.
    free_solution_current: bool,
    /// `D^T P` on the contact DOFs.
    forces: Vec<f64>,
    /// The forces of the LCP's pairs (`pairs` order), for the balance
    /// check.
    pair_normal: Vec<f64>,
    pair_tangential: Vec<f64>,
    /// `D^T P` on the contact DOFs with the rows of the solved state (the
    /// geometry iteration's residual).
    updated_forces: Vec<f64>,
}

/// The factored stiffness (rigid modes pinned), the contact operators and
/// the workspaces of the static increments.
#[derive(Debug)]
pub(crate) struct StaticSolver {
    stiffness: PinnedStiffness,
    modes: Vec<Mode>,
    /// `(K+)_cc` on the contact DOFs, pinned rows and columns zero.
    block: Mat<f64>,
    /// The pairs of the LCP: those that can touch their counterpart
    /// ([`ContactSet::is_active`]); a surface pair with no master point
    /// has no row and never enters it. Their friction coefficients.
    pairs: Vec<usize>,
    mu: Vec<f64>,
    /// `Q = D K+ D^T` and `G = D R` on the rows of `pairs`, for the rows
    /// of `rows_version` (`G` without the indeterminate directions).
    q: Mat<f64>,
    g: Mat<f64>,
    rows_version: u64,
    /// The directions of the free modes that the loaded pairs do not
    /// restrain (`indeterminate.rs`): taken out of `G`.
    indeterminate: Vec<IndeterminateDirection>,
    /// The increment the rows were evaluated after (free DOFs): the
    /// geometry of a re-solve is linearised at `u0 + offset`, its gaps
    /// `gap(u0 + offset) + Dn (dU - offset)`; `None` for the rows of `u0`.
    geometry_offset: Option<Vec<f64>>,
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
            lcp: None,
        })?;
        let mut solver = StaticSolver {
            stiffness: PinnedStiffness {
                factor,
                is_pinned,
                rhs: vec![0.0; n],
                contact_dofs,
            },
            block,
            pairs: Vec::with_capacity(nc),
            mu: Vec::with_capacity(nc),
            q: Mat::zeros(2 * nc, 2 * nc),
            g: Mat::zeros(2 * nc, nm),
            rows_version: 0,
            indeterminate: Vec::new(),
            geometry_offset: None,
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
                h_computed: vec![0.0; nm],
                free_solution_current: false,
                forces: Vec::new(),
                pair_normal: Vec::with_capacity(nc),
                pair_tangential: Vec::with_capacity(nc),
                updated_forces: Vec::new(),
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
        solver.work.updated_forces = vec![0.0; solver.stiffness.contact_dofs.len()];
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
        let forces: Vec<f64> = self.pairs.iter().map(|&j| normal_force[j]).collect();
        self.lcp.prefer_loaded_pairs(&self.g, &self.mu, &forces);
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

    /// The LCP's pairs, `Q` and `G` from the current rows of `contact`.
    fn rebuild(&mut self, contact: &ContactSet) {
        let active = (0..contact.len()).filter(|&j| contact.is_active(j));
        if !active.clone().eq(self.pairs.iter().copied()) {
            let previous = std::mem::take(&mut self.pairs);
            self.pairs.extend(active);
            self.lcp.change_pairs(&previous, &self.pairs, contact.len());
            let na = self.pairs.len();
            self.q.resize_with(2 * na, 2 * na, |_, _| 0.0);
            self.g.resize_with(2 * na, self.modes.len(), |_, _| 0.0);
            self.work.r.resize_with(2 * na, |_| 0.0);
        }
        self.mu.clear();
        self.mu
            .extend(self.pairs.iter().map(|&j| contact.friction()[j]));
        let nc = self.pairs.len();
        let pairs = &self.pairs;
        let row = |a: usize| {
            if a < nc {
                contact.normal_row(pairs[a])
            } else {
                contact.tangent_row(pairs[a - nc])
            }
        };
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
        // The indeterminate directions of these rows, from the pairs the
        // last solution loaded (the directions move with the rows: a
        // rotation about a cylinder's centre as the arc deforms).
        self.indeterminate.clear();
        let previous = &self.increment.contact.normal_force;
        if !self.modes.is_empty() && previous.len() == contact.len() {
            self.work.pair_normal.clear();
            self.work
                .pair_normal
                .extend(self.pairs.iter().map(|&j| previous[j]));
            find_indeterminate(
                &self.modes,
                &self.g,
                &self.work.pair_normal,
                &self.mu,
                &mut self.indeterminate,
            );
        }
        remove_directions(&self.indeterminate, &mut self.g, &self.mu);
        self.lcp.select(&self.g, &self.mu);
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
        let known = self.indeterminate.len();
        let mut result = self.increment_stages(matrices, contact, u0, solver, time);
        if result.is_ok()
            && find_indeterminate(
                &self.modes,
                &self.g,
                &self.work.pair_normal,
                &self.mu,
                &mut self.indeterminate,
            )
        {
            // A direction the solution used that its loaded pairs do not
            // restrain: solved again with it taken out (zero amplitude).
            remove_directions(&self.indeterminate[known..], &mut self.g, &self.mu);
            self.lcp.select(&self.g, &self.mu);
            result = self.increment_stages(matrices, contact, u0, solver, time);
        }
        if result.is_err() {
            if self.indeterminate.len() > known {
                // `G` without those directions: rebuilt by the next solve.
                self.indeterminate.truncate(known);
                self.rows_version = 0;
            }
            self.lcp.restore(&self.g, &self.mu);
        }
        result
    }

    /// The free rigid motions found indeterminate so far (see
    /// `indeterminate.rs`), per body.
    pub(crate) fn indeterminate_modes(&self) -> impl Iterator<Item = IndeterminateMode> + '_ {
        self.indeterminate.iter().map(|d| IndeterminateMode {
            body: d.body,
            motion: d.motion,
        })
    }

    /// The next solve is a new increment: its rows are those of `u0`.
    pub(crate) fn start_increment(&mut self) {
        self.geometry_offset = None;
        self.work.free_solution_current = false;
    }

    /// The next solve re-linearises the contact geometry at the state of
    /// the last solve: the rows of `contact` are evaluated there (`u0 +
    /// dU`), and the increment is still measured from `u0`.
    pub(crate) fn linearise_at_last_state(&mut self) {
        let du = &self.increment.displacement;
        match &mut self.geometry_offset {
            Some(offset) => offset.copy_from_slice(du),
            None => self.geometry_offset = Some(du.clone()),
        }
    }

    /// How far the last solution is from the contact conditions on the
    /// geometry of its own state (`contact` updated there), see
    /// `geometry.rs`.
    pub(crate) fn geometry_residual(&mut self, contact: &ContactSet) -> GeometryResidual {
        geometry::residual(
            contact,
            &self.stiffness.contact_dofs,
            &self.work.forces,
            &self.increment,
            &mut self.work.updated_forces,
        )
    }

    /// The first entry of the increment's LCP data (`r`, then `Q`) that is
    /// not finite, as the error that names its pair, slave node and cause.
    fn non_finite_input(&self, contact: &ContactSet, time: f64) -> Option<StaticError> {
        let nc = self.pairs.len();
        let error = |a: usize, quantity: &'static str, value: f64, cause: &'static str| {
            let pair = self.pairs[a % nc];
            StaticError::NonFiniteContact {
                time,
                pair,
                node: contact.pairs()[pair].node,
                quantity,
                value,
                cause,
            }
        };
        for a in 0..2 * nc {
            let value = self.work.r[a];
            if value.is_finite() {
                continue;
            }
            let (quantity, cause) = if a >= nc {
                ("slip", geometry::CAUSE_LOAD)
            } else if !contact.gap0()[self.pairs[a]].is_finite() {
                ("gap", geometry::CAUSE_GAP)
            } else {
                ("gap", geometry::CAUSE_LOAD)
            };
            return Some(error(a, quantity, value, cause));
        }
        for b in 0..2 * nc {
            for a in 0..2 * nc {
                let value = self.q[(a, b)];
                if !value.is_finite() {
                    return Some(error(a, "compliance", value, geometry::CAUSE_STIFFNESS));
                }
            }
        }
        None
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
        self.check_modal_loads(time)?;
        self.solve_lcp(contact, solver, time)?;
        self.recover_increment(contact, u0);
        match balance::modal_imbalance(
            &self.work.h,
            &self.work.h_size,
            &self.g,
            &self.work.pair_normal,
            &self.work.pair_tangential,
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
        // A solve of the geometry iteration (same `u0`, same loads): the
        // free solution and the modal loads are those of the increment's
        // first solve; only the rows' right-hand side changes.
        let reuse = self.geometry_offset.is_some() && self.work.free_solution_current;
        if !reuse {
            self.free_solution_and_modal_loads(matrices, u0);
        }
        let work = &mut self.work;
        work.h.copy_from_slice(&work.h_computed);
        let nc = self.pairs.len();
        let dofs = &self.stiffness.contact_dofs;
        for (a, &j) in self.pairs.iter().enumerate() {
            let gap0 = contact.gap0()[j];
            let normal = contact.normal_row(j);
            work.r[a] = gap0 + dot_free(normal, dofs, &work.free_solution);
            if let Some(offset) = &self.geometry_offset {
                work.r[a] -= dot_free(normal, dofs, offset);
            }
            work.r[nc + a] = dot_free(contact.tangent_row(j), dofs, &work.free_solution);
        }
    }

    /// `f0 = F - K u0`, `x0 = K+ f0`, and the modal loads `h = R^T f0`
    /// with the size of their terms, into the work (`h_computed`).
    fn free_solution_and_modal_loads(&mut self, matrices: &SystemMatrices, u0: &[f64]) {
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
            work.h_computed[m] = h;
            work.h_size[m] = size;
        }
        work.free_solution_current = true;
    }

    /// The part of the modal loads that no pair can act on must vanish (a
    /// frictionless floor and a horizontal load), relative to the terms
    /// the modal loads are made of; and the amplitudes must be
    /// eliminable. Otherwise the loads drive a free rigid motion:
    /// [`StaticError::NotInEquilibrium`].
    fn check_modal_loads(&mut self, time: f64) -> Result<(), StaticError> {
        if self.modes.is_empty() {
            return Ok(());
        }
        if drop_balanced_loads(&self.indeterminate, &mut self.work.h).is_some() {
            // A load along a weakly held direction, beyond what its lever
            // holds: the motion is driven, not indeterminate.
            let unbalanced = UnbalancedLoad::of(&self.modes, &self.g, &self.mu, &self.work.h);
            return Err(unbalanced.not_in_equilibrium(time, None));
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
            let unbalanced = UnbalancedLoad::of(&self.modes, &self.g, &self.mu, &self.work.h);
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
        if let Some(error) = self.non_finite_input(contact, time) {
            return Err(error);
        }
        let mu = &self.mu;
        if let Err(error) = self.lcp.assemble(self.q.as_ref(), self.work.r.as_ref(), mu) {
            // Its data are not an LCP (`error` names the entry): the solver
            // was given nothing.
            return Err(StaticError::Lcp {
                time,
                error,
                lcp: None,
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
        let mu = &self.mu;
        let z = &self.lcp.zfull;
        let work = &mut self.work;
        work.forces.iter_mut().for_each(|g| *g = 0.0);
        let out = &mut self.increment.contact;
        // The pairs outside the LCP: no force, their gap (`+inf` for a
        // slave node with no master point), no slip, open.
        for v in [
            &mut out.normal_force,
            &mut out.tangential_force,
            &mut out.slip,
        ] {
            v.clear();
            v.resize(nc, 0.0);
        }
        out.gap.clear();
        out.gap.extend_from_slice(contact.gap0());
        out.status.clear();
        out.status.resize(nc, PairStatus::Open);
        work.pair_normal.clear();
        work.pair_tangential.clear();
        for (a, &j) in self.pairs.iter().enumerate() {
            let pn = z[3 * a];
            let pt = 2.0 * z[3 * a + 1] - mu[a] * pn;
            out.normal_force[j] = pn;
            out.tangential_force[j] = pt;
            work.pair_normal.push(pn);
            work.pair_tangential.push(pt);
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
        for (a, &j) in self.pairs.iter().enumerate() {
            let normal = contact.normal_row(j);
            let mut gap = contact.gap0()[j] + dot_free(normal, dofs, du);
            if let Some(offset) = &self.geometry_offset {
                gap -= dot_free(normal, dofs, offset);
            }
            let slip = dot_free(contact.tangent_row(j), dofs, du);
            out.gap[j] = gap;
            out.slip[j] = slip;
            let pn = out.normal_force[j];
            out.status[j] = if pn <= tol * sf {
                PairStatus::Open
            } else if slip.abs() > tol * sl || mu[a] == 0.0 {
                PairStatus::Slip
            } else {
                PairStatus::Stick
            };
        }
        let solution = self.lcp.solution();
        self.increment.lcp_pivots = solution.pivots();
        self.increment.lcp_residual = solution.residual();
        self.increment.lcp_dimension = 3 * self.pairs.len();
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
#[path = "solver_tests.rs"]
mod tests;
