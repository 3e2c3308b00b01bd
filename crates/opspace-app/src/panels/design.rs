//! The design panel: presets, undo/redo and every field of the design.

use egui::Color32;
use opspace::design::{LinkSpec, MAX_JOINTS};
use opspace::{preset, PRESET_NAMES};

use crate::session::{Edit, Session};

/// The colour of an error and of the field it is about.
pub(crate) const ERROR_COLOUR: Color32 = Color32::from_rgb(220, 60, 60);

/// The design panel. It keeps nothing of its own: the fields show the session's edited
/// design and every change comes back as an [`Edit`].
#[derive(Debug, Default)]
pub struct DesignPanel;

impl DesignPanel {
    /// Draws the panel; returns what the user asked for this frame: a preset, undo or
    /// redo, the edited design when a field changed, and [`Edit::EndGesture`] otherwise.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Edit {
        let mut action = None;
        ui.horizontal(|ui| {
            ui.menu_button("Presets", |ui| {
                for name in PRESET_NAMES {
                    if ui.button(name).clicked() {
                        action = Some(Edit::Preset(name));
                        ui.close();
                    }
                }
            });
            if ui
                .add_enabled(session.can_undo(), egui::Button::new("Undo"))
                .clicked()
            {
                action = Some(Edit::Undo);
            }
            if ui
                .add_enabled(session.can_redo(), egui::Button::new("Redo"))
                .clicked()
            {
                action = Some(Edit::Redo);
            }
        });
        ui.label(egui::RichText::new(&session.design().name).strong());
        let error = session.error();
        if let Some(e) = error {
            ui.colored_label(
                ERROR_COLOUR,
                format!("Error: {e} (showing the last valid design)"),
            );
        }
        // The link and field the error names, from its path (`links[1].mass`).
        let error_at = error.and_then(opspace::DesignError::link_field);
        let mut d = session.edited().clone();
        let mut changed = false;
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
            let field_in_error = error_at.filter(|(j, _)| *j == i).map(|(_, f)| f);
            egui::CollapsingHeader::new(format!("Link {k}"))
                .default_open(i < 2)
                .show(ui, |ui| {
                    changed |= link_fields_ui(ui, link, k, field_in_error);
                    if let (Some(_), Some(e)) = (field_in_error, error) {
                        ui.colored_label(ERROR_COLOUR, format!("Error: {e}"));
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
        if n < MAX_JOINTS && ui.button("Add link").clicked() {
            d.links.push(next_link(d.links.last()));
            d.workspace = None;
            changed = true;
        }
        match action {
            Some(a) => a,
            None if changed => Edit::Fields(d),
            None => Edit::EndGesture,
        }
    }
}

/// The sliders of one link; `in_error` is the field (path within the link) an error
/// names, drawn in the error colour. Returns whether any changed.
fn link_fields_ui(
    ui: &mut egui::Ui,
    link: &mut LinkSpec,
    k: usize,
    in_error: Option<&str>,
) -> bool {
    let a = &mut link.actuator;
    let [com_x, com_y] = &mut link.com;
    let fields: [(&mut f64, std::ops::RangeInclusive<f64>, &str, &str); 8] = [
        (&mut link.length, 0.05..=2.0, "length (m)", "length"),
        (&mut link.mass, 0.1..=50.0, "mass (kg)", "mass"),
        (com_x, -1.0..=2.0, "com x (m)", "com[0]"),
        (com_y, -0.5..=0.5, "com y (m)", "com[1]"),
        (&mut link.inertia, 0.0..=5.0, "inertia (kg·m²)", "inertia"),
        (
            &mut a.peak_torque,
            0.0..=1500.0,
            "peak torque (N·m)",
            "actuator.peak_torque",
        ),
        (
            &mut a.torque_at_max_speed,
            0.0..=1500.0,
            "torque at max speed (N·m)",
            "actuator.torque_at_max_speed",
        ),
        (
            &mut a.max_speed,
            0.1..=10.0,
            "max speed (rad/s)",
            "actuator.max_speed",
        ),
    ];
    let mut changed = false;
    for (value, range, name, path) in fields {
        // Unclamped: a typed value may leave the slider's range, and the core (not the
        // widget) decides whether it is valid.
        let mut slider = egui::Slider::new(value, range)
            .text(format!("link {k} {name}"))
            .clamping(egui::SliderClamping::Never);
        if in_error == Some(path) {
            slider = slider.text_color(ERROR_COLOUR);
        }
        changed |= ui.add(slider).changed();
    }
    changed
}

/// The link "Add link" appends: a smaller copy of the last one (or of the paper's second
/// link).
fn next_link(last: Option<&LinkSpec>) -> LinkSpec {
    let mut l = last.cloned().unwrap_or_else(|| {
        preset("khatib-burdick-1986-initial")
            .and_then(|d| d.links.get(1).cloned())
            .unwrap_or(LinkSpec {
                length: 0.5,
                mass: 9.5,
                com: [0.25, 0.0],
                inertia: 0.664,
                actuator: opspace::design::ActuatorSpec {
                    peak_torque: 200.0,
                    torque_at_max_speed: 140.0,
                    max_speed: 2.0,
                },
            })
    });
    l.length *= 0.7;
    l.mass *= 0.5;
    l.com[0] *= 0.7;
    l.inertia *= 0.3;
    l.actuator.peak_torque *= 0.5;
    l.actuator.torque_at_max_speed *= 0.5;
    l
}
