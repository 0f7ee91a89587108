//! The rigid-body modes that no support holds, per body, and the degrees
//! of freedom pinned to remove them from the stiffness.
//!
//! A body's three rigid-body motions (translation x, y and the rotation
//! about its centroid of nodes, scaled by its size so that the three are
//! comparable) are held by its prescribed degrees of freedom along the
//! range of `S = sum b b^T` over them (`b` the three motions' values at a
//! prescribed DOF); the null space of `S` is what only contact can hold.

use crate::assembly::DofMap;
use crate::kernels::dot;
use crate::linalg::{solve_small_system, symmetric_eigen_3x3};

/// Relative size below which an eigenvalue of `S` (per prescribed DOF)
/// counts as zero: the entries of `b` are at most about 1.
const HELD_TOLERANCE: f64 = 1e-10;

/// The singularity test of the Gram matrix of a body's free modes (their
/// values are about 1 per DOF, so it is well conditioned when the modes are
/// independent).
const GRAM_PIVOT_TOLERANCE: f64 = 1e-12;

/// One rigid-body mode of one body that no support holds: its values on
/// the body's free degrees of freedom.
#[derive(Clone, Debug)]
pub(crate) struct Mode {
    pub(crate) body: usize,
    /// First free DOF of the body; `values[i]` is the mode at free DOF
    /// `start + i`.
    pub(super) start: usize,
    pub(super) values: Vec<f64>,
    /// The mode in the basis (translation x, translation y, rotation
    /// times the body's size), unit length.
    pub(super) basis: [f64; 3],
    pub(super) centre: [f64; 2],
    pub(super) size: f64,
}

impl Mode {
    /// The mode's value at free DOF `free` (zero off its body).
    pub(super) fn value(&self, free: usize) -> f64 {
        free.checked_sub(self.start)
            .and_then(|i| self.values.get(i))
            .copied()
            .unwrap_or(0.0)
    }

    /// The mode as a [`RigidMotion`] of its body.
    pub(super) fn motion(&self) -> RigidMotion {
        RigidMotion::along(self.basis, self.centre, self.size)
    }
}

/// The rigid-body modes that the prescribed degrees of freedom of each body
/// leave free, on the free degrees of freedom (one body's modes are
/// consecutive).
pub(crate) fn free_rigid_modes(coordinates: &[Vec<[f64; 2]>], dof_map: &DofMap) -> Vec<Mode> {
    let mut modes = Vec::new();
    for (body, nodes) in coordinates.iter().enumerate() {
        let range = dof_map.body_dof_range(body);
        let n = nodes.len().max(1) as f64;
        let centre = nodes
            .iter()
            .fold([0.0, 0.0], |c, x| [c[0] + x[0] / n, c[1] + x[1] / n]);
        let size = nodes
            .iter()
            .map(|x| (x[0] - centre[0]).hypot(x[1] - centre[1]))
            .fold(0.0, f64::max);
        let size = if size > 0.0 { size } else { 1.0 };
        // The three modes at a DOF: translation x, y, rotation * size.
        let basis_at = |global: usize| -> [f64; 3] {
            let local = global - range.start;
            let x = nodes[local / 2];
            if local % 2 == 0 {
                [1.0, 0.0, -(x[1] - centre[1]) / size]
            } else {
                [0.0, 1.0, (x[0] - centre[0]) / size]
            }
        };
        // S = sum over prescribed DOFs of b b^T: its null space is the
        // motions the supports do not hold.
        let mut s = [[0.0; 3]; 3];
        let mut prescribed = 0usize;
        let mut free_range: Option<(usize, usize)> = None;
        for g in range.clone() {
            match dof_map.free_index(g) {
                None => {
                    prescribed += 1;
                    let b = basis_at(g);
                    for i in 0..3 {
                        for j in 0..3 {
                            s[i][j] += b[i] * b[j];
                        }
                    }
                }
                Some(f) => {
                    free_range = Some(match free_range {
                        None => (f, f + 1),
                        Some((a, e)) => (a.min(f), e.max(f + 1)),
                    });
                }
            }
        }
        let Some((start, end)) = free_range else {
            continue;
        };
        let (values, vectors) = symmetric_eigen_3x3(s);
        let tolerance = HELD_TOLERANCE * (prescribed.max(1) as f64);
        for k in 0..3 {
            if values[k].abs() > tolerance {
                continue;
            }
            let basis = [vectors[0][k], vectors[1][k], vectors[2][k]];
            let mut mode_values = vec![0.0; end - start];
            for g in range.clone() {
                if let Some(f) = dof_map.free_index(g) {
                    let b = basis_at(g);
                    mode_values[f - start] = b[0] * basis[0] + b[1] * basis[1] + b[2] * basis[2];
                }
            }
            modes.push(Mode {
                body,
                start,
                values: mode_values,
                basis,
                centre,
                size,
            });
        }
    }
    modes
}

