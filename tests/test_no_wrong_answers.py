"""Inputs that once gave a wrong answer, a panic or an abort: each now gives the right answer or
an ftarm error that names the argument. A PanicException (a BaseException) fails these tests."""

from __future__ import annotations

import subprocess
import sys
import warnings

import numpy as np
import pytest

import ftarm

Q0 = np.array([0.3, -1.2, 1.5, -1.9, -1.57, 0.4])


@pytest.fixture(scope="module")
def paper():
    robot = ftarm.Robot.builtin("ur5")
    scene = ftarm.Scene.builtin("seed3boxes")
    world = ftarm.CollisionWorld(robot, scene)
    plan = ftarm.plan(robot, scene, world=world)
    assert plan.success
    return robot, scene, world, plan


def random_states(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, (n, 6))


def layouts(a: np.ndarray):
    """The same (N, dof) values in C order, Fortran order, as a transposed view, as a strided
    view, as a negatively strided view and as a non-contiguous slice of a larger array."""
    yield "C", np.ascontiguousarray(a)
    yield "Fortran", np.asfortranarray(a)
    yield "transposed", np.ascontiguousarray(a.T).T
    wide = np.zeros((a.shape[0], 2 * a.shape[1]))
    wide[:, ::2] = a
    yield "strided", wide[:, ::2]
    yield "reversed", np.ascontiguousarray(a[::-1])[::-1]
    tall = np.zeros((2 * a.shape[0], a.shape[1]))
    tall[::2] = a
    yield "row slice", tall[::2]


# ---------------------------------------------------------------------------------------------
# 1. Every batch call reads its arrays by their strides.


@pytest.mark.parametrize("n", [50, 20_000])  # copied, and large enough to be read in place
def test_every_batch_call_gives_the_same_answer_in_every_layout(paper, n):
    robot, scene, world, _ = paper
    q, qd, tau = random_states(n, 1), random_states(n, 2), 10 * random_states(n, 3)
    calls = {
        "gravity": lambda q, qd, t: robot.gravity(q),
        "rnea": lambda q, qd, t: robot.rnea(q, qd, t),
        "nle": lambda q, qd, t: robot.nle(q, qd),
        "aba": lambda q, qd, t: robot.aba(q, qd, t),
        "mass_matrix": lambda q, qd, t: robot.mass_matrix(q),
        "mass_matrix_inverse": lambda q, qd, t: robot.mass_matrix_inverse(q),
        "coriolis": lambda q, qd, t: robot.coriolis(q, qd),
        "fk": lambda q, qd, t: robot.fk(q),
        "jacobian": lambda q, qd, t: robot.jacobian(q),
        "manipulability": lambda q, qd, t: robot.manipulability(q),
        "energy": lambda q, qd, t: robot.energy(q, qd),
        "in_collision": lambda q, qd, t: world.in_collision(q),
        "clearance": lambda q, qd, t: world.clearance(q),
    }
    if n <= 50:  # path metrics: one path of n configurations
        calls["path_metrics"] = lambda q, qd, t: np.array(
            list(ftarm.path_metrics(world, scene, q).values())
        )
    for name, call in calls.items():
        expected = call(q, qd, tau)
        for layout, (lq, lqd, lt) in zip(
            [x[0] for x in layouts(q)],
            zip(*(list(x[1] for x in layouts(a)) for a in (q, qd, tau))),
        ):
            np.testing.assert_array_equal(
                call(lq, lqd, lt), expected, err_msg=f"{name} with {layout} inputs"
            )


def test_fortran_order_batches_match_row_by_row_answers(paper):
    robot, _, world, _ = paper
    q = random_states(200, 4)
    qf = np.asfortranarray(q)
    g = robot.gravity(qf)
    hits = world.in_collision(qf)
    for k in range(0, 200, 9):
        np.testing.assert_array_equal(g[k], robot.gravity(q[k].copy()))
        assert hits[k] == world.in_collision(q[k].copy())
    # A single state given as a strided or reversed view is read by its strides too.
    big = np.zeros((6, 3))
    big[:, 1] = Q0
    np.testing.assert_array_equal(robot.fk(big[:, 1]), robot.fk(Q0))
    np.testing.assert_array_equal(robot.fk(Q0[::-1].copy()[::-1]), robot.fk(Q0))


def test_complex_string_bool_and_object_arrays_are_refused(paper):
    robot, _, world, _ = paper
    for bad in [Q0.astype(complex) + 1j, Q0.astype(str), np.ones(6, dtype=bool), [0, 0, 0, 0, 0, "a"]]:
        with pytest.raises(ftarm.InputError, match=r"^q: "):
            robot.gravity(bad)
    with pytest.raises(ftarm.InputError, match=r"^q: expected real numbers"):
        world.in_collision(Q0.astype(np.complex64))
    with pytest.raises(ftarm.InputError, match=r"^qa: "):
        world.check_edge(Q0.astype(complex), Q0)
    # Integer arrays are numbers: converted.
    np.testing.assert_array_equal(robot.gravity(np.zeros(6, dtype=np.int32)), robot.gravity(np.zeros(6)))


# ---------------------------------------------------------------------------------------------
# 2. A world carries the scene and robot it was built for.


def test_a_world_of_another_scene_is_refused(paper):
    robot, _, world, _ = paper
    table = ftarm.Scene.builtin("indoor_table")
    with pytest.raises(ftarm.InputError, match=r"^world: the world was built for the obstacles \[box_small"):
        ftarm.plan(robot, table, world=world)
    # The same scene rebuilt (equal obstacles) is accepted; a source added later is fine too.
    again = ftarm.Scene.builtin("seed3boxes")
    again.add_source([0.4, 0.0, 0.5], 1.0)
    assert ftarm.plan(robot, again, world=world).success
    # Every call that takes a world and a scene checks them.
    res = ftarm.plan(robot, again, world=world)
    with pytest.raises(ftarm.InputError, match=r"^scene: "):
        res.metrics(table)
    with pytest.raises(ftarm.InputError, match=r"^scene: "):
        res.smooth().metrics(world, table)
    with pytest.raises(ftarm.InputError, match=r"^scene: "):
        res.smooth().retime().accumulated_dose(world, table)
    with pytest.raises(ftarm.InputError, match=r"^scene: "):
        ftarm.path_metrics(world, table, res.path)


