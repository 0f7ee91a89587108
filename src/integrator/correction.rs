//! Steps 2-3 of the solution procedure: the impact correction by the law
//! the settings chose ([`ImpactCorrection`]) and, when it gives impulses,
//! the second LCP with the right-hand side they shift.

use faer::Mat;

use crate::lcp::LcpSolver;

use super::active_set::ActiveSet;
use super::context::StepContext;
use super::error::Failure;
use super::free_motion::FreeMotion;
use super::impact_law::ComplementarityImpulses;
use super::impulse::{ImpulseInputs, Impulses};
use super::{ImpactCorrection, IntegratorError, StepOutcome};

/// The impact laws with what each keeps across steps, and which one runs.
#[derive(Debug)]
pub(crate) struct ImpactLaws {
    /// [`ImpactCorrection::Paper`]: eqs. 65-67 with the kept factor.
    paper: Impulses,
    /// [`ImpactCorrection::Complementarity`]: the impulses as an LCP on `W`.
    complementarity: ComplementarityImpulses,
    law: ImpactCorrection,
    /// Massless contact nodes (the redistributed mass) take no impulse.
    massless: bool,
}

impl ImpactLaws {
    /// Storage for `nc` pairs with the impulse operator `w`.
    pub(crate) fn new(
        nc: usize,
        w: &Mat<f64>,
        law: ImpactCorrection,
        massless: bool,
    ) -> Result<ImpactLaws, IntegratorError> {
        Ok(ImpactLaws {
            paper: Impulses::new(nc),
            complementarity: ComplementarityImpulses::new(nc, w)?,
            law,
            massless,
        })
    }

    /// What the law that runs keeps across steps (the other's storage is
    /// never used).
    pub(crate) fn save(&self) -> SavedImpactLaw {
        match self.law {
            _ if self.massless => SavedImpactLaw::Nothing,
            ImpactCorrection::Paper => SavedImpactLaw::Paper(Box::new(self.paper.clone())),
            ImpactCorrection::Complementarity => {
                SavedImpactLaw::Complementarity(Box::new(self.complementarity.clone()))
            }
            ImpactCorrection::None => SavedImpactLaw::Nothing,
        }
    }

    /// Go back to what [`save`](Self::save) saved.
    pub(crate) fn restore(&mut self, saved: &SavedImpactLaw) {
        match saved {
            SavedImpactLaw::Paper(paper) => self.paper.clone_from(paper),
            SavedImpactLaw::Complementarity(law) => self.complementarity.clone_from(law),
            SavedImpactLaw::Nothing => {}
        }
    }

    /// `W` changed: what the laws derived from it is formed afresh.
    pub(crate) fn matrix_changed(&mut self) {
        self.paper.matrix_changed();
        self.complementarity.matrix_changed();
    }

    /// Steps 2-3 after the first LCP: the impulses (eqs. 65-67, or the
    /// complementarity law) and, if any is nonzero, the second LCP with
    /// the right-hand side they shift; `outcome.contact` gets the step's
    /// final contact solution. `displacement` is `U1`.
    pub(crate) fn correct(
        &mut self,
        ctx: &StepContext<'_>,
        active_set: &mut ActiveSet,
        free: &mut FreeMotion,
        displacement: &[f64],
        solver: &mut dyn LcpSolver,
        outcome: &mut StepOutcome,
    ) -> Result<(), Failure> {
        let (contact, pairs) = (ctx.contact, ctx.pairs);
        let inputs = ImpulseInputs {
            first: active_set.first(),
            w: &pairs.w,
            normal_velocity: &free.normal_velocity,
            tangential_velocity: &free.tangential_velocity,
            contact_velocity: &free.contact_velocity,
            contact_dofs: ctx.contact_dofs,
            displacement,
            dt: ctx.dt,
        };
        // Without an impact (no pair closes), the pairs in persistent
        // contact take no impulse unless the settings ask for the paper's
        // procedure.
        let no_impact = !ctx.params.persistent_contact_impulses()
            && !active_set.any_closing(&inputs.first.status);
        let impulses = match self.law {
            _ if self.massless || no_impact => false,
            ImpactCorrection::Paper => self.paper.solve(contact, &inputs, outcome)?,
            ImpactCorrection::Complementarity => {
                self.complementarity
                    .solve(contact, &inputs, ctx.params.warm_start(), outcome)?
            }
            ImpactCorrection::None => false,
        };
        if !impulses {
            outcome.contact.copy_from(active_set.first());
            return Ok(());
        }
        Impulses::shift_lcp_rhs(&pairs.h, outcome, &mut free.rn, &mut free.rt);
        let mut contact_out = std::mem::take(&mut outcome.contact);
        let solved =
            active_set.solve_second(ctx, [&free.rn, &free.rt], solver, outcome, &mut contact_out);
        outcome.contact = contact_out;
        solved
    }
}

/// What [`ImpactLaws::save`] saves: the state of the law that runs.
#[derive(Clone, Debug)]
pub(crate) enum SavedImpactLaw {
    Paper(Box<Impulses>),
    Complementarity(Box<ComplementarityImpulses>),
    /// No impulses are ever computed (no law, or massless contact nodes).
    Nothing,
}
