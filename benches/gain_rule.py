"""The gain rule (`ftarm.gain_rule`) applied to every row of the fault-tolerance benchmark:
each row's loop time scale from the same grid, kept where its median RMS joint error over the
tuning runs (the generator's seeds 0-15, not the benchmark's profile) is lowest.

    python benches/gain_rule.py [--only ROW ...]
"""

from __future__ import annotations

import argparse
import time

from ftarm import Robot, gain_rule, scenarios

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--only", nargs="+", help="rows of ftarm.scenarios.BASE_CONTROLLERS (default: all)")
args = ap.parse_args()
rows = args.only or list(scenarios.BASE_CONTROLLERS)
unknown = set(rows) - set(scenarios.BASE_CONTROLLERS)
if unknown:
    ap.error(f"--only: unknown rows {sorted(unknown)}")

robot = Robot.builtin("ur5")
t0 = time.perf_counter()
runs = gain_rule.tuning_runs(robot)
print(f"{len(runs)} tuning runs (generator seeds {[r['seed'] for r in runs]}), {time.perf_counter() - t0:.1f} s")
print(f"{'row':28s} " + " ".join(f"{'s = ' + str(s):>16s}" for s in gain_rule.SCALES) + "   kept")
kept = {}
for name in rows:
    t0 = time.perf_counter()
    c = gain_rule.choose(scenarios.BASE_CONTROLLERS[name], runs, robot)
    cells = " ".join(
        f"{1e3 * v['median_rms']:11.3f}" + (f" ({v['diverged']}d)" if v["diverged"] else " " * 5) for v in c["scores"].values()
    )
    print(f"{name:28s} {cells}   {c['scale']}  ({time.perf_counter() - t0:.0f} s)")
    kept[name] = c["row"]
print("figures: median RMS joint error over the tuning runs (mrad); (Nd): runs that diverged")
print("the rows with the kept scales (simulate's arguments):")
for name, row in kept.items():
    print(f"  {name!r}: {row!r}")
