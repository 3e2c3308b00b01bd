//! The arm view, the workspace view and the heatmap (centre).

use super::*;

impl ExplorerApp {
    pub(super) fn arm_view_ui(&mut self, ui: &mut egui::Ui) {
        // Borrow what the plot draws; no per-frame copy of the whole analysis.
        let Some(a) = self.analysis.as_ref() else {
            return;
        };
        let reach = self.arm.reach();
        let tool = a.chain.tool_in_base();
        let p0 = planar(&self.arm, a.polytope_zero());
        let pv = planar(&self.arm, a.polytope_max_speed());
        let pg = planar(&self.arm, a.polytope_gravity_biased(&self.arm));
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
        let resp = Plot::new("arm")
            .grid_spacing(GRID_SPACING)
            .width(ui.available_width())
            .data_aspect(1.0)
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .include_x(-reach * 1.05)
            .include_x(reach * 1.05)
            .include_y(-reach * 1.05)
            .include_y(reach * 1.05)
            .height(ui.available_height().min(420.0))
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
        if resp.response.dragged() {
            if let Some(pos) = resp.response.interact_pointer_pos() {
                let p = resp.transform.value_from_position(pos);
                self.drag_tool_to([p.x, p.y]);
            }
        }
    }

    /// Moves the tool toward `target` (m): closed-form inverse kinematics for two links
    /// (keeping the elbow), damped least squares otherwise.
    pub(super) fn drag_tool_to(&mut self, target: [f64; 2]) {
        let links = self.arm.links();
        if links.len() == 2 {
            let elbow = if self.state.q[1] >= 0.0 {
                Elbow::Positive
            } else {
                Elbow::Negative
            };
            if let Some(q) = inverse_two_link(links[0].length, links[1].length, target, elbow) {
                self.set_q(&q);
            }
            return;
        }
        let mut q = self.state.q.clone();
        for _ in 0..20 {
            let chain = forward(&self.arm, &q);
            let t = chain.tool_in_base();
            let e = [target[0] - t[0], target[1] - t[1]];
            let j = jacobian(&self.arm, &chain);
            let jp = j.rows(0, 2).into_owned();
            let lambda2 = 1e-3;
            let m = &jp * jp.transpose() + opspace::nalgebra::DMatrix::identity(2, 2) * lambda2;
            let Some(mi) = m.try_inverse() else { break };
            let dq = jp.transpose() * mi * opspace::nalgebra::DVector::from_vec(e.to_vec());
            for (qi, d) in q.iter_mut().zip(dq.iter()) {
                *qi += d;
            }
        }
        self.set_q(&q);
    }

