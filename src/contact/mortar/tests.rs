//! Unit tests of the mortar kernel: patch test, partial overlap, invariance,
//! curved and degenerate chains, units, allocation and linearization.

use super::*;

const P: f64 = 2.5e6;

fn chain(xs: &[f64], y: f64) -> Vec<[f64; 2]> {
    xs.iter().map(|&x| [x, y]).collect()
}

/// Rotate by `angle` about the origin, then translate by `shift`.
fn moved(points: &[[f64; 2]], angle: f64, shift: [f64; 2]) -> Vec<[f64; 2]> {
    let (s, c) = angle.sin_cos();
    points
        .iter()
        .map(|p| {
            [
                c * p[0] - s * p[1] + shift[0],
                s * p[0] + c * p[1] + shift[1],
            ]
        })
        .collect()
}

fn all_pairs(slave: usize, master: usize) -> Vec<(usize, usize)> {
    (0..slave - 1)
        .flat_map(|e| (0..master - 1).map(move |m| (e, m)))
        .collect()
}

fn rows(slave: &[[f64; 2]], master: &[[f64; 2]]) -> MortarRows {
    let mut rows = MortarRows::new(
        slave.len(),
        master.len(),
        SegmentKind::Straight,
        SegmentKind::Straight,
    );
    rows.compute(slave, master, &all_pairs(slave.len(), master.len()));
    rows
}

/// `int_a^b` of the hat function of node `j` of the abscissae `xs`
/// (increasing or decreasing): exact by the trapezoidal rule between
/// the break points.
fn hat_integral(xs: &[f64], j: usize, a: f64, b: f64) -> f64 {
    let hat = |x: f64| {
        let value = |k: usize| {
            let (x0, x1) = (xs[k], xs[k + 1]);
            let t = (x - x0) / (x1 - x0);
            if !(0.0..=1.0).contains(&t) {
                0.0
            } else if k == j {
                1.0 - t
            } else if k + 1 == j {
                t
            } else {
                0.0
            }
        };
        (0..xs.len() - 1).map(value).fold(0.0, f64::max)
    };
    let mut points: Vec<f64> = xs.iter().copied().filter(|&x| x > a && x < b).collect();
    points.extend([a, b]);
    points.sort_by(f64::total_cmp);
    points
        .windows(2)
        .map(|w| 0.5 * (w[1] - w[0]) * (hat(w[0]) + hat(w[1])))
        .sum()
}

fn close(a: f64, b: f64, relative: f64) -> bool {
    (a - b).abs() <= relative * a.abs().max(b.abs())
}

/// The master nodal forces `sum_j b_jl p w_j` of a uniform pressure.
fn master_forces(rows: &MortarRows, slave: usize, master: usize) -> Vec<f64> {
    let mut forces = vec![0.0; master];
    for j in (0..slave).filter(|&j| rows.is_active(j)) {
        for &(l, b) in rows.master_coefficients(j) {
            forces[l] += b * P * rows.weight(j);
        }
    }
    forces
}

/// The slave nodal forces `sum_j a_jk p w_j` of a uniform pressure.
fn slave_forces(rows: &MortarRows, slave: usize) -> Vec<f64> {
    let mut forces = vec![0.0; slave];
    for j in (0..slave).filter(|&j| rows.is_active(j)) {
        for &(k, a) in rows.slave_coefficients(j) {
            forces[k] += a * P * rows.weight(j);
        }
    }
    forces
}

// Slave (upper body, bottom edge, walked left to right) and master
// (lower body, top edge, right to left), non-matching, a gap apart.
const SLAVE_X: [f64; 6] = [0.0, 0.17, 0.41, 0.58, 0.83, 1.0];
const MASTER_X: [f64; 8] = [1.0, 0.88, 0.71, 0.52, 0.37, 0.23, 0.09, 0.0];
const GAP: f64 = 0.013;

