//! The integrator's state on the free degrees of freedom: `U`, the velocity
//! (kept lazily as `W - M^-1 E_c p` where that saves a solve), the products
//! `K U`, `M V` (and `K V`) the next step needs, and the storage of the end
//! of the step being computed (solution procedure, step 4).

use std::cell::RefCell;

use faer::Mat;

use crate::assembly::SystemMatrices;

use super::context::StepContext;
use super::damping::Damping;
use super::formed_on_request::FormedOnRequest;
use super::operators::MassInverse;
use super::split_solve::ForwardHalf;
use super::{NonFiniteEntry, StepOutcome};

/// How often (in steps) `K U`, `M V` and `K V` are recomputed as products
/// instead of updated from the increment (see [`State::next_products`]):
/// the updates save one of the two or three sparse products per step, and
/// the recomputation keeps their round-off from accumulating over long runs.
const EXACT_PRODUCTS_INTERVAL: usize = 64;

/// The velocity `V`, or, with the lazy representation, `W` and `p` in
/// `V = W - M^-1 E_c p` (`p` on the contact DOFs).
///
/// With the trapezoidal rule (`2 beta = gamma`) and a consistent mass,
/// nothing a step needs from the velocity requires the impulses' jump
/// `M^-1 D^T I` in full: `M V`, the contact velocities and the kinetic
/// energy follow from `W`, `p` and the block `(M^-1)_cc`. A step with
/// impulses then costs no solve with `M`; `V` is formed on request (one
/// backward substitution with the factor of `M`).
#[derive(Debug)]
pub(crate) struct Velocity {
    /// `V`, or `W` in the lazy representation.
    base: Vec<f64>,
    /// Whether the velocity is kept as `W` and `p`.
    lazy: bool,
    /// `p`, on the contact DOFs.
    pending_impulse: Vec<f64>,
    /// Whether `p` is nonzero (else `V = W`).
    pending: bool,
    /// `V` formed from `W` and `p` on request, until the state changes.
    formed: FormedOnRequest,
    /// `V_c` of the current state whenever `pending` (as the step that left
    /// `p` computed it), for the kinetic energy.
    end_contact_velocity: Vec<f64>,
}

impl Velocity {
    /// `velocity` (no pending impulse), with `contact_dofs` contact DOFs.
    fn new(velocity: Vec<f64>, contact_dofs: usize, lazy: bool) -> Velocity {
        let n = velocity.len();
        Velocity {
            base: velocity,
            lazy,
            pending_impulse: vec![0.0; contact_dofs],
            pending: false,
            formed: FormedOnRequest::with_capacity(n),
            end_contact_velocity: vec![0.0; contact_dofs],
        }
    }

    /// `V` (formed now from `W` and `p` if needed; see [`Velocity`]).
    pub(crate) fn get(
        &self,
        mass_inverse: &RefCell<MassInverse>,
        contact_dofs: &[usize],
    ) -> &[f64] {
        if !self.pending {
            return &self.base;
        }
        self.formed.get_or_form(|v| {
            v.resize(self.base.len(), 0.0);
            mass_inverse
                .borrow_mut()
                .apply_to_contact(contact_dofs, &self.pending_impulse, v);
            for (vi, wi) in v.iter_mut().zip(&self.base) {
                *vi = wi - *vi;
            }
        })
    }

    /// At the start of a step: if `V` was formed on request, continue from
    /// it with no pending impulse (the same state; it also keeps `W` and
    /// `p` from growing apart over many impacts).
    fn settle(&mut self) {
        if let Some(v) = self.formed.take() {
            let base = std::mem::replace(&mut self.base, v);
            self.formed.keep_storage(base);
            self.pending_impulse.iter_mut().for_each(|p| *p = 0.0);
            self.pending = false;
        }
    }

    /// Replace by `velocity`, with no pending impulse.
    fn set(&mut self, velocity: &[f64]) {
        self.base.copy_from_slice(velocity);
        self.pending_impulse.iter_mut().for_each(|p| *p = 0.0);
        self.pending = false;
        self.formed.forget();
    }

