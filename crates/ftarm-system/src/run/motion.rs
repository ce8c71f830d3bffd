//! One motion: plan with the scenario's planner, smooth, retime; on the full arm or on the arm
//! that remains after a joint is lost (whose retiming limits are the kept joints').

use crate::error::Result;
use crate::scenario::{PlannerSpec, RetimingSpec, SmoothingSpec};
use ftarm_plan::{
    CollisionData, CollisionWorld, PlanResult, RetimeOptions, Scene, SmoothOptions, SmoothPath,
    Trajectory,
};

/// A planned, smoothed and timed motion.
pub struct Motion {
    /// The planner's result (its waypoints).
    pub plan: PlanResult,
    /// The smoothed path.
    pub path: SmoothPath,
    /// The path in time, sampled at the retiming period.
    pub trajectory: Trajectory,
}

/// Why no motion was made, and what the planner spent.
#[derive(Clone, Debug)]
pub struct NoMotion {
    /// What failed: the planner's status and reason, or the smoothing's.
    pub reason: String,
    /// The planner's time (s), whether or not it found a path.
    pub planning_time: f64,
    /// The planner's expansions or samples.
    pub nodes_expanded: usize,
}

impl std::fmt::Display for NoMotion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.reason)
    }
}

/// Plan from `start` to `goal` in `world` with `planner` (a result without a path is a
/// status, not an error; an error is a bad option or input).
pub fn plan(
    world: &CollisionWorld,
    scene: &Scene,
    start: &[f64],
    goal: &[f64],
    planner: &PlannerSpec,
) -> Result<PlanResult> {
    Ok(planner.planner().plan(world, scene, start, goal)?)
}

/// Smooth a planner's waypoints as `smoothing` says; `Ok(Err(reason))` when the tool-path
/// smoother can follow no blend.
pub fn smooth(
    world: &CollisionWorld,
    waypoints: &[Vec<f64>],
    smoothing: &SmoothingSpec,
) -> Result<std::result::Result<SmoothPath, String>> {
    let mut cd = CollisionData::new(world);
    Ok(match smoothing {
        SmoothingSpec::Joint(o) => Ok(ftarm_plan::smooth(world, &mut cd, waypoints, o)),
        SmoothingSpec::Tool(o) => {
            let tool = ftarm_plan::smooth_tool_path(world, &mut cd, waypoints, o)?;
            if tool.success {
                Ok(ftarm_plan::smooth(
                    world,
                    &mut cd,
                    &tool.q,
                    &SmoothOptions::default(),
                ))
            } else {
                Err(tool.reason)
            }
        }
        SmoothingSpec::None => Ok(SmoothPath::polyline(waypoints)),
    })
}

/// The retiming options for the joints `kept` (indices into the full arm's joints) of a model
/// whose joints are those: limits from `retiming` where given, else the URDF's velocity
/// limits and twice them per second for acceleration.
pub fn retime_options(
    source: &str,
    world: &CollisionWorld,
    kept: &[usize],
    full_dof: usize,
    retiming: &RetimingSpec,
) -> Result<RetimeOptions> {
    let model = &world.model;
    let bad = |f: &str, m: String| crate::error::field(source, &format!("retiming.{f}"), m);
    for (name, given) in [
        ("velocity_limits", &retiming.velocity_limits),
        ("acceleration_limits", &retiming.acceleration_limits),
    ] {
        if let Some(v) = given {
            if v.len() != full_dof {
                return Err(bad(
                    name,
                    format!("{} values for a robot of {full_dof} joints", v.len()),
                ));
            }
            if let Some(x) = v.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
                return Err(bad(
                    name,
                    format!("each must be finite and positive, got {x}"),
                ));
            }
        }
    }
    let scale = retiming.velocity_scale;
    if !(scale.is_finite() && scale > 0.0 && scale <= 1.0) {
        return Err(bad(
            "velocity_scale",
            format!("must be in (0, 1], got {scale}"),
        ));
    }
    let pick = |v: &Option<Vec<f64>>| {
        v.as_ref()
            .map(|v| kept.iter().map(|&j| v[j]).collect::<Vec<f64>>())
    };
    let urdf: Vec<f64> = model.limits.iter().skip(1).map(|l| l.velocity).collect();
    let v = pick(&retiming.velocity_limits).unwrap_or(urdf);
    if let Some(j) = v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
        return Err(bad(
            "velocity_limits",
            format!(
                "joint '{}' has no finite positive velocity limit; give retiming.velocity_limits",
                model.joint_names[j + 1]
            ),
        ));
    }
    let a =
        pick(&retiming.acceleration_limits).unwrap_or_else(|| v.iter().map(|x| 2.0 * x).collect());
    Ok(RetimeOptions {
        velocity_limits: v.iter().map(|x| x * retiming.velocity_scale).collect(),
        acceleration_limits: a,
        dt: retiming.dt,
        ds: 0.002,
    })
}

/// Plan, smooth and retime; `Ok(Err(why))` when there is no motion to make.
#[allow(clippy::too_many_arguments)]
pub fn make_motion(
    source: &str,
    world: &CollisionWorld,
    scene: &Scene,
    start: &[f64],
    goal: &[f64],
    kept: &[usize],
    full_dof: usize,
    planner: &PlannerSpec,
    smoothing: &SmoothingSpec,
    retiming: &RetimingSpec,
) -> Result<std::result::Result<Motion, NoMotion>> {
    use crate::error::in_section;
    let retime = retime_options(source, world, kept, full_dof, retiming)?;
    let p = plan(world, scene, start, goal, planner)
        .map_err(|e| in_section(e, source, planner.section()))?;
    let no_motion = |reason: String| NoMotion {
        reason,
        planning_time: p.planning_time,
        nodes_expanded: p.nodes_expanded,
    };
    if !p.success() {
        return Ok(Err(no_motion(format!(
            "{} ({}): {}",
            planner.name(),
            p.status.name(),
            p.reason
        ))));
    }
    let path = match smooth(world, &p.path, smoothing)
        .map_err(|e| in_section(e, source, smoothing.section()))?
    {
        Ok(path) => path,
        Err(reason) => return Ok(Err(no_motion(format!("tool-path smoothing: {reason}")))),
    };
    let trajectory =
        ftarm_plan::retime(&path, &retime).map_err(|e| in_section(e.into(), source, "retiming"))?;
    Ok(Ok(Motion {
        plan: p,
        path,
        trajectory,
    }))
}
