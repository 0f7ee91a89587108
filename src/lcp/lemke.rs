//! Lemke's complementary pivoting method with a lexicographic ratio test.
//!
//! See the [module documentation](super) for the method. This file holds
//! the solver object, the problem scaling, the two basis representations
//! ([`LemkeVariant`]), the lexicographic ratio test and the final
//! verification.

// Index loops mirror the formulas of dense linear algebra.
#![allow(clippy::needless_range_loop)]

use std::fmt;

use crate::linalg::DenseLu;
use super::problem::compute_w;
use super::solution::ResidualWork;
use super::{Lcp, LcpError, LcpSolution, LcpSolver};
use crate::kernels;

const NONE: usize = usize::MAX;

/// Rounds of repair of a terminal basis that fails verification (see
/// `Work::finish_or_repair`); one usually suffices.
const REPAIR_ROUNDS: usize = 3;

/// How Lemke's method represents the basis inverse.
///
/// Both variants make the same pivot choices in exact arithmetic; they
/// differ in cost per pivot and in how round-off is controlled. Both are
/// followed by the same verification (see `docs/lcp.md`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum LemkeVariant {
    /// The explicit `n x n` basis inverse `B^-1`, updated by a rank-one
    /// (Gauss–Jordan) pivot: the classic tableau method, `O(n^2)` per pivot.
    Dense,
    /// The basis as identity columns (the basic `w_i`) plus the `m` columns
    /// of the basic `z_j` (and the artificial `z0`), with the explicit
    /// inverse of the `m x m` block `F = -A[R, S]` updated per pivot and a
    /// compact copy of `G = A[R^c, S]`: `O((n - m) m + m^2)` per pivot,
    /// periodically checked and refactorized.
    #[default]
    Basis,
}

/// Lemke's complementary pivoting method (scheme I, with an artificial
/// variable `z0` and a covering vector `d > 0`).
///
/// Options (builder style): the covering vector, the pivot limit (default
/// `max(1000, 50 n)`), the verification tolerance on the
/// [residual](super::residual) (default `1e-9`), the relative pivot and
/// degeneracy tolerances (both `1e-11` by default), the basis
/// representation ([`LemkeVariant`]) and whether failed runs are retried
/// ([`with_retry`](Self::with_retry)).
///
/// The solver keeps its workspace between calls; it allocates only when a
/// problem is larger than every problem it has solved before, or when a
/// basis representation runs for the first time (the other one is used
/// only on a retry; each holds one `n x n` array).
///
/// # The covering vector
/// The solver's own ([`with_covering_vector`](Self::with_covering_vector)),
/// else the problem's ([`Lcp::with_covering_vector`]; the frictional
/// contact LCP sets one in its natural length and force scales), else all
/// ones, as in the textbook method. All three are in the units of `q`.
/// Lemke's method terminates for any positive covering vector on the
/// problems of interest (P-matrices, copositive-plus), but on the
/// frictional contact LCP the choice matters: ones in physically
/// consistent units work, while ones after an arbitrary equilibration
/// often end on a ray.
///
/// # Scaling
/// Before pivoting, `A` is equilibrated with row and column factors
/// (`D1 A D2`, at most two sweeps of Ruiz's iteration, which bring the
/// largest entry of every row and column close to 1) and `q` is divided by
/// its largest entry. Every
/// tolerance compares quantities of the same units, so none depends on the
/// scaling of the problem; multiplying `(A, q)` by any `s > 0` does not
/// change the pivot sequence.
///
/// # Verification and repair
/// Every result is verified with the [residual](super::residual) before it
/// is returned. The pivoting tolerances are relative to the quantities of
/// each pivot, the residual to the terms of each row at the solution, so a
/// row whose whole content is below the resolution of the path (a
/// round-off entry of `q`) can end with the wrong member of its pair in
/// the basis. A terminal basis that fails verification is therefore
/// repaired first: Lemke's method continues from it, with `z0` entering
/// only the rows of its negative basic values (recomputed from a fresh
/// factorization), and the result is verified again; on a ray, the two
/// complementary bases next to its start are tried the same way. Only then
/// do the retries run (`docs/lcp.md` has the details).
pub struct Lemke {
    covering: Option<Vec<f64>>,
    pivot_limit: Option<usize>,
    tolerance: f64,
    pivot_tolerance: f64,
    degeneracy_tolerance: f64,
    variant: LemkeVariant,
    retry: bool,
    warm_pivoting: bool,
    work: Work,
}

impl Default for Lemke {
    fn default() -> Self {
        Lemke {
            covering: None,
            pivot_limit: None,
            tolerance: 1e-9,
            pivot_tolerance: 1e-11,
            degeneracy_tolerance: 1e-11,
            variant: LemkeVariant::default(),
            retry: true,
            warm_pivoting: true,
            work: Work::default(),
        }
    }
}

impl fmt::Debug for Lemke {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Lemke")
            .field("covering", &self.covering.as_ref().map(Vec::len))
            .field("pivot_limit", &self.pivot_limit)
            .field("tolerance", &self.tolerance)
            .field("pivot_tolerance", &self.pivot_tolerance)
            .field("degeneracy_tolerance", &self.degeneracy_tolerance)
            .field("variant", &self.variant)
            .field("retry", &self.retry)
            .field("warm_pivoting", &self.warm_pivoting)
            .finish_non_exhaustive()
    }
}

fn check_tolerance(name: &str, tol: f64) -> Result<f64, LcpError> {
    if tol.is_finite() && tol > 0.0 && tol < 1.0 {
        Ok(tol)
    } else {
        Err(LcpError::InvalidParameter {
            reason: format!("{name} must be in (0, 1), got {tol}"),
        })
    }
}

impl Lemke {
    /// A solver with the default options.
    pub fn new() -> Self {
        Self::default()
    }

    /// Use the covering vector `d` (in the units of `q`; every entry finite
    /// and positive; its length must match the problems solved).
    ///
    /// # Errors
    /// [`LcpError::InvalidParameter`] if an entry is not finite and positive.
    pub fn with_covering_vector(mut self, d: Vec<f64>) -> Result<Self, LcpError> {
        if let Some(i) = d.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(LcpError::InvalidParameter {
                reason: format!(
                    "covering vector entries must be finite and positive, d[{i}] = {}",
                    d[i]
                ),
            });
        }
        self.covering = Some(d);
        Ok(self)
    }

    /// Use the default covering vector (all ones in the equilibrated problem).
    pub fn with_default_covering(mut self) -> Self {
        self.covering = None;
        self
    }

    /// Stop with [`LcpError::PivotLimit`] after `limit` pivots (`None`: the
    /// default `max(1000, 50 n)`).
    pub fn with_pivot_limit(mut self, limit: Option<usize>) -> Self {
        self.pivot_limit = limit;
        self
    }

    /// The largest [residual](super::residual) accepted as a solution
    /// (default `1e-9`).
    ///
    /// # Errors
    /// [`LcpError::InvalidParameter`] unless `0 < tol < 1`.
    pub fn with_tolerance(mut self, tol: f64) -> Result<Self, LcpError> {
        self.tolerance = check_tolerance("tolerance", tol)?;
        Ok(self)
    }

    /// An entry `d_i` of the entering column takes part in the ratio test
    /// only if `d_i > tol * sum_k |terms of d_i|` (the magnitudes of the
    /// products that were added up to compute `d_i`; default `1e-11`).
    ///
    /// # Errors
    /// [`LcpError::InvalidParameter`] unless `0 < tol < 1`.
    pub fn with_pivot_tolerance(mut self, tol: f64) -> Result<Self, LcpError> {
        self.pivot_tolerance = check_tolerance("pivot tolerance", tol)?;
        Ok(self)
    }

    /// Rows whose ratio `x_i / d_i` is within a relative `tol` of the
    /// minimum tie in the ratio test and are separated by the
    /// lexicographic rule (default `1e-11`); the tied rows that do not
    /// leave are set to exactly zero, so the degeneracy stays exact.
    ///
    /// # Errors
    /// [`LcpError::InvalidParameter`] unless `0 < tol < 1`.
    pub fn with_degeneracy_tolerance(mut self, tol: f64) -> Result<Self, LcpError> {
        self.degeneracy_tolerance = check_tolerance("degeneracy tolerance", tol)?;
        Ok(self)
    }

    /// Choose the basis representation (default [`LemkeVariant::Basis`]).
    pub fn with_variant(mut self, variant: LemkeVariant) -> Self {
        self.variant = variant;
        self
    }

    /// Whether a failed run (a ray, a numerically singular basis or a
    /// result that fails verification) is retried with the other basis
    /// representation and then, unless the solver has its own covering
    /// vector, with both representations and all ones in the equilibrated
    /// problem (default `true`).
    /// The reported pivot count is the total over all runs.
    pub fn with_retry(mut self, retry: bool) -> Self {
        self.retry = retry;
        self
    }

    /// On a warm start whose previous basis does not solve the new problem,
    /// pivot from that basis (with the covering vector `d = B 1`, which
    /// makes `B^-1 d = 1`) before falling back to a cold start (default
    /// `true`). With `false` the solver starts cold at once. A result of
    /// such pivoting is verified like any other and reported with
    /// [`warm_started`](LcpSolution::warm_started) `true` and its pivots.
    pub fn with_warm_pivoting(mut self, warm_pivoting: bool) -> Self {
        self.warm_pivoting = warm_pivoting;
        self
    }

    /// The covering vector, if one was set (`None`: the default).
    pub fn covering_vector(&self) -> Option<&[f64]> {
        self.covering.as_deref()
    }

    /// The pivot limit for a problem of dimension `n`.
    pub fn pivot_limit(&self, n: usize) -> usize {
        self.pivot_limit
            .unwrap_or_else(|| 1000usize.max(n.saturating_mul(50)))
    }

    /// The verification tolerance.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The basis representation.
    pub fn variant(&self) -> LemkeVariant {
        self.variant
    }
}

