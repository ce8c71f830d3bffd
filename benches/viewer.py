"""Time and size of a run's pages: DIR/scene.html and DIR/report.html as `ftarm run -o DIR`
writes them, in a fresh process each time (the imports of meshcat and matplotlib counted),
for the hot cell as shipped and retimed to about 10 s of motion.

    python benches/viewer.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile

CHILD = r"""
import sys, time, json
from pathlib import Path
import ftarm
from ftarm import cli
s = ftarm.Scenario.builtin("hotcell")
scale = float(sys.argv[1])
if scale != 1.0:
    d = s.to_dict()
    d["retiming"] = {**d["retiming"], "velocity_scale": scale}
    s = ftarm.Scenario.from_dict(d)
r = s.run()
out = Path(sys.argv[2])
out.mkdir(parents=True, exist_ok=True)
t0 = time.perf_counter()
cli.write_pages(s, r, out)
t = time.perf_counter() - t0
print(json.dumps({"seconds": t, "duration": r.metrics["duration"], "status": r.status,
                  "scene_mb": (out / "scene.html").stat().st_size / 1e6,
                  "report_mb": (out / "report.html").stat().st_size / 1e6}))
"""


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    import json

    for label, scale in [("hotcell as shipped", 1.0), ("hotcell, ~10 s of motion (velocity_scale 0.06)", 0.06)]:
        runs = []
        for _ in range(args.repeats):
            with tempfile.TemporaryDirectory() as d:
                out = subprocess.run([sys.executable, "-c", CHILD, str(scale), d], capture_output=True, text=True, check=True)
                runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
        sec = [r["seconds"] for r in runs]
        r = runs[0]
        print(
            f"{label}: run {r['duration']:.2f} s ({r['status']}); pages written in median {statistics.median(sec):.2f} s "
            f"(max {max(sec):.2f}) over {len(sec)} fresh processes; scene.html {r['scene_mb']:.2f} MB, "
            f"report.html {r['report_mb']:.2f} MB"
        )


if __name__ == "__main__":
    main()
