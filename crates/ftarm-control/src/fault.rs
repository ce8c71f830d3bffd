//! Faults: each on one joint (0-based index), from an onset time, with a time profile.
//!
//! - additive actuator fault, Eq. 21: tau_actual = tau_command + F(t), F(t) = level(t) magnitude;
//! - loss of effectiveness: tau_actual = (1 - level(t) rho) tau_command;
//! - locked joint: the joint stops at its position when the fault begins and stays there;
//! - free-swinging joint: the actuator gives no torque;
//! - sensor fault, Eq. 22: y_measured = (1 - level(t) alpha) y_true + level(t) beta;
//! - state-dependent additive faults, whose torque a learner of (q, qd) can predict and a
//!   random-walk estimate can only follow: a damaged gear tooth's torque, periodic in the
//!   joint's position, level(t) amplitude sin(2 pi q / pitch + phase), and friction grown by
//!   degraded lubricant, -level(t) (viscous qd + coulomb tanh(qd / v_c)) on top of the plant's
//!   own (v_c as in the plant).
//!
//! The profile gives level(t) in [0, 1]: a step (1 from the onset), a ramp (incipient: rising
//! linearly to 1 over `duration` s), or intermittent (1 for the first `duty` share of every
//! `period` s, else 0). Locked and free-swinging joints act while level(t) > 0.

use crate::error::{Result, input};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile {
    Step,
    Ramp { duration: f64 },
    Intermittent { period: f64, duty: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FaultKind {
    /// Eq. 21, magnitude in N m (or N).
    Additive {
        magnitude: f64,
    },
    /// rho in [0, 1]: the share of the commanded torque lost.
    LossOfEffectiveness {
        rho: f64,
    },
    Locked,
    FreeSwinging,
    /// Eq. 22: gain error alpha (in [0, 1)) and offset beta (rad or m).
    Sensor {
        alpha: f64,
        beta: f64,
    },
    /// A torque periodic in the joint's position (a damaged gear tooth): amplitude (N m) times
    /// sin(2 pi q / pitch + phase), pitch (rad or m) > 0, phase (rad).
    Gear {
        amplitude: f64,
        pitch: f64,
        phase: f64,
    },
    /// Extra friction against the joint's motion: viscous (N m s/rad) times qd plus coulomb
    /// (N m) times tanh(qd / v_c), both >= 0.
    Friction {
        viscous: f64,
        coulomb: f64,
    },
}

/// The speed below which Coulomb friction fades (tanh(qd / v_c)): 1 mrad/s, as in the plant.
pub const COULOMB_SPEED: f64 = 1e-3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fault {
    pub kind: FaultKind,
    pub joint: usize,
    /// Onset time (s).
    pub onset: f64,
    pub profile: Profile,
}

impl Fault {
    /// Checks the fault against a robot with `dof` joints; `field` names it in errors.
    pub fn validate(&self, dof: usize, field: &str) -> Result<()> {
        let bad = |what: &str, message: String| Err(input(&format!("{field}.{what}"), message));
        if self.joint >= dof {
            return bad(
                "joint",
                format!("{} is not a joint of a {dof}-joint robot", self.joint),
            );
        }
        if !(self.onset.is_finite() && self.onset >= 0.0) {
            return bad("onset", format!("must be >= 0, got {}", self.onset));
        }
        match self.profile {
            Profile::Step => {}
            Profile::Ramp { duration } => {
                if !(duration.is_finite() && duration > 0.0) {
                    return bad("duration", format!("must be positive, got {duration}"));
                }
            }
            Profile::Intermittent { period, duty } => {
                if !(period.is_finite() && period > 0.0) {
                    return bad("period", format!("must be positive, got {period}"));
                }
                if !(duty > 0.0 && duty <= 1.0) {
                    return bad("duty", format!("must be in (0, 1], got {duty}"));
                }
            }
        }
        match self.kind {
            FaultKind::Additive { magnitude } if !magnitude.is_finite() => {
                bad("magnitude", format!("must be finite, got {magnitude}"))
            }
            FaultKind::LossOfEffectiveness { rho } if !(0.0..=1.0).contains(&rho) => {
                bad("rho", format!("must be in [0, 1], got {rho}"))
            }
            FaultKind::Sensor { alpha, beta }
                if !((0.0..1.0).contains(&alpha) && beta.is_finite()) =>
            {
                bad(
                    "alpha",
                    format!("alpha must be in [0, 1) and beta finite, got {alpha} and {beta}"),
                )
            }
            FaultKind::Gear { amplitude, .. } if !amplitude.is_finite() => {
                bad("amplitude", format!("must be finite, got {amplitude}"))
            }
            FaultKind::Gear { pitch, .. } if !(pitch.is_finite() && pitch > 0.0) => {
                bad("pitch", format!("must be positive, got {pitch}"))
            }
            FaultKind::Gear { phase, .. } if !phase.is_finite() => {
                bad("phase", format!("must be finite, got {phase}"))
            }
            FaultKind::Friction { viscous, .. } if !(viscous.is_finite() && viscous >= 0.0) => {
                bad("viscous", format!("must be >= 0, got {viscous}"))
            }
            FaultKind::Friction { coulomb, .. } if !(coulomb.is_finite() && coulomb >= 0.0) => {
                bad("coulomb", format!("must be >= 0, got {coulomb}"))
            }
            _ => Ok(()),
        }
    }

    /// The profile's level at time t (0 before the onset).
    pub fn level(&self, t: f64) -> f64 {
        if t < self.onset {
            return 0.0;
        }
        let since = t - self.onset;
        match self.profile {
            Profile::Step => 1.0,
            Profile::Ramp { duration } => (since / duration).min(1.0),
            Profile::Intermittent { period, duty } => {
                if (since / period).fract() < duty {
                    1.0
                } else {
                    0.0
                }
            }
        }
    }

    /// Whether the fault acts on the actuator (as opposed to the sensor).
    pub fn on_actuator(&self) -> bool {
        !matches!(self.kind, FaultKind::Sensor { .. })
    }
}

/// The torque the actuators give for the (saturated) command `tau`, under the actuator faults
/// at time t with the joints at (q, qd) (locked joints are held by the plant).
pub fn actuate(faults: &[Fault], t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
    for f in faults {
        let l = f.level(t);
        if l == 0.0 {
            continue;
        }
        let j = f.joint;
        match f.kind {
            FaultKind::Additive { magnitude } => tau[j] += l * magnitude,
            FaultKind::LossOfEffectiveness { rho } => tau[j] *= 1.0 - l * rho,
            FaultKind::FreeSwinging => tau[j] = 0.0,
            FaultKind::Gear {
                amplitude,
                pitch,
                phase,
            } => tau[j] += l * amplitude * (std::f64::consts::TAU * q[j] / pitch + phase).sin(),
            FaultKind::Friction { viscous, coulomb } => {
                tau[j] -= l * (viscous * qd[j] + coulomb * (qd[j] / COULOMB_SPEED).tanh())
            }
            FaultKind::Locked | FaultKind::Sensor { .. } => {}
        }
    }
}

/// The measurement of the true positions `q` under the sensor faults at time t (Eq. 22).
pub fn measure(faults: &[Fault], t: f64, q: &mut [f64]) {
    for f in faults {
        if let FaultKind::Sensor { alpha, beta } = f.kind {
            let l = f.level(t);
            q[f.joint] = (1.0 - l * alpha) * q[f.joint] + l * beta;
        }
    }
}
