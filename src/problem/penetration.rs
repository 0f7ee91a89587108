//! Initial penetration: the pairs that start inside their counterpart,
//! found at build from the gaps of the contact set's first update and,
//! for surface contacts, from where the slave nodes lie: a slave node
//! inside the master body is penetrating at any depth, also beyond the
//! contact search's radius, where the search gives it no gap. The message
//! of [`ProblemError::InitialPenetration`](super::ProblemError::InitialPenetration) names the pairs and what to do,
//! with the hints that fit the kinds of pair found.

use super::Body;
use crate::assembly::DofMap;
use crate::contact::{BodyNode, ContactSet, Counterpart, Segment, SegmentKind};

/// Gaps at `t = 0` down to `-INITIAL_GAP_TOLERANCE` times the element size
/// are round-off of the gaps' arithmetic (the paper's bodies start touching
/// with gaps of 1e-17 m on elements of 3 mm), whatever the coordinates.
pub(super) const INITIAL_GAP_TOLERANCE: f64 = 1e-9;

/// The round-off of the coordinates themselves, relative to their
/// magnitude (the largest `|x|`, `|y|` of a body's reference nodes): nodes
/// placed on curves and snapped to other entities by a mesh generator
/// carry the error of its geometry kernel, whose tolerance is of this
/// order relative to the model (Gmsh's default `Geometry.Tolerance` is
/// 1e-8), and coordinates written with ten significant digits carry 1e-10.
/// Two bodies meshed to touch may overlap by that much. The round-off of
/// `f64` alone (a few hundred ulps, about 1e-13 of the magnitude) is far
/// smaller: a node 1e-11 m inside a block whose coordinates are of order
/// 1e-2 m is 1e-9 of them, a generator's round-off, not an overlap.
pub(super) const COORDINATE_ROUND_OFF: f64 = 1e-8;

/// The coordinates' round-off is accepted up to this fraction of the
/// element size, never more: a node that deep strains its elements by
/// about as much, far below any load's strain, so the start it makes is
/// the touching one to that accuracy; deeper is an overlap whatever the
/// coordinates' magnitude.
pub(super) const ROUND_OFF_ELEMENT_LIMIT: f64 = 1e-6;

/// The largest depth at `t = 0` that is round-off, not penetration, for a
/// pair whose bodies have the smaller element size `h` and coordinates up
/// to `magnitude`: `max(INITIAL_GAP_TOLERANCE h, min(COORDINATE_ROUND_OFF
/// magnitude, ROUND_OFF_ELEMENT_LIMIT h))`.
pub(super) fn round_off_depth(h: f64, magnitude: f64) -> f64 {
    (INITIAL_GAP_TOLERANCE * h)
        .max((COORDINATE_ROUND_OFF * magnitude).min(ROUND_OFF_ELEMENT_LIMIT * h))
}

/// The largest `|x|`, `|y|` of a body's reference nodes (the magnitude its
/// coordinates' round-off is relative to).
pub(super) fn coordinate_magnitude(body: &Body) -> f64 {
    body.mesh()
        .nodes()
        .iter()
        .fold(0.0_f64, |m, x| m.max(x[0].abs()).max(x[1].abs()))
}

/// A pair that starts inside its counterpart, as reported by
/// [`ProblemError::InitialPenetration`](super::ProblemError::InitialPenetration).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Penetration {
    /// The pair's number.
    pub pair: usize,
    /// The contact request that made it, counted from 0.
    pub request: usize,
    /// Its first node.
    pub node: BodyNode,
    /// How deep the node is inside (`-gap0 > 0`), in length units; for a
    /// surface pair's slave node inside the master body, its distance to
    /// the master surface.
    pub depth: f64,
    /// What the node is inside of.
    pub counterpart: PenetratedCounterpart,
}

/// What a penetrating pair's node starts inside of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum PenetratedCounterpart {
    /// A rigid obstacle (`rigid_obstacle`).
    Obstacle,
    /// The other node's body (`node_to_node`, `coincident_nodes`).
    Node,
    /// The master surface's body (`surface_contact`).
    Surface,
}

