//! The optimize panel of every arm: a design study ([`Panelled`]: the paper's section 6
//! for a planar arm, [`crate::panels::scaling`] for a robot) run a step at a time within a
//! per-frame budget, the views following its best design (twice a second); its progress in per cent with
//! the time left and its objective plot; Pause, Resume, Cancel; the report (each start, the
//! parameters that end at a bound); Apply or Discard. A reference the user pinned stays
//! pinned; without one the start is pinned when the run ends, so that every view compares.
//! Below it the torque–acceleration trade-off of the same study.

use egui_plot::{Line, Plot, PlotPoints};
use opspace::model::AnyDesign;
use opspace::optimize::{
    budgets, Constraints, Objective, OptimizeOptions, Optimizer, Report, StructureModel,
};
use opspace::optimize::{BudgetSweep, Study};
use opspace::{Design, DesignError, Space};
use web_time::Instant;

use crate::draw::palette::ERROR as ERROR_COLOUR;
use crate::draw::{fmt, GRID_SPACING};
use crate::session::{Edit, Session};

/// Time per frame the optimizer may take (s): the UI stays live, on wasm too.
const STEP_BUDGET: f64 = 0.008;

/// The report grid of the paper's study in the panel (cells per axis).
const REPORT_RESOLUTION: usize = 128;

/// A study the optimize panel runs: the core's [`Study`], and what the panel needs beyond
/// it: the settings a designer sets and how they read as the study's constraints and
/// options, the trade-off's budgets, and what its report says beyond every report's
/// [`opspace::optimize::Outcome`].
pub trait Panelled: Study
where
    Self::Design: Into<AnyDesign>,
{
    /// The settings a designer sets.
    type Settings: Default;
    /// The study's form of `design`, if it takes that arm.
    fn design_of(design: &AnyDesign) -> Option<&Self::Design>;
    /// The settings' fields: the objective, what is free, the budget, the starts.
    fn settings_ui(ui: &mut egui::Ui, s: &mut Self::Settings, session: &Session);
    /// The study's constraints for `start`.
    ///
    /// # Errors
    /// Settings the study refuses for `start`.
    fn constraints(
        s: &Self::Settings,
        start: &Self::Design,
    ) -> Result<Self::Constraints, DesignError>;
    /// The study's options.
    fn options(s: &Self::Settings) -> Self::Options;
    /// The trade-off's fields (its budgets' range and count).
    fn sweep_settings_ui(ui: &mut egui::Ui, s: &mut Self::Settings, session: &Session);
    /// The trade-off's budgets from `start` (N·m).
    ///
    /// # Errors
    /// A range or count the core refuses.
    fn budgets(s: &Self::Settings, start: &Self::Design) -> Result<Vec<f64>, DesignError>;
    /// `design` as a mark beside the trade-off curve.
    fn mark(design: &Self::Design, options: &Self::Options) -> Option<Mark>;
    /// The objective as the plot's axis names it.
    fn objective_label(s: &Self::Settings) -> &'static str;
    /// What the report says beyond every report's outcome, and the parameters that end at
    /// a bound, in words.
    fn report_words(r: &Self::Report, c: &Self::Constraints) -> (String, Vec<String>);
    /// What the sweep's progress line adds after its count.
    const SWEEP_NOTE: &'static str = "";
}

/// A run in progress or finished.
struct Run<S: Panelled>
where
    S::Design: Into<AnyDesign>,
{
    optimizer: Option<S>,
    start: S::Design,
    /// What the run bounds (`None` where the settings were refused).
    constraints: Option<S::Constraints>,
    /// The reference pinned before the run, restored by Discard.
    prior_reference: Option<AnyDesign>,
    paused: bool,
    report: Option<S::Report>,
    error: Option<DesignError>,
    /// The objective's name when it started.
    objective: &'static str,
    /// When it started, for the time left.
    started: Instant,
    /// The slowest update (ms) while it ran.
    worst_ui_ms: f32,
    /// When the views were last given the best design (they follow it at most every
    /// [`SHOW_EVERY`] seconds: each new design restarts the summary and the heatmap).
    shown_at: Option<Instant>,
}

/// How often the views follow a run's best design (s).
const SHOW_EVERY: f64 = 0.5;

