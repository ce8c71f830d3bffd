"""A collision world of many obstacles: build time, one whole-arm check, peak memory.

    python benches/large_world.py --obstacles 20000

Spheres of 1 cm in a grid beside the built-in UR5, every robot-obstacle pair checked.
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

import ftarm


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--obstacles", type=int, default=20000)
    p.add_argument("--checks", type=int, default=100)
    args = p.parse_args()
    robot = ftarm.Robot.builtin()
    spheres = [
        {"name": f"s{i}", "type": "sphere", "radius": 0.01, "position": [2 + 0.03 * (i % 100), 0.03 * (i // 100), 0.5]}
        for i in range(args.obstacles)
    ]
    scene = ftarm.Scene.from_dict({"obstacles": spheres})
    t = time.perf_counter()
    world = ftarm.CollisionWorld(robot, scene)
    build = time.perf_counter() - t
    q = np.zeros(6)
    t = time.perf_counter()
    for _ in range(args.checks):
        world.in_collision(q)
    check = (time.perf_counter() - t) / args.checks
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"{args.obstacles} obstacles: build {build:.2f} s, in_collision {check * 1e3:.2f} ms, peak RSS {rss:.0f} MB")


if __name__ == "__main__":
    main()
