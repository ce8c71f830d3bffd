"""A supervised run (Fig. 5): the hot cell's pick-and-place under an additive fault and a joint
that locks mid-task. The monitor detects and isolates both; the controller compensates the
first; the supervisor stops the arm along its path, replans on the five joints left and goes
on to the goal. Then the same scenario from a dict, with the lock on the shoulder pan: the
flask is out of reach of the joints left, and the run ends `infeasible`, at rest."""

import ftarm

scenario = ftarm.Scenario.builtin("hotcell")
result = scenario.run()
for e in result.events:
    print(f"{e['t']:7.3f} s  {e['kind']:<13} {e.get('joint', ''):<20} {e['detail']}")
m = result.metrics
print(result.status, f"{1e3 * m['position_error']:.3f} mm", f"replanned in {1e3 * m['replan_times'][0]:.2f} ms")

d = scenario.to_dict()
d["faults"] = [{"kind": "locked", "joint": "shoulder_pan_joint", "onset": 0.5}]
other = ftarm.Scenario.from_dict(d).run()
print(other.status, "-", other.reason)
