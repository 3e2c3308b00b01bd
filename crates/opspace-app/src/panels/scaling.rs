//! The optimize panel of a spatial arm: the actuators' peak torques and the links' length
//! scales under a torque budget (`opspace::optimize::scaling`), run an objective evaluation
//! at a time within a per-frame budget; the result's ā0 and āv beside the start's, and
//! Apply (one undo step) or Discard.

use opspace::optimize::scaling::{
    ScalingConstraints, ScalingOptimizer, ScalingOptions, ScalingReport,
};
use opspace::spatial::JointsDesign;
use web_time::Instant;

use opspace::optimize::BudgetSweep;
use opspace::workspace::BOX_SEED;

use crate::draw::fmt;
use crate::panels::design::ERROR_COLOUR;
use crate::panels::optimize::{at_bound, sweep_run_ui, Mark, SweepRun};
use crate::session::{Edit, Session};

/// Time per frame the optimizer may take (s).
const STEP_BUDGET: f64 = 0.008;

/// A run in progress or finished.
struct ScalingRun {
    /// The design the run started from, pinned on Apply when nothing else is.
    start: JointsDesign,
    /// When it started, for the time left.
    started: Instant,
    /// The bounds of the run's parameters, to flag those that end at one.
    constraints: ScalingConstraints,
    optimizer: Option<ScalingOptimizer>,
    report: Option<ScalingReport>,
    error: Option<String>,
}

/// The panel: its settings and the run.
pub struct ScalingPanel {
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
    run: Option<ScalingRun>,
    /// The trade-off's Σ Γ̄0 range (N·m; `None`: 0.6 to 1.4 times the design's own) and
    /// its count of budgets.
    pub sweep_range: Option<[f64; 2]>,
    /// See [`ScalingPanel::sweep_range`].
    pub sweep_count: usize,
    sweep: Option<SweepRun<ScalingOptimizer>>,
    /// Where its buttons were drawn last (points), for the browser test.
    pub buttons: OptimizeButtons,
}

/// Where the optimize panel's buttons were drawn last (points).
#[derive(Debug, Clone, Copy, Default)]
pub struct OptimizeButtons {
    /// Optimize (or Cancel).
    pub optimize: Option<egui::Pos2>,
    /// Apply, once a run is done.
    pub apply: Option<egui::Pos2>,
    /// Sweep.
    pub sweep: Option<egui::Pos2>,
    /// The trade-off's header (it opens the sweep).
    pub tradeoff: Option<egui::Pos2>,
}

/// The run and the sweep as the snapshot reports them.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OptimizeSnapshot {
    /// A run is stepping.
    pub running: bool,
    /// A run is done, its report shown.
    pub done: bool,
    /// Why the run stopped, if it failed.
    pub error: Option<String>,
    /// The run's steps so far.
    pub steps: usize,
    /// The sweep's budgets done so far.
    pub sweep_points: usize,
    /// The sweep is stepping.
    pub sweeping: bool,
    /// Where the buttons are (points): Optimize, Apply, Sweep and the trade-off's header.
    pub buttons: [Option<[f32; 2]>; 4],
}

/// A design as a mark beside the trade-off: its Σ Γ̄0 and its averages over the joint box
/// on the report's samples.
fn mark_of(design: &JointsDesign, samples: usize) -> Option<Mark> {
    let chain = opspace::spatial::SerialChain::try_new(design).ok()?;
    let s = opspace::spatial::workspace::chain_summary(&chain, samples, BOX_SEED).ok()?;
    Some(Mark {
        name: design.name.clone(),
        sum_peak_torque: chain.sum_peak_torque(),
        averages: [s.mean_iso_accel_zero, s.mean_iso_accel_max_speed],
    })
}

impl Default for ScalingPanel {
    fn default() -> Self {
        Self {
            free_torques: true,
            free_lengths: true,
            keep_reach: true,
            budget: None,
            starts: 1,
            run: None,
            sweep_range: None,
            sweep_count: 5,
            sweep: None,
            buttons: OptimizeButtons::default(),
        }
    }
}

impl ScalingPanel {
    /// A run or a sweep is stepping.
    #[must_use]
    pub fn is_running(&self) -> bool {
        self.is_optimizing() || self.is_sweeping()
    }

    /// A run (not a sweep) is stepping.
    fn is_optimizing(&self) -> bool {
        self.run.as_ref().is_some_and(|r| r.optimizer.is_some())
    }

    /// A trade-off sweep is stepping.
    #[must_use]
    pub fn is_sweeping(&self) -> bool {
        self.sweep.as_ref().is_some_and(|s| !s.done)
    }

    /// What the panel's settings free and bound.
    fn constraints(&self) -> ScalingConstraints {
        ScalingConstraints {
            free_torques: self.free_torques,
            free_lengths: self.free_lengths,
            keep_reach: self.keep_reach,
            torque_budget: self.budget,
            ..ScalingConstraints::default()
        }
    }

