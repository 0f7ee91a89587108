//! The free rigid-body motions that the contact forces of a static solution
//! do not restrain, and that the loads do not drive: indeterminate, given
//! zero amplitude (`docs/theory.md`, "Indeterminate rigid motions").
//!
//! A body's free modes are restrained, at a solution, by the rows of the
//! pairs that carry a force: their normal rows, and the tangential rows
//! of those with friction. Over those rows `G_L` (the modes' values seen
//! by the rows, dimensionless), `M = G_L^T G_L` measures the restraint of
//! each combination of the body's modes: a direction `d` with `d^T M d`
//! below [`INDETERMINATE_LEVER`]`^2` of `trace M` moves no loaded pair's
//! gap (or a sticking pair's slip) at first order, beyond the lever the
//! discretization leaves (a frictionless cylinder's normals all pass
//! through its centre up to the mesh's own tilt of `1e-4` to `1e-3`; the
//! lever of a genuine restraint, the spread of the contact over the
//! body's size, is `1e-2` and more). Along such a direction the amplitude
//! is fixed by nothing physical (a weak lever `e` makes it the gaps'
//! mismatch over `e`, arbitrarily large): it is taken out of `G`, so that
//! the amplitude along it is zero (the minimum-norm solution) and the
//! modal equilibrium along it is not imposed (the loads must not drive
//! it: the reduction then refuses a load along it as
//! [`NotInEquilibrium`](super::StaticError::NotInEquilibrium)).

use faer::Mat;

use crate::linalg::symmetric_eigen_3x3;

use super::rigid_modes::Mode;
use super::RigidMotion;

/// The relative lever below which a combination of a body's free modes
/// counts as not restrained by the loaded pairs (see the module docs).
pub(super) const INDETERMINATE_LEVER: f64 = 1e-2;

/// The part of a row along a direction, relative to the largest row,
/// below which the reduction does not count the direction as reached (its
/// rank tolerance): its amplitude is zero without taking it out of `G`.
const REACHED: f64 = 1e-9;

/// Relative size below which a normal force counts as none (a pair that
/// carries no load), against the largest one.
const LOADED_FORCE: f64 = 1e-9;

/// A direction in one body's free modes that no loaded pair restrains.
#[derive(Clone, Debug)]
pub(super) struct IndeterminateDirection {
    /// The body, its first mode (index into the solver's modes) and the
    /// number of its modes.
    pub(super) body: usize,
    first: usize,
    count: usize,
    /// Unit vector over the body's modes.
    direction: [f64; 3],
    /// Whether some row held it at all (weakly: a lever below
    /// [`INDETERMINATE_LEVER`]); a direction no row reaches is a mode no
    /// pair can act on, whose load must vanish to round-off.
    reached: bool,
    /// The direction as a motion of the body.
    pub(super) motion: RigidMotion,
}

/// Take every direction of `directions` out of the rows of `g` that can
/// hold a mode (`g` the modes' values seen by the rows, one column per
/// mode; the normal rows, and the tangential rows of the pairs with
/// friction `mu`): `G <- G (I - d d^T)` over each direction's modes. The
/// tangential rows of frictionless pairs carry no force and hold nothing.
pub(super) fn remove_directions(
    directions: &[IndeterminateDirection],
    g: &mut Mat<f64>,
    mu: &[f64],
) {
    let nc = mu.len();
    // An unreached direction has zero amplitude already: `G` is left as
    // it is (bit for bit).
    for d in directions.iter().filter(|d| d.reached) {
        for row in (0..g.nrows()).filter(|&a| restraining_candidate(a, nc, mu)) {
            let along: f64 = (0..d.count)
                .map(|k| g[(row, d.first + k)] * d.direction[k])
                .sum();
            if along != 0.0 {
                for k in 0..d.count {
                    g[(row, d.first + k)] -= along * d.direction[k];
                }
            }
        }
    }
}

