//! The summary, file and optimize panels (right) and the frame-time overlay.

use super::*;

impl ExplorerApp {
    pub(super) fn summary_ui(&mut self, ui: &mut egui::Ui) {
        let t0 = Instant::now();
        if self.ensure_summaries() {
            ui.ctx().request_repaint();
        }
        self.compute_ms += t0.elapsed().as_secs_f32() * 1000.0;
        let Some(s) = self.summaries.as_ref() else {
            return;
        };
        let (own, reference) = (s.own.value, s.reference.as_ref().map(|r| r.value));
        let two_link = self.arm.dof() == 2 && !self.arm.has_orientation();
        let note = match &s.reference {
            Some(r) if r.refining.is_some() => r.note(two_link),
            _ => s.own.note(two_link),
        };
        let torque = self.valid_design.sum_peak_torque();
        let ref_torque = self.state.reference.as_ref().map(Design::sum_peak_torque);
        egui::Grid::new("summary").striped(true).show(ui, |ui| {
            ui.label("");
            ui.label("this design");
            if reference.is_some() {
                ui.label("reference");
                ui.label("change");
            }
            ui.end_row();
            let row = |ui: &mut egui::Ui, k: &str, v: f64, r: Option<f64>| {
                ui.label(k);
                ui.label(fmt(v));
                if let Some(r) = r {
                    ui.label(fmt(r));
                    ui.label(pct(v, r));
                }
                ui.end_row();
            };
            row(
                ui,
                "ā0 (m/s²)",
                own.mean_iso_accel_zero,
                reference.map(|r| r.mean_iso_accel_zero),
            );
            row(
                ui,
                "āv (m/s²)",
                own.mean_iso_accel_max_speed,
                reference.map(|r| r.mean_iso_accel_max_speed),
            );
            row(
                ui,
                "global cost (s²/m)",
                own.global_cost.unwrap_or(f64::NAN),
                reference.and_then(|r| r.global_cost),
            );
            row(
                ui,
                "Σ peak torque (N·m)",
                torque,
                ref_torque.filter(|_| reference.is_some()),
            );
        });
        ui.label(egui::RichText::new(note).small().weak());
        ui.horizontal(|ui| {
            if ui.button("Pin as reference").clicked() {
                self.state.reference = Some(self.valid_design.clone());
                self.summaries = None;
            }
            if self.state.reference.is_some() && ui.button("Unpin").clicked() {
                self.state.reference = None;
                self.summaries = None;
            }
        });
    }

