//! The pair operators `Q` (the LCP, eq. 61), `W` (the impulses, eqs. 62-67)
//! and `H` (their effect on the second LCP) from the blocks of
//! `M*^-1` and `M^-1` on the contact DOFs and the rows of `Dn`, `Dt`:
//!
//! ```text
//! Q = D_c B* D_c^T    W = D_c B D_c^T    H = D_c (B* He + B Hm) D_c^T
//! ```
//!
//! with `B* = E_c^T M*^-1 E_c`, `B = E_c^T M^-1 E_c` (see [`super::operators`]).
//! The entries of node-to-node and obstacle rows are double sums over
//! both rows' entries (the paper's examples, bit for bit). Surface rows change
//! at every step of sliding: their entries come from the products
//! `t_a = B d_a` of each row with the blocks, formed only on the DOFs of
//! the bodies the row touches (the blocks vanish between bodies), and each
//! pair block of the operators is formed once and mirrored, so they are
//! symmetric bit for bit and a rebuild of the changed pairs only gives
//! exactly what a full rebuild gives.

use faer::Mat;

use crate::contact::ContactSet;

use super::damping::Damping;
use super::KimKwak;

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
    /// `t_a = (E_c^T M*^-1 E_c) d_a` for every row `a` (and the same for
    /// `M^-1`, and for `H`'s per-DOF coefficients under damping), each
    /// a contiguous column. Entry `(a, b)` of `Q` is then
    /// `d_a . t_b = sum_l c_l(a) t_b[l]` over the (at most six) entries of
    /// row `a`, so a changed row costs one product and `O(nc)` short sums
    /// instead of `O(nc)` double sums over both rows' entries. Empty without
    /// surfaces (node-to-node and obstacle pairs keep their double sums, bit
    /// for bit).
    columns: RowColumns,
}

/// The products `blocks * d_a` of every row `a` (see [`PairOperators`]):
/// the normal rows' in `[0]`, the tangent rows' in `[1]`, column `j` for
/// pair `j`; `h` only with damping.
#[derive(Debug)]
struct RowColumns {
    effective: [Mat<f64>; 2],
    mass: [Mat<f64>; 2],
    h: [Mat<f64>; 2],
    runs: Runs,
    /// Per stacked row: the runs in which its columns may hold non-zeros.
    written: Vec<u64>,
}

/// A block and its per-DOF multipliers (`None`: one), a term of a row's
/// product.
type BlockTerm<'a> = (&'a Mat<f64>, Option<&'a [f64]>);

/// Runs of consecutive contact DOFs between which both blocks vanish
/// exactly: the DOFs of different bodies, which `M*` and `M` never couple.
/// A column of a block is zero outside its DOF's run, so the product of a
/// block with a row touches only the runs of the row's entries (two bodies'
/// DOFs out of all the contact DOFs). Found from the blocks themselves (set-up
/// only); at most 64 (neighbouring runs are merged beyond that), so that a
/// row's runs fit in a mask.
#[derive(Debug, Default)]
struct Runs {
    ranges: Vec<std::ops::Range<usize>>,
    run_of: Vec<u8>,
}

impl Runs {
    fn new(blocks: &ContactDofBlocks) -> Runs {
        let m = blocks.effective.nrows();
        // reach[i]: one past the last row that must share a run with row i.
        let mut reach: Vec<usize> = (1..=m).collect();
        for block in [&blocks.effective, &blocks.mass] {
            for l in 0..m {
                let column = block.col_as_slice(l);
                let Some(first) = column.iter().position(|&x| x != 0.0) else {
                    continue;
                };
                let last = column.iter().rposition(|&x| x != 0.0).unwrap_or(first);
                let (lo, hi) = (first.min(l), (last + 1).max(l + 1));
                reach[lo] = reach[lo].max(hi);
            }
        }
        let mut ranges = Vec::new();
        let (mut start, mut end) = (0, 0);
        for (i, &r) in reach.iter().enumerate() {
            end = end.max(r);
            if end == i + 1 {
                ranges.push(start..end);
                start = end;
            }
        }
        if ranges.len() > 64 {
            // Merge neighbours into at most 64 runs of about `m / 64` DOFs
            // (a merged run holds zeros, which cost time, not accuracy).
            let target = m.div_ceil(64);
            let mut merged: Vec<std::ops::Range<usize>> = Vec::with_capacity(64);
            for r in ranges {
                match merged.last_mut() {
                    Some(last) if last.len() < target => last.end = r.end,
                    _ => merged.push(r),
                }
            }
            ranges = merged;
        }
        let mut run_of = vec![0u8; m];
        for (k, r) in ranges.iter().enumerate() {
            run_of[r.clone()].fill(k as u8);
        }
        Runs { ranges, run_of }
    }

