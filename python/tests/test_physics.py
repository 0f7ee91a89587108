"""A model written in Python has the right physics."""

import numpy as np
import pytest

import contact2d as c2d

G = 9.81


def sliding_block(mu, speed, steel):
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.1, 0.05), 4, 2)
    problem = c2d.Problem(time_step=1e-4, gravity=(0.0, -G))
    block = problem.add_body(c2d.Body(mesh, steel, initial_velocity=(speed, 0.0)))
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), block, mesh.edge_nodes("bottom"), friction=mu)
    return problem.build(start_from_equilibrium=True)


@pytest.mark.parametrize("mu", [0.2, 0.5])
def test_a_block_sliding_on_a_floor_decelerates_at_mu_g(mu, steel):
    speed = 1.0
    simulation = sliding_block(mu, speed, steel)
    mass = simulation.body_mass(0)
    times, speeds = [], []

    def observe(s):
        times.append(s.time)
        speeds.append(s.body_momentum(0)[0] / mass)

    stop = 0.5 * speed / (mu * G)  # half way to rest
    simulation.run_until(stop, callback=observe, every=10)
    slope = np.polyfit(times, speeds, 1)[0]
    assert slope == pytest.approx(-mu * G, rel=2e-3)
    assert speeds[-1] == pytest.approx(speed - mu * G * times[-1], rel=2e-3)
    # Coulomb's law at the pairs that carry load: slip, |Pt| = mu Pn.
    report = simulation.last_step()
    loaded = report["normal_force"] > 0.0
    assert np.all(report["status"][loaded] == c2d.SLIP)
    np.testing.assert_allclose(
        np.abs(report["tangential_force"][loaded]), mu * report["normal_force"][loaded], rtol=1e-9
    )


def test_a_block_below_the_friction_limit_stays(steel):
    """On a floor tilted by gravity's direction with tan(angle) < mu the
    block sticks: gravity (g sin a, -g cos a), mu = 0.5, tan a = 0.3."""
    angle = np.arctan(0.3)
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.1, 0.05), 4, 2)
    problem = c2d.Problem(time_step=1e-4, gravity=(G * np.sin(angle), -G * np.cos(angle)))
    block = problem.add_body(c2d.Body(mesh, steel))
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), block, mesh.edge_nodes("bottom"), friction=0.5)
    simulation = problem.build(start_from_equilibrium=True)
    simulation.run_until(0.01)
    report = simulation.last_step()
    assert np.all(report["status"] == c2d.STICK)
    # The floor carries the weight: sum Pn = m g cos a, sum Pt balances m g sin a.
    weight = simulation.body_mass(0) * G
    assert report["normal_force"].sum() == pytest.approx(weight * np.cos(angle), rel=1e-6)
    assert abs(report["tangential_force"].sum()) == pytest.approx(weight * np.sin(angle), rel=1e-6)


def test_energy_balance_and_momentum_of_a_free_flight(steel):
    """No contact, no load: momentum and energy are conserved exactly by
    the trapezoidal rule (to round-off)."""
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.1, 0.05), 4, 2)
    problem = c2d.Problem(time_step=1e-5)
    problem.add_body(c2d.Body(mesh, steel, initial_velocity=(1.0, -2.0)))
    simulation = problem.build()
    p0 = simulation.momentum()
    simulation.run_until(1e-3)
    assert simulation.step_count == 100
    np.testing.assert_allclose(simulation.momentum(), p0, rtol=1e-12)
    np.testing.assert_allclose(simulation.velocity(0), np.tile([1.0, -2.0], (15, 1)), rtol=1e-11)
    centre = simulation.body_centre_of_mass(0)
    np.testing.assert_allclose(centre, [0.05 + 1e-3, 0.025 - 2e-3], rtol=1e-12)
    e = simulation.energies()
    assert abs(e["residual"]) <= 1e-12 * e["initial"]


def test_static_solve_of_a_pressed_block(steel):
    """A block under a top pressure p on a floor: the floor's forces add up
    to p times the top's area."""
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.1, 0.05), 4, 2)
    problem = c2d.Problem(time_step=1e-4)
    block = problem.add_body(
        c2d.Body(mesh, steel, loads=[c2d.Load.pressure("top", 1.0e6)], fixed_nodes=[])
    )
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), block, mesh.edge_nodes("bottom"), friction=0.3)
    simulation = problem.build()
    solution = simulation.solve_static()
    assert solution["normal_force"].sum() == pytest.approx(1.0e6 * 0.1 * 0.01, rel=1e-9)
    # An obstacle: one solve, no geometry to converge; friction holds every
    # free mode of the block.
    assert solution["geometry_iterations"] == 1
    assert solution["indeterminate_modes"] == []


def test_static_solve_reports_a_free_sliding(steel):
    """A block pressed on a frictionless floor: its horizontal sliding is
    indeterminate, given zero amplitude and reported."""
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.1, 0.05), 4, 2)
    problem = c2d.Problem(time_step=1e-4)
    block = problem.add_body(
        c2d.Body(mesh, steel, loads=[c2d.Load.pressure("top", 1.0e6)], fixed_nodes=[])
    )
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), block, mesh.edge_nodes("bottom"), friction=0.0)
    solution = problem.build().solve_static()
    modes = solution["indeterminate_modes"]
    assert len(modes) == 1 and modes[0]["body"] == block
    assert abs(modes[0]["translation"][0]) == pytest.approx(1.0, rel=1e-9)
