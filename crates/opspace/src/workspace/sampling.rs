//! Randomised quasi-Monte Carlo over a joint box: the workspace figures of arms whose box
//! has more than two joints (a planar 3R arm, any spatial chain), where a grid is out of
//! reach (10 points a joint is 10⁷ configurations at n = 7).
//!
//! # The estimate and its error
//! The points are a Halton sequence (bases 2, 3, 5, …, one per joint) scaled to the joint
//! box. [`REPLICATES`] independent Cranley–Patterson rotations (each coordinate shifted by a
//! seeded uniform offset, modulo 1) of the same N/R points give R unbiased estimates; the
//! figure is their mean and its standard error the standard deviation of the R estimates
//! over √R. The quasi-random estimate converges close to 1/N instead of Monte Carlo's
//! 1/√N, and the replicates say how far it is from converged.
//!
//! ā0 and āv are plain means of r0 and rv over the box; the global cost is
//! Σ C(q) w(q) / Σ w(q), eq. 27 divided by ∫ w so that it reads in s²/m (as the grid
//! figures do).

use crate::analysis::figure::Sample;
use crate::dynamics::chain::ProductTables;
use crate::error::DesignError;
use crate::model::planar::JointRange;

/// Independent randomisations of the point set, for the standard error: 32, so that the
/// error itself is estimated with 31 degrees of freedom (with 8, two standard errors
/// covered about 91 % of Student's t with 7, and fewer where the tails are heavy).
pub const REPLICATES: usize = 32;

/// Most configurations of one summary (a 4096 × 4096 grid's worth; it fits a 32-bit `usize`).
pub const MAX_SAMPLES: usize = 1 << 24;

/// The default number of configurations of a summary (all replicates together): the
/// smallest power of two at which, over 50 seeds, the Panda's and the UR5's ā0, āv and
/// global cost lie within two standard errors of a 2²⁰-sample reference in at least 90 %
/// of seeds (`tests/error_bars.rs`; at 4 096 the Panda's cost did in 82 %: rare saturated
/// regions dominate it, and 128 points a replicate miss them unevenly).
pub const DEFAULT_SAMPLES: usize = 16_384;

/// The first primes: Halton's bases, one per joint.
const PRIMES: [u64; crate::model::planar::MAX_JOINTS] = [2, 3, 5, 7, 11, 13, 17, 19];

/// The radical inverse of `i` in base `b`: the digits of i mirrored about the point.
#[must_use]
pub fn radical_inverse(i: u64, b: u64) -> f64 {
    let inv = 1.0 / b as f64;
    let (mut f, mut x) = (inv, 0.0);
    // The same digits in 32-bit arithmetic where they fit (every index of a sequence of
    // MAX_SAMPLES): a 32-bit division is about twice as fast as a 64-bit one.
    if let (Ok(mut i), Ok(b)) = (u32::try_from(i), u32::try_from(b)) {
        while i > 0 {
            x += f64::from(i % b) * f;
            i /= b;
            f *= inv;
        }
        return x;
    }
    let mut i = i;
    while i > 0 {
        x += (i % b) as f64 * f;
        i /= b;
        f *= inv;
    }
    x
}

/// A small deterministic generator (SplitMix64) for the rotations.
fn split_mix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// A summary over the joint box, with the standard error of each figure.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BoxSummary {
    /// ā0 (m/s², weighted task units).
    pub mean_iso_accel_zero: f64,
    /// āv.
    pub mean_iso_accel_max_speed: f64,
    /// Σ C w / Σ w (s²/m); `None` when every sample has w = 0.
    pub global_cost: Option<f64>,
    /// Standard errors of the three (same units): of the means over the replicates, and
    /// of the pooled cost by the ratio estimator's linearisation.
    pub standard_error: [f64; 3],
    /// The clamped share of the weighted workspace: Σ w over the samples whose cost is the
    /// κ clamp's ([`Sample::cost_clamped`]) over Σ w, all replicates pooled.
    pub clamped_share: Option<f64>,
    /// The share of Σ C w the clamped samples make.
    pub clamped_cost_share: Option<f64>,
    /// Configurations evaluated (all replicates).
    pub samples: usize,
    /// The seed of the rotations.
    pub seed: u64,
}

