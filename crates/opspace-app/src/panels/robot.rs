//! The robot panel of a spatial arm: where it came from, the tip link, the task, a slider
//! per joint, and the metrics at the shown configuration.

use opspace::spatial::ToolTask;

use crate::chain_session::{ChainEdit, ChainSession, RobotSource};
use crate::panels::file::FileError;
use crate::panels::metrics::{metrics_ui, Compared};

/// A built-in design picked from a presets menu: a planar arm or a spatial robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PresetChoice {
    /// One of [`opspace::PRESET_NAMES`].
    Planar(&'static str),
    /// One of [`opspace::spatial::CHAIN_PRESET_NAMES`].
    Robot(&'static str),
}

/// The entries of a presets menu: the paper's planar arms, then the robots.
pub fn presets_menu(ui: &mut egui::Ui) -> Option<PresetChoice> {
    let mut choice = None;
    ui.menu_button("Presets", |ui| {
        for name in opspace::PRESET_NAMES {
            if ui.button(name).clicked() {
                choice = Some(PresetChoice::Planar(name));
                ui.close();
            }
        }
        ui.separator();
        for name in opspace::spatial::CHAIN_PRESET_NAMES {
            if ui.button(name).clicked() {
                choice = Some(PresetChoice::Robot(name));
                ui.close();
            }
        }
    });
    choice
}

/// The robot panel. It keeps the error of the last refused edit or import, as the error
/// (rendered when drawn).
#[derive(Debug, Default)]
pub struct RobotPanel {
    /// Why the last import or edit was refused (the design shown is the last valid one).
    pub error: Option<FileError>,
    /// The centre of joint 1's slider (points), for the smoke test.
    pub joint_slider: Option<egui::Pos2>,
    /// The centre of the open (native) or upload (browser) button, for the tests.
    pub file_button: Option<egui::Pos2>,
    /// Where the "Copy share link" button is (points; the browser only), for the tests.
    pub share_button: Option<egui::Pos2>,
    /// What the last action that worked did ("link copied").
    pub done: Option<String>,
    /// The text of a file the user opened here (a URDF or a design): the app imports it.
    pub loaded: Option<(String, String)>,
    /// The path box (native).
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    path: String,
}

impl RobotPanel {
    /// Draws the panel; returns the edits the user asked for and a preset picked.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        session: &ChainSession,
    ) -> (Vec<ChainEdit>, Option<PresetChoice>) {
        let mut edits = Vec::new();
        let mut choice = None;
        ui.horizontal(|ui| {
            choice = presets_menu(ui);
            self.file_ui(ui, session);
        });
        let source = match session.source() {
            RobotSource::Preset(name) => format!("built-in robot {name}"),
            RobotSource::Urdf { label, .. } => format!("URDF {label}"),
            RobotSource::Design => "design file".to_owned(),
        };
        ui.label(format!("{} ({source})", session.chain_design().name));
        // The status line: the last refusal, or what the last action did; wrapped, so
        // that a long message is read whole.
        if let Some(e) = &self.error {
            ui.colored_label(crate::panels::design::ERROR_COLOUR, e.to_string());
        } else if let Some(done) = &self.done {
            ui.colored_label(crate::panels::file::DONE_COLOUR, done);
        }
        if let Some(tip) = session.tip() {
            let mut picked = None;
            egui::ComboBox::from_label("tip link")
                .selected_text(tip)
                .show_ui(ui, |ui| {
                    for l in session.links() {
                        if ui.selectable_label(l == tip, l).clicked() && l != tip {
                            picked = Some(l.clone());
                        }
                    }
                });
            if let Some(l) = picked {
                edits.push(ChainEdit::Tip(l));
            }
        }
        let task = &session.chain_design().task;
        let pose = task.coordinates.len() == 6;
        ui.horizontal(|ui| {
            ui.label("task");
            if ui.radio(!pose, "position (x, y, z)").clicked() && pose {
                edits.push(ChainEdit::Task(ToolTask {
                    angular_weight: task.angular_weight,
                    ..ToolTask::position()
                }));
            }
            if ui.radio(pose, "pose (all six)").clicked() && !pose {
                edits.push(ChainEdit::Task(ToolTask {
                    angular_weight: task.angular_weight,
                    ..ToolTask::pose()
                }));
            }
        });
        if pose {
            let mut w = task.angular_weight;
            if ui
                .add(egui::Slider::new(&mut w, 0.01..=2.0).text("angular weight (m)"))
                .changed()
            {
                edits.push(ChainEdit::Task(ToolTask {
                    angular_weight: w,
                    ..task.clone()
                }));
            }
        }
        ui.separator();
        ui.heading("Configuration");
        let chain = session.chain();
        let mut q = session.q().to_vec();
        let mut moved = false;
        for (i, (j, r)) in chain.joints().iter().zip(chain.joint_ranges()).enumerate() {
            let unit = if matches!(j.kind, opspace::spatial::JointKind::Prismatic) {
                "m"
            } else {
                "rad"
            };
            let label = format!("joint {} {} ({unit})", i + 1, j.name);
            let response = ui.add(egui::Slider::new(&mut q[i], r.min..=r.max).text(label));
            if i == 0 {
                self.joint_slider = Some(response.rect.center());
            }
            moved |= response.changed();
        }
        if moved {
            edits.push(ChainEdit::SetQ(q));
        }
        ui.separator();
        ui.heading("At this configuration");
        let reference = session.reference().map(|p| Compared {
            name: &p.design().name,
            placed: p.placed(),
            same_q: p.placed().q() == session.q(),
        });
        metrics_ui(ui, session.placed(), reference.as_ref());
        (edits, choice)
    }
}

impl RobotPanel {
    /// Open a URDF or a design: a dialog or a typed path (native).
    #[cfg(not(target_arch = "wasm32"))]
    fn file_ui(&mut self, ui: &mut egui::Ui, _session: &ChainSession) {
        let mut load = None;
        let open = ui.button("Open URDF or design…");
        self.file_button = Some(open.rect.center());
        if open.clicked() {
            load = rfd::FileDialog::new()
                .add_filter("URDF or design", &["urdf", "xml", "json"])
                .pick_file();
        }
        let label = ui.label("path");
        let typed = ui
            .add(egui::TextEdit::singleline(&mut self.path).desired_width(120.0))
            .labelled_by(label.id);
        if typed.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
            load = Some(self.path.clone().into());
        }
        let Some(path) = load else {
            return;
        };
        let path: std::path::PathBuf = path;
        self.path = path.display().to_string();
        match std::fs::read_to_string(&path) {
            Ok(text) => self.loaded = Some((text, path.display().to_string())),
            Err(e) => {
                self.error = Some(FileError::Io {
                    path: path.display().to_string(),
                    message: e.to_string(),
                });
            }
        }
    }

    /// Upload a URDF or a design (browser).
    #[cfg(target_arch = "wasm32")]
    fn file_ui(&mut self, ui: &mut egui::Ui, session: &ChainSession) {
        let upload = ui.button("Upload URDF or design");
        self.file_button = Some(upload.rect.center());
        if upload.clicked() {
            crate::web::upload(ui.ctx());
        }
        let share = ui.button("Copy share link");
        self.share_button = Some(share.rect.center());
        if share.clicked() {
            self.error = None;
            self.done = Some(crate::web::copy_share_link(
                ui.ctx(),
                &session.chain_design().to_json(),
            ));
        }
        if let Some(text) = crate::web::take_upload() {
            self.loaded = Some((text, "the uploaded file".to_owned()));
        }
    }
}
