//! The impact correction (eqs. 62-67, the solution procedure's steps 2
//! and 3): the impulses `Phi`, `Psi` of the pairs in contact after the
//! first LCP, the kinetic energy they change, and their effect `H I` on the
//! second LCP's right-hand side ([`Impulses`]), from the impulse system,
//! kept factored across changes of the pairs' classification by low-rank
//! updates ([`ImpulseSystem`]).
//!
//! The system is written for all `nc` pairs, unknowns `(Phi, Psi)`, one
//! row per unknown:
//!
//! ```text
//! pair in contact:   (Wnn Phi + Wnt Psi)_j = rhs_j                (eq. 65)
//! sticking:          (Wtn Phi + Wtt Psi)_j = rhs_(nc+j)           (eq. 66)
//! slipping:          w_jj (Psi_j - mu_j s_j Phi_j) = 0            (eq. 67)
//! open:              w_jj Phi_j = 0,  w_jj Psi_j = 0
//! ```
//!
//! (the constant rows scaled by the diagonal of `W`, to the size of the
//! others). The equations of the open pairs force their unknowns to zero,
//! so the solution is that of the paper's system on the pairs in contact.
//! A change of classification (a pair closes or opens, sticks or slips,
//! or its slip changes direction) replaces a few rows: with `A0` the
//! factored matrix and `A1 = A0 + E_R dR` (`R` the `k` changed rows,
//! `dR` their differences), the Sherman–Morrison–Woodbury formula
//!
//! ```text
//! A1^-1 b = x0 - Y (I + dR Y)^-1 dR x0,    x0 = A0^-1 b,   Y = A0^-1 E_R
//! ```
//!
//! costs `k` solves with `A0` and a `k x k` factorization instead of a new
//! `O(nc^3)` one. Beyond `k = 2 nc / 16` changed rows, or when the updated
//! solution's residual is not at round-off, `A1` is factored afresh and
//! becomes the new `A0`.
//!
//! When `W` itself changes (surface contact: the rows move with the
//! sliding at every step) but the classification does not, the factor of
//! the previous `W` is kept as a preconditioner: iterative refinement
//! `x += A0^-1 (b - A1 x)`, `O(nc^2)` per step, accepted on the same
//! residual test; if it does not converge quickly, `A1` is factored afresh.

use faer::Mat;

use crate::contact::{ContactSet, ContactSolution, PairStatus};
use crate::linalg::DenseLu;

use super::error::Failure;
use super::StepOutcome;

/// What the impulses of a step are computed from: the first LCP's
/// solution, the pairs' velocities and the state's size on the contact
/// DOFs.
pub(crate) struct ImpulseInputs<'a> {
    /// The first LCP's solution.
    pub(crate) first: &'a ContactSolution,
    /// `W = D M^-1 D^T`.
    pub(crate) w: &'a Mat<f64>,
    /// `Dn V1`, `Dt V1`.
    pub(crate) normal_velocity: &'a [f64],
    pub(crate) tangential_velocity: &'a [f64],
    /// `V1` on the contact DOFs.
    pub(crate) contact_velocity: &'a [f64],
    /// The contact DOFs and `U1`.
    pub(crate) contact_dofs: &'a [usize],
    pub(crate) displacement: &'a [f64],
    pub(crate) dt: f64,
}

/// The impact correction of a step: eqs. 65-67 for the pairs in contact,
/// solved with the kept [`ImpulseSystem`].
#[derive(Clone, Debug)]
pub(crate) struct Impulses {
    /// The pairs in contact after the first LCP.
    in_contact: Vec<usize>,
    /// What the system's matrix depends on besides `W`: per pair, open,
    /// sticking, or slipping (with the sign of its force).
    classes: Vec<PairClass>,
    /// The impulse system, factored and updated across steps.
    system: ImpulseSystem,
    /// The right-hand side of eqs. 65-67, then the impulses.
    rhs: Vec<f64>,
}

impl Impulses {
    /// Storage for `nc` pairs (allocated once).
    pub(crate) fn new(nc: usize) -> Impulses {
        Impulses {
            in_contact: Vec::with_capacity(nc),
            classes: Vec::with_capacity(nc),
            system: ImpulseSystem::new(nc),
            rhs: Vec::with_capacity(2 * nc),
        }
    }

    /// `W` changed: the system is factored afresh at the next solve.
    pub(crate) fn matrix_changed(&mut self) {
        self.system.invalidate();
    }

