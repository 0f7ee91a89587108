//! [`ContactSet`]: all contact pairs of a problem with their current
//! geometry, updated at the start of every step: normals, the rows of
//! `Dn` and `Dt` in one store (six entries reserved per pair, a mortar
//! pair's as many as its support can reach), `gap0`, which pairs are
//! active, and the versions that tell the integrator when its operators
//! must be rebuilt. The rows of surface contacts are formed in
//! `surface_rows.rs`, from the geometry the `segment` and `mortar` modules
//! found.

mod areas;
mod surface_rows;

pub use surface_rows::MasterShares;

use super::segment::{MasterPoint, SurfaceGeometry, SurfacePairing};
use super::vector::{dot, sub, unit};
use super::{BodyNode, ContactError, ContactPair, ContactRow, Counterpart, NodeDofs, Obstacle};

/// One entry of a row: (index into the contact DOFs, coefficient).
type Entry = (usize, f64);

/// Entries reserved per pair in the row storage: two nodes (or a slave
/// node and a master segment's two nodes), two directions each.
const ROW_CAPACITY: usize = 6;

/// A row being formed, on the stack.
#[derive(Clone, Copy, Default)]
struct RowBuffer {
    entries: [(usize, f64); ROW_CAPACITY],
    len: usize,
}

impl RowBuffer {
    fn push(&mut self, local: usize, coefficient: f64) {
        self.entries[self.len] = (local, coefficient);
        self.len += 1;
    }

    /// `sign * weight * direction` on a node's contact DOFs (zero products
    /// left out).
    fn add_node(&mut self, local: [Option<usize>; 2], weight: f64, direction: [f64; 2]) {
        for c in 0..2 {
            if let Some(k) = local[c] {
                let value = weight * direction[c];
                if value != 0.0 {
                    self.push(k, value);
                }
            }
        }
    }

    fn as_slice(&self) -> &[(usize, f64)] {
        &self.entries[..self.len]
    }
}

/// All contact pairs of a problem with their current geometry.
#[derive(Clone, Debug)]
pub struct ContactSet {
    pairs: Vec<ContactPair>,
    obstacles: Vec<Obstacle>,
    first: Vec<NodeDofs>,
    second: Vec<Option<NodeDofs>>,
    friction: Vec<f64>,
    contact_dofs: Vec<usize>,
    /// For each pair, the contact-DOF positions of (a1 x, a1 y, a2 x, a2 y).
    local: Vec<[Option<usize>; 4]>,
    normals: Vec<[f64; 2]>,
    gap0: Vec<f64>,
    /// The rows of `Dn` and `Dt`: pair `j`'s entries are
    /// `normal_entries[row_start[j]..][..normal_len[j]]` (likewise the
    /// tangent), storage reserved at build (`row_start[j + 1] -
    /// row_start[j]` entries per pair) and rewritten in place.
    row_start: Vec<usize>,
    normal_entries: Vec<(usize, f64)>,
    tangent_entries: Vec<(usize, f64)>,
    normal_len: Vec<usize>,
    tangent_len: Vec<usize>,
    /// Whether the pair can touch its counterpart now (a slave node with
    /// no master point within the search radius cannot).
    active: Vec<bool>,
    /// The pairs whose rows the last `update` changed.
    changed: Vec<bool>,
    /// The surface contacts.
    surfaces: Vec<SurfaceGeometry>,
    /// Per pair, the thickness of its slave (first) body and, for the
    /// pairs that are not surface pairs, the tributary length of its node
    /// (see `areas.rs`).
    thickness: Vec<f64>,
    tributary: Vec<f64>,
    /// A normal and a tangent row being formed (mortar rows are longer
    /// than a [`RowBuffer`]), with room for the widest reserved row.
    scratch: (Vec<Entry>, Vec<Entry>),
    previous_rows_version: u64,
    updated_once: bool,
    /// Identifies the rows of `Dn`, `Dt`: a fresh value whenever `update`
    /// changes them (a clone shares it, having the same rows), so that the
    /// operators derived from the rows know when to be rebuilt.
    rows_version: u64,
    /// See [`ContactSet::identity`].
    identity: u64,
}

