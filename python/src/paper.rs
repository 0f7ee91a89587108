//! The paper's three problems (`contact2d::paper`) as `Problem`s, so that
//! a Python user can change one setting and build. Each is the same
//! description as the Rust builder of `contact2d::paper`, request for
//! request (`tests/test_paper.py` checks that the simulations agree bit
//! for bit).

use contact2d::contact::Obstacle;
use contact2d::integrator::KimKwak;
use contact2d::material::{Isotropic, Material};
use contact2d::mesh::{Edge, Mesh};
use contact2d::paper::{plate, rods, round};
use contact2d::problem::Body;
use pyo3::prelude::*;

use crate::errors::OrRaise;
use crate::problem::{PyProblem, Request};
use crate::settings::PyKimKwak;
use crate::simulation::PySimulation;

fn material(
    youngs_modulus: f64,
    poissons_ratio: f64,
    density: f64,
    thickness: f64,
) -> PyResult<Material> {
    Material::plane_stress(
        Isotropic {
            youngs_modulus,
            poissons_ratio,
            density,
        },
        thickness,
    )
    .or_raise()
}

/// rod_impact(integrator=None, refinement=1) -> Problem
///
/// Example 1 of Kim & Kwak (1996): two steel rods (20 cm and 10 cm, 2 cm
/// wide, 1 mm thick), the long one moving at 1 m/s onto the other,
/// node-to-node contact with mu = 0.1, time step 0.621 us (242 steps to
/// 150.3 us). ``integrator`` defaults to ``KimKwak.trapezoidal()``;
/// ``refinement`` divides the element size and the time step.
#[pyfunction]
#[pyo3(signature = (integrator = None, refinement = 1))]
pub fn rod_impact(integrator: Option<PyKimKwak>, refinement: i64) -> PyResult<PyProblem> {
    use rods::*;
    let r = crate::arrays::natural(refinement, "rod_impact: refinement")?.max(1);
    let h = ELEMENT_SIZE / r as f64;
    let (n1x, ny) = (ELEMENTS_1.0 * r, ELEMENTS_1.1 * r);
    let n2x = ELEMENTS_2.0 * r;
    let dy = WIDTH / ny as f64;
    let rod1 = Mesh::structured(n1x, ny, |i, j| [(i as f64 - n1x as f64) * h, j as f64 * dy])
        .or_raise()?;
    let rod2 = Mesh::structured(n2x, ny, |i, j| [i as f64 * h, j as f64 * dy]).or_raise()?;
    let steel = material(YOUNGS_MODULUS, POISSONS_RATIO, DENSITY, THICKNESS)?;
    let pairs = rod1
        .edge_nodes(Edge::Right)
        .or_raise()?
        .into_iter()
        .zip(rod2.edge_nodes(Edge::Left).or_raise()?)
        .collect();
    let problem = PyProblem {
        bodies: vec![
            Body::new(rod1, steel).with_initial_velocity([INITIAL_VELOCITY, 0.0]),
            Body::new(rod2, steel),
        ],
        requests: vec![Request::Nodes {
            first: ROD_1.index(),
            second: ROD_2.index(),
            pairs,
            normal: [-1.0, 0.0],
            friction: FRICTION,
        }],
        integrator: integrator.map_or(KimKwak::trapezoidal(), |k| k.inner),
        time_step: Some(TIME_STEP / r as f64),
        ..PyProblem::default()
    };
    Ok(problem)
}

