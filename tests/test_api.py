"""The Python surface: shapes, batches, errors that name the argument, determinism."""

from __future__ import annotations

import os
from pathlib import Path
import re
import subprocess
import sys

import numpy as np
import pytest

import ftarm

Q = np.array([0.3, -1.2, 1.5, -1.9, -1.57, 0.4])


def test_builtin_metadata(ur5):
    assert ur5.dof == 6
    assert ur5.joint_names[0] == "shoulder_pan_joint" and ur5.joint_names[-1] == "wrist_3_joint"
    assert ur5.default_frame == "tool0"
    lim = ur5.limits
    assert set(lim) == {"lower", "upper", "velocity", "effort"}
    np.testing.assert_array_equal(lim["effort"], [150, 150, 150, 28, 28, 28])
    np.testing.assert_array_equal(ur5.gravity_vector, [0, 0, -9.81])
    assert abs(ur5.mass - (3.7 + 8.393 + 2.275 + 1.219 + 1.219 + 0.1879)) < 1e-12
    shapes = {g["type"] for g in ur5.geometries()}
    assert shapes <= {"capsule", "cylinder"} and len(ur5.geometries()) >= 7
    assert "<robot" in ftarm.builtin_urdf("ur5")


def test_lists_are_accepted_and_outputs_are_float64(ur5):
    t = ur5.rnea(Q.tolist(), [0.0] * 6, [0] * 6)
    assert t.dtype == np.float64 and t.shape == (6,)
    np.testing.assert_allclose(t, ur5.gravity(Q), atol=1e-12)
    np.testing.assert_allclose(ur5.rnea(Q[None, :], np.zeros((1, 6)), np.zeros((1, 6)))[0], t, atol=0)


def test_non_contiguous_input(ur5):
    big = np.zeros((6, 2))
    big[:, 0] = Q
    np.testing.assert_array_equal(ur5.gravity(big[:, 0]), ur5.gravity(Q))


@pytest.mark.parametrize(
    "call, arg",
    [
        (lambda r: r.rnea(np.zeros(5), np.zeros(6), np.zeros(6)), "q"),
        (lambda r: r.rnea(np.zeros(6), np.zeros(7), np.zeros(6)), "qd"),
        (lambda r: r.aba(np.zeros(6), np.zeros(6), np.zeros((2, 6))), "tau"),
        (lambda r: r.mass_matrix(np.zeros((3, 6, 1))), "q"),
        (lambda r: r.fk("abc"), "q"),
        (lambda r: r.coriolis(np.zeros((4, 6)), np.zeros((3, 6))), "qd"),
    ],
)
def test_bad_shapes_name_the_argument(ur5, call, arg):
    with pytest.raises(ftarm.InputError, match=rf"^{arg}\b") as e:
        call(ur5)
    assert isinstance(e.value, ValueError)


def test_nan_and_inf_are_rejected_with_their_index(ur5):
    q = Q.copy()
    q[2] = np.nan
    with pytest.raises(ValueError, match=r"q\[2\] is not finite"):
        ur5.gravity(q)
    qd = np.zeros((3, 6))
    qd[1, 4] = np.inf
    with pytest.raises(ValueError, match=r"qd\[1, 4\] is not finite"):
        ur5.nle(np.zeros((3, 6)), qd)


def test_unknown_frame_and_reference(ur5):
    with pytest.raises(ftarm.InputError, match="frame: unknown frame 'flange'.*tool0"):
        ur5.fk(Q, "flange")
    with pytest.raises(ftarm.InputError, match="reference"):
        ur5.jacobian(Q, reference="body")


def test_bad_pose_for_ik(ur5):
    pose = ur5.fk(Q)
    bad = pose.copy()
    bad[:3, :3] *= 2
    with pytest.raises(ftarm.InputError, match="pose: the rotation block"):
        ur5.ik(bad)
    bad = pose.copy()
    bad[3, 0] = 1
    with pytest.raises(ftarm.InputError, match="pose: the last row"):
        ur5.ik(bad)
    with pytest.raises(ftarm.InputError, match="q0"):
        ur5.ik(pose, q0=np.zeros(3))
    with pytest.raises(ftarm.InputError, match="tolerance"):
        ur5.ik(pose, tolerance=-1)


