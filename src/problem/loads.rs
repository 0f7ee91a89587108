//! Loads and prescribed motions of a body, each scaled by a time function.
//!
//! A [`Load`] is a spatial pattern (a pressure or a traction on part of the
//! boundary, a body force, forces on nodes) times a [`TimeFunction`]. The
//! builder turns every pattern into its consistent nodal forces once, at
//! [`build`](super::DynamicContactProblemBuilder::build); a step then only
//! adds `g_k(t) f_k` over the loads, with no assembly and no allocation.
//!
//! A [`Motion`] prescribes the displacement or the velocity of some nodes
//! of a body as a function of time (a moving support, an indenter driven at
//! a given speed); see [`Body::with_prescribed_motion`](super::Body::with_prescribed_motion).
//!
//! ```
//! use contact2d::prelude::*;
//! # fn main() -> Result<(), contact2d::Error> {
//! let mesh = Mesh::rectangle([0.0, 0.0], [0.1, 0.02], 20, 4)?;
//! let steel = Isotropic { youngs_modulus: 2.0e11, poissons_ratio: 0.3, density: 7800.0 };
//! let beam = Body::new(mesh, Material::plane_stress(steel, 0.01)?)
//!     .with_gravity([0.0, -9.81])
//!     // 1 bar on the top edge, ramped from 0 to full over the first 10 ms
//!     .with_load(Load::pressure(Edge::Top, 1e5).ramped(0.0, 0.01))
//!     // the left end is pushed at 1 mm/s, smoothly started over 5 ms
//!     .with_prescribed_motion(Motion::velocity("left", [1e-3, 0.0]).smooth_step(0.0, 0.005));
//! # let _ = beam; Ok(()) }
//! ```

use std::sync::Arc;

use crate::assembly::{add_body_force, quadratic_edge_forces};
use crate::material::Material;
use crate::mesh::{Edge, Mesh};

use super::ProblemError;

/// A scalar function of time that scales a [`Load`] or a [`Motion`].
///
/// Built-in shapes ([`constant`](Self::constant), [`ramp`](Self::ramp),
/// [`smooth_step`](Self::smooth_step), [`smoother_step`](Self::smoother_step))
/// go from 0 to 1; [`custom`](Self::custom) takes any closure. A sudden
/// load excites every mode of the mesh (an undamped block resting on a
/// wall chatters); a ramp or a smooth step over a few periods of the
/// lowest mode does not.
#[derive(Clone)]
pub struct TimeFunction(Shape);

#[derive(Clone)]
enum Shape {
    Constant,
    Ramp(f64, f64),
    Smooth(f64, f64),
    Smoother(f64, f64),
    Custom(Arc<dyn Fn(f64) -> f64 + Send + Sync>),
}

impl std::fmt::Debug for TimeFunction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            Shape::Constant => write!(f, "constant"),
            Shape::Ramp(a, b) => write!(f, "ramp({a}, {b})"),
            Shape::Smooth(a, b) => write!(f, "smooth_step({a}, {b})"),
            Shape::Smoother(a, b) => write!(f, "smoother_step({a}, {b})"),
            Shape::Custom(_) => write!(f, "custom"),
        }
    }
}

impl Default for TimeFunction {
    fn default() -> TimeFunction {
        TimeFunction::constant()
    }
}

impl TimeFunction {
    /// 1 at all times (the default of every load and motion).
    pub fn constant() -> TimeFunction {
        TimeFunction(Shape::Constant)
    }

    /// 0 until `t0`, rising linearly to 1 at `t1`, then 1.
    pub fn ramp(t0: f64, t1: f64) -> TimeFunction {
        TimeFunction(Shape::Ramp(t0, t1))
    }

    /// 0 until `t0`, then `3 s^2 - 2 s^3` with `s = (t - t0) / (t1 - t0)`,
    /// then 1: continuous with its first derivative (C1).
    pub fn smooth_step(t0: f64, t1: f64) -> TimeFunction {
        TimeFunction(Shape::Smooth(t0, t1))
    }

    /// 0 until `t0`, then `10 s^3 - 15 s^4 + 6 s^5`, then 1: continuous
    /// with its first two derivatives (C2).
    pub fn smoother_step(t0: f64, t1: f64) -> TimeFunction {
        TimeFunction(Shape::Smoother(t0, t1))
    }

