//! The operational-space model: Λ (eq. 3), E = J A⁻¹ (eq. 14), b̃ (eq. 9) and its
//! quadratic-form matrices B̃ and C̃ (eq. 11).
//!
//! With ẍ = J q̈ + h and q̈ = A⁻¹(Γ − b − g), the identity E Jᵀ Λ = I gives
//! ẍ = E (Γ − b̃ − g) with b̃ = b − JᵀΛh, for n = m and for redundant arms (n > m) alike.

use nalgebra::{DMatrix, DVector};

use crate::dynamics::kinematics::{jacobian, jdot_qdot, PlanarPose};
use crate::dynamics::planar::{coriolis_torque, mass_matrix};
use crate::error::DesignError;
use crate::model::planar::Arm;

/// Kinematic isotropy σ_min/σ_max of WJ below which a configuration is treated as singular
/// (Λ, b̃, B̃ and C̃ do not exist there).
pub const SINGULAR_ISOTROPY: f64 = 1e-9;

/// Largest tr(A)·tr(A⁻¹) accepted (dimensionless). The product bounds the condition number
/// κ(A) from above (and n²·κ(A) bounds it), and the general path builds A to an absolute
/// accuracy of about 1e-16·‖A‖, so A⁻¹ and E = J A⁻¹ keep 6 of their 16 digits at
/// the limit. Beyond it a configuration is refused as numerically singular. The closed
/// form of the two-link arm tests the same product, (A₁₁ + A₂₂)²/det A, so that both
/// paths refuse the same configurations.
pub const MASS_CONDITION_LIMIT: f64 = 1e9;

/// The error for an A(q) that fails [`MASS_CONDITION_LIMIT`] (both paths give this one),
/// naming `field`: a planar design's `links`, a chain's `joints`.
#[must_use]
pub fn mass_matrix_singular(field: &str) -> DesignError {
    DesignError::Unsupported {
        field: field.into(),
        reason: format!(
            "the joint-space mass matrix A(q) is numerically singular at this configuration \
             (tr(A)·tr(A⁻¹) above {MASS_CONDITION_LIMIT:e}): a link's inertia about its \
             joint is tiny next to the links it carries"
        ),
    }
}

/// The configuration-dependent operational-space quantities at one q.
#[derive(Debug, Clone, PartialEq)]
pub struct OperationalModel {
    /// J (m × n, unweighted).
    pub jacobian: DMatrix<f64>,
    /// A(q) (n × n, kg·m²).
    pub mass_matrix: DMatrix<f64>,
    /// A⁻¹ (n × n, 1/(kg·m²)).
    pub mass_matrix_inverse: DMatrix<f64>,
    /// E = J A⁻¹ (m × n; m/s² per N·m, and rad/s² per N·m for φ), eq. 14.
    pub e: DMatrix<f64>,
    /// Λ = (J A⁻¹ Jᵀ)⁻¹ (m × m, kg), eq. 3; `None` at a singular configuration.
    pub lambda: Option<DMatrix<f64>>,
    /// σ_min/σ_max of WJ (dimensionless): 0 at a singularity, 1 when isotropic.
    pub kinematic_isotropy: f64,
}

/// B̃ and C̃ of eq. 11: b̃(q, q̇) = B̃ [q̇q̇] + C̃ [q̇²].
#[derive(Debug, Clone, PartialEq)]
pub struct CoriolisCentrifugal {
    /// B̃ (n × n(n−1)/2, kg·m²): columns in the paper's order q̇1q̇2, q̇1q̇3, …, q̇(n−1)q̇n.
    pub coriolis: DMatrix<f64>,
    /// C̃ (n × n, kg·m²): column i multiplies q̇i².
    pub centrifugal: DMatrix<f64>,
}

/// The joint pairs (i, j), i < j, in the paper's [q̇q̇] order.
pub fn velocity_pairs(n: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..n).flat_map(move |i| (i + 1..n).map(move |j| (i, j)))
}

/// The weighting W of eq. 20 as a diagonal: 1 for x and y, w for φ.
#[must_use]
pub fn weights(arm: &Arm) -> DVector<f64> {
    let mut w = DVector::from_element(arm.task_dim(), 1.0);
    if arm.has_orientation() {
        w[2] = arm.angular_weight();
    }
    w
}

/// σ_min/σ_max of a matrix with at most 3 rows.
fn isotropy(m: &DMatrix<f64>) -> Result<f64, DesignError> {
    let (max, min) =
        crate::analysis::transmission::extreme_singular_values(m).ok_or_else(|| {
            DesignError::Overflow {
                field: "links".into(),
                quantity: "the singular values of the weighted Jacobian WJ".to_owned(),
            }
        })?;
    Ok(if max > 0.0 { min / max } else { 0.0 })
}

