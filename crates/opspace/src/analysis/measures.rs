//! What the paper argues against, and the static counterpart of its acceleration polytope:
//! the ellipsoid measures (Yoshikawa's dynamic manipulability ellipsoid, Asada's
//! generalised inertia ellipsoid) beside the polytopes, and the force polytope of eq. 16.
//!
//! - The **dynamic manipulability ellipsoid** of E·L (L the diagonal of the available
//!   half-ranges, the polytope's γ) is the image of the unit ball of normalised torques:
//!   its semi-axes are E·L's singular values and its axes the left singular vectors. For
//!   the zero-velocity set E·L is E0 itself. Its smallest semi-axis σ_min is the radius of
//!   the largest ball inside the ellipsoid, and since the unit ball lies inside the unit
//!   box, which lies inside the ball of radius √n, σ_min ≤ r ≤ √n σ_min for the polytope's
//!   inscribed radius r: the ellipsoid can misjudge r by up to √n, and can rank two
//!   configurations in the opposite order.
//! - Asada's **generalised inertia ellipsoid** is {x : xᵀ Λ x ≤ 1}: semi-axes 1/√λ_i(Λ)
//!   along Λ's eigenvectors (shape only: the scale is that of xᵀΛx = 1, in m/s per √J).
//! - The **force polytope** (eq. 16) is the set of static tool forces the actuators can hold
//!   against gravity, {F : Γ̲0 ≤ Jᵀ F + g ≤ Γ̄0}, an intersection of 2n half-spaces; its
//!   origin-centred inscribed radius, the isotropic force, is the distance to the nearest
//!   plane, min_i min(Γ̄0_i − g_i, g_i − Γ̲0_i)/‖J_i‖ over the joints whose column J_i is
//!   not zero (0 where gravity alone saturates a joint).

use nalgebra::{DMatrix, DVector};

use crate::model::planar::TorqueLimits;

/// An ellipsoid centred at the origin: semi-axes, largest first, and the unit axis of each.
#[derive(Debug, Clone, PartialEq)]
pub struct Ellipsoid {
    /// Semi-axes (descending).
    pub semi_axes: Vec<f64>,
    /// The unit axis of each semi-axis (m entries each).
    pub axes: Vec<Vec<f64>>,
}

impl Ellipsoid {
    /// The smallest semi-axis (0 for an empty ellipsoid).
    #[must_use]
    pub fn smallest(&self) -> f64 {
        self.semi_axes.last().copied().unwrap_or(0.0)
    }
}

/// Yoshikawa's dynamic manipulability ellipsoid of `m` (E·L, m × n): semi-axes its
/// singular values (the smallest 0 where n < m), axes its left singular vectors. `None` for
/// a matrix that is not finite.
#[must_use]
pub fn manipulability_ellipsoid(m: &DMatrix<f64>) -> Option<Ellipsoid> {
    if !m.iter().all(|v| v.is_finite()) || m.nrows() == 0 {
        return None;
    }
    let rows = m.nrows();
    // The Gram matrix M Mᵀ (rows × rows, at most 6 × 6): its eigenvectors are the left
    // singular vectors and its eigenvalues the squared singular values, including the zero
    // ones where M has fewer columns than rows.
    let svd = m.clone().svd(true, false);
    let u = svd.u?;
    let mut pairs: Vec<(f64, Vec<f64>)> = (0..svd.singular_values.len())
        .map(|k| {
            (
                svd.singular_values[k],
                u.column(k).iter().copied().collect(),
            )
        })
        .collect();
    // A wide matrix has rows singular values; a tall one fewer: the missing axes are the
    // orthogonal complement, with semi-axis 0.
    if pairs.len() < rows {
        let full = (m * m.transpose()).symmetric_eigen();
        let mut order: Vec<usize> = (0..rows).collect();
        order.sort_by(|&a, &b| full.eigenvalues[a].total_cmp(&full.eigenvalues[b]));
        for &k in order.iter().take(rows - pairs.len()) {
            pairs.push((0.0, full.eigenvectors.column(k).iter().copied().collect()));
        }
    }
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    Some(Ellipsoid {
        semi_axes: pairs.iter().map(|p| p.0.max(0.0)).collect(),
        axes: pairs.into_iter().map(|p| p.1).collect(),
    })
}