/// A value never handed out before, for [`ContactSet::rows_version`] and
/// [`ContactSet::identity`].
fn next_rows_version() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl ContactSet {
    /// Check the pairs and prepare their geometry. `node_count` gives the
    /// number of nodes of a body (`None` if no such body); `node_dofs`
    /// describes a body node, and is called only for nodes that
    /// `node_count` says exist.
    pub fn new(
        pairs: Vec<ContactPair>,
        obstacles: Vec<Obstacle>,
        node_count: impl Fn(usize) -> Option<usize>,
        node_dofs: impl Fn(BodyNode) -> NodeDofs,
    ) -> Result<ContactSet, ContactError> {
        Self::with_surfaces(pairs, Vec::new(), obstacles, node_count, node_dofs)
    }

    /// [`new`](Self::new) with surface contacts too: their pairs (one per
    /// slave node, in chain order) follow `pairs`.
    pub(crate) fn with_surfaces(
        pairs: Vec<ContactPair>,
        surfaces: Vec<SurfacePairing>,
        obstacles: Vec<Obstacle>,
        node_count: impl Fn(usize) -> Option<usize>,
        node_dofs: impl Fn(BodyNode) -> NodeDofs,
    ) -> Result<ContactSet, ContactError> {
        let mut first = Vec::with_capacity(pairs.len());
        let mut second = Vec::with_capacity(pairs.len());
        let check = |pair: usize, n: BodyNode| -> Result<NodeDofs, ContactError> {
            let Some(nodes) = node_count(n.body) else {
                return Err(ContactError::UnknownBody {
                    pair,
                    body: n.body,
                    bodies: (0..).find(|&b| node_count(b).is_none()).unwrap_or(0),
                });
            };
            if n.node >= nodes {
                return Err(ContactError::UnknownNode {
                    pair,
                    body: n.body,
                    node: n.node,
                    nodes,
                });
            }
            Ok(node_dofs(n))
        };
        for (k, obstacle) in obstacles.iter().enumerate() {
            obstacle
                .validate()
                .map_err(|error| ContactError::InvalidObstacle {
                    obstacle: k,
                    error: Box::new(error),
                })?;
        }
        // Two equal obstacles are one counterpart: a node paired with both
        // would give two identical rows.
        let canonical: Vec<usize> = (0..obstacles.len())
            .map(|k| (0..k).find(|&i| obstacles[i] == obstacles[k]).unwrap_or(k))
            .collect();
        let mut seen = std::collections::HashMap::with_capacity(pairs.len());
        let mut validated = Vec::with_capacity(pairs.len());
        for (j, pair) in pairs.into_iter().enumerate() {
            let a1 = check(j, pair.node)?;
            let mut pair = pair;
            let a2 = match pair.counterpart {
                Counterpart::Obstacle(k) => {
                    if k >= obstacles.len() {
                        return Err(ContactError::UnknownObstacle {
                            pair: j,
                            obstacle: k,
                        });
                    }
                    None
                }
                Counterpart::Surface { surface } => {
                    return Err(ContactError::SurfacePairGiven { pair: j, surface });
                }
                Counterpart::Node { node, normal } => {
                    if node.body == pair.node.body {
                        return Err(ContactError::SameBody {
                            pair: j,
                            body: node.body,
                        });
                    }
                    let normal = unit(normal, "contact normal")?;
                    pair.counterpart = Counterpart::Node { node, normal };
                    Some(check(j, node)?)
                }
            };
            // A pair's key: its node and the obstacle, or its two nodes in
            // either order (a pair and its reverse constrain the same gap).
            let a = (pair.node.body, pair.node.node);
            let key = match pair.counterpart {
                Counterpart::Obstacle(k) => (a, (usize::MAX, canonical[k])),
                Counterpart::Node { node, .. } => {
                    let b = (node.body, node.node);
                    (a.min(b), a.max(b))
                }
                Counterpart::Surface { .. } => unreachable!("refused above"),
            };
            if let Some(&earlier) = seen.get(&key) {
                return Err(ContactError::DuplicatePair {
                    pair: j,
                    earlier,
                    node: pair.node,
                });
            }
            seen.insert(key, j);
            let movable = a1.free.iter().chain(a2.iter().flat_map(|d| d.free.iter()));
            if movable.clone().all(|d| d.is_none()) {
                return Err(ContactError::Immovable { pair: j });
            }
            first.push(a1);
            second.push(a2);
            validated.push(pair);
        }
        let mut pairs = validated;

        // Surface contacts: every node of both chains, checked.
        let mut chains = Vec::with_capacity(surfaces.len());
        for (k, surface) in surfaces.iter().enumerate() {
            if surface.slave_body == surface.master_body {
                return Err(ContactError::SelfContact {
                    body: surface.slave_body,
                });
            }
            let pair = pairs.len();
            let resolve = |body: usize, nodes: &[usize]| -> Result<Vec<NodeDofs>, ContactError> {
                nodes
                    .iter()
                    .map(|&node| check(pair, BodyNode { body, node }))
                    .collect()
            };
            let slave = resolve(surface.slave_body, &surface.slave)?;
            let master = resolve(surface.master_body, &surface.master)?;
            for (&node, dofs) in surface.slave.iter().zip(&slave) {
                pairs.push(ContactPair {
                    node: BodyNode {
                        body: surface.slave_body,
                        node,
                    },
                    counterpart: Counterpart::Surface { surface: k },
                    friction: surface.friction,
                });
                first.push(*dofs);
                second.push(None);
            }
            chains.push((pair, slave, master));
        }

        // The free DOFs any pair touches, sorted, and each pair's positions
        // in that list.
        let mut contact_dofs: Vec<usize> = first
            .iter()
            .chain(second.iter().flatten())
            .chain(chains.iter().flat_map(|(_, _, master)| master.iter()))
            .flat_map(|d| d.free.iter().flatten().copied())
            .collect();
        contact_dofs.sort_unstable();
        contact_dofs.dedup();
        let position = |dof: Option<usize>| dof.map(|d| contact_dofs.binary_search(&d).unwrap());
        let local = first
            .iter()
            .zip(&second)
            .map(|(a1, a2)| {
                let [x2, y2] = a2.map_or([None, None], |d| d.free);
                [
                    position(a1.free[0]),
                    position(a1.free[1]),
                    position(x2),
                    position(y2),
                ]
            })
            .collect();
        let surfaces: Vec<SurfaceGeometry> = surfaces
            .into_iter()
            .zip(chains)
            .map(|(pairing, (first_pair, slave, master))| {
                let master_local = master
                    .iter()
                    .map(|d| [position(d.free[0]), position(d.free[1])])
                    .collect();
                SurfaceGeometry::new(pairing, slave, master, master_local, first_pair)
            })
            .collect();
        let n = pairs.len();
        // Every row has room for three nodes (six entries); a mortar row
        // reaches its slave node and the master nodes under its support,
        // and its surface reserves that room
        // ([`SurfaceGeometry::row_capacity`]), so that updates write in
        // place.
        let mut capacity = vec![ROW_CAPACITY; n];
        for s in &surfaces {
            let room = s.row_capacity();
            capacity[s.first_pair..s.first_pair + s.points.len()].fill(room);
        }
        let mut row_start = Vec::with_capacity(n + 1);
        row_start.push(0);
        for room in &capacity {
            row_start.push(row_start[row_start.len() - 1] + room);
        }
        let widest = capacity.iter().copied().max().unwrap_or(0);
        let version = next_rows_version();
        Ok(ContactSet {
            friction: pairs.iter().map(|p| p.friction.coefficient()).collect(),
            pairs,
            obstacles,
            first,
            second,
            contact_dofs,
            local,
            normals: vec![[0.0, 0.0]; n],
            gap0: vec![0.0; n],
            normal_entries: vec![(0, 0.0); row_start[n]],
            tangent_entries: vec![(0, 0.0); row_start[n]],
            row_start,
            normal_len: vec![0; n],
            tangent_len: vec![0; n],
            active: vec![true; n],
            changed: vec![true; n],
            thickness: vec![1.0; n],
            tributary: vec![0.0; n],
            scratch: (Vec::with_capacity(widest), Vec::with_capacity(widest)),
            surfaces,
            previous_rows_version: version,
            updated_once: false,
            rows_version: version,
            identity: next_rows_version(),
        })
    }

    /// Evaluate normals, tangents, `gap0` and the rows of `Dn`, `Dt` on the
    /// configuration `X + u`, `u` being the displacement of all degrees of
    /// freedom (global numbering, prescribed ones included). Returns `true`
    /// if any row differs from the previous call (always on the first); then
    /// [`rows_version`](Self::rows_version) changes too.
    ///
    /// # Panics
    /// If `displacement` is shorter than the global numbering of the pairs'
    /// nodes.
    pub fn update(&mut self, displacement: &[f64]) -> bool {
        let position = |d: &NodeDofs| {
            [
                d.reference[0] + displacement[d.global[0]],
                d.reference[1] + displacement[d.global[1]],
            ]
        };
        let first_time = !self.updated_once;
        self.changed.iter_mut().for_each(|c| *c = first_time);
        for j in 0..self.pairs.len() {
            let x1 = position(&self.first[j]);
            let (normal, gap0) = match (&self.pairs[j].counterpart, &self.second[j]) {
                (Counterpart::Obstacle(k), _) => {
                    let p = self.obstacles[*k].project(x1);
                    (p.normal, p.gap)
                }
                (Counterpart::Node { normal, .. }, Some(a2)) => {
                    (*normal, dot(*normal, sub(x1, position(a2))))
                }
                // Updated with their surface below.
                (Counterpart::Surface { .. }, _) => continue,
                (Counterpart::Node { .. }, None) => unreachable!("validated in ContactSet::new"),
            };
            self.gap0[j] = gap0;
            if normal != self.normals[j] || first_time {
                self.changed[j] = true;
                self.normals[j] = normal;
                let tangent = [normal[1], -normal[0]];
                let (mut n_row, mut t_row) = (RowBuffer::default(), RowBuffer::default());
                let [x1l, y1l, x2l, y2l] = self.local[j];
                n_row.add_node([x1l, y1l], 1.0, normal);
                t_row.add_node([x1l, y1l], 1.0, tangent);
                n_row.add_node([x2l, y2l], -1.0, normal);
                t_row.add_node([x2l, y2l], -1.0, tangent);
                self.store_rows(j, n_row.as_slice(), t_row.as_slice());
            }
        }
        for k in 0..self.surfaces.len() {
            self.surfaces[k].update(displacement);
            self.surface_rows(k, first_time);
        }
        self.updated_once = true;
        let changed = self.changed.iter().any(|&c| c);
        self.previous_rows_version = self.rows_version;
        if changed {
            self.rows_version = next_rows_version();
        }
        changed
    }

    /// Write pair `j`'s rows into its reserved room. A row longer than
    /// the room (a mortar row under a far more stretched master than the
    /// reserve allows for) widens the room first, which allocates.
    fn store_rows(&mut self, j: usize, n_row: &[(usize, f64)], t_row: &[(usize, f64)]) {
        let needed = n_row.len().max(t_row.len());
        let room = self.row_start[j + 1] - self.row_start[j];
        if needed > room {
            let extra = needed - room;
            let at = self.row_start[j + 1];
            for entries in [&mut self.normal_entries, &mut self.tangent_entries] {
                entries.splice(at..at, std::iter::repeat_n((0, 0.0), extra));
            }
            self.row_start[j + 1..].iter_mut().for_each(|s| *s += extra);
        }
        let start = self.row_start[j];
        self.normal_entries[start..start + n_row.len()].copy_from_slice(n_row);
        self.tangent_entries[start..start + t_row.len()].copy_from_slice(t_row);
        self.normal_len[j] = n_row.len();
        self.tangent_len[j] = t_row.len();
    }

    /// Whether pair `j` can touch its counterpart in the current
    /// configuration. Node-to-node and obstacle pairs always can; a slave
    /// node of a surface contact cannot when no point of the master chain
    /// is within the search radius or it lies beyond the master chain's
    /// ends. An inactive pair has empty rows and a gap of `+inf` and never
    /// enters the LCP.
    pub fn is_active(&self, pair: usize) -> bool {
        self.active[pair]
    }

    /// Whether the last [`update`](Self::update) changed pair `j`'s rows.
    pub fn row_changed(&self, pair: usize) -> bool {
        self.changed[pair]
    }

    /// The [`rows_version`](Self::rows_version) before the last
    /// [`update`](Self::update): whatever was built for it is brought up to
    /// date by rebuilding the pairs whose [`row_changed`](Self::row_changed)
    /// (anything older must be rebuilt whole).
    pub fn previous_rows_version(&self) -> u64 {
        self.previous_rows_version
    }

    /// Number of surface contacts.
    pub fn surface_count(&self) -> usize {
        self.surfaces.len()
    }

    /// Where a surface pair's slave node touches the master chain (`None`
    /// for other pairs and for inactive ones), and the master chain's
    /// nodes `(body, nodes)`, so that `point.segment` names the master
    /// nodes `nodes[segment]` and `nodes[segment + 1]`. For a mortar pair,
    /// whose row reaches several master nodes, the point is the master
    /// node of largest coefficient (`xi` 0 or 1) with the row's normal and
    /// weighted gap.
    pub fn master_point(&self, pair: usize) -> Option<(MasterPoint, usize, &[usize])> {
        let Counterpart::Surface { surface } = self.pairs[pair].counterpart else {
            return None;
        };
        let s = &self.surfaces[surface];
        let point = s.points[pair - s.first_pair]?;
        Some((point, s.pairing.master_body, &s.pairing.master))
    }

    /// The geometric gap of surface pair `pair` on the displacement
    /// `displacement` (over all DOFs, as [`update`](Self::update) takes
    /// it): the signed distance of its slave node from the master surface,
    /// along the master normal at the closest point (negative inside),
    /// whatever the search radius. `None` for other pairs and beyond the
    /// master surface's ends.
    ///
    /// This is the penetration a user can see, unlike the pairs'
    /// [`gap0`](Self::gap0) and the reported end-of-step gap, which are
    /// the linearised gaps of the contact rows: zero by construction for a
    /// loaded pair, and for a mortar pair weighted over the slave node's
    /// support. Mortar's nodal penetrations are larger than
    /// node-to-segment's by design (the mortar condition holds on average
    /// over each slave node's support, not at the node; see
    /// `docs/theory.md`, section 8).
    ///
    /// # Panics
    /// If `displacement` is shorter than the global DOFs of the surface's
    /// nodes, as [`update`](Self::update) does.
    pub fn geometric_gap(&self, pair: usize, displacement: &[f64]) -> Option<f64> {
        let Counterpart::Surface { surface } = self.pairs.get(pair)?.counterpart else {
            return None;
        };
        let s = &self.surfaces[surface];
        s.geometric_gap(pair - s.first_pair, displacement)
    }

    /// Surface contact `surface`'s bodies and chains, and the number of its
    /// first pair (its pairs are numbered on from it, slave node after
    /// slave node in chain order).
    pub(crate) fn surface_pairing(&self, surface: usize) -> (&SurfacePairing, usize) {
        let s = &self.surfaces[surface];
        (&s.pairing, s.first_pair)
    }

    /// The search radius of surface contact `surface`: the longest segment
    /// of its two chains (reference configuration).
    pub fn search_radius(&self, surface: usize) -> f64 {
        self.surfaces[surface].radius()
    }

    /// Current positions of surface contact `surface`'s slave and master
    /// chain nodes (at the last update), in chain order.
    pub fn surface_positions(&self, surface: usize) -> (&[[f64; 2]], &[[f64; 2]]) {
        self.surfaces[surface].positions()
    }

    /// Identifies the current rows of `Dn` and `Dt`: it changes whenever
    /// [`update`](Self::update) changes a row, and only then, so whatever
    /// was derived from the rows (the integrator's `Q`, `W`, `H`) is
    /// current while the version it was built for is.
    pub fn rows_version(&self) -> u64 {
        self.rows_version
    }

    /// Identifies this set among all built (a clone shares it: the same
    /// pairs on the same degrees of freedom), so that an
    /// [`Integrator`](crate::integrator::Integrator) refuses a set other
    /// than the one whose pairs it prepared its operators for.
    pub fn identity(&self) -> u64 {
        self.identity
    }

    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Whether there are no pairs.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// The pairs, in the order they were given.
    pub fn pairs(&self) -> &[ContactPair] {
        &self.pairs
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Friction coefficient of every pair.
    pub fn friction(&self) -> &[f64] {
        &self.friction
    }

    /// Sorted free degrees of freedom touched by any pair; rows index into
    /// this list.
    pub fn contact_dofs(&self) -> &[usize] {
        &self.contact_dofs
    }

    /// Current normal of every pair.
    pub fn normals(&self) -> &[[f64; 2]] {
        &self.normals
    }

    /// Current tangent of a pair, `t = (n_y, -n_x)`.
    pub fn tangent(&self, pair: usize) -> [f64; 2] {
        let n = self.normals[pair];
        [n[1], -n[0]]
    }

    /// Current gaps `gap0` (start of the step).
    pub fn gap0(&self) -> &[f64] {
        &self.gap0
    }

    /// Row `j` of `Dn`.
    pub fn normal_row(&self, pair: usize) -> ContactRow<'_> {
        let start = self.row_start[pair];
        ContactRow {
            entries: &self.normal_entries[start..start + self.normal_len[pair]],
        }
    }

    /// Row `j` of `Dt`.
    pub fn tangent_row(&self, pair: usize) -> ContactRow<'_> {
        let start = self.row_start[pair];
        ContactRow {
            entries: &self.tangent_entries[start..start + self.tangent_len[pair]],
        }
    }

    /// Row `a` of the stacked `(Dn; Dt)`: the normal row of pair `a` for
    /// `a < len()`, else the tangent row of pair `a - len()` (the order of
    /// the `2 nc x 2 nc` operators `Q`, `W`, `H`).
    pub(crate) fn stacked_row(&self, a: usize) -> ContactRow<'_> {
        let nc = self.len();
        if a < nc {
            self.normal_row(a)
        } else {
            self.tangent_row(a - nc)
        }
    }

    /// Global DOFs of the pair's first node.
    pub fn first_node_dofs(&self, pair: usize) -> &NodeDofs {
        &self.first[pair]
    }

    /// Global DOFs of the pair's second node (`None` for an obstacle).
    pub fn second_node_dofs(&self, pair: usize) -> Option<&NodeDofs> {
        self.second[pair].as_ref()
    }
}
