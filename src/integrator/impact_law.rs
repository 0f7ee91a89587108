//! The complementarity impact law ([`ImpactCorrection::Complementarity`]):
//! the impulses of the correction step as a frictional LCP of the form of
//! eq. 61 on the impulse operator `W = D M^-1 D^T`.
//!
//! For the pairs `J_I` in contact after the first LCP, with `v = D V1`
//! and the post-impact quantities `v+ = v + W I`:
//!
//! ```text
//! c_n = v+_n + (2/dt) max(gap0, 0) >= 0,   Phi >= 0,   Phi c_n = 0
//! |Psi| <= mu Phi,  v+_t = 0 if |Psi| < mu Phi,  else Psi = -mu Phi sgn(v+_t)
//! ```
//!
//! which is eq. 61 with `Q = W`, `Rn = v_n + (2/dt) max(gap0, 0)`,
//! `Rt = v_t`: the "gap" of the LCP is `c_n`, its "slip" `v+_t`. The target
//! `c_n = 0` is the paper's eq. 65 (with `gap3 = gap0 + (dt/2)(v+_n + v3_n)`,
//! `c_n = 0` and `v3_n = 0` give `gap3 = 0`): where the paper's impulse is
//! compressive the two laws agree; where it would pull, this law gives no
//! impulse. A pair that already penetrates (`gap0 < 0`) only has its
//! approach stopped (`v+_n >= 0`): pushing it out by the impulse would give
//! it the velocity `-2 gap0 / dt` it never had. See `docs/theory.md` for
//! the proof that the jump never adds kinetic energy.

use faer::{ColRef, Mat};

use crate::contact::{ContactSet, ContactSolution, FrictionalContactLcp, PairStatus};
use crate::lcp::{LcpError, LcpSolution, LcpSolver, Lemke};

use super::active_set::{check_solution, gather_pairs};
use super::error::Failure;
use super::impulse::ImpulseInputs;
use super::{IntegratorError, StepOutcome};

/// The LCP of the complementarity impact law, kept across steps.
#[derive(Clone, Debug)]
pub(crate) struct ComplementarityImpulses {
    /// The pairs in contact after the first LCP, ascending.
    in_contact: Vec<usize>,
    /// `W` restricted to them.
    active_w: Mat<f64>,
    active_r: Vec<f64>,
    active_mu: Vec<f64>,
    lcp: Option<FrictionalContactLcp>,
    /// The pairs `lcp`'s matrix was assembled for, and whether that matrix
    /// is the current `W`'s.
    assembled: Vec<usize>,
    matrix_current: bool,
    solution: LcpSolution,
    impulses: ContactSolution,
    /// The impulse LCP's own solver: sharing the step's solver would make
    /// it switch between two matrices twice a step, which discards what it
    /// keeps of the contact LCP's (its scaling and polished factor) and
    /// allocates.
    solver: ImpulseSolver,
}

/// The impulse LCP's own [`Lemke`], copied with what it keeps between
/// solves ([`LcpSolver::save_state`]), so that a checkpoint's copy
/// repeats its solves bit for bit.
#[derive(Debug, Default)]
struct ImpulseSolver(Lemke);

impl Clone for ImpulseSolver {
    fn clone(&self) -> Self {
        let mut copy = ImpulseSolver::default();
        copy.clone_from(self);
        copy
    }

    fn clone_from(&mut self, source: &Self) {
        if let Some(state) = source.0.save_state() {
            self.0.restore_state(&state);
        }
    }
}

impl ComplementarityImpulses {
    /// Storage for `nc` pairs (allocated once); `w` is `W`.
    pub(crate) fn new(nc: usize, w: &Mat<f64>) -> Result<ComplementarityImpulses, IntegratorError> {
        let mut this = ComplementarityImpulses {
            in_contact: Vec::with_capacity(nc),
            active_w: Mat::zeros(2 * nc, 2 * nc),
            active_r: Vec::with_capacity(2 * nc),
            active_mu: Vec::with_capacity(nc),
            lcp: None,
            assembled: Vec::with_capacity(nc),
            matrix_current: false,
            solution: LcpSolution::new(),
            impulses: ContactSolution::default(),
            solver: ImpulseSolver::default(),
        };
        if nc > 0 {
            let zeros = vec![0.0; 2 * nc];
            // The LCP at its largest, so that later assemblies reuse its
            // storage.
            let lcp =
                FrictionalContactLcp::new(w.as_ref(), ColRef::from_slice(&zeros), &zeros[..nc])
                    .map_err(|source| IntegratorError::ContactLcp {
                        lcp: "impulse LCP",
                        operator: "W",
                        source,
                    })?;
            this.lcp = Some(lcp);
            this.solution.reserve(3 * nc);
            this.solver.0.reserve(3 * nc);
            let s = &mut this.impulses;
            for v in [
                &mut s.normal_force,
                &mut s.tangential_force,
                &mut s.gap,
                &mut s.slip,
            ] {
                v.reserve(nc);
            }
            s.status.reserve(nc);
        }
        Ok(this)
    }

    /// `W` changed: the LCP's matrix is assembled afresh at the next solve.
    pub(crate) fn matrix_changed(&mut self) {
        self.matrix_current = false;
    }