def test_a_world_of_another_robot_is_refused(paper):
    robot, scene, world, _ = paper
    other = ftarm.Robot.from_urdf_string(
        ftarm.builtin_urdf("ur5").replace('xyz="0.0 0.0 0.089159"', 'xyz="0.0 0.0 0.2"')
    )
    assert other.joint_names == robot.joint_names
    with pytest.raises(ftarm.InputError, match=r"^world: built for robot"):
        ftarm.plan(other, scene, world=world)
    with pytest.raises(ftarm.InputError, match=r"^world: built for robot"):
        ftarm.plan(other, scene).smooth().metrics(world, scene)
    # Another gravity changes no collision query: accepted.
    tilted = robot.with_gravity([0.0, 0.0, -9.7])
    assert ftarm.plan(tilted, scene, world=world).success


def test_padding_with_a_world_is_checked(paper):
    robot, scene, world, _ = paper
    for bad in [float("nan"), -0.5, 1.0]:
        with pytest.raises(ftarm.InputError, match=r"^padding: "):
            ftarm.plan(robot, scene, world=world, padding=bad)
    assert ftarm.plan(robot, scene, world=world, padding=0.0).success
    for bad in [float("nan"), -0.5, 1e9]:
        with pytest.raises(ftarm.InputError, match=r"^padding: "):
            ftarm.plan(robot, scene, padding=bad)


# ---------------------------------------------------------------------------------------------
# 3. SimResult.metrics(start).


def test_metrics_start_applies_to_every_metric(paper):
    robot, _, _, plan = paper
    r = ftarm.simulate(robot, plan.smooth().retime(), controller="pid", payload=2.0)
    m = r.metrics(start=1.0)
    late = r.t >= 1.0
    by_hand = np.sqrt(np.mean((r.q[late] - r.q_ref[late]) ** 2, axis=0))
    np.testing.assert_allclose(m["rms_error"], by_hand, rtol=1e-12)
    assert not np.allclose(m["rms_error"], r.metrics()["rms_error"])
    np.testing.assert_allclose(m["max_error"], np.abs(r.q[late] - r.q_ref[late]).max(axis=0))
    for bad in [float("nan"), float("inf"), r.t[-1] + 1.0]:
        with pytest.raises(ftarm.InputError, match=r"^start: "):
            r.metrics(start=bad)


# ---------------------------------------------------------------------------------------------
# 4. Attenuation.


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -1.0])
def test_non_finite_or_negative_attenuation_is_refused_everywhere(paper, bad):
    robot, scene, world, plan = paper
    hot = ftarm.Scene.builtin("seed3boxes")
    hot.add_source([0.4, 0.0, 0.5], 1.0)
    for call in [
        lambda: plan.metrics(hot, attenuation=bad),
        lambda: plan.smooth().metrics(world, hot, attenuation=bad),
        lambda: ftarm.path_metrics(world, hot, plan.path, attenuation=bad),
        lambda: plan.smooth().retime().accumulated_dose(world, hot, attenuation=bad),
        lambda: ftarm.plan(robot, hot, world=world, attenuation=bad),
    ]:
        with pytest.raises(ftarm.InputError, match=r"^attenuation: "):
            call()


# ---------------------------------------------------------------------------------------------
# 5. Unknown keys.


def test_a_typo_in_a_fault_is_an_error(paper):
    robot, _, _, plan = paper
    traj = plan.smooth().retime()
    with pytest.raises(ftarm.InputError, match=r"^faults\[0\]\.onest: unknown field"):
        ftarm.simulate(robot, traj, faults=[{"kind": "additive", "joint": 1, "onest": 1.0, "magnitude": 20}])
    # A key of another kind or profile is unknown too.
    with pytest.raises(ftarm.InputError, match=r"^faults\[1\]\.rho: not a value of"):
        ftarm.simulate(
            robot,
            traj,
            faults=[
                {"kind": "locked", "joint": 0, "onset": 0.5},
                {"kind": "additive", "joint": 1, "magnitude": 5.0, "rho": 0.5},
            ],
        )
    with pytest.raises(ftarm.InputError, match=r"^faults\[0\]\.duration: not a value of"):
        ftarm.simulate(robot, traj, faults=[{"kind": "additive", "joint": 1, "magnitude": 5.0, "duration": 1.0}])
    with pytest.raises(ftarm.InputError, match=r"^faults\[0\]\.magnitude: expected a real number"):
        ftarm.simulate(robot, traj, faults=[{"kind": "additive", "joint": 1, "magnitude": 5 + 1j}])
    # The documented keys are all accepted.
    ftarm.simulate(
        robot,
        traj,
        faults=[{"kind": "sensor", "joint": 2, "onset": 0.5, "alpha": 0.1, "beta": 0.01, "profile": "intermittent", "period": 0.2, "duty": 0.5}],
    )


