//! Consistent nodal loads: body forces and edge tractions.
//!
//! A distributed load is turned into the nodal forces that do the same
//! virtual work on every interpolated displacement:
//!
//! ```text
//! f_a = t  integral over the body of  N_a b dA             (body force b, force / volume)
//! f_a = t  integral along the edge of  N_a t_s ds          (traction t_s, force / area)
//! ```
//!
//! The area integral uses the element kind's quadrature (2x2 Gauss for Q4,
//! see [`ElementKind::quadrature`]); the edge integral uses the
//! three-point rule along a quadratic edge and the two-point rule on each
//! straight segment, exact for tractions up to quadratic in
//! the arc length (so a constant traction `t_s` on a segment of length `L`
//! gives `t t_s L / 2` at each end, and Timoshenko's parabolic shear is
//! integrated exactly).

use super::AssemblyError;
use crate::element::{
    jacobian_determinant, shape_functions, ElementKind, GAUSS_2X2, GAUSS_LINE_2, GAUSS_LINE_3,
    MAX_NODES,
};
use crate::material::Material;
use crate::mesh::{Element, Mesh};

fn check_load_len(mesh: &Mesh, load: &[f64]) -> Result<(), AssemblyError> {
    let expected = 2 * mesh.node_count();
    if load.len() != expected {
        return Err(AssemblyError::SizeMismatch {
            what: "load vector",
            expected,
            found: load.len(),
        });
    }
    Ok(())
}

/// Add the consistent nodal forces of a uniform body force (force per unit
/// volume, e.g. `rho g`) into `load`, which holds the body's own DOFs
/// (length `2 * mesh.node_count()`, node `i` at `2i`, `2i + 1`).
///
/// The forces sum to `body_force` times the body's volume `t A`.
///
/// # Errors
/// [`AssemblyError::SizeMismatch`] for a load vector of the wrong length,
/// [`AssemblyError::NonFinite`] for a non-finite body force. `load` is left
/// untouched on error.
pub fn add_body_force(
    mesh: &Mesh,
    material: &Material,
    body_force: [f64; 2],
    load: &mut [f64],
) -> Result<(), AssemblyError> {
    check_load_len(mesh, load)?;
    if body_force.iter().any(|v| !v.is_finite()) {
        return Err(AssemblyError::NonFinite { what: "body force" });
    }
    let t = material.thickness();
    for conn in mesh.elements() {
        if conn.kind() != ElementKind::Quadrilateral4 {
            add_element_body_force(mesh, conn, t, body_force, load);
            continue;
        }
        let coords: [[f64; 2]; 4] = std::array::from_fn(|a| mesh.nodes()[conn[a]]);
        for &([xi, eta], w) in &GAUSS_2X2 {
            let f = t * w * jacobian_determinant(&coords, xi, eta);
            let n = shape_functions(xi, eta);
            for a in 0..4 {
                load[2 * conn[a]] += f * n[a] * body_force[0];
                load[2 * conn[a] + 1] += f * n[a] * body_force[1];
            }
        }
    }
    Ok(())
}

/// The body force on one element of a kind other than Q4, by the kind's
/// quadrature.
fn add_element_body_force(
    mesh: &Mesh,
    element: &Element,
    thickness: f64,
    body_force: [f64; 2],
    load: &mut [f64],
) {
    let kind = element.kind();
    let mut coords = [[0.0; 2]; MAX_NODES];
    for (c, &n) in coords.iter_mut().zip(element) {
        *c = mesh.nodes()[n];
    }
    let coords = &coords[..kind.node_count()];
    for &([xi, eta], w) in kind.quadrature() {
        let f = thickness * w * kind.jacobian_determinant(coords, xi, eta);
        let n = kind.shape_functions(xi, eta);
        for (a, &node) in element.nodes().iter().enumerate() {
            load[2 * node] += f * n[a] * body_force[0];
            load[2 * node + 1] += f * n[a] * body_force[1];
        }
    }
}

