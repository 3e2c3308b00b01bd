//! The actuator model: a motor and a gear per joint, against the paper's two numbers (bit
//! for bit), the planar closed form against the general path with armature and drive
//! masses, and what a heavier actuator does. (Pinocchio's `model.armature` is checked in
//! `pinocchio.rs`.)
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use opspace::analysis::two_link::TwoLink;
use opspace::model::actuator::{ActuatorSpec, Drive, GearSpec, MotorSpec, Placement};
use opspace::model::chain_preset;
use opspace::model::planar_chain::chain_of;
use opspace::model::SerialChain;
use opspace::workspace::chain::chain_sample;
use opspace::{analyze, preset, summary, Arm, Design, Space, PRESET_NAMES};

fn motor(peak: f64, no_load_speed: f64, rotor_inertia: f64, mass: f64) -> MotorSpec {
    MotorSpec {
        name: "test".into(),
        source: String::new(),
        peak_torque: peak,
        stall_torque: None,
        rated_torque: None,
        no_load_speed,
        rotor_inertia,
        mass,
    }
}

fn gear(ratio: f64, efficiency: f64, mass: f64) -> GearSpec {
    GearSpec {
        name: "test".into(),
        source: String::new(),
        ratio,
        efficiency,
        max_output_torque: None,
        inertia: 0.0,
        mass,
    }
}

/// A direct drive (N = 1, η = 1, no mass, no rotor) whose line gives `peak` at rest and
/// exactly `at_speed` at `speed`: the no-load speed 2·peak/(peak − at_speed) rounded, then
/// moved an ulp at a time until the line's value is the same double.
fn paper_motor(peak: f64, at_speed: f64, speed: f64) -> ActuatorSpec {
    let mut no_load = speed * peak / (peak - at_speed);
    let drive = |w: f64| Drive {
        motor: motor(peak, w, 0.0, 0.0),
        gear: gear(1.0, 1.0, 0.0),
        placement: Placement::Before,
    };
    for _ in 0..64 {
        let got = drive(no_load).torque_at(speed);
        if got == at_speed {
            break;
        }
        no_load = if got < at_speed {
            no_load.next_up()
        } else {
            no_load.next_down()
        };
    }
    let a = ActuatorSpec::driven(drive(no_load), speed);
    assert_eq!((a.peak_torque, a.torque_at_max_speed), (peak, at_speed));
    a
}

fn with_paper_motors(d: &Design) -> Design {
    let mut d = d.clone();
    for l in &mut d.links {
        let a = &l.actuator;
        l.actuator = paper_motor(a.peak_torque, a.torque_at_max_speed, a.max_speed);
    }
    d
}

/// A motor whose line gives the paper's Γ̄0 and Γ̄v reproduces every number of today's
/// limits bit for bit: the validated arm, the analysis at configurations and the
/// Cartesian summary (the 2R fast path), for every planar preset.
#[test]
fn a_motor_with_the_papers_line_reproduces_todays_numbers_bit_for_bit() {
    for name in PRESET_NAMES {
        let limits = preset(name).unwrap();
        let driven = with_paper_motors(&limits);
        assert!(driven.links.iter().all(|l| l.actuator.drive.is_some()));
        let (a, b) = (
            Arm::try_new(&limits).unwrap(),
            Arm::try_new(&driven).unwrap(),
        );
        assert_eq!(a.links(), b.links(), "{name}");
        let n = a.dof();
        for k in 0..5 {
            let q: Vec<f64> = (0..n)
                .map(|i| 0.3 + 0.4 * k as f64 - 0.2 * i as f64)
                .collect();
            let (x, y) = (analyze(&a, &q, &[]).unwrap(), analyze(&b, &q, &[]).unwrap());
            assert_eq!(
                x.iso_accel_zero.radius.to_bits(),
                y.iso_accel_zero.radius.to_bits()
            );
            assert_eq!(
                x.iso_accel_max_speed.radius.to_bits(),
                y.iso_accel_max_speed.radius.to_bits()
            );
        }
        if a.is_two_link() {
            let s = |arm: &Arm| summary(arm, Space::Cartesian, [64, 64]).unwrap();
            assert_eq!(s(&a), s(&b), "{name}");
        }
        // And the file round trip keeps the drive.
        let back = Design::from_json(&driven.to_json()).unwrap();
        assert_eq!(back, driven);
    }
}

fn drive_on(d: &mut Design, link: usize, mass: f64, ratio: f64, placement: Placement) {
    let speed = d.links[link].actuator.max_speed;
    let drive = Drive {
        motor: motor(3.0, 600.0, 3e-5, 0.7 * mass),
        gear: gear(ratio, 0.8, 0.3 * mass),
        placement,
    };
    d.links[link].actuator = ActuatorSpec::driven(drive, speed);
}

