"""contact2d.sweep on a Dask LocalCluster gives the serial loop's results, bit for bit."""

import sys

import numpy as np
import pytest

import contact2d as c2d
from conftest import assert_same

distributed = pytest.importorskip("distributed")


def rebound(mu, impact="paper"):
    """Example 2: the rebound velocity, the final displacement of the plate."""
    problem = c2d.paper.oblique_plate(mu)
    problem.integrator = c2d.KimKwak.trapezoidal(impact_correction=impact)
    simulation = problem.build()
    simulation.run_until(0.2)
    return {
        "velocity": simulation.momentum() / simulation.body_mass(0),
        "displacement": simulation.displacement(0),
        "energies": simulation.energies(),
    }


POINTS = [{"mu": mu, "impact": impact} for mu in (0.0, 0.3, 0.8) for impact in ("paper", "complementarity")]


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0"
    ) as cluster:
        yield cluster


def test_sweep_on_a_client_equals_the_serial_loop(cluster):
    serial = [rebound(**point) for point in POINTS]
    with distributed.Client(cluster) as client:
        results = c2d.sweep(rebound, POINTS, client=client)
        assert client.status == "running"  # a given client stays open
    assert_same(results, serial)


def test_sweep_on_a_scheduler_address(cluster):
    results = c2d.sweep(rebound, POINTS[:2], client=cluster.scheduler_address)
    assert_same(results, [rebound(**point) for point in POINTS[:2]])


def test_sweep_on_the_embedded_cluster():
    results = c2d.sweep(rebound, POINTS[:2])
    assert_same(results, [rebound(**point) for point in POINTS[:2]])


def test_sweep_raises_the_function_s_error(cluster):
    with pytest.raises(c2d.ProblemError, match="friction"):
        c2d.sweep(rebound, [{"mu": -1.0}], client=cluster.scheduler_address)


def test_sweep_without_dask_says_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(ImportError, match=r"pip install .*sweep"):
        c2d.sweep(rebound, POINTS)
