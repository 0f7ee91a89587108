//! The rows of `Dn`, `Dt` of surface contacts, from the geometry their
//! [`SurfaceGeometry`](super::segment::SurfaceGeometry) found at the start
//! of the step.
//!
//! - **Node-to-segment**: `+n` on the slave node, `-(1 - xi) n`, `-xi n`
//!   on the master segment's nodes (see the `segment` module).
//! - **Mortar** (see the `mortar` module and `docs/theory.md`, "Mortar
//!   contact rows"): row `j` of slave node `j` is `+a_jk n_j` on the slave
//!   nodes (the dual basis makes it `+n_j` on node `j` alone) and
//!   `-b_jl n_j` on the master nodes `l` under its support, with the
//!   row's normal `n_j` (minus the averaged slave normal) and
//!   `t_j = (n_y, -n_x)`; `gap0_j` is the weighted gap. Row `j` is
//!   normalized by its weight `w_j`, so `Pn_j` is the nodal force of slave
//!   node `j` and `Pn_j / w_j` the contact pressure there.
//!
//! Either way an inactive slave node has empty rows and `gap0 = +inf`, and
//! a pair's rows are rewritten (and marked changed) only where they differ
//! from the stored ones, compared exactly.

use super::{ContactSet, RowBuffer};

impl ContactSet {
    /// The rows, gaps and activity of surface contact `k`'s pairs.
    pub(super) fn surface_rows(&mut self, k: usize, first_time: bool) {
        if self.surfaces[k].mortar.is_some() {
            self.mortar_rows(k, first_time);
        } else {
            self.segment_rows(k, first_time);
        }
    }

    /// Whether pair `j`'s stored rows are `n_row`, `t_row`.
    fn same_rows(&self, j: usize, n_row: &[(usize, f64)], t_row: &[(usize, f64)]) -> bool {
        let (start, nl, tl) = (self.row_start[j], self.normal_len[j], self.tangent_len[j]);
        self.normal_entries[start..start + nl] == *n_row
            && self.tangent_entries[start..start + tl] == *t_row
    }

    /// Node-to-segment rows from the current master points.
    fn segment_rows(&mut self, k: usize, first_time: bool) {
        for i in 0..self.surfaces[k].points.len() {
            let surface = &self.surfaces[k];
            let j = surface.first_pair + i;
            let (mut n_row, mut t_row) = (RowBuffer::default(), RowBuffer::default());
            match surface.points[i] {
                Some(p) => {
                    let (n, t) = (p.normal, [p.normal[1], -p.normal[0]]);
                    let slave = [self.local[j][0], self.local[j][1]];
                    let (a, b) = (
                        surface.master_local[p.segment],
                        surface.master_local[p.segment + 1],
                    );
                    n_row.add_node(slave, 1.0, n);
                    t_row.add_node(slave, 1.0, t);
                    n_row.add_node(a, -(1.0 - p.xi), n);
                    t_row.add_node(a, -(1.0 - p.xi), t);
                    n_row.add_node(b, -p.xi, n);
                    t_row.add_node(b, -p.xi, t);
                    self.gap0[j] = p.gap;
                    self.normals[j] = n;
                    self.active[j] = true;
                }
                None => {
                    // Not in contact: no row, never in the LCP.
                    self.gap0[j] = f64::INFINITY;
                    self.active[j] = false;
                }
            }
            if first_time || !self.same_rows(j, n_row.as_slice(), t_row.as_slice()) {
                self.changed[j] = true;
                self.store_rows(j, n_row.as_slice(), t_row.as_slice());
            }
        }
    }

    /// Mortar rows from the kernel's last computation.
    fn mortar_rows(&mut self, k: usize, first_time: bool) {
        // The scratch rows are taken out (no allocation) while the kernel
        // and the contact-DOF positions are read.
        let (mut n_row, mut t_row) = std::mem::take(&mut self.scratch);
        for i in 0..self.surfaces[k].points.len() {
            let surface = &self.surfaces[k];
            let mortar = surface.mortar.as_ref().expect("a mortar contact");
            let j = surface.first_pair + i;
            n_row.clear();
            t_row.clear();
            let mut push = |local: [Option<usize>; 2], weight: f64, n: [f64; 2]| {
                let t = [n[1], -n[0]];
                for c in 0..2 {
                    if let Some(dof) = local[c] {
                        // Zero products left out, as in `RowBuffer`.
                        if weight * n[c] != 0.0 {
                            n_row.push((dof, weight * n[c]));
                        }
                        if weight * t[c] != 0.0 {
                            t_row.push((dof, weight * t[c]));
                        }
                    }
                }
            };
            if mortar.is_active(i) {
                let n = mortar.normal(i);
                let slave_local = |s: usize| {
                    let l = self.local[surface.first_pair + s];
                    [l[0], l[1]]
                };
                for &(s, a) in mortar.slave_coefficients(i) {
                    push(slave_local(s), a, n);
                }
                for &(l, b) in mortar.master_coefficients(i) {
                    push(surface.master_local[l], -b, n);
                }
                self.gap0[j] = mortar.gap(i);
                self.normals[j] = n;
                self.active[j] = true;
            } else {
                self.gap0[j] = f64::INFINITY;
                self.active[j] = false;
            }
            if first_time || !self.same_rows(j, &n_row, &t_row) {
                self.changed[j] = true;
                self.store_rows(j, &n_row, &t_row);
            }
        }
        self.scratch = (n_row, t_row);
    }

