//! The explorer: design panel, arm view, workspace view, heatmaps, summary, file and
//! optimizer panels. All numbers come from the `opspace` core.

use std::collections::VecDeque;

use egui::{Color32, ColorImage, Stroke, TextureHandle, TextureOptions};
use egui_plot::{Line, LineStyle, Plot, PlotImage, PlotPoint, PlotPoints, Points, Polygon};
use opspace::kinematics::{forward, inverse_two_link, jacobian, Elbow};
use opspace::optimize::{
    Constraints, Objective, OptimizeOptions, Optimizer, Report, StructureModel,
};
use opspace::{
    analyze, map, preset, summary, Analysis, Arm, Design, Map, MapRequest, Space, Summary,
    PRESET_NAMES,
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

/// What the workspace view's grid depends on: the design, and the elbow (two links) or
/// the configuration the grid turns about (more links).
type WorkspaceKey = (Design, Vec<f64>);

/// An optimization in progress or finished.
struct OptimizeRun {
    optimizer: Option<Optimizer>,
    /// The slowest update (ms) while it ran.
    worst_ui_ms: f32,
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
    summaries: Option<(Design, Summary, Option<Summary>)>,
    heatmap: Option<Heatmap>,
    /// The workspace view's analyses, for the design and elbow (or base q) they were made for.
    workspace: Option<(WorkspaceKey, Vec<Analysis>)>,
    undo: Vec<Design>,
    redo: Vec<Design>,
    editing: bool,
    /// Text of the import box.
    pub import_text: String,
    /// Why the last import failed.
    pub import_error: Option<String>,
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    file_path: String,
    run: Option<OptimizeRun>,
    settings: OptimizeSettings,
    frame_ms: VecDeque<f32>,
    ui_ms: f32,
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
            workspace: None,
            undo: Vec::new(),
            redo: Vec::new(),
            editing: false,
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
            ui_ms: 0.0,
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
        #[allow(unused_mut)]
        let mut app = Self::with_state(state);
        #[cfg(target_arch = "wasm32")]
        if let Some(text) = crate::web::design_from_url() {
            app.import(&text);
        }
        app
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
        self.summaries.as_ref().map(|s| s.1)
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
            "frame_ms": self.frame_ms.back(),
            "ui_ms": self.ui_ms,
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

    fn ensure_summaries(&mut self) {
        let stale = self
            .summaries
            .as_ref()
            .is_none_or(|(d, _, _)| d != &self.valid_design);
        if !stale {
            return;
        }
        let space_res = |arm: &Arm| {
            if arm.dof() == 2 && !arm.has_orientation() {
                (Space::Cartesian, [128, 128])
            } else {
                (Space::Joint, [24, 24])
            }
        };
        let (space, res) = space_res(&self.arm);
        let Ok(own) = summary(&self.arm, space, res) else {
            return;
        };
        let reference = self
            .state
            .reference
            .as_ref()
            .and_then(|d| Arm::try_new(d).ok())
            .and_then(|arm| {
                let (sp, r) = space_res(&arm);
                summary(&arm, sp, r).ok()
            });
        self.summaries = Some((self.valid_design.clone(), own, reference));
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
        let Ok(m) = map(&self.arm, &req) else {
            self.heatmap = None;
            return;
        };
        let values: Vec<Option<f64>> = m
            .samples
            .iter()
            .map(|s| {
                s.map(|s| self.state.metric.of(&s))
                    .filter(|v| v.is_finite())
            })
            .collect();
        let (lo, hi) = values
            .iter()
            .flatten()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let (lo, hi) = if lo.is_finite() {
            (lo, hi.max(lo + 1e-12))
        } else {
            (0.0, 1.0)
        };
        let (nx, ny) = (m.x.len(), m.y.len());
        let mut image = ColorImage::filled([nx, ny], Color32::TRANSPARENT);
        for iy in 0..ny {
            for ix in 0..nx {
                if let Some(v) = values[iy * nx + ix] {
                    // Row 0 of the image is the top, the largest y.
                    image.pixels[(ny - 1 - iy) * nx + ix] = colormap((v - lo) / (hi - lo));
                }
            }
        }
        let texture = match self.heatmap.take().and_then(|h| h.texture) {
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
                    Ok(r) => run.report = Some(r),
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

/// A perceptual blue–green–yellow colour ramp for t in [0, 1].
fn colormap(t: f64) -> Color32 {
    const STOPS: [[f32; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = t.clamp(0.0, 1.0) as f32 * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f32;
    let c = |k: usize| (STOPS[i][k] + f * (STOPS[i + 1][k] - STOPS[i][k])) as u8;
    Color32::from_rgb(c(0), c(1), c(2))
}

fn closed(points: &[Vec<f64>], center: [f64; 2], scale: f64) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = points
        .iter()
        .map(|p| [center[0] + scale * p[0], center[1] + scale * p[1]])
        .collect();
    if let Some(&first) = out.first() {
        out.push(first);
    }
    out
}

fn circle(center: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    (0..=64)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 64.0;
            [center[0] + r * a.cos(), center[1] + r * a.sin()]
        })
        .collect()
}

/// Convex hull (counter-clockwise) of projected 3-D vertices, for drawing m = 3 polytopes.
fn hull(points: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut p: Vec<[f64; 2]> = points.iter().map(|v| [v[0], v[1]]).collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p.iter().map(|v| v.to_vec()).collect();
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut h: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h.iter().map(|v| v.to_vec()).collect()
}

fn planar(arm: &Arm, vertices: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    if arm.task_dim() == 3 {
        hull(&vertices)
    } else {
        vertices
    }
}

fn fmt(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else {
        "inf".to_owned()
    }
}

fn pct(new: f64, old: f64) -> String {
    if old.abs() > 0.0 {
        format!("{:+.1} %", 100.0 * (new / old - 1.0))
    } else {
        "-".to_owned()
    }
}

impl ExplorerApp {
    fn design_ui(&mut self, ui: &mut egui::Ui) -> bool {
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.menu_button("Presets", |ui| {
                for name in PRESET_NAMES {
                    if ui.button(name).clicked() {
                        if let Some(d) = preset(name) {
                            let _ = self.set_design(d);
                            self.state.q = if name.contains("3r") {
                                vec![0.3, 0.9, -0.6]
                            } else {
                                vec![0.3, 1.2]
                            };
                            self.refresh_analysis();
                        }
                        ui.close();
                    }
                }
            });
            if ui
                .add_enabled(!self.undo.is_empty(), egui::Button::new("Undo"))
                .clicked()
            {
                self.undo();
            }
            if ui
                .add_enabled(!self.redo.is_empty(), egui::Button::new("Redo"))
                .clicked()
            {
                self.redo();
            }
        });
        ui.label(egui::RichText::new(&self.valid_design.name).strong());
        if let Some(e) = &self.design_error {
            ui.colored_label(
                Color32::from_rgb(220, 60, 60),
                format!("Error: {e} (showing the last valid design)"),
            );
        }
        let error_field = self.design_error.clone().unwrap_or_default();
        let d = &mut self.state.design;
        changed |= ui
            .add(egui::Slider::new(&mut d.gravity, 0.0..=20.0).text("gravity (m/s²)"))
            .changed();
        if d.task.orientation {
            changed |= ui
                .add(
                    egui::Slider::new(&mut d.task.angular_weight, 0.01..=2.0)
                        .text("angular weight w (m)"),
                )
                .changed();
        }
        let mut cost = d.cost.unwrap_or_default();
        let mut cost_changed = false;
        ui.collapsing("Cost weights (eq. 28)", |ui| {
            cost_changed |= ui
                .add(egui::Slider::new(&mut cost.alpha_zero, 0.0..=0.05).text("α0 (s²/m)"))
                .changed();
            cost_changed |= ui
                .add(egui::Slider::new(&mut cost.alpha_max_speed, 0.0..=0.05).text("αv (s²/m)"))
                .changed();
            cost_changed |= ui
                .add(egui::Slider::new(&mut cost.weight_max_speed, 0.0..=5.0).text("wv"))
                .changed();
        });
        if cost_changed {
            d.cost = Some(cost);
            changed = true;
        }
        let n = d.links.len();
        let mut remove = None;
        for (i, link) in d.links.iter_mut().enumerate() {
            let k = i + 1;
            egui::CollapsingHeader::new(format!("Link {k}"))
                .default_open(i < 2)
                .show(ui, |ui| {
                    let a = &mut link.actuator;
                    let [com_x, com_y] = &mut link.com;
                    let fields: [(&mut f64, std::ops::RangeInclusive<f64>, &str); 8] = [
                        (&mut link.length, 0.05..=2.0, "length (m)"),
                        (&mut link.mass, 0.1..=50.0, "mass (kg)"),
                        (com_x, -1.0..=2.0, "com x (m)"),
                        (com_y, -0.5..=0.5, "com y (m)"),
                        (&mut link.inertia, 0.0..=5.0, "inertia (kg·m²)"),
                        (&mut a.peak_torque, 0.0..=1500.0, "peak torque (N·m)"),
                        (
                            &mut a.torque_at_max_speed,
                            0.0..=1500.0,
                            "torque at max speed (N·m)",
                        ),
                        (&mut a.max_speed, 0.1..=10.0, "max speed (rad/s)"),
                    ];
                    for (value, range, name) in fields {
                        // Unclamped: a typed value may leave the slider's range, and the
                        // core (not the widget) decides whether it is valid.
                        let slider = egui::Slider::new(value, range)
                            .text(format!("link {k} {name}"))
                            .clamping(egui::SliderClamping::Never);
                        changed |= ui.add(slider).changed();
                    }
                    if error_field.contains(&format!("links[{i}]")) {
                        ui.colored_label(
                            Color32::from_rgb(220, 60, 60),
                            format!("Error: {error_field}"),
                        );
                    }
                    if n > 1 && ui.small_button(format!("Remove link {k}")).clicked() {
                        remove = Some(i);
                    }
                });
        }
        if let Some(i) = remove {
            d.links.remove(i);
            d.workspace = None;
            changed = true;
        }
        if n < opspace::design::MAX_JOINTS && ui.button("Add link").clicked() {
            let mut l = d
                .links
                .last()
                .cloned()
                .unwrap_or_else(|| paper_initial().links[1].clone());
            l.length *= 0.7;
            l.mass *= 0.5;
            l.com[0] *= 0.7;
            l.inertia *= 0.3;
            l.actuator.peak_torque *= 0.5;
            l.actuator.torque_at_max_speed *= 0.5;
            d.links.push(l);
            d.workspace = None;
            changed = true;
        }
        changed
    }

    fn configuration_ui(&mut self, ui: &mut egui::Ui) {
        let mut q = self.state.q.clone();
        let mut moved = false;
        for (i, v) in q.iter_mut().enumerate() {
            moved |= ui
                .add(
                    egui::Slider::new(v, -std::f64::consts::PI..=std::f64::consts::PI)
                        .text(format!("q{} (rad)", i + 1)),
                )
                .changed();
        }
        if moved {
            self.set_q(&q);
        }
        let Some(a) = &self.analysis else { return };
        egui::Grid::new("metrics").striped(true).show(ui, |ui| {
            let row = |ui: &mut egui::Ui, k: &str, v: String| {
                ui.label(k);
                ui.label(v);
                ui.end_row();
            };
            row(ui, "r0 (m/s²)", fmt(a.iso_accel_zero.radius));
            row(ui, "rv (m/s²)", fmt(a.iso_accel_max_speed.radius));
            row(ui, "|E0| (m/s²)", fmt(a.transmission_zero.norm));
            row(ui, "κ(E0)", fmt(a.transmission_zero.condition));
            let tv = a.transmission_max_speed;
            row(
                ui,
                "|Ev| (m/s²)",
                tv.map_or("singular".to_owned(), |t| fmt(t.norm)),
            );
            row(
                ui,
                "κ(Ev)",
                tv.map_or("singular".to_owned(), |t| fmt(t.condition)),
            );
            row(ui, "local cost C (s²/m)", fmt(a.local_cost));
            let g0: Vec<String> = a.gamma_zero.gamma.iter().map(|g| fmt(*g)).collect();
            row(ui, "γ0 (N·m)", g0.join(", "));
            let gv = a
                .gamma_max_speed
                .as_ref()
                .map_or("singular".to_owned(), |g| {
                    g.gamma
                        .iter()
                        .map(|v| fmt(*v))
                        .collect::<Vec<_>>()
                        .join(", ")
                });
            row(ui, "γv (N·m)", gv);
            let mut limits = Vec::new();
            for &j in &a.gamma_zero.saturated {
                limits.push(format!("joint {} saturated at rest", j + 1));
            }
            if let Some(g) = &a.gamma_max_speed {
                for &j in &g.saturated {
                    limits.push(format!("joint {} saturated at max speed", j + 1));
                }
            } else {
                limits.push("singular configuration".to_owned());
            }
            if limits.is_empty() {
                // The joint whose available torque bounds r0 the most: the smallest γ relative to its peak.
                let j = a
                    .gamma_zero
                    .gamma
                    .iter()
                    .zip(self.arm.links())
                    .enumerate()
                    .min_by(|x, y| {
                        (x.1 .0 / x.1 .1.limits_zero.max)
                            .total_cmp(&(y.1 .0 / y.1 .1.limits_zero.max))
                    })
                    .map_or(0, |(j, _)| j);
                limits.push(format!("joint {} has the least margin", j + 1));
            }
            row(ui, "limits", limits.join("; "));
        });
    }

    fn arm_view_ui(&mut self, ui: &mut egui::Ui) {
        let Some(a) = self.analysis.clone() else {
            return;
        };
        let reach = self.arm.reach();
        let tool = a.chain.tool_in_base();
        let p0 = planar(&self.arm, a.polytope_zero());
        let pv = planar(&self.arm, a.polytope_max_speed());
        let pg = planar(&self.arm, a.polytope_gravity_biased(&self.arm));
        let biggest = p0
            .iter()
            .chain(&pg)
            .map(|p| p[0].hypot(p[1]))
            .fold(1e-9, f64::max);
        let scale = 0.6 * reach / biggest;
        ui.label(format!(
            "Polytopes at the tool: 1 m on the plot = {:.1} m/s²; drag the tool to move the arm",
            1.0 / scale
        ));
        let resp = Plot::new("arm")
            .data_aspect(1.0)
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .include_x(-reach * 1.05)
            .include_x(reach * 1.05)
            .include_y(-reach * 1.05)
            .include_y(reach * 1.05)
            .height(ui.available_height().min(420.0))
            .legend(egui_plot::Legend::default().position(egui_plot::Corner::LeftBottom))
            .show(ui, |plot| {
                let pts: Vec<[f64; 2]> = a.chain.points_in_base.clone();
                plot.line(
                    Line::new("arm", PlotPoints::from(pts.clone()))
                        .width(4.0)
                        .color(Color32::GRAY),
                );
                plot.points(
                    Points::new("joints", PlotPoints::from(pts))
                        .radius(4.0)
                        .color(Color32::WHITE),
                );
                plot.polygon(
                    Polygon::new(
                        "D_a0 (zero velocity)",
                        PlotPoints::from(closed(&p0, tool, scale)),
                    )
                    .fill_color(Color32::from_rgba_unmultiplied(80, 160, 255, 40))
                    .stroke(Stroke::new(1.5, Color32::from_rgb(80, 160, 255))),
                );
                if !pv.is_empty() {
                    plot.polygon(
                        Polygon::new(
                            "D_av (max velocity)",
                            PlotPoints::from(closed(&pv, tool, scale)),
                        )
                        .fill_color(Color32::from_rgba_unmultiplied(255, 150, 60, 40))
                        .stroke(Stroke::new(1.5, Color32::from_rgb(255, 150, 60))),
                    );
                }
                plot.line(
                    Line::new(
                        "gravity-biased (Fig. 3)",
                        PlotPoints::from(closed(&pg, tool, scale)),
                    )
                    .style(LineStyle::dashed_loose())
                    .color(Color32::LIGHT_GRAY),
                );
                let r0 = a.iso_accel_zero.radius * scale;
                let rv = a.iso_accel_max_speed.radius * scale;
                plot.line(
                    Line::new("r0 circle", PlotPoints::from(circle(tool, r0)))
                        .color(Color32::from_rgb(80, 160, 255)),
                );
                plot.line(
                    Line::new("rv circle", PlotPoints::from(circle(tool, rv)))
                        .color(Color32::from_rgb(255, 150, 60)),
                );
                let u = &a.iso_accel_zero.direction;
                plot.line(
                    Line::new(
                        "touching direction",
                        PlotPoints::from(vec![tool, [tool[0] + r0 * u[0], tool[1] + r0 * u[1]]]),
                    )
                    .color(Color32::YELLOW),
                );
            });
        if resp.response.dragged() {
            if let Some(p) = resp
                .transform
                .value_from_position(resp.response.interact_pointer_pos().unwrap_or_default())
                .into()
            {
                let p: PlotPoint = p;
                self.drag_tool_to([p.x, p.y]);
            }
        }
    }

    /// Moves the tool toward `target` (m): closed-form inverse kinematics for two links
    /// (keeping the elbow), damped least squares otherwise.
    fn drag_tool_to(&mut self, target: [f64; 2]) {
        let links = self.arm.links();
        if links.len() == 2 {
            let elbow = if self.state.q[1] >= 0.0 {
                Elbow::Positive
            } else {
                Elbow::Negative
            };
            if let Some(q) = inverse_two_link(links[0].length, links[1].length, target, elbow) {
                self.set_q(&q);
            }
            return;
        }
        let mut q = self.state.q.clone();
        for _ in 0..20 {
            let chain = forward(&self.arm, &q);
            let t = chain.tool_in_base();
            let e = [target[0] - t[0], target[1] - t[1]];
            let j = jacobian(&self.arm, &chain);
            let jp = j.rows(0, 2).into_owned();
            let lambda2 = 1e-3;
            let m = &jp * jp.transpose() + opspace::nalgebra::DMatrix::identity(2, 2) * lambda2;
            let Some(mi) = m.try_inverse() else { break };
            let dq = jp.transpose() * mi * opspace::nalgebra::DVector::from_vec(e.to_vec());
            for (qi, d) in q.iter_mut().zip(dq.iter()) {
                *qi += d;
            }
        }
        self.set_q(&q);
    }

    fn workspace_view_ui(&mut self, ui: &mut egui::Ui) {
        let reach = self.arm.reach();
        let k = 7;
        let two = self.arm.dof() == 2;
        let elbow = if self.state.q.get(1).copied().unwrap_or(0.0) >= 0.0 {
            Elbow::Positive
        } else {
            Elbow::Negative
        };
        // Two links: the grid is Cartesian and only the elbow matters; otherwise the grid
        // turns q1 and q2 about the current configuration.
        let key = (
            self.valid_design.clone(),
            if two {
                vec![f64::from(u8::from(elbow == Elbow::Positive))]
            } else {
                self.state.q.clone()
            },
        );
        if self.workspace.as_ref().is_none_or(|(k0, _)| k0 != &key) {
            let mut configs = Vec::new();
            for iy in 0..k {
                for ix in 0..k {
                    let x = -reach + (ix as f64 + 0.5) * 2.0 * reach / k as f64;
                    let y = -reach + (iy as f64 + 0.5) * 2.0 * reach / k as f64;
                    if two {
                        let l = self.arm.links();
                        if let Some(q) = inverse_two_link(l[0].length, l[1].length, [x, y], elbow) {
                            configs.push(q.to_vec());
                        }
                    } else {
                        let mut q = self.state.q.clone();
                        q[0] = -std::f64::consts::PI
                            + (ix as f64 + 0.5) * std::f64::consts::TAU / k as f64;
                        q[1] = -std::f64::consts::PI
                            + (iy as f64 + 0.5) * std::f64::consts::TAU / k as f64;
                        configs.push(q);
                    }
                }
            }
            let analyses = configs
                .iter()
                .filter_map(|q| analyze(&self.arm, q, &[]).ok())
                .collect();
            self.workspace = Some((key, analyses));
        }
        let analyses: &[Analysis] = self.workspace.as_ref().map_or(&[], |w| &w.1);
        let biggest = analyses
            .iter()
            .flat_map(|a| a.polytope_zero())
            .map(|p| p[0].hypot(p[1]))
            .fold(1e-9, f64::max);
        let scale = 0.9 * reach / k as f64 / biggest;
        ui.label(format!(
            "D_a0 and r0 over the workspace (Figs. 2, 5, 6): 1 m = {:.0} m/s²",
            1.0 / scale
        ));
        Plot::new("workspace")
            .data_aspect(1.0)
            .include_x(-reach * 1.1)
            .include_x(reach * 1.1)
            .include_y(-reach * 1.1)
            .include_y(reach * 1.1)
            .height(ui.available_height().min(420.0))
            .show(ui, |plot| {
                for a in analyses {
                    let t = a.chain.tool_in_base();
                    let p = planar(&self.arm, a.polytope_zero());
                    plot.polygon(
                        Polygon::new("D_a0", PlotPoints::from(closed(&p, t, scale)))
                            .fill_color(Color32::from_rgba_unmultiplied(80, 160, 255, 30))
                            .stroke(Stroke::new(1.0, Color32::from_rgb(80, 160, 255))),
                    );
                    plot.line(
                        Line::new(
                            "r0",
                            PlotPoints::from(circle(t, a.iso_accel_zero.radius * scale)),
                        )
                        .color(Color32::YELLOW),
                    );
                }
            });
    }

    fn heatmap_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            egui::ComboBox::from_label("metric")
                .selected_text(self.state.metric.label())
                .show_ui(ui, |ui| {
                    for m in Metric::ALL {
                        ui.selectable_value(&mut self.state.metric, m, m.label());
                    }
                });
            if self.arm.dof() == 2 && !self.arm.has_orientation() {
                ui.selectable_value(&mut self.state.heatmap_space, Space::Joint, "joint space");
                ui.selectable_value(&mut self.state.heatmap_space, Space::Cartesian, "Cartesian");
            } else {
                let n = self.arm.dof();
                for (name, axis) in ["x joint", "y joint"].iter().zip(0..2) {
                    egui::ComboBox::from_label(*name)
                        .selected_text(format!("q{}", self.state.axes[axis] + 1))
                        .show_ui(ui, |ui| {
                            for j in 0..n {
                                ui.selectable_value(
                                    &mut self.state.axes[axis],
                                    j,
                                    format!("q{}", j + 1),
                                );
                            }
                        });
                }
            }
            ui.add(egui::Slider::new(&mut self.state.resolution, 16..=256).text("cells"));
        });
        self.ensure_heatmap(ui.ctx());
        let Some(h) = &self.heatmap else {
            ui.label("no map for this selection");
            return;
        };
        let (x0, x1) = (h.map.x[0], h.map.x[h.map.x.len() - 1]);
        let (y0, y1) = (h.map.y[0], h.map.y[h.map.y.len() - 1]);
        let dx = if h.map.x.len() > 1 {
            (x1 - x0) / (h.map.x.len() - 1) as f64
        } else {
            1.0
        };
        let dy = if h.map.y.len() > 1 {
            (y1 - y0) / (h.map.y.len() - 1) as f64
        } else {
            1.0
        };
        let size = egui::vec2((x1 - x0 + dx) as f32, (y1 - y0 + dy) as f32);
        let center = PlotPoint::new(0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let (lo, hi) = h.range;
        ui.horizontal(|ui| {
            ui.label(format!("{} {}", self.state.metric.label(), fmt(lo)));
            let (rect, _) = ui.allocate_exact_size(egui::vec2(160.0, 12.0), egui::Sense::hover());
            for k in 0..32 {
                let t = k as f32 / 32.0;
                let r = egui::Rect::from_min_max(
                    egui::pos2(rect.left() + t * rect.width(), rect.top()),
                    egui::pos2(rect.left() + (t + 1.0 / 32.0) * rect.width(), rect.bottom()),
                );
                ui.painter().rect_filled(r, 0.0, colormap(f64::from(t)));
            }
            ui.label(fmt(hi));
        });
        let marker = if h.map.space == Space::Joint {
            [
                self.state.q[self.state.axes[0]],
                self.state.q.get(self.state.axes[1]).copied().unwrap_or(0.0),
            ]
        } else {
            self.analysis
                .as_ref()
                .map_or([0.0, 0.0], |a| a.chain.tool_in_base())
        };
        let texture = h.texture.as_ref().map(|t| t.id());
        let resp = Plot::new("heatmap")
            .data_aspect(1.0)
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .height(ui.available_height().min(360.0))
            .x_axis_label(if h.map.space == Space::Joint {
                format!("q{} (rad)", self.state.axes[0] + 1)
            } else {
                "x (m)".to_owned()
            })
            .show(ui, |plot| {
                if let Some(t) = texture {
                    plot.image(PlotImage::new("map", t, center, size));
                }
                plot.points(
                    Points::new("arm", PlotPoints::from(vec![marker]))
                        .radius(5.0)
                        .color(Color32::RED),
                );
            });
        let nx = h.map.x.len();
        let cell_at = |p: PlotPoint| -> Option<usize> {
            let ix = ((p.x - x0 + 0.5 * dx) / dx).floor();
            let iy = ((p.y - y0 + 0.5 * dy) / dy).floor();
            (ix >= 0.0 && iy >= 0.0 && (ix as usize) < nx && (iy as usize) < h.map.y.len())
                .then(|| iy as usize * nx + ix as usize)
        };
        let mut jump = None;
        if let Some(pos) = resp.response.hover_pos() {
            let p = resp.transform.value_from_position(pos);
            if let Some(k) = cell_at(p) {
                let text = h.map.samples[k]
                    .map_or("out of reach".to_owned(), |s| fmt(self.state.metric.of(&s)));
                resp.response
                    .clone()
                    .on_hover_text_at_pointer(format!("{} = {text}", self.state.metric.label()));
                if resp.response.clicked() {
                    jump = h.map.configuration(k);
                }
            }
        }
        if let Some(q) = jump {
            self.set_q(&q);
        }
    }

    fn summary_ui(&mut self, ui: &mut egui::Ui) {
        self.ensure_summaries();
        let Some((_, own, reference)) = self.summaries.clone() else {
            return;
        };
        let torque = self.valid_design.sum_peak_torque();
        let ref_torque = self.state.reference.as_ref().map(Design::sum_peak_torque);
        egui::Grid::new("summary").striped(true).show(ui, |ui| {
            ui.label("");
            ui.label("this design");
            if reference.is_some() {
                ui.label("reference");
                ui.label("change");
            }
            ui.end_row();
            let row = |ui: &mut egui::Ui, k: &str, v: f64, r: Option<f64>| {
                ui.label(k);
                ui.label(fmt(v));
                if let Some(r) = r {
                    ui.label(fmt(r));
                    ui.label(pct(v, r));
                }
                ui.end_row();
            };
            row(
                ui,
                "ā0 (m/s²)",
                own.mean_iso_accel_zero,
                reference.map(|r| r.mean_iso_accel_zero),
            );
            row(
                ui,
                "āv (m/s²)",
                own.mean_iso_accel_max_speed,
                reference.map(|r| r.mean_iso_accel_max_speed),
            );
            row(
                ui,
                "global cost (s²/m)",
                own.global_cost.unwrap_or(f64::NAN),
                reference.and_then(|r| r.global_cost),
            );
            row(
                ui,
                "Σ peak torque (N·m)",
                torque,
                ref_torque.filter(|_| reference.is_some()),
            );
        });
        ui.horizontal(|ui| {
            if ui.button("Pin as reference").clicked() {
                self.state.reference = Some(self.valid_design.clone());
                self.summaries = None;
            }
            if self.state.reference.is_some() && ui.button("Unpin").clicked() {
                self.state.reference = None;
                self.summaries = None;
            }
        });
    }

    /// Open/save dialogs, and a typed path for scripted use.
    #[cfg(not(target_arch = "wasm32"))]
    fn native_file_ui(&mut self, ui: &mut egui::Ui) {
        let mut load: Option<std::path::PathBuf> = None;
        let mut save: Option<std::path::PathBuf> = None;
        ui.horizontal(|ui| {
            if ui.button("Open…").clicked() {
                load = rfd::FileDialog::new()
                    .add_filter("design", &["json"])
                    .pick_file();
            }
            if ui.button("Save as…").clicked() {
                save = rfd::FileDialog::new()
                    .add_filter("design", &["json"])
                    .set_file_name("design.json")
                    .save_file();
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("path");
            ui.add(egui::TextEdit::singleline(&mut self.file_path).desired_width(140.0))
                .labelled_by(label.id);
            if ui.button("Save").clicked() {
                save = Some(self.file_path.clone().into());
            }
            if ui.button("Load").clicked() {
                load = Some(self.file_path.clone().into());
            }
        });
        if let Some(path) = save {
            self.file_path = path.display().to_string();
            if let Err(e) = std::fs::write(&path, self.valid_design.to_json()) {
                self.import_error = Some(format!("{}: {e}", path.display()));
            }
        }
        if let Some(path) = load {
            self.file_path = path.display().to_string();
            match std::fs::read_to_string(&path) {
                Ok(text) => self.import(&text),
                Err(e) => self.import_error = Some(format!("{}: {e}", path.display())),
            }
        }
    }

    fn file_ui(&mut self, ui: &mut egui::Ui) {
        #[cfg(not(target_arch = "wasm32"))]
        self.native_file_ui(ui);
        #[cfg(target_arch = "wasm32")]
        ui.horizontal(|ui| {
            if ui.button("Download JSON").clicked() {
                crate::web::download("design.json", &self.valid_design.to_json());
            }
            if ui.button("Upload JSON").clicked() {
                crate::web::upload();
            }
            if ui.button("Copy share link").clicked() {
                let link = crate::web::share_link(&self.valid_design.to_json());
                ui.ctx().copy_text(link);
            }
        });
        #[cfg(target_arch = "wasm32")]
        if let Some(text) = crate::web::take_upload() {
            self.import(&text);
        }
        let label = ui.label("Paste a design (JSON) here, or drop a file on the window (native):");
        ui.add(
            egui::TextEdit::multiline(&mut self.import_text)
                .desired_rows(3)
                .desired_width(f32::INFINITY),
        )
        .labelled_by(label.id);
        if ui.button("Import").clicked() {
            let text = self.import_text.clone();
            self.import(&text);
        }
        if let Some(e) = &self.import_error {
            ui.colored_label(
                Color32::from_rgb(220, 60, 60),
                format!("Error: import failed, design kept: {e}"),
            );
        }
    }

    fn optimize_ui(&mut self, ui: &mut egui::Ui) {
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
        let running = self.run.as_ref().is_some_and(|r| r.optimizer.is_some());
        ui.horizontal(|ui| {
            if !running && ui.button("Run").clicked() {
                self.start_run();
            }
            if running {
                let paused = self.run.as_ref().is_some_and(|r| r.paused);
                if ui.button(if paused { "Resume" } else { "Pause" }).clicked() {
                    if let Some(r) = self.run.as_mut() {
                        r.paused = !r.paused;
                    }
                }
                if ui.button("Cancel").clicked() {
                    self.discard_run();
                }
            }
        });
        let Some(run) = &self.run else { return };
        if let Some(e) = &run.error {
            ui.colored_label(Color32::from_rgb(220, 60, 60), format!("Error: {e}"));
        }
        let (progress, history): (f64, Vec<f64>) = match (&run.optimizer, &run.report) {
            (Some(o), _) => (o.progress(), o.history().to_vec()),
            (None, Some(r)) => (1.0, r.history.clone()),
            _ => (0.0, Vec::new()),
        };
        ui.add(egui::ProgressBar::new(progress as f32).show_percentage());
        let pts: Vec<[f64; 2]> = history
            .iter()
            .enumerate()
            .map(|(i, v)| [i as f64, *v])
            .collect();
        Plot::new("cost")
            .height(120.0)
            .x_axis_label("iteration")
            .show(ui, |plot| {
                plot.line(Line::new("objective", PlotPoints::from(pts)));
            });
        if let Some(r) = &run.report {
            ui.label(format!(
                "{} iterations: ā0 {} -> {} m/s², āv {} -> {} m/s², Σ torque {} N·m, violation {:.1e}",
                r.iterations,
                fmt(r.before.summary.mean_iso_accel_zero),
                fmt(r.after.summary.mean_iso_accel_zero),
                fmt(r.before.summary.mean_iso_accel_max_speed),
                fmt(r.after.summary.mean_iso_accel_max_speed),
                fmt(r.design.sum_peak_torque()),
                r.constraint_violation
            ));
            ui.horizontal(|ui| {
                if ui.button("Apply").clicked() {
                    self.apply_run();
                }
                if ui.button("Discard").clicked() {
                    self.discard_run();
                }
            });
        }
    }

    /// Starts an optimization from the shown design with the panel's settings.
    pub fn start_run(&mut self) {
        let start = self.valid_design.clone();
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
                objective: if s.objective_paper_cost {
                    Objective::PaperCost
                } else {
                    Objective::default_iso_accel()
                },
                report_resolution: 128,
                ..OptimizeOptions::default()
            };
            Optimizer::new(&start, &c, &options)
        });
        self.run = Some(match result {
            Ok(o) => OptimizeRun {
                optimizer: Some(o),
                start,
                paused: false,
                worst_ui_ms: 0.0,
                report: None,
                error: None,
            },
            Err(e) => OptimizeRun {
                optimizer: None,
                start,
                paused: false,
                worst_ui_ms: 0.0,
                report: None,
                error: Some(e.to_string()),
            },
        });
    }

    /// Keeps the optimized design (undo returns to the start) and pins the start as reference.
    pub fn apply_run(&mut self) {
        if let Some(run) = self.run.take() {
            if let Some(r) = run.report {
                self.valid_design = run.start.clone();
                self.state.reference = Some(run.start);
                self.summaries = None;
                let _ = self.set_design(r.design);
            }
        }
    }

    /// Drops the run and returns to the start.
    pub fn discard_run(&mut self) {
        if let Some(run) = self.run.take() {
            if let Ok(arm) = Arm::try_new(&run.start) {
                self.accept(run.start, arm);
            }
        }
    }

    /// Runs the optimizer to the end (tests and scripts).
    pub fn run_optimizer_to_end(&mut self) {
        while self.run.as_ref().is_some_and(|r| r.optimizer.is_some()) {
            self.drive_optimizer();
        }
    }

    fn frame_time_ui(&self, ctx: &egui::Context) {
        if !self.state.show_frame_time {
            return;
        }
        let n = self.frame_ms.len().max(1) as f32;
        let mean = self.frame_ms.iter().sum::<f32>() / n;
        let worst = self.frame_ms.iter().copied().fold(0.0, f32::max);
        egui::Area::new(egui::Id::unique("frame-time"))
            .anchor(egui::Align2::RIGHT_BOTTOM, egui::vec2(-8.0, -8.0))
            .show(ctx, |ui| {
                ui.label(
                    egui::RichText::new(format!(
                        "update {:.1} ms · frame {:.1} ms (worst {:.1})",
                        self.ui_ms, mean, worst
                    ))
                    .monospace()
                    .small(),
                );
            });
    }
}

