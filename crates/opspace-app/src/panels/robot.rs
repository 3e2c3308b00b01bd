//! The robot panel of a spatial arm: where it came from, the tip link, the task, a slider
//! per joint, and the metrics at the shown configuration.

use opspace::spatial::ToolTask;

use crate::chain_session::{ChainEdit, ChainSession, ChainSource};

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

/// The robot panel. It keeps the error of the last refused edit.
#[derive(Debug, Default)]
pub struct RobotPanel {
    /// Why the last import or edit was refused (the design shown is the last valid one).
    pub error: Option<String>,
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
            ChainSource::Preset(name) => format!("built-in robot {name}"),
            ChainSource::Urdf { label, .. } => format!("URDF {label}"),
            ChainSource::Design => "design file".to_owned(),
        };
        ui.label(format!("{} ({source})", session.chain_design().name));
        // The status line: the last refusal, or what the last action did; wrapped, so
        // that a long message is read whole.
        if let Some(e) = &self.error {
            ui.colored_label(crate::panels::design::ERROR_COLOUR, e);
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
        metrics_ui(ui, session);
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
            Err(e) => self.error = Some(format!("{}: {e}", path.display())),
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

fn metrics_ui(ui: &mut egui::Ui, session: &ChainSession) {
    let Some(a) = session.placed().analysis() else {
        ui.colored_label(
            crate::panels::design::ERROR_COLOUR,
            session.placed().analysis_error().unwrap_or("no analysis"),
        );
        return;
    };
    let chain = session.chain();
    let m = chain.task_dim();
    let units = if m > 3 { "weighted m/s²" } else { "m/s²" };
    // The pinned reference at the same configuration (its own where its joints differ).
    let pinned = session.reference();
    let r = pinned.and_then(|p| p.placed().analysis());
    if let Some(p) = pinned {
        let at = if p.placed().q() == session.q() {
            "at the same configuration".to_owned()
        } else {
            "at the middle of its joint ranges (its joints differ)".to_owned()
        };
        ui.label(format!("reference: {} {at}", p.design().name));
    }
    egui::Grid::new("chain metrics")
        .num_columns(if pinned.is_some() { 3 } else { 2 })
        .show(ui, |ui| {
            let mut row = |name: &str, own: String, reference: Option<String>| {
                ui.label(name);
                ui.label(own);
                if pinned.is_some() {
                    ui.label(reference.unwrap_or_default());
                }
                ui.end_row();
            };
            if pinned.is_some() {
                row("", "shown".to_owned(), Some("reference".to_owned()));
            }
            let with = |own: f64, reference: Option<f64>, digits: usize| {
                (
                    format!("{own:.digits$}"),
                    reference.map(|v| format!("{v:.digits$}")),
                )
            };
            let (own, reference) = (
                chain.dof().to_string(),
                pinned.map(|p| p.placed().chain().dof().to_string()),
            );
            row("joints n", own, reference);
            row("task coordinates m", m.to_string(), None);
            let (own, reference) = with(
                a.iso_accel_zero.radius,
                r.map(|r| r.iso_accel_zero.radius),
                2,
            );
            row(&format!("r0, at rest ({units})"), own, reference);
            let (own, reference) = with(
                a.iso_accel_max_speed.radius,
                r.map(|r| r.iso_accel_max_speed.radius),
                2,
            );
            row(&format!("rv, at top speed ({units})"), own, reference);
            use opspace::Figure;
            let (own, reference) = with(
                a.transmission_zero.norm,
                r.map(|r| r.transmission_zero.norm),
                3,
            );
            row(&Figure::NormEZero.label(), own, reference);
            let (own, reference) = with(
                a.transmission_zero.condition,
                r.map(|r| r.transmission_zero.condition),
                3,
            );
            row(&Figure::CondEZero.label(), own, reference);
            if let Some(t) = a.transmission_max_speed {
                let rt = r.and_then(|r| r.transmission_max_speed);
                let (own, reference) = with(t.norm, rt.map(|t| t.norm), 3);
                row(&Figure::NormEMaxSpeed.label(), own, reference);
                let (own, reference) = with(t.condition, rt.map(|t| t.condition), 3);
                row(&Figure::CondEMaxSpeed.label(), own, reference);
            }
            let (own, reference) = with(a.local_cost, r.map(|r| r.local_cost), 4);
            row(&Figure::LocalCost.label(), own, reference);
            // What the paper argues against, beside r0: the ellipsoid's smallest semi-axis.
            if let Some(measures) = session.placed().measures() {
                if let Some(s) = measures.sigma_min_zero() {
                    row(
                        &format!("σ_min(E0), the ellipsoid's ({units})"),
                        format!("{s:.2}"),
                        None,
                    );
                    if s > 0.0 {
                        row(
                            "r0 / σ_min (1 to √n)",
                            format!("{:.3}", a.iso_accel_zero.radius / s),
                            None,
                        );
                    }
                }
                let force_units = if m > 3 { "N, N·m" } else { "N" };
                let (own, reference) = with(a.iso_force, r.map(|r| r.iso_force), 1);
                row(&format!("isotropic force ({force_units})"), own, reference);
            }
        });
}
