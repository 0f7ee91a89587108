//! Envelope ("profile", "skyline") Cholesky factorization with the contact
//! unknowns ordered last: the solver for small and slender meshes.
//!
//! For a mesh a few elements across (Example 1's rods are 6 elements
//! thick, Example 2's plate 8) a reverse Cuthill–McKee ordering gives a
//! factor whose rows are short contiguous runs: row `i` of `L` holds the
//! columns `first[i]..=i` and nothing else, because the Cholesky
//! factorization never fills outside the envelope of the matrix (George &
//! Liu, *Computer Solution of Large Sparse Positive Definite Systems*,
//! 1981, ch. 4). `L11` is kept by rows (for the factorization and the
//! backward substitution) and by columns (for the forward one), so each
//! substitution is one short contiguous `axpy` per unknown, which
//! vectorizes, where a general sparse factor does an indexed scatter per
//! entry. On these meshes that is about twice as fast per solve, and the
//! ordering and factorization cost a fraction of AMD's (measured in
//! `docs/performance.md`).
//!
//! With the unknowns that no contact pair touches (the interior, `n1` of
//! them) ordered first and the `m` contact unknowns last,
//!
//! ```text
//! L = | L11   0  |     L11: envelope rows (block diagonal over the bodies)
//!     | L21  L22 |     L21: one contiguous window per contact row
//!                      L22: dense m x m (the trailing block of
//!                           `ContactOrderedCholesky`)
//! ```
//!
//! The interior of each body is ordered by reverse Cuthill–McKee starting
//! from the interior unknowns next to the contact unknowns, so those come
//! last and the windows of `L21` are short. Row `r` of `L21` solves
//! `L11 z = A12 e_r`, which is nonzero from the first interior column that
//! `r` couples to up to the end of the bodies it touches: that is its
//! window.

use crate::kernels;

/// The ordering and the storage layout of an envelope factor.
#[derive(Debug, Clone)]
pub(crate) struct EnvelopeLayout {
    /// `forward[k]`: the original index at position `k`.
    pub(crate) forward: Vec<usize>,
    /// `inverse[i]`: the position of original index `i`.
    pub(crate) inverse: Vec<usize>,
    /// Number of interior unknowns (`n1`).
    interior: usize,
    /// `first[i]`: the first column of interior row `i` (`first[i] <= i`).
    first: Vec<usize>,
    /// `offset[i]..offset[i + 1]`: row `i`'s off-diagonal entries.
    offset: Vec<usize>,
    /// `column_offset[j]..column_offset[j + 1]`: column `j`'s entries below
    /// the diagonal, rows `j + 1..=last_j` with `last_j` the last interior
    /// row whose envelope reaches column `j`.
    column_offset: Vec<usize>,
    /// Window `window[r].0..window[r].1` of contact row `r` in `L21`.
    window: Vec<(usize, usize)>,
    /// `border_offset[r]..border_offset[r + 1]`: row `r`'s `L21` entries.
    border_offset: Vec<usize>,
}

