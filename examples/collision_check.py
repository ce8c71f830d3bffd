"""The paper's three-box scene: collision queries and certified edge checks on the UR5."""

import numpy as np

import ftarm

robot = ftarm.Robot.builtin("ur5")
scene = ftarm.Scene.builtin("seed3boxes")
world = ftarm.CollisionWorld(robot, scene)
start, goal = np.array(scene.start), np.array(scene.goal)
print(world)

assert not world.in_collision(start) and not world.in_collision(goal)
distance, pair = world.clearance(start)
print(f"start and goal are free; closest pair at the start: {pair}, {distance * 1000:.1f} mm")

edge = world.check_edge(start, goal)
assert not edge.free
print(f"the straight start-goal line hits {edge.pair} at s = {edge.s:.3f}")

# A batch: which of 10,000 random configurations collide (in parallel, without the GIL).
Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (10_000, 6))
print(f"{world.in_collision(Q).mean():.1%} of random configurations collide")
