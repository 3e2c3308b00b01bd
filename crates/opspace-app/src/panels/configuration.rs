//! The configuration panel of every arm: a slider per joint and the figures at the
//! configuration (the metrics grid, with the pinned reference's column).

use opspace::model::JointKind;

use crate::draw::fmt;
use crate::panels::metrics::{metrics_ui, Compared};
use crate::session::{Edit, Session};

/// The configuration panel. It keeps where its first slider is, for the smoke tests.
#[derive(Debug, Default)]
pub struct ConfigurationPanel {
    /// The middle of joint 1's slider rail (points).
    pub joint_slider: Option<egui::Pos2>,
}

impl ConfigurationPanel {
    /// Draws the joint sliders and the metrics grid; returns the new configuration when a
    /// slider moved. A joint with stops slides between them, a continuous joint over a
    /// turn; a configuration outside the workspace box is allowed (to look at it), and said.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        let chain = session.chain();
        let mut q = session.q().to_vec();
        let mut moved = false;
        for (i, j) in chain.joints().iter().enumerate() {
            let (unit, range) = match j.kind {
                JointKind::Prismatic => ("m", j.range.min..=j.range.max),
                JointKind::Revolute => ("rad", j.range.min..=j.range.max),
                JointKind::Continuous => ("rad", -std::f64::consts::PI..=std::f64::consts::PI),
            };
            // A planar arm's joints are called joint1, joint2, … in its chain: said once.
            let label = if j.name.is_empty() || j.name == format!("joint{}", i + 1) {
                format!("joint {} ({unit})", i + 1)
            } else {
                format!("joint {} {} ({unit})", i + 1, j.name)
            };
            let response = ui.add(egui::Slider::new(&mut q[i], range).text(label));
            if i == 0 {
                // The middle of the rail: the response spans the rail, the number box and
                // the label, whose middle is at the box's edge.
                let rect = response.rect;
                let rail = rect.left() + 0.5 * ui.spacing().slider_width.min(rect.width());
                self.joint_slider = Some(egui::pos2(rail, rect.center().y));
            }
            moved |= response.changed();
        }
        let outside: Vec<String> = session
            .q()
            .iter()
            .zip(chain.workspace().joint_ranges())
            .enumerate()
            .filter(|(_, (v, r))| !r.is_periodic() && !(r.min..=r.max).contains(*v))
            .map(|(i, (_, r))| format!("joint {} outside [{}, {}]", i + 1, fmt(r.min), fmt(r.max)))
            .collect();
        let note = if outside.is_empty() {
            String::new()
        } else {
            format!("outside the workspace box: {}", outside.join(", "))
        };
        // The line is kept, empty or not, so that the figures below do not move.
        ui.add(egui::Label::new(
            egui::RichText::new(note).color(crate::draw::palette::ERROR),
        ));
        let reference = session.reference().map(|p| Compared {
            name: p.design().name(),
            placed: p.placed(),
            same_q: p.placed().q() == session.q(),
        });
        metrics_ui(ui, session.placed(), reference.as_ref());
        moved.then_some(Edit::SetQ(q))
    }
}
