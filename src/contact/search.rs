//! Contact search: a uniform grid over the master segments, rebuilt every
//! step in `O(n)`.
//!
//! The cells are squares of side `cell` (the search radius). A segment is
//! listed in every cell its bounding box touches; a point (or a slave
//! segment's bounding box) grown by the radius is looked up in the cells
//! it touches, so every master segment within the radius of the point is a
//! candidate (some farther ones too: a superset). The cells are hashed
//! into a table of fixed size (a power of two, about twice the number of
//! segments), so the grid never depends on how far the bodies move and
//! its storage, reserved at build, is reused every step: a rebuild is two
//! passes of a counting sort. Only a segment stretched over many cells
//! (far beyond the small strains the rows assume) can make the listing
//! outgrow its reserve.

use super::segment::{Segment, SegmentKind};

/// The grid of one master chain's segments.
#[derive(Clone, Debug)]
pub(crate) struct SegmentGrid {
    cell: f64,
    mask: usize,
    /// Bucket `k`'s segments are `entries[start[k]..start[k + 1]]`.
    start: Vec<usize>,
    entries: Vec<usize>,
    /// Per segment: the query that last listed it (no duplicates).
    stamp: Vec<u64>,
    query: u64,
    /// Per segment: its bounding box `[xmin, ymin, xmax, ymax]`.
    boxes: Vec<[f64; 4]>,
}

fn cell_of(x: f64, cell: f64) -> i64 {
    // `floor` without the call to libm's (the target has no rounding
    // instruction by default, and this ran for every box of every query:
    // 6 % of a mortar contact's update). The cast saturates, as `floor`'s
    // did: the same cell for every `x`, NaN included (0).
    let v = x / cell;
    let t = v as i64;
    if (t as f64) > v {
        // Saturating: below `i64::MIN` the cast already saturated.
        t.saturating_sub(1)
    } else {
        t
    }
}

/// The number of cells of the range `x0..=x1` by `y0..=y1`, without
/// overflow (a box of huge or infinite extent spans up to `2^128` cells).
fn cell_count(x0: i64, y0: i64, x1: i64, y1: i64) -> u128 {
    let side = |a: i64, b: i64| (i128::from(b) - i128::from(a) + 1).max(0) as u128;
    side(x0, x1).saturating_mul(side(y0, y1))
}

fn bucket(ix: i64, iy: i64, mask: usize) -> usize {
    let h = (ix.wrapping_mul(73_856_093) ^ iy.wrapping_mul(19_349_663)) as u64;
    (h as usize) & mask
}

impl SegmentGrid {
    /// Storage for `segments` segments and cells of side `cell > 0`.
    pub(crate) fn new(segments: usize, cell: f64) -> SegmentGrid {
        let buckets = (2 * segments).next_power_of_two().max(2);
        SegmentGrid {
            cell,
            mask: buckets - 1,
            start: vec![0; buckets + 1],
            entries: Vec::with_capacity(8 * segments),
            stamp: vec![0; segments],
            query: 0,
            boxes: vec![[0.0; 4]; segments],
        }
    }

    /// The search radius (the cell side).
    pub(crate) fn radius(&self) -> f64 {
        self.cell
    }

    fn cells(&self, b: [f64; 4]) -> (i64, i64, i64, i64) {
        let c = self.cell;
        (
            cell_of(b[0], c),
            cell_of(b[1], c),
            cell_of(b[2], c),
            cell_of(b[3], c),
        )
    }

    /// Whether the cell range spans more cells than there are buckets, so
    /// that visiting each bucket once is cheaper than visiting each cell.
    fn is_wide(&self, x0: i64, y0: i64, x1: i64, y1: i64) -> bool {
        cell_count(x0, y0, x1, y1) > (self.mask as u128) + 1
    }

