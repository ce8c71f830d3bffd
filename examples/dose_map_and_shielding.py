"""Shielding by material and a dose map from survey readings: a lead wall cuts a source's
rate behind it; readings of the same source, interpolated, stand in for it in the planner's
cost; and the dose each joint's actuator takes along the motion."""

import numpy as np

import ftarm

robot = ftarm.Robot.builtin("ur5")

# A 2 Sv/h-at-1-m source beside the paper's boxes, and the same cell with a 1 cm lead sheet
# between the source and the arm's way.
truth = ftarm.Scene.builtin("seed3boxes")
truth.add_source([0.3, 0.0, 0.45], 2.0, name="hot")
shielded = ftarm.Scene.builtin("seed3boxes")
shielded.add_source([0.3, 0.0, 0.45], 2.0, name="hot")
shielded.add_obstacle(name="sheet", type="box", size=[0.4, 0.01, 0.4], position=[0.3, 0.15, 0.45], material="lead")
behind = [0.3, 0.3, 0.45]
print(f"behind the sheet: {truth.dose_rate(behind):.3f} Sv/h bare, {shielded.dose_rate(behind):.4f} Sv/h with 1 cm of lead")

# Survey readings every 0.2 m (none within 10 cm of the source), interpolated.
g = np.arange(-1.0, 1.01, 0.2)
points = np.array([[x, y, z] for x in g for y in g for z in np.arange(0.0, 1.01, 0.2)])
keep = (np.linalg.norm(points, axis=1) <= 1.0) & (np.linalg.norm(points - [0.3, 0.0, 0.45], axis=1) >= 0.1)
points = points[keep]
mapped = ftarm.Scene.builtin("seed3boxes")
mapped.set_survey(points, truth.dose_rate(points))
probe = np.array([[0.5, 0.3, 0.3], [0.1, -0.4, 0.6], [0.6, 0.0, 0.7]])
print("true rate:", np.round(truth.dose_rate(probe), 4), " the map's:", np.round(mapped.dose_rate(probe), 4))

# Plan with a dose weight on the source and on its map, and take the dose per joint in the true
# field (the motions smoothed and run at half speed).
world = ftarm.CollisionWorld(robot, truth)
aware = {"iastar": {"weights": [0.7, 0.0, 0.3], "inflation": 3.0}}
blind = {"iastar": {"weights": [1.0, 0.0, 0.0]}}
for label, scene, planner in [("dose-blind", truth, blind), ("on the source", truth, aware), ("on the map", mapped, aware)]:
    res = ftarm.plan(robot, scene, planner=planner, world=world)
    assert res.success, res.reason
    traj = res.smooth().retime(velocity_scale=0.5)
    doses = ftarm.dose_per_point(world, truth, traj.t, traj.q)
    worst = max(doses, key=doses.get)
    print(f"{label:14s} {1e3 * sum(doses.values()):7.2f} mSv over the joints and the tool; most at {worst} ({1e3 * doses[worst]:.2f} mSv)")
