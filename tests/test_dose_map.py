"""Shielding by material and dose maps from survey readings, from Python: the rates the
scene reports, what the planner's dose term sees, and errors that name the argument."""

from __future__ import annotations

import numpy as np
import pytest

import ftarm


def wall_scene(**shield) -> ftarm.Scene:
    s = ftarm.Scene.from_dict(
        {
            "obstacles": [{"name": "wall", "type": "box", "size": [0.05, 1.0, 1.0], "position": [0.5, 0, 0], **shield}],
            "sources": [{"name": "s", "position": [0.0, 0.0, 0.0], "dose_rate_at_1m": 2.0}],
        }
    )
    return s


def test_a_wall_shields_by_its_material_or_coefficient_and_not_otherwise():
    behind = [1.0, 0.0, 0.0]
    assert wall_scene().dose_rate(behind) == pytest.approx(2.0)
    lead = wall_scene(material="lead")
    assert lead.obstacles()[0]["attenuation"] == 126.0
    assert lead.dose_rate(behind) == pytest.approx(2.0 * np.exp(-126.0 * 0.05))
    assert wall_scene(attenuation=10.0).dose_rate(behind) == pytest.approx(2.0 * np.exp(-0.5))
    # The default applies to obstacles with no coefficient of their own only.
    assert wall_scene().dose_rate(behind, attenuation=10.0) == pytest.approx(2.0 * np.exp(-0.5))
    assert lead.dose_rate(behind, attenuation=10.0) == pytest.approx(2.0 * np.exp(-126.0 * 0.05))


@pytest.mark.parametrize(
    "shield, field",
    [({"material": "kryptonite"}, "obstacles[0].material"), ({"attenuation": -1.0}, "obstacles[0].attenuation")],
)
def test_bad_shielding_names_the_field(shield, field):
    with pytest.raises(ValueError, match=field.replace("[", r"\[").replace("]", r"\]")):
        wall_scene(**shield)


def readings(seed: int):
    """Rates of a known source (2 Sv/h at 1 m, at (0.3, 0, 0.45)) read on a 0.2 m grid, and
    random held-back points (seed `seed`) at least 15 cm from it."""
    truth = ftarm.Scene()
    truth.add_source([0.3, 0.0, 0.45], 2.0)
    g = np.arange(-1.0, 1.01, 0.2)
    points = np.array([[x, y, z] for x in g for y in g for z in np.arange(0.0, 1.01, 0.2)])
    points = points[(np.linalg.norm(points, axis=1) <= 1.0) & (np.linalg.norm(points - [0.3, 0, 0.45], axis=1) >= 0.1)]
    rng = np.random.default_rng(seed)
    held = rng.uniform([-0.9, -0.9, 0.0], [0.9, 0.9, 0.9], size=(2000, 3))
    held = held[(np.linalg.norm(held, axis=1) <= 0.9) & (np.linalg.norm(held - [0.3, 0, 0.45], axis=1) >= 0.15)][:300]
    return truth, points, truth.dose_rate(points), held


def test_a_survey_map_reproduces_a_known_field_at_held_back_points():
    truth, points, rates, held = readings(seed=11)
    errors = {}
    for method in ("rbf", "idw"):
        s = ftarm.Scene()
        s.set_survey(points, rates, method=method)
        assert s.survey["method"] == method and s.survey["points"].shape == (len(points), 3)
        np.testing.assert_allclose(s.dose_rate(points), rates, rtol=1e-6)
        errors[method] = np.median(np.abs(np.log(s.dose_rate(held) / truth.dose_rate(held))))
    assert errors["rbf"] < 0.1 and errors["rbf"] < errors["idw"], errors
    assert "a survey of" in repr(s)


def test_the_planner_sees_the_map_as_it_sees_sources():
    truth, points, rates, _ = readings(seed=12)
    mapped = ftarm.Scene.builtin("seed3boxes")
    mapped.set_survey(points, rates)
    robot = ftarm.Robot.builtin("ur5")
    blind = ftarm.plan(robot, mapped, planner={"iastar": {"weights": [1.0, 0.0, 0.0]}})
    aware = ftarm.plan(robot, mapped, planner={"iastar": {"weights": [0.5, 0.0, 0.5], "inflation": 3.0}})
    assert blind.success and aware.success
    tool = robot.fk(np.asarray(aware.path), robot.default_frame)[:, :3, 3]
    blind_tool = robot.fk(np.asarray(blind.path), robot.default_frame)[:, :3, 3]
    # The dose-aware path keeps further from the hot spot than the dose-blind one.
    hot = np.array([0.3, 0.0, 0.45])
    assert np.linalg.norm(tool - hot, axis=1).min() > np.linalg.norm(blind_tool - hot, axis=1).min()


