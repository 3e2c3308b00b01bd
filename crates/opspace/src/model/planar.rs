//! The design file (what a user writes) and the validated arm (what the analysis uses).
//!
//! [`Design`] mirrors the JSON format field for field and may hold any numbers;
//! [`Arm::try_new`] checks it once and returns an arm that cannot be invalid.

use serde::{Deserialize, Serialize};

use crate::error::{parse_error, within, DesignError, FieldPath, Num};
use crate::model::actuator::carried_masses;

/// Largest number of joints the analysis supports.
pub const MAX_JOINTS: usize = 8;

/// The range of every number a design may hold (SI units), checked by [`Arm::try_new`].
///
/// They are wide enough for any physical arm, from a 0.1 mm micro-manipulator to a 1 km
/// crane, and narrow enough that every derived quantity (A(q), E = J A⁻¹, the squares and
/// products the figures take of E's entries) stays finite in double precision: with
/// them no analysis can overflow to infinity or NaN. `docs/design-file.md` lists them.
pub mod limits {
    pub use crate::error::Bounds;

    /// Gravity (m/s²).
    pub const GRAVITY: Bounds = Bounds::new(0.0, 1e3);
    /// Link length l (m).
    pub const LENGTH: Bounds = Bounds::new(1e-4, 1e3);
    /// Link mass m (kg).
    pub const MASS: Bounds = Bounds::new(1e-6, 1e6);
    /// Each coordinate of the centre of mass (m).
    pub const COM: Bounds = Bounds::new(-1e3, 1e3);
    /// Inertia about the centre of mass I (kg·m²).
    pub const INERTIA: Bounds = Bounds::new(0.0, 1e9);
    /// Smallest radius of gyration about the joint, √((I + m·|com|²)/m), as a fraction of
    /// the link's length: a link must not be a point mass sitting on its own joint.
    pub const GYRATION_FRACTION: f64 = 1e-4;
    /// Peak torque and torque at maximum speed (N·m).
    pub const TORQUE: Bounds = Bounds::new(0.0, 1e7);
    /// Maximum operating joint speed (rad/s).
    pub const SPEED: Bounds = Bounds::new(1e-6, 1e4);
    /// The angular weight w of eq. 20 (m/rad).
    pub const ANGULAR_WEIGHT: Bounds = Bounds::new(1e-4, 1e4);
    /// Each end of a joint range (rad).
    pub const JOINT_BOUND: Bounds = Bounds::new(-1e3, 1e3);
    /// The edge margin of w(q) (rad).
    pub const EDGE_MARGIN: Bounds = Bounds::new(0.0, std::f64::consts::TAU);
    /// The singularity margin ι₀ of w(q) (dimensionless).
    pub const SINGULARITY_MARGIN: Bounds = Bounds::new(1e-6, 1.0);
    /// The cost weights α0, αv (s²/m) and wv (dimensionless) of eq. 28.
    pub const COST_WEIGHT: Bounds = Bounds::new(0.0, 1e6);
    /// A joint angle of a configuration (rad).
    pub const ANGLE: Bounds = Bounds::new(-1e6, 1e6);
    /// A joint velocity of a configuration (rad/s).
    pub const VELOCITY: Bounds = Bounds::new(-1e4, 1e4);
}

/// A robot-arm design as written in a design file. All units SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// A human-readable name.
    #[serde(default)]
    pub name: String,
    /// Magnitude of gravity along −y of the base frame (m/s²); 0 for a horizontal arm.
    pub gravity: f64,
    /// The links from base to tip, one revolute joint each.
    pub links: Vec<LinkSpec>,
    /// The operational coordinates.
    #[serde(default)]
    pub task: TaskSpec,
    /// The joint-space region the workspace figures are taken over.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workspace: Option<WorkspaceSpec>,
    /// The weights of the local cost, eq. 28.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost: Option<CostWeights>,
    /// What the tool (the end of the last link) holds: its centre of mass from the tool
    /// point in the last link's frame (x along the link; `com[2]` is off the plane and moves
    /// nothing) and its inertia about z (`inertia.izz`; the other entries planar motion
    /// never excites). Default nothing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub payload: Option<crate::model::body::PayloadSpec>,
    /// The tool centre point, from the end of the last link in the last link's frame: an
    /// offset in the plane (`xyz[0]` along the link, `xyz[1]` across it, `xyz[2]` 0) and a
    /// turn about z (`rpy[2]`; roll and pitch 0). The payload's centre of mass is given
    /// from this point, in its frame. Default the end of the last link.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tool: Option<crate::model::body::FrameSpec>,
}

