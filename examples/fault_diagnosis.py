"""Detect, isolate and accommodate the paper's faults while tracking: the fault monitor
(model-based Kalman filter, residual detection, joint and type, sensor-fault correction) under
the paper's NTSM controller with an online ELM, against MPC; then Figs. 9-10 (needs matplotlib).

    python examples/fault_diagnosis.py [out_dir]
"""

import sys

import numpy as np

import ftarm
from ftarm import scenarios

robot = ftarm.Robot.builtin("ur5")
traj = scenarios.fault_tolerance_trajectory(robot)
runs = {}
for name in ["mpc", "ntsm + monitor + OS-ELM"]:
    kw = scenarios.CONTROLLERS[name]
    r = ftarm.simulate(
        robot, traj, faults=scenarios.FAULTS, payload=1.0, encoder_noise=1e-4, settle=0.5, seed=0, **kw
    )
    runs[name] = r
    m = scenarios.run_metrics(r)
    print(
        f"{name}: max error {m['max_error_after_actuator_faults']:.4f} rad, tool x/y/z "
        f"{np.round(m['tool_max_deviation'], 2)} mm, RMS {m['rms_error']:.5f} rad"
    )
for d in runs["ntsm + monitor + OS-ELM"].diagnoses:
    sizes = {k: round(v, 3) for k, v in d.items() if k in ("magnitude", "rho", "alpha", "beta")}
    print(
        f"  joint {d['joint'] + 1}: {d['kind']} {sizes}, alarm at {d['detected']:.3f} s, "
        f"named at {d['isolated']:.3f} s"
    )
if len(sys.argv) > 1:
    from ftarm import plots

    for p in plots.save_fault_tolerance_figures(runs, sys.argv[1], scenarios.FAULTS):
        print(f"wrote {p}")
