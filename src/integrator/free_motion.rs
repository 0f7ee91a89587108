//! Step 1 of the solution procedure: the motion without contact forces,
//! `x = M*^-1 r`, and what the contact LCP and the impulses need from it:
//! the end-of-step gaps and slips `Rn`, `Rt` (eqs. 52-54) and the pairs'
//! velocities `Dn V1`, `Dt V1` (eqs. 65-66).

use faer::Mat;

use crate::assembly::SystemMatrices;
use crate::linalg::ContactOrderedCholesky;

use super::context::StepContext;
use super::split_solve::ForwardHalf;
use super::state::State;

/// The free solution's right-hand side and its contact quantities.
#[derive(Debug)]
pub(crate) struct FreeMotion {
    /// `r = F* - K U1 + (2/dt) M V1 + (2 gamma - 1) C V1 + dt (2 beta - gamma) K V1`.
    pub(crate) rhs: Vec<f64>,
    /// `F* = (1 - gamma) F(t_n) + gamma F(t_n + dt)`.
    pub(crate) load_star: Vec<f64>,
    /// `x_c = (M*^-1 r)_c`.
    contact_free: Vec<f64>,
    /// `V1` on the contact DOFs.
    pub(crate) contact_velocity: Vec<f64>,
    /// `Rn = Dn M*^-1 r + gap0` (after the impulses, plus `Hnn Phi + Hnt Psi`).
    pub(crate) rn: Vec<f64>,
    /// `Rt = Dt M*^-1 r` (after the impulses, plus `Htn Phi + Htt Psi`).
    pub(crate) rt: Vec<f64>,
    /// `Dn V1`.
    pub(crate) normal_velocity: Vec<f64>,
    /// `Dt V1`.
    pub(crate) tangential_velocity: Vec<f64>,
}

impl FreeMotion {
    /// Storage for `n` free DOFs, `m` contact DOFs and `nc` pairs.
    pub(crate) fn new(n: usize, m: usize, nc: usize) -> FreeMotion {
        FreeMotion {
            rhs: vec![0.0; n],
            load_star: vec![0.0; n],
            contact_free: vec![0.0; m],
            contact_velocity: vec![0.0; m],
            rn: vec![0.0; nc],
            rt: vec![0.0; nc],
            normal_velocity: vec![0.0; nc],
            tangential_velocity: vec![0.0; nc],
        }
    }

    /// `r`, `F*`, and the forward half of the solve of `M* x = r` (the
    /// backward half follows once the contact forces are known, in
    /// [`State::advance`]). `r = -K U1 + F* + (dt M* - C - gamma dt K) V1` is
    /// written with the products already at hand (`C V1 = A M V1 + B K V1`
    /// with damping, which vanishes for `gamma = 1/2`); `loads` are
    /// `F(t_n)`, `F(t_n + dt)`.
    ///
    /// # Panics
    /// If a load vector's length is not the number of free DOFs.
    pub(crate) fn solve<'f>(
        &mut self,
        ctx: &StepContext<'_>,
        state: &State,
        matrices: &SystemMatrices,
        [load_start, load_end]: [&[f64]; 2],
        effective: &'f mut ContactOrderedCholesky,
    ) -> ForwardHalf<'f> {
        let (params, dt, damping) = (ctx.params, ctx.dt, ctx.damping);
        let n = state.displacement.len();
        let (beta, gamma) = (params.beta(), params.gamma());
        let velocity_stiffness = dt * (2.0 * beta - gamma);
        let prescribed = matrices.prescribed_load();
        assert!(
            load_start.len() == n && load_end.len() == n,
            "Integrator::step: load vectors must have one entry per free degree of freedom"
        );
        // Loops over slices taken first: indexing `self.x[i]` makes the
        // compiler reload every vector's address at each entry.
        let (rhs, load_star) = (&mut self.rhs[..n], &mut self.load_star[..n]);
        let (ku, mv, kv) = (
            &state.stiffness_displacement[..n],
            &state.mass_velocity[..n],
            &state.stiffness_velocity[..n],
        );
        let prescribed = &prescribed[..n];
        for i in 0..n {
            let load = (1.0 - gamma) * load_start[i] + gamma * load_end[i];
            load_star[i] = load;
            let mut r = load + prescribed[i] - ku[i] + (2.0 / dt) * mv[i];
            if velocity_stiffness != 0.0 {
                r += velocity_stiffness * kv[i];
            }
            rhs[i] = r;
        }
        if let Some(damping) = damping.filter(|d| d.velocity_coefficient != 0.0) {
            let c = damping.velocity_coefficient;
            let (a, b) = (&damping.a[..n], &damping.b[..n]);
            for i in 0..n {
                let mut cv = a[i] * mv[i];
                if damping.any_stiffness {
                    cv += b[i] * kv[i];
                }
                rhs[i] += c * cv;
            }
        }
        ForwardHalf::start(effective, &self.rhs)
    }

    /// `Rn`, `Rt`, `Dn V1` and `Dt V1` for every pair, from the forward
    /// half of [`solve`](Self::solve); `mass_block` is `(M^-1)_cc`.
    pub(crate) fn at_pairs(
        &mut self,
        ctx: &StepContext<'_>,
        half: &ForwardHalf<'_>,
        mass_block: &Mat<f64>,
        state: &State,
    ) {
        let contact = ctx.contact;
        // x_c = (M*^-1 r)_c from the trailing block of the factor.
        half.contact_solution(&mut self.contact_free);
        state.contact_velocity(ctx.contact_dofs, mass_block, &mut self.contact_velocity);
        for (j, &gap0) in contact.gap0().iter().enumerate() {
            self.rn[j] = contact.normal_row(j).dot(&self.contact_free) + gap0;
            self.rt[j] = contact.tangent_row(j).dot(&self.contact_free);
            self.normal_velocity[j] = contact.normal_row(j).dot(&self.contact_velocity);
            self.tangential_velocity[j] = contact.tangent_row(j).dot(&self.contact_velocity);
        }
    }
}
