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

pub use crate::columns::Columns;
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

/// Column i of M as a slice.
fn column<'a>(m: &Columns<'a>, i: usize) -> &'a [f64] {
    m.column(i)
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

/// The lengths of M's columns (at most [`crate::model::planar::MAX_JOINTS`] of them, on the stack).
fn column_lengths(m: &Columns<'_>) -> [f64; crate::model::planar::MAX_JOINTS] {
    let mut len = [0.0; crate::model::planar::MAX_JOINTS];
    for (i, l) in len.iter_mut().enumerate().take(m.ncols()) {
        *l = dot(column(m, i), column(m, i)).sqrt();
    }
    len
}

/// Calls `f` with each unit facet normal of M·[−1, 1]ⁿ (m entries), without allocating:
/// this runs twice for every configuration of a map. A generator of length 0 has no
/// normal; for m = 3 a pair spans a facet unless |m_i × m_j| ≤ [`TINY`]·|m_i|·|m_j|
/// (parallel to rounding).
fn for_each_facet_normal(m: &Columns<'_>, len: &[f64], mut f: impl FnMut(&[f64])) {
    for_each_facet_normal_of(m, len, |u, _| f(u));
}

/// [`for_each_facet_normal`], with the bit mask of the generators each normal is made of.
fn for_each_facet_normal_of(m: &Columns<'_>, len: &[f64], mut f: impl FnMut(&[f64], u32)) {
    match m.nrows() {
        2 => {
            for i in 0..m.ncols() {
                let e = column(m, i);
                if len[i] > 0.0 {
                    f(&[-e[1] / len[i], e[0] / len[i]], 1 << i);
                }
            }
        }
        3 => {
            for i in 0..m.ncols() {
                for j in i + 1..m.ncols() {
                    let c = cross(column(m, i), column(m, j));
                    let c_len = dot(&c, &c).sqrt();
                    if c_len > TINY * len[i] * len[j] {
                        f(
                            &[c[0] / c_len, c[1] / c_len, c[2] / c_len],
                            (1 << i) | (1 << j),
                        );
                    }
                }
            }
        }
        // On a line the normal is ±1 whichever generators are there: made of none.
        1 if len[..m.ncols()].iter().any(|&l| l > 0.0) => f(&[1.0], 0),
        rows @ 4..=MAX_TASK => for_each_subset_normal(m, len, rows, &mut f),
        _ => {}
    }
}

/// Largest number of operational coordinates (the tool's six).
pub const MAX_TASK: usize = 6;

/// For m ≥ 4: the unit null vector of every (m−1)-subset of the generators that spans a
/// hyperplane, by the generalised cross product u_r = (−1)^r det(minor without row r);
/// a subset is degenerate when |u| ≤ [`TINY`]·Π|m_i| over it (its (m−1)-volume is zero to
/// rounding, relative to its own generators).
fn for_each_subset_normal(
    m: &Columns<'_>,
    len: &[f64],
    rows: usize,
    f: &mut impl FnMut(&[f64], u32),
) {
    let n = m.ncols();
    let k = rows - 1;
    if n < k {
        return;
    }
    let mut idx: [usize; MAX_TASK] = [0; MAX_TASK];
    for (i, v) in idx.iter_mut().enumerate().take(k) {
        *v = i;
    }
    loop {
        let volume: f64 = idx[..k].iter().map(|&i| len[i]).product();
        if volume > 0.0 {
            let mut rows_of = [[0.0; MAX_TASK]; MAX_TASK];
            for (r, &col) in idx[..k].iter().enumerate() {
                rows_of[r][..rows].copy_from_slice(column(m, col));
            }
            if let Some((mut u, cofactor_norm)) = null_vector(&mut rows_of, k) {
                if cofactor_norm > TINY * volume {
                    let norm = dot(&u[..rows], &u[..rows]).sqrt();
                    for v in &mut u[..rows] {
                        *v /= norm;
                    }
                    let mask = idx[..k].iter().fold(0, |a, &i| a | (1 << i));
                    f(&u[..rows], mask);
                }
            }
        }
        // The next k-subset of 0..n in lexicographic order.
        let mut i = k;
        loop {
            if i == 0 {
                return;
            }
            i -= 1;
            if idx[i] < n - k + i {
                idx[i] += 1;
                for j in i + 1..k {
                    idx[j] = idx[j - 1] + 1;
                }
                break;
            }
        }
    }
}

