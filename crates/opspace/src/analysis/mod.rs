//! Everything the paper computes at one configuration, for every arm: one result type,
//! [`Analysis`], filled by one tail (`complete`) from what the arm's own dynamics give (the
//! planar closed forms here, a chain's recursive algorithms in [`chain`]).
//!
//! | Module | What | Paper |
//! |---|---|---|
//! | [`operational`] | Λ, E = J A⁻¹, B̃, C̃ | eqs. 3–11 |
//! | [`available_torque`] | the torque left after gravity and the velocity terms, γ0, γv | eqs. 12–20 |
//! | [`polytope`] | the acceleration polytopes and their inscribed balls | eqs. 21–26 |
//! | [`transmission`] | ‖E‖₂, κ(E) and the local cost | eq. 28 |
//! | [`weights`](mod@weights) | the weight w(q) | eq. 27 |
//! | [`measures`] | the ellipsoids and the force polytope | — |
//! | [`figure`] | the scalar figures of a configuration, their names and units | — |
//! | [`chain`] | the analysis of a chain (the one general path) | eqs. 3–26 |
//! | [`kernel`] | the same figures on the stack, for maps and summaries | — |
//! | [`two_link`] | the two-link closed form, the fast path of 2R maps | eqs. 29–33 |
//! | [`planar`] | a planar arm analysed as its chain | section 6 |
//! | [`payload`] | r0, rv and the isotropic force against the payload mass; the largest payload for an r0 | — |

pub mod available_torque;
pub mod chain;
pub mod figure;
pub mod kernel;
pub mod measures;
pub mod operational;
pub mod payload;
pub mod planar;
pub mod polytope;
pub mod transmission;
pub mod two_link;
pub mod weights;

use nalgebra::{DMatrix, DVector};

use crate::analysis::available_torque::{gamma_max_speed_from, gamma_zero_from, AvailableTorque};
use crate::analysis::figure::Sample;
use crate::analysis::operational::{
    coriolis_centrifugal, operational_model, weights, CoriolisCentrifugal, OperationalModel,
};
use crate::analysis::polytope::{
    inscribed_balls_scaled, zonotope_faces_3d, zonotope_vertices_2d, zonotope_vertices_3d,
    InscribedBall,
};
use crate::analysis::transmission::{local_cost, Transmission};
use crate::analysis::weights::relaxation_weight;
use crate::dynamics::kinematics::{forward, jdot_qdot, PlanarPose};
use crate::dynamics::planar::gravity_torque;
use crate::error::DesignError;
use crate::model::planar::{Arm, TorqueLimits, Workspace, MAX_JOINTS};

/// The full analysis of one configuration of an arm. `P` is where the arm is at q: a planar
/// arm's joint points ([`PlanarPose`]) or a chain's frames (`dynamics::chain::Kinematics`);
/// every figure is the same for both.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis<P> {
    /// Joint positions q (rad, m for prismatic joints).
    pub q: Vec<f64>,
    /// Joint velocities q̇ used for `jdot_qdot` (rad/s).
    pub qd: Vec<f64>,
    /// The arm placed at q: its joint and tool positions.
    pub placement: P,
    /// J (the task's m rows), A, A⁻¹, E = J A⁻¹, Λ, ι(WJ).
    pub model: OperationalModel,
    /// g(q) (N·m).
    pub gravity_torque: DVector<f64>,
    /// h = J̇q̇ of the task's coordinates at `qd` (m/s², rad/s²).
    pub jdot_qdot: DVector<f64>,
    /// B̃ and C̃ of b̃ = b − JᵀΛh (eq. 11), `None` at a singular configuration.
    pub coriolis_centrifugal: Option<CoriolisCentrifugal>,
    /// γ0, eq. 17.
    pub gamma_zero: AvailableTorque,
    /// γv, eqs. 23 and 24; `None` at a singular configuration.
    pub gamma_max_speed: Option<AvailableTorque>,
    /// E0 = W E N0 (eq. 22).
    pub e_zero: DMatrix<f64>,
    /// Ev = W E Nv (eq. 26); `None` at a singular configuration.
    pub e_max_speed: Option<DMatrix<f64>>,
    /// r0 and its touching direction (weighted task coordinates).
    pub iso_accel_zero: InscribedBall,
    /// rv and its touching direction (radius 0 at a singular configuration).
    pub iso_accel_max_speed: InscribedBall,
    /// ‖E0‖, κ(E0).
    pub transmission_zero: Transmission,
    /// ‖Ev‖, κ(Ev); `None` at a singular configuration.
    pub transmission_max_speed: Option<Transmission>,
    /// C(q, η), eq. 28 (s²/m).
    pub local_cost: f64,
    /// w(q) of eq. 27 at this configuration (dimensionless, in [0, 1]).
    pub weight: f64,
    /// The isotropic force of the force polytope (eq. 16; N), as
    /// [`crate::analysis::measures::iso_force`] gives it.
    pub iso_force: f64,
    /// The diagonal of W (eq. 20): 1 on linear, the angular weight on angular coordinates.
    pub task_weights: DVector<f64>,
    /// Each joint's torque limits at zero speed, [Γ̲0, Γ̄0] (N·m).
    pub limits_zero: Vec<TorqueLimits>,
}

