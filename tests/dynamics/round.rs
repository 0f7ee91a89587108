//! Example 3 (round plate): LCP residual, Coulomb and contact order.

use contact2d::paper::{self, round};
use contact2d::prelude::*;

#[test]
fn round_plate_contact_sequence_and_residuals() {
    let mut sim = paper::round_plate().unwrap().build().unwrap();
    let mut first_contact = [None::<usize>; 9];
    let mut worst_residual: f64 = 0.0;
    sim.run_until(round::STEPS as f64 * round::TIME_STEP, |s| {
        let step = s.last_step();
        worst_residual = worst_residual.max(step.lcp_residual);
        for (j, status) in step.contact.status.iter().enumerate() {
            if *status != PairStatus::Open && first_contact[j].is_none() {
                first_contact[j] = Some(s.step_count());
            }
            let (pn, pt) = (
                step.contact.normal_force[j],
                step.contact.tangential_force[j],
            );
            let scale = step
                .contact
                .normal_force
                .iter()
                .fold(0.0_f64, |m, p| m.max(*p));
            assert!(pt.abs() <= round::FRICTION * pn + 1e-9 * scale.max(f64::MIN_POSITIVE));
        }
    })
    .unwrap();
    assert!(worst_residual < 1e-9, "LCP residual {worst_residual:e}");
    // Node 5 (pair 4, the lowest) touches first; contact spreads outwards
    // symmetrically in time order: each ring no earlier than the inner one.
    let first = first_contact.map(|s| s.unwrap_or(usize::MAX));
    eprintln!("first contact step per node 1..9: {first:?}");
    assert_eq!(first[4], 1);
    for ring in 1..=3 {
        assert!(first[4 - ring] >= first[4 - ring + 1] && first[4 + ring] >= first[4 + ring - 1]);
    }
}
