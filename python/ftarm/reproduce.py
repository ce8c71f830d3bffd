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
- **fig7**, **fig8**: the paper's "path error" and "path length change" of each planner in
  the indoor (Scenario 1, `indoor_table`) and outdoor (Scenario 2, `outdoor_yard`) scenes,
  which the paper does not define. ftarm's definitions: each planner's path (A*, RRT, SA,
  TEB, IASA; seeded by the task's index) is smoothed and retimed at half the velocity limits,
  and the tool point is followed along the trajectory at 1 kHz. **Path deviation** (Fig. 7)
  is the tool point's distance (m) from the straight segment joining its start and goal
  positions: how far the path strays from the direct line. **Motion length** (Fig. 8) is the
  tool point's accumulated travel (m). The figures draw both over the motion's normalised
  time for the scene's own task; the tables give, over `seeds` tasks (the scene's own, then
  its start and goal each moved by up to 0.3 rad per joint, seeded by the task's index,
  collision-free), the median and the worst of each path's largest deviation and of its
  length. Nothing here is tuned: every planner runs at its defaults.
- **fig9**, **fig10**: joint tracking errors and the tool's deviation per axis, seed 0
  (matplotlib).
"""

from __future__ import annotations

import csv
import statistics
from pathlib import Path
from typing import Any

import numpy as np

from . import CollisionWorld, Robot, Scene, plan, plots, scenarios
from . import random_faults as rf
from . import state_faults as sf
from .errors import InputError
from .progress import ProgressBar
from .report import files_report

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

#: The paper's Figs. 7-8 as its text reads them (m): the largest path error, and the largest
#: motion length, of the planners it names, per scene.
PAPER_FIG7 = {"indoor_table": {"iastar": 0.4, "rrt": 2.2}, "outdoor_yard": {"iastar": 0.6, "rrt": 2.1}}
PAPER_FIG8 = {"indoor_table": {"iastar": 2.3, "teb": 3.0}, "outdoor_yard": {"iastar": 2.0, "sa": 2.8}}

#: Scenario 1 (indoor) and Scenario 2 (outdoor) of Figs. 7-8, and the planners they compare.
PATH_SCENES = ("indoor_table", "outdoor_yard")
PATH_PLANNERS = ("astar", "rrt", "sa", "teb", "iastar")

EXPERIMENTS = ("table1", "table2", "fig7", "fig8", "fig9", "fig10")
#: ftarm's own experiments, run only when named.
OWN = ("random_faults", "state_faults")


_bars: dict[str, ProgressBar] = {}


def _progress(done: int, total: int, label: str) -> None:
    """The experiment's progress bar (on a terminal, after its first second)."""
    bar = _bars.setdefault(label, ProgressBar(label))
    bar.update(done, total)
    if done >= total:
        _bars.pop(label).close()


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


def segment_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Each point's distance (m) from the segment from `a` to `b`."""
    ab = b - a
    span = float(ab @ ab)
    s = np.clip((points - a) @ ab / span, 0.0, 1.0) if span > 0 else np.zeros(len(points))
    return np.linalg.norm(points - (a + s[:, None] * ab), axis=1)


def _tasks(robot: Robot, world: CollisionWorld, scene: Scene, count: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """The scene's own task, then its start and goal moved by up to 0.3 rad per joint (task k
    seeded by k), each collision-free and within the limits."""
    lo, hi = robot.limits["lower"], robot.limits["upper"]
    start, goal = np.asarray(scene.start), np.asarray(scene.goal)
    tasks = [(start, goal)]
    for k in range(1, count):
        rng = np.random.default_rng(k)
        for _ in range(1000):
            a, b = (np.clip(q + rng.uniform(-0.3, 0.3, len(q)), lo, hi) for q in (start, goal))
            if not world.in_collision(np.vstack([a, b])).any():
                tasks.append((a, b))
                break
        else:  # pragma: no cover - the shipped scenes have room around their tasks
            raise InputError(f"seeds: no collision-free task {k} near the scene's own")
    return tasks


def scene_paths(seeds: int = 10) -> dict[str, Any]:
    """Figs. 7-8: per scene and planner, the rows over the tasks and the curves of the scene's
    own task (normalised time, deviation, accumulated length)."""
    seeds = scenarios._seeds(seeds)
    robot = Robot.builtin("ur5")
    rows, curves = [], {}
    jobs = len(PATH_SCENES) * seeds * len(PATH_PLANNERS)
    done = 0
    for name in PATH_SCENES:
        scene = Scene.builtin(name)
        world = CollisionWorld(robot, scene)
        per: dict[str, list[tuple[float, float]]] = {p: [] for p in PATH_PLANNERS}
        failed: dict[str, list[str]] = {p: [] for p in PATH_PLANNERS}
        for k, (start, goal) in enumerate(_tasks(robot, world, scene, seeds)):
            for planner in PATH_PLANNERS:
                options = {} if planner in ("astar", "iastar") else {"seed": k}
                r = plan(robot, scene, start, goal, planner={planner: options}, world=world)
                done += 1
                _progress(done, jobs, "fig7-8")
                if not r.success:
                    failed[planner].append(r.status)
                    continue
                traj = r.smooth().retime(velocity_scale=0.5)
                tool = robot.fk(traj.q)[:, :3, 3]
                deviation = segment_distance(tool, tool[0], tool[-1])
                length = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(tool, axis=0), axis=1))])
                per[planner].append((float(deviation.max()), float(length[-1])))
                if k == 0:
                    curves.setdefault(name, {})[planner] = (traj.t / traj.t[-1], deviation, length)
        for planner, runs in per.items():
            dev = [d for d, _ in runs]
            length = [n for _, n in runs]
            stat = (lambda f, v: f(v) if v else float("nan"))
            rows.append(
                {
                    "scene": name,
                    "planner": planner,
                    "tasks": seeds,
                    "solved": len(runs),
                    "median_max_deviation_m": stat(statistics.median, dev),
                    "worst_max_deviation_m": stat(max, dev),
                    "median_motion_length_m": stat(statistics.median, length),
                    "worst_motion_length_m": stat(max, length),
                    "failures": "; ".join(f"{st} x{failed[planner].count(st)}" for st in sorted(set(failed[planner]))),
                }
            )
    return {"rows": rows, "curves": curves}