/// E N: the columns of `e` scaled by `gamma`, then the rows by W.
pub(crate) fn weighted_scaled(e: &DMatrix<f64>, w: &DVector<f64>, gamma: &[f64]) -> DMatrix<f64> {
    DMatrix::from_fn(e.nrows(), e.ncols(), |r, c| w[r] * e[(r, c)] * gamma[c])
}

/// What an arm's own dynamics give at one configuration, before the figures.
pub(crate) struct Dynamics {
    pub model: OperationalModel,
    pub gravity_torque: DVector<f64>,
    pub jdot_qdot: DVector<f64>,
    pub coriolis_centrifugal: Option<CoriolisCentrifugal>,
}

/// One joint's actuator as the figures see it: [Γ̲0, Γ̄0], [Γ̲v, Γ̄v] (N·m) and q̇̄ (rad/s).
pub(crate) type Drive = (TorqueLimits, TorqueLimits, f64);

/// What the figures need of the arm beyond its dynamics.
pub(crate) struct Task<'a> {
    /// W's diagonal.
    pub weights: DVector<f64>,
    /// Each joint's actuator.
    pub drives: Vec<Drive>,
    /// The workspace box and eq. 28's weights, for w(q) and C(q, η).
    pub workspace: &'a Workspace,
    /// The design field an overflow is reported against.
    pub field: &'a str,
}

/// The figures of one configuration from its dynamics: E0, Ev, the radii, the
/// transmissions, the cost, the weight and the isotropic force, with the guard that nothing
/// undefined leaves the analysis. The one tail of every arm's analysis.
///
/// # Errors
/// [`DesignError::Overflow`] where a figure is not finite.
pub(crate) fn complete<P>(
    q: &[f64],
    qd: Vec<f64>,
    placement: P,
    d: Dynamics,
    task: Task<'_>,
) -> Result<Analysis<P>, DesignError> {
    let overflow = |quantity: &str| DesignError::Overflow {
        field: task.field.into(),
        quantity: quantity.to_owned(),
    };
    let model = d.model;
    let n = model.e.ncols();
    let w = &task.weights;
    let limits_zero: Vec<TorqueLimits> = task.drives.iter().map(|d| d.0).collect();
    let gamma_zero = gamma_zero_from(limits_zero.iter().copied(), &d.gravity_torque);
    let mut limits_v = [TorqueLimits::symmetric(0.0); MAX_JOINTS];
    let mut speeds = [0.0; MAX_JOINTS];
    for (i, &(_, v, speed)) in task.drives.iter().enumerate() {
        limits_v[i] = v;
        speeds[i] = speed;
    }
    let gamma_max_speed = d
        .coriolis_centrifugal
        .as_ref()
        .map(|cc| gamma_max_speed_from(&limits_v[..n], &speeds[..n], &d.gravity_torque, cc));
    let e_zero = weighted_scaled(&model.e, w, &gamma_zero.gamma);
    let e_max_speed = gamma_max_speed
        .as_ref()
        .map(|gv| weighted_scaled(&model.e, w, &gv.gamma));
    // D_a0 and D_av share W E: their facet normals are found once.
    let we = DMatrix::from_fn(model.e.nrows(), n, |r, c| w[r] * model.e[(r, c)]);
    let zero_gamma = [0.0; MAX_JOINTS];
    let gv: &[f64] = gamma_max_speed
        .as_ref()
        .map_or(&zero_gamma[..n], |g| &g.gamma);
    let [iso_accel_zero, iso_accel_max_speed] =
        inscribed_balls_scaled(&we, [&gamma_zero.gamma, gv]);
    let transmission_zero =
        Transmission::of_fast(&e_zero).ok_or_else(|| overflow("E0 = W E N0"))?;
    let transmission_max_speed = match &e_max_speed {
        Some(ev) => Some(Transmission::of_fast(ev).ok_or_else(|| overflow("Ev = W E Nv"))?),
        None => None,
    };
    let local_cost = local_cost(
        &task.workspace.cost_weights(),
        &transmission_zero,
        transmission_max_speed.as_ref(),
    );
    let weight = relaxation_weight(task.workspace, q, model.kinematic_isotropy);
    let all_finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !all_finite(d.gravity_torque.as_slice()) {
        return Err(overflow("the gravity torque g(q)"));
    }
    if !all_finite(d.jdot_qdot.as_slice()) {
        return Err(DesignError::Overflow {
            field: "qd".into(),
            quantity: "J̇q̇".to_owned(),
        });
    }
    if !d
        .coriolis_centrifugal
        .as_ref()
        .is_none_or(|c| all_finite(c.coriolis.as_slice()) && all_finite(c.centrifugal.as_slice()))
    {
        return Err(overflow("B̃ and C̃"));
    }
    let iso_force = crate::analysis::measures::iso_force(
        &crate::analysis::measures::column_lengths(&model.jacobian),
        d.gravity_torque.as_slice(),
        &limits_zero,
    );
    if !(iso_accel_zero.radius.is_finite()
        && iso_accel_max_speed.radius.is_finite()
        && local_cost.is_finite()
        && weight.is_finite())
    {
        return Err(overflow("the inscribed radii and the local cost"));
    }
    Ok(Analysis {
        q: q.to_vec(),
        qd,
        placement,
        model,
        gravity_torque: d.gravity_torque,
        jdot_qdot: d.jdot_qdot,
        coriolis_centrifugal: d.coriolis_centrifugal,
        gamma_zero,
        gamma_max_speed,
        e_zero,
        e_max_speed,
        iso_accel_zero,
        iso_accel_max_speed,
        transmission_zero,
        transmission_max_speed,
        local_cost,
        weight,
        iso_force,
        task_weights: task.weights,
        limits_zero,
    })
}

