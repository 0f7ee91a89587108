//! One time step of the Kim–Kwak scheme: the solution procedure's steps 1
//! to 4, in preallocated storage.

use std::cell::{Cell, OnceCell, RefCell};

use faer::{ColRef, Mat};

use crate::assembly::SystemMatrices;
use crate::contact::{ContactSet, ContactSolution, FrictionalContactLcp, PairStatus};
use crate::lcp::{Lcp, LcpError, LcpSolution, LcpSolver};
use crate::linalg::{ContactOrderedCholesky, FactorizationError};

use super::impulse::{ImpulseSystem, PairClass};
use super::operators::{ContactDofBlocks, MassInverse, PairOperators};
use super::{Factorization, ImpactCorrection, IntegratorError, KimKwak};

/// How often (in steps) `K U`, `M V` and `K V` are recomputed as products
/// instead of updated from the increment (see `Integrator::step`): the
/// updates save one of the two or three sparse products per step, and the
/// recomputation keeps their round-off from accumulating over long runs.
const EXACT_PRODUCTS_INTERVAL: usize = 64;

/// Why a step failed. The integrator's state is the one before the step.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StepFailure {
    /// The LCP could not be solved; the problem is attached so it can be
    /// written with [`crate::lcp::write_lcp_json`] and replayed.
    #[error("{source}")]
    Lcp {
        /// The solver's error.
        source: LcpError,
        /// The LCP that failed.
        lcp: Box<Lcp>,
    },
    /// The LCP could not even be formed: its data are not finite (the
    /// simulation has blown up, or a load returned a non-finite value).
    #[error("the contact LCP could not be formed: {source}")]
    InvalidLcp {
        /// The reason.
        source: LcpError,
    },
    /// The impulse system of eqs. 65-67 is singular.
    #[error("the impulse system (eqs. 65-67) is singular for the {pairs} pairs in contact")]
    SingularImpulseSystem {
        /// Number of pairs in contact.
        pairs: usize,
    },
}

/// What one step produced, in storage reused from step to step.
#[derive(Clone, Debug, Default)]
pub struct StepOutcome {
    /// Per pair: the final `Pn`, `Pt`, `gap3`, `slip3` and status.
    pub contact: ContactSolution,
    /// Normal impulses `Phi` applied at the start of the step.
    pub normal_impulse: Vec<f64>,
    /// Tangential impulses `Psi`.
    pub tangential_impulse: Vec<f64>,
    /// Kinetic energy just after the impulses minus just before (negative
    /// when the impulses remove energy).
    pub impulse_energy_change: f64,
    /// Work of the contact forces over the step, `P . D (U3 - U1)`.
    pub contact_work: f64,
    /// Work of the external loads over the step, `F* . (U3 - U1)`.
    pub external_work: f64,
    /// Kinetic energy at the end of the step, `V3^T M V3 / 2`.
    pub kinetic_energy: f64,
    /// Elastic energy at the end of the step, `U3^T K U3 / 2` over all
    /// degrees of freedom.
    pub elastic_energy: f64,
    /// Number of LCPs solved (0 without pairs, 1, or 2 with an impulse).
    pub lcp_solves: usize,
    /// Lemke pivots, summed over the LCPs of the step.
    pub lcp_pivots: usize,
    /// PGS sweeps, summed over the LCPs of the step.
    pub lcp_iterations: usize,
    /// Largest dimensionless residual of the step's LCPs (formulation.md).
    pub lcp_residual: f64,
    /// Unknowns of the step's last LCP (three per pair that entered it; 0
    /// if no pair could close and no LCP was solved).
    pub lcp_dimension: usize,
    /// Whether `Q`, `W`, `H` were rebuilt because the rows changed.
    pub operators_rebuilt: bool,
}

impl StepOutcome {
    fn resize(&mut self, pairs: usize) {
        self.normal_impulse.resize(pairs, 0.0);
        self.tangential_impulse.resize(pairs, 0.0);
    }
}

/// The Kim–Kwak integrator for one structure: factored `M*` and `M`, the
/// cached contact operators, the current state on the free degrees of
/// freedom, and every workspace a step needs.
#[derive(Debug)]
pub struct Integrator {
    params: KimKwak,
    dt: f64,
    matrices: SystemMatrices,
    /// `M*`, factored with the contact DOFs last.
    effective: ContactOrderedCholesky,
    /// `M^-1` (a factor of `M` with the contact DOFs last, or a lumped
    /// inverse); in a cell, because the velocity is computed from it on
    /// request ([`Integrator::velocity`] takes `&self`).
    mass_inverse: RefCell<MassInverse>,
    contact_dofs: Vec<usize>,
    blocks: ContactDofBlocks,
    pair_operators: PairOperators,
    lcp: Option<FrictionalContactLcp>,
    /// Whether `lcp`'s matrix is that of the current rows and of
    /// `assembled`, the pairs it was assembled for.
    lcp_matrix_current: bool,
    assembled: Vec<usize>,
    solution: LcpSolution,
    first: ContactSolution,
    warm_start: bool,
    /// Only pairs that can close enter the LCP (see [`Integrator::set_pair_filter`]).
    pair_filter: bool,
    /// The pairs of the LCP being solved, ascending, and a mask of them.
    active: Vec<usize>,
    in_active: Vec<bool>,
    /// Pairs closed at the end of the previous step.
    was_closed: Vec<bool>,
    /// The LCP data restricted to the active pairs.
    active_q: Mat<f64>,
    /// `r = (Rn, Rt)` of the active pairs.
    active_r: Vec<f64>,
    active_mu: Vec<f64>,
    active_solution: ContactSolution,
    /// Energy of the prescribed displacements alone, `u_p^T K_pp u_p / 2`.
    prescribed_energy: f64,

