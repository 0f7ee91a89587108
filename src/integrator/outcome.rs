//! What one step produced ([`StepOutcome`]): the contact solution, the
//! impulses, the total contact forces and pressures, the works and
//! energies and the LCP's statistics, in storage reused from step to step.

use crate::contact::{ContactSet, ContactSolution};

/// What one step produced, in storage reused from step to step.
#[derive(Clone, Debug, Default)]
pub struct StepOutcome {
    /// Per pair: the final `Pn`, `Pt`, `gap3`, `slip3` and status.
    ///
    /// `contact.normal_force` and `contact.tangential_force` are the LCP's
    /// forces alone: they leave out the step's impact impulses, so at
    /// steps with impulses they do not balance the loads (a sliding
    /// block's `Pn` summed over a run averages 1.6 % above its weight
    /// under the paper's impulses); the forces that do are
    /// [`total_normal_force`](Self::total_normal_force) and
    /// [`total_tangential_force`](Self::total_tangential_force).
    pub contact: ContactSolution,
    /// Normal impulses `Phi` applied at the start of the step.
    pub normal_impulse: Vec<f64>,
    /// Tangential impulses `Psi`.
    pub tangential_impulse: Vec<f64>,
    /// Per pair, the step's total normal contact force, N: the LCP's force
    /// plus the step's normal impulse over the time step,
    /// `Pn + Phi / dt`, the mean force that acted over the step (the
    /// impulses' momentum spread over it), which balances the loads and
    /// the inertia over the step. Equal to `contact.normal_force` at steps
    /// without impulses.
    pub total_normal_force: Vec<f64>,
    /// Per pair, the step's total tangential contact force, N:
    /// `Pt + Psi / dt`, along the pair's tangent `t = (n_y, -n_x)`.
    pub total_tangential_force: Vec<f64>,
    /// Per pair, the contact pressure at its slave node, Pa (force per
    /// unit area, positive in compression): the total normal force over
    /// the pair's [`ContactSet::contact_area`] (the slave node's
    /// tributary length along its chain times the slave body's thickness
    /// for node-to-segment and node pairs; the mortar weight times the
    /// thickness for mortar pairs; `docs/theory.md`, "Contact pressure and
    /// shear"). Zero for an open pair and for a pair with no tributary
    /// length.
    pub contact_pressure: Vec<f64>,
    /// Per pair, the shear traction at its slave node, Pa: the total
    /// tangential force over the same area (along the pair's tangent).
    pub contact_shear: Vec<f64>,
    /// Kinetic energy just after the impulses minus just before (negative
    /// when the impulses remove energy).
    pub impulse_energy_change: f64,
    /// Work of the contact forces over the step, `P . D (U3 - U1)`.
    pub contact_work: f64,
    /// Work of the external loads over the step, `F* . (U3 - U1)`.
    pub external_work: f64,
    /// Work of the Rayleigh damping forces over the step (negative: damping
    /// removes energy), `-(U3 - U1) . C ((1 - gamma) V1+ + gamma V3)`; for
    /// the trapezoidal rule `-(U3 - U1) . C (U3 - U1) / dt`. Zero without
    /// damping.
    pub damping_work: f64,
    /// Kinetic energy at the end of the step, `V3^T M V3 / 2`.
    pub kinetic_energy: f64,
    /// Elastic energy at the end of the step, `U3^T K U3 / 2` over all
    /// degrees of freedom.
    pub elastic_energy: f64,
    /// Number of LCPs solved (0 without pairs, 1, or 2 with an impulse;
    /// with [`ImpactCorrection::Complementarity`](super::ImpactCorrection::Complementarity) the impulses are an LCP
    /// too, so 3).
    pub lcp_solves: usize,
    /// Lemke pivots, summed over the LCPs of the step.
    pub lcp_pivots: usize,
    /// PGS sweeps, summed over the LCPs of the step.
    pub lcp_iterations: usize,
    /// Largest dimensionless residual of the step's LCPs (`docs/lcp.md`).
    pub lcp_residual: f64,
    /// Unknowns of the step's last LCP (three per pair that entered it; 0
    /// if no pair could close and no LCP was solved).
    pub lcp_dimension: usize,
    /// Whether `Q`, `W`, `H` were rebuilt because the rows changed.
    pub operators_rebuilt: bool,
    /// Dense factorizations made by the step: of the LCPs' bases
    /// ([`LcpSolution::factorizations`](crate::lcp::LcpSolution::factorizations))
    /// and of the impulse system. 0 when every solve reused a factor or,
    /// after the rows changed, refined with one kept from an earlier step
    /// (`docs/performance.md`, "Surface contact").
    pub factorizations: usize,
}

impl StepOutcome {
    /// Storage for `pairs` pairs, so that the steps that write into it
    /// do not allocate.
    pub(super) fn with_pairs(pairs: usize) -> StepOutcome {
        let mut outcome = StepOutcome::default();
        outcome.start(pairs);
        let c = &mut outcome.contact;
        c.normal_force.resize(pairs, 0.0);
        c.tangential_force.resize(pairs, 0.0);
        c.gap.resize(pairs, 0.0);
        c.slip.resize(pairs, 0.0);
        c.status.resize(pairs, crate::contact::PairStatus::Open);
        outcome
    }

    /// The step's totals from its forces and impulses (`dt` the time step)
    /// and the pressures from them on `contact`'s areas (those of the rows
    /// the step used).
    pub(super) fn contact_totals(&mut self, contact: &ContactSet, dt: f64) {
        let c = &self.contact;
        for (j, total) in self.total_normal_force.iter_mut().enumerate() {
            *total = c.normal_force[j] + self.normal_impulse[j] / dt;
        }
        for (j, total) in self.total_tangential_force.iter_mut().enumerate() {
            *total = c.tangential_force[j] + self.tangential_impulse[j] / dt;
        }
        contact.pressure_of(&self.total_normal_force, &mut self.contact_pressure);
        contact.pressure_of(&self.total_tangential_force, &mut self.contact_shear);
    }

    /// After a static solve (or before the first step): no impulse, so the
    /// totals are the forces, on `contact`'s areas (those of the rows the
    /// forces were computed with).
    pub(crate) fn static_totals(&mut self, contact: &ContactSet) {
        let pairs = self.contact.normal_force.len();
        for v in [
            &mut self.normal_impulse,
            &mut self.tangential_impulse,
            &mut self.total_normal_force,
            &mut self.total_tangential_force,
            &mut self.contact_pressure,
            &mut self.contact_shear,
        ] {
            v.clear();
            v.resize(pairs, 0.0);
        }
        self.contact_totals(contact, 1.0);
    }

    /// At the start of a step: no impulse, no LCP solved yet, one entry
    /// per pair.
    pub(super) fn start(&mut self, pairs: usize) {
        self.normal_impulse.resize(pairs, 0.0);
        self.tangential_impulse.resize(pairs, 0.0);
        self.total_normal_force.resize(pairs, 0.0);
        self.total_tangential_force.resize(pairs, 0.0);
        self.contact_pressure.resize(pairs, 0.0);
        self.contact_shear.resize(pairs, 0.0);
        self.operators_rebuilt = false;
        self.factorizations = 0;
        self.lcp_solves = 0;
        self.lcp_dimension = 0;
        self.lcp_pivots = 0;
        self.lcp_iterations = 0;
        self.lcp_residual = 0.0;
        self.impulse_energy_change = 0.0;
        self.normal_impulse.iter_mut().for_each(|x| *x = 0.0);
        self.tangential_impulse.iter_mut().for_each(|x| *x = 0.0);
    }
}
