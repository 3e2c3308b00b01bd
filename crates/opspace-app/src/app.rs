//! The explorer: design panel, arm view, workspace view, heatmaps, summary, file and
//! optimizer panels. All numbers come from the `opspace` core.

mod design_panel;
mod draw;
mod side_panels;
mod views;

use draw::{
    colormap, colour_ramp, fmt, pct, planar, plot_circle, plot_outline, Outline, GRID_SPACING,
};

use std::collections::VecDeque;

use egui::{Color32, ColorImage, Stroke, TextureHandle, TextureOptions};
use egui_plot::{Line, LineStyle, Plot, PlotImage, PlotPoint, PlotPoints, Points, Polygon};
use opspace::kinematics::{forward, inverse_two_link, jacobian, Elbow};
use opspace::optimize::{
    Constraints, Objective, OptimizeOptions, Optimizer, Report, StructureModel,
};
use opspace::workspace::map_into;
use opspace::{
    analyze, preset, summary, Analysis, Arm, Design, Map, MapRequest, Space, Summary, PRESET_NAMES,
};
use serde::{Deserialize, Serialize};
use web_time::Instant;

/// What a heatmap shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Metric {
    /// r0 (m/s²).
    IsoAccelZero,
    /// rv (m/s²).
    IsoAccelMaxSpeed,
    /// |E0| (m/s²).
    NormEZero,
    /// κ(E0).
    CondEZero,
    /// C(q, η) (s²/m).
    LocalCost,
}

impl Metric {
    const ALL: [Self; 5] = [
        Self::IsoAccelZero,
        Self::IsoAccelMaxSpeed,
        Self::NormEZero,
        Self::CondEZero,
        Self::LocalCost,
    ];

    fn label(self) -> &'static str {
        match self {
            Self::IsoAccelZero => "r0 (m/s²)",
            Self::IsoAccelMaxSpeed => "rv (m/s²)",
            Self::NormEZero => "|E0| (m/s²)",
            Self::CondEZero => "κ(E0)",
            Self::LocalCost => "local cost C (s²/m)",
        }
    }

    fn of(self, s: &opspace::Sample) -> f64 {
        match self {
            Self::IsoAccelZero => s.iso_accel_zero,
            Self::IsoAccelMaxSpeed => s.iso_accel_max_speed,
            Self::NormEZero => s.norm_e_zero,
            Self::CondEZero => s.cond_e_zero.min(opspace::transmission::CONDITION_CAP),
            Self::LocalCost => s.local_cost,
        }
    }
}

/// The persisted part of the explorer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct State {
    /// The design being edited (may be invalid while the user types).
    pub design: Design,
    /// The arm's configuration (rad).
    pub q: Vec<f64>,
    /// Heatmap metric.
    pub metric: Metric,
    /// Heatmap over joints or over the tool's plane.
    pub heatmap_space: Space,
    /// Heatmap cells per axis.
    pub resolution: usize,
    /// The two joints of a joint-space heatmap.
    pub axes: [usize; 2],
    /// A design pinned for comparison.
    pub reference: Option<Design>,
    /// Show the frame-time overlay.
    pub show_frame_time: bool,
}

impl Default for State {
    fn default() -> Self {
        Self {
            design: paper_initial(),
            q: vec![0.3, 1.2],
            metric: Metric::IsoAccelZero,
            heatmap_space: Space::Joint,
            resolution: 128,
            axes: [0, 1],
            reference: None,
            show_frame_time: true,
        }
    }
}

fn paper_initial() -> Design {
    preset("khatib-burdick-1986-initial").unwrap_or_else(|| Design {
        name: String::new(),
        gravity: 0.0,
        links: Vec::new(),
        task: opspace::design::TaskSpec::default(),
        workspace: None,
        cost: None,
    })
}

/// A heatmap and the texture drawn from it.
struct Heatmap {
    key: (Design, Metric, Space, usize, [usize; 2], Vec<f64>),
    map: Map,
    texture: Option<TextureHandle>,
    range: (f64, f64),
}

/// The summary panel's figures and what they were computed for.
struct Summaries {
    design: Design,
    own: ShownSummary,
    reference_design: Option<Design>,
    reference: Option<ShownSummary>,
}

