"""Steps run with the interpreter lock released; Ctrl-C stops a long run."""

import _thread
import signal
import threading

import numpy as np
import pytest

import contact2d as c2d
from conftest import assert_same, state


def long_run(t_end):
    """Example 3 run on to t_end (100 steps per ms, 7 us to 50 us a step)."""
    return c2d.paper.round_plate().build(), t_end


def test_other_threads_run_while_a_simulation_steps():
    simulation, t_end = long_run(0.3)  # 30 000 steps: 0.2 s or more
    worker = threading.Thread(target=simulation.run_until, args=(t_end,))
    worker.start()
    # Python work that needs the interpreter lock: if run_until held it for
    # the whole run, this loop could not start before the run had ended.
    total = 0
    for i in range(200_000):
        total += i
    still_stepping = worker.is_alive()
    worker.join()
    assert still_stepping
    assert simulation.step_count == 30_000


def test_two_simulations_step_in_two_threads_with_the_same_results():
    serial = c2d.paper.oblique_plate(0.4).build()
    serial.run_until(0.2)
    simulations = [c2d.paper.oblique_plate(0.4).build() for _ in range(2)]
    threads = [threading.Thread(target=s.run_until, args=(0.2,)) for s in simulations]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s in simulations:
        assert_same(state(s), state(serial))


@pytest.fixture
def ctrl_c_raises():
    """Python's own SIGINT handler, which a process started in the
    background (SIGINT ignored, as CI may start it) does not install."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def test_ctrl_c_stops_run_until_and_leaves_a_valid_simulation(ctrl_c_raises):
    simulation, t_end = long_run(30.0)  # 3 million steps: 20 s or more
    timer = threading.Timer(0.05, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        simulation.run_until(t_end)
    timer.join()
    stopped_at = simulation.step_count
    assert 0 < stopped_at < 3_000_000
    # Valid: it goes on to the same state as a run never interrupted.
    simulation.run_until(3e-3 if stopped_at < 300 else simulation.time + 3e-3)
    reference = c2d.paper.round_plate().build()
    reference.run_until(simulation.time)
    assert_same(state(simulation), state(reference))


def test_callback_every_and_stop():
    simulation = c2d.paper.oblique_plate(0.4).build()
    seen = []
    simulation.run_until(0.2, callback=lambda s: seen.append(s.step_count), every=7)
    assert seen == [7, 14, 21, 28, 35]
    assert simulation.step_count == 40

    simulation = c2d.paper.oblique_plate(0.4).build()

    def stop_at_first_contact_force(s):
        return not np.any(s.last_step()["normal_force"] > 0.0)

    simulation.run_until(0.2, callback=stop_at_first_contact_force)
    assert simulation.step_count == 1
    assert np.any(simulation.last_step()["normal_force"] > 0.0)


def test_callback_errors_propagate():
    simulation = c2d.paper.oblique_plate(0.4).build()

    def fail(s):
        if s.step_count == 3:
            raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError):
        simulation.run_until(0.2, callback=fail)
    assert simulation.step_count == 3
