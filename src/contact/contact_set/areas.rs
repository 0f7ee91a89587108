//! The area each pair's force acts on, so that a nodal force becomes a
//! pressure: the pair's length of contact surface in the reference
//! configuration (its slave node's tributary length, or a mortar pair's
//! weight brought back to it) times the thickness of its slave (first)
//! body. See `docs/theory.md`, "Contact pressure and
//! shear".

use super::super::segment::{Segment, SegmentKind};
use super::super::Counterpart;
use super::ContactSet;

impl ContactSet {
    /// Give every pair its slave body's thickness (`thickness(body)`) and
    /// the non-surface pairs their tributary lengths (`tributary[j]` for
    /// pair `j`; surface pairs' entries are not read: their lengths follow
    /// the chains at every update). Called once when the problem is built.
    ///
    /// # Panics
    /// If `tributary` is shorter than the number of pairs.
    pub(crate) fn set_contact_lengths(
        &mut self,
        thickness: impl Fn(usize) -> f64,
        tributary: &[f64],
    ) {
        for (j, pair) in self.pairs.iter().enumerate() {
            self.thickness[j] = thickness(pair.node.body);
            self.tributary[j] = tributary[j];
        }
    }

    /// The length of contact surface that pair `pair`'s force stands for,
    /// measured in the reference configuration, so that the force over it
    /// is a pressure per unit reference area: the measure of the linear
    /// (small-strain) theory's stresses, in which a uniform pressure reads
    /// exactly whatever the interface's stretch (the contact patch test):
    ///
    /// - node-to-segment: the slave node's tributary length along its
    ///   chain in the reference configuration, half the length of each
    ///   chain segment it ends (a chain's end node has one); on a curved
    ///   (quadratic) chain the integral of the node's shape function over
    ///   its segments (`L / 6` per end of a straight-sided edge, `2 L / 3`
    ///   for its middle node);
    /// - mortar: the pair's weight ([`mortar_weight`](Self::mortar_weight):
    ///   the part of that length, in the configuration of the current rows,
    ///   that faces the master) times the ratio of the node's reference
    ///   tributary length to its current one, the stretch of the slave
    ///   chain there; zero for an inactive pair;
    /// - rigid obstacle, node-to-node and coincident-node pairs: the
    ///   tributary length of the (first) node along the boundary edges of
    ///   its body whose nodes all belong to the same contact request
    ///   (reference configuration: `L / 2` per end of a straight edge,
    ///   `L / 6` per end and `2 L / 3` for the middle node of a quadratic
    ///   one, the integrals of the edge's shape functions); zero for a node
    ///   on no such edge (a lone node), whose pressure then reads zero.
    pub fn contact_length(&self, pair: usize) -> f64 {
        let Counterpart::Surface { surface } = self.pairs[pair].counterpart else {
            return self.tributary[pair];
        };
        let s = &self.surfaces[surface];
        let i = pair - s.first_pair;
        let kind = s.pairing.slave_kind;
        let reference = tributary_length(s.slave_reference(), kind, i);
        match &s.mortar {
            Some(mortar) => {
                let current = tributary_length(s.positions().0, kind, i);
                if current > 0.0 {
                    mortar.weight(i) * (reference / current)
                } else {
                    0.0
                }
            }
            None => reference,
        }
    }

    /// The thickness of pair `pair`'s slave (first) body (1 until the
    /// problem is built: a bare set knows no material).
    pub fn thickness(&self, pair: usize) -> f64 {
        self.thickness[pair]
    }

    /// The area pair `pair`'s force acts on:
    /// [`contact_length`](Self::contact_length) times
    /// [`thickness`](Self::thickness), so that the force over it is the
    /// contact pressure (Pa for SI units).
    pub fn contact_area(&self, pair: usize) -> f64 {
        self.contact_length(pair) * self.thickness[pair]
    }

    /// `force[j] / contact_area(j)` for every pair into `pressure` (zero
    /// where the area is zero: a pair with no surface carries no
    /// pressure, whatever its force). Allocates nothing.
    ///
    /// # Panics
    /// If the slices are shorter than the number of pairs.
    pub fn pressure_of(&self, force: &[f64], pressure: &mut [f64]) {
        for j in 0..self.pairs.len() {
            let area = self.contact_area(j);
            pressure[j] = if area > 0.0 { force[j] / area } else { 0.0 };
        }
    }
}

/// The tributary length of node `i` of a chain at positions `chain`: half
/// of each straight segment it ends, or on a curved chain the integral of
/// its shape function over its segments.
fn tributary_length(chain: &[[f64; 2]], kind: SegmentKind, i: usize) -> f64 {
    if kind == SegmentKind::Curved {
        // A corner ends two segments (L / 6 each on a straight-sided edge),
        // a middle node's is its own (2 L / 3).
        let segments = kind.segment_count(chain.len());
        let part = |k: usize, local: usize| Segment::of_chain(chain, kind, k).shape_integral(local);
        return if i % 2 == 1 {
            part(i / 2, 1)
        } else {
            let before = if i > 0 { part(i / 2 - 1, 2) } else { 0.0 };
            let after = if i / 2 < segments {
                part(i / 2, 0)
            } else {
                0.0
            };
            before + after
        };
    }
    let half = |a: [f64; 2], b: [f64; 2]| 0.5 * (b[0] - a[0]).hypot(b[1] - a[1]);
    let mut length = 0.0;
    if i > 0 {
        length += half(chain[i - 1], chain[i]);
    }
    if i + 1 < chain.len() {
        length += half(chain[i], chain[i + 1]);
    }
    length
}