impl LcpSolver for Lemke {
    fn reserve(&mut self, dim: usize) {
        // Sets the workspace's current dimension too; every solve sets it
        // again before use.
        self.work.reserve(dim);
    }

    fn name(&self) -> &'static str {
        "lemke"
    }

    fn solve_into(
        &mut self,
        lcp: &Lcp,
        solution: &mut LcpSolution,
        warm_start: bool,
    ) -> Result<(), LcpError> {
        let n = lcp.dim();
        if let Some(c) = &self.covering {
            if c.len() != n {
                return Err(LcpError::InvalidProblem {
                    reason: format!(
                        "the covering vector has length {} but the problem has dimension {n}",
                        c.len()
                    ),
                });
            }
        }
        let limit = self.pivot_limit(n);
        let w = &mut self.work;
        w.reserve(n);
        let q = lcp.q();
        // q >= 0: z = 0 solves the problem, no pivot.
        if (0..n).all(|i| q[i] >= 0.0) {
            w.z[..n].fill(0.0);
            w.basic[..n].fill(false);
            compute_w(lcp.matrix(), q, &w.z[..n], &mut w.w[..n]);
            let r = w.res.residual(lcp.matrix(), q, &w.z[..n], &w.w[..n]);
            w.write(solution, n, 0, r, false);
            return Ok(());
        }
        w.scale(lcp, self.covering.as_deref());
        let tol = self.tolerance;
        let opts = Options {
            limit,
            piv_tol: self.pivot_tolerance,
            tie_tol: self.degeneracy_tolerance,
        };
        let mut total = 0usize;
        if warm_start && solution.dim() == n {
            // The previous basis: one factorization, and done if it solves
            // the new problem.
            w.sset.clear();
            w.sset.extend((0..n).filter(|&j| solution.basic[j]));
            if let Ok(r) = w.polish(lcp, tol) {
                w.write(solution, n, 0, r, true);
                return Ok(());
            }
            // Otherwise pivot from it (then, if that fails, start cold).
            if self.warm_pivoting {
                w.sset.clear();
                w.sset.extend((0..n).filter(|&j| solution.basic[j]));
                let outcome = w.run_basis_warm(&opts, WarmCover::All);
                total = outcome.pivots();
                if let Outcome::Solved { pivots } = outcome {
                    if let Ok(r) = w.finish_or_repair(lcp, tol, &opts, pivots, &mut total) {
                        w.write(solution, n, total, r, true);
                        return Ok(());
                    }
                }
            }
        }
        // Attempts: the configured variant; on failure (a ray, a singular
        // basis or an unverified end, which for a solvable problem can only
        // come from round-off or from the covering vector) the other basis
        // representation; then, unless the solver has its own covering
        // vector, both again with the unit-free covering vector of ones in
        // the equilibrated problem. An attempt that ends in a basis that
        // fails verification first repairs it (`finish_or_repair`); one
        // that ends on a ray first tries the bases next to the ray's start
        // (`finish_at_ray`).
        let other = match self.variant {
            LemkeVariant::Dense => LemkeVariant::Basis,
            LemkeVariant::Basis => LemkeVariant::Dense,
        };
        let attempts: &[(LemkeVariant, bool)] = if !self.retry {
            &[(self.variant, false)]
        } else if self.covering.is_none() {
            &[
                (self.variant, false),
                (other, false),
                (self.variant, true),
                (other, true),
            ]
        } else {
            &[(self.variant, false), (other, false)]
        };
        let mut first_err: Option<LcpError> = None;
        for &(variant, fallback_cover) in attempts {
            // (Warm pivoting and the repair of a terminal basis replace the
            // covering vector: set it for every attempt.)
            if fallback_cover {
                w.cover_equilibrated_ones();
            } else {
                w.set_cover(lcp, self.covering.as_deref());
            }
            let outcome = match variant {
                LemkeVariant::Dense => w.run_dense(&opts),
                LemkeVariant::Basis => w.run_basis(&opts),
            };
            let err = match outcome {
                Outcome::Solved { pivots } => {
                    total += pivots;
                    match w.finish_or_repair(lcp, tol, &opts, pivots, &mut total) {
                        Ok(r) => {
                            w.write(solution, n, total, r, false);
                            return Ok(());
                        }
                        Err(e) => e,
                    }
                }
                Outcome::Ray { pivots } => {
                    total += pivots;
                    if pivots > 0 {
                        if let Ok(r) = w.finish_at_ray(lcp, tol, &opts, pivots, &mut total) {
                            w.write(solution, n, total, r, false);
                            return Ok(());
                        }
                    }
                    LcpError::RayTermination { pivots: total }
                }
                // The pivot limit is final: retrying would exceed it.
                Outcome::Limit { pivots } => {
                    total += pivots;
                    let residual = w.unpolished_residual(lcp);
                    return Err(LcpError::PivotLimit {
                        pivots: total,
                        residual,
                    });
                }
                Outcome::Singular { pivots } => {
                    total += pivots;
                    LcpError::Unverified {
                        residual: w.unpolished_residual(lcp),
                        tolerance: tol,
                        detail: format!(
                            "the basis became numerically singular after {pivots} pivots"
                        ),
                    }
                }
            };
            // Report the first failure, with the total pivot count for rays.
            first_err = Some(match (first_err, err) {
                (None, e) => e,
                (Some(LcpError::RayTermination { .. }), LcpError::RayTermination { pivots }) => {
                    LcpError::RayTermination { pivots }
                }
                (Some(e), _) => e,
            });
        }
        Err(first_err.expect("at least one attempt"))
    }
}

/// The covering vector of a run from a given basis `B`
/// ([`Work::run_basis_warm`]).
#[derive(Clone, Copy, PartialEq, Eq)]
enum WarmCover {
    /// `d = B 1`: every basic value is lifted by `z0` (the warm start).
    All,
    /// `d = B e_V`: only the negative basic values `V` are (the repair).
    Negative,
}

#[derive(Clone, Copy)]
struct Options {
    limit: usize,
    piv_tol: f64,
    tie_tol: f64,
}

enum Outcome {
    Solved { pivots: usize },
    Ray { pivots: usize },
    Limit { pivots: usize },
    Singular { pivots: usize },
}

impl Outcome {
    fn pivots(&self) -> usize {
        match *self {
            Outcome::Solved { pivots }
            | Outcome::Ray { pivots }
            | Outcome::Limit { pivots }
            | Outcome::Singular { pivots } => pivots,
        }
    }
}

/// At most this many rank-one updates of the basis inverse before a warm
/// start computes it afresh from a factorization.
const FINV_UPDATE_LIMIT: usize = 64;

