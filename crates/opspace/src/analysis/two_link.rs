//! The closed-form fast path for the paper's two-link arm (n = m = 2), eqs. 29 to 33.
//!
//! The kernel rests on one exact observation: turning joint 1 rotates the whole arm, so
//! J(q1, q2) = R(q1) J(0, q2) and A, A⁻¹, B̃ and C̃ depend on q2 alone. Then
//! E(q1, q2) = R(q1) E(0, q2), and since a rotation changes neither singular values nor
//! the inscribed radius, every figure at (q1, q2) follows from per-q2 constants and the
//! gravity torque g(q1, q2), which sets γ0 and γv. A workspace map therefore pays for
//! the operational model once per q2 row and only a few dozen flops per cell.

use crate::analysis::available_torque::margin;
use crate::analysis::figure::Sample;
use crate::analysis::operational::{mass_matrix_singular, MASS_CONDITION_LIMIT, SINGULAR_ISOTROPY};
use crate::analysis::transmission::{two_by_two, Transmission, RANK_TOLERANCE};
use crate::error::DesignError;
use crate::model::planar::{Arm, CostWeights};

/// Closed-form joint-space dynamics and operational-space constants of a 2R arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoLink {
    l1: f64,
    l2: f64,
    m1: f64,
    m2: f64,
    r1: [f64; 2],
    r2: [f64; 2],
    /// Ĩ_i = I_i + m_i (r_x² + r_y²), inertia about the joint (kg·m²); Ĩ1 holds joint 1's
    /// armature too (it is on A₁₁ only, as Ĩ1 is).
    i1_joint: f64,
    i2_joint: f64,
    /// Joint 2's armature (kg·m²), on A₂₂ only.
    armature2: f64,
    /// I₂ about link 2's centre of mass (kg·m²), for det A without cancellation.
    i2_com: f64,
    gravity: f64,
    peak: [[f64; 2]; 2],
    at_speed: [[f64; 2]; 2],
    speed: [f64; 2],
    cost: CostWeights,
    /// ι₀ of w(q).
    singularity_margin: f64,
    /// g(q) = (g2 + c c1 + d s1, g2) with g2 = a c12 + b s12 (N·m): eq. 33's constants.
    gravity_coeff: [f64; 4],
    /// The angle of the segment from joint 2 to the tool point to link 2 (rad; 0 without
    /// a tool offset): link 2 is that segment here (`l2` its length, `r2` in its frame),
    /// so that the closed form's q2 is the configuration's q2 plus this angle.
    turn: f64,
}

/// The per-q2 constants of the kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column {
    c2: f64,
    s2: f64,
    /// |e1|², |e2|², e1·e2 and det E for E = J(0, q2) A⁻¹, and |e1|, |e2|.
    e11: f64,
    e22: f64,
    e1_len: f64,
    e2_len: f64,
    e12: f64,
    det_e: f64,
    /// C̃ [q̇̄²] (N·m) and ν = |B̃| [q̇̄q̇̄] (N·m); zero when `singular`.
    centrifugal: [f64; 2],
    nu: [f64; 2],
    singular: bool,
    /// A(q2) is not positive definite in f64 (the general path's Cholesky fails there).
    mass_singular: bool,
    /// σ_min/σ_max of J (dimensionless).
    isotropy: f64,
    /// The singularity factor S(ι/ι₀) of w(q).
    singular_weight: f64,
    /// g2 = g2c c1 + g2s s1 at this q2 (N·m).
    g2c: f64,
    g2s: f64,
    /// 1/|J_1| and 1/|J_2| (1/m), the reciprocal lengths of J's columns (0 for a column of
    /// length 0): the isotropic force's factors, one division per row, not per cell.
    inv_j_len: [f64; 2],
}

impl Column {
    /// The error the general path reports where A(q2) is numerically singular (its
    /// figures would be NaN): extreme designs only, a validated A is positive definite.
    ///
    /// # Errors
    /// [`mass_matrix_singular`], naming `links`.
    pub fn check(&self) -> Result<(), DesignError> {
        if self.mass_singular {
            Err(mass_matrix_singular("links"))
        } else {
            Ok(())
        }
    }
}

