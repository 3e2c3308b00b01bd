//! Acceleration polytopes D_a0 = E0·[−1, 1]ⁿ and D_av = Ev·[−1, 1]ⁿ (eqs. 21, 25), the
//! gravity-biased set of Fig. 3, and the minimum available isotropic acceleration:
//! the radius of the largest origin-centred ball inside the polytope (Figs. 4, 7).
//!
//! M·[−1, 1]ⁿ is a zonotope with generators the columns e_i of M. Its support function
//! is h(u) = Σ_i |uᵀe_i|; each facet normal u gives the facet's distance h(u) from the
//! origin, so the inscribed radius is min over facet normals of h(u). For m = 2 the
//! facet normals are the unit normals of the generators, for m = 3 the unit cross
//! products of generator pairs. This is exact for any n (parallelogram or zonotope).

use nalgebra::DMatrix;
use serde::Serialize;

/// The largest origin-centred ball inside a polytope.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InscribedBall {
    /// Radius (m/s², weighted for m = 3): the minimum available isotropic acceleration.
    pub radius: f64,
    /// Unit direction (m entries) to where the ball touches the nearest facet.
    pub direction: Vec<f64>,
}

/// Relative size below which a projection or a cross product counts as zero: relative to
/// the lengths of the generators it is made of, never to the largest generator, so that a
/// generator 1e15 times shorter than another still bounds the polytope (rounding leaves
/// about 1e-16 of a generator's length where the exact value is 0).
const TINY: f64 = 1e-12;

