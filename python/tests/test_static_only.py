"""A problem built without a time step is for static solves only."""

import pytest

import contact2d as c2d


def pressed_block(steel, time_step=None):
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.1, 0.05), 4, 2)
    problem = c2d.Problem(time_step=time_step, gravity=(0.0, -9.81))
    block = problem.add_body(c2d.Body(mesh, steel, loads=[c2d.Load.pressure("top", 1.0e6)]))
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), block, mesh.edge_nodes("bottom"), friction=0.3)
    return problem


def test_a_problem_without_a_time_step_solves_statically(steel):
    simulation = pressed_block(steel).build()
    assert simulation.is_static_only
    assert simulation.time_step == 0.0
    solution = simulation.solve_static()
    dynamic = pressed_block(steel, time_step=1e-4).build()
    assert not dynamic.is_static_only
    expected = dynamic.solve_static()
    assert (solution["normal_force"] == expected["normal_force"]).all()
    weight = simulation.body_mass(0) * 9.81
    total = 1.0e6 * 0.1 * 0.01 + weight
    assert solution["normal_force"].sum() == pytest.approx(total, rel=1e-9)


def test_stepping_it_raises_and_says_how_to_fix_it(steel):
    simulation = pressed_block(steel).build()
    for request in (simulation.step, lambda: simulation.run_until(1e-3)):
        with pytest.raises(c2d.SimulationError, match="with_time_step") as caught:
            request()
        assert isinstance(caught.value, c2d.Error)
    assert simulation.step_count == 0
    with pytest.raises(c2d.ProblemError, match="start_from_equilibrium"):
        pressed_block(steel).build(start_from_equilibrium=True)