/// Running sums of a summary: plain (or area-weighted) sums of r0 and rv, the w-weighted
/// sum of C: of a replicate of the box summaries, of a block of a grid's rows.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Sums {
    pub(crate) n: usize,
    /// Σ da: the count for a plain summary, the area for the joint-grid quadrature.
    pub(crate) area: f64,
    pub(crate) r0: f64,
    pub(crate) rv: f64,
    pub(crate) cw: f64,
    pub(crate) w: f64,
    /// Σ C w and Σ w of the samples whose cost is the clamp's.
    pub(crate) cw_clamped: f64,
    pub(crate) w_clamped: f64,
}

impl Sums {
    pub(crate) fn add(&mut self, s: &Sample) {
        self.add_weighted(s, 1.0);
    }

    /// Adds `s` as a cell of area `da` (1 for a plain mean; `x · 1.0` is `x` exactly).
    pub(crate) fn add_weighted(&mut self, s: &Sample, da: f64) {
        self.n += 1;
        self.area += da;
        self.r0 += s.iso_accel_zero * da;
        self.rv += s.iso_accel_max_speed * da;
        if s.weight > 0.0 {
            let (cw, w) = (s.local_cost * s.weight * da, s.weight * da);
            self.cw += cw;
            self.w += w;
            if s.cost_clamped() {
                self.cw_clamped += cw;
                self.w_clamped += w;
            }
        }
    }

    pub(crate) fn merge(&mut self, other: &Self) {
        self.n += other.n;
        self.area += other.area;
        self.r0 += other.r0;
        self.rv += other.rv;
        self.cw += other.cw;
        self.w += other.w;
        self.cw_clamped += other.cw_clamped;
        self.w_clamped += other.w_clamped;
    }
}

fn mean_and_error(values: &[f64]) -> (f64, f64) {
    let r = values.len() as f64;
    if values.is_empty() {
        return (0.0, 0.0);
    }
    let mean = values.iter().sum::<f64>() / r;
    if values.len() < 2 {
        return (mean, 0.0);
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (r - 1.0);
    (mean, (var / r).sqrt())
}

/// The Cranley–Patterson shifts of the [`REPLICATES`] rotations for `n` joints.
fn shifts_of(n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut state = seed;
    (0..REPLICATES)
        .map(|_| (0..n).map(|_| split_mix(&mut state)).collect())
        .collect()
}

/// Point `i` of the rotation `shift`, scaled to the box.
fn point(ranges: &[JointRange], shift: &[f64], i: usize, q: &mut [f64]) {
    for (j, qj) in q.iter_mut().enumerate() {
        *qj = rotated(&ranges[j], shift[j], halton(i, j));
    }
}

/// Coordinate `j` of the Halton point `i + 1` (the point 0 is the box's corner in every
/// base).
fn halton(i: usize, j: usize) -> f64 {
    radical_inverse(i as u64 + 1, PRIMES[j])
}

/// A Halton coordinate rotated by `shift` and scaled to `range`.
fn rotated(range: &JointRange, shift: f64, halton: f64) -> f64 {
    let u = (halton + shift).fract();
    range.min + u * (range.max - range.min)
}

/// The summaries' configurations of a joint box by index: configuration `s` is point
/// `s / REPLICATES` of replicate `s % REPLICATES`, the order [`BoxSampler`] visits, so that
/// the first k·[`REPLICATES`] configurations are those of a summary of that many samples.
#[derive(Debug, Clone)]
pub struct BoxSequence {
    ranges: Vec<JointRange>,
    shifts: Vec<Vec<f64>>,
}

impl BoxSequence {
    /// The sequence of the box `ranges` with the rotations seeded by `seed`.
    #[must_use]
    pub fn new(ranges: &[JointRange], seed: u64) -> Self {
        Self {
            ranges: ranges.to_vec(),
            shifts: shifts_of(ranges.len(), seed),
        }
    }

    /// Writes configuration `s` into `q` (one entry per joint, rad or m).
    pub fn configuration(&self, s: usize, q: &mut [f64]) {
        point(
            &self.ranges,
            &self.shifts[s % REPLICATES],
            s / REPLICATES,
            q,
        );
    }

    /// A reader of configurations in order: [`BoxSequence::configuration`]'s numbers, bit for
    /// bit, with the Halton point of [`REPLICATES`] consecutive configurations (one point
    /// under each rotation) computed once instead of once per configuration.
    #[must_use]
    pub fn cursor(&self) -> SequenceCursor<'_> {
        SequenceCursor {
            sequence: self,
            point: usize::MAX,
            halton: [0.0; crate::model::planar::MAX_JOINTS],
        }
    }
}