/// One link and the actuator that drives its joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    /// Joint-to-joint length l (m).
    pub length: f64,
    /// Mass m, actuator included (kg).
    pub mass: f64,
    /// Centre of mass (r_x, r_y) in the link frame, x along the link (m).
    pub com: [f64; 2],
    /// Moment of inertia about the centre of mass, I (kg·m²).
    pub inertia: f64,
    /// The joint's actuator.
    pub actuator: ActuatorSpec,
}

pub use crate::model::actuator::ActuatorSpec;

/// Which operational coordinates the end-effector task uses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// `false`: x = (x, y), m = 2. `true`: x = (x, y, φ), m = 3.
    #[serde(default)]
    pub orientation: bool,
    /// The metric-homogeneity weight w of eq. 20 (m per rad), applied to φ̈.
    #[serde(default = "one")]
    pub angular_weight: f64,
}

impl Default for TaskSpec {
    fn default() -> Self {
        Self {
            orientation: false,
            angular_weight: 1.0,
        }
    }
}

fn one() -> f64 {
    1.0
}

/// The joint-space box the workspace figures are taken over, and how eq. 27's
/// weight w(q) relaxes near its edges and near singularities: the same for every arm, a
/// planar design's `workspace` and a chain's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorkspaceSpec {
    /// Per joint `[min, max]` (rad, m for a prismatic joint). Empty means each joint's whole
    /// range: `[−π, π]` for a planar arm's joints, a chain's joint limits (`[−π, π]` for a
    /// continuous joint). A range spanning a full turn is periodic and has no edge.
    pub joint_ranges: Vec<[f64; 2]>,
    /// Width of the band at a range edge over which w rises from 0 to 1 (rad).
    pub edge_margin: f64,
    /// Kinematic isotropy σ_min/σ_max(WJ) below which w falls to 0 (dimensionless, in (0, 1]).
    pub singularity_margin: f64,
}

impl Default for WorkspaceSpec {
    fn default() -> Self {
        Self {
            joint_ranges: Vec::new(),
            edge_margin: 0.1,
            singularity_margin: 0.1,
        }
    }
}

/// The weights of the local cost C(q, η), eq. 28.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CostWeights {
    /// α0: weight of κ(E0) against 1/‖E0‖ (s²/m).
    pub alpha_zero: f64,
    /// αv: weight of κ(Ev) against 1/‖Ev‖ (s²/m).
    pub alpha_max_speed: f64,
    /// wv: weight of the max-speed term against the zero-speed one (dimensionless).
    pub weight_max_speed: f64,
}

impl Default for CostWeights {
    fn default() -> Self {
        Self {
            alpha_zero: 0.002,
            alpha_max_speed: 0.002,
            weight_max_speed: 1.0,
        }
    }
}

/// Reads one JSON object of type `T` from `text`, strictly: anything but an object (serde
/// would read a struct from an array of its fields in order, `[9.81, [...]]`, which no user
/// means), unknown or duplicate keys and anything after the object are errors, named by
/// their path inside the document `root` (see [`parse_error`]).
pub(crate) fn read_object<T: serde::de::DeserializeOwned>(
    text: &str,
    root: &str,
    prefixed: bool,
) -> Result<T, DesignError> {
    if !text.trim_start().starts_with('{') {
        return Err(parse_error(
            root,
            prefixed,
            None,
            "expected a JSON object `{ … }`",
        ));
    }
    let mut de = serde_json::Deserializer::from_str(text);
    let value: T = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().clone();
        parse_error(root, prefixed, Some(&path), &e.into_inner().to_string())
    })?;
    de.end()
        .map_err(|e| parse_error(root, prefixed, None, &e.to_string()))?;
    Ok(value)
}

impl Design {
    /// Parses a design from JSON text.
    ///
    /// # Errors
    /// [`DesignError::Parse`] with the path of the offending field for malformed JSON,
    /// unknown or missing fields and wrong types; the errors of [`Arm::try_new`] otherwise
    /// (this also validates).
    pub fn from_json(text: &str) -> Result<Self, DesignError> {
        let design: Self = read_object(text, "design", false)?;
        Arm::try_new(&design)?;
        Ok(design)
    }

