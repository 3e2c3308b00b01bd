//! The payload and the tool point of every arm, in the design panel: what the tool holds
//! (its mass, centre of mass and inertia in the tool frame), the tool point (a chain's
//! offset and rotation in its last link, a planar arm's offset and turn in the plane), and
//! what the arm can still do with it: r0 and rv at the current configuration against the
//! payload's mass, and the largest payload that keeps r0 at a value the designer gives.

use egui_plot::{Line, Plot, PlotPoints, VLine};
use opspace::analysis::payload::{largest_payload, payload_curve, LargestPayload, PayloadCurve};
use opspace::model::{AnyDesign, FrameSpec, PayloadSpec};

use crate::panels::fields::{Field, FieldEditor, FieldsOutcome, Refusal};
use crate::session::Session;

/// Masses of the plot.
const POINTS: usize = 41;

/// The section's state: the r0 to keep, and the curve and answer of the design and
/// configuration they were computed for.
#[derive(Debug, Default)]
pub struct PayloadSection {
    /// The r0 the designer asks the payload to keep (m/s²); `None` until given.
    keep_r0: Option<f64>,
    /// (revision, q, keep) → the curve up to its top mass, and the answer.
    cache: Option<(Key, Result<Answer, String>)>,
}

/// The curve and the largest payload (when asked for).
type Answer = (PayloadCurve, Option<LargestPayload>);

#[derive(Debug, Clone, PartialEq)]
struct Key {
    revision: u64,
    q: Vec<f64>,
    keep: Option<u64>,
}

fn field<'a>(
    path: &str,
    label: &str,
    value: &'a mut f64,
    range: std::ops::RangeInclusive<f64>,
) -> Field<'a> {
    Field {
        path: path.into(),
        label: label.to_owned(),
        value,
        range,
    }
}

impl PayloadSection {
    /// The section's fields, edited in `d`, and below them the plot of the design the
    /// session shows (the last valid one).
    pub(crate) fn ui(
        &mut self,
        editor: &mut FieldEditor,
        ui: &mut egui::Ui,
        session: &Session,
        d: &mut AnyDesign,
        refusal: Option<&Refusal>,
        out: &mut FieldsOutcome,
    ) {
        let held = match &*d {
            AnyDesign::Planar(p) => p.payload,
            AnyDesign::Chain(c) => c.payload,
        };
        let planar = matches!(d, AnyDesign::Planar(_));
        let title = match held {
            Some(p) if p.mass > 0.0 => format!("Payload and tool point ({} kg held)", p.mass),
            _ => "Payload and tool point".to_owned(),
        };
        egui::CollapsingHeader::new(title)
            .id_salt("payload")
            .show(ui, |ui| {
                let mut p = held.unwrap_or_default();
                let before = p;
                let mut fields = vec![field(
                    "payload.mass",
                    "payload mass (kg)",
                    &mut p.mass,
                    0.0..=(2.0 * before.mass).max(10.0),
                )];
                let axes = if planar { 2 } else { 3 };
                for (k, v) in p.com.iter_mut().enumerate().take(axes) {
                    fields.push(field(
                        &format!("payload.com[{k}]"),
                        &format!("payload centre of mass {} (m)", ["x", "y", "z"][k]),
                        v,
                        -0.5..=0.5,
                    ));
                }
                let i = &mut p.inertia;
                if planar {
                    fields.push(field(
                        "payload.inertia.izz",
                        "payload inertia izz (kg·m²)",
                        &mut i.izz,
                        0.0..=1.0,
                    ));
                } else {
                    for (name, v) in [
                        ("ixx", &mut i.ixx),
                        ("iyy", &mut i.iyy),
                        ("izz", &mut i.izz),
                        ("ixy", &mut i.ixy),
                        ("ixz", &mut i.ixz),
                        ("iyz", &mut i.iyz),
                    ] {
                        fields.push(field(
                            &format!("payload.inertia.{name}"),
                            &format!("payload inertia {name} (kg·m²)"),
                            v,
                            -1.0..=1.0,
                        ));
                    }
                }
                editor.fields_ui(ui, "payload", fields, refusal, out);
                if p != before {
                    let p = (p != PayloadSpec::default()).then_some(p);
                    match d {
                        AnyDesign::Planar(x) => x.payload = p,
                        AnyDesign::Chain(x) => x.payload = p,
                    }
                }
                // The tool point: a chain's in its tip link's frame; a planar arm's from its
                // last link's end, in the plane (x, y and the turn about z).
                let (mut t, label, xyz, rpy) = match &*d {
                    AnyDesign::Planar(p) => (
                        p.tool.unwrap_or_default(),
                        "tool point from the last link's end, in its frame",
                        &[0, 1][..],
                        &[2][..],
                    ),
                    AnyDesign::Chain(c) => (
                        c.tool,
                        "tool point in the last link's frame",
                        &[0, 1, 2][..],
                        &[0, 1, 2][..],
                    ),
                };
                let before = t;
                ui.label(label);
                let mut fields = Vec::new();
                for (k, v) in t.xyz.iter_mut().enumerate() {
                    if xyz.contains(&k) {
                        fields.push(field(
                            &format!("tool.xyz[{k}]"),
                            &format!("tool point {} (m)", ["x", "y", "z"][k]),
                            v,
                            -0.5..=0.5,
                        ));
                    }
                }
                for (k, v) in t.rpy.iter_mut().enumerate() {
                    if rpy.contains(&k) {
                        fields.push(field(
                            &format!("tool.rpy[{k}]"),
                            &format!("tool {} (rad)", ["roll", "pitch", "yaw"][k]),
                            v,
                            -std::f64::consts::PI..=std::f64::consts::PI,
                        ));
                    }
                }
                editor.fields_ui(ui, "tool", fields, refusal, out);
                if t != before {
                    match d {
                        AnyDesign::Planar(p) => p.tool = (t != FrameSpec::default()).then_some(t),
                        AnyDesign::Chain(c) => c.tool = t,
                    }
                }
                self.plot_ui(ui, session);
            });
    }

