//! The paper's three benchmark problems, exactly as `docs/validation.md`
//! fixes them (SI units).
//!
//! Each function returns a [`DynamicContactProblemBuilder`] with the
//! bodies, pairs, friction, integrator and time step set, so a test, a
//! benchmark or an example only adds what it wants to change (a solver,
//! the impact correction) and calls `build()`. The constants document the
//! numbers and let callers compare against them.
//!
//! | problem | bodies | pairs | DOFs | dt | steps |
//! |---|---|---|---|---|---|
//! | [`rod_impact`] ([`rod_impact_refined`]) | two rods, 60x6 and 30x6 Q4 | 7 node-to-node, mu = 0.1 | 1288 | 0.621 us | 242 |
//! | [`oblique_plate`] ([`oblique_plate_refined`]) | one plate, 16x8 Q4 | 17 node-to-wall | 306 | 5 ms | 40 |
//! | [`round_plate`] | one plate with an arc bottom, 8x8 Q4 | 9 node-to-wall, mu = 0.1 | 162 | 10 us | 300 |

use crate::contact::Friction;
use crate::integrator::KimKwak;
use crate::material::{Isotropic, Material};
use crate::mesh::{Edge, Mesh};
use crate::prelude::Obstacle;
use crate::problem::{Body, DynamicContactProblem, DynamicContactProblemBuilder};
use crate::Error;

/// Example 1: longitudinal impact of two elastic rods.
pub mod rods {
    use crate::contact::BodyId;

    /// Rod 1, the moving one (the first body).
    pub const ROD_1: BodyId = BodyId::new(0);
    /// Rod 2, at rest (the second body).
    pub const ROD_2: BodyId = BodyId::new(1);

    /// Element side `h = 0.1 / 30` m.
    pub const ELEMENT_SIZE: f64 = 0.1 / 30.0;
    /// Length of rod 1 (the moving one), m.
    pub const LENGTH_1: f64 = 0.2;
    /// Length of rod 2 (at rest), m.
    pub const LENGTH_2: f64 = 0.1;
    /// Width of both rods, m.
    pub const WIDTH: f64 = 0.02;
    /// Thickness, m.
    pub const THICKNESS: f64 = 0.001;
    /// Young's modulus, Pa.
    pub const YOUNGS_MODULUS: f64 = 2.058e11;
    /// Poisson's ratio.
    pub const POISSONS_RATIO: f64 = 0.3;
    /// Density, kg/m^3.
    pub const DENSITY: f64 = 7850.0;
    /// Initial velocity of rod 1, m/s (along +x).
    pub const INITIAL_VELOCITY: f64 = 1.0;
    /// Friction coefficient on the interface.
    pub const FRICTION: f64 = 0.1;
    /// Time step, s (the paper's rounded `dx / c`).
    pub const TIME_STEP: f64 = 0.621e-6;
    /// `gamma` of the paper's damped run.
    pub const DAMPED_GAMMA: f64 = 0.6;
    /// `beta` of the paper's damped run.
    pub const DAMPED_BETA: f64 = 0.3025;
    /// Number of steps (to t = 150.282 us).
    pub const STEPS: usize = 242;
    /// Elements of rod 1 along x and y.
    pub const ELEMENTS_1: (usize, usize) = (60, 6);
    /// Elements of rod 2 along x and y.
    pub const ELEMENTS_2: (usize, usize) = (30, 6);

    /// Bar-theory contact stress `rho c0 v0 / 2`, Pa (about 20.10 MPa).
    pub fn bar_theory_stress() -> f64 {
        0.5 * DENSITY * (YOUNGS_MODULUS / DENSITY).sqrt() * INITIAL_VELOCITY
    }

    /// Bar-theory first release `2 L2 / c0`, s (about 39.06 us).
    pub fn bar_theory_release() -> f64 {
        2.0 * LENGTH_2 / (YOUNGS_MODULUS / DENSITY).sqrt()
    }
}

/// Example 2: oblique impact of a rectangular plate on a rigid wall.
pub mod plate {
    use crate::contact::BodyId;

