//! The energies of a simulation's state and the works done on it: the
//! terms of the energy balance.

/// Energies of the current state and the works accumulated since `t = 0`.
///
/// With the trapezoidal rule (`gamma = 1/2`, `beta = 1/4`) the scheme
/// satisfies, at every step and to round-off,
///
/// ```text
/// kinetic + elastic = initial + external_work + contact_work
///                    + impulse_energy_change + prescribed_work + damping_work
/// ```
///
/// and with `gamma > 1/2` the difference is the numerical dissipation:
/// [`Energies::residual`] is that difference, [`Energies::relative_residual`]
/// the same relative to the energies involved. `history.csv`
/// ([`HistoryWriter`](crate::output::HistoryWriter)) writes every term
/// under the same name and sign.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energies {
    /// `kinetic + elastic` at `t = 0`.
    pub initial: f64,
    /// `V^T M V / 2`.
    pub kinetic: f64,
    /// `U^T K U / 2` over all degrees of freedom.
    pub elastic: f64,
    /// Work of the external loads since `t = 0`.
    pub external_work: f64,
    /// Work of the contact forces since `t = 0` (negative: contact
    /// absorbs energy).
    pub contact_work: f64,
    /// Kinetic energy change of all impact impulses since `t = 0`
    /// (negative when they removed energy).
    pub impulse_energy_change: f64,
    /// Work done on the bodies through their prescribed motions
    /// ([`Motion`](super::Motion)) since `t = 0`: by the supports that
    /// drive them, and by any load on the driven degrees of freedom (zero
    /// without motions; fixed and constant prescribed displacements do no
    /// work).
    pub prescribed_work: f64,
    /// Work of the Rayleigh damping forces
    /// ([`Body::with_rayleigh_damping`](super::Body::with_rayleigh_damping))
    /// and of the integrator's high-frequency damping
    /// ([`KimKwak::with_high_frequency_damping`](crate::integrator::KimKwak::with_high_frequency_damping),
    /// on by default) since `t = 0`: negative, minus the energy damping dissipated (zero
    /// without damping). Evaluated as the scheme's damping force times the
    /// displacement increment of each step, so that the balance closes to
    /// round-off with the trapezoidal rule.
    pub damping_work: f64,
}

impl Energies {
    /// `kinetic + elastic`.
    pub fn total(&self) -> f64 {
        self.kinetic + self.elastic
    }

    /// The work done on the system since `t = 0` by everything outside
    /// it: `external_work + contact_work + impulse_energy_change +
    /// prescribed_work + damping_work` (every work term of the balance enters here, so
    /// that [`Energies::residual`] and `history.csv` stay one balance).
    pub fn work(&self) -> f64 {
        self.external_work
            + self.contact_work
            + self.impulse_energy_change
            + self.prescribed_work
            + self.damping_work
    }

    /// The energy balance's residual, J: `kinetic + elastic - initial -`
    /// [`work`](Self::work) (all the work terms, damping included).
    /// Zero to round-off with the trapezoidal rule; with `gamma > 1/2` it
    /// is minus the energy the scheme dissipated (negative).
    pub fn residual(&self) -> f64 {
        self.total() - self.initial - self.work()
    }

    /// The scale [`Energies::relative_residual`] divides by: the largest
    /// magnitude of the balance's terms (`initial`, `kinetic`, `elastic`,
    /// and each work), all of the current state. For an impact it is the
    /// initial energy; for a body loaded from rest, the external work.
    pub fn scale(&self) -> f64 {
        [
            self.initial,
            self.kinetic,
            self.elastic,
            self.external_work,
            self.contact_work,
            self.impulse_energy_change,
            self.prescribed_work,
            self.damping_work,
        ]
        .iter()
        .fold(0.0_f64, |m, x| m.max(x.abs()))
    }

    /// [`Energies::residual`] divided by [`Energies::scale`] (0 when every
    /// term is zero, a body at rest without loads): about `1e-15` for the
    /// trapezoidal rule.
    pub fn relative_residual(&self) -> f64 {
        let scale = self.scale();
        if scale > 0.0 {
            self.residual() / scale
        } else {
            0.0
        }
    }
}
