//! The steel block of the friction thresholds (`docs/theory.md`, section
//! 4): 0.2 x 0.1 m, 8 x 4 elements, plane stress, 10 mm thick, pressed by
//! 1 MPa on its top edge; shared by the friction-limit and impact-law tests.

use contact2d::prelude::*;

/// The block (no velocity, no other load) and its bottom nodes.
pub fn pressed_block() -> (Body, Vec<usize>) {
    let steel = Material::plane_stress(
        Isotropic {
            youngs_modulus: 2.1e11,
            poissons_ratio: 0.3,
            density: 7800.0,
        },
        0.01,
    )
    .unwrap();
    let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.1], 8, 4).unwrap();
    let bottom = mesh.edge_nodes(Edge::Bottom).unwrap();
    let block = Body::new(mesh, steel).with_load(Load::pressure(Edge::Top, 1e6));
    (block, bottom)
}
