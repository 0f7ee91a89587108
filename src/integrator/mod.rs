//! The Kim–Kwak time integrator with the contact LCP and the impact
//! correction (eqs. 34-67).
//!
//! # The scheme
//!
//! Over a step `[t_n, t_n + dt]` the displacement is quadratic in time with
//! `U(0) = U1`, `U'(0) = V1` and `U(dt) = U3`. A weighted residual of the
//! equation of motion `M U'' + K U = F + Dn^T Pn + Dt^T Pt` (eq. 31) with a
//! weight `W(tau)` gives, with `gamma = <s>`, `beta = <s^2>/2` (`s = tau/dt`),
//!
//! ```text
//! M* = (2 / dt^2) M + 2 beta K
//! F* = (1 - gamma) F(t_n) + gamma F(t_n + dt)
//! M* U3 = (M* - K) U1 + F* + dt (M* - gamma K) V1+ + Dn^T Pn + Dt^T Pt     (eq. 41)
//! V3    = (2 / dt) (U3 - U1) - V1+                                          (eq. 43)
//! ```
//!
//! where `V1+ = V1 + M^-1 (Dn^T Phi + Dt^T Psi)` is the velocity just after
//! the impact impulses `Phi`, `Psi` applied at the start of the step
//! (eqs. 32, 39). `gamma = 1/2`, `beta = 1/4` is the trapezoidal rule: it
//! conserves energy without contact. Unconditional stability needs
//! `2 beta >= gamma >= 1/2`; `gamma > 1/2` damps high frequencies, and
//! `beta = (gamma + 1/2)^2 / 4` is the usual companion choice (the paper's
//! `gamma = 0.6`, `beta = 0.3025`).
//!
//! # Rayleigh damping
//!
//! With [`Integrator::new_with_damping`] (per body `C = a M + b K`,
//! [`RayleighDamping`]) the equation is `M U'' + C U' + K U = F + D^T P`,
//! the damping force of the weighted residual is
//! `C ((1 - gamma) V1+ + gamma V3)`, and
//! `M* = (2 / dt^2) M + (2 gamma / dt) C + 2 beta K`, factored once; `r`
//! gains `(2 gamma - 1) C V1` (nothing for the trapezoidal rule), and the
//! coefficients of the impulses in `U3` and `H` become per-DOF diagonals
//! (`docs/theory.md`, section 3). Each step reports the damping forces'
//! work, which closes the trapezoidal rule's energy balance to round-off.
//! Without damping (or with `C = 0`) the undamped scheme runs, bit for bit.
//!
//! # The contact LCP
//!
//! With `G = M*^-1 [Dn^T Dt^T]`, `Q = [Dn; Dt] G` (blocks `Qnn`, `Qnt`,
//! `Qtt`), `W = [Dn; Dt] M^-1 [Dn^T Dt^T]` and
//! `H = dt [Dn; Dt] M*^-1 (M* - gamma K) M^-1 [Dn^T Dt^T]`, the end-of-step
//! gap and slip are affine in the contact forces (eqs. 52-54):
//!
//! ```text
//! r     = -K U1 + F* + dt (M* - gamma K) V1
//! gap3  = Qnn Pn + Qnt Pt + Rn + Hnn Phi + Hnt Psi,   Rn = Dn M*^-1 r + gap0
//! slip3 = Qtn Pn + Qtt Pt + Rt + Htn Phi + Htt Psi,   Rt = Dt M*^-1 r
//! ```
//!
//! and Coulomb's law turns them into the LCP of eq. 61, solved by any
//! [`LcpSolver`](crate::lcp::LcpSolver) (see [`crate::lcp`]).
//!
//! Two identities keep the step cheap. From the definition of `M*`,
//! `M*^-1 K = (I - (2/dt^2) M*^-1 M) / (2 beta)`, hence
//!
//! ```text
//! dt M*^-1 (M* - gamma K) M^-1 = dt (1 - gamma/(2 beta)) M^-1 + (gamma / (beta dt)) M*^-1
//! H = dt (1 - gamma/(2 beta)) W + (gamma / (beta dt)) Q
//! ```
//!
//! so `H` needs no solve of its own (for the trapezoidal rule `H = (2/dt) Q`),
//! and the end-of-step displacement is the free solution plus a correction
//! on the contact degrees of freedom:
//!
//! ```text
//! U3 = U1 + M*^-1 r + M*^-1 D^T (P + (gamma/(beta dt)) I) + dt (1 - gamma/(2 beta)) M^-1 D^T I
//! ```
//!
//! with `D = [Dn; Dt]`, `P = (Pn, Pt)` and `I = (Phi, Psi)`. `M*` and `M`
//! are factored with the contact degrees of freedom ordered last, so the
//! `m x m` blocks of `M*^-1` and `M^-1` on them come from the dense
//! trailing blocks of the factors, `D M*^-1 r` is known halfway through
//! the solve of `M* x = r`, and the contact term enters before its second
//! half: one sparse solve per step. While the pairs' rows do not change the
//! blocks and `Q`, `W`, `H` are reused; when the rows change (a body
//! sliding on a curved obstacle; the contact set's
//! [`rows_version`](crate::contact::ContactSet::rows_version) tells) only
//! `Q`, `W`, `H` are rebuilt, without any solve. Two factorizations are available ([`Factorization`]): faer's
//! sparse Cholesky with AMD for large meshes, and an envelope Cholesky with
//! reverse Cuthill–McKee, faster on small and slender meshes such as the
//! paper's; `Auto` chooses.
//!
//! # One product per step
//!
//! The next step needs `K U3` and `M V3` (and `K V3` when `2 beta != gamma`).
//! With `x = U3 - U1`, `f` the contact term of the solve, `M* x = r + E_c f`,
//! so `M x = (dt^2/2) (r + E_c f - 2 beta K x)`, and with eq. 43 one product
//! `q = K x` gives all three:
//!
//! ```text
//! K U3 = K U1 + q      M V3 = dt (r + E_c f - 2 beta q) - M V1 - E_c g      K V3 = (2/dt) q - K V1
//! ```
//!
//! (`g = D_c^T I` the impulses on the contact DOFs, `M M^-1 E_c g = E_c g`).
//! The products are recomputed every 64 steps, which bounds the round-off
//! of the updates.
//!
//! # The velocity jump, kept implicit
//!
//! For the trapezoidal rule (`2 beta = gamma`) with a consistent mass the
//! impulses' velocity jump `M^-1 D^T I` enters only `V3` (its coefficient
//! in `U3`, `dt (1 - gamma/(2 beta))`, is zero), and everything else a step
//! needs from the velocity is either `M V` (above) or its contact part. So
//! the velocity is kept as `V = W - M^-1 E_c p` with `p` on the contact
//! DOFs: `W3 = (2/dt) x - W1`, `p3 = g - p1`, the contact velocity is
//! `W_c - (M^-1)_cc p` and the kinetic energy `(W . M V - p . V_c) / 2`.
//! A step with impulses then needs no solve with `M`; `V` is formed only
//! when asked for ([`Integrator::velocity`]); the same pattern, a vector
//! formed on request in storage kept for it, gives the velocity of all
//! degrees of freedom in [`Simulation`](crate::problem::Simulation).
//!
//! # The impact correction (eqs. 62-67)
//!
//! After the first LCP, the pairs in contact `J_I` (`Pn > 0`) are split
//! into sticking `J_st` and slipping `J_sl` pairs, and the impulses solve
//!
//! ```text
//! (Wnn Phi + Wnt Psi)_j = -(Dn V1)_j - (2/dt) gap0_j     j in J_I     (eq. 65)
//! (Wtn Phi + Wtt Psi)_j = -(Dt V1)_j                     j in J_st    (eq. 66)
//! Psi_j = mu_j sgn(Pt_j) Phi_j                           j in J_sl    (eq. 67)
//! ```
//!
//! (zero for the other pairs); then the LCP is solved again with the new
//! right-hand side, and `U3`, `V3` follow. The system's factor is kept
//! across steps and corrected by low-rank updates when a few pairs change
//! class. As in the paper this is done
//! once per step. The paper's step 2 ("if Phi = Psi = 0, go to step 4") is
//! taken when the right-hand side of eqs. 65-67 is zero to the round-off of
//! the state, `1e3 eps (max |V1| + max |U1| / dt)` over the contact degrees
//! of freedom: in persistent contact the previous step made the normal
//! velocity of the pairs in contact vanish, and only round-off remains.
//! Known properties of this literal scheme, kept because it
//! is the paper's method: eq. 65 has no sign condition on `Phi`, so when a
//! pair closes during a step (`gap0 > 0`) it may need a tensile impulse and
//! add energy; eq. 66 has no Coulomb bound on `Psi` when a slipping pair
//! turns to stick; and the first step of an impact is perfectly inelastic
//! at the contact row (Example 2's rebound velocity is about 0.092 m/s, not
//! 0.1). The energy the impulses change is reported at every step.
//!
//! Two options address these properties (`docs/theory.md`, section 5):
//! [`ImpactCorrection::Complementarity`] solves the impulses as a
//! frictional LCP on `W` (eq. 61's form: `Phi >= 0`, Coulomb's bound on
//! `Psi`), which never pulls and never adds kinetic energy; and
//! [`MassMatrix::Redistributed`](crate::assembly::MassMatrix::Redistributed)
//! takes the mass off the contact nodes, so that no impulse is needed (the
//! correction is skipped with it) and the trapezoidal rule conserves energy
//! through an impact.

// The parts of the integrator, each owning its data: the settings
// (`parameters`), the state (`state`, with `formed_on_request`), the
// factored matrices and contact operators (`operators`, `pair_operators`),
// the read-only data of a step passed to every stage (`context`), the free
// motion (`free_motion`) and the split solve it starts (`split_solve`), the
// contact LCP over the pairs that can close (`active_set`), the impact
// correction (`correction`, by the paper's law in `impulse` or the
// complementarity law in `impact_law`), and the step that puts them
// together (`step`).
mod active_set;
mod context;
mod correction;
mod damping;
mod error;
mod formed_on_request;
mod free_motion;
mod impact_law;
mod impulse;
mod operators;
mod outcome;
mod pair_operators;
mod parameters;
mod split_solve;
mod state;
mod step;

pub(crate) use damping::check_coefficients as check_rayleigh_coefficients;
pub use damping::RayleighDamping;
pub use error::{IntegratorError, NonFiniteEntry, StepError};
pub(crate) use formed_on_request::FormedOnRequest;
pub use outcome::StepOutcome;
pub use parameters::{Factorization, ImpactCorrection, KimKwak, DEFAULT_HIGH_FREQUENCY_DAMPING};
pub use step::Integrator;
pub(crate) use step::SavedIntegrator;
