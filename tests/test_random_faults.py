"""The randomised fault benchmark: the generator's runs hold its stated ranges over many seeds,
the same seed gives the same run, bad options are errors naming the field, and the scoring
gives the fixed benchmark's known figures."""

from __future__ import annotations

import numpy as np
import pytest

import ftarm
from ftarm import random_faults as rf
from ftarm import scenarios

SEEDS = range(40)  # tuning seeds (below 10,000): none of the reported figures comes from them


@pytest.fixture(scope="module")
def drawn():
    return [(seed, ftarm.Scenario.random_faults(seed)) for seed in SEEDS]


def test_every_run_holds_the_stated_ranges(drawn):
    o = ftarm.FaultDrawOptions()
    robot = ftarm.Robot.builtin("ur5")
    effort = robot.limits["effort"]
    kinds = set()
    for seed, s in drawn:
        d = s.to_dict()
        assert d["scene"]["builtin"] in o.scenes
        assert o.velocity_scale[0] <= d["retiming"]["velocity_scale"] <= o.velocity_scale[1]
        assert o.payload[0] <= d["simulation"]["payload"] <= o.payload[1]
        start, goal = np.array(d["task"]["start"]), np.array(d["task"]["goal"])
        assert np.linalg.norm(goal - start) >= o.min_travel
        assert np.all(np.abs(start) <= np.pi) and np.all(np.abs(goal) <= np.pi)
        duration = s.plan()["t"][-1]
        faults = d["faults"]
        assert o.faults[0] <= len(faults) <= o.faults[1], seed
        joints = [f["joint"] for f in faults]
        assert len(set(joints)) == len(joints), f"seed {seed}: two faults on one joint"
        onsets = [f["onset"] for f in faults]
        assert onsets == sorted(onsets)
        assert all(b - a >= o.separation for a, b in zip(onsets, onsets[1:])), seed
        for f in faults:
            kinds.add(rf.drawn_kind(f))
            assert o.onset[0] * duration <= f["onset"] <= o.onset[1] * duration, (seed, f)
            share = effort[robot.joint_names.index(f["joint"])] / effort.max()
            if f["kind"] == "additive":
                assert o.additive[0] * share - 1e-9 <= abs(f["magnitude"]) <= o.additive[1] * share + 1e-9, (seed, f)
            if f.get("profile") == "ramp":
                assert o.ramp_duration[0] <= f["duration"] <= o.ramp_duration[1]
            if f.get("profile") == "intermittent":
                assert o.intermittent_period[0] <= f["period"] <= o.intermittent_period[1]
                assert o.intermittent_duty[0] <= f["duty"] <= o.intermittent_duty[1]
            if f["kind"] == "effectiveness":
                assert o.rho[0] <= f["rho"] <= o.rho[1]
            if f["kind"] == "sensor":
                assert (f.get("alpha") is None) != (f.get("beta") is None), f
                if f.get("beta") is not None:
                    assert o.sensor_offset[0] <= abs(f["beta"]) <= o.sensor_offset[1]
                else:
                    assert o.sensor_gain[0] <= f["alpha"] <= o.sensor_gain[1]
    # Every kind the generator models turns up in 40 runs of up to three faults.
    assert kinds == set(o.kinds), kinds


def test_the_same_seed_gives_the_same_run_and_the_run_is_a_plain_scenario(drawn):
    seed, s = drawn[5]
    again = ftarm.Scenario.random_faults(seed)
    assert again.to_toml() == s.to_toml()
    assert ftarm.Scenario.from_toml(s.to_toml()).to_dict() == s.to_dict()
    assert len({s.to_toml() for _, s in drawn}) == len(drawn)


def test_fault_free_runs_are_drawn_the_same_way():
    free = ftarm.Scenario.random_faults(7, ftarm.FaultDrawOptions(faults=[0, 0])).to_dict()
    faulty = ftarm.Scenario.random_faults(7).to_dict()
    assert "faults" not in free or free["faults"] == []
    assert free["task"] == faulty["task"] and free["scene"] == faulty["scene"]


