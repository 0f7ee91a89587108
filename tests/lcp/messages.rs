//! Solver options that cannot work are refused, and failures say what
//! happened: the pivot count of a limit, and problems whose numbers are
//! near the end of the floating-point range.

use contact2d::lcp::{Lcp, LcpError, LcpSolver, Lemke, LemkeVariant, Pgs};
use faer::{Col, Mat};

/// A limit of 0 used to run one pivot and report "after 1 pivots"; it is
/// now refused, as PGS refuses 0 sweeps: by `check_settings` and by every
/// solve, with the setting's name and value (a string before 0.2).
#[test]
fn pivot_limit_zero_is_refused() {
    let lcp = Lcp::new(Mat::identity(2, 2), Col::from_fn(2, |_| -1.0)).unwrap();
    let mut lemke = Lemke::new().with_pivot_limit(Some(0));
    assert_eq!(lemke.pivot_limit(), Some(0));
    for result in [lemke.check_settings(), lemke.solve(&lcp, None).map(|_| ())] {
        match result {
            Err(LcpError::InvalidParameter { name, value }) => {
                assert_eq!((name, value), ("Lemke::pivot_limit", 0.0))
            }
            other => panic!("expected InvalidParameter, got {other:?}"),
        }
    }
    let lemke = Lemke::new().with_pivot_limit(None);
    assert!(lemke.check_settings().is_ok());
    assert_eq!(lemke.pivot_limit(), None);
    assert_eq!(lemke.pivot_limit_for(10), 1000);
    assert_eq!(lemke.pivot_limit_for(30), 1500);
    assert_eq!(
        Lemke::new().with_pivot_limit(Some(7)).pivot_limit_for(30),
        7
    );
    let mut pgs = Pgs::new().with_max_iterations(0);
    for result in [pgs.check_settings(), pgs.solve(&lcp, None).map(|_| ())] {
        assert!(matches!(
            result,
            Err(LcpError::InvalidParameter {
                name: "Pgs::max_iterations",
                ..
            })
        ));
    }
}

/// Every setting of `Lemke` and `Pgs` out of its range is refused by
/// `check_settings` and by `solve`, naming the setting and its value;
/// every getter returns what was set.
#[test]
fn settings_out_of_range_are_refused_by_name() {
    let lcp = Lcp::new(Mat::identity(2, 2), Col::from_fn(2, |_| -1.0)).unwrap();
    let lemke_cases: [(Lemke, &str, f64); 8] = [
        (Lemke::new().with_tolerance(0.0), "Lemke::tolerance", 0.0),
        (Lemke::new().with_tolerance(1.0), "Lemke::tolerance", 1.0),
        (
            Lemke::new().with_pivot_tolerance(2.0),
            "Lemke::pivot_tolerance",
            2.0,
        ),
        (
            Lemke::new().with_degeneracy_tolerance(-1e-3),
            "Lemke::degeneracy_tolerance",
            -1e-3,
        ),
        (
            Lemke::new().with_degeneracy_tolerance(f64::INFINITY),
            "Lemke::degeneracy_tolerance",
            f64::INFINITY,
        ),
        (
            Lemke::new().with_covering_vector(vec![1.0, 0.0]),
            "Lemke::covering_vector",
            0.0,
        ),
        (
            Lemke::new().with_covering_vector(vec![-2.0, 1.0]),
            "Lemke::covering_vector",
            -2.0,
        ),
        (
            Lemke::new().with_covering_vector(vec![1.0, f64::INFINITY]),
            "Lemke::covering_vector",
            f64::INFINITY,
        ),
    ];
    for (mut solver, expected_name, expected_value) in lemke_cases {
        for result in [
            solver.check_settings(),
            solver.solve(&lcp, None).map(|_| ()),
        ] {
            match result {
                Err(LcpError::InvalidParameter { name, value }) => {
                    assert_eq!((name, value), (expected_name, expected_value))
                }
                other => panic!("{expected_name}: expected InvalidParameter, got {other:?}"),
            }
        }
    }
    // NaN: compared by its class, not by equality.
    let mut nan = Lemke::new().with_covering_vector(vec![f64::NAN, 1.0]);
    assert!(matches!(
        nan.solve(&lcp, None),
        Err(LcpError::InvalidParameter { name: "Lemke::covering_vector", value }) if value.is_nan()
    ));
    let pgs_cases: [(Pgs, &str, f64); 5] = [
        (Pgs::new().with_relaxation(0.0), "Pgs::relaxation", 0.0),
        (Pgs::new().with_relaxation(2.0), "Pgs::relaxation", 2.0),
        (Pgs::new().with_tolerance(0.0), "Pgs::tolerance", 0.0),
        (Pgs::new().with_tolerance(1.5), "Pgs::tolerance", 1.5),
        (
            Pgs::new().with_max_iterations(0),
            "Pgs::max_iterations",
            0.0,
        ),
    ];
    for (mut solver, expected_name, expected_value) in pgs_cases {
        for result in [
            solver.check_settings(),
            solver.solve(&lcp, None).map(|_| ()),
        ] {
            match result {
                Err(LcpError::InvalidParameter { name, value }) => {
                    assert_eq!((name, value), (expected_name, expected_value))
                }
                other => panic!("{expected_name}: expected InvalidParameter, got {other:?}"),
            }
        }
    }
    let mut nan = Pgs::new().with_relaxation(f64::NAN);
    assert!(matches!(
        nan.solve(&lcp, None),
        Err(LcpError::InvalidParameter { name: "Pgs::relaxation", value }) if value.is_nan()
    ));
    // The message names the setting and its value.
    let message = Lemke::new()
        .with_tolerance(2.0)
        .check_settings()
        .unwrap_err()
        .to_string();
    assert!(message.contains("Lemke::tolerance = 2e0"), "{message}");
    // Getters: every setting reads back.
    let lemke = Lemke::new()
        .with_covering_vector(vec![1.0, 2.0])
        .with_pivot_limit(Some(12))
        .with_tolerance(1e-8)
        .with_pivot_tolerance(1e-10)
        .with_degeneracy_tolerance(1e-12)
        .with_variant(LemkeVariant::Dense)
        .with_retry(false)
        .with_warm_pivoting(false);
    assert_eq!(lemke.covering_vector(), Some(&[1.0, 2.0][..]));
    assert_eq!(lemke.pivot_limit(), Some(12));
    assert_eq!(lemke.tolerance(), 1e-8);
    assert_eq!(lemke.pivot_tolerance(), 1e-10);
    assert_eq!(lemke.degeneracy_tolerance(), 1e-12);
    assert_eq!(lemke.variant(), LemkeVariant::Dense);
    assert!(!lemke.retry() && !lemke.warm_pivoting());
    assert!(lemke.check_settings().is_ok());
    let defaults = Lemke::new();
    assert_eq!(defaults.covering_vector(), None);
    assert_eq!(
        (
            defaults.tolerance(),
            defaults.pivot_tolerance(),
            defaults.degeneracy_tolerance()
        ),
        (1e-9, 1e-11, 1e-11)
    );
    assert!(defaults.retry() && defaults.warm_pivoting());
    let pgs = Pgs::new()
        .with_relaxation(1.5)
        .with_tolerance(1e-10)
        .with_max_iterations(5);
    assert_eq!(
        (pgs.relaxation(), pgs.tolerance(), pgs.max_iterations()),
        (1.5, 1e-10, 5)
    );
    assert!(pgs.check_settings().is_ok());
}

