//! Time-dependent prescribed motion inside the Kim-Kwak step.
//!
//! The moving degrees of freedom are eliminated like fixed ones (prescribed
//! to zero in the [`DofMap`]), so the integrator steps the free ones with
//! the moving ones clamped; what their motion does to the free ones is the
//! extra load `G` of `docs/theory.md` ("Prescribed motion"), built from the
//! stiffness and mass couplings `K_fp`, `M_fp`. Only the elements touching
//! a moving DOF couple to it, so their entries are kept once, at build, as
//! a short list; a step loops over that list and allocates nothing.

use std::collections::BTreeMap;

use crate::assembly::{
    element_consistent_mass_matrix, element_lumped_mass_diagonal, element_redistributed_mass,
    element_stiffness_matrix, DofMap, MassMatrix,
};
use crate::integrator::{Integrator, KimKwak, StepOutcome};
use crate::Error;

use super::loads::{MotionKind, TimeFunction};
use super::{Body, ProblemError};

/// Where the row of a coupling entry lives.
#[derive(Clone, Copy, Debug)]
enum Row {
    Free(usize),
    Fixed(f64),
    Moving(usize),
}

/// `K_aq`, `M_aq` between any DOF `a` and a moving DOF `q`.
#[derive(Clone, Copy, Debug)]
struct Entry {
    row: Row,
    col: usize,
    k: f64,
    m: f64,
}

/// One moving DOF.
#[derive(Clone, Debug)]
struct Driven {
    global: usize,
    body: usize,
    amplitude: f64,
    kind: MotionKind,
    time: usize,
}

/// The prescribed motions of a problem and the state of their DOFs.
#[derive(Clone, Debug)]
pub(crate) struct MotionDriver {
    driven: Vec<Driven>,
    times: Vec<TimeFunction>,
    entries: Vec<Entry>,
    /// Displacement and velocity of the moving DOFs at `t_n`, and their
    /// values at `t_n + dt` while a step is under way.
    pub(crate) u: Vec<f64>,
    pub(crate) v: Vec<f64>,
    u_next: Vec<f64>,
    v_next: Vec<f64>,
    /// `G` on the free DOFs; the end load handed to the integrator,
    /// `F(t_n + dt) + G / gamma`, so that its `F*` is `F*_ext + G`.
    coupling: Vec<f64>,
    pub(crate) pass_end: Vec<f64>,
    /// Free displacement and velocity at `t_n`.
    pub(crate) u_prev: Vec<f64>,
    pub(crate) v_prev: Vec<f64>,
    reaction: Vec<f64>,
}

/// A degree of freedom that a prescribed motion drives.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MovingDof {
    pub(crate) body: usize,
    pub(crate) node: usize,
    /// 0 = x, 1 = y.
    pub(crate) component: usize,
    /// The motion's amplitude in this component.
    pub(crate) amplitude: f64,
    pub(crate) kind: MotionKind,
    /// The index of the motion's time function.
    pub(crate) time: usize,
}