/// The explorer's grid for a two-link arm's summary: the README's reproduction sampling
/// (a Cartesian grid, both elbows) at a lower resolution.
const SUMMARY_GRID: [usize; 2] = [128, 128];

/// Time per frame spent refining summaries (s): the rest of the frame stays the UI's.
const REFINE_BUDGET: f64 = 0.0015;

/// A workspace summary as the explorer shows it. Two links: at once the joint-grid
/// quadrature of the Cartesian average (about 10× cheaper; averages within 0.2 %, the
/// global cost within 8 %), then,
/// unless a slider is held, the [`SUMMARY_GRID`] Cartesian summary, a few rows per frame
/// within [`REFINE_BUDGET`], which replaces it when complete (so no frame pays the whole
/// grid, 3.5 ms natively, more in the browser). Other arms: a 24² joint grid.
struct ShownSummary {
    value: Summary,
    /// The value is the final one (not the quadrature's).
    exact: bool,
    refining: Option<opspace::CartesianSummary>,
}

impl ShownSummary {
    fn new(arm: &Arm, refine: bool) -> Result<Self, opspace::DesignError> {
        if arm.dof() == 2 && !arm.has_orientation() {
            let mut shown = Self {
                value: opspace::workspace::cartesian_summary_by_joint_quadrature(arm, [96, 96])?,
                exact: false,
                refining: None,
            };
            if refine {
                shown.refine(arm);
            }
            Ok(shown)
        } else {
            Ok(Self {
                value: summary(arm, Space::Joint, [24, 24])?,
                exact: true,
                refining: None,
            })
        }
    }

    /// Starts the Cartesian refinement, unless done or under way.
    fn refine(&mut self, arm: &Arm) {
        if !self.exact && self.refining.is_none() {
            self.refining = opspace::CartesianSummary::new(arm, SUMMARY_GRID).ok();
        }
    }

    /// Refines until `deadline` (s after `t0`); returns whether more remains.
    fn advance(&mut self, t0: Instant, deadline: f64) -> bool {
        let Some(job) = self.refining.as_mut() else {
            return false;
        };
        loop {
            match job.advance(4) {
                Ok(true) => {
                    if let Some(v) = job.summary() {
                        self.value = v;
                        self.exact = true;
                    }
                    self.refining = None;
                    return false;
                }
                // The quadrature's figures stay; the grid failed where the quadrature did not.
                Err(_) => {
                    self.refining = None;
                    return false;
                }
                Ok(false) if t0.elapsed().as_secs_f64() >= deadline => return true,
                Ok(false) => {}
            }
        }
    }

    /// How the figures were computed: one line, always there, so that nothing below it
    /// moves when the refinement completes.
    fn note(&self, two_link: bool) -> String {
        match (&self.refining, self.exact, two_link) {
            (Some(job), _, _) => format!(
                "joint-grid quadrature; {}² Cartesian grid {:.0} % done",
                SUMMARY_GRID[0],
                100.0 * job.progress()
            ),
            (None, false, _) => "joint-grid quadrature (a slider is held)".to_owned(),
            (None, true, true) => format!("{}² Cartesian grid, both elbows", SUMMARY_GRID[0]),
            (None, true, false) => "24² joint grid".to_owned(),
        }
    }
}

/// One polytope of the workspace view: where, its outline (m/s²) and r0 (m/s²).
struct WorkspaceCell {
    tool: [f64; 2],
    polytope: Vec<Vec<f64>>,
    radius: f64,
}

/// What the workspace view's grid depends on: the design, and the elbow (two links) or
/// the configuration the grid turns about (more links).
type WorkspaceKey = (Design, Vec<f64>);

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
}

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

