"""The dose against the path length, over Eq. 1's dose weight: `dose_sweep(scenario)` plans the
scenario's task (smoothed and retimed as the scenario says) at each l3 with l1 = 1 - l3 and
l2 = 0, and measures the dose summed over the arm's dose points (each joint's actuator and the
tool) and the tool's travel. `ftarm plan SCENARIO --sweep-dose` prints it and plots it.
"""

from __future__ import annotations

import csv
import time
from pathlib import Path

import numpy as np

from . import _core
from .errors import InputError

#: The dose weights swept by default: l3 = 0, 0.1, ..., 0.9 (l3 = 1 leaves no length term).
DEFAULT_L3 = tuple(round(0.1 * k, 1) for k in range(10))

#: The planners whose options carry Eq. 1's weights.
WEIGHTED = ("iastar", "iastar_workspace")


def dose_sweep(scenario, l3_values=DEFAULT_L3) -> list[dict]:
    """One row per l3: l3, success, reason, dose (Sv, summed over the dose points), tool path
    length (m), joint path length (rad), duration (s), planning time (s: planning, smoothing
    and retiming, the scenario's collision world built each time)."""
    spec = scenario.to_dict()
    planner = spec.get("planner") or {"iastar": {}}
    name = next(iter(planner))
    if name not in WEIGHTED:
        raise InputError(f"scenario: its planner is {name}; the dose sweep needs one of {', '.join(WEIGHTED)}")
    robot, scene = scenario.robot(), scenario.scene()
    world = _core.CollisionWorld(robot, scene)
    rows = []
    for l3 in l3_values:
        if not 0.0 <= l3 < 1.0:
            raise InputError(f"l3_values: each must lie in [0, 1), got {l3}")
        options = dict(planner[name] or {})
        options["weights"] = [1.0 - l3, 0.0, l3]
        one = scenario.with_planner({name: options})
        t0 = time.perf_counter()
        p = one.plan()
        row = {"l3": l3, "success": bool(p["success"]), "reason": p["reason"], "planning_time": time.perf_counter() - t0}
        if p["success"]:
            q, t = np.asarray(p["q"]), np.asarray(p["t"])
            tool = robot.fk(q, robot.default_frame)[:, :3, 3]
            row |= {
                "dose": float(sum(_core.dose_per_point(world, scene, t, q).values())),
                "tool_length": float(np.linalg.norm(np.diff(tool, axis=0), axis=1).sum()),
                "joint_length": float(np.linalg.norm(np.diff(q, axis=0), axis=1).sum()),
                "duration": float(t[-1]),
            }
        rows.append(row)
    return rows


def table(rows: list[dict]) -> str:
    """The sweep as text, a line per l3."""
    lines = [f"{'l3':>4}  {'dose (mSv)':>11}  {'tool (m)':>8}  {'joints (rad)':>12}  {'planned in':>10}"]
    for r in rows:
        if r["success"]:
            lines.append(
                f"{r['l3']:4.1f}  {1e3 * r['dose']:11.3f}  {r['tool_length']:8.3f}  {r['joint_length']:12.3f}"
                f"  {1e3 * r['planning_time']:7.1f} ms"
            )
        else:
            lines.append(f"{r['l3']:4.1f}  no path: {r['reason']}")
    return "\n".join(lines)


def write(rows: list[dict], out: Path, title: str) -> list[Path]:
    """sweep.csv and sweep.png (the dose against the tool's travel, each point labelled by
    its l3) in `out`."""
    from matplotlib.figure import Figure

    out.mkdir(parents=True, exist_ok=True)
    keys = ["l3", "success", "reason", "dose", "tool_length", "joint_length", "duration", "planning_time"]
    with open(out / "sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    fig = Figure(figsize=(6, 4), layout="constrained")
    ax = fig.add_subplot()
    ok = [r for r in rows if r["success"]]
    ax.plot([r["tool_length"] for r in ok], [1e3 * r["dose"] for r in ok], "o-", color="tab:red")
    for r in ok:
        ax.annotate(f"{r['l3']:.1f}", (r["tool_length"], 1e3 * r["dose"]), textcoords="offset points", xytext=(4, 4))
    ax.set_xlabel("tool path length (m)")
    ax.set_ylabel("dose at the joints and the tool (mSv)")
    failed = [f"{r['l3']:.1f}" for r in rows if not r["success"]]
    ax.set_title(title + (f" (no path at l3 = {', '.join(failed)})" if failed else ""), fontsize=9)
    fig.savefig(out / "sweep.png", dpi=120)
    return [out / "sweep.csv", out / "sweep.png"]
