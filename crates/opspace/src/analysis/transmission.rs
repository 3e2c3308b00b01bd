//! Magnitude and isotropy of a transmission matrix E0 or Ev (section 5): ‖E‖₂, κ(E),
//! and the local cost C(q, η) of eq. 28.

use nalgebra::DMatrix;

use crate::columns::Columns;

use crate::model::planar::CostWeights;

/// κ above which the local cost treats a configuration as singular: eq. 28's κ is
/// clamped here so that eq. 27's integral stays finite (dimensionless).
pub const CONDITION_CAP: f64 = 1e4;

/// Relative size below which a singular value is numerically zero: rounding in E = J A⁻¹
/// leaves about 1e-16·σ_max at an exact singularity.
pub const RANK_TOLERANCE: f64 = 1e-12;

/// ‖E‖ below which eq. 28's 1/‖E‖ is clamped (m/s²): an arm that cannot accelerate.
pub const NORM_FLOOR: f64 = 1e-3;

/// Iteration cap of the SVD for three rows: nalgebra's Golub–Kahan iteration converges in
/// a handful of sweeps on any finite 3 × n matrix; the cap turns a non-convergence into
/// `None` instead of a hang.
const SVD_ITERATIONS: usize = 200;

/// The singular values of a matrix with 2 or 3 rows, largest first (its m singular values);
/// `None` when an entry is not finite or the iteration does not converge.
///
/// For two rows they are exact closed forms of the 2 × 2 Gram matrix M Mᵀ: σ₁² is its
/// larger eigenvalue and σ₂ = √det(M Mᵀ)/σ₁ (det by Cauchy–Binet, so σ₂ keeps its
/// relative precision at large κ). For other sizes nalgebra's SVD, with at most
/// `SVD_ITERATIONS` iterations.
#[must_use]
pub fn singular_values(m: &DMatrix<f64>) -> Option<Vec<f64>> {
    if m.nrows() == 2 {
        let (s1, s2) = extreme_singular_values(m)?;
        return Some(vec![s1, s2]);
    }
    if !m.iter().all(|v| v.is_finite()) {
        return None;
    }
    let svd = m
        .clone()
        .try_svd_unordered(false, false, f64::EPSILON, SVD_ITERATIONS)?;
    let mut sv: Vec<f64> = svd.singular_values.iter().copied().collect();
    if !sv.iter().all(|v| v.is_finite()) {
        return None;
    }
    sv.sort_by(|a, b| b.total_cmp(a));
    sv.truncate(m.nrows());
    while sv.len() < m.nrows() {
        sv.push(0.0);
    }
    Some(sv)
}

/// The largest and smallest of the m singular values (see [`singular_values`]),
/// without allocating for two rows; `None` as there.
#[must_use]
pub fn extreme_singular_values(m: &DMatrix<f64>) -> Option<(f64, f64)> {
    if m.nrows() == 2 {
        let (s1, s2) = two_row_extremes(m);
        return (s1.is_finite() && s2.is_finite()).then_some((s1, s2));
    }
    let sv = singular_values(m)?;
    Some((
        sv.first().copied().unwrap_or(0.0),
        sv.last().copied().unwrap_or(0.0),
    ))
}

fn two_row_extremes(m: &DMatrix<f64>) -> (f64, f64) {
    two_row_extremes_of(&Columns::of(m))
}

fn two_row_extremes_of(m: &Columns<'_>) -> (f64, f64) {
    let (mut p, mut q, mut r) = (0.0, 0.0, 0.0);
    let mut det = 0.0;
    for i in 0..m.ncols() {
        let (a, b) = (m.column(i)[0], m.column(i)[1]);
        p += a * a;
        q += a * b;
        r += b * b;
        for k in i + 1..m.ncols() {
            let minor = a * m.column(k)[1] - b * m.column(k)[0];
            det += minor * minor;
        }
    }
    two_by_two(p, q, r, det.max(0.0).sqrt())
}

/// Singular values (σ₁ ≥ σ₂) of a 2 × n matrix from its Gram matrix [[p, q], [q, r]] and
/// `root_det` = √(p r − q²) = σ₁σ₂, computed without cancellation by the caller (for a
/// square matrix it is |det M|).
#[must_use]
pub(crate) fn two_by_two(p: f64, q: f64, r: f64, root_det: f64) -> (f64, f64) {
    let half_trace = 0.5 * (p + r);
    let disc = (0.25 * (p - r) * (p - r) + q * q).sqrt();
    let s1 = (half_trace + disc).sqrt();
    let s2 = if s1 > 0.0 { root_det / s1 } else { 0.0 };
    (s1, s2)
}