def test_ik_full_pose_and_position_only(ur5):
    target = ur5.fk(Q)
    res = ur5.ik(target, seed=3)
    assert res.success and res.position_error < 1e-6 and res.rotation_error < 1e-6
    np.testing.assert_allclose(ur5.fk(res.q), target, atol=1e-6)
    res = ur5.ik(target[:3, 3], position_only=True, seed=3)
    assert res.success
    np.testing.assert_allclose(ur5.fk(res.q)[:3, 3], target[:3, 3], atol=1e-6)
    a, b = ur5.ik(target, q0=np.full(6, 2.0), seed=11), ur5.ik(target, q0=np.full(6, 2.0), seed=11)
    np.testing.assert_array_equal(a.q, b.q)


def test_ik_unreachable_reports_failure(ur5):
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.0]
    res = ur5.ik(far, restarts=2, max_iterations=50)
    assert not res.success and res.position_error > 1.0 and res.attempts == 3


def test_bad_urdfs_raise_ftarm_errors(tmp_path):
    with pytest.raises(ftarm.UrdfFileError, match="nope.urdf") as e:
        ftarm.Robot.from_urdf(tmp_path / "nope.urdf")
    assert isinstance(e.value, OSError)
    with pytest.raises(ftarm.UrdfError, match="<string>"):
        ftarm.Robot.from_urdf_string("<robot name='x'><link name='a'>")
    xml = '<robot name="x"><link name="a"/><link name="b"/><joint name="j" type="planar"><parent link="a"/><child link="b"/></joint></robot>'
    with pytest.raises(ftarm.UrdfError, match="joint 'j'.*not supported"):
        ftarm.Robot.from_urdf_string(xml)
    mesh = '<robot name="x"><link name="hull"><collision><geometry><mesh filename="package://p/m.stl"/></geometry></collision></link></robot>'
    with pytest.raises(ftarm.UrdfFileError, match="link 'hull'.*package://p/m.stl"):
        ftarm.Robot.from_urdf_string(mesh, package_dirs=[str(tmp_path)])
    with pytest.raises(ftarm.InputError, match="ur7.*ur5"):
        ftarm.Robot.builtin("ur7")


def test_urdf_file_with_relative_mesh(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "m.stl").write_text("solid m\nendsolid m\n")
    (tmp_path / "r.urdf").write_text(
        '<robot name="r"><link name="a"><visual><geometry><mesh filename="meshes/m.stl"/></geometry></visual></link></robot>'
    )
    r = ftarm.Robot.from_urdf(tmp_path / "r.urdf")
    assert r.dof == 0
    (g,) = r.geometries("visual")
    assert g["type"] == "mesh" and g["path"] == str(tmp_path / "meshes" / "m.stl")


def test_reduced_robot(ur5):
    red = ur5.reduced(["elbow_joint"], Q)
    assert red.dof == 5 and "elbow_joint" not in red.joint_names
    keep = [0, 1, 3, 4, 5]
    np.testing.assert_allclose(red.fk(Q[keep]), ur5.fk(Q), atol=1e-12)
    np.testing.assert_allclose(red.mass_matrix(Q[keep]), ur5.mass_matrix(Q)[np.ix_(keep, keep)], atol=1e-12)
    with pytest.raises(ftarm.InputError, match="unknown joint 'knee'"):
        ur5.reduced(["knee"], Q)


def test_with_gravity(ur5):
    zero_g = ur5.with_gravity([0, 0, 0])
    np.testing.assert_array_equal(zero_g.gravity(Q), np.zeros(6))
    np.testing.assert_allclose(ur5.with_gravity([0, 0, -19.62]).gravity(Q), 2 * ur5.gravity(Q), atol=1e-12)


