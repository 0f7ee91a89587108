//! The static LCP of one increment: the pairs' frictional LCP of eq. 61
//! with the free rigid-mode amplitudes eliminated ([`Reduction`]), solved,
//! and the pairs' unknowns and the amplitudes recovered and checked.
//!
//! Its state carries over between increments (the warm start, the pairs
//! the choice of the exchanged unknowns prefers); [`ReducedLcp::save`] and
//! [`ReducedLcp::restore`] keep a failed increment from changing it.

use faer::Mat;

use crate::contact::FrictionalContactLcp;
use crate::lcp::{next_matrix_version, Lcp, LcpError, LcpSolution, LcpSolver};

use super::reduction::Reduction;

/// The largest violation of the pairs' conditions (dimensionless, see
/// [`ReducedLcp::pair_residual`]) that a recovered solution may have.
const PAIR_TOLERANCE: f64 = 1e-8;

/// Relative size below which a normal force counts as none (a pair that
/// carries no load), against the largest one.
const LOADED_FORCE: f64 = 1e-9;

/// The pairs' LCP, its reduction to the pairs' unknowns, the solution and
/// the recovered unknowns, with what carries over between increments.
#[derive(Debug)]
pub(super) struct ReducedLcp {
    /// The pairs' LCP of eq. 61 (`Q`, `r`, `mu`).
    base: FrictionalContactLcp,
    /// The transformed LCP (`3 nc`), and its solution: the warm start of
    /// the next increment.
    lcp: Lcp,
    solution: LcpSolution,
    /// The elimination of the free amplitudes, and whether it was
    /// possible for the current rows.
    reduction: Reduction,
    reducible: bool,
    /// Per pair, whether it carried a normal force in the solution the
    /// solve starts from (the choice of the exchanged unknowns prefers
    /// those pairs), when known.
    loaded: Option<Vec<bool>>,
    /// The loaded pairs of a solution while `S` is chosen again from them
    /// (`reselect_loaded`), and the previous preference after.
    spare_loaded: Vec<bool>,
    /// The pairs' LCP unknowns and the amplitudes of a solution.
    pub(super) zfull: Vec<f64>,
    pub(super) amplitude: Vec<f64>,
    /// The pairs' `w` at a solution, and the normal equations of the
    /// amplitudes' least squares (`r x r`, `r`).
    pair_w: Vec<f64>,
    normal_equations: Vec<f64>,
    normal_rhs: Vec<f64>,
    /// The warm start and the preference before the increment in progress
    /// ([`save`](Self::save), [`restore`](Self::restore)).
    saved_solution: LcpSolution,
    saved_loaded: Option<Vec<bool>>,
}

impl ReducedLcp {
    /// Workspaces for `modes` free amplitudes and `pairs` pairs.
    pub(super) fn new(modes: usize, pairs: usize) -> Result<ReducedLcp, LcpError> {
        let base = FrictionalContactLcp::new(
            Mat::<f64>::zeros(0, 0).as_ref(),
            faer::Col::<f64>::zeros(0).as_ref(),
            &[],
        )?;
        let mut lcp = empty_lcp();
        lcp.matrix = Mat::zeros(3 * pairs, 3 * pairs);
        lcp.q = faer::Col::zeros(3 * pairs);
        Ok(ReducedLcp {
            base,
            lcp,
            solution: LcpSolution::new(),
            reduction: Reduction::new(modes, 3 * pairs),
            reducible: true,
            loaded: None,
            spare_loaded: Vec::with_capacity(pairs),
            zfull: vec![0.0; 3 * pairs],
            amplitude: vec![0.0; modes],
            pair_w: vec![0.0; 3 * pairs],
            normal_equations: vec![0.0; modes * modes],
            normal_rhs: vec![0.0; modes],
            saved_solution: LcpSolution::new(),
            saved_loaded: None,
        })
    }

    /// The pairs' LCP of the last assembly.
    pub(super) fn pairs_lcp(&self) -> &FrictionalContactLcp {
        &self.base
    }

