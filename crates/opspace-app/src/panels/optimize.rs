//! The optimize panel: the design study of section 6 run a step at a time within a
//! per-frame budget, its progress and cost plot, and Apply / Discard.

use egui_plot::{Line, Plot, PlotPoints};
use opspace::optimize::{
    Constraints, Objective, OptimizeOptions, Optimizer, Report, StructureModel,
};
use opspace::Design;
use web_time::Instant;

use crate::draw::{fmt, GRID_SPACING};
use crate::panels::design::ERROR_COLOUR;
use crate::session::{Edit, Session};

/// Time per frame the optimizer may take (s): the UI stays live, on wasm too.
const STEP_BUDGET: f64 = 0.008;

/// Options of the optimize panel.
#[derive(Debug, Clone, PartialEq)]
struct OptimizeSettings {
    objective_paper_cost: bool,
    eq35: bool,
    budget: Option<f64>,
    free_lengths: bool,
    free_com: bool,
    free_torques: bool,
}

impl Default for OptimizeSettings {
    fn default() -> Self {
        Self {
            objective_paper_cost: false,
            eq35: false,
            budget: Some(742.0),
            free_lengths: true,
            free_com: true,
            free_torques: true,
        }
    }
}

/// An optimization in progress or finished.
struct OptimizeRun {
    optimizer: Option<Optimizer>,
    /// The slowest update (ms) while it ran.
    worst_ui_ms: f32,
    /// The reference pinned before the run, restored by Discard.
    prior_reference: Option<Design>,
    start: Design,
    paused: bool,
    report: Option<Report>,
    error: Option<String>,
    /// The run minimises the paper's global cost (else −(ā0 + āv)).
    paper_cost: bool,
}

impl OptimizeRun {
    fn stepping(&self) -> bool {
        self.optimizer.is_some() && !self.paused
    }
}

/// The optimize panel: its settings and the run.
#[derive(Default)]
pub struct OptimizePanel {
    settings: OptimizeSettings,
    run: Option<OptimizeRun>,
    /// Where the Run button was drawn last (points), if it was.
    run_button: Option<egui::Pos2>,
}

impl OptimizePanel {
    /// An optimizer is stepping (running, not paused): it shows a new iterate each frame.
    #[must_use]
    pub fn is_stepping(&self) -> bool {
        self.run.as_ref().is_some_and(OptimizeRun::stepping)
    }

    /// An optimizer exists (running or paused).
    #[must_use]
    pub fn is_running(&self) -> bool {
        self.run.as_ref().is_some_and(|r| r.optimizer.is_some())
    }

    /// Where the Run button was drawn last (points).
    #[must_use]
    pub fn run_button(&self) -> Option<egui::Pos2> {
        self.run_button
    }

    /// Records an update's time (ms) while the optimizer runs.
    pub fn record_update_ms(&mut self, ms: f32) {
        if let Some(run) = self.run.as_mut().filter(|r| r.optimizer.is_some()) {
            run.worst_ui_ms = run.worst_ui_ms.max(ms);
        }
    }

    /// Steps the optimizer within [`STEP_BUDGET`]; returns what to show: the best iterate
    /// (not an undo step), and at the end the start pinned beside the result.
    pub fn drive(&mut self, session: &Session) -> Vec<Edit> {
        let Some(run) = self.run.as_mut().filter(|r| r.stepping()) else {
            return Vec::new();
        };
        let Some(opt) = run.optimizer.as_mut() else {
            return Vec::new();
        };
        let t0 = Instant::now();
        let mut more = true;
        while more && t0.elapsed().as_secs_f64() < STEP_BUDGET {
            match opt.step() {
                Ok(m) => more = m,
                Err(e) => {
                    run.error = Some(e.to_string());
                    more = false;
                }
            }
        }
        let best = opt.best_design();
        let mut edits = Vec::new();
        if !more {
            if let Some(opt) = run.optimizer.take() {
                match opt.finish() {
                    Ok(r) => {
                        run.report = Some(r);
                        // Pin the start beside the result, so the summary shows the change.
                        run.prior_reference = session.reference().cloned();
                        edits.push(Edit::Pin(Some(run.start.clone())));
                    }
                    Err(e) => run.error = Some(e.to_string()),
                }
            }
        }
        edits.push(Edit::Show(
            run.report.as_ref().map_or(best, |r| r.design.clone()),
        ));
        edits
    }

    /// Runs the optimizer to the end (tests and scripts).
    pub fn run_to_end(&mut self, session: &Session) -> Vec<Edit> {
        if let Some(run) = self.run.as_mut() {
            run.paused = false;
        }
        let mut edits = Vec::new();
        while self.is_running() {
            edits.extend(self.drive(session));
        }
        edits
    }

    /// Starts an optimization from `start` with the panel's settings.
    pub fn start(&mut self, start: &Design) {
        let start = start.clone();
        let s = &self.settings;
        let base = if s.eq35 {
            Constraints::paper_eq35(&start)
        } else {
            Constraints::paper(&start)
        };
        let result = base.and_then(|mut c| {
            c.torque_budget = s.budget;
            c.free_lengths = s.free_lengths;
            c.free_com = s.free_com;
            c.free_torques = s.free_torques;
            if s.eq35 {
                c.structure = StructureModel::Eq35;
            }
            let options = OptimizeOptions {
                report_resolution: 128,
                ..OptimizeOptions::for_objective(if s.objective_paper_cost {
                    Objective::PaperCost
                } else {
                    Objective::default_iso_accel()
                })
            };
            Optimizer::new(&start, &c, &options)
        });
        let (optimizer, error) = match result {
            Ok(o) => (Some(o), None),
            Err(e) => (None, Some(e.to_string())),
        };
        self.run = Some(OptimizeRun {
            paper_cost: self.settings.objective_paper_cost,
            optimizer,
            start,
            paused: false,
            worst_ui_ms: 0.0,
            prior_reference: None,
            report: None,
            error,
        });
    }

