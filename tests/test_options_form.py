"""`ftarm.plan` and `ftarm.simulate` take options objects (or dicts with the scenario's keys)
and give what the keyword form with the same values gives."""

from __future__ import annotations

import numpy as np
import pytest

import ftarm
from ftarm import scenarios


@pytest.fixture(scope="module")
def paper():
    robot = ftarm.Robot.builtin("ur5")
    scene = ftarm.Scene.builtin("seed3boxes")
    return robot, scene, ftarm.CollisionWorld(robot, scene)


@pytest.mark.parametrize(
    ("options", "keywords"),
    [
        (ftarm.IastarOptions(weights=[1.0, 0.0, 0.0], inflation=2.0), {"planner": "iastar", "weights": (1.0, 0.0, 0.0), "inflation": 2.0}),
        ({"astar": {"resolution": 0.2}}, {"planner": "astar", "resolution": 0.2}),
        (ftarm.IastarWorkspaceOptions(resolution=0.04), {"planner": "iastar", "space": "workspace", "workspace_resolution": 0.04, "max_expansions": 100_000}),
        (ftarm.RrtConnectOptions(seed=3, range=0.3), {"planner": "rrtconnect", "seed": 3, "range": 0.3}),
        (ftarm.SaOptions(seed=2), {"planner": "sa", "seed": 2}),
    ],
)
def test_a_planner_options_object_plans_as_its_keywords_do(paper, options, keywords):
    robot, scene, world = paper
    by_options = ftarm.plan(robot, scene, world=world, planner=options)
    by_keywords = ftarm.plan(robot, scene, world=world, **keywords)
    assert by_options.status == by_keywords.status == "solved"
    assert by_options.planner == by_keywords.planner == keywords["planner"]
    assert np.array_equal(by_options.path, by_keywords.path)
    assert by_options.stats["cost"] == by_keywords.stats["cost"]


def test_the_options_decide_the_plan(paper):
    robot, scene, world = paper
    # A coarser lattice gives another path: the options are not ignored.
    fine = ftarm.plan(robot, scene, world=world, planner=ftarm.AstarOptions())
    coarse = ftarm.plan(robot, scene, world=world, planner=ftarm.AstarOptions(resolution=0.2))
    assert not np.array_equal(fine.path, coarse.path)
    tight = ftarm.plan(robot, scene, world=world, planner=ftarm.IastarOptions(max_expansions=3))
    assert tight.status == "expansion_limit"


def test_planner_options_and_their_keywords_do_not_mix(paper):
    robot, scene, world = paper
    with pytest.raises(ftarm.InputError, match=r"^inflation: give it in the options object of `planner`"):
        ftarm.plan(robot, scene, world=world, planner=ftarm.IastarOptions(), inflation=2.0)
    with pytest.raises(ftarm.ScenarioError, match=r"^planner\.iastar\.wieghts: unknown field"):
        ftarm.plan(robot, scene, world=world, planner={"iastar": {"wieghts": [1, 0, 0]}})
    with pytest.raises(ftarm.ScenarioError, match=r"^planner: unknown variant `dijkstra`"):
        ftarm.plan(robot, scene, world=world, planner={"dijkstra": {}})
    with pytest.raises(ftarm.InputError, match=r"^planner: unknown 'dijkstra'"):
        ftarm.plan(robot, scene, world=world, planner="dijkstra")
    # Out-of-range values are the planner's own errors, named.
    with pytest.raises(ftarm.InputError, match=r"inflation: must be >= 1"):
        ftarm.plan(robot, scene, world=world, planner=ftarm.IastarOptions(inflation=0.5))


@pytest.fixture(scope="module")
def benchmark():
    robot = ftarm.Robot.builtin("ur5")
    return robot, scenarios.fault_tolerance_trajectory(robot)


def test_controller_simulation_and_monitor_objects_run_as_their_keywords_do(benchmark):
    robot, traj = benchmark
    noise = 1e-4
    by_keywords = ftarm.simulate(
        robot, traj, controller="ntsm", eta1=[40.0] * 6, eta2=[30.0] * 6, faults=scenarios.FAULTS,
        payload=1.0, encoder_noise=noise, settle=0.2, seed=5, diagnosis=True,
    )
    by_options = ftarm.simulate(
        robot, traj,
        controller=ftarm.NtsmOptions(eta1=40.0, eta2=30.0),
        faults=scenarios.FAULTS,
        simulation=ftarm.SimulationOptions(payload=1.0, encoder_noise=noise, settle=0.2, seed=5),
        diagnosis=ftarm.MonitorOptions(noise=noise),
    )
    assert np.array_equal(by_keywords.q, by_options.q)
    assert np.array_equal(by_keywords.tau_command, by_options.tau_command)
    assert by_options.diagnoses == by_keywords.diagnoses
    # A dict with the scenario's keys is the same object.
    by_dict = ftarm.simulate(
        robot, traj, controller={"ntsm": {"eta1": 40.0, "eta2": 30.0}}, faults=scenarios.FAULTS,
        simulation={"payload": 1.0, "encoder_noise": noise, "settle": 0.2, "seed": 5},
        diagnosis={"noise": noise},
    )
    assert np.array_equal(by_dict.q, by_options.q)


