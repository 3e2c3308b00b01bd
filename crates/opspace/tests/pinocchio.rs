//! The spatial core against Pinocchio 4.1 (fixtures from `scripts/pinocchio-fixtures.py`,
//! committed): the Panda (fingers locked) and the UR5 at random configurations and rates,
//! every block to 1e-9 relative to the block's largest entry.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use nalgebra::DMatrix;
use opspace::analysis::chain::analyze_chain;
use opspace::dynamics::chain::{inverse_dynamics, Kinematics};
use opspace::model::urdf::import;
use opspace::model::{FrameSpec, JointsDesign, PayloadSpec, SerialChain, ToolTask};
use serde_json::Value;

const TOL: f64 = 1e-9;

fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(v.clone()).unwrap();
    DMatrix::from_fn(rows.len(), rows[0].len(), |r, c| rows[r][c])
}

fn vector(v: &Value) -> Vec<f64> {
    serde_json::from_value(v.clone()).unwrap()
}

fn assert_close(ours: &DMatrix<f64>, theirs: &DMatrix<f64>, what: &str) {
    assert_eq!(ours.shape(), theirs.shape(), "{what}");
    let scale = theirs.abs().max().max(1e-300);
    let diff = (ours - theirs).abs().max();
    assert!(
        diff <= TOL * scale,
        "{what}: differs by {diff:e} (scale {scale:e})\nours {ours}\ntheirs {theirs}"
    );
}

fn column(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v)
}

fn check(urdf: &str, fixture: &str, tip: &str) {
    let fixture: Value = serde_json::from_str(fixture).unwrap();
    check_samples(urdf, tip, &fixture["samples"], |_| {}, tip);
}

/// Every block of `samples` against the chain of `urdf` to `tip`, edited by `edit`.
fn check_samples(
    urdf: &str,
    tip: &str,
    samples: &Value,
    edit: impl Fn(&mut JointsDesign),
    label: &str,
) {
    for (task_name, task) in [
        ("position", ToolTask::position()),
        ("pose", ToolTask::pose()),
    ] {
        let mut design = import(urdf, Some(tip), task).unwrap().design;
        edit(&mut design);
        let chain = SerialChain::try_new(&design).unwrap();
        for (s, sample) in samples.as_array().unwrap().iter().enumerate() {
            let what = |name: &str| format!("{label} sample {s} {task_name}: {name}");
            let q = vector(&sample["q"]);
            let qd = vector(&sample["qd"]);
            let a = analyze_chain(&chain, &q, &qd).unwrap();
            let tool = a.placement.tool_in_base.to_array();
            assert_close(
                &column(&tool),
                &column(&vector(&sample["tool_in_base"])),
                &what("tool"),
            );
            assert_close(
                &a.model.mass_matrix,
                &matrix(&sample["mass_matrix"]),
                &what("M"),
            );
            assert_close(
                &column(a.gravity_torque.as_slice()),
                &column(&vector(&sample["gravity_torque"])),
                &what("g"),
            );
            let k = Kinematics::of(&chain, &q);
            let b = inverse_dynamics(&chain, &k, &qd, &[]) - inverse_dynamics(&chain, &k, &[], &[]);
            assert_close(
                &column(b.as_slice()),
                &column(&vector(&sample["coriolis_torque"])),
                &what("b"),
            );
            assert_close(
                &opspace::dynamics::chain::jacobian(&a.placement),
                &matrix(&sample["jacobian"]),
                &what("J"),
            );
            // J̇q̇ from the one-pass velocity products, all six rows (the pose task's h).
            let want_h = vector(&sample["jdot_qdot"]);
            if task_name == "pose" {
                assert_close(
                    &column(a.jdot_qdot.as_slice()),
                    &column(&want_h),
                    &what("J̇q̇"),
                );
            } else {
                assert_close(
                    &column(a.jdot_qdot.as_slice()),
                    &column(&want_h[..3]),
                    &what("J̇q̇"),
                );
            }
            let t = &sample["tasks"][task_name];
            assert_close(
                a.model.lambda.as_ref().unwrap(),
                &matrix(&t["lambda"]),
                &what("Λ"),
            );
            assert_close(&a.model.e, &matrix(&t["e"]), &what("E"));
            // γ is a difference of torques of the peak's size: 1e-9 of the peak.
            let peak = chain
                .joints()
                .iter()
                .map(|j| j.limits_zero.max)
                .fold(0.0, f64::max);
            for (name, ours, theirs) in [
                ("γ0", a.gamma_zero.gamma.clone(), vector(&t["gamma_zero"])),
                (
                    "γv",
                    a.gamma_max_speed.as_ref().unwrap().gamma.clone(),
                    vector(&t["gamma_max_speed"]),
                ),
            ] {
                for (x, y) in ours.iter().zip(&theirs) {
                    assert!((x - y).abs() <= TOL * peak, "{}: {x} vs {y}", what(name));
                }
            }
            let e_scale: f64 = (0..chain.dof())
                .map(|i| a.model.e.column(i).norm() * chain.joints()[i].limits_zero.max)
                .sum();
            for (name, ours, theirs) in [
                (
                    "r0",
                    a.iso_accel_zero.radius,
                    t["iso_accel_zero"].as_f64().unwrap(),
                ),
                (
                    "rv",
                    a.iso_accel_max_speed.radius,
                    t["iso_accel_max_speed"].as_f64().unwrap(),
                ),
            ] {
                assert!(
                    (ours - theirs).abs() <= TOL * e_scale,
                    "{}: {ours} vs {theirs}",
                    what(name)
                );
            }
        }
    }
}

