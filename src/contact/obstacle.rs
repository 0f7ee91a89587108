//! Rigid obstacles: a half-plane, or a polyline of segments.

use super::vector::{dot, norm, sub, unit};
use super::ContactError;

/// A rigid, fixed obstacle that nodes of a body can touch.
///
/// The obstacle plays the role of body 2 in `docs/theory.md` (section 2): its outward
/// normal at the closest point is the pair's normal `n`, and the gap is
/// `n . (x - p)` for a node at `x` whose closest obstacle point is `p`
/// (positive outside the obstacle, negative inside).
///
/// The variants can be read by matching (with `..`, as they are
/// `#[non_exhaustive]`) but not built outside the crate: only the checked
/// constructors [`Obstacle::half_plane`], [`Obstacle::floor`] and
/// [`Obstacle::polyline`] make one, so every obstacle has a unit normal or
/// at least two distinct points. (The contact set checks them again with
/// [`Obstacle::validate`] where it takes them.)
///
/// ```compile_fail
/// use contact2d::contact::Obstacle;
/// // A half-plane with a zero normal cannot be written down directly.
/// let floor = Obstacle::HalfPlane { point: [0.0, 0.0], normal: [0.0, 0.0] };
/// ```
///
/// ```
/// use contact2d::contact::Obstacle;
/// let floor = Obstacle::floor(0.5).unwrap();
/// let Obstacle::HalfPlane { point, normal, .. } = floor else { unreachable!() };
/// assert_eq!((point, normal), ([0.0, 0.5], [0.0, 1.0]));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum Obstacle {
    /// The half-plane `{x : n . (x - point) <= 0}` with outward unit normal `n`.
    #[non_exhaustive]
    HalfPlane {
        /// A point on the boundary line.
        point: [f64; 2],
        /// The outward unit normal (pointing out of the obstacle, towards
        /// the bodies).
        normal: [f64; 2],
    },
    /// A chain of straight segments through `points`; the outward normal of
    /// the segment from `p_k` to `p_k+1` is its direction turned by +90
    /// degrees (counter-clockwise), so a floor is drawn from left to right.
    /// Beyond its end points the first and last segments are extended as
    /// straight lines.
    #[non_exhaustive]
    Polyline {
        /// The vertices, at least two, consecutive ones distinct.
        points: Vec<[f64; 2]>,
    },
}

/// The closest feature of an obstacle to a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// Signed normal distance (positive outside).
    pub gap: f64,
    /// Outward unit normal at the closest point.
    pub normal: [f64; 2],
}

fn check_point(what: &'static str, p: [f64; 2]) -> Result<(), ContactError> {
    if p.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(ContactError::NonFinite { what })
    }
}

impl Obstacle {
    /// The half-plane bounded by the line through `point`, with the given
    /// outward normal (normalised here; it must be finite and non-zero).
    pub fn half_plane(point: [f64; 2], outward_normal: [f64; 2]) -> Result<Obstacle, ContactError> {
        check_point("obstacle point", point)?;
        let normal = unit(outward_normal, "obstacle normal")?;
        Ok(Obstacle::HalfPlane { point, normal })
    }

    /// A rigid floor: the half-plane below the line `y = height`, outward
    /// normal `+y`.
    pub fn floor(height: f64) -> Result<Obstacle, ContactError> {
        Obstacle::half_plane([0.0, height], [0.0, 1.0])
    }

    /// A polyline obstacle (see [`Obstacle::Polyline`] for the orientation).
    pub fn polyline(points: Vec<[f64; 2]>) -> Result<Obstacle, ContactError> {
        check_polyline(&points)?;
        Ok(Obstacle::Polyline { points })
    }

    /// Check the obstacle as its constructors do: a finite point and a
    /// finite unit normal (within round-off) for a half-plane; at least two
    /// finite points, consecutive ones distinct, for a polyline.
    pub fn validate(&self) -> Result<(), ContactError> {
        match self {
            Obstacle::HalfPlane { point, normal } => {
                check_point("obstacle point", *point)?;
                let unit_normal = unit(*normal, "obstacle normal")?;
                // The gap is `n . (x - point)`: a normal that is not of unit
                // length scales every gap.
                if (norm(*normal) - 1.0).abs() > 1e-12 {
                    return Err(ContactError::NotUnit {
                        what: "obstacle normal",
                        length: norm(*normal),
                        unit: unit_normal,
                    });
                }
                Ok(())
            }
            Obstacle::Polyline { points } => check_polyline(points),
        }
    }

