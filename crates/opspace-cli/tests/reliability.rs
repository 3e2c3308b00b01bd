//! Regression tests of the reliability review: one per finding, each failing on the main
//! branch before the fix. The binary runs under a time limit (a hang is a failure, not a
//! stuck test) and, where memory is the point, under an address-space cap.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use std::io::Read;
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_opspace");

/// Longest a run may take before it counts as hung (generous: debug builds, two cores).
const HANG: Duration = Duration::from_secs(120);

struct Run {
    code: Option<i32>,
    out: String,
    err: String,
}

/// Runs `cmd` to completion or kills it at [`HANG`].
fn finish(mut cmd: Command) -> Run {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    let mut stdout = child.stdout.take().unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut s = Vec::new();
        stdout.read_to_end(&mut s).map(|_| s)
    });
    let err = std::thread::spawn(move || {
        let mut s = Vec::new();
        stderr.read_to_end(&mut s).map(|_| s)
    });
    let t0 = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if t0.elapsed() > HANG {
            child.kill().unwrap();
            panic!("{cmd:?} hung: still running after {HANG:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    Run {
        code: status.code(),
        out: String::from_utf8_lossy(&out.join().unwrap().unwrap()).into_owned(),
        err: String::from_utf8_lossy(&err.join().unwrap().unwrap()).into_owned(),
    }
}

fn opspace(args: &[&str]) -> Run {
    let mut cmd = Command::new(BIN);
    cmd.args(args);
    finish(cmd)
}

/// Runs a shell line with `$OPSPACE` set to the binary (for limits and redirections).
fn shell(line: &str) -> Run {
    let mut cmd = Command::new("bash");
    cmd.arg("-c").arg(line).env("OPSPACE", BIN);
    finish(cmd)
}

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("opspace-reliability-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(name: &str, text: &str) -> String {
    let path = dir().join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

fn preset(name: &str) -> Value {
    serde_json::from_str(&opspace(&["preset", name]).out).unwrap()
}

fn save(name: &str, v: &Value) -> String {
    write(name, &serde_json::to_string_pretty(v).unwrap())
}

/// An error run: status 2, nothing on stdout, one line on stderr naming `needle`.
fn assert_refused(r: &Run, needle: &str) {
    assert_eq!(r.code, Some(2), "status: {}", r.err);
    assert!(r.out.is_empty(), "printed {}", r.out);
    assert_eq!(r.err.trim_end().lines().count(), 1, "one line: {}", r.err);
    assert!(r.err.starts_with("error: "), "{}", r.err);
    assert!(r.err.contains(needle), "{:?} should name {needle}", r.err);
    assert!(!r.err.contains("panicked"), "{}", r.err);
}

fn json(r: &Run) -> Value {
    assert_eq!(r.code, Some(0), "{}", r.err);
    serde_json::from_str(&r.out).unwrap_or_else(|e| panic!("{e}: {}", r.out))
}

const PAPER: &str = "khatib-burdick-1986-initial";

/// An edit of a design.
type Change = &'static dyn Fn(&mut Value);

#[test]
fn extreme_numbers_in_a_3r_design_are_refused_not_a_panic_or_a_hang() {
    // Found: a peak torque of 1e308 or an angular weight of 1e305 panicked in nalgebra's
    // SVD; an angular weight or a last link length of 1e306 hung for ever.
    let cases: [(&str, Change); 5] = [
        ("links[0].actuator.peak_torque", &|d| {
            d["links"][0]["actuator"]["peak_torque"] = 1e308.into();
        }),
        ("task.angular_weight", &|d| {
            d["task"]["angular_weight"] = 1e305.into();
        }),
        ("task.angular_weight", &|d| {
            d["task"]["angular_weight"] = 1e306.into();
        }),
        ("links[2].length", &|d| {
            d["links"][2]["length"] = 1e306.into();
        }),
        ("links[2].length", &|d| {
            d["links"][2]["length"] = f64::MAX.into();
        }),
    ];
    for (i, (field, change)) in cases.iter().enumerate() {
        let mut d = preset("planar-3r-orientation");
        change(&mut d);
        let path = save(&format!("extreme-{i}.json"), &d);
        assert_refused(&opspace(&["eval", &path, "--q", "0.1,1,0.5"]), field);
        assert_refused(
            &opspace(&["map", &path, "--grid", "8x8", "--summary"]),
            field,
        );
    }
}

/// The closed-form inscribed radius of a parallelogram E·[−1, 1]² (n = m = 2):
/// |det E| / max(|e1|, |e2|).
fn parallelogram_radius(e: &Value) -> f64 {
    let m = |r: usize, c: usize| e[r][c].as_f64().unwrap();
    let det = (m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0)).abs();
    let len = |c: usize| m(0, c).hypot(m(1, c));
    det / len(0).max(len(1))
}

