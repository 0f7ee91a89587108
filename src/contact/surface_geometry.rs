//! A surface contact's state inside the contact set: its two chains, their
//! degrees of freedom and current positions, the contact search's grid, and
//! each slave node's master point (node-to-segment, by the `segment`
//! module's rules) or mortar row (the `mortar` module), recomputed at every
//! update without allocating.

use super::mortar::MortarRows;
use super::search::SegmentGrid;
use super::segment::{closest_point, MasterPoint, Segment, SegmentKind};
use super::{Friction, NodeDofs, SurfaceMethod};

/// A surface contact as the contact set receives it: two resolved chains
/// (ordered counterclockwise; on a quadratic mesh with each edge's middle
/// node between its corners) of two bodies.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SurfacePairing {
    pub(crate) slave_body: usize,
    pub(crate) slave: Vec<usize>,
    /// The slave chain's segments.
    pub(crate) slave_kind: SegmentKind,
    pub(crate) master_body: usize,
    pub(crate) master: Vec<usize>,
    /// The master chain's segments.
    pub(crate) master_kind: SegmentKind,
    pub(crate) friction: Friction,
    pub(crate) method: SurfaceMethod,
}

/// A surface contact's data inside the contact set.
#[derive(Clone, Debug)]
pub(crate) struct SurfaceGeometry {
    pub(crate) pairing: SurfacePairing,
    pub(crate) slave_dofs: Vec<NodeDofs>,
    pub(crate) master_dofs: Vec<NodeDofs>,
    /// Contact-DOF positions (x, y) of each master chain node.
    pub(crate) master_local: Vec<[Option<usize>; 2]>,
    /// The first pair (slave node 0); the slave nodes are consecutive pairs.
    pub(crate) first_pair: usize,
    slave_x: Vec<[f64; 2]>,
    /// The slave chain's reference positions.
    slave_reference: Vec<[f64; 2]>,
    master_x: Vec<[f64; 2]>,
    grid: SegmentGrid,
    candidates: Vec<usize>,
    /// Candidate (slave segment, master segment) pairs of the last update
    /// (for the mortar kernel; computed for `Mortar` only).
    pub(crate) segment_pairs: Vec<(usize, usize)>,
    /// Per slave node: where it touches the master, if it does. For a
    /// mortar contact: the master node of largest coefficient of the row
    /// (`xi` 0, 1/2 or 1), the row's normal and weighted gap.
    pub(crate) points: Vec<Option<MasterPoint>>,
    /// The mortar rows (`Mortar` only), recomputed at every update.
    pub(crate) mortar: Option<MortarRows>,
}

/// The reference lengths of a chain's segments (between their end nodes).
fn segment_lengths(chain: &[NodeDofs], kind: SegmentKind) -> impl Iterator<Item = f64> + '_ {
    let stride = kind.stride();
    (0..kind.segment_count(chain.len())).map(move |k| {
        let (a, b) = (
            chain[k * stride].reference,
            chain[(k + 1) * stride].reference,
        );
        (b[0] - a[0]).hypot(b[1] - a[1])
    })
}

impl SurfaceGeometry {
    pub(crate) fn new(
        pairing: SurfacePairing,
        slave_dofs: Vec<NodeDofs>,
        master_dofs: Vec<NodeDofs>,
        master_local: Vec<[Option<usize>; 2]>,
        first_pair: usize,
    ) -> SurfaceGeometry {
        let longest =
            |chain: &[NodeDofs], kind| segment_lengths(chain, kind).fold(0.0_f64, f64::max);
        let radius = longest(&slave_dofs, pairing.slave_kind)
            .max(longest(&master_dofs, pairing.master_kind));
        let (ns, nm) = (slave_dofs.len(), master_dofs.len());
        let segment_pairs = if pairing.method == SurfaceMethod::Mortar {
            Vec::with_capacity(8 * (ns + nm))
        } else {
            Vec::new()
        };
        let mortar = (pairing.method == SurfaceMethod::Mortar)
            .then(|| MortarRows::new(ns, nm, pairing.slave_kind, pairing.master_kind));
        SurfaceGeometry {
            mortar,
            slave_x: vec![[0.0; 2]; ns],
            slave_reference: slave_dofs.iter().map(|d| d.reference).collect(),
            master_x: vec![[0.0; 2]; nm],
            grid: SegmentGrid::new(pairing.master_kind.segment_count(nm), radius),
            candidates: Vec::with_capacity(nm),
            pairing,
            segment_pairs,
            points: vec![None; ns],
            slave_dofs,
            master_dofs,
            master_local,
            first_pair,
        }
    }

    /// The search radius.
    pub(crate) fn radius(&self) -> f64 {
        self.grid.radius()
    }

    /// The current positions of the slave and master chains' nodes (after
    /// [`update`](Self::update)).
    pub(crate) fn positions(&self) -> (&[[f64; 2]], &[[f64; 2]]) {
        (&self.slave_x, &self.master_x)
    }

    /// The slave chain's nodes in the reference configuration.
    pub(crate) fn slave_reference(&self) -> &[[f64; 2]] {
        &self.slave_reference
    }

