//! Everything the paper computes at one configuration of a [`SerialChain`], for any task of
//! m ≤ 6 of the tool's coordinates: the general path of [`crate::analysis`] in 3-D.

use nalgebra::{DMatrix, DVector};

use crate::analysis::operational::{CoriolisCentrifugal, OperationalModel};
use crate::analysis::polytope::zonotope_faces_3d;
use crate::analysis::transmission::gram_extreme_singular_values;
use crate::analysis::{complete, Analysis, Dynamics, Task};
use crate::dynamics::chain::{
    gravity_torque, jacobian, mass_matrix, velocity_products, Kinematics, VelocityProducts,
};
use crate::error::DesignError;
use crate::model::chain::SerialChain;
use crate::model::planar::limits;

/// The diagonal of W (eq. 20) for the chain's task: 1 on linear, w on angular coordinates.
#[must_use]
pub fn task_weights(chain: &SerialChain) -> DVector<f64> {
    DVector::from_iterator(
        chain.task_dim(),
        chain.coordinates().iter().map(|c| {
            if c.is_angular() {
                chain.angular_weight()
            } else {
                1.0
            }
        }),
    )
}

/// The task's rows of a 6-row matrix.
fn task_rows(chain: &SerialChain, full: &DMatrix<f64>) -> DMatrix<f64> {
    let cs = chain.coordinates();
    DMatrix::from_fn(cs.len(), full.ncols(), |r, c| full[(cs[r].row(), c)])
}

fn overflow(quantity: &str) -> DesignError {
    DesignError::Overflow {
        field: "joints".into(),
        quantity: quantity.to_owned(),
    }
}

/// J, A, A⁻¹, E, Λ and ι(WJ) at `k`.
///
/// # Errors
/// [`crate::analysis::operational::mass_matrix_singular`] past
/// [`crate::analysis::operational::MASS_CONDITION_LIMIT`]; [`DesignError::Overflow`].
pub fn chain_operational_model(
    chain: &SerialChain,
    k: &Kinematics,
    jacobian_full: &DMatrix<f64>,
) -> Result<OperationalModel, DesignError> {
    let j = task_rows(chain, jacobian_full);
    let a = mass_matrix(chain, k);
    OperationalModel::of(j, a, "joints", |j| {
        let w = task_weights(chain);
        let wj = DMatrix::from_fn(j.nrows(), j.ncols(), |r, c| w[r] * j[(r, c)]);
        let (max, min) = gram_extreme_singular_values(&wj)
            .ok_or_else(|| overflow("the singular values of the weighted Jacobian WJ"))?;
        // A task with more coordinates than joints is singular everywhere.
        Ok(if max > 0.0 && j.nrows() <= j.ncols() {
            min / max
        } else {
            0.0
        })
    })
}

/// B̃ and C̃ of b̃ = b − JᵀΛh (eq. 11) from the velocity products: each column of b's
/// coefficients minus JᵀΛ times the same column of h's (the task's rows).
#[must_use]
pub fn chain_coriolis_centrifugal(
    chain: &SerialChain,
    model: &OperationalModel,
    vp: &VelocityProducts,
) -> Option<CoriolisCentrifugal> {
    let jt_lambda = model.jacobian.tr_mul(model.lambda.as_ref()?);
    // β − JᵀΛ η in place: one product into each copy of β.
    let mut coriolis = vp.b_products.clone();
    coriolis.gemm(-1.0, &jt_lambda, &task_rows(chain, &vp.h_products), 1.0);
    let mut centrifugal = vp.b_squares.clone();
    centrifugal.gemm(-1.0, &jt_lambda, &task_rows(chain, &vp.h_squares), 1.0);
    Some(CoriolisCentrifugal {
        coriolis,
        centrifugal,
    })
}

