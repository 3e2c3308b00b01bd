//! How the section 6 averages depend on how the workspace is sampled: prints the README's
//! sensitivity table. `cargo run --release -p opspace --example sampling`
#![allow(clippy::print_stdout, clippy::unwrap_used)]

use std::f64::consts::{FRAC_PI_2, PI};

use opspace::design::WorkspaceSpec;
use opspace::kinematics::Elbow;
use opspace::workspace::summarize;
use opspace::{map, preset, summary, Arm, MapRequest, Space, Summary};

fn averages(name: &str, ranges: &[[f64; 2]], space: Space) -> Summary {
    let mut d = preset(name).unwrap();
    d.workspace = Some(WorkspaceSpec {
        joint_ranges: ranges.to_vec(),
        ..WorkspaceSpec::default()
    });
    summary(&Arm::try_new(&d).unwrap(), space, [256, 256]).unwrap()
}

/// The averages over the points of a 256² Cartesian grid on the elbow-up branch that lie
/// in the joint box and at least `inset` (m) inside both workspace boundaries
/// (|l1 − l2| + inset ≤ r ≤ l1 + l2 − inset).
fn inset_averages(name: &str, ranges: &[[f64; 2]], inset: f64) -> Summary {
    let mut d = preset(name).unwrap();
    d.workspace = Some(WorkspaceSpec {
        joint_ranges: ranges.to_vec(),
        ..WorkspaceSpec::default()
    });
    let (l1, l2) = (d.links[0].length, d.links[1].length);
    let arm = Arm::try_new(&d).unwrap();
    let m = map(&arm, &MapRequest::cartesian(256, 256, Elbow::Positive)).unwrap();
    let nx = m.x.len();
    let kept: Vec<_> = m
        .samples
        .iter()
        .enumerate()
        .filter(|(k, _)| {
            let r = m.x[k % nx].hypot(m.y[k / nx]);
            r >= (l1 - l2).abs() + inset && r <= l1 + l2 - inset
        })
        .filter_map(|(_, s)| *s)
        .collect();
    summarize(kept.iter())
}

fn print_row(label: &str, grid: &str, a: &Summary, b: &Summary) {
    println!(
        "| {label} | {grid} | {:.1} / {:.1} | {:.1} / {:.1} | {:+.0} % | {:+.0} % |",
        a.mean_iso_accel_zero,
        a.mean_iso_accel_max_speed,
        b.mean_iso_accel_zero,
        b.mean_iso_accel_max_speed,
        100.0 * (b.mean_iso_accel_zero / a.mean_iso_accel_zero - 1.0),
        100.0 * (b.mean_iso_accel_max_speed / a.mean_iso_accel_max_speed - 1.0),
    );
}

fn main() {
    let boxes: [(&str, Vec<[f64; 2]>); 4] = [
        (
            "q1 ∈ [−90°, 90°], q2 ∈ [0°, 180°] (default)",
            vec![[-FRAC_PI_2, FRAC_PI_2], [0.0, PI]],
        ),
        (
            "q1 ∈ [−180°, 180°], q2 ∈ [0°, 180°]",
            vec![[-PI, PI], [0.0, PI]],
        ),
        (
            "q1 ∈ [−180°, 180°], q2 ∈ [−180°, 180°]",
            vec![[-PI, PI], [-PI, PI]],
        ),
        (
            "q1 ∈ [−90°, 90°], q2 ∈ [−180°, 180°]",
            vec![[-FRAC_PI_2, FRAC_PI_2], [-PI, PI]],
        ),
    ];
    println!("| joint box | grid | Fig. 5 ā0 / āv | Fig. 6 ā0 / āv | gain ā0 | gain āv |");
    println!("|---|---|---|---|---|---|");
    for (label, ranges) in &boxes {
        for (space, grid) in [
            (Space::Cartesian, "Cartesian 256²"),
            (Space::Joint, "joint 256²"),
        ] {
            let a = averages("khatib-burdick-1986-initial", ranges, space);
            let b = averages("khatib-burdick-1986-optimized", ranges, space);
            print_row(label, grid, &a, &b);
        }
    }
    // Regions fitted after the fact: elbow up, a narrower q1 range, kept away from both
    // workspace boundaries. They reach the printed gains; they prove nothing about what
    // the authors did, only that the gap is the unstated averaging region.
    for (label, ranges, inset) in [
        (
            "elbow up, q1 ∈ [−60°, 30°], 0.05 m in from both boundaries",
            vec![[-PI / 3.0, PI / 6.0], [0.0, PI]],
            0.05,
        ),
        (
            "elbow up, q1 ∈ [−90°, 90°], 0.05 m in from both boundaries",
            vec![[-FRAC_PI_2, FRAC_PI_2], [0.0, PI]],
            0.05,
        ),
    ] {
        let a = inset_averages("khatib-burdick-1986-initial", &ranges, inset);
        let b = inset_averages("khatib-burdick-1986-optimized", &ranges, inset);
        print_row(label, "Cartesian 256², one elbow", &a, &b);
    }
    println!("| paper (section 6) | not stated | 38.3 / 19.0 | 59.7 / 35.1 | +56 % | +85 % |");
}