#[test]
fn a_short_generator_beside_a_long_one_is_not_dropped() {
    // Found: eval reported r0 = 0 when one generator was 1e12 times longer than the
    // other (joint-2 peak torque 1e15); the radius is the short one's distance.
    let mut d = preset(PAPER);
    d["gravity"] = 0.0.into();
    d["links"][0]["actuator"]["peak_torque"] = 1e-5.into();
    d["links"][0]["actuator"]["torque_at_max_speed"] = 0.0.into();
    d["links"][1]["actuator"]["peak_torque"] = 1e7.into();
    d["links"][1]["actuator"]["torque_at_max_speed"] = 1e6.into();
    let path = save("short-generator.json", &d);
    let v = json(&opspace(&["eval", &path, "--q", "0,1.5707963267948966"]));
    let r0 = v["iso_accel_zero"].as_f64().unwrap();
    let want = parallelogram_radius(&v["e_zero"]);
    assert!(want > 0.0);
    assert!(
        (r0 - want).abs() <= 1e-9 * want,
        "eval r0 {r0}, closed form {want}"
    );
}

#[test]
fn eval_and_map_agree_on_the_answer_or_on_the_refusal() {
    // Found: inertia 1e-14 with the centre of mass at the joint gave r0 = 0 in eval and
    // 44.42 in map; at 1e-16 eval refused the design and map answered.
    for inertia in [1e-14, 1e-16] {
        let mut d = preset(PAPER);
        d["links"][1]["com"] = serde_json::json!([0.0, 0.0]);
        d["links"][1]["inertia"] = inertia.into();
        let path = save(&format!("point-{inertia}.json"), &d);
        let eval = opspace(&["eval", &path, "--q", "0,1.5707963267948966"]);
        let map = opspace(&["map", &path, "--grid", "1x1"]);
        assert_refused(&eval, "links[1].inertia");
        assert_refused(&map, "links[1].inertia");
        assert_eq!(eval.err, map.err);
    }
    // Where both answer, they answer the same: the 1 × 1 map's one cell is the centre of
    // the box, (0, π/2), where eval runs the general path and map the closed form.
    let mut d = preset(PAPER);
    d["links"][1]["com"] = serde_json::json!([0.0, 0.0]);
    d["links"][1]["inertia"] = 1e-3.into();
    let path = save("small-inertia.json", &d);
    let eval = json(&opspace(&["eval", &path, "--q", "0,1.5707963267948966"]));
    let map = json(&opspace(&["map", &path, "--grid", "1x1"]));
    for key in [
        "iso_accel_zero",
        "iso_accel_max_speed",
        "norm_e_zero",
        "cond_e_zero",
    ] {
        let a = eval[key].as_f64().unwrap();
        let b = map["metrics"][key][0][0].as_f64().unwrap();
        assert!(
            (a - b).abs() <= 1e-9 * a.abs().max(1.0),
            "{key}: eval {a}, map {b}"
        );
    }
}

#[test]
fn no_nan_or_null_mean_reaches_the_output() {
    // Found: a denormal inertia with the centre of mass at the joint, a centre of mass of
    // 1e-160, a peak torque or a length at the largest f64 printed null means (JSON) and
    // NaN (CSV); --qd 1e308 printed jdot_qdot [null, null].
    let cases: [(&str, Change); 4] = [
        ("links[1].inertia", &|d| {
            d["links"][1]["com"] = serde_json::json!([0.0, 0.0]);
            d["links"][1]["inertia"] = 5e-324.into();
        }),
        ("links[1].inertia", &|d| {
            d["links"][1]["com"] = serde_json::json!([1e-160, 0.0]);
            d["links"][1]["inertia"] = 0.0.into();
        }),
        ("links[0].actuator.peak_torque", &|d| {
            d["links"][0]["actuator"]["peak_torque"] = f64::MAX.into();
        }),
        ("links[1].length", &|d| {
            d["links"][1]["length"] = f64::MAX.into();
        }),
    ];
    for (i, (field, change)) in cases.iter().enumerate() {
        let mut d = preset(PAPER);
        change(&mut d);
        let path = save(&format!("nan-{i}.json"), &d);
        assert_refused(
            &opspace(&["map", &path, "--grid", "8x8", "--summary"]),
            field,
        );
        assert_refused(
            &opspace(&["map", &path, "--grid", "4x4", "--format", "csv"]),
            field,
        );
    }
    let p = format!("preset:{PAPER}");
    assert_refused(
        &opspace(&["eval", &p, "--q", "0.3,1.2", "--qd", "1e308,1e308"]),
        "--qd[0]",
    );
    assert_refused(&opspace(&["eval", &p, "--q", "1e308,1e308"]), "--q[0]");
}

