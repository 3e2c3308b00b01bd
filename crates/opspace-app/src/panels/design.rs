//! The design panel of every arm: presets, undo, redo and reset, the design's name, and
//! every field of the design in its form: a planar arm's links, or a chain's joints and
//! the links they move ([`crate::panels::joints_fields`]).

use std::f64::consts::{PI, TAU};

use opspace::error::FieldPath;
use opspace::model::planar::{LinkSpec, MAX_JOINTS};
use opspace::preset;

use crate::panels::fields::{Field, FieldEditor, FieldsOutcome, Refusal};

use opspace::model::AnyDesign;

use crate::session::{Edit, Session};

/// The design panel. The fields show the session's edited design and every change comes
/// back as an [`Edit`]; the panel keeps only the text of the one field being typed into.
///
/// A field is a slider beside a text box. The slider applies while it is dragged; the
/// text box applies on Enter or when it loses focus, and Escape reverts it. A drag, with
/// or without pauses, and a typed value are one undo step each: the gesture ends only
/// when no field is held or focused. An error is shown in space kept for it, so nothing
/// moves, and a typed value the core refuses keeps the focus.
#[derive(Debug, Default)]
pub struct DesignPanel {
    /// The fields' state: the text being typed, a typed text that is no number.
    pub fields: FieldEditor,
    /// Lengths and torques carry the structural model (the optimizer's: mass and inertia
    /// from length and torque, Γ̄v = 0.7 Γ̄0). `None` until decided: on for the paper's
    /// designs, off for any other.
    follow_model: Option<bool>,
    /// The payload and tool point section.
    payload: crate::panels::payload::PayloadSection,
}