    /// The plate, the only body.
    pub const BODY: BodyId = BodyId::new(0);

    /// Width, m.
    pub const WIDTH: f64 = 0.08;
    /// Height, m.
    pub const HEIGHT: f64 = 0.04;
    /// Thickness, m.
    pub const THICKNESS: f64 = 0.01;
    /// Young's modulus, Pa.
    pub const YOUNGS_MODULUS: f64 = 1.0e4;
    /// Poisson's ratio.
    pub const POISSONS_RATIO: f64 = 0.0;
    /// Density, kg/m^3.
    pub const DENSITY: f64 = 1.0e4;
    /// Initial velocity, m/s.
    pub const INITIAL_VELOCITY: [f64; 2] = [0.1, -0.1];
    /// Elements along x and y.
    pub const ELEMENTS: (usize, usize) = (16, 8);
    /// Time step, s.
    pub const TIME_STEP: f64 = 0.005;
    /// Number of steps (to t = 0.2 s).
    pub const STEPS: usize = 40;
    /// The friction coefficients of the paper's three runs.
    pub const FRICTIONS: [f64; 3] = [0.0, 0.1, 0.4];
    /// Point A, the bottom-centre node (0.04, 0): node 8 of the mesh.
    pub const POINT_A: usize = 8;
}

/// Example 3: oblique impact of a plate with a round boundary.
pub mod round {
    use crate::contact::BodyId;

    /// The plate, the only body.
    pub const BODY: BodyId = BodyId::new(0);

    /// Width, m.
    pub const WIDTH: f64 = 0.1;
    /// Height at the centre line, m.
    pub const HEIGHT: f64 = 0.1;
    /// Radius of the bottom arc, m (centre (0, 0.25)).
    pub const RADIUS: f64 = 0.25;
    /// Thickness, m.
    pub const THICKNESS: f64 = 0.01;
    /// Young's modulus, Pa.
    pub const YOUNGS_MODULUS: f64 = 1.0e7;
    /// Poisson's ratio.
    pub const POISSONS_RATIO: f64 = 0.25;
    /// Density, kg/m^3.
    pub const DENSITY: f64 = 1.0e3;
    /// Initial velocity, m/s.
    pub const INITIAL_VELOCITY: [f64; 2] = [3.0, -5.0];
    /// Elements along x and y.
    pub const ELEMENTS: (usize, usize) = (8, 8);
    /// Friction coefficient.
    pub const FRICTION: f64 = 0.1;
    /// Time step, s.
    pub const TIME_STEP: f64 = 1.0e-5;
    /// Number of steps (to t = 3 ms).
    pub const STEPS: usize = 300;

    /// The bottom arc `y = 0.25 - sqrt(0.0625 - x^2)`.
    pub fn arc(x: f64) -> f64 {
        RADIUS - (RADIUS * RADIUS - x * x).sqrt()
    }
}

/// Example 1 with the given integrator (the paper's runs: `(gamma, beta)
/// = (0.5, 0.25)` and `(0.6, 0.3025)`).
///
/// Rod 1 (body 0) occupies `x in [-0.2, 0]` with nodes at `x = (i - 60) h`
/// and moves at +1 m/s; rod 2 (body 1) occupies `x in [0, 0.1]` with nodes
/// at `x = i h`. The 7 pairs couple rod 1's face node `(60, j)` with rod 2's
/// `(0, j)`, `j = 0..6` from `y = 0` up, with normal `(-1, 0)` (the outward
/// normal of rod 2) and `mu = 0.1`; `gap0 = 0` exactly.
pub fn rod_impact(integrator: KimKwak) -> Result<DynamicContactProblemBuilder, Error> {
    rod_impact_refined(integrator, 1)
}

