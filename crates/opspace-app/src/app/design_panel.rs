//! The design and configuration panels (left).

use super::*;

/// What the design panel asks for, carried out by [`ExplorerApp::apply_design_action`].
#[must_use]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum DesignAction {
    /// Nothing this frame.
    None,
    /// Fields of the edited design changed.
    Edited,
    /// Load a built-in design.
    Preset(&'static str),
    /// Step back.
    Undo,
    /// Step forward.
    Redo,
}

impl ExplorerApp {
    /// The design panel: presets, undo/redo and every field of the design. It edits
    /// `state.design` in place and reports what else it wants done.
    pub(super) fn design_ui(&mut self, ui: &mut egui::Ui) -> DesignAction {
        let mut action = DesignAction::None;
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.menu_button("Presets", |ui| {
                for name in PRESET_NAMES {
                    if ui.button(name).clicked() {
                        action = DesignAction::Preset(name);
                        ui.close();
                    }
                }
            });
            if ui
                .add_enabled(!self.undo.is_empty(), egui::Button::new("Undo"))
                .clicked()
            {
                action = DesignAction::Undo;
            }
            if ui
                .add_enabled(!self.redo.is_empty(), egui::Button::new("Redo"))
                .clicked()
            {
                action = DesignAction::Redo;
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
        if changed && action == DesignAction::None {
            action = DesignAction::Edited;
        }
        action
    }

    /// Carries out the design panel's request.
    pub(super) fn apply_design_action(&mut self, action: DesignAction) {
        match action {
            DesignAction::Preset(name) => {
                if let Some(d) = preset(name) {
                    // Built-in designs are valid by construction (tested in the core).
                    let _ = self.set_design(d);
                    let q = if name.contains("3r") {
                        vec![0.3, 0.9, -0.6]
                    } else {
                        vec![0.3, 1.2]
                    };
                    self.set_q(&q);
                }
            }
            DesignAction::Undo => self.undo(),
            DesignAction::Redo => self.redo(),
            DesignAction::Edited | DesignAction::None => {}
        }
        self.commit_edits(action == DesignAction::Edited);
    }

    pub(super) fn configuration_ui(&mut self, ui: &mut egui::Ui) {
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
}
