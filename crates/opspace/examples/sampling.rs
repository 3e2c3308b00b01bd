//! How the section 6 averages depend on how the workspace is sampled: prints the README's
//! sensitivity table. `cargo run --release -p opspace --example sampling`
#![allow(clippy::print_stdout, clippy::unwrap_used)]

use std::f64::consts::{FRAC_PI_2, PI};

use opspace::design::WorkspaceSpec;
use opspace::{preset, summary, Arm, Space, Summary};

fn averages(name: &str, ranges: &[[f64; 2]], space: Space) -> Summary {
    let mut d = preset(name).unwrap();
    d.workspace = Some(WorkspaceSpec {
        joint_ranges: ranges.to_vec(),
        ..WorkspaceSpec::default()
    });
    summary(&Arm::try_new(&d).unwrap(), space, [256, 256]).unwrap()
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
    }
    println!("| paper (section 6) | not stated | 38.3 / 19.0 | 59.7 / 35.1 | +56 % | +85 % |");
}
