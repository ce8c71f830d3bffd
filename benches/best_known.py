"""The best known joint-space path of a scene: OMPL's asymptotically optimal planners (AORRTC
and BIT*) run for a long time each, their paths simplified, then every edge certified by
ftarm's whole-arm check; the shortest certified path is the reference the planning targets
are measured against (path length within 3% of it).

OMPL plans in the UR5's joint space (the joint limits as bounds, path length as the
objective) with ftarm's collision check as its state validity callback, states checked every
`--resolution` rad along its motions. A path whose edges ftarm's certified check does not pass
is reported and left out.

`--iastar-seeds N` adds ftarm's own improved A* at length only (l1 = 1) with seeds 0 to N - 1
(its RRT-Connect fallback in a narrow passage is seeded, so seeds give different paths): the
best known is the shortest certified path any of them found. The IASA figures of the planning
targets are its default seed's (0), not this minimum. `--partial-shortcuts K` gives those runs
K partial shortcuts (IASA's `partial_shortcuts` option; its default, 300, when not given).

`--robot erd`: example-robot-data's UR5 with its collision meshes instead of the built-in one.

    python benches/best_known.py [--scenes seed3boxes,shelf] [--seconds 20] [--seeds 3]
        [--iastar-seeds 0] [--partial-shortcuts 300] [--robot builtin|erd]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

import ftarm


# The other bench scripts, importable by name.
sys.path.insert(0, str(Path(__file__).resolve().parent))


def joint_length(path) -> float:
    return float(np.linalg.norm(np.diff(np.asarray(path), axis=0), axis=1).sum())


def ompl_path(robot, world, start, goal, planner: str, seconds: float, seed: int, resolution: float):
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    from compare_ompl import ompl_joint_space

    ss, space = ompl_joint_space(robot, world, start, goal)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(resolution / space.getMaximumExtent())
    objective = ob.PathLengthOptimizationObjective(si)
    # Run the whole time: no cost is good enough to stop early.
    objective.setCostThreshold(ob.Cost(0.0))
    ss.setOptimizationObjective(objective)
    ss.setPlanner({"aorrtc": og.AORRTC, "bitstar": og.BITstar}[planner](si))
    ou.RNG.setSeed(seed + 1)
    if not ss.solve(seconds) or not ss.haveExactSolutionPath():
        return None
    ss.simplifySolution(min(5.0, seconds))
    p = ss.getSolutionPath()
    return [[p.getState(k)[i] for i in range(robot.dof)] for k in range(p.getStateCount())]


def certified(world, path) -> bool:
    return all(world.check_edge(a, b).free for a, b in zip(path[:-1], path[1:]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", default="seed3boxes,shelf")
    ap.add_argument("--seconds", type=float, default=20.0, help="each run's planning time (s; default 20)")
    ap.add_argument("--seeds", type=int, default=3, help="runs per planner (default 3)")
    ap.add_argument("--resolution", type=float, default=0.01, help="OMPL's state spacing along motions (rad; default 0.01)")
    ap.add_argument("--iastar-seeds", type=int, default=0, help="IASA runs at l1 = 1, seeds 0 to N - 1 (default 0)")
    ap.add_argument("--partial-shortcuts", type=int, default=None, help="IASA's partial shortcuts in those runs (default: IASA's, 300)")
    ap.add_argument("--robot", choices=["builtin", "erd"], default="builtin")
    args = ap.parse_args()
    if args.robot == "erd":
        from plan_weights import erd_ur5

        robot = erd_ur5()
    else:
        robot = ftarm.Robot.builtin("ur5")
    print(f"ftarm {ftarm.__version__}, {args.robot} UR5; OMPL AORRTC and BIT*, {args.seconds:g} s each, {args.seeds} seeds")
    for name in args.scenes.split(","):
        scene = ftarm.Scene.builtin(name)
        world = ftarm.CollisionWorld(robot, scene)
        best = None
        for planner in ["aorrtc", "bitstar"]:
            for seed in range(args.seeds):
                t0 = time.perf_counter()
                path = ompl_path(robot, world, scene.start, scene.goal, planner, args.seconds, seed, args.resolution)
                dt = time.perf_counter() - t0
                if path is None:
                    print(f"  {name} {planner} seed {seed}: no path in {dt:.1f} s")
                    continue
                ok = certified(world, path)
                length = joint_length(path)
                print(f"  {name} {planner} seed {seed}: {length:.4f} rad, {len(path)} waypoints, certified {'yes' if ok else 'NO'}")
                if ok and (best is None or length < best[0]):
                    best = (length, planner, seed)
        iastar = []
        for seed in range(args.iastar_seeds):
            options = {"weights": [1.0, 0.0, 0.0], "seed": seed}
            if args.partial_shortcuts is not None:
                options["partial_shortcuts"] = args.partial_shortcuts
            res = ftarm.plan(robot, scene, planner={"iastar": options}, world=world)
            if res.success and certified(world, res.path):
                iastar.append((joint_length(res.path), seed))
        if iastar:
            length, seed = min(iastar)
            print(f"  {name} iastar seeds 0-{args.iastar_seeds - 1}: shortest {length:.4f} rad (seed {seed}), seed 0 {dict((k, x) for x, k in iastar).get(0, float('nan')):.4f}, median {np.median([x for x, _ in iastar]):.4f}")
            if best is None or length < best[0]:
                best = (length, "iastar", seed)
        if best is None:
            print(f"{name}: no certified path")
        else:
            print(f"{name}: best known {best[0]:.4f} rad ({best[1]}, seed {best[2]})")


if __name__ == "__main__":
    main()