    /// The runs of a row's entries.
    fn mask(&self, entries: &[(usize, f64)]) -> u64 {
        entries
            .iter()
            .fold(0, |mask, &(l, _)| mask | 1 << self.run_of[l])
    }

    fn range_of(&self, l: usize) -> std::ops::Range<usize> {
        self.ranges[usize::from(self.run_of[l])].clone()
    }

    /// Zero the runs of `mask` in `column`.
    fn clear(&self, column: &mut [f64], mut mask: u64) {
        while mask != 0 {
            let k = mask.trailing_zeros() as usize;
            column[self.ranges[k].clone()].fill(0.0);
            mask &= mask - 1;
        }
    }
}

/// The pair blocks of [`pair_values`] with `hi >= lo`, written into the
/// columns of `lo` of `Q`, `W`, `H` (contiguous).
fn fill_lower_pair_blocks(
    [q, w, h]: [&mut Mat<f64>; 3],
    columns: &RowColumns,
    contact: &ContactSet,
    coefficients: &HCoefficients<'_>,
) {
    let nc = contact.len();
    for lo in 0..nc {
        let [(qn, qt), (wn, wt), (hn, ht)] = [&mut *q, &mut *w, &mut *h].map(|operator| {
            let (normal, tangent) = operator.as_mut().split_at_col_mut(nc);
            (
                contiguous(normal.col_mut(lo)),
                contiguous(tangent.col_mut(lo)),
            )
        });
        for hi in lo..nc {
            let values = pair_values(columns, contact, coefficients, lo, hi);
            for ((normal, tangent), v) in [
                (&mut *qn, &mut *qt),
                (&mut *wn, &mut *wt),
                (&mut *hn, &mut *ht),
            ]
            .into_iter()
            .zip(values)
            {
                normal[hi] = v[0];
                normal[nc + hi] = v[2];
                if hi > lo {
                    tangent[hi] = v[1];
                }
                tangent[nc + hi] = v[3];
            }
        }
    }
}