/// The solver's workspace. Vectors grow to the largest dimension seen.
#[derive(Default)]
struct Work {
    n: usize,
    cap: usize,
    /// Equilibrated `A` (column-major, leading dimension `n`).
    a: Vec<f64>,
    /// Equilibrated, normalised `q`.
    q: Vec<f64>,
    /// After a ray: the pair whose two members are both nonbasic (the
    /// entering variable's), or `n` for the first pivot.
    ray_pair: usize,
    /// Equilibrated covering vector (the column of `z0` is `-cover`).
    cover: Vec<f64>,
    /// Row and column factors: `a = diag(rs) A diag(cs)`, `q = diag(rs) q / sigma`.
    rs: Vec<f64>,
    cs: Vec<f64>,
    sigma: f64,
    /// Entering column (dense: by basis row; basis: by `w` row).
    d: Vec<f64>,
    /// Sums of the magnitudes of the terms of `d` (round-off scale).
    dabs: Vec<f64>,
    acc: Vec<f64>,
    /// Basic values (dense: by basis row; basis: the basic `w_i` by row).
    x: Vec<f64>,
    // dense variant
    binv: Vec<f64>,
    head: Vec<usize>,
    // basis variant
    finv: Vec<f64>,
    xs: Vec<f64>,
    ds: Vec<f64>,
    dsabs: Vec<f64>,
    ar: Vec<f64>,
    g: Vec<f64>,
    slist: Vec<usize>,
    rlist: Vec<usize>,
    pos_r: Vec<usize>,
    pos_s: Vec<usize>,
    m: usize,
    /// `G = A[R^c, S]` compact (column-major, leading dimension `n`): the
    /// rows of the basic `w` (`gl`, positions `pos_g`, `nw` of them) and
    /// the columns of the basic z in the order of `slist`. The entering
    /// column is needed on these rows only.
    gmat: Vec<f64>,
    gl: Vec<usize>,
    pos_g: Vec<usize>,
    nw: usize,
    // ratio test
    tied: Vec<(usize, f64)>,
    lexbuf: Vec<(usize, f64)>,
    lexval: Vec<f64>,
    // verification
    lu: DenseLu,
    /// The problem (matrix version and dimension) whose equilibrated `A`,
    /// `rs` and `cs` are in `a`: while it is the problem being solved only
    /// `q` is rescaled.
    scaled: Option<(u64, usize)>,
    /// The basis whose block `lu` holds (factored by `polish`), with the
    /// matrix version: a warm start from the same basis of the same matrix
    /// reuses the factor. Reset by anything else that factors into `lu`.
    polished: Option<u64>,
    polished_basis: Vec<usize>,
    /// Whether `finv` is the inverse of the basis variant's `F` for the
    /// current `rlist`, `slist` (kept through every pivot; not by the dense
    /// variant).
    basis_inverse_current: bool,
    /// Rank-one updates of `finv` since it was last computed from a
    /// factorization (a warm start re-factors beyond `FINV_UPDATE_LIMIT`).
    finv_updates: usize,
    sset: Vec<usize>,
    sbackup: Vec<usize>,
    sval: Vec<f64>,
    rhs: Vec<f64>,
    corr: Vec<f64>,
    z: Vec<f64>,
    w: Vec<f64>,
    basic: Vec<bool>,
    res: ResidualWork,
}

/// Sweeps of Ruiz's equilibration at most, and the tolerance (on
/// `|ln factor|`) that ends it earlier. A few sweeps remove gross scaling
/// (measured: more sweeps change neither robustness nor pivot counts,
/// but cost `2 n^2` each).
const RUIZ_SWEEPS: usize = 2;
const RUIZ_TOL: f64 = 0.1;

/// Grow a square workspace to `cap x cap` (never shrinks).
fn grow_square(v: &mut Vec<f64>, cap: usize) {
    if v.len() < cap * cap {
        v.resize(cap * cap, 0.0);
    }
}

impl Work {
    fn reserve(&mut self, n: usize) {
        self.n = n;
        if n <= self.cap && self.cap > 0 {
            return;
        }
        let cap = n.max(self.cap);
        self.cap = cap;
        let nn = cap * cap;
        // The inverse of the variant in use is grown when it first runs
        // (`grow_square`), so that only one n x n inverse is held.
        self.a.resize(nn, 0.0);
        for v in [
            &mut self.q,
            &mut self.cover,
            &mut self.rs,
            &mut self.cs,
            &mut self.d,
            &mut self.dabs,
            &mut self.acc,
            &mut self.x,
            &mut self.xs,
            &mut self.ds,
            &mut self.dsabs,
            &mut self.ar,
            &mut self.g,
            &mut self.sval,
            &mut self.rhs,
            &mut self.corr,
            &mut self.z,
            &mut self.w,
        ] {
            v.resize(cap + 1, 0.0);
        }
        for v in [
            &mut self.head,
            &mut self.slist,
            &mut self.rlist,
            &mut self.pos_r,
            &mut self.pos_s,
            &mut self.sset,
            &mut self.sbackup,
            &mut self.gl,
            &mut self.pos_g,
        ] {
            v.resize(cap + 1, 0);
        }
        self.sset.clear();
        self.sbackup.clear();
        // Room for any basis, so that remembering one never allocates.
        self.polished = None;
        self.polished_basis.clear();
        self.polished_basis.reserve(cap + 1);
        self.basic.resize(cap + 1, false);
        self.tied.reserve(cap + 1);
        self.lexbuf.reserve(cap + 1);
        self.lexval.reserve(cap + 1);
        self.lu.reserve(cap);
        self.res.reserve(cap);
    }

    /// Copy and equilibrate the problem.
    fn scale(&mut self, lcp: &Lcp, covering: Option<&[f64]>) {
        let n = self.n;
        if self.scaled == Some((lcp.matrix_version, n)) {
            // The same matrix as last time: its equilibration stands, and
            // so does `finv`, the inverse of the last basis.
            self.scale_q(lcp, covering);
            return;
        }
        // Another matrix: `finv` belongs to the previous one.
        self.basis_inverse_current = false;
        self.scaled = None;
        self.polished = None;
        let am = lcp.matrix();
        let (rs, cs) = (&mut self.rs[..n], &mut self.cs[..n]);
        rs.fill(1.0);
        cs.fill(1.0);
        let (rm, cm, fr) = (&mut self.d[..n], &mut self.acc[..n], &mut self.dabs[..n]);
        // Copy A and take its row and column maxima in one pass.
        rm.fill(0.0);
        for j in 0..n {
            let dst = &mut self.a[j * n..(j + 1) * n];
            match am.col(j).try_as_col_major() {
                Some(src) => dst.copy_from_slice(src.as_slice()),
                None => {
                    let src = am.col(j);
                    for (i, v) in dst.iter_mut().enumerate() {
                        *v = src[i];
                    }
                }
            }
            let mut c: f64 = 0.0;
            for (v, r) in dst.iter().zip(rm.iter_mut()) {
                let x = v.abs();
                c = kernels::fmax(c, x);
                *r = kernels::fmax(*r, x);
            }
            cm[j] = c;
        }
        // Ruiz's iteration with exact (unrounded) factors; each sweep
        // applies the factors and takes the new maxima in one pass.
        for _ in 0..RUIZ_SWEEPS {
            let mut worst: f64 = 0.0;
            for (f, r) in fr.iter_mut().zip(rm.iter()) {
                *f = if *r > 0.0 { 1.0 / r.sqrt() } else { 1.0 };
                worst = worst.max(f.ln().abs());
            }
            for c in cm.iter_mut() {
                *c = if *c > 0.0 { 1.0 / c.sqrt() } else { 1.0 };
                worst = worst.max(c.ln().abs());
            }
            if worst < RUIZ_TOL {
                break;
            }
            rm.fill(0.0);
            for j in 0..n {
                let col = &mut self.a[j * n..(j + 1) * n];
                let fc = cm[j];
                let mut c: f64 = 0.0;
                for ((v, f), r) in col.iter_mut().zip(fr.iter()).zip(rm.iter_mut()) {
                    *v *= f * fc;
                    let x = v.abs();
                    c = kernels::fmax(c, x);
                    *r = kernels::fmax(*r, x);
                }
                cs[j] *= fc;
                cm[j] = c;
            }
            for (r, f) in rs.iter_mut().zip(fr.iter()) {
                *r *= f;
            }
        }
        self.scaled = Some((lcp.matrix_version, n));
        self.scale_q(lcp, covering);
    }

    /// `q` in the equilibrated problem, normalised, and the covering vector.
    fn scale_q(&mut self, lcp: &Lcp, covering: Option<&[f64]>) {
        let n = self.n;
        let rs = &self.rs[..n];
        let q = lcp.q();
        let mut qmax: f64 = 0.0;
        for i in 0..n {
            self.q[i] = rs[i] * q[i];
            qmax = qmax.max(self.q[i].abs());
        }
        self.sigma = if qmax > 0.0 { qmax } else { 1.0 };
        for v in &mut self.q[..n] {
            *v /= self.sigma;
        }
        self.set_cover(lcp, covering);
    }

