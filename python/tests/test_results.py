"""The results users look for, as numpy arrays: total contact forces,
pressure and shear per slave node, resultants per contact request and the
reactions at fixed nodes."""

import numpy as np
import pytest

import contact2d as c2d

G = 9.81


def resting_block(steel):
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.1, 0.05), 4, 2)
    problem = c2d.Problem(time_step=1e-4, gravity=(0.0, -G))
    block = problem.add_body(c2d.Body(mesh, steel))
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), block, mesh.edge_nodes("bottom"), friction=0.3)
    return problem.build()


def test_static_pressure_resultant_and_totals(steel):
    simulation = resting_block(steel)
    weight = simulation.body_mass(0) * G
    solution = simulation.solve_static()
    # Five bottom nodes: tributary lengths 0.0125, 0.025 x 3, 0.0125.
    lengths = np.array([0.0125, 0.025, 0.025, 0.025, 0.0125])
    thickness = 0.01
    pressure = solution["contact_pressure"]
    assert pressure.shape == (5,)
    force = (pressure * lengths * thickness).sum()
    assert np.all(pressure > 0.0)
    # Friction holds the bottom's Poisson expansion symmetrically.
    shear = solution["contact_shear"]
    assert abs((shear * lengths * thickness).sum()) < 1e-9 * weight
    np.testing.assert_allclose(shear, -shear[::-1], atol=1e-9 * np.abs(shear).max())
    report = simulation.last_step()
    np.testing.assert_array_equal(report["total_normal_force"], solution["normal_force"])
    np.testing.assert_array_equal(report["contact_pressure"], pressure)
    (resultant,) = simulation.contact_resultants()
    assert resultant["request"] == 0 and resultant["kind"] == "rigid_obstacle"
    assert resultant["body"] == 0
    assert resultant["force"][1] == pytest.approx(weight, rel=1e-12)
    assert abs(resultant["moment"]) < 1e-12 * weight
    np.testing.assert_allclose(resultant["point"], [0.05, 0.0], atol=1e-9)
    assert force == pytest.approx(weight, rel=1e-9)


def test_reactions_of_a_clamped_cantilever(steel):
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (1.0, 0.1), 20, 2)
    left = mesh.edge_nodes("left")
    problem = c2d.Problem(time_step=1e-4, gravity=(0.0, -G))
    problem.add_body(c2d.Body(mesh, steel, fixed_nodes=left))
    simulation = problem.build(start_from_equilibrium=True)
    weight = simulation.body_mass(0) * G
    reactions = simulation.reactions(0)
    np.testing.assert_array_equal(reactions["nodes"], np.sort(left))
    assert reactions["forces"].shape == (len(left), 2)
    assert reactions["resultant"][1] == pytest.approx(weight, rel=1e-9)
    np.testing.assert_allclose(reactions["forces"].sum(axis=0), reactions["resultant"], rtol=1e-12)
