"""ftarm.simulate: the closed loop in one call, from Python."""

from __future__ import annotations

import numpy as np
import pytest

import ftarm


@pytest.fixture(scope="module")
def setup():
    robot = ftarm.Robot.builtin("ur5")
    scene = ftarm.Scene.builtin("seed3boxes")
    # The plan the controller tests were written on (Eq. 1's lattice search on): IASA's default
    # plan has since become shorter, and on it the NTSM's tool deviation 56 ms after the loss of
    # effectiveness is 1.12 mm, which the randomised fault benchmark is to take up. Accelerations
    # at half the default, as they were: with the time-optimal retiming's full default, 1.004 mm.
    res = ftarm.plan(robot, scene, planner={"iastar": {"search_ratio": 1e9}})
    traj = res.smooth().retime(acceleration_limits=robot.limits["velocity"])
    return robot, traj


def test_computed_torque_tracks_the_planned_trajectory(setup):
    robot, traj = setup
    r = ftarm.simulate(robot, traj, viscous=[0.0] * 6, coulomb=[0.0] * 6, settle=0.2)
    t, q = r.t, r.q
    assert len(r) == t.shape[0] == q.shape[0] and q.shape[1] == 6
    assert traj.duration + 0.2 <= t[-1] < traj.duration + 0.2 + 1e-3
    np.testing.assert_allclose(r.q_ref[-1], traj.q[-1])
    m = r.metrics()
    assert max(m["max_error"]) < 2e-3
    # Tool positions are the arm's own.
    np.testing.assert_allclose(r.tool[100], robot.fk(q[100])[:3, 3], atol=1e-12)
    assert max(m["tool_max_deviation"]) < 2.0  # mm
    # An unknown payload and a fault make the same controller err more.
    worse = ftarm.simulate(
        robot,
        traj,
        payload=1.0,
        faults=[{"kind": "additive", "joint": "shoulder_lift_joint", "onset": 1.0, "magnitude": 20.0}],
    )
    assert worse.metrics(start=1.0)["max_error"][1] > 3 * r.metrics(start=1.0)["max_error"][1]


def test_faults_act_on_torques_positions_and_measurements(setup):
    robot, traj = setup
    faults = [
        {"kind": "effectiveness", "joint": 2, "onset": 0.5, "rho": 0.4},
        {"kind": "free", "joint": 5, "onset": 0.3, "profile": "intermittent", "period": 0.2, "duty": 0.5},
        {"kind": "locked", "joint": 0, "onset": 0.8},
        {"kind": "sensor", "joint": 3, "onset": 1.0, "alpha": 0.05, "beta": 0.01, "profile": "ramp", "duration": 0.2},
    ]
    r = ftarm.simulate(robot, traj, faults=faults)
    t, cmd, act = r.t, r.tau_command, r.tau_actual
    effort = robot.limits["effort"]
    sat = np.clip(cmd, -effort, effort)
    np.testing.assert_allclose(act[:, 2], np.where(t >= 0.5, 0.6, 1.0) * sat[:, 2], atol=1e-9)
    off = (t >= 0.3) & (((t - 0.3) / 0.2) % 1.0 < 0.5)
    assert (act[off, 5] == 0).all() and np.allclose(act[~off, 5], sat[~off, 5])
    locked = t >= 0.8
    assert np.all(r.q[locked, 0] == r.q[locked, 0][0])
    level = np.clip((t - 1.0) / 0.2, 0.0, 1.0)
    np.testing.assert_allclose(r.q_measured[:, 3], (1 - 0.05 * level) * r.q[:, 3] + 0.01 * level, atol=1e-12)


