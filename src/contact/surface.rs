//! Contact surfaces: ordered chains of boundary nodes of one body.
//!
//! A [`Surface`] names nodes of a body's boundary in one of three ways (a
//! structured mesh's edge, an explicit chain, a named node set of the
//! mesh). When the problem is built it is resolved against the mesh into
//! a chain of consecutive boundary nodes, ordered **counterclockwise**:
//! walking from one node to the next, the body lies on the left, so the
//! segment `a -> b` has the outward normal `(b - a)` turned by -90
//! degrees, `(b_y - a_y, a_x - b_x) / |b - a|`. The orientation is taken
//! from the mesh's elements (as [`Mesh::boundary_edges`] gives them), never
//! from the order the user wrote, so no normal can be flipped by mistake.

use std::collections::{HashMap, HashSet};

use super::{BodyId, ContactError};
use crate::mesh::{Edge, Mesh};

/// How a surface contact computes the rows of `Dn`, `Dt` for the slave
/// surface's nodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum SurfaceMethod {
    /// Each slave node against its closest point on the master surface's
    /// segments (see `docs/theory.md`, "Node-to-segment rows").
    NodeToSegment,
    /// Segment-to-segment mortar integrals: weighted gaps and slips per
    /// slave node over the overlap of slave and master segments (see
    /// `docs/theory.md`, "Mortar contact rows"); passes the contact patch
    /// test, and `Pn_j / ContactSet::mortar_weight(j)` is the contact
    /// pressure at slave node `j`.
    Mortar,
}

impl SurfaceMethod {
    /// The method's name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            SurfaceMethod::NodeToSegment => "NodeToSegment",
            SurfaceMethod::Mortar => "Mortar",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Chain {
    Edge(Edge),
    Nodes(Vec<usize>),
    NodeSet(String),
}

/// A contact surface: a chain of consecutive boundary nodes of one body,
/// with the segments between them (on a quadratic mesh, T6, Q8, Q9, the
/// element edges themselves: curved three-node segments whose middle
/// nodes are in the chain, and are slave nodes like the corners). When the problem is built the chain is
/// ordered counterclockwise from the mesh (the body on the left of each
/// segment `a -> b`, whose outward normal is `b - a` turned by -90
/// degrees), whatever order the nodes were given in.
///
/// ```
/// use contact2d::prelude::*;
/// let top = Surface::edge(0, Edge::Top);
/// let chain = Surface::nodes(1, [0, 1, 2, 3]);
/// let named = Surface::node_set(1, "contact");
/// # let _ = (top, chain, named);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    body: BodyId,
    chain: Chain,
}

impl Surface {
    /// The nodes of an edge of a structured mesh ([`Mesh::edge_nodes`]).
    pub fn edge(body: impl Into<BodyId>, edge: Edge) -> Surface {
        Surface {
            body: body.into(),
            chain: Chain::Edge(edge),
        }
    }

    /// Any chain of boundary nodes, in either direction along the
    /// boundary: the nodes must exist, be distinct, and consecutive ones
    /// must share a boundary edge of the mesh (checked when the problem is
    /// built; the chain is then ordered counterclockwise). On a quadratic
    /// mesh the edges' middle nodes may be listed or left out: the chain
    /// holds them either way.
    pub fn nodes(body: impl Into<BodyId>, nodes: impl IntoIterator<Item = usize>) -> Surface {
        Surface {
            body: body.into(),
            chain: Chain::Nodes(nodes.into_iter().collect()),
        }
    }

    /// A named node set of the mesh (for example a Gmsh physical curve),
    /// in any order: its nodes are ordered along the boundary when the
    /// problem is built, and must form one open chain of boundary edges.
    pub fn node_set(body: impl Into<BodyId>, name: &str) -> Surface {
        Surface {
            body: body.into(),
            chain: Chain::NodeSet(name.to_owned()),
        }
    }

    /// The body the surface belongs to.
    pub fn body(&self) -> BodyId {
        self.body
    }

    /// The edge of a structured mesh the surface was made from by
    /// [`Surface::edge`], if it was.
    pub fn structured_edge(&self) -> Option<Edge> {
        match self.chain {
            Chain::Edge(edge) => Some(edge),
            _ => None,
        }
    }

    /// How the surface was given, as the call that made it (for messages).
    pub(crate) fn describe(&self) -> String {
        let body = self.body.index();
        match &self.chain {
            Chain::Edge(edge) => format!("Surface::edge({body}, Edge::{edge:?})"),
            Chain::Nodes(nodes) => format!("Surface::nodes({body}, [{} nodes])", nodes.len()),
            Chain::NodeSet(name) => format!("Surface::node_set({body}, \"{name}\")"),
        }
    }