/// [`BoxSequence::cursor`].
#[derive(Debug, Clone)]
pub struct SequenceCursor<'a> {
    sequence: &'a BoxSequence,
    /// The Halton point in `halton`.
    point: usize,
    halton: [f64; crate::model::planar::MAX_JOINTS],
}

impl SequenceCursor<'_> {
    /// Writes configuration `s` into `q`, as [`BoxSequence::configuration`] does.
    pub fn configuration(&mut self, s: usize, q: &mut [f64]) {
        let i = s / REPLICATES;
        let n = q.len().min(self.halton.len());
        if i != self.point {
            for (j, h) in self.halton.iter_mut().enumerate().take(n) {
                *h = halton(i, j);
            }
            self.point = i;
        }
        let shift = &self.sequence.shifts[s % REPLICATES];
        for (j, qj) in q.iter_mut().enumerate().take(n) {
            *qj = rotated(&self.sequence.ranges[j], shift[j], self.halton[j]);
        }
    }
}

/// The global cost Σ C w / Σ w pooled over the replicates, and its standard error by the
/// ratio estimator's linearisation over them: the replicates' residuals
/// d_r = (Σ_r C w − R̂ Σ_r w) / mean_r(Σ_r w) have mean zero, and their standard error is
/// R̂'s. A ratio of each replicate's sums averaged instead is biased by O(1/(N/R)) — at
/// 4 096 samples the Panda's cost read 5 % low, several of its standard errors.
fn ratio_and_error(all: &[Sums], cw: f64, w: f64) -> (f64, f64) {
    if w.is_nan() || w <= 0.0 {
        return (0.0, 0.0);
    }
    let ratio = cw / w;
    let mean_w = w / all.len() as f64;
    let residuals: Vec<f64> = all.iter().map(|s| (s.cw - ratio * s.w) / mean_w).collect();
    let (_, error) = mean_and_error(&residuals);
    (ratio, error)
}

fn summary_of(all: &[Sums], per: usize, seed: u64) -> BoxSummary {
    let (r0, r0_err) = mean_and_error(&all.iter().map(|s| s.r0 / s.area).collect::<Vec<_>>());
    let (rv, rv_err) = mean_and_error(&all.iter().map(|s| s.rv / s.area).collect::<Vec<_>>());
    let total = |f: fn(&Sums) -> f64| all.iter().map(f).sum::<f64>();
    let (w, cw) = (total(|s| s.w), total(|s| s.cw));
    let (cost, cost_err) = ratio_and_error(all, cw, w);
    BoxSummary {
        clamped_share: (w > 0.0).then(|| total(|s| s.w_clamped) / w),
        clamped_cost_share: (cw > 0.0).then(|| total(|s| s.cw_clamped) / cw),
        mean_iso_accel_zero: r0,
        mean_iso_accel_max_speed: rv,
        global_cost: (w > 0.0).then_some(cost),
        standard_error: [r0_err, rv_err, cost_err],
        samples: per * REPLICATES,
        seed,
    }
}

/// [`box_summary`] a few configurations at a time, for a display that refines over frames:
/// the configurations go round the replicates (point i of each, then point i + 1), so that
/// after every whole round the summary is [`box_summary`]'s for that many samples, bit for
/// bit.
#[derive(Debug, Clone)]
pub struct BoxSampler {
    ranges: Vec<JointRange>,
    shifts: Vec<Vec<f64>>,
    seed: u64,
    sums: [Sums; REPLICATES],
    /// The next configuration: point `next / REPLICATES` of replicate `next % REPLICATES`.
    next: usize,
}

impl BoxSampler {
    /// A sampler of the box `ranges` with the rotations seeded by `seed`.
    #[must_use]
    pub fn new(ranges: &[JointRange], seed: u64) -> Self {
        Self {
            ranges: ranges.to_vec(),
            shifts: shifts_of(ranges.len(), seed),
            seed,
            sums: [Sums::default(); REPLICATES],
            next: 0,
        }
    }