    /// The transformed LCP of the last solve.
    pub(super) fn lcp(&self) -> &Lcp {
        &self.lcp
    }

    /// The solution of the last solve.
    pub(super) fn solution(&self) -> &LcpSolution {
        &self.solution
    }

    /// Whether the free amplitudes can be eliminated with the current rows.
    pub(super) fn is_reducible(&self) -> bool {
        self.reducible
    }

    /// The part of the modal load `h` that no pair can act on, and `|h|`.
    pub(super) fn unreachable_load(&mut self, h: &[f64]) -> (f64, f64) {
        self.reduction.unreachable_load(h)
    }

    /// Prefer the pairs that carry a normal force above round-off in
    /// `normal_force` (one per pair, not all zero) when `S` is chosen; `S`
    /// chosen again from the mode rows `g`.
    pub(super) fn prefer_loaded_pairs(&mut self, g: &Mat<f64>, mu: &[f64], normal_force: &[f64]) {
        let largest = normal_force.iter().fold(0.0f64, |m, p| m.max(p.abs()));
        self.loaded = Some(
            normal_force
                .iter()
                .map(|&p| p > LOADED_FORCE * largest)
                .collect(),
        );
        self.reducible = self.reduction.select(g, mu, self.loaded.as_deref());
    }

    /// `S` chosen again for new mode rows `g` (the preferred pairs kept if
    /// they are as many as the pairs).
    pub(super) fn select(&mut self, g: &Mat<f64>, mu: &[f64]) {
        let loaded = self.loaded.as_deref().filter(|l| l.len() == mu.len());
        self.reducible = self.reduction.select(g, mu, loaded);
    }

    /// The LCP's pairs change from `previous` to `pairs` (indices among
    /// `total` pairs): the preferred pairs follow them, the warm start (a
    /// basis of the other pairs) is dropped.
    pub(super) fn change_pairs(&mut self, previous: &[usize], pairs: &[usize], total: usize) {
        let remap = |loaded: &mut Option<Vec<bool>>| {
            if let Some(flags) = loaded.take() {
                if flags.len() == previous.len() {
                    let mut all = vec![false; total];
                    for (&j, &f) in previous.iter().zip(&flags) {
                        all[j] = f;
                    }
                    *loaded = Some(pairs.iter().map(|&j| all[j]).collect());
                }
            }
        };
        remap(&mut self.loaded);
        remap(&mut self.saved_loaded);
        if !previous.is_empty() {
            self.solution = LcpSolution::new();
        }
        self.zfull.resize(3 * pairs.len(), 0.0);
        self.pair_w.resize(3 * pairs.len(), 0.0);
    }

    /// Keep the warm start and the preferred pairs of the last successful
    /// increment, for [`restore`](Self::restore) (no allocation once the
    /// copies have grown).
    pub(super) fn save(&mut self) {
        copy_solution(&mut self.saved_solution, &self.solution);
        self.saved_loaded.clone_from(&self.loaded);
    }

    /// After a failed increment: the warm start and the preferred pairs of
    /// [`save`](Self::save), and `S` chosen from them again, so that the
    /// next increment is solved as if the failed one had not been tried.
    pub(super) fn restore(&mut self, g: &Mat<f64>, mu: &[f64]) {
        copy_solution(&mut self.solution, &self.saved_solution);
        self.loaded.clone_from(&self.saved_loaded);
        self.select(g, mu);
    }

    /// The pairs' LCP of eq. 61 from `Q`, `r` and `mu`.
    pub(super) fn assemble(
        &mut self,
        q: faer::MatRef<'_, f64>,
        r: faer::ColRef<'_, f64>,
        mu: &[f64],
    ) -> Result<(), LcpError> {
        self.base.assemble(q, r, mu)
    }