    /// The covering vector: the solver's, else the problem's, else all ones
    /// in the original units (equilibrated like `q`).
    fn set_cover(&mut self, lcp: &Lcp, covering: Option<&[f64]>) {
        let n = self.n;
        match covering.or(lcp.covering_vector()) {
            Some(c) => {
                for i in 0..n {
                    self.cover[i] = self.rs[i] * c[i] / self.sigma;
                }
            }
            None => {
                for i in 0..n {
                    self.cover[i] = self.rs[i] / self.sigma;
                }
            }
        }
    }

    /// Replace the covering vector by all ones in the equilibrated problem
    /// (the unit-free fallback).
    fn cover_equilibrated_ones(&mut self) {
        self.cover[..self.n].fill(1.0);
    }

    /// Column `j` of the equilibrated matrix, or the covering vector for
    /// `j == n` (the columns of the constraint matrix are the negatives).
    #[inline]
    fn col(&self, j: usize) -> &[f64] {
        let n = self.n;
        if j < n {
            &self.a[j * n..(j + 1) * n]
        } else {
            &self.cover[..n]
        }
    }

    fn write(&self, sol: &mut LcpSolution, n: usize, pivots: usize, residual: f64, warm: bool) {
        sol.resize(n);
        sol.z.copy_from_slice(&self.z[..n]);
        sol.w.copy_from_slice(&self.w[..n]);
        sol.basic.copy_from_slice(&self.basic[..n]);
        sol.pivots = pivots;
        sol.iterations = 0;
        sol.residual = residual;
        sol.warm_started = warm;
    }

    /// The ratio test. Candidates are `(key, x, d, dabs)` where `dabs` is
    /// the sum of the magnitudes of the terms that were added up to give
    /// `d` (so `d` is round-off when `|d|` is tiny compared with `dabs`);
    /// with `first` (the entering of `z0`) every row is a candidate with
    /// `-d > 0` and `x` may be negative. Fills `self.tied` with the keys (and
    /// `|d|`) of the rows that attain the minimum ratio within a relative
    /// tolerance; returns `false` on ray termination. Both tests compare
    /// quantities of the same units, so they do not depend on scaling.
    fn ratio_test<I>(tied: &mut Vec<(usize, f64)>, cands: I, first: bool, o: &Options) -> bool
    where
        I: Iterator<Item = (usize, f64, f64, f64)> + Clone,
    {
        let s = if first { -1.0 } else { 1.0 };
        let xv = |x: f64| if first { x } else { x.max(0.0) };
        let mut rmin = f64::INFINITY;
        for (_, x, d, dabs) in cands.clone() {
            let sd = s * d;
            if sd > o.piv_tol * dabs {
                let r = xv(x) / sd;
                if r < rmin {
                    rmin = r;
                }
            }
        }
        tied.clear();
        if !rmin.is_finite() {
            return false;
        }
        let cut = rmin + o.tie_tol * rmin.abs();
        for (k, x, d, dabs) in cands {
            let sd = s * d;
            if sd > o.piv_tol * dabs && xv(x) / sd <= cut {
                tied.push((k, sd));
            }
        }
        true
    }

    /// The lexicographic rule among the tied rows: the lexicographically
    /// smallest row of `B^-1 / d_i`, column by column. `unit(j)` returns
    /// `Some(key)` when column `j` of `B^-1` is the unit vector of the row
    /// `key` (a basic `w_j`: then that row is not the smallest and drops
    /// out); otherwise `colscale(j)` is computed once and `entry(key, j,
    /// colscale)` returns the entry of `B^-1` and the magnitude below which
    /// it is round-off. Entries that agree within `1e-10` of the largest
    /// magnitude in the column are equal.
    fn lex_rule(
        tied: &mut Vec<(usize, f64)>,
        vals: &mut Vec<f64>,
        n: usize,
        mut unit: impl FnMut(usize) -> Option<usize>,
        mut colscale: impl FnMut(usize) -> f64,
        mut entry: impl FnMut(usize, usize, f64) -> (f64, f64),
    ) -> usize {
        const LEX_TOL: f64 = 1e-10;
        for j in 0..n {
            if tied.len() <= 1 {
                break;
            }
            if let Some(key) = unit(j) {
                if let Some(p) = tied.iter().position(|t| t.0 == key) {
                    tied.swap_remove(p);
                }
                continue;
            }
            let cs = colscale(j);
            let mut vmin = f64::INFINITY;
            let mut scale: f64 = 0.0;
            vals.clear();
            for t in tied.iter() {
                let (v, mag) = entry(t.0, j, cs);
                let v = v / t.1;
                vals.push(v);
                vmin = vmin.min(v);
                scale = scale.max(mag / t.1);
            }
            if scale == 0.0 {
                continue;
            }
            let cut = vmin + LEX_TOL * scale;
            if !cut.is_finite() {
                // Non-finite entries (a basis gone bad; the verification
                // will reject the result): keep the candidates as they are.
                break;
            }
            let mut keep = 0;
            for k in 0..tied.len() {
                if vals[k] <= cut {
                    tied[keep] = tied[k];
                    keep += 1;
                }
            }
            tied.truncate(keep.max(1));
        }
        // Ties that survive every column (only through round-off): the
        // largest pivot is the most stable choice.
        let mut best = tied[0];
        for &t in tied.iter() {
            if t.1 > best.1 {
                best = t;
            }
        }
        best.0
    }

    // ------------------------------------------------------------------
    // Dense variant: explicit n x n basis inverse.

    fn run_dense(&mut self, o: &Options) -> Outcome {
        let n = self.n;
        self.basis_inverse_current = false;
        grow_square(&mut self.binv, self.cap);
        let z0 = 2 * n;
        let binv = &mut self.binv[..n * n];
        binv.fill(0.0);
        for i in 0..n {
            binv[i + i * n] = 1.0;
            self.head[i] = i;
            self.pos_r[i] = i;
            self.x[i] = self.q[i];
        }
        let mut entering = z0;
        let mut pivots = 0usize;
        loop {
            let first = pivots == 0;
            // d = B^-1 a_entering
            {
                let d = &mut self.d[..n];
                let dabs = &mut self.dabs[..n];
                if entering < n {
                    d.copy_from_slice(&self.binv[entering * n..(entering + 1) * n]);
                    for (da, di) in dabs.iter_mut().zip(d.iter()) {
                        *da = di.abs();
                    }
                } else {
                    d.fill(0.0);
                    dabs.fill(0.0);
                    let col = if entering == z0 {
                        &self.cover[..n]
                    } else {
                        &self.a[(entering - n) * n..(entering - n + 1) * n]
                    };
                    for (k, &ak) in col.iter().enumerate() {
                        if ak != 0.0 {
                            let bk = &self.binv[k * n..(k + 1) * n];
                            kernels::axpy_abs(d, dabs, bk, -ak, ak.abs());
                        }
                    }
                }
            }
            let cands = (0..n).map(|i| (i, self.x[i], self.d[i], self.dabs[i]));
            if !Self::ratio_test(&mut self.tied, cands, first, o) {
                self.collect_dense_current();
                self.ray_pair = if entering < n { entering } else { entering - n };
                return Outcome::Ray { pivots };
            }
            let r = if let Some(t) = self.tied.iter().find(|t| self.head[t.0] == z0) {
                t.0
            } else if self.tied.len() == 1 {
                self.tied[0].0
            } else {
                let (binv, posw) = (&self.binv, &self.pos_r);
                self.lexbuf.clear();
                self.lexbuf.extend_from_slice(&self.tied);
                Self::lex_rule(
                    &mut self.lexbuf,
                    &mut self.lexval,
                    n,
                    |j| (posw[j] != NONE).then(|| posw[j]),
                    |j| {
                        binv[j * n..(j + 1) * n]
                            .iter()
                            .fold(0.0f64, |m, v| m.max(v.abs()))
                    },
                    |row, j, cs| (binv[row + j * n], cs),
                )
            };
            let dr = self.d[r];
            let theta = self.x[r] / dr;
            kernels::axpy(&mut self.x[..n], &self.d[..n], -theta);
            // The other tied rows are degenerate now: make them exactly so.
            for t in &self.tied {
                self.x[t.0] = 0.0;
            }
            self.x[r] = theta;
            // Gauss–Jordan update of B^-1 on pivot row r.
            let d = &self.d[..n];
            for k in 0..n {
                let col = &mut self.binv[k * n..(k + 1) * n];
                let p = col[r];
                if p != 0.0 {
                    let p = p / dr;
                    kernels::axpy(col, d, -p);
                    col[r] = p;
                }
            }
            let leaving = self.head[r];
            self.head[r] = entering;
            if leaving < n {
                self.pos_r[leaving] = NONE;
            }
            if entering < n {
                self.pos_r[entering] = r;
            }
            pivots += 1;
            if leaving == z0 {
                // Collect the basic z for verification.
                self.sset.clear();
                for i in 0..n {
                    let h = self.head[i];
                    if h >= n && h < z0 {
                        self.sset.push(h - n);
                        self.sval[h - n] = self.x[i];
                    }
                }
                return Outcome::Solved { pivots };
            }
            if pivots >= o.limit {
                self.collect_dense_current();
                return Outcome::Limit { pivots };
            }
            entering = if leaving < n {
                leaving + n
            } else {
                leaving - n
            };
        }
    }