    /// Any function of time. It is called twice per step (at the start and
    /// the end; once with the value kept) and must return a finite value:
    /// a step where it does not fails with [`ProblemError::NonFinite`].
    pub fn custom(f: impl Fn(f64) -> f64 + Send + Sync + 'static) -> TimeFunction {
        TimeFunction(Shape::Custom(Arc::new(f)))
    }

    /// The value at time `t`.
    pub fn value(&self, t: f64) -> f64 {
        let unit = |t0: f64, t1: f64| ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        match &self.0 {
            Shape::Constant => 1.0,
            Shape::Ramp(t0, t1) => unit(*t0, *t1),
            Shape::Smooth(t0, t1) => {
                let s = unit(*t0, *t1);
                s * s * (3.0 - 2.0 * s)
            }
            Shape::Smoother(t0, t1) => {
                let s = unit(*t0, *t1);
                s * s * s * (10.0 + s * (6.0 * s - 15.0))
            }
            Shape::Custom(f) => f(t),
        }
    }

    /// The start rate `g'(0+)`: exact for the built-in shapes, a forward
    /// difference over `dt` for a custom function.
    pub(crate) fn initial_rate(&self, dt: f64) -> f64 {
        let slope = |t0: f64, t1: f64| {
            if t0 <= 0.0 && t1 > 0.0 {
                1.0 / (t1 - t0)
            } else {
                0.0
            }
        };
        match &self.0 {
            Shape::Constant | Shape::Smooth(..) | Shape::Smoother(..) => 0.0,
            Shape::Ramp(t0, t1) => slope(*t0, *t1),
            Shape::Custom(f) => (f(dt) - f(0.0)) / dt,
        }
    }

    /// `Some(reason)` if the parameters are not usable.
    fn defect(&self) -> Option<String> {
        match &self.0 {
            Shape::Ramp(t0, t1) | Shape::Smooth(t0, t1) | Shape::Smoother(t0, t1) => {
                if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
                    Some(format!(
                        "the time function {self:?} needs finite times with t0 < t1 \
                         (for a sudden start at t0 use a constant load or custom(...))"
                    ))
                } else {
                    None
                }
            }
            Shape::Constant | Shape::Custom(_) => None,
        }
    }
}

/// Part of a body: a named set of its mesh, an edge of a structured mesh,
/// or a list of node numbers.
///
/// A name is looked up first among the mesh's edge sets
/// ([`Mesh::edge_set`], one per physical curve of a Gmsh file), then among
/// its node sets ([`Mesh::node_set`]: physical groups, or `"bottom"`,
/// `"right"`, `"top"`, `"left"` of a structured mesh).
#[derive(Clone, Debug, PartialEq)]
pub enum Region {
    /// A named edge set or node set.
    Named(String),
    /// An edge of a structured mesh ([`Mesh::edge_nodes`]).
    Edge(Edge),
    /// Node numbers of the body.
    Nodes(Vec<usize>),
}

impl From<&str> for Region {
    fn from(name: &str) -> Region {
        Region::Named(name.to_owned())
    }
}

impl From<String> for Region {
    fn from(name: String) -> Region {
        Region::Named(name)
    }
}

impl From<Edge> for Region {
    fn from(edge: Edge) -> Region {
        Region::Edge(edge)
    }
}

impl From<Vec<usize>> for Region {
    fn from(nodes: Vec<usize>) -> Region {
        Region::Nodes(nodes)
    }
}

impl From<&[usize]> for Region {
    fn from(nodes: &[usize]) -> Region {
        Region::Nodes(nodes.to_vec())
    }
}

impl Region {
    /// The nodes of the region, sorted and without repeats.
    fn nodes(&self, mesh: &Mesh) -> Result<Vec<usize>, String> {
        let mut nodes = match self {
            Region::Named(name) => match (mesh.edge_set(name), mesh.node_set(name)) {
                (_, Some(nodes)) => nodes.to_vec(),
                (Some(edges), None) => edges.iter().flatten().copied().collect(),
                (None, None) => return Err(unknown_name(mesh, name)),
            },
            Region::Edge(edge) => mesh.edge_nodes(*edge).map_err(|e| {
                format!("{e}: Edge::{edge:?} exists only on structured meshes; name a set instead")
            })?,
            Region::Nodes(nodes) => nodes.clone(),
        };
        if let Some(&node) = nodes.iter().find(|&&n| n >= mesh.node_count()) {
            return Err(format!(
                "node {node} does not exist (the mesh has {} nodes)",
                mesh.node_count()
            ));
        }
        nodes.sort_unstable();
        nodes.dedup();
        if nodes.is_empty() {
            return Err(format!("the region {self:?} holds no node"));
        }
        Ok(nodes)
    }

