"""The improved A* off the benchmarks it was built on: random far queries.

Per scene (seed3boxes and indoor_table by default), `--queries` start and goal pairs drawn
uniform in [-pi, pi] per joint, each free and with its straight edge blocked (the easy,
directly connected pairs are left out: the straight edge settles those), a 5 Sv/h source at
1 m placed near the dose-blind tool path's midpoint (a random offset of up to 0.3 m), and
`--weights` weight triples per query: l1 = 1, then random ones (Dirichlet(1, 1, 1)). Every
draw comes from one stream, `--seed` (evaluation: 20261225 and later were never used to set
anything; 20261222 was the stream of the `search_ratio` decision, BENCHMARKS.md).

Per plan: solved or not, planning time (from Python, collision world built once per scene and
robot), and its soundness: every edge of the returned path certified free by
`CollisionWorld.check_edge` and free at samples `--dense` rad apart. Prints the solved count,
the median and worst planning time, every edge's verdict and the unsolved queries with their
index, so that any one can be rerun alone with `--only SCENE:INDEX`.

    OPENBLAS_NUM_THREADS=1 python benches/random_queries.py [--robot builtin|erd]
        [--scenes seed3boxes,indoor_table] [--queries 15] [--weights 3] [--seed 20261225]
        [--time-limit 5] [--dense 0.001] [--only indoor_table:7]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from plan_weights import erd_ur5

import ftarm


def draw_query(rng, robot, world):
    """A free start and goal pair, uniform in [-pi, pi] per joint, its straight edge blocked."""
    lo = np.maximum(robot.limits["lower"], -np.pi)
    hi = np.minimum(robot.limits["upper"], np.pi)
    while True:
        a, b = rng.uniform(lo, hi), rng.uniform(lo, hi)
        if world.in_collision(a) or world.in_collision(b):
            continue
        if world.check_edge(a, b).free:
            continue
        return a, b


def dense_free(world, path, step):
    """Whether every sample `step` rad apart (joint-space norm) along the path is free."""
    for a, b in zip(path[:-1], path[1:]):
        n = max(2, int(np.ceil(np.linalg.norm(b - a) / step)) + 1)
        if world.in_collision(np.linspace(a, b, n)).any():
            return False
    return True


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--robot", choices=["builtin", "erd"], default="builtin")
    ap.add_argument("--scenes", default="seed3boxes,indoor_table")
    ap.add_argument("--queries", type=int, default=15, help="queries per scene (default 15)")
    ap.add_argument("--weights", type=int, default=3, help="weight triples per query: l1 = 1, then random (default 3)")
    ap.add_argument("--seed", type=int, default=20261225, help="the stream's seed (default 20261225)")
    ap.add_argument("--time-limit", type=float, default=5.0, help="each plan's time limit (s; default 5)")
    ap.add_argument("--dense", type=float, default=0.001, help="the soundness check's sample spacing (rad; default 0.001)")
    ap.add_argument("--only", default=None, help="SCENE:INDEX: rerun one query alone")
    args = ap.parse_args()
    robot = ftarm.Robot.builtin("ur5") if args.robot == "builtin" else erd_ur5()
    print(
        f"ftarm {ftarm.__version__}: random far queries, {args.robot} UR5, stream seed {args.seed}, "
        f"{args.queries} queries x {args.weights} weights per scene, time limit {args.time_limit} s"
    )
    only = None
    if args.only:
        scene_name, index = args.only.split(":")
        only = (scene_name, int(index))
    times, unsolved, edges, bad = [], [], 0, []
    for scene_name in args.scenes.split(","):
        base = ftarm.Scene.builtin(scene_name)
        plain = ftarm.CollisionWorld(robot, base)
        # One stream per scene, so that a scene's queries do not depend on the scenes before it.
        rng = np.random.default_rng([args.seed, sum(map(ord, scene_name))])
        for i in range(args.queries):
            start, goal = draw_query(rng, robot, plain)
            mid = robot.fk(0.5 * (start + goal), robot.default_frame)[:3, 3]
            source = mid + rng.uniform(-0.3, 0.3, 3)
            weights = [np.array([1.0, 0.0, 0.0])] + [rng.dirichlet([1.0, 1.0, 1.0]) for _ in range(args.weights - 1)]
            plan_seed = int(rng.integers(2**31))
            if only is not None and only != (scene_name, i):
                continue
            spec = {"obstacles": base.obstacles(), "sources": [{"name": "hot", "position": list(map(float, source)), "dose_rate_at_1m": 5.0}]}
            scene = ftarm.Scene.from_dict(spec)
            world = ftarm.CollisionWorld(robot, scene)
            for w in weights:
                options = {"weights": [float(x) for x in w], "time_limit": args.time_limit, "seed": plan_seed}
                t0 = time.perf_counter()
                res = ftarm.plan(robot, scene, start, goal, planner={"iastar": options}, world=world)
                dt = time.perf_counter() - t0
                label = f"{scene_name}:{i} w=({w[0]:.2f}, {w[1]:.2f}, {w[2]:.2f})"
                if not res.success:
                    unsolved.append((label, res.status, dt))
                    continue
                times.append(dt)
                path = np.asarray(res.path)
                for a, b in zip(path[:-1], path[1:]):
                    edges += 1
                    if not world.check_edge(a, b).free:
                        bad.append((label, "an edge not certified"))
                if not dense_free(world, path, args.dense):
                    bad.append((label, f"a collision at {args.dense} rad samples"))
    total = len(times) + len(unsolved)
    print(f"solved {len(times)}/{total}; planning time median {1e3 * statistics.median(times):.1f} ms, worst {1e3 * max(times):.1f} ms")
    print(f"soundness: {edges} edges re-certified, {len(bad)} faults" + "".join(f"\n    {lb}: {why}" for lb, why in bad))
    for label, status, dt in unsolved:
        print(f"    unsolved {label}: {status} after {dt:.2f} s")


if __name__ == "__main__":
    main()
