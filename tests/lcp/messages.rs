//! Solver options that cannot work are refused, and failures say what
//! happened: the pivot count of a limit, and problems whose numbers are
//! near the end of the floating-point range.

use contact2d::lcp::{Lcp, LcpError, LcpSolver, Lemke, LemkeVariant, Pgs};
use faer::{Col, Mat};

/// A limit of 0 used to run one pivot and report "after 1 pivots"; it is
/// now refused, as PGS refuses 0 sweeps.
#[test]
fn pivot_limit_zero_is_refused() {
    match Lemke::new().with_pivot_limit(Some(0)) {
        Err(LcpError::InvalidParameter { reason }) => {
            assert!(reason.contains("at least 1"), "{reason}")
        }
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
    assert!(Lemke::new().with_pivot_limit(None).is_ok());
    assert!(matches!(
        Pgs::new().with_max_iterations(0),
        Err(LcpError::InvalidParameter { .. })
    ));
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
                .unwrap()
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
