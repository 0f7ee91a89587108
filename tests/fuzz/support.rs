//! The runner shared by every property, and strategies for "user numbers".

use proptest::prelude::*;
use proptest::test_runner::{
    Config, RngAlgorithm, RngSeed, TestCaseError, TestError, TestRng, TestRunner,
};

/// The case count of the long (ignored) runs: `FUZZ_CASES`, default 100,000.
pub fn long_cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(100_000)
}

/// The seed of a long run: `FUZZ_SEED` if set (to replay a failure),
/// otherwise a new one each run, from the standard library's randomly keyed
/// hasher (no extra dependency).
pub fn long_seed() -> u64 {
    if let Some(seed) = std::env::var("FUZZ_SEED")
        .ok()
        .and_then(|s| s.trim().parse().ok())
    {
        return seed;
    }
    use std::hash::{BuildHasher, Hasher};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u128(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos()),
    );
    h.finish()
}

/// Run `test` on `cases` inputs drawn from `strategy`; a failure (an
/// `Err` or a panic, which proptest catches) is shrunk and reported by
/// panicking with the minimal input.
///
/// `seed`: `None` for the same inputs on every run (the CI runs, so that CI
/// does not fail at random on a case no one has looked at yet); the long
/// runs pass a new seed each time ([`long_seed`]). A failure of a seeded
/// run is reproducible: the panic message gives the seed (replay with
/// `FUZZ_SEED=<seed>` and at least as many cases), and the message, the
/// seed and the minimal input are also written to
/// `target/tmp/fuzz-failures/<module>-<test>-<seed>.txt`, so that a failure in a
/// long run whose output scrolled away or was cut is not lost.
pub fn check<S: Strategy>(
    name: &str,
    cases: u32,
    seed: Option<u64>,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S::Value: std::fmt::Debug,
{
    // `name` is the module path of the test, crate first: the test's own
    // name without the crate is what `cargo test --exact` matches.
    let name = name.split_once("::").map_or(name, |(_, test)| test);
    let config = Config {
        cases,
        // Proptest's own persistence (a regressions file next to the
        // source) is off: the regressions found are kept as explicit tests
        // instead, and a seeded run is replayed with `FUZZ_SEED`.
        failure_persistence: None,
        max_shrink_iters: 2_000,
        rng_seed: seed.map_or(RngSeed::Random, RngSeed::Fixed),
        ..Config::default()
    };
    let mut runner = match seed {
        None => TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha)),
        Some(_) => TestRunner::new(config),
    };
    if let Err(e) = runner.run(&strategy, test) {
        let replay = match seed {
            Some(seed) => format!(
                "seed {seed}: replay with FUZZ_SEED={seed} FUZZ_CASES={cases} \
                 cargo test --release --test fuzz {name} -- --ignored --exact"
            ),
            None => "deterministic run (replays as it is)".to_string(),
        };
        let input = match &e {
            TestError::Fail(_, value) => format!("{value:#?}"),
            TestError::Abort(_) => "(aborted, no input)".to_string(),
        };
        let report = format!("{name}: {e}\n{replay}\nminimal input:\n{input}\n");
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
        let file = dir.join(format!(
            "{}-{}.txt",
            name.replace("::", "-"),
            seed.unwrap_or(0)
        ));
        let saved = std::fs::create_dir_all(&dir)
            .and_then(|()| std::fs::write(&file, &report))
            .map_or_else(
                |err| format!("(not saved: {err})"),
                |()| format!("saved in {}", file.display()),
            );
        panic!("{report}{saved}");
    }
}

/// A CI test with `$ci` cases and an ignored long test with
/// [`long_cases`] cases for the same property.
macro_rules! fuzz {
    ($name:ident, $long:ident, $ci:expr, $strategy:expr, $prop:expr) => {
        #[test]
        fn $name() {
            crate::support::check(
                concat!(module_path!(), "::", stringify!($name)),
                $ci,
                None,
                $strategy,
                $prop,
            )
        }
        #[test]
        #[ignore = "long fuzz run: FUZZ_CASES=100000 cargo test --release --test fuzz -- --ignored"]
        fn $long() {
            crate::support::check(
                concat!(module_path!(), "::", stringify!($long)),
                crate::support::long_cases(),
                Some(crate::support::long_seed()),
                $strategy,
                $prop,
            )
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