/// The directions of the bodies' free modes that the loaded pairs of a
/// solution do not restrain and that `known` does not hold yet (appended
/// to it); `true` if one of them was restrained at all by the rows of `g`
/// (its amplitude may then be non-zero: the solve must be repeated).
///
/// `g` holds the `Gn` rows then the `Gt` rows of the LCP's pairs (with
/// `known` already taken out); `normal_force` and `mu` are the pairs'.
pub(super) fn find_indeterminate(
    modes: &[Mode],
    g: &Mat<f64>,
    normal_force: &[f64],
    mu: &[f64],
    known: &mut Vec<IndeterminateDirection>,
) -> bool {
    let nc = normal_force.len();
    let largest = normal_force.iter().fold(0.0f64, |m, p| m.max(*p));
    if largest <= 0.0 {
        return false;
    }
    // The rows that restrain: every loaded pair's normal row, and its
    // tangential row if it has friction.
    let restraining = |a: usize| {
        let j = a % nc;
        normal_force[j] > LOADED_FORCE * largest && (a < nc || mu[j] > 0.0)
    };
    let mut repeat = false;
    let mut first = 0;
    while first < modes.len() {
        let body = modes[first].body;
        let count = (first..modes.len())
            .take_while(|&k| modes[k].body == body)
            .count()
            .min(3);
        let mut gram = [[0.0; 3]; 3];
        for a in (0..2 * nc).filter(|&a| restraining(a)) {
            for i in 0..count {
                for k in 0..count {
                    gram[i][k] += g[(a, first + i)] * g[(a, first + k)];
                }
            }
        }
        let trace: f64 = (0..count).map(|i| gram[i][i]).sum();
        if trace > 0.0 {
            // The unused dimensions count as restrained.
            for (i, row) in gram.iter_mut().enumerate().skip(count) {
                row[i] = trace;
            }
            let (values, vectors) = symmetric_eigen_3x3(gram);
            for k in 0..3 {
                if values[k] > INDETERMINATE_LEVER * INDETERMINATE_LEVER * trace {
                    continue;
                }
                let mut d = [vectors[0][k], vectors[1][k], vectors[2][k]];
                // Orthogonal to the directions of this body already known.
                for e in known.iter().filter(|e| e.body == body) {
                    let along: f64 = (0..3).map(|i| d[i] * e.direction[i]).sum();
                    (0..3).for_each(|i| d[i] -= along * e.direction[i]);
                }
                let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
                if norm < 0.5 {
                    continue;
                }
                d.iter_mut().for_each(|x| *x /= norm);
                // Reached as the reduction sees it: some row's part along
                // it above `REACHED` of the largest row.
                let (mut along, mut largest_row) = (0.0f64, 0.0f64);
                for a in (0..2 * nc).filter(|&a| restraining_candidate(a, nc, mu)) {
                    let row = (0..count).map(|i| g[(a, first + i)].powi(2)).sum::<f64>();
                    let part: f64 = (0..count).map(|i| g[(a, first + i)] * d[i]).sum();
                    largest_row = largest_row.max(row.sqrt());
                    along = along.max(part.abs());
                }
                let reached = along > REACHED * largest_row;
                repeat |= reached;
                let mode = &modes[first];
                let mut e = [0.0; 3];
                for (i, di) in d.iter().enumerate().take(count) {
                    for (c, b) in e.iter_mut().zip(modes[first + i].basis) {
                        *c += di * b;
                    }
                }
                known.push(IndeterminateDirection {
                    body,
                    first,
                    count,
                    direction: d,
                    reached,
                    motion: RigidMotion::along(e, mode.centre, mode.size),
                });
            }
        }
        first = (first..modes.len())
            .find(|&k| modes[k].body != body)
            .unwrap_or(modes.len());
    }
    repeat
}

/// The part of the modal loads `h` along the reached directions of
/// `directions` that their weak lever balances (at most
/// [`INDETERMINATE_LEVER`] of the body's modal load: a symmetric load on a
/// mesh whose normals pass through the centre only up to its tilt) is
/// taken out of `h`, as their equilibrium is not imposed; the index of
/// the first direction the loads drive beyond that, if any (`h` then
/// unchanged from it on).
pub(super) fn drop_balanced_loads(
    directions: &[IndeterminateDirection],
    h: &mut [f64],
) -> Option<usize> {
    for (k, d) in directions.iter().enumerate().filter(|(_, d)| d.reached) {
        let modes = d.first..d.first + d.count;
        let along: f64 = modes.clone().map(|m| h[m] * d.direction[m - d.first]).sum();
        let size = modes.clone().map(|m| h[m] * h[m]).sum::<f64>().sqrt();
        if along.abs() > INDETERMINATE_LEVER * size {
            return Some(k);
        }
        for m in modes {
            h[m] -= along * d.direction[m - d.first];
        }
    }
    None
}

/// Whether row `a` of `G` can hold a mode in the reduction: a normal row,
/// or the tangential row of a pair with friction.
fn restraining_candidate(a: usize, nc: usize, mu: &[f64]) -> bool {
    a < nc || mu[a - nc] > 0.0
}
