"""The retiming is time-optimal: the same path and limits give toppra's (TOPP-RA's) duration."""

from __future__ import annotations

import numpy as np
import pytest

import ftarm
from .conftest import require


@pytest.mark.parametrize("scene_name,velocity_scale", [("seed3boxes", 0.5), ("indoor_table", 1.0)])
def test_the_retimed_duration_is_toppras(scene_name, velocity_scale):
    require("toppra")
    import toppra
    import toppra.algorithm
    import toppra.constraint

    robot = ftarm.Robot.builtin("ur5")
    sm = ftarm.plan(robot, ftarm.Scene.builtin(scene_name)).smooth()
    v = velocity_scale * np.asarray(robot.limits["velocity"])
    a = np.array([5.0, 4.0, 6.0, 8.0, 8.0, 9.0])  # unequal, so each joint's own limit matters
    ours = sm.retime(velocity_scale=velocity_scale, acceleration_limits=list(a), dt=1e-3)
    # The same geometric path: ftarm's samples by joint-space arc length, a cubic spline
    # through them, the same grid spacing as ftarm's profile (0.002 rad).
    q = sm.sample(0.002)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(q, axis=0), axis=1))])
    keep = np.concatenate([[True], np.diff(s) > 1e-12])
    path = toppra.SplineInterpolator(s[keep], q[keep])
    cons = [
        toppra.constraint.JointVelocityConstraint(np.vstack([-v, v]).T),
        toppra.constraint.JointAccelerationConstraint(np.vstack([-a, a]).T),
    ]
    grid = np.linspace(0.0, s[-1], int(np.ceil(s[-1] / 0.002)) + 1)
    theirs = toppra.algorithm.TOPPRA(cons, path, gridpoints=grid, parametrizer="ParametrizeConstAccel").compute_trajectory(0.0, 0.0)
    assert theirs is not None
    # Within 1% either way: slower is not time-optimal (half of each limit, as before, is
    # 14-37% slower), faster would break a limit.
    assert ours.duration == pytest.approx(theirs.duration, rel=0.01)
    # And within the limits (each step's accelerations bounded at both of its ends).
    assert np.all(np.abs(ours.qd) <= v * (1 + 1e-6))
    assert np.all(np.abs(ours.qdd) <= a * (1 + 1e-6))