    /// The gap and outward normal for a point at `x`.
    ///
    /// For a polyline, the closest segment is chosen; where the closest
    /// point is a vertex shared by two segments, the normal is the
    /// direction from the vertex to `x` when `x` lies outside both
    /// segments' lines (a convex corner seen from outside), and the
    /// normalised sum of the two segment normals otherwise.
    pub fn project(&self, x: [f64; 2]) -> Projection {
        match self {
            Obstacle::HalfPlane { point, normal } => Projection {
                gap: dot(*normal, sub(x, *point)),
                normal: *normal,
            },
            Obstacle::Polyline { points } => project_polyline(points, x),
        }
    }
}

fn check_polyline(points: &[[f64; 2]]) -> Result<(), ContactError> {
    if points.len() < 2 {
        return Err(ContactError::DegeneratePolyline {
            reason: "a polyline needs at least two points",
        });
    }
    for p in points {
        check_point("polyline point", *p)?;
    }
    let scale = points
        .iter()
        .flat_map(|p| p.iter())
        .fold(0.0_f64, |m, c| m.max(c.abs()));
    for w in points.windows(2) {
        let length = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
        // The projection divides by the squared length of a segment: it
        // must be finite, or the gap is NaN (a segment from
        // (-1.8e308, 1.8e308) to (1.8e308, 1.8e308)).
        if !length.is_finite() {
            return Err(ContactError::DegeneratePolyline {
                reason: "a polyline segment is so long (beyond about 1e154) that its \
                         squared length overflows: coordinates far out of scale?",
            });
        }
        if length <= 1e-14 * scale {
            return Err(ContactError::DegeneratePolyline {
                reason: "two consecutive polyline points coincide",
            });
        }
    }
    Ok(())
}

fn project_polyline(points: &[[f64; 2]], x: [f64; 2]) -> Projection {
    let segments = points.len() - 1;
    let mut best = (f64::INFINITY, 0usize, 0.0f64);
    for k in 0..segments {
        let (a, b) = (points[k], points[k + 1]);
        let d = sub(b, a);
        let mut s = dot(sub(x, a), d) / dot(d, d);
        // The end segments extend beyond the polyline's end points.
        let lower = if k == 0 { f64::NEG_INFINITY } else { 0.0 };
        let upper = if k + 1 == segments {
            f64::INFINITY
        } else {
            1.0
        };
        s = s.clamp(lower, upper);
        let p = [a[0] + s * d[0], a[1] + s * d[1]];
        let distance = norm(sub(x, p));
        if distance < best.0 {
            best = (distance, k, s);
        }
    }
    let (_, k, s) = best;
    let n_k = segment_normal(points, k);
    let interior = (k == 0 || s > 0.0) && (k + 1 == segments || s < 1.0);
    if interior {
        return Projection {
            gap: dot(n_k, sub(x, points[k])),
            normal: n_k,
        };
    }
    // The closest point is the vertex shared by segments (j - 1, j).
    let j = if s <= 0.0 { k } else { k + 1 };
    let vertex = points[j];
    let (n_prev, n_next) = (segment_normal(points, j - 1), segment_normal(points, j));
    let offset = sub(x, vertex);
    let outside_both = dot(n_prev, offset) > 0.0 && dot(n_next, offset) > 0.0;
    let distance = norm(offset);
    let normal = if outside_both && distance > 0.0 {
        [offset[0] / distance, offset[1] / distance]
    } else {
        let sum = [n_prev[0] + n_next[0], n_prev[1] + n_next[1]];
        let length = norm(sum);
        if length > 0.0 {
            [sum[0] / length, sum[1] / length]
        } else {
            n_next
        }
    };
    Projection {
        gap: dot(normal, offset),
        normal,
    }
}