    // State at the start of the next step, and products with it.
    displacement: Vec<f64>,
    /// The velocity `V`, or with `lazy_velocity` its part `W` in
    /// `V = W - M^-1 E_c p` (see [`Integrator::velocity`]).
    velocity: Vec<f64>,
    /// Whether the velocity is kept as `W` and `p` (the trapezoidal rule
    /// with a consistent mass: then nothing else in a step needs the full
    /// velocity jump `M^-1 D^T I` of the impulses).
    lazy_velocity: bool,
    /// `p`, on the contact DOFs.
    pending_impulse: Vec<f64>,
    /// Whether `p` is nonzero (else `V = W`).
    pending: bool,
    /// `V` computed from `W` and `p` on request, until the state changes.
    materialized: OnceCell<Vec<f64>>,
    /// The storage of `materialized` between uses (so that it is not
    /// allocated again).
    spare_velocity: SpareVector,
    /// `V3` on the contact DOFs (lazy velocity), for the kinetic energy;
    /// that of the current state whenever `pending`.
    end_contact_velocity: Vec<f64>,
    stiffness_displacement: Vec<f64>,
    mass_velocity: Vec<f64>,

    // Workspaces.
    rhs: Vec<f64>,
    /// `F* = (1 - gamma) F(t_n) + gamma F(t_n + dt)`.
    load_star: Vec<f64>,
    /// `U3 - U1`.
    increment: Vec<f64>,
    next_displacement: Vec<f64>,
    next_velocity: Vec<f64>,
    next_stiffness_displacement: Vec<f64>,
    next_mass_velocity: Vec<f64>,
    /// `K V1`, kept only when the scheme needs it (`2 beta != gamma`).
    stiffness_velocity: Vec<f64>,
    next_stiffness_velocity: Vec<f64>,
    /// Steps since `K U`, `M V` (and `K V`) were last computed as products
    /// rather than updated (see [`EXACT_PRODUCTS_INTERVAL`]).
    steps_since_exact_products: usize,
    /// `M^-1 D^T I`, the velocity jump of the impulses.
    impulse_velocity: Vec<f64>,
    contact_free: Vec<f64>,
    contact_velocity: Vec<f64>,
    contact_forces: Vec<f64>,
    contact_impulses: Vec<f64>,
    rn: Vec<f64>,
    rt: Vec<f64>,
    normal_velocity: Vec<f64>,
    tangential_velocity: Vec<f64>,
    in_contact: Vec<usize>,
    /// What the impulse system's matrix depends on besides `W`: per pair,
    /// open, sticking, or slipping (with the sign of its force).
    impulse_classes: Vec<PairClass>,
    /// The impulse system, factored and updated across steps.
    impulse_system: ImpulseSystem,
    impulse_rhs: Vec<f64>,
}