def test_bad_readings_name_the_argument():
    s = ftarm.Scene()
    with pytest.raises(ValueError, match=r"dose_rates\[1\]"):
        s.set_survey([[0, 0, 0], [1, 0, 0]], [1e-3, 0.0])
    with pytest.raises(ValueError, match=r"points\[1\]"):
        s.set_survey([[0, 0, 0], [0, 0, 0]], [1e-3, 2e-3])
    with pytest.raises(ValueError, match="dose_rates"):
        s.set_survey([[0, 0, 0], [1, 0, 0]], [1e-3])
    with pytest.raises(ValueError, match="power"):
        s.set_survey([[0, 0, 0], [1, 0, 0]], [1e-3, 2e-3], method="rbf", power=3.0)
    with pytest.raises(ValueError, match="method"):
        s.set_survey([[0, 0, 0], [1, 0, 0]], [1e-3, 2e-3], method="kriging")
    with pytest.raises(ValueError, match="points"):
        s.set_survey([[0, 0, np.nan], [1, 0, 0]], [1e-3, 2e-3])
    assert s.survey is None
    # From a dict, as a scene file has it.
    s = ftarm.Scene.from_dict({"survey": {"method": "idw", "power": 3, "readings": [{"position": [0, 0, 0], "dose_rate": 1e-3}]}})
    assert s.survey["power"] == 3.0 and s.dose_rate([1.0, 1.0, 1.0]) == pytest.approx(1e-3)


def test_dose_per_point_integrates_the_rate_at_each_joint_and_the_tool():
    robot = ftarm.Robot.builtin("ur5")
    scene = ftarm.Scene()
    scene.add_source([0.3, 0.2, 0.4], 1.0)
    world = ftarm.CollisionWorld(robot, scene)
    t = np.linspace(0.0, 2.0, 201)
    q = np.linspace([0.0, -1.2, 1.2, -1.5, -1.57, 0.0], [1.0, -1.0, 1.0, -1.5, -1.57, 0.5], 201)
    doses = ftarm.dose_per_point(world, scene, t, q)
    assert list(doses) == [*robot.joint_names, "tool0"]
    # Each point's dose, integrated independently from its positions.
    frames = [*robot.joint_names, "tool0"]
    for name in frames:
        x = robot.fk(q, name)[:, :3, 3]
        rate = scene.dose_rate(x)
        expected = np.sum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t)) / 3600.0
        assert doses[name] == pytest.approx(expected, rel=1e-9), name
    assert ftarm.dose_per_point(world, scene, t, q, points=["wrist_1_joint"]) == {"wrist_1_joint": doses["wrist_1_joint"]}
    with pytest.raises(ValueError, match="points"):
        ftarm.dose_per_point(world, scene, t, q, points=["elbow"])
    with pytest.raises(ValueError, match="t"):
        ftarm.dose_per_point(world, scene, t[::-1], q)
    with pytest.raises(ValueError, match="t"):
        ftarm.dose_per_point(world, scene, t[:10], q)


def test_bad_dose_points_and_refinement_options_name_the_field():
    robot = ftarm.Robot.builtin("ur5")
    scene = ftarm.Scene.builtin("seed3boxes")
    with pytest.raises(ValueError, match=r"dose_points\[0\]\.frame"):
        ftarm.plan(robot, scene, planner={"iastar": {"dose_points": [{"frame": "elbow"}]}})
    with pytest.raises(ValueError, match=r"dose_points\[0\]\.weight"):
        ftarm.plan(robot, scene, planner={"iastar": {"dose_points": [{"frame": "tool0", "weight": -1.0}]}})
    with pytest.raises(ValueError, match=r"refine\.step"):
        ftarm.plan(robot, scene, planner={"iastar": {"refine": {"step": float("nan")}}})


def test_the_hot_cells_dose_has_a_floor_no_plan_goes_under():
    """The premises of the floor in BENCHMARKS.md: the shoulder-pan actuator's frame does not
    move (its dose is its rate times the motion's duration), and no motion retimed at half the
    velocity limits is shorter than max_j |goal_j - start_j| / (0.5 v_max_j)."""
    s = ftarm.Scenario.builtin("hotcell")
    spec = s.to_dict()
    scene, robot = s.scene(), ftarm.Robot.builtin("ur5")
    world = ftarm.CollisionWorld(robot, scene)
    start, goal = np.asarray(spec["task"]["start"]), np.asarray(spec["task"]["goal"])
    shortest = np.max(np.abs(goal - start) / (0.5 * robot.limits["velocity"]))
    pan = robot.joint_names[0]
    base_rate = scene.dose_rate(robot.fk(start, pan)[:3, 3])
    for l3 in [0.0, 0.5, 0.9]:
        planner = dict(spec["planner"]["iastar"], weights=[1.0 - l3, 0.0, l3])
        res = ftarm.plan(robot, scene, start, goal, planner={"iastar": planner}, world=world)
        traj = res.smooth().retime(velocity_scale=0.5)
        assert traj.t[-1] >= shortest - 1e-9
        doses = ftarm.dose_per_point(world, scene, traj.t, traj.q)
        assert doses[pan] == pytest.approx(base_rate * traj.t[-1] / 3600.0, rel=1e-9)
        assert doses[pan] >= base_rate * shortest / 3600.0
