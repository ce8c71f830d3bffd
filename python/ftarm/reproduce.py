"""`ftarm reproduce`: the paper's experiments, with the definitions ftarm states, beside the
paper's own numbers. Each writes a markdown table and a CSV (and the figures as PNG) into a
folder.

- **table1**: path optimisation on seed3boxes (the paper's three boxes; placements, start and
  goal chosen here). A*, RRT, SA, TEB and the improved A* (IASA), plus RRT-Connect, on the
  built-in UR5 with the same collision model and certified edges. The sampling planners run
  over `seeds` seeds (medians); the lattice planners are deterministic. Running time is
  ftarm's planning time (s); nodes are expansions (A*), samples (RRT), moves (SA) or residual
  evaluations (TEB); path cost is the tool point's travel (m); mobility performance is the
  share of samples with 5 cm of clearance, 10% of the arm's best manipulability and 5% of
  every joint's range from its limits (README, "Metrics").
- **table2**: the fault-tolerance benchmark (`ftarm.scenarios`), every controller over `seeds`
  seeds (medians). Mean moving deviation is the mean |tool - tool_ref| over the run (mm);
  angular deviation is the mean |q - q_ref| over the run and the joints (rad). The paper's
  "run time" has no stated definition and is not reproduced.
- **fig9**, **fig10**: joint tracking errors and the tool's deviation per axis, seed 0
  (matplotlib).

The paper's Figs. 7-8 ("path error", "path length change" in the indoor and outdoor scenes)
give no definitions; they are not reproduced yet.
"""

from __future__ import annotations

import csv
import statistics
import sys
from pathlib import Path
from typing import Any

from . import CollisionWorld, Robot, Scene, plan, plots, scenarios
from .errors import InputError

#: The paper's Table 1: running time (s), nodes, path cost (m), mobility performance (%).
PAPER_TABLE1 = {
    "astar": (2.64, 15, 1.57, 88),
    "rrt": (2.45, 21, 1.94, 86),
    "sa": (2.58, 22, 1.67, 92),
    "teb": (3.16, 27, 1.58, 93),
    "iastar": (1.24, 31, 0.48, 99),
}

#: The paper's Table 2, test 1-3 means: mean moving deviation (mm), angular deviation ("rad").
PAPER_TABLE2 = {
    "Improved A-star": (2.17, 2.97),
    "SM controller": (1.27, 3.23),
    "Improved A-star + SM controller": (0.50, 2.00),
}

EXPERIMENTS = ("table1", "table2", "fig9", "fig10")


def _progress(done: int, total: int, label: str) -> None:
    """A progress bar on stderr, when it is a terminal."""
    if not sys.stderr.isatty():
        return
    width = 30
    filled = int(width * done / max(total, 1))
    end = "\n" if done >= total else ""
    sys.stderr.write(f"\r{label:>8s} [{'#' * filled}{'.' * (width - filled)}] {done}/{total}{end}")
    sys.stderr.flush()


def table1(seeds: int = 10) -> list[dict[str, Any]]:
    """Table 1's rows: per planner, the medians over the seeds it is run on."""
    seeds = scenarios._seeds(seeds)
    robot, scene = Robot.builtin("ur5"), Scene.builtin("seed3boxes")
    world = CollisionWorld(robot, scene)
    jobs = [(p, s) for p in ("astar", "rrt", "sa", "teb", "iastar", "rrtconnect") for s in range(seeds if p not in ("astar", "iastar") else 1)]
    per: dict[str, list[dict[str, float]]] = {}
    for k, (planner, seed) in enumerate(jobs):
        r = plan(robot, scene, planner=planner, seed=seed, world=world)
        row = {"solved": float(r.success)}
        if r.success:
            m = r.metrics(scene)
            st = r.stats
            row.update(
                time=st["planning_time"], nodes=st["nodes_expanded"], cost=m["tool_length"], mp=m["motion_performance"]
            )
        per.setdefault(planner, []).append(row)
        _progress(k + 1, len(jobs), "table1")
    rows = []
    for planner, runs in per.items():
        ok = [r for r in runs if r["solved"]]
        med = (lambda key: statistics.median(r[key] for r in ok)) if ok else (lambda key: float("nan"))
        rows.append(
            {
                "planner": planner,
                "runs": len(runs),
                "solved": len(ok),
                "running_time_s": med("time"),
                "nodes": med("nodes"),
                "path_cost_m": med("cost"),
                "mobility_performance_pct": med("mp"),
            }
        )
    return rows