/// Asada's generalised inertia ellipsoid of `lambda` (Λ, m × m, symmetric positive
/// definite): {x : xᵀ Λ x ≤ 1}, semi-axes 1/√λ_i along the eigenvectors. `None` unless Λ is
/// finite and positive definite.
#[must_use]
pub fn inertia_ellipsoid(lambda: &DMatrix<f64>) -> Option<Ellipsoid> {
    if !lambda.is_square() || !lambda.iter().all(|v| v.is_finite()) {
        return None;
    }
    let eig = lambda.clone().symmetric_eigen();
    if !eig.eigenvalues.iter().all(|&v| v > 0.0) {
        return None;
    }
    let mut pairs: Vec<(f64, Vec<f64>)> = (0..eig.eigenvalues.len())
        .map(|k| {
            (
                1.0 / eig.eigenvalues[k].sqrt(),
                eig.eigenvectors.column(k).iter().copied().collect(),
            )
        })
        .collect();
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    Some(Ellipsoid {
        semi_axes: pairs.iter().map(|p| p.0).collect(),
        axes: pairs.into_iter().map(|p| p.1).collect(),
    })
}

/// The force polytope of eq. 16 at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcePolytope {
    /// The isotropic force: the radius of the largest origin-centred ball inside (N, or
    /// N·m for angular rows); 0 where the origin is not inside.
    pub iso_force: f64,
    /// The unit direction in which that ball touches the polytope.
    pub direction: Vec<f64>,
    /// Its vertices for m = 2 (counter-clockwise) and m = 3 (unordered); empty otherwise
    /// or where the set is empty or unbounded (a direction no joint resists).
    pub vertices: Vec<Vec<f64>>,
    /// Its edges, as pairs of indices into `vertices`: two vertices on two common planes
    /// (m = 3), or consecutive ones (m = 2).
    pub edges: Vec<[usize; 2]>,
}

/// The half-spaces aᵀF ≤ b of {F : Γ̲ ≤ JᵀF + g ≤ Γ̄}: two per joint with a nonzero column.
fn half_spaces(
    j: &DMatrix<f64>,
    g: &DVector<f64>,
    limits: &[TorqueLimits],
) -> Vec<(Vec<f64>, f64)> {
    let mut out = Vec::new();
    for (i, lim) in limits.iter().enumerate().take(j.ncols()) {
        let a: Vec<f64> = j.column(i).iter().copied().collect();
        if a.iter().all(|v| *v == 0.0) {
            continue;
        }
        out.push((a.clone(), lim.max - g[i]));
        out.push((a.iter().map(|v| -v).collect(), g[i] - lim.min));
    }
    out
}

/// The isotropic force from the lengths of J's columns, the gravity torque and the
/// zero-speed limits, joint by joint: min_i min(Γ̄_i − g_i, g_i − Γ̲_i)/‖J_i‖ over the
/// joints whose column is not zero; 0 where gravity alone saturates a joint or where no
/// joint bounds the set. What the maps hold, equal to [`force_polytope`]'s radius.
#[must_use]
pub fn iso_force(column_lengths: &[f64], g: &[f64], limits: &[TorqueLimits]) -> f64 {
    let mut iso = f64::INFINITY;
    for ((len, g), lim) in column_lengths.iter().zip(g).zip(limits) {
        let margin = (lim.max - g).min(g - lim.min);
        if margin < 0.0 {
            return 0.0;
        }
        if *len > 0.0 {
            iso = iso.min(margin / len);
        }
    }
    if iso.is_finite() {
        iso
    } else {
        0.0
    }
}

/// The lengths of the columns of `j`.
#[must_use]
pub fn column_lengths(j: &DMatrix<f64>) -> Vec<f64> {
    j.column_iter().map(|c| c.norm()).collect()
}

