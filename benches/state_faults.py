"""The ELM benchmark (`ftarm.state_faults`): gear and friction faults, whose torque depends on
the joint's state, on a task repeated over 5 round trips; each run fault-free, under the
monitor alone and with the monitor's OS-ELM; the RMS joint error from the third cycle on.
Seeds from 10,000 on are evaluation seeds: nothing was chosen on them.

    python benches/state_faults.py --seeds 100 --first-seed 10000 [--verbose]
"""

from __future__ import annotations

import argparse
import time

from ftarm import state_faults as sf

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--seeds", type=int, default=100, help="runs (default 100)")
ap.add_argument("--first-seed", type=int, default=10000, help="the first seed (default 10000)")
ap.add_argument("--verbose", action="store_true", help="every run")
args = ap.parse_args()
if args.seeds < 1 or args.first_seed < 0:
    ap.error("--seeds must be >= 1 and --first-seed >= 0")

t0 = time.perf_counter()
records = sf.run(args.seeds, args.first_seed)
print(f"ELM benchmark: seeds {args.first_seed}-{args.first_seed + args.seeds - 1} ({time.perf_counter() - t0:.1f} s)")
if args.verbose:
    for r in records:
        f = r["fault"]
        figs = " / ".join("-" if r[k] is None else f"{1e3 * r[k]:.3f}" for k in ("fault_free", "monitor", "learner"))
        print(f"  seed {r['seed']}: {f['kind']} on {f['joint']}, {r['monitor_status']} / {r['learner_status']}: {figs} mrad")
print(sf.format_summary(sf.summary(records)))
