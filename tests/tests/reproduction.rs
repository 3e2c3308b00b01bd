//! The paper's section 6 figures: ā0 and āv of the Fig. 5 and Fig. 6 designs, and the
//! design study (from Fig. 5, torque budget 742 N·m) reproduced and beaten.
//!
//! Sampling (README, "Reproduction"): a uniform 256 × 256 Cartesian grid over the square
//! of side 2·reach, every reachable point whose two-link solution lies in the presets'
//! joint box q1 ∈ [−90°, 90°], q2 ∈ [0°, 180°].
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use opspace::optimize::{optimize, Constraints, Objective, OptimizeOptions};
use opspace::{preset, summary, Arm, Space, Summary};

fn averages(name: &str) -> Summary {
    let arm = Arm::try_new(&preset(name).unwrap()).unwrap();
    summary(&arm, Space::Cartesian, [256, 256]).unwrap()
}

fn within(got: f64, printed: f64, rel: f64) -> bool {
    (got - printed).abs() <= rel * printed
}

#[test]
fn published_averages_within_15_percent_and_improvements_within_15_points() {
    let initial = averages("khatib-burdick-1986-initial");
    let optimized = averages("khatib-burdick-1986-optimized");
    for (what, got, printed) in [
        ("Fig. 5 ā0", initial.mean_iso_accel_zero, 38.3),
        ("Fig. 5 āv", initial.mean_iso_accel_max_speed, 19.0),
        ("Fig. 6 ā0", optimized.mean_iso_accel_zero, 59.7),
        ("Fig. 6 āv", optimized.mean_iso_accel_max_speed, 35.1),
    ] {
        assert!(
            within(got, printed, 0.15),
            "{what}: {got:.2} m/s² vs printed {printed}"
        );
    }
    let gain0 = 100.0 * (optimized.mean_iso_accel_zero / initial.mean_iso_accel_zero - 1.0);
    let gainv =
        100.0 * (optimized.mean_iso_accel_max_speed / initial.mean_iso_accel_max_speed - 1.0);
    assert!(
        (gain0 - 56.0).abs() <= 15.0,
        "ā0 gain {gain0:.1} % vs printed 56 %"
    );
    assert!(
        (gainv - 85.0).abs() <= 15.0,
        "āv gain {gainv:.1} % vs printed 85 %"
    );
}

#[test]
fn design_study_beats_the_printed_optimum_under_the_same_constraints() {
    let start = preset("khatib-burdick-1986-initial").unwrap();
    let constraints = Constraints {
        torque_budget: Some(742.0),
        ..Constraints::paper(&start).unwrap()
    };
    let report = optimize(&start, &constraints, &OptimizeOptions::default()).unwrap();
    assert_eq!(report.constraint_violation, 0.0, "every constraint holds");
    assert!(report.design.sum_peak_torque() <= 742.0 + 1e-9);
    let ours = summary(
        &Arm::try_new(&report.design).unwrap(),
        Space::Cartesian,
        [256, 256],
    )
    .unwrap();
    let paper = averages("khatib-burdick-1986-optimized");
    assert!(
        ours.mean_iso_accel_zero > paper.mean_iso_accel_zero,
        "ā0 {:.2} vs Fig. 6 {:.2}",
        ours.mean_iso_accel_zero,
        paper.mean_iso_accel_zero
    );
    assert!(
        ours.mean_iso_accel_max_speed > paper.mean_iso_accel_max_speed,
        "āv {:.2} vs Fig. 6 {:.2}",
        ours.mean_iso_accel_max_speed,
        paper.mean_iso_accel_max_speed
    );
    // The printed Fig. 6 design is itself feasible under these constraints.
    assert!(constraints.violation(&preset("khatib-burdick-1986-optimized").unwrap()) <= 0.0);
}

/// ā0 + āv and eq. 27's global cost of `design` on the 256 × 256 joint grid and on the
/// project's Cartesian grid (256², both elbows).
fn full_resolution(design: &opspace::Design) -> [(f64, f64); 2] {
    let arm = Arm::try_new(design).unwrap();
    [Space::Joint, Space::Cartesian].map(|space| {
        let s = summary(&arm, space, [256, 256]).unwrap();
        (
            s.mean_iso_accel_zero + s.mean_iso_accel_max_speed,
            s.global_cost.unwrap(),
        )
    })
}

#[test]
fn both_objectives_beat_the_printed_fig_6_at_full_resolution_on_both_grids() {
    // From the design study: the paper-cost optimizer fitted its 40 × 40 grid (0.193 there against
    // Fig. 6's 0.215) and lost on the 256 × 256 one (0.452 against 0.205).
    let start = preset("khatib-burdick-1986-initial").unwrap();
    let constraints = Constraints {
        torque_budget: Some(742.0),
        ..Constraints::paper(&start).unwrap()
    };
    let fig6 = preset("khatib-burdick-1986-optimized").unwrap();
    assert!(
        constraints.violation(&fig6) <= 0.0,
        "Fig. 6 is feasible here"
    );
    let printed = full_resolution(&fig6);
    for objective in [Objective::default_iso_accel(), Objective::PaperCost] {
        let options = OptimizeOptions::for_objective(objective);
        let report = optimize(&start, &constraints, &options).unwrap();
        assert_eq!(report.constraint_violation, 0.0, "{}", objective.name());
        assert!(constraints.violation(&report.design) <= 0.0);
        assert!(report.design.sum_peak_torque() <= 742.0 + 1e-9);
        let ours = full_resolution(&report.design);
        for (grid, (o, p)) in ["joint 256²", "Cartesian 256²"]
            .iter()
            .zip(ours.iter().zip(&printed))
        {
            match objective {
                Objective::PaperCost => assert!(
                    o.1 < p.1,
                    "paper-cost on the {grid} grid: global cost {:.4} vs Fig. 6 {:.4}",
                    o.1,
                    p.1
                ),
                Objective::IsoAccel { .. } => assert!(
                    o.0 > p.0,
                    "iso-accel on the {grid} grid: ā0 + āv {:.2} vs Fig. 6 {:.2}",
                    o.0,
                    p.0
                ),
            }
        }
        // The value the optimizer compared designs by is close to a finer grid's: the
        // polls' resolution has converged (0.5 % for ā0 + āv; eq. 27's cost, whose clamped
        // cells make it jump with the grid, within 10 %).
        let tolerance = match objective {
            Objective::PaperCost => 0.10,
            Objective::IsoAccel { .. } => 0.005,
        };
        let (a, b) = (report.after.objective, report.after.objective_check);
        assert!(
            (a - b).abs() <= tolerance * a.abs(),
            "{}: {a} at {}² vs {b} at {}²",
            objective.name(),
            report.resolution,
            report.check_resolution
        );
    }
}
