//! Kinematics and dynamics of a [`SerialChain`], eq. 2: A(q) q̈ + b(q, q̇) + g(q) = Γ.
//!
//! One forward pass ([`Kinematics::of`]) places every joint axis S_i and every link's
//! spatial inertia in the root frame, at the root's origin. With everything at one point:
//! - A by the composite-rigid-body algorithm: A_ij = S_iᵀ I^c_j S_j for i ≤ j, I^c_j the
//!   composite inertia of links j..n (plus the armature on the diagonal);
//! - g by Newton–Euler at rest: g_i = S_iᵀ I^c_i a_g, a_g = (0, −gravity);
//! - J of the tool point (linear rows, then angular), and the coefficients of the two
//!   quadratic forms of eq. 11 in one pass ([`velocity_products`]): b(q, q̇) =
//!   Σ_{j≤k} β_{jk} q̇_j q̇_k and J̇q̇ = Σ_{j≤k} η_{jk} q̇_j q̇_k (the classical tool
//!   acceleration at q̈ = 0).
//!
//! The velocity-product coefficients come from Newton–Euler written at one point. With
//! v_i = Σ_{j≤i} S_j q̇_j, the acceleration of link i at q̈ = 0 is a_i = Σ_{j<k≤i} (S_j × S_k)
//! q̇_j q̇_k, its force f_i = I_i a_i + v_i ×* I_i v_i, and b_l = S_lᵀ Σ_{i≥l} f_i. Gathering
//! the sums over links into composite inertias (m = max(l, k)):
//! - β_l,jk = (I^c_m S_l)·(S_j × S_k) + (I^c_m S_k)·(S_l × S_j) + (I^c_m S_j)·(S_l × S_k), j < k;
//! - β_l,jj = (I^c_m S_j)·(S_l × S_j),
//!
//! using (x ×* F)·y = −F·(x × y). These are the Christoffel symbols of A (β_l,jk = 2Γ_ljk,
//! β_l,jj = Γ_ljj; Echeandia & Wensing 2021 derive the same from ∂A/∂q), in O(n³) dot products
//! of 6-vectors over the n(n+1)/2 products I^c_m S_x, instead of n(n+1)/2 Newton–Euler calls.

use glam::{DMat3, DVec3};
use nalgebra::{DMatrix, DVector};

use crate::algebra::{Force, Inertia, Motion};
use crate::error::{DesignError, FieldPath};
use crate::model::chain::{JointKind, SerialChain};
use crate::model::document::AnyDesign;
use crate::model::planar::Arm;
use crate::model::planar::MAX_JOINTS;
use crate::model::planar_chain::chain_of;

/// The chain placed at one configuration q, in the root frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    /// n.
    pub dof: usize,
    /// Joint i's motion subspace S_i at the origin (a unit twist per rad/s or m/s).
    pub axes: [Motion; MAX_JOINTS],
    /// Joint i's origin in the root frame (m).
    pub joint_origins: [DVec3; MAX_JOINTS],
    /// Link i's frame: rotation and origin in the root frame.
    pub link_rotations: [DMat3; MAX_JOINTS],
    /// Link i's origin in the root frame (m).
    pub link_origins: [DVec3; MAX_JOINTS],
    /// Link i's spatial inertia at the origin.
    pub inertias: [Inertia; MAX_JOINTS],
    /// The composite inertias I^c_i = Σ_{k ≥ i} I_k (computed once here: A, g and the
    /// velocity products all use them).
    pub composites: [Inertia; MAX_JOINTS],
    /// The tool frame's rotation in the root frame.
    pub tool_rotation: DMat3,
    /// The tool point in the root frame (m).
    pub tool_in_base: DVec3,
}

impl Kinematics {
    /// The tool point projected on the base's x, y plane (m).
    #[must_use]
    pub fn tool_in_plane(&self) -> [f64; 2] {
        [self.tool_in_base.x, self.tool_in_base.y]
    }

