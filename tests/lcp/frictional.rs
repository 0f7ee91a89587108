//! The frictional contact LCP: layout, mapping back, classification,
//! Coulomb's law on solutions, in-place reassembly.

use crate::support::*;
use contact2d::contact::{ContactSolution, FrictionalContactLcp, PairStatus};
use contact2d::lcp::{LcpSolution, LcpSolver, Lemke, Pgs};
use faer::{Col, Mat};
use proptest::prelude::*;

fn one_pair(rn: f64, rt: f64, mu: f64) -> FrictionalContactLcp {
    // Qnn = 2, Qnt = 0.1, Qtt = 3 (times 1e-8 m/N)
    let s = 1e-8;
    let q = Mat::from_fn(2, 2, |i, j| s * [[2.0, 0.1], [0.1, 3.0]][i][j]);
    FrictionalContactLcp::new(q.as_ref(), Col::from_fn(2, |i| [rn, rt][i]).as_ref(), &[mu]).unwrap()
}

fn solve(f: &FrictionalContactLcp) -> ContactSolution {
    let sol = Lemke::new().solve(f.lcp(), None).unwrap();
    assert!(f.residual(&sol) < 1e-12, "{}", f.residual(&sol));
    let mut c = ContactSolution::default();
    f.contact_solution(&sol, &mut c);
    c
}

#[test]
fn classification_of_one_pair() {
    // Open: positive gap, no force.
    let c = solve(&one_pair(1e-3, 1e-4, 0.3));
    assert_eq!(c.status, vec![PairStatus::Open]);
    assert_eq!(c.normal_force[0], 0.0);
    assert!((c.gap[0] - 1e-3).abs() < 1e-15);
    // Stick: penetration, no tangential load.
    let c = solve(&one_pair(-1e-3, 0.0, 0.3));
    assert_eq!(c.status, vec![PairStatus::Stick]);
    assert!(c.normal_force[0] > 0.0);
    assert!(c.gap[0].abs() < 1e-15);
    assert!(c.slip[0].abs() < 1e-15);
    // Slip: a large tangential load; Pt = -mu Pn sign(slip).
    let c = solve(&one_pair(-1e-3, 1e-2, 0.3));
    assert_eq!(c.status, vec![PairStatus::Slip]);
    assert!(c.slip[0] > 0.0);
    assert!((c.tangential_force[0] + 0.3 * c.normal_force[0]).abs() < 1e-9 * c.normal_force[0]);
    let c = solve(&one_pair(-1e-3, -1e-2, 0.3));
    assert_eq!(c.status, vec![PairStatus::Slip]);
    assert!(c.slip[0] < 0.0);
    assert!((c.tangential_force[0] - 0.3 * c.normal_force[0]).abs() < 1e-9 * c.normal_force[0]);
    // Frictionless contact always slips.
    let c = solve(&one_pair(-1e-3, 0.0, 0.0));
    assert_eq!(c.status, vec![PairStatus::Slip]);
    assert_eq!(c.tangential_force[0], 0.0);
}

#[test]
fn tolerance_is_configurable_and_relative() {
    let mut f = one_pair(-1e-3, 0.0, 0.3);
    assert_eq!(f.status_tolerance(), 1e-9);
    f.set_status_tolerance(1e-6).unwrap();
    assert!(f.set_status_tolerance(1.5).is_err());
    // Scales: s_L = max |q| = 1e-3 m, s_F = s_L / max |Q| = 1e-3 / 3e-8 N.
    assert_eq!(f.length_scale(), 1e-3);
    assert!((f.force_scale() - 1e-3 / 3e-8).abs() < 1e-6);
}

