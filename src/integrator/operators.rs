//! The contact operators: blocks of `M*^-1` and `M^-1` on the contact
//! degrees of freedom, and the pair matrices `Q`, `W`, `H` built from them.
//!
//! Every row of `Dn` and `Dt` touches only the (at most four) degrees of
//! freedom of its pair's nodes. Let `c` be the sorted list of all free
//! degrees of freedom that any pair touches (`m` of them) and `E_c` the
//! `N x m` matrix of the corresponding unit columns, so that
//! `D = D_c E_c^T` with a small `D_c`. Then
//!
//! ```text
//! Q = D_c (E_c^T M*^-1 E_c) D_c^T        W = D_c (E_c^T M^-1 E_c) D_c^T
//! ```
//!
//! `M*` and `M` are factored with the contact degrees of freedom ordered
//! last (see `linalg::ContactOrderedCholesky`), so the `m x m` blocks
//! `E_c^T M*^-1 E_c` and `E_c^T M^-1 E_c` come from the dense trailing
//! blocks of the factors, without any solve. They do not depend on the
//! pairs' normals: when the rows change, only `Q`, `W` and `H` are rebuilt.
//! The operators remember the [`ContactSet::rows_version`] they were built
//! for, and rebuild themselves when it changes.

use std::cell::RefCell;

use faer::Mat;

use crate::assembly::SystemMatrices;
use crate::contact::ContactSet;
use crate::linalg::{ContactOrderedCholesky, FactorizationError, Solves};

use super::damping::{Damping, RayleighDamping};
use super::{IntegratorError, KimKwak};

/// The factored `M*` and `M^-1` (numeric work done once, at set-up), the
/// blocks of their inverses on the contact DOFs, and the pair operators
/// `Q`, `W`, `H` for the current rows of the contact set.
#[derive(Debug)]
pub(crate) struct Operators {
    /// `M*`, factored with the contact DOFs last.
    pub(crate) effective: ContactOrderedCholesky,
    /// `M^-1` (a factor of `M` with the contact DOFs last, or a lumped
    /// inverse); in a cell, because the velocity is formed from it on
    /// request ([`Integrator::velocity`](super::Integrator::velocity)
    /// takes `&self`).
    pub(crate) mass_inverse: RefCell<MassInverse>,
    /// The free DOFs any pair touches, sorted (`E_c`).
    pub(crate) contact_dofs: Vec<usize>,
    pub(crate) blocks: ContactDofBlocks,
    pub(crate) pairs: PairOperators,
    /// The damped scheme's coefficients (`None` without damping: the
    /// undamped scheme, bit for bit).
    pub(crate) damping: Option<Damping>,
    /// The [`ContactSet::rows_version`] `pairs` were built for.
    rows_version: u64,
}

