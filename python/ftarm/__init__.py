"""ftarm: fault-tolerant motion planning and control of robot arms in nuclear facilities.

The computing is done in Rust (``ftarm._core``); this package is a thin Python layer over it.
Conventions: SI units, joint-space arrays of shape (dof,) or (N, dof), float64; spatial
quantities with the linear part first; M(q) qdd + C(q, qd) qd + G(q) = tau.
"""

from ._core import IkResult, Robot, __version__, builtin_urdf
from .errors import Error, InputError, NumericalError, UrdfError, UrdfFileError

__all__ = [
    "Error",
    "IkResult",
    "InputError",
    "NumericalError",
    "Robot",
    "UrdfError",
    "UrdfFileError",
    "__version__",
    "builtin_urdf",
]