/// Example 1 refined `refinement` times in each direction: `60 r x 6 r`
/// and `30 r x 6 r` elements of side `h / r`, `dt = 0.621 us / r` (the
/// same Courant number), `6 r + 1` face pairs (pair `j` at `y = j h_y / r`);
/// `refinement = 1` is [`rod_impact`] bit for bit (and `0` is taken as 1).
/// The mesh-convergence study of `docs/validation.md` runs it.
pub fn rod_impact_refined(
    integrator: KimKwak,
    refinement: usize,
) -> Result<DynamicContactProblemBuilder, Error> {
    use rods::*;
    let r = refinement.max(1);
    let h = ELEMENT_SIZE / r as f64;
    let (n1x, ny) = (ELEMENTS_1.0 * r, ELEMENTS_1.1 * r);
    let n2x = ELEMENTS_2.0 * r;
    let dy = WIDTH / ny as f64;
    // Node positions as multiples of h (not an interpolation between the
    // rods' ends), so that rod 1's face nodes sit at x = 0 exactly.
    let rod1 = Mesh::structured(n1x, ny, |i, j| [(i as f64 - n1x as f64) * h, j as f64 * dy])?;
    let rod2 = Mesh::structured(n2x, ny, |i, j| [i as f64 * h, j as f64 * dy])?;
    let steel = Material::plane_stress(
        Isotropic {
            youngs_modulus: YOUNGS_MODULUS,
            poissons_ratio: POISSONS_RATIO,
            density: DENSITY,
        },
        THICKNESS,
    )?;
    // Face node (n1x, j) of rod 1 against (0, j) of rod 2, from y = 0 up.
    let pairs = rod1
        .edge_nodes(Edge::Right)?
        .into_iter()
        .zip(rod2.edge_nodes(Edge::Left)?)
        .collect();
    let mut builder = DynamicContactProblem::builder();
    let rod_1 =
        builder.add_body(Body::new(rod1, steel).with_initial_velocity([INITIAL_VELOCITY, 0.0]));
    let rod_2 = builder.add_body(Body::new(rod2, steel));
    debug_assert_eq!((rod_1, rod_2), (ROD_1, ROD_2));
    Ok(builder
        .node_to_node(
            rod_1,
            rod_2,
            pairs,
            [-1.0, 0.0],
            Friction::coulomb(FRICTION)?,
        )
        .with_integrator(integrator)
        .with_time_step(TIME_STEP / r as f64))
}

/// Example 2 with friction coefficient `mu` (the paper's runs: 0, 0.1, 0.4).
///
/// The plate `[0, 0.08] x [0, 0.04]` (16 x 8 elements) moves at
/// (0.1, -0.1) m/s and touches the rigid wall `y = 0` with its 17 bottom
/// nodes (pairs numbered left to right); trapezoidal rule, `dt = 5 ms`.
pub fn oblique_plate(mu: f64) -> Result<DynamicContactProblemBuilder, Error> {
    oblique_plate_refined(mu, 1)
}

/// Example 2 refined `refinement` times in each direction: `16 r x 8 r`
/// elements, `dt = 5 ms / r` (the same Courant number), `16 r + 1` bottom
/// pairs; `refinement = 1` is [`oblique_plate`] (and `0` is taken as 1).
/// Used by the scaling benchmarks: 306 DOFs at `r = 1`, 1122 at 2, 4290 at
/// 4, 16 770 at 8, 66 306 at 16, 263 682 at 32.
pub fn oblique_plate_refined(
    mu: f64,
    refinement: usize,
) -> Result<DynamicContactProblemBuilder, Error> {
    use plate::*;
    let r = refinement.max(1);
    let (nx, ny) = ELEMENTS;
    let mesh = Mesh::rectangle([0.0, 0.0], [WIDTH, HEIGHT], nx * r, ny * r)?;
    let bottom = mesh.edge_nodes(Edge::Bottom)?;
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: YOUNGS_MODULUS,
            poissons_ratio: POISSONS_RATIO,
            density: DENSITY,
        },
        THICKNESS,
    )?;
    // `mu` stays a bare coefficient: an invalid one is reported by
    // `build()`, naming the request.
    let mut builder = DynamicContactProblem::builder();
    let plate = builder.add_body(Body::new(mesh, material).with_initial_velocity(INITIAL_VELOCITY));
    debug_assert_eq!(plate, BODY);
    Ok(builder
        .rigid_obstacle(Obstacle::floor(0.0)?, plate, bottom, mu)
        .with_integrator(KimKwak::trapezoidal())
        .with_time_step(TIME_STEP / r as f64))
}

