//! The scalar figures of one configuration ([`Sample`]) and their names, labels and
//! units ([`Figure`]): the one list that the heatmap, the metrics grid and `opspace map`
//! all iterate. A new figure is a field of [`Sample`], a variant here, and the lines of
//! the two kernels that fill it (`From<&Analysis>` in `analysis.rs` and
//! `TwoLink::sample` in `two_link.rs`).

use serde::{Deserialize, Serialize};

use crate::analysis::transmission::CONDITION_CAP;

/// The scalar figures of one configuration, as a workspace map holds them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// r0: minimum available isotropic acceleration at zero velocity (m/s²).
    pub iso_accel_zero: f64,
    /// rv: the same at the maximum operating velocities (m/s²).
    pub iso_accel_max_speed: f64,
    /// ‖E0‖ (m/s²).
    pub norm_e_zero: f64,
    /// κ(E0), infinite where E0 has rank < m.
    pub cond_e_zero: f64,
    /// ‖Ev‖ (m/s²), 0 at a singular configuration.
    pub norm_e_max_speed: f64,
    /// κ(Ev), infinite where Ev has rank < m.
    pub cond_e_max_speed: f64,
    /// C(q, η), eq. 28 (s²/m).
    pub local_cost: f64,
    /// w(q) of eq. 27.
    pub weight: f64,
    /// The isotropic force: the radius of the largest origin-centred ball of static tool
    /// forces the actuators hold against gravity (eq. 16; N, N·m on angular rows).
    pub iso_force: f64,
    /// Bit i set: joint i saturated at zero velocity.
    pub saturated_zero: u16,
    /// Bit i set: joint i saturated at max speed (all bits at a singular configuration).
    pub saturated_max_speed: u16,
}

/// One scalar figure of a [`Sample`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Figure {
    /// r0: minimum available isotropic acceleration at zero velocity (m/s²).
    IsoAccelZero,
    /// rv: the same at the maximum operating velocities (m/s²).
    IsoAccelMaxSpeed,
    /// ‖E0‖ (m/s²).
    NormEZero,
    /// κ(E0).
    CondEZero,
    /// ‖Ev‖ (m/s²).
    NormEMaxSpeed,
    /// κ(Ev).
    CondEMaxSpeed,
    /// C(q, η) of eq. 28 (s²/m).
    LocalCost,
    /// w(q) of eq. 27.
    Weight,
    /// The isotropic force (N).
    IsoForce,
}

impl Figure {
    /// Every figure, in the order of the CLI's map output.
    pub const ALL: [Self; 9] = [
        Self::IsoAccelZero,
        Self::IsoAccelMaxSpeed,
        Self::NormEZero,
        Self::CondEZero,
        Self::NormEMaxSpeed,
        Self::CondEMaxSpeed,
        Self::LocalCost,
        Self::Weight,
        Self::IsoForce,
    ];