#[test]
fn uniform_pressure_and_rigid_motions_pass_the_patch_test() {
    let (angle, shift) = (0.7, [3.0, -2.0]);
    let slave = moved(&chain(&SLAVE_X, GAP), angle, shift);
    let master = moved(&chain(&MASTER_X, 0.0), angle, shift);
    let r = rows(&slave, &master);
    let up = [-angle.sin(), angle.cos()];
    let fs = slave_forces(&r, slave.len());
    for (k, &f) in fs.iter().enumerate() {
        assert!(r.is_active(k));
        assert_eq!(r.slave_coefficients(k), &[(k, 1.0)]);
        let n = r.normal(k);
        assert!((n[0] - up[0]).abs() < 1e-15 && (n[1] - up[1]).abs() < 1e-15);
        let consistent = P * hat_integral(&SLAVE_X, k, 0.0, 1.0);
        assert!(
            close(f, consistent, 1e-12),
            "slave {k}: {f} vs {consistent}"
        );
        assert!(close(r.gap(k), GAP, 1e-12), "gap {k}: {}", r.gap(k));
        let sum: f64 = r.master_coefficients(k).iter().map(|e| e.1).sum();
        assert!((sum - 1.0).abs() < 1e-14);
    }
    for (l, f) in master_forces(&r, slave.len(), master.len())
        .into_iter()
        .enumerate()
    {
        let consistent = P * hat_integral(&MASTER_X, l, 0.0, 1.0);
        assert!(
            close(f, consistent, 1e-12),
            "master {l}: {f} vs {consistent}"
        );
    }

    // A rigid rotation of the slave about its first node: the gaps are
    // linear along it.
    let tilted = chain(&SLAVE_X, GAP);
    let tilted: Vec<[f64; 2]> = moved(&moved(&tilted, 0.0, [0.0, -GAP]), 0.02, [0.0, GAP]);
    let r = rows(&moved(&tilted, angle, shift), &master);
    let s: Vec<f64> = SLAVE_X.to_vec();
    let (g0, g5) = (r.gap(0), r.gap(5));
    assert!(g5 > g0 + 0.01);
    for (j, &sj) in s.iter().enumerate() {
        let linear = g0 + (g5 - g0) * sj / s[5];
        assert!(
            (r.gap(j) - linear).abs() < 1e-13,
            "node {j}: {}",
            r.gap(j) - linear
        );
    }
}

#[test]
fn partial_overlap_integrates_over_the_overlap_only() {
    let slave_x = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];
    let slave = moved(&chain(&slave_x, GAP), -0.3, [0.5, 0.1]);
    let cases: [(&[f64], [bool; 6]); 2] = [
        // Master shorter than the slave, inside it.
        (
            &[0.75, 0.61, 0.45, 0.3],
            [false, true, true, true, true, false],
        ),
        // Master shifted past the slave's end.
        (
            &[1.45, 1.1, 0.9, 0.63],
            [false, false, false, true, true, true],
        ),
    ];
    for (master_x, active) in cases {
        let master = moved(&chain(master_x, 0.0), -0.3, [0.5, 0.1]);
        let r = rows(&slave, &master);
        let (a, b) = (master_x[master_x.len() - 1].max(0.0), master_x[0].min(1.0));
        let fs = slave_forces(&r, slave.len());
        for j in 0..slave.len() {
            assert_eq!(r.is_active(j), active[j], "node {j} of {master_x:?}");
            let expected = hat_integral(&slave_x, j, a, b);
            if active[j] {
                assert!(close(r.weight(j), expected, 1e-12), "{j}: {}", r.weight(j));
                assert!(close(fs[j], P * expected, 1e-12));
                assert!(close(r.gap(j), GAP, 1e-12), "gap {j}: {}", r.gap(j));
            } else {
                assert!(r.master_coefficients(j).is_empty());
                assert!(r.slave_coefficients(j).is_empty());
                assert_eq!(r.gap(j), f64::INFINITY);
            }
        }
        for (l, f) in master_forces(&r, 6, master.len()).into_iter().enumerate() {
            let consistent = P * hat_integral(master_x, l, a, b);
            assert!(
                close(f, consistent, 1e-12),
                "master {l}: {f} vs {consistent}"
            );
        }
    }
    // The weights of the first case, by hand.
    let master = moved(&chain(&[0.75, 0.61, 0.45, 0.3], 0.0), -0.3, [0.5, 0.1]);
    let r = rows(&slave, &master);
    for (j, w) in [(1, 0.025), (2, 0.175), (3, 0.19375), (4, 0.05625)] {
        assert!(close(r.weight(j), w, 1e-12), "{j}: {}", r.weight(j));
    }
}

