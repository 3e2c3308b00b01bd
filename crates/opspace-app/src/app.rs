//! The explorer: one [`Session`] (every arm, planar or spatial) and the panels around
//! it. A frame reads as: step the optimizers and take dropped files → apply their edits →
//! refresh the panels' caches within the frame budget → draw every panel from the
//! read-only session, collecting the edits the user asks for → apply them (they show
//! from the next frame, which is requested at once).

use egui::Color32;
use opspace::model::AnyDesign;
use opspace::{Design, DesignError, Figure, Space, Summary};
use serde::{Deserialize, Serialize};
use web_time::Instant;

use crate::instrumentation::{Instrumentation, Snapshot};
use crate::panels::space_view::Overlays;
use crate::panels::summary::{PinRequest, Reference, Shown, Subject};
use crate::panels::{
    ArmView, CapabilityPanel, ConfigurationPanel, DesignPanel, FileError, FilePanel, HeatmapPanel,
    HeatmapSettings, OptimizePanel, RobotPanel, SummaryPanel, WorkspaceView,
};
use crate::session::{Edit, Kept, Session};

/// The persisted part of the explorer (eframe's storage).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct State {
    /// The session: the arm shown, where it came from, its edits, q and the reference.
    /// (Read under its old name too: a kept robot of an older version comes back.)
    #[serde(alias = "robot")]
    pub session: Option<Kept>,
    /// The heatmap's figure.
    pub figure: Figure,
    /// Heatmap over joints or over the tool's plane.
    pub heatmap_space: Space,
    /// Heatmap cells per axis.
    pub resolution: usize,
    /// The two joints of a joint-space heatmap.
    pub axes: [usize; 2],
    /// A log colour scale for κ and the local cost.
    pub log_colour: bool,
    /// Show the frame-time overlay.
    pub show_frame_time: bool,
    /// An older version's planar design, configuration and reference: read when there is
    /// no `session`, never written.
    #[serde(rename = "design", skip_serializing)]
    pub legacy_design: Option<Design>,
    /// See `legacy_design`.
    #[serde(rename = "q", skip_serializing)]
    pub legacy_q: Vec<f64>,
    /// See `legacy_design`.
    #[serde(rename = "reference", skip_serializing)]
    pub legacy_reference: Option<Design>,
}

impl Default for State {
    fn default() -> Self {
        let heatmap = HeatmapSettings::default();
        Self {
            session: None,
            figure: heatmap.figure,
            heatmap_space: heatmap.space,
            resolution: heatmap.resolution,
            axes: heatmap.axes,
            log_colour: heatmap.log_colour,
            show_frame_time: true,
            legacy_design: None,
            legacy_q: Vec::new(),
            legacy_reference: None,
        }
    }
}

impl State {
    /// The state of a session on `design` at `q`.
    #[must_use]
    pub fn on(design: impl Into<AnyDesign>, q: Vec<f64>) -> Self {
        Self {
            session: Some(Kept {
                design: design.into().to_json(),
                q,
                ..Kept::default()
            }),
            ..Self::default()
        }
    }

    /// The session it keeps: `session`, else an older version's planar design, else none.
    fn into_kept(self) -> Option<Kept> {
        let Self {
            session,
            legacy_design,
            legacy_q,
            legacy_reference,
            ..
        } = self;
        session.or_else(|| {
            legacy_design.map(|d| Kept {
                design: d.to_json(),
                q: legacy_q,
                reference: legacy_reference.as_ref().map(Design::to_json),
                ..Kept::default()
            })
        })
    }
}

/// The summary panel's view of the session: the design (its planar arm, for the paper's
/// two-link Cartesian averages) and the pinned reference.
fn subjects(session: &Session) -> (Subject<'_>, Option<Reference<'_>>) {
    let own = Subject {
        key: (0, session.revision()),
        chain: session.chain(),
        planar: session.arm(),
        sum_peak_torque: session.design().sum_peak_torque(),
    };
    let reference = session.reference().map(|p| Reference {
        subject: Subject {
            key: (1, session.reference_revision()),
            chain: p.placed().chain(),
            planar: session.reference_arm(),
            sum_peak_torque: p.design().sum_peak_torque(),
        },
        name: p.design().name(),
        same_design: p.design() == session.design(),
    });
    (own, reference)
}

/// A joint-box summary (a robot's), if that is what `shown` is.
fn joint_box(shown: Option<Shown>) -> Option<opspace::workspace::chain::BoxSummary> {
    match shown? {
        Shown::Box(b) => Some(b),
        Shown::Cartesian(_) => None,
    }
}

