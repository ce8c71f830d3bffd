"""The 3-D viewer, on meshcat: the robot from its URDF, the scene (obstacles, radiation
sources, the goal), the planned paths of the tool point, and a run as an animation at the
wall-clock rate, with the reference as a translucent ghost arm and a faulty joint's link
turning red from its detection on.

Two ways to see it, drawn by the same code:

- `save_html(result, path)` (and `RunResult.save_html`): one self-contained HTML file,
  meshcat's viewer with its JavaScript inlined and the scene as data: it opens from disk with
  no network, and plays, pauses and scrubs (meshcat's "Animations" panel); opened at
  `scene.html#t=1.25` it shows the run at 1.25 s, paused;
- `view(result)` (and `RunResult.view`): meshcat's live server, bound to 127.0.0.1 only.

Drawing needs no server: `Recording` is a meshcat window that keeps the scene tree in memory,
as meshcat's server does, and writes it as static HTML.
"""

from __future__ import annotations

import base64
import html
import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from .errors import InputError

#: Frames per second of the animation (of simulated time, played at the wall-clock rate).
FPS = 30

#: Colours (0xRRGGBB) of what ftarm draws.
OBSTACLE_COLOR = 0x8C9BAB
GHOST_COLOR = 0x4FA3FF
FAULT_COLOR = 0xE0262B
GOAL_COLOR = 0x22C55E
PATH_COLORS = (0xF59E0B, 0xA855F7, 0x06B6D4, 0xEC4899)


def _meshcat():
    try:
        with warnings.catch_warnings():
            # meshcat 0.3.2 imports pyzmq's deprecated ioloop module for its server.
            warnings.simplefilter("ignore", DeprecationWarning)
            import meshcat.animation
            import meshcat.commands
            import meshcat.geometry
            import umsgpack
    except ImportError as e:  # pragma: no cover - meshcat is a dependency of the package
        raise ImportError("ftarm's viewer needs meshcat: pip install meshcat") from e
    return meshcat, umsgpack


class _Node:
    __slots__ = ("object", "transform", "properties", "animation", "children")

    def __init__(self) -> None:
        self.object: bytes | None = None
        self.transform: bytes | None = None
        self.properties: list[bytes] = []
        self.animation: bytes | None = None
        self.children: dict[str, _Node] = {}

    def find(self, path: list[str]) -> _Node:
        node = self
        for name in path:
            node = node.children.setdefault(name, _Node())
        return node

    def walk(self):
        yield self
        for child in self.children.values():
            yield from child.walk()