impl<S: Panelled> Run<S>
where
    S::Design: Into<AnyDesign>,
{
    fn stepping(&self) -> bool {
        self.optimizer.is_some() && !self.paused
    }
}

/// Where the optimize panel's buttons were drawn last (points), for the browser test.
#[derive(Debug, Clone, Copy, Default)]
pub struct OptimizeButtons {
    /// Optimize (Run).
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
    /// See `steps` (the name the planar test reads).
    pub iterations: usize,
    /// ā0 of the result (m/s²).
    pub mean_iso_accel_zero_after: Option<f64>,
    /// The slowest update while it ran (ms).
    pub worst_ui_ms: f32,
    /// The sweep's budgets done so far.
    pub sweep_points: usize,
    /// The sweep is stepping.
    pub sweeping: bool,
    /// Where the buttons are (points): Optimize, Apply, Sweep and the trade-off's header.
    pub buttons: [Option<[f32; 2]>; 4],
}

/// The optimize panel of one study: its settings, the run and the trade-off sweep.
pub struct StudyPanel<S: Panelled>
where
    S::Design: Into<AnyDesign>,
{
    /// What the designer set.
    pub settings: S::Settings,
    run: Option<Run<S>>,
    sweep: Option<SweepRun<S>>,
    /// Where its buttons were drawn last (points).
    pub buttons: OptimizeButtons,
}

impl<S: Panelled> Default for StudyPanel<S>
where
    S::Design: Into<AnyDesign>,
{
    fn default() -> Self {
        Self {
            settings: S::Settings::default(),
            run: None,
            sweep: None,
            buttons: OptimizeButtons::default(),
        }
    }
}

