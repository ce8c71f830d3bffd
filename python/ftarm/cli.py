"""`ftarm`: the command line. `ftarm run` (the main job: the built-in `hotcell` scenario unless
another is named) plans, executes under the fault-tolerant supervisor, prints the events and
the metrics, and with `-o DIR` writes DIR/results.json, DIR/trajectories.npz and
DIR/scene.html (the run in 3-D, one self-contained page) and DIR/report.html (its report).
`ftarm view` shows a run in meshcat."""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from pathlib import Path

import numpy as np

from . import describe as describe_cmd
from ._core import Scenario
from .errors import Error
from .progress import ProgressBar


def load(name: str) -> Scenario:
    """A built-in scenario by name, or a scenario file by path."""
    if name in Scenario.builtin_names():
        return Scenario.builtin(name)
    if not (name.endswith(".toml") or os.sep in name or Path(name).exists()):
        raise ScenarioNameError(
            f"scenario: '{name}' is neither a built-in scenario ({', '.join(Scenario.builtin_names())}) "
            "nor a .toml file"
        )
    return Scenario.from_file(name)


class ScenarioNameError(Error, ValueError):
    """A scenario argument that names nothing."""


def _events(result) -> str:
    lines = []
    for e in result.events:
        joint = e.get("joint", "")
        lines.append(f"{e['t']:8.3f} s  {e['kind']:<13} {joint:<20} {e['detail']}".rstrip())
    return "\n".join(lines)


def _metrics(result) -> str:
    m = result.metrics
    lines = [
        f"status: {m['status']}" + (f" ({m['reason']})" if m["reason"] else ""),
        f"tool error to the goal: {1e3 * m['position_error']:.3f} mm, {m['rotation_error']:.4f} rad",
        f"duration: {m['duration']:.3f} s; first plan in {1e3 * (m['first_plan_time'] or 0):.1f} ms",
    ]
    if m["replan_times"]:
        lines.append("replans: " + ", ".join(f"{1e3 * t:.1f} ms" for t in m["replan_times"]))
    for f in m["faults"]:
        det = f["detection_delay"]
        iso = f["isolation_delay"]
        lines.append(
            f"fault on {f['joint']} at {f['onset']} s: "
            + (f"detected after {1e3 * det:.0f} ms as {f['diagnosed_as']}" if det is not None else "not detected")
            + (f", isolated after {1e3 * iso:.0f} ms" if iso is not None else "")
        )
    lines.append(f"peak torque / limit: {max(m['peak_torque_share']):.3f}; saturated ticks: {m['saturated_ticks']}")
    return "\n".join(lines)


