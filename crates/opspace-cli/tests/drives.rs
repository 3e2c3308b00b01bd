//! `opspace optimize --mass-budget / --sweep-mass / --catalogue`: the drive study from the
//! command line, on a small catalogue so that the debug binary runs it in seconds.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

mod common;
use common::opspace;

use serde_json::Value;

fn dir(name: &str) -> std::path::PathBuf {
    common::scratch(&format!("drives-{name}"))
}

/// Two motors and two gear families of the built-in catalogue.
fn small_catalogue(at: &std::path::Path) -> String {
    let full: Value =
        serde_json::from_str(include_str!("../../../assets/actuators/catalogue.json")).unwrap();
    let pick = |list: &str, names: &[&str]| -> Vec<Value> {
        full[list]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| names.contains(&e["name"].as_str().unwrap()))
            .cloned()
            .collect()
    };
    let small = serde_json::json!({
        "note": "two of each, for tests",
        "motors": pick("motors", &["maxon EC 60 flat 100 W", "maxon EC 90 flat 160 W"]),
        "gears": pick("gears", &["Harmonic Drive CSG-25-2A", "belt stage, any ratio 2-10"]),
    });
    let path = at.join("catalogue.json");
    std::fs::write(&path, small.to_string()).unwrap();
    path.display().to_string()
}

#[test]
fn a_mass_budget_chooses_catalogue_drives_within_it() {
    let d = dir("budget");
    let cat = small_catalogue(&d);
    let out = d.join("kb.json").display().to_string();
    let (code, stdout, err) = opspace(&[
        "optimize",
        "preset:khatib-burdick-1986-initial",
        "--mass-budget",
        "3.5",
        "--catalogue",
        &cat,
        "--max-iterations",
        "2",
        "--out",
        &out,
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert!(v["drive_mass"].as_f64().unwrap() <= 3.5);
    let design: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    for (link, chosen) in design["links"]
        .as_array()
        .unwrap()
        .iter()
        .zip(v["drives"].as_array().unwrap())
    {
        let a = &link["actuator"];
        // The file holds the drive, not the limits that follow from it.
        assert!(a.get("peak_torque").is_none(), "{a}");
        assert_eq!(a["motor"]["name"], chosen["motor"]);
        assert_eq!(a["gear"]["ratio"], chosen["ratio"]);
        assert_eq!(a["max_speed"], 2.0);
    }
    assert!(v["in_words"]
        .as_str()
        .unwrap()
        .contains("kg of a 3.50 kg budget"));
    // The file evaluates as any design does.
    let (code, _, err) = opspace(&["eval", &out, "--q", "0.3,1.2"]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn the_mass_sweep_writes_a_design_per_budget_and_the_table() {
    let d = dir("sweep");
    let cat = small_catalogue(&d);
    let out = d.join("sweep");
    let (code, _, err) = opspace(&[
        "optimize",
        "preset:khatib-burdick-1986-initial",
        "--sweep-mass",
        "1.5:3.5:2",
        "--catalogue",
        &cat,
        "--keep-lengths",
        "--mark",
        "preset:khatib-burdick-1986-initial",
        "--max-iterations",
        "1",
        "--out",
        &out.display().to_string(),
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 4, "{csv}");
    // The mark: the paper's arm with its actuators known by their limits, no drive mass.
    assert!(
        rows[3].starts_with("mark,\"Khatib & Burdick 1986, initial design (Fig. 5)\",,0.0,700.0,"),
        "{}",
        rows[3]
    );
    assert!(rows[0].starts_with("kind,name,mass_budget,drive_mass,"));
    for (row, budget) in rows[1..].iter().zip([1.5, 3.5]) {
        assert!(row.starts_with("point,"), "{row}");
        let mass: f64 = row.split(',').nth(3).unwrap().parse().unwrap();
        assert!(mass <= budget, "{row}");
    }
    assert!(out.join("mass-1.5.json").is_file() && out.join("mass-3.5.json").is_file());
}

#[test]
fn drive_study_errors_name_the_option() {
    let d = dir("errors");
    let out = d.join("x.json").display().to_string();
    let preset = "preset:khatib-burdick-1986-initial";
    for (args, want) in [
        (
            vec!["--mass-budget", "0.2"],
            "--mass-budget: infeasible: 0.2 kg: the lightest drives",
        ),
        (
            vec!["--mass-budget", "3", "--torque-budget", "700"],
            "--torque-budget: belongs to the torque-budget study",
        ),
        (
            vec!["--catalogue", "x.json"],
            "--catalogue: goes with --mass-budget",
        ),
        (
            vec!["--mass-budget", "3", "--sweep-mass", "1:2:2"],
            "--mass-budget: give one budget or --sweep-mass",
        ),
    ] {
        let mut all = vec!["optimize", preset, "--out", &out];
        all.extend(args);
        let (code, _, err) = opspace(&all);
        assert_eq!(code, 2, "{all:?}: {err}");
        assert!(err.contains(want), "{all:?}: {err}");
    }
    let bad = d.join("bad.json");
    let text = include_str!("../../../assets/actuators/catalogue.json").replacen(
        "\"no_load_speed\": ",
        "\"no_load_speed\": -",
        1,
    );
    std::fs::write(&bad, text).unwrap();
    let (code, _, err) = opspace(&[
        "optimize",
        preset,
        "--mass-budget",
        "3",
        "--catalogue",
        &bad.display().to_string(),
        "--out",
        &out,
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--catalogue: catalogue.motors[0] (maxon EC 45 flat 30 W).no_load_speed"),
        "{err}"
    );
}

/// A URDF's joint given a motor and a gear by `--actuators`: A's diagonal gains N² J_rotor
/// there and nowhere else on it, and the joint's peak torque is the drive's (N η τ = 50 N·m
/// for the URDF's 87).
#[test]
fn a_urdf_joint_driven_through_actuators_gains_the_armature() {
    let d = dir("urdf");
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/robots/panda/panda.urdf"
    );
    let given = d.join("actuators.json");
    std::fs::write(
        &given,
        r#"{"panda_joint4": {"max_speed": 2.175,
            "motor": {"name": "m", "peak_torque": 1.0, "no_load_speed": 600.0, "rotor_inertia": 2e-5},
            "gear": {"name": "g", "ratio": 100.0, "efficiency": 0.5}}}"#,
    )
    .unwrap();
    let q = "0,-0.785,0,-2.356,0,1.571,0.785";
    let eval = |extra: &[&str]| -> Value {
        let mut args = vec!["eval", urdf, "--q", q];
        args.extend(extra);
        let (code, out, err) = opspace(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let plain = eval(&[]);
    let driven = eval(&["--actuators", &given.display().to_string()]);
    let a = |v: &Value, i: usize, j: usize| v["mass_matrix"][i][j].as_f64().unwrap();
    for i in 0..7 {
        for j in 0..7 {
            let want = if i == 3 && j == 3 {
                100.0 * 100.0 * 2e-5
            } else {
                0.0
            };
            let got = a(&driven, i, j) - a(&plain, i, j);
            assert!(
                (got - want).abs() < 1e-12,
                "A[{i}][{j}] gained {got}, want {want}"
            );
        }
    }
    // γ0 = Γ̄0 − |g|, the same g: the difference is the peak's.
    let gamma = |v: &Value| v["gamma_zero"][3].as_f64().unwrap();
    assert!((gamma(&driven) - gamma(&plain) - (50.0 - 87.0)).abs() < 1e-9);
}
