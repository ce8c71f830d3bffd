"""ftarm against Pinocchio, side by side in one run on the same URDF (example-robot-data's UR5).

Prints, per kernel, the median microseconds per call and the ratio ftarm / Pinocchio (below 1:
ftarm is faster):
  * Rust kernels (bench_kernels example) against Pinocchio's C++ (binaries of
    ../shared/tools/pinocchio-cpp-bench, built by its build_and_run.sh: `native` is -O3
    -march=native header-only, `wheel` is the code the `pin` wheel ships), and
  * one Python call against one Python call.

    python benches/compare_pinocchio.py [--cpp-build DIR] [--json out.json]

DIR holds bench_native, bench_wheel and ur5.txt from that tool (BUILD=DIR ./build_and_run.sh);
without it the C++ columns are left out.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import statistics
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path

import numpy as np

import ftarm

ROOT = Path(__file__).resolve().parent.parent

# (label, ftarm Rust key, Pinocchio C++ keys (best of), ftarm Python call, Pinocchio Python call)
KERNELS = [
    ("FK", "forward_kinematics", ["forwardKinematics(q)"]),
    ("RNEA", "rnea", ["rnea(q,v,a)"]),
    ("CRBA", "crba", ["crba(q) [LOCAL]", "crba(q) [WORLD]"]),
    ("Coriolis matrix", "coriolis_matrix", ["computeCoriolisMatrix(q,v)"]),
    ("gravity", "gravity", ["computeGeneralizedGravity(q)"]),
    ("ABA", "aba", ["aba(q,v,tau) [LOCAL]", "aba(q,v,tau) [WORLD]"]),
    ("frame Jacobian", "frame_jacobian_lwa", ["computeFrameJacobian(q,frame,LWA)"]),
    ("M^-1", "minverse", ["computeMinverse(q)"]),
]


# Python-only rows: ftarm's fk writing into a preallocated pose (out=), and the same job as
# ftarm's fk for Pinocchio (forwardKinematics + updateFramePlacement + the 4x4 pose: 2 calls).
PYTHON_ONLY = [("FK, out=", None, []), ("tool pose", None, [])]


def ur5_urdf() -> tuple[Path, Path]:
    dist = metadata.distribution("example-robot-data")
    for f in dist.files or []:
        if str(f).replace("\\", "/").endswith("example-robot-data/robots/ur_description/urdf/ur5_robot.urdf"):
            p = Path(dist.locate_file(f)).resolve()
            return p, p.parents[4]
    raise SystemExit("example-robot-data's ur5_robot.urdf not found: pip install example-robot-data")


def timeit_percall(fn, n_inner: int, n_rep: int) -> float:
    """Median over n_rep repetitions of n_inner calls, microseconds per call (gc disabled)."""
    for i in range(max(100, n_inner // 10)):
        fn(i & 255)
    samples = []
    gc.disable()
    try:
        for _ in range(n_rep):
            t0 = time.perf_counter_ns()
            for i in range(n_inner):
                fn(i & 255)
            samples.append((time.perf_counter_ns() - t0) / n_inner / 1e3)
    finally:
        gc.enable()
    return statistics.median(samples)


def python_timings(urdf: Path, share: Path, n_inner: int, n_rep: int) -> dict[str, tuple[float, float]]:
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    fid = model.getFrameId("tool0")
    robot = ftarm.Robot.from_urdf(urdf, [share])
    rng = np.random.default_rng(0)
    Q = [pin.randomConfiguration(model) for _ in range(256)]
    V = [rng.uniform(-1, 1, 6) for _ in range(256)]
    T = [rng.uniform(-10, 10, 6) for _ in range(256)]
    pose = np.empty((4, 4))

    def pin_tool_pose(k):
        pin.forwardKinematics(model, data, Q[k])
        return pin.updateFramePlacement(model, data, fid).homogeneous

    pairs = {
        "FK": (lambda k: robot.fk(Q[k], "tool0"), lambda k: pin.forwardKinematics(model, data, Q[k])),
        "FK, out=": (lambda k: robot.fk(Q[k], "tool0", out=pose), lambda k: pin.forwardKinematics(model, data, Q[k])),
        "tool pose": (lambda k: robot.fk(Q[k], "tool0"), pin_tool_pose),
        "RNEA": (lambda k: robot.rnea(Q[k], V[k], V[k]), lambda k: pin.rnea(model, data, Q[k], V[k], V[k])),
        "CRBA": (lambda k: robot.mass_matrix(Q[k]), lambda k: pin.crba(model, data, Q[k])),
        "Coriolis matrix": (
            lambda k: robot.coriolis(Q[k], V[k]),
            lambda k: pin.computeCoriolisMatrix(model, data, Q[k], V[k]),
        ),
        "gravity": (lambda k: robot.gravity(Q[k]), lambda k: pin.computeGeneralizedGravity(model, data, Q[k])),
        "ABA": (lambda k: robot.aba(Q[k], V[k], T[k]), lambda k: pin.aba(model, data, Q[k], V[k], T[k])),
        "frame Jacobian": (
            lambda k: robot.jacobian(Q[k], "tool0"),
            lambda k: pin.computeFrameJacobian(model, data, Q[k], fid, pin.LOCAL_WORLD_ALIGNED),
        ),
        "M^-1": (lambda k: robot.mass_matrix_inverse(Q[k]), lambda k: pin.computeMinverse(model, data, Q[k])),
    }
    out = {}
    for label, (ours, theirs) in pairs.items():
        # interleave to share the machine's state fairly
        a, b = [], []
        for _ in range(3):
            a.append(timeit_percall(ours, n_inner, n_rep))
            b.append(timeit_percall(theirs, n_inner, n_rep))
        out[label] = (statistics.median(a), statistics.median(b))
    return out


def rust_timings(urdf: Path, share: Path, n_rep: int) -> dict:
    cmd = ["cargo", "run", "--quiet", "--release", "-p", "ftarm-model", "--example", "bench_kernels", "--", str(urdf), str(share), str(n_rep)]
    return json.loads(subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True).stdout)["timings_us"]


def cpp_timings(build: Path, urdf: Path, n_rep: int) -> dict[str, dict]:
    out = {}
    for kind, model_arg in (("native", build / "ur5.txt"), ("wheel", urdf)):
        exe = build / f"bench_{kind}"
        if exe.exists():
            r = subprocess.run([str(exe), str(model_arg), "tool0", str(n_rep)], check=True, capture_output=True, text=True)
            out[kind] = json.loads(r.stdout)["timings_us"]
    return out


def median_of(runs: list[dict]) -> dict:
    """Per-kernel median of the per-run medians."""
    return {k: {"median": statistics.median(r[k]["median"] for r in runs)} for k in runs[0]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cpp-build", type=Path, help="folder with bench_native, bench_wheel, ur5.txt")
    ap.add_argument("--n-inner", type=int, default=20000)
    ap.add_argument("--n-rep", type=int, default=21)
    ap.add_argument("--rounds", type=int, default=3, help="alternate the Rust and C++ runs this many times")
    ap.add_argument("--json", type=Path, help="write all figures here")
    args = ap.parse_args()
    urdf, share = ur5_urdf()
    # Rust and C++ runs alternate, and each figure is the median over the rounds, so that a
    # burst of load on this shared machine does not land on one side only.
    rust_runs, cpp_runs = [], []
    for _ in range(args.rounds):
        rust_runs.append(rust_timings(urdf, share, args.n_rep))
        if args.cpp_build:
            cpp_runs.append(cpp_timings(args.cpp_build, urdf, args.n_rep))
    rust = median_of(rust_runs)
    cpp = {kind: median_of([r[kind] for r in cpp_runs]) for kind in (cpp_runs[0] if cpp_runs else {})}
    py = python_timings(urdf, share, args.n_inner, args.n_rep)
    print(
        f"UR5 ({urdf.name}), median us per call over {args.rounds} rounds; ratio = ftarm / Pinocchio; "
        f"load {os.getloadavg()[0]:.2f}"
    )
    head = f"{'kernel':16s} {'ftarm Rust':>10s}"
    for kind in cpp:
        head += f" {'Pin C++ ' + kind:>16s} {'ratio':>6s}"
    head += f" {'ftarm Py':>9s} {'Pin Py':>8s} {'ratio':>6s}"
    print(head)
    rows = {}
    for label, rkey, ckeys in KERNELS + PYTHON_ONLY:
        row = {}
        if rkey is None:
            line = f"{label:16s} {'':>10s}" + "".join(f" {'':>16s} {'':>6s}" for _ in cpp)
        else:
            ours = rust[rkey]["median"]
            line = f"{label:16s} {ours:10.3f}"
            row["ftarm_rust"] = ours
            for kind, timings in cpp.items():
                theirs = min(timings[k]["median"] for k in ckeys if k in timings)
                line += f" {theirs:16.3f} {ours / theirs:6.2f}"
                row[f"pinocchio_cpp_{kind}"] = theirs
        pa, pb = py[label]
        line += f" {pa:9.3f} {pb:8.3f} {pa / pb:6.2f}"
        row.update(ftarm_python=pa, pinocchio_python=pb)
        rows[label] = row
        print(line)
    if args.json:
        args.json.write_text(json.dumps({"date": time.strftime("%Y-%m-%d"), "kernels": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
