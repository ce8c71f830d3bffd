"""Inverse kinematics: reach a tool pose (and a tool position only) with damped least squares,
within the joint limits, from a seed that makes the result reproducible."""

import numpy as np

import ftarm

robot = ftarm.Robot.builtin("ur5")
target = robot.fk(np.array([0.4, -1.0, 1.2, -1.6, -1.4, 0.3]))
res = robot.ik(target, seed=7)
print(res)
print("reached:\n", robot.fk(res.q).round(6))
res = robot.ik(np.array([0.4, 0.2, 0.3]), position_only=True, seed=7)
print("position-only:", res, "->", robot.fk(res.q)[:3, 3].round(6))
