//! The serial chain in 3-D: the design file's `joints` form (what a user or the URDF
//! importer writes) and the validated [`SerialChain`] the algorithms use.
//!
//! A chain is a fixed root link and n ≤ [`MAX_JOINTS`] joints, each moving one child link;
//! a tool frame is fixed to the last link. Joint i's frame is its parent link's frame
//! times `origin` (xyz, then roll–pitch–yaw), times the joint's own motion about or along
//! its unit `axis` (given in the joint frame, as in URDF). A link's inertial data are in its
//! own frame: mass, centre of mass, and the inertia tensor about the centre of mass.

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

use crate::algebra::rotation_from_rpy;
use crate::error::{within, DesignError, FieldPath};
use crate::model::actuator::carried_masses;
use crate::model::body::{check_inertia, check_payload, Lump};
pub use crate::model::body::{
    BodySpec, FrameSpec, InertiaSpec, PayloadSpec, CHAIN_MASS, INERTIA_ENTRY, INERTIA_SLACK, OFFSET,
};
use crate::model::planar::limits::{self, Bounds};
use crate::model::planar::{
    ActuatorSpec, CostWeights, JointRange, TorqueLimits, Workspace, WorkspaceSpec, MAX_JOINTS,
};

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// Turns about its axis within position limits (rad).
    Revolute,
    /// Turns about its axis without limits (rad).
    Continuous,
    /// Slides along its axis within position limits (m).
    Prismatic,
}

/// One joint of the chain and its actuator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// The joint's name (the URDF's).
    #[serde(default)]
    pub name: String,
    /// How it moves.
    #[serde(rename = "type")]
    pub kind: JointKind,
    /// The joint frame in the parent link's frame.
    #[serde(default)]
    pub origin: FrameSpec,
    /// The axis in the joint frame (normalised on loading; must not be zero).
    pub axis: [f64; 3],
    /// Position limits `[lower, upper]` (rad, or m for a prismatic joint); required except
    /// for a continuous joint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<[f64; 2]>,
    /// The actuator: peak torque (N·m, or N), torque at max speed, max speed (rad/s or m/s).
    pub actuator: ActuatorSpec,
    /// Reflected rotor inertia added to A's diagonal (kg·m², or kg).
    #[serde(default)]
    pub armature: f64,
    /// The link the joint moves.
    pub link: BodySpec,
}

/// One operational coordinate of the tool, in the root frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[allow(missing_docs)]
pub enum Coordinate {
    X,
    Y,
    Z,
    Rx,
    Ry,
    Rz,
}

impl Coordinate {
    /// All six in the Jacobian's row order: linear x, y, z, then angular.
    pub const ALL: [Self; 6] = [Self::X, Self::Y, Self::Z, Self::Rx, Self::Ry, Self::Rz];

    /// The row of the 6 × n Jacobian (0..6).
    #[must_use]
    pub fn row(self) -> usize {
        self as usize
    }

    /// Whether it is an angular coordinate (weighted by eq. 20's w).
    #[must_use]
    pub fn is_angular(self) -> bool {
        self.row() >= 3
    }
}

/// The task of a chain: which of the tool's six coordinates, and eq. 20's weight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToolTask {
    /// The operational coordinates (any non-empty subset, each once); default: position.
    #[serde(default = "position")]
    pub coordinates: Vec<Coordinate>,
    /// w of eq. 20 (m/rad), applied to the angular coordinates.
    #[serde(default = "one")]
    pub angular_weight: f64,
}

fn position() -> Vec<Coordinate> {
    vec![Coordinate::X, Coordinate::Y, Coordinate::Z]
}

fn one() -> f64 {
    1.0
}

impl Default for ToolTask {
    fn default() -> Self {
        Self::position()
    }
}

impl ToolTask {
    /// x, y, z (m = 3), the default for spatial arms.
    #[must_use]
    pub fn position() -> Self {
        Self {
            coordinates: position(),
            angular_weight: 1.0,
        }
    }

    /// All six (m = 6).
    #[must_use]
    pub fn pose() -> Self {
        Self {
            coordinates: Coordinate::ALL.to_vec(),
            angular_weight: 1.0,
        }
    }

    /// The task named `position` or `pose` on the command line.
    #[must_use]
    pub fn named(name: &str) -> Option<Self> {
        match name {
            "position" => Some(Self::position()),
            "pose" => Some(Self::pose()),
            _ => None,
        }
    }
}

