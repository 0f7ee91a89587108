//! Plane vectors `[x, y]`: the few operations the contact geometry
//! (obstacles, segments, mortar integrals) is written with.

use super::ContactError;

/// The length below which the sum of two unit normals is taken to cancel:
/// the chain folds back on itself (a corner within `1e-8` rad of 180
/// degrees, since the sum's length is `2 cos(theta / 2)`), and no average
/// direction exists. Node-to-segment corners and mortar nodal normals use
/// the same value.
pub(crate) const CANCELLED_NORMALS: f64 = 1e-8;

/// A unit vector along `v`, or an error if it is zero or not finite.
pub(crate) fn unit(v: [f64; 2], what: &'static str) -> Result<[f64; 2], ContactError> {
    if !v.iter().all(|c| c.is_finite()) {
        return Err(ContactError::NonFinite { what });
    }
    let length = norm(v);
    if length == 0.0 || !length.is_finite() {
        return Err(ContactError::ZeroNormal { what });
    }
    Ok([v[0] / length, v[1] / length])
}

/// `a . b`.
pub(crate) fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// `a - b`.
pub(crate) fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// `|a|`, without overflow for large components.
pub(crate) fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}

/// `a x b` (the z component).
pub(crate) fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