impl TwoLink {
    /// The closed form for `arm`, or `None` unless n = 2 and m = 2.
    #[must_use]
    pub fn new(arm: &Arm) -> Option<Self> {
        if !arm.is_two_link() {
            return None;
        }
        let [a, mut b] = [arm.links()[0], arm.links()[1]];
        // With a tool offset link 2 is the segment to the tool point: its centre of mass
        // turned into the segment's frame (moments about the joint are unchanged).
        let (l2, turn) = arm.last_segment();
        if turn != 0.0 {
            let (s, c) = turn.sin_cos();
            b.com = [c * b.com[0] + s * b.com[1], c * b.com[1] - s * b.com[0]];
        }
        let lim = |l: crate::model::planar::TorqueLimits| [l.min, l.max];
        Some(Self {
            turn,
            l1: a.length,
            l2,
            m1: a.mass,
            m2: b.mass,
            r1: a.com,
            r2: b.com,
            i1_joint: a.inertia + a.mass * (a.com[0] * a.com[0] + a.com[1] * a.com[1]) + a.armature,
            i2_joint: b.inertia + b.mass * (b.com[0] * b.com[0] + b.com[1] * b.com[1]),
            i2_com: b.inertia,
            armature2: b.armature,
            gravity: arm.gravity(),
            peak: [lim(a.limits_zero), lim(b.limits_zero)],
            at_speed: [lim(a.limits_max_speed), lim(b.limits_max_speed)],
            speed: [a.max_speed, b.max_speed],
            cost: arm.workspace().cost_weights(),
            singularity_margin: arm.workspace().singularity_margin(),
            gravity_coeff: [
                b.mass * b.com[0] * arm.gravity(),
                -b.mass * b.com[1] * arm.gravity(),
                (a.mass * a.com[0] + b.mass * a.length) * arm.gravity(),
                -a.mass * a.com[1] * arm.gravity(),
            ],
        })
    }

    /// The closed form's q2 of a configuration's q2: the segment to the tool point's angle
    /// to link 1 ([`crate::model::planar::Arm::last_segment`]).
    #[must_use]
    pub fn segment_angle(&self, q2: f64) -> f64 {
        if self.turn == 0.0 {
            q2
        } else {
            q2 + self.turn
        }
    }

    /// A configuration's q2 of the closed form's (the inverse of
    /// [`TwoLink::segment_angle`], wrapped to (−π, π] where a tool offset turns it).
    #[must_use]
    pub fn joint_angle(&self, segment: f64) -> f64 {
        if self.turn == 0.0 {
            segment
        } else {
            crate::dynamics::kinematics::wrap_angle(segment - self.turn)
        }
    }

    /// The per-q2 constants of a configuration's q2 (rad).
    #[must_use]
    pub fn column_at(&self, q2: f64) -> Column {
        let (s2, c2) = self.segment_angle(q2).sin_cos();
        self.column(c2, s2)
    }

    /// k1 = m2 l1 (r_x2 c2 − r_y2 s2) and k2 = m2 l1 (r_x2 s2 + r_y2 c2) of eqs. 30 and 31.
    fn k(&self, c2: f64, s2: f64) -> (f64, f64) {
        let ml = self.m2 * self.l1;
        (
            ml * (self.r2[0] * c2 - self.r2[1] * s2),
            ml * (self.r2[0] * s2 + self.r2[1] * c2),
        )
    }

    /// A(q2) = [[Ĩ1 + Ĩ2 + m2 l1² + 2k1, Ĩ2 + k1], [Ĩ2 + k1, Ĩ2 + α2]] (kg·m²), with α2 joint
    /// 2's armature (joint 1's is in Ĩ1).
    #[must_use]
    pub fn mass_matrix(&self, q2: f64) -> [[f64; 2]; 2] {
        let q2 = self.segment_angle(q2);
        let (k1, _) = self.k(q2.cos(), q2.sin());
        let a11 = self.i1_joint + self.i2_joint + self.m2 * self.l1 * self.l1 + 2.0 * k1;
        let a12 = self.i2_joint + k1;
        [[a11, a12], [a12, self.i2_joint + self.armature2]]
    }

