//! What every stage of a step reads and none changes: the contact set,
//! the scheme's settings, the time step, the damping coefficients, the
//! contact degrees of freedom and the pair operators `Q`, `W`, `H`.

use crate::contact::ContactSet;

use super::damping::Damping;
use super::pair_operators::PairOperators;
use super::KimKwak;

/// The read-only data of one step, passed to its stages as one value.
#[derive(Clone, Copy)]
pub(crate) struct StepContext<'a> {
    /// The pairs and their geometry at the start of the step.
    pub(crate) contact: &'a ContactSet,
    pub(crate) params: &'a KimKwak,
    pub(crate) dt: f64,
    /// The damped scheme's coefficients (`None`: the undamped scheme).
    pub(crate) damping: Option<&'a Damping>,
    /// The free DOFs any pair touches, sorted (`E_c`).
    pub(crate) contact_dofs: &'a [usize],
    /// `Q`, `W`, `H` of the contact set's current rows.
    pub(crate) pairs: &'a PairOperators,
}
