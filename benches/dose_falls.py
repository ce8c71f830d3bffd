"""Does the accumulated dose fall as l3 grows, off the benchmark's three sources? Random dose
queries: per scene, N start and goal pairs drawn uniformly in [-pi, pi] per joint (both free,
the straight edge blocked), and one 5 Sv/h-at-1-m source placed at a random point of the
dose-blind plan's tool path (planned without partial shortcuts, whatever the default) (a fraction drawn in [0.2, 0.8] of its samples), moved by a random
direction times a distance drawn in [0.05, 0.35] m. Each query is planned by the improved A*
along l1 + l3 = 1 (l2 = 0, l3 = 0, 0.1, ..., 1; every other option the default), smoothed, and
retimed at half the velocity limits; the dose is summed over the arm's dose points (each
joint's actuator and the tool).

Per scene: how many queries' dose falls within 5% (each value at most 5% above the least of
those before it) along the retimed trajectory and along the planned path at a constant 0.5
rad/s (what Eq. 1's c measures), the worst rise over the least before it, and the median ratio
of the dose at l3 = 1 to the dose-blind plan's. The stream seed draws every query; nothing in
ftarm was tuned on these.

    python benches/dose_falls.py [--queries 20] [--scenes seed3boxes,indoor_table]
        [--stream-seed 20261223]
"""

from __future__ import annotations

import argparse
import statistics

import numpy as np

import ftarm
from plan_weights import falls, path_dose

L3 = [round(0.1 * k, 10) for k in range(11)]


def rise(values) -> float:
    """The largest ratio of a value to the least of those before it (1: never above)."""
    least, worst = np.inf, 1.0
    for v in values:
        if np.isfinite(least):
            worst = max(worst, v / least)
        least = min(least, v)
    return worst


def query(rng, robot, scene, world):
    """A random free start and goal whose straight edge is blocked, and a source near the
    dose-blind tool path; None where the dose-blind plan fails."""
    lim = robot.limits
    lo, hi = np.maximum(lim["lower"], -np.pi), np.minimum(lim["upper"], np.pi)
    while True:
        a, b = rng.uniform(lo, hi), rng.uniform(lo, hi)
        if not (world.in_collision(a) or world.in_collision(b) or world.check_edge(a, b).free):
            break
    # Placed from the dose-blind path without partial shortcuts (ftarm before 2026-12-24's
    # default), so that the queries do not move with the planner's defaults and two versions
    # can be compared on the same ones.
    blind = ftarm.plan(robot, scene, a, b, planner={"iastar": {"weights": [1.0, 0.0, 0.0], "partial_shortcuts": 0}}, world=world)
    if not blind.success:
        return None
    p = np.asarray(blind.path)
    dense = np.concatenate([np.linspace(x, y, 40, endpoint=False) for x, y in zip(p[:-1], p[1:])] + [p[-1:]])
    at = robot.fk(dense[int(rng.uniform(0.2, 0.8) * (len(dense) - 1))], robot.default_frame)[:3, 3]
    direction = rng.normal(size=3)
    source = at + direction / np.linalg.norm(direction) * rng.uniform(0.05, 0.35)
    spec = {"obstacles": scene.obstacles(), "start": list(a), "goal": list(b)}
    spec["sources"] = [{"name": "hot", "position": list(map(float, source)), "dose_rate_at_1m": 5.0}]
    return ftarm.Scene.from_dict(spec), a, b


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--queries", type=int, default=20, help="random queries per scene (default 20)")
    ap.add_argument("--scenes", default="seed3boxes,indoor_table")
    ap.add_argument("--stream-seed", type=int, default=20261223)
    args = ap.parse_args()
    if args.queries < 1:
        ap.error(f"--queries must be at least 1, got {args.queries}")
    robot = ftarm.Robot.builtin("ur5")
    rng = np.random.default_rng(args.stream_seed)
    print(f"ftarm {ftarm.__version__}: {args.queries} random dose queries per scene, stream seed {args.stream_seed}")
    print("scene          falls: trajectory / path  worst rise: trajectory / path  dose at l3 = 1 / blind (median)  unsolved  median dose blind / l3 = 1 (mSv)")
    for name in args.scenes.split(","):
        base = ftarm.Scene.builtin(name)
        base_world = ftarm.CollisionWorld(robot, base)
        traj_falls = path_falls = done = unsolved = 0
        traj_rise, path_rise, gains, blind_doses, last_doses = [], [], [], [], []
        while done < args.queries:
            q = query(rng, robot, base, base_world)
            if q is None:
                continue
            scene, a, b = q
            world = ftarm.CollisionWorld(robot, scene)
            doses, pdoses = [], []
            for l3 in L3:
                res = ftarm.plan(robot, scene, a, b, planner={"iastar": {"weights": [1.0 - l3, 0.0, l3]}}, world=world)
                if not res.success:
                    unsolved += 1
                    continue
                traj = res.smooth().retime(velocity_scale=0.5)
                doses.append(sum(ftarm.dose_per_point(world, scene, traj.t, traj.q).values()))
                pdoses.append(path_dose(world, scene, np.asarray(res.path)))
            done += 1
            traj_falls += falls(doses)
            path_falls += falls(pdoses)
            traj_rise.append(rise(doses))
            path_rise.append(rise(pdoses))
            gains.append(doses[-1] / doses[0])
            blind_doses.append(doses[0])
            last_doses.append(doses[-1])
        print(
            f"{name:14s} {traj_falls:2d} / {path_falls:2d} of {done}            "
            f"{max(traj_rise):.3f} / {max(path_rise):.3f}                  "
            f"{statistics.median(gains):.3f}                          {unsolved}"
            f"         {1e3 * statistics.median(blind_doses):.1f} / {1e3 * statistics.median(last_doses):.1f}"
        )


if __name__ == "__main__":
    main()
