//! Results a user can check a model against: per-body mass, centre of
//! mass, linear and angular momentum, and the wave transit time that
//! suggests a time step.
//!
//! # Per-body mass and momentum from the mass matrix
//!
//! With bilinear shape functions `N_a` (which sum to one everywhere), the
//! body's displacement, velocity and position fields are `u = sum N_a u_a`,
//! `v = sum N_b v_b`, `x = sum N_a x_a` (`x_a = X_a + u_a`, the current
//! position of node `a`), and the scalar consistent mass is
//! `M_ab = rho t integral of N_a N_b dA`. Then
//!
//! ```text
//! mass            m   = integral rho t dA          = sum_ab M_ab       = sum_b m_b
//! momentum        p   = integral rho t v dA        = sum_ab M_ab v_b   = sum_b m_b v_b
//! first moment    m c = integral rho t x dA        = sum_b m_b x_b
//! angular moment. L   = integral rho t (x × v) dA  = sum_ab M_ab (x_a × v_b)
//! ```
//!
//! with `m_b = sum_a M_ab = rho t integral of N_b dA` the row sums of `M`
//! (symmetric), which are the lumped nodal masses. So the row sums give the
//! mass, the momentum and the centre of mass exactly for the consistent
//! mass as well as for the lumped one (whose diagonal *is* the row sums),
//! and they are computed once, when the problem is built. The angular
//! momentum needs the whole matrix: `x` and `v` are both interpolated, so
//! it is the double sum over the body's scalar mass matrix (kept in
//! compressed rows at build; for a lumped mass only the diagonal), which
//! for a rigid rotation `v = omega × (x - c)` gives `I_c omega` with the
//! exact polar moment of inertia `I_c` of the meshed shape (2x2 Gauss
//! integrates `N_a N_b` exactly on parallelograms).
//!
//! These are the momentum of the *body*, prescribed nodes included; the
//! scheme conserves the total linear momentum of free bodies without
//! external loads exactly (the contact impulses are equal and opposite).

use crate::assembly::{
    element_consistent_mass_matrix, element_lumped_mass_diagonal, element_redistributed_mass,
    MassMatrix,
};
use crate::contact::BodyId;

use super::Body;

/// The mass of one body as the results need it (see the [module
/// documentation](self)): the nodal row sums of its scalar mass matrix and
/// the matrix itself in compressed rows.
#[derive(Clone, Debug)]
pub(crate) struct BodyMass {
    total: f64,
    /// `m_b`, one per node.
    nodal: Vec<f64>,
    /// Compressed rows of the scalar (node-by-node) mass matrix.
    row_start: Vec<usize>,
    columns: Vec<usize>,
    values: Vec<f64>,
}

impl BodyMass {
    /// Assemble the body's scalar mass matrix (the elements were validated
    /// when the problem's matrices were assembled, so a failure here is
    /// impossible and reads as a zero element).
    /// `massless`: for the redistributed mass, the contact nodes.
    pub(crate) fn new(
        body: &Body,
        kind_of_mass: MassMatrix,
        massless: Option<&[bool]>,
    ) -> BodyMass {
        let mesh = body.mesh();
        let n = mesh.node_count();
        let mut entries: Vec<(usize, usize, f64)> = Vec::with_capacity(16 * mesh.element_count());
        for (e, element) in mesh.elements().iter().enumerate() {
            let coords = mesh.element_coordinates(e).expect("element exists");
            let (kind, nodes) = (element.kind(), element.nodes());
            let m: Result<Vec<Vec<f64>>, _> = match massless {
                // (Kinds other than Q4 were refused with the redistributed mass.)
                Some(massless) => {
                    let corners: [[f64; 2]; 4] = std::array::from_fn(|a| coords[a]);
                    let massless = std::array::from_fn(|a| massless[nodes[a]]);
                    element_redistributed_mass(&corners, body.material(), massless)
                        .map(|m| m.iter().map(|row| row.to_vec()).collect())
                }
                // The HRZ lumping of quadratic kinds is not the row sums of
                // their consistent mass.
                None if kind.order() > 1 && kind_of_mass == MassMatrix::Lumped => {
                    element_lumped_mass_diagonal(kind, &coords, body.material()).map(|d| {
                        (0..d.len())
                            .map(|i| {
                                (0..d.len())
                                    .map(|j| if i == j { d[i] } else { 0.0 })
                                    .collect()
                            })
                            .collect()
                    })
                }
                None => element_consistent_mass_matrix(kind, &coords, body.material()),
            };
            let Ok(m) = m else {
                continue;
            };
            for a in 0..nodes.len() {
                for b in 0..nodes.len() {
                    entries.push((nodes[a], nodes[b], m[2 * a][2 * b]));
                }
            }
        }
        let mut nodal = vec![0.0; n];
        for &(a, _, value) in &entries {
            nodal[a] += value;
        }
        let (row_start, columns, values) = match kind_of_mass {
            MassMatrix::Lumped => ((0..=n).collect(), (0..n).collect(), nodal.clone()),
            MassMatrix::Consistent | MassMatrix::Redistributed => {
                entries.sort_by_key(|&(a, b, _)| (a, b));
                let mut row_start = vec![0; n + 1];
                let mut columns = Vec::with_capacity(entries.len());
                let mut values: Vec<f64> = Vec::with_capacity(entries.len());
                let mut last = None;
                for (a, b, value) in entries {
                    if last == Some((a, b)) {
                        *values.last_mut().expect("an entry was pushed") += value;
                    } else {
                        columns.push(b);
                        values.push(value);
                        row_start[a + 1] = columns.len();
                        last = Some((a, b));
                    }
                }
                // Rows without entries (nodes of no element) start where
                // the previous row ended.
                for a in 0..n {
                    row_start[a + 1] = row_start[a + 1].max(row_start[a]);
                }
                (row_start, columns, values)
            }
        };
        BodyMass {
            total: nodal.iter().sum(),
            nodal,
            row_start,
            columns,
            values,
        }
    }

