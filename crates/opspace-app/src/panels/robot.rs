//! The robot panel of a chain in the `joints` form: where it came from, the tip link and
//! the task.

use opspace::model::ToolTask;

use crate::panels::file::FileError;
use crate::session::{Edit, Session, Source};

/// The robot panel. It keeps the error of the last refused edit or import, as the error
/// (rendered when drawn).
#[derive(Debug, Default)]
pub struct RobotPanel {
    /// Why the last import or edit was refused (the design shown is the last valid one).
    pub error: Option<FileError>,
}

impl RobotPanel {
    /// Draws the panel (a chain in the `joints` form's); returns the edits the user asked
    /// for.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Vec<Edit> {
        let mut edits = Vec::new();
        let Some(design) = session.design().joints() else {
            return edits;
        };
        let source = match session.source() {
            Source::Preset(name) => format!("built-in robot {name}"),
            Source::Urdf { label, .. } => format!("URDF {label}"),
            Source::Document => "design file".to_owned(),
        };
        ui.label(format!("{} ({source})", design.name));
        // The last refusal, wrapped, so that a long message is read whole.
        if let Some(e) = &self.error {
            ui.colored_label(crate::draw::palette::ERROR, e.to_string());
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
                edits.push(Edit::Tip(l));
            }
        }
        let task = &design.task;
        let pose = task.coordinates.len() == 6;
        ui.horizontal(|ui| {
            ui.label("task");
            if ui.radio(!pose, "position (x, y, z)").clicked() && pose {
                edits.push(Edit::Task(ToolTask {
                    angular_weight: task.angular_weight,
                    ..ToolTask::position()
                }));
            }
            if ui.radio(pose, "pose (all six)").clicked() && !pose {
                edits.push(Edit::Task(ToolTask {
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
                edits.push(Edit::Task(ToolTask {
                    angular_weight: w,
                    ..task.clone()
                }));
            }
        }
        edits
    }
}