    /// b(q, q̇) = (−2k2 q̇1q̇2 − k2 q̇2², k2 q̇1²) (N·m).
    #[must_use]
    pub fn coriolis_torque(&self, q2: f64, qd: [f64; 2]) -> [f64; 2] {
        let q2 = self.segment_angle(q2);
        let (_, k2) = self.k(q2.cos(), q2.sin());
        [
            -2.0 * k2 * qd[0] * qd[1] - k2 * qd[1] * qd[1],
            k2 * qd[0] * qd[0],
        ]
    }

    /// g(q), eq. 33 (N·m).
    #[must_use]
    pub fn gravity_torque(&self, q: [f64; 2]) -> [f64; 2] {
        let (s1, c1) = q[0].sin_cos();
        let (s12, c12) = (q[0] + self.segment_angle(q[1])).sin_cos();
        self.gravity_from_trig(c1, s1, c12, s12)
    }

    fn gravity_from_trig(&self, c1: f64, s1: f64, c12: f64, s12: f64) -> [f64; 2] {
        let g2 = self.m2 * (self.r2[0] * c12 - self.r2[1] * s12) * self.gravity;
        let g1 = g2
            + self.m1 * (self.r1[0] * c1 - self.r1[1] * s1) * self.gravity
            + self.m2 * self.l1 * c1 * self.gravity;
        [g1, g2]
    }

    /// Λ by eq. 30 (kg), expressed in the frame of link 2 (x along the link; the paper's
    /// printed form; with a tool offset, of the segment to the tool point), or `None` where
    /// s2 = 0 or where joint 2 has an armature (which the paper's arm has not, and eq. 30
    /// leaves out). In the base frame Λ = R(q1+q2) Λ₂ R(q1+q2)ᵀ.
    #[must_use]
    pub fn lambda(&self, q2: f64) -> Option<[[f64; 2]; 2]> {
        let (s2, c2) = self.segment_angle(q2).sin_cos();
        if s2 == 0.0 || self.armature2 != 0.0 {
            return None;
        }
        let (k1, _) = self.k(c2, s2);
        let (l1, l2, i1, i2) = (self.l1, self.l2, self.i1_joint, self.i2_joint);
        // λ11 as derived from J⁻ᵀ A J⁻¹ in this frame. The OCR of eq. 30 prints
        // [(Ĩ1 − Ĩ2 + m2 l1²) l2² − 2(Ĩ2 + k1) l1 l2 c2 + Ĩ2 l1² s2²]/(l1 l2 s2)², which is
        // not positive definite (it goes negative at q2 = 0.4 for the Fig. 5 arm); λ12 and
        // λ22 are as printed.
        let l11 = ((i1 + self.m2 * l1 * l1) * l2 * l2 - 2.0 * k1 * l1 * l2 * c2
            + i2 * l1 * l1 * c2 * c2)
            / (l1 * l2 * s2).powi(2);
        let l12 = (k1 * l2 - i2 * l1 * c2) / (l1 * l2 * l2 * s2);
        let l22 = i2 / (l2 * l2);
        // Eq. 30 has no q1: it is Λ expressed in the frame of link 2 (x along link 2).
        Some([[l11, l12], [l12, l22]])
    }

