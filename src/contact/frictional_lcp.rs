//! The frictional contact LCP of Kim & Kwak (1996), eq. 61, in block order.

use faer::{ColRef, MatRef};

use crate::lcp::{next_matrix_version, Lcp, LcpError, LcpSolution};

/// The status of a contact pair after a solve.
///
/// The status is read from the normal force, not from the gap: `Open`
/// means that the pair carries no normal force, which includes a pair that
/// just touches (end-of-step gap zero, to round-off, and no force). A count
/// of `Open` pairs therefore overstates how many have separated; to tell
/// the two apart, look at the pair's end-of-step gap
/// ([`ContactSolution::gap`]) relative to the displacements of the step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairStatus {
    /// No normal force: the pair is separated *or just touching* (a zero
    /// gap without force is also `Open`).
    Open,
    /// In contact without slip.
    Stick,
    /// In contact and slipping (always the case for `mu = 0`).
    Slip,
}

/// The contact quantities of a solved frictional LCP, one entry per pair.
#[derive(Clone, Debug, Default)]
pub struct ContactSolution {
    /// Normal force `Pn` (compressive positive).
    pub normal_force: Vec<f64>,
    /// Tangential force `Pt = Tp - Tm = 2 Tp - mu Pn`.
    pub tangential_force: Vec<f64>,
    /// End-of-step gap `gap3` (`w[3j]`).
    pub gap: Vec<f64>,
    /// End-of-step slip `slip3 = Sp - Sm` (`w[3j+1] - z[3j+2]`).
    pub slip: Vec<f64>,
    /// Open, stick or slip.
    pub status: Vec<PairStatus>,
}

/// The frictional contact LCP of eq. 61 (`docs/theory.md`) for `nc` pairs.
///
/// # The data
/// It is built from the contact matrix `Q` (`2nc x 2nc`), the right-hand
/// side `r` (length `2nc`) and one friction coefficient per pair. `Q` and
/// `r` are laid out as in eqs. 52-54, normal rows and columns first, then
/// tangential ones:
///
/// ```text
/// Q = | Qnn  Qnt |      r = | Rn |      gap3  = Qnn Pn + Qnt Pt + Rn   (eq. 53)
///     | Qtn  Qtt |          | Rt |      slip3 = Qtn Pn + Qtt Pt + Rt   (eq. 54)
/// ```
///
/// `Q = D M*^-1 D^T` is symmetric, so `Qtn = Qnt^T`: only the blocks
/// `Qnn`, `Qnt` and `Qtt` are read (and checked), the lower-left block
/// `Qtn` is not.
///
/// # The LCP
/// It is stored in *block order*: the unknowns of pair `j` are
/// `z[3j..3j+3] = (Pn_j, Tp_j, Sm_j)` and `w[3j..3j+3] = (gap3_j, Sp_j, Tm_j)`,
/// and every block has size 3 (eq. 61, with `Pt = 2 Tp - mu Pn`):
///
/// ```text
/// gap3_j = sum_k (Qnn_jk - Qnt_jk mu_k) Pn_k + 2 Qnt_jk Tp_k          + Rn_j
/// Sp_j   = sum_k (Qnt_kj - Qtt_jk mu_k) Pn_k + 2 Qtt_jk Tp_k  + Sm_j + Rt_j
/// Tm_j   = mu_j Pn_j - Tp_j
/// ```
///
/// Scales for residuals and classification: lengths `s_L = max |r|`
/// and forces `s_F = s_L / max |Q|` (the largest entry of `Qnn`, `Qnt`,
/// `Qtt`); each falls back to 1 if its defining maximum is zero. The LCP
/// carries the covering vector `(s_L, s_L, s_F)` per pair for Lemke's
/// method (see [`Lcp::covering_vector`]), so that the solution path does
/// not depend on the units of lengths and forces.
///
/// ```
/// use contact2d::contact::{ContactSolution, FrictionalContactLcp, PairStatus};
/// use contact2d::lcp::{LcpSolution, LcpSolver, Lemke};
/// use faer::{Col, Mat};
///
/// // One pair pressed into its obstacle (Rn < 0) and pushed sideways a
/// // little: with mu = 0.5 it sticks.
/// let q = Mat::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 0.0 });
/// let r = Col::from_fn(2, |i| [-1.0, 0.1][i]);
/// let contact = FrictionalContactLcp::new(q.as_ref(), r.as_ref(), &[0.5])?;
/// let mut solution = LcpSolution::new();
/// Lemke::new().solve_into(contact.lcp(), &mut solution, false)?;
/// let mut pairs = ContactSolution::default();
/// contact.contact_solution(&solution, &mut pairs);
/// assert_eq!(pairs.status, vec![PairStatus::Stick]);
/// assert!((pairs.normal_force[0] - 1.0).abs() < 1e-12);
/// # Ok::<(), contact2d::lcp::LcpError>(())
/// ```
#[derive(Clone, Debug)]
pub struct FrictionalContactLcp {
    lcp: Lcp,
    mu: Vec<f64>,
    qmax: f64,
    status_tolerance: f64,
}