    /// `out = V_c = W_c - (M^-1)_cc p`, the velocity on the contact DOFs.
    fn contact_velocity(&self, contact_dofs: &[usize], mass_block: &Mat<f64>, out: &mut [f64]) {
        let p: &[f64] = if self.pending {
            &self.pending_impulse
        } else {
            &[]
        };
        contact_velocity_of(&self.base, contact_dofs, mass_block, p, out);
    }

    /// `V . M V / 2` with `M V` given.
    fn kinetic_energy(&self, mass_velocity: &[f64]) -> f64 {
        let mut energy = dot(&self.base, mass_velocity);
        if self.pending {
            // - p . V_c, with V_c as the step that left `p` computed it.
            energy -= dot(&self.pending_impulse, &self.end_contact_velocity);
        }
        0.5 * energy
    }
}

/// What the next steps read of a [`State`]: the state itself in the
/// representation the steps keep it in (`W` and `p` for the lazy
/// velocity, and whether `V` was formed from them), the products updated
/// from step to step and the count of steps since they were formed
/// exactly. Restoring it makes the next steps those that followed it, bit
/// for bit (recomputing the products instead would not: the updates and
/// the products differ in round-off).
#[derive(Clone, Debug)]
pub(crate) struct SavedState {
    step_count: usize,
    displacement: Vec<f64>,
    velocity_base: Vec<f64>,
    pending: bool,
    pending_impulse: Vec<f64>,
    end_contact_velocity: Vec<f64>,
    /// Whether `V` had been formed from `W` and `p` (the next step then
    /// continues from it, see [`Velocity::settle`]).
    velocity_formed: bool,
    stiffness_displacement: Vec<f64>,
    mass_velocity: Vec<f64>,
    stiffness_velocity: Vec<f64>,
    steps_since_exact_products: usize,
}

impl SavedState {
    /// The step count saved.
    pub(crate) fn step_count(&self) -> usize {
        self.step_count
    }
}

/// `out = W_c - (M^-1)_cc p`: the velocity on the contact DOFs of the lazy
/// representation `V = W - M^-1 E_c p` (`p` empty: `out = W_c`).
fn contact_velocity_of(
    w: &[f64],
    contact_dofs: &[usize],
    mass_block: &Mat<f64>,
    p: &[f64],
    out: &mut [f64],
) {
    for (o, &d) in out.iter_mut().zip(contact_dofs) {
        *o = w[d];
    }
    for (k, &pk) in p.iter().enumerate() {
        if pk != 0.0 {
            crate::kernels::axpy(out, mass_block.col_as_slice(k), -pk);
        }
    }
}

/// `a . b` with the vectorized kernel (eight partial sums).
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    crate::kernels::dot(a, b)
}

/// The state at the start of the next step, the products with it, and the
/// end of the step being computed.
#[derive(Debug)]
pub(crate) struct State {
    /// Completed steps since `t = 0`.
    pub(crate) step_count: usize,
    pub(crate) displacement: Vec<f64>,
    pub(crate) velocity: Velocity,
    /// `K U`.
    pub(crate) stiffness_displacement: Vec<f64>,
    /// `M V`.
    pub(crate) mass_velocity: Vec<f64>,
    /// `K V`, kept only when the scheme needs it (`2 beta != gamma`, or
    /// stiffness-proportional damping with `gamma != 1/2`).
    pub(crate) stiffness_velocity: Vec<f64>,
    /// Whether `K V` is kept.
    needs_stiffness_velocity: bool,
    /// Steps since `K U`, `M V` (and `K V`) were last computed as products
    /// rather than updated (see [`EXACT_PRODUCTS_INTERVAL`]).
    steps_since_exact_products: usize,