impl DesignPanel {
    /// Draws the panel for the arm shown (its links, or its joints and links); returns
    /// what the user asked for this frame: a preset, undo, redo or reset, the edited
    /// design when a field changed, [`Edit::EndGesture`] when a gesture is over.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Vec<Edit> {
        let mut edits = Vec::new();
        ui.horizontal_wrapped(|ui| {
            edits.extend(presets_menu(ui));
            if ui
                .add_enabled(session.can_undo(), egui::Button::new("Undo"))
                .on_hover_text("Ctrl+Z")
                .clicked()
            {
                edits.push(Edit::Undo);
            }
            if ui
                .add_enabled(session.can_redo(), egui::Button::new("Redo"))
                .on_hover_text("Ctrl+Shift+Z or Ctrl+Y")
                .clicked()
            {
                edits.push(Edit::Redo);
            }
            if ui
                .add_enabled(
                    session.design() != session.original(),
                    egui::Button::new("Reset to the loaded values"),
                )
                .clicked()
            {
                edits.push(Edit::Reset);
            }
        });
        let error = session.error();
        let mut out = FieldsOutcome::default();
        let mut edited = session.edited().clone();
        self.name_ui(ui, edited.name_mut(), &mut out);
        self.error_line(ui, error);
        let planar = matches!(edited, AnyDesign::Planar(_));
        let refusal = error.map(|e| Refusal {
            path: e.field().clone(),
            message: if planar {
                in_panel_words(e)
            } else {
                e.to_string()
            },
        });
        self.payload.ui(
            &mut self.fields,
            ui,
            session,
            &mut edited,
            refusal.as_ref(),
            &mut out,
        );
        match (&mut edited, session.original()) {
            (AnyDesign::Planar(d), _) => {
                self.planar_ui(ui, session, d, refusal.as_ref(), &mut out);
            }
            (AnyDesign::Chain(d), AnyDesign::Chain(original)) => {
                crate::panels::joints_fields::joints_ui(
                    &mut self.fields,
                    ui,
                    d,
                    original,
                    refusal.as_ref(),
                    &mut out,
                );
            }
            // A chain always opens as one: its original is in the same form.
            (AnyDesign::Chain(_), AnyDesign::Planar(_)) => return edits,
        }
        self.fields.end_frame();
        if let Some(Edit::Preset(name)) = edits.first() {
            self.follow_model = Some(name.starts_with("khatib-burdick-1986"));
        }
        if !edits.is_empty() {
            return edits;
        }
        if out.changed {
            edits.push(Edit::fields(edited));
        } else if !out.held && session.in_gesture() {
            edits.push(Edit::EndGesture);
        }
        edits
    }

    /// One line kept for the error, present or not, so that nothing below it moves. Here
    /// only what no field on screen shows below itself (an error about the whole arm, or a
    /// field in a closed section).
    fn error_line(&self, ui: &mut egui::Ui, error: Option<&opspace::DesignError>) {
        let message = match (&self.fields.not_a_number, error) {
            _ if self.fields.refusal_shown() => String::new(),
            (Some((path, why)), _) => format!("{path}: {why}"),
            (None, Some(e)) => format!("{} (showing the last valid design)", in_panel_words(e)),
            (None, None) => String::new(),
        };
        ui.add(
            egui::Label::new(egui::RichText::new(message).color(crate::draw::palette::ERROR))
                .truncate(),
        );
    }

    /// The fields of a planar design: the structural model, gravity and the task's
    /// weight, the cost weights, each link, and the workspace box.
    fn planar_ui(
        &mut self,
        ui: &mut egui::Ui,
        session: &Session,
        d: &mut opspace::Design,
        refusal: Option<&Refusal>,
        out: &mut FieldsOutcome,
    ) {
        let Some(edited) = session.edited().planar() else {
            return;
        };
        let mut follow = *self
            .follow_model
            .get_or_insert_with(|| edited.name.starts_with("Khatib & Burdick 1986"));
        if ui
            .checkbox(&mut follow, "follow the structural model")
            .on_hover_text(
                "a length, centre of mass or peak torque sets the link's mass and inertia \
                 (fitted model, m = 30 l² + 0.01 Γ̄0) and Γ̄v = 0.7 Γ̄0, as in the optimizer",
            )
            .changed()
        {
            self.follow_model = Some(follow);
        }
        let mut globals = vec![Field {
            path: "gravity".into(),
            label: "gravity (m/s²)".to_owned(),
            value: &mut d.gravity,
            range: 0.0..=20.0,
        }];
        if d.task.orientation {
            globals.push(Field {
                path: "task.angular_weight".into(),
                label: "angular weight w (m)".to_owned(),
                value: &mut d.task.angular_weight,
                range: 0.01..=2.0,
            });
        }
        self.fields.fields_ui(ui, "globals", globals, refusal, out);
        let mut cost = d.cost.unwrap_or_default();
        let mut cost_out = FieldsOutcome::default();
        ui.collapsing("Cost weights (eq. 28)", |ui| {
            let fields = vec![
                Field {
                    path: "cost.alpha_zero".into(),
                    label: "α0 (s²/m)".to_owned(),
                    value: &mut cost.alpha_zero,
                    range: 0.0..=0.05,
                },
                Field {
                    path: "cost.alpha_max_speed".into(),
                    label: "αv (s²/m)".to_owned(),
                    value: &mut cost.alpha_max_speed,
                    range: 0.0..=0.05,
                },
                Field {
                    path: "cost.weight_max_speed".into(),
                    label: "wv".to_owned(),
                    value: &mut cost.weight_max_speed,
                    range: 0.0..=5.0,
                },
            ];
            self.fields
                .fields_ui(ui, "cost", fields, refusal, &mut cost_out);
        });
        if cost_out.changed {
            d.cost = Some(cost);
        }
        out.changed |= cost_out.changed;
        out.held |= cost_out.held;
        let n = d.links.len();
        let mut remove = None;
        for (i, link) in d.links.iter_mut().enumerate() {
            let k = i + 1;
            egui::CollapsingHeader::new(format!("Link {k}"))
                .default_open(i < 2)
                .show(ui, |ui| {
                    let fields = link_fields(link, i);
                    self.fields
                        .fields_ui(ui, &format!("link {k}"), fields, refusal, out);
                    crate::panels::drive::drive_ui(
                        ui,
                        &FieldPath::from("links").index(i).key("actuator"),
                        &mut link.actuator,
                        out,
                        |ui| {
                            if n > 1 && ui.small_button(format!("Remove link {k}")).clicked() {
                                remove = Some(i);
                            }
                        },
                    );
                });
        }
        self.workspace_ui(ui, d, refusal, out);
        // Before the links are added or removed: the model follows a changed field of a
        // link that is still there.
        if follow && out.changed {
            // A link whose length, centre of mass or torque changed follows the model;
            // a mass or inertia typed by hand stays until one of those changes.
            let model = opspace::optimize::Constraints::default();
            let mut derived = d.clone();
            for (link, before) in derived.links.iter_mut().zip(&edited.links) {
                let moved = link.length != before.length
                    || link.com[0] != before.com[0]
                    || link.actuator.peak_torque != before.actuator.peak_torque;
                // The structural model sizes a link's mass from its peak torque, its
                // actuator included: a motor and a gear bring their own mass, which the
                // model would count again.
                if moved && link.actuator.drive.is_none() {
                    model.derive_link(link);
                }
            }
            // Where both are refused the error names the field the user changed (a torque
            // of 1e15), not a mass derived from it.
            if opspace::Arm::try_new(&derived).is_ok() || opspace::Arm::try_new(d).is_ok() {
                *d = derived;
            }
        }
        // The joint box follows the links: a removed link takes its range along, a new
        // one gets a full turn ([−π, π], the default of a design without a box).
        if let Some(i) = remove {
            d.links.remove(i);
            if let Some(ws) = d.workspace.as_mut().filter(|w| w.joint_ranges.len() > i) {
                ws.joint_ranges.remove(i);
            }
            out.changed = true;
        }
        if n < MAX_JOINTS && ui.button("Add link").clicked() {
            d.links.push(next_link(d.links.last()));
            if let Some(ws) = d.workspace.as_mut().filter(|w| !w.joint_ranges.is_empty()) {
                ws.joint_ranges.push([-PI, PI]);
            }
            out.changed = true;
        }
    }

    /// The design's name, edited like a field: applied on Enter or focus loss.
    fn name_ui(&mut self, ui: &mut egui::Ui, design_name: &mut String, out: &mut FieldsOutcome) {
        const KEY: &str = "name";
        let id = ui.make_persistent_id("design name");
        let mut name = match &self.fields.typing {
            Some((p, t)) if p == KEY => t.clone(),
            _ => design_name.clone(),
        };
        let response = ui.add(
            egui::TextEdit::singleline(&mut name)
                .id(id)
                .desired_width(f32::INFINITY)
                .hint_text("design name (the file name of a download)"),
        );
        response.widget_info(|| {
            egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, "design name")
        });
        if response.has_focus() {
            out.held = true;
            self.fields.typing = Some((KEY.into(), name.clone()));
        }
        if response.lost_focus() {
            self.fields.typing = None;
            let escape = ui.input(|i| i.key_pressed(egui::Key::Escape));
            if !escape && name != *design_name {
                *design_name = name;
                out.changed = true;
            }
        }
    }

    /// The workspace box: each joint's range and the two margins of eq. 27's weight.
    fn workspace_ui(
        &mut self,
        ui: &mut egui::Ui,
        d: &mut opspace::Design,
        refusal: Option<&Refusal>,
        out: &mut FieldsOutcome,
    ) {
        let n = d.links.len();
        let mut ws = d.workspace.clone().unwrap_or_default();
        if ws.joint_ranges.is_empty() {
            ws.joint_ranges = vec![[-PI, PI]; n];
        }
        let mut ws_out = FieldsOutcome::default();
        egui::CollapsingHeader::new("Workspace box")
            .id_salt("workspace box")
            .show(ui, |ui| {
                ui.label(
                    "Joint ranges (rad) the maps and averages cover; a new joint gets [−π, π].",
                );
                let opspace::model::planar::WorkspaceSpec {
                    joint_ranges,
                    edge_margin,
                    singularity_margin,
                } = &mut ws;
                let mut fields = Vec::new();
                for (i, [lo, hi]) in joint_ranges.iter_mut().enumerate() {
                    for (end, value, word) in [(0, lo, "min"), (1, hi, "max")] {
                        fields.push(Field {
                            path: FieldPath::from("workspace.joint_ranges")
                                .index(i)
                                .index(end),
                            label: format!("q{} {word} (rad)", i + 1),
                            value,
                            range: -TAU..=TAU,
                        });
                    }
                }
                fields.push(Field {
                    path: "workspace.edge_margin".into(),
                    label: "edge margin δ (rad)".to_owned(),
                    value: edge_margin,
                    range: 0.0..=0.5,
                });
                fields.push(Field {
                    path: "workspace.singularity_margin".into(),
                    label: "singularity margin ι₀".to_owned(),
                    value: singularity_margin,
                    range: 0.0..=1.0,
                });
                self.fields
                    .fields_ui(ui, "workspace", fields, refusal, &mut ws_out);
            });
        if ws_out.changed {
            d.workspace = Some(ws);
        }
        out.changed |= ws_out.changed;
        out.held |= ws_out.held;
    }
}

