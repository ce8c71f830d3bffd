"""ftarm's time-optimal retiming against the toppra package (Pham and Pham's TOPP-RA) on the
same geometric paths and limits: each scene's default plan, smoothed by ftarm, sampled every
`--step` rad of joint-space arc length; toppra follows a cubic spline through those samples
(parameterised by the same arc length) with its joint velocity and acceleration constraints on
as many grid points as ftarm's profile has (ftarm's `ds` is 0.002 rad). Both are timed from
Python, the smoothing excluded. Velocity limits are the URDF's times `--velocity-scale`,
accelerations twice the URDF's velocity limits per second (ftarm's default).

    python benches/compare_toppra.py [--scenes seed3boxes,indoor_table,shelf]
        [--velocity-scale 0.5] [--step 0.002] [--repeats 10]
"""

from __future__ import annotations

import argparse
import statistics
import time
from importlib import metadata

import numpy as np

import ftarm

try:
    import toppra
    import toppra.algorithm
    import toppra.constraint
except ImportError as e:  # pragma: no cover - the bench says what to install
    raise SystemExit("pip install toppra") from e


def toppra_duration(s, q, v, a):
    path = toppra.SplineInterpolator(s, q)
    cons = [
        toppra.constraint.JointVelocityConstraint(np.vstack([-v, v]).T),
        toppra.constraint.JointAccelerationConstraint(np.vstack([-a, a]).T),
    ]
    grid = np.linspace(0.0, s[-1], max(2, int(np.ceil(s[-1] / 0.002)) + 1))
    algo = toppra.algorithm.TOPPRA(cons, path, gridpoints=grid, parametrizer="ParametrizeConstAccel")
    traj = algo.compute_trajectory(0.0, 0.0)
    if traj is None:
        raise SystemExit("toppra found no parameterisation")
    return traj.duration


def timed(f, repeats):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return out, 1e3 * statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", default="seed3boxes,indoor_table,shelf")
    ap.add_argument("--velocity-scale", type=float, default=0.5)
    ap.add_argument("--step", type=float, default=0.002, help="the path's sample spacing given to toppra (rad)")
    ap.add_argument("--repeats", type=int, default=10)
    args = ap.parse_args()
    robot = ftarm.Robot.builtin("ur5")
    v = args.velocity_scale * np.asarray(robot.limits["velocity"])
    a = 2.0 * np.asarray(robot.limits["velocity"])
    print(f"ftarm {ftarm.__version__}, toppra {metadata.version('toppra')}: velocity scale {args.velocity_scale}, median of {args.repeats}")
    print("scene          path (rad)  duration ftarm / toppra (s)  ratio   time ftarm / toppra (ms)  speed-up")
    for name in args.scenes.split(","):
        scene = ftarm.Scene.builtin(name)
        res = ftarm.plan(robot, scene)
        if not res.success:
            raise SystemExit(f"{name}: the plan failed: {res.reason}")
        sm = res.smooth()
        q = sm.sample(args.step)
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(q, axis=0), axis=1))])
        keep = np.concatenate([[True], np.diff(s) > 1e-12])
        s, q = s[keep], q[keep]
        ours, t_ours = timed(lambda: sm.retime(velocity_limits=list(v / args.velocity_scale), velocity_scale=args.velocity_scale, acceleration_limits=list(a)), args.repeats)
        theirs, t_theirs = timed(lambda: toppra_duration(s, q, v, a), args.repeats)
        print(
            f"{name:14s} {s[-1]:9.4f}  {ours.duration:10.4f} / {theirs:.4f}           {ours.duration / theirs:.4f}  "
            f"{t_ours:9.2f} / {t_theirs:.2f}           {t_theirs / t_ours:.1f}x"
        )


if __name__ == "__main__":
    main()