/// The force polytope {F : Γ̲ ≤ Jᵀ F + g ≤ Γ̄} of the task Jacobian `j` (m × n), gravity
/// torque `g` and the actuators' zero-speed limits.
#[must_use]
pub fn force_polytope(
    j: &DMatrix<f64>,
    g: &DVector<f64>,
    limits: &[TorqueLimits],
) -> ForcePolytope {
    let m = j.nrows();
    let planes = half_spaces(j, g, limits);
    // A joint that gravity alone saturates (its column zero) leaves no static force at all.
    let gravity_saturates = limits
        .iter()
        .enumerate()
        .take(j.ncols())
        .any(|(i, l)| g[i] > l.max || g[i] < l.min);
    let mut iso = f64::INFINITY;
    let mut direction = vec![0.0; m];
    for (a, b) in &planes {
        let len = a.iter().map(|v| v * v).sum::<f64>().sqrt();
        let d = b / len;
        if d < iso {
            iso = d;
            direction = a.iter().map(|v| v / len).collect();
        }
    }
    if gravity_saturates || !iso.is_finite() || iso < 0.0 {
        iso = 0.0;
    }
    let vertices = if (m == 2 || m == 3) && !gravity_saturates && bounded(j) {
        vertices_of(&planes, m)
    } else {
        Vec::new()
    };
    let edges = edges_of(&planes, &vertices, m);
    ForcePolytope {
        iso_force: iso,
        direction,
        vertices,
        edges,
    }
}

/// The edges of the polytope with these `vertices`: for m = 2 consecutive vertices, for
/// m = 3 the pairs on two common planes (a plane is active where a vertex is within the
/// enumeration's tolerance of it).
fn edges_of(planes: &[(Vec<f64>, f64)], vertices: &[Vec<f64>], m: usize) -> Vec<[usize; 2]> {
    let n = vertices.len();
    if m == 2 {
        return (0..n).filter(|_| n > 1).map(|i| [i, (i + 1) % n]).collect();
    }
    let active: Vec<Vec<usize>> = vertices
        .iter()
        .map(|x| {
            let t = 1e-9 * norm(x).max(1.0);
            planes
                .iter()
                .enumerate()
                .filter(|(_, (a, b))| {
                    ((a.iter().zip(x).map(|(p, q)| p * q).sum::<f64>() - b) / norm(a)).abs() <= t
                })
                .map(|(k, _)| k)
                .collect()
        })
        .collect();
    let mut out = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let shared = active[i].iter().filter(|k| active[j].contains(k)).count();
            if shared >= 2 {
                out.push([i, j]);
            }
        }
    }
    out
}

/// Whether J has full row rank (every direction of F meets some joint's resistance).
fn bounded(j: &DMatrix<f64>) -> bool {
    let s = j.clone().svd(false, false).singular_values;
    let max = s.iter().copied().fold(0.0, f64::max);
    s.len() >= j.nrows() && s.iter().all(|&v| v > 1e-12 * max) && max > 0.0
}