    /// Solve the increment's LCP (after [`assemble`](Self::assemble)) with
    /// the mode rows `g` and the modal loads `h`: the pairs' unknowns and
    /// the amplitudes in [`zfull`](Self::zfull) and
    /// [`amplitude`](Self::amplitude).
    pub(super) fn solve(
        &mut self,
        g: &Mat<f64>,
        h: &[f64],
        mu: &[f64],
        solver: &mut dyn LcpSolver,
    ) -> Result<(), LcpError> {
        let dim = 3 * mu.len();
        self.lcp.matrix.resize_with(dim, dim, |_, _| 0.0);
        self.lcp.q.resize_with(dim, |_| 0.0);
        // Warm started from the previous increment's basis (the same
        // unknowns while the rows do not change): an increment that
        // changes no status costs one factorization and no pivot.
        let warm = self.solution.dim() == dim;
        let mut outcome = self.reduced_solve(g, h, mu, solver, warm);
        // An exchanged `Tp` of a pair that ends open leaves that pair's
        // `Sp` and `Sm` free to grow together: the basis is singular in
        // exact arithmetic, and a solution with them huge costs every
        // recovered unknown its digits (a weight-carrying pair left inside
        // the plane). The increment is solved again with `S` among the
        // pairs that carry a force in that solution; the first result
        // stands if no such choice exists or the second solve fails.
        if outcome.is_ok() && self.exchanges_an_open_tangent() && self.reselect_loaded(g, mu) {
            outcome = self.reduced_solve(g, h, mu, solver, false);
            if outcome.is_ok() {
                self.keep_reselection();
            } else {
                self.select(g, mu);
                outcome = self.reduced_solve(g, h, mu, solver, false);
            }
        }
        outcome
    }

    /// The transformed LCP of the current choice of `S` (from the pairs'
    /// LCP in `self.base` and the modal loads `h`) into `self.lcp`,
    /// solved, and the pairs' unknowns and the amplitudes recovered into
    /// `self.zfull`, `self.amplitude` and checked against the pairs'
    /// conditions.
    fn reduced_solve(
        &mut self,
        g: &Mat<f64>,
        h: &[f64],
        mu: &[f64],
        solver: &mut dyn LcpSolver,
        warm: bool,
    ) -> Result<(), LcpError> {
        let dim = self.lcp.q.nrows();
        let base = self.base.lcp();
        self.reduction.transform(
            base.matrix(),
            base.q(),
            h,
            &mut self.lcp.matrix,
            &mut self.lcp.q,
        );
        // A frictionless pair's tangential force is zero and its slip is
        // free: Tp = Tm = 0, and lambda = max(0, -slip) follows from the
        // solution. Its tangential rows are taken out of the LCP (an
        // identity block with q = 0, never basic for z): kept, they form a
        // degenerate sub-problem (Tm = -Tp) that the elimination couples to
        // the exchanged normal forces (the C entries 2 Gt of tilted
        // normals, the B_N entries of the Sp rows), on which Lemke's path
        // can end on a ray.
        for (j, &mu_j) in mu.iter().enumerate() {
            if mu_j == 0.0 {
                for i in [3 * j + 1, 3 * j + 2] {
                    for c in 0..dim {
                        self.lcp.matrix[(i, c)] = 0.0;
                        self.lcp.matrix[(c, i)] = 0.0;
                    }
                    self.lcp.matrix[(i, i)] = 1.0;
                    self.lcp.q[i] = 0.0;
                }
            }
        }
        let force_scale = self.base.force_scale();
        let length_scale = self.base.length_scale();
        self.lcp.blocks = None;
        let covering = self.lcp.covering.get_or_insert_with(Vec::new);
        covering.clear();
        for i in 0..dim {
            // The row of an exchanged unknown is its force.
            covering.push(if i % 3 == 2 || self.reduction.is_exchanged(i) {
                force_scale
            } else {
                length_scale
            });
        }
        self.lcp.matrix_version = next_matrix_version();
        solver.solve_into(&self.lcp, &mut self.solution, warm)?;
        // The pairs' unknowns and the amplitudes, forces, then
        // dU = K+ (f0 + D^T P) + R a.
        self.reduction
            .recover(self.solution.z(), &mut self.zfull, &mut self.amplitude);
        // The amplitudes come from a difference of terms of the
        // transformed LCP's solution, which can be ruined when that
        // solution is far larger than its physical content (an open pair
        // whose exchanged Tp leaves its Sp and Sm free to grow together):
        // check the pairs' conditions with them, and on failure take them
        // from the rows that carry a force instead.
        self.frictionless_multipliers(g, mu);
        let mut check = self.pair_residual(g);
        if check > PAIR_TOLERANCE {
            self.amplitudes_from_loaded_rows(g);
            check = self.pair_residual(g);
        }
        if check > PAIR_TOLERANCE {
            return Err(LcpError::Unverified {
                residual: check,
                tolerance: PAIR_TOLERANCE,
                detail: "the rigid-mode amplitudes recovered from the static LCP's solution \
                         do not satisfy the pairs' conditions"
                    .to_string(),
            });
        }
        Ok(())
    }

