//! Regression cases of Lemke's method: LCPs that once failed verification.
//!
//! The rod impact of Example 1, just after the rods separate, gives small
//! frictional LCPs whose gaps are all open and one of whose `Rt` is pure
//! round-off (`-7.3e-21` next to lengths of `1e-9 .. 9e-7`: physically zero
//! by symmetry). Lemke's degeneracy tolerance, relative to the step of the
//! last pivot, tied that row with `z0`, `z0` left and the row was set to
//! zero; the verification, which measures every row against its own terms
//! at the solution, saw `Sp = -7.3e-21` as a 100% violation. The solver now
//! repairs such a terminal basis by pivoting on from it.

use crate::support::*;
use contact2d::contact::{ContactSolution, FrictionalContactLcp};
use contact2d::lcp::{
    read_lcp_json, residual, Lcp, LcpError, LcpSolution, LcpSolver, Lemke, LemkeVariant, Pgs,
};
use faer::{Col, Mat};

fn read(name: &str) -> Lcp {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    read_lcp_json(std::fs::File::open(&path).expect("test data")).expect("valid LCP")
}

/// Every configuration of the solver: both basis representations, with
/// and without retry.
fn lemke_variants() -> Vec<(String, Lemke)> {
    let mut v = Vec::new();
    for variant in [LemkeVariant::Basis, LemkeVariant::Dense] {
        for retry in [true, false] {
            v.push((
                format!("{variant:?}, retry {retry}"),
                Lemke::new().with_variant(variant).with_retry(retry),
            ));
        }
    }
    v
}

/// The exact solution of a frictional LCP whose gaps are all open:
/// `Pn = Tp = 0`, `Sm_j = max(0, -Rt_j)`.
fn open_solution(lcp: &Lcp) -> (Vec<f64>, Vec<f64>) {
    let n = lcp.dim();
    let q = lcp.q();
    let mut z = vec![0.0; n];
    for j in 0..n / 3 {
        z[3 * j + 2] = (-q[3 * j + 1]).max(0.0);
    }
    let mut w = vec![0.0; n];
    lcp.compute_w(&z, &mut w).unwrap();
    (z, w)
}

/// Lengths `s_L = max |q|` and forces `s_F = s_L / max |Q|` of a frictional
/// LCP in block order read from a file (`Q`: the `Pn`, `Tp` columns of the
/// `gap`, `Sp` rows).
fn scales(lcp: &Lcp) -> (f64, f64) {
    let n = lcp.dim();
    let a = lcp.matrix();
    let sl = (0..n).fold(0.0f64, |m, i| m.max(lcp.q()[i].abs()));
    let mut qmax: f64 = 0.0;
    for i in (0..n).filter(|i| i % 3 != 2) {
        for k in (0..n).filter(|k| k % 3 != 2) {
            qmax = qmax.max(a[(i, k)].abs());
        }
    }
    (sl, sl / qmax)
}

#[test]
fn rod_impact_lcps_are_solved_by_every_variant() {
    for name in ["rod_impact_step73.json", "rod_impact_step79.json"] {
        let lcp = read(name);
        let n = lcp.dim();
        assert_eq!(n, 21);
        let q = lcp.q();
        // The data: every gap open, and one Rt of round-off size.
        assert!((0..7).all(|j| q[3 * j] > 0.0));
        let (sl, sf) = scales(&lcp);
        let tiny = (0..7).filter(|&j| q[3 * j + 1].abs() < 1e-12 * sl).count();
        assert_eq!(tiny, 1, "{name}");
        let (ze, we) = open_solution(&lcp);
        assert_eq!(residual(&lcp, &ze, &we), 0.0, "{name}: exact solution");
        for (label, mut solver) in lemke_variants() {
            let sol = solver
                .solve(&lcp, None)
                .unwrap_or_else(|e| panic!("{name}, {label}: {e}"));
            assert_solves(&lcp, &sol, 1e-12);
            assert!(
                sol.pivots() <= 12,
                "{name}, {label}: {} pivots",
                sol.pivots()
            );
            let (z, w) = (sol.z(), sol.w());
            let a = lcp.matrix();
            for j in 0..7 {
                let mu = a[(3 * j + 2, 3 * j)];
                let pn = z[3 * j];
                let pt = 2.0 * z[3 * j + 1] - mu * pn;
                let gap = w[3 * j];
                let slip = w[3 * j + 1] - z[3 * j + 2];
                let ctx = format!("{name}, {label}, pair {j}");
                assert!(pn.abs() <= 1e-14 * sf, "{ctx}: Pn = {pn:e}");
                assert!(pt.abs() <= 1e-14 * sf, "{ctx}: Pt = {pt:e}");
                assert!((gap - we[3 * j]).abs() <= 1e-14 * sl, "{ctx}: gap {gap:e}");
                // slip3 = Sp - Sm = Rt exactly for an open pair.
                assert!(
                    (slip - q[3 * j + 1]).abs() <= 1e-14 * sl,
                    "{ctx}: slip {slip:e}"
                );
                // (Sm itself is not unique on an open pair: any Sm >=
                // max(0, -Rt) with Sp = Sm + Rt solves it.)
            }
        }
        // Block PGS solves it too (in one sweep); both agree.
        let blocks = lcp.clone().with_blocks(vec![3; 7]).unwrap();
        let p = Pgs::new().solve(&blocks, None).unwrap();
        assert_solves(&blocks, &p, 1e-12);
        assert_eq!(p.iterations(), 1, "{name}");
        for j in 0..7 {
            assert_eq!(p.z()[3 * j], 0.0);
            let slip = p.w()[3 * j + 1] - p.z()[3 * j + 2];
            assert!((slip - q[3 * j + 1]).abs() <= 1e-14 * sl);
        }
    }
}