    /// Forward kinematics at `q` (rad for revolute and continuous joints, m for prismatic);
    /// missing entries read 0.
    #[must_use]
    pub fn of(chain: &SerialChain, q: &[f64]) -> Self {
        let mut k = Self {
            dof: chain.dof(),
            axes: [Motion::default(); MAX_JOINTS],
            joint_origins: [DVec3::ZERO; MAX_JOINTS],
            link_rotations: [DMat3::IDENTITY; MAX_JOINTS],
            link_origins: [DVec3::ZERO; MAX_JOINTS],
            inertias: [Inertia::ZERO; MAX_JOINTS],
            composites: [Inertia::ZERO; MAX_JOINTS],
            tool_rotation: DMat3::IDENTITY,
            tool_in_base: DVec3::ZERO,
        };
        let (mut rot, mut pos) = (DMat3::IDENTITY, DVec3::ZERO);
        for (i, j) in chain.joints().iter().enumerate() {
            let qi = q.get(i).copied().unwrap_or(0.0);
            // The joint frame: parent link frame times origin.
            pos += rot * j.origin_translation;
            rot *= j.origin_rotation;
            let axis = rot * j.axis;
            k.joint_origins[i] = pos;
            match j.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    k.axes[i] = Motion::revolute(axis, pos);
                    rot = turned(rot, j.axis, qi);
                }
                JointKind::Prismatic => {
                    k.axes[i] = Motion::prismatic(axis);
                    pos += axis * qi;
                }
            }
            k.link_rotations[i] = rot;
            k.link_origins[i] = pos;
            let com = pos + rot * j.com;
            let about_com = rot * j.inertia * rot.transpose();
            k.inertias[i] = Inertia::of_body(j.mass, com, about_com);
        }
        let mut acc = Inertia::ZERO;
        for i in (0..k.dof).rev() {
            acc += k.inertias[i];
            k.composites[i] = acc;
        }
        let (tr, tt) = chain.tool();
        k.tool_in_base = pos + rot * tt;
        k.tool_rotation = rot * tr;
        k
    }

    /// The tool point alone at `q` (m, base frame): [`Kinematics::of`]'s `tool_in_base`
    /// without the axes and the inertias, for what needs only where the tool is.
    #[must_use]
    pub fn tool_point(chain: &SerialChain, q: &[f64]) -> DVec3 {
        let (mut rot, mut pos) = (DMat3::IDENTITY, DVec3::ZERO);
        for (i, j) in chain.joints().iter().enumerate() {
            let qi = q.get(i).copied().unwrap_or(0.0);
            pos += rot * j.origin_translation;
            rot *= j.origin_rotation;
            match j.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    rot = turned(rot, j.axis, qi);
                }
                JointKind::Prismatic => pos += rot * j.axis * qi,
            }
        }
        pos + rot * chain.tool().1
    }

    /// The composite inertias I^c_i = Σ_{k ≥ i} I_k.
    #[must_use]
    pub fn composite_inertias(&self) -> &[Inertia; MAX_JOINTS] {
        &self.composites
    }

    /// Column j of the tool point's Jacobian: (S_j's velocity of the tool point, S_j's ω).
    #[must_use]
    #[inline]
    pub fn tool_column(&self, j: usize) -> (DVec3, DVec3) {
        let s = self.axes[j];
        (s.at_point(self.tool_in_base), s.angular)
    }
}

/// `rot` · R(`axis`, `angle`): a frame turned about a unit axis of its own. About a
/// coordinate axis (what most URDFs give, z most often) two of its columns change, by four
/// products each, instead of a Rodrigues matrix and a matrix product. [`Kinematics::of`]
/// and [`Kinematics::tool_point`] both turn through here, so that their tool points agree
/// bit for bit.
#[inline(always)]
fn turned(rot: DMat3, axis: DVec3, angle: f64) -> DMat3 {
    let (x, y, z) = (rot.x_axis, rot.y_axis, rot.z_axis);
    // The pair of columns that turns, and the sine's sign (a negative axis turns back).
    let (s, c) = angle.sin_cos();
    let along = |a: f64| if a > 0.0 { s } else { -s };
    match axis.to_array() {
        [0.0, 0.0, a] if a.abs() == 1.0 => {
            let s = along(a);
            DMat3::from_cols(x * c + y * s, y * c - x * s, z)
        }
        [0.0, a, 0.0] if a.abs() == 1.0 => {
            let s = along(a);
            DMat3::from_cols(x * c - z * s, y, x * s + z * c)
        }
        [a, 0.0, 0.0] if a.abs() == 1.0 => {
            let s = along(a);
            DMat3::from_cols(x, y * c + z * s, z * c - y * s)
        }
        _ => rot * DMat3::from_axis_angle(axis, angle),
    }
}

