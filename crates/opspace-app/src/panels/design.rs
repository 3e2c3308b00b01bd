//! The design panel: presets, undo/redo and every field of the design.

use std::f64::consts::{PI, TAU};

use egui::Color32;
use opspace::design::{LinkSpec, MAX_JOINTS};
use opspace::preset;

use crate::panels::robot::PresetChoice;

use crate::session::{Edit, Session};

/// The colour of an error and of the field it is about.
pub(crate) const ERROR_COLOUR: Color32 = Color32::from_rgb(220, 60, 60);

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
    /// The field whose text box has focus (its path, `links[0].length`) and its text.
    typing: Option<(String, String)>,
    /// The field whose typed value was just applied: if the core refuses it, the focus
    /// goes back to it.
    committed: Option<String>,
    /// A typed text that is not a number: the field and what is wrong.
    not_a_number: Option<(String, String)>,
    /// Lengths and torques carry the structural model (the optimizer's: mass and inertia
    /// from length and torque, Γ̄v = 0.7 Γ̄0). `None` until decided: on for the paper's
    /// designs, off for any other.
    follow_model: Option<bool>,
    /// The centre of the gravity slider (points), for the smoke and browser tests.
    pub gravity_slider: Option<egui::Pos2>,
    /// A spatial robot picked from the presets menu (the app opens it).
    pub robot: Option<&'static str>,
}

/// One numeric field of the design: its path in the file, its label and unit, the value
/// and the slider's range (a typed value may leave it: the core decides).
struct Field<'a> {
    path: String,
    label: String,
    value: &'a mut f64,
    range: std::ops::RangeInclusive<f64>,
}

/// What the fields did this frame.
#[derive(Default)]
struct FieldsOutcome {
    changed: bool,
    /// A slider is held or a text box has focus: the gesture goes on.
    held: bool,
}

