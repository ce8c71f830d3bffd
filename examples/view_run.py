"""Watch the default hot-cell run: write it as one self-contained page (scene.html, which
plays, pauses and scrubs from disk with no network) and its report (report.html), then, with
--live, show it in meshcat's live viewer (a server on 127.0.0.1).

    python examples/view_run.py [out_dir] [--live]
"""

import sys
from pathlib import Path

import ftarm
from ftarm import report

out = Path(next((a for a in sys.argv[1:] if not a.startswith("--")), "hotcell_run"))
scenario = ftarm.Scenario.builtin("hotcell")
result = scenario.run()
page = result.save_html(out / "scene.html")
print(f"{result!r}\nwrote {page} ({page.stat().st_size / 1e6:.1f} MB): open it in a browser")
print(f"wrote {report.run_report(result, out / 'report.html')}")
if "--live" in sys.argv:
    vis = result.view(open_browser=True)
    input(f"meshcat at {vis.url()}; press Enter to end ")