/// A serial chain as written in a design file (the `joints` form).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointsDesign {
    /// A human-readable name.
    #[serde(default)]
    pub name: String,
    /// Where the chain came from (a URDF and its tip link), for the reader.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub source: String,
    /// Gravity as a vector in the root frame (m/s²); URDFs get (0, 0, −9.81).
    pub gravity: [f64; 3],
    /// The joints from root to tip.
    pub joints: Vec<JointSpec>,
    /// The tool frame in the last link's frame: the tool centre point and its axes.
    #[serde(default)]
    pub tool: FrameSpec,
    /// What the tool holds (default nothing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub payload: Option<PayloadSpec>,
    /// The operational coordinates.
    #[serde(default)]
    pub task: ToolTask,
    /// The configuration the design opens at (one value per joint); default: each joint's
    /// 0 clamped into its limits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub home: Option<Vec<f64>>,
    /// The workspace box.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workspace: Option<WorkspaceSpec>,
    /// The weights of eq. 28.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost: Option<CostWeights>,
}

impl JointsDesign {
    /// Reads a chain design from JSON, strictly (see [`crate::model::planar::Design::from_json`]),
    /// and validates it.
    ///
    /// # Errors
    /// [`DesignError::Parse`] naming the field where reading stopped; the errors of
    /// [`SerialChain::try_new`].
    pub fn from_json(text: &str) -> Result<Self, DesignError> {
        let design: Self = crate::model::planar::read_object(text, "design", false)?;
        SerialChain::try_new(&design)?;
        Ok(design)
    }

    /// The design as pretty JSON.
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

/// One validated joint and the link it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The joint's name.
    pub name: String,
    /// The moved link's name.
    pub link_name: String,
    /// How it moves.
    pub kind: JointKind,
    /// Rotation of the joint frame in the parent link's frame.
    pub origin_rotation: DMat3,
    /// Translation of the joint frame in the parent link's frame (m).
    pub origin_translation: DVec3,
    /// Unit axis in the joint frame.
    pub axis: DVec3,
    /// Position limits (rad or m); [−π, π] for a continuous joint (its workspace box).
    pub range: JointRange,
    /// Torque limits at zero speed (N·m or N).
    pub limits_zero: TorqueLimits,
    /// Torque limits at the maximum speed.
    pub limits_max_speed: TorqueLimits,
    /// Maximum operating speed q̇̄ (rad/s or m/s).
    pub max_speed: f64,
    /// Armature on A's diagonal (kg·m² or kg).
    pub armature: f64,
    /// Link mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: DVec3,
    /// Inertia about the centre of mass in the link frame (kg·m²).
    pub inertia: DMat3,
}

/// A validated serial chain, ready for the algorithms. Built only by
/// [`SerialChain::try_new`].
#[derive(Debug, Clone, PartialEq)]
pub struct SerialChain {
    name: String,
    joints: Vec<Joint>,
    gravity: DVec3,
    tool_rotation: DMat3,
    tool_translation: DVec3,
    payload: Option<PayloadSpec>,
    coordinates: Vec<Coordinate>,
    angular_weight: f64,
    home: Vec<f64>,
    workspace: Workspace,
}

fn vec3(field: &dyn Fn() -> FieldPath, v: [f64; 3], bounds: Bounds) -> Result<DVec3, DesignError> {
    for (k, &x) in v.iter().enumerate() {
        within(|| field().index(k), x, bounds)?;
    }
    Ok(DVec3::from_array(v))
}

fn frame(field: &dyn Fn() -> FieldPath, f: &FrameSpec) -> Result<(DMat3, DVec3), DesignError> {
    let xyz = vec3(&|| field().key("xyz"), f.xyz, OFFSET)?;
    let rpy = vec3(&|| field().key("rpy"), f.rpy, OFFSET)?;
    Ok((rotation_from_rpy(rpy.to_array()), xyz))
}

/// The path of joint `i`'s `field` in a chain design, as the errors name it (joints count
/// from 0 in the file, the name in brackets): `joints[1] (elbow).actuator.peak_torque`;
/// the joint itself for an empty `field`.
#[must_use]
pub fn joint_field(i: usize, joint: &str, field: &str) -> FieldPath {
    FieldPath::from("joints").named_index(i, joint).key(field)
}

/// The path of a field of the link joint `i` moves: `joints[1] (elbow).link (forearm).mass`.
#[must_use]
pub fn link_field(i: usize, joint: &str, link: &str, field: &str) -> FieldPath {
    joint_field(i, joint, "link").named(link).key(field)
}