impl<S: Panelled> StudyPanel<S>
where
    S::Design: Into<AnyDesign> + Clone,
{
    /// A run is stepping (not paused) or a sweep is: the views show a new design each
    /// frame.
    #[must_use]
    pub fn is_stepping(&self) -> bool {
        self.run.as_ref().is_some_and(Run::stepping) || self.is_sweeping()
    }

    /// A run exists that has not ended (running or paused).
    #[must_use]
    pub fn is_running(&self) -> bool {
        self.run.as_ref().is_some_and(|r| r.optimizer.is_some())
    }

    /// A trade-off sweep is stepping.
    #[must_use]
    pub fn is_sweeping(&self) -> bool {
        self.sweep.as_ref().is_some_and(|s| !s.done)
    }

    /// Drops the run and the sweep (another arm is shown), keeping the settings.
    pub fn stop(&mut self) {
        self.run = None;
        self.sweep = None;
    }

    /// Starts a run from `start` with the panel's settings.
    pub fn start(&mut self, start: &S::Design) {
        let result = S::constraints(&self.settings, start)
            .and_then(|c| S::prepare(start, &c, &S::options(&self.settings)).map(|o| (o, c)));
        let (optimizer, constraints, error) = match result {
            Ok((o, c)) => (Some(o), Some(c), None),
            Err(e) => (None, None, Some(e)),
        };
        self.run = Some(Run {
            optimizer,
            start: start.clone(),
            constraints,
            prior_reference: None,
            paused: false,
            report: None,
            error,
            objective: S::objective_label(&self.settings),
            started: Instant::now(),
            worst_ui_ms: 0.0,
            shown_at: None,
        });
    }

    /// Starts a run from the design `session` shows, if the study takes that arm.
    pub fn start_from(&mut self, session: &Session) {
        if let Some(design) = S::design_of(session.design()) {
            self.start(design);
        }
    }

    /// Starts the trade-off sweep from the design `session` shows, with its pinned
    /// reference beside the curve, if the study takes that arm.
    pub fn start_sweep_from(&mut self, session: &Session) {
        if let Some(design) = S::design_of(session.design()) {
            let reference = session.reference().and_then(|r| S::design_of(r.design()));
            self.start_sweep(design, reference);
        }
    }

    /// Starts the trade-off sweep from `start` (each budget its own study), with
    /// `reference` placed beside the curve.
    pub fn start_sweep(&mut self, start: &S::Design, reference: Option<&S::Design>) {
        let options = S::options(&self.settings);
        let result = S::constraints(&self.settings, start).and_then(|c| {
            let b = S::budgets(&self.settings, start)?;
            BudgetSweep::new(start, &c, &options, &b)
        });
        let marks = std::iter::once(start)
            .chain(reference)
            .filter_map(|d| S::mark(d, &options))
            .collect();
        self.sweep = Some(SweepRun::new(result, marks));
    }

    /// Steps the run and the sweep within [`STEP_BUDGET`] each (or to the end with
    /// `to_end`); returns what to show: the best design so far (not an undo step), and at
    /// the end the start pinned beside the result unless the user pinned a reference.
    pub fn drive(&mut self, session: &Session, to_end: bool) -> Vec<Edit> {
        if let Some(sweep) = self.sweep.as_mut() {
            sweep.drive(to_end);
        }
        let Some(run) = self.run.as_mut().filter(|r| r.stepping()) else {
            return Vec::new();
        };
        let Some(opt) = run.optimizer.as_mut() else {
            return Vec::new();
        };
        let t0 = Instant::now();
        let mut more = true;
        while more && (to_end || t0.elapsed().as_secs_f64() < STEP_BUDGET) {
            match opt.advance() {
                Ok(m) => more = m,
                Err(e) => {
                    run.error = Some(e);
                    run.optimizer = None;
                    return Vec::new();
                }
            }
        }
        let due = run
            .shown_at
            .is_none_or(|t| t.elapsed().as_secs_f64() >= SHOW_EVERY);
        let best = (due || !more).then(|| opt.best());
        let mut edits = Vec::new();
        if !more {
            if let Some(opt) = run.optimizer.take() {
                match opt.conclude() {
                    Ok(r) => {
                        run.report = Some(r);
                        run.prior_reference = session.reference().map(|r| r.design().clone());
                        if run.prior_reference.is_none() {
                            edits.push(Edit::pin(run.start.clone()));
                        }
                    }
                    Err(e) => run.error = Some(e),
                }
            }
        }
        let shown = match &run.report {
            Some(r) => Some(S::outcome(r).design.clone()),
            None => best,
        };
        if let Some(d) = shown {
            run.shown_at = Some(Instant::now());
            edits.push(Edit::show(d));
        }
        edits
    }

    /// Keeps the result (undo returns to the start). The user's pinned reference stays;
    /// without one, the start is pinned for comparison.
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
            Edit::replace(S::outcome(&report).design.clone()),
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

    /// The finished run's report.
    #[must_use]
    pub fn report(&self) -> Option<&S::Report> {
        self.run.as_ref()?.report.as_ref()
    }

    /// Records an update's time (ms) while the run goes on.
    pub fn record_update_ms(&mut self, ms: f32) {
        if let Some(run) = self.run.as_mut().filter(|r| r.optimizer.is_some()) {
            run.worst_ui_ms = run.worst_ui_ms.max(ms);
        }
    }

    /// The sweep's points so far: (Σ Γ̄0, ā0, āv) of each budget's best design.
    #[must_use]
    pub fn sweep_points(&self) -> Vec<[f64; 3]> {
        self.sweep.as_ref().map_or_else(Vec::new, |s| {
            s.points().iter().map(|r| S::outcome(r).point).collect()
        })
    }

    /// Loads the sweep's point `k` (an undo step).
    #[must_use]
    pub fn pick_sweep_point(&self, k: usize) -> Option<Edit> {
        let r = self.sweep.as_ref()?.points().get(k)?;
        Some(Edit::replace(S::outcome(r).design.clone()))
    }

    /// The run and the sweep as the snapshot reports them.
    #[must_use]
    pub fn snapshot(&self) -> OptimizeSnapshot {
        let run = self.run.as_ref();
        let at = |p: Option<egui::Pos2>| p.map(|p| [p.x, p.y]);
        let steps = run.map_or(0, |r| match (&r.report, &r.optimizer) {
            (Some(rep), _) => S::outcome(rep).steps,
            (None, Some(o)) => o.history().len(),
            (None, None) => 0,
        });
        OptimizeSnapshot {
            running: self.is_running(),
            done: run.is_some_and(|r| r.report.is_some()),
            error: run
                .and_then(|r| r.error.as_ref())
                .map(DesignError::to_string),
            steps,
            iterations: steps,
            mean_iso_accel_zero_after: run
                .and_then(|r| r.report.as_ref())
                .map(|rep| S::outcome(rep).point[1]),
            worst_ui_ms: run.map_or(0.0, |r| r.worst_ui_ms),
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

    /// Draws the panel; returns what its buttons ask of the session.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Vec<Edit> {
        let mut edits = Vec::new();
        S::settings_ui(ui, &mut self.settings, session);
        let running = self.is_running();
        let mut start = false;
        ui.horizontal(|ui| {
            if running {
                self.buttons.optimize = None;
                let paused = self.run.as_ref().is_some_and(|r| r.paused);
                if ui.button(if paused { "Resume" } else { "Pause" }).clicked() {
                    if let Some(r) = self.run.as_mut() {
                        r.paused = !r.paused;
                    }
                }
                if ui.button("Cancel").clicked() {
                    edits.extend(self.discard());
                }
            } else {
                let run = ui.button("Optimize");
                // Where it is, for scripted tests that click it (the browser test).
                self.buttons.optimize = Some(run.rect.center());
                start = run.clicked();
            }
        });
        if start {
            self.start_from(session);
        }
        self.buttons.apply = None;
        let Some(run) = &self.run else { return edits };
        if let Some(e) = &run.error {
            ui.colored_label(ERROR_COLOUR, format!("Error: {e}"));
        }
        let (progress, history): (f64, &[f64]) = match (&run.optimizer, &run.report) {
            (Some(o), _) => (o.progress(), o.history()),
            (None, Some(r)) => (1.0, S::outcome(r).history),
            _ => (0.0, &[]),
        };
        let elapsed = run.started.elapsed().as_secs_f64();
        let words = progress_in_words(progress, elapsed, run.optimizer.is_some());
        // The progress moves when the search's step halves, which can take a while: the
        // steps so far show that it is working.
        let text = format!("{words}; {} steps so far", history.len());
        ui.add(egui::ProgressBar::new(progress as f32).text(text));
        let pts: Vec<[f64; 2]> = history
            .iter()
            .enumerate()
            .map(|(i, v)| [i as f64, *v])
            .collect();
        Plot::new("cost")
            .grid_spacing(GRID_SPACING)
            .height(120.0)
            .x_axis_label("step")
            .y_axis_label(run.objective)
            .show(ui, |plot| {
                plot.line(Line::new("objective", PlotPoints::from(pts)));
            });
        let Some(r) = &run.report else { return edits };
        let (words, at_bounds) = run
            .constraints
            .as_ref()
            .map_or_else(Default::default, |c| S::report_words(r, c));
        ui.label(words);
        let starts = S::outcome(r).starts;
        if starts.len() > 1 {
            ui.label(format!("Starts: {}.", starts_in_words(starts)));
        }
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
        ui.horizontal(|ui| {
            let button = ui.button("Apply");
            self.buttons.apply = Some(button.rect.center());
            apply = button.clicked();
            discard = ui.button("Discard").clicked();
        });
        if apply {
            edits.extend(self.apply());
        } else if discard {
            edits.extend(self.discard());
        }
        edits
    }

    /// The trade-off: its budgets, the Sweep button, and the curve (click a point to load
    /// that design, one undo step).
    pub fn sweep_ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Vec<Edit> {
        S::sweep_settings_ui(ui, &mut self.settings, session);
        let points = self.sweep_points();
        let (start, picked) = sweep_run_ui(
            ui,
            &mut self.sweep,
            &points,
            S::SWEEP_NOTE,
            &mut self.buttons.sweep,
        );
        if start {
            self.start_sweep_from(session);
        }
        picked
            .and_then(|k| self.pick_sweep_point(k))
            .into_iter()
            .collect()
    }
}

/// The optimize panel of every arm: the paper's study for a planar arm, the scaling study
/// for a robot, or, for either, the drive study (motors and gears under a mass budget);
/// the one chosen for the arm shown is drawn and driven.
#[derive(Default)]
pub struct OptimizePanel {
    /// Which study the panel shows.
    pub study: StudyKind,
    /// The paper's study (section 6) of a planar arm.
    pub paper: StudyPanel<Optimizer>,
    /// The scaling study of a robot's torques and lengths.
    pub scaling: StudyPanel<opspace::optimize::scaling::ScalingOptimizer>,
    /// The drive study of any arm.
    pub drives: StudyPanel<opspace::optimize::drives::DriveOptimizer>,
}

/// The studies of the optimize panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StudyKind {
    /// Sizes and torques under a torque budget: the paper's study of a planar arm, the
    /// scaling study of a robot.
    #[default]
    Torques,
    /// Motors and gear ratios from the catalogue under a mass budget.
    Drives,
}

