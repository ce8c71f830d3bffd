"""A repeated pick-and-place task with a state-dependent fault: a damaged gear tooth on the
elbow, whose torque repeats every 0.4 rad of its travel, over three round trips of the
paper's three-box motion; tracked by the NTSM controller on the fault monitor, alone and with
the monitor's OS-ELM learning the fault torque from (q, qd). Prints the RMS joint error of
each cycle.

    python examples/repeated_task.py
"""

import numpy as np

import ftarm
from ftarm import scenarios

robot = ftarm.Robot.builtin("ur5")
plan = ftarm.plan(robot, ftarm.Scene.builtin("seed3boxes"))
leg = plan.smooth().retime(velocity_scale=0.3)
cycles = 3
task = leg.round_trips(cycles)
print(f"one leg {leg.duration:.2f} s; {cycles} round trips {task.duration:.2f} s")

gear = {"kind": "gear", "joint": "elbow_joint", "onset": 0.2, "amplitude": 12.0, "pitch": 0.4}
ntsm = scenarios.CONTROLLERS["ntsm + monitor"]
rows = {
    "no fault": dict(ntsm, faults=[]),
    "monitor": dict(ntsm, faults=[gear]),
    "monitor + OS-ELM": dict(ntsm, faults=[gear], elm_hidden=32, elm_ridge=100.0, elm_forgetting=0.999),
}
period = task.duration / cycles
for name, args in rows.items():
    r = ftarm.simulate(robot, task, payload=1.0, encoder_noise=1e-4, seed=0, **args)
    err = r.q - r.q_ref
    per_cycle = [np.sqrt(np.mean(err[(r.t >= c * period) & (r.t < (c + 1) * period)] ** 2)) for c in range(cycles)]
    print(f"{name:18s} RMS per cycle (mrad): " + "  ".join(f"{1e3 * v:.3f}" for v in per_cycle))