/// Relative size of the smallest Gram eigenvalue λ_min = σ_min² below which
/// [`gram_extreme_singular_values`] recomputes by the SVD: the eigenvalues of M Mᵀ carry an
/// absolute error of about 1e-16·λ_max, so σ_min from them keeps 5 digits at this ratio
/// (κ = 1e3) and fewer beyond.
pub const GRAM_CONDITION_LIMIT: f64 = 1e-6;

/// The largest and smallest of the m singular values of an m × n matrix, fast: closed forms
/// for m ≤ 3, the Gram matrix's eigenvalues for larger m (with the SVD where they lose
/// precision, see [`GRAM_CONDITION_LIMIT`]). `None` as [`singular_values`].
///
/// For three rows, σ₁² is the largest eigenvalue of G = M Mᵀ (Smith's trigonometric closed
/// form, accurate for the largest), and the two others follow from invariants computed
/// without cancellation by Cauchy–Binet: e₂ = Σ λ_iλ_j = Σ of the squared 2 × 2 minors of
/// M and det G = Σ of its squared 3 × 3 minors. Then λ₂ + λ₃ = (e₂ − det G/λ₁)/λ₁ and
/// λ₂λ₃ = det G/λ₁, and λ₃ = det G/(λ₁λ₂) keeps its relative precision at large κ.
#[must_use]
pub fn gram_extreme_singular_values(m: &DMatrix<f64>) -> Option<(f64, f64)> {
    gram_extremes_of(&Columns::of(m))
}

/// [`gram_extreme_singular_values`] of a matrix given by its columns, without allocating
/// unless more than three rows lose precision in the Gram matrix (then the SVD).
#[must_use]
pub fn gram_extremes_of(m: &Columns<'_>) -> Option<(f64, f64)> {
    let (rows, n) = (m.nrows(), m.ncols());
    if !m.entries().iter().all(|v| v.is_finite()) {
        return None;
    }
    if rows == 2 {
        let (s1, s2) = two_row_extremes_of(m);
        return (s1.is_finite() && s2.is_finite()).then_some((s1, s2));
    }
    if rows == 1 {
        let s = m.entries().iter().map(|v| v * v).sum::<f64>().sqrt();
        return Some((s, s));
    }
    if rows == 3 {
        return Some(three_row_extremes(m));
    }
    if rows > 6 {
        return extreme_singular_values(&DMatrix::from_column_slice(rows, n, m.entries()));
    }
    let mut g = nalgebra::SMatrix::<f64, 6, 6>::zeros();
    for i in 0..n {
        let c = m.column(i);
        for r in 0..rows {
            for s in 0..=r {
                g[(r, s)] += c[r] * c[s];
            }
        }
    }
    for r in 0..rows {
        for s in 0..r {
            g[(s, r)] = g[(r, s)];
        }
    }
    // The unused rows and columns hold λ = 0 on the diagonal: left out of the extremes.
    let eig = g.symmetric_eigenvalues();
    let mut values = [0.0; 6];
    values[..6].copy_from_slice(eig.as_slice());
    // The eigenvalues of the padded matrix are those of the m × m Gram matrix plus
    // (6 − m) zeros: drop that many of the smallest.
    values.sort_by(|a, b| b.total_cmp(a));
    let max = values[0].max(0.0);
    let min = values[rows - 1];
    if n < rows {
        return Some((max.sqrt(), 0.0));
    }
    if min > GRAM_CONDITION_LIMIT * max {
        Some((max.sqrt(), min.sqrt()))
    } else {
        extreme_singular_values(&DMatrix::from_column_slice(rows, n, m.entries()))
    }
}

fn three_row_extremes(m: &Columns<'_>) -> (f64, f64) {
    let n = m.ncols();
    let c = |i: usize| {
        let col = m.column(i);
        [col[0], col[1], col[2]]
    };
    // G = M Mᵀ, and the invariants by Cauchy–Binet.
    let mut g = [0.0; 6]; // g00 g01 g02 g11 g12 g22
    let (mut e2, mut det) = (0.0, 0.0);
    for i in 0..n {
        let a = c(i);
        g[0] += a[0] * a[0];
        g[1] += a[0] * a[1];
        g[2] += a[0] * a[2];
        g[3] += a[1] * a[1];
        g[4] += a[1] * a[2];
        g[5] += a[2] * a[2];
        for j in i + 1..n {
            let b = c(j);
            let x = [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ];
            e2 += x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
            for k in j + 1..n {
                let d = c(k);
                let minor = x[0] * d[0] + x[1] * d[1] + x[2] * d[2];
                det += minor * minor;
            }
        }
    }
    three_row_extremes_from(&g, e2, det)
}

