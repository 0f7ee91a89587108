//! The area each pair's force acts on, so that a nodal force becomes a
//! pressure: the pair's length of contact surface (its slave node's
//! tributary length, or a mortar pair's weight) times the thickness of
//! its slave (first) body. See `docs/theory.md`, "Contact pressure and
//! shear".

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
    /// in the configuration of the current rows (those of the last
    /// [`update`](Self::update)):
    ///
    /// - node-to-segment: the slave node's tributary length along its
    ///   chain, half the length of each chain segment it ends (a chain's end
    ///   node has one);
    /// - mortar: the pair's weight ([`mortar_weight`](Self::mortar_weight));
    ///   zero for an inactive pair;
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
        if let Some(mortar) = &s.mortar {
            return mortar.weight(i);
        }
        let (slave, _) = s.positions();
        let half = |a: [f64; 2], b: [f64; 2]| 0.5 * (b[0] - a[0]).hypot(b[1] - a[1]);
        let mut length = 0.0;
        if i > 0 {
            length += half(slave[i - 1], slave[i]);
        }
        if i + 1 < slave.len() {
            length += half(slave[i], slave[i + 1]);
        }
        length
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