/// The vertices of ∩ {aᵀx ≤ b} in m = 2 or 3 dimensions, by enumeration of the m-subsets of
/// the planes (at most C(16, 3) = 560 for n = 8): each nonsingular subset's intersection
/// point, kept if it satisfies every plane; duplicates merged. For m = 2 ordered
/// counter-clockwise.
fn vertices_of(planes: &[(Vec<f64>, f64)], m: usize) -> Vec<Vec<f64>> {
    // Tolerances relative to the point's own size (a plane of a joint with a tiny lever
    // arm lies far out, so the planes' distances set no useful scale), at least the nearest
    // plane's distance.
    let nearest = planes
        .iter()
        .map(|(a, b)| b.abs() / norm(a))
        .fold(f64::INFINITY, f64::min);
    let nearest = if nearest.is_finite() && nearest > 0.0 {
        nearest
    } else {
        1.0
    };
    let tol = |x: &[f64]| 1e-9 * norm(x).max(nearest);
    let mut out: Vec<Vec<f64>> = Vec::new();
    let mut push = |x: Vec<f64>| {
        let t = tol(&x);
        let inside = planes
            .iter()
            .all(|(a, b)| (a.iter().zip(&x).map(|(p, q)| p * q).sum::<f64>() - b) / norm(a) <= t);
        if inside
            && !out
                .iter()
                .any(|y| y.iter().zip(&x).all(|(p, q)| (p - q).abs() <= t))
        {
            out.push(x);
        }
    };
    let k = planes.len();
    if m == 2 {
        for p in 0..k {
            for q in p + 1..k {
                let (a, b) = (&planes[p], &planes[q]);
                let det = a.0[0] * b.0[1] - a.0[1] * b.0[0];
                if det.abs() <= 1e-12 * norm(&a.0) * norm(&b.0) {
                    continue;
                }
                push(vec![
                    (a.1 * b.0[1] - a.0[1] * b.1) / det,
                    (a.0[0] * b.1 - a.1 * b.0[0]) / det,
                ]);
            }
        }
        let c = out
            .iter()
            .fold([0.0, 0.0], |s, v| [s[0] + v[0], s[1] + v[1]]);
        let c = [
            c[0] / out.len().max(1) as f64,
            c[1] / out.len().max(1) as f64,
        ];
        out.sort_by(|u, v| {
            (u[1] - c[1])
                .atan2(u[0] - c[0])
                .total_cmp(&(v[1] - c[1]).atan2(v[0] - c[0]))
        });
    } else {
        for p in 0..k {
            for q in p + 1..k {
                for r in q + 1..k {
                    let rows = [&planes[p], &planes[q], &planes[r]];
                    let mat = nalgebra::Matrix3::from_fn(|i, j| rows[i].0[j]);
                    let scale = rows.iter().map(|x| norm(&x.0)).product::<f64>();
                    if mat.determinant().abs() <= 1e-12 * scale {
                        continue;
                    }
                    let rhs = nalgebra::Vector3::new(rows[0].1, rows[1].1, rows[2].1);
                    if let Some(x) = mat.lu().solve(&rhs) {
                        push(vec![x[0], x[1], x[2]]);
                    }
                }
            }
        }
    }
    out
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Everything of this module at one configuration: what `eval` prints and the explorer
/// shows beside the polytopes, computed once per configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Measures {
    /// The manipulability ellipsoid of E0.
    pub manipulability_zero: Option<Ellipsoid>,
    /// The manipulability ellipsoid of Ev (`None` at a singular configuration).
    pub manipulability_max_speed: Option<Ellipsoid>,
    /// The inertia ellipsoid of Λ (`None` at a singular configuration).
    pub inertia: Option<Ellipsoid>,
    /// The force polytope of the task's J.
    pub force: ForcePolytope,
}

impl Measures {
    /// The measures of one configuration: E0, Ev and Λ of its analysis, the task's J, g and
    /// the actuators' zero-speed limits.
    #[must_use]
    pub fn of(
        e_zero: &DMatrix<f64>,
        e_max_speed: Option<&DMatrix<f64>>,
        lambda: Option<&DMatrix<f64>>,
        jacobian: &DMatrix<f64>,
        gravity_torque: &DVector<f64>,
        limits: &[TorqueLimits],
    ) -> Self {
        Self {
            manipulability_zero: manipulability_ellipsoid(e_zero),
            manipulability_max_speed: e_max_speed.and_then(manipulability_ellipsoid),
            inertia: lambda.and_then(inertia_ellipsoid),
            force: force_polytope(jacobian, gravity_torque, limits),
        }
    }

    /// σ_min of E0, the ellipsoid's measure beside r0.
    #[must_use]
    pub fn sigma_min_zero(&self) -> Option<f64> {
        self.manipulability_zero.as_ref().map(Ellipsoid::smallest)
    }

