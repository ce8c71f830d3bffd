"""Which faults of the randomised benchmark could any detector see within 20 ms? For every
visible torque fault (additive of each profile, loss of effectiveness, free-swinging), the
signal-to-noise ratio of the best possible detector, one that knows the fault's onset and the
torque it adds: the motion the fault leaves unexplained, d(t) = the double integral of
M(q)^-1 e_j tau_f from the onset (tau_f: the torque joint j got less its saturated command;
the monitor knows what it sent), against the encoder noise sigma on every joint and tick:
SNR = sqrt(sum_k |d(t_k)|^2) / sigma over the ticks from the onset to the visible onset plus
20 ms. A matched filter with a 1-in-10^7 false-alarm rate needs an SNR of about 5; faults
below that are beyond any detector's 20 ms, the others within reach of a better one. For a
fault that shows long after its onset (a loss of effectiveness under a small command) that SNR
counts the whole time before it showed; the second figure, from the visible onset, counts only
the motion the fault's torque leaves from then (the arm's state at that moment taken as
known). Runs are drawn and scored as `benches/random_faults.py` draws them (two processes).

    python benches/detection_floor.py [--seeds 400] [--first-seed 0] [--list 30]
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import ftarm
from ftarm import random_faults as rf

TORQUE_KINDS = ("additive", "effectiveness", "free")


def _snr(acc: np.ndarray, dt: float, sigma: float) -> float:
    """The motion the accelerations `acc` (one row per tick) leave from rest, over sigma."""
    d = np.cumsum(np.cumsum(acc, axis=0) * dt, axis=0) * dt
    return float(np.sqrt((d**2).sum()) / sigma)


def best_snr(seed: int) -> list[dict]:
    """Each visible torque fault of run `seed`: its kind, joint, best SNR and detection delay."""
    scenario = ftarm.Scenario.random_faults(seed)
    spec = scenario.to_dict()
    result = scenario.run()
    record = rf.score_run(seed, scenario, result)
    robot = scenario.robot()
    sim, effort = result.sim, robot.limits["effort"]
    sigma = spec["simulation"]["encoder_noise"]
    t = sim.t
    dt = float(t[1] - t[0])
    rows = []
    for fault, scored in zip(spec.get("faults", []), record["faults"]):
        if fault["kind"] not in TORQUE_KINDS or scored["visible_onset"] is None:
            continue
        j = robot.joint_names.index(fault["joint"])
        first = int(np.searchsorted(t, fault["onset"]))
        last = min(int(np.searchsorted(t, scored["visible_onset"] + 0.020)), t.size - 1)
        torque = sim.tau_actual[first : last + 1, j] - np.clip(sim.tau_command[first : last + 1, j], -effort[j], effort[j])
        unit = np.eye(robot.dof)[j]
        acc = np.array([np.linalg.solve(robot.mass_matrix(sim.q[first + k]), unit) * f for k, f in enumerate(torque)])
        shows = int(np.searchsorted(t, scored["visible_onset"])) - first
        rows.append(
            {
                "seed": seed,
                "kind": scored["kind"],
                "joint": fault["joint"],
                "snr": _snr(acc, dt, sigma),
                "snr_visible": _snr(acc[shows:], dt, sigma),
                "delay": scored["detection_delay"],
            }
        )
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=400, help="runs (default 400)")
    ap.add_argument("--first-seed", type=int, default=0, help="the first seed (default 0: the tuning seeds)")
    ap.add_argument("--list", type=int, default=30, help="how many of the faults missed at 20 ms to list, lowest SNR first")
    args = ap.parse_args()
    if args.seeds < 1 or args.first_seed < 0:
        ap.error("--seeds must be >= 1 and --first-seed >= 0")
    with ProcessPoolExecutor(2) as pool:
        rows = [r for run in pool.map(best_snr, range(args.first_seed, args.first_seed + args.seeds)) for r in run]
    caught = [r for r in rows if r["delay"] is not None and r["delay"] <= 0.020]
    missed = [r for r in rows if not (r["delay"] is not None and r["delay"] <= 0.020)]
    print(f"seeds {args.first_seed}-{args.first_seed + args.seeds - 1}: {len(rows)} visible torque faults")
    for key, name in [("snr", "from the onset"), ("snr_visible", "from the visible onset")]:
        print(f"best SNR at 20 ms after the fault shows, {name}:")
        for lo, hi in [(0, 5), (5, 10), (10, 20), (20, np.inf)]:
            n_caught = sum(lo <= r[key] < hi for r in caught)
            n_missed = sum(lo <= r[key] < hi for r in missed)
            print(f"  in [{lo}, {hi}): detected within 20 ms {n_caught}, later or never {n_missed}")
    for r in sorted(missed, key=lambda r: r["snr"])[: args.list]:
        delay = "never" if r["delay"] is None else f"{1e3 * r['delay']:.1f} ms"
        print(
            f"  seed {r['seed']}: {r['kind']} on {r['joint']}, SNR {r['snr']:.1f} "
            f"({r['snr_visible']:.1f} from the visible onset), detected {delay}"
        )


if __name__ == "__main__":
    main()