    /// Step 2: solve eqs. 65-67 for the impulses of the pairs in contact
    /// after the first LCP, into `outcome` (whose impulses are zero on
    /// entry) with the kinetic energy they change. Returns whether any
    /// impulse is nonzero.
    pub(crate) fn solve(
        &mut self,
        contact: &ContactSet,
        inputs: &ImpulseInputs<'_>,
        outcome: &mut StepOutcome,
    ) -> Result<bool, Failure> {
        let nc = contact.len();
        let first = inputs.first;
        self.in_contact.clear();
        self.in_contact
            .extend((0..nc).filter(|&j| first.status[j] != PairStatus::Open));
        let p = self.in_contact.len();
        if p == 0 {
            return Ok(false);
        }
        // The system for all pairs (see `ImpulseSystem`): rows of open and
        // slipping pairs have a zero right-hand side.
        let w = inputs.w;
        let gap0 = contact.gap0();
        let dt = inputs.dt;
        self.rhs.clear();
        self.rhs.resize(2 * nc, 0.0);
        for &j in &self.in_contact {
            self.rhs[j] = -inputs.normal_velocity[j] - (2.0 / dt) * gap0[j];
            if first.status[j] == PairStatus::Stick {
                self.rhs[nc + j] = -inputs.tangential_velocity[j];
            }
        }
        // Step 2 of the paper: "if Phi = Psi = 0, go to step 4". The
        // right-hand side is a velocity; in persistent contact it is zero up
        // to the round-off of the state (the previous step made the normal
        // velocity of the pairs in contact vanish), and then so are the
        // impulses.
        let mut state_scale: f64 = 0.0;
        for (l, &d) in inputs.contact_dofs.iter().enumerate() {
            state_scale = state_scale
                .max(inputs.contact_velocity[l].abs())
                .max(inputs.displacement[d].abs() / dt);
        }
        let negligible = 1e3 * f64::EPSILON * state_scale;
        if self.rhs.iter().all(|r| r.abs() <= negligible) {
            return Ok(false);
        }
        // The matrix depends only on W and on which pairs are in contact,
        // stick or slip (and in which direction): its factor is kept, and
        // updated when a few pairs change class.
        self.classes.clear();
        self.classes.extend((0..nc).map(|j| match first.status[j] {
            PairStatus::Open => PairClass::Open,
            PairStatus::Stick => PairClass::Stick,
            _ => PairClass::Slip(sign_of(first.tangential_force[j])),
        }));
        let before = self.system.factorizations;
        self.system
            .solve(w, contact.friction(), &self.classes, &mut self.rhs)
            .map_err(|_| Failure::SingularImpulseSystem { pairs: p })?;
        outcome.factorizations += self.system.factorizations - before;
        // (The impulses of the open pairs stay zero, as `step` set them.)
        let mut any = false;
        for &j in &self.in_contact {
            let (phi, psi) = (self.rhs[j], self.rhs[nc + j]);
            outcome.normal_impulse[j] = phi;
            outcome.tangential_impulse[j] = psi;
            any |= phi != 0.0 || psi != 0.0;
        }
        // Kinetic energy change of the jump: V1^T D^T I + I^T W I / 2.
        let mut change = 0.0;
        for &j in &self.in_contact {
            let (phi, psi) = (outcome.normal_impulse[j], outcome.tangential_impulse[j]);
            change += inputs.normal_velocity[j] * phi + inputs.tangential_velocity[j] * psi;
            let mut w_times = (0.0, 0.0);
            for &k in &self.in_contact {
                let (phik, psik) = (outcome.normal_impulse[k], outcome.tangential_impulse[k]);
                w_times.0 += w[(j, k)] * phik + w[(j, nc + k)] * psik;
                w_times.1 += w[(nc + j, k)] * phik + w[(nc + j, nc + k)] * psik;
            }
            change += 0.5 * (phi * w_times.0 + psi * w_times.1);
        }
        outcome.impulse_energy_change = change;
        Ok(any)
    }

    /// Step 3's right-hand side: `Rn += Hnn Phi + Hnt Psi`,
    /// `Rt += Htn Phi + Htt Psi` with the impulses of `outcome`.
    pub(crate) fn shift_lcp_rhs(
        h: &Mat<f64>,
        outcome: &StepOutcome,
        rn: &mut [f64],
        rt: &mut [f64],
    ) {
        let nc = rn.len();
        for j in 0..nc {
            let (mut dn, mut dt_) = (0.0, 0.0);
            for k in 0..nc {
                let (phi, psi) = (outcome.normal_impulse[k], outcome.tangential_impulse[k]);
                dn += h[(j, k)] * phi + h[(j, nc + k)] * psi;
                dt_ += h[(nc + j, k)] * phi + h[(nc + j, nc + k)] * psi;
            }
            rn[j] += dn;
            rt[j] += dt_;
        }
    }
}

