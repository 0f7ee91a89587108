//! Hertz contact of a plane-strain cylinder, static: the meshes, the
//! problems and the evaluation of the contact pressure, shared by
//! `examples/hertz.rs` and `tests/dynamics/hertz.rs` (which includes this
//! file by path, so that the test checks the example's model).
//!
//! The cylinder (radius `R`, centre `(0, R)`) is modelled by the lower half
//! of its right half, `0 <= x <= 0.8 R`, `y <= R`: the arc at the bottom, a
//! flat top at the height of the centre carrying a uniform pressure (half
//! the load `P` per unit length), `x = 0` a symmetry line. The body is 16 a
//! wide and 20 a tall for Hertz's half-width `a = 0.05 R`: its difference
//! from a half-space (the truncation error of a smaller body, of order
//! `(a / L)^2`) is well below the mesh error. Both directions have uniform
//! elements of side `h = a / n` up to 1.25 a from the first contact point,
//! then sizes growing by a ratio of 1.1 per element.
//!
//! Hertz (plane strain, `E*` the combined modulus,
//! `1 / E* = (1 - nu1^2) / E1 + (1 - nu2^2) / E2`):
//! `a = sqrt(4 P R / (pi E*))`, `p0 = 2 P / (pi a)`,
//! `p(x) = p0 sqrt(1 - x^2 / a^2)`.

use std::time::Instant;

use contact2d::prelude::*;
use contact2d::problem::DynamicContactProblemBuilder;

/// Cylinder radius (m).
pub const R: f64 = 1.0;
/// Young's modulus of both bodies (Pa).
pub const E: f64 = 1.0;
/// Poisson's ratio of both bodies.
pub const NU: f64 = 0.3;
/// Hertz's half-width the load is chosen for.
pub const A: f64 = 0.05 * R;
/// Growth ratio of the element sizes beyond the uniform zone.
const GROWTH: f64 = 1.1;
/// The growth ratio of the Q9 meshes: quadratic elements carry the far
/// field's smooth decay on elements growing faster for the same accuracy
/// (measured in `docs/validation.md`, "Hertz on quadratic meshes").
pub const QUADRATIC_GROWTH: f64 = 1.3;

/// The elements of both bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Elements {
    /// Bilinear quadrilaterals, sizes growing by 1.1 beyond the uniform
    /// zone (the model of the module docs).
    Q4,
    /// Bilinear quadrilaterals, sizes growing by the given ratio.
    Q4Graded {
        /// Growth ratio of the element sizes beyond the uniform zone.
        growth: f64,
    },
    /// Nine-node quadratic quadrilaterals on the element edges of the Q4
    /// mesh of the same `n` in the uniform zone, sizes growing by the
    /// given ratio beyond it ([`QUADRATIC_GROWTH`] in the example).
    Q9 {
        /// Growth ratio of the element sizes beyond the uniform zone.
        growth: f64,
    },
}

/// What the cylinder is pressed on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Foundation {
    /// A rigid flat (`E* = E / (1 - nu^2)`), a rigid obstacle.
    RigidFlat,
    /// An elastic block of the same material (`E* = E / (2 (1 - nu^2))`),
    /// `0.8 R` wide and deep, its mesh `ratio` times coarser than the
    /// cylinder's near the contact (non-matching), the cylinder the slave
    /// surface of a surface contact with the given method.
    ElasticBlock {
        /// How the surface contact computes its rows.
        method: SurfaceMethod,
        /// Element size of the block over that of the cylinder.
        ratio: f64,
    },
}

impl Foundation {
    /// The combined modulus of Hertz's formulas.
    pub fn e_star(self) -> f64 {
        let one = E / (1.0 - NU * NU);
        match self {
            Foundation::RigidFlat => one,
            Foundation::ElasticBlock { .. } => 0.5 * one,
        }
    }

    /// The load per unit length (whole cylinder) that gives `a = A`.
    pub fn load(self) -> f64 {
        A * A * std::f64::consts::PI * self.e_star() / (4.0 * R)
    }

    /// Hertz's peak pressure for that load.
    pub fn p0(self) -> f64 {
        2.0 * self.load() / (std::f64::consts::PI * A)
    }
}

