//! The scaling study of a robot in the optimize panel (`opspace::optimize::scaling`): the
//! actuators' peak torques and the links' length scales of the design as loaded, under a
//! torque budget (default the robot's own Σ), keeping the reach; several starts; the
//! trade-off over budgets around the robot's own Σ, each its own study.

use opspace::model::{AnyDesign, JointsDesign};
use opspace::optimize::scaling::{
    ScalingConstraints, ScalingOptimizer, ScalingOptions, ScalingReport,
};
use opspace::workspace::BOX_SEED;
use opspace::DesignError;

use crate::draw::fmt;
use crate::panels::optimize::{at_bound, run_words, Mark, Panelled};
use crate::session::Session;

/// What the designer sets of a scaling study.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalingSettings {
    /// Free the peak torques.
    pub free_torques: bool,
    /// Free the link lengths.
    pub free_lengths: bool,
    /// Keep the sum of the link lengths.
    pub keep_reach: bool,
    /// Σ Γ̄0 ≤ this (N·m); `None`: the design's own sum.
    pub budget: Option<f64>,
    /// Starts of a run: the given design, then quasi-random points of the box.
    pub starts: usize,
    /// The trade-off's Σ Γ̄0 range (N·m; `None`: 0.6 to 1.4 times the design's own) and
    /// its count of budgets.
    pub sweep_range: Option<[f64; 2]>,
    /// See [`ScalingSettings::sweep_range`].
    pub sweep_count: usize,
}

impl Default for ScalingSettings {
    fn default() -> Self {
        Self {
            free_torques: true,
            free_lengths: true,
            keep_reach: true,
            budget: None,
            starts: 1,
            sweep_range: None,
            sweep_count: 5,
        }
    }
}

/// Σ Γ̄0 of `design` (N·m).
fn own_sum(design: &JointsDesign) -> f64 {
    design.joints.iter().map(|j| j.actuator.peak_torque).sum()
}

impl Panelled for ScalingOptimizer {
    type Settings = ScalingSettings;
    const SWEEP_NOTE: &'static str = " (each its own study, from the design as it is)";

    fn design_of(design: &AnyDesign) -> Option<&JointsDesign> {
        design.joints()
    }