/// A curved slave (points on a circle) above a flat, tilted master.
fn curved() -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let slave = (0..=8)
        .map(|k| {
            let phi = -std::f64::consts::FRAC_PI_2 - 0.4 + 0.1 * k as f64;
            [phi.cos(), 1.002 + phi.sin()]
        })
        .collect();
    let master_x = [1.0, 0.7, 0.45, 0.21, 0.07, -0.11, -0.3, -0.62, -1.0];
    let master = master_x.iter().map(|&x| [x, 0.01 * x]).collect();
    (slave, master)
}

#[test]
fn rows_are_invariant_under_rigid_motions() {
    let (slave, master) = curved();
    let base = rows(&slave, &master);
    for (angle, shift) in [(0.0, [1e3, -7.0]), (2.1, [0.0, 0.0]), (-1.3, [-4.0, 9.5])] {
        let r = rows(&moved(&slave, angle, shift), &moved(&master, angle, shift));
        let (s, c) = angle.sin_cos();
        // Coordinates of size |shift| carry round-off eps |shift|, the
        // segments (0.1 long) relative round-off 10 eps |shift|.
        let round_off = 16.0 * f64::EPSILON * (1.0 + shift[0].abs()) / 0.1;
        for j in 0..slave.len() {
            assert_eq!(r.is_active(j), base.is_active(j));
            let [nx, ny] = base.normal(j);
            let n = r.normal(j);
            assert!((n[0] - (c * nx - s * ny)).abs() < round_off);
            assert!((n[1] - (s * nx + c * ny)).abs() < round_off);
            assert!(close(r.weight(j), base.weight(j), round_off));
            // Gaps are differences of coordinates of size |shift|.
            assert!((r.gap(j) - base.gap(j)).abs() < round_off);
            let (a, b) = (r.master_coefficients(j), base.master_coefficients(j));
            assert_eq!(a.len(), b.len());
            for (x, y) in a.iter().zip(b) {
                assert_eq!(x.0, y.0);
                assert!((x.1 - y.1).abs() < round_off, "{x:?} vs {y:?}");
            }
        }
    }
}

#[test]
fn curved_chains_have_positive_weights_and_consistent_coefficients() {
    let (slave, master) = curved();
    let r = rows(&slave, &master);
    let length: f64 = slave
        .windows(2)
        .map(|w| sub(w[1], w[0]))
        .map(|d| d[0].hypot(d[1]))
        .sum();
    let mut total = 0.0;
    for j in 0..slave.len() {
        assert!(r.is_active(j) && r.weight(j) > 0.0);
        total += r.weight(j);
        let sum: f64 = r.master_coefficients(j).iter().map(|e| e.1).sum();
        assert!((sum - 1.0).abs() < 1e-13, "{j}: {sum}");
        // About the distance to the master along the radius.
        let g = r.gap(j);
        assert!(g > 0.0 && g < 0.1, "{j}: {g}");
    }
    // Every slave segment overlaps the master entirely.
    assert!(close(total, length, 1e-13));
    // Far from the lowest point the gap grows.
    assert!(r.gap(0) > r.gap(2) && r.gap(2) > r.gap(4) && r.gap(8) > r.gap(6));
}