impl DesignPanel {
    /// Draws the panel; returns what the user asked for this frame: a preset, undo or
    /// redo, the edited design when a field changed, [`Edit::EndGesture`] when a gesture
    /// is over, and nothing otherwise.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        let mut action = None;
        ui.horizontal(|ui| {
            match crate::panels::robot::presets_menu(ui) {
                Some(PresetChoice::Planar(name)) => action = Some(Edit::Preset(name)),
                Some(PresetChoice::Robot(name)) => self.robot = Some(name),
                None => {}
            }
            if ui
                .add_enabled(session.can_undo(), egui::Button::new("Undo"))
                .on_hover_text("Ctrl+Z")
                .clicked()
            {
                action = Some(Edit::Undo);
            }
            if ui
                .add_enabled(session.can_redo(), egui::Button::new("Redo"))
                .on_hover_text("Ctrl+Shift+Z or Ctrl+Y")
                .clicked()
            {
                action = Some(Edit::Redo);
            }
        });
        let mut d = session.edited().clone();
        let mut out = FieldsOutcome::default();
        self.name_ui(ui, &mut d, &mut out);
        let error = session.error();
        // One line kept for the error, present or not, so that nothing below it moves.
        let message = match (&self.not_a_number, error) {
            (Some((path, why)), _) => format!("{path}: {why}"),
            (None, Some(e)) => format!("{} (showing the last valid design)", in_panel_words(e)),
            (None, None) => String::new(),
        };
        ui.add(egui::Label::new(egui::RichText::new(message).color(ERROR_COLOUR)).truncate());
        let error_path = error.map(|e| e.field().split(' ').next().unwrap_or("").to_owned());
        let mut follow = *self
            .follow_model
            .get_or_insert_with(|| session.design().name.starts_with("Khatib & Burdick 1986"));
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
            path: "gravity".to_owned(),
            label: "gravity (m/s²)".to_owned(),
            value: &mut d.gravity,
            range: 0.0..=20.0,
        }];
        if d.task.orientation {
            globals.push(Field {
                path: "task.angular_weight".to_owned(),
                label: "angular weight w (m)".to_owned(),
                value: &mut d.task.angular_weight,
                range: 0.01..=2.0,
            });
        }
        self.fields_ui(ui, "globals", globals, error_path.as_deref(), &mut out);
        let mut cost = d.cost.unwrap_or_default();
        let mut cost_out = FieldsOutcome::default();
        ui.collapsing("Cost weights (eq. 28)", |ui| {
            let fields = vec![
                Field {
                    path: "cost.alpha_zero".to_owned(),
                    label: "α0 (s²/m)".to_owned(),
                    value: &mut cost.alpha_zero,
                    range: 0.0..=0.05,
                },
                Field {
                    path: "cost.alpha_max_speed".to_owned(),
                    label: "αv (s²/m)".to_owned(),
                    value: &mut cost.alpha_max_speed,
                    range: 0.0..=0.05,
                },
                Field {
                    path: "cost.weight_max_speed".to_owned(),
                    label: "wv".to_owned(),
                    value: &mut cost.weight_max_speed,
                    range: 0.0..=5.0,
                },
            ];
            self.fields_ui(ui, "cost", fields, error_path.as_deref(), &mut cost_out);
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
                    self.fields_ui(
                        ui,
                        &format!("link {k}"),
                        fields,
                        error_path.as_deref(),
                        &mut out,
                    );
                    if n > 1 && ui.small_button(format!("Remove link {k}")).clicked() {
                        remove = Some(i);
                    }
                });
        }
        self.workspace_ui(ui, &mut d, error_path.as_deref(), &mut out);
        // Before the links are added or removed: the model follows a changed field of a
        // link that is still there.
        if follow && out.changed {
            // A link whose length, centre of mass or torque changed follows the model;
            // a mass or inertia typed by hand stays until one of those changes.
            let model = opspace::optimize::Constraints::default();
            let mut derived = d.clone();
            for (link, before) in derived.links.iter_mut().zip(&session.edited().links) {
                let moved = link.length != before.length
                    || link.com[0] != before.com[0]
                    || link.actuator.peak_torque != before.actuator.peak_torque;
                if moved {
                    model.derive_link(link);
                }
            }
            // Where both are refused the error names the field the user changed (a torque
            // of 1e15), not a mass derived from it.
            if opspace::Arm::try_new(&derived).is_ok() || opspace::Arm::try_new(&d).is_ok() {
                d = derived;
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
        match action {
            Some(a) => {
                if let Edit::Preset(name) = a {
                    self.follow_model = Some(name.starts_with("khatib-burdick-1986"));
                }
                Some(a)
            }
            None if out.changed => Some(Edit::Fields(d)),
            None if out.held => None,
            None => session.in_gesture().then_some(Edit::EndGesture),
        }
    }

    /// The design's name, edited like a field: applied on Enter or focus loss.
    fn name_ui(&mut self, ui: &mut egui::Ui, d: &mut opspace::Design, out: &mut FieldsOutcome) {
        const KEY: &str = "name";
        let id = ui.make_persistent_id("design name");
        let mut name = match &self.typing {
            Some((p, t)) if p == KEY => t.clone(),
            _ => d.name.clone(),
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
            self.typing = Some((KEY.to_owned(), name.clone()));
        }
        if response.lost_focus() {
            self.typing = None;
            let escape = ui.input(|i| i.key_pressed(egui::Key::Escape));
            if !escape && name != d.name {
                d.name = name;
                out.changed = true;
            }
        }
    }

    /// The workspace box: each joint's range and the two margins of eq. 27's weight.
    fn workspace_ui(
        &mut self,
        ui: &mut egui::Ui,
        d: &mut opspace::Design,
        error_path: Option<&str>,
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
                let opspace::design::WorkspaceSpec {
                    joint_ranges,
                    edge_margin,
                    singularity_margin,
                } = &mut ws;
                let mut fields = Vec::new();
                for (i, [lo, hi]) in joint_ranges.iter_mut().enumerate() {
                    for (end, value, word) in [(0, lo, "min"), (1, hi, "max")] {
                        fields.push(Field {
                            path: format!("workspace.joint_ranges[{i}][{end}]"),
                            label: format!("q{} {word} (rad)", i + 1),
                            value,
                            range: -TAU..=TAU,
                        });
                    }
                }
                fields.push(Field {
                    path: "workspace.edge_margin".to_owned(),
                    label: "edge margin δ (rad)".to_owned(),
                    value: edge_margin,
                    range: 0.0..=0.5,
                });
                fields.push(Field {
                    path: "workspace.singularity_margin".to_owned(),
                    label: "singularity margin ι₀".to_owned(),
                    value: singularity_margin,
                    range: 0.0..=1.0,
                });
                self.fields_ui(ui, "workspace", fields, error_path, &mut ws_out);
            });
        if ws_out.changed {
            d.workspace = Some(ws);
        }
        out.changed |= ws_out.changed;
        out.held |= ws_out.held;
    }

    /// A grid of fields: label, slider, text box, and a marker kept for an error.
    /// `error_path` is the path the session's error names.
    fn fields_ui(
        &mut self,
        ui: &mut egui::Ui,
        grid: &str,
        fields: Vec<Field<'_>>,
        error_path: Option<&str>,
        out: &mut FieldsOutcome,
    ) {
        egui::Grid::new(grid).num_columns(4).show(ui, |ui| {
            ui.spacing_mut().slider_width = 90.0;
            for field in fields {
                self.field_ui(ui, grid, field, error_path, out);
                ui.end_row();
            }
        });
    }

    fn field_ui(
        &mut self,
        ui: &mut egui::Ui,
        prefix: &str,
        field: Field<'_>,
        error_path: Option<&str>,
        out: &mut FieldsOutcome,
    ) {
        let Field {
            path,
            label,
            value,
            range,
        } = field;
        // The accessible name says which link: `link 2 peak torque (N·m)`.
        let name = if prefix.starts_with("link") {
            format!("{prefix} {label}")
        } else {
            label.clone()
        };
        // An error names a field (`links[0].mass`) or a pair (`workspace.joint_ranges[0]`).
        let named = |e: &str| path == e || path.strip_prefix(e).is_some_and(|r| r.starts_with('['));
        let refused = error_path.is_some_and(named)
            || self.not_a_number.as_ref().is_some_and(|(p, _)| *p == path);
        let text = if refused {
            egui::RichText::new(&label).color(ERROR_COLOUR)
        } else {
            egui::RichText::new(&label)
        };
        ui.label(text);
        let slider = ui.add(
            egui::Slider::new(value, range)
                .show_value(false)
                .clamping(egui::SliderClamping::Never),
        );
        let v = *value;
        slider.widget_info(|| egui::WidgetInfo::slider(true, v, &name));
        if path == "gravity" {
            self.gravity_slider = Some(slider.rect.center());
        }
        out.changed |= slider.changed();
        out.held |= slider.is_pointer_button_down_on() || slider.dragged();
        // The text box: the typed text while it has focus, the value otherwise.
        let id = ui.make_persistent_id(("field", &path));
        let mut buffer = match &self.typing {
            Some((p, t)) if *p == path => t.clone(),
            _ => format_value(*value),
        };
        let before = buffer.clone();
        // A fixed size: typing a long number scrolls inside the box, it never widens it.
        let response = ui.add_sized(
            [76.0, ui.spacing().interact_size.y],
            egui::TextEdit::singleline(&mut buffer)
                .id(id)
                .clip_text(true),
        );
        response.widget_info(|| {
            egui::WidgetInfo::labeled(egui::accesskit::Role::TextInput, true, &name)
        });
        if response.gained_focus() {
            // Select the whole value, so that typing replaces it (as a spin box does).
            let mut state = egui::TextEdit::load_state(ui.ctx(), id).unwrap_or_default();
            state
                .cursor
                .set_char_range(Some(egui::text::CCursorRange::select_all_str(&buffer)));
            state.store(ui.ctx(), response.id);
        }
        if self.committed.as_deref() == Some(path.as_str()) {
            // Last frame's typed value: refused by the core, the field keeps the focus.
            if error_path.is_some_and(named) {
                response.request_focus();
            }
            self.committed = None;
        }
        if response.has_focus() {
            out.held = true;
            if buffer != before || self.typing.as_ref().is_none_or(|(p, _)| *p != path) {
                self.typing = Some((path.clone(), buffer.clone()));
            }
        }
        if response.lost_focus() {
            let (escape, enter) = ui.input(|i| {
                (
                    i.key_pressed(egui::Key::Escape),
                    i.key_pressed(egui::Key::Enter),
                )
            });
            self.typing = None;
            if escape {
                if self.not_a_number.as_ref().is_some_and(|(p, _)| *p == path) {
                    self.not_a_number = None;
                }
            } else {
                match parse_value(&buffer) {
                    Some(x) => {
                        self.not_a_number = None;
                        if x.to_bits() != value.to_bits() {
                            *value = x;
                            out.changed = true;
                            // Enter keeps the field if the core refuses the value; a click
                            // elsewhere goes where it was meant to.
                            self.committed = enter.then(|| path.clone());
                        }
                    }
                    None => {
                        self.not_a_number =
                            Some((path.clone(), format!("{:?} is not a number", buffer.trim())));
                        if enter {
                            self.typing = Some((path.clone(), buffer));
                            response.request_focus();
                            out.held = true;
                        }
                    }
                }
            }
        }
        // The marker's place is kept whether or not there is an error (empty space costs
        // no text layout).
        let size = egui::vec2(14.0, ui.spacing().interact_size.y);
        if refused {
            ui.add_sized(
                size,
                egui::Label::new(egui::RichText::new("!").color(ERROR_COLOUR)),
            )
            .on_hover_text("this field is refused: the message is above the fields");
        } else {
            ui.allocate_exact_size(size, egui::Sense::hover());
        }
    }
}