/// Check Coulomb's law on the contact quantities, with relative tolerances.
fn assert_coulomb(f: &FrictionalContactLcp, c: &ContactSolution) {
    let (sl, sf) = (f.length_scale(), f.force_scale());
    let tol = 1e-9;
    for j in 0..f.pairs() {
        let (pn, pt, g, s) = (
            c.normal_force[j],
            c.tangential_force[j],
            c.gap[j],
            c.slip[j],
        );
        let mu = f.mu()[j];
        assert!(pn >= -tol * sf && g >= -tol * sl);
        assert!((pn / sf).min(g / sl).abs() <= tol);
        assert!(pt.abs() <= mu * pn + tol * sf, "|Pt| <= mu Pn");
        if s.abs() > tol * sl {
            assert!(
                (pt + mu * pn * s.signum()).abs() <= tol * sf,
                "slip: Pt = -mu Pn sgn(slip)"
            );
        }
        match c.status[j] {
            PairStatus::Open => assert!(pn <= f.status_tolerance() * sf),
            PairStatus::Stick => assert!(s.abs() <= f.status_tolerance() * sl),
            PairStatus::Slip => {}
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn lemke_solutions_obey_coulomb(nc in 1usize..=13, seed in any::<u64>()) {
        let mut rng = Rng(seed);
        let f = frictional(nc, &mut rng, 0.5);
        let sol = Lemke::new().solve(f.lcp(), None).unwrap();
        let mut c = ContactSolution::default();
        f.contact_solution(&sol, &mut c);
        assert_coulomb(&f, &c);
        prop_assert!(f.residual(&sol) < 1e-10);
    }
}

#[test]
fn reassembly_in_place_and_set_rhs() {
    let mut rng = Rng(41);
    let big = frictional(12, &mut rng, 0.2);
    let small_data = frictional_data(5, &mut rng, 0.2);
    let small = small_data.lcp();
    // Reassemble `big` from the data of `small` and compare.
    let mut f = big.clone();
    f.assemble(small_data.q.as_ref(), small_data.r.as_ref(), small.mu())
        .unwrap();
    assert_eq!(f.pairs(), 5);
    assert_eq!(f.lcp().dim(), 15);
    assert_eq!(f.lcp().block_sizes().unwrap(), &[3; 5]);
    for i in 0..15 {
        assert_eq!(f.lcp().q()[i], small.lcp().q()[i]);
        for j in 0..15 {
            assert_eq!(f.lcp().matrix()[(i, j)], small.lcp().matrix()[(i, j)]);
        }
    }
    // A new right-hand side.
    let rn2 = Col::from_fn(5, |j| -1e-3 * (j as f64 + 1.0));
    let rt2 = Col::from_fn(5, |j| 2e-4 * j as f64);
    let r2 = Col::from_fn(10, |i| if i < 5 { rn2[i] } else { rt2[i - 5] });
    f.set_rhs(r2.as_ref()).unwrap();
    for j in 0..5 {
        assert_eq!(f.lcp().q()[3 * j], rn2[j]);
        assert_eq!(f.lcp().q()[3 * j + 1], rt2[j]);
        assert_eq!(f.lcp().q()[3 * j + 2], 0.0);
    }
    assert!(f.set_rhs(Col::zeros(4).as_ref()).is_err());
    let sol = Lemke::new().solve(f.lcp(), None).unwrap();
    let mut c = ContactSolution::default();
    f.contact_solution(&sol, &mut c);
    assert_coulomb(&f, &c);
    // Every pair penetrates without tangential load on pair 0: all in contact.
    assert!(c.status.iter().all(|s| *s != PairStatus::Open));
    // A solution of another dimension maps to nothing.
    f.contact_solution(&LcpSolution::new(), &mut c);
    assert!(c.normal_force.is_empty());
    assert_eq!(f.residual(&LcpSolution::new()), f64::INFINITY);
}

#[test]
fn lemke_and_block_pgs_agree_physically() {
    let mut rng = Rng(43);
    let f = frictional(20, &mut rng, 0.15);
    let l = Lemke::new().solve(f.lcp(), None).unwrap();
    let p = Pgs::new().solve(f.lcp(), None).unwrap();
    let (mut cl, mut cp) = (ContactSolution::default(), ContactSolution::default());
    f.contact_solution(&l, &mut cl);
    f.contact_solution(&p, &mut cp);
    assert_coulomb(&f, &cl);
    assert_coulomb(&f, &cp);
    assert_eq!(cl.status, cp.status);
    assert!(rel_diff(&cl.normal_force, &cp.normal_force) < 1e-7);
    assert!(rel_diff(&cl.tangential_force, &cp.tangential_force) < 1e-7);
}

/// `tests/data/frictional10.json` (10 pairs, written by `write_lcp_json`
/// with its blocks and covering vector) replays with both solvers.
#[test]
fn frictional_file_replays() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/frictional10.json");
    let lcp = contact2d::lcp::read_lcp_json(std::fs::File::open(path).unwrap()).unwrap();
    assert_eq!(lcp.dim(), 30);
    assert_eq!(lcp.block_sizes(), Some(&[3usize; 10][..]));
    assert!(lcp.covering_vector().is_some());
    let l = Lemke::new().solve(&lcp, None).unwrap();
    let p = Pgs::new().solve(&lcp, None).unwrap();
    assert_solves(&lcp, &l, 1e-10);
    assert_solves(&lcp, &p, 1e-10);
    for j in 0..10 {
        assert!(
            (l.z()[3 * j] - p.z()[3 * j]).abs()
                <= 1e-8 * l.z().iter().fold(0.0f64, |m, v| m.max(*v))
        );
    }
}

/// Found by the long fuzz run `frictional_lcps_long` (its failure
/// "frictional residual: inf is not finite", twice in 60 runs of 100,000
/// cases, and by a run biased to extreme magnitudes): `max |r| = 3.3e-96`
/// with `max |Q| = 1e300` made the force scale `s_F = s_L / max |Q|` underflow
/// to zero (the covering vector then had zero entries), and a solution
/// Lemke's method accepted had an infinite frictional residual (`0 / 0` on
/// a force beside a length that overflowed its scale). Such data are
/// refused, as a force scale that overflows already was.
#[test]
fn underflowing_force_scale_is_refused() {
    // The input the fuzz run found (nc = 2, Q row-major 4 x 4).
    let m = [
        1e16,
        0.0,
        0.0,
        -9.335580300592253e60,
        -1.254158285342798e-68,
        0.0,
        1e-300,
        1.0,
        0.0,
        0.0,
        1e300,
        6.888421376035229e248,
        0.0,
        0.0,
        1.0,
        1e-300,
    ];
    let q = Mat::from_fn(4, 4, |i, j| m[4 * i + j]);
    let r = [
        -3.308638580966369e-96,
        5.8753934833879385e-300,
        1e-300,
        1e-300,
    ];
    let r = Col::from_fn(4, |i| r[i]);
    let mu = [0.0, 1.7885482875087708];
    // Its entries also span more than the floating-point range, which is
    // checked first.
    assert!(FrictionalContactLcp::new(q.as_ref(), r.as_ref(), &mu).is_err());
    // The force scale alone: max |r| = 1e-96 against max |Q| = 1e300.
    let q = Mat::from_fn(4, 4, |i, j| if i == j { 1e300 } else { 0.0 });
    let r = Col::from_fn(4, |i| if i == 0 { -1e-96 } else { 0.0 });
    let e = FrictionalContactLcp::new(q.as_ref(), r.as_ref(), &mu).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("force scale") && text.contains("underflows"),
        "{text}"
    );
    // The same through `set_rhs`, which leaves the problem unchanged.
    let ok = Col::from_fn(4, |i| if i == 0 { -1e-3 } else { 0.0 });
    let mut f = FrictionalContactLcp::new(q.as_ref(), ok.as_ref(), &mu).unwrap();
    let e = f.set_rhs(r.as_ref()).unwrap_err();
    assert!(e.to_string().contains("underflows"), "{e}");
    assert_eq!(f.length_scale(), 1e-3);
    assert!(f.force_scale() > 0.0);
    // At the edge: a force scale of the smallest normal number is accepted,
    // and solved with a finite residual.
    let q = Mat::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 0.0 });
    let r = Col::from_fn(2, |i| [-f64::MIN_POSITIVE, 0.0][i]);
    let f = FrictionalContactLcp::new(q.as_ref(), r.as_ref(), &[0.5]).unwrap();
    assert_eq!(f.force_scale(), f64::MIN_POSITIVE);
    let solution = Lemke::new().solve(f.lcp(), None).unwrap();
    assert!(f.residual(&solution) < 1e-12, "{}", f.residual(&solution));
}