    /// Open/save dialogs, and a typed path for scripted use.
    #[cfg(not(target_arch = "wasm32"))]
    pub(super) fn native_file_ui(&mut self, ui: &mut egui::Ui) {
        let mut load: Option<std::path::PathBuf> = None;
        let mut save: Option<std::path::PathBuf> = None;
        ui.horizontal(|ui| {
            if ui.button("Open…").clicked() {
                load = rfd::FileDialog::new()
                    .add_filter("design", &["json"])
                    .pick_file();
            }
            if ui.button("Save as…").clicked() {
                save = rfd::FileDialog::new()
                    .add_filter("design", &["json"])
                    .set_file_name("design.json")
                    .save_file();
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("path");
            ui.add(egui::TextEdit::singleline(&mut self.file_path).desired_width(140.0))
                .labelled_by(label.id);
            if ui.button("Save").clicked() {
                save = Some(self.file_path.clone().into());
            }
            if ui.button("Load").clicked() {
                load = Some(self.file_path.clone().into());
            }
        });
        if let Some(path) = save {
            self.file_path = path.display().to_string();
            if let Err(e) = std::fs::write(&path, self.valid_design.to_json()) {
                self.import_error = Some(format!("{}: {e}", path.display()));
            }
        }
        if let Some(path) = load {
            self.file_path = path.display().to_string();
            match std::fs::read_to_string(&path) {
                Ok(text) => self.import(&text),
                Err(e) => self.import_error = Some(format!("{}: {e}", path.display())),
            }
        }
    }

    pub(super) fn file_ui(&mut self, ui: &mut egui::Ui) {
        #[cfg(not(target_arch = "wasm32"))]
        self.native_file_ui(ui);
        #[cfg(target_arch = "wasm32")]
        ui.horizontal(|ui| {
            if ui.button("Download JSON").clicked() {
                crate::web::download("design.json", &self.valid_design.to_json());
            }
            if ui.button("Upload JSON").clicked() {
                crate::web::upload();
            }
            if ui.button("Copy share link").clicked() {
                let link = crate::web::share_link(&self.valid_design.to_json());
                ui.ctx().copy_text(link);
            }
        });
        #[cfg(target_arch = "wasm32")]
        if let Some(text) = crate::web::take_upload() {
            self.import(&text);
        }
        let label = ui.label("Paste a design (JSON) here, or drop a file on the window (native):");
        ui.add(
            egui::TextEdit::multiline(&mut self.import_text)
                .desired_rows(3)
                .desired_width(f32::INFINITY),
        )
        .labelled_by(label.id);
        if ui.button("Import").clicked() {
            let text = self.import_text.clone();
            self.import(&text);
        }
        if let Some(e) = &self.import_error {
            ui.colored_label(
                Color32::from_rgb(220, 60, 60),
                format!("Error: import failed, design kept: {e}"),
            );
        }
    }

    pub(super) fn optimize_ui(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.horizontal(|ui| {
            ui.radio_value(&mut s.objective_paper_cost, false, "maximize ā0 + āv");
            ui.radio_value(
                &mut s.objective_paper_cost,
                true,
                "paper's global cost (eq. 27)",
            );
        });
        ui.horizontal(|ui| {
            ui.radio_value(&mut s.eq35, false, "fitted masses (paper)");
            ui.radio_value(&mut s.eq35, true, "eq. 35 literally");
        });
        ui.horizontal(|ui| {
            ui.checkbox(&mut s.free_lengths, "lengths");
            ui.checkbox(&mut s.free_com, "centres of mass");
            ui.checkbox(&mut s.free_torques, "peak torques");
        });
        let mut budget_on = s.budget.is_some();
        let mut budget = s.budget.unwrap_or(742.0);
        ui.horizontal(|ui| {
            let label = ui.checkbox(&mut budget_on, "torque budget (N·m)");
            ui.add_enabled(
                budget_on,
                egui::DragValue::new(&mut budget).range(1.0..=10_000.0),
            )
            .labelled_by(label.id);
        });
        s.budget = budget_on.then_some(budget);
        let running = self.run.as_ref().is_some_and(|r| r.optimizer.is_some());
        ui.horizontal(|ui| {
            let run = (!running).then(|| ui.button("Run"));
            // Where it is, for scripted tests that click it (the browser test).
            self.run_button = run.as_ref().map(|r| r.rect.center());
            if run.is_some_and(|r| r.clicked()) {
                self.start_run();
            }
            if running {
                let paused = self.run.as_ref().is_some_and(|r| r.paused);
                if ui.button(if paused { "Resume" } else { "Pause" }).clicked() {
                    if let Some(r) = self.run.as_mut() {
                        r.paused = !r.paused;
                    }
                }
                if ui.button("Cancel").clicked() {
                    self.discard_run();
                }
            }
        });
        let Some(run) = &self.run else { return };
        if let Some(e) = &run.error {
            ui.colored_label(Color32::from_rgb(220, 60, 60), format!("Error: {e}"));
        }
        let (progress, history): (f64, Vec<f64>) = match (&run.optimizer, &run.report) {
            (Some(o), _) => (o.progress(), o.history().to_vec()),
            (None, Some(r)) => (1.0, r.history.clone()),
            _ => (0.0, Vec::new()),
        };
        ui.add(egui::ProgressBar::new(progress as f32).show_percentage());
        let pts: Vec<[f64; 2]> = history
            .iter()
            .enumerate()
            .map(|(i, v)| [i as f64, *v])
            .collect();
        Plot::new("cost")
            .grid_spacing(GRID_SPACING)
            .height(120.0)
            .x_axis_label("iteration")
            .show(ui, |plot| {
                plot.line(Line::new("objective", PlotPoints::from(pts)));
            });
        if let Some(r) = &run.report {
            ui.label(format!(
                "{} iterations: ā0 {} -> {} m/s², āv {} -> {} m/s², Σ torque {} N·m, violation {:.1e}",
                r.iterations,
                fmt(r.before.summary.mean_iso_accel_zero),
                fmt(r.after.summary.mean_iso_accel_zero),
                fmt(r.before.summary.mean_iso_accel_max_speed),
                fmt(r.after.summary.mean_iso_accel_max_speed),
                fmt(r.design.sum_peak_torque()),
                r.constraint_violation
            ));
            ui.horizontal(|ui| {
                if ui.button("Apply").clicked() {
                    self.apply_run();
                }
                if ui.button("Discard").clicked() {
                    self.discard_run();
                }
            });
        }
    }

    /// Starts an optimization from the shown design with the panel's settings.
    pub fn start_run(&mut self) {
        let start = self.valid_design.clone();
        let s = &self.settings;
        let base = if s.eq35 {
            Constraints::paper_eq35(&start)
        } else {
            Constraints::paper(&start)
        };
        let result = base.and_then(|mut c| {
            c.torque_budget = s.budget;
            c.free_lengths = s.free_lengths;
            c.free_com = s.free_com;
            c.free_torques = s.free_torques;
            if s.eq35 {
                c.structure = StructureModel::Eq35;
            }
            let options = OptimizeOptions {
                objective: if s.objective_paper_cost {
                    Objective::PaperCost
                } else {
                    Objective::default_iso_accel()
                },
                report_resolution: 128,
                ..OptimizeOptions::default()
            };
            Optimizer::new(&start, &c, &options)
        });
        self.run = Some(match result {
            Ok(o) => OptimizeRun {
                optimizer: Some(o),
                start,
                paused: false,
                worst_ui_ms: 0.0,
                prior_reference: None,
                report: None,
                error: None,
            },
            Err(e) => OptimizeRun {
                optimizer: None,
                start,
                paused: false,
                worst_ui_ms: 0.0,
                prior_reference: None,
                report: None,
                error: Some(e.to_string()),
            },
        });
    }

    /// Keeps the optimized design (undo returns to the start) and pins the start as reference.
    pub fn apply_run(&mut self) {
        if let Some(run) = self.run.take() {
            if let Some(r) = run.report {
                self.valid_design = run.start.clone();
                self.state.reference = Some(run.start);
                self.summaries = None;
                let _ = self.set_design(r.design);
            }
        }
    }

    /// Drops the run and returns to the start.
    pub fn discard_run(&mut self) {
        if let Some(run) = self.run.take() {
            if run.report.is_some() {
                self.state.reference = run.prior_reference;
                self.summaries = None;
            }
            if let Ok(arm) = Arm::try_new(&run.start) {
                self.accept(run.start, arm);
            }
        }
    }

    /// Runs the optimizer to the end (tests and scripts).
    pub fn run_optimizer_to_end(&mut self) {
        while self.run.as_ref().is_some_and(|r| r.optimizer.is_some()) {
            self.drive_optimizer();
        }
    }

    pub(super) fn frame_time_ui(&self, ctx: &egui::Context) {
        if !self.state.show_frame_time {
            return;
        }
        let n = self.frame_ms.len().max(1) as f32;
        let mean = self.frame_ms.iter().sum::<f32>() / n;
        let worst = self.frame_ms.iter().copied().fold(0.0, f32::max);
        egui::Area::new(egui::Id::unique("frame-time"))
            .anchor(egui::Align2::RIGHT_BOTTOM, egui::vec2(-8.0, -8.0))
            .show(ctx, |ui| {
                ui.label(
                    egui::RichText::new(format!(
                        "update {:.1} ms · frame CPU {:.1} ms (worst {:.1})",
                        self.ui_ms, mean, worst
                    ))
                    .monospace()
                    .small(),
                );
            });
    }
}