    /// The design as pretty-printed JSON.
    #[must_use]
    pub fn to_json(&self) -> String {
        // Serialising plain structs of numbers and strings cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// The sum of the actuators' peak torques Σ Γ̄0_i (N·m).
    #[must_use]
    pub fn sum_peak_torque(&self) -> f64 {
        self.links.iter().map(|l| l.actuator.peak_torque).sum()
    }
}

/// Lower and upper torque bound of one actuator (N·m), `min ≤ max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueLimits {
    /// Lower bound Γ̲ (N·m).
    pub min: f64,
    /// Upper bound Γ̄ (N·m).
    pub max: f64,
}

impl TorqueLimits {
    /// Symmetric limits `[−peak, peak]`.
    #[must_use]
    pub fn symmetric(peak: f64) -> Self {
        Self {
            min: -peak,
            max: peak,
        }
    }
}

/// One validated link: every number finite, lengths, masses and speeds positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// l (m).
    pub length: f64,
    /// m (kg).
    pub mass: f64,
    /// (r_x, r_y) in the link frame (m).
    pub com: [f64; 2],
    /// I about the centre of mass (kg·m²).
    pub inertia: f64,
    /// Torque limits at zero speed, [Γ̲0, Γ̄0] (N·m).
    pub limits_zero: TorqueLimits,
    /// Torque limits at the maximum operating speed, [Γ̲v, Γ̄v] (N·m).
    pub limits_max_speed: TorqueLimits,
    /// q̇̄ (rad/s).
    pub max_speed: f64,
    /// The drive's reflected inertia N² (J_rotor + J_gear) on A's diagonal (kg·m²); 0
    /// for an actuator known by its limits.
    pub armature: f64,
}

/// A joint range and whether it wraps around.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointRange {
    /// Lower end (rad).
    pub min: f64,
    /// Upper end (rad).
    pub max: f64,
}

impl JointRange {
    /// A range that spans a full turn has no edge.
    #[must_use]
    pub fn is_periodic(&self) -> bool {
        self.max - self.min >= std::f64::consts::TAU - 1e-9
    }
}

/// A planar tool frame's offset and turn, `[x, y, angle]` (zeros without one).
fn planar_offset(t: Option<&crate::model::body::FrameSpec>) -> [f64; 3] {
    t.map_or([0.0; 3], |t| [t.xyz[0], t.xyz[1], t.rpy[2]])
}

/// Checks a planar tool frame: in the plane, each entry within
/// [`crate::model::body::OFFSET`].
fn check_planar_tool(t: &crate::model::body::FrameSpec) -> Result<(), DesignError> {
    let field = |key: &'static str, k: usize| move || FieldPath::from("tool").key(key).index(k);
    for (key, v) in [("xyz", t.xyz), ("rpy", t.rpy)] {
        for (k, x) in v.iter().enumerate() {
            within(field(key, k), *x, crate::model::body::OFFSET)?;
        }
    }
    for (key, k) in [("xyz", 2), ("rpy", 0), ("rpy", 1)] {
        let v = if key == "xyz" { t.xyz[k] } else { t.rpy[k] };
        if v != 0.0 {
            return Err(DesignError::Invalid {
                field: field(key, k)(),
                reason: format!(
                    "{v} leaves the plane: a planar arm's tool point is offset in x and y and \
                     turned about z only (z, roll and pitch must be 0)"
                ),
            });
        }
    }
    Ok(())
}

/// A validated arm, ready for analysis. Built only by [`Arm::try_new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Arm {
    links: Vec<Link>,
    payload: Option<crate::model::body::PayloadSpec>,
    tool: Option<crate::model::body::FrameSpec>,
    gravity: f64,
    orientation: bool,
    angular_weight: f64,
    workspace: Workspace,
}

