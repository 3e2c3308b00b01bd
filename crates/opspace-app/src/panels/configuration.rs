//! The configuration panel: the joint sliders and the figures at the configuration.

use opspace::{Figure, Sample};

use crate::draw::fmt;
use crate::session::{Edit, Session};

/// The configuration panel. It keeps nothing of its own.
#[derive(Debug, Default)]
pub struct ConfigurationPanel;

impl ConfigurationPanel {
    /// Draws the joint sliders and the metrics grid; returns the new configuration when a
    /// slider moved.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        let mut q = session.q().to_vec();
        let mut moved = false;
        for (i, v) in q.iter_mut().enumerate() {
            moved |= ui
                .add(
                    egui::Slider::new(v, -std::f64::consts::PI..=std::f64::consts::PI)
                        .text(format!("q{} (rad)", i + 1)),
                )
                .changed();
        }
        // A configuration outside the workspace box is allowed (to look at it), and said.
        let outside: Vec<String> = session
            .q()
            .iter()
            .zip(session.arm().joint_ranges())
            .enumerate()
            .filter(|(_, (v, r))| !r.is_periodic() && !(r.min..=r.max).contains(*v))
            .map(|(i, (_, r))| format!("q{} outside [{}, {}]", i + 1, fmt(r.min), fmt(r.max)))
            .collect();
        let note = if outside.is_empty() {
            String::new()
        } else {
            format!("outside the workspace box: {}", outside.join(", "))
        };
        // The line is kept, empty or not, so that the figures below do not move.
        ui.add(egui::Label::new(
            egui::RichText::new(note).color(crate::panels::design::ERROR_COLOUR),
        ));
        if let Some(a) = session.analysis() {
            metrics_ui(ui, a, session);
        }
        moved.then_some(Edit::SetQ(q))
    }
}

/// The figures of the configuration (the heatmap's list, [`Figure::ALL`]), the available
/// torques and what limits them.
fn metrics_ui(
    ui: &mut egui::Ui,
    a: &opspace::Analysis<opspace::spatial::dynamics::Kinematics>,
    session: &Session,
) {
    let sample = Sample::from(a);
    egui::Grid::new("metrics").striped(true).show(ui, |ui| {
        let row = |ui: &mut egui::Ui, k: &str, v: String| {
            ui.label(k);
            ui.label(v);
            ui.end_row();
        };
        for figure in Figure::ALL {
            let value = figure.of(&sample);
            // Ev has no figures at a singular configuration (no γv): say so.
            let text = match figure {
                Figure::NormEMaxSpeed | Figure::CondEMaxSpeed
                    if a.transmission_max_speed.is_none() =>
                {
                    "singular".to_owned()
                }
                _ => fmt(value),
            };
            row(ui, &figure.label(), text);
        }
        // What the paper argues against, beside r0: the ellipsoid's smallest semi-axis.
        if let Some(m) = session.measures() {
            if let Some(s) = m.sigma_min_zero() {
                row(ui, "σ_min(E0), the ellipsoid's (m/s²)", fmt(s));
                if s > 0.0 {
                    row(ui, "r0 / σ_min (1 to √n)", fmt(a.iso_accel_zero.radius / s));
                }
            }
            row(ui, "isotropic force (N)", fmt(m.force.iso_force));
        }
        let list = |g: &[f64]| g.iter().map(|v| fmt(*v)).collect::<Vec<_>>().join(", ");
        row(ui, "γ0 (N·m)", list(&a.gamma_zero.gamma));
        let gv = a
            .gamma_max_speed
            .as_ref()
            .map_or("singular".to_owned(), |g| list(&g.gamma));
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
            if let Some(j) = a.gamma_zero.least_margin(session.arm()) {
                limits.push(format!("joint {} has the least margin", j + 1));
            }
        }
        row(ui, "limits", limits.join("; "));
    });
}