    /// The boundary segments of the region, oriented counter-clockwise (the
    /// outward normal to the right of `first -> second`): the edges of a
    /// named edge set, or else every boundary edge with both ends in the
    /// region's nodes.
    fn segments(&self, mesh: &Mesh) -> Result<Vec<[usize; 2]>, String> {
        let boundary = mesh.boundary_edges();
        let chosen: Vec<[usize; 2]> = match self {
            Region::Named(name) if mesh.edge_set(name).is_some() => {
                let mut sorted: Vec<[usize; 2]> = boundary
                    .iter()
                    .map(|&[a, b]| [a.min(b), a.max(b)])
                    .collect();
                sorted.sort_unstable();
                let mut out = Vec::new();
                for &[a, b] in mesh.edge_set(name).unwrap_or(&[]) {
                    if sorted.binary_search(&[a.min(b), a.max(b)]).is_err() {
                        return Err(format!(
                            "the edge {a}-{b} of the edge set {name:?} is not on the boundary"
                        ));
                    }
                    // Orient it like its element, whatever the set says.
                    let oriented = boundary
                        .iter()
                        .find(|e| (e[0] == a && e[1] == b) || (e[0] == b && e[1] == a));
                    out.extend(oriented.copied());
                }
                out
            }
            _ => {
                let nodes = self.nodes(mesh)?;
                boundary
                    .into_iter()
                    .filter(|e| e.iter().all(|n| nodes.binary_search(n).is_ok()))
                    .collect()
            }
        };
        if chosen.is_empty() {
            return Err(format!(
                "the region {self:?} contains no boundary edge (a surface load needs two \
                 neighbouring boundary nodes; for forces on single nodes use Load::nodal_force)"
            ));
        }
        Ok(chosen)
    }
}

fn unknown_name(mesh: &Mesh, name: &str) -> String {
    let mut names: Vec<&str> = mesh.edge_set_names().chain(mesh.node_set_names()).collect();
    names.sort_unstable();
    names.dedup();
    format!(
        "the mesh has no edge set or node set named {name:?} (it has: {})",
        if names.is_empty() {
            "none".to_owned()
        } else {
            names.join(", ")
        }
    )
}

#[derive(Clone, Debug, PartialEq)]
enum Pattern {
    Pressure(Region, f64),
    Traction(Region, [f64; 2]),
    BodyForce([f64; 2]),
    Acceleration([f64; 2]),
    NodalForce(Region, [f64; 2]),
}

/// A load on one body: a spatial pattern times a [`TimeFunction`]
/// (constant unless changed with [`ramped`](Self::ramped),
/// [`smooth_step`](Self::smooth_step) or
/// [`with_time_function`](Self::with_time_function)). Add it with
/// [`Body::with_load`](super::Body::with_load); see the
/// example of [`Body::with_load`](super::Body::with_load).
#[derive(Clone, Debug)]
pub struct Load {
    pattern: Pattern,
    time: TimeFunction,
}

impl Load {
    fn new(pattern: Pattern) -> Load {
        Load {
            pattern,
            time: TimeFunction::constant(),
        }
    }

    /// A pressure (force per unit area, positive pushing into the body) on
    /// the boundary edges of `on` (see [`Region`]; a node set carries the
    /// boundary edges with both ends in it).
    pub fn pressure(on: impl Into<Region>, pressure: f64) -> Load {
        Load::new(Pattern::Pressure(on.into(), pressure))
    }

    /// A traction (force per unit area, fixed direction) on the boundary
    /// edges of `on`; the forces sum to `traction` times the thickness
    /// times the edges' length.
    pub fn traction(on: impl Into<Region>, traction: [f64; 2]) -> Load {
        Load::new(Pattern::Traction(on.into(), traction))
    }

    /// A uniform body force (force per unit volume) over the whole body.
    pub fn body_force(force: [f64; 2]) -> Load {
        Load::new(Pattern::BodyForce(force))
    }

