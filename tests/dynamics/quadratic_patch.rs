//! The contact patch test (Taylor and Papadopoulos 1991) on every element
//! kind: two blocks with non-matching meshes across a flat frictionless
//! interface, a uniform pressure on top, solved statically. Mortar rows
//! transmit the uniform stress exactly (to 1e-8) between triangles and
//! quadrilaterals, linear and quadratic, and a quadratic block on a
//! linear one and the reverse: the slave nodes' forces are the consistent
//! nodal forces of the uniform pressure (for a quadratic edge `p L / 6`,
//! `2 p L / 3`, `p L / 6`), and so are the master nodes'.

use crate::curved_contact::{field_error, pressed_blocks};
use contact2d::element::ElementKind;
use contact2d::prelude::*;

const PRESSURE: f64 = 1.0e5;
const THICKNESS: f64 = 0.1;

/// The patch test of `upper` (slave, 5 x 2 cells) on `lower` (master, 3 x
/// 2 cells): the element stresses' and the interface pressure's largest
/// deviations from uniform, relative to the pressure.
fn patch(upper: ElementKind, lower: ElementKind) -> (f64, f64) {
    let sim = pressed_blocks(
        (upper, [5, 2]),
        (lower, [3, 2]),
        SurfaceMethod::Mortar,
        PRESSURE,
    );
    let contact = sim.contact();
    let slave_nodes = 5 * upper.order() + 1;
    assert_eq!(contact.len(), slave_nodes, "one pair per slave node");
    assert!((0..slave_nodes).all(|j| contact.is_active(j)));
    let forces = &sim.last_step().contact.normal_force;
    // The pressure at each slave node, Pn_j / w_j, on the deformed
    // interface (longer by the lateral strain than the reference).
    let pressures: Vec<f64> = (0..slave_nodes)
        .map(|j| forces[j] / (contact.mortar_weight(j).unwrap() * THICKNESS))
        .collect();
    let mean = pressures.iter().sum::<f64>() / pressures.len() as f64;
    let interface = pressures
        .iter()
        .map(|p| (p - mean).abs() / PRESSURE)
        .fold(0.0_f64, f64::max);
    let total: f64 = forces.iter().sum();
    let load = PRESSURE * 1.0 * THICKNESS;
    assert!((total - load).abs() < 1e-10 * load, "{total} vs {load}");
    // Every row's shares sum to 1.
    for j in 0..slave_nodes {
        let sum: f64 = contact.master_shares(j).unwrap().map(|s| s.1).sum();
        assert!((sum - 1.0).abs() < 1e-12, "pair {j}: {sum}");
    }
    (field_error(&sim, PRESSURE), interface)
}

#[test]
fn mortar_passes_the_contact_patch_test_on_every_kind() {
    use ElementKind::*;
    for (upper, lower) in [
        (Triangle3, Quadrilateral4),
        (Triangle6, Quadrilateral9),
        (Quadrilateral9, Triangle6),
        (Quadrilateral8, Quadrilateral9),
        (Quadrilateral9, Quadrilateral4),
        (Triangle6, Triangle3),
        (Quadrilateral4, Quadrilateral9),
        (Triangle3, Quadrilateral8),
    ] {
        let (field, interface) = patch(upper, lower);
        eprintln!(
            "mortar patch test, {upper:?} on {lower:?}: element stresses off by {field:.2e}, \
             interface pressure by {interface:.2e}"
        );
        assert!(field < 1e-8, "{upper:?} on {lower:?}: field {field:e}");
        assert!(
            interface < 1e-8,
            "{upper:?} on {lower:?}: interface {interface:e}"
        );
    }
}

#[test]
fn node_to_segment_does_not_pass_the_patch_test_on_quadratic_meshes() {
    let sim = pressed_blocks(
        (ElementKind::Quadrilateral9, [5, 2]),
        (ElementKind::Quadrilateral9, [3, 2]),
        SurfaceMethod::NodeToSegment,
        PRESSURE,
    );
    // Node-to-segment's forces are not the consistent ones of a uniform
    // pressure: measurably off (so the mortar test above is not passing by
    // a coincidence of the set-up).
    let field = field_error(&sim, PRESSURE);
    assert!(field > 1e-3, "{field:e}");
}