    // The end of the step being computed.
    /// `U3 - U1`.
    pub(crate) increment: Vec<f64>,
    next_displacement: Vec<f64>,
    /// `V3`, or `W3` in the lazy representation.
    next_velocity: Vec<f64>,
    next_stiffness_displacement: Vec<f64>,
    next_mass_velocity: Vec<f64>,
    next_stiffness_velocity: Vec<f64>,
    /// Whether `p3` is nonzero.
    next_pending: bool,
    /// `p3` (lazy velocity), kept apart from `p1` until the step is
    /// committed, so that a step that fails after it leaves the state whole.
    next_pending_impulse: Vec<f64>,
    /// `V3_c` whenever `p3` is nonzero (see [`Velocity`]'s field of the
    /// same purpose), kept apart for the same reason.
    next_end_contact_velocity: Vec<f64>,
    /// [`State::steps_since_exact_products`] after the step.
    next_steps_since_exact_products: usize,
    /// `M^-1 D^T I`, the velocity jump of the impulses (not lazy).
    impulse_velocity: Vec<f64>,
    /// `D_c^T (P + (gamma/(beta dt)) I)`, the contact term of the solve.
    contact_forces: Vec<f64>,
    /// `g = D_c^T I`, the impulses on the contact DOFs.
    contact_impulses: Vec<f64>,
    /// `U3 - U1` on the contact DOFs, for the work of the contact forces.
    contact_increment: Vec<f64>,
    /// `K x` and `M x` of the increment, for the damping work (empty
    /// without damping).
    damping_stiffness_increment: Vec<f64>,
    damping_mass_increment: Vec<f64>,
}

impl State {
    /// `displacement` and `velocity` at step 0, with `contact_dofs` contact
    /// DOFs; `lazy`: keep the velocity as `W`, `p` (see [`Velocity`]).
    /// The products are computed by [`State::exact_products`];
    /// `needs_stiffness_velocity`: keep `K V`; `damped`: keep the
    /// increment's products for the damping work.
    pub(crate) fn new(
        displacement: Vec<f64>,
        velocity: Vec<f64>,
        contact_dofs: usize,
        lazy: bool,
        needs_stiffness_velocity: bool,
        damped: bool,
    ) -> State {
        let n = displacement.len();
        let m = contact_dofs;
        let zeros = vec![0.0; n];
        let damping_len = if damped { n } else { 0 };
        State {
            step_count: 0,
            displacement,
            velocity: Velocity::new(velocity, m, lazy),
            stiffness_displacement: zeros.clone(),
            mass_velocity: zeros.clone(),
            stiffness_velocity: zeros.clone(),
            needs_stiffness_velocity,
            steps_since_exact_products: 0,
            increment: zeros.clone(),
            next_displacement: zeros.clone(),
            next_velocity: zeros.clone(),
            next_stiffness_displacement: zeros.clone(),
            next_mass_velocity: zeros.clone(),
            next_stiffness_velocity: zeros.clone(),
            next_pending: false,
            next_pending_impulse: vec![0.0; m],
            next_end_contact_velocity: vec![0.0; m],
            next_steps_since_exact_products: 0,
            impulse_velocity: zeros,
            contact_forces: vec![0.0; m],
            contact_impulses: vec![0.0; m],
            contact_increment: vec![0.0; m],
            damping_stiffness_increment: vec![0.0; damping_len],
            damping_mass_increment: vec![0.0; damping_len],
        }
    }

    /// Keep the velocity as `W`, `p` or form it at every step (only
    /// before the first step).
    #[cfg(test)]
    pub(crate) fn set_lazy_velocity(&mut self, lazy: bool) {
        assert!(!self.velocity.pending);
        self.velocity.lazy = lazy && self.velocity.lazy;
    }

    /// Replace `U` and `V` at step `step_count`, and recompute the
    /// products.
    pub(crate) fn set(
        &mut self,
        step_count: usize,
        displacement: &[f64],
        velocity: &[f64],
        matrices: &SystemMatrices,
    ) {
        self.step_count = step_count;
        self.displacement.copy_from_slice(displacement);
        self.velocity.set(velocity);
        self.exact_products(matrices);
    }