    /// A uniform acceleration field (the body force `rho a`), e.g. gravity
    /// ([`Body::with_gravity`](super::Body::with_gravity) is this, constant).
    pub fn acceleration(acceleration: [f64; 2]) -> Load {
        Load::new(Pattern::Acceleration(acceleration))
    }

    /// The same force (not divided among them) on each node of `on`.
    pub fn nodal_force(on: impl Into<Region>, force: [f64; 2]) -> Load {
        Load::new(Pattern::NodalForce(on.into(), force))
    }

    /// Scale by a linear ramp from 0 at `t0` to 1 at `t1` ([`TimeFunction::ramp`]).
    pub fn ramped(self, t0: f64, t1: f64) -> Load {
        self.with_time_function(TimeFunction::ramp(t0, t1))
    }

    /// Scale by a C1 smooth step from 0 at `t0` to 1 at `t1`
    /// ([`TimeFunction::smooth_step`]).
    pub fn smooth_step(self, t0: f64, t1: f64) -> Load {
        self.with_time_function(TimeFunction::smooth_step(t0, t1))
    }

    /// Scale by any time function.
    pub fn with_time_function(mut self, time: TimeFunction) -> Load {
        self.time = time;
        self
    }

    /// The time function.
    pub fn time_function(&self) -> &TimeFunction {
        &self.time
    }

    /// The consistent nodal forces of the pattern on the body's own DOFs.
    fn nodal_forces(&self, mesh: &Mesh, material: &Material) -> Result<Vec<f64>, String> {
        let mut f = vec![0.0; 2 * mesh.node_count()];
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let surface = |region: &Region, traction: &dyn Fn([f64; 2]) -> [f64; 2], f: &mut [f64]| {
            let t = material.thickness();
            for [a, b] in region.segments(mesh)? {
                if let Some(m) = mesh.edge_middle(a, b) {
                    // A quadratic edge: its normal turns along it.
                    let forces =
                        quadratic_edge_forces(mesh.nodes(), [a, m, b], t, &|_, n| traction(n))
                            .map_err(|e| e.to_string())?;
                    for (node, force) in [a, m, b].into_iter().zip(forces) {
                        f[2 * node] += force[0];
                        f[2 * node + 1] += force[1];
                    }
                    continue;
                }
                let (p, q) = (mesh.nodes()[a], mesh.nodes()[b]);
                let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                let length = dx.hypot(dy);
                // Outward unit normal: to the right of a -> b.
                let ts = traction([dy / length, -dx / length]);
                for c in 0..2 {
                    // A constant traction: half of t L ts at each end.
                    f[2 * a + c] += 0.5 * t * length * ts[c];
                    f[2 * b + c] += 0.5 * t * length * ts[c];
                }
            }
            Ok::<(), String>(())
        };
        match &self.pattern {
            Pattern::Pressure(region, p) => {
                if !p.is_finite() {
                    return Err(format!("the pressure {p} is not finite"));
                }
                surface(region, &|n| [-p * n[0], -p * n[1]], &mut f)?;
            }
            Pattern::Traction(region, ts) => {
                if !finite(ts) {
                    return Err(format!("the traction {ts:?} is not finite"));
                }
                surface(region, &|_| *ts, &mut f)?;
            }
            Pattern::BodyForce(b) | Pattern::Acceleration(b) => {
                let scale = match self.pattern {
                    Pattern::Acceleration(_) => material.density(),
                    _ => 1.0,
                };
                let force = [scale * b[0], scale * b[1]];
                add_body_force(mesh, material, force, &mut f).map_err(|e| e.to_string())?;
            }
            Pattern::NodalForce(region, force) => {
                if !finite(force) {
                    return Err(format!("the nodal force {force:?} is not finite"));
                }
                for n in region.nodes(mesh)? {
                    f[2 * n] += force[0];
                    f[2 * n + 1] += force[1];
                }
            }
        }
        Ok(f)
    }
}

/// A load in the global numbering: the nonzero forces of its pattern and
/// its time function. A step adds `g(t) f` into the load vector.
#[derive(Clone, Debug)]
pub(crate) struct CompiledLoad {
    pub(crate) time: TimeFunction,
    pub(crate) forces: Vec<(usize, f64)>,
}

