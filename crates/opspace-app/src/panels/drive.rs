//! Motors and gears in the explorer, for every arm: the actuator editor of a joint (its
//! limits, or a motor and a gear picked from the catalogue with a ratio, and what follows
//! shown live), and the drive study in the optimize panel (motors and ratios under a mass
//! budget, and its trade-off by mass).

use std::sync::OnceLock;

use opspace::error::FieldPath;
use opspace::model::actuator::{ActuatorSpec, Drive, Placement};
use opspace::model::catalogue::Catalogue;
use opspace::model::AnyDesign;
use opspace::optimize::drives::{
    evaluate_summary, DriveConstraints, DriveOptimizer, DriveOptions, DriveReport,
};
use opspace::workspace::BOX_SEED;
use opspace::DesignError;

use crate::draw::fmt;
use crate::draw::palette::ERROR as ERROR_COLOUR;
use crate::panels::fields::FieldsOutcome;
use crate::panels::optimize::{run_words, Mark, Panelled};
use crate::session::Session;

/// The built-in catalogue (`assets/actuators/catalogue.json`), read once.
pub(crate) fn catalogue() -> &'static Catalogue {
    static CATALOGUE: OnceLock<Catalogue> = OnceLock::new();
    CATALOGUE.get_or_init(Catalogue::builtin)
}

/// The catalogue drive whose peak torque at `speed` (rad/s) is nearest `peak` (N·m), in
/// ratio: what "motor and gear" starts from, so that the arm does not jump.
fn nearest_drive(peak: f64, speed: f64) -> Option<Drive> {
    let c = catalogue();
    let mut best: Option<(f64, Drive)> = None;
    for m in &c.motors {
        for g in &c.gears {
            let top = m.no_load_speed / speed;
            let ratios: Vec<f64> = if g.is_continuous() {
                let [lo, hi] = g.ratio_bounds();
                vec![lo, (lo * hi).sqrt(), hi]
            } else {
                g.ratios.iter().map(|r| r.ratio).collect()
            };
            for r in ratios.into_iter().filter(|&r| r < top) {
                let d = Drive {
                    motor: m.clone(),
                    gear: g.at(r),
                    placement: Placement::Before,
                };
                let miss = (d.torque_at(0.0).max(1e-9) / peak.max(1e-9)).ln().abs();
                if best.as_ref().is_none_or(|(b, _)| miss < *b) {
                    best = Some((miss, d));
                }
            }
        }
    }
    best.map(|(_, d)| d)
}

