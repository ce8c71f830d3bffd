"""A joint seizes (radiation damage): lock it where it stopped and keep working with the arm
that remains. The reduced robot has one joint fewer; its dynamics equal the full arm's with
that joint held still."""

import numpy as np

import ftarm

robot = ftarm.Robot.builtin("ur5")
q = np.array([0.2, -1.1, 1.4, -1.8, -1.5, 0.1])
stuck = robot.reduced(["elbow_joint"], q_ref=q)
keep = [i for i, n in enumerate(robot.joint_names) if n != "elbow_joint"]
print(stuck, "joints:", stuck.joint_names)
print("same tool pose:", np.allclose(stuck.fk(q[keep]), robot.fk(q)))
print("M is the full M without the locked row/column:",
      np.allclose(stuck.mass_matrix(q[keep]), robot.mass_matrix(q)[np.ix_(keep, keep)]))
