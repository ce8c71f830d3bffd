"""The system layer from Python: scenarios (files, dicts, built-ins), the supervised run and
the command line."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import ftarm


def test_builtin_scenarios_are_listed_and_valid():
    names = ftarm.Scenario.builtin_names()
    assert {"hotcell", "seed3boxes", "indoor_table", "outdoor_yard", "fault_tolerance"} <= set(names)
    for name in names:
        s = ftarm.Scenario.builtin(name)
        s.check()
        # The TOML it writes reads back to the same dict.
        assert ftarm.Scenario.from_toml(s.to_toml()).to_dict() == s.to_dict()


def test_a_dict_with_the_files_keys_is_a_scenario():
    d = ftarm.Scenario.builtin("seed3boxes").to_dict()
    d["planner"] = {"iastar": {"weights": [1.0, 0.0, 0.0]}}
    s = ftarm.Scenario.from_dict(d)
    assert s.to_dict()["planner"]["iastar"]["weights"] == [1.0, 0.0, 0.0]


@pytest.mark.parametrize(
    ("change", "path", "words"),
    [
        ({"planner": {"iastar": {"weights": [1.0, 0.0, "x"]}}}, "planner.iastar.weights[2]", "expected f64"),
        ({"planner": {"iastar": {"wieghts": [1, 0, 0]}}}, "planner.iastar.wieghts", "unknown field"),
        ({"planner": {"dijkstra": {}}}, "planner", "unknown variant"),
        ({"supervisor": {"rest_speed": -1.0}}, "supervisor.rest_speed", "must be positive"),
        ({"simulation": {"dt": float("nan")}}, "simulation.dt", "finite number"),
        ({"smoothing": {"joint": {"blend": 0.9}}}, "smoothing.joint.blend", "must be in (0, 0.5]"),
        ({"smoothing": {"joint": {"max_blend": -1.0}}}, "smoothing.joint.max_blend", "must be positive"),
        ({"smoothing": {"tool": {"spacing": 0.0}}}, "smoothing.tool.spacing", "must be positive"),
    ],
)
def test_scenario_errors_name_the_field(change, path, words):
    d = ftarm.Scenario.builtin("seed3boxes").to_dict()
    d.update(change)
    with pytest.raises(ftarm.ScenarioError) as e:
        ftarm.Scenario.from_dict(d)
    assert path in str(e.value) and words in str(e.value), str(e.value)


def test_the_hotcell_run_compensates_replans_and_reaches_the_goal():
    r = ftarm.Scenario.builtin("hotcell").run()
    assert r.status == "goal_reached", r.reason
    kinds = [e["kind"] for e in r.events]
    for k in ["planned", "fault_onset", "detected", "isolated", "accommodated", "stopping", "replanned", "resumed", "goal_reached"]:
        assert k in kinds, kinds
    assert kinds.index("replanned") < kinds.index("resumed") < kinds.index("goal_reached")
    m = r.metrics
    assert m["position_error"] < 1e-3 and m["rotation_error"] < 1e-2
    assert len(m["replan_times"]) == 1 and m["held_joints"][0]["joint"] == "wrist_3_joint"
    assert max(m["peak_torque_share"]) <= 1.0
    # The replanned motion holds wrist 3 where it locked; both motions are collision-free.
    first, second = r.motions
    held = m["held_joints"][0]["position"]
    assert np.all(second["q"][:, 5] == held)
    world = ftarm.CollisionWorld(ftarm.Robot.builtin("ur5"), scene_of(ftarm.Scenario.builtin("hotcell")))
    assert not np.any(world.in_collision(first["q"])) and not np.any(world.in_collision(second["q"]))
    summary = json.loads(r.summary_json())
    assert summary["metrics"]["status"] == "goal_reached" and summary["events"] == r.events
    assert ftarm.Scenario.from_toml(summary["scenario_toml"]).to_dict() == ftarm.Scenario.builtin("hotcell").to_dict()


def scene_of(s: ftarm.Scenario) -> ftarm.Scene:
    sc = s.to_dict()["scene"]
    return ftarm.Scene.from_dict({"obstacles": sc.get("obstacles", []), "sources": sc.get("sources", [])})


def test_without_the_supervisor_the_lock_is_not_answered():
    r = ftarm.Scenario.builtin("hotcell").without_supervisor().run()
    kinds = [e["kind"] for e in r.events]
    assert "replanned" not in kinds and "detected" not in kinds
    # Wrist 3 stays locked and the goal's orientation is missed.
    assert r.status == "goal_missed" and r.metrics["rotation_error"] > 0.1


def test_same_seed_same_run():
    a = ftarm.Scenario.builtin("hotcell").with_seed(3).run()
    b = ftarm.Scenario.builtin("hotcell").with_seed(3).run()
    assert np.array_equal(a.sim.q, b.sim.q) and a.events == b.events


def test_ik_with_a_free_axis():
    robot = ftarm.Robot.builtin("ur5")
    q = np.array([0.3, -1.2, 1.3, -1.6, -1.4, 0.0])
    arm = robot.reduced(["wrist_3_joint"], q_ref=q)
    goal = robot.fk(np.array([-0.2, -1.0, 1.1, -1.3, -1.2, 1.5]))
    r = arm.ik(goal, q0=q[:5], free_axis=[0, 0, 1])
    assert r.success
    x = arm.fk(r.q)
    assert np.linalg.norm(x[:3, 3] - goal[:3, 3]) < 1e-5 and x[:3, 2] @ goal[:3, 2] > 1 - 1e-9
    assert not arm.ik(goal, q0=q[:5], restarts=3).success  # the whole pose is out of reach
    with pytest.raises(ftarm.InputError, match="free_axis"):
        arm.ik(goal, free_axis=[0, 0, 0])


def cli(*args: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ftarm", *args], capture_output=True, text=True, cwd=cwd, timeout=120)


def test_cli_run_writes_results(tmp_path):
    p = cli("run", "-o", str(tmp_path / "out"))
    assert p.returncode == 0, p.stderr
    assert "replanned" in p.stdout and "goal_reached" in p.stdout
    res = json.loads((tmp_path / "out" / "results.json").read_text())
    assert res["scenario"] == "hotcell" and res["metrics"]["status"] == "goal_reached"
    npz = np.load(tmp_path / "out" / "trajectories.npz")
    assert npz["q"].shape == (len(npz["t"]), 6) and "motion1_q" in npz


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ('name = "x"\n[planner.iastar]\nwieghts = [1, 0, 0]\n', "planner.iastar.wieghts"),
        ('name = "x"\n[task]\nstart = [0, 0]\n', "task.start"),
        ("name = \n", "not valid TOML"),
    ],
)
def test_cli_mistakes_are_one_line_with_exit_code_2(tmp_path, text, words):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    p = cli("validate", str(f))
    assert p.returncode == 2, (p.stdout, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and str(f) in lines[0] and words in lines[0], p.stderr
    assert "Traceback" not in p.stderr


def test_cli_list_help_and_unknown_scenario():
    assert "hotcell" in cli("list").stdout
    for args in [("--help",), ("run", "--help"), ("plan", "--help"), ("validate", "--help")]:
        assert cli(*args).returncode == 0
    p = cli("run", "nowhere")
    assert p.returncode == 2 and "nowhere" in p.stderr and "Traceback" not in p.stderr
    p = cli("plan", "seed3boxes")
    assert p.returncode == 0 and "iastar" in p.stdout


def test_reproduce_writes_table1_beside_the_papers_numbers(tmp_path):
    from ftarm import reproduce

    paths = reproduce.reproduce("table1", tmp_path, seeds=1)
    md = (tmp_path / "table1.md").read_text()
    assert {p.name for p in paths} == {"table1.md", "table1.csv", "report.html"}
    for planner in ["astar", "rrt", "sa", "teb", "iastar", "rrtconnect"]:
        assert f"| {planner} |" in md
    assert "1.24 s, 31, 0.48 m, 99%" in md  # the paper's IASA row, beside ftarm's
    rows = (tmp_path / "table1.csv").read_text().splitlines()
    assert rows[0].startswith("planner,runs,solved") and len(rows) == 7
    with pytest.raises(ftarm.InputError, match="what"):
        reproduce.reproduce("table9", tmp_path)


def test_cli_reproduce_figures(tmp_path):
    p = cli("reproduce", "fig9", "-o", str(tmp_path))
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "fig9_tracking_error.png").stat().st_size > 10_000
    assert not (tmp_path / "fig10_tool_deviation.png").exists()
    # The same figure in the experiment's report, embedded.
    report = (tmp_path / "report.html").read_text()
    assert report.count('src="data:image/png;base64,') == 1 and "fig9_tracking_error" in report


@pytest.mark.parametrize(
    ("section", "value", "path"),
    [
        ("controller", {"ntsm": {"eta1": -5.0}}, "controller.ntsm.eta1[0]"),
        ("controller", {"mpc": {"horizon": 0}}, "controller.mpc.horizon"),
        ("monitor", {"window": 1}, "monitor.window"),
        ("planner", {"iastar": {"resolution": 0.0}}, "planner.iastar.resolution"),
        ("simulation", {"dt": 0.5}, "simulation.dt"),
        ("retiming", {"dt": 0.0}, "retiming.dt"),
        ("supervisor", {"max_duration": 3600.0}, None),
    ],
)
def test_values_checked_when_the_run_starts_name_their_section(section, value, path):
    d = ftarm.Scenario.builtin("hotcell").to_dict()
    if section in ("controller", "planner"):
        d[section] = value
    else:
        d[section] = {**d[section], **value}
    if section == "supervisor":
        # 3600 s at a 1e-4 s period would keep 36 million ticks: refused before it starts.
        d["simulation"] = {**d["simulation"], "dt": 1e-4}
        path = "supervisor.max_duration"
    with pytest.raises(ftarm.ScenarioError) as e:
        ftarm.Scenario.from_dict(d).run()
    assert path in str(e.value), str(e.value)


def test_a_free_swinging_shoulder_is_answered_without_an_exception():
    d = ftarm.Scenario.builtin("hotcell").to_dict()
    d["faults"] = [{"kind": "free", "joint": "shoulder_lift_joint", "onset": 0.3}]
    r = ftarm.Scenario.from_dict(d).run()
    kinds = [e["kind"] for e in r.events]
    assert r.status in ("goal_reached", "infeasible", "diverged", "goal_missed"), r.status
    assert "brake_applied" in kinds or r.status == "diverged", kinds
    assert r.reason or r.status == "goal_reached"


def test_every_section_has_an_options_class_with_the_rust_defaults():
    classes = {c.section: c for c in ftarm.options.OPTIONS}
    assert set(classes) == set(ftarm._core.option_sections())
    for section, cls in classes.items():
        o = cls()
        assert o.to_dict() == ftarm._core.option_values(section)
        assert section in cls.__doc__
        for key, value in o.to_dict().items():
            assert f"{key} = {value!r}" in cls.__doc__


def test_options_objects_and_dicts_are_the_same_scenario_entries():
    d = ftarm.Scenario.builtin("hotcell").to_dict()
    with_objects = dict(d, controller=ftarm.NtsmOptions(eta1=40.0, k=10.0), monitor=ftarm.MonitorOptions(noise=1e-5))
    with_dicts = dict(d, controller={"ntsm": {"eta1": 40.0, "k": 10.0}}, monitor={"noise": 1e-5})
    a, b = ftarm.Scenario.from_dict(with_objects), ftarm.Scenario.from_dict(with_dicts)
    assert a.to_dict() == b.to_dict()
    assert a.to_dict()["controller"]["ntsm"]["eta1"] == 40.0 and a.to_dict()["controller"]["ntsm"]["eta2"] == ftarm.NtsmOptions().eta2
    o = ftarm.IastarOptions(weights=[1.0, 0.0, 0.0])
    assert o.weights == [1.0, 0.0, 0.0] and o.replace(inflation=2.0).inflation == 2.0 and o.inflation == ftarm.IastarOptions().inflation
    assert ftarm.IastarOptions.from_dict({"weights": [1.0, 0.0, 0.0]}) == o
    with pytest.raises(AttributeError, match="immutable"):
        o.weights = [0.0, 1.0, 0.0]
    with pytest.raises(AttributeError, match="no option 'wieghts'"):
        o.wieghts
    with pytest.raises(ftarm.ScenarioError, match=r"controller\.ntsm\.eta3: unknown field"):
        ftarm.NtsmOptions(eta3=1.0)
    with pytest.raises(ftarm.ScenarioError, match=r"planner\.iastar\.weights\[2\]"):
        ftarm.IastarOptions(weights=[1.0, 0.0, "x"])
    with pytest.raises(ftarm.ScenarioError, match="section"):
        ftarm._core.option_values("controller.lqr")


def test_the_straight_line_distance_of_figure_7():
    from ftarm.reproduce import segment_distance

    a, b = np.zeros(3), np.array([1.0, 0.0, 0.0])
    points = np.array([[0.5, 0.2, 0.0], [-1.0, 0.0, 0.0], [2.0, 0.0, 2.0], [0.3, 0.0, 0.0]])
    assert np.allclose(segment_distance(points, a, b), [0.2, 1.0, np.sqrt(5.0), 0.0])
    # A segment of no length: the distance to its point.
    assert np.allclose(segment_distance(points, a, a), np.linalg.norm(points, axis=1))


def test_reproduce_figures_7_and_8_in_both_scenes(tmp_path):
    from ftarm import reproduce

    paths = reproduce.reproduce("fig8", tmp_path, seeds=1)
    assert {p.name for p in paths} == {"fig7_fig8.csv", "fig8.md", "fig8_motion_length.png", "report.html"}
    assert (tmp_path / "fig8_motion_length.png").stat().st_size > 10_000
    md = (tmp_path / "fig8.md").read_text()
    for scene in reproduce.PATH_SCENES:
        for planner in reproduce.PATH_PLANNERS:
            assert f"| {scene} | {planner} |" in md
    rows = list(__import__("csv").DictReader((tmp_path / "fig7_fig8.csv").open()))
    robot = ftarm.Robot.builtin("ur5")
    for r in rows:
        if int(r["solved"]):
            # The tool travels at least the straight line, and strays from it by less than it travels.
            scene = ftarm.Scene.builtin(r["scene"])
            straight = np.linalg.norm(robot.fk(scene.goal)[:3, 3] - robot.fk(scene.start)[:3, 3])
            assert float(r["median_motion_length_m"]) >= straight - 1e-9
            assert 0.0 <= float(r["median_max_deviation_m"]) < float(r["median_motion_length_m"])
    # The paper's own figures stand beside ftarm's.
    assert "| indoor_table | iastar | 1/1 |" in md and "| 2.3 |" in md


def test_a_run_tells_its_progress_and_a_failing_callback_is_raised():
    calls: list[tuple[float, float]] = []
    r = ftarm.Scenario.builtin("hotcell").run(progress=lambda t, end: calls.append((t, end)))
    times = [t for t, _ in calls]
    assert times == sorted(times) and times[0] == 0.0
    # Every 50 ms of simulated time, up to the end; the expected end never lies behind.
    assert len(calls) == pytest.approx(r.metrics["duration"] / 0.05, abs=2)
    assert all(end >= t for t, end in calls)
    assert calls[-1][1] == pytest.approx(r.metrics["duration"], abs=0.01)
    with pytest.raises(ZeroDivisionError):
        ftarm.Scenario.builtin("hotcell").run(progress=lambda t, end: 1 / 0)
    with pytest.raises(ftarm.InputError, match="^progress: expected a callable"):
        ftarm.Scenario.builtin("hotcell").run(progress=3)


def test_the_progress_bar_shows_on_a_terminal_after_its_delay_only():
    import io

    from ftarm.progress import ProgressBar

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    shown = Terminal()
    bar = ProgressBar("run", delay=0.0, stream=shown)
    bar.update(1.0, 4.0, "s")
    bar.close()
    assert "[#######" in shown.getvalue() and "1.0/4.0 s" in shown.getvalue() and shown.getvalue().endswith("\n")
    for stream, delay in [(io.StringIO(), 0.0), (Terminal(), 60.0)]:
        bar = ProgressBar("run", delay=delay, stream=stream)
        bar.update(1.0, 4.0)
        bar.close()
        assert stream.getvalue() == ""


def test_the_dose_sweep_plans_each_weight_and_plots_dose_against_length(tmp_path):
    from ftarm import sweep

    s = ftarm.Scenario.builtin("hotcell")
    rows = sweep.dose_sweep(s, (0.0, 0.4))
    assert [r["l3"] for r in rows] == [0.0, 0.4] and all(r["success"] for r in rows)
    # The dose weight lowers the dose (the hot cell: 24.1 mSv at l3 = 0, 21.1 at 0.4).
    assert rows[1]["dose"] < rows[0]["dose"]
    # Each row's dose is the scenario's plan at those weights, measured as dose_per_point does.
    options = dict(s.to_dict()["planner"]["iastar"], weights=[0.6, 0.0, 0.4])
    p = s.with_planner({"iastar": options}).plan()
    world = ftarm.CollisionWorld(s.robot(), s.scene())
    assert rows[1]["dose"] == pytest.approx(sum(ftarm.dose_per_point(world, s.scene(), p["t"], p["q"]).values()))
    with pytest.raises(ftarm.InputError, match="l3_values"):
        sweep.dose_sweep(s, (1.0,))
    with pytest.raises(ftarm.InputError, match="planner"):
        sweep.dose_sweep(s.with_planner({"rrtconnect": {}}), (0.0,))
    r = cli("plan", "hotcell", "--sweep-dose", "--l3", "0,0.4", "-o", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert "dose (mSv)" in r.stdout and (tmp_path / "sweep.png").stat().st_size > 10_000
    assert len((tmp_path / "sweep.csv").read_text().splitlines()) == 3


def test_a_failed_scenario_plan_still_reports_what_the_planner_spent():
    # Plain A* on the shelf's narrow passage, stopped after 300 expansions.
    spec = ftarm.Scenario.builtin("seed3boxes").with_planner({"astar": {"max_expansions": 300}}).to_dict()
    spec["scene"] = {"builtin": "shelf"}
    p = ftarm.Scenario.from_dict(spec).plan()
    assert not p["success"] and "expansion" in p["reason"].lower()
    assert p["nodes_expanded"] > 300 and p["planning_time"] > 0.0


def test_a_scenarios_seed_fits_its_file():
    # TOML's integers are 64-bit signed: a scenario holds seeds up to 2^63 - 1, and one that
    # holds the largest reads back from the file it writes.
    s = ftarm.Scenario.builtin("seed3boxes").with_seed(2**63 - 1)
    assert ftarm.Scenario.from_toml(s.to_toml()).to_dict() == s.to_dict()
    with pytest.raises(ftarm.InputError, match="seed"):
        ftarm.Scenario.builtin("seed3boxes").with_seed(2**63)
    d = ftarm.Scenario.builtin("seed3boxes").to_dict()
    d["simulation"]["seed"] = 2**64 - 1
    with pytest.raises(ftarm.ScenarioError, match="simulation.seed"):
        ftarm.Scenario.from_dict(d)