/// A friction coefficient times `Qtt` (or twice an entry near `f64::MAX`)
/// that overflows left an infinite entry in the LCP, and Lemke's method
/// then said "ended on a ray". It is refused at build, naming the entry.
#[test]
fn overflowing_lcp_entry_is_refused() {
    let diagonal = |d: f64| Mat::from_fn(2, 2, move |i, j| if i == j { d } else { 0.0 });
    let r = Col::from_fn(2, |i| [-10.0, -1.0][i]);
    let q = Mat::from_fn(2, 2, |i, j| [[1e300, 1e300], [0.0, 1e300]][i][j]);
    let e = FrictionalContactLcp::new(q.as_ref(), r.as_ref(), &[1e300]).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("Qnn - mu Qnt") && text.contains("mu[0] = 1e300"),
        "{text}"
    );
    let e = FrictionalContactLcp::new(diagonal(1e300).as_ref(), r.as_ref(), &[1e300]).unwrap_err();
    assert!(e.to_string().contains("Qtn - mu Qtt"), "{e}");
    let e = FrictionalContactLcp::new(diagonal(f64::MAX).as_ref(), r.as_ref(), &[0.0]).unwrap_err();
    assert!(e.to_string().contains("2 Qtt"), "{e}");
    // A huge coefficient whose products stay finite is accepted.
    let f = FrictionalContactLcp::new(diagonal(1.0).as_ref(), r.as_ref(), &[1e300]).unwrap();
    let a = f.lcp().matrix();
    assert!((0..3).all(|i| (0..3).all(|j| a[(i, j)].is_finite())));
}

