//! What the arm can still do with a payload: r0 and rv (m/s²) over the isotropic force (N)
//! against the payload's mass, at one configuration, and the largest payload that keeps r0
//! at a value the designer gives.

use std::fmt::Write as _;

use opspace::analysis::payload::{LargestPayload, PayloadCurve};

use crate::svg::{esc, legend, num, points, Doc, Frame};

const R0: &str = "#1f77b4";
const RV: &str = "#d62728";
const FORCE: &str = "#2ca02c";

/// The range of `values` with a margin, from 0 when they are all positive.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if hi > lo {
        (lo, hi * 1.05)
    } else {
        (lo, lo + 1.0)
    }
}

/// The curve as SVG: two panels on one mass axis, r0 and rv above (m/s²), the isotropic
/// force below (N); each series a polyline in data units (`id` r0, rv, iso-force) whose
/// `points` are (kg, value) pairs, exactly. With `keep`, the value r0 is to stay at (a
/// dashed line) and the largest payload that keeps it (a vertical line, and its mass in the
/// caption, whose `data-largest-payload` holds it).
#[must_use]
pub fn payload_view(
    curve: &PayloadCurve,
    name: &str,
    configuration: &str,
    keep: Option<(f64, LargestPayload)>,
) -> String {
    let title = format!("{name}: what it can do with a payload, at {configuration}");
    let mut doc = Doc::new(760.0, 660.0, &title);
    doc.text(380.0, 24.0, "middle", &title);
    let masses = &curve.masses;
    let x = (
        masses.first().copied().unwrap_or(0.0),
        masses
            .last()
            .copied()
            .filter(|&m| m > masses.first().copied().unwrap_or(0.0))
            .unwrap_or(1.0),
    );
    let accel = range(
        curve
            .samples
            .iter()
            .flat_map(|s| [s.iso_accel_zero, s.iso_accel_max_speed])
            .chain(keep.map(|(r, _)| r)),
    );
    let force = range(curve.samples.iter().map(|s| s.iso_force));
    let top = Frame {
        left: 90.0,
        top: 50.0,
        width: 480.0,
        height: 230.0,
        x,
        y: accel,
    };
    let bottom = Frame {
        top: 340.0,
        ..Frame { y: force, ..top }
    };
    top.axes(
        &mut doc,
        "payload mass (kg)",
        "isotropic acceleration (m/s²)",
    );
    bottom.axes(&mut doc, "payload mass (kg)", "isotropic force (N)");
    let series = |frame: &Frame, id: &str, colour: &str, value: fn(&opspace::Sample) -> f64| {
        let pts = points(
            masses
                .iter()
                .zip(&curve.samples)
                .map(|(&m, s)| [m, value(s)]),
        );
        format!(
            r#"{}<polyline points="{pts}" fill="none" stroke="{colour}" data-series="{id}"/></g>"#,
            frame.data_group(id, "kg, m/s² or N", 2.0)
        )
    };
    doc.line(series(&top, "r0", R0, |s| s.iso_accel_zero));
    doc.line(series(&top, "rv", RV, |s| s.iso_accel_max_speed));
    doc.line(series(&bottom, "iso-force", FORCE, |s| s.iso_force));
    legend(
        &mut doc,
        590.0,
        70.0,
        &[
            (R0, "r0 (at rest)".to_owned()),
            (RV, "rv (at top speed)".to_owned()),
        ],
    );
    legend(
        &mut doc,
        590.0,
        360.0,
        &[(FORCE, "isotropic force".to_owned())],
    );
    let note = format!(
        "{} masses from {} to {} kg; the payload keeps the design's centre of mass and shape",
        masses.len(),
        x.0,
        x.1
    );
    let mut caption = String::new();
    let mut largest = String::new();
    if let Some((r0, answer)) = keep {
        let y = num(top.sy(r0));
        doc.line(format!(
            r##"<line id="keep-r0" x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="#555" stroke-dasharray="6 4" data-r0="{r0}"/>"##,
            num(top.left),
            num(top.left + top.width)
        ));
        let said = match answer {
            LargestPayload::Mass(m) => {
                largest = format!(r#" data-largest-payload="{m}""#);
                if (x.0..=x.1).contains(&m) {
                    let sx = num(top.sx(m));
                    doc.line(format!(
                        r##"<line id="largest-payload" x1="{sx}" y1="{}" x2="{sx}" y2="{}" stroke="#555" data-largest-payload="{m}"/>"##,
                        num(top.top),
                        num(bottom.top + bottom.height)
                    ));
                }
                format!("the largest payload that keeps r0 ≥ {r0} m/s² is {m:.3} kg")
            }
            LargestPayload::NotEvenNone(bare) => {
                format!("r0 is {bare:.4} m/s² without a payload, below {r0} m/s²")
            }
            LargestPayload::Unbounded => {
                format!("r0 stays ≥ {r0} m/s² up to the largest mass a design may give")
            }
        };
        caption = said;
    }
    doc.line(format!(
        r#"<text x="380" y="622" text-anchor="middle" id="note">{}</text>"#,
        esc(&note)
    ));
    doc.line(format!(
        r#"<text x="380" y="642" text-anchor="middle" id="caption" font-weight="bold"{largest}>{}</text>"#,
        esc(&caption)
    ));
    doc.finish()
}

/// The curve as CSV: mass (kg), r0, rv (m/s²), the isotropic force (N).
#[must_use]
pub fn payload_csv(curve: &PayloadCurve) -> String {
    let mut s = "payload_mass,iso_accel_zero,iso_accel_max_speed,iso_force\n".to_owned();
    for (m, x) in curve.masses.iter().zip(&curve.samples) {
        // Writing to a String cannot fail.
        writeln!(
            s,
            "{m},{},{},{}",
            x.iso_accel_zero, x.iso_accel_max_speed, x.iso_force
        )
        .ok();
    }
    s
}
