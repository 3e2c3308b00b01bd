//! The design panel of a spatial arm: per joint its actuator, armature and limits, the
//! link it moves (mass, centre of mass, inertia, and one factor that scales mass and inertia
//! together), a length scale that stretches the joint's origin offset; gravity; undo, redo,
//! reset to the values as loaded, and export of the design JSON.

use opspace::spatial::ChainDesign;

use crate::chain_session::{ChainEdit, ChainSession};
use crate::panels::design::ERROR_COLOUR;

/// The design panel of a spatial arm (no state beyond the export's status).
#[derive(Debug, Default)]
pub struct ChainDesignPanel {
    /// What the last export did, or why it failed.
    pub status: Option<String>,
    /// The centre of the gravity slider (points), for the smoke test.
    pub gravity_slider: Option<egui::Pos2>,
}

/// One slider: label with unit, value, range.
fn slider(
    ui: &mut egui::Ui,
    label: &str,
    value: &mut f64,
    range: std::ops::RangeInclusive<f64>,
    held: &mut bool,
) -> bool {
    slider_at(ui, label, value, range, held).0
}

/// [`slider`], and where it is.
fn slider_at(
    ui: &mut egui::Ui,
    label: &str,
    value: &mut f64,
    range: std::ops::RangeInclusive<f64>,
    held: &mut bool,
) -> (bool, egui::Pos2) {
    let r = ui.add(
        egui::Slider::new(value, range)
            .text(label)
            .clamping(egui::SliderClamping::Never),
    );
    *held |= r.dragged() || r.has_focus();
    (r.changed(), r.rect.left_center() + egui::vec2(40.0, 0.0))
}

/// A range from 0 to three times `v` (at least `floor`).
fn up_to(v: f64, floor: f64) -> std::ops::RangeInclusive<f64> {
    0.0..=(3.0 * v.abs()).max(floor)
}