/// One solved Hertz problem.
#[derive(Clone, Debug)]
pub struct HertzResult {
    /// Elements on Hertz's half-width (cylinder).
    pub n: usize,
    /// Degrees of freedom of the whole model (all bodies).
    pub dofs: usize,
    /// Elements of the whole model.
    pub elements: usize,
    /// Contact pairs.
    pub pairs: usize,
    /// Half-width from the fit of `p^2` against `x^2`.
    pub a: f64,
    /// Peak pressure from that fit.
    pub p0: f64,
    /// Relative error of `a` against Hertz.
    pub error_a: f64,
    /// Relative error of `p0` against Hertz.
    pub error_p0: f64,
    /// The vertical resultant of the contact forces over the load carried
    /// by the half model.
    pub force_balance: f64,
    /// Wall-clock seconds of the build (assembly and factorization of the
    /// dynamics' matrices, contact set).
    pub build_seconds: f64,
    /// Wall-clock seconds of `solve_static`.
    pub solve_seconds: f64,
    /// Node x and pressure of the slave nodes: `Pn / tributary length`
    /// (half the neighbouring element lengths along x), and for a mortar
    /// contact `Pn_j / w_j` with the pair's weight (`w_j` the integral of
    /// the node's shape function over its support, the tributary length
    /// along the chain in full overlap).
    pub pressure: Vec<(f64, f64)>,
}

/// Node positions on `[0, length]`: `h` apart up to `uniform` (rounded up to
/// whole elements), then growing by `GROWTH` per element, the growing part
/// scaled to end exactly at `length`.
pub fn graded(h: f64, uniform: f64, length: f64) -> Vec<f64> {
    graded_by(h, uniform, length, GROWTH)
}

/// [`graded`] with the sizes growing by `growth` per element.
pub fn graded_by(h: f64, uniform: f64, length: f64, growth: f64) -> Vec<f64> {
    let m = (uniform / h).ceil() as usize;
    let mut xs: Vec<f64> = (0..=m).map(|i| i as f64 * h).collect();
    let start = m as f64 * h;
    let mut steps = Vec::new();
    let (mut step, mut sum) = (h, 0.0);
    while sum < length - start {
        step *= growth;
        steps.push(step);
        sum += step;
    }
    let scale = (length - start) / sum;
    let mut x = start;
    for s in steps {
        x += s * scale;
        xs.push(x);
    }
    *xs.last_mut().unwrap() = length;
    xs
}

/// The cylinder's half model with `h = A / n` (see the module docs), and
/// its bottom nodes within `2 A` of the axis (the contact candidates).
pub fn cylinder_mesh(n: usize) -> (Mesh, Vec<usize>) {
    cylinder_mesh_by(n, GROWTH)
}

/// [`cylinder_mesh`] with sizes growing by `growth`.
pub fn cylinder_mesh_by(n: usize, growth: f64) -> (Mesh, Vec<usize>) {
    let h = A / n as f64;
    let w = 0.8 * R;
    let xs = graded_by(h, 1.25 * A, w, growth);
    let etas = graded_by(h / R, 1.25 * A / R, 1.0, growth);
    let arc = |x: f64| R - (R * R - x * x).sqrt();
    let mesh = Mesh::structured(xs.len() - 1, etas.len() - 1, |i, j| {
        let b = arc(xs[i]);
        [xs[i], b + (R - b) * etas[j]]
    })
    .unwrap();
    let candidates = mesh
        .edge_nodes(Edge::Bottom)
        .unwrap()
        .into_iter()
        .filter(|&k| mesh.nodes()[k][0] < 2.0 * A)
        .collect();
    (mesh, candidates)
}

/// The block `0 <= x <= 0.8 R`, `-0.8 R <= y <= 0`, element size `h` near
/// the origin.
pub fn block_mesh(h: f64) -> Mesh {
    block_mesh_by(h, GROWTH)
}

/// [`block_mesh`] with sizes growing by `growth`.
pub fn block_mesh_by(h: f64, growth: f64) -> Mesh {
    let d = 0.8 * R;
    let xs = graded_by(h, 1.25 * A, d, growth);
    let ys = graded_by(h, 1.25 * A, d, growth);
    let ny = ys.len() - 1;
    Mesh::structured(xs.len() - 1, ny, |i, j| [xs[i], -ys[ny - j]]).unwrap()
}

fn material() -> Material {
    Material::plane_strain(
        Isotropic {
            youngs_modulus: E,
            poissons_ratio: NU,
            density: 1.0,
        },
        1.0,
    )
    .unwrap()
}

/// The cylinder body: half the load on its top, symmetry on `x = 0`.
fn cylinder_body(mesh: &Mesh, foundation: Foundation) -> Body {
    let w = 0.8 * R;
    let mut body = Body::new(mesh.clone(), material()).with_load(Load::traction(
        Edge::Top,
        [0.0, -0.5 * foundation.load() / w],
    ));
    for k in mesh.edge_nodes(Edge::Left).unwrap() {
        body = body.with_prescribed_displacement(k, 0, 0.0);
    }
    body
}