/// The presets menu: the paper's planar arms, then the robots; the preset picked, as an
/// edit.
pub fn presets_menu(ui: &mut egui::Ui) -> Option<Edit> {
    let mut choice = None;
    ui.menu_button("Presets", |ui| {
        for name in opspace::PRESET_NAMES {
            if ui.button(name).clicked() {
                choice = Some(Edit::Preset(name));
                ui.close();
            }
        }
        ui.separator();
        for name in opspace::model::CHAIN_PRESET_NAMES {
            if ui.button(name).clicked() {
                choice = Some(Edit::Preset(name));
                ui.close();
            }
        }
    });
    choice
}

/// An error in the panel's words: `Link 2 peak torque: …` where the file's path is
/// `links[1].actuator.peak_torque` (kept in brackets, for the file).
fn in_panel_words(e: &opspace::DesignError) -> String {
    let text = e.to_string();
    let Some((i, field)) = e.link_field() else {
        return text;
    };
    let label = [
        ("com[0]", "com x"),
        ("com[1]", "com y"),
        ("actuator.peak_torque", "peak torque"),
        ("actuator.torque_at_max_speed", "torque at max speed"),
        ("actuator.max_speed", "max speed"),
    ]
    .into_iter()
    .find_map(|(path, label)| (field == path).then(|| label.to_owned()))
    .unwrap_or_else(|| field.to_string());
    let path = e.field();
    format!("Link {} {label}: {} [{path}]", i + 1, e.detail())
}

