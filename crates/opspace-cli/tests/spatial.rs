//! The command line on spatial arms: URDF import, eval, map, and every bad URDF the review of the spatial core found
//! refused with one line naming the joint or link.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

mod common;
use common::opspace;

use serde_json::Value;

fn temp_file(name: &str, text: &str) -> String {
    let dir = common::scratch("spatial");
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

const PANDA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/robots/panda/panda.urdf"
);
const UR5: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/robots/ur5/ur5_robot.urdf"
);
const HOME: &str = "0,-0.785,0,-2.356,0,1.571,0.785";

#[test]
fn importing_then_evaluating_gives_the_numbers_of_evaluating_the_urdf() {
    for task in ["position", "pose"] {
        let (code, design, err) = opspace(&["import", PANDA, "--task", task]);
        assert_eq!(code, 0, "{err}");
        assert!(err.contains("tip link \"panda_hand_tcp\""), "{err}");
        assert!(
            err.contains("panda_finger_joint1") && err.contains("lumped into panda_link7"),
            "{err}"
        );
        let path = temp_file(&format!("panda-{task}.json"), &design);
        let (c1, from_json, e1) = opspace(&[
            "eval",
            &path,
            "--q",
            HOME,
            "--qd",
            "0.1,0.2,-0.3,0.4,0.5,-0.6,0.7",
        ]);
        let (c2, from_urdf, e2) = opspace(&[
            "eval",
            PANDA,
            "--task",
            task,
            "--q",
            HOME,
            "--qd",
            "0.1,0.2,-0.3,0.4,0.5,-0.6,0.7",
        ]);
        assert_eq!((c1, c2), (0, 0), "{e1} {e2}");
        assert_eq!(from_json, from_urdf, "{task}");
    }
}