impl Operators {
    /// Factor `M*` (and `M` for a consistent mass) with the contact DOFs of
    /// `contact` last, and build the pair operators for its current rows.
    pub(crate) fn new(
        params: &KimKwak,
        dt: f64,
        matrices: &SystemMatrices,
        contact: &ContactSet,
        damping: Option<&RayleighDamping>,
    ) -> Result<Operators, IntegratorError> {
        check_scales(matrices, dt)?;
        let contact_dofs = contact.contact_dofs().to_vec();
        let damping = damping
            .filter(|d| !d.is_zero())
            .map(|d| Damping::new(d, params, dt, &contact_dofs));
        let mut effective_matrix = matrices.combination(2.0 / (dt * dt), 2.0 * params.beta());
        if let Some(damping) = &damping {
            // M* = CM M + CK K with per-DOF coefficients: M and K are block
            // diagonal by body, so a column's coefficients are its body's.
            let col_ptr = matrices.pattern().col_ptr().to_vec();
            let (mass, stiffness) = (matrices.mass_values(), matrices.stiffness_values());
            let values = effective_matrix.val_mut();
            for j in 0..col_ptr.len() - 1 {
                let (cm, ck) = (damping.effective_mass[j], damping.effective_stiffness[j]);
                for p in col_ptr[j]..col_ptr[j + 1] {
                    values[p] = cm * mass[p] + ck * stiffness[p];
                }
            }
        }
        first_non_finite(effective_matrix.as_ref()).map_or(Ok(()), |(row, col, value)| {
            Err(IntegratorError::NonFiniteMatrix {
                matrix: "effective (M* = (2/dt^2) M + (2 gamma/dt) C + 2 beta K)",
                row,
                col,
                value,
                hint: if damping.is_some() {
                    "the time step is too small, or the material's scale or a Rayleigh damping \
                     coefficient too large for f64"
                } else {
                    "the time step is too small or the material's scale too large for f64"
                },
            })
        })?;
        let effective = ContactOrderedCholesky::with_kind(
            effective_matrix.as_ref(),
            &contact_dofs,
            "effective (M*)",
            params.factorization(),
            // Solved with at every step.
            Solves::Many,
        )?;
        let redistributed = matrices.mass_kind() == crate::assembly::MassMatrix::Redistributed;
        let mass_inverse = match matrices.lumped_mass_diagonal() {
            // The contact nodes carry no mass: `M^-1` does not exist there,
            // and the step never needs it (no impulses, no lazy velocity).
            None if redistributed => MassInverse::Massless,
            Some(diagonal) => {
                if diagonal.iter().any(|&m| m.is_nan() || m <= 0.0) {
                    return Err(FactorizationError::NotPositiveDefinite { matrix: "mass" }.into());
                }
                MassInverse::Diagonal(diagonal.iter().map(|m| 1.0 / m).collect())
            }
            // The same pattern: the ordering and symbolic analysis of M*.
            None => MassInverse::Factor(Box::new(ContactOrderedCholesky::with_structure_of(
                &effective,
                matrices.mass(),
                "mass",
            )?)),
        };
        let blocks = ContactDofBlocks {
            effective: effective.contact_block_of_inverse(),
            mass: mass_inverse.contact_block(&contact_dofs),
        };
        let mut pairs = PairOperators::new(contact.len());
        pairs.recompute(contact, &blocks, params, dt, damping.as_ref());
        Ok(Operators {
            effective,
            mass_inverse: RefCell::new(mass_inverse),
            contact_dofs,
            blocks,
            pairs,
            damping,
            rows_version: contact.rows_version(),
        })
    }

    /// Rebuild `Q`, `W`, `H` if the rows of `contact` changed since they
    /// were built (no solve, no allocation). Returns whether they were.
    pub(crate) fn update(&mut self, contact: &ContactSet, params: &KimKwak, dt: f64) -> bool {
        if contact.rows_version() == self.rows_version {
            return false;
        }
        let damping = self.damping.as_ref();
        if contact.previous_rows_version() == self.rows_version {
            // Built for the rows before the last update: only the pairs
            // that update changed need their rows and columns.
            self.pairs
                .recompute_changed(contact, &self.blocks, params, dt, damping);
        } else {
            self.pairs
                .recompute(contact, &self.blocks, params, dt, damping);
        }
        self.rows_version = contact.rows_version();
        true
    }
}

/// Before `M*` is formed and factored: `K` and `M` finite, and `2/dt^2 M`
/// representable, so that an overflow is reported as what it is rather
/// than as a matrix that is not positive definite.
fn check_scales(matrices: &SystemMatrices, dt: f64) -> Result<(), IntegratorError> {
    for (matrix, values, hint) in [
        (
            "stiffness",
            matrices.stiffness(),
            "a Young's modulus (or thickness) too large for f64?",
        ),
        (
            "mass",
            matrices.mass(),
            "a density (or thickness) too large for f64?",
        ),
    ] {
        if let Some((row, col, value)) = first_non_finite(values) {
            return Err(IntegratorError::NonFiniteMatrix {
                matrix,
                row,
                col,
                value,
                hint,
            });
        }
    }
    let coefficient = 2.0 / (dt * dt);
    let largest_mass = matrices
        .mass()
        .val()
        .iter()
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    if !(coefficient * largest_mass).is_finite() || !coefficient.is_finite() {
        return Err(IntegratorError::TimeStepTooSmall {
            dt,
            coefficient,
            largest_mass,
        });
    }
    Ok(())
}

/// The first stored entry of `matrix` that is not finite: row, column,
/// value.
fn first_non_finite(
    matrix: faer::sparse::SparseColMatRef<'_, usize, f64>,
) -> Option<(usize, usize, f64)> {
    let (col_ptr, row_idx, values) = (
        matrix.symbolic().col_ptr(),
        matrix.symbolic().row_idx(),
        matrix.val(),
    );
    let k = values.iter().position(|x| !x.is_finite())?;
    let col = col_ptr.partition_point(|&p| p <= k) - 1;
    Some((row_idx[k], col, values[k]))
}

