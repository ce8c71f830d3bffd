//! Table 1's path metrics, as defined in the docs: motion performance MP (the share of path
//! samples at which the clearance to the obstacles is at least 5 cm, Yoshikawa's
//! manipulability at least 10% of the arm's maximum, and every joint at least 5% of its range
//! from its limits), the minimum clearance, the tool point's travel and its largest curvature,
//! and the largest dose rate the tool point meets; and, for a timed trajectory, the dose the
//! tool point accumulates.

use super::cost::{CostModel, Weights};
use crate::collision::{CollisionData, CollisionWorld};
use crate::dose::DoseField;
use crate::dose_points::ArmPoints;
use crate::scene::Scene;
use ftarm_model::{Data, frame_forward_kinematics};

/// The dose (Sv) each of `points` accumulates along a timed trajectory (the trapezoidal
/// integral over `t` (s) of the dose rate (Sv/h) there), in the order of `points.names`.
pub fn trajectory_dose_per_point(
    world: &CollisionWorld,
    scene: &Scene,
    t: &[f64],
    q: &[Vec<f64>],
    attenuation: f64,
    points: &ArmPoints,
) -> crate::Result<Vec<f64>> {
    let model = &*world.model;
    let dose = DoseField::of_scene(scene, attenuation)?;
    let mut out = vec![0.0; points.len()];
    if dose.is_zero() || q.is_empty() {
        return Ok(out);
    }
    let mut data = Data::new(model);
    let mut x = Vec::new();
    let mut rates = |q: &[f64]| -> Vec<f64> {
        points.positions(model, &mut data, q, &mut x);
        x.iter().map(|p| dose.rate(p)).collect()
    };
    let mut before = rates(&q[0]);
    for k in 1..t.len().min(q.len()) {
        let now = rates(&q[k]);
        for (d, (a, b)) in out.iter_mut().zip(before.iter().zip(&now)) {
            *d += 0.5 * (a + b) * (t[k] - t[k - 1]) / 3600.0;
        }
        before = now;
    }
    Ok(out)
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct PathMetrics {
    /// Share of samples meeting the three MP conditions (0 to 1).
    pub motion_performance: f64,
    /// Smallest distance to an obstacle over the samples (m).
    pub min_clearance: f64,
    /// Tool-point travel along the samples (m).
    pub tool_length: f64,
    /// Largest curvature of the tool point's curve (1/m): Eq. 4 in 3D, |p' x p''| / |p'|^3,
    /// estimated at each interior sample as the inverse radius of the circle through it and
    /// its neighbours (exact on circles), over the samples at least `CURVE_SPACING` apart (a
    /// tool that barely moves, as when the arm turns about it, says nothing of the curve); a
    /// sharp corner reads as about 1 / the spacing.
    pub tool_max_curvature: f64,
    /// Largest dose rate at the tool point over the samples (Sv/h).
    pub max_dose_rate: f64,
    pub samples: usize,
}

/// The least tool travel (m) between the samples the curvature is measured on.
pub const CURVE_SPACING: f64 = 1e-3;

/// Curvature of the circle through three points (0 when they are in a line or two coincide).
pub fn menger_curvature(
    a: &nalgebra::Vector3<f64>,
    b: &nalgebra::Vector3<f64>,
    c: &nalgebra::Vector3<f64>,
) -> f64 {
    let (ab, bc, ca) = ((b - a).norm(), (c - b).norm(), (a - c).norm());
    let denom = ab * bc * ca;
    if denom <= 1e-300 {
        return 0.0;
    }
    2.0 * (b - a).cross(&(c - a)).norm() / denom
}

/// The dose (Sv) the tool point accumulates along a timed trajectory: the trapezoidal integral
/// over `t` (s) of the dose rate (Sv/h) at the tool of each configuration of `q`.
pub fn trajectory_dose(
    world: &CollisionWorld,
    scene: &Scene,
    t: &[f64],
    q: &[Vec<f64>],
    attenuation: f64,
) -> crate::Result<f64> {
    let model = &*world.model;
    let tool = model.default_frame();
    let dose = DoseField::of_scene(scene, attenuation)?;
    if dose.is_zero() {
        return Ok(0.0);
    }
    let mut data = Data::new(model);
    let rates: Vec<f64> = q
        .iter()
        .map(|q| dose.rate(&frame_forward_kinematics(model, &mut data, q, tool).translation))
        .collect();
    let mut sv_h = 0.0;
    for k in 1..t.len().min(rates.len()) {
        sv_h += 0.5 * (rates[k] + rates[k - 1]) * (t[k] - t[k - 1]);
    }
    Ok(sv_h / 3600.0)
}

/// The metrics of a sampled path (configurations in order, dense enough to stand for it).
pub fn path_metrics(
    world: &CollisionWorld,
    scene: &Scene,
    samples: &[Vec<f64>],
    attenuation: f64,
) -> crate::Result<PathMetrics> {
    let dose = DoseField::of_scene(scene, attenuation)?;
    if samples.is_empty() {
        return Ok(PathMetrics::default());
    }
    let model = &*world.model;
    let tool = model.default_frame();
    let (first, last) = (&samples[0], &samples[samples.len() - 1]);
    // Weights with l2 > 0, so that the manipulability reference is measured.
    let weights = Weights([0.0, 1.0, 0.0]);
    let points = crate::dose_points::ArmPoints::tool(model);
    let mut costs = CostModel::new(world, weights, dose, tool, points, first, last);
    let mut cd = CollisionData::new(world);
    let mut data = Data::new(model);
    let mut m = PathMetrics {
        min_clearance: f64::INFINITY,
        samples: samples.len(),
        ..PathMetrics::default()
    };
    let mut met = 0;
    let mut prev: Option<nalgebra::Vector3<f64>> = None;
    // The curvature's own samples: the last two at least CURVE_SPACING apart.
    let (mut c1, mut c2): (
        Option<nalgebra::Vector3<f64>>,
        Option<nalgebra::Vector3<f64>>,
    ) = (None, None);
    for q in samples {
        let pc = costs.at(&mut cd, q);
        met += pc.meets_mp as usize;
        m.max_dose_rate = m.max_dose_rate.max(pc.dose_rate);
        m.min_clearance = m
            .min_clearance
            .min(cd.clearance_capped(world, q, f64::INFINITY, true));
        let x = frame_forward_kinematics(model, &mut data, q, tool).translation;
        if let Some(p) = prev {
            m.tool_length += (x - p).norm();
        }
        prev = Some(x);
        match (c1, c2) {
            (_, None) => c2 = Some(x),
            (a, Some(b)) if (x - b).norm() >= CURVE_SPACING => {
                if let Some(a) = a {
                    m.tool_max_curvature = m.tool_max_curvature.max(menger_curvature(&a, &b, &x));
                }
                c1 = Some(b);
                c2 = Some(x);
            }
            _ => {}
        }
    }
    m.motion_performance = met as f64 / samples.len() as f64;
    Ok(m)
}

/// Waypoints joined by straight edges, sampled at most `step` apart in every joint; `step`
/// must be positive and the count within [`ftarm_model::limits`] (`arg` names it on error).
pub fn densify(path: &[Vec<f64>], step: f64, arg: &str) -> crate::Result<Vec<Vec<f64>>> {
    if !(step.is_finite() && step > 0.0) {
        return Err(crate::error::input(
            arg,
            format!("must be positive and finite, got {step}"),
        ));
    }
    let spans: Vec<f64> = path
        .windows(2)
        .map(|w| {
            w[0].iter()
                .zip(&w[1])
                .map(|(a, b)| (b - a).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let count: f64 = spans.iter().map(|s| (s / step).ceil() + 1.0).sum();
    let dof = path.first().map_or(0, Vec::len);
    ftarm_model::limits::check_samples(count, 24 + 8 * dof)
        .map_err(|e| crate::error::input(arg, format!("{step:e} {e}")))?;
    let mut out = Vec::new();
    for (k, (w, span)) in path.windows(2).zip(&spans).enumerate() {
        let n = ((span / step).ceil() as usize).max(1);
        for i in usize::from(k > 0)..=n {
            let s = i as f64 / n as f64;
            out.push(
                w[0].iter()
                    .zip(&w[1])
                    .map(|(a, b)| a + s * (b - a))
                    .collect(),
            );
        }
    }
    if path.len() == 1 {
        out.push(path[0].clone());
    }
    Ok(out)
}