/// A⁻¹ and E = J A⁻¹ with the checks the planar and spatial models share: A positive
/// definite and within [`MASS_CONDITION_LIMIT`] ([`mass_matrix_singular`] otherwise), E finite
/// ([`DesignError::Overflow`] naming `field`, the design's links or joints).
fn inverse_and_e(
    a: &DMatrix<f64>,
    j: &DMatrix<f64>,
    field: &str,
) -> Result<(DMatrix<f64>, DMatrix<f64>), DesignError> {
    let a_inv = a
        .clone()
        .cholesky()
        .ok_or_else(|| mass_matrix_singular(field))?
        .inverse();
    if !crate::error::at_most(a.trace() * a_inv.trace(), MASS_CONDITION_LIMIT) {
        return Err(mass_matrix_singular(field));
    }
    let e = j * &a_inv;
    if !e.iter().all(|v| v.is_finite()) {
        return Err(DesignError::Overflow {
            field: field.into(),
            quantity: "E = J A⁻¹".to_owned(),
        });
    }
    Ok((a_inv, e))
}

impl OperationalModel {
    /// The model of J and A: A⁻¹ and E (an overflow names `field`), ι(WJ) as `isotropy`
    /// gives it of J, and Λ where ι is above [`SINGULAR_ISOTROPY`].
    pub(crate) fn of(
        j: DMatrix<f64>,
        a: DMatrix<f64>,
        field: &str,
        isotropy: impl FnOnce(&DMatrix<f64>) -> Result<f64, DesignError>,
    ) -> Result<Self, DesignError> {
        let (a_inv, e) = inverse_and_e(&a, &j, field)?;
        let kinematic_isotropy = isotropy(&j)?;
        let lambda = lambda_of(&e, &j, kinematic_isotropy);
        Ok(Self {
            jacobian: j,
            mass_matrix: a,
            mass_matrix_inverse: a_inv,
            e,
            lambda,
            kinematic_isotropy,
        })
    }
}

/// Λ = (E Jᵀ)⁻¹ (eq. 3) where the kinematic isotropy is above [`SINGULAR_ISOTROPY`].
fn lambda_of(e: &DMatrix<f64>, j: &DMatrix<f64>, kinematic_isotropy: f64) -> Option<DMatrix<f64>> {
    (kinematic_isotropy > SINGULAR_ISOTROPY)
        .then(|| (e * j.transpose()).cholesky().map(|c| c.inverse()))
        .flatten()
}

/// Builds the operational model at the configuration `chain`.
///
/// # Errors
/// [`mass_matrix_singular`] if A(q) fails [`MASS_CONDITION_LIMIT`] (a validated design has a
/// positive-definite A, so this only happens with extreme numbers);
/// [`DesignError::Overflow`] if a result is not finite.
pub fn operational_model(arm: &Arm, chain: &PlanarPose) -> Result<OperationalModel, DesignError> {
    let j = jacobian(arm, chain);
    let a = mass_matrix(arm, chain);
    OperationalModel::of(j, a, "links", |j| {
        if arm.has_orientation() {
            let w = weights(arm);
            isotropy(&DMatrix::from_fn(j.nrows(), j.ncols(), |r, c| {
                w[r] * j[(r, c)]
            }))
        } else {
            isotropy(j)
        }
    })
}

/// b̃(q, q̇) = b − JᵀΛh (N·m), eq. 9; `None` where Λ does not exist.
#[must_use]
pub fn b_tilde(
    arm: &Arm,
    chain: &PlanarPose,
    model: &OperationalModel,
    qd: &[f64],
) -> Option<DVector<f64>> {
    let lambda = model.lambda.as_ref()?;
    let b = coriolis_torque(arm, chain, qd);
    let h = jdot_qdot(arm, chain, qd);
    Some(b - model.jacobian.tr_mul(&(lambda * h)))
}

