//! The design-parameter model and its constraints (paper section 6, eqs. 34 to 36).

use serde::{Deserialize, Serialize};

use crate::error::{positive, within, DesignError, Num};
use crate::model::planar::{limits, Design};

/// How link masses follow from the link length and the actuator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum StructureModel {
    /// m_i = c · l_i² + m_a,i: the fit of the masses printed in Figs. 5 and 6
    /// (c = 30 kg/m²; see `docs/paper.md`).
    Fitted {
        /// c (kg/m²).
        mass_per_length_squared: f64,
    },
    /// Eq. 35 literally: m_i = k · l_i^(5/3) + m_a,i with k = ρ (4 f_max / (π ζ))^(2/3).
    Eq35,
}

/// Everything that is fixed, bounded or derived in a design study. Units SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Constraints {
    /// Eq. 34: Σ l_i = `length_sum` (m).
    pub length_sum: f64,
    /// Eq. 34: [l̲, l̄] for every link (m).
    pub length_bounds: [f64; 2],
    /// Centre-of-mass offset r_x,i as a fraction of l_i, [min, max].
    pub com_bounds: [f64; 2],
    /// Peak torque Γ̄0,i bounds (N·m).
    pub torque_bounds: [f64; 2],
    /// Optional upper bound on Σ Γ̄0,i (N·m).
    pub torque_budget: Option<f64>,
    /// How masses follow from lengths.
    pub structure: StructureModel,
    /// Material density ρ (kg/m³), eq. 35.
    pub density: f64,
    /// Maximum loading force f_max (N), eq. 35.
    pub max_load: f64,
    /// Allowable structural stress ζ (N/m²), eq. 35.
    pub allowable_stress: f64,
    /// Eq. 36: m_a = k_am Γ̄0 (kg per N·m).
    pub actuator_mass_per_torque: f64,
    /// Eq. 36: I_a = k_aI Γ̄0 (kg·m² per N·m).
    pub actuator_inertia_per_torque: f64,
    /// Γ̄v = ratio · Γ̄0 (dimensionless).
    pub torque_ratio_at_max_speed: f64,
    /// q̇̄ for every joint (rad/s).
    pub max_speed: f64,
    /// Relative amount by which a given design may fall below the mass and inertia
    /// bounds and still count as feasible: the printed designs are rounded to 2 or 3 digits.
    pub print_tolerance: f64,
    /// Whether the link lengths are free.
    pub free_lengths: bool,
    /// Whether the centre-of-mass offsets are free.
    pub free_com: bool,
    /// Whether the peak torques are free.
    pub free_torques: bool,
    /// Whether the link masses are free between the structural model's bound and
    /// `mass_factor_max` times it (otherwise they sit at the bound).
    pub free_masses: bool,
    /// Whether the link inertias are free likewise.
    pub free_inertias: bool,
    /// The upper end of a free mass or inertia, as a multiple of its structural bound.
    pub mass_factor_max: f64,
}

impl Default for Constraints {
    fn default() -> Self {
        Self {
            length_sum: 1.0,
            length_bounds: [0.4, 0.6],
            com_bounds: [0.3, 0.6],
            torque_bounds: [20.0, 2000.0],
            torque_budget: None,
            structure: StructureModel::Fitted {
                mass_per_length_squared: 30.0,
            },
            density: 7880.0,
            max_load: 650.0,
            allowable_stress: 68.9e6,
            actuator_mass_per_torque: 0.01,
            actuator_inertia_per_torque: 0.0025,
            torque_ratio_at_max_speed: 0.7,
            max_speed: 2.0,
            print_tolerance: 0.02,
            free_lengths: true,
            free_com: true,
            free_torques: true,
            free_masses: false,
            free_inertias: false,
            mass_factor_max: 2.0,
        }
    }
}

impl Constraints {
    /// The paper's study with the fitted structural model (the default).
    ///
    /// # Errors
    /// As [`Constraints::validate`].
    pub fn paper(start: &Design) -> Result<Self, DesignError> {
        let c = Self::default();
        c.validate(start)?;
        Ok(c)
    }

    /// The paper's study with eq. 35 taken literally.
    ///
    /// # Errors
    /// As [`Constraints::validate`].
    pub fn paper_eq35(start: &Design) -> Result<Self, DesignError> {
        let c = Self {
            structure: StructureModel::Eq35,
            ..Self::default()
        };
        c.validate(start)?;
        Ok(c)
    }

