//! The built-in spatial robots: the Franka Emika Panda and the UR5 from their URDFs
//! (example-robot-data 6.0.0, committed under `assets/robots/` with their licences), and the
//! PUMA 560 from its published inertial parameters.

use crate::algebra::rotation_from_rpy;
use crate::model::chain::{
    BodySpec, FrameSpec, InertiaSpec, JointKind, JointSpec, JointsDesign, ToolTask,
};
use crate::model::planar::ActuatorSpec;
use crate::model::urdf::{import, STANDARD_GRAVITY};

/// The names of the built-in spatial robots.
pub const CHAIN_PRESET_NAMES: [&str; 3] = ["franka-panda", "ur5", "puma-560"];

/// The Panda's URDF (example-robot-data 6.0.0, Apache-2.0).
pub const PANDA_URDF: &str = include_str!("../../../../assets/robots/panda/panda.urdf");

/// The UR5's URDF (example-robot-data 6.0.0, BSD).
pub const UR5_URDF: &str = include_str!("../../../../assets/robots/ur5/ur5_robot.urdf");

/// The URDF a built-in robot is imported from (`None` for the PUMA, built from its DH
/// parameters, and for unknown names): what the explorer re-imports to change the tip.
#[must_use]
pub fn chain_preset_urdf(name: &str) -> Option<&'static str> {
    match name {
        "franka-panda" => Some(PANDA_URDF),
        "ur5" => Some(UR5_URDF),
        _ => None,
    }
}

/// A built-in spatial robot with the position task, `None` for an unknown name.
#[must_use]
pub fn chain_preset(name: &str) -> Option<JointsDesign> {
    let mut design = match name {
        "franka-panda" => import(PANDA_URDF, None, ToolTask::position()).ok()?.design,
        "ur5" => import(UR5_URDF, None, ToolTask::position()).ok()?.design,
        "puma-560" => puma_560(),
        _ => return None,
    };
    design.home = chain_preset_home(name);
    Some(design)
}

/// The configuration a built-in robot opens at (rad): a bent, non-singular pose inside
/// the limits (the Panda's "ready" pose, the UR5 with its elbow up, the PUMA's nominal
/// table-top pose `qn`).
#[must_use]
pub fn chain_preset_home(name: &str) -> Option<Vec<f64>> {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    match name {
        "franka-panda" => Some(vec![
            0.0,
            -FRAC_PI_4,
            0.0,
            -3.0 * FRAC_PI_4,
            0.0,
            FRAC_PI_2,
            FRAC_PI_4,
        ]),
        "ur5" => Some(vec![0.0, -FRAC_PI_2 + 0.4, 1.2, -FRAC_PI_2, FRAC_PI_2, 0.0]),
        "puma-560" => Some(vec![0.0, FRAC_PI_4, PI, 0.0, FRAC_PI_4, 0.0]),
        _ => None,
    }
}