/// The entries of `Q`, `W` and `H` between the rows of pairs `lo` and
/// `hi >= lo`: entries `(x, y)` and `(y, x)` are both `d_x . t_y`
/// ([`row_times`]) for the row `x` that comes later in the order (pair,
/// then normal before tangent) and `y` the earlier one, so the operators
/// are symmetric bit for bit and each entry has one formula, whether it
/// is formed in a full rebuild or for a changed pair. Returned for `Q`,
/// `W`, `H`, each as (row of `hi`, column of `lo`): normal-normal,
/// normal-tangent, tangent-normal, tangent-tangent (for `hi == lo` the
/// second is not used: the third stands for it).
#[inline(always)]
fn pair_values(
    columns: &RowColumns,
    contact: &ContactSet,
    coefficients: &HCoefficients<'_>,
    lo: usize,
    hi: usize,
) -> [[f64; 4]; 3] {
    let (te, tm) = (
        [
            columns.effective[0].col_as_slice(lo),
            columns.effective[1].col_as_slice(lo),
        ],
        [
            columns.mass[0].col_as_slice(lo),
            columns.mass[1].col_as_slice(lo),
        ],
    );
    let (normal, tangent) = (
        contact.normal_row(hi).entries(),
        contact.tangent_row(hi).entries(),
    );
    // The sums of `row_times`, in the same order, in one pass over the
    // entries (one gather for both rows when they share their DOFs).
    let (sn, st) = if same_dofs(normal, tangent) {
        let (mut sn, mut st) = ([0.0; 4], [0.0; 4]);
        for (&(l, cn), &(_, ct)) in normal.iter().zip(tangent) {
            let t = [te[0][l], te[1][l], tm[0][l], tm[1][l]];
            for k in 0..4 {
                sn[k] += cn * t[k];
                st[k] += ct * t[k];
            }
        }
        (sn, st)
    } else {
        let sums =
            |entries: &[(usize, f64)]| [te[0], te[1], tm[0], tm[1]].map(|t| row_times(entries, t));
        (sums(normal), sums(tangent))
    };
    let q = [sn[0], sn[1], st[0], st[1]];
    let w = [sn[2], sn[3], st[2], st[3]];
    let h = match coefficients {
        HCoefficients::Uniform { mass, effective } => {
            std::array::from_fn(|k| mass * w[k] + effective * q[k])
        }
        HCoefficients::PerDof { .. } => {
            let th = [columns.h[0].col_as_slice(lo), columns.h[1].col_as_slice(lo)];
            [
                row_times(normal, th[0]),
                row_times(normal, th[1]),
                row_times(tangent, th[0]),
                row_times(tangent, th[1]),
            ]
        }
    };
    [q, w, h]
}

/// Copy the strict lower triangle of a square matrix onto its upper one,
/// by tiles: each tile above the diagonal is the transpose of its mirror
/// below (two disjoint blocks, so faer's copy serves).
fn mirror_lower(mut block: faer::MatMut<'_, f64>) {
    const TILE: usize = 64;
    let n = block.nrows();
    for start in (0..n).step_by(TILE) {
        let width = TILE.min(n - start);
        // The diagonal tile, in place.
        for j in start..start + width {
            for i in start..j {
                block[(i, j)] = block[(j, i)];
            }
        }
        // The tiles right of it, from those below it.
        if start + width < n {
            let (left, right) = block.as_mut().split_at_col_mut(start + width);
            let below = left
                .as_ref()
                .submatrix(start + width, start, n - start - width, width);
            right
                .submatrix_mut(start, 0, width, n - start - width)
                .copy_from(below.transpose());
        }
    }
}

/// A column of a dense matrix as a slice (faer stores them contiguously).
fn contiguous(column: faer::ColMut<'_, f64>) -> &mut [f64] {
    column
        .try_as_col_major_mut()
        .expect("a dense matrix's columns are contiguous")
        .as_slice_mut()
}

/// Whether two rows have their entries on the same DOFs, in the same
/// order (a pair's normal and tangent rows, unless one of them left out a
/// zero product).
#[inline(always)]
fn same_dofs(x: &[(usize, f64)], y: &[(usize, f64)]) -> bool {
    x.len() == y.len() && x.iter().zip(y).all(|(a, b)| a.0 == b.0)
}

/// `d_a . t`: the sum of row `a`'s entries times the product column `t`,
/// the one formula for entry `(a, b)` of `Q`, `W`, `H` whether it is
/// formed with column `b` or with row `a`.
#[inline(always)]
fn row_times(entries: &[(usize, f64)], t: &[f64]) -> f64 {
    let mut sum = 0.0;
    for &(l, c) in entries {
        sum += c * t[l];
    }
    sum
}

