//! One time step of Example 2 (refined), with contact active, against one
//! plain step of the same mesh without any contact pair: the ratio of the
//! two is the cost of the contact machinery.
//!
//! `step/contact/<DOFs>`: the plate with mu = 0.4 at t = 0.02 s, (nearly)
//! all 16 r + 1 bottom pairs in contact (an LCP, the impulses and a second LCP each
//! step). `step/plain/<DOFs>`: the same plate and time step in free flight
//! (no pairs), so the step is the plain Kim–Kwak/Newmark update: one sparse
//! product and one solve with the same kind of `M*` factor.
//!
//! `step/surface/<method>/<DOFs>` and `step/surface_plain/<DOFs>`: a block
//! sliding on a longer block with non-matching meshes
//! (`examples/common/sliding.rs`), a surface contact with one pair per
//! slave node, every slave node sliding (its rows change at every step),
//! against the same two blocks without the pair. Refinements from
//! `CONTACT2D_BENCH_SURFACE` (default `1,2,3`: about 1.1e3, 4.4e3 and 1e4
//! DOFs, 33 to 97 slave nodes); the method is `NodeToSegment`, and
//! `Mortar` too once it builds.
//!
//! `step_kinds/<plain|contact>/<T3|Q4>_<DOFs>`: Example 2's plate (steel,
//! 8 x 4 cm) on `32 r x 16 r` cells of Q4, or the same nodes as T3 (each
//! cell split in two), for refinements r = 1, 2, 4: in free flight at
//! Example 2's velocity (`plain`), and resting under gravity on a rigid
//! floor from rest, every bottom node a frictional pair (`contact`: the
//! pairs closed are printed): the cost of a step of a triangle mesh against
//! a quadrilateral mesh of the same nodes.
//!
//! Each iteration restores a checkpoint taken at t = 0.02 s and times the
//! `step()` call alone. Refinements are chosen with the environment variable
//! `CONTACT2D_BENCH_REFINEMENTS` (comma separated, default `1,2,4,8`).

use std::hint::black_box;
use std::time::{Duration, Instant};

use contact2d::element::ElementKind;
use contact2d::paper;
use contact2d::prelude::*;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

#[path = "../examples/common/sliding.rs"]
mod sliding;

#[path = "support/kind_meshes.rs"]
mod kind_meshes;

fn refinements(variable: &str, default: &[usize]) -> Vec<usize> {
    std::env::var(variable)
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| default.to_vec())
}

/// The refined plate in free flight: the same mesh, material, velocity
/// and time step, no contact pair.
fn free_plate(refinement: usize) -> Simulation {
    use contact2d::paper::plate::*;
    let (nx, ny) = ELEMENTS;
    let mesh = Mesh::rectangle(
        [0.0, 0.0],
        [WIDTH, HEIGHT],
        nx * refinement,
        ny * refinement,
    )
    .unwrap();
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: YOUNGS_MODULUS,
            poissons_ratio: POISSONS_RATIO,
            density: DENSITY,
        },
        THICKNESS,
    )
    .unwrap();
    DynamicContactProblem::builder()
        .body(Body::new(mesh, material).with_initial_velocity(INITIAL_VELOCITY))
        .with_time_step(TIME_STEP / refinement as f64)
        .build()
        .unwrap()
}

fn time_steps(simulation: &mut Simulation, iterations: u64) -> Duration {
    let checkpoint = simulation.checkpoint();
    let mut total = Duration::ZERO;
    for _ in 0..iterations {
        simulation.restore(&checkpoint).unwrap();
        let started = Instant::now();
        black_box(simulation.step().unwrap());
        total += started.elapsed();
    }
    simulation.restore(&checkpoint).unwrap();
    total
}

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(3));
    for r in refinements("CONTACT2D_BENCH_REFINEMENTS", &[1, 2, 4, 8]) {
        let mut contact = paper::oblique_plate_refined(0.4, r)
            .unwrap()
            .build()
            .unwrap();
        let t_active = 0.02;
        contact.run_until(t_active, |_| {}).unwrap();
        let pairs = contact.contact().len();
        let active = contact
            .last_step()
            .contact
            .status
            .iter()
            .filter(|s| **s != PairStatus::Open)
            .count();
        // Nearly all bottom pairs are in contact at this time (on fine meshes
        // a few corner nodes may lift off).
        assert!(
            10 * active >= 9 * pairs,
            "{active} of {pairs} pairs in contact at t = {t_active}"
        );
        eprintln!(
            "refinement {r}: {} DOFs, {active} of {pairs} pairs in contact",
            contact.displacement().len()
        );
        let dofs = contact.displacement().len();
        group.bench_function(BenchmarkId::new("contact", dofs), |b| {
            b.iter_custom(|iterations| time_steps(&mut contact, iterations))
        });
        let mut plain = free_plate(r);
        plain.run_until(t_active, |_| {}).unwrap();
        group.bench_function(BenchmarkId::new("plain", dofs), |b| {
            b.iter_custom(|iterations| time_steps(&mut plain, iterations))
        });
    }
    group.finish();
}