    /// Everything the next steps read, without forming anything.
    pub(crate) fn save(&self) -> SavedState {
        let v = &self.velocity;
        SavedState {
            step_count: self.step_count,
            displacement: self.displacement.clone(),
            velocity_base: v.base.clone(),
            pending: v.pending,
            pending_impulse: v.pending_impulse.clone(),
            end_contact_velocity: v.end_contact_velocity.clone(),
            velocity_formed: v.pending && v.formed.is_formed(),
            stiffness_displacement: self.stiffness_displacement.clone(),
            mass_velocity: self.mass_velocity.clone(),
            stiffness_velocity: self.stiffness_velocity.clone(),
            steps_since_exact_products: self.steps_since_exact_products,
        }
    }

    /// Go back to `saved` (of this state); returns whether the velocity
    /// had been formed (the caller forms it again: the next step continues
    /// from it).
    pub(crate) fn restore(&mut self, saved: &SavedState) -> bool {
        self.step_count = saved.step_count;
        self.displacement.copy_from_slice(&saved.displacement);
        let v = &mut self.velocity;
        v.base.copy_from_slice(&saved.velocity_base);
        v.pending = saved.pending;
        v.pending_impulse.copy_from_slice(&saved.pending_impulse);
        v.end_contact_velocity
            .copy_from_slice(&saved.end_contact_velocity);
        v.formed.forget();
        self.stiffness_displacement
            .copy_from_slice(&saved.stiffness_displacement);
        self.mass_velocity.copy_from_slice(&saved.mass_velocity);
        self.stiffness_velocity
            .copy_from_slice(&saved.stiffness_velocity);
        self.steps_since_exact_products = saved.steps_since_exact_products;
        saved.velocity_formed
    }

    /// At the start of a step: continue from a velocity formed on request.
    pub(crate) fn settle_velocity(&mut self) {
        self.velocity.settle();
    }

    /// `out = V1` on the contact DOFs.
    pub(crate) fn contact_velocity(
        &self,
        contact_dofs: &[usize],
        mass_block: &Mat<f64>,
        out: &mut [f64],
    ) {
        self.velocity
            .contact_velocity(contact_dofs, mass_block, out);
    }

    /// Kinetic energy of the current state.
    pub(crate) fn kinetic_energy(&self) -> f64 {
        self.velocity.kinetic_energy(&self.mass_velocity)
    }

    /// `K U`, `M V` and, if the scheme needs it, `K V` of the current state,
    /// as matrix-vector products (with no pending impulse: `V = W`).
    pub(crate) fn exact_products(&mut self, matrices: &SystemMatrices) {
        matrices.stiffness_and_mass_times(
            &self.displacement,
            &mut self.stiffness_displacement,
            &self.velocity.base,
            &mut self.mass_velocity,
        );
        if self.needs_stiffness_velocity {
            matrices.stiffness_times(&self.velocity.base, &mut self.stiffness_velocity);
        }
        self.steps_since_exact_products = 0;
    }