impl Integrator {
    /// Factor `M*` (and `M` for a consistent mass), compute the contact
    /// operators for the pairs of `contact` (whose geometry must have been
    /// updated once), and start from `displacement`, `velocity` (free
    /// degrees of freedom).
    pub fn new(
        params: KimKwak,
        dt: f64,
        matrices: SystemMatrices,
        contact: &ContactSet,
        displacement: Vec<f64>,
        velocity: Vec<f64>,
    ) -> Result<Integrator, IntegratorFailure> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(IntegratorError::InvalidTimeStep(dt).into());
        }
        let n = matrices.num_free();
        for (what, found) in [
            ("displacement", displacement.len()),
            ("velocity", velocity.len()),
        ] {
            if found != n {
                return Err(IntegratorError::StateLength {
                    what,
                    found,
                    expected: n,
                }
                .into());
            }
        }
        let effective_matrix = matrices.combination(2.0 / (dt * dt), 2.0 * params.beta());
        let contact_dofs = contact.contact_dofs().to_vec();
        let effective = ContactOrderedCholesky::with_kind(
            effective_matrix.as_ref(),
            &contact_dofs,
            "effective (M*)",
            params.requested_factorization(),
        )?;
        let mass_inverse = match matrices.lumped_mass_diagonal() {
            Some(diagonal) => {
                if diagonal.iter().any(|&m| m.is_nan() || m <= 0.0) {
                    return Err(FactorizationError::NotPositiveDefinite { matrix: "mass" }.into());
                }
                MassInverse::Diagonal(diagonal.iter().map(|m| 1.0 / m).collect())
            }
            // The same pattern: the ordering and symbolic analysis of M*.
            None => MassInverse::Factor(Box::new(ContactOrderedCholesky::with_structure_of(
                &effective,
                matrices.mass(),
                "mass",
            )?)),
        };
        let blocks = ContactDofBlocks {
            effective: effective.contact_block_of_inverse(),
            mass: mass_inverse.contact_block(&contact_dofs),
        };
        let nc = contact.len();
        let mut pair_operators = PairOperators::new(nc);
        pair_operators.recompute(contact, &blocks, &params, dt);
        let zeros = vec![0.0; n];
        let prescribed_energy = matrices.elastic_energy(&zeros);
        let m = contact_dofs.len();
        let mut integrator = Integrator {
            params,
            dt,
            effective,
            mass_inverse: RefCell::new(mass_inverse),
            contact_dofs,
            blocks,
            pair_operators,
            lcp: None,
            lcp_matrix_current: false,
            assembled: Vec::with_capacity(nc),
            solution: LcpSolution::new(),
            first: ContactSolution::default(),
            warm_start: true,
            pair_filter: true,
            active: Vec::with_capacity(nc),
            in_active: vec![false; nc],
            was_closed: vec![false; nc],
            active_q: Mat::zeros(2 * nc, 2 * nc),
            active_r: Vec::with_capacity(2 * nc),
            active_mu: Vec::with_capacity(nc),
            active_solution: ContactSolution::default(),
            prescribed_energy,
            displacement,
            velocity,
            lazy_velocity: 2.0 * params.beta() == params.gamma()
                && matrices.lumped_mass_diagonal().is_none(),
            pending_impulse: vec![0.0; m],
            pending: false,
            materialized: OnceCell::new(),
            spare_velocity: SpareVector(Cell::new(Vec::with_capacity(n))),
            end_contact_velocity: vec![0.0; m],
            stiffness_displacement: zeros.clone(),
            mass_velocity: zeros.clone(),
            rhs: zeros.clone(),
            load_star: zeros.clone(),
            increment: zeros.clone(),
            next_displacement: zeros.clone(),
            next_velocity: zeros.clone(),
            next_stiffness_displacement: zeros.clone(),
            next_mass_velocity: zeros.clone(),
            stiffness_velocity: zeros.clone(),
            next_stiffness_velocity: zeros.clone(),
            steps_since_exact_products: 0,
            impulse_velocity: zeros,
            contact_free: vec![0.0; m],
            contact_velocity: vec![0.0; m],
            contact_forces: vec![0.0; m],
            contact_impulses: vec![0.0; m],
            rn: vec![0.0; nc],
            rt: vec![0.0; nc],
            normal_velocity: vec![0.0; nc],
            tangential_velocity: vec![0.0; nc],
            in_contact: Vec::with_capacity(nc),
            impulse_classes: Vec::with_capacity(nc),
            impulse_system: ImpulseSystem::new(nc),
            impulse_rhs: Vec::with_capacity(2 * nc),
            matrices,
        };
        integrator.exact_products();
        integrator.reserve_contact_storage(nc)?;
        Ok(integrator)
    }

    /// Size every buffer the contact LCP can need (all `nc` pairs active), so
    /// that steps never allocate.
    fn reserve_contact_storage(&mut self, nc: usize) -> Result<(), IntegratorFailure> {
        if nc == 0 {
            return Ok(());
        }
        let q = &self.pair_operators.q;
        let zeros = vec![0.0; 2 * nc];
        let lcp = FrictionalContactLcp::new(
            q.as_ref().submatrix(0, 0, 2 * nc, 2 * nc),
            ColRef::from_slice(&zeros),
            &zeros[..nc],
        )
        .map_err(|e| FactorizationError::Failed {
            matrix: "contact operators",
            reason: e.to_string(),
        })?;
        self.lcp = Some(lcp);
        self.lcp_matrix_current = false;
        self.solution.reserve(3 * nc);
        for v in [
            &mut self.active_solution.normal_force,
            &mut self.active_solution.tangential_force,
            &mut self.active_solution.gap,
            &mut self.active_solution.slip,
            &mut self.first.normal_force,
            &mut self.first.tangential_force,
            &mut self.first.gap,
            &mut self.first.slip,
        ] {
            v.reserve(nc);
        }
        self.active_solution.status.reserve(nc);
        self.first.status.reserve(nc);
        Ok(())
    }

    /// Warm-start each LCP from the previous solution (default `true`).
    pub fn set_warm_start(&mut self, warm_start: bool) {
        self.warm_start = warm_start;
    }

    /// Solve the LCP only for the pairs that can close (default `true`).
    ///
    /// A pair enters the LCP if its gap at the end of the step without any
    /// contact force, `Rn_j`, is not positive, or if it was closed at the
    /// end of the previous step; while some pair can close, the pairs of the
    /// previous step's LCP stay in it, so that its matrix (and the solver's
    /// factorization) does not change as pairs at the edge of the contact
    /// open and close. After the solve, every other pair's
    /// end-of-step gap under the computed forces is checked; a pair that
    /// would penetrate is added and the LCP solved again. The result is
    /// therefore a solution of the LCP over all pairs (the excluded pairs
    /// get `Pn = Pt = 0` and their true `gap3`, `slip3`): the filter
    /// changes the cost, not the results.
    pub fn set_pair_filter(&mut self, pair_filter: bool) {
        self.pair_filter = pair_filter;
    }

    /// The parameters.
    pub fn params(&self) -> &KimKwak {
        &self.params
    }

    /// The time step.
    pub fn time_step(&self) -> f64 {
        self.dt
    }

    /// The assembled matrices.
    pub fn matrices(&self) -> &SystemMatrices {
        &self.matrices
    }

    /// Displacement of the free degrees of freedom.
    pub fn displacement(&self) -> &[f64] {
        &self.displacement
    }

    /// Velocity of the free degrees of freedom.
    ///
    /// With the trapezoidal rule (`2 beta = gamma`) and a consistent mass,
    /// the integrator keeps the velocity as `V = W - M^-1 E_c p`, where `p`
    /// (on the contact DOFs) collects the impulses since the last time `V`
    /// was formed: a step with impulses then costs no solve with `M`, since
    /// `M V`, the contact velocities and the kinetic energy follow from `W`,
    /// `p` and the block `(M^-1)_cc` (see `Integrator::step`). `V` itself is
    /// formed here, on the first call after such a step (one backward
    /// substitution with the factor of `M`, into storage kept for it), and
    /// kept until the next step.
    pub fn velocity(&self) -> &[f64] {
        if !self.pending {
            return &self.velocity;
        }
        self.materialized.get_or_init(|| {
            let mut v = self.spare_velocity.0.take();
            v.resize(self.velocity.len(), 0.0);
            self.mass_inverse.borrow_mut().apply_to_contact(
                &self.contact_dofs,
                &self.pending_impulse,
                &mut v,
            );
            for (vi, wi) in v.iter_mut().zip(&self.velocity) {
                *vi = wi - *vi;
            }
            v
        })
    }

    /// Keep the velocity as `W`, `p` or form it at every step (for tests
    /// comparing the two; only before the first step).
    #[cfg(test)]
    pub(crate) fn set_lazy_velocity(&mut self, lazy: bool) {
        assert!(!self.pending);
        self.lazy_velocity = lazy && self.lazy_velocity;
    }

    /// Forget the velocity formed by [`velocity`](Self::velocity) (the state
    /// changed), keeping its storage.
    fn invalidate_velocity(&mut self) {
        if let Some(v) = self.materialized.take() {
            self.spare_velocity.0.set(v);
        }
    }

    /// Replace the state (free degrees of freedom); recomputes the
    /// products `K U` and `M V` (and `K V`) the next step needs.
    ///
    /// # Panics
    /// If the lengths differ from the number of free degrees of freedom.
    pub fn set_state(&mut self, displacement: &[f64], velocity: &[f64]) {
        self.displacement.copy_from_slice(displacement);
        self.velocity.copy_from_slice(velocity);
        self.pending_impulse.iter_mut().for_each(|p| *p = 0.0);
        self.pending = false;
        self.invalidate_velocity();
        self.exact_products();
    }

    /// `K U`, `M V` and, if the scheme needs it, `K V` of the current state,
    /// as matrix-vector products (with no pending impulse: `V = W`).
    fn exact_products(&mut self) {
        self.matrices.stiffness_and_mass_times(
            &self.displacement,
            &mut self.stiffness_displacement,
            &self.velocity,
            &mut self.mass_velocity,
        );
        if self.needs_stiffness_velocity() {
            self.matrices
                .stiffness_times(&self.velocity, &mut self.stiffness_velocity);
        }
        self.steps_since_exact_products = 0;
    }

    /// Whether the right-hand side has a `K V1` term, `dt (2 beta - gamma)`.
    fn needs_stiffness_velocity(&self) -> bool {
        2.0 * self.params.beta() != self.params.gamma()
    }

    /// The last LCP solved (after a step with impulses, the second one),
    /// for example to record the sequence of a run or to replay one with
    /// another solver; `None` before the first LCP.
    pub fn last_lcp(&self) -> Option<&Lcp> {
        self.lcp.as_ref().map(|l| l.lcp())
    }

    /// `M V` of the current state (free degrees of freedom).
    pub fn mass_velocity(&self) -> &[f64] {
        &self.mass_velocity
    }

    /// Kinetic energy of the current state.
    pub fn kinetic_energy(&self) -> f64 {
        let mut energy = dot(&self.velocity, &self.mass_velocity);
        if self.pending {
            // - p . V_c, with V_c as the step that left `p` computed it.
            energy -= dot(&self.pending_impulse, &self.end_contact_velocity);
        }
        0.5 * energy
    }

    /// Elastic energy of the current state (all degrees of freedom).
    pub fn elastic_energy(&self) -> f64 {
        self.elastic_energy_of(&self.displacement, &self.stiffness_displacement)
    }

    fn elastic_energy_of(&self, u: &[f64], ku: &[f64]) -> f64 {
        // 0.5 U^T K U over all DOFs = 0.5 u K_ff u + u K_fp u_p + 0.5 u_p K_pp u_p,
        // and the prescribed load is -K_fp u_p.
        0.5 * dot(u, ku) - dot(u, self.matrices.prescribed_load()) + self.prescribed_energy
    }

    /// The factorization in use for `M*` and `M` (`Sparse` or `Envelope`;
    /// see [`KimKwak::factorization`]).
    pub fn factorization(&self) -> Factorization {
        if self.effective.is_envelope() {
            Factorization::Envelope
        } else {
            Factorization::Sparse
        }
    }

    /// Number of stored entries of the Cholesky factor of `M*`.
    pub fn effective_factor_nnz(&self) -> usize {
        self.effective.factor_nnz()
    }

    /// Advance one step. `contact` holds the geometry at the start of the
    /// step (`rows_changed` as returned by its `update`); `load_start` and
    /// `load_end` are the external loads `F(t_n)`, `F(t_n + dt)` on the
    /// free degrees of freedom. On error the state is unchanged.
    ///
    /// # Panics
    /// If a load vector's length is not the number of free degrees of
    /// freedom, or `contact` is not the set the integrator was built with.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        contact: &ContactSet,
        rows_changed: bool,
        load_start: &[f64],
        load_end: &[f64],
        solver: &mut dyn LcpSolver,
        outcome: &mut StepOutcome,
    ) -> Result<(), StepFailure> {
        let n = self.displacement.len();
        let nc = contact.len();
        let dt = self.dt;
        let (beta, gamma) = (self.params.beta(), self.params.gamma());
        outcome.resize(nc);
        outcome.operators_rebuilt = false;
        if let Some(v) = self.materialized.take() {
            // The velocity was formed on request: continue from it, with no
            // pending impulse (the same state; it also keeps W and p from
            // growing apart over many impacts).
            let base = std::mem::replace(&mut self.velocity, v);
            self.spare_velocity.0.set(base);
            self.pending_impulse.iter_mut().for_each(|p| *p = 0.0);
            self.pending = false;
        }
        if rows_changed {
            self.pair_operators
                .recompute(contact, &self.blocks, &self.params, dt);
            self.lcp_matrix_current = false;
            self.impulse_system.invalidate();
            outcome.operators_rebuilt = true;
        }

        // Step 1: the free solution x = M*^-1 r (its forward half now, the
        // backward half once the contact forces are known), with
        // r = F* - K U1 + (2/dt) M V1 + dt (2 beta - gamma) K V1,
        // which is r = -K U1 + F* + dt (M* - gamma K) V1 written with the
        // products already at hand.
        let velocity_stiffness = dt * (2.0 * beta - gamma);
        let prescribed = self.matrices.prescribed_load();
        assert!(
            load_start.len() == n && load_end.len() == n,
            "Integrator::step: load vectors must have one entry per free degree of freedom"
        );
        // Loops over slices taken first (here and below): indexing `self.x[i]`
        // makes the compiler reload every vector's address at each entry.
        let (rhs, load_star) = (&mut self.rhs[..n], &mut self.load_star[..n]);
        let (ku, mv, kv) = (
            &self.stiffness_displacement[..n],
            &self.mass_velocity[..n],
            &self.stiffness_velocity[..n],
        );
        let prescribed = &prescribed[..n];
        for i in 0..n {
            let load = (1.0 - gamma) * load_start[i] + gamma * load_end[i];
            load_star[i] = load;
            let mut r = load + prescribed[i] - ku[i] + (2.0 / dt) * mv[i];
            if velocity_stiffness != 0.0 {
                r += velocity_stiffness * kv[i];
            }
            rhs[i] = r;
        }
        self.effective.forward(&self.rhs);

        outcome.lcp_solves = 0;
        outcome.lcp_dimension = 0;
        outcome.lcp_pivots = 0;
        outcome.lcp_iterations = 0;
        outcome.lcp_residual = 0.0;
        outcome.impulse_energy_change = 0.0;
        outcome.normal_impulse.iter_mut().for_each(|x| *x = 0.0);
        outcome.tangential_impulse.iter_mut().for_each(|x| *x = 0.0);

        if nc > 0 {
            // x_c = (M*^-1 r)_c from the trailing block of the factor.
            self.effective.contact_solution(&mut self.contact_free);
            contact_velocity_of(
                &self.velocity,
                &self.contact_dofs,
                &self.blocks.mass,
                if self.pending {
                    &self.pending_impulse
                } else {
                    &[]
                },
                &mut self.contact_velocity,
            );
            for (j, &gap0) in contact.gap0().iter().enumerate() {
                self.rn[j] = contact.normal_row(j).dot(&self.contact_free) + gap0;
                self.rt[j] = contact.tangent_row(j).dot(&self.contact_free);
                self.normal_velocity[j] = contact.normal_row(j).dot(&self.contact_velocity);
                self.tangential_velocity[j] = contact.tangent_row(j).dot(&self.contact_velocity);
            }
            let mut first = std::mem::take(&mut self.first);
            let solved = self.solve_lcp(contact, solver, outcome, false, &mut first);
            self.first = first;
            solved?;

            // Steps 2-3: impulses and the second LCP.
            let impulses = self.params.correction() == ImpactCorrection::Paper
                && self.impulses(contact, outcome)?;
            if impulses {
                let h = &self.pair_operators.h;
                for j in 0..nc {
                    let (mut dn, mut dt_) = (0.0, 0.0);
                    for k in 0..nc {
                        let (phi, psi) = (outcome.normal_impulse[k], outcome.tangential_impulse[k]);
                        dn += h[(j, k)] * phi + h[(j, nc + k)] * psi;
                        dt_ += h[(nc + j, k)] * phi + h[(nc + j, nc + k)] * psi;
                    }
                    self.rn[j] += dn;
                    self.rt[j] += dt_;
                }
                let mut contact_out = std::mem::take(&mut outcome.contact);
                let solved = self.solve_lcp(contact, solver, outcome, true, &mut contact_out);
                outcome.contact = contact_out;
                solved?;
            } else {
                copy_contact_solution(&self.first, &mut outcome.contact);
            }
        } else {
            copy_contact_solution(&ContactSolution::default(), &mut outcome.contact);
        }

        // Step 4: U3 and V3.
        let impulse_effective = self.params.impulse_effective_coefficient(dt);
        let impulse_mass = self.params.impulse_mass_coefficient(dt);
        self.contact_forces.iter_mut().for_each(|x| *x = 0.0);
        self.contact_impulses.iter_mut().for_each(|x| *x = 0.0);
        let mut any_impulse = false;
        for j in 0..nc {
            let (phi, psi) = (outcome.normal_impulse[j], outcome.tangential_impulse[j]);
            any_impulse |= phi != 0.0 || psi != 0.0;
            let pn = outcome.contact.normal_force[j];
            let pt = outcome.contact.tangential_force[j];
            contact
                .normal_row(j)
                .add_transpose_to(pn + impulse_effective * phi, &mut self.contact_forces);
            contact
                .tangent_row(j)
                .add_transpose_to(pt + impulse_effective * psi, &mut self.contact_forces);
            contact
                .normal_row(j)
                .add_transpose_to(phi, &mut self.contact_impulses);
            contact
                .tangent_row(j)
                .add_transpose_to(psi, &mut self.contact_impulses);
        }
        // U3 = U1 + M*^-1 (r + D^T (P + (gamma/(beta dt)) I)) + dt (1 - gamma/(2 beta)) M^-1 D^T I:
        // the correction enters between the two halves of the solve.
        if nc > 0 {
            self.effective.add_contact_rhs(&self.contact_forces);
        }
        // The backward half gives U3 - U1 (without the impulses' M^-1 term).
        self.effective.backward(&mut self.increment);
        let lazy = self.lazy_velocity;
        if any_impulse && !lazy {
            // V1+ - V1 = M^-1 D^T I: it moves U3 and enters V3 with a minus sign.
            self.mass_inverse.get_mut().apply_to_contact(
                &self.contact_dofs,
                &self.contact_impulses,
                &mut self.impulse_velocity,
            );
            let (increment, jump) = (&mut self.increment[..n], &self.impulse_velocity[..n]);
            let (u3, v3) = (
                &mut self.next_displacement[..n],
                &mut self.next_velocity[..n],
            );
            let (u1, v1) = (&self.displacement[..n], &self.velocity[..n]);
            for i in 0..n {
                increment[i] += impulse_mass * jump[i];
                v3[i] = (2.0 / dt) * increment[i] - v1[i] - jump[i];
                u3[i] = u1[i] + increment[i];
            }
        } else {
            // No impulse, or the lazy velocity: V3 = (2/dt) x - V1 - M^-1 E_c g
            // is kept as W3 = (2/dt) x - W1 and p3 = g - p1 (g =
            // contact_impulses), since V1 = W1 - M^-1 E_c p1; U3 has no
            // M^-1 term (its coefficient dt (1 - gamma/(2 beta)) is zero).
            let increment = &self.increment[..n];
            let (u3, v3) = (
                &mut self.next_displacement[..n],
                &mut self.next_velocity[..n],
            );
            let (u1, v1) = (&self.displacement[..n], &self.velocity[..n]);
            for i in 0..n {
                v3[i] = (2.0 / dt) * increment[i] - v1[i];
                u3[i] = u1[i] + increment[i];
            }
        }
        let mut pending = false;
        if lazy {
            for (p, &g) in self.pending_impulse.iter_mut().zip(&self.contact_impulses) {
                *p = g - *p;
                pending |= *p != 0.0;
            }
        }

        // The products the next step and the energies need: K U3, M V3 and,
        // if 2 beta != gamma, K V3. With a consistent mass, one product
        // q = K x of the increment x = U3 - U1 gives all three (unless
        // impulses move U3 through M^-1): M* x = r + E_c f
        // (f = contact_forces) and M* = (2/dt^2) M + 2 beta K give
        // M x = (dt^2/2) (r + E_c f - 2 beta q), so with
        // V3 = (2/dt) x - V1 - M^-1 E_c g (eq. 43)
        //   K U3 = K U1 + q,   M V3 = dt (r + E_c f - 2 beta q) - M V1 - E_c g,
        //   K V3 = (2/dt) q - K V1.
        // Every EXACT_PRODUCTS_INTERVAL steps the products are recomputed
        // (M V3 = M W3 - E_c p3 for the lazy velocity), which bounds the
        // drift of the updates.
        let lumped = self.matrices.lumped_mass_diagonal().is_some();
        let needs_stiffness_velocity = self.needs_stiffness_velocity();
        if (any_impulse && !lazy)
            || lumped
            || self.steps_since_exact_products + 1 >= EXACT_PRODUCTS_INTERVAL
        {
            self.matrices.stiffness_and_mass_times(
                &self.next_displacement,
                &mut self.next_stiffness_displacement,
                &self.next_velocity,
                &mut self.next_mass_velocity,
            );
            if pending {
                for (&d, &p) in self.contact_dofs.iter().zip(&self.pending_impulse) {
                    self.next_mass_velocity[d] -= p;
                }
            }
            if needs_stiffness_velocity {
                self.matrices
                    .stiffness_times(&self.next_velocity, &mut self.next_stiffness_velocity);
            }
            self.steps_since_exact_products = 0;
        } else {
            // q goes into next_stiffness_displacement, then becomes K U3.
            self.matrices
                .stiffness_times(&self.increment, &mut self.next_stiffness_displacement);
            let (ku3, mv3, kv3) = (
                &mut self.next_stiffness_displacement[..n],
                &mut self.next_mass_velocity[..n],
                &mut self.next_stiffness_velocity[..n],
            );
            let (ku1, mv1, kv1) = (
                &self.stiffness_displacement[..n],
                &self.mass_velocity[..n],
                &self.stiffness_velocity[..n],
            );
            let rhs = &self.rhs[..n];
            for i in 0..n {
                let q = ku3[i];
                mv3[i] = dt * (rhs[i] - 2.0 * beta * q) - mv1[i];
                ku3[i] = ku1[i] + q;
                if needs_stiffness_velocity {
                    kv3[i] = (2.0 / dt) * q - kv1[i];
                }
            }
            for ((&d, &f), &g) in self
                .contact_dofs
                .iter()
                .zip(&self.contact_forces)
                .zip(&self.contact_impulses)
            {
                mv3[d] += dt * f - g;
            }
            self.steps_since_exact_products += 1;
        }

        // Energies and works. With a pending p3, V3 . M V3 = W3 . M V3 - p3 . V3_c
        // (M symmetric), V3_c = W3_c - (M^-1)_cc p3.
        outcome.kinetic_energy = if pending {
            contact_velocity_of(
                &self.next_velocity,
                &self.contact_dofs,
                &self.blocks.mass,
                &self.pending_impulse,
                &mut self.end_contact_velocity,
            );
            0.5 * (dot(&self.next_velocity, &self.next_mass_velocity)
                - dot(&self.pending_impulse, &self.end_contact_velocity))
        } else {
            0.5 * dot(&self.next_velocity, &self.next_mass_velocity)
        };
        outcome.elastic_energy =
            self.elastic_energy_of(&self.next_displacement, &self.next_stiffness_displacement);
        outcome.external_work = dot(&self.load_star, &self.increment);
        let mut contact_work = 0.0;
        if nc > 0 {
            for (l, &d) in self.contact_dofs.iter().enumerate() {
                self.contact_free[l] = self.increment[d];
            }
            for j in 0..nc {
                contact_work += outcome.contact.normal_force[j]
                    * contact.normal_row(j).dot(&self.contact_free)
                    + outcome.contact.tangential_force[j]
                        * contact.tangent_row(j).dot(&self.contact_free);
            }
        }
        outcome.contact_work = contact_work;

        std::mem::swap(&mut self.displacement, &mut self.next_displacement);
        std::mem::swap(&mut self.velocity, &mut self.next_velocity);
        std::mem::swap(
            &mut self.stiffness_displacement,
            &mut self.next_stiffness_displacement,
        );
        std::mem::swap(&mut self.mass_velocity, &mut self.next_mass_velocity);
        if needs_stiffness_velocity {
            std::mem::swap(
                &mut self.stiffness_velocity,
                &mut self.next_stiffness_velocity,
            );
        }
        self.pending = pending;
        self.invalidate_velocity();
        for (closed, status) in self.was_closed.iter_mut().zip(&outcome.contact.status) {
            *closed = *status != PairStatus::Open;
        }
        Ok(())
    }

    /// Solve the contact LCP for the current `rn`, `rt` and write the
    /// result for all pairs into `out`. With the pair filter, the LCP is
    /// solved for the pairs that can close and extended (and checked) as
    /// described at [`Integrator::set_pair_filter`]; the second LCP of a
    /// step starts from the first one's pairs.
    fn solve_lcp(
        &mut self,
        contact: &ContactSet,
        solver: &mut dyn LcpSolver,
        outcome: &mut StepOutcome,
        second: bool,
        out: &mut ContactSolution,
    ) -> Result<(), StepFailure> {
        let nc = contact.len();
        if !second {
            // The pairs that can close; within a contact episode the set only
            // grows (it keeps the previous step's pairs), so that the LCP's
            // matrix, and what the solver derived from it, stays the same
            // while pairs open and close at its edge.
            let can_close = |j: usize| self.rn[j] <= 0.0 || self.was_closed[j];
            let any = (0..nc).any(can_close);
            for j in 0..nc {
                let keep = self.pair_filter && any && self.in_active[j];
                self.in_active[j] = !self.pair_filter || can_close(j) || keep;
            }
            self.active.clear();
            self.active.extend((0..nc).filter(|&j| self.in_active[j]));
        }
        out.normal_force.resize(nc, 0.0);
        out.tangential_force.resize(nc, 0.0);
        out.gap.resize(nc, 0.0);
        out.slip.resize(nc, 0.0);
        out.status.resize(nc, PairStatus::Open);
        loop {
            self.in_active.iter_mut().for_each(|a| *a = false);
            for &j in &self.active {
                self.in_active[j] = true;
            }
            if self.active.is_empty() {
                // No pair can close: nothing to solve.
                for j in 0..nc {
                    out.normal_force[j] = 0.0;
                    out.tangential_force[j] = 0.0;
                    out.gap[j] = self.rn[j];
                    out.slip[j] = self.rt[j];
                    out.status[j] = PairStatus::Open;
                }
                return Ok(());
            }
            self.solve_active_lcp(contact, solver, outcome, second)?;
            let lcp = self.lcp.as_ref().expect("solved above");
            lcp.contact_solution(&self.solution, &mut self.active_solution);
            let reduced = &self.active_solution;
            for (k, &j) in self.active.iter().enumerate() {
                out.normal_force[j] = reduced.normal_force[k];
                out.tangential_force[j] = reduced.tangential_force[k];
                out.gap[j] = reduced.gap[k];
                out.slip[j] = reduced.slip[k];
                out.status[j] = reduced.status[k];
            }
            if self.active.len() == nc {
                return Ok(());
            }
            // The excluded pairs under the forces of the active ones.
            let q = &self.pair_operators.q;
            let tolerance = 1e-12 * lcp.length_scale();
            let mut violated = false;
            for j in 0..nc {
                if self.in_active[j] {
                    continue;
                }
                let (mut gap, mut slip) = (self.rn[j], self.rt[j]);
                for &i in &self.active {
                    let (pn, pt) = (out.normal_force[i], out.tangential_force[i]);
                    gap += q[(j, i)] * pn + q[(j, nc + i)] * pt;
                    slip += q[(nc + j, i)] * pn + q[(nc + j, nc + i)] * pt;
                }
                out.normal_force[j] = 0.0;
                out.tangential_force[j] = 0.0;
                out.gap[j] = gap;
                out.slip[j] = slip;
                out.status[j] = PairStatus::Open;
                if gap < -tolerance {
                    violated = true;
                    self.in_active[j] = true;
                }
            }
            if !violated {
                return Ok(());
            }
            // Solve again with the pairs that would penetrate.
            self.active.clear();
            self.active.extend((0..nc).filter(|&j| self.in_active[j]));
        }
    }

    /// Assemble (or update the right-hand side of) the LCP of the active
    /// pairs and solve it.
    fn solve_active_lcp(
        &mut self,
        contact: &ContactSet,
        solver: &mut dyn LcpSolver,
        outcome: &mut StepOutcome,
        second: bool,
    ) -> Result<(), StepFailure> {
        let nc = contact.len();
        let na = self.active.len();
        self.active_r.clear();
        self.active_r
            .extend(self.active.iter().map(|&j| self.rn[j]));
        self.active_r
            .extend(self.active.iter().map(|&j| self.rt[j]));
        let r = ColRef::from_slice(&self.active_r);
        let invalid = |source: LcpError| StepFailure::InvalidLcp { source };
        if self.lcp_matrix_current && self.assembled == self.active {
            self.lcp
                .as_mut()
                .expect("assembled before")
                .set_rhs(r)
                .map_err(invalid)?;
        } else {
            let q = &self.pair_operators.q;
            let a = &mut self.active_q;
            self.active_mu.clear();
            for (k, &j) in self.active.iter().enumerate() {
                self.active_mu.push(contact.friction()[j]);
                for (l, &i) in self.active.iter().enumerate() {
                    a[(k, l)] = q[(j, i)];
                    a[(k, na + l)] = q[(j, nc + i)];
                    a[(na + k, na + l)] = q[(nc + j, nc + i)];
                }
            }
            // (The lower-left block Qtn = Qnt^T is not read.)
            let active_q = a.as_ref().submatrix(0, 0, 2 * na, 2 * na);
            match self.lcp.as_mut() {
                Some(lcp) => lcp
                    .assemble(active_q, r, &self.active_mu)
                    .map_err(invalid)?,
                None => {
                    self.lcp = Some(
                        FrictionalContactLcp::new(active_q, r, &self.active_mu).map_err(invalid)?,
                    )
                }
            }
            self.assembled.clone_from(&self.active);
            self.lcp_matrix_current = true;
        }
        let lcp = self.lcp.as_ref().expect("assembled above");
        let warm = second || self.warm_start;
        solver
            .solve_into(lcp.lcp(), &mut self.solution, warm)
            .map_err(|source| StepFailure::Lcp {
                source,
                lcp: Box::new(lcp.lcp().clone()),
            })?;
        outcome.lcp_solves += 1;
        outcome.lcp_dimension = lcp.lcp().dim();
        outcome.lcp_pivots += self.solution.pivots();
        outcome.lcp_iterations += self.solution.iterations();
        outcome.lcp_residual = outcome.lcp_residual.max(lcp.residual(&self.solution));
        Ok(())
    }

    /// Solve eqs. 65-67 for the impulses of the pairs in contact after the
    /// first LCP. Returns whether any impulse is non-zero.
    fn impulses(
        &mut self,
        contact: &ContactSet,
        outcome: &mut StepOutcome,
    ) -> Result<bool, StepFailure> {
        let nc = contact.len();
        let first = &self.first;
        self.in_contact.clear();
        self.in_contact
            .extend((0..nc).filter(|&j| first.status[j] != PairStatus::Open));
        let p = self.in_contact.len();
        if p == 0 {
            return Ok(false);
        }
        // The system for all pairs (see `impulse.rs`): rows of open and
        // slipping pairs have a zero right-hand side.
        let w = &self.pair_operators.w;
        let gap0 = contact.gap0();
        self.impulse_rhs.clear();
        self.impulse_rhs.resize(2 * nc, 0.0);
        for &j in &self.in_contact {
            self.impulse_rhs[j] = -self.normal_velocity[j] - (2.0 / self.dt) * gap0[j];
            if first.status[j] == PairStatus::Stick {
                self.impulse_rhs[nc + j] = -self.tangential_velocity[j];
            }
        }
        // Step 2 of the paper: "if Phi = Psi = 0, go to step 4". The
        // right-hand side is a velocity; in persistent contact it is zero up
        // to the round-off of the state (the previous step made the normal
        // velocity of the pairs in contact vanish), and then so are the
        // impulses.
        let mut state_scale: f64 = 0.0;
        for (l, &d) in self.contact_dofs.iter().enumerate() {
            state_scale = state_scale
                .max(self.contact_velocity[l].abs())
                .max(self.displacement[d].abs() / self.dt);
        }
        let negligible = 1e3 * f64::EPSILON * state_scale;
        if self.impulse_rhs.iter().all(|r| r.abs() <= negligible) {
            return Ok(false);
        }
        // The matrix depends only on W and on which pairs are in contact,
        // stick or slip (and in which direction): its factor is kept, and
        // updated when a few pairs change class.
        self.impulse_classes.clear();
        self.impulse_classes
            .extend((0..nc).map(|j| match first.status[j] {
                PairStatus::Open => PairClass::Open,
                PairStatus::Stick => PairClass::Stick,
                _ => PairClass::Slip(sign_of(first.tangential_force[j])),
            }));
        self.impulse_system
            .solve(
                w,
                contact.friction(),
                &self.impulse_classes,
                &mut self.impulse_rhs,
            )
            .map_err(|_| StepFailure::SingularImpulseSystem { pairs: p })?;
        // (The impulses of the open pairs stay zero, as `step` set them.)
        let mut any = false;
        for &j in &self.in_contact {
            let (phi, psi) = (self.impulse_rhs[j], self.impulse_rhs[nc + j]);
            outcome.normal_impulse[j] = phi;
            outcome.tangential_impulse[j] = psi;
            any |= phi != 0.0 || psi != 0.0;
        }
        // Kinetic energy change of the jump: V1^T D^T I + I^T W I / 2.
        let mut change = 0.0;
        for &j in &self.in_contact {
            let (phi, psi) = (outcome.normal_impulse[j], outcome.tangential_impulse[j]);
            change += self.normal_velocity[j] * phi + self.tangential_velocity[j] * psi;
            let mut w_times = (0.0, 0.0);
            for &k in &self.in_contact {
                let (phik, psik) = (outcome.normal_impulse[k], outcome.tangential_impulse[k]);
                w_times.0 += w[(j, k)] * phik + w[(j, nc + k)] * psik;
                w_times.1 += w[(nc + j, k)] * phik + w[(nc + j, nc + k)] * psik;
            }
            change += 0.5 * (phi * w_times.0 + psi * w_times.1);
        }
        outcome.impulse_energy_change = change;
        Ok(any)
    }
}

