//! `contact2d.KimKwak`, `Lemke`, `Pgs`: the integrator and the LCP solvers.

use contact2d::assembly::MassMatrix;
use contact2d::integrator::{Factorization, ImpactCorrection, KimKwak};
use contact2d::lcp::{LcpSolver, Lemke, LemkeVariant, Pgs};
use pyo3::prelude::*;

use crate::errors::{input_error, OrRaise};

fn impact_correction(name: &str) -> PyResult<ImpactCorrection> {
    match name {
        "paper" => Ok(ImpactCorrection::Paper),
        "none" => Ok(ImpactCorrection::None),
        "complementarity" => Ok(ImpactCorrection::Complementarity),
        other => Err(input_error(format!(
            "impact_correction {other:?}: expected \"paper\", \"complementarity\" or \"none\""
        ))),
    }
}

fn impact_correction_name(value: ImpactCorrection) -> &'static str {
    match value {
        ImpactCorrection::None => "none",
        ImpactCorrection::Complementarity => "complementarity",
        _ => "paper",
    }
}

fn mass_matrix(name: &str) -> PyResult<MassMatrix> {
    match name {
        "consistent" => Ok(MassMatrix::Consistent),
        "lumped" => Ok(MassMatrix::Lumped),
        "redistributed" => Ok(MassMatrix::Redistributed),
        other => Err(input_error(format!(
            "mass_matrix {other:?}: expected \"consistent\", \"lumped\" or \"redistributed\""
        ))),
    }
}

fn mass_matrix_name(value: MassMatrix) -> &'static str {
    match value {
        MassMatrix::Lumped => "lumped",
        MassMatrix::Redistributed => "redistributed",
        _ => "consistent",
    }
}

fn factorization(name: &str) -> PyResult<Factorization> {
    match name {
        "auto" => Ok(Factorization::Auto),
        "sparse" => Ok(Factorization::Sparse),
        "envelope" => Ok(Factorization::Envelope),
        other => Err(input_error(format!(
            "factorization {other:?}: expected \"auto\", \"sparse\" or \"envelope\""
        ))),
    }
}

fn factorization_name(value: Factorization) -> &'static str {
    match value {
        Factorization::Sparse => "sparse",
        Factorization::Envelope => "envelope",
        _ => "auto",
    }
}

/// The Kim–Kwak integrator and its settings.
///
/// KimKwak(beta, gamma, *, impact_correction="paper", mass_matrix="consistent",
///         factorization="auto", warm_start=True, pair_filter=True,
///         high_frequency_damping=None, persistent_contact_impulses=None)
///
/// ``KimKwak.default()`` is the problem's default (what ``Problem`` uses
/// without an integrator): the trapezoidal rule with high-frequency
/// damping ``C = 0.1 dt K``, the complementarity impact law and impulses
/// only at impacts.
/// ``KimKwak.trapezoidal()`` is beta = 1/4, gamma = 1/2 (no numerical
/// damping); ``KimKwak.numerically_damped(gamma)`` takes beta = (gamma +
/// 1/2)^2 / 4. ``impact_correction`` is the paper's impulses ("paper"),
/// the complementarity impact law ("complementarity") or none ("none");
/// ``mass_matrix`` "consistent", "lumped" or "redistributed".
#[pyclass(name = "KimKwak", module = "contact2d", frozen, from_py_object)]
#[derive(Clone, Copy)]
pub struct PyKimKwak {
    pub inner: KimKwak,
}

fn with_options(
    integrator: KimKwak,
    impact_correction: &str,
    mass_matrix: &str,
    factorization: &str,
    warm_start: bool,
    pair_filter: bool,
    extra: Extra,
) -> PyResult<PyKimKwak> {
    let mut inner = integrator
        .with_impact_correction(self::impact_correction(impact_correction)?)
        .with_mass_matrix(self::mass_matrix(mass_matrix)?)
        .with_factorization(self::factorization(factorization)?)
        .with_warm_start(warm_start)
        .with_pair_filter(pair_filter);
    if let Some(ratio) = extra.high_frequency_damping {
        inner = inner.with_high_frequency_damping(ratio);
    }
    if let Some(persistent) = extra.persistent_contact_impulses {
        inner = inner.with_persistent_contact_impulses(persistent);
    }
    Ok(PyKimKwak { inner })
}

/// The settings beyond the paper's: `None` keeps the constructor's.
#[derive(Clone, Copy, Default)]
struct Extra {
    high_frequency_damping: Option<f64>,
    persistent_contact_impulses: Option<bool>,
}

