//! A joint's actuator as a design writes it: either the paper's limits (the peak torque
//! Γ̄0, the torque Γ̄v left at the maximum operating speed q̇̄), or a motor and a gear, from
//! which the limits, the joint's top speed, the armature and the mass the arm carries
//! follow.
//!
//! Through a gear of ratio N and efficiency η a motor of torque–speed line
//! τ(ω) = τ_stall (1 − ω/ω_nl), capped by its peak torque τ_peak, gives the joint
//!
//! - Γ(q̇) = min(N η min(τ_peak, τ_stall (1 − N q̇/ω_nl)), Γ_gear) (N·m), so that
//!   Γ̄0 = Γ(0) and Γ̄v = Γ(q̇̄), the paper's two numbers;
//! - a top speed ω_nl/N (rad/s), which q̇̄ must stay below;
//! - an armature N² (J_rotor + J_gear) on A's diagonal (kg·m², Pinocchio's
//!   `model.armature`): the rotor turns N times as fast as the joint;
//! - a mass m_motor + m_gear (kg), a point mass at the joint on the link before it (the
//!   shoulder's motor sits on the base, the elbow's on the upper arm) or, as a choice, on
//!   the link the joint moves.
//!
//! A URDF's effort and velocity, and the paper's numbers, are "a motor we know only by its
//! limits": the limits form, with no armature and no mass of its own.

use serde::{Deserialize, Serialize};

use crate::error::{within, Bounds, DesignError, FieldPath, Num};

/// Peak, stall, rated and gear output torques (N·m).
pub const TORQUE: Bounds = Bounds::new(0.0, 1e7);
/// A motor's no-load speed and a joint's operating speed (rad/s).
pub const SPEED: Bounds = Bounds::new(1e-6, 1e4);
/// A rotor's or gear's inertia at the motor side (kg·m²).
pub const ROTOR_INERTIA: Bounds = Bounds::new(0.0, 1e3);
/// A motor's or gear's mass (kg).
pub const DRIVE_MASS: Bounds = Bounds::new(0.0, 1e4);
/// A gear ratio N (motor turns per joint turn).
pub const RATIO: Bounds = Bounds::new(1e-2, 1e4);
/// A gear's efficiency η.
pub const EFFICIENCY: Bounds = Bounds::new(1e-3, 1.0);

/// A motor as a data sheet gives it. All SI: torques in N·m at the motor shaft, speeds in
/// rad/s (rpm × π/30), inertia in kg·m², mass in kg.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// The motor's name (its catalogue entry).
    #[serde(default)]
    pub name: String,
    /// Where its numbers come from (maker, series, data sheet and year).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub source: String,
    /// The most torque it may give, briefly (N·m): the cap on its line.
    pub peak_torque: f64,
    /// The torque of its torque–speed line at zero speed (N·m); default the peak torque
    /// (a line from the peak at standstill to zero at no-load speed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stall_torque: Option<f64>,
    /// The torque it may give continuously (N·m): shown, not used by the figures, which
    /// are about peak accelerations.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rated_torque: Option<f64>,
    /// Speed at which its line reaches zero torque, ω_nl (rad/s).
    pub no_load_speed: f64,
    /// Rotor inertia J_rotor (kg·m²).
    #[serde(default)]
    pub rotor_inertia: f64,
    /// Mass (kg).
    #[serde(default)]
    pub mass: f64,
}

/// A gear as a data sheet gives it, at one ratio.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearSpec {
    /// The gear's name (its catalogue entry).
    #[serde(default)]
    pub name: String,
    /// Where its numbers come from (maker, series, data sheet and year).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub source: String,
    /// N: motor turns per joint turn.
    pub ratio: f64,
    /// η: output power over input power, in (0, 1].
    #[serde(default = "one")]
    pub efficiency: f64,
    /// The most torque its output may carry (N·m); default no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_output_torque: Option<f64>,
    /// Inertia at its input, the motor side (kg·m²).
    #[serde(default)]
    pub inertia: f64,
    /// Mass (kg).
    #[serde(default)]
    pub mass: f64,
}