impl Arm {
    /// Validates a design.
    ///
    /// # Errors
    /// A [`DesignError`] naming the first offending field: non-finite numbers, non-positive
    /// length, mass or speed, negative inertia, peak torque or gravity, torque at max speed
    /// above peak, 0 or more than [`MAX_JOINTS`] links, joint ranges of the wrong count or
    /// empty, margins or weights out of range.
    pub fn try_new(design: &Design) -> Result<Self, DesignError> {
        let n = design.links.len();
        if n == 0 || n > MAX_JOINTS {
            return Err(DesignError::LinkCount {
                count: n,
                max: MAX_JOINTS,
            });
        }
        let gravity = within(|| "gravity".into(), design.gravity, limits::GRAVITY)?;
        let mut links = Vec::with_capacity(n);
        let mut drives = Vec::with_capacity(n);
        for (i, l) in design.links.iter().enumerate() {
            let f = |name: &'static str| move || format!("links[{i}].{name}").into();
            let length = within(f("length"), l.length, limits::LENGTH)?;
            let mass = within(f("mass"), l.mass, limits::MASS)?;
            let rx = within(f("com[0]"), l.com[0], limits::COM)?;
            let ry = within(f("com[1]"), l.com[1], limits::COM)?;
            let inertia = within(f("inertia"), l.inertia, limits::INERTIA)?;
            let a = l
                .actuator
                .check(&FieldPath::from("links").index(i).key("actuator"), false)?;
            // A link with (almost) no inertia about its own joint makes A(q) (almost)
            // singular: the radius of gyration about the joint has a floor.
            let about_joint = inertia + mass * (rx * rx + ry * ry);
            let floor = mass * (limits::GYRATION_FRACTION * length).powi(2);
            if !crate::error::at_most(floor, about_joint) {
                return Err(DesignError::Invalid {
                    field: format!("links[{i}].inertia").into(),
                    reason: format!(
                        "the inertia about the joint, I + m·|com|² = {about_joint:e} kg·m², \
                         is below {floor:e} kg·m² (a radius of gyration of {} of the length): \
                         give the link an inertia or move its centre of mass off the joint",
                        limits::GYRATION_FRACTION
                    ),
                });
            }
            links.push(Link {
                length,
                mass,
                com: [rx, ry],
                inertia,
                limits_zero: TorqueLimits::symmetric(a.peak_torque),
                limits_max_speed: TorqueLimits::symmetric(a.torque_at_max_speed),
                max_speed: a.max_speed,
                armature: a.armature,
            });
            drives.push(a);
        }
        // A drive's mass is a point mass at its joint: at the far end of the link before
        // it, or at the near end of the link it moves (where it adds no inertia about
        // that joint).
        for (k, joint, mass) in carried_masses(&drives) {
            let at = if k == joint {
                [0.0, 0.0]
            } else {
                [links[k].length, 0.0]
            };
            add_point_mass(&mut links[k], mass, at);
        }
        let angular_weight = within(
            || "task.angular_weight".into(),
            design.task.angular_weight,
            limits::ANGULAR_WEIGHT,
        )?;
        let workspace = Workspace::try_new(
            design.workspace.as_ref(),
            design.cost,
            &vec![(WHOLE_TURN, true); n],
        )?;
        let payload = match &design.payload {
            Some(p) => {
                // In the plane only the mass, the centre of mass's x, y and the moment
                // about z move anything (a lamina's ixx, iyy need not be written).
                let field = |name: &'static str| move || FieldPath::from("payload").key(name);
                within(field("mass"), p.mass, crate::model::body::CHAIN_MASS)?;
                for k in 0..3 {
                    within(
                        || FieldPath::from("payload").key("com").index(k),
                        p.com[k],
                        limits::COM,
                    )?;
                }
                within(
                    || FieldPath::from("payload").key("inertia").key("izz"),
                    p.inertia.izz,
                    limits::INERTIA,
                )?;
                Some(*p)
            }
            None => None,
        };
        if let Some(t) = &design.tool {
            check_planar_tool(t)?;
        }
        let tool_offset = planar_offset(design.tool.as_ref());
        if let (Some(p), Some(last)) = (&payload, links.last_mut()) {
            if p.mass > 0.0 || p.inertia.izz > 0.0 {
                // One rigid body with the last link, its centre of mass given in the
                // tool's frame.
                let [dx, dy, turn] = tool_offset;
                let at = if design.tool.is_some() {
                    let (s, c) = turn.sin_cos();
                    [
                        last.length + dx + c * p.com[0] - s * p.com[1],
                        dy + s * p.com[0] + c * p.com[1],
                    ]
                } else {
                    [last.length + p.com[0], p.com[1]]
                };
                add_body(last, p.mass, at, p.inertia.izz);
            }
        }
        Ok(Self {
            payload,
            tool: design.tool,
            links,
            gravity,
            orientation: design.task.orientation,
            angular_weight,
            workspace,
        })
    }

    /// Number of joints n.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// Number of operational coordinates m (2, or 3 with orientation).
    #[must_use]
    pub fn task_dim(&self) -> usize {
        if self.orientation {
            3
        } else {
            2
        }
    }