/// Analyses one configuration `q` of `chain`; `qd` (may be empty for zero) only enters
/// `jdot_qdot`. The max-speed quantities use the actuators' maximum speeds.
///
/// # Errors
/// [`DesignError::Length`], [`DesignError::NotFinite`] or [`DesignError::OutOfRange`] for a
/// bad `q` or `qd`; the errors of [`chain_operational_model`]; [`DesignError::Overflow`].
pub fn analyze_chain(
    chain: &SerialChain,
    q: &[f64],
    qd: &[f64],
) -> Result<Analysis<Kinematics>, DesignError> {
    chain.check_joint_vector("q", q, limits::ANGLE)?;
    let n = chain.dof();
    let qd: Vec<f64> = if qd.is_empty() {
        vec![0.0; n]
    } else {
        chain.check_joint_vector("qd", qd, limits::VELOCITY)?;
        qd.to_vec()
    };
    let k = Kinematics::of(chain, q);
    let jacobian_full = jacobian(&k);
    let model = chain_operational_model(chain, &k, &jacobian_full)?;
    let g = gravity_torque(chain, &k);
    let vp = velocity_products(&k);
    // J̇q̇ of the task's rows from the velocity products: Σ η_jk q̇_j q̇_k.
    let mut h = DVector::zeros(chain.task_dim());
    for (r, c) in chain.coordinates().iter().enumerate() {
        let row = c.row();
        let mut sum = 0.0;
        for (col, (i, j)) in crate::analysis::operational::velocity_pairs(n).enumerate() {
            sum += vp.h_products[(row, col)] * qd[i] * qd[j];
        }
        for (i, v) in qd.iter().enumerate() {
            sum += vp.h_squares[(row, i)] * v * v;
        }
        h[r] = sum;
    }
    let dynamics = Dynamics {
        coriolis_centrifugal: chain_coriolis_centrifugal(chain, &model, &vp),
        model,
        gravity_torque: g,
        jdot_qdot: h,
    };
    let drives = chain.joints().iter();
    let task = Task {
        weights: task_weights(chain),
        drives: drives
            .map(|j| (j.limits_zero, j.limits_max_speed, j.max_speed))
            .collect(),
        workspace: chain.workspace(),
        field: "joints",
    };
    complete(q, qd, k, dynamics, task)
}

/// The acceleration sets of one configuration as 3-D polytopes for drawing: faces (polygons
/// counter-clockwise from outside, m/s² in the root frame) of D_a0, D_av and the
/// gravity-biased set. For a task with all three of x, y, z and more (the pose task) these
/// are the translational parts: the projections of the m-dimensional zonotopes onto x, y, z,
/// which are the zonotopes of the generators' x, y, z rows and contain the projection of the
/// inscribed m-ball, a 3-ball of the same radius.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DrawnPolytopes {
    /// D_a0.
    pub zero: Vec<Vec<[f64; 3]>>,
    /// D_av (empty at a singular configuration).
    pub max_speed: Vec<Vec<[f64; 3]>>,
    /// W E·([Γ̲0 − g, Γ̄0 − g]), the set of accelerations at rest under gravity.
    pub gravity_biased: Vec<Vec<[f64; 3]>>,
    /// The task has coordinates beyond x, y, z: these are projections.
    pub projected: bool,
}

