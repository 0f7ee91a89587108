//! The equilibrated problem Lemke's method pivots on: `D1 A D2` by Ruiz's
//! iteration, `q` normalised, and the covering vector in the same units.

use super::super::Lcp;
use crate::kernels;

/// Sweeps of Ruiz's equilibration at most, and the tolerance (on
/// `|ln factor|`) that ends it earlier. A few sweeps remove gross scaling
/// (measured: more sweeps change neither robustness nor pivot counts,
/// but cost `2 n^2` each).
const RUIZ_SWEEPS: usize = 2;
const RUIZ_TOL: f64 = 0.1;

/// The equilibrated problem, kept between solves of the same matrix.
#[derive(Clone, Default)]
pub(super) struct ScaledProblem {
    /// The dimension.
    pub(super) n: usize,
    /// Equilibrated `A` (column-major, leading dimension `n`).
    pub(super) a: Vec<f64>,
    /// Equilibrated, normalised `q`.
    pub(super) q: Vec<f64>,
    /// Equilibrated covering vector (the column of `z0` is `-cover`).
    pub(super) cover: Vec<f64>,
    /// Row and column factors: `a = diag(row_factors) A diag(column_factors)`,
    /// `q = diag(row_factors) q / sigma`.
    pub(super) row_factors: Vec<f64>,
    pub(super) column_factors: Vec<f64>,
    pub(super) sigma: f64,
    /// The problem (matrix version and dimension) whose equilibrated `A`
    /// and factors are held: while it is the problem being solved only `q`
    /// is rescaled.
    pub(super) scaled: Option<(u64, usize)>,
    /// Whether the factors were carried over from the matrix this one
    /// [continues](super::super::Lcp::continuing) instead of computed for
    /// it ([`scale`](Self::scale) with `carry`).
    pub(super) carried: bool,
    /// Counts the equilibrations computed afresh: the factors of two
    /// problems are the same while it is.
    pub(super) equilibration: u64,
    // Ruiz's iteration: the row and column maxima and the row factors of
    // the sweep.
    row_max: Vec<f64>,
    column_max: Vec<f64>,
    sweep_row_factors: Vec<f64>,
}

impl ScaledProblem {
    /// Room for problems of dimension up to `cap`.
    pub(super) fn reserve(&mut self, cap: usize) {
        self.a.resize(cap * cap, 0.0);
        for v in [
            &mut self.q,
            &mut self.cover,
            &mut self.row_factors,
            &mut self.column_factors,
            &mut self.row_max,
            &mut self.column_max,
            &mut self.sweep_row_factors,
        ] {
            v.resize(cap + 1, 0.0);
        }
    }

    /// Whether the equilibrated matrix is that of `lcp`.
    pub(super) fn holds(&self, lcp: &Lcp) -> bool {
        self.scaled == Some((lcp.matrix_version, self.n))
    }

    /// Copy and equilibrate the problem (of dimension `self.n`). Returns
    /// `false` if it is the matrix held already (then only `q` and the
    /// covering vector are rescaled), `true` if the matrix is new.
    ///
    /// With `carry`, a matrix that [continues](super::super::Lcp::continuing)
    /// the one held keeps its row and column factors (one pass over the
    /// matrix instead of Ruiz's sweeps; [`carried`](Self::carried) is then
    /// set), so that a factorization of the previous equilibrated matrix
    /// stays a preconditioner of the new one in the same coordinates.
    pub(super) fn scale(&mut self, lcp: &Lcp, covering: Option<&[f64]>, carry: bool) -> bool {
        let n = self.n;
        if self.holds(lcp) {
            self.scale_q(lcp, covering);
            return false;
        }
        let continued =
            matches!((self.scaled, lcp.continues), (Some((v, dim)), Some(c)) if v == c && dim == n);
        if carry && continued {
            self.carry(lcp);
            self.scale_q(lcp, covering);
            return true;
        }
        self.scaled = None;
        self.carried = false;
        self.equilibration += 1;
        let am = lcp.matrix();
        let (rs, cs) = (&mut self.row_factors[..n], &mut self.column_factors[..n]);
        rs.fill(1.0);
        cs.fill(1.0);
        let (rm, cm, fr) = (
            &mut self.row_max[..n],
            &mut self.column_max[..n],
            &mut self.sweep_row_factors[..n],
        );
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
        true
    }

    /// Copy the matrix of `lcp` with the factors held: `a = D1 A D2`.
    fn carry(&mut self, lcp: &Lcp) {
        let n = self.n;
        let am = lcp.matrix();
        let rs = &self.row_factors[..n];
        for j in 0..n {
            let cj = self.column_factors[j];
            let dst = &mut self.a[j * n..(j + 1) * n];
            match am.col(j).try_as_col_major() {
                Some(src) => {
                    for ((v, &x), &r) in dst.iter_mut().zip(src.as_slice()).zip(rs) {
                        *v = r * x * cj;
                    }
                }
                None => {
                    let src = am.col(j);
                    for (i, v) in dst.iter_mut().enumerate() {
                        *v = rs[i] * src[i] * cj;
                    }
                }
            }
        }
        self.scaled = Some((lcp.matrix_version, n));
        self.carried = true;
    }

    /// Forget the matrix held, so that the next [`scale`](Self::scale)
    /// equilibrates afresh.
    pub(super) fn forget(&mut self) {
        self.scaled = None;
    }

    /// `q` in the equilibrated problem, normalised, and the covering vector.
    fn scale_q(&mut self, lcp: &Lcp, covering: Option<&[f64]>) {
        let n = self.n;
        let rs = &self.row_factors[..n];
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
    pub(super) fn set_cover(&mut self, lcp: &Lcp, covering: Option<&[f64]>) {
        let n = self.n;
        match covering.or(lcp.covering_vector()) {
            Some(c) => {
                for i in 0..n {
                    self.cover[i] = self.row_factors[i] * c[i] / self.sigma;
                }
            }
            None => {
                for i in 0..n {
                    self.cover[i] = self.row_factors[i] / self.sigma;
                }
            }
        }
    }

    /// Replace the covering vector by all ones in the equilibrated problem
    /// (the unit-free fallback).
    pub(super) fn cover_equilibrated_ones(&mut self) {
        self.cover[..self.n].fill(1.0);
    }

    /// Column `j` of the equilibrated matrix, or the covering vector for
    /// `j == n` (the columns of the constraint matrix are the negatives).
    #[inline]
    pub(super) fn col(&self, j: usize) -> &[f64] {
        let n = self.n;
        if j < n {
            &self.a[j * n..(j + 1) * n]
        } else {
            &self.cover[..n]
        }
    }
}
