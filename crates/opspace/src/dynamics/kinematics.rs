//! Planar forward kinematics, the Jacobian J (eq. 29 for n = 2), h = J̇q̇ (eq. 10)
//! and the two-link inverse kinematics.
//!
//! Conventions (the paper's section 6): joint i turns link i by q_i counter-clockwise
//! relative to link i − 1; q_1 is measured from the base x axis; θ_i = q_1 + … + q_i is
//! the absolute angle of link i. The operational coordinates are the tool position
//! (x, y) in the base frame (m) and, for m = 3, the tool orientation φ = θ_n (rad).

use nalgebra::{DMatrix, DVector};

use crate::model::planar::Arm;

/// Joint and tool positions in the base frame, and the absolute link angles.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarPose {
    /// Origin of joint i for i = 0..n, then the tool point: n + 1 points (m).
    pub points_in_base: Vec<[f64; 2]>,
    /// Absolute angle θ_i of each link (rad).
    pub angles: Vec<f64>,
    /// (sin θ_i, cos θ_i) of each link, computed once for every user of the chain.
    pub sin_cos: Vec<(f64, f64)>,
}

impl PlanarPose {
    /// The tool point in the base frame (m).
    #[must_use]
    pub fn tool_in_base(&self) -> [f64; 2] {
        // A chain always has its base point, so `last` exists.
        self.points_in_base.last().copied().unwrap_or([0.0, 0.0])
    }
}

/// Forward kinematics: p_0 = 0, p_{i+1} = p_i + l_i (cos θ_i, sin θ_i); with a tool offset
/// (d_x, d_y) the last point is the tool point p_n + R(θ_n) (l_n + d_x, d_y) instead.
///
/// `q` must hold one angle per joint (rad); extra entries are ignored, missing ones read 0.
#[must_use]
pub fn forward(arm: &Arm, q: &[f64]) -> PlanarPose {
    let n = arm.dof();
    let mut points = Vec::with_capacity(n + 1);
    let mut angles = Vec::with_capacity(n);
    let mut sin_cos = Vec::with_capacity(n);
    let (mut x, mut y, mut theta) = (0.0, 0.0, 0.0);
    points.push([x, y]);
    let [dx, dy, _] = arm.tool_offset();
    for (i, link) in arm.links().iter().enumerate() {
        theta += q.get(i).copied().unwrap_or(0.0);
        let (s, c) = theta.sin_cos();
        if i + 1 == n && arm.tool().is_some() {
            let along = link.length + dx;
            x += along * c - dy * s;
            y += along * s + dy * c;
        } else {
            x += link.length * c;
            y += link.length * s;
        }
        angles.push(theta);
        sin_cos.push((s, c));
        points.push([x, y]);
    }
    PlanarPose {
        points_in_base: points,
        angles,
        sin_cos,
    }
}

/// The arm as drawn, in the base frame (m): the base, each joint, the last link's end
/// where a tool offset moves the tool point off it, and the tool point.
#[must_use]
pub fn drawn_points(arm: &Arm, q: &[f64]) -> Vec<[f64; 2]> {
    let pose = forward(arm, q);
    let mut points = pose.points_in_base;
    let n = arm.dof();
    if let (Some(_), Some(last), Some(&(s, c))) =
        (arm.tool(), arm.links().last(), pose.sin_cos.last())
    {
        let j = points[n - 1];
        points.insert(n, [j[0] + last.length * c, j[1] + last.length * s]);
    }
    points
}

/// The Jacobian J = ∂x/∂q (m × n, unweighted): column j is (−(y_t − y_j), x_t − x_j)
/// for the position rows and 1 for the φ row. For n = 2 this is eq. 29.
#[must_use]
pub fn jacobian(arm: &Arm, chain: &PlanarPose) -> DMatrix<f64> {
    let n = arm.dof();
    let m = arm.task_dim();
    let tool = chain.tool_in_base();
    let mut j = DMatrix::zeros(m, n);
    for col in 0..n {
        let p = chain.points_in_base[col];
        j[(0, col)] = -(tool[1] - p[1]);
        j[(1, col)] = tool[0] - p[0];
        if m == 3 {
            j[(2, col)] = 1.0;
        }
    }
    j
}