impl MotionDriver {
    /// The moving DOFs, prescribed to zero in `dof_map` by the caller, and
    /// the couplings of the elements touching them; `dt` the time step
    /// (the initial rate of a displacement given as a function of time is
    /// taken over the first step), `None` for a problem of static solves
    /// only, whose driven displacements start at rest.
    pub(crate) fn new(
        bodies: &[Body],
        dof_map: &DofMap,
        mass: MassMatrix,
        massless: &[Vec<bool>],
        moving: &[MovingDof],
        times: Vec<TimeFunction>,
        dt: Option<f64>,
    ) -> Result<MotionDriver, Error> {
        let mut index_of = vec![usize::MAX; dof_map.dof_count()];
        let mut driven = Vec::with_capacity(moving.len());
        for (
            p,
            &MovingDof {
                body,
                node,
                component,
                amplitude,
                kind,
                time,
            },
        ) in moving.iter().enumerate()
        {
            let global = dof_map.global_dof(body, node, component)?;
            index_of[global] = p;
            driven.push(Driven {
                global,
                body,
                amplitude,
                kind,
                time,
            });
        }
        let mut sums: BTreeMap<(usize, usize), (f64, f64)> = BTreeMap::new();
        for (b, body) in bodies.iter().enumerate() {
            let mesh = body.mesh();
            let material = body.material();
            for (element, conn) in mesh.elements().iter().enumerate() {
                let (kind, nodes) = (conn.kind(), conn.nodes());
                let global: Vec<usize> = (0..2 * nodes.len())
                    .map(|l| {
                        dof_map
                            .global_dof(b, nodes[l / 2], l % 2)
                            .expect("element nodes exist")
                    })
                    .collect();
                if global.iter().all(|&g| index_of[g] == usize::MAX) {
                    continue;
                }
                let coords = mesh.element_coordinates(element).expect("element exists");
                let k = element_stiffness_matrix(kind, &coords, material)?;
                let m: Vec<Vec<f64>> = match mass {
                    MassMatrix::Consistent => {
                        element_consistent_mass_matrix(kind, &coords, material)?
                    }
                    // (Elements with four contact nodes were refused, and
                    // so were kinds other than Q4.)
                    MassMatrix::Redistributed => {
                        let corners: [[f64; 2]; 4] = std::array::from_fn(|a| coords[a]);
                        let massless = std::array::from_fn(|a| massless[b][nodes[a]]);
                        element_redistributed_mass(&corners, material, massless)
                            .map_err(|e| match e {
                                crate::assembly::AssemblyError::MasslessElement { .. } => {
                                    crate::assembly::AssemblyError::MasslessElement {
                                        body: b,
                                        element,
                                    }
                                }
                                other => other,
                            })?
                            .iter()
                            .map(|row| row.to_vec())
                            .collect()
                    }
                    MassMatrix::Lumped => {
                        let d = element_lumped_mass_diagonal(kind, &coords, material)?;
                        (0..d.len())
                            .map(|i| {
                                (0..d.len())
                                    .map(|j| if i == j { d[i] } else { 0.0 })
                                    .collect()
                            })
                            .collect()
                    }
                };
                for (lq, &gq) in global.iter().enumerate() {
                    let q = index_of[gq];
                    if q == usize::MAX {
                        continue;
                    }
                    for (la, &ga) in global.iter().enumerate() {
                        let entry = sums.entry((ga, q)).or_insert((0.0, 0.0));
                        entry.0 += k[la][lq];
                        entry.1 += m[la][lq];
                    }
                }
            }
        }
        let entries = sums
            .into_iter()
            .filter(|(_, (k, m))| *k != 0.0 || *m != 0.0)
            .map(|((a, col), (k, m))| Entry {
                row: match (dof_map.free_index(a), index_of[a]) {
                    (Some(i), _) => Row::Free(i),
                    (None, usize::MAX) => Row::Fixed(dof_map.prescribed_value(a).unwrap_or(0.0)),
                    (None, p) => Row::Moving(p),
                },
                col,
                k,
                m,
            })
            .collect();
        let n = dof_map.free_dof_count();
        let np = driven.len();
        let mut driver = MotionDriver {
            driven,
            times,
            entries,
            u: vec![0.0; np],
            v: vec![0.0; np],
            u_next: vec![0.0; np],
            v_next: vec![0.0; np],
            coupling: vec![0.0; n],
            pass_end: vec![0.0; n],
            u_prev: vec![0.0; n],
            v_prev: vec![0.0; n],
            reaction: vec![0.0; np],
        };
        for (p, d) in driver.driven.iter().enumerate() {
            let g = &driver.times[d.time];
            let (u, v) = match d.kind {
                // Without a time step (static solves only) nothing moves
                // between solves: the driven DOFs start at rest.
                MotionKind::Displacement => (g.value(0.0), dt.map_or(0.0, |dt| g.initial_rate(dt))),
                MotionKind::Velocity => (0.0, g.value(0.0)),
            };
            driver.u[p] = d.amplitude * u;
            driver.v[p] = d.amplitude * v;
            if !(driver.u[p].is_finite() && driver.v[p].is_finite()) {
                return Err(ProblemError::NonFinite {
                    body: d.body,
                    field: "prescribed motion at t = 0",
                }
                .into());
            }
        }
        Ok(driver)
    }

    /// Write the moving DOFs' displacements (or velocities) into a vector
    /// over all DOFs.
    pub(crate) fn write(&self, values: &[f64], all: &mut [f64]) {
        for (d, &x) in self.driven.iter().zip(values) {
            all[d.global] = x;
        }
    }

    /// The moving DOFs at `t1 = t0 + dt` and the end load for the
    /// integrator, `load_end + G / gamma`. A motion that is not finite at
    /// `t1` is returned as its global DOF and value (the caller reports it
    /// as a failed step); nothing is committed before [`finish`](Self::finish).
    pub(crate) fn prepare(
        &mut self,
        t0: f64,
        t1: f64,
        params: &KimKwak,
        load_end: &[f64],
    ) -> Result<(), (usize, f64)> {
        let dt = t1 - t0;
        for (p, d) in self.driven.iter().enumerate() {
            let g = &self.times[d.time];
            let next = match d.kind {
                MotionKind::Displacement => d.amplitude * g.value(t1),
                // The trapezoidal rule on v, so that eq. 43 returns v(t1).
                MotionKind::Velocity => {
                    self.u[p] + 0.5 * dt * d.amplitude * (g.value(t0) + g.value(t1))
                }
            };
            if !next.is_finite() {
                return Err((d.global, next));
            }
            self.u_next[p] = next;
            // Eq. 43 on the moving DOFs.
            self.v_next[p] = (2.0 / dt) * (next - self.u[p]) - self.v[p];
        }
        let (beta, gamma) = (params.beta(), params.gamma());
        self.coupling.fill(0.0);
        for e in &self.entries {
            if let Row::Free(i) = e.row {
                let q = e.col;
                let (u1, u3, v1) = (self.u[q], self.u_next[q], self.v[q]);
                self.coupling[i] -= (2.0 / (dt * dt)) * e.m * (u3 - u1 - dt * v1)
                    + e.k
                        * (2.0 * beta * u3 + (1.0 - 2.0 * beta) * u1
                            - dt * (2.0 * beta - gamma) * v1);
            }
        }
        for ((out, f), g) in self.pass_end.iter_mut().zip(load_end).zip(&self.coupling) {
            *out = f + g / gamma;
        }
        Ok(())
    }