/// The session on the paper's Fig. 5 design at its home configuration: the explorer's
/// first and fallback arm.
fn paper_session() -> Session {
    match Session::preset("khatib-burdick-1986-initial") {
        Ok(s) => s,
        // Only if the built-in preset were invalid, which the core's tests rule out.
        Err(e) => panic!("the paper's design is invalid: {e}"),
    }
}

/// The panels: those of every arm, then those of a planar arm and of a chain.
#[derive(Default)]
struct Panels {
    file: FilePanel,
    configuration: ConfigurationPanel,
    /// The workspace summary of the arm and of its pinned reference.
    summary: SummaryPanel,
    design: DesignPanel,
    arm_view: ArmView,
    heatmap: HeatmapPanel,
    /// Where in space the arm is strong: a slice of its capability map.
    capability: CapabilityPanel,
    workspace_view: WorkspaceView,
    optimize: OptimizePanel,
    /// A robot's source, tip link and task.
    robot: RobotPanel,
    /// The arm the panels show ([`Session::arm_id`]): another resets what is the arm's own
    /// (the camera, the fields being typed, the heatmap's joints).
    arm: u64,
}

/// The explorer application.
pub struct ExplorerApp {
    session: Session,
    panels: Panels,
    /// Why the stored session was not restored, if it was not.
    restore_error: Option<DesignError>,
    instrumentation: Instrumentation,
    /// A pointer button is held (a drag may be in progress).
    pointer_down: bool,
    /// The keyboard-shortcut overlay (`?`) is open.
    show_help: bool,
    /// The session revision the page URL's fragment holds, and when the next write is
    /// due (seconds of egui's clock): the fragment follows every accepted edit, debounced.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    url: (u64, Option<f64>),
    /// Where to write the [`ExplorerApp::snapshot`] after each frame (native smoke test).
    snapshot_path: Option<std::path::PathBuf>,
    /// The state as last saved.
    saved: Option<State>,
}

impl Default for ExplorerApp {
    fn default() -> Self {
        Self::with_state(State::default())
    }
}

impl ExplorerApp {
    /// An explorer on `state`, falling back to the paper's initial design (and saying
    /// why) if its session is refused.
    #[must_use]
    pub fn with_state(state: State) -> Self {
        let heatmap = HeatmapSettings {
            figure: state.figure,
            space: state.heatmap_space,
            resolution: state.resolution,
            axes: state.axes,
            log_colour: state.log_colour,
            ..HeatmapSettings::default()
        };
        let show_overlay = state.show_frame_time;
        let (session, restore_error) = match state.into_kept().map(|k| Session::restore(&k)) {
            None => (paper_session(), None),
            Some(Ok(s)) => (s, None),
            Some(Err(e)) => (paper_session(), Some(e)),
        };
        let mut app = Self {
            session,
            panels: Panels::default(),
            restore_error,
            instrumentation: Instrumentation::default(),
            pointer_down: false,
            show_help: false,
            url: (0, None),
            snapshot_path: None,
            saved: None,
        };
        app.panels.heatmap.settings = heatmap;
        app.panels.arm = app.session.arm_id();
        app.instrumentation.show_overlay = show_overlay;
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
        // The meshes uploaded with a kept robot, before its session draws it.
        #[cfg(target_arch = "wasm32")]
        crate::web::restore_uploads();
        #[allow(unused_mut)]
        let mut app = Self::with_state(state);
        #[cfg(target_arch = "wasm32")]
        {
            // The URL wins on load (unless it holds the design the kept session shows:
            // that keeps where a robot came from); from then on the fragment follows.
            if let Some(link) = crate::web::design_from_url() {
                app.open_link(link);
            }
            if let Some(name) = crate::web::preset_from_url() {
                app.start_on_preset(&name);
            }
            app.url.0 = app.session.revision();
            crate::web::watch_hash();
        }
        app
    }

    /// Draws the robot's meshes through the GPU's depth buffer (or, `false`, sorted on the
    /// CPU, the default): the 3-D view's "depth buffer (GPU)" toggle.
    pub fn set_depth_buffer(&mut self, on: bool) {
        self.panels.arm_view.space.depth_buffer = on;
    }

    /// The persisted state of the session and the panels.
    #[must_use]
    pub fn state(&self) -> State {
        let h = &self.panels.heatmap.settings;
        State {
            session: Some(self.session.kept()),
            figure: h.figure,
            heatmap_space: h.space,
            resolution: h.resolution,
            axes: h.axes,
            log_colour: h.log_colour,
            show_frame_time: self.instrumentation.show_overlay,
            ..State::default()
        }
    }

    /// The design on display, planar or spatial, as its JSON (what a link holds).
    #[must_use]
    pub fn shown_json(&self) -> String {
        self.session.design().to_json()
    }

