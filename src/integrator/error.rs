//! The integrator's two errors: [`IntegratorError`] when it cannot be set
//! up, [`StepError`] when a step fails.

use crate::assembly::{inverted_others, InvertedElement};
use crate::element::ElementKind;
use crate::lcp::{Lcp, LcpError};
use crate::linalg::FactorizationError;

/// Why an integrator could not be set up: invalid parameters, time step or
/// initial state, or a matrix that could not be factored.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntegratorError {
    /// `beta` or `gamma` outside the unconditionally stable range
    /// `2 beta >= gamma >= 1/2`, or not finite.
    #[error("integrator parameters beta = {beta}, gamma = {gamma} are outside the stable range 2 beta >= gamma >= 1/2")]
    UnstableParameters {
        /// The `beta` given.
        beta: f64,
        /// The `gamma` given.
        gamma: f64,
    },
    /// The time step is not a finite positive number.
    #[error("time step must be finite and positive, got {0}")]
    InvalidTimeStep(f64),
    /// An initial displacement or velocity (or one given to
    /// [`Integrator::set_state`](super::Integrator::set_state)) whose
    /// length is not the number of free degrees of freedom.
    #[error("the {what} has {found} values, the system has {expected} free degrees of freedom")]
    StateLength {
        /// Which vector.
        what: &'static str,
        /// Its length.
        found: usize,
        /// The number of free degrees of freedom.
        expected: usize,
    },
    /// The time step is so small that `2 / dt^2` overflows (or `M*`'s mass
    /// part does): the time step is likely in the wrong unit.
    #[error("time step dt = {dt:e} makes (2/dt^2) M overflow (2/dt^2 = {coefficient:e}, largest mass entry {largest_mass:e}): is the time step in the wrong unit?")]
    TimeStepTooSmall {
        /// The time step.
        dt: f64,
        /// `2 / dt^2`.
        coefficient: f64,
        /// The largest magnitude of an entry of `M`.
        largest_mass: f64,
    },
    /// The stiffness or mass matrix, or `M* = (2/dt^2) M + 2 beta K`, has
    /// entries that are not finite: the material's scale is too large for
    /// `f64` (found before the matrix is factored).
    #[error("the {matrix} matrix has an entry that is not finite ({value:e} at free DOFs {row}, {col}): {hint}")]
    NonFiniteMatrix {
        /// Which matrix.
        matrix: &'static str,
        /// Row (free DOF) of the first such entry.
        row: usize,
        /// Column (free DOF).
        col: usize,
        /// Its value.
        value: f64,
        /// What is likely wrong.
        hint: &'static str,
    },
    /// A Rayleigh damping coefficient (`C = a M + b K` of body `body`) that
    /// is not finite or negative.
    #[error("body {body}: Rayleigh damping a = {a:e}, b = {b:e} is invalid: {hint}")]
    InvalidRayleighDamping {
        /// The body.
        body: usize,
        /// The mass coefficient `a` given.
        a: f64,
        /// The stiffness coefficient `b` given.
        b: f64,
        /// What is wrong, and what is likely meant.
        hint: &'static str,
    },
    /// A setting of [`KimKwak`](super::KimKwak) that is out of its range,
    /// found when the integrator is built.
    #[error("the integrator setting {name} = {value:e} is invalid: {hint}")]
    InvalidSetting {
        /// The setting (its `with_` method's name without `with_`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// The valid range, and what is likely meant.
        hint: &'static str,
    },
    /// A [`RayleighDamping`](super::RayleighDamping) that does not fit the
    /// structure: not one pair of coefficients per body
    /// ([`RayleighDamping::per_body`](super::RayleighDamping::per_body)),
    /// or made for another number of free degrees of freedom than the
    /// matrices given to
    /// [`Integrator::new_with_damping`](super::Integrator::new_with_damping).
    #[error("the Rayleigh damping has {found} {what}, the structure has {expected}: make it with RayleighDamping::per_body for the same DofMap, one [a, b] per body")]
    RayleighDampingLength {
        /// What was counted (`"pairs of coefficients (one per body)"`,
        /// `"free degrees of freedom"`).
        what: &'static str,
        /// The damping's count.
        found: usize,
        /// The structure's.
        expected: usize,
    },
    /// The LCP of the contact forces or of the complementarity law's
    /// impulses could not be prepared from the pairs' operator (`Q` or
    /// `W`): its entries are not finite, or its scale overflows (a
    /// material or time step far out of scale).
    #[error("the {lcp} could not be prepared from the operator {operator} of the pairs: {source}")]
    ContactLcp {
        /// `"contact LCP"` or `"impulse LCP"`.
        lcp: &'static str,
        /// `"Q"` or `"W"`.
        operator: &'static str,
        /// The LCP constructor's error.
        source: LcpError,
    },
    /// `M*` or `M` could not be factored. [`crate::Error`] reports it as
    /// [`crate::Error::Factorization`].
    #[error(transparent)]
    Factorization(#[from] FactorizationError),
}