/// For every body with free modes, as many free DOFs as it has free modes,
/// chosen so that the modes restricted to them are independent (greedy
/// pivoting on the rows of the modes), sorted.
pub(super) fn pinned_dofs(modes: &[Mode]) -> Vec<usize> {
    let mut pinned = Vec::new();
    let mut first = 0;
    while first < modes.len() {
        let body = modes[first].body;
        let last = (first..modes.len())
            .find(|&k| modes[k].body != body)
            .unwrap_or(modes.len());
        let group = &modes[first..last];
        let r = group.len();
        let len = group[0].values.len();
        // Orthonormal basis of the chosen rows, in R^r.
        let mut chosen: Vec<Vec<f64>> = Vec::new();
        for _ in 0..r {
            let mut best = (0.0, usize::MAX, vec![0.0; r]);
            for i in 0..len {
                let mut row: Vec<f64> = group.iter().map(|m| m.values[i]).collect();
                for e in &chosen {
                    let d: f64 = row.iter().zip(e).map(|(a, b)| a * b).sum();
                    row.iter_mut().zip(e).for_each(|(a, b)| *a -= d * b);
                }
                let norm = row.iter().map(|a| a * a).sum::<f64>().sqrt();
                if norm > best.0 {
                    best = (norm, i, row);
                }
            }
            let (norm, i, row) = best;
            if i == usize::MAX {
                break;
            }
            pinned.push(group[0].start + i);
            chosen.push(row.iter().map(|a| a / norm).collect());
        }
        first = last;
    }
    pinned.sort_unstable();
    pinned
}

/// `elastic = u0 - R c`, with `c` the least-squares amplitudes of each
/// body's free rigid modes in `u0` (`R` the modes' values): `u0` without
/// the rigid-body motion that the stiffness cannot see. A body whose Gram
/// matrix is singular keeps its `u0`.
pub(super) fn remove_rigid_motion(modes: &[Mode], u0: &[f64], elastic: &mut [f64]) {
    elastic.copy_from_slice(u0);
    let mut first = 0;
    while first < modes.len() {
        let body = modes[first].body;
        let last = (first..modes.len())
            .find(|&k| modes[k].body != body)
            .unwrap_or(modes.len())
            .min(first + 3);
        let group = &modes[first..last];
        let k = group.len();
        let (start, len) = (group[0].start, group[0].values.len());
        let mut gram = [0.0; 9];
        let mut c = [0.0; 3];
        for i in 0..k {
            for j in 0..k {
                gram[i * k + j] = dot(&group[i].values, &group[j].values);
            }
            c[i] = dot(&group[i].values, &u0[start..start + len]);
        }
        if solve_small_system(&mut gram[..k * k], &mut c[..k], k, GRAM_PIVOT_TOLERANCE) {
            for (mode, &ci) in group.iter().zip(&c) {
                for (x, &v) in elastic[start..start + len].iter_mut().zip(&mode.values) {
                    *x -= ci * v;
                }
            }
        }
        first = last;
    }
}

/// A rigid-body motion of one body, `u(x) = translation + rotation (-(y -
/// about_y), x - about_x)`, normalized so that `|translation|^2 + (rotation
/// size)^2 = 1` (`size` the body's radius about `about`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidMotion {
    /// Translation direction.
    pub translation: [f64; 2],
    /// Rotation rate (counter-clockwise positive), per unit of motion.
    pub rotation: f64,
    /// Centre of the rotation: the body's centroid of nodes.
    pub about: [f64; 2],
    /// The body's size (largest distance of a node from `about`), the
    /// length that compares rotation and translation.
    pub size: f64,
}

/// The largest component of a [`RigidMotion`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RigidMode {
    /// Translation along x.
    TranslationX,
    /// Translation along y.
    TranslationY,
    /// Rotation.
    Rotation,
}

impl RigidMotion {
    /// The motion along `e = (tx, ty, rotation * size)`.
    pub(crate) fn along(e: [f64; 3], about: [f64; 2], size: f64) -> RigidMotion {
        let norm = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        let norm = if norm > 0.0 { norm } else { 1.0 };
        RigidMotion {
            translation: [e[0] / norm, e[1] / norm],
            rotation: e[2] / norm / size,
            about,
            size,
        }
    }

    /// The point the motion turns about (where it moves nothing), if it
    /// rotates: `about + (-translation_y, translation_x) / rotation`.
    /// `None` for a translation.
    pub fn centre_of_rotation(&self) -> Option<[f64; 2]> {
        (self.rotation != 0.0).then(|| {
            [
                self.about[0] - self.translation[1] / self.rotation,
                self.about[1] + self.translation[0] / self.rotation,
            ]
        })
    }

    /// Which of translation x, translation y or rotation dominates.
    pub fn dominant(&self) -> RigidMode {
        let c = [
            self.translation[0].abs(),
            self.translation[1].abs(),
            (self.rotation * self.size).abs(),
        ];
        if c[2] >= c[0] && c[2] >= c[1] {
            RigidMode::Rotation
        } else if c[0] >= c[1] {
            RigidMode::TranslationX
        } else {
            RigidMode::TranslationY
        }
    }
}

impl std::fmt::Display for RigidMotion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.dominant() {
            RigidMode::Rotation => write!(
                f,
                "rotation ({}) about ({:.4e}, {:.4e})",
                if self.rotation > 0.0 {
                    "counter-clockwise"
                } else {
                    "clockwise"
                },
                self.about[0],
                self.about[1]
            ),
            _ => write!(
                f,
                "translation along ({:.3}, {:.3})",
                self.translation[0], self.translation[1]
            ),
        }
    }
}
