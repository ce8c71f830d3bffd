"""The fault monitor weighs a payload it was not told of: the fault benchmark's motion with
1.5 kg at the tool, the monitor told only that a payload may reach 2 kg. It fits the mass
while its detector warms up (0.18 s), then its model carries it, so that what the model misses
(its fault-torque estimate) is the faults' alone. With `identify_payload` off, the payload's
weight stays in that estimate.

    python examples/weigh_payload.py
"""

import numpy as np

import ftarm
from ftarm import scenarios

robot = ftarm.Robot.builtin("ur5")
traj = scenarios.fault_tolerance_trajectory(robot)
for identify in (True, False):
    r = ftarm.simulate(
        robot,
        traj,
        controller="ntsm",
        diagnosis={"payload_max": 2.0, "identify_payload": identify},
        payload=1.5,
        encoder_noise=1e-4,
        seed=0,
    )
    # Before the benchmark's first fault (1.0 s), after the warm-up.
    window = (r.t > 0.4) & (r.t < 1.0)
    missed = np.abs(r.fault_estimate[window].mean(axis=0))
    print(
        f"{'weighed' if identify else 'not weighed'}: payload estimate {r.payload_estimate}, "
        f"mean fault-torque estimate 0.4-1.0 s (N m): {np.round(missed, 2)}"
    )