@pytest.mark.parametrize(
    "options, field",
    [
        ({"faults": [3, 1]}, "faults"),
        ({"rho": [0.5, 1.5]}, "rho"),
        ({"payload": [-1.0, 1.0]}, "payload"),
        ({"scenes": []}, "scenes"),
        ({"kinds": ["additive_step", "meteor"]}, "kinds"),
        ({"scenes": ["seed3boxes", "nowhere"]}, r"scenes\[1\]"),
        ({"attempts": 10**9}, "attempts"),
        ({"sensor_offset": [0.01, float("nan")]}, "sensor_offset"),
        ({"no_such_option": 1}, "no_such_option"),
    ],
)
def test_bad_options_are_errors_naming_the_field(options, field):
    with pytest.raises(ftarm.ScenarioError, match=field):
        ftarm.Scenario.random_faults(0, options)


def test_bad_seeds_are_refused():
    for seed in (-1, 2**64):
        with pytest.raises(ftarm.InputError, match="seed"):
            ftarm.Scenario.random_faults(seed)


def test_the_scoring_gives_the_fixed_benchmarks_figures():
    # The fixed profile: +20 N m step on shoulder_lift at 1.0 s (detected 13 ms later), 40%
    # effectiveness on the elbow at 1.5 s (16 ms after its onset, where it is visible at
    # once: the elbow holds its load), a sensor fault at 2.0 s (at once); each named right.
    s = ftarm.Scenario.builtin("fault_tolerance")
    r = rf.score_run(0, s, s.run())
    assert [f["kind"] for f in r["faults"]] == ["additive_step", "effectiveness", "sensor_gain"]
    assert all(f["typed"] for f in r["faults"])
    assert [f["visible_onset"] for f in r["faults"]][:1] == [1.0]
    delays = [f["detection_delay"] for f in r["faults"]]
    assert 0.0 <= delays[0] <= 0.020 and delays[1] <= 0.020 and delays[2] <= 0.005, delays
    assert r["false_alarms"] == 0
    assert r["joint_error"] is not None and r["joint_error"] < 0.004
    summary = rf.summary([r])
    assert summary["all"]["faults"] == 3 and summary["all"]["within_20ms"] == 3 and summary["all"]["typed"] == 3
    assert rf.worst_runs([r]) == []


def test_a_fault_after_the_run_ended_is_not_counted_as_missed():
    # The supervisor ends a run at the goal (or when it stops); a fault drawn later never
    # happened: it is counted apart, like one that never shows, not as a detection missed.
    d = ftarm.Scenario.builtin("fault_tolerance").to_dict()
    d["faults"].append({"joint": "wrist_2_joint", "kind": "additive", "magnitude": 5.0, "onset": 500.0})
    d["faults"].append({"joint": "wrist_3_joint", "kind": "additive", "magnitude": 2.0, "onset": 3.0, "profile": "ramp", "duration": 400.0})
    s = ftarm.Scenario.from_dict(d)
    result = s.run()
    assert result.sim.t[-1] < 500.0
    r = rf.score_run(0, s, result)
    assert [f["visible_onset"] for f in r["faults"][3:]] == [None, None]
    summary = rf.summary([r])
    assert summary["never_visible"] == 2 and summary["all"]["faults"] == 3
    assert all("wrist_2" not in why and "wrist_3" not in why for _, why in rf.worst_runs([r]))


def test_a_torque_fault_shows_when_its_averaged_torque_reaches_the_smallest_step():
    # The command chatters by +-10 N m from tick to tick (the controller's answer to encoder
    # noise) about a mean of 0 until 1.2 s, then 20 N m. A 50% loss of effectiveness from 1.0 s
    # takes 10 N m of the mean from 1.2 s on: with the smallest step at 5 N m, it shows once
    # half of the 10 ms average holds it, not at the first chattering tick.
    from types import SimpleNamespace

    t = np.arange(0.0, 2.0, 1e-3)
    command = np.where(np.arange(t.size) % 2 == 0, 10.0, -10.0) + np.where(t >= 1.2 - 1e-9, 20.0, 0.0)
    sim = SimpleNamespace(t=t, tau_command=command[:, None], tau_actual=command[:, None], q=np.zeros((t.size, 1)))
    loe = {"kind": "effectiveness", "rho": 0.5, "onset": 1.0}
    shows = rf.visible_onset(loe, 0, sim, effort=150.0, smallest_step=5.0)
    assert shows is not None and 1.2035 <= shows <= 1.2065, shows
    # A free joint takes the whole command: the chatter's mean (0) never reaches 5 N m.
    quiet = SimpleNamespace(t=t, tau_command=(command - np.where(t >= 1.2 - 1e-9, 20.0, 0.0))[:, None], tau_actual=command[:, None], q=np.zeros((t.size, 1)))
    assert rf.visible_onset({"kind": "free", "onset": 1.0}, 0, quiet, effort=150.0, smallest_step=5.0) is None
    assert rf.visible_onset({"kind": "free", "onset": 1.0}, 0, sim, effort=150.0, smallest_step=5.0) is not None


