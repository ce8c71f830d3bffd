"""The gain rule every row of the fault-tolerance benchmark takes its gains by: one time-scale
factor, each gain scaled by the power of s its units call for, the best scale kept."""

from __future__ import annotations

import numpy as np
import pytest

import ftarm
from ftarm import gain_rule


def test_each_gain_scales_with_the_power_its_units_call_for():
    s = 3.0
    ct = gain_rule.scaled({"controller": "ct"}, s)
    np.testing.assert_allclose(ct["kp"], [400.0 * 9] * 6)
    np.testing.assert_allclose(ct["kd"], [40.0 * 3] * 6)
    pid = gain_rule.scaled({"controller": "pid", "kp": [100.0, 200, 300, 400, 500, 600]}, s)
    np.testing.assert_allclose(pid["kp"], np.array([100.0, 200, 300, 400, 500, 600]) * 9)
    np.testing.assert_allclose(pid["ki"], [50.0 * 27] * 6)
    mpc = gain_rule.scaled({"controller": "mpc"}, 2.0)
    assert mpc["mpc_weights"] == [1.0, 0.0, pytest.approx(6.25e-6 / 16)]
    ntsm = gain_rule.scaled({"controller": "ntsm", "eta1": [60.0] * 6, "k": [20.0] * 6, "observer_gain": [100.0] * 6}, s)
    np.testing.assert_allclose(ntsm["eta1"], [180.0] * 6)
    np.testing.assert_allclose(ntsm["eta2"], [30.0] * 6)  # the default 10, scaled
    np.testing.assert_allclose(ntsm["k"], [60.0] * 6)
    np.testing.assert_allclose(ntsm["observer_gain"], [300.0] * 6)
    assert "phi" not in ntsm and "p" not in ntsm
    st = gain_rule.scaled({"controller": "smc", "switching": "super_twisting"}, s)
    np.testing.assert_allclose(st["st_k1"], [60.0] * 6)
    np.testing.assert_allclose(st["st_k2"], [3600.0] * 6)
    # The scaled row still runs, and s = 1 is the row itself.
    assert gain_rule.scaled({"controller": "ct", "kp": [400.0] * 6}, 1.0)["kp"] == [400.0] * 6
    with pytest.raises(ftarm.InputError, match="row.controller"):
        gain_rule.scaled({"controller": "lqr"}, 1.0)


def test_the_rule_keeps_the_best_scale_that_never_diverged():
    robot = ftarm.Robot.builtin("ur5")
    runs = gain_rule.tuning_runs(robot)[:2]
    assert runs and all(r["seed"] < 10000 for r in runs)
    c = gain_rule.choose({"controller": "ct"}, runs, robot)
    fine = {s: v["median_rms"] for s, v in c["scores"].items() if v["diverged"] == 0}
    assert c["scale"] == min(fine, key=fine.get)
    # Computed torque's error falls as its bandwidth rises from the slowest scale.
    assert c["scores"][0.25]["median_rms"] > 10 * c["scores"][c["scale"]]["median_rms"]
    np.testing.assert_allclose(c["row"]["kp"], [400.0 * c["scale"] ** 2] * 6)