impl EnvelopeLayout {
    /// Order the unknowns of the symmetric pattern `pattern` (both
    /// triangles) with `contact` (distinct, in range) last, in that order,
    /// and lay out the envelope of the factor.
    pub(crate) fn new(
        pattern: faer::sparse::SymbolicSparseColMatRef<'_, usize>,
        contact: &[usize],
    ) -> EnvelopeLayout {
        let n = pattern.nrows();
        let m = contact.len();
        let mut is_contact = vec![false; n];
        for &c in contact {
            is_contact[c] = true;
        }
        let neighbours = |v: usize| {
            pattern
                .row_idx_of_col_raw(v)
                .iter()
                .copied()
                .filter(move |&w| w != v)
        };
        let degree: Vec<usize> = (0..n)
            .map(|v| neighbours(v).filter(|&w| !is_contact[w]).count())
            .collect();

        // Reverse Cuthill–McKee, body by body (connected component of the
        // interior graph by connected component).
        let mut forward = Vec::with_capacity(n);
        let mut component_of = vec![usize::MAX; n];
        let mut component_end = Vec::new();
        let mut queue = Vec::new();
        let mut placed = vec![false; n];
        for root in 0..n {
            if is_contact[root] || component_of[root] != usize::MAX {
                continue;
            }
            // The component: a breadth-first search from `root`.
            let component = component_end.len();
            let mut members = vec![root];
            component_of[root] = component;
            let mut head = 0;
            while head < members.len() {
                let v = members[head];
                head += 1;
                for w in neighbours(v) {
                    if !is_contact[w] && component_of[w] == usize::MAX {
                        component_of[w] = component;
                        members.push(w);
                    }
                }
            }
            // Level 0: the members next to a contact unknown, in the order
            // of a Cuthill–McKee sweep of their own subgraph (so that a row
            // of nodes along a contact face stays in geometric order); a
            // body without contact starts from a pseudo-peripheral node.
            let is_seed: Vec<bool> = members
                .iter()
                .map(|&v| neighbours(v).any(|w| is_contact[w]))
                .collect();
            let mut seeds: Vec<usize> = members
                .iter()
                .zip(&is_seed)
                .filter(|(_, &s)| s)
                .map(|(&v, _)| v)
                .collect();
            if seeds.is_empty() {
                seeds.push(pseudo_peripheral(
                    &members,
                    &degree,
                    &neighbours,
                    &is_contact,
                ));
            } else {
                let mut in_seeds = vec![false; n];
                for &s in &seeds {
                    in_seeds[s] = true;
                }
                let seed_degree = |v: usize| neighbours(v).filter(|&w| in_seeds[w]).count();
                let mut ordered = Vec::with_capacity(seeds.len());
                let mut taken = vec![false; n];
                let mut rest = seeds.clone();
                rest.sort_by_key(|&v| (seed_degree(v), v));
                for &start in &rest {
                    if taken[start] {
                        continue;
                    }
                    taken[start] = true;
                    let begin = ordered.len();
                    ordered.push(start);
                    let mut head = begin;
                    while head < ordered.len() {
                        let v = ordered[head];
                        head += 1;
                        let before = ordered.len();
                        for w in neighbours(v) {
                            if in_seeds[w] && !taken[w] {
                                taken[w] = true;
                                ordered.push(w);
                            }
                        }
                        ordered[before..].sort_by_key(|&w| (seed_degree(w), w));
                    }
                }
                seeds = ordered;
            }
            // Cuthill–McKee from level 0, then reversed.
            queue.clear();
            for &s in &seeds {
                placed[s] = true;
                queue.push(s);
            }
            let mut head = 0;
            while head < queue.len() {
                let v = queue[head];
                head += 1;
                let before = queue.len();
                for w in neighbours(v) {
                    if !is_contact[w] && !placed[w] {
                        placed[w] = true;
                        queue.push(w);
                    }
                }
                queue[before..].sort_by_key(|&w| (degree[w], w));
            }
            forward.extend(queue.iter().rev());
            component_end.push(forward.len());
        }
        let interior = forward.len();
        forward.extend_from_slice(contact);
        let mut inverse = vec![0usize; n];
        for (k, &i) in forward.iter().enumerate() {
            inverse[i] = k;
        }

        // The envelope of L11: the first column of each row.
        let mut first = Vec::with_capacity(interior);
        let mut offset = Vec::with_capacity(interior + 1);
        offset.push(0);
        for (i, &v) in forward[..interior].iter().enumerate() {
            let f = neighbours(v)
                .map(|w| inverse[w])
                .filter(|&p| p < i)
                .min()
                .unwrap_or(i);
            first.push(f);
            offset.push(offset[i] + (i - f));
        }
        // The column profile of L11: the same entries by columns (with the
        // zeros of rows whose envelope starts later, if any), for a forward
        // substitution by columns.
        let mut last: Vec<usize> = (0..interior).collect();
        for (i, &f) in first.iter().enumerate() {
            for l in &mut last[f..i] {
                *l = (*l).max(i);
            }
        }
        let mut column_offset = Vec::with_capacity(interior + 1);
        column_offset.push(0);
        for (j, &l) in last.iter().enumerate() {
            column_offset.push(column_offset[j] + (l - j));
        }
        // The windows of L21.
        let mut window = Vec::with_capacity(m);
        let mut border_offset = Vec::with_capacity(m + 1);
        border_offset.push(0);
        for &c in contact {
            let mut start = usize::MAX;
            let mut end = 0;
            for w in neighbours(c) {
                let p = inverse[w];
                if p < interior {
                    start = start.min(p);
                    end = end.max(component_end[component_of[w]]);
                }
            }
            let w = if start == usize::MAX {
                (0, 0)
            } else {
                (start, end)
            };
            border_offset.push(border_offset.last().unwrap() + (w.1 - w.0));
            window.push(w);
        }
        EnvelopeLayout {
            forward,
            inverse,
            interior,
            first,
            offset,
            column_offset,
            window,
            border_offset,
        }
    }