def test_reproduce_writes_the_summary_and_one_row_per_fault(tmp_path):
    from ftarm import reproduce

    paths = reproduce.reproduce("random_faults", tmp_path, seeds=2, first_seed=3)
    text = (tmp_path / "random_faults.md").read_text()
    assert "Seeds 3-4" in text and "all" in text
    rows = (tmp_path / "random_faults.csv").read_text().splitlines()
    expected = sum(len(ftarm.Scenario.random_faults(s).to_dict()["faults"]) for s in (3, 4))
    assert len(rows) == 1 + expected
    assert tmp_path / "report.html" in paths
    with pytest.raises(ftarm.InputError, match="first_seed"):
        reproduce.reproduce("random_faults", tmp_path, seeds=1, first_seed=-1)


def test_the_monitor_told_the_largest_payload_raises_no_false_alarm_for_it():
    # Fault-free runs carrying 2 kg the controller does not know (tuning seeds 0-9): with the
    # monitor told payload_max = 2 kg (the generator tells it the top of its payload range),
    # at most one run raises an alarm; told nothing, most do (the residual's baseline cannot
    # follow the payload's gravity torque as the arm moves).
    opts = {"faults": [0, 0], "payload": [2.0, 2.0], "velocity_scale": [0.15, 0.15]}
    told, untold = [], []
    for seed in range(10):
        d = ftarm.Scenario.random_faults(seed, opts).to_dict()
        assert d["monitor"]["payload_max"] == 2.0
        told.append(ftarm.Scenario.from_dict(d).run().metrics["false_alarms"])
        d["monitor"]["payload_max"] = 0.0
        untold.append(ftarm.Scenario.from_dict(d).run().metrics["false_alarms"])
    assert sum(n > 0 for n in told) <= 1, told
    assert sum(n > 0 for n in untold) >= 6, untold


def test_the_monitor_weighs_the_payload_it_was_not_told():
    # Fault-free draws (tuning seeds 20-23): the payload the monitor's model carried at the end
    # is the one drawn, to 0.1 kg; with identify_payload off there is none.
    for seed in range(20, 24):
        d = ftarm.Scenario.random_faults(seed, {"faults": [0, 0]}).to_dict()
        sim = ftarm.Scenario.from_dict(d).run().sim
        assert abs(sim.payload_estimate - d["simulation"]["payload"]) < 0.1, (seed, sim.payload_estimate, d["simulation"]["payload"])
        d["monitor"]["identify_payload"] = False
        assert ftarm.Scenario.from_dict(d).run().sim.payload_estimate is None


def test_a_negative_payload_max_is_an_error_naming_it():
    robot = ftarm.Robot.builtin("ur5")
    traj = scenarios.fault_tolerance_trajectory(robot)
    with pytest.raises(ftarm.Error, match="payload_max"):
        ftarm.simulate(robot, traj, controller="ntsm", diagnosis={"payload_max": -1.0})


@pytest.mark.parametrize("value", [0.0, 1.0, 1.5, -0.2, float("nan")])
def test_a_sensor_alpha_max_outside_0_1_is_an_error_naming_it(value):
    robot = ftarm.Robot.builtin("ur5")
    traj = scenarios.fault_tolerance_trajectory(robot)
    with pytest.raises(ftarm.Error, match="sensor_alpha_max"):
        ftarm.simulate(robot, traj, controller="ntsm", diagnosis={"sensor_alpha_max": value})


