//! Minimum available joint torques: γ0 (eq. 17) at zero velocity and γv (eqs. 23, 24)
//! at the maximum operating velocities.

use nalgebra::DVector;
use serde::Serialize;

use crate::analysis::operational::{velocity_pairs, CoriolisCentrifugal};
use crate::model::planar::TorqueLimits;

/// The torque each joint has left to accelerate the end-effector, in both directions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AvailableTorque {
    /// γ_i (N·m), one per joint, never negative.
    pub gamma: Vec<f64>,
    /// The joints (0-based) whose limits cannot even hold the static and velocity loads:
    /// their γ is 0.
    pub saturated: Vec<usize>,
}

impl AvailableTorque {
    /// The joint (0-based) whose available torque is the smallest share of its peak
    /// torque (`limits_zero`, one per joint): the one that bounds the polytope first as the load grows. `None` for an
    /// arm of no joints.
    #[must_use]
    pub fn least_margin(&self, limits_zero: &[TorqueLimits]) -> Option<usize> {
        self.gamma
            .iter()
            .zip(limits_zero)
            .enumerate()
            .min_by(|(_, (g1, l1)), (_, (g2, l2))| (*g1 / l1.max).total_cmp(&(*g2 / l2.max)))
            .map(|(j, _)| j)
    }
}

/// The margin left on both sides of a load inside `[lo, hi]`: min(−lo, hi) when
/// lo < 0 < hi, and `None` when the actuator is saturated.
#[must_use]
#[inline]
pub fn margin(lo: f64, hi: f64) -> Option<f64> {
    (lo < 0.0 && hi > 0.0).then(|| (-lo).min(hi))
}

fn collect(margins: impl Iterator<Item = Option<f64>>) -> AvailableTorque {
    let mut gamma = Vec::new();
    let mut saturated = Vec::new();
    for (i, m) in margins.enumerate() {
        if let Some(v) = m {
            gamma.push(v);
        } else {
            gamma.push(0.0);
            saturated.push(i);
        }
    }
    AvailableTorque { gamma, saturated }
}

/// γ0 (eq. 17) from each joint's zero-speed torque range [Γ̲0_i, Γ̄0_i] (N·m):
/// γ0_i = min(|Γ̲0_i − g_i|, |Γ̄0_i − g_i|), and 0 (saturated) when g_i lies outside it.
#[must_use]
pub fn gamma_zero_from(
    limits: impl IntoIterator<Item = TorqueLimits>,
    gravity_torque: &DVector<f64>,
) -> AvailableTorque {
    collect(
        limits
            .into_iter()
            .zip(gravity_torque.iter())
            .map(|(TorqueLimits { min, max }, &g)| margin(min - g, max - g)),
    )
}

/// γv (eqs. 23, 24) from each joint's torque range at maximum speed [Γ̲v_i, Γ̄v_i] (N·m) and
/// its maximum speed q̇̄_i (rad/s): with σ̲ = Γ̲v − g − C̃[q̇̄²], σ̄ = Γ̄v − g − C̃[q̇̄²] and
/// the worst-case Coriolis torque ν = |B̃| [q̇̄q̇̄],
/// γv_i = min(|σ̲_i − sign(σ̲_i)ν_i|, |σ̄_i − sign(σ̄_i)ν_i|), and 0 (saturated) when
/// σ̲_i + ν_i ≥ 0 or σ̄_i − ν_i ≤ 0.
#[must_use]
pub fn gamma_max_speed_from(
    limits_max_speed: &[TorqueLimits],
    max_speeds: &[f64],
    gravity_torque: &DVector<f64>,
    cc: &CoriolisCentrifugal,
) -> AvailableTorque {
    let n = limits_max_speed.len();
    collect(limits_max_speed.iter().enumerate().map(|(i, l)| {
        // C̃[q̇̄²] and ν = |B̃|[q̇̄q̇̄] for row i, columns in the paper's pair order.
        let centrifugal: f64 = (0..n)
            .map(|k| cc.centrifugal[(i, k)] * max_speeds[k] * max_speeds[k])
            .sum();
        let nu: f64 = velocity_pairs(n)
            .enumerate()
            .map(|(col, (a, b))| cc.coriolis[(i, col)].abs() * max_speeds[a] * max_speeds[b])
            .sum();
        let TorqueLimits { min, max } = *l;
        let load = gravity_torque[i] + centrifugal;
        margin(min - load + nu, max - load - nu)
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::planar::Arm;

    fn limits_of(arm: &Arm) -> Vec<TorqueLimits> {
        arm.links().iter().map(|l| l.limits_zero).collect()
    }

    #[test]
    fn margin_is_the_smaller_side_and_none_when_saturated() {
        assert_eq!(margin(-3.0, 5.0), Some(3.0));
        assert_eq!(margin(-7.0, 5.0), Some(5.0));
        assert_eq!(margin(1.0, 5.0), None);
        assert_eq!(margin(-1.0, 0.0), None);
    }

    #[test]
    fn least_margin_is_the_smallest_share_of_the_peak_not_the_smallest_torque() {
        // Fig. 5: peaks 500 and 200 N·m. 100/500 = 0.2 < 50/200 = 0.25: joint 1 (0-based 0)
        // although joint 2 has less torque left.
        let arm = Arm::try_new(&crate::preset("khatib-burdick-1986-initial").unwrap()).unwrap();
        let t = AvailableTorque {
            gamma: vec![100.0, 50.0],
            saturated: Vec::new(),
        };
        assert_eq!(t.least_margin(&limits_of(&arm)), Some(0));
        let t = AvailableTorque {
            gamma: vec![100.0, 30.0],
            saturated: Vec::new(),
        };
        assert_eq!(t.least_margin(&limits_of(&arm)), Some(1));
    }
}
