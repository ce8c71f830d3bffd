"""The paper's three-box scene: collision queries and certified edge checks on the UR5."""

import numpy as np

import ftarm

robot = ftarm.Robot.builtin("ur5")
scene = ftarm.Scene.builtin("seed3boxes")
world = ftarm.CollisionWorld(robot, scene)
start, goal = np.array(scene.start), np.array(scene.goal)

print(world)
print("start in collision:", world.in_collision(start), "clearance:", world.clearance(start))
edge = world.check_edge(start, goal)
print("straight start-goal line:", edge)
print("sampled at 0.05 rad:", world.check_edge(start, goal, mode="sampled", resolution=0.05))

# A batch: which of 10,000 random configurations collide (in parallel, without the GIL).
Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (10_000, 6))
print(f"{world.in_collision(Q).mean():.1%} of random configurations collide")