@pytest.mark.parametrize(
    "doc, field",
    [
        ({"obstacels": []}, r"obstacels"),
        ({"obstacles": [{"type": "sphere", "radius": 0.1, "positon": [0, 0, 1]}]}, r"obstacles\[0\]\.positon"),
        ({"obstacles": [{"type": "sphere", "radius": 0.1, "half_extents": [1, 1, 1]}]}, r"obstacles\[0\]\.half_extents"),
        ({"obstacles": [{"size": [1, 1, 1], "half_extents": [1, 1, 1]}]}, r"obstacles\[0\]\.size"),
        ({"obstacles": [{"size": [1, 1, 1], "position": [0, 0, 1], "pose": np.eye(4).tolist()}]}, r"obstacles\[0\]\.position"),
        ({"sources": [{"position": [0, 0, 1], "dose_rate_at_1m": 1.0, "activity": 3}]}, r"sources\[0\]\.activity"),
        ({"name": 3}, r"name"),
        ({"obstacles": [{"type": "sphere", "radius": float("nan")}]}, r"obstacles\[0\]\.radius"),
        ({"sources": [{"position": [0, float("inf"), 1], "dose_rate_at_1m": 1.0}]}, r"sources\[0\]\.position\[1\]"),
        ({"obstacles": [{"type": "mesh", "file": "x.stl", "scale": [1, 0, 1]}]}, r"obstacles\[0\]\.scale"),
        ({"obstacles": [{"type": "mesh", "file": "x.stl", "convex": "yes"}]}, r"obstacles\[0\]\.convex"),
    ],
)
def test_scene_dicts_name_the_field_at_fault(doc, field):
    with pytest.raises(ftarm.SceneError, match=rf"^scene: {field}"):
        ftarm.Scene.from_dict(doc)


def test_scene_dicts_take_numpy_values():
    s = ftarm.Scene.from_dict(
        {"obstacles": [{"type": "box", "size": np.array([0.2, 0.2, 0.2]), "position": np.zeros(3) + np.float64(0.5)}]}
    )
    np.testing.assert_allclose(s.obstacles()[0]["half_extents"], [0.1, 0.1, 0.1])


# ---------------------------------------------------------------------------------------------
# 6. Padding of the robot against itself.


def test_obstacle_padding_does_not_make_the_arm_collide_with_itself(paper):
    robot, scene, _, _ = paper
    for padding in [0.003, 0.02, 0.05]:
        w = ftarm.CollisionWorld(robot, scene, padding=padding)
        assert not w.in_collision(scene.start), padding
        assert w.self_padding == 0.0
    # Padding still keeps the arm away from obstacles: a floor below the base.
    floor = ftarm.Scene.from_dict({"obstacles": [{"name": "floor", "size": [4, 4, 0.1], "position": [0, 0, -0.1]}]})
    d = ftarm.path_metrics(ftarm.CollisionWorld(robot, floor), floor, Q0[None])["min_clearance"]
    assert 0 < d < 0.1
    assert not ftarm.CollisionWorld(robot, floor, padding=d - 1e-4).in_collision(Q0)
    w = ftarm.CollisionWorld(robot, floor, padding=d + 1e-4)
    assert w.in_collision(Q0) and w.colliding_pair(Q0)[1] == "floor"


def test_self_padding_that_makes_every_configuration_collide_is_refused(paper):
    robot, _, _, _ = paper
    with pytest.raises(ftarm.InputError, match=r"^self_padding: links 'base_link' and 'upper_arm_link'"):
        ftarm.CollisionWorld(robot, self_padding=0.003)
    # A robot pair within 1 mm at some configurations only is checked, not refused.
    w = ftarm.CollisionWorld(robot, self_padding=0.002)
    assert not w.in_collision(Q0)


# ---------------------------------------------------------------------------------------------
# 7. Inertias.