    /// Whether `text` is the design on display (in either form).
    #[must_use]
    pub fn shows(&self, text: &str) -> bool {
        AnyDesign::from_json(text).is_ok_and(|d| &d == self.session.design())
    }

    /// Opens the design a link holds, unless it is the one shown (that keeps where a robot
    /// came from); a link that cannot be decoded is said in the file panel's status line
    /// and the design is kept.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    fn open_link(&mut self, link: Result<String, String>) {
        match link {
            Ok(text) if self.shows(&text) => {}
            Ok(text) => self.import(&text),
            Err(why) => self.panels.file.failed(FileError::Io {
                path: "the link".into(),
                message: format!("{why}; the design is kept"),
            }),
        }
    }

    /// The session: design, configuration, reference and history.
    #[must_use]
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The planar design on display, if the arm shown is planar.
    #[must_use]
    pub fn design(&self) -> Option<&Design> {
        self.session.planar()
    }

    /// The analysis at the configuration shown.
    #[must_use]
    pub fn analysis(&self) -> Option<&opspace::Analysis<opspace::dynamics::chain::Kinematics>> {
        self.session.analysis()
    }

    /// The 3-D view's camera (after the first frame of a spatial arm).
    #[must_use]
    pub fn camera(&self) -> Option<crate::panels::space_view::Camera> {
        self.panels.arm_view.space.camera()
    }

    /// The summary panel (the pinned reference's summary too).
    #[must_use]
    pub fn summary_panel(&self) -> &SummaryPanel {
        &self.panels.summary
    }

    /// The heatmap.
    #[must_use]
    pub fn heatmap(&self) -> &HeatmapPanel {
        &self.panels.heatmap
    }

    /// The capability map's slice.
    #[must_use]
    pub fn capability(&self) -> &CapabilityPanel {
        &self.panels.capability
    }

    /// The capability slice's settings (from the next frame).
    pub fn capability_settings_mut(
        &mut self,
    ) -> &mut crate::panels::capability::CapabilitySettings {
        &mut self.panels.capability.settings
    }

    /// The 3-D view's rectangle and the box of the arm and polytopes it drew (points).
    #[must_use]
    pub fn drawn_bounds(&self) -> Option<[egui::Rect; 2]> {
        self.panels.arm_view.space.drawn_bounds
    }

    /// How many mesh triangles the 3-D view drew in the last frame (front faces).
    #[must_use]
    pub fn mesh_triangles(&self) -> usize {
        self.panels.arm_view.space.mesh_triangles
    }

    /// Where the 3-D view drew the tool (points).
    #[must_use]
    pub fn tool_on_screen(&self) -> Option<egui::Pos2> {
        self.panels.arm_view.space.tool_on_screen
    }

    /// The workspace summary of a planar arm: the paper's Cartesian averages of a two-link
    /// arm, the joint box's otherwise.
    #[must_use]
    pub fn summary(&self) -> Option<Summary> {
        self.panels.summary.value().map(|s| s.summary())
    }

    /// The joint-box summary so far (a spatial arm's, or a planar arm's off two links).
    #[must_use]
    pub fn box_summary(&self) -> Option<opspace::workspace::chain::BoxSummary> {
        joint_box(self.panels.summary.value())
    }

    /// Why the last edit of the robot (a tip, a task, a preset) or the last import was
    /// refused: what the status lines of a spatial arm's panels say.
    #[must_use]
    pub fn robot_error(&self) -> Option<String> {
        let p = &self.panels;
        p.robot
            .error
            .as_ref()
            .or(p.file.error.as_ref())
            .map(ToString::to_string)
    }

    /// Opens a built-in design by name, planar or spatial. An unknown name is said in the
    /// robot panel's status line and changes nothing.
    pub fn open_preset_named(&mut self, name: &str) {
        match opspace::model::all_preset_names()
            .into_iter()
            .find(|p| *p == name)
        {
            Some(p) => self.apply_edit(Edit::Preset(p)),
            None => {
                self.panels.robot.error = Some(FileError::Design(DesignError::Invalid {
                    field: "preset".into(),
                    reason: format!("{name} is no built-in design"),
                }));
            }
        }
    }

    /// Starts on a built-in design instead of the kept session (`--preset`, `#preset=`): a
    /// fresh history, with no undo step back to an arm the user did not see this time. An
    /// unknown name is said in the robot panel's status line and the session kept.
    pub fn start_on_preset(&mut self, name: &str) {
        match Session::preset(name) {
            Ok(s) => {
                self.session = s;
                self.restore_error = None;
            }
            Err(e) => self.panels.robot.error = Some(FileError::Design(e)),
        }
    }

    /// Opens `text` (a URDF, or a design file of either form) as the file panel opens a
    /// dropped file; `label` names it (a URDF's path, natively, is where its meshes are
    /// looked for).
    pub fn open_text(&mut self, text: &str, label: &str) {
        if let Some(edit) = self.panels.file.import(text, label) {
            self.apply_edit(edit);
        }
    }

    /// Imports a URDF (`label` names it in messages) to the core's default tip; a URDF the
    /// core refuses leaves the shown design and says why in one line.
    pub fn import_urdf(&mut self, text: &str, label: &str) {
        self.apply_edit(Edit::Urdf {
            text: text.to_owned(),
            label: label.to_owned(),
        });
    }

    /// Writes the JSON snapshot to `path` after every frame (for scripted tests).
    pub fn write_snapshots_to(&mut self, path: std::path::PathBuf) {
        self.snapshot_path = Some(path);
    }

    /// Why the design in the fields (or the stored session) is not the one shown.
    #[must_use]
    pub fn design_error(&self) -> Option<String> {
        self.session.error().map(|e| e.to_string()).or_else(|| {
            self.restore_error
                .as_ref()
                .map(|e| format!("stored design rejected: {e}"))
        })
    }

    /// What the file panel's status line says of the last action that worked.
    #[must_use]
    pub fn file_status(&self) -> Option<&str> {
        self.panels.file.done.as_deref()
    }

    /// Whether the keyboard-shortcut overlay is open.
    #[must_use]
    pub fn help_shown(&self) -> bool {
        self.show_help
    }

    /// Why the last import, load or save failed.
    #[must_use]
    pub fn import_error(&self) -> Option<String> {
        self.panels.file.error.as_ref().map(FileError::to_string)
    }

    /// Puts `text` in the import box.
    pub fn set_import_text(&mut self, text: &str) {
        text.clone_into(&mut self.panels.file.import_text);
    }

    /// What the heatmap shows.
    #[must_use]
    pub fn heatmap_settings(&self) -> &HeatmapSettings {
        &self.panels.heatmap.settings
    }

    /// Changes what the heatmap shows (from the next frame).
    pub fn heatmap_settings_mut(&mut self) -> &mut HeatmapSettings {
        &mut self.panels.heatmap.settings
    }

    /// Carries out `edit` on the session.
    ///
    /// # Errors
    /// As [`Session::apply`]: the design is then unchanged.
    pub fn apply(&mut self, edit: Edit) -> Result<(), DesignError> {
        let opens = matches!(
            edit,
            Edit::Fields(_) | Edit::Open(_) | Edit::Urdf { .. } | Edit::Preset(_)
        );
        if opens {
            self.restore_error = None;
        }
        let new_arm = matches!(edit, Edit::Preset(_) | Edit::Urdf { .. });
        let result = self.session.apply(edit);
        if new_arm && result.is_ok() {
            // Another arm: an old file error is no longer about it.
            self.panels.file.error = None;
        }
        result
    }

    /// Carries out `edit`; a refusal goes where the user looks for it: a field edit's
    /// beside its field (the session keeps it), an opened file's or URDF's in the file
    /// panel's status line, any other in the robot panel's (a spatial arm) or the log.
    pub fn apply_edit(&mut self, edit: Edit) {
        let quiet = matches!(edit, Edit::EndGesture);
        let (fields, opened) = match &edit {
            Edit::Fields(_) => (true, None),
            Edit::Open(_) => (false, Some(None)),
            Edit::Urdf { label, .. } => (false, Some(Some(label.clone()))),
            _ => (false, None),
        };
        match self.apply(edit) {
            Ok(()) if quiet => {}
            Ok(()) => self.panels.robot.error = None,
            Err(_) if fields => {}
            Err(e) => match opened {
                Some(Some(label)) => self.panels.file.failed(FileError::In {
                    source: label,
                    error: e,
                }),
                Some(None) => self.panels.file.failed(FileError::Design(e)),
                None if self.session.planar().is_none() => {
                    self.panels.robot.error = Some(FileError::Design(e));
                }
                None => log::warn!("edit refused, design kept: {e}"),
            },
        }
    }

    /// Imports a design from JSON text (either form) or a URDF (by its leading `<`); on
    /// error keeps the design and says why in the file panel.
    pub fn import(&mut self, text: &str) {
        if let Some(edit) = self.panels.file.import(text, "the import box") {
            self.apply_edit(edit);
        }
    }

    /// Sets the configuration (rad); refused (and logged) unless one finite value per
    /// joint.
    pub fn set_q(&mut self, q: &[f64]) {
        self.apply_edit(Edit::SetQ(q.to_vec()));
    }

    /// Starts the study of the arm shown (the paper's for a planar arm, the scaling one
    /// for a robot) with the panel's settings, as its Optimize button does.
    pub fn start_run(&mut self) {
        self.panels.optimize.start(&self.session);
    }

    /// Starts the trade-off sweep of the arm shown with the panel's settings, as its Sweep
    /// button does.
    pub fn start_sweep(&mut self) {
        self.panels.optimize.start_sweep(&self.session);
    }

    /// The settings of a robot's scaling study.
    pub fn scaling_settings_mut(&mut self) -> &mut crate::panels::scaling::ScalingSettings {
        &mut self.panels.optimize.scaling.settings
    }

    /// Runs the study's run and sweep to the end, showing what they found (tests and
    /// scripts).
    pub fn run_optimizer_to_end(&mut self) {
        let edits = self.panels.optimize.drive(&self.session, true);
        self.apply_all(edits);
    }

    /// Keeps the optimized design (undo returns to the start); the user's reference stays
    /// pinned, else the start is.
    pub fn apply_run(&mut self) {
        let edits = self.panels.optimize.apply(&self.session);
        self.apply_all(edits);
        // The optimizer's design replaces what any old file error was about.
        self.panels.file.error = None;
    }

    /// The finished run's report of a robot's scaling study.
    #[must_use]
    pub fn scaling_report(&self) -> Option<&opspace::optimize::scaling::ScalingReport> {
        self.panels.optimize.scaling.report()
    }

    /// The sweep's points of the arm's study: (Σ Γ̄0, ā0, āv) of each budget's best design.
    #[must_use]
    pub fn sweep_points(&self) -> Vec<[f64; 3]> {
        self.panels.optimize.sweep_points(&self.session)
    }

    /// Loads the sweep's point `k`, as a click on it does.
    pub fn pick_sweep_point(&mut self, k: usize) {
        if let Some(edit) = self.panels.optimize.pick_sweep_point(&self.session, k) {
            self.apply_edit(edit);
        }
    }

    fn apply_all(&mut self, edits: Vec<Edit>) {
        for edit in edits {
            self.apply_edit(edit);
        }
    }

    /// The figures on display, for scripted tests.
    #[must_use]
    pub fn snapshot_values(&self) -> Snapshot {
        let session = &self.session;
        let a = session.analysis();
        let s = self.summary();
        let p = &self.panels;
        let at = |p: Option<egui::Pos2>| p.map(|p| [p.x, p.y]);
        let chain = session
            .design()
            .joints()
            .map(|d| crate::instrumentation::JointsSnapshot {
                name: d.name.clone(),
                joints: session.chain().dof(),
                task_dim: session.chain().task_dim(),
                tip: session.tip().map(str::to_owned),
                mesh_triangles: p.arm_view.space.mesh_triangles,
                q: session.q().to_vec(),
                iso_accel_zero: a.map(|a| a.iso_accel_zero.radius),
                iso_accel_max_speed: a.map(|a| a.iso_accel_max_speed.radius),
                error: self.robot_error(),
                status: p.file.done.clone(),
                joint_slider: at(p.configuration.joint_slider),
                file_button: at(p.file.file_button),
                folder_button: at(p.file.folder_button),
                summary: self.box_summary(),
                gravity_slider: at(p.design.fields.gravity_slider),
                gravity: d.gravity,
                reference: session.reference().map(|r| r.design().name().to_owned()),
                reference_iso_accel_zero: session
                    .reference()
                    .and_then(|r| r.placed().analysis())
                    .map(|a| a.iso_accel_zero.radius),
                reference_drawn: p.arm_view.space.reference_drawn,
                history: [session.can_undo(), session.can_redo()],
                pin_button: at(p.summary.pin_button),
                optimizer: p.optimize.snapshot(session),
            });
        Snapshot {
            chain,
            design: session.planar().cloned(),
            q: session.q().to_vec(),
            design_error: self.design_error(),
            import_error: self.import_error(),
            iso_accel_zero: a.map(|a| a.iso_accel_zero.radius),
            iso_accel_max_speed: a.map(|a| a.iso_accel_max_speed.radius),
            mean_iso_accel_zero: s.map(|s| s.mean_iso_accel_zero),
            mean_iso_accel_max_speed: s.map(|s| s.mean_iso_accel_max_speed),
            frames: self.instrumentation.stats().clone(),
            revision: session.revision(),
            in_gesture: session.in_gesture(),
            run_button: at(p.optimize.paper.buttons.optimize),
            share_button: at(p.file.share_button),
            gravity_slider: at(p.design.fields.gravity_slider),
            optimizer: Some(p.optimize.snapshot(session)),
            capability: p.capability.snapshot(session),
            export: {
                let e = &self.panels.arm_view.plane.export;
                let items: serde_json::Map<String, serde_json::Value> = e
                    .item_buttons
                    .iter()
                    .map(|(name, p)| (name.clone(), serde_json::json!([p.x, p.y])))
                    .collect();
                serde_json::json!({
                    "menu": e.menu_button.map(|p| [p.x, p.y]),
                    "items": items,
                    "status": e.status.as_ref().map(|s| match s {
                        Ok(done) => done.clone(),
                        Err(e) => format!("Error: {e}"),
                    }),
                })
            },
        }
    }

    /// A JSON snapshot of the design and the metrics on display (the tests' seam).
    #[must_use]
    pub fn snapshot(&self) -> String {
        serde_json::to_string(&self.snapshot_values()).unwrap_or_else(|e| {
            log::error!("snapshot not serialisable: {e}");
            String::new()
        })
    }

    /// Refreshes the caches of the summary, the heatmap and the workspace view for the
    /// session as it now is; returns whether refinement remains.
    fn refresh(&mut self, ctx: &egui::Context) -> bool {
        use crate::panels::{heatmap, summary};
        let t0 = Instant::now();
        let p = &mut self.panels;
        let opened = std::mem::take(&mut p.file.opened);
        if p.arm != self.session.arm_id() {
            p.arm = self.session.arm_id();
            // The file panel's "opened …" or "saved …" spoke of the arm before, unless the
            // panel opened this one.
            if !opened {
                p.file.done = None;
            }
            // Another arm: its own camera, fields and optimizer.
            p.design = DesignPanel::default();
            p.arm_view.reframe();
            // Joints 2 and 3 of a robot (joint 1 turns the whole arm about gravity, which
            // changes no figure of a position task), joints 1 and 2 of a planar arm.
            let n = self.session.chain().dof();
            let mut settings = p.heatmap.settings.clone();
            settings.axes = if self.session.planar().is_none() && n > 2 {
                [1, 2]
            } else {
                [0, 1]
            };
            // The old arm's map is not shown while the new one's first level computes.
            p.heatmap = HeatmapPanel::with(settings);
            // A run or a sweep of the last arm would show its designs on this one.
            p.optimize.paper.stop();
            p.optimize.scaling.stop();
        }
        // A held slider, or an optimizer showing a new iterate each frame: the summary
        // shows its quick figures and refines once the design holds still; a third of the
        // budgets while the pointer is held (the frame of a drag first).
        let live = self.session.in_gesture() || self.pointer_down || p.optimize.is_stepping();
        let share = if self.pointer_down { 1.0 / 3.0 } else { 1.0 };
        let (own, reference) = subjects(&self.session);
        let mut more = p
            .summary
            .refresh(own, reference, live, share * summary::REFINE_BUDGET_MS);
        let budget = share * heatmap::REFINE_BUDGET_MS;
        more |= p.heatmap.refresh(ctx, &self.session, budget);
        // The capability map last, and only while nothing else is live (a drag, an
        // optimizer's run): it waits rather than slow them.
        if !live {
            more |= p.capability.refresh(
                ctx,
                &self.session,
                crate::panels::capability::REFINE_BUDGET_MS,
            );
        }
        p.workspace_view.refresh(&self.session);
        self.instrumentation
            .add_compute_ms(t0.elapsed().as_secs_f32() * 1000.0);
        more
    }

    /// Draws every panel from the session; returns the edits the user asked for. The
    /// layout is one for every arm: the design and the configuration on the left, the
    /// workspace summary, the file and the optimizer on the right, the arm view (2-D for a
    /// planar arm, 3-D for a chain) and the heatmap in the centre.
    fn panels_ui(&mut self, ui: &mut egui::Ui) -> Vec<Edit> {
        let Self {
            session,
            panels,
            restore_error,
            instrumentation,
            ..
        } = self;
        let session = &*session;
        let p = panels;
        let planar = session.planar().is_some();
        let mut edits = Vec::new();
        // The panels draw no background of their own: the canvas is cleared to the panel
        // colour (`clear_color`), which saves the software rasteriser a whole screen of fill
        // per frame.
        let side = egui::Frame::side_top_panel(ui.style()).fill(Color32::TRANSPARENT);
        let central = egui::Frame::central_panel(ui.style()).fill(Color32::TRANSPARENT);
        egui::Panel::right("summary")
            .frame(side)
            .resizable(true)
            .default_size(if planar { 360.0 } else { 430.0 })
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.heading("Workspace summary");
                    let (own, reference) = subjects(session);
                    let units = if session.chain().task_dim() > 3 {
                        "weighted m/s²"
                    } else {
                        "m/s²"
                    };
                    edits.extend(p.summary.ui(ui, own, reference, units).map(|r| match r {
                        PinRequest::Pin => Edit::Pin(Some(Box::new(session.design().clone()))),
                        PinRequest::Unpin => Edit::Pin(None),
                    }));
                    ui.separator();
                    ui.heading("File");
                    edits.extend(p.file.ui(ui, session));
                    ui.separator();
                    edits.extend(p.optimize.ui(ui, session));
                    ui.checkbox(&mut instrumentation.show_overlay, "frame-time overlay");
                });
            });
        egui::Panel::left("design")
            .frame(side)
            .resizable(true)
            .default_size(390.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    if let Some(e) = restore_error.as_ref() {
                        ui.colored_label(
                            crate::draw::palette::ERROR,
                            format!("Error: stored design rejected: {e}"),
                        );
                    }
                    if !planar {
                        ui.heading("Robot");
                        edits.extend(p.robot.ui(ui, session));
                        ui.separator();
                    }
                    ui.heading("Design");
                    edits.extend(p.design.ui(ui, session));
                    ui.separator();
                    ui.heading("Configuration");
                    edits.extend(p.configuration.ui(ui, session));
                });
            });
        egui::CentralPanel::default().frame(central).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                let cloud = p.summary.cloud();
                if !planar {
                    // The 3-D view wants the width; the heatmap goes below it.
                    let slice = p.capability.spatial_slice(session);
                    let extra = Overlays {
                        cloud,
                        slice: slice.as_ref(),
                    };
                    edits.extend(p.arm_view.ui(ui, session, extra));
                    if let Some(metres) = p.arm_view.space.slice_moved.take() {
                        p.capability.move_plane(session, metres);
                    }
                    ui.heading("Heatmap");
                    edits.extend(p.heatmap.ui(ui, session));
                    ui.heading("Capability map: where the arm is strong");
                    edits.extend(p.capability.ui(ui, session));
                    return;
                }
                // Two columns of a fixed width each: a plot's own bounds never widen them.
                let column = (ui.available_width() - ui.spacing().item_spacing.x) / 2.0;
                ui.horizontal_top(|ui| {
                    ui.vertical(|ui| {
                        ui.set_width(column);
                        edits.extend(p.arm_view.ui(ui, session, Overlays::default()));
                    });
                    ui.vertical(|ui| {
                        ui.set_width(column);
                        ui.heading("Heatmap");
                        edits.extend(p.heatmap.ui(ui, session));
                    });
                });
                ui.heading("Polytopes over the workspace");
                p.workspace_view.ui(ui, session);
                ui.heading("Capability map: where the arm is strong");
                edits.extend(p.capability.ui(ui, session));
            });
        });
        edits
    }

    /// The page URL as the session: a link pasted into the address bar loads its design
    /// (a broken one is said, and the design kept), and the fragment follows every
    /// accepted edit half a second after the last (not during a drag).
    #[cfg(target_arch = "wasm32")]
    fn follow_url(&mut self, ctx: &egui::Context) {
        const DEBOUNCE_S: f64 = 0.5;
        if let Some(hash) = crate::web::take_hash() {
            if let Some(name) = hash.strip_prefix("#preset=") {
                // As the Presets menu opens it (an edit that Undo takes back).
                match opspace::model::all_preset_names()
                    .into_iter()
                    .find(|n| *n == name)
                {
                    Some(preset) => self.apply_edit(Edit::Preset(preset)),
                    None => {
                        let why = format!("the link names no built-in design \"{name}\"");
                        self.open_link(Err(why));
                    }
                }
            } else if let Some(link) = crate::link::design_of_fragment(&hash) {
                self.open_link(link);
            }
        }
        let now = ctx.input(|i| i.time);
        let revision = self.session.revision();
        let (written, due) = self.url;
        if revision == written || self.session.in_gesture() {
            return;
        }
        match due {
            None => {
                self.url.1 = Some(now + DEBOUNCE_S);
                ctx.request_repaint_after(std::time::Duration::from_secs_f64(DEBOUNCE_S));
            }
            Some(t) if now >= t => {
                crate::web::set_url_design(&self.shown_json());
                self.url = (revision, None);
            }
            Some(t) => ctx.request_repaint_after(std::time::Duration::from_secs_f64(t - now)),
        }
    }

    /// The keyboard shortcuts (`?` lists them): Ctrl+Z undo, Ctrl+Shift+Z or Ctrl+Y redo,
    /// `?` the help overlay. Not while a text box has the keyboard: there Ctrl+Z undoes
    /// the typing.
    fn shortcuts(&mut self, ctx: &egui::Context) -> Vec<Edit> {
        use egui::{Key, KeyboardShortcut, Modifiers};
        if ctx.egui_wants_keyboard_input() {
            return Vec::new();
        }
        let redo_z = KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
        let redo_y = KeyboardShortcut::new(Modifiers::COMMAND, Key::Y);
        let undo = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
        let mut edits = Vec::new();
        ctx.input_mut(|i| {
            // The longer chord first: Ctrl+Shift+Z also matches Ctrl+Z's keys.
            if i.consume_shortcut(&redo_z) || i.consume_shortcut(&redo_y) {
                edits.push(Edit::Redo);
            } else if i.consume_shortcut(&undo) {
                edits.push(Edit::Undo);
            }
            let question = i
                .events
                .iter()
                .any(|e| matches!(e, egui::Event::Text(t) if t == "?"));
            if question {
                self.show_help = !self.show_help;
            }
            if i.key_pressed(Key::Escape) {
                self.show_help = false;
            }
        });
        edits
    }

    /// The help overlay of the shortcuts.
    fn help_ui(&mut self, ctx: &egui::Context) {
        let mut open = self.show_help;
        egui::Window::new("Keyboard shortcuts")
            .open(&mut open)
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                egui::Grid::new("shortcuts").num_columns(2).show(ui, |ui| {
                    for (keys, what) in [
                        (
                            "Ctrl+Z",
                            "undo the last edit (a drag or a typed value is one)",
                        ),
                        ("Ctrl+Shift+Z, Ctrl+Y", "redo"),
                        ("Enter, Tab", "apply a typed value"),
                        ("Escape", "revert a typed value; close this window"),
                        ("?", "show or hide this window"),
                    ] {
                        ui.label(egui::RichText::new(keys).monospace());
                        ui.label(what);
                        ui.end_row();
                    }
                });
            });
        self.show_help = open;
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

