//! The views of a spatial arm, in an orthographic projection: the arm with its polytopes
//! at the tool, and the polytopes on their own. Each face is drawn as its projection and
//! carries its 3-D vertices (`data-points`, in m/s² or N) for a reader to take back.

use glam::DVec3;
use opspace::analysis::chain::analyze_chain;
use opspace::analysis::chain::{drawn_polytopes, DrawnPolytopes};
use opspace::analysis::measures::manipulability_ellipsoid;
use opspace::dynamics::chain::Kinematics;
use opspace::model::{Coordinate, SerialChain};
use opspace::Analysis;

use crate::planar::{ArmOptions, FORCE, MAX_SPEED, TOUCH, ZERO};
use crate::svg::{legend, num, Doc};
use crate::FigureError;

/// Where the view looks from: the explorer's orbit camera's turn about the vertical and
/// elevation (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewDirection {
    /// Turn about z (rad).
    pub yaw: f64,
    /// Elevation above the floor (rad).
    pub pitch: f64,
}

impl Default for ViewDirection {
    /// The explorer's first view.
    fn default() -> Self {
        Self {
            yaw: 0.9,
            pitch: 0.45,
        }
    }
}

/// The projection: screen right, screen up and toward the eye.
#[derive(Debug, Clone, Copy)]
struct Projection {
    right: DVec3,
    up: DVec3,
    toward: DVec3,
}

impl Projection {
    fn of(v: ViewDirection) -> Self {
        let (sy, cy) = v.yaw.sin_cos();
        let (sp, cp) = v.pitch.sin_cos();
        let toward = DVec3::new(cp * cy, cp * sy, sp);
        let right = DVec3::new(-sy, cy, 0.0);
        Self {
            right,
            up: toward.cross(right),
            toward,
        }
    }

    fn flat(&self, p: DVec3) -> [f64; 2] {
        [p.dot(self.right), p.dot(self.up)]
    }
}

/// Flat points to the page: the box they span fitted into (left, top, side, side).
struct Fit {
    centre: [f64; 2],
    k: f64,
    page: [f64; 2],
}

impl Fit {
    fn new(flat: &[[f64; 2]], (left, top, side): (f64, f64, f64)) -> Self {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in flat.iter().filter(|p| p[0].is_finite() && p[1].is_finite()) {
            for a in 0..2 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
        if !lo[0].is_finite() {
            (lo, hi) = ([-1.0; 2], [1.0; 2]);
        }
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
        Self {
            centre: [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])],
            k: 0.9 * side / span,
            page: [left + side / 2.0, top + side / 2.0],
        }
    }

    fn page(&self, p: [f64; 2]) -> [f64; 2] {
        [
            self.page[0] + self.k * (p[0] - self.centre[0]),
            self.page[1] - self.k * (p[1] - self.centre[1]),
        ]
    }
}

fn page_points(points: &[[f64; 2]]) -> String {
    points
        .iter()
        .map(|p| format!("{},{}", num(p[0]), num(p[1])))
        .collect::<Vec<_>>()
        .join(" ")
}

fn data_points(points: &[[f64; 3]]) -> String {
    points
        .iter()
        .map(|p| format!("{},{},{}", p[0], p[1], p[2]))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A face to draw: its set, its 3-D points (data units) and where they are drawn (world).
struct Face<'a> {
    set: &'static str,
    colour: &'static str,
    fill: bool,
    data: &'a [[f64; 3]],
    world: Vec<DVec3>,
}

/// The faces of D_a0, D_av and the gravity-biased set, drawn where `at` puts their points.
fn faces_of(drawn: &DrawnPolytopes, at: impl Fn(&[f64; 3]) -> DVec3) -> Vec<Face<'_>> {
    let mut faces = Vec::new();
    for (set, colour, fill, list) in [
        ("zero", ZERO, true, &drawn.zero),
        ("max-speed", MAX_SPEED, true, &drawn.max_speed),
        ("gravity-biased", TOUCH, false, &drawn.gravity_biased),
    ] {
        for f in list {
            faces.push(Face {
                set,
                colour,
                fill,
                data: f,
                world: f.iter().map(&at).collect(),
            });
        }
    }
    faces
}

