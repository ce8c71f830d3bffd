"""The fault-tolerant supervisor's benchmark: one locked joint per run (a random joint of the
six, a random onset while the arm moves: uniform over 10-90% of the planned motion's
duration), seeds 0-99 by default, on the built-in scenarios seed3boxes and hotcell (their own
faults replaced by the lock). Nothing here was tuned on these seeds.

For each run it reports how the run ended and checks, independently of the supervisor:
- reachability: is the goal (the tool's position and z axis, the supervisor's default goal
  after a joint is lost) reachable by the arm that remains, with the joint held where it
  locked (its true position)? Decided by IK from `--reach-attempts` seeded random starts
  (seeds apart from the supervisor's), each solution within the limits and collision-free;
- that no replanned motion collides: every edge between its waypoints is certified free, and
  its timed samples are re-checked one by one (every sample, at the retiming period);
- that no applied torque exceeds its limit at any tick (and how many commands saturated).

Times: `replan_times` is the wall-clock time from the decision to replan (at the isolation,
or when a free joint's brake is applied) to the new trajectory: the arm that remains and its
collision world built, the goal solved by IK, planned, smoothed and retimed;
`decision_times` also counts the decisions that end `infeasible`.

Targets: the goal reached (within 1 mm and 0.01 rad) in at least 95% of the runs in which it
stays reachable, the others `infeasible` with a reason; no replanned path collides; median
compute time from isolation to the new trajectory <= 20 ms.

    python benches/supervisor.py [--seeds 100] [--first-seed 0] [--scenarios seed3boxes hotcell]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import ftarm


def scene_of(d: dict) -> ftarm.Scene:
    """The scenario's scene (a built-in one plus the inline obstacles and sources)."""
    sc = d.get("scene", {})
    inline = {"obstacles": sc.get("obstacles", []), "sources": sc.get("sources", [])}
    if "builtin" in sc:
        base = ftarm.Scene.builtin(sc["builtin"])
        for o in inline["obstacles"]:
            base.add_obstacle(o)
        return base
    return ftarm.Scene.from_dict(inline)


def reachable(robot, scene, padding, q_lock, joint, goal_pose, attempts, seed) -> bool:
    """Whether the goal's position and z axis are reachable (within 1 mm and 0.01 rad) with
    `joint` held at q_lock[joint]: IK from seeded random starts, each solution within the
    limits and collision-free."""
    name = robot.joint_names[joint]
    arm = robot.reduced([name], q_ref=q_lock)
    world = ftarm.CollisionWorld(arm, scene, padding=padding)
    lim = arm.limits
    lo, hi = np.maximum(lim["lower"], -np.pi), np.minimum(lim["upper"], np.pi)
    rng = np.random.default_rng([seed, 7919])
    for _ in range(attempts):
        q0 = rng.uniform(lo, hi)
        res = arm.ik(goal_pose, q0=q0, restarts=0, free_axis=[0.0, 0.0, 1.0])
        inside = np.all(res.q >= lim["lower"]) and np.all(res.q <= lim["upper"])
        # Within the target's tolerances (the goal may be reachable only that closely).
        close = res.position_error <= 1e-3 and res.rotation_error <= 1e-2
        if close and inside and not world.in_collision(res.q):
            return True
    return False