    /// Reads constraints from JSON (absent fields take the paper's values).
    ///
    /// # Errors
    /// [`DesignError::Parse`] naming the field; the errors of [`Constraints::validate`].
    pub fn from_json(text: &str, start: &Design) -> Result<Self, DesignError> {
        let c: Self = crate::model::planar::read_object(text, "constraints", true)?;
        c.validate(start)?;
        Ok(c)
    }

    /// The structural constant k = ρ (4 f_max / (π ζ))^(2/3) of eq. 35 (kg·m^(−5/3)).
    #[must_use]
    pub fn eq35_k(&self) -> f64 {
        self.density
            * (4.0 * self.max_load / (std::f64::consts::PI * self.allowable_stress)).powf(2.0 / 3.0)
    }

    /// The lower bound on a link's mass (kg) for length `l` (m) and peak torque `peak` (N·m).
    #[must_use]
    pub fn mass_bound(&self, l: f64, peak: f64) -> f64 {
        let structure = match self.structure {
            StructureModel::Fitted {
                mass_per_length_squared,
            } => mass_per_length_squared * l * l,
            StructureModel::Eq35 => self.eq35_k() * l.powf(5.0 / 3.0),
        };
        structure + self.actuator_mass_per_torque * peak
    }

    /// The lower bound on a link's inertia about its centre of mass (kg·m²), eq. 35:
    /// (k/3)(l² − 3 l r_x + 3 r_x²) l^(5/3) + I_a + m_a r_x², with eq. 35's k in both models
    /// (the printed inertias follow it; see the README).
    #[must_use]
    pub fn inertia_bound(&self, l: f64, rx: f64, peak: f64) -> f64 {
        let k = self.eq35_k();
        let ma = self.actuator_mass_per_torque * peak;
        k / 3.0 * (l * l - 3.0 * l * rx + 3.0 * rx * rx) * l.powf(5.0 / 3.0)
            + self.actuator_inertia_per_torque * peak
            + ma * rx * rx
    }

    /// Makes `link` follow the structural model from its length, centre of mass and peak
    /// torque: the mass and inertia at their bounds ([`Constraints::mass_bound`],
    /// [`Constraints::inertia_bound`]) and Γ̄v = ratio · Γ̄0, as the optimizer's designs do.
    pub fn derive_link(&self, link: &mut crate::model::planar::LinkSpec) {
        let (l, peak) = (link.length, link.actuator.peak_torque);
        link.mass = self.mass_bound(l, peak);
        link.inertia = self.inertia_bound(l, link.com[0], peak);
        link.actuator.torque_at_max_speed = self.torque_ratio_at_max_speed * peak;
    }

