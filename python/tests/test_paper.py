"""The paper's problems from Python are the Rust crate's, bit for bit."""

import csv
import os
import pathlib

import numpy as np
import pytest

import contact2d as c2d
from conftest import DATA, assert_same, state

FRICTIONS = ["0.0", "0.1", "0.4"]


def run_example_2(mu, directory):
    """Example 2 as `cargo run --example oblique_plate` runs it: the
    Recorder with probe A and the VTK series, every step."""
    simulation = c2d.paper.oblique_plate(float(mu)).build()
    with c2d.Recorder(
        directory, simulation, probes=[("A", 0, c2d.paper.PLATE_POINT_A)], vtk="plate"
    ) as recorder:
        recorder.record(simulation)
        t_end = c2d.paper.PLATE_STEPS * c2d.paper.PLATE_TIME_STEP
        simulation.run_until(t_end, callback=recorder.record)
    return simulation


def read(path):
    with open(path, newline="") as file:
        return list(csv.reader(file))


def reference_directories():
    """The Rust example's output kept with the tests, and a fresh one when
    CI has just run the example (CONTACT2D_RUST_OUT, the --out directory)."""
    directories = [DATA / "oblique_plate"]
    fresh = os.environ.get("CONTACT2D_RUST_OUT")
    if fresh:
        directories.append(pathlib.Path(fresh) / "oblique_plate")
    return directories


@pytest.mark.parametrize("mu", FRICTIONS)
def test_example_2_equals_the_rust_example(mu, tmp_path):
    run_example_2(mu, tmp_path)
    for reference in reference_directories():
        for table in ["history.csv", "probes.csv", "pairs.csv"]:
            if not (reference / f"mu{mu}" / table).exists():
                assert table == "pairs.csv"  # not kept in tests/data
                continue
            expected = read(reference / f"mu{mu}" / table)
            found = read(tmp_path / table)
            assert found[0] == expected[0]  # the header
            assert len(found) == len(expected)
            if table != "pairs.csv":
                assert len(found) == c2d.paper.PLATE_STEPS + 2  # header, t = 0, 40 steps
            # The same text, so the same numbers to the last digit written
            # (17 significant digits: round-trip).
            assert found == expected, f"{reference / table} differs"
    assert (tmp_path / "plate.pvd").exists()
    assert len(list(tmp_path.glob("plate_*.vtu"))) == c2d.paper.PLATE_STEPS + 1


@pytest.mark.parametrize(
    "name, problem, steps",
    [
        ("rod_impact", lambda: c2d.paper.rod_impact(), 60),
        ("oblique_plate", lambda: c2d.paper.oblique_plate(0.4), 40),
        ("round_plate", lambda: c2d.paper.round_plate(), 120),
    ],
)
def test_paper_descriptions_are_the_rust_builders(name, problem, steps):
    python = problem().build()
    rust = c2d._contact2d._rust_paper_simulation(name, 0.4)
    for _ in range(steps):
        python.step()
        rust.step()
    assert_same(state(python), state(rust))


def test_a_paper_problem_can_be_changed_and_built_again():
    problem = c2d.paper.oblique_plate(0.4)
    first = problem.build()
    problem.integrator = c2d.KimKwak.trapezoidal(impact_correction="complementarity")
    second = problem.build()
    first.run_until(0.05)
    second.run_until(0.05)
    # The complementarity law never pulls nor adds energy: a different run.
    assert not np.array_equal(first.velocity(0), second.velocity(0))
    assert problem.integrator.impact_correction == "complementarity"


def test_example_2_physics():
    """Bar theory: the plate leaves the wall at 2H/c = 0.08 s; with mu = 0 it
    slides at its initial horizontal speed (momentum conserved in x)."""
    simulation = c2d.paper.oblique_plate(0.0).build()
    mass = simulation.body_mass(0)
    simulation.run_until(0.2)
    momentum = simulation.momentum()
    assert momentum[0] == pytest.approx(mass * 0.1, rel=1e-12)
    assert momentum[1] > 0.0  # rebound
    energies = simulation.energies()
    assert abs(energies["residual"]) <= 1e-10 * energies["initial"]
