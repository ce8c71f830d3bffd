"""The randomised fault benchmark: runs drawn from seeds (`Scenario.random_faults`), each run
under the supervisor, scored fault by fault.

Definitions (stated once here; nothing in them was tuned on a seed):

- **visible onset**: when the fault first shows in what the arm does, since a fault that
  changes nothing cannot be detected. Every torque fault shows when its torque reaches the
  smallest additive step the generator draws on that joint (the low end of `additive`,
  scaled as the generator scales it): a step additive fault at its onset (every step drawn is
  at least that), an intermittent one at its onset (it starts in its on phase), a ramp when
  its torque reaches that size (or its full size if that is smaller). A loss of effectiveness
  or a free-swinging joint takes a share of the command (rho |tau_command|, rho = 1 for a
  free joint), and a gear or friction fault (state-dependent, drawn when asked for) adds a
  torque (what the joint got less the saturated command): they show at the first tick from
  the onset at which that torque, averaged over the last `TORQUE_AVERAGE` (10 ms), reaches
  the same size. A locked joint and a sensor offset: the onset itself. A sensor gain error
  alpha: the first tick at which |alpha q| reaches 0.005 rad (the smallest offset drawn).
  (Before 2026-12-24 a loss of effectiveness and a gear or friction fault showed at the first
  single tick with that torque at 2% of the effort limit, which the command's tick-to-tick
  answer to encoder noise reaches at once, and a free joint at its onset, whatever its
  torque; BENCHMARKS.md gives the figures both ways.) A fault that never becomes visible in the run is
  counted apart, not as missed; so is one whose onset (or, for a ramp, visible onset) comes after
  the run ended (the supervisor stopped it earlier).
- **detection delay**: the first diagnosis on the fault's joint of the fault's class
  (actuator or sensor) after the onset, less the visible onset (negative when the monitor
  caught it earlier); **typed**: that diagnosis, or a later one on the joint, names the right
  kind (additive of any profile, and gear and friction faults, which add a torque of their own: additive; effectiveness, sensor, locked, free); **type delay**: from the
  visible onset to the diagnosis that names it (the onset itself for a step or
  intermittent additive fault, a lock and a sensor offset, whose visible onset is their onset).
- **false alarm**: a diagnosis that matches no injected fault (the run's own count).
- **joint error**: the largest |q - q_ref| over the joints and the run, leaving out the 50 ms
  after each actuator fault's onset and the 250 ms after each sensor fault's, in runs whose
  faults leave the task to the controller: no locked or free-swinging joint (those are the
  supervisor's, which stops and replans), and not ended `infeasible` by the supervisor with
  every fault named right (a joint left too weak to hold the arm, which it then replans
  without; the run's reason says why; counted apart: a run made infeasible by a wrong name
  stays scored); **tool error**: |tool - tool_ref| (mm) over the same ticks.
"""

from __future__ import annotations

import statistics
from typing import Any

import numpy as np

from . import Scenario
from .options import FaultDrawOptions
from .errors import InputError

#: The diagnosis names of each injected kind.
TYPE = {
    "additive": "additive",
    "gear": "additive",
    "friction": "additive",
    "effectiveness": "effectiveness",
    "sensor": "sensor",
    "locked": "locked",
    "free": "free",
}


def drawn_kind(fault: dict[str, Any]) -> str:
    """The generator's name for a fault dict: additive_step, sensor_gain, ..."""
    kind = fault["kind"]
    if kind == "additive":
        return f"additive_{fault.get('profile', 'step')}"
    if kind == "sensor":
        return "sensor_gain" if fault.get("alpha") else "sensor_offset"
    return kind


def visible_onset(fault: dict[str, Any], joint: int, sim, effort: float, smallest_step: float) -> float | None:
    """When the fault first shows (see the module's definitions; `smallest_step`: the least
    additive step drawn on the joint, N m); None if it never shows in the run."""
    onset, kind, t = fault["onset"], fault["kind"], sim.t
    # A run the supervisor ended before the onset never had the fault.
    if onset > t[-1]:
        return None
    after = t >= onset
    if kind == "additive" and fault.get("profile") == "ramp":
        shows = onset + fault["duration"] * min(1.0, smallest_step / abs(fault["magnitude"]))
        return shows if shows <= t[-1] else None
    if kind in ("effectiveness", "free", "gear", "friction"):
        if kind in ("effectiveness", "free"):
            # The share of the command the actuator no longer applies.
            torque = fault.get("rho", 1.0) * sim.tau_command[:, joint]
        else:
            torque = sim.tau_actual[:, joint] - np.clip(sim.tau_command[:, joint], -effort, effort)
        shows = _torque_reaches(t, torque, onset, smallest_step)
        return shows
    if kind == "sensor" and fault.get("alpha"):
        hit = np.flatnonzero(after & (np.abs(fault["alpha"] * sim.q[:, joint]) >= 0.005))
        return float(t[hit[0]]) if hit.size else None
    return onset


#: The span the fault's torque is averaged over before it counts as shown (s): the part of
#: the command that answers the encoder noise alternates from tick to tick and moves the arm
#: far less than its encoders resolve; the mean over 10 ms (half the detection target) is
#: what moves it.
TORQUE_AVERAGE = 0.010