#[pymethods]
impl PyKimKwak {
    #[new]
    #[pyo3(signature = (beta, gamma, *, impact_correction = "paper", mass_matrix = "consistent",
        factorization = "auto", warm_start = true, pair_filter = true,
        high_frequency_damping = None, persistent_contact_impulses = None))]
    // One parameter per keyword of the Python signature.
    #[allow(clippy::too_many_arguments)]
    fn new(
        beta: f64,
        gamma: f64,
        impact_correction: &str,
        mass_matrix: &str,
        factorization: &str,
        warm_start: bool,
        pair_filter: bool,
        high_frequency_damping: Option<f64>,
        persistent_contact_impulses: Option<bool>,
    ) -> PyResult<Self> {
        with_options(
            KimKwak::new(beta, gamma).or_raise()?,
            impact_correction,
            mass_matrix,
            factorization,
            warm_start,
            pair_filter,
            Extra {
                high_frequency_damping,
                persistent_contact_impulses,
            },
        )
    }

    /// KimKwak.trapezoidal(**options) -> KimKwak: beta = 1/4, gamma = 1/2.
    #[staticmethod]
    #[pyo3(signature = (*, impact_correction = "paper", mass_matrix = "consistent",
        factorization = "auto", warm_start = true, pair_filter = true,
        high_frequency_damping = None, persistent_contact_impulses = None))]
    fn trapezoidal(
        impact_correction: &str,
        mass_matrix: &str,
        factorization: &str,
        warm_start: bool,
        pair_filter: bool,
        high_frequency_damping: Option<f64>,
        persistent_contact_impulses: Option<bool>,
    ) -> PyResult<Self> {
        with_options(
            KimKwak::trapezoidal(),
            impact_correction,
            mass_matrix,
            factorization,
            warm_start,
            pair_filter,
            Extra {
                high_frequency_damping,
                persistent_contact_impulses,
            },
        )
    }

    /// KimKwak.numerically_damped(gamma, **options) -> KimKwak
    ///
    /// Numerical damping gamma > 1/2 with beta = (gamma + 1/2)^2 / 4.
    #[staticmethod]
    #[pyo3(signature = (gamma, *, impact_correction = "paper", mass_matrix = "consistent",
        factorization = "auto", warm_start = true, pair_filter = true,
        high_frequency_damping = None, persistent_contact_impulses = None))]
    // One parameter per keyword of the Python signature.
    #[allow(clippy::too_many_arguments)]
    fn numerically_damped(
        gamma: f64,
        impact_correction: &str,
        mass_matrix: &str,
        factorization: &str,
        warm_start: bool,
        pair_filter: bool,
        high_frequency_damping: Option<f64>,
        persistent_contact_impulses: Option<bool>,
    ) -> PyResult<Self> {
        with_options(
            crate::checked::numerically_damped(gamma).or_raise()?,
            impact_correction,
            mass_matrix,
            factorization,
            warm_start,
            pair_filter,
            Extra {
                high_frequency_damping,
                persistent_contact_impulses,
            },
        )
    }

    /// replace(**options) -> KimKwak: a copy with some options changed.
    #[pyo3(signature = (*, impact_correction = None, mass_matrix = None,
        factorization = None, warm_start = None, pair_filter = None,
        high_frequency_damping = None, persistent_contact_impulses = None))]
    // One parameter per keyword of the Python signature.
    #[allow(clippy::too_many_arguments)]
    fn replace(
        &self,
        impact_correction: Option<&str>,
        mass_matrix: Option<&str>,
        factorization: Option<&str>,
        warm_start: Option<bool>,
        pair_filter: Option<bool>,
        high_frequency_damping: Option<f64>,
        persistent_contact_impulses: Option<bool>,
    ) -> PyResult<Self> {
        with_options(
            self.inner,
            impact_correction.unwrap_or(self.impact_correction()),
            mass_matrix.unwrap_or(self.mass_matrix()),
            factorization.unwrap_or(self.factorization()),
            warm_start.unwrap_or(self.inner.warm_start()),
            pair_filter.unwrap_or(self.inner.pair_filter()),
            Extra {
                high_frequency_damping,
                persistent_contact_impulses,
            },
        )
    }

    /// KimKwak.default() -> KimKwak: the problem's default integrator, the
    /// trapezoidal rule with high-frequency damping (0.1 dt K), the
    /// complementarity impact law and impulses only at impacts, so that
    /// bodies come to rest after impacts and no impulse adds energy.
    #[staticmethod]
    fn default() -> Self {
        PyKimKwak {
            inner: KimKwak::default(),
        }
    }

    /// The ratio of the high-frequency damping ``C = ratio dt K`` (0 for
    /// the paper's scheme).
    #[getter]
    fn high_frequency_damping(&self) -> f64 {
        self.inner.high_frequency_damping()
    }

    /// Whether the impact correction runs at every step with pairs in
    /// contact (the paper's) or only at impacts.
    #[getter]
    fn persistent_contact_impulses(&self) -> bool {
        self.inner.persistent_contact_impulses()
    }

    /// beta.
    #[getter]
    fn beta(&self) -> f64 {
        self.inner.beta()
    }

    /// gamma.
    #[getter]
    fn gamma(&self) -> f64 {
        self.inner.gamma()
    }

    /// "paper", "complementarity" or "none".
    #[getter]
    fn impact_correction(&self) -> &'static str {
        impact_correction_name(self.inner.impact_correction())
    }

    /// "consistent", "lumped" or "redistributed".
    #[getter]
    fn mass_matrix(&self) -> &'static str {
        mass_matrix_name(self.inner.mass_matrix())
    }

    /// "auto", "sparse" or "envelope".
    #[getter]
    fn factorization(&self) -> &'static str {
        factorization_name(self.inner.factorization())
    }

    /// Whether each LCP starts from the last step's solution.
    #[getter]
    fn warm_start(&self) -> bool {
        self.inner.warm_start()
    }

    /// Whether pairs that cannot close are left out of the LCP.
    #[getter]
    fn pair_filter(&self) -> bool {
        self.inner.pair_filter()
    }

    fn __repr__(&self) -> String {
        format!(
            "KimKwak(beta={:?}, gamma={:?}, impact_correction={:?}, mass_matrix={:?}, factorization={:?}, warm_start={}, pair_filter={})",
            self.beta(), self.gamma(), self.impact_correction(), self.mass_matrix(),
            self.factorization(), py_bool(self.warm_start()), py_bool(self.pair_filter())
        )
    }
}