/// Coincident abscissae (zero-length overlaps), segments along the
/// normals, zero-length and folded segments, slivers: finite rows,
/// non-negative weights, coefficients summing to 1.
#[test]
fn degenerate_overlaps_give_finite_rows() {
    let slave_x = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];
    let slave = chain(&slave_x, 0.0);
    let masters: Vec<Vec<[f64; 2]>> = vec![
        // Master nodes exactly below slave nodes, and the master ends
        // exactly at a slave node (node 2 touches only in a point).
        chain(&[1.0, 0.8, 0.6], -0.01),
        // Coincident with the slave (zero gap, identical nodes).
        chain(&[1.0, 0.8, 0.6, 0.4, 0.2, 0.0], 0.0),
        // A master segment along the slave normals, and a zero-length one.
        vec![
            [0.9, -0.1],
            [0.9, -0.02],
            [0.9, -0.02],
            [0.5, -0.02],
            [0.1, -0.02],
        ],
        // Slivers: overlaps of 1e-9 and 1e-17 of a segment.
        chain(&[0.2 + 2e-10, 0.1], -0.01),
        chain(&[0.6 + 2e-18, 0.5], -0.01),
        // A master segment that is a sliver next to slave node 1.
        chain(&[0.2 + 2e-10, 0.2 + 1e-10], -0.01),
    ];
    let slaves = [
        slave.clone(),
        // A zero-length slave segment and a fold back.
        vec![
            [0.0, 0.0],
            [0.3, 0.0],
            [0.3, 0.0],
            [0.6, 0.0],
            [0.3, 0.0],
            [0.9, 0.0],
        ],
    ];
    for s in &slaves {
        for m in &masters {
            let r = rows(s, m);
            for j in 0..s.len() {
                let w = r.weight(j);
                assert!(w.is_finite() && w >= 0.0, "{s:?} {m:?} {j}: {w}");
                assert!(r.normal(j).iter().all(|c| c.is_finite()));
                if r.is_active(j) {
                    assert!(r.gap(j).is_finite());
                    let sum: f64 = r.master_coefficients(j).iter().map(|e| e.1).sum();
                    assert!((sum - 1.0).abs() < 1e-9, "{s:?} {m:?} {j}: {sum}");
                    let size: f64 = r.master_coefficients(j).iter().map(|e| e.1.abs()).sum();
                    assert!(size <= MAX_COEFFICIENTS);
                } else {
                    assert_eq!(w, 0.0);
                }
            }
        }
    }
    // The point contact at slave node 2 is no overlap.
    let r = rows(&slave, &masters[0]);
    assert!(!r.is_active(2) && r.is_active(3));
    // A sliver of 1e-9 of a segment next to a node makes it active
    // (with its exact gap), not the node at the far end; one of 1e-17
    // is no overlap.
    let r = rows(&slave, &masters[3]);
    assert!(r.is_active(1) && !r.is_active(2));
    assert!(!rows(&slave, &masters[4]).is_active(4));
    // A sliver in the middle of the segment of node 0, 1e9 of its
    // lengths away: the row would be a lever of 1e9.
    let r = rows(&slaves[1], &masters[5]);
    assert!(!r.is_active(0) && r.weight(0) == 0.0);
    let r = rows(&slave, &masters[5]);
    let active: Vec<bool> = (0..6).map(|j| r.is_active(j)).collect();
    assert_eq!(active, [false, true, false, false, false, false]);
    assert!((r.weight(1) / 0.1 - 1e-9).abs() < 1e-12, "{}", r.weight(1));
    assert!(close(r.gap(1), 0.01, 1e-9), "{}", r.gap(1));
    // Coincident chains: the master coefficients are the identity.
    let r = rows(&slave, &masters[1]);
    for j in 0..6 {
        let b: Vec<(usize, f64)> = r
            .master_coefficients(j)
            .iter()
            .copied()
            .filter(|e| e.1.abs() > 1e-14)
            .collect();
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].0, 5 - j);
        assert!((b[0].1 - 1.0).abs() < 1e-14 && r.gap(j).abs() < 1e-15);
    }
}

/// Tolerances are relative: the same shapes at 1e-6 and 1e6 times the
/// size give the same coefficients, and gaps and weights to scale.
#[test]
fn rows_do_not_depend_on_the_unit_of_length() {
    let (slave, master) = curved();
    let base = rows(&slave, &master);
    for scale in [1e-6, 1e6] {
        let times = |p: &[[f64; 2]]| {
            p.iter()
                .map(|q| [scale * q[0], scale * q[1]])
                .collect::<Vec<_>>()
        };
        let r = rows(&times(&slave), &times(&master));
        for j in 0..slave.len() {
            assert!(close(r.weight(j), scale * base.weight(j), 1e-13));
            assert!(close(r.gap(j), scale * base.gap(j), 1e-12));
            for (x, y) in r
                .master_coefficients(j)
                .iter()
                .zip(base.master_coefficients(j))
            {
                assert!(x.0 == y.0 && (x.1 - y.1).abs() < 1e-13);
            }
        }
    }
}