    /// σ_min of Ev.
    #[must_use]
    pub fn sigma_min_max_speed(&self) -> Option<f64> {
        self.manipulability_max_speed
            .as_ref()
            .map(Ellipsoid::smallest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// J of a planar 3R arm with unit links (rows x, y).
    fn jacobian_3r(q: [f64; 3]) -> DMatrix<f64> {
        let a = [q[0], q[0] + q[1], q[0] + q[1] + q[2]];
        DMatrix::from_fn(2, 3, |r, c| {
            (c..3)
                .map(|k| if r == 0 { -a[k].sin() } else { a[k].cos() })
                .sum()
        })
    }

    #[test]
    fn the_ellipsoid_and_the_polytope_rank_two_3r_configurations_in_opposite_order() {
        // The example: E = J, a unit rate box.
        let first = jacobian_3r([0.0, -0.819, -2.733]);
        let second = jacobian_3r([0.0, -0.133, -0.400]);
        let s1 = manipulability_ellipsoid(&first).unwrap().smallest();
        let s2 = manipulability_ellipsoid(&second).unwrap().smallest();
        let r1 = crate::analysis::polytope::inscribed_ball(&first).radius;
        let r2 = crate::analysis::polytope::inscribed_ball(&second).radius;
        assert!((s1 - 0.396).abs() < 2e-3, "σ_min {s1}");
        assert!((r1 - 0.400).abs() < 2e-3, "r {r1}");
        assert!((s2 - 0.321).abs() < 2e-3, "σ_min {s2}");
        assert!((r2 - 0.526).abs() < 2e-3, "r {r2}");
        assert!(s1 > s2 && r1 < r2, "opposite order");
        for (s, r) in [(s1, r1), (s2, r2)] {
            assert!(s <= r * (1.0 + 1e-12) && r <= 3f64.sqrt() * s * (1.0 + 1e-12));
        }
    }

    #[test]
    fn ellipsoid_axes_are_the_svd_and_the_inertia_ellipsoid_inverts_lambda() {
        let m = DMatrix::from_row_slice(
            3,
            4,
            &[1.0, 2.0, 0.5, -1.0, 0.3, -0.7, 2.0, 0.1, 0.0, 1.0, 1.0, 1.0],
        );
        let e = manipulability_ellipsoid(&m).unwrap();
        // M Mᵀ u_k = σ_k² u_k for each axis.
        let g = &m * m.transpose();
        for (s, u) in e.semi_axes.iter().zip(&e.axes) {
            let u = DVector::from_column_slice(u);
            assert!((&g * &u - &u * (s * s)).norm() <= 1e-12 * g.norm());
            assert!((u.norm() - 1.0).abs() < 1e-12);
        }
        assert!(e.semi_axes.windows(2).all(|w| w[0] >= w[1]));
        // A tall matrix: the missing semi-axis is 0, its axis orthogonal to the columns.
        let tall = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        let t = manipulability_ellipsoid(&tall).unwrap();
        assert_eq!(t.semi_axes.len(), 3);
        assert!(t.smallest().abs() < 1e-15 && t.axes[2][2].abs() > 1.0 - 1e-12);
        let lambda = DMatrix::from_row_slice(2, 2, &[4.0, 1.0, 1.0, 2.0]);
        let i = inertia_ellipsoid(&lambda).unwrap();
        for (s, u) in i.semi_axes.iter().zip(&i.axes) {
            let u = DVector::from_column_slice(u) * *s;
            // Each semi-axis ends on xᵀΛx = 1.
            assert!(((u.transpose() * &lambda * &u)[0] - 1.0).abs() < 1e-12);
        }
        assert!(
            inertia_ellipsoid(&DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0])).is_none()
        );
    }

    /// The force polygon by clipping a large square with each half-plane (Sutherland–
    /// Hodgman): an algorithm independent of the enumeration.
    fn clipped(planes: &[(Vec<f64>, f64)]) -> Vec<[f64; 2]> {
        let big = 1e6;
        let mut poly = vec![[-big, -big], [big, -big], [big, big], [-big, big]];
        for (a, b) in planes {
            let f = |p: &[f64; 2]| a[0] * p[0] + a[1] * p[1] - b;
            let mut next = Vec::new();
            for i in 0..poly.len() {
                let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
                let (fp, fq) = (f(&p), f(&q));
                if fp <= 0.0 {
                    next.push(p);
                }
                if (fp < 0.0) != (fq < 0.0) && fp != fq {
                    let t = fp / (fp - fq);
                    next.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
                }
            }
            poly = next;
        }
        poly
    }