/// h = J̇q̇ (eq. 10), the tool acceleration at q̈ = 0 (m/s², and rad/s² for φ):
/// h = −Σ_i l_i θ̇_i² (cos θ_i, sin θ_i), and 0 for φ; with a tool offset the last term is
/// −θ̇_n² R(θ_n) (l_n + d_x, d_y).
#[must_use]
pub fn jdot_qdot(arm: &Arm, chain: &PlanarPose, qd: &[f64]) -> DVector<f64> {
    let m = arm.task_dim();
    let n = arm.dof();
    let [dx, dy, _] = arm.tool_offset();
    let mut h = DVector::zeros(m);
    let mut omega = 0.0;
    for (i, link) in arm.links().iter().enumerate() {
        omega += qd.get(i).copied().unwrap_or(0.0);
        let (s, c) = chain.sin_cos[i];
        if i + 1 == n && arm.tool().is_some() {
            let along = link.length + dx;
            h[0] -= omega * omega * (along * c - dy * s);
            h[1] -= omega * omega * (along * s + dy * c);
        } else {
            h[0] -= link.length * omega * omega * c;
            h[1] -= link.length * omega * omega * s;
        }
    }
    h
}

/// Which of the two two-link solutions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Elbow {
    /// q_2 ≥ 0 (counter-clockwise elbow).
    Positive,
    /// q_2 ≤ 0.
    Negative,
}

impl Elbow {
    /// The elbow of configuration `q` (rad): positive where q_2 ≥ 0, and for an arm of one
    /// joint.
    #[must_use]
    pub fn of(q: &[f64]) -> Self {
        if q.get(1).copied().unwrap_or(0.0) >= 0.0 {
            Self::Positive
        } else {
            Self::Negative
        }
    }
}

/// Damping λ² (m²) of [`inverse_position`]'s least-squares steps: small against a reach of
/// about 1 m, large enough to keep a step bounded at a singular configuration.
pub const IK_DAMPING: f64 = 1e-3;

/// Iterations of [`inverse_position`]'s damped least squares: enough for a tool dragged a
/// few centimetres a frame to follow within 1e-6 m.
pub const IK_ITERATIONS: usize = 20;

/// The largest tool step of one [`inverse_position`] iteration, as a share of the reach.
pub const IK_STEP: f64 = 0.1;

/// A configuration (rad) that moves the tool toward `target_in_base` (m) from `q`:
/// the closed form [`inverse_two_link`] for two links, keeping the elbow of `q` (`None`
/// where `target_in_base` is out of reach); otherwise [`IK_ITERATIONS`] damped
/// least-squares steps Δq = Jᵀ(J Jᵀ + λ² I)⁻¹ e on the position rows of J, e the tool's
/// error clamped to [`IK_STEP`] of the reach, which end at
/// the nearest point the arm reaches when the target is out of reach. Only the position
/// is tracked; the orientation (m = 3) follows.
///
/// # Examples
/// ```
/// use opspace::dynamics::kinematics::{forward, inverse_position};
/// use opspace::{preset, Arm};
/// let arm = Arm::try_new(&preset("planar-3r-orientation").unwrap()).unwrap();
/// let q = inverse_position(&arm, &[0.3, 0.9, -0.6], [0.5, 0.5]).unwrap();
/// let tool = forward(&arm, &q).tool_in_base();
/// assert!((tool[0] - 0.5).abs() < 1e-6 && (tool[1] - 0.5).abs() < 1e-6);
/// ```
#[must_use]
pub fn inverse_position(arm: &Arm, q: &[f64], target_in_base: [f64; 2]) -> Option<Vec<f64>> {
    let links = arm.links();
    if q.len() != links.len() || !target_in_base.iter().all(|v| v.is_finite()) {
        return None;
    }
    if links.len() == 2 {
        return inverse_tool_two_link(arm, target_in_base, arm_elbow(arm, q)).map(|q| q.to_vec());
    }
    let mut q = q.to_vec();
    for _ in 0..IK_ITERATIONS {
        let chain = forward(arm, &q);
        let t = chain.tool_in_base();
        let mut e = DVector::from_vec(vec![target_in_base[0] - t[0], target_in_base[1] - t[1]]);
        // A bounded step (Buss's error clamping): a far target pulls the arm toward it
        // instead of flinging it past, where the linearisation no longer holds.
        let longest = IK_STEP * arm.reach();
        if e.norm() > longest {
            e *= longest / e.norm();
        }
        let jp = jacobian(arm, &chain).rows(0, 2).into_owned();
        let m = &jp * jp.transpose() + DMatrix::identity(2, 2) * IK_DAMPING;
        let Some(mi) = m.try_inverse() else { break };
        let dq = jp.transpose() * mi * e;
        for (qi, d) in q.iter_mut().zip(dq.iter()) {
            *qi += d;
        }
    }
    q.iter().all(|v| v.is_finite()).then_some(q)
}