/// How `M^-1` is applied.
#[derive(Debug)]
pub(crate) enum MassInverse {
    /// Consistent mass: a sparse Cholesky factor of `M`, contact DOFs last.
    Factor(Box<ContactOrderedCholesky>),
    /// Lumped mass: the inverse of the diagonal.
    Diagonal(Vec<f64>),
    /// Redistributed mass: `M` is singular on the contact DOFs, so there
    /// is no `M^-1`; the impact correction, the only user of `M^-1 E_c`,
    /// is skipped, and `W = 0`.
    Massless,
}

impl MassInverse {
    /// `out = M^-1 E_c g` (`g` on the contact DOFs `contact_dofs`).
    pub(crate) fn apply_to_contact(&mut self, contact_dofs: &[usize], g: &[f64], out: &mut [f64]) {
        match self {
            MassInverse::Factor(factor) => {
                factor.start_contact_only(g);
                factor.backward(out);
            }
            MassInverse::Diagonal(inverse) => {
                out.iter_mut().for_each(|x| *x = 0.0);
                for (&d, &gl) in contact_dofs.iter().zip(g) {
                    out[d] = inverse[d] * gl;
                }
            }
            // Never called: no impulse is applied with massless contact
            // nodes (`Integrator` skips the impact correction).
            MassInverse::Massless => out.iter_mut().for_each(|x| *x = 0.0),
        }
    }

    /// `E_c^T M^-1 E_c` (set-up only).
    pub(crate) fn contact_block(&self, contact_dofs: &[usize]) -> Mat<f64> {
        match self {
            MassInverse::Factor(factor) => factor.contact_block_of_inverse(),
            MassInverse::Massless => Mat::zeros(contact_dofs.len(), contact_dofs.len()),
            MassInverse::Diagonal(inverse) => {
                let m = contact_dofs.len();
                Mat::from_fn(m, m, |k, l| {
                    if k == l {
                        inverse[contact_dofs[k]]
                    } else {
                        0.0
                    }
                })
            }
        }
    }
}

/// `E_c^T M*^-1 E_c` and `E_c^T M^-1 E_c`.
#[derive(Debug)]
pub(crate) struct ContactDofBlocks {
    pub(crate) effective: Mat<f64>,
    pub(crate) mass: Mat<f64>,
}

/// The dense pair operators for the current rows: `Q`, `W` and `H`, each
/// `2 nc x 2nc` with the normal rows first (`0..nc`) and the tangent rows
/// after (`nc..2nc`).
#[derive(Debug)]
pub(crate) struct PairOperators {
    pub(crate) q: Mat<f64>,
    pub(crate) w: Mat<f64>,
    pub(crate) h: Mat<f64>,
    /// With surface contacts: the products of the blocks with the rows,
    /// stored transposed (`2 nc x m`): row `a` is `((E_c^T M*^-1 E_c) d_a)^T`
    /// (and the same for `M^-1`, and for `H`'s per-DOF coefficients under
    /// damping). Since the blocks are symmetric, entry `(a, b)` of `Q` is
    /// `d_b . t_a = sum_l c_l(b) T[a, l]` over the (at most six) entries of
    /// row `b`: a column of `Q` is a few contiguous `y += c x` over columns
    /// of `T`, and a changed row costs one row of `T` and `O(nc)` entries
    /// instead of `O(nc)` double sums over both rows' entries. Empty without
    /// surfaces (node-to-node and obstacle pairs keep their double sums, bit
    /// for bit).
    columns: RowColumns,
}

/// The products `blocks * d_a` for every row `a`, transposed (see
/// [`PairOperators`]); `h` only with damping; `scratch` one product.
#[derive(Debug)]
struct RowColumns {
    effective: Mat<f64>,
    mass: Mat<f64>,
    h: Mat<f64>,
    scratch: Vec<f64>,
}

impl PairOperators {
    pub(crate) fn new(pairs: usize) -> PairOperators {
        let size = 2 * pairs;
        PairOperators {
            q: Mat::zeros(size, size),
            w: Mat::zeros(size, size),
            h: Mat::zeros(size, size),
            columns: RowColumns {
                effective: Mat::zeros(0, 0),
                mass: Mat::zeros(0, 0),
                h: Mat::zeros(0, 0),
                scratch: Vec::new(),
            },
        }
    }