/// oblique_plate(mu, refinement=1) -> Problem
///
/// Example 2: a soft plate (8 cm x 4 cm, E = 10 kPa, rho = 10^4 kg/m^3,
/// 1 cm thick, 16 x 8 elements) thrown at (0.1, -0.1) m/s onto the floor
/// y = 0 that its 17 bottom nodes touch at t = 0, with friction ``mu``;
/// trapezoidal rule, time step 5 ms (40 steps to 0.2 s). Point A, the
/// bottom centre, is node 8 (and pair 8).
#[pyfunction]
#[pyo3(signature = (mu, refinement = 1))]
pub fn oblique_plate(mu: f64, refinement: i64) -> PyResult<PyProblem> {
    use plate::*;
    let r = crate::arrays::natural(refinement, "oblique_plate: refinement")?.max(1);
    let (nx, ny) = ELEMENTS;
    let mesh = Mesh::rectangle([0.0, 0.0], [WIDTH, HEIGHT], nx * r, ny * r).or_raise()?;
    let bottom = mesh.edge_nodes(Edge::Bottom).or_raise()?;
    let rubber = material(YOUNGS_MODULUS, POISSONS_RATIO, DENSITY, THICKNESS)?;
    Ok(PyProblem {
        bodies: vec![Body::new(mesh, rubber).with_initial_velocity(INITIAL_VELOCITY)],
        requests: vec![Request::Obstacle {
            obstacle: Obstacle::floor(0.0).or_raise()?,
            body: BODY.index(),
            nodes: bottom,
            friction: mu,
        }],
        integrator: KimKwak::trapezoidal(),
        time_step: Some(TIME_STEP / r as f64),
        ..PyProblem::default()
    })
}

/// round_plate() -> Problem
///
/// Example 3: a plate with a circular bottom (radius 25 cm; 10 cm x 10
/// cm, 8 x 8 elements, E = 10 MPa, nu = 0.25) thrown at (3, -5) m/s onto
/// the floor, mu = 0.1, time step 10 us (300 steps to 3 ms).
#[pyfunction]
pub fn round_plate() -> PyResult<PyProblem> {
    use round::*;
    let (nx, ny) = ELEMENTS;
    let mesh = Mesh::structured(nx, ny, |i, j| {
        let x = -0.5 * WIDTH + (WIDTH / nx as f64) * i as f64;
        let s = j as f64 / ny as f64;
        [x, (1.0 - s) * arc(x) + s * HEIGHT]
    })
    .or_raise()?;
    let bottom = mesh.edge_nodes(Edge::Bottom).or_raise()?;
    let plate = material(YOUNGS_MODULUS, POISSONS_RATIO, DENSITY, THICKNESS)?;
    Ok(PyProblem {
        bodies: vec![Body::new(mesh, plate).with_initial_velocity(INITIAL_VELOCITY)],
        requests: vec![Request::Obstacle {
            obstacle: Obstacle::floor(0.0).or_raise()?,
            body: BODY.index(),
            nodes: bottom,
            friction: FRICTION,
        }],
        integrator: KimKwak::trapezoidal(),
        time_step: Some(TIME_STEP),
        ..PyProblem::default()
    })
}

/// _rust_paper_simulation(name, mu=0.0) -> Simulation
///
/// The simulation of the Rust crate's own builder of a paper problem
/// ("rod_impact", "oblique_plate", "round_plate"), for the tests that
/// compare it with the Python description.
#[pyfunction]
#[pyo3(signature = (name, mu = 0.0))]
pub fn _rust_paper_simulation(py: Python<'_>, name: &str, mu: f64) -> PyResult<PySimulation> {
    let builder = match name {
        "rod_impact" => contact2d::paper::rod_impact(KimKwak::trapezoidal()),
        "oblique_plate" => contact2d::paper::oblique_plate(mu),
        "round_plate" => contact2d::paper::round_plate(),
        other => {
            return Err(crate::errors::input_error(format!(
                "no paper problem {other:?}"
            )))
        }
    }
    .or_raise()?;
    let simulation = py.detach(move || builder.build()).or_raise()?;
    Ok(PySimulation::new(simulation))
}

/// The paper's constants used by the Python examples.
pub fn constants(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add("PLATE_STEPS", plate::STEPS)?;
    module.add("PLATE_TIME_STEP", plate::TIME_STEP)?;
    module.add("PLATE_POINT_A", plate::POINT_A)?;
    module.add(
        "PLATE_INITIAL_VELOCITY",
        (plate::INITIAL_VELOCITY[0], plate::INITIAL_VELOCITY[1]),
    )?;
    module.add("PLATE_WIDTH", plate::WIDTH)?;
    module.add("PLATE_HEIGHT", plate::HEIGHT)?;
    module.add("ROD_STEPS", rods::STEPS)?;
    module.add("ROUND_STEPS", round::STEPS)?;
    module.add("ROUND_TIME_STEP", round::TIME_STEP)?;
    Ok(())
}
