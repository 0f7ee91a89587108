//! Every invalid input to the finite-element core returns its error (never a
//! panic), the error names what is wrong, and it converts into the crate's
//! `Error`.

use contact2d::assembly::{
    add_body_force, add_edge_traction, add_edge_traction_field, element_consistent_mass,
    element_lumped_mass, element_stiffness, element_stress, AssemblyError, BodyRef, DofMap,
    MassMatrix, SystemMatrices,
};
use contact2d::material::{Isotropic, Material, MaterialError};
use contact2d::mesh::{Edge, Mesh, MeshError};

fn square() -> Vec<[f64; 2]> {
    vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
}

#[test]
fn invalid_meshes() {
    use MeshError::*;
    let ccw = vec![[0, 1, 2, 3]];
    assert_eq!(Mesh::new(vec![], ccw.clone()).unwrap_err(), EmptyMesh);
    assert_eq!(Mesh::new(square(), vec![]).unwrap_err(), EmptyMesh);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut nodes = square();
        nodes[1][0] = bad;
        assert_eq!(
            Mesh::new(nodes, ccw.clone()).unwrap_err(),
            NonFiniteCoordinate { node: 1 }
        );
    }
    assert_eq!(
        Mesh::new(square(), vec![[0, 1, 2, 4]]).unwrap_err(),
        NodeOutOfRange {
            element: 0,
            node: 4,
            node_count: 4
        }
    );
    assert_eq!(
        Mesh::new(square(), vec![[0, 1, 2, usize::MAX]]).unwrap_err(),
        NodeOutOfRange {
            element: 0,
            node: usize::MAX,
            node_count: 4
        }
    );
    assert_eq!(
        Mesh::new(square(), vec![[0, 1, 1, 3]]).unwrap_err(),
        DuplicateNodeInElement {
            element: 0,
            node: 1
        }
    );
    // clockwise and bow-tie (self-intersecting) elements; then a line and a sliver
    let mut two = square();
    two.extend([[2.0, 0.0], [2.0, 1.0]]);
    for (conn, expect_negative) in [([0, 3, 2, 1], true), ([0, 2, 1, 3], false)] {
        match Mesh::new(two.clone(), vec![[1, 4, 5, 2], conn]) {
            Err(InvertedElement { element, jacobian }) => {
                assert_eq!(element, 1);
                assert!(!expect_negative || jacobian < 0.0);
            }
            other => panic!("expected InvertedElement for {conn:?}, got {other:?}"),
        }
    }
    assert!(Mesh::new(two.clone(), vec![[0, 1, 2, 3], [1, 4, 5, 2]]).is_ok());
    let line = vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]];
    assert!(matches!(
        Mesh::new(line, ccw.clone()),
        Err(InvertedElement { element: 0, .. })
    ));
    let sliver = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1e-14], [0.0, 1e-14]];
    assert!(matches!(
        Mesh::new(sliver, ccw.clone()),
        Err(InvertedElement { .. })
    ));
    // tiny but well-shaped elements are fine: tolerances are relative
    let tiny: Vec<[f64; 2]> = square()
        .iter()
        .map(|p| [p[0] * 1e-9, p[1] * 1e-9])
        .collect();
    assert!(Mesh::new(tiny, ccw.clone()).is_ok());
    let mut extra = square();
    extra.push([0.5, 0.5]);
    assert_eq!(
        Mesh::new(extra, ccw.clone()).unwrap_err(),
        UnreferencedNode { node: 4 }
    );

    // generators
    assert_eq!(
        Mesh::rectangle([0.0, 0.0], [1.0, 1.0], 3, 0).unwrap_err(),
        InvalidDivisions { nx: 3, ny: 0 }
    );
    for (origin, size) in [
        ([0.0, f64::NAN], [1.0, 1.0]),
        ([0.0, 0.0], [0.0, 1.0]),
        ([0.0, 0.0], [1.0, -1.0]),
        ([0.0, 0.0], [f64::INFINITY, 1.0]),
        ([f64::MAX, 0.0], [f64::MAX, 1.0]),
    ] {
        assert!(matches!(
            Mesh::rectangle(origin, size, 2, 2),
            Err(InvalidRectangle { .. })
        ));
    }
    assert!(matches!(
        Mesh::rectangle([0.0, 0.0], [1.0, 1.0], usize::MAX / 2, usize::MAX / 2),
        Err(InvalidDivisions { .. })
    ));
    assert!(matches!(
        Mesh::mapped(0, 2, |s| [s, 0.0], |s| [s, 1.0]),
        Err(InvalidDivisions { nx: 0, ny: 2 })
    ));
    assert!(matches!(
        Mesh::mapped(2, 2, |s| [s, 0.0], |s| [s, 1.0 / (s - 0.5)]),
        Err(NonFiniteCoordinate { .. })
    ));
    // crossing curves
    assert!(matches!(
        Mesh::mapped(4, 2, |s| [s, 0.0], |s| [s, 1.0 - 2.0 * s]),
        Err(InvertedElement { .. })
    ));

    // queries
    let mut m = Mesh::new(square(), ccw).unwrap();
    assert_eq!(m.edge_nodes(Edge::Left).unwrap_err(), NotStructured);
    assert_eq!(
        m.add_node_set("a", vec![0, 9]).unwrap_err(),
        UnknownNode {
            node: 9,
            node_count: 4
        }
    );
    m.add_node_set("a", vec![0]).unwrap();
    assert_eq!(
        m.add_node_set("a", vec![1]).unwrap_err(),
        DuplicateNodeSet { name: "a".into() }
    );
    let mut r = Mesh::rectangle([0.0, 0.0], [1.0, 1.0], 2, 2).unwrap();
    assert!(matches!(
        r.add_node_set("top", vec![0]),
        Err(DuplicateNodeSet { .. })
    ));
    assert_eq!(r.structured_node(3, 0), None);
    assert_eq!(r.structured_node(0, 3), None);
}

