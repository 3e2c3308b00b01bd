//! The optimize panel: the design study of section 6 run a step at a time within a
//! per-frame budget, its progress and cost plot, and Apply / Discard.

use egui_plot::{Line, Plot, PlotPoints};
use opspace::optimize::{
    budgets, Constraints, Objective, OptimizeOptions, Optimizer, Report, StructureModel, Sweep,
};
use opspace::optimize::{BudgetSweep, Study};
use opspace::{Design, Space};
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
    free_masses: bool,
    free_inertias: bool,
    /// The trade-off's budgets: from, to (N·m) and how many.
    sweep_range: [f64; 2],
    sweep_count: usize,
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
            free_masses: false,
            free_inertias: false,
            sweep_range: [500.0, 1200.0],
            sweep_count: 15,
        }
    }
}

/// A design placed beside the trade-off curve: its name, Σ Γ̄0 (N·m), ā0 and āv (m/s²).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Mark {
    pub(crate) name: String,
    pub(crate) sum_peak_torque: f64,
    pub(crate) averages: [f64; 2],
}

impl Mark {
    fn of(design: &Design) -> Option<Self> {
        let arm = opspace::Arm::try_new(design).ok()?;
        let s = opspace::summary(&arm, Space::default_for(&arm), [REPORT_RESOLUTION; 2]).ok()?;
        Some(Self {
            name: design.name.clone(),
            sum_peak_torque: design.sum_peak_torque(),
            averages: [s.mean_iso_accel_zero, s.mean_iso_accel_max_speed],
        })
    }
}

/// A torque–acceleration trade-off in progress or finished, of any study (the planar
/// one, or a spatial arm's).
pub(crate) struct SweepRun<S: Study> {
    /// `None` where the settings were refused (the error says why).
    pub(crate) sweep: Option<BudgetSweep<S>>,
    pub(crate) done: bool,
    pub(crate) error: Option<String>,
    /// The start and the pinned reference, beside the curve.
    pub(crate) marks: Vec<Mark>,
}

impl<S: Study> SweepRun<S> {
    /// A sweep as the settings gave it (or why they were refused), with its marks.
    pub(crate) fn new(sweep: Result<BudgetSweep<S>, String>, marks: Vec<Mark>) -> Self {
        let (sweep, error) = match sweep {
            Ok(sweep) => (Some(sweep), None),
            Err(e) => (None, Some(e)),
        };
        Self {
            done: sweep.is_none(),
            sweep,
            error,
            marks,
        }
    }

    /// Steps the sweep within [`STEP_BUDGET`] (or to the end with `to_end`).
    pub(crate) fn drive(&mut self, to_end: bool) {
        if self.done {
            return;
        }
        let Some(sweep) = self.sweep.as_mut() else {
            self.done = true;
            return;
        };
        let t0 = Instant::now();
        while to_end || t0.elapsed().as_secs_f64() < STEP_BUDGET {
            match sweep.step() {
                Ok(true) => {}
                Ok(false) => {
                    self.done = true;
                    return;
                }
                Err(e) => {
                    self.error = Some(e.to_string());
                    self.done = true;
                    return;
                }
            }
        }
    }

    /// The finished points.
    pub(crate) fn points(&self) -> &[S::Report] {
        self.sweep.as_ref().map_or(&[], |s| s.points())
    }

    /// Tells sweeps apart: their budgets.
    pub(crate) fn id(&self) -> u64 {
        self.sweep.as_ref().map_or(0, |s| {
            s.budgets().iter().fold(s.budgets().len() as u64, |h, b| {
                h.rotate_left(7) ^ b.to_bits()
            })
        })
    }

    /// The budgets (none where the settings were refused).
    pub(crate) fn budgets(&self) -> usize {
        self.sweep.as_ref().map_or(0, |s| s.budgets().len())
    }
}

/// A run's progress as a designer reads it: per cent done and, while it runs, the time
/// left at the pace so far (`elapsed` seconds since it started).
#[must_use]
pub(crate) fn progress_in_words(progress: f64, elapsed: f64, running: bool) -> String {
    let done = format!("{:.0} % done", 100.0 * progress.clamp(0.0, 1.0));
    if !running {
        return done;
    }
    if progress < 0.02 || elapsed < 0.5 {
        return format!("{done}, estimating the time left");
    }
    let left = elapsed * (1.0 - progress) / progress;
    let left = if left < 60.0 {
        format!("about {:.0} s left", left.max(1.0))
    } else {
        format!("about {:.0} min left", left / 60.0)
    };
    format!("{done}, {left}")
}