/// Found by the long fuzz run `frictional_lcps_long` (the same failure,
/// a second cause): entries of `Q` from 2.2e-308 to 6.6e304 gave forces of
/// 3e19 against a force scale of 1.5e-305, and Lemke's method accepted a
/// solution whose `Tm` round-off (-4096) measured in that scale made the
/// frictional residual infinite. Entries whose spread overflows are refused.
#[test]
fn q_spanning_the_floating_point_range_is_refused() {
    let m = [
        2.2250738585072014e-308,
        0.0,
        1.0,
        0.6641773192984496,
        6.626545761355587e304,
        2.965295315528907e-20,
        1.4998923735052867e28,
        -3.915384489533211e-23,
        0.0,
        0.0,
        0.0,
        5.616849122211559e-7,
        0.0,
        0.0,
        2.2250738585072014e-308,
        2.2250738585072014e-308,
    ];
    let q = Mat::from_fn(4, 4, |i, j| m[4 * i + j]);
    let r = [0.3653480063934663, -0.9423508557979374, -1.0, 0.0];
    let r = Col::from_fn(4, |i| r[i]);
    let mu = [2.2250738585072014e-308, 0.6742861002014185];
    let e = FrictionalContactLcp::new(q.as_ref(), r.as_ref(), &mu).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("span more than the floating-point range") && text.contains("Qnn[(0, 0)]"),
        "{text}"
    );
    // A spread of 1e300 is accepted (zero entries do not count).
    let q = Mat::from_fn(2, 2, |i, j| [[1e150, 0.0], [0.0, 1e-150]][i][j]);
    let r = Col::from_fn(2, |i| [-1.0, 0.0][i]);
    assert!(FrictionalContactLcp::new(q.as_ref(), r.as_ref(), &[0.5]).is_ok());
}

/// A coupling of two pairs far apart on a large mesh is tiny (1.1e-305
/// against compliances of 1.4e4 on the sliding blocks at 1e6 DOFs): it
/// makes no force grow, and the model used to be refused at build as
/// "entries of Q span more than the floating-point range".
#[test]
fn tiny_couplings_between_pairs_are_accepted_and_solved() {
    let (big, tiny) = (1.4e4, 1.1e-305);
    let q = Mat::from_fn(4, 4, |i, j| match (i, j) {
        (0, 0) | (2, 2) => big,
        (1, 1) | (3, 3) => 0.5 * big,
        (0, 1) | (1, 0) | (2, 3) | (3, 2) => tiny,
        _ => 0.0,
    });
    let r = Col::from_fn(4, |i| [-1.0, -2.0, 0.5, 0.0][i]);
    let lcp = FrictionalContactLcp::new(q.as_ref(), r.as_ref(), &[0.3, 0.3]).unwrap();
    let solution = Lemke::new().solve(lcp.lcp(), None).unwrap();
    assert!(solution.residual() <= 1e-12, "{}", solution.residual());
}