/// A time step that failed: which step and when, and what went wrong. The
/// integrator's state (and a [`Simulation`](crate::problem::Simulation)'s)
/// is the one before the step.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StepError {
    /// The LCP could not be solved; the problem is attached so it can be
    /// written with [`crate::lcp::write_lcp_json`] and replayed.
    #[error("step {step} (from t = {time:.6e}) failed: {source}")]
    Lcp {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// The solver's error.
        source: LcpError,
        /// The LCP that failed.
        lcp: Box<Lcp>,
    },
    /// The LCP could not even be formed: its data are not finite (the
    /// simulation has blown up, or a load returned a non-finite value).
    #[error(
        "step {step} (from t = {time:.6e}) failed: the contact LCP could not be formed: {source}"
    )]
    InvalidLcp {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// The reason.
        source: LcpError,
    },
    /// The impulse system of eqs. 65-67 is singular.
    #[error("step {step} (from t = {time:.6e}) failed: the impulse system (eqs. 65-67) is singular for the {pairs} pairs in contact")]
    SingularImpulseSystem {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// Number of pairs in contact.
        pairs: usize,
    },
    /// The state at the end of the step is not finite (or so large that
    /// its energy overflows): the loads or the initial state are far out
    /// of scale, or a load returned a value that is not finite. The step
    /// was not taken.
    #[error(
        "step {step} (from t = {time:.6e}) failed: the new state is not finite: {quantity} = {value:e}{}",
        describe_entry(*.entry)
    )]
    NonFiniteState {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// The first quantity of the end of the step found not finite
        /// (`"the kinetic energy"`, `"the elastic energy"`, `"the work of
        /// the loads"`, `"the work of the contact forces"`, `"the work of
        /// the damping forces"`, `"the energy change of the impulses"`,
        /// `"the time at the end of the step"`).
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The first entry of the new displacement or velocity that is not
        /// finite, if any is (a state whose entries are finite but whose
        /// energy overflows has none).
        entry: Option<NonFiniteEntry>,
    },
    /// The LCP solver returned `Ok` with something that is not a solution
    /// of the LCP it was given: of another dimension, or not finite. This
    /// is a defect of the solver (a solver of this crate never does it).
    #[error("step {step} (from t = {time:.6e}) failed: the LCP solver \"{solver}\" returned a solution {problem} for an LCP of dimension {expected}")]
    InvalidSolution {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// The solver's [`name`](crate::lcp::LcpSolver::name).
        solver: &'static str,
        /// What is wrong (`"of dimension 0"`, `"with a value that is not
        /// finite (z[4] = NaN)"`).
        problem: String,
        /// The dimension of the LCP.
        expected: usize,
    },
    /// A load vector given to [`Integrator::step`](super::Integrator::step)
    /// whose length is not the number of free degrees of freedom (the
    /// loads are on the free DOFs, in the integrator's numbering). The
    /// step was not taken.
    #[error("step {step} (from t = {time:.6e}) failed: the {which} load vector has {found} values, the integrator has {expected} free degrees of freedom")]
    LoadLength {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// `"start"` (`F(t_n)`) or `"end"` (`F(t_n + dt)`).
        which: &'static str,
        /// Its length.
        found: usize,
        /// The number of free degrees of freedom.
        expected: usize,
    },
    /// The contact set given to [`Integrator::step`](super::Integrator::step)
    /// is not the one the integrator was built with (nor a clone of it):
    /// its operators `Q`, `W`, `H` and the contact degrees of freedom
    /// belong to that set's pairs. The step was not taken.
    #[error("step {step} (from t = {time:.6e}) failed: the contact set given (identity {found}) is not the one the integrator was built with (identity {expected}): pass the same set (or a clone of it) at every step")]
    ForeignContactSet {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// The [`ContactSet::identity`](crate::contact::ContactSet::identity) of the set given.
        found: u64,
        /// That of the set the integrator was built with.
        expected: u64,
    },
    /// The integrator was built for static solves only (its problem was
    /// built without a time step, so no `M*` was factored): it cannot
    /// step. The step was not taken. Give the problem a time step
    /// (`DynamicContactProblemBuilder::with_time_step`) to run dynamics.
    #[error("step {step} (from t = {time:.6e}) failed: the integrator was built for static solves only (no time step); build the problem with with_time_step(dt) to step it")]
    StaticOnly {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
    },
    /// A load returned a value that is not finite.
    #[error("step {step} (from t = {time:.6e}) failed: the load at t = {load_time:.6e} is {value} at body {body}, node {node}, {} component (global DOF {dof})", component_name(*.component))]
    NonFiniteLoad {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// The time the load was evaluated at (the end of the step).
        load_time: f64,
        /// The body.
        body: usize,
        /// The node of the body.
        node: usize,
        /// The component (0 = x, 1 = y).
        component: usize,
        /// The degree of freedom in the global numbering.
        dof: usize,
        /// The value.
        value: f64,
    },
    /// A prescribed [`Motion`](crate::problem::Motion) whose value at the
    /// end of the step is not finite (its time function at that time). The
    /// step was not taken.
    #[error("step {step} (from t = {time:.6e}) failed: the prescribed motion at t = {motion_time:.6e} is {value} at body {body}, node {node}, {} component: its time function is not finite there", component_name(*.component))]
    NonFiniteMotion {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// The time the motion was evaluated at (the end of the step).
        motion_time: f64,
        /// The body.
        body: usize,
        /// The driven node of the body.
        node: usize,
        /// The driven component (0 = x, 1 = y).
        component: usize,
        /// The value.
        value: f64,
    },
    /// The displacement at the end of the step turns an element inside
    /// out: `det(I + grad u) <= 0` at a quadrature point of its stiffness
    /// rule. Small-strain theory cannot describe such a state (nor any
    /// state near it: `docs/theory.md`, "Limits of the small-strain
    /// theory"), so the step was not taken. The usual causes: loads in the
    /// wrong units (pascals for megapascals, newtons for kilonewtons), a
    /// time step far too large for the loads, or a support missing, so
    /// that a load drives a body without limit.
    #[error(
        "step {step} (from t = {time:.6e}) failed: the displacement turns element {element} ({kind}, centroid ({:.4e}, {:.4e})) of body {body} inside out: det(I + grad u) = {determinant:.4e} at its quadrature point {point}{}; the small-strain theory means nothing there. Likely causes: loads or a modulus in the wrong units (Pa for MPa, N for kN), a time step too large for the loads, or a missing support",
        centroid[0], centroid[1], inverted_others(*inverted_elements)
    )]
    InvertedElement {
        /// The number of the step that failed (1 for the first step).
        step: usize,
        /// The time at the start of the failed step.
        time: f64,
        /// The body.
        body: usize,
        /// The element of the body with the smallest determinant.
        element: usize,
        /// Its kind.
        kind: ElementKind,
        /// The quadrature point (of [`ElementKind::quadrature`]) where the
        /// determinant is smallest.
        point: usize,
        /// `det(I + grad u)` there (not positive, or NaN).
        determinant: f64,
        /// The element's centroid in the reference configuration.
        centroid: [f64; 2],
        /// How many elements the step would invert, this one included.
        inverted_elements: usize,
    },
}