/// Calls `method` on the study panel of the arm `session` shows: the one place that says
/// which study an arm takes.
macro_rules! of_arm {
    ($panel:expr, $session:expr, $method:ident($($arg:expr),*)) => {
        if $panel.study == StudyKind::Drives {
            $panel.drives.$method($($arg),*)
        } else if $session.planar().is_some() {
            $panel.paper.$method($($arg),*)
        } else {
            $panel.scaling.$method($($arg),*)
        }
    };
}

impl OptimizePanel {
    /// Steps the run and the sweep of the arm's study; returns what to show.
    pub fn drive(&mut self, session: &Session, to_end: bool) -> Vec<Edit> {
        of_arm!(self, session, drive(session, to_end))
    }

    /// Starts a run of the arm's study from the design shown, as Optimize does.
    pub fn start(&mut self, session: &Session) {
        of_arm!(self, session, start_from(session));
    }

    /// Starts the arm's trade-off sweep from the design shown, as Sweep does.
    pub fn start_sweep(&mut self, session: &Session) {
        of_arm!(self, session, start_sweep_from(session));
    }

    /// Keeps the arm's finished run (see [`StudyPanel::apply`]).
    pub fn apply(&mut self, session: &Session) -> Vec<Edit> {
        of_arm!(self, session, apply())
    }