    /// The weight `w_j` of mortar pair `pair`, a length: the integral of
    /// its slave node's shape function over the part of the slave surface
    /// that faces the master, in the configuration of the current rows
    /// (those of the last [`update`](Self::update), which the last step's
    /// forces were computed with; a static solve leaves them as its forces
    /// had them). Its row is divided by `w_j`, so `Pn_j` is the slave
    /// node's force and the contact pressure there is
    /// `Pn_j / (w_j t)` with `t` the slave body's thickness
    /// ([`contact_area`](Self::contact_area) is `w_j t`; the step report's
    /// [`contact_pressure`](crate::integrator::StepOutcome::contact_pressure)
    /// gives the pressure itself). Zero for an inactive mortar pair,
    /// `None` for every other pair.
    pub fn mortar_weight(&self, pair: usize) -> Option<f64> {
        let s = self
            .surfaces
            .iter()
            .find(|s| (s.first_pair..s.first_pair + s.points.len()).contains(&pair))?;
        Some(s.mortar.as_ref()?.weight(pair - s.first_pair))
    }
}

/// The master nodes a surface pair's row acts on, with their shares of
/// the pair's force ([`ContactSet::master_shares`]): an iterator over
/// `(master body-local node, share)`.
///
/// The row puts the force `-share (Pn n + Pt t)` on each master node
/// (`+ (Pn n + Pt t)` on the slave node), so the shares of a pair sum to 1
/// (to round-off for a mortar row) and `sum_j share_jl Pn_j` is the normal
/// force that the master surface's node `l` carries: the master part of
/// `Dn^T Pn`, node by node.
#[derive(Clone, Debug)]
pub struct MasterShares<'a> {
    body: usize,
    nodes: &'a [usize],
    kind: Shares<'a>,
}

#[derive(Clone, Debug)]
enum Shares<'a> {
    /// Node-to-segment: the segment's first chain node and `xi`; `next`
    /// counts the nodes already given (two in all).
    Segment { first: usize, xi: f64, next: u8 },
    /// Mortar: the row's `(master chain node, b_jl)`.
    Mortar(std::slice::Iter<'a, (usize, f64)>),
}

impl MasterShares<'_> {
    /// The master body (its index in the order the bodies were added).
    pub fn body(&self) -> usize {
        self.body
    }
}

impl Iterator for MasterShares<'_> {
    type Item = (usize, f64);

    fn next(&mut self) -> Option<(usize, f64)> {
        match &mut self.kind {
            Shares::Segment { first, xi, next } => {
                let item = match *next {
                    0 => (self.nodes[*first], 1.0 - *xi),
                    1 => (self.nodes[*first + 1], *xi),
                    _ => return None,
                };
                *next += 1;
                Some(item)
            }
            Shares::Mortar(entries) => entries.next().map(|&(l, b)| (self.nodes[l], b)),
        }
    }
}

impl ContactSet {
    /// The master nodes the row of surface pair `pair` acts on, and their
    /// shares of its force (see [`MasterShares`]), on the current rows
    /// (those of the last [`update`](Self::update): the rows the last
    /// step used; after a static solve, those of the solved state):
    ///
    /// - node-to-segment: the master segment's two nodes, `1 - xi` and
    ///   `xi` (a share may be zero);
    /// - mortar: every master node under the slave node's support, with
    ///   the row's coefficients `b_jl` (which may be negative where the
    ///   dual basis is; they sum to 1).
    ///
    /// `None` for a pair that is not a surface pair or not in contact
    /// ([`is_active`](Self::is_active)).
    pub fn master_shares(&self, pair: usize) -> Option<MasterShares<'_>> {
        if !matches!(
            self.pairs.get(pair)?.counterpart,
            super::super::Counterpart::Surface { .. }
        ) {
            return None;
        }
        let s = self
            .surfaces
            .iter()
            .find(|s| (s.first_pair..s.first_pair + s.points.len()).contains(&pair))?;
        let i = pair - s.first_pair;
        let kind = match &s.mortar {
            Some(mortar) => {
                if !mortar.is_active(i) {
                    return None;
                }
                Shares::Mortar(mortar.master_coefficients(i).iter())
            }
            None => {
                let point = s.points[i]?;
                Shares::Segment {
                    first: point.segment,
                    xi: point.xi,
                    next: 0,
                }
            }
        };
        Some(MasterShares {
            body: s.pairing.master_body,
            nodes: &s.pairing.master,
            kind,
        })
    }
}
