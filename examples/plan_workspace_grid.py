"""Improved A* on the tool point's 3-D workspace grid (the paper maps its path into 3-D), then
Bezier smoothing of the tool's path in 3-D, compared with the joint-space lattice."""

import ftarm

robot = ftarm.Robot.builtin("ur5")
scene = ftarm.Scene.builtin("seed3boxes")
world = ftarm.CollisionWorld(robot, scene)

for space, options in [("joint", ftarm.IastarOptions()), ("workspace", ftarm.IastarWorkspaceOptions())]:
    res = ftarm.plan(robot, scene, planner=options, world=world)
    assert res.success, res.reason
    st, m = res.stats, res.metrics(scene, step=0.005)
    print(
        f"{space:9s}: {st['nodes_expanded']:3d} expansions, {st['waypoints']} waypoints, "
        f"{st['joint_length']:.3f} rad, tool {m['tool_length']:.3f} m, MP {m['motion_performance']:.1f}%, "
        f"{st['planning_time'] * 1e3:.1f} ms"
    )
    sm = res.smooth_tool()
    ms = sm.metrics(world, scene, step=0.005)
    print(
        f"           smoothed in 3-D: {sm.stats['tool_blends']} tool corners blended, tool "
        f"{ms['tool_length']:.3f} m, largest tool curvature {m['tool_max_curvature']:.0f} -> "
        f"{ms['tool_max_curvature']:.1f} 1/m"
    )
    assert not world.in_collision(sm.sample(0.005)).any()