    /// Rebuild from the current rows of `contact` (no allocation). With
    /// damping the coefficients of `H` are per contact DOF:
    /// `H = D (M*^-1 He + M^-1 Hm) D^T` (`He`, `Hm` diagonal; the blocks
    /// vanish between the DOFs of different bodies, where they differ).
    pub(crate) fn recompute(
        &mut self,
        contact: &ContactSet,
        blocks: &ContactDofBlocks,
        params: &KimKwak,
        dt: f64,
        damping: Option<&Damping>,
    ) {
        let nc = contact.len();
        let coefficients = HCoefficients::new(params, dt, damping);
        if contact.surface_count() > 0 {
            // Allocates at set-up only: the shapes never change afterwards.
            let (m, per_dof) = (blocks.effective.nrows(), damping.is_some());
            let columns = &mut self.columns;
            if columns.effective.shape() != (2 * nc, m) {
                columns.effective = Mat::zeros(2 * nc, m);
                columns.mass = Mat::zeros(2 * nc, m);
                columns.h = Mat::zeros(2 * nc, if per_dof { m } else { 0 });
                columns.scratch = vec![0.0; m];
            }
            for b in 0..2 * nc {
                self.set_column(contact, blocks, &coefficients, b);
            }
            for b in 0..2 * nc {
                self.set_operator_column(contact, &coefficients, b);
            }
            return;
        }
        for b in 0..2 * nc {
            for a in 0..2 * nc {
                self.set_entry(contact, blocks, &coefficients, a, b);
            }
        }
    }

    /// Rebuild the rows and columns of the pairs whose rows the contact
    /// set's last update changed ([`ContactSet::row_changed`]); the other
    /// entries keep their values, which are those [`recompute`](Self::recompute)
    /// would give (each entry is the same sum, in the same order).
    pub(crate) fn recompute_changed(
        &mut self,
        contact: &ContactSet,
        blocks: &ContactDofBlocks,
        params: &KimKwak,
        dt: f64,
        damping: Option<&Damping>,
    ) {
        let nc = contact.len();
        let coefficients = HCoefficients::new(params, dt, damping);
        if contact.surface_count() > 0 && self.columns.effective.nrows() == 2 * nc {
            // Every column first, so that each entry below reads current
            // columns: then it is the value `recompute` gives.
            for c in (0..nc).filter(|&c| contact.row_changed(c)) {
                self.set_column(contact, blocks, &coefficients, c);
                self.set_column(contact, blocks, &coefficients, nc + c);
            }
            // Column `a` of `Q`, `W`, `H` (contiguous) and row `a` (strided)
            // of each changed pair; with half of the pairs changed or more
            // (a sliding block changes all of them) every column instead,
            // which writes each entry once. Every entry is the same dot
            // product either way.
            let changed = (0..nc).filter(|&c| contact.row_changed(c)).count();
            if 2 * changed >= nc {
                for b in 0..2 * nc {
                    self.set_operator_column(contact, &coefficients, b);
                }
                return;
            }
            for c in (0..nc).filter(|&c| contact.row_changed(c)) {
                for a in [c, nc + c] {
                    self.set_operator_column(contact, &coefficients, a);
                    self.set_operator_row(contact, &coefficients, a);
                }
            }
            return;
        }
        for c in (0..nc).filter(|&c| contact.row_changed(c)) {
            for a in [c, nc + c] {
                for b in 0..2 * nc {
                    self.set_entry(contact, blocks, &coefficients, a, b);
                    self.set_entry(contact, blocks, &coefficients, b, a);
                }
            }
        }
    }

    /// Row `a` of the row products: `(blocks * d_a)^T` (the blocks are
    /// symmetric, so their columns `l` of the row's entries are summed).
    fn set_column(
        &mut self,
        contact: &ContactSet,
        blocks: &ContactDofBlocks,
        coefficients: &HCoefficients<'_>,
        a: usize,
    ) {
        let row = contact.stacked_row(a);
        let columns = &mut self.columns;
        let t = &mut columns.scratch;
        for (tt, block) in [
            (&mut columns.effective, &blocks.effective),
            (&mut columns.mass, &blocks.mass),
        ] {
            // The first term as a product (what `axpy` gives it from zero).
            match row.entries().split_first() {
                Some((&(l, cl), rest)) => {
                    for (x, &v) in t.iter_mut().zip(block.col_as_slice(l)) {
                        *x = cl * v;
                    }
                    for &(l, cl) in rest {
                        crate::kernels::axpy(t, block.col_as_slice(l), cl);
                    }
                }
                None => t.fill(0.0),
            }
            for (l, &v) in t.iter().enumerate() {
                tt[(a, l)] = v;
            }
        }
        if let HCoefficients::PerDof { mass, effective } = coefficients {
            t.iter_mut().for_each(|x| *x = 0.0);
            for &(l, cl) in row.entries() {
                crate::kernels::axpy(t, blocks.effective.col_as_slice(l), cl * effective[l]);
                crate::kernels::axpy(t, blocks.mass.col_as_slice(l), cl * mass[l]);
            }
            for (l, &v) in t.iter().enumerate() {
                columns.h[(a, l)] = v;
            }
        }
    }

