//! The static frictional contact solve (`docs/theory.md`, "Static
//! contact"): one factorization of the stiffness with the rigid-body modes
//! of the unsupported bodies pinned, and one mixed LCP per increment whose
//! free unknowns are the amplitudes of those modes.

use faer::Mat;

use crate::assembly::{DofMap, SystemMatrices};
use crate::contact::{ContactSet, ContactSolution, FrictionalContactLcp, PairStatus};
use crate::integrator::Factorization;
use crate::lcp::{next_matrix_version, Lcp, LcpError, LcpSolution, LcpSolver, Lemke};
use crate::linalg::{ContactOrderedCholesky, Solves};

use super::reduction::Reduction;
use super::{RigidMotion, StaticError};

/// One rigid-body mode of one body that no support holds: its values on
/// the body's free degrees of freedom.
#[derive(Clone, Debug)]
pub(crate) struct Mode {
    pub(crate) body: usize,
    /// First free DOF of the body; `values[i]` is the mode at free DOF
    /// `start + i`.
    start: usize,
    values: Vec<f64>,
    /// The mode in the basis (translation x, translation y, rotation
    /// times the body's size), unit length.
    basis: [f64; 3],
    centre: [f64; 2],
    size: f64,
}

impl Mode {
    fn value(&self, free: usize) -> f64 {
        free.checked_sub(self.start)
            .and_then(|i| self.values.get(i))
            .copied()
            .unwrap_or(0.0)
    }
}

/// Eigenvalues and eigenvectors (columns) of a symmetric 3 x 3 matrix by
/// Jacobi rotations.
fn symmetric_eigen(mut a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        if off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    ([a[0][0], a[1][1], a[2][2]], v)
}

