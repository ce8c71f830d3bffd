//! Smoothing in the tool point's 3-D workspace with Bezier corner blends (Eqs. 2-4 in 3-D).
//!
//! The tool points of the waypoints form a polyline; every interior corner X_i becomes the
//! quadratic Bezier curve with control points (X_i - d u_in, X_i, X_i + d u_out), d at most
//! `blend` times the shorter adjacent segment and at most `max_blend` m. The arm follows the
//! curve, sampled every `spacing` m, by position-only inverse kinematics from the start's
//! configuration, each sample's solution from the previous one moved 1/r of the way towards
//! the goal's configuration (r samples to go; damped least squares then adds the smallest
//! correction), so the arm's redundancy drifts to the goal's and the curve ends there; it must
//! move no joint more than `max_joint_step` between samples. Should the last solution still
//! differ from the goal's configuration, a joint-space segment joins them.
//! Every segment between consecutive configurations is then certified. A stretch that fails
//! (no IK solution, a jump, or a collision) halves the blends of the corners around it, down to
//! none (the tool on the straight segments), before the smoothing gives up.

use super::bezier::Bezier;
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};
use crate::error::input;
use ftarm_model::spatial::Se3;
use ftarm_model::{Data, IkOptions, frame_forward_kinematics, ik};
use nalgebra::{Matrix3, Vector3};

/// Options of the workspace smoother.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ToolSmoothOptions {
    /// Largest share of the shorter adjacent segment a blend takes (<= 0.5).
    pub blend: f64,
    /// Largest blend length (m).
    pub max_blend: f64,
    /// Distance between the curve's samples (m).
    pub spacing: f64,
    /// Largest joint motion between consecutive samples (rad or m).
    pub max_joint_step: f64,
    /// Halvings of the blends tried before giving up.
    pub retries: usize,
    pub edge_mode: EdgeMode,
}

impl Default for ToolSmoothOptions {
    fn default() -> Self {
        ToolSmoothOptions {
            blend: 0.45,
            max_blend: 0.15,
            spacing: 0.005,
            max_joint_step: 0.1,
            retries: 12,
            edge_mode: EdgeMode::Certified,
        }
    }
}

/// A path smoothed in the workspace: configurations and their tool points, densely sampled.
#[derive(Clone, Debug, Default)]
pub struct ToolPath {
    pub success: bool,
    pub reason: String,
    /// Configurations (the start first, the goal last), every segment between them certified.
    pub q: Vec<Vec<f64>>,
    /// The tool point at each configuration.
    pub x: Vec<Vector3<f64>>,
    /// Corners blended, and corners left sharp.
    pub blends: usize,
    pub corners_kept: usize,
}

/// One stretch of the 3-D curve: a line or a corner blend, and the corners it touches.
struct Stretch {
    points: Vec<Vector3<f64>>,
    corners: [Option<usize>; 2],
}

fn curve(x: &[Vector3<f64>], d: &[f64], spacing: f64) -> Vec<Stretch> {
    let n = x.len();
    let unit = |a: &Vector3<f64>, b: &Vector3<f64>| (b - a).normalize();
    let mut out = Vec::new();
    let mut cursor = x[0];
    let mut last_corner: Option<usize> = None;
    let line = |a: Vector3<f64>, b: Vector3<f64>| -> Vec<Vector3<f64>> {
        let m = (((b - a).norm() / spacing).ceil() as usize).max(1);
        (1..=m)
            .map(|k| a + (b - a) * (k as f64 / m as f64))
            .collect()
    };
    for i in 1..n {
        let corner = i < n - 1 && d[i] > 0.0;
        let target = if corner {
            x[i] - unit(&x[i - 1], &x[i]) * d[i]
        } else {
            x[i]
        };
        if (target - cursor).norm() > 0.0 {
            out.push(Stretch {
                points: line(cursor, target),
                corners: [last_corner, (i < n - 1).then_some(i)],
            });
        }
        cursor = target;
        last_corner = (i < n - 1).then_some(i);
        if corner {
            let end = x[i] + unit(&x[i], &x[i + 1]) * d[i];
            let b = Bezier::new(vec![
                cursor.as_slice().to_vec(),
                x[i].as_slice().to_vec(),
                end.as_slice().to_vec(),
            ]);
            // The quadratic is no longer than its control polygon, 2 d.
            let m = ((2.0 * d[i] / spacing).ceil() as usize).max(2);
            let mut p = [0.0; 3];
            let points = (1..=m)
                .map(|k| {
                    b.eval(k as f64 / m as f64, &mut p);
                    Vector3::from(p)
                })
                .collect();
            out.push(Stretch {
                points,
                corners: [Some(i), None],
            });
            cursor = end;
        }
    }
    out
}

/// Smooth the waypoint path `path` in the workspace (see the module docs). Options out of
/// their range, or a spacing that would take more samples than [`ftarm_model::limits`]
/// allows, are errors; a path that cannot be smoothed is a `ToolPath` without success.
pub fn smooth_tool_path(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    path: &[Vec<f64>],
    o: &ToolSmoothOptions,
) -> crate::Result<ToolPath> {
    o.validate()?;
    follow(world, cd, path, o)
}

