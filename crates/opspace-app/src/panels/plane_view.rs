//! The arm view: the arm, its acceleration polytopes D_a0 and D_av, their inscribed
//! circles and the gravity-biased set (Figs. 3 and 4), with the tool draggable.

use egui::{Color32, Stroke};
use egui_plot::{Line, LineStyle, PlotPoints, Points};
use opspace::dynamics::kinematics::inverse_position;

use crate::draw::{palette, planar, plot_circle, plot_outline, view_plot, Outline};
use crate::panels::export::{slug, Export, ARM_VIEW_ITEMS};
use crate::session::{Edit, Session};

/// The arm view of a planar arm. The analyses, the design's and the pinned reference's,
/// are the session's.
#[derive(Debug, Default)]
pub struct PlaneView {
    /// Draw Yoshikawa's manipulability ellipses of E0 and Ev beside the polytopes.
    pub show_ellipses: bool,
    /// Draw the force polygon (eq. 16) at the tool, on its own scale.
    pub show_force: bool,
    /// The Export menu: the arm view and the polytopes as figures.
    pub export: Export,
}

impl PlaneView {
    /// Draws the arm and its polytopes; returns the configuration that puts the tool
    /// where the user dragged it.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        // Borrow what the plot draws; no per-frame copy of the whole analysis.
        let a = session.analysis()?;
        let arm = session.arm()?;
        let reach = arm.reach();
        let tool = a.placement.tool_in_plane();
        let p0 = planar(a.polytope_zero());
        let pv = planar(a.polytope_max_speed());
        let pg = planar(a.polytope_gravity_biased());
        // The pinned reference at the same configuration: its D_a0 as an outline, and one
        // acceleration scale for both, so that a larger polytope looks larger.
        let reference: Vec<Vec<f64>> = session
            .reference()
            .filter(|p| p.placed().q() == session.q())
            .and_then(|p| p.placed().analysis())
            .map(|ra| planar(ra.polytope_zero()))
            .unwrap_or_default();
        let reference = reference.as_slice();
        let biggest = p0
            .iter()
            .chain(&pg)
            .chain(reference)
            .map(|p| p[0].hypot(p[1]))
            .fold(1e-9, f64::max);
        let scale = 0.6 * reach / biggest;
        ui.label(format!(
            "Polytopes at the tool: 1 m on the plot = {:.1} m/s²{}; drag the tool to move the arm",
            1.0 / scale,
            if reference.is_empty() {
                ""
            } else {
                " (scale shared with the reference)"
            }
        ));
        // Colours that read on both themes (the browser follows the system's light theme).
        let dark = ui.visuals().dark_mode;
        let joint_colour = if dark { Color32::WHITE } else { Color32::BLACK };
        let biased_colour = if dark {
            Color32::LIGHT_GRAY
        } else {
            Color32::DARK_GRAY
        };
        // The force polygon (x, y rows of the task) and its scale: its farthest corner at half
        // the reach.
        let force = self.show_force.then(|| match session.measures() {
            // An (x, y) task: the session's force polygon.
            Some(m) if a.model.jacobian.nrows() == 2 => m.force.clone(),
            // An (x, y, φ) task: the forces at zero tool moment (J's x, y rows).
            _ => {
                let limits: Vec<_> = arm.links().iter().map(|l| l.limits_zero).collect();
                let j = a.model.jacobian.rows(0, 2).into_owned();
                opspace::analysis::measures::force_polytope(&j, &a.gravity_torque, &limits)
            }
        });
        let force_scale = force.as_ref().map_or(1.0, |f| {
            let far = f
                .vertices
                .iter()
                .map(|v| v[0].hypot(v[1]))
                .fold(0.0, f64::max);
            if far > 0.0 {
                0.5 * reach / far
            } else {
                1.0
            }
        });
        let resp = view_plot("arm", ui, 420.0, false)
            .include_x(-reach * 1.05)
            .include_x(reach * 1.05)
            .include_y(-reach * 1.05)
            .include_y(reach * 1.05)
            .show(ui, |plot| {
                let pts = opspace::dynamics::kinematics::drawn_points(arm, session.q());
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
                let (blue, orange) = (palette::ZERO, palette::MAX_SPEED);
                plot_outline(
                    plot,
                    "D_a0 (zero velocity)",
                    Outline::new(&p0, tool, scale, tol),
                    palette::fill(blue, dark),
                    Stroke::new(1.5, blue),
                );
                if !pv.is_empty() {
                    plot_outline(
                        plot,
                        "D_av (max velocity)",
                        Outline::new(&pv, tool, scale, tol),
                        palette::fill(orange, dark),
                        Stroke::new(1.5, orange),
                    );
                }
                let outline = Outline::new(reference, tool, scale, tol).closed_line();
                if outline.len() > 1 {
                    plot.line(
                        Line::new("reference D_a0", PlotPoints::from(outline))
                            .style(LineStyle::dotted_dense())
                            .width(1.5)
                            .color(joint_colour),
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
                if let Some(f) = force.as_ref().filter(|f| f.vertices.len() > 2) {
                    let mut outline: Vec<[f64; 2]> = f
                        .vertices
                        .iter()
                        .map(|v| [tool[0] + force_scale * v[0], tool[1] + force_scale * v[1]])
                        .collect();
                    outline.push(outline[0]);
                    plot.line(
                        Line::new("force polygon", PlotPoints::from(outline))
                            .width(1.5)
                            .color(FORCE_COLOUR),
                    );
                }
                if self.show_ellipses {
                    for (name, m, c) in [
                        ("E0's ellipse", Some(&a.e_zero), blue),
                        ("Ev's ellipse", a.e_max_speed.as_ref(), orange),
                    ] {
                        let outline = m
                            .map(|m| ellipse_outline(m, tool, scale))
                            .unwrap_or_default();
                        if outline.len() > 1 {
                            plot.line(
                                Line::new(name, PlotPoints::from(outline))
                                    .style(LineStyle::dashed_dense())
                                    .width(1.5)
                                    .color(c),
                            );
                        }
                    }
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
                        .width(2.0)
                        .color(palette::TOUCH),
                    );
                }
            });
        // The legend below the plot, where it covers nothing.
        ui.horizontal_wrapped(|ui| {
            // A key is one piece, its square and its words: it moves to the next row whole
            // (a square at the end of a row and its words on the next read as another key's).
            let key = |ui: &mut egui::Ui, c: Color32, text: &str| {
                let colour = ui.visuals().text_color();
                let font = egui::TextStyle::Body.resolve(ui.style());
                let width = ui.available_width().max(40.0) - 14.0;
                let galley = ui.painter().layout(text.to_owned(), font, colour, width);
                let size = egui::vec2(14.0 + galley.size().x, galley.size().y.max(10.0));
                let (rect, response) = ui.allocate_exact_size(size, egui::Sense::hover());
                response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, text));
                let first_row = rect.left_top() + egui::vec2(5.0, 0.5 * galley.rows[0].height());
                let square = egui::Rect::from_center_size(first_row, egui::vec2(10.0, 10.0));
                ui.painter().rect_filled(square, 0.0, c);
                ui.painter()
                    .galley(rect.left_top() + egui::vec2(14.0, 0.0), galley, colour);
            };
            key(ui, palette::ZERO, "D_a0 and r0 (zero velocity)");
            key(ui, palette::MAX_SPEED, "D_av and rv (max velocity)");
            key(ui, palette::TOUCH, "r0 touches");
            key(ui, biased_colour, "gravity-biased set (Fig. 3, dashed)");
            if !reference.is_empty() {
                key(ui, joint_colour, "reference D_a0 (dotted)");
            }
            if let Some(f) = &force {
                key(
                    ui,
                    FORCE_COLOUR,
                    &format!(
                        "force polygon (1 m on the plot = {:.0} N; isotropic force {:.1} N)",
                        1.0 / force_scale,
                        f.iso_force
                    ),
                );
            }
            ui.checkbox(&mut self.show_force, "force polygon (eq. 16)");
            ui.checkbox(&mut self.show_ellipses, "manipulability ellipses (dashed)")
                .on_hover_text(
                    "Yoshikawa's dynamic manipulability ellipses of E0 and Ev, on the \
                     polytopes' scale: what the paper argues against",
                );
        });
        if let Some(c) = self.export.ui(ui, "Export arm view…", &ARM_VIEW_ITEMS) {
            let options = opspace_figures::ArmOptions {
                ellipsoids: self.show_ellipses,
            };
            let name = session.design().name();
            let stem = format!("{}-{}", slug(name), slug(ARM_VIEW_ITEMS[c.item].name));
            // The arm view with the pinned reference, as the view shows it.
            let reference = session.reference_arm().cloned();
            self.export.deliver(&stem, c.format, || {
                if c.item == 0 {
                    opspace_figures::arm_view(arm, name, session.q(), options, reference.as_ref())
                } else {
                    opspace_figures::polytopes_view(arm, name, session.q(), options)
                }
                .map_err(|e| e.to_string())
            });
        }
        if !resp.response.dragged() {
            return None;
        }
        let pos = resp.response.interact_pointer_pos()?;
        let p = resp.transform.value_from_position(pos);
        inverse_position(arm, session.q(), [p.x, p.y]).map(Edit::SetQ)
    }
}

/// The force polygon's colour.
const FORCE_COLOUR: Color32 = Color32::from_rgb(170, 90, 220);

/// The outline of the manipulability ellipse of `m`'s first two rows (the (x, y) part) at
/// `centre`, `scale` metres of the plot per m/s²: 65 points, closed.
fn ellipse_outline(
    m: &opspace::nalgebra::DMatrix<f64>,
    centre: [f64; 2],
    scale: f64,
) -> Vec<[f64; 2]> {
    let rows = m.nrows().min(2);
    if rows < 2 {
        return Vec::new();
    }
    let xy = m.rows(0, 2).into_owned();
    let Some(e) = opspace::analysis::measures::manipulability_ellipsoid(&xy) else {
        return Vec::new();
    };
    (0..=64)
        .map(|k| {
            let t = std::f64::consts::TAU * f64::from(k) / 64.0;
            let (s, c) = t.sin_cos();
            let (a, b) = (e.semi_axes[0] * c * scale, e.semi_axes[1] * s * scale);
            [
                centre[0] + a * e.axes[0][0] + b * e.axes[1][0],
                centre[1] + a * e.axes[0][1] + b * e.axes[1][1],
            ]
        })
        .collect()
}