/// The unit of joint `j`'s coordinate: m for a prismatic joint, rad otherwise.
#[must_use]
pub fn joint_unit(chain: &SerialChain, j: usize) -> &'static str {
    match chain.joints().get(j).map(|x| x.kind) {
        Some(opspace::model::JointKind::Prismatic) => "m",
        _ => "rad",
    }
}

/// The faces far to near, each a polygon (translucent where `fill`).
fn draw_faces(doc: &mut Doc, faces: &mut [Face<'_>], p: &Projection, fit: &Fit, id: &str) {
    let depth = |f: &Face<'_>| {
        f.world.iter().map(|w| w.dot(p.toward)).sum::<f64>() / f.world.len().max(1) as f64
    };
    faces.sort_by(|a, b| depth(a).total_cmp(&depth(b)));
    doc.line(format!(r#"<g id="{id}" stroke-width="1">"#));
    for f in faces.iter() {
        let page: Vec<[f64; 2]> = f.world.iter().map(|w| fit.page(p.flat(*w))).collect();
        let fill = if f.fill {
            format!(r#"fill="{}" fill-opacity="0.22""#, f.colour)
        } else {
            r#"fill="none" stroke-dasharray="4 3""#.to_owned()
        };
        doc.line(format!(
            r#"<polygon class="face" data-set="{}" data-points="{}" points="{}" {fill} stroke="{}"/>"#,
            f.set,
            data_points(f.data),
            page_points(&page),
            f.colour
        ));
    }
    doc.line("</g>");
}

/// The principal ellipses of the manipulability ellipsoid of `m`'s x, y, z rows about
/// `centre`, `scale` world units per data unit: three closed polylines of 49 points (the
/// explorer's 3-D view draws the same lines). Empty unless the task has x, y and z.
#[must_use]
pub fn principal_ellipses(
    chain: &SerialChain,
    m: &opspace::nalgebra::DMatrix<f64>,
    centre: DVec3,
    scale: f64,
) -> Vec<Vec<DVec3>> {
    let coordinates = chain.coordinates();
    let rows: Vec<usize> = [Coordinate::X, Coordinate::Y, Coordinate::Z]
        .iter()
        .filter_map(|c| coordinates.iter().position(|x| x == c))
        .collect();
    if rows.len() < 3 {
        return Vec::new();
    }
    let xyz = opspace::nalgebra::DMatrix::from_fn(3, m.ncols(), |r, c| m[(rows[r], c)]);
    let Some(e) = manipulability_ellipsoid(&xyz) else {
        return Vec::new();
    };
    let axis =
        |k: usize| scale * e.semi_axes[k] * DVec3::new(e.axes[k][0], e.axes[k][1], e.axes[k][2]);
    [(0, 1), (1, 2), (0, 2)]
        .iter()
        .map(|&(i, j)| {
            (0..=48)
                .map(|k| {
                    let t = std::f64::consts::TAU * f64::from(k) / 48.0;
                    centre + t.cos() * axis(i) + t.sin() * axis(j)
                })
                .collect()
        })
        .collect()
}

/// The ellipsoids of E0 and Ev as their principal ellipses about `centre` at `scale`.
fn draw_ellipsoids(
    doc: &mut Doc,
    chain: &SerialChain,
    a: &Analysis<Kinematics>,
    (centre, scale): (DVec3, f64),
    p: &Projection,
    fit: &Fit,
) {
    doc.line(r#"<g id="ellipsoids" fill="none" stroke-width="1" stroke-dasharray="3 2">"#);
    for (m, colour) in [(Some(&a.e_zero), ZERO), (a.e_max_speed.as_ref(), MAX_SPEED)] {
        for line in m
            .map(|m| principal_ellipses(chain, m, centre, scale))
            .unwrap_or_default()
        {
            let page: Vec<[f64; 2]> = line.iter().map(|w| fit.page(p.flat(*w))).collect();
            doc.line(format!(
                r#"<polyline points="{}" stroke="{colour}"/>"#,
                page_points(&page)
            ));
        }
    }
    doc.line("</g>");
}

/// The world axes at `origin`, `length` long, labelled.
fn triad(doc: &mut Doc, p: &Projection, fit: &Fit, origin: DVec3, length: f64, names: [&str; 3]) {
    doc.line(r#"<g id="triad" stroke-width="1.5">"#);
    for (axis, (colour, name)) in [DVec3::X, DVec3::Y, DVec3::Z].iter().zip([
        ("#dc3c3c", names[0]),
        ("#3cb43c", names[1]),
        ("#3c64dc", names[2]),
    ]) {
        let a = fit.page(p.flat(origin));
        let b = fit.page(p.flat(origin + length * *axis));
        doc.line(format!(
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{colour}"/><text x="{}" y="{}" fill="{colour}">{}</text>"#,
            num(a[0]),
            num(a[1]),
            num(b[0]),
            num(b[1]),
            num(b[0] + 3.0),
            num(b[1] - 3.0),
            crate::svg::esc(name)
        ));
    }
    doc.line("</g>");
}

/// A scale bar from (x, y) of a round length at `pixels_per_unit`; the x where it ends.
fn scale_bar(doc: &mut Doc, (x, y): (f64, f64), pixels_per_unit: f64, unit: &str, id: &str) -> f64 {
    let length = crate::svg::tick_step(500.0 / pixels_per_unit);
    let w = length * pixels_per_unit;
    doc.line(format!(
        r##"<g id="{id}" data-length="{length}" data-pixels="{w}"><line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#222" stroke-width="2"/><text x="{}" y="{}" text-anchor="middle">{} {}</text></g>"##,
        num(x),
        num(y),
        num(x + w),
        num(y),
        num(x + w / 2.0),
        num(y - 6.0),
        crate::svg::fmt_tick(length, length),
        crate::svg::esc(unit)
    ));
    x + w
}

/// A design drawn beside the one shown, as the explorer's pinned reference: its chain at
/// its configuration.
#[derive(Debug, Clone, Copy)]
pub struct Reference<'a> {
    /// Its chain.
    pub chain: &'a SerialChain,
    /// Where it is placed (rad, m).
    pub q: &'a [f64],
    /// Its name, for the legend.
    pub name: &'a str,
}

/// The points of an arm's polyline: the base, the joint origins, the tool (m).
fn arm_points(k: &opspace::dynamics::chain::Kinematics) -> Vec<DVec3> {
    let mut arm: Vec<DVec3> = vec![DVec3::ZERO];
    arm.extend(k.joint_origins[..k.dof].iter().copied());
    arm.push(k.tool_in_base);
    arm
}

/// The farthest vertex of D_a0 from the origin (m/s²).
fn farthest(drawn: &DrawnPolytopes) -> f64 {
    drawn
        .zero
        .iter()
        .flatten()
        .map(|p| DVec3::from_array(*p).length())
        .fold(0.0, f64::max)
}

/// The pinned reference's colour (as in the explorer's 3-D view).
const REFERENCE: &str = "#f078be";

/// The arm view of a spatial arm at `q`, seen from `view`: the links between the joint
/// origins, the joint axes, D_a0, D_av and the gravity-biased set at the tool (position
/// tasks), with `ellipsoids` the manipulability ellipsoids' principal ellipses; a scale bar
/// in metres and another for the accelerations. With a `reference`, its arm dashed and its
/// D_a0 outlined at its tool, on the same acceleration scale.
///
/// # Errors
/// The analysis's error for a configuration the core refuses (the reference's too).
pub fn chain_arm_view(
    chain: &SerialChain,
    name: &str,
    q: &[f64],
    view: ViewDirection,
    options: ArmOptions,
    reference: Option<Reference<'_>>,
) -> Result<String, FigureError> {
    let a = analyze_chain(chain, q, &[])?;
    let drawn = drawn_polytopes(chain, &a);
    let k = &a.placement;
    let n = k.dof;
    let arm = arm_points(k);
    let reach = opspace::dynamics::ik::reach_of(k);
    let tool = k.tool_in_base;
    let pinned = match reference {
        Some(r) => {
            let ra = analyze_chain(r.chain, r.q, &[])?;
            let rd = drawn_polytopes(r.chain, &ra);
            Some((r, arm_points(&ra.placement), rd))
        }
        None => None,
    };
    let far = farthest(&drawn).max(pinned.as_ref().map_or(0.0, |(_, _, rd)| farthest(rd)));
    // D_a0's farthest corner at an eighth of the reach.
    let scale = if far > 0.0 && far.is_finite() {
        0.125 * reach / far
    } else {
        1e-3
    };
    let at = |p: &[f64; 3]| tool + scale * DVec3::from_array(*p);
    let p = Projection::of(view);
    let mut flat: Vec<[f64; 2]> = arm.iter().map(|w| p.flat(*w)).collect();
    for f in drawn
        .zero
        .iter()
        .chain(&drawn.max_speed)
        .chain(&drawn.gravity_biased)
    {
        flat.extend(f.iter().map(|v| p.flat(at(v))));
    }
    // The reference's arm and D_a0 (at its own tool) are inside the frame too.
    let reference_at = |ghost: &[DVec3], v: &[f64; 3]| {
        ghost.last().copied().unwrap_or(DVec3::ZERO) + scale * DVec3::from_array(*v)
    };
    if let Some((_, ghost, rd)) = &pinned {
        flat.extend(ghost.iter().map(|w| p.flat(*w)));
        for f in &rd.zero {
            flat.extend(f.iter().map(|v| p.flat(reference_at(ghost, v))));
        }
    }
    // The world axes and their labels are inside the frame too, and the frame stops 40 px
    // above the scale bars: neither the axes nor the drawing cross them or the legend.
    for axis in [DVec3::X, DVec3::Y, DVec3::Z] {
        flat.push(p.flat(0.15 * 1.2 * reach * axis));
    }
    let side = 560.0;
    let fit = Fit::new(&flat, (44.0, 40.0, side - 40.0));
    let height = 40.0 + side + 24.0 + 16.0 * 6.0;
    let mut doc = Doc::new(
        side + 48.0,
        height,
        &format!("{name}: arm and acceleration polytopes at q = {q:?}"),
    );
    doc.text(
        24.0 + side / 2.0,
        24.0,
        "middle",
        &format!("{name} at q = {}", fmt_q(q)),
    );
    triad(
        &mut doc,
        &p,
        &fit,
        DVec3::ZERO,
        0.15 * reach,
        ["x", "y", "z"],
    );
    let arm_page: Vec<[f64; 2]> = arm.iter().map(|w| fit.page(p.flat(*w))).collect();
    doc.line(format!(
        r##"<polyline id="arm" points="{}" fill="none" stroke="#777" stroke-width="5" stroke-linejoin="round"/>"##,
        page_points(&arm_page)
    ));
    doc.line(r##"<g id="joints" fill="#222">"##);
    for o in &k.joint_origins[..n] {
        let c = fit.page(p.flat(*o));
        doc.line(format!(
            r#"<circle cx="{}" cy="{}" r="3.5"/>"#,
            num(c[0]),
            num(c[1])
        ));
    }
    doc.line("</g>");
    if let Some((_, ghost, rd)) = &pinned {
        let page: Vec<[f64; 2]> = ghost.iter().map(|w| fit.page(p.flat(*w))).collect();
        doc.line(format!(
            r##"<polyline id="reference-arm" points="{}" fill="none" stroke="{REFERENCE}" stroke-width="2" stroke-dasharray="6 4"/>"##,
            page_points(&page)
        ));
        doc.line(format!(
            r##"<g id="reference-polytope" fill="none" stroke="{REFERENCE}" stroke-width="1">"##
        ));
        for f in &rd.zero {
            let page: Vec<[f64; 2]> = f
                .iter()
                .map(|v| fit.page(p.flat(reference_at(ghost, v))))
                .collect();
            doc.line(format!(r#"<polygon points="{}"/>"#, page_points(&page)));
        }
        doc.line("</g>");
    }
    let mut faces = faces_of(&drawn, at);
    draw_faces(&mut doc, &mut faces, &p, &fit, "accelerations");
    if options.ellipsoids {
        draw_ellipsoids(&mut doc, chain, &a, (tool, scale), &p, &fit);
    }
    let end = scale_bar(
        &mut doc,
        (32.0, 40.0 + side - 8.0),
        fit.k,
        "m",
        "scale-length",
    );
    scale_bar(
        &mut doc,
        ((32.0 + 200.0f64).max(end + 32.0), 40.0 + side - 8.0),
        fit.k * scale,
        "m/s²",
        "scale-acceleration",
    );
    let mut entries = vec![
        (
            ZERO,
            format!(
                "D_a0 and r0 = {:.3} m/s² (zero velocity)",
                a.iso_accel_zero.radius
            ),
        ),
        (
            MAX_SPEED,
            format!(
                "D_av and rv = {:.3} m/s² (max velocity)",
                a.iso_accel_max_speed.radius
            ),
        ),
        (TOUCH, "gravity-biased set (dashed)".to_owned()),
    ];
    if let Some((r, _, _)) = &pinned {
        entries.push((
            REFERENCE,
            format!("the reference {} (dashed) and its D_a0", r.name),
        ));
    }
    if drawn.projected {
        entries.push((
            "#ffffff",
            "the polytopes' x, y, z projection of the pose task".to_owned(),
        ));
    }
    if drawn.zero.is_empty() {
        entries.push((
            "#ffffff",
            "no x, y, z rows in this task: no polytope drawn".to_owned(),
        ));
    }
    legend(&mut doc, 32.0, 40.0 + side + 24.0, &entries);
    Ok(doc.finish())
}

fn fmt_q(q: &[f64]) -> String {
    let parts: Vec<String> = q.iter().map(|v| format!("{v:.3}")).collect();
    format!("({})", parts.join(", "))
}

/// The polytopes of a spatial arm at `q` on their own, seen from `view`: D_a0, D_av and
/// the gravity-biased set about the origin with a scale bar in m/s² (and with
/// `ellipsoids` the manipulability ellipsoids), and beside them the force polytope's edges
/// in N with its isotropic force.
///
/// # Errors
/// The analysis's error for a configuration the core refuses.
pub fn chain_polytopes_view(
    chain: &SerialChain,
    name: &str,
    q: &[f64],
    view: ViewDirection,
    options: ArmOptions,
) -> Result<String, FigureError> {
    let a = analyze_chain(chain, q, &[])?;
    let drawn = drawn_polytopes(chain, &a);
    let measures = a.measures();
    let p = Projection::of(view);
    let side = 440.0;
    let mut doc = Doc::new(
        2.0 * side + 72.0,
        40.0 + side + 32.0 + 16.0 * 5.0,
        &format!("{name}: acceleration and force polytopes at q = {q:?}"),
    );
    doc.text(
        24.0 + side / 2.0,
        24.0,
        "middle",
        &format!("{name}: accelerations at the tool"),
    );
    let world = |v: &[f64; 3]| DVec3::from_array(*v);
    let mut flat: Vec<[f64; 2]> = Vec::new();
    for f in drawn
        .zero
        .iter()
        .chain(&drawn.max_speed)
        .chain(&drawn.gravity_biased)
    {
        flat.extend(f.iter().map(|v| p.flat(world(v))));
    }
    let r0 = a.iso_accel_zero.radius;
    flat.push([-r0, -r0]);
    flat.push([r0, r0]);
    let fit = Fit::new(&flat, (24.0, 40.0, side));
    let far = flat.iter().map(|v| v[0].hypot(v[1])).fold(1e-9, f64::max);
    triad(&mut doc, &p, &fit, DVec3::ZERO, 0.5 * far, ["ẍ", "ÿ", "z̈"]);
    let mut faces = faces_of(&drawn, world);
    draw_faces(&mut doc, &mut faces, &p, &fit, "accelerations");
    // The r0 ball's outline (an orthographic projection of a sphere is a circle).
    let c = fit.page([0.0, 0.0]);
    doc.line(format!(
        r#"<circle id="r0" cx="{}" cy="{}" r="{}" data-radius="{r0}" fill="none" stroke="{ZERO}" stroke-width="1.5"/>"#,
        num(c[0]),
        num(c[1]),
        num(fit.k * r0)
    ));
    if options.ellipsoids {
        draw_ellipsoids(&mut doc, chain, &a, (DVec3::ZERO, 1.0), &p, &fit);
    }
    scale_bar(
        &mut doc,
        (32.0, 40.0 + side - 8.0),
        fit.k,
        "m/s²",
        "scale-acceleration",
    );
    // The force polytope: its edges, and the isotropic-force ball.
    let force = &measures.force;
    let left = 48.0 + side;
    doc.text(
        left + side / 2.0,
        24.0,
        "middle",
        "static tool forces the actuators hold (eq. 16)",
    );
    let fv: Vec<DVec3> = force
        .vertices
        .iter()
        .filter(|v| v.len() == 3)
        .map(|v| DVec3::new(v[0], v[1], v[2]))
        .collect();
    let f = force.iso_force;
    let mut fflat: Vec<[f64; 2]> = fv.iter().map(|v| p.flat(*v)).collect();
    fflat.push([-f, -f]);
    fflat.push([f, f]);
    let ffit = Fit::new(&fflat, (left, 40.0, side));
    let ffar = fflat.iter().map(|v| v[0].hypot(v[1])).fold(1e-9, f64::max);
    triad(
        &mut doc,
        &p,
        &ffit,
        DVec3::ZERO,
        0.5 * ffar,
        ["F_x", "F_y", "F_z"],
    );
    doc.line(format!(
        r#"<g id="force-polytope" stroke="{FORCE}" stroke-width="1.2" data-vertices="{}">"#,
        data_points(
            &fv.iter()
                .map(|v| [v.x, v.y, v.z])
                .collect::<Vec<[f64; 3]>>()
        )
    ));
    if fv.len() == force.vertices.len() {
        for [i, j] in &force.edges {
            let (x, y) = (ffit.page(p.flat(fv[*i])), ffit.page(p.flat(fv[*j])));
            doc.line(format!(
                r#"<line x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
                num(x[0]),
                num(x[1]),
                num(y[0]),
                num(y[1])
            ));
        }
    }
    doc.line("</g>");
    let c = ffit.page([0.0, 0.0]);
    doc.line(format!(
        r#"<circle id="iso-force" cx="{}" cy="{}" r="{}" data-radius="{f}" fill="none" stroke="{FORCE}" stroke-dasharray="4 3"/>"#,
        num(c[0]),
        num(c[1]),
        num(ffit.k * f)
    ));
    scale_bar(
        &mut doc,
        (left + 8.0, 40.0 + side - 8.0),
        ffit.k,
        "N",
        "scale-force",
    );
    let mut entries = vec![
        (ZERO, format!("D_a0 and r0 = {r0:.3} m/s² (zero velocity)")),
        (
            MAX_SPEED,
            format!(
                "D_av and rv = {:.3} m/s² (max velocity)",
                a.iso_accel_max_speed.radius
            ),
        ),
        (TOUCH, "gravity-biased set (dashed)".to_owned()),
        (
            FORCE,
            format!(
                "force polytope ({} vertices) and iso force = {f:.2} N (dashed circle)",
                force.vertices.len()
            ),
        ),
    ];
    if let Some(s) = measures.sigma_min_zero() {
        // A dashed swatch where the ellipses are drawn; a figure alone otherwise.
        let swatch = if options.ellipsoids {
            crate::planar::DASHED_ZERO
        } else {
            ""
        };
        entries.push((
            swatch,
            format!("σ_min(E0) = {s:.3} m/s², r0/σ_min = {:.2}", r0 / s),
        ));
    }
    legend(&mut doc, 32.0, 40.0 + side + 32.0, &entries);
    Ok(doc.finish())
}