    /// List the segments of a chain of `points` with segments of `kind`
    /// (straight: `(points[k], points[k + 1])`; curved: through
    /// `points[2k + 1]` to `points[2k + 2]`, listed by the box that holds
    /// the whole curve).
    pub(crate) fn rebuild(&mut self, points: &[[f64; 2]], kind: SegmentKind) {
        let segments = kind.segment_count(points.len());
        for k in 0..segments {
            self.boxes[k] = Segment::of_chain(points, kind, k).bounding_box();
        }
        self.start.iter_mut().for_each(|s| *s = 0);
        let mut total = 0;
        for k in 0..segments {
            let (x0, y0, x1, y1) = self.cells(self.boxes[k]);
            if self.is_wide(x0, y0, x1, y1) {
                // Every bucket once: a superset of its cells' buckets.
                for b in 1..self.start.len() {
                    self.start[b] += 1;
                }
                total += self.mask + 1;
                continue;
            }
            for ix in x0..=x1 {
                for iy in y0..=y1 {
                    self.start[bucket(ix, iy, self.mask) + 1] += 1;
                    total += 1;
                }
            }
        }
        for k in 1..self.start.len() {
            self.start[k] += self.start[k - 1];
        }
        self.entries.resize(total, 0);
        // Fill from the back of each bucket, so `start` ends where it began.
        for k in (0..segments).rev() {
            let (x0, y0, x1, y1) = self.cells(self.boxes[k]);
            if self.is_wide(x0, y0, x1, y1) {
                for b in 1..self.start.len() {
                    self.start[b] -= 1;
                    self.entries[self.start[b]] = k;
                }
                continue;
            }
            for ix in x0..=x1 {
                for iy in y0..=y1 {
                    let b = bucket(ix, iy, self.mask) + 1;
                    self.start[b] -= 1;
                    self.entries[self.start[b]] = k;
                }
            }
        }
        // `start[b + 1]` was decremented to the bucket's first entry; shift.
        for b in 0..self.start.len() - 1 {
            self.start[b] = self.start[b + 1];
        }
        let last = self.start.len() - 1;
        self.start[last] = total;
    }