#[test]
fn eval_of_a_chain_keeps_the_keys_with_the_chains_shapes() {
    let (code, out, err) = opspace(&["eval", PANDA, "--q", HOME]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let shape = |key: &str| {
        let rows = v[key].as_array().unwrap();
        (rows.len(), rows[0].as_array().map_or(0, Vec::len))
    };
    assert_eq!(shape("jacobian"), (3, 7));
    assert_eq!(shape("lambda"), (3, 3));
    assert_eq!(shape("e"), (3, 7));
    assert_eq!(shape("e_zero"), (3, 7));
    assert_eq!(shape("mass_matrix"), (7, 7));
    assert_eq!(shape("b_tilde_coriolis"), (7, 21));
    assert_eq!(shape("c_tilde_centrifugal"), (7, 7));
    assert_eq!(v["coordinates"], serde_json::json!(["x", "y", "z"]));
    assert!(v["iso_accel_zero"].as_f64().unwrap() > 0.0);
    assert!(!v["polytope_zero"].as_array().unwrap().is_empty());
    // The faces close the zonotope: every vertex lies on at least three faces, and each face
    // lies on the boundary (its vertices' projection on the face normal is the support).
    let faces = v["polytope_zero_faces"].as_array().unwrap();
    let vertices = v["polytope_zero"].as_array().unwrap();
    assert!(faces.len() >= 6);
    let point = |p: &Value| -> [f64; 3] { serde_json::from_value(p.clone()).unwrap() };
    for vert in vertices {
        let p = point(vert);
        let on = faces
            .iter()
            .filter(|f| {
                f.as_array().unwrap().iter().any(|q| {
                    let q = point(q);
                    (0..3).all(|k| (q[k] - p[k]).abs() <= 1e-9 * (1.0 + p[k].abs()))
                })
            })
            .count();
        assert!(on >= 3, "a vertex on {on} faces");
    }
    // The pose task: m = 6, the angular weight applied to E's angular rows.
    let (_, out, _) = opspace(&[
        "eval",
        PANDA,
        "--task",
        "pose",
        "--angular-weight",
        "0.5",
        "--q",
        HOME,
    ]);
    let v6: Value = serde_json::from_str(&out).unwrap();
    let e = &v6["e"];
    let e0 = &v6["e_zero"];
    let g0 = v6["gamma_zero"][0].as_f64().unwrap();
    let ratio = e0[4][0].as_f64().unwrap() / (e[4][0].as_f64().unwrap() * g0);
    assert!((ratio - 0.5).abs() < 1e-12, "{ratio}");
    // Continuous joints take their angle in --q, and the PUMA and UR5 presets evaluate.
    for (design, q) in [
        ("preset:puma-560", "0,0.785,3.14,0,0.785,0"),
        ("preset:ur5", "0,-1.17,1.2,-1.57,1.57,0"),
    ] {
        let (code, _, err) = opspace(&["eval", design, "--q", q]);
        assert_eq!(code, 0, "{design}: {err}");
    }
}

#[test]
fn map_summarises_a_chain_over_its_box_and_maps_a_joint_pair() {
    let (code, out, err) = opspace(&["map", UR5, "--summary", "--samples", "800"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["samples"], 800);
    let se = v["standard_error"]["mean_iso_accel_zero"].as_f64().unwrap();
    assert!(
        se > 0.0 && se < 0.1 * v["mean_iso_accel_zero"].as_f64().unwrap(),
        "{v}"
    );
    let (code, out, err) = opspace(&["map", PANDA, "--joints", "2,4", "--grid", "4x3"]);
    assert_eq!(code, 0, "{err}");
    let m: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(m["x_axis"], "panda_joint2");
    assert_eq!(m["y_axis"], "panda_joint4");
    assert_eq!(
        m["joints"],
        serde_json::json!([2, 4]),
        "joints count from 1"
    );
    let r0 = m["metrics"]["iso_accel_zero"].as_array().unwrap();
    assert_eq!((r0.len(), r0[0].as_array().unwrap().len()), (3, 4));
    // Cell (ix 2, iy 1) is eval at the home configuration with joints 2 and 4 there.
    let mut q: Vec<f64> = serde_json::from_value(m["at"].clone()).unwrap();
    q[1] = m["x"][2].as_f64().unwrap();
    q[3] = m["y"][1].as_f64().unwrap();
    let qs = q
        .iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(",");
    let (_, out, _) = opspace(&["eval", PANDA, "--q", &qs]);
    let e: Value = serde_json::from_str(&out).unwrap();
    // The map's cells come from the stack path, eval from the full analysis: the same
    // numbers to rounding.
    let (cell, one) = (
        r0[1][2].as_f64().unwrap(),
        e["iso_accel_zero"].as_f64().unwrap(),
    );
    assert!((cell - one).abs() <= 1e-9 * one, "{cell} vs {one}");
    for bad in ["1,9", "0,1"] {
        let (code, _, err) = opspace(&["map", PANDA, "--joints", bad]);
        assert_eq!(code, 2);
        assert!(
            err.lines().any(|l| l.starts_with("error: --joints:")),
            "{bad}: {err}"
        );
    }
    let (_, _, err) = opspace(&["map", PANDA, "--joints", "2,9"]);
    assert!(err.contains("numbered 1 to 7, got 2,9"), "{err}");
}

/// A two-joint arm; `edit` rewrites it into one bad URDF.
/// A two-joint arm in the x-z plane, both joints about y (shared with reliability.rs).
const ARM: &str = include_str!("fixtures/two-joint-arm.urdf");

#[test]
fn a_good_urdf_evaluates() {
    // Two parallel joints cannot accelerate the tool along all three axes: r0 = 0.
    let path = temp_file("arm.urdf", ARM);
    let (code, out, err) = opspace(&["eval", &path, "--q", "0.3,0.8"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["iso_accel_zero"].as_f64().unwrap(), 0.0);
    assert_eq!(v["singular"], true);
    // With a turntable under it and a hand past the elbow it reaches all three.
    let three = ARM
        .replace(
            r#"<link name="base"/>"#,
            r#"<link name="ground"/><link name="base"/><joint name="yaw" type="continuous"><parent link="ground"/><child link="base"/><axis xyz="0 0 1"/><limit effort="80" velocity="2"/></joint>"#,
        )
        .replace(
            "</robot>",
            r#"<link name="hand"/><joint name="wrist" type="fixed"><parent link="fore"/><child link="hand"/><origin xyz="0 0 0.3"/></joint></robot>"#,
        );
    let path = temp_file("arm3.urdf", &three);
    let (code, out, err) = opspace(&["eval", &path, "--q", "0.0,0.3,0.8"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert!(v["iso_accel_zero"].as_f64().unwrap() > 0.0, "{v}");
    assert_eq!(v["joints"], serde_json::json!(["yaw", "shoulder", "elbow"]));
}

#[test]
fn every_bad_urdf_is_one_line_naming_the_joint_or_link() {
    let cases: Vec<(&str, String, &[&str], &str)> = vec![
        ("not XML", "this is not xml".to_owned(), &[], "error: urdf:"),
        ("cut short", ARM[..ARM.len() / 2].to_owned(), &[], "error: urdf:"),
        ("unknown tip", ARM.to_owned(), &["--tip", "hand"], "error: tip: unknown link \"hand\""),
        ("floating", ARM.replace(r#"name="elbow" type="revolute""#, r#"name="elbow" type="floating""#), &[], "error: joint elbow: a floating joint"),
        ("planar", ARM.replace(r#"name="elbow" type="revolute""#, r#"name="elbow" type="planar""#), &[], "error: joint elbow: a planar joint"),
        ("zero axis", ARM.replacen(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 0 0"/>"#, 1), &[], "error: joint shoulder: the axis is zero"),
        ("NaN", ARM.replace(r#"<mass value="1.0"/>"#, r#"<mass value="nan"/>"#), &[], "error: link fore: mass"),
        ("infinity", ARM.replace(r#"<origin xyz="0 0 0.4"/>"#, r#"<origin xyz="0 inf 0.4"/>"#), &[], "error: joint elbow: origin xyz"),
        ("negative mass", ARM.replace(r#"<mass value="1.0"/>"#, r#"<mass value="-1.0"/>"#), &[], "error: link fore: mass: must not be negative"),
        ("not PSD", ARM.replace(r#"ixx="0.01" ixy="0""#, r#"ixx="0.01" ixy="0.5""#), &[], "error: link fore: inertia: the inertia tensor is not positive semi-definite"),
        ("triangle", ARM.replace(r#"izz="0.004""#, r#"izz="0.05""#), &[], "error: link upper: inertia: the principal moments"),
        ("two parents", ARM.replace("</robot>", r#"<joint name="extra" type="fixed"><parent link="base"/><child link="fore"/></joint></robot>"#), &[], "error: link fore: has two parents (joints elbow and extra)"),
        ("no effort", ARM.replace(r#"effort="20""#, r#"effort="0""#), &[], "error: joint elbow: no effort limit"),
        ("no velocity", ARM.replace(r#"velocity="4""#, r#"velocity="0""#), &[], "error: joint elbow: no velocity limit"),
        ("no limits", ARM.replace(r#"<limit lower="-2.5" upper="2.5" effort="20" velocity="4"/>"#, r#"<limit effort="20" velocity="4"/>"#), &[], "error: joint elbow: a revolute joint needs position limits"),
        ("singular", ARM.replace(r#"<mass value="1.0"/>"#, r#"<mass value="0"/>"#).replace(r#"ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.002""#, r#"ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0""#), &[], "error: joints[1] (elbow): the joint moves no mass"),
        ("undefined child", ARM.replace(r#"<child link="fore"/>"#, r#"<child link="forearm"/>"#), &[], "error: joint elbow: its child link \"forearm\" is not defined"),
        // Issue 24: what the importer used to accept without a word, and the parser's limits.
        ("duplicate joint", ARM.replace("</robot>", r#"<link name="hand"/><joint name="elbow" type="fixed"><parent link="fore"/><child link="hand"/></joint></robot>"#), &[], "error: joint elbow: is defined twice"),
        ("mimic on the chain", ARM.replace(r#"<limit lower="-2.5""#, r#"<mimic joint="shoulder"/><limit lower="-2.5""#), &[], "error: joint elbow: mimics joint \"shoulder\": a mimic joint on the chain is not an independent joint"),
        ("NaN quaternion", ARM.replace(r#"<robot name="arm">"#, r#"<robot name="arm" version="1.1">"#).replace(r#"<origin xyz="0 0 0.4"/>"#, r#"<origin xyz="0 0 0.4" quat_xyzw="nan 0 0 1"/>"#), &[], "error: urdf: line 6, column 81: joint \"elbow\": <origin quat_xyzw="),
        ("quaternion in 1.0", ARM.replace(r#"<origin xyz="0 0 0.4"/>"#, r#"<origin xyz="0 0 0.4" quat_xyzw="0 0 0 1"/>"#), &[], "error: urdf: line 6, column 81: joint \"elbow\": <origin quat_xyzw="),
        ("text after the robot", format!("{ARM}\nstray"), &[], "error: urdf: line 8, column 1: text after the root element's end"),
        ("deep nesting", ARM.replace("</robot>", &format!("{}{}</robot>", "<g>".repeat(13_500), "</g>".repeat(13_500))), &[], "error: urdf: line 7, column "),
        ("many elements", ARM.replace("</robot>", &format!("{}</robot>", "<g/>".repeat(3_000_000))), &[], "error: urdf: line 7, column "),
        ("unclosed elements", ARM.replace("</robot>", &"<g>".repeat(300_000)), &[], "error: urdf: line 7, column "),
    ];
    for (what, text, extra, want) in cases {
        let path = temp_file(&format!("bad-{}.urdf", what.replace(' ', "-")), &text);
        let mut args = vec!["eval", path.as_str(), "--q", "0.1,0.2"];
        args.extend_from_slice(extra);
        let (code, out, err) = opspace(&args);
        assert_eq!(code, 2, "{what}: {out}{err}");
        assert!(out.is_empty(), "{what}");
        assert_eq!(err.lines().count(), 1, "{what}: {err}");
        assert!(err.starts_with(want), "{what}: {err}");
        // The same through import.
        let mut args = vec!["import", path.as_str()];
        args.extend_from_slice(extra);
        let (code, _, err) = opspace(&args);
        assert_eq!(code, 2, "{what}");
        assert!(err.starts_with(want), "{what} (import): {err}");
    }
}

/// A chain of `revolute` revolute joints and then `fixed` fixed ones, each link 1 cm long.
fn long_chain(revolute: usize, fixed: usize) -> String {
    let mut text = String::from("<robot name=\"long\"><link name=\"l0\"/>\n");
    let inertial = r#"<inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>"#;
    for i in 1..=revolute + fixed {
        let kind = if i <= revolute { "revolute" } else { "fixed" };
        let axis = if i % 2 == 0 { "0 1 0" } else { "0 0 1" };
        text.push_str(&format!(
            "<link name=\"l{i}\">{inertial}</link><joint name=\"j{i}\" type=\"{kind}\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"{axis}\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/></joint>\n",
            i - 1
        ));
    }
    text.push_str("</robot>\n");
    text
}

#[test]
fn a_long_chain_is_imported_in_linear_time_and_a_chain_too_long_is_refused_by_its_tip() {
    // Issue 24: 20 000 joints took 10 s to import (a path from the root for every link) and
    // were refused only by the chain's own check at the end. One revolute joint and 19 999
    // fixed ones: `eval` took 19 s.
    let path = temp_file("long-fixed.urdf", &long_chain(1, 19_999));
    let (code, out, err) = opspace(&["eval", &path, "--q", "0.1"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["joints"], serde_json::json!(["j1"]));
    let path = temp_file("long-revolute.urdf", &long_chain(20_000, 0));
    let (code, _, err) = opspace(&["eval", &path, "--q", "0.1"]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with("error: tip: the chain from the root \"l0\" to the tip \"l20000\" has 20000 revolute, continuous or prismatic joints; a chain has at most 8"),
        "{err}"
    );
}

#[test]
fn actuators_given_by_the_design_replace_the_urdfs_and_fill_a_missing_effort() {
    // The elbow has no effort: refused alone, imported with its actuator given.
    let urdf = temp_file(
        "no-effort.urdf",
        &ARM.replace(r#"effort="20""#, r#"effort="0""#),
    );
    let given = temp_file(
        "actuators.json",
        r#"{"elbow": {"peak_torque": 30.0, "torque_at_max_speed": 20.0, "max_speed": 5.0}}"#,
    );
    let (code, out, err) = opspace(&["import", &urdf, "--actuators", &given]);
    assert_eq!(code, 0, "{err}");
    let d: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(d["joints"][1]["actuator"]["peak_torque"], 30.0);
    assert_eq!(d["joints"][1]["actuator"]["torque_at_max_speed"], 20.0);
    assert_eq!(
        d["joints"][0]["actuator"]["peak_torque"], 50.0,
        "the other keeps the URDF's"
    );
    let (code, _, err) = opspace(&["eval", &urdf, "--actuators", &given, "--q", "0.1,0.2"]);
    assert_eq!(code, 0, "{err}");
    // A name that is no chain joint, a bad actuator, a bad file: one line each.
    for (text, want) in [
        (
            r#"{"wrist": {"peak_torque": 1.0, "torque_at_max_speed": 1.0, "max_speed": 1.0}}"#,
            "error: actuators.wrist: names no joint of the chain",
        ),
        (
            r#"{"elbow": {"peak_torque": 10.0, "torque_at_max_speed": 20.0, "max_speed": 1.0}}"#,
            "error: joints[1] (elbow).actuator.torque_at_max_speed",
        ),
        (
            r#"{"elbow": {"peak": 10.0}}"#,
            "error: --actuators: elbow.peak: unknown field",
        ),
    ] {
        let bad = temp_file("bad-actuators.json", text);
        let good = temp_file("arm-with-efforts.urdf", ARM);
        let (code, _, err) = opspace(&["import", &good, "--actuators", &bad]);
        assert_eq!(code, 2, "{text}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with(want), "{err}");
    }
}

#[test]
fn eval_gives_the_ellipsoids_beside_the_polytope_and_the_force_polytope() {
    for (design, q, peaks) in [
        (
            "preset:khatib-burdick-1986-initial",
            "0.3,1.2",
            opspace::preset("khatib-burdick-1986-initial")
                .unwrap()
                .links
                .iter()
                .map(|l| l.actuator.peak_torque)
                .collect::<Vec<_>>(),
        ),
        (
            "preset:franka-panda",
            "0,-0.785,0,-2.356,0,1.571,0.785",
            opspace::model::chain_preset("franka-panda")
                .unwrap()
                .joints
                .iter()
                .map(|j| j.actuator.peak_torque)
                .collect(),
        ),
    ] {
        let (code, out, err) = opspace(&["eval", design, "--q", q]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let f = |k: &str| v[k].as_f64().unwrap();
        let n = peaks.len() as f64;
        // σ_min ≤ r ≤ √n σ_min, and the ratio is r / σ_min.
        let (s, r) = (f("sigma_min_zero"), f("iso_accel_zero"));
        assert!(
            s <= r * (1.0 + 1e-12) && r <= n.sqrt() * s * (1.0 + 1e-12),
            "{design}"
        );
        assert!((f("iso_accel_zero_over_sigma_min") - r / s).abs() < 1e-12 * r / s);
        let semi: Vec<f64> = v["manipulability_ellipsoid_zero"]["semi_axes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(semi.last().copied(), Some(s));
        assert!(
            (semi[0] - f("norm_e_zero")).abs() <= 1e-9 * semi[0],
            "‖E0‖ is the largest"
        );
        // The isotropic force by the closed form from eval's own J and g.
        let rows: Vec<Vec<f64>> = serde_json::from_value(v["jacobian"].clone()).unwrap();
        let g: Vec<f64> = v["gravity_torque"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let want = (0..peaks.len())
            .filter_map(|i| {
                let len = rows.iter().map(|r| r[i] * r[i]).sum::<f64>().sqrt();
                (len > 0.0).then(|| (peaks[i] - g[i].abs()) / len)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            (f("iso_force") - want).abs() <= 1e-9 * want,
            "{design}: {} vs {want}",
            f("iso_force")
        );
        assert!(
            v["force_polytope"].as_array().unwrap().len() >= 4,
            "{design}"
        );
        assert!(v["inertia_ellipsoid"]["semi_axes"].is_array());
    }
}

#[test]
fn a_spatial_arm_sweeps_its_torque_budget_into_a_folder_like_a_planar_one() {
    let dir = std::env::temp_dir().join(format!("opspace-chain-sweep-{}", std::process::id()));
    let out = dir.display().to_string();
    let (code, stdout, err) = opspace(&[
        "optimize",
        "preset:ur5",
        "--sweep-budget",
        "400:600:2",
        "--restarts",
        "0",
        "--max-iterations",
        "20",
        "--mark",
        "preset:ur5",
        "--out",
        &out,
    ]);
    assert_eq!(code, 0, "{err}");
    let printed: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(printed["budgets"], 2);
    let table: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.json")).unwrap()).unwrap();
    let points = table["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    assert_eq!(table["marks"].as_array().unwrap().len(), 1);
    for (p, b) in points.iter().zip([400.0, 600.0]) {
        let sum = p["sum_peak_torque"].as_f64().unwrap();
        assert!(sum <= b * (1.0 + 1e-9), "{sum} over {b}");
        // The budget's design is written, and it is the one the row reports.
        let file = dir.join(p["file"].as_str().unwrap());
        let d = opspace::model::JointsDesign::from_json(&std::fs::read_to_string(file).unwrap())
            .unwrap();
        let total: f64 = d.joints.iter().map(|j| j.actuator.peak_torque).sum();
        assert!((total - sum).abs() < 1e-9);
    }
    let a0 = |k: usize| points[k]["mean_iso_accel_zero"].as_f64().unwrap();
    assert!(
        a0(1) > a0(0),
        "more torque, more ā0: {} vs {}",
        a0(1),
        a0(0)
    );
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 + 1);
    // A budget no design meets is refused before any work, and a planar mark by name.
    let (code, _, err) = opspace(&[
        "optimize",
        "preset:ur5",
        "--sweep-budget",
        "1:2:2",
        "--out",
        &out,
    ]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: --sweep-budget:"), "{err}");
    let (code, _, err) = opspace(&[
        "optimize",
        "preset:ur5",
        "--sweep-budget",
        "400:600:2",
        "--mark",
        "preset:khatib-burdick-1986-initial",
        "--out",
        &out,
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--mark"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `opspace capability`: the CSV and the JSON hold the same rows; a row's best
/// configuration, evaluated on its own, gives the row's best r0 with the tool inside the
/// row's voxel; bad options are refused naming the option.
#[test]
fn a_capability_map_row_is_what_its_best_configuration_evaluates_to() {
    let csv = temp_file("cap.csv", "");
    let json = temp_file("cap.json", "");
    let args = |out: &str| {
        [
            "capability",
            "preset:ur5",
            "--samples",
            "6000",
            "--voxel",
            "0.1",
            "--seed",
            "4",
            "--out",
        ]
        .into_iter()
        .map(str::to_owned)
        .chain([out.to_owned()])
        .collect::<Vec<_>>()
    };
    for out in [&csv, &json] {
        let a = args(out);
        let (code, _, err) = opspace(&a.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(code, 0, "{err}");
        assert!(
            err.contains("voxels of 0.1 m reached by 6000 configurations"),
            "{err}"
        );
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header[..6],
        [
            "x",
            "y",
            "z",
            "count",
            "orientation_index",
            "best_iso_accel_zero"
        ]
    );
    assert_eq!(header.last(), Some(&"best_q6"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["columns"].as_array().unwrap().len(), header.len());
    let json_rows = doc["rows"].as_array().unwrap();
    assert_eq!(json_rows.len(), rows.len());
    let total: f64 = rows.iter().map(|r| r[3]).sum();
    assert_eq!(
        total as usize + doc["refused"].as_u64().unwrap() as usize,
        6000
    );
    let edge = doc["grid"]["edge"].as_f64().unwrap();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // The orientation index is a share of the 64 approach directions: at least one, and
    // no more than the voxel's configurations.
    for row in &rows {
        let share = row[col("orientation_index")];
        let directions = (share * 64.0).round();
        assert!((share * 64.0 - directions).abs() < 1e-9, "{share}");
        assert!(
            directions >= 1.0 && directions <= row[3].min(64.0),
            "{row:?}"
        );
    }
    for row in rows.iter().step_by(rows.len() / 5) {
        let q: Vec<String> = row[row.len() - 6..].iter().map(f64::to_string).collect();
        let (code, out, err) = opspace(&["eval", "preset:ur5", "--q", &q.join(",")]);
        assert_eq!(code, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        let r0 = v["iso_accel_zero"].as_f64().unwrap();
        assert!((r0 - row[col("best_iso_accel_zero")]).abs() <= 1e-9 * r0.max(1.0));
        assert!(row[col("worst_iso_accel_zero")] <= row[col("mean_iso_accel_zero")] + 1e-12);
        assert!(row[col("mean_iso_accel_zero")] <= r0 + 1e-12);
        for a in 0..3 {
            let p = v["tool_in_base"][a].as_f64().unwrap();
            assert!(
                (p - row[a]).abs() <= 0.5 * edge + 1e-12,
                "axis {a}: {p} vs {}",
                row[a]
            );
        }
    }
    for (bad, said) in [
        (vec!["--voxel", "-1"], "--voxel:"),
        (vec!["--samples", "0"], "--samples:"),
        (vec!["--cells", "0"], "--cells:"),
    ] {
        let mut a = vec!["capability", "preset:ur5", "--out", &csv];
        a.extend(bad);
        let (code, _, err) = opspace(&a);
        assert_ne!(code, 0);
        assert!(err.starts_with(&format!("error: {said}")), "{err}");
    }
    let (code, _, err) = opspace(&["capability", "preset:ur5", "--out", "map.txt"]);
    assert_ne!(code, 0);
    assert!(err.contains("--out"), "{err}");
}

/// `figure --view capability`: the slice's cells, read back from the SVG, are the
/// capability map's voxels of that plane with the same values; metres on the axes and a
/// colour bar with its unit.
#[test]
fn a_capability_slice_reads_back_as_the_maps_voxels() {
    let csv = temp_file("slice-map.csv", "");
    let svg = temp_file("slice.svg", "");
    let common = ["--samples", "6000", "--voxel", "0.1", "--seed", "4"];
    let mut a = vec!["capability", "preset:ur5", "--out", &csv];
    a.extend(common);
    assert_eq!(opspace(&a).0, 0);
    let mut a = vec![
        "figure",
        "preset:ur5",
        "--view",
        "capability",
        "--slice",
        "z=0.3",
        "--out",
        &svg,
    ];
    a.extend(common);
    let (code, _, err) = opspace(&a);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    let attr = |name: &str| -> String {
        let key = format!(" {name}=\"");
        let at = text.find(&key).unwrap_or_else(|| panic!("{name}")) + key.len();
        text[at..at + text[at..].find('"').unwrap()].to_owned()
    };
    assert!(
        text.contains(">x (m)<") && text.contains(">y (m)<"),
        "axes in metres"
    );
    assert!(
        text.contains("best r0 (m/s²)"),
        "a colour bar with its unit"
    );
    let at: f64 = attr("data-at").parse().unwrap();
    assert!((at - 0.3).abs() <= 0.05 + 1e-12);
    let cells: Vec<usize> = attr("data-cells")
        .split('x')
        .map(|v| v.parse().unwrap())
        .collect();
    let x0: Vec<f64> = attr("data-x")
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let y0: Vec<f64> = attr("data-y")
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let values: Vec<f64> = attr("data-values")
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(values.len(), cells[0] * cells[1]);
    // The map's rows of this plane, by cell.
    let map = std::fs::read_to_string(&csv).unwrap();
    let mut plane = std::collections::HashMap::new();
    let best_r0 = map
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|h| h == "best_iso_accel_zero")
        .unwrap();
    for line in map.lines().skip(1) {
        let row: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        if (row[2] - at).abs() < 1e-9 {
            let ix = ((row[0] - x0[0]) / x0[1]).round() as usize;
            let iy = ((row[1] - y0[0]) / y0[1]).round() as usize;
            plane.insert((ix, iy), row[best_r0]);
        }
    }
    assert!(!plane.is_empty());
    let mut reached = 0;
    for iy in 0..cells[1] {
        for ix in 0..cells[0] {
            let v = values[iy * cells[0] + ix];
            match plane.get(&(ix, iy)) {
                Some(best) => {
                    reached += 1;
                    assert_eq!(v, *best, "cell {ix},{iy}");
                }
                None => assert!(v.is_nan(), "cell {ix},{iy} reached by none"),
            }
        }
    }
    assert_eq!(reached, plane.len());
    let (code, _, err) = opspace(&[
        "figure",
        "preset:ur5",
        "--view",
        "capability",
        "--slice",
        "w=1",
        "--out",
        &svg,
    ]);
    assert_ne!(code, 0);
    assert!(err.starts_with("error: --slice:"), "{err}");
    let (code, _, err) = opspace(&[
        "figure",
        "preset:ur5",
        "--view",
        "capability",
        "--stat",
        "median",
        "--out",
        &svg,
    ]);
    assert_ne!(code, 0);
    assert!(err.starts_with("error: --stat:"), "{err}");
}

/// `--payload 3` at the Panda's tool point adds Jᵀ(0, 0, 9.81·3) to the gravity torque, J
/// the tool point's Jacobian `eval` prints; a tool point moved by `--tcp` moves the point
/// the figures are at; bad payload options are refused naming the option.
#[test]
fn a_payload_from_the_command_line_adds_j_transpose_m_g() {
    let eval = |extra: &[&str]| {
        let mut args = vec!["eval", "preset:franka-panda", "--q", HOME];
        args.extend_from_slice(extra);
        let (code, out, err) = opspace(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<Value>(&out).unwrap()
    };
    let vector = |v: &Value| -> Vec<f64> { serde_json::from_value(v.clone()).unwrap() };
    let bare = eval(&[]);
    let held = eval(&["--payload", "3"]);
    assert_eq!(held["payload"]["mass"], 3.0);
    assert!(bare["payload"].is_null());
    let j: Vec<Vec<f64>> = serde_json::from_value(bare["jacobian"].clone()).unwrap();
    let (g0, g1) = (
        vector(&bare["gravity_torque"]),
        vector(&held["gravity_torque"]),
    );
    for i in 0..7 {
        let want = g0[i] + j[2][i] * 9.81 * 3.0;
        assert!(
            (g1[i] - want).abs() < 1e-9 * want.abs().max(1.0),
            "joint {}",
            i + 1
        );
    }
    assert!(held["iso_accel_zero"].as_f64() < bare["iso_accel_zero"].as_f64());
    // The tool point 10 cm further along the tool's z axis.
    let moved = eval(&["--tcp", "0,0,0.1"]);
    let (p0, p1) = (
        vector(&bare["tool_in_base"]),
        vector(&moved["tool_in_base"]),
    );
    let r: Vec<Vec<f64>> = serde_json::from_value(bare["tool_rotation"].clone()).unwrap();
    for k in 0..3 {
        assert!(
            (p1[k] - (p0[k] + 0.1 * r[k][2])).abs() < 1e-12,
            "{p0:?} {p1:?}"
        );
    }
    for (args, want) in [
        (vec!["--payload", "-1"], "--payload:"),
        (
            vec!["--payload-com", "0,0,0.1"],
            "--payload-com: give the payload's mass",
        ),
        (
            vec!["--payload", "1", "--payload-com", "0,0"],
            "--payload-com: x,y,z",
        ),
        (
            vec!["--payload", "1", "--payload-inertia", "1,0.1,0.1"],
            "--payload-inertia: the principal moments",
        ),
        (vec!["--tcp", "0,0"], "--tcp: x,y,z"),
    ] {
        let mut all = vec!["eval", "preset:franka-panda", "--q", HOME];
        all.extend_from_slice(&args);
        let (code, _, err) = opspace(&all);
        assert_ne!(code, 0);
        assert!(err.contains(want), "{args:?}: {err}");
    }
    // A planar arm's tool point moves in its plane: 0.1 m further along the last link.
    let planar = |extra: &[&str]| {
        let mut args = vec![
            "eval",
            "preset:khatib-burdick-1986-initial",
            "--q",
            "0.3,1.2",
        ];
        args.extend_from_slice(extra);
        opspace(&args)
    };
    let (code, out, err) = planar(&[]);
    assert_eq!(code, 0, "{err}");
    let bare: Value = serde_json::from_str(&out).unwrap();
    let (code, out, err) = planar(&["--tcp", "0.1,0,0"]);
    assert_eq!(code, 0, "{err}");
    let moved: Value = serde_json::from_str(&out).unwrap();
    let (p0, p1) = (
        vector(&bare["tool_in_base"]),
        vector(&moved["tool_in_base"]),
    );
    let theta: f64 = 0.3 + 1.2;
    assert!(
        (p1[0] - (p0[0] + 0.1 * theta.cos())).abs() < 1e-12,
        "{p0:?} {p1:?}"
    );
    assert!(
        (p1[1] - (p0[1] + 0.1 * theta.sin())).abs() < 1e-12,
        "{p0:?} {p1:?}"
    );
    // Out of the plane: refused, naming the option and the entry.
    let (code, _, err) = planar(&["--tcp", "0,0,0.1"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("--tcp") && err.contains("leaves the plane"),
        "{err}"
    );
}

/// `--view payload`: each series' points are (kg, value) pairs that `eval --payload` gives
/// at the same configuration, and the largest payload it marks keeps r0 while a gram more
/// does not.
#[test]
fn the_payload_view_reads_back_as_eval_gives_it() {
    let dir = common::scratch("payload");
    let svg = dir.join("payload.svg");
    let (code, _, err) = opspace(&[
        "figure",
        "preset:franka-panda",
        "--view",
        "payload",
        "--q",
        HOME,
        "--masses",
        "0:6:4",
        "--keep-r0",
        "4",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let eval = |mass: f64| {
        let m = mass.to_string();
        let (code, out, err) =
            opspace(&["eval", "preset:franka-panda", "--q", HOME, "--payload", &m]);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<Value>(&out).unwrap()
    };
    for (series, key) in [
        ("r0", "iso_accel_zero"),
        ("rv", "iso_accel_max_speed"),
        ("iso-force", "iso_force"),
    ] {
        let line = doc
            .descendants()
            .find(|n| n.attribute("data-series") == Some(series))
            .unwrap();
        let points: Vec<[f64; 2]> = line
            .attribute("points")
            .unwrap()
            .split(' ')
            .map(|p| {
                let (a, b) = p.split_once(',').unwrap();
                [a.parse().unwrap(), b.parse().unwrap()]
            })
            .collect();
        assert_eq!(points.len(), 4);
        for [m, v] in points {
            let want = eval(m)[key].as_f64().unwrap();
            assert!(
                (v - want).abs() <= 1e-9 * want.abs().max(1.0),
                "{series} at {m} kg: {v} vs {want}"
            );
        }
    }
    let largest: f64 = doc
        .descendants()
        .find_map(|n| n.attribute("data-largest-payload"))
        .unwrap()
        .parse()
        .unwrap();
    assert!(eval(largest)["iso_accel_zero"].as_f64().unwrap() >= 4.0);
    assert!(eval(largest + 1e-3)["iso_accel_zero"].as_f64().unwrap() < 4.0);
    let (code, _, err) = opspace(&[
        "figure",
        "preset:ur5",
        "--view",
        "payload",
        "--masses",
        "3:1:4",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("--masses"), "{err}");
}
