//! The stages of [`DynamicContactProblemBuilder::build`](super::DynamicContactProblemBuilder::build),
//! in the order it runs them: the settings checked, the degrees of freedom
//! and prescribed motions, the loads' nodal forces, the contact set, the
//! initial state, the strain-free adjustment of initial penetrations, and
//! the matrices and damping the integrator is built from. Each stage takes
//! what the ones before it made and returns plain data.

use super::loads::{self, CompiledLoad};
use super::motion::{MotionDriver, MovingDof};
use super::{
    adjust, penetration, validate, Body, InitialAdjustment, Load, PairRequest, ProblemError,
};
use crate::assembly::{BodyRef, DofMap, MassMatrix, SystemMatrices};
use crate::contact::{ContactSet, Counterpart, Obstacle};
use crate::integrator::{IntegratorError, RayleighDamping};
use crate::lcp::LcpSolver;
use crate::Error;

/// The bodies with the builder's Rayleigh damping given to those that have
/// none of their own, each checked; the time step if any (none: a problem
/// for static solves only, which cannot start from equilibrium, since that
/// starts dynamics), the builder's gravity and the solver's settings
/// ([`LcpSolver::check_settings`]) checked.
pub(super) fn checked_bodies(
    bodies: Vec<Body>,
    rayleigh_damping: Option<[f64; 2]>,
    time_step: Option<f64>,
    start_from_equilibrium: bool,
    gravity: Option<[f64; 2]>,
    solver: Option<&dyn LcpSolver>,
) -> Result<(Vec<Body>, Option<f64>), Error> {
    let bodies: Vec<Body> = bodies
        .into_iter()
        .map(|body| match (body.rayleigh_damping(), rayleigh_damping) {
            (None, Some([a, b])) => body.with_rayleigh_damping(a, b),
            _ => body,
        })
        .collect();
    if bodies.is_empty() {
        return Err(ProblemError::NoBodies.into());
    }
    match time_step {
        None if start_from_equilibrium => return Err(ProblemError::MissingTimeStep.into()),
        Some(dt) if !(dt.is_finite() && dt > 0.0) => {
            return Err(IntegratorError::InvalidTimeStep(dt).into())
        }
        _ => {}
    }
    for (b, body) in bodies.iter().enumerate() {
        body.validate(b)?;
    }
    if let Some(acceleration) = gravity {
        if !acceleration.iter().all(|v| v.is_finite()) {
            return Err(ProblemError::InvalidGravity {
                body: None,
                acceleration,
            }
            .into());
        }
    }
    if let Some(solver) = solver {
        solver.check_settings()?;
    }
    Ok((bodies, time_step))
}

/// The degrees of freedom: fixed and prescribed displacements eliminated in
/// the DOF map, and the DOFs that prescribed motions drive (eliminated at
/// zero like fixed ones; the motion driver carries their values, see
/// `motion.rs`), each driven by one motion only.
pub(super) fn degrees_of_freedom(
    bodies: &[Body],
) -> Result<(DofMap, Vec<MovingDof>, Vec<super::TimeFunction>), Error> {
    let nodes_per_body: Vec<usize> = bodies.iter().map(|b| b.mesh().node_count()).collect();
    let mut dof_map = DofMap::new(&nodes_per_body);
    for (b, body) in bodies.iter().enumerate() {
        for &(node, component, value) in body.prescribed() {
            dof_map.prescribe(b, node, component, value)?;
        }
    }
    let mut moving = Vec::new();
    let mut times = Vec::new();
    for (b, body) in bodies.iter().enumerate() {
        for (index, motion) in body.motions().iter().enumerate() {
            let nodes = motion.resolve(b, index, body.mesh())?;
            times.push(motion.time.clone());
            for node in nodes {
                for component in (0..2).filter(|&c| motion.components[c]) {
                    let global = dof_map.global_dof(b, node, component)?;
                    if dof_map.free_index(global).is_none() {
                        return Err(ProblemError::ConflictingPrescription {
                            body: b,
                            node,
                            component,
                        }
                        .into());
                    }
                    dof_map.prescribe(b, node, component, 0.0)?;
                    moving.push(MovingDof {
                        body: b,
                        node,
                        component,
                        amplitude: motion.amplitude[component],
                        kind: motion.kind,
                        time: times.len() - 1,
                    });
                }
            }
        }
    }
    Ok((dof_map, moving, times))
}

/// What the builder was asked for besides the bodies: the obstacles, the
/// contact requests and the gravity of the bodies that have none.
pub(super) struct Requests<'a> {
    pub(super) obstacles: &'a [Obstacle],
    pub(super) pairs: &'a [PairRequest],
    pub(super) gravity: Option<[f64; 2]>,
}

/// What is made from the bodies' meshes, and made again when the
/// adjustment moves their nodes: the contact set, the request each pair
/// came from, and the loads' nodal forces.
pub(super) struct MeshProducts {
    pub(super) contact: ContactSet,
    pub(super) request_of_pair: Vec<usize>,
    pub(super) loads: Vec<CompiledLoad>,
}

