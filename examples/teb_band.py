"""A timed elastic band (Table 1's TEB baseline) on the paper's three boxes: waypoints and their
time intervals optimised together, then its accumulated dose next to a source."""

import numpy as np

import ftarm

robot = ftarm.Robot.builtin("ur5")
scene = ftarm.Scene.builtin("seed3boxes")
world = ftarm.CollisionWorld(robot, scene)

res = ftarm.plan(robot, scene, planner=ftarm.TebOptions(seed=0), world=world)
assert res.success, res.reason
st = res.stats
print(
    f"teb: {st['waypoints']} waypoints, {st['joint_length']:.3f} rad, band duration "
    f"{st['duration']:.2f} s, {st['nodes_expanded']} residual evaluations, "
    f"{st['planning_time'] * 1e3:.0f} ms"
)
speed = np.abs(np.diff(res.path, axis=0)) / np.diff(res.times)[:, None]
print(f"largest share of a joint's velocity limit: {(speed / robot.limits['velocity']).max():.2f}")

# The same band retimed at the control rate, and the dose its tool collects near a source.
hot = ftarm.Scene.builtin("seed3boxes")
hot.add_source([0.45, 0.0, 0.55], dose_rate_at_1m=1.0, name="Cs-137")
traj = res.smooth().retime(velocity_scale=0.5)
dose = traj.accumulated_dose(ftarm.CollisionWorld(robot, hot), hot)
print(f"retimed: {traj!r}; dose at the tool {dose * 1e3:.1f} mSv")