/// A(q) by the composite-rigid-body algorithm (n × n; kg·m², kg for prismatic rows),
/// armature on the diagonal.
#[must_use]
pub fn mass_matrix(chain: &SerialChain, k: &Kinematics) -> DMatrix<f64> {
    let n = k.dof;
    let composite = k.composite_inertias();
    let mut a = DMatrix::zeros(n, n);
    for j in 0..n {
        let f = composite[j].apply(k.axes[j]);
        for i in 0..=j {
            let v = f.dot(k.axes[i]);
            a[(i, j)] = v;
            a[(j, i)] = v;
        }
        a[(j, j)] += chain.joints()[j].armature;
    }
    a
}

/// g(q) (N·m or N): the torques that hold the chain still, g_i = S_iᵀ I^c_i (0, −gravity).
#[must_use]
pub fn gravity_torque(chain: &SerialChain, k: &Kinematics) -> DVector<f64> {
    let composite = k.composite_inertias();
    let up = Motion {
        angular: DVec3::ZERO,
        linear: -chain.gravity(),
    };
    DVector::from_fn(k.dof, |i, _| composite[i].apply(up).dot(k.axes[i]))
}

/// The tool point's Jacobian (6 × n, unweighted): rows x, y, z (m per rad or per m) then
/// rx, ry, rz (rad per rad), in the root frame.
#[must_use]
pub fn jacobian(k: &Kinematics) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(6, k.dof);
    for c in 0..k.dof {
        let (v, w) = k.tool_column(c);
        for r in 0..3 {
            j[(r, c)] = v[r];
            j[(r + 3, c)] = w[r];
        }
    }
    j
}

/// The velocity-product coefficients of b and of J̇q̇ (see the module docs): columns in the
/// paper's [q̇q̇] order ((0, 1), (0, 2), …, (1, 2), …) for the products q̇_j q̇_k, j < k, and by
/// joint for the squares q̇_j².
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityProducts {
    /// β for j < k (n × n(n−1)/2; N·m per (rad/s)²).
    pub b_products: DMatrix<f64>,
    /// β for the squares (n × n).
    pub b_squares: DMatrix<f64>,
    /// η for j < k (6 × n(n−1)/2; the tool's linear then angular acceleration).
    pub h_products: DMatrix<f64>,
    /// η for the squares (6 × n).
    pub h_squares: DMatrix<f64>,
}

/// The column of the pair (j, k), j < k, in the paper's [q̇q̇] order (the analysis's
/// `velocity_pairs`).
#[must_use]
#[inline]
pub fn pair_column(n: usize, j: usize, k: usize) -> usize {
    j * n - j * (j + 1) / 2 + (k - j - 1)
}

/// Which column of the velocity-product coefficients a visit gives: the square q̇_a² or
/// the pair q̇_a q̇_b, a < b.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Product {
    /// The square of joint `a`.
    Square(usize),
    /// The pair (a, b), a < b.
    Pair(usize, usize),
}

/// The coefficients of b(q, q̇) and J̇q̇ as quadratic forms in q̇, in one pass (module docs).
#[must_use]
pub fn velocity_products(k: &Kinematics) -> VelocityProducts {
    let n = k.dof;
    let pairs = n * n.saturating_sub(1) / 2;
    let mut out = VelocityProducts {
        b_products: DMatrix::zeros(n, pairs),
        b_squares: DMatrix::zeros(n, n),
        h_products: DMatrix::zeros(6, pairs),
        h_squares: DMatrix::zeros(6, n),
    };
    visit_velocity_products(k, &mut ProductTables::default(), |product, beta, eta| {
        let (b, h, col) = match product {
            Product::Square(a) => (&mut out.b_squares, &mut out.h_squares, a),
            Product::Pair(a, b) => (
                &mut out.b_products,
                &mut out.h_products,
                pair_column(n, a, b),
            ),
        };
        for l in 0..n {
            b[(l, col)] = beta[l];
        }
        for r in 0..6 {
            h[(r, col)] = eta[r];
        }
    });
    out
}

