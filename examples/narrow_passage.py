"""Plan through a narrow passage (the built-in `shelf` scene: leave the lower compartment of an
open shelf, enter the one above) with the improved A*: its lattice search gives up there and
RRT-Connect's path, shortcut, stands in; partial shortcuts then tighten it."""

import numpy as np

import ftarm

robot = ftarm.Robot.builtin("ur5")
scene = ftarm.Scene.builtin("shelf")
world = ftarm.CollisionWorld(robot, scene)
blocked = not world.check_edge(scene.start, scene.goal).free
print(f"the straight edge from start to goal is {'blocked' if blocked else 'free'}")

for tries in [0, 300]:
    options = ftarm.IastarOptions(weights=(1.0, 0.0, 0.0), partial_shortcuts=tries, seed=0)
    res = ftarm.plan(robot, scene, planner=options, world=world)
    assert res.success, res.reason
    st = res.stats
    print(
        f"partial_shortcuts={tries:3d}: {st['waypoints']:3d} waypoints  {st['joint_length']:.3f} rad  "
        f"{st['planning_time'] * 1e3:.1f} ms"
    )
    # Every edge certified again, then sampled at 0.005 rad.
    path = res.path
    assert all(world.check_edge(a, b).free for a, b in zip(path[:-1], path[1:]))
    dense = np.vstack([a + s * (b - a) for a, b in zip(path[:-1], path[1:]) for s in np.linspace(0, 1, 400)])
    assert not world.in_collision(dense).any()

# ftarm's RRT-Connect alone, for comparison: a path as grown, not shortened.
rrt = ftarm.plan(robot, scene, planner="rrtconnect", world=world)
print(f"rrtconnect: {rrt.stats['joint_length']:.3f} rad, {rrt.stats['planning_time'] * 1e3:.1f} ms")
