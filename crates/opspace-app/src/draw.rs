//! Drawing helpers: the colour ramp, closed outlines, circles, hulls, number formats.

use egui::{Color32, Stroke};
use egui_plot::{Line, PlotPoints, Points, Polygon};

/// A perceptual blue–green–yellow colour ramp for t in [0, 1] (the figures' own, so that
/// an exported heatmap has the explorer's colours).
pub(crate) fn colormap(t: f64) -> Color32 {
    let [r, g, b] = opspace_figures::colormap(t);
    Color32::from_rgb(r, g, b)
}

/// [`colormap`] at 256 evenly spaced points, for colouring a heatmap's cells.
pub(crate) fn colour_ramp() -> &'static [Color32; 256] {
    static RAMP: std::sync::OnceLock<[Color32; 256]> = std::sync::OnceLock::new();
    RAMP.get_or_init(|| std::array::from_fn(|k| colormap(k as f64 / 255.0)))
}

/// A polytope as it is drawn. A singular configuration flattens the polytope to a
/// segment (or a point); epaint turns the reversing or zero-length edges of such a
/// polygon into NaN vertices, so it is drawn as the segment it is.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Outline {
    /// Vertices (counter-clockwise), not repeating the first.
    Polygon(Vec<[f64; 2]>),
    /// The two extreme points of a flat polytope.
    Segment([[f64; 2]; 2]),
    /// A polytope of no extent.
    Point([f64; 2]),
}