fn one() -> f64 {
    1.0
}

/// Which link carries a drive's mass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Placement {
    /// The link before the joint (its parent; the base for the first joint), at the
    /// joint: where a motor usually rides.
    #[default]
    Before,
    /// The link the joint moves, at the joint (a motor carried by the link it turns).
    After,
}

/// A motor and a gear at a joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drive {
    /// The motor.
    pub motor: MotorSpec,
    /// The gear.
    pub gear: GearSpec,
    /// Which link carries the motor's and the gear's mass.
    #[serde(default)]
    pub placement: Placement,
}

/// What a drive gives its joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveOutput {
    /// Γ̄0 (N·m).
    pub peak_torque: f64,
    /// Γ̄v at the operating speed (N·m).
    pub torque_at_max_speed: f64,
    /// ω_nl / N (rad/s): where the torque reaches zero.
    pub top_speed: f64,
    /// N² (J_rotor + J_gear) (kg·m²).
    pub armature: f64,
    /// m_motor + m_gear (kg).
    pub mass: f64,
}

impl Drive {
    /// The joint's torque at joint speed `speed` (rad/s, ≥ 0): N η min(τ_peak,
    /// τ_stall (1 − N q̇/ω_nl)) capped by the gear's output torque, not below 0 (N·m).
    #[must_use]
    pub fn torque_at(&self, speed: f64) -> f64 {
        let (m, g) = (&self.motor, &self.gear);
        let stall = m.stall_torque.unwrap_or(m.peak_torque);
        let line = stall * (1.0 - g.ratio * speed / m.no_load_speed);
        let out = g.ratio * g.efficiency * m.peak_torque.min(line);
        g.max_output_torque.map_or(out, |cap| out.min(cap)).max(0.0)
    }

    /// What the drive gives a joint that must move at `max_speed` (rad/s), every number
    /// checked.
    ///
    /// # Errors
    /// A [`DesignError`] naming the field under `at` (`…actuator`): a number not finite or
    /// outside its bounds ([`TORQUE`], [`SPEED`], [`RATIO`], [`EFFICIENCY`],
    /// [`ROTOR_INERTIA`], [`DRIVE_MASS`]), a zero peak torque, a rated torque above the
    /// peak, or an operating speed at or above the joint's top speed ω_nl/N.
    pub fn output(&self, at: &FieldPath, max_speed: f64) -> Result<DriveOutput, DesignError> {
        let motor = |name: &str| at.clone().key("motor").key(name);
        let gear = |name: &str| at.clone().key("gear").key(name);
        let (m, g) = (&self.motor, &self.gear);
        let peak = within(|| motor("peak_torque"), m.peak_torque, TORQUE)?;
        if peak == 0.0 {
            return Err(DesignError::NonPositive {
                field: motor("peak_torque"),
                value: peak,
            });
        }
        if let Some(s) = m.stall_torque {
            within(|| motor("stall_torque"), s, TORQUE)?;
        }
        if let Some(r) = m.rated_torque {
            within(|| motor("rated_torque"), r, TORQUE)?;
            if r > peak {
                return Err(DesignError::Invalid {
                    field: motor("rated_torque"),
                    reason: format!("{} N·m is above the peak torque {} N·m", Num(r), Num(peak)),
                });
            }
        }
        let no_load = within(|| motor("no_load_speed"), m.no_load_speed, SPEED)?;
        let rotor = within(|| motor("rotor_inertia"), m.rotor_inertia, ROTOR_INERTIA)?;
        let motor_mass = within(|| motor("mass"), m.mass, DRIVE_MASS)?;
        let ratio = within(|| gear("ratio"), g.ratio, RATIO)?;
        within(|| gear("efficiency"), g.efficiency, EFFICIENCY)?;
        if let Some(cap) = g.max_output_torque {
            within(|| gear("max_output_torque"), cap, TORQUE)?;
            if cap == 0.0 {
                return Err(DesignError::NonPositive {
                    field: gear("max_output_torque"),
                    value: cap,
                });
            }
        }
        let gear_inertia = within(|| gear("inertia"), g.inertia, ROTOR_INERTIA)?;
        let gear_mass = within(|| gear("mass"), g.mass, DRIVE_MASS)?;
        let top_speed = no_load / ratio;
        if max_speed >= top_speed {
            return Err(DesignError::Invalid {
                field: at.clone().key("max_speed"),
                reason: format!(
                    "{} rad/s is at or above the joint's top speed ω_nl/N = {} / {} = {} rad/s, \
                     where the motor has no torque left: choose a lower ratio or a faster motor",
                    Num(max_speed),
                    Num(no_load),
                    Num(ratio),
                    Num(top_speed)
                ),
            });
        }
        Ok(DriveOutput {
            peak_torque: self.torque_at(0.0),
            torque_at_max_speed: self.torque_at(max_speed),
            top_speed,
            armature: ratio * ratio * (rotor + gear_inertia),
            mass: motor_mass + gear_mass,
        })
    }
}