    /// Step 4: `U3` and `V3` (or `W3`, `p3`) from the contact forces and
    /// impulses of `outcome`: the contact term enters the solve of
    /// `M* x = r` after its forward half (`half`), and the backward half
    /// gives the increment. Returns whether any impulse is nonzero.
    pub(crate) fn advance(
        &mut self,
        ctx: &StepContext<'_>,
        outcome: &StepOutcome,
        half: ForwardHalf<'_>,
        mass_inverse: &mut MassInverse,
    ) -> bool {
        let StepContext {
            contact,
            params,
            dt,
            damping,
            contact_dofs,
            ..
        } = *ctx;
        let n = self.displacement.len();
        let nc = contact.len();
        // With damping the impulses' coefficients are per DOF, applied below.
        let impulse_effective = if damping.is_some() {
            0.0
        } else {
            params.impulse_effective_coefficient(dt)
        };
        let impulse_mass = params.impulse_mass_coefficient(dt);
        self.contact_forces.iter_mut().for_each(|x| *x = 0.0);
        self.contact_impulses.iter_mut().for_each(|x| *x = 0.0);
        let mut any_impulse = false;
        for j in 0..nc {
            let (phi, psi) = (outcome.normal_impulse[j], outcome.tangential_impulse[j]);
            any_impulse |= phi != 0.0 || psi != 0.0;
            let pn = outcome.contact.normal_force[j];
            let pt = outcome.contact.tangential_force[j];
            contact
                .normal_row(j)
                .add_transpose_to(pn + impulse_effective * phi, &mut self.contact_forces);
            contact
                .tangent_row(j)
                .add_transpose_to(pt + impulse_effective * psi, &mut self.contact_forces);
            contact
                .normal_row(j)
                .add_transpose_to(phi, &mut self.contact_impulses);
            contact
                .tangent_row(j)
                .add_transpose_to(psi, &mut self.contact_impulses);
        }
        if let Some(damping) = damping.filter(|_| any_impulse) {
            for ((f, &g), &he) in self
                .contact_forces
                .iter_mut()
                .zip(&self.contact_impulses)
                .zip(&damping.impulse_effective_contact)
            {
                *f += he * g;
            }
        }
        // U3 = U1 + M*^-1 (r + D^T (P + (gamma/(beta dt)) I)) + dt (1 - gamma/(2 beta)) M^-1 D^T I:
        // the correction enters between the two halves of the solve, and
        // the backward half gives U3 - U1 (without the impulses' M^-1 term).
        half.with_contact_term((nc > 0).then_some(&self.contact_forces[..]))
            .backward(&mut self.increment);
        let lazy = self.velocity.lazy;
        // Loops over slices taken first: indexing `self.x[i]` makes the
        // compiler reload every vector's address at each entry.
        if any_impulse && !lazy {
            // V1+ - V1 = M^-1 D^T I: it moves U3 and enters V3 with a minus sign.
            mass_inverse.apply_to_contact(
                contact_dofs,
                &self.contact_impulses,
                &mut self.impulse_velocity,
            );
            let (increment, jump) = (&mut self.increment[..n], &self.impulse_velocity[..n]);
            let (u3, v3) = (
                &mut self.next_displacement[..n],
                &mut self.next_velocity[..n],
            );
            let (u1, v1) = (&self.displacement[..n], &self.velocity.base[..n]);
            if let Some(damping) = damping {
                for (x, (&h, &j)) in increment
                    .iter_mut()
                    .zip(damping.impulse_mass.iter().zip(jump))
                {
                    *x += h * j;
                }
            }
            for i in 0..n {
                if damping.is_none() {
                    increment[i] += impulse_mass * jump[i];
                }
                v3[i] = (2.0 / dt) * increment[i] - v1[i] - jump[i];
                u3[i] = u1[i] + increment[i];
            }
        } else {
            // No impulse, or the lazy velocity: V3 = (2/dt) x - V1 - M^-1 E_c g
            // is kept as W3 = (2/dt) x - W1 and p3 = g - p1 (g =
            // contact_impulses), since V1 = W1 - M^-1 E_c p1; U3 has no
            // M^-1 term (its coefficient dt (1 - gamma/(2 beta)) is zero).
            let increment = &self.increment[..n];
            let (u3, v3) = (
                &mut self.next_displacement[..n],
                &mut self.next_velocity[..n],
            );
            let (u1, v1) = (&self.displacement[..n], &self.velocity.base[..n]);
            for i in 0..n {
                v3[i] = (2.0 / dt) * increment[i] - v1[i];
                u3[i] = u1[i] + increment[i];
            }
        }
        let mut pending = false;
        if lazy {
            for ((p3, &p1), &g) in self
                .next_pending_impulse
                .iter_mut()
                .zip(&self.velocity.pending_impulse)
                .zip(&self.contact_impulses)
            {
                *p3 = g - p1;
                pending |= *p3 != 0.0;
            }
        }
        self.next_pending = pending;
        any_impulse
    }