/// Each start of a run in words: "start 1: 40 steps, best objective −98.1; …".
#[must_use]
pub(crate) fn starts_in_words(starts: &[opspace::optimize::StartReport]) -> String {
    starts
        .iter()
        .enumerate()
        .map(|(k, s)| {
            format!(
                "start {}: {} steps, best objective {}",
                k + 1,
                s.iterations,
                fmt(s.best)
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The constraints at the result, in words: they hold, or by how much they do not.
#[must_use]
pub(crate) fn constraints_in_words(violation: f64) -> String {
    if violation <= 1e-9 {
        "every constraint holds".to_owned()
    } else {
        format!("the constraints are missed by {violation:.3} (relative)")
    }
}

/// The report grid of the panel's runs (cells per axis).
const REPORT_RESOLUTION: usize = 128;

/// An optimization in progress or finished.
struct OptimizeRun {
    optimizer: Option<Optimizer>,
    /// The slowest update (ms) while it ran.
    worst_ui_ms: f32,
    /// The reference pinned before the run, restored by Discard.
    prior_reference: Option<opspace::spatial::AnyDesign>,
    start: Design,
    paused: bool,
    report: Option<Report>,
    error: Option<String>,
    /// The run minimises the paper's global cost (else −(ā0 + āv)).
    paper_cost: bool,
    /// When it started, for the time left.
    started: Instant,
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
    sweep: Option<SweepRun<Optimizer>>,
    /// Where the Run button was drawn last (points), if it was.
    run_button: Option<egui::Pos2>,
}

impl OptimizePanel {
    /// An optimizer is stepping (running, not paused): it shows a new iterate each frame.
    #[must_use]
    pub fn is_stepping(&self) -> bool {
        self.run.as_ref().is_some_and(OptimizeRun::stepping) || self.is_sweeping()
    }

    /// A trade-off sweep is running.
    #[must_use]
    pub fn is_sweeping(&self) -> bool {
        self.sweep.as_ref().is_some_and(|s| !s.done)
    }

    /// Starts the trade-off sweep from `start` (the panel's settings and budgets), with
    /// `reference` placed beside the curve.
    pub fn start_sweep(&mut self, start: &Design, reference: Option<&Design>) {
        let s = &self.settings;
        let result = self.constraints(start).and_then(|c| {
            let b = budgets(s.sweep_range[0], s.sweep_range[1], s.sweep_count)?;
            Sweep::new(start, &c, &self.options(), &b)
        });
        let marks = std::iter::once(start)
            .chain(reference)
            .filter_map(Mark::of)
            .collect();
        self.sweep = Some(SweepRun::new(result.map_err(|e| e.to_string()), marks));
    }

    /// Runs the sweep to the end (tests and scripts).
    pub fn sweep_to_end(&mut self) {
        while self.is_sweeping() {
            self.drive_sweep();
        }
    }

    /// The sweep's points so far: (Σ Γ̄0, ā0, āv) of each budget's best design.
    #[must_use]
    pub fn sweep_points(&self) -> Vec<[f64; 3]> {
        self.sweep.as_ref().map_or_else(Vec::new, |s| {
            s.points()
                .iter()
                .map(|r| {
                    [
                        r.design.sum_peak_torque(),
                        r.after.summary.mean_iso_accel_zero,
                        r.after.summary.mean_iso_accel_max_speed,
                    ]
                })
                .collect()
        })
    }

    /// Loads the sweep's point `k` (an undo step).
    #[must_use]
    pub fn pick_sweep_point(&self, k: usize) -> Option<Edit> {
        let r = self.sweep.as_ref()?.points().get(k)?;
        Some(Edit::replace(r.design.clone()))
    }

    /// Steps the sweep within [`STEP_BUDGET`].
    fn drive_sweep(&mut self) {
        if let Some(run) = self.sweep.as_mut() {
            run.drive(false);
        }
    }

    /// The panel's constraints for `start`.
    fn constraints(&self, start: &Design) -> Result<Constraints, opspace::DesignError> {
        let s = &self.settings;
        let base = if s.eq35 {
            Constraints::paper_eq35(start)
        } else {
            Constraints::paper(start)
        };
        base.and_then(|mut c| {
            c.torque_budget = s.budget;
            c.free_lengths = s.free_lengths;
            c.free_com = s.free_com;
            c.free_torques = s.free_torques;
            c.free_masses = s.free_masses;
            c.free_inertias = s.free_inertias;
            if s.eq35 {
                c.structure = StructureModel::Eq35;
            }
            c.validate(start)?;
            Ok(c)
        })
    }

    /// The panel's options.
    fn options(&self) -> OptimizeOptions {
        OptimizeOptions {
            report_resolution: REPORT_RESOLUTION,
            ..OptimizeOptions::for_objective(if self.settings.objective_paper_cost {
                Objective::PaperCost
            } else {
                Objective::default_iso_accel()
            })
        }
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
        self.drive_sweep();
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
                        // Pin the start beside the result, so that the summary shows the
                        // change, unless the user pinned a reference: that one stays.
                        run.prior_reference = session.reference().map(|r| r.design().clone());
                        if run.prior_reference.is_none() {
                            edits.push(Edit::pin(run.start.clone()));
                        }
                    }
                    Err(e) => run.error = Some(e.to_string()),
                }
            }
        }
        edits.push(Edit::show(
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
        let result = self
            .constraints(&start)
            .and_then(|c| Optimizer::new(&start, &c, &self.options()));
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
            started: Instant::now(),
        });
    }

    /// Keeps the optimized design (undo returns to the start). The user's pinned
    /// reference stays; without one, the start is pinned for comparison.
    pub fn apply(&mut self) -> Vec<Edit> {
        let Some(run) = self.run.take() else {
            return Vec::new();
        };
        let Some(report) = run.report else {
            return Vec::new();
        };
        let reference = run
            .prior_reference
            .unwrap_or_else(|| run.start.clone().into());
        vec![
            Edit::pin(reference),
            Edit::show(run.start),
            Edit::replace(report.design),
        ]
    }

    /// Drops the run and returns to the start, and to the reference pinned before it.
    pub fn discard(&mut self) -> Vec<Edit> {
        let Some(run) = self.run.take() else {
            return Vec::new();
        };
        let mut edits = Vec::new();
        if run.report.is_some() {
            edits.push(Edit::Pin(run.prior_reference.map(Box::new)));
        }
        edits.push(Edit::show(run.start));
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
            ui.checkbox(&mut s.free_masses, "masses")
                .on_hover_text("between the structural bound and twice it");
            ui.checkbox(&mut s.free_inertias, "inertias")
                .on_hover_text("between the structural bound and twice it");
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
        if let (true, Some(design)) = (start, session.planar()) {
            self.start(design);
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
        let elapsed = run.started.elapsed().as_secs_f64();
        ui.add(
            egui::ProgressBar::new(progress as f32).text(progress_in_words(
                progress,
                elapsed,
                run.optimizer.is_some(),
            )),
        );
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
                "{} steps: ā0 {} -> {} m/s², āv {} -> {} m/s², Σ torque {} N·m, {} ({}² {} grid, \
                 as the summary)",
                r.iterations,
                fmt(r.before.summary.mean_iso_accel_zero),
                fmt(r.after.summary.mean_iso_accel_zero),
                fmt(r.before.summary.mean_iso_accel_max_speed),
                fmt(r.after.summary.mean_iso_accel_max_speed),
                fmt(r.design.sum_peak_torque()),
                constraints_in_words(r.constraint_violation),
                r.resolution,
                r.space.name()
            ));
            if let Ok(c) = self.constraints(&run.start) {
                let flagged = planar_at_bounds(&r.design, &c);
                if !flagged.is_empty() {
                    ui.colored_label(
                        ui.visuals().warn_fg_color,
                        format!(
                            "At a bound (widen it, or the design wants more there): {}",
                            flagged.join("; ")
                        ),
                    );
                }
            }
            let share = |e: &opspace::optimize::Evaluation| {
                e.objective_summary
                    .clamped_cost_share
                    .map_or_else(|| "–".to_owned(), |v| format!("{:.0} %", 100.0 * v))
            };
            ui.label(format!(
                "The κ clamp (a joint saturated at speed) makes {} -> {} of eq. 27's cost ({}² {} \
                 grid). Starts: {}.",
                share(&r.before),
                share(&r.after),
                r.resolution,
                r.objective_space.name(),
                starts_in_words(&r.starts)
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

    /// The trade-off: its budgets, the Sweep button, and the curve (click a point to load
    /// that design).
    pub fn sweep_ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Vec<Edit> {
        let mut edits = Vec::new();
        let s = &mut self.settings;
        ui.horizontal_wrapped(|ui| {
            let from = ui.label("Σ peak torque from (N·m)");
            ui.add(egui::DragValue::new(&mut s.sweep_range[0]).range(1.0..=10_000.0))
                .labelled_by(from.id);
            let to = ui.label("to");
            ui.add(egui::DragValue::new(&mut s.sweep_range[1]).range(1.0..=10_000.0))
                .labelled_by(to.id);
            let count = ui.label("budgets");
            ui.add(egui::DragValue::new(&mut s.sweep_count).range(2..=40))
                .labelled_by(count.id);
        });
        let points = self.sweep_points();
        let (start, picked) = sweep_run_ui(ui, &mut self.sweep, &points, "", &mut None);
        if let (true, Some(design)) = (start, session.planar()) {
            self.start_sweep(design, session.planar_reference());
        }
        if let Some(i) = picked {
            edits.extend(self.pick_sweep_point(i));
        }
        edits
    }
}

/// The torque–acceleration trade-off plot, for every arm: ā0 and āv of each budget's best
/// design (`points`: Σ Γ̄0, ā0, āv) against Σ Γ̄0, with `marks` (the start, the reference)
/// as diamonds; the point a click picked, if one did (the nearest, within 12 points).
pub(crate) fn tradeoff_ui(
    ui: &mut egui::Ui,
    id: u64,
    points: &[[f64; 3]],
    marks: &[Mark],
) -> Option<usize> {
    let series = |k: usize| -> Vec<[f64; 2]> { points.iter().map(|p| [p[0], p[k]]).collect() };
    // A plot of its own per sweep: a new sweep is framed anew, whatever the last view.
    let response = Plot::new(("trade-off", id))
        .grid_spacing(GRID_SPACING)
        .height(180.0)
        .x_axis_label("Σ peak torque (N·m)")
        .y_axis_label("ā0, āv (m/s²)")
        .legend(egui_plot::Legend::default())
        .show(ui, |plot| {
            for (k, name, colour) in [
                (1, "ā0", egui::Color32::from_rgb(70, 130, 220)),
                (2, "āv", egui::Color32::from_rgb(235, 140, 40)),
            ] {
                plot.line(Line::new(name, PlotPoints::from(series(k))).color(colour));
                plot.points(
                    egui_plot::Points::new(name, PlotPoints::from(series(k)))
                        .radius(3.0)
                        .color(colour),
                );
            }
            for m in marks {
                plot.points(
                    egui_plot::Points::new(
                        m.name.clone(),
                        PlotPoints::from(vec![
                            [m.sum_peak_torque, m.averages[0]],
                            [m.sum_peak_torque, m.averages[1]],
                        ]),
                    )
                    .shape(egui_plot::MarkerShape::Diamond)
                    .radius(5.0),
                );
            }
            plot.pointer_coordinate()
        });
    if response.response.clicked() {
        // The nearest point of either curve, in screen units.
        if let Some(at) = response.inner {
            let t = &response.transform;
            let here = t.position_from_point(&at);
            let nearest = points
                .iter()
                .enumerate()
                .flat_map(|(i, p)| [(i, [p[0], p[1]]), (i, [p[0], p[2]])])
                .map(|(i, p)| {
                    let q = t.position_from_point(&egui_plot::PlotPoint::new(p[0], p[1]));
                    (i, (q - here).length())
                })
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((i, _)) = nearest.filter(|(_, d)| *d < 12.0) {
                return Some(i);
            }
        }
    }
    None
}

/// Below a sweep's budgets, for every arm: Sweep (or Stop sweep, where `button` records
/// the button for the browser test), why the settings were refused, the progress (`note`
/// after the count), the curve ([`tradeoff_ui`]) and the last point; whether Sweep was
/// clicked, and the point a click picked.
pub(crate) fn sweep_run_ui<S: Study>(
    ui: &mut egui::Ui,
    run: &mut Option<SweepRun<S>>,
    points: &[[f64; 3]],
    note: &str,
    button: &mut Option<egui::Pos2>,
) -> (bool, Option<usize>) {
    let sweeping = run.as_ref().is_some_and(|r| !r.done);
    let mut start = false;
    ui.horizontal(|ui| {
        if !sweeping {
            let sweep = ui.button("Sweep");
            *button = Some(sweep.rect.center());
            start = sweep.clicked();
        }
        if sweeping && ui.button("Stop sweep").clicked() {
            if let Some(r) = run.as_mut() {
                r.done = true;
            }
        }
    });
    let Some(run) = run.as_ref() else {
        return (start, None);
    };
    if let Some(e) = &run.error {
        ui.colored_label(ERROR_COLOUR, format!("Error: {e}"));
    }
    let total = run.budgets();
    if total > 0 {
        ui.add(
            egui::ProgressBar::new(points.len() as f32 / total as f32)
                .text(format!("{} of {total} budgets{note}", points.len())),
        );
    }
    let picked = tradeoff_ui(ui, run.id(), points, &run.marks);
    if let Some(last) = points.last() {
        ui.label(format!(
            "last: Σ {} N·m, ā0 {} m/s², āv {} m/s² (diamonds: the start and the reference); click \
             a point to load its design",
            fmt(last[0]),
            fmt(last[1]),
            fmt(last[2])
        ));
    }
    (start, picked)
}

/// Whether `x` sits on `bound` (to 1e-6 relative).
fn near_bound(x: f64, bound: f64) -> bool {
    (x - bound).abs() <= 1e-6 * bound.abs().max(1.0)
}

/// A parameter at one end of `[lo, hi]` in words, for every arm's report: "link 2 length
/// at its upper bound, 0.6 m", "joint 3 length scale at its lower bound, × 0.8".
pub(crate) fn at_bound(
    part: &str,
    what: &str,
    x: f64,
    [lo, hi]: [f64; 2],
    before: &str,
    unit: &str,
) -> Option<String> {
    let (end, bound) = if near_bound(x, lo) {
        ("lower", lo)
    } else if near_bound(x, hi) {
        ("upper", hi)
    } else {
        return None;
    };
    Some(format!(
        "{part} {what} at its {end} bound, {before}{bound}{unit}"
    ))
}

/// The free parameters of a planar result that end at a bound, in words ("link 2 length
/// at its upper bound, 0.6 m"), and the torque budget where it is all used.
#[must_use]
pub(crate) fn planar_at_bounds(design: &Design, c: &Constraints) -> Vec<String> {
    let mut out = Vec::new();
    for (i, l) in design.links.iter().enumerate() {
        let link = format!("link {}", i + 1);
        if c.free_lengths {
            out.extend(at_bound(
                &link,
                "length",
                l.length,
                c.length_bounds,
                "",
                " m",
            ));
        }
        if c.free_com && l.length > 0.0 {
            let offset = l.com[0] / l.length;
            let unit = " of its length";
            out.extend(at_bound(
                &link,
                "centre of mass",
                offset,
                c.com_bounds,
                "",
                unit,
            ));
        }
        if c.free_torques {
            let torque = l.actuator.peak_torque;
            out.extend(at_bound(
                &link,
                "peak torque",
                torque,
                c.torque_bounds,
                "",
                " N·m",
            ));
        }
    }
    if let Some(b) = c.torque_budget.filter(|_| c.free_torques) {
        if near_bound(design.sum_peak_torque(), b) {
            out.push(format!("the torque budget is all used, {b} N·m"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_planar_result_names_its_parameters_at_a_bound_by_link_from_one() {
        let mut d = opspace::preset("khatib-burdick-1986-initial").unwrap();
        let c = Constraints {
            torque_budget: Some(742.0),
            ..Constraints::paper(&d).unwrap()
        };
        d.links[0].length = c.length_bounds[1];
        d.links[1].length = c.length_bounds[0];
        d.links[0].actuator.peak_torque = 742.0 - d.links[1].actuator.peak_torque;
        let flagged = planar_at_bounds(&d, &c);
        assert!(
            flagged
                .iter()
                .any(|f| f.starts_with("link 1 length at its upper bound")),
            "{flagged:?}"
        );
        assert!(
            flagged
                .iter()
                .any(|f| f.starts_with("link 2 length at its lower bound")),
            "{flagged:?}"
        );
        assert!(
            flagged
                .iter()
                .any(|f| f.starts_with("the torque budget is all used")),
            "{flagged:?}"
        );
        let mid = 0.5 * (c.length_bounds[0] + c.length_bounds[1]);
        d.links[0].length = mid;
        assert!(!planar_at_bounds(&d, &c)
            .iter()
            .any(|f| f.starts_with("link 1 length")));
    }
}
