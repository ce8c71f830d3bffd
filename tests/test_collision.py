"""Scenes and collision queries from Python."""

from __future__ import annotations

import json
from pathlib import Path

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
    with pytest.raises(ftarm.MeshError, match=r"missing\.stl.*scene .*s\.json, field obstacles\[0\]\.file") as e:
        ftarm.Scene.from_file(path)
    assert isinstance(e.value, OSError)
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


def _read_stl(path):
    """Vertices of a binary STL (numpy only), float64."""
    data = path.read_bytes()
    n = int.from_bytes(data[80:84], "little")
    rec = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    return np.frombuffer(data[84 : 84 + 50 * n], dtype=rec)["v"].reshape(-1, 3).astype(float)


def _separation(A, B, rng):
    """max over unit d of (min_b d.b - max_a d.a): the distance between conv(A) and conv(B)
    when they are apart (a lower bound for any d), refined by random search."""

    def sep(d):
        return (B @ d.T).min(0) - (A @ d.T).max(0)

    d = rng.normal(size=(4000, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    s = sep(d)
    best, best_d = s.max(), d[s.argmax()]
    step = 0.3
    for _ in range(60):
        c = best_d + step * rng.normal(size=(400, 3))
        c /= np.linalg.norm(c, axis=1)[:, None]
        s = sep(c)
        if s.max() > best:
            best, best_d = s.max(), c[s.argmax()]
        else:
            step *= 0.7
    return best


def test_link_box_distances_on_real_meshes_match_support_functions(erd_share):
    """example-robot-data's UR5 with its STL collision meshes (convex hulls) and the three
    boxes: ftarm's clearance against bounds computed here from the raw vertices alone. Lower:
    the support-function separation; upper: the nearest mesh vertex to the box."""
    base = erd_share / "example-robot-data/robots/ur_description"
    robot = ftarm.Robot.from_urdf(str(base / "urdf/ur5_robot.urdf"), package_dirs=[str(erd_share)])
    scene = ftarm.Scene.builtin("seed3boxes")
    meshes = {}
    for g in robot.geometries("collision"):
        if g["type"] == "mesh":
            meshes[g["link"]] = (g["parent_joint"], g["placement"], _read_stl(Path(g["path"])))
    links = sorted(meshes)
    every_self_pair = [(a, b) for i, a in enumerate(links) for b in links[i + 1 :]]
    others = [g["link"] for g in robot.geometries("collision") if g["type"] != "mesh"]
    every_self_pair += [(a, b) for a in others for b in links + others if a != b]
    world = ftarm.CollisionWorld(robot, scene, disabled_pairs=every_self_pair)
    boxes = []
    for o in scene.obstacles():
        T, h = np.array(o["pose"]), np.array(o["half_extents"])
        corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * h
        boxes.append((T, h, (T[:3, :3] @ corners.T).T + T[:3, 3]))
    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(12):
        q = rng.uniform(-np.pi, np.pi, 6)
        ours, pair = world.clearance(q)
        if ours <= 0.0 or pair[0] not in meshes or pair[0] == "base_link":
            continue
        joint, placement, V = meshes[pair[0]]
        X = np.eye(4) if joint == "universe" else robot.fk(q, joint)
        P = X @ placement
        A = (P[:3, :3] @ V.T).T + P[:3, 3]
        T, h, B = next(b for b, o in zip(boxes, scene.obstacles()) if o["name"] == pair[1])
        lower = _separation(A, B, rng)
        local = (T[:3, :3].T @ (A - T[:3, 3]).T).T
        upper = np.linalg.norm(np.maximum(np.abs(local) - h, 0.0), axis=1).min()
        assert lower - 1e-9 <= ours <= upper + 1e-9, (q, lower, ours, upper)
        assert ours - lower < 1e-3, (q, lower, ours)
        checked += 1
    assert checked >= 4