    /// The products the next step and the energies need: `K U3`, `M V3`
    /// and, if `2 beta != gamma`, `K V3`; `rhs` is the `r` of the free
    /// solution.
    ///
    /// With a consistent mass, one product `q = K x` of the increment
    /// `x = U3 - U1` gives all three (unless impulses move `U3` through
    /// `M^-1`): `M* x = r + E_c f` (`f = contact_forces`) and
    /// `M* = (2/dt^2) M + 2 beta K` give `M x = (dt^2/2) (r + E_c f - 2 beta q)`,
    /// so with `V3 = (2/dt) x - V1 - M^-1 E_c g` (eq. 43)
    ///
    /// ```text
    /// K U3 = K U1 + q,   M V3 = dt (r + E_c f - 2 beta q) - M V1 - E_c g,   K V3 = (2/dt) q - K V1.
    /// ```
    ///
    /// Every [`EXACT_PRODUCTS_INTERVAL`] steps the products are recomputed
    /// (`M V3 = M W3 - E_c p3` for the lazy velocity), which bounds the
    /// drift of the updates.
    pub(crate) fn next_products(
        &mut self,
        ctx: &StepContext<'_>,
        matrices: &SystemMatrices,
        rhs: &[f64],
        any_impulse: bool,
    ) {
        let StepContext {
            params,
            dt,
            damping,
            contact_dofs,
            ..
        } = *ctx;
        let n = self.displacement.len();
        let beta = params.beta();
        let lazy = self.velocity.lazy;
        let lumped = matrices.lumped_mass_diagonal().is_some();
        let needs_stiffness_velocity = self.needs_stiffness_velocity;
        if (any_impulse && !lazy)
            || lumped
            || self.steps_since_exact_products + 1 >= EXACT_PRODUCTS_INTERVAL
        {
            matrices.stiffness_and_mass_times(
                &self.next_displacement,
                &mut self.next_stiffness_displacement,
                &self.next_velocity,
                &mut self.next_mass_velocity,
            );
            if self.next_pending {
                for (&d, &p) in contact_dofs.iter().zip(&self.next_pending_impulse) {
                    self.next_mass_velocity[d] -= p;
                }
            }
            if needs_stiffness_velocity {
                matrices.stiffness_times(&self.next_velocity, &mut self.next_stiffness_velocity);
            }
            if damping.is_some() {
                // The damping work needs K x and M x (the update below gets
                // them from the identity).
                matrices.stiffness_and_mass_times(
                    &self.increment,
                    &mut self.damping_stiffness_increment,
                    &self.increment,
                    &mut self.damping_mass_increment,
                );
            }
            self.next_steps_since_exact_products = 0;
        } else if let Some(damping) = damping {
            // As below with M* = CM M + CK K: M x = (dt^2/2) ratio (r + E_c f - CK q),
            // ratio = (2/dt^2) / CM.
            matrices.stiffness_times(&self.increment, &mut self.next_stiffness_displacement);
            let (ku3, mv3, kv3) = (
                &mut self.next_stiffness_displacement[..n],
                &mut self.next_mass_velocity[..n],
                &mut self.next_stiffness_velocity[..n],
            );
            let (ku1, mv1, kv1) = (
                &self.stiffness_displacement[..n],
                &self.mass_velocity[..n],
                &self.stiffness_velocity[..n],
            );
            let (kx, mx) = (
                &mut self.damping_stiffness_increment[..n],
                &mut self.damping_mass_increment[..n],
            );
            let (ratio, ck) = (&damping.mass_ratio[..n], &damping.effective_stiffness[..n]);
            let rhs = &rhs[..n];
            for i in 0..n {
                let q = ku3[i];
                let mass_increment = 0.5 * dt * dt * ratio[i] * (rhs[i] - ck[i] * q);
                mx[i] = mass_increment;
                kx[i] = q;
                mv3[i] = (2.0 / dt) * mass_increment - mv1[i];
                ku3[i] = ku1[i] + q;
                if needs_stiffness_velocity {
                    kv3[i] = (2.0 / dt) * q - kv1[i];
                }
            }
            for ((&d, &f), &g) in contact_dofs
                .iter()
                .zip(&self.contact_forces)
                .zip(&self.contact_impulses)
            {
                let mass_increment = 0.5 * dt * dt * ratio[d] * f;
                mx[d] += mass_increment;
                mv3[d] += (2.0 / dt) * mass_increment - g;
            }
            self.next_steps_since_exact_products = self.steps_since_exact_products + 1;
        } else {
            // q goes into next_stiffness_displacement, then becomes K U3.
            matrices.stiffness_times(&self.increment, &mut self.next_stiffness_displacement);
            let (ku3, mv3, kv3) = (
                &mut self.next_stiffness_displacement[..n],
                &mut self.next_mass_velocity[..n],
                &mut self.next_stiffness_velocity[..n],
            );
            let (ku1, mv1, kv1) = (
                &self.stiffness_displacement[..n],
                &self.mass_velocity[..n],
                &self.stiffness_velocity[..n],
            );
            let rhs = &rhs[..n];
            for i in 0..n {
                let q = ku3[i];
                mv3[i] = dt * (rhs[i] - 2.0 * beta * q) - mv1[i];
                ku3[i] = ku1[i] + q;
                if needs_stiffness_velocity {
                    kv3[i] = (2.0 / dt) * q - kv1[i];
                }
            }
            for ((&d, &f), &g) in contact_dofs
                .iter()
                .zip(&self.contact_forces)
                .zip(&self.contact_impulses)
            {
                mv3[d] += dt * f - g;
            }
            self.next_steps_since_exact_products = self.steps_since_exact_products + 1;
        }
    }

