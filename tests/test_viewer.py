"""The viewer: the run's scene.html drawn by a real headless Chromium (Debian's `chromium`,
installed by .ci/run), checked from screenshots, and from Chromium's network log for requests
the page makes."""

from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import ftarm
from ftarm import viewer


def chromium() -> str:
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    if os.environ.get("FTARM_REQUIRE_PEERS") == "1":
        pytest.fail("chromium is required for the browser tests (FTARM_REQUIRE_PEERS=1): apt-get install chromium")
    pytest.skip("chromium not installed (apt-get install chromium)")


def render(
    page: Path,
    out: Path,
    budget_ms: int | None,
    net_log: Path | None = None,
    at: float | None = None,
    size: tuple[int, int] = (800, 600),
) -> np.ndarray:
    """A screenshot (H, W, 3) of `page` in a window of `size` after `budget_ms` of virtual
    time (None: at the load event); `at`: opened at `#t=at`, the run at that moment (s),
    paused."""
    from PIL import Image

    args = [
        chromium(), "--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
        "--use-angle=swiftshader", f"--window-size={size[0]},{size[1]}",
        f"--user-data-dir={out.parent / 'profile'}", f"--screenshot={out}",
    ]
    if budget_ms is not None:
        args.append(f"--virtual-time-budget={budget_ms}")
    if net_log is not None:
        args.append(f"--log-net-log={net_log}")
    url = page.resolve().as_uri() + ("" if at is None else f"#t={at}")
    subprocess.run([*args, url], capture_output=True, timeout=120, check=True)
    return np.asarray(Image.open(out).convert("RGB"))


def masks(img: np.ndarray) -> dict[str, np.ndarray]:
    """Pixels of the UR5's blue, of the faulty links' red, and of the obstacles' grey, right
    of the events overlay."""
    from matplotlib.colors import rgb_to_hsv

    hsv = rgb_to_hsv(img[:, 280:, :].reshape(-1, 3) / 255.0)
    h, s, v = hsv[:, 0] * 360, hsv[:, 1], hsv[:, 2]
    return {
        "blue": (h > 195) & (h < 225) & (s > 0.35) & (v > 0.35),
        "red": ((h < 15) | (h > 345)) & (s > 0.55) & (v > 0.35),
        "grey": (s < 0.2) & (v > 0.45) & (v < 0.9),
        "white": (s < 0.03) & (v > 0.97),
    }


def page_requests(net_log: Path) -> list[str]:
    """The http(s) and ws(s) URLs the page asked for (Chromium's own background requests,
    initiated by no origin, are left out)."""
    text = net_log.read_text()
    try:
        log = json.loads(text)
    except json.JSONDecodeError:  # a log cut short when the browser exits
        log = json.loads(text.rstrip().rstrip(",") + "]}")
    names = {v: k for k, v in log["constants"]["logEventTypes"].items()}
    urls = []
    for e in log["events"]:
        p = e.get("params", {})
        if names.get(e["type"]) == "URL_REQUEST_START_JOB" and p.get("initiator") != "not an origin":
            url = p.get("url", "")
            if url.split(":")[0] in ("http", "https", "ws", "wss"):
                urls.append(url)
    return urls


@pytest.fixture(scope="module")
def hotcell_run(tmp_path_factory) -> Path:
    """A folder with the hot cell's scene.html and report.html, as `ftarm run -o` writes them."""
    from ftarm import cli

    out = tmp_path_factory.mktemp("run")
    s = ftarm.Scenario.builtin("hotcell")
    cli.write_pages(s, s.run(), out)
    for name in ("scene.html", "report.html"):
        assert (out / name).stat().st_size < 5e6
    return out


@pytest.fixture(scope="module")
def hotcell_page(hotcell_run) -> Path:
    return hotcell_run / "scene.html"