/// The elbow of a two-link arm's configuration `q`: the sign of the angle between link 1
/// and the segment from joint 2 to the tool point (q2 itself without a tool offset).
#[must_use]
pub fn arm_elbow(arm: &Arm, q: &[f64]) -> Elbow {
    let (_, turn) = arm.last_segment();
    if turn == 0.0 {
        return Elbow::of(q);
    }
    Elbow::of(&[0.0, wrap_angle(q.get(1).copied().unwrap_or(0.0) + turn)])
}

/// The configuration (rad) of two-link `arm` that puts its tool point at `tool_in_base`
/// with `elbow`: [`inverse_two_link`] of link 1 and the segment to the tool point
/// ([`Arm::last_segment`]), q2 less the segment's angle; `None` out of reach.
#[must_use]
pub fn inverse_tool_two_link(arm: &Arm, tool_in_base: [f64; 2], elbow: Elbow) -> Option<[f64; 2]> {
    let l1 = arm.links().first()?.length;
    let (l2, turn) = arm.last_segment();
    let q = inverse_two_link(l1, l2, tool_in_base, elbow)?;
    Some(if turn == 0.0 {
        q
    } else {
        [q[0], wrap_angle(q[1] - turn)]
    })
}

/// Inverse kinematics of a two-link arm with lengths `l1`, `l2` (m): the joint angles
/// (rad) that put the tool at `tool_in_base`, for the chosen elbow, or `None` when the
/// point is out of reach. q_2 = ±acos((r² − l1² − l2²)/(2 l1 l2)),
/// q_1 = atan2(y, x) − atan2(l2 sin q_2, l1 + l2 cos q_2).
///
/// # Examples
/// ```
/// use opspace::dynamics::kinematics::{inverse_two_link, Elbow};
/// let q = inverse_two_link(0.5, 0.5, [0.5, 0.5], Elbow::Positive).unwrap();
/// assert!((q[0] - 0.0).abs() < 1e-12 && (q[1] - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// ```
#[must_use]
pub fn inverse_two_link(
    l1: f64,
    l2: f64,
    tool_in_base: [f64; 2],
    elbow: Elbow,
) -> Option<[f64; 2]> {
    let [x, y] = tool_in_base;
    let r2 = x * x + y * y;
    let c2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    if !c2.is_finite() || !(-1.0 - 1e-12..=1.0 + 1e-12).contains(&c2) {
        return None;
    }
    let c2 = c2.clamp(-1.0, 1.0);
    let s2 = match elbow {
        Elbow::Positive => (1.0 - c2 * c2).sqrt(),
        Elbow::Negative => -(1.0 - c2 * c2).sqrt(),
    };
    let q2 = s2.atan2(c2);
    let q1 = y.atan2(x) - (l2 * s2).atan2(l1 + l2 * c2);
    Some([wrap_angle(q1), q2])
}