/// The tables [`visit_velocity_products`] fills for each configuration (10 KB): I^c_m S_x,
/// S_a × S_b and ∂A/∂q. Held by the caller and reused, so that a loop over configurations
/// neither allocates nor clears them (the entries a configuration reads are the ones it
/// wrote): with the chain as Pinocchio's `Model`, this is its `Data`.
#[derive(Debug, Clone)]
pub struct ProductTables {
    f: [[Force; MAX_JOINTS]; MAX_JOINTS],
    x: [[Motion; MAX_JOINTS]; MAX_JOINTS],
    d: [[[f64; MAX_JOINTS]; MAX_JOINTS]; MAX_JOINTS],
}

impl Default for ProductTables {
    fn default() -> Self {
        Self {
            f: [[Force::default(); MAX_JOINTS]; MAX_JOINTS],
            x: [[Motion::default(); MAX_JOINTS]; MAX_JOINTS],
            d: [[[0.0; MAX_JOINTS]; MAX_JOINTS]; MAX_JOINTS],
        }
    }
}

/// [`velocity_products`] without storing them: `visit` is given each column in turn, β
/// (n entries, zero past n) and η (the tool's linear then angular acceleration), so that
/// the per-configuration figures use each column as it is made, without allocating.
pub fn visit_velocity_products(
    k: &Kinematics,
    tables: &mut ProductTables,
    mut visit: impl FnMut(Product, &[f64; MAX_JOINTS], &[f64; 6]),
) {
    // At most MAX_JOINTS, said so that the compiler drops the bounds checks.
    let n = k.dof.min(MAX_JOINTS);
    let composite = k.composite_inertias();
    let s = &k.axes;
    let ProductTables { f, x, d } = tables;
    // F[m][x] = I^c_m S_x for x ≤ m.
    for m in 0..n {
        for x in 0..=m {
            f[m][x] = composite[m].apply(s[x]);
        }
    }
    // X[a][b] = S_a × S_b for a < b.
    for a in 0..n {
        for b in a + 1..n {
            x[a][b] = s[a].cross(s[b]);
        }
    }
    // ∂A_ij/∂q_k for i ≤ j is nonzero only for k > i (joints up to i move all three
    // factors of S_iᵀ I^c_j S_j rigidly): f[j][j]·X[i][k] for i < k ≤ j (S_j and I^c_j turn
    // with joint k), f[k][j]·X[i][k] + f[k][i]·X[j][k] for j < k (only I^c_k of I^c_j
    // turns). Stored once as d[k][i][j] = ∂A_ij/∂q_k for i ≤ j and k > i; the other
    // entries are never read (they are zero, or left from an earlier configuration).
    // (Two loops over k, split where the formula changes: no branch in the innermost one.)
    for i in 0..n {
        for j in i..n {
            for kk in i + 1..=j {
                d[kk][i][j] = f[j][j].dot(x[i][kk]);
            }
            for kk in j + 1..n {
                d[kk][i][j] = f[kk][j].dot(x[i][kk]) + f[kk][i].dot(x[j][kk]);
            }
        }
    }
    let p = k.tool_in_base;
    let mut cols = [(DVec3::ZERO, DVec3::ZERO); MAX_JOINTS];
    for (c, col) in cols.iter_mut().enumerate().take(n) {
        *col = k.tool_column(c);
    }
    let mut beta = [0.0; MAX_JOINTS];
    let mut eta = [0.0; 6];
    for b in 0..n {
        for a in 0..=b {
            if a == b {
                // Γ_l,aa = ∂A_la/∂q_a − ½ ∂A_aa/∂q_l: the first term is zero unless l < a,
                // the second unless l > a.
                for l in 0..a {
                    beta[l] = d[a][l][a];
                }
                beta[a] = 0.0;
                for l in a + 1..n {
                    beta[l] = -0.5 * d[l][a][a];
                }
                let lin = cols[a].1.cross(cols[a].0);
                eta[..3].copy_from_slice(&lin.to_array());
                eta[3..].fill(0.0);
                visit(Product::Square(a), &beta, &eta);
            } else {
                let xab = x[a][b];
                // 2Γ_l,ab = ∂A_la/∂q_b + ∂A_lb/∂q_a − ∂A_ab/∂q_l: the second term is zero
                // unless l < a, the third unless l > a.
                // (∂A_la/∂q_b is d[b][l][a] for l ≤ a, d[b][a][l] above: A is symmetric.)
                for l in 0..a {
                    beta[l] = d[b][l][a] + d[a][l][b];
                }
                beta[a] = d[b][a][a];
                for l in a + 1..n {
                    beta[l] = d[b][a][l] - d[l][a][b];
                }
                let lin = xab.at_point(p) + cols[a].1.cross(cols[b].0) + cols[b].1.cross(cols[a].0);
                eta[..3].copy_from_slice(&lin.to_array());
                eta[3..].copy_from_slice(&xab.angular.to_array());
                visit(Product::Pair(a, b), &beta, &eta);
            }
        }
    }
}