@pytest.mark.parametrize("value", [-0.01, float("nan"), float("inf")])
def test_a_sensor_alpha_std_below_0_or_not_finite_is_an_error_naming_it(value):
    robot = ftarm.Robot.builtin("ur5")
    traj = scenarios.fault_tolerance_trajectory(robot)
    with pytest.raises(ftarm.Error, match="sensor_alpha_std"):
        ftarm.simulate(robot, traj, controller="ntsm", diagnosis={"sensor_alpha_std": value})


@pytest.mark.parametrize("value", ["yes", 1.5, None])
def test_an_identify_payload_that_is_not_a_bool_is_an_error_naming_it(value):
    robot = ftarm.Robot.builtin("ur5")
    traj = scenarios.fault_tolerance_trajectory(robot)
    with pytest.raises(ftarm.Error, match="identify_payload"):
        ftarm.simulate(robot, traj, controller="ntsm", diagnosis={"identify_payload": value})
    d = ftarm.Scenario.builtin("hotcell").to_dict()
    d["monitor"]["identify_payload"] = value
    with pytest.raises(ftarm.Error, match="monitor.identify_payload"):
        ftarm.Scenario.from_dict(d)


def test_the_monitor_over_many_drawn_runs():
    """Properties of the monitor over the generator's tuning seeds 0-39 rather than one pinned
    seed of the fixed profile: every sensor fault is caught within 2 ms of its onset and named
    a sensor fault; every fault named is on its own joint's class; no fault-free run raises an
    alarm."""
    records = rf.run(40, 0)
    sensors = [f for r in records for f in r["faults"] if f["kind"].startswith("sensor") and f["visible_onset"] is not None]
    assert len(sensors) >= 10
    for f in sensors:
        assert f["detection_delay"] is not None and f["detection_delay"] <= 0.002, f
        assert f["typed"] and f["diagnosed_as"] == "sensor", f
    # Step faults of every kind are mostly caught: a bound well below today's figure, which a
    # monitor that stopped seeing actuator faults would break.
    steps = [f for r in records for f in r["faults"] if f["kind"] in ("additive_step", "additive_intermittent", "free")]
    caught = sum(f["detection_delay"] is not None and f["detection_delay"] <= 0.03 for f in steps)
    assert caught >= 0.7 * len(steps), (caught, len(steps))
    free = rf.run(40, 0, fault_free=True)
    assert sum(r["false_alarms"] for r in free) == 0


@pytest.mark.parametrize("option", ["floor_by_effort", "joint_test"])
def test_the_generators_monitor_turns_on_what_the_default_leaves_off(option):
    # floor_by_effort: the floors scaled by each joint's rating; joint_test: each joint tested
    # along the accelerations its torque causes. Both need the payload the generator's
    # monitor weighs.
    assert ftarm.MonitorOptions().to_dict()[option] is False
    for seed in (0, 10000):
        assert ftarm.Scenario.random_faults(seed).to_dict()["monitor"][option] is True
    for bad in ("yes", 1.5, None):
        with pytest.raises(ftarm.Error, match=option):
            ftarm.MonitorOptions(**{option: bad})


def test_the_generators_monitor_probes_an_alarmed_joint_by_five_noise_deviations():
    # Off by default (it moves the arm); the generator's monitor probes by 5 of its encoder
    # noise's standard deviations.
    assert ftarm.MonitorOptions().to_dict()["probe_excursion"] == 0.0
    for seed in (0, 10000):
        monitor = ftarm.Scenario.random_faults(seed).to_dict()["monitor"]
        assert monitor["probe_excursion"] == pytest.approx(5.0 * monitor["noise"])
    spec = ftarm.Scenario.random_faults(0).to_dict()
    for field, bad in (("probe_excursion", -1e-4), ("probe_excursion", 1.0), ("probe_excursion", float("nan")), ("probe_period", 1e-4), ("probe_period", float("inf"))):
        monitor = dict(spec["monitor"], **{field: bad})
        with pytest.raises(ftarm.Error, match=f"monitor.{field}"):
            ftarm.Scenario.from_dict(dict(spec, monitor=monitor)).run()