    /// The chain on `mesh` (the body's), ordered counterclockwise. On a
    /// quadratic mesh the chain lists every edge's middle node between its
    /// corners (the curved three-node segments of the contact geometry),
    /// whether or not the surface named the middle nodes.
    pub(crate) fn resolve(&self, mesh: &Mesh) -> Result<Vec<usize>, ContactError> {
        let body = self.body.index();
        let edges = mesh.boundary_edges();
        let forward: HashSet<(usize, usize)> = edges.iter().map(|&[a, b]| (a, b)).collect();
        // The middle nodes of the boundary edges: the chain is ordered by
        // its corners, and the middles it was given are checked against it.
        let middles: HashMap<usize, [usize; 2]> = edges
            .iter()
            .filter_map(|&[a, b]| mesh.edge_middle(a, b).map(|m| (m, [a, b])))
            .collect();
        let split = |nodes: &[usize]| -> (Vec<usize>, Vec<usize>) {
            nodes
                .iter()
                .copied()
                .partition(|n| !middles.contains_key(n))
        };
        let (corners, given_middles) = match &self.chain {
            Chain::Nodes(nodes) => {
                let (corners, given) = split(nodes);
                (ordered_chain(body, mesh, &forward, &corners)?, given)
            }
            Chain::Edge(edge) => {
                let nodes = mesh
                    .edge_nodes(*edge)
                    .map_err(|_| ContactError::InvalidSurface {
                        body,
                        reason: format!(
                            "Surface::edge(.., Edge::{edge:?}) needs a structured mesh; \
                             use Surface::nodes or Surface::node_set"
                        ),
                    })?;
                (unordered_chain(body, mesh, &edges, &nodes)?, Vec::new())
            }
            Chain::NodeSet(name) => {
                let nodes: Vec<usize> = match (mesh.node_set(name), mesh.edge_set(name)) {
                    (Some(nodes), _) => nodes.to_vec(),
                    (None, Some(edges)) => edges.iter().flatten().copied().collect(),
                    (None, None) => {
                        let names: Vec<&str> = mesh.node_set_names().collect();
                        return Err(ContactError::InvalidSurface {
                            body,
                            reason: format!(
                                "the mesh has no node set \"{name}\" (its node sets: {})",
                                names.join(", ")
                            ),
                        });
                    }
                };
                let (corners, given) = split(&nodes);
                (unordered_chain(body, mesh, &edges, &corners)?, given)
            }
        };
        if mesh.order() == 1 {
            return Ok(corners);
        }
        with_middles(body, mesh, &corners, &middles, &given_middles)
    }
}

/// A quadratic mesh's chain of `corners` with each edge's middle node
/// between its corners; every middle node the surface was `given` must be
/// one of them, each once.
fn with_middles(
    body: usize,
    mesh: &Mesh,
    corners: &[usize],
    middles: &HashMap<usize, [usize; 2]>,
    given: &[usize],
) -> Result<Vec<usize>, ContactError> {
    let mut chain = Vec::with_capacity(2 * corners.len() - 1);
    chain.push(corners[0]);
    for w in corners.windows(2) {
        let middle = mesh
            .edge_middle(w[0], w[1])
            .expect("consecutive chain corners share a boundary edge, which has a middle node");
        chain.push(middle);
        chain.push(w[1]);
    }
    let mut seen = HashSet::with_capacity(given.len());
    for &m in given {
        let [a, b] = middles[&m];
        if !seen.insert(m) {
            return Err(ContactError::InvalidSurface {
                body,
                reason: format!("node {m} appears twice; a surface is a chain of distinct nodes"),
            });
        }
        if !chain.contains(&m) {
            return Err(ContactError::InvalidSurface {
                body,
                reason: format!(
                    "node {m} is the middle node of the boundary edge {a}-{b}, which is not in \
                     the chain: name both corners of every edge of a surface (its middle \
                     nodes may be left out)"
                ),
            });
        }
    }
    Ok(chain)
}

fn check_nodes(body: usize, mesh: &Mesh, nodes: &[usize]) -> Result<(), ContactError> {
    if let Some(&node) = nodes.iter().find(|&&n| n >= mesh.node_count()) {
        return Err(ContactError::InvalidSurface {
            body,
            reason: format!(
                "node {node} does not exist (the body has {} nodes)",
                mesh.node_count()
            ),
        });
    }
    if nodes.len() < 2 {
        return Err(ContactError::InvalidSurface {
            body,
            reason: format!(
                "a surface needs at least two nodes (one segment), got {}",
                nodes.len()
            ),
        });
    }
    Ok(())
}

/// A chain given in order: checked, and reversed if it runs clockwise.
fn ordered_chain(
    body: usize,
    mesh: &Mesh,
    forward: &HashSet<(usize, usize)>,
    nodes: &[usize],
) -> Result<Vec<usize>, ContactError> {
    check_nodes(body, mesh, nodes)?;
    let mut seen = HashSet::with_capacity(nodes.len());
    for &n in nodes {
        if !seen.insert(n) {
            return Err(ContactError::InvalidSurface {
                body,
                reason: format!("node {n} appears twice; a surface is a chain of distinct nodes"),
            });
        }
    }
    let mut direction = None;
    for w in nodes.windows(2) {
        let (a, b) = (w[0], w[1]);
        let this = if forward.contains(&(a, b)) {
            true
        } else if forward.contains(&(b, a)) {
            false
        } else {
            return Err(ContactError::InvalidSurface {
                body,
                reason: format!(
                    "nodes {a} and {b} are not joined by a boundary edge; a surface is a chain \
                     of consecutive boundary nodes (Mesh::boundary_edges lists the edges)"
                ),
            });
        };
        if *direction.get_or_insert(this) != this {
            return Err(ContactError::InvalidSurface {
                body,
                reason: format!(
                    "the chain turns back at node {a}; give the nodes in order along the boundary"
                ),
            });
        }
    }
    let mut chain = nodes.to_vec();
    if direction == Some(false) {
        chain.reverse();
    }
    Ok(chain)
}