#[test]
fn the_panda_matches_pinocchio() {
    check(
        include_str!("../../../assets/robots/panda/panda.urdf"),
        include_str!("fixtures/pinocchio-panda.json"),
        "panda_hand_tcp",
    );
}

#[test]
fn the_ur5_matches_pinocchio() {
    check(
        include_str!("../../../assets/robots/ur5/ur5_robot.urdf"),
        include_str!("fixtures/pinocchio-ur5.json"),
        "ee_link",
    );
}

/// The payload fixtures: the tool point moved by an offset and a rotation, and 0, 1 and
/// 5 kg fixed there (Pinocchio: a body appended to the last joint).
fn check_payloads(urdf: &str, fixture: &str, tip: &str) {
    let fixture: Value = serde_json::from_str(fixture).unwrap();
    let cases = fixture["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 3);
    for case in cases {
        let tcp: FrameSpec = serde_json::from_value(case["tcp"].clone()).unwrap();
        let payload: PayloadSpec = serde_json::from_value(case["payload"].clone()).unwrap();
        let label = format!("{tip} with {} kg at the tool point", payload.mass);
        check_samples(
            urdf,
            tip,
            &case["samples"],
            |d| {
                d.tool = d.tool.then(&tcp);
                d.payload = Some(payload);
            },
            &label,
        );
    }
}

#[test]
fn the_panda_with_a_payload_at_an_offset_tool_point_matches_pinocchio() {
    check_payloads(
        include_str!("../../../assets/robots/panda/panda.urdf"),
        include_str!("fixtures/pinocchio-panda-payload.json"),
        "panda_hand_tcp",
    );
}

#[test]
fn the_ur5_with_a_payload_at_an_offset_tool_point_matches_pinocchio() {
    check_payloads(
        include_str!("../../../assets/robots/ur5/ur5_robot.urdf"),
        include_str!("fixtures/pinocchio-ur5-payload.json"),
        "ee_link",
    );
}

/// The paper's Fig. 5 arm with 0, 1 and 5 kg at its tool point plus an offset, and 3 kg at
/// a tool point off the last link's end (turned about z), against
/// Pinocchio's model of the same arm with the payload appended (revolute z joints,
/// laminas): through the chain, through the planar closed forms and through the two-link
/// fast path of maps and summaries, which all take the payload from the one `Arm`.
#[test]
fn the_planar_arm_with_a_payload_matches_pinocchio() {
    let fixture: Value =
        serde_json::from_str(include_str!("fixtures/pinocchio-planar-payload.json")).unwrap();
    let cases = fixture["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 4);
    for case in cases {
        let mut design = opspace::preset("khatib-burdick-1986-initial").unwrap();
        design.payload = Some(serde_json::from_value(case["payload"].clone()).unwrap());
        // The last case's tool point is off the link's end (and turned).
        design.tool = serde_json::from_value(case["tool"].clone()).unwrap();
        let arm = opspace::Arm::try_new(&design).unwrap();
        let mass = case["payload"]["mass"].as_f64().unwrap();
        for (s, sample) in case["samples"].as_array().unwrap().iter().enumerate() {
            let what = |name: &str| format!("planar, {mass} kg, sample {s}: {name}");
            let q = vector(&sample["q"]);
            let qd = vector(&sample["qd"]);
            let chain = opspace::analyze(&arm, &q, &qd).unwrap();
            let closed = opspace::analysis::analyze_closed_form(&arm, &q, &qd).unwrap();
            for (path, m, g, j) in [
                (
                    "chain",
                    &chain.model.mass_matrix,
                    chain.gravity_torque.as_slice(),
                    chain.model.jacobian.clone(),
                ),
                (
                    "closed form",
                    &closed.model.mass_matrix,
                    closed.gravity_torque.as_slice(),
                    closed.model.jacobian.clone(),
                ),
            ] {
                assert_close(
                    m,
                    &matrix(&sample["mass_matrix"]),
                    &what(&format!("{path} M")),
                );
                assert_close(
                    &column(g),
                    &column(&vector(&sample["gravity_torque"])),
                    &what(&format!("{path} g")),
                );
                assert_close(
                    &j,
                    &matrix(&sample["jacobian_xy"]),
                    &what(&format!("{path} J")),
                );
            }
            let c = opspace::model::planar_chain::chain_of(&arm).unwrap();
            let k = Kinematics::of(&c, &q);
            let b = inverse_dynamics(&c, &k, &qd, &[]) - inverse_dynamics(&c, &k, &[], &[]);
            assert_close(
                &column(b.as_slice()),
                &column(&vector(&sample["coriolis_torque"])),
                &what("b"),
            );
            let r0 = sample["iso_accel_zero"].as_f64().unwrap();
            let fast = opspace::workspace::sample(&arm, &q).unwrap().iso_accel_zero;
            for (path, ours) in [
                ("chain", chain.iso_accel_zero.radius),
                ("closed form", closed.iso_accel_zero.radius),
                ("two-link fast path", fast),
            ] {
                assert!(
                    (ours - r0).abs() <= TOL * r0.max(1.0),
                    "{}: {ours} vs {r0}",
                    what(&format!("{path} r0"))
                );
            }
        }
    }
}

/// A motor and a gear on every joint of the Panda against Pinocchio's model with
/// `model.armature` = N² (J_rotor + J_gear) and each drive's mass appended as a point mass
/// at its joint (on the parent link, or on the moved link for the joints the fixture
/// places `after`): A, g, b, E and the radii to 1e-9. The gear caps the torque at the
/// URDF's effort, so the limits are the URDF's and the drive changes the dynamics only.
#[test]
fn the_panda_with_motors_and_gears_matches_pinocchios_armature_and_bodies() {
    use opspace::model::actuator::{ActuatorSpec, Drive, GearSpec, MotorSpec, Placement};
    let fixture: Value =
        serde_json::from_str(include_str!("fixtures/pinocchio-panda-drives.json")).unwrap();
    let ratio = fixture["ratio"].as_f64().unwrap();
    let drives = fixture["drives"].as_array().unwrap().clone();
    let armature = vector(&fixture["armature"]);
    let edit = |d: &mut JointsDesign| {
        for (j, spec) in d.joints.iter_mut().zip(&drives) {
            let f = |k: &str| spec[k].as_f64().unwrap();
            let drive = Drive {
                motor: MotorSpec {
                    name: "test motor".into(),
                    source: String::new(),
                    peak_torque: 10.0,
                    stall_torque: None,
                    rated_torque: None,
                    no_load_speed: 600.0,
                    rotor_inertia: f("rotor_inertia"),
                    mass: f("mass"),
                },
                gear: GearSpec {
                    name: "test gear".into(),
                    source: String::new(),
                    ratio,
                    efficiency: 0.9,
                    max_output_torque: Some(j.actuator.peak_torque),
                    inertia: f("gear_inertia"),
                    mass: f("gear_mass"),
                },
                placement: if spec["placement"] == "after" {
                    Placement::After
                } else {
                    Placement::Before
                },
            };
            let want = (j.actuator.peak_torque, j.actuator.peak_torque);
            j.actuator = ActuatorSpec::driven(drive, j.actuator.max_speed);
            assert_eq!(
                (j.actuator.peak_torque, j.actuator.torque_at_max_speed),
                want
            );
        }
    };
    let urdf = include_str!("../../../assets/robots/panda/panda.urdf");
    let mut design = import(urdf, Some("panda_hand_tcp"), ToolTask::position())
        .unwrap()
        .design;
    edit(&mut design);
    let chain = SerialChain::try_new(&design).unwrap();
    for (joint, want) in chain.joints().iter().zip(&armature) {
        assert!(
            (joint.armature - want).abs() <= 1e-15,
            "{} vs {want}",
            joint.armature
        );
    }
    check_samples(
        urdf,
        "panda_hand_tcp",
        &fixture["samples"],
        edit,
        "panda with drives",
    );
}
