//! The views of a planar arm.

use opspace::analysis::measures::{Ellipsoid, Measures};
use opspace::dynamics::chain::Kinematics;
use opspace::{analyze, Analysis, Arm};

use crate::svg::{esc, legend, num, points, Doc, Frame};
use crate::FigureError;

/// D_a0's colour, D_av's, the gravity-biased set's, r0's touching direction's, the force
/// polytope's (the explorer's).
pub(crate) const ZERO: &str = "#5078dc";
pub(crate) const MAX_SPEED: &str = "#eb8c28";
pub(crate) const BIASED: &str = "#444444";
pub(crate) const TOUCH: &str = "#3cb45a";
/// The legend's swatch of a dashed curve of [`ZERO`]'s colour (an ellipse of E0).
pub(crate) const DASHED_ZERO: &str = "dashed #5078dc";
/// The same of [`MAX_SPEED`]'s colour.
pub(crate) const DASHED_MAX_SPEED: &str = "dashed #eb8c28";
pub(crate) const FORCE: &str = "#aa5adc";

/// What the arm and polytope views draw beyond the polytopes and their circles.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ArmOptions {
    /// The dynamic manipulability ellipses of E0 and Ev beside the polytopes.
    pub ellipsoids: bool,
}

fn pair(v: &[f64]) -> [f64; 2] {
    [v[0], v.get(1).copied().unwrap_or(0.0)]
}

/// An ellipse (in the data units of its group): `rotate` puts its first semi-axis along
/// its first axis.
pub(crate) fn ellipse(id: &str, e: &Ellipsoid, colour: &str, dash: f64) -> String {
    let (a, b) = (e.semi_axes[0], e.semi_axes.get(1).copied().unwrap_or(0.0));
    let u = pair(&e.axes[0]);
    let degrees = u[1].atan2(u[0]).to_degrees();
    format!(
        r#"<ellipse id="{id}" rx="{a}" ry="{b}" transform="rotate({degrees})" fill="none" stroke="{colour}" stroke-dasharray="{} {}"/>"#,
        2.0 * dash,
        dash
    )
}