#[test]
fn roundoff_rt_of_either_sign_and_any_size() {
    // The middle pair's Rt of step 73 replaced by values from far below
    // round-off to well above it, of both signs.
    let lcp = read("rod_impact_step73.json");
    let n = lcp.dim();
    for v in [
        0.0, 7.3e-21, -7.3e-21, -7.3e-30, -7.3e-25, -7.3e-18, -7.3e-15, -7.3e-12, -7.3e-9, 7.3e-12,
    ] {
        let mut q = lcp.q().to_owned();
        q[10] = v;
        let modified = Lcp::new(lcp.matrix().to_owned(), q)
            .unwrap()
            .with_covering_vector(lcp.covering_vector().unwrap().to_vec())
            .unwrap();
        for (label, mut solver) in lemke_variants() {
            let sol = solver
                .solve(&modified, None)
                .unwrap_or_else(|e| panic!("Rt = {v:e}, {label}: {e}"));
            assert_solves(&modified, &sol, 1e-12);
            assert!(
                sol.pivots() <= 12,
                "Rt = {v:e}, {label}: {} pivots",
                sol.pivots()
            );
            let slip = sol.w()[10] - sol.z()[11];
            assert!(
                (slip - v).abs() <= 1e-12 * v.abs().max(1e-30),
                "Rt = {v:e}: slip {slip:e}"
            );
            assert!((0..n).step_by(3).all(|i| sol.z()[i] == 0.0));
        }
    }
}

#[test]
fn rod_impact_lcp_in_other_units() {
    // (s A, s q) and (D1 A D2, D1 q): solved, and the same solution after
    // mapping back (z = D2 z').
    let lcp = read("rod_impact_step79.json");
    let n = lcp.dim();
    let reference = Lemke::new().solve(&lcp, None).unwrap();
    let mut rng = Rng(79);
    for case in 0..8 {
        let (d1, d2): (Vec<f64>, Vec<f64>) = if case == 0 {
            (vec![1e6; n], vec![1.0; n])
        } else {
            (
                (0..n).map(|_| 10f64.powf(rng.range(-4.0, 4.0))).collect(),
                (0..n).map(|_| 10f64.powf(rng.range(-4.0, 4.0))).collect(),
            )
        };
        let m = Mat::from_fn(n, n, |i, j| d1[i] * lcp.matrix()[(i, j)] * d2[j]);
        let q = Col::from_fn(n, |i| d1[i] * lcp.q()[i]);
        let scaled = Lcp::new(m, q).unwrap();
        let sol = Lemke::new()
            .solve(&scaled, None)
            .unwrap_or_else(|e| panic!("case {case}: {e}"));
        assert_solves(&scaled, &sol, 1e-12);
        for j in 0..7 {
            let pn = d2[3 * j] * sol.z()[3 * j];
            assert!(pn.abs() <= 1e-14 * reference.z().iter().fold(1e-300f64, |a, b| a.max(*b)));
            let gap = sol.w()[3 * j] / d1[3 * j];
            assert!((gap - reference.w()[3 * j]).abs() <= 1e-12 * lcp.q()[3 * j].abs());
        }
    }
}

#[test]
fn rod_impact_lcps_warm_started() {
    // From the previous step's basis (the other file) and from its own.
    let (a, b) = (
        read("rod_impact_step73.json"),
        read("rod_impact_step79.json"),
    );
    for (first, second) in [(&a, &b), (&b, &a), (&a, &a)] {
        let mut solver = Lemke::new();
        let mut sol = LcpSolution::new();
        solver.solve_into(first, &mut sol, false).unwrap();
        solver.solve_into(second, &mut sol, true).unwrap();
        assert_solves(second, &sol, 1e-12);
    }
}

/// A random frictional LCP as in `support::frictional`, with every
/// gap open when `open`, and `k` of its `Rt` replaced by round-off-size
/// values `+-10^-e max |q|`, `e` in `[14, 20]`.
fn frictional_with_roundoff(
    nc: usize,
    rng: &mut Rng,
    mu_max: f64,
    open: bool,
    k: usize,
) -> FrictionalContactLcp {
    let gaps = if open { Gaps::Open } else { Gaps::Mixed };
    let q = spd(2 * nc, rng, 0.5);
    frictional_data_from(q, rng, mu_max, gaps, k).lcp()
}

