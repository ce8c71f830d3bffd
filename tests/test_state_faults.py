"""State-dependent faults (gear, friction), repeated tasks (round trips) and the ELM benchmark
built on them: the torques are the stated functions of the joint's state, a round trip is
the way out reversed in time, and the benchmark's records hold what its definitions say."""

from __future__ import annotations

import numpy as np
import pytest

import ftarm
from ftarm import state_faults as sf


@pytest.fixture(scope="module")
def leg():
    robot = ftarm.Robot.builtin("ur5")
    res = ftarm.plan(robot, ftarm.Scene.builtin("seed3boxes"))
    return robot, res.smooth().retime(velocity_scale=0.3)


def test_a_round_trip_is_the_way_out_reversed_in_time(leg):
    _, tr = leg
    r = tr.round_trips(3)
    n = len(tr)
    assert len(r) == 1 + 3 * 2 * (n - 1)
    assert r.duration == pytest.approx(6 * tr.duration, abs=1e-12)
    assert np.all(np.diff(r.t) > 0)
    # The first leg is the trajectory; the second is it backwards, speeds negated.
    np.testing.assert_array_equal(r.q[:n], tr.q)
    np.testing.assert_allclose(r.q[n - 1 : 2 * n - 1], tr.q[::-1])
    np.testing.assert_allclose(r.qd[n - 1 : 2 * n - 1], -tr.qd[::-1], atol=1e-15)
    np.testing.assert_allclose(r.qdd[n - 1 : 2 * n - 1], tr.qdd[::-1])
    np.testing.assert_array_equal(r.q[-1], tr.q[0])
    for bad in (0, -1):
        with pytest.raises(ftarm.InputError, match="cycles"):
            tr.round_trips(bad)


def test_gear_and_friction_torques_follow_the_joints_state(leg):
    robot, tr = leg
    faults = [
        {"kind": "gear", "joint": 1, "onset": 0.2, "amplitude": 6.0, "pitch": 0.25, "phase": 1.0},
        {"kind": "friction", "joint": 2, "onset": 0.0, "viscous": 10.0, "coulomb": 2.0},
    ]
    r = ftarm.simulate(robot, tr, "ct", faults=faults, seed=0)
    effort = robot.limits["effort"]
    sent = np.clip(r.tau_command, -effort, effort)
    added = r.tau_actual - sent
    on = r.t >= 0.2
    gear = 6.0 * np.sin(2 * np.pi * r.q[:, 1] / 0.25 + 1.0)
    np.testing.assert_allclose(added[on, 1], gear[on], atol=1e-9)
    np.testing.assert_allclose(added[~on, 1], 0.0, atol=1e-9)
    friction = -(10.0 * r.qd[:, 2] + 2.0 * np.tanh(r.qd[:, 2] / 1e-3))
    np.testing.assert_allclose(added[:, 2], friction, atol=1e-9)
    # The gear torque changes sign as the joint turns through its pitch.
    assert added[on, 1].max() > 5.0 and added[on, 1].min() < -5.0
    for fault, name in [
        ({"kind": "gear", "joint": 1, "amplitude": 1.0}, "pitch"),
        ({"kind": "gear", "joint": 1, "amplitude": 1.0, "pitch": -0.5}, "pitch"),
        ({"kind": "friction", "joint": 1, "viscous": -2.0}, "viscous"),
        ({"kind": "friction", "joint": 1, "magnitude": 2.0}, "magnitude"),
    ]:
        with pytest.raises(ftarm.InputError, match=name):
            ftarm.simulate(robot, tr, "ct", faults=[fault])


def test_a_repeated_task_scenario_ends_where_it_began():
    o = ftarm.FaultDrawOptions(kinds=["gear", "friction"], faults=[1, 1], cycles=3, onset=[0.0, 0.05])
    s = ftarm.Scenario.random_faults(7, o)  # a tuning seed
    d = s.to_dict()
    assert d["task"]["cycles"] == 3
    assert d["faults"][0]["kind"] in ("gear", "friction")
    leg = s.plan()["t"][-1]
    r = s.run()
    assert r.status == "goal_reached", r.reason
    ref = r.motions[0]
    assert ref["t"][-1] == pytest.approx(6 * leg)
    np.testing.assert_allclose(ref["q"][-1], d["task"]["start"], atol=1e-12)
    # The fault begins within the first leg.
    assert d["faults"][0]["onset"] <= 0.05 * 6 * leg + 1e-9
    back = ftarm.Scenario.from_toml(s.to_toml())
    assert back.to_dict()["task"]["cycles"] == 3
    with pytest.raises(ftarm.InputError, match="task.cycles"):
        ftarm.Scenario.from_dict({**d, "task": {**d["task"], "cycles": 0}}).run()


def test_the_elm_benchmark_records_what_its_definitions_say():
    rec = sf.run(2, 3)  # tuning seeds
    for r in rec:
        assert r["fault"]["kind"] in ("gear", "friction")
        for way in ("fault_free", "monitor", "learner"):
            assert r[way] is None or 0.0 < r[way] < 0.1
        # The fault-free run has no fault to add error.
        assert r["fault_free"] <= 1.05 * r["monitor"]
    s = sf.summary(rec)
    assert s["runs"] == 2 and s["all"]["runs"] + s["left_out"] == 2
    text = sf.format_summary(s)
    assert "ratio" in text and "all" in text
    with pytest.raises(ftarm.InputError, match="options.cycles"):
        sf.run_seed(3, options={"cycles": 2})
    with pytest.raises(ftarm.InputError, match="seeds"):
        sf.run(0, 3)


def test_reproduce_writes_the_elm_benchmark(tmp_path):
    import csv

    from ftarm import reproduce

    # Seeds 4 and 5 (tuning seeds) draw a friction and a gear fault: their rows' columns differ.
    paths = reproduce.reproduce("state_faults", tmp_path, seeds=2, first_seed=4)
    assert "Seeds 4-5" in (tmp_path / "state_faults.md").read_text()
    with (tmp_path / "state_faults.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [int(r["seed"]) for r in rows] == [4, 5]
    assert [r["fault_kind"] for r in rows] == ["friction", "gear"]
    assert rows[0]["fault_viscous"] and not rows[0]["fault_pitch"] and rows[1]["fault_pitch"]
    assert all(float(r["monitor"]) > 0 for r in rows)
    assert tmp_path / "report.html" in paths
