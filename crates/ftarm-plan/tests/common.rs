//! Shared fixtures: the built-in UR5 and the paper's three-box scene.
#![allow(dead_code)]

use ftarm_model::spatial::Se3;
use ftarm_plan::collision::convert::quat_wxyz_to_matrix;
use ftarm_plan::{CollisionWorld, Obstacle, ShapeSpec, WorldOptions};
use nalgebra::Vector3;
use std::sync::Arc;

pub const START: [f64; 6] = [-1.2, -1.2, 1.5, -1.87, -1.57, 0.0];
pub const GOAL: [f64; 6] = [1.2, -1.2, 1.5, -1.87, -1.57, 0.0];

pub fn three_boxes() -> Vec<Obstacle> {
    let boxes = [
        (
            "box_small_0.20",
            [0.44, 0.41, 0.1],
            [0.1, 0.1, 0.1],
            [1.0, 0.0, 0.0, 0.0],
        ),
        (
            "box_mid_0.35x0.30x0.30",
            [0.58, -0.21, 0.15],
            [0.175, 0.15, 0.15],
            [1.0, 0.0, 0.0, 0.0],
        ),
        (
            "box_large_0.35x0.40x0.40",
            [0.71, 0.12, 0.2],
            [0.175, 0.2, 0.2],
            [0.9914448613738104, 0.0, 0.0, 0.13052619222005157],
        ),
    ];
    boxes
        .iter()
        .map(|(name, c, h, q)| Obstacle {
            name: name.to_string(),
            shape: ShapeSpec::Box { half_extents: *h },
            pose: Se3::new(quat_wxyz_to_matrix(*q), Vector3::from(*c)),
            attenuation: None,
        })
        .collect()
}

pub fn ur5_world(obstacles: &[Obstacle]) -> CollisionWorld {
    let model = Arc::new(ftarm_model::builtin("ur5").unwrap());
    CollisionWorld::new(model, obstacles, &WorldOptions::default()).unwrap()
}

/// A deterministic stream of configurations within the UR5's limits (|q| <= pi on the arm
/// joints for variety without wrapping).
pub fn random_configs(n: usize, seed: u64) -> Vec<[f64; 6]> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            std::array::from_fn(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
        })
        .collect()
}

/// A path's configurations every 0.01 rad, timed at 0.5 rad/s along it: (t, q).
pub fn timed(path: &[Vec<f64>]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let (mut t, mut q) = (vec![0.0], vec![path[0].clone()]);
    for e in path.windows(2) {
        let len = ftarm_plan::planners::joint_length(e);
        let n = (len / 0.01).ceil().max(1.0) as usize;
        for k in 1..=n {
            let s = k as f64 / n as f64;
            q.push(
                e[0].iter()
                    .zip(&e[1])
                    .map(|(a, b)| a + s * (b - a))
                    .collect(),
            );
            t.push(t.last().unwrap() + len / n as f64 / 0.5);
        }
    }
    (t, q)
}