    /// Checks the constraints themselves and that some design satisfies them.
    ///
    /// # Errors
    /// [`DesignError::NonPositive`]/[`DesignError::NotFinite`] for bad constants,
    /// [`DesignError::EmptyRange`] for empty bounds and [`DesignError::Infeasible`] when no
    /// lengths add up to `length_sum` or the lower torque bounds exceed the budget.
    pub fn validate(&self, start: &Design) -> Result<(), DesignError> {
        let n = start.links.len() as f64;
        for (name, v) in [
            ("length_sum", self.length_sum),
            ("density", self.density),
            ("max_load", self.max_load),
            ("allowable_stress", self.allowable_stress),
            ("max_speed", self.max_speed),
            ("torque_ratio_at_max_speed", self.torque_ratio_at_max_speed),
        ] {
            positive(|| format!("constraints.{name}").into(), v)?;
        }
        crate::error::finite(
            || "constraints.mass_factor_max".into(),
            self.mass_factor_max,
        )?;
        if !(1.0..=100.0).contains(&self.mass_factor_max) {
            return Err(DesignError::OutOfRange {
                field: "constraints.mass_factor_max".into(),
                value: self.mass_factor_max,
                min: 1.0,
                max: 100.0,
            });
        }
        if self.torque_ratio_at_max_speed > 1.0 {
            return Err(DesignError::OutOfRange {
                field: "constraints.torque_ratio_at_max_speed".into(),
                value: self.torque_ratio_at_max_speed,
                min: 0.0,
                max: 1.0,
            });
        }
        for (name, v) in [
            ("actuator_mass_per_torque", self.actuator_mass_per_torque),
            (
                "actuator_inertia_per_torque",
                self.actuator_inertia_per_torque,
            ),
            ("print_tolerance", self.print_tolerance),
        ] {
            crate::error::non_negative(|| format!("constraints.{name}").into(), v)?;
        }
        if let StructureModel::Fitted {
            mass_per_length_squared,
        } = self.structure
        {
            positive(
                || "constraints.structure.mass_per_length_squared".into(),
                mass_per_length_squared,
            )?;
        }
        for (name, [lo, hi]) in [
            ("length_bounds", self.length_bounds),
            ("com_bounds", self.com_bounds),
            ("torque_bounds", self.torque_bounds),
        ] {
            let field = || format!("constraints.{name}").into();
            crate::error::finite(field, lo)?;
            crate::error::finite(field, hi)?;
            if lo > hi || lo < 0.0 || (name != "com_bounds" && lo <= 0.0) {
                return Err(DesignError::EmptyRange {
                    field: field(),
                    min: lo,
                    max: hi,
                });
            }
        }
        let [l_lo, l_hi] = self.length_bounds;
        if self.length_sum < n * l_lo - 1e-12 || self.length_sum > n * l_hi + 1e-12 {
            return Err(DesignError::Infeasible {
                field: "constraints.length_sum".into(),
                reason: format!(
                    "{n} links of {l_lo} to {l_hi} m cannot add up to {} m",
                    self.length_sum
                ),
            });
        }
        // Every design the study can derive must be one the model accepts.
        for (name, [lo, hi], limit) in [
            ("length_bounds", self.length_bounds, limits::LENGTH),
            ("torque_bounds", self.torque_bounds, limits::TORQUE),
        ] {
            if lo < limit.min || hi > limit.max {
                return Err(DesignError::OutOfRange {
                    field: format!("constraints.{name}").into(),
                    value: if lo < limit.min { lo } else { hi },
                    min: limit.min,
                    max: limit.max,
                });
            }
        }
        within(
            || "constraints.max_speed".into(),
            self.max_speed,
            limits::SPEED,
        )?;
        let (l_max, t_max) = (self.length_bounds[1], self.torque_bounds[1]);
        let factor = |free: bool| if free { self.mass_factor_max } else { 1.0 };
        let heaviest = self.mass_bound(l_max, t_max) * factor(self.free_masses);
        if !crate::error::at_most(heaviest, limits::MASS.max) {
            return Err(DesignError::Infeasible {
                field: "constraints.structure".into(),
                reason: format!(
                    "a link of {} m with a {} N·m actuator would weigh {} kg, above the \
                     model's limit of {} kg",
                    Num(l_max),
                    Num(t_max),
                    Num(heaviest),
                    Num(limits::MASS.max)
                ),
            });
        }
        let largest = self.inertia_bound(l_max, self.com_bounds[1] * l_max, t_max)
            * factor(self.free_inertias);
        if !crate::error::at_most(largest, limits::INERTIA.max) {
            return Err(DesignError::Infeasible {
                field: "constraints.actuator_inertia_per_torque".into(),
                reason: format!(
                    "a link of {} m with a {} N·m actuator would have an inertia of {} kg·m², \
                     above the model's limit of {} kg·m²",
                    Num(l_max),
                    Num(t_max),
                    Num(largest),
                    Num(limits::INERTIA.max)
                ),
            });
        }
        // What is fixed must already satisfy its bounds.
        for (i, l) in start.links.iter().enumerate() {
            let outside =
                |v: f64, [lo, hi]: [f64; 2]| v < lo * (1.0 - 1e-12) || v > hi * (1.0 + 1e-12);
            if !self.free_lengths && outside(l.length, self.length_bounds) {
                return Err(DesignError::Infeasible {
                    field: "constraints.length_bounds".into(),
                    reason: format!(
                        "the lengths are fixed and link {}'s, {} m, is outside [{}, {}]",
                        i + 1,
                        Num(l.length),
                        Num(self.length_bounds[0]),
                        Num(self.length_bounds[1])
                    ),
                });
            }
            if !self.free_torques && outside(l.actuator.peak_torque, self.torque_bounds) {
                return Err(DesignError::Infeasible {
                    field: "constraints.torque_bounds".into(),
                    reason: format!(
                        "the torques are fixed and joint {}'s, {} N·m, is outside [{}, {}]",
                        i + 1,
                        Num(l.actuator.peak_torque),
                        Num(self.torque_bounds[0]),
                        Num(self.torque_bounds[1])
                    ),
                });
            }
            let fraction = l.com[0] / l.length;
            if !self.free_com
                && !(self.com_bounds[0] - 1e-12..=self.com_bounds[1] + 1e-12).contains(&fraction)
            {
                return Err(DesignError::Infeasible {
                    field: "constraints.com_bounds".into(),
                    reason: format!(
                        "the centres of mass are fixed and link {}'s, at {} of its length, is \
                         outside [{}, {}]",
                        i + 1,
                        Num(fraction),
                        Num(self.com_bounds[0]),
                        Num(self.com_bounds[1])
                    ),
                });
            }
        }
        if !self.free_lengths {
            let total: f64 = start.links.iter().map(|l| l.length).sum();
            if (total - self.length_sum).abs() > 1e-9 * self.length_sum {
                return Err(DesignError::Infeasible {
                    field: "constraints.length_sum".into(),
                    reason: format!(
                        "the lengths are fixed and add up to {} m, not {} m",
                        Num(total),
                        Num(self.length_sum)
                    ),
                });
            }
        }
        if let Some(b) = self.torque_budget {
            positive(|| "constraints.torque_budget".into(), b)?;
            // The least total torque: fixed actuators as given, free ones at their bound.
            let least: f64 = if self.free_torques {
                n * self.torque_bounds[0]
            } else {
                start.sum_peak_torque()
            };
            if least > b {
                return Err(DesignError::Infeasible {
                    field: "constraints.torque_budget".into(),
                    reason: if self.free_torques {
                        format!(
                            "{n} actuators of at least {} N·m (constraints.torque_bounds) \
                             exceed the budget of {} N·m",
                            Num(self.torque_bounds[0]),
                            Num(b)
                        )
                    } else {
                        format!(
                            "the torques are fixed and add up to {} N·m, above the budget of \
                             {} N·m",
                            Num(least),
                            Num(b)
                        )
                    },
                });
            }
        }
        Ok(())
    }