    pub(super) fn workspace_view_ui(&mut self, ui: &mut egui::Ui) {
        let reach = self.arm.reach();
        let k = 7;
        let two = self.arm.dof() == 2;
        let elbow = if self.state.q.get(1).copied().unwrap_or(0.0) >= 0.0 {
            Elbow::Positive
        } else {
            Elbow::Negative
        };
        // Two links: the grid is Cartesian and only the elbow matters; otherwise the grid
        // turns q1 and q2 about the current configuration.
        let key = (
            self.valid_design.clone(),
            if two {
                vec![f64::from(u8::from(elbow == Elbow::Positive))]
            } else {
                self.state.q.clone()
            },
        );
        if self.workspace.as_ref().is_none_or(|(k0, _)| k0 != &key) {
            let t0 = Instant::now();
            let mut configs = Vec::new();
            for iy in 0..k {
                for ix in 0..k {
                    let x = -reach + (ix as f64 + 0.5) * 2.0 * reach / k as f64;
                    let y = -reach + (iy as f64 + 0.5) * 2.0 * reach / k as f64;
                    if two {
                        let l = self.arm.links();
                        if let Some(q) = inverse_two_link(l[0].length, l[1].length, [x, y], elbow) {
                            configs.push(q.to_vec());
                        }
                    } else {
                        let mut q = self.state.q.clone();
                        q[0] = -std::f64::consts::PI
                            + (ix as f64 + 0.5) * std::f64::consts::TAU / k as f64;
                        if let Some(q2) = q.get_mut(1) {
                            *q2 = -std::f64::consts::PI
                                + (iy as f64 + 0.5) * std::f64::consts::TAU / k as f64;
                        } else if iy > 0 {
                            // One joint: a single ring of configurations.
                            continue;
                        }
                        configs.push(q);
                    }
                }
            }
            // What the view draws, computed once per design (not per frame).
            let cells = configs
                .iter()
                .filter_map(|q| analyze(&self.arm, q, &[]).ok())
                .map(|a| WorkspaceCell {
                    tool: a.chain.tool_in_base(),
                    polytope: planar(&self.arm, a.polytope_zero()),
                    radius: a.iso_accel_zero.radius,
                })
                .collect();
            self.workspace = Some((key, cells));
            self.compute_ms += t0.elapsed().as_secs_f32() * 1000.0;
        }
        let cells: &[WorkspaceCell] = self.workspace.as_ref().map_or(&[], |w| &w.1);
        let biggest = cells
            .iter()
            .flat_map(|c| &c.polytope)
            .map(|p| p[0].hypot(p[1]))
            .fold(1e-9, f64::max);
        let scale = 0.9 * reach / k as f64 / biggest;
        ui.label(format!(
            "D_a0 and r0 over the workspace (Figs. 2, 5, 6): 1 m = {:.0} m/s²",
            1.0 / scale
        ));
        Plot::new("workspace")
            .grid_spacing(GRID_SPACING)
            .width(ui.available_width())
            .data_aspect(1.0)
            .include_x(-reach * 1.1)
            .include_x(reach * 1.1)
            .include_y(-reach * 1.1)
            .include_y(reach * 1.1)
            .height(ui.available_height().min(420.0))
            .show(ui, |plot| {
                let tol = 1e-4 * reach;
                for c in cells {
                    let t = c.tool;
                    plot_outline(
                        plot,
                        "D_a0",
                        Outline::new(&c.polytope, t, scale, tol),
                        Color32::from_rgba_unmultiplied(80, 160, 255, 30),
                        Stroke::new(1.0, Color32::from_rgb(80, 160, 255)),
                    );
                    let orange = Color32::from_rgb(230, 150, 0);
                    plot_circle(plot, "r0", t, c.radius * scale, tol, orange);
                }
            });
    }

