//! Exact one-dimensional references: elastic bars in unilateral contact,
//! solved by the method of characteristics.
//!
//! The paper validates its two-dimensional results against bar theory
//! (Example 1: two rods; Example 2, with `mu = 0` and `nu = 0`, is a bar of
//! height `H` hitting a rigid wall). This module computes those bar
//! solutions exactly, so tests and figures compare against numbers rather
//! than against remembered formulas.
//!
//! # The method
//!
//! A bar of density `rho` and Young's modulus `E` carries waves at the bar
//! speed `c = sqrt(E / rho)`; with `v` the velocity and `sigma` the axial
//! stress (tension positive), `rho v_t = sigma_x` and `sigma_t = E v_x`.
//! With the impedance `Z = rho c`, the Riemann invariants
//!
//! ```text
//! R = v - sigma / Z   is constant along dx/dt = +c   (right-going)
//! L = v + sigma / Z   is constant along dx/dt = -c   (left-going)
//! ```
//!
//! Each bar is cut into cells of length `h = c tau` for one time step
//! `tau`, so that in one step every right-going invariant moves exactly one
//! cell to the right and every left-going one exactly one cell to the left:
//! the update is a shift, with no approximation at all for data that are
//! constant per cell. At an end, the invariant leaving the bar and the
//! boundary condition give the invariant entering it:
//!
//! - free end (`sigma = 0`): the face velocity is the arriving invariant;
//! - rigid wall in contact (`v = 0`): `sigma = Z L`, accepted only while
//!   it is compressive (`sigma <= 0`); otherwise the end is free;
//! - two bars in contact: continuity of `v` and `sigma` across the
//!   interface, `sigma = (L_b - R_a) / (1/Z_a + 1/Z_b)`, accepted only while
//!   compressive and while the gap is closed; otherwise both faces are free.
//!
//! Contact faces move with a constant velocity during a step, so their
//! displacements, and the gap, are exact at every step. Problems whose
//! contact would close again in the middle of a step are resolved at step
//! resolution (the gap is closed at the step where it would become
//! negative); bar theory's solutions of the paper's examples never close
//! again, and the check [`ContactHistory::reclosures`] reports it.

use thiserror::Error;

/// Errors from setting up a reference solution.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ReferenceError {
    /// A bar property is not a finite positive number (the velocity may be
    /// any finite number).
    #[error("bar {property} must be finite{}, got {value}", if *.positive { " and positive" } else { "" })]
    InvalidBar {
        /// Which property.
        property: &'static str,
        /// Its value.
        value: f64,
        /// Whether it must also be positive.
        positive: bool,
    },
    /// The number of cells must be at least one.
    #[error("a bar needs at least one cell")]
    NoCells,
    /// The two bars cannot share one characteristic time step: the length
    /// of the second bar is not an integer number of cells of length
    /// `c tau`.
    #[error("bar lengths are not commensurate with the wave speeds: the second bar would need {cells} cells")]
    Incommensurate {
        /// The non-integer number of cells the second bar would need.
        cells: f64,
    },
    /// The end time is not a finite non-negative number.
    #[error("end time must be finite and non-negative, got {0}")]
    InvalidEndTime(f64),
}

/// A uniform elastic bar: what bar theory needs to know.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bar {
    length: f64,
    youngs_modulus: f64,
    density: f64,
    initial_velocity: f64,
}

impl Bar {
    /// A bar of the given length, Young's modulus and density, stress free
    /// and moving with a uniform `initial_velocity` along its axis.
    pub fn new(
        length: f64,
        youngs_modulus: f64,
        density: f64,
        initial_velocity: f64,
    ) -> Result<Bar, ReferenceError> {
        for (property, value) in [
            ("length", length),
            ("Young's modulus", youngs_modulus),
            ("density", density),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ReferenceError::InvalidBar {
                    property,
                    value,
                    positive: true,
                });
            }
        }
        if !initial_velocity.is_finite() {
            return Err(ReferenceError::InvalidBar {
                property: "initial velocity",
                value: initial_velocity,
                positive: false,
            });
        }
        Ok(Bar {
            length,
            youngs_modulus,
            density,
            initial_velocity,
        })
    }

    /// Length.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Initial velocity.
    pub fn initial_velocity(&self) -> f64 {
        self.initial_velocity
    }

    /// Bar wave speed `c = sqrt(E / rho)`.
    pub fn wave_speed(&self) -> f64 {
        (self.youngs_modulus / self.density).sqrt()
    }

    /// Acoustic impedance `Z = rho c` (stress per unit velocity).
    pub fn impedance(&self) -> f64 {
        self.density * self.wave_speed()
    }

    /// Time for a wave to cross the bar once, `L / c`.
    pub fn transit_time(&self) -> f64 {
        self.length / self.wave_speed()
    }
}

