//! URDF import (urdf-rs): a robot description becomes a [`JointsDesign`].
//!
//! The chain runs from the root link (the one link that is no joint's child) to a tip link.
//! Its joints are the revolute, continuous and prismatic joints on that path; fixed joints on
//! it are merged into the links around them. Every link off the path hangs from a chain link
//! through fixed joints or joints off the path, which are locked at 0 clamped into their
//! limits: its inertial data are lumped into that chain link (the Panda's fingers into its
//! hand). The root and what is fixed to it do not move and are dropped. Effort becomes the
//! peak torque and the torque at maximum speed, velocity the maximum speed; gravity is
//! 9.81 m/s² along −z of the root link. Each link's visual and collision geometry is kept,
//! placed in the frame of the body it moves with.
//!
//! The text is screened first ([`crate::model::xml`]), and the import is linear in the
//! number of links and joints.
//!
//! The default tip is the deepest leaf: the leaf reached through the most revolute and
//! continuous joints, then through the fewest prismatic joints (a gripper's fingers are
//! a branch, not the arm), then the first in the file.

use std::collections::HashMap;

use glam::{DMat3, DVec3};

use crate::algebra::{rotation_from_rpy, rpy_from_rotation};
use crate::error::{within, DesignError, FieldPath, Num};
use crate::model::body::Lump;
use crate::model::chain::{
    FrameSpec, InertiaSpec, JointKind, JointSpec, JointsDesign, SerialChain, ToolTask,
};
use crate::model::planar::limits;
use crate::model::planar::{ActuatorSpec, MAX_JOINTS};

/// Gravity of an imported robot (m/s²), along −z of the root link.
pub const STANDARD_GRAVITY: f64 = 9.81;

/// What [`import`] made, and the choices it made that a user should hear about.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// The chain design.
    pub design: JointsDesign,
    /// The tip link.
    pub tip: String,
    /// Whether the tip was chosen by default (the deepest leaf).
    pub default_tip: bool,
    /// Joints off the path, locked (by name, with the value they are locked at).
    pub locked: Vec<(String, f64)>,
    /// Links lumped into a chain link (by name, with that chain link's name).
    pub lumped: Vec<(String, String)>,
    /// What the URDF draws of each body (`<visual>`), placed in the body's frame.
    pub visuals: Vec<Visual>,
    /// Its collision geometry (`<collision>`), the same way: smaller meshes, often.
    pub collisions: Vec<Visual>,
}

/// A piece of geometry of the robot, fixed to one of its bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct Visual {
    /// The body it is fixed to: 0 for the base (the root and every link fixed to it),
    /// i + 1 for the link joint i moves (links fixed to that one included).
    pub body: usize,
    /// The URDF link it belongs to.
    pub link: String,
    /// Where it sits in the body's frame.
    pub origin: FrameSpec,
    /// What it is.
    pub geometry: Geometry,
    /// Its material's colour (red, green, blue, alpha in [0, 1]), if the URDF gives one.
    pub rgba: Option<[f64; 4]>,
}

/// A URDF geometry element (m).
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A box of these side lengths, centred on its origin.
    Box([f64; 3]),
    /// A cylinder along z, centred on its origin.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length.
        length: f64,
    },
    /// A capsule along z (a cylinder with hemispherical ends), centred on its origin.
    Capsule {
        /// Radius.
        radius: f64,
        /// Length of the cylinder part.
        length: f64,
    },
    /// A sphere about its origin.
    Sphere(f64),
    /// A mesh file (`package://NAME/…`, `file://…` or a path relative to the URDF),
    /// scaled along its axes.
    Mesh {
        /// The file name as written.
        filename: String,
        /// The scale along x, y, z.
        scale: [f64; 3],
    },
}

impl Geometry {
    fn of(g: &urdf_rs::Geometry) -> Self {
        match g {
            urdf_rs::Geometry::Box { size } => Self::Box(size.0),
            urdf_rs::Geometry::Cylinder { radius, length } => Self::Cylinder {
                radius: *radius,
                length: *length,
            },
            urdf_rs::Geometry::Capsule { radius, length } => Self::Capsule {
                radius: *radius,
                length: *length,
            },
            urdf_rs::Geometry::Sphere { radius } => Self::Sphere(*radius),
            urdf_rs::Geometry::Mesh { filename, scale } => Self::Mesh {
                filename: filename.clone(),
                scale: scale.map_or([1.0; 3], |s| s.0),
            },
        }
    }
}