/// The explorer application.
pub struct ExplorerApp {
    /// Persisted state.
    pub state: State,
    arm: Arm,
    valid_design: Design,
    /// Why `state.design` is not the design shown, if it is not.
    pub design_error: Option<String>,
    analysis: Option<Analysis>,
    summaries: Option<Summaries>,
    heatmap: Option<Heatmap>,
    /// The heatmap's metric per cell, reused from frame to frame.
    heatmap_values: Vec<f64>,
    /// The workspace view's analyses, for the design and elbow (or base q) they were made for.
    workspace: Option<(WorkspaceKey, Vec<WorkspaceCell>)>,
    undo: Vec<Design>,
    redo: Vec<Design>,
    editing: bool,
    /// A pointer button is held (a drag may be in progress).
    pointer_down: bool,
    /// Text of the import box.
    pub import_text: String,
    /// Why the last import failed.
    pub import_error: Option<String>,
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    file_path: String,
    run: Option<OptimizeRun>,
    settings: OptimizeSettings,
    /// CPU time of the last [`HISTORY`] whole frames (ms).
    frame_ms: VecDeque<f32>,
    /// The last frame CPU time read from eframe (s), and how many were read.
    last_cpu: Option<f32>,
    frames_measured: u64,
    /// This app's update time of the last [`HISTORY`] frames (ms), and how many updates ran.
    ui_ms_history: VecDeque<f32>,
    updates: u64,
    /// Of this frame's update, the time in the core's computations (heatmap, summary,
    /// workspace view; ms), and its history.
    compute_ms: f32,
    compute_ms_history: VecDeque<f32>,
    /// Time of this app's own update in the last frame (ms).
    ui_ms: f32,
    /// Where the optimizer's Run button was drawn last (points), if it was.
    run_button: Option<egui::Pos2>,
    /// Where to write [`ExplorerApp::snapshot`] after each frame (native smoke test).
    snapshot_path: Option<std::path::PathBuf>,
}

impl Default for ExplorerApp {
    fn default() -> Self {
        Self::with_state(State::default())
    }
}

impl ExplorerApp {
    /// An explorer on `state`, falling back to the paper's initial design if its design is invalid.
    #[must_use]
    pub fn with_state(mut state: State) -> Self {
        let (arm, design_error) = match Arm::try_new(&state.design) {
            Ok(arm) => (arm, None),
            Err(e) => {
                let error = format!("stored design rejected: {e}");
                state.design = paper_initial();
                // The paper's preset is valid by construction (tested in the core).
                let arm = Arm::try_new(&state.design).unwrap_or_else(|_| unreachable_arm());
                (arm, Some(error))
            }
        };
        state.q.resize(arm.dof(), 0.5);
        let mut app = Self {
            valid_design: state.design.clone(),
            state,
            arm,
            design_error,
            analysis: None,
            summaries: None,
            heatmap: None,
            heatmap_values: Vec::new(),
            workspace: None,
            undo: Vec::new(),
            redo: Vec::new(),
            editing: false,
            pointer_down: false,
            import_text: String::new(),
            import_error: None,
            file_path: "design.json".to_owned(),
            run: None,
            settings: OptimizeSettings {
                objective_paper_cost: false,
                eq35: false,
                budget: Some(742.0),
                free_lengths: true,
                free_com: true,
                free_torques: true,
            },
            frame_ms: VecDeque::new(),
            last_cpu: None,
            frames_measured: 0,
            ui_ms_history: VecDeque::new(),
            updates: 0,
            compute_ms: 0.0,
            compute_ms_history: VecDeque::new(),
            ui_ms: 0.0,
            snapshot_path: None,
            run_button: None,
        };
        app.refresh_analysis();
        app
    }