/// The null vector of the k × (k + 1) matrix `a` (its rows the generators), by Gaussian
/// elimination with complete pivoting: the unpivoted column is free (set to 1) and the
/// others follow by back-substitution. Returns the vector and the norm of the generalised
/// cross product (the cofactor vector, |Π pivots|·|u|, the (k)-volume the generators span);
/// `None` when a pivot is exactly 0 (rank below k), or k is not 3, 4 or 5 (m = 4, 5, 6).
/// `a` is overwritten.
fn null_vector(a: &mut [[f64; MAX_TASK]; MAX_TASK], k: usize) -> Option<([f64; MAX_TASK], f64)> {
    // One copy per size, so that every loop has a constant length the compiler unrolls:
    // the generic loops spent more instructions on their ranges than on the arithmetic.
    match k {
        3 => null_vector_of::<3>(a),
        4 => null_vector_of::<4>(a),
        5 => null_vector_of::<5>(a),
        _ => None,
    }
}

/// [`null_vector`] of a K × (K + 1) matrix.
fn null_vector_of<const K: usize>(
    a: &mut [[f64; MAX_TASK]; MAX_TASK],
) -> Option<([f64; MAX_TASK], f64)> {
    let cols = K + 1;
    let mut perm: [usize; MAX_TASK] = [0, 1, 2, 3, 4, 5];
    let mut pivots = 1.0;
    for step in 0..K {
        // The largest entry of the remaining block.
        let (mut pr, mut pc, mut best) = (step, step, 0.0);
        for r in step..K {
            for c in step..cols {
                let v = a[r][c].abs();
                if v > best {
                    (pr, pc, best) = (r, c, v);
                }
            }
        }
        if best == 0.0 {
            return None;
        }
        a.swap(step, pr);
        if pc != step {
            for row in a.iter_mut().take(K) {
                row.swap(step, pc);
            }
            perm.swap(step, pc);
        }
        let p = a[step][step];
        pivots *= p;
        for r in step + 1..K {
            let factor = a[r][step] / p;
            if factor != 0.0 {
                for c in step..cols {
                    a[r][c] -= factor * a[step][c];
                }
            }
        }
    }
    // Columns 0..k pivoted, column k free: x_k = 1, back-substitute.
    let mut x = [0.0; MAX_TASK];
    x[K] = 1.0;
    for r in (0..K).rev() {
        let mut sum = a[r][K];
        for c in r + 1..K {
            sum += a[r][c] * x[c];
        }
        x[r] = -sum / a[r][r];
    }
    let mut u = [0.0; MAX_TASK];
    for (i, &p) in perm.iter().enumerate().take(cols) {
        u[p] = x[i];
    }
    let norm = dot(&u[..cols], &u[..cols]).sqrt();
    Some((u, pivots.abs() * norm))
}

/// The support function h(u) = Σ_i |uᵀ m_i| of M·[−1, 1]ⁿ.
#[must_use]
pub fn support(m: &DMatrix<f64>, u: &[f64]) -> f64 {
    let m = &Columns::of(m);
    (0..m.ncols()).map(|i| dot(u, column(m, i)).abs()).sum()
}

