"""Scenarios: the paper's experiments, with the definitions ftarm states for them.

``fault_tolerance`` is the fault-tolerance benchmark (Figs. 9-10, Table 2): the built-in UR5 on
the improved A* trajectory of seed3boxes (smoothed, retimed at a quarter of the URDF's velocity
limits so that it still moves when the last fault begins), at 1 kHz, with encoder noise of
1e-4 rad, a 1 kg payload the controllers do not know, and three faults (joints numbered from 1
at the base, as in the paper; the API's indices are 0-based): +20 N m additive on joint 2 at
1.0 s, 40% loss of effectiveness on joint 3 at 1.5 s, a sensor fault alpha = 0.05,
beta = 0.01 rad on joint 4 at 2.0 s. Every controller runs on the same seeds.

Metrics per run (the medians over the seeds are reported, and the worst where it says so):
- ``max_error_after_actuator_faults`` (rad): the largest true |q - q_ref| over all joints from
  50 ms after the first actuator fault's onset to the end, except the 50 ms after each
  actuator fault's onset and the 250 ms after the sensor fault's (the target's window);
- ``max_error_after_sensor_fault`` (rad): the largest from 250 ms after the sensor fault's
  onset;
- ``tool_max_deviation`` (mm, x, y, z): the largest |tool - tool_ref| per axis over the
  target's window (Fig. 10);
- ``rms_error`` (rad): the RMS of q - q_ref over the run and the joints;
- ``mean_moving_deviation`` (mm, Table 2): the mean over the run of |tool - tool_ref|;
- ``angular_deviation`` (rad, Table 2): the mean over the run and the joints of |q - q_ref|;
- with the fault monitor (``diagnosis``): ``detection_delay`` (ms, per fault: the alarm after
  the onset of the first diagnosis on its joint and of its class, actuator or sensor; inf if
  none), ``isolation_delay`` (ms, when that diagnosis also named the right type; inf if not),
  ``wrong_type`` (faults detected but given the wrong type) and ``false_alarms`` (diagnoses
  matching no fault); over the seeds, these two are summed.
"""

from __future__ import annotations

import statistics
from typing import Any

import numpy as np

from . import Robot, Scene, gain_rule, plan, simulate
from .errors import InputError, PlanningError

#: The benchmark's faults, 0-based joint indices.
FAULTS: list[dict[str, Any]] = [
    {"kind": "additive", "joint": 1, "onset": 1.0, "magnitude": 20.0},
    {"kind": "effectiveness", "joint": 2, "onset": 1.5, "rho": 0.4},
    {"kind": "sensor", "joint": 3, "onset": 2.0, "alpha": 0.05, "beta": 0.01},
]

#: Each row's settings before the gain rule (ftarm.simulate's arguments): the controllers'
#: documented defaults, or the row's own gains as first written.
BASE_CONTROLLERS: dict[str, dict[str, Any]] = {
    "pid": {"controller": "pid"},
    "ct": {"controller": "ct"},
    "mpc": {"controller": "mpc"},
    "smc": {"controller": "smc"},
    "smc + observer": {"controller": "smc", "observer_gain": [50.0] * 6},
    "smc super-twisting": {"controller": "smc", "switching": "super_twisting"},
    "ntsm + observer": {
        "controller": "ntsm",
        "eta1": [40.0] * 6,
        "eta2": [40.0] * 6,
        "observer_gain": [100.0] * 6,
    },
    "ntsm + observer + OS-ELM": {
        "controller": "ntsm",
        "eta1": [40.0] * 6,
        "eta2": [40.0] * 6,
        "observer_gain": [100.0] * 6,
        "elm_hidden": 32,
        "elm_forgetting": 0.98,
    },
    # The baselines on the monitor's state estimate and corrected measurements (the
    # sliding-mode one also compensates its fault estimate, as the NTSM rows do), so that a
    # ratio between these rows and the NTSM ones compares controllers alone.
    "pid + monitor": {"controller": "pid", "diagnosis": True},
    "ct + monitor": {"controller": "ct", "diagnosis": True},
    "mpc + monitor": {"controller": "mpc", "diagnosis": True},
    "smc + monitor": {"controller": "smc", "diagnosis": True},
    "ntsm + monitor": {
        "controller": "ntsm",
        "eta1": [60.0] * 6,
        "eta2": [60.0] * 6,
        "k": [20.0] * 6,
        "diagnosis": True,
    },
    "ntsm + monitor + OS-ELM": {
        "controller": "ntsm",
        "eta1": [60.0] * 6,
        "eta2": [60.0] * 6,
        "k": [20.0] * 6,
        "diagnosis": True,
        "elm_hidden": 32,
        "elm_ridge": 100.0,
        "elm_forgetting": 0.999,
    },
}


