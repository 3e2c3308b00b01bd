//! `opspace figure`: the views as SVG for a report (vector lines and text, axes with units,
//! a legend). The arm view of a planar design: the arm, and at its tool D_a0, D_av, the
//! gravity-biased set, the r0 and rv circles and r0's touching direction. The polytopes are
//! drawn in a group whose transform places acceleration units at the tool, so their
//! `points` are the accelerations themselves (m/s²), as `eval` prints them.

use opspace::{analyze, Arm};

/// The drawing's size (SVG user units, pixels at 100 %).
const SIZE: f64 = 640.0;
/// The margin for the axes' labels.
const MARGIN: f64 = 56.0;

fn esc(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn points(vertices: &[Vec<f64>]) -> String {
    vertices
        .iter()
        .map(|v| format!("{},{}", v[0], v[1]))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A tick step of about a fifth of `span`: 1, 2 or 5 times a power of ten.
fn tick_step(span: f64) -> f64 {
    let raw = span / 5.0;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

/// The arm view of `arm` (the design `name`) at `q` as an SVG document.
///
/// # Errors
/// The analysis's error for a configuration the core refuses.
pub fn arm_view_svg(arm: &Arm, name: &str, q: &[f64]) -> Result<String, opspace::DesignError> {
    let a = analyze(arm, q, &[])?;
    let reach = arm.reach();
    let half = 1.1 * reach;
    // World (m) to SVG: x right, y up, the square [−half, half]² in the plotting area.
    let k = (SIZE - 2.0 * MARGIN) / (2.0 * half);
    let sx = |x: f64| MARGIN + (x + half) * k;
    let sy = |y: f64| SIZE - MARGIN - (y + half) * k;
    let zero = a.polytope_zero();
    let max_speed = a.polytope_max_speed();
    let biased = a.polytope_gravity_biased(arm);
    let biggest = zero
        .iter()
        .chain(&biased)
        .map(|p| p[0].hypot(p[1]))
        .fold(1e-9, f64::max);
    // Metres of the drawing per m/s², as the explorer: the largest set at 0.6 of the reach.
    let scale = 0.6 * reach / biggest;
    let tool = a.chain.tool_in_base();
    let mut s = String::new();
    let w = |s: &mut String, line: String| {
        s.push_str(&line);
        s.push('\n');
    };
    w(
        &mut s,
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{SIZE}" height="{SIZE}" viewBox="0 0 {SIZE} {SIZE}" font-family="sans-serif" font-size="12">"#
        ),
    );
    w(
        &mut s,
        format!(
            "<title>{}: arm and acceleration polytopes at q = {:?}</title>",
            esc(name),
            q
        ),
    );
    w(
        &mut s,
        r#"<rect width="100%" height="100%" fill="white"/>"#.to_owned(),
    );
    // Axes with ticks and units.
    let step = tick_step(2.0 * half);
    let mut t = (-half / step).ceil() * step;
    w(
        &mut s,
        r##"<g id="axes" stroke="#888" stroke-width="1">"##.to_owned(),
    );
    w(
        &mut s,
        format!(
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none"/>"#,
            MARGIN,
            MARGIN,
            SIZE - 2.0 * MARGIN,
            SIZE - 2.0 * MARGIN
        ),
    );
    while t <= half + 1e-12 {
        let (x, y) = (sx(t), sy(t));
        w(
            &mut s,
            format!(
                r#"<line x1="{x}" y1="{}" x2="{x}" y2="{}"/><line x1="{}" y1="{y}" x2="{}" y2="{y}"/>"#,
                SIZE - MARGIN,
                SIZE - MARGIN + 5.0,
                MARGIN - 5.0,
                MARGIN
            ),
        );
        w(
            &mut s,
            format!(
                r#"<text x="{x}" y="{}" text-anchor="middle" stroke="none" fill="black">{}</text><text x="{}" y="{}" text-anchor="end" stroke="none" fill="black">{}</text>"#,
                SIZE - MARGIN + 18.0,
                fmt_tick(t),
                MARGIN - 8.0,
                y + 4.0,
                fmt_tick(t)
            ),
        );
        t += step;
    }
    w(&mut s, "</g>".to_owned());
    w(
        &mut s,
        format!(
            r#"<text x="{}" y="{}" text-anchor="middle">x (m)</text><text x="16" y="{}" text-anchor="middle" transform="rotate(-90 16 {})">y (m)</text>"#,
            SIZE / 2.0,
            SIZE - 14.0,
            SIZE / 2.0,
            SIZE / 2.0
        ),
    );
    // The arm.
    let arm_points: Vec<String> = a
        .chain
        .points_in_base
        .iter()
        .map(|p| format!("{},{}", sx(p[0]), sy(p[1])))
        .collect();
    w(
        &mut s,
        format!(
            r##"<polyline id="arm" points="{}" fill="none" stroke="#777" stroke-width="4" stroke-linejoin="round"/>"##,
            arm_points.join(" ")
        ),
    );
    // The polytopes in acceleration units at the tool.
    let (tx, ty) = (sx(tool[0]), sy(tool[1]));
    let g = k * scale;
    w(
        &mut s,
        format!(
            r#"<g id="accelerations" transform="translate({tx} {ty}) scale({g} {})" data-units="m/s^2" stroke-width="{}">"#,
            -g,
            1.5 / g
        ),
    );
    if zero.len() > 2 {
        w(
            &mut s,
            format!(
                r##"<polygon id="polytope-zero" points="{}" fill="#5078dc" fill-opacity="0.25" stroke="#5078dc"/>"##,
                points(&zero)
            ),
        );
    }
    if max_speed.len() > 2 {
        w(
            &mut s,
            format!(
                r##"<polygon id="polytope-max-speed" points="{}" fill="#eb8c28" fill-opacity="0.25" stroke="#eb8c28"/>"##,
                points(&max_speed)
            ),
        );
    }
    if biased.len() > 2 {
        w(
            &mut s,
            format!(
                r##"<polygon id="polytope-gravity-biased" points="{}" fill="none" stroke="#444" stroke-dasharray="{} {}"/>"##,
                points(&biased),
                4.0 / g,
                3.0 / g
            ),
        );
    }
    let (r0, rv) = (a.iso_accel_zero.radius, a.iso_accel_max_speed.radius);
    w(
        &mut s,
        format!(r##"<circle id="r0" r="{r0}" fill="none" stroke="#5078dc"/>"##),
    );
    if rv > 0.0 {
        w(
            &mut s,
            format!(r##"<circle id="rv" r="{rv}" fill="none" stroke="#eb8c28"/>"##),
        );
    }
    let u = &a.iso_accel_zero.direction;
    if r0 > 0.0 && u.len() >= 2 {
        w(
            &mut s,
            format!(
                r##"<line id="r0-touches" x1="0" y1="0" x2="{}" y2="{}" stroke="#3cb45a"/>"##,
                r0 * u[0],
                r0 * u[1]
            ),
        );
    }
    w(&mut s, "</g>".to_owned());
    // The legend.
    let legend = [
        (
            "#5078dc",
            format!("D_a0 and r0 = {r0:.2} m/s² (zero velocity)"),
        ),
        (
            "#eb8c28",
            format!("D_av and rv = {rv:.2} m/s² (max velocity)"),
        ),
        ("#444", "gravity-biased set (Fig. 3, dashed)".to_owned()),
        ("#3cb45a", "where r0 touches".to_owned()),
        (
            "#fff",
            format!("polytopes: 1 m on the axes = {:.1} m/s²", 1.0 / scale),
        ),
    ];
    w(&mut s, r#"<g id="legend">"#.to_owned());
    for (i, (colour, text)) in legend.iter().enumerate() {
        let y = MARGIN + 16.0 + 16.0 * i as f64;
        w(
            &mut s,
            format!(
                r#"<rect x="{}" y="{}" width="10" height="10" fill="{colour}"/><text x="{}" y="{}">{}</text>"#,
                MARGIN + 8.0,
                y - 9.0,
                MARGIN + 24.0,
                y,
                esc(text)
            ),
        );
    }
    w(&mut s, "</g>".to_owned());
    w(&mut s, "</svg>".to_owned());
    Ok(s)
}

fn fmt_tick(t: f64) -> String {
    let t = if t.abs() < 1e-12 { 0.0 } else { t };
    let s = format!("{t:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// The workspace view (Figs. 2, 5, 6) of one or more planar designs side by side, on one
/// acceleration scale: D_a0 and its r0 circle at the tool of each configuration of a 7 × 7
/// overview of the workspace ([`opspace::workspace::overview_configurations`], the
/// explorer's), the arms' reach as a circle. `designs` are (name, arm, q) with q choosing
/// the elbow (two links) or the joints the grid turns about.
///
/// # Errors
/// The first analysis the core refuses.
pub fn workspace_view_svg(
    designs: &[(String, Arm, Vec<f64>)],
) -> Result<String, opspace::DesignError> {
    const CELLS: usize = 7;
    let panel = 480.0;
    let height = panel + 40.0;
    let width = panel * designs.len() as f64;
    // Each design's cells: tool position, D_a0's vertices and r0.
    let mut all = Vec::new();
    for (_, arm, q) in designs {
        let mut cells = Vec::new();
        for c in opspace::workspace::overview_configurations(arm, CELLS, q) {
            let a = analyze(arm, &c, &[])?;
            cells.push((
                a.chain.tool_in_base(),
                a.polytope_zero(),
                a.iso_accel_zero.radius,
            ));
        }
        all.push(cells);
    }
    let reach = designs
        .iter()
        .map(|(_, arm, _)| arm.reach())
        .fold(1e-9, f64::max);
    let biggest = all
        .iter()
        .flatten()
        .flat_map(|(_, p, _)| p.iter().map(|v| v[0].hypot(v[1])))
        .fold(1e-9, f64::max);
    // One scale for every panel: the largest polytope spans about a cell.
    let cell = 2.0 * reach / CELLS as f64;
    let scale = 0.5 * cell / biggest;
    let half = 1.05 * reach;
    let k = (panel - 2.0 * 24.0) / (2.0 * half);
    let mut s = String::new();
    let mut w = |line: String| {
        s.push_str(&line);
        s.push('\n');
    };
    w(format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    ));
    w(r#"<rect width="100%" height="100%" fill="white"/>"#.to_owned());
    for (i, ((name, _, _), cells)) in designs.iter().zip(&all).enumerate() {
        let ox = panel * i as f64 + 24.0;
        let sx = |x: f64| ox + (x + half) * k;
        let sy = |y: f64| 40.0 + (half - y) * k;
        w(format!(r#"<g id="design-{i}">"#));
        w(format!(
            r#"<text x="{}" y="20" text-anchor="middle" font-size="14">{}</text>"#,
            ox + (panel - 48.0) / 2.0,
            esc(name)
        ));
        w(format!(
            r##"<circle cx="{}" cy="{}" r="{}" fill="none" stroke="#aaa" stroke-dasharray="4 3"/>"##,
            sx(0.0),
            sy(0.0),
            reach * k
        ));
        for (tool, polytope, r0) in cells {
            let g = k * scale;
            w(format!(
                r#"<g class="cell" transform="translate({} {}) scale({g} {})" stroke-width="{}">"#,
                sx(tool[0]),
                sy(tool[1]),
                -g,
                1.0 / g
            ));
            if polytope.len() > 2 {
                w(format!(
                    r##"<polygon class="polytope-zero" points="{}" fill="#5078dc" fill-opacity="0.2" stroke="#5078dc"/>"##,
                    points(polytope)
                ));
            }
            w(format!(
                r##"<circle class="r0" r="{r0}" fill="none" stroke="#222"/>"##
            ));
            w("</g>".to_owned());
        }
        w("</g>".to_owned());
    }
    w(format!(
        r#"<text x="8" y="{}">D_a0 (blue) and r0 (black) over the workspace, one scale for every panel: 1 m = {:.0} m/s²; dashed: the reach</text>"#,
        height - 8.0,
        1.0 / scale
    ));
    w("</svg>".to_owned());
    Ok(s)
}
