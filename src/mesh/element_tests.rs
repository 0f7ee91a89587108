//! Meshes of element kinds other than Q4: validation and queries.

use super::*;
use crate::element::ElementKind;

/// Two T6 on the unit square (diagonal 0-2), nodes: corners 0-3, then the
/// middles of 0-1, 1-2, 2-3, 3-0 and of the diagonal.
fn two_t6() -> (Vec<[f64; 2]>, Vec<Element>) {
    let nodes = vec![
        [0.0, 0.0],
        [1.0, 0.0],
        [1.0, 1.0],
        [0.0, 1.0],
        [0.5, 0.0],
        [1.0, 0.5],
        [0.5, 1.0],
        [0.0, 0.5],
        [0.5, 0.5],
    ];
    let t6 = |n: [usize; 6]| Element::new(ElementKind::Triangle6, &n).unwrap();
    (nodes, vec![t6([0, 1, 2, 4, 5, 8]), t6([0, 2, 3, 8, 6, 7])])
}

#[test]
fn quadratic_meshes_know_their_middle_nodes() {
    let (nodes, elements) = two_t6();
    let mesh = Mesh::from_elements(nodes, elements).unwrap();
    assert_eq!(mesh.order(), 2);
    assert_eq!(mesh.edge_middle(0, 2), Some(8));
    assert_eq!(mesh.edge_middle(2, 0), Some(8));
    assert_eq!(mesh.edge_middle(1, 3), None);
    assert_eq!(mesh.boundary_edges(), [[0, 1], [1, 2], [2, 3], [3, 0]]);
    assert_eq!(mesh.boundary_nodes(), [0, 1, 2, 3, 4, 5, 6, 7]);
    // The node spacing, half the shortest edge.
    assert_eq!(mesh.characteristic_length(), 0.5);
    // A mirror image keeps the middle nodes on their edges.
    let mirrored = mesh.mirrored([0.0, 0.0], [0.0, 1.0]).unwrap();
    assert_eq!(mirrored.elements()[0], [0, 2, 1, 8, 5, 4]);
    assert_eq!(mirrored.edge_middle(0, 1), Some(4));
}

#[test]
fn kinds_of_two_orders_and_unshared_middles_are_refused() {
    let (nodes, mut elements) = two_t6();
    assert_eq!(
        Element::new(ElementKind::Quadrilateral8, &[0, 1, 2]),
        Err(MeshError::WrongNodeCount {
            kind: ElementKind::Quadrilateral8,
            expected: 8,
            found: 3
        })
    );
    let mut mixed = elements.clone();
    mixed[1] = Element::triangle([0, 2, 3]);
    let mut unused = nodes.clone();
    unused.truncate(9);
    assert_eq!(
        Mesh::from_elements(unused, mixed).unwrap_err(),
        MeshError::MixedOrders {
            element: 1,
            kind: ElementKind::Triangle3,
            first: ElementKind::Triangle6
        }
    );
    // The second triangle's diagonal middle is another node at the same place.
    let mut nodes = nodes;
    nodes.push([0.5, 0.5]);
    elements[1] = Element::new(ElementKind::Triangle6, &[0, 2, 3, 9, 6, 7]).unwrap();
    assert!(matches!(
        Mesh::from_elements(nodes, elements).unwrap_err(),
        MeshError::MismatchedMiddleNode {
            first: 0,
            second: 1,
            first_middle: 8,
            second_middle: 9,
            ..
        }
    ));
}

#[test]
fn a_middle_node_off_its_edge_inverts_the_element() {
    let (mut nodes, elements) = two_t6();
    // The middle of edge 0-1 pulled across the element.
    nodes[4] = [0.5, 0.9];
    assert!(matches!(
        Mesh::from_elements(nodes, elements).unwrap_err(),
        MeshError::InvertedElement { element: 0, .. }
    ));
}