    /// The arm's sweep points so far (see [`StudyPanel::sweep_points`]).
    #[must_use]
    pub fn sweep_points(&self, session: &Session) -> Vec<[f64; 3]> {
        of_arm!(self, session, sweep_points())
    }

    /// The arm's sweep point `k` as an edit (see [`StudyPanel::pick_sweep_point`]).
    #[must_use]
    pub fn pick_sweep_point(&self, session: &Session, k: usize) -> Option<Edit> {
        of_arm!(self, session, pick_sweep_point(k))
    }

    /// A run or a sweep of the arm's study shows a new design each frame.
    #[must_use]
    pub fn is_stepping(&self) -> bool {
        self.paper.is_stepping() || self.scaling.is_stepping() || self.drives.is_stepping()
    }

    /// The study panel of the arm shown, drawn: the run, then (under `tradeoff`'s header)
    /// the sweep.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Vec<Edit> {
        let mut edits = Vec::new();
        ui.horizontal(|ui| {
            // The planar study's heading shares the study's row: the panel keeps its
            // height at 1440 × 900.
            if session.planar().is_some() && self.study == StudyKind::Torques {
                ui.heading("Optimize (section 6)")
                    .on_hover_text("the paper's design study, sections 5 and 6");
            }
            ui.label("study");
            ui.selectable_value(&mut self.study, StudyKind::Torques, "sizes and torques")
                .on_hover_text("link sizes and peak torques under a torque budget");
            ui.selectable_value(&mut self.study, StudyKind::Drives, "motors and gears")
                .on_hover_text(
                    "a motor and a gear ratio per joint from the catalogue (and a planar \
                     arm's link lengths) under a mass budget",
                );
        });
        if self.study == StudyKind::Torques {
            if let Some(i) = session.design().first_drive() {
                ui.label(format!(
                    "Joint {}'s actuator is a motor and a gear: this study scales peak torques \
                     and refuses it. \"motors and gears\" chooses drives.",
                    i + 1
                ));
            }
        }
        let tradeoff = "Torque–acceleration trade-off";
        if self.study == StudyKind::Drives {
            let p = &mut self.drives;
            egui::CollapsingHeader::new("Choose motors and gears")
                .default_open(true)
                .show(ui, |ui| edits.extend(p.ui(ui, session)));
            let header = egui::CollapsingHeader::new("Mass–acceleration trade-off")
                .default_open(false)
                .show(ui, |ui| edits.extend(p.sweep_ui(ui, session)));
            p.buttons.tradeoff = Some(header.header_response.rect.center());
        } else if session.planar().is_some() {
            edits.extend(self.paper.ui(ui, session));
            ui.separator();
            ui.heading(tradeoff);
            edits.extend(self.paper.sweep_ui(ui, session));
        } else {
            let p = &mut self.scaling;
            egui::CollapsingHeader::new("Optimize actuators and lengths")
                .default_open(true)
                .show(ui, |ui| edits.extend(p.ui(ui, session)));
            let header = egui::CollapsingHeader::new(tradeoff)
                .default_open(false)
                .show(ui, |ui| edits.extend(p.sweep_ui(ui, session)));
            p.buttons.tradeoff = Some(header.header_response.rect.center());
        }
        edits
    }

    /// The run and the sweep of the arm's study, as the snapshot reports them.
    #[must_use]
    pub fn snapshot(&self, session: &Session) -> OptimizeSnapshot {
        of_arm!(self, session, snapshot())
    }

    /// Records an update's time (ms) while a run goes on.
    pub fn record_update_ms(&mut self, ms: f32) {
        self.paper.record_update_ms(ms);
        self.scaling.record_update_ms(ms);
        self.drives.record_update_ms(ms);
    }
}