    /// The links, base to tip, as the dynamics see them: the payload is in the last.
    #[must_use]
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// What the tool holds, as the design gives it.
    #[must_use]
    pub fn payload(&self) -> Option<&crate::model::body::PayloadSpec> {
        self.payload.as_ref()
    }

    /// The tool centre point as the design gives it (`None`: the end of the last link).
    #[must_use]
    pub fn tool(&self) -> Option<&crate::model::body::FrameSpec> {
        self.tool.as_ref()
    }

    /// The tool point's offset from the end of the last link in that link's frame and its
    /// turn about z: (x, y, angle) (m, m, rad), zeros without a tool.
    #[must_use]
    pub fn tool_offset(&self) -> [f64; 3] {
        planar_offset(self.tool.as_ref())
    }

    /// The segment from the last joint to the tool point in the last link's frame: its
    /// length (m) and its angle to the link (rad); (l_n, 0) without a tool offset. A
    /// two-link arm's tool point is that of a two-link arm whose second link is this
    /// segment, its joint angle q2 + the angle.
    #[must_use]
    pub fn last_segment(&self) -> (f64, f64) {
        let l = self.links.last().map_or(0.0, |l| l.length);
        let [dx, dy, _] = self.tool_offset();
        if self.tool.is_none() || (dx == 0.0 && dy == 0.0) {
            (l, 0.0)
        } else {
            ((l + dx).hypot(dy), dy.atan2(l + dx))
        }
    }

    /// Gravity magnitude along −y (m/s²).
    #[must_use]
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Whether φ is an operational coordinate.
    #[must_use]
    pub fn has_orientation(&self) -> bool {
        self.orientation
    }

    /// The arm is a planar two-link arm with an (x, y) task: the case of the paper's
    /// section 6, with a closed form (the `two_link` module) and Cartesian maps.
    #[must_use]
    pub fn is_two_link(&self) -> bool {
        self.dof() == 2 && !self.has_orientation()
    }

    /// w of eq. 20 (m/rad).
    #[must_use]
    pub fn angular_weight(&self) -> f64 {
        self.angular_weight
    }

    /// The workspace box, w(q)'s margins and eq. 28's weights.
    #[must_use]
    pub fn workspace(&self) -> &Workspace {
        &self.workspace
    }

    /// Full reach Σ l_i (m), the last link's to the tool point.
    #[must_use]
    pub fn reach(&self) -> f64 {
        let n = self.links.len();
        self.links[..n.saturating_sub(1)]
            .iter()
            .map(|l| l.length)
            .sum::<f64>()
            + self.last_segment().0
    }

    /// Checks that `q` has one finite value per joint, each within `range`
    /// ([`limits::ANGLE`] for angles, [`limits::VELOCITY`] for velocities).
    ///
    /// # Errors
    /// [`DesignError::Length`], [`DesignError::NotFinite`] or [`DesignError::OutOfRange`]
    /// naming `field`.
    pub fn check_joint_vector(
        &self,
        field: &str,
        q: &[f64],
        range: limits::Bounds,
    ) -> Result<(), DesignError> {
        check_joint_vector(self.dof(), field, q, range)
    }
}

/// Adds a body of `mass` (kg) at `at` (m, link frame) with inertia `izz` about its centre
/// to `link`: one rigid body, masses, centres of mass and the moments about z summed by the
/// parallel-axis theorem.
fn add_body(link: &mut Link, mass: f64, at: [f64; 2], izz: f64) {
    let total = link.mass + mass;
    let com = [0, 1].map(|k| (link.mass * link.com[k] + mass * at[k]) / total);
    let d2 = |c: [f64; 2]| (c[0] - com[0]).powi(2) + (c[1] - com[1]).powi(2);
    link.inertia = link.inertia + link.mass * d2(link.com) + izz + mass * d2(at);
    link.mass = total;
    link.com = com;
}

fn add_point_mass(link: &mut Link, mass: f64, at: [f64; 2]) {
    add_body(link, mass, at, 0.0);
}

/// Checks that `q` holds `dof` finite values, each within `range`, for planar arms and
/// chains alike.
pub(crate) fn check_joint_vector(
    dof: usize,
    field: &str,
    q: &[f64],
    range: limits::Bounds,
) -> Result<(), DesignError> {
    if q.len() != dof {
        return Err(DesignError::Length {
            field: field.into(),
            expected: dof,
            found: q.len(),
        });
    }
    for (i, &v) in q.iter().enumerate() {
        within(|| format!("{field}[{i}]").into(), v, range)?;
    }
    Ok(())
}

