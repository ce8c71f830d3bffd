"""The ELM benchmark: faults whose torque depends on the joint's state, on a repeated task.

A learner of the fault torque as a function of (q, qd) (the OS-ELM of Eqs. 7-10) can predict
such a fault where the monitor's random-walk estimate can only follow it. Each run is drawn by
`Scenario.random_faults(seed, OPTIONS)`: a scene, a start and goal, a speed and a payload as in
the randomised fault benchmark, one fault, a damaged gear tooth's torque (periodic in the
joint's position) or extra viscous and Coulomb friction (degraded lubricant), from the first
half of the first leg, and the task repeated: `cycles` round trips out to the goal and back.

Every run is simulated three ways on the same draw: fault-free, under the drawn scenario's
controller and monitor (``ntsm + monitor``), and with the monitor's OS-ELM (``LEARNER``, the
learner of the fault-tolerance benchmark's ``ntsm + monitor + OS-ELM`` row).

Definitions (stated once; nothing here was tuned on a seed):
- **RMS from the third cycle**: the RMS of the true q - q_ref over the joints and the ticks
  from the start of the third round trip to the end of the reference (`rad`);
- **excess**: what the fault adds to it, sqrt(max(rms^2 - rms_fault_free^2, 0)), since the
  encoder noise and the unknown payload leave an error no fault estimate removes;
- **ratio**: the monitor's figure over the learner's (above 1: the learner helps);
- a run that did not reach its goal on its one planned motion (the closed loop diverged, the
  supervisor stopped or replanned) has no figure; the runs where any of the three has none are
  counted apart (per way: how many failed) and left out of the ratios.
"""

from __future__ import annotations

import statistics
from typing import Any

import numpy as np

from . import Scenario
from .errors import InputError

#: What each run is drawn from (`FaultDrawOptions` values).
OPTIONS: dict[str, Any] = {
    "kinds": ["gear", "friction"],
    "faults": [1, 1],
    "cycles": 5,
    "onset": [0.0, 0.05],
}

#: The monitor's learner of the ``ntsm + monitor + OS-ELM`` row.
LEARNER: dict[str, Any] = {"hidden": 32, "ridge": 100.0, "forgetting": 0.999}


def _rms_from_third_cycle(result, cycles: int) -> float | None:
    if len(result.motions) != 1 or result.status != "goal_reached":
        return None
    sim = result.sim
    end = float(result.motions[0]["t"][-1])
    keep = (sim.t >= 2.0 * end / cycles) & (sim.t <= end)
    if not keep.any():
        return None
    return float(np.sqrt(np.mean((sim.q - sim.q_ref)[keep] ** 2)))


def run_seed(seed: int, learner: dict[str, Any] | None = None, options: dict[str, Any] | None = None) -> dict[str, Any]:
    """One seed's record: its fault, and the three runs' RMS from the third cycle."""
    opts = {**OPTIONS, **(options or {})}
    cycles = int(opts["cycles"])
    if cycles < 3:
        raise InputError(f"options.cycles: the figures start at the third cycle, so at least 3 are needed, got {cycles}")
    drawn = Scenario.random_faults(seed, opts).to_dict()
    free = {**drawn, "faults": []}
    taught = {**drawn, "monitor": {**drawn["monitor"], "learner": dict(learner or LEARNER)}}
    record: dict[str, Any] = {"seed": seed, "fault": drawn["faults"][0], "scene": drawn["scene"].get("builtin")}
    for name, spec in [("fault_free", free), ("monitor", drawn), ("learner", taught)]:
        result = Scenario.from_dict(spec).run()
        record[name] = _rms_from_third_cycle(result, cycles)
        record[f"{name}_status"] = result.status
        record[f"{name}_false_alarms"] = result.metrics["false_alarms"]
    return record


def run(seeds: int, first_seed: int, learner: dict[str, Any] | None = None, progress=None) -> list[dict[str, Any]]:
    """The records of `seeds` runs from `first_seed` on."""
    for name, v, low in [("seeds", seeds, 1), ("first_seed", first_seed, 0)]:
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < low:
            raise InputError(f"{name}: expected a whole number >= {low}, got {v!r}")
    records = []
    for k in range(int(seeds)):
        records.append(run_seed(int(first_seed) + k, learner))
        if progress is not None:
            progress(k + 1, seeds)
    return records


def _excess(rms: float, floor: float) -> float:
    return float(np.sqrt(max(rms * rms - floor * floor, 0.0)))


def summary(records: list[dict[str, Any]]) -> dict[str, Any]:
    """Medians of the ratios over the runs the controller kept to its plan, per fault kind."""
    kept = [r for r in records if r["fault_free"] is not None and r["monitor"] is not None and r["learner"] is not None]

    def rates(rs: list[dict[str, Any]]) -> dict[str, Any]:
        if not rs:
            return {"runs": 0}
        ratio = [r["monitor"] / r["learner"] for r in rs]
        excess = [
            _excess(r["monitor"], r["fault_free"]) / max(_excess(r["learner"], r["fault_free"]), 1e-12) for r in rs
        ]
        return {
            "runs": len(rs),
            "median_ratio": statistics.median(ratio),
            "median_excess_ratio": statistics.median(excess),
            "runs_ratio_2x": sum(x >= 2.0 for x in ratio),
            "runs_learner_worse": sum(x < 1.0 for x in ratio),
            "median_monitor_mrad": 1e3 * statistics.median(r["monitor"] for r in rs),
            "median_learner_mrad": 1e3 * statistics.median(r["learner"] for r in rs),
            "median_fault_free_mrad": 1e3 * statistics.median(r["fault_free"] for r in rs),
        }

    kinds = sorted({r["fault"]["kind"] for r in kept})
    return {
        "runs": len(records),
        "left_out": len(records) - len(kept),
        "failed": {n: sum(r[n] is None for r in records) for n in ("fault_free", "monitor", "learner")},
        "all": rates(kept),
        "per_kind": {k: rates([r for r in kept if r["fault"]["kind"] == k]) for k in kinds},
        "false_alarms": {n: sum(r[f"{n}_false_alarms"] for r in records) for n in ("fault_free", "monitor", "learner")},
    }


def format_summary(s: dict[str, Any]) -> str:
    """The summary as a table, one row per fault kind."""
    rows = [
        f"{'fault':10s} {'runs':>5s} {'RMS from cycle 3 (mrad): free / monitor / +OS-ELM':>52s} {'ratio':>6s} {'excess':>7s} {'>=2x':>5s} {'worse':>6s}"
    ]
    for name, r in [*s["per_kind"].items(), ("all", s["all"])]:
        if not r["runs"]:
            continue
        figs = f"{r['median_fault_free_mrad']:.3f} / {r['median_monitor_mrad']:.3f} / {r['median_learner_mrad']:.3f}"
        rows.append(
            f"{name:10s} {r['runs']:5d} {figs:>52s} {r['median_ratio']:6.2f} {r['median_excess_ratio']:7.2f} {r['runs_ratio_2x']:5d} {r['runs_learner_worse']:6d}"
        )
    fa, failed = s["false_alarms"], s["failed"]
    rows.append(
        f"runs {s['runs']}, left out {s['left_out']} (goal not reached on the one motion: fault-free {failed['fault_free']}, "
        f"monitor {failed['monitor']}, with the learner {failed['learner']}); medians; ratio: monitor / learner; "
        f"false alarms: fault-free {fa['fault_free']}, monitor {fa['monitor']}, with the learner {fa['learner']}"
    )
    return "\n".join(rows)


__all__ = ["OPTIONS", "LEARNER", "run", "run_seed", "summary", "format_summary"]