#[test]
fn json_and_csv_print_the_same_for_an_undefined_value() {
    // Found: κ at a singularity was null in JSON and `inf` in CSV. A box around the
    // outstretched arm puts the 1 × 1 map's cell at q2 = 0.
    let mut d = preset(PAPER);
    d["workspace"]["joint_ranges"][1] = serde_json::json!([-0.1, 0.1]);
    let path = save("singular-box.json", &d);
    let v = json(&opspace(&["map", &path, "--grid", "1x1"]));
    assert!(v["metrics"]["cond_e_zero"][0][0].is_null());
    let csv = opspace(&["map", &path, "--grid", "1x1", "--format", "csv"]);
    assert_eq!(csv.code, Some(0), "{}", csv.err);
    let mut lines = csv.out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), row.len());
    let k = header.iter().position(|h| *h == "cond_e_zero").unwrap();
    assert_eq!(row[k], "", "{}", csv.out);
    assert!(
        !csv.out.contains("inf") && !csv.out.contains("NaN"),
        "{}",
        csv.out
    );
    // The summary prints CSV when asked (it printed JSON).
    let s = opspace(&[
        "map",
        &path,
        "--grid",
        "4x4",
        "--summary",
        "--format",
        "csv",
    ]);
    assert_eq!(s.code, Some(0), "{}", s.err);
    assert!(s.out.starts_with("mean_iso_accel_zero,"), "{}", s.out);
    assert_eq!(s.out.lines().count(), 2, "{}", s.out);
}

#[test]
fn optimize_never_reports_an_infeasible_design_as_a_success() {
    // Found: a budget of 300 N·m wrote the unchanged start (Σ 700 N·m) with
    // constraint_violation 1.33 and exit 0.
    let out = dir().join("budget-300.json");
    let out_s = out.display().to_string();
    let p = format!("preset:{PAPER}");
    let v = json(&opspace(&[
        "optimize",
        &p,
        "--out",
        &out_s,
        "--torque-budget",
        "300",
        "--max-iterations",
        "30",
    ]));
    assert_eq!(v["constraint_violation"].as_f64().unwrap(), 0.0);
    assert!(
        v["sum_peak_torque"].as_f64().unwrap() <= 300.0 + 1e-6,
        "{v}"
    );
    let written: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let sum: f64 = written["links"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["actuator"]["peak_torque"].as_f64().unwrap())
        .sum();
    assert!(sum <= 300.0 + 1e-6, "written Σ {sum}");
    // Fixed torques over the budget: an error before any work, naming the constraint,
    // and nothing written.
    let cons = write(
        "fixed.json",
        r#"{"free_torques": false, "torque_budget": 300}"#,
    );
    let never = dir().join("never.json");
    let r = opspace(&[
        "optimize",
        &p,
        "--out",
        &never.display().to_string(),
        "--constraints",
        &cons,
    ]);
    assert_refused(&r, "constraints.torque_budget");
    assert!(r.err.contains("700"), "{}", r.err);
    assert!(!never.exists());
    // The same from the command line names the argument.
    let r = opspace(&[
        "optimize",
        &p,
        "--out",
        &never.display().to_string(),
        "--torque-budget",
        "30",
    ]);
    assert_refused(&r, "--torque-budget");
}

#[test]
fn a_write_error_on_stdout_is_an_error() {
    // Found: `map … > /dev/full` exited 0 with nothing written.
    for args in [
        "map preset:khatib-burdick-1986-initial --grid 8x8",
        "presets",
    ] {
        let r = shell(&format!("\"$OPSPACE\" {args} > /dev/full"));
        assert_eq!(r.code, Some(2), "{args}: {}", r.err);
        assert!(r.err.starts_with("error: stdout:"), "{}", r.err);
    }
    // A closed stderr: the error status still, not a panic (101).
    let r = shell("\"$OPSPACE\" eval nothing-here.json --q 0,0 2>&-; echo $?");
    assert_eq!(r.out.trim(), "2", "{}", r.err);
    // A closed pipe stops the program quietly.
    let r = shell("\"$OPSPACE\" map preset:khatib-burdick-1986-initial --grid 512x512 | head -c 10 > /dev/null; echo ${PIPESTATUS[0]}");
    assert_eq!(r.out.trim(), "0", "{}", r.err);
    assert!(r.err.is_empty(), "{}", r.err);
}

