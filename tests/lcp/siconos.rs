//! Problems of Siconos's test collection (`tests/data/siconos`, see its
//! README): Lemke's method solves what Siconos's lexicographic Lemke
//! solves.

use crate::support::assert_solves;
use contact2d::contact::{ContactSolution, FrictionalContactLcp, PairStatus};
use contact2d::lcp::{
    read_fc2d_siconos, read_lcp_siconos, Lcp, LcpError, LcpSolution, LcpSolver, Lemke, LemkeVariant,
};
use faer::{Col, Mat};

fn siconos(name: &str) -> std::fs::File {
    let path = format!("{}/tests/data/siconos/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::File::open(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Issue 14: Siconos's lexicographic Lemke solves this in 126 pivots
/// (plus the first one of `z0`, which it does not count). Ours used to stop
/// at its pivot limit (block basis) or end on a ray after 93 pivots (dense
/// tableau): a column of the basis inverse entering the ratio test (a `w`
/// enters) held round-off entries of `1e-16` that counted as pivots, and in
/// the exactly degenerate rows of this problem they tied at ratio 0 (27
/// tied rows instead of the 7 of exact arithmetic at pivot 26). With the
/// round-off of such a column measured against the rows of the inverse,
/// both representations follow the pivot sequence of an exact-arithmetic
/// lexicographic Lemke (`fractions.Fraction`, `d = 1`) pivot for pivot:
/// 127 pivots.
#[test]
fn tobenna_solves() {
    let lcp = read_lcp_siconos(siconos("lcp_tobenna.dat")).unwrap();
    assert_eq!(lcp.dim(), 40);
    for variant in [LemkeVariant::Basis, LemkeVariant::Dense] {
        for retry in [false, true] {
            let s = Lemke::new()
                .with_variant(variant)
                .with_retry(retry)
                .solve(&lcp, None)
                .unwrap_or_else(|e| panic!("{variant:?}: {e}"));
            assert_solves(&lcp, &s, 1e-9);
            assert_eq!(s.pivots(), 127, "{variant:?}");
        }
    }
}

/// Murty's example (lower triangular, 1 on the diagonal, 2 below, q = -1)
/// needs `2^n` pivots.
fn murty(n: usize) -> Lcp {
    let m = Mat::from_fn(n, n, |i, j| {
        if i == j {
            1.0
        } else if j < i {
            2.0
        } else {
            0.0
        }
    });
    Lcp::new(m, Col::from_fn(n, |_| -1.0)).unwrap()
}

/// At n = 12 the default limit (1000 pivots) stops it; with the limit
/// raised it solves.
#[test]
fn murty_12_solves_with_a_raised_limit() {
    let lcp = murty(12);
    assert!(matches!(
        Lemke::new().solve(&lcp, None),
        Err(LcpError::PivotLimit { pivots: 1000, .. })
    ));
    let s = Lemke::new()
        .with_pivot_limit(Some(1 << 13))
        .solve(&lcp, None)
        .unwrap();
    eprintln!("murty 12: {} pivots", s.pivots());
    assert_solves(&lcp, &s, 1e-9);
}

/// The slider-crank problems of Siconos (2 contacts) solve as frictional
/// LCPs, and the result satisfies Coulomb's law in Siconos's variables
/// (`u = W r + q` with the file's `W`, which is symmetric only to a
/// relative 1e-6; the frictional LCP reads its upper blocks).
#[test]
fn fc2d_slider_crank_solves_with_coulomb() {
    for name in [
        "FC2D_SliderCrankLagrangian00000.dat",
        "FC2D_SliderCrankLagrangian00001.dat",
    ] {
        let p = read_fc2d_siconos(siconos(name)).unwrap();
        let nc = p.contacts();
        let (w, q) = p.normal_tangential();
        let f = FrictionalContactLcp::new(w.as_ref(), q.as_ref(), &p.mu).unwrap();
        let mut sol = LcpSolution::new();
        Lemke::new()
            .solve_into(f.lcp(), &mut sol, false)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_solves(f.lcp(), &sol, 1e-9);
        let mut c = ContactSolution::default();
        f.contact_solution(&sol, &mut c);
        // r in Siconos order, u = W r + q.
        let mut r = vec![0.0; 2 * nc];
        for j in 0..nc {
            r[2 * j] = c.normal_force[j];
            r[2 * j + 1] = c.tangential_force[j];
        }
        let rmax = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut any_contact = false;
        for j in 0..nc {
            let (un, ut) = [2 * j, 2 * j + 1]
                .map(|i| {
                    let mut v = p.q[i];
                    let mut s = p.q[i].abs();
                    for (k, rk) in r.iter().enumerate() {
                        v += p.w[(i, k)] * rk;
                        s += (p.w[(i, k)] * rk).abs();
                    }
                    (v, s)
                })
                .into();
            let (rn, rt, mu) = (r[2 * j], r[2 * j + 1], p.mu[j]);
            let tol = 1e-5;
            assert!(rn >= 0.0, "{name} contact {j}: r_n = {rn}");
            assert!(un.0 >= -tol * un.1, "{name} contact {j}: u_n = {}", un.0);
            assert!(
                (rn * un.0).abs() <= tol * rmax * un.1,
                "{name} {j}: r_n u_n"
            );
            assert!(
                rt.abs() <= mu * rn * (1.0 + 1e-9) + 1e-12 * rmax,
                "{name} {j}: cone"
            );
            if rn > 1e-9 * rmax {
                any_contact = true;
                if rt.abs() < mu * rn * (1.0 - 1e-6) {
                    assert!(
                        ut.0.abs() <= tol * ut.1,
                        "{name} {j}: sticks but u_t = {}",
                        ut.0
                    );
                    assert_eq!(c.status[j], PairStatus::Stick);
                } else {
                    assert!(
                        ut.0 * rt <= tol * ut.1 * rt.abs(),
                        "{name} {j}: u_t r_t > 0"
                    );
                }
            }
        }
        assert!(any_contact, "{name}: no contact is active");
    }
}

/// A granular flow on a wall (667 contacts, Siconos's sparse storage):
/// read in CI; the matrix is the file's 3822 nonzeros, each contact has
/// mu = 0.5.
#[test]
fn fc2d_granular_flow_sparse_file_is_read() {
    let p = read_fc2d_siconos(siconos("fc2d_granularflowonwall_00667_00000.dat")).unwrap();
    assert_eq!(p.contacts(), 667);
    assert_eq!(p.w.nrows(), 1334);
    let nonzeros = (0..1334)
        .flat_map(|j| (0..1334).map(move |i| (i, j)))
        .filter(|&(i, j)| p.w[(i, j)] != 0.0)
        .count();
    assert_eq!(nonzeros, 3822);
    assert_eq!(p.w[(0, 0)], 856.713);
    assert_eq!(p.w[(649, 0)], -454.43);
    assert!(p.mu.iter().all(|&m| m == 0.5));
}

/// The same problem solved as the frictional contact LCP (n = 2001):
/// 824 pivots, residual 1.7e-13 (14 s in release on a loaded machine, so
/// not in CI): `cargo test --release --test lcp granular -- --ignored`.
#[test]
#[ignore = "slow (about 10 s in release)"]
fn fc2d_granular_flow_solves() {
    let p = read_fc2d_siconos(siconos("fc2d_granularflowonwall_00667_00000.dat")).unwrap();
    let (w, q) = p.normal_tangential();
    let f = FrictionalContactLcp::new(w.as_ref(), q.as_ref(), &p.mu).unwrap();
    let sol = Lemke::new().solve(f.lcp(), None).unwrap();
    assert_solves(f.lcp(), &sol, 1e-9);
}