    /// Stored entries: the envelope of `L11` with its diagonal, the windows
    /// of `L21` and the lower triangle of the dense `L22`.
    pub(crate) fn entries(&self) -> usize {
        let m = self.window.len();
        self.offset[self.interior] + self.interior + self.border_offset[m] + m * (m + 1) / 2
    }
}

/// A pseudo-peripheral node of a component (George & Liu's heuristic: the
/// last level of a breadth-first search, twice).
fn pseudo_peripheral<F, I>(
    members: &[usize],
    degree: &[usize],
    neighbours: &F,
    is_contact: &[bool],
) -> usize
where
    F: Fn(usize) -> I,
    I: Iterator<Item = usize>,
{
    let mut start = *members
        .iter()
        .min_by_key(|&&v| (degree[v], v))
        .expect("a component has a member");
    let mut level = std::collections::HashMap::with_capacity(members.len());
    let mut depth = 0;
    for _ in 0..4 {
        level.clear();
        level.insert(start, 0usize);
        let mut frontier = vec![start];
        let mut last = frontier.clone();
        let mut d = 0;
        while !frontier.is_empty() {
            last = frontier.clone();
            let mut next = Vec::new();
            for &v in &frontier {
                for w in neighbours(v) {
                    if !is_contact[w] && !level.contains_key(&w) {
                        level.insert(w, d + 1);
                        next.push(w);
                    }
                }
            }
            if !next.is_empty() {
                d += 1;
            }
            frontier = next;
        }
        let candidate = *last
            .iter()
            .min_by_key(|&&v| (degree[v], v))
            .expect("a level is not empty");
        if d <= depth {
            break;
        }
        depth = d;
        start = candidate;
    }
    start
}

/// The numeric envelope factor: `L11` and `L21`; `L22` goes to the caller's
/// dense matrix.
#[derive(Debug)]
pub(crate) struct EnvelopeFactor {
    layout: EnvelopeLayout,
    /// Off-diagonal entries of the rows of `L11`.
    values: Vec<f64>,
    /// The same entries by columns (see `EnvelopeLayout::last`).
    columns: Vec<f64>,
    /// `1 / L_ii` of `L11`.
    inverse_diagonal: Vec<f64>,
    /// The windows of `L21`.
    border: Vec<f64>,
}

/// `len` zeros, or `None` if the allocation fails.
fn zeros(len: usize) -> Option<Vec<f64>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).ok()?;
    v.resize(len, 0.0);
    Some(v)
}

/// A pivot was not positive: the matrix is not positive definite.
#[derive(Debug)]
pub(crate) struct NotPositiveDefinite;

impl EnvelopeFactor {
    /// Storage for a factor with `layout`; `None` if the memory cannot be
    /// had (an envelope forced on a mesh far too large for it).
    pub(crate) fn new(layout: EnvelopeLayout) -> Option<EnvelopeFactor> {
        let m = layout.window.len();
        Some(EnvelopeFactor {
            values: zeros(layout.offset[layout.interior])?,
            columns: zeros(layout.column_offset[layout.interior])?,
            inverse_diagonal: zeros(layout.interior)?,
            border: zeros(layout.border_offset[m])?,
            layout,
        })
    }

