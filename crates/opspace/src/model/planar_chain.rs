//! A planar design written as a serial chain: the planar designs are one way to write the
//! chain (axes along z, gravity along −y, the task x, y and, with orientation, rz).
//!
//! Link i becomes a continuous joint about z at (l_{i−1}, 0, 0) in the previous link's
//! frame, its centre of mass (r_x, r_y, 0) and its inertia I about z (a lamina: ixx = iyy =
//! I/2, which planar motion never excites); the tool sits at (l_n, 0, 0) in the last link, or at (l_n + d_x, d_y, 0)
//! turned by the tool's angle about z.
//! The workspace box, margins and cost weights are carried over.

use crate::error::DesignError;
use crate::model::chain::{
    BodySpec, Coordinate, FrameSpec, InertiaSpec, JointKind, JointSpec, JointsDesign, SerialChain,
    ToolTask,
};
use crate::model::planar::{ActuatorSpec, Arm, WorkspaceSpec};

/// The chain design of a planar arm.
#[must_use]
pub fn chain_design_of(arm: &Arm, name: &str) -> JointsDesign {
    let links = arm.links();
    let joints = links
        .iter()
        .enumerate()
        .map(|(i, l)| JointSpec {
            name: format!("joint{}", i + 1),
            kind: JointKind::Continuous,
            origin: FrameSpec {
                xyz: [if i == 0 { 0.0 } else { links[i - 1].length }, 0.0, 0.0],
                rpy: [0.0; 3],
            },
            axis: [0.0, 0.0, 1.0],
            limits: None,
            actuator: ActuatorSpec::limits(l.limits_zero.max, l.limits_max_speed.max, l.max_speed),
            armature: l.armature,
            link: BodySpec {
                name: format!("link{}", i + 1),
                mass: l.mass,
                com: [l.com[0], l.com[1], 0.0],
                // The two halves sum to I exactly, a subnormal I included (where I/2
                // rounds to 0), so that the moments keep the triangle inequality.
                inertia: InertiaSpec::principal(
                    l.inertia - 0.5 * l.inertia,
                    0.5 * l.inertia,
                    l.inertia,
                ),
            },
        })
        .collect();
    let mut coordinates = vec![Coordinate::X, Coordinate::Y];
    if arm.has_orientation() {
        coordinates.push(Coordinate::Rz);
    }
    JointsDesign {
        name: name.to_owned(),
        source: "planar design".to_owned(),
        gravity: [0.0, -arm.gravity(), 0.0],
        joints,
        tool: {
            let [dx, dy, turn] = arm.tool_offset();
            FrameSpec {
                xyz: [links.last().map_or(0.0, |l| l.length) + dx, dy, 0.0],
                rpy: [0.0, 0.0, turn],
            }
        },
        // The planar arm's payload is in its last link already (`Arm::try_new`).
        payload: None,
        task: ToolTask {
            coordinates,
            angular_weight: arm.angular_weight(),
        },
        home: None,
        workspace: Some(WorkspaceSpec {
            joint_ranges: arm
                .workspace()
                .joint_ranges()
                .iter()
                .map(|r| [r.min, r.max])
                .collect(),
            edge_margin: arm.workspace().edge_margin(),
            singularity_margin: arm.workspace().singularity_margin(),
        }),
        cost: Some(arm.workspace().cost_weights()),
    }
}

/// The serial chain of a planar arm. A planar design may carry a link with no mass and
/// no inertia (the analysis then refuses each configuration, A(q) being singular, as the
/// planar closed forms do), so the chain is built with the model's checks only, not the
/// URDF import's refusal of a joint that moves no mass.
///
/// # Errors
/// Only if the planar arm's numbers fail the chain's own checks (they do not for a valid
/// arm: tested on every preset, and across the design limits by the property tests).
pub fn chain_of(arm: &Arm) -> Result<SerialChain, DesignError> {
    SerialChain::assemble(&chain_design_of(arm, ""))
}

/// An error about the chain of a planar arm, named as the planar design names it: the
/// chain's `joints` are the design's `links`.
#[must_use]
pub fn as_links(e: DesignError) -> DesignError {
    match e.field().strip_prefix(&"joints".into()) {
        Some(rest) => {
            let field = crate::error::FieldPath::from("links").join(&rest);
            e.with_field(field)
        }
        None => e,
    }
}