def test_scene_html_draws_the_cell_the_arm_and_its_motion(hotcell_page):
    # Fixed moments (#t=): where a playing page is after some virtual time depends on how fast
    # the machine loads it.
    start = render(hotcell_page, hotcell_page.parent / "start.png", 1500, at=0.1)
    later = render(hotcell_page, hotcell_page.parent / "later.png", 1500, at=2.0)
    a, b = masks(start), masks(later)
    share = {k: float(m.mean()) for k, m in a.items()}
    # Not blank: the cell's walls and floor (grey), the arm (the URDF's blue) and the white
    # background are all there.
    assert start.std() > 20, "the page is blank"
    assert share["grey"] > 0.10 and share["blue"] > 0.002 and share["white"] > 0.02, share
    # The shoulder fault is detected at 0.632 s: its link is red later, not at the start.
    assert a["red"].mean() < 0.0005 < b["red"].mean(), (a["red"].mean(), b["red"].mean())
    # The arm has moved: its pixels (blue, or red once faulty) are elsewhere.
    arm_a, arm_b = a["blue"] | a["red"], b["blue"] | b["red"]
    moved = (arm_a ^ arm_b).sum() / max(arm_a.sum(), 1)
    assert moved > 0.3, moved


def test_scene_html_asks_nothing_of_the_network(hotcell_page, tmp_path):
    log = tmp_path / "net.json"
    render(hotcell_page, tmp_path / "shot.png", 500, net_log=log)
    assert page_requests(log) == []
    # The check sees a page that does ask (an image on another host).
    leaky = tmp_path / "leaky.html"
    leaky.write_text('<html><body><img src="http://ftarm.invalid/x.png"></body></html>')
    log2 = tmp_path / "net2.json"
    render(leaky, tmp_path / "leaky.png", 500, net_log=log2)
    assert any("ftarm.invalid" in u for u in page_requests(log2))


def test_report_html_draws_its_plots_and_asks_nothing_of_the_network(hotcell_run, tmp_path):
    report = hotcell_run / "report.html"
    text = report.read_text()
    # Five plots embedded as PNG data, the 3-D scene inline, the scenario as run.
    assert text.count('src="data:image/png;base64,') == 5
    assert "<iframe srcdoc=" in text and "[planner.iastar]" in text
    for words in ["tool error to the goal (mm)", "dose at the tool (mSv)", "isolated after (ms)", "wrist_3_joint"]:
        assert words in text, words
    log = tmp_path / "net.json"
    from PIL import Image

    args_height = 4200
    # At the load event: the plots are images inline, drawn by then. Virtual time is not asked
    # for: with the 3-D pane's animation playing in its frame, Chromium 148 headless hangs in 2
    # of 3 runs given 2 s or more of it.
    img = render(report, tmp_path / "report.png", None, net_log=log, size=(1100, args_height))
    assert page_requests(log) == []
    # The plots are drawn: matplotlib's first two line colours (tab:blue, tab:orange) below
    # the 3-D pane.
    lower = img[900:].reshape(-1, 3).astype(int)
    near = lambda rgb: (np.abs(lower - np.array(rgb)).sum(axis=1) < 40).sum()  # noqa: E731
    assert near((31, 119, 180)) > 500 and near((255, 127, 14)) > 200, (near((31, 119, 180)), near((255, 127, 14)))
    assert Image.open(tmp_path / "report.png").size == (1100, args_height)


def test_the_recording_is_meshcats_scene_tree():
    meshcat, _ = viewer._meshcat()

    rec = viewer.Recording()
    vis = meshcat.Visualizer(window=rec)
    vis["a"]["b"].set_object(meshcat.geometry.Box([1, 1, 1]))
    vis["a"]["b"].set_transform(np.eye(4))
    vis["a"]["c"].set_object(meshcat.geometry.Sphere(0.1))
    assert len(rec.commands()) == 3
    vis["a"]["c"].delete()
    assert len(rec.commands()) == 2
    # Setting an object again replaces it (and its properties), as meshcat's server does.
    vis["a"]["b"].set_property("visible", False)
    vis["a"]["b"].set_object(meshcat.geometry.Box([2, 2, 2]))
    assert len(rec.commands()) == 2
    page = rec.html()
    encoded = [base64.b64encode(c).decode() for c in rec.commands()]
    assert all(f'"{e}"' in page for e in encoded) and "MeshCat.Viewer" in page
    # Animations come after every object and property, whichever was set first: an animation
    # starts from the state of what it moves.
    anim = meshcat.animation.Animation()
    with anim.at_frame(vis["a"]["b"], 0) as frame:
        frame.set_transform(np.eye(4))
    vis.set_animation(anim, play=False)
    vis["a"]["d"].set_object(meshcat.geometry.Sphere(0.1))
    vis["a"]["d"].set_property("visible", False)
    last = rec.commands()[-1]
    assert b"set_animation" in last and len(rec.commands()) == 5