    /// The per-q2 constants; `c2`, `s2` are cos q2 and sin q2 of the closed form's q2
    /// ([`TwoLink::segment_angle`]: the configuration's q2 without a tool offset).
    #[must_use]
    pub fn column(&self, c2: f64, s2: f64) -> Column {
        let (k1, k2) = self.k(c2, s2);
        let (l1, l2) = (self.l1, self.l2);
        let a11 = self.i1_joint + self.i2_joint + self.m2 * l1 * l1 + 2.0 * k1;
        let a12 = self.i2_joint + k1;
        let a22 = self.i2_joint + self.armature2;
        // det A = A₁₁A₂₂ − A₁₂² = Ĩ1 Ĩ2 + m2 l1² I2 + k2² + α2 A₁₁ (with k1² + k2² =
        // m2² l1² |r2|²): a sum of non-negative terms, exact where the difference cancels.
        let det_a = self.i1_joint * self.i2_joint
            + self.m2 * l1 * l1 * self.i2_com
            + k2 * k2
            + self.armature2 * a11;
        // The general path's test: tr(A)·tr(A⁻¹) = (A₁₁ + A₂₂)²/det A.
        let trace = a11 + a22;
        let mass_singular = !crate::error::at_most(trace * trace, MASS_CONDITION_LIMIT * det_a);
        // J at q1 = 0.
        let (j11, j12, j21, j22) = (-l2 * s2, -l2 * s2, l1 + l2 * c2, l2 * c2);
        let det_j = l1 * l2 * s2;
        // E = J A⁻¹ with A⁻¹ = [[a22, −a12], [−a12, a11]] / det A (one division: the
        // Cartesian map builds a column for every cell).
        let inv_det_a = 1.0 / det_a;
        let e = [
            [
                (j11 * a22 - j12 * a12) * inv_det_a,
                (-j11 * a12 + j12 * a11) * inv_det_a,
            ],
            [
                (j21 * a22 - j22 * a12) * inv_det_a,
                (-j21 * a12 + j22 * a11) * inv_det_a,
            ],
        ];
        let e11 = e[0][0] * e[0][0] + e[1][0] * e[1][0];
        let e22 = e[0][1] * e[0][1] + e[1][1] * e[1][1];
        let e12 = e[0][0] * e[0][1] + e[1][0] * e[1][1];
        let det_e = det_j * inv_det_a;
        let jp = j11 * j11 + j21 * j21 + j12 * j12 + j22 * j22;
        let (js1, js2) = two_by_two(
            j11 * j11 + j12 * j12,
            j11 * j21 + j12 * j22,
            j21 * j21 + j22 * j22,
            det_j.abs(),
        );
        let isotropy = if jp > 0.0 { js2 / js1 } else { 0.0 };
        let singular = isotropy <= SINGULAR_ISOTROPY;
        let (mut centrifugal, mut nu) = ([0.0; 2], [0.0; 2]);
        if !singular {
            // A J⁻¹ v for the h coefficient vectors; J⁻¹ = [[j22, −j12], [−j21, j11]] / det J.
            let inv_det_j = 1.0 / det_j;
            let a_jinv = |v: [f64; 2]| {
                let w = [
                    (j22 * v[0] - j12 * v[1]) * inv_det_j,
                    (-j21 * v[0] + j11 * v[1]) * inv_det_j,
                ];
                [a11 * w[0] + a12 * w[1], a12 * w[0] + a22 * w[1]]
            };
            // h = h11 q̇1² + h12 q̇1q̇2 + h22 q̇2² at q1 = 0; b likewise.
            let h11 = a_jinv([-(l1 + l2 * c2), -l2 * s2]);
            let h12 = a_jinv([-2.0 * l2 * c2, -2.0 * l2 * s2]);
            let h22 = a_jinv([-l2 * c2, -l2 * s2]);
            let c_col1 = [-h11[0], k2 - h11[1]];
            let c_col2 = [-k2 - h22[0], -h22[1]];
            let b_col = [-2.0 * k2 - h12[0], -h12[1]];
            let (v1, v2) = (self.speed[0] * self.speed[0], self.speed[1] * self.speed[1]);
            let v12 = self.speed[0] * self.speed[1];
            centrifugal = [
                c_col1[0] * v1 + c_col2[0] * v2,
                c_col1[1] * v1 + c_col2[1] * v2,
            ];
            nu = [b_col[0].abs() * v12, b_col[1].abs() * v12];
        }
        let [ga, gb, _, _] = self.gravity_coeff;
        Column {
            mass_singular,
            c2,
            s2,
            singular_weight: crate::analysis::weights::smoothstep(
                isotropy / self.singularity_margin,
            ),
            g2c: ga * c2 + gb * s2,
            g2s: gb * c2 - ga * s2,
            inv_j_len: [j11.hypot(j21), j12.hypot(j22)]
                .map(|l| if l > 0.0 { 1.0 / l } else { 0.0 }),
            e11,
            e22,
            e1_len: e11.sqrt(),
            e2_len: e22.sqrt(),
            e12,
            det_e,
            centrifugal,
            nu,
            singular,
            isotropy,
        }
    }

