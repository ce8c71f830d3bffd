"""ftarm.plan on the paper's three-box scene, from Python."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import ftarm


@pytest.fixture(scope="module")
def setup():
    robot = ftarm.Robot.builtin("ur5")
    scene = ftarm.Scene.builtin("seed3boxes")
    return robot, scene, ftarm.CollisionWorld(robot, scene)


def _dense_free(world, path, step=0.005):
    for a, b in zip(path[:-1], path[1:]):
        n = int(np.ceil(np.abs(b - a).max() / step)) + 1
        s = np.linspace(0.0, 1.0, n + 1)[:, None]
        if world.in_collision(a + s * (b - a)).any():
            return False
    return True


@pytest.mark.parametrize("planner", ["iastar", "astar", "rrt", "rrtconnect", "sa", "teb"])
def test_plans_are_collision_free_from_start_to_goal(setup, planner):
    robot, scene, world = setup
    res = ftarm.plan(robot, scene, planner=planner, world=world)
    assert res.success, res.reason
    path = res.path
    assert path.shape[1] == 6 and path.shape[0] >= 2
    np.testing.assert_array_equal(path[0], scene.start)
    np.testing.assert_array_equal(path[-1], scene.goal)
    assert _dense_free(world, path)
    assert res.tool_path.shape == (path.shape[0], 3)
    np.testing.assert_allclose(res.tool_path[-1], robot.fk(path[-1])[:3, 3], atol=1e-12)
    st = res.stats
    assert st["waypoints"] == path.shape[0] and st["nodes_expanded"] > 0
    assert st["joint_length"] == pytest.approx(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())


def test_improved_astar_is_shorter_than_plain_astar(setup):
    robot, scene, world = setup
    a = ftarm.plan(robot, scene, planner="iastar", world=world).stats
    b = ftarm.plan(robot, scene, planner="astar", world=world).stats
    assert a["joint_length"] < b["joint_length"] and a["waypoints"] < b["waypoints"]


def test_a_source_pushes_the_tool_away(setup):
    robot, scene, world = setup
    plain = ftarm.plan(robot, scene, weights=(1.0, 0.0, 0.0), world=world)
    assert plain.success

    def dense(res):
        return np.vstack([a + s * (b - a) for a, b in zip(res.path[:-1], res.path[1:]) for s in np.linspace(0, 1, 50)])

    # A source 5 cm above the middle of the dose-blind tool path.
    qs = dense(plain)
    src = robot.fk(qs[len(qs) // 2])[:3, 3] + [0.0, 0.0, 0.05]
    hot = ftarm.Scene.builtin("seed3boxes")
    hot.add_source(src, 1.0)

    def nearest(res):
        # The tool's closest approach to the source along the path, densely interpolated.
        return min(np.linalg.norm(robot.fk(q)[:3, 3] - src) for q in dense(res))

    wary = ftarm.plan(robot, hot, weights=(0.3, 0.0, 0.7), world=world)
    assert wary.success
    assert nearest(plain) < 0.06
    assert nearest(wary) > nearest(plain) + 0.2


def test_bad_requests(setup):
    robot, scene, world = setup
    with pytest.raises(ftarm.PlanningError, match="start.*box_"):
        ftarm.plan(robot, scene, start=np.zeros(6), world=world)
    with pytest.raises(ftarm.PlanningError, match="goal.*elbow_joint"):
        ftarm.plan(robot, scene, goal=[1.2, -1.2, 9.0, -1.87, -1.57, 0.0], world=world)
    with pytest.raises(ftarm.InputError, match="weights"):
        ftarm.plan(robot, scene, weights=(0.5, 0.5, 0.5), world=world)
    with pytest.raises(ftarm.InputError, match="planner"):
        ftarm.plan(robot, scene, planner="dijkstra", world=world)
    with pytest.raises(ValueError, match="start"):
        ftarm.plan(robot, scene, start=[0.0, np.nan, 0, 0, 0, 0], world=world)
    with pytest.raises(ftarm.InputError, match="start"):
        ftarm.plan(robot, ftarm.Scene(), goal=np.zeros(6))
    res = ftarm.plan(robot, scene, max_expansions=3, world=world)
    assert not res.success and "max_expansions" in res.reason and res.path.shape == (0, 6)


def test_path_is_no_longer_than_omplss_rrt_connect_with_simplification(setup):
    """OMPL's RRT-Connect, with ftarm's collision check as its validity callback, on the same
    scene: ftarm's improved A* path is shorter in joint space than OMPL's simplified paths."""
    import importlib.util
    import sys
    from pathlib import Path

    from .conftest import require

    require("ompl")
    spec = importlib.util.spec_from_file_location(
        "compare_ompl", Path(__file__).resolve().parent.parent / "benches" / "compare_ompl.py"
    )
    bench = importlib.util.module_from_spec(spec)
    sys.modules["compare_ompl"] = bench
    spec.loader.exec_module(bench)
    robot, scene, world = setup
    ours = ftarm.plan(robot, scene, world=world)
    lengths = []
    for seed in range(5):
        out = bench.ompl_rrt_connect(robot, world, scene.start, scene.goal, seed, simplify=True)
        assert out is not None, "OMPL found no path"
        _, path = out
        np.testing.assert_allclose(path[0], scene.start)
        np.testing.assert_allclose(path[-1], scene.goal)
        lengths.append(bench.joint_length(path))
    assert ours.stats["joint_length"] <= min(lengths), (ours.stats["joint_length"], lengths)


def test_smooth_and_retime(setup):
    robot, scene, world = setup
    res = ftarm.plan(robot, scene, planner="astar", world=world)
    sm = res.smooth()
    st = sm.stats
    assert st["blends"] > 0 and st["blends"] + st["corners_kept"] <= res.path.shape[0] - 2
    assert st["length"] < res.stats["joint_length"]
    dense = sm.sample(0.005)
    np.testing.assert_allclose(dense[0], scene.start)
    np.testing.assert_allclose(dense[-1], scene.goal, atol=1e-12)
    assert not world.in_collision(dense).any()
    assert sm.tool_path(0.05).shape[1] == 3
    vmax = robot.limits["velocity"]
    traj = sm.retime(acceleration_limits=[4.0] * 6, velocity_scale=0.5, dt=0.002)
    t, q, qd, qdd = traj.t, traj.q, traj.qd, traj.qdd
    assert len(traj) == len(t) == q.shape[0] == qd.shape[0] == qdd.shape[0]
    assert np.allclose(np.diff(t)[:-1], 0.002)
    assert (np.abs(qd) <= 0.5 * vmax * (1 + 1e-9)).all()
    assert (np.abs(qdd) <= 4.0 * 1.05).all()
    np.testing.assert_allclose(q[-1], scene.goal)
    assert np.abs(qd[[0, -1]]).max() < 1e-9
    # Stopping at every corner takes longer than gliding through the blends.
    stop_and_go = res.retime(acceleration_limits=[4.0] * 6, velocity_scale=0.5)
    assert stop_and_go.duration > traj.duration
    with pytest.raises(ftarm.InputError, match=r"acceleration_limits\[1\]"):
        sm.retime(acceleration_limits=[4.0, 0.0, 4.0, 4.0, 4.0, 4.0])
    with pytest.raises(ftarm.InputError, match="velocity_scale"):
        sm.retime(velocity_scale=2.0)
    with pytest.raises(ftarm.InputError, match="blend"):
        res.smooth(blend=0.9)
    failed = ftarm.plan(robot, scene, max_expansions=2, world=world)
    with pytest.raises(ftarm.PlanningError, match="no path"):
        failed.smooth()


def test_metrics(setup):
    robot, scene, world = setup
    res = ftarm.plan(robot, scene, world=world)
    m = res.metrics(scene, step=0.01)
    assert 0.0 <= m["motion_performance"] <= 100.0 and 0.0 < m["min_clearance"] < 0.05
    # The same samples through the free function give the same figures.
    path = res.path
    dense = [path[0]]
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.abs(b - a).max() / 0.01)))
        dense += [a + s * (b - a) for s in np.linspace(0, 1, n + 1)[1:]]
    again = ftarm.path_metrics(world, scene, np.array(dense))
    assert again["samples"] == m["samples"]
    assert again["min_clearance"] == pytest.approx(m["min_clearance"], abs=1e-12)
    assert again["motion_performance"] == pytest.approx(m["motion_performance"])
    # A source raises the dose rate the tool meets.
    hot = ftarm.Scene.builtin("seed3boxes")
    hot.add_source([0.45, 0.0, 0.55], 1.0)
    assert res.metrics(hot)["max_dose_rate"] > 0.5
    with pytest.raises(ValueError, match="q"):
        ftarm.path_metrics(world, scene, np.zeros((3, 5)))


def test_sampling_planners_are_seeded(setup):
    robot, scene, world = setup
    a = ftarm.plan(robot, scene, planner="rrtconnect", seed=3, world=world)
    b = ftarm.plan(robot, scene, planner="rrtconnect", seed=3, world=world)
    c = ftarm.plan(robot, scene, planner="rrtconnect", seed=4, world=world)
    np.testing.assert_array_equal(a.path, b.path)
    assert a.path.shape != c.path.shape or not np.array_equal(a.path, c.path)
    with pytest.raises(ftarm.InputError, match="range"):
        ftarm.plan(robot, scene, planner="rrt", range=-1.0, world=world)


@pytest.mark.parametrize("name", ["indoor_table", "outdoor_yard", "shelf"])
def test_the_papers_other_scenes_plan(name):
    robot = ftarm.Robot.builtin("ur5")
    scene = ftarm.Scene.builtin(name)
    world = ftarm.CollisionWorld(robot, scene)
    assert not world.in_collision(scene.start) and not world.in_collision(scene.goal)
    assert not world.check_edge(scene.start, scene.goal).free, "the straight line should be blocked"
    for planner in ["iastar", "astar", "rrtconnect"]:
        res = ftarm.plan(robot, scene, planner=planner, world=world)
        assert res.success, (planner, res.reason)
        assert _dense_free(world, res.path)
    if scene.sources:
        assert res.metrics(scene)["max_dose_rate"] > scene.background_dose_rate


def test_the_improved_astar_falls_back_to_a_seeded_rrt_connect_in_the_shelf():
    """The shelf's narrow passage: the lattice search gives up, a seeded RRT-Connect path,
    shortcut and refined, stands in; the keyword `seed` and `IastarOptions(seed=...)` agree."""
    robot = ftarm.Robot.builtin("ur5")
    scene = ftarm.Scene.builtin("shelf")
    world = ftarm.CollisionWorld(robot, scene)
    assert not world.check_edge(scene.start, scene.goal).free
    a = ftarm.plan(robot, scene, planner="iastar", seed=1, world=world)
    b = ftarm.plan(robot, scene, planner=ftarm.IastarOptions(seed=1), world=world)
    assert a.success and a.stats["nodes_expanded"] > ftarm.IastarOptions().to_dict()["search_expansions"]
    np.testing.assert_array_equal(a.path, b.path)
    np.testing.assert_array_equal(a.path[0], scene.start)
    np.testing.assert_array_equal(a.path[-1], scene.goal)
    assert _dense_free(world, a.path)
    assert a.stats["joint_length"] < 2.6  # the best known: 2.030 rad; RRT-Connect as grown: 10-20
    with pytest.raises(ftarm.Error, match="seed"):
        ftarm.plan(robot, scene, planner="iastar", seed=-1, world=world)
    # The lattice search at Eq. 1's full cost is an option, off by default.
    assert ftarm.IastarOptions().to_dict()["search_ratio"] == 0.0
    with pytest.raises(ftarm.InputError, match="search_ratio"):
        ftarm.plan(robot, scene, planner={"iastar": {"search_ratio": -1.0}}, world=world)


def test_partial_shortcuts_shorten_the_length_only_path(setup):
    robot, scene, world = setup
    assert ftarm.IastarOptions().to_dict()["partial_shortcuts"] == 300
    length = {}
    for tries in [0, 300]:
        res = ftarm.plan(robot, scene, planner={"iastar": {"weights": [1.0, 0.0, 0.0], "partial_shortcuts": tries}}, world=world)
        assert res.success
        assert all(world.check_edge(a, b).free for a, b in zip(res.path[:-1], res.path[1:]))
        length[tries] = res.stats["joint_length"]
    assert length[300] < length[0] - 0.03, length
    # A time limit longer than the clock can hold does not overflow it.
    res = ftarm.plan(robot, scene, planner={"iastar": {"weights": [1.0, 0.0, 0.0], "partial_shortcuts": 10, "time_limit": 1e300}}, world=world)
    assert res.success
    with pytest.raises(ftarm.Error, match="partial_shortcuts"):
        ftarm.plan(robot, scene, planner={"iastar": {"partial_shortcuts": -1}}, world=world)


def test_start_equal_to_goal_gives_finite_results(setup):
    robot, scene, world = setup
    res = ftarm.plan(robot, scene, goal=scene.start, world=world)
    assert res.success
    for traj in [res.smooth().retime(), res.retime()]:
        assert np.isfinite(traj.q).all() and np.isfinite(traj.qd).all()
        np.testing.assert_array_equal(traj.q[-1], scene.start)
    assert np.isfinite(res.smooth().sample(0.01)).all()


def test_tool_curvature_and_accumulated_dose(setup):
    robot, scene, world = setup
    res = ftarm.plan(robot, scene, world=world)
    sm = res.smooth()
    # Curvature through consecutive tool points at least 1 mm apart, recomputed here:
    # 1 / circumradius.
    q = sm.sample(0.01)
    kept = []
    for p in (robot.fk(qi)[:3, 3] for qi in q):
        if not kept or np.linalg.norm(p - kept[-1]) >= 1e-3:
            kept.append(p)
    x = np.array(kept)
    a, b, c = x[:-2], x[1:-1], x[2:]
    cross = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    kappa = 2 * cross / (
        np.linalg.norm(b - a, axis=1) * np.linalg.norm(c - b, axis=1) * np.linalg.norm(a - c, axis=1)
    )
    m = sm.metrics(world, scene, step=0.01)
    assert m["tool_max_curvature"] == pytest.approx(kappa.max(), rel=1e-9)
    # Blending the corners lowers the tool's largest curvature.
    assert m["tool_max_curvature"] < res.metrics(scene, step=0.01)["tool_max_curvature"]

    traj = sm.retime(dt=0.01)
    assert traj.accumulated_dose(world, scene) == 0.0  # no source, no background
    hot = ftarm.Scene.builtin("seed3boxes")
    hot.add_source([0.45, 0.0, 0.55], 2.0)  # Sv/h at 1 m
    hot_world = ftarm.CollisionWorld(robot, hot)
    dose = traj.accumulated_dose(hot_world, hot)
    tool = np.array([robot.fk(qi)[:3, 3] for qi in traj.q])
    rate = 2.0 / np.sum((tool - [0.45, 0.0, 0.55]) ** 2, axis=1)
    expected = np.sum(0.5 * (rate[1:] + rate[:-1]) * np.diff(traj.t)) / 3600.0
    assert dose == pytest.approx(expected, rel=1e-9) and dose > 0.0
    # Moving slower along the same path takes longer and so collects more.
    slow = sm.retime(dt=0.01, velocity_scale=0.5)
    assert slow.duration > 1.1 * traj.duration
    assert slow.accumulated_dose(hot_world, hot) > 1.1 * dose
    with pytest.raises(ftarm.InputError, match="attenuation"):
        traj.accumulated_dose(hot_world, hot, attenuation=-1.0)


def test_teb_times_its_band_within_the_velocity_limits(setup):
    robot, scene, world = setup
    res = ftarm.plan(robot, scene, planner="teb", seed=0, world=world)
    assert res.success, res.reason
    t = res.times
    assert t is not None and t.shape == (res.path.shape[0],) and t[0] == 0.0
    assert (np.diff(t) > 0).all()
    assert res.stats["duration"] == pytest.approx(t[-1])
    speed = np.abs(np.diff(res.path, axis=0)) / np.diff(t)[:, None]
    assert (speed <= robot.limits["velocity"] * 1.05).all()
    again = ftarm.plan(robot, scene, planner="teb", seed=0, world=world)
    np.testing.assert_array_equal(again.path, res.path)
    np.testing.assert_array_equal(again.times, res.times)
    # The lattice planners do not time their paths.
    assert ftarm.plan(robot, scene, world=world).times is None
    with pytest.raises(ftarm.InputError, match="planner"):
        ftarm.plan(robot, scene, planner="tebx", world=world)


def test_workspace_grid_search(setup):
    robot, scene, world = setup
    for planner in ["iastar", "astar"]:
        res = ftarm.plan(robot, scene, planner=planner, space="workspace", world=world)
        assert res.success, res.reason
        np.testing.assert_array_equal(res.path[0], scene.start)
        np.testing.assert_array_equal(res.path[-1], scene.goal)
        assert _dense_free(world, res.path)
    # Plain A* on the grid: the tool visits grid points 5 cm apart (its 26-neighbourhood).
    plain = ftarm.plan(robot, scene, planner="astar", space="workspace", world=world)
    steps = np.abs(np.diff(plain.tool_path[:-1], axis=0)) / 0.05
    assert np.allclose(steps, np.round(steps), atol=1e-3) and steps.max() <= 1 + 1e-3
    coarse = ftarm.plan(
        robot, scene, planner="astar", space="workspace", workspace_resolution=0.1, world=world
    )
    assert coarse.success and coarse.path.shape[0] < plain.path.shape[0]
    with pytest.raises(ftarm.InputError, match="space"):
        ftarm.plan(robot, scene, planner="rrt", space="workspace", world=world)
    with pytest.raises(ftarm.InputError, match="space"):
        ftarm.plan(robot, scene, space="cartesian", world=world)
    with pytest.raises(ftarm.InputError, match="max_joint_step"):
        ftarm.plan(robot, scene, space="workspace", max_joint_step=0.0, world=world)


def test_smoothing_in_the_workspace(setup):
    robot, scene, world = setup
    res = ftarm.plan(robot, scene, planner="astar", space="workspace", world=world)
    sm = res.smooth_tool()
    st = sm.stats
    assert st["tool_blends"] > 0
    q = sm.sample(0.002)
    np.testing.assert_allclose(q[0], scene.start)
    np.testing.assert_allclose(q[-1], scene.goal, atol=1e-12)
    assert not world.in_collision(q).any()
    # The blended tool path bends less than the grid's, and is no longer.
    before, after = res.metrics(scene, step=0.005), sm.metrics(world, scene, step=0.005)
    assert after["tool_max_curvature"] < before["tool_max_curvature"]
    assert after["tool_length"] <= before["tool_length"] + 1e-9
    traj = sm.retime(velocity_scale=0.5)
    assert traj.duration > 0 and np.abs(traj.qd[[0, -1]]).max() < 1e-9
    with pytest.raises(ftarm.InputError, match="spacing"):
        res.smooth_tool(spacing=0.0)
    failed = ftarm.plan(robot, scene, max_expansions=2, world=world)
    with pytest.raises(ftarm.PlanningError, match="smooth_tool"):
        failed.smooth_tool()


def test_plans_say_how_they_ended(setup):
    robot, scene, world = setup
    assert ftarm.plan(robot, scene, world=world).status == "solved"
    short = ftarm.plan(robot, scene, world=world, planner="astar", max_expansions=5)
    assert short.status == "expansion_limit" and not short.success and "max_expansions" in short.reason
    # Annealing reads its clock before its first move: with no time at all, no path.
    timed = ftarm.plan(robot, scene, world=world, planner="sa", time_limit=1e-9)
    assert timed.status == "time_limit" and not timed.success, (timed.status, timed.reason)


def test_the_narrow_passage_fallback_does_not_depend_on_thread_count():
    # Its RRT-Connect trees grow in parallel (and are tightened there with partial shortcuts);
    # with b or c in the cost, the refinement and the tightened lattice path run side by side.
    script = (
        "import numpy as np, ftarm, sys\n"
        "r, s = ftarm.Robot.builtin('ur5'), ftarm.Scene.builtin('shelf')\n"
        "w = ftarm.CollisionWorld(r, s)\n"
        "for tries in (0, 50):\n"
        "    res = ftarm.plan(r, s, planner={'iastar': {'weights': [1, 0, 0], 'partial_shortcuts': tries, 'seed': 3}}, world=w)\n"
        "    assert res.success\n"
        "    sys.stdout.buffer.write(np.asarray(res.path).tobytes())\n"
        "hot = ftarm.Scene.builtin('seed3boxes')\n"
        "hot.add_source([0.6, 0.1, 0.5], 5.0)\n"
        "w = ftarm.CollisionWorld(r, hot)\n"
        "for weights in ([0.6, 0.3, 0.1], [0.3, 0.0, 0.7]):\n"
        "    res = ftarm.plan(r, hot, planner={'iastar': {'weights': weights}}, world=w)\n"
        "    assert res.success\n"
        "    sys.stdout.buffer.write(np.asarray(res.path).tobytes())\n"
    )
    outs = []
    for threads in ("1", "2"):
        env = dict(os.environ, RAYON_NUM_THREADS=threads)
        outs.append(subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, check=True).stdout)
    assert len(outs[0]) > 8 * 6 * 8 and outs[0] == outs[1]


def test_a_fallback_started_beside_a_lattice_search_that_then_succeeds_changes_nothing():
    # On seed3boxes the length-only lattice search finds its path after a few dozen
    # expansions. With a budget of 100, the RRT-Connect fallback starts beside it after 20 and
    # is stopped when the search succeeds; with the default budget it never starts. The path
    # is the lattice's either way.
    robot, scene = ftarm.Robot.builtin("ur5"), ftarm.Scene.builtin("seed3boxes")
    world = ftarm.CollisionWorld(robot, scene)
    paths = []
    for budget in (100, 5000):
        res = ftarm.plan(robot, scene, planner={"iastar": {"weights": [1, 0, 0], "search_expansions": budget}}, world=world)
        assert res.success and 20 < res.stats["nodes_expanded"] < 100, res.stats
        paths.append(np.asarray(res.path))
    assert len(paths[0]) > 2 and np.array_equal(paths[0], paths[1])


@pytest.mark.parametrize("weights", [[0.5, 0.0, 0.5], [0.0, 0.0, 1.0]])
def test_with_mesh_links_the_refined_path_is_proven_although_its_steps_were_only_screened(erd_share, weights):
    # With example-robot-data's UR5 (convex hulls), IASA's refinement screens each step's edges
    # by plain checks and proves the path it found. In the hot cell at these weights that path
    # grazes a wall between the screen's checks, and the search runs again: the plan returned
    # must have no edge in contact, checked densely.
    base = erd_share / "example-robot-data/robots/ur_description"
    robot = ftarm.Robot.from_urdf(str(base / "urdf/ur5_robot.urdf"), package_dirs=[str(erd_share)])
    scenario = ftarm.Scenario.builtin("hotcell")
    spec, scene = scenario.to_dict(), scenario.scene()
    options = {k: v for k, v in spec["planner"]["iastar"].items() if k != "search_ratio"}
    world = ftarm.CollisionWorld(robot, scene)
    res = ftarm.plan(
        robot, scene, spec["task"]["start"], spec["task"]["goal"], planner={"iastar": dict(options, weights=weights)}, world=world
    )
    assert res.success, res.reason
    path = np.asarray(res.path)
    for a, b in zip(path[:-1], path[1:]):
        assert world.check_edge(a, b).free
        assert world.check_edge(a, b, mode="sampled", resolution=0.0005).free


@pytest.mark.parametrize(
    "scene_name, start, goal, seed",
    [
        (
            "seed3boxes",
            [2.611692466693321, -0.6926022938303817, 2.4335302660502434, 0.18432928500694468, -2.758814652061051, -1.4647544249070577],
            [-2.88704739457924, -1.3200874940835308, 1.0127347368405877, -3.038338399622292, -2.536857780868817, 1.0415123217725544],
            1754394322,
        ),
        (
            "indoor_table",
            [-0.5036435887388491, -2.083824231572018, 2.2889183578922836, 0.4121670306262404, 2.869827819645101, -2.329355529765754],
            [-0.7939038785746817, -3.0446472404408977, -0.48670972649335287, 3.002546276211077, 2.08613842956788, -1.4559872985727302],
            1749950052,
        ),
    ],
)
def test_with_mesh_links_the_partial_shortcuts_path_is_proven_although_its_moves_were_only_screened(
    erd_share, scene_name, start, goal, seed
):
    # With example-robot-data's UR5, partial shortcuts screen each move's edges by plain checks
    # and prove the edges of the path they end with. On these far queries (benches/
    # random_queries.py, stream 20261225: seed3boxes:4 and indoor_table:7) a screened move
    # grazes an obstacle between the checks; unproven, the plan at l1 = 1 collided there.
    base = erd_share / "example-robot-data/robots/ur_description"
    robot = ftarm.Robot.from_urdf(str(base / "urdf/ur5_robot.urdf"), package_dirs=[str(erd_share)])
    scene = ftarm.Scene.builtin(scene_name)
    world = ftarm.CollisionWorld(robot, scene)
    res = ftarm.plan(robot, scene, start, goal, planner={"iastar": {"weights": [1, 0, 0], "seed": seed}}, world=world)
    assert res.success, res.reason
    path = np.asarray(res.path)
    for a, b in zip(path[:-1], path[1:]):
        assert world.check_edge(a, b).free
        assert world.check_edge(a, b, mode="sampled", resolution=0.001).free