/// A two-link solution with the cosines and sines of its angles, which follow from the
/// geometry without trigonometric calls: cos q1 = (x(l1 + l2 c2) + y l2 s2)/r² and
/// sin q1 = (y(l1 + l2 c2) − x l2 s2)/r².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoLinkSolution {
    /// (q1, q2) (rad).
    pub q: [f64; 2],
    /// (cos q1, sin q1).
    pub c1_s1: (f64, f64),
    /// (cos q2, sin q2).
    pub c2_s2: (f64, f64),
}

/// [`inverse_two_link`] with the trigonometric values of the solution.
#[must_use]
pub fn inverse_two_link_with_trig(
    l1: f64,
    l2: f64,
    tool_in_base: [f64; 2],
    elbow: Elbow,
) -> Option<TwoLinkSolution> {
    let q = inverse_two_link(l1, l2, tool_in_base, elbow)?;
    let [x, y] = tool_in_base;
    let r2 = x * x + y * y;
    let c2 = ((r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let s2 = match elbow {
        Elbow::Positive => (1.0 - c2 * c2).sqrt(),
        Elbow::Negative => -(1.0 - c2 * c2).sqrt(),
    };
    if r2 == 0.0 {
        // The tool at the base (l1 = l2, folded): q1 is free; use the solution's.
        let (s1, c1) = q[0].sin_cos();
        return Some(TwoLinkSolution {
            q,
            c1_s1: (c1, s1),
            c2_s2: (c2, s2),
        });
    }
    let (a, b) = (l1 + l2 * c2, l2 * s2);
    Some(TwoLinkSolution {
        q,
        c1_s1: ((x * a + y * b) / r2, (y * a - x * b) / r2),
        c2_s2: (c2, s2),
    })
}

/// Wraps an angle into (−π, π].
#[must_use]
pub fn wrap_angle(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let mut w = a.rem_euclid(t);
    if w > std::f64::consts::PI {
        w -= t;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::planar::preset;

    #[test]
    fn inverse_position_reaches_the_target_for_two_and_more_links() {
        let two = Arm::try_new(&preset("khatib-burdick-1986-initial").unwrap()).unwrap();
        for (q0, elbow) in [
            ([0.3, 1.2], Elbow::Positive),
            ([0.3, -1.2], Elbow::Negative),
        ] {
            let q = inverse_position(&two, &q0, [0.4, 0.6]).unwrap();
            assert_eq!(Elbow::of(&q), elbow, "the elbow of the start is kept");
            let t = forward(&two, &q).tool_in_base();
            assert!((t[0] - 0.4).abs() < 1e-12 && (t[1] - 0.6).abs() < 1e-12);
        }
        assert_eq!(inverse_position(&two, &[0.3, 1.2], [2.0, 0.0]), None);
        assert_eq!(inverse_position(&two, &[0.3], [0.5, 0.0]), None);
        let three = Arm::try_new(&preset("planar-3r-orientation").unwrap()).unwrap();
        let q0 = [0.3, 0.9, -0.6];
        let start = forward(&three, &q0).tool_in_base();
        let target = [start[0] - 0.05, start[1] + 0.04];
        let q = inverse_position(&three, &q0, target).unwrap();
        let t = forward(&three, &q).tool_in_base();
        assert!((t[0] - target[0]).hypot(t[1] - target[1]) < 1e-9);
        // Out of reach: a finite configuration, the tool nearer the target than it was.
        let far = inverse_position(&three, &q0, [5.0, 5.0]).unwrap();
        let t = forward(&three, &far).tool_in_base();
        let dist = |p: [f64; 2]| (p[0] - 5.0).hypot(p[1] - 5.0);
        assert!(dist(t) < dist(start), "{t:?} from {start:?}");
        assert_eq!(Elbow::of(&[0.0]), Elbow::Positive);
        assert_eq!(Elbow::of(&[0.0, -0.1, 2.0]), Elbow::Negative);
    }

    fn arm(name: &str) -> Arm {
        Arm::try_new(&preset(name).unwrap()).unwrap()
    }

    #[test]
    fn jacobian_matches_eq_29_and_reference() {
        let a = arm("khatib-burdick-1986-initial");
        let q = [0.3, 1.2];
        let j = jacobian(&a, &forward(&a, &q));
        let (s1, c1, s12, c12) = (0.3f64.sin(), 0.3f64.cos(), 1.5f64.sin(), 1.5f64.cos());
        let eq29 = [
            [-0.5 * s1 - 0.5 * s12, -0.5 * s12],
            [0.5 * c1 + 0.5 * c12, 0.5 * c12],
        ];
        let reference = [
            [-0.646507596632697, -0.4987474933020272],
            [0.5130368453966544, 0.03536860083385145],
        ];
        for r in 0..2 {
            for c in 0..2 {
                assert!((j[(r, c)] - eq29[r][c]).abs() < 1e-15);
                assert!((j[(r, c)] - reference[r][c]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn jacobian_matches_finite_differences_for_3r() {
        let a = arm("planar-3r-orientation");
        let q = [0.4, -0.9, 1.3];
        let j = jacobian(&a, &forward(&a, &q));
        let x = |q: &[f64]| {
            let c = forward(&a, q);
            let t = c.tool_in_base();
            [t[0], t[1], c.angles[2]]
        };
        let h = 1e-6;
        for col in 0..3 {
            let mut qp = q;
            let mut qm = q;
            qp[col] += h;
            qm[col] -= h;
            let (xp, xm) = (x(&qp), x(&qm));
            for row in 0..3 {
                let fd = (xp[row] - xm[row]) / (2.0 * h);
                assert!((j[(row, col)] - fd).abs() < 1e-8, "J[{row},{col}]");
            }
        }
    }

    #[test]
    fn jdot_qdot_matches_finite_differences_of_j() {
        let a = arm("planar-3r-orientation");
        let q = [0.4, -0.9, 1.3];
        let qd = [1.1, -0.7, 2.0];
        let h_analytic = jdot_qdot(&a, &forward(&a, &q), &qd);
        // J̇q̇ = d/dt (J(q(t))) q̇ with q(t) = q + t q̇.
        let dt = 1e-6;
        let at = |t: f64| {
            let qt: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + t * b).collect();
            jacobian(&a, &forward(&a, &qt))
        };
        let jdot = (at(dt) - at(-dt)) / (2.0 * dt);
        let fd = jdot * DVector::from_row_slice(&qd);
        for r in 0..3 {
            assert!(
                (h_analytic[r] - fd[r]).abs() < 1e-7,
                "row {r}: {} vs {}",
                h_analytic[r],
                fd[r]
            );
        }
    }

    #[test]
    fn trig_of_the_two_link_solution_matches_its_angles() {
        for (x, y) in [(0.5, 0.5), (-0.3, 0.7), (0.9, -0.1), (-0.2, -0.25)] {
            for elbow in [Elbow::Positive, Elbow::Negative] {
                let s = inverse_two_link_with_trig(0.6, 0.4, [x, y], elbow).unwrap();
                let (c1, s1) = s.c1_s1;
                let (c2, s2) = s.c2_s2;
                assert!((c1 - s.q[0].cos()).abs() < 1e-12 && (s1 - s.q[0].sin()).abs() < 1e-12);
                assert!((c2 - s.q[1].cos()).abs() < 1e-12 && (s2 - s.q[1].sin()).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn inverse_kinematics_round_trips_both_elbows() {
        let a = arm("khatib-burdick-1986-optimized");
        for (q1, q2) in [(0.3, 1.2), (-2.0, -0.4), (2.9, 2.5)] {
            let tool = forward(&a, &[q1, q2]).tool_in_base();
            let elbow = if q2 >= 0.0 {
                Elbow::Positive
            } else {
                Elbow::Negative
            };
            let q = inverse_two_link(0.6, 0.4, tool, elbow).unwrap();
            assert!(
                (q[0] - q1).abs() < 1e-10 && (q[1] - q2).abs() < 1e-10,
                "{q:?}"
            );
        }
        assert!(inverse_two_link(0.6, 0.4, [1.1, 0.0], Elbow::Positive).is_none());
        assert!(inverse_two_link(0.6, 0.4, [0.1, 0.0], Elbow::Positive).is_none());
    }
}