class Recording:
    """A meshcat window without a server: `meshcat.Visualizer(window=Recording())` draws into
    it, and `html()` writes what was drawn as one self-contained page."""

    def __init__(self) -> None:
        self.tree = _Node()

    def send(self, command) -> None:
        _, umsgpack = _meshcat()
        data = command.lower()
        path = [p for p in data["path"].split("/") if p]
        packed = umsgpack.packb(data)
        kind = data["type"]
        if kind == "set_object":
            node = self.tree.find(path)
            node.object, node.properties = packed, []
        elif kind == "set_transform":
            self.tree.find(path).transform = packed
        elif kind == "set_property":
            self.tree.find(path).properties.append(packed)
        elif kind == "set_animation":
            self.tree.find(path).animation = packed
        elif kind == "delete":
            if path:
                self.tree.find(path[:-1]).children.pop(path[-1], None)
            else:
                self.tree = _Node()

    def commands(self) -> list[bytes]:
        """Every command that rebuilds the scene: each node's object, properties and transform
        in meshcat's server order, then the animations. An animation takes the state of what it
        moves when it is set as the state to change from: set before a property that hides a
        node, its first change back would be missed (the node would stay hidden when the page
        is opened at a later moment)."""
        out: list[bytes] = []
        animations: list[bytes] = []
        for node in self.tree.walk():
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties)
            if node.transform is not None:
                out.append(node.transform)
            if node.animation is not None:
                animations.append(node.animation)
        return out + animations

    def html(self, title: str = "ftarm", overlay: str = "") -> str:
        """The scene as one HTML page: meshcat's viewer inlined, the commands as data: URLs,
        `overlay` (HTML) above the 3-D pane."""
        meshcat, _ = _meshcat()
        script = (Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js").read_text()
        # A "</script>" inside the viewer's source would end the element early.
        script = script.replace("</script", "<\\/script")
        commands = ",\n".join(f'"{base64.b64encode(c).decode()}"' for c in self.commands())
        return _PAGE.format(title=html.escape(title), script=script, commands=commands, overlay=overlay)


_PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#ftarm-overlay {{ position: absolute; left: 8px; top: 8px; max-width: 40vw; font: 12px sans-serif;
  color: #f8fafc; background: rgba(15, 23, 42, 0.72); padding: 6px 8px; border-radius: 4px; }}
#ftarm-overlay .now {{ color: #fde047; }}
</style></head>
<body>
<div id="meshcat-pane"></div>
{overlay}
<script>{script}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
// The scene's commands, decoded in parallel and handled in their order (an animation is set
// after the objects it moves). A page opened at "#t=SECONDS" shows that moment, paused.
Promise.all([
{commands}
].map(function (c) {{
  return fetch("data:application/octet-binary;base64," + c).then(function (r) {{ return r.arrayBuffer(); }});
}})).then(function (buffers) {{
  buffers.forEach(function (b) {{ viewer.handle_command_bytearray(new Uint8Array(b)); }});
  var at = /(?:^#|&)t=([0-9]*[.]?[0-9]+)/.exec(location.hash);
  if (at) {{
    var t = parseFloat(at[1]);
    viewer.animator.pause();
    viewer.animator.seek(t);
    viewer.animator.display_progress(t);
    // Keep drawing while paused: a canvas that stops changing gives headless browsers no
    // frame to capture.
    (function redraw() {{ viewer.set_dirty(); requestAnimationFrame(redraw); }})();
  }}
  document.body.setAttribute("data-ftarm-ready", "1");
}});
</script>
</body>
</html>
"""


def _rgb(color: list[float] | None, default: int) -> tuple[int, float]:
    if color is None:
        return default, 1.0
    r, g, b, a = (float(c) for c in color)
    return (int(round(255 * r)) << 16) | (int(round(255 * g)) << 8) | int(round(255 * b)), a


def _material(color: int, opacity: float = 1.0):
    meshcat, _ = _meshcat()
    return meshcat.geometry.MeshPhongMaterial(color=color, opacity=opacity, transparent=opacity < 1.0)


def _rot_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _translation(p) -> np.ndarray:
    t = np.eye(4)
    t[:3, 3] = p
    return t


def draw_shape(vis, shape: dict[str, Any], material) -> None:
    """One shape of `Robot.geometries` or `Scene.obstacles` at `vis` (its frame), with the
    shape's own offsets (meshcat's cylinders run along y, URDF's along z) in child nodes."""
    meshcat, _ = _meshcat()
    g = meshcat.geometry
    kind = shape["type"]
    if kind == "box":
        size = shape["size"] if "size" in shape else [2 * h for h in shape["half_extents"]]
        vis["shape"].set_object(g.Box(list(size)), material)
    elif kind == "sphere":
        vis["shape"].set_object(g.Sphere(shape["radius"]), material)
    elif kind in ("cylinder", "capsule"):
        r, length = shape["radius"], shape["length"]
        vis["shape"].set_object(g.Cylinder(length, r), material)
        vis["shape"].set_transform(_rot_x(math.pi / 2))
        if kind == "capsule":
            for name, z in (("top", length / 2), ("bottom", -length / 2)):
                vis[name].set_object(g.Sphere(r), material)
                vis[name].set_transform(_translation([0, 0, z]))
    elif kind == "mesh" and "path" in shape:
        path = Path(shape["path"])
        loaders = {".stl": g.StlMeshGeometry, ".obj": g.ObjMeshGeometry, ".dae": g.DaeMeshGeometry}
        loader = loaders.get(path.suffix.lower())
        if loader is None:
            raise InputError(f"{shape.get('name', 'mesh')}: cannot draw a mesh of type '{path.suffix}' ({path})")
        vis["shape"].set_object(loader.from_file(str(path)), material)
        vis["shape"].set_transform(np.diag([*shape.get("scale", [1.0, 1.0, 1.0]), 1.0]))
    elif "vertices" in shape:
        vertices = np.asarray(shape["vertices"], dtype=float)
        if "triangles" in shape:
            faces = np.asarray(shape["triangles"], dtype=np.uint32)
            vis["shape"].set_object(g.TriangularMeshGeometry(vertices, faces), material)
        else:
            # A convex hull given by its points: drawn as its bounding box.
            lo, hi = vertices.min(axis=0), vertices.max(axis=0)
            vis["shape"].set_object(g.Box(list(hi - lo)), material)
            vis["shape"].set_transform(_translation((lo + hi) / 2))
    else:
        raise InputError(f"{shape.get('name', 'shape')}: cannot draw a shape of type '{kind}'")


def draw_robot(vis, robot, q, *, opacity: float = 1.0, color: int | None = None, collision: bool = False) -> list[str]:
    """The robot's visual geometry (or its collision geometry) at q under `vis`, one node per
    shape named as in `Robot.geometries`; returns the names in order."""
    kind = "collision" if collision else "visual"
    shapes = robot.geometries(kind)
    poses = robot.geometry_poses(np.asarray(q, dtype=float), kind)
    for shape, pose in zip(shapes, poses):
        c, a = _rgb(shape.get("color"), 0xB8BEC6)
        node = vis[shape["name"]]
        draw_shape(node, shape, _material(color if color is not None else c, min(a, opacity)))
        node.set_transform(pose)
    return [s["name"] for s in shapes]


def _dose_color(rate: float, lo: float, hi: float) -> int:
    # Yellow (the weakest source) to red (the strongest), by log dose rate.
    s = 0.0 if hi <= lo else (math.log10(rate) - math.log10(lo)) / (math.log10(hi) - math.log10(lo))
    r, g = 255, int(round(220 * (1.0 - min(max(s, 0.0), 1.0))))
    return (r << 16) | (g << 8)


def draw_scene(vis, scene) -> None:
    """The scene's obstacles (translucent grey), radiation sources (spheres coloured and sized
    by their dose rate at 1 m) and survey readings (points coloured by their dose rate, yellow
    to red over the readings' range)."""
    meshcat, _ = _meshcat()
    for k, o in enumerate(scene.obstacles()):
        node = vis["obstacles"][o.get("name") or f"obstacle_{k}"]
        draw_shape(node, o, _material(OBSTACLE_COLOR, 0.55))
        node.set_transform(np.asarray(o["pose"], dtype=float))
    sources = scene.sources
    if sources:
        rates = [max(s["dose_rate_at_1m"], 1e-12) for s in sources]
        lo, hi = min(rates), max(rates)
        for k, (s, rate) in enumerate(zip(sources, rates)):
            radius = 0.03 + 0.02 * math.log10(max(rate / 1e-3, 1.0))
            node = vis["sources"][s.get("name") or f"source_{k}"]
            node.set_object(meshcat.geometry.Sphere(radius), _material(_dose_color(rate, lo, hi), 0.9))
            node.set_transform(_translation(s["position"]))
    survey = scene.survey
    if survey is not None:
        points, rates = np.asarray(survey["points"], dtype=float), np.asarray(survey["dose_rates"], dtype=float)
        lo, hi = float(rates.min()), float(rates.max())
        rgb = np.array([[(c >> 16) & 255, (c >> 8) & 255, c & 255] for c in (_dose_color(r, lo, hi) for r in rates)])
        # One point cloud: a survey may hold thousands of readings.
        cloud = meshcat.geometry.PointCloud(points.T, (rgb / 255.0).T, size=0.025)
        vis["survey"].set_object(cloud)


def draw_polyline(vis, points, color: int, radius: float = 0.004, max_segments: int = 150) -> None:
    """A thick polyline through `points` (N, 3): WebGL draws lines one pixel wide, so each
    segment is a thin cylinder (the points decimated to at most `max_segments` segments)."""
    meshcat, _ = _meshcat()
    p = np.asarray(points, dtype=float)
    if len(p) > max_segments + 1:
        p = p[np.unique(np.linspace(0, len(p) - 1, max_segments + 1).round().astype(int))]
    material = _material(color)
    for k in range(len(p) - 1):
        a, b = p[k], p[k + 1]
        d = b - a
        length = float(np.linalg.norm(d))
        if length < 1e-9:
            continue
        # The cylinder's axis (y in meshcat) turned onto the segment.
        y = d / length
        helper = np.array([1.0, 0, 0]) if abs(y[0]) < 0.9 else np.array([0, 0, 1.0])
        x = np.cross(y, helper)
        x /= np.linalg.norm(x)
        z = np.cross(x, y)
        t = np.eye(4)
        t[:3, 0], t[:3, 1], t[:3, 2], t[:3, 3] = x, y, z, (a + b) / 2
        node = vis[f"s{k:04d}"]
        node.set_object(meshcat.geometry.Cylinder(length, radius), material)
        node.set_transform(t)


def draw_label(vis, text: str, position, height: float = 0.18) -> None:
    """`text` on a small plane at `position`, turned towards the default camera (meshcat draws
    the text onto a canvas texture)."""
    meshcat, _ = _meshcat()
    g = meshcat.geometry

    class Plane(g.Geometry):
        def __init__(self, width: float, height: float) -> None:
            super().__init__()
            self.width, self.height = width, height

        def lower(self, object_data):
            return {"uuid": self.uuid, "type": "PlaneGeometry", "width": self.width, "height": self.height}

    texture = g.GenericTexture({"type": "_text", "text": text, "font_size": 40, "font_face": "sans-serif"})
    material = g.MeshBasicMaterial(map=texture, transparent=True, opacity=1.0)
    # The plane's normal (z) towards the camera, its x horizontal.
    z = _CAMERA_DIRECTION
    x = np.cross([0.0, 0.0, 1.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    t = np.eye(4)
    t[:3, 0], t[:3, 1], t[:3, 2], t[:3, 3] = x, y, z, position
    vis.set_object(Plane(2 * height, 2 * height), material)
    vis.set_transform(t)


def _log_color(value: np.ndarray) -> np.ndarray:
    """Colours (N, 3) in [0, 1] from blue (0) through yellow to red (1)."""
    v = np.clip(value, 0.0, 1.0)[:, None]
    blue, yellow, red = np.array([0.15, 0.35, 0.95]), np.array([1.0, 0.85, 0.1]), np.array([0.9, 0.1, 0.1])
    return np.where(v < 0.5, blue + (yellow - blue) * (2 * v), yellow + (red - yellow) * (2 * v - 1))


def draw_dose_field(
    vis, scene, *, height: float | None = None, spacing: float = 0.04, attenuation: float = 0.0
) -> dict[str, float]:
    """A horizontal slice of the dose-rate field at `height` m (default: the strongest
    source's), as points `spacing` m apart over the scene's obstacles (0.2 m beyond their
    centres), coloured by log dose rate from blue (the lowest) to red (the highest); returns
    the range drawn (Sv/h) and the number of points."""
    meshcat, _ = _meshcat()
    if not (math.isfinite(spacing) and spacing > 0):
        raise InputError(f"spacing: must be positive, got {spacing}")
    sources = scene.sources
    centers = [np.asarray(o["pose"])[:3, 3] for o in scene.obstacles()] + [np.asarray(s["position"]) for s in sources]
    if not centers:
        raise InputError("scene: has neither obstacles nor sources to draw a dose field around")
    if height is None:
        height = max(sources, key=lambda s: s["dose_rate_at_1m"])["position"][2] if sources else 0.5
    if not math.isfinite(height):
        raise InputError(f"height: must be finite, got {height}")
    lo, hi = np.min(centers, axis=0)[:2] - 0.2, np.max(centers, axis=0)[:2] + 0.2
    counts = np.minimum(np.ceil((hi - lo) / spacing).astype(int) + 1, 200)
    xs, ys = np.meshgrid(np.linspace(lo[0], hi[0], counts[0]), np.linspace(lo[1], hi[1], counts[1]), indexing="ij")
    points = np.stack([xs.ravel(), ys.ravel(), np.full(xs.size, float(height))], axis=1)
    rate = np.asarray(scene.dose_rate(points, attenuation), dtype=float)
    positive = rate[rate > 0]
    if positive.size == 0:
        raise InputError("scene: its dose rate is zero everywhere (no sources, no background)")
    low, high = float(positive.min()), float(positive.max())
    level = (np.log10(np.maximum(rate, low)) - math.log10(low)) / max(math.log10(high / low), 1e-12)
    vis.set_object(
        meshcat.geometry.PointsGeometry(points.T.astype(np.float32), _log_color(level).T.astype(np.float32)),
        meshcat.geometry.PointsMaterial(size=0.5 * spacing),
    )
    return {"min": low, "max": high, "points": float(len(points)), "height": float(height)}


def quaternions_xyzw(rotations: np.ndarray) -> np.ndarray:
    """Unit quaternions (N, 4), (x, y, z, w) as three.js orders them, of rotation matrices
    (N, 3, 3): from the largest of the four diagonal combinations, for accuracy everywhere."""
    m = np.asarray(rotations, dtype=float)
    m00, m11, m22 = m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]
    candidates = np.stack([1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22], axis=1)
    best = candidates.argmax(axis=1)
    q = np.empty((len(m), 4))
    for k, rows in enumerate(best[None, :] == np.arange(4)[:, None]):
        if not rows.any():
            continue
        r = m[rows]
        s = 2.0 * np.sqrt(np.maximum(candidates[rows, k], 1e-300))
        d = {
            # w, x, y, z for each choice of the largest component.
            0: (s / 4, (r[:, 2, 1] - r[:, 1, 2]) / s, (r[:, 0, 2] - r[:, 2, 0]) / s, (r[:, 1, 0] - r[:, 0, 1]) / s),
            1: ((r[:, 2, 1] - r[:, 1, 2]) / s, s / 4, (r[:, 0, 1] + r[:, 1, 0]) / s, (r[:, 0, 2] + r[:, 2, 0]) / s),
            2: ((r[:, 0, 2] - r[:, 2, 0]) / s, (r[:, 0, 1] + r[:, 1, 0]) / s, s / 4, (r[:, 1, 2] + r[:, 2, 1]) / s),
            3: ((r[:, 1, 0] - r[:, 0, 1]) / s, (r[:, 0, 2] + r[:, 2, 0]) / s, (r[:, 1, 2] + r[:, 2, 1]) / s, s / 4),
        }[k]
        w, x, y, z = d
        q[rows] = np.stack([x, y, z, w], axis=1)
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def _animate_pose(anim, path, frames: list[int], poses: np.ndarray):
    """The clip that moves the node at `path` through `poses` (F, 4, 4), one per frame."""
    meshcat, _ = _meshcat()
    A = meshcat.animation
    clip = anim.clips.setdefault(path, A.AnimationClip(fps=anim.default_framerate))
    clip.tracks["position"] = A.AnimationTrack("position", "vector3", list(frames), poses[:, :3, 3].tolist())
    clip.tracks["quaternion"] = A.AnimationTrack(
        "quaternion", "quaternion", list(frames), quaternions_xyzw(poses[:, :3, :3]).tolist()
    )
    return clip


def _frame_indices(t: np.ndarray, fps: int = FPS) -> tuple[np.ndarray, np.ndarray]:
    """Sample indices of the run at `fps` frames per second of simulated time, and the frames'
    times."""
    times = np.arange(0.0, t[-1] + 1e-9, 1.0 / fps)
    return np.minimum(np.searchsorted(t, times), len(t) - 1), times


def draw_run(
    vis, robot, scene, result, *, collision: bool = False, ghost: bool = True, dose_field: bool = False
) -> dict[str, Any]:
    """A finished `RunResult` under `vis`: the scene, the goal, each motion's waypoint path and
    its smoothed tool path (labelled by when it was planned), the robot animated over the run,
    the reference as a ghost, the faulty joints' links in red from their detection on; with
    `dose_field`, the dose-rate field as a point cloud. Returns what was drawn (frames, shapes,
    the faulty links)."""
    meshcat, _ = _meshcat()
    sim = result.sim
    if len(sim.t) == 0:
        raise InputError("result: the run has no samples to draw")
    draw_scene(vis["scene"], scene)
    goal = np.asarray(result.goal_pose, dtype=float)
    vis["goal"].set_object(meshcat.geometry.Sphere(0.02), _material(GOAL_COLOR, 0.9))
    vis["goal"].set_transform(goal)
    tool = robot.default_frame
    for k, m in enumerate(result.motions):
        color = PATH_COLORS[k % len(PATH_COLORS)]
        label = f"motion_{k}_at_{m['planned_at']:.2f}s"
        waypoints = robot.fk(np.asarray(m["waypoints"]), tool)[:, :3, 3]
        draw_polyline(vis["paths"][label]["waypoints"], waypoints, color, radius=0.0025)
        smoothed = robot.fk(np.asarray(m["q"]), tool)[:, :3, 3]
        draw_polyline(vis["paths"][label]["smoothed"], smoothed, color, radius=0.005)
        text = "plan" if k == 0 else f"replan at {m['planned_at']:.2f} s"
        draw_label(vis["paths"][label]["label"], text, smoothed[0] + np.array([0.0, 0.0, 0.08]))
    if dose_field:
        draw_dose_field(vis["dose_field"], scene)
    kind = "collision" if collision else "visual"
    shapes = robot.geometries(kind)
    names = draw_robot(vis["robot"], robot, sim.q[0], collision=collision)
    if ghost:
        draw_robot(vis["reference"], robot, sim.q_ref[0], opacity=0.25, color=GHOST_COLOR, collision=collision)
    # The links carried by a faulty joint: a red copy, shown from the fault's detection on.
    detected: dict[str, float] = {}
    for e in result.events:
        if e["kind"] == "detected" and e.get("joint") and e["joint"] not in detected:
            detected[e["joint"]] = e["t"]
    red = [(k, s, detected[s["parent_joint"]]) for k, s in enumerate(shapes) if s["parent_joint"] in detected]
    for k, s, _ in red:
        node = vis["faulty"][s["name"]]
        draw_shape(node, s, _material(FAULT_COLOR, 1.0))
        node.set_property("visible", False)
    rows, times = _frame_indices(np.asarray(sim.t))
    poses = robot.geometry_poses(sim.q[rows], kind)
    ref_poses = robot.geometry_poses(sim.q_ref[rows], kind) if ghost else None
    anim = meshcat.animation.Animation(default_framerate=FPS)
    frames = list(range(len(rows)))
    for g, name in enumerate(names):
        _animate_pose(anim, vis["robot"][name].path, frames, poses[:, g])
        if ref_poses is not None:
            _animate_pose(anim, vis["reference"][name].path, frames, ref_poses[:, g])
    for k, s, t_detect in red:
        clip = _animate_pose(anim, vis["faulty"][s["name"]].path, frames, poses[:, k])
        first = int(np.searchsorted(times, t_detect))
        clip.set_property(0, "visible", "boolean", first == 0)
        if 0 < first < len(rows):
            clip.set_property(first, "visible", "boolean", True)
    vis.set_animation(anim, play=True, repetitions=1)
    look_at(vis, _scene_center(scene, poses[0]))
    # A plain background: the arm, the obstacles and the paths stand out against it.
    vis["/Background"].set_property("visible", False)
    return {"frames": len(rows), "shapes": names, "faulty_links": sorted({s["link"] for _, s, _ in red}), "duration": float(times[-1])}


def _scene_center(scene, robot_poses) -> np.ndarray:
    points = [p[:3, 3] for p in robot_poses] + [np.asarray(o["pose"])[:3, 3] for o in scene.obstacles()]
    return np.mean(points, axis=0) if points else np.zeros(3)


#: Where the default camera looks from (a unit vector from the target): front right, above.
_CAMERA_DIRECTION = np.array([0.75, -0.55, 0.45]) / np.linalg.norm([0.75, -0.55, 0.45])


def look_at(vis, target, distance: float = 2.2) -> None:
    """Point meshcat's default camera at `target` from `distance` m, from the front right and
    above (meshcat's camera node is y-up: its position is (x, z, -y) of ftarm's z-up frame)."""
    target = np.asarray(target, dtype=float)
    vis["/Cameras/default"].set_transform(_translation(target))
    offset = distance * _CAMERA_DIRECTION
    vis["/Cameras/default/rotated/<object>"].set_property("position", [offset[0], offset[2], -offset[1]])


def events_overlay(result) -> str:
    """The run's events as an HTML list over the 3-D pane; the one at the animation's time is
    highlighted as it plays."""
    items = "".join(
        f'<li data-t="{e["t"]:.3f}">{e["t"]:.3f} s {html.escape(e["kind"])}'
        + (f' {html.escape(e["joint"])}' if e.get("joint") else "")
        + "</li>"
        for e in result.events
    )
    status = html.escape(f"{result.status}" + (f": {result.reason}" if result.reason else ""))
    return (
        f'<div id="ftarm-overlay"><b>{status}</b><ul style="margin:4px 0 0 16px;padding:0">{items}</ul></div>'
        "<script>setInterval(function () {"
        " var a = window.viewer && viewer.animator; if (!a) return; var t = a.time;"
        " var items = document.querySelectorAll('#ftarm-overlay li'), now = -1;"
        " items.forEach(function (li, k) { if (parseFloat(li.dataset.t) <= t + 1e-9) now = k; });"
        " items.forEach(function (li, k) { li.className = k === now ? 'now' : ''; });"
        "}, 100);</script>"
    )


def _inputs(result, robot=None, scene=None, scenario=None):
    if scenario is not None:
        robot = robot or scenario.robot()
        scene = scene or scenario.scene()
    if robot is None or scene is None:
        raise InputError("robot, scene: give them, or the scenario the result came from")
    return robot, scene


def run_html(
    result, robot=None, scene=None, *, scenario=None, collision: bool = False, dose_field: bool = False
) -> str:
    """A finished run as one self-contained HTML page (see `save_html`)."""
    robot, scene = _inputs(result, robot, scene, scenario)
    meshcat, _ = _meshcat()
    rec = Recording()
    draw_run(meshcat.Visualizer(window=rec), robot, scene, result, collision=collision, dose_field=dose_field)
    title = f"ftarm: {scenario.name}" if scenario is not None else "ftarm run"
    return rec.html(title=title, overlay=events_overlay(result))


def save_html(
    result, path, robot=None, scene=None, *, scenario=None, collision: bool = False, dose_field: bool = False
) -> Path:
    """Write a finished run as one self-contained HTML file that plays, pauses and scrubs in a
    browser from disk, with no network (open it at `#t=SECONDS` for that moment, paused);
    returns its path. `collision`: draw the robot's
    collision geometry instead of its visuals; `dose_field`: draw the dose-rate field as a
    point cloud."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(run_html(result, robot, scene, scenario=scenario, collision=collision, dose_field=dose_field))
    return path


def view(
    result,
    robot=None,
    scene=None,
    *,
    scenario=None,
    collision: bool = False,
    dose_field: bool = False,
    open_browser: bool = False,
):
    """Draw a finished run in meshcat's live viewer (a server on 127.0.0.1); returns the
    meshcat Visualizer (its `url()` is the page)."""
    robot, scene = _inputs(result, robot, scene, scenario)
    meshcat, _ = _meshcat()
    import meshcat.servers.zmqserver  # noqa: F401  (the server; loaded only here)

    vis = meshcat.Visualizer()
    draw_run(vis, robot, scene, result, collision=collision, dose_field=dose_field)
    if open_browser:
        vis.open()
    return vis


def inline_html(result, robot=None, scene=None, *, scenario=None, height: int = 480) -> str:
    """The run as an iframe whose page is inline (`srcdoc`), for notebooks: it works where
    meshcat's live iframe does not (JupyterHub, Colab, remote kernels)."""
    return iframe(run_html(result, robot, scene, scenario=scenario), height)


def iframe(page: str, height: int = 480) -> str:
    """An HTML page as an iframe with the page inline (`srcdoc`)."""
    return (
        f'<iframe srcdoc="{html.escape(page, quote=True)}" '
        f'style="width: 100%; height: {int(height)}px; border: none"></iframe>'
    )