/// A joint's actuator: the limits the analysis uses (the paper's Γ̄0, Γ̄v at q̇̄, symmetric
/// Γ̲ = −Γ̄), and the motor and gear they follow from, when the design gives them.
///
/// In a file it is one of two forms: `{"peak_torque", "torque_at_max_speed",
/// "max_speed"}`, or `{"motor", "gear", "max_speed", "placement"}`, in which the two
/// torques follow from the drive ([`Drive::output`]) and are not written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ActuatorFile", into = "ActuatorFile")]
pub struct ActuatorSpec {
    /// Peak torque at zero speed, Γ̄0 (N·m).
    pub peak_torque: f64,
    /// Torque available at the maximum operating speed, Γ̄v (N·m).
    pub torque_at_max_speed: f64,
    /// Maximum operating joint speed q̇̄ (rad/s).
    pub max_speed: f64,
    /// The motor and gear, if the limits follow from them.
    pub drive: Option<Drive>,
}

impl ActuatorSpec {
    /// The paper's actuator: known only by its limits.
    #[must_use]
    pub fn limits(peak_torque: f64, torque_at_max_speed: f64, max_speed: f64) -> Self {
        Self {
            peak_torque,
            torque_at_max_speed,
            max_speed,
            drive: None,
        }
    }

    /// A motor and a gear driving a joint that must move at `max_speed` (rad/s); the
    /// limits are the drive's (NaN where the drive is invalid: [`ActuatorSpec::check`]
    /// says why).
    #[must_use]
    pub fn driven(drive: Drive, max_speed: f64) -> Self {
        let (peak, at_speed) = match drive.output(&FieldPath::from("actuator"), max_speed) {
            Ok(o) => (o.peak_torque, o.torque_at_max_speed),
            Err(_) => (f64::NAN, f64::NAN),
        };
        Self {
            peak_torque: peak,
            torque_at_max_speed: at_speed,
            max_speed,
            drive: Some(drive),
        }
    }

    /// The checked actuator: its limits, and what its drive adds to the dynamics.
    ///
    /// # Errors
    /// A [`DesignError`] naming the field under `at`: the limits out of [`TORQUE`] and
    /// [`SPEED`] (a zero peak when `positive_peak`), the torque at
    /// speed above the peak, or the errors of [`Drive::output`].
    pub fn check(&self, at: &FieldPath, positive_peak: bool) -> Result<Checked, DesignError> {
        let f = |name: &str| at.clone().key(name);
        let max_speed = within(|| f("max_speed"), self.max_speed, SPEED)?;
        if let Some(d) = &self.drive {
            let o = d.output(at, max_speed)?;
            return Ok(Checked {
                peak_torque: o.peak_torque,
                torque_at_max_speed: o.torque_at_max_speed,
                max_speed,
                armature: o.armature,
                mass: o.mass,
                placement: d.placement,
            });
        }
        let peak = within(|| f("peak_torque"), self.peak_torque, TORQUE)?;
        if positive_peak && peak == 0.0 {
            return Err(DesignError::NonPositive {
                field: f("peak_torque"),
                value: peak,
            });
        }
        let at_speed = within(
            || f("torque_at_max_speed"),
            self.torque_at_max_speed,
            TORQUE,
        )?;
        if at_speed > peak {
            return Err(DesignError::TorqueAboveStall {
                field: f("torque_at_max_speed"),
                torque_at_max_speed: at_speed,
                peak_torque: peak,
            });
        }
        Ok(Checked {
            peak_torque: peak,
            torque_at_max_speed: at_speed,
            max_speed,
            armature: 0.0,
            mass: 0.0,
            placement: Placement::Before,
        })
    }