def test_batch_shapes(ur5, rng):
    q = rng.uniform(-2, 2, (5, 6))
    assert ur5.fk(q).shape == (5, 4, 4)
    assert ur5.jacobian(q).shape == (5, 6, 6)
    assert ur5.mass_matrix(q).shape == (5, 6, 6)
    assert ur5.coriolis(q, q).shape == (5, 6, 6)
    assert ur5.manipulability(q).shape == (5,)
    assert isinstance(ur5.manipulability(q[0]), float)
    assert ur5.energy(q, q).shape == (5,)
    assert ur5.rnea(np.zeros((0, 6)), np.zeros((0, 6)), np.zeros((0, 6))).shape == (0, 6)


def test_energy_matches_mass_matrix(ur5, rng):
    q, qd = rng.uniform(-2, 2, 6), rng.uniform(-1, 1, 6)
    kinetic = ur5.energy(q, qd) - ur5.energy(q, np.zeros(6))
    assert abs(kinetic - 0.5 * qd @ ur5.mass_matrix(q) @ qd) < 1e-10


def test_batches_do_not_depend_on_thread_count(tmp_path):
    script = (
        "import numpy as np, ftarm, sys\n"
        "r = ftarm.Robot.builtin()\n"
        "x = np.random.default_rng(5).uniform(-2, 2, (3000, 6))\n"
        "out = np.concatenate([r.rnea(x, x, x).ravel(), r.mass_matrix(x).ravel(), r.aba(x, x, x).ravel()])\n"
        "sys.stdout.buffer.write(out.tobytes())\n"
    )
    outs = []
    for threads in ("1", "2"):
        env = dict(os.environ, RAYON_NUM_THREADS=threads)
        outs.append(subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, check=True).stdout)
    assert len(outs[0]) == 8 * 3000 * (6 + 36 + 6)
    assert outs[0] == outs[1]


def test_cli_describe_runs():
    out = subprocess.run([sys.executable, "-m", "ftarm", "describe"], capture_output=True, text=True, check=True).stdout
    assert "robot ur5: 6 joints" in out and "IK back to that pose: IkResult(success=True" in out
    assert "planning seed3boxes" in out and re.search(r"iastar: \d+ waypoints", out) and "no path" not in out


def test_cli_reports_bad_urdf_cleanly(tmp_path):
    p = subprocess.run(
        [sys.executable, "-m", "ftarm", "describe", "--urdf", str(tmp_path / "x.urdf")], capture_output=True, text=True
    )
    assert p.returncode == 2 and "x.urdf" in p.stderr and "Traceback" not in p.stderr


EXAMPLES = sorted((Path(__file__).resolve().parent.parent / "examples").glob("*.py"))


@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.name)
def test_examples_run(script, tmp_path):
    # In a folder of its own: an example that writes files writes them there.
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert "False" not in out.stdout, out.stdout


def test_singular_mass_matrix_raises_instead_of_nan():
    xml = (
        '<robot name="m"><link name="a"/><link name="b"/>'
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>'
    )
    r = ftarm.Robot.from_urdf_string(xml)
    assert r.dof == 1
    np.testing.assert_array_equal(r.mass_matrix([0.0]), [[0.0]])
    with pytest.raises(ftarm.NumericalError, match="singular") as e:
        r.aba([0.0], [0.0], [1.0])
    assert isinstance(e.value, ArithmeticError)
    with pytest.raises(ftarm.NumericalError, match="row 0"):
        r.mass_matrix_inverse(np.zeros((2, 1)))


def test_overflow_raises(ur5):
    with pytest.raises(ftarm.NumericalError):
        ur5.rnea(Q, np.full(6, 1e200), np.zeros(6))


