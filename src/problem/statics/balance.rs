//! Whether the loads on the free rigid-body modes balance: the check of a
//! recovered solution, and the distance of an unbalanced modal load to the
//! cone of contact forces, which tells a load that drives a rigid motion
//! (physics) from a solve that failed on a problem that has a solution
//! (numerics).
//!
//! The transformed LCP holds the free modes' equilibrium exactly (its
//! exchanged unknowns are computed from it, `reduction.rs`), so a solution
//! it accepted balances the loads up to round-off: a recovered solution
//! that does not is a numerical failure
//! ([`StaticError::NumericalImbalance`]), never a motion of the body. Only
//! the cone distance reports [`StaticError::NotInEquilibrium`].

use faer::Mat;

use crate::lcp::{Lcp, LcpError, LcpSolver, Lemke};

use super::rigid_modes::Mode;
use super::{RigidMotion, StaticError};

/// The largest imbalance of a free mode, relative to the terms of its load
/// and of the contact forces on it, that a recovered solution may have.
pub(super) const BALANCE_TOLERANCE: f64 = 1e-8;

/// The distance of the modal load to the cone of contact forces, relative
/// to the load, below which the loads count as balanced by some contact
/// forces (rigidly: the solver, not the model, failed).
const RIGIDLY_BALANCED: f64 = 1e-9;

/// The worst out-of-balance free mode of a solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Imbalance {
    /// The mode (index into the solver's modes).
    pub(super) mode: usize,
    /// `|h_m + G_m^T P| / (size of h_m's terms + sum |G_m^T P| terms)`.
    pub(super) residual: f64,
}

/// The equilibrium of every free mode at the contact forces: `h_m + sum_j
/// (Gn_jm Pn_j + Gt_jm Pt_j) = 0` to [`BALANCE_TOLERANCE`] of the size of
/// its terms (`h_size[m]` that of `h_m`'s, the forces' own); the worst
/// mode that fails, if any. `g` holds the `Gn` rows then the `Gt` rows,
/// one column per mode.
pub(super) fn modal_imbalance(
    h: &[f64],
    h_size: &[f64],
    g: &Mat<f64>,
    normal_force: &[f64],
    tangential_force: &[f64],
) -> Option<Imbalance> {
    let nc = normal_force.len();
    let mut worst: Option<Imbalance> = None;
    for m in 0..h.len() {
        let mut balance = h[m];
        // Relative to the terms of the load and of the forces.
        let mut scale = h_size[m];
        for j in 0..nc {
            let t = g[(j, m)] * normal_force[j] + g[(nc + j, m)] * tangential_force[j];
            balance += t;
            scale += t.abs();
        }
        let scale = scale.max(f64::MIN_POSITIVE);
        if balance.abs() > BALANCE_TOLERANCE * scale {
            let residual = balance.abs() / scale;
            if worst.is_none_or(|w| residual > w.residual) {
                worst = Some(Imbalance { mode: m, residual });
            }
        }
    }
    worst
}

/// The error for a solution whose contact forces leave a free mode out of
/// balance (`imbalance`, from [`modal_imbalance`]): numerical, with the
/// transformed LCP for replay.
pub(super) fn numerical_imbalance(
    time: f64,
    modes: &[Mode],
    imbalance: Imbalance,
    lcp: Box<Lcp>,
) -> StaticError {
    let mode = &modes[imbalance.mode];
    StaticError::NumericalImbalance {
        time,
        body: mode.body,
        motion: mode.motion(),
        residual: imbalance.residual,
        tolerance: BALANCE_TOLERANCE,
        lcp,
    }
}

/// The part of the modal loads that no contact forces within the friction
/// cones balance, reported for the body where it is largest.
#[derive(Clone, Debug)]
pub(super) struct UnbalancedLoad {
    body: usize,
    motion: RigidMotion,
    force: [f64; 2],
    moment: f64,
    /// `|h + G c|` at the closest cone point, and `|h|`.
    distance: f64,
    load: f64,
    /// Whether the closest point was found (else `distance` is `|h|`).
    measured: bool,
}

