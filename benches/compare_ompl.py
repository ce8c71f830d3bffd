"""ftarm's planners against OMPL's RRT-Connect on the paper's three-box scene (Table 1).

OMPL (the `ompl` wheel) plans in the UR5's joint space with ftarm's whole-arm collision check
as its state validity callback, so both meet on equal terms; its motions are checked at OMPL's
default resolution (1% of the space's extent), as users run it. Every path is re-checked
independently at 0.005 rad. Median over the seeds; ftarm's lattice planners are deterministic
and are timed once per seed.

    python benches/compare_ompl.py [--seeds 30]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import ftarm


def tool_length(robot, path):
    pts = np.array([robot.fk(q)[:3, 3] for q in path])
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())


def joint_length(path):
    return float(np.linalg.norm(np.diff(np.asarray(path), axis=0), axis=1).sum())


def grazes(world, path, step=0.005):
    path = np.asarray(path)
    for a, b in zip(path[:-1], path[1:]):
        n = int(np.ceil(np.abs(b - a).max() / step)) + 1
        s = np.linspace(0.0, 1.0, n + 1)[:, None]
        if world.in_collision(a + s * (b - a)).any():
            return True
    return False


def _path_metrics(robot, scene, world, path):
    """ftarm's Table 1 metrics of an arbitrary waypoint path (its straight edges sampled)."""
    dense = []
    path = np.asarray(path)
    for k, (a, b) in enumerate(zip(path[:-1], path[1:])):
        n = max(1, int(np.ceil(np.abs(b - a).max() / 0.01)))
        for s in np.linspace(0.0, 1.0, n + 1)[(1 if k else 0) :]:
            dense.append(a + s * (b - a))
    return ftarm.path_metrics(world, scene, np.array(dense))


def ompl_joint_space(robot, world, start, goal):
    """OMPL's SimpleSetup in the robot's joint space (the joint limits as bounds), ftarm's
    whole-arm check as the state validity callback, from `start` to `goal`."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    lim = robot.limits
    space = ob.RealVectorStateSpace(robot.dof)
    bounds = ob.RealVectorBounds(robot.dof)
    for i in range(robot.dof):
        bounds.setLow(i, float(lim["lower"][i]))
        bounds.setHigh(i, float(lim["upper"][i]))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda s: not world.in_collision([s[i] for i in range(robot.dof)]))
    a, b = space.allocState(), space.allocState()
    for i in range(robot.dof):
        a[i], b[i] = float(start[i]), float(goal[i])
    ss.setStartAndGoalStates(a, b)
    return ss, space


def ompl_rrt_connect(robot, world, start, goal, seed, simplify, timeout=5.0):
    from ompl import geometric as og
    from ompl import util as ou

    ss, _ = ompl_joint_space(robot, world, start, goal)
    ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
    ou.RNG.setSeed(seed + 1)
    t0 = time.perf_counter()
    solved = ss.solve(timeout)
    if not solved or not ss.haveExactSolutionPath():
        return None
    if simplify:
        ss.simplifySolution(timeout)
    elapsed = time.perf_counter() - t0
    p = ss.getSolutionPath()
    path = [[p.getState(k)[i] for i in range(robot.dof)] for k in range(p.getStateCount())]
    return elapsed, path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=30)
    args = ap.parse_args()
    robot = ftarm.Robot.builtin("ur5")
    scene = ftarm.Scene.builtin("seed3boxes")
    world = ftarm.CollisionWorld(robot, scene)
    start, goal = np.array(scene.start), np.array(scene.goal)
    rows = {}

    def add(name, elapsed, path, nodes):
        r = rows.setdefault(
            name, {"time": [], "nodes": [], "waypoints": [], "joint": [], "tool": [], "mp": [], "clear": [], "graze": 0, "ok": 0}
        )
        if path is None:
            return
        r["ok"] += 1
        r["time"].append(elapsed)
        r["nodes"].append(nodes)
        r["waypoints"].append(len(path))
        r["joint"].append(joint_length(path))
        r["tool"].append(tool_length(robot, path))
        r["graze"] += grazes(world, path)
        m = metrics(path)
        r["mp"].append(m["motion_performance"])
        r["clear"].append(m["min_clearance"])

    def metrics(path):
        # Table 1's MP and the minimum clearance, by ftarm's definitions, on any waypoint path.
        return _path_metrics(robot, scene, world, path)

    smoothing = []
    for seed in range(args.seeds):
        for planner in ["iastar", "astar", "rrt", "rrtconnect", "sa", "teb"]:
            res = ftarm.plan(robot, scene, planner=planner, seed=seed, world=world)
            add(f"ftarm {planner}", res.stats["planning_time"], res.path if res.success else None, res.stats["nodes_expanded"])
            if planner == "iastar" and res.success:
                t0 = time.perf_counter()
                res.smooth()
                smoothing.append(res.stats["planning_time"] + time.perf_counter() - t0)
        for planner in ["iastar", "astar"]:
            res = ftarm.plan(robot, scene, planner=planner, space="workspace", world=world)
            add(f"ftarm {planner} (3-D grid)", res.stats["planning_time"], res.path if res.success else None, res.stats["nodes_expanded"])
        for simplify in [False, True]:
            out = ompl_rrt_connect(robot, world, start, goal, seed, simplify)
            name = "OMPL RRT-Connect" + (" + simplify" if simplify else "")
            add(name, *(out if out else (0.0, None)), nodes=float("nan"))

    print(f"seed3boxes, UR5 (built-in), {args.seeds} seeds; medians; re-check at 0.005 rad")
    print(
        f"{'planner':30s} {'success':>8s} {'time (ms)':>10s} {'expanded':>9s} {'waypoints':>9s} {'joint (rad)':>11s} "
        f"{'tool (m)':>9s} {'MP (%)':>7s} {'clear (mm)':>10s} {'grazing':>8s}"
    )
    med = statistics.median
    for name, r in rows.items():
        if not r["ok"]:
            print(f"{name:30s} {'0%':>8s}")
            continue
        nodes = med(r["nodes"]) if not np.isnan(r["nodes"][0]) else float("nan")
        print(
            f"{name:30s} {100 * r['ok'] / args.seeds:7.0f}% {1e3 * med(r['time']):10.2f} {nodes:9.0f} "
            f"{med(r['waypoints']):9.0f} {med(r['joint']):11.3f} {med(r['tool']):9.3f} {med(r['mp']):7.1f} "
            f"{1e3 * med(r['clear']):10.1f} {100 * r['graze'] / r['ok']:7.0f}%"
        )
    if smoothing:
        print(f"ftarm iastar plan + Bezier smoothing: median {1e3 * med(smoothing):.2f} ms")
    ia, om = rows["ftarm iastar"], rows["OMPL RRT-Connect + simplify"]
    if ia["ok"] and om["ok"]:
        print(
            f"ratios ftarm iastar / OMPL RRT-Connect + simplify: time {med(ia['time']) / med(om['time']):.2f}, "
            f"joint length {med(ia['joint']) / med(om['joint']):.2f}"
        )


if __name__ == "__main__":
    main()