/// The extreme singular values of a three-row matrix M from its Gram matrix G = M Mᵀ
/// (`g` = g00 g01 g02 g11 g12 g22) and two invariants computed by Cauchy–Binet from M's
/// minors: `e2`, the sum of G's principal 2 × 2 minors (= Σ over column pairs of
/// |m_i × m_j|²), and `det` = det G (= Σ over column triples of det(m_i, m_j, m_k)²). λ₁ by
/// Smith's closed form, λ₂λ₃ = det/λ₁ and λ₂ + λ₃ from e2, so a small λ₃ keeps its relative
/// precision.
#[must_use]
pub fn three_row_extremes_from(g: &[f64; 6], e2: f64, det: f64) -> (f64, f64) {
    let trace = g[0] + g[3] + g[5];
    // Smith (1961): the eigenvalues of a symmetric 3 × 3 matrix, the largest first.
    let p1 = g[1] * g[1] + g[2] * g[2] + g[4] * g[4];
    let q = trace / 3.0;
    let lambda1 = if p1 == 0.0 {
        g[0].max(g[3]).max(g[5])
    } else {
        let p2 = (g[0] - q).powi(2) + (g[3] - q).powi(2) + (g[5] - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        // B = (G − q I)/p; r = det(B)/2 (one division: B's entries times 1/p).
        let inv_p = 1.0 / p;
        let b = [
            (g[0] - q) * inv_p,
            g[1] * inv_p,
            g[2] * inv_p,
            (g[3] - q) * inv_p,
            g[4] * inv_p,
            (g[5] - q) * inv_p,
        ];
        let det_b = b[0] * (b[3] * b[5] - b[4] * b[4]) - b[1] * (b[1] * b[5] - b[4] * b[2])
            + b[2] * (b[1] * b[4] - b[3] * b[2]);
        let r = (det_b / 2.0).clamp(-1.0, 1.0);
        q + 2.0 * p * (r.acos() / 3.0).cos()
    };
    // Finite input (checked) gives a finite λ₁ ≥ 0.
    if lambda1 <= 0.0 {
        return (0.0, 0.0);
    }
    let product = det / lambda1; // λ₂λ₃
    let sum = ((e2 - product) / lambda1).max(0.0); // λ₂ + λ₃
    let lambda2 = 0.5 * (sum + (sum * sum - 4.0 * product).max(0.0).sqrt());
    let lambda3 = if lambda2 > 0.0 {
        product / lambda2
    } else {
        0.0
    };
    (lambda1.sqrt(), lambda3.max(0.0).sqrt())
}

/// ‖E‖₂ and κ(E) of one transmission matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transmission {
    /// Largest singular value ‖E‖₂ (m/s² for a normalised joint force of 1).
    pub norm: f64,
    /// κ(E) = σ_max/σ_min (dimensionless); infinite where E has rank < m, that is
    /// σ_min ≤ [`RANK_TOLERANCE`]·σ_max.
    pub condition: f64,
}

impl Transmission {
    /// ‖E‖₂ and κ(E) from the singular values; `None` as [`singular_values`].
    #[must_use]
    pub fn of(e: &DMatrix<f64>) -> Option<Self> {
        let (max, min) = extreme_singular_values(e)?;
        Some(Self::from_extremes(max, min))
    }

    /// [`Transmission::of`] by [`gram_extreme_singular_values`] (the spatial path).
    #[must_use]
    pub fn of_fast(e: &DMatrix<f64>) -> Option<Self> {
        let (max, min) = gram_extreme_singular_values(e)?;
        Some(Self::from_extremes(max, min))
    }

    /// From the largest and smallest singular value.
    #[must_use]
    pub fn from_extremes(max: f64, min: f64) -> Self {
        let condition = if min > RANK_TOLERANCE * max && max > 0.0 {
            max / min
        } else {
            f64::INFINITY
        };
        Self {
            norm: max,
            condition,
        }
    }

    /// One bracket of eq. 28, 1/‖E‖ + α κ(E), with ‖E‖ floored at [`NORM_FLOOR`] and κ
    /// clamped at [`CONDITION_CAP`] (s²/m).
    #[must_use]
    #[inline]
    pub fn cost_term(&self, alpha: f64) -> f64 {
        1.0 / self.norm.max(NORM_FLOOR) + alpha * self.condition.min(CONDITION_CAP)
    }
}

