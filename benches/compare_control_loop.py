"""The closed loop: ftarm's simulate (one Python call, the loop in Rust) against the same loop
written in Python on Pinocchio, side by side on example-robot-data's UR5, 10 s at 1 kHz.

The Pinocchio loop is sliding mode on computed torque (Eqs. 16-19: tau = RNEA(q, qd, qdd_ref -
lambda e') - K sat(s / phi)), torques saturated at the effort limits, and a semi-implicit Euler
plant on ABA, stepping through Python every tick. ftarm runs the same controller and plant
(controller="smc", integrator="euler", no friction or noise) and must give the same motion; the
script checks that, then times, as medians over --repeats runs:
  * that same loop in both, and the ratio;
  * ftarm's full fault-tolerant loop in one call: the NTSM controller (Eqs. 11-15) on the fault
    monitor (Kalman observer, detection and isolation) with the online ELM (Eqs. 7-10), encoder
    noise, a 1 kg payload and the benchmark's three faults, with Euler and with RK4.

    python benches/compare_control_loop.py [--repeats 5]

The trajectory is the fault-tolerance benchmark's (improved A* on seed3boxes, smoothed,
retimed), held at its end to make 10 s.
"""

from __future__ import annotations

import argparse
import statistics
import time
from importlib import metadata
from pathlib import Path

import numpy as np
import pinocchio as pin

import ftarm
from ftarm import scenarios

DURATION = 10.0
DT = 1e-3
LAMBDA, K, PHI = 20.0, 5.0, 0.05


def ur5_urdf() -> tuple[Path, Path]:
    dist = metadata.distribution("example-robot-data")
    for f in dist.files or []:
        if str(f).replace("\\", "/").endswith("example-robot-data/robots/ur_description/urdf/ur5_robot.urdf"):
            p = Path(dist.locate_file(f)).resolve()
            return p, p.parents[4]
    raise SystemExit("example-robot-data's ur5_robot.urdf not found: pip install example-robot-data")


def pinocchio_loop(model, traj) -> np.ndarray:
    """The loop in Python on Pinocchio; returns the positions, a row per tick."""
    data = model.createData()
    effort = model.effortLimit
    tq, tqd, tqdd = traj.q, traj.qd, traj.qdd
    last = len(tq) - 1
    steps = int(round(DURATION / DT))
    q = tq[0].copy()
    v = np.zeros(model.nv)
    out = np.empty((steps + 1, model.nq))
    zero = np.zeros(model.nv)
    for k in range(steps + 1):
        i = min(k, last)
        q_ref, qd_ref = tq[i], tqd[i] if k <= last else zero
        qdd_ref = tqdd[i] if k <= last else zero
        out[k] = q
        if k == steps:
            break
        e, ed = q - q_ref, v - qd_ref
        s = ed + LAMBDA * e
        tau = pin.rnea(model, data, q, v, qdd_ref - LAMBDA * ed) - K * np.clip(s / PHI, -1.0, 1.0)
        tau = np.clip(tau, -effort, effort)
        a = pin.aba(model, data, q, v, tau)
        v = v + DT * a
        q = q + DT * v
    return out


def median_time(f, repeats: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    urdf, share = ur5_urdf()
    robot = ftarm.Robot.from_urdf(urdf, [share])
    model = pin.buildModelFromUrdf(str(urdf))
    traj = scenarios.fault_tolerance_trajectory(ftarm.Robot.builtin("ur5"))
    settle = DURATION - traj.duration
    common = dict(viscous=[0.0] * 6, coulomb=[0.0] * 6, velocity_cutoff=float("inf"), dt=DT, settle=settle)

    def ftarm_smc():
        return ftarm.simulate(
            robot, traj, controller="smc", lambda_=[LAMBDA] * 6, k=[K] * 6, phi=PHI, integrator="euler", **common
        )

    t_pin, q_pin = median_time(lambda: pinocchio_loop(model, traj), args.repeats)
    t_smc, r = median_time(ftarm_smc, args.repeats)
    n = min(len(q_pin), len(r.q))
    gap = float(np.abs(q_pin[:n] - r.q[:n]).max())
    full = scenarios.CONTROLLERS["ntsm + monitor + OS-ELM"]

    def ftarm_full(integrator: str):
        return lambda: ftarm.simulate(
            robot,
            traj,
            faults=scenarios.FAULTS,
            payload=1.0,
            encoder_noise=1e-4,
            settle=settle,
            integrator=integrator,
            seed=0,
            **full,
        )

    t_full_euler, _ = median_time(ftarm_full("euler"), args.repeats)
    t_full_rk4, _ = median_time(ftarm_full("rk4"), args.repeats)
    ticks = n
    print(f"closed loop on example-robot-data's UR5, {DURATION:.0f} s at 1 kHz ({ticks} ticks), medians of {args.repeats}")
    print(f"  same loop (SMC on computed torque, Euler): largest |q_ftarm - q_pinocchio| = {gap:.2e} rad")
    print(f"  {'Python loop on Pinocchio':52s} {1e3 * t_pin:9.1f} ms  {1e6 * t_pin / ticks:7.2f} us/tick")
    print(
        f"  {'ftarm.simulate, same loop':52s} {1e3 * t_smc:9.1f} ms  {1e6 * t_smc / ticks:7.2f} us/tick"
        f"  ratio ftarm / Pinocchio {t_smc / t_pin:.3f}"
    )
    for name, t in (("euler", t_full_euler), ("rk4", t_full_rk4)):
        print(
            f"  {'ftarm.simulate, NTSM + monitor + ELM + faults, ' + name:52s} {1e3 * t:9.1f} ms  "
            f"{1e6 * t / ticks:7.2f} us/tick  ratio to the Pinocchio loop {t / t_pin:.3f}"
        )


if __name__ == "__main__":
    main()
