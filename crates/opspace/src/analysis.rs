//! Everything the paper computes at one configuration, on the general path (any n, m).

use nalgebra::{DMatrix, DVector};

use crate::available_torque::{gamma_max_speed, gamma_zero, AvailableTorque};
use crate::design::Arm;
use crate::dynamics::gravity_torque;
use crate::error::DesignError;
use crate::figure::Sample;
use crate::kinematics::{forward, jdot_qdot, Chain};
use crate::operational::{
    coriolis_centrifugal, operational_model, weights, CoriolisCentrifugal, OperationalModel,
};
use crate::polytope::{inscribed_ball, zonotope_vertices_2d, zonotope_vertices_3d, InscribedBall};
use crate::transmission::{local_cost, Transmission};
use crate::weights::relaxation_weight;

/// The full analysis of one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// Joint angles q (rad).
    pub q: Vec<f64>,
    /// Joint velocities q̇ used for `jdot_qdot` (rad/s).
    pub qd: Vec<f64>,
    /// Joint and tool positions.
    pub chain: Chain,
    /// J, A, A⁻¹, E, Λ.
    pub model: OperationalModel,
    /// g(q) (N·m).
    pub gravity_torque: DVector<f64>,
    /// h = J̇q̇ at `qd` (m/s², rad/s² for φ).
    pub jdot_qdot: DVector<f64>,
    /// B̃ and C̃, `None` at a singular configuration.
    pub coriolis_centrifugal: Option<CoriolisCentrifugal>,
    /// γ0, eq. 17.
    pub gamma_zero: AvailableTorque,
    /// γv, eqs. 23 and 24; `None` at a singular configuration.
    pub gamma_max_speed: Option<AvailableTorque>,
    /// E0 = W E N0 (eq. 22).
    pub e_zero: DMatrix<f64>,
    /// Ev = W E Nv (eq. 26); `None` at a singular configuration.
    pub e_max_speed: Option<DMatrix<f64>>,
    /// r0 and its touching direction.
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
    /// [`crate::measures::iso_force`] gives it.
    pub iso_force: f64,
}

/// E N: the columns of `e` scaled by `gamma`, then the rows by W.
pub(crate) fn weighted_scaled(e: &DMatrix<f64>, w: &DVector<f64>, gamma: &[f64]) -> DMatrix<f64> {
    DMatrix::from_fn(e.nrows(), e.ncols(), |r, c| w[r] * e[(r, c)] * gamma[c])
}

/// Analyses one configuration `q` (rad); `qd` (rad/s, may be empty for zero) only enters
/// `jdot_qdot`. The max-speed quantities use the actuators' maximum operating speeds.
///
/// # Errors
/// [`DesignError::Length`] or [`DesignError::NotFinite`] for a bad `q` or `qd`; the errors of
/// [`operational_model`].
///
/// # Examples
/// ```
/// let arm = opspace::Arm::try_new(&opspace::preset("khatib-burdick-1986-initial").unwrap()).unwrap();
/// let a = opspace::analyze(&arm, &[0.3, 1.2], &[]).unwrap();
/// assert!((a.iso_accel_zero.radius - 40.87983827957162).abs() < 1e-9);
/// ```
pub fn analyze(arm: &Arm, q: &[f64], qd: &[f64]) -> Result<Analysis, DesignError> {
    arm.check_joint_vector("q", q, crate::design::limits::ANGLE)?;
    let qd: Vec<f64> = if qd.is_empty() {
        vec![0.0; arm.dof()]
    } else {
        arm.check_joint_vector("qd", qd, crate::design::limits::VELOCITY)?;
        qd.to_vec()
    };
    let chain = forward(arm, q);
    let model = operational_model(arm, &chain)?;
    let g = gravity_torque(arm, &chain);
    let h = jdot_qdot(arm, &chain, &qd);
    let cc = coriolis_centrifugal(arm, &chain, &model);
    let gamma0 = gamma_zero(arm, &g);
    let gammav = cc.as_ref().map(|cc| gamma_max_speed(arm, &g, cc));
    let w = weights(arm);
    let e_zero = weighted_scaled(&model.e, &w, &gamma0.gamma);
    let e_max_speed = gammav
        .as_ref()
        .map(|gv| weighted_scaled(&model.e, &w, &gv.gamma));
    let iso_accel_zero = inscribed_ball(&e_zero);
    let iso_accel_max_speed = e_max_speed.as_ref().map_or_else(
        || inscribed_ball(&DMatrix::zeros(arm.task_dim(), arm.dof())),
        inscribed_ball,
    );
    let overflow = |quantity: &str| DesignError::Overflow {
        field: "links".to_owned(),
        quantity: quantity.to_owned(),
    };
    let transmission_zero = Transmission::of(&e_zero).ok_or_else(|| overflow("E0 = W E N0"))?;
    let transmission_max_speed = match &e_max_speed {
        Some(ev) => Some(Transmission::of(ev).ok_or_else(|| overflow("Ev = W E Nv"))?),
        None => None,
    };
    let local_cost = local_cost(
        &arm.cost_weights(),
        &transmission_zero,
        transmission_max_speed.as_ref(),
    );
    let weight = relaxation_weight(arm, q, model.kinematic_isotropy);
    // The guard behind the design limits: nothing undefined leaves the analysis.
    let all_finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !all_finite(g.as_slice()) {
        return Err(overflow("the gravity torque g(q)"));
    }
    if !all_finite(h.as_slice()) {
        return Err(DesignError::Overflow {
            field: "qd".to_owned(),
            quantity: "J̇q̇".to_owned(),
        });
    }
    let cc_finite = cc
        .as_ref()
        .is_none_or(|c| all_finite(c.coriolis.as_slice()) && all_finite(c.centrifugal.as_slice()));
    if !cc_finite {
        return Err(overflow("B̃ and C̃"));
    }
    let limits: Vec<_> = arm.links().iter().map(|l| l.limits_zero).collect();
    let iso_force = crate::measures::iso_force(
        &crate::measures::column_lengths(&model.jacobian),
        g.as_slice(),
        &limits,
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
        chain,
        model,
        gravity_torque: g,
        jdot_qdot: h,
        coriolis_centrifugal: cc,
        gamma_zero: gamma0,
        gamma_max_speed: gammav,
        e_zero,
        e_max_speed,
        iso_accel_zero,
        iso_accel_max_speed,
        transmission_zero,
        transmission_max_speed,
        local_cost,
        weight,
        iso_force,
    })
}

