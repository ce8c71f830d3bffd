"""Typed options: one class per scenario section, with the schema's names and defaults (the
Rust option structs', written once there). `NtsmOptions(eta1=60.0)` checks its values as a
scenario file is checked (an unknown name or a wrong type raises `ScenarioError` naming it).
An options object goes wherever its section goes in a scenario dict, and a dict with the same
keys is accepted wherever an options object is:

    s = ftarm.Scenario.builtin("hotcell").to_dict()
    s["controller"] = ftarm.NtsmOptions(eta1=40.0, eta2=40.0)
    s["monitor"] = ftarm.MonitorOptions(noise=1e-5, threshold_sigma=6.0)
    ftarm.Scenario.from_dict(s).run()

The options are immutable; `replace(**values)` gives a copy with some changed.
"""

from __future__ import annotations

from typing import Any, ClassVar

from . import _core


class Options:
    """Base of the options classes: `section` names the scenario's table."""

    section: ClassVar[str]

    def __init__(self, **values: Any) -> None:
        object.__setattr__(self, "_values", _core.option_values(self.section, values))

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> Options:
        """The options from a dict with the same keys."""
        return cls(**values)

    def to_dict(self) -> dict[str, Any]:
        """Every value, the defaults included."""
        return dict(self._values)

    def replace(self, **values: Any) -> Options:
        """A copy with `values` changed."""
        return type(self)(**{**self._values, **values})

    def _scenario_entry(self) -> dict[str, Any]:
        # A tagged section (`controller.ntsm`) is written as its tag's table.
        head, _, tag = self.section.partition(".")
        return {tag: self.to_dict()} if tag else self.to_dict()

    def __getattr__(self, name: str) -> Any:
        try:
            return self._values[name]
        except KeyError:
            raise AttributeError(f"{type(self).__name__} has no option {name!r} (options: {', '.join(self._values)})") from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable: use replace({name}=...)")

    def __eq__(self, other: object) -> bool:
        return type(other) is type(self) and other._values == self._values  # type: ignore[attr-defined]

    def __hash__(self) -> int:
        return hash((type(self).__name__, repr(self._values)))

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={v!r}" for k, v in self._values.items())
        return f"{type(self).__name__}({inner})"

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | set(self._values))


class CtOptions(Options):
    """Computed torque on the nominal model (gains kp, kd: one for all joints or one per joint)."""

    section = "controller.ct"


class PidOptions(Options):
    """Per-joint PID, with gravity compensation on request."""

    section = "controller.pid"


class SmcOptions(Options):
    """Sliding mode (Eqs. 16-20): boundary layer or super-twisting switching."""

    section = "controller.smc"


class NtsmOptions(Options):
    """The paper's non-singular terminal sliding-mode FT controller (Eqs. 11-15)."""

    section = "controller.ntsm"


class MpcOptions(Options):
    """Linear MPC, a Clarabel QP per tick."""

    section = "controller.mpc"


class IastarOptions(Options):
    """The improved A* on the joint lattice (Eq. 1's cost with weights l1, l2, l3)."""

    section = "planner.iastar"


class AstarOptions(Options):
    """Plain A* on the joint lattice (length cost)."""

    section = "planner.astar"


class IastarWorkspaceOptions(Options):
    """The improved A* on the tool point's 3-D grid."""

    section = "planner.iastar_workspace"


class AstarWorkspaceOptions(Options):
    """Plain A* on the tool point's 3-D grid."""

    section = "planner.astar_workspace"


class RrtOptions(Options):
    """RRT (seeded)."""

    section = "planner.rrt"


class RrtConnectOptions(Options):
    """RRT-Connect (seeded)."""

    section = "planner.rrtconnect"


class SaOptions(Options):
    """Simulated annealing over a few waypoints (seeded)."""

    section = "planner.sa"


class TebOptions(Options):
    """A timed elastic band (seeded)."""

    section = "planner.teb"


class JointSmoothingOptions(Options):
    """Bezier corner blends in joint space (Eqs. 2-4)."""

    section = "smoothing.joint"


class ToolSmoothingOptions(Options):
    """Blends of the tool point's path, followed by IK."""

    section = "smoothing.tool"


class RetimingOptions(Options):
    """Time parameterisation within the joint limits."""

    section = "retiming"


class SimulationOptions(Options):
    """The closed loop: period, integrator, unknown payload, encoder noise, seed."""

    section = "simulation"


class MonitorOptions(Options):
    """The fault monitor: detection, isolation, the estimates the controller sees."""

    section = "monitor"


class SupervisorOptions(Options):
    """How the fault-tolerant supervisor (Fig. 5) acts on the diagnoses."""

    section = "supervisor"


class CollisionOptions(Options):
    """How collisions are checked: paddings, pairs left out."""

    section = "collision"


class FaultDrawOptions(Options):
    """The ranges the randomised fault benchmark draws its runs from (`Scenario.random_faults`)."""

    section = "random_faults"


def _document(cls: type[Options]) -> None:
    # The defaults as the Rust option struct gives them, appended to the docstring.
    fields = "\n".join(f"    {k} = {v!r}" for k, v in _core.option_values(cls.section).items())
    cls.__doc__ = f"{cls.__doc__}\n\nThe scenario's [{cls.section}]; its options and defaults:\n\n{fields}\n"


OPTIONS: list[type[Options]] = [CtOptions, PidOptions, SmcOptions, NtsmOptions, MpcOptions, IastarOptions, AstarOptions, IastarWorkspaceOptions, AstarWorkspaceOptions, RrtOptions, RrtConnectOptions, SaOptions, TebOptions, JointSmoothingOptions, ToolSmoothingOptions, RetimingOptions, SimulationOptions, MonitorOptions, SupervisorOptions, CollisionOptions, FaultDrawOptions]
for _cls in OPTIONS:
    _document(_cls)

__all__ = ["OPTIONS", "Options", "CtOptions", "PidOptions", "SmcOptions", "NtsmOptions", "MpcOptions", "IastarOptions", "AstarOptions", "IastarWorkspaceOptions", "AstarWorkspaceOptions", "RrtOptions", "RrtConnectOptions", "SaOptions", "TebOptions", "JointSmoothingOptions", "ToolSmoothingOptions", "RetimingOptions", "SimulationOptions", "MonitorOptions", "SupervisorOptions", "CollisionOptions"]
