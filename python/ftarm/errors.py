"""The exceptions ftarm raises. Each names the argument, file or element at fault."""


class Error(Exception):
    """Base class of every ftarm error."""


class InputError(Error, ValueError):
    """A bad argument: wrong shape, a NaN or infinite value, an unknown joint or frame name."""


class UrdfError(Error, ValueError):
    """A URDF that cannot be used: malformed XML, a missing link, an unsupported joint."""


class UrdfFileError(UrdfError, OSError):
    """A URDF file or one of its meshes that cannot be found or read."""


class NumericalError(Error, ArithmeticError):
    """A result that would not be finite: a singular mass matrix (a joint that moves no inertia)
    or values that overflow. Raised instead of returning NaN or infinity."""


class SceneError(Error, ValueError):
    """A scene that cannot be used: a missing or bad field (named, e.g. `obstacles[2].radius`),
    an unknown shape type, a degenerate mesh."""


class MeshError(Error, OSError):
    """A mesh file that cannot be read or holds no triangles."""


class PlanningError(Error, ValueError):
    """A start or goal that cannot be planned from: in collision (the pair is named) or
    outside the joint limits (the joint is named)."""


class SimulationError(Error, RuntimeError):
    """A simulation that diverged: a state that turned non-finite or a joint that ran away
    (the message gives the time and the joint)."""


class ScenarioError(InputError):
    """A scenario that cannot be used: an unknown key, a wrong type or a value out of range,
    named by its path (`planner.iastar.weights[2]`) in its file."""


class ScenarioFileError(Error, OSError):
    """A scenario file that cannot be found or read."""


class UrdfWarning(UserWarning):
    """A URDF that loads but holds something a user should know of, such as an inertia that no
    rigid body has (principal moments that break the triangle inequality); names the link."""


__all__ = [
    "Error",
    "InputError",
    "MeshError",
    "NumericalError",
    "PlanningError",
    "ScenarioError",
    "ScenarioFileError",
    "SceneError",
    "SimulationError",
    "UrdfError",
    "UrdfFileError",
    "UrdfWarning",
]
