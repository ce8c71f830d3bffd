"""The improved A* off the benchmarks it was built on: random far queries.

Per scene (seed3boxes and indoor_table by default), `--queries` start and goal pairs drawn
uniform in [-pi, pi] per joint, each free and with its straight edge blocked (the easy,
directly connected pairs are left out unless `--any-pairs`: the straight edge settles those),
a 5 Sv/h source at 1 m placed near the tool's position at the joint-space midpoint of start
and goal (a random offset of up to 0.3 m per axis), and
`--weights` weight triples per query: l1 = 1, then random ones (Dirichlet(1, 1, 1)). Each
query's draws come from its own stream, seeded by `--seed`, the scene and its index
(evaluation: 20261225 and later were never used to set anything; 20261222 was the stream of
the `search_ratio` decision and of `FALLBACK_START`, BENCHMARKS.md).

Per plan: solved or not, planning time (from Python, collision world built once per scene and
robot), and its soundness: every edge of the returned path certified free by
`CollisionWorld.check_edge` and free at samples `--dense` rad apart. Prints the solved count,
the median and worst planning time, every edge's verdict and the unsolved queries with their
index, so that any one can be rerun alone with `--only SCENE:INDEX`, and for each whether its
start and goal lie on two sides of a wall in one joint: values of that joint at which the arm
collides at each of 30 random settings of the other joints (a wall no motion can cross if it
holds at every setting; sampled here, not proven). On example-robot-data's UR5 the shoulder
lift has one between about 0.57 and 2.55 rad, where the upper arm's hull meets the base's.

`--dose-line` plans each solvable query again at l3 = 0.1, ..., 0.9 with l1 = 1 - l3 (l2 = 0)
and reports in how many queries the dose falls within 5% as l3 grows (`plan_weights.py`'s
test): along the path at a constant 0.5 rad/s (what Eq. 1's c measures), and along the
smoothed path retimed at half the limits.

`--aorrtc SECONDS` also runs OMPL's AORRTC for that long on each query (ftarm's collision
check as its validity callback, states 0.01 rad apart, its path simplified and every edge
certified by ftarm, as `best_known.py` does) and prints the l1 = 1 path's length against its.

    OPENBLAS_NUM_THREADS=1 python benches/random_queries.py [--robot builtin|erd]
        [--scenes seed3boxes,indoor_table] [--queries 15] [--weights 3] [--seed 20261225]
        [--time-limit 5] [--dense 0.001] [--only indoor_table:7] [--any-pairs] [--aorrtc 10]
        [--dose-line]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from best_known import certified, joint_length, ompl_path
from plan_weights import erd_ur5, path_dose

import ftarm


def draw_query(rng, robot, world, blocked=True):
    """A free start and goal pair, uniform in [-pi, pi] per joint, its straight edge blocked
    unless `blocked` is false."""
    lo = np.maximum(robot.limits["lower"], -np.pi)
    hi = np.minimum(robot.limits["upper"], np.pi)
    while True:
        a, b = rng.uniform(lo, hi), rng.uniform(lo, hi)
        if world.in_collision(a) or world.in_collision(b):
            continue
        if blocked and world.check_edge(a, b).free:
            continue
        return a, b


def joint_walls(robot, world, rng, draws=30, step=0.01):
    """Per joint, the values at which the arm collides at every one of `draws` random
    settings of the other joints (uniform within their limits, clipped to [-2 pi, 2 pi]): a
    wall that any motion of that joint across it would have to pass (sampled, not proven)."""
    lo = np.maximum(robot.limits["lower"], -2 * np.pi)
    hi = np.minimum(robot.limits["upper"], 2 * np.pi)
    walls = []
    for j in range(robot.dof):
        values = np.arange(lo[j], hi[j], step)
        blocked = np.ones(len(values), bool)
        for _ in range(draws):
            q = np.tile(rng.uniform(lo, hi), (len(values), 1))
            q[:, j] = values
            blocked &= np.asarray(world.in_collision(q))
            if not blocked.any():
                break
        walls.append(values[blocked])
    return walls


def separated(walls, start, goal):
    """The first joint whose wall lies between the start's and the goal's value, or None."""
    for j, w in enumerate(walls):
        a, b = sorted((start[j], goal[j]))
        if ((w > a) & (w < b)).any():
            return j
    return None


def dose_line(robot, scene, world, start, goal, seed, time_limit, first):
    """The dose's largest rise along l1 + l3 = 1 (l3 = 0 is `first`, the l1 = 1 plan), as a share
    of the least dose at a smaller l3: along the path at 0.5 rad/s, and along the smoothed path
    retimed at half the limits. Within 5%, `plan_weights.py` says it falls."""
    path_doses, retimed = [], []
    for k in range(10):
        res = first
        if k > 0:
            options = {"weights": [1.0 - k / 10, 0.0, k / 10], "time_limit": time_limit, "seed": seed}
            res = ftarm.plan(robot, scene, start, goal, planner={"iastar": options}, world=world)
            if not res.success:
                continue
        path_doses.append(path_dose(world, scene, np.asarray(res.path)))
        traj = res.smooth().retime(velocity_scale=0.5)
        retimed.append(sum(ftarm.dose_per_point(world, scene, traj.t, traj.q).values()))
    return rise(path_doses), rise(retimed)


def rise(values):
    """The largest share by which a value exceeds the least of those before it (0: none)."""
    least, worst = np.inf, 0.0
    for v in values:
        worst = max(worst, v / least - 1.0) if np.isfinite(least) else worst
        least = min(least, v)
    return worst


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
    ap.add_argument("--any-pairs", action="store_true", help="keep pairs whose straight edge is free too")
    ap.add_argument("--dose-line", action="store_true", help="also plan along l1 + l3 = 1 and test that the dose falls")
    ap.add_argument("--aorrtc", type=float, default=0.0, help="OMPL AORRTC's seconds per query for the length comparison (default: none)")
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
    times, unsolved, edges, bad, ratios, lines = [], [], 0, [], [], []
    for scene_name in args.scenes.split(","):
        base = ftarm.Scene.builtin(scene_name)
        plain = ftarm.CollisionWorld(robot, base)
        walls = joint_walls(robot, plain, np.random.default_rng([args.seed, 1, sum(map(ord, scene_name))]))
        for i in range(args.queries):
            # One stream per query: query i is the same whatever the other options.
            if only is not None and only != (scene_name, i):
                continue
            rng = np.random.default_rng([args.seed, sum(map(ord, scene_name)), i])
            start, goal = draw_query(rng, robot, plain, blocked=not args.any_pairs)
            mid = robot.fk(0.5 * (start + goal), robot.default_frame)[:3, 3]
            source = mid + rng.uniform(-0.3, 0.3, 3)
            plan_seed = int(rng.integers(2**31))
            weights = [np.array([1.0, 0.0, 0.0])] + [rng.dirichlet([1.0, 1.0, 1.0]) for _ in range(args.weights - 1)]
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
                    unsolved.append((label, res.status, dt, separated(walls, start, goal)))
                    continue
                times.append(dt)
                path = np.asarray(res.path)
                for a, b in zip(path[:-1], path[1:]):
                    edges += 1
                    if not world.check_edge(a, b).free:
                        bad.append((label, "an edge not certified"))
                if not dense_free(world, path, args.dense):
                    bad.append((label, f"a collision at {args.dense} rad samples"))
                if args.dose_line and w[0] == 1.0:
                    lines.append((dose_line(robot, scene, world, start, goal, plan_seed, args.time_limit, res), f"{scene_name}:{i}"))
                if args.aorrtc > 0 and w[0] == 1.0:
                    p = ompl_path(robot, plain, start, goal, "aorrtc", args.aorrtc, 0, 0.01)
                    if p is not None and certified(plain, p):
                        ratios.append((res.stats["joint_length"] / joint_length(p), label))
    total = len(times) + len(unsolved)
    timing = f"; planning time median {1e3 * statistics.median(times):.1f} ms, worst {1e3 * max(times):.1f} ms" if times else ""
    print(f"solved {len(times)}/{total}{timing}")
    print(f"soundness: {edges} edges re-certified, {len(bad)} faults" + "".join(f"\n    {lb}: {why}" for lb, why in bad))
    if ratios:
        r = sorted(ratios)
        print(
            f"l1 = 1 path length / AORRTC's ({args.aorrtc:g} s, {len(r)} queries): median {statistics.median(x for x, _ in r):.4f}, "
            f"best {r[0][0]:.4f}, worst {r[-1][0]:.4f} ({r[-1][1]})"
        )
    if lines:
        on_path = sum(p <= 0.05 for (p, _), _ in lines)
        retimed = sum(r <= 0.05 for (_, r), _ in lines)
        print(
            f"dose along l1 + l3 = 1 falls within 5% in {on_path} of {len(lines)} queries along the path at 0.5 rad/s, "
            f"in {retimed} along the retimed trajectory"
        )
        for (p, r), label in lines:
            if max(p, r) > 0.05:
                print(f"    {label}: rises by up to {100 * p:.1f}% along the path, {100 * r:.1f}% retimed")
    walled = sum(j is not None for *_, j in unsolved)
    if unsolved:
        print(
            f"unsolved {len(unsolved)}: {walled} of them with start and goal on two sides of a joint's wall (values of one "
            "joint where the arm collides at each of 30 random settings of the others: sampled, not proven)"
        )
    for label, status, dt, j in unsolved:
        why = f"; joint {robot.joint_names[j]}'s wall between start and goal" if j is not None else ""
        print(f"    unsolved {label}: {status} after {dt:.2f} s{why}")


if __name__ == "__main__":
    main()
