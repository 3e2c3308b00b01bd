//! A planar arm's tool point off the end of its last link: where it is, what a payload held
//! there does, and that every path (the chain, the closed forms, the maps) puts it in the
//! same place, against derivations written out here.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use opspace::analysis::analyze_closed_form;
use opspace::dynamics::kinematics::{arm_elbow, forward, inverse_tool_two_link, Elbow};
use opspace::model::{FrameSpec, InertiaSpec, PayloadSpec};
use opspace::workspace::{map, summary, MapRequest, Space};
use opspace::{analyze, preset, Arm, DesignError};

fn tool(x: f64, y: f64, turn: f64) -> Option<FrameSpec> {
    Some(FrameSpec {
        xyz: [x, y, 0.0],
        rpy: [0.0, 0.0, turn],
    })
}

#[test]
fn the_tool_point_is_the_links_end_plus_the_offset_turned_with_the_last_link() {
    let mut d = preset("planar-3r-orientation").unwrap();
    d.tool = tool(0.1, -0.05, 0.3);
    let arm = Arm::try_new(&d).unwrap();
    let q = [0.4, -0.9, 1.3];
    // Written out: the links' end, then (0.1, −0.05) in the last link's frame.
    let (mut x, mut y, mut theta) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (l, qi) in d.links.iter().zip(q) {
        theta += qi;
        x += l.length * theta.cos();
        y += l.length * theta.sin();
    }
    let want = [
        x + 0.1 * theta.cos() + 0.05 * theta.sin(),
        y + 0.1 * theta.sin() - 0.05 * theta.cos(),
    ];
    let a = analyze(&arm, &q, &[]).unwrap();
    let got = a.placement.tool_in_plane();
    assert!((got[0] - want[0]).abs() < 1e-14 && (got[1] - want[1]).abs() < 1e-14);
    let pose = forward(&arm, &q).tool_in_base();
    // Drawn: the link's end, then the tool point.
    let drawn = opspace::dynamics::kinematics::drawn_points(&arm, &q);
    assert_eq!(drawn.len(), 5);
    assert!((drawn[3][0] - x).abs() < 1e-14 && (drawn[3][1] - y).abs() < 1e-14);
    assert_eq!(drawn[4], pose);
    assert!((pose[0] - want[0]).abs() < 1e-14 && (pose[1] - want[1]).abs() < 1e-14);
    // J of the tool point by central differences of the written-out point.
    let point = |q: &[f64]| forward(&arm, q).tool_in_base();
    for j in 0..3 {
        let h = 1e-6;
        let (mut up, mut down) = (q, q);
        up[j] += h;
        down[j] -= h;
        for r in 0..2 {
            let fd = (point(&up)[r] - point(&down)[r]) / (2.0 * h);
            assert!((a.model.jacobian[(r, j)] - fd).abs() < 1e-8, "J[{r},{j}]");
        }
    }
}

#[test]
fn h_is_the_tool_points_acceleration_at_zero_joint_acceleration() {
    let mut d = preset("planar-3r-orientation").unwrap();
    d.tool = tool(0.15, 0.08, -0.7);
    let arm = Arm::try_new(&d).unwrap();
    let (q, qd) = ([0.2, 1.1, -0.6], [0.9, -1.4, 2.0]);
    let a = analyze(&arm, &q, &qd).unwrap();
    // The second difference of the tool point along q + t q̇ is J̇q̇ at t = 0.
    let at = |t: f64| {
        let qt: Vec<f64> = q.iter().zip(qd).map(|(p, v)| p + t * v).collect();
        forward(&arm, &qt).tool_in_base()
    };
    let h = 1e-4;
    for r in 0..2 {
        let fd = (at(h)[r] - 2.0 * at(0.0)[r] + at(-h)[r]) / (h * h);
        assert!(
            (a.jdot_qdot[r] - fd).abs() < 1e-5,
            "h[{r}]: {} vs {fd}",
            a.jdot_qdot[r]
        );
    }
    let closed = analyze_closed_form(&arm, &q, &qd).unwrap();
    for r in 0..3 {
        assert!((a.jdot_qdot[r] - closed.jdot_qdot[r]).abs() < 1e-12);
    }
}

#[test]
fn a_payload_sits_at_the_tool_point_in_the_tools_frame() {
    // One link of 1 m, the tool 0.2 m beyond its end and turned a quarter turn; 1 kg held
    // 0.1 m along the tool's x, which is the link's y: at (1.2, 0.1) in the link's frame.
    let mut d = preset("planar-3r-orientation").unwrap();
    d.links.truncate(1);
    d.links[0].length = 1.0;
    d.task.orientation = false;
    d.workspace = None;
    d.tool = tool(0.2, 0.0, std::f64::consts::FRAC_PI_2);
    let bare = Arm::try_new(&d).unwrap();
    d.payload = Some(PayloadSpec {
        mass: 1.0,
        com: [0.1, 0.0, 0.0],
        inertia: InertiaSpec::default(),
    });
    let held = Arm::try_new(&d).unwrap();
    // τ_g = m g x of the held point: x = 1.2 at q = 0, −0.1 at q = π/2.
    for (q, x) in [(0.0, 1.2), (std::f64::consts::FRAC_PI_2, -0.1)] {
        let a = analyze(&bare, &[q], &[]).unwrap();
        let b = analyze(&held, &[q], &[]).unwrap();
        let added = b.gravity_torque[0] - a.gravity_torque[0];
        assert!((added - 9.81 * x).abs() < 1e-12, "q = {q}: {added}");
    }
}