#[test]
fn invalid_materials() {
    use MaterialError::*;
    for condition in [Material::plane_stress, Material::plane_strain] {
        let f = |youngs_modulus, poissons_ratio, density, thickness| {
            let parameters = Isotropic {
                youngs_modulus,
                poissons_ratio,
                density,
            };
            condition(parameters, thickness)
        };
        for e in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                f(e, 0.3, 1.0, 1.0),
                Err(InvalidYoungsModulus { .. })
            ));
        }
        for nu in [0.5, 0.7, -1.0, -2.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                f(1.0, nu, 1.0, 1.0),
                Err(InvalidPoissonsRatio { .. })
            ));
        }
        for rho in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(f(1.0, 0.3, rho, 1.0), Err(InvalidDensity { .. })));
        }
        for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(f(1.0, 0.3, 1.0, t), Err(InvalidThickness { .. })));
        }
        // the limits inside the open interval are accepted
        assert!(f(1.0, 0.4999, 1.0, 1.0).is_ok() && f(1.0, -0.999, 1.0, 1.0).is_ok());
    }
    let msg = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0,
            poissons_ratio: 0.6,
            density: 1.0,
        },
        1.0,
    )
    .unwrap_err()
    .to_string();
    assert!(msg.contains("Poisson") && msg.contains("0.6"), "{msg}");
}

#[test]
fn invalid_elements_and_loads() {
    let mat = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0,
            poissons_ratio: 0.3,
            density: 1.0,
        },
        1.0,
    )
    .unwrap();
    let cw = [[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]];
    let nan = [[0.0, 0.0], [1.0, 0.0], [f64::NAN, 1.0], [0.0, 1.0]];
    let ok = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    for coords in [cw, nan] {
        assert!(element_stiffness(&coords, &mat).is_err());
        assert!(element_consistent_mass(&coords, &mat).is_err());
        assert!(element_lumped_mass(&coords, &mat).is_err());
        assert!(element_stress(&coords, &mat, &[0.0; 8]).is_err());
    }
    assert!(
        matches!(element_stiffness(&cw, &mat), Err(AssemblyError::InvalidElement { jacobian }) if jacobian < 0.0)
    );
    assert!(matches!(
        element_stiffness(&nan, &mat),
        Err(AssemblyError::NonFinite { .. })
    ));
    assert!(matches!(
        element_stress(&ok, &mat, &[f64::NAN; 8]),
        Err(AssemblyError::NonFinite { .. })
    ));

    let mesh = Mesh::rectangle([0.0, 0.0], [2.0, 1.0], 2, 1).unwrap();
    let mut load = vec![0.0; 2 * mesh.node_count()];
    let mut wrong = vec![0.0; 3];
    assert_eq!(
        add_body_force(&mesh, &mat, [0.0, 1.0], &mut wrong),
        Err(AssemblyError::SizeMismatch {
            what: "load vector",
            expected: 12,
            found: 3
        })
    );
    assert!(matches!(
        add_edge_traction(&mesh, &mat, &[0, 1], [0.0, 1.0], &mut wrong),
        Err(AssemblyError::SizeMismatch { .. })
    ));
    assert!(matches!(
        add_body_force(&mesh, &mat, [0.0, f64::INFINITY], &mut load),
        Err(AssemblyError::NonFinite { .. })
    ));
    assert!(matches!(
        add_edge_traction(&mesh, &mat, &[], [0.0, 1.0], &mut load),
        Err(AssemblyError::EdgeTooShort { found: 0 })
    ));
    assert!(matches!(
        add_edge_traction(&mesh, &mat, &[0, 1, 6], [0.0, 1.0], &mut load),
        Err(AssemblyError::UnknownNode { node: 6, .. })
    ));
    // 1 -> 4 is the interior edge between the two elements; 0 -> 2 skips a node
    assert!(matches!(
        add_edge_traction(&mesh, &mat, &[1, 4], [0.0, 1.0], &mut load),
        Err(AssemblyError::NotABoundaryEdge {
            first: 1,
            second: 4
        })
    ));
    assert!(matches!(
        add_edge_traction(&mesh, &mat, &[0, 2], [0.0, 1.0], &mut load),
        Err(AssemblyError::NotABoundaryEdge { .. })
    ));
    assert!(matches!(
        add_edge_traction_field(
            &mesh,
            &mat,
            &[0, 1],
            |x| [1.0 / (x[0] - x[0]), 0.0],
            &mut load
        ),
        Err(AssemblyError::NonFinite { .. })
    ));
    assert!(
        load.iter().all(|&v| v == 0.0),
        "failed calls leave the load untouched"
    );
}