fn invalid(reason: String) -> LcpError {
    LcpError::InvalidProblem { reason }
}

fn check_rhs(nc: usize, r: ColRef<'_, f64>) -> Result<(), LcpError> {
    if r.nrows() != 2 * nc {
        return Err(invalid(format!(
            "r must have length 2 nc = {} (Rn then Rt), got {}",
            2 * nc,
            r.nrows()
        )));
    }
    for i in 0..2 * nc {
        if !r[i].is_finite() {
            let (name, j) = if i < nc { ("Rn", i) } else { ("Rt", i - nc) };
            return Err(invalid(format!("r[{i}] ({name}[{j}]) is not finite")));
        }
    }
    Ok(())
}

/// The force scale `s_F = s_L / max |Q|` of [`FrictionalContactLcp::force_scale`]
/// must be a positive normal number (it is the covering vector's force
/// entry, which Lemke's method needs positive, and the divisor of the
/// residual's forces): refuse `r` and `Q` whose magnitudes are so far apart
/// that it overflows, or underflows to zero or to a subnormal number
/// (`max |r| = 3e-96` with `max |Q| = 1e300` gives `s_F = 0`, and a
/// solution Lemke's method accepts then has an infinite frictional
/// residual).
fn check_scales(r: ColRef<'_, f64>, qmax: f64) -> Result<(), LcpError> {
    let rmax = (0..r.nrows()).fold(0.0f64, |m, i| m.max(r[i].abs()));
    let sl = if rmax > 0.0 { rmax } else { 1.0 };
    let qm = if qmax > 0.0 { qmax } else { 1.0 };
    let sf = sl / qm;
    if !sf.is_finite() || sf < f64::MIN_POSITIVE {
        let what = if sf.is_finite() {
            "underflows"
        } else {
            "overflows"
        };
        return Err(invalid(format!(
            "the force scale max |r| / max |Q| = {sl:e} / {qm:e} {what}: r and Q are \
             out of proportion by more than the floating-point range (inconsistent units, or \
             a value far out of scale)"
        )));
    }
    Ok(())
}

/// The pairs' own compliances, the nonzero diagonal entries of `Qnn` and
/// `Qtt`, must not span more than the floating-point range against the
/// largest entry of `Q` (`max |Q| / Q_jj` finite): the forces of a solution
/// grow as `s_L / Q_jj` while the residual measures them in `s_F = s_L /
/// max |Q|`, so beyond that range the residual of a solution overflows
/// (entries of 6.6e304 with a diagonal of 2.2e-308 give forces of 3e19
/// against `s_F = 1.5e-305`, and the round-off of a force of that size
/// measured in `s_F` is infinite). The couplings between pairs are not
/// checked: they may be as small as they come (between pairs far apart on
/// a large mesh, 1.1e-305 against 1.4e4 on the sliding blocks at 1e6
/// DOFs, 6e-311 on the refined plate of `examples/scaling.rs`), and they
/// make no force grow, so checking them would refuse sound models.
fn check_spread(q: MatRef<'_, f64>, nc: usize, qmax: f64) -> Result<(), LcpError> {
    let blocks = [
        ("Qnn", q.submatrix(0, 0, nc, nc)),
        ("Qtt", q.submatrix(nc, nc, nc, nc)),
    ];
    for (name, m) in blocks {
        for j in 0..nc {
            let v = m[(j, j)].abs();
            if v > 0.0 && !(qmax / v).is_finite() {
                return Err(invalid(format!(
                    "the entries of Q span more than the floating-point range: \
                     |{name}[({j}, {j})]| = {v:e} (pair {j}'s own compliance) against max |Q| = \
                     {qmax:e} (an entry that should be zero, or inconsistent units)"
                )));
            }
        }
    }
    Ok(())
}