    /// Writes the next configuration into `q` (one entry per joint); `None` past
    /// [`MAX_SAMPLES`].
    fn next_point(&self, q: &mut [f64]) -> Option<()> {
        if self.next >= MAX_SAMPLES {
            return None;
        }
        let (i, r) = (self.next / REPLICATES, self.next % REPLICATES);
        point(&self.ranges, &self.shifts[r], i, q);
        Some(())
    }

    /// Counts the sample of the configuration `next_point` gave.
    fn add(&mut self, sample: &Sample) {
        self.sums[self.next % REPLICATES].add(sample);
        self.next += 1;
    }

    /// Configurations counted.
    #[must_use]
    pub fn count(&self) -> usize {
        self.next
    }

    /// The summary of the whole rounds so far (`None` before the first).
    #[must_use]
    pub fn summary(&self) -> Option<BoxSummary> {
        let per = self.next / REPLICATES;
        if per == 0 {
            return None;
        }
        // [`BoxSampler::step`] stops only after whole rounds.
        Some(summary_of(&self.sums, per, self.seed))
    }

    /// Evaluates `sample` on whole rounds of configurations until `more()` says stop
    /// (checked after each round) or [`MAX_SAMPLES`]; returns the first error.
    ///
    /// # Errors
    /// The first error of `sample`; the sampler then stays where it was before that round.
    pub fn step(
        &mut self,
        mut more: impl FnMut() -> bool,
        mut sample: impl FnMut(&[f64]) -> Result<Sample, DesignError>,
    ) -> Result<(), DesignError> {
        let mut q = vec![0.0; self.ranges.len()];
        while self.next + REPLICATES <= MAX_SAMPLES {
            let saved = (self.sums, self.next);
            for _ in 0..REPLICATES {
                if self.next_point(&mut q).is_none() {
                    break;
                }
                match sample(&q) {
                    Ok(s) => self.add(&s),
                    Err(e) => {
                        (self.sums, self.next) = saved;
                        return Err(e);
                    }
                }
            }
            if !more() {
                break;
            }
        }
        Ok(())
    }
}

