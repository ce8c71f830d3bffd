"""A scenario built from a shipped one, with typed options: the PID controller instead of the
NTSM one, a stricter monitor, and the goal's whole pose after a lost joint. The same run is
then written as TOML, which `ftarm run FILE` would run again."""

import tempfile
from pathlib import Path

import ftarm

d = ftarm.Scenario.builtin("hotcell").to_dict()
print(ftarm.PidOptions())  # every option with its default
d["controller"] = ftarm.PidOptions(kp=600.0, kd=50.0)
d["monitor"] = ftarm.MonitorOptions(noise=1e-5, threshold_sigma=6.0)
d["supervisor"] = ftarm.SupervisorOptions(replan_goal="pose")
scenario = ftarm.Scenario.from_dict(d)
result = scenario.run()
print(result.status, "-", result.reason or "the goal is reached")
for e in result.events:
    if e["kind"] in ("isolated", "accommodated", "replanned", "infeasible"):
        print(f"  {e['t']:.3f} s {e['kind']}: {e.get('joint', '')} {e['detail']}")

path = Path(tempfile.mkdtemp()) / "hotcell_pid.toml"
path.write_text(scenario.to_toml())
again = ftarm.Scenario.from_file(path)
print("written and read back equal:", again.to_dict() == scenario.to_dict())
