//! The fields of a chain in the `joints` form: gravity; per joint its actuator, armature
//! and limits, a length scale that stretches the joint's origin offset, and the link it
//! moves (mass, centre of mass, inertia, and one factor that scales mass and inertia
//! together). Every number is a field as everywhere ([`crate::panels::fields`]): slider,
//! typed value, a marker and the message below a refused one.

use opspace::error::FieldPath;
use opspace::model::chain::{joint_field, link_field, JointSpec};
use opspace::model::JointsDesign;

use crate::panels::fields::{Field, FieldEditor, FieldsOutcome, Refusal};

/// A range from 0 to three times `v` (at least `floor`).
fn up_to(v: f64, floor: f64) -> std::ops::RangeInclusive<f64> {
    0.0..=(3.0 * v.abs()).max(floor)
}

/// A field of `path`, `label`, on `value` with the slider's `range`.
fn field<'a>(
    path: FieldPath,
    label: &str,
    value: &'a mut f64,
    range: std::ops::RangeInclusive<f64>,
) -> Field<'a> {
    Field {
        path,
        label: label.to_owned(),
        value,
        range,
    }
}

/// The fields of `d` (as loaded: `original`), edited in place.
pub(crate) fn joints_ui(
    fields: &mut FieldEditor,
    ui: &mut egui::Ui,
    d: &mut JointsDesign,
    original: &JointsDesign,
    refusal: Option<&Refusal>,
    out: &mut FieldsOutcome,
) {
    // Gravity: its magnitude along the loaded direction.
    let g0 = glam::DVec3::from_array(original.gravity);
    let mut g = glam::DVec3::from_array(d.gravity).length();
    let before = g;
    let gravity = vec![field(
        "gravity".into(),
        "gravity (m/s²)",
        &mut g,
        0.0..=20.0,
    )];
    fields.fields_ui(ui, "gravity", gravity, refusal, out);
    if g.to_bits() != before.to_bits() {
        let dir = if g0.length() > 0.0 {
            g0.normalize()
        } else {
            glam::DVec3::NEG_Z
        };
        d.gravity = (dir * g).to_array();
    }
    for (i, j) in d.joints.iter_mut().enumerate() {
        let Some(o) = original.joints.get(i) else {
            continue;
        };
        let header = if j.name.is_empty() {
            format!("joint {}", i + 1)
        } else {
            format!("joint {} {}", i + 1, j.name)
        };
        egui::CollapsingHeader::new(&header)
            .id_salt(("chain joint", i))
            .show(ui, |ui| {
                joint_ui(fields, ui, i, j, o, refusal, out);
            });
    }
}

/// The fields of joint `i` (as loaded: `o`) and of the link it moves; a length scale
/// stretches its origin offset from the loaded one, a mass scale its link's mass and
/// inertia together.
fn joint_ui(
    editor: &mut FieldEditor,
    ui: &mut egui::Ui,
    i: usize,
    j: &mut JointSpec,
    o: &JointSpec,
    refusal: Option<&Refusal>,
    out: &mut FieldsOutcome,
) {
    let grid = format!("joint {}", i + 1);
    let (name, link_name) = (j.name.clone(), j.link.name.clone());
    let at = |f: &str| joint_field(i, &name, f);
    let link_at = |f: &str| link_field(i, &name, &link_name, f);
    let o_len = glam::DVec3::from_array(o.origin.xyz).length();
    let mut scale = if o_len > 0.0 {
        glam::DVec3::from_array(j.origin.xyz).length() / o_len
    } else {
        1.0
    };
    let mut factor = if o.link.mass > 0.0 {
        j.link.mass / o.link.mass
    } else {
        1.0
    };
    let (scale0, factor0, peak0) = (scale, factor, j.actuator.peak_torque);
    let a = &mut j.actuator;
    let oa = &o.actuator;
    let driven = a.drive.is_some();
    let mut fields = Vec::new();
    // A drive's torques follow from it (the drive editor below shows them).
    if !driven {
        fields.push(field(
            at("actuator.peak_torque"),
            "peak torque (N·m)",
            &mut a.peak_torque,
            up_to(oa.peak_torque, 1.0),
        ));
        fields.push(field(
            at("actuator.torque_at_max_speed"),
            "torque at max speed (N·m)",
            &mut a.torque_at_max_speed,
            up_to(oa.torque_at_max_speed, 1.0),
        ));
    }
    fields.extend([
        field(
            at("actuator.max_speed"),
            "max speed (rad/s)",
            &mut a.max_speed,
            up_to(oa.max_speed, 1.0),
        ),
        field(
            at("armature"),
            if driven {
                "armature besides the drive's (kg·m²)"
            } else {
                "armature (kg·m²)"
            },
            &mut j.armature,
            up_to(o.armature, 0.5),
        ),
    ]);
    if let Some([lo, hi]) = j.limits.as_mut() {
        let tau = std::f64::consts::TAU;
        fields.push(field(at("limits[0]"), "lower limit", lo, -tau..=tau));
        fields.push(field(at("limits[1]"), "upper limit", hi, -tau..=tau));
    }
    if o_len > 0.0 {
        fields.push(field(
            at("origin"),
            &format!("length scale (× {o_len:.3} m)"),
            &mut scale,
            0.0..=3.0,
        ));
    }
    editor.fields_ui(ui, &grid, fields, refusal, out);
    // The torque at max speed follows a peak moved below it.
    if a.peak_torque.to_bits() != peak0.to_bits() {
        a.torque_at_max_speed = a.torque_at_max_speed.min(a.peak_torque);
    }
    crate::panels::drive::drive_ui(ui, &at("actuator"), a, out, |_| {});
    if scale.to_bits() != scale0.to_bits() {
        j.origin.xyz = o.origin.xyz.map(|x| x * scale);
    }
    let link = &mut j.link;
    let ol = &o.link;
    ui.label(format!("link {}", link.name));
    let mut fields = Vec::new();
    if ol.mass > 0.0 {
        fields.push(field(
            link_at("mass and inertia scale"),
            "mass and inertia scale (×)",
            &mut factor,
            0.0..=5.0,
        ));
    }
    let inertia = &mut link.inertia;
    fields.push(field(
        link_at("mass"),
        "link mass (kg)",
        &mut link.mass,
        up_to(ol.mass, 1.0),
    ));
    for (k, (axis, v)) in ["x", "y", "z"].iter().zip(link.com.iter_mut()).enumerate() {
        fields.push(field(
            link_at(&format!("com[{k}]")),
            &format!("centre of mass {axis} (m)"),
            v,
            -1.0..=1.0,
        ));
    }
    for (label, v, o) in [
        ("ixx", &mut inertia.ixx, ol.inertia.ixx),
        ("ixy", &mut inertia.ixy, ol.inertia.ixy),
        ("ixz", &mut inertia.ixz, ol.inertia.ixz),
        ("iyy", &mut inertia.iyy, ol.inertia.iyy),
        ("iyz", &mut inertia.iyz, ol.inertia.iyz),
        ("izz", &mut inertia.izz, ol.inertia.izz),
    ] {
        let bound = (3.0 * o.abs()).max(0.1);
        fields.push(field(
            link_at(&format!("inertia.{label}")),
            &format!("inertia {label} (kg·m²)"),
            v,
            -bound..=bound,
        ));
    }
    editor.fields_ui(ui, &grid, fields, refusal, out);
    if factor.to_bits() != factor0.to_bits() {
        link.mass = ol.mass * factor;
        link.inertia = ol.inertia.scaled(factor);
    }
}