    /// Kinetic energy at the end of the step. With a pending `p3`,
    /// `V3 . M V3 = W3 . M V3 - p3 . V3_c` (`M` symmetric), with
    /// `V3_c = W3_c - (M^-1)_cc p3`.
    pub(crate) fn next_kinetic_energy(
        &mut self,
        contact_dofs: &[usize],
        mass_block: &Mat<f64>,
    ) -> f64 {
        if self.next_pending {
            contact_velocity_of(
                &self.next_velocity,
                contact_dofs,
                mass_block,
                &self.next_pending_impulse,
                &mut self.next_end_contact_velocity,
            );
            0.5 * (dot(&self.next_velocity, &self.next_mass_velocity)
                - dot(&self.next_pending_impulse, &self.next_end_contact_velocity))
        } else {
            0.5 * dot(&self.next_velocity, &self.next_mass_velocity)
        }
    }

    /// `U3` and `K U3`.
    pub(crate) fn next_displacement(&self) -> (&[f64], &[f64]) {
        (&self.next_displacement, &self.next_stiffness_displacement)
    }

    /// Work of the contact forces of `outcome` over the step, `P . D (U3 - U1)`.
    pub(crate) fn contact_work(&mut self, ctx: &StepContext<'_>, outcome: &StepOutcome) -> f64 {
        let (contact, contact_dofs) = (ctx.contact, ctx.contact_dofs);
        let nc = contact.len();
        let mut contact_work = 0.0;
        if nc > 0 {
            for (l, &d) in contact_dofs.iter().enumerate() {
                self.contact_increment[l] = self.increment[d];
            }
            for j in 0..nc {
                contact_work += outcome.contact.normal_force[j]
                    * contact.normal_row(j).dot(&self.contact_increment)
                    + outcome.contact.tangential_force[j]
                        * contact.tangent_row(j).dot(&self.contact_increment);
            }
        }
        contact_work
    }