    /// Whether `S` holds the `Tp` of a pair that carries no normal force
    /// in the recovered solution (`self.zfull`).
    fn exchanges_an_open_tangent(&self) -> bool {
        let largest = (0..self.zfull.len() / 3).fold(0.0f64, |m, j| m.max(self.zfull[3 * j]));
        self.reduction
            .exchanged()
            .iter()
            .any(|&i| i % 3 == 1 && self.zfull[i - 1] <= LOADED_FORCE * largest)
    }

    /// `S` chosen again among the pairs that carry a normal force in the
    /// recovered solution (written to `self.spare_loaded`); `true` if that
    /// choice holds no `Tp` of an open pair, else the previous choice is
    /// restored and `false`.
    fn reselect_loaded(&mut self, g: &Mat<f64>, mu: &[f64]) -> bool {
        let nc = self.zfull.len() / 3;
        let largest = (0..nc).fold(0.0f64, |m, j| m.max(self.zfull[3 * j]));
        self.spare_loaded.clear();
        let zfull = &self.zfull;
        self.spare_loaded
            .extend((0..nc).map(|j| zfull[3 * j] > LOADED_FORCE * largest));
        let chosen = self.reduction.select(g, mu, Some(&self.spare_loaded));
        if chosen && !self.exchanges_an_open_tangent() {
            return true;
        }
        self.select(g, mu);
        false
    }

    /// After a solve with the choice of [`reselect_loaded`](Self::reselect_loaded):
    /// its pairs become the preferred ones of later choices (the rows'
    /// rebuild, the next increments).
    fn keep_reselection(&mut self) {
        let fresh = std::mem::take(&mut self.spare_loaded);
        self.spare_loaded = self.loaded.replace(fresh).unwrap_or_default();
    }

    /// `w = A z + B a + q` of the pairs' LCP at the recovered unknowns
    /// (`self.zfull`, `self.amplitude`) into `self.pair_w`, and the largest
    /// violation of `z, w >= 0, z w = 0` on the gap and `Sp` rows: `w`
    /// relative to the largest row's terms (without the `Sm` terms, which
    /// only shift `Sp`), `z` relative to the largest force.
    pub(super) fn pair_residual(&mut self, g: &Mat<f64>) -> f64 {
        let base = self.base.lcp();
        let (a, q) = (base.matrix(), base.q());
        let n = self.zfull.len();
        let nc = n / 3;
        let mut zmax = 0.0f64;
        let mut lmax = 0.0f64;
        for i in (0..n).filter(|&i| i % 3 != 2) {
            zmax = zmax.max(self.zfull[i].abs());
            let (mut w, mut size) = (q[i], q[i].abs());
            for c in 0..n {
                let t = a[(i, c)] * self.zfull[c];
                w += t;
                if c % 3 != 2 {
                    size += t.abs();
                }
            }
            let j = i / 3;
            for (m, &am) in self.amplitude.iter().enumerate() {
                let t = am
                    * match i % 3 {
                        0 => g[(j, m)],
                        _ => g[(nc + j, m)],
                    };
                w += t;
                size += t.abs();
            }
            self.pair_w[i] = w;
            lmax = lmax.max(size);
        }
        if lmax == 0.0 || zmax == 0.0 {
            return 0.0;
        }
        (0..n)
            .filter(|&i| i % 3 != 2)
            .map(|i| {
                let (z, w) = (self.zfull[i] / zmax, self.pair_w[i] / lmax);
                (-w).max(0.0).max(z.min(w).abs())
            })
            .fold(0.0, f64::max)
    }