    /// Step 2 with the complementarity law: the impulses of the pairs in
    /// contact after the first LCP, into `outcome` (zero on entry), with
    /// the kinetic energy they change. Returns whether any is nonzero.
    pub(crate) fn solve(
        &mut self,
        contact: &ContactSet,
        inputs: &ImpulseInputs<'_>,
        warm_start: bool,
        outcome: &mut StepOutcome,
    ) -> Result<bool, Failure> {
        let nc = contact.len();
        let first = inputs.first;
        self.in_contact.clear();
        self.in_contact
            .extend((0..nc).filter(|&j| first.status[j] != PairStatus::Open));
        let p = self.in_contact.len();
        if p == 0 {
            return Ok(false);
        }
        let (gap0, dt) = (contact.gap0(), inputs.dt);
        self.active_r.clear();
        self.active_r.extend(
            self.in_contact
                .iter()
                .map(|&j| inputs.normal_velocity[j] + (2.0 / dt) * gap0[j].max(0.0)),
        );
        self.active_r.extend(
            self.in_contact
                .iter()
                .map(|&j| inputs.tangential_velocity[j]),
        );
        // As for the paper's law: in persistent contact the normal
        // velocities are round-off of the state (the previous step made
        // them vanish), and so are the tangential ones of sticking pairs.
        // Such an entry has no sign: it is set to zero. Lemke's method in
        // double precision resolves the rows of an LCP only down to about
        // 1e-12 of its largest `|r|`, so a row of round-off (1e-16 m/s)
        // beside sliding velocities (0.1 m/s) would ask it for a sign it
        // cannot resolve, and a wrong sign fails the verification (the
        // exact impulses are themselves of round-off).
        let mut state_scale: f64 = 0.0;
        for (l, &d) in inputs.contact_dofs.iter().enumerate() {
            state_scale = state_scale
                .max(inputs.contact_velocity[l].abs())
                .max(inputs.displacement[d].abs() / dt);
        }
        let negligible = 1e3 * f64::EPSILON * state_scale;
        for r in &mut self.active_r {
            if r.abs() <= negligible {
                *r = 0.0;
            }
        }
        // Nothing approaches: `I = 0` solves the LCP (with `Phi = 0` the
        // Coulomb bound forces `Psi = 0`, and `c_n = Rn >= 0`), whatever
        // the pairs slide at.
        if self.active_r[..p].iter().all(|&r| r >= 0.0) {
            return Ok(false);
        }
        let active_r = ColRef::from_slice(&self.active_r);
        let invalid = |source: LcpError| Failure::InvalidLcp { source };
        let lcp = self.lcp.as_mut().expect("pairs exist");
        if self.matrix_current && self.assembled == self.in_contact {
            lcp.set_rhs(active_r).map_err(invalid)?;
        } else {
            gather_pairs(
                inputs.w,
                contact.friction(),
                &self.in_contact,
                &mut self.active_w,
                &mut self.active_mu,
            );
            let active_w = self.active_w.as_ref().submatrix(0, 0, 2 * p, 2 * p);
            lcp.assemble(active_w, active_r, &self.active_mu)
                .map_err(invalid)?;
            self.assembled.clone_from(&self.in_contact);
            self.matrix_current = true;
        }
        let solver = &mut self.solver.0;
        solver
            .solve_into(lcp.lcp(), &mut self.solution, warm_start)
            .map_err(|source| Failure::Lcp {
                source,
                lcp: Box::new(lcp.lcp().clone()),
            })?;
        check_solution(solver.name(), lcp.lcp().dim(), &self.solution)?;
        outcome.lcp_solves += 1;
        outcome.lcp_pivots += self.solution.pivots();
        outcome.factorizations += self.solution.factorizations();
        outcome.lcp_iterations += self.solution.iterations();
        outcome.lcp_residual = outcome.lcp_residual.max(lcp.residual(&self.solution));
        lcp.contact_solution(&self.solution, &mut self.impulses);
        let mut any = false;
        for (k, &j) in self.in_contact.iter().enumerate() {
            let (phi, psi) = (
                self.impulses.normal_force[k],
                self.impulses.tangential_force[k],
            );
            outcome.normal_impulse[j] = phi;
            outcome.tangential_impulse[j] = psi;
            any |= phi != 0.0 || psi != 0.0;
        }
        outcome.impulse_energy_change = jump_energy(inputs, &self.in_contact, nc, outcome);
        Ok(any)
    }
}

/// Kinetic energy change of the jump `I` of `outcome` on the pairs
/// `in_contact`: `V1^T D^T I + I^T W I / 2`.
fn jump_energy(
    inputs: &ImpulseInputs<'_>,
    in_contact: &[usize],
    nc: usize,
    outcome: &StepOutcome,
) -> f64 {
    let w = inputs.w;
    let mut change = 0.0;
    for &j in in_contact {
        let (phi, psi) = (outcome.normal_impulse[j], outcome.tangential_impulse[j]);
        change += inputs.normal_velocity[j] * phi + inputs.tangential_velocity[j] * psi;
        let mut w_times = (0.0, 0.0);
        for &k in in_contact {
            let (phik, psik) = (outcome.normal_impulse[k], outcome.tangential_impulse[k]);
            w_times.0 += w[(j, k)] * phik + w[(j, nc + k)] * psik;
            w_times.1 += w[(nc + j, k)] * phik + w[(nc + j, nc + k)] * psik;
        }
        change += 0.5 * (phi * w_times.0 + psi * w_times.1);
    }
    change
}
