//! The configuration panel of a planar arm: the joint sliders and the figures at the
//! configuration (every arm's metrics grid).

use crate::draw::fmt;
use crate::panels::metrics::{metrics_ui, Compared};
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
        let reference = session.pinned().map(|p| Compared {
            name: &p.design().name,
            placed: p.placed(),
            same_q: p.placed().q() == session.q(),
        });
        metrics_ui(ui, session.placed(), reference.as_ref());
        moved.then_some(Edit::SetQ(q))
    }
}