    /// The layout.
    pub(crate) fn layout(&self) -> &EnvelopeLayout {
        &self.layout
    }

    /// Factor `matrix` (full symmetric storage, the pattern of the layout);
    /// the dense `L22` is written to `trailing` (`m x m`, lower triangle).
    pub(crate) fn factor(
        &mut self,
        matrix: faer::sparse::SparseColMatRef<'_, usize, f64>,
        trailing: &mut faer::Mat<f64>,
    ) -> Result<(), NotPositiveDefinite> {
        let layout = &self.layout;
        let n1 = layout.interior;
        let m = layout.window.len();
        // L11, row by row: L_ij = (A_ij - L_i,: . L_j,:) / L_jj.
        for i in 0..n1 {
            let f = layout.first[i];
            let (done, rest) = self.values.split_at_mut(layout.offset[i]);
            let row = &mut rest[..i - f];
            row.iter_mut().for_each(|x| *x = 0.0);
            let column = layout.forward[i];
            let mut diagonal = 0.0;
            for (&r, &a) in matrix
                .row_idx_of_col_raw(column)
                .iter()
                .zip(matrix.val_of_col(column))
            {
                let p = layout.inverse[r];
                if p == i {
                    diagonal = a;
                } else if p < i {
                    row[p - f] = a;
                }
            }
            for j in f..i {
                let fj = layout.first[j];
                let lo = f.max(fj);
                let lj = &done[layout.offset[j]..layout.offset[j + 1]];
                let s = row[j - f] - kernels::dot(&row[lo - f..j - f], &lj[lo - fj..]);
                row[j - f] = s * self.inverse_diagonal[j];
            }
            let pivot = diagonal - kernels::dot(row, row);
            // Rejects NaN too (it is not in the range).
            if !(pivot.is_finite() && pivot > 0.0) {
                return Err(NotPositiveDefinite);
            }
            self.inverse_diagonal[i] = 1.0 / pivot.sqrt();
        }
        // The column copy.
        self.columns.iter_mut().for_each(|x| *x = 0.0);
        for i in 0..n1 {
            let f = layout.first[i];
            let row = &self.values[layout.offset[i]..layout.offset[i + 1]];
            for (j, &v) in (f..i).zip(row) {
                self.columns[layout.column_offset[j] + (i - j - 1)] = v;
            }
        }
        // L21, row by row over its window, and A22 into `trailing`.
        *trailing = faer::Mat::zeros(m, m);
        for r in 0..m {
            let (s, e) = layout.window[r];
            let row = &mut self.border[layout.border_offset[r]..layout.border_offset[r + 1]];
            row.iter_mut().for_each(|x| *x = 0.0);
            let column = layout.forward[n1 + r];
            for (&q, &a) in matrix
                .row_idx_of_col_raw(column)
                .iter()
                .zip(matrix.val_of_col(column))
            {
                let p = layout.inverse[q];
                if p < n1 {
                    row[p - s] = a;
                } else if p - n1 >= r {
                    trailing[(p - n1, r)] = a;
                }
            }
            for j in s..e {
                let fj = layout.first[j];
                let lo = s.max(fj);
                let lj = &self.values[layout.offset[j]..layout.offset[j + 1]];
                let x = row[j - s] - kernels::dot(&row[lo - s..j - s], &lj[lo - fj..]);
                row[j - s] = x * self.inverse_diagonal[j];
            }
        }
        // The Schur complement S = A22 - L21 L21^T, then L22 = chol(S).
        for r in 0..m {
            let (sr, er) = layout.window[r];
            let lr = &self.border[layout.border_offset[r]..layout.border_offset[r + 1]];
            for q in r..m {
                let (sq, eq) = layout.window[q];
                let (lo, hi) = (sr.max(sq), er.min(eq));
                if lo < hi {
                    let lq = &self.border[layout.border_offset[q]..layout.border_offset[q + 1]];
                    trailing[(q, r)] -= kernels::dot(&lr[lo - sr..hi - sr], &lq[lo - sq..hi - sq]);
                }
            }
        }
        for r in 0..m {
            for q in 0..r {
                trailing[(q, r)] = 0.0;
            }
        }
        if m > 0 {
            match faer::linalg::cholesky::llt::factor::cholesky_in_place(
                trailing.as_mut(),
                Default::default(),
                faer::Par::Seq,
                faer::dyn_stack::MemStack::new(&mut faer::dyn_stack::MemBuffer::new(
                    faer::linalg::cholesky::llt::factor::cholesky_in_place_scratch::<f64>(
                        m,
                        faer::Par::Seq,
                        Default::default(),
                    ),
                )),
                Default::default(),
            ) {
                Ok(_) => {}
                Err(_) => return Err(NotPositiveDefinite),
            }
            for r in 0..m {
                for q in 0..r {
                    trailing[(q, r)] = 0.0;
                }
            }
        }
        Ok(())
    }

