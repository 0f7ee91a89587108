//! The runner shared by every property, and strategies for "user numbers".

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};

/// The case count of the long (ignored) runs: `FUZZ_CASES`, default 100,000.
pub fn long_cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(100_000)
}

/// Run `test` on `cases` inputs drawn from `strategy`; a failure (an
/// `Err` or a panic, which proptest catches) is shrunk and reported by
/// panicking with the minimal input.
///
/// `deterministic`: the same inputs on every run (the CI runs, so that CI
/// does not fail at random on a case no one has looked at yet); the long
/// runs draw new inputs each time.
pub fn check<S: Strategy>(
    cases: u32,
    deterministic: bool,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S::Value: std::fmt::Debug,
{
    let config = Config {
        cases,
        // The regressions found are kept as explicit tests instead.
        failure_persistence: None,
        max_shrink_iters: 2_000,
        ..Config::default()
    };
    let mut runner = if deterministic {
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
    } else {
        TestRunner::new(config)
    };
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{e}");
    }
}

/// A CI test with `$ci` cases and an ignored long test with
/// [`long_cases`] cases for the same property.
macro_rules! fuzz {
    ($name:ident, $long:ident, $ci:expr, $strategy:expr, $prop:expr) => {
        #[test]
        fn $name() {
            crate::support::check($ci, true, $strategy, $prop)
        }
        #[test]
        #[ignore = "long fuzz run: FUZZ_CASES=100000 cargo test --release --test fuzz -- --ignored"]
        fn $long() {
            crate::support::check(crate::support::long_cases(), false, $strategy, $prop)
        }
    };
}

/// Numbers a user might pass, right or wrong: special values (zero, signed
/// zero, NaN, infinities, extremes, subnormals), ordinary magnitudes of
/// both signs, and any bit pattern.
pub fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => prop::sample::select(vec![
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
            1e-300,
            1e300,
            1e-16,
            1.0,
            -1.0,
            0.5,
            0.49999999999999994,
            -0.9999999999999999,
        ]),
        3 => -2.0..2.0f64,
        3 => (-30.0..30.0f64, any::<bool>()).prop_map(|(e, neg)| {
            let v = 10f64.powf(e);
            if neg { -v } else { v }
        }),
        1 => any::<f64>(),
    ]
}

/// Element or division counts: small ones, zero, and ones too large to
/// count or allocate. Mid-range counts (1e4 x 1e4) are left out: they are
/// valid, and would build a mesh of a hundred million nodes.
pub fn count() -> impl Strategy<Value = usize> {
    prop_oneof![
        6 => 0..6usize,
        1 => prop::sample::select(vec![usize::MAX, usize::MAX / 2, 1usize << 40, 1usize << 33]),
    ]
}

/// `Err` unless every value is finite.
pub fn finite(what: &str, values: impl IntoIterator<Item = f64>) -> Result<(), TestCaseError> {
    for v in values {
        if !v.is_finite() {
            return Err(TestCaseError::fail(format!("{what}: {v} is not finite")));
        }
    }
    Ok(())
}
