"""A failed step raises and changes nothing; the user can catch, change and go on."""

import pytest

import contact2d as c2d
from conftest import assert_same, state


def falling_plate(solver):
    """Example 2's plate 1.2 mm above the floor: the first contact (and the
    first LCP) comes at step 3 (0.5 mm a step)."""
    mesh = c2d.Mesh.rectangle((0.0, 0.0012), (0.08, 0.04), 16, 8)
    rubber = c2d.Material.plane_stress(
        youngs_modulus=1.0e4, poissons_ratio=0.0, density=1.0e4, thickness=0.01
    )
    problem = c2d.Problem(time_step=0.005, solver=solver)
    plate = problem.add_body(c2d.Body(mesh, rubber, initial_velocity=(0.1, -0.1)))
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), plate, mesh.edge_nodes("bottom"), friction=0.4)
    return problem


def test_a_failed_step_changes_nothing():
    problem = falling_plate(c2d.Lemke(pivot_limit=1))  # too few pivots for any contact LCP
    failing = problem.build()
    failing.step()
    early = failing.checkpoint()
    failing.step()
    before = state(failing)
    for _ in range(2):  # it fails the same way again
        with pytest.raises(c2d.StepError, match="step 3 .*pivot limit"):
            failing.step()
        assert_same(state(failing), before)
    with pytest.raises(c2d.StepError, match="step 3"):
        failing.run_until(0.2)
    assert_same(state(failing), before)

    # The simulation is still usable: go back to a checkpoint and step again.
    failing.restore(early)
    assert failing.step_count == 1
    failing.step()
    assert_same(state(failing), before)

    # Catch, change (another solver) and continue: the changed problem,
    # built and run to the time of the failure, is where the failed one
    # stood, bit for bit; it goes on from there.
    problem.solver(c2d.Lemke())
    recovered = problem.build()
    recovered.run_until(failing.time)
    assert_same(state(recovered), before)
    recovered.run_until(0.2)
    assert recovered.step_count == 40
    assert recovered.last_step()["lcp_pivots"] >= 0


def test_a_failed_step_in_run_until_keeps_the_steps_before():
    simulation = falling_plate(c2d.Pgs(max_iterations=1)).build()
    seen = []
    with pytest.raises(c2d.StepError, match="PGS"):
        simulation.run_until(0.2, callback=lambda s: seen.append(s.step_count))
    assert seen == [1, 2]
    assert simulation.step_count == 2