def table2(seeds: int = 30) -> dict[str, dict]:
    """Table 2's rows: `scenarios.fault_tolerance` over the seeds."""
    seeds = scenarios._seeds(seeds)
    out = {}
    names = list(scenarios.CONTROLLERS)
    for k, name in enumerate(names):
        out.update(scenarios.fault_tolerance(seeds=seeds, controllers={name: scenarios.CONTROLLERS[name]}))
        _progress(k + 1, len(names), "table2")
    return out


def _write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def table1_markdown(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| planner | solved | running time (s) | nodes | path cost (m) | MP (%) | paper: time, nodes, cost, MP |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        paper = PAPER_TABLE1.get(r["planner"])
        p = f"{paper[0]} s, {paper[1]}, {paper[2]} m, {paper[3]}%" if paper else "(not in the paper)"
        lines.append(
            f"| {r['planner']} | {r['solved']}/{r['runs']} | {r['running_time_s']:.4f} | {r['nodes']:.0f} | "
            f"{r['path_cost_m']:.3f} | {r['mobility_performance_pct']:.1f} | {p} |"
        )
    return "\n".join(lines)


def table2_markdown(table: dict[str, dict]) -> str:
    lines = [
        "| controller | mean moving deviation (mm) | angular deviation (rad) | RMS error (rad) | worst tool x/y/z (mm) |",
        "|---|---|---|---|---|",
    ]
    for name, m in table.items():
        worst = "/".join(f"{v:.2f}" for v in m["worst_tool_max_deviation"])
        lines.append(
            f"| {name} | {m['mean_moving_deviation']:.3f} | {m['angular_deviation']:.5f} | {m['rms_error']:.5f} | {worst} |"
        )
    lines += ["", "The paper's Table 2 (means of its three tests):", "", "| system | MMD (mm) | AD (as printed, \"rad\") |", "|---|---|---|"]
    for name, (mmd, ad) in PAPER_TABLE2.items():
        lines.append(f"| {name} | {mmd:.2f} | {ad:.2f} |")
    return "\n".join(lines)


def reproduce(what: str, out: str | Path, seeds: int | None = None) -> list[Path]:
    """Run one experiment (or "all") and write its files into `out`; returns their paths."""
    if what != "all" and what not in EXPERIMENTS:
        raise InputError(f"what: expected one of {', '.join(EXPERIMENTS)} or all, got {what!r}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    todo = EXPERIMENTS if what == "all" else (what,)
    written: list[Path] = []
    if "table1" in todo:
        rows = table1(seeds if seeds is not None else 10)
        _write_csv(out / "table1.csv", rows)
        (out / "table1.md").write_text("# Table 1 (seed3boxes)\n\n" + table1_markdown(rows) + "\n")
        written += [out / "table1.md", out / "table1.csv"]
    if "table2" in todo:
        table = table2(seeds if seeds is not None else 30)
        flat = [
            {"controller": n, **{k: v for k, v in m.items() if not isinstance(v, list)}} for n, m in table.items()
        ]
        _write_csv(out / "table2.csv", flat)
        (out / "table2.md").write_text("# Table 2 (the fault-tolerance benchmark)\n\n" + table2_markdown(table) + "\n")
        written += [out / "table2.md", out / "table2.csv"]
    figs = [f for f in ("fig9", "fig10") if f in todo]
    if figs:
        runs = scenarios.fault_tolerance_runs(0)
        paths = plots.save_fault_tolerance_figures(runs, out)
        for p in paths:
            name = "fig9" if "9" in p.stem else "fig10"
            if name in figs:
                written.append(p)
            else:
                p.unlink()
    return written
