//! Surfaces that face each other: the build's check that the two surfaces
//! of every surface contact can touch. Where they overlap (slave nodes
//! whose projection falls on a master segment), a correct pair of surfaces
//! has the slave nodes in front of the master surface, or inside the master
//! body (initial penetration, `penetration.rs`), with outward normals
//! against each other. Two arrangements can never touch and are refused
//! with what is likely meant: surfaces whose outward normals point the
//! same way (the top of the upper block against the top of the lower), and
//! surfaces back to back (the top of the upper block against the bottom
//! of the lower: each lies behind the other, outside its body).

use super::penetration::{coordinate_magnitude, round_off_depth, BodyOutline};
use super::{Body, PairRequest};
use crate::assembly::DofMap;
use crate::contact::{ContactError, ContactSet, Segment, SegmentKind, Surface};
use crate::mesh::Edge;

/// Where one slave node lies against the master surface.
struct Overlap {
    /// The slave node's outward normal (mean of its segments').
    slave_normal: [f64; 2],
    /// The normal of the master segment it projects onto.
    master_normal: [f64; 2],
    /// Its signed distance from that segment along the master normal.
    distance: f64,
    position: [f64; 2],
}

/// Check every surface contact of the set (after its first update, on the
/// initial displacement over all DOFs); the error is request `request`'s,
/// as the builder numbers them.
pub(super) fn check_facing(
    bodies: &[Body],
    contact: &ContactSet,
    requests: &[PairRequest],
    request_of_pair: &[usize],
    dof_map: &DofMap,
    displacement: &[f64],
) -> Result<(), (usize, ContactError)> {
    for surface in 0..contact.surface_count() {
        let (pairing, first_pair) = contact.surface_pairing(surface);
        let (slave_x, master_x) = contact.surface_positions(surface);
        let overlaps = overlaps(slave_x, master_x, pairing.master_kind);
        if overlaps.is_empty() {
            continue;
        }
        let request = request_of_pair[first_pair];
        // Surface pairs come from surface requests only.
        let PairRequest::Surface { slave, master, .. } = &requests[request] else {
            continue;
        };
        let (slave_body, master_body) = (&bodies[pairing.slave_body], &bodies[pairing.master_body]);
        // Behind by more than the coordinates' round-off (`penetration.rs`).
        let round_off = round_off_depth(
            slave_body
                .mesh()
                .characteristic_length()
                .min(master_body.mesh().characteristic_length()),
            coordinate_magnitude(slave_body).max(coordinate_magnitude(master_body)),
        );
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        let mean = |f: &dyn Fn(&Overlap) -> [f64; 2]| {
            let sum = overlaps.iter().fold([0.0, 0.0], |s, o| {
                let v = f(o);
                [s[0] + v[0], s[1] + v[1]]
            });
            let length = sum[0].hypot(sum[1]).max(f64::MIN_POSITIVE);
            [sum[0] / length, sum[1] / length]
        };
        if overlaps
            .iter()
            .all(|o| dot(o.slave_normal, o.master_normal) > 0.0)
        {
            return Err((
                request,
                ContactError::SurfacesFaceSameWay {
                    slave_body: pairing.slave_body,
                    master_body: pairing.master_body,
                    slave_normal: mean(&|o| o.slave_normal),
                    master_normal: mean(&|o| o.master_normal),
                    hint: other_sides(slave, master),
                },
            ));
        }
        let behind = |o: &Overlap| o.distance < -round_off;
        if overlaps.iter().all(behind) {
            let outline = BodyOutline::new(
                &bodies[pairing.master_body],
                pairing.master_body,
                dof_map,
                displacement,
            );
            if overlaps.iter().all(|o| !outline.contains(o.position)) {
                let distance = overlaps
                    .iter()
                    .map(|o| -o.distance)
                    .fold(f64::INFINITY, f64::min);
                return Err((
                    request,
                    ContactError::SurfacesBackToBack {
                        slave_body: pairing.slave_body,
                        master_body: pairing.master_body,
                        distance,
                        hint: other_sides(slave, master),
                    },
                ));
            }
        }
    }
    Ok(())
}

/// The slave nodes whose orthogonal projection falls on a master segment
/// (straight or curved, of `master_kind`), each against the nearest such
/// segment. Chains are counterclockwise about their bodies (the body on the
/// left of each segment), so a segment's outward normal is its direction
/// turned by -90 degrees; a slave node's normal is the mean of those of
/// the chords to its neighbours (the middle nodes of a quadratic chain
/// included).
fn overlaps(slave_x: &[[f64; 2]], master_x: &[[f64; 2]], master_kind: SegmentKind) -> Vec<Overlap> {
    let outward = |a: [f64; 2], b: [f64; 2]| {
        let d = [b[0] - a[0], b[1] - a[1]];
        let length = d[0].hypot(d[1]);
        (length > 0.0).then(|| [d[1] / length, -d[0] / length])
    };
    let mut found = Vec::new();
    for (i, &x) in slave_x.iter().enumerate() {
        let mut sum = [0.0, 0.0];
        if i > 0 {
            if let Some(n) = outward(slave_x[i - 1], x) {
                sum = [sum[0] + n[0], sum[1] + n[1]];
            }
        }
        if i + 1 < slave_x.len() {
            if let Some(n) = outward(x, slave_x[i + 1]) {
                sum = [sum[0] + n[0], sum[1] + n[1]];
            }
        }
        let length = sum[0].hypot(sum[1]);
        if length == 0.0 {
            continue;
        }
        let slave_normal = [sum[0] / length, sum[1] / length];
        let mut best: Option<Overlap> = None;
        for k in 0..master_kind.segment_count(master_x.len()) {
            let segment = Segment::of_chain(master_x, master_kind, k);
            let [a, b] = segment.ends();
            if outward(a, b).is_none() {
                continue;
            }
            let projection = segment.project(x);
            if !(0.0..=1.0).contains(&projection.raw) {
                continue;
            }
            let master_normal = segment.normal(projection.xi);
            // A straight segment's distance from its first node, as its
            // normal is the same everywhere.
            let q = match master_kind {
                SegmentKind::Straight => a,
                SegmentKind::Curved => segment.point(projection.xi),
            };
            let distance = (x[0] - q[0]) * master_normal[0] + (x[1] - q[1]) * master_normal[1];
            if best
                .as_ref()
                .is_none_or(|o| distance.abs() < o.distance.abs())
            {
                best = Some(Overlap {
                    slave_normal,
                    master_normal,
                    distance,
                    position: x,
                });
            }
        }
        found.extend(best);
    }
    found
}

/// The hint of a wrong-surface error: the other side of a surface given by
/// an edge of a structured mesh, for each of the two.
fn other_sides(slave: &Surface, master: &Surface) -> String {
    let opposite = |edge: Edge| match edge {
        Edge::Bottom => Edge::Top,
        Edge::Top => Edge::Bottom,
        Edge::Left => Edge::Right,
        Edge::Right => Edge::Left,
    };
    let mut hints = Vec::new();
    for (role, surface) in [("slave", slave), ("master", master)] {
        if let Some(edge) = surface.structured_edge() {
            hints.push(format!(
                "the {role} {} may be meant as Surface::edge({}, Edge::{:?})",
                surface.describe(),
                surface.body().index(),
                opposite(edge)
            ));
        }
    }
    if hints.is_empty() {
        format!(
            ": check that the slave ({}) and master ({}) surfaces are the sides of their \
             bodies that meet",
            slave.describe(),
            master.describe()
        )
    } else {
        format!(": {}", hints.join(", and "))
    }
}
