//! The static contact solve (`Simulation::solve_static`): a block resting
//! on a sticking floor under gravity, at about 1e4 and 1e5 degrees of
//! freedom. The issue asks that it cost about one factorization and one
//! LCP; `statics/solve/<DOFs>` times the whole call (factoring the
//! stiffness with the rigid modes pinned, the mixed LCP, the back
//! substitution), `statics/factor_only/<DOFs>` the same block fixed at its
//! bottom (no pair: one factorization, no LCP), so the difference is the
//! contact part. Each timed solve starts from the undeformed state
//! (restored from a checkpoint outside the timing), so that it measures a
//! first solve.
//!
//! Sizes are chosen with `CONTACT2D_BENCH_STATIC_ELEMENTS` (comma
//! separated elements along x; the block has half as many along y;
//! default `100,316`: 10,302 and 100,806 DOFs).

use std::hint::black_box;

use contact2d::prelude::*;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

fn sizes() -> Vec<usize> {
    std::env::var("CONTACT2D_BENCH_STATIC_ELEMENTS")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![100, 316])
}

fn block(nx: usize, contact: bool) -> Simulation {
    let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.1], nx, nx / 2).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let steel = Isotropic {
        youngs_modulus: 2e11,
        poissons_ratio: 0.3,
        density: 7800.0,
    };
    let body = Body::new(mesh, Material::plane_strain(steel, 1.0).unwrap());
    let mut builder = DynamicContactProblem::builder();
    if contact {
        let id = builder.add_body(body);
        builder = builder.rigid_obstacle(Obstacle::floor(0.0).unwrap(), id, bottom, 0.5);
    } else {
        builder.add_body(body.with_fixed_nodes(bottom));
    }
    builder
        .with_gravity([0.0, -9.81])
        .with_time_step(1e-5)
        .build()
        .unwrap()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("statics");
    group.sample_size(10);
    for nx in sizes() {
        for (name, contact) in [("solve", true), ("factor_only", false)] {
            let mut simulation = block(nx, contact);
            let dofs = simulation.dof_map().dof_count();
            // Every timed solve starts from the undeformed state (a solve
            // moves the simulation to the equilibrium, and a second solve
            // from there is a different, cheaper problem): the checkpoint
            // is restored outside the timing.
            let start = simulation.checkpoint();
            group.bench_with_input(BenchmarkId::new(name, dofs), &dofs, |b, _| {
                b.iter_custom(|iterations| {
                    let mut total = std::time::Duration::ZERO;
                    for _ in 0..iterations {
                        simulation.restore(&start).unwrap();
                        let t = std::time::Instant::now();
                        black_box(simulation.solve_static().unwrap().lcp_dimension);
                        total += t.elapsed();
                    }
                    total
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