    /// Keeps the optimized design, the start pinned as reference: undo returns to it.
    pub fn apply(&mut self) -> Vec<Edit> {
        let Some(run) = self.run.take() else {
            return Vec::new();
        };
        let Some(report) = run.report else {
            return Vec::new();
        };
        vec![
            Edit::Pin(Some(run.start.clone())),
            Edit::Show(run.start),
            Edit::Replace(report.design),
        ]
    }

    /// Drops the run and returns to the start, and to the reference pinned before it.
    pub fn discard(&mut self) -> Vec<Edit> {
        let Some(run) = self.run.take() else {
            return Vec::new();
        };
        let mut edits = Vec::new();
        if run.report.is_some() {
            edits.push(Edit::Pin(run.prior_reference));
        }
        edits.push(Edit::Show(run.start));
        edits
    }

    /// The run as the snapshot reports it.
    #[must_use]
    pub fn snapshot(&self) -> Option<serde_json::Value> {
        self.run.as_ref().map(|r| {
            serde_json::json!({
                "running": r.optimizer.is_some(),
                "done": r.report.is_some(),
                "error": r.error,
                "iterations": r.report.as_ref().map(|rep| rep.iterations)
                    .or_else(|| r.optimizer.as_ref().map(Optimizer::iterations)),
                "mean_iso_accel_zero_after": r.report.as_ref().map(|rep| rep.after.summary.mean_iso_accel_zero),
                "worst_ui_ms": r.worst_ui_ms,
            })
        })
    }

    /// Draws the panel; returns what its buttons ask of the session.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Vec<Edit> {
        let mut edits = Vec::new();
        let s = &mut self.settings;
        ui.horizontal(|ui| {
            ui.radio_value(&mut s.objective_paper_cost, false, "maximize ā0 + āv");
            ui.radio_value(
                &mut s.objective_paper_cost,
                true,
                "paper's global cost (eq. 27)",
            );
        });
        ui.horizontal(|ui| {
            ui.radio_value(&mut s.eq35, false, "fitted masses (paper)");
            ui.radio_value(&mut s.eq35, true, "eq. 35 literally");
        });
        ui.horizontal(|ui| {
            ui.checkbox(&mut s.free_lengths, "lengths");
            ui.checkbox(&mut s.free_com, "centres of mass");
            ui.checkbox(&mut s.free_torques, "peak torques");
        });
        let mut budget_on = s.budget.is_some();
        let mut budget = s.budget.unwrap_or(742.0);
        ui.horizontal(|ui| {
            let label = ui.checkbox(&mut budget_on, "torque budget (N·m)");
            ui.add_enabled(
                budget_on,
                egui::DragValue::new(&mut budget).range(1.0..=10_000.0),
            )
            .labelled_by(label.id);
        });
        s.budget = budget_on.then_some(budget);
        let running = self.is_running();
        let mut start = false;
        ui.horizontal(|ui| {
            let run = (!running).then(|| ui.button("Run"));
            // Where it is, for scripted tests that click it (the browser test).
            self.run_button = run.as_ref().map(|r| r.rect.center());
            start = run.is_some_and(|r| r.clicked());
            if running {
                let paused = self.run.as_ref().is_some_and(|r| r.paused);
                if ui.button(if paused { "Resume" } else { "Pause" }).clicked() {
                    if let Some(r) = self.run.as_mut() {
                        r.paused = !r.paused;
                    }
                }
                if ui.button("Cancel").clicked() {
                    edits.extend(self.discard());
                }
            }
        });
        if start {
            self.start(session.design());
        }
        let Some(run) = &self.run else { return edits };
        if let Some(e) = &run.error {
            ui.colored_label(ERROR_COLOUR, format!("Error: {e}"));
        }
        let (progress, history): (f64, &[f64]) = match (&run.optimizer, &run.report) {
            (Some(o), _) => (o.progress(), o.history()),
            (None, Some(r)) => (1.0, &r.history),
            _ => (0.0, &[]),
        };
        ui.add(egui::ProgressBar::new(progress as f32).show_percentage());
        let pts: Vec<[f64; 2]> = history
            .iter()
            .enumerate()
            .map(|(i, v)| [i as f64, *v])
            .collect();
        Plot::new("cost")
            .grid_spacing(GRID_SPACING)
            .height(120.0)
            .x_axis_label("iteration")
            .y_axis_label(if run.paper_cost {
                "global cost (s²/m)"
            } else {
                "−(ā0 + āv) (m/s²)"
            })
            .show(ui, |plot| {
                plot.line(Line::new("objective", PlotPoints::from(pts)));
            });
        if let Some(r) = &run.report {
            ui.label(format!(
                "{} iterations: ā0 {} -> {} m/s², āv {} -> {} m/s², Σ torque {} N·m, violation \
                 {:.1e} ({}² {} grid, as the summary)",
                r.iterations,
                fmt(r.before.summary.mean_iso_accel_zero),
                fmt(r.after.summary.mean_iso_accel_zero),
                fmt(r.before.summary.mean_iso_accel_max_speed),
                fmt(r.after.summary.mean_iso_accel_max_speed),
                fmt(r.design.sum_peak_torque()),
                r.constraint_violation,
                r.resolution,
                r.space.name()
            ));
            let (mut apply, mut discard) = (false, false);
            ui.horizontal(|ui| {
                apply = ui.button("Apply").clicked();
                discard = ui.button("Discard").clicked();
            });
            if apply {
                edits.extend(self.apply());
            } else if discard {
                edits.extend(self.discard());
            }
        }
        edits
    }
}