    fn collect_dense_current(&mut self) {
        let n = self.n;
        self.sset.clear();
        for i in 0..n {
            let h = self.head[i];
            if h >= n && h < 2 * n {
                self.sset.push(h - n);
                self.sval[h - n] = self.x[i];
            }
        }
    }

    // ------------------------------------------------------------------
    // Basis variant: identity columns plus an m x m inverse.

    fn run_basis(&mut self, o: &Options) -> Outcome {
        let n = self.n;
        grow_square(&mut self.finv, self.cap);
        grow_square(&mut self.gmat, self.cap);
        self.m = 0;
        for i in 0..n {
            self.pos_r[i] = NONE;
            self.x[i] = self.q[i];
            self.gl[i] = i;
            self.pos_g[i] = i;
        }
        self.nw = n;
        self.pos_s[..=n].fill(NONE);
        // F is empty: its inverse is current, and every pivot keeps it so.
        self.basis_inverse_current = true;
        self.finv_updates = 0;
        self.pivot_basis(o)
    }

    /// Start from the complementary basis of `sset` (a previous solution)
    /// with the covering vector `d = B 1`, so that `B^-1 d = 1` and
    /// `z0 = max_i(-x_i)` makes every basic value nonnegative: Lemke's
    /// method from there usually needs a few pivots where the cold start
    /// needs about `m`. `d` may have entries of any sign, so a ray proves
    /// nothing here (the caller then starts cold).
    ///
    /// With `cover` [`WarmCover::Negative`], `d = B e_V` instead, where `V`
    /// are the basic variables whose values (computed afresh) are negative:
    /// `z0` then enters only those rows, and the basic values that are
    /// right are left exactly as they are (the repair of a terminal basis,
    /// see [`finish_or_repair`](Self::finish_or_repair)).
    fn run_basis_warm(&mut self, o: &Options, cover: WarmCover) -> Outcome {
        let n = self.n;
        let m = self.sset.len();
        // `finv` already inverts this basis (the last one of the previous
        // solve of the same matrix, or the one just polished with it): keep
        // it and its order, unless many updates have worn its accuracy.
        let keep = self.basis_inverse_current
            && self.finv_updates <= FINV_UPDATE_LIMIT
            && m == self.m
            && self.slist[..m].iter().all(|&s| s - n < n)
            && self
                .sset
                .iter()
                .all(|&j| self.pos_s[j] != NONE && self.pos_r[j] != NONE);
        if !keep {
            grow_square(&mut self.finv, self.cap);
            self.pos_r[..n].fill(NONE);
            self.pos_s[..=n].fill(NONE);
            for k in 0..m {
                let j = self.sset[k];
                self.slist[k] = n + j;
                self.pos_s[j] = k;
                self.rlist[k] = j;
                self.pos_r[j] = k;
            }
        }
        self.m = m;
        grow_square(&mut self.gmat, self.cap);
        self.nw = 0;
        for i in 0..n {
            if self.pos_r[i] == NONE {
                self.gl[self.nw] = i;
                self.pos_g[i] = self.nw;
                self.nw += 1;
            } else {
                self.pos_g[i] = NONE;
            }
        }
        for k in 0..m {
            self.g_set_col(k, self.slist[k] - n);
        }
        // (The factorization does not involve the covering vector: `z0` is
        // not basic yet.)
        if keep {
            self.basic_values(false);
        } else {
            self.basis_inverse_current = false;
            if !self.refactor(false) {
                return Outcome::Singular { pivots: 0 };
            }
            self.basis_inverse_current = true;
        }
        // d = B u: the columns of B are e_i for a basic w_i and -A[:, j] for
        // a basic z_j; u = 1, or the indicator of the negative basic values.
        let all = cover == WarmCover::All;
        for i in 0..n {
            self.cover[i] = if self.pos_r[i] == NONE && (all || self.x[i] < 0.0) {
                1.0
            } else {
                0.0
            };
        }
        for k in 0..m {
            if all || self.xs[k] < 0.0 {
                let j = self.slist[k] - n;
                kernels::axpy(&mut self.cover[..n], &self.a[j * n..(j + 1) * n], -1.0);
            }
        }
        self.pivot_basis(o)
    }

    /// The pivoting loop of the basis variant from the current basis, with
    /// `z0` entering first.
    fn pivot_basis(&mut self, o: &Options) -> Outcome {
        const CHECK_EVERY: usize = 32;
        let n = self.n;
        let ld = n;
        let z0 = 2 * n;
        // A basis that is already feasible (possible on a warm start) is a
        // solution: nothing to pivot.
        let feasible = (0..n).all(|i| self.pos_r[i] != NONE || self.x[i] >= 0.0)
            && self.xs[..self.m].iter().all(|&v| v >= 0.0);
        if feasible {
            self.collect_basis_current();
            return Outcome::Solved { pivots: 0 };
        }
        let mut entering = z0;
        let mut pivots = 0usize;
        loop {
            let first = pivots == 0;
            let m = self.m;
            // Entering column: ds (basic z part) and d (basic w part).
            if entering < n {
                let p0 = self.pos_r[entering];
                self.ds[..m].copy_from_slice(&self.finv[p0 * ld..p0 * ld + m]);
                for k in 0..m {
                    self.dsabs[k] = self.ds[k].abs();
                }
            } else {
                let e = entering - n; // column index (n = z0)
                for p in 0..m {
                    self.ar[p] = -self.col(e)[self.rlist[p]];
                }
                let ds = &mut self.ds[..m];
                let dsabs = &mut self.dsabs[..m];
                ds.fill(0.0);
                dsabs.fill(0.0);
                for p in 0..m {
                    let ap = self.ar[p];
                    if ap != 0.0 {
                        let fcol = &self.finv[p * ld..p * ld + m];
                        kernels::axpy_abs(ds, dsabs, fcol, ap, ap.abs());
                    }
                }
            }
            {
                // The basic-w part on the rows of G only, then scattered to
                // d and dabs (indexed by row; rows in R are not used).
                let nw = self.nw;
                let acc = &mut self.acc[..nw];
                let accabs = &mut self.ar[..nw];
                acc.fill(0.0);
                accabs.fill(0.0);
                for k in 0..m {
                    let dk = self.ds[k];
                    if dk != 0.0 {
                        let gcol = &self.gmat[k * ld..k * ld + nw];
                        kernels::axpy_abs(acc, accabs, gcol, dk, self.dsabs[k]);
                    }
                }
                let (d, dabs, gl) = (&mut self.d[..n], &mut self.dabs[..n], &self.gl[..nw]);
                if entering < n {
                    for (pg, &i) in gl.iter().enumerate() {
                        d[i] = acc[pg];
                        dabs[i] = accabs[pg];
                    }
                } else {
                    let e = entering - n;
                    let col = if e < n {
                        &self.a[e * n..(e + 1) * n]
                    } else {
                        &self.cover[..n]
                    };
                    for (pg, &i) in gl.iter().enumerate() {
                        d[i] = acc[pg] - col[i];
                        dabs[i] = accabs[pg] + col[i].abs();
                    }
                }
            }
            // Ratio test over the basic w (key = row i) and basic z (key =
            // variable id).
            let ok = {
                let (x, d, gl) = (&self.x[..n], &self.d[..n], &self.gl[..self.nw]);
                let dabs = &self.dabs[..n];
                let (xs, ds, sl) = (&self.xs[..m], &self.ds[..m], &self.slist[..m]);
                let dsabs = &self.dsabs[..m];
                let cw = gl.iter().map(move |&i| (i, x[i], d[i], dabs[i]));
                let cz = (0..m).map(move |k| (sl[k], xs[k], ds[k], dsabs[k]));
                Self::ratio_test(&mut self.tied, cw.chain(cz), first, o)
            };
            if !ok {
                self.collect_basis_current();
                self.ray_pair = if entering < n { entering } else { entering - n };
                return Outcome::Ray { pivots };
            }
            let leaving = if self.tied.iter().any(|t| t.0 == z0) {
                z0
            } else if self.tied.len() == 1 {
                self.tied[0].0
            } else {
                let (pos_r, pos_s, sl) = (&self.pos_r, &self.pos_s, &self.slist[..m]);
                let (finv, a, cover) = (&self.finv, &self.a, &self.cover);
                self.lexbuf.clear();
                self.lexbuf.extend_from_slice(&self.tied);
                Self::lex_rule(
                    &mut self.lexbuf,
                    &mut self.lexval,
                    n,
                    |j| (pos_r[j] == NONE).then_some(j),
                    |j| {
                        let p = pos_r[j];
                        finv[p * ld..p * ld + m]
                            .iter()
                            .fold(0.0f64, |mx, v| mx.max(v.abs()))
                    },
                    |key, j, cs| {
                        let p = pos_r[j];
                        if key >= n {
                            (finv[pos_s[key - n] + p * ld], cs)
                        } else {
                            let (mut s, mut mag) = (0.0, 0.0);
                            for (k, &v) in sl.iter().enumerate() {
                                let c = v - n;
                                let aik = if c < n { a[key + c * n] } else { cover[key] };
                                let t = aik * finv[k + p * ld];
                                s += t;
                                mag += t.abs();
                            }
                            (s, mag)
                        }
                    },
                )
            };
            // Step.
            let (lx, ld_) = if leaving >= n {
                let k0 = self.pos_s[leaving - n];
                (self.xs[k0], self.ds[k0])
            } else {
                (self.x[leaving], self.d[leaving])
            };
            let theta = lx / ld_;
            for &i in &self.gl[..self.nw] {
                self.x[i] -= theta * self.d[i];
            }
            kernels::axpy(&mut self.xs[..m], &self.ds[..m], -theta);
            // The other tied rows are degenerate now: make them exactly so.
            for t in &self.tied {
                if t.0 >= n {
                    self.xs[self.pos_s[t.0 - n]] = 0.0;
                } else {
                    self.x[t.0] = 0.0;
                }
            }
            match (entering >= n, leaving >= n) {
                (true, false) => self.grow(entering, leaving, theta),
                (true, true) => self.replace_col(entering, leaving, theta),
                (false, true) => self.shrink(entering, leaving, theta),
                (false, false) => self.replace_row(entering, leaving, theta),
            }
            pivots += 1;
            if leaving == z0 {
                self.sset.clear();
                for k in 0..self.m {
                    let j = self.slist[k] - n;
                    self.sset.push(j);
                    self.sval[j] = self.xs[k];
                }
                return Outcome::Solved { pivots };
            }
            if pivots >= o.limit {
                self.collect_basis_current();
                return Outcome::Limit { pivots };
            }
            if pivots % CHECK_EVERY == 0 && self.basis_drift() > 1e-10 && !self.refactor(true) {
                self.collect_basis_current();
                return Outcome::Singular { pivots };
            }
            entering = if leaving < n {
                leaving + n
            } else {
                leaving - n
            };
        }
    }

