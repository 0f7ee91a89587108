//! The elimination of the free rigid-mode amplitudes from the static LCP
//! (`docs/theory.md`, "Bodies that only contact holds").
//!
//! The mixed problem is
//!
//! ```text
//! w = A z + B a + q,   0 = C z + h,   z, w >= 0,  z . w = 0,  a free
//! ```
//!
//! (`A`, `q` the frictional LCP of the pairs, `a` the amplitudes of the
//! free rigid modes, `B = d w / d a`, `C z + h` the resultant on the
//! modes). It is turned into an ordinary LCP of the same dimension as the
//! pairs' by one principal pivot on `k` chosen unknowns `S` (normal forces
//! or tangential `Tp` of pairs) together with the `k` amplitudes and the
//! `k` equilibrium rows: the pivot block `[[A_SS, B_S], [C_S, 0]]` is
//! invertible when `B_S` and `C_S` are, and its inverse is explicit,
//! `[[0, C_S^-1], [B_S^-1, -B_S^-1 A_SS C_S^-1]]`. The new unknowns are
//! `(z_N, w_S)`, the new values `(w_N, z_S)`: complementary pairs are
//! exchanged, not created, so the result is again an LCP, without the
//! `a = a+ - a-` split (whose two columns are opposite, which makes every
//! basis degenerate) and with equilibrium exact by construction: `z_S` is
//! computed from it. This is what "pivot the free variables into the basis
//! first and never let them leave" does, done once in closed form.

use faer::Mat;

use crate::linalg::invert_small;

/// "No position".
const NONE: usize = usize::MAX;

/// Relative size below which a direction counts as not reached (rank
/// decisions on dimensionless mode rows, whose largest entry is about 1).
const RANK_TOLERANCE: f64 = 1e-9;

/// The singularity test of the inversions of `B_S V` and `V^T C_S`,
/// relative to their largest entry.
const PIVOT_TOLERANCE: f64 = 1e-12;

/// The smallest relative remainder of a choice of `S` among the previously
/// loaded pairs (against the best choice's 1 for well-separated pairs): a
/// worse one would make `B_S`, `C_S` badly conditioned, and the choice
/// among all candidates is taken instead.
const PREFERRED_SCORE: f64 = 1e-3;

/// The choice of `S`, the basis of the reachable modal combinations, and
/// the parts of the principal pivot that depend only on the contact rows.
#[derive(Debug)]
pub(super) struct Reduction {
    /// `r x k` (stored `r x r`): orthonormal columns spanning the modal
    /// combinations that some pair can act on (`a = V b`).
    v: Mat<f64>,
    k: usize,
    /// The exchanged unknowns (LCP indices, `3 j` or `3 j + 1`).
    sel: Vec<usize>,
    /// Per LCP index: its place in `sel`, or `NONE`.
    position: Vec<usize>,
    /// `B V` (`n x k`).
    bv: Mat<f64>,
    /// `X = (C_S)^-1 C` in the reduced modes (`k x n`; `X[:, S] = I`).
    x: Mat<f64>,
    /// `(B_S V)^-1` and `(V^T C_S)^-1` (`k x k`).
    b_inv: Mat<f64>,
    c_inv: Mat<f64>,
    /// `W = B_S^-1 (A_SS X - A_S.)` (`k x n`), per solve.
    w: Mat<f64>,
    /// `y = C_S^-1 V^T h`, `u = B_S^-1 (A_SS y - q_S)`, per solve.
    y: Vec<f64>,
    u: Vec<f64>,
    /// Scratch: `2 k x 2 k` for the inversions, `r`-vectors.
    scratch: Mat<f64>,
    eb: Mat<f64>,
    ec: Mat<f64>,
    vec_r: [Vec<f64>; 2],
}

impl Reduction {
    /// Workspaces for `r` modes and `n` LCP unknowns (allocates once).
    pub(super) fn new(r: usize, n: usize) -> Reduction {
        Reduction {
            v: Mat::zeros(r, r),
            k: 0,
            sel: Vec::with_capacity(r),
            position: vec![NONE; n],
            bv: Mat::zeros(n, r),
            x: Mat::zeros(r, n),
            b_inv: Mat::zeros(r, r),
            c_inv: Mat::zeros(r, r),
            w: Mat::zeros(r, n),
            y: vec![0.0; r],
            u: vec![0.0; r],
            scratch: Mat::zeros(r, 2 * r),
            eb: Mat::zeros(r, r),
            ec: Mat::zeros(r, r),
            vec_r: [vec![0.0; r], vec![0.0; r]],
        }
    }

