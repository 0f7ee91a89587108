"""A failed step raises and changes nothing; the user can catch, change and go on."""

import numpy as np
import pytest

import contact2d as c2d
from conftest import assert_same, state


def test_a_failed_step_changes_nothing():
    problem = c2d.paper.oblique_plate(0.4)
    good = problem.build()
    good.run_until(0.05)
    checkpoint = good.checkpoint()

    problem.solver(c2d.Lemke(pivot_limit=1))
    failing = problem.build()
    failing.restore(checkpoint)
    before = state(failing)
    for _ in range(2):  # it fails the same way again
        with pytest.raises(c2d.StepError, match="step 11"):
            failing.step()
        assert_same(state(failing), before)
    with pytest.raises(c2d.StepError):
        failing.run_until(0.2)
    assert_same(state(failing), before)

    # Catch, change (another solver: a new simulation of the same problem
    # from the failed one's state) and continue. It agrees with the run that
    # never failed to round-off, not bit for bit: the new solver starts
    # cold, where the first one warm-started from its last step's LCP.
    problem.solver(c2d.Lemke())
    recovered = problem.build()
    recovered.restore(failing.checkpoint())
    recovered.run_until(0.2)
    good.run_until(0.2)
    assert recovered.step_count == good.step_count == 40
    np.testing.assert_allclose(recovered.displacement(0), good.displacement(0), rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(recovered.velocity(0), good.velocity(0), rtol=1e-9, atol=1e-14)


def test_a_failed_step_in_run_until_keeps_the_steps_before():
    problem = c2d.paper.oblique_plate(0.4).solver(c2d.Pgs(max_iterations=1))
    simulation = problem.build()
    seen = []
    with pytest.raises(c2d.StepError):
        simulation.run_until(0.2, callback=lambda s: seen.append(s.step_count))
    assert simulation.step_count == len(seen)