    /// The multiplier `lambda_j = max(0, -slip_j)` of every frictionless
    /// pair (whose tangential rows the LCP left out), so that `zfull`
    /// solves the pairs' LCP: `Sp = slip + lambda >= 0` with `Tp = 0`, and
    /// `Tm = 0` with `lambda`.
    fn frictionless_multipliers(&mut self, g: &Mat<f64>, mu: &[f64]) {
        let base = self.base.lcp();
        let (a, q) = (base.matrix(), base.q());
        let n = self.zfull.len();
        let nc = n / 3;
        for (j, &mu_j) in mu.iter().enumerate() {
            let (i, l) = (3 * j + 1, 3 * j + 2);
            if mu_j != 0.0 || a[(i, l)] <= 0.0 {
                continue;
            }
            self.zfull[i] = 0.0;
            self.zfull[l] = 0.0;
            let mut slip = q[i];
            for c in 0..n {
                slip += a[(i, c)] * self.zfull[c];
            }
            for (m, &am) in self.amplitude.iter().enumerate() {
                slip += am * g[(nc + j, m)];
            }
            self.zfull[l] = (-slip / a[(i, l)]).max(0.0);
        }
    }

    /// The amplitudes by least squares on the gap and `Sp` rows whose
    /// unknown carries a force (there `w = 0`): `B_T a = -(A z + q)_T`,
    /// through its normal equations (a few unknowns: the free modes of the
    /// bodies); kept as they are if those are singular.
    pub(super) fn amplitudes_from_loaded_rows(&mut self, g: &Mat<f64>) {
        let r = self.amplitude.len();
        let n = self.zfull.len();
        let nc = n / 3;
        let zmax = self.zfull.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        // w without the modal part, then the normal equations.
        let normal = &mut self.normal_equations;
        let rhs = &mut self.normal_rhs;
        normal.iter_mut().for_each(|x| *x = 0.0);
        rhs.iter_mut().for_each(|x| *x = 0.0);
        for i in (0..n).filter(|&i| i % 3 != 2 && self.zfull[i] > LOADED_FORCE * zmax) {
            let j = i / 3;
            let row = |m: usize| match i % 3 {
                0 => g[(j, m)],
                _ => g[(nc + j, m)],
            };
            let mut w0 = self.pair_w[i];
            for m in 0..r {
                w0 -= self.amplitude[m] * row(m);
            }
            for m in 0..r {
                rhs[m] -= row(m) * w0;
                for l in 0..r {
                    normal[m * r + l] += row(m) * row(l);
                }
            }
        }
        if crate::linalg::solve_small_system(normal, rhs, r, NORMAL_EQUATIONS_PIVOT_TOLERANCE) {
            self.amplitude.copy_from_slice(&rhs[..r]);
        }
    }
}

/// The singularity test of the amplitudes' normal equations.
const NORMAL_EQUATIONS_PIVOT_TOLERANCE: f64 = 1e-12;

/// `dst = src` in `dst`'s storage (no allocation once it has grown).
fn copy_solution(dst: &mut LcpSolution, src: &LcpSolution) {
    dst.z.clone_from(&src.z);
    dst.w.clone_from(&src.w);
    dst.basic.clone_from(&src.basic);
    dst.pivots = src.pivots;
    dst.iterations = src.iterations;
    dst.residual = src.residual;
    dst.warm_started = src.warm_started;
    dst.factorizations = src.factorizations;
}

/// An LCP of dimension 0.
pub(super) fn empty_lcp() -> Lcp {
    Lcp {
        matrix: Mat::zeros(0, 0),
        q: faer::Col::zeros(0),
        blocks: None,
        covering: None,
        matrix_version: next_matrix_version(),
        continues: None,
    }
}