impl eframe::App for ExplorerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let t0 = Instant::now();
        let ctx = ui.ctx().clone();
        let dt = ctx.input(|i| i.unstable_dt) * 1000.0;
        self.frame_ms.push_back(dt);
        if self.frame_ms.len() > 120 {
            self.frame_ms.pop_front();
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
        let mut changed = false;
        egui::Panel::left("design")
            .resizable(true)
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.heading("Design");
                    changed = self.design_ui(ui);
                    ui.separator();
                    ui.heading("Configuration");
                    self.configuration_ui(ui);
                });
            });
        self.commit_edits(changed);
        egui::Panel::right("summary")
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
        egui::CentralPanel::default().show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.columns(2, |cols| {
                    cols[0].heading("Arm and acceleration polytopes");
                    self.arm_view_ui(&mut cols[0]);
                    cols[1].heading("Heatmap");
                    self.heatmap_ui(&mut cols[1]);
                });
                ui.heading("Polytopes over the workspace");
                self.workspace_view_ui(ui);
            });
        });
        self.frame_time_ui(&ctx);
        self.ui_ms = t0.elapsed().as_secs_f32() * 1000.0;
        if let Some(run) = self.run.as_mut().filter(|r| r.optimizer.is_some()) {
            run.worst_ui_ms = run.worst_ui_ms.max(self.ui_ms);
        }
        crate::publish_snapshot(self.snapshot());
        if self
            .run
            .as_ref()
            .is_some_and(|r| r.optimizer.is_some() && !r.paused)
        {
            ctx.request_repaint();
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.state);
    }
}