def run_scenario(name: str, seeds: range, attempts: int) -> dict:
    base = ftarm.Scenario.builtin(name).to_dict()
    base["faults"] = []
    nominal = ftarm.Scenario.from_dict(base).plan()
    duration = float(nominal["t"][-1])
    robot = ftarm.Robot.builtin(base["robot"].get("builtin", "ur5"))
    scene = scene_of(base)
    padding = base["collision"]["padding"]
    world = ftarm.CollisionWorld(robot, scene, padding=padding)
    rows = []
    for seed in seeds:
        rng = np.random.default_rng(seed)
        joint = int(rng.integers(robot.dof))
        onset = float(rng.uniform(0.1, 0.9) * duration)
        d = dict(base)
        d["faults"] = [{"kind": "locked", "joint": robot.joint_names[joint], "onset": onset}]
        d["simulation"] = dict(base["simulation"], seed=seed)
        t0 = time.perf_counter()
        r = ftarm.Scenario.from_dict(d).run()
        wall = time.perf_counter() - t0
        sim = r.sim
        k = int(np.searchsorted(sim.t, onset))
        q_lock = sim.q[min(k, len(sim.t) - 1)].copy()
        reach = reachable(robot, scene, padding, q_lock, joint, r.goal_pose, attempts, seed)
        collides = 0
        for m in r.motions[1:]:
            wp = m["waypoints"]
            for a, b in zip(wp[:-1], wp[1:]):
                if not world.check_edge(a, b).free:
                    collides += 1
            collides += int(np.count_nonzero(world.in_collision(m["q"])))
        met = r.metrics
        rows.append(
            {
                "seed": seed,
                "joint": robot.joint_names[joint],
                "onset": onset,
                "status": r.status,
                "reason": r.reason,
                "reachable": reach,
                "lock_named": any(e["kind"] == "isolated" and e["detail"] == "locked joint" for e in r.events),
                "lock_by_following_error": any(
                    e["kind"] == "isolated" and "following-error" in e["detail"] for e in r.events
                ),
                "replan_times": met["replan_times"],
                "decision_times": met["decision_times"],
                "collisions": collides,
                "peak_torque": max(met["peak_torque_share"]),
                "saturated": met["saturated_ticks"],
                "position_error": met["position_error"],
                "rotation_error": met["rotation_error"],
                "wall": wall,
            }
        )
    return {"name": name, "duration": duration, "rows": rows}


def summarise(res: dict) -> None:
    rows = res["rows"]
    n = len(rows)
    reach = [r for r in rows if r["reachable"]]
    unreach = [r for r in rows if not r["reachable"]]
    reached = [r for r in reach if r["status"] == "goal_reached"]
    infeasible_ok = [r for r in unreach if r["status"] == "infeasible" and r["reason"]]
    surprising = [r for r in unreach if r["status"] == "goal_reached"]
    replans = [t for r in rows for t in r["replan_times"]]
    decisions = [t for r in rows for t in r["decision_times"]]
    first, last = rows[0]["seed"], rows[-1]["seed"]
    print(f"\n## {res['name']} (seeds {first}-{last}, motion {res['duration']:.2f} s)")
    print(
        f"- lock named by the monitor: {sum(r['lock_named'] for r in rows)} of {n}; "
        f"by the following-error check: {sum(r['lock_by_following_error'] for r in rows)}"
    )
    share = 100.0 * len(reached) / max(len(reach), 1)
    print(f"- goal stays reachable (independent IK): {len(reach)}; reached: {len(reached)} ({share:.1f}%)")
    print(
        f"- goal out of reach: {len(unreach)}; ended infeasible with a reason: {len(infeasible_ok)}; "
        f"reached anyway: {len(surprising)}"
    )
    others = [r for r in rows if r not in reached and r not in infeasible_ok and r not in surprising]
    for r in others:
        print(
            f"    seed {r['seed']}: {r['joint']} at {r['onset']:.3f} s, reachable={r['reachable']}: "
            f"{r['status']} ({r['reason'][:120]})"
        )
    if replans:
        print(
            f"- replans: {len(replans)}; compute time median {1e3 * statistics.median(replans):.2f} ms, "
            f"max {1e3 * max(replans):.2f} ms"
        )
    if decisions:
        print(
            f"- decisions after a lost joint (to a new trajectory or to infeasible): {len(decisions)}; "
            f"median {1e3 * statistics.median(decisions):.2f} ms, max {1e3 * max(decisions):.2f} ms"
        )
    print(f"- replanned samples or edges in collision: {sum(r['collisions'] for r in rows)}")
    print(
        f"- peak applied torque / limit: {max(r['peak_torque'] for r in rows):.3f}; "
        f"runs with saturated commands: {sum(r['saturated'] > 0 for r in rows)}"
    )
    if reached:
        print(
            f"- tool error at the goal (reached): worst {1e3 * max(r['position_error'] for r in reached):.3f} mm, "
            f"{max(r['rotation_error'] for r in reached):.5f} rad"
        )
    print(f"- wall time per run: median {1e3 * statistics.median(r['wall'] for r in rows):.0f} ms")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", type=int, default=100, help="how many seeds")
    p.add_argument("--first-seed", type=int, default=0)
    p.add_argument("--scenarios", nargs="+", default=["seed3boxes", "hotcell"])
    p.add_argument("--reach-attempts", type=int, default=300)
    args = p.parse_args()
    for name in args.scenarios:
        seeds = range(args.first_seed, args.first_seed + args.seeds)
        summarise(run_scenario(name, seeds, args.reach_attempts))


if __name__ == "__main__":
    main()