    /// The map figures at (q1, q2) from the column constants, cos q1, sin q1 and the
    /// joint-range part of w(q) (`edge_weight`).
    #[must_use]
    #[inline(always)]
    pub fn sample(&self, col: &Column, c1: f64, s1: f64, edge_weight: f64) -> Sample {
        // Eq. 33 with c12, s12 expanded: g2 = a c12 + b s12 = g2c c1 + g2s s1.
        let g2 = col.g2c * c1 + col.g2s * s1;
        let g = [
            g2 + self.gravity_coeff[2] * c1 + self.gravity_coeff[3] * s1,
            g2,
        ];
        let mut saturated_zero = 0u16;
        let mut gamma0 = [0.0; 2];
        for i in 0..2 {
            match margin(self.peak[i][0] - g[i], self.peak[i][1] - g[i]) {
                Some(v) => gamma0[i] = v,
                None => saturated_zero |= 1 << i,
            }
        }
        let (r0, t0) = Self::scaled(col, gamma0);
        let iso_force = Self::iso_force(col, gamma0, saturated_zero);
        let mut saturated_max_speed = 0u16;
        let mut gammav = [0.0; 2];
        if col.singular {
            saturated_max_speed = 0b11;
        } else {
            for i in 0..2 {
                let load = g[i] + col.centrifugal[i];
                match margin(
                    self.at_speed[i][0] - load + col.nu[i],
                    self.at_speed[i][1] - load - col.nu[i],
                ) {
                    Some(v) => gammav[i] = v,
                    None => saturated_max_speed |= 1 << i,
                }
            }
        }
        let (rv, tv) = Self::scaled(col, gammav);
        self.assemble(
            (r0, t0),
            (rv, tv),
            edge_weight * col.singular_weight,
            iso_force,
            [saturated_zero, saturated_max_speed],
        )
    }

    /// A cell's [`Sample`] from its two scaled transmissions (radius, ‖·‖ and κ), its weight
    /// and saturation masks; eq. 28 for the local cost.
    #[inline(always)]
    fn assemble(
        &self,
        (r0, t0): (f64, Transmission),
        (rv, tv): (f64, Transmission),
        weight: f64,
        iso_force: f64,
        [saturated_zero, saturated_max_speed]: [u16; 2],
    ) -> Sample {
        Sample {
            iso_accel_zero: r0,
            iso_accel_max_speed: rv,
            norm_e_zero: t0.norm,
            cond_e_zero: t0.condition,
            norm_e_max_speed: tv.norm,
            cond_e_max_speed: tv.condition,
            local_cost: t0.cost_term(self.cost.alpha_zero)
                + self.cost.weight_max_speed * tv.cost_term(self.cost.alpha_max_speed),
            weight,
            iso_force,
            saturated_zero,
            saturated_max_speed,
        }
    }

    /// The isotropic force from the available torques at zero speed: min_i γ_i/|J_i|
    /// ([`crate::analysis::measures::iso_force`]), 0 where a joint saturates.
    #[inline(always)]
    fn iso_force(col: &Column, gamma0: [f64; 2], saturated_zero: u16) -> f64 {
        let mut iso = f64::INFINITY;
        for i in 0..2 {
            if col.inv_j_len[i] > 0.0 {
                iso = iso.min(gamma0[i] * col.inv_j_len[i]);
            }
        }
        if saturated_zero != 0 || !iso.is_finite() {
            0.0
        } else {
            iso
        }
    }