/// The rigid-body modes that the prescribed degrees of freedom of each body
/// leave free, on the free degrees of freedom.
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
        let (values, vectors) = symmetric_eigen(s);
        let tolerance = 1e-10 * (prescribed.max(1) as f64);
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
/// pivoting on the rows of the modes).
fn pinned_dofs(modes: &[Mode]) -> Vec<usize> {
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

/// The result of one static increment, in the solver's storage.
#[derive(Clone, Debug, Default)]
pub(crate) struct Increment {
    /// `dU` on the free DOFs.
    pub(crate) displacement: Vec<f64>,
    /// Per pair: force, gap after the increment, slip of the increment,
    /// status.
    pub(crate) contact: ContactSolution,
    pub(crate) lcp_pivots: usize,
    pub(crate) lcp_residual: f64,
    pub(crate) lcp_dimension: usize,
}

/// The factored stiffness (rigid modes pinned), the contact operators and
/// the workspaces of the static increments.
#[derive(Debug)]
pub(crate) struct StaticSolver {
    factor: ContactOrderedCholesky,
    modes: Vec<Mode>,
    is_pinned: Vec<bool>,
    contact_dofs: Vec<usize>,
    block: Mat<f64>,
    /// `Q = D K+ D^T` and `G = D R` for the rows of `rows_version`.
    q: Mat<f64>,
    g: Mat<f64>,
    rows_version: u64,
    base: FrictionalContactLcp,
    lcp: Lcp,
    solution: LcpSolution,
    residual: Vec<f64>,
    rhs: Vec<f64>,
    work: Vec<f64>,
    forces: Vec<f64>,
    r: faer::Col<f64>,
    h: Vec<f64>,
    /// Per mode, `sum |R_i| (|F_i| + (|K| |u0|)_i)`: the size of the
    /// terms of `h`.
    h_size: Vec<f64>,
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
    /// `|K|` in compressed columns, and `|F| + |K| |u0|` per free DOF:
    /// the size of the terms of the out-of-balance load, which decides
    /// whether a modal load no pair acts on is round-off.
    abs_stiffness: (Vec<usize>, Vec<usize>, Vec<f64>),
    term_size: Vec<f64>,
    /// `u0` without the rigid-body motion of the free modes.
    elastic: Vec<f64>,
    /// The pairs' LCP unknowns and the amplitudes of a solution.
    zfull: Vec<f64>,
    amplitude: Vec<f64>,
    /// The pairs' `w` at a solution, and the normal equations of the
    /// amplitudes' least squares (`r x r`, `r`).
    pair_w: Vec<f64>,
    normal_equations: Vec<f64>,
    normal_rhs: Vec<f64>,
    pub(crate) increment: Increment,
    /// Workspaces of the caller's increment (loads, states, prescribed
    /// load), kept here so that an increment allocates nothing.
    pub(crate) buffers: [Vec<f64>; 4],
}

impl StaticSolver {
    /// Factor `K` with the free rigid-body modes of `modes` pinned and the
    /// contact DOFs of `contact` last.
    pub(crate) fn new(
        matrices: &SystemMatrices,
        contact: &ContactSet,
        modes: Vec<Mode>,
    ) -> Result<StaticSolver, StaticError> {
        let n = matrices.num_free();
        let pinned = pinned_dofs(&modes);
        let mut is_pinned = vec![false; n];
        for &p in &pinned {
            is_pinned[p] = true;
        }
        let mut k = matrices.combination(0.0, 1.0);
        // |K| (full pattern, symmetric): the size of the terms of K u0.
        let abs_stiffness = (
            k.symbolic().col_ptr().to_vec(),
            k.symbolic().row_idx().to_vec(),
            k.val().iter().map(|v| v.abs()).collect::<Vec<f64>>(),
        );
        let diagonal_scale = {
            let (cp, ri, v) = (
                k.symbolic().col_ptr().to_vec(),
                k.symbolic().row_idx().to_vec(),
                k.val(),
            );
            let mut largest: f64 = 0.0;
            for j in 0..n {
                for p in cp[j]..cp[j + 1] {
                    if ri[p] == j {
                        largest = largest.max(v[p].abs());
                    }
                }
            }
            if largest > 0.0 {
                largest
            } else {
                1.0
            }
        };
        {
            let cp = k.symbolic().col_ptr().to_vec();
            let ri = k.symbolic().row_idx().to_vec();
            let values = k.val_mut();
            for j in 0..n {
                for p in cp[j]..cp[j + 1] {
                    let i = ri[p];
                    if is_pinned[i] || is_pinned[j] {
                        values[p] = if i == j { diagonal_scale } else { 0.0 };
                    }
                }
            }
        }
        let contact_dofs = contact.contact_dofs().to_vec();
        let factor = ContactOrderedCholesky::with_kind(
            k.as_ref(),
            &contact_dofs,
            "stiffness (K, rigid-body modes pinned)",
            Factorization::Auto,
            // One factorization and a few solves: the search over orderings
            // costs more set-up than it saves here.
            Solves::Few,
        )
        .map_err(StaticError::Factorization)?;
        let mut block = factor.contact_block_of_inverse();
        for (l, &d) in contact_dofs.iter().enumerate() {
            if is_pinned[d] {
                for m in 0..contact_dofs.len() {
                    block[(l, m)] = 0.0;
                    block[(m, l)] = 0.0;
                }
            }
        }
        let nc = contact.len();
        let nm = modes.len();
        let mut solver = StaticSolver {
            factor,
            is_pinned,
            contact_dofs,
            block,
            q: Mat::zeros(2 * nc, 2 * nc),
            g: Mat::zeros(2 * nc, nm),
            rows_version: 0,
            base: FrictionalContactLcp::new(
                Mat::<f64>::zeros(0, 0).as_ref(),
                faer::Col::<f64>::zeros(0).as_ref(),
                &[],
            )
            .map_err(|error| StaticError::Lcp {
                time: 0.0,
                error,
                lcp: Box::new(empty_lcp()),
            })?,
            lcp: empty_lcp(),
            solution: LcpSolution::new(),
            residual: vec![0.0; n],
            rhs: vec![0.0; n],
            work: vec![0.0; n],
            forces: vec![0.0; 0],
            r: faer::Col::zeros(2 * nc),
            h: vec![0.0; nm],
            h_size: vec![0.0; nm],
            reduction: Reduction::new(nm, 3 * nc),
            abs_stiffness,
            term_size: vec![0.0; n],
            elastic: vec![0.0; n],
            reducible: true,
            loaded: None,
            spare_loaded: Vec::with_capacity(nc),
            zfull: vec![0.0; 3 * nc],
            amplitude: vec![0.0; nm],
            pair_w: vec![0.0; 3 * nc],
            normal_equations: vec![0.0; nm * nm],
            normal_rhs: vec![0.0; nm],
            buffers: std::array::from_fn(|_| vec![0.0; n]),
            increment: Increment {
                displacement: vec![0.0; n],
                ..Increment::default()
            },
            modes,
        };
        solver.forces = vec![0.0; solver.contact_dofs.len()];
        solver.lcp.matrix = Mat::zeros(3 * nc, 3 * nc);
        solver.lcp.q = faer::Col::zeros(3 * nc);
        solver.rebuild(contact);
        Ok(solver)
    }

    /// A free rigid-body mode that no pair's row touches (body and
    /// motion): nothing can ever hold it.
    /// Start from a solution with these normal forces (per pair): the
    /// free amplitudes are then eliminated with pairs that carried a force
    /// in it where possible (see `Reduction::select`). Forces of another
    /// length, or none above round-off, change nothing.
    pub(crate) fn prefer_loaded_pairs(&mut self, contact: &ContactSet, normal_force: &[f64]) {
        let largest = normal_force.iter().fold(0.0f64, |m, p| m.max(p.abs()));
        if self.modes.is_empty() || normal_force.len() != contact.len() || largest == 0.0 {
            return;
        }
        self.loaded = Some(normal_force.iter().map(|&p| p > 1e-9 * largest).collect());
        self.reducible = self
            .reduction
            .select(&self.g, contact.friction(), self.loaded.as_deref());
    }

    pub(crate) fn unreachable_mode(&self) -> Option<(usize, RigidMotion)> {
        let rows = self.g.nrows();
        self.modes.iter().enumerate().find_map(|(m, mode)| {
            let reached = (0..rows).any(|a| self.g[(a, m)] != 0.0);
            (!reached).then(|| {
                (
                    mode.body,
                    RigidMotion::along(mode.basis, mode.centre, mode.size),
                )
            })
        })
    }

    /// `Q` and `G` from the current rows of `contact`.
    fn rebuild(&mut self, contact: &ContactSet) {
        let nc = contact.len();
        let row = |a: usize| contact.stacked_row(a);
        for b in 0..2 * nc {
            for a in 0..2 * nc {
                let mut sum = 0.0;
                for &(k, ck) in row(a).entries() {
                    for &(l, cl) in row(b).entries() {
                        sum += ck * cl * self.block[(k, l)];
                    }
                }
                self.q[(a, b)] = sum;
            }
            for (m, mode) in self.modes.iter().enumerate() {
                self.g[(b, m)] = row(b)
                    .entries()
                    .iter()
                    .map(|&(k, c)| c * mode.value(self.contact_dofs[k]))
                    .sum();
            }
        }
        let loaded = self.loaded.as_deref().filter(|l| l.len() == nc);
        self.reducible = self.reduction.select(&self.g, contact.friction(), loaded);
        self.rows_version = contact.rows_version();
    }

    /// `elastic = u0 - R c`, with `c` the least-squares amplitudes of each
    /// body's free rigid modes in `u0`.
    fn remove_rigid_motion(&mut self, u0: &[f64]) {
        self.elastic.copy_from_slice(u0);
        let mut first = 0;
        while first < self.modes.len() {
            let body = self.modes[first].body;
            let last = (first..self.modes.len())
                .find(|&k| self.modes[k].body != body)
                .unwrap_or(self.modes.len())
                .min(first + 3);
            let group = &self.modes[first..last];
            let k = group.len();
            let (start, len) = (group[0].start, group[0].values.len());
            let mut gram = [0.0; 9];
            let mut c = [0.0; 3];
            for i in 0..k {
                for j in 0..k {
                    gram[i * k + j] = crate::kernels::dot(&group[i].values, &group[j].values);
                }
                c[i] = crate::kernels::dot(&group[i].values, &u0[start..start + len]);
            }
            if solve_small(&mut gram[..k * k], &mut c[..k], k) {
                for (mode, &ci) in group.iter().zip(&c) {
                    for (x, &v) in self.elastic[start..start + len]
                        .iter_mut()
                        .zip(&mode.values)
                    {
                        *x -= ci * v;
                    }
                }
            }
            first = last;
        }
    }

    /// `out = K+ (f + E_c g)`, pinned entries zero.
    fn apply_inverse(&mut self, f: &[f64], with_forces: bool, out: &mut [f64]) {
        self.rhs.copy_from_slice(f);
        if with_forces {
            for (&d, &g) in self.contact_dofs.iter().zip(&self.forces) {
                self.rhs[d] += g;
            }
        }
        for (r, &p) in self.rhs.iter_mut().zip(&self.is_pinned) {
            if p {
                *r = 0.0;
            }
        }
        self.factor.forward(&self.rhs);
        self.factor.backward(out);
        for (x, &p) in out.iter_mut().zip(&self.is_pinned) {
            if p {
                *x = 0.0;
            }
        }
    }

    /// One static increment from `u0` (free DOFs) under the load `load`
    /// (free DOFs, the prescribed displacements' load included), with the
    /// geometry of `contact` evaluated at `u0`. On success the result is in
    /// [`increment`](Self::increment); on error nothing the caller sees
    /// has changed.
    pub(crate) fn solve(
        &mut self,
        matrices: &SystemMatrices,
        contact: &ContactSet,
        u0: &[f64],
        load: &[f64],
        solver: &mut dyn LcpSolver,
        time: f64,
    ) -> Result<(), StaticError> {
        if contact.rows_version() != self.rows_version {
            self.rebuild(contact);
        }
        let nc = contact.len();
        // The out-of-balance load f0 = F - K u0, and x0 = K+ f0. The free
        // rigid-body modes are in the null space of K, so K u0 is computed
        // on u0 without them: on u0 itself its round-off is eps |K| |u0|,
        // which for a body that has moved rigidly (a block settled onto a
        // tilted plane) swamps the elastic forces and left a repeat solve
        // out of balance by 4e-6 of the weight (found by the statics fuzz).
        self.remove_rigid_motion(u0);
        let elastic = std::mem::take(&mut self.elastic);
        matrices.stiffness_times(&elastic, &mut self.residual);
        for (r, &f) in self.residual.iter_mut().zip(load) {
            *r = f - *r;
        }
        let f0 = std::mem::take(&mut self.residual);
        let mut x0 = std::mem::take(&mut self.work);
        self.apply_inverse(&f0, false, &mut x0);
        for j in 0..nc {
            let gap0 = contact.gap0()[j];
            self.r[j] = gap0 + contact.normal_row(j).dot_free(&self.contact_dofs, &x0);
            self.r[nc + j] = contact.tangent_row(j).dot_free(&self.contact_dofs, &x0);
        }
        // The modal loads h = R^T f0; the part of it that no pair can act
        // on must vanish (a frictionless floor and a horizontal load).
        let mu = contact.friction();
        if !self.modes.is_empty() {
            let (cp, ri, av) = &self.abs_stiffness;
            for (j, t) in self.term_size.iter_mut().enumerate() {
                *t = load[j].abs()
                    + (cp[j]..cp[j + 1])
                        .map(|p| av[p] * elastic[ri[p]].abs())
                        .sum::<f64>();
            }
        }
        self.elastic = elastic;
        let mut load_size = 0.0;
        for (m, mode) in self.modes.iter().enumerate() {
            let (mut h, mut size) = (0.0, 0.0);
            for (i, v) in mode.values.iter().enumerate() {
                h += v * f0[mode.start + i];
                size += (v * self.term_size[mode.start + i]).abs();
            }
            self.h[m] = h;
            self.h_size[m] = size;
            load_size += size * size;
        }
        let restore = |this: &mut StaticSolver, f0: Vec<f64>, x0: Vec<f64>| {
            this.residual = f0;
            this.work = x0;
        };
        if !self.modes.is_empty() {
            let (unreachable, _) = self.reduction.unreachable_load(&self.h);
            // Relative to the terms the modal loads are made of.
            if !self.reducible || unreachable > 1e-10 * load_size.sqrt() {
                let all: Vec<usize> = (0..self.modes.len()).collect();
                let error = self.not_in_equilibrium(time, &all, &self.h.clone(), None);
                restore(self, f0, x0);
                return Err(error);
            }
        }
        // The pairs' LCP of eq. 61, then the free amplitudes eliminated
        // (`reduction.rs`): an ordinary LCP of dimension 3 nc.
        if let Err(error) = self.base.assemble(self.q.as_ref(), self.r.as_ref(), mu) {
            restore(self, f0, x0);
            return Err(StaticError::Lcp {
                time,
                error,
                lcp: Box::new(self.lcp.clone()),
            });
        }
        let dim = 3 * nc;
        self.lcp.matrix.resize_with(dim, dim, |_, _| 0.0);
        self.lcp.q.resize_with(dim, |_| 0.0);
        // Warm started from the previous increment's basis (the same
        // unknowns while the rows do not change): an increment that
        // changes no status costs one factorization and no pivot.
        let warm = self.solution.dim() == dim;
        let mut outcome = self.reduced_solve(mu, solver, warm);
        // An exchanged `Tp` of a pair that ends open leaves that pair's
        // `Sp` and `Sm` free to grow together: the basis is singular in
        // exact arithmetic, and Lemke's method returned them at 2e8 (a
        // slip of 1e-3), which cost every recovered unknown eps 2e8 and
        // left a weight-carrying pair 9e-12 m inside the plane, 3e-10 of
        // the rigid motion, within the pairs' check but 1e-4 of the
        // largest force once the next solve closed it (a tall block
        // settling onto a tilted plane, found by the statics fuzz). The
        // same increment is solved again with `S` among the pairs that
        // carry a force in that solution; the first result stands if no
        // such choice exists or the second solve fails.
        if outcome.is_ok() && self.exchanges_an_open_tangent() && self.reselect_loaded(mu) {
            outcome = self.reduced_solve(mu, solver, false);
            if outcome.is_ok() {
                self.keep_reselection();
            } else {
                self.restore_selection(mu);
                outcome = self.reduced_solve(mu, solver, false);
            }
        }
        if let Err(error) = outcome {
            let result = match error {
                LcpError::RayTermination { .. } | LcpError::PivotLimit { .. } => {
                    let all: Vec<usize> = (0..self.modes.len()).collect();
                    self.not_in_equilibrium(
                        time,
                        &all,
                        &self.h.clone(),
                        Some((error, Box::new(self.lcp.clone()))),
                    )
                }
                error => StaticError::Lcp {
                    time,
                    error,
                    lcp: Box::new(self.lcp.clone()),
                },
            };
            restore(self, f0, x0);
            return Err(result);
        }
        let z = &self.zfull;
        self.forces.iter_mut().for_each(|g| *g = 0.0);
        let out = &mut self.increment.contact;
        for v in [
            &mut out.normal_force,
            &mut out.tangential_force,
            &mut out.gap,
            &mut out.slip,
        ] {
            v.resize(nc, 0.0);
        }
        out.status.resize(nc, PairStatus::Open);
        for j in 0..nc {
            let pn = z[3 * j];
            let pt = 2.0 * z[3 * j + 1] - mu[j] * pn;
            out.normal_force[j] = pn;
            out.tangential_force[j] = pt;
            contact.normal_row(j).add_transpose_to(pn, &mut self.forces);
            contact
                .tangent_row(j)
                .add_transpose_to(pt, &mut self.forces);
        }
        let mut du = std::mem::take(&mut self.increment.displacement);
        self.apply_inverse(&f0, true, &mut du);
        let out = &mut self.increment.contact;
        for (mode, &a) in self.modes.iter().zip(&self.amplitude) {
            for (i, v) in mode.values.iter().enumerate() {
                du[mode.start + i] += a * v;
            }
        }
        // Equilibrium of every free mode, to round-off.
        let mut worst: Option<(usize, f64)> = None;
        for m in 0..self.modes.len() {
            let mut balance = self.h[m];
            // Relative to the terms of the load and of the forces.
            let mut scale = self.h_size[m];
            for j in 0..nc {
                let t = self.g[(j, m)] * out.normal_force[j]
                    + self.g[(nc + j, m)] * out.tangential_force[j];
                balance += t;
                scale += t.abs();
            }
            if balance.abs() > 1e-8 * scale.max(f64::MIN_POSITIVE) {
                worst = Some((m, balance));
            }
        }
        // Gaps after the increment and slips of the increment, from dU.
        let sl = self.base.length_scale();
        let sf = self.base.force_scale();
        let tol = self.base.status_tolerance();
        for j in 0..nc {
            let gap = contact.gap0()[j] + contact.normal_row(j).dot_free(&self.contact_dofs, &du);
            let slip = contact.tangent_row(j).dot_free(&self.contact_dofs, &du);
            out.gap[j] = gap;
            out.slip[j] = slip;
            let pn = out.normal_force[j];
            out.status[j] = if pn <= tol * sf {
                PairStatus::Open
            } else if slip.abs() > tol * sl || mu[j] == 0.0 {
                PairStatus::Slip
            } else {
                PairStatus::Stick
            };
        }
        self.increment.displacement = du;
        self.increment.lcp_pivots = self.solution.pivots();
        self.increment.lcp_residual = self.solution.residual();
        self.increment.lcp_dimension = dim;
        restore(self, f0, x0);
        if worst.is_some() {
            let all: Vec<usize> = (0..self.modes.len()).collect();
            return Err(self.not_in_equilibrium(time, &all, &self.h.clone(), None));
        }
        Ok(())
    }

    /// The transformed LCP of the current choice of `S` (from the pairs'
    /// LCP in `self.base` and the modal loads `self.h`) into `self.lcp`,
    /// solved, and the pairs' unknowns and the amplitudes recovered into
    /// `self.zfull`, `self.amplitude` and checked against the pairs'
    /// conditions.
    fn reduced_solve(
        &mut self,
        mu: &[f64],
        solver: &mut dyn LcpSolver,
        warm: bool,
    ) -> Result<(), LcpError> {
        let dim = self.lcp.q.nrows();
        let base = self.base.lcp();
        self.reduction.transform(
            base.matrix(),
            base.q(),
            &self.h,
            &mut self.lcp.matrix,
            &mut self.lcp.q,
        );
        // A frictionless pair's tangential force is zero and its slip is
        // free: Tp = Tm = 0, and lambda = max(0, -slip) follows from the
        // solution. Its tangential rows are taken out of the LCP (an
        // identity block with q = 0, never basic for z): kept, they form a
        // degenerate sub-problem (Tm = -Tp) that the elimination couples to
        // the exchanged normal forces (the C entries 2 Gt of tilted
        // normals, the B_N entries of the Sp rows), and Lemke's path ended
        // on a ray (the mortar Hertz block, issue 12).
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
        self.frictionless_multipliers(mu);
        let mut check = self.pair_residual();
        if check > 1e-8 {
            self.amplitudes_from_loaded_rows();
            check = self.pair_residual();
        }
        if check > 1e-8 {
            return Err(LcpError::Unverified {
                residual: check,
                tolerance: 1e-8,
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
            .any(|&i| i % 3 == 1 && self.zfull[i - 1] <= 1e-9 * largest)
    }

    /// `S` chosen again among the pairs that carry a normal force in the
    /// recovered solution (written to `self.spare_loaded`); `true` if that
    /// choice holds no `Tp` of an open pair, else the previous choice is
    /// restored and `false`.
    fn reselect_loaded(&mut self, mu: &[f64]) -> bool {
        let nc = self.zfull.len() / 3;
        let largest = (0..nc).fold(0.0f64, |m, j| m.max(self.zfull[3 * j]));
        let mut fresh = std::mem::take(&mut self.spare_loaded);
        fresh.clear();
        fresh.extend((0..nc).map(|j| self.zfull[3 * j] > 1e-9 * largest));
        let chosen = self.reduction.select(&self.g, mu, Some(&fresh));
        self.spare_loaded = fresh;
        if chosen && !self.exchanges_an_open_tangent() {
            return true;
        }
        self.restore_selection(mu);
        false
    }

    /// `S` as chosen from the preferred pairs `self.loaded` (before
    /// [`reselect_loaded`](Self::reselect_loaded)).
    fn restore_selection(&mut self, mu: &[f64]) {
        let nc = mu.len();
        let loaded = self.loaded.as_deref().filter(|l| l.len() == nc);
        self.reducible = self.reduction.select(&self.g, mu, loaded);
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
    fn pair_residual(&mut self) -> f64 {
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
                        0 => self.g[(j, m)],
                        _ => self.g[(nc + j, m)],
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
    fn frictionless_multipliers(&mut self, mu: &[f64]) {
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
                slip += am * self.g[(nc + j, m)];
            }
            self.zfull[l] = (-slip / a[(i, l)]).max(0.0);
        }
    }

    /// The amplitudes by least squares on the gap and `Sp` rows whose
    /// unknown carries a force (there `w = 0`): `B_T a = -(A z + q)_T`.
    fn amplitudes_from_loaded_rows(&mut self) {
        let r = self.amplitude.len();
        let n = self.zfull.len();
        let nc = n / 3;
        let zmax = self.zfull.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        // w without the modal part, then the normal equations.
        let mut normal = std::mem::take(&mut self.normal_equations);
        let mut rhs = std::mem::take(&mut self.normal_rhs);
        normal.iter_mut().for_each(|x| *x = 0.0);
        rhs.iter_mut().for_each(|x| *x = 0.0);
        for i in (0..n).filter(|&i| i % 3 != 2 && self.zfull[i] > 1e-9 * zmax) {
            let j = i / 3;
            let row = |m: usize| match i % 3 {
                0 => self.g[(j, m)],
                _ => self.g[(nc + j, m)],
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
        // Cholesky-free: Gauss-Jordan on the small system (r <= 3 per body).
        if solve_small(&mut normal, &mut rhs, r) {
            self.amplitude.copy_from_slice(&rhs[..r]);
        }
        self.normal_equations = normal;
        self.normal_rhs = rhs;
    }

    /// The error for loads that no contact forces within the friction cones
    /// balance: the unbalanced part of `h` over `modes` is its distance to
    /// the cone the pairs can supply (a small non-negative least-squares
    /// problem, solved as an LCP), reported for the body where it is
    /// largest.
    fn not_in_equilibrium(
        &self,
        time: f64,
        modes: &[usize],
        h: &[f64],
        failure: Option<(LcpError, Box<Lcp>)>,
    ) -> StaticError {
        let nc = self.q.nrows() / 2;
        let mu = self.base.mu();
        let na = modes.len();
        // Generators: the edges n +- mu t of every pair's friction cone, in
        // the modal coordinates.
        let mut gen = Mat::<f64>::zeros(na, 2 * nc);
        for (k, &m) in modes.iter().enumerate() {
            for j in 0..nc.min(mu.len()) {
                let (gn, gt) = (self.g[(j, m)], self.g[(nc + j, m)]);
                gen[(k, 2 * j)] = gn + mu[j] * gt;
                gen[(k, 2 * j + 1)] = gn - mu[j] * gt;
            }
        }
        let hv: Vec<f64> = modes.iter().map(|&m| h[m]).collect();
        let mut residual = hv.clone();
        if nc > 0 && mu.len() == nc {
            let a = gen.transpose() * &gen;
            let q = faer::Col::from_fn(2 * nc, |i| (0..na).map(|k| gen[(k, i)] * hv[k]).sum());
            if let Ok(lcp) = Lcp::new(a, q) {
                if let Ok(sol) = Lemke::default().solve(&lcp, None) {
                    for (k, r) in residual.iter_mut().enumerate() {
                        *r += (0..2 * nc).map(|i| gen[(k, i)] * sol.z()[i]).sum::<f64>();
                    }
                }
            }
        }
        // The body with the largest unbalanced part.
        let mut by_body: Vec<(usize, f64)> = Vec::new();
        for (k, &m) in modes.iter().enumerate() {
            let body = self.modes[m].body;
            match by_body.iter_mut().find(|(b, _)| *b == body) {
                Some(entry) => entry.1 += residual[k] * residual[k],
                None => by_body.push((body, residual[k] * residual[k])),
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
        for (k, &m) in modes.iter().enumerate() {
            let mode = &self.modes[m];
            if mode.body == body {
                for i in 0..3 {
                    e3[i] += residual[k] * mode.basis[i];
                }
                reference = Some((mode.centre, mode.size));
            }
        }
        let (centre, size) = reference.unwrap_or(([0.0, 0.0], 1.0));
        let force = [e3[0], e3[1]];
        let moment = e3[2] * size;
        let total = residual.iter().map(|r| r * r).sum::<f64>().sqrt();
        let scale = hv.iter().map(|r| r * r).sum::<f64>().sqrt();
        if let Some((error, lcp)) = failure {
            if total <= 1e-9 * scale {
                // Rigidly the loads can be balanced: the solver failed.
                return StaticError::Lcp { time, error, lcp };
            }
            return StaticError::NotInEquilibrium {
                time,
                body,
                motion: RigidMotion::along(e3, centre, size),
                unbalanced_force: force,
                unbalanced_moment: moment,
                lcp: Some(lcp),
            };
        }
        StaticError::NotInEquilibrium {
            time,
            body,
            motion: RigidMotion::along(e3, centre, size),
            unbalanced_force: force,
            unbalanced_moment: moment,
            lcp: Some(Box::new(self.lcp.clone())),
        }
    }
}

/// Solve the `r x r` system `a x = b` (row-major `a`) in place by Gaussian
/// elimination with partial pivoting; `false` (nothing usable) if a pivot
/// is below `1e-12` of the largest entry.
fn solve_small(a: &mut [f64], b: &mut [f64], r: usize) -> bool {
    let largest = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if largest == 0.0 {
        return false;
    }
    for col in 0..r {
        let p = (col..r)
            .max_by(|&x, &y| a[x * r + col].abs().total_cmp(&a[y * r + col].abs()))
            .unwrap_or(col);
        if a[p * r + col].abs() <= 1e-12 * largest {
            return false;
        }
        if p != col {
            for j in 0..r {
                a.swap(p * r + j, col * r + j);
            }
            b.swap(p, col);
        }
        for i in col + 1..r {
            let f = a[i * r + col] / a[col * r + col];
            for j in col..r {
                a[i * r + j] -= f * a[col * r + j];
            }
            b[i] -= f * b[col];
        }
    }
    for col in (0..r).rev() {
        let mut x = b[col];
        for j in col + 1..r {
            x -= a[col * r + j] * b[j];
        }
        b[col] = x / a[col * r + col];
    }
    true
}

fn empty_lcp() -> Lcp {
    Lcp {
        matrix: Mat::zeros(0, 0),
        q: faer::Col::zeros(0),
        blocks: None,
        covering: None,
        matrix_version: next_matrix_version(),
        continues: None,
    }
}

/// Row products on vectors of the free DOFs.
trait DotFree {
    fn dot_free(&self, contact_dofs: &[usize], x: &[f64]) -> f64;
}

impl DotFree for crate::contact::ContactRow<'_> {
    fn dot_free(&self, contact_dofs: &[usize], x: &[f64]) -> f64 {
        self.entries()
            .iter()
            .map(|&(k, c)| c * x[contact_dofs[k]])
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::symmetric_eigen;
    use crate::prelude::*;
    use crate::problem::StaticSolution;

    /// The fallback of a static solve whose rigid-mode amplitudes were lost
    /// (`a` is a difference of terms of the transformed LCP's solution;
    /// when Lemke's method returns an open exchanged pair's `Sp` and `Sm`
    /// at 1e29 it has no digit left, and the statics fuzz found an `Ok`
    /// with a 1.3 % penetration before the pairs' check was added; that
    /// input was not kept). Here the amplitudes are spoiled by hand after
    /// an exact solve: the pairs' check sees it, and the least squares over
    /// the rows that carry a force gives them back.
    #[test]
    fn spoiled_amplitudes_are_seen_and_recovered_from_the_loaded_rows() {
        let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.1], 8, 4).unwrap();
        let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
        let steel = Material::plane_strain(
            Isotropic {
                youngs_modulus: 2.0e11,
                poissons_ratio: 0.3,
                density: 7800.0,
            },
            1.0,
        )
        .unwrap();
        let mut builder = DynamicContactProblem::builder();
        let block = builder.add_body(Body::new(mesh, steel));
        let mut simulation = builder
            // 1 um below the block: it settles by a rigid motion.
            .rigid_obstacle(Obstacle::floor(-1e-6).unwrap(), block, bottom, 0.5)
            .gravity([1.0, -9.81])
            .time_step(1e-4)
            .build()
            .unwrap();
        let mut solver = super::super::solver_for(&simulation).unwrap();
        let velocity = vec![0.0; simulation.dof_map.num_free()];
        let mut solution = StaticSolution::default();
        simulation
            .settle(&mut solver, 0.0, &velocity, &mut solution)
            .unwrap();
        assert_eq!(solver.amplitude.len(), 3);
        let exact = solver.amplitude.clone();
        let size = exact.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        assert!(size > 0.0);
        assert!(solver.pair_residual() < 1e-12, "{}", solver.pair_residual());
        for (k, a) in solver.amplitude.iter_mut().enumerate() {
            *a += [1e-2, -3e-3, 5e-3][k] * size;
        }
        assert!(solver.pair_residual() > 1e-4, "{}", solver.pair_residual());
        solver.amplitudes_from_loaded_rows();
        assert!(solver.pair_residual() < 1e-12, "{}", solver.pair_residual());
        for (a, b) in solver.amplitude.iter().zip(&exact) {
            assert!((a - b).abs() <= 1e-9 * size, "{a:e} vs {b:e}");
        }
    }

    #[test]
    fn jacobi_finds_the_null_space() {
        // Rank 2: rows (1, 0, 0) and (0, 1, 1).
        let a = [[1.0, 0.0, 0.0], [0.0, 1.0, 1.0], [0.0, 1.0, 1.0]];
        let (values, vectors) = symmetric_eigen(a);
        let k = (0..3).find(|&k| values[k].abs() < 1e-12).unwrap();
        let v = [vectors[0][k], vectors[1][k], vectors[2][k]];
        assert!(v[0].abs() < 1e-12);
        assert!((v[1] + v[2]).abs() < 1e-12);
    }
}
