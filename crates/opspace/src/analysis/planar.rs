//! The one analysis of a planar arm: its chain in the plane
//! ([`crate::model::planar_chain::chain_of`]) analysed as every chain is, held to the planar
//! closed forms by the tests below.

use crate::analysis::chain::analyze_chain;
use crate::analysis::Analysis;
use crate::dynamics::chain::Kinematics;
use crate::error::DesignError;
use crate::model::planar_chain::chain_of;
use crate::Arm;

/// Analyses one configuration `q` (rad) of a planar arm: its chain in the plane and the
/// one analysis of every arm ([`analyze_chain`]); `qd` (rad/s, may be empty for zero) only
/// enters `jdot_qdot`. A caller with many configurations builds the chain once
/// ([`chain_of`]).
///
/// # Errors
/// [`DesignError::Length`] or [`DesignError::NotFinite`] for a bad `q` or `qd`; the errors of
/// [`analyze_chain`].
///
/// # Examples
/// ```
/// let arm = opspace::Arm::try_new(&opspace::preset("khatib-burdick-1986-initial").unwrap()).unwrap();
/// let a = opspace::analyze(&arm, &[0.3, 1.2], &[]).unwrap();
/// assert!((a.iso_accel_zero.radius - 40.87983827957162).abs() < 1e-9);
/// ```
pub fn analyze(arm: &Arm, q: &[f64], qd: &[f64]) -> Result<Analysis<Kinematics>, DesignError> {
    analyze_chain(&chain_of(arm)?, q, qd).map_err(crate::model::planar_chain::as_links)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::analyze_closed_form as analyze;
    use crate::{preset, PRESET_NAMES};
    use nalgebra::DMatrix;

    fn close_matrix(a: &DMatrix<f64>, b: &DMatrix<f64>, what: &str) {
        close_matrix_within(a, b, 1e-12, what);
    }

    fn close_matrix_within(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64, what: &str) {
        assert_eq!(a.shape(), b.shape(), "{what}");
        let scale = b.abs().max().max(1e-300);
        assert!((a - b).abs().max() <= tol * scale, "{what}: {a} vs {b}");
    }

    /// Every number of the planar general path, from the chain, to 1e-12 relative.
    fn same_numbers(arm: &Arm, q: &[f64], qd: &[f64]) {
        let chain = chain_of(arm).unwrap();
        let p = analyze(arm, q, qd).unwrap();
        let c = analyze_chain(&chain, q, qd).unwrap();
        close_matrix(&c.model.jacobian, &p.model.jacobian, "J");
        close_matrix(&c.model.mass_matrix, &p.model.mass_matrix, "A");
        // E = J A⁻¹ keeps 1e-12 of its entries times κ(A) (the inverse amplifies rounding).
        let kappa_a = {
            let sv = p.model.mass_matrix.singular_values();
            sv.max() / sv.min()
        };
        close_matrix_within(&c.model.e, &p.model.e, 1e-12 * kappa_a, "E");
        close_matrix(
            &DMatrix::from_column_slice(p.gravity_torque.len(), 1, p.gravity_torque.as_slice()),
            &DMatrix::from_column_slice(c.gravity_torque.len(), 1, c.gravity_torque.as_slice()),
            "g",
        );
        let h = |v: &nalgebra::DVector<f64>| DMatrix::from_column_slice(v.len(), 1, v.as_slice());
        // h is compared against the larger of its own size and a unit acceleration: the
        // planar closed form gives an exact 0 for φ̈ where the chain rounds to 1e-17.
        let dh = (h(&c.jdot_qdot) - h(&p.jdot_qdot)).abs().max();
        assert!(dh <= 1e-12 * p.jdot_qdot.abs().max().max(1.0), "h {dh}");
        assert_eq!(c.model.lambda.is_some(), p.model.lambda.is_some());
        // Λ = (E Jᵀ)⁻¹ and what is made with it keep 1e-12 of E Jᵀ's entries, times its
        // condition number near a singularity (inverting amplifies the rounding by κ).
        let cond = {
            let sv = (&p.model.e * p.model.jacobian.transpose()).singular_values();
            sv.max() / sv.min() * kappa_a
        };
        let tol = 1e-12 * cond.max(1.0);
        if let (Some(a), Some(b)) = (&c.model.lambda, &p.model.lambda) {
            close_matrix_within(a, b, tol, "Λ");
        }
        if let (Some(a), Some(b)) = (&c.coriolis_centrifugal, &p.coriolis_centrifugal) {
            close_matrix_within(&a.coriolis, &b.coriolis, tol, "B̃");
            close_matrix_within(&a.centrifugal, &b.centrifugal, tol, "C̃");
        }
        assert_eq!(c.gamma_zero.saturated, p.gamma_zero.saturated);
        // γ0 = Γ̄0 − |g|: a difference of torques of the peak's size.
        let peak0 = arm
            .links()
            .iter()
            .map(|l| l.limits_zero.max)
            .fold(0.0, f64::max);
        for (a, b) in c.gamma_zero.gamma.iter().zip(&p.gamma_zero.gamma) {
            assert!((a - b).abs() <= 1e-12 * peak0, "γ0: {a} vs {b}");
        }
        // γv = Γ̄v − |g + C̃[q̇̄²]| − ν is a difference of torques of the peak's size, so it
        // keeps 1e-12 of the peak torque, not of itself (and rv of the radius at peak).
        // The size of γv's terms: Γ̄v + |g| + |C̃|[q̇̄²] + |B̃|[q̇̄q̇̄], the largest over joints.
        let speeds: Vec<f64> = arm.links().iter().map(|l| l.max_speed).collect();
        let peak = p.coriolis_centrifugal.as_ref().map_or(0.0, |cc| {
            (0..arm.dof())
                .map(|i| {
                    let c: f64 = (0..arm.dof())
                        .map(|k| cc.centrifugal[(i, k)].abs() * speeds[k].powi(2))
                        .sum();
                    let b: f64 = crate::analysis::operational::velocity_pairs(arm.dof())
                        .enumerate()
                        .map(|(col, (a, b))| cc.coriolis[(i, col)].abs() * speeds[a] * speeds[b])
                        .sum();
                    arm.links()[i].limits_max_speed.max + p.gravity_torque[i].abs() + c + b
                })
                .fold(0.0, f64::max)
        }) * cond.max(1.0);
        let radius_scale: f64 = (0..arm.dof())
            .map(|i| p.model.e.column(i).norm() * arm.links()[i].limits_zero.max)
            .sum();
        match (&c.gamma_max_speed, &p.gamma_max_speed) {
            (Some(a), Some(b)) => {
                assert_eq!(a.saturated, b.saturated);
                for (x, y) in a.gamma.iter().zip(&b.gamma) {
                    assert!((x - y).abs() <= 1e-12 * peak, "γv: {x} vs {y}");
                }
            }
            (None, None) => {}
            _ => panic!("γv defined on one path only"),
        }
        let (r0_c, r0_p) = (c.iso_accel_zero.radius, p.iso_accel_zero.radius);
        assert!(
            (r0_c - r0_p).abs() <= 1e-12 * kappa_a * radius_scale,
            "r0: {r0_c} vs {r0_p}"
        );
        let (rv_c, rv_p) = (c.iso_accel_max_speed.radius, p.iso_accel_max_speed.radius);
        assert!(
            (rv_c - rv_p).abs() <= 1e-12 * cond * radius_scale,
            "rv: {rv_c} vs {rv_p}"
        );
        let (n_c, n_p) = (c.transmission_zero.norm, p.transmission_zero.norm);
        assert!(
            (n_c - n_p).abs() <= 1e-12 * kappa_a * n_p,
            "‖E0‖: {n_c} vs {n_p}"
        );
        // C carries κ(Ev) = σ_max/σ_min: the rounding of Ev's entries grows by κ in it.
        let kappa = p
            .transmission_max_speed
            .map_or(1.0, |t| t.condition.min(1e4))
            .max(p.transmission_zero.condition.min(1e4));
        let dc = (c.local_cost - p.local_cost).abs();
        assert!(
            dc <= 1e-12 * kappa * cond.max(1.0) * p.local_cost,
            "C(q): {} vs {}",
            c.local_cost,
            p.local_cost
        );
        // w(q) ∈ [0, 1]: 1e-12 of its range (near a singularity it is a power of
        // σ_min/σ_max, whose relative rounding grows with κ).
        assert!(
            (c.weight - p.weight).abs() <= 1e-12,
            "w(q): {} vs {}",
            c.weight,
            p.weight
        );
        let tool = p.placement.tool_in_base();
        assert!((c.placement.tool_in_base.x - tool[0]).abs() < 1e-12);
        assert!((c.placement.tool_in_base.y - tool[1]).abs() < 1e-12);
    }

    #[test]
    fn every_planar_preset_gives_todays_numbers_as_a_chain() {
        for name in PRESET_NAMES {
            let arm = Arm::try_new(&preset(name).unwrap()).unwrap();
            let n = arm.dof();
            for (s, q0) in [0.3, -1.1, 2.4].iter().enumerate() {
                let q: Vec<f64> = (0..n)
                    .map(|i| q0 + 0.7 * i as f64 - 0.2 * s as f64)
                    .collect();
                let qd: Vec<f64> = (0..n).map(|i| 1.3 - 0.9 * i as f64).collect();
                same_numbers(&arm, &q, &qd);
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        #[test]
        fn random_planar_designs_give_the_same_numbers_as_a_chain(
            n in 1usize..=5,
            seed in proptest::collection::vec(0.05f64..1.0, 40),
            orientation in proptest::bool::ANY,
            tool in proptest::option::of((-0.3f64..0.3, -0.3f64..0.3, -3.0f64..3.0)),
            payload in proptest::option::of((0.0f64..5.0, -0.1f64..0.1, -0.1f64..0.1)),
        ) {
            let mut d = preset("planar-3r-orientation").unwrap();
            let template = d.links[0].clone();
            d.links = (0..n).map(|i| {
                let mut l = template.clone();
                l.length = 0.2 + seed[i];
                l.mass = 1.0 + 20.0 * seed[i + 5];
                l.com = [l.length * seed[i + 10], 0.1 * (seed[i + 15] - 0.5)];
                l.inertia = 0.01 + seed[i + 20];
                l.actuator.peak_torque = 50.0 + 500.0 * seed[i + 25];
                l.actuator.torque_at_max_speed = l.actuator.peak_torque * seed[i + 30];
                l
            }).collect();
            d.task.orientation = orientation && n >= 3;
            d.workspace = None;
            // A tool point off the link's end and a payload held there (its centre of mass
            // in the tool's frame), on both paths.
            d.tool = tool.map(|(x, y, turn)| crate::model::body::FrameSpec {
                xyz: [x, y, 0.0],
                rpy: [0.0, 0.0, turn],
            });
            d.payload = payload.map(|(mass, x, y)| crate::model::body::PayloadSpec {
                mass,
                com: [x, y, 0.0],
                inertia: crate::model::body::InertiaSpec { izz: 0.01, ..Default::default() },
            });
            let arm = Arm::try_new(&d).unwrap();
            let q: Vec<f64> = (0..n).map(|i| 6.0 * seed[i + 35 - n.min(5)] - 3.0).collect();
            let qd: Vec<f64> = (0..n).map(|i| 2.0 - seed[i + 1] * 4.0).collect();
            same_numbers(&arm, &q, &qd);
        }
    }
}