/// B̃ and C̃ (eq. 11), extracted exactly from the quadratic form b̃: C̃'s column i is
/// b̃(e_i) and B̃'s column for (i, j) is b̃(e_i + e_j) − b̃(e_i) − b̃(e_j).
/// `None` where Λ does not exist.
#[must_use]
pub fn coriolis_centrifugal(
    arm: &Arm,
    chain: &PlanarPose,
    model: &OperationalModel,
) -> Option<CoriolisCentrifugal> {
    let n = arm.dof();
    // JᵀΛ once; then b̃(q̇) = b(q̇) − JᵀΛ h(q̇) for each unit velocity (as `b_tilde`).
    let jt_lambda = model.jacobian.tr_mul(model.lambda.as_ref()?);
    let b_tilde_at =
        |qd: &[f64]| coriolis_torque(arm, chain, qd) - &jt_lambda * jdot_qdot(arm, chain, qd);
    let mut unit = vec![0.0; n];
    let mut centrifugal = DMatrix::zeros(n, n);
    for i in 0..n {
        unit[i] = 1.0;
        centrifugal.set_column(i, &b_tilde_at(&unit));
        unit[i] = 0.0;
    }
    let mut coriolis = DMatrix::zeros(n, n * n.saturating_sub(1) / 2);
    for (col, (i, j)) in velocity_pairs(n).enumerate() {
        unit[i] = 1.0;
        unit[j] = 1.0;
        let both = b_tilde_at(&unit);
        unit[i] = 0.0;
        unit[j] = 0.0;
        coriolis.set_column(col, &(both - centrifugal.column(i) - centrifugal.column(j)));
    }
    Some(CoriolisCentrifugal {
        coriolis,
        centrifugal,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::kinematics::forward;
    use crate::model::planar::preset;

    fn arm(name: &str) -> Arm {
        Arm::try_new(&preset(name).unwrap()).unwrap()
    }

    #[test]
    fn lambda_and_e_match_reference() {
        let a = arm("khatib-burdick-1986-initial");
        let model = operational_model(&a, &forward(&a, &[0.3, 1.2])).unwrap();
        let lambda = model.lambda.unwrap();
        let want = [
            [5.127494446410576, 1.251461652412931],
            [1.251461652412931, 21.13784765160999],
        ];
        for r in 0..2 {
            for c in 0..2 {
                assert!((lambda[(r, c)] - want[r][c]).abs() < 1e-11);
            }
        }
        // A = Jᵀ Λ J, eq. 3.
        let back = model.jacobian.transpose() * lambda * &model.jacobian;
        assert!((back - &model.mass_matrix).abs().max() < 1e-12);
    }

    #[test]
    fn coriolis_centrifugal_match_reference() {
        let a = arm("khatib-burdick-1986-initial");
        let chain = forward(&a, &[0.3, 1.2]);
        let model = operational_model(&a, &chain).unwrap();
        let cc = coriolis_centrifugal(&a, &chain, &model).unwrap();
        assert!((cc.coriolis[(0, 0)] - 7.607608781919007).abs() < 1e-10);
        assert!((cc.coriolis[(1, 0)] - -0.054623529496233045).abs() < 1e-10);
        let c = [
            [5.116666662746899, 3.8038043909595007],
            [-0.10268414028223627, -0.027311764748116373],
        ];
        for r in 0..2 {
            for k in 0..2 {
                assert!(
                    (cc.centrifugal[(r, k)] - c[r][k]).abs() < 1e-10,
                    "C[{r},{k}]"
                );
            }
        }
    }

    #[test]
    fn quadratic_form_reconstructs_b_tilde_for_redundant_arm() {
        // A 3R arm with an (x, y) task is redundant: n = 3 > m = 2.
        let mut d = preset("planar-3r-orientation").unwrap();
        d.task.orientation = false;
        let a = Arm::try_new(&d).unwrap();
        let chain = forward(&a, &[0.2, 1.1, -0.6]);
        let model = operational_model(&a, &chain).unwrap();
        let cc = coriolis_centrifugal(&a, &chain, &model).unwrap();
        for qd in [[1.0, -2.0, 0.5], [0.3, 0.7, -1.9]] {
            let direct = b_tilde(&a, &chain, &model, &qd).unwrap();
            let pairs: Vec<f64> = velocity_pairs(3).map(|(i, j)| qd[i] * qd[j]).collect();
            let squares: Vec<f64> = qd.iter().map(|v| v * v).collect();
            let rebuilt = &cc.coriolis * DVector::from_vec(pairs)
                + &cc.centrifugal * DVector::from_vec(squares);
            assert!((direct - rebuilt).abs().max() < 1e-10);
        }
    }

    #[test]
    fn acceleration_identity_holds_for_redundant_arm() {
        // ẍ = J q̈ + h must equal E (Γ − b̃ − g) for any torque Γ.
        let mut d = preset("planar-3r-orientation").unwrap();
        d.task.orientation = false;
        let a = Arm::try_new(&d).unwrap();
        let chain = forward(&a, &[0.2, 1.1, -0.6]);
        let model = operational_model(&a, &chain).unwrap();
        let qd = [0.8, -1.2, 0.4];
        let tau = DVector::from_vec(vec![30.0, -12.0, 5.0]);
        let g = crate::dynamics::planar::gravity_torque(&a, &chain);
        let b = coriolis_torque(&a, &chain, &qd);
        let qdd = &model.mass_matrix_inverse * (&tau - &b - &g);
        let xdd = &model.jacobian * qdd + jdot_qdot(&a, &chain, &qd);
        let bt = b_tilde(&a, &chain, &model, &qd).unwrap();
        let via_e = &model.e * (tau - bt - g);
        assert!((xdd - via_e).abs().max() < 1e-10);
    }

    #[test]
    fn singular_configuration_has_no_lambda() {
        let a = arm("khatib-burdick-1986-initial");
        let chain = forward(&a, &[0.3, 0.0]);
        let model = operational_model(&a, &chain).unwrap();
        assert!(model.lambda.is_none());
        assert!(coriolis_centrifugal(&a, &chain, &model).is_none());
    }
}
