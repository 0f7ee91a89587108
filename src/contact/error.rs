//! Errors in the definition of contact pairs and obstacles.

use super::BodyNode;

/// Errors in the definition of contact pairs and obstacles.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ContactError {
    /// A coordinate or vector is not finite.
    #[error("{what} is not finite")]
    NonFinite {
        /// What was not finite.
        what: &'static str,
    },
    /// A normal vector of zero length.
    #[error("{what} has zero length")]
    ZeroNormal {
        /// Which vector.
        what: &'static str,
    },
    /// A polyline obstacle that is not a chain of segments.
    #[error("invalid polyline obstacle: {reason}")]
    DegeneratePolyline {
        /// What is wrong.
        reason: &'static str,
    },
    /// A friction coefficient that is negative or not finite.
    #[error("friction coefficient must be finite and non-negative, got {0}")]
    InvalidFriction(f64),
    /// A friction coefficient above
    /// [`Friction::MAX_COEFFICIENT`](super::Friction::MAX_COEFFICIENT),
    /// where the round-off of the frictional LCP swamps the slip of a
    /// sticking pair (see there). Such a coefficient usually means "this
    /// pair never slips", which a physical coefficient such as 10 already
    /// gives.
    #[error(
        "friction coefficient {mu:e} is above {limit}, the largest the frictional LCP resolves \
         (its round-off grows with mu and misreads sticking pairs from about 6e2); a pair that \
         must never slip needs only mu above its largest |Pt| / Pn: give a physical \
         coefficient such as 10 (no real dry contact exceeds about 10)"
    )]
    FrictionTooLarge {
        /// The coefficient given.
        mu: f64,
        /// The largest coefficient accepted.
        limit: f64,
    },
    /// A pair refers to a body that does not exist.
    #[error("contact pair {pair}: body {body} does not exist ({bodies} bodies)")]
    UnknownBody {
        /// The pair.
        pair: usize,
        /// The body index.
        body: usize,
        /// How many bodies there are.
        bodies: usize,
    },
    /// A pair refers to a node that does not exist.
    #[error("contact pair {pair}: node {node} of body {body} does not exist (the body has {nodes} nodes)")]
    UnknownNode {
        /// The pair.
        pair: usize,
        /// The body.
        body: usize,
        /// The node.
        node: usize,
        /// How many nodes the body has.
        nodes: usize,
    },
    /// A pair refers to an obstacle that does not exist.
    #[error("contact pair {pair}: obstacle {obstacle} does not exist")]
    UnknownObstacle {
        /// The pair.
        pair: usize,
        /// The obstacle index.
        obstacle: usize,
    },
    /// A pair given to [`ContactSet::new`](super::ContactSet::new) with a
    /// [`Counterpart::Surface`](super::Counterpart::Surface): surface pairs
    /// are made by the contact search from the surfaces given beside the
    /// pairs, and are not given one by one.
    #[error(
        "contact pair {pair}: a surface counterpart (surface {surface}) cannot be given as a \
         pair; give the surfaces to ContactSet::new (or use the builder's surface_contact), \
         which makes their pairs"
    )]
    SurfacePairGiven {
        /// The pair.
        pair: usize,
        /// The surface index it named.
        surface: usize,
    },
    /// A node-to-node pair between two nodes of one body.
    #[error("contact pair {pair}: both nodes belong to body {body}")]
    SameBody {
        /// The pair.
        pair: usize,
        /// The body.
        body: usize,
    },
    /// A direction that must be a unit vector is not (an obstacle's normal
    /// written into the value directly).
    #[error("{what} has length {length}, not 1: it should be {unit:?}")]
    NotUnit {
        /// Which vector.
        what: &'static str,
        /// Its length.
        length: f64,
        /// The unit vector along it.
        unit: [f64; 2],
    },
    /// An obstacle that its constructors would have refused.
    #[error("obstacle {obstacle}: {error}")]
    InvalidObstacle {
        /// The obstacle's index.
        obstacle: usize,
        /// What is wrong with it.
        error: Box<ContactError>,
    },
    /// The same contact given twice: the LCP would have two identical
    /// rows, so its solution would not be unique.
    #[error("contact pair {pair} repeats pair {earlier} (node {} of body {}): give every node once per counterpart", node.node, node.body)]
    DuplicatePair {
        /// The repeated pair.
        pair: usize,
        /// The pair it repeats.
        earlier: usize,
        /// Its first node.
        node: BodyNode,
    },
    /// A contact request with no node in it.
    #[error("the request has no contact node (an empty node list or edge?)")]
    NoNodes,
    /// A contact node that is not on its body's boundary (no boundary edge
    /// of the mesh passes through it), so it can never touch anything.
    #[error("contact pair {pair}: node {} of body {} is not on the body's boundary (Mesh::boundary_nodes lists those that are)", node.node, node.body)]
    NotOnBoundary {
        /// The pair.
        pair: usize,
        /// The node.
        node: BodyNode,
    },
    /// A node-to-node normal that points into the second body at its node,
    /// where it must be that body's outward normal.
    #[error("contact pair {pair}: the normal {normal:?} points into body {} at its node {} (it must point out of the second body; its outward normal there is {outward:?})", node.body, node.node)]
    NormalIntoBody {
        /// The pair.
        pair: usize,
        /// The node of the second body.
        node: BodyNode,
        /// The normal given (normalised).
        normal: [f64; 2],
        /// The second body's outward unit normal at the node, from its
        /// boundary edges.
        outward: [f64; 2],
    },
    /// A [`Surface`](super::Surface) that is not a chain of consecutive
    /// boundary nodes of its body: `reason` names the nodes and what is
    /// likely meant.
    #[error("surface of body {body}: {reason}")]
    InvalidSurface {
        /// The body.
        body: usize,
        /// What is wrong, naming the nodes.
        reason: String,
    },
    /// A surface contact between two surfaces of one body (self-contact
    /// is not supported).
    #[error("surface contact: the slave and master surfaces both belong to body {body}; self-contact is not supported (the surfaces must belong to two different bodies)")]
    SelfContact {
        /// The body.
        body: usize,
    },
    /// A surface contact whose surfaces face the same way where they
    /// overlap (every slave node over the master surface has an outward
    /// normal within 90 degrees of the master's there): they cannot touch
    /// without one body passing through the other. One of them is likely
    /// the other side of its body.
    #[error(
        "surface contact: the slave surface of body {slave_body} faces the same way as the \
         master surface of body {master_body} where they overlap (mean outward normals \
         [{:.3}, {:.3}] and [{:.3}, {:.3}]), so they cannot touch; contact needs the two faces \
         that meet{hint}", slave_normal[0], slave_normal[1], master_normal[0], master_normal[1]
    )]
    SurfacesFaceSameWay {
        /// The slave surface's body.
        slave_body: usize,
        /// The master surface's body.
        master_body: usize,
        /// The mean outward normal of the overlapping slave nodes.
        slave_normal: [f64; 2],
        /// The mean outward normal of the master surface under them.
        master_normal: [f64; 2],
        /// What is likely meant (the other side of a surface given by an edge).
        hint: String,
    },
    /// A surface contact whose surfaces lie back to back: every slave node
    /// over the master surface is behind it (on the side of the master
    /// body) without being inside the master body, so the slave surface
    /// faces away from the master's and they cannot touch. Likely a wrong
    /// side of one or both bodies.
    #[error(
        "surface contact: the slave surface of body {slave_body} lies behind the master surface \
         of body {master_body} (every slave node over it is on the master body's side of it, \
         {distance:.3e} away or more, outside the body), so the surfaces face away from each \
         other and cannot touch; contact needs the two faces that meet{hint}"
    )]
    SurfacesBackToBack {
        /// The slave surface's body.
        slave_body: usize,
        /// The master surface's body.
        master_body: usize,
        /// The smallest distance of an overlapping slave node behind the master surface.
        distance: f64,
        /// What is likely meant (the other side of a surface given by an edge).
        hint: String,
    },
    /// A pair whose node cannot move: all its degrees of freedom are prescribed.
    #[error("contact pair {pair}: neither member has a free degree of freedom")]
    Immovable {
        /// The pair.
        pair: usize,
    },
}

impl ContactError {
    /// The contact pair the error is about, if it is about one.
    pub fn pair(&self) -> Option<usize> {
        match self {
            ContactError::UnknownBody { pair, .. }
            | ContactError::UnknownNode { pair, .. }
            | ContactError::UnknownObstacle { pair, .. }
            | ContactError::SurfacePairGiven { pair, .. }
            | ContactError::SameBody { pair, .. }
            | ContactError::DuplicatePair { pair, .. }
            | ContactError::NotOnBoundary { pair, .. }
            | ContactError::NormalIntoBody { pair, .. }
            | ContactError::Immovable { pair } => Some(*pair),
            _ => None,
        }
    }
}