/// Inverse dynamics by the recursive Newton–Euler algorithm (the reference the one-pass
/// coefficients are tested against): the torques (N·m or N) that give `qdd` at `qd` under
/// the chain's gravity, armature included.
#[must_use]
pub fn inverse_dynamics(
    chain: &SerialChain,
    k: &Kinematics,
    qd: &[f64],
    qdd: &[f64],
) -> DVector<f64> {
    let n = k.dof;
    let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
    let mut v = Motion::default();
    let mut a = Motion {
        angular: DVec3::ZERO,
        linear: -chain.gravity(),
    };
    let mut forces = [Force::default(); MAX_JOINTS];
    for i in 0..n {
        let s = k.axes[i];
        let vi = Motion {
            angular: v.angular + s.angular * at(qd, i),
            linear: v.linear + s.linear * at(qd, i),
        };
        // a_i = a_{i−1} + S_i q̈_i + v_i × S_i q̇_i.
        let sd = vi.cross(s).scaled(at(qd, i));
        a = Motion {
            angular: a.angular + s.angular * at(qdd, i) + sd.angular,
            linear: a.linear + s.linear * at(qdd, i) + sd.linear,
        };
        let inertia = k.inertias[i];
        let ia = inertia.apply(a);
        let iv = inertia.apply(vi);
        // v ×* (I v) = (ω × n + v_O × f, ω × f).
        forces[i] = Force {
            moment: ia.moment + vi.angular.cross(iv.moment) + vi.linear.cross(iv.force),
            force: ia.force + vi.angular.cross(iv.force),
        };
        v = vi;
    }
    let mut tau = DVector::zeros(n);
    let mut acc = Force::default();
    for i in (0..n).rev() {
        acc = Force {
            moment: acc.moment + forces[i].moment,
            force: acc.force + forces[i].force,
        };
        tau[i] = acc.dot(k.axes[i]) + chain.joints()[i].armature * at(qdd, i);
    }
    tau
}

/// The tool point's classical acceleration at q̈ = 0 (6 rows: m/s², then rad/s²), J̇q̇,
/// computed directly from the link velocities (the reference for [`velocity_products`]).
#[must_use]
pub fn jdot_qdot(k: &Kinematics, qd: &[f64]) -> DVector<f64> {
    let mut v = Motion::default();
    let mut a = Motion::default();
    for i in 0..k.dof {
        let s = k.axes[i];
        let rate = qd.get(i).copied().unwrap_or(0.0);
        v = Motion {
            angular: v.angular + s.angular * rate,
            linear: v.linear + s.linear * rate,
        };
        let sd = v.cross(s).scaled(rate);
        a = Motion {
            angular: a.angular + sd.angular,
            linear: a.linear + sd.linear,
        };
    }
    let p = k.tool_in_base;
    // p̈ = v̇_O + ω̇ × p + ω × ṗ.
    let lin = a.at_point(p) + v.angular.cross(v.at_point(p));
    DVector::from_fn(6, |r, _| if r < 3 { lin[r] } else { a.angular[r - 3] })
}

impl SerialChain {
    /// Validates a chain design: every number (the model's checks), and
    /// that each joint moves mass or inertia at the home configuration, so that A(q) is
    /// invertible. Here, above the model, because the second check needs the dynamics.
    ///
    /// # Errors
    /// A [`DesignError`] naming the joint (by index and name) and the field: a count outside
    /// 1..=[`MAX_JOINTS`], a number that is not finite or outside the limits of
    /// [`crate::model::planar::limits`], a zero axis, missing or empty position limits, torque at
    /// max speed above the peak, a negative mass, an unphysical inertia tensor, a task with
    /// no or repeated coordinates, a home configuration or workspace of the wrong size, a
    /// joint that moves no mass.
    pub fn try_new(design: &crate::model::chain::JointsDesign) -> Result<Self, DesignError> {
        let chain = Self::assemble(design)?;
        chain.check_moves_mass()?;
        Ok(chain)
    }