/// A set of nodes in any order: ordered along the boundary edges joining
/// them, counterclockwise.
fn unordered_chain(
    body: usize,
    mesh: &Mesh,
    edges: &[[usize; 2]],
    nodes: &[usize],
) -> Result<Vec<usize>, ContactError> {
    check_nodes(body, mesh, nodes)?;
    let set: HashSet<usize> = nodes.iter().copied().collect();
    let mut next = HashMap::with_capacity(set.len());
    let mut has_previous = HashSet::with_capacity(set.len());
    for &[a, b] in edges {
        if set.contains(&a) && set.contains(&b) {
            if next.insert(a, b).is_some() {
                return Err(ContactError::InvalidSurface {
                    body,
                    reason: format!(
                        "the boundary branches at node {a}; give one chain with Surface::nodes"
                    ),
                });
            }
            has_previous.insert(b);
        }
    }
    let mut starts: Vec<usize> = set
        .iter()
        .copied()
        .filter(|n| !has_previous.contains(n))
        .collect();
    starts.sort_unstable();
    let Some(&start) = starts.first() else {
        return Err(ContactError::InvalidSurface {
            body,
            reason: "the nodes form a closed loop; a surface is an open chain (split it into \
                     two surfaces)"
                .into(),
        });
    };
    let mut chain = vec![start];
    while let Some(&b) = next.get(chain.last().expect("not empty")) {
        chain.push(b);
    }
    if chain.len() != set.len() {
        let missing = set
            .iter()
            .copied()
            .filter(|n| !chain.contains(n))
            .min()
            .expect("some node is missing");
        return Err(ContactError::InvalidSurface {
            body,
            reason: format!(
                "node {missing} is not joined to the chain {}..{} by boundary edges; a surface \
                 is one chain of consecutive boundary nodes",
                chain[0],
                chain[chain.len() - 1]
            ),
        });
    }
    Ok(chain)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_are_ordered_counterclockwise() {
        // 3 x 2 elements: node (i, j) = 4 j + i.
        let mesh = Mesh::rectangle([0.0, 0.0], [3.0, 2.0], 3, 2).unwrap();
        // The top edge runs right to left counterclockwise.
        assert_eq!(
            Surface::edge(0, Edge::Top).resolve(&mesh).unwrap(),
            [11, 10, 9, 8]
        );
        assert_eq!(
            Surface::edge(0, Edge::Bottom).resolve(&mesh).unwrap(),
            [0, 1, 2, 3]
        );
        assert_eq!(
            Surface::nodes(0, [8, 9, 10]).resolve(&mesh).unwrap(),
            [10, 9, 8]
        );
        // Around a corner.
        assert_eq!(
            Surface::nodes(0, [2, 3, 7]).resolve(&mesh).unwrap(),
            [2, 3, 7]
        );
        assert_eq!(
            Surface::node_set(0, "right").resolve(&mesh).unwrap(),
            [3, 7, 11]
        );
    }

    #[test]
    fn bad_chains_are_errors() {
        let mesh = Mesh::rectangle([0.0, 0.0], [3.0, 2.0], 3, 2).unwrap();
        let reason = |s: Surface| match s.resolve(&mesh) {
            Err(ContactError::InvalidSurface { reason, .. }) => reason,
            other => panic!("{other:?}"),
        };
        assert!(reason(Surface::nodes(0, [0, 5])).contains("nodes 0 and 5 are not joined"));
        assert!(reason(Surface::nodes(0, [0, 1, 0])).contains("appears twice"));
        assert!(reason(Surface::nodes(0, [0, 99])).contains("node 99 does not exist"));
        assert!(reason(Surface::nodes(0, [0])).contains("at least two"));
        // 5 is interior.
        assert!(reason(Surface::nodes(0, [4, 5])).contains("not joined"));
        assert!(reason(Surface::node_set(0, "nope")).contains("no node set \"nope\""));
        let mut mesh2 = mesh.clone();
        mesh2.add_node_set("gap", vec![0, 1, 3]).unwrap();
        let err = Surface::node_set(0, "gap").resolve(&mesh2).unwrap_err();
        assert!(err.to_string().contains("not joined"), "{err}");
        let all = mesh.boundary_nodes();
        mesh2.add_node_set("loop", all).unwrap();
        let err = Surface::node_set(0, "loop").resolve(&mesh2).unwrap_err();
        assert!(err.to_string().contains("closed loop"), "{err}");
    }
}