/// `None` or the value, as Python writes it.
pub fn py_option<T: std::fmt::Debug>(value: Option<T>) -> String {
    match value {
        Some(v) => format!("{v:?}"),
        None => "None".to_owned(),
    }
}

fn py_bool(value: bool) -> &'static str {
    if value {
        "True"
    } else {
        "False"
    }
}

/// Lemke's method for the step's LCPs (the default solver).
///
/// Lemke(pivot_limit=None, tolerance=None, pivot_tolerance=None,
///       degeneracy_tolerance=None, covering_vector=None, variant="basis",
///       retry=True, warm_pivoting=True)
///
/// ``None`` keeps the library's default. The settings are checked here:
/// a bad one raises ``contact2d.LcpSettingError``.
#[pyclass(name = "Lemke", module = "contact2d", frozen, from_py_object)]
#[derive(Clone, Debug)]
pub struct PyLemke {
    /// The `pivot_limit` given (`None`: the library's rule).
    #[pyo3(get)]
    pub pivot_limit: Option<usize>,
    /// The tolerance given, or None for the default.
    #[pyo3(get)]
    pub tolerance: Option<f64>,
    /// The pivot tolerance given, or None for the default.
    #[pyo3(get)]
    pub pivot_tolerance: Option<f64>,
    /// The degeneracy tolerance given, or None for the default.
    #[pyo3(get)]
    pub degeneracy_tolerance: Option<f64>,
    /// The covering vector given, or None for the default.
    #[pyo3(get)]
    pub covering_vector: Option<Vec<f64>>,
    /// "basis" or "dense".
    #[pyo3(get)]
    pub variant: &'static str,
    /// Whether failed solves are retried.
    #[pyo3(get)]
    pub retry: bool,
    /// Whether a warm start continues Lemke's path from the last basis.
    #[pyo3(get)]
    pub warm_pivoting: bool,
}

impl PyLemke {
    /// The solver with these settings.
    pub fn solver(&self) -> PyResult<Lemke> {
        let variant = match self.variant {
            "dense" => LemkeVariant::Dense,
            _ => LemkeVariant::Basis,
        };
        crate::checked::lemke(
            Lemke::new()
                .with_variant(variant)
                .with_retry(self.retry)
                .with_warm_pivoting(self.warm_pivoting),
            self,
        )
        .or_raise()
    }
}