/// -1, 0 or +1 (the sign in eq. 67; zero for a zero force).
fn sign_of(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// How a pair enters the impulse system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PairClass {
    /// Not in contact: no impulse.
    Open,
    /// In contact and sticking (eqs. 65, 66).
    Stick,
    /// In contact and slipping, with the sign of its tangential force
    /// (eqs. 65, 67).
    Slip(i8),
}

/// The factored impulse system and its low-rank correction.
#[derive(Clone, Debug)]
pub(crate) struct ImpulseSystem {
    nc: usize,
    /// The factor of `A0`, valid for `base` when `factored`.
    lu: DenseLu,
    base: Vec<PairClass>,
    factored: bool,
    /// The correction for the classification `corrected` (rows `changed`).
    corrected: Vec<PairClass>,
    correction_valid: bool,
    changed: Vec<usize>,
    /// `Y = A0^-1 E_R` (`2 nc x limit`, the first `k` columns used).
    y: Mat<f64>,
    /// `dR`, one changed row per row (`limit x 2 nc`).
    delta: Mat<f64>,
    /// `I + dR Y`.
    small: DenseLu,
    limit: usize,
    /// Fresh factorizations so far (for tests and diagnostics).
    pub(crate) factorizations: usize,
    /// `W` changed since `lu` was factored (the rows moved): `lu` is then
    /// only a preconditioner for the system of `base` (see
    /// [`refine_stale`](Self::refine_stale)).
    stale: bool,
    row: Vec<f64>,
    other: Vec<f64>,
    x: Vec<f64>,
    t: Vec<f64>,
}

impl ImpulseSystem {
    /// Storage for `nc` pairs (allocated once).
    pub(crate) fn new(nc: usize) -> ImpulseSystem {
        let size = 2 * nc;
        let limit = (size / 16).max(4).min(size.max(1));
        ImpulseSystem {
            nc,
            lu: DenseLu::with_capacity(size),
            base: vec![PairClass::Open; nc],
            factored: false,
            corrected: vec![PairClass::Open; nc],
            correction_valid: false,
            changed: Vec::with_capacity(limit),
            y: Mat::zeros(size, limit),
            delta: Mat::zeros(limit, size),
            small: DenseLu::with_capacity(limit),
            limit,
            factorizations: 0,
            stale: false,
            row: vec![0.0; size],
            other: vec![0.0; size],
            x: vec![0.0; size],
            t: vec![0.0; limit],
        }
    }

    /// `W` changed: the factor is kept as a preconditioner (see
    /// [`refine_stale`](Self::refine_stale)), the correction is dropped.
    pub(crate) fn invalidate(&mut self) {
        self.stale = self.factored;
        self.correction_valid = false;
    }