/// The analysis of one configuration `q` (rad) of a planar arm by the planar closed forms
/// (joint points, J, A and h written out for links in a plane): the independent derivation
/// that the explorer's one path, the arm's chain in the plane (`analysis::planar::analyze`,
/// re-exported as `opspace::analyze`), is held to, to 1e-12 relative. `qd` (rad/s, may be
/// empty for zero) only enters `jdot_qdot`.
///
/// # Errors
/// [`DesignError::Length`] or [`DesignError::NotFinite`] for a bad `q` or `qd`; the errors of
/// [`operational_model`].
///
/// # Examples
/// ```
/// let arm = opspace::Arm::try_new(&opspace::preset("khatib-burdick-1986-initial").unwrap()).unwrap();
/// let a = opspace::analysis::analyze_closed_form(&arm, &[0.3, 1.2], &[]).unwrap();
/// assert!((a.iso_accel_zero.radius - 40.87983827957162).abs() < 1e-9);
/// ```
pub fn analyze_closed_form(
    arm: &Arm,
    q: &[f64],
    qd: &[f64],
) -> Result<Analysis<PlanarPose>, DesignError> {
    arm.check_joint_vector("q", q, crate::model::planar::limits::ANGLE)?;
    let qd: Vec<f64> = if qd.is_empty() {
        vec![0.0; arm.dof()]
    } else {
        arm.check_joint_vector("qd", qd, crate::model::planar::limits::VELOCITY)?;
        qd.to_vec()
    };
    let pose = forward(arm, q);
    let model = operational_model(arm, &pose)?;
    let coriolis_centrifugal = coriolis_centrifugal(arm, &pose, &model);
    let dynamics = Dynamics {
        gravity_torque: gravity_torque(arm, &pose),
        jdot_qdot: jdot_qdot(arm, &pose, &qd),
        model,
        coriolis_centrifugal,
    };
    let drives = arm.links().iter();
    let task = Task {
        weights: weights(arm),
        drives: drives
            .map(|l| (l.limits_zero, l.limits_max_speed, l.max_speed))
            .collect(),
        workspace: arm.workspace(),
        field: "links",
    };
    complete(q, qd, pose, dynamics, task)
}

impl<P> Analysis<P> {
    /// The ellipsoids and the force polytope of this configuration
    /// ([`crate::analysis::measures::Measures`]), with the zero-speed limits.
    #[must_use]
    pub fn measures(&self) -> crate::analysis::measures::Measures {
        crate::analysis::measures::Measures::of(
            &self.e_zero,
            self.e_max_speed.as_ref(),
            self.model.lambda.as_ref(),
            &self.model.jacobian,
            &self.gravity_torque,
            &self.limits_zero,
        )
    }

    /// Vertices of D_a0 = E0·[−1, 1]ⁿ about the origin: counter-clockwise for m = 2,
    /// unordered for m = 3, none for other m, where only the radius is computed (m/s²).
    #[must_use]
    pub fn polytope_zero(&self) -> Vec<Vec<f64>> {
        polytope_vertices(&self.e_zero, &[0.0; 3])
    }

    /// Vertices of D_av = Ev·[−1, 1]ⁿ; empty at a singular configuration.
    #[must_use]
    pub fn polytope_max_speed(&self) -> Vec<Vec<f64>> {
        self.e_max_speed
            .as_ref()
            .map(|e| polytope_vertices(e, &[0.0; 3]))
            .unwrap_or_default()
    }

