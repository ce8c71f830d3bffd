"""`ftarm describe`: load an arm (the built-in UR5 unless a URDF is given) and print its
kinematics and dynamics at a pose; with the built-in arm, also plan the paper's three-box scene
(seed3boxes) with the improved A* and plain A* and print the Table 1 figures."""

from __future__ import annotations

import argparse
import numpy as np

from . import CollisionWorld, Robot, Scene, plan


def _fmt(a: np.ndarray) -> str:
    return np.array2string(np.asarray(a), precision=4, suppress_small=True, max_line_width=110)


def describe(robot: Robot, q: np.ndarray, qd: np.ndarray, frame: str | None) -> str:
    frame = frame or robot.default_frame
    lim = robot.limits
    lines = [
        f"robot {robot.name}: {robot.dof} joints, {robot.mass:.3f} kg moving mass",
        "joints: " + ", ".join(robot.joint_names),
        f"limits lower {_fmt(lim['lower'])}",
        f"       upper {_fmt(lim['upper'])}",
        f"q  = {_fmt(q)} rad",
        f"qd = {_fmt(qd)} rad/s",
        f"pose of {frame} (base frame):\n{_fmt(robot.fk(q, frame))}",
        f"Jacobian of {frame} (world-aligned, rows v then w):\n{_fmt(robot.jacobian(q, frame))}",
        f"manipulability: {robot.manipulability(q, frame):.5f}",
        f"M(q):\n{_fmt(robot.mass_matrix(q))}",
        f"C(q, qd):\n{_fmt(robot.coriolis(q, qd))}",
        f"G(q) = {_fmt(robot.gravity(q))} N m",
        f"tau to hold qdd = 0: {_fmt(robot.rnea(q, qd, np.zeros(robot.dof)))} N m",
        f"qdd under zero torque (ABA): {_fmt(robot.aba(q, qd, np.zeros(robot.dof)))} rad/s^2",
    ]
    ik = robot.ik(robot.fk(q, frame), frame=frame, seed=0)
    lines.append(f"IK back to that pose: {ik!r}")
    return "\n".join(lines)


def plan_three_boxes(robot: Robot) -> str:
    scene = Scene.builtin("seed3boxes")
    world = CollisionWorld(robot, scene)
    lines = [f"\nplanning {scene.name}: {len(scene.obstacle_names)} boxes, {world!r}"]
    for planner in ["iastar", "astar"]:
        res = plan(robot, scene, planner=planner, world=world)
        if not res.success:
            lines.append(f"{planner}: no path ({res.reason})")
            continue
        st = res.stats
        lines.append(
            f"{planner:6s}: {st['waypoints']} waypoints, {st['joint_length']:.3f} rad, "
            f"{st['tool_length']:.3f} m of tool travel, {st['nodes_expanded']} expansions, "
            f"{st['planning_time'] * 1e3:.1f} ms"
        )
    return "\n".join(lines)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--urdf", help="URDF file (default: the built-in UR5)")
    p.add_argument("--package-dir", action="append", default=[], help="folder holding ROS packages (repeatable)")
    p.add_argument("--q", type=float, nargs="+", help="joint positions (rad); default a fixed pose")
    p.add_argument("--frame", help="frame to report (default: tool0 or the last frame)")


def run(args: argparse.Namespace) -> int:
    robot = Robot.from_urdf(args.urdf, args.package_dir) if args.urdf else Robot.builtin("ur5")
    if args.q is not None:
        q = np.asarray(args.q, dtype=float)
    else:
        base = np.array([0.3, -1.2, 1.5, -1.9, -1.57, 0.4])
        q = np.resize(base, robot.dof)
    qd = np.full(robot.dof, 0.2)
    print(describe(robot, q, qd, args.frame))
    if not args.urdf and robot.dof == 6:
        print(plan_three_boxes(robot))
    return 0