/// The message of [`ProblemError::InitialPenetration`](super::ProblemError::InitialPenetration): the deepest pair,
/// then the pairs in order (at most five), and what to do.
pub(super) fn penetration_message(pairs: &[Penetration]) -> String {
    let listed: Vec<String> = pairs
        .iter()
        .take(5)
        .map(|p| {
            format!(
                "pair {} (request {}, node {} of body {}) by {:.3e}",
                p.pair, p.request, p.node.node, p.node.body, p.depth
            )
        })
        .collect();
    let more = if pairs.len() > 5 {
        format!(" and {} more", pairs.len() - 5)
    } else {
        String::new()
    };
    let deepest = pairs.iter().map(|p| p.depth).fold(0.0_f64, f64::max);
    let has = |kind| pairs.iter().any(|p| p.counterpart == kind);
    let mut remedies = vec!["move the bodies apart (or to a touching position)".to_string()];
    if has(PenetratedCounterpart::Obstacle) || has(PenetratedCounterpart::Node) {
        remedies.push(
            "call adjust_initial_penetration() to move the nodes of obstacle and node-to-node \
             pairs onto their counterparts without strain or energy"
                .into(),
        );
    }
    remedies
        .push("call allow_initial_penetration() to let the first step push the nodes out".into());
    let mut notes = String::new();
    if has(PenetratedCounterpart::Obstacle) {
        notes.push_str(
            "; if the body is on the free side of an obstacle, the obstacle's outward normal may \
             point the wrong way: a half-plane's normal points out of the obstacle towards the \
             bodies, and a polyline's free side is to the left of its points taken in order (a \
             floor is drawn from left to right)",
        );
    }
    if has(PenetratedCounterpart::Surface) {
        notes.push_str(
            "; a surface pair's slave node inside the master body is penetration at any depth, \
             or the surfaces are the wrong ones (the master surface must be the face of its \
             body that the slave surface touches: check that it is not the other side)",
        );
    }
    format!(
        "{} contact pair(s) start inside their counterpart, at most {deepest:.3e} deep: {}{more}; \
         {}{notes}",
        pairs.len(),
        listed.join(", "),
        remedies.join(", or ")
    )
}

/// The pairs whose gap at `t = 0` ([`ContactSet::gap0`], after the first
/// update) is below minus the [round-off depth](round_off_depth) of their
/// bodies (their smaller element size, their larger coordinates), and the
/// surface pairs whose slave node, without a gap from the search, lies
/// inside the master body by more than that.
pub(super) fn initial_penetrations(
    bodies: &[Body],
    contact: &ContactSet,
    request_of_pair: &[usize],
    dof_map: &DofMap,
    displacement: &[f64],
) -> Vec<Penetration> {
    let size = |body: usize| bodies[body].mesh().characteristic_length();
    let magnitudes: Vec<f64> = bodies.iter().map(coordinate_magnitude).collect();
    let tolerance = |first: usize, second: usize| {
        round_off_depth(
            size(first).min(size(second)),
            magnitudes[first].max(magnitudes[second]),
        )
    };
    let mut found: Vec<Penetration> = contact
        .pairs()
        .iter()
        .zip(contact.gap0())
        .enumerate()
        .filter_map(|(j, (pair, &gap))| {
            let body = pair.node.body;
            let (depth, counterpart) = match pair.counterpart {
                Counterpart::Obstacle(_) => {
                    (tolerance(body, body), PenetratedCounterpart::Obstacle)
                }
                Counterpart::Node { node, .. } => {
                    (tolerance(body, node.body), PenetratedCounterpart::Node)
                }
                Counterpart::Surface { surface } => {
                    let master = contact.surface_pairing(surface).0.master_body;
                    (tolerance(body, master), PenetratedCounterpart::Surface)
                }
            };
            (gap < -depth).then_some(Penetration {
                pair: j,
                request: request_of_pair[j],
                node: pair.node,
                depth: -gap,
                counterpart,
            })
        })
        .collect();
    for surface in 0..contact.surface_count() {
        let (pairing, first_pair) = contact.surface_pairing(surface);
        let (slave_x, master_x) = contact.surface_positions(surface);
        let round_off = tolerance(pairing.slave_body, pairing.master_body);
        let master = BodyOutline::new(
            &bodies[pairing.master_body],
            pairing.master_body,
            dof_map,
            displacement,
        );
        for (i, &x) in slave_x.iter().enumerate() {
            let j = first_pair + i;
            if contact.gap0()[j].is_finite() || !master.contains(x) {
                continue;
            }
            let depth = distance_to_chain(x, master_x, pairing.master_kind);
            if depth > round_off {
                found.push(Penetration {
                    pair: j,
                    request: request_of_pair[j],
                    node: contact.pairs()[j].node,
                    depth,
                    counterpart: PenetratedCounterpart::Surface,
                });
            }
        }
    }
    found.sort_by_key(|p| p.pair);
    found
}