/// Closed-form facts of a bar hitting a rigid wall end-on with speed `v`
/// (any sign of the bar's velocity; the magnitude is used).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallImpactFacts {
    /// Contact pressure `rho c |v|` (compressive, positive).
    pub contact_pressure: f64,
    /// Contact duration `2 L / c`.
    pub contact_duration: f64,
    /// Speed after separation: `|v|`, reversed (the bar is elastic).
    pub rebound_speed: f64,
}

impl WallImpactFacts {
    /// The closed form for `bar`.
    pub fn of(bar: &Bar) -> WallImpactFacts {
        WallImpactFacts {
            contact_pressure: bar.impedance() * bar.initial_velocity.abs(),
            contact_duration: 2.0 * bar.transit_time(),
            rebound_speed: bar.initial_velocity.abs(),
        }
    }
}

/// Closed-form facts of a bar of length `L1` hitting a bar of the same
/// material and length `L2 <= L1` at rest, with speed `v0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBarImpactFacts {
    /// Contact stress while loaded, `rho c v0 / 2` (compressive, positive).
    pub contact_stress: f64,
    /// First release: the unloading wave from the short bar's free end
    /// reaches the interface at `2 L2 / c`; after it the interface carries
    /// no stress.
    pub release_time: f64,
    /// The faces move together, unstressed, until `4 L2 / c` (for
    /// `L1 >= 2 L2`), when the gap opens for good.
    pub separation_time: f64,
}

impl TwoBarImpactFacts {
    /// The closed form; `None` unless the two bars have the same material
    /// and the first is at least twice as long as the second (the case of
    /// the paper's Example 1, for which the closed form below is exact).
    pub fn of(long: &Bar, short: &Bar) -> Option<TwoBarImpactFacts> {
        let same_material = relative_eq(long.youngs_modulus, short.youngs_modulus)
            && relative_eq(long.density, short.density);
        if !same_material || long.length < 2.0 * short.length {
            return None;
        }
        let relative_speed = (long.initial_velocity - short.initial_velocity).abs();
        Some(TwoBarImpactFacts {
            contact_stress: 0.5 * long.impedance() * relative_speed,
            release_time: 2.0 * short.transit_time(),
            separation_time: 4.0 * short.transit_time(),
        })
    }
}

fn relative_eq(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

/// The time history of a contact face, sampled at every characteristic
/// time step from `t = 0`.
///
/// Stresses are reported as contact pressure: compressive positive, zero
/// while the contact is open. Face velocities and displacements are along
/// the bar axis (the axis of the problem, not of the wall).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ContactHistory {
    /// Sample times `k tau` (computed as products).
    pub times: Vec<f64>,
    /// Contact pressure carried during the step that ends at `times[k]`
    /// (entry 0: the value at `t = 0+`).
    pub contact_pressure: Vec<f64>,
    /// Whether the faces were in contact during the step ending at
    /// `times[k]` (entry 0: at `t = 0+`).
    pub in_contact: Vec<bool>,
    /// Displacement of the first body's contact face at `times[k]` (zero
    /// for a rigid wall).
    pub face_displacement_first: Vec<f64>,
    /// Displacement of the second bar's contact face at `times[k]`.
    pub face_displacement_second: Vec<f64>,
    /// Gap between the faces at `times[k]`, `second - first`.
    pub gap: Vec<f64>,
    /// Velocity of every cell of the first bar at the end time, from its
    /// free end to its contact face (empty for a rigid wall).
    pub final_velocity_first: Vec<f64>,
    /// Velocity of every cell of the second bar at the end time, from its
    /// contact face to its free end.
    pub final_velocity_second: Vec<f64>,
    /// The characteristic time step `tau`.
    pub time_step: f64,
}

impl ContactHistory {
    /// Sample index of the first release: the first step without contact
    /// after a step with contact.
    pub fn first_release_index(&self) -> Option<usize> {
        (1..self.in_contact.len()).find(|&k| self.in_contact[k - 1] && !self.in_contact[k])
    }