/// The 2R closed form (eqs. 29–33 with joint 2's armature on A₂₂ and joint 1's in Ĩ1) and
/// the general path agree on an arm with drives on both joints, each placement, to 1e-12
/// relative; and the drive's mass, placed before joint 2, is link 1's far end by hand.
#[test]
fn the_closed_form_and_the_general_path_agree_with_drives() {
    for placement in [Placement::Before, Placement::After] {
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        drive_on(&mut d, 0, 4.0, 120.0, placement);
        drive_on(&mut d, 1, 2.0, 60.0, placement);
        let arm = Arm::try_new(&d).unwrap();
        assert!((arm.links()[0].armature - 120.0f64.powi(2) * 3e-5).abs() < 1e-12);
        let chain = chain_of(&arm).unwrap();
        let tl = TwoLink::new(&arm).unwrap();
        for k in 0..7 {
            let q = [-1.2 + 0.4 * k as f64, 0.2 + 0.4 * k as f64];
            let fast = tl.sample_at(q, 1.0).unwrap();
            let general = chain_sample(&chain, &q).unwrap();
            for (x, y, what) in [
                (fast.iso_accel_zero, general.iso_accel_zero, "r0"),
                (fast.iso_accel_max_speed, general.iso_accel_max_speed, "rv"),
                (fast.norm_e_zero, general.norm_e_zero, "‖E0‖"),
                (fast.iso_force, general.iso_force, "iso force"),
            ] {
                assert!(
                    (x - y).abs() <= 1e-12 * y.abs().max(1e-9),
                    "{what} at {q:?}: {x} vs {y}"
                );
            }
        }
        // By hand: 2 kg at (l1, 0) on link 1 (before), or at link 2's joint (after).
        let plain = Arm::try_new(&preset("khatib-burdick-1986-initial").unwrap()).unwrap();
        let (l1, m1, r1, i1) = {
            let l = plain.links()[0];
            (l.length, l.mass, l.com[0], l.inertia)
        };
        let got = arm.links()[0];
        match placement {
            Placement::Before => {
                let m = m1 + 2.0;
                let c = (m1 * r1 + 2.0 * l1) / m;
                let i = i1 + m1 * (r1 - c).powi(2) + 2.0 * (l1 - c).powi(2);
                assert!((got.mass - m).abs() < 1e-12 && (got.com[0] - c).abs() < 1e-12);
                assert!((got.inertia - i).abs() < 1e-12, "{} vs {i}", got.inertia);
            }
            Placement::After => {
                // Joint 1's own 4 kg sits at its axis on link 1: mass, no inertia about it.
                assert!((got.mass - (m1 + 4.0)).abs() < 1e-12);
                let about_joint = |m: f64, c: f64, i: f64| i + m * c * c;
                assert!(
                    (about_joint(got.mass, got.com[0], got.inertia) - about_joint(m1, r1, i1))
                        .abs()
                        < 1e-9
                );
            }
        }
    }
}

/// A heavier actuator at a joint lowers r0: the joints below carry its weight and its
/// inertia (the 2R arm's elbow drive on the upper arm, the Panda's elbow drive on link 3),
/// at every configuration tried; its armature alone lowers r0 too.
#[test]
fn a_heavier_actuator_lowers_r0() {
    let r0_planar = |mass: f64, rotor: f64| {
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        drive_on(&mut d, 1, mass, 60.0, Placement::Before);
        if let Some(drive) = &mut d.links[1].actuator.drive {
            drive.motor.rotor_inertia = rotor;
        }
        let arm = Arm::try_new(&d).unwrap();
        (0..6)
            .map(|k| {
                let q = [-1.0 + 0.35 * k as f64, 0.4 + 0.4 * k as f64];
                analyze(&arm, &q, &[]).unwrap().iso_accel_zero.radius
            })
            .collect::<Vec<_>>()
    };
    let light = r0_planar(0.5, 3e-5);
    let heavy = r0_planar(5.0, 3e-5);
    let big_rotor = r0_planar(0.5, 3e-4);
    for k in 0..light.len() {
        assert!(
            heavy[k] < light[k],
            "mass, config {k}: {} vs {}",
            heavy[k],
            light[k]
        );
        assert!(
            big_rotor[k] < light[k],
            "rotor, config {k}: {} vs {}",
            big_rotor[k],
            light[k]
        );
    }
    let r0_panda = |mass: f64| {
        let mut d = chain_preset("franka-panda").unwrap();
        let j = &mut d.joints[3];
        let drive = Drive {
            motor: motor(2.0, 600.0, 1e-5, mass),
            gear: GearSpec {
                max_output_torque: Some(j.actuator.peak_torque),
                ..gear(100.0, 0.9, 0.0)
            },
            placement: Placement::Before,
        };
        j.actuator = ActuatorSpec::driven(drive, j.actuator.max_speed);
        let chain = SerialChain::try_new(&d).unwrap();
        (0..6)
            .map(|k| {
                let q: Vec<f64> = (0..7)
                    .map(|i| {
                        let r = chain.workspace().joint_ranges()[i];
                        r.min + (r.max - r.min) * (0.2 + 0.1 * k as f64 + 0.05 * i as f64) % 1.0
                    })
                    .collect();
                chain_sample(&chain, &q).unwrap().iso_accel_zero
            })
            .collect::<Vec<_>>()
    };
    let (light, heavy) = (r0_panda(0.2), r0_panda(6.0));
    for k in 0..light.len() {
        assert!(
            heavy[k] < light[k],
            "Panda config {k}: {} vs {}",
            heavy[k],
            light[k]
        );
    }
}

/// Errors name the field: a drive past its top speed, and the two forms mixed.
#[test]
fn drive_errors_name_the_field() {
    let mut d = preset("khatib-burdick-1986-initial").unwrap();
    drive_on(&mut d, 1, 1.0, 400.0, Placement::Before);
    let e = Arm::try_new(&d).unwrap_err();
    assert_eq!(e.field().to_string(), "links[1].actuator.max_speed", "{e}");
    let text = d.to_json().replacen(
        "\"max_speed\": 2.0,",
        "\"max_speed\": 2.0, \"peak_torque\": 5,",
        2,
    );
    let e = Design::from_json(&text).unwrap_err();
    assert!(e.to_string().contains("not both"), "{e}");
}