impl Outline {
    /// `points` (m/s²) scaled by `scale` and moved to `center`; `tol` (plot units) is the
    /// smallest width or edge that counts.
    pub(crate) fn new(points: &[Vec<f64>], center: [f64; 2], scale: f64, tol: f64) -> Self {
        let p: Vec<[f64; 2]> = points
            .iter()
            .map(|v| [center[0] + scale * v[0], center[1] + scale * v[1]])
            .filter(|v| v[0].is_finite() && v[1].is_finite())
            .collect();
        let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
        let mut far = ([center, center], 0.0);
        for (i, &a) in p.iter().enumerate() {
            for &b in &p[i + 1..] {
                if dist(a, b) > far.1 {
                    far = ([a, b], dist(a, b));
                }
            }
        }
        let (ends, length) = far;
        if length <= tol {
            return Self::Point(p.first().copied().unwrap_or(center));
        }
        let twice_area: f64 = (0..p.len())
            .map(|i| {
                let (a, b) = (p[i], p[(i + 1) % p.len()]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum();
        // Width of the polytope across its longest chord.
        if twice_area.abs() / length <= tol {
            return Self::Segment(ends);
        }
        let mut out: Vec<[f64; 2]> = Vec::with_capacity(p.len());
        for q in p {
            if out.last().is_none_or(|&l| dist(l, q) > tol) {
                out.push(q);
            }
        }
        while out.len() > 3 && dist(out[0], out[out.len() - 1]) <= tol {
            out.pop();
        }
        Self::Polygon(out)
    }

    /// The closed outline as a polyline (for dashed lines).
    pub(crate) fn closed_line(&self) -> Vec<[f64; 2]> {
        match self {
            Self::Polygon(p) => p.iter().chain(p.first()).copied().collect(),
            Self::Segment(s) => s.to_vec(),
            Self::Point(p) => vec![*p],
        }
    }
}

/// Adds `outline` to a plot: a filled polygon, or the segment or point it flattened to.
pub(crate) fn plot_outline(
    plot: &mut egui_plot::PlotUi<'_>,
    name: &str,
    outline: Outline,
    fill: Color32,
    stroke: Stroke,
) {
    match outline {
        Outline::Polygon(p) => plot.polygon(
            Polygon::new(name, PlotPoints::from(p))
                .fill_color(fill)
                .stroke(stroke),
        ),
        Outline::Segment(s) => plot.line(
            Line::new(name, PlotPoints::from(s.to_vec()))
                .width(stroke.width)
                .color(stroke.color),
        ),
        Outline::Point(p) => plot.points(
            Points::new(name, PlotPoints::from(vec![p]))
                .radius(stroke.width + 1.0)
                .color(stroke.color),
        ),
    }
}

/// Grid lines closer than 24 points are left out (egui_plot's default starts at 8): a
/// third of the grid's lines, each of which is triangles for the rasteriser.
/// One colour per quantity, the same in every view (and in the README's tour): the
/// zero-velocity set D_a0 and its circle r0 blue, the max-velocity set D_av and rv orange,
/// the direction where r0's circle touches green.
pub(crate) mod palette {
    use egui::Color32;
    /// D_a0, r0.
    pub const ZERO: Color32 = Color32::from_rgb(80, 160, 255);
    /// D_av, rv.
    pub const MAX_SPEED: Color32 = Color32::from_rgb(255, 150, 60);
    /// The touching direction of r0.
    pub const TOUCH: Color32 = Color32::from_rgb(80, 200, 120);
    /// An error and the field it is about.
    pub const ERROR: Color32 = Color32::from_rgb(220, 60, 60);
    /// A file written, a link copied.
    pub const DONE: Color32 = Color32::from_rgb(90, 180, 110);
    /// A fill of `c`, light enough to see the arm through it but not lost on a light theme.
    #[must_use]
    pub fn fill(c: Color32, dark: bool) -> Color32 {
        Color32::from_rgba_unmultiplied(c.r(), c.g(), c.b(), if dark { 40 } else { 70 })
    }
}

pub(crate) const GRID_SPACING: egui::Rangef = egui::Rangef {
    min: 24.0,
    max: 300.0,
};

/// A plot as the views use it: as wide as its column, one metre (or radian) the same
/// length on both axes, at most `max_height` points tall, and fixed (no pan or zoom)
/// unless `movable`: a drag on the arm view moves the tool, a click on the heatmap the arm.
pub(crate) fn view_plot(
    id: &str,
    ui: &egui::Ui,
    max_height: f32,
    movable: bool,
) -> egui_plot::Plot<'static> {
    egui_plot::Plot::new(id)
        .grid_spacing(GRID_SPACING)
        .x_axis_label("x (m)")
        .y_axis_label("y (m)")
        .width(ui.available_width())
        .data_aspect(1.0)
        .allow_drag(movable)
        .allow_zoom(movable)
        .allow_scroll(movable)
        .height(ui.available_height().min(max_height))
}

/// An image of `values` (`nx` × `ny`, row 0 the smallest y; NaN or infinite where there is
/// none, drawn transparent) coloured by the ramp over `[lo, hi]`: what the heatmap and the
/// capability slice draw.
pub(crate) fn values_image(
    values: &[f64],
    nx: usize,
    ny: usize,
    (lo, hi): (f64, f64),
) -> egui::ColorImage {
    let ramp = colour_ramp();
    let to_index = 255.0 / (hi - lo);
    let mut image = egui::ColorImage::filled([nx, ny], Color32::TRANSPARENT);
    for (iy, row) in values.chunks_exact(nx).enumerate().take(ny) {
        // Row 0 of the image is the top, the largest y.
        let out = &mut image.pixels[(ny - 1 - iy) * nx..(ny - iy) * nx];
        for (pixel, &v) in out.iter_mut().zip(row) {
            if v.is_finite() {
                // In [0, 255] for v in [lo, hi]; `as` saturates.
                *pixel = ramp[((v - lo) * to_index).round() as usize & 255];
            }
        }
    }
    image
}

/// A colour bar on one row: `label` and the low end, the ramp, the high end.
/// A colour bar from the low end on the left to the high end on the right, painted in
/// `bar` (the 3-D view's legends).
pub(crate) fn colour_bar(painter: &egui::Painter, bar: egui::Rect) {
    let mut legend = egui::Mesh::default();
    for k in 0..32 {
        let t = f64::from(k) / 31.0;
        let x0 = bar.left() + bar.width() * (k as f32) / 32.0;
        legend.add_colored_rect(
            egui::Rect::from_min_max(
                egui::pos2(x0, bar.top()),
                egui::pos2(x0 + bar.width() / 32.0 + 0.5, bar.bottom()),
            ),
            colormap(t),
        );
    }
    painter.add(egui::Shape::mesh(legend));
}

/// A colour bar from `lo` to `hi` between its labels, as a row: the bar takes what the labels
/// leave of the width (40 to 160 points) and the row wraps rather than widen its panel (a
/// wider row widened the planar heatmap's column past the window's edge, cutting off the
/// bar's top value and the map's right side).
pub(crate) fn colour_bar_ui(ui: &mut egui::Ui, label: &str, lo: f64, hi: f64) {
    let (left, right) = (format!("{label} {}", fmt(lo)), fmt(hi));
    let font = egui::TextStyle::Body.resolve(ui.style());
    let colour = ui.visuals().text_color();
    let width_of = |text: &str| {
        ui.painter()
            .layout_no_wrap(text.to_owned(), font.clone(), colour)
            .size()
            .x
    };
    let labels = width_of(&left) + width_of(&right) + 2.0 * ui.spacing().item_spacing.x;
    let bar = (ui.available_width() - labels).clamp(40.0, 160.0);
    ui.horizontal_wrapped(|ui| {
        ui.label(left);
        let (rect, _) = ui.allocate_exact_size(egui::vec2(bar, 12.0), egui::Sense::hover());
        for k in 0..32 {
            let t = k as f32 / 32.0;
            let r = egui::Rect::from_min_max(
                egui::pos2(rect.left() + t * rect.width(), rect.top()),
                egui::pos2(rect.left() + (t + 1.0 / 32.0) * rect.width(), rect.bottom()),
            );
            ui.painter().rect_filled(r, 0.0, colormap(f64::from(t)));
        }
        ui.label(right);
    });
}

/// Segments for a circle of `radius_px` pixels whose chords stay within 0.25 px of the
/// circle, from 8 to 64.
pub(crate) fn circle_segments(radius_px: f64) -> usize {
    if !(radius_px.is_finite() && radius_px > 0.0) {
        return 32;
    }
    let half_angle = (1.0 - (0.25 / radius_px).min(1.0)).acos();
    ((std::f64::consts::PI / half_angle).ceil() as usize).clamp(8, 64)
}

/// Adds a circle of radius `r` about `center` to a plot, with as many segments as its
/// size on screen needs; a circle of radius at most `tol` (a singular or saturated
/// configuration's r = 0) is drawn as a point.
pub(crate) fn plot_circle(
    plot: &mut egui_plot::PlotUi<'_>,
    name: &str,
    center: [f64; 2],
    r: f64,
    tol: f64,
    color: Color32,
) {
    if r.is_finite() && r > tol {
        let segments = circle_segments(r * plot.transform().dpos_dvalue_x().abs());
        plot.line(Line::new(name, PlotPoints::from(circle(center, r, segments))).color(color));
    } else {
        plot.points(
            Points::new(name, PlotPoints::from(vec![center]))
                .radius(2.5)
                .color(color),
        );
    }
}

pub(crate) fn circle(center: [f64; 2], r: f64, segments: usize) -> Vec<[f64; 2]> {
    (0..=segments)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / segments as f64;
            [center[0] + r * a.cos(), center[1] + r * a.sin()]
        })
        .collect()
}