/// A limit of 1 stops after exactly one pivot, on both representations.
#[test]
fn pivot_limit_counts_exactly() {
    // A lower-triangular P-matrix that needs more than one pivot.
    let n = 4;
    let a = Mat::from_fn(n, n, |i, j| {
        if i == j {
            1.0
        } else if i > j {
            2.0
        } else {
            0.0
        }
    });
    let lcp = Lcp::new(a, Col::from_fn(n, |_| -1.0)).unwrap();
    for variant in [LemkeVariant::Basis, LemkeVariant::Dense] {
        for limit in [1usize, 2, 3] {
            let err = Lemke::new()
                .with_variant(variant)
                .with_pivot_limit(Some(limit))
                .solve(&lcp, None)
                .unwrap_err();
            match err {
                LcpError::PivotLimit { pivots, .. } => assert_eq!(pivots, limit, "{variant:?}"),
                other => panic!("{variant:?}, limit {limit}: {other}"),
            }
            assert!(err_text(limit).contains(&format!("after {limit} pivots")));
        }
    }
}

fn err_text(limit: usize) -> String {
    LcpError::PivotLimit {
        pivots: limit,
        residual: 1.0,
    }
    .to_string()
}

/// A positive definite LCP with entries near `f64::MAX` (it has the
/// solution `z = (1, 0)`): the sums of the verification on the original
/// data overflow. It was reported as "ended on a ray"; now every solver
/// says that the numbers overflow and that the problem should be rescaled,
/// and none returns an unverified success.
#[test]
fn huge_entries_overflow_error() {
    let big = 1.7e308;
    let a = Mat::from_fn(2, 2, |i, j| if i == j { big } else { 0.5 * big });
    let q = Col::from_fn(2, |i| [-big, -0.5 * big][i]);
    let lcp = Lcp::new(a, q).unwrap();
    let mut solvers: Vec<Box<dyn LcpSolver>> = vec![
        Box::new(Lemke::new()),
        Box::new(Lemke::new().with_variant(LemkeVariant::Dense)),
        Box::new(Pgs::new()),
    ];
    for s in &mut solvers {
        match s.solve(&lcp, None) {
            Err(e @ LcpError::Overflow { .. }) => {
                let text = e.to_string();
                assert!(text.contains("overflow"), "{text}");
                assert!(text.contains("rescale"), "{text}");
            }
            other => panic!("{}: {other:?}", s.name()),
        }
    }
    // The same problem divided by 2^1000 solves (the advice works).
    let small = Lcp::new(
        Mat::from_fn(2, 2, |i, j| lcp.matrix()[(i, j)] * 2f64.powi(-1000)),
        Col::from_fn(2, |i| lcp.q()[i] * 2f64.powi(-1000)),
    )
    .unwrap();
    let sol = Lemke::new().solve(&small, None).unwrap();
    assert!((sol.z()[0] - 1.0).abs() <= 1e-12 && sol.z()[1].abs() <= 1e-12);
}