    /// The name in files and on the command line (`iso_accel_zero`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::IsoAccelZero => "iso_accel_zero",
            Self::IsoAccelMaxSpeed => "iso_accel_max_speed",
            Self::NormEZero => "norm_e_zero",
            Self::CondEZero => "cond_e_zero",
            Self::NormEMaxSpeed => "norm_e_max_speed",
            Self::CondEMaxSpeed => "cond_e_max_speed",
            Self::LocalCost => "local_cost",
            Self::Weight => "weight",
            Self::IsoForce => "iso_force",
        }
    }

    /// The figure named `name` ([`Figure::name`]).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The paper's symbol, as the explorer labels it (`r0`, `κ(E0)`).
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            Self::IsoAccelZero => "r0",
            Self::IsoAccelMaxSpeed => "rv",
            Self::NormEZero => "|E0|",
            Self::CondEZero => "κ(E0)",
            Self::NormEMaxSpeed => "|Ev|",
            Self::CondEMaxSpeed => "κ(Ev)",
            Self::LocalCost => "local cost C",
            Self::Weight => "weight w",
            Self::IsoForce => "iso force",
        }
    }

    /// The SI unit, empty for a pure number.
    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            Self::IsoAccelZero | Self::IsoAccelMaxSpeed | Self::NormEZero | Self::NormEMaxSpeed => {
                "m/s²"
            }
            Self::LocalCost => "s²/m",
            Self::IsoForce => "N",
            Self::CondEZero | Self::CondEMaxSpeed | Self::Weight => "",
        }
    }

    /// The symbol with its unit, as an axis or a row is labelled: `r0 (m/s²)`, `κ(E0)`.
    #[must_use]
    pub fn label(self) -> String {
        match self.unit() {
            "" => self.symbol().to_owned(),
            unit => format!("{} ({unit})", self.symbol()),
        }
    }

    /// The figure's value in `s`: infinite for the condition number of a rank-deficient E.
    #[must_use]
    pub fn of(self, s: &Sample) -> f64 {
        match self {
            Self::IsoAccelZero => s.iso_accel_zero,
            Self::IsoAccelMaxSpeed => s.iso_accel_max_speed,
            Self::NormEZero => s.norm_e_zero,
            Self::CondEZero => s.cond_e_zero,
            Self::NormEMaxSpeed => s.norm_e_max_speed,
            Self::CondEMaxSpeed => s.cond_e_max_speed,
            Self::LocalCost => s.local_cost,
            Self::Weight => s.weight,
            Self::IsoForce => s.iso_force,
        }
    }

    /// The figure's value in `s` where it is defined: `None` for an infinite condition
    /// number (E rank-deficient) and for ‖Ev‖ at a singular configuration, where Ev does
    /// not exist (the sample holds 0 there). What every table prints as empty or null, as
    /// `opspace eval` does.
    #[must_use]
    pub fn defined(self, s: &Sample) -> Option<f64> {
        let v = self.of(s);
        let no_ev = self == Self::NormEMaxSpeed && v == 0.0 && s.cond_e_max_speed.is_infinite();
        (v.is_finite() && !no_ev).then_some(v)
    }

    /// Whether a larger value is the better one: accelerations, forces, norms and the
    /// weight; not the condition numbers and the cost, where smaller is better.
    #[must_use]
    pub fn higher_is_better(self) -> bool {
        !matches!(
            self,
            Self::CondEZero | Self::CondEMaxSpeed | Self::LocalCost
        )
    }

    /// The value as a map plots it: [`Figure::of`], with condition numbers capped at
    /// [`CONDITION_CAP`] as eq. 28's cost caps them (so a rank-deficient cell has a colour).
    #[must_use]
    pub fn plotted(self, s: &Sample) -> f64 {
        match self {
            Self::CondEZero | Self::CondEMaxSpeed => self.of(s).min(CONDITION_CAP),
            _ => self.of(s),
        }
    }
}

impl Sample {
    /// Whether eq. 28's cost here is the clamp's: κ(E0) or κ(Ev) at [`CONDITION_CAP`]
    /// (a joint saturated at speed, where Ev loses rank, or a singular configuration).
    #[must_use]
    pub fn cost_clamped(&self) -> bool {
        self.cond_e_zero >= CONDITION_CAP || self.cond_e_max_speed >= CONDITION_CAP
    }

    /// Every figure of the sample, in the order of [`Figure::ALL`].
    #[must_use]
    pub fn figures(&self) -> [f64; 9] {
        Figure::ALL.map(|f| f.of(self))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_figure_reads_its_own_field_and_names_round_trip() {
        let s = Sample {
            iso_accel_zero: 1.0,
            iso_accel_max_speed: 2.0,
            norm_e_zero: 3.0,
            cond_e_zero: f64::INFINITY,
            norm_e_max_speed: 5.0,
            cond_e_max_speed: 6.0,
            local_cost: 7.0,
            weight: 8.0,
            iso_force: 9.0,
            saturated_zero: 0,
            saturated_max_speed: 0,
        };
        assert_eq!(
            s.figures(),
            [1.0, 2.0, 3.0, f64::INFINITY, 5.0, 6.0, 7.0, 8.0, 9.0]
        );
        assert_eq!(Figure::CondEZero.plotted(&s), CONDITION_CAP);
        assert_eq!(Figure::CondEMaxSpeed.plotted(&s), 6.0);
        for f in Figure::ALL {
            assert_eq!(Figure::from_name(f.name()), Some(f));
            let json = serde_json::to_string(&f).unwrap();
            assert_eq!(json, format!("\"{}\"", f.name()));
        }
        assert_eq!(Figure::from_name("r0"), None);
        assert_eq!(Figure::IsoAccelZero.label(), "r0 (m/s²)");
        assert_eq!(Figure::CondEZero.label(), "κ(E0)");
    }
}