    /// `m = sum_b m_b`.
    pub(crate) fn total(&self) -> f64 {
        self.total
    }

    /// `sum_b m_b v_b`.
    pub(crate) fn momentum(&self, velocity: &[f64]) -> [f64; 2] {
        let mut p = [0.0; 2];
        for (m, v) in self.nodal.iter().zip(velocity.chunks_exact(2)) {
            p[0] += m * v[0];
            p[1] += m * v[1];
        }
        p
    }

    /// `sum_b m_b x_b / m`, `x_b = X_b + u_b`.
    pub(crate) fn centre_of_mass(&self, reference: &[[f64; 2]], displacement: &[f64]) -> [f64; 2] {
        let mut first = [0.0; 2];
        for ((m, x), u) in self
            .nodal
            .iter()
            .zip(reference)
            .zip(displacement.chunks_exact(2))
        {
            first[0] += m * (x[0] + u[0]);
            first[1] += m * (x[1] + u[1]);
        }
        [first[0] / self.total, first[1] / self.total]
    }

    /// `(M v)_a = sum_b M_ab v_b` at node `a`, both directions (`v` the
    /// body's nodal vector).
    pub(crate) fn row_times(&self, a: usize, v: &[f64]) -> [f64; 2] {
        let mut mv = [0.0; 2];
        for k in self.row_start[a]..self.row_start[a + 1] {
            let b = self.columns[k];
            mv[0] += self.values[k] * v[2 * b];
            mv[1] += self.values[k] * v[2 * b + 1];
        }
        mv
    }

    /// `sum_ab M_ab (x_a - q) × v_b` (the z component).
    pub(crate) fn angular_momentum(
        &self,
        reference: &[[f64; 2]],
        displacement: &[f64],
        velocity: &[f64],
        point: [f64; 2],
    ) -> f64 {
        let mut l = 0.0;
        for (a, x) in reference.iter().enumerate() {
            let r = [
                x[0] + displacement[2 * a] - point[0],
                x[1] + displacement[2 * a + 1] - point[1],
            ];
            // (M v)_a, then r_a × (M v)_a.
            let mut mv = [0.0; 2];
            for k in self.row_start[a]..self.row_start[a + 1] {
                let b = self.columns[k];
                mv[0] += self.values[k] * velocity[2 * b];
                mv[1] += self.values[k] * velocity[2 * b + 1];
            }
            l += r[0] * mv[1] - r[1] * mv[0];
        }
        l
    }
}

/// The shortest time a dilatational wave takes to cross an element, over
/// all bodies, and where it is found: see [`wave_transit_time`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveTransit {
    /// `element_size / wave_speed`, s.
    pub time: f64,
    /// The body where it is shortest.
    pub body: BodyId,
    /// That body's shortest element edge
    /// ([`Mesh::characteristic_length`](crate::mesh::Mesh::characteristic_length)), m.
    pub element_size: f64,
    /// That body's dilatational wave speed
    /// ([`Material::dilatational_wave_speed`](crate::material::Material::dilatational_wave_speed)), m/s.
    pub wave_speed: f64,
}

/// The smallest element transit time `h / c` over `bodies`, with `h` a
/// body's shortest element edge and `c` its dilatational wave speed
/// (`sqrt(E / ((1 - nu^2) rho))` in plane stress); `None` without bodies.
///
/// The Kim-Kwak scheme is unconditionally stable, so this is no stability
/// limit: it is the time step that resolves a stress wave element by
/// element, which is what the accuracy of impact results depends on (a
/// larger step smears the wave front over several elements; a much smaller
/// one costs steps without resolving more than the mesh can). The paper's
/// examples use it as follows:
///
/// | example | `h` | `c` | `h / c` | `dt` | fraction |
/// |---|---|---|---|---|---|
/// | 1, rods | 3.33 mm | 5367 m/s | 0.621 us | 0.621 us | 1 |
/// | 2, oblique plate | 5 mm | 1 m/s | 5 ms | 5 ms | 1 |
/// | 3, round plate | 11.9 mm | 103 m/s | 115 us | 10 us | 0.087 |
///
/// Example 3 takes less than a tenth of it, because its contact sequence (the nodes
/// of a curved boundary touching one after another) is faster than the
/// wave. `dt = h / c` (fraction 1) is the usual choice for an impact;
/// [`DynamicContactProblemBuilder::suggested_time_step`](super::DynamicContactProblemBuilder::suggested_time_step)
/// returns it.
pub fn wave_transit_time(bodies: &[Body]) -> Option<WaveTransit> {
    bodies
        .iter()
        .enumerate()
        .map(|(b, body)| {
            let element_size = body.mesh().characteristic_length();
            let wave_speed = body.material().dilatational_wave_speed();
            WaveTransit {
                time: element_size / wave_speed,
                body: BodyId::new(b),
                element_size,
                wave_speed,
            }
        })
        .min_by(|a, b| a.time.total_cmp(&b.time))
}