def urdf_with_inertia(ixx: float, iyy: float, izz: float, ixy: float = 0.0) -> str:
    return f"""<robot name="one">
  <link name="base"/>
  <link name="arm"><inertial><mass value="1"/><origin xyz="0.1 0 0"/>
    <inertia ixx="{ixx}" ixy="{ixy}" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


def test_impossible_inertias_are_refused_and_odd_ones_warned_of():
    with pytest.raises(ftarm.UrdfError, match=r"link 'arm' inertial: the inertia matrix is not positive semi-definite"):
        ftarm.Robot.from_urdf_string(urdf_with_inertia(-0.1, 0.1, 0.1))
    # Positive diagonal, yet not positive semi-definite.
    with pytest.raises(ftarm.UrdfError, match=r"not positive semi-definite"):
        ftarm.Robot.from_urdf_string(urdf_with_inertia(0.1, 0.1, 0.1, ixy=0.2))
    with pytest.warns(ftarm.UrdfWarning, match=r"link 'arm': .* triangle inequality"):
        r = ftarm.Robot.from_urdf_string(urdf_with_inertia(0.01, 0.01, 0.05))
    assert r.dof == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ftarm.Robot.from_urdf_string(urdf_with_inertia(0.01, 0.01, 0.015))
        ftarm.Robot.builtin("ur5")


# ---------------------------------------------------------------------------------------------
# 8. Absurd options.


def test_mpc_weights_the_solver_cannot_handle_are_refused(paper):
    robot, _, _, plan = paper
    traj = plan.smooth().retime()
    for w, k in [((1e300, 0, 1e-300), 0), ((1.0, 0.0, 1e-300), 2), ((1e14, 0.0, 1e-3), 0)]:
        with pytest.raises(ftarm.InputError, match=rf"^mpc_weights\[{k}\]: .* outside the range"):
            ftarm.simulate(robot, traj, controller="mpc", mpc_weights=w)
    with pytest.raises(ftarm.InputError, match=r"^mpc_weights: expected shape \[3\]"):
        ftarm.simulate(robot, traj, controller="mpc", mpc_weights=(1, 0))
    with pytest.raises(ftarm.InputError, match=r"^elm_hidden: at most"):
        ftarm.simulate(robot, traj, controller="ntsm", diagnosis=True, elm_hidden=10**7)


# ---------------------------------------------------------------------------------------------
# 9. Panics.


@pytest.mark.parametrize("size", [1e100, 1e200])
@pytest.mark.parametrize("kind", ["box", "cylinder", "capsule", "sphere"])
def test_geometry_beyond_the_stated_bound_is_refused(kind, size):
    keys = {"box": {"half_extents": [size] * 3}, "sphere": {"radius": size}}.get(kind, {"radius": size, "length": size})
    with pytest.raises(ftarm.SceneError, match=r"at most 1000"):
        ftarm.Scene.from_dict({"obstacles": [{"type": kind, **keys}]})
    with pytest.raises(ftarm.SceneError, match=r"beyond 1000"):
        ftarm.Scene.from_dict({"obstacles": [{"type": "sphere", "radius": 0.1, "position": [size, 0, 0]}]})


def test_large_geometry_within_the_bound_answers_consistently(paper):
    robot = paper[0]
    # A 1 km box whose top is the plane of a 2 m box's top: the same answers.
    q = np.array([0.0, -1.57, 0.0, -1.57, 0.0, 0.0])
    answers = []
    for half in [1.0, 500.0]:
        scene = ftarm.Scene.from_dict({"obstacles": [{"type": "box", "half_extents": [half] * 3, "position": [0, 0, -half - 0.05]}]})
        w = ftarm.CollisionWorld(robot, scene)
        d = ftarm.path_metrics(w, scene, q[None])["min_clearance"]
        answers.append((d, w.clearance(q)[0], w.in_collision(q)))
        assert ftarm.CollisionWorld(robot, scene, padding=d + 1e-6).in_collision(q)
    (d1, c1, hit1), (d2, c2, hit2) = answers
    assert 0 < d1 < 0.05 and abs(d1 - d2) < 1e-9 and abs(c1 - c2) < 1e-9 and hit1 == hit2 == False


def test_a_path_at_rest_smooths_samples_and_retimes(paper):
    robot, scene, world, _ = paper
    for kwargs in [{}, {"planner": "sa"}, {"space": "workspace"}]:
        res = ftarm.plan(robot, scene, start=scene.start, goal=scene.start, world=world, **kwargs)
        assert res.success
        for smoothed in [res.smooth_tool(), res.smooth()]:
            samples = smoothed.sample(0.01)
            assert samples.shape == (1, 6)
            np.testing.assert_array_equal(samples[0], scene.start)
            traj = smoothed.retime()
            assert traj.q.shape[1] == 6
            np.testing.assert_array_equal(traj.q[-1], scene.start)


def test_robots_without_moving_joints_are_refused_with_a_reason(paper):
    robot, scene, _, plan = paper
    with pytest.raises(ftarm.InputError, match=r"^locked: every joint would be locked"):
        robot.reduced(robot.joint_names, Q0)
    fixed = ftarm.Robot.from_urdf_string('<robot name="r"><link name="a"/><link name="b"/><joint name="f" type="fixed"><parent link="a"/><child link="b"/></joint></robot>')
    assert fixed.dof == 0
    with pytest.raises(ftarm.InputError, match=r"^robot: has no moving joints"):
        ftarm.plan(fixed, scene, start=[], goal=[])
    with pytest.raises(ftarm.InputError, match=r"^robot: has no moving joints"):
        ftarm.simulate(fixed, plan.smooth().retime())


# ---------------------------------------------------------------------------------------------
# 10. Steps so fine that the answer would not fit in memory.


def test_steps_too_fine_for_memory_are_refused_with_the_figure(paper):
    robot, scene, world, plan = paper
    smoothed = plan.smooth()
    traj = smoothed.retime()
    calls = [
        (lambda: world.check_edge(scene.start, scene.goal, mode="sampled", resolution=1e-12), "resolution"),
        (lambda: smoothed.sample(1e-12), "step"),
        (lambda: smoothed.tool_path(1e-12), "step"),
        (lambda: plan.metrics(scene, step=1e-12), "step"),
        (lambda: smoothed.metrics(world, scene, step=1e-12), "step"),
        (lambda: smoothed.retime(velocity_scale=1e-9), "dt"),
        (lambda: smoothed.retime(dt=1e-9), "dt"),
        (lambda: plan.retime(dt=1e-9), "dt"),
        (lambda: plan.smooth_tool(spacing=1e-9), "spacing"),
        (lambda: ftarm.simulate(robot, traj, settle=1e4), "dt"),
        (lambda: ftarm.simulate(robot, traj, dt=1e-7), "dt"),
    ]
    for call, arg in calls:
        with pytest.raises(ftarm.InputError, match=rf"^{arg}: .*(samples|resolution of at least)"):
            call()


def test_the_bounds_leave_ordinary_work_alone(paper):
    robot, scene, world, plan = paper
    smoothed = plan.smooth()
    assert smoothed.sample(1e-4).shape[0] > 1000
    assert len(smoothed.retime(dt=1e-4)) > 1000
    qa = np.array(scene.start)
    assert world.check_edge(qa, qa + 0.01, mode="sampled", resolution=1e-5).evaluations > 100


def test_tool_path_steps_are_checked_as_sample_steps_are(paper):
    _, _, _, plan = paper
    smoothed = plan.smooth()
    for bad in [0.0, -1.0, float("nan")]:
        with pytest.raises(ftarm.InputError, match=r"^step: "):
            smoothed.tool_path(bad)
        with pytest.raises(ftarm.InputError, match=r"^step: "):
            smoothed.sample(bad)
    np.testing.assert_allclose(smoothed.tool_path(0.05), robot_tool(paper[0], smoothed.sample(0.05)))


def robot_tool(robot, q):
    return robot.fk(q)[:, :3, 3]


def test_the_process_survives_every_input_of_this_kind(paper):
    """Run the allocation-heavy calls in a child process: an abort there ("memory allocation of
    N bytes failed") would kill the interpreter rather than raise."""
    code = """
import ftarm, numpy as np
r = ftarm.Robot.builtin(); s = ftarm.Scene.builtin("seed3boxes"); w = ftarm.CollisionWorld(r, s)
p = ftarm.plan(r, s, world=w); sm = p.smooth()
n = 0
for f in [lambda: w.check_edge(s.start, s.goal, mode="sampled", resolution=1e-12),
          lambda: sm.sample(1e-12), lambda: p.metrics(s, step=1e-12),
          lambda: sm.retime(velocity_scale=1e-9), lambda: sm.retime(dt=1e-9),
          lambda: p.smooth_tool(spacing=1e-9), lambda: ftarm.simulate(r, sm.retime(), dt=1e-7)]:
    try:
        f()
    except ftarm.InputError:
        n += 1
print(n)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip() == "7"


# ---------------------------------------------------------------------------------------------
# Also.


def test_tuples_of_the_wrong_length_raise_ftarm_errors(paper):
    robot, scene, world, plan = paper
    with pytest.raises(ftarm.InputError, match=r"^weights: expected shape \[3\]"):
        ftarm.plan(robot, scene, world=world, weights=(0.5, 0.5))
    with pytest.raises(ftarm.InputError, match=r"^weights\[1\] is not finite"):
        ftarm.plan(robot, scene, world=world, weights=(0.5, float("nan"), 0.5))
    with pytest.raises(ftarm.InputError, match=r"^payload_offset: "):
        ftarm.simulate(robot, plan.smooth().retime(), payload=1.0, payload_offset=(0, 0))
    with pytest.raises(ftarm.InputError, match=r"^position: "):
        ftarm.Scene().add_source([0, 0], 1.0)
    with pytest.raises(ftarm.InputError, match=r"^kp: expected shape \[6\]"):
        ftarm.simulate(robot, plan.smooth().retime(), kp=[1.0] * 5)
    with pytest.raises(ftarm.InputError, match=r"^velocity_limits: "):
        plan.smooth().retime(velocity_limits=[1.0] * 5)


def test_the_elm_with_a_controller_that_cannot_use_it_says_so(paper):
    robot, _, _, plan = paper
    with pytest.raises(ftarm.InputError, match=r"^elm_hidden: .*sliding-mode controllers .*not by 'ct'"):
        ftarm.simulate(robot, plan.smooth().retime(), controller="ct", diagnosis=True, elm_hidden=32)


def test_reduced_refuses_repeated_joints_and_positions_outside_the_limits(paper):
    robot = paper[0]
    with pytest.raises(ftarm.InputError, match=r"^locked\[1\]: joint 'elbow_joint' is named twice"):
        robot.reduced(["elbow_joint"] * 2, Q0)
    q = Q0.copy()
    q[2] = 10.0
    with pytest.raises(ftarm.InputError, match=r"^q_ref\[2\]: joint 'elbow_joint' would be locked at 10"):
        robot.reduced(["elbow_joint"], q)
    # A position outside the limits of a joint that stays free is not the lock's business.
    q = Q0.copy()
    q[0] = 10.0
    assert robot.reduced(["elbow_joint"], q).dof == 5


def test_mesh_scale_zero_is_refused_in_urdfs(tmp_path):
    stl = tmp_path / "tri.stl"
    stl.write_text("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n")
    urdf = f"""<robot name="m"><link name="a"><collision><geometry><mesh filename="{stl}" scale="1 0 1"/></geometry></collision></link></robot>"""
    with pytest.raises(ftarm.UrdfError, match=r"mesh scale .* must be finite and non-zero"):
        ftarm.Robot.from_urdf_string(urdf)


def test_planner_resolution_and_time_limit_are_checked_for_every_planner(paper):
    robot, scene, world, _ = paper
    for planner in ["iastar", "astar", "rrt", "rrtconnect", "sa", "teb"]:
        for bad in [0.0, -0.1, float("nan"), 1e-9]:
            with pytest.raises(ftarm.InputError, match=r"^resolution: "):
                ftarm.plan(robot, scene, world=world, planner=planner, resolution=bad)
        for bad in [0.0, -1.0, float("inf"), float("nan")]:
            with pytest.raises(ftarm.InputError, match=r"^time_limit: "):
                ftarm.plan(robot, scene, world=world, planner=planner, time_limit=bad)


# ---------------------------------------------------------------------------------------------
# The same kinds of fault, found elsewhere in the API.


@pytest.mark.parametrize("weights", [(0, 0, 1), (0, 1, 0), (0, 0.5, 0.5), (0.05, 0.95, 0)])
def test_the_workspace_search_without_much_length_term_answers_without_a_panic(paper, weights):
    """The grid cells of nodes pushed after a goal node were once read one off (a panic when
    the search went on past it): every weight triple now gives a valid path or a reason."""
    robot, scene, world, _ = paper
    res = ftarm.plan(robot, scene, world=world, space="workspace", weights=weights, time_limit=20.0)
    if not res.success:
        assert res.reason and res.path.shape == (0, 6)
        return
    path = res.path
    np.testing.assert_array_equal(path[0], scene.start)
    np.testing.assert_array_equal(path[-1], scene.goal)
    assert all(world.check_edge(a, b).free for a, b in zip(path[:-1], path[1:]))


def test_scene_dicts_that_contain_themselves_are_refused():
    d = {"obstacles": []}
    d["obstacles"].append(d)
    with pytest.raises(ftarm.SceneError, match=r"nested more than"):
        ftarm.Scene.from_dict(d)
    x: dict = {}
    x["x"] = x
    with pytest.raises(ftarm.SceneError, match=r"nested more than"):
        ftarm.Scene().add_obstacle(type="sphere", radius=0.1, position=x)
    deep: list = []
    for _ in range(20000):
        deep = [deep]
    with pytest.raises(ftarm.SceneError, match=r"nested more than"):
        ftarm.Scene.from_dict({"obstacles": deep})


def test_rrt_connect_stops_at_its_time_limit_however_short_its_steps(paper):
    robot, scene, world, _ = paper
    res = ftarm.plan(robot, scene, world=world, planner="rrtconnect", range=1e-4, time_limit=0.2)
    assert res.stats["planning_time"] < 0.2 + 1.0
    with pytest.raises(ftarm.InputError, match=r"^range: must be finite and at least 0.0001"):
        ftarm.plan(robot, scene, world=world, planner="rrtconnect", range=1e-12)


def test_ik_bounds_its_work_and_reports_the_errors_of_what_it_returns(paper):
    robot = paper[0]
    target = robot.fk(Q0)
    with pytest.raises(ftarm.InputError, match=r"^max_iterations: \(restarts \+ 1\) x max_iterations"):
        robot.ik(target, restarts=10000, max_iterations=100000)
    flipped = target.copy()
    flipped[:3, :3] = flipped[:3, :3] @ np.diag([1.0, -1.0, -1.0])
    for position_only in [False, True]:
        pose = flipped[:3, 3] if position_only else flipped
        r = robot.ik(pose, max_iterations=1, restarts=0, position_only=position_only)
        assert not r.success
        reached = robot.fk(r.q)
        assert r.position_error == pytest.approx(np.linalg.norm(reached[:3, 3] - flipped[:3, 3]), abs=1e-12)


def test_monitor_options_cannot_wrap_around(paper):
    robot, _, _, plan = paper
    traj = plan.smooth().retime()
    for key in ["persistence", "classify_after"]:
        with pytest.raises(ftarm.InputError, match=rf"^diagnosis\.{key}: window \+ persistence"):
            ftarm.simulate(robot, traj, controller="ntsm", diagnosis={key: 2**63 - 1})
        # Past a 64-bit integer it is refused as it is read.
        with pytest.raises(ftarm.InputError, match=rf"^diagnosis\.{key}: the integer \d+ is out of range"):
            ftarm.simulate(robot, traj, controller="ntsm", diagnosis={key: 2**64 - 1})


def test_robots_without_moving_joints_answer_every_row_of_a_batch(paper):
    scene = paper[1]
    fixed = ftarm.Robot.from_urdf_string(
        '<robot name="r"><link name="a"><collision><geometry><sphere radius="0.1"/></geometry></collision></link></robot>'
    )
    w = ftarm.CollisionWorld(fixed, scene)
    q = np.zeros((3, 0))
    assert w.in_collision(q).shape == (3,) and not w.in_collision(q).any()
    assert w.clearance(q).shape == (3,)
    assert ftarm.path_metrics(w, scene, q)["samples"] == 3


def test_a_failed_plan_has_no_metrics(paper):
    robot, scene, world, _ = paper
    res = ftarm.plan(robot, scene, world=world, max_expansions=0)
    assert not res.success
    with pytest.raises(ftarm.PlanningError, match=r"^metrics: there is no path"):
        res.metrics(scene)


def test_dose_rates_are_bounded_so_doses_stay_finite():
    with pytest.raises(ftarm.SceneError, match=r"^scene: sources\[0\]\.dose_rate_at_1m: must be 0 to 1e6"):
        ftarm.Scene().add_source([0.5, 0, 0.3], 1e308)
    with pytest.raises(ftarm.SceneError, match=r"^scene: background_dose_rate: must be 0 to 1e6"):
        ftarm.Scene.from_dict({"background_dose_rate": 1e308})


def ur5_urdf_with(old: str, new: str) -> str:
    text = ftarm.builtin_urdf("ur5")
    assert old in text
    return text.replace(old, new, 1)


def test_urdf_values_that_would_be_used_silently_are_refused_or_warned_of(paper):
    scene = paper[1]
    lift = '<limit effort="150.0" lower="-6.28318530718" upper="6.28318530718" velocity="3.15"/><dynamics damping="0.0" friction="0.0"/>'
    for dyn, msg in [('damping="-5" friction="0.0"', "damping=-5"), ('damping="nan" friction="0.0"', "damping=NaN"), ('damping="0.0" friction="-5"', "friction=-5")]:
        with pytest.raises(ftarm.UrdfError, match=rf"joint 'shoulder_pan_joint': dynamics {msg}"):
            ftarm.Robot.from_urdf_string(ur5_urdf_with(lift, lift.replace('damping="0.0" friction="0.0"', dyn)))
    with pytest.raises(ftarm.UrdfError, match=r"origin xyz .* lies beyond 1000 m"):
        ftarm.Robot.from_urdf_string(ur5_urdf_with('xyz="0.0 0.0 0.089159"', 'xyz="0.0 1e20 0.089159"'))
    with pytest.warns(ftarm.UrdfWarning, match=r"joint 'shoulder_pan_joint': <mimic"):
        ftarm.Robot.from_urdf_string(ur5_urdf_with(lift, lift + '<mimic joint="elbow_joint"/>'))
    # No velocity limit in the URDF: retiming says which joint, instead of naming an argument
    # the user never gave.
    free = ftarm.Robot.from_urdf_string(ur5_urdf_with(lift, lift.replace('velocity="3.15"', 'velocity="0"')))
    res = ftarm.plan(free, scene)
    with pytest.raises(ftarm.InputError, match=r"^velocity_limits: joint 'shoulder_pan_joint' has no velocity limit"):
        res.smooth().retime()
    assert res.smooth().retime(velocity_limits=[3.0] * 6).duration > 0


@pytest.mark.parametrize("planner", ["iastar", "astar", "rrt", "rrtconnect", "sa", "teb"])
def test_every_planner_returns_the_one_configuration_path_when_start_is_goal(paper, planner):
    robot, scene, world, _ = paper
    res = ftarm.plan(robot, scene, start=scene.start, goal=scene.start, world=world, planner=planner)
    assert res.success and res.path.shape == (1, 6)
    assert res.stats["joint_length"] == 0.0
    smoothed = res.smooth()
    assert smoothed.stats["length"] == 0.0 and smoothed.stats["max_curvature"] == 0.0
    np.testing.assert_array_equal(res.retime().q[-1], scene.start)
    if planner == "teb":
        np.testing.assert_array_equal(res.times, [0.0])


def test_negative_whole_numbers_are_ftarm_errors_naming_the_argument(paper):
    robot, scene, world, plan = paper
    traj = plan.smooth().retime()
    calls = {
        "seed": [lambda: ftarm.plan(robot, scene, world=world, seed=-1), lambda: ftarm.simulate(robot, traj, seed=-1),
                 lambda: ftarm.ilc(robot, traj, seed=-1), lambda: robot.ik(robot.fk(Q0), seed=-1)],
        "max_expansions": [lambda: ftarm.plan(robot, scene, world=world, max_expansions=-1)],
        "max_samples": [lambda: ftarm.plan(robot, scene, world=world, planner="rrt", max_samples=-1)],
        "trials": [lambda: ftarm.ilc(robot, traj, trials=-1)],
        "max_iterations": [lambda: robot.ik(robot.fk(Q0), max_iterations=-1)],
        "elm_hidden": [lambda: ftarm.simulate(robot, traj, controller="smc", observer_gain=[50.0] * 6, elm_hidden=-1)],
        "mpc_horizon": [lambda: ftarm.simulate(robot, traj, controller="mpc", mpc_horizon=-1)],
    }
    for arg, fs in calls.items():
        for f in fs:
            with pytest.raises(ftarm.InputError, match=rf"^{arg}: must be a whole number"):
                f()
    # A float is the wrong type: a TypeError that names the argument.
    with pytest.raises(TypeError, match=r"argument 'seed'"):
        ftarm.plan(robot, scene, world=world, seed=1.5)
    # A keyword left out is the options' default: the keyword form is the options form.
    by_keywords = ftarm.plan(robot, scene, world=world, planner="rrtconnect")
    by_options = ftarm.plan(robot, scene, world=world, planner=ftarm.RrtConnectOptions())
    assert ftarm.RrtConnectOptions().seed == 0 and ftarm.IastarOptions().max_expansions == 200_000
    assert np.array_equal(by_keywords.path, by_options.path)


def test_other_malformed_arguments_name_themselves(paper):
    robot, scene, world, plan = paper
    with pytest.raises(ftarm.InputError, match=r"^disabled_pairs\[0\]: expected a pair of link names"):
        ftarm.CollisionWorld(robot, scene, disabled_pairs=[("a", "b", "c")])
    with pytest.raises(ftarm.InputError, match=r"^workspace_resolution: "):
        ftarm.plan(robot, scene, world=world, space="workspace", workspace_resolution=0.0)
    traj = plan.smooth().retime()
    with pytest.raises(ftarm.InputError, match=r"^ki: not an option of the 'ct' controller"):
        ftarm.simulate(robot, traj, ki=[1.0] * 6)
    with pytest.raises(ftarm.InputError, match=r"^st_k1: not an option of the 'smc' controller without switching='super_twisting'"):
        ftarm.simulate(robot, traj, controller="smc", st_k1=[1.0] * 6)
    with pytest.raises(ftarm.InputError, match=r"^payload_offset: given without a payload"):
        ftarm.simulate(robot, traj, payload_offset=[0.0, 0.0, 0.1])


def test_no_panic_crosses_the_ffi_on_the_inputs_that_used_to_panic(paper):
    """Each call either answers or raises an ftarm.Error; a PanicException (a BaseException
    subclass, so not caught by `except Exception`) is a failure."""
    robot, scene, world, plan = paper
    traj = plan.smooth().retime()
    looped: dict = {"obstacles": []}
    looped["obstacles"].append(looped)
    calls = [
        lambda: ftarm.Scene.from_dict({"obstacles": [{"type": "box", "half_extents": [1e200] * 3}]}),
        lambda: ftarm.Scene.from_dict({"obstacles": [{"type": "cylinder", "radius": 1e200, "length": 1.0}]}),
        lambda: ftarm.Scene.from_dict({"obstacles": [{"type": "capsule", "radius": 1e100, "length": 1e100}]}),
        lambda: ftarm.plan(robot, scene, start=scene.start, goal=scene.start, world=world).smooth_tool(),
        lambda: ftarm.plan(robot, scene, start=scene.start, goal=scene.start, world=world, planner="sa").smooth_tool(),
        lambda: ftarm.plan(robot, scene, start=scene.start, goal=scene.start, world=world, space="workspace").smooth_tool(),
        lambda: robot.reduced(robot.joint_names, Q0),
        lambda: ftarm.plan(robot, scene, world=world, space="workspace", weights=(0, 0, 1), time_limit=20.0),
        lambda: ftarm.simulate(robot, traj, controller="mpc", mpc_weights=(1e300, 0, 1e-300)),
        lambda: ftarm.Scene.from_dict(looped),
        lambda: ftarm.simulate(robot, traj, controller="ntsm", diagnosis={"persistence": 2**64 - 1}),
    ]
    for k, call in enumerate(calls):
        try:
            call()
        except ftarm.Error:
            pass
        except BaseException as e:  # noqa: BLE001 - a panic is what this test is about
            pytest.fail(f"call {k} raised {type(e).__module__}.{type(e).__name__}: {e}")


# ---------------------------------------------------------------------------------------------
# Found in a second sweep: files, batch sizes, worlds of many shapes, the CLI, the helpers.


def test_deeply_nested_urdfs_are_refused_quickly():
    deep = '<robot name="r"><link name="a"/>' + "<a>" * 50000 + "</a>" * 50000 + "</robot>"
    with pytest.raises(ftarm.UrdfError, match=r"nested more than 256 deep"):
        ftarm.Robot.from_urdf_string(deep)


def test_files_too_large_to_read_are_refused_before_reading(tmp_path):
    big = tmp_path / "big.urdf"
    with open(big, "wb") as f:  # sparse: 300 MiB on paper, nothing on disk
        f.truncate(300 * 1024 * 1024)
    with pytest.raises(ftarm.UrdfFileError, match=r"beyond the 256 MiB"):
        ftarm.Robot.from_urdf(big)
    scene = tmp_path / "big.json"
    scene.symlink_to(big)
    with pytest.raises(ftarm.SceneError, match=r"beyond the 256 MiB"):
        ftarm.Scene.from_file(scene)
    stl = tmp_path / "big.stl"
    stl.symlink_to(big)
    with pytest.raises(ftarm.MeshError, match=r"beyond the 256 MiB"):
        ftarm.Scene.from_dict({"obstacles": [{"type": "mesh", "file": str(stl)}]})


def test_batches_too_large_for_memory_are_refused_before_allocating(paper):
    robot, _, world, _ = paper
    huge = np.broadcast_to(np.zeros(6), (2 * 10**8, 6))
    with pytest.raises(ftarm.InputError, match=r"^q: a batch of 200000000 rows would need"):
        robot.gravity(huge)
    with pytest.raises(ftarm.InputError, match=r"^q: a batch of 200000000 rows"):
        world.in_collision(huge)
    # Inputs that fit, results that would not: a Jacobian is 36 values a row.
    with pytest.raises(ftarm.InputError, match=r"^q: the results of 10000000 rows would need"):
        robot.jacobian(np.broadcast_to(np.zeros(6), (10**7, 6)))


def test_a_world_of_many_obstacles_stays_small(paper):
    robot = paper[0]
    spheres = [{"name": f"s{i}", "type": "sphere", "radius": 0.01, "position": [2 + 0.03 * (i % 100), 0.03 * (i // 100), 0.5]} for i in range(20000)]
    world = ftarm.CollisionWorld(robot, ftarm.Scene.from_dict({"obstacles": spheres}))
    assert not world.in_collision(np.zeros(6))
    assert len(world.checked_pairs) > 20000 * 8


def test_the_cli_stops_quietly_when_its_reader_goes_away():
    for args in ["describe", "run"]:
        out = subprocess.run(f"{sys.executable} -m ftarm {args} | head -1", shell=True, capture_output=True, text=True, timeout=120)
        first = "robot ur5" if args == "describe" else "hotcell"
        assert out.stdout.startswith(first) and "Traceback" not in out.stderr, out.stderr


def test_the_benchmark_helpers_refuse_bad_arguments():
    from ftarm import plots, scenarios

    for seeds in [0, -3, 2.5, True]:
        with pytest.raises(ftarm.InputError, match=r"^seeds: "):
            scenarios.fault_tolerance(seeds=seeds)
    with pytest.raises(ftarm.InputError, match=r"^controllers: "):
        scenarios.fault_tolerance(seeds=1, controllers={})
    with pytest.raises(ftarm.InputError, match=r"^controllers\['x'\]\.seed: set by the benchmark"):
        scenarios.fault_tolerance(seeds=1, controllers={"x": {"seed": 3}})
    with pytest.raises(ftarm.InputError, match=r"^controller: unknown 'nope'"):
        scenarios.false_alarms(seeds=1, controller="nope")
    for draw in [plots.tracking_error_figure, plots.tool_deviation_figure]:
        with pytest.raises(ftarm.InputError, match=r"^runs: "):
            draw({})


def test_more_values_out_of_their_domain(paper, tmp_path):
    robot, scene, world, plan = paper
    traj = plan.smooth().retime()
    with pytest.raises(ftarm.InputError, match=r"^elm_hidden: at most 2048"):
        ftarm.simulate(robot, traj, controller="smc", observer_gain=[50.0] * 6, elm_hidden=2049)
    with pytest.raises(ftarm.InputError, match=r"^pose\[0\] is not finite"):
        robot.ik([float("nan"), 0.0, 0.0], position_only=True)
    for dt in [0.2, 1e300]:
        with pytest.raises(ftarm.InputError, match=r"^dt: must be positive and at most 0.1 s"):
            ftarm.simulate(robot, traj, dt=dt)
        with pytest.raises(ftarm.InputError, match=r"^dt: "):
            ftarm.ilc(robot, traj, trials=2, dt=dt)
    with pytest.raises(ftarm.InputError, match=r"^weights: Eq. 1's weights are the improved A\*'s"):
        ftarm.plan(robot, scene, world=world, planner="rrt", weights=(1, 0, 0))
    with pytest.raises(ftarm.InputError, match=r"^mpc_weights: not an option of the 'ct' controller"):
        ftarm.simulate(robot, traj, mpc_weights=(1, 0, 1e-5))
    with pytest.raises(ftarm.SceneError, match=r"sources\[0\]\.position: .* beyond 1000 m"):
        ftarm.Scene.from_dict({"sources": [{"position": [1e12, 0, 0], "dose_rate_at_1m": 1.0}]})
    with pytest.raises(ftarm.InputError, match=r"^payload\.offset: must be finite and within 1000 m"):
        ftarm.simulate(robot, traj, payload=1.0, payload_offset=[1e6, 0, 0])
    with pytest.raises(ftarm.SceneError, match=r"sources\[1\]\.name: 'a' is used twice"):
        ftarm.Scene.from_dict({"sources": [{"name": "a", "position": [0, 0, 1], "dose_rate_at_1m": 1.0}] * 2})
    s = ftarm.Scene()
    s.add_source([0, 0, 1], 1.0, name="a")
    with pytest.raises(ftarm.SceneError, match=r"a source named 'a' is already in the scene"):
        s.add_source([0, 0, 2], 1.0, name="a")
    with pytest.raises(ftarm.InputError, match=r"^faults\[0\]\.joint: invalid type: boolean `true`, expected a 0-based joint index or a joint name"):
        ftarm.simulate(robot, traj, faults=[{"kind": "locked", "joint": True}])
    # A robot's own degenerate mesh is a fault of the robot, not of a scene.
    flat = tmp_path / "flat.stl"
    flat.write_text("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n")
    r = ftarm.Robot.from_urdf_string(f'<robot name="m"><link name="a"><collision><geometry><mesh filename="{flat}"/></geometry></collision></link></robot>')
    with pytest.raises(ftarm.InputError, match=r"^robot: link 'a' collision geometry 'a_0': the convex hull"):
        ftarm.CollisionWorld(r)


def test_a_failed_single_state_call_leaves_out_as_it_was():
    massless = ftarm.Robot.from_urdf_string(urdf_with_inertia(0.0, 0.0, 0.0).replace('<mass value="1"/>', '<mass value="0"/>'))
    out = np.full(1, 7.0)
    with pytest.raises(ftarm.NumericalError):
        massless.aba(np.zeros(1), np.zeros(1), np.ones(1), out=out)
    np.testing.assert_array_equal(out, [7.0])
    fixed = ftarm.Robot.from_urdf_string('<robot name="r"><link name="a"/></robot>')
    assert str(fixed.mass) == "0.0"