    /// The segments whose bounding box meets the box `b` grown by the
    /// radius, each once, appended to `out` (cleared first).
    pub(crate) fn candidates(&mut self, b: [f64; 4], out: &mut Vec<usize>) {
        out.clear();
        self.query += 1;
        let r = self.cell;
        let grown = [b[0] - r, b[1] - r, b[2] + r, b[3] + r];
        let (x0, y0, x1, y1) = self.cells(grown);
        // A box spanning more cells than there are buckets (a node or a
        // segment moved or stretched far beyond the radius, or a box with
        // an infinite side) visits every bucket once instead of every cell:
        // the same candidates, in O(segments) rather than O(cells).
        let wide = self.is_wide(x0, y0, x1, y1);
        let (x0, y0, x1, y1) = if wide {
            (0, 0, self.mask as i64, 0)
        } else {
            (x0, y0, x1, y1)
        };
        for ix in x0..=x1 {
            for iy in y0..=y1 {
                let k = if wide {
                    ix as usize
                } else {
                    bucket(ix, iy, self.mask)
                };
                for &s in &self.entries[self.start[k]..self.start[k + 1]] {
                    if self.stamp[s] == self.query {
                        continue;
                    }
                    self.stamp[s] = self.query;
                    let sb = self.boxes[s];
                    // Hash collisions list far segments: drop them here.
                    if sb[0] <= grown[2]
                        && sb[2] >= grown[0]
                        && sb[1] <= grown[3]
                        && sb[3] >= grown[1]
                    {
                        out.push(s);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
        let d = [b[0] - a[0], b[1] - a[1]];
        let l2 = d[0] * d[0] + d[1] * d[1];
        let t = (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0);
        let q = [a[0] + t * d[0], a[1] + t * d[1]];
        (p[0] - q[0]).hypot(p[1] - q[1])
    }

    /// A small deterministic generator (no dependency for one test).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn grid_finds_every_segment_brute_force_finds() {
        let mut rng = Lcg(7);
        for case in 0..50 {
            let n = 2 + case % 40;
            // A random walk of steps up to 1.
            let mut chain = vec![[rng.next() * 10.0 - 5.0, rng.next() * 10.0 - 5.0]];
            for _ in 1..n {
                let last = chain[chain.len() - 1];
                chain.push([last[0] + rng.next() - 0.5, last[1] + rng.next() - 0.5]);
            }
            let radius = 0.3 + rng.next();
            let mut grid = SegmentGrid::new(n - 1, radius);
            grid.rebuild(&chain, SegmentKind::Straight);
            let capacity = grid.entries.capacity();
            let mut out = Vec::with_capacity(n);
            for _ in 0..100 {
                let p = [rng.next() * 14.0 - 7.0, rng.next() * 14.0 - 7.0];
                grid.candidates([p[0], p[1], p[0], p[1]], &mut out);
                let mut sorted = out.clone();
                sorted.sort_unstable();
                sorted.dedup();
                assert_eq!(sorted.len(), out.len(), "no duplicates");
                for s in 0..n - 1 {
                    let d = distance_to_segment(p, chain[s], chain[s + 1]);
                    if d <= radius {
                        assert!(out.contains(&s), "case {case}: segment {s} at {d} missed");
                    }
                }
            }
            // Rebuilt on moved points: same storage.
            for p in &mut chain {
                p[0] += 0.01;
            }
            grid.rebuild(&chain, SegmentKind::Straight);
            assert_eq!(grid.entries.capacity(), capacity);
        }
    }

    /// The inlined floor of `cell_of` is `floor`, saturating, at every
    /// magnitude and sign, infinities and NaN included.
    #[test]
    fn cells_are_the_floor_of_the_coordinate_over_the_cell() {
        for x in [
            0.0,
            -0.0,
            0.25,
            -0.25,
            0.5,
            -0.5,
            1.0,
            -1.0,
            -1.5,
            3.999_999_999_999_999,
            -1e-300,
            1e18,
            -1e18,
            9.3e18,
            -9.3e18,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ] {
            for cell in [0.5, 1.0, 3.0e-3] {
                assert_eq!(cell_of(x, cell), (x / cell).floor() as i64, "{x} / {cell}");
            }
        }
    }

    /// Found by the long fuzz run of surface contacts, which hung here: a
    /// node displaced far beyond the radius made a query box of about
    /// 1e30 cells, visited one by one. Far boxes, stretched segments and
    /// infinite boxes now visit each bucket once, with the same answers.
    #[test]
    fn huge_boxes_and_stretched_segments_are_searched_in_linear_time() {
        // A chain of 10 unit segments along y = 0, one of them stretched
        // to 1e15 (far beyond the radius 0.5).
        let mut chain: Vec<[f64; 2]> = (0..=10).map(|i| [i as f64, 0.0]).collect();
        let mut grid = SegmentGrid::new(10, 0.5);
        grid.rebuild(&chain, SegmentKind::Straight);
        let mut out = Vec::new();
        // A query box of 1e15 x 1e15 meets every segment.
        grid.candidates([-5e14, -5e14, 5e14, 5e14], &mut out);
        out.sort_unstable();
        assert_eq!(out, (0..10).collect::<Vec<_>>());
        // An infinite box too; a far one meets none.
        grid.candidates([f64::NEG_INFINITY, -1.0, f64::INFINITY, 1.0], &mut out);
        assert_eq!(out.len(), 10);
        grid.candidates([1e15, 1e15, 1e15 + 1.0, 1e15 + 1.0], &mut out);
        assert!(out.is_empty());
        // The last node flung to 1e15: its segment is listed in every
        // bucket and found from both its ends, the others as before.
        chain[10] = [1e15, 0.0];
        grid.rebuild(&chain, SegmentKind::Straight);
        grid.candidates([1e15, 0.0, 1e15, 0.0], &mut out);
        assert_eq!(out, vec![9]);
        grid.candidates([3.0, 0.0, 3.0, 0.0], &mut out);
        out.sort_unstable();
        assert_eq!(out, vec![2, 3]);
        grid.candidates([5e14, 0.1, 5e14, 0.1], &mut out);
        assert_eq!(out, vec![9]);
    }
}