impl ToolSmoothOptions {
    /// Check every option's range; the error names the option.
    pub fn validate(&self) -> crate::Result<()> {
        if !(0.0..=0.5).contains(&self.blend) {
            return Err(input(
                "blend",
                format!("must be in [0, 0.5], got {}", self.blend),
            ));
        }
        for (name, v) in [
            ("max_blend", self.max_blend),
            ("spacing", self.spacing),
            ("max_joint_step", self.max_joint_step),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(input(name, format!("must be positive and finite, got {v}")));
            }
        }
        Ok(())
    }
}

fn follow(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    path: &[Vec<f64>],
    o: &ToolSmoothOptions,
) -> crate::Result<ToolPath> {
    let model = &*world.model;
    let tool = model.default_frame();
    let mut data = Data::new(model);
    let fail = |reason: String| ToolPath {
        reason,
        ..ToolPath::default()
    };
    match path {
        [] => return Ok(fail("there is no path to smooth".into())),
        // A path at rest: nothing to blend.
        [q] => {
            return Ok(ToolPath {
                success: true,
                reason: String::new(),
                q: vec![q.clone()],
                x: vec![frame_forward_kinematics(model, &mut data, q, tool).translation],
                blends: 0,
                corners_kept: 0,
            });
        }
        _ => {}
    }
    // Tool points, consecutive repeats dropped (they make no corner).
    let mut x: Vec<Vector3<f64>> = Vec::new();
    for q in path {
        let p = frame_forward_kinematics(model, &mut data, q, tool).translation;
        if x.last().is_none_or(|l| (l - p).norm() > 1e-9) {
            x.push(p);
        }
    }
    let (start, goal) = (&path[0], &path[path.len() - 1]);
    let n = x.len();
    let share = o.blend.clamp(0.0, 0.5);
    let mut d = vec![0.0; n];
    let mut corners = 0;
    for i in 1..n.saturating_sub(1) {
        let (a, b) = (x[i] - x[i - 1], x[i + 1] - x[i]);
        // A straight continuation needs no blend.
        if 1.0 - a.normalize().dot(&b.normalize()) > 1e-12 {
            d[i] = (share * a.norm().min(b.norm())).min(o.max_blend);
            corners += 1;
        }
    }
    // The curve's samples: the polyline's length over the spacing, plus a few per corner.
    let travel: f64 = x.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let samples = travel / o.spacing + 3.0 * n as f64;
    ftarm_model::limits::check_samples(samples, 24 + 24 + 8 * model.dof())
        .map_err(|e| input("spacing", format!("{:e} m {e}", o.spacing)))?;
    let ik_options = IkOptions {
        position_only: true,
        max_iterations: 100,
        position_tolerance: 1e-7,
        max_step: o.max_joint_step,
        restarts: 0,
        ..IkOptions::default()
    };
    let mut ik_data = Data::new(model);
    let mut reason = String::new();
    for _round in 0..=o.retries {
        let stretches = curve(&x, &d, o.spacing);
        let mut qs = vec![start.clone()];
        let mut xs = vec![x[0]];
        let mut failed: Option<usize> = None;
        let mut remaining: usize = stretches.iter().map(|st| st.points.len()).sum();
        'follow: for (s, st) in stretches.iter().enumerate() {
            for p in &st.points {
                let prev = qs.last().unwrap().clone();
                // The IK starts from the previous solution moved 1/r of the way to the goal's
                // configuration (r samples to go): the arm's redundancy drifts towards the goal
                // and the last sample is the goal configuration itself.
                let seed: Vec<f64> = prev
                    .iter()
                    .zip(goal)
                    .map(|(a, b)| a + (b - a) / remaining as f64)
                    .collect();
                remaining -= 1;
                let sol = ik(
                    model,
                    &mut ik_data,
                    &Se3::new(Matrix3::identity(), *p),
                    tool,
                    &seed,
                    &ik_options,
                );
                let step = sol
                    .q
                    .iter()
                    .zip(&prev)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                if !sol.success || step > o.max_joint_step {
                    reason = format!("no continuous IK solution along the curve at {p:?}");
                    failed = Some(s);
                    break 'follow;
                }
                if !cd.check_edge(world, &prev, &sol.q, o.edge_mode).free {
                    reason = format!("the arm collides along the curve near {p:?}");
                    failed = Some(s);
                    break 'follow;
                }
                qs.push(sol.q);
                xs.push(*p);
            }
        }
        if failed.is_none() {
            // From the curve's end (the goal's tool point) to the goal's configuration.
            let last = qs.last().unwrap().clone();
            if !cd.check_edge(world, &last, goal, o.edge_mode).free {
                reason =
                    "the arm collides between the curve's end and the goal configuration".into();
                failed = stretches.len().checked_sub(1);
            } else {
                if last != *goal {
                    qs.push(goal.clone());
                    xs.push(frame_forward_kinematics(model, &mut data, goal, tool).translation);
                }
                // Interior corners only: a tool that never moves (n = 1) has none.
                let blends = d
                    .iter()
                    .take(n.saturating_sub(1))
                    .skip(1)
                    .filter(|v| **v > 0.0)
                    .count();
                return Ok(ToolPath {
                    success: true,
                    reason: String::new(),
                    q: qs,
                    x: xs,
                    blends,
                    corners_kept: corners - blends,
                });
            }
        }
        // Less blending around the failure; with no blend left there, nothing more to try.
        let Some(s) = failed else { break };
        let mut changed = false;
        for c in stretches[s].corners.iter().flatten() {
            if d[*c] > 0.0 {
                d[*c] = if d[*c] > 2e-3 { 0.5 * d[*c] } else { 0.0 };
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    Ok(fail(reason))
}
