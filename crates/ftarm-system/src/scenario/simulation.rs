//! `[retiming]` and `[simulation]`: how the path is timed, and the closed loop it is run in.

use ftarm_control::Integrator;
use serde::{Deserialize, Serialize};

/// Time parameterisation within joint limits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RetimingSpec {
    /// Share of the velocity limits used, in (0, 1].
    pub velocity_scale: f64,
    /// Sample period of the trajectory (s).
    pub dt: f64,
    /// Per joint (rad/s); default: the URDF's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_limits: Option<Vec<f64>>,
    /// Per joint (rad/s^2); default: twice the velocity limits per second.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration_limits: Option<Vec<f64>>,
}

impl Default for RetimingSpec {
    fn default() -> Self {
        RetimingSpec {
            velocity_scale: 1.0,
            dt: 1e-3,
            velocity_limits: None,
            acceleration_limits: None,
        }
    }
}

/// The closed loop: control period, integrator, the unknown payload and the sensing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationSpec {
    /// Control period (s), at most 0.1.
    pub dt: f64,
    /// Simulated time after the trajectory ends (s).
    pub settle: f64,
    /// `rk4` or `euler` (semi-implicit).
    pub integrator: Integrator,
    /// A payload at the tool, unknown to the controller (kg; 0: none).
    pub payload: f64,
    /// Where the payload sits (m, tool frame).
    pub payload_offset: [f64; 3],
    /// Standard deviation of the encoder noise (rad or m).
    pub encoder_noise: f64,
    /// Cutoff of the speed estimate's low-pass filter (Hz).
    pub velocity_cutoff: f64,
    /// Seed of the noise (and of any seeded part of the run).
    pub seed: u64,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        let o = ftarm_control::SimOptions::default();
        SimulationSpec {
            dt: o.dt,
            settle: o.settle,
            integrator: Integrator::Rk4,
            payload: 0.0,
            payload_offset: [0.0; 3],
            encoder_noise: o.encoder_noise,
            velocity_cutoff: o.velocity_cutoff,
            seed: o.seed,
        }
    }
}