    /// Refuses a chain with a joint that moves no mass or inertia at the home configuration
    /// (its row of A(q) is zero and A is singular everywhere), naming the joint.
    fn check_moves_mass(&self) -> Result<(), DesignError> {
        let a = mass_matrix(self, &Kinematics::of(self, self.home()));
        for i in 0..self.dof() {
            let scale = a.diagonal().iter().fold(0.0f64, |m, v| m.max(v.abs()));
            // A's entries are finite for finite (checked) inputs; NaN reads as singular.
            if a[(i, i)].partial_cmp(&(1e-12 * scale)) != Some(std::cmp::Ordering::Greater)
                || scale <= 0.0
            {
                let j = &self.joints()[i];
                return Err(DesignError::Invalid {
                    field: FieldPath::from("joints").named_index(i, &j.name),
                    reason: "the joint moves no mass and no inertia (A(q) is singular): give the links it \
                             carries their inertial data, or an armature"
                        .to_owned(),
                });
            }
        }
        if a.clone().cholesky().is_none() {
            return Err(DesignError::Invalid {
                field: "joints".into(),
                reason: "the joint-space mass matrix A(q) is singular at the home configuration"
                    .to_owned(),
            });
        }
        Ok(())
    }
}

/// The one way from a design file to the chain the algorithms use: the chain's check of
/// its masses needs its dynamics, so it is here and not beside the document.
impl AnyDesign {
    /// The validated chain (a planar design written as one).
    ///
    /// # Errors
    /// The errors of [`Arm::try_new`] or [`SerialChain::try_new`].
    pub fn chain(&self) -> Result<SerialChain, DesignError> {
        match self {
            Self::Planar(d) => chain_of(&Arm::try_new(d)?),
            Self::Chain(d) => SerialChain::try_new(d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::chain::JointsDesign;

    #[test]
    fn a_turn_about_a_coordinate_axis_is_the_rodrigues_turn() {
        let rot = crate::algebra::rotation_from_rpy([0.3, -1.1, 2.0]);
        let axes = [
            DVec3::X,
            DVec3::NEG_X,
            DVec3::Y,
            DVec3::NEG_Y,
            DVec3::Z,
            DVec3::NEG_Z,
            DVec3::new(0.3, 1.0, 0.2).normalize(),
        ];
        for axis in axes {
            for angle in [0.0, 0.7, -2.9, 3.1] {
                let want = rot * DMat3::from_axis_angle(axis, angle);
                let got = turned(rot, axis, angle);
                for (a, b) in got.to_cols_array().iter().zip(want.to_cols_array()) {
                    assert!(
                        (a - b).abs() <= 4.0 * f64::EPSILON,
                        "{axis} {angle}: {a} vs {b}"
                    );
                }
            }
        }
    }

    /// A 5-joint chain with skewed axes, offsets, a prismatic joint and full inertia tensors.
    pub(crate) fn skewed() -> SerialChain {
        let text = r#"{
          "name": "skewed",
          "gravity": [0.3, -1.2, -9.81],
          "joints": [
            {"name": "j1", "type": "revolute", "origin": {"xyz": [0.1, 0.0, 0.3], "rpy": [0.0, 0.0, 0.4]},
             "axis": [0, 0, 1], "limits": [-3, 3], "armature": 0.1,
             "actuator": {"peak_torque": 80, "torque_at_max_speed": 60, "max_speed": 2},
             "link": {"name": "l1", "mass": 3.0, "com": [0.02, 0.01, 0.1],
                      "inertia": {"ixx": 0.05, "ixy": 0.002, "ixz": -0.001, "iyy": 0.04, "iyz": 0.003, "izz": 0.03}}},
            {"name": "j2", "type": "revolute", "origin": {"xyz": [0.0, 0.05, 0.2], "rpy": [1.2, -0.3, 0.2]},
             "axis": [0.3, 1, 0.2], "limits": [-2, 2],
             "actuator": {"peak_torque": 60, "torque_at_max_speed": 40, "max_speed": 2.5},
             "link": {"name": "l2", "mass": 2.5, "com": [0.2, -0.02, 0.01],
                      "inertia": {"ixx": 0.01, "ixy": -0.001, "ixz": 0.0, "iyy": 0.06, "iyz": 0.001, "izz": 0.06}}},
            {"name": "j3", "type": "prismatic", "origin": {"xyz": [0.4, 0.0, 0.0], "rpy": [0.0, 0.5, 0.0]},
             "axis": [1, 0, 0], "limits": [-0.2, 0.3],
             "actuator": {"peak_torque": 200, "torque_at_max_speed": 150, "max_speed": 0.5},
             "link": {"name": "l3", "mass": 1.5, "com": [0.1, 0.02, 0.0],
                      "inertia": {"ixx": 0.004, "iyy": 0.02, "izz": 0.02}}},
            {"name": "j4", "type": "continuous", "origin": {"xyz": [0.2, 0.0, 0.05], "rpy": [-0.7, 0.0, 0.9]},
             "axis": [0, 1, 0],
             "actuator": {"peak_torque": 20, "torque_at_max_speed": 15, "max_speed": 3},
             "link": {"name": "l4", "mass": 1.0, "com": [0.0, 0.05, 0.03],
                      "inertia": {"ixx": 0.003, "ixy": 0.0002, "iyy": 0.002, "izz": 0.003}}},
            {"name": "j5", "type": "revolute", "origin": {"xyz": [0.0, 0.1, 0.0], "rpy": [0.2, 0.3, -0.1]},
             "axis": [0, 0, -1], "limits": [-2.5, 2.5], "armature": 0.02,
             "actuator": {"peak_torque": 10, "torque_at_max_speed": 8, "max_speed": 4},
             "link": {"name": "l5", "mass": 0.5, "com": [0.01, 0.0, 0.04],
                      "inertia": {"ixx": 0.001, "iyy": 0.001, "izz": 0.0005}}}
          ],
          "tool": {"xyz": [0.0, 0.0, 0.12], "rpy": [0.1, 0.0, 0.0]},
          "task": {"coordinates": ["x", "y", "z", "rx", "ry", "rz"], "angular_weight": 0.5}
        }"#;
        SerialChain::try_new(&JointsDesign::from_json(text).unwrap()).unwrap()
    }

    const Q: [f64; 5] = [0.3, -0.8, 0.1, 1.7, -0.4];
    const QD: [f64; 5] = [1.1, -0.6, 0.3, 2.0, -1.5];

    fn tool_at(chain: &SerialChain, q: &[f64]) -> (DVec3, DMat3) {
        let k = Kinematics::of(chain, q);
        (k.tool_in_base, k.tool_rotation)
    }

    #[test]
    fn mass_matrix_columns_equal_inverse_dynamics_of_unit_accelerations() {
        let c = skewed();
        let k = Kinematics::of(&c, &Q);
        let a = mass_matrix(&c, &k);
        let g = inverse_dynamics(&c, &k, &[], &[]);
        for j in 0..5 {
            let mut e = [0.0; 5];
            e[j] = 1.0;
            let col = inverse_dynamics(&c, &k, &[], &e) - &g;
            for i in 0..5 {
                assert!(
                    (a[(i, j)] - col[i]).abs() < 1e-13,
                    "A[{i},{j}] {} vs {}",
                    a[(i, j)],
                    col[i]
                );
            }
        }
        assert!((gravity_torque(&c, &k) - g).abs().max() < 1e-13);
    }

    #[test]
    fn gravity_is_the_gradient_of_potential_energy() {
        let c = skewed();
        let potential = |q: &[f64]| {
            let k = Kinematics::of(&c, q);
            (0..5)
                .map(|i| -k.inertias[i].first_moment.dot(c.gravity()))
                .sum::<f64>()
        };
        let g = gravity_torque(&c, &Kinematics::of(&c, &Q));
        let h = 1e-6;
        for i in 0..5 {
            let (mut qp, mut qm) = (Q, Q);
            qp[i] += h;
            qm[i] -= h;
            let fd = (potential(&qp) - potential(&qm)) / (2.0 * h);
            assert!((g[i] - fd).abs() < 1e-7, "g[{i}] {} vs {fd}", g[i]);
        }
    }

    #[test]
    fn jacobian_matches_finite_differences_of_the_tool_pose() {
        let c = skewed();
        let j = jacobian(&Kinematics::of(&c, &Q));
        let h = 1e-6;
        for col in 0..5 {
            let (mut qp, mut qm) = (Q, Q);
            qp[col] += h;
            qm[col] -= h;
            let (pp, rp) = tool_at(&c, &qp);
            let (pm, rm) = tool_at(&c, &qm);
            let dp = (pp - pm) / (2.0 * h);
            // ω from Ṙ Rᵀ (skew-symmetric).
            let (_, r0) = tool_at(&c, &Q);
            let w = ((rp - rm) * (1.0 / (2.0 * h))) * r0.transpose();
            let omega = DVec3::new(w.y_axis.z, w.z_axis.x, w.x_axis.y);
            for r in 0..3 {
                assert!((j[(r, col)] - dp[r]).abs() < 1e-8, "J[{r},{col}]");
                assert!(
                    (j[(r + 3, col)] - omega[r]).abs() < 1e-8,
                    "J[{},{col}]",
                    r + 3
                );
            }
        }
    }

    #[test]
    fn jdot_qdot_is_the_derivative_of_j_along_qd() {
        let c = skewed();
        let dt = 1e-6;
        let at = |t: f64| {
            let q: Vec<f64> = Q.iter().zip(&QD).map(|(a, b)| a + t * b).collect();
            jacobian(&Kinematics::of(&c, &q))
        };
        let fd = (at(dt) - at(-dt)) / (2.0 * dt) * DVector::from_row_slice(&QD);
        let h = jdot_qdot(&Kinematics::of(&c, &Q), &QD);
        assert!((h - fd).abs().max() < 1e-7);
    }

    #[test]
    fn one_pass_coefficients_rebuild_newton_euler_and_jdot_qdot() {
        let c = skewed();
        let k = Kinematics::of(&c, &Q);
        let vp = velocity_products(&k);
        let g = inverse_dynamics(&c, &k, &[], &[]);
        for qd in [QD, [0.2, 1.3, -0.7, 0.0, 2.2]] {
            let b = inverse_dynamics(&c, &k, &qd, &[]) - &g;
            let pairs: Vec<f64> = crate::analysis::operational::velocity_pairs(5)
                .map(|(i, j)| qd[i] * qd[j])
                .collect();
            let squares: Vec<f64> = qd.iter().map(|v| v * v).collect();
            let (pv, sv) = (DVector::from_vec(pairs), DVector::from_vec(squares));
            let rebuilt = &vp.b_products * &pv + &vp.b_squares * &sv;
            assert!(
                (&b - rebuilt).abs().max() < 1e-12 * b.abs().max().max(1.0),
                "{b} "
            );
            let h = jdot_qdot(&k, &qd);
            let rebuilt_h = &vp.h_products * &pv + &vp.h_squares * &sv;
            assert!((&h - rebuilt_h).abs().max() < 1e-12 * h.abs().max().max(1.0));
        }
    }

    #[test]
    fn coefficients_are_the_christoffel_symbols_of_finite_difference_a() {
        let c = skewed();
        let n = 5;
        let h = 1e-6;
        let d_a: Vec<DMatrix<f64>> = (0..n)
            .map(|k| {
                let (mut qp, mut qm) = (Q, Q);
                qp[k] += h;
                qm[k] -= h;
                (mass_matrix(&c, &Kinematics::of(&c, &qp))
                    - mass_matrix(&c, &Kinematics::of(&c, &qm)))
                    / (2.0 * h)
            })
            .collect();
        let vp = velocity_products(&Kinematics::of(&c, &Q));
        let gamma =
            |i: usize, j: usize, k: usize| 0.5 * (d_a[k][(i, j)] + d_a[j][(i, k)] - d_a[i][(j, k)]);
        for l in 0..n {
            for j in 0..n {
                assert!((vp.b_squares[(l, j)] - gamma(l, j, j)).abs() < 1e-7);
                for k in j + 1..n {
                    let col = pair_column(n, j, k);
                    assert!((vp.b_products[(l, col)] - 2.0 * gamma(l, j, k)).abs() < 1e-7);
                }
            }
        }
    }
}
