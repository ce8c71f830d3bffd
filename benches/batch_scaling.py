"""Throughput of ftarm's batch API (N = 100,000 UR5 states) on 1 and 2 threads, through Python
(so the conversion of the numpy arrays is included), and the speed-up.

    python benches/batch_scaling.py [--n 100000] [--reps 11]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

CHILD = r"""
import json, statistics, sys, time
import numpy as np, ftarm
n, reps = int(sys.argv[1]), int(sys.argv[2])
r = ftarm.Robot.builtin("ur5")
x = np.random.default_rng(0).uniform(-2, 2, (n, 6))
calls = {
    "rnea": lambda: r.rnea(x, x, x),
    "mass_matrix": lambda: r.mass_matrix(x),
    "aba": lambda: r.aba(x, x, x),
    "fk": lambda: r.fk(x),
}
out = {}
for name, f in calls.items():
    f()
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter(); f(); ts.append(time.perf_counter() - t0)
    out[name] = n / statistics.median(ts)
print(json.dumps(out))
"""


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--reps", type=int, default=11)
    args = ap.parse_args()
    res = {}
    for threads in (1, 2):
        env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
        p = subprocess.run([sys.executable, "-c", CHILD, str(args.n), str(args.reps)], env=env, check=True, capture_output=True, text=True)
        res[threads] = json.loads(p.stdout)
    print(f"N = {args.n}, states per second (median of {args.reps}); load {os.getloadavg()[0]:.2f}")
    print(f"{'call':12s} {'1 thread':>12s} {'2 threads':>12s} {'speed-up':>9s}")
    for name in res[1]:
        a, b = res[1][name], res[2][name]
        print(f"{name:12s} {a:12.0f} {b:12.0f} {b / a:9.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