/// h(u) for a facet normal u, with each term |uᵀm_i| ≤ [`TINY`]·|m_i| taken as the exact 0
/// it is up to rounding (m_i lies in the facet's plane).
fn facet_distance(m: &Columns<'_>, len: &[f64], u: &[f64]) -> f64 {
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
/// M·[−1, 1]ⁿ (M has 1 to [`MAX_TASK`] rows; facet normals as in the module docs, and for
/// m ≥ 4 the null vectors of the (m−1)-subsets of the generators). Radius 0 when M has rank < m: every facet then
/// contains all generators, and each term of its distance is zero by the test of
/// `TINY`, relative to that generator's own length.
///
/// # Examples
/// ```
/// use nalgebra::DMatrix;
/// // For n = m the radius is min_i 1/‖row_i(M⁻¹)‖.
/// let m = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 0.0, 1.0]);
/// let ball = opspace::analysis::polytope::inscribed_ball(&m);
/// let inv = m.try_inverse().unwrap();
/// let want = (0..2).map(|i| 1.0 / inv.row(i).norm()).fold(f64::INFINITY, f64::min);
/// assert!((ball.radius - want).abs() < 1e-12);
/// ```
#[must_use]
pub fn inscribed_ball(m: &DMatrix<f64>) -> InscribedBall {
    let m = &Columns::of(m);
    let dim = m.nrows();
    let len = column_lengths(m);
    let mut radius = f64::INFINITY;
    let mut best = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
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
    let mut direction = best[..dim.min(MAX_TASK)].to_vec();
    direction.resize(dim, 0.0);
    InscribedBall { radius, direction }
}

/// The inscribed balls of M·diag(γ)·[−1, 1]ⁿ for several scalings γ (non-negative, one
/// per column) at once: the facet normals of a scaled zonotope are those of M's generators
/// whose γ is not 0 (scaling a generator does not turn its plane), so they are found once
/// and each γ only weighs the support function, h_γ(u) = Σ γ_i |uᵀm_i|. The same radii and
/// directions as [`inscribed_ball`] of each scaled matrix, to rounding (the zero tests are
/// relative to each generator's own length, which scaling leaves alone). The spatial path
/// uses it for D_a0 and D_av, which share E.
#[must_use]
pub fn inscribed_balls_scaled(m: &DMatrix<f64>, scalings: [&[f64]; 2]) -> [InscribedBall; 2] {
    let dim = m.nrows();
    scaled_minima(&Columns::of(m), scalings).map(|(r, d)| {
        let mut direction = d[..dim.min(MAX_TASK)].to_vec();
        direction.resize(dim, 0.0);
        InscribedBall {
            radius: r,
            direction,
        }
    })
}

/// The radii of [`inscribed_balls_scaled`] without their directions, and without allocating
/// (the spatial path's per-configuration figures).
#[must_use]
pub fn inscribed_radii_scaled(m: &Columns<'_>, scalings: [&[f64]; 2]) -> [f64; 2] {
    scaled_minima(m, scalings).map(|(r, _)| r)
}

fn scaled_minima(m: &Columns<'_>, scalings: [&[f64]; 2]) -> [(f64, [f64; MAX_TASK]); 2] {
    if m.nrows() == 3 {
        return scaled_minima_3d(m, scalings);
    }
    let n = m.ncols();
    let len = column_lengths(m);
    let mut best = [(f64::INFINITY, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]); 2];
    let masks = scalings.map(|g| {
        (0..n)
            .filter(|&i| g[i] > 0.0)
            .fold(0u32, |a, i| a | (1 << i))
    });
    // |uᵀm_i| with the terms in the facet's plane taken as 0, then weighed per scaling.
    let mut terms = [0.0; crate::model::planar::MAX_JOINTS];
    for_each_facet_normal_of(m, &len, |u, subset| {
        for (i, t) in terms.iter_mut().enumerate().take(n) {
            let v = dot(u, column(m, i)).abs();
            *t = if v > TINY * len[i] { v } else { 0.0 };
        }
        for ((g, mask), b) in scalings.iter().zip(&masks).zip(best.iter_mut()) {
            if subset & mask != subset {
                continue;
            }
            let h: f64 = (0..n).map(|i| g[i] * terms[i]).sum();
            if h < b.0 {
                b.0 = h;
                b.1[..u.len()].copy_from_slice(u);
            }
        }
    });
    for b in &mut best {
        if !b.0.is_finite() {
            b.0 = 0.0;
        }
    }
    best
}

/// [`scaled_minima`] for three rows, the spatial position task's case, without normalising
/// each pair's normal: with c = m_i × m_j, h_γ(c/|c|) = Σ_k γ_k |cᵀm_k| / |c|, and a term
/// is in the plane when |cᵀm_k| ≤ [`TINY`]·|c|·|m_k| (the same test as for the unit normal).
fn scaled_minima_3d(m: &Columns<'_>, scalings: [&[f64]; 2]) -> [(f64, [f64; MAX_TASK]); 2] {
    let n = m.ncols();
    let len = column_lengths(m);
    let [g0, g1] = scalings;
    let mut best = [(f64::INFINITY, [0.0; 3]); 2];
    for i in 0..n {
        let a = column(m, i);
        for j in i + 1..n {
            let c = cross(a, column(m, j));
            let c_len = dot(&c, &c).sqrt();
            if c_len <= TINY * len[i] * len[j] {
                continue;
            }
            let (mut h0, mut h1) = (0.0, 0.0);
            for k in 0..n {
                let t = dot(&c, column(m, k)).abs();
                if t > TINY * c_len * len[k] {
                    h0 += g0[k] * t;
                    h1 += g1[k] * t;
                }
            }
            for (b, (h, g)) in best.iter_mut().zip([(h0, g0), (h1, g1)]) {
                // A pair with a zero-scaled generator spans no facet of that zonotope.
                if g[i] > 0.0 && g[j] > 0.0 && h / c_len < b.0 {
                    *b = (h / c_len, c.map(|v| v / c_len));
                }
            }
        }
    }
    best.map(|(r, u)| {
        let mut d = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        if r.is_finite() {
            d[..3].copy_from_slice(&u);
        }
        (if r.is_finite() { r } else { 0.0 }, d)
    })
}