    /// The geometric gap of slave node `i` against the master chain on
    /// `X + displacement` (over all DOFs): the signed distance along the
    /// master normal at its closest point, whatever the search radius and
    /// the pair method (`None` beyond the ends of the master chain).
    /// Allocates the master chain's positions: a query, not for the step.
    pub(crate) fn geometric_gap(&self, i: usize, displacement: &[f64]) -> Option<f64> {
        let position = |d: &NodeDofs| {
            [
                d.reference[0] + displacement[d.global[0]],
                d.reference[1] + displacement[d.global[1]],
            ]
        };
        let master: Vec<[f64; 2]> = self.master_dofs.iter().map(position).collect();
        let kind = self.pairing.master_kind;
        let segments: Vec<usize> = (0..kind.segment_count(master.len())).collect();
        closest_point(
            position(&self.slave_dofs[i]),
            &master,
            kind,
            &segments,
            f64::INFINITY,
        )
        .map(|p| p.gap)
    }

    /// Positions on `X + u`, the grid, and every slave node's closest
    /// master point (no allocation).
    pub(crate) fn update(&mut self, displacement: &[f64]) {
        let position = |d: &NodeDofs| {
            [
                d.reference[0] + displacement[d.global[0]],
                d.reference[1] + displacement[d.global[1]],
            ]
        };
        for (x, d) in self.slave_x.iter_mut().zip(&self.slave_dofs) {
            *x = position(d);
        }
        for (x, d) in self.master_x.iter_mut().zip(&self.master_dofs) {
            *x = position(d);
        }
        let (slave_kind, master_kind) = (self.pairing.slave_kind, self.pairing.master_kind);
        self.grid.rebuild(&self.master_x, master_kind);
        let radius = self.grid.radius();
        // Mortar pairs take their points from the mortar rows below: the
        // closest points would be overwritten (they were a third of a
        // mortar contact's update at 1e4 DOFs).
        if self.mortar.is_none() {
            for j in 0..self.slave_x.len() {
                let p = self.slave_x[j];
                self.grid
                    .candidates([p[0], p[1], p[0], p[1]], &mut self.candidates);
                self.points[j] =
                    closest_point(p, &self.master_x, master_kind, &self.candidates, radius);
            }
        }
        if self.pairing.method == SurfaceMethod::Mortar {
            self.segment_pairs.clear();
            for s in 0..slave_kind.segment_count(self.slave_x.len()) {
                let bbox = Segment::of_chain(&self.slave_x, slave_kind, s).bounding_box();
                self.grid.candidates(bbox, &mut self.candidates);
                self.segment_pairs
                    .extend(self.candidates.iter().map(|&m| (s, m)));
            }
            if let Some(mortar) = &mut self.mortar {
                mortar.compute(&self.slave_x, &self.master_x, &self.segment_pairs);
                let stride = master_kind.stride();
                let last_segment = master_kind.segment_count(self.master_x.len()) - 1;
                for (j, point) in self.points.iter_mut().enumerate() {
                    *point = mortar.is_active(j).then(|| {
                        // The master node that carries most of the row
                        // (what pairs.csv and the VTK files name).
                        let (node, _) = mortar.master_coefficients(j).iter().copied().fold(
                            (0, f64::NEG_INFINITY),
                            |best, (l, b)| {
                                if b > best.1 {
                                    (l, b)
                                } else {
                                    best
                                }
                            },
                        );
                        let segment = (node / stride).min(last_segment) * stride;
                        MasterPoint {
                            segment,
                            xi: (node - segment) as f64 / stride as f64,
                            normal: mortar.normal(j),
                            gap: mortar.gap(j),
                            segment_nodes: master_kind.node_count(),
                        }
                    });
                }
            }
        }
    }

    /// The reserve of row entries of one pair of this surface contact: the
    /// node-to-segment rows hold three nodes (six entries; four nodes on a
    /// curved master segment); a mortar row holds its slave node and the
    /// master nodes under its support, at most `ceil(2 Ls / hm) + 3` of
    /// them for the longest slave segment `Ls` and the shortest spacing
    /// `hm` of master chain nodes (reference configuration), of which
    /// twice are reserved (strains, concave corners covering a slave
    /// segment twice), never more than the master chain. A row that
    /// outgrows it is stored all the same, after one allocation.
    pub(crate) fn row_capacity(&self) -> usize {
        let (slave_kind, master_kind) = (self.pairing.slave_kind, self.pairing.master_kind);
        if self.mortar.is_none() {
            return 2 * (1 + master_kind.node_count());
        }
        let longest_slave = segment_lengths(&self.slave_dofs, slave_kind).fold(0.0_f64, f64::max);
        let nm = self.master_dofs.len();
        let (reach, extra) = if master_kind == SegmentKind::Straight {
            let shortest =
                segment_lengths(&self.master_dofs, master_kind).fold(f64::INFINITY, f64::min);
            ((2.0 * longest_slave / shortest).ceil(), 2)
        } else {
            // The spacing of the master chain's nodes (middles included).
            let shortest = segment_lengths(&self.master_dofs, SegmentKind::Straight)
                .fold(f64::INFINITY, f64::min);
            ((2.0 * longest_slave / shortest).ceil(), 3)
        };
        let nodes = if reach.is_finite() && reach < nm as f64 {
            (2 * (reach as usize + extra)).min(nm)
        } else {
            nm
        };
        2 * (1 + nodes)
    }
}