    /// Creates the app from eframe's context, restoring the last session.
    #[must_use]
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let state: State = cc
            .storage
            .and_then(|s| eframe::get_value(s, eframe::APP_KEY))
            .unwrap_or_default();
        apply_style(&cc.egui_ctx);
        #[allow(unused_mut)]
        let mut app = Self::with_state(state);
        #[cfg(target_arch = "wasm32")]
        if let Some(text) = crate::web::design_from_url() {
            app.import(&text);
        }
        app
    }

    /// Writes the JSON snapshot to `path` after every frame (for scripted tests).
    pub fn write_snapshots_to(&mut self, path: std::path::PathBuf) {
        self.snapshot_path = Some(path);
    }

    /// The design on display (valid).
    #[must_use]
    pub fn design(&self) -> &Design {
        &self.valid_design
    }

    /// The analysis of the current configuration.
    #[must_use]
    pub fn analysis(&self) -> Option<&Analysis> {
        self.analysis.as_ref()
    }

    /// Workspace summary of the shown design (and of the reference, if pinned).
    #[must_use]
    pub fn summary(&self) -> Option<Summary> {
        self.summaries.as_ref().map(|s| s.own.value)
    }

    /// Replaces the design (an undoable step). Returns the error if it is rejected; the
    /// shown design is then unchanged.
    pub fn set_design(&mut self, design: Design) -> Result<(), String> {
        match Arm::try_new(&design) {
            Ok(arm) => {
                if design != self.valid_design {
                    self.undo.push(self.valid_design.clone());
                    self.redo.clear();
                }
                self.accept(design, arm);
                Ok(())
            }
            Err(e) => Err(e.to_string()),
        }
    }

    fn accept(&mut self, design: Design, arm: Arm) {
        self.state.design = design.clone();
        self.valid_design = design;
        self.state.q.resize(arm.dof(), 0.5);
        self.arm = arm;
        self.design_error = None;
        self.state.axes = [
            self.state.axes[0].min(self.arm.dof() - 1),
            self.state.axes[1].min(self.arm.dof().saturating_sub(1)),
        ];
        self.refresh_analysis();
    }

    /// Imports a design from JSON text; on error keeps the design and records why.
    pub fn import(&mut self, text: &str) {
        match Design::from_json(text) {
            Ok(d) => match self.set_design(d) {
                Ok(()) => self.import_error = None,
                Err(e) => self.import_error = Some(e),
            },
            Err(e) => self.import_error = Some(e.to_string()),
        }
    }

    /// Steps back to the previous design.
    pub fn undo(&mut self) {
        if let Some(d) = self.undo.pop() {
            if let Ok(arm) = Arm::try_new(&d) {
                self.redo.push(self.valid_design.clone());
                self.accept(d, arm);
            }
        }
    }

    /// Steps forward again.
    pub fn redo(&mut self) {
        if let Some(d) = self.redo.pop() {
            if let Ok(arm) = Arm::try_new(&d) {
                self.undo.push(self.valid_design.clone());
                self.accept(d, arm);
            }
        }
    }

    /// Sets the configuration (rad).
    pub fn set_q(&mut self, q: &[f64]) {
        if q.len() == self.arm.dof() && q.iter().all(|v| v.is_finite()) {
            self.state.q = q.to_vec();
            self.refresh_analysis();
        }
    }

    fn refresh_analysis(&mut self) {
        self.analysis = analyze(&self.arm, &self.state.q, &[]).ok();
    }

    /// Applies edits made in the design panel this frame.
    fn commit_edits(&mut self, changed: bool) {
        if !changed {
            self.editing = false;
            return;
        }
        match Arm::try_new(&self.state.design) {
            Ok(arm) => {
                if !self.editing {
                    // First change of a gesture: one undo step per drag, not per frame.
                    self.undo.push(self.valid_design.clone());
                    self.redo.clear();
                }
                self.editing = true;
                let d = self.state.design.clone();
                self.accept(d, arm);
            }
            Err(e) => self.design_error = Some(e.to_string()),
        }
    }

    /// A JSON snapshot of the design and the metrics on display (the browser test's seam).
    #[must_use]
    pub fn snapshot(&self) -> String {
        let a = self.analysis.as_ref();
        let s = self.summary();
        serde_json::json!({
            "design": self.valid_design,
            "q": self.state.q,
            "design_error": self.design_error,
            "import_error": self.import_error,
            "iso_accel_zero": a.map(|a| a.iso_accel_zero.radius),
            "iso_accel_max_speed": a.map(|a| a.iso_accel_max_speed.radius),
            "mean_iso_accel_zero": s.map(|s| s.mean_iso_accel_zero),
            "mean_iso_accel_max_speed": s.map(|s| s.mean_iso_accel_max_speed),
            "frame_cpu_ms": self.frame_ms.back(),
            "ui_ms": self.ui_ms,
            // For scripted measurements: the last HISTORY values and how many there were
            // in all, so a script can pick out the frames of a gesture.
            "frames_measured": self.frames_measured,
            "frame_cpu_ms_history": self.frame_ms,
            "updates": self.updates,
            "ui_ms_history": self.ui_ms_history,
            "compute_ms_history": self.compute_ms_history,
            "run_button": self.run_button.map(|p| [p.x, p.y]),
            "optimizer": self.run.as_ref().map(|r| serde_json::json!({
                "running": r.optimizer.is_some(),
                "done": r.report.is_some(),
                "error": r.error,
                "iterations": r.report.as_ref().map(|rep| rep.iterations)
                    .or_else(|| r.optimizer.as_ref().map(Optimizer::iterations)),
                "mean_iso_accel_zero_after": r.report.as_ref().map(|rep| rep.after.summary.mean_iso_accel_zero),
                "worst_ui_ms": r.worst_ui_ms,
            })),
        })
        .to_string()
    }

    /// The workspace summaries of the shown design and of the pinned reference, each
    /// recomputed only when its design changes, and refined a little each frame (see
    /// [`ShownSummary`]); the Cartesian refinement waits until no slider is held and no
    /// optimization is running. Returns whether refinement remains (the caller asks for
    /// another frame).
    fn ensure_summaries(&mut self) -> bool {
        // A held slider, or an optimizer showing a new iterate each frame: refining a
        // design that the next frame replaces would only spend the frame.
        let optimizing = self
            .run
            .as_ref()
            .is_some_and(|r| r.optimizer.is_some() && !r.paused);
        let live = self.editing || self.pointer_down || optimizing;
        let reference_summary = |reference: &Option<Design>| {
            reference
                .as_ref()
                .and_then(|d| Arm::try_new(d).ok())
                .and_then(|arm| ShownSummary::new(&arm, true).ok())
        };
        if self
            .summaries
            .as_ref()
            .is_none_or(|s| s.design != self.valid_design)
        {
            let Ok(own) = ShownSummary::new(&self.arm, !live) else {
                self.summaries = None;
                return false;
            };
            let reference = match self.summaries.take() {
                Some(s) if s.reference_design == self.state.reference => s.reference,
                _ => reference_summary(&self.state.reference),
            };
            self.summaries = Some(Summaries {
                design: self.valid_design.clone(),
                own,
                reference_design: self.state.reference.clone(),
                reference,
            });
        }
        let Some(s) = self.summaries.as_mut() else {
            return false;
        };
        if s.reference_design != self.state.reference {
            s.reference = reference_summary(&self.state.reference);
            s.reference_design = self.state.reference.clone();
        }
        if !live {
            s.own.refine(&self.arm);
        }
        let t0 = Instant::now();
        let own = s.own.advance(t0, REFINE_BUDGET);
        let reference = s
            .reference
            .as_mut()
            .is_some_and(|r| r.advance(t0, REFINE_BUDGET));
        own || reference
    }

    fn ensure_heatmap(&mut self, ctx: &egui::Context) {
        let general = self.arm.dof() != 2 || self.arm.has_orientation();
        let space = if general {
            Space::Joint
        } else {
            self.state.heatmap_space
        };
        let res = if general {
            self.state.resolution.min(48)
        } else {
            self.state.resolution
        };
        let base = if self.arm.dof() > 2 {
            self.state.q.clone()
        } else {
            Vec::new()
        };
        let key = (
            self.valid_design.clone(),
            self.state.metric,
            space,
            res,
            self.state.axes,
            base.clone(),
        );
        if self.heatmap.as_ref().is_some_and(|h| h.key == key) {
            return;
        }
        let elbow = if self.state.q.get(1).copied().unwrap_or(0.0) >= 0.0 {
            Elbow::Positive
        } else {
            Elbow::Negative
        };
        let req = MapRequest {
            space,
            resolution: [res, res],
            axes: self.state.axes,
            base_q: base,
            elbow,
        };
        // Redraw into last frame's storage: a dragged slider recomputes the map every frame.
        let mut previous = self.heatmap.take();
        let mut m = match previous.as_mut() {
            Some(h) => std::mem::take(&mut h.map),
            None => Map::default(),
        };
        if map_into(&self.arm, &req, &mut m).is_err() {
            self.heatmap = None;
            return;
        }
        self.heatmap = previous;
        // One pass over the samples (80 bytes each) into a reused vector of the metric
        // (NaN where there is none) with its range, then the colours from that vector (a
        // 256-entry ramp, as the legend's).
        let metric = self.state.metric;
        let values = &mut self.heatmap_values;
        values.clear();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        values.extend(m.samples.iter().map(|s| {
            match s.as_ref().map(|s| metric.of(s)).filter(|v| v.is_finite()) {
                Some(v) => {
                    lo = lo.min(v);
                    hi = hi.max(v);
                    v
                }
                None => f64::NAN,
            }
        }));
        let (lo, hi) = if lo.is_finite() {
            (lo, hi.max(lo + 1e-12))
        } else {
            (0.0, 1.0)
        };
        let (nx, ny) = (m.x.len(), m.y.len());
        let ramp = colour_ramp();
        let to_index = 255.0 / (hi - lo);
        let mut image = ColorImage::filled([nx, ny], Color32::TRANSPARENT);
        for (iy, row) in values.chunks_exact(nx).enumerate().take(ny) {
            // Row 0 of the image is the top, the largest y.
            let out = &mut image.pixels[(ny - 1 - iy) * nx..(ny - iy) * nx];
            for (pixel, &v) in out.iter_mut().zip(row) {
                if !v.is_nan() {
                    // In [0, 255] by the range above; `as` saturates.
                    *pixel = ramp[((v - lo) * to_index).round() as usize & 255];
                }
            }
        }
        let texture = match self.heatmap.take().and_then(|h| h.texture) {
            // Same size: overwrite the texels in place (glTexSubImage2D) rather than
            // reallocate the texture every frame of a drag.
            Some(mut t) if t.size() == [nx, ny] => {
                t.set_partial([0, 0], image, TextureOptions::NEAREST);
                t
            }
            Some(mut t) => {
                t.set(image, TextureOptions::NEAREST);
                t
            }
            None => ctx.load_texture("heatmap", image, TextureOptions::NEAREST),
        };
        self.heatmap = Some(Heatmap {
            key,
            map: m,
            texture: Some(texture),
            range: (lo, hi),
        });
    }

    fn drive_optimizer(&mut self) {
        let Some(run) = self.run.as_mut() else { return };
        if run.paused {
            return;
        }
        let Some(opt) = run.optimizer.as_mut() else {
            return;
        };
        // A budget per frame keeps the UI live, on wasm too.
        let t0 = Instant::now();
        let mut more = true;
        while more && t0.elapsed().as_secs_f64() < 0.008 {
            match opt.step() {
                Ok(m) => more = m,
                Err(e) => {
                    run.error = Some(e.to_string());
                    more = false;
                }
            }
        }
        let best = opt.best_design();
        if !more {
            if let Some(opt) = run.optimizer.take() {
                match opt.finish() {
                    Ok(r) => {
                        run.report = Some(r);
                        // Pin the start beside the result, so the summary shows the change.
                        run.prior_reference = self.state.reference.replace(run.start.clone());
                        self.summaries = None;
                    }
                    Err(e) => run.error = Some(e.to_string()),
                }
            }
        }
        let show = run.report.as_ref().map_or(best, |r| r.design.clone());
        if let Ok(arm) = Arm::try_new(&show) {
            // The iterate is shown, not yet applied: undo history is untouched.
            self.state.design = show.clone();
            self.valid_design = show;
            self.arm = arm;
            self.refresh_analysis();
        }
    }
}