/// A joint's actuator below its fields: a choice between its limits and a motor and a gear
/// from the catalogue; for a drive, the motor, the gear family, the ratio and where its
/// mass sits, then Γ̄0, Γ̄v, the top speed, the armature and the mass that follow (or why
/// the drive cannot move the joint at its operating speed). `at` is the actuator's path
/// in the design file (`links[1].actuator`); `same_row` draws the panel's own widgets after
/// the choice, on its row. Sets `out.changed` when it changes the actuator.
pub(crate) fn drive_ui(
    ui: &mut egui::Ui,
    at: &FieldPath,
    a: &mut ActuatorSpec,
    out: &mut FieldsOutcome,
    same_row: impl FnOnce(&mut egui::Ui),
) {
    let id = at.to_string();
    let speed = a.max_speed;
    let mut driven = a.drive.is_some();
    ui.horizontal(|ui| {
        let label = ui.label("actuator");
        egui::ComboBox::from_id_salt(("actuator kind", &id))
            .selected_text(if driven {
                "motor and gear"
            } else {
                "by its limits"
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut driven, false, "by its limits")
                    .on_hover_text("the paper's two numbers: no armature, no mass of its own");
                ui.selectable_value(&mut driven, true, "motor and gear")
                    .on_hover_text(
                        "a motor and a gear from the catalogue: the torques, the top speed, \
                         the armature and the mass the arm carries follow",
                    );
            })
            .response
            .labelled_by(label.id);
        same_row(ui);
    });
    if driven != a.drive.is_some() {
        if driven {
            if let Some(d) = nearest_drive(a.peak_torque, speed) {
                *a = ActuatorSpec::driven(d, speed);
                out.changed = true;
            }
        } else {
            *a = ActuatorSpec::limits(a.peak_torque, a.torque_at_max_speed, speed);
            out.changed = true;
        }
    }
    let Some(drive) = a.drive.as_mut() else {
        return;
    };
    let c = catalogue();
    let mut changed = false;
    egui::Grid::new(("drive", &id))
        .num_columns(2)
        .show(ui, |ui| {
            let label = ui.label("motor");
            egui::ComboBox::from_id_salt(("motor", &id))
                .selected_text(&drive.motor.name)
                .width(190.0)
                .show_ui(ui, |ui| {
                    for m in &c.motors {
                        let label = format!("{} ({} kg)", m.name, fmt(m.mass));
                        if ui
                            .selectable_label(drive.motor.name == m.name, label)
                            .on_hover_text(&m.source)
                            .clicked()
                        {
                            drive.motor = m.clone();
                            changed = true;
                        }
                    }
                })
                .response
                .labelled_by(label.id);
            ui.end_row();
            let label = ui.label("gear");
            egui::ComboBox::from_id_salt(("gear", &id))
                .selected_text(&drive.gear.name)
                .width(190.0)
                .show_ui(ui, |ui| {
                    for g in &c.gears {
                        let label = format!("{} ({} kg)", g.name, fmt(g.mass));
                        if ui
                            .selectable_label(drive.gear.name == g.name, label)
                            .on_hover_text(&g.source)
                            .clicked()
                        {
                            drive.gear = g.at(drive.gear.ratio);
                            changed = true;
                        }
                    }
                })
                .response
                .labelled_by(label.id);
            ui.end_row();
            let label = ui.label("ratio N");
            match c.gear(&drive.gear.name) {
                Some(family) if !family.is_continuous() => {
                    egui::ComboBox::from_id_salt(("ratio", &id))
                        .selected_text(format!("{}:1", ratio_text(drive.gear.ratio)))
                        .show_ui(ui, |ui| {
                            for r in &family.ratios {
                                let label = format!(
                                    "{}:1 (up to {} N·m)",
                                    ratio_text(r.ratio),
                                    fmt(r.max_output_torque)
                                );
                                if ui
                                    .selectable_label(drive.gear.ratio == r.ratio, label)
                                    .clicked()
                                {
                                    drive.gear = family.at(r.ratio);
                                    changed = true;
                                }
                            }
                        })
                        .response
                        .labelled_by(label.id);
                }
                Some(family) => {
                    let [lo, hi] = family.ratio_bounds();
                    let mut r = drive.gear.ratio;
                    if ui
                        .add(egui::Slider::new(&mut r, lo..=hi).logarithmic(true))
                        .labelled_by(label.id)
                        .changed()
                    {
                        drive.gear = family.at(r);
                        changed = true;
                    }
                }
                // A gear the catalogue does not hold (from a file): its ratio as a number.
                None => {
                    let mut r = drive.gear.ratio;
                    if ui
                        .add(egui::DragValue::new(&mut r).range(1.0..=1000.0))
                        .labelled_by(label.id)
                        .changed()
                    {
                        drive.gear.ratio = r;
                        changed = true;
                    }
                }
            }
            ui.end_row();
            let label = ui.label("mass on");
            egui::ComboBox::from_id_salt(("placement", &id))
                .selected_text(match drive.placement {
                    Placement::Before => "the link before",
                    Placement::After => "the link it moves",
                })
                .show_ui(ui, |ui| {
                    changed |= ui
                        .selectable_value(
                            &mut drive.placement,
                            Placement::Before,
                            "the link before",
                        )
                        .changed();
                    changed |= ui
                        .selectable_value(
                            &mut drive.placement,
                            Placement::After,
                            "the link it moves",
                        )
                        .changed();
                })
                .response
                .labelled_by(label.id);
            ui.end_row();
        });
    match drive.output(at, speed) {
        Ok(o) => {
            ui.label(format!(
                "peak {} N·m, {} N·m at {} rad/s; top speed {} rad/s; armature {} kg·m²; \
                 mass {} kg{}",
                fmt(o.peak_torque),
                fmt(o.torque_at_max_speed),
                fmt(speed),
                fmt(o.top_speed),
                fmt(o.armature),
                fmt(o.mass),
                drive
                    .motor
                    .rated_torque
                    .map(|r| format!(
                        "; rated {} N·m continuous",
                        fmt(r * drive.gear.ratio * drive.gear.efficiency)
                    ))
                    .unwrap_or_default()
            ));
        }
        Err(e) => {
            ui.colored_label(ERROR_COLOUR, e.detail());
        }
    }
    // The limits follow the drive (and the operating speed, which the fields edit).
    let drive = drive.clone();
    let next = ActuatorSpec::driven(drive, speed);
    let same = |x: f64, y: f64| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan());
    if changed
        || !same(next.peak_torque, a.peak_torque)
        || !same(next.torque_at_max_speed, a.torque_at_max_speed)
    {
        *a = next;
        out.changed |= changed;
    }
}

