"""The rule every row of the fault-tolerance benchmark takes its gains by.

**The rule.** Each row starts from its gains as written (a controller's documented defaults,
or the row's own) and scales its loop's time scale by one factor s, the same family for every
controller: a gain with units of 1/s^n is multiplied by s^n. So:
- PID: kp x s^2, kd x s, ki x s^3; computed torque: kp x s^2, kd x s;
- MPC: its LQR-equivalent kp = sqrt(w_q / r) x s^2, so the effort weight r / s^4;
- sliding mode: lambda x s; the switching gain K x s, its boundary layer phi fixed (K / phi is
  a rate); super-twisting k1 x s, k2 x s^2;
- NTSM: eta1, eta2 and K x s (phi, p and l fixed);
- a momentum observer's gain (1/s) x s.
The monitor, the ELM and the plant are not gains and are left alone. s is taken from
`SCALES`, and each row keeps the s with the lowest median RMS joint error over the tuning
runs among those with no diverged run (ties: the smaller s).

**The tuning runs** are not the benchmark's: `TUNING_SEEDS` of the randomised fault generator
(tuning seeds, below 10,000), with its scene, start and goal (planned here with `ftarm.plan`'s
defaults, smoothed, retimed at the drawn speed), payload, noise seed, and faults of the kinds
a controller rides through (additive steps, ramps and intermittent faults, loss of
effectiveness, sensor offsets and gains), onsets at the same shares of the motion.
"""

from __future__ import annotations

import statistics
from typing import Any

import numpy as np

from . import FaultDrawOptions, Robot, Scene, Scenario, _core, plan, simulate
from .errors import InputError, SimulationError

#: The time-scale factors tried.
SCALES: tuple[float, ...] = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0)

#: The generator's seeds the rule is applied on.
TUNING_SEEDS: tuple[int, ...] = tuple(range(16))

#: The fault kinds of the tuning runs (locked and free-swinging joints are the supervisor's).
KINDS = ["additive_step", "additive_ramp", "additive_intermittent", "effectiveness", "sensor_offset", "sensor_gain"]

# Each gain argument of `simulate` and the power of s it scales with, per controller.
_POWERS = {
    "pid": {"kp": 2, "kd": 1, "ki": 3},
    "ct": {"kp": 2, "kd": 1},
    "smc": {"lambda_": 1, "k": 1, "st_k1": 1, "st_k2": 2},
    "ntsm": {"eta1": 1, "eta2": 1, "k": 1},
    "mpc": {},
}
_DEFAULT_NAMES = {"lambda_": "lambda"}


def scaled(row: dict[str, Any], s: float, dof: int = 6) -> dict[str, Any]:
    """The row's simulate arguments with its loop's time scale scaled by s (see the rule), for
    a robot of `dof` joints (a gain given once is given to each)."""
    controller = row.get("controller", "ct")
    if controller not in _POWERS:
        raise InputError(f"row.controller: unknown {controller!r} (known: {', '.join(_POWERS)})")
    twisting = row.get("switching") == "super_twisting"
    defaults = _core.option_values(f"controller.{controller}", {"switching": {"super_twisting": {}}} if twisting else None)
    if twisting:
        defaults |= {f"st_{k}": v for k, v in defaults["switching"]["super_twisting"].items()}
    out = dict(row)
    for name, power in _POWERS[controller].items():
        if name.startswith("st_") and not twisting:
            continue
        base = row.get(name, defaults.get(_DEFAULT_NAMES.get(name, name)))
        gain = np.full(dof, float(base)) if np.ndim(base) == 0 else np.asarray(base, float)
        out[name] = (gain * s**power).tolist()
    if controller == "mpc":
        w = row.get("mpc_weights", (defaults["position_weight"], defaults["velocity_weight"], defaults["effort_weight"]))
        out["mpc_weights"] = [w[0], w[1], w[2] / s**4]
    if "observer_gain" in row:
        out["observer_gain"] = (np.asarray(row["observer_gain"], float) * s).tolist()
    return out


def tuning_runs(robot: Robot | None = None) -> list[dict[str, Any]]:
    """The tuning runs: for each of `TUNING_SEEDS`, the trajectory and simulate's fixed
    arguments (faults, payload, noise, seed)."""
    robot = robot or Robot.builtin("ur5")
    runs = []
    for seed in TUNING_SEEDS:
        s = Scenario.random_faults(seed, FaultDrawOptions(kinds=KINDS))
        d = s.to_dict()
        drawn = s.plan()["t"][-1]
        res = plan(robot, Scene.builtin(d["scene"]["builtin"]), d["task"]["start"], d["task"]["goal"])
        if not res.success:
            continue
        traj = res.smooth().retime(velocity_scale=d["retiming"]["velocity_scale"])
        faults = [{**f, "onset": f["onset"] / drawn * traj.duration} for f in d["faults"]]
        sim = {"payload": d["simulation"]["payload"], "encoder_noise": 1e-4, "settle": 0.5, "seed": d["simulation"]["seed"]}
        runs.append({"seed": seed, "trajectory": traj, "faults": faults, "simulation": sim})
    return runs


def score(row: dict[str, Any], runs: list[dict[str, Any]], robot: Robot) -> dict[str, Any]:
    """The row's median RMS joint error over the runs (rad) and how many diverged."""
    rms, diverged = [], 0
    for r in runs:
        try:
            out = simulate(robot, r["trajectory"], faults=r["faults"], **r["simulation"], **row)
        except SimulationError:
            diverged += 1
            continue
        rms.append(float(np.sqrt(np.mean((out.q - out.q_ref) ** 2))))
    return {"median_rms": statistics.median(rms) if rms else float("inf"), "diverged": diverged}


def choose(row: dict[str, Any], runs: list[dict[str, Any]], robot: Robot | None = None) -> dict[str, Any]:
    """The rule applied to one row: every scale's score, and the scale kept."""
    robot = robot or Robot.builtin("ur5")
    scores = {s: score(scaled(row, s, robot.dof), runs, robot) for s in SCALES}
    fine = [s for s in SCALES if scores[s]["diverged"] == 0]
    best = min(fine or SCALES, key=lambda s: (scores[s]["median_rms"], s))
    return {"scores": scores, "scale": best, "row": scaled(row, best, robot.dof)}


__all__ = ["SCALES", "TUNING_SEEDS", "KINDS", "scaled", "tuning_runs", "score", "choose"]