/// Where a non-finite value of a state was found: the free degree of
/// freedom, and, when the step was taken by a
/// [`Simulation`](crate::problem::Simulation) (which knows the bodies),
/// the body, node and component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NonFiniteEntry {
    /// `"displacement"` or `"velocity"`.
    pub field: &'static str,
    /// The free degree of freedom (the integrator's numbering).
    pub free_dof: usize,
    /// The value.
    pub value: f64,
    /// `(body, node, component)`, if known (component 0 = x, 1 = y).
    pub node: Option<(usize, usize, usize)>,
}

fn describe_entry(entry: Option<NonFiniteEntry>) -> String {
    match entry {
        None => String::new(),
        Some(e) => match e.node {
            Some((body, node, component)) => format!(
                " (first non-finite entry: {} {} at body {body}, node {node}, {} component)",
                e.field,
                e.value,
                component_name(component)
            ),
            None => format!(
                " (first non-finite entry: {} {} at free DOF {})",
                e.field, e.value, e.free_dof
            ),
        },
    }
}

fn component_name(component: usize) -> &'static str {
    match component {
        0 => "x",
        _ => "y",
    }
}

impl StepError {
    /// The number of the step that failed (1 for the first step).
    pub fn step(&self) -> usize {
        match self {
            StepError::Lcp { step, .. }
            | StepError::InvalidLcp { step, .. }
            | StepError::SingularImpulseSystem { step, .. }
            | StepError::NonFiniteState { step, .. }
            | StepError::InvalidSolution { step, .. }
            | StepError::NonFiniteLoad { step, .. }
            | StepError::NonFiniteMotion { step, .. }
            | StepError::LoadLength { step, .. }
            | StepError::ForeignContactSet { step, .. }
            | StepError::StaticOnly { step, .. } => *step,
            StepError::InvertedElement { step, .. } => *step,
        }
    }

