"""The randomised fault benchmark: runs drawn from seeds (`ftarm.Scenario.random_faults`:
scene, start and goal, speed, payload, one to three faults of every kind ftarm models), each
run under the scenario's supervisor with the NTSM controller and the fault monitor, scored as
`ftarm.random_faults` defines. Seeds from 10,000 on are evaluation seeds: no threshold, gain
or range was chosen on them.

    python benches/random_faults.py --seeds 200 --first-seed 10000 [--fault-free 100]
        [--worst 10] [--verbose] [--monitor KEY=VALUE ...]

`--monitor probe_excursion=0` (for example) replaces one of the drawn scenarios' monitor
options in every run, so that a setting is tried on the same runs (on tuning seeds, below
10,000).
"""

from __future__ import annotations

import argparse
import json
import time

import ftarm
from ftarm import random_faults as rf

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--seeds", type=int, default=200, help="runs with faults (default 200; 0: none)")
ap.add_argument("--first-seed", type=int, default=10000, help="the first seed (default 10000)")
ap.add_argument("--fault-free", type=int, default=0, help="fault-free runs drawn the same way, from --first-seed on")
ap.add_argument("--worst", type=int, default=10, help="how many of the worst runs to list")
ap.add_argument("--verbose", action="store_true", help="every fault of every run")
ap.add_argument("--monitor", action="append", default=[], metavar="KEY=VALUE", help="a monitor option for every run (repeatable; VALUE as JSON)")
args = ap.parse_args()
monitor = {}
for item in args.monitor:
    key, sep, value = item.partition("=")
    if not sep or not key:
        ap.error(f"--monitor: expected KEY=VALUE, got {item!r}")
    try:
        monitor[key] = json.loads(value)
    except json.JSONDecodeError:
        ap.error(f"--monitor {key}: {value!r} is not a JSON value")
if args.seeds < 0 or args.first_seed < 0 or args.fault_free < 0 or args.seeds + args.fault_free == 0:
    ap.error("--seeds, --first-seed and --fault-free must be >= 0, and some runs asked for")


def show(records) -> None:
    for r in records:
        print(f"seed {r['seed']}: {r['scene']}, {r['status']}, false alarms {r['false_alarms']}, joint error {r['joint_error']}")
        for f in r["faults"]:
            print(f"    {f}")


if args.seeds:
    t0 = time.perf_counter()
    try:
        records = rf.run(args.seeds, args.first_seed, monitor=monitor or None)
    except ftarm.Error as e:
        ap.error(f"--monitor: {e}")
    print(f"randomised fault benchmark: seeds {args.first_seed}-{args.first_seed + args.seeds - 1} ({time.perf_counter() - t0:.1f} s)")
    if args.verbose:
        show(records)
    print(rf.format_summary(rf.summary(records)))
    worst = rf.worst_runs(records, args.worst)
    if worst:
        print("worst runs (rerun one alone with the command beside it):")
        for seed, what in worst:
            print(f"  seed {seed}: {what}    {rf.rerun_command(seed)}")
if args.fault_free:
    t0 = time.perf_counter()
    free = rf.run(args.fault_free, args.first_seed, fault_free=True, monitor=monitor or None)
    if args.verbose:
        show(free)
    alarms = sum(r["false_alarms"] for r in free)
    print(
        f"fault-free runs: {args.fault_free} (seeds {args.first_seed}-{args.first_seed + args.fault_free - 1}, "
        f"{time.perf_counter() - t0:.1f} s): {alarms} false alarms in {sum(r['false_alarms'] > 0 for r in free)} runs"
    )
    for r in [r for r in free if r["false_alarms"]][: args.worst]:
        if r["false_alarms"]:
            print(f"  seed {r['seed']}: {r['false_alarms']} false alarm(s)    {rf.rerun_command(r['seed'], fault_free=True)}")
