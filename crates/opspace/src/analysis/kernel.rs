//! The figures of one configuration of a chain without allocating: what every workspace
//! sample, map cell and summary computes (Λ, B̃, C̃, γ0, γv, E0, Ev, both radii, ‖E‖, κ, the
//! local cost and w(q)), on stack matrices of at most [`MAX_JOINTS`] joints and [`MAX_TASK`]
//! coordinates. [`crate::analysis::chain::analyze_chain`] computes the same numbers with
//! heap matrices it returns; the tests hold the two together.

use std::cmp::Ordering;

use crate::analysis::figure::Sample;
use crate::analysis::operational::{mass_matrix_singular, MASS_CONDITION_LIMIT, SINGULAR_ISOTROPY};
use crate::analysis::polytope::{inscribed_radii_scaled, three_row_scaled, MAX_TASK};
use crate::analysis::sample_of;
use crate::analysis::transmission::{
    gram_extremes_of, local_cost, three_row_extremes_from, Transmission,
};
use crate::analysis::weights::relaxation_weight;
use crate::columns::Columns;
use crate::dynamics::chain::{visit_velocity_products, Kinematics, Product, ProductTables};
use crate::error::DesignError;
use crate::model::chain::SerialChain;
use crate::model::planar::{limits, MAX_JOINTS};

const N: usize = MAX_JOINTS;

/// A Cholesky factor L (lower, L Lᵀ = A) of the leading k × k block, `None` unless positive
/// definite.
fn cholesky<const K: usize>(a: &[[f64; K]; K], k: usize) -> Option<[[f64; K]; K]> {
    let mut l = [[0.0; K]; K];
    for j in 0..k {
        let mut d = a[j][j];
        for p in 0..j {
            d -= l[j][p] * l[j][p];
        }
        if d.partial_cmp(&0.0) != Some(Ordering::Greater) {
            return None;
        }
        let ljj = d.sqrt();
        l[j][j] = ljj;
        // One division per column: the column's entries are scaled by its reciprocal.
        let inv = 1.0 / ljj;
        for i in j + 1..k {
            let mut v = a[i][j];
            for p in 0..j {
                v -= l[i][p] * l[j][p];
            }
            l[i][j] = v * inv;
        }
    }
    Some(l)
}

/// (L Lᵀ)⁻¹ = L⁻ᵀ L⁻¹ from the factor.
fn inverse_from_cholesky<const K: usize>(l: &[[f64; K]; K], k: usize) -> [[f64; K]; K] {
    let mut li = [[0.0; K]; K];
    for i in 0..k {
        li[i][i] = 1.0 / l[i][i];
        for j in 0..i {
            let mut v = 0.0;
            for p in j..i {
                v += l[i][p] * li[p][j];
            }
            li[i][j] = -v * li[i][i];
        }
    }
    let mut inv = [[0.0; K]; K];
    for i in 0..k {
        for j in 0..=i {
            let mut v = 0.0;
            for p in i..k {
                v += li[p][i] * li[p][j];
            }
            inv[i][j] = v;
            inv[j][i] = v;
        }
    }
    inv
}

fn overflow(quantity: &str) -> DesignError {
    DesignError::Overflow {
        field: "joints".into(),
        quantity: quantity.to_owned(),
    }
}

/// The figures of `chain` at `q` (q̇ = 0), as [`Sample::from`] the full analysis gives them.
///
/// # Errors
/// As [`crate::analysis::chain::analyze_chain`].
pub fn chain_figures(chain: &SerialChain, q: &[f64]) -> Result<Sample, DesignError> {
    chain_figures_and_tool(chain, q, &mut ProductTables::default()).map(|(s, _, _)| s)
}

/// [`chain_figures`] in `tables`, reused from one configuration to the next (what a loop
/// over configurations calls: the tables are neither allocated nor cleared per call).
///
/// # Errors
/// As [`crate::analysis::chain::analyze_chain`].
pub fn chain_figures_in(
    chain: &SerialChain,
    q: &[f64],
    tables: &mut ProductTables,
) -> Result<Sample, DesignError> {
    chain_figures_and_tool(chain, q, tables).map(|(s, _, _)| s)
}