def _torque_reaches(t: np.ndarray, torque: np.ndarray, onset: float, size: float) -> float | None:
    """The first time from `onset` at which the mean of `torque` (0 before the onset) over the
    last TORQUE_AVERAGE reaches `size` in magnitude; None if it never does."""
    dt = float(t[1] - t[0]) if t.size > 1 else 1.0
    n = max(1, int(round(TORQUE_AVERAGE / dt)))
    f = np.where(t >= onset, torque, 0.0)
    mean = np.convolve(f, np.ones(n) / n, mode="full")[: f.size]
    hit = np.flatnonzero((t >= onset) & (np.abs(mean) >= size))
    return float(t[hit[0]]) if hit.size else None


def score_run(seed: int, scenario: Scenario, result, options: Any = None) -> dict[str, Any]:
    """One run's record: its faults scored, its false alarms, errors and status (`options`:
    the `FaultDrawOptions` the run was drawn with, for the ramps' visible onset)."""
    spec = scenario.to_dict()
    robot = scenario.robot()
    names = robot.joint_names
    effort = robot.limits["effort"]
    low = FaultDrawOptions(**_options(options)).additive[0]
    sim, metrics = result.sim, result.metrics
    faults = []
    for f, m in zip(spec.get("faults", []), metrics["faults"]):
        j = names.index(f["joint"])
        vis = visible_onset(f, j, sim, float(effort[j]), low * float(effort[j] / effort.max()))
        detected, named = m["detection_delay"], m["isolation_delay"]
        faults.append(
            {
                "seed": seed,
                "kind": drawn_kind(f),
                "joint": f["joint"],
                "onset": f["onset"],
                "visible_onset": vis,
                "detection_delay": None if detected is None or vis is None else f["onset"] + detected - vis,
                "diagnosed_as": m["diagnosed_as"],
                "typed": m["diagnosed_as"] == TYPE[f["kind"]],
                "type_delay": None if named is None or vis is None else f["onset"] + named - vis,
            }
        )
    record = {
        "seed": seed,
        "scene": spec["scene"].get("builtin"),
        "status": result.status,
        "false_alarms": metrics["false_alarms"],
        "faults": faults,
        "joint_error": None,
        "tool_error": None,
    }
    # A run the supervisor ended infeasible with every fault named right: the faults left the
    # task infeasible (after a wrong name, the name did: such a run stays scored).
    record["infeasible_by_faults"] = result.status == "infeasible" and all(f["typed"] for f in faults)
    if not any(f["kind"] in ("locked", "free") for f in spec.get("faults", [])) and not record["infeasible_by_faults"]:
        keep = np.ones(sim.t.shape, bool)
        for f in spec.get("faults", []):
            grace = 0.25 if f["kind"] == "sensor" else 0.05
            keep &= ~((sim.t >= f["onset"]) & (sim.t < f["onset"] + grace))
        record["joint_error"] = float(np.abs(sim.q - sim.q_ref)[keep].max())
        record["tool_error"] = float(1e3 * np.linalg.norm(sim.tool - sim.tool_ref, axis=1)[keep].max())
    return record


def run(
    seeds: int, first_seed: int, options: Any = None, fault_free: bool = False, progress=None, monitor: dict[str, Any] | None = None
) -> list[dict[str, Any]]:
    """The records of `seeds` runs from `first_seed` on (`fault_free`: none injected).
    `monitor`: monitor options (a dict of `MonitorOptions` keys) that replace the drawn
    scenario's own in every run, to try a setting on the same runs."""
    if isinstance(seeds, bool) or not isinstance(seeds, (int, np.integer)) or seeds < 1:
        raise InputError(f"seeds: expected a whole number >= 1, got {seeds!r}")
    if isinstance(first_seed, bool) or not isinstance(first_seed, (int, np.integer)) or first_seed < 0:
        raise InputError(f"first_seed: expected a whole number >= 0, got {first_seed!r}")
    opts = _options(options)
    if fault_free:
        opts["faults"] = [0, 0]
    if monitor is not None and not isinstance(monitor, dict):
        raise InputError(f"monitor: expected a dict of monitor options, got {type(monitor).__name__}")
    records = []
    for k in range(int(seeds)):
        seed = int(first_seed) + k
        scenario = Scenario.random_faults(seed, opts)
        if monitor:
            spec = scenario.to_dict()
            spec["monitor"].update(monitor)
            scenario = Scenario.from_dict(spec)
        records.append(score_run(seed, scenario, scenario.run(), opts))
        if progress is not None:
            progress(k + 1, seeds)
    return records


def _options(options: Any) -> dict[str, Any]:
    """FaultDrawOptions, a dict of its keys, or None, as a dict."""
    if options is None:
        return {}
    return options.to_dict() if hasattr(options, "to_dict") else dict(options)


