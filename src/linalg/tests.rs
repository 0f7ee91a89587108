//! Tests of the contact-ordered Cholesky factorizations.

use super::*;
use faer::sparse::{SparseColMat, Triplet};

/// The 1D Laplacian plus a diagonal shift, n x n.
fn laplacian(n: usize) -> SparseColMat<usize, f64> {
    let mut t = vec![];
    for i in 0..n {
        t.push(Triplet::new(i, i, 2.5));
        if i + 1 < n {
            t.push(Triplet::new(i, i + 1, -1.0));
            t.push(Triplet::new(i + 1, i, -1.0));
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
}

/// A plain solve by faer's high-level API, the reference.
struct Plain(faer::sparse::linalg::solvers::Llt<usize, f64>);

impl Plain {
    fn solve_in_place(&mut self, x: &mut [f64]) {
        use faer::linalg::solvers::SolveCore;
        let n = x.len();
        self.0
            .solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(x, n, 1));
    }
}

/// The 2D grid Laplacian (k x k nodes) plus a diagonal shift.
fn grid_laplacian(k: usize) -> SparseColMat<usize, f64> {
    strip_laplacian(k, k)
}

/// The grid Laplacian of `kx x ky` nodes (node `i + kx j`) plus a shift.
fn strip_laplacian(kx: usize, ky: usize) -> SparseColMat<usize, f64> {
    let mut t = vec![];
    let id = |i: usize, j: usize| i + kx * j;
    for j in 0..ky {
        for i in 0..kx {
            t.push(Triplet::new(id(i, j), id(i, j), 4.5));
            for (di, dj) in [(1, 0), (0, 1)] {
                if i + di < kx && j + dj < ky {
                    t.push(Triplet::new(id(i, j), id(i + di, j + dj), -1.0));
                    t.push(Triplet::new(id(i + di, j + dj), id(i, j), -1.0));
                }
            }
        }
    }
    SparseColMat::try_new_from_triplets(kx * ky, kx * ky, &t).unwrap()
}

/// Two copies of `a` side by side (two bodies), block diagonal.
fn two_bodies(
    a: &SparseColMat<usize, f64>,
    b: &SparseColMat<usize, f64>,
) -> SparseColMat<usize, f64> {
    let na = a.nrows();
    let mut t = vec![];
    for (m, shift) in [(a, 0), (b, na)] {
        for j in 0..m.ncols() {
            for (&i, &v) in m.row_idx_of_col_raw(j).iter().zip(m.val_of_col(j)) {
                t.push(Triplet::new(i + shift, j + shift, v));
            }
        }
    }
    let n = na + b.nrows();
    SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
}

#[test]
fn split_solve_matches_a_plain_solve_simplicial() {
    let split = check_split_solve(laplacian(40), &[3, 17, 39, 0, 22], Factorization::Sparse);
    assert!(!split.is_supernodal() && !split.is_envelope());
}

#[test]
fn split_solve_matches_a_plain_solve_supernodal() {
    // The bottom row of a 150 x 150 grid, plus two interior nodes
    // (large enough for faer to choose its supernodal factorization,
    // and for the envelope to lose).
    let contact: Vec<usize> = (0..150).chain([11_325, 12_000]).collect();
    let split = check_split_solve(grid_laplacian(150), &contact, Factorization::Auto);
    assert!(split.is_supernodal());
}

#[test]
fn envelope_split_solve_on_a_chain_cut_into_pieces() {
    // The contact unknowns cut the chain into four pieces, and 17
    // touches two of them: its window spans both.
    let split = check_split_solve(laplacian(40), &[3, 17, 39, 0, 22], Factorization::Envelope);
    assert!(split.is_envelope());
}

#[test]
fn envelope_split_solve_on_grids() {
    // A contact face plus two interior nodes; then two bodies with
    // contact and a third without (a pseudo-peripheral start).
    let contact: Vec<usize> = (0..30).chain([400, 612]).collect();
    check_split_solve(grid_laplacian(30), &contact, Factorization::Envelope);
    // A strip 6 nodes wide and 80 long with contact at one end (a rod):
    // Auto takes the envelope.
    let contact: Vec<usize> = (0..6).collect();
    let split = check_split_solve(strip_laplacian(6, 80), &contact, Factorization::Auto);
    assert!(split.is_envelope(), "Auto takes the envelope on a strip");
    let two = two_bodies(&grid_laplacian(12), &grid_laplacian(9));
    let three = two_bodies(&two, &grid_laplacian(7));
    let contact: Vec<usize> = (132..144).chain(144..147).chain([200]).collect();
    check_split_solve(three, &contact, Factorization::Envelope);
    // No contact unknowns at all.
    check_split_solve(grid_laplacian(10), &[], Factorization::Envelope);
}

#[test]
fn envelope_and_sparse_factors_agree_and_share_structure() {
    let a = grid_laplacian(20);
    let contact: Vec<usize> = (0..20).collect();
    let envelope = ContactOrderedCholesky::with_kind(
        a.as_ref(),
        &contact,
        "a",
        Factorization::Envelope,
        Solves::Many,
    )
    .unwrap();
    let sparse = ContactOrderedCholesky::with_kind(
        a.as_ref(),
        &contact,
        "a",
        Factorization::Sparse,
        Solves::Many,
    )
    .unwrap();
    let (be, bs) = (
        envelope.contact_block_of_inverse(),
        sparse.contact_block_of_inverse(),
    );
    for k in 0..20 {
        for l in 0..20 {
            assert!((be[(k, l)] - bs[(k, l)]).abs() <= 1e-14 * bs[(k, k)].abs());
        }
    }
    // Another matrix on the same pattern, through each shared structure.
    let mut b = a.clone();
    for (k, v) in b.val_mut().iter_mut().enumerate() {
        *v *= 1.0 + 0.25 * ((k % 7) as f64 / 7.0);
    }
    let b = faer::sparse::SparseColMat::<usize, f64>::try_new_from_triplets(
        400,
        400,
        &(0..400)
            .flat_map(|j| {
                let b = &b;
                b.row_idx_of_col_raw(j)
                    .iter()
                    .zip(b.val_of_col(j))
                    .map(move |(&i, &v)| (i, j, v))
            })
            .map(|(i, j, v)| {
                // Symmetrize: (b + b^T) / 2 has the same pattern.
                Triplet::new(i, j, 0.5 * v)
            })
            .chain((0..400).flat_map(|j| {
                let b = &b;
                b.row_idx_of_col_raw(j)
                    .iter()
                    .zip(b.val_of_col(j))
                    .map(move |(&i, &v)| Triplet::new(j, i, 0.5 * v))
            }))
            .collect::<Vec<_>>(),
    )
    .unwrap();
    let fresh = ContactOrderedCholesky::with_kind(
        b.as_ref(),
        &contact,
        "b",
        Factorization::Sparse,
        Solves::Many,
    )
    .unwrap()
    .contact_block_of_inverse();
    for shared in [
        ContactOrderedCholesky::with_structure_of(&envelope, b.as_ref(), "b").unwrap(),
        ContactOrderedCholesky::with_structure_of(&sparse, b.as_ref(), "b").unwrap(),
    ] {
        let block = shared.contact_block_of_inverse();
        for k in 0..20 {
            for l in 0..20 {
                assert!((block[(k, l)] - fresh[(k, l)]).abs() <= 1e-14 * fresh[(k, k)].abs());
            }
        }
    }
}

#[test]
fn envelope_factor_rejects_an_indefinite_matrix() {
    let mut a = laplacian(30);
    // A negative diagonal entry in the interior, then on a contact
    // unknown (caught in the dense trailing block).
    for (bad, contact) in [(12usize, vec![0usize, 29]), (29, vec![0, 29])] {
        let mut t = vec![];
        for j in 0..30 {
            for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
                t.push(Triplet::new(i, j, if i == j && i == bad { -v } else { v }));
            }
        }
        let b = SparseColMat::try_new_from_triplets(30, 30, &t).unwrap();
        for kind in [Factorization::Envelope, Factorization::Sparse] {
            let e =
                ContactOrderedCholesky::with_kind(b.as_ref(), &contact, "test", kind, Solves::Many)
                    .unwrap_err();
            assert_eq!(
                e,
                FactorizationError::NotPositiveDefinite { matrix: "test" }
            );
        }
    }
    a = laplacian(3);
    assert!(ContactOrderedCholesky::new(a.as_ref(), &[1], "ok").is_ok());
}