def test_the_controller_options_decide_the_run(benchmark):
    robot, traj = benchmark
    soft = ftarm.simulate(robot, traj, controller=ftarm.CtOptions(kp=25.0, kd=10.0), faults=scenarios.FAULTS)
    stiff = ftarm.simulate(robot, traj, controller=ftarm.CtOptions(kp=900.0, kd=60.0), faults=scenarios.FAULTS)
    err = lambda r: float(np.abs(r.q - r.q_ref).max())  # noqa: E731
    assert err(stiff) < err(soft)


def test_controller_options_and_their_keywords_do_not_mix(benchmark):
    robot, traj = benchmark
    with pytest.raises(ftarm.InputError, match=r"^eta1: give it in the options object of `controller`"):
        ftarm.simulate(robot, traj, controller=ftarm.NtsmOptions(), eta1=[1.0] * 6)
    with pytest.raises(ftarm.InputError, match=r"^dt: give it in the options object of `simulation`"):
        ftarm.simulate(robot, traj, simulation=ftarm.SimulationOptions(), dt=1e-3)
    with pytest.raises(ftarm.ScenarioError, match=r"^controller\.ntsm\.eta3: unknown field"):
        ftarm.simulate(robot, traj, controller={"ntsm": {"eta3": 1.0}})
    with pytest.raises(ftarm.ScenarioError, match=r"^simulation\.dt: invalid type"):
        ftarm.simulate(robot, traj, simulation={"dt": "fast"})
    with pytest.raises(ftarm.InputError, match=r"^p: not an option of the 'ct' controller"):
        ftarm.simulate(robot, traj, controller="ct", p=3.0)
    with pytest.raises(ftarm.InputError, match=r"^elm_ridge: an option of the OS-ELM"):
        ftarm.simulate(robot, traj, controller="ntsm", elm_ridge=0.1)


def test_the_monitors_learner_is_the_keyword_forms_os_elm(benchmark):
    robot, traj = benchmark
    common = {"faults": scenarios.FAULTS}
    by_keywords = ftarm.simulate(
        robot, traj, controller="ntsm", diagnosis=True, elm_hidden=16, elm_ridge=0.5, elm_forgetting=0.99,
        encoder_noise=1e-4, seed=2, **common,
    )
    learner = {"hidden": 16, "ridge": 0.5, "forgetting": 0.99, "seed": 2}
    by_options = ftarm.simulate(
        robot, traj, controller=ftarm.NtsmOptions(), simulation=ftarm.SimulationOptions(encoder_noise=1e-4, seed=2),
        diagnosis=ftarm.MonitorOptions(noise=1e-4, learner=learner), **common,
    )
    assert np.array_equal(by_keywords.fault_estimate, by_options.fault_estimate)
    without = ftarm.simulate(
        robot, traj, controller=ftarm.NtsmOptions(), simulation=ftarm.SimulationOptions(encoder_noise=1e-4, seed=2),
        diagnosis=ftarm.MonitorOptions(noise=1e-4), **common,
    )
    assert not np.array_equal(without.fault_estimate, by_options.fault_estimate)


def test_smoothing_retiming_and_collision_options_act_as_their_keywords(paper):
    robot, scene, world = paper
    res = ftarm.plan(robot, scene, world=world)
    by_keywords = res.smooth(blend=0.3, max_blend=0.4).retime(velocity_scale=0.5, dt=2e-3)
    by_options = res.smooth(options=ftarm.JointSmoothingOptions(blend=0.3, max_blend=0.4)).retime(
        options=ftarm.RetimingOptions(velocity_scale=0.5, dt=2e-3)
    )
    assert np.array_equal(by_keywords.q, by_options.q) and np.array_equal(by_keywords.t, by_options.t)
    default = res.smooth().retime()
    assert not np.array_equal(default.t[-1:], by_options.t[-1:])
    tool = res.smooth_tool(options={"spacing": 0.01})
    assert np.array_equal(tool.sample(0.01), res.smooth_tool(spacing=0.01).sample(0.01))
    padded = ftarm.CollisionWorld(robot, scene, options=ftarm.CollisionOptions(padding=0.05))
    assert padded.padding == ftarm.CollisionWorld(robot, scene, padding=0.05).padding == 0.05
    # The improved A*'s path passes within millimetres of a box: free, but not with 5 cm to spare.
    dense = ftarm.plan(robot, scene, world=world).smooth().sample(0.01)
    assert not world.in_collision(dense).any() and padded.in_collision(dense).any()


def test_an_options_object_of_another_section_is_refused_by_name(paper):
    robot, scene, world = paper
    res = ftarm.plan(robot, scene, world=world)
    with pytest.raises(ftarm.InputError, match=r"^options: expected the options of \[smoothing\.joint\], got ToolSmoothingOptions"):
        res.smooth(options=ftarm.ToolSmoothingOptions())
    with pytest.raises(ftarm.InputError, match=r"^planner: expected the options of \[planner\], got NtsmOptions"):
        ftarm.plan(robot, scene, world=world, planner=ftarm.NtsmOptions())
    with pytest.raises(ftarm.InputError, match=r"^blend: give it in the options object"):
        res.smooth(blend=0.3, options=ftarm.JointSmoothingOptions())
    with pytest.raises(ftarm.InputError, match=r"^blend: must be in \(0, 0.5\]"):
        res.smooth(options={"blend": 0.9})
    with pytest.raises(ftarm.InputError, match=r"^velocity_limits: "):
        res.retime(options=ftarm.RetimingOptions(velocity_limits=[1.0, 2.0]))
