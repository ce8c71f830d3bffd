"""The fault-tolerance benchmark (Figs. 9-10, Table 2): every controller on the same seeds.

python benches/fault_tolerance.py --seeds 30
"""

import argparse
import time

from ftarm import scenarios

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--seeds", type=int, default=30)
args = ap.parse_args()
t0 = time.perf_counter()
table = scenarios.fault_tolerance(seeds=args.seeds)
print(f"fault-tolerance benchmark, {args.seeds} seeds, medians ({time.perf_counter() - t0:.1f} s)")
print(scenarios.format_fault_tolerance(table))
