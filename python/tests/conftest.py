"""Shared helpers of the contact2d tests."""

import pathlib

import numpy as np
import pytest

import contact2d as c2d

HERE = pathlib.Path(__file__).resolve().parent
DATA = HERE / "data"
REPOSITORY = HERE.parent.parent


def state(simulation):
    """Everything a step can change, as plain data, for exact comparisons."""
    report = simulation.last_step()
    return {
        "time": simulation.time,
        "step_count": simulation.step_count,
        "displacement": [simulation.displacement(b) for b in range(simulation.body_count)],
        "velocity": [simulation.velocity(b) for b in range(simulation.body_count)],
        "energies": simulation.energies(),
        "report": report,
    }


def assert_same(a, b):
    """Exact (bit-for-bit) equality of nested dicts, lists, arrays and floats."""
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for key in a:
            assert_same(a[key], b[key])
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            assert_same(x, y)
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape
        assert np.array_equal(a, b, equal_nan=True), (a, b)
    else:
        assert a == b or (a != a and b != b), (a, b)


@pytest.fixture
def steel():
    return c2d.Material.plane_stress(
        youngs_modulus=2.0e11, poissons_ratio=0.3, density=7800.0, thickness=0.01
    )