#[test]
fn constraints_files_are_read_strictly() {
    // Found: `[]` and trailing garbage were accepted (no end-of-input check).
    let p = format!("preset:{PAPER}");
    let out = dir().join("strict.json").display().to_string();
    for (i, text) in [
        "[]",
        "{} trailing",
        r#"{"torque_budget": 800} {}"#,
        "[20.0]",
    ]
    .iter()
    .enumerate()
    {
        let cons = write(&format!("cons-{i}.json"), text);
        let r = opspace(&["optimize", &p, "--out", &out, "--constraints", &cons]);
        assert_refused(&r, "constraints");
        assert!(r.err.contains(&format!("(in {cons})")), "{}", r.err);
    }
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn out_is_written_atomically_and_checked_before_the_run() {
    let p = format!("preset:{PAPER}");
    // --out equal to the input: allowed, and the file is replaced by a whole design.
    let input = dir().join("in-place.json");
    std::fs::write(&input, opspace(&["preset", PAPER]).out).unwrap();
    let s = input.display().to_string();
    let v = json(&opspace(&[
        "optimize",
        &s,
        "--out",
        &s,
        "--max-iterations",
        "10",
    ]));
    assert_eq!(v["out"], Value::String(s.clone()));
    assert_eq!(opspace(&["eval", &s, "--q", "0.3,1.2"]).code, Some(0));
    // A write that fails (a file-size limit of 0 bytes) leaves
    // the input as it was, not truncated.
    std::fs::write(&input, opspace(&["preset", PAPER]).out).unwrap();
    let before = read(&input);
    let r = shell(&format!(
        "trap '' XFSZ; ulimit -f 0; \"$OPSPACE\" optimize '{s}' --out '{s}' --max-iterations 10"
    ));
    assert_ne!(
        r.code,
        Some(0),
        "the write cannot have succeeded: {}",
        r.err
    );
    assert_eq!(read(&input), before, "the input was damaged");
    assert!(r.err.contains("--out"), "{}", r.err);
    let leftovers: Vec<_> = std::fs::read_dir(dir())
        .unwrap()
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    // An unwritable destination fails before the run: an iteration limit no run could
    // reach within the hang limit shows that nothing ran.
    for bad in [
        dir().display().to_string(),
        "/nonexistent-dir/x.json".to_owned(),
    ] {
        let r = opspace(&[
            "optimize",
            &p,
            "--out",
            &bad,
            "--max-iterations",
            "100000000",
        ]);
        assert_refused(&r, "--out");
    }
}

#[test]
fn memory_does_not_grow_with_the_grid() {
    // Found: a summary needed 80 B a cell (SIGABRT under a 1 GB cap at 4096²); a JSON map
    // 12.8 GB at 4096² (SIGABRT under 4 GB). Under a 400 MB address-space cap: a 4096²
    // summary, and JSON and CSV maps of 1.2 million cells (above what is kept whole:
    // the old code needed about 1 GB for them).
    let cap = "ulimit -v 400000;";
    let r = shell(&format!(
        "{cap} \"$OPSPACE\" map preset:khatib-burdick-1986-initial --grid 4096x4096 --summary \
         --space joint"
    ));
    let v = json(&r);
    assert_eq!(v["samples"].as_u64().unwrap(), 4096 * 4096);
    for format in ["json", "csv"] {
        let r = shell(&format!(
            "{cap} \"$OPSPACE\" map preset:khatib-burdick-1986-initial --grid 1100x1100 \
             --format {format} | wc -l"
        ));
        assert_eq!(r.code, Some(0), "{format}: {}", r.err);
        assert!(r.err.is_empty(), "{format}: {}", r.err);
        let lines: usize = r.out.trim().parse().unwrap();
        let want = if format == "csv" {
            1 + 1100 * 1100
        } else {
            8 * (1100 + 2) + 11
        };
        assert!(lines >= want.min(1100 * 8), "{format}: {lines} lines");
    }
    // A grid small enough to be kept whole streams instead under a cap too small to
    // keep it (60 MB: the 1000² grid would need 80 MB).
    let r = shell(
        "ulimit -v 60000; \"$OPSPACE\" map preset:khatib-burdick-1986-initial --grid 1000x1000 \
         --format csv | wc -l",
    );
    assert_eq!(r.code, Some(0), "{}", r.err);
    assert!(r.err.is_empty(), "{}", r.err);
    assert_eq!(r.out.trim(), (1 + 1000 * 1000).to_string());
    // An endless input is refused at a size limit instead of read until memory runs out.
    assert_refused(
        &opspace(&["eval", "/dev/zero", "--q", "0,0"]),
        "larger than 16 MiB",
    );
}

#[test]
fn every_usage_error_is_one_line_naming_the_argument() {
    // Found: clap's errors took 3 to 12 lines; `--seed -1` and `--torque-budget -5` were
    // read as flags.
    let p = format!("preset:{PAPER}");
    let out = dir().join("usage.json").display().to_string();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["eval", &p], "--q"),
        (vec!["eval", &p, "--q", "1,2", "--q", "1,2"], "--q"),
        (vec!["map", &p, "--space", "polar"], "--space"),
        (vec!["map", &p, "--format", "xml"], "--format"),
        (
            vec!["optimize", &p, "--out", &out, "--seed", "-1"],
            "--seed",
        ),
        (
            vec!["optimize", &p, "--out", &out, "--torque-budget", "-5"],
            "--torque-budget",
        ),
        (
            vec!["optimize", &p, "--out", &out, "--max-iterations", "many"],
            "--max-iterations",
        ),
        (
            vec!["eval", &p, "--q", "1,2", "--frobnicate"],
            "--frobnicate",
        ),
        (vec!["evaluate"], "evaluate"),
        (vec![], "command"),
        (
            vec!["map", &p, "--grid", "5000x5000", "--summary"],
            "--grid",
        ),
    ];
    for (args, needle) in cases {
        let r = opspace(&args);
        assert_refused(&r, needle);
    }
}

