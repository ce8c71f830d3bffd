"""Batches: pass (N, dof) arrays and ftarm evaluates every row in parallel (rayon) with the GIL
released; row k of the result depends only on row k of the inputs."""

import time

import numpy as np

import ftarm

robot = ftarm.Robot.builtin("ur5")
rng = np.random.default_rng(0)
n = 100_000
q, qd, qdd = (rng.uniform(-2, 2, (n, robot.dof)) for _ in range(3))
t0 = time.perf_counter()
tau = robot.rnea(q, qd, qdd)
t1 = time.perf_counter()
print(f"RNEA on {n} states: {tau.shape}, {1e9 * (t1 - t0) / n:.0f} ns per state")
M = robot.mass_matrix(q[:1000])
print("1000 mass matrices:", M.shape, "all symmetric:", np.allclose(M, M.transpose(0, 2, 1)))