impl SerialChain {
    /// Checks every number of a chain design and builds the chain; whether its joints
    /// move any mass is the dynamics' to say ([`SerialChain::try_new`], in
    /// `dynamics::chain`, the one public way in).
    ///
    /// # Errors
    /// A [`DesignError`] naming the joint (by index and name) and the field: a count outside
    /// 1..=[`MAX_JOINTS`], a number that is not finite or outside the limits of
    /// [`crate::model::planar::limits`], a zero axis, missing or empty position limits, torque at
    /// max speed above the peak, a negative mass, an unphysical inertia tensor, a task with
    /// no or repeated coordinates, a home configuration or workspace of the wrong size.
    pub(crate) fn assemble(design: &JointsDesign) -> Result<Self, DesignError> {
        let n = design.joints.len();
        if n == 0 || n > MAX_JOINTS {
            return Err(DesignError::Invalid {
                field: "joints".into(),
                reason: format!("a chain needs 1 to {MAX_JOINTS} joints, got {n}"),
            });
        }
        let gravity = vec3(&|| "gravity".into(), design.gravity, Bounds::new(-1e3, 1e3))?;
        let mut joints = Vec::with_capacity(n);
        let mut drives = Vec::with_capacity(n);
        for (i, j) in design.joints.iter().enumerate() {
            let at = |name: &str| joint_field(i, &j.name, name);
            let (origin_rotation, origin_translation) = frame(&|| at("origin"), &j.origin)?;
            let axis = vec3(&|| at("axis"), j.axis, OFFSET)?;
            let len = axis.length();
            // Finite components (checked above) give a finite length.
            if len <= 1e-9 {
                return Err(DesignError::Invalid {
                    field: at("axis"),
                    reason: "the joint axis is zero: give a direction such as [0, 0, 1]".to_owned(),
                });
            }
            let range = match (j.kind, j.limits) {
                (JointKind::Continuous, _) => JointRange {
                    min: -std::f64::consts::PI,
                    max: std::f64::consts::PI,
                },
                (_, None) => {
                    return Err(DesignError::Invalid {
                        field: at("limits"),
                        reason: format!(
                            "a {} joint needs position limits [lower, upper]",
                            if j.kind == JointKind::Prismatic {
                                "prismatic"
                            } else {
                                "revolute"
                            }
                        ),
                    })
                }
                (_, Some([lo, hi])) => {
                    let lo = within(|| at("limits[0]"), lo, limits::JOINT_BOUND)?;
                    let hi = within(|| at("limits[1]"), hi, limits::JOINT_BOUND)?;
                    if lo >= hi {
                        return Err(DesignError::EmptyRange {
                            field: at("limits"),
                            min: lo,
                            max: hi,
                        });
                    }
                    JointRange { min: lo, max: hi }
                }
            };
            let a = j.actuator.check(&at("actuator"), true)?;
            let armature = within(|| at("armature"), j.armature, limits::INERTIA)?;
            let link_at = |name: &str| link_field(i, &j.name, &j.link.name, name);
            let mass = within(|| link_at("mass"), j.link.mass, CHAIN_MASS)?;
            let com = vec3(&|| link_at("com"), j.link.com, OFFSET)?;
            let inertia = check_inertia(&|| link_at("inertia"), &j.link.inertia)?;
            joints.push(Joint {
                name: j.name.clone(),
                link_name: j.link.name.clone(),
                kind: j.kind,
                origin_rotation,
                origin_translation,
                axis: axis / len,
                range,
                limits_zero: TorqueLimits::symmetric(a.peak_torque),
                limits_max_speed: TorqueLimits::symmetric(a.torque_at_max_speed),
                max_speed: a.max_speed,
                armature: armature + a.armature,
                mass,
                com,
                inertia,
            });
            drives.push(a);
        }
        // A drive's mass is a point mass at its joint: on the parent link at the joint's
        // origin, or on the link the joint moves, at its frame's origin.
        for (k, joint, mass) in carried_masses(&drives) {
            let at = if k == joint {
                DVec3::ZERO
            } else {
                joints[joint].origin_translation
            };
            let body = &mut joints[k];
            let mut lump = Lump::ZERO;
            lump.add(body.mass, body.com, body.inertia);
            lump.add(mass, at, DMat3::ZERO);
            let merged = lump.body("");
            body.mass = merged.mass;
            body.com = DVec3::from_array(merged.com);
            body.inertia = merged.inertia.matrix();
        }
        let (tool_rotation, tool_translation) = frame(&|| "tool".into(), &design.tool)?;
        let payload = match &design.payload {
            Some(p) => Some(check_payload(p)?),
            None => None,
        };
        if let (Some(p), Some(last)) = (&payload, joints.last_mut()) {
            // A body fixed to the tool is part of the last link: one rigid body, its mass,
            // centre of mass and inertia summed about the link's origin.
            if p.mass > 0.0 || p.inertia != InertiaSpec::default() {
                let mut body = Lump::ZERO;
                body.add(last.mass, last.com, last.inertia);
                body.add(
                    p.mass,
                    tool_translation + tool_rotation * DVec3::from_array(p.com),
                    tool_rotation * p.inertia.matrix() * tool_rotation.transpose(),
                );
                let merged = body.body("");
                last.mass = merged.mass;
                last.com = DVec3::from_array(merged.com);
                last.inertia = merged.inertia.matrix();
            }
        }
        let coordinates = &design.task.coordinates;
        if coordinates.is_empty() {
            return Err(DesignError::Invalid {
                field: "task.coordinates".into(),
                reason: "name at least one of x, y, z, rx, ry, rz".to_owned(),
            });
        }
        let mut sorted = coordinates.clone();
        sorted.sort();
        sorted.dedup();
        if sorted.len() != coordinates.len() {
            return Err(DesignError::Invalid {
                field: "task.coordinates".into(),
                reason: "a coordinate is named twice".to_owned(),
            });
        }
        let angular_weight = within(
            || "task.angular_weight".into(),
            design.task.angular_weight,
            limits::ANGULAR_WEIGHT,
        )?;
        let turns: Vec<_> = joints
            .iter()
            .map(|j| (j.range, j.kind != JointKind::Prismatic))
            .collect();
        let workspace = Workspace::try_new(design.workspace.as_ref(), design.cost, &turns)?;
        let home = match &design.home {
            Some(h) => {
                if h.len() != n {
                    return Err(DesignError::Length {
                        field: "home".into(),
                        expected: n,
                        found: h.len(),
                    });
                }
                for (i, &v) in h.iter().enumerate() {
                    within(|| format!("home[{i}]").into(), v, limits::ANGLE)?;
                }
                h.clone()
            }
            None => joints
                .iter()
                .map(|j| 0.0f64.clamp(j.range.min, j.range.max))
                .collect(),
        };
        let chain = Self {
            name: design.name.clone(),
            joints,
            gravity,
            tool_rotation,
            tool_translation,
            payload,
            coordinates: coordinates.clone(),
            angular_weight,
            home,
            workspace,
        };
        Ok(chain)
    }