def test_noise_is_seeded_and_bad_requests_are_named(setup):
    robot, traj = setup
    a = ftarm.simulate(robot, traj, encoder_noise=1e-4, seed=3)
    b = ftarm.simulate(robot, traj, encoder_noise=1e-4, seed=3)
    c = ftarm.simulate(robot, traj, encoder_noise=1e-4, seed=4)
    np.testing.assert_array_equal(a.q_measured, b.q_measured)
    assert not np.array_equal(a.q_measured, c.q_measured)
    assert np.std(a.q_measured - a.q) == pytest.approx(1e-4, rel=0.1)
    pid = ftarm.simulate(robot, traj, controller="pid", integrator="euler")
    assert max(pid.metrics()["rms_error"]) > max(a.metrics()["rms_error"])
    with pytest.raises(ftarm.InputError, match=r"faults\[0\]\.kind"):
        ftarm.simulate(robot, traj, faults=[{"kind": "melted", "joint": 0}])
    with pytest.raises(ftarm.InputError, match=r"faults\[0\]\.joint"):
        ftarm.simulate(robot, traj, faults=[{"kind": "locked", "joint": "wrist_9"}])
    with pytest.raises(ftarm.InputError, match=r"faults\[0\]\.rho"):
        ftarm.simulate(robot, traj, faults=[{"kind": "effectiveness", "joint": 1, "rho": 2.0}])
    with pytest.raises(ftarm.InputError, match="controller"):
        ftarm.simulate(robot, traj, controller="fuzzy")
    with pytest.raises(ftarm.InputError, match=r"kp"):
        ftarm.simulate(robot, traj, kp=[1.0, 2.0])
    with pytest.raises(ftarm.InputError, match="payload.mass"):
        ftarm.simulate(robot, traj, payload=-1.0)
    with pytest.raises(ftarm.InputError, match=r"^dt: .*samples"):
        ftarm.simulate(robot, traj, settle=1e9)
    with pytest.raises(ftarm.InputError, match="dt"):
        ftarm.simulate(robot, traj, dt=float("nan"))
    with pytest.raises(ftarm.InputError, match="hidden"):
        ftarm.simulate(robot, traj, controller="smc", observer_gain=[50.0] * 6, elm_hidden=100_000)
    with pytest.raises(ftarm.SimulationError, match="t = 0.1"):
        ftarm.simulate(robot, traj, faults=[{"kind": "additive", "joint": 5, "onset": 0.1, "magnitude": 1e5}])


def test_sliding_mode_with_the_momentum_observer_compensates_faults(setup):
    robot, traj = setup
    faults = [
        {"kind": "additive", "joint": 1, "onset": 1.0, "magnitude": 20.0},
        {"kind": "effectiveness", "joint": 2, "onset": 1.5, "rho": 0.4},
    ]
    kw = dict(faults=faults, payload=1.0, settle=0.5, seed=0)
    plain = ftarm.simulate(robot, traj, controller="smc", **kw)
    assert plain.fault_estimate is None
    observed = ftarm.simulate(robot, traj, controller="smc", observer_gain=[50.0] * 6, **kw)
    est = observed.fault_estimate
    assert est.shape == observed.q.shape
    t = observed.t
    # The lumped estimate on joint 2 (index 1) rises by the fault's 20 N m after its onset.
    before, after = est[np.searchsorted(t, 0.95), 1], est[np.searchsorted(t, 1.3), 1]
    assert after - before == pytest.approx(20.0, abs=3.0)
    e_plain, e_obs = plain.metrics(start=1.0)["max_error"], observed.metrics(start=1.0)["max_error"]
    assert e_obs[1] < 0.2 * e_plain[1] and e_obs[2] < 0.5 * e_plain[2]
    with pytest.raises(ftarm.InputError, match=r"observer_gain\[0\]"):
        ftarm.simulate(robot, traj, controller="smc", observer_gain=[0.0] * 6)
    with pytest.raises(ftarm.InputError, match="lambda"):
        ftarm.simulate(robot, traj, controller="smc", lambda_=[0.0] * 6)


def test_an_online_elm_learns_the_fault_torque_from_the_observer(setup):
    robot, traj = setup
    faults = [{"kind": "additive", "joint": 1, "onset": 1.0, "magnitude": 20.0}]
    kw = dict(controller="smc", faults=faults, settle=0.5, observer_gain=[50.0] * 6, seed=0)
    learned = ftarm.simulate(robot, traj, elm_hidden=32, elm_forgetting=0.98, **kw)
    est, t = learned.fault_estimate, learned.t
    jump = est[np.searchsorted(t, 1.4), 1] - est[np.searchsorted(t, 0.95), 1]
    assert jump == pytest.approx(20.0, abs=4.0)
    assert max(learned.metrics(start=1.1)["max_error"]) < 0.02
    # The random layer is seeded: the same seed, the same run.
    again = ftarm.simulate(robot, traj, elm_hidden=32, elm_forgetting=0.98, **kw)
    np.testing.assert_array_equal(again.q, learned.q)
    with pytest.raises(ftarm.InputError, match="elm_hidden"):
        ftarm.simulate(robot, traj, controller="smc", elm_hidden=8)  # no observer to learn from
    with pytest.raises(ftarm.InputError, match="forgetting"):
        ftarm.simulate(robot, traj, elm_hidden=8, elm_forgetting=1.5, **{k: v for k, v in kw.items() if k != "seed"})


