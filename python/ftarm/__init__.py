"""ftarm: fault-tolerant motion planning and control of robot arms in nuclear facilities.

The computing is done in Rust (``ftarm._core``); this package is a thin Python layer over it.
Conventions: SI units, joint-space arrays of shape (dof,) or (N, dof), float64; spatial
quantities with the linear part first; M(q) qdd + C(q, qd) qd + G(q) = tau.
"""

from ._core import (
    CollisionWorld,
    EdgeCheck,
    IkResult,
    PlanResult,
    Robot,
    RunResult,
    Scenario,
    Scene,
    SimResult,
    SmoothedPath,
    Trajectory,
    __version__,
    builtin_urdf,
    ilc,
    path_metrics,
    plan,
    simulate,
)
from .errors import (
    Error,
    InputError,
    MeshError,
    NumericalError,
    PlanningError,
    ScenarioError,
    ScenarioFileError,
    SceneError,
    SimulationError,
    UrdfError,
    UrdfFileError,
    UrdfWarning,
)

__all__ = [
    "CollisionWorld",
    "EdgeCheck",
    "Error",
    "IkResult",
    "InputError",
    "MeshError",
    "NumericalError",
    "PlanResult",
    "PlanningError",
    "Robot",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "ScenarioFileError",
    "Scene",
    "SceneError",
    "SimResult",
    "SimulationError",
    "SmoothedPath",
    "Trajectory",
    "UrdfError",
    "UrdfFileError",
    "UrdfWarning",
    "__version__",
    "builtin_urdf",
    "ilc",
    "path_metrics",
    "plan",
    "simulate",
]
