from typing import Optional

from . import KimKwak, Problem

PLATE_STEPS: int
PLATE_TIME_STEP: float
PLATE_POINT_A: int
PLATE_INITIAL_VELOCITY: tuple[float, float]
PLATE_WIDTH: float
PLATE_HEIGHT: float
ROD_STEPS: int
ROUND_STEPS: int
ROUND_TIME_STEP: float

def rod_impact(integrator: Optional[KimKwak] = None, refinement: int = 1) -> Problem: ...
def oblique_plate(mu: float, refinement: int = 1) -> Problem: ...
def round_plate() -> Problem: ...