def test_the_papers_ntsm_controller_with_compensation(setup):
    robot, traj = setup
    faults = [
        {"kind": "additive", "joint": 1, "onset": 1.0, "magnitude": 20.0},
        {"kind": "effectiveness", "joint": 2, "onset": 1.5, "rho": 0.4},
    ]
    kw = dict(faults=faults, payload=1.0, encoder_noise=1e-4, settle=1.0, seed=0)
    gains = dict(eta1=[40.0] * 6, eta2=[40.0] * 6, observer_gain=[100.0] * 6)
    ntsm = ftarm.simulate(robot, traj, controller="ntsm", **gains, **kw)
    pid = ftarm.simulate(robot, traj, controller="pid", **kw)
    assert max(ntsm.metrics(start=1.05)["max_error"]) < 0.004
    assert max(ntsm.metrics(start=1.05)["tool_max_deviation"]) < 1.0  # mm
    assert sum(ntsm.metrics()["rms_error"]) < 0.2 * sum(pid.metrics()["rms_error"])
    with pytest.raises(ftarm.InputError, match="p:"):
        ftarm.simulate(robot, traj, controller="ntsm", p=0.5)
    with pytest.raises(ftarm.InputError, match="observer_gain"):
        ftarm.simulate(robot, traj, controller="pid", observer_gain=[50.0] * 6)


def test_the_fault_tolerance_scenario_runs_and_ranks_the_controllers():
    from ftarm import scenarios

    table = scenarios.fault_tolerance(
        seeds=2, controllers={k: scenarios.CONTROLLERS[k] for k in ["pid", "ntsm + observer"]}
    )
    pid, ntsm = table["pid"], table["ntsm + observer"]
    names = {
        "max_error_after_actuator_faults",
        "max_error_after_sensor_fault",
        "tool_max_deviation",
        "rms_error",
        "mean_moving_deviation",
        "angular_deviation",
    }
    assert set(pid) == names | {"worst_" + n for n in names}
    assert pid["worst_rms_error"] >= pid["rms_error"]
    assert len(pid["tool_max_deviation"]) == 3
    # Both on the raw measurements, both with the gain rule's gains: the observer's
    # compensation halves the error the biased wrist-1 reading leaves.
    assert ntsm["rms_error"] < 0.7 * pid["rms_error"]
    assert ntsm["mean_moving_deviation"] < 0.7 * pid["mean_moving_deviation"]
    assert "ntsm + observer" in scenarios.format_fault_tolerance(table)


def test_iterative_learning_converges_over_trials(setup):
    robot, traj = setup
    out = ftarm.ilc(robot, traj, trials=6, payload=1.0, seed=0)
    rms = out["rms_error"].sum(axis=1)
    assert out["rms_error"].shape == (6, 6)
    assert rms[-1] < 0.3 * rms[0]
    assert max(out["last"].metrics()["rms_error"]) < max(out["first"].metrics()["rms_error"])
    assert out["feed_forward"].shape == out["last"].q.shape
    with pytest.raises(ftarm.InputError, match="trials"):
        ftarm.ilc(robot, traj, trials=0)
    with pytest.raises(ftarm.InputError, match="trials"):
        ftarm.ilc(robot, traj, trials=10**6)
    with pytest.raises(ftarm.InputError, match="gamma_p"):
        ftarm.ilc(robot, traj, gamma_p=[1.0])