def test_the_run_page_holds_the_paths_the_ghost_and_the_faulty_links():
    s = ftarm.Scenario.builtin("hotcell")
    r = s.run()
    meshcat, _ = viewer._meshcat()

    rec = viewer.Recording()
    drawn = viewer.draw_run(meshcat.Visualizer(window=rec), s.robot(), s.scene(), r)
    # 1.7 s of motion and a replan: ~2.5 s at 30 frames per second.
    assert drawn["frames"] == pytest.approx(30 * r.metrics["duration"], abs=2)
    assert drawn["faulty_links"] == ["upper_arm_link", "wrist_3_link"]
    tree = rec.tree.children["meshcat"].children
    assert {"scene", "goal", "paths", "robot", "reference", "faulty"} <= set(tree)
    assert len(tree["paths"].children) == len(r.motions) == 2
    assert set(tree["robot"].children) == set(tree["reference"].children) == set(drawn["shapes"])


def test_cli_run_writes_scene_html_and_view_finds_it(tmp_path):
    import sys

    p = subprocess.run([sys.executable, "-m", "ftarm", "run", "-o", str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "scene.html").stat().st_size > 500_000
    assert (tmp_path / "report.html").stat().st_size > (tmp_path / "scene.html").stat().st_size
    p = subprocess.run([sys.executable, "-m", "ftarm", "view", str(tmp_path), "--no-browser"], capture_output=True, text=True)
    assert p.returncode == 0 and p.stdout.strip().endswith("scene.html"), p.stdout + p.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    p = subprocess.run([sys.executable, "-m", "ftarm", "view", str(empty), "--no-browser"], capture_output=True, text=True)
    assert p.returncode == 2 and "has no scene.html" in p.stderr


def test_the_live_viewer_listens_on_loopback_only():
    s = ftarm.Scenario.builtin("hotcell")
    vis = s.run().view()
    try:
        assert vis.url().startswith("http://127.0.0.1:")
    finally:
        vis.window.server_proc.kill()


def test_a_notebook_shows_the_run_inline():
    r = ftarm.Scenario.builtin("hotcell").run()
    page = r._repr_html_()
    assert page.startswith("<iframe srcdoc=") and "MeshCat.Viewer" in page


def test_visuals_carry_their_urdf_colours_and_world_poses():
    urdf = """<robot name="r">
      <material name="steel"><color rgba="0.5 0.5 0.6 1"/></material>
      <link name="base"><visual><geometry><box size="0.1 0.1 0.1"/></geometry><material name="steel"/></visual></link>
      <link name="arm">
        <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.02" length="0.4"/></geometry>
          <material name="paint"><color rgba="1 0 0 0.5"/></material></visual>
        <visual><geometry><sphere radius="0.03"/></geometry></visual>
      </link>
      <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/>
        <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
    </robot>"""
    robot = ftarm.Robot.from_urdf_string(urdf)
    shapes = robot.geometries("visual")
    assert [s["color"] for s in shapes] == [[0.5, 0.5, 0.6, 1.0], [1.0, 0.0, 0.0, 0.5], None]
    assert all(s["color"] is None for s in robot.geometries("collision"))
    q = np.array([0.7])
    poses = robot.geometry_poses(q)
    # The cylinder: 0.2 m along the arm's z, the arm turned 0.7 rad about y, 0.1 m up.
    expected = np.array([0.2 * np.sin(0.7), 0.0, 0.1 + 0.2 * np.cos(0.7)])
    assert np.allclose(poses[1][:3, 3], expected, atol=1e-12)
    assert np.allclose(poses[1][:3, :3], robot.link_poses(q)["arm"][:3, :3], atol=1e-12)
    batch = robot.geometry_poses(np.array([[0.0], [0.7]]))
    assert batch.shape == (2, 3, 4, 4) and np.allclose(batch[1], poses)
    with pytest.raises(ftarm.InputError, match="kind"):
        robot.geometry_poses(q, kind="both")


def test_the_dose_field_slice_follows_the_inverse_square_law():
    meshcat, _ = viewer._meshcat()

    s = ftarm.Scenario.builtin("hotcell")
    scene = s.scene()
    rec = viewer.Recording()
    drawn = viewer.draw_dose_field(meshcat.Visualizer(window=rec)["field"], scene, spacing=0.1)
    source = scene.sources[0]
    # The slice is at the source's height; its strongest point is the grid point nearest the
    # source, its weakest the farthest, by the inverse square law (no shielding at its default).
    assert drawn["height"] == source["position"][2]
    assert 0.0 < drawn["min"] < drawn["max"] <= scene.dose_rate(source["position"])
    far = scene.dose_rate([source["position"][0] + 2.0, source["position"][1], source["position"][2]])
    assert far == pytest.approx(source["dose_rate_at_1m"] / 4.0)
    assert len(rec.commands()) == 1
    with pytest.raises(ftarm.InputError, match="spacing"):
        viewer.draw_dose_field(meshcat.Visualizer(window=viewer.Recording()), scene, spacing=0.0)
    with pytest.raises(ftarm.InputError, match="zero everywhere"):
        viewer.draw_dose_field(meshcat.Visualizer(window=viewer.Recording()), ftarm.Scene.builtin("seed3boxes"))


def test_each_motion_is_labelled_and_the_dose_field_is_drawn_on_request(tmp_path):
    meshcat, _ = viewer._meshcat()

    s = ftarm.Scenario.builtin("hotcell")
    r = s.run()
    rec = viewer.Recording()
    viewer.draw_run(meshcat.Visualizer(window=rec), s.robot(), s.scene(), r, dose_field=True)
    tree = rec.tree.children["meshcat"].children
    assert "dose_field" in tree
    assert all("label" in m.children for m in tree["paths"].children.values())
    plain = viewer.Recording()
    viewer.draw_run(meshcat.Visualizer(window=plain), s.robot(), s.scene(), r)
    assert "dose_field" not in plain.tree.children["meshcat"].children


def test_urdf_meshes_are_drawn(erd_share, tmp_path):
    urdf = erd_share / "example-robot-data/robots/ur_description/urdf/ur5_robot.urdf"
    robot = ftarm.Robot.from_urdf(str(urdf), package_dirs=[str(erd_share)])
    meshcat, _ = viewer._meshcat()
    pages = {}
    for name, with_robot in (("robot", True), ("empty", False)):
        rec = viewer.Recording()
        vis = meshcat.Visualizer(window=rec)
        if with_robot:
            names = viewer.draw_robot(vis["robot"], robot, np.array([0, -1.2, 1.4, -1.8, -1.57, 0]))
            assert len(names) == len(robot.geometries("visual")) == 7
        viewer.look_at(vis, [0, 0, 0.4], 1.6)
        vis["/Background"].set_property("visible", False)
        pages[name] = tmp_path / f"{name}.html"
        pages[name].write_text(rec.html())
    # The meshes (Collada) travel inside the page.
    assert pages["robot"].stat().st_size > pages["empty"].stat().st_size + 1e6
    drawn = {k: (render(p, tmp_path / f"{k}.png", 2500).sum(axis=2) < 700).mean() for k, p in pages.items()}
    assert drawn["robot"] > drawn["empty"] + 0.01, drawn


def test_quaternions_match_meshcats_own_conversion():
    meshcat, _ = viewer._meshcat()
    from meshcat import transformations as tf

    rng = np.random.default_rng(4)
    rotations = [tf.random_rotation_matrix(rng.random(3))[:3, :3] for _ in range(200)]
    # And the hard cases: the identity, half turns about each axis.
    rotations += [np.eye(3), np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1])]
    q = viewer.quaternions_xyzw(np.array(rotations))
    for r, mine in zip(rotations, q):
        h = np.eye(4)
        h[:3, :3] = r
        w, x, y, z = tf.quaternion_from_matrix(h)
        theirs = np.array([x, y, z, w])
        assert min(np.abs(mine - theirs).max(), np.abs(mine + theirs).max()) < 1e-9