def test_out_arrays_are_filled_in_place(ur5, rng):
    pose = np.empty((4, 4))
    got = ur5.fk(Q, "tool0", out=pose)
    assert got is pose
    np.testing.assert_array_equal(pose, ur5.fk(Q, "tool0"))
    g = np.empty(6)
    ur5.gravity(Q, out=g)
    np.testing.assert_array_equal(g, ur5.gravity(Q))
    q = rng.uniform(-2, 2, (4, 6))
    mm = np.empty((4, 6, 6))
    ur5.mass_matrix(q, out=mm)
    np.testing.assert_array_equal(mm, ur5.mass_matrix(q))
    # the same array as input and output is fine: inputs are read first
    x = Q.copy()
    ur5.gravity(x, out=x)
    np.testing.assert_array_equal(x, ur5.gravity(Q))


def test_bad_out_arrays(ur5):
    with pytest.raises(ftarm.InputError, match=r"out: expected shape \[4, 4\]"):
        ur5.fk(Q, out=np.empty((3, 4)))
    with pytest.raises(ftarm.InputError, match="out: must be a float64"):
        ur5.gravity(Q, out=np.empty(6, dtype=np.float32))
    ro = np.empty(6)
    ro.flags.writeable = False
    with pytest.raises(ftarm.InputError, match="out: is read-only"):
        ur5.gravity(Q, out=ro)
    with pytest.raises(ftarm.InputError, match="out: must be C-contiguous"):
        ur5.gravity(Q, out=np.empty((6, 2))[:, 0])


def test_large_batches_read_in_place_and_strided(ur5, rng):
    q = rng.uniform(-2, 2, (12_000, 6))  # 72,000 values: read in place
    ref = np.array([ur5.gravity(x) for x in q[:50]])
    np.testing.assert_array_equal(ur5.gravity(q)[:50], ref)
    wide = np.zeros((12_000, 12))
    wide[:, ::2] = q  # strided: copied
    np.testing.assert_array_equal(ur5.gravity(wide[:, ::2]), ur5.gravity(q))
    x = q.copy()
    ur5.gravity(x, out=x)  # in place, output into the input
    np.testing.assert_array_equal(x, ur5.gravity(q))
    bad = q.copy()
    bad[11_999, 5] = np.nan
    with pytest.raises(ftarm.InputError, match=r"q\[11999, 5\] is not finite"):
        ur5.gravity(bad)


def test_remaining_entry_points_reject_bad_values(ur5):
    with pytest.raises(ftarm.InputError, match=r"gravity\[2\] is not finite"):
        ur5.with_gravity([0, 0, np.nan])
    with pytest.raises(ftarm.InputError, match=r"gravity: expected shape \[3\]"):
        ur5.with_gravity([0, 0])
    with pytest.raises(ftarm.InputError, match="kind: 'mesh'"):
        ur5.geometries("mesh")
    with pytest.raises(ftarm.InputError, match=r"^q: expected shape \[6\]"):
        ur5.link_poses(np.zeros(5))
    with pytest.raises(ftarm.InputError, match=r"q_ref\[0\] is not finite"):
        ur5.reduced(["elbow_joint"], np.full(6, np.inf))
    pose = ur5.fk(Q)
    with pytest.raises(ftarm.InputError, match="max_iterations"):
        ur5.ik(pose, max_iterations=0)
    with pytest.raises(ftarm.InputError, match="max_iterations"):
        ur5.ik(pose, max_iterations=10**9)
    with pytest.raises(ftarm.InputError, match="restarts"):
        ur5.ik(pose, restarts=10**7)
    with pytest.raises(ftarm.InputError, match="damping"):
        ur5.ik(pose, damping=np.nan)
    with pytest.raises(ftarm.InputError, match=r"^restarts: must be a whole number"):
        ur5.ik(pose, restarts=-1)


def test_the_stub_matches_the_extension():
    """`_core.pyi` against the compiled module (mypy's stubtest): every name, signature and
    default as the extension has it."""
    root = Path(__file__).resolve().parent
    p = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "ftarm._core", "--ignore-disjoint-bases",
         "--allowlist", str(root / "stubtest_allowlist.txt")],
        capture_output=True, text=True, timeout=600,
    )
    assert p.returncode == 0, p.stdout[-4000:] + p.stderr[-2000:]