    /// The actuator's own mass, its drive's (kg); 0 for the limits form.
    #[must_use]
    pub fn mass(&self) -> f64 {
        self.drive
            .as_ref()
            .map_or(0.0, |d| d.motor.mass + d.gear.mass)
    }
}

/// An actuator checked: the limits, and the armature and mass its drive adds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Checked {
    /// Γ̄0 (N·m).
    pub peak_torque: f64,
    /// Γ̄v (N·m).
    pub torque_at_max_speed: f64,
    /// q̇̄ (rad/s).
    pub max_speed: f64,
    /// Added to A's diagonal (kg·m²).
    pub armature: f64,
    /// Carried at the joint (kg).
    pub mass: f64,
    /// By which link.
    pub placement: Placement,
}

/// Where the drives' masses go, for both forms of the design: for each drive with a mass,
/// the link that carries it, the joint it sits at and the mass (kg). The link is the one
/// before the joint (`carrier = joint − 1`, at the joint's origin in that link's frame) or
/// the one it moves (`carrier = joint`, at that link's origin); a first joint's drive placed
/// before sits on the base and moves nothing, and is left out.
pub(crate) fn carried_masses(drives: &[Checked]) -> Vec<(usize, usize, f64)> {
    drives
        .iter()
        .enumerate()
        .filter(|(_, a)| a.mass > 0.0)
        .filter_map(|(joint, a)| match a.placement {
            Placement::Before => joint.checked_sub(1).map(|k| (k, joint, a.mass)),
            Placement::After => Some((joint, joint, a.mass)),
        })
        .collect()
}

/// The actuator as a file holds it: every field optional, one of the two forms checked on
/// reading.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ActuatorFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    peak_torque: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    torque_at_max_speed: Option<f64>,
    max_speed: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    motor: Option<MotorSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    gear: Option<GearSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    placement: Option<Placement>,
}

impl TryFrom<ActuatorFile> for ActuatorSpec {
    type Error = String;

    fn try_from(f: ActuatorFile) -> Result<Self, String> {
        match (f.motor, f.gear) {
            (Some(motor), Some(gear)) => {
                if f.peak_torque.is_some() || f.torque_at_max_speed.is_some() {
                    return Err(
                        "give either the limits (peak_torque, torque_at_max_speed) \
                                or a motor and a gear, not both: the limits follow from the drive"
                            .to_owned(),
                    );
                }
                let drive = Drive {
                    motor,
                    gear,
                    placement: f.placement.unwrap_or_default(),
                };
                Ok(Self::driven(drive, f.max_speed))
            }
            (None, None) => {
                if f.placement.is_some() {
                    return Err("`placement` says where a motor and gear sit: \
                                give them (motor, gear) or drop it"
                        .to_owned());
                }
                match (f.peak_torque, f.torque_at_max_speed) {
                    (Some(p), Some(v)) => Ok(Self::limits(p, v, f.max_speed)),
                    (None, _) => Err("missing field `peak_torque` \
                                      (or give a motor and a gear instead of the limits)"
                        .to_owned()),
                    (_, None) => Err("missing field `torque_at_max_speed` \
                                      (or give a motor and a gear instead of the limits)"
                        .to_owned()),
                }
            }
            (Some(_), None) => Err("a motor needs a gear (`gear`: ratio, efficiency, …; \
                                    ratio 1 for direct drive)"
                .to_owned()),
            (None, Some(_)) => {
                Err("a gear needs a motor (`motor`: peak_torque, no_load_speed, …)".to_owned())
            }
        }
    }
}

