//! The explorer's motors and gears: a joint's actuator switched from its limits to a motor
//! and a gear of the catalogue (what follows shown, the analysis the core's), and the
//! optimize panel's drive study under a mass budget, applied.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

mod common;
use common::harness;

use egui_kittest::kittest::Queryable;
use opspace::workspace::{summary, Space};
use opspace::Arm;

#[test]
fn a_link_driven_by_a_catalogue_motor_shows_what_follows_and_is_analysed_as_the_core_does() {
    let mut h = harness();
    // Link 1's actuator combo (labelled "actuator", as link 2's).
    h.get_all_by_label("actuator").next().unwrap().click();
    h.run_steps(2);
    h.get_by_label("motor and gear").click();
    h.run_steps(4);
    let design = h.state().design().unwrap().clone();
    let drive = design.links[0]
        .actuator
        .drive
        .clone()
        .expect("link 1 is driven");
    // The drive nearest the paper's 500 N·m, at 2 rad/s.
    let peak = design.links[0].actuator.peak_torque;
    assert!((peak - drive.torque_at(0.0)).abs() < 1e-12);
    assert!(design.links[1].actuator.drive.is_none());
    h.get_by_label_contains("top speed");
    // The torque study, shown by default, says why it will refuse this design.
    h.get_by_label_contains("Joint 1's actuator is a motor and a gear");
    // The torque fields of a driven link are gone (they follow from the drive).
    assert_eq!(h.query_all_by_label("peak torque (N·m)").count(), 1);
    // What the summary shows is the core's for this design.
    let arm = Arm::try_new(&design).unwrap();
    let want = summary(&arm, Space::Cartesian, [128, 128]).unwrap();
    let shown = h.state().summary().unwrap();
    assert!((shown.mean_iso_accel_zero - want.mean_iso_accel_zero).abs() < 1e-9);
    // Back to the limits: the drive's torques stay, its mass and rotor go.
    h.get_all_by_label("actuator").next().unwrap().click();
    h.run_steps(2);
    h.get_by_label("by its limits").click();
    h.run_steps(3);
    let a = &h.state().design().unwrap().links[0].actuator;
    assert!(a.drive.is_none());
    assert_eq!(a.peak_torque, peak);
}

#[test]
fn the_drive_study_chooses_motors_within_the_mass_budget_and_applies() {
    let mut h = harness();
    h.get_by_label("motors and gears").click();
    h.run_steps(2);
    h.get_by_label("Optimize").click();
    h.run_steps(2);
    h.state_mut().run_optimizer_to_end();
    h.run_steps(3);
    h.get_by_label_contains("drives ");
    h.get_by_label("Apply").click();
    h.run_steps(3);
    let design = h.state().design().unwrap().clone();
    assert!(design.links.iter().all(|l| l.actuator.drive.is_some()));
    let mass: f64 = design.links.iter().map(|l| l.actuator.mass()).sum();
    assert!(mass <= 4.0 + 1e-9, "{mass}");
    assert!(
        h.state().session().reference().is_some(),
        "the start is pinned"
    );
}