    fn collect_basis_current(&mut self) {
        let n = self.n;
        self.sset.clear();
        for k in 0..self.m {
            let j = self.slist[k] - n;
            if j < n {
                self.sset.push(j);
                self.sval[j] = self.xs[k];
            }
        }
    }

    /// `g = -C[i, S]`: row `i` of the columns of the basic z (so that
    /// `y = C[i, S] F^-1` has entries `-g . F^-1[:, p]`).
    fn gather_row(&mut self, i: usize) {
        let (n, m) = (self.n, self.m);
        for k in 0..m {
            let c = self.slist[k] - n;
            self.g[k] = if c < n {
                self.a[i + c * n]
            } else {
                self.cover[i]
            };
        }
    }

    /// `G[:, k] = A[rows of G, c]` (`c = n`: the covering vector).
    fn g_set_col(&mut self, k: usize, c: usize) {
        let (n, ld, nw) = (self.n, self.n, self.nw);
        let col = if c < n {
            &self.a[c * n..(c + 1) * n]
        } else {
            &self.cover[..n]
        };
        let gcol = &mut self.gmat[k * ld..k * ld + nw];
        for (g, &i) in gcol.iter_mut().zip(&self.gl[..nw]) {
            *g = col[i];
        }
    }

    /// Row `i` leaves G (its `w` leaves the basis); `ncols` columns.
    fn g_remove_row(&mut self, i: usize, ncols: usize) {
        let ld = self.n;
        let pi = self.pos_g[i];
        let last = self.nw - 1;
        if pi != last {
            for k in 0..ncols {
                self.gmat[pi + k * ld] = self.gmat[last + k * ld];
            }
            self.gl[pi] = self.gl[last];
            self.pos_g[self.gl[pi]] = pi;
        }
        self.pos_g[i] = NONE;
        self.nw = last;
    }

    /// Write row `j` of A (on the columns of `slist[..ncols]`) into row
    /// position `pg` of G.
    fn g_write_row(&mut self, pg: usize, j: usize, ncols: usize) {
        let (n, ld) = (self.n, self.n);
        for k in 0..ncols {
            let c = self.slist[k] - n;
            self.gmat[pg + k * ld] = if c < n {
                self.a[j + c * n]
            } else {
                self.cover[j]
            };
        }
        self.gl[pg] = j;
        self.pos_g[j] = pg;
    }

    /// z-type `e` enters, `w_i` leaves: border the inverse. One pass over
    /// `F^-1`: for each column, `y_p = C[i, S] F^-1[:, p]` and the update.
    fn grow(&mut self, e: usize, i: usize, theta: f64) {
        self.finv_updates += 1;
        let (n, m, ld) = (self.n, self.m, self.n);
        self.gather_row(i);
        let delta = self.d[i];
        let (g, ds) = (&self.g[..m], &self.ds[..m]);
        for p in 0..m {
            let fcol = &mut self.finv[p * ld..p * ld + m + 1];
            let y = -kernels::dot(&fcol[..m], g);
            let coef = y / delta;
            if coef != 0.0 {
                kernels::axpy(&mut fcol[..m], ds, coef);
            }
            fcol[m] = -coef;
        }
        for k in 0..m {
            self.finv[k + m * ld] = -self.ds[k] / delta;
        }
        self.finv[m + m * ld] = 1.0 / delta;
        self.slist[m] = e;
        self.pos_s[e - n] = m;
        self.rlist[m] = i;
        self.pos_r[i] = m;
        self.xs[m] = theta;
        self.m = m + 1;
        self.g_set_col(m, e - n);
        self.g_remove_row(i, m + 1);
    }

    /// z-type `e` enters, z-type `l` leaves: replace a column of F.
    fn replace_col(&mut self, e: usize, l: usize, theta: f64) {
        self.finv_updates += 1;
        let (n, m, ld) = (self.n, self.m, self.n);
        let k0 = self.pos_s[l - n];
        let delta = self.ds[k0];
        for p in 0..m {
            let fcol = &mut self.finv[p * ld..p * ld + m];
            let t = fcol[k0];
            if t != 0.0 {
                let t = t / delta;
                kernels::axpy(fcol, &self.ds[..m], -t);
                fcol[k0] = t;
            }
        }
        self.pos_s[l - n] = NONE;
        self.slist[k0] = e;
        self.pos_s[e - n] = k0;
        self.xs[k0] = theta;
        self.g_set_col(k0, e - n);
    }

    /// `w_j` enters, z-type `l` leaves: remove a row and a column of F.
    fn shrink(&mut self, j: usize, l: usize, theta: f64) {
        self.finv_updates += 1;
        let (n, m, ld) = (self.n, self.m, self.n);
        let k0 = self.pos_s[l - n];
        let p0 = self.pos_r[j];
        let delta = self.ds[k0];
        for p in 0..m {
            if p == p0 {
                continue;
            }
            let fcol = &mut self.finv[p * ld..p * ld + m];
            let t = fcol[k0];
            if t != 0.0 {
                let t = t / delta;
                kernels::axpy(fcol, &self.ds[..m], -t);
                fcol[k0] = t; // junk row k0, overwritten below
            }
        }
        let last = m - 1;
        if p0 != last {
            for k in 0..m {
                self.finv[k + p0 * ld] = self.finv[k + last * ld];
            }
            self.rlist[p0] = self.rlist[last];
            self.pos_r[self.rlist[p0]] = p0;
        }
        if k0 != last {
            for p in 0..last {
                self.finv[k0 + p * ld] = self.finv[last + p * ld];
            }
            self.slist[k0] = self.slist[last];
            self.pos_s[self.slist[k0] - n] = k0;
            self.xs[k0] = self.xs[last];
            let nw = self.nw;
            self.gmat.copy_within(last * ld..last * ld + nw, k0 * ld);
        }
        self.pos_r[j] = NONE;
        self.pos_s[l - n] = NONE;
        self.x[j] = theta;
        self.m = last;
        let pg = self.nw;
        self.nw += 1;
        self.g_write_row(pg, j, last);
    }