    /// From `g` (`2 nc x r`: `Gn` rows then `Gt` rows) and the friction
    /// coefficients: the reachable modal space, the exchanged unknowns and
    /// the fixed parts of the pivot. `false` if no choice of `S` makes
    /// both `B_S` and `C_S` invertible (then nothing is usable).
    ///
    /// `loaded[j]`, when given, says that pair `j` carried a normal force
    /// in the previous solution (a repeat solve, a load step): `S` is then
    /// chosen among those pairs if they can make a well-conditioned
    /// choice, so that Lemke's method starts from a basis of the previous
    /// solution's pairs. Chosen geometrically instead, `S` can hold a pair
    /// that is open at the solution (a block resting on one corner of a
    /// tilted plane, `S` the two end pairs): its exchanged `z_S` is zero
    /// and its `Sp`, `Sm` free: the basis of that equilibrium is
    /// degenerate, and Lemke's path from it can end on a ray.
    pub(super) fn select(&mut self, g: &Mat<f64>, mu: &[f64], loaded: Option<&[bool]>) -> bool {
        let nc = mu.len();
        let r = g.ncols();
        let n = 3 * nc;
        self.k = 0;
        self.sel.clear();
        self.position.iter_mut().for_each(|p| *p = NONE);
        if r == 0 {
            return true;
        }
        // The rows of B and of C for LCP unknown i, over the modes.
        let b_of = |i: usize, m: usize| match i % 3 {
            0 => g[(i / 3, m)],
            1 => g[(nc + i / 3, m)],
            _ => 0.0,
        };
        let c_of = |i: usize, m: usize| match i % 3 {
            0 => g[(i / 3, m)] - mu[i / 3] * g[(nc + i / 3, m)],
            1 => 2.0 * g[(nc + i / 3, m)],
            _ => 0.0,
        };
        // Candidates: every normal force, and Tp of pairs with friction
        // (a frictionless pair's tangential force is zero).
        let candidate = |i: usize| i % 3 == 0 || (i % 3 == 1 && mu[i / 3] > 0.0);
        let norm_of = |f: &dyn Fn(usize, usize) -> f64| {
            (0..n)
                .filter(|&i| candidate(i))
                .map(|i| (0..r).map(|m| f(i, m) * f(i, m)).sum::<f64>().sqrt())
                .fold(0.0f64, f64::max)
        };
        let (bmax, cmax) = (norm_of(&b_of), norm_of(&c_of));
        if bmax == 0.0 || cmax == 0.0 {
            return true;
        }
        // 1. V: an orthonormal basis of the span of the candidates' B rows
        // (greedy Gram-Schmidt, the largest remainder first).
        let [res, _] = &mut self.vec_r;
        let mut k = 0;
        while k < r {
            let mut best = (0.0, NONE);
            for i in (0..n).filter(|&i| candidate(i)) {
                let norm = remainder(|m| b_of(i, m), &self.v, k, res);
                if norm > best.0 {
                    best = (norm, i);
                }
            }
            if best.1 == NONE || best.0 <= RANK_TOLERANCE * bmax {
                break;
            }
            let norm = remainder(|m| b_of(best.1, m), &self.v, k, res);
            for m in 0..r {
                self.v[(m, k)] = res[m] / norm;
            }
            k += 1;
        }
        self.k = k;
        if k == 0 {
            return true;
        }
        // 2. S: k candidates whose B and C rows, in the coordinates of V,
        // are both as independent as possible (greedy on the smaller of the
        // two remainders): among the loaded pairs first, if given and if
        // they make a choice no worse than `PREFERRED_SCORE`, else among
        // all.
        let [bk, ck] = &mut self.vec_r;
        let attempts: &[Option<&[bool]>] = if loaded.is_some() {
            &[loaded, None]
        } else {
            &[None]
        };
        for (attempt, restrict) in attempts.iter().enumerate() {
            let threshold = if restrict.is_some() {
                PREFERRED_SCORE
            } else {
                RANK_TOLERANCE
            };
            self.sel.clear();
            self.position.iter_mut().for_each(|p| *p = NONE);
            let mut complete = true;
            for s in 0..k {
                let mut best = (0.0, NONE);
                for i in (0..n).filter(|&i| {
                    candidate(i)
                        && self.position[i] == NONE
                        && restrict.is_none_or(|l| l.get(i / 3).copied().unwrap_or(false))
                }) {
                    for t in 0..k {
                        bk[t] = (0..r).map(|m| self.v[(m, t)] * b_of(i, m)).sum();
                        ck[t] = (0..r).map(|m| self.v[(m, t)] * c_of(i, m)).sum();
                    }
                    let nb = remainder_in(bk, &self.eb, s, k);
                    let nc_ = remainder_in(ck, &self.ec, s, k);
                    let score = (nb / bmax).min(nc_ / cmax);
                    if score > best.0 {
                        best = (score, i);
                    }
                }
                if best.1 == NONE || best.0 <= threshold {
                    complete = false;
                    break;
                }
                let i = best.1;
                for t in 0..k {
                    bk[t] = (0..r).map(|m| self.v[(m, t)] * b_of(i, m)).sum();
                    ck[t] = (0..r).map(|m| self.v[(m, t)] * c_of(i, m)).sum();
                }
                let nb = remainder_in(bk, &self.eb, s, k);
                let nc_ = remainder_in(ck, &self.ec, s, k);
                for t in 0..k {
                    self.eb[(t, s)] = bk[t] / nb;
                    self.ec[(t, s)] = ck[t] / nc_;
                }
                self.position[i] = s;
                self.sel.push(i);
            }
            if complete {
                break;
            }
            if attempt + 1 == attempts.len() {
                self.sel.clear();
                self.position.iter_mut().for_each(|p| *p = NONE);
                return false;
            }
        }
        // 3. B V, C in the reduced modes, the inverses, X.
        for i in 0..n {
            for t in 0..k {
                self.bv[(i, t)] = (0..r).map(|m| b_of(i, m) * self.v[(m, t)]).sum();
                self.x[(t, i)] = (0..r).map(|m| self.v[(m, t)] * c_of(i, m)).sum();
            }
        }
        // (B_S V)^-1 and (V^T C_S)^-1.
        for s in 0..k {
            for t in 0..k {
                self.b_inv[(s, t)] = self.bv[(self.sel[s], t)];
                self.c_inv[(t, s)] = self.x[(t, self.sel[s])];
            }
        }
        if !invert_small(&mut self.b_inv, k, &mut self.scratch, PIVOT_TOLERANCE)
            || !invert_small(&mut self.c_inv, k, &mut self.scratch, PIVOT_TOLERANCE)
        {
            self.k = 0;
            self.sel.clear();
            self.position.iter_mut().for_each(|p| *p = NONE);
            return false;
        }
        // X = C_S^-1 C (the C of the reduced modes is in `x` now).
        let [col, _] = &mut self.vec_r;
        for i in 0..n {
            for t in 0..k {
                col[t] = self.x[(t, i)];
            }
            for s in 0..k {
                self.x[(s, i)] = (0..k).map(|t| self.c_inv[(s, t)] * col[t]).sum();
            }
        }
        true
    }

