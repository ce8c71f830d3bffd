"""The improved A* at every weight of Eq. 1: each triple (l1, l2, l3) of the simplex grid of
step 0.1 (66 triples) on seed3boxes with a source at each of three places, on the shelf (a
narrow passage, no source: l3 weighs nothing there) and on the hot cell (shielding on). Per triple: solved or not, plan + joint-space smoothing time (from Python,
the collision world built once per scene), joint length, and the dose summed over the arm's
dose points (each joint's actuator and the tool) along the smoothed path retimed at half the
limits. Then, along l1 + l3 = 1 (l2 = 0), whether the dose falls as l3 grows: that dose, the
retimed duration, and the dose along the planned path itself at a constant 0.5 rad/s (what
Eq. 1's c measures; the first differs from it by the time smoothing and retiming spend at the
path's corners).

The three sources on seed3boxes (5 Sv/h at 1 m), placed from the dose-blind plan (l1 = 1):
`on_path` at its tool path's midpoint, `beside` 0.25 m above that point, `behind_box` 0.3 m
beyond the large box's far side at the midpoint's height, the box then of steel
(`material = "steel"`). Every planner option but the weights is the scene's default (the hot
cell: its scenario's, inflation 3, but not its `search_ratio`). These are evaluation cases: nothing was tuned on them.

On the hot cell the dose has a floor no path can go under: the shoulder-pan actuator does not
move and the shoulder-lift one only turns about the base axis, both within 0.6 m of the drum's
source, and no motion retimed at half the velocity limits takes less than max_j |goal_j -
start_j| / (0.5 v_max_j). Their dose over that time (the shoulder lift at its best angle) is
printed beside the dose-blind plan's: the largest reduction any plan could give.

`--robot erd` plans with example-robot-data's UR5 and its collision meshes (convex hulls)
instead of the built-in UR5's primitives. `--partial-shortcuts K` sets IASA's `partial_shortcuts`
(its default, 300, when not given) in every plan.

    python benches/plan_weights.py [--time-limit 1.0] [--robot builtin|erd]
        [--scenes on_path,beside,behind_box,shelf,hotcell] [--partial-shortcuts 300]
"""

from __future__ import annotations

import argparse
import statistics
import time
from importlib import metadata
from pathlib import Path

import numpy as np

import ftarm


def simplex(step: float = 0.1) -> list[tuple[float, float, float]]:
    n = round(1 / step)
    return [(round(i * step, 10), round(j * step, 10), round((n - i - j) * step, 10)) for i in range(n + 1) for j in range(n + 1 - i)]