#[pymethods]
impl PyLemke {
    #[new]
    #[pyo3(signature = (pivot_limit = None, tolerance = None, pivot_tolerance = None,
        degeneracy_tolerance = None, covering_vector = None, variant = "basis", retry = true,
        warm_pivoting = true))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        pivot_limit: Option<i64>,
        tolerance: Option<f64>,
        pivot_tolerance: Option<f64>,
        degeneracy_tolerance: Option<f64>,
        covering_vector: Option<&Bound<'_, PyAny>>,
        variant: &str,
        retry: bool,
        warm_pivoting: bool,
    ) -> PyResult<Self> {
        let variant = match variant {
            "basis" => "basis",
            "dense" => "dense",
            other => {
                return Err(input_error(format!(
                    "Lemke: variant {other:?}: expected \"basis\" or \"dense\""
                )))
            }
        };
        let settings = PyLemke {
            pivot_limit: pivot_limit
                .map(|n| crate::arrays::natural(n, "Lemke: pivot_limit"))
                .transpose()?,
            tolerance,
            pivot_tolerance,
            degeneracy_tolerance,
            covering_vector: covering_vector
                .map(|d| crate::arrays::vector(d, "Lemke: covering_vector"))
                .transpose()?,
            variant,
            retry,
            warm_pivoting,
        };
        settings.solver()?;
        Ok(settings)
    }

    fn __repr__(&self) -> String {
        format!(
            "Lemke(pivot_limit={}, tolerance={}, pivot_tolerance={}, degeneracy_tolerance={}, covering_vector={}, variant={:?}, retry={}, warm_pivoting={})",
            py_option(self.pivot_limit),
            py_option(self.tolerance),
            py_option(self.pivot_tolerance),
            py_option(self.degeneracy_tolerance),
            match &self.covering_vector {
                Some(d) => format!("{d:?}"),
                None => "None".to_owned(),
            },
            self.variant,
            py_bool(self.retry),
            py_bool(self.warm_pivoting)
        )
    }
}

/// Projected Gauss–Seidel for the step's LCPs.
///
/// Pgs(relaxation=None, tolerance=None, max_iterations=None)
///
/// ``None`` keeps the library's default (1.0, 1e-12, 10000). The
/// settings are checked here: a bad one raises ``contact2d.LcpSettingError``.
#[pyclass(name = "Pgs", module = "contact2d", frozen, from_py_object)]
#[derive(Clone, Debug)]
pub struct PyPgs {
    /// The over-relaxation factor given, or None.
    #[pyo3(get)]
    pub relaxation: Option<f64>,
    /// The tolerance given, or None.
    #[pyo3(get)]
    pub tolerance: Option<f64>,
    /// The sweep limit given, or None.
    #[pyo3(get)]
    pub max_iterations: Option<usize>,
}

impl PyPgs {
    /// The solver with these settings.
    pub fn solver(&self) -> PyResult<Pgs> {
        crate::checked::pgs(Pgs::new(), self).or_raise()
    }
}

#[pymethods]
impl PyPgs {
    #[new]
    #[pyo3(signature = (relaxation = None, tolerance = None, max_iterations = None))]
    fn new(
        relaxation: Option<f64>,
        tolerance: Option<f64>,
        max_iterations: Option<i64>,
    ) -> PyResult<Self> {
        let settings = PyPgs {
            relaxation,
            tolerance,
            max_iterations: max_iterations
                .map(|n| crate::arrays::natural(n, "Pgs: max_iterations"))
                .transpose()?,
        };
        settings.solver()?;
        Ok(settings)
    }

    fn __repr__(&self) -> String {
        format!(
            "Pgs(relaxation={}, tolerance={}, max_iterations={})",
            py_option(self.relaxation),
            py_option(self.tolerance),
            py_option(self.max_iterations)
        )
    }
}

/// A solver given to `Problem.solver`.
#[derive(Clone, Debug)]
pub enum SolverSettings {
    /// Lemke's method.
    Lemke(PyLemke),
    /// Projected Gauss–Seidel.
    Pgs(PyPgs),
}

impl SolverSettings {
    /// A new solver with these settings.
    pub fn boxed(&self) -> PyResult<Box<dyn LcpSolver>> {
        Ok(match self {
            SolverSettings::Lemke(s) => Box::new(s.solver()?),
            SolverSettings::Pgs(s) => Box::new(s.solver()?),
        })
    }
}
