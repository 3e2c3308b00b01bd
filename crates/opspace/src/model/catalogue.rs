//! Motors and gears as a designer buys them: a catalogue of data-sheet entries, each with
//! its source, from which the optimizer and the explorer pick a joint's drive.
//!
//! The built-in catalogue is `assets/actuators/catalogue.json` (a few motor series and
//! strain-wave and planetary gear sets); a user's file of the same form replaces it
//! (`--catalogue FILE`). A gear family lists the ratios it is sold in, each with the
//! most output torque it carries, or a continuous range of ratios with one such torque.

use serde::{Deserialize, Serialize};

use crate::error::{within, DesignError, FieldPath};
use crate::model::actuator::{
    GearSpec, MotorSpec, DRIVE_MASS, EFFICIENCY, RATIO, ROTOR_INERTIA, SPEED, TORQUE,
};
use crate::model::planar::read_object;

/// The built-in catalogue's text.
pub const BUILTIN: &str = include_str!("../../../../assets/actuators/catalogue.json");

/// One ratio a gear family is sold in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearRatio {
    /// N.
    pub ratio: f64,
    /// The most output torque at this ratio (N·m): the data sheet's repeated peak.
    pub max_output_torque: f64,
}

/// A gear family: one size of one series, sold in several ratios.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearFamily {
    /// The family's name.
    pub name: String,
    /// Where its numbers come from.
    #[serde(default)]
    pub source: String,
    /// η.
    pub efficiency: f64,
    /// Inertia at the input (kg·m²).
    #[serde(default)]
    pub inertia: f64,
    /// Mass (kg).
    pub mass: f64,
    /// The listed ratios; or empty, with `ratio_range`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ratios: Vec<GearRatio>,
    /// A continuous range `[min, max]` of ratios (a belt or cable stage), with
    /// `max_output_torque`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ratio_range: Option<[f64; 2]>,
    /// The most output torque over `ratio_range` (N·m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_output_torque: Option<f64>,
}

impl GearFamily {
    /// The smallest and largest ratio it comes in.
    #[must_use]
    pub fn ratio_bounds(&self) -> [f64; 2] {
        match self.ratio_range {
            Some(r) => r,
            None => [
                self.ratios.first().map_or(1.0, |r| r.ratio),
                self.ratios.last().map_or(1.0, |r| r.ratio),
            ],
        }
    }

    /// Whether any ratio within [`GearFamily::ratio_bounds`] may be chosen.
    #[must_use]
    pub fn is_continuous(&self) -> bool {
        self.ratio_range.is_some()
    }

    /// The gear at `ratio`: for a listed family the listed ratio nearest to it (in log
    /// ratio), for a range the ratio clamped into it.
    #[must_use]
    pub fn at(&self, ratio: f64) -> GearSpec {
        let (ratio, cap) = match self.ratio_range {
            Some([lo, hi]) => (ratio.clamp(lo, hi), self.max_output_torque),
            None => {
                let near = self.ratios.iter().min_by(|a, b| {
                    let d = |r: &GearRatio| (r.ratio.ln() - ratio.ln()).abs();
                    d(a).total_cmp(&d(b))
                });
                near.map_or((ratio, None), |r| (r.ratio, Some(r.max_output_torque)))
            }
        };
        GearSpec {
            name: self.name.clone(),
            source: self.source.clone(),
            ratio,
            efficiency: self.efficiency,
            max_output_torque: cap,
            inertia: self.inertia,
            mass: self.mass,
        }
    }
}

/// Motors and gear families to choose drives from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Catalogue {
    /// What the catalogue is and how its numbers were taken.
    #[serde(default)]
    pub note: String,
    /// The motors.
    pub motors: Vec<MotorSpec>,
    /// The gear families.
    pub gears: Vec<GearFamily>,
}

impl Catalogue {
    /// The built-in catalogue.
    #[must_use]
    pub fn builtin() -> Self {
        // Committed data, checked by a test: it parses.
        Self::from_json(BUILTIN).unwrap_or(Self {
            note: String::new(),
            motors: Vec::new(),
            gears: Vec::new(),
        })
    }

    /// Reads and checks a catalogue.
    ///
    /// # Errors
    /// [`DesignError::Parse`] for text that is not a catalogue (the field path named, under
    /// `catalogue`); a [`DesignError`] naming the entry (`motors[2] (EC 90 flat).mass`) for
    /// a number out of its bounds, no motors or no gears, a family with neither listed
    /// ratios nor a range, or listed ratios not increasing.
    pub fn from_json(text: &str) -> Result<Self, DesignError> {
        let c: Self = read_object(text, "catalogue", true)?;
        c.check()?;
        Ok(c)
    }

