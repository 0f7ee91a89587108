//! The builder's checks of contact requests: each error names the request
//! (its number and builder method), the pair, the body and the node.

use super::{Body, PairRequest, ProblemError};
use crate::assembly::DofMap;
use crate::contact::{
    BodyNode, ContactError, ContactPair, ContactSet, Counterpart, Friction, NodeDofs, Obstacle,
    SegmentKind, SurfacePairing,
};
use crate::mesh::coincident_boundary_nodes;
use crate::Error;

/// A contact error about pair `j` (or request `index`) as an error of the
/// request that made it.
fn in_request(requests: &[PairRequest], request: usize, error: ContactError) -> Error {
    ProblemError::InvalidContactRequest {
        request,
        method: requests[request].method(),
        error,
    }
    .into()
}

/// Map an error of [`ContactSet::new`] about a pair to the request that
/// made the pair.
pub(super) fn from_contact_set(
    requests: &[PairRequest],
    request_of_pair: &[usize],
    error: ContactError,
) -> Error {
    match error.pair().and_then(|j| request_of_pair.get(j)) {
        Some(&request) => in_request(requests, request, error),
        None => error.into(),
    }
}

/// What the requests resolve to: the node pairs, the surface contacts
/// (their pairs numbered after the node pairs), and the request each pair
/// came from.
pub(super) type ResolvedPairs = (Vec<ContactPair>, Vec<SurfacePairing>, Vec<usize>);

/// The pairs of all requests, in order, and the request each came from.
/// Checks what only the request knows: its bodies, friction, obstacle,
/// normal, and that it names at least one node; a surface is resolved
/// into a counterclockwise chain of boundary nodes.
pub(super) fn resolve_pairs(
    bodies: &[Body],
    obstacles: &[Obstacle],
    requests: &[PairRequest],
) -> Result<ResolvedPairs, Error> {
    let mut pairs = Vec::new();
    let mut request_of_pair = Vec::new();
    let mut surfaces = Vec::new();
    let mut request_of_surface_pair = Vec::new();
    for (index, request) in requests.iter().enumerate() {
        let fail = |error: ContactError| in_request(requests, index, error);
        let first_pair = pairs.len();
        let check_body = |b: usize| {
            if b < bodies.len() {
                Ok(&bodies[b])
            } else {
                Err(fail(ContactError::UnknownBody {
                    pair: first_pair,
                    body: b,
                    bodies: bodies.len(),
                }))
            }
        };
        // A bare coefficient is checked here, so that the error can say
        // which request it came from.
        let friction_of = |mu: f64| Friction::coulomb(mu).map_err(fail);
        let check_normal =
            |normal: [f64; 2]| crate::contact::unit_normal(normal, "contact normal").map_err(fail);
        match request {
            PairRequest::Obstacle {
                obstacle,
                body,
                nodes,
                friction,
            } => {
                let friction = friction_of(*friction)?;
                obstacles[*obstacle].validate().map_err(fail)?;
                check_body(*body)?;
                if nodes.is_empty() {
                    return Err(fail(ContactError::NoNodes));
                }
                pairs.extend(nodes.iter().map(|&node| ContactPair {
                    node: BodyNode { body: *body, node },
                    counterpart: Counterpart::Obstacle(*obstacle),
                    friction,
                }));
            }
            PairRequest::Nodes {
                first,
                second,
                pairs: node_pairs,
                normal,
                friction,
            } => {
                let friction = friction_of(*friction)?;
                check_body(*first)?;
                check_body(*second)?;
                let normal = check_normal(*normal)?;
                if node_pairs.is_empty() {
                    return Err(fail(ContactError::NoNodes));
                }
                pairs.extend(node_pairs.iter().map(|&(a, b)| ContactPair {
                    node: BodyNode {
                        body: *first,
                        node: a,
                    },
                    counterpart: Counterpart::Node {
                        node: BodyNode {
                            body: *second,
                            node: b,
                        },
                        normal,
                    },
                    friction,
                }));
            }
            PairRequest::Coincident {
                first,
                second,
                normal,
                friction,
            } => {
                let friction = friction_of(*friction)?;
                let (a, b) = (check_body(*first)?, check_body(*second)?);
                let normal = check_normal(*normal)?;
                if first == second {
                    return Err(fail(ContactError::SameBody {
                        pair: first_pair,
                        body: *first,
                    }));
                }
                let found = coincident_boundary_nodes(a.mesh(), b.mesh(), 1e-6);
                if found.is_empty() {
                    return Err(ProblemError::NoCoincidentNodes {
                        first: *first,
                        second: *second,
                    }
                    .into());
                }
                pairs.extend(found.into_iter().map(|(na, nb)| ContactPair {
                    node: BodyNode {
                        body: *first,
                        node: na,
                    },
                    counterpart: Counterpart::Node {
                        node: BodyNode {
                            body: *second,
                            node: nb,
                        },
                        normal,
                    },
                    friction,
                }));
            }
            PairRequest::Surface {
                slave,
                master,
                friction,
                method,
            } => {
                let friction = friction_of(*friction)?;
                let slave_body = check_body(slave.body().index())?;
                let master_body = check_body(master.body().index())?;
                if slave.body() == master.body() {
                    return Err(fail(ContactError::SelfContact {
                        body: slave.body().index(),
                    }));
                }
                let slave_nodes = slave.resolve(slave_body.mesh()).map_err(fail)?;
                let master_nodes = master.resolve(master_body.mesh()).map_err(fail)?;
                request_of_surface_pair
                    .resize(request_of_surface_pair.len() + slave_nodes.len(), index);
                surfaces.push(SurfacePairing {
                    slave_body: slave.body().index(),
                    slave: slave_nodes,
                    slave_kind: SegmentKind::of_order(slave_body.mesh().order()),
                    master_body: master.body().index(),
                    master: master_nodes,
                    master_kind: SegmentKind::of_order(master_body.mesh().order()),
                    friction,
                    method: *method,
                });
            }
        }
        request_of_pair.resize(pairs.len(), index);
    }
    request_of_pair.extend(request_of_surface_pair);
    Ok((pairs, surfaces, request_of_pair))
}

