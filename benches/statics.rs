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
//!
//! `statics/hertz_static_only/<DOFs>` times what a user of a static model
//! waits for: the build and one `solve_static` of the Hertz model of
//! `examples/hertz.rs` on the elastic block (node-to-segment), built
//! without a time step (static only: no dynamics matrix factored);
//! `statics/hertz_with_time_step/<DOFs>` the same with a time step, the
//! build factoring `M*` and `M` as dynamics need. `n` elements on Hertz's
//! half-width from `CONTACT2D_BENCH_HERTZ_N` (default 80: 77,456 DOFs, the
//! size of GetFEM's Hertz model).

use std::hint::black_box;

use contact2d::prelude::*;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

#[path = "../examples/common/hertz.rs"]
#[allow(dead_code)]
mod hertz;

/// Elements on Hertz's half-width of the Hertz case.
fn hertz_elements() -> usize {
    std::env::var("CONTACT2D_BENCH_HERTZ_N")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(80)
}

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
    let n = hertz_elements();
    let foundation = hertz::Foundation::ElasticBlock {
        method: SurfaceMethod::NodeToSegment,
        ratio: 1.3,
    };
    let dofs = hertz::builder(n, foundation)
        .0
        .build()
        .unwrap()
        .dof_map()
        .dof_count();
    for (name, time_step) in [
        ("hertz_static_only", None),
        ("hertz_with_time_step", Some(1.0)),
    ] {
        group.bench_with_input(BenchmarkId::new(name, dofs), &dofs, |b, _| {
            b.iter_custom(|iterations| {
                let mut total = std::time::Duration::ZERO;
                for _ in 0..iterations {
                    // The model's description is made outside the timing.
                    let (mut builder, _) = hertz::builder(n, foundation);
                    if let Some(dt) = time_step {
                        builder = builder.with_time_step(dt);
                    }
                    let t = std::time::Instant::now();
                    let mut simulation = builder.build().unwrap();
                    black_box(simulation.solve_static().unwrap().lcp_dimension);
                    total += t.elapsed();
                }
                total
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