/// egui's look with square corners. A rounded widget is tessellated into about 80
/// triangles, a square one into about 10, and triangles are what a software rasteriser
/// (headless Chromium's SwiftShader, Mesa's llvmpipe) spends its frame on: this halves
/// the explorer's triangle count.
pub fn apply_style(ctx: &egui::Context) {
    ctx.all_styles_mut(|style| {
        let v = &mut style.visuals;
        for w in [
            &mut v.widgets.noninteractive,
            &mut v.widgets.inactive,
            &mut v.widgets.hovered,
            &mut v.widgets.active,
            &mut v.widgets.open,
        ] {
            w.corner_radius = egui::CornerRadius::ZERO;
        }
        v.window_corner_radius = egui::CornerRadius::ZERO;
        v.menu_corner_radius = egui::CornerRadius::ZERO;
    });
}

/// How many recent frames the frame-time overlay and the snapshot keep.
const HISTORY: usize = 120;

fn push_bounded(history: &mut VecDeque<f32>, value: f32) {
    if history.len() == HISTORY {
        history.pop_front();
    }
    history.push_back(value);
}

fn unreachable_arm() -> Arm {
    // Only reached if the built-in preset were invalid, which the core's tests rule out.
    let d = Design {
        name: String::new(),
        gravity: 0.0,
        links: vec![opspace::design::LinkSpec {
            length: 1.0,
            mass: 1.0,
            com: [0.5, 0.0],
            inertia: 0.1,
            actuator: opspace::design::ActuatorSpec {
                peak_torque: 1.0,
                torque_at_max_speed: 1.0,
                max_speed: 1.0,
            },
        }],
        task: opspace::design::TaskSpec::default(),
        workspace: None,
        cost: None,
    };
    Arm::try_new(&d).unwrap_or_else(|e| panic!("fallback arm is invalid: {e}"))
}