/// The entries of the block-order matrix (eq. 61) must be finite, as
/// [`Lcp::new`] requires of any LCP: a huge friction coefficient times `Qnt`
/// or `Qtt`, or twice an entry near `f64::MAX`, overflows (which left an
/// infinite entry in the LCP, and Lemke's method then reported a ray).
fn check_products(
    qnn: MatRef<'_, f64>,
    qnt: MatRef<'_, f64>,
    qtt: MatRef<'_, f64>,
    mu: &[f64],
) -> Result<(), LcpError> {
    let nc = mu.len();
    for k in 0..nc {
        for j in 0..nc {
            let entries = [
                ("Qnn - mu Qnt", qnn[(j, k)] - qnt[(j, k)] * mu[k]),
                ("Qtn - mu Qtt", qnt[(k, j)] - qtt[(j, k)] * mu[k]),
                ("2 Qnt", 2.0 * qnt[(j, k)]),
                ("2 Qtt", 2.0 * qtt[(j, k)]),
            ];
            if let Some((name, _)) = entries.iter().find(|(_, v)| !v.is_finite()) {
                return Err(invalid(format!(
                    "the LCP entry {name} of pairs ({j}, {k}) overflows (mu[{k}] = {:e}, \
                     Qnn = {:e}, Qnt = {:e}, Qtt = {:e}): the friction coefficient or the \
                     contact matrix is far out of scale",
                    mu[k],
                    qnn[(j, k)],
                    qnt[(j, k)],
                    qtt[(j, k)]
                )));
            }
        }
    }
    Ok(())
}

/// Check the data and return the number of pairs and the largest entry of
/// `Qnn`, `Qnt`, `Qtt`.
fn check_inputs(
    q: MatRef<'_, f64>,
    r: ColRef<'_, f64>,
    mu: &[f64],
) -> Result<(usize, f64), LcpError> {
    let nc = mu.len();
    if q.nrows() != 2 * nc || q.ncols() != 2 * nc {
        return Err(invalid(format!(
            "Q must be 2 nc x 2 nc = {0} x {0} (nc = {nc} friction coefficients), got {1} x {2}",
            2 * nc,
            q.nrows(),
            q.ncols()
        )));
    }
    let mut qmax: f64 = 0.0;
    let blocks = [
        ("Qnn", q.submatrix(0, 0, nc, nc)),
        ("Qnt", q.submatrix(0, nc, nc, nc)),
        ("Qtt", q.submatrix(nc, nc, nc, nc)),
    ];
    for (name, m) in blocks {
        for j in 0..nc {
            for i in 0..nc {
                let v = m[(i, j)];
                if !v.is_finite() {
                    return Err(invalid(format!("{name}[({i}, {j})] is not finite")));
                }
                qmax = qmax.max(v.abs());
            }
        }
    }
    check_spread(q, nc, qmax)?;
    check_rhs(nc, r)?;
    check_scales(r, qmax)?;
    if let Some(j) = mu.iter().position(|m| !(m.is_finite() && *m >= 0.0)) {
        return Err(invalid(format!(
            "friction coefficients must be finite and >= 0, mu[{j}] = {}",
            mu[j]
        )));
    }
    check_products(
        q.submatrix(0, 0, nc, nc),
        q.submatrix(0, nc, nc, nc),
        q.submatrix(nc, nc, nc, nc),
        mu,
    )?;
    Ok((nc, qmax))
}

impl FrictionalContactLcp {
    /// Build the LCP from the contact matrix `Q` (`2nc x 2nc`), the
    /// right-hand side `r = (Rn, Rt)` (length `2nc`) and one friction
    /// coefficient per pair (`nc = mu.len()`); see the type's documentation
    /// for the layout.
    ///
    /// # Errors
    /// [`LcpError::InvalidProblem`] on mismatched sizes, non-finite entries,
    /// a negative friction coefficient, an entry of the LCP that overflows,
    /// or `r` and `Q` so far out of proportion that the force scale
    /// overflows or underflows.
    pub fn new(q: MatRef<'_, f64>, r: ColRef<'_, f64>, mu: &[f64]) -> Result<Self, LcpError> {
        let mut this = FrictionalContactLcp {
            lcp: Lcp {
                matrix: faer::Mat::zeros(0, 0),
                q: faer::Col::zeros(0),
                blocks: Some(Vec::new()),
                covering: Some(Vec::new()),
                matrix_version: next_matrix_version(),
                continues: None,
            },
            mu: Vec::new(),
            qmax: 0.0,
            status_tolerance: 1e-9,
        };
        this.assemble(q, r, mu)?;
        Ok(this)
    }