    /// The forward substitution through `L11` and `L21`: on entry `y` is
    /// the permuted right-hand side, on exit `y1 = L11^-1 b1` and
    /// `y2 = b2 - L21 y1` (the caller finishes with `L22^-1`).
    pub(crate) fn forward(&self, y: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if let Some(simd) = kernels::fused() {
            return simd.vectorize(
                #[inline(always)]
                move || forward_impl(self, y, f64::mul_add),
            );
        }
        forward_impl(self, y, |a, b, c| a * b + c);
    }

    /// The backward substitution through `L21^T` and `L11^T`: on entry
    /// `y = (y1, x2)` with `x2` the solution's contact part, on exit
    /// `(x1, x2)`.
    pub(crate) fn backward(&self, y: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if let Some(simd) = kernels::fused() {
            return simd.vectorize(
                #[inline(always)]
                move || backward_impl(self, y, f64::mul_add),
            );
        }
        backward_impl(self, y, |a, b, c| a * b + c);
    }
}

#[inline(always)]
fn forward_impl(factor: &EnvelopeFactor, y: &mut [f64], fma: impl Fn(f64, f64, f64) -> f64 + Copy) {
    let layout = &factor.layout;
    let n1 = layout.interior;
    // By columns: each new y_j updates the rows below it at once, so the
    // next unknown waits on one multiply-add, not on a whole dot product
    // (measured: a few per cent faster on Example 1's rods).
    for j in 0..n1 {
        let column = &factor.columns[layout.column_offset[j]..layout.column_offset[j + 1]];
        let (done, rest) = y.split_at_mut(j + 1);
        let yj = done[j] * factor.inverse_diagonal[j];
        done[j] = yj;
        let a = -yj;
        for (yi, l) in rest[..column.len()].iter_mut().zip(column) {
            *yi = fma(a, *l, *yi);
        }
    }
    let (y1, y2) = y.split_at_mut(n1);
    for (r, &(s, e)) in layout.window.iter().enumerate() {
        let row = &factor.border[layout.border_offset[r]..layout.border_offset[r + 1]];
        y2[r] -= kernels::dot_lanes(row, &y1[s..e], fma);
    }
}

#[inline(always)]
fn backward_impl(
    factor: &EnvelopeFactor,
    y: &mut [f64],
    fma: impl Fn(f64, f64, f64) -> f64 + Copy,
) {
    let layout = &factor.layout;
    let n1 = layout.interior;
    let (y1, x2) = y.split_at_mut(n1);
    for (r, &(s, e)) in layout.window.iter().enumerate() {
        let row = &factor.border[layout.border_offset[r]..layout.border_offset[r + 1]];
        let a = -x2[r];
        for (yi, l) in y1[s..e].iter_mut().zip(row) {
            *yi = fma(a, *l, *yi);
        }
    }
    for i in (0..n1).rev() {
        let f = layout.first[i];
        let row = &factor.values[layout.offset[i]..layout.offset[i + 1]];
        let (before, rest) = y1.split_at_mut(i);
        let x = rest[0] * factor.inverse_diagonal[i];
        rest[0] = x;
        let a = -x;
        for (yi, l) in before[f..].iter_mut().zip(row) {
            *yi = fma(a, *l, *yi);
        }
    }
}