#: The time-scale factor the gain rule (`ftarm.gain_rule`) kept for each row on its tuning runs
#: (the generator's seeds 0-15, not this benchmark's profile): `python benches/gain_rule.py`,
#: 2026-12-24. Four rows keep the grid's top (32); MPC's effort weight cannot go lower.
GAIN_SCALES: dict[str, float] = {
    "pid": 16.0,
    "ct": 8.0,
    "mpc": 32.0,
    "smc": 16.0,
    "smc + observer": 2.0,
    "smc super-twisting": 4.0,
    "ntsm + observer": 1.0,
    "ntsm + observer + OS-ELM": 1.0,
    "pid + monitor": 32.0,
    "ct + monitor": 16.0,
    "mpc + monitor": 32.0,
    "smc + monitor": 32.0,
    "ntsm + monitor": 2.0,
    "ntsm + monitor + OS-ELM": 2.0,
}

#: Each controller's settings in the benchmark (ftarm.simulate's arguments): every row's gains
#: by the same rule, its base row's loop time scale times its `GAIN_SCALES` factor.
CONTROLLERS: dict[str, dict[str, Any]] = {
    name: gain_rule.scaled(row, GAIN_SCALES[name]) for name, row in BASE_CONTROLLERS.items()
}


def fault_tolerance_trajectory(robot: Robot | None = None):
    """The benchmark's reference: IASA on seed3boxes, smoothed, retimed at 1 kHz."""
    robot = robot or Robot.builtin("ur5")
    # Eq. 1's lattice search on (`search_ratio`), as the benchmark's reference was first planned
    # (its thresholds were set on it): IASA's default path since, refined from the length-only
    # one, is shorter and cheaper, and a fault-tolerance benchmark does not move with it.
    res = plan(robot, Scene.builtin("seed3boxes"), planner={"iastar": {"search_ratio": 1e9}})
    if not res.success:
        raise PlanningError(f"the benchmark's plan failed: {res.reason}")
    # Accelerations at half the default (the velocity limits per second): the time-optimal
    # retiming then gives the trajectory its figures were measured on (the profile before it
    # gave each joint half its acceleration limit along the path).
    return res.smooth().retime(velocity_scale=0.25, acceleration_limits=robot.limits["velocity"], dt=1e-3)


def run_metrics(r) -> dict[str, Any]:
    """The benchmark's metrics of one SimResult (see the module's docs)."""
    t = r.t
    err = np.abs(r.q - r.q_ref)
    first_actuator = min(f["onset"] for f in FAULTS if f["kind"] != "sensor")
    sensor = next(f["onset"] for f in FAULTS if f["kind"] == "sensor")
    after_act = t >= first_actuator + 0.05
    for f in FAULTS:
        grace = 0.25 if f["kind"] == "sensor" else 0.05
        after_act &= ~((t >= f["onset"]) & (t < f["onset"] + grace))
    after_sensor = t >= sensor + 0.25
    tool_dev = np.abs(r.tool - r.tool_ref)
    out = {
        "max_error_after_actuator_faults": float(err[after_act].max()),
        "max_error_after_sensor_fault": float(err[after_sensor].max()) if after_sensor.any() else float("nan"),
        "tool_max_deviation": (1e3 * tool_dev[after_act].max(axis=0)).tolist(),
        "rms_error": float(np.sqrt(np.mean((r.q - r.q_ref) ** 2))),
        "mean_moving_deviation": float(1e3 * np.linalg.norm(r.tool - r.tool_ref, axis=1).mean()),
        "angular_deviation": float(err.mean()),
    }
    if r.q_estimate is not None:
        rep = r.diagnosis_report()
        ms = lambda v: float("inf") if v is None else 1e3 * v  # noqa: E731
        out["detection_delay"] = [ms(f["detection_delay"]) for f in rep["faults"]]
        out["isolation_delay"] = [ms(f["isolation_delay"]) for f in rep["faults"]]
        out["wrong_type"] = sum(f["detection_delay"] is not None and f["isolation_delay"] is None for f in rep["faults"])
        out["false_alarms"] = len(rep["false_alarms"])
    return out


def _seeds(seeds: Any, arg: str = "seeds") -> int:
    """A count of seeds: a whole number >= 1 (a bool is no count)."""
    if isinstance(seeds, bool) or not isinstance(seeds, (int, np.integer)) or seeds < 1:
        raise InputError(f"{arg}: expected a whole number >= 1, got {seeds!r}")
    return int(seeds)


def _controllers(controllers: dict[str, dict[str, Any]] | None) -> dict[str, dict[str, Any]]:
    """The benchmark's controllers (None: all of them); each a dict of simulate's arguments
    other than those the benchmark sets."""
    if controllers is None:
        return CONTROLLERS
    if not isinstance(controllers, dict) or not controllers:
        raise InputError(f"controllers: expected a non-empty dict of name -> simulate options, got {controllers!r}")
    fixed = {"faults", "payload", "encoder_noise", "settle", "seed"}
    for name, kw in controllers.items():
        if not isinstance(kw, dict):
            raise InputError(f"controllers[{name!r}]: expected a dict of simulate options, got {kw!r}")
        taken = fixed & set(kw)
        if taken:
            raise InputError(f"controllers[{name!r}].{sorted(taken)[0]}: set by the benchmark, not per controller")
    return controllers


