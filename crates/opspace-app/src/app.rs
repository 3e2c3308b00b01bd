//! The explorer: a [`Session`] and the panels around it. A frame reads as: step the
//! optimizer and take dropped files → apply their edits → refresh the panels' caches
//! within the frame budget → draw every panel from the read-only session, collecting
//! the edits the user asks for → apply them (they show from the next frame, which is
//! requested at once).

use egui::Color32;
use opspace::spatial::dynamics::Kinematics;
use opspace::{preset, Analysis, Design, DesignError, Figure, Space, Summary};
use serde::{Deserialize, Serialize};
use web_time::Instant;

use crate::chain_session::{ChainEdit, ChainSession, RobotState};
use crate::instrumentation::{Instrumentation, Snapshot};
use crate::panels::summary::{PinRequest, Reference, Shown, Subject};
use crate::panels::{
    ArmView, ChainDesignPanel, ChainHeatmapPanel, ChainView, ConfigurationPanel, DesignPanel,
    FileError, FilePanel, HeatmapPanel, HeatmapSettings, OptimizePanel, PresetChoice, RobotPanel,
    SummaryPanel, WorkspaceView,
};
use crate::session::{Edit, Session};

/// The persisted part of the explorer (eframe's storage).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct State {
    /// The design on display.
    pub design: Design,
    /// The arm's configuration (rad).
    pub q: Vec<f64>,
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
    /// A design pinned for comparison.
    pub reference: Option<Design>,
    /// Show the frame-time overlay.
    pub show_frame_time: bool,
    /// The spatial arm on display, if one is (the planar design waits underneath).
    pub robot: Option<RobotState>,
}

impl Default for State {
    fn default() -> Self {
        let heatmap = HeatmapSettings::default();
        Self {
            design: paper_initial(),
            q: vec![0.3, 1.2],
            figure: heatmap.figure,
            heatmap_space: heatmap.space,
            resolution: heatmap.resolution,
            axes: heatmap.axes,
            log_colour: heatmap.log_colour,
            reference: None,
            show_frame_time: true,
            robot: None,
        }
    }
}

/// The summary panel's view of a planar session: the design (its arm, for the paper's
/// two-link Cartesian averages) and the pinned reference.
fn planar_subjects(session: &Session) -> (Subject<'_>, Option<Reference<'_>>) {
    let own = Subject {
        key: (0, session.revision()),
        chain: session.placed().chain(),
        planar: Some(session.arm()),
        sum_peak_torque: session.design().sum_peak_torque(),
    };
    let reference = session.pinned().map(|p| Reference {
        subject: Subject {
            key: (0, session.reference_revision()),
            chain: p.placed().chain(),
            planar: session.reference_arm(),
            sum_peak_torque: p.design().sum_peak_torque(),
        },
        name: &p.design().name,
        same_design: p.design() == session.design(),
    });
    (own, reference)
}

/// The summary panel's view of a robot's session (robot `robot_id`).
fn chain_subjects(robot_id: u64, session: &ChainSession) -> (Subject<'_>, Option<Reference<'_>>) {
    let own = Subject {
        key: (robot_id, session.revision()),
        chain: session.chain(),
        planar: None,
        sum_peak_torque: session.chain().sum_peak_torque(),
    };
    let reference = session.reference().map(|p| Reference {
        subject: Subject {
            key: (robot_id, session.reference_revision()),
            chain: p.placed().chain(),
            planar: None,
            sum_peak_torque: p.placed().chain().sum_peak_torque(),
        },
        name: &p.design().name,
        same_design: p.design() == session.chain_design(),
    });
    (own, reference)
}

/// A joint-box summary (a robot's), if that is what `shown` is.
fn joint_box(shown: Option<Shown>) -> Option<opspace::spatial::workspace::BoxSummary> {
    match shown? {
        Shown::Box(b) => Some(b),
        Shown::Cartesian(_) => None,
    }
}

/// The paper's Fig. 5 design, the explorer's first and fallback design.
fn paper_initial() -> Design {
    preset("khatib-burdick-1986-initial").unwrap_or_else(|| {
        // The core's tests rule this out; an empty design is refused with a clear error.
        log::error!("the built-in paper design is missing");
        Design {
            name: String::new(),
            gravity: 0.0,
            links: Vec::new(),
            task: opspace::design::TaskSpec::default(),
            workspace: None,
            cost: None,
        }
    })
}

/// The session on the paper's design, at its home configuration.
fn paper_session() -> Session {
    let q = opspace::preset_home("khatib-burdick-1986-initial").unwrap_or_default();
    match Session::new(paper_initial(), q, None) {
        Ok(s) => s,
        // Only if the built-in preset were invalid, which the core's tests rule out.
        Err(e) => panic!("the paper's design is invalid: {e}"),
    }
}