fn check_split_solve(
    a: SparseColMat<usize, f64>,
    contact: &[usize],
    kind: Factorization,
) -> ContactOrderedCholesky {
    let n = a.nrows();
    let m = contact.len();
    let mut plain = Plain(a.as_ref().sp_cholesky(Side::Lower).unwrap());
    let mut split =
        ContactOrderedCholesky::with_kind(a.as_ref(), contact, "test", kind, Solves::Many).unwrap();
    assert_eq!(
        split.is_envelope(),
        kind == Factorization::Envelope || (kind == Factorization::Auto && split.is_envelope())
    );
    let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
    let f: Vec<f64> = (0..m).map(|l| (l as f64 * 1.3).cos() * 2.0).collect();
    // Reference: solve with b + E_c f.
    let mut full = b.clone();
    for (&c, &fc) in contact.iter().zip(&f) {
        full[c] += fc;
    }
    plain.solve_in_place(&mut full);
    // Without the correction, at the contact unknowns.
    let mut no_correction = b.clone();
    plain.solve_in_place(&mut no_correction);
    split.forward(&b);
    let mut xc = vec![0.0; m];
    split.contact_solution(&mut xc);
    for (l, &c) in contact.iter().enumerate() {
        assert!((xc[l] - no_correction[c]).abs() < 1e-13);
    }
    split.add_contact_rhs(&f);
    let mut x = vec![0.0; n];
    split.backward(&mut x);
    for i in 0..n {
        assert!(
            (x[i] - full[i]).abs() < 1e-13,
            "{i}: {} vs {}",
            x[i],
            full[i]
        );
    }
    // The contact block of the inverse.
    let block = split.contact_block_of_inverse();
    for (l, &c) in contact.iter().enumerate() {
        let mut e = vec![0.0; n];
        e[c] = 1.0;
        plain.solve_in_place(&mut e);
        for (k, &d) in contact.iter().enumerate() {
            assert!((block[(k, l)] - e[d]).abs() < 1e-13);
        }
    }
    // A right-hand side on the contact unknowns only.
    split.start_contact_only(&f);
    split.backward(&mut x);
    let mut only = vec![0.0; n];
    for (&c, &fc) in contact.iter().zip(&f) {
        only[c] = fc;
    }
    plain.solve_in_place(&mut only);
    for i in 0..n {
        assert!((x[i] - only[i]).abs() < 1e-13);
    }
    split
}

