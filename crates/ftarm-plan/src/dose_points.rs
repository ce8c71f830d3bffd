//! Where on the arm the dose counts. Radiation degrades actuators, encoders and their
//! electronics, which sit at the joints, more than the tool: the dose term of Eq. 1 and the
//! dose metrics are taken at chosen frames of the arm, each with a weight; by default at each
//! moving joint's frame (its actuator) and at the tool frame, weighted equally.

use crate::error::{Result, input};
use ftarm_model::{Data, FrameKind, Model, forward_kinematics, frame_placement};
use nalgebra::Vector3;

/// One point of the arm whose dose counts.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DosePoint {
    /// A frame of the robot: a joint's name (its actuator, at the joint's origin), a link's
    /// or a tool frame's.
    pub frame: String,
    /// Its share of the dose term (>= 0; the weights are normalised to sum to 1).
    #[serde(default = "unit")]
    pub weight: f64,
}

fn unit() -> f64 {
    1.0
}

/// Dose points resolved against a model: frame indices and normalised weights.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmPoints {
    /// The frames' names, as given.
    pub names: Vec<String>,
    frames: Vec<usize>,
    /// Weights summing to 1.
    pub weights: Vec<f64>,
}

impl ArmPoints {
    /// `points` resolved on `model`; `None`: every moving joint's frame and the model's default
    /// (tool) frame, with equal weights. Errors name `dose_points[i].frame` or `.weight`.
    pub fn resolve(model: &Model, points: Option<&[DosePoint]>) -> Result<ArmPoints> {
        let (mut names, mut frames, mut weights) = (Vec::new(), Vec::new(), Vec::new());
        match points {
            None => {
                for (k, f) in model.frames.iter().enumerate() {
                    if f.kind == FrameKind::Joint {
                        names.push(f.name.clone());
                        frames.push(k);
                        weights.push(1.0);
                    }
                }
                let tool = model.default_frame();
                if !frames.contains(&tool) {
                    names.push(model.frames[tool].name.clone());
                    frames.push(tool);
                    weights.push(1.0);
                }
            }
            Some(list) => {
                if list.is_empty() {
                    return Err(input(
                        "dose_points",
                        "give at least one point (or leave it out for the joints and the tool)",
                    ));
                }
                for (i, p) in list.iter().enumerate() {
                    let k = model.frame_id(&p.frame).map_err(|_| {
                        input(
                            &format!("dose_points[{i}].frame"),
                            format!("the robot has no frame '{}'", p.frame),
                        )
                    })?;
                    if !(p.weight.is_finite() && p.weight >= 0.0) {
                        return Err(input(
                            &format!("dose_points[{i}].weight"),
                            format!("must be >= 0 and finite, got {}", p.weight),
                        ));
                    }
                    names.push(p.frame.clone());
                    frames.push(k);
                    weights.push(p.weight);
                }
            }
        }
        let total: f64 = weights.iter().sum();
        if total <= 0.0 {
            return Err(input("dose_points", "the weights sum to 0"));
        }
        weights.iter_mut().for_each(|w| *w /= total);
        Ok(ArmPoints {
            names,
            frames,
            weights,
        })
    }

    /// The model's default (tool) frame alone.
    pub fn tool(model: &Model) -> ArmPoints {
        let tool = model.default_frame();
        ArmPoints {
            names: vec![model.frames[tool].name.clone()],
            frames: vec![tool],
            weights: vec![1.0],
        }
    }

    /// How many points.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// Whether there are none (never, once resolved).
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// The points' positions at q (m, base frame), into `out` (cleared first).
    pub fn positions(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        out: &mut Vec<Vector3<f64>>,
    ) {
        forward_kinematics(model, data, q);
        self.positions_from_kinematics(model, data, out);
    }

    /// As [`positions`](Self::positions), from the joint poses already in `data`.
    pub fn positions_from_kinematics(
        &self,
        model: &Model,
        data: &Data,
        out: &mut Vec<Vector3<f64>>,
    ) {
        out.clear();
        out.extend(
            self.frames
                .iter()
                .map(|&f| frame_placement(model, data, f).translation),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_every_joint_and_the_tool_and_names_are_checked() {
        let model = ftarm_model::builtin("ur5").unwrap();
        let p = ArmPoints::resolve(&model, None).unwrap();
        assert_eq!(p.len(), 7);
        assert_eq!(p.names[0], "shoulder_pan_joint");
        assert_eq!(p.names[6], "tool0");
        assert!(p.weights.iter().all(|w| (w - 1.0 / 7.0).abs() < 1e-15));
        let two = [
            DosePoint {
                frame: "wrist_3_joint".into(),
                weight: 3.0,
            },
            DosePoint {
                frame: "tool0".into(),
                weight: 1.0,
            },
        ];
        let p = ArmPoints::resolve(&model, Some(&two)).unwrap();
        assert_eq!(p.weights, vec![0.75, 0.25]);
        let bad = [DosePoint {
            frame: "elbow".into(),
            weight: 1.0,
        }];
        let e = ArmPoints::resolve(&model, Some(&bad))
            .unwrap_err()
            .to_string();
        assert!(e.contains("dose_points[0].frame"), "{e}");
        let zero = [DosePoint {
            frame: "tool0".into(),
            weight: 0.0,
        }];
        assert!(ArmPoints::resolve(&model, Some(&zero)).is_err());
        // The elbow joint's actuator sits where the forearm's frame starts.
        let mut data = Data::new(&model);
        let q = [0.3, -1.0, 1.2, -1.5, -1.57, 0.0];
        let mut out = Vec::new();
        ArmPoints::resolve(&model, None)
            .unwrap()
            .positions(&model, &mut data, &q, &mut out);
        forward_kinematics(&model, &mut data, &q);
        assert!((out[2] - data.o_m_i[3].translation).norm() < 1e-12);
    }
}