impl eframe::App for ExplorerApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let t0 = Instant::now();
        self.compute_ms = 0.0;
        let ctx = ui.ctx().clone();
        self.pointer_down = ctx.input(|i| i.pointer.any_down());
        // eframe's CPU time of the previous frame: update, tessellation and painting. The
        // browser reports it only for frames painted from an animation frame, so a value
        // seen again is the same frame's.
        if let Some(cpu) = frame.info().cpu_usage {
            if self.last_cpu != Some(cpu) {
                self.last_cpu = Some(cpu);
                self.frames_measured += 1;
                push_bounded(&mut self.frame_ms, cpu * 1000.0);
            }
        }
        // Files dropped on the window (native; the browser uses the Upload button).
        #[cfg(not(target_arch = "wasm32"))]
        {
            let dropped: Vec<String> = ctx.input(|i| {
                i.raw
                    .dropped_files
                    .iter()
                    .filter_map(|f| {
                        f.bytes()
                            .ok()
                            .map(|b| String::from_utf8_lossy(&b).into_owned())
                    })
                    .collect()
            });
            for text in dropped {
                self.import(&text);
            }
        }
        self.drive_optimizer();
        // The panels draw no background of their own: the canvas is cleared to the panel
        // colour (`clear_color`), which saves the software rasteriser a whole screen of fill
        // per frame.
        let side = egui::Frame::side_top_panel(ui.style()).fill(Color32::TRANSPARENT);
        let central = egui::Frame::central_panel(ui.style()).fill(Color32::TRANSPARENT);
        egui::Panel::right("summary")
            .frame(side)
            .resizable(true)
            .default_size(360.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.heading("Workspace summary");
                    self.summary_ui(ui);
                    ui.separator();
                    ui.heading("File");
                    self.file_ui(ui);
                    ui.separator();
                    ui.heading("Optimize");
                    self.optimize_ui(ui);
                    ui.checkbox(&mut self.state.show_frame_time, "frame-time overlay");
                });
            });
        let mut action = design_panel::DesignAction::None;
        egui::Panel::left("design")
            .frame(side)
            .resizable(true)
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.heading("Design");
                    action = self.design_ui(ui);
                    ui.separator();
                    ui.heading("Configuration");
                    self.configuration_ui(ui);
                });
            });
        self.apply_design_action(action);
        egui::CentralPanel::default().frame(central).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                // Two columns of a fixed width each: a plot's own bounds never widen them.
                let column = (ui.available_width() - ui.spacing().item_spacing.x) / 2.0;
                ui.horizontal_top(|ui| {
                    ui.vertical(|ui| {
                        ui.set_width(column);
                        ui.heading("Arm and acceleration polytopes");
                        self.arm_view_ui(ui);
                    });
                    ui.vertical(|ui| {
                        ui.set_width(column);
                        ui.heading("Heatmap");
                        self.heatmap_ui(ui);
                    });
                });
                ui.heading("Polytopes over the workspace");
                self.workspace_view_ui(ui);
            });
        });
        self.frame_time_ui(&ctx);
        self.ui_ms = t0.elapsed().as_secs_f32() * 1000.0;
        self.updates += 1;
        push_bounded(&mut self.ui_ms_history, self.ui_ms);
        push_bounded(&mut self.compute_ms_history, self.compute_ms);
        if let Some(run) = self.run.as_mut().filter(|r| r.optimizer.is_some()) {
            run.worst_ui_ms = run.worst_ui_ms.max(self.ui_ms);
        }
        let snapshot = self.snapshot();
        if let Some(path) = &self.snapshot_path {
            // A diagnostic for scripts: failing to write it must not disturb the user.
            let _ = std::fs::write(path, &snapshot);
        }
        crate::publish_snapshot(snapshot);
        if self
            .run
            .as_ref()
            .is_some_and(|r| r.optimizer.is_some() && !r.paused)
        {
            ctx.request_repaint();
        }
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.state);
    }
}