    /// The chain's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of joints n.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joints from root to tip.
    #[must_use]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Gravity in the root frame (m/s²).
    #[must_use]
    pub fn gravity(&self) -> DVec3 {
        self.gravity
    }

    /// The tool frame in the last link's frame: rotation and translation (m).
    #[must_use]
    pub fn tool(&self) -> (DMat3, DVec3) {
        (self.tool_rotation, self.tool_translation)
    }

    /// What the tool holds, as the design gives it (its mass is in the last joint's link,
    /// [`SerialChain::joints`]).
    #[must_use]
    pub fn payload(&self) -> Option<&PayloadSpec> {
        self.payload.as_ref()
    }

    /// The operational coordinates, in the order of the task's rows.
    #[must_use]
    pub fn coordinates(&self) -> &[Coordinate] {
        &self.coordinates
    }

    /// Number of operational coordinates m.
    #[must_use]
    pub fn task_dim(&self) -> usize {
        self.coordinates.len()
    }

    /// w of eq. 20 (m/rad).
    #[must_use]
    pub fn angular_weight(&self) -> f64 {
        self.angular_weight
    }

    /// The configuration the design opens at.
    #[must_use]
    pub fn home(&self) -> &[f64] {
        &self.home
    }

    /// The workspace box, w(q)'s margins and eq. 28's weights.
    #[must_use]
    pub fn workspace(&self) -> &Workspace {
        &self.workspace
    }

    /// Σ Γ̄0 (N·m).
    #[must_use]
    pub fn sum_peak_torque(&self) -> f64 {
        self.joints.iter().map(|j| j.limits_zero.max).sum()
    }

    /// Checks that `q` has one finite value per joint within `range`.
    ///
    /// # Errors
    /// [`DesignError::Length`], [`DesignError::NotFinite`] or [`DesignError::OutOfRange`]
    /// naming `field`.
    pub fn check_joint_vector(
        &self,
        field: &str,
        q: &[f64],
        range: Bounds,
    ) -> Result<(), DesignError> {
        crate::model::planar::check_joint_vector(self.dof(), field, q, range)
    }
}
