//! Orderings of the sparse factor with the contact unknowns last.
//!
//! The contact unknowns must come last (the split solve needs them in the
//! dense trailing block), and faer's AMD knows nothing of that constraint.
//! Two ways to hand it the pattern:
//!
//! - **Interior**: AMD on the pattern of the other unknowns alone. AMD then
//!   cannot see that eliminating an unknown next to the contact unknowns
//!   connects everything it touches to them: its degrees miss that cost, and
//!   the factor of a block whose whole contact face is last grows by
//!   half or more (measured in `docs/performance.md`, "Surface contact").
//! - **Clique**: AMD on the whole pattern with the contact unknowns of each
//!   group joined into a clique. The clique gives them a degree at least its
//!   size, so AMD keeps them to the end, as constrained AMD does, while the
//!   degrees of the other unknowns count the contact unknowns their
//!   elimination would reach. The contact unknowns are then moved last.
//!   The groups are the connected components of the pattern (the bodies: a
//!   clique across bodies couples nothing in the factor) or all contact
//!   unknowns in one clique (larger degrees: AMD keeps them to the end more
//!   surely when a body's contact face is small against its cross-section,
//!   as at the end of a long rod).
//!
//! Neither wins on every mesh (AMD is a greedy heuristic), so
//! `sparse_symbolic` analyses each candidate and keeps the factor with the
//! fewest entries: set-up only, a few AMD runs and symbolic analyses
//! against one numeric factorization.
//!
//! A clique over `k` unknowns adds `k^2` pattern entries. The candidates are
//! capped at the matrix's own entries (about 18 per unknown on a 2D mesh
//! of quadrilaterals): the one global clique is skipped above it, and the
//! contact unknowns of a body are split into consecutive runs (in the given
//! order: along the surfaces) of at most `entries / m` unknowns each, which
//! keeps the added entries within the cap and the degrees large.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::SymbolicSparseColMatRef;

/// How the contact unknowns enter the pattern handed to AMD.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ContactOrdering {
    /// AMD on the other unknowns alone.
    Interior,
    /// A clique over the contact unknowns of each connected component
    /// (split into runs if above the cap).
    CliquePerBody,
    /// One clique over all contact unknowns (skipped above the cap).
    CliqueOverAll,
}

impl ContactOrdering {
    /// The candidates, in order of preference on a tie.
    pub(super) const ALL: [ContactOrdering; 3] = [
        ContactOrdering::Interior,
        ContactOrdering::CliquePerBody,
        ContactOrdering::CliqueOverAll,
    ];
}

/// An ordering as (forward, inverse): `forward[k]` is the original index at
/// position `k`, `inverse` its inverse.
pub(super) type Ordering = (Vec<usize>, Vec<usize>);

/// The ordering `strategy` of `pattern` with `contact` last, in that order;
/// `Ok(None)` if the strategy does not apply (no contact unknowns for a
/// clique, or the one clique above the cap).
pub(super) fn contact_last_ordering(
    pattern: SymbolicSparseColMatRef<'_, usize>,
    contact: &[usize],
    strategy: ContactOrdering,
) -> Result<Option<Ordering>, String> {
    let n = pattern.nrows();
    let mut is_contact = vec![false; n];
    for &c in contact {
        is_contact[c] = true;
    }
    let interior_first = match strategy {
        ContactOrdering::Interior => interior_amd(pattern, &is_contact)?,
        _ => {
            let Some(groups) = clique_groups(pattern, contact, strategy) else {
                return Ok(None);
            };
            clique_amd(pattern, contact, &groups)?
                .into_iter()
                .filter(|&i| !is_contact[i])
                .collect()
        }
    };
    let forward: Vec<usize> = interior_first
        .into_iter()
        .chain(contact.iter().copied())
        .collect();
    let mut inverse = vec![0usize; n];
    for (k, &i) in forward.iter().enumerate() {
        inverse[i] = k;
    }
    Ok(Some((forward, inverse)))
}

/// AMD on the pattern restricted to the unknowns not in contact; returns
/// them in elimination order (original indices).
fn interior_amd(
    pattern: SymbolicSparseColMatRef<'_, usize>,
    is_contact: &[bool],
) -> Result<Vec<usize>, String> {
    let n = pattern.nrows();
    let interior: Vec<usize> = (0..n).filter(|&i| !is_contact[i]).collect();
    let mut interior_index = vec![usize::MAX; n];
    for (k, &i) in interior.iter().enumerate() {
        interior_index[i] = k;
    }
    let mut col_ptr = Vec::with_capacity(interior.len() + 1);
    let mut row_idx = Vec::with_capacity(pattern.compute_nnz());
    col_ptr.push(0);
    for &j in &interior {
        for &i in pattern.row_idx_of_col_raw(j) {
            if interior_index[i] != usize::MAX {
                row_idx.push(interior_index[i]);
            }
        }
        row_idx[*col_ptr.last().unwrap()..].sort_unstable();
        col_ptr.push(row_idx.len());
    }
    let perm = amd(interior.len(), &col_ptr, &row_idx)?;
    Ok(perm.iter().map(|&k| interior[k]).collect())
}