/// An error in the panel's words: `Link 2 peak torque: …` where the file's path is
/// `links[1].actuator.peak_torque` (kept in brackets, for the file).
fn in_panel_words(e: &opspace::DesignError) -> String {
    let text = e.to_string();
    let Some((i, field)) = e.link_field() else {
        return text;
    };
    let label = match field {
        "com[0]" => "com x",
        "com[1]" => "com y",
        "actuator.peak_torque" => "peak torque",
        "actuator.torque_at_max_speed" => "torque at max speed",
        "actuator.max_speed" => "max speed",
        other => other,
    };
    let path = e.field();
    let rest = text.strip_prefix(path).unwrap_or(&text);
    format!("Link {} {label}{rest} [{path}]", i + 1)
}

/// A value as its text box shows it: the shortest text that reads back exactly.
fn format_value(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-4..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A typed value: a finite number, with a comma accepted as the decimal point.
fn parse_value(text: &str) -> Option<f64> {
    text.trim()
        .replace(',', ".")
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
}

/// The fields of link `i`, with their paths in the design file.
fn link_fields(link: &mut LinkSpec, i: usize) -> Vec<Field<'_>> {
    let a = &mut link.actuator;
    let [com_x, com_y] = &mut link.com;
    let field = |name: &str, label: &str, value, range| Field {
        path: format!("links[{i}].{name}"),
        label: label.to_owned(),
        value,
        range,
    };
    vec![
        field("length", "length (m)", &mut link.length, 0.05..=2.0),
        field("mass", "mass (kg)", &mut link.mass, 0.1..=50.0),
        field("com[0]", "com x (m)", com_x, -1.0..=2.0),
        field("com[1]", "com y (m)", com_y, -0.5..=0.5),
        field("inertia", "inertia (kg·m²)", &mut link.inertia, 0.0..=5.0),
        field(
            "actuator.peak_torque",
            "peak torque (N·m)",
            &mut a.peak_torque,
            0.0..=1500.0,
        ),
        field(
            "actuator.torque_at_max_speed",
            "torque at max speed (N·m)",
            &mut a.torque_at_max_speed,
            0.0..=1500.0,
        ),
        field(
            "actuator.max_speed",
            "max speed (rad/s)",
            &mut a.max_speed,
            0.1..=10.0,
        ),
    ]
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
                actuator: opspace::design::ActuatorSpec {
                    peak_torque: 200.0,
                    torque_at_max_speed: 140.0,
                    max_speed: 2.0,
                },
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