/// A failure while setting up the integrator.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum IntegratorFailure {
    /// Invalid parameters.
    #[error(transparent)]
    Parameters(#[from] IntegratorError),
    /// A matrix could not be factored.
    #[error(transparent)]
    Factorization(#[from] FactorizationError),
}

fn copy_contact_solution(from: &ContactSolution, to: &mut ContactSolution) {
    to.normal_force.clone_from(&from.normal_force);
    to.tangential_force.clone_from(&from.tangential_force);
    to.gap.clone_from(&from.gap);
    to.slip.clone_from(&from.slip);
    to.status.clone_from(&from.status);
}

/// -1, 0 or +1 (the sign in eq. 67; zero for a zero force).
fn sign_of(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// Storage kept for a vector between uses (`Cell` has no `Debug` for
/// non-`Copy` contents).
struct SpareVector(Cell<Vec<f64>>);

impl std::fmt::Debug for SpareVector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SpareVector")
    }
}

/// `out = W_c - (M^-1)_cc p`: the velocity on the contact DOFs of the lazy
/// representation `V = W - M^-1 E_c p` (`p` empty: `out = W_c`).
fn contact_velocity_of(
    w: &[f64],
    contact_dofs: &[usize],
    mass_block: &Mat<f64>,
    p: &[f64],
    out: &mut [f64],
) {
    for (o, &d) in out.iter_mut().zip(contact_dofs) {
        *o = w[d];
    }
    for (k, &pk) in p.iter().enumerate() {
        if pk != 0.0 {
            crate::kernels::axpy(out, mass_block.col_as_slice(k), -pk);
        }
    }
}

/// `a . b` with the vectorized kernel (eight partial sums).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    crate::kernels::dot(a, b)
}