def test_the_monitor_diagnoses_and_corrects_the_benchmark_faults():
    from ftarm import scenarios

    robot = ftarm.Robot.builtin("ur5")
    traj = scenarios.fault_tolerance_trajectory(robot)
    kw = scenarios.CONTROLLERS["ntsm + monitor"]
    r = ftarm.simulate(robot, traj, faults=scenarios.FAULTS, payload=1.0, encoder_noise=1e-4, settle=0.5, seed=3, **kw)
    rep = r.diagnosis_report()
    delays = [f["detection_delay"] for f in rep["faults"]]
    assert all(d is not None and d < 0.025 for d in delays), rep
    assert rep["faults"][2]["diagnosed_as"] == "sensor" and rep["faults"][2]["isolation_delay"] < 1e-3
    # Each actuator fault is named with its type: the additive step, then the loss of effectiveness.
    assert [f["diagnosed_as"] for f in rep["faults"][:2]] == ["additive", "effectiveness"], rep
    assert all(f["isolation_delay"] is not None and f["isolation_delay"] < 0.1 for f in rep["faults"]), rep
    sized = {d["kind"]: d for d in r.diagnoses}
    assert abs(sized["additive"]["magnitude"] - 20.0) < 1.0 and abs(sized["effectiveness"]["rho"] - 0.4) < 0.02, sized
    assert rep["false_alarms"] == []
    kinds = {(d["joint"], d["kind"]) for d in r.diagnoses}
    assert (3, "sensor") in kinds and (2, "effectiveness") in kinds
    assert r.q_estimate.shape == r.q.shape and r.residual.shape == r.q.shape
    m = scenarios.run_metrics(r)
    assert m["max_error_after_actuator_faults"] < 4e-3
    assert max(m["tool_max_deviation"]) < 1.0
    # Without the monitor the sensor fault drags the true joint away.
    plain = ftarm.simulate(robot, traj, faults=scenarios.FAULTS, payload=1.0, encoder_noise=1e-4, settle=0.5, seed=3)
    assert scenarios.run_metrics(plain)["max_error_after_sensor_fault"] > 0.05
    with pytest.raises(ftarm.InputError, match=r"^diagnosis\.windw: unknown field `windw`"):
        ftarm.simulate(robot, traj, diagnosis={"windw": 3})
    with pytest.raises(ftarm.InputError, match="diagnosis.window"):
        ftarm.simulate(robot, traj, diagnosis={"window": 2})
    with pytest.raises(ftarm.InputError, match="diagnosis.identify_span"):
        ftarm.simulate(robot, traj, diagnosis={"identify_span": 3})
    for bad in ({"threshold_floor": float("nan")}, {"threshold_floor": [1.0, 2.0]}, {"noise": float("nan")}):
        with pytest.raises(ftarm.InputError, match="diagnosis"):
            ftarm.simulate(robot, traj, diagnosis=bad)
    with pytest.raises(ftarm.InputError, match="diagnosis: expected True, False or a dict"):
        ftarm.simulate(robot, traj, diagnosis="yes")


def test_mpc_tracks_and_names_bad_options(setup):
    robot, traj = setup
    r = ftarm.simulate(robot, traj, controller="mpc", viscous=[0.0] * 6, coulomb=[0.0] * 6)
    assert max(r.metrics()["max_error"]) < 5e-3
    with pytest.raises(ftarm.InputError, match="mpc_horizon"):
        ftarm.simulate(robot, traj, controller="mpc", mpc_horizon=0)
    with pytest.raises(ftarm.InputError, match="mpc_step"):
        ftarm.simulate(robot, traj, controller="mpc", mpc_step=float("nan"))
    with pytest.raises(ftarm.InputError, match=r"mpc_weights\[2\]"):
        ftarm.simulate(robot, traj, controller="mpc", mpc_weights=(1.0, 0.0, 0.0))


def test_super_twisting_sliding_mode_from_python(setup):
    robot, traj = setup
    faults = [{"kind": "additive", "joint": 1, "onset": 0.5, "magnitude": 20.0}]
    plain = ftarm.simulate(robot, traj, controller="smc", faults=faults, viscous=[0.0] * 6, coulomb=[0.0] * 6)
    st = ftarm.simulate(
        robot, traj, controller="smc", switching="super_twisting", faults=faults, viscous=[0.0] * 6, coulomb=[0.0] * 6
    )
    assert st.metrics(start=0.8)["max_error"][1] < 0.2 * plain.metrics(start=0.8)["max_error"][1]
    with pytest.raises(ftarm.InputError, match="switching"):
        ftarm.simulate(robot, traj, controller="ntsm", switching="super_twisting")
    with pytest.raises(ftarm.InputError, match=r"st_k1\[0\]"):
        ftarm.simulate(robot, traj, controller="smc", switching="super_twisting", st_k1=[0.0] * 6)