#[test]
fn design_messages_put_the_field_first_and_the_file_after() {
    // Found: `error: FILE: links[0].length: …`, some without a colon after the field,
    // and a joint range wider than 2π reported as "lower bound -10 must be below upper
    // bound 10".
    let mut d = preset(PAPER);
    d["links"][0]["length"] = (-0.5).into();
    let path = save("field-first.json", &d);
    let r = opspace(&["eval", &path, "--q", "0.3,1.2"]);
    assert_refused(&r, "links[0].length");
    assert!(r.err.starts_with("error: links[0].length: "), "{}", r.err);
    assert!(
        r.err.trim_end().ends_with(&format!("(in {path})")),
        "{}",
        r.err
    );
    let mut d = preset(PAPER);
    d["workspace"]["joint_ranges"][0] = serde_json::json!([-10.0, 10.0]);
    let path = save("wide-range.json", &d);
    let r = opspace(&["eval", &path, "--q", "0.3,1.2"]);
    assert_refused(&r, "workspace.joint_ranges[0]: ");
    assert!(r.err.contains("full turn"), "{}", r.err);
    // A derived design that would leave the model's range names the constraint.
    let cons = write(
        "huge-structure.json",
        r#"{"structure": {"model": "fitted", "mass_per_length_squared": 1e300}}"#,
    );
    let out = dir().join("derived.json").display().to_string();
    let r = opspace(&[
        "optimize",
        &format!("preset:{PAPER}"),
        "--out",
        &out,
        "--constraints",
        &cons,
    ]);
    assert_refused(&r, "constraints.structure");
}