/// The problem (not yet built) with `n` elements on Hertz's half-width,
/// and the cylinder's mesh.
pub fn builder(n: usize, foundation: Foundation) -> (DynamicContactProblemBuilder, Mesh) {
    builder_with_friction(n, foundation, 0.0)
}

/// [`builder`] with the friction coefficient `friction` on the contact
/// (Hertz's solution is frictionless; a small coefficient changes the
/// pressure little and exercises the frictional LCP).
pub fn builder_with_friction(
    n: usize,
    foundation: Foundation,
    friction: f64,
) -> (DynamicContactProblemBuilder, Mesh) {
    builder_of(n, foundation, friction, Elements::Q4)
}

/// The problem with the bodies meshed by `elements`: for [`Elements::Q9`]
/// the same element edges (`h = A / n`) with a middle node on each, on the
/// cylinder's arc exactly, and the surfaces the curved three-node edges.
pub fn builder_of(
    n: usize,
    foundation: Foundation,
    friction: f64,
    elements: Elements,
) -> (DynamicContactProblemBuilder, Mesh) {
    let growth = match elements {
        Elements::Q9 { growth } => return quadratic_builder(n, foundation, friction, growth),
        Elements::Q4Graded { growth } => growth,
        Elements::Q4 => GROWTH,
    };
    let (mesh, candidates) = cylinder_mesh_by(n, growth);
    let mut builder = DynamicContactProblem::builder();
    let cylinder = builder.add_body(cylinder_body(&mesh, foundation));
    match foundation {
        Foundation::RigidFlat => {
            builder = builder.rigid_obstacle(
                Obstacle::floor(0.0).unwrap(),
                cylinder,
                candidates,
                friction,
            )
        }
        Foundation::ElasticBlock { method, ratio } => {
            let block_mesh = block_mesh_by(ratio * A / n as f64, growth);
            let mut block = Body::new(block_mesh.clone(), material())
                .with_fixed_nodes(block_mesh.edge_nodes(Edge::Bottom).unwrap());
            for k in block_mesh.edge_nodes(Edge::Left).unwrap() {
                if block_mesh.nodes()[k][1] > -0.8 * R {
                    block = block.with_prescribed_displacement(k, 0, 0.0);
                }
            }
            let block = builder.add_body(block);
            builder = builder.surface_contact(
                Surface::nodes(cylinder, candidates),
                Surface::edge(block, Edge::Top),
                friction,
                method,
            );
            if method == SurfaceMethod::Mortar {
                // The slave chain starts on the symmetry line, where its
                // end node's normal is its end segment's, tilted by
                // `h / 2R`: the weighted gap of that node, projected along
                // the tilted normal field of a curved chain, comes out at
                // about -3e-9 h instead of 0 (the first contact point
                // touches the block exactly), past the build's -1e-9 h
                // round-off allowance. That sliver is accepted (the static
                // solve takes it as the initial gap).
                builder = builder.allow_initial_penetration();
            }
        }
    }
    // No time step: the problem is for static solves only (no dynamics
    // matrix is factored); add one to run dynamics.
    (builder, mesh)
}

/// Solve the static problem with `n` elements on the half-width and
/// compare with Hertz.
pub fn solve(n: usize, foundation: Foundation) -> Result<HertzResult, contact2d::Error> {
    solve_with_friction(n, foundation, 0.0)
}

/// [`solve`] with the friction coefficient `friction` on the contact.
pub fn solve_with_friction(
    n: usize,
    foundation: Foundation,
    friction: f64,
) -> Result<HertzResult, contact2d::Error> {
    solve_of(n, foundation, friction, Elements::Q4)
}

