//! The paper's three examples end to end, every run, without writing any
//! file: problem set-up (assembly, factorizations, contact operators) and
//! all time steps.
//!
//! `examples/rod_impact`: Example 1, both runs (undamped and damped), 242
//! steps each. `examples/oblique_plate`: Example 2 with mu = 0, 0.1, 0.4,
//! 40 steps each. `examples/round_plate`: Example 3, 300 steps.

use std::hint::black_box;
use std::time::Duration;

use contact2d::paper::{self, plate, rods, round};
use contact2d::prelude::*;
use criterion::{criterion_group, criterion_main, Criterion};

fn run(builder: contact2d::problem::DynamicContactProblemBuilder, steps: usize) -> f64 {
    let mut simulation = builder.build().unwrap();
    let t_end = steps as f64 * simulation.time_step();
    simulation.run_until(t_end, |_| {}).unwrap();
    assert_eq!(simulation.step_count(), steps);
    simulation.energies().total()
}

fn examples(c: &mut Criterion) {
    let mut group = c.benchmark_group("examples");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(4));
    group.bench_function("rod_impact", |b| {
        b.iter(|| {
            let undamped = run(
                paper::rod_impact(KimKwak::trapezoidal()).unwrap(),
                rods::STEPS,
            );
            let damped = KimKwak::new(rods::DAMPED_BETA, rods::DAMPED_GAMMA).unwrap();
            black_box(undamped + run(paper::rod_impact(damped).unwrap(), rods::STEPS))
        })
    });
    group.bench_function("oblique_plate", |b| {
        b.iter(|| {
            let total: f64 = plate::FRICTIONS
                .iter()
                .map(|&mu| run(paper::oblique_plate(mu).unwrap(), plate::STEPS))
                .sum();
            black_box(total)
        })
    });
    group.bench_function("round_plate", |b| {
        b.iter(|| black_box(run(paper::round_plate().unwrap(), round::STEPS)))
    });
    group.finish();
}

criterion_group!(benches, examples);
criterion_main!(benches);
