//! Inverse kinematics of a chain's tool point: damped least squares (Wampler 1986;
//! Buss 2004, "Introduction to inverse kinematics with Jacobian transpose, pseudoinverse
//! and damped least squares methods"), with the step's error clamped and the joints kept
//! in their ranges. What the explorer's tool drag uses: each call starts from the shown
//! configuration, so the arm follows the pointer continuously.

use glam::DVec3;
use nalgebra::{Matrix3, Vector3};

use crate::dynamics::chain::Kinematics;
use crate::model::chain::SerialChain;

/// Iterations of one solve.
pub const ITERATIONS: usize = 60;
/// The damping λ² as a fraction of the arm's squared reach (m²).
pub const DAMPING: f64 = 1e-4;
/// The largest error one step corrects, as a fraction of the reach.
pub const STEP: f64 = 0.1;

/// Where a solve ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Reached {
    /// The configuration, inside the joint ranges.
    pub q: Vec<f64>,
    /// The distance from the tool to the target there (m).
    pub error: f64,
}

/// The chain's reach: the lengths of the segments from the base through the joint origins
/// to the tool at `q` (m), at least 1 mm.
#[must_use]
pub fn reach(chain: &SerialChain, q: &[f64]) -> f64 {
    reach_of(&Kinematics::of(chain, q))
}

/// [`reach`] from kinematics already computed.
#[must_use]
pub fn reach_of(k: &Kinematics) -> f64 {
    let mut last = DVec3::ZERO;
    let mut total = 0.0;
    for p in k.joint_origins[..k.dof].iter().chain([&k.tool_in_base]) {
        total += (*p - last).length();
        last = *p;
    }
    if total.is_finite() {
        total.max(1e-3)
    } else {
        1.0
    }
}

/// The configuration near `q` that puts the tool point closest to `target` (m, root frame):
/// damped least squares on the position rows of J, each step's error clamped to
/// [`STEP`] of the reach, the joints clamped into their ranges. `None` for a `q` of the
/// wrong length or a target or q that is not finite.
#[must_use]
pub fn reach_position(chain: &SerialChain, q: &[f64], target: DVec3) -> Option<Reached> {
    if q.len() != chain.dof() || !target.is_finite() || !q.iter().all(|v| v.is_finite()) {
        return None;
    }
    let ranges = chain.workspace().joint_ranges();
    let mut q: Vec<f64> = q
        .iter()
        .zip(ranges)
        .map(|(v, r)| v.clamp(r.min, r.max))
        .collect();
    let length = reach(chain, &q);
    let damping = DAMPING * length * length;
    let longest = STEP * length;
    // The best configuration seen: a step toward a target out of reach can overshoot.
    let mut best = (f64::INFINITY, q.clone());
    for _ in 0..ITERATIONS {
        let k = Kinematics::of(chain, &q);
        let e = target - k.tool_in_base;
        let error = e.length();
        if error < best.0 {
            best = (error, q.clone());
        }
        if error <= 1e-9 * length {
            break;
        }
        let e = if error > longest {
            e * (longest / error)
        } else {
            e
        };
        // J Jᵀ + λ² I (3 × 3), then Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e.
        let columns: Vec<DVec3> = (0..chain.dof()).map(|j| k.tool_column(j).0).collect();
        let mut m = Matrix3::identity() * damping;
        for c in &columns {
            let v = Vector3::new(c.x, c.y, c.z);
            m += v * v.transpose();
        }
        let Some(y) = m.cholesky().map(|l| l.solve(&Vector3::new(e.x, e.y, e.z))) else {
            break;
        };
        let y = DVec3::new(y.x, y.y, y.z);
        for ((qi, c), r) in q.iter_mut().zip(&columns).zip(ranges) {
            *qi = (*qi + c.dot(y)).clamp(r.min, r.max);
        }
    }
    let last = (target - Kinematics::of(chain, &q).tool_in_base).length();
    if last < best.0 {
        best = (last, q);
    }
    let (error, q) = best;
    q.iter()
        .all(|v| v.is_finite())
        .then_some(Reached { q, error })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{chain_preset, CHAIN_PRESET_NAMES};

    #[test]
    fn the_tool_reaches_a_reachable_point_within_the_limits_and_gets_near_an_unreachable_one() {
        let mut state = 9u64;
        let mut rand = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for name in CHAIN_PRESET_NAMES {
            let chain = SerialChain::try_new(&chain_preset(name).unwrap()).unwrap();
            let home = chain.home().to_vec();
            let ranges = chain.workspace().joint_ranges().to_vec();
            let mut reached = 0;
            for _ in 0..20 {
                // A target a small move away: where the tool is at a nearby configuration.
                let q1: Vec<f64> = home
                    .iter()
                    .zip(&ranges)
                    .map(|(v, r)| (v + 0.3 * (rand() - 0.5)).clamp(r.min, r.max))
                    .collect();
                let target = Kinematics::of(&chain, &q1).tool_in_base;
                let got = reach_position(&chain, &home, target).unwrap();
                let at = Kinematics::of(&chain, &got.q).tool_in_base;
                assert!(((at - target).length() - got.error).abs() < 1e-12);
                for (v, r) in got.q.iter().zip(&ranges) {
                    assert!(*v >= r.min && *v <= r.max, "{name}: {v} outside {r:?}");
                }
                if got.error < 1e-6 {
                    reached += 1;
                }
            }
            // Joint limits may block a few; nearly all nearby targets are reached.
            assert!(reached >= 18, "{name}: {reached} of 20");
            // Far out of reach: the arm stretches toward it, no NaN.
            let far = DVec3::new(10.0, 0.0, 0.5);
            let got = reach_position(&chain, &home, far).unwrap();
            let before = (Kinematics::of(&chain, &home).tool_in_base - far).length();
            assert!(
                got.error < before - 0.01,
                "{name}: {} from {before}",
                got.error
            );
            assert!(reach_position(&chain, &home[1..], far).is_none());
            assert!(reach_position(&chain, &home, DVec3::NAN).is_none());
        }
    }
}
