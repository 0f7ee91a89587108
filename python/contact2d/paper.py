"""The three benchmark problems of Kim & Kwak (1996), as :class:`~contact2d.Problem`
descriptions: change one setting and build.

>>> import contact2d as c2d
>>> problem = c2d.paper.oblique_plate(0.4)
>>> problem.integrator = c2d.KimKwak.trapezoidal(impact_correction="complementarity")
>>> simulation = problem.build()

Each is the same description as the Rust crate's ``contact2d::paper``
builder (same meshes, numbering, pairs and settings), so results agree with
the Rust examples bit for bit.
"""

from ._contact2d import (
    PLATE_HEIGHT,
    PLATE_INITIAL_VELOCITY,
    PLATE_POINT_A,
    PLATE_STEPS,
    PLATE_TIME_STEP,
    PLATE_WIDTH,
    ROD_STEPS,
    ROUND_STEPS,
    ROUND_TIME_STEP,
    oblique_plate,
    rod_impact,
    round_plate,
)

__all__ = [
    "rod_impact",
    "oblique_plate",
    "round_plate",
    "PLATE_STEPS",
    "PLATE_TIME_STEP",
    "PLATE_POINT_A",
    "PLATE_INITIAL_VELOCITY",
    "PLATE_WIDTH",
    "PLATE_HEIGHT",
    "ROD_STEPS",
    "ROUND_STEPS",
    "ROUND_TIME_STEP",
]