/// `compute` keeps to the storage `new` reserved: no vector grows
/// (and so nothing is allocated), on the first call and the next.
#[test]
fn compute_does_not_allocate() {
    let (slave, master) = curved();
    let mut r = MortarRows::new(
        slave.len(),
        master.len(),
        SegmentKind::Straight,
        SegmentKind::Straight,
    );
    let capacities = |r: &MortarRows| {
        [
            r.segment_length.capacity(),
            r.segment_normal.capacity(),
            r.slave_normal.capacity(),
            r.weight.capacity(),
            r.full_weight.capacity(),
            r.gap.capacity(),
            r.active.capacity(),
            r.slave_coefficient.capacity(),
            r.master_range.capacity(),
            r.master_entries.capacity(),
            r.overlaps.capacity(),
            r.triplets.capacity(),
        ]
    };
    let reserved = capacities(&r);
    // A superset of the candidates, each twice.
    let mut pairs = all_pairs(slave.len(), master.len());
    pairs.extend(all_pairs(slave.len(), master.len()));
    for shift in [0.0, 0.3, -0.2] {
        let m = moved(&master, 0.0, [shift, 0.0]);
        r.compute(&slave, &m, &pairs);
        assert_eq!(capacities(&r), reserved);
    }
    assert!(r.is_active(4));
}
/// The largest difference between the rows and the central finite
/// differences of the weighted gaps `n_j . (x_j - sum_l b_jl(x) x_l)`
/// with the normals `n_j` held fixed, over all nodes and coordinates,
/// for a straight slave lifted by `lift` and tilted by `tilt` above a
/// flat master.
fn linearization_error(lift: f64, tilt: f64) -> f64 {
    let slave = moved(
        &chain(&[0.05, 0.22, 0.46, 0.63, 0.95], 0.0),
        tilt,
        [0.0, lift],
    );
    let master = chain(&[1.0, 0.81, 0.6, 0.33, 0.14, 0.0], 0.0);
    let base = rows(&slave, &master);
    let gap = |j: usize, s: &[[f64; 2]], m: &[[f64; 2]]| {
        let r = rows(s, m);
        let mut mortar = [0.0, 0.0];
        for &(l, b) in r.master_coefficients(j) {
            mortar[0] += b * m[l][0];
            mortar[1] += b * m[l][1];
        }
        dot(base.normal(j), sub(s[j], mortar))
    };
    let delta = 1e-6;
    let mut worst: f64 = 0.0;
    for j in 0..slave.len() {
        assert!(base.is_active(j));
        let n = base.normal(j);
        // (on the slave?, node, coordinate): the row's entry.
        for on_slave in [true, false] {
            let count = if on_slave { slave.len() } else { master.len() };
            for k in 0..count {
                for c in 0..2 {
                    let entry = if on_slave {
                        if k == j {
                            n[c]
                        } else {
                            0.0
                        }
                    } else {
                        let b = base.master_coefficients(j).iter().find(|e| e.0 == k);
                        -b.map_or(0.0, |e| e.1) * n[c]
                    };
                    let (mut s, mut m) = (slave.clone(), master.clone());
                    let perturb = |s: &mut Vec<[f64; 2]>, m: &mut Vec<[f64; 2]>, h: f64| {
                        if on_slave {
                            s[k][c] += h
                        } else {
                            m[k][c] += h
                        }
                    };
                    perturb(&mut s, &mut m, delta);
                    let plus = gap(j, &s, &m);
                    perturb(&mut s, &mut m, -2.0 * delta);
                    let minus = gap(j, &s, &m);
                    worst = worst.max(((plus - minus) / (2.0 * delta) - entry).abs());
                }
            }
        }
    }
    worst
}

/// The rows are the derivative of the weighted gap (normals fixed)
/// where the surfaces touch and are parallel; elsewhere they differ by
/// terms proportional to the gap and the angle, which are dropped.
#[test]
fn rows_are_the_derivative_of_the_weighted_gap_at_contact() {
    assert!(linearization_error(0.0, 0.0) < 1e-8);
    let (coarse, fine) = (
        linearization_error(0.02, 0.04),
        linearization_error(0.01, 0.02),
    );
    assert!(coarse > 1e-3, "{coarse}");
    let ratio = coarse / fine;
    assert!((1.7..2.3).contains(&ratio), "{coarse} {fine} {ratio}");
}