    fn settings_ui(ui: &mut egui::Ui, s: &mut ScalingSettings, session: &Session) {
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut s.free_torques, "peak torques");
            ui.checkbox(&mut s.free_lengths, "link lengths");
            ui.checkbox(&mut s.keep_reach, "keep the reach");
        });
        let own = session.chain().sum_peak_torque();
        let mut budget_on = s.budget.is_some();
        let mut budget = s.budget.unwrap_or(own);
        ui.horizontal(|ui| {
            let label = ui.checkbox(&mut budget_on, "torque budget (N·m)");
            ui.add_enabled(
                budget_on,
                egui::DragValue::new(&mut budget).range(1.0..=1e5),
            )
            .labelled_by(label.id);
            if !budget_on {
                ui.label(format!("(its own Σ, {})", fmt(own)));
            }
        });
        s.budget = budget_on.then_some(budget);
        ui.horizontal(|ui| {
            let label = ui.label("starts");
            ui.add(egui::DragValue::new(&mut s.starts).range(1..=8))
                .labelled_by(label.id)
                .on_hover_text(
                    "the design as it is, then quasi-random points of the box; the best of all \
                     is the result (each start takes about as long as the first)",
                );
        });
    }

    fn constraints(
        s: &ScalingSettings,
        _: &JointsDesign,
    ) -> Result<ScalingConstraints, DesignError> {
        Ok(ScalingConstraints {
            free_torques: s.free_torques,
            free_lengths: s.free_lengths,
            keep_reach: s.keep_reach,
            torque_budget: s.budget,
            ..ScalingConstraints::default()
        })
    }

    /// The explorer's search: fewer samples than the CLI's (512 per evaluation, a
    /// summary's default count for the report), the panel's starts.
    fn options(s: &ScalingSettings) -> ScalingOptions {
        ScalingOptions {
            samples: 512,
            report_samples: opspace::workspace::chain::DEFAULT_SAMPLES,
            restarts: s.starts.saturating_sub(1),
            max_iterations: 200 * s.starts.max(1),
            ..ScalingOptions::default()
        }
    }

    fn sweep_settings_ui(ui: &mut egui::Ui, s: &mut ScalingSettings, session: &Session) {
        let own = session.chain().sum_peak_torque();
        let mut range = s.sweep_range.unwrap_or([0.6 * own, 1.4 * own]);
        ui.horizontal_wrapped(|ui| {
            let from = ui.label("Σ peak torque from (N·m)");
            let a = ui
                .add(egui::DragValue::new(&mut range[0]).range(1.0..=1e5))
                .labelled_by(from.id);
            let to = ui.label("to");
            let b = ui
                .add(egui::DragValue::new(&mut range[1]).range(1.0..=1e5))
                .labelled_by(to.id);
            let count = ui.label("budgets");
            ui.add(egui::DragValue::new(&mut s.sweep_count).range(2..=20))
                .labelled_by(count.id);
            if a.changed() || b.changed() {
                s.sweep_range = Some(range);
            }
        });
    }

    fn budgets(s: &ScalingSettings, start: &JointsDesign) -> Result<Vec<f64>, DesignError> {
        let own = own_sum(start);
        let [low, high] = s.sweep_range.unwrap_or([0.6 * own, 1.4 * own]);
        opspace::optimize::budgets(low, high, s.sweep_count)
    }

    fn mark(design: &JointsDesign, o: &ScalingOptions) -> Option<Mark> {
        let chain = opspace::model::SerialChain::try_new(design).ok()?;
        let s =
            opspace::workspace::chain::chain_summary(&chain, o.report_samples, BOX_SEED).ok()?;
        Some(Mark {
            name: design.name.clone(),
            budget_value: chain.sum_peak_torque(),
            averages: [s.mean_iso_accel_zero, s.mean_iso_accel_max_speed],
        })
    }

    fn objective_label(_: &ScalingSettings) -> &'static str {
        "−(ā0 + wv·āv) (m/s²)"
    }

    fn report_words(r: &ScalingReport, c: &ScalingConstraints) -> (String, Vec<String>) {
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:.2}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let words = format!(
            "{}, Σ torque {} -> {} N·m (budget {}); torque factors {}; length scales {}",
            run_words(r.iterations, &r.before, &r.after),
            fmt(r.sum_peak_torque[0]),
            fmt(r.sum_peak_torque[1]),
            fmt(r.torque_budget),
            list(&r.torque_factors),
            list(&r.length_scales)
        );
        (words, at_bounds(&r.torque_factors, &r.length_scales, c))
    }
}

/// The parameters of a finished run that end at a bound, in words ("joint 2 peak torque
/// at its upper bound, × 2").
fn at_bounds(torque_factors: &[f64], length_scales: &[f64], c: &ScalingConstraints) -> Vec<String> {
    let mut out = Vec::new();
    for (what, values, bounds, free) in [
        (
            "peak torque",
            torque_factors,
            c.torque_factor_bounds,
            c.free_torques,
        ),
        (
            "length scale",
            length_scales,
            c.length_scale_bounds,
            c.free_lengths,
        ),
    ] {
        if free {
            for (i, &x) in values.iter().enumerate() {
                let joint = format!("joint {}", i + 1);
                out.extend(at_bound(&joint, what, x, bounds, "× ", ""));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_at_a_bound_are_named_with_their_joint_from_one() {
        let c = ScalingConstraints::default();
        let [lo, hi] = c.torque_factor_bounds;
        let flagged = at_bounds(&[lo, 1.0, hi], &[1.0; 3], &c);
        assert_eq!(flagged.len(), 2, "{flagged:?}");
        assert!(flagged[0].starts_with("joint 1 peak torque at its lower bound"));
        assert!(flagged[1].starts_with("joint 3 peak torque at its upper bound"));
    }
}