/// The paper's study: what the designer sets.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperSettings {
    /// Minimise the paper's global cost (eq. 27) rather than −(ā0 + āv).
    pub objective_paper_cost: bool,
    /// Eq. 35's mass model literally, not the fitted one.
    pub eq35: bool,
    /// Σ Γ̄0 ≤ this (N·m).
    pub budget: Option<f64>,
    /// What is free.
    pub free_lengths: bool,
    /// See `free_lengths`.
    pub free_com: bool,
    /// See `free_lengths`.
    pub free_torques: bool,
    /// See `free_lengths`.
    pub free_masses: bool,
    /// See `free_lengths`.
    pub free_inertias: bool,
    /// The trade-off's budgets: from, to (N·m) and how many.
    pub sweep_range: [f64; 2],
    /// See `sweep_range`.
    pub sweep_count: usize,
}

impl Default for PaperSettings {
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

impl Panelled for Optimizer {
    type Settings = PaperSettings;

    fn design_of(design: &AnyDesign) -> Option<&Design> {
        design.planar()
    }

    fn settings_ui(ui: &mut egui::Ui, s: &mut PaperSettings, _: &Session) {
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
    }

    fn constraints(s: &PaperSettings, start: &Design) -> Result<Constraints, DesignError> {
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

    fn options(s: &PaperSettings) -> OptimizeOptions {
        OptimizeOptions {
            report_resolution: REPORT_RESOLUTION,
            ..OptimizeOptions::for_objective(if s.objective_paper_cost {
                Objective::PaperCost
            } else {
                Objective::default_iso_accel()
            })
        }
    }

    fn sweep_settings_ui(ui: &mut egui::Ui, s: &mut PaperSettings, _: &Session) {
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
    }

    fn budgets(s: &PaperSettings, _: &Design) -> Result<Vec<f64>, DesignError> {
        budgets(s.sweep_range[0], s.sweep_range[1], s.sweep_count)
    }

    fn mark(design: &Design, _: &OptimizeOptions) -> Option<Mark> {
        let arm = opspace::Arm::try_new(design).ok()?;
        let s = opspace::summary(&arm, Space::default_for(&arm), [REPORT_RESOLUTION; 2]).ok()?;
        Some(Mark {
            name: design.name.clone(),
            budget_value: design.sum_peak_torque(),
            averages: [s.mean_iso_accel_zero, s.mean_iso_accel_max_speed],
        })
    }

    fn objective_label(s: &PaperSettings) -> &'static str {
        if s.objective_paper_cost {
            "global cost (s²/m)"
        } else {
            "−(ā0 + āv) (m/s²)"
        }
    }

