//! The weight functions of eq. 27: the bottom of the core's stack (they know the arm's
//! workspace box and nothing else), used by the analysis, the two-link kernel and the
//! workspace maps alike.
//!
//! # The weight w(q) of eq. 27
//! w(q) = S(ι(q)/ι₀) · Π_i S((q_i − q_i,min)/δ) · S((q_i,max − q_i)/δ), where
//! S(t) = 3t² − 2t³ on [0, 1] (0 below, 1 above) is the C¹ smoothstep, ι(q) = σ_min/σ_max
//! of WJ is the kinematic isotropy (0 at a singularity), ι₀ is
//! `workspace.singularity_margin` and δ is `workspace.edge_margin` (rad). Periodic
//! ranges (a full turn) have no edge factor.
//!

use crate::model::planar::{JointRange, Workspace};

/// The C¹ smoothstep S(t) = 3t² − 2t³ clamped to [0, 1].
#[must_use]
pub fn smoothstep(t: f64) -> f64 {
    if t <= 0.0 {
        0.0
    } else if t >= 1.0 {
        1.0
    } else {
        t * t * (3.0 - 2.0 * t)
    }
}

/// The joint-range part of w(q): Π_i S((q_i − min_i)/δ) S((max_i − q_i)/δ).
#[must_use]
pub fn edge_weight(workspace: &Workspace, q: &[f64]) -> f64 {
    let delta = workspace.edge_margin();
    workspace
        .joint_ranges()
        .iter()
        .zip(q)
        .map(|(r, &qi)| range_weight(r, qi, delta))
        .product()
}

pub(crate) fn range_weight(r: &JointRange, q: f64, delta: f64) -> f64 {
    if r.is_periodic() {
        return 1.0;
    }
    if q < r.min || q > r.max {
        return 0.0;
    }
    if delta == 0.0 {
        return 1.0;
    }
    smoothstep((q - r.min) / delta) * smoothstep((r.max - q) / delta)
}

/// w(q) of eq. 27, given the kinematic isotropy ι(q) at q.
#[must_use]
pub fn relaxation_weight(workspace: &Workspace, q: &[f64], kinematic_isotropy: f64) -> f64 {
    edge_weight(workspace, q) * smoothstep(kinematic_isotropy / workspace.singularity_margin())
}