    /// Solve the system of the classification `classes` for `rhs` (length
    /// `2 nc`, zero on the rows of open and slipping pairs), in place.
    /// `Err(())` if the system is singular.
    pub(crate) fn solve(
        &mut self,
        w: &Mat<f64>,
        mu: &[f64],
        classes: &[PairClass],
        rhs: &mut [f64],
    ) -> Result<(), ()> {
        let size = 2 * self.nc;
        if !self.factored {
            return self.factor_and_solve(w, mu, classes, rhs);
        }
        if self.stale {
            let same_rows = (0..size)
                .all(|r| row_kind(classes, r, self.nc) == row_kind(&self.base, r, self.nc));
            if same_rows && self.refine_stale(w, mu, classes, rhs) {
                return Ok(());
            }
            return self.factor_and_solve(w, mu, classes, rhs);
        }
        // The rows that differ from the factored matrix's.
        self.changed.clear();
        let mut too_many = false;
        for r in 0..size {
            if row_kind(classes, r, self.nc) != row_kind(&self.base, r, self.nc) {
                if self.changed.len() == self.limit {
                    too_many = true;
                    break;
                }
                self.changed.push(r);
            }
        }
        if too_many {
            return self.factor_and_solve(w, mu, classes, rhs);
        }
        if self.changed.is_empty() {
            self.lu.solve_in_place(rhs);
            return Ok(());
        }
        let k = self.changed.len();
        if !(self.correction_valid && self.corrected == classes) {
            self.correction_valid = false;
            for (i, &r) in self.changed.iter().enumerate() {
                fill_row(w, mu, classes, r, self.nc, &mut self.row);
                fill_row(w, mu, &self.base, r, self.nc, &mut self.other);
                for c in 0..size {
                    self.delta[(i, c)] = self.row[c] - self.other[c];
                }
                let column = self
                    .y
                    .col_mut(i)
                    .try_as_col_major_mut()
                    .expect("contiguous");
                let column = column.as_slice_mut();
                column.iter_mut().for_each(|v| *v = 0.0);
                column[r] = 1.0;
                self.lu.solve_in_place(column);
            }
            let mut s = self.small.matrix_mut(k);
            for a in 0..k {
                for b in 0..k {
                    let mut v = if a == b { 1.0 } else { 0.0 };
                    for c in 0..size {
                        v += self.delta[(a, c)] * self.y[(c, b)];
                    }
                    s[(a, b)] = v;
                }
            }
            if self.small.factor().is_err() {
                return self.factor_and_solve(w, mu, classes, rhs);
            }
            self.corrected.copy_from_slice(classes);
            self.correction_valid = true;
        }
        // x = A0^-1 b - Y (I + dR Y)^-1 dR A0^-1 b.
        self.x.copy_from_slice(rhs);
        self.lu.solve_in_place(&mut self.x);
        for a in 0..k {
            let mut v = 0.0;
            for c in 0..size {
                v += self.delta[(a, c)] * self.x[c];
            }
            self.t[a] = v;
        }
        self.small.solve_in_place(&mut self.t[..k]);
        for b in 0..k {
            let tb = self.t[b];
            for c in 0..size {
                self.x[c] -= self.y[(c, b)] * tb;
            }
        }
        // The updated solution must solve A1 x = b to round-off (norm-wise:
        // the largest residual against the largest row of terms); else
        // factor afresh.
        let (mut residual, mut terms): (f64, f64) = (0.0, 0.0);
        for r in 0..size {
            fill_row(w, mu, classes, r, self.nc, &mut self.row);
            let (mut v, mut scale) = (rhs[r], rhs[r].abs());
            for c in 0..size {
                let term = self.row[c] * self.x[c];
                v -= term;
                scale += term.abs();
            }
            residual = residual.max(v.abs());
            terms = terms.max(scale);
        }
        if residual.is_nan() || residual > 1e-12 * terms {
            return self.factor_and_solve(w, mu, classes, rhs);
        }
        rhs.copy_from_slice(&self.x);
        Ok(())
    }

    /// The system of the classification the factor was made for, with the
    /// current `W` (changed since, by a small amount while contact rows
    /// slide): iterative refinement with the kept factor,
    /// `x += A0^-1 (b - A1 x)`, `O(nc^2)` per step instead of a fresh
    /// `O(nc^3)` factorization. Accepted, into `rhs`, when the residual
    /// passes the test of the low-rank update (`1e-12` of the largest row
    /// of terms); `false` (nothing written) when a step does not shrink it
    /// fourfold or after `STEPS` steps: then the caller factors afresh.
    fn refine_stale(
        &mut self,
        w: &Mat<f64>,
        mu: &[f64],
        classes: &[PairClass],
        rhs: &mut [f64],
    ) -> bool {
        const STEPS: usize = 12;
        let (nc, size) = (self.nc, 2 * self.nc);
        self.x.copy_from_slice(rhs);
        self.lu.solve_in_place(&mut self.x);
        let mut previous = f64::INFINITY;
        for _ in 0..=STEPS {
            // other = b - A1 x with the size of each row's terms: `W x`
            // by columns (contiguous) for the rows that are rows of `W`, the
            // constant rows (see `fill_row`) directly.
            self.other.fill(0.0);
            self.row.fill(0.0);
            for (c, &xc) in self.x.iter().enumerate() {
                if xc != 0.0 {
                    let column = w.col_as_slice(c);
                    crate::kernels::axpy_abs(&mut self.other, &mut self.row, column, xc, xc.abs());
                }
            }
            let (mut residual, mut terms): (f64, f64) = (0.0, 0.0);
            for r in 0..size {
                let j = if r < nc { r } else { r - nc };
                let full = match (r < nc, classes[j]) {
                    (_, PairClass::Open) => false,
                    (true, _) | (false, PairClass::Stick) => true,
                    (false, PairClass::Slip(_)) => false,
                };
                let (product, magnitude) = if full {
                    (self.other[r], self.row[r])
                } else {
                    let scale = if w[(r, r)] > 0.0 { w[(r, r)] } else { 1.0 };
                    let mut p = scale * self.x[r];
                    let mut m = p.abs();
                    if let (false, PairClass::Slip(sign)) = (r < nc, classes[j]) {
                        let t = -mu[j] * f64::from(sign) * scale * self.x[j];
                        p += t;
                        m += t.abs();
                    }
                    (p, m)
                };
                let v = rhs[r] - product;
                self.other[r] = v;
                residual = residual.max(v.abs());
                terms = terms.max(rhs[r].abs() + magnitude);
            }
            if residual <= 1e-12 * terms {
                rhs.copy_from_slice(&self.x);
                return true;
            }
            // (A NaN fails this test too.)
            if residual.is_nan() || residual > 0.25 * previous {
                return false;
            }
            previous = residual;
            self.lu.solve_in_place(&mut self.other);
            for (x, d) in self.x.iter_mut().zip(&self.other) {
                *x += d;
            }
        }
        false
    }

