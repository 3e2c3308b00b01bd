//! One design file, two forms: the planar `links` form and the chain's `joints` form.

use serde_json::Value;

use crate::error::{parse_error, DesignError};
use crate::model::chain::JointsDesign;
use crate::model::planar::{preset, Design, PRESET_NAMES};
use crate::model::presets::{chain_preset, CHAIN_PRESET_NAMES};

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