/// A spatial arm on display: its session and its panels.
struct ChainMode {
    session: ChainSession,
    view: ChainView,
    design: ChainDesignPanel,
    optimize: crate::panels::chain_optimize::ChainOptimizePanel,
    /// The workspace summary of the arm and of its pinned reference.
    summary: SummaryPanel,
    /// The arm's heatmap over a pair of joints.
    heatmap: ChainHeatmapPanel,
}

/// The panels of a planar arm (its session is the explorer's).
#[derive(Default)]
struct PlanarPanels {
    design: DesignPanel,
    configuration: ConfigurationPanel,
    arm_view: ArmView,
    heatmap: HeatmapPanel,
    workspace_view: WorkspaceView,
    summary: SummaryPanel,
    optimize: OptimizePanel,
}

/// Which arm is shown (0 for the planar one, else the count of robots opened) and the
/// revision of its design.
type UrlKey = (u64, u64);

/// The explorer application.
pub struct ExplorerApp {
    session: Session,
    /// A spatial arm, when one is shown (the planar session waits underneath).
    chain: Option<ChainMode>,
    robot: RobotPanel,
    /// Counts the spatial arms opened: the caches' and the address bar's key.
    robot_id: u64,
    /// Why the stored session was not restored, if it was not.
    restore_error: Option<DesignError>,
    /// The planar arm's panels.
    planar: PlanarPanels,
    file: FilePanel,
    instrumentation: Instrumentation,
    /// A pointer button is held (a drag may be in progress).
    pointer_down: bool,
    /// The keyboard-shortcut overlay (`?`) is open.
    show_help: bool,
    /// The session revision the page URL's fragment holds, and when the next write is
    /// due (seconds of egui's clock): the fragment follows every accepted edit, debounced.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    url: (UrlKey, Option<f64>),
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
    /// why) if its design is invalid.
    #[must_use]
    pub fn with_state(state: State) -> Self {
        let (session, restore_error) =
            match Session::new(state.design, state.q, state.reference.clone()) {
                Ok(s) => (s, None),
                Err(e) => {
                    let mut s = paper_session();
                    if let Err(pin) = s.apply(Edit::Pin(state.reference)) {
                        log::warn!("stored reference dropped: {pin}");
                    }
                    (s, Some(e))
                }
            };
        let mut app = Self {
            session,
            chain: None,
            robot: RobotPanel::default(),
            robot_id: 0,
            restore_error,
            planar: PlanarPanels::default(),
            file: FilePanel::default(),
            instrumentation: Instrumentation::default(),
            pointer_down: false,
            show_help: false,
            url: ((0, 0), None),
            snapshot_path: None,
            saved: None,
        };
        app.planar.heatmap.settings = HeatmapSettings {
            figure: state.figure,
            space: state.heatmap_space,
            resolution: state.resolution,
            axes: state.axes,
            log_colour: state.log_colour,
            ..HeatmapSettings::default()
        };
        app.instrumentation.show_overlay = state.show_frame_time;
        if let Some(robot) = &state.robot {
            match ChainSession::restore(robot) {
                Ok(session) => app.show_chain(session),
                // The planar design underneath is shown, and the planar panel says why.
                Err(e) => app.restore_error = Some(e),
            }
        }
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
        {
            // The URL wins on load (unless it holds the design the kept session shows:
            // that keeps where a robot came from); from then on the fragment follows.
            if let Some(link) = crate::web::design_from_url() {
                app.open_link(link);
            }
            if let Some(name) = crate::web::preset_from_url() {
                app.open_preset_named(&name);
            }
            app.url.0 = app.url_key();
            crate::web::watch_hash();
        }
        app
    }

    /// The persisted state of the session and the panels.
    #[must_use]
    pub fn state(&self) -> State {
        let h = &self.planar.heatmap.settings;
        State {
            design: self.session.design().clone(),
            q: self.session.q().to_vec(),
            figure: h.figure,
            heatmap_space: h.space,
            resolution: h.resolution,
            axes: h.axes,
            log_colour: h.log_colour,
            reference: self.session.reference().cloned(),
            show_frame_time: self.instrumentation.show_overlay,
            robot: self.chain.as_ref().map(|c| c.session.saved()),
        }
    }

    /// The design on display, planar or spatial, as its JSON (what a link holds).
    #[must_use]
    pub fn shown_json(&self) -> String {
        self.chain.as_ref().map_or_else(
            || self.session.design().to_json(),
            |c| c.session.chain_design().to_json(),
        )
    }