/// The contact set of the requests on the bodies' current meshes, and the
/// nodal forces of every body's loads and of gravity (its own, or the
/// builder's), formed once: loads are constant vectors times functions of
/// time.
pub(super) fn mesh_products(
    bodies: &[Body],
    requests: &Requests<'_>,
    dof_map: &DofMap,
) -> Result<MeshProducts, Error> {
    let (contact, request_of_pair) =
        validate::contact_set(bodies, requests.obstacles, requests.pairs, dof_map)?;
    let mut loads = Vec::new();
    for (b, body) in bodies.iter().enumerate() {
        let offset = dof_map.body_dof_range(b).start;
        let (mesh, material) = (body.mesh(), body.material());
        if let Some(g) = body.gravity().or(requests.gravity) {
            let weight = Load::acceleration(g);
            loads.push(loads::compile_load(
                &weight,
                b,
                usize::MAX,
                mesh,
                material,
                offset,
            )?);
        }
        for (index, load) in body.loads().iter().enumerate() {
            loads.push(loads::compile_load(load, b, index, mesh, material, offset)?);
        }
    }
    Ok(MeshProducts {
        contact,
        request_of_pair,
        loads,
    })
}

/// The displacement and velocity at `t = 0` over all DOFs: the bodies'
/// initial fields, with the prescribed displacements (at rest).
pub(super) fn initial_state(bodies: &[Body], dof_map: &DofMap) -> (Vec<f64>, Vec<f64>) {
    let mut displacement = vec![0.0; dof_map.dof_count()];
    let mut velocity = vec![0.0; dof_map.dof_count()];
    for (b, body) in bodies.iter().enumerate() {
        let range = dof_map.body_dof_range(b);
        body.initial_displacement_into(&mut displacement[range.clone()]);
        body.initial_velocity_into(&mut velocity[range]);
    }
    for (dof, value) in dof_map.prescribed() {
        displacement[dof] = value;
        velocity[dof] = 0.0;
    }
    (displacement, velocity)
}

/// The strain-free adjustment of initial penetrations: the gaps of the
/// contact set updated to the initial displacement say which nodes to
/// move; the meshes change, and the contact set and the loads are made
/// again from them. Returns the moves.
pub(super) fn adjust_initial_penetrations(
    bodies: &mut [Body],
    requests: &Requests<'_>,
    dof_map: &DofMap,
    displacement: &[f64],
    products: &mut MeshProducts,
) -> Result<Vec<InitialAdjustment>, Error> {
    products.contact.update(displacement);
    let penetrating = penetration::initial_penetrations(
        bodies,
        &products.contact,
        &products.request_of_pair,
        dof_map,
        displacement,
    );
    let moves = adjust::adjust_penetrations(bodies, &products.contact, &penetrating)?;
    *products = mesh_products(bodies, requests, dof_map)?;
    Ok(moves)
}

/// The nodes the redistributed mass takes the mass off: the first node of
/// every pair, and both nodes of a node-to-node pair (none for the other
/// mass matrices); per body, per node.
pub(super) fn massless_nodes(
    bodies: &[Body],
    contact: &ContactSet,
    mass: MassMatrix,
) -> Vec<Vec<bool>> {
    let mut massless: Vec<Vec<bool>> = bodies
        .iter()
        .map(|b| vec![false; b.mesh().node_count()])
        .collect();
    if mass == MassMatrix::Redistributed {
        for pair in contact.pairs() {
            massless[pair.node.body][pair.node.node] = true;
            if let Counterpart::Node { node, .. } = pair.counterpart {
                massless[node.body][node.node] = true;
            }
        }
    }
    massless
}

/// The motion driver of the moving DOFs (none if no motion is prescribed),
/// with their values at `t = 0` written into the initial state (`dt` is
/// `None` for a problem of static solves only).
pub(super) fn motion_driver(
    bodies: &[Body],
    dof_map: &DofMap,
    mass: MassMatrix,
    massless: &[Vec<bool>],
    moving: (Vec<MovingDof>, Vec<super::TimeFunction>),
    dt: Option<f64>,
    state: (&mut [f64], &mut [f64]),
) -> Result<Option<MotionDriver>, Error> {
    let (moving, times) = moving;
    if moving.is_empty() {
        return Ok(None);
    }
    let driver = MotionDriver::new(bodies, dof_map, mass, massless, &moving, times, dt)?;
    driver.write(&driver.u, state.0);
    driver.write(&driver.v, state.1);
    Ok(Some(driver))
}

/// `K` and `M` on the free DOFs, with the mass matrix the integrator asks
/// for (the redistributed one from the massless nodes), and each body's
/// Rayleigh damping.
pub(super) fn matrices(
    bodies: &[Body],
    dof_map: &DofMap,
    mass: MassMatrix,
    massless: &[Vec<bool>],
) -> Result<(SystemMatrices, RayleighDamping), Error> {
    let body_refs: Vec<BodyRef<'_>> = bodies
        .iter()
        .map(|b| BodyRef {
            mesh: b.mesh(),
            material: b.material(),
        })
        .collect();
    let matrices = if mass == MassMatrix::Redistributed {
        let contact_nodes: Vec<(usize, usize)> = massless
            .iter()
            .enumerate()
            .flat_map(|(b, nodes)| {
                nodes
                    .iter()
                    .enumerate()
                    .filter(|(_, &m)| m)
                    .map(move |(n, _)| (b, n))
            })
            .collect();
        SystemMatrices::assemble_redistributed(&body_refs, dof_map, &contact_nodes)?
    } else {
        SystemMatrices::assemble(&body_refs, dof_map, mass)?
    };
    let coefficients: Vec<[f64; 2]> = bodies
        .iter()
        .map(|b| b.rayleigh_damping().unwrap_or([0.0, 0.0]))
        .collect();
    let damping = RayleighDamping::per_body(dof_map, &coefficients)?;
    Ok((matrices, damping))
}