/// A full turn, `[−π, π]`: a planar joint's range, and a continuous joint's.
pub(crate) const WHOLE_TURN: JointRange = JointRange {
    min: -std::f64::consts::PI,
    max: std::f64::consts::PI,
};

/// A design's validated `workspace` and `cost`, for planar arms and chains alike: the
/// joint-space box the workspace figures are taken over, the margins over which eq. 27's
/// weight w(q) relaxes near the box's edges and near singularities, and eq. 28's weights.
#[derive(Debug, Clone, PartialEq)]
pub struct Workspace {
    ranges: Vec<JointRange>,
    edge_margin: f64,
    singularity_margin: f64,
    cost: CostWeights,
}

impl Workspace {
    /// Checks `spec` (`workspace`, the defaults without one) and `cost` for an arm whose
    /// joints have the ranges `joints` (each with whether it turns: a turning joint's
    /// range may span at most a full turn). An empty `spec.joint_ranges` means `joints`.
    pub(crate) fn try_new(
        spec: Option<&WorkspaceSpec>,
        cost: Option<CostWeights>,
        joints: &[(JointRange, bool)],
    ) -> Result<Self, DesignError> {
        let default = WorkspaceSpec::default();
        let ws = spec.unwrap_or(&default);
        let n = joints.len();
        let ranges = if ws.joint_ranges.is_empty() {
            joints.iter().map(|(r, _)| *r).collect()
        } else {
            if ws.joint_ranges.len() != n {
                return Err(DesignError::Length {
                    field: "workspace.joint_ranges".into(),
                    expected: n,
                    found: ws.joint_ranges.len(),
                });
            }
            let mut out = Vec::with_capacity(n);
            for (i, (r, &(_, turns))) in ws.joint_ranges.iter().zip(joints).enumerate() {
                let field = || format!("workspace.joint_ranges[{i}]").into();
                let min = within(field, r[0], limits::JOINT_BOUND)?;
                let max = within(field, r[1], limits::JOINT_BOUND)?;
                if min >= max {
                    return Err(DesignError::EmptyRange {
                        field: field(),
                        min,
                        max,
                    });
                }
                if turns && max - min > std::f64::consts::TAU + 1e-9 {
                    return Err(DesignError::Invalid {
                        field: field(),
                        reason: format!(
                            "[{}, {}] spans {} rad, more than a full turn (2π): \
                             a range of a full turn already covers every angle",
                            Num(min),
                            Num(max),
                            Num(max - min)
                        ),
                    });
                }
                out.push(JointRange { min, max });
            }
            out
        };
        let edge_margin = within(
            || "workspace.edge_margin".into(),
            ws.edge_margin,
            limits::EDGE_MARGIN,
        )?;
        let singularity_margin = within(
            || "workspace.singularity_margin".into(),
            ws.singularity_margin,
            limits::SINGULARITY_MARGIN,
        )?;
        let cost = cost.unwrap_or_default();
        for (name, v) in [
            ("alpha_zero", cost.alpha_zero),
            ("alpha_max_speed", cost.alpha_max_speed),
            ("weight_max_speed", cost.weight_max_speed),
        ] {
            within(|| format!("cost.{name}").into(), v, limits::COST_WEIGHT)?;
        }
        Ok(Self {
            ranges,
            edge_margin,
            singularity_margin,
            cost,
        })
    }

    /// The joint ranges of the box, one per joint.
    #[must_use]
    pub fn joint_ranges(&self) -> &[JointRange] {
        &self.ranges
    }

    /// Band width at range edges for w(q) (rad).
    #[must_use]
    pub fn edge_margin(&self) -> f64 {
        self.edge_margin
    }

    /// Kinematic isotropy below which w(q) falls to 0.
    #[must_use]
    pub fn singularity_margin(&self) -> f64 {
        self.singularity_margin
    }

    /// The weights of eq. 28.
    #[must_use]
    pub fn cost_weights(&self) -> CostWeights {
        self.cost
    }
}

/// The names of the built-in designs.
pub const PRESET_NAMES: [&str; 3] = [
    "khatib-burdick-1986-initial",
    "khatib-burdick-1986-optimized",
    "planar-3r-orientation",
];