/// A ratio as a data sheet writes it: `50`, `3.5`, `7.42`.
fn ratio_text(r: f64) -> String {
    let s = format!("{r:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// What the designer sets of a drive study.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveSettings {
    /// Σ drive mass ≤ this (kg).
    pub mass_budget: f64,
    /// Move length between a planar arm's links.
    pub lengths: bool,
    /// The trade-off's mass range (kg) and its count of budgets.
    pub sweep_range: [f64; 2],
    /// See [`DriveSettings::sweep_range`].
    pub sweep_count: usize,
}

impl Default for DriveSettings {
    fn default() -> Self {
        Self {
            mass_budget: 4.0,
            lengths: true,
            sweep_range: [2.0, 8.0],
            sweep_count: 4,
        }
    }
}

impl Panelled for DriveOptimizer {
    type Settings = DriveSettings;
    const SWEEP_NOTE: &'static str = " (each its own study)";

    fn design_of(design: &AnyDesign) -> Option<&AnyDesign> {
        Some(design)
    }

    fn settings_ui(ui: &mut egui::Ui, s: &mut DriveSettings, session: &Session) {
        ui.horizontal(|ui| {
            let label = ui.label("mass budget (kg)");
            ui.add(
                egui::DragValue::new(&mut s.mass_budget)
                    .range(0.1..=200.0)
                    .speed(0.05),
            )
            .labelled_by(label.id)
            .on_hover_text("Σ (motor + gear) mass of every joint's drive");
        });
        if session.planar().is_some() {
            ui.checkbox(&mut s.lengths, "link lengths too (the reach kept)");
        }
        ui.label(format!(
            "from the built-in catalogue: {} motors, {} gear sets; each joint keeps its \
             operating speed",
            catalogue().motors.len(),
            catalogue().gears.len()
        ));
    }

    fn constraints(s: &DriveSettings, _: &AnyDesign) -> Result<DriveConstraints, DesignError> {
        Ok(DriveConstraints {
            catalogue: catalogue().clone(),
            lengths: s.lengths,
            ..DriveConstraints::new(s.mass_budget)
        })
    }

    /// The explorer's search: fewer samples than the CLI's per evaluation, the summary's
    /// default for the report.
    fn options(_: &DriveSettings) -> DriveOptions {
        DriveOptions {
            samples: 256,
            report_samples: opspace::workspace::chain::DEFAULT_SAMPLES,
            seed: BOX_SEED,
            max_rounds: 4,
            ..DriveOptions::default()
        }
    }

    fn sweep_settings_ui(ui: &mut egui::Ui, s: &mut DriveSettings, _: &Session) {
        ui.horizontal_wrapped(|ui| {
            let from = ui.label("Σ drive mass from (kg)");
            ui.add(
                egui::DragValue::new(&mut s.sweep_range[0])
                    .range(0.1..=200.0)
                    .speed(0.05),
            )
            .labelled_by(from.id);
            let to = ui.label("to");
            ui.add(
                egui::DragValue::new(&mut s.sweep_range[1])
                    .range(0.1..=200.0)
                    .speed(0.05),
            )
            .labelled_by(to.id);
            let count = ui.label("budgets");
            ui.add(egui::DragValue::new(&mut s.sweep_count).range(2..=12))
                .labelled_by(count.id);
        });
    }

    fn budgets(s: &DriveSettings, _: &AnyDesign) -> Result<Vec<f64>, DesignError> {
        opspace::optimize::budgets(s.sweep_range[0], s.sweep_range[1], s.sweep_count)
    }

    fn mark(design: &AnyDesign, o: &DriveOptions) -> Option<Mark> {
        let s = evaluate_summary(design, o.report_samples, BOX_SEED).ok()?;
        Some(Mark {
            name: design.name().to_owned(),
            budget_value: design.drive_mass(),
            averages: [s.mean_iso_accel_zero, s.mean_iso_accel_max_speed],
        })
    }

    fn objective_label(_: &DriveSettings) -> &'static str {
        "−(ā0 + āv) (m/s²)"
    }

    fn report_words(r: &DriveReport, _: &DriveConstraints) -> (String, Vec<String>) {
        let drives = r
            .choices
            .iter()
            .enumerate()
            .map(|(i, c)| {
                format!(
                    "joint {}: {} + {} at {}:1 (peak {} N·m, {} kg)",
                    i + 1,
                    c.motor,
                    c.gear,
                    ratio_text(c.ratio),
                    fmt(c.peak_torque),
                    fmt(c.mass)
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        let words = format!(
            "{}, drives {} of {} kg: {drives}",
            run_words(r.steps, &r.before, &r.after),
            fmt(r.drive_mass),
            fmt(r.mass_budget),
        );
        let at_budget = (r.drive_mass >= 0.98 * r.mass_budget)
            .then(|| format!("the drives' mass at the budget, {} kg", fmt(r.mass_budget)));
        (words, at_budget.into_iter().collect())
    }
}