    fn factor_and_solve(
        &mut self,
        w: &Mat<f64>,
        mu: &[f64],
        classes: &[PairClass],
        rhs: &mut [f64],
    ) -> Result<(), ()> {
        let (nc, size) = (self.nc, 2 * self.nc);
        self.factored = false;
        self.stale = false;
        self.correction_valid = false;
        let mut a = self.lu.matrix_mut(size);
        for r in 0..size {
            fill_row(w, mu, classes, r, nc, &mut self.row);
            for c in 0..size {
                a[(r, c)] = self.row[c];
            }
        }
        self.factorizations += 1;
        self.lu.factor().map_err(|_| ())?;
        self.base.copy_from_slice(classes);
        self.factored = true;
        self.lu.solve_in_place(rhs);
        Ok(())
    }
}

/// What row `r` of the system is, for comparing two classifications: the
/// normal row depends only on whether the pair is open, the tangential
/// row on the whole class.
fn row_kind(classes: &[PairClass], r: usize, nc: usize) -> PairClass {
    if r < nc {
        match classes[r] {
            PairClass::Open => PairClass::Open,
            _ => PairClass::Stick,
        }
    } else {
        classes[r - nc]
    }
}

/// Row `r` of the system for `classes`, into `out` (length `2 nc`).
fn fill_row(w: &Mat<f64>, mu: &[f64], classes: &[PairClass], r: usize, nc: usize, out: &mut [f64]) {
    let j = if r < nc { r } else { r - nc };
    // The scale of the constant rows: the diagonal of W (positive for a
    // pair with a nonzero row of D), else 1.
    let scale = if w[(r, r)] > 0.0 { w[(r, r)] } else { 1.0 };
    let full = match (r < nc, classes[j]) {
        (_, PairClass::Open) => false,
        (true, _) => true,
        (false, PairClass::Stick) => true,
        (false, PairClass::Slip(_)) => false,
    };
    if full {
        for (c, o) in out.iter_mut().enumerate() {
            *o = w[(r, c)];
        }
        return;
    }
    out.iter_mut().for_each(|o| *o = 0.0);
    out[r] = scale;
    if let (false, PairClass::Slip(sign)) = (r < nc, classes[j]) {
        out[j] = -mu[j] * f64::from(sign) * scale;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A symmetric positive definite "W" for `nc` pairs.
    fn w_matrix(nc: usize) -> Mat<f64> {
        let size = 2 * nc;
        Mat::from_fn(size, size, |i, j| {
            let d = (i as f64 - j as f64).abs();
            if i == j {
                4.0 + (i % 3) as f64
            } else {
                (-(d)).exp() * if (i + j) % 2 == 0 { 1.0 } else { -0.5 }
            }
        })
    }

    /// The paper's system on the pairs in contact, solved densely.
    fn reference(w: &Mat<f64>, mu: &[f64], classes: &[PairClass], rhs: &[f64]) -> Vec<f64> {
        let nc = classes.len();
        let size = 2 * nc;
        let mut lu = DenseLu::with_capacity(size);
        let mut a = lu.matrix_mut(size);
        for r in 0..size {
            let mut row = vec![0.0; size];
            fill_row(w, mu, classes, r, nc, &mut row);
            for c in 0..size {
                a[(r, c)] = row[c];
            }
        }
        lu.factor().unwrap();
        let mut x = rhs.to_vec();
        lu.solve_in_place(&mut x);
        x
    }

    /// After `W` changed a little (the rows slid), the kept factor refines
    /// the new system to the accuracy of a fresh factorization without
    /// factoring; after a large change it factors afresh.
    #[test]
    fn a_changed_w_is_refined_with_the_kept_factor() {
        let nc = 30;
        let w = w_matrix(nc);
        let mu: Vec<f64> = (0..nc).map(|j| 0.1 + 0.01 * j as f64).collect();
        let classes: Vec<PairClass> = (0..nc)
            .map(|j| {
                if j % 3 == 0 {
                    PairClass::Stick
                } else {
                    PairClass::Slip(1)
                }
            })
            .collect();
        let rhs: Vec<f64> = (0..2 * nc)
            .map(|r| {
                let slip = r >= nc && matches!(classes[r - nc], PairClass::Slip(_));
                if slip {
                    0.0
                } else {
                    (r as f64 * 0.3).cos()
                }
            })
            .collect();
        let mut system = ImpulseSystem::new(nc);
        let mut x = rhs.clone();
        system.solve(&w, &mu, &classes, &mut x).unwrap();
        assert_eq!(system.factorizations, 1);
        let perturbed = |amount: f64| {
            Mat::from_fn(2 * nc, 2 * nc, |i, j| {
                w[(i, j)] * (1.0 + amount * ((i + j) as f64 * 0.37).sin())
            })
        };
        let check = |system: &mut ImpulseSystem, w: &Mat<f64>| {
            let expected = reference(w, &mu, &classes, &rhs);
            let mut x = rhs.clone();
            system.invalidate();
            system.solve(w, &mu, &classes, &mut x).unwrap();
            let scale = expected.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for (a, b) in x.iter().zip(&expected) {
                assert!((a - b).abs() <= 1e-11 * scale, "{a} vs {b}");
            }
        };
        for step in 1..=5 {
            check(&mut system, &perturbed(1e-3 * step as f64));
        }
        assert_eq!(system.factorizations, 1, "refined, not factored");
        check(&mut system, &perturbed(0.8));
        assert_eq!(system.factorizations, 2, "a large change factors afresh");
    }

    #[test]
    fn updated_solutions_match_fresh_factorizations() {
        let nc = 40;
        let w = w_matrix(nc);
        let mu: Vec<f64> = (0..nc).map(|j| 0.1 + 0.01 * j as f64).collect();
        let mut system = ImpulseSystem::new(nc);
        let mut classes: Vec<PairClass> = (0..nc)
            .map(|j| match j % 4 {
                0 => PairClass::Open,
                1 => PairClass::Stick,
                2 => PairClass::Slip(1),
                _ => PairClass::Slip(-1),
            })
            .collect();
        // A sequence of classifications, each a few pairs away from the
        // last, then one far away (a fresh factorization).
        for step in 0..12 {
            if step > 0 {
                let j = (7 * step) % nc;
                classes[j] = match classes[j] {
                    PairClass::Open => PairClass::Stick,
                    PairClass::Stick => PairClass::Slip(1),
                    PairClass::Slip(1) => PairClass::Slip(-1),
                    _ => PairClass::Open,
                };
            }
            if step == 8 {
                for c in classes.iter_mut().take(30) {
                    *c = PairClass::Stick;
                }
            }
            let rhs: Vec<f64> = (0..2 * nc)
                .map(|r| {
                    let j = r % nc;
                    let zero = classes[j] == PairClass::Open
                        || (r >= nc && matches!(classes[j], PairClass::Slip(_)));
                    if zero {
                        0.0
                    } else {
                        ((r + step) as f64 * 0.7).sin()
                    }
                })
                .collect();
            let expected = reference(&w, &mu, &classes, &rhs);
            let mut x = rhs.clone();
            system.solve(&w, &mu, &classes, &mut x).unwrap();
            let scale = expected.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for (a, b) in x.iter().zip(&expected) {
                assert!((a - b).abs() <= 1e-12 * scale, "step {step}: {a} vs {b}");
            }
            // An update, not a factorization, for one changed pair.
            if step <= 2 {
                assert_eq!(system.factorizations, 1, "step {step}");
            }
            // Open pairs get no impulse.
            for j in 0..nc {
                if classes[j] == PairClass::Open {
                    assert!(x[j].abs() <= 1e-14 * scale && x[nc + j].abs() <= 1e-14 * scale);
                }
            }
        }
        // Re-factored only when the changes pile up beyond the limit (5
        // rows here) and at the jump of step 8.
        assert!(
            system.factorizations <= 6,
            "{} factorizations",
            system.factorizations
        );
    }
}
