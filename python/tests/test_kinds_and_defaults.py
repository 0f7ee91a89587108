"""Meshes of every element kind from numpy, and the default integrator's
settings, as the Rust crate has them."""

import numpy as np
import pytest

import contact2d


def test_triangle_and_mixed_meshes_from_numpy():
    # Two triangles and a quadrilateral: a mixed linear mesh, given as rows
    # of different lengths.
    nodes = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0], [1.0, 1.0], [2.0, 1.0]])
    triangles = np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]])
    mesh = contact2d.Mesh(nodes, triangles)
    assert mesh.element_kinds == ["T3"] * 4
    assert mesh.elements.shape == (4, 3)
    mixed = contact2d.Mesh(nodes, [[0, 1, 4], [0, 4, 3], [1, 2, 5, 4]])
    assert mixed.element_kinds == ["T3", "T3", "Q4"]
    elements = mixed.elements
    assert elements.shape == (3, 4)
    assert list(elements[0]) == [0, 1, 4, -1]
    assert list(elements[2]) == [1, 2, 5, 4]
    with pytest.raises(contact2d.Error, match="5 nodes"):
        contact2d.Mesh(nodes, [[0, 1, 2, 5, 4]])


def test_a_triangle_mesh_falls_on_a_floor_and_balances_its_energy():
    nodes = np.array([[0.0, 0.001], [0.02, 0.001], [0.02, 0.021], [0.0, 0.021]])
    mesh = contact2d.Mesh(nodes, [[0, 1, 2], [0, 2, 3]])
    rubber = contact2d.Material.plane_strain(
        youngs_modulus=1e6, poissons_ratio=0.3, density=1000.0, thickness=0.01
    )
    body = contact2d.Body(mesh, rubber, gravity=(0.0, -9.81))
    problem = contact2d.Problem(time_step=1e-4)
    b = problem.add_body(body)
    problem.rigid_obstacle(contact2d.Obstacle.floor(0.0), b, [0, 1], friction=0.3)
    simulation = problem.build()
    touched = []
    simulation.run_until(
        0.03, callback=lambda s: touched.append(s.last_step()["normal_force"].sum() > 0.0)
    )
    energies = simulation.energies()
    assert any(touched)
    assert abs(energies["residual"]) <= 1e-9 * abs(energies["external_work"])


def test_the_default_integrator_is_the_crates():
    default = contact2d.KimKwak.default()
    assert default.impact_correction == "complementarity"
    assert default.high_frequency_damping == pytest.approx(0.1)
    assert not default.persistent_contact_impulses
    paper = contact2d.KimKwak.trapezoidal()
    assert paper.high_frequency_damping == 0.0 and paper.persistent_contact_impulses
    tuned = paper.replace(high_frequency_damping=0.05, persistent_contact_impulses=False)
    assert tuned.high_frequency_damping == 0.05 and not tuned.persistent_contact_impulses