#[test]
fn invalid_dofs_and_assembly() {
    let mesh = Mesh::rectangle([0.0, 0.0], [2.0, 1.0], 2, 1).unwrap();
    let other = Mesh::rectangle([0.0, 0.0], [2.0, 1.0], 1, 2).unwrap();
    let mat = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1.0,
            poissons_ratio: 0.3,
            density: 1.0,
        },
        1.0,
    )
    .unwrap();
    let mut dofs = DofMap::new(&[mesh.node_count()]);
    assert_eq!(
        dofs.prescribe(1, 0, 0, 0.0),
        Err(AssemblyError::UnknownBody {
            body: 1,
            body_count: 1
        })
    );
    assert_eq!(
        dofs.prescribe(0, 6, 0, 0.0),
        Err(AssemblyError::UnknownNode {
            body: 0,
            node: 6,
            node_count: 6
        })
    );
    assert_eq!(
        dofs.prescribe(0, 0, 2, 0.0),
        Err(AssemblyError::BadComponent { component: 2 })
    );
    assert!(matches!(
        dofs.prescribe(0, 0, 0, f64::NAN),
        Err(AssemblyError::NonFinite { .. })
    ));
    assert!(matches!(
        dofs.global_dof(0, 0, 5),
        Err(AssemblyError::BadComponent { .. })
    ));

    let body = BodyRef::new(&mesh, &mat);
    assert!(matches!(
        SystemMatrices::assemble(&[body, body], &dofs, MassMatrix::Consistent),
        Err(AssemblyError::SizeMismatch {
            expected: 1,
            found: 2,
            ..
        })
    ));
    let wrong = DofMap::new(&[5]);
    assert!(matches!(
        SystemMatrices::assemble(&[body], &wrong, MassMatrix::Consistent),
        Err(AssemblyError::NodeCountMismatch {
            body: 0,
            expected: 5,
            found: 6
        })
    ));
    let mut sys = SystemMatrices::assemble(&[body], &dofs, MassMatrix::Consistent).unwrap();
    assert_eq!(
        sys.reassemble(&[BodyRef::new(&other, &mat)]),
        Err(AssemblyError::PatternMismatch { body: 0 })
    );
}

#[test]
fn errors_convert_into_the_crate_error() {
    fn build() -> Result<SystemMatrices, contact2d::Error> {
        let mesh = Mesh::rectangle([0.0, 0.0], [1.0, 1.0], 2, 2)?;
        let mat = Material::plane_stress(
            Isotropic {
                youngs_modulus: 1.0,
                poissons_ratio: 0.3,
                density: 1.0,
            },
            1.0,
        )?;
        let mut dofs = DofMap::new(&[mesh.node_count()]);
        dofs.prescribe(0, 99, 0, 0.0)?;
        Ok(SystemMatrices::assemble(
            &[BodyRef::new(&mesh, &mat)],
            &dofs,
            MassMatrix::Consistent,
        )?)
    }
    let err = build().err().unwrap();
    assert!(matches!(
        err,
        contact2d::Error::Assembly(AssemblyError::UnknownNode { node: 99, .. })
    ));
    assert!(err.to_string().contains("99"));
    let mesh_err: contact2d::Error = MeshError::EmptyMesh.into();
    assert!(matches!(mesh_err, contact2d::Error::Mesh(_)));
}

