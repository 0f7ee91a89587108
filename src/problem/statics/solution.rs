//! The result of a static solve or of one quasi-static increment.

use std::ops::Range;

use crate::contact::ContactSolution;

use super::super::{BodyId, Simulation};

/// A static solution (or the result of one quasi-static increment).
#[derive(Clone, Debug, Default)]
pub struct StaticSolution {
    /// The (pseudo-)time of the loads.
    pub time: f64,
    /// Displacement of all degrees of freedom (global numbering).
    pub displacement: Vec<f64>,
    /// Per pair: normal and tangential force, gap, the slip of the
    /// increment and the status.
    pub contact: ContactSolution,
    /// Per pair, the contact pressure at its slave node, Pa: the normal
    /// force over the pair's
    /// [`ContactSet::contact_area`](crate::contact::ContactSet::contact_area)
    /// on the rows the solve used (tributary length along the slave chain,
    /// or mortar weight, times the thickness; `docs/theory.md`, "Contact
    /// pressure and shear"), as in
    /// [`StepOutcome::contact_pressure`](crate::integrator::StepOutcome::contact_pressure).
    pub contact_pressure: Vec<f64>,
    /// Per pair, the shear traction at its slave node, Pa: the tangential
    /// force over the same area.
    pub contact_shear: Vec<f64>,
    /// Elastic energy `U^T K U / 2`.
    pub elastic_energy: f64,
    /// Work of the loads (for one solve from the unloaded state `F . U`;
    /// over quasi-static increments, the trapezoidal sum of
    /// `(F_n + F_n+1) / 2 . dU`).
    pub load_work: f64,
    /// Work of the friction forces over the increments (non-positive:
    /// friction dissipates): `sum Pt . slip` for one solve, over
    /// quasi-static increments the trapezoidal sum of
    /// `(Pt_n + Pt_n+1) / 2 . slip`, on the load path of
    /// [`load_work`](Self::load_work), so that
    /// `elastic_energy = load_work + friction_work` for loads ramped from
    /// zero.
    pub friction_work: f64,
    /// Unknowns of the LCP: three per pair (the amplitudes of the
    /// rigid-body modes held only by contact are eliminated from it).
    pub lcp_dimension: usize,
    /// Lemke pivots (or PGS sweeps) of the last increment.
    pub lcp_pivots: usize,
    /// The LCP's dimensionless residual.
    pub lcp_residual: f64,
    /// Per body, its range of global DOFs (set by the first increment).
    pub(in crate::problem) body_ranges: Vec<Range<usize>>,
}

impl StaticSolution {
    /// The displacement of one body (its nodes' x, y).
    pub fn body_displacement(&self, body: impl Into<BodyId>) -> Option<&[f64]> {
        let range = self.body_ranges.get(body.into().index())?.clone();
        self.displacement.get(range)
    }

    /// The sum of the contact forces on the structure, `Dn^T Pn + Dt^T Pt`
    /// summed over the pairs: `[Fx, Fy]` (for pairs with a rigid obstacle
    /// the force on the body; node-to-node pairs contribute zero).
    pub fn contact_resultant(&self, simulation: &Simulation) -> [f64; 2] {
        let contact = simulation.contact();
        let mut sum = [0.0; 2];
        for j in 0..contact.len() {
            if contact.second_node_dofs(j).is_some() {
                continue;
            }
            let n = contact.normals()[j];
            let t = [n[1], -n[0]];
            let (pn, pt) = (
                self.contact.normal_force[j],
                self.contact.tangential_force[j],
            );
            sum[0] += pn * n[0] + pt * t[0];
            sum[1] += pn * n[1] + pt * t[1];
        }
        sum
    }
}