impl From<ActuatorSpec> for ActuatorFile {
    fn from(a: ActuatorSpec) -> Self {
        match a.drive {
            Some(d) => Self {
                peak_torque: None,
                torque_at_max_speed: None,
                max_speed: a.max_speed,
                motor: Some(d.motor),
                gear: Some(d.gear),
                placement: Some(d.placement),
            },
            None => Self {
                peak_torque: Some(a.peak_torque),
                torque_at_max_speed: Some(a.torque_at_max_speed),
                max_speed: a.max_speed,
                motor: None,
                gear: None,
                placement: None,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive(ratio: f64) -> Drive {
        Drive {
            motor: MotorSpec {
                name: "m".into(),
                source: String::new(),
                peak_torque: 1.0,
                stall_torque: Some(2.0),
                rated_torque: Some(0.3),
                no_load_speed: 400.0,
                rotor_inertia: 1e-5,
                mass: 0.5,
            },
            gear: GearSpec {
                name: "g".into(),
                source: String::new(),
                ratio,
                efficiency: 0.8,
                max_output_torque: Some(70.0),
                inertia: 2e-6,
                mass: 0.25,
            },
            placement: Placement::Before,
        }
    }

    /// The line, its cap and the gear's, by hand: at N = 50, η = 0.8, Γ̄0 = 50·0.8·min(1, 2)
    /// = 40 N·m; at 4 rad/s the motor turns at 200 rad/s, half its no-load speed: its line
    /// gives 1 N·m, so Γ̄v = 40 N·m too; at 6 rad/s, 2·(1 − 300/400) = 0.5 → 20 N·m. At N = 100
    /// the gear caps Γ̄0 at 70 N·m.
    #[test]
    fn limits_follow_the_line_and_the_caps() {
        let at = FieldPath::from("actuator");
        let o = drive(50.0).output(&at, 4.0).unwrap();
        assert_eq!(o.peak_torque, 40.0);
        assert_eq!(o.torque_at_max_speed, 40.0);
        assert_eq!(o.top_speed, 8.0);
        assert!((o.armature - 2500.0 * 1.2e-5).abs() < 1e-15);
        assert_eq!(o.mass, 0.75);
        assert_eq!(
            drive(50.0).output(&at, 6.0).unwrap().torque_at_max_speed,
            20.0
        );
        assert_eq!(drive(100.0).output(&at, 1.0).unwrap().peak_torque, 70.0);
    }

    #[test]
    fn an_operating_speed_past_the_top_speed_is_refused_by_name() {
        let e = drive(50.0)
            .output(&FieldPath::from("links[1].actuator"), 8.0)
            .unwrap_err();
        assert_eq!(e.field().to_string(), "links[1].actuator.max_speed");
        assert!(e.to_string().contains("top speed"), "{e}");
    }

    #[test]
    fn both_forms_read_and_write_back() {
        let limits = r#"{"peak_torque": 5, "torque_at_max_speed": 3, "max_speed": 2}"#;
        let a: ActuatorSpec = serde_json::from_str(limits).unwrap();
        assert_eq!(a, ActuatorSpec::limits(5.0, 3.0, 2.0));
        let driven = ActuatorSpec::driven(drive(50.0), 4.0);
        let text = serde_json::to_string(&driven).unwrap();
        assert!(!text.contains("peak_torque\":40"), "{text}");
        let back: ActuatorSpec = serde_json::from_str(&text).unwrap();
        assert_eq!(back, driven);
        assert_eq!(back.peak_torque, 40.0);
        for bad in [
            r#"{"peak_torque": 5, "max_speed": 2}"#,
            r#"{"max_speed": 2, "motor": {"peak_torque": 1, "no_load_speed": 9}}"#,
            r#"{"peak_torque": 5, "torque_at_max_speed": 3, "max_speed": 2, "placement": "after"}"#,
        ] {
            assert!(serde_json::from_str::<ActuatorSpec>(bad).is_err(), "{bad}");
        }
    }
}
