//! The pieces every figure is built of: the document, a plotting frame with ticked axes
//! and units, a legend and a colour bar.

use std::fmt::Write as _;

/// An SVG document being written, a line at a time.
pub(crate) struct Doc {
    text: String,
}

impl Doc {
    /// A `width` × `height` document (user units: pixels at 100 %) on white, titled.
    pub(crate) fn new(width: f64, height: f64, title: &str) -> Self {
        let mut d = Self {
            text: String::new(),
        };
        d.line(format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
        ));
        d.line(format!("<title>{}</title>", esc(title)));
        d.line(r#"<rect width="100%" height="100%" fill="white"/>"#);
        d
    }

    /// Appends one line.
    pub(crate) fn line(&mut self, line: impl AsRef<str>) {
        self.text.push_str(line.as_ref());
        self.text.push('\n');
    }

    /// Text at (x, y), `anchor` start, middle or end.
    pub(crate) fn text(&mut self, x: f64, y: f64, anchor: &str, text: &str) {
        self.line(format!(
            r#"<text x="{}" y="{}" text-anchor="{anchor}">{}</text>"#,
            num(x),
            num(y),
            esc(text)
        ));
    }

    /// `text` centred at (x, y), turned to read upwards: an axis or colour bar label.
    pub(crate) fn upright_text(&mut self, x: f64, y: f64, text: &str) {
        self.line(format!(
            r#"<text x="{}" y="{}" text-anchor="middle" transform="rotate(-90 {} {})">{}</text>"#,
            num(x),
            num(y),
            num(x),
            num(y),
            esc(text)
        ));
    }

    /// The finished document.
    pub(crate) fn finish(mut self) -> String {
        self.line("</svg>");
        self.text
    }
}