/// The cliques of `strategy`: each a list of positions in `contact`.
/// `None` if there is nothing to join, or the one clique is above the cap.
pub(super) fn clique_groups(
    pattern: SymbolicSparseColMatRef<'_, usize>,
    contact: &[usize],
    strategy: ContactOrdering,
) -> Option<Vec<Vec<usize>>> {
    let m = contact.len();
    let cap = pattern.compute_nnz();
    if m < 2 {
        return None;
    }
    match strategy {
        ContactOrdering::Interior => None,
        ContactOrdering::CliqueOverAll => {
            // With all contact unknowns in one body this is the clique per
            // body again: not analysed twice.
            let component = components(pattern);
            let one_body = contact
                .iter()
                .all(|&c| component[c] == component[contact[0]]);
            (m * m <= cap && !one_body).then(|| vec![(0..m).collect()])
        }
        ContactOrdering::CliquePerBody => {
            let component = components(pattern);
            let mut by_component: std::collections::BTreeMap<usize, Vec<usize>> =
                Default::default();
            for (l, &c) in contact.iter().enumerate() {
                by_component.entry(component[c]).or_default().push(l);
            }
            let added: usize = by_component.values().map(|g| g.len() * g.len()).sum();
            // Above the cap, runs of at most `cap / m` unknowns: at most
            // `m * cap / m = cap` added entries.
            let run = if added <= cap {
                usize::MAX
            } else {
                (cap / m).max(2)
            };
            let groups: Vec<Vec<usize>> = by_component
                .into_values()
                .flat_map(|g| {
                    g.chunks(run.min(g.len()))
                        .map(<[usize]>::to_vec)
                        .collect::<Vec<_>>()
                })
                .collect();
            // Contact unknowns all alone in their cliques: the interior
            // candidate already covers that.
            groups.iter().any(|g| g.len() > 1).then_some(groups)
        }
    }
}

/// AMD on the whole pattern with a clique over each group of contact
/// unknowns (positions in `contact`); returns all unknowns in elimination
/// order.
fn clique_amd(
    pattern: SymbolicSparseColMatRef<'_, usize>,
    contact: &[usize],
    groups: &[Vec<usize>],
) -> Result<Vec<usize>, String> {
    let n = pattern.nrows();
    let mut group_of = vec![usize::MAX; n];
    for (g, members) in groups.iter().enumerate() {
        for &l in members {
            group_of[contact[l]] = g;
        }
    }
    let added: usize = groups.iter().map(|g| g.len() * g.len()).sum();
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity(pattern.compute_nnz() + added);
    col_ptr.push(0);
    for j in 0..n {
        let start = row_idx.len();
        row_idx.extend_from_slice(pattern.row_idx_of_col_raw(j));
        if group_of[j] != usize::MAX {
            row_idx.extend(groups[group_of[j]].iter().map(|&l| contact[l]));
        }
        let column = &mut row_idx[start..];
        column.sort_unstable();
        let mut kept = 0;
        for k in 0..column.len() {
            if k == 0 || column[k] != column[kept - 1] {
                column[kept] = column[k];
                kept += 1;
            }
        }
        row_idx.truncate(start + kept);
        col_ptr.push(row_idx.len());
    }
    amd(n, &col_ptr, &row_idx)
}

/// faer's AMD on a symmetric pattern (sorted columns, both triangles);
/// returns the permutation (position -> index).
fn amd(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> Result<Vec<usize>, String> {
    let mut perm = vec![0usize; n];
    if n == 0 {
        return Ok(perm);
    }
    let sub = SymbolicSparseColMatRef::new_checked(n, n, col_ptr, None, row_idx);
    let mut perm_inv = vec![0usize; n];
    let mut mem = MemBuffer::try_new(faer::sparse::linalg::amd::order_scratch::<usize>(
        n,
        row_idx.len(),
    ))
    .map_err(|_| "out of memory for the ordering".to_string())?;
    faer::sparse::linalg::amd::order(
        &mut perm,
        &mut perm_inv,
        sub,
        Default::default(),
        MemStack::new(&mut mem),
    )
    .map_err(|e| format!("{e:?}"))?;
    Ok(perm)
}

/// The connected component of each unknown (labelled by its smallest
/// unknown) in the graph of `pattern`.
fn components(pattern: SymbolicSparseColMatRef<'_, usize>) -> Vec<usize> {
    let n = pattern.nrows();
    let mut component = vec![usize::MAX; n];
    let mut stack = Vec::new();
    for s in 0..n {
        if component[s] != usize::MAX {
            continue;
        }
        component[s] = s;
        stack.push(s);
        while let Some(j) = stack.pop() {
            for &i in pattern.row_idx_of_col_raw(j) {
                if component[i] == usize::MAX {
                    component[i] = s;
                    stack.push(i);
                }
            }
        }
    }
    component
}
