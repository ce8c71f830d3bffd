//! `[[faults]]`: one table per fault, flat as in `ftarm.simulate(faults=[...])`: its kind,
//! joint, onset, time profile and the kind's own values (Eqs. 21-22).

use crate::error::{Result, field};
use ftarm_control::{Fault, FaultKind, Profile};
use ftarm_model::Model;
use serde::{Deserialize, Serialize};

/// Which fault.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKindName {
    /// Eq. 21: an additive torque, `magnitude` (N m).
    Additive,
    /// Loss of effectiveness: a share `rho` in [0, 1] of the command is lost.
    Effectiveness,
    /// The joint stops where it is and stays there.
    Locked,
    /// The actuator gives no torque.
    Free,
    /// Eq. 22: the encoder reads (1 - alpha) q + beta.
    Sensor,
    /// A damaged gear tooth: `amplitude` (N m) sin(2 pi q / `pitch` + `phase`).
    Gear,
    /// Extra friction: `viscous` (N m s/rad) qd + `coulomb` (N m) tanh(qd / 1 mrad/s), against
    /// the motion.
    Friction,
}

/// The fault's time profile.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProfileName {
    /// Full from the onset.
    #[default]
    Step,
    /// Rising linearly to full over `duration` s (incipient).
    Ramp,
    /// On for the first `duty` share of every `period` s.
    Intermittent,
}

/// A joint by 0-based index or by name.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum JointRef {
    /// 0-based, in the robot's joint order.
    Index(usize),
    /// A joint name of the robot.
    Name(String),
}

