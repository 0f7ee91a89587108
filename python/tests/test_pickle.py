"""Results are plain data and pickle; materials pickle too."""

import pickle

import numpy as np

import contact2d as c2d
from conftest import assert_same


def test_results_pickle():
    simulation = c2d.paper.oblique_plate(0.4).build()
    simulation.run_until(0.1)
    results = {
        "report": simulation.last_step(),
        "energies": simulation.energies(),
        "displacement": simulation.displacement(0),
        "velocity": simulation.velocity(0),
        "momentum": simulation.momentum(),
        "static": None,
    }
    assert_same(pickle.loads(pickle.dumps(results)), results)


def test_outputs_are_copies():
    simulation = c2d.paper.oblique_plate(0.4).build()
    u = simulation.displacement(0)
    u[:] = 1.0
    assert np.all(simulation.displacement(0) == 0.0)
    assert u.flags.owndata or u.base is not None


def test_material_pickles():
    material = c2d.Material.plane_strain(
        youngs_modulus=2e11, poissons_ratio=0.3, density=7800.0, thickness=1.0
    )
    copy = pickle.loads(pickle.dumps(material))
    assert copy == material
    assert copy.condition == "plane_strain"