/// The consistent nodal forces on the quadratic edge `a-m-b` (ends `a`,
/// `b`, middle `m`) of a traction that depends on the position and the
/// outward unit normal (to the right of `a -> b`), by the three-point Gauss
/// rule along the curved edge `x(s) = N_a(s) x_a + N_m(s) x_m + N_b(s) x_b`
/// with `N_a = s (s - 1) / 2`, `N_m = 1 - s^2`, `N_b = s (s + 1) / 2`:
/// `(a, m, b)` and their forces. A traction polynomial of degree up to
/// three along a straight edge is integrated exactly.
pub(crate) fn quadratic_edge_forces(
    nodes: &[[f64; 2]],
    [a, m, b]: [usize; 3],
    thickness: f64,
    traction: &dyn Fn([f64; 2], [f64; 2]) -> [f64; 2],
) -> Result<[[f64; 2]; 3], AssemblyError> {
    let (p, q, r) = (nodes[a], nodes[m], nodes[b]);
    let mut f = [[0.0; 2]; 3];
    for &(s, w) in &GAUSS_LINE_3 {
        let n = [0.5 * s * (s - 1.0), 1.0 - s * s, 0.5 * s * (s + 1.0)];
        let dn = [s - 0.5, -2.0 * s, s + 0.5];
        let x = [
            n[0] * p[0] + n[1] * q[0] + n[2] * r[0],
            n[0] * p[1] + n[1] * q[1] + n[2] * r[1],
        ];
        let tangent = [
            dn[0] * p[0] + dn[1] * q[0] + dn[2] * r[0],
            dn[0] * p[1] + dn[1] * q[1] + dn[2] * r[1],
        ];
        let jacobian = tangent[0].hypot(tangent[1]);
        let normal = [tangent[1] / jacobian, -tangent[0] / jacobian];
        let ts = traction(x, normal);
        if ts.iter().any(|v| !v.is_finite()) {
            return Err(AssemblyError::NonFinite { what: "traction" });
        }
        for (fk, nk) in f.iter_mut().zip(n) {
            for c in 0..2 {
                fk[c] += thickness * w * jacobian * nk * ts[c];
            }
        }
    }
    Ok(f)
}

/// Add the consistent nodal forces of a uniform traction (force per unit
/// area of the boundary surface; multiplied by the thickness here) acting on
/// the chain of boundary nodes `edge_nodes` into `load` (body-local DOFs,
/// length `2 * mesh.node_count()`).
///
/// Each consecutive pair of `edge_nodes` must be a boundary edge of the mesh
/// (in either direction), e.g. the output of
/// [`Mesh::edge_nodes`](crate::mesh::Mesh::edge_nodes). The forces sum to
/// `traction` times `t` times the chain's length. On a quadratic mesh the
/// chain may list the ends of the edges only, or the middle nodes too
/// (`a, m, b, ...`); the middle nodes get their share either way, and the
/// edges are integrated as the curves their three nodes define.
///
/// ```
/// use contact2d::assembly::add_edge_traction;
/// use contact2d::material::{Isotropic, Material};
/// use contact2d::mesh::{Edge, Mesh};
/// # fn main() -> Result<(), contact2d::Error> {
/// let mesh = Mesh::rectangle([0.0, 0.0], [2.0, 1.0], 4, 2)?;
/// let parameters = Isotropic { youngs_modulus: 1.0, poissons_ratio: 0.3, density: 1.0 };
/// let mat = Material::plane_stress(parameters, 0.1)?;
/// let mut load = vec![0.0; 2 * mesh.node_count()];
/// add_edge_traction(&mesh, &mat, &mesh.edge_nodes(Edge::Top)?, [0.0, -5.0], &mut load)?;
/// let total: f64 = load.iter().skip(1).step_by(2).sum();
/// assert!((total + 5.0 * 0.1 * 2.0).abs() < 1e-14);
/// # Ok(()) }
/// ```
///
/// # Errors
/// [`AssemblyError::SizeMismatch`] for a load vector of the wrong length,
/// [`AssemblyError::NonFinite`] for a non-finite traction,
/// [`AssemblyError::EdgeTooShort`] for fewer than two nodes,
/// [`AssemblyError::UnknownNode`] for a node that does not exist,
/// [`AssemblyError::NotABoundaryEdge`] for a pair that is not a boundary
/// edge. `load` is left untouched on error.
pub fn add_edge_traction(
    mesh: &Mesh,
    material: &Material,
    edge_nodes: &[usize],
    traction: [f64; 2],
    load: &mut [f64],
) -> Result<(), AssemblyError> {
    if traction.iter().any(|v| !v.is_finite()) {
        return Err(AssemblyError::NonFinite { what: "traction" });
    }
    add_edge_traction_field(mesh, material, edge_nodes, |_| traction, load)
}