    /// The figures of a row of cells at one q2: `cells[k]` = (cos q1, sin q1, the q1 part of
    /// the edge weight), `wy` the q2 part; `out[k]` receives what [`TwoLink::sample`] gives
    /// for that cell, bit for bit (the same operations in the same order). The work runs in
    /// stages over blocks of cells, branch-free, so that the compiler can vectorize it.
    pub fn fill_row(
        &self,
        col: &Column,
        cells: &[(f64, f64, f64)],
        wy: f64,
        out: &mut [Option<Sample>],
    ) {
        let mut slots = out.iter_mut();
        self.row_with(col, cells, wy, |sample| {
            if let Some(slot) = slots.next() {
                *slot = Some(sample);
            }
        });
    }

    /// [`TwoLink::fill_row`], handing each cell's figures to `emit` in order (appending
    /// to fresh storage writes each cell once).
    pub fn row_with(
        &self,
        col: &Column,
        cells: &[(f64, f64, f64)],
        wy: f64,
        mut emit: impl FnMut(Sample),
    ) {
        const BLOCK: usize = 32;
        for block in cells.chunks(BLOCK) {
            let n = block.len();
            let mut gamma0 = [[0.0; 2]; BLOCK];
            let mut gammav = [[0.0; 2]; BLOCK];
            let mut sat0 = [0u16; BLOCK];
            let mut satv = [0u16; BLOCK];
            for k in 0..n {
                let (c1, s1, _) = block[k];
                let g2 = col.g2c * c1 + col.g2s * s1;
                let g = [
                    g2 + self.gravity_coeff[2] * c1 + self.gravity_coeff[3] * s1,
                    g2,
                ];
                for i in 0..2 {
                    let (lo, hi) = (self.peak[i][0] - g[i], self.peak[i][1] - g[i]);
                    let ok = lo < 0.0 && hi > 0.0;
                    gamma0[k][i] = if ok { (-lo).min(hi) } else { 0.0 };
                    sat0[k] |= u16::from(!ok) << i;
                    let load = g[i] + col.centrifugal[i];
                    let lo = self.at_speed[i][0] - load + col.nu[i];
                    let hi = self.at_speed[i][1] - load - col.nu[i];
                    let ok = lo < 0.0 && hi > 0.0 && !col.singular;
                    gammav[k][i] = if ok { (-lo).min(hi) } else { 0.0 };
                    satv[k] |= u16::from(!ok) << i;
                }
            }
            let mut zero = [(0.0, 0.0, 0.0); BLOCK];
            let mut max_speed = [(0.0, 0.0, 0.0); BLOCK];
            for k in 0..n {
                let (r, t) = Self::scaled(col, gamma0[k]);
                zero[k] = (r, t.norm, t.condition);
                let (r, t) = Self::scaled(col, gammav[k]);
                max_speed[k] = (r, t.norm, t.condition);
            }
            for k in 0..n {
                let t0 = Transmission {
                    norm: zero[k].1,
                    condition: zero[k].2,
                };
                let tv = Transmission {
                    norm: max_speed[k].1,
                    condition: max_speed[k].2,
                };
                emit(self.assemble(
                    (zero[k].0, t0),
                    (max_speed[k].0, tv),
                    block[k].2 * wy * col.singular_weight,
                    Self::iso_force(col, gamma0[k], sat0[k]),
                    [sat0[k], satv[k]],
                ));
            }
        }
    }