/// The contact set of the requests on the bodies' current meshes, checked
/// ([`resolve_pairs`], [`ContactSet::with_surfaces`],
/// [`check_pair_geometry`]), and the request each pair came from.
pub(super) fn contact_set(
    bodies: &[Body],
    obstacles: &[Obstacle],
    requests: &[PairRequest],
    dof_map: &DofMap,
) -> Result<(ContactSet, Vec<usize>), Error> {
    let (contact_pairs, surfaces, request_of_pair) = resolve_pairs(bodies, obstacles, requests)?;
    let node_dofs = |n: BodyNode| {
        let reference = bodies[n.body].mesh().nodes()[n.node];
        let global = [0, 1].map(|c| {
            dof_map
                .global_dof(n.body, n.node, c)
                .expect("node validated by ContactSet")
        });
        NodeDofs {
            reference,
            global,
            free: global.map(|g| dof_map.free_index(g)),
        }
    };
    let contact = ContactSet::with_surfaces(
        contact_pairs,
        surfaces,
        obstacles.to_vec(),
        |b| bodies.get(b).map(|body| body.mesh().node_count()),
        node_dofs,
    )
    .map_err(|error| from_contact_set(requests, &request_of_pair, error))?;
    check_pair_geometry(bodies, &contact, requests, &request_of_pair)?;
    Ok((contact, request_of_pair))
}

/// The sum of the outward unit normals of the boundary edges at a node,
/// and whether any boundary edge passes through it.
type NodeNormal = ([f64; 2], bool);

/// Every node of a pair is on its body's boundary, and a node-to-node
/// normal points out of the second body at its node (the pairs' nodes
/// exist: [`ContactSet::new`] checked them).
pub(super) fn check_pair_geometry(
    bodies: &[Body],
    contact: &ContactSet,
    requests: &[PairRequest],
    request_of_pair: &[usize],
) -> Result<(), Error> {
    // Per body that any pair uses: the sum of the outward unit normals of
    // the boundary edges at each node (zero off the boundary), and whether
    // the node is on the boundary.
    let mut normals: Vec<Option<Vec<NodeNormal>>> = vec![None; bodies.len()];
    let mut node_normal = |n: BodyNode| {
        let per_node = normals[n.body].get_or_insert_with(|| {
            let mesh = bodies[n.body].mesh();
            let x = mesh.nodes();
            let mut sums = vec![([0.0, 0.0], false); mesh.node_count()];
            for [p, q] in mesh.boundary_edges() {
                // The body lies to the left of p -> q: the outward normal is
                // the edge turned by -90 degrees.
                let d = [x[q][0] - x[p][0], x[q][1] - x[p][1]];
                let length = d[0].hypot(d[1]);
                let outward = [d[1] / length, -d[0] / length];
                // A quadratic edge's middle node is on the boundary too (its
                // chord's normal stands for the curve's).
                for k in [Some(p), Some(q), mesh.edge_middle(p, q)]
                    .into_iter()
                    .flatten()
                {
                    sums[k].0[0] += outward[0];
                    sums[k].0[1] += outward[1];
                    sums[k].1 = true;
                }
            }
            sums
        });
        per_node[n.node]
    };
    for (j, pair) in contact.pairs().iter().enumerate() {
        let fail = |error| from_contact_set(requests, request_of_pair, error);
        if !node_normal(pair.node).1 {
            return Err(fail(ContactError::NotOnBoundary {
                pair: j,
                node: pair.node,
            }));
        }
        if let Counterpart::Node { node, normal } = pair.counterpart {
            let (sum, on_boundary) = node_normal(node);
            if !on_boundary {
                return Err(fail(ContactError::NotOnBoundary { pair: j, node }));
            }
            let length = sum[0].hypot(sum[1]);
            // Where the edge normals cancel (a node on a sliver) there is
            // no outward direction to compare with.
            if length > 1e-12 {
                let outward = [sum[0] / length, sum[1] / length];
                // The normal must lie within the outward cone at the node,
                // which contains the mean direction of its edges: a normal
                // at right angles to it or beyond points along or into the
                // body.
                if normal[0] * outward[0] + normal[1] * outward[1] <= 1e-6 {
                    return Err(fail(ContactError::NormalIntoBody {
                        pair: j,
                        node,
                        normal,
                        outward,
                    }));
                }
            }
        }
    }
    Ok(())
}