    /// `w_j` enters, `w_i` leaves: replace a row of F (one pass over
    /// `F^-1` after the pivot column).
    fn replace_row(&mut self, j: usize, i: usize, theta: f64) {
        self.finv_updates += 1;
        let (m, ld) = (self.m, self.n);
        let p0 = self.pos_r[j];
        self.gather_row(i);
        let (g, u) = (&self.g[..m], &self.ds[..m]);
        // u = F^-1[:, p0] (the entering column), y_p0 = -g . u = -d_i.
        let yp0 = -kernels::dot(u, g);
        for p in 0..m {
            if p == p0 {
                continue;
            }
            let fcol = &mut self.finv[p * ld..p * ld + m];
            let y = -kernels::dot(fcol, g);
            let t = y / yp0;
            if t != 0.0 {
                kernels::axpy(fcol, u, -t);
            }
        }
        for k in 0..m {
            self.finv[k + p0 * ld] = self.ds[k] / yp0;
        }
        self.rlist[p0] = i;
        self.pos_r[i] = p0;
        self.pos_r[j] = NONE;
        self.x[j] = theta;
        let pg = self.pos_g[i];
        self.pos_g[i] = NONE;
        self.g_write_row(pg, j, m);
    }

    /// Largest relative residual of a row of `B x = q` for the current
    /// basic values (each row relative to the magnitudes of its terms).
    fn basis_drift(&mut self) -> f64 {
        let (n, m) = (self.n, self.m);
        let acc = &mut self.acc[..n];
        let mag = &mut self.dabs[..n];
        acc.fill(0.0);
        mag.fill(0.0);
        for k in 0..m {
            let xk = self.xs[k];
            if xk != 0.0 {
                let c = self.slist[k] - n;
                let col = if c < n {
                    &self.a[c * n..(c + 1) * n]
                } else {
                    &self.cover[..n]
                };
                for ((ai, mi), v) in acc.iter_mut().zip(mag.iter_mut()).zip(col) {
                    let t = v * xk;
                    *ai += t;
                    *mi += t.abs();
                }
            }
        }
        let mut err: f64 = 0.0;
        for i in 0..n {
            let xi = if self.pos_r[i] == NONE {
                self.x[i]
            } else {
                0.0
            };
            // B x = x_w - sum_k xs_k col_k
            let scale = self.q[i].abs() + xi.abs() + mag[i];
            let e = (self.q[i] - xi + acc[i]).abs();
            if e > 0.0 {
                err = err.max(e / scale);
            }
        }
        if err.is_finite() {
            err
        } else {
            f64::INFINITY
        }
    }

    /// Refactorize F from the problem data and recompute the basic values
    /// (with `keep_zeros`, exactly zero basic values stay exactly zero).
    fn refactor(&mut self, keep_zeros: bool) -> bool {
        // `lu` is about to hold another matrix than the polished basis.
        self.polished = None;
        self.finv_updates = 0;
        let (n, m, ld) = (self.n, self.m, self.n);
        let (a, cover, rl, sl) = (&self.a, &self.cover, &self.rlist, &self.slist);
        let factored = self.lu.factor_from(m, |p, k| {
            let c = sl[k] - n;
            -(if c < n {
                a[rl[p] + c * n]
            } else {
                cover[rl[p]]
            })
        });
        if factored.is_err() {
            return false;
        }
        self.lu.inverse_into(&mut self.finv, ld);
        self.basic_values(keep_zeros);
        true
    }

    /// The basic values from `finv`: `xs = F^-1 q_R` and the basic `w`.
    fn basic_values(&mut self, keep_zeros: bool) {
        let (n, m, ld) = (self.n, self.m, self.n);
        // xs = F^-1 q_R, x_i = q_i + sum_k xs_k col_k[i]. Basic values that
        // are exactly zero (degenerate) stay exactly zero, so that the
        // lexicographic rule keeps seeing the degeneracy.
        for k in 0..m {
            let mut s = 0.0;
            for p in 0..m {
                s += self.finv[k + p * ld] * self.q[self.rlist[p]];
            }
            if !keep_zeros || self.xs[k] != 0.0 {
                self.xs[k] = s;
            }
        }
        let acc = &mut self.acc[..n];
        acc.copy_from_slice(&self.q[..n]);
        for k in 0..m {
            let xk = self.xs[k];
            let c = self.slist[k] - n;
            let col = if c < n {
                &self.a[c * n..(c + 1) * n]
            } else {
                &self.cover[..n]
            };
            for (xi, v) in acc.iter_mut().zip(col) {
                *xi += v * xk;
            }
        }
        for i in 0..n {
            if self.pos_r[i] == NONE && (!keep_zeros || self.x[i] != 0.0) {
                self.x[i] = acc[i];
            }
        }
    }

    // ------------------------------------------------------------------
    // Verification.

    /// Unscale the equilibrated basic values `sval[sset]` into `z`, clamp
    /// negative round-off, and compute `w` and the residual.
    fn candidate(&mut self, lcp: &Lcp, from_sval: bool) -> f64 {
        let n = self.n;
        self.z[..n].fill(0.0);
        self.basic[..n].fill(false);
        for &j in &self.sset {
            let v = if from_sval {
                self.sval[j]
            } else {
                self.corr[j]
            };
            self.z[j] = (self.sigma * self.cs[j] * v).max(0.0);
            self.basic[j] = true;
        }
        compute_w(lcp.matrix(), lcp.q(), &self.z[..n], &mut self.w[..n]);
        self.res
            .residual(lcp.matrix(), lcp.q(), &self.z[..n], &self.w[..n])
    }

    /// Solve `A[S,S] z_S = -q_S` for the basic set `sset` from a fresh
    /// factorization (with one step of iterative refinement), and verify.
    fn polish(&mut self, lcp: &Lcp, tol: f64) -> Result<f64, f64> {
        let n = self.n;
        let m = self.sset.len();
        // A warm start from the basis polished last time, of the same
        // matrix (only q changed): its factor is still in `lu`.
        let reuse = self.polished == Some(lcp.matrix_version)
            && self.scaled == Some((lcp.matrix_version, n))
            && self.polished_basis == self.sset;
        if !reuse {
            // After pivoting, the inverse the pivots kept up to date gives
            // the same polished values for O(m^2) instead of a fresh O(m^3)
            // factorization, when iterative refinement converges with it and
            // the result verifies (otherwise the fresh factorization decides,
            // as it always did).
            if let Some(Ok(r)) = self.polish_with_basis_inverse(lcp, tol) {
                return Ok(r);
            }
            self.polished = None;
            let (a, ss) = (&self.a, &self.sset);
            if self.lu.factor_from(m, |p, k| a[ss[p] + ss[k] * n]).is_err() {
                return Err(f64::INFINITY);
            }
            self.polished = Some(lcp.matrix_version);
            self.polished_basis.clone_from(&self.sset);
        }
        for p in 0..m {
            self.rhs[p] = -self.q[self.sset[p]];
        }
        self.lu.solve_in_place(&mut self.rhs[..m]);
        // One step of iterative refinement.
        for p in 0..m {
            let i = self.sset[p];
            let mut r = -self.q[i];
            for k in 0..m {
                r -= self.a[i + self.sset[k] * n] * self.rhs[k];
            }
            self.ar[p] = r;
        }
        self.lu.solve_in_place(&mut self.ar[..m]);
        for p in 0..m {
            let j = self.sset[p];
            self.corr[j] = self.rhs[p] + self.ar[p];
        }
        let r = self.candidate(lcp, false);
        if r <= tol {
            Ok(r)
        } else {
            Err(r)
        }
    }