def scene_paths_markdown(rows: list[dict[str, Any]], figure: str) -> str:
    """Fig. 7's (deviation) or Fig. 8's (length) table, the paper's figures beside."""
    key, paper = ("max_deviation", PAPER_FIG7) if figure == "fig7" else ("motion_length", PAPER_FIG8)
    what = "largest path deviation" if figure == "fig7" else "motion length"
    lines = [
        f"| scene | planner | solved | median {what} (m) | worst (m) | paper (m) | unsolved |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        p = paper[r["scene"]].get(r["planner"])
        lines.append(
            f"| {r['scene']} | {r['planner']} | {r['solved']}/{r['tasks']} | {r[f'median_{key}_m']:.3f} | "
            f"{r[f'worst_{key}_m']:.3f} | {p if p is not None else '(not given)'} | {r['failures'] or '-'} |"
        )
    return "\n".join(lines)


def _write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    # Every key any row has, in the order first seen (rows of different fault kinds differ).
    fields = list(dict.fromkeys(k for r in rows for k in r))
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, restval="")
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


def random_faults_markdown(records: list[dict[str, Any]], first_seed: int) -> str:
    """The randomised fault benchmark's summary and its worst runs, with their commands."""
    lines = [
        f"Seeds {first_seed}-{first_seed + len(records) - 1} (definitions: `ftarm.random_faults`).",
        "",
        "```",
        rf.format_summary(rf.summary(records)),
        "```",
        "",
        "Worst runs:",
        "",
    ]
    lines += [f"- seed {seed}: {what} (`{rf.rerun_command(seed)}`)" for seed, what in rf.worst_runs(records)]
    return "\n".join(lines)


def reproduce(what: str, out: str | Path, seeds: int | None = None, first_seed: int = 10000) -> list[Path]:
    """Run one experiment (or "all": the paper's) and write its files into `out`, with
out/report.html holding its tables and figures in one page; returns their paths.
`first_seed` is the first seed of `random_faults` and `state_faults` (evaluation seeds from
10,000 on)."""
    if what != "all" and what not in EXPERIMENTS + OWN:
        raise InputError(f"what: expected one of {', '.join(EXPERIMENTS + OWN)} or all, got {what!r}")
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
    path_figs = [f for f in ("fig7", "fig8") if f in todo]
    if path_figs:
        result = scene_paths(seeds if seeds is not None else 10)
        _write_csv(out / "fig7_fig8.csv", result["rows"])
        written.append(out / "fig7_fig8.csv")
        titles = {"fig7": "Fig. 7: path deviation", "fig8": "Fig. 8: motion length"}
        for f in path_figs:
            (out / f"{f}.md").write_text(f"# {titles[f]} (indoor and outdoor scenes)\n\n" + scene_paths_markdown(result["rows"], f) + "\n")
            written += [out / f"{f}.md", plots.save_path_figure(result["curves"], f, out)]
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
    if what == "random_faults":
        records = rf.run(seeds if seeds is not None else 200, first_seed)
        _write_csv(out / "random_faults.csv", [{k: v for k, v in r.items() if k != "faults"} | f for r in records for f in r["faults"]])
        (out / "random_faults.md").write_text("# The randomised fault benchmark\n\n" + random_faults_markdown(records, first_seed) + "\n")
        written += [out / "random_faults.md", out / "random_faults.csv"]
    if what == "state_faults":
        records = sf.run(seeds if seeds is not None else 100, first_seed)
        flat = [
            {k: v for k, v in r.items() if k != "fault"} | {f"fault_{k}": v for k, v in r["fault"].items()} for r in records
        ]
        _write_csv(out / "state_faults.csv", flat)
        text = (
            "# The ELM benchmark: state-dependent faults on a repeated task\n\n"
            f"Seeds {first_seed}-{first_seed + len(records) - 1} (definitions: `ftarm.state_faults`).\n\n"
            f"```\n{sf.format_summary(sf.summary(records))}\n```\n"
        )
        (out / "state_faults.md").write_text(text)
        written += [out / "state_faults.md", out / "state_faults.csv"]
    report_path = out / "report.html"
    files_report(f"ftarm reproduce {what}", written, report_path)
    written.append(report_path)
    return written