impl<'de> Deserialize<'de> for JointRef {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = JointRef;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a 0-based joint index or a joint name")
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> std::result::Result<JointRef, E> {
                usize::try_from(v)
                    .map(JointRef::Index)
                    .map_err(|_| E::invalid_value(serde::de::Unexpected::Unsigned(v), &self))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> std::result::Result<JointRef, E> {
                match u64::try_from(v) {
                    Ok(u) => self.visit_u64(u),
                    Err(_) => Err(E::invalid_value(serde::de::Unexpected::Signed(v), &self)),
                }
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> std::result::Result<JointRef, E> {
                Ok(JointRef::Name(v.to_string()))
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// One fault. Values its kind and profile do not use are errors, not ignored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultSpec {
    /// Which fault.
    pub kind: FaultKindName,
    /// On which joint.
    pub joint: JointRef,
    /// When it begins (s).
    #[serde(default)]
    pub onset: f64,
    /// How it evolves.
    #[serde(default)]
    pub profile: ProfileName,
    /// Ramp: the rise time (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Intermittent: the period (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<f64>,
    /// Intermittent: the share of each period it is on (default 0.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duty: Option<f64>,
    /// Additive: the torque (N m, or N for a prismatic joint).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub magnitude: Option<f64>,
    /// Effectiveness: the share of the command lost.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rho: Option<f64>,
    /// Sensor: the gain error (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// Sensor: the offset (rad or m, default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta: Option<f64>,
    /// Gear: the torque's amplitude (N m, or N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// Gear: the joint travel over which the torque repeats (rad, or m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch: Option<f64>,
    /// Gear: the phase at q = 0 (rad, default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phase: Option<f64>,
    /// Friction: the viscous coefficient (N m s/rad, or N s/m; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscous: Option<f64>,
    /// Friction: the Coulomb level (N m, or N; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coulomb: Option<f64>,
}

impl FaultSpec {
    /// A step fault of `kind` on `joint` from `onset` (s), none of its values set yet.
    pub fn new(kind: FaultKindName, joint: JointRef, onset: f64) -> FaultSpec {
        FaultSpec {
            kind,
            joint,
            onset,
            profile: ProfileName::Step,
            duration: None,
            period: None,
            duty: None,
            magnitude: None,
            rho: None,
            alpha: None,
            beta: None,
            amplitude: None,
            pitch: None,
            phase: None,
            viscous: None,
            coulomb: None,
        }
    }

    /// The values this kind and profile take; any other that is given is an error.
    fn check_used(&self, source_name: &str, at: &str) -> Result<()> {
        let profile_uses = |name: &str| match self.profile {
            ProfileName::Step => false,
            ProfileName::Ramp => name == "duration",
            ProfileName::Intermittent => name == "period" || name == "duty",
        };
        let kind_uses = |name: &str| match self.kind {
            FaultKindName::Additive => name == "magnitude",
            FaultKindName::Effectiveness => name == "rho",
            FaultKindName::Sensor => name == "alpha" || name == "beta",
            FaultKindName::Gear => ["amplitude", "pitch", "phase"].contains(&name),
            FaultKindName::Friction => name == "viscous" || name == "coulomb",
            FaultKindName::Locked | FaultKindName::Free => false,
        };
        let given = [
            ("duration", self.duration),
            ("period", self.period),
            ("duty", self.duty),
            ("magnitude", self.magnitude),
            ("rho", self.rho),
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("amplitude", self.amplitude),
            ("pitch", self.pitch),
            ("phase", self.phase),
            ("viscous", self.viscous),
            ("coulomb", self.coulomb),
        ];
        for (name, v) in given {
            if v.is_some() && !profile_uses(name) && !kind_uses(name) {
                return Err(field(
                    source_name,
                    &format!("{at}.{name}"),
                    format!(
                        "not a value of a '{}' fault with a '{}' profile",
                        schema_name(&self.kind),
                        schema_name(&self.profile)
                    ),
                ));
            }
        }
        Ok(())
    }

    pub(crate) fn validate(&self, source_name: &str, at: &str) -> Result<()> {
        self.check_used(source_name, at)?;
        let needed = |name: &str, v: Option<f64>| {
            v.ok_or_else(|| field(source_name, &format!("{at}.{name}"), "missing"))
        };
        match self.profile {
            ProfileName::Ramp => {
                needed("duration", self.duration)?;
            }
            ProfileName::Intermittent => {
                needed("period", self.period)?;
            }
            ProfileName::Step => {}
        }
        match self.kind {
            FaultKindName::Additive => {
                needed("magnitude", self.magnitude)?;
            }
            FaultKindName::Effectiveness => {
                needed("rho", self.rho)?;
            }
            FaultKindName::Gear => {
                needed("amplitude", self.amplitude)?;
                needed("pitch", self.pitch)?;
            }
            FaultKindName::Friction => {
                if self.viscous.is_none() && self.coulomb.is_none() {
                    return Err(field(
                        source_name,
                        &format!("{at}.viscous"),
                        "missing: a friction fault needs viscous, coulomb or both",
                    ));
                }
            }
            FaultKindName::Sensor | FaultKindName::Locked | FaultKindName::Free => {}
        }
        Ok(())
    }

    /// The fault on `model`'s joints (its joint name resolved, its values range-checked).
    pub fn to_fault(&self, model: &Model, source_name: &str, at: &str) -> Result<Fault> {
        self.validate(source_name, at)?;
        let names = &model.joint_names[1..];
        let joint = match &self.joint {
            JointRef::Index(j) => *j,
            JointRef::Name(n) => names.iter().position(|x| x == n).ok_or_else(|| {
                field(
                    source_name,
                    &format!("{at}.joint"),
                    format!("no joint '{n}' (joints: {})", names.join(", ")),
                )
            })?,
        };
        let profile = match self.profile {
            ProfileName::Step => Profile::Step,
            ProfileName::Ramp => Profile::Ramp {
                duration: self.duration.unwrap_or_default(),
            },
            ProfileName::Intermittent => Profile::Intermittent {
                period: self.period.unwrap_or_default(),
                duty: self.duty.unwrap_or(0.5),
            },
        };
        let kind = match self.kind {
            FaultKindName::Additive => FaultKind::Additive {
                magnitude: self.magnitude.unwrap_or_default(),
            },
            FaultKindName::Effectiveness => FaultKind::LossOfEffectiveness {
                rho: self.rho.unwrap_or_default(),
            },
            FaultKindName::Gear => FaultKind::Gear {
                amplitude: self.amplitude.unwrap_or_default(),
                pitch: self.pitch.unwrap_or_default(),
                phase: self.phase.unwrap_or(0.0),
            },
            FaultKindName::Friction => FaultKind::Friction {
                viscous: self.viscous.unwrap_or(0.0),
                coulomb: self.coulomb.unwrap_or(0.0),
            },
            FaultKindName::Locked => FaultKind::Locked,
            FaultKindName::Free => FaultKind::FreeSwinging,
            FaultKindName::Sensor => FaultKind::Sensor {
                alpha: self.alpha.unwrap_or(0.0),
                beta: self.beta.unwrap_or(0.0),
            },
        };
        let fault = Fault {
            kind,
            joint,
            onset: self.onset,
            profile,
        };
        fault.validate(model.dof(), at).map_err(|e| match e {
            ftarm_control::ControlError::Input { arg, message } => {
                field(source_name, &arg, message)
            }
            other => field(source_name, at, other.to_string()),
        })?;
        Ok(fault)
    }
}

/// The name a value has in the schema (`additive`, `step`).
fn schema_name<T: Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}