/// The red team's data-loss findings (issue 24), each refused or survived now:
/// `--out /dev/null` or a FIFO was replaced by a regular file; a symbolic link or a
/// read-only file at `--out` was replaced; `figure` wrote over the design it drew; a
/// write past `ulimit -f` cut `sweep.json` (SIGXFSZ killed the run); Ctrl-C left the
/// temporary file behind.
#[test]
fn out_never_replaces_what_is_not_a_writable_regular_file_or_the_input() {
    let p = format!("preset:{PAPER}");
    let never = ["--max-iterations", "100000000"];
    let refused = |out: &str, needle: &str| {
        let mut args = vec!["optimize", p.as_str(), "--out", out];
        args.extend_from_slice(&never);
        assert_refused(&opspace(&args), needle);
    };
    // A device: refused before the run, and still a device.
    refused("/dev/null", "not a regular file");
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    // A FIFO.
    let fifo = dir().join("out.fifo");
    let _ = std::fs::remove_file(&fifo);
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    refused(&fifo.display().to_string(), "not a regular file");
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
    // A symbolic link: its target keeps its text.
    let target = dir().join("link-target.json");
    std::fs::write(&target, "keep").unwrap();
    let link = dir().join("link.json");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&target, &link).unwrap();
    refused(&link.display().to_string(), "symbolic link");
    assert_eq!(read(&target), "keep");
    // A read-only file keeps its text and its mode.
    let locked = dir().join("read-only.json");
    let _ = std::fs::remove_file(&locked);
    std::fs::write(&locked, "keep").unwrap();
    let mut perms = std::fs::metadata(&locked).unwrap().permissions();
    perms.set_readonly(true);
    std::fs::set_permissions(&locked, perms).unwrap();
    refused(&locked.display().to_string(), "read-only");
    assert_eq!(read(&locked), "keep");
    // figure over the design it draws (a design saved as design.csv).
    let design = write("design.csv", &opspace(&["preset", PAPER]).out);
    let before = read(Path::new(&design));
    let r = opspace(&["figure", &design, "--view", "heatmap", "--out", &design]);
    assert_refused(&r, "is the design");
    assert_eq!(read(Path::new(&design)), before);
    // A sweep past the file-size limit: the old sweep.json whole, no temporary file.
    let sweep = dir().join("sweep-limit");
    std::fs::create_dir_all(&sweep).unwrap();
    std::fs::write(sweep.join("sweep.json"), "old").unwrap();
    let r = shell(&format!(
        "ulimit -f 1; \"$OPSPACE\" optimize 'preset:{PAPER}' --sweep-budget 700:800:2 --out '{}'",
        sweep.display()
    ));
    assert_refused(&r, "--out");
    assert_eq!(read(&sweep.join("sweep.json")), "old");
    let temps = |d: &Path| -> Vec<String> {
        std::fs::read_dir(d)
            .unwrap()
            .filter_map(Result::ok)
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect()
    };
    assert!(temps(&sweep).is_empty(), "{:?}", temps(&sweep));
    // Ctrl-C during a run: the temporary file goes, the exit status says so.
    let out = dir().join("interrupted");
    std::fs::create_dir_all(&out).unwrap();
    let mut child = Command::new(BIN)
        .args(["optimize", "preset:ur5", "--out"])
        .arg(out.join("ur5.json"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while temps(&out).is_empty() && started.elapsed() < HANG {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert_eq!(temps(&out).len(), 1, "the destination is claimed");
    std::thread::sleep(Duration::from_millis(300));
    assert!(Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap()
        .success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert!(temps(&out).is_empty(), "{:?}", temps(&out));
    assert!(!out.join("ur5.json").exists());
}

// Issue 24, second part: no option silently ignored, and the wrong answers.

#[test]
fn actuators_and_tip_apply_to_every_arm_they_name_or_are_refused() {
    let q = ["--q", "0.1,-0.8,1.2,-0.4,0.3,0.2"];
    let base = json(&opspace(&[&["eval", "preset:ur5"][..], &q].concat()));
    // A file that does not exist is an error, not ignored.
    let r = opspace(
        &[
            &["eval", "preset:ur5", "--actuators", "/nonexistent/a.json"][..],
            &q,
        ]
        .concat(),
    );
    assert_refused(&r, "--actuators");
    // Weaker wrist motors change the preset's figures, as they do a URDF's.
    let weak = write(
        "weak.json",
        r#"{"elbow_joint": {"peak_torque": 15.0, "torque_at_max_speed": 10.0, "max_speed": 3.0}}"#,
    );
    let got = json(&opspace(
        &[&["eval", "preset:ur5", "--actuators", &weak][..], &q].concat(),
    ));
    let (r0, r0_weak) = (
        base["iso_accel_zero"].as_f64().unwrap(),
        got["iso_accel_zero"].as_f64().unwrap(),
    );
    assert!(r0_weak < r0, "{r0_weak} < {r0}");
    // The same through the chain design written to a file.
    let file = save("ur5.json", &preset("ur5"));
    let from_file = json(&opspace(
        &[&["eval", &file, "--actuators", &weak][..], &q].concat(),
    ));
    assert_eq!(from_file["iso_accel_zero"], got["iso_accel_zero"]);
    // A name that is no joint, and an actuator that is no actuator: the file is named.
    let wrong = write(
        "wrong.json",
        r#"{"elbow": {"peak_torque": 15.0, "torque_at_max_speed": 10.0, "max_speed": 3.0}}"#,
    );
    let r = opspace(&[&["eval", "preset:ur5", "--actuators", &wrong][..], &q].concat());
    assert_refused(
        &r,
        "--actuators: elbow: names no joint of the chain (its joints are shoulder_pan_joint,",
    );
    let bad = write(
        "bad.json",
        r#"{"elbow_joint": {"peak_torque": 5.0, "torque_at_max_speed": 10.0, "max_speed": 3.0}}"#,
    );
    let r = opspace(&[&["eval", "preset:ur5", "--actuators", &bad][..], &q].concat());
    assert_refused(&r, "torque_at_max_speed");
    assert!(r.err.trim_end().ends_with("bad.json)"), "{}", r.err);
    // A planar design has no named joints; a preset has no URDF tip.
    let r = opspace(&[
        "eval",
        "preset:khatib-burdick-1986-initial",
        "--actuators",
        &weak,
        "--q",
        "0.1,0.2",
    ]);
    assert_refused(&r, "--actuators: applies to a spatial arm's named joints");
    let r = opspace(&[&["eval", "preset:ur5", "--tip", "nosuchlink"][..], &q].concat());
    assert_refused(&r, "--tip: applies to a URDF");
}

/// A two-joint chain whose second link is a thin rod: at q2 = π/2 the first joint turns
/// it about its own length and A(q) is numerically singular (at home it is not).
fn rod_chain() -> Value {
    let joint = |name: &str, axis: [f64; 3], link: Value| {
        serde_json::json!({
            "name": name, "type": "revolute", "origin": {"xyz": [0.0, 0.0, 0.1]}, "axis": axis,
            "limits": [-3.0, 3.0],
            "actuator": {"peak_torque": 10.0, "torque_at_max_speed": 7.0, "max_speed": 2.0},
            "link": link
        })
    };
    serde_json::json!({
        "name": "rod", "gravity": [0.0, 0.0, -9.81],
        "joints": [
            joint("turn", [0.0, 0.0, 1.0], serde_json::json!({"mass": 0.0})),
            joint("tilt", [1.0, 0.0, 0.0], serde_json::json!({
                "mass": 1.0, "com": [0.0, 0.0, 0.0],
                "inertia": {"ixx": 0.083, "iyy": 1e-12, "izz": 0.083}
            })),
        ],
        "tool": {"xyz": [0.0, 0.3, 0.0]}
    })
}

#[test]
fn a_chains_messages_name_its_joints_and_the_options_as_typed() {
    let rod = save("rod.json", &rod_chain());
    let home = opspace(&["eval", &rod, "--q", "0,0"]);
    assert_eq!(home.code, Some(0), "{}", home.err);
    let r = opspace(&["eval", &rod, "--q", "0,1.5707963"]);
    assert_refused(
        &r,
        "error: joints: the joint-space mass matrix A(q) is numerically singular",
    );
    // --joints and --at are aliases of the map's --axes and --base-q: named as typed.
    let r = opspace(&["map", "preset:ur5", "--joints", "1", "--at", "0,0,0,0,0,0"]);
    assert_refused(&r, "error: --joints: expected two joint numbers");
    let r = opspace(&["map", "preset:ur5", "--axes", "1", "--at", "0,0,0,0,0,0"]);
    assert_refused(&r, "error: --axes: expected two joint numbers");
    let r = opspace(&["map", "preset:ur5", "--joints", "1,2", "--at", "0,x"]);
    assert_refused(&r, "error: --at");
    // A spatial study has no eq. 35; an unknown command lists every command.
    let r = opspace(&[
        "optimize",
        "preset:ur5",
        "--constraints",
        "paper-eq35",
        "--out",
        &write("o.json", ""),
    ]);
    assert_refused(
        &r,
        "--constraints: paper-eq35 is the paper's structural model of a planar arm's links",
    );
    let r = opspace(&["frobnicate"]);
    assert_refused(
        &r,
        "the commands are presets, preset, import, eval, figure, map, capability, optimize",
    );
}

#[test]
fn a_negative_or_non_finite_value_is_refused_by_its_option() {
    let svg = dir().join("neg.svg").display().to_string();
    let sweep = dir().join("neg-sweep").display().to_string();
    let paper = format!("preset:{PAPER}");
    for (args, option) in [
        (
            vec!["figure", "preset:ur5", "--width", "-1", "--out", &svg],
            "--width",
        ),
        (
            vec!["map", "preset:ur5", "--summary", "--samples", "-1"],
            "--samples",
        ),
        (
            vec!["map", "preset:ur5", "--summary", "--seed", "-1"],
            "--seed",
        ),
        (
            vec!["optimize", &paper, "--restarts", "-1", "--out", &svg],
            "--restarts",
        ),
        (
            vec![
                "optimize",
                &paper,
                "--free-masses",
                "--mass-factor-max",
                "-1",
                "--out",
                &svg,
            ],
            "--mass-factor-max",
        ),
        (
            vec![
                "figure",
                "preset:ur5",
                "--view",
                "heatmap",
                "--joints",
                "-1,0",
                "--out",
                &svg,
            ],
            "--joints",
        ),
        (
            vec![
                "optimize",
                &paper,
                "--sweep-budget",
                "-500:100:3",
                "--out",
                &sweep,
            ],
            "--sweep-budget",
        ),
        (
            vec!["figure", "preset:ur5", "--yaw", "nan", "--out", &svg],
            "--yaw",
        ),
        (
            vec!["figure", "preset:ur5", "--pitch", "inf", "--out", &svg],
            "--pitch",
        ),
        (
            vec!["capability", "preset:ur5", "--voxel", "nan", "--out", &svg],
            "--voxel",
        ),
    ] {
        let r = opspace(&args);
        assert_refused(&r, &format!("error: {option}"));
        assert!(
            !std::path::Path::new(&svg).exists(),
            "{args:?} wrote its output"
        );
    }
}

#[test]
fn a_sweep_keeps_every_budgets_design_and_refuses_a_budget_no_arm_has() {
    let out = dir().join("close-budgets");
    let paper = format!("preset:{PAPER}");
    let r = opspace(&[
        "optimize",
        &paper,
        "--sweep-budget",
        "700:700.04:3",
        "--max-iterations",
        "3",
        "--restarts",
        "0",
        "--out",
        &out.display().to_string(),
    ]);
    assert_eq!(r.code, Some(0), "{}", r.err);
    let table: Value = serde_json::from_str(&read(&out.join("sweep.json"))).unwrap();
    let files: Vec<&str> = table["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["file"].as_str().unwrap())
        .collect();
    assert_eq!(
        files,
        [
            "budget-700.json",
            "budget-700.02.json",
            "budget-700.04.json"
        ]
    );
    for f in files {
        assert!(out.join(f).is_file(), "{f}");
    }
    // 1e300 N·m: refused before the run, in a short message.
    let r = opspace(&[
        "optimize",
        &paper,
        "--sweep-budget",
        "1e300:1e308:2",
        "--out",
        &dir().join("huge").display().to_string(),
    ]);
    assert_refused(&r, "--sweep-budget: 1e308 N·m is more than 8e7 N·m");
    let r = opspace(&[
        "optimize",
        &paper,
        "--sweep-budget",
        "1e5:1e300:2",
        "--out",
        &dir().join("huge").display().to_string(),
    ]);
    assert_refused(&r, "--sweep-budget: 1e300 N·m is more than 8e7 N·m");
    assert!(r.err.len() < 200, "{}", r.err);
    assert!(!dir().join("huge").exists());
}

#[test]
fn a_syntax_error_in_a_design_is_reported_as_itself_with_its_place() {
    // Found: any syntax error in a chain JSON read as "unknown field `source`" (the
    // planar parser's complaint about the chain's first key).
    let ur5 = opspace(&["preset", "ur5"]).out;
    for (what, text, want) in [
        (
            "trailing comma",
            ur5.replacen("\"armature\": 0.0", "\"armature\": 0.0,", 1),
            "error: joints[0]: key must be a string at line 39 column 23",
        ),
        (
            "NaN",
            ur5.replacen("\"armature\": 0.0", "\"armature\": NaN", 1),
            "error: joints[0].armature: expected value at line 39",
        ),
        (
            "1e999",
            ur5.replacen("\"armature\": 0.0", "\"armature\": 1e999", 1),
            "error: joints[0].armature: number out of range at line 39",
        ),
        (
            "no form",
            r#"{"name": "x", "joint": []}"#.to_owned(),
            "error: design: neither \"links\" (a planar design) nor \"joints\"",
        ),
    ] {
        let file = write(&format!("syntax-{}.json", what.replace(' ', "-")), &text);
        let r = opspace(&["eval", &file, "--q", "0,0,0,0,0,0"]);
        assert_refused(&r, want);
        assert!(!r.err.contains("source"), "{what}: {}", r.err);
        if what != "no form" {
            assert!(r.err.contains("line"), "{what}: {}", r.err);
        }
    }
}

#[test]
fn map_prints_what_eval_prints_where_ev_does_not_exist() {
    // Found: at a singular configuration `map` printed norm_e_max_speed 0.0 where `eval`
    // prints null, and the figure's heatmap CSV printed κ as `inf` where `map` leaves it
    // empty.
    let q = "0,0,0,0,0,0";
    let e = json(&opspace(&[
        "eval",
        "preset:ur5",
        "--task",
        "pose",
        "--q",
        q,
    ]));
    assert_eq!(e["norm_e_max_speed"], Value::Null);
    let map = [
        "map",
        "preset:ur5",
        "--task",
        "pose",
        "--joints",
        "1,2",
        "--at",
        q,
        "--grid",
        "2x2",
    ];
    let m = json(&opspace(&map));
    for figure in ["norm_e_max_speed", "cond_e_max_speed", "cond_e_zero"] {
        assert_eq!(m["metrics"][figure][0][0], Value::Null, "{figure}");
    }
    let csv = opspace(&[&map[..], &["--format", "csv"]].concat());
    assert_eq!(csv.code, Some(0), "{}", csv.err);
    let header: Vec<&str> = csv.out.lines().next().unwrap().split(',').collect();
    let first: Vec<&str> = csv.out.lines().nth(1).unwrap().split(',').collect();
    let field = |name: &str| first[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(field("norm_e_max_speed"), "");
    assert_eq!(field("cond_e_zero"), "");
    // The planar 3R's pose task at a stretched arm, through both.
    let p = "preset:planar-3r-orientation";
    let e = json(&opspace(&["eval", p, "--q", "0,0,0"]));
    let m = json(&opspace(&[
        "map", p, "--joints", "2,3", "--at", "0,0,0", "--grid", "1x1",
    ]));
    assert_eq!(e["norm_e_max_speed"], Value::Null);
    assert_eq!(
        m["metrics"]["norm_e_max_speed"][0][0],
        e["norm_e_max_speed"]
    );
}

#[test]
fn a_heatmaps_csv_is_the_maps_csv_streamed() {
    // Found: `figure --view heatmap --grid 3000x3000 --out big.csv` built the whole CSV in
    // memory (1.9 GB) and aborted. Now it is `map --format csv`, streamed into --out.
    let small = dir().join("heat.csv");
    for design in [format!("preset:{PAPER}"), "preset:ur5".to_owned()] {
        let r = opspace(&[
            "figure",
            &design,
            "--view",
            "heatmap",
            "--grid",
            "20x10",
            "--out",
            &small.display().to_string(),
        ]);
        assert_eq!(r.code, Some(0), "{}", r.err);
        // The chain's heatmap is at its home, as `map`'s default is; the two-link arm's
        // covers both of its joints.
        let m = opspace(&["map", design.as_str(), "--grid", "20x10", "--format", "csv"]);
        assert_eq!(m.code, Some(0), "{}", m.err);
        let written = read(&small);
        assert!(!written.contains("inf"), "{design}");
        assert_eq!(written, m.out, "{design}");
    }
    // 1.2 million cells under a 100 MB address-space cap (the CSV alone is 240 MB).
    let big = dir().join("big-heat.csv");
    let r = shell(&format!(
        "ulimit -v 100000; \"$OPSPACE\" figure preset:{PAPER} --view heatmap --grid 1100x1100 --out {}",
        big.display()
    ));
    assert_eq!(r.code, Some(0), "{}", r.err);
    let lines =
        std::io::BufRead::lines(std::io::BufReader::new(std::fs::File::open(&big).unwrap()))
            .count();
    assert_eq!(lines, 1 + 1100 * 1100);
    std::fs::remove_file(&big).unwrap();
}

/// spatial.rs's two-joint arm.
const TWO_JOINTS: &str = include_str!("fixtures/two-joint-arm.urdf");

#[test]
fn a_refused_urdf_is_one_line_without_a_note_or_a_backtrace() {
    // Found: a URDF refused after loading printed its `note:` line before the error; a
    // URDF of 3 million empty elements needed over 2 GB and aborted under a cap with a
    // backtrace.
    let urdf = write("two.urdf", TWO_JOINTS);
    assert_refused(
        &opspace(&["eval", &urdf, "--q", "0,0", "--payload", "-1"]),
        "--payload",
    );
    assert_refused(
        &opspace(&[
            "eval",
            &urdf,
            "--q",
            "0,0",
            "--task",
            "pose",
            "--angular-weight",
            "0",
        ]),
        "--angular-weight",
    );
    let many = write(
        "many.urdf",
        &TWO_JOINTS.replace("</robot>", &format!("{}</robot>", "<g/>".repeat(3_000_000))),
    );
    let r = shell(&format!(
        "ulimit -v 300000; RUST_BACKTRACE=1 \"$OPSPACE\" eval {many} --q 0,0"
    ));
    assert_refused(
        &r,
        "error: urdf: line 7, column 1999905: more than 500000 elements",
    );
    assert!(!r.err.contains("backtrace"), "{}", r.err);
}