    /// Times at which contact closes again after having opened.
    pub fn reclosures(&self) -> Vec<f64> {
        let mut opened = false;
        let mut times = Vec::new();
        for k in 1..self.in_contact.len() {
            if self.in_contact[k - 1] && !self.in_contact[k] {
                opened = true;
            }
            if opened && !self.in_contact[k - 1] && self.in_contact[k] {
                times.push(self.times[k - 1]);
            }
        }
        times
    }

    /// Mean contact pressure over `[t0, t1]`, integrating the piecewise
    /// constant history exactly.
    pub fn mean_pressure(&self, t0: f64, t1: f64) -> f64 {
        if t1.is_nan() || t0.is_nan() || t1 <= t0 {
            return 0.0;
        }
        let tau = self.time_step;
        let mut integral = 0.0;
        for k in 1..self.times.len() {
            let (a, b) = (self.times[k] - tau, self.times[k]);
            let overlap = (b.min(t1) - a.max(t0)).max(0.0);
            integral += overlap * self.contact_pressure[k];
        }
        integral / (t1 - t0)
    }

    /// The first time, at step resolution, at which the gap is positive
    /// after contact was made.
    pub fn gap_opening_time(&self) -> Option<f64> {
        let scale = self
            .face_displacement_first
            .iter()
            .chain(&self.face_displacement_second)
            .fold(0.0_f64, |m, x| m.max(x.abs()));
        let threshold = 1e-9 * scale;
        (1..self.gap.len())
            .find(|&k| self.in_contact[..k].iter().any(|&c| c) && self.gap[k] > threshold)
            .map(|k| self.times[k])
    }
}

/// One bar cut into characteristic cells.
struct BarCells {
    impedance: f64,
    /// Right-going invariants `v - sigma / Z`, cell 0 at the left.
    right: Vec<f64>,
    /// Left-going invariants `v + sigma / Z`.
    left: Vec<f64>,
}

impl BarCells {
    fn new(bar: &Bar, cells: usize) -> BarCells {
        let v = bar.initial_velocity;
        BarCells {
            impedance: bar.impedance(),
            right: vec![v; cells],
            left: vec![v; cells],
        }
    }

    /// Invariant arriving at the left face during the next step.
    fn arriving_left(&self) -> f64 {
        self.left[0]
    }

    /// Invariant arriving at the right face during the next step.
    fn arriving_right(&self) -> f64 {
        self.right[self.right.len() - 1]
    }

    /// Shift every invariant by one cell; the ends receive the given
    /// entering invariants.
    fn advance(&mut self, entering_left: f64, entering_right: f64) {
        self.right.rotate_right(1);
        self.right[0] = entering_left;
        self.left.rotate_left(1);
        let last = self.left.len() - 1;
        self.left[last] = entering_right;
    }

    fn velocities(&self) -> Vec<f64> {
        self.right
            .iter()
            .zip(&self.left)
            .map(|(r, l)| 0.5 * (r + l))
            .collect()
    }
}

fn check_end_time(t_end: f64) -> Result<(), ReferenceError> {
    if t_end.is_finite() && t_end >= 0.0 {
        Ok(())
    } else {
        Err(ReferenceError::InvalidEndTime(t_end))
    }
}

/// A bar hitting a rigid wall at `x = 0`: the bar lies on the side `x > 0`
/// and moves with a negative initial velocity towards the wall (the set-up
/// of Example 2's vertical motion, where the wall is `y = 0`). The bar is
/// stress free and touches the wall at `t = 0`; its far end is free.
///
/// `cells` characteristic cells give the time step `tau = L / (cells c)`;
/// for this problem every `cells >= 1` is exact at the sample times.
pub fn bar_against_wall(
    bar: &Bar,
    cells: usize,
    t_end: f64,
) -> Result<ContactHistory, ReferenceError> {
    if cells == 0 {
        return Err(ReferenceError::NoCells);
    }
    check_end_time(t_end)?;
    let tau = bar.length / cells as f64 / bar.wave_speed();
    let bar_cells = BarCells::new(bar, cells);
    Ok(simulate(None, bar_cells, tau, t_end, bar.length))
}

