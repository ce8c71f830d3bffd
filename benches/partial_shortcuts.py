"""IASA's partial shortcuts (`partial_shortcuts`) at length only (l1 = 1): per scene and number
of tries, the joint-space path length at seed 0, its median and shortest over seeds 0 to N - 1,
and the planning time (IASA's own, from its stats: the collision world built once), built-in
UR5 unless `--robot erd`. The seeds drive both the RRT-Connect fallback (in a narrow passage)
and the tries; nothing was tuned on them.

    python benches/partial_shortcuts.py [--scenes seed3boxes,shelf] [--tries 0,50,100,300,1000]
        [--seeds 20] [--robot builtin|erd]
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

import ftarm

sys.path.insert(0, str(Path(__file__).resolve().parent))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", default="seed3boxes,shelf")
    ap.add_argument("--tries", default="0,50,100,300,1000")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--robot", choices=["builtin", "erd"], default="builtin")
    args = ap.parse_args()
    if args.robot == "erd":
        from plan_weights import erd_ur5

        robot = erd_ur5()
    else:
        robot = ftarm.Robot.builtin("ur5")
    print(f"ftarm {ftarm.__version__}, {args.robot} UR5, IASA at l1 = 1, seeds 0-{args.seeds - 1}")
    print("scene        tries  seed 0 (rad)  median  shortest  time median / worst (ms)")
    for name in args.scenes.split(","):
        scene = ftarm.Scene.builtin(name)
        world = ftarm.CollisionWorld(robot, scene)
        for tries in map(int, args.tries.split(",")):
            lengths, times = [], []
            for seed in range(args.seeds):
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
