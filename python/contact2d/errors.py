"""The exceptions of contact2d.

Every error of the Rust library reaches Python as one of these classes, with
the library's message (what failed, where: body, node, pair, step, time, and
the likely fix). All derive from :class:`Error`; the ones that mean bad input
also derive from :class:`ValueError`, the ones that mean a failed solve or
step from :class:`RuntimeError`, and file errors from :class:`OSError`, so
``except ValueError`` works as it does elsewhere in Python.
"""

__all__ = [
    "Error",
    "InputError",
    "MeshError",
    "MaterialError",
    "AssemblyError",
    "ContactError",
    "IntegratorError",
    "ProblemError",
    "SimulationError",
    "LcpError",
    "LcpSettingError",
    "FactorizationError",
    "StaticError",
    "StepError",
    "InvertedElementError",
    "InvertedElementStepError",
    "InvertedElementStaticError",
    "OutputError",
]


class Error(Exception):
    """The base class of every error raised by contact2d."""


class InputError(Error, ValueError):
    """An argument that the Python layer refuses before the library sees it:
    an array of the wrong shape or type, a non-finite number, an index out
    of range, an unknown name."""


class MeshError(Error, ValueError):
    """An invalid mesh (inverted or collapsed element, unknown node, a Gmsh
    file that cannot be read, an edge of a mesh that is not structured)."""


class MaterialError(Error, ValueError):
    """Invalid material parameters (Young's modulus, Poisson's ratio,
    density, thickness)."""


class AssemblyError(Error, ValueError):
    """The finite-element matrices or loads cannot be assembled."""


class ContactError(Error, ValueError):
    """An invalid obstacle, surface or friction coefficient."""


class IntegratorError(Error, ValueError):
    """Invalid integrator settings (beta, gamma, the time step)."""


class ProblemError(Error, ValueError):
    """A problem description that cannot be built (no body, no time step,
    unknown bodies or nodes in a pair, an initial penetration, ...)."""


class SimulationError(Error, ValueError):
    """A request that a running simulation refuses (an end time in the
    past, a checkpoint of another problem); the simulation is unchanged."""


class LcpError(Error, RuntimeError):
    """A linear complementarity problem that could not be solved (ray
    termination, pivot or iteration limit)."""


class LcpSettingError(LcpError, ValueError):
    """An invalid LCP or LCP solver setting (also a :class:`ValueError`)."""


class FactorizationError(Error, RuntimeError):
    """A matrix factorization failed (a matrix not positive definite)."""


class StaticError(Error, RuntimeError):
    """The static solve failed (an unsupported rigid-body motion, a failed
    LCP); the simulation is unchanged."""


class StepError(Error, RuntimeError):
    """A time step failed; the simulation is left exactly as before the
    step, so one can change a setting (or restore a checkpoint) and go on."""


class InvertedElementError(Error, RuntimeError):
    """A step or static solution would turn an element inside out
    (det(I + grad u) <= 0 at a quadrature point): the message names the
    body, the element and the likely cause (loads in the wrong units, such
    as Pa for MPa; a time step too large; a missing support). Raised as
    :class:`InvertedElementStepError` or :class:`InvertedElementStaticError`;
    catch this class for both."""


class InvertedElementStepError(InvertedElementError, StepError):
    """A time step that would invert an element (also a :class:`StepError`);
    the simulation is left exactly as before the step."""


class InvertedElementStaticError(InvertedElementError, StaticError):
    """A static solve whose solution would invert an element (also a
    :class:`StaticError`); the simulation is unchanged."""


class OutputError(Error, OSError):
    """A result file could not be written."""