/// Example 3.
///
/// An 8 x 8 mapped mesh: node `(i, j)` at `x = -0.05 + 0.0125 i`,
/// `y = (1 - j/8) y_arc(x) + (j/8) 0.1`; the 9 bottom nodes (pairs 0 to 8,
/// the paper's nodes 1 to 9, left to right) touch the wall `y = 0`, node 5
/// (pair 4) first; `mu = 0.1`, trapezoidal rule, `dt = 10 us`.
pub fn round_plate() -> Result<DynamicContactProblemBuilder, Error> {
    use round::*;
    let (nx, ny) = ELEMENTS;
    // Written out rather than `Mesh::mapped`, which interpolates x too and
    // would round the columns' abscissae differently.
    let mesh = Mesh::structured(nx, ny, |i, j| {
        let x = -0.5 * WIDTH + (WIDTH / nx as f64) * i as f64;
        let s = j as f64 / ny as f64;
        [x, (1.0 - s) * arc(x) + s * HEIGHT]
    })?;
    let bottom = mesh.edge_nodes(Edge::Bottom)?;
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: YOUNGS_MODULUS,
            poissons_ratio: POISSONS_RATIO,
            density: DENSITY,
        },
        THICKNESS,
    )?;
    let mut builder = DynamicContactProblem::builder();
    let plate = builder.add_body(Body::new(mesh, material).with_initial_velocity(INITIAL_VELOCITY));
    debug_assert_eq!(plate, BODY);
    Ok(builder
        .rigid_obstacle(
            Obstacle::floor(0.0)?,
            plate,
            bottom,
            Friction::coulomb(FRICTION)?,
        )
        .with_integrator(KimKwak::trapezoidal())
        .with_time_step(TIME_STEP))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's meshes are the mesh module's structured grids, with the
    /// node numbering and the coordinates (bit for bit) of the formulas in
    /// the documentation above.
    #[test]
    fn paper_meshes_are_structured_with_the_documented_nodes() {
        let rods = rod_impact(KimKwak::trapezoidal()).unwrap().build().unwrap();
        let (rod1, rod2) = (rods.bodies()[0].mesh(), rods.bodies()[1].mesh());
        assert_eq!(rod1.structured_size(), Some(rods::ELEMENTS_1));
        assert_eq!(rod2.structured_size(), Some(rods::ELEMENTS_2));
        let (h, dy) = (rods::ELEMENT_SIZE, rods::WIDTH / 6.0);
        for j in 0..=6 {
            for i in 0..=60 {
                let p = rod1.nodes()[j * 61 + i];
                assert_eq!(p, [(i as f64 - 60.0) * h, j as f64 * dy]);
            }
            for i in 0..=30 {
                assert_eq!(rod2.nodes()[j * 31 + i], [i as f64 * h, j as f64 * dy]);
            }
        }
        // The pairs are these two edges, zipped.
        let face1: Vec<_> = (0..=6).map(|j| j * 61 + 60).collect();
        let face2: Vec<_> = (0..=6).map(|j| j * 31).collect();
        assert_eq!(rod1.edge_nodes(Edge::Right).unwrap(), face1);
        assert_eq!(rod2.edge_nodes(Edge::Left).unwrap(), face2);

        let round = round_plate().unwrap().build().unwrap();
        let mesh = round.bodies()[0].mesh();
        assert_eq!(mesh.structured_size(), Some(round::ELEMENTS));
        for j in 0..=8 {
            for i in 0..=8 {
                let x = -0.05 + (0.1 / 8.0) * i as f64;
                let s = j as f64 / 8.0;
                let y = (1.0 - s) * round::arc(x) + s * round::HEIGHT;
                assert_eq!(mesh.nodes()[j * 9 + i], [x, y]);
            }
        }
    }
}
