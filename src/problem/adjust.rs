//! The strain-free adjustment of initially penetrating contact nodes
//! ([`DynamicContactProblemBuilder::adjust_initial_penetration`](super::DynamicContactProblemBuilder::adjust_initial_penetration)),
//! the counterpart of Abaqus's `ADJUST` and LS-DYNA's initial penetration
//! check: the reference coordinates of each penetrating node move onto its
//! counterpart before anything is assembled, the displacement and the
//! velocity stay as given, so the body starts unstrained and with the
//! kinetic energy it was given, touching instead of overlapping.

use super::penetration::Penetration;
use super::{Body, ProblemError, Simulation};
use crate::contact::{BodyNode, ContactSet, Counterpart};
use crate::mesh::MeshError;

/// A node that [`DynamicContactProblemBuilder::adjust_initial_penetration`](super::DynamicContactProblemBuilder::adjust_initial_penetration)
/// moved onto its counterpart, as listed by
/// [`Simulation::initial_adjustments`](super::Simulation::initial_adjustments).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialAdjustment {
    /// The pair whose gap at `t = 0` was negative (the first one, if the
    /// node is in several).
    pub pair: usize,
    /// The node that moved (the pair's first node: the body's node of an
    /// obstacle pair, the first body's node of a node-to-node pair).
    pub node: BodyNode,
    /// Its reference coordinates before the move.
    pub from: [f64; 2],
    /// Its reference coordinates after the move.
    pub to: [f64; 2],
    /// How far it moved (the penetration depth it had), in length units.
    pub distance: f64,
}

/// Move the first node of every pair in `penetrating` along the pair's
/// normal by its depth, so that its gap is zero; rebuild the meshes of the
/// bodies that changed, validated. Surface pairs are not moved (their
/// master point moves with the slave): the caller's check of the adjusted
/// problem still finds them, to refuse or allow.
///
/// # Errors
/// [`ProblemError::AdjustmentInvalidatesMesh`] if a moved mesh is no longer
/// valid (an element inverted or collapsed by the move), naming the body,
/// the moved node of the offending element and its depth.
pub(super) fn adjust_penetrations(
    bodies: &mut [Body],
    contact: &ContactSet,
    penetrating: &[Penetration],
) -> Result<Vec<InitialAdjustment>, ProblemError> {
    let mut adjustments: Vec<InitialAdjustment> = Vec::new();
    for p in penetrating {
        let pair = &contact.pairs()[p.pair];
        if matches!(pair.counterpart, Counterpart::Surface { .. }) {
            continue;
        }
        // A node in two pairs (two obstacles, or listed twice) moves once
        // per pair; the second move starts where the first ended. For a
        // node listed twice against the same counterpart the second move
        // is then zero, so it is skipped.
        let normal = contact.normals()[p.pair];
        let start = adjustments
            .iter()
            .rev()
            .find(|a| a.node == p.node)
            .map(|a| a.to);
        let reference = bodies[p.node.body].mesh().nodes()[p.node.node];
        let from = start.unwrap_or(reference);
        let already = start.map_or(0.0, |to| {
            normal[0] * (to[0] - reference[0]) + normal[1] * (to[1] - reference[1])
        });
        let distance = p.depth - already;
        if distance <= 0.0 {
            continue;
        }
        let to = [
            from[0] + distance * normal[0],
            from[1] + distance * normal[1],
        ];
        adjustments.push(InitialAdjustment {
            pair: p.pair,
            node: p.node,
            from,
            to,
            distance,
        });
    }
    for b in 0..bodies.len() {
        let moved: Vec<(usize, [f64; 2])> = adjustments
            .iter()
            .filter(|a| a.node.body == b)
            .map(|a| (a.node.node, a.to))
            .collect();
        if moved.is_empty() {
            continue;
        }
        let mesh = bodies[b].mesh();
        let adjusted = mesh.with_nodes_at(&moved).map_err(|error| {
            // The moved node of the element the mesh check names (the
            // deepest if several), else the deepest moved node of the body.
            let element = match error {
                MeshError::InvertedElement { element, .. }
                | MeshError::CollapsedEdge { element, .. } => Some(element),
                MeshError::OverlappingElements { first, .. } => Some(first),
                _ => None,
            };
            let corners = element.and_then(|e| mesh.elements().get(e));
            let culprit = adjustments
                .iter()
                .filter(|a| a.node.body == b)
                .filter(|a| corners.is_none_or(|c| c.contains(&a.node.node)))
                .max_by(|x, y| x.distance.total_cmp(&y.distance))
                .or_else(|| {
                    adjustments
                        .iter()
                        .filter(|a| a.node.body == b)
                        .max_by(|x, y| x.distance.total_cmp(&y.distance))
                })
                .expect("the body has moved nodes");
            ProblemError::AdjustmentInvalidatesMesh {
                body: b,
                node: culprit.node.node,
                pair: culprit.pair,
                depth: culprit.distance,
                error,
            }
        })?;
        bodies[b].set_mesh(adjusted);
    }
    Ok(adjustments)
}

impl Simulation {
    /// The nodes that
    /// [`adjust_initial_penetration`](super::DynamicContactProblemBuilder::adjust_initial_penetration)
    /// moved onto their counterparts at build (node, body, reference
    /// coordinates before and after, distance), in pair order; empty
    /// without that option or when nothing penetrated.
    pub fn initial_adjustments(&self) -> &[InitialAdjustment] {
        &self.initial_adjustments
    }
}