/// Convex hull (counter-clockwise) of projected 3-D vertices, for drawing m = 3 polytopes.
pub(crate) fn hull(points: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut p: Vec<[f64; 2]> = points.iter().map(|v| [v[0], v[1]]).collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p.iter().map(|v| v.to_vec()).collect();
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut h: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h.iter().map(|v| v.to_vec()).collect()
}

/// A polytope's vertices as a polygon in the plane of (ẍ, ÿ): as they are for an (x, y)
/// task, the hull of their projection for (x, y, φ).
pub(crate) fn planar(vertices: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    if vertices.first().is_some_and(|v| v.len() == 3) {
        hull(&vertices)
    } else {
        vertices
    }
}

pub(crate) fn fmt(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else if v.is_nan() {
        // No value (a share of no weight), not an infinite one.
        "–".to_owned()
    } else {
        "inf".to_owned()
    }
}

pub(crate) fn pct(new: f64, old: f64) -> String {
    if old.abs() > 0.0 {
        format!("{:+.1} %", 100.0 * (new / old - 1.0))
    } else {
        "-".to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_number_is_two_decimals_an_infinity_inf_and_no_number_a_dash() {
        assert_eq!(fmt(1.234), "1.23");
        assert_eq!(fmt(f64::INFINITY), "inf");
        assert_eq!(fmt(f64::NAN), "–");
    }

    #[test]
    fn outlines_keep_area_and_flatten_singular_polytopes() {
        let square = vec![
            vec![1.0, 1.0],
            vec![-1.0, 1.0],
            vec![-1.0, -1.0],
            vec![1.0, -1.0],
        ];
        assert_eq!(
            Outline::new(&square, [10.0, 0.0], 2.0, 1e-6),
            Outline::Polygon(vec![[12.0, 2.0], [8.0, 2.0], [8.0, -2.0], [12.0, -2.0]])
        );
        // A rank-one zonotope: two vertices back and forth along one line.
        let flat = vec![
            vec![1.0, 2.0],
            vec![-1.0, -2.0],
            vec![1.0, 2.0],
            vec![-1.0, -2.0],
        ];
        assert_eq!(
            Outline::new(&flat, [0.0, 0.0], 1.0, 1e-6),
            Outline::Segment([[1.0, 2.0], [-1.0, -2.0]])
        );
        // Width below the tolerance is flat too; a repeated closing vertex is dropped.
        let thin = vec![
            vec![1.0, 0.0],
            vec![0.0, 1e-9],
            vec![-1.0, 0.0],
            vec![1.0, 0.0],
        ];
        assert!(matches!(
            Outline::new(&thin, [0.0, 0.0], 1.0, 1e-6),
            Outline::Segment(_)
        ));
        let closed = vec![
            vec![1.0, 0.0],
            vec![0.0, 1.0],
            vec![-1.0, 0.0],
            vec![1.0, 0.0],
        ];
        assert_eq!(
            Outline::new(&closed, [0.0, 0.0], 1.0, 1e-6),
            Outline::Polygon(vec![[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
        );
        let point = vec![vec![0.0, 0.0]; 4];
        assert_eq!(
            Outline::new(&point, [3.0, 4.0], 1.0, 1e-6),
            Outline::Point([3.0, 4.0])
        );
        // Non-finite vertices are left out, never drawn.
        assert_eq!(
            Outline::new(&[vec![f64::NAN, 0.0]], [3.0, 4.0], 1.0, 1e-6),
            Outline::Point([3.0, 4.0])
        );
        assert_eq!(
            Outline::Polygon(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
                .closed_line()
                .len(),
            4
        );
    }

    #[test]
    fn circles_get_the_segments_their_size_needs() {
        for radius in [3.0, 10.0, 40.0, 150.0] {
            let n = circle_segments(radius);
            // The chord's distance from the arc, where the polygon is furthest inside.
            let sagitta = |n: usize| radius * (1.0 - (std::f64::consts::PI / n as f64).cos());
            assert!(
                n == 8 || sagitta(n) <= 0.25 + 1e-12,
                "{radius} px: {n} segments"
            );
            // And no more than that needs.
            assert!(n == 8 || sagitta(n - 1) > 0.25, "{radius} px: {n} segments");
        }
        assert_eq!(circle_segments(10_000.0), 64);
        assert_eq!(circle_segments(f64::NAN), 32);
        assert_eq!(circle_segments(0.0), 32);
    }
}