def summary(records: list[dict[str, Any]]) -> dict[str, Any]:
    """Rates over the records: per drawn kind and in all."""
    faults = [f for r in records for f in r["faults"]]
    visible = [f for f in faults if f["visible_onset"] is not None]

    def rates(fs: list[dict[str, Any]]) -> dict[str, Any]:
        delays = [f["detection_delay"] for f in fs if f["detection_delay"] is not None]
        typed = [f["type_delay"] for f in fs if f["typed"] and f["type_delay"] is not None]
        return {
            "faults": len(fs),
            "detected": len(delays),
            "within_20ms": sum(d <= 0.020 for d in delays),
            "typed": sum(f["typed"] for f in fs),
            "typed_within_40ms": sum(d <= 0.040 for d in typed),
            "median_delay_ms": 1e3 * statistics.median(delays) if delays else None,
            "worst_delay_ms": 1e3 * max(delays) if delays else None,
            "median_type_delay_ms": 1e3 * statistics.median(typed) if typed else None,
        }

    kinds = sorted({f["kind"] for f in faults})
    errors = [r for r in records if r["joint_error"] is not None]
    return {
        "runs": len(records),
        "never_visible": len(faults) - len(visible),
        "all": rates(visible),
        "per_kind": {k: rates([f for f in visible if f["kind"] == k]) for k in kinds},
        "false_alarms": sum(r["false_alarms"] for r in records),
        "runs_with_false_alarms": sum(r["false_alarms"] > 0 for r in records),
        "runs_scored_for_error": len(errors),
        "infeasible_not_scored": sum(
            r["infeasible_by_faults"] and not any(f["kind"] in ("locked", "free") for f in r["faults"]) for r in records
        ),
        "joint_error_below_4mrad": sum(r["joint_error"] < 0.004 for r in errors),
        "tool_error_below_1mm": sum(r["tool_error"] < 1.0 for r in errors),
        "worst_joint_error": max((r["joint_error"] for r in errors), default=None),
        "worst_tool_error_mm": max((r["tool_error"] for r in errors), default=None),
    }


def worst_runs(records: list[dict[str, Any]], n: int = 10) -> list[tuple[int, str]]:
    """Up to n runs that miss a target, the worst first: (seed, what)."""
    bad = []
    for r in records:
        for f in r["faults"]:
            if f["visible_onset"] is None:
                continue
            if f["detection_delay"] is None:
                bad.append((1e9, r["seed"], f"{f['kind']} on {f['joint']} not detected"))
            elif f["detection_delay"] > 0.020:
                bad.append((f["detection_delay"], r["seed"], f"{f['kind']} on {f['joint']} detected {1e3 * f['detection_delay']:.0f} ms after it showed"))
            if not f["typed"]:
                bad.append((1e8, r["seed"], f"{f['kind']} on {f['joint']} named {f['diagnosed_as']}"))
        if r["false_alarms"]:
            bad.append((1e7 * r["false_alarms"], r["seed"], f"{r['false_alarms']} false alarm(s)"))
        if r["joint_error"] is not None and r["joint_error"] >= 0.004:
            bad.append((r["joint_error"], r["seed"], f"joint error {r['joint_error']:.4f} rad, tool {r['tool_error']:.2f} mm"))
    bad.sort(key=lambda b: -b[0])
    return [(seed, what) for _, seed, what in bad[:n]]


def format_summary(s: dict[str, Any]) -> str:
    """The summary as a table, one row per drawn kind."""
    head = f"{'kind':22s} {'faults':>6s} {'detected':>8s} {'<=20 ms':>8s} {'typed':>6s} {'<=40 ms':>8s} {'median / worst (ms)':>20s}"
    rows = [head]
    for name, r in [*s["per_kind"].items(), ("all", s["all"])]:
        med = "-" if r["median_delay_ms"] is None else f"{r['median_delay_ms']:.1f} / {r['worst_delay_ms']:.1f}"
        rows.append(
            f"{name:22s} {r['faults']:6d} {r['detected']:8d} {r['within_20ms']:8d} {r['typed']:6d} {r['typed_within_40ms']:8d} {med:>20s}"
        )
    rows.append(
        f"runs {s['runs']}; faults never visible {s['never_visible']}; false alarms {s['false_alarms']} "
        f"(in {s['runs_with_false_alarms']} runs); scored for error {s['runs_scored_for_error']} (ended infeasible, not scored: "
        f"{s['infeasible_not_scored']}): joint < 4 mrad "
        f"{s['joint_error_below_4mrad']}, tool < 1 mm {s['tool_error_below_1mm']}, worst "
        + ("-" if s["worst_joint_error"] is None else f"{s['worst_joint_error']:.4f} rad / {s['worst_tool_error_mm']:.2f} mm")
    )
    return "\n".join(rows)


def rerun_command(seed: int, fault_free: bool = False) -> str:
    """The command that reruns one seed alone (`fault_free`: its fault-free run)."""
    if fault_free:
        return f"python benches/random_faults.py --seeds 0 --fault-free 1 --first-seed {seed} --verbose"
    return f"python benches/random_faults.py --seeds 1 --first-seed {seed} --verbose"


__all__ = ["run", "score_run", "summary", "worst_runs", "format_summary", "rerun_command", "drawn_kind", "visible_onset"]