/// As [`add_edge_traction`], with a traction that varies along the edge:
/// `traction(x)` is evaluated at the two Gauss points of each segment, so a
/// traction up to quadratic along each segment is integrated exactly.
///
/// # Errors
/// As [`add_edge_traction`]; [`AssemblyError::NonFinite`] if `traction`
/// returns a non-finite value. `load` is left untouched on error.
pub fn add_edge_traction_field(
    mesh: &Mesh,
    material: &Material,
    edge_nodes: &[usize],
    traction: impl Fn([f64; 2]) -> [f64; 2],
    load: &mut [f64],
) -> Result<(), AssemblyError> {
    check_load_len(mesh, load)?;
    if edge_nodes.len() < 2 {
        return Err(AssemblyError::EdgeTooShort {
            found: edge_nodes.len(),
        });
    }
    if let Some(&node) = edge_nodes.iter().find(|&&n| n >= mesh.node_count()) {
        return Err(AssemblyError::UnknownNode {
            body: 0,
            node,
            node_count: mesh.node_count(),
        });
    }
    let mut boundary: Vec<[usize; 2]> = mesh
        .boundary_edges()
        .into_iter()
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect();
    boundary.sort_unstable();
    // Compute everything first so that `load` is untouched on error.
    let t = material.thickness();
    let mut forces = Vec::with_capacity(edge_nodes.len() - 1);
    let mut quadratic = Vec::new();
    let mut k = 0;
    while k + 1 < edge_nodes.len() {
        let (a, b) = (edge_nodes[k], edge_nodes[k + 1]);
        k += 1;
        let is_edge = |a: usize, b: usize| boundary.binary_search(&[a.min(b), a.max(b)]).is_ok();
        // A chain listing middle nodes: `a, m, b` with `a-b` an edge whose
        // middle is `m`.
        let (b, middle) = match edge_nodes.get(k + 1) {
            Some(&c) if !is_edge(a, b) && is_edge(a, c) && mesh.edge_middle(a, c) == Some(b) => {
                k += 1;
                (c, Some(b))
            }
            _ => (b, mesh.edge_middle(a, b)),
        };
        if !is_edge(a, b) {
            return Err(AssemblyError::NotABoundaryEdge {
                first: a,
                second: b,
            });
        }
        if let Some(m) = middle {
            let f = quadratic_edge_forces(mesh.nodes(), [a, m, b], t, &|x, _| traction(x))?;
            quadratic.push(([a, m, b], f));
            continue;
        }
        let (p, q) = (mesh.nodes()[a], mesh.nodes()[b]);
        let half_length = 0.5 * ((q[0] - p[0]).hypot(q[1] - p[1]));
        let mut fa = [0.0; 2];
        let mut fb = [0.0; 2];
        for &(s, w) in &GAUSS_LINE_2 {
            let (na, nb) = (0.5 * (1.0 - s), 0.5 * (1.0 + s));
            let x = [na * p[0] + nb * q[0], na * p[1] + nb * q[1]];
            let ts = traction(x);
            if ts.iter().any(|v| !v.is_finite()) {
                return Err(AssemblyError::NonFinite { what: "traction" });
            }
            let f = t * w * half_length;
            for c in 0..2 {
                fa[c] += f * na * ts[c];
                fb[c] += f * nb * ts[c];
            }
        }
        forces.push((a, fa, b, fb));
    }
    for (a, fa, b, fb) in forces {
        for c in 0..2 {
            load[2 * a + c] += fa[c];
            load[2 * b + c] += fb[c];
        }
    }
    for (nodes, f) in quadratic {
        for (n, fk) in nodes.into_iter().zip(f) {
            for c in 0..2 {
                load[2 * n + c] += fk[c];
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::Isotropic;
    use crate::mesh::Edge;

    fn setup() -> (Mesh, Material) {
        let mesh = Mesh::mapped(
            3,
            2,
            |s| [2.0 * s, 0.2 * s * s],
            |s| [2.0 * s, 1.0 + 0.1 * s],
        )
        .unwrap();
        (
            mesh,
            Material::plane_stress(
                Isotropic {
                    youngs_modulus: 1.0,
                    poissons_ratio: 0.3,
                    density: 1.0,
                },
                0.5,
            )
            .unwrap(),
        )
    }

    #[test]
    fn quadratic_edges_share_tractions_and_pressures_exactly() {
        // A straight edge: 1/6, 2/3, 1/6 of the resultant t L ts.
        let straight = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        let f = quadratic_edge_forces(&straight, [0, 1, 2], 0.5, &|_, _| [0.0, -3.0]).unwrap();
        for (fk, share) in f.iter().zip([1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0]) {
            assert!((fk[1] + 3.0 * share).abs() < 1e-15 && fk[0] == 0.0, "{f:?}");
        }
        // A curved edge under a pressure p: the resultant is -p t times the
        // chord turned to the right, whatever the curve.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let arc = [[1.0, 0.0], [h, h], [0.0, 1.0]];
        let (p, t) = (2.0, 0.5);
        let f = quadratic_edge_forces(&arc, [0, 1, 2], t, &|_, n| [-p * n[0], -p * n[1]]).unwrap();
        for c in 0..2 {
            let total: f64 = f.iter().map(|fk| fk[c]).sum();
            assert!((total + p * t).abs() < 1e-14, "{f:?}");
        }
        assert!(matches!(
            quadratic_edge_forces(&arc, [0, 1, 2], t, &|_, _| [f64::NAN, 0.0]),
            Err(AssemblyError::NonFinite { .. })
        ));
    }

    #[test]
    fn body_force_sums_to_weight() {
        let (mesh, mat) = setup();
        let mut load = vec![0.0; 2 * mesh.node_count()];
        add_body_force(&mesh, &mat, [1.0, -2.0], &mut load).unwrap();
        let area: f64 = mesh
            .elements()
            .iter()
            .map(|c| {
                let p: Vec<[f64; 2]> = c.nodes().iter().map(|&n| mesh.nodes()[n]).collect();
                // shoelace
                0.5 * (0..4)
                    .map(|a| p[a][0] * p[(a + 1) % 4][1] - p[(a + 1) % 4][0] * p[a][1])
                    .sum::<f64>()
            })
            .sum();
        let fx: f64 = load.iter().step_by(2).sum();
        let fy: f64 = load.iter().skip(1).step_by(2).sum();
        assert!((fx - 0.5 * area).abs() < 1e-14 && (fy + 1.0 * area).abs() < 1e-14);
    }

    #[test]
    fn linear_traction_is_integrated_exactly() {
        let (mesh, mat) = setup();
        let left = mesh.edge_nodes(Edge::Left).unwrap();
        let mut load = vec![0.0; 2 * mesh.node_count()];
        add_edge_traction_field(&mesh, &mat, &left, |x| [x[1], 0.0], &mut load).unwrap();
        // Left edge is x = 0, y in [0, 1]: total t * 1/2, moment about 0: t * 1/3
        let total: f64 = left.iter().map(|&n| load[2 * n]).sum();
        let moment: f64 = left.iter().map(|&n| load[2 * n] * mesh.nodes()[n][1]).sum();
        assert!((total - 0.25).abs() < 1e-15);
        assert!((moment - 0.5 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn invalid_loads_are_errors() {
        let (mesh, mat) = setup();
        let n = 2 * mesh.node_count();
        let mut short = vec![0.0; n - 1];
        assert!(matches!(
            add_body_force(&mesh, &mat, [0.0, 1.0], &mut short),
            Err(AssemblyError::SizeMismatch { .. })
        ));
        let mut load = vec![0.0; n];
        assert!(matches!(
            add_body_force(&mesh, &mat, [f64::NAN, 1.0], &mut load),
            Err(AssemblyError::NonFinite { .. })
        ));
        assert!(matches!(
            add_edge_traction(&mesh, &mat, &[0], [1.0, 0.0], &mut load),
            Err(AssemblyError::EdgeTooShort { found: 1 })
        ));
        assert!(matches!(
            add_edge_traction(&mesh, &mat, &[0, 99], [1.0, 0.0], &mut load),
            Err(AssemblyError::UnknownNode { node: 99, .. })
        ));
        // 0 -> 5 is a diagonal, 4 -> 5 an interior edge
        assert!(matches!(
            add_edge_traction(&mesh, &mat, &[0, 5], [1.0, 0.0], &mut load),
            Err(AssemblyError::NotABoundaryEdge {
                first: 0,
                second: 5
            })
        ));
        assert!(matches!(
            add_edge_traction(&mesh, &mat, &[1, 0, 4, 5], [1.0, 0.0], &mut load),
            Err(AssemblyError::NotABoundaryEdge {
                first: 4,
                second: 5
            })
        ));
        assert!(matches!(
            add_edge_traction(&mesh, &mat, &[0, 1], [f64::INFINITY, 0.0], &mut load),
            Err(AssemblyError::NonFinite { .. })
        ));
        assert!(matches!(
            add_edge_traction_field(&mesh, &mat, &[0, 1], |_| [f64::NAN, 0.0], &mut load),
            Err(AssemblyError::NonFinite { .. })
        ));
        assert!(load.iter().all(|&v| v == 0.0));
    }
}
