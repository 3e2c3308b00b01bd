//! The numeric fields of a design panel, for every arm: a label with its unit, a slider,
//! a text box and a marker. The slider applies while it is dragged; the text box applies
//! on Enter or when it loses focus, and Escape reverts it. A field the core refuses (or a
//! typed text that is no number) is marked, and its message is written below it, whole.

use opspace::error::FieldPath;

use crate::draw::palette::ERROR as ERROR_COLOUR;

/// One numeric field of a design: its path in the design file (as the core's errors name
/// it), its label and unit, the value and the slider's range (a typed value may leave it:
/// the core decides).
pub(crate) struct Field<'a> {
    pub(crate) path: FieldPath,
    pub(crate) label: String,
    pub(crate) value: &'a mut f64,
    pub(crate) range: std::ops::RangeInclusive<f64>,
}

/// What the fields did this frame.
#[derive(Default)]
pub(crate) struct FieldsOutcome {
    pub(crate) changed: bool,
    /// A slider is held or a text box has focus: the gesture goes on.
    pub(crate) held: bool,
}

/// The field the core refused, as its error names it, and the message in the panel's
/// words.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Refusal {
    pub(crate) path: FieldPath,
    pub(crate) message: String,
}

/// Whether an error's path names the field at `path`: the field itself
/// (`links[0].mass`), a group it is in (`workspace.joint_ranges[0]` for either end), or a
/// part of it (`….origin.xyz[2]` for a joint's length scale, `….origin`).
fn names(error: &FieldPath, path: &FieldPath) -> bool {
    path.starts_with(error) || error.starts_with(path)
}

/// The state of a panel's fields: only the text of the one being typed into, and a typed
/// text that is no number.
#[derive(Debug, Default)]
pub struct FieldEditor {
    /// The field whose text box has focus (its path, `links[0].length`) and its text.
    pub(crate) typing: Option<(FieldPath, String)>,
    /// The field whose typed value was just applied: if the core refuses it, the focus
    /// goes back to it.
    committed: Option<FieldPath>,
    /// A typed text that is not a number: the field and what is wrong.
    pub(crate) not_a_number: Option<(FieldPath, String)>,
    /// The centre of the gravity field's slider (points), for the smoke and browser tests.
    pub gravity_slider: Option<egui::Pos2>,
    /// A refusal was written below its field this frame / the last frame.
    shown: [bool; 2],
}

impl FieldEditor {
    /// Whether the last frame wrote the refusal below its field (else the panel says it
    /// where it says what belongs to no field).
    #[must_use]
    pub(crate) fn refusal_shown(&self) -> bool {
        self.shown[1]
    }

    /// Ends a frame of the panel's fields.
    pub(crate) fn end_frame(&mut self) {
        self.shown = [false, self.shown[0]];
    }

    /// A grid of fields: label, slider, text box, and a marker kept for an error; below
    /// a refused field (the one `refusal` names, or a typed text that is no number) its
    /// message, wrapped, before the grid goes on.
    pub(crate) fn fields_ui(
        &mut self,
        ui: &mut egui::Ui,
        grid: &str,
        mut fields: Vec<Field<'_>>,
        refusal: Option<&Refusal>,
        out: &mut FieldsOutcome,
    ) {
        let error_path = refusal.map(|r| &r.path);
        let message = |path: &FieldPath| match (&self.not_a_number, refusal) {
            (Some((p, why)), _) if p == path => Some(why.clone()),
            (_, Some(r)) if names(&r.path, path) => Some(r.message.clone()),
            _ => None,
        };
        let at = fields.iter().position(|f| message(&f.path).is_some());
        let message = at.and_then(|k| message(&fields[k].path));
        let rest = at.map_or_else(Vec::new, |k| fields.split_off(k + 1));
        for (part, fields) in [fields, rest].into_iter().enumerate() {
            if fields.is_empty() {
                continue;
            }
            // Grids of one prefix (a joint's and its link's) differ by their first field.
            let id = (grid, part, fields.first().map(|f| f.path.clone()));
            egui::Grid::new(id).num_columns(4).show(ui, |ui| {
                ui.spacing_mut().slider_width = 90.0;
                for field in fields {
                    self.field_ui(ui, grid, field, error_path, out);
                    ui.end_row();
                }
            });
            if part == 0 {
                if let Some(m) = &message {
                    self.shown[0] = true;
                    ui.add(
                        egui::Label::new(egui::RichText::new(format!("! {m}")).color(ERROR_COLOUR))
                            .wrap(),
                    );
                }
            }
        }
    }

    /// One field's row: label, slider, text box, marker.
    fn field_ui(
        &mut self,
        ui: &mut egui::Ui,
        prefix: &str,
        field: Field<'_>,
        error_path: Option<&FieldPath>,
        out: &mut FieldsOutcome,
    ) {
        let Field {
            path,
            label,
            value,
            range,
        } = field;
        // The accessible name says which link or joint: `link 2 peak torque (N·m)`.
        let name = if prefix.starts_with("link") || prefix.starts_with("joint") {
            format!("{prefix} {label}")
        } else {
            label.clone()
        };
        let named = |e: &FieldPath| names(e, &path);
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
        if self.committed.as_ref() == Some(&path) {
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
            .on_hover_text("this field is refused: the message is below it");
        } else {
            ui.allocate_exact_size(size, egui::Sense::hover());
        }
    }
}

/// A value as its text box shows it: the shortest text that reads back exactly.
pub(crate) fn format_value(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-4..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A typed value: a finite number, with a comma accepted as the decimal point.
pub(crate) fn parse_value(text: &str) -> Option<f64> {
    text.trim()
        .replace(',', ".")
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_error_names_its_field_or_the_group_it_is_in() {
        let p = FieldPath::from;
        let joint = || FieldPath::from("joints").named_index(1, "elbow");
        assert!(names(&p("links[0].mass"), &p("links[0].mass")));
        assert!(!names(&p("links[0].mass"), &p("links[0].mass_x")));
        assert!(names(
            &p("workspace.joint_ranges[0]"),
            &p("workspace.joint_ranges[0][1]")
        ));
        assert!(names(&p("joints"), &joint().key("armature")));
        assert!(!names(&joint().key("origin"), &joint().key("armature")));
        assert!(names(&joint().key("origin.xyz[2]"), &joint().key("origin")));
        // The name in brackets is for the reader: an error without it names the field.
        assert!(names(&p("joints[1].armature"), &joint().key("armature")));
    }
}