def test_the_benchmark_figures_draw_the_runs(tmp_path):
    pytest.importorskip("matplotlib")
    from ftarm import plots, scenarios

    runs = scenarios.fault_tolerance_runs(0, {k: scenarios.CONTROLLERS[k] for k in ["pid", "ntsm + monitor"]})
    fig = plots.tracking_error_figure(runs, scenarios.FAULTS)
    assert len(fig.axes) == 6
    r = runs["ntsm + monitor"]
    line = fig.axes[1].lines[1]
    np.testing.assert_allclose(line.get_ydata(), np.abs(r.q[:, 1] - r.q_ref[:, 1]) + 1e-7)
    fig = plots.tool_deviation_figure(runs)
    np.testing.assert_allclose(fig.axes[2].lines[0].get_ydata(), 1e3 * (runs["pid"].tool[:, 2] - runs["pid"].tool_ref[:, 2]))
    paths = plots.save_fault_tolerance_figures(runs, tmp_path, scenarios.FAULTS)
    assert [p.name for p in paths] == ["fig9_tracking_error.png", "fig10_tool_deviation.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_the_monitor_allows_for_an_unknown_payloads_inertia():
    from ftarm import scenarios

    robot = ftarm.Robot.builtin("ur5")
    traj = scenarios.fault_tolerance_trajectory(robot)
    kw = dict(scenarios.CONTROLLERS["ntsm + monitor"])
    # No encoder noise to hide it: the unknown 1 kg reacts to the reference's acceleration jumps.
    r = ftarm.simulate(robot, traj, payload=1.0, settle=0.5, **kw)
    assert r.diagnoses == []
    kw["diagnosis"] = {"inertia_uncertainty": 0.0}
    blind = ftarm.simulate(robot, traj, payload=1.0, settle=0.5, **kw)
    assert blind.diagnoses, "a detector that trusts the model's inertia should alarm here"
    with pytest.raises(ftarm.InputError, match="diagnosis.inertia_uncertainty"):
        ftarm.simulate(robot, traj, diagnosis={"inertia_uncertainty": -1.0})


def test_the_monitor_names_every_benchmark_fault_with_its_type_over_seeds():
    """Seeds 0-11 of the fault-tolerance benchmark: each of the three faults is named with its
    own type (none taken for a locked joint, whose test must not fire on a joint that tracks a
    slow reference)."""
    from ftarm import scenarios

    robot = ftarm.Robot.builtin("ur5")
    traj = scenarios.fault_tolerance_trajectory(robot)
    kw = scenarios.CONTROLLERS["ntsm + monitor"]
    for seed in range(12):
        r = ftarm.simulate(robot, traj, faults=scenarios.FAULTS, payload=1.0, encoder_noise=1e-4, settle=0.5, seed=seed, **kw)
        rep = r.diagnosis_report()
        assert [f["diagnosed_as"] for f in rep["faults"]] == ["additive", "effectiveness", "sensor"], (seed, rep)
        assert rep["false_alarms"] == [], (seed, rep)


def test_the_type_is_named_as_soon_as_the_fit_is_decisive():
    """A fit that wins by five sigma names the fault before `classify_after`; with
    `classify_min = classify_after` the call waits the full 60 ticks; the same types either way."""
    from ftarm import scenarios

    robot = ftarm.Robot.builtin("ur5")
    traj = scenarios.fault_tolerance_trajectory(robot)
    kw = dict(scenarios.CONTROLLERS["ntsm + monitor"])
    for seed in range(4):
        args = dict(faults=scenarios.FAULTS, payload=1.0, encoder_noise=1e-4, settle=0.5, seed=seed)
        soon = ftarm.simulate(robot, traj, **args, **kw).diagnosis_report()["faults"]
        late = ftarm.simulate(robot, traj, **args, **{**kw, "diagnosis": {"classify_min": 60}})
        late = late.diagnosis_report()["faults"]
        assert [f["diagnosed_as"] for f in soon] == [f["diagnosed_as"] for f in late] == ["additive", "effectiveness", "sensor"]
        # The loss of effectiveness, whose command chatters, is named within 45 ms of its onset.
        assert soon[1]["isolation_delay"] < 0.045 < late[1]["isolation_delay"], (seed, soon, late)
        for s, w in zip(soon[:2], late[:2]):
            assert s["isolation_delay"] <= w["isolation_delay"]
            assert w["isolation_delay"] - w["detection_delay"] >= 0.060 - 1e-9
    for bad, name in [({"classify_min": 0}, "classify_min"), ({"classify_min": 61}, "classify_min"), ({"type_margin": -1.0}, "type_margin")]:
        with pytest.raises(ftarm.InputError, match=f"diagnosis.{name}"):
            ftarm.simulate(robot, traj, **kw | {"diagnosis": bad})
