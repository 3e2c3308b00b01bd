//! One design file, two forms: the planar `links` form and the chain's `joints` form.

use serde_json::Value;

use crate::error::{parse_error, DesignError, FieldPath};
use crate::model::actuator::ActuatorSpec;
use crate::model::chain::{JointsDesign, ToolTask};
use crate::model::planar::{preset, Design, PRESET_NAMES};
use crate::model::presets::{chain_preset, CHAIN_PRESET_NAMES};
use crate::model::urdf::{import_with_actuators, Actuators, Imported};

/// How a design file or a URDF is read ([`AnyDesign::read`]): what a URDF needs beside its
/// text, and the task settings that replace a design's.
#[derive(Debug, Clone, Default)]
pub struct ReadOptions<'a> {
    /// A URDF's tip link (default: its deepest leaf); refused for a design file.
    pub tip: Option<&'a str>,
    /// The task's coordinates (a URDF's default: position); refused for a planar design.
    pub task: Option<ToolTask>,
    /// The angular weight w of eq. 20 (m/rad).
    pub angular_weight: Option<f64>,
    /// Actuators by joint name replacing a URDF's effort and velocity limits.
    pub actuators: Option<&'a Actuators>,
}

/// Whether `text`, read from `path`, is a URDF: by its extension, or text that opens with
/// `<` (a design file opens with `{`).
#[must_use]
pub fn is_urdf(path: &str, text: &str) -> bool {
    std::path::Path::new(path)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
        || text.trim_start().starts_with('<')
}

/// A design in either form.
#[derive(Debug, Clone, PartialEq)]
pub enum AnyDesign {
    /// A planar arm (`links`).
    Planar(Design),
    /// A serial chain in 3-D (`joints`).
    Chain(JointsDesign),
}

impl AnyDesign {
    /// Reads either form: a document with a top-level `joints` key is a chain, one with
    /// `links` a planar design. Validates it.
    ///
    /// # Errors
    /// [`DesignError::Parse`] (field `design`) for text that is not JSON, with the line
    /// and column of the fault, or an object with neither key; the errors of
    /// [`Design::from_json`] or [`JointsDesign::from_json`].
    pub fn from_json(text: &str) -> Result<Self, DesignError> {
        // The syntax first, so that a fault anywhere is reported as itself and not as the
        // first key one of the two forms does not know.
        let mut de = serde_json::Deserializer::from_str(text);
        let value: Value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().clone();
            parse_error("design", false, Some(&path), &e.into_inner().to_string())
        })?;
        de.end()
            .map_err(|e| parse_error("design", false, None, &e.to_string()))?;
        let Value::Object(m) = &value else {
            return Err(parse_error(
                "design",
                false,
                None,
                "expected a JSON object `{ … }`",
            ));
        };
        if m.contains_key("joints") {
            JointsDesign::from_json(text).map(Self::Chain)
        } else if m.contains_key("links") {
            Design::from_json(text).map(Self::Planar)
        } else {
            Err(parse_error(
                "design",
                false,
                None,
                "neither \"links\" (a planar design) nor \"joints\" (a serial chain) is given",
            ))
        }
    }

    /// A design file of either form or a URDF ([`is_urdf`]), read from `text` (`path` names
    /// it), with `options` applied; for a URDF also what the import chose. Not validated
    /// beyond what reading checks: the caller builds the arm.
    ///
    /// # Errors
    /// Those of [`Self::from_json`] and [`import_with_actuators`]; [`DesignError::Invalid`]
    /// naming `tip` for a tip given with a design file, and those of [`Self::with_task`].
    pub fn read(
        path: &str,
        text: &str,
        options: &ReadOptions<'_>,
    ) -> Result<(Self, Option<Imported>), DesignError> {
        if is_urdf(path, text) {
            let none = Actuators::new();
            let task = options.task.clone().unwrap_or_else(ToolTask::position);
            let got =
                import_with_actuators(text, options.tip, task, options.actuators.unwrap_or(&none))?;
            let design = Self::Chain(got.design.clone()).with_task(None, options.angular_weight)?;
            return Ok((design, Some(got)));
        }
        if options.tip.is_some() {
            return Err(DesignError::Invalid {
                field: "tip".into(),
                reason: "applies to a URDF, and this is a design file".to_owned(),
            });
        }
        let design =
            Self::from_json(text)?.with_task(options.task.clone(), options.angular_weight)?;
        Ok((design, None))
    }

    /// The design with the task's coordinates `task` (a spatial arm's) and the angular
    /// weight `angular_weight` set where given.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] naming `task` for coordinates given to a planar design.
    pub fn with_task(
        mut self,
        task: Option<ToolTask>,
        angular_weight: Option<f64>,
    ) -> Result<Self, DesignError> {
        match &mut self {
            Self::Chain(c) => {
                if let Some(t) = task {
                    c.task.coordinates = t.coordinates;
                }
                if let Some(w) = angular_weight {
                    c.task.angular_weight = w;
                }
            }
            Self::Planar(p) => {
                if task.is_some() {
                    return Err(DesignError::Invalid {
                        field: "task".into(),
                        reason: "applies to a spatial arm; a planar design's task is (x, y), or (x, y, φ) with \"orientation\": true".to_owned(),
                    });
                }
                if let Some(w) = angular_weight {
                    p.task.angular_weight = w;
                }
            }
        }
        Ok(self)
    }

    /// The built-in design of that name (planar or spatial).
    #[must_use]
    pub fn preset(name: &str) -> Option<Self> {
        preset(name)
            .map(Self::Planar)
            .or_else(|| chain_preset(name).map(Self::Chain))
    }

    /// The design as pretty JSON.
    #[must_use]
    pub fn to_json(&self) -> String {
        match self {
            Self::Planar(d) => d.to_json(),
            Self::Chain(d) => d.to_json(),
        }
    }

    /// The design's name.
    #[must_use]
    pub fn name(&self) -> &str {
        match self {
            Self::Planar(d) => &d.name,
            Self::Chain(d) => &d.name,
        }
    }

    /// The design's name, to edit.
    pub fn name_mut(&mut self) -> &mut String {
        match self {
            Self::Planar(d) => &mut d.name,
            Self::Chain(d) => &mut d.name,
        }
    }

    /// The planar design, if this is one.
    #[must_use]
    pub fn planar(&self) -> Option<&Design> {
        match self {
            Self::Planar(d) => Some(d),
            Self::Chain(_) => None,
        }
    }

    /// The chain's design in the `joints` form, if this is one.
    #[must_use]
    pub fn joints(&self) -> Option<&JointsDesign> {
        match self {
            Self::Planar(_) => None,
            Self::Chain(d) => Some(d),
        }
    }

    /// The sum of the peak torques Γ̄0 (N·m): the optimizer's torque budget.
    #[must_use]
    pub fn sum_peak_torque(&self) -> f64 {
        match self {
            Self::Planar(d) => d.sum_peak_torque(),
            Self::Chain(d) => d.joints.iter().map(|j| j.actuator.peak_torque).sum(),
        }
    }
}