def test_ftarm_view_serves_a_scenario_live_on_loopback_until_interrupted():
    import re
    import signal
    import sys
    import time
    import urllib.request

    p = subprocess.Popen(
        [sys.executable, "-m", "ftarm", "view", "hotcell", "--no-browser"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    try:
        url, deadline = None, time.monotonic() + 60
        while url is None and time.monotonic() < deadline:
            line = p.stdout.readline()
            if not line:
                break
            m = re.search(r"meshcat at (http://127\.0\.0\.1:\d+/static/)", line)
            url = m.group(1) if m else None
        assert url, p.stderr.read() if p.poll() is not None else "no address printed"
        page = urllib.request.urlopen(url, timeout=10).read().decode()
        assert "meshcat" in page.lower()
    finally:
        p.send_signal(signal.SIGINT)
        code = p.wait(timeout=30)
    assert code == 0


def test_the_new_array_entry_points_refuse_bad_input_by_name():
    scene = ftarm.Scenario.builtin("hotcell").scene()
    robot = ftarm.Robot.builtin("ur5")
    for bad, words in [([0.0, float("nan"), 1.0], "points"), (np.zeros((4, 2)), "points"), ("xyz", "points")]:
        with pytest.raises(ftarm.InputError, match=words):
            scene.dose_rate(bad)
    for attenuation in (-1.0, float("inf"), float("nan")):
        with pytest.raises(ftarm.InputError, match="attenuation"):
            scene.dose_rate([0.0, 0.0, 0.5], attenuation)
    assert scene.dose_rate(np.zeros((0, 3))).shape == (0,)
    for bad in (np.zeros(5), np.full(6, np.inf), np.zeros((3, 7))):
        with pytest.raises(ftarm.InputError, match="q"):
            robot.geometry_poses(bad)


def test_survey_readings_are_drawn_coloured_by_their_dose_rate():
    import umsgpack

    meshcat, _ = viewer._meshcat()
    scene = ftarm.Scene.builtin("seed3boxes")
    points = np.array([[0.3, 0.0, 0.5], [0.4, 0.1, 0.5], [0.5, 0.2, 0.6]])
    scene.set_survey(points, np.array([0.01, 1.0, 0.1]))
    rec = viewer.Recording()
    viewer.draw_scene(meshcat.Visualizer(window=rec), scene)
    drawn = [umsgpack.unpackb(c) for c in rec.commands()]
    survey = [d for d in drawn if d.get("path", "").endswith("/survey")]
    assert len(survey) == 1
    attributes = survey[0]["object"]["geometries"][0]["data"]["attributes"]
    xyz = np.frombuffer(attributes["position"]["array"].data, dtype=np.float32).reshape(-1, 3)
    rgb = np.frombuffer(attributes["color"]["array"].data, dtype=np.float32).reshape(-1, 3)
    np.testing.assert_allclose(xyz, points, atol=1e-6)
    # Weakest yellow, strongest red, the middle one (by log rate) between.
    np.testing.assert_allclose(rgb[0], [1.0, 220 / 255, 0.0], atol=1e-6)
    np.testing.assert_allclose(rgb[1], [1.0, 0.0, 0.0], atol=1e-6)
    assert 0.0 < rgb[2][1] < 220 / 255
    # No survey, nothing drawn for it.
    rec = viewer.Recording()
    viewer.draw_scene(meshcat.Visualizer(window=rec), ftarm.Scene.builtin("seed3boxes"))
    assert not any(umsgpack.unpackb(c).get("path", "").endswith("/survey") for c in rec.commands())