/// A body's boundary in the current configuration (`X + u`), to tell
/// whether a point lies inside the body.
pub(super) struct BodyOutline {
    edges: Vec<[[f64; 2]; 2]>,
}

impl BodyOutline {
    /// The boundary edges of body `index` displaced by its part of
    /// `displacement` (over all DOFs).
    pub(super) fn new(
        body: &Body,
        index: usize,
        dof_map: &DofMap,
        displacement: &[f64],
    ) -> BodyOutline {
        let mesh = body.mesh();
        let offset = dof_map.body_dof_range(index).start;
        let position = |n: usize| {
            let x = mesh.nodes()[n];
            [
                x[0] + displacement[offset + 2 * n],
                x[1] + displacement[offset + 2 * n + 1],
            ]
        };
        // A quadratic edge by its two chords through the middle node.
        let mut edges = Vec::new();
        for [p, q] in mesh.boundary_edges() {
            match mesh.edge_middle(p, q) {
                Some(m) => {
                    edges.push([position(p), position(m)]);
                    edges.push([position(m), position(q)]);
                }
                None => edges.push([position(p), position(q)]),
            }
        }
        BodyOutline { edges }
    }

    /// Whether `x` lies inside the body: its winding number about the
    /// boundary (each loop counterclockwise around the body, holes
    /// clockwise) is not zero. A point on the boundary may count either
    /// way; callers judge depth by distance.
    pub(super) fn contains(&self, x: [f64; 2]) -> bool {
        let mut winding = 0i64;
        for &[a, b] in &self.edges {
            let side = (b[0] - a[0]) * (x[1] - a[1]) - (x[0] - a[0]) * (b[1] - a[1]);
            if a[1] <= x[1] {
                if b[1] > x[1] && side > 0.0 {
                    winding += 1;
                }
            } else if b[1] <= x[1] && side < 0.0 {
                winding -= 1;
            }
        }
        winding != 0
    }
}

/// The distance from `x` to the chain of segments of `kind` through
/// `chain` (straight: the polyline; curved: the quadratic edges).
pub(super) fn distance_to_chain(x: [f64; 2], chain: &[[f64; 2]], kind: SegmentKind) -> f64 {
    if kind == SegmentKind::Curved {
        return (0..kind.segment_count(chain.len()))
            .map(|k| Segment::of_chain(chain, kind, k).project(x).distance)
            .fold(f64::INFINITY, f64::min);
    }
    chain
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let length2 = d[0] * d[0] + d[1] * d[1];
            let t = if length2 > 0.0 {
                (((x[0] - a[0]) * d[0] + (x[1] - a[1]) * d[1]) / length2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (x[0] - a[0] - t * d[0]).hypot(x[1] - a[1] - t * d[1])
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn winding_number_tells_inside_from_outside_with_a_hole() {
        // A square 0..3 with a square hole 1..2, as boundary edges: the
        // outer loop counterclockwise, the hole clockwise.
        let outer = [[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [0.0, 3.0]];
        let hole = [[1.0, 1.0], [1.0, 2.0], [2.0, 2.0], [2.0, 1.0]];
        let mut edges = Vec::new();
        for lp in [&outer, &hole] {
            for k in 0..4 {
                edges.push([lp[k], lp[(k + 1) % 4]]);
            }
        }
        let outline = BodyOutline { edges };
        assert!(outline.contains([0.5, 0.5]));
        assert!(outline.contains([2.5, 1.5]));
        assert!(!outline.contains([1.5, 1.5]), "in the hole");
        assert!(!outline.contains([-0.5, 1.5]));
        assert!(!outline.contains([3.5, 3.5]));
    }

    #[test]
    fn distance_to_a_chain_is_to_its_nearest_segment() {
        let chain = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]];
        assert_eq!(
            distance_to_chain([0.5, -0.25], &chain, SegmentKind::Straight),
            0.25
        );
        assert_eq!(
            distance_to_chain([1.5, 0.5], &chain, SegmentKind::Straight),
            0.5
        );
        assert_eq!(
            distance_to_chain([-3.0, 4.0], &chain, SegmentKind::Straight),
            5.0
        );
    }
}