fn invalid(field: FieldPath, reason: impl Into<String>) -> DesignError {
    DesignError::Invalid {
        field,
        reason: reason.into(),
    }
}

/// A rigid transform (rotation, translation).
#[derive(Debug, Clone, Copy)]
struct Frame {
    rotation: DMat3,
    translation: DVec3,
}

impl Frame {
    const IDENTITY: Self = Self {
        rotation: DMat3::IDENTITY,
        translation: DVec3::ZERO,
    };

    fn then(self, o: Self) -> Self {
        Self {
            rotation: self.rotation * o.rotation,
            translation: self.translation + self.rotation * o.translation,
        }
    }

    fn to_spec(self) -> FrameSpec {
        FrameSpec {
            xyz: self.translation.to_array(),
            rpy: rpy_from_rotation(self.rotation),
        }
    }
}

fn finite_array(field: &dyn Fn() -> FieldPath, v: [f64; 3]) -> Result<DVec3, DesignError> {
    for (k, &x) in v.iter().enumerate() {
        within(|| field().index(k), x, crate::model::chain::OFFSET)?;
    }
    Ok(DVec3::from_array(v))
}

fn pose(field: &dyn Fn() -> FieldPath, p: &urdf_rs::Pose) -> Result<Frame, DesignError> {
    let xyz = finite_array(&|| field().key("origin xyz"), p.xyz.0)?;
    let rpy = finite_array(&|| field().key("origin rpy"), p.rpy.0)?;
    Ok(Frame {
        rotation: rotation_from_rpy(rpy.to_array()),
        translation: xyz,
    })
}

fn check_inertial(link: &urdf_rs::Link) -> Result<(f64, Frame, DMat3), DesignError> {
    let field = || FieldPath::element("link", &link.name);
    let inertial = &link.inertial;
    let mass = inertial.mass.value;
    if !mass.is_finite() {
        return Err(DesignError::NotFinite {
            field: field().key("mass"),
            value: mass,
        });
    }
    if mass < 0.0 {
        return Err(DesignError::Negative {
            field: field().key("mass"),
            value: mass,
        });
    }
    within(
        || field().key("mass"),
        mass,
        crate::model::chain::CHAIN_MASS,
    )?;
    let frame = pose(&|| field().key("inertial"), &inertial.origin)?;
    let i = &inertial.inertia;
    let spec = InertiaSpec {
        ixx: i.ixx,
        ixy: i.ixy,
        ixz: i.ixz,
        iyy: i.iyy,
        iyz: i.iyz,
        izz: i.izz,
    };
    crate::model::body::check_inertia(&|| field().key("inertia"), &spec)?;
    Ok((mass, frame, spec.matrix()))
}

fn joint_kind(j: &urdf_rs::Joint) -> Option<JointKind> {
    match j.joint_type {
        urdf_rs::JointType::Revolute => Some(JointKind::Revolute),
        urdf_rs::JointType::Continuous => Some(JointKind::Continuous),
        urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic),
        _ => None,
    }
}

fn type_name(t: &urdf_rs::JointType) -> &'static str {
    match t {
        urdf_rs::JointType::Revolute => "revolute",
        urdf_rs::JointType::Continuous => "continuous",
        urdf_rs::JointType::Prismatic => "prismatic",
        urdf_rs::JointType::Fixed => "fixed",
        urdf_rs::JointType::Floating => "floating",
        urdf_rs::JointType::Planar => "planar",
        urdf_rs::JointType::Spherical => "spherical",
    }
}

/// The value a joint off the path is locked at: 0 clamped into its limits.
fn lock_value(j: &urdf_rs::Joint) -> f64 {
    match j.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic
            if j.limit.lower.is_finite()
                && j.limit.upper.is_finite()
                && j.limit.lower <= j.limit.upper =>
        {
            0.0f64.clamp(j.limit.lower, j.limit.upper)
        }
        _ => 0.0,
    }
}