    fn check(&self) -> Result<(), DesignError> {
        for (list, count) in [("motors", self.motors.len()), ("gears", self.gears.len())] {
            if count == 0 {
                return Err(DesignError::Invalid {
                    field: FieldPath::from("catalogue").key(list),
                    reason: "the catalogue needs at least one entry here".to_owned(),
                });
            }
        }
        for (i, m) in self.motors.iter().enumerate() {
            let at = |k: &str| {
                FieldPath::from("catalogue")
                    .key("motors")
                    .named_index(i, &m.name)
                    .key(k)
            };
            within(|| at("peak_torque"), m.peak_torque, TORQUE)?;
            if let Some(v) = m.stall_torque {
                within(|| at("stall_torque"), v, TORQUE)?;
            }
            if let Some(v) = m.rated_torque {
                within(|| at("rated_torque"), v, TORQUE)?;
            }
            within(|| at("no_load_speed"), m.no_load_speed, SPEED)?;
            within(|| at("rotor_inertia"), m.rotor_inertia, ROTOR_INERTIA)?;
            within(|| at("mass"), m.mass, DRIVE_MASS)?;
        }
        for (i, g) in self.gears.iter().enumerate() {
            let at = |k: &str| {
                FieldPath::from("catalogue")
                    .key("gears")
                    .named_index(i, &g.name)
                    .key(k)
            };
            within(|| at("efficiency"), g.efficiency, EFFICIENCY)?;
            within(|| at("inertia"), g.inertia, ROTOR_INERTIA)?;
            within(|| at("mass"), g.mass, DRIVE_MASS)?;
            match (&g.ratio_range, g.ratios.is_empty()) {
                (Some([lo, hi]), true) => {
                    within(|| at("ratio_range").index(0), *lo, RATIO)?;
                    within(|| at("ratio_range").index(1), *hi, RATIO)?;
                    if lo > hi {
                        return Err(DesignError::EmptyRange {
                            field: at("ratio_range"),
                            min: *lo,
                            max: *hi,
                        });
                    }
                    let cap = g.max_output_torque.ok_or_else(|| DesignError::Invalid {
                        field: at("max_output_torque"),
                        reason: "a ratio range needs the most output torque it carries".to_owned(),
                    })?;
                    within(|| at("max_output_torque"), cap, TORQUE)?;
                }
                (None, false) => {
                    let mut last = 0.0;
                    for (k, r) in g.ratios.iter().enumerate() {
                        let ratio = within(|| at("ratios").index(k).key("ratio"), r.ratio, RATIO)?;
                        if ratio <= last {
                            return Err(DesignError::Invalid {
                                field: at("ratios").index(k).key("ratio"),
                                reason: "list the ratios in increasing order, each once".to_owned(),
                            });
                        }
                        last = ratio;
                        within(
                            || at("ratios").index(k).key("max_output_torque"),
                            r.max_output_torque,
                            TORQUE,
                        )?;
                    }
                }
                _ => {
                    return Err(DesignError::Invalid {
                        field: at("ratios"),
                        reason: "give either the listed `ratios` or a `ratio_range`, one of them"
                            .to_owned(),
                    })
                }
            }
        }
        Ok(())
    }

    /// The motor named `name`.
    #[must_use]
    pub fn motor(&self, name: &str) -> Option<&MotorSpec> {
        self.motors.iter().find(|m| m.name == name)
    }

    /// The gear family named `name`.
    #[must_use]
    pub fn gear(&self, name: &str) -> Option<&GearFamily> {
        self.gears.iter().find(|g| g.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_builtin_catalogue_reads_and_names_its_sources() {
        let c = Catalogue::from_json(BUILTIN).unwrap();
        assert!(c.motors.len() >= 4 && c.gears.len() >= 4);
        assert!(c.motors.iter().all(|m| !m.source.is_empty()));
        assert!(c.gears.iter().all(|g| !g.source.is_empty()));
        assert_eq!(Catalogue::builtin(), c);
    }

    #[test]
    fn a_listed_family_snaps_to_its_nearest_ratio() {
        let c = Catalogue::builtin();
        let g = c.gears.iter().find(|g| !g.is_continuous()).unwrap();
        let [lo, hi] = g.ratio_bounds();
        assert_eq!(g.at(0.5 * lo).ratio, lo);
        assert_eq!(g.at(2.0 * hi).ratio, hi);
        let r = g.ratios[1];
        let spec = g.at(r.ratio * 1.01);
        assert_eq!(
            (spec.ratio, spec.max_output_torque),
            (r.ratio, Some(r.max_output_torque))
        );
    }

    #[test]
    fn a_bad_entry_is_named() {
        let text = BUILTIN.replacen("\"mass\": ", "\"mass\": -", 1);
        let e = Catalogue::from_json(&text).unwrap_err();
        assert!(
            e.field().to_string().starts_with("catalogue.motors[0] ("),
            "{e}"
        );
        assert!(e.field().to_string().ends_with(".mass"), "{e}");
    }
}