def seed3boxes_with_source(robot, where: str):
    base = ftarm.Scene.builtin("seed3boxes")
    blind = ftarm.plan(robot, base, planner={"iastar": {"weights": [1.0, 0.0, 0.0]}})
    p = np.asarray(blind.path)
    dense = np.concatenate([np.linspace(a, b, 40, endpoint=False) for a, b in zip(p[:-1], p[1:])] + [p[-1:]])
    mid = robot.fk(dense[len(dense) // 2], robot.default_frame)[:3, 3]
    spec = {"obstacles": base.obstacles(), "start": base.start, "goal": base.goal}
    if where == "on_path":
        source = mid
    elif where == "beside":
        source = mid + [0.0, 0.0, 0.25]
    else:  # behind the large box, seen from the midpoint, the box of steel
        large = next(o for o in spec["obstacles"] if o["name"].startswith("box_large"))
        centre = np.asarray(large["pose"])[:3, 3]
        away = (centre - mid) * [1, 1, 0]
        away /= np.linalg.norm(away)
        source = centre + away * (max(large["half_extents"]) + 0.3)
        source[2] = mid[2]
        large["material"] = "steel"
    spec["sources"] = [{"name": "hot", "position": list(map(float, source)), "dose_rate_at_1m": 5.0}]
    return ftarm.Scene.from_dict(spec), {"iastar": {}}


def erd_ur5() -> ftarm.Robot:
    dist = metadata.distribution("example-robot-data")
    for f in dist.files or []:
        if str(f).replace("\\", "/").endswith("example-robot-data/robots/ur_description/urdf/ur5_robot.urdf"):
            p = Path(dist.locate_file(f)).resolve()
            return ftarm.Robot.from_urdf(str(p), package_dirs=[str(p.parents[4])])
    raise SystemExit("example-robot-data's ur5_robot.urdf not found: pip install example-robot-data")


def dose_floor(robot, world, scene, start, goal) -> float:
    """The hot cell's floor (Sv): the two base actuators' dose over the shortest motion."""
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    duration = float(np.max(np.abs(goal - start) / (0.5 * robot.limits["velocity"])))
    t = np.array([0.0, duration])
    floor = {}
    for pan in np.linspace(-2 * np.pi, 2 * np.pi, 7201):
        q = start.copy()
        q[0] = pan
        dose = ftarm.dose_per_point(world, scene, t, np.array([q, q]))
        for name in robot.joint_names[:2]:
            floor[name] = min(floor.get(name, np.inf), dose[name])
    return sum(floor.values())


def path_dose(world, scene, path, speed: float = 0.5, pieces: int = 60) -> float:
    """The dose along the planned path itself at a constant joint-space speed (rad/s): what
    Eq. 1's c measures (the rate times the joint-space length), before smoothing and
    retiming."""
    q, t = [path[0]], [0.0]
    for a, b in zip(path[:-1], path[1:]):
        dt = float(np.linalg.norm(b - a)) / speed / pieces
        for s in np.linspace(0.0, 1.0, pieces + 1)[1:]:
            q.append(a + s * (b - a))
            t.append(t[-1] + dt)
    return sum(ftarm.dose_per_point(world, scene, np.asarray(t), np.asarray(q)).values())


def falls(values) -> bool:
    """Whether each value is at most 5% above the least of those before it."""
    least = np.inf
    for v in values:
        if v > 1.05 * least:
            return False
        least = min(least, v)
    return True


def run_scene(name, robot, scene, start, goal, planner, time_limit, partial_shortcuts=None):
    world = ftarm.CollisionWorld(robot, scene)
    kind, base = next(iter(planner.items()))
    rows = []
    for w in simplex():
        options = dict(base, weights=list(w), time_limit=time_limit)
        if partial_shortcuts is not None:
            options["partial_shortcuts"] = partial_shortcuts
        t0 = time.perf_counter()
        res = ftarm.plan(robot, scene, start, goal, planner={kind: options}, world=world)
        sm = res.smooth() if res.success else None
        dt = time.perf_counter() - t0
        row = {"w": w, "ok": res.success, "time": dt, "status": res.status}
        if sm is not None:
            traj = sm.retime(velocity_scale=0.5)
            row["length"] = res.stats["joint_length"]
            row["dose"] = sum(ftarm.dose_per_point(world, scene, traj.t, traj.q).values())
            row["duration"] = float(traj.t[-1])
            row["path_dose"] = path_dose(world, scene, np.asarray(res.path))
        rows.append(row)
    return rows


def summary(name, rows, floor=None):
    times = [1e3 * r["time"] for r in rows if r["ok"]]
    solved = sum(r["ok"] for r in rows)
    line = [r for r in rows if r["w"][1] == 0.0]
    line.sort(key=lambda r: r["w"][2])
    solved_line = [r for r in line if r["ok"]]
    dose_falls = falls([r["dose"] for r in solved_line])
    path_falls = falls([r["path_dose"] for r in solved_line])
    print(
        f"{name:11s} solved {solved}/{len(rows)} ({100 * solved / len(rows):.0f}%), plan + smoothing median "
        f"{statistics.median(times):.1f} ms, worst solved {max(times):.1f} ms; dose falls along l1 + l3 = 1: "
        f"{'yes' if dose_falls else 'no'} (within 5%); along the path at 0.5 rad/s: {'yes' if path_falls else 'no'}"
    )
    print("    l3:   " + "  ".join(f"{r['w'][2]:5.1f}" for r in line))
    print("    mSv:  " + "  ".join(f"{1e3 * r['dose']:5.1f}" if r["ok"] else "   --" for r in line))
    print("    rad:  " + "  ".join(f"{r['length']:5.2f}" if r["ok"] else "   --" for r in line))
    print("    s:    " + "  ".join(f"{r['duration']:5.2f}" if r["ok"] else "   --" for r in line))
    print("    path: " + "  ".join(f"{1e3 * r['path_dose']:5.1f}" if r["ok"] else "   --" for r in line))
    if floor is not None:
        blind = next(r for r in line if r["w"][2] == 0.0)
        best = min(r["dose"] for r in rows if r["ok"])
        print(
            f"    dose floor (base actuators over the shortest motion): {1e3 * floor:.2f} mSv: at most "
            f"{blind['dose'] / floor:.1f}x below the dose-blind {1e3 * blind['dose']:.2f} mSv; the least planned "
            f"{1e3 * best:.2f} mSv ({blind['dose'] / best:.2f}x)"
        )
    failed = {}
    for r in rows:
        if not r["ok"]:
            failed[r["status"]] = failed.get(r["status"], 0) + 1
    if failed:
        print("    unsolved: " + ", ".join(f"{k} x{v}" for k, v in failed.items()))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--time-limit", type=float, default=1.0, help="each plan's time limit (s; default 1)")
    ap.add_argument("--scenes", default="on_path,beside,behind_box,shelf,hotcell")
    ap.add_argument("--partial-shortcuts", type=int, default=None, help="IASA's partial_shortcuts (default: IASA's, 300)")
    ap.add_argument("--robot", choices=["builtin", "erd"], default="builtin", help="the built-in UR5 or example-robot-data's (meshes)")
    args = ap.parse_args()
    robot = ftarm.Robot.builtin("ur5") if args.robot == "builtin" else erd_ur5()
    print(f"ftarm {ftarm.__version__}: the improved A* over 66 weight triples, {args.robot} UR5, time limit {args.time_limit} s")
    every = []
    for name in args.scenes.split(","):
        floor = None
        if name == "hotcell":
            s = ftarm.Scenario.builtin("hotcell")
            spec = s.to_dict()
            scene, planner = s.scene(), spec["planner"]
            # IASA's own search_ratio, not the scenario's (which keeps the plan its supervisor
            # was validated on).
            planner = {k: {o: v for o, v in opts.items() if o != "search_ratio"} for k, opts in planner.items()}
            start, goal = spec["task"]["start"], spec["task"]["goal"]
            floor = dose_floor(robot, ftarm.CollisionWorld(robot, scene), scene, start, goal)
        elif name == "shelf":
            scene, planner = ftarm.Scene.builtin("shelf"), {"iastar": {}}
            start, goal = scene.start, scene.goal
        else:
            scene, planner = seed3boxes_with_source(robot, name)
            start, goal = scene.start, scene.goal
        rows = run_scene(name, robot, scene, start, goal, planner, args.time_limit, args.partial_shortcuts)
        summary(name, rows, floor)
        every.extend(rows)
    times = [1e3 * r["time"] for r in every if r["ok"]]
    print(
        f"every scene: solved {sum(r['ok'] for r in every)}/{len(every)}, plan + smoothing median "
        f"{statistics.median(times):.1f} ms, worst solved {max(times):.1f} ms"
    )


if __name__ == "__main__":
    main()
