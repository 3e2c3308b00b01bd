//! Joint-space dynamics, eq. 2: A(q) q̈ + b(q, q̇) + g(q) = Γ, for any n.
//!
//! A(q) comes from the composite-rigid-body recursion and b, g from the recursive
//! Newton–Euler algorithm, both specialised to the plane. Units: A in kg·m², b and g in N·m.

use nalgebra::{DMatrix, DVector};

use crate::dynamics::kinematics::PlanarPose;
use crate::model::planar::{Arm, MAX_JOINTS};

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// The centre of mass of each link in the base frame (m).
#[must_use]
pub fn centres_of_mass(arm: &Arm, chain: &PlanarPose) -> Vec<[f64; 2]> {
    arm.links()
        .iter()
        .enumerate()
        .map(|(i, link)| {
            let (s, c) = chain.sin_cos[i];
            let p = chain.points_in_base[i];
            [
                p[0] + c * link.com[0] - s * link.com[1],
                p[1] + s * link.com[0] + c * link.com[1],
            ]
        })
        .collect()
}

/// The joint-space kinetic-energy matrix A(q) (n × n, kg·m²), eq. 2.
///
/// A_ij = Σ_{k ≥ max(i,j)} [m_k (c_k − p_i)·(c_k − p_j) + I_k], accumulated from the tip
/// as the composite body's mass, first and second moments.
#[must_use]
pub fn mass_matrix(arm: &Arm, chain: &PlanarPose) -> DMatrix<f64> {
    let n = arm.dof();
    let com = centres_of_mass(arm, chain);
    let mut a = DMatrix::zeros(n, n);
    let (mut s0, mut s1, mut s2) = (0.0, [0.0, 0.0], 0.0);
    for k in (0..n).rev() {
        let link = &arm.links()[k];
        let c = com[k];
        s0 += link.mass;
        s1 = [s1[0] + link.mass * c[0], s1[1] + link.mass * c[1]];
        s2 += link.mass * (c[0] * c[0] + c[1] * c[1]) + link.inertia;
        let pk = chain.points_in_base[k];
        for i in 0..=k {
            let pi = chain.points_in_base[i];
            let sum = [pi[0] + pk[0], pi[1] + pk[1]];
            let v = s2 - (sum[0] * s1[0] + sum[1] * s1[1]) + (pi[0] * pk[0] + pi[1] * pk[1]) * s0;
            a[(i, k)] = v;
            a[(k, i)] = v;
        }
        a[(k, k)] += link.armature;
    }
    a
}

/// Inverse dynamics by the recursive Newton–Euler algorithm: the joint torques (N·m)
/// that produce `qdd` (rad/s²) at `qd` (rad/s) under gravity `gravity` (m/s², along −y).
#[must_use]
pub fn inverse_dynamics(
    arm: &Arm,
    chain: &PlanarPose,
    qd: &[f64],
    qdd: &[f64],
    gravity: f64,
) -> DVector<f64> {
    let n = arm.dof();
    let links = arm.links();
    // Forward pass: accelerations; gravity enters as an upward base acceleration.
    let mut acc = [0.0, gravity];
    let (mut omega, mut alpha) = (0.0, 0.0);
    // Fixed-size scratch (n ≤ MAX_JOINTS): this runs several times per configuration.
    let mut com_force = [[0.0; 2]; MAX_JOINTS];
    let mut com_arm = [[0.0; 2]; MAX_JOINTS];
    let mut link_vec = [[0.0; 2]; MAX_JOINTS];
    let mut alphas = [0.0; MAX_JOINTS];
    for i in 0..n {
        omega += qd.get(i).copied().unwrap_or(0.0);
        alpha += qdd.get(i).copied().unwrap_or(0.0);
        let (s, c) = chain.sin_cos[i];
        let link = &links[i];
        let r = [
            c * link.com[0] - s * link.com[1],
            s * link.com[0] + c * link.com[1],
        ];
        let u = [link.length * c, link.length * s];
        let w2 = omega * omega;
        let ac = [
            acc[0] - alpha * r[1] - w2 * r[0],
            acc[1] + alpha * r[0] - w2 * r[1],
        ];
        com_force[i] = [link.mass * ac[0], link.mass * ac[1]];
        com_arm[i] = r;
        link_vec[i] = u;
        alphas[i] = alpha;
        acc = [
            acc[0] - alpha * u[1] - w2 * u[0],
            acc[1] + alpha * u[0] - w2 * u[1],
        ];
    }
    // Backward pass: forces and moments about each joint.
    let mut tau = DVector::zeros(n);
    let mut f_next = [0.0, 0.0];
    let mut moment_next = 0.0;
    for i in (0..n).rev() {
        let link = &links[i];
        let f = [com_force[i][0] + f_next[0], com_force[i][1] + f_next[1]];
        let moment = link.inertia * alphas[i]
            + cross(com_arm[i], com_force[i])
            + cross(link_vec[i], f_next)
            + moment_next;
        // The rotor's reflected inertia acts on this joint alone (its armature).
        tau[i] = moment + link.armature * qdd.get(i).copied().unwrap_or(0.0);
        f_next = f;
        moment_next = moment;
    }
    tau
}