#[test]
fn frictional_lcps_with_roundoff_rt_agree_with_block_pgs() {
    let mut rng = Rng(20240617);
    let (mut compared, mut open_cases, mut failed) = (0, 0, 0);
    for case in 0..300 {
        let nc = 1 + (rng.next_u64() % 12) as usize;
        let open = case % 2 == 0;
        let k = 1 + (rng.next_u64() % 3) as usize;
        let f = frictional_with_roundoff(nc, &mut rng, 0.2, open, k);
        let lcp = f.lcp();
        let (sl, sf) = (f.length_scale(), f.force_scale());
        let mut cl = ContactSolution::default();
        let mut first: Option<ContactSolution> = None;
        for (label, mut solver) in lemke_variants() {
            let sol = match solver.solve(lcp, None) {
                Ok(sol) => sol,
                // Without retry, a single run may still fail (about 1 in
                // 5000 of these problems, on a ray, in a singular basis or
                // unverified, never with a wrong Ok); the retries then
                // solve it.
                Err(
                    LcpError::RayTermination { .. }
                    | LcpError::SingularBasis { .. }
                    | LcpError::Unverified { .. },
                ) if label.ends_with("retry false") => {
                    failed += 1;
                    continue;
                }
                Err(e) => panic!("case {case} (nc {nc}), {label}: {e}"),
            };
            assert_solves(lcp, &sol, 1e-9);
            f.contact_solution(&sol, &mut cl);
            match &first {
                None => first = Some(cl.clone()),
                Some(c0) => {
                    for j in 0..nc {
                        assert!((cl.normal_force[j] - c0.normal_force[j]).abs() <= 1e-7 * sf);
                        assert!((cl.slip[j] - c0.slip[j]).abs() <= 1e-7 * sl);
                    }
                }
            }
        }
        let cl = first.unwrap();
        if open {
            let (ze, we) = open_solution(lcp);
            open_cases += 1;
            for j in 0..nc {
                assert!(cl.normal_force[j].abs() <= 1e-12 * sf, "case {case}");
                assert!((cl.gap[j] - we[3 * j]).abs() <= 1e-12 * sl, "case {case}");
                let exact_slip = we[3 * j + 1] - ze[3 * j + 2];
                assert!((cl.slip[j] - exact_slip).abs() <= 1e-12 * sl, "case {case}");
            }
        }
        match Pgs::new().with_max_iterations(2000).solve(lcp, None) {
            Ok(p) => {
                assert_solves(lcp, &p, 1e-10);
                let mut cp = ContactSolution::default();
                f.contact_solution(&p, &mut cp);
                for j in 0..nc {
                    let ctx = format!("case {case} (nc {nc}), pair {j}");
                    assert!(
                        (cl.normal_force[j] - cp.normal_force[j]).abs() <= 1e-7 * sf,
                        "{ctx}: Pn"
                    );
                    assert!(
                        (cl.tangential_force[j] - cp.tangential_force[j]).abs() <= 1e-7 * sf,
                        "{ctx}: Pt"
                    );
                    assert!((cl.gap[j] - cp.gap[j]).abs() <= 1e-7 * sl, "{ctx}: gap");
                    assert!((cl.slip[j] - cp.slip[j]).abs() <= 1e-7 * sl, "{ctx}: slip");
                }
                compared += 1;
            }
            Err(LcpError::IterationLimit { .. }) => {}
            Err(e) => panic!("case {case}: block PGS: {e:?}"),
        }
    }
    assert_eq!(open_cases, 150);
    assert!(failed <= 3, "{failed} failures in 600 runs without retry");
    assert!(compared >= 240, "block PGS converged on {compared} of 300");
}

/// An arbitrary LCP with entries of `1e300` and `1e-300` (from the
/// generator of `never_ok_for_a_non_solution`): the columns of the basis
/// inverse mix magnitudes beyond the row measure of their round-off, so it
/// is solved only by the retries that count every nonzero entry (before
/// the fix of `lcp_tobenna`, the first attempt solved it).
#[test]
fn entries_of_1e300_and_1e_300_are_solved_by_a_retry() {
    let seed = 2044u64;
    let n = 1 + (seed % 10) as usize;
    let mut rng = crate::support::Rng(seed * 7919 + 13);
    let special = [0.0, 1.0, -1.0, 1e-300, -1e-300, 1e300, -1e300, 1e-8, -2.0];
    let pick = |rng: &mut crate::support::Rng| {
        if rng.uniform() < 0.3 {
            special[(rng.next_u64() % special.len() as u64) as usize]
        } else {
            rng.range(-2.0, 2.0)
        }
    };
    let a = Mat::from_fn(n, n, |_, _| pick(&mut rng));
    let q = Col::from_fn(n, |_| pick(&mut rng));
    let lcp = Lcp::new(a, q).unwrap();
    for v in [LemkeVariant::Basis, LemkeVariant::Dense] {
        let s = Lemke::new()
            .with_variant(v)
            .solve(&lcp, None)
            .unwrap_or_else(|e| panic!("{v:?}: {e}"));
        assert!(contact2d::lcp::residual(&lcp, s.z(), s.w()) <= 1e-9);
        let mut single = Lemke::new().with_variant(v).with_retry(false);
        assert!(single.solve(&lcp, None).is_err(), "{v:?}");
    }
}