def test_monitor_options_replace_the_drawn_ones_on_the_same_runs():
    # Tuning seed 1 with the probe off: the same record as its scenario edited by hand, and
    # not the record with the probe on (its free joint is named 2 ms later).
    off = rf.run(1, 1, monitor={"probe_excursion": 0.0})[0]
    spec = ftarm.Scenario.random_faults(1).to_dict()
    spec["monitor"]["probe_excursion"] = 0.0
    scenario = ftarm.Scenario.from_dict(spec)
    assert off == rf.score_run(1, scenario, scenario.run())
    assert off != rf.run(1, 1)[0]
    with pytest.raises(ftarm.Error, match="monitor.no_such_option"):
        rf.run(1, 1, monitor={"no_such_option": 1})
    with pytest.raises(ftarm.InputError, match="monitor"):
        rf.run(1, 1, monitor=[("probe_excursion", 0.0)])


def test_while_probing_the_alarm_stays_on_the_joint_with_the_most_evidence():
    # Tuning seed 279: the shoulder lift swings free. With the alarm's joint chosen by each
    # tick's test alone, the monitor named it additive and raised three false alarms; chosen
    # by the evidence since the alarm, it names it free and raises none.
    scenario = ftarm.Scenario.random_faults(279)
    record = rf.score_run(279, scenario, scenario.run())
    assert [(f["joint"], f["diagnosed_as"]) for f in record["faults"]] == [("shoulder_lift_joint", "free")]
    assert record["false_alarms"] == 0


def test_the_generators_ntsm_scales_its_reaching_term_by_the_joints_authority():
    # Off by default (the paper's one K for every joint); the generator, whose faults scale
    # with the joints' ratings, turns it on.
    assert ftarm.NtsmOptions().to_dict()["reach_by_authority"] is False
    for seed in (0, 10000):
        assert ftarm.Scenario.random_faults(seed).to_dict()["controller"]["ntsm"]["reach_by_authority"] is True
    with pytest.raises(ftarm.Error, match="reach_by_authority"):
        ftarm.NtsmOptions(reach_by_authority="yes")


def test_the_keyword_form_takes_reach_by_authority_for_the_ntsm_alone():
    robot = ftarm.Robot.builtin("ur5")
    traj = ftarm.plan(robot, ftarm.Scene.builtin("seed3boxes")).smooth().retime(velocity_scale=0.5)
    # A wrist's step: the scaled reaching term gives it back sooner.
    faults = [{"kind": "additive", "joint": 5, "magnitude": 5.6, "onset": 0.5}]
    runs = {
        flag: ftarm.simulate(robot, traj, controller="ntsm", eta1=[60.0] * 6, eta2=[60.0] * 6, k=[20.0] * 6, observer_gain=[100.0] * 6, faults=faults, reach_by_authority=flag, encoder_noise=1e-4, seed=0)
        for flag in (False, True)
    }
    after = {flag: max(r.metrics(start=0.55)["max_error"]) for flag, r in runs.items()}
    assert after[True] < 0.5 * after[False], after
    with pytest.raises(ftarm.InputError, match="reach_by_authority"):
        ftarm.simulate(robot, traj, controller="smc", reach_by_authority=True)


def test_a_run_the_supervisor_ends_infeasible_is_counted_apart_from_the_joint_error():
    # Tuning seed 221: a 75% loss of effectiveness on the shoulder lift leaves it too weak to
    # hold the arm with its 1.9 kg payload; the supervisor replans without it and finds the goal
    # out of reach. The controller was not left a feasible task: no joint error is scored.
    s = ftarm.Scenario.random_faults(221)
    r = rf.score_run(221, s, s.run())
    assert r["status"] == "infeasible"
    assert not any(f["kind"] in ("locked", "free") for f in r["faults"])
    assert all(f["typed"] for f in r["faults"]) and r["infeasible_by_faults"]
    assert r["joint_error"] is None and r["tool_error"] is None
    summary = rf.summary([r])
    assert summary["runs_scored_for_error"] == 0 and summary["infeasible_not_scored"] == 1
    assert "ended infeasible, not scored: 1" in rf.format_summary(summary)
    # Had a fault been named wrong, the name, not the fault, could have made it infeasible.
    wrong = dict(r, faults=[dict(f, typed=False, diagnosed_as="free") for f in r["faults"]], infeasible_by_faults=False)
    assert rf.summary([wrong])["infeasible_not_scored"] == 0