    /// Give `integrator` the moving DOFs' displacements at the end of the
    /// step [`prepare`](Self::prepare)d, for its check that the step
    /// inverts no element.
    pub(crate) fn drive(&self, integrator: &mut Integrator) {
        for (d, &u) in self.driven.iter().zip(&self.u_next) {
            integrator.set_driven_displacement(d.global, u);
        }
    }

    /// After a completed step: correct `outcome`'s energies to all DOFs and
    /// its external work to the loads alone, commit the moving DOFs, and
    /// return the work done on the body through them.
    pub(crate) fn finish(
        &mut self,
        integrator: &Integrator,
        load_start: &[f64],
        load_end: &[f64],
        outcome: &mut StepOutcome,
    ) -> f64 {
        let params = integrator.params();
        let (beta, gamma) = (params.beta(), params.gamma());
        let dt = integrator.time_step();
        let u3 = integrator.displacement();
        let v3 = integrator.velocity();
        // F*_ext . (U3 - U1): the loads' own work, without G.
        let mut external = 0.0;
        for i in 0..u3.len() {
            let load = (1.0 - gamma) * load_start[i] + gamma * load_end[i];
            external += load * (u3[i] - self.u_prev[i]);
        }
        outcome.external_work = external;
        // R*_q, row q of the full step written with V1+ = 2 dU / dt - V3,
        // by symmetry from the entries K_aq, M_aq.
        self.reaction.fill(0.0);
        let impulses = outcome
            .normal_impulse
            .iter()
            .chain(&outcome.tangential_impulse)
            .any(|&x| x != 0.0);
        let mut impulse_work = 0.0;
        for e in &self.entries {
            let (ua1, ua3, va3) = match e.row {
                Row::Free(i) => (self.u_prev[i], u3[i], v3[i]),
                Row::Fixed(value) => (value, value, 0.0),
                Row::Moving(p) => (self.u[p], self.u_next[p], self.v_next[p]),
            };
            let du = ua3 - ua1;
            let m_star = (2.0 / (dt * dt)) * e.m + 2.0 * beta * e.k;
            self.reaction[e.col] += -m_star * du
                + e.k * ua1
                + 2.0 * gamma * e.k * du
                + dt * ((2.0 / (dt * dt)) * e.m + (2.0 * beta - gamma) * e.k) * va3;
            if let (true, Row::Free(i)) = (impulses, e.row) {
                // The impulses' kinetic energy change over all DOFs adds
                // dV_f M_fp V_p to the free part the integrator reports.
                let jump = (2.0 / dt) * (u3[i] - self.u_prev[i]) - v3[i] - self.v_prev[i];
                impulse_work += jump * e.m * self.v[e.col];
            }
        }
        let mut work = impulse_work;
        for (q, r) in self.reaction.iter().enumerate() {
            work += (self.u_next[q] - self.u[q]) * r;
        }
        self.u.copy_from_slice(&self.u_next);
        self.v.copy_from_slice(&self.v_next);
        let (elastic, kinetic) = self.energy_terms(u3, v3);
        outcome.elastic_energy += elastic;
        outcome.kinetic_energy += kinetic;
        work
    }

    /// What the moving DOFs add to the energies of the state with them
    /// clamped at zero: `(elastic, kinetic)`.
    pub(crate) fn energy_terms(&self, u: &[f64], v: &[f64]) -> (f64, f64) {
        let (mut elastic, mut kinetic) = (0.0, 0.0);
        for e in &self.entries {
            let (uq, vq) = (self.u[e.col], self.v[e.col]);
            // Each pair of moving DOFs appears twice: half each time.
            let (ua, va, weight) = match e.row {
                Row::Free(i) => (u[i], v[i], 1.0),
                Row::Fixed(value) => (value, 0.0, 1.0),
                Row::Moving(p) => (self.u[p], self.v[p], 0.5),
            };
            elastic += weight * ua * e.k * uq;
            kinetic += weight * va * e.m * vq;
        }
        (elastic, kinetic)
    }
}
