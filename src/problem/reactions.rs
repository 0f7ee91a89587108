//! The reactions at prescribed and fixed degrees of freedom: the force the
//! supports exert on a body, `R = K u + C v - f` on its prescribed DOFs
//! (`docs/theory.md`, "Resultants and reactions"). The rows of `K` on
//! those DOFs are assembled once, when the problem is built (the system
//! matrices hold the free DOFs only).

use std::collections::HashMap;

use crate::assembly::{element_stiffness_matrix, DofMap};

use super::results::BodyMass;
use super::{Body, BodyId};

/// The reactions of one body's supports ([`Simulation::reactions`](super::Simulation::reactions)).
#[derive(Clone, Debug, PartialEq)]
pub struct Reactions {
    /// The body.
    pub body: BodyId,
    /// Its nodes with a prescribed (or fixed) degree of freedom, in
    /// increasing order.
    pub nodes: Vec<usize>,
    /// The reaction `[Rx, Ry]` at each of [`nodes`](Self::nodes), N: the
    /// force the support exerts on the body there (zero in a direction
    /// that is free).
    pub forces: Vec<[f64; 2]>,
    /// The sum of [`forces`](Self::forces): under gravity alone, for a
    /// body at rest on its supports, its weight, upward.
    pub resultant: [f64; 2],
}

/// One prescribed DOF's row of `K`: body-local node and direction, and
/// the row's entries on the body's DOFs (body-local numbering).
#[derive(Clone, Debug)]
struct Row {
    node: usize,
    component: usize,
    entries: Vec<(usize, f64)>,
}

/// The rows of `K` on every body's prescribed DOFs.
#[derive(Clone, Debug, Default)]
pub(crate) struct ReactionRows {
    rows: Vec<Vec<Row>>,
}

impl ReactionRows {
    /// Assemble the rows (elements whose matrix cannot be formed were
    /// refused when the system matrices were assembled: none here).
    pub(crate) fn new(bodies: &[Body], dof_map: &DofMap) -> ReactionRows {
        let rows = bodies
            .iter()
            .enumerate()
            .map(|(b, body)| {
                let start = dof_map.body_dof_range(b).start;
                let prescribed = |local: usize| dof_map.free_index(start + local).is_none();
                let mesh = body.mesh();
                let mut by_dof: HashMap<usize, HashMap<usize, f64>> = HashMap::new();
                for (e, element) in mesh.elements().iter().enumerate() {
                    let nodes = element.nodes();
                    let local = |i: usize| 2 * nodes[i / 2] + i % 2;
                    if !(0..2 * nodes.len()).any(|i| prescribed(local(i))) {
                        continue;
                    }
                    let Some(coords) = mesh.element_coordinates(e) else {
                        continue;
                    };
                    let Ok(k) = element_stiffness_matrix(element.kind(), &coords, body.material())
                    else {
                        continue;
                    };
                    for (i, row) in k.iter().enumerate() {
                        if !prescribed(local(i)) {
                            continue;
                        }
                        let target = by_dof.entry(local(i)).or_default();
                        for (j, &value) in row.iter().enumerate() {
                            *target.entry(local(j)).or_insert(0.0) += value;
                        }
                    }
                }
                // Prescribed DOFs of nodes in no element have empty rows.
                let mut body_rows: Vec<Row> = (0..2 * mesh.node_count())
                    .filter(|&d| prescribed(d))
                    .map(|d| {
                        let mut entries: Vec<(usize, f64)> = by_dof
                            .remove(&d)
                            .map(|m| m.into_iter().collect())
                            .unwrap_or_default();
                        entries.sort_unstable_by_key(|&(c, _)| c);
                        Row {
                            node: d / 2,
                            component: d % 2,
                            entries,
                        }
                    })
                    .collect();
                body_rows.sort_by_key(|r| (r.node, r.component));
                body_rows
            })
            .collect();
        ReactionRows { rows }
    }

    /// The reactions of body `b` for its displacement `u`, velocity `v`
    /// and loads `f` (its DOFs), with `damping = [a, b]` the coefficients
    /// of `C = a M + b K` (the body's Rayleigh damping plus the scheme's
    /// high-frequency damping in `b`) and `mass` its mass.
    pub(crate) fn of_body(
        &self,
        b: usize,
        state: [&[f64]; 3],
        damping: [f64; 2],
        mass: &BodyMass,
    ) -> Reactions {
        let [u, v, f] = state;
        let mut reactions = Reactions {
            body: BodyId::new(b),
            nodes: Vec::new(),
            forces: Vec::new(),
            resultant: [0.0; 2],
        };
        for row in &self.rows[b] {
            let dof = 2 * row.node + row.component;
            let ku: f64 = row.entries.iter().map(|&(c, k)| k * u[c]).sum();
            let kv: f64 = if damping[1] != 0.0 {
                row.entries.iter().map(|&(c, k)| k * v[c]).sum()
            } else {
                0.0
            };
            let mv = if damping[0] != 0.0 {
                mass.row_times(row.node, v)[row.component]
            } else {
                0.0
            };
            let r = ku + damping[1] * kv + damping[0] * mv - f[dof];
            if reactions.nodes.last() != Some(&row.node) {
                reactions.nodes.push(row.node);
                reactions.forces.push([0.0; 2]);
            }
            let last = reactions.forces.len() - 1;
            reactions.forces[last][row.component] = r;
            reactions.resultant[row.component] += r;
        }
        reactions
    }
}