/// The fields of link `i`, with their paths in the design file.
fn link_fields(link: &mut LinkSpec, i: usize) -> Vec<Field<'_>> {
    let a = &mut link.actuator;
    let [com_x, com_y] = &mut link.com;
    let field = |name: &str, label: &str, value, range| Field {
        path: FieldPath::from("links").index(i).key(name),
        label: label.to_owned(),
        value,
        range,
    };
    let mut fields = vec![
        field("length", "length (m)", &mut link.length, 0.05..=2.0),
        field("mass", "mass (kg)", &mut link.mass, 0.1..=50.0),
        field("com[0]", "com x (m)", com_x, -1.0..=2.0),
        field("com[1]", "com y (m)", com_y, -0.5..=0.5),
        field("inertia", "inertia (kg·m²)", &mut link.inertia, 0.0..=5.0),
    ];
    // A drive's torques follow from it (the drive editor below shows them).
    if a.drive.is_none() {
        fields.push(field(
            "actuator.peak_torque",
            "peak torque (N·m)",
            &mut a.peak_torque,
            0.0..=1500.0,
        ));
        fields.push(field(
            "actuator.torque_at_max_speed",
            "torque at max speed (N·m)",
            &mut a.torque_at_max_speed,
            0.0..=1500.0,
        ));
    }
    fields.push(field(
        "actuator.max_speed",
        "max speed (rad/s)",
        &mut a.max_speed,
        0.1..=10.0,
    ));
    fields
}

/// The link "Add link" appends: a smaller copy of the last one (or of the paper's second
/// link).
fn next_link(last: Option<&LinkSpec>) -> LinkSpec {
    let mut l = last.cloned().unwrap_or_else(|| {
        preset("khatib-burdick-1986-initial")
            .and_then(|d| d.links.get(1).cloned())
            .unwrap_or(LinkSpec {
                length: 0.5,
                mass: 9.5,
                com: [0.25, 0.0],
                inertia: 0.664,
                actuator: opspace::model::planar::ActuatorSpec::limits(200.0, 140.0, 2.0),
            })
    });
    l.length *= 0.7;
    l.mass *= 0.5;
    l.com[0] *= 0.7;
    l.inertia *= 0.3;
    l.actuator.peak_torque *= 0.5;
    l.actuator.torque_at_max_speed *= 0.5;
    l
}