    /// The explorer's search: fewer samples than the CLI's (512 per evaluation, 4 096 for
    /// the report), the panel's starts.
    fn options(&self) -> ScalingOptions {
        ScalingOptions {
            samples: 512,
            report_samples: 4096,
            restarts: self.starts.saturating_sub(1),
            max_iterations: 200 * self.starts.max(1),
            ..ScalingOptions::default()
        }
    }

    /// The trade-off's budgets for `design` (N·m).
    fn sweep_budgets(&self, design: &JointsDesign) -> Result<Vec<f64>, String> {
        let own: f64 = design.joints.iter().map(|j| j.actuator.peak_torque).sum();
        let [low, high] = self.sweep_range.unwrap_or([0.6 * own, 1.4 * own]);
        opspace::optimize::budgets(low, high, self.sweep_count).map_err(|e| e.to_string())
    }

    /// Starts the trade-off sweep from `start` (each budget its own study), with `reference`
    /// placed beside the curve.
    pub fn start_sweep(&mut self, start: &JointsDesign, reference: Option<&JointsDesign>) {
        let options = self.options();
        let result = self.sweep_budgets(start).and_then(|b| {
            BudgetSweep::new(start, &self.constraints(), &options, &b).map_err(|e| e.to_string())
        });
        let marks = std::iter::once(start)
            .chain(reference)
            .filter_map(|d| mark_of(d, options.report_samples))
            .collect();
        self.sweep = Some(SweepRun::new(result, marks));
    }

    /// The sweep's points so far: (Σ Γ̄0, ā0, āv) of each budget's best design.
    #[must_use]
    pub fn sweep_points(&self) -> Vec<[f64; 3]> {
        let Some(sweep) = self.sweep.as_ref() else {
            return Vec::new();
        };
        sweep
            .points()
            .iter()
            .map(|r| {
                [
                    r.sum_peak_torque[1],
                    r.after.mean_iso_accel_zero,
                    r.after.mean_iso_accel_max_speed,
                ]
            })
            .collect()
    }

    /// The design of the sweep's point `k`, as one undo step.
    pub fn pick_sweep_point(&self, k: usize) -> Vec<Edit> {
        let Some(r) = self.sweep.as_ref().and_then(|s| s.points().get(k)) else {
            return Vec::new();
        };
        vec![Edit::replace(r.design.clone())]
    }

    /// Starts a run from `start` with the panel's settings (fewer samples than the CLI's:
    /// 512 per evaluation, 4 096 for the report).
    pub fn start(&mut self, start: &JointsDesign) {
        let (c, options) = (self.constraints(), self.options());
        let (optimizer, error) = match ScalingOptimizer::new(start, &c, &options) {
            Ok(o) => (Some(o), None),
            Err(e) => (None, Some(e.to_string())),
        };
        self.run = Some(ScalingRun {
            start: start.clone(),
            started: Instant::now(),
            constraints: c,
            optimizer,
            report: None,
            error,
        });
    }

    /// Steps the run and the sweep within [`STEP_BUDGET`] each (or to the end with
    /// `to_end`).
    pub fn drive(&mut self, to_end: bool) {
        if let Some(sweep) = self.sweep.as_mut() {
            sweep.drive(to_end);
        }
        let Some(run) = self.run.as_mut() else {
            return;
        };
        let Some(opt) = run.optimizer.as_mut() else {
            return;
        };
        let t0 = Instant::now();
        let mut more = true;
        while more && (to_end || t0.elapsed().as_secs_f64() < STEP_BUDGET) {
            match opt.step() {
                Ok(m) => more = m,
                Err(e) => {
                    run.error = Some(e.to_string());
                    run.optimizer = None;
                    return;
                }
            }
        }
        if !more {
            if let Some(opt) = run.optimizer.take() {
                match opt.finish() {
                    Ok(r) => run.report = Some(r),
                    Err(e) => run.error = Some(e.to_string()),
                }
            }
        }
    }

    /// The run and the sweep as the snapshot reports them.
    #[must_use]
    pub fn snapshot(&self) -> OptimizeSnapshot {
        let run = self.run.as_ref();
        let at = |p: Option<egui::Pos2>| p.map(|p| [p.x, p.y]);
        OptimizeSnapshot {
            running: self.is_optimizing(),
            done: run.is_some_and(|r| r.report.is_some()),
            error: run.and_then(|r| r.error.clone()),
            steps: run.map_or(0, |r| {
                r.report.as_ref().map_or_else(
                    || r.optimizer.as_ref().map_or(0, ScalingOptimizer::iterations),
                    |rep| rep.iterations,
                )
            }),
            sweep_points: self.sweep.as_ref().map_or(0, |s| s.points().len()),
            sweeping: self.is_sweeping(),
            buttons: [
                at(self.buttons.optimize),
                at(self.buttons.apply),
                at(self.buttons.sweep),
                at(self.buttons.tradeoff),
            ],
        }
    }

    /// The finished run's report.
    #[must_use]
    pub fn report(&self) -> Option<&ScalingReport> {
        self.run.as_ref()?.report.as_ref()
    }