/// [`solve_with_friction`] on meshes of `elements`.
pub fn solve_of(
    n: usize,
    foundation: Foundation,
    friction: f64,
    elements: Elements,
) -> Result<HertzResult, contact2d::Error> {
    let (builder, _) = builder_of(n, foundation, friction, elements);
    let start = Instant::now();
    let mut simulation = builder.build()?;
    let build_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let solution = simulation.solve_static()?;
    let solve_seconds = start.elapsed().as_secs_f64();
    // The static solve converges the contact geometry: the rows of the
    // solved configuration (where the contact set is left) are those of
    // its last solve to the geometry tolerance (1e-6): their normals and,
    // for mortar pairs, their weights `w_j`.
    let contact = simulation.contact();
    let normals = contact.normals().to_vec();
    let tangents: Vec<[f64; 2]> = (0..contact.len()).map(|j| contact.tangent(j)).collect();
    let weights: Vec<Option<f64>> = (0..contact.len())
        .map(|j| contact.mortar_weight(j))
        .collect();
    let xs: Vec<f64> = (0..contact.len())
        .map(|j| contact.first_node_dofs(j).reference[0])
        .collect();
    // The rigid flat's pairs are the candidates in the mesh's order; the
    // surface pairs run counterclockwise along the cylinder's bottom,
    // increasing x either way.
    let pn = &solution.contact.normal_force;
    let mut pressure = nodal_pressure(&xs, pn);
    for ((point, &p), weight) in pressure
        .iter_mut()
        .zip(&solution.contact_pressure)
        .zip(&weights)
    {
        // A mortar pair's force is `w_j` times the multiplier (the
        // pressure) at its node: the solution's pressure is that force over
        // the weight brought back to the reference configuration (per unit
        // reference area, as the linear theory's stresses and Hertz's p0).
        if weight.is_some() {
            point.1 = p;
        }
    }
    let (a, p0) = fit(&pressure);
    // The vertical resultant (a mortar row's normal is the slave surface's,
    // tilted by up to x / R, so with friction its tangent has a vertical
    // part too).
    let pt = &solution.contact.tangential_force;
    let total: f64 = (0..pn.len())
        .map(|j| pn[j] * normals[j][1] + pt[j] * tangents[j][1])
        .sum();
    let elements = simulation
        .bodies()
        .iter()
        .map(|b| b.mesh().element_count())
        .sum();
    Ok(HertzResult {
        n,
        dofs: simulation.displacement().len(),
        elements,
        pairs: contact.len(),
        a,
        p0,
        error_a: (a - A).abs() / A,
        error_p0: (p0 - foundation.p0()).abs() / foundation.p0(),
        force_balance: total / (0.5 * foundation.load()),
        build_seconds,
        solve_seconds,
        pressure,
    })
}

/// Nodal forces to pressures: force over the tributary length (half the
/// neighbouring element lengths; the pairs are in increasing x).
pub fn nodal_pressure(xs: &[f64], pn: &[f64]) -> Vec<(f64, f64)> {
    (0..xs.len())
        .map(|j| {
            let left = if j == 0 {
                0.0
            } else {
                0.5 * (xs[j] - xs[j - 1])
            };
            let right = if j + 1 < xs.len() {
                0.5 * (xs[j + 1] - xs[j])
            } else {
                0.0
            };
            (xs[j], pn[j] / (left + right))
        })
        .collect()
}

/// `a` and `p0` from `p^2 = p0^2 (1 - x^2 / a^2)`, a straight line in `x^2`
/// fitted (least squares) over the nodes well inside the contact
/// (`x < 0.8 A`), where the pressure is smooth.
pub fn fit(pressure: &[(f64, f64)]) -> (f64, f64) {
    let points: Vec<(f64, f64)> = pressure
        .iter()
        .filter(|(x, _)| *x < 0.8 * A)
        .map(|(x, p)| (x * x, p * p))
        .collect();
    let m = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / m, sy / m);
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    ((intercept / -slope).sqrt(), intercept.sqrt())
}

/// The lines `xs` with the midpoint of each interval inserted: the node
/// lines of quadratic elements on the same element edges.
fn with_midpoints(xs: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(2 * xs.len() - 1);
    for w in xs.windows(2) {
        out.push(w[0]);
        out.push(0.5 * (w[0] + w[1]));
    }
    out.push(xs[xs.len() - 1]);
    out
}

/// A mesh of Q9 elements on the `(2 nx + 1) x (2 ny + 1)` node lattice,
/// node `(i, j)` at `position(i, j)`, with the node sets `bottom`,
/// `right`, `top`, `left` (middle nodes included).
pub fn q9_mesh(nx: usize, ny: usize, position: impl Fn(usize, usize) -> [f64; 2]) -> Mesh {
    use contact2d::element::ElementKind;
    use contact2d::mesh::Element;
    let (mx, my) = (2 * nx, 2 * ny);
    let node = |i: usize, j: usize| j * (mx + 1) + i;
    let mut nodes = Vec::with_capacity((mx + 1) * (my + 1));
    for j in 0..=my {
        for i in 0..=mx {
            nodes.push(position(i, j));
        }
    }
    let mut elements = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (i0, j0) = (2 * i, 2 * j);
            let local = [
                node(i0, j0),
                node(i0 + 2, j0),
                node(i0 + 2, j0 + 2),
                node(i0, j0 + 2),
                node(i0 + 1, j0),
                node(i0 + 2, j0 + 1),
                node(i0 + 1, j0 + 2),
                node(i0, j0 + 1),
                node(i0 + 1, j0 + 1),
            ];
            elements.push(Element::new(ElementKind::Quadrilateral9, &local).unwrap());
        }
    }
    let mut mesh = Mesh::from_elements(nodes, elements).unwrap();
    let sets = [
        ("bottom", (0..=mx).map(|i| node(i, 0)).collect::<Vec<_>>()),
        ("right", (0..=my).map(|j| node(mx, j)).collect()),
        ("top", (0..=mx).map(|i| node(i, my)).collect()),
        ("left", (0..=my).map(|j| node(0, j)).collect()),
    ];
    for (name, set) in sets {
        mesh.add_node_set(name, set).unwrap();
    }
    mesh
}