/// The acceleration sets of `a` in the current data group: D_a0, D_av, the gravity-biased
/// set, the r0 and rv circles, r0's touching direction, and with `ellipsoids` the
/// manipulability ellipses. `px` is one pixel in data units.
fn acceleration_sets(
    doc: &mut Doc,
    a: &Analysis<Kinematics>,
    measures: Option<&Measures>,
    px: f64,
) {
    let zero = a.polytope_zero();
    let max_speed = a.polytope_max_speed();
    let biased = a.polytope_gravity_biased();
    let polygon = |doc: &mut Doc, id: &str, v: &[Vec<f64>], style: String| {
        if v.len() > 2 {
            doc.line(format!(
                r#"<polygon id="{id}" points="{}" {style}/>"#,
                points(v.iter().map(|p| pair(p)))
            ));
        }
    };
    polygon(
        doc,
        "polytope-zero",
        &zero,
        format!(r#"fill="{ZERO}" fill-opacity="0.25" stroke="{ZERO}""#),
    );
    polygon(
        doc,
        "polytope-max-speed",
        &max_speed,
        format!(r#"fill="{MAX_SPEED}" fill-opacity="0.25" stroke="{MAX_SPEED}""#),
    );
    polygon(
        doc,
        "polytope-gravity-biased",
        &biased,
        format!(
            r#"fill="none" stroke="{BIASED}" stroke-dasharray="{} {}""#,
            4.0 * px,
            3.0 * px
        ),
    );
    let (r0, rv) = (a.iso_accel_zero.radius, a.iso_accel_max_speed.radius);
    doc.line(format!(
        r#"<circle id="r0" r="{r0}" fill="none" stroke="{ZERO}"/>"#
    ));
    if rv > 0.0 {
        doc.line(format!(
            r#"<circle id="rv" r="{rv}" fill="none" stroke="{MAX_SPEED}"/>"#
        ));
    }
    let u = &a.iso_accel_zero.direction;
    if r0 > 0.0 && u.len() >= 2 {
        doc.line(format!(
            r#"<line id="r0-touches" x1="0" y1="0" x2="{}" y2="{}" stroke="{TOUCH}"/>"#,
            r0 * u[0],
            r0 * u[1]
        ));
    }
    if let Some(m) = measures {
        if let Some(e) = &m.manipulability_zero {
            doc.line(ellipse("ellipse-zero", e, ZERO, 3.0 * px));
        }
        if let Some(e) = &m.manipulability_max_speed {
            doc.line(ellipse("ellipse-max-speed", e, MAX_SPEED, 3.0 * px));
        }
    }
}

/// The legend lines of the acceleration sets.
fn acceleration_legend(
    a: &Analysis<Kinematics>,
    measures: Option<&Measures>,
    scale_note: Option<String>,
) -> Vec<(&'static str, String)> {
    let (r0, rv) = (a.iso_accel_zero.radius, a.iso_accel_max_speed.radius);
    let mut entries = vec![
        (ZERO, format!("D_a0 and r0 = {r0:.3} m/s² (zero velocity)")),
        (
            MAX_SPEED,
            format!("D_av and rv = {rv:.3} m/s² (max velocity)"),
        ),
        (BIASED, "gravity-biased set (Fig. 3, dashed)".to_owned()),
        (TOUCH, "where r0 touches".to_owned()),
    ];
    if let Some(m) = measures {
        if let Some(s) = m.sigma_min_zero() {
            entries.push((
                DASHED_ZERO,
                format!(
                    "dashed: ellipse of E0, σ_min = {s:.3} m/s² (r0/σ_min = {:.2})",
                    r0 / s
                ),
            ));
        }
        if let Some(s) = m.sigma_min_max_speed() {
            entries.push((
                DASHED_MAX_SPEED,
                format!("dashed: ellipse of Ev, σ_min = {s:.3} m/s²"),
            ));
        }
    }
    if let Some(note) = scale_note {
        entries.push(("#ffffff", note));
    }
    entries
}

/// The arm view of `arm` (the design `name`) at `q`: the arm on axes in metres, and at its
/// tool the acceleration sets in one group whose transform places m/s² there (so their
/// `points` are the accelerations, as `eval` prints them).
///
/// # Errors
/// The analysis's error for a configuration the core refuses.
pub fn arm_view(
    arm: &Arm,
    name: &str,
    q: &[f64],
    options: ArmOptions,
    reference: Option<&Arm>,
) -> Result<String, FigureError> {
    const SIZE: f64 = 640.0;
    const MARGIN: f64 = 56.0;
    let a = analyze(arm, q, &[])?;
    let measures = options.ellipsoids.then(|| a.measures());
    let reach = arm.reach();
    let frame = Frame::centred(MARGIN, MARGIN, SIZE - 2.0 * MARGIN, 1.1 * reach);
    // The reference's D_a0 at the same configuration, as the explorer draws it (a design
    // with other joints has none to draw there).
    let pinned: Vec<Vec<f64>> = reference
        .filter(|r| r.dof() == arm.dof())
        .and_then(|r| analyze(r, q, &[]).ok())
        .map(|ra| ra.polytope_zero())
        .unwrap_or_default();
    let biggest = a
        .polytope_zero()
        .iter()
        .chain(&a.polytope_gravity_biased())
        .chain(&pinned)
        .map(|p| p[0].hypot(p[1]))
        .fold(1e-9, f64::max);
    // Metres of the drawing per m/s², as the explorer: the largest set at 0.6 of the reach.
    let scale = 0.6 * reach / biggest;
    let mut doc = Doc::new(
        SIZE,
        SIZE,
        &format!("{name}: arm and acceleration polytopes at q = {q:?}"),
    );
    frame.axes(&mut doc, "x (m)", "y (m)");
    let arm_points = opspace::dynamics::kinematics::drawn_points(arm, q)
        .into_iter()
        .map(|p| [frame.sx(p[0]), frame.sy(p[1])]);
    doc.line(format!(
        r##"<polyline id="arm" points="{}" fill="none" stroke="#777" stroke-width="4" stroke-linejoin="round"/>"##,
        points(arm_points)
    ));
    let tool = a.placement.tool_in_plane();
    let g = frame.kx() * scale;
    doc.line(format!(
        r#"<g id="accelerations" transform="translate({} {}) scale({g} {})" data-units="m/s^2" stroke-width="{}">"#,
        frame.sx(tool[0]),
        frame.sy(tool[1]),
        -g,
        1.5 / g
    ));
    acceleration_sets(&mut doc, &a, measures.as_ref(), 1.0 / g);
    if pinned.len() > 2 {
        doc.line(format!(
            r#"<polygon id="reference-zero" points="{}" fill="none" stroke="{ZERO}" stroke-dasharray="{} {}"/>"#,
            points(pinned.iter().map(|p| pair(p))),
            1.5 / g,
            2.5 / g
        ));
    }
    doc.line("</g>");
    let mut entries = acceleration_legend(
        &a,
        measures.as_ref(),
        Some(format!(
            "polytopes: 1 m on the axes = {:.1} m/s²",
            1.0 / scale
        )),
    );
    if pinned.len() > 2 {
        entries.push((
            ZERO,
            "the reference's D_a0 (dotted), on the same scale".to_owned(),
        ));
    }
    legend(&mut doc, MARGIN + 8.0, MARGIN + 16.0, &entries);
    Ok(doc.finish())
}

/// The polytopes of `arm` at `q` on their own axes: the acceleration sets in m/s² (with
/// `ellipsoids`, the manipulability ellipses beside them) and the force polytope of eq. 16
/// with its isotropic-force circle in N, side by side.
///
/// # Errors
/// The analysis's error for a configuration the core refuses.
pub fn polytopes_view(
    arm: &Arm,
    name: &str,
    q: &[f64],
    options: ArmOptions,
) -> Result<String, FigureError> {
    let a = analyze(arm, q, &[])?;
    let measures = a.measures();
    let biggest = a
        .polytope_zero()
        .iter()
        .chain(&a.polytope_gravity_biased())
        .chain(&a.polytope_max_speed())
        .map(|p| p[0].hypot(p[1]))
        .fold(1e-9, f64::max);
    let force = &measures.force;
    let force_extent = force
        .vertices
        .iter()
        .map(|v| v[0].hypot(v.get(1).copied().unwrap_or(0.0)))
        .fold(force.iso_force.max(1e-9), f64::max);
    let (side, margin, top) = (420.0, 64.0, 48.0);
    let width = 2.0 * (side + margin) + 40.0;
    let height = top + side + 60.0 + 16.0 * 7.0;
    let mut doc = Doc::new(
        width,
        height,
        &format!("{name}: acceleration and force polytopes at q = {q:?}"),
    );
    let acc = Frame::centred(margin, top, side, 1.1 * biggest);
    doc.text(
        acc.left + side / 2.0,
        top - 14.0,
        "middle",
        &format!("{name}: accelerations at the tool"),
    );
    acc.axes(&mut doc, "ẍ (m/s²)", "ÿ (m/s²)");
    doc.line(acc.data_group("accelerations", "m/s^2", 1.5));
    acceleration_sets(
        &mut doc,
        &a,
        options.ellipsoids.then_some(&measures),
        1.0 / acc.kx(),
    );
    doc.line("</g>");
    let frc = Frame::centred(2.0 * margin + side + 40.0, top, side, 1.1 * force_extent);
    doc.text(
        frc.left + side / 2.0,
        top - 14.0,
        "middle",
        "static tool forces the actuators hold (eq. 16)",
    );
    frc.axes(&mut doc, "F_x (N)", "F_y (N)");
    doc.line(frc.data_group("forces", "N", 1.5));
    if force.vertices.len() > 2 {
        doc.line(format!(
            r#"<polygon id="force-polytope" points="{}" fill="{FORCE}" fill-opacity="0.2" stroke="{FORCE}"/>"#,
            points(force.vertices.iter().map(|v| pair(v)))
        ));
    }
    let f = force.iso_force;
    doc.line(format!(
        r#"<circle id="iso-force" r="{f}" fill="none" stroke="{FORCE}"/>"#
    ));
    if f > 0.0 && force.direction.len() >= 2 {
        doc.line(format!(
            r#"<line id="iso-force-touches" x1="0" y1="0" x2="{}" y2="{}" stroke="{TOUCH}"/>"#,
            f * force.direction[0],
            f * force.direction[1]
        ));
    }
    doc.line("</g>");
    let mut entries = acceleration_legend(&a, options.ellipsoids.then_some(&measures), None);
    entries.push((
        FORCE,
        format!(
            "force polytope and iso force = {f:.2} N ({} vertices)",
            force.vertices.len()
        ),
    ));
    legend(&mut doc, margin, top + side + 64.0, &entries);
    Ok(doc.finish())
}

/// The workspace view (Figs. 2, 5, 6) of one or more planar designs side by side, on one
/// acceleration scale: D_a0 and its r0 circle at the tool of each configuration of a 7 × 7
/// overview of the workspace ([`opspace::workspace::overview_configurations`], the
/// explorer's), the arms' reach as a circle. `designs` are (name, arm, q) with q choosing
/// the elbow (two links) or the joints the grid turns about.
///
/// # Errors
/// The first analysis the core refuses.
pub fn workspace_view(designs: &[(String, Arm, Vec<f64>)]) -> Result<String, FigureError> {
    const CELLS: usize = 7;
    let panel = 480.0;
    let height = panel + 40.0;
    let width = panel * designs.len().max(1) as f64;
    let mut all = Vec::new();
    for (_, arm, q) in designs {
        let mut cells = Vec::new();
        let chain = opspace::model::planar_chain::chain_of(arm)?;
        for c in opspace::workspace::overview_configurations(arm, CELLS, q) {
            let a = opspace::analysis::chain::analyze_chain(&chain, &c, &[])?;
            cells.push((
                a.placement.tool_in_plane(),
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
    let mut doc = Doc::new(width, height, "D_a0 over the workspace");
    for (i, ((name, _, _), cells)) in designs.iter().zip(&all).enumerate() {
        let ox = panel * i as f64 + 24.0;
        let sx = |x: f64| ox + (x + half) * k;
        let sy = |y: f64| 40.0 + (half - y) * k;
        doc.line(format!(r#"<g id="design-{i}">"#));
        doc.line(format!(
            r#"<text x="{}" y="20" text-anchor="middle" font-size="14">{}</text>"#,
            num(ox + (panel - 48.0) / 2.0),
            esc(name)
        ));
        doc.line(format!(
            r##"<circle cx="{}" cy="{}" r="{}" fill="none" stroke="#aaa" stroke-dasharray="4 3"/>"##,
            num(sx(0.0)),
            num(sy(0.0)),
            num(reach * k)
        ));
        for (tool, polytope, r0) in cells {
            let g = k * scale;
            doc.line(format!(
                r#"<g class="cell" transform="translate({} {}) scale({g} {})" stroke-width="{}">"#,
                sx(tool[0]),
                sy(tool[1]),
                -g,
                1.0 / g
            ));
            if polytope.len() > 2 {
                doc.line(format!(
                    r#"<polygon class="polytope-zero" points="{}" fill="{ZERO}" fill-opacity="0.2" stroke="{ZERO}"/>"#,
                    points(polytope.iter().map(|p| pair(p)))
                ));
            }
            doc.line(format!(
                r##"<circle class="r0" r="{r0}" fill="none" stroke="#222"/>"##
            ));
            doc.line("</g>");
        }
        doc.line("</g>");
    }
    doc.text(
        8.0,
        height - 8.0,
        "start",
        &format!(
            "D_a0 (blue) and r0 (black) over the workspace, one scale for every panel: 1 m = {:.0} m/s²; dashed: the reach",
            1.0 / scale
        ),
    );
    Ok(doc.finish())
}