    /// The part of the modal load `h` (per mode) that no pair can act on,
    /// and the size of `h`: `(|h - V V^T h|, |h|)`.
    pub(super) fn unreachable_load(&mut self, h: &[f64]) -> (f64, f64) {
        let r = h.len();
        let [res, _] = &mut self.vec_r;
        let norm = remainder(|m| h[m], &self.v, self.k, res);
        let _ = r;
        let size = h.iter().map(|x| x * x).sum::<f64>().sqrt();
        (norm, size)
    }

    /// Write into `out_matrix`, `out_q` (`n x n`, `n`) the LCP in the
    /// unknowns `(z_N, w_S)` from the pairs' `a`, `q` and the modal load
    /// `h`.
    pub(super) fn transform(
        &mut self,
        a: faer::MatRef<'_, f64>,
        q: faer::ColRef<'_, f64>,
        h: &[f64],
        out_matrix: &mut Mat<f64>,
        out_q: &mut faer::Col<f64>,
    ) {
        let n = q.nrows();
        let k = self.k;
        let r = h.len();
        if k == 0 {
            for c in 0..n {
                for i in 0..n {
                    out_matrix[(i, c)] = a[(i, c)];
                }
                out_q[c] = q[c];
            }
            return;
        }
        let sel = &self.sel;
        // y = C_S^-1 V^T h.
        let [hv, _] = &mut self.vec_r;
        for t in 0..k {
            hv[t] = (0..r).map(|m| self.v[(m, t)] * h[m]).sum();
        }
        for s in 0..k {
            self.y[s] = (0..k).map(|t| self.c_inv[(s, t)] * hv[t]).sum();
        }
        // W = B_S^-1 (A_SS X - A_S.), u = B_S^-1 (A_SS y - q_S).
        let [pre, _] = &mut self.vec_r;
        for c in 0..n {
            for s in 0..k {
                pre[s] = (0..k)
                    .map(|t| a[(sel[s], sel[t])] * self.x[(t, c)])
                    .sum::<f64>()
                    - a[(sel[s], c)];
            }
            for s in 0..k {
                self.w[(s, c)] = (0..k).map(|t| self.b_inv[(s, t)] * pre[t]).sum();
            }
        }
        for s in 0..k {
            pre[s] = (0..k).map(|t| a[(sel[s], sel[t])] * self.y[t]).sum::<f64>() - q[sel[s]];
        }
        for s in 0..k {
            self.u[s] = (0..k).map(|t| self.b_inv[(s, t)] * pre[t]).sum();
        }
        for c in 0..n {
            match self.position[c] {
                NONE => {
                    for i in 0..n {
                        out_matrix[(i, c)] = match self.position[i] {
                            NONE => {
                                let mut v = a[(i, c)];
                                for s in 0..k {
                                    v += self.bv[(i, s)] * self.w[(s, c)]
                                        - a[(i, sel[s])] * self.x[(s, c)];
                                }
                                v
                            }
                            s => -self.x[(s, c)],
                        };
                    }
                }
                s => {
                    for i in 0..n {
                        out_matrix[(i, c)] = match self.position[i] {
                            NONE => (0..k).map(|t| self.bv[(i, t)] * self.b_inv[(t, s)]).sum(),
                            _ => 0.0,
                        };
                    }
                }
            }
        }
        for i in 0..n {
            out_q[i] = match self.position[i] {
                NONE => {
                    let mut v = q[i];
                    for s in 0..k {
                        v += self.bv[(i, s)] * self.u[s] - a[(i, sel[s])] * self.y[s];
                    }
                    v
                }
                s => -self.y[s],
            };
        }
    }