/// Two bars on one axis: `first` on the left, `second` on the right; their
/// faces touch with zero gap at `t = 0` and their far ends are free. The
/// first bar is cut into `cells` cells; the second gets the number of cells
/// of the same characteristic time step, which must be an integer.
pub fn two_bars(
    first: &Bar,
    second: &Bar,
    cells: usize,
    t_end: f64,
) -> Result<ContactHistory, ReferenceError> {
    if cells == 0 {
        return Err(ReferenceError::NoCells);
    }
    check_end_time(t_end)?;
    let tau = first.length / cells as f64 / first.wave_speed();
    let second_cells_exact = second.length / (second.wave_speed() * tau);
    let second_cells = second_cells_exact.round();
    if second_cells < 1.0 || (second_cells_exact - second_cells).abs() > 1e-9 * second_cells {
        return Err(ReferenceError::Incommensurate {
            cells: second_cells_exact,
        });
    }
    let a = BarCells::new(first, cells);
    let b = BarCells::new(second, second_cells as usize);
    let length_scale = first.length.max(second.length);
    Ok(simulate(Some(a), b, tau, t_end, length_scale))
}

/// The common time loop. `first` is `None` for a rigid wall: a body of
/// infinite impedance at rest, for which the interface formulas below reduce
/// to `v = 0`, `sigma = Z_b L_b`.
fn simulate(
    mut first: Option<BarCells>,
    mut second: BarCells,
    tau: f64,
    t_end: f64,
    length_scale: f64,
) -> ContactHistory {
    let steps = (t_end / tau - 1e-9).ceil().max(0.0) as usize;
    let zb = second.impedance;
    // Stress and gap thresholds relative to the problem's own scales: the
    // impedance times the largest invariant, and the bars' length.
    let velocity_scale = first
        .iter()
        .flat_map(|a| a.right.iter())
        .chain(second.right.iter())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let stress_threshold = 1e-12 * zb * velocity_scale;
    let gap_threshold = 1e-14 * length_scale;

    let mut history = ContactHistory {
        time_step: tau,
        ..ContactHistory::default()
    };
    let (mut ua, mut ub) = (0.0_f64, 0.0_f64);
    let record = |history: &mut ContactHistory, t: f64, ua: f64, ub: f64, stress: f64| {
        history.times.push(t);
        history.face_displacement_first.push(ua);
        history.face_displacement_second.push(ub);
        history.gap.push(ub - ua);
        history.contact_pressure.push((-stress).max(0.0));
        history.in_contact.push(-stress > stress_threshold);
    };
    // Sample 0 is a placeholder replaced by the state at t = 0+ below.
    record(&mut history, 0.0, ua, ub, 0.0);
    for k in 1..=steps.max(1) {
        let from_b = second.arriving_left();
        let (from_a, inverse_za) = match &first {
            Some(a) => (a.arriving_right(), 1.0 / a.impedance),
            None => (0.0, 0.0),
        };
        // Both faces pressed together: continuity of velocity and stress.
        let bonded_stress = (from_b - from_a) / (inverse_za + 1.0 / zb);
        let closed = ub - ua <= gap_threshold;
        let (velocity_a, velocity_b, stress) = if closed && bonded_stress <= 0.0 {
            let velocity = from_b - bonded_stress / zb;
            (velocity, velocity, bonded_stress)
        } else {
            // Open: both faces free (for a wall, the wall stays at rest).
            let velocity_a = if first.is_some() { from_a } else { 0.0 };
            (velocity_a, from_b, 0.0)
        };
        if let Some(a) = first.as_mut() {
            let entering_a = velocity_a + stress * inverse_za;
            let free_left = a.arriving_left();
            a.advance(free_left, entering_a);
        }
        let entering_b = velocity_b - stress / zb;
        let free_right = second.arriving_right();
        second.advance(entering_b, free_right);
        ua += velocity_a * tau;
        ub += velocity_b * tau;
        if ub < ua {
            // Closed again within the step: resolved at step resolution.
            let meet = 0.5 * (ua + ub);
            ua = meet;
            ub = meet;
        }
        if k <= steps {
            record(&mut history, k as f64 * tau, ua, ub, stress);
        }
        if k == 1 {
            history.contact_pressure[0] = (-stress).max(0.0);
            history.in_contact[0] = -stress > stress_threshold;
        }
    }
    if let Some(a) = &first {
        history.final_velocity_first = a.velocities();
    }
    history.final_velocity_second = second.velocities();
    history
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Example 2's vertical motion: H = 0.04 m, E = rho = 1e4, v = -0.1 m/s.
    #[test]
    fn bar_against_wall_matches_closed_form() {
        let bar = Bar::new(0.04, 1.0e4, 1.0e4, -0.1).unwrap();
        let facts = WallImpactFacts::of(&bar);
        assert_relative_eq!(facts.contact_pressure, 1000.0, max_relative = 1e-12);
        assert_relative_eq!(facts.contact_duration, 0.08, max_relative = 1e-12);
        let history = bar_against_wall(&bar, 8, 0.2).unwrap();
        let tau = history.time_step;
        assert_relative_eq!(tau, 0.005, max_relative = 1e-12);
        for (k, &t) in history.times.iter().enumerate() {
            let loaded = t <= facts.contact_duration * (1.0 + 1e-12);
            let expected = if loaded { 1000.0 } else { 0.0 };
            assert_relative_eq!(history.contact_pressure[k], expected, max_relative = 1e-12);
            assert_eq!(history.in_contact[k], loaded, "step {k}");
            let expected_u = (0.1 * (t - 0.08)).max(0.0);
            assert_relative_eq!(
                history.face_displacement_second[k],
                expected_u,
                epsilon = 1e-14
            );
        }
        // After release the whole bar moves away with the reversed velocity.
        for v in &history.final_velocity_second {
            assert_relative_eq!(*v, 0.1, max_relative = 1e-12);
        }
        assert!(history.reclosures().is_empty());
    }

    /// Example 1: a 0.2 m steel rod hits a 0.1 m steel rod at 1 m/s.
    #[test]
    fn two_bars_match_closed_form() {
        let long = Bar::new(0.2, 2.058e11, 7850.0, 1.0).unwrap();
        let short = Bar::new(0.1, 2.058e11, 7850.0, 0.0).unwrap();
        let facts = TwoBarImpactFacts::of(&long, &short).unwrap();
        assert_relative_eq!(facts.contact_stress, 20.10e6, max_relative = 1e-3);
        assert_relative_eq!(facts.release_time, 39.06e-6, max_relative = 1e-3);
        let history = two_bars(&long, &short, 60, 150e-6).unwrap();
        for (k, &t) in history.times.iter().enumerate() {
            let loaded = t <= facts.release_time * (1.0 + 1e-9);
            let expected = if loaded { facts.contact_stress } else { 0.0 };
            assert_relative_eq!(history.contact_pressure[k], expected, max_relative = 1e-9);
            // Faces together until 4 L2 / c, apart afterwards.
            let apart = t > facts.separation_time * (1.0 + 1e-9);
            assert_eq!(history.gap[k] > 1e-12, apart, "step {k} at t = {t}");
        }
        assert_relative_eq!(
            history.mean_pressure(0.0, facts.release_time),
            facts.contact_stress,
            max_relative = 1e-9
        );
        let release = history.times[history.first_release_index().unwrap()];
        assert_relative_eq!(
            release,
            facts.release_time + history.time_step,
            max_relative = 1e-9
        );
        assert_relative_eq!(
            history.gap_opening_time().unwrap(),
            facts.separation_time + history.time_step,
            max_relative = 1e-9
        );
        assert!(history.reclosures().is_empty());
        // Momentum is conserved: rho A (L1 v1 + L2 v2) = rho A L1 v0.
        let h1 = 0.2 / 60.0;
        let momentum: f64 = history.final_velocity_first.iter().sum::<f64>() * h1
            + history.final_velocity_second.iter().sum::<f64>() * h1;
        assert_relative_eq!(momentum, 0.2, max_relative = 1e-12);
    }

    #[test]
    fn invalid_input_is_an_error() {
        assert!(Bar::new(0.0, 1.0, 1.0, 0.0).is_err());
        assert!(Bar::new(1.0, f64::NAN, 1.0, 0.0).is_err());
        assert!(Bar::new(1.0, 1.0, -1.0, 0.0).is_err());
        assert!(Bar::new(1.0, 1.0, 1.0, f64::INFINITY).is_err());
        let bar = Bar::new(1.0, 1.0, 1.0, -1.0).unwrap();
        assert_eq!(bar_against_wall(&bar, 0, 1.0), Err(ReferenceError::NoCells));
        assert!(bar_against_wall(&bar, 4, -1.0).is_err());
        let odd = Bar::new(0.3333, 1.0, 1.0, 0.0).unwrap();
        assert!(matches!(
            two_bars(&bar, &odd, 3, 1.0),
            Err(ReferenceError::Incommensurate { .. })
        ));
    }
}
