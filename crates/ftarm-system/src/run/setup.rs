//! What a scenario names, built: the robot, the scene, the collision world, the start and the
//! goal (as joint values and as the tool pose they give).

use crate::error::{Result, field};
use crate::scenario::Scenario;
use ftarm_control::Fault;
use ftarm_model::spatial::Se3;
use ftarm_model::{Data, IkOptions, Model, frame_forward_kinematics, ik};
use ftarm_plan::{CollisionData, CollisionWorld, Scene};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// A scenario's robot, scene, world, task and faults, ready to plan and run.
pub struct Setup {
    /// The robot.
    pub model: Arc<Model>,
    /// Its tool frame (the model's default frame).
    pub tool: usize,
    /// The scene.
    pub scene: Scene,
    /// The collision world of the robot in the scene.
    pub world: Arc<CollisionWorld>,
    /// The start configuration.
    pub start: Vec<f64>,
    /// The goal configuration.
    pub goal: Vec<f64>,
    /// The tool's pose at the goal.
    pub goal_pose: Se3,
    /// Where the tool ends the task: the goal's pose, or the start's after round trips.
    pub end_pose: Se3,
    /// The faults the run injects.
    pub faults: Vec<Fault>,
}

impl Setup {
    /// Build what `s` names; `source` names the scenario in errors.
    pub fn new(s: &Scenario, source: &str) -> Result<Setup> {
        let model = Arc::new(s.robot.load(&s.base_dir)?);
        if model.dof() == 0 {
            return Err(field(source, "robot", "has no moving joints"));
        }
        let scene = s.scene.load(source, &s.base_dir)?;
        let world = Arc::new(CollisionWorld::new(
            model.clone(),
            &scene.obstacles,
            &s.collision,
        )?);
        let tool = model.default_frame();
        let joints = |given: &Option<Vec<f64>>, own: &Option<Vec<f64>>, what: &str| {
            let q = given.clone().or_else(|| own.clone()).ok_or_else(|| {
                field(
                    source,
                    &format!("task.{what}"),
                    "not given, and the scene has none",
                )
            })?;
            if q.len() != model.dof() {
                return Err(field(
                    source,
                    &format!("task.{what}"),
                    format!("{} values for a robot of {} joints", q.len(), model.dof()),
                ));
            }
            Ok(q)
        };
        let start = joints(&s.task.start, &scene.start, "start")?;
        let mut cd = CollisionData::new(&world);
        let at = |what: &str, e: ftarm_plan::PlanError| {
            field(source, &format!("task.{what}"), e.to_string())
        };
        ftarm_plan::planners::check_endpoint(&world, &mut cd, &start, "start")
            .map_err(|e| at("start", e))?;
        let mut data = Data::new(&model);
        let (goal, goal_pose) = match &s.task.goal_pose {
            Some(p) => {
                let target = p.to_se3();
                let q = solve_goal(&world, &mut cd, &mut data, &target, tool, &start, None, (1e-6, 1e-6), 200, s.simulation.seed)
                    .ok_or_else(|| {
                        field(
                            source,
                            "task.goal_pose",
                            "no collision-free configuration within the joint limits reaches this pose (200 IK attempts)",
                        )
                    })?;
                (q, target)
            }
            None => {
                let q = joints(&s.task.goal, &scene.goal, "goal")?;
                let x = frame_forward_kinematics(&model, &mut data, &q, tool);
                (q, x)
            }
        };
        ftarm_plan::planners::check_endpoint(&world, &mut cd, &goal, "goal")
            .map_err(|e| at("goal", e))?;
        let end_pose = match s.task.cycles {
            None => goal_pose,
            Some(0) => return Err(field(source, "task.cycles", "must be at least 1")),
            // Round trips end where they began.
            Some(_) => frame_forward_kinematics(&model, &mut data, &start, tool),
        };
        let faults = s
            .faults
            .iter()
            .enumerate()
            .map(|(k, f)| f.to_fault(&model, source, &format!("faults[{k}]")))
            .collect::<Result<Vec<_>>>()?;
        Ok(Setup {
            model,
            tool,
            scene,
            world,
            start,
            goal,
            goal_pose,
            end_pose,
            faults,
        })
    }
}

/// A collision-free configuration within the limits whose tool reaches `target` (with
/// `free` left free, when given) within `accept` (m, rad): IK from `near` first, then from
/// seeded random starts, up to `attempts` in all; the first that holds is returned. (IK
/// itself aims at 1e-6; `accept` takes a goal that the arm reaches only to within it, as a
/// least-squares pose, when the exact one is out of reach.)
#[allow(clippy::too_many_arguments)]
pub fn solve_goal(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    data: &mut Data,
    target: &Se3,
    tool: usize,
    near: &[f64],
    free: Option<IkFree>,
    accept: (f64, f64),
    attempts: usize,
    seed: u64,
) -> Option<Vec<f64>> {
    let model = &world.model;
    let o = IkOptions {
        position_only: matches!(free, Some(IkFree::Rotation)),
        free_axis: match free {
            Some(IkFree::Axis(a)) => Some(a),
            _ => None,
        },
        restarts: 0,
        ..IkOptions::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut q0 = near.to_vec();
    for k in 0..attempts.max(1) {
        if k > 0 {
            // Each later attempt from a seeded random configuration within the limits.
            ftarm_model::sample_in_limits(model, &mut rng, &mut q0);
        }
        let r = ik(model, data, target, tool, &q0, &o);
        let close = r.position_error <= accept.0 && r.rotation_error <= accept.1;
        if (r.success || close)
            && within_limits(model, &r.q)
            && cd.first_collision(world, &r.q).is_none()
        {
            return Some(r.q);
        }
    }
    None
}

/// What a reduced arm's IK leaves free of the tool's orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IkFree {
    /// Rotation about this axis of the tool frame.
    Axis([f64; 3]),
    /// All rotation (position only).
    Rotation,
}

fn within_limits(model: &Model, q: &[f64]) -> bool {
    q.iter()
        .enumerate()
        .all(|(j, x)| *x >= model.limits[j + 1].lower && *x <= model.limits[j + 1].upper)
}