/// The pattern of bilinear quadrilaterals on a `kx x ky` grid of nodes
/// (each node coupled to its eight neighbours), a Laplacian-like matrix
/// with a diagonal shift (positive definite).
fn quad_grid(kx: usize, ky: usize) -> SparseColMat<usize, f64> {
    let mut t = vec![];
    let id = |i: usize, j: usize| i + kx * j;
    for j in 0..ky {
        for i in 0..kx {
            t.push(Triplet::new(id(i, j), id(i, j), 8.5));
            for (di, dj) in [(1, 0), (0, 1), (1, 1)] {
                if i + di < kx && j + dj < ky {
                    t.push(Triplet::new(id(i, j), id(i + di, j + dj), -1.0));
                    t.push(Triplet::new(id(i + di, j + dj), id(i, j), -1.0));
                }
            }
            if i >= 1 && j + 1 < ky {
                t.push(Triplet::new(id(i, j), id(i - 1, j + 1), -1.0));
                t.push(Triplet::new(id(i - 1, j + 1), id(i, j), -1.0));
            }
        }
    }
    SparseColMat::try_new_from_triplets(kx * ky, kx * ky, &t).unwrap()
}

/// The sliding benchmark's two blocks in miniature (`docs/performance.md`,
/// "Surface contact"): a `48 r x 6 r` grid of quadrilaterals and a
/// `32 r x 8 r` one, one unknown per node, with the lower block's top row
/// and the upper block's bottom row as contact unknowns.
fn two_blocks(r: usize) -> (SparseColMat<usize, f64>, Vec<usize>) {
    let (lx, ly, ux, uy) = (48 * r + 1, 6 * r + 1, 32 * r + 1, 8 * r + 1);
    let a = two_bodies(&quad_grid(lx, ly), &quad_grid(ux, uy));
    let na = lx * ly;
    let contact = ((lx * (ly - 1))..na).chain(na..na + ux).collect();
    (a, contact)
}