    /// Work of the damping forces over the step (negative),
    /// `-x . C ((1 - gamma) V1+ + gamma V3)` with `x = U3 - U1`: the
    /// damping force of the weighted residual times the increment, as
    /// `F* . x` is the loads' work. With `V3 = (2/dt) x - V1+` it is
    /// `-(2 gamma/dt) x . C x - (1 - 2 gamma) x . C V1+`; for the
    /// trapezoidal rule `-x . C x / dt`, which closes the energy balance
    /// to round-off. After [`next_products`](Self::next_products).
    pub(crate) fn damping_work(
        &self,
        ctx: &StepContext<'_>,
        damping: &Damping,
        any_impulse: bool,
    ) -> f64 {
        let (contact_dofs, dt, gamma) = (ctx.contact_dofs, ctx.dt, ctx.params.gamma());
        let (kx, mx) = (
            &self.damping_stiffness_increment,
            &self.damping_mass_increment,
        );
        let x = &self.increment;
        let mut quadratic = 0.0;
        for i in 0..x.len() {
            quadratic += x[i] * (damping.a[i] * mx[i] + damping.b[i] * kx[i]);
        }
        let mut work = -(2.0 * gamma / dt) * quadratic;
        let c = 1.0 - 2.0 * gamma;
        if c != 0.0 {
            // x . C V1+ = (A x) . (M V1 + E_c g) + (B K x) . V1+; the last
            // term only with b != 0, which keeps the velocity formed (not
            // lazy), so V1+ = V1 + M^-1 D^T I is at hand.
            let mut cross = 0.0;
            for i in 0..x.len() {
                cross += damping.a[i] * x[i] * self.mass_velocity[i];
            }
            for (&d, &g) in contact_dofs.iter().zip(&self.contact_impulses) {
                cross += damping.a[d] * x[d] * g;
            }
            if damping.any_stiffness {
                debug_assert!(!self.velocity.lazy);
                let v1 = &self.velocity.base;
                for i in 0..x.len() {
                    let mut v = v1[i];
                    if any_impulse {
                        v += self.impulse_velocity[i];
                    }
                    cross += damping.b[i] * kx[i] * v;
                }
            }
            work -= c * cross;
        }
        work
    }

    /// The end of the step becomes the state.
    pub(crate) fn commit(&mut self) {
        std::mem::swap(&mut self.displacement, &mut self.next_displacement);
        std::mem::swap(&mut self.velocity.base, &mut self.next_velocity);
        std::mem::swap(
            &mut self.stiffness_displacement,
            &mut self.next_stiffness_displacement,
        );
        std::mem::swap(&mut self.mass_velocity, &mut self.next_mass_velocity);
        if self.needs_stiffness_velocity {
            std::mem::swap(
                &mut self.stiffness_velocity,
                &mut self.next_stiffness_velocity,
            );
        }
        std::mem::swap(
            &mut self.velocity.pending_impulse,
            &mut self.next_pending_impulse,
        );
        if self.next_pending {
            std::mem::swap(
                &mut self.velocity.end_contact_velocity,
                &mut self.next_end_contact_velocity,
            );
        }
        self.velocity.pending = self.next_pending;
        self.velocity.formed.forget();
        self.steps_since_exact_products = self.next_steps_since_exact_products;
        self.step_count += 1;
    }

    /// The first entry of `U3`, then of `V3` (or `W3`, `p3`), that is not
    /// finite, if any: where a non-finite end of step shows first. (`W3`
    /// and `p3` are finite exactly when `V3` is.)
    pub(crate) fn first_non_finite(&self) -> Option<NonFiniteEntry> {
        let find = |field: &'static str, values: &[f64]| {
            values
                .iter()
                .position(|x| !x.is_finite())
                .map(|free_dof| NonFiniteEntry {
                    field,
                    free_dof,
                    value: values[free_dof],
                    node: None,
                })
        };
        find("displacement", &self.next_displacement)
            .or_else(|| find("velocity", &self.next_velocity))
    }
}