    /// Whether `text` is the design on display (in either form).
    #[must_use]
    pub fn shows(&self, text: &str) -> bool {
        use opspace::spatial::AnyDesign;
        let shown = AnyDesign::from_json(&self.shown_json());
        matches!((AnyDesign::from_json(text), shown), (Ok(a), Ok(b)) if a == b)
    }

    /// Opens the design a link holds, unless it is the one shown (that keeps where a robot
    /// came from); a link that cannot be decoded is said where the user looks (the robot
    /// panel for a spatial arm, the file panel otherwise) and the design is kept.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    fn open_link(&mut self, link: Result<String, String>) {
        match link {
            Ok(text) if self.shows(&text) => {}
            Ok(text) => self.import(&text),
            Err(why) if self.chain.is_some() => {
                self.robot.error = Some(FileError::Io {
                    path: "the link".to_owned(),
                    message: format!("{why}; the design is kept"),
                });
            }
            Err(why) => self.file.failed(FileError::Io {
                path: "the link".to_owned(),
                message: why,
            }),
        }
    }

    /// What the page URL's fragment follows: which arm is shown and its revision.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    fn url_key(&self) -> UrlKey {
        match &self.chain {
            Some(c) => (self.robot_id, c.session.revision()),
            None => (0, self.session.revision()),
        }
    }

    /// A gesture (a drag) is under way on the arm shown.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    fn in_gesture(&self) -> bool {
        self.chain
            .as_ref()
            .map_or_else(|| self.session.in_gesture(), |c| c.session.in_gesture())
    }

    /// The spatial arm on display, if one is.
    #[must_use]
    pub fn chain_session(&self) -> Option<&ChainSession> {
        self.chain.as_ref().map(|c| &c.session)
    }

    /// The 3-D view's camera (after the first frame of a spatial arm).
    #[must_use]
    pub fn camera(&self) -> Option<crate::panels::chain_view::Camera> {
        self.chain.as_ref().and_then(|c| c.view.camera())
    }

    /// The spatial arm's summary panel (its pinned reference).
    #[must_use]
    pub fn chain_summary_panel(&self) -> Option<&SummaryPanel> {
        self.chain.as_ref().map(|c| &c.summary)
    }

    /// The spatial arm's heatmap.
    #[must_use]
    pub fn chain_heatmap(&self) -> Option<&ChainHeatmapPanel> {
        self.chain.as_ref().map(|c| &c.heatmap)
    }

    /// Where the 3-D view drew the tool (points).
    #[must_use]
    pub fn tool_on_screen(&self) -> Option<egui::Pos2> {
        self.chain.as_ref().and_then(|c| c.view.tool_on_screen)
    }

    /// The spatial arm's workspace summary so far.
    #[must_use]
    pub fn chain_summary(&self) -> Option<opspace::spatial::workspace::BoxSummary> {
        self.chain
            .as_ref()
            .and_then(|c| joint_box(c.summary.value()))
    }

    /// Why the last robot import or edit was refused.
    #[must_use]
    pub fn robot_error(&self) -> Option<String> {
        self.robot.error.as_ref().map(ToString::to_string)
    }

    /// Opens a built-in design by name: a planar preset or a spatial robot. Unknown names
    /// are said in the robot panel and change nothing.
    pub fn open_preset_named(&mut self, name: &str) {
        if let Some(&p) = opspace::PRESET_NAMES.iter().find(|p| **p == name) {
            self.open_preset(PresetChoice::Planar(p));
        } else if let Some(&p) = opspace::spatial::CHAIN_PRESET_NAMES
            .iter()
            .find(|p| **p == name)
        {
            self.open_preset(PresetChoice::Robot(p));
        } else {
            self.robot.error = Some(FileError::Design(DesignError::Invalid {
                field: "preset".to_owned(),
                reason: format!("{name} is no built-in design"),
            }));
        }
    }

    /// Opens a built-in design.
    pub fn open_preset(&mut self, choice: PresetChoice) {
        match choice {
            PresetChoice::Planar(name) => {
                self.chain = None;
                self.apply_logged(Edit::Preset(name));
            }
            PresetChoice::Robot(name) => match ChainSession::preset(name) {
                Ok(session) => self.show_chain(session),
                Err(e) => self.robot.error = Some(FileError::Design(e)),
            },
        }
    }

    /// Imports a URDF (`label` names it in the panel) to the core's default tip; a URDF
    /// the core refuses leaves the shown design and says why in one line.
    pub fn import_urdf(&mut self, text: &str, label: &str) {
        match ChainSession::urdf(text, label, None) {
            Ok(session) => self.show_chain(session),
            Err(e) => {
                let why = FileError::In {
                    source: label.to_owned(),
                    error: e,
                };
                if self.chain.is_none() {
                    self.file.failed(why.clone());
                }
                self.robot.error = Some(why);
            }
        }
    }

    /// Carries out an edit of the spatial arm; a refused one is said in the robot panel.
    pub fn apply_chain(&mut self, edit: ChainEdit) {
        let Some(c) = self.chain.as_mut() else {
            return;
        };
        let quiet = matches!(edit, ChainEdit::EndGesture);
        let fields = matches!(edit, ChainEdit::Fields(_));
        match c.session.apply(edit) {
            Ok(()) if quiet => {}
            Ok(()) => {
                self.robot.error = None;
                self.robot.done = None;
            }
            // The session keeps a field edit's error; the design panel shows it.
            Err(_) if fields => {}
            Err(e) => self.robot.error = Some(FileError::Design(e)),
        }
    }

    fn show_chain(&mut self, mut session: ChainSession) {
        // A pinned design stays pinned across robots (a UR5 beside a Panda), unless the
        // new session brought its own (a kept session).
        let pinned = self
            .chain
            .as_ref()
            .and_then(|c| c.session.reference())
            .map(|r| r.design().clone());
        if let (Some(design), None) = (pinned, session.reference()) {
            if let Err(e) = session.apply(ChainEdit::Pin(Some(Box::new(design)))) {
                log::warn!("the pinned reference is dropped: {e}");
            }
        }
        self.chain = Some(ChainMode {
            session,
            view: ChainView::default(),
            design: ChainDesignPanel::default(),
            optimize: crate::panels::chain_optimize::ChainOptimizePanel::default(),
            summary: SummaryPanel::default(),
            heatmap: ChainHeatmapPanel::default(),
        });
        self.robot_id += 1;
        self.robot.error = None;
    }

    /// Writes the JSON snapshot to `path` after every frame (for scripted tests).
    pub fn write_snapshots_to(&mut self, path: std::path::PathBuf) {
        self.snapshot_path = Some(path);
    }

    /// The session: design, configuration, reference and history.
    #[must_use]
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The design on display (valid).
    #[must_use]
    pub fn design(&self) -> &Design {
        self.session.design()
    }

    /// The analysis of the current configuration.
    #[must_use]
    pub fn analysis(&self) -> Option<&Analysis<Kinematics>> {
        self.session.analysis()
    }

    /// Workspace summary of the shown design, as last refreshed.
    #[must_use]
    pub fn summary(&self) -> Option<Summary> {
        self.planar.summary.value().map(|s| s.summary())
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
        self.file.done.as_deref()
    }

    /// Whether the keyboard-shortcut overlay is open.
    #[must_use]
    pub fn help_shown(&self) -> bool {
        self.show_help
    }

    /// Why the last import, load or save failed.
    #[must_use]
    pub fn import_error(&self) -> Option<String> {
        self.file.error.as_ref().map(FileError::to_string)
    }

    /// Puts `text` in the import box.
    pub fn set_import_text(&mut self, text: &str) {
        text.clone_into(&mut self.file.import_text);
    }

    /// What the heatmap shows.
    #[must_use]
    pub fn heatmap_settings(&self) -> &HeatmapSettings {
        &self.planar.heatmap.settings
    }

    /// Changes what the heatmap shows (from the next frame).
    pub fn heatmap_settings_mut(&mut self) -> &mut HeatmapSettings {
        &mut self.planar.heatmap.settings
    }

    /// Carries out `edit` on the session.
    ///
    /// # Errors
    /// As [`Session::apply`]: the design is then unchanged.
    pub fn apply(&mut self, edit: Edit) -> Result<(), DesignError> {
        if matches!(edit, Edit::Fields(_) | Edit::Replace(_) | Edit::Preset(_)) {
            self.restore_error = None;
        }
        let preset = matches!(edit, Edit::Preset(_));
        let result = self.session.apply(edit);
        if preset && result.is_ok() {
            // A new design from the menu: an old file error is no longer about it.
            self.file.error = None;
        }
        result
    }

    /// Replaces the design (an undoable step).
    ///
    /// # Errors
    /// The design's [`DesignError`]; the shown design is then unchanged.
    pub fn set_design(&mut self, design: Design) -> Result<(), DesignError> {
        self.apply(Edit::Replace(design))
    }

    /// Imports a design from JSON text (or a URDF, by its leading `<`); on error keeps the
    /// design and records why.
    pub fn import(&mut self, text: &str) {
        if let Some(edit) = self.file.import(text) {
            match self.apply(edit) {
                // A planar design replaces a spatial arm on display.
                Ok(()) => self.chain = None,
                Err(e) => self.file.failed(FileError::Design(e)),
            }
        }
        self.take_robot_import();
    }

    /// Shows the spatial arm the file panel opened, if it opened one.
    fn take_robot_import(&mut self) {
        match self.file.robot.take() {
            Some(crate::panels::file::RobotImport::Urdf { text, label }) => {
                self.import_urdf(&text, &label);
            }
            Some(crate::panels::file::RobotImport::Chain(d)) => match ChainSession::design(*d) {
                Ok(session) => self.show_chain(session),
                Err(e) => self.file.failed(FileError::Design(e)),
            },
            None => {}
        }
    }

    /// Sets the configuration (rad); ignored unless one finite angle per joint.
    pub fn set_q(&mut self, q: &[f64]) {
        self.apply_logged(Edit::SetQ(q.to_vec()));
    }

    /// Starts an optimization from the shown design with the panel's settings.
    pub fn start_run(&mut self) {
        self.planar.optimize.start(self.session.design());
    }

    /// Runs the optimizer to the end (tests and scripts).
    pub fn run_optimizer_to_end(&mut self) {
        let edits = self.planar.optimize.run_to_end(&self.session);
        self.apply_all(edits);
    }

    /// Keeps the optimized design (undo returns to the start) and pins the start.
    pub fn apply_run(&mut self) {
        let edits = self.planar.optimize.apply();
        self.apply_all(edits);
        // The optimizer's design replaces what any old file error was about.
        self.file.error = None;
    }

    /// Starts the spatial arm's optimization with the panel's settings (the link lengths
    /// free or held), as its Optimize button does.
    pub fn start_chain_run(&mut self, free_lengths: bool) {
        if let Some(c) = self.chain.as_mut() {
            c.optimize.free_lengths = free_lengths;
            c.optimize.start(c.session.chain_design());
        }
    }

    /// Starts the spatial arm's trade-off sweep (the link lengths free or held; `budgets`
    /// of them over the panel's range), as its Sweep button does.
    pub fn start_chain_sweep(&mut self, free_lengths: bool, budgets: usize) {
        if let Some(c) = self.chain.as_mut() {
            c.optimize.free_lengths = free_lengths;
            c.optimize.sweep_count = budgets;
            let reference = c.session.reference().map(|r| r.design());
            c.optimize.start_sweep(c.session.chain_design(), reference);
        }
    }

    /// Runs the spatial arm's sweep (and any run) to the end; the sweep's points (Σ Γ̄0,
    /// ā0, āv).
    pub fn chain_sweep_to_end(&mut self) -> Vec<[f64; 3]> {
        let Some(c) = self.chain.as_mut() else {
            return Vec::new();
        };
        c.optimize.drive(true);
        c.optimize.sweep_points()
    }

    /// Loads the spatial sweep's point `k`, as a click on it does.
    pub fn pick_chain_sweep_point(&mut self, k: usize) {
        let Some(c) = self.chain.as_ref() else {
            return;
        };
        for edit in c.optimize.pick_sweep_point(k) {
            self.apply_chain(edit);
        }
    }

    /// Keeps the spatial arm's finished run, as its Apply button does.
    pub fn apply_chain_run(&mut self) {
        let Some(c) = self.chain.as_mut() else {
            return;
        };
        let edits = c.optimize.apply(c.session.reference().is_some());
        for edit in edits {
            self.apply_chain(edit);
        }
    }

    /// Runs the spatial arm's optimization the panel started to the end (tests and
    /// scripts); its report.
    pub fn chain_optimize_to_end(&mut self) -> Option<opspace::optimize::chain::ChainReport> {
        let c = self.chain.as_mut()?;
        c.optimize.drive(true);
        c.optimize.report().cloned()
    }

    /// Runs the trade-off sweep the panel started to the end (tests and scripts).
    pub fn sweep_to_end(&mut self) {
        self.planar.optimize.sweep_to_end();
    }

    /// The sweep's points: (Σ Γ̄0, ā0, āv) of each budget's best design.
    #[must_use]
    pub fn sweep_points(&self) -> Vec<[f64; 3]> {
        self.planar.optimize.sweep_points()
    }

    /// Loads the sweep's point `k`, as a click on it does.
    pub fn pick_sweep_point(&mut self, k: usize) {
        if let Some(edit) = self.planar.optimize.pick_sweep_point(k) {
            self.apply_logged(edit);
        }
    }

    /// Drops the run and returns to the start.
    pub fn discard_run(&mut self) {
        let edits = self.planar.optimize.discard();
        self.apply_all(edits);
    }

    /// Applies an edit whose refusal has no panel to show it: logged, never dropped.
    fn apply_logged(&mut self, edit: Edit) {
        if let Err(e) = self.apply(edit) {
            log::warn!("edit refused, design kept: {e}");
        }
    }

    fn apply_all(&mut self, edits: Vec<Edit>) {
        for edit in edits {
            self.apply_logged(edit);
        }
    }

    /// The figures on display, for scripted tests.
    #[must_use]
    pub fn snapshot_values(&self) -> Snapshot {
        let a = self.session.analysis();
        let s = self.summary();
        let chain = self.chain.as_ref().map(|c| {
            let s = &c.session;
            crate::instrumentation::ChainSnapshot {
                name: s.chain_design().name.clone(),
                joints: s.chain().dof(),
                task_dim: s.chain().task_dim(),
                tip: s.tip().map(str::to_owned),
                q: s.q().to_vec(),
                iso_accel_zero: s.placed().analysis().map(|a| a.iso_accel_zero.radius),
                iso_accel_max_speed: s.placed().analysis().map(|a| a.iso_accel_max_speed.radius),
                error: self.robot_error(),
                status: self.robot.done.clone(),
                joint_slider: self.robot.joint_slider.map(|p| [p.x, p.y]),
                file_button: self.robot.file_button.map(|p| [p.x, p.y]),
                summary: joint_box(c.summary.value()),
                gravity_slider: c.design.fields.gravity_slider.map(|p| [p.x, p.y]),
                gravity: s.chain_design().gravity,
                reference: s.reference().map(|r| r.design().name.clone()),
                reference_iso_accel_zero: s
                    .reference()
                    .and_then(|r| r.placed().analysis())
                    .map(|a| a.iso_accel_zero.radius),
                reference_drawn: c.view.reference_drawn,
                history: [s.can_undo(), s.can_redo()],
                pin_button: c.summary.pin_button.map(|p| [p.x, p.y]),
                optimizer: c.optimize.snapshot(),
            }
        });
        Snapshot {
            chain,
            design: self.session.design().clone(),
            q: self.session.q().to_vec(),
            design_error: self.design_error(),
            import_error: self.import_error(),
            iso_accel_zero: a.map(|a| a.iso_accel_zero.radius),
            iso_accel_max_speed: a.map(|a| a.iso_accel_max_speed.radius),
            mean_iso_accel_zero: s.map(|s| s.mean_iso_accel_zero),
            mean_iso_accel_max_speed: s.map(|s| s.mean_iso_accel_max_speed),
            frames: self.instrumentation.stats().clone(),
            revision: self.session.revision(),
            in_gesture: self.session.in_gesture(),
            run_button: self.planar.optimize.run_button().map(|p| [p.x, p.y]),
            share_button: if self.chain.is_some() {
                self.robot.share_button
            } else {
                self.file.share_button
            }
            .map(|p| [p.x, p.y]),
            gravity_slider: self.planar.design.fields.gravity_slider.map(|p| [p.x, p.y]),
            optimizer: self.planar.optimize.snapshot(),
            export: {
                let e = &self.planar.arm_view.export;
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
        let t0 = Instant::now();
        // A held slider, or an optimizer showing a new iterate each frame: the summary
        // shows its quick figures and refines once the design holds still.
        if let Some(c) = self.chain.as_mut() {
            // The planar panels are hidden: only the chain's summary refines.
            // A third of the budgets while the pointer is held: the frame of a drag first.
            let share = if self.pointer_down { 1.0 / 3.0 } else { 1.0 };
            use crate::panels::{chain_heatmap, summary};
            let (own, reference) = chain_subjects(self.robot_id, &c.session);
            let more = c.summary.refresh(
                own,
                reference,
                self.pointer_down,
                share * summary::REFINE_BUDGET_MS,
            );
            let more = c.heatmap.refresh(
                self.robot_id,
                &c.session,
                share * chain_heatmap::REFINE_BUDGET_MS,
            ) || more;
            self.instrumentation
                .add_compute_ms(t0.elapsed().as_secs_f32() * 1000.0);
            return more;
        }
        let live =
            self.session.in_gesture() || self.pointer_down || self.planar.optimize.is_stepping();
        let (own, reference) = planar_subjects(&self.session);
        let more = self.planar.summary.refresh(
            own,
            reference,
            live,
            crate::panels::summary::REFINE_BUDGET_MS,
        );
        self.planar.heatmap.refresh(ctx, &self.session);
        self.planar.workspace_view.refresh(&self.session);
        self.instrumentation
            .add_compute_ms(t0.elapsed().as_secs_f32() * 1000.0);
        more
    }

    /// Draws every panel from the session; returns the edits the user asked for.
    fn panels_ui(&mut self, ui: &mut egui::Ui) -> Vec<Edit> {
        let Self {
            session,
            chain: _,
            robot: _,
            robot_id: _,
            restore_error,
            planar,
            file,
            instrumentation,
            pointer_down: _,
            show_help: _,
            url: _,
            snapshot_path: _,
            saved: _,
        } = self;
        let PlanarPanels {
            design,
            configuration,
            arm_view,
            heatmap,
            workspace_view,
            summary,
            optimize,
        } = planar;
        let session = &*session;
        let mut edits = Vec::new();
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
                    let (own, reference) = planar_subjects(session);
                    edits.extend(summary.ui(ui, own, reference, "m/s²").map(|p| match p {
                        PinRequest::Pin => Edit::Pin(Some(session.design().clone())),
                        PinRequest::Unpin => Edit::Pin(None),
                    }));
                    ui.separator();
                    ui.heading("File");
                    edits.extend(file.ui(ui, session));
                    ui.separator();
                    ui.heading("Optimize");
                    edits.extend(optimize.ui(ui, session));
                    ui.separator();
                    ui.heading("Torque–acceleration trade-off");
                    edits.extend(optimize.sweep_ui(ui, session));
                    ui.checkbox(&mut instrumentation.show_overlay, "frame-time overlay");
                });
            });
        egui::Panel::left("design")
            .frame(side)
            .resizable(true)
            .default_size(390.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.heading("Design");
                    if let Some(e) = restore_error.as_ref() {
                        ui.colored_label(
                            crate::panels::design::ERROR_COLOUR,
                            format!("Error: stored design rejected: {e}"),
                        );
                    }
                    edits.extend(design.ui(ui, session));
                    ui.separator();
                    ui.heading("Configuration");
                    edits.extend(configuration.ui(ui, session));
                });
            });
        egui::CentralPanel::default().frame(central).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                // Two columns of a fixed width each: a plot's own bounds never widen them.
                let column = (ui.available_width() - ui.spacing().item_spacing.x) / 2.0;
                ui.horizontal_top(|ui| {
                    ui.vertical(|ui| {
                        ui.set_width(column);
                        ui.heading("Arm and acceleration polytopes");
                        edits.extend(arm_view.ui(ui, session));
                    });
                    ui.vertical(|ui| {
                        ui.set_width(column);
                        ui.heading("Heatmap");
                        edits.extend(heatmap.ui(ui, session));
                    });
                });
                ui.heading("Polytopes over the workspace");
                workspace_view.ui(ui, session);
            });
        });
        edits
    }

    /// The panels of a spatial arm: the robot panel on the left, the 3-D view in the centre.
    fn chain_ui(&mut self, ui: &mut egui::Ui, ctx: &egui::Context) {
        let Some(mode) = self.chain.as_mut() else {
            return;
        };
        let side = egui::Frame::side_top_panel(ui.style()).fill(Color32::TRANSPARENT);
        let central = egui::Frame::central_panel(ui.style()).fill(Color32::TRANSPARENT);
        let mut edits = Vec::new();
        let mut choice = None;
        let robot = &mut self.robot;
        egui::Panel::left("robot")
            .frame(side)
            .resizable(true)
            .default_size(390.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.heading("Robot");
                    let (e, c) = robot.ui(ui, &mode.session);
                    edits = e;
                    choice = c;
                    ui.separator();
                    egui::CollapsingHeader::new("Design")
                        .default_open(true)
                        .show(ui, |ui| {
                            edits.extend(mode.design.ui(ui, &mode.session));
                        });
                    egui::CollapsingHeader::new("Optimize actuators and lengths")
                        .default_open(true)
                        .show(ui, |ui| {
                            edits.extend(mode.optimize.ui(ui, &mode.session));
                        });
                    let tradeoff = egui::CollapsingHeader::new("Torque–acceleration trade-off")
                        .default_open(false)
                        .show(ui, |ui| {
                            edits.extend(mode.optimize.sweep_ui(ui, &mode.session));
                        });
                    mode.optimize.buttons.tradeoff = Some(tradeoff.header_response.rect.center());
                    ui.checkbox(&mut self.instrumentation.show_overlay, "frame-time overlay");
                });
            });
        let summary = &mut mode.summary;
        let heatmap = &mut mode.heatmap;
        let robot_id = self.robot_id;
        egui::Panel::right("chain summary")
            .frame(side)
            .resizable(true)
            .default_size(430.0)
            .show(ui, |ui| {
                // Both ways: a pin's columns or a long figure scroll, and do not widen the
                // panel under the designer (the 3-D view would jump).
                egui::ScrollArea::both().show(ui, |ui| {
                    ui.heading("Workspace summary");
                    let session = &mode.session;
                    let (own, reference) = chain_subjects(robot_id, session);
                    let units = if session.chain().task_dim() > 3 {
                        "weighted m/s²"
                    } else {
                        "m/s²"
                    };
                    edits.extend(summary.ui(ui, own, reference, units).map(|p| match p {
                        PinRequest::Pin => {
                            ChainEdit::Pin(Some(Box::new(session.chain_design().clone())))
                        }
                        PinRequest::Unpin => ChainEdit::Pin(None),
                    }));
                    ui.separator();
                    ui.heading("Heatmap");
                    edits.extend(heatmap.ui(ui, &mode.session));
                });
            });
        egui::CentralPanel::default().frame(central).show(ui, |ui| {
            ui.heading("Arm and acceleration polytopes (3-D)");
            ui.label("drag to turn, scroll to zoom, double-click to reset the view");
            edits.extend(mode.view.ui(ui, &mode.session, summary.cloud()));
        });
        let loaded = self.robot.loaded.take();
        let changed = edits.iter().any(|e| !matches!(e, ChainEdit::EndGesture))
            || choice.is_some()
            || loaded.is_some();
        for edit in edits {
            self.apply_chain(edit);
        }
        if let Some((text, label)) = loaded {
            if text.trim_start().starts_with('<') {
                self.import_urdf(&text, &label);
            } else {
                self.import(&text);
                if let Some(e) = self.file.error.take() {
                    self.robot.error = Some(e.from_input(&label));
                }
            }
        }
        if let Some(c) = choice {
            self.open_preset(c);
        }
        if changed {
            ctx.request_repaint();
        }
    }

    /// The page URL as the session: a link pasted into the address bar loads its design
    /// (a broken one is said, and the design kept), and the fragment follows every
    /// accepted edit half a second after the last (not during a drag).
    #[cfg(target_arch = "wasm32")]
    fn follow_url(&mut self, ctx: &egui::Context) {
        const DEBOUNCE_S: f64 = 0.5;
        if let Some(link) = crate::web::take_hash_design() {
            self.open_link(link);
        }
        let now = ctx.input(|i| i.time);
        let revision = self.url_key();
        let (written, due) = self.url;
        if revision == written || self.in_gesture() {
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

    /// Applies the edits of a frame: a refused design goes back to the panel that
    /// asked (the session keeps a field edit's error itself; the file panel an import's).
    fn apply_frame_edits(&mut self, edits: Vec<Edit>) -> bool {
        let mut changed = false;
        for edit in edits {
            let from_file = matches!(edit, Edit::Replace(_));
            let from_fields = matches!(edit, Edit::Fields(_));
            changed |= !matches!(edit, Edit::EndGesture);
            match self.apply(edit) {
                Ok(()) => {}
                Err(e) if from_file => self.file.failed(FileError::Design(e)),
                // The session keeps a field edit's error and the panel shows it there.
                Err(_) if from_fields => {}
                Err(e) => log::warn!("edit refused, design kept: {e}"),
            }
        }
        changed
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
            let dropped: Vec<Vec<u8>> = ctx.input(|i| {
                i.raw
                    .dropped_files
                    .iter()
                    .filter_map(|f| match f.bytes() {
                        Ok(b) => Some(b.to_vec()),
                        Err(e) => {
                            log::warn!("dropped file unreadable: {e}");
                            None
                        }
                    })
                    .collect()
            });
            for bytes in dropped {
                self.import(&String::from_utf8_lossy(&bytes));
            }
        }
        #[cfg(target_arch = "wasm32")]
        self.follow_url(&ctx);
        let shortcuts = self.shortcuts(&ctx);
        if self.chain.is_some() {
            // Ctrl+Z and its redo act on the spatial arm on display.
            for edit in shortcuts {
                match edit {
                    Edit::Undo => self.apply_chain(ChainEdit::Undo),
                    Edit::Redo => self.apply_chain(ChainEdit::Redo),
                    _ => {}
                }
            }
        } else {
            self.apply_all(shortcuts);
        }
        let iterate = self.planar.optimize.drive(&self.session);
        self.apply_all(iterate);
        if let Some(c) = self.chain.as_mut() {
            c.optimize.drive(false);
            if c.optimize.is_running() {
                ctx.request_repaint();
            }
        }
        if self.refresh(&ctx) {
            ctx.request_repaint();
        }
        if self.chain.is_some() {
            self.chain_ui(ui, &ctx);
        } else {
            let edits = self.panels_ui(ui);
            self.take_robot_import();
            if let Some(name) = self.planar.design.robot.take() {
                self.open_preset(PresetChoice::Robot(name));
                ctx.request_repaint();
            }
            if self.apply_frame_edits(edits) {
                // What they changed shows in the next frame.
                ctx.request_repaint();
            }
        }
        self.help_ui(&ctx);
        self.instrumentation.overlay_ui(&ctx);
        let ui_ms = t0.elapsed().as_secs_f32() * 1000.0;
        self.instrumentation.end_frame(ui_ms);
        self.planar.optimize.record_update_ms(ui_ms);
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
        if self.planar.optimize.is_stepping() {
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
