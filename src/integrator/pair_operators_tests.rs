//! Tests of the pair operators: partial against full rebuilds, rows that
//! lose their master, the tiled mirror.

use super::*;
use crate::contact::tests::chain_contact;
use crate::contact::{Friction, SurfaceMethod};

/// A slave chain of three nodes over a master chain of four, `tilt`
/// radians from the horizontal (0: the rows' normal and tangent parts
/// lie on different DOFs, since zero products are left out).
fn chains(tilt: f64) -> ContactSet {
    let (c, s) = (tilt.cos(), tilt.sin());
    let rotate = |[x, y]: [f64; 2]| [c * x - s * y, s * x + c * y];
    let slave = [[0.1, 0.01], [0.5, 0.01], [0.9, 0.01]].map(rotate);
    let master = [[1.2, 0.0], [0.8, 0.0], [0.4, 0.0], [0.0, 0.0]].map(rotate);
    let friction = Friction::coulomb(0.3).unwrap();
    chain_contact(&slave, &master, friction, SurfaceMethod::NodeToSegment)
}

/// Symmetric positive definite blocks with distinct entries on the 14
/// contact DOFs (slave DOFs 0..6, master DOFs 6..14); with `by_body`
/// zero between the two bodies' DOFs, as `M*` and `M` give them.
fn blocks(by_body: bool) -> ContactDofBlocks {
    let m = 14;
    let b = Mat::from_fn(m, m, |i, j| {
        if by_body && (i < 6) != (j < 6) {
            0.0
        } else {
            ((i * 7 + j * 3) % 11) as f64 / 11.0
        }
    });
    let spd = |shift: f64| {
        let mut a = &b * b.transpose();
        for i in 0..m {
            a[(i, i)] += shift;
        }
        a
    };
    ContactDofBlocks {
        effective: spd(1.0),
        mass: spd(2.0),
    }
}

/// Rebuilding the rows and columns of the changed pairs gives exactly
/// the operators a full rebuild gives, and both are the double sums
/// over the rows' entries to round-off: with blocks that couple the
/// bodies (one run) and blocks that do not (a run per body), with the
/// rows' normal and tangent parts on different DOFs and on the same.
#[test]
fn partial_rebuild_equals_full_rebuild() {
    for (tilt, by_body) in [(0.0, false), (0.0, true), (0.3, false), (0.3, true)] {
        let mut contact = chains(tilt);
        let m = contact.contact_dofs().len();
        assert_eq!(m, 14);
        let blocks = blocks(by_body);
        let runs = Runs::new(&blocks);
        // One run over all 14 DOFs, or one per body.
        let ends: Vec<usize> = runs.ranges.iter().map(|r| r.end).collect();
        assert_eq!(ends, if by_body { vec![6, 14] } else { vec![14] });
        assert_eq!(runs.ranges[0].start, 0);
        let params = KimKwak::new(0.3025, 0.6).unwrap();
        let mut u = vec![0.0; 14];
        assert!(contact.update(&u));
        let mut partial = PairOperators::new(contact.len());
        partial.recompute(&contact, &blocks, &params, 1e-3, None);
        // Slave node 1 slides onto the next master segment.
        let (c, s) = (tilt.cos(), tilt.sin());
        u[2] = -0.2 * c;
        u[3] = -0.2 * s;
        assert!(contact.update(&u));
        assert!(!contact.row_changed(0) && contact.row_changed(1) && !contact.row_changed(2));
        partial.recompute_changed(&contact, &blocks, &params, 1e-3, None);
        let mut full = PairOperators::new(contact.len());
        full.recompute(&contact, &blocks, &params, 1e-3, None);
        assert_eq!(partial.q, full.q);
        assert_eq!(partial.w, full.w);
        assert_eq!(partial.h, full.h);
        // Symmetric bit for bit.
        for operator in [&full.q, &full.w, &full.h] {
            assert_eq!(operator, &operator.transpose().to_owned());
        }
        // The fused products are taken exactly when both rows of a pair
        // have their entries on the same DOFs.
        let same = |j: usize| {
            same_dofs(
                contact.normal_row(j).entries(),
                contact.tangent_row(j).entries(),
            )
        };
        assert_eq!((0..3).all(same), tilt != 0.0);
        let coefficients = HCoefficients::new(&params, 1e-3, None);
        let mut sums = PairOperators::new(contact.len());
        for a in 0..2 * contact.len() {
            for b in 0..2 * contact.len() {
                sums.set_entry(&contact, &blocks, &coefficients, a, b);
            }
        }
        for (fast, slow) in [(&full.q, &sums.q), (&full.w, &sums.w), (&full.h, &sums.h)] {
            let scale = slow.norm_max();
            assert!(scale > 0.0);
            assert!((fast - slow).norm_max() <= 1e-14 * scale);
        }
        // The moved node's row is on the new segment (master nodes 2, 3).
        assert_eq!(contact.master_point(1).unwrap().0.segment, 2);
    }
}

