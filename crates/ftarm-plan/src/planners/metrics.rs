//! Table 1's path metrics, as defined in the docs: motion performance MP (the share of path
//! samples at which the clearance to the obstacles is at least 5 cm, Yoshikawa's
//! manipulability at least 10% of the arm's maximum, and every joint at least 5% of its range
//! from its limits), the minimum clearance, the tool point's travel, and the largest dose rate
//! the tool point meets.

use super::cost::{CostModel, Weights};
use crate::collision::{CollisionData, CollisionWorld};
use crate::dose::DoseField;
use crate::scene::Scene;
use ftarm_model::{Data, frame_forward_kinematics};

#[derive(Clone, Debug, Default, PartialEq)]
pub struct PathMetrics {
    /// Share of samples meeting the three MP conditions (0 to 1).
    pub motion_performance: f64,
    /// Smallest distance to an obstacle over the samples (m).
    pub min_clearance: f64,
    /// Tool-point travel along the samples (m).
    pub tool_length: f64,
    /// Largest dose rate at the tool point over the samples (Sv/h).
    pub max_dose_rate: f64,
    pub samples: usize,
}

/// The metrics of a sampled path (configurations in order, dense enough to stand for it).
pub fn path_metrics(
    world: &CollisionWorld,
    scene: &Scene,
    samples: &[Vec<f64>],
    attenuation: f64,
) -> PathMetrics {
    if samples.is_empty() {
        return PathMetrics::default();
    }
    let model = &*world.model;
    let tool = model.default_frame();
    let dose = DoseField::new(
        &scene.sources,
        scene.background_dose_rate,
        &scene.obstacles,
        attenuation,
    );
    let (first, last) = (&samples[0], &samples[samples.len() - 1]);
    // Weights with l2 > 0, so that the manipulability reference is measured.
    let weights = Weights([0.0, 1.0, 0.0]);
    let mut costs = CostModel::new(world, weights, dose, tool, first, last);
    let mut cd = CollisionData::new(world);
    let mut data = Data::new(model);
    let mut m = PathMetrics {
        min_clearance: f64::INFINITY,
        samples: samples.len(),
        ..PathMetrics::default()
    };
    let mut met = 0;
    let mut prev: Option<nalgebra::Vector3<f64>> = None;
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
    }
    m.motion_performance = met as f64 / samples.len() as f64;
    m
}

/// Waypoints joined by straight edges, sampled at most `step` apart in every joint.
pub fn densify(path: &[Vec<f64>], step: f64) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    for (k, w) in path.windows(2).enumerate() {
        let span = w[0]
            .iter()
            .zip(&w[1])
            .map(|(a, b)| (b - a).abs())
            .fold(0.0, f64::max);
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
    out
}