    /// Inscribed radius, ‖M‖ and κ(M) of M = E diag(γ): with Gram entries p, q, r and
    /// |det M| = γ1 γ2 |det E|, σ1² = (p + r)/2 + √((p − r)²/4 + q²), κ = σ1²/|det M|,
    /// radius = |det M|/max(|m1|, |m2|).
    #[inline(always)]
    fn scaled(col: &Column, gamma: [f64; 2]) -> (f64, Transmission) {
        let (g1, g2) = (gamma[0], gamma[1]);
        let det = (g1 * g2 * col.det_e).abs();
        let (p, r) = (g1 * g1 * col.e11, g2 * g2 * col.e22);
        let q = g1 * g2 * col.e12;
        let s1_sq = 0.5 * (p + r) + (0.25 * (p - r) * (p - r) + q * q).sqrt();
        let norm = s1_sq.sqrt();
        // max(|m1|, |m2|) = max(γ1 |e1|, γ2 |e2|): no square root per cell.
        let longest = (g1 * col.e1_len).max(g2 * col.e2_len);
        let radius = if longest > 0.0 { det / longest } else { 0.0 };
        // κ = σ1/σ2 with σ2 = |det|/σ1; rank-deficient as in `Transmission::from_extremes`.
        let condition = if det > RANK_TOLERANCE * s1_sq && norm > 0.0 {
            s1_sq / det
        } else {
            f64::INFINITY
        };
        (radius, Transmission { norm, condition })
    }

    /// The map figures at one configuration (rad).
    ///
    /// # Errors
    /// As [`Column::check`].
    pub fn sample_at(&self, q: [f64; 2], edge_weight: f64) -> Result<Sample, DesignError> {
        let (s1, c1) = q[0].sin_cos();
        let col = self.column_at(q[1]);
        col.check()?;
        Ok(self.sample(&col, c1, s1, edge_weight))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::figure::Sample;
    use crate::analysis::planar::analyze;
    use crate::analysis::weights::edge_weight;
    use crate::dynamics::kinematics::forward;
    use crate::dynamics::planar::{coriolis_torque, gravity_torque, mass_matrix};
    use crate::model::planar::preset;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        if a.is_infinite() || b.is_infinite() {
            return a == b;
        }
        (a - b).abs() <= rel * a.abs().max(b.abs()).max(1.0)
    }

    fn assert_samples_agree(fast: &Sample, general: &Sample, rel: f64) {
        let pairs = [
            ("r0", fast.iso_accel_zero, general.iso_accel_zero),
            ("rv", fast.iso_accel_max_speed, general.iso_accel_max_speed),
            ("|E0|", fast.norm_e_zero, general.norm_e_zero),
            ("k(E0)", fast.cond_e_zero, general.cond_e_zero),
            ("|Ev|", fast.norm_e_max_speed, general.norm_e_max_speed),
            ("k(Ev)", fast.cond_e_max_speed, general.cond_e_max_speed),
            ("cost", fast.local_cost, general.local_cost),
            ("w", fast.weight, general.weight),
            ("iso force", fast.iso_force, general.iso_force),
        ];
        for (name, a, b) in pairs {
            assert!(close(a, b, rel), "{name}: fast {a} vs general {b}");
        }
        assert_eq!(fast.saturated_zero, general.saturated_zero);
        assert_eq!(fast.saturated_max_speed, general.saturated_max_speed);
    }

    #[test]
    fn closed_form_agrees_with_general_algorithm() {
        for name in [
            "khatib-burdick-1986-initial",
            "khatib-burdick-1986-optimized",
        ] {
            for tool in [None, Some(([0.12, -0.07, 0.0], [0.0, 0.0, 0.4]))] {
                let mut d = preset(name).unwrap();
                d.links[1].com[1] = 0.03; // exercise the r_y terms too
                                          // A tool point off the link's end: link 2 becomes the segment to it.
                d.tool = tool.map(|(xyz, rpy)| crate::model::body::FrameSpec { xyz, rpy });
                let arm = Arm::try_new(&d).unwrap();
                let tl = TwoLink::new(&arm).unwrap();
                for &(q1, q2) in &[
                    (0.3, 1.2),
                    (-2.1, -0.7),
                    (1.0, 2.9),
                    (3.0, 0.05),
                    (-0.4, -2.6),
                ] {
                    let chain = forward(&arm, &[q1, q2]);
                    let a = mass_matrix(&arm, &chain);
                    let a_cf = tl.mass_matrix(q2);
                    let b = coriolis_torque(&arm, &chain, &[1.3, -0.8]);
                    let b_cf = tl.coriolis_torque(q2, [1.3, -0.8]);
                    let g = gravity_torque(&arm, &chain);
                    let g_cf = tl.gravity_torque([q1, q2]);
                    for i in 0..2 {
                        for j in 0..2 {
                            assert!((a[(i, j)] - a_cf[i][j]).abs() < 1e-12);
                        }
                        assert!((b[i] - b_cf[i]).abs() < 1e-12);
                        assert!((g[i] - g_cf[i]).abs() < 1e-12);
                    }
                    let full = analyze(&arm, &[q1, q2], &[]).unwrap();
                    let ew = edge_weight(arm.workspace(), &[q1, q2]);
                    let fast = tl.sample_at([q1, q2], ew).unwrap();
                    assert_samples_agree(&fast, &Sample::from(&full), 1e-12);
                }
            }
        }
    }