impl ChainDesignPanel {
    /// Draws the panel; returns the edits the user asked for.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &ChainSession) -> Vec<ChainEdit> {
        let mut edits = Vec::new();
        ui.horizontal(|ui| {
            if ui
                .add_enabled(session.can_undo(), egui::Button::new("Undo"))
                .clicked()
            {
                edits.push(ChainEdit::Undo);
            }
            if ui
                .add_enabled(session.can_redo(), egui::Button::new("Redo"))
                .clicked()
            {
                edits.push(ChainEdit::Redo);
            }
            if ui
                .add_enabled(
                    session.chain_design() != session.original(),
                    egui::Button::new("Reset to the loaded values"),
                )
                .clicked()
            {
                edits.push(ChainEdit::Reset);
            }
            if ui.button("Export JSON").clicked() {
                self.export(session.chain_design());
            }
        });
        let message = session
            .error()
            .map(|e| format!("{e} (showing the last valid design)"))
            .unwrap_or_default();
        ui.add(egui::Label::new(egui::RichText::new(message).color(ERROR_COLOUR)).truncate());
        if let Some(s) = &self.status {
            ui.label(s);
        }
        let original = session.original();
        let mut d = session.edited().clone();
        let mut changed = false;
        let mut held = false;
        // Gravity: its magnitude along the loaded direction.
        let g0 = glam::DVec3::from_array(original.gravity);
        let mut g = glam::DVec3::from_array(d.gravity).length();
        let (moved, at) = slider_at(ui, "gravity (m/s²)", &mut g, 0.0..=20.0, &mut held);
        self.gravity_slider = Some(at);
        if moved {
            let dir = if g0.length() > 0.0 {
                g0.normalize()
            } else {
                glam::DVec3::NEG_Z
            };
            d.gravity = (dir * g).to_array();
            changed = true;
        }
        for (i, j) in d.joints.iter_mut().enumerate() {
            let Some(o) = original.joints.get(i) else {
                continue;
            };
            let name = if j.name.is_empty() {
                format!("joint {}", i + 1)
            } else {
                format!("joint {} {}", i + 1, j.name)
            };
            egui::CollapsingHeader::new(&name)
                .id_salt(("chain joint", i))
                .show(ui, |ui| {
                    let p = format!("joint {}", i + 1);
                    let a = &mut j.actuator;
                    let oa = &o.actuator;
                    if slider(
                        ui,
                        &format!("{p} peak torque (N·m)"),
                        &mut a.peak_torque,
                        up_to(oa.peak_torque, 1.0),
                        &mut held,
                    ) {
                        // The torque at max speed follows a peak dragged below it.
                        a.torque_at_max_speed = a.torque_at_max_speed.min(a.peak_torque);
                        changed = true;
                    }
                    changed |= slider(
                        ui,
                        &format!("{p} torque at max speed (N·m)"),
                        &mut a.torque_at_max_speed,
                        up_to(oa.torque_at_max_speed, 1.0),
                        &mut held,
                    );
                    changed |= slider(
                        ui,
                        &format!("{p} max speed (rad/s)"),
                        &mut a.max_speed,
                        up_to(oa.max_speed, 1.0),
                        &mut held,
                    );
                    changed |= slider(
                        ui,
                        &format!("{p} armature (kg·m²)"),
                        &mut j.armature,
                        up_to(o.armature, 0.5),
                        &mut held,
                    );
                    if let Some(l) = j.limits.as_mut() {
                        let tau = std::f64::consts::TAU;
                        changed |= slider(
                            ui,
                            &format!("{p} lower limit"),
                            &mut l[0],
                            -tau..=tau,
                            &mut held,
                        );
                        changed |= slider(
                            ui,
                            &format!("{p} upper limit"),
                            &mut l[1],
                            -tau..=tau,
                            &mut held,
                        );
                    }
                    // The joint's origin offset, stretched from the loaded one.
                    let o_len = glam::DVec3::from_array(o.origin.xyz).length();
                    if o_len > 0.0 {
                        let mut scale = glam::DVec3::from_array(j.origin.xyz).length() / o_len;
                        if slider(
                            ui,
                            &format!("{p} length scale (× the offset {o_len:.3} m)"),
                            &mut scale,
                            0.0..=3.0,
                            &mut held,
                        ) {
                            j.origin.xyz = o.origin.xyz.map(|x| x * scale);
                            changed = true;
                        }
                    }
                    let link = &mut j.link;
                    let ol = &o.link;
                    ui.label(format!("link {}", link.name));
                    if ol.mass > 0.0 {
                        let mut factor = link.mass / ol.mass;
                        if slider(
                            ui,
                            &format!("{p} mass and inertia scale (×)"),
                            &mut factor,
                            0.0..=5.0,
                            &mut held,
                        ) {
                            link.mass = ol.mass * factor;
                            let oi = ol.inertia;
                            link.inertia = opspace::spatial::model::InertiaSpec {
                                ixx: oi.ixx * factor,
                                ixy: oi.ixy * factor,
                                ixz: oi.ixz * factor,
                                iyy: oi.iyy * factor,
                                iyz: oi.iyz * factor,
                                izz: oi.izz * factor,
                            };
                            changed = true;
                        }
                    }
                    changed |= slider(
                        ui,
                        &format!("{p} link mass (kg)"),
                        &mut link.mass,
                        up_to(ol.mass, 1.0),
                        &mut held,
                    );
                    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                        changed |= slider(
                            ui,
                            &format!("{p} centre of mass {axis} (m)"),
                            &mut link.com[k],
                            -1.0..=1.0,
                            &mut held,
                        );
                    }
                    let inertia = &mut link.inertia;
                    for (label, v) in [
                        ("ixx", &mut inertia.ixx),
                        ("ixy", &mut inertia.ixy),
                        ("ixz", &mut inertia.ixz),
                        ("iyy", &mut inertia.iyy),
                        ("iyz", &mut inertia.iyz),
                        ("izz", &mut inertia.izz),
                    ] {
                        ui.horizontal(|ui| {
                            let r = ui.add(egui::DragValue::new(v).speed(1e-4).max_decimals(6));
                            held |= r.dragged() || r.has_focus();
                            changed |= r.changed();
                            ui.label(format!("{p} inertia {label} (kg·m²)"));
                        });
                    }
                });
        }
        if changed {
            edits.push(ChainEdit::Fields(Box::new(d)));
        } else if !held {
            edits.push(ChainEdit::EndGesture);
        }
        edits
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn export(&mut self, design: &ChainDesign) {
        let name = file_name(design);
        let Some(path) = rfd::FileDialog::new()
            .add_filter("design", &["json"])
            .set_file_name(&name)
            .save_file()
        else {
            self.status = Some("no file chosen".to_owned());
            return;
        };
        self.status = Some(match std::fs::write(&path, design.to_json() + "\n") {
            Ok(()) => format!("saved {}", path.display()),
            Err(e) => format!("{}: {e}", path.display()),
        });
    }

    #[cfg(target_arch = "wasm32")]
    fn export(&mut self, design: &ChainDesign) {
        let name = file_name(design);
        crate::web::download(&name, &design.to_json());
        self.status = Some(format!("downloaded {name}"));
    }
}

/// A file name from the design's name.
fn file_name(design: &ChainDesign) -> String {
    let stem: String = design
        .name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    let stem = stem.trim_matches('-');
    format!("{}.json", if stem.is_empty() { "robot" } else { stem })
}