def write_outputs(result, out: Path) -> None:
    """DIR/results.json (the scenario as run, the events, the metrics) and
    DIR/trajectories.npz (the closed loop's series and every motion planned)."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(result.summary_json() + "\n")
    sim = result.sim
    arrays = {
        "t": sim.t,
        "q": sim.q,
        "qd": sim.qd,
        "q_ref": sim.q_ref,
        "q_measured": sim.q_measured,
        "tau_command": sim.tau_command,
        "tau_actual": sim.tau_actual,
        "tool": sim.tool,
        "tool_ref": sim.tool_ref,
    }
    for k, m in enumerate(result.motions):
        arrays[f"motion{k}_waypoints"] = m["waypoints"]
        arrays[f"motion{k}_t"] = m["t"]
        arrays[f"motion{k}_q"] = m["q"]
    np.savez_compressed(out / "trajectories.npz", **arrays)


def write_pages(scenario, result, out: Path) -> list[Path]:
    """DIR/scene.html (the run in 3-D) and DIR/report.html (the report, the same scene in it)."""
    from . import report, viewer

    robot, scene = scenario.robot(), scenario.scene()
    page = viewer.run_html(result, robot, scene, scenario=scenario)
    (out / "scene.html").write_text(page)
    report.run_report(result, out / "report.html", scenario=scenario, robot=robot, scene=scene, scene_page=page)
    return [out / "scene.html", out / "report.html"]


def cmd_run(args: argparse.Namespace) -> int:
    s = load(args.scenario)
    if args.seed is not None:
        s = s.with_seed(args.seed)
    if args.command == "simulate":
        s = s.without_supervisor()
    bar = ProgressBar(args.command)
    try:
        r = s.run(progress=lambda t, end: bar.update(t, end, "s"))
    finally:
        bar.close()
    summary = " ".join(s.description.split()).split(". ")[0]
    print(f"{s.name}: {summary}" if summary else s.name)
    print(_events(r))
    print(_metrics(r))
    if args.output:
        out = Path(args.output)
        write_outputs(r, out)
        written = write_pages(s, r, out)
        print(f"wrote {out / 'results.json'}, {out / 'trajectories.npz'}, " + " and ".join(str(p) for p in written))
    # A run that ends (whatever its status) is a success of the command; mistakes exit 2.
    return 0


def cmd_plan(args: argparse.Namespace) -> int:
    s = load(args.scenario)
    if args.sweep_dose:
        from . import sweep

        rows = sweep.dose_sweep(s, args.l3 or sweep.DEFAULT_L3)
        print(f"{s.name}: the dose at the joints and the tool against the path, l1 = 1 - l3, l2 = 0")
        print(sweep.table(rows))
        if args.output:
            written = sweep.write(rows, Path(args.output), f"{s.name}: dose against path length over l3")
            print("wrote " + " and ".join(str(p) for p in written))
        return 0
    p = s.plan()
    if not p["success"]:
        print(f"{s.name}: no motion ({p['reason']})")
        return 1
    print(
        f"{s.name}: {p['planner']}: {len(p['waypoints'])} waypoints, {p['t'][-1]:.3f} s of motion, "
        f"{p['nodes_expanded']} expansions, planned in {1e3 * p['planning_time']:.1f} ms, cost {p['cost']:.4f}"
    )
    if args.output:
        out = Path(args.output)
        out.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(out / "plan.npz", waypoints=p["waypoints"], t=p["t"], q=p["q"])
        print(f"wrote {out / 'plan.npz'}")
    return 0


def cmd_view(args: argparse.Namespace) -> int:
    import time
    import webbrowser

    target = Path(args.target)
    if target.is_dir():
        page = target / "scene.html"
        if not page.exists():
            raise ScenarioNameError(f"target: {target} has no scene.html (write one with ftarm run -o {target})")
        print(f"{page.resolve()}")
        if not args.no_browser:
            webbrowser.open(page.resolve().as_uri())
        return 0
    s = load(args.target)
    bar = ProgressBar("view")
    try:
        r = s.run(progress=lambda t, end: bar.update(t, end, "s"))
    finally:
        bar.close()
    vis = r.view(collision=args.collision, dose_field=args.dose_field, open_browser=not args.no_browser)
    print(f"{s.name}: {r.status}; meshcat at {vis.url()} (Ctrl-C ends it)")
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        return 0


def cmd_validate(args: argparse.Namespace) -> int:
    s = load(args.scenario)
    s.check()
    print(f"{args.scenario}: valid ({s!r})")
    return 0


def cmd_reproduce(args: argparse.Namespace) -> int:
    from . import reproduce

    paths = reproduce.reproduce(args.what, args.output, args.seeds, args.first_seed)
    for p in paths:
        if p.suffix == ".md":
            print(p.read_text())
    print("wrote " + ", ".join(str(p) for p in paths))
    return 0


def cmd_list(args: argparse.Namespace) -> int:
    for name in Scenario.builtin_names():
        s = Scenario.builtin(name)
        first = " ".join(s.description.split())
        print(f"{name:16s} {first[:100]}{'...' if len(first) > 100 else ''}")
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ftarm", description=__doc__)
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    for name, help_text in [
        ("run", "plan and execute a scenario under the fault-tolerant supervisor (default: hotcell)"),
        ("simulate", "execute a scenario with its faults and no supervisor (nothing answers them)"),
    ]:
        c = sub.add_parser(name, help=help_text, description=help_text)
        c.add_argument("scenario", nargs="?", default="hotcell", help="a built-in name (ftarm list) or a .toml file")
        c.add_argument(
            "-o",
            "--output",
            metavar="DIR",
            help="write DIR/results.json, DIR/trajectories.npz, DIR/scene.html and DIR/report.html",
        )
        c.add_argument("--seed", type=int, help="the simulation's seed (noise, IK restarts)")
        c.set_defaults(func=cmd_run)
    c = sub.add_parser("plan", help="plan, smooth and retime a scenario's task only")
    c.add_argument("scenario", nargs="?", default="hotcell")
    c.add_argument("-o", "--output", metavar="DIR", help="write DIR/plan.npz (with --sweep-dose: DIR/sweep.csv and sweep.png)")
    c.add_argument(
        "--sweep-dose",
        action="store_true",
        help="plan at each dose weight l3 = 0, 0.1, ..., 0.9 (l1 = 1 - l3, l2 = 0) and print the dose against the path length",
    )
    c.add_argument(
        "--l3",
        type=lambda text: [float(x) for x in text.split(",")],
        metavar="L3,L3,...",
        help="the dose weights of --sweep-dose (default 0,0.1,...,0.9)",
    )
    c.set_defaults(func=cmd_plan)
    c = sub.add_parser("validate", help="check a scenario file: its keys, values, robot, scene, start and goal")
    c.add_argument("scenario")
    c.set_defaults(func=cmd_validate)
    c = sub.add_parser(
        "reproduce",
        help="the paper's experiments (tables as markdown and CSV beside the paper's numbers, figures as PNG)",
    )
    c.add_argument(
        "what", nargs="?", default="all", choices=["table1", "table2", "fig7", "fig8", "fig9", "fig10", "random_faults", "state_faults", "all"]
    )
    c.add_argument("-o", "--output", metavar="DIR", default="reproduced", help="folder for the files (default: reproduced)")
    c.add_argument(
        "--seeds", type=int, help="seeds per setting (default: 10 for table1, fig7 and fig8 (tasks per scene), 30 for table2, 200 for random_faults, 100 for state_faults)"
    )
    c.add_argument("--first-seed", type=int, default=10000, help="random_faults, state_faults: the first seed (default 10000, the evaluation seeds)")
    c.set_defaults(func=cmd_reproduce)
    c = sub.add_parser(
        "view",
        help="watch a scenario's run in meshcat's live viewer (127.0.0.1), or open a finished run's DIR/scene.html",
    )
    c.add_argument("target", nargs="?", default="hotcell", help="a built-in scenario, a .toml file, or a run's -o DIR")
    c.add_argument("--collision", action="store_true", help="draw the collision geometry instead of the visual")
    c.add_argument("--dose-field", action="store_true", help="draw a slice of the dose-rate field")
    c.add_argument("--no-browser", action="store_true", help="print the address without opening a browser")
    c.set_defaults(func=cmd_view)
    c = sub.add_parser("list", help="the built-in scenarios")
    c.set_defaults(func=cmd_list)
    c = sub.add_parser("describe", help="an arm's kinematics and dynamics at a pose", description=describe_cmd.__doc__)
    describe_cmd.add_arguments(c)
    c.set_defaults(func=describe_cmd.run)
    return p


def main(argv: list[str] | None = None) -> int:
    p = parser()
    args = p.parse_args(argv)
    if args.command is None:
        p.print_help()
        return 0
    # Warnings (an odd URDF inertia) as one line each, like the errors.
    warnings.showwarning = lambda message, category, *_: print(f"ftarm: warning: {message}", file=sys.stderr)
    try:
        code = args.func(args)
        sys.stdout.flush()  # here, so that a closed pipe is caught below, not at exit
    except Error as e:
        print(f"ftarm: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # The reader went away (`ftarm run | head`): stop quietly, as Unix tools do.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as e:
        print(f"ftarm: {e}", file=sys.stderr)
        return 2
    return code