/// A slave node that slides off the end of the master has empty rows:
/// the products it wrote before are cleared, and its rows and columns
/// of the operators vanish, in the partial rebuild as in the full one.
#[test]
fn a_row_that_loses_its_master_clears_its_products() {
    for tilt in [0.0, 0.3] {
        let mut contact = chains(tilt);
        let blocks = blocks(true);
        let params = KimKwak::new(0.3025, 0.6).unwrap();
        let mut u = vec![0.0; 14];
        assert!(contact.update(&u));
        let mut partial = PairOperators::new(contact.len());
        partial.recompute(&contact, &blocks, &params, 1e-3, None);
        assert!(partial.q[(2, 2)] > 0.0);
        // Slave node 2 (at 0.9 along the master, which ends at 1.2).
        let (c, s) = (tilt.cos(), tilt.sin());
        u[4] = 0.5 * c;
        u[5] = 0.5 * s;
        assert!(contact.update(&u));
        assert!(contact.row_changed(2) && !contact.row_changed(0));
        assert!(contact.normal_row(2).entries().is_empty());
        partial.recompute_changed(&contact, &blocks, &params, 1e-3, None);
        let mut full = PairOperators::new(contact.len());
        full.recompute(&contact, &blocks, &params, 1e-3, None);
        assert_eq!(partial.q, full.q);
        assert_eq!(partial.w, full.w);
        for operator in [&partial.q, &partial.w, &partial.h] {
            for a in [2, 5] {
                for b in 0..6 {
                    assert_eq!(operator[(a, b)], 0.0);
                    assert_eq!(operator[(b, a)], 0.0);
                }
            }
        }
        // Both of the pair's rows: the normal (2) and the tangent (nc + 2).
        for row in [2, contact.len() + 2] {
            assert_eq!(partial.columns.written[row], 0, "row {row}");
        }
        for products in [&partial.columns.effective, &partial.columns.mass] {
            for t in products {
                assert!(t.col_as_slice(2).iter().all(|&x| x == 0.0));
            }
        }
    }
}

/// The tiled mirror copies the strict lower triangle onto the upper one
/// and leaves the lower one (and the diagonal) as it was, on sizes
/// below, at and above one tile and between tiles.
#[test]
fn the_tiled_mirror_copies_the_lower_triangle() {
    for n in [0, 1, 5, 63, 64, 65, 150] {
        let lower = |i: usize, j: usize| (i * 1000 + j) as f64;
        let mut a = Mat::from_fn(n, n, |i, j| if i >= j { lower(i, j) } else { -1.0 });
        mirror_lower(a.as_mut());
        for j in 0..n {
            for i in 0..n {
                let expected = if i >= j { lower(i, j) } else { lower(j, i) };
                assert_eq!(a[(i, j)], expected, "n = {n}, ({i}, {j})");
            }
        }
    }
}