impl AnyDesign {
    /// Number of joints.
    #[must_use]
    pub fn dof(&self) -> usize {
        match self {
            Self::Planar(d) => d.links.len(),
            Self::Chain(d) => d.joints.len(),
        }
    }

    /// Each joint's actuator, base to tip.
    #[must_use]
    pub fn actuators(&self) -> Vec<&ActuatorSpec> {
        match self {
            Self::Planar(d) => d.links.iter().map(|l| &l.actuator).collect(),
            Self::Chain(d) => d.joints.iter().map(|j| &j.actuator).collect(),
        }
    }

    /// Joint `i`'s actuator, to edit.
    pub fn actuator_mut(&mut self, i: usize) -> Option<&mut ActuatorSpec> {
        match self {
            Self::Planar(d) => d.links.get_mut(i).map(|l| &mut l.actuator),
            Self::Chain(d) => d.joints.get_mut(i).map(|j| &mut j.actuator),
        }
    }

    /// The path of joint `i`'s actuator as errors name it: `links[1].actuator` or
    /// `joints[1] (elbow).actuator`.
    #[must_use]
    pub fn actuator_field(&self, i: usize) -> FieldPath {
        match self {
            Self::Planar(_) => FieldPath::from("links").index(i).key("actuator"),
            Self::Chain(d) => crate::model::chain::joint_field(
                i,
                d.joints.get(i).map_or("", |j| j.name.as_str()),
                "actuator",
            ),
        }
    }

    /// Σ (m_motor + m_gear) over the joints' drives (kg): the mass budget's sum.
    #[must_use]
    pub fn drive_mass(&self) -> f64 {
        self.actuators().iter().map(|a| a.mass()).sum()
    }

    /// The first joint whose actuator is a motor and a gear, if any.
    #[must_use]
    pub fn first_drive(&self) -> Option<usize> {
        self.actuators().iter().position(|a| a.drive.is_some())
    }
}

impl From<Design> for AnyDesign {
    fn from(d: Design) -> Self {
        Self::Planar(d)
    }
}

impl From<JointsDesign> for AnyDesign {
    fn from(d: JointsDesign) -> Self {
        Self::Chain(d)
    }
}

/// The home configuration of a built-in design (planar or spatial), if it has one.
#[must_use]
pub fn any_preset_home(name: &str) -> Option<Vec<f64>> {
    crate::model::planar::preset_home(name)
        .or_else(|| crate::model::presets::chain_preset_home(name))
}

/// Every built-in design's name: the planar ones, then the spatial robots.
#[must_use]
pub fn all_preset_names() -> Vec<&'static str> {
    PRESET_NAMES
        .iter()
        .chain(CHAIN_PRESET_NAMES.iter())
        .copied()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_forms_round_trip_through_json() {
        for name in all_preset_names() {
            let d = AnyDesign::preset(name).unwrap();
            let back = AnyDesign::from_json(&d.to_json()).unwrap();
            assert_eq!(back, d, "{name}");
        }
        assert!(matches!(
            AnyDesign::preset("ur5"),
            Some(AnyDesign::Chain(_))
        ));
        assert!(matches!(
            AnyDesign::preset("planar-3r-orientation"),
            Some(AnyDesign::Planar(_))
        ));
    }
}