impl eframe::App for ExplorerApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let t0 = Instant::now();
        let ctx = ui.ctx().clone();
        self.instrumentation.begin_frame(frame.info().cpu_usage);
        self.pointer_down = ctx.input(|i| i.pointer.any_down());
        // Files dropped on the window (native; the browser uses the Upload button).
        #[cfg(not(target_arch = "wasm32"))]
        {
            // A dropped file is named by its path where the system gives one (a URDF's
            // meshes are looked for beside it).
            let dropped: Vec<(Vec<u8>, String)> = ctx.input(|i| {
                i.raw
                    .dropped_files
                    .iter()
                    .filter_map(|f| {
                        let path = f.path();
                        let label = if path.as_os_str().is_empty() {
                            "the dropped file".to_owned()
                        } else {
                            path.display().to_string()
                        };
                        match f.bytes() {
                            Ok(b) => Some((b.to_vec(), label)),
                            Err(e) => {
                                log::warn!("dropped file unreadable: {e}");
                                None
                            }
                        }
                    })
                    .collect()
            });
            for (bytes, label) in dropped {
                self.open_text(&String::from_utf8_lossy(&bytes), &label);
            }
        }
        #[cfg(target_arch = "wasm32")]
        self.follow_url(&ctx);
        let shortcuts = self.shortcuts(&ctx);
        self.apply_all(shortcuts);
        let iterate = self.panels.optimize.drive(&self.session, false);
        self.apply_all(iterate);
        if self.refresh(&ctx) {
            ctx.request_repaint();
        }
        let edits = self.panels_ui(ui);
        if edits.iter().any(|e| !matches!(e, Edit::EndGesture)) {
            // What they changed shows in the next frame.
            ctx.request_repaint();
        }
        self.apply_all(edits);
        self.help_ui(&ctx);
        self.instrumentation.overlay_ui(&ctx);
        let ui_ms = t0.elapsed().as_secs_f32() * 1000.0;
        self.instrumentation.end_frame(ui_ms);
        self.panels.optimize.record_update_ms(ui_ms);
        if let Some(path) = &self.snapshot_path {
            // A diagnostic for scripts: failing to write it must not disturb the user. Written
            // beside and renamed into place, so that a reader never sees a half-written file.
            let temp = path.with_extension("json.part");
            let written =
                std::fs::write(&temp, self.snapshot()).and_then(|()| std::fs::rename(&temp, path));
            if let Err(e) = written {
                log::warn!("snapshot not written to {}: {e}", path.display());
            }
        }
        #[cfg(target_arch = "wasm32")]
        crate::publish_snapshot(self.snapshot_values());
        if self.panels.optimize.is_stepping() {
            ctx.request_repaint();
        }
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    /// Saved within a second of a change: eframe 0.37's web runner listens for
    /// "onbeforeunload", an event name that never fires, so in the browser the periodic
    /// save is the only one (natively eframe also saves on exit).
    fn auto_save_interval(&self) -> std::time::Duration {
        std::time::Duration::from_secs(1)
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        let state = self.state();
        // Written only when it changed: a robot's state holds its URDF's text.
        if self.saved.as_ref() != Some(&state) {
            eframe::set_value(storage, eframe::APP_KEY, &state);
            self.saved = Some(state);
        }
    }
}