    /// Column `b` of `Q`, `W` and `H`: `sum_l c_l(b) T[:, l]` over the
    /// entries of row `b`, in contiguous `y += c x` loops (plain products
    /// and sums, no fused multiply-add, so that
    /// [`set_operator_row`](Self::set_operator_row) gives each entry bit
    /// for bit).
    fn set_operator_column(
        &mut self,
        contact: &ContactSet,
        coefficients: &HCoefficients<'_>,
        b: usize,
    ) {
        let size = 2 * contact.len();
        let entries = contact.stacked_row(b).entries();
        let columns = &self.columns;
        let q = &mut self.q.col_as_slice_mut(b)[..size];
        let w = &mut self.w.col_as_slice_mut(b)[..size];
        q.fill(0.0);
        w.fill(0.0);
        for &(l, cl) in entries {
            let (te, tw) = (
                &columns.effective.col_as_slice(l)[..size],
                &columns.mass.col_as_slice(l)[..size],
            );
            for ((qa, wa), (&e, &m)) in q.iter_mut().zip(w.iter_mut()).zip(te.iter().zip(tw)) {
                *qa += cl * e;
                *wa += cl * m;
            }
        }
        let h = &mut self.h.col_as_slice_mut(b)[..size];
        match coefficients {
            HCoefficients::Uniform { mass, effective } => {
                for ((ha, &qa), &wa) in h.iter_mut().zip(q.iter()).zip(w.iter()) {
                    *ha = mass * wa + effective * qa;
                }
            }
            HCoefficients::PerDof { .. } => {
                h.fill(0.0);
                for &(l, cl) in entries {
                    for (ha, &t) in h.iter_mut().zip(&columns.h.col_as_slice(l)[..size]) {
                        *ha += cl * t;
                    }
                }
            }
        }
    }

    /// Row `a` of `Q`, `W` and `H`: each entry `(a, b)` the sum that
    /// [`set_operator_column`](Self::set_operator_column) forms for it,
    /// in the same order.
    fn set_operator_row(
        &mut self,
        contact: &ContactSet,
        coefficients: &HCoefficients<'_>,
        a: usize,
    ) {
        let columns = &self.columns;
        for b in 0..2 * contact.len() {
            let entries = contact.stacked_row(b).entries();
            let (mut q, mut w) = (0.0, 0.0);
            for &(l, cl) in entries {
                q += cl * columns.effective[(a, l)];
                w += cl * columns.mass[(a, l)];
            }
            let h = match coefficients {
                HCoefficients::Uniform { mass, effective } => mass * w + effective * q,
                HCoefficients::PerDof { .. } => {
                    let mut h = 0.0;
                    for &(l, cl) in entries {
                        h += cl * columns.h[(a, l)];
                    }
                    h
                }
            };
            self.q[(a, b)] = q;
            self.w[(a, b)] = w;
            self.h[(a, b)] = h;
        }
    }

    /// Entry `(a, b)` of `Q`, `W` and `H` (rows `a < nc` are normal rows,
    /// the others tangent rows).
    fn set_entry(
        &mut self,
        contact: &ContactSet,
        blocks: &ContactDofBlocks,
        coefficients: &HCoefficients<'_>,
        a: usize,
        b: usize,
    ) {
        let (row_a, row_b) = (contact.stacked_row(a), contact.stacked_row(b));
        let (mut q, mut w, mut h) = (0.0, 0.0, 0.0);
        match coefficients {
            HCoefficients::Uniform { mass, effective } => {
                for &(k, ck) in row_a.entries() {
                    for &(l, cl) in row_b.entries() {
                        q += ck * cl * blocks.effective[(k, l)];
                    }
                }
                for &(k, ck) in row_a.entries() {
                    for &(l, cl) in row_b.entries() {
                        w += ck * cl * blocks.mass[(k, l)];
                    }
                }
                h = mass * w + effective * q;
            }
            HCoefficients::PerDof { mass, effective } => {
                for &(k, ck) in row_a.entries() {
                    for &(l, cl) in row_b.entries() {
                        let (qkl, wkl) = (blocks.effective[(k, l)], blocks.mass[(k, l)]);
                        q += ck * cl * qkl;
                        w += ck * cl * wkl;
                        h += ck * cl * (effective[l] * qkl + mass[l] * wkl);
                    }
                }
            }
        }
        self.q[(a, b)] = q;
        self.w[(a, b)] = w;
        self.h[(a, b)] = h;
    }
}