/// Turn `load` (number `index` of body `body`, whose DOFs start at
/// `offset`) into its global nodal forces.
pub(crate) fn compile_load(
    load: &Load,
    body: usize,
    index: usize,
    mesh: &Mesh,
    material: &Material,
    offset: usize,
) -> Result<CompiledLoad, ProblemError> {
    let error = |message: String| ProblemError::InvalidLoad {
        body,
        load: index,
        message,
    };
    if let Some(defect) = load.time.defect() {
        return Err(error(defect));
    }
    let f = load.nodal_forces(mesh, material).map_err(error)?;
    Ok(CompiledLoad {
        time: load.time.clone(),
        forces: f
            .iter()
            .enumerate()
            .filter(|(_, v)| **v != 0.0)
            .map(|(i, &v)| (offset + i, v))
            .collect(),
    })
}

/// What a [`Motion`] prescribes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionKind {
    /// `u(t) = amplitude g(t)`.
    Displacement,
    /// `v(t) = amplitude g(t)`, from `u(0) = 0`.
    Velocity,
}

/// A prescribed motion of some nodes of a body: their displacement or
/// their velocity, `amplitude` times a [`TimeFunction`], in x, y or both.
///
/// The prescribed degrees of freedom are eliminated like fixed ones; their
/// motion loads the free ones through the stiffness and mass coupling (see
/// `docs/theory.md`, "Prescribed motion"), and the work it does on the body
/// is reported as [`Energies::prescribed_work`](super::Energies::prescribed_work).
///
/// ```
/// use contact2d::prelude::*;
/// // The left end pulled at 2 m/s in x (y left free), started over 1 ms.
/// let pull = Motion::velocity(Edge::Left, [2.0, 0.0]).only_x().ramped(0.0, 1e-3);
/// # let _ = pull;
/// ```
#[derive(Clone, Debug)]
pub struct Motion {
    pub(crate) region: Region,
    pub(crate) kind: MotionKind,
    pub(crate) amplitude: [f64; 2],
    pub(crate) components: [bool; 2],
    pub(crate) time: TimeFunction,
}

impl Motion {
    /// Prescribe the displacement of the nodes of `on`: `amplitude g(t)`
    /// in both directions (a node moving with it starts with the velocity
    /// `amplitude g'(0)`).
    pub fn displacement(on: impl Into<Region>, amplitude: [f64; 2]) -> Motion {
        Motion {
            region: on.into(),
            kind: MotionKind::Displacement,
            amplitude,
            components: [true, true],
            time: TimeFunction::constant(),
        }
    }

    /// Prescribe the velocity of the nodes of `on`: `amplitude g(t)` in
    /// both directions, from their reference position at `t = 0`.
    pub fn velocity(on: impl Into<Region>, amplitude: [f64; 2]) -> Motion {
        Motion {
            kind: MotionKind::Velocity,
            ..Motion::displacement(on, amplitude)
        }
    }

    /// Prescribe the x component only (y stays free).
    pub fn only_x(mut self) -> Motion {
        self.components = [true, false];
        self
    }

    /// Prescribe the y component only (x stays free).
    pub fn only_y(mut self) -> Motion {
        self.components = [false, true];
        self
    }

    /// Scale by a linear ramp from 0 at `t0` to 1 at `t1`.
    pub fn ramped(self, t0: f64, t1: f64) -> Motion {
        self.with_time_function(TimeFunction::ramp(t0, t1))
    }

    /// Scale by a C1 smooth step from 0 at `t0` to 1 at `t1`.
    pub fn smooth_step(self, t0: f64, t1: f64) -> Motion {
        self.with_time_function(TimeFunction::smooth_step(t0, t1))
    }

    /// Scale by any time function.
    pub fn with_time_function(mut self, time: TimeFunction) -> Motion {
        self.time = time;
        self
    }

    /// The nodes of the motion, checked.
    pub(crate) fn resolve(
        &self,
        body: usize,
        index: usize,
        mesh: &Mesh,
    ) -> Result<Vec<usize>, ProblemError> {
        let error = |message: String| ProblemError::InvalidMotion {
            body,
            motion: index,
            message,
        };
        if let Some(defect) = self.time.defect() {
            return Err(error(defect));
        }
        if !self.amplitude.iter().all(|v| v.is_finite()) {
            return Err(error(format!(
                "the amplitude {:?} is not finite",
                self.amplitude
            )));
        }
        self.region.nodes(mesh).map_err(error)
    }
}