fn segment_normal(points: &[[f64; 2]], k: usize) -> [f64; 2] {
    let d = sub(points[k + 1], points[k]);
    let length = norm(d);
    [-d[1] / length, d[0] / length]
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Found by the long fuzz run: a NaN gap from a segment whose squared
    /// length overflows.
    #[test]
    fn overflowing_segment_is_refused() {
        let big = f64::MAX;
        let e = Obstacle::polyline(vec![[big, big], [-big, big]]).unwrap_err();
        assert!(e.to_string().contains("overflows"), "{e}");
        let e = Obstacle::polyline(vec![[0.0, 0.0], [1e155, 0.0]]).unwrap_err();
        assert!(matches!(e, ContactError::DegeneratePolyline { .. }), "{e}");
        // Long but representable: accepted, finite gaps.
        let ok = Obstacle::polyline(vec![[-1e150, 0.0], [1e150, 0.0]]).unwrap();
        assert!(ok.project([0.0, 2.0]).gap.is_finite());
    }

    #[test]
    fn half_plane_gap_and_normal() {
        let floor = Obstacle::floor(0.5).unwrap();
        let p = floor.project([3.0, 0.75]);
        assert_relative_eq!(p.gap, 0.25);
        assert_eq!(p.normal, [0.0, 1.0]);
        let tilted = Obstacle::half_plane([0.0, 0.0], [1.0, 1.0]).unwrap();
        let p = tilted.project([1.0, 0.0]);
        assert_relative_eq!(p.gap, 0.5_f64.sqrt(), max_relative = 1e-15);
    }

    #[test]
    fn polyline_segments_vertices_and_extensions() {
        // A V-shaped valley: down from (-1, 1) to (0, 0), up to (1, 1).
        let valley = Obstacle::polyline(vec![[-1.0, 1.0], [0.0, 0.0], [1.0, 1.0]]).unwrap();
        let s = 0.5_f64.sqrt();
        // Above the right flank.
        let p = valley.project([0.5, 1.0]);
        assert_relative_eq!(p.normal[0], -s, max_relative = 1e-14);
        assert_relative_eq!(p.normal[1], s, max_relative = 1e-14);
        assert_relative_eq!(p.gap, 0.5 * s, max_relative = 1e-14);
        // Straight above the concave vertex the flanks are nearer than the
        // vertex (0.3 / sqrt 2 < 0.3): the left flank, chosen first.
        let p = valley.project([0.0, 0.3]);
        assert_relative_eq!(p.normal[0], s, max_relative = 1e-14);
        assert_relative_eq!(p.gap, 0.3 * s, max_relative = 1e-14);
        // Below the vertex (penetrating) the vertex is nearest and inside
        // both flanks: the bisector of their normals, pointing up.
        let p = valley.project([0.0, -0.3]);
        assert_relative_eq!(p.normal[1], 1.0, max_relative = 1e-14);
        assert!(p.normal[0].abs() < 1e-15);
        assert_relative_eq!(p.gap, -0.3, max_relative = 1e-14);
        // Beyond the last point, the last segment's line is used.
        let p = valley.project([2.0, 3.0]);
        assert_relative_eq!(p.gap, s, max_relative = 1e-14);

        // A ridge (convex corner) seen from above-right of its apex.
        let ridge = Obstacle::polyline(vec![[-1.0, -1.0], [0.0, 0.0], [1.0, -1.0]]).unwrap();
        let p = ridge.project([0.1, 0.5]);
        let d = (0.1_f64.powi(2) + 0.25).sqrt();
        assert_relative_eq!(p.gap, d, max_relative = 1e-14);
        assert_relative_eq!(p.normal[0], 0.1 / d, max_relative = 1e-14);
    }

    #[test]
    fn invalid_obstacles() {
        assert!(Obstacle::half_plane([0.0, 0.0], [0.0, 0.0]).is_err());
        assert!(Obstacle::half_plane([f64::NAN, 0.0], [0.0, 1.0]).is_err());
        assert!(Obstacle::polyline(vec![[0.0, 0.0]]).is_err());
        assert!(Obstacle::polyline(vec![[0.0, 0.0], [0.0, 0.0]]).is_err());
        assert!(Obstacle::floor(f64::INFINITY).is_err());
    }
}
