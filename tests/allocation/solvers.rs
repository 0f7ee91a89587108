//! The solvers do not allocate once their workspaces have grown.

use contact2d::contact::ContactSolution;
use contact2d::lcp::{Lcp, LcpSolution, LcpSolver, Lemke, LemkeVariant, Pgs};
use faer::{Col, Mat};

use crate::allocations;
use crate::support::*;

#[test]
fn lemke_and_pgs_do_not_allocate_after_warm_up() {
    // The counter works.
    let (n, v) = allocations(|| vec![1u8; 10]);
    assert_eq!((n, v.len()), (1, 10));
    let mut rng = Rng(5);
    let big = lcp_with(spd(60, &mut rng, 0.05), &mut rng);
    let small = lcp_with(spd(25, &mut rng, 0.5), &mut rng);
    let fr = frictional(15, &mut rng, 0.2);
    let solvers: Vec<Box<dyn LcpSolver>> = vec![
        Box::new(Lemke::new()),
        Box::new(Lemke::new().with_variant(LemkeVariant::Dense)),
        Box::new(Pgs::new()),
    ];
    for mut s in solvers {
        let mut sol = LcpSolution::new();
        s.solve_into(&big, &mut sol, false).unwrap();
        s.solve_into(fr.lcp(), &mut sol, false).unwrap();
        for (name, lcp) in [("small", &small), ("frictional", fr.lcp()), ("big", &big)] {
            for warm in [false, true] {
                let (n, r) = allocations(|| s.solve_into(lcp, &mut sol, warm));
                r.unwrap();
                assert_eq!(
                    n,
                    0,
                    "{} on {name} (warm {warm}) allocated {n} times",
                    s.name()
                );
            }
        }
    }
}

#[test]
fn frictional_reassembly_does_not_allocate() {
    let mut rng = Rng(6);
    let mut f = frictional(10, &mut rng, 0.2);
    let other = frictional_data(7, &mut rng, 0.2);
    let nc = 7;
    let mu = other.mu.clone();
    let r = Col::from_fn(2 * nc, |i| {
        if i < nc {
            -1e-3 * i as f64
        } else {
            1e-4 * (i - nc) as f64
        }
    });
    // The same values with Rn and Rt swapped.
    let swapped = Col::from_fn(2 * nc, |i| r[(i + nc) % (2 * nc)]);
    let mut lemke = Lemke::new();
    let mut sol = LcpSolution::new();
    let mut c = ContactSolution::default();
    lemke.solve_into(f.lcp(), &mut sol, false).unwrap();
    f.contact_solution(&sol, &mut c);
    let (n, r) = allocations(|| {
        f.assemble(other.q.as_ref(), r.as_ref(), &mu)?;
        f.set_rhs(swapped.as_ref())?;
        lemke.solve_into(f.lcp(), &mut sol, true)?;
        f.contact_solution(&sol, &mut c);
        Ok::<_, contact2d::lcp::LcpError>(f.residual(&sol))
    });
    assert!(r.unwrap() < 1e-10);
    assert_eq!(n, 0, "allocated {n} times");
    let _ = Lcp::new(Mat::zeros(1, 1), Col::zeros(1));
}