/// The cylinder's half model in Q9 elements (the element edges of
/// [`cylinder_mesh`], the nodes of the arc on the arc), and its bottom
/// nodes within `2 A` of the axis.
pub fn quadratic_cylinder_mesh(n: usize, growth: f64) -> (Mesh, Vec<usize>) {
    let h = A / n as f64;
    let w = 0.8 * R;
    let xs = with_midpoints(&graded_by(h, 1.25 * A, w, growth));
    let etas = with_midpoints(&graded_by(h / R, 1.25 * A / R, 1.0, growth));
    let arc = |x: f64| R - (R * R - x * x).sqrt();
    let mesh = q9_mesh((xs.len() - 1) / 2, (etas.len() - 1) / 2, |i, j| {
        let b = arc(xs[i]);
        [xs[i], b + (R - b) * etas[j]]
    });
    // The bottom row is nodes 0, 1, ... (middles odd): the candidates end
    // on a corner.
    let mut candidates: Vec<usize> = mesh
        .node_set("bottom")
        .unwrap()
        .iter()
        .copied()
        .filter(|&k| mesh.nodes()[k][0] < 2.0 * A)
        .collect();
    if candidates.last().is_some_and(|&k| k % 2 == 1) {
        candidates.pop();
    }
    (mesh, candidates)
}

/// The block of [`block_mesh`] in Q9 elements.
pub fn quadratic_block_mesh(h: f64, growth: f64) -> Mesh {
    let d = 0.8 * R;
    let xs = with_midpoints(&graded_by(h, 1.25 * A, d, growth));
    let ys = with_midpoints(&graded_by(h, 1.25 * A, d, growth));
    let my = ys.len() - 1;
    q9_mesh((xs.len() - 1) / 2, my / 2, |i, j| [xs[i], -ys[my - j]])
}

/// [`builder_of`] for Q9 meshes.
fn quadratic_builder(
    n: usize,
    foundation: Foundation,
    friction: f64,
    growth: f64,
) -> (DynamicContactProblemBuilder, Mesh) {
    let (mesh, candidates) = quadratic_cylinder_mesh(n, growth);
    let w = 0.8 * R;
    let mut cylinder_body = Body::new(mesh.clone(), material())
        .with_load(Load::traction("top", [0.0, -0.5 * foundation.load() / w]));
    for &k in mesh.node_set("left").unwrap() {
        cylinder_body = cylinder_body.with_prescribed_displacement(k, 0, 0.0);
    }
    let mut builder = DynamicContactProblem::builder();
    let cylinder = builder.add_body(cylinder_body);
    match foundation {
        Foundation::RigidFlat => {
            builder = builder.rigid_obstacle(
                Obstacle::floor(0.0).unwrap(),
                cylinder,
                candidates,
                friction,
            )
        }
        Foundation::ElasticBlock { method, ratio } => {
            let block_mesh = quadratic_block_mesh(ratio * A / n as f64, growth);
            let mut block = Body::new(block_mesh.clone(), material())
                .with_fixed_nodes(block_mesh.node_set("bottom").unwrap().to_vec());
            for &k in block_mesh.node_set("left").unwrap() {
                if block_mesh.nodes()[k][1] > -0.8 * R {
                    block = block.with_prescribed_displacement(k, 0, 0.0);
                }
            }
            let block = builder.add_body(block);
            builder = builder.surface_contact(
                Surface::nodes(cylinder, candidates),
                Surface::node_set(block, "top"),
                friction,
                method,
            );
            if method == SurfaceMethod::Mortar {
                // As for Q4 (see `builder_of`): the end node's weighted gap
                // on the symmetry line is a sliver below zero.
                builder = builder.allow_initial_penetration();
            }
        }
    }
    (builder.with_time_step(1.0), mesh)
}
