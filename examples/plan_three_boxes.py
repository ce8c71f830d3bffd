"""Plan the UR5 around the paper's three boxes with the improved A* (Eq. 1) and plain A*."""

import numpy as np

import ftarm

robot = ftarm.Robot.builtin("ur5")
scene = ftarm.Scene.builtin("seed3boxes")
world = ftarm.CollisionWorld(robot, scene)

for planner in [ftarm.IastarOptions(), ftarm.AstarOptions()]:
    res = ftarm.plan(robot, scene, planner=planner, world=world)
    assert res.success, res.reason
    st = res.stats
    print(
        f"{res.planner:7s} {st['waypoints']:3d} waypoints  {st['joint_length']:.3f} rad  "
        f"{st['tool_length']:.3f} m of tool travel  {st['nodes_expanded']} expansions  "
        f"{st['planning_time'] * 1e3:.1f} ms"
    )

# Independent re-check of the improved A* path at 0.005 rad.
path = ftarm.plan(robot, scene, world=world).path
dense = np.vstack([a + s * (b - a) for a, b in zip(path[:-1], path[1:]) for s in np.linspace(0, 1, 400)])
assert not world.in_collision(dense).any()
print(f"re-checked {len(dense)} configurations along the path: all free")

# Smooth with certified Bezier blends (Eqs. 2-4), then time-parameterise at 1 kHz.
smoothed = ftarm.plan(robot, scene, world=world).smooth()
traj = smoothed.retime(velocity_scale=0.5)
print(f"smoothed: {smoothed.stats['blends']} blends, {smoothed.stats['length']:.3f} rad; {traj!r}")
assert not world.in_collision(smoothed.sample(0.005)).any()

# With a radiation source near the boxes, weight c (the dose) in Eq. 1.
scene.add_source([0.45, 0.0, 0.55], dose_rate_at_1m=1.0, name="Cs-137")
res = ftarm.plan(robot, scene, planner=ftarm.IastarOptions(weights=(0.3, 0.0, 0.7), inflation=10.0), world=world)
assert res.success, res.reason
print(f"dose-aware: {res.stats['waypoints']} waypoints, {res.stats['joint_length']:.3f} rad")