/// The coefficients of `H = D (M*^-1 He + M^-1 Hm) D^T`: two numbers
/// without damping, one per contact DOF with it.
enum HCoefficients<'a> {
    Uniform {
        mass: f64,
        effective: f64,
    },
    PerDof {
        mass: &'a [f64],
        effective: &'a [f64],
    },
}

impl<'a> HCoefficients<'a> {
    fn new(params: &KimKwak, dt: f64, damping: Option<&'a Damping>) -> HCoefficients<'a> {
        match damping {
            Some(damping) => HCoefficients::PerDof {
                mass: &damping.impulse_mass_contact,
                effective: &damping.impulse_effective_contact,
            },
            None => HCoefficients::Uniform {
                mass: params.impulse_mass_coefficient(dt),
                effective: params.impulse_effective_coefficient(dt),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{BodyNode, Friction, NodeDofs, SurfaceMethod, SurfacePairing};

    /// Rebuilding the rows and columns of the changed pairs gives exactly
    /// the operators a full rebuild gives.
    #[test]
    fn partial_rebuild_equals_full_rebuild() {
        let slave = [[0.1, 0.01], [0.5, 0.01], [0.9, 0.01]];
        let master = [[1.2, 0.0], [0.8, 0.0], [0.4, 0.0], [0.0, 0.0]];
        let dofs = |n: BodyNode| {
            let (offset, x) = if n.body == 0 {
                (0, slave[n.node])
            } else {
                (3, master[n.node])
            };
            let g = 2 * (offset + n.node);
            NodeDofs {
                reference: x,
                global: [g, g + 1],
                free: [Some(g), Some(g + 1)],
            }
        };
        let surfaces = vec![SurfacePairing {
            slave_body: 0,
            slave: vec![0, 1, 2],
            master_body: 1,
            master: vec![0, 1, 2, 3],
            friction: Friction::coulomb(0.3).unwrap(),
            method: SurfaceMethod::NodeToSegment,
        }];
        let mut contact = ContactSet::with_surfaces(
            Vec::new(),
            surfaces,
            Vec::new(),
            |b| [3, 4].get(b).copied(),
            dofs,
        )
        .unwrap();
        let m = contact.contact_dofs().len();
        assert_eq!(m, 14);
        // Symmetric positive definite blocks with distinct entries.
        let b = Mat::from_fn(m, m, |i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0);
        let spd = |shift: f64| {
            let mut a = &b * b.transpose();
            for i in 0..m {
                a[(i, i)] += shift;
            }
            a
        };
        let blocks = ContactDofBlocks {
            effective: spd(1.0),
            mass: spd(2.0),
        };
        let params = KimKwak::new(0.3025, 0.6).unwrap();
        let mut u = vec![0.0; 14];
        assert!(contact.update(&u));
        let mut partial = PairOperators::new(contact.len());
        partial.recompute(&contact, &blocks, &params, 1e-3, None);
        // Slave node 1 slides onto the next master segment.
        u[2] = -0.2;
        assert!(contact.update(&u));
        assert!(!contact.row_changed(0) && contact.row_changed(1) && !contact.row_changed(2));
        partial.recompute_changed(&contact, &blocks, &params, 1e-3, None);
        let mut full = PairOperators::new(contact.len());
        full.recompute(&contact, &blocks, &params, 1e-3, None);
        assert_eq!(partial.q, full.q);
        assert_eq!(partial.w, full.w);
        assert_eq!(partial.h, full.h);
        // The products with the row columns are the double sums over both
        // rows' entries, to round-off.
        let coefficients = HCoefficients::new(&params, 1e-3, None);
        let mut sums = PairOperators::new(contact.len());
        for a in 0..2 * contact.len() {
            for b in 0..2 * contact.len() {
                sums.set_entry(&contact, &blocks, &coefficients, a, b);
            }
        }
        for (fast, slow) in [(&full.q, &sums.q), (&full.w, &sums.w), (&full.h, &sums.h)] {
            let scale = slow.norm_max();
            assert!(scale > 0.0);
            assert!((fast - slow).norm_max() <= 1e-14 * scale);
        }
        // The moved node's row is on the new segment (master nodes 2, 3).
        assert_eq!(contact.master_point(1).unwrap().0.segment, 2);
    }
}
