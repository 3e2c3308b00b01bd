//! The arm view: the arm, its acceleration polytopes D_a0 and D_av, their inscribed
//! circles and the gravity-biased set (Figs. 3 and 4), with the tool draggable.

use egui::{Color32, Stroke};
use egui_plot::{Line, LineStyle, PlotPoints, Points};
use opspace::kinematics::inverse_position;

use crate::draw::{planar, plot_circle, plot_outline, view_plot, Outline};
use crate::session::{Edit, Session};

/// The arm view. It keeps nothing of its own: the analysis is the session's.
#[derive(Debug, Default)]
pub struct ArmView;

impl ArmView {
    /// Draws the arm and its polytopes; returns the configuration that puts the tool
    /// where the user dragged it.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        // Borrow what the plot draws; no per-frame copy of the whole analysis.
        let a = session.analysis()?;
        let arm = session.arm();
        let reach = arm.reach();
        let tool = a.chain.tool_in_base();
        let p0 = planar(arm, a.polytope_zero());
        let pv = planar(arm, a.polytope_max_speed());
        let pg = planar(arm, a.polytope_gravity_biased(arm));
        let biggest = p0
            .iter()
            .chain(&pg)
            .map(|p| p[0].hypot(p[1]))
            .fold(1e-9, f64::max);
        let scale = 0.6 * reach / biggest;
        ui.label(format!(
            "Polytopes at the tool: 1 m on the plot = {:.1} m/s²; drag the tool to move the arm",
            1.0 / scale
        ));
        // Colours that read on both themes (the browser follows the system's light theme).
        let dark = ui.visuals().dark_mode;
        let joint_colour = if dark { Color32::WHITE } else { Color32::BLACK };
        let biased_colour = if dark {
            Color32::LIGHT_GRAY
        } else {
            Color32::DARK_GRAY
        };
        let resp = view_plot("arm", ui, 420.0, false)
            .include_x(-reach * 1.05)
            .include_x(reach * 1.05)
            .include_y(-reach * 1.05)
            .include_y(reach * 1.05)
            .legend(egui_plot::Legend::default().position(egui_plot::Corner::LeftBottom))
            .show(ui, |plot| {
                let pts: Vec<[f64; 2]> = a.chain.points_in_base.clone();
                plot.line(
                    Line::new("arm", PlotPoints::from(pts.clone()))
                        .width(4.0)
                        .color(Color32::GRAY),
                );
                plot.points(
                    Points::new("joints", PlotPoints::from(pts))
                        .radius(4.0)
                        .color(joint_colour),
                );
                let tol = 1e-4 * reach;
                let blue = Color32::from_rgb(80, 160, 255);
                let orange = Color32::from_rgb(255, 150, 60);
                plot_outline(
                    plot,
                    "D_a0 (zero velocity)",
                    Outline::new(&p0, tool, scale, tol),
                    Color32::from_rgba_unmultiplied(80, 160, 255, 40),
                    Stroke::new(1.5, blue),
                );
                if !pv.is_empty() {
                    plot_outline(
                        plot,
                        "D_av (max velocity)",
                        Outline::new(&pv, tool, scale, tol),
                        Color32::from_rgba_unmultiplied(255, 150, 60, 40),
                        Stroke::new(1.5, orange),
                    );
                }
                let biased = Outline::new(&pg, tool, scale, tol).closed_line();
                if biased.len() > 1 {
                    plot.line(
                        Line::new("gravity-biased (Fig. 3)", PlotPoints::from(biased))
                            .style(LineStyle::dashed_loose())
                            .color(biased_colour),
                    );
                }
                let r0 = a.iso_accel_zero.radius * scale;
                let rv = a.iso_accel_max_speed.radius * scale;
                plot_circle(plot, "r0 circle", tool, r0, tol, blue);
                plot_circle(plot, "rv circle", tool, rv, tol, orange);
                let u = &a.iso_accel_zero.direction;
                if r0 > tol {
                    plot.line(
                        Line::new(
                            "touching direction",
                            PlotPoints::from(vec![
                                tool,
                                [tool[0] + r0 * u[0], tool[1] + r0 * u[1]],
                            ]),
                        )
                        .color(Color32::from_rgb(230, 150, 0)),
                    );
                }
            });
        if !resp.response.dragged() {
            return None;
        }
        let pos = resp.response.interact_pointer_pos()?;
        let p = resp.transform.value_from_position(pos);
        inverse_position(arm, session.q(), [p.x, p.y]).map(Edit::SetQ)
    }
}