impl Analysis {
    /// The ellipsoids and the force polytope of this configuration
    /// ([`crate::measures::Measures`]), with `arm`'s zero-speed limits.
    #[must_use]
    pub fn measures(&self, arm: &Arm) -> crate::measures::Measures {
        let limits: Vec<_> = arm.links().iter().map(|l| l.limits_zero).collect();
        crate::measures::Measures::of(
            &self.e_zero,
            self.e_max_speed.as_ref(),
            self.model.lambda.as_ref(),
            &self.model.jacobian,
            &self.gravity_torque,
            &limits,
        )
    }

    /// Vertices of D_a0 = E0·[−1, 1]ⁿ about the origin: counter-clockwise for m = 2,
    /// unordered for m = 3 (m/s²).
    #[must_use]
    pub fn polytope_zero(&self) -> Vec<Vec<f64>> {
        vertices(&self.e_zero)
    }

    /// Vertices of D_av = Ev·[−1, 1]ⁿ; empty at a singular configuration.
    #[must_use]
    pub fn polytope_max_speed(&self) -> Vec<Vec<f64>> {
        self.e_max_speed.as_ref().map(vertices).unwrap_or_default()
    }

    /// The true gravity-biased acceleration set of Fig. 3, W E·([Γ̲0 − g, Γ̄0 − g]), for
    /// m = 2 (counter-clockwise); for m = 3 its unordered vertices (m/s²).
    #[must_use]
    pub fn polytope_gravity_biased(&self, arm: &Arm) -> Vec<Vec<f64>> {
        let w = weights(arm);
        let half: Vec<f64> = arm
            .links()
            .iter()
            .map(|l| 0.5 * (l.limits_zero.max - l.limits_zero.min))
            .collect();
        let mid = DVector::from_iterator(
            arm.dof(),
            arm.links()
                .iter()
                .zip(self.gravity_torque.iter())
                .map(|(l, g)| 0.5 * (l.limits_zero.max + l.limits_zero.min) - g),
        );
        let gens = weighted_scaled(&self.model.e, &w, &half);
        let center = (&self.model.e * mid).component_mul(&w);
        if arm.task_dim() == 2 {
            zonotope_vertices_2d(&gens, [center[0], center[1]])
                .into_iter()
                .map(|p| p.to_vec())
                .collect()
        } else {
            zonotope_vertices_3d(&gens)
                .into_iter()
                .map(|p| vec![p[0] + center[0], p[1] + center[1], p[2] + center[2]])
                .collect()
        }
    }
}

fn vertices(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    if m.nrows() == 2 {
        zonotope_vertices_2d(m, [0.0, 0.0])
            .into_iter()
            .map(|p| p.to_vec())
            .collect()
    } else {
        zonotope_vertices_3d(m)
            .into_iter()
            .map(|p| p.to_vec())
            .collect()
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

impl From<&Analysis> for Sample {
    fn from(a: &Analysis) -> Self {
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
