//! Contact results by request: the tributary lengths that turn the nodal
//! forces of rigid-obstacle and node-to-node pairs into pressures, and
//! the resultant force and moment of each contact request of the builder
//! ([`ContactResultant`]). Definitions: `docs/theory.md`, "Contact
//! pressure and shear" and "Resultants and reactions".

use std::collections::HashMap;

use crate::contact::{ContactSet, Counterpart};

use super::{Body, BodyId};

/// The resultant of one contact request of the builder
/// ([`rigid_obstacle`](super::DynamicContactProblemBuilder::rigid_obstacle),
/// [`node_to_node`](super::DynamicContactProblemBuilder::node_to_node),
/// [`coincident_nodes`](super::DynamicContactProblemBuilder::coincident_nodes),
/// [`surface_contact`](super::DynamicContactProblemBuilder::surface_contact)):
/// the total contact force that the counterpart (the obstacle, the second
/// body, the master surface) exerts on the request's slave (first) body,
/// and its moment about [`point`](Self::point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactResultant {
    /// The request's number, in the order the requests were added to the
    /// builder (from 0, over all kinds of request).
    pub request: usize,
    /// The builder method that made it: `"rigid_obstacle"`,
    /// `"node_to_node"`, `"coincident_nodes"` or `"surface_contact"`.
    pub kind: &'static str,
    /// The slave (first) body.
    pub body: BodyId,
    /// `[Fx, Fy]`, N: the sum over the request's pairs of
    /// `Pn_total n + Pt_total t` (the step's total forces,
    /// [`StepOutcome::total_normal_force`](crate::integrator::StepOutcome::total_normal_force),
    /// impulses over the step included; after a static solve its forces),
    /// along each pair's normal and tangent. The counterpart receives the
    /// opposite.
    pub force: [f64; 2],
    /// The moment of those forces about [`point`](Self::point), N m,
    /// counter-clockwise positive: `sum (x_j - point) × f_j` with `x_j`
    /// the current position of pair `j`'s slave node.
    pub moment: f64,
    /// The point the moment is taken about: the centroid (plain mean) of
    /// the request's slave nodes in the current configuration, every node
    /// of the request counted whether in contact or not.
    pub point: [f64; 2],
}

/// The tributary lengths of the pairs that are not surface pairs (zero for
/// surface pairs): for each boundary edge of a pair's (first) body whose
/// end nodes are both first nodes of pairs of the same request, the
/// integrals of the edge's shape functions over its straight length `L`:
/// `L / 2` to each end, or for a quadratic edge whose middle node is in
/// the request too `L / 6` to each end and `2 L / 3` to the middle.
pub(super) fn tributary_lengths(
    bodies: &[Body],
    contact: &ContactSet,
    request_of_pair: &[usize],
) -> Vec<f64> {
    let pairs = contact.pairs();
    let mut lengths = vec![0.0; pairs.len()];
    // (request, body) -> (node -> pair)
    let mut groups: HashMap<(usize, usize), HashMap<usize, usize>> = HashMap::new();
    for (j, pair) in pairs.iter().enumerate() {
        if matches!(pair.counterpart, Counterpart::Surface { .. }) {
            continue;
        }
        let request = request_of_pair.get(j).copied().unwrap_or(usize::MAX);
        groups
            .entry((request, pair.node.body))
            .or_default()
            .insert(pair.node.node, j);
    }
    let mut edges_of_body: HashMap<usize, Vec<[usize; 2]>> = HashMap::new();
    for (&(_, body), nodes) in &groups {
        let mesh = bodies[body].mesh();
        let edges = edges_of_body
            .entry(body)
            .or_insert_with(|| mesh.boundary_edges());
        let points = mesh.nodes();
        for &[a, b] in edges.iter() {
            let (Some(&ja), Some(&jb)) = (nodes.get(&a), nodes.get(&b)) else {
                continue;
            };
            let (pa, pb) = (points[a], points[b]);
            let length = (pb[0] - pa[0]).hypot(pb[1] - pa[1]);
            match mesh.edge_middle(a, b).and_then(|m| nodes.get(&m)) {
                Some(&jm) => {
                    lengths[ja] += length / 6.0;
                    lengths[jb] += length / 6.0;
                    lengths[jm] += 2.0 * length / 3.0;
                }
                None => {
                    lengths[ja] += 0.5 * length;
                    lengths[jb] += 0.5 * length;
                }
            }
        }
    }
    lengths
}

/// The resultant of request `request` from the pairs' total forces
/// (`normal`, `tangential`, per pair) and the displacement of all DOFs;
/// `position(j)` the current position of pair `j`'s slave node. `None`
/// if the request made no pair.
pub(super) fn resultant(
    request: usize,
    kind: &'static str,
    contact: &ContactSet,
    request_of_pair: &[usize],
    forces: [&[f64]; 2],
    position: impl Fn(usize) -> [f64; 2],
) -> Option<ContactResultant> {
    let mut count = 0usize;
    let mut body = 0;
    let mut centroid = [0.0; 2];
    for (j, &r) in request_of_pair.iter().enumerate() {
        if r == request {
            let x = position(j);
            centroid[0] += x[0];
            centroid[1] += x[1];
            body = contact.pairs()[j].node.body;
            count += 1;
        }
    }
    if count == 0 {
        return None;
    }
    let point = [centroid[0] / count as f64, centroid[1] / count as f64];
    let (mut force, mut moment) = ([0.0; 2], 0.0);
    for (j, &r) in request_of_pair.iter().enumerate() {
        if r != request {
            continue;
        }
        let n = contact.normals()[j];
        let t = contact.tangent(j);
        let (pn, pt) = (forces[0][j], forces[1][j]);
        let f = [pn * n[0] + pt * t[0], pn * n[1] + pt * t[1]];
        let x = position(j);
        force[0] += f[0];
        force[1] += f[1];
        moment += (x[0] - point[0]) * f[1] - (x[1] - point[1]) * f[0];
    }
    Some(ContactResultant {
        request,
        kind,
        body: BodyId::new(body),
        force,
        moment,
        point,
    })
}