def fault_tolerance(seeds: int = 30, controllers: dict[str, dict[str, Any]] | None = None) -> dict[str, dict]:
    """Run the benchmark; for each controller the medians over `seeds` seeds of the metrics."""
    seeds = _seeds(seeds)
    controllers = _controllers(controllers)
    robot = Robot.builtin("ur5")
    traj = fault_tolerance_trajectory(robot)
    out = {}
    for name, kw in controllers.items():
        runs = [
            run_metrics(
                simulate(
                    robot, traj, faults=FAULTS, payload=1.0, encoder_noise=1e-4, settle=0.5, seed=seed, **kw
                )
            )
            for seed in range(seeds)
        ]
        med: dict[str, Any] = {}
        for key in runs[0]:
            vals = [r[key] for r in runs]
            if isinstance(vals[0], list):
                med[key] = [statistics.median(v[a] for v in vals) for a in range(len(vals[0]))]
                # The targets hold at every instant of every run: the worst run counts.
                med["worst_" + key] = [max(v[a] for v in vals) for a in range(len(vals[0]))]
            else:
                med[key] = statistics.median(vals)
                med["worst_" + key] = max(vals)
        for key in ("wrong_type", "false_alarms"):
            if key in runs[0]:
                med[key] = sum(r[key] for r in runs)
        out[name] = med
    return out


def fault_tolerance_runs(seed: int = 0, controllers: dict[str, dict[str, Any]] | None = None) -> dict[str, Any]:
    """One seed of the benchmark: each controller's SimResult (for the figures of ftarm.plots)."""
    controllers = _controllers(controllers)
    robot = Robot.builtin("ur5")
    traj = fault_tolerance_trajectory(robot)
    return {
        name: simulate(robot, traj, faults=FAULTS, payload=1.0, encoder_noise=1e-4, settle=0.5, seed=seed, **kw)
        for name, kw in controllers.items()
    }


def false_alarms(seeds: int = 30, controller: str = "ntsm + monitor") -> int:
    """Diagnoses raised over `seeds` fault-free runs of the benchmark (seeds 1000 on)."""
    seeds = _seeds(seeds)
    if controller not in CONTROLLERS:
        raise InputError(f"controller: unknown {controller!r} (the benchmark's: {', '.join(CONTROLLERS)})")
    robot = Robot.builtin("ur5")
    traj = fault_tolerance_trajectory(robot)
    kw = CONTROLLERS[controller]
    return sum(
        len(simulate(robot, traj, payload=1.0, encoder_noise=1e-4, settle=0.5, seed=1000 + s, **kw).diagnoses)
        for s in range(seeds)
    )


def format_fault_tolerance(table: dict[str, dict]) -> str:
    """The benchmark's table, one row per controller."""
    head = (
        f"{'controller':26s} {'err act (rad)':>13s} {'err sensor':>10s} {'tool x/y/z (mm)':>20s} "
        f"{'rms (rad)':>10s} {'MMD (mm)':>9s} {'AD (rad)':>9s}"
    )
    rows = [head]
    for name, m in table.items():
        tool = "/".join(f"{v:.2f}" for v in m["tool_max_deviation"])
        rows.append(
            f"{name:26s} {m['max_error_after_actuator_faults']:13.4f} {m['max_error_after_sensor_fault']:10.4f} "
            f"{tool:>20s} {m['rms_error']:10.5f} {m['mean_moving_deviation']:9.3f} {m['angular_deviation']:9.5f}"
        )
    rows.append("")
    rows.append(
        f"{'worst run':26s} {'err (rad)':>13s} {'tool x/y/z (mm)':>20s} {'detect (ms)':>18s} "
        f"{'isolate (ms)':>18s} {'wrong type':>10s} {'false alarms':>12s}"
    )
    for name, m in table.items():
        tool = "/".join(f"{v:.2f}" for v in m["worst_tool_max_deviation"])
        det = "/".join(f"{v:.0f}" for v in m.get("worst_detection_delay", []))
        iso = "/".join(f"{v:.0f}" for v in m.get("worst_isolation_delay", []))
        wrong, false = m.get("wrong_type", ""), m.get("false_alarms", "")
        rows.append(
            f"{name:26s} {m['worst_max_error_after_actuator_faults']:13.4f} {tool:>20s} {det:>18s} {iso:>18s} "
            f"{wrong!s:>10s} {false!s:>12s}"
        )
    return "\n".join(rows)