    pub(super) fn heatmap_ui(&mut self, ui: &mut egui::Ui) {
        // Wrapped, so the controls never widen the column beyond the window.
        ui.horizontal_wrapped(|ui| {
            egui::ComboBox::from_label("metric")
                .selected_text(self.state.metric.label())
                .show_ui(ui, |ui| {
                    for m in Metric::ALL {
                        ui.selectable_value(&mut self.state.metric, m, m.label());
                    }
                });
            if self.arm.dof() == 2 && !self.arm.has_orientation() {
                ui.selectable_value(&mut self.state.heatmap_space, Space::Joint, "joint space");
                ui.selectable_value(&mut self.state.heatmap_space, Space::Cartesian, "Cartesian");
            } else {
                let n = self.arm.dof();
                for (name, axis) in ["x joint", "y joint"].iter().zip(0..2) {
                    egui::ComboBox::from_label(*name)
                        .selected_text(format!("q{}", self.state.axes[axis] + 1))
                        .show_ui(ui, |ui| {
                            for j in 0..n {
                                ui.selectable_value(
                                    &mut self.state.axes[axis],
                                    j,
                                    format!("q{}", j + 1),
                                );
                            }
                        });
                }
            }
        });
        // On its own row: a slider does not wrap, and an overflowing row would widen the
        // column (and every plot laid out after it) past the visible area.
        ui.add(egui::Slider::new(&mut self.state.resolution, 16..=256).text("cells per axis"));
        let t0 = Instant::now();
        self.ensure_heatmap(ui.ctx());
        self.compute_ms += t0.elapsed().as_secs_f32() * 1000.0;
        let Some(h) = &self.heatmap else {
            ui.label("no map for this selection");
            return;
        };
        let (x0, x1) = (h.map.x[0], h.map.x[h.map.x.len() - 1]);
        let (y0, y1) = (h.map.y[0], h.map.y[h.map.y.len() - 1]);
        let dx = if h.map.x.len() > 1 {
            (x1 - x0) / (h.map.x.len() - 1) as f64
        } else {
            1.0
        };
        let dy = if h.map.y.len() > 1 {
            (y1 - y0) / (h.map.y.len() - 1) as f64
        } else {
            1.0
        };
        let size = egui::vec2((x1 - x0 + dx) as f32, (y1 - y0 + dy) as f32);
        let center = PlotPoint::new(0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let (lo, hi) = h.range;
        ui.horizontal(|ui| {
            ui.label(format!("{} {}", self.state.metric.label(), fmt(lo)));
            let (rect, _) = ui.allocate_exact_size(egui::vec2(160.0, 12.0), egui::Sense::hover());
            for k in 0..32 {
                let t = k as f32 / 32.0;
                let r = egui::Rect::from_min_max(
                    egui::pos2(rect.left() + t * rect.width(), rect.top()),
                    egui::pos2(rect.left() + (t + 1.0 / 32.0) * rect.width(), rect.bottom()),
                );
                ui.painter().rect_filled(r, 0.0, colormap(f64::from(t)));
            }
            ui.label(fmt(hi));
        });
        let marker = if h.map.space == Space::Joint {
            [
                self.state.q[self.state.axes[0]],
                self.state.q.get(self.state.axes[1]).copied().unwrap_or(0.0),
            ]
        } else {
            self.analysis
                .as_ref()
                .map_or([0.0, 0.0], |a| a.chain.tool_in_base())
        };
        let texture = h.texture.as_ref().map(|t| t.id());
        let resp = Plot::new("heatmap")
            .grid_spacing(GRID_SPACING)
            .width(ui.available_width())
            .data_aspect(1.0)
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .height(ui.available_height().min(360.0))
            .x_axis_label(if h.map.space == Space::Joint {
                format!("q{} (rad)", self.state.axes[0] + 1)
            } else {
                "x (m)".to_owned()
            })
            .show(ui, |plot| {
                if let Some(t) = texture {
                    plot.image(PlotImage::new("map", t, center, size));
                }
                plot.points(
                    Points::new("arm", PlotPoints::from(vec![marker]))
                        .radius(5.0)
                        .color(Color32::RED),
                );
            });
        let nx = h.map.x.len();
        let cell_at = |p: PlotPoint| -> Option<usize> {
            let ix = ((p.x - x0 + 0.5 * dx) / dx).floor();
            let iy = ((p.y - y0 + 0.5 * dy) / dy).floor();
            (ix >= 0.0 && iy >= 0.0 && (ix as usize) < nx && (iy as usize) < h.map.y.len())
                .then(|| iy as usize * nx + ix as usize)
        };
        let mut jump = None;
        if let Some(pos) = resp.response.hover_pos() {
            let p = resp.transform.value_from_position(pos);
            if let Some(k) = cell_at(p) {
                let text = h.map.samples[k]
                    .map_or("out of reach".to_owned(), |s| fmt(self.state.metric.of(&s)));
                resp.response
                    .clone()
                    .on_hover_text_at_pointer(format!("{} = {text}", self.state.metric.label()));
                if resp.response.clicked() {
                    jump = h.map.configuration(k);
                }
            }
        }
        if let Some(q) = jump {
            self.set_q(&q);
        }
    }
}