/// The number of column pairs i < j of at most [`crate::model::planar::MAX_JOINTS`] columns.
const PAIR_COUNT: usize =
    crate::model::planar::MAX_JOINTS * (crate::model::planar::MAX_JOINTS - 1) / 2;

/// `PAIRS[i][j]` for i < j: the pair's place in lexicographic order (0 for i ≥ j, unused).
const PAIRS: [[usize; crate::model::planar::MAX_JOINTS]; crate::model::planar::MAX_JOINTS] = {
    const N: usize = crate::model::planar::MAX_JOINTS;
    let mut t = [[0; N]; N];
    let (mut i, mut p) = (0, 0);
    while i < N {
        let mut j = i + 1;
        while j < N {
            t[i][j] = p;
            p += 1;
            j += 1;
        }
        i += 1;
    }
    t
};

/// For a three-row M and two scalings γ: the inscribed radii of M N_γ ([`inscribed_radii_scaled`])
/// and what [`crate::analysis::transmission::three_row_extremes_from`] needs of each M N_γ (its Gram
/// matrix and the Cauchy–Binet invariants), from one set of pair cross products
/// c = m_i × m_j and minors cᵀm_k: the radii's facet normals and the Gram invariants are the
/// same numbers, scaled by products of γ.
///
/// A minor is a determinant det(m_i, m_j, m_k), the same up to sign for every order of its
/// three columns, so it is computed once per triple i < j < k and lent to its three pairs'
/// support sums (each pair's sum still runs over k in increasing order): 35 dot products for
/// seven columns instead of the 147 of one per pair and column.
#[must_use]
pub fn three_row_scaled(m: &Columns<'_>, scalings: [&[f64]; 2]) -> ThreeRowScaled {
    const N: usize = crate::model::planar::MAX_JOINTS;
    debug_assert_eq!(m.nrows(), 3);
    let n = m.ncols().min(N);
    let len = column_lengths(m);
    let mut cols = [[0.0; 3]; N];
    let mut g = [[0.0; N]; 2];
    for i in 0..n {
        cols[i].copy_from_slice(column(m, i));
        g[0][i] = scalings[0][i];
        g[1][i] = scalings[1][i];
    }
    let [g0, g1] = &g;
    let mut out = ThreeRowScaled {
        radii: [f64::INFINITY; 2],
        gram: [[0.0; 6]; 2],
        pair_minors: [0.0; 2],
        det: [0.0; 2],
    };
    // Per pair i < j (packed, `PAIRS[i][j]`): the cross product, its length and the two
    // support sums. Packed, they take 1.3 KB of the stack instead of 3: two threads on the
    // two hyperthreads of one core share its 32 KB first-level cache.
    let mut pair_cross = [[0.0; 3]; PAIR_COUNT];
    let mut pair_len = [0.0; PAIR_COUNT];
    let mut support = [[0.0; 2]; PAIR_COUNT];
    for i in 0..n {
        let a = cols[i];
        let outer = [
            a[0] * a[0],
            a[0] * a[1],
            a[0] * a[2],
            a[1] * a[1],
            a[1] * a[2],
            a[2] * a[2],
        ];
        for (gram, g) in out.gram.iter_mut().zip([g0, g1]) {
            let s = g[i] * g[i];
            for (x, o) in gram.iter_mut().zip(outer) {
                *x += s * o;
            }
        }
        for j in i + 1..n {
            let c = cross(&a, &cols[j]);
            let c2 = dot(&c, &c);
            let (s0, s1) = (g0[i] * g0[j], g1[i] * g1[j]);
            out.pair_minors[0] += c2 * s0 * s0;
            out.pair_minors[1] += c2 * s1 * s1;
            pair_cross[PAIRS[i][j]] = c;
            pair_len[PAIRS[i][j]] = c2.sqrt();
        }
    }
    for i in 0..n {
        for j in i + 1..n {
            let (s0, s1) = (g0[i] * g0[j], g1[i] * g1[j]);
            for k in j + 1..n {
                let v = dot(&pair_cross[PAIRS[i][j]], &cols[k]);
                let (v0, v1) = (v * s0 * g0[k], v * s1 * g1[k]);
                out.det[0] += v0 * v0;
                out.det[1] += v1 * v1;
                // The minor bounds each of its pairs' facets by the third column.
                let abs = v.abs();
                for (p, r) in [(PAIRS[i][j], k), (PAIRS[i][k], j), (PAIRS[j][k], i)] {
                    if abs > TINY * pair_len[p] * len[r] {
                        support[p][0] += g0[r] * abs;
                        support[p][1] += g1[r] * abs;
                    }
                }
            }
        }
    }
    for i in 0..n {
        for j in i + 1..n {
            let c_len = pair_len[PAIRS[i][j]];
            if c_len <= TINY * len[i] * len[j] {
                continue;
            }
            for (s, r) in out.radii.iter_mut().enumerate() {
                // A pair with a zero-scaled generator spans no facet of that zonotope.
                // (h/|c| < r as h < r·|c|: a division only where the radius shrinks.)
                let h = support[PAIRS[i][j]][s];
                if g[s][i] > 0.0 && g[s][j] > 0.0 && h < *r * c_len {
                    *r = (h / c_len).min(*r);
                }
            }
        }
    }
    for r in &mut out.radii {
        if !r.is_finite() {
            *r = 0.0;
        }
    }
    out
}

