//! Lemke (both basis representations) and PGS on random SPD and frictional
//! contact LCPs from fixed seeds.
//!
//! `cargo bench --bench lemke`; the pivot and sweep counts of every case are
//! printed to stderr once, so that per-pivot times can be derived from the
//! medians.

use std::hint::black_box;
use std::time::Duration;

use contact2d::contact::FrictionalContactLcp;
use contact2d::lcp::{Lcp, LcpSolution, LcpSolver, Lemke, LemkeVariant, Pgs};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use faer::Col;

#[path = "../tests/support/random_lcp.rs"]
mod random_lcp;

use random_lcp::{frictional_data_from, spd_by_product, Gaps, Rng};

fn spd_lcp(n: usize, seed: u64) -> Lcp {
    let mut rng = Rng(seed);
    let a = spd_by_product(n, &mut rng, 0.1);
    let q = Col::from_fn(n, |_| rng.range(-1.0, 1.0));
    Lcp::new(a, q).expect("valid")
}

/// `Q` SPD of size about 1e-8 m/N, `Rn, Rt` about 1e-3 m, `mu` in [0, 0.3].
fn frictional(nc: usize, seed: u64) -> FrictionalContactLcp {
    let mut rng = Rng(seed);
    let q = spd_by_product(2 * nc, &mut rng, 0.5);
    frictional_data_from(q, &mut rng, 0.3, Gaps::Mixed, 0).lcp()
}

fn solvers() -> Vec<(&'static str, Box<dyn LcpSolver>)> {
    vec![
        (
            "lemke_basis",
            Box::new(Lemke::new().with_variant(LemkeVariant::Basis)),
        ),
        (
            "lemke_dense",
            Box::new(Lemke::new().with_variant(LemkeVariant::Dense)),
        ),
        ("pgs", Box::new(Pgs::new())),
    ]
}

fn run(c: &mut Criterion, group: &str, cases: &[(usize, Lcp)]) {
    let mut g = c.benchmark_group(group);
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    for (name, mut solver) in solvers() {
        for (size, lcp) in cases {
            let mut sol = LcpSolution::new();
            match solver.solve_into(lcp, &mut sol, false) {
                Ok(()) => eprintln!(
                    "{group}/{name}/{size}: n = {}, pivots = {}, sweeps = {}, basic z = {}, residual = {:.1e}",
                    lcp.dim(),
                    sol.pivots(),
                    sol.iterations(),
                    sol.basic_z().iter().filter(|b| **b).count(),
                    sol.residual()
                ),
                Err(e) => {
                    eprintln!("{group}/{name}/{size}: n = {}: {e} (not timed)", lcp.dim());
                    continue;
                }
            }
            g.bench_with_input(BenchmarkId::new(name, size), lcp, |b, lcp| {
                b.iter(|| solver.solve_into(lcp, &mut sol, false).is_ok())
            });
            if name == "lemke_basis" {
                // A warm start from the solution itself: equilibration, one
                // factorization and the verification, no pivot. The
                // difference to the cold solve is the cost of the pivots.
                g.bench_with_input(BenchmarkId::new("lemke_warm", size), lcp, |b, lcp| {
                    b.iter(|| solver.solve_into(lcp, &mut sol, true).is_ok())
                });
            }
        }
    }
    g.finish();
}

fn bench_spd(c: &mut Criterion) {
    let cases: Vec<(usize, Lcp)> = [30, 90, 300, 900]
        .iter()
        .map(|&n| (n, spd_lcp(n, 1000 + n as u64)))
        .collect();
    run(c, "spd", &cases);
}

fn bench_frictional(c: &mut Criterion) {
    let cases: Vec<(usize, Lcp)> = [10, 30, 100, 300]
        .iter()
        .map(|&nc| (nc, frictional(nc, 2000 + nc as u64).lcp().clone()))
        .collect();
    run(c, "frictional", &cases);
}

/// The LCP of every step of Example 3 (the last one solved in each step),
/// from a run with the default solver.
fn round_plate_sequence() -> Vec<Lcp> {
    let mut simulation = contact2d::paper::round_plate().unwrap().build().unwrap();
    let mut sequence = Vec::new();
    let t_end = contact2d::paper::round::STEPS as f64 * contact2d::paper::round::TIME_STEP;
    simulation
        .run_until(t_end, |s| {
            if let Some(lcp) = s.last_lcp() {
                sequence.push(lcp.clone());
            }
        })
        .unwrap();
    sequence
}

/// The whole sequence solved cold (each LCP from scratch) and warm (each
/// from the previous solution), by Lemke and by block PGS.
fn bench_round_plate_sequence(c: &mut Criterion) {
    let sequence = round_plate_sequence();
    let mut g = c.benchmark_group("sequence/round_plate");
    g.sample_size(20);
    for (name, mut solver) in [
        ("lemke", Box::new(Lemke::default()) as Box<dyn LcpSolver>),
        ("pgs", Box::new(Pgs::default())),
    ] {
        for warm in [false, true] {
            let label = format!("{name}_{}", if warm { "warm" } else { "cold" });
            let mut solution = LcpSolution::new();
            g.bench_function(label.as_str(), |b| {
                b.iter(|| {
                    let mut work = 0;
                    for lcp in &sequence {
                        solver.solve_into(lcp, &mut solution, warm).unwrap();
                        work += solution.pivots() + solution.iterations();
                    }
                    black_box(work)
                })
            });
            // Report the work per LCP once (criterion prints the times).
            let mut counts: Vec<usize> = sequence
                .iter()
                .map(|lcp| {
                    solver.solve_into(lcp, &mut solution, warm).unwrap();
                    solution.pivots() + solution.iterations()
                })
                .collect();
            counts.sort_unstable();
            eprintln!(
                "sequence/round_plate/{label}: {} LCPs, pivots or sweeps per LCP: median {}, max {}, total {}",
                counts.len(),
                counts[counts.len() / 2],
                counts[counts.len() - 1],
                counts.iter().sum::<usize>()
            );
        }
    }
    g.finish();
}

criterion_group!(
    benches,
    bench_spd,
    bench_frictional,
    bench_round_plate_sequence
);
criterion_main!(benches);
