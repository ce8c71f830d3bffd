"""IASA's partial shortcuts (`partial_shortcuts`) at length only (l1 = 1): per scene and number
of tries, the joint-space path length at the first seed, its median and shortest over the
seeds `--first-seed` to `--first-seed` + N - 1 (default 0 to N - 1),
and the planning time (IASA's own, from its stats: the collision world built once), built-in
UR5 unless `--robot erd`. The seeds drive both the RRT-Connect fallback (in a narrow passage)
and the tries. Seeds 0-19 of seed3boxes and the shelf were used to choose the least gain a
try must make (`PARTIAL_SHORTCUT_MIN_GAIN`) and the trees' share of the tries; evaluate with
`--first-seed 100` or `--random`.

`--random N`: instead, N random queries per scene (start and goal drawn uniformly in [-pi, pi]
per joint within the limits, both free, the straight edge between them blocked; stream seeded
by `--random-seed`), each planned at seed 0 without partial shortcuts and with the largest of
`--tries`: the length ratio (with / without) and both planning times.

    python benches/partial_shortcuts.py [--scenes seed3boxes,shelf] [--tries 0,50,100,300,1000]
        [--seeds 20] [--robot builtin|erd] [--random N --random-seed 20261222]
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

import numpy as np

import ftarm

sys.path.insert(0, str(Path(__file__).resolve().parent))


def plan_length(robot, scene, world, start, goal, seed, tries):
    options = {"weights": [1.0, 0.0, 0.0], "seed": seed, "partial_shortcuts": tries}
    res = ftarm.plan(robot, scene, start, goal, planner={"iastar": options}, world=world)
    if not res.success:
        return None
    if not all(world.check_edge(a, b).free for a, b in zip(res.path[:-1], res.path[1:])):
        raise SystemExit(f"tries {tries} seed {seed}: an edge fails the certified check")
    return res.stats["joint_length"], 1e3 * res.stats["planning_time"]


def random_queries(robot, names, n, seed, tries) -> None:
    rng = np.random.default_rng(seed)
    lim = robot.limits
    lo, hi = np.maximum(lim["lower"], -np.pi), np.minimum(lim["upper"], np.pi)
    print(f"random queries: {n} per scene, stream seed {seed}, IASA seed 0, without and with {tries} partial shortcuts")
    print("scene          solved  ratio median / worst / best  shorter by > 1%  time median without / with (ms)")
    for name in names:
        scene = ftarm.Scene.builtin(name)
        world = ftarm.CollisionWorld(robot, scene)
        ratios, t0s, t1s, solved = [], [], [], 0
        while solved < n:
            a, b = rng.uniform(lo, hi), rng.uniform(lo, hi)
            if world.in_collision(a) or world.in_collision(b) or world.check_edge(a, b).free:
                continue
            without = plan_length(robot, scene, world, a, b, 0, 0)
            with_ = plan_length(robot, scene, world, a, b, 0, tries)
            solved += 1
            if without is None or with_ is None:
                print(f"  {name}: unsolved query ({'without' if without is None else 'with'})")
                continue
            ratios.append(with_[0] / without[0])
            t0s.append(without[1])
            t1s.append(with_[1])
        r = np.array(ratios)
        print(
            f"{name:14s} {len(r):3d}/{n}  {np.median(r):.3f} / {r.max():.3f} / {r.min():.3f}  "
            f"{(r < 0.99).sum():3d}  {statistics.median(t0s):6.1f} / {statistics.median(t1s):.1f}"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", default="seed3boxes,shelf")
    ap.add_argument("--tries", default="0,50,100,300,1000")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=0, help="the seeds run are FIRST to FIRST + N - 1 (default 0)")
    ap.add_argument("--robot", choices=["builtin", "erd"], default="builtin")
    ap.add_argument("--random", type=int, default=0, help="random queries per scene instead (default 0: off)")
    ap.add_argument("--random-seed", type=int, default=20261222)
    args = ap.parse_args()
    if args.robot == "erd":
        from plan_weights import erd_ur5

        robot = erd_ur5()
    else:
        robot = ftarm.Robot.builtin("ur5")
    if args.random:
        tries = max(map(int, args.tries.split(",")))
        random_queries(robot, args.scenes.split(","), args.random, args.random_seed, tries)
        return
    first = args.first_seed
    print(f"ftarm {ftarm.__version__}, {args.robot} UR5, IASA at l1 = 1, seeds {first}-{first + args.seeds - 1}")
    print(f"scene        tries  seed {first} (rad)  median  shortest  time median / worst (ms)")
    for name in args.scenes.split(","):
        scene = ftarm.Scene.builtin(name)
        world = ftarm.CollisionWorld(robot, scene)
        for tries in map(int, args.tries.split(",")):
            lengths, times = [], []
            for seed in range(first, first + args.seeds):
                options = {"weights": [1.0, 0.0, 0.0], "seed": seed, "partial_shortcuts": tries}
                res = ftarm.plan(robot, scene, planner={"iastar": options}, world=world)
                if not res.success:
                    raise SystemExit(f"{name} tries {tries} seed {seed}: {res.status} {res.reason}")
                if not all(world.check_edge(a, b).free for a, b in zip(res.path[:-1], res.path[1:])):
                    raise SystemExit(f"{name} tries {tries} seed {seed}: an edge fails the certified check")
                lengths.append(res.stats["joint_length"])
                times.append(1e3 * res.stats["planning_time"])
            print(
                f"{name:12s} {tries:5d}  {lengths[0]:12.4f}  {statistics.median(lengths):6.4f}  {min(lengths):8.4f}"
                f"  {statistics.median(times):7.1f} / {max(times):.1f}"
            )


if __name__ == "__main__":
    main()