#[test]
fn no_offset_gives_todays_numbers_bit_for_bit() {
    for name in ["khatib-burdick-1986-initial", "planar-3r-orientation"] {
        let d = preset(name).unwrap();
        let mut zero = d.clone();
        zero.tool = tool(0.0, 0.0, 0.0);
        let (a, b) = (Arm::try_new(&d).unwrap(), Arm::try_new(&zero).unwrap());
        let q: Vec<f64> = (0..a.dof()).map(|i| 0.3 + 0.5 * i as f64).collect();
        let x = analyze(&a, &q, &[]).unwrap();
        let y = analyze(&b, &q, &[]).unwrap();
        assert_eq!(x.iso_accel_zero.radius, y.iso_accel_zero.radius);
        assert_eq!(x.iso_accel_max_speed.radius, y.iso_accel_max_speed.radius);
        assert_eq!(x.model.jacobian, y.model.jacobian);
        let s = |arm: &Arm| summary(arm, Space::default_for(arm), [32, 32]).unwrap();
        assert_eq!(s(&a), s(&b));
    }
}

#[test]
fn a_two_link_cartesian_map_puts_the_tool_point_at_each_cell() {
    let mut d = preset("khatib-burdick-1986-initial").unwrap();
    d.tool = tool(0.1, 0.12, 0.0);
    // Both elbows inside the box (the paper's box keeps q2 ≥ 0).
    d.workspace = None;
    let arm = Arm::try_new(&d).unwrap();
    for elbow in [Elbow::Positive, Elbow::Negative] {
        let req = MapRequest::cartesian(24, 24, elbow);
        let map = map(&arm, &req).unwrap();
        let mut reached = 0;
        for iy in 0..24 {
            for ix in 0..24 {
                let k = iy * 24 + ix;
                let Some(q) = map.configuration(k) else {
                    continue;
                };
                if map.samples[k].is_none() {
                    continue;
                }
                reached += 1;
                let p = forward(&arm, &q).tool_in_base();
                assert!((p[0] - map.x[ix]).abs() < 1e-9 && (p[1] - map.y[iy]).abs() < 1e-9);
                assert_eq!(arm_elbow(&arm, &q), elbow);
                // The cell's figures are the general path's at that configuration.
                let full = analyze(&arm, &q, &[]).unwrap();
                let s = map.samples[k].as_ref().unwrap();
                let rel = (s.iso_accel_zero - full.iso_accel_zero.radius).abs()
                    / full.iso_accel_zero.radius.max(1e-300);
                assert!(
                    rel < 1e-11,
                    "r0 {} vs {}",
                    s.iso_accel_zero,
                    full.iso_accel_zero.radius
                );
            }
        }
        assert!(reached > 100, "{reached} cells");
    }
    // The explorer's drag: the tool point goes where it is asked, on the same elbow.
    let q = inverse_tool_two_link(&arm, [0.4, 0.5], Elbow::Negative).unwrap();
    let p = forward(&arm, &q).tool_in_base();
    assert!((p[0] - 0.4).abs() < 1e-12 && (p[1] - 0.5).abs() < 1e-12);
}

#[test]
fn a_tool_out_of_the_plane_is_refused_naming_its_entry() {
    for (xyz, rpy, field) in [
        ([0.1, 0.0, 0.2], [0.0; 3], "tool.xyz[2]"),
        ([0.1, 0.0, 0.0], [0.3, 0.0, 0.0], "tool.rpy[0]"),
        ([0.1, 0.0, 0.0], [0.0, -0.1, 0.0], "tool.rpy[1]"),
    ] {
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        d.tool = Some(FrameSpec { xyz, rpy });
        let e = Arm::try_new(&d).unwrap_err();
        assert!(matches!(e, DesignError::Invalid { .. }), "{e}");
        assert_eq!(e.field().to_string(), field, "{e}");
    }
    let mut d = preset("khatib-burdick-1986-initial").unwrap();
    d.tool = tool(f64::NAN, 0.0, 0.0);
    let e = Arm::try_new(&d).unwrap_err();
    assert_eq!(e.field().to_string(), "tool.xyz[0]", "{e}");
}

#[test]
fn a_design_with_a_tool_reads_back_as_written() {
    let mut d = preset("khatib-burdick-1986-optimized").unwrap();
    d.tool = tool(0.05, -0.02, 0.25);
    let text = serde_json::to_string(&d).unwrap();
    assert!(text.contains("\"tool\""));
    let back: opspace::Design = serde_json::from_str(&text).unwrap();
    assert_eq!(back, d);
    // No tool, no key: today's files are unchanged.
    let plain = serde_json::to_string(&preset("khatib-burdick-1986-optimized").unwrap()).unwrap();
    assert!(!plain.contains("\"tool\""));
}