    /// The faces of D_a0 for drawing (m = 3): polygons counter-clockwise from outside.
    #[must_use]
    pub fn polytope_zero_faces(&self) -> Vec<Vec<[f64; 3]>> {
        if self.e_zero.nrows() == 3 {
            zonotope_faces_3d(&self.e_zero)
        } else {
            Vec::new()
        }
    }

    /// The true gravity-biased acceleration set of Fig. 3, W E·([Γ̲0 − g, Γ̄0 − g]), for
    /// m = 2 (counter-clockwise); for m = 3 its unordered vertices (m/s²).
    #[must_use]
    pub fn polytope_gravity_biased(&self) -> Vec<Vec<f64>> {
        let (gens, centre) = self.gravity_biased_zonotope(&self.model.e);
        polytope_vertices(&gens, centre.as_slice())
    }

    /// The gravity-biased set of the operational matrix `e` (E, or some of its rows) as a
    /// zonotope: generators W e diag((Γ̄0 − Γ̲0)/2) and centre W e ((Γ̄0 + Γ̲0)/2 − g).
    pub(crate) fn gravity_biased_zonotope(&self, e: &DMatrix<f64>) -> (DMatrix<f64>, DVector<f64>) {
        // `e` holds the task's rows or the linear ones (weight 1).
        let w = if e.nrows() == self.task_weights.len() {
            self.task_weights.clone()
        } else {
            DVector::from_element(e.nrows(), 1.0)
        };
        let half: Vec<f64> = self
            .limits_zero
            .iter()
            .map(|l| 0.5 * (l.max - l.min))
            .collect();
        let mid = DVector::from_iterator(
            self.limits_zero.len(),
            self.limits_zero
                .iter()
                .zip(self.gravity_torque.iter())
                .map(|(l, g)| 0.5 * (l.max + l.min) - g),
        );
        let gens = weighted_scaled(e, &w, &half);
        let centre = (e * mid).component_mul(&w);
        (gens, centre)
    }
}

/// Vertices of M·[−1, 1]ⁿ + centre for m = 2 (counter-clockwise) or 3 (each once); empty
/// for other m.
fn polytope_vertices(m: &DMatrix<f64>, centre: &[f64]) -> Vec<Vec<f64>> {
    match m.nrows() {
        2 => zonotope_vertices_2d(m, [centre[0], centre[1]])
            .into_iter()
            .map(|p| p.to_vec())
            .collect(),
        3 => zonotope_vertices_3d(m)
            .into_iter()
            .map(|p| vec![p[0] + centre[0], p[1] + centre[1], p[2] + centre[2]])
            .collect(),
        _ => Vec::new(),
    }
}

fn mask(t: &AvailableTorque) -> u16 {
    t.saturated.iter().fold(0, |m, &i| m | (1 << i))
}

/// The figures of one analysis (planar or spatial, heap or stack): the radii, the
/// transmissions (a missing Ev reads as ‖Ev‖ = 0, κ infinite), the cost, the weight and the
/// saturation masks.
pub(crate) fn sample_of(
    radii: [f64; 2],
    zero: Transmission,
    max_speed: Option<Transmission>,
    cost_and_weight: [f64; 2],
    iso_force: f64,
    [saturated_zero, saturated_max_speed]: [u16; 2],
) -> Sample {
    let tv = max_speed.unwrap_or(Transmission {
        norm: 0.0,
        condition: f64::INFINITY,
    });
    Sample {
        iso_accel_zero: radii[0],
        iso_accel_max_speed: radii[1],
        norm_e_zero: zero.norm,
        cond_e_zero: zero.condition,
        norm_e_max_speed: tv.norm,
        cond_e_max_speed: tv.condition,
        local_cost: cost_and_weight[0],
        weight: cost_and_weight[1],
        iso_force,
        saturated_zero,
        saturated_max_speed,
    }
}

/// The saturated joints as bit masks, at zero speed and at speed (all of them where Ev does
/// not exist).
pub(crate) fn saturation_masks(
    zero: &AvailableTorque,
    max_speed: Option<&AvailableTorque>,
    n: usize,
) -> [u16; 2] {
    [mask(zero), max_speed.map_or((1u16 << n) - 1, mask)]
}

impl<P> From<&Analysis<P>> for Sample {
    fn from(a: &Analysis<P>) -> Self {
        sample_of(
            [a.iso_accel_zero.radius, a.iso_accel_max_speed.radius],
            a.transmission_zero,
            a.transmission_max_speed,
            [a.local_cost, a.weight],
            a.iso_force,
            saturation_masks(&a.gamma_zero, a.gamma_max_speed.as_ref(), a.q.len()),
        )
    }
}