    /// The curve of the design shown at its configuration, and the largest payload.
    fn plot_ui(&mut self, ui: &mut egui::Ui, session: &Session) {
        ui.horizontal(|ui| {
            let mut on = self.keep_r0.is_some();
            ui.checkbox(&mut on, "largest payload that keeps r0 ≥");
            let mut v = self.keep_r0.unwrap_or(5.0);
            ui.add_enabled(
                on,
                egui::DragValue::new(&mut v)
                    .range(0.0..=1e4)
                    .speed(0.1)
                    .suffix(" m/s²"),
            );
            self.keep_r0 = on.then_some(v);
        });
        let key = Key {
            revision: session.revision(),
            q: session.q().to_vec(),
            keep: self.keep_r0.map(f64::to_bits),
        };
        if self.cache.as_ref().is_none_or(|(k, _)| *k != key) {
            let result = compute(session.design(), session.q(), self.keep_r0);
            self.cache = Some((key, result));
        }
        let Some((_, result)) = &self.cache else {
            return;
        };
        let (curve, answer) = match result {
            Ok(x) => x,
            Err(e) => {
                ui.colored_label(crate::draw::palette::ERROR, e);
                return;
            }
        };
        match answer {
            Some(LargestPayload::Mass(m)) => {
                ui.label(format!("largest payload: {m:.3} kg"));
            }
            Some(LargestPayload::NotEvenNone(r)) => {
                ui.label(format!("r0 is {r:.3} m/s² without a payload"));
            }
            Some(LargestPayload::Unbounded) => {
                ui.label("r0 stays above it for any payload a design may give");
            }
            None => {}
        }
        let series = |f: fn(&opspace::Sample) -> f64| -> PlotPoints<'static> {
            curve
                .masses
                .iter()
                .zip(&curve.samples)
                .map(|(&m, s)| [m, f(s)])
                .collect()
        };
        Plot::new("payload curve")
            .height(150.0)
            .x_axis_label("payload (kg)")
            .y_axis_label("m/s²")
            .legend(egui_plot::Legend::default())
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .show(ui, |plot| {
                use crate::draw::palette;
                plot.line(Line::new("r0", series(|s| s.iso_accel_zero)).color(palette::ZERO));
                plot.line(
                    Line::new("rv", series(|s| s.iso_accel_max_speed)).color(palette::MAX_SPEED),
                );
                if let Some(LargestPayload::Mass(m)) = answer {
                    plot.vline(VLine::new("largest payload", *m).color(palette::TOUCH));
                }
            });
        ui.weak("at the current configuration; the payload keeps its centre of mass and shape");
    }
}

/// The curve from 0 to twice the largest payload (or twice the held one, at least 10 kg),
/// and the largest payload when `keep` is given.
fn compute(design: &AnyDesign, q: &[f64], keep: Option<f64>) -> Result<Answer, String> {
    let answer = keep
        .map(|r| largest_payload(design, q, r))
        .transpose()
        .map_err(|e| e.to_string())?;
    let held = match design {
        AnyDesign::Planar(p) => p.payload.map_or(0.0, |p| p.mass),
        AnyDesign::Chain(c) => c.payload.map_or(0.0, |p| p.mass),
    };
    let largest = match answer {
        Some(LargestPayload::Mass(m)) => m,
        _ => 0.0,
    };
    let top = (2.0 * held.max(largest)).max(10.0);
    let masses: Vec<f64> = (0..POINTS)
        .map(|k| top * k as f64 / (POINTS - 1) as f64)
        .collect();
    let curve = payload_curve(design, q, &masses).map_err(|e| e.to_string())?;
    Ok((curve, answer))
}
