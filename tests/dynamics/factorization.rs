//! The two factorizations of `M*` and `M` (envelope and sparse) give the
//! same simulation to round-off, and `Auto` picks the envelope one for the
//! paper's small meshes and the sparse one for a large mesh.

use contact2d::paper;
use contact2d::prelude::*;

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

fn compare(
    name: &str,
    build: impl Fn() -> contact2d::problem::DynamicContactProblemBuilder,
    steps: usize,
) {
    let with_factorization = |factorization| {
        let builder = build();
        let settings = builder
            .integrator_settings()
            .with_factorization(factorization);
        builder.with_integrator(settings).build().unwrap()
    };
    let mut envelope = with_factorization(Factorization::Envelope);
    let mut sparse = with_factorization(Factorization::Sparse);
    assert_eq!(
        envelope.integrator().factorization_used(),
        Factorization::Envelope
    );
    assert_eq!(
        sparse.integrator().factorization_used(),
        Factorization::Sparse
    );
    let auto = build().build().unwrap();
    assert_eq!(
        auto.integrator().factorization_used(),
        Factorization::Envelope,
        "{name}: Auto takes the envelope factorization"
    );
    for step in 1..=steps {
        envelope.step().unwrap();
        sparse.step().unwrap();
        let scale = max_abs(sparse.displacement());
        for (a, b) in envelope.displacement().iter().zip(sparse.displacement()) {
            assert!(
                (a - b).abs() <= 1e-10 * scale,
                "{name}, step {step}: displacement"
            );
        }
        let (pe, ps) = (
            &envelope.last_step().contact.normal_force,
            &sparse.last_step().contact.normal_force,
        );
        let force_scale = max_abs(ps).max(1e-300);
        for (a, b) in pe.iter().zip(ps) {
            assert!(
                (a - b).abs() <= 1e-8 * force_scale,
                "{name}, step {step}: Pn"
            );
        }
        assert_eq!(
            envelope.last_step().contact.status,
            sparse.last_step().contact.status,
            "{name}, step {step}: statuses"
        );
        let (ee, es) = (envelope.energies(), sparse.energies());
        assert!(
            (ee.total() - es.total()).abs() <= 1e-10 * es.total().abs(),
            "{name}: energy"
        );
    }
}

#[test]
fn envelope_and_sparse_factorizations_give_the_same_runs() {
    compare("oblique plate", || paper::oblique_plate(0.4).unwrap(), 40);
    compare("round plate", || paper::round_plate().unwrap(), 300);
    compare(
        "rods (damped)",
        || {
            paper::rod_impact(
                KimKwak::new(paper::rods::DAMPED_BETA, paper::rods::DAMPED_GAMMA).unwrap(),
            )
            .unwrap()
        },
        242,
    );
}

#[test]
fn auto_takes_the_sparse_factorization_on_a_large_mesh() {
    let simulation = paper::oblique_plate_refined(0.4, 4)
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(
        simulation.integrator().factorization_used(),
        Factorization::Sparse
    );
}