    /// The time at the start of the failed step.
    pub fn time(&self) -> f64 {
        match self {
            StepError::Lcp { time, .. }
            | StepError::InvalidLcp { time, .. }
            | StepError::SingularImpulseSystem { time, .. }
            | StepError::NonFiniteState { time, .. }
            | StepError::InvalidSolution { time, .. }
            | StepError::NonFiniteLoad { time, .. }
            | StepError::NonFiniteMotion { time, .. }
            | StepError::LoadLength { time, .. }
            | StepError::ForeignContactSet { time, .. }
            | StepError::StaticOnly { time, .. } => *time,
            StepError::InvertedElement { time, .. } => *time,
        }
    }

    /// The LCP that could not be solved, if that is what failed.
    pub fn lcp(&self) -> Option<&Lcp> {
        match self {
            StepError::Lcp { lcp, .. } => Some(lcp),
            _ => None,
        }
    }
}

/// What went wrong in a part of a step, before the step says which step
/// it was ([`Failure::at`]).
#[derive(Debug)]
pub(super) enum Failure {
    Lcp {
        source: LcpError,
        lcp: Box<Lcp>,
    },
    InvalidLcp {
        source: LcpError,
    },
    SingularImpulseSystem {
        pairs: usize,
    },
    NonFiniteState {
        quantity: &'static str,
        value: f64,
        entry: Option<NonFiniteEntry>,
    },
    InvalidSolution {
        solver: &'static str,
        problem: String,
        expected: usize,
    },
    InvertedElement(InvertedElement),
}

impl Failure {
    /// The failure of step number `step`, which started at `time`.
    pub(super) fn at(self, step: usize, time: f64) -> StepError {
        match self {
            Failure::Lcp { source, lcp } => StepError::Lcp {
                step,
                time,
                source,
                lcp,
            },
            Failure::InvalidLcp { source } => StepError::InvalidLcp { step, time, source },
            Failure::SingularImpulseSystem { pairs } => {
                StepError::SingularImpulseSystem { step, time, pairs }
            }
            Failure::NonFiniteState {
                quantity,
                value,
                entry,
            } => StepError::NonFiniteState {
                step,
                time,
                quantity,
                value,
                entry,
            },
            Failure::InvalidSolution {
                solver,
                problem,
                expected,
            } => StepError::InvalidSolution {
                step,
                time,
                solver,
                problem,
                expected,
            },
            Failure::InvertedElement(inverted) => StepError::InvertedElement {
                step,
                time,
                body: inverted.body,
                element: inverted.element,
                kind: inverted.kind,
                point: inverted.point,
                determinant: inverted.determinant,
                centroid: inverted.centroid,
                inverted_elements: inverted.inverted_elements,
            },
        }
    }
}