/// What [`three_row_scaled`] gives for each of its two scalings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThreeRowScaled {
    /// The origin-centred inscribed radii.
    pub radii: [f64; 2],
    /// The Gram matrices (M N)(M N)ᵀ: g00 g01 g02 g11 g12 g22.
    pub gram: [[f64; 6]; 2],
    /// Σ over column pairs of |(M N)_i × (M N)_j|².
    pub pair_minors: [f64; 2],
    /// Σ over column triples of det((M N)_i, (M N)_j, (M N)_k)².
    pub det: [f64; 2],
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

/// The faces of the 3-D zonotope M·[−1, 1]ⁿ (M is 3 × n): one polygon per facet, its
/// vertices counter-clockwise seen from outside. For each distinct facet normal u (a
/// generator pair's cross product) and each side ±u, the facet is its centre
/// Σ sign(uᵀm_k) m_k over the generators off the plane plus the zonogon of the generators in
/// the plane, so three or more coplanar generators give one many-sided face with every
/// vertex. Empty when M has rank < 2.
#[must_use]
pub fn zonotope_faces_3d(m: &DMatrix<f64>) -> Vec<Vec<[f64; 3]>> {
    let m = &Columns::of(m);
    let n = m.ncols();
    let len = column_lengths(m);
    let mut normals: Vec<([f64; 3], usize, usize)> = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let c = cross(column(m, i), column(m, j));
            let c_len = dot(&c, &c).sqrt();
            if c_len <= TINY * len[i] * len[j] {
                continue;
            }
            let u = [c[0] / c_len, c[1] / c_len, c[2] / c_len];
            // The same plane from another pair (coplanar generators): once.
            if normals.iter().any(|(v, _, _)| {
                let x = cross(&u, v);
                dot(&x, &x).sqrt() < 1e-9
            }) {
                continue;
            }
            normals.push((u, i, j));
        }
    }
    let mut faces = Vec::with_capacity(2 * normals.len());
    for (u0, first, second) in normals {
        let g = column(m, first);
        let e1 = [g[0] / len[first], g[1] / len[first], g[2] / len[first]];
        for side in [1.0, -1.0] {
            let u = [side * u0[0], side * u0[1], side * u0[2]];
            let e2 = cross(&u, &e1);
            let mut centre = [0.0; 3];
            let mut in_plane: Vec<f64> = Vec::new();
            for k in 0..n {
                let e = column(m, k);
                let t = dot(&u, e);
                // The pair that spans the plane is in it whatever the rounding of u: for a
                // nearly parallel pair, uᵀm_i carries an error of about ε/sin(angle)·|m_i|.
                if k != first && k != second && t.abs() > TINY * len[k] {
                    let sign = t.signum();
                    for r in 0..3 {
                        centre[r] += sign * e[r];
                    }
                } else if len[k] > 0.0 {
                    in_plane.push(dot(e, &e1));
                    in_plane.push(dot(e, &e2));
                }
            }
            let gens = DMatrix::from_column_slice(2, in_plane.len() / 2, &in_plane);
            let polygon = zonotope_vertices_2d(&gens, [0.0, 0.0])
                .into_iter()
                .map(|[a, b]| {
                    [
                        centre[0] + a * e1[0] + b * e2[0],
                        centre[1] + a * e1[1] + b * e2[1],
                        centre[2] + a * e1[2] + b * e2[2],
                    ]
                })
                .collect();
            faces.push(polygon);
        }
    }
    faces
}