/// The gravity torques g(q) (N·m), eq. 2: the torques that hold the arm still.
#[must_use]
pub fn gravity_torque(arm: &Arm, chain: &PlanarPose) -> DVector<f64> {
    inverse_dynamics(arm, chain, &[], &[], arm.gravity())
}

/// The Coriolis and centrifugal torques b(q, q̇) (N·m), eq. 2.
#[must_use]
pub fn coriolis_torque(arm: &Arm, chain: &PlanarPose, qd: &[f64]) -> DVector<f64> {
    inverse_dynamics(arm, chain, qd, &[], 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::kinematics::forward;
    use crate::model::planar::{preset, Arm};

    fn arm(name: &str) -> Arm {
        Arm::try_new(&preset(name).unwrap()).unwrap()
    }

    #[test]
    fn mass_matrix_and_gravity_match_reference() {
        let a = arm("khatib-burdick-1986-initial");
        let chain = forward(&a, &[0.3, 1.2]);
        let m = mass_matrix(&a, &chain);
        let want = [
            [6.8765996668821, 1.68804983344105],
            [1.68804983344105, 1.25775],
        ];
        for r in 0..2 {
            for c in 0..2 {
                assert!(
                    (m[(r, c)] - want[r][c]).abs() < 1e-13,
                    "A[{r},{c}] = {}",
                    m[(r, c)]
                );
            }
        }
        let g = gravity_torque(&a, &chain);
        assert!((g[0] - 75.45141467414267).abs() < 1e-12);
        assert!((g[1] - 1.6480883773553932).abs() < 1e-13);
    }

    #[test]
    fn mass_matrix_columns_equal_inverse_dynamics_of_unit_accelerations() {
        let a = arm("planar-3r-orientation");
        let chain = forward(&a, &[0.2, 1.1, -0.6]);
        let m = mass_matrix(&a, &chain);
        for j in 0..3 {
            let mut e = [0.0; 3];
            e[j] = 1.0;
            let col = inverse_dynamics(&a, &chain, &[], &e, 0.0);
            for i in 0..3 {
                assert!((m[(i, j)] - col[i]).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn gravity_is_the_gradient_of_potential_energy() {
        let a = arm("planar-3r-orientation");
        let q = [0.2, 1.1, -0.6];
        let potential = |q: &[f64]| {
            let chain = forward(&a, q);
            centres_of_mass(&a, &chain)
                .iter()
                .zip(a.links())
                .map(|(c, l)| l.mass * a.gravity() * c[1])
                .sum::<f64>()
        };
        let g = gravity_torque(&a, &forward(&a, &q));
        let h = 1e-6;
        for i in 0..3 {
            let (mut qp, mut qm) = (q, q);
            qp[i] += h;
            qm[i] -= h;
            let fd = (potential(&qp) - potential(&qm)) / (2.0 * h);
            assert!((g[i] - fd).abs() < 1e-6, "g[{i}] {} vs {fd}", g[i]);
        }
    }

    #[test]
    fn coriolis_matches_christoffel_symbols_of_finite_difference_mass_matrix() {
        let a = arm("planar-3r-orientation");
        let q = [0.2, 1.1, -0.6];
        let qd = [1.3, -2.0, 0.7];
        let n = 3;
        let h = 1e-6;
        // dA[k] = ∂A/∂q_k by central differences.
        let d_a: Vec<DMatrix<f64>> = (0..n)
            .map(|k| {
                let (mut qp, mut qm) = (q, q);
                qp[k] += h;
                qm[k] -= h;
                (mass_matrix(&a, &forward(&a, &qp)) - mass_matrix(&a, &forward(&a, &qm)))
                    / (2.0 * h)
            })
            .collect();
        let b = coriolis_torque(&a, &forward(&a, &q), &qd);
        for i in 0..n {
            let mut bi = 0.0;
            for j in 0..n {
                for k in 0..n {
                    let gamma = 0.5 * (d_a[k][(i, j)] + d_a[j][(i, k)] - d_a[i][(j, k)]);
                    bi += gamma * qd[j] * qd[k];
                }
            }
            assert!((b[i] - bi).abs() < 1e-7, "b[{i}] {} vs {bi}", b[i]);
        }
    }
}