/// The local cost of eq. 28:
/// C = [1/‖E0‖ + α0 κ(E0)] + wv [1/‖Ev‖ + αv κ(Ev)] (s²/m, with the clamps of
/// [`Transmission::cost_term`]). A missing Ev (singular configuration) counts as Ev = 0.
#[must_use]
pub fn local_cost(w: &CostWeights, zero: &Transmission, max_speed: Option<&Transmission>) -> f64 {
    let singular = Transmission {
        norm: 0.0,
        condition: f64::INFINITY,
    };
    zero.cost_term(w.alpha_zero)
        + w.weight_max_speed * max_speed.unwrap_or(&singular).cost_term(w.alpha_max_speed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_singular_values_match_nalgebra_svd() {
        let m = DMatrix::from_row_slice(2, 3, &[1.0, -2.0, 0.5, 3.0, 0.25, -1.5]);
        let ours = singular_values(&m).unwrap();
        let mut svd: Vec<f64> = m
            .clone()
            .svd(false, false)
            .singular_values
            .iter()
            .copied()
            .collect();
        svd.sort_by(|a, b| b.total_cmp(a));
        for (a, b) in ours.iter().zip(&svd) {
            assert!((a - b).abs() < 1e-12 * b.max(1.0), "{a} vs {b}");
        }
    }

    #[test]
    fn small_singular_value_keeps_relative_precision() {
        // σ ≈ (1, 1e-9): an eigenvalue formula alone would lose it entirely.
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 2e-9]);
        let sv = singular_values(&m).unwrap();
        let det = 2e-9;
        assert!((sv[0] * sv[1] - det).abs() < 1e-12 * det);
    }

    #[test]
    fn non_finite_input_is_none_not_a_panic_or_a_hang() {
        // A reliability finding: nalgebra's SVD panicked ("Singular value was NaN") or never returned on
        // a 3-row matrix holding inf or NaN (a 3R arm with an angular weight of 1e306).
        for bad in [f64::INFINITY, f64::NAN, f64::NEG_INFINITY] {
            let m = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, bad, 1.0, 0.0, 0.5, 1e300, 2.0]);
            assert_eq!(singular_values(&m), None);
            assert_eq!(Transmission::of(&m), None);
            let m2 = DMatrix::from_row_slice(2, 2, &[1.0, bad, 0.0, 1.0]);
            assert_eq!(extreme_singular_values(&m2), None);
        }
        // Finite but huge entries converge.
        let m =
            DMatrix::from_row_slice(3, 3, &[1e150, 2.0, 3.0, 0.0, 1e-150, 0.0, 0.5, 1e100, 2.0]);
        assert!(singular_values(&m).is_some());
    }

    #[test]
    fn reference_norm_and_condition() {
        let e0 = DMatrix::from_row_slice(
            2,
            2,
            &[
                2.10576241935217,
                -79.97476945857703,
                42.8659010969189,
                -21.301162945618373,
            ],
        );
        let t = Transmission::of(&e0).unwrap();
        assert!((t.norm - 84.10283237834972).abs() < 1e-10);
        assert!((t.condition - 2.0906252681742625).abs() < 1e-12);
    }

    #[test]
    fn gram_singular_values_match_the_svd_including_ill_conditioned_ones() {
        let mut state = 99u64;
        let mut rand = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for rows in [3, 4, 6] {
            for n in rows..=8 {
                for scale in [1.0, 1e-3, 1e-6, 1e-9] {
                    // A matrix with one direction shrunk by `scale`: κ about 1/scale.
                    let mut m = DMatrix::from_fn(rows, n, |_, _| rand());
                    let row = m.row(0) * scale;
                    m.set_row(0, &row);
                    let (max, min) = gram_extreme_singular_values(&m).unwrap();
                    let sv = singular_values(&m).unwrap();
                    let (smax, smin) = (sv[0], sv[rows - 1]);
                    assert!(
                        (max - smax).abs() <= 1e-13 * smax,
                        "{rows}x{n} {scale}: {max} vs {smax}"
                    );
                    // The SVD's own small singular values carry an error of about 1e-16·σ_max.
                    assert!(
                        (min - smin).abs() <= 1e-9 * smin + 1e-14 * smax,
                        "{rows}x{n} {scale}: {min} vs {smin}"
                    );
                    if rows == 3 && n == 3 {
                        // Square: σ₁σ₂σ₃ = |det M|, to full relative precision.
                        let det = m.determinant().abs();
                        let ours = max * sv[1] * min;
                        assert!((ours - det).abs() <= 1e-9 * det, "{scale}: {ours} vs {det}");
                    }
                }
            }
        }
        // Rank-deficient: σ_min = 0 to rounding.
        let m = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0]);
        let (max, min) = gram_extreme_singular_values(&m).unwrap();
        assert!(min <= 1e-15 * max);
    }
}
