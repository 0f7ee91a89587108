//! A Coulomb friction coefficient, validated where it is made, and the
//! limit beyond which the frictional LCP no longer resolves it.

use super::ContactError;

/// A Coulomb friction coefficient, validated (finite, non-negative, at
/// most [`Friction::MAX_COEFFICIENT`]).
///
/// Where the problem builder takes a friction coefficient it takes
/// `impl Into<f64>`: either a `Friction`, checked where it is made, or a
/// bare coefficient, checked when the problem is built (the error then
/// names the builder call it came from).
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Friction(f64);

impl Friction {
    /// The largest coefficient accepted, 100: ten times the largest dry
    /// friction coefficient of real surfaces (about 10), and the largest
    /// power of ten at which the frictional LCP still resolves a sticking
    /// pair.
    ///
    /// Why there is a limit: the LCP (eq. 61) carries `mu Qnt`, `mu Qtt`
    /// beside `Qnn`, `Qtt`, and the friction forces `Tp`, `Tm` of a
    /// sticking pair are both about `mu Pn / 2` while their difference
    /// `Pt` is of the size of `Pn`: a solution can lose the digits of `mu`
    /// twice (the basis' condition and the cancellation), so the round-off
    /// of a sticking pair's slip grows as `eps mu` to `eps mu^2` of the
    /// length scale (`eps mu` for one pair, about `eps mu^2` in the static
    /// solves measured). That slip is read against the classification tolerance, `1e-9` of
    /// the length scale ([`FrictionalContactLcp::status_tolerance`](super::FrictionalContactLcp::status_tolerance)), so
    /// `eps mu^2` must stay well below `1e-9`: `mu` well below
    /// `(1e-9 / eps)^(1/2) = 2.1e3`. Measured (`docs/theory.md`, section
    /// 4): the slip round-off of a static solve is 5e-13, 3e-10, 1e-8 and
    /// 9e-7 of the displacement at `mu` = 10, 100, 1e3 and 1e4; static
    /// solves label sticking pairs as slipping from `mu = 6.5e2` (a factor
    /// 6.5 above the limit) and fail from `1.0e4` (100); time steps fail
    /// from `1e9` with the complementarity impact law, and with the
    /// paper's from `1e4` (a state no longer finite, after 60 to 200 steps)
    /// and at the first step from `1e8` (the impulse system singular). The
    /// paper's impulses can also add energy at much smaller coefficients
    /// (`docs/theory.md`, section 5).
    pub const MAX_COEFFICIENT: f64 = 100.0;

    /// Coulomb friction with coefficient `0 <= mu <=`
    /// [`MAX_COEFFICIENT`](Self::MAX_COEFFICIENT).
    ///
    /// # Errors
    /// [`ContactError::InvalidFriction`] for a negative or non-finite
    /// `mu`; [`ContactError::FrictionTooLarge`] above the limit. A pair
    /// that must never slip needs no huge coefficient: it sticks while
    /// `|Pt| <= mu Pn`, so a coefficient above its largest ratio of
    /// tangential to normal force, 10 for example, already holds it.
    ///
    /// ```
    /// use contact2d::contact::{ContactError, Friction};
    ///
    /// assert_eq!(Friction::coulomb(0.4)?.coefficient(), 0.4);
    /// assert!(Friction::coulomb(Friction::MAX_COEFFICIENT).is_ok());
    /// assert!(matches!(
    ///     Friction::coulomb(1e10),
    ///     Err(ContactError::FrictionTooLarge { mu, .. }) if mu == 1e10
    /// ));
    /// assert!(matches!(Friction::coulomb(-0.1), Err(ContactError::InvalidFriction(_))));
    /// # Ok::<(), ContactError>(())
    /// ```
    pub fn coulomb(mu: f64) -> Result<Friction, ContactError> {
        if !(mu.is_finite() && mu >= 0.0) {
            Err(ContactError::InvalidFriction(mu))
        } else if mu > Self::MAX_COEFFICIENT {
            Err(ContactError::FrictionTooLarge {
                mu,
                limit: Self::MAX_COEFFICIENT,
            })
        } else {
            Ok(Friction(mu))
        }
    }

    /// No friction (`mu = 0`).
    pub fn frictionless() -> Friction {
        Friction(0.0)
    }

    /// The coefficient `mu`.
    pub fn coefficient(self) -> f64 {
        self.0
    }
}

impl From<Friction> for f64 {
    fn from(friction: Friction) -> f64 {
        friction.0
    }
}