/// The sliding blocks, 10 steps into the sliding (every slave node in
/// contact).
fn sliding_at_work(r: usize, method: SurfaceMethod, contact: bool) -> Option<Simulation> {
    let mut simulation = match sliding::sliding_blocks(r, method, contact) {
        Ok(simulation) => simulation,
        // Mortar is refused until its kernel is plugged in.
        Err(error) => {
            eprintln!("{} not benchmarked: {error}", method.name());
            return None;
        }
    };
    for _ in 0..10 {
        simulation.step().unwrap();
    }
    Some(simulation)
}

fn surface(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(3));
    for r in refinements("CONTACT2D_BENCH_SURFACE", &[1, 2, 3]) {
        let mut dofs = 0;
        for method in [SurfaceMethod::NodeToSegment, SurfaceMethod::Mortar] {
            let Some(mut contact) = sliding_at_work(r, method, true) else {
                continue;
            };
            dofs = contact.displacement().len();
            let closed = contact
                .last_step()
                .contact
                .status
                .iter()
                .filter(|s| **s != PairStatus::Open)
                .count();
            eprintln!(
                "surface, refinement {r}, {}: {dofs} DOFs, {closed} of {} pairs in contact",
                method.name(),
                contact.contact().len()
            );
            group.bench_function(
                BenchmarkId::new(format!("surface/{}", method.name()), dofs),
                |b| b.iter_custom(|iterations| time_steps(&mut contact, iterations)),
            );
        }
        if let Some(mut plain) = sliding_at_work(r, SurfaceMethod::NodeToSegment, false) {
            group.bench_function(BenchmarkId::new("surface_plain", dofs), |b| {
                b.iter_custom(|iterations| time_steps(&mut plain, iterations))
            });
        }
    }
    group.finish();
}

/// Example 2's plate on `32 r x 16 r` cells of `kind`: in free flight, or
/// put on a floor at rest under gravity.
fn kind_plate(kind: ElementKind, r: usize, contact: bool) -> Simulation {
    use contact2d::paper::plate::*;
    let mesh = kind_meshes::rectangle_of(kind, WIDTH, HEIGHT, 32 * r, 16 * r);
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: YOUNGS_MODULUS,
            poissons_ratio: POISSONS_RATIO,
            density: DENSITY,
        },
        THICKNESS,
    )
    .unwrap();
    let bottom = mesh.node_set("bottom").unwrap().to_vec();
    let builder = DynamicContactProblem::builder().with_time_step(TIME_STEP / r as f64);
    if contact {
        builder
            .body(Body::new(mesh, material).with_gravity([0.0, -9.81]))
            .rigid_obstacle(Obstacle::floor(0.0).unwrap(), 0, bottom, 0.4)
            .build()
            .unwrap()
    } else {
        builder
            .body(Body::new(mesh, material).with_initial_velocity(INITIAL_VELOCITY))
            .build()
            .unwrap()
    }
}

fn kinds(c: &mut Criterion) {
    let mut group = c.benchmark_group("step_kinds");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(3));
    for r in refinements("CONTACT2D_BENCH_KIND_REFINEMENTS", &[1, 2, 4]) {
        for kind in [ElementKind::Quadrilateral4, ElementKind::Triangle3] {
            for contact in [false, true] {
                let mut simulation = kind_plate(kind, r, contact);
                // A few steps in, off the initial state.
                for _ in 0..5 {
                    simulation.step().unwrap();
                }
                let closed = simulation
                    .last_step()
                    .contact
                    .status
                    .iter()
                    .filter(|s| **s != PairStatus::Open)
                    .count();
                let id = format!("{}_{}", kind.name(), simulation.displacement().len());
                eprintln!(
                    "{id}: {} elements, {closed} of {} pairs closed",
                    simulation.bodies()[0].mesh().element_count(),
                    simulation.contact().len()
                );
                let name = if contact { "contact" } else { "plain" };
                group.bench_function(BenchmarkId::new(name, id), |b| {
                    b.iter_custom(|iterations| time_steps(&mut simulation, iterations))
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, step, surface, kinds);
criterion_main!(benches);