    /// How far `design` is from satisfying the constraints: the largest relative
    /// violation (0 when feasible; mass and inertia may fall `print_tolerance` short).
    #[must_use]
    pub fn violation(&self, design: &Design) -> f64 {
        self.worst_violation(design).0
    }

    /// The largest relative violation and the constraint it breaks (`""` when none).
    #[must_use]
    pub fn worst_violation(&self, design: &Design) -> (f64, &'static str) {
        let mut worst: (f64, &'static str) = (0.0, "");
        let mut short = |name: &'static str, need: f64, have: f64, scale: f64| {
            let v = (need - have) / scale.abs().max(1e-12);
            if v > worst.0 {
                worst = (v, name);
            }
        };
        let total: f64 = design.links.iter().map(|l| l.length).sum();
        short(
            "constraints.length_sum",
            (total - self.length_sum).abs(),
            0.0,
            self.length_sum,
        );
        for l in &design.links {
            let peak = l.actuator.peak_torque;
            short(
                "constraints.length_bounds",
                self.length_bounds[0],
                l.length,
                l.length,
            );
            short(
                "constraints.length_bounds",
                l.length,
                self.length_bounds[1],
                l.length,
            );
            let fraction = l.com[0] / l.length;
            short("constraints.com_bounds", self.com_bounds[0], fraction, 1.0);
            short("constraints.com_bounds", fraction, self.com_bounds[1], 1.0);
            short(
                "constraints.torque_bounds",
                self.torque_bounds[0],
                peak,
                peak,
            );
            short(
                "constraints.torque_bounds",
                peak,
                self.torque_bounds[1],
                peak,
            );
            let tol = 1.0 - self.print_tolerance;
            short(
                "constraints.structure (mass)",
                tol * self.mass_bound(l.length, peak),
                l.mass,
                l.mass,
            );
            short(
                "constraints.structure (inertia)",
                tol * self.inertia_bound(l.length, l.com[0], peak),
                l.inertia,
                l.inertia,
            );
        }
        if let Some(b) = self.torque_budget {
            short("constraints.torque_budget", design.sum_peak_torque(), b, b);
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::planar::preset;

    #[test]
    fn derived_links_reproduce_the_printed_masses() {
        // Fig. 5's printed masses 12.5 and 9.5 kg follow the fitted model.
        let c = Constraints::default();
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        for (link, mass) in d.links.iter_mut().zip([12.5, 9.5]) {
            c.derive_link(link);
            assert!((link.mass - mass).abs() < 1e-9, "{}", link.mass);
            assert!(
                (link.actuator.torque_at_max_speed - 0.7 * link.actuator.peak_torque).abs() < 1e-9
            );
            assert!(link.inertia > 0.0);
        }
        assert!(c.violation(&d) <= 1e-9);
    }

    #[test]
    fn eq35_constant_matches_the_notes() {
        let c = Constraints::default();
        assert!((c.eq35_k() - 4.133).abs() < 1e-3, "{}", c.eq35_k());
        // Eq. 35's mass bound for the Fig. 5 link 1 is 6.30 kg (notes), the fit 12.5 kg.
        let eq35 = Constraints {
            structure: StructureModel::Eq35,
            ..c.clone()
        };
        assert!((eq35.mass_bound(0.5, 500.0) - 6.30).abs() < 0.01);
        assert!((c.mass_bound(0.5, 500.0) - 12.5).abs() < 1e-12);
        // Inertia bounds 1.590, 0.652, 1.845, 0.394 (notes).
        assert!((c.inertia_bound(0.5, 0.25, 500.0) - 1.590).abs() < 1e-3);
        assert!((c.inertia_bound(0.5, 0.25, 200.0) - 0.652).abs() < 1e-3);
        assert!((c.inertia_bound(0.6, 0.20, 612.0) - 1.845).abs() < 1e-3);
        assert!((c.inertia_bound(0.4, 0.21, 130.0) - 0.394).abs() < 1e-3);
    }

    #[test]
    fn printed_designs_are_feasible_under_the_default_model() {
        let c = Constraints {
            torque_budget: Some(742.0),
            ..Constraints::default()
        };
        for name in [
            "khatib-burdick-1986-initial",
            "khatib-burdick-1986-optimized",
        ] {
            let v = c.violation(&preset(name).unwrap());
            assert!(v <= 0.0, "{name}: violation {v}");
        }
        // Under eq. 35 literally they are feasible too (they are heavier than needed)…
        let eq35 = Constraints {
            structure: StructureModel::Eq35,
            ..c.clone()
        };
        assert!(eq35.violation(&preset("khatib-burdick-1986-initial").unwrap()) <= 0.0);
        // …and a design 10 % under the mass bound is not.
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        d.links[0].mass *= 0.9;
        assert!(c.violation(&d) > 0.05);
    }

    #[test]
    fn infeasible_sets_are_errors() {
        let d = preset("khatib-burdick-1986-initial").unwrap();
        let c = Constraints {
            length_sum: 2.0,
            ..Constraints::default()
        };
        assert!(matches!(
            c.validate(&d),
            Err(DesignError::Infeasible { .. })
        ));
        let c = Constraints {
            torque_budget: Some(10.0),
            ..Constraints::default()
        };
        assert!(matches!(
            c.validate(&d),
            Err(DesignError::Infeasible { .. })
        ));
        let c = Constraints {
            length_bounds: [0.6, 0.4],
            ..Constraints::default()
        };
        assert!(matches!(
            c.validate(&d),
            Err(DesignError::EmptyRange { .. })
        ));
        assert!(Constraints::from_json(r#"{"length_sum": -1}"#, &d).is_err());
        // A reliability finding: an array and trailing text were accepted.
        for bad in [
            "[]",
            "[1.0]",
            r#"{"length_sum": 1} x"#,
            r#"{} {}"#,
            "",
            "null",
        ] {
            let e = Constraints::from_json(bad, &d).unwrap_err();
            assert!(matches!(e, DesignError::Parse { .. }), "{bad:?}: {e}");
            assert!(e.field().first_key() == Some("constraints"), "{bad:?}: {e}");
        }
        let e = Constraints::from_json(r#"{"lenght_sum": 1}"#, &d).unwrap_err();
        assert!(e.to_string().contains("lenght_sum"));
    }
}