/// The vertices of the 3-D zonotope M·[−1, 1]ⁿ (M is 3 × n), without order: those of
/// [`zonotope_faces_3d`], each once.
#[must_use]
pub fn zonotope_vertices_3d(m: &DMatrix<f64>) -> Vec<[f64; 3]> {
    let len = column_lengths(&Columns::of(m));
    let scale = len.iter().copied().fold(0.0, f64::max);
    let tol = 1e-9 * scale.max(1e-300);
    let mut out: Vec<[f64; 3]> = Vec::new();
    for p in zonotope_faces_3d(m).into_iter().flatten() {
        if !out.iter().any(|q| {
            (q[0] - p[0]).abs() < tol && (q[1] - p[1]).abs() < tol && (q[2] - p[2]).abs() < tol
        }) {
            out.push(p);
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
        // A reliability finding: joint 2's peak torque of 1e15 made eval report r0 = 0 (the short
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

    #[test]
    fn radius_for_m_up_to_6_is_the_square_case_closed_form() {
        // For n = m the zonotope is a parallelotope and r = min_i 1/‖row_i(M⁻¹)‖.
        for m in 1..=MAX_TASK {
            let a = DMatrix::from_fn(m, m, |r, c| {
                ((r * 7 + c * 3) as f64).sin() + if r == c { 2.0 } else { 0.0 }
            });
            assert!(a.determinant().abs() > 0.1);
            let inv = a.clone().try_inverse().unwrap();
            let want = (0..m)
                .map(|i| 1.0 / inv.row(i).norm())
                .fold(f64::INFINITY, f64::min);
            let ball = inscribed_ball(&a);
            assert!(
                (ball.radius - want).abs() < 1e-12 * want,
                "m = {m}: {} vs {want}",
                ball.radius
            );
            // The ball touches the boundary in its direction: h(u) = r there.
            assert!((support(&a, &ball.direction) - ball.radius).abs() < 1e-12 * want);
        }
    }

    #[test]
    fn radius_for_m_6_and_n_7_is_the_minimum_over_every_facet() {
        // Brute force: the inscribed radius is min over unit u of h(u) and is attained at a
        // facet; sampled directions can only find values at or above it.
        let mut state = 12345u64;
        let mut rand = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let m = DMatrix::from_fn(6, 7, |_, _| rand());
        let r = inscribed_ball(&m).radius;
        assert!(r > 0.1, "{r}");
        // … and it is attained: the touching direction's support is r.
        assert!((support(&m, &inscribed_ball(&m).direction) - r).abs() < 1e-12 * r);
        for _ in 0..20000 {
            let mut u: Vec<f64> = (0..6).map(|_| rand()).collect();
            let norm = u.iter().map(|v| v * v).sum::<f64>().sqrt();
            u.iter_mut().for_each(|v| *v /= norm);
            assert!(support(&m, &u) >= r - 1e-12);
        }
        // A rank-deficient 6-row matrix has radius 0.
        let mut flat = m.clone();
        flat.set_row(5, &m.row(0));
        let rf = inscribed_ball(&flat).radius;
        assert!(rf < 1e-12 * r, "{rf} vs {r}");
    }

    #[test]
    fn coplanar_generators_give_every_vertex_and_closed_faces() {
        // Three generators in the xy-plane and one along z: a hexagonal prism, 12 vertices,
        // 2 hexagons and 6 rectangles.
        let m = DMatrix::from_column_slice(
            3,
            4,
            &[1.0, 0.0, 0.0, 0.5, 0.8, 0.0, -0.4, 0.9, 0.0, 0.0, 0.0, 1.0],
        );
        assert_eq!(zonotope_vertices_3d(&m).len(), 12);
        let faces = zonotope_faces_3d(&m);
        assert_eq!(faces.len(), 8);
        let mut sides: Vec<usize> = faces.iter().map(Vec::len).collect();
        sides.sort_unstable();
        assert_eq!(sides, [4, 4, 4, 4, 4, 4, 6, 6]);
        // Each face is counter-clockwise seen from outside: its normal points away from 0.
        for f in &faces {
            let c: Vec<f64> = (0..3)
                .map(|r| f.iter().map(|p| p[r]).sum::<f64>() / f.len() as f64)
                .collect();
            let (a, b) = (f[0], f[1]);
            let e1 = [a[0] - c[0], a[1] - c[1], a[2] - c[2]];
            let e2 = [b[0] - c[0], b[1] - c[1], b[2] - c[2]];
            let normal = cross(&e1, &e2);
            assert!(dot(&normal, &c) > 0.0, "face {f:?}");
        }
    }

    #[test]
    fn scaled_balls_equal_the_balls_of_the_scaled_matrices() {
        let mut state = 7u64;
        let mut rand = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for (rows, cols) in [(1, 3), (2, 4), (3, 7), (3, 3), (4, 6), (6, 7)] {
            let m = DMatrix::from_fn(rows, cols, |_, _| rand());
            let g1: Vec<f64> = (0..cols).map(|_| 10.0 * (rand() + 1.0)).collect();
            let mut g2 = g1.clone();
            g2[0] = 0.0; // a saturated joint
            let got = inscribed_balls_scaled(&m, [&g1, &g2]);
            for (g, ball) in [&g1, &g2].iter().zip(&got) {
                let scaled = DMatrix::from_fn(rows, cols, |r, c| m[(r, c)] * g[c]);
                let want = inscribed_ball(&scaled);
                assert!(
                    (ball.radius - want.radius).abs() <= 1e-12 * (1.0 + want.radius),
                    "{rows}x{cols}: {} vs {}",
                    ball.radius,
                    want.radius
                );
                assert!(
                    (support(&scaled, &ball.direction) - ball.radius).abs()
                        <= 1e-12 * (1.0 + want.radius)
                );
            }
        }
    }

    #[test]
    fn three_row_minors_give_the_radii_and_singular_values_of_the_scaled_matrices() {
        let mut state = 11u64;
        let mut rand = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for trial in 0..60 {
            let cols = 3 + trial % 6;
            let mut m = DMatrix::from_fn(3, cols, |_, _| rand());
            if trial % 3 == 1 {
                // Three coplanar generators (and a repeated one): degenerate pairs and minors.
                for r in 0..3 {
                    m[(r, 2)] = 0.3 * m[(r, 0)] - 1.7 * m[(r, 1)];
                    m[(r, cols - 1)] = m[(r, 0)];
                }
            }
            let g1: Vec<f64> = (0..cols).map(|_| 10.0 * (rand() + 1.0)).collect();
            let mut g2: Vec<f64> = (0..cols).map(|_| 5.0 * (rand() + 1.0)).collect();
            if trial % 2 == 0 {
                g2[trial % cols] = 0.0; // a saturated joint
            }
            let got = three_row_scaled(&Columns::of(&m), [&g1, &g2]);
            for (s, g) in [&g1, &g2].into_iter().enumerate() {
                let scaled = DMatrix::from_fn(3, cols, |r, c| m[(r, c)] * g[c]);
                let want = inscribed_ball(&scaled).radius;
                assert!(
                    (got.radii[s] - want).abs() <= 1e-12 * (1.0 + want),
                    "{trial}: {} vs {want}",
                    got.radii[s]
                );
                let (max, min) = crate::analysis::transmission::extreme_singular_values(&scaled)
                    .unwrap_or((0.0, 0.0));
                let (fmax, fmin) = crate::analysis::transmission::three_row_extremes_from(
                    &got.gram[s],
                    got.pair_minors[s],
                    got.det[s],
                );
                assert!(
                    (fmax - max).abs() <= 1e-12 * max,
                    "{trial}: {fmax} vs {max}"
                );
                assert!((fmin - min).abs() <= 1e-9 * max, "{trial}: {fmin} vs {min}");
            }
        }
    }
}
