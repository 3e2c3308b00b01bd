//! End-to-end tests of the `opspace` binary: JSON out, clear errors in.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

mod common;
use common::opspace;

use serde_json::Value;

fn ok_json(args: &[&str]) -> Value {
    let (code, out, err) = opspace(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"))
}

fn temp_file(name: &str, text: &str) -> String {
    let dir = common::scratch("cli");
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn presets_round_trip_through_files() {
    let names = ok_json(&["presets"]);
    for name in names.as_array().unwrap() {
        let name = name.as_str().unwrap();
        let (code, text, _) = opspace(&["preset", name]);
        assert_eq!(code, 0);
        let path = temp_file(&format!("{name}.json"), &text);
        // A spatial robot opens at its home configuration; the planar ones at the paper's.
        let design: Value = serde_json::from_str(&text).unwrap();
        let q = match design.get("home") {
            Some(home) => home
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap().to_string())
                .collect::<Vec<_>>()
                .join(","),
            None if name.contains("3r") => "0.1,0.5,-0.3".to_owned(),
            None => "0.3,1.2".to_owned(),
        };
        let (code, out, err) = opspace(&["eval", &path, "--q", &q]);
        assert_eq!(code, 0, "{name}: {err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        assert!(v["iso_accel_zero"].as_f64().unwrap() > 0.0, "{name}");
    }
}

#[test]
fn eval_prints_every_documented_key_with_reference_values() {
    let v = ok_json(&[
        "eval",
        "preset:khatib-burdick-1986-initial",
        "--q",
        "0.3,1.2",
        "--qd",
        "1,-1",
    ]);
    for key in [
        "jacobian",
        "mass_matrix",
        "gravity_torque",
        "lambda",
        "jdot_qdot",
        "b_tilde_coriolis",
        "c_tilde_centrifugal",
        "gamma_zero",
        "gamma_max_speed",
        "e_zero",
        "e_max_speed",
        "iso_accel_zero",
        "iso_accel_max_speed",
        "norm_e_zero",
        "cond_e_zero",
        "norm_e_max_speed",
        "cond_e_max_speed",
        "local_cost",
        "polytope_zero",
        "polytope_max_speed",
    ] {
        assert!(!v[key].is_null(), "{key} missing");
    }
    assert!((v["iso_accel_zero"].as_f64().unwrap() - 40.87983827957162).abs() < 1e-9);
    assert!((v["iso_accel_max_speed"].as_f64().unwrap() - 20.07035505360896).abs() < 1e-8);
    assert!((v["b_tilde_coriolis"][0][0].as_f64().unwrap() - 7.607608781919007).abs() < 1e-8);
    assert_eq!(v["polytope_zero"].as_array().unwrap().len(), 4);
    // h = J̇q̇ at q̇ = (1, −1): the second link does not turn, so h = −l1 (c1, s1).
    assert!((v["jdot_qdot"][0].as_f64().unwrap() + 0.5 * 0.3f64.cos()).abs() < 1e-12);
}

#[test]
fn singular_configuration_reports_zero_radius_and_nulls() {
    let v = ok_json(&["eval", "preset:khatib-burdick-1986-initial", "--q", "0.3,0"]);
    assert_eq!(v["singular"], Value::Bool(true));
    assert_eq!(v["iso_accel_zero"].as_f64().unwrap(), 0.0);
    assert!(v["lambda"].is_null() && v["cond_e_zero"].is_null());
}

#[test]
fn map_json_csv_and_summary() {
    let v = ok_json(&["map", "preset:khatib-burdick-1986-initial", "--grid", "8x6"]);
    let r0 = v["metrics"]["iso_accel_zero"].as_array().unwrap();
    assert_eq!(r0.len(), 6);
    assert_eq!(r0[0].as_array().unwrap().len(), 8);
    let (code, csv, _) = opspace(&[
        "map",
        "preset:khatib-burdick-1986-initial",
        "--grid",
        "4x3",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0);
    assert_eq!(csv.lines().count(), 1 + 12);
    assert!(csv.starts_with("ix,iy,q1,q2,iso_accel_zero"), "{csv}");
    let s = ok_json(&[
        "map",
        "preset:khatib-burdick-1986-initial",
        "--grid",
        "64x64",
        "--space",
        "cartesian",
        "--summary",
    ]);
    for key in [
        "mean_iso_accel_zero",
        "mean_iso_accel_max_speed",
        "global_cost",
        "samples",
    ] {
        assert!(!s[key].is_null(), "{key}");
    }
    let c = ok_json(&[
        "map",
        "preset:khatib-burdick-1986-initial",
        "--grid",
        "10x10",
        "--space",
        "cartesian",
    ]);
    assert!(
        c["metrics"]["iso_accel_zero"][0][0].is_null(),
        "a corner is out of reach"
    );
}

#[test]
fn optimize_writes_a_feasible_better_design() {
    let out = std::env::temp_dir().join(format!("opspace-opt-{}.json", std::process::id()));
    let out_s = out.display().to_string();
    let v = ok_json(&[
        "optimize",
        "preset:khatib-burdick-1986-initial",
        "--out",
        &out_s,
        "--torque-budget",
        "742",
    ]);
    for key in [
        "iterations",
        "cost_before",
        "cost_after",
        "mean_iso_accel_zero_before",
        "mean_iso_accel_zero_after",
        "mean_iso_accel_max_speed_before",
        "mean_iso_accel_max_speed_after",
        "sum_peak_torque",
        "constraint_violation",
        "seconds",
    ] {
        assert!(!v[key].is_null(), "{key}");
    }
    assert!(v["cost_after"].as_f64().unwrap() < v["cost_before"].as_f64().unwrap());
    assert_eq!(v["constraint_violation"].as_f64().unwrap(), 0.0);
    assert!(v["sum_peak_torque"].as_f64().unwrap() <= 742.0 + 1e-6);
    let written = std::fs::read_to_string(&out).unwrap();
    let (code, _, err) = opspace(&["eval", &out_s, "--q", "0.3,1.2"]);
    assert_eq!(code, 0, "{err}: {written}");
}

#[test]
fn bad_input_exits_nonzero_with_one_message_naming_the_field() {
    let good = opspace(&["preset", "khatib-burdick-1986-initial"]).1;
    let cases: Vec<(String, &str)> = vec![
        ("{ not json".to_owned(), "line 1"),
        (
            good.replacen("\"mass\"", "\"colour\": 1, \"mass\"", 1),
            "colour",
        ),
        (good.replacen("\"mass\": 12.5,", "", 1), "mass"),
        (
            good.replacen("\"mass\": 12.5", "\"mass\": NaN", 1),
            "links[0].mass",
        ),
        (
            good.replacen("\"length\": 0.5", "\"length\": -0.5", 1),
            "links[0].length",
        ),
        (
            good.replacen("\"mass\": 9.5", "\"mass\": 0", 1),
            "links[1].mass",
        ),
        (
            good.replacen("\"inertia\": 1.602", "\"inertia\": -1", 1),
            "links[0].inertia",
        ),
        (
            good.replacen(
                "\"torque_at_max_speed\": 350.0",
                "\"torque_at_max_speed\": 600.0",
                1,
            ),
            "links[0].actuator.torque_at_max_speed",
        ),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let path = temp_file(&format!("bad-{i}.json"), text);
        let (code, out, err) = opspace(&["eval", &path, "--q", "0.3,1.2"]);
        assert_ne!(code, 0, "case {i} accepted");
        assert!(out.is_empty(), "case {i} printed {out}");
        assert_eq!(err.trim().lines().count(), 1, "case {i}: {err}");
        assert!(
            err.contains(needle),
            "case {i}: {err:?} should name {needle}"
        );
        assert!(!err.contains("panicked"), "case {i}: {err}");
    }
    // Each refused, the message naming what to fix.
    let paper = "preset:khatib-burdick-1986-initial";
    for (args, needles) in [
        (vec!["eval", paper, "--q", "0.3"], vec!["--q", "expected 2"]),
        (vec!["eval", paper, "--q", "0.3,abc"], vec!["--q"]),
        (vec!["map", paper, "--grid", "0x5"], vec!["--grid"]),
        (
            vec![
                "map",
                "preset:planar-3r-orientation",
                "--space",
                "cartesian",
                "--grid",
                "4x4",
            ],
            vec!["space"],
        ),
        (vec!["preset", "nope"], vec!["khatib-burdick-1986-initial"]),
        (
            vec![
                "optimize",
                paper,
                "--out",
                "/tmp/x.json",
                "--torque-budget",
                "10",
            ],
            vec!["--torque-budget", "infeasible"],
        ),
    ] {
        let (code, _, err) = opspace(&args);
        assert_ne!(code, 0, "{args:?}");
        assert!(needles.iter().all(|n| err.contains(n)), "{args:?}: {err}");
    }
}

#[test]
fn every_workspace_average_uses_one_sampling_and_says_which() {
    // A usability finding: `map --summary` said 32.07 (joint grid) where the explorer said 38.43 and
    // the reproduction 38.5 (Cartesian grid); global_cost_before was 0.936 or 0.214 for
    // the same design depending on the objective.
    // With no other flag: the reproduction's sampling and grid.
    let s = ok_json(&["map", "preset:khatib-burdick-1986-initial", "--summary"]);
    assert_eq!(s["space"], "cartesian");
    assert_eq!(s["grid"], serde_json::json!([256, 256]));
    // docs/reproduction.md: ā0 38.5, āv 19.5 on the 256² Cartesian grid.
    assert!(
        (s["mean_iso_accel_zero"].as_f64().unwrap() - 38.5).abs() < 0.05,
        "{s}"
    );
    assert!(
        (s["mean_iso_accel_max_speed"].as_f64().unwrap() - 19.5).abs() < 0.05,
        "{s}"
    );
    // The joint grid is there by flag, and labelled.
    let j = ok_json(&[
        "map",
        "preset:khatib-burdick-1986-initial",
        "--summary",
        "--space",
        "joint",
    ]);
    assert_eq!(j["space"], "joint");
    let mut before = Vec::new();
    for objective in ["paper-cost", "iso-accel"] {
        let out = std::env::temp_dir().join(format!(
            "opspace-one-{objective}-{}.json",
            std::process::id()
        ));
        let v = ok_json(&[
            "optimize",
            "preset:khatib-burdick-1986-initial",
            "--out",
            &out.display().to_string(),
            "--objective",
            objective,
            "--max-iterations",
            "3",
        ]);
        assert_eq!(v["summary_space"], "cartesian");
        before.push((
            v["global_cost_before"].as_f64().unwrap(),
            v["mean_iso_accel_zero_before"].as_f64().unwrap(),
        ));
    }
    assert_eq!(
        before[0], before[1],
        "the same design's figures, whatever the objective"
    );
    assert!((before[0].1 - s["mean_iso_accel_zero"].as_f64().unwrap()).abs() < 1e-12);
}

#[test]
fn figure_writes_the_arm_view_as_svg_holding_evals_polytope() {
    let dir = common::scratch("figure");
    let path = dir.join("arm.svg");
    let shown = path.display().to_string();
    let design = "preset:khatib-burdick-1986-initial";
    let run = opspace;
    let (code, _, err) = run(&["figure", design, "--q", "0.3,1.2", "--out", &shown]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("the SVG is XML");
    let by_id = |id: &str| {
        doc.descendants()
            .find(|n| n.attribute("id") == Some(id))
            .unwrap_or_else(|| panic!("no #{id}"))
    };
    let drawn: Vec<[f64; 2]> = by_id("polytope-zero")
        .attribute("points")
        .unwrap()
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            [x.parse().unwrap(), y.parse().unwrap()]
        })
        .collect();
    let v = ok_json(&["eval", design, "--q", "0.3,1.2"]);
    let want: Vec<[f64; 2]> = v["polytope_zero"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect();
    assert_eq!(drawn.len(), want.len());
    for w in &want {
        assert!(
            drawn
                .iter()
                .any(|d| (d[0] - w[0]).abs() < 1e-9 && (d[1] - w[1]).abs() < 1e-9),
            "{w:?} not drawn: {drawn:?}"
        );
    }
    // The circle of r0, the axes' units and the legend are there too.
    let r0: f64 = by_id("r0").attribute("r").unwrap().parse().unwrap();
    assert!((r0 - v["iso_accel_zero"].as_f64().unwrap()).abs() < 1e-12);
    assert!(text.contains(">x (m)<") && text.contains(">y (m)<"));
    assert!(by_id("legend").children().count() > 0);
    // A format not written is refused in one line, and nothing is written.
    let pdf = dir.join("arm.pdf").display().to_string();
    let (code, _, err) = run(&["figure", design, "--q", "0.3,1.2", "--out", &pdf]);
    assert_ne!(code, 0);
    assert!(
        err.contains("--out") && err.trim().lines().count() == 1,
        "{err}"
    );
    assert!(!dir.join("arm.pdf").exists());
    // The PNG of the same view, at the width asked for.
    let png = dir.join("arm.png");
    let (code, _, err) = run(&[
        "figure",
        design,
        "--q",
        "0.3,1.2",
        "--width",
        "800",
        "--out",
        &png.display().to_string(),
    ]);
    assert_eq!(code, 0, "{err}");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), 800);
}

#[test]
fn figure_draws_the_papers_figs_5_and_6_side_by_side_on_one_scale() {
    let dir = common::scratch("figs56");
    let path = dir.join("figs.svg");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_opspace"))
        .args([
            "figure",
            "preset:khatib-burdick-1986-initial",
            "--view",
            "workspace",
            "--beside",
            "preset:khatib-burdick-1986-optimized",
            "--out",
            &path.display().to_string(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("the SVG is XML");
    for (i, name) in [
        "khatib-burdick-1986-initial",
        "khatib-burdick-1986-optimized",
    ]
    .iter()
    .enumerate()
    {
        let group = doc
            .descendants()
            .find(|n| n.attribute("id") == Some(&format!("design-{i}")))
            .unwrap();
        let arm = opspace::Arm::try_new(&opspace::preset(name).unwrap()).unwrap();
        let home = opspace::preset_home(name).unwrap();
        let configs = opspace::workspace::overview_configurations(&arm, 7, &home);
        let radii: Vec<f64> = group
            .descendants()
            .filter(|n| n.attribute("class") == Some("r0"))
            .map(|n| n.attribute("r").unwrap().parse().unwrap())
            .collect();
        assert_eq!(radii.len(), configs.len(), "{name}");
        for (r, q) in radii.iter().zip(&configs) {
            let want = opspace::analyze(&arm, q, &[])
                .unwrap()
                .iso_accel_zero
                .radius;
            assert!((r - want).abs() <= 1e-12 * want, "{name}: {r} vs {want}");
        }
    }
    // One transform scale for every cell of both panels: the same acceleration scale.
    let scales: std::collections::BTreeSet<String> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("cell"))
        .map(|n| {
            let t = n.attribute("transform").unwrap();
            t[t.find("scale(").unwrap()..].to_owned()
        })
        .collect();
    assert_eq!(scales.len(), 1, "{scales:?}");
}

#[test]
fn figure_writes_every_view_of_a_spatial_arm_and_a_heatmaps_map_as_csv() {
    let dir = common::scratch("views");
    let figure = |view: &str, path: &str, extra: &[&str]| {
        let mut args = vec![
            "figure",
            "preset:franka-panda",
            "--view",
            view,
            "--out",
            path,
        ];
        args.extend(extra);
        opspace(&args)
    };
    for (view, extra, file) in [
        ("arm", vec!["--ellipsoids"], "panda-arm.svg"),
        ("polytopes", vec![], "panda-polytopes.png"),
        (
            "heatmap",
            vec![
                "--joints",
                "2,4",
                "--grid",
                "12x10",
                "--figure",
                "iso_force",
            ],
            "panda-heatmap.svg",
        ),
        (
            "heatmap",
            vec!["--joints", "2,4", "--grid", "12x10"],
            "panda-map.csv",
        ),
    ] {
        let path = dir.join(file).display().to_string();
        let (code, _, err) = figure(view, &path, &extra);
        assert_eq!(code, 0, "{view}: {err}");
        let bytes = std::fs::read(&path).unwrap();
        if file.ends_with(".svg") {
            let text = String::from_utf8(bytes).unwrap();
            assert!(roxmltree::Document::parse(&text).is_ok(), "{file}");
        } else if file.ends_with(".png") {
            assert_eq!(&bytes[..4], b"\x89PNG");
        } else {
            // The CSV's iso force at a cell is eval's at that configuration.
            let text = String::from_utf8(bytes).unwrap();
            let mut lines = text.lines();
            let header: Vec<&str> = lines.next().unwrap().split(',').collect();
            assert_eq!(lines.clone().count(), 120);
            assert_eq!(header[..4], ["ix", "iy", "q2", "q4"], "joints count from 1");
            let col = header.iter().position(|h| *h == "iso_force").unwrap();
            let first: Vec<&str> = lines.next().unwrap().split(',').collect();
            let (q2, q4): (f64, f64) = (first[2].parse().unwrap(), first[3].parse().unwrap());
            let chain = opspace::model::SerialChain::try_new(
                &opspace::model::chain_preset("franka-panda").unwrap(),
            )
            .unwrap();
            let mut q = chain.home().to_vec();
            q[1] = q2;
            q[3] = q4;
            let a = opspace::analysis::chain::analyze_chain(&chain, &q, &[]).unwrap();
            let got: f64 = first[col].parse().unwrap();
            assert!(
                (got - a.iso_force).abs() < 1e-9 * a.iso_force,
                "{got} vs {}",
                a.iso_force
            );
        }
    }
    // The workspace view is for planar designs; CSV for a heatmap only: one line each.
    for (view, file) in [("workspace", "w.svg"), ("arm", "a.csv")] {
        let path = dir.join(file).display().to_string();
        let (code, _, err) = figure(view, &path, &[]);
        assert_ne!(code, 0);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

#[test]
fn optimize_sweeps_the_torque_budget_into_a_folder_with_the_table_and_the_marks() {
    let dir = std::env::temp_dir().join(format!("opspace-sweep-{}", std::process::id()));
    let shown = dir.display().to_string();
    let run = opspace;
    let printed = ok_json(&[
        "optimize",
        "preset:khatib-burdick-1986-initial",
        "--sweep-budget",
        "600:800:3",
        "--out",
        &shown,
        "--mark",
        "preset:khatib-burdick-1986-optimized",
    ]);
    let table: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(printed["points"], table["points"]);
    let points = table["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    let mut last = 0.0;
    for (p, budget) in points.iter().zip([600.0, 700.0, 800.0]) {
        assert_eq!(p["budget"].as_f64().unwrap(), budget);
        let file = dir.join(p["file"].as_str().unwrap());
        let design = opspace::Design::from_json(&std::fs::read_to_string(file).unwrap()).unwrap();
        assert!(design.sum_peak_torque() <= budget * (1.0 + 1e-9));
        // The table's ā0 is the design's on the 256² Cartesian grid.
        let s = opspace::summary(
            &opspace::Arm::try_new(&design).unwrap(),
            opspace::Space::Cartesian,
            [256, 256],
        )
        .unwrap();
        let a0 = p["mean_iso_accel_zero"].as_f64().unwrap();
        assert!((a0 - s.mean_iso_accel_zero).abs() < 1e-12 * a0);
        assert!(a0 > last, "more torque, more acceleration");
        last = a0;
    }
    let marks = table["marks"].as_array().unwrap();
    assert_eq!(marks.len(), 1);
    assert_eq!(marks[0]["sum_peak_torque"].as_f64().unwrap(), 742.0);
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 3 + 1);
    // A budget the constraints cannot meet is named before any run.
    let (code, _, err) = run(&[
        "optimize",
        "preset:khatib-burdick-1986-initial",
        "--sweep-budget",
        "10:800:3",
        "--out",
        &shown,
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("--sweep-budget") && err.contains("10 N·m"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1);
}

#[test]
fn optimize_sizes_a_spatial_arms_actuators_within_its_own_torque() {
    let dir = common::scratch("chain-opt");
    let path = dir.join("ur5.json");
    let shown = path.display().to_string();
    let run = opspace;
    let v = ok_json(&[
        "optimize",
        "preset:ur5",
        "--out",
        &shown,
        "--max-iterations",
        "4",
    ]);
    let (before, after) = (
        v["before"]["mean_iso_accel_zero"].as_f64().unwrap()
            + v["before"]["mean_iso_accel_max_speed"].as_f64().unwrap(),
        v["after"]["mean_iso_accel_zero"].as_f64().unwrap()
            + v["after"]["mean_iso_accel_max_speed"].as_f64().unwrap(),
    );
    assert!(after > before, "{before} → {after}");
    assert!(v["sum_peak_torque_after"].as_f64().unwrap() <= 534.0 * (1.0 + 1e-9));
    let design =
        opspace::model::JointsDesign::from_json(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(design.joints.len(), 6);
    assert_eq!(v["torque_factors"].as_array().unwrap().len(), 6);
    // What a spatial study does not take is refused in one line.
    for extra in [["--objective", "paper-cost"], ["--torque-budget", "5"]] {
        let mut args = vec!["optimize", "preset:ur5", "--out", &shown];
        args.extend(extra);
        let (code, _, err) = run(&args);
        assert_ne!(code, 0);
        assert!(
            err.contains(extra[0]) && err.trim().lines().count() == 1,
            "{err}"
        );
    }
}

#[test]
fn q_home_and_mid_name_configurations_of_every_arm() {
    for name in [
        "khatib-burdick-1986-initial",
        "planar-3r-orientation",
        "ur5",
        "franka-panda",
    ] {
        let design = format!("preset:{name}");
        let (code, out, err) = opspace(&["eval", &design, "--q", "home"]);
        assert_eq!(code, 0, "{name}: {err}");
        let home: serde_json::Value = serde_json::from_str(&out).unwrap();
        let q: Vec<String> = home["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap().to_string())
            .collect();
        let (_, again, _) = opspace(&["eval", &design, "--q", &q.join(",")]);
        assert_eq!(again, out, "{name}: --q home is the home configuration");
        let (code, out, err) = opspace(&["eval", &design, "--q", "mid"]);
        assert_eq!(code, 0, "{name}: {err}");
        let mid: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(mid["q"].as_array().unwrap().len(), q.len());
    }
    // The UR5's joints run from −2π to 2π: the middle is 0.
    let (_, out, _) = opspace(&["eval", "preset:ur5", "--q", "mid"]);
    let mid: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(mid["q"]
        .as_array()
        .unwrap()
        .iter()
        .all(|v| v.as_f64().unwrap().abs() < 1e-12));
}

#[test]
fn eval_as_text_is_a_short_table_of_the_jsons_figures_with_units() {
    for design in ["preset:khatib-burdick-1986-initial", "preset:franka-panda"] {
        let (_, json_out, _) = opspace(&["eval", design, "--q", "home"]);
        let v: serde_json::Value = serde_json::from_str(&json_out).unwrap();
        let (code, text, err) = opspace(&["eval", design, "--q", "home", "--format", "text"]);
        assert_eq!(code, 0, "{err}");
        assert!(text.lines().count() <= 20, "{text}");
        let line = |start: &str| {
            text.lines()
                .find(|l| l.starts_with(start))
                .unwrap_or_else(|| panic!("no {start} in {text}"))
                .split_whitespace()
                .last()
                .unwrap()
                .to_owned()
        };
        let r0 = v["iso_accel_zero"].as_f64().unwrap();
        assert_eq!(line("r0, zero velocity (m/s²)"), format!("{r0:.3}"));
        let f = v["iso_force"].as_f64().unwrap();
        assert_eq!(line("isotropic force (N)"), format!("{f:.2}"));
    }
}

#[test]
fn long_runs_show_progress_on_a_terminal_and_nothing_otherwise() {
    // Under a pseudo-terminal (util-linux `script`), a sweep draws its bar on stderr; into
    // a pipe it says nothing.
    let dir = std::env::temp_dir().join(format!("opspace-progress-{}", std::process::id()));
    let args = format!(
        "{} optimize preset:khatib-burdick-1986-initial --sweep-budget 600:900:3 --max-iterations 20 --out {}",
        env!("CARGO_BIN_EXE_opspace"),
        dir.join("tty").display()
    );
    let tty = std::process::Command::new("script")
        .args(["-qec", &format!("{args} > /dev/null"), "/dev/null"])
        .output()
        .expect("script runs");
    let seen = String::from_utf8_lossy(&tty.stdout);
    assert!(tty.status.success(), "{seen}");
    assert!(
        seen.contains("torque sweep [") && seen.contains("budgets"),
        "{seen:?}"
    );
    let piped = std::process::Command::new("bash")
        .args([
            "-c",
            &format!("{args} > /dev/null").replace("/tty", "/pipe"),
        ])
        .output()
        .unwrap();
    assert!(piped.status.success());
    assert!(
        piped.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&piped.stderr)
    );
}

#[test]
fn the_optimizers_report_says_what_changed_in_a_designers_words() {
    let dir = common::scratch("words");
    for design in ["preset:khatib-burdick-1986-initial", "preset:ur5"] {
        let out = dir.join("opt.json").display().to_string();
        let (code, stdout, err) = opspace(&[
            "optimize",
            design,
            "--max-iterations",
            "4",
            "--restarts",
            "0",
            "--out",
            &out,
        ]);
        assert_eq!(code, 0, "{design}: {err}");
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        let words = v["in_words"].as_str().unwrap();
        let (a0, a1) = match v.get("mean_iso_accel_zero_before") {
            Some(b) => (
                b.as_f64().unwrap(),
                v["mean_iso_accel_zero_after"].as_f64().unwrap(),
            ),
            None => (
                v["before"]["mean_iso_accel_zero"].as_f64().unwrap(),
                v["after"]["mean_iso_accel_zero"].as_f64().unwrap(),
            ),
        };
        assert!(
            words.starts_with(&format!("ā0 {a0:.1} → {a1:.1} m/s²")),
            "{words}"
        );
        assert!(words.contains("N·m") && words.ends_with(&out), "{words}");
        // Four iterations do not converge: the report says so.
        assert!(words.contains("not converged"), "{words}");
    }
}