    fn report_words(r: &Report, c: &Constraints) -> (String, Vec<String>) {
        let share = |e: &opspace::optimize::Evaluation| {
            e.objective_summary
                .clamped_cost_share
                .map_or_else(|| "–".to_owned(), |v| format!("{:.0} %", 100.0 * v))
        };
        let words = format!(
            "{} steps: ā0 {} -> {} m/s², āv {} -> {} m/s², Σ torque {} N·m, {} ({}² {} grid, \
             as the summary). The κ clamp (a joint saturated at speed) makes {} -> {} of eq. \
             27's cost ({}² {} grid).",
            r.iterations,
            fmt(r.before.summary.mean_iso_accel_zero),
            fmt(r.after.summary.mean_iso_accel_zero),
            fmt(r.before.summary.mean_iso_accel_max_speed),
            fmt(r.after.summary.mean_iso_accel_max_speed),
            fmt(r.design.sum_peak_torque()),
            constraints_in_words(r.constraint_violation),
            r.resolution,
            r.space.name(),
            share(&r.before),
            share(&r.after),
            r.resolution,
            r.objective_space.name(),
        );
        (words, planar_at_bounds(&r.design, c))
    }
}

/// A design placed beside the trade-off curve: its name, Σ Γ̄0 (N·m), ā0 and āv (m/s²).
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// The design's name.
    pub name: String,
    /// Its value of the budget's quantity (Σ Γ̄0 in N·m, or Σ drive mass in kg).
    pub budget_value: f64,
    /// Its ā0 and āv (m/s²).
    pub averages: [f64; 2],
}

/// A torque–acceleration trade-off in progress or finished, of any study (the planar
/// one, or a spatial arm's).
pub(crate) struct SweepRun<S: Study> {
    /// `None` where the settings were refused (the error says why).
    pub(crate) sweep: Option<BudgetSweep<S>>,
    pub(crate) done: bool,
    pub(crate) error: Option<DesignError>,
    /// The start and the pinned reference, beside the curve.
    pub(crate) marks: Vec<Mark>,
}

impl<S: Study> SweepRun<S> {
    /// A sweep as the settings gave it (or why they were refused), with its marks.
    pub(crate) fn new(sweep: Result<BudgetSweep<S>, DesignError>, marks: Vec<Mark>) -> Self {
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
                    self.error = Some(e);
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

/// The torque–acceleration trade-off plot, for every arm: ā0 and āv of each budget's best
/// design (`points`: Σ Γ̄0, ā0, āv) against Σ Γ̄0, with `marks` (the start, the reference)
/// as diamonds; the point a click picked, if one did (the nearest, within 12 points).
pub(crate) fn tradeoff_ui(
    ui: &mut egui::Ui,
    id: u64,
    points: &[[f64; 3]],
    marks: &[Mark],
    x_label: &str,
) -> Option<usize> {
    let series = |k: usize| -> Vec<[f64; 2]> { points.iter().map(|p| [p[0], p[k]]).collect() };
    // A plot of its own per sweep: a new sweep is framed anew, whatever the last view.
    let response = Plot::new(("trade-off", id))
        .grid_spacing(GRID_SPACING)
        .height(180.0)
        .x_axis_label(x_label)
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
                            [m.budget_value, m.averages[0]],
                            [m.budget_value, m.averages[1]],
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
    let picked = tradeoff_ui(ui, run.id(), points, &run.marks, S::BUDGET_AXIS);
    if let Some(last) = points.last() {
        ui.label(format!(
            "last: Σ {} {}, ā0 {} m/s², āv {} m/s² (diamonds: the start and the reference); click \
             a point to load its design",
            fmt(last[0]),
            S::BUDGET_UNIT,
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

/// A study's run in words, for the reports of the joint-box studies: "58 steps: ā0 4.1 ->
/// 5.3 m/s², āv 2.0 -> 2.6 m/s² (4096 samples of the joint box)".
pub(crate) fn run_words(
    steps: usize,
    before: &opspace::workspace::sampling::BoxSummary,
    after: &opspace::workspace::sampling::BoxSummary,
) -> String {
    format!(
        "{steps} steps: ā0 {} -> {} m/s², āv {} -> {} m/s² ({} samples of the joint box)",
        fmt(before.mean_iso_accel_zero),
        fmt(after.mean_iso_accel_zero),
        fmt(before.mean_iso_accel_max_speed),
        fmt(after.mean_iso_accel_max_speed),
        after.samples,
    )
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