    /// Rebuild in place from new data (no allocation if the number of pairs
    /// does not exceed the largest seen). On error `self` is unchanged.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn assemble(
        &mut self,
        q: MatRef<'_, f64>,
        r: ColRef<'_, f64>,
        mu: &[f64],
    ) -> Result<(), LcpError> {
        let (nc, qmax) = check_inputs(q, r, mu)?;
        let qnn = q.submatrix(0, 0, nc, nc);
        let qnt = q.submatrix(0, nc, nc, nc);
        let qtt = q.submatrix(nc, nc, nc, nc);
        let n = 3 * nc;
        self.lcp.matrix.resize_with(n, n, |_, _| 0.0);
        self.lcp.matrix_version = next_matrix_version();
        self.lcp.continues = None;
        self.lcp.q.resize_with(n, |_| 0.0);
        let a = &mut self.lcp.matrix;
        for k in 0..nc {
            let muk = mu[k];
            // Column k of Qnn, Qnt, Qtt (contiguous when `q` is stored by
            // columns, as the integrator's is), and row k of Qnt (strided).
            let (nn, nt, tt) = (qnn.col(k), qnt.col(k), qtt.col(k));
            let nt_row = qnt.row(k);
            // column (k, 0): Pn_k
            for (j, x) in a.col_as_slice_mut(3 * k).chunks_exact_mut(3).enumerate() {
                x[0] = nn[j] - nt[j] * muk;
                x[1] = nt_row[j] - tt[j] * muk;
                x[2] = 0.0;
            }
            // column (k, 1): Tp_k
            for (j, x) in a
                .col_as_slice_mut(3 * k + 1)
                .chunks_exact_mut(3)
                .enumerate()
            {
                x[0] = 2.0 * nt[j];
                x[1] = 2.0 * tt[j];
                x[2] = 0.0;
            }
            // column (k, 2): Sm_k
            a.col_as_slice_mut(3 * k + 2).fill(0.0);
            a[(3 * k + 2, 3 * k)] = muk;
            a[(3 * k + 2, 3 * k + 1)] = -1.0;
            a[(3 * k + 1, 3 * k + 2)] = 1.0;
        }
        let blocks = self.lcp.blocks.get_or_insert_with(Vec::new);
        blocks.clear();
        blocks.resize(nc, 3);
        self.mu.clear();
        self.mu.extend_from_slice(mu);
        self.qmax = qmax;
        self.write_rhs(r);
        Ok(())
    }

    /// As [`assemble`](Self::assemble), for new contact operators of the
    /// same pairs that differ little from the current ones (for example
    /// after the pairs' rows moved by one time step of sliding): the new
    /// LCP is declared a [continuation](Lcp::continuing) of the current
    /// one, so that a warm-started [`Lemke`](crate::lcp::Lemke) can refine
    /// with the factorization it kept instead of factoring afresh. With
    /// another number of pairs it is a plain `assemble`.
    ///
    /// # Errors
    /// As [`new`](Self::new) (then `self` is unchanged).
    pub fn reassemble(
        &mut self,
        q: MatRef<'_, f64>,
        r: ColRef<'_, f64>,
        mu: &[f64],
    ) -> Result<(), LcpError> {
        let (previous, pairs) = (self.lcp.matrix_version, self.pairs());
        self.assemble(q, r, mu)?;
        if self.pairs() == pairs {
            self.lcp.continues = Some(previous);
        }
        Ok(())
    }

    /// Replace only the right-hand side `r = (Rn, Rt)` (length `2nc`),
    /// e.g. for the second LCP of a step; no allocation.
    ///
    /// # Errors
    /// [`LcpError::InvalidProblem`] on a length mismatch, non-finite
    /// entries, or a force scale that overflows or underflows (then `self`
    /// is unchanged).
    pub fn set_rhs(&mut self, r: ColRef<'_, f64>) -> Result<(), LcpError> {
        check_rhs(self.pairs(), r)?;
        check_scales(r, self.qmax)?;
        self.write_rhs(r);
        Ok(())
    }

    fn write_rhs(&mut self, r: ColRef<'_, f64>) {
        let nc = self.pairs();
        for j in 0..nc {
            self.lcp.q[3 * j] = r[j];
            self.lcp.q[3 * j + 1] = r[nc + j];
            self.lcp.q[3 * j + 2] = 0.0;
        }
        // The covering vector in natural units: lengths s_L, forces s_F.
        let (sl, sf) = (self.length_scale(), self.force_scale());
        let c = self.lcp.covering.get_or_insert_with(Vec::new);
        c.clear();
        for _ in 0..nc {
            c.extend_from_slice(&[sl, sl, sf]);
        }
    }

    /// The number of contact pairs.
    pub fn pairs(&self) -> usize {
        self.mu.len()
    }

    /// The LCP (dimension `3 nc`, block sizes all 3).
    pub fn lcp(&self) -> &Lcp {
        &self.lcp
    }

    /// The friction coefficients.
    pub fn mu(&self) -> &[f64] {
        &self.mu
    }

    /// The length scale `s_L = max |r|` (1 if `r = 0`).
    pub fn length_scale(&self) -> f64 {
        let q = self.lcp.q();
        let m = (0..q.nrows()).fold(0.0f64, |m, i| m.max(q[i].abs()));
        if m > 0.0 {
            m
        } else {
            1.0
        }
    }

    /// The force scale `s_F = s_L / max |Q|` (with `max |Q| := 1` if `Q = 0`).
    pub fn force_scale(&self) -> f64 {
        let qm = if self.qmax > 0.0 { self.qmax } else { 1.0 };
        self.length_scale() / qm
    }

    /// The relative tolerance of the pair classification (default `1e-9`).
    pub fn status_tolerance(&self) -> f64 {
        self.status_tolerance
    }

    /// Set the relative tolerance of the pair classification.
    ///
    /// # Errors
    /// [`LcpError::InvalidParameter`] unless `0 < tol < 1`.
    pub fn set_status_tolerance(&mut self, tol: f64) -> Result<(), LcpError> {
        if !(tol > 0.0 && tol < 1.0) {
            return Err(LcpError::InvalidParameter {
                name: "FrictionalContactLcp::status_tolerance",
                value: tol,
            });
        }
        self.status_tolerance = tol;
        Ok(())
    }

    /// Map a solution back to contact quantities, written into `out`
    /// (its vectors are resized, allocating only when too small).
    ///
    /// `Pn_j = z[3j]`, `Pt_j = 2 z[3j+1] - mu_j Pn_j`, `gap3_j = w[3j]`,
    /// `slip3_j = w[3j+1] - z[3j+2]`. A pair is in contact iff
    /// `Pn_j > tol s_F`; a pair in contact slips iff `|slip3_j| > tol s_L`
    /// or `mu_j = 0`, and sticks otherwise. A solution of another
    /// dimension gives empty vectors.
    pub fn contact_solution(&self, solution: &LcpSolution, out: &mut ContactSolution) {
        let nc = if solution.dim() == 3 * self.pairs() {
            self.pairs()
        } else {
            0
        };
        let (z, w) = (solution.z(), solution.w());
        out.normal_force.resize(nc, 0.0);
        out.tangential_force.resize(nc, 0.0);
        out.gap.resize(nc, 0.0);
        out.slip.resize(nc, 0.0);
        out.status.resize(nc, PairStatus::Open);
        let tol = self.status_tolerance;
        let (sl, sf) = (self.length_scale(), self.force_scale());
        for j in 0..nc {
            let pn = z[3 * j];
            let slip = w[3 * j + 1] - z[3 * j + 2];
            out.normal_force[j] = pn;
            out.tangential_force[j] = 2.0 * z[3 * j + 1] - self.mu[j] * pn;
            out.gap[j] = w[3 * j];
            out.slip[j] = slip;
            out.status[j] = if pn <= tol * sf {
                PairStatus::Open
            } else if slip.abs() > tol * sl || self.mu[j] == 0.0 {
                PairStatus::Slip
            } else {
                PairStatus::Stick
            };
        }
    }

    /// The residual of `docs/theory.md`: with lengths scaled by `s_L` and
    /// forces by `s_F` (`z = (Pn, Tp, Sm)` is force, force, length;
    /// `w = (gap3, Sp, Tm)` length, length, force), `max_i |min(z~_i, w~_i)|`.
    /// Returns `+inf` for a solution of another dimension or with
    /// non-finite entries.
    pub fn residual(&self, solution: &LcpSolution) -> f64 {
        let n = 3 * self.pairs();
        if solution.dim() != n {
            return f64::INFINITY;
        }
        let (sl, sf) = (self.length_scale(), self.force_scale());
        let (z, w) = (solution.z(), solution.w());
        let mut r: f64 = 0.0;
        for i in 0..n {
            let (zs, ws) = match i % 3 {
                0 => (sf, sl),
                1 => (sf, sl),
                _ => (sl, sf),
            };
            let v = (z[i] / zs).min(w[i] / ws).abs();
            if !v.is_finite() {
                return f64::INFINITY;
            }
            r = r.max(v);
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{Col, Mat};

    /// Found by the long fuzz run: `r = 1.8e308` with `Q = 2.2e-308` made
    /// the force scale infinite.
    #[test]
    fn overflowing_force_scale_is_refused() {
        let q = Mat::from_fn(2, 2, |i, j| if i == j { f64::MIN_POSITIVE } else { 0.0 });
        let r = Col::from_fn(2, |i| [f64::MAX, 0.0][i]);
        let e = FrictionalContactLcp::new(q.as_ref(), r.as_ref(), &[1.0]).unwrap_err();
        assert!(e.to_string().contains("force scale"), "{e}");
        let ok = Col::from_fn(2, |i| [-1e-300, 0.0][i]);
        let mut f = FrictionalContactLcp::new(q.as_ref(), ok.as_ref(), &[1.0]).unwrap();
        let e = f.set_rhs(r.as_ref()).unwrap_err();
        assert!(e.to_string().contains("force scale"), "{e}");
        assert_eq!(f.length_scale(), 1e-300);
    }

    #[test]
    fn layout_of_one_pair() {
        // Qnn = 2, Qnt = 0.5, Qtt = 3; the lower-left block is not read.
        let q = Mat::from_fn(2, 2, |i, j| [[2.0, 0.5], [f64::NAN, 3.0]][i][j]);
        let r = Col::from_fn(2, |i| [-1.0, 0.25][i]);
        let f = FrictionalContactLcp::new(q.as_ref(), r.as_ref(), &[0.1]).unwrap();
        let a = f.lcp().matrix();
        let expect = [
            [2.0 - 0.05, 1.0, 0.0],
            [0.5 - 0.3, 6.0, 1.0],
            [0.1, -1.0, 0.0],
        ];
        for (i, row) in expect.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                assert!((a[(i, j)] - v).abs() < 1e-15, "({i},{j})");
            }
        }
        assert_eq!(f.lcp().block_sizes(), Some(&[3usize][..]));
        assert_eq!(f.length_scale(), 1.0);
        assert_eq!(f.force_scale(), 1.0 / 3.0);
    }

    #[test]
    fn rejects_bad_input() {
        let m = Mat::<f64>::zeros(4, 4);
        let c = Col::<f64>::zeros(4);
        let bad = Mat::<f64>::zeros(4, 3);
        assert!(FrictionalContactLcp::new(bad.as_ref(), c.as_ref(), &[0.1, 0.1]).is_err());
        assert!(FrictionalContactLcp::new(m.as_ref(), c.as_ref(), &[0.1, -0.1]).is_err());
        let short = Col::<f64>::zeros(2);
        assert!(FrictionalContactLcp::new(m.as_ref(), short.as_ref(), &[0.1, 0.1]).is_err());
        let mut f = FrictionalContactLcp::new(m.as_ref(), c.as_ref(), &[0.1, 0.2]).unwrap();
        let nan = Col::from_fn(4, |i| if i == 3 { f64::NAN } else { 0.0 });
        assert!(f.set_rhs(nan.as_ref()).is_err());
        assert!(f.set_status_tolerance(0.0).is_err());
    }
}