#[test]
fn contact_faces_last_cost_at_most_1_8_times_the_unconstrained_factor() {
    // At r = 4 (9,082 unknowns, 322 of them contact): AMD on the other
    // unknowns alone (the old ordering) stores 2.34 times the entries of
    // AMD without the constraint; the clique per block 1.52 times.
    let (a, contact) = two_blocks(4);
    let unconstrained = ContactOrderedCholesky::with_kind(
        a.as_ref(),
        &[],
        "a",
        Factorization::Sparse,
        Solves::Many,
    )
    .unwrap()
    .factor_nnz();
    // A factor for a few solves keeps AMD on the other unknowns alone.
    let few = ContactOrderedCholesky::with_kind(
        a.as_ref(),
        &contact,
        "a",
        Factorization::Sparse,
        Solves::Few,
    )
    .unwrap()
    .factor_nnz();
    let split = check_split_solve(a, &contact, Factorization::Sparse);
    let ratio = split.factor_nnz() as f64 / unconstrained as f64;
    assert!(
        ratio <= 1.8,
        "{ratio}: {} / {unconstrained}",
        split.factor_nnz()
    );
    assert!(
        few as f64 > 2.0 * unconstrained as f64,
        "{few} / {unconstrained}"
    );
}

#[test]
fn the_kept_ordering_is_the_smallest_candidate() {
    // The blocks of the benchmark, and two slender rods touching at their
    // ends (the contact face small against the cross-section).
    let rods = two_bodies(&quad_grid(16, 161), &quad_grid(16, 81));
    let rod_contact: Vec<usize> = (160 * 16..161 * 16).chain(161 * 16..162 * 16).collect();
    for (a, contact) in [two_blocks(2), (rods, rod_contact)] {
        let kept = ContactOrderedCholesky::with_kind(
            a.as_ref(),
            &contact,
            "a",
            Factorization::Sparse,
            Solves::Many,
        )
        .unwrap()
        .factor_nnz();
        let mut sizes = vec![];
        for strategy in ContactOrdering::ALL {
            if let Some((forward, inverse)) =
                contact_last_ordering(a.symbolic(), &contact, strategy).unwrap()
            {
                // The contact unknowns last, in the order given.
                assert_eq!(&forward[a.nrows() - contact.len()..], &contact[..]);
                let symbolic = factorize_symbolic_cholesky(
                    a.symbolic(),
                    Side::Lower,
                    SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(
                        &forward,
                        &inverse,
                        a.nrows(),
                    )),
                    Default::default(),
                )
                .unwrap();
                sizes.push(symbolic.len_val());
            }
        }
        assert_eq!(kept, *sizes.iter().min().unwrap(), "{sizes:?}");
        assert!(kept < sizes[0], "a clique ordering wins here: {sizes:?}");
    }
}

#[test]
fn cliques_above_the_matrix_entries_are_split_into_runs() {
    // Every unknown of a chain is a contact unknown: one clique would add
    // 40^2 = 1600 entries to a pattern of 118; runs of 118 / 40 = 2 add
    // at most 118. The split solve is still exact.
    let a = laplacian(40);
    let contact: Vec<usize> = (0..40).rev().collect();
    assert_eq!(
        ordering::clique_groups(a.symbolic(), &contact, ContactOrdering::CliqueOverAll),
        None
    );
    let runs =
        ordering::clique_groups(a.symbolic(), &contact, ContactOrdering::CliquePerBody).unwrap();
    assert!(runs.iter().all(|run| run.len() <= 2), "{runs:?}");
    assert!(runs.iter().map(|run| run.len() * run.len()).sum::<usize>() <= 118);
    let mut covered: Vec<usize> = runs.concat();
    covered.sort_unstable();
    assert_eq!(covered, (0..40).collect::<Vec<_>>());
    check_split_solve(a, &contact, Factorization::Sparse);
}
