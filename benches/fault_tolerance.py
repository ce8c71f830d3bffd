"""The fault-tolerance benchmark (Figs. 9-10, Table 2): every controller on the same seeds.

python benches/fault_tolerance.py --seeds 30 [--plots DIR] [--only NAME ...]

With --plots, the paper's Figs. 9 and 10 for seed 0 go to DIR (needs matplotlib).
"""

import argparse
import time

from ftarm import scenarios

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--seeds", type=int, default=30)
ap.add_argument("--plots", help="directory for Figs. 9-10 (seed 0)")
ap.add_argument("--only", nargs="+", metavar="NAME", help="run only these controllers (names of scenarios.CONTROLLERS)")
args = ap.parse_args()
unknown = set(args.only or []) - set(scenarios.CONTROLLERS)
if unknown:
    ap.error(f"--only: unknown controllers {sorted(unknown)}; known: {list(scenarios.CONTROLLERS)}")
t0 = time.perf_counter()
chosen = {k: scenarios.CONTROLLERS[k] for k in args.only} if args.only else None
table = scenarios.fault_tolerance(seeds=args.seeds, controllers=chosen)
print(f"fault-tolerance benchmark, {args.seeds} seeds, medians ({time.perf_counter() - t0:.1f} s)")
print(scenarios.format_fault_tolerance(table))
print(f"fault-free runs of 'ntsm + monitor': {scenarios.false_alarms(args.seeds)} diagnoses in {args.seeds}")
if args.plots:
    from ftarm import plots

    shown = {k: scenarios.CONTROLLERS[k] for k in ["pid", "mpc", "ntsm + observer", "ntsm + monitor"]}
    for p in plots.save_fault_tolerance_figures(scenarios.fault_tolerance_runs(0, shown), args.plots, scenarios.FAULTS):
        print(f"wrote {p}")
