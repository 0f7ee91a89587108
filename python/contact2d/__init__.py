"""contact2d: dynamic analysis of two-dimensional frictional contact
between elastic bodies (Kim & Kwak 1996) from Python.

Bilinear finite elements in space, the Kim–Kwak integrator in time, and one
linear complementarity problem per time step that decides, at every
contact pair, between separation, stick and slip. The computation runs in
the Rust library ``contact2d``; this package gives it numpy arrays in and
out, Python exceptions, and parameter sweeps on Dask (:func:`sweep`).

A first model (the paper's Example 2)::

    import contact2d as c2d

    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.08, 0.04), 16, 8)
    rubber = c2d.Material.plane_stress(
        youngs_modulus=1.0e4, poissons_ratio=0.0, density=1.0e4, thickness=0.01)
    problem = c2d.Problem(time_step=0.005)
    plate = problem.add_body(c2d.Body(mesh, rubber, initial_velocity=(0.1, -0.1)))
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), plate, mesh.edge_nodes("bottom"), friction=0.4)
    simulation = problem.build()
    simulation.run_until(0.2)
    print(simulation.momentum(), simulation.energies()["residual"])

The Rust documentation (``cargo doc --open``, or docs.rs/contact2d) carries
over: the Python names are the Rust builder's, in snake case, with settings
as keyword arguments.
"""

from . import errors
from ._contact2d import (
    OPEN,
    SLIP,
    STICK,
    Body,
    Checkpoint,
    KimKwak,
    Lemke,
    Load,
    Material,
    Mesh,
    Motion,
    Obstacle,
    Pgs,
    Problem,
    Recorder,
    Simulation,
    Surface,
)
from ._contact2d import RUST_VERSION as _RUST_VERSION
from .errors import (
    AssemblyError,
    ContactError,
    Error,
    FactorizationError,
    InputError,
    IntegratorError,
    InvertedElementError,
    InvertedElementStaticError,
    InvertedElementStepError,
    LcpError,
    LcpSettingError,
    MaterialError,
    MeshError,
    OutputError,
    ProblemError,
    SimulationError,
    StaticError,
    StepError,
)
from . import paper
from .sweep import sweep

__version__ = "0.1.0"

__all__ = [
    "Body",
    "Checkpoint",
    "KimKwak",
    "Lemke",
    "Load",
    "Material",
    "Mesh",
    "Motion",
    "Obstacle",
    "Pgs",
    "Problem",
    "Recorder",
    "Simulation",
    "Surface",
    "OPEN",
    "STICK",
    "SLIP",
    "paper",
    "sweep",
    "errors",
    # The exception hierarchy, as `errors` lists it.
    *errors.__all__,
]
