"""Active isolation: after an alarm the fault monitor probes the alarmed joint with a small
known torque (a + - - + doublet that alone would move it by `probe_excursion`) until it names
the fault's type. A loss of effectiveness takes its share of the probe and an additive torque
does not, so the type is named where the command alone changes too little. The randomised
fault benchmark's runs (whose monitor probes by 5 encoder noise deviations, 0.5 mrad) for 40
of its tuning seeds, with the probe and with it off: how many faults are named right, and
within 40 ms of when they show.

    python examples/probe_isolation.py [--seeds 40]
"""

import argparse

import ftarm
from ftarm import random_faults as rf

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--seeds", type=int, default=40, help="tuning seeds 0.. to run (default 40)")
args = ap.parse_args()

for excursion in (None, 0.0):
    named = soon = total = 0
    for seed in range(args.seeds):
        scenario = ftarm.Scenario.random_faults(seed)
        if excursion is not None:
            spec = scenario.to_dict()
            spec["monitor"]["probe_excursion"] = excursion
            scenario = ftarm.Scenario.from_dict(spec)
        record = rf.score_run(seed, scenario, scenario.run())
        for f in record["faults"]:
            if f["visible_onset"] is None or f["kind"].startswith("sensor"):
                continue
            total += 1
            named += f["typed"]
            soon += f["typed"] and f["type_delay"] is not None and f["type_delay"] <= 0.040
    label = "probe off" if excursion == 0.0 else "probe 0.5 mrad (the benchmark's)"
    print(f"{label}: {total} actuator faults; named right {named}, within 40 ms {soon}")