/// [`DrawnPolytopes`] of `a`; empty (with `projected` false) unless the task has x, y and z.
#[must_use]
pub fn drawn_polytopes(chain: &SerialChain, a: &Analysis<Kinematics>) -> DrawnPolytopes {
    use crate::model::chain::Coordinate;
    let coordinates = chain.coordinates();
    let row_of = |c: Coordinate| coordinates.iter().position(|&x| x == c);
    let (Some(x), Some(y), Some(z)) = (
        row_of(Coordinate::X),
        row_of(Coordinate::Y),
        row_of(Coordinate::Z),
    ) else {
        return DrawnPolytopes::default();
    };
    let rows = [x, y, z];
    let translational = |m: &DMatrix<f64>| DMatrix::from_fn(3, m.ncols(), |r, c| m[(rows[r], c)]);
    // Linear rows carry weight 1: W is the identity on them.
    let (gens, centre) = a.gravity_biased_zonotope(&translational(&a.model.e));
    DrawnPolytopes {
        zero: zonotope_faces_3d(&translational(&a.e_zero)),
        max_speed: a
            .e_max_speed
            .as_ref()
            .map(|m| zonotope_faces_3d(&translational(m)))
            .unwrap_or_default(),
        gravity_biased: zonotope_faces_3d(&gens)
            .into_iter()
            .map(|f| {
                f.into_iter()
                    .map(|p| [p[0] + centre[0], p[1] + centre[1], p[2] + centre[2]])
                    .collect()
            })
            .collect(),
        projected: coordinates.len() > 3,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{chain_preset, ToolTask};

    /// The distance of a face's plane from the origin along its outward normal (Newell's),
    /// and the face's area.
    fn plane_distance(face: &[[f64; 3]]) -> (f64, f64) {
        let v = |p: [f64; 3]| glam::DVec3::from_array(p);
        let mut n = glam::DVec3::ZERO;
        for (i, p) in face.iter().enumerate() {
            n += v(*p).cross(v(face[(i + 1) % face.len()]));
        }
        let centroid = face.iter().map(|p| v(*p)).sum::<glam::DVec3>() / face.len() as f64;
        (n.normalize().dot(centroid), 0.5 * n.length())
    }

    #[test]
    fn drawn_polytopes_hold_the_inscribed_ball_and_the_position_task_draws_d_a0_itself() {
        for name in crate::model::CHAIN_PRESET_NAMES {
            for task in [ToolTask::position(), ToolTask::pose()] {
                let mut d = chain_preset(name).unwrap();
                d.task = task.clone();
                let chain = SerialChain::try_new(&d).unwrap();
                let q = crate::model::presets::chain_preset_home(name).unwrap();
                let a = analyze_chain(&chain, &q, &[]).unwrap();
                let drawn = drawn_polytopes(&chain, &a);
                assert_eq!(drawn.projected, task.coordinates.len() > 3);
                assert!(!drawn.zero.is_empty() && !drawn.max_speed.is_empty());
                let r0 = a.iso_accel_zero.radius;
                for f in drawn
                    .zero
                    .iter()
                    .chain(&drawn.max_speed)
                    .chain(&drawn.gravity_biased)
                {
                    assert!(f.len() >= 3, "{name}: a face of {} corners", f.len());
                }
                // Faces are counter-clockwise from outside: each plane is at least r0 out.
                let nearest = drawn
                    .zero
                    .iter()
                    .map(|f| plane_distance(f))
                    // A sliver's normal is rounding (the PUMA's wrist generator is 10⁻⁶ of
                    // the others): only faces of some area have a plane to test.
                    .filter(|(_, area)| *area > 1e-9 * r0 * r0)
                    .map(|(d, _)| d)
                    .fold(f64::INFINITY, f64::min);
                assert!(nearest >= r0 * (1.0 - 1e-9), "{name}: {nearest} < {r0}");
                if !drawn.projected {
                    assert_eq!(drawn.zero, a.polytope_zero_faces());
                    assert!(
                        (nearest - r0).abs() <= 1e-9 * r0,
                        "{name}: {nearest} vs {r0}"
                    );
                }
                let rv = a.iso_accel_max_speed.radius;
                let nearest_v = drawn
                    .max_speed
                    .iter()
                    .map(|f| plane_distance(f))
                    // A sliver's normal is rounding (the PUMA's wrist generator is 10⁻⁶ of
                    // the others): only faces of some area have a plane to test.
                    .filter(|(_, area)| *area > 1e-9 * r0 * r0)
                    .map(|(d, _)| d)
                    .fold(f64::INFINITY, f64::min);
                assert!(nearest_v >= rv * (1.0 - 1e-9), "{name}: {nearest_v} < {rv}");
                if !drawn.projected {
                    // The gravity-biased set's vertices are its faces' corners.
                    let corners: Vec<[f64; 3]> =
                        drawn.gravity_biased.iter().flatten().copied().collect();
                    for v in a.polytope_gravity_biased() {
                        assert!(corners
                            .iter()
                            .any(|c| (0..3)
                                .all(|i| (c[i] - v[i]).abs() <= 1e-9 * (1.0 + v[i].abs()))));
                    }
                }
            }
        }
    }
}