    /// Keeps the result: the design as one undo step. The user's pinned reference stays;
    /// without one (`pinned` false) the start is pinned, so that every view compares.
    pub fn apply(&mut self, pinned: bool) -> Vec<Edit> {
        let Some(run) = self.run.take() else {
            return Vec::new();
        };
        let Some(report) = run.report else {
            return Vec::new();
        };
        let mut edits = Vec::new();
        if !pinned {
            edits.push(Edit::pin(run.start));
        }
        edits.push(Edit::replace(report.design));
        edits
    }

    /// Draws the panel; returns what Apply asks of the session.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Vec<Edit> {
        let mut edits = Vec::new();
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut self.free_torques, "peak torques");
            ui.checkbox(&mut self.free_lengths, "link lengths");
            ui.checkbox(&mut self.keep_reach, "keep the reach");
        });
        let own = session.chain().sum_peak_torque();
        let mut budget_on = self.budget.is_some();
        let mut budget = self.budget.unwrap_or(own);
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
        self.budget = budget_on.then_some(budget);
        ui.horizontal(|ui| {
            let label = ui.label("starts");
            ui.add(egui::DragValue::new(&mut self.starts).range(1..=8))
                .labelled_by(label.id)
                .on_hover_text(
                    "the design as it is, then quasi-random points of the box; the best of all \
                     is the result (each start takes about as long as the first)",
                );
        });
        ui.horizontal(|ui| {
            if self.is_optimizing() {
                let cancel = ui.button("Cancel");
                self.buttons.optimize = Some(cancel.rect.center());
                if cancel.clicked() {
                    self.run = None;
                }
            } else {
                let optimize = ui.button("Optimize");
                self.buttons.optimize = Some(optimize.rect.center());
                if let (true, Some(design)) = (optimize.clicked(), session.design().joints()) {
                    self.start(design);
                }
            }
        });
        self.buttons.apply = None;
        let Some(run) = &self.run else {
            return edits;
        };
        if let Some(e) = &run.error {
            ui.colored_label(ERROR_COLOUR, format!("Error: {e}"));
        }
        if let Some(opt) = &run.optimizer {
            // The progress moves when the search's step halves, which can take a while:
            // the steps so far show that it is working.
            let text = format!(
                "{}; {} steps so far",
                crate::panels::optimize::progress_in_words(
                    opt.progress(),
                    run.started.elapsed().as_secs_f64(),
                    true,
                ),
                opt.iterations()
            );
            ui.add(egui::ProgressBar::new(opt.progress() as f32).text(text));
        }
        if let Some(r) = &run.report {
            let list = |v: &[f64]| {
                v.iter()
                    .map(|x| format!("{x:.2}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            ui.label(format!(
                "{} steps: ā0 {} -> {} m/s², āv {} -> {} m/s² ({} samples of the joint box), Σ \
                 torque {} -> {} N·m (budget {}); torque factors {}; length scales {}",
                r.iterations,
                fmt(r.before.mean_iso_accel_zero),
                fmt(r.after.mean_iso_accel_zero),
                fmt(r.before.mean_iso_accel_max_speed),
                fmt(r.after.mean_iso_accel_max_speed),
                r.after.samples,
                fmt(r.sum_peak_torque[0]),
                fmt(r.sum_peak_torque[1]),
                fmt(r.torque_budget),
                list(&r.torque_factors),
                list(&r.length_scales)
            ));
            if r.starts.len() > 1 {
                ui.label(format!(
                    "Starts: {}.",
                    crate::panels::optimize::starts_in_words(&r.starts)
                ));
            }
            let at_bounds = at_bounds(&r.torque_factors, &r.length_scales, &run.constraints);
            if !at_bounds.is_empty() {
                ui.colored_label(
                    ui.visuals().warn_fg_color,
                    format!(
                        "At a bound (widen it, or the design wants more there): {}",
                        at_bounds.join("; ")
                    ),
                );
            }
            let (mut apply, mut discard) = (false, false);
            let mut apply_at = None;
            ui.horizontal(|ui| {
                let button = ui.button("Apply");
                apply_at = Some(button.rect.center());
                apply = button.clicked();
                discard = ui.button("Discard").clicked();
            });
            self.buttons.apply = apply_at;
            if apply {
                edits.extend(self.apply(session.reference().is_some()));
            } else if discard {
                self.run = None;
            }
        }
        edits
    }

    /// The trade-off: its budgets, the Sweep button, and the curve (click a point to load
    /// that design, one undo step).
    pub fn sweep_ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Vec<Edit> {
        let own = session.chain().sum_peak_torque();
        let mut range = self.sweep_range.unwrap_or([0.6 * own, 1.4 * own]);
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
            ui.add(egui::DragValue::new(&mut self.sweep_count).range(2..=20))
                .labelled_by(count.id);
            if a.changed() || b.changed() {
                self.sweep_range = Some(range);
            }
        });
        let points = self.sweep_points();
        let note = " (each its own study, from the design as it is)";
        let (start, picked) =
            sweep_run_ui(ui, &mut self.sweep, &points, note, &mut self.buttons.sweep);
        if let (true, Some(design)) = (start, session.design().joints()) {
            let reference = session.reference().and_then(|r| r.design().joints());
            self.start_sweep(design, reference);
        }
        picked.map_or_else(Vec::new, |k| self.pick_sweep_point(k))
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
