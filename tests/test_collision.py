"""Scenes and collision queries from Python."""

from __future__ import annotations

import json

import numpy as np
import pytest

import ftarm


@pytest.fixture(scope="module")
def paper():
    robot = ftarm.Robot.builtin("ur5")
    scene = ftarm.Scene.builtin("seed3boxes")
    return robot, scene, ftarm.CollisionWorld(robot, scene)


def test_paper_scene_start_goal_free_and_the_straight_line_collides(paper):
    _, scene, world = paper
    assert not world.in_collision(scene.start)
    assert not world.in_collision(scene.goal)
    edge = world.check_edge(scene.start, scene.goal)
    assert not edge.free
    assert edge.pair[1].startswith("box_")
    q = np.array(scene.start) + edge.s * (np.array(scene.goal) - np.array(scene.start))
    assert world.in_collision(q)


def test_batch_queries_equal_single_calls(paper):
    _, _, world = paper
    Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (300, 6))
    hits = world.in_collision(Q)
    dist = world.clearance(Q)
    assert hits.shape == (300,) and hits.dtype == bool and dist.shape == (300,)
    assert 20 < hits.sum() < 280
    for k in range(0, 300, 7):
        assert hits[k] == world.in_collision(Q[k])
        d, pair = world.clearance(Q[k])
        assert d == dist[k]
        assert (d <= 0) == hits[k]
        assert (world.colliding_pair(Q[k]) is not None) == hits[k]


def test_certified_free_edges_are_free_when_sampled_densely(paper):
    _, scene, world = paper
    rng = np.random.default_rng(1)
    proven = 0
    for _ in range(60):
        qa = np.array(scene.start) + rng.uniform(-0.5, 0.5, 6)
        qb = qa + rng.uniform(-0.3, 0.3, 6)
        if world.in_collision(qa) or world.in_collision(qb):
            continue
        if world.check_edge(qa, qb).free:
            proven += 1
            s = np.linspace(0, 1, 300)[:, None]
            assert not world.in_collision(qa + s * (qb - qa)).any()
    assert proven > 10


def test_scene_building_and_errors(tmp_path):
    scene = ftarm.Scene("cell")
    scene.add_obstacle(name="table", type="box", size=[1.0, 0.6, 0.04], position=[0.6, 0.0, -0.02])
    scene.add_obstacle(name="drum", type="cylinder", radius=0.25, length=0.8, position=[0.0, 0.7, 0.4])
    scene.add_source([0.5, 0.5, 0.2], 2e-3, name="Co-60")
    assert scene.obstacle_names == ["table", "drum"]
    assert scene.sources[0]["dose_rate_at_1m"] == 2e-3
    with pytest.raises(ftarm.SceneError, match="already"):
        scene.add_obstacle(name="table", type="sphere", radius=0.1)
    with pytest.raises(ftarm.SceneError, match=r"obstacles\[0\].*radius"):
        ftarm.Scene.from_dict({"obstacles": [{"type": "sphere", "radius": -1}]})
    with pytest.raises(ftarm.SceneError, match="unknown built-in scene"):
        ftarm.Scene.builtin("nowhere")
    path = tmp_path / "s.json"
    path.write_text(json.dumps({"obstacles": [{"type": "mesh", "file": "missing.stl"}]}))
    with pytest.raises(ftarm.SceneError, match=r"s\.json.*obstacles\[0\]\.file"):
        ftarm.Scene.from_file(path)
    robot = ftarm.Robot.builtin("ur5")
    with pytest.raises(ftarm.InputError, match=r"disabled_pairs\[0\]"):
        ftarm.CollisionWorld(robot, scene, disabled_pairs=[("base_link", "nope")])
    world = ftarm.CollisionWorld(robot, scene)
    with pytest.raises(ValueError, match="q"):
        world.in_collision(np.zeros(5))
    with pytest.raises(ValueError, match="q"):
        world.in_collision([0, 0, np.nan, 0, 0, 0])
    with pytest.raises(ftarm.InputError, match="mode"):
        world.check_edge(np.zeros(6), np.ones(6), mode="fast")