    #[test]
    fn row_kernel_equals_cell_kernel_bit_for_bit() {
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        // Weak motors so that some cells saturate, at rest and at speed.
        d.links[0].actuator.peak_torque = 90.0;
        d.links[0].actuator.torque_at_max_speed = 80.0;
        let arm = Arm::try_new(&d).unwrap();
        let tl = TwoLink::new(&arm).unwrap();
        let cells: Vec<(f64, f64, f64)> = (0..77)
            .map(|k| {
                let (s1, c1) = (-3.0 + 0.08 * k as f64).sin_cos();
                (c1, s1, 0.25 + 0.01 * k as f64)
            })
            .collect();
        let mut saturated = 0;
        for q2 in [0.0f64, 0.3, 1.2, 2.9] {
            let col = tl.column(q2.cos(), q2.sin());
            let mut row = vec![None; cells.len()];
            tl.fill_row(&col, &cells, 0.7, &mut row);
            for (&(c1, s1, wx), got) in cells.iter().zip(&row) {
                let want = tl.sample(&col, c1, s1, wx * 0.7);
                let got = got.unwrap();
                // Bit for bit, NaN-free: compare the representations.
                let bits = |s: &Sample| s.figures().map(f64::to_bits);
                assert_eq!(bits(&got), bits(&want));
                assert_eq!(got.saturated_zero, want.saturated_zero);
                assert_eq!(got.saturated_max_speed, want.saturated_max_speed);
                saturated += usize::from(got.saturated_zero != 0);
            }
        }
        assert!(saturated > 0, "the test must cover saturated cells");
    }

    #[test]
    fn eq_30_lambda_is_the_general_lambda_in_the_frame_of_link_2() {
        let arm = Arm::try_new(&preset("khatib-burdick-1986-initial").unwrap()).unwrap();
        let tl = TwoLink::new(&arm).unwrap();
        for (q1, q2) in [(0.0, 0.4), (0.3, 1.2), (-1.0, -2.0)] {
            let full = analyze(&arm, &[q1, q2], &[]).unwrap();
            let lambda = full.model.lambda.unwrap();
            let rot = nalgebra::Rotation2::new(q1 + q2).into_inner();
            let in_link2 = rot.transpose() * lambda.fixed_view::<2, 2>(0, 0) * rot;
            let eq30 = tl.lambda(q2).unwrap();
            for i in 0..2 {
                for j in 0..2 {
                    let d = (in_link2[(i, j)] - eq30[i][j]).abs();
                    assert!(
                        d < 1e-12 * lambda.abs().max(),
                        "Λ[{i},{j}]: {} vs {}",
                        in_link2[(i, j)],
                        eq30[i][j]
                    );
                }
            }
        }
    }

    #[test]
    fn singular_elbow_is_radius_zero_on_both_paths() {
        let arm = Arm::try_new(&preset("khatib-burdick-1986-initial").unwrap()).unwrap();
        let tl = TwoLink::new(&arm).unwrap();
        let fast = tl.sample_at([0.7, 0.0], 1.0).unwrap();
        let full = Sample::from(&analyze(&arm, &[0.7, 0.0], &[]).unwrap());
        assert_eq!(fast.iso_accel_zero, 0.0);
        assert_eq!(fast.iso_accel_max_speed, 0.0);
        assert_samples_agree(&fast, &full, 1e-12);
    }
}