/// Found by `tests/fuzz`: a quadrilateral with two distinct nodes at one
/// point (collapsed into a triangle) has det J > 0 at the Gauss points and
/// was accepted with characteristic length 0.
#[test]
fn collapsed_quadrilaterals_are_refused() {
    use contact2d::mesh::{Mesh, MeshError};
    let nodes = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0, 1.0]];
    let e = Mesh::new(nodes, vec![[0, 1, 2, 3]]).unwrap_err();
    assert!(
        matches!(
            e,
            MeshError::CollapsedEdge {
                element: 0,
                from: 2,
                to: 3,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("two corners coincide"), "{e}");
    // The fuzzer's case: the top curve's two ends round to one point.
    let e = Mesh::mapped(1, 1, |s| [-1e6 * s, 0.0], |s| [4.79e-11 * s + 1e6, -2e6]).unwrap_err();
    assert!(matches!(e, MeshError::CollapsedEdge { .. }), "{e}");
}

/// Found by `tests/fuzz`: far from the origin round-off collapses the
/// elements, and det J computed from the absolute coordinates kept
/// cancellation noise that could be positive: the collapsed mesh was
/// accepted with characteristic length 0.
#[test]
fn meshes_collapsed_by_round_off_are_refused() {
    use contact2d::mesh::Mesh;
    let mesh = Mesh::rectangle([0.0, 0.0], [0.2, 0.02], 3, 2).unwrap();
    assert!(mesh.translated([0.0, 1e300]).is_err());
    assert!(Mesh::rectangle([0.0, 1e300], [0.2, 0.02], 3, 2).is_err());
    // Far, but not so far that the spacing is lost: still valid.
    let moved = mesh.translated([0.0, 1e6]).unwrap();
    assert!((moved.characteristic_length() / mesh.characteristic_length() - 1.0).abs() < 1e-6);
}

/// The length scale of a tiny mesh does not underflow (edge lengths by
/// `hypot`, not the square root of a sum of squares). Below about 1e-154
/// the element kernels' `1 / det J` overflows (the long fuzz run found NaN
/// stiffnesses at 2.9e-157): such a mesh is refused.
#[test]
fn tiny_meshes_keep_their_length_scale() {
    use contact2d::mesh::{Mesh, MeshError};
    let mesh = Mesh::rectangle([0.0, 0.0], [1e-150, 1e-150], 1, 1).unwrap();
    assert_eq!(mesh.characteristic_length(), 1e-150);
    // Reported as what it is (it was "inverted"): the element, its size,
    // where it is, and why it cannot be computed.
    let e = Mesh::rectangle([0.0, 0.0], [1e-155, 1e-155], 1, 1).unwrap_err();
    assert!(
        matches!(
            e,
            MeshError::UnevaluableElement { element: 0, size, position: [0.0, 0.0], .. }
                if size == 1e-155
        ),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.contains("too small") && text.contains("1e-155"),
        "{text}"
    );
}

/// An element far from the origin for its size (found by the long fuzz run:
/// corners at x = 1.8e15 with edges of 0.25, whose stiffness was NaN) is
/// refused as an element that cannot be computed, not as an inverted one,
/// with its size, its position and what is likely meant.
#[test]
fn far_off_elements_are_reported_as_such() {
    let x0 = 1814257246402884.8;
    let e = Mesh::rectangle([x0, 0.0], [0.25, 0.27], 1, 1).unwrap_err();
    assert!(
        matches!(e, MeshError::UnevaluableElement { element: 0, position, .. } if position == [x0, 0.0]),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.contains("too far from the origin") && text.contains("translate"),
        "{text}"
    );
    // The element functions say the same.
    let far = [[x0, 0.0], [x0 + 0.25, 0.0], [x0 + 0.25, 0.27], [x0, 0.27]];
    let material = Material::plane_stress(
        Isotropic {
            youngs_modulus: 1e9,
            poissons_ratio: 0.3,
            density: 1000.0,
        },
        0.01,
    )
    .unwrap();
    let e = element_stiffness(&far, &material).unwrap_err();
    assert!(
        matches!(e, AssemblyError::UnevaluableElement { .. }),
        "{e:?}"
    );
    // The same element near the origin is fine.
    assert!(Mesh::rectangle([0.0, 0.0], [0.25, 0.27], 1, 1).is_ok());
}

/// Found by `tests/fuzz`: E = f64::MAX with a density of 1e-308 was
/// accepted, and its wave speeds were infinite.
#[test]
fn materials_whose_derived_quantities_overflow_are_refused() {
    let e = Material::plane_stress(
        Isotropic {
            youngs_modulus: f64::MAX,
            poissons_ratio: 0.0,
            density: f64::MIN_POSITIVE,
        },
        1.0,
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            MaterialError::Overflow {
                quantity: "bar wave speed",
                ..
            }
        ),
        "{e}"
    );
    // Plane strain with nu near 1/2 overflows the constitutive matrix.
    let e = Material::plane_strain(
        Isotropic {
            youngs_modulus: 1e300,
            poissons_ratio: 0.49999999999999994,
            density: 1.0,
        },
        1.0,
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            MaterialError::Overflow {
                quantity: "constitutive matrix",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("wrong units"), "{e}");
}