/// Column i of M as a slice (nalgebra stores matrices column by column).
fn column(m: &DMatrix<f64>, i: usize) -> &[f64] {
    let rows = m.nrows();
    &m.as_slice()[i * rows..(i + 1) * rows]
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn cross(a: &[f64], b: &[f64]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The lengths of M's columns (at most [`crate::design::MAX_JOINTS`] of them, on the stack).
fn column_lengths(m: &DMatrix<f64>) -> [f64; crate::design::MAX_JOINTS] {
    let mut len = [0.0; crate::design::MAX_JOINTS];
    for (i, l) in len.iter_mut().enumerate().take(m.ncols()) {
        *l = dot(column(m, i), column(m, i)).sqrt();
    }
    len
}

/// Calls `f` with each unit facet normal of M·[−1, 1]ⁿ (m entries), without allocating:
/// this runs twice for every configuration of a map. A generator of length 0 has no
/// normal; for m = 3 a pair spans a facet unless |m_i × m_j| ≤ [`TINY`]·|m_i|·|m_j|
/// (parallel to rounding).
fn for_each_facet_normal(m: &DMatrix<f64>, len: &[f64], mut f: impl FnMut(&[f64])) {
    match m.nrows() {
        2 => {
            for i in 0..m.ncols() {
                let e = column(m, i);
                if len[i] > 0.0 {
                    f(&[-e[1] / len[i], e[0] / len[i]]);
                }
            }
        }
        3 => {
            for i in 0..m.ncols() {
                for j in i + 1..m.ncols() {
                    let c = cross(column(m, i), column(m, j));
                    let c_len = dot(&c, &c).sqrt();
                    if c_len > TINY * len[i] * len[j] {
                        f(&[c[0] / c_len, c[1] / c_len, c[2] / c_len]);
                    }
                }
            }
        }
        _ => {}
    }
}

/// The support function h(u) = Σ_i |uᵀ m_i| of M·[−1, 1]ⁿ.
#[must_use]
pub fn support(m: &DMatrix<f64>, u: &[f64]) -> f64 {
    (0..m.ncols()).map(|i| dot(u, column(m, i)).abs()).sum()
}

/// h(u) for a facet normal u, with each term |uᵀm_i| ≤ [`TINY`]·|m_i| taken as the exact 0
/// it is up to rounding (m_i lies in the facet's plane).
fn facet_distance(m: &DMatrix<f64>, len: &[f64], u: &[f64]) -> f64 {
    (0..m.ncols())
        .map(|i| {
            let t = dot(u, column(m, i)).abs();
            if t > TINY * len[i] {
                t
            } else {
                0.0
            }
        })
        .sum()
}

/// The radius and touching direction of the largest origin-centred ball inside
/// M·[−1, 1]ⁿ (M has 2 or 3 rows). Radius 0 when M has rank < m: every facet then
/// contains all generators, and each term of its distance is zero by the test of
/// [`TINY`], relative to that generator's own length.
///
/// # Examples
/// ```
/// use nalgebra::DMatrix;
/// // For n = m the radius is min_i 1/‖row_i(M⁻¹)‖.
/// let m = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 0.0, 1.0]);
/// let ball = opspace::polytope::inscribed_ball(&m);
/// let inv = m.try_inverse().unwrap();
/// let want = (0..2).map(|i| 1.0 / inv.row(i).norm()).fold(f64::INFINITY, f64::min);
/// assert!((ball.radius - want).abs() < 1e-12);
/// ```
#[must_use]
pub fn inscribed_ball(m: &DMatrix<f64>) -> InscribedBall {
    let dim = m.nrows();
    let len = column_lengths(m);
    let mut radius = f64::INFINITY;
    let mut best = [1.0, 0.0, 0.0];
    for_each_facet_normal(m, &len, |u| {
        let h = facet_distance(m, &len, u);
        if h < radius {
            radius = h;
            best[..u.len()].copy_from_slice(u);
        }
    });
    // No facet: all generators zero (or, for m = 3, all parallel).
    if !radius.is_finite() {
        radius = 0.0;
    }
    let mut direction = best[..dim.min(3)].to_vec();
    direction.resize(dim, 0.0);
    InscribedBall { radius, direction }
}

/// The vertices of the planar zonotope `center` + M·[−1, 1]ⁿ (M is 2 × n), counter-clockwise,
/// starting from the vertex with all generators (turned into the upper half-plane) at −1.
/// Parallel generators are merged, so no vertex is repeated; a degenerate zonotope gives
/// its two end points (or the centre alone).
#[must_use]
pub fn zonotope_vertices_2d(m: &DMatrix<f64>, center: [f64; 2]) -> Vec<[f64; 2]> {
    let mut gens: Vec<(f64, [f64; 2])> = Vec::new();
    for i in 0..m.ncols() {
        let (mut x, mut y) = (m[(0, i)], m[(1, i)]);
        if x == 0.0 && y == 0.0 {
            continue;
        }
        if y < 0.0 || (y == 0.0 && x < 0.0) {
            x = -x;
            y = -y;
        }
        let angle = y.atan2(x);
        if let Some(g) = gens.iter_mut().find(|(a, _)| (a - angle).abs() < 1e-12) {
            g.1 = [g.1[0] + x, g.1[1] + y];
        } else {
            gens.push((angle, [x, y]));
        }
    }
    if gens.is_empty() {
        return vec![center];
    }
    gens.sort_by(|a, b| a.0.total_cmp(&b.0));
    let sum = gens
        .iter()
        .fold([0.0, 0.0], |s, (_, g)| [s[0] + g[0], s[1] + g[1]]);
    let mut v = [center[0] - sum[0], center[1] - sum[1]];
    let mut out = Vec::with_capacity(2 * gens.len());
    for (_, g) in &gens {
        out.push(v);
        v = [v[0] + 2.0 * g[0], v[1] + 2.0 * g[1]];
    }
    if gens.len() == 1 {
        out.push(v);
        return out;
    }
    for (_, g) in &gens {
        out.push(v);
        v = [v[0] - 2.0 * g[0], v[1] - 2.0 * g[1]];
    }
    out
}

/// The vertices of the 3-D zonotope M·[−1, 1]ⁿ (M is 3 × n), without order: for every
/// facet normal u (a generator pair i, j), the points Σ_k sign(uᵀm_k) m_k ± m_i ± m_j.
#[must_use]
pub fn zonotope_vertices_3d(m: &DMatrix<f64>) -> Vec<[f64; 3]> {
    let n = m.ncols();
    let len = column_lengths(m);
    let scale = len.iter().copied().fold(0.0, f64::max);
    let mut out: Vec<[f64; 3]> = Vec::new();
    let push = |out: &mut Vec<[f64; 3]>, p: [f64; 3]| {
        let tol = 1e-9 * scale.max(1e-300);
        if !out.iter().any(|q| {
            (q[0] - p[0]).abs() < tol && (q[1] - p[1]).abs() < tol && (q[2] - p[2]).abs() < tol
        }) {
            out.push(p);
        }
    };
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (column(m, i), column(m, j));
            let u = cross(a, b);
            if dot(&u, &u).sqrt() <= TINY * len[i] * len[j] {
                continue;
            }
            for side in [1.0, -1.0] {
                let mut base = [0.0; 3];
                for k in (0..n).filter(|&k| k != i && k != j) {
                    let e = column(m, k);
                    let s = side * dot(&u, e);
                    let sign = if s > 0.0 { 1.0 } else { -1.0 };
                    for r in 0..3 {
                        base[r] += sign * e[r];
                    }
                }
                for (si, sj) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                    let p = [
                        base[0] + si * a[0] + sj * b[0],
                        base[1] + si * a[1] + sj * b[1],
                        base[2] + si * a[2] + sj * b[2],
                    ];
                    push(&mut out, p);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn e0() -> DMatrix<f64> {
        DMatrix::from_row_slice(
            2,
            2,
            &[
                2.10576241935217,
                -79.97476945857703,
                42.8659010969189,
                -21.301162945618373,
            ],
        )
    }

    #[test]
    fn reference_radius_and_vertices() {
        let ball = inscribed_ball(&e0());
        assert!((ball.radius - 40.87983827957162).abs() < 1e-10);
        let v = zonotope_vertices_2d(&e0(), [0.0, 0.0]);
        assert_eq!(v.len(), 4);
        let want = [
            [82.080532, 64.167064],
            [-82.080532, -64.167064],
            [77.869007, -21.564738],
            [-77.869007, 21.564738],
        ];
        for w in want {
            assert!(
                v.iter()
                    .any(|p| (p[0] - w[0]).abs() < 1e-5 && (p[1] - w[1]).abs() < 1e-5),
                "{w:?} not in {v:?}"
            );
        }
        // Counter-clockwise: positive signed area.
        let area: f64 = (0..4)
            .map(|i| {
                let (a, b) = (v[i], v[(i + 1) % 4]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum();
        assert!(area > 0.0);
    }

    #[test]
    fn zonotope_with_parallel_generators_has_no_repeated_vertex() {
        let m = DMatrix::from_row_slice(2, 3, &[1.0, 2.0, 0.0, 0.0, 0.0, 1.0]);
        let v = zonotope_vertices_2d(&m, [0.0, 0.0]);
        assert_eq!(v.len(), 4, "{v:?}");
        assert!((inscribed_ball(&m).radius - 1.0).abs() < 1e-15);
    }

    #[test]
    fn rank_deficient_polytope_has_zero_radius() {
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 1.0, 2.0]);
        assert_eq!(inscribed_ball(&m).radius, 0.0);
        let m3 = DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0]);
        assert_eq!(inscribed_ball(&m3).radius, 0.0);
        assert_eq!(inscribed_ball(&DMatrix::zeros(2, 2)).radius, 0.0);
    }

    #[test]
    fn a_short_generator_beside_a_long_one_still_bounds_the_polytope() {
        // Issue 9: joint 2's peak torque of 1e15 made eval report r0 = 0 (the short
        // generator fell under a threshold relative to the long one). The radius is the
        // short generator's distance to the long one's line: here exactly 43.
        for ratio in [1.0, 1e6, 1e12, 1e15, 1e20] {
            let m = DMatrix::from_row_slice(2, 2, &[30.0, ratio, 43.0, 0.0]);
            let r = inscribed_ball(&m).radius;
            // Facets: normal to the long one (distance 43) and to the short one
            // (distance ratio·43/|(30, 43)|).
            let want = f64::min(43.0, ratio * 43.0 / (30.0f64.hypot(43.0)));
            assert!(
                (r - want).abs() <= 1e-9 * want,
                "ratio {ratio}: {r} vs {want}"
            );
            assert_eq!(zonotope_vertices_2d(&m, [0.0, 0.0]).len(), 4);
        }
        let m3 = DMatrix::from_row_slice(3, 3, &[1e15, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0]);
        assert!((inscribed_ball(&m3).radius - 2.0).abs() < 1e-12);
        // (Vertices closer than 1e-9 of the longest generator merge: below any drawing.)
    }

    #[test]
    fn cube_in_3d() {
        let m = DMatrix::<f64>::identity(3, 3) * 2.0;
        assert!((inscribed_ball(&m).radius - 2.0).abs() < 1e-15);
        assert_eq!(zonotope_vertices_3d(&m).len(), 8);
    }
}
