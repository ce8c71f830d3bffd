"""Track the improved A* trajectory of the paper's scene in closed loop while joints fail:
the fault-tolerance scenario's faults (+20 N m on joint 2 at 1.0 s, 40% loss of effectiveness on
joint 3 at 1.5 s, a sensor fault on joint 4 at 2.0 s; joints numbered from 1 as in the paper),
an unknown 1 kg payload and encoder noise, under computed torque and PID."""

import numpy as np

import ftarm

robot = ftarm.Robot.builtin("ur5")
scene = ftarm.Scene.builtin("seed3boxes")
traj = ftarm.plan(robot, scene).smooth().retime()
faults = [
    {"kind": "additive", "joint": 1, "onset": 1.0, "magnitude": 20.0},
    {"kind": "effectiveness", "joint": 2, "onset": 1.5, "rho": 0.4},
    {"kind": "sensor", "joint": 3, "onset": 2.0, "alpha": 0.05, "beta": 0.01},
]
simulation = ftarm.SimulationOptions(payload=1.0, encoder_noise=1e-4, settle=1.0, seed=0)
for name, controller in [("ct", ftarm.CtOptions()), ("pid", ftarm.PidOptions())]:
    r = ftarm.simulate(robot, traj, controller=controller, faults=faults, simulation=simulation)
    m = r.metrics()
    print(
        f"{name:3s}: {r!r}; max joint error {np.round(m['max_error'], 4)} rad; "
        f"tool deviation x/y/z {np.round(m['tool_max_deviation'], 1)} mm"
    )