/// The configuration (rad) a built-in design opens at: one the paper's figures show for
/// the two-link arms, a bent elbow inside the box for the 3R arm. `None` for an unknown
/// name.
#[must_use]
pub fn preset_home(name: &str) -> Option<Vec<f64>> {
    match name {
        "khatib-burdick-1986-initial" | "khatib-burdick-1986-optimized" => Some(vec![0.3, 1.2]),
        "planar-3r-orientation" => Some(vec![0.3, 0.9, -0.6]),
        _ => None,
    }
}

/// A built-in design by name, or `None`.
///
/// - `khatib-burdick-1986-initial`: the paper's Fig. 5 design.
/// - `khatib-burdick-1986-optimized`: the paper's Fig. 6 design.
/// - `planar-3r-orientation`: a 3R arm with an (x, y, φ) task, m = 3.
#[must_use]
pub fn preset(name: &str) -> Option<Design> {
    let link = |length, mass, rx, inertia, peak, at_speed| LinkSpec {
        length,
        mass,
        com: [rx, 0.0],
        inertia,
        actuator: ActuatorSpec::limits(peak, at_speed, 2.0),
    };
    // The paper's arms work in front of the shoulder on one elbow branch:
    // q1 ∈ [−90°, 90°], q2 ∈ [0, 180°] (the README's reproduction section says why).
    let paper_box = WorkspaceSpec {
        joint_ranges: vec![
            [-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2],
            [0.0, std::f64::consts::PI],
        ],
        ..WorkspaceSpec::default()
    };
    let planar = |name: &str, links| Design {
        name: name.to_owned(),
        gravity: 9.81,
        links,
        task: TaskSpec::default(),
        workspace: Some(paper_box.clone()),
        cost: None,
        payload: None,
        tool: None,
    };
    match name {
        "khatib-burdick-1986-initial" => Some(planar(
            "Khatib & Burdick 1986, initial design (Fig. 5)",
            vec![
                link(0.5, 12.5, 0.25, 1.602, 500.0, 350.0),
                link(0.5, 9.5, 0.25, 0.664, 200.0, 140.0),
            ],
        )),
        "khatib-burdick-1986-optimized" => Some(planar(
            "Khatib & Burdick 1986, optimized design (Fig. 6)",
            vec![
                link(0.6, 16.92, 0.20, 1.93, 612.0, 428.0),
                link(0.4, 6.09, 0.21, 0.39, 130.0, 91.0),
            ],
        )),
        "planar-3r-orientation" => {
            let mut d = planar(
                "Planar 3R arm with an (x, y, φ) task",
                vec![
                    link(0.45, 9.0, 0.2, 0.25, 320.0, 224.0),
                    link(0.35, 5.5, 0.16, 0.09, 140.0, 98.0),
                    link(0.15, 1.8, 0.07, 0.008, 40.0, 28.0),
                ],
            );
            d.task = TaskSpec {
                orientation: true,
                angular_weight: 0.3,
            };
            d.workspace = None;
            Some(d)
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_arm_checks_its_workspace_box_the_same_way() {
        use crate::model::chain::{JointKind, SerialChain};
        let wide = [-4.0, 4.0];
        let refused = |e: DesignError, i: usize| {
            let text = e.to_string();
            assert!(
                text.starts_with(&format!("workspace.joint_ranges[{i}]"))
                    && text.contains("full turn"),
                "{text}"
            );
        };
        // A planar arm's joints all turn: a range over a full turn is refused.
        let mut d = preset("khatib-burdick-1986-optimized").unwrap();
        d.workspace
            .get_or_insert_with(Default::default)
            .joint_ranges = vec![[-1.0, 1.0], wide];
        refused(Arm::try_new(&d).unwrap_err(), 1);
        // So is a chain's turning joint; a prismatic joint's range is a length.
        let mut c = crate::model::presets::chain_preset("puma-560").unwrap();
        let n = c.joints.len();
        let mut ranges = vec![[-1.0, 1.0]; n];
        ranges[n - 1] = wide;
        c.workspace = Some(WorkspaceSpec {
            joint_ranges: ranges.clone(),
            ..WorkspaceSpec::default()
        });
        refused(SerialChain::try_new(&c).unwrap_err(), n - 1);
        c.joints[n - 1].kind = JointKind::Prismatic;
        c.joints[n - 1].limits = Some([-4.0, 4.0]);
        let chain = SerialChain::try_new(&c).unwrap();
        assert_eq!(chain.workspace().joint_ranges()[n - 1].max, 4.0);
        // Without ranges the box is each joint's whole range.
        c.workspace = None;
        let chain = SerialChain::try_new(&c).unwrap();
        assert_eq!(chain.workspace().joint_ranges()[n - 1].min, -4.0);
    }

    #[test]
    fn presets_are_valid_and_round_trip() {
        for name in PRESET_NAMES {
            let d = preset(name).expect("preset exists");
            let back = Design::from_json(&d.to_json()).expect("valid");
            assert_eq!(d, back, "{name}");
        }
        assert!(preset("nope").is_none());
    }

    #[test]
    fn every_preset_opens_inside_its_box_with_one_angle_per_joint() {
        for name in PRESET_NAMES {
            let arm = Arm::try_new(&preset(name).unwrap()).unwrap();
            let q = preset_home(name).expect("a home for every preset");
            arm.check_joint_vector("q", &q, limits::ANGLE).unwrap();
            for (r, v) in arm.workspace().joint_ranges().iter().zip(&q) {
                assert!(
                    r.min < *v && *v < r.max,
                    "{name}: {v} outside [{}, {}]",
                    r.min,
                    r.max
                );
            }
        }
        assert!(preset_home("nope").is_none());
    }

    #[test]
    fn every_number_reads_back_exactly() {
        // Found by fuzzing (a reliability finding): serde_json's default float parser is not correctly
        // rounded, and 4.201734264323207e-138 read back one ulp off; `float_roundtrip` on.
        let mut d = preset("planar-3r-orientation").unwrap();
        for (k, v) in [
            4.201734264323207e-138,
            0.1 + 0.2,
            1.0 / 3.0,
            5e-324,
            9.007199254740993e15,
        ]
        .into_iter()
        .enumerate()
        {
            d.links[k % 3].inertia = v;
            let text = d.to_json();
            let back: Design = serde_json::from_str(&text).unwrap();
            assert_eq!(back.links[k % 3].inertia.to_bits(), v.to_bits(), "{v:e}");
        }
    }

    #[test]
    fn a_design_must_be_one_json_object() {
        let text = preset("khatib-burdick-1986-initial").unwrap().to_json();
        assert!(Design::from_json(&text).is_ok());
        for bad in [
            format!("{text} x"),
            format!("{text}{text}"),
            "[9.81, []]".to_owned(),
            "[]".to_owned(),
            String::new(),
        ] {
            let e = Design::from_json(&bad).unwrap_err();
            assert!(matches!(e, DesignError::Parse { .. }), "{bad:?}: {e}");
        }
        // Found by fuzzing: an unknown top-level key gave an empty field (": unknown
        // field"), and a newline inside a key a message of two lines.
        let e = Design::from_json(&text.replacen("\"name\"", "\"\"", 1)).unwrap_err();
        assert_eq!(e.field(), "design", "{e}");
        let e = Design::from_json(&text.replacen("\"name\"", "\"a\\nb\"", 1)).unwrap_err();
        assert!(!e.to_string().contains('\n'), "{e}");
    }

    #[test]
    fn errors_name_the_field() {
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        d.links[1].mass = -1.0;
        let e = Arm::try_new(&d).unwrap_err();
        assert_eq!(e.field(), "links[1].mass");
        d.links[1].mass = f64::NAN;
        assert!(matches!(
            Arm::try_new(&d),
            Err(DesignError::NotFinite { .. })
        ));
        d.links[1].mass = 1.0;
        d.links[0].actuator.torque_at_max_speed = 600.0;
        assert!(matches!(
            Arm::try_new(&d),
            Err(DesignError::TorqueAboveStall { .. })
        ));
    }

    #[test]
    fn parse_errors_carry_a_path() {
        let text = r#"{"gravity": 9.81, "links": [{"length": 0.5, "mass": 1, "com": [0,0], "inertia": 0.1,
            "actuator": {"peak_torque": 1, "torque_at_max_speed": 1, "max_speed": 1, "colour": 3}}]}"#;
        let e = Design::from_json(text).unwrap_err();
        assert_eq!(e.field(), "links[0].actuator.colour", "{e}");
        assert!(e.to_string().contains("colour"), "{e}");
        let e = Design::from_json(r#"{"gravity": 9.81, "links": [{"length": 0.5}]}"#).unwrap_err();
        assert!(e.to_string().contains("mass"), "{e}");
    }
}