    /// [`polish`](Self::polish) with the inverse `finv` kept by the pivots of
    /// the basis variant instead of a fresh factorization: `z_S = F^-1 q_R`
    /// (`F = -A[R, S]`, `R = S` for the complementary basis) refined with the
    /// residual `q_R + A[R, S] z_S` until the correction is at round-off
    /// (at most `REFINEMENT_STEPS` times). `None` if `finv` is not that of
    /// the basis `sset` or the refinement does not converge (then `polish`
    /// factors afresh).
    fn polish_with_basis_inverse(&mut self, lcp: &Lcp, tol: f64) -> Option<Result<f64, f64>> {
        const REFINEMENT_STEPS: usize = 3;
        let (n, m, ld) = (self.n, self.m, self.n);
        if !self.basis_inverse_current || m != self.sset.len() {
            return None;
        }
        // The same set of basic z (no z0) and of nonbasic w as `sset`.
        if self
            .sset
            .iter()
            .any(|&j| self.pos_s[j] == NONE || self.pos_r[j] == NONE)
            || self.slist[..m].iter().any(|&s| s - n >= n)
        {
            return None;
        }
        let (finv, a, q) = (&self.finv, &self.a, &self.q);
        let (rlist, slist) = (&self.rlist[..m], &self.slist[..m]);
        let z = &mut self.rhs[..m];
        let residual = &mut self.ar[..m];
        // z = F^-1 q_R (column p of finv holds F^-1[:, p]).
        z.fill(0.0);
        for (p, &row) in rlist.iter().enumerate() {
            kernels::axpy(z, &finv[p * ld..p * ld + m], q[row]);
        }
        let terms = rlist.iter().fold(0.0f64, |t, &row| t.max(q[row].abs()));
        let mut converged = false;
        for step in 0..=REFINEMENT_STEPS {
            // residual = q_R + A[R, S] z: zero to the round-off of its terms
            // (A is equilibrated: its entries are at most 1) when converged.
            for (p, &row) in rlist.iter().enumerate() {
                residual[p] = q[row];
            }
            let mut size = 0.0f64;
            for (k, &s) in slist.iter().enumerate() {
                let column = &a[(s - n) * n..(s - n + 1) * n];
                for (p, &row) in rlist.iter().enumerate() {
                    residual[p] += column[row] * z[k];
                }
                size = size.max(z[k].abs());
            }
            let largest = residual.iter().fold(0.0f64, |t, r| t.max(r.abs()));
            if largest <= 64.0 * f64::EPSILON * (terms + size) {
                converged = true;
                break;
            }
            if step == REFINEMENT_STEPS {
                break;
            }
            // z += F^-1 residual.
            for (p, &rp) in residual.iter().enumerate() {
                if rp != 0.0 {
                    kernels::axpy(z, &finv[p * ld..p * ld + m], rp);
                }
            }
        }
        if !converged {
            // Worn by its updates: re-factor at the next warm start.
            self.basis_inverse_current = false;
            return None;
        }
        for (k, &s) in slist.iter().enumerate() {
            self.corr[s - n] = z[k];
        }
        let r = self.candidate(lcp, false);
        Some(if r <= tol { Ok(r) } else { Err(r) })
    }

    /// After Lemke terminated: the polished solution if it verifies, else
    /// the values of the last basis if they verify, else an error.
    fn finish(&mut self, lcp: &Lcp, tol: f64) -> Result<f64, LcpError> {
        let r1 = match self.polish(lcp, tol) {
            Ok(r) => return Ok(r),
            Err(r) => r,
        };
        let r2 = self.candidate(lcp, true);
        if r2 <= tol {
            return Ok(r2);
        }
        Err(LcpError::Unverified {
            residual: r1.min(r2),
            tolerance: tol,
            detail: "Lemke's method terminated but the solution failed verification".into(),
        })
    }

    /// [`finish`](Self::finish), and if the terminal basis fails
    /// verification, repair it: continue Lemke's method from that
    /// complementary basis ([`run_basis_warm`] with `z0` entering only the
    /// rows of its negative basic values) and verify again, at most
    /// [`REPAIR_ROUNDS`] times. `used` is the number of pivots of the run
    /// that ended in this basis: the repairs share the rest of its pivot
    /// limit, and add theirs to `total`.
    ///
    /// Why: every tolerance of the pivoting is relative to the quantities
    /// of the current pivot (the degeneracy tolerance to the step `theta`,
    /// so a tied row that does not leave may be off by `1e-11 theta d_i`,
    /// and is set to zero), while the verification measures each row
    /// against the terms of that row *at the solution*, which are known
    /// only at the end and can be arbitrarily smaller. A row whose whole
    /// content is below the resolution of the path (a round-off `Rt` of
    /// `-1e-20` next to lengths of `1e-8`) can thus end with the wrong
    /// member of its pair basic. The fresh factorization of the terminal
    /// basis resolves such rows at their own scale, and a warm run from
    /// the terminal basis starts with `z0` of that scale, so its ties are
    /// relative to it: each round resolves about eleven more digits.
    /// Whatever a repair returns is verified like any other result.
    ///
    /// [`run_basis_warm`]: Self::run_basis_warm
    fn finish_or_repair(
        &mut self,
        lcp: &Lcp,
        tol: f64,
        o: &Options,
        used: usize,
        total: &mut usize,
    ) -> Result<f64, LcpError> {
        let err = match self.finish(lcp, tol) {
            Ok(r) => return Ok(r),
            Err(e) => e,
        };
        let mut used = used;
        for _ in 0..REPAIR_ROUNDS {
            let limit = o.limit.saturating_sub(used);
            if limit == 0 {
                break;
            }
            let opts = Options { limit, ..*o };
            let outcome = self.run_basis_warm(&opts, WarmCover::Negative);
            used += outcome.pivots();
            *total += outcome.pivots();
            match outcome {
                // Zero pivots: the basis is feasible as computed, and the
                // same basis would fail verification again.
                Outcome::Solved { pivots } if pivots > 0 => {
                    if let Ok(r) = self.finish(lcp, tol) {
                        return Ok(r);
                    }
                }
                _ => break,
            }
        }
        Err(err)
    }

    /// After a ray: the two complementary bases next to the point where the
    /// ray starts (without `z0`; the pair of the entering variable with
    /// either member basic), each verified or repaired like a terminal
    /// basis. If `z0` had come down to round-off, one of them is usually a
    /// solution; otherwise neither verifies, and the ray stands.
    fn finish_at_ray(
        &mut self,
        lcp: &Lcp,
        tol: f64,
        o: &Options,
        used: usize,
        total: &mut usize,
    ) -> Result<f64, LcpError> {
        let r = self.ray_pair;
        let n = self.n;
        if r >= n {
            return Err(LcpError::RayTermination { pivots: *total });
        }
        // (`sset` holds the basic z without z0, so neither z_r nor w_r.)
        self.sbackup.clear();
        self.sbackup.extend_from_slice(&self.sset);
        if let Ok(v) = self.finish_or_repair(lcp, tol, o, used, total) {
            return Ok(v);
        }
        self.sset.clear();
        self.sset.extend_from_slice(&self.sbackup);
        self.sset.push(r);
        self.sval[r] = 0.0;
        self.finish_or_repair(lcp, tol, o, used, total)
    }

    fn unpolished_residual(&mut self, lcp: &Lcp) -> f64 {
        self.candidate(lcp, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{Col, Mat};

    fn solve(a: &[&[f64]], q: &[f64], variant: LemkeVariant) -> Result<LcpSolution, LcpError> {
        let n = q.len();
        let lcp = Lcp::new(
            Mat::from_fn(n, n, |i, j| a[i][j]),
            Col::from_fn(n, |i| q[i]),
        )
        .unwrap();
        Lemke::new().with_variant(variant).solve(&lcp, None)
    }

    #[test]
    fn small_problems_both_variants() {
        for v in [LemkeVariant::Dense, LemkeVariant::Basis] {
            let s = solve(&[&[2.0, 1.0], &[1.0, 2.0]], &[-5.0, -6.0], v).unwrap();
            assert!((s.z()[0] - 4.0 / 3.0).abs() < 1e-12, "{:?}", s.z());
            assert!((s.z()[1] - 7.0 / 3.0).abs() < 1e-12);
            let s = solve(&[&[2.0, 1.0], &[1.0, 2.0]], &[-1.0, 5.0], v).unwrap();
            assert!((s.z()[0] - 0.5).abs() < 1e-14 && s.z()[1] == 0.0);
            assert!(matches!(
                solve(&[&[-1.0, 0.0], &[0.0, -1.0]], &[-1.0, -1.0], v),
                Err(LcpError::RayTermination { .. })
            ));
        }
    }
}