impl UnbalancedLoad {
    /// The distance of the modal loads `h` to the cone the pairs can
    /// supply: the edges `n +- mu t` of every pair's friction cone in the
    /// modal coordinates (`g`: `Gn` rows then `Gt` rows), the closest point
    /// by a small non-negative least-squares problem solved as an LCP. If
    /// that LCP fails, the whole load counts as unbalanced.
    pub(super) fn of(modes: &[Mode], g: &Mat<f64>, mu: &[f64], h: &[f64]) -> UnbalancedLoad {
        let nc = g.nrows() / 2;
        let na = modes.len();
        let mut gen = Mat::<f64>::zeros(na, 2 * nc);
        for k in 0..na {
            for j in 0..nc.min(mu.len()) {
                let (gn, gt) = (g[(j, k)], g[(nc + j, k)]);
                gen[(k, 2 * j)] = gn + mu[j] * gt;
                gen[(k, 2 * j + 1)] = gn - mu[j] * gt;
            }
        }
        let hv = &h[..na];
        let mut residual = hv.to_vec();
        // Without pairs the cone is the origin: the whole load is the
        // distance.
        let mut measured = true;
        if nc > 0 && mu.len() == nc {
            measured = false;
            let a = gen.transpose() * &gen;
            let q = faer::Col::from_fn(2 * nc, |i| (0..na).map(|k| gen[(k, i)] * hv[k]).sum());
            if let Ok(lcp) = Lcp::new(a, q) {
                if let Ok(sol) = Lemke::default().solve(&lcp, None) {
                    measured = true;
                    for (k, r) in residual.iter_mut().enumerate() {
                        *r += (0..2 * nc).map(|i| gen[(k, i)] * sol.z()[i]).sum::<f64>();
                    }
                }
            }
        }
        // The body with the largest unbalanced part.
        let mut by_body: Vec<(usize, f64)> = Vec::new();
        for (k, mode) in modes.iter().enumerate() {
            match by_body.iter_mut().find(|(b, _)| *b == mode.body) {
                Some(entry) => entry.1 += residual[k] * residual[k],
                None => by_body.push((mode.body, residual[k] * residual[k])),
            }
        }
        let body = by_body
            .iter()
            .copied()
            .fold(None, |best: Option<(usize, f64)>, e| match best {
                Some(b) if b.1 >= e.1 => Some(b),
                _ => Some(e),
            })
            .map(|e| e.0)
            .unwrap_or(0);
        let mut e3 = [0.0; 3];
        let mut reference = None;
        for (k, mode) in modes.iter().enumerate() {
            if mode.body == body {
                for i in 0..3 {
                    e3[i] += residual[k] * mode.basis[i];
                }
                reference = Some((mode.centre, mode.size));
            }
        }
        let (centre, size) = reference.unwrap_or(([0.0, 0.0], 1.0));
        UnbalancedLoad {
            body,
            motion: RigidMotion::along(e3, centre, size),
            force: [e3[0], e3[1]],
            moment: e3[2] * size,
            distance: residual.iter().map(|r| r * r).sum::<f64>().sqrt(),
            load: hv.iter().map(|r| r * r).sum::<f64>().sqrt(),
            measured,
        }
    }

    /// Whether the loads are measured to be out of the cone (by more than
    /// [`RIGIDLY_BALANCED`] of them): no contact forces balance them. A
    /// distance that could not be measured confirms nothing.
    pub(super) fn is_confirmed(&self) -> bool {
        self.measured && self.distance > RIGIDLY_BALANCED * self.load
    }

    /// [`StaticError::NotInEquilibrium`] with this load, at `time`.
    pub(super) fn not_in_equilibrium(self, time: f64, lcp: Option<Box<Lcp>>) -> StaticError {
        StaticError::NotInEquilibrium {
            time,
            body: self.body,
            motion: self.motion,
            unbalanced_force: self.force,
            unbalanced_moment: self.moment,
            lcp,
        }
    }
}

/// The error of a failed solve of the transformed LCP: a path that ends on
/// a ray or at the pivot limit is [`StaticError::NotInEquilibrium`] when
/// the cone distance confirms that no contact forces balance the loads,
/// else the solver failed on a problem that has a solution
/// ([`StaticError::Lcp`]); any other failure is the solver's.
pub(super) fn lcp_failure(
    time: f64,
    error: LcpError,
    lcp: Box<Lcp>,
    unbalanced: impl FnOnce() -> UnbalancedLoad,
) -> StaticError {
    match error {
        LcpError::RayTermination { .. } | LcpError::PivotLimit { .. } => {
            let unbalanced = unbalanced();
            if unbalanced.is_confirmed() {
                unbalanced.not_in_equilibrium(time, Some(lcp))
            } else {
                StaticError::Lcp {
                    time,
                    error,
                    lcp: Some(lcp),
                }
            }
        }
        error => StaticError::Lcp {
            time,
            error,
            lcp: Some(lcp),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::{modal_imbalance, BALANCE_TOLERANCE};
    use faer::Mat;

    /// One mode, two pairs (`Gn = 1, 0.5`, `Gt = 0.2, 0`): the load `h` of
    /// the mode against the forces.
    fn check(scale: f64, h: f64, h_size: f64, normal: [f64; 2]) -> Option<f64> {
        let g = Mat::from_fn(4, 1, |i, _| [1.0, 0.5, 0.2, 0.0][i]);
        let tangential = [0.1 * scale, 0.0];
        let normal = normal.map(|p| p * scale);
        modal_imbalance(&[h * scale], &[h_size * scale], &g, &normal, &tangential)
            .map(|imbalance| imbalance.residual)
    }

    #[test]
    fn balanced_forces_pass_at_any_scale() {
        // h + 1 * 1 + 0.5 * 2 + 0.2 * 0.1 = 0.
        for scale in [1e-20, 1.0, 1e20] {
            assert_eq!(check(scale, -2.02, 2.02, [1.0, 2.0]), None, "{scale:e}");
        }
    }

    #[test]
    fn a_round_off_polluted_balance_fails_relative_to_its_terms() {
        // The load is what is left of terms of size 1e3 (`h_size`), so its
        // round-off is about 1e-13 and the tolerance 1e-8 of the terms
        // allows an imbalance of 1e-5: the forces leaving 2e-4 fail at
        // every scale, 2e-6 pass.
        for scale in [1e-20, 1.0, 1e20] {
            let terms = 1e3 + 2.02;
            let fail = check(scale, -2.02 + 2e-4, 1e3, [1.0, 2.0]).expect("fails");
            assert!((fail - 2e-4 / terms).abs() < 1e-12, "{fail:e}");
            assert!(fail > BALANCE_TOLERANCE);
            assert_eq!(check(scale, -2.02 + 2e-6, 1e3, [1.0, 2.0]), None);
        }
    }
}