    /// From the solution `zp` of the transformed LCP: the pairs' unknowns
    /// `z` (`n`) and the amplitudes `amplitude` (`r`, per mode).
    pub(super) fn recover(&self, zp: &[f64], z: &mut [f64], amplitude: &mut [f64]) {
        let n = zp.len();
        z.copy_from_slice(zp);
        amplitude.iter_mut().for_each(|x| *x = 0.0);
        let k = self.k;
        for s in 0..k {
            // z_S from equilibrium, then b = B_S^-1 w_S + W_N z_N + u.
            let mut zs = -self.y[s];
            let mut b = self.u[s];
            for c in (0..n).filter(|&c| self.position[c] == NONE) {
                zs -= self.x[(s, c)] * zp[c];
                b += self.w[(s, c)] * zp[c];
            }
            for t in 0..k {
                b += self.b_inv[(s, t)] * zp[self.sel[t]];
            }
            z[self.sel[s]] = zs;
            for (m, x) in amplitude.iter_mut().enumerate() {
                *x += self.v[(m, s)] * b;
            }
        }
    }

    /// The exchanged unknowns `S` (LCP indices, `3 j` for `Pn_j`, `3 j + 1`
    /// for `Tp_j`).
    pub(super) fn exchanged(&self) -> &[usize] {
        &self.sel
    }

    /// Whether LCP unknown `i` is one of the exchanged ones (its value in
    /// the transformed LCP is `w_i`, and its row is a force).
    pub(super) fn is_exchanged(&self, i: usize) -> bool {
        self.position[i] != NONE
    }
}

/// `|x - V_k V_k^T x|` for the first `k` columns of `v` (orthonormal), the
/// remainder written to `out`.
fn remainder(x: impl Fn(usize) -> f64, v: &Mat<f64>, k: usize, out: &mut [f64]) -> f64 {
    let r = out.len();
    for (m, o) in out.iter_mut().enumerate() {
        *o = x(m);
    }
    for t in 0..k {
        let d: f64 = (0..r).map(|m| v[(m, t)] * out[m]).sum();
        for m in 0..r {
            out[m] -= d * v[(m, t)];
        }
    }
    out.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// In place: the remainder of `x[..k]` after the first `s` columns of `e`
/// (orthonormal, in `R^k`); its norm.
fn remainder_in(x: &mut [f64], e: &Mat<f64>, s: usize, k: usize) -> f64 {
    for t in 0..s {
        let d: f64 = (0..k).map(|m| e[(m, t)] * x[m]).sum();
        for m in 0..k {
            x[m] -= d * e[(m, t)];
        }
    }
    x[..k].iter().map(|x| x * x).sum::<f64>().sqrt()
}