/// The PUMA 560 (6 revolute joints) in standard Denavit–Hartenberg form, from the
/// Robotics Toolbox's `Puma560` model (Corke; MIT licence), which carries the inertial
/// parameters of Armstrong, Khatib & Burdick 1986 as revised by Corke & Armstrong-Hélouvry
/// 1994, with the motor inertias Jm and gear ratios G; the armature is Jm·G².
///
/// Torque limits (N·m at the joint): 97.6, 186.4, 89.4, 24.2, 20.1, 21.3, the values the
/// time-optimal trajectory literature quotes for the PUMA 560 (not checked against
/// Unimation's data sheet here). Joint speed limits are an assumption of ours (no source
/// above gives them): 2.0 rad/s for joints 1–3 and 4.0 rad/s for the wrist. Link 1's inertia
/// (0.35 kg·m² about its joint, the only moment that enters its dynamics) is completed
/// to a physical tensor with 0.175 kg·m² about the two other axes. Link 3's published
/// moments (0.066, 0.086, 0.0125 kg·m²) break the triangle inequality (0.086 > 0.066 + 0.0125:
/// no rigid body has them, and the chain refuses them); the preset raises the smallest to
/// 0.020 kg·m², the least change that makes it one.
#[must_use]
pub fn puma_560() -> JointsDesign {
    use std::f64::consts::FRAC_PI_2;
    let deg = std::f64::consts::PI / 180.0;
    // d, a, α, I (xx, yy, zz), r, m, Jm, G, limits (deg), peak torque, speed: a row a link.
    type Row = (
        f64,
        f64,
        f64,
        [f64; 3],
        [f64; 3],
        f64,
        f64,
        f64,
        [f64; 2],
        f64,
        f64,
    );
    #[rustfmt::skip]
    let rows: [Row; 6] = [
        (0.672,   0.0,    FRAC_PI_2,  [0.175, 0.35, 0.175],        [0.0, 0.0, 0.0],           0.0,  200e-6, -62.6111, [-160.0, 160.0], 97.6,  2.0),
        (0.0,     0.4318, 0.0,        [0.13, 0.524, 0.539],        [-0.3638, 0.006, 0.2275],  17.4, 200e-6, 107.815,  [-45.0, 225.0],  186.4, 2.0),
        (0.15005, 0.0203, -FRAC_PI_2, [0.066, 0.086, 0.020],       [-0.0203, -0.0141, 0.070], 4.8,  200e-6, -53.7063, [-225.0, 45.0],  89.4,  2.0),
        (0.4318,  0.0,    FRAC_PI_2,  [1.8e-3, 1.3e-3, 1.8e-3],    [0.0, 0.019, 0.0],         0.82, 33e-6,  76.0364,  [-110.0, 170.0], 24.2,  4.0),
        (0.0,     0.0,    -FRAC_PI_2, [0.3e-3, 0.4e-3, 0.3e-3],    [0.0, 0.0, 0.0],           0.34, 33e-6,  71.923,   [-100.0, 100.0], 20.1,  4.0),
        (0.0,     0.0,    0.0,        [0.15e-3, 0.15e-3, 0.04e-3], [0.0, 0.0, 0.032],         0.09, 33e-6,  76.686,   [-266.0, 266.0], 21.3,  4.0),
    ];
    // Standard DH: link i's frame is Rz(q_i)·Tz(d_i)·Tx(a_i)·Rx(α_i) from frame i−1. The
    // chain's link frame is the joint's moved frame, Rz(q_i) only; the rest, D_i, is the
    // next joint's origin, and the DH link's inertial data move through D_i.
    let mut joints = Vec::with_capacity(6);
    let mut previous = FrameSpec::default();
    for (i, &(d, a, alpha, inertia, r, mass, jm, g, lim, peak, speed)) in rows.iter().enumerate() {
        let rot = rotation_from_rpy([alpha, 0.0, 0.0]);
        let com = glam::DVec3::new(a, 0.0, d) + rot * glam::DVec3::from_array(r);
        let tensor =
            rot * glam::DMat3::from_diagonal(glam::DVec3::from_array(inertia)) * rot.transpose();
        joints.push(JointSpec {
            name: format!("joint{}", i + 1),
            kind: JointKind::Revolute,
            origin: previous,
            axis: [0.0, 0.0, 1.0],
            limits: Some([lim[0] * deg, lim[1] * deg]),
            actuator: ActuatorSpec::limits(peak, peak, speed),
            armature: jm * g * g,
            link: BodySpec {
                name: format!("link{}", i + 1),
                mass,
                com: com.to_array(),
                inertia: InertiaSpec::from_matrix(tensor),
            },
        });
        previous = FrameSpec {
            xyz: [a, 0.0, d],
            rpy: [alpha, 0.0, 0.0],
        };
    }
    JointsDesign {
        name: "PUMA 560".to_owned(),
        source: "Robotics Toolbox Puma560 (Armstrong, Khatib & Burdick 1986; Corke & Armstrong-Hélouvry 1994); torque limits from the time-optimal control literature; speed limits assumed".to_owned(),
        gravity: [0.0, 0.0, -STANDARD_GRAVITY],
        joints,
        tool: previous,
        payload: None,
        task: ToolTask::position(),
        home: None,
        workspace: None,
        cost: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::chain::analyze_chain;
    use crate::model::SerialChain;

    #[test]
    fn every_spatial_preset_loads_and_has_a_finite_radius_at_home() {
        for name in CHAIN_PRESET_NAMES {
            let d = chain_preset(name).unwrap();
            let chain = SerialChain::try_new(&d).unwrap();
            let a = analyze_chain(&chain, chain.home(), &[]).unwrap();
            assert!(
                a.iso_accel_zero.radius > 0.0 && a.iso_accel_zero.radius.is_finite(),
                "{name}"
            );
            assert!(a.model.lambda.is_some(), "{name} home is singular");
        }
        assert!(chain_preset("nope").is_none());
    }

    #[test]
    fn the_puma_follows_its_dh_kinematics_and_carries_its_motor_inertias() {
        // The tool (the wrist centre) where the product of the standard DH transforms puts it.
        let chain = SerialChain::try_new(&puma_560()).unwrap();
        let q = [0.1, 0.7, -0.4, 0.3, 0.9, -0.2];
        let dh = |q: &[f64]| {
            let rows = [
                (0.672, 0.0, std::f64::consts::FRAC_PI_2),
                (0.0, 0.4318, 0.0),
                (0.15005, 0.0203, -std::f64::consts::FRAC_PI_2),
                (0.4318, 0.0, std::f64::consts::FRAC_PI_2),
                (0.0, 0.0, -std::f64::consts::FRAC_PI_2),
                (0.0, 0.0, 0.0),
            ];
            let mut t = glam::DAffine3::IDENTITY;
            for (i, (d, a, alpha)) in rows.iter().enumerate() {
                t = t
                    * glam::DAffine3::from_rotation_z(q[i])
                    * glam::DAffine3::from_translation(glam::DVec3::new(*a, 0.0, *d))
                    * glam::DAffine3::from_rotation_x(*alpha);
            }
            t.translation
        };
        let k = crate::dynamics::chain::Kinematics::of(&chain, &q);
        assert!((k.tool_in_base - dh(&q)).length() < 1e-12);
        // Armature Jm·G² of joint 2: 200e-6 · 107.815².
        assert!((chain.joints()[1].armature - 200e-6 * 107.815f64.powi(2)).abs() < 1e-12);
    }
}