    #[test]
    fn force_polytope_vertices_match_clipping_and_its_radius_the_closed_form() {
        let mut state = 5u64;
        let mut rand = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for n in [2usize, 3, 5] {
            for _ in 0..20 {
                let j = DMatrix::from_fn(2, n, |_, _| rand());
                let g = DVector::from_fn(n, |_, _| 3.0 * rand());
                let limits: Vec<TorqueLimits> = (0..n)
                    .map(|_| TorqueLimits::symmetric(5.0 + 5.0 * rand().abs()))
                    .collect();
                let p = force_polytope(&j, &g, &limits);
                // The closed form: min_i (Γ̄_i − |g_i|) / ‖J_i‖ (symmetric limits).
                let want = (0..n)
                    .map(|i| (limits[i].max - g[i].abs()) / j.column(i).norm())
                    .fold(f64::INFINITY, f64::min)
                    .max(0.0);
                assert!((p.iso_force - want).abs() <= 1e-12 * want.max(1.0));
                let per_joint = iso_force(&column_lengths(&j), g.as_slice(), &limits);
                assert!((per_joint - p.iso_force).abs() <= 1e-12 * want.max(1.0));
                let reference = clipped(&half_spaces(&j, &g, &limits));
                // Every clipped corner is a vertex, and the other way round.
                let close = |a: &[f64], b: &[f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-7;
                for c in &reference {
                    assert!(
                        p.vertices.iter().any(|v| close(v, c)),
                        "{c:?} not in {:?}",
                        p.vertices
                    );
                }
                for v in &p.vertices {
                    assert!(reference.iter().any(|c| close(v, c)), "{v:?}");
                }
                // Counter-clockwise: positive signed area.
                let area: f64 = (0..p.vertices.len())
                    .map(|i| {
                        let (a, b) = (&p.vertices[i], &p.vertices[(i + 1) % p.vertices.len()]);
                        a[0] * b[1] - a[1] * b[0]
                    })
                    .sum();
                assert!(area > 0.0);
            }
        }
        // Three rows, one joint with a tiny lever arm (as the Panda's wrist at its tool):
        // every vertex meets three planes and satisfies all of them, and the vertices'
        // hull holds the isotropic ball (its support in every direction reaches r).
        let mut j = DMatrix::from_fn(3, 5, |_, _| rand());
        j.column_mut(4).scale_mut(1e-9);
        let g = DVector::from_fn(5, |_, _| rand());
        let limits = vec![TorqueLimits::symmetric(10.0); 5];
        let p = force_polytope(&j, &g, &limits);
        assert!(p.vertices.len() >= 8, "{}", p.vertices.len());
        for _ in 0..200 {
            let u = DVector::from_fn(3, |_, _| rand()).normalize();
            let support = p
                .vertices
                .iter()
                .map(|v| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>())
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(
                support >= p.iso_force * (1.0 - 1e-9),
                "{support} < {}",
                p.iso_force
            );
        }
        // Each vertex of a 3-D polytope has at least three edges, and every edge joins two.
        for v in 0..p.vertices.len() {
            let degree = p.edges.iter().filter(|e| e.contains(&v)).count();
            assert!(degree >= 3, "vertex {v} has {degree} edges");
        }
        let j = DMatrix::from_fn(3, 4, |_, _| rand());
        let g = DVector::from_fn(4, |_, _| rand());
        let limits = vec![TorqueLimits::symmetric(10.0); 4];
        let p = force_polytope(&j, &g, &limits);
        let planes = half_spaces(&j, &g, &limits);
        assert!(p.vertices.len() >= 4);
        for v in &p.vertices {
            let active = planes
                .iter()
                .filter(|(a, b)| {
                    (a.iter().zip(v).map(|(x, y)| x * y).sum::<f64>() - b).abs() < 1e-8
                })
                .count();
            assert!(active >= 3, "{v:?}");
        }
        // Gravity beyond a joint's limit: no static force at all.
        let weak = vec![TorqueLimits::symmetric(0.1); 4];
        let g = DVector::from_element(4, 1.0);
        let p = force_polytope(&j, &g, &weak);
        assert_eq!(p.iso_force, 0.0);
        assert!(p.vertices.is_empty());
    }
}