impl PairOperators {
    pub(crate) fn new(pairs: usize) -> PairOperators {
        let size = 2 * pairs;
        let empty = || [Mat::zeros(0, 0), Mat::zeros(0, 0)];
        PairOperators {
            q: Mat::zeros(size, size),
            w: Mat::zeros(size, size),
            h: Mat::zeros(size, size),
            columns: RowColumns {
                effective: empty(),
                mass: empty(),
                h: empty(),
                runs: Runs::default(),
                written: Vec::new(),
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
            if columns.written.len() != 2 * nc || columns.effective[0].nrows() != m {
                let zeros = |cols| [Mat::zeros(m, cols), Mat::zeros(m, cols)];
                columns.effective = zeros(nc);
                columns.mass = zeros(nc);
                columns.h = zeros(if per_dof { nc } else { 0 });
                columns.runs = Runs::new(blocks);
                columns.written = vec![0; 2 * nc];
            }
            for c in 0..nc {
                self.set_pair_columns(contact, blocks, &coefficients, c);
            }
            self.set_all_pair_blocks(contact, &coefficients);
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
        if contact.surface_count() > 0 && self.columns.written.len() == 2 * nc {
            // Every product first, so that each entry below reads current
            // products: then it is the value `recompute` gives.
            for c in (0..nc).filter(|&c| contact.row_changed(c)) {
                self.set_pair_columns(contact, blocks, &coefficients, c);
            }
            // The entries between each changed pair and every pair; with
            // half of the pairs changed or more (a sliding block changes all
            // of them) every entry instead, which forms each once. Every
            // entry is the same sum either way.
            let changed = (0..nc).filter(|&c| contact.row_changed(c)).count();
            if 2 * changed >= nc {
                self.set_all_pair_blocks(contact, &coefficients);
                return;
            }
            for c in (0..nc).filter(|&c| contact.row_changed(c)) {
                for j in 0..nc {
                    self.set_pair_block(contact, &coefficients, c, j);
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

    /// The products of pair `c`'s normal and tangent rows with the blocks:
    /// `t = sum_l c_l blocks[:, l]` over each row's entries, on the runs
    /// of those entries only (the blocks vanish elsewhere). When both rows
    /// have their entries on the same DOFs (the usual case: zero products
    /// are left out of a row, so a face along an axis differs), one pass
    /// over each column of the blocks serves both.
    fn set_pair_columns(
        &mut self,
        contact: &ContactSet,
        blocks: &ContactDofBlocks,
        coefficients: &HCoefficients<'_>,
        c: usize,
    ) {
        let nc = contact.len();
        let rows = [
            contact.normal_row(c).entries(),
            contact.tangent_row(c).entries(),
        ];
        let columns = &mut self.columns;
        let runs = &columns.runs;
        let now = [runs.mask(rows[0]), runs.mask(rows[1])];
        // Runs written before and not now are cleared; the others take
        // their first term as a product.
        let stale = [
            columns.written[c] & !now[0],
            columns.written[nc + c] & !now[1],
        ];
        columns.written[c] = now[0];
        columns.written[nc + c] = now[1];
        let uniform = [(&blocks.effective, None), (&blocks.mass, None)];
        let per_dof = match coefficients {
            HCoefficients::PerDof { mass, effective } => Some([
                (&blocks.effective, Some(*effective)),
                (&blocks.mass, Some(*mass)),
            ]),
            HCoefficients::Uniform { .. } => None,
        };
        let targets: [(&mut [Mat<f64>; 2], &[BlockTerm<'_>]); 3] = [
            (&mut columns.effective, &uniform[..1]),
            (&mut columns.mass, &uniform[1..]),
            (&mut columns.h, per_dof.as_ref().map_or(&[][..], |t| &t[..])),
        ];
        let same_dofs = same_dofs(rows[0], rows[1]);
        for (products, terms) in targets {
            if terms.is_empty() {
                continue;
            }
            let [normal, tangent] = products;
            let (tn, tt) = (normal.col_as_slice_mut(c), tangent.col_as_slice_mut(c));
            runs.clear(tn, stale[0]);
            runs.clear(tt, stale[1]);
            // The runs of each column that hold a first term.
            let mut started = [0u64; 2];
            for &(block, scale) in terms {
                let scale = |l: usize| scale.map_or(1.0, |s| s[l]);
                if same_dofs {
                    for (&(l, cn), &(_, ct)) in rows[0].iter().zip(rows[1]) {
                        let (range, s) = (runs.range_of(l), scale(l));
                        let (yn, yt) = (&mut tn[range.clone()], &mut tt[range.clone()]);
                        let (x, (an, at)) = (&block.col_as_slice(l)[range], (cn * s, ct * s));
                        let bit = 1 << runs.run_of[l];
                        if started[0] & bit == 0 {
                            for ((yn, yt), &x) in yn.iter_mut().zip(yt.iter_mut()).zip(x) {
                                (*yn, *yt) = (an * x, at * x);
                            }
                            started = started.map(|m| m | bit);
                        } else {
                            crate::kernels::axpy2(yn, yt, x, an, at);
                        }
                    }
                    continue;
                }
                for ((t, row), started) in [(&mut *tn, rows[0]), (&mut *tt, rows[1])]
                    .into_iter()
                    .zip(started.iter_mut())
                {
                    for &(l, cl) in row {
                        let range = runs.range_of(l);
                        let (y, x, a) = (
                            &mut t[range.clone()],
                            &block.col_as_slice(l)[range],
                            cl * scale(l),
                        );
                        let bit = 1 << runs.run_of[l];
                        if *started & bit == 0 {
                            y.iter_mut().zip(x).for_each(|(y, &x)| *y = a * x);
                            *started |= bit;
                        } else {
                            crate::kernels::axpy(y, x, a);
                        }
                    }
                }
            }
        }
    }

    /// Every entry of `Q`, `W` and `H` (surface contacts): the pair blocks
    /// of [`pair_values`] with `hi >= lo`, written into the columns of `lo`
    /// (contiguous), then the other half copied from them.
    fn set_all_pair_blocks(&mut self, contact: &ContactSet, coefficients: &HCoefficients<'_>) {
        let nc = contact.len();
        let (columns, operators) = (&self.columns, [&mut self.q, &mut self.w, &mut self.h]);
        fill_lower_pair_blocks(operators, columns, contact, coefficients);
        // Entry (x, y) for the rows x that come before y in the order
        // (pair, then normal before tangent) is entry (y, x). By blocks:
        // the normal-normal and tangent-tangent blocks were written on and
        // below their diagonals, the tangent-normal block on and below its
        // diagonal, the normal-tangent block below it.
        for operator in [&mut self.q, &mut self.w, &mut self.h] {
            let (top, bottom) = operator.as_mut().split_at_row_mut(nc);
            let (mut normal_normal, mut normal_tangent) = top.split_at_col_mut(nc);
            let (mut tangent_normal, mut tangent_tangent) = bottom.split_at_col_mut(nc);
            tangent_normal.copy_from_strict_triangular_upper(normal_tangent.as_ref().transpose());
            normal_tangent.copy_from_triangular_upper(tangent_normal.as_ref().transpose());
            mirror_lower(normal_normal.as_mut());
            mirror_lower(tangent_tangent.as_mut());
        }
    }

    /// The entries of `Q`, `W` and `H` between the rows of the changed pair
    /// `c` and those of pair `j`, written at both places.
    fn set_pair_block(
        &mut self,
        contact: &ContactSet,
        coefficients: &HCoefficients<'_>,
        c: usize,
        j: usize,
    ) {
        let nc = contact.len();
        let (lo, hi) = (c.min(j), c.max(j));
        let values = pair_values(&self.columns, contact, coefficients, lo, hi);
        let places = [(hi, lo), (hi, nc + lo), (nc + hi, lo), (nc + hi, nc + lo)];
        for (operator, v) in [
            (&mut self.q, values[0]),
            (&mut self.w, values[1]),
            (&mut self.h, values[2]),
        ] {
            for (k, &(x, y)) in places.iter().enumerate() {
                // Within one pair the tangent row comes after the normal
                // row: its entry (tangent, normal) stands for both.
                if hi == lo && k == 1 {
                    continue;
                }
                operator[(x, y)] = v[k];
                operator[(y, x)] = v[k];
            }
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
#[path = "pair_operators_tests.rs"]
mod tests;