/// The motion of a joint at `q` in its own frame.
fn joint_motion(kind: Option<JointKind>, axis: DVec3, q: f64) -> Frame {
    match kind {
        Some(JointKind::Revolute | JointKind::Continuous) => Frame {
            rotation: DMat3::from_axis_angle(axis, q),
            translation: DVec3::ZERO,
        },
        Some(JointKind::Prismatic) => Frame {
            rotation: DMat3::IDENTITY,
            translation: axis * q,
        },
        None => Frame::IDENTITY,
    }
}

fn unit_axis(j: &urdf_rs::Joint) -> Result<DVec3, DesignError> {
    let field = || FieldPath::element("joint", &j.name);
    let axis = finite_array(&|| field().key("axis"), j.axis.xyz.0)?;
    let len = axis.length();
    // Finite components (checked above) give a finite length.
    if len <= 1e-9 {
        return Err(invalid(
            field(),
            "the axis is zero: give <axis xyz=\"0 0 1\"/> or another direction",
        ));
    }
    Ok(axis / len)
}

/// Imports a URDF: the chain from the root link to `tip` (default: the deepest leaf), with
/// the task `task`.
///
/// # Errors
/// [`DesignError::Parse`] (field `urdf`) for text that is not a URDF; otherwise an error
/// naming the joint (`joint NAME`) or link (`link NAME`): an undefined or doubly parented
/// link, several roots or a cycle, an unknown tip, a floating, planar or spherical joint on
/// the chain, a zero axis, a number that is not finite, a negative mass, an unphysical inertia,
/// a chain joint without effort or velocity limit, a revolute or prismatic joint without
/// position limits, a chain whose mass matrix is singular.
pub fn import(text: &str, tip: Option<&str>, task: ToolTask) -> Result<Imported, DesignError> {
    import_with_actuators(text, tip, task, &Actuators::new())
}

/// The names of a URDF's links in file order (the candidates for the tip).
///
/// # Errors
/// [`DesignError::Parse`] (field `urdf`) for text that is not a URDF.
pub fn link_names(text: &str) -> Result<Vec<String>, DesignError> {
    let robot = parse(text)?;
    Ok(robot.links.into_iter().map(|l| l.name).collect())
}

/// Actuators given by the design, by joint name: they replace the URDF's `<limit effort
/// velocity>` (and so let a joint without them be imported).
pub type Actuators = std::collections::BTreeMap<String, ActuatorSpec>;

/// [`import`] with some joints' actuators given (`actuators`, by joint name).
///
/// # Errors
/// As [`import`]; [`DesignError::Invalid`] naming `actuators.NAME` for a name that is no
/// joint of the chain; the actuator's own checks (`joints[i] (NAME).actuator.…`).
pub fn import_with_actuators(
    text: &str,
    tip: Option<&str>,
    task: ToolTask,
    actuators: &Actuators,
) -> Result<Imported, DesignError> {
    let robot = parse(text)?;
    let got = import_robot_with(&robot, tip, task, actuators)?;
    for name in actuators.keys() {
        if !got.design.joints.iter().any(|j| &j.name == name) {
            return Err(invalid(
                FieldPath::from("actuators").key(name),
                "names no joint of the chain (joints off the chain are locked and have no actuator)",
            ));
        }
    }
    Ok(got)
}

/// The text screened ([`crate::model::xml::screen`]: depth, size, nesting, quaternions),
/// then parsed by urdf-rs.
fn parse(text: &str) -> Result<urdf_rs::Robot, DesignError> {
    crate::model::xml::screen(text)?;
    urdf_rs::read_from_string(text).map_err(|e| DesignError::Parse {
        field: "urdf".into(),
        message: format!("not a readable URDF: {}", one_line(&e.to_string())),
    })
}

fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn import_robot_with(
    robot: &urdf_rs::Robot,
    tip: Option<&str>,
    task: ToolTask,
    actuators: &Actuators,
) -> Result<Imported, DesignError> {
    let links: HashMap<&str, usize> = robot
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    if links.len() != robot.links.len() {
        let mut seen = std::collections::HashSet::new();
        let dup = robot
            .links
            .iter()
            .find(|l| !seen.insert(l.name.as_str()))
            .map_or("", |l| l.name.as_str());
        return Err(invalid(FieldPath::element("link", dup), "is defined twice"));
    }
    if robot.links.is_empty() {
        return Err(invalid("urdf".into(), "the robot has no links"));
    }
    let mut joint_names = std::collections::HashSet::with_capacity(robot.joints.len());
    if let Some(dup) = robot
        .joints
        .iter()
        .find(|j| !joint_names.insert(j.name.as_str()))
    {
        return Err(invalid(
            FieldPath::element("joint", &dup.name),
            "is defined twice (a joint's name must be unique: actuators and locks find joints by name)",
        ));
    }
    // parent_joint[link] = the joint whose child it is.
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    for (ji, j) in robot.joints.iter().enumerate() {
        let Some(&child) = links.get(j.child.link.as_str()) else {
            return Err(invalid(
                FieldPath::element("joint", &j.name),
                format!("its child link {:?} is not defined", j.child.link),
            ));
        };
        if !links.contains_key(j.parent.link.as_str()) {
            return Err(invalid(
                FieldPath::element("joint", &j.name),
                format!("its parent link {:?} is not defined", j.parent.link),
            ));
        }
        if let Some(other) = parent_joint[child] {
            return Err(invalid(
                FieldPath::element("link", &j.child.link),
                format!(
                    "has two parents (joints {} and {}): a URDF is a tree",
                    robot.joints[other].name.escape_debug(),
                    j.name.escape_debug()
                ),
            ));
        }
        parent_joint[child] = Some(ji);
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            return Err(invalid(
                "urdf".into(),
                "every link has a parent: the joints form a cycle",
            ))
        }
        many => {
            let names: Vec<String> = many
                .iter()
                .map(|&l| robot.links[l].name.escape_debug().to_string())
                .collect();
            return Err(invalid(
                "urdf".into(),
                format!(
                    "the links form {} separate trees (roots {}): a robot has one root link",
                    many.len(),
                    names.join(", ")
                ),
            ));
        }
    };
    // Every link reached from the root, parents first (breadth first), with the revolute
    // and prismatic joints on its path: one pass over the joints, however long the chain.
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (ji, j) in robot.joints.iter().enumerate() {
        children[links[j.parent.link.as_str()]].push(ji);
    }
    let mut order = Vec::with_capacity(robot.links.len());
    let mut turns = vec![(0usize, 0usize); robot.links.len()];
    order.push(root);
    let mut next = 0;
    while let Some(&l) = order.get(next) {
        next += 1;
        for &ji in &children[l] {
            let child = links[robot.joints[ji].child.link.as_str()];
            let (revolute, prismatic) = turns[l];
            turns[child] = match robot.joints[ji].joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    (revolute + 1, prismatic)
                }
                urdf_rs::JointType::Prismatic => (revolute, prismatic + 1),
                _ => (revolute, prismatic),
            };
            order.push(child);
        }
    }
    if order.len() < robot.links.len() {
        // One root and one parent for every other link: what the root does not reach lies
        // on a cycle.
        let mut reached = vec![false; robot.links.len()];
        for &l in &order {
            reached[l] = true;
        }
        let l = reached.iter().position(|r| !r).unwrap_or(0);
        return Err(invalid(
            FieldPath::element("link", &robot.links[l].name),
            "lies on a cycle of joints",
        ));
    }
    // The path of joints from the root to a link (every link is reached: no cycle).
    let path_to = |mut link: usize| -> Vec<usize> {
        let mut path = Vec::new();
        while let Some(j) = parent_joint[link] {
            path.push(j);
            link = links[robot.joints[j].parent.link.as_str()];
        }
        path.reverse();
        path
    };
    let (tip_link, default_tip) = match tip {
        Some(name) => {
            let Some(&l) = links.get(name) else {
                let names: Vec<String> = robot
                    .links
                    .iter()
                    .take(40)
                    .map(|l| l.name.escape_debug().to_string())
                    .collect();
                return Err(invalid(
                    "tip".into(),
                    format!("unknown link {name:?}; the links are {}", names.join(", ")),
                ));
            };
            (l, false)
        }
        None => {
            let mut best: Option<((usize, isize), usize)> = None;
            for l in 0..robot.links.len() {
                if !children[l].is_empty() {
                    continue;
                }
                let (revolute, prismatic) = turns[l];
                let key = (revolute, -(prismatic as isize));
                if best.is_none_or(|(k, _)| key > k) {
                    best = Some((key, l));
                }
            }
            (best.map_or(root, |(_, l)| l), true)
        }
    };
    let path = path_to(tip_link);
    let on_path: std::collections::HashSet<usize> = path.iter().copied().collect();
    // Joints of the chain, validated with their URDF names.
    let mut chain_joints: Vec<usize> = Vec::new();
    for &j in &path {
        let joint = &robot.joints[j];
        match joint.joint_type {
            urdf_rs::JointType::Fixed => {}
            urdf_rs::JointType::Floating
            | urdf_rs::JointType::Planar
            | urdf_rs::JointType::Spherical => {
                return Err(invalid(
                    FieldPath::element("joint", &joint.name),
                    format!(
                        "a {} joint on the chain is not supported: the chain's joints are revolute, continuous or prismatic (choose a tip before it, or fix it)",
                        type_name(&joint.joint_type)
                    ),
                ));
            }
            _ => {
                if let Some(mimic) = &joint.mimic {
                    return Err(invalid(
                        FieldPath::element("joint", &joint.name),
                        format!(
                            "mimics joint {:?}: a mimic joint on the chain is not an independent joint, and coupled joints are not supported (choose a tip before it, or make it fixed)",
                            mimic.joint
                        ),
                    ));
                }
                chain_joints.push(j);
            }
        }
    }
    if chain_joints.len() > MAX_JOINTS {
        return Err(invalid(
            "tip".into(),
            format!(
                "the chain from the root {:?} to the tip {:?} has {} revolute, continuous or prismatic joints; a chain has at most {MAX_JOINTS} (choose a nearer tip)",
                robot.links[root].name,
                robot.links[tip_link].name,
                chain_joints.len()
            ),
        ));
    }
    if chain_joints.is_empty() {
        return Err(invalid(
            "tip".into(),
            format!(
                "no revolute, continuous or prismatic joint between the root {:?} and the tip {:?}",
                robot.links[root].name, robot.links[tip_link].name
            ),
        ));
    }
    // owner[link] = (index in the chain of the joint that moves it, or None for the root's
    // body; the link's frame in the owner's frame).
    let mut owner: Vec<Option<(Option<usize>, Frame)>> = vec![None; robot.links.len()];
    owner[root] = Some((None, Frame::IDENTITY));
    let mut locked = Vec::new();
    for &l in &order {
        let Some(j) = parent_joint[l] else { continue };
        let joint = &robot.joints[j];
        let name = || FieldPath::element("joint", &joint.name);
        let parent = links[joint.parent.link.as_str()];
        let Some((parent_owner, parent_frame)) = owner[parent] else {
            continue;
        };
        let origin = pose(&name, &joint.origin)?;
        let kind = joint_kind(joint);
        if let Some(index) = chain_joints.iter().position(|&c| c == j) {
            owner[l] = Some((Some(index), Frame::IDENTITY));
            continue;
        }
        let axis = if kind.is_some() {
            unit_axis(joint)?
        } else {
            DVec3::Z
        };
        let q = if kind.is_some() && !on_path.contains(&j) {
            let v = lock_value(joint);
            locked.push((joint.name.clone(), v));
            v
        } else {
            0.0
        };
        owner[l] = Some((
            parent_owner,
            parent_frame.then(origin).then(joint_motion(kind, axis, q)),
        ));
    }
    let n = chain_joints.len();
    let mut bodies = vec![Lump::ZERO; n];
    let mut lumped = Vec::new();
    for (l, link) in robot.links.iter().enumerate() {
        let (mass, inertial_frame, inertia) = check_inertial(link)?;
        let Some((Some(body), frame)) = owner[l] else {
            continue;
        };
        let f = frame.then(inertial_frame);
        bodies[body].add(
            mass,
            f.translation,
            f.rotation * inertia * f.rotation.transpose(),
        );
        let chain_link = &robot.joints[chain_joints[body]].child.link;
        if chain_link != &link.name && (mass > 0.0) {
            lumped.push((link.name.clone(), chain_link.clone()));
        }
    }
    // Every link's geometry, in the frame of the body it is part of. A geometry whose
    // pose is not finite is left out (the dynamics never read it).
    let (mut visuals, mut collisions) = (Vec::new(), Vec::new());
    let materials: HashMap<&str, [f64; 4]> = robot
        .materials
        .iter()
        .rev()
        .filter_map(|m| Some((m.name.as_str(), m.color.as_ref()?.rgba.0)))
        .collect();
    for (l, link) in robot.links.iter().enumerate() {
        let Some((body, frame)) = owner[l] else {
            continue;
        };
        let body = body.map_or(0, |b| b + 1);
        let place = |origin: &urdf_rs::Pose| {
            pose(&|| FieldPath::element("link", &link.name), origin)
                .ok()
                .map(|p| frame.then(p).to_spec())
        };
        for v in &link.visual {
            if let Some(origin) = place(&v.origin) {
                visuals.push(Visual {
                    body,
                    link: link.name.clone(),
                    origin,
                    geometry: Geometry::of(&v.geometry),
                    rgba: v
                        .material
                        .as_ref()
                        .and_then(|m| m.color.as_ref())
                        .map(|c| c.rgba.0)
                        .or_else(|| {
                            // A material named here and defined at the robot's top level.
                            materials.get(v.material.as_ref()?.name.as_str()).copied()
                        }),
                });
            }
        }
        for c in &link.collision {
            if let Some(origin) = place(&c.origin) {
                collisions.push(Visual {
                    body,
                    link: link.name.clone(),
                    origin,
                    geometry: Geometry::of(&c.geometry),
                    rgba: None,
                });
            }
        }
    }
    let mut joints = Vec::with_capacity(n);
    for (index, &j) in chain_joints.iter().enumerate() {
        let joint = &robot.joints[j];
        let field = || FieldPath::element("joint", &joint.name);
        let kind = joint_kind(joint).unwrap_or(JointKind::Revolute);
        let axis = unit_axis(joint)?;
        let parent = links[joint.parent.link.as_str()];
        let (parent_owner, parent_frame) = owner[parent].unwrap_or((None, Frame::IDENTITY));
        if parent_owner != index.checked_sub(1) {
            return Err(invalid(
                field(),
                "its parent is not the previous chain link (internal ordering)",
            ));
        }
        let origin = parent_frame.then(pose(&field, &joint.origin)?);
        let lim = &joint.limit;
        let limits = match kind {
            JointKind::Continuous => None,
            _ => {
                let (lo, hi) = (lim.lower, lim.upper);
                if !(lo.is_finite() && hi.is_finite()) || lo >= hi {
                    return Err(invalid(
                        field(),
                        format!(
                            "a {} joint needs position limits, got lower {} and upper {}: add <limit lower=\"…\" upper=\"…\"/>",
                            type_name(&joint.joint_type),
                            Num(lo),
                            Num(hi)
                        ),
                    ));
                }
                Some([lo, hi])
            }
        };
        let actuator = match actuators.get(&joint.name) {
            Some(a) => a.clone(),
            None => {
                if !(lim.effort.is_finite() && lim.effort > 0.0) {
                    return Err(invalid(
                        field(),
                        format!("no effort limit (effort {}): the actuator's peak torque is unknown; give <limit effort=\"…\"/>, or the actuator with --actuators", Num(lim.effort)),
                    ));
                }
                within(|| field().key("effort"), lim.effort, limits::TORQUE)?;
                if !(lim.velocity.is_finite() && lim.velocity > 0.0) {
                    return Err(invalid(
                        field(),
                        format!("no velocity limit (velocity {}): the actuator's maximum speed is unknown; give <limit velocity=\"…\"/>", Num(lim.velocity)),
                    ));
                }
                within(|| field().key("velocity"), lim.velocity, limits::SPEED)?;
                ActuatorSpec::limits(lim.effort, lim.effort, lim.velocity)
            }
        };
        let child = &joint.child.link;
        joints.push(JointSpec {
            name: joint.name.clone(),
            kind,
            origin: origin.to_spec(),
            axis: axis.to_array(),
            limits,
            actuator,
            armature: 0.0,
            link: bodies[index].body(child),
        });
    }
    let (_, tool_frame) = owner[tip_link].unwrap_or((None, Frame::IDENTITY));
    let tip_name = robot.links[tip_link].name.clone();
    let design = JointsDesign {
        name: robot.name.clone(),
        source: format!("URDF robot {:?}, tip link {:?}", robot.name, tip_name),
        gravity: [0.0, 0.0, -STANDARD_GRAVITY],
        joints,
        tool: tool_frame.to_spec(),
        payload: None,
        task,
        home: None,
        workspace: None,
        cost: None,
    };
    // The chain's own checks, and the mass matrix at home (named by joint).
    SerialChain::try_new(&design)?;
    Ok(Imported {
        design,
        tip: tip_name,
        default_tip,
        locked,
        lumped,
        visuals,
        collisions,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_round_trips_through_the_rotation() {
        for rpy in [
            [0.3, -0.7, 1.1],
            [0.0, 0.0, 0.0],
            [-2.9, 1.2, 3.0],
            [1.0, std::f64::consts::FRAC_PI_2, 0.2],
        ] {
            let r = rotation_from_rpy(rpy);
            let back = rotation_from_rpy(rpy_from_rotation(r));
            assert!((r - back).abs_diff_eq(DMat3::ZERO, 1e-12), "{rpy:?}");
        }
    }

    const PANDA: &str = include_str!("../../../../assets/robots/panda/panda.urdf");
    const UR5: &str = include_str!("../../../../assets/robots/ur5/ur5_robot.urdf");

    #[test]
    fn the_panda_imports_to_its_hand_with_the_fingers_lumped() {
        let links = link_names(PANDA).unwrap();
        assert_eq!(links.len(), 13, "{links:?}");
        assert!(links.iter().any(|l| l == "panda_hand_tcp"));
        assert!(link_names("<robot").is_err());
        let got = import(PANDA, None, ToolTask::position()).unwrap();
        assert_eq!(got.tip, "panda_hand_tcp");
        assert!(got.default_tip);
        assert_eq!(got.design.joints.len(), 7);
        let names: Vec<&str> = got.locked.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["panda_finger_joint1", "panda_finger_joint2"]);
        assert!(
            got.lumped
                .iter()
                .any(|(l, into)| l == "panda_leftfinger" && into == "panda_link7"),
            "{:?}",
            got.lumped
        );
        assert_eq!(got.design.joints[0].actuator.peak_torque, 87.0);
        assert_eq!(got.design.joints[6].actuator.max_speed, 2.61);
        eprintln!("{}", got.design.to_json());
    }

    #[test]
    fn the_geometry_is_kept_per_body_with_the_lumped_links_in_their_body() {
        let got = import(PANDA, None, ToolTask::position()).unwrap();
        let bodies = |v: &[Visual]| {
            let mut b: Vec<usize> = v.iter().map(|x| x.body).collect();
            b.dedup();
            b
        };
        // The base (link0) and the seven links, the hand and the fingers in link 7's body.
        assert_eq!(bodies(&got.collisions), (0..=7).collect::<Vec<_>>());
        assert_eq!(bodies(&got.visuals), (0..=7).collect::<Vec<_>>());
        let in_seven: Vec<&str> = got
            .collisions
            .iter()
            .filter(|c| c.body == 7)
            .map(|c| c.link.as_str())
            .collect();
        assert!(
            in_seven.contains(&"panda_hand") && in_seven.contains(&"panda_leftfinger"),
            "{in_seven:?}"
        );
        let Geometry::Mesh { filename, scale } = &got.collisions[0].geometry else {
            panic!("a mesh")
        };
        assert!(filename.ends_with("collision/link0.stl"), "{filename}");
        assert_eq!(*scale, [1.0; 3]);
        // The hand sits on link 7 at the flange, turned by −45° about z and 0.107 m out.
        let hand = got
            .collisions
            .iter()
            .find(|c| c.link == "panda_hand")
            .unwrap();
        assert!(
            (hand.origin.xyz[2] - 0.107).abs() < 1e-9,
            "{:?}",
            hand.origin
        );
        assert!((hand.origin.rpy[2] + std::f64::consts::FRAC_PI_4).abs() < 1e-9);
        let ur5 = import(UR5, None, ToolTask::position()).unwrap();
        assert_eq!(bodies(&ur5.collisions), (0..=6).collect::<Vec<_>>());
    }

    #[test]
    fn the_ur5_imports_to_its_first_leaf() {
        let got = import(UR5, None, ToolTask::position()).unwrap();
        assert_eq!(got.tip, "ee_link");
        assert_eq!(got.design.joints.len(), 6);
        assert_eq!(got.design.joints[0].actuator.peak_torque, 150.0);
        assert_eq!(got.design.joints[5].actuator.peak_torque, 28.0);
    }
}