/// The summary of `sample` over the box `ranges` with `samples` configurations (rounded up
/// to a multiple of [`REPLICATES`]) and the rotations seeded by `seed`.
///
/// # Errors
/// The first error of `sample`, or [`DesignError::Invalid`] for fewer than one sample per
/// replicate or more than [`MAX_SAMPLES`] samples.
pub fn box_summary(
    ranges: &[JointRange],
    samples: usize,
    seed: u64,
    sample: impl Fn(&[f64], &mut ProductTables) -> Result<Sample, DesignError> + Sync,
) -> Result<BoxSummary, DesignError> {
    if samples == 0 || samples > MAX_SAMPLES {
        return Err(DesignError::Invalid {
            field: "samples".into(),
            reason: format!("must be between 1 and {MAX_SAMPLES}, got {samples}"),
        });
    }
    let n = ranges.len();
    let per = samples.div_ceil(REPLICATES);
    let shifts = shifts_of(n, seed);
    let replicate = |r: usize| -> Result<Sums, DesignError> {
        let mut sums = Sums::default();
        let mut q = vec![0.0; n];
        let mut tables = ProductTables::default();
        for i in 0..per {
            point(ranges, &shifts[r], i, &mut q);
            sums.add(&sample(&q, &mut tables)?);
        }
        Ok(sums)
    };
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    let all: Vec<Sums> = {
        use rayon::prelude::*;
        (0..REPLICATES)
            .into_par_iter()
            .map(replicate)
            .collect::<Result<_, _>>()?
    };
    #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
    let all: Vec<Sums> = (0..REPLICATES).map(replicate).collect::<Result<_, _>>()?;
    Ok(summary_of(&all, per, seed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radical_inverse_mirrors_the_digits() {
        assert_eq!(radical_inverse(1, 2), 0.5);
        assert_eq!(radical_inverse(6, 2), 0.375); // 110 → 0.011
        assert!((radical_inverse(7, 3) - (1.0 / 3.0 + 2.0 / 9.0)).abs() < 1e-15);
        // 21 → 0.12
    }

    #[test]
    fn the_cursor_reads_the_sequence_bit_for_bit_in_order_and_after_a_jump() {
        let ranges: Vec<JointRange> = (0..7)
            .map(|j| JointRange {
                min: -1.0 - j as f64,
                max: 0.5 + 0.3 * j as f64,
            })
            .collect();
        let sequence = BoxSequence::new(&ranges, 11);
        let mut cursor = sequence.cursor();
        let (mut a, mut b) = (vec![0.0; 7], vec![0.0; 7]);
        for s in (0..200).chain(5_000..5_013).chain(3..9).chain([1 << 20]) {
            sequence.configuration(s, &mut a);
            cursor.configuration(s, &mut b);
            assert_eq!(
                a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                b.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                "configuration {s}"
            );
        }
    }

    #[test]
    fn the_estimate_integrates_a_known_function_within_its_error() {
        // ∫ over [0, 2]×[−1, 1]×[0, 1] of (q0 + q1² + q2³), divided by the volume:
        // 1 + 1/3 + 1/4.
        let ranges = [
            JointRange { min: 0.0, max: 2.0 },
            JointRange {
                min: -1.0,
                max: 1.0,
            },
            JointRange { min: 0.0, max: 1.0 },
        ];
        let s = box_summary(&ranges, 4096, 7, |q, _| {
            Ok(Sample {
                iso_accel_zero: q[0] + q[1] * q[1] + q[2].powi(3),
                iso_accel_max_speed: 1.0,
                norm_e_zero: 0.0,
                cond_e_zero: 1.0,
                norm_e_max_speed: 0.0,
                cond_e_max_speed: 1.0,
                local_cost: q[0],
                weight: q[2],
                iso_force: 0.0,
                saturated_zero: 0,
                saturated_max_speed: 0,
            })
        })
        .unwrap();
        let want = 1.0 + 1.0 / 3.0 + 0.25;
        assert!(
            (s.mean_iso_accel_zero - want).abs() < 4.0 * s.standard_error[0] + 1e-12,
            "{s:?}"
        );
        assert!(
            s.standard_error[0] < 2e-3 && s.standard_error[0] > 0.0,
            "{s:?}"
        );
        assert_eq!(s.mean_iso_accel_max_speed, 1.0);
        // Σ q0 q2 / Σ q2 → E[q0] = 1 (independent coordinates).
        assert!((s.global_cost.unwrap() - 1.0).abs() < 4.0 * s.standard_error[2] + 1e-3);
        assert_eq!(s.samples, 4096);
    }

    #[test]
    fn the_sampler_gives_the_summary_of_as_many_samples_bit_for_bit() {
        let ranges = [
            JointRange { min: 0.0, max: 2.0 },
            JointRange {
                min: -1.0,
                max: 1.0,
            },
        ];
        let f = |q: &[f64]| {
            Ok(Sample {
                iso_accel_zero: q[0] * q[1].cos(),
                iso_accel_max_speed: q[1] * q[1],
                norm_e_zero: 0.0,
                cond_e_zero: 1.0,
                norm_e_max_speed: 0.0,
                cond_e_max_speed: 1.0,
                local_cost: q[0],
                weight: q[1].abs(),
                iso_force: 0.0,
                saturated_zero: 0,
                saturated_max_speed: 0,
            })
        };
        let mut sampler = BoxSampler::new(&ranges, 5);
        assert_eq!(sampler.summary(), None);
        let mut rounds = 0;
        sampler
            .step(
                || {
                    rounds += 1;
                    rounds < 512 / REPLICATES
                },
                f,
            )
            .unwrap();
        assert_eq!(sampler.count(), 512);
        assert_eq!(
            sampler.summary(),
            Some(box_summary(&ranges, 512, 5, |q, _| f(q)).unwrap())
        );
        // An error leaves the sampler where it was.
        let failing = |_: &[f64]| -> Result<Sample, DesignError> {
            Err(DesignError::Invalid {
                field: "q".into(),
                reason: "no".to_owned(),
            })
        };
        assert!(sampler.step(|| true, failing).is_err());
        assert_eq!(sampler.count(), 512);
    }
}