/// Text escaped for XML.
pub(crate) fn esc(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A pixel coordinate, short.
pub(crate) fn num(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// Data points as an SVG `points` list, exactly (the values round-trip).
pub(crate) fn points(vertices: impl IntoIterator<Item = [f64; 2]>) -> String {
    let mut s = String::new();
    for (i, v) in vertices.into_iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        // Writing to a String cannot fail.
        write!(s, "{},{}", v[0], v[1]).ok();
    }
    s
}

/// A tick step of about a fifth of `span`: 1, 2 or 5 times a power of ten.
pub(crate) fn tick_step(span: f64) -> f64 {
    let raw = (span / 5.0).max(1e-300);
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

/// A tick's label: up to three significant decimals, no trailing zeros.
pub(crate) fn fmt_tick(t: f64, step: f64) -> String {
    let t = if t.abs() < 1e-9 * step { 0.0 } else { t };
    let decimals = (-step.log10().floor()).clamp(0.0, 6.0) as usize;
    format!("{t:.decimals$}")
}

/// A rectangle of the page with data ranges on its axes: x right, y up.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    /// Left, top, width, height (pixels).
    pub(crate) left: f64,
    pub(crate) top: f64,
    pub(crate) width: f64,
    pub(crate) height: f64,
    /// The data ranges along x and y.
    pub(crate) x: (f64, f64),
    pub(crate) y: (f64, f64),
}

impl Frame {
    /// A square frame centred on the data origin, ±`half` on both axes.
    pub(crate) fn centred(left: f64, top: f64, side: f64, half: f64) -> Self {
        Self {
            left,
            top,
            width: side,
            height: side,
            x: (-half, half),
            y: (-half, half),
        }
    }

    /// The page x of data x.
    pub(crate) fn sx(&self, x: f64) -> f64 {
        self.left + (x - self.x.0) / (self.x.1 - self.x.0) * self.width
    }

    /// The page y of data y.
    pub(crate) fn sy(&self, y: f64) -> f64 {
        self.top + self.height - (y - self.y.0) / (self.y.1 - self.y.0) * self.height
    }

    /// Pixels per data unit along x.
    pub(crate) fn kx(&self) -> f64 {
        self.width / (self.x.1 - self.x.0)
    }

    /// The opening of a group whose contents are in data units (y up), with `id`, and a
    /// stroke width of `stroke` pixels; close it with `</g>`.
    pub(crate) fn data_group(&self, id: &str, units: &str, stroke: f64) -> String {
        let kx = self.kx();
        let ky = self.height / (self.y.1 - self.y.0);
        format!(
            r#"<g id="{id}" transform="translate({} {}) scale({kx} {})" data-units="{units}" stroke-width="{}">"#,
            self.sx(0.0),
            self.sy(0.0),
            -ky,
            stroke / kx
        )
    }

    /// The frame's box, ticks and tick labels, and the axes' labels (with units).
    pub(crate) fn axes(&self, doc: &mut Doc, x_label: &str, y_label: &str) {
        doc.line(r##"<g class="axes" stroke="#888" stroke-width="1">"##);
        doc.line(format!(
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none"/>"#,
            num(self.left),
            num(self.top),
            num(self.width),
            num(self.height)
        ));
        let bottom = self.top + self.height;
        let sx = tick_step(self.x.1 - self.x.0);
        let mut t = (self.x.0 / sx).ceil() * sx;
        while t <= self.x.1 + 1e-9 * sx {
            let x = num(self.sx(t));
            doc.line(format!(
                r#"<line x1="{x}" y1="{}" x2="{x}" y2="{}"/><text x="{x}" y="{}" text-anchor="middle" stroke="none" fill="black">{}</text>"#,
                num(bottom),
                num(bottom + 5.0),
                num(bottom + 18.0),
                fmt_tick(t, sx)
            ));
            t += sx;
        }
        let sy = tick_step(self.y.1 - self.y.0);
        let mut t = (self.y.0 / sy).ceil() * sy;
        while t <= self.y.1 + 1e-9 * sy {
            let y = num(self.sy(t));
            doc.line(format!(
                r#"<line x1="{}" y1="{y}" x2="{}" y2="{y}"/><text x="{}" y="{}" text-anchor="end" stroke="none" fill="black">{}</text>"#,
                num(self.left - 5.0),
                num(self.left),
                num(self.left - 8.0),
                num(self.sy(t) + 4.0),
                fmt_tick(t, sy)
            ));
            t += sy;
        }
        doc.line("</g>");
        doc.text(
            self.left + self.width / 2.0,
            bottom + 36.0,
            "middle",
            x_label,
        );
        doc.upright_text(self.left - 44.0, self.top + self.height / 2.0, y_label);
    }
}

/// A legend: a swatch and a line of text each, from (x, y) down. A colour `dashed C`
/// (such as [`crate::planar::DASHED_ZERO`]) is a dashed circle outline, for a curve drawn
/// dashed; an empty one no swatch; a plain one a filled square.
pub(crate) fn legend<C: AsRef<str>>(doc: &mut Doc, x: f64, y: f64, entries: &[(C, String)]) {
    doc.line(r#"<g id="legend">"#);
    for (i, (colour, text)) in entries.iter().enumerate() {
        let y = y + 16.0 * i as f64;
        let swatch = match colour.as_ref().strip_prefix("dashed ") {
            _ if colour.as_ref().is_empty() => String::new(),
            Some(c) => format!(
                r#"<circle cx="{}" cy="{}" r="4.5" fill="none" stroke="{c}" stroke-width="1.5" stroke-dasharray="2.5 1.5"/>"#,
                num(x + 5.0),
                num(y - 4.0)
            ),
            None => format!(
                r#"<rect x="{}" y="{}" width="10" height="10" fill="{}"/>"#,
                num(x),
                num(y - 9.0),
                colour.as_ref()
            ),
        };
        doc.line(format!(
            r#"{swatch}<text x="{}" y="{}">{}</text>"#,
            num(x + 16.0),
            num(y),
            esc(text)
        ));
    }
    doc.line("</g>");
}

/// `[r, g, b]` as `#rrggbb`.
pub(crate) fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// A vertical colour bar at (left, top), `height` tall, for values `lo`..`hi` (their
/// logarithms when `log`), labelled `label`.
pub(crate) fn colour_bar(
    doc: &mut Doc,
    (left, top, height): (f64, f64, f64),
    (lo, hi): (f64, f64),
    log: bool,
    label: &str,
) {
    const STEPS: usize = 64;
    doc.line(format!(
        r#"<g id="colour-bar" data-min="{lo}" data-max="{hi}" data-log="{log}">"#
    ));
    let h = height / STEPS as f64;
    for k in 0..STEPS {
        let t = (k as f64 + 0.5) / STEPS as f64;
        doc.line(format!(
            r#"<rect x="{}" y="{}" width="14" height="{}" fill="{}"/>"#,
            num(left),
            num(top + height - (k + 1) as f64 * h),
            num(h + 0.3),
            hex(crate::colormap(t))
        ));
    }
    let value = |t: f64| {
        let v = lo + t * (hi - lo);
        if log {
            v.exp()
        } else {
            v
        }
    };
    for k in 0..=4 {
        let t = f64::from(k) / 4.0;
        let v = value(t);
        doc.text(
            left + 18.0,
            top + height - t * height + 4.0,
            "start",
            &format_value(v),
        );
    }
    doc.line("</g>");
    doc.upright_text(left + 84.0, top + height / 2.0, label);
}

/// A value as a label: four significant figures.
pub(crate) fn format_value(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.3e}");
    }
    let decimals = (3.0 - a.log10().floor()).clamp(0.0, 6.0) as usize;
    format!("{v:.decimals$}")
}