/// [`chain_figures_in`], the tool point (m, in the base frame) and the tool's z axis (its
/// approach direction) of the same forward kinematics: what a capability map bins.
///
/// # Errors
/// As [`crate::analysis::chain::analyze_chain`].
pub fn chain_figures_and_tool(
    chain: &SerialChain,
    q: &[f64],
    tables: &mut ProductTables,
) -> Result<(Sample, glam::DVec3, glam::DVec3), DesignError> {
    chain.check_joint_vector("q", q, limits::ANGLE)?;
    // At most N and MAX_TASK, said so that the compiler drops the bounds checks.
    let n = chain.dof().min(N);
    let m = chain.task_dim().min(MAX_TASK);
    let joints = chain.joints();
    let k = Kinematics::of(chain, q);
    let composite = k.composite_inertias();
    // A by the composite-rigid-body algorithm, A⁻¹ by its Cholesky factor.
    let mut a = [[0.0; N]; N];
    for j in 0..n {
        let f = composite[j].apply(k.axes[j]);
        for i in 0..=j {
            let v = f.dot(k.axes[i]);
            a[i][j] = v;
            a[j][i] = v;
        }
        a[j][j] += joints[j].armature;
    }
    let l = cholesky(&a, n).ok_or_else(|| mass_matrix_singular("joints"))?;
    let a_inv = inverse_from_cholesky(&l, n);
    let trace = |x: &[[f64; N]; N]| (0..n).map(|i| x[i][i]).sum::<f64>();
    if !crate::error::at_most(trace(&a) * trace(&a_inv), MASS_CONDITION_LIMIT) {
        return Err(mass_matrix_singular("joints"));
    }
    // The task's rows of J, W, and E = J A⁻¹.
    let mut jt = [[0.0; N]; MAX_TASK];
    let mut w = [1.0; MAX_TASK];
    let mut columns = [(glam::DVec3::ZERO, glam::DVec3::ZERO); N];
    for (col, c) in columns.iter_mut().enumerate().take(n) {
        *c = k.tool_column(col);
    }
    for (r, c) in chain.coordinates().iter().enumerate() {
        let row = c.row();
        for col in 0..n {
            let (v, om) = columns[col];
            jt[r][col] = if row < 3 { v[row] } else { om[row - 3] };
        }
        if c.is_angular() {
            w[r] = chain.angular_weight();
        }
    }
    let mut e = [[0.0; N]; MAX_TASK];
    for r in 0..m {
        for c in 0..n {
            e[r][c] = (0..n).map(|i| jt[r][i] * a_inv[i][c]).sum();
        }
    }
    if !e[..m]
        .iter()
        .all(|row| row[..n].iter().all(|v| v.is_finite()))
    {
        return Err(overflow("E = J A⁻¹"));
    }
    // Column-major buffers for the singular values and the polytopes.
    let mut buf = [0.0; MAX_TASK * N];
    let column_major = |buf: &mut [f64; MAX_TASK * N], f: &dyn Fn(usize, usize) -> f64| {
        for c in 0..n {
            for r in 0..m {
                buf[c * m + r] = f(r, c);
            }
        }
    };
    column_major(&mut buf, &|r, c| w[r] * jt[r][c]);
    let (max, min) = gram_extremes_of(&Columns::new(&buf, m, n))
        .ok_or_else(|| overflow("the singular values of the weighted Jacobian WJ"))?;
    let isotropy = if max > 0.0 && m <= n { min / max } else { 0.0 };
    // Λ = (E Jᵀ)⁻¹ where it exists.
    let lambda = if isotropy > SINGULAR_ISOTROPY {
        let mut li = [[0.0; MAX_TASK]; MAX_TASK];
        for r in 0..m {
            for c in 0..m {
                li[r][c] = (0..n).map(|i| e[r][i] * jt[c][i]).sum();
            }
        }
        cholesky(&li, m).map(|f| inverse_from_cholesky(&f, m))
    } else {
        None
    };
    // g, the velocity products, B̃ and C̃.
    let up = crate::algebra::Motion {
        angular: glam::DVec3::ZERO,
        linear: -chain.gravity(),
    };
    let mut g = [0.0; N];
    for i in 0..n {
        g[i] = composite[i].apply(up).dot(k.axes[i]);
    }
    let gamma_zero = |i: usize| {
        let lim = joints[i].limits_zero;
        crate::analysis::available_torque::margin(lim.min - g[i], lim.max - g[i])
    };
    let mut gamma0 = [0.0; N];
    let mut saturated_zero = 0u16;
    for i in 0..n {
        match gamma_zero(i) {
            Some(v) => gamma0[i] = v,
            None => saturated_zero |= 1 << i,
        }
    }
    let mut gammav = [0.0; N];
    let mut saturated_max_speed = (1u16 << n) - 1;
    if let Some(lam) = &lambda {
        saturated_max_speed = 0;
        // (JᵀΛ)ᵀ = ΛJ (m × n), so that the sums over joints run along rows.
        let mut lj = [[0.0; N]; MAX_TASK];
        for c in 0..m {
            for i in 0..n {
                lj[c][i] = (0..m).map(|r| lam[c][r] * jt[r][i]).sum();
            }
        }
        let mut task_row = [0usize; MAX_TASK];
        for (r, c) in chain.coordinates().iter().enumerate() {
            task_row[r] = c.row();
        }
        // B̃ and C̃ column by column (β − JᵀΛη), weighed by the joints' top speeds: the
        // centrifugal load Σ_k C̃_ik s_k² and the worst Coriolis load Σ_{j<k} |B̃_i,jk| s_j s_k.
        let tilde = |beta: &[f64; N], eta: &[f64; 6]| {
            let mut v = *beta;
            for c in 0..m {
                let h = eta[task_row[c]];
                // All N entries (zero past n): a fixed length the compiler vectorises.
                for (x, l) in v.iter_mut().zip(&lj[c]) {
                    *x -= l * h;
                }
            }
            v
        };
        // The centrifugal load is linear in the columns: Σ_k s_k² (β_k − JᵀΛη_k) is
        // (Σ s_k² β_k) − JᵀΛ (Σ s_k² η_k), one projection instead of n.
        let mut speed = [0.0; N];
        for (s, j) in speed.iter_mut().zip(joints) {
            *s = j.max_speed;
        }
        let (mut beta_squares, mut eta_squares) = ([0.0; N], [0.0; 6]);
        let mut nu = [0.0; N];
        visit_velocity_products(&k, tables, |product, beta, eta| match product {
            Product::Square(kk) => {
                let s2 = speed[kk] * speed[kk];
                for (x, b) in beta_squares.iter_mut().zip(beta) {
                    *x += b * s2;
                }
                for (x, h) in eta_squares.iter_mut().zip(eta) {
                    *x += h * s2;
                }
            }
            Product::Pair(aa, bb) => {
                let s = speed[aa] * speed[bb];
                for (x, vi) in nu.iter_mut().zip(tilde(beta, eta)) {
                    *x += vi.abs() * s;
                }
            }
        });
        let centrifugal = tilde(&beta_squares, &eta_squares);
        for i in 0..n {
            let lim = joints[i].limits_max_speed;
            let (centrifugal, nu) = (centrifugal[i], nu[i]);
            let load = g[i] + centrifugal;
            match crate::analysis::available_torque::margin(
                lim.min - load + nu,
                lim.max - load - nu,
            ) {
                Some(v) => gammav[i] = v,
                None => saturated_max_speed |= 1 << i,
            }
        }
    }
    // E0 = W E N0 and Ev = W E Nv, their radii (one set of facet normals) and ‖·‖, κ.
    column_major(&mut buf, &|r, c| w[r] * e[r][c]);
    let we = Columns::new(&buf, m, n);
    let (r0, rv, t0, tv) = if m == 3 {
        // The position task: radii and singular values from one set of minors.
        let f = three_row_scaled(&we, [&gamma0[..n], &gammav[..n]]);
        let t = |s: usize| {
            let (max, min) = three_row_extremes_from(&f.gram[s], f.pair_minors[s], f.det[s]);
            Transmission::from_extremes(max, min)
        };
        (f.radii[0], f.radii[1], t(0), lambda.is_some().then(|| t(1)))
    } else {
        let [r0, rv] = inscribed_radii_scaled(&we, [&gamma0[..n], &gammav[..n]]);
        let mut scaled = [0.0; MAX_TASK * N];
        let transmission = |scaled: &mut [f64; MAX_TASK * N], gamma: &[f64; N]| {
            column_major(scaled, &|r, c| w[r] * e[r][c] * gamma[c]);
            gram_extremes_of(&Columns::new(&scaled[..], m, n))
                .map(|(x, y)| Transmission::from_extremes(x, y))
        };
        let t0 = transmission(&mut scaled, &gamma0).ok_or_else(|| overflow("E0 = W E N0"))?;
        let tv = if lambda.is_some() {
            Some(transmission(&mut scaled, &gammav).ok_or_else(|| overflow("Ev = W E Nv"))?)
        } else {
            None
        };
        (r0, rv, t0, tv)
    };
    let cost = local_cost(&chain.workspace().cost_weights(), &t0, tv.as_ref());
    let weight = relaxation_weight(chain.workspace(), q, isotropy);
    let norms = [t0.norm, tv.as_ref().map_or(0.0, |t| t.norm)];
    if !(r0.is_finite()
        && rv.is_finite()
        && cost.is_finite()
        && weight.is_finite()
        && norms.iter().all(|v| v.is_finite()))
    {
        return Err(overflow("the inscribed radii and the local cost"));
    }
    let mut lengths = [0.0; N];
    for (i, l) in lengths.iter_mut().enumerate().take(n) {
        *l = (0..m).map(|r| jt[r][i] * jt[r][i]).sum::<f64>().sqrt();
    }
    let mut limits = [crate::model::planar::TorqueLimits::symmetric(0.0); N];
    for (l, j) in limits.iter_mut().zip(joints) {
        *l = j.limits_zero;
    }
    let iso_force = crate::analysis::measures::iso_force(&lengths[..n], &g[..n], &limits[..n]);
    let sample = sample_of(
        [r0, rv],
        t0,
        tv,
        [cost, weight],
        iso_force,
        [saturated_zero, saturated_max_speed],
    );
    Ok((sample, k.tool_in_base, k.tool_rotation.z_axis))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::chain::analyze_chain;
    use crate::model::{chain_preset, ToolTask, CHAIN_PRESET_NAMES};

    fn close(a: f64, b: f64, scale: f64) -> bool {
        (a.is_infinite() && b.is_infinite()) || (a - b).abs() <= 1e-10 * scale.max(1e-300)
    }

    #[test]
    fn the_stack_figures_equal_the_full_analysis() {
        let mut state = 3u64;
        let mut rand = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut chains = Vec::new();
        for name in CHAIN_PRESET_NAMES {
            for task in [ToolTask::position(), ToolTask::pose()] {
                let mut d = chain_preset(name).unwrap();
                d.task = task;
                chains.push(SerialChain::try_new(&d).unwrap());
            }
        }
        for name in crate::PRESET_NAMES {
            let arm = crate::Arm::try_new(&crate::preset(name).unwrap()).unwrap();
            chains.push(crate::model::planar_chain::chain_of(&arm).unwrap());
        }
        for chain in &chains {
            for _ in 0..40 {
                let q: Vec<f64> = chain
                    .workspace()
                    .joint_ranges()
                    .iter()
                    .map(|r| r.min + rand() * (r.max - r.min))
                    .collect();
                let full = analyze_chain(chain, &q, &[]).map(|a| Sample::from(&a));
                let fast = chain_figures(chain, &q);
                let (Ok(s), Ok(f)) = (&full, &fast) else {
                    assert_eq!(full.is_ok(), fast.is_ok(), "{q:?}");
                    continue;
                };
                assert_eq!(s.saturated_zero, f.saturated_zero);
                assert_eq!(s.saturated_max_speed, f.saturated_max_speed, "{q:?}");
                let scale = s.norm_e_zero
                    * chain
                        .joints()
                        .iter()
                        .map(|j| j.limits_zero.max)
                        .fold(0.0, f64::max);
                assert!(
                    close(f.iso_accel_zero, s.iso_accel_zero, scale),
                    "r0 {f:?} {s:?}"
                );
                assert!(
                    close(f.iso_accel_max_speed, s.iso_accel_max_speed, scale),
                    "rv {f:?} {s:?}"
                );
                assert!(
                    close(f.norm_e_zero, s.norm_e_zero, s.norm_e_zero),
                    "{f:?} {s:?}"
                );
                assert!(
                    close(f.norm_e_max_speed, s.norm_e_max_speed, s.norm_e_zero),
                    "{f:?} {s:?}"
                );
                assert!(close(
                    f.cond_e_zero,
                    s.cond_e_zero,
                    s.cond_e_zero * s.cond_e_zero.min(1e6)
                ));
                assert!(
                    close(f.local_cost, s.local_cost, s.local_cost * 1e3),
                    "{f:?} {s:?}"
                );
                assert!((f.weight - s.weight).abs() <= 1e-10, "{f:?} {s:?}");
                assert!(
                    close(f.iso_force, s.iso_force, s.iso_force.max(1.0)),
                    "{f:?} {s:?}"
                );
            }
        }
    }
}
