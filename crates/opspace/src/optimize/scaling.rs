//! Design optimization of a spatial arm: the actuators' peak torques and the links'
//! length scales, under a torque budget, for the position (or any) task, maximising
//! ā0 + wv·āv over the whole joint box.
//!
//! # The model
//! The given design is the reference. Joint i's peak torque becomes Γ'_i (its torque at
//! speed in the same proportion) and link i's length a factor s_i (the offset to the next
//! joint, or to the tool for the last link). As the planar study's eq. 36 and fitted
//! structural model do: the link's mass is m s² + k_am (Γ' − Γ) (structure ∝ length², the
//! actuator's mass following its torque; the actuator taken at the link's centre of mass),
//! its centre of mass moves to s·c, its inertia about it scales by s⁴ (mass × length²),
//! and the actuator's rotor inertia k_aI (Γ' − Γ) is added to the joint's armature (never
//! below 0). A design whose mass would fall below 5 % of the given one, or that the chain
//! model refuses, is outside the study.
//!
//! # The objective
//! −(ā0 + wv·āv) over the joint box by randomised Halton sampling with a fixed seed: every
//! design is measured at the same configurations, so that two designs compare without the
//! sampling's noise between them (common random numbers). The before/after report uses
//! more samples and gives the standard errors.
//!
//! # The search
//! The planar study's generalised pattern search ([`super::Optimizer`]): box-normalised
//! variables polled along ±e_k and, for the torques, e_i − e_j, projected onto the box and
//! the budget; the step halves after a failed poll.

use serde::{Deserialize, Serialize};

use super::project_onto_budget;
use crate::error::DesignError;
use crate::model::{JointsDesign, SerialChain};
use crate::workspace::sampling::{box_summary, BoxSummary};

use super::{SplitMix64, StartReport};

/// What is free, bounded and derived in a spatial arm's study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScalingConstraints {
    /// Each peak torque within these multiples of the given one.
    pub torque_factor_bounds: [f64; 2],
    /// Each link-length scale within these.
    pub length_scale_bounds: [f64; 2],
    /// Σ Γ̄0 ≤ budget (N·m); `None`: the given design's own sum.
    pub torque_budget: Option<f64>,
    /// Eq. 36's k_am: actuator mass per N·m of peak torque (kg/(N·m)).
    pub actuator_mass_per_torque: f64,
    /// Eq. 36's k_aI: actuator inertia per N·m (kg·m²/(N·m)), into the armature.
    pub actuator_inertia_per_torque: f64,
    /// Whether the peak torques are free.
    pub free_torques: bool,
    /// Whether the link lengths are free.
    pub free_lengths: bool,
    /// Whether the links' lengths keep their sum (the offsets' lengths, as eq. 34 keeps
    /// Σ l_i): the reach stays, and the study trades length between links. Without it
    /// every link shrinks to its bound, the trivial way to accelerate faster.
    pub keep_reach: bool,
}

impl Default for ScalingConstraints {
    fn default() -> Self {
        Self {
            torque_factor_bounds: [0.5, 2.0],
            length_scale_bounds: [0.8, 1.25],
            torque_budget: None,
            actuator_mass_per_torque: 0.01,
            actuator_inertia_per_torque: 0.0025,
            free_torques: true,
            free_lengths: true,
            keep_reach: true,
        }
    }
}

impl ScalingConstraints {
    /// Reads constraints from JSON (absent fields take the defaults).
    ///
    /// # Errors
    /// [`DesignError::Parse`] naming the field where reading stopped.
    pub fn from_json(text: &str) -> Result<Self, DesignError> {
        crate::model::planar::read_object(text, "constraints", true)
    }
}

/// Options of a spatial arm's run.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalingOptions {
    /// Samples of the joint box per objective evaluation.
    pub samples: usize,
    /// Samples for the before/after report.
    pub report_samples: usize,
    /// The sampling's seed (the same configurations for every design).
    pub seed: u64,
    /// wv, the weight of āv.
    pub weight_max_speed: f64,
    /// Limit on polls.
    pub max_iterations: usize,
    /// First step, as a fraction of each variable's range.
    pub initial_step: f64,
    /// The run ends when the step falls below this.
    pub min_step: f64,
    /// Further starts from quasi-random points of the box after the first (from the given
    /// design), each searched to `min_step`; the best of all is the result. `max_iterations`
    /// bounds the polls of all starts together.
    pub restarts: usize,
}

impl Default for ScalingOptions {
    fn default() -> Self {
        Self {
            samples: 1024,
            report_samples: 16384,
            seed: crate::workspace::BOX_SEED,
            weight_max_speed: 1.0,
            max_iterations: 200,
            initial_step: 0.125,
            min_step: 4e-3,
            restarts: 0,
        }
    }
}

/// The outcome of a spatial arm's run.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalingReport {
    /// The best design found (the given one if nothing better was).
    pub design: JointsDesign,
    /// The given design's summary at the report's samples.
    pub before: BoxSummary,
    /// The result's.
    pub after: BoxSummary,
    /// The objective (−(ā0 + wv·āv), m/s²) before and after, at the polls' samples.
    pub objective: [f64; 2],
    /// Σ Γ̄0 before and after (N·m), and the budget.
    pub sum_peak_torque: [f64; 2],
    /// See [`ScalingReport::sum_peak_torque`].
    pub torque_budget: f64,
    /// The peak torque factors and link-length scales of the result, per joint.
    pub torque_factors: Vec<f64>,
    /// See [`ScalingReport::torque_factors`].
    pub length_scales: Vec<f64>,
    /// Polls and objective evaluations made.
    pub iterations: usize,
    /// See [`ScalingReport::iterations`].
    pub evaluations: usize,
    /// Whether the step fell below `min_step` (rather than the poll limit ending the run).
    pub converged: bool,
    /// The best objective after each poll.
    pub history: Vec<f64>,
    /// Each start: its polls, evaluations and best objective (the first is the given
    /// design's).
    pub starts: Vec<StartReport>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Var {
    Torque(usize),
    Scale(usize),
}

/// The study: variables and their bounds, and the map to a design.
struct ScalingProblem {
    start: JointsDesign,
    c: ScalingConstraints,
    budget: f64,
    vars: Vec<Var>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// |offset| of each scale variable's link (m), for keeping the reach.
    lengths: Vec<f64>,
    options: ScalingOptions,
}

fn invalid(field: &str, reason: String) -> DesignError {
    DesignError::Invalid {
        field: format!("constraints.{field}").into(),
        reason,
    }
}

impl ScalingProblem {
    fn new(
        start: &JointsDesign,
        c: &ScalingConstraints,
        options: &ScalingOptions,
    ) -> Result<Self, DesignError> {
        SerialChain::try_new(start)?;
        super::refuse_drives(&start.clone().into())?;
        for (name, [lo, hi]) in [
            ("torque_factor_bounds", c.torque_factor_bounds),
            ("length_scale_bounds", c.length_scale_bounds),
        ] {
            if !(lo > 0.0 && lo <= 1.0 && (1.0..=10.0).contains(&hi)) {
                return Err(invalid(
                    name,
                    format!("[{lo}, {hi}]: need 0 < low ≤ 1 ≤ high ≤ 10 (the given design inside)"),
                ));
            }
        }
        for (name, v) in [
            ("actuator_mass_per_torque", c.actuator_mass_per_torque),
            ("actuator_inertia_per_torque", c.actuator_inertia_per_torque),
        ] {
            crate::error::non_negative(|| format!("constraints.{name}").into(), v)?;
        }
        if !(options.samples >= crate::workspace::sampling::REPLICATES
            && options.report_samples >= crate::workspace::sampling::REPLICATES)
        {
            return Err(DesignError::Invalid {
                field: "samples".into(),
                reason: format!(
                    "need at least {} samples (one per replicate)",
                    crate::workspace::sampling::REPLICATES
                ),
            });
        }
        let n = start.joints.len();
        let peaks: Vec<f64> = start
            .joints
            .iter()
            .map(|j| j.actuator.peak_torque)
            .collect();
        let given: f64 = peaks.iter().sum();
        let budget = c.torque_budget.unwrap_or(given);
        let [f_lo, f_hi] = c.torque_factor_bounds;
        let least: f64 = if c.free_torques { f_lo * given } else { given };
        if !(budget.is_finite() && budget > 0.0) || least > budget * (1.0 + 1e-12) {
            return Err(DesignError::Infeasible {
                field: "constraints.torque_budget".into(),
                reason: format!(
                    "{budget} N·m: the peak torques cannot sum to less than {least} N·m"
                ),
            });
        }
        let (mut vars, mut lo, mut hi, mut lengths) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        if c.free_torques {
            for (i, p) in peaks.iter().enumerate() {
                vars.push(Var::Torque(i));
                lo.push(f_lo * p);
                hi.push(f_hi * p);
            }
        }
        if c.free_lengths {
            for i in 0..n {
                let offset = if i + 1 < n {
                    start.joints[i + 1].origin.xyz
                } else {
                    start.tool.xyz
                };
                let length = offset.iter().map(|v| v * v).sum::<f64>().sqrt();
                if length > 1e-9 {
                    vars.push(Var::Scale(i));
                    lo.push(c.length_scale_bounds[0]);
                    hi.push(c.length_scale_bounds[1]);
                    lengths.push(length);
                }
            }
        }
        Ok(Self {
            start: start.clone(),
            c: c.clone(),
            budget,
            vars,
            lo,
            hi,
            lengths,
            options: options.clone(),
        })
    }

    fn value(&self, u: &[f64], k: usize) -> f64 {
        self.lo[k] + u[k] * (self.hi[k] - self.lo[k])
    }

    /// The box, the reach (Σ |offset_i| s_i = Σ |offset_i|, by a common shift of the
    /// scales found by bisection) and the budget, in normalised variables.
    fn project(&self, mut u: Vec<f64>) -> Vec<f64> {
        for x in &mut u {
            *x = x.clamp(0.0, 1.0);
        }
        let scales: Vec<usize> = (0..self.vars.len())
            .filter(|&k| matches!(self.vars[k], Var::Scale(_)))
            .collect();
        if self.c.keep_reach && !scales.is_empty() {
            let target: f64 = self.lengths.iter().sum();
            let reach = |shift: f64, u: &[f64]| -> f64 {
                scales
                    .iter()
                    .zip(&self.lengths)
                    .map(|(&k, l)| l * (self.value(u, k) - shift).clamp(self.lo[k], self.hi[k]))
                    .sum()
            };
            // Σ l s(λ) falls as λ grows; the bounds contain s = 1, so a root lies within.
            let span = self.c.length_scale_bounds[1] - self.c.length_scale_bounds[0];
            let (mut a, mut b) = (-span, span);
            for _ in 0..80 {
                let m = 0.5 * (a + b);
                if reach(m, &u) > target {
                    a = m;
                } else {
                    b = m;
                }
            }
            let shift = 0.5 * (a + b);
            for &k in &scales {
                let v = (self.value(&u, k) - shift).clamp(self.lo[k], self.hi[k]);
                u[k] = if self.hi[k] > self.lo[k] {
                    (v - self.lo[k]) / (self.hi[k] - self.lo[k])
                } else {
                    0.0
                };
            }
        }
        let torques: Vec<usize> = (0..self.vars.len())
            .filter(|&k| matches!(self.vars[k], Var::Torque(_)))
            .collect();
        if torques.is_empty() {
            return u;
        }
        let mut values: Vec<f64> = torques.iter().map(|&k| self.value(&u, k)).collect();
        let lo: Vec<f64> = torques.iter().map(|&k| self.lo[k]).collect();
        let hi: Vec<f64> = torques.iter().map(|&k| self.hi[k]).collect();
        project_onto_budget(&mut values, &lo, &hi, 0.0, self.budget);
        for (&k, v) in torques.iter().zip(values) {
            u[k] = if self.hi[k] > self.lo[k] {
                (v - self.lo[k]) / (self.hi[k] - self.lo[k])
            } else {
                0.0
            };
        }
        u
    }

    /// The given design's point (torque factors 1, scales 1), on the budget.
    fn encode_start(&self) -> Vec<f64> {
        let u = self
            .vars
            .iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(v, (&lo, &hi))| {
                let x = match *v {
                    Var::Torque(i) => self.start.joints[i].actuator.peak_torque,
                    Var::Scale(_) => 1.0,
                };
                if hi > lo {
                    (x - lo) / (hi - lo)
                } else {
                    0.0
                }
            })
            .collect();
        self.project(u)
    }

    /// Peak torques and length scales of point `u`, per joint.
    fn parameters(&self, u: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let mut torques: Vec<f64> = self
            .start
            .joints
            .iter()
            .map(|j| j.actuator.peak_torque)
            .collect();
        let mut scales = vec![1.0; torques.len()];
        for (k, v) in self.vars.iter().enumerate() {
            match *v {
                Var::Torque(i) => torques[i] = self.value(u, k),
                Var::Scale(i) => scales[i] = self.value(u, k),
            }
        }
        (torques, scales)
    }

    /// The design of point `u`, with the chain it makes; `None` outside the study.
    fn decode(&self, u: &[f64]) -> Option<(JointsDesign, SerialChain)> {
        let (torques, scales) = self.parameters(u);
        let mut d = self.start.clone();
        let n = d.joints.len();
        for i in 0..n {
            let (peak, s) = (torques[i], scales[i]);
            let j = &mut d.joints[i];
            let given = j.actuator.peak_torque;
            let delta = peak - given;
            if given > 0.0 {
                j.actuator.torque_at_max_speed *= peak / given;
            }
            j.actuator.peak_torque = peak;
            let mass = j.link.mass * s * s + self.c.actuator_mass_per_torque * delta;
            if j.link.mass > 0.0 && mass < 0.05 * j.link.mass {
                return None;
            }
            j.link.mass = mass.max(0.0);
            j.link.com = j.link.com.map(|v| v * s);
            let s4 = s.powi(4);
            let inertia = &mut j.link.inertia;
            for v in [
                &mut inertia.ixx,
                &mut inertia.ixy,
                &mut inertia.ixz,
                &mut inertia.iyy,
                &mut inertia.iyz,
                &mut inertia.izz,
            ] {
                *v *= s4;
            }
            j.armature = (j.armature + self.c.actuator_inertia_per_torque * delta).max(0.0);
            if i + 1 < n {
                let next = &mut d.joints[i + 1].origin.xyz;
                *next = next.map(|v| v * s);
            } else {
                d.tool.xyz = d.tool.xyz.map(|v| v * s);
            }
        }
        let chain = SerialChain::try_new(&d).ok()?;
        Some((d, chain))
    }

    fn summary(&self, chain: &SerialChain, samples: usize) -> Result<BoxSummary, DesignError> {
        box_summary(
            chain.workspace().joint_ranges(),
            samples,
            self.options.seed,
            |q, tables| crate::workspace::chain::chain_sample_in(chain, q, tables),
        )
    }

    fn objective(&self, s: &BoxSummary) -> f64 {
        -(s.mean_iso_accel_zero + self.options.weight_max_speed * s.mean_iso_accel_max_speed)
    }

    /// The objective at `u`, infinite outside the study.
    fn evaluate(&self, u: &[f64]) -> Result<f64, DesignError> {
        let Some((_, chain)) = self.decode(u) else {
            return Ok(f64::INFINITY);
        };
        let s = self.summary(&chain, self.options.samples)?;
        Ok(self.objective(&s))
    }
}

/// Optimizes a spatial arm's actuator sizing and link lengths.
///
/// # Errors
/// Bad constraints or options (named), a budget below the least the bounds allow, and the
/// chain model's errors for the given design.
pub fn optimize_chain(
    start: &JointsDesign,
    constraints: &ScalingConstraints,
    options: &ScalingOptions,
) -> Result<ScalingReport, DesignError> {
    let mut run = ScalingOptimizer::new(start, constraints, options)?;
    while run.step()? {}
    run.finish()
}

/// A spatial arm's study in progress, an objective evaluation per [`ScalingOptimizer::step`]
/// (a few milliseconds), so that a display can run it within a frame budget.
pub struct ScalingOptimizer {
    p: ScalingProblem,
    directions: Vec<Vec<f64>>,
    given_chain: SerialChain,
    /// The given design's objective, once evaluated.
    given_value: Option<f64>,
    /// The current point and its objective (once evaluated).
    current: Vec<f64>,
    value: Option<f64>,
    step: f64,
    /// The poll in progress: the next direction and its best point so far.
    next_direction: usize,
    best_here: Option<(Vec<f64>, f64)>,
    iterations: usize,
    evaluations: usize,
    history: Vec<f64>,
    done: bool,
    /// The further starts' points come from here.
    rng: SplitMix64,
    starts_left: usize,
    /// The finished starts, and the best point of them with its objective.
    starts: Vec<StartReport>,
    best: Option<(Vec<f64>, f64)>,
    /// The polls and evaluations of the start in progress (counts at its beginning).
    start_counts: [usize; 2],
}

impl ScalingOptimizer {
    /// Prepares a run (no evaluation yet).
    ///
    /// # Errors
    /// As [`optimize_chain`].
    pub fn new(
        start: &JointsDesign,
        constraints: &ScalingConstraints,
        options: &ScalingOptions,
    ) -> Result<Self, DesignError> {
        let p = ScalingProblem::new(start, constraints, options)?;
        let d = p.vars.len();
        let torques: Vec<usize> = (0..d)
            .filter(|&k| matches!(p.vars[k], Var::Torque(_)))
            .collect();
        let directions = super::poll_directions(d, &torques);
        let given_chain = SerialChain::try_new(start)?;
        let current = p.encode_start();
        Ok(Self {
            directions,
            given_chain,
            given_value: None,
            current,
            value: None,
            step: options.initial_step,
            next_direction: 0,
            best_here: None,
            iterations: 0,
            evaluations: 0,
            history: Vec::new(),
            done: d == 0,
            rng: SplitMix64(options.seed),
            starts_left: options.restarts,
            starts: Vec::new(),
            best: None,
            start_counts: [0, 0],
            p,
        })
    }

    /// Ends the start in progress: its report, and its point against the best.
    fn end_start(&mut self) {
        let value = self.value.unwrap_or(f64::INFINITY);
        self.starts.push(StartReport {
            iterations: self.iterations - self.start_counts[0],
            evaluations: self.evaluations - self.start_counts[1],
            best: value,
        });
        if self.best.as_ref().is_none_or(|b| value < b.1) {
            self.best = Some((self.current.clone(), value));
        }
        self.start_counts = [self.iterations, self.evaluations];
    }

    /// Ends the start in progress and begins the next from a quasi-random point, or ends
    /// the run when none is left (or the poll limit is reached).
    fn next_start(&mut self) {
        self.end_start();
        if self.starts_left == 0 || self.iterations >= self.p.options.max_iterations {
            self.done = true;
            return;
        }
        self.starts_left -= 1;
        let u = (0..self.current.len())
            .map(|_| self.rng.next_f64())
            .collect();
        self.current = self.p.project(u);
        self.value = None;
        self.step = self.p.options.initial_step;
        self.next_direction = 0;
        self.best_here = None;
    }

    /// One objective evaluation. Returns `Ok(true)` while there is more to do.
    ///
    /// # Errors
    /// The core's errors for a design on the way.
    pub fn step(&mut self) -> Result<bool, DesignError> {
        let p = &self.p;
        if self.given_value.is_none() {
            let s = p.summary(&self.given_chain, p.options.samples)?;
            self.given_value = Some(p.objective(&s));
            self.evaluations += 1;
            return Ok(true);
        }
        let Some(value) = self.value else {
            let v = p.evaluate(&self.current)?;
            self.value = Some(v);
            self.history.push(v);
            self.evaluations += 1;
            return Ok(!self.done);
        };
        if self.done {
            return Ok(false);
        }
        // The next trial of the poll in progress.
        while self.next_direction < self.directions.len() {
            let dir = &self.directions[self.next_direction];
            self.next_direction += 1;
            let trial = p.project(
                self.current
                    .iter()
                    .zip(dir)
                    .map(|(x, e)| x + self.step * e)
                    .collect(),
            );
            if trial == self.current {
                continue;
            }
            let v = p.evaluate(&trial)?;
            self.evaluations += 1;
            if v < self.best_here.as_ref().map_or(value, |b| b.1) {
                self.best_here = Some((trial, v));
            }
            return Ok(true);
        }
        // The poll is complete.
        self.iterations += 1;
        self.next_direction = 0;
        match self.best_here.take() {
            Some((u, v)) => {
                self.current = u;
                self.value = Some(v);
            }
            None => self.step *= 0.5,
        }
        self.history.push(self.value.unwrap_or(value));
        if self.step < p.options.min_step || self.iterations >= p.options.max_iterations {
            self.next_start();
        }
        Ok(!self.done)
    }

    /// Polls made so far.
    #[must_use]
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// A rough progress fraction in [0, 1]: the step's halvings towards `min_step`, or the
    /// polls towards `max_iterations`, whichever is further (a search that keeps finding
    /// better points halves late, and its progress would stand still).
    #[must_use]
    pub fn progress(&self) -> f64 {
        if self.done {
            return 1.0;
        }
        let o = &self.p.options;
        let total = (o.initial_step / o.min_step).log2().max(1.0);
        let halvings = (o.initial_step / self.step).log2() / total;
        let starts = (o.restarts + 1) as f64;
        let by_starts = (self.starts.len() as f64 + halvings.clamp(0.0, 1.0)) / starts;
        let polls = self.iterations as f64 / o.max_iterations.max(1) as f64;
        by_starts.max(polls).clamp(0.0, 1.0)
    }

    /// The best design so far.
    #[must_use]
    pub fn best_design(&self) -> JointsDesign {
        self.p
            .decode(&self.current)
            .map_or_else(|| self.p.start.clone(), |(d, _)| d)
    }

    /// Ends the run and reports (before/after at the report's samples).
    ///
    /// # Errors
    /// The core's errors for the designs reported.
    pub fn finish(mut self) -> Result<ScalingReport, DesignError> {
        while self.given_value.is_none() || self.value.is_none() {
            self.step()?;
        }
        if !self.done {
            // Finished early: the start in progress counts with what it has.
            self.end_start();
        }
        let converged = self.step < self.p.options.min_step || self.directions.is_empty();
        if let Some((u, v)) = self.best.take() {
            self.current = u;
            self.value = Some(v);
        }
        let p = &self.p;
        let start = &p.start;
        let given_value = self.given_value.unwrap_or(f64::INFINITY);
        let value = self.value.unwrap_or(f64::INFINITY);
        let decoded = p.decode(&self.current);
        // The given design is kept where nothing derived beats it within the budget.
        let given_sum = start
            .joints
            .iter()
            .map(|j| j.actuator.peak_torque)
            .sum::<f64>();
        let given_fits = given_sum <= p.budget * (1.0 + 1e-12);
        let (mut design, chain, after_value, (factors, scales)) = match decoded {
            Some((d, c)) if !(given_fits && given_value <= value) => {
                let (t, s) = p.parameters(&self.current);
                let f = t
                    .iter()
                    .zip(&start.joints)
                    .map(|(t, j)| t / j.actuator.peak_torque)
                    .collect();
                (d, c, value, (f, s))
            }
            _ => (
                start.clone(),
                self.given_chain.clone(),
                given_value,
                (vec![1.0; start.joints.len()], vec![1.0; start.joints.len()]),
            ),
        };
        if design != *start {
            design.name = format!("{} (optimized)", start.name);
        }
        let before = p.summary(&self.given_chain, p.options.report_samples)?;
        let after = p.summary(&chain, p.options.report_samples)?;
        Ok(ScalingReport {
            sum_peak_torque: [
                given_sum,
                design.joints.iter().map(|j| j.actuator.peak_torque).sum(),
            ],
            torque_budget: p.budget,
            design,
            before,
            after,
            objective: [given_value, after_value],
            torque_factors: factors,
            length_scales: scales,
            iterations: self.iterations,
            evaluations: self.evaluations,
            converged,
            history: self.history,
            starts: self.starts,
        })
    }
}

impl super::Study for ScalingOptimizer {
    type Design = JointsDesign;
    type Constraints = ScalingConstraints;
    type Options = ScalingOptions;
    type Report = ScalingReport;

    fn prepare(
        start: &JointsDesign,
        c: &ScalingConstraints,
        o: &ScalingOptions,
    ) -> Result<Self, DesignError> {
        Self::new(start, c, o)
    }

    fn advance(&mut self) -> Result<bool, DesignError> {
        self.step()
    }

    fn conclude(self) -> Result<ScalingReport, DesignError> {
        self.finish()
    }

    fn with_budget(c: &ScalingConstraints, budget: f64) -> ScalingConstraints {
        ScalingConstraints {
            torque_budget: Some(budget),
            ..c.clone()
        }
    }

    fn check(
        start: &JointsDesign,
        c: &ScalingConstraints,
        o: &ScalingOptions,
    ) -> Result<(), DesignError> {
        ScalingProblem::new(start, c, o).map(|_| ())
    }

    /// None: the bounds are factors of the given design's torques and lengths, so a run
    /// from another design would search another box.
    fn warm(
        _: &ScalingReport,
        _: &JointsDesign,
        _: &ScalingConstraints,
        _: &ScalingOptions,
    ) -> Option<(JointsDesign, ScalingOptions)> {
        None
    }

    fn best(&self) -> JointsDesign {
        self.best_design()
    }

    fn progress(&self) -> f64 {
        ScalingOptimizer::progress(self)
    }

    fn history(&self) -> &[f64] {
        &self.history
    }

    fn outcome(r: &ScalingReport) -> super::Outcome<'_, JointsDesign> {
        super::Outcome {
            design: &r.design,
            steps: r.iterations,
            history: &r.history,
            starts: &r.starts,
            point: [
                r.sum_peak_torque[1],
                r.after.mean_iso_accel_zero,
                r.after.mean_iso_accel_max_speed,
            ],
        }
    }

    fn better(cold: ScalingReport, warm: ScalingReport) -> ScalingReport {
        if cold.objective[1] <= warm.objective[1] {
            cold
        } else {
            warm
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::chain_preset;

    fn quick() -> ScalingOptions {
        ScalingOptions {
            samples: 128,
            report_samples: 256,
            max_iterations: 12,
            min_step: 0.03,
            ..ScalingOptions::default()
        }
    }

    #[test]
    fn a_torque_sweep_runs_each_budget_as_its_own_study() {
        let start = chain_preset("ur5").unwrap();
        let c = ScalingConstraints {
            free_lengths: false,
            ..ScalingConstraints::default()
        };
        let budgets = [400.0, 600.0];
        let mut sweep =
            crate::optimize::BudgetSweep::<ScalingOptimizer>::new(&start, &c, &quick(), &budgets)
                .unwrap();
        while sweep.step().unwrap() {}
        let points = sweep.into_points();
        assert_eq!(points.len(), 2);
        for (p, b) in points.iter().zip(budgets) {
            let alone = optimize_chain(
                &start,
                &ScalingConstraints {
                    torque_budget: Some(b),
                    ..c.clone()
                },
                &quick(),
            )
            .unwrap();
            assert_eq!(p, &alone, "budget {b}: the same run as on its own");
            assert!(p.sum_peak_torque[1] <= b * (1.0 + 1e-9));
        }
        assert!(
            points[1].objective[1] < points[0].objective[1],
            "more torque, more accel"
        );
        // A budget no design meets is refused before any work, by name.
        let too_small = [1.0];
        let e =
            crate::optimize::BudgetSweep::<ScalingOptimizer>::new(&start, &c, &quick(), &too_small);
        assert!(e.is_err());
    }

    #[test]
    fn more_starts_report_each_and_never_end_worse_than_the_first() {
        let start = chain_preset("ur5").unwrap();
        let c = ScalingConstraints {
            free_lengths: false,
            ..ScalingConstraints::default()
        };
        let one = ScalingOptions {
            max_iterations: 400,
            min_step: 0.06,
            ..quick()
        };
        let three = ScalingOptions {
            restarts: 2,
            ..one.clone()
        };
        let a = optimize_chain(&start, &c, &one).unwrap();
        let b = optimize_chain(&start, &c, &three).unwrap();
        assert_eq!(a.starts.len(), 1);
        assert_eq!(b.starts.len(), 3, "{:?}", b.starts);
        // The first start is the same search: its report is the single run's.
        assert_eq!(b.starts[0], a.starts[0]);
        assert_eq!(a.starts[0].best, a.objective[1]);
        let best = b
            .starts
            .iter()
            .map(|s| s.best)
            .fold(f64::INFINITY, f64::min);
        assert!(b.objective[1] <= best + 1e-12 && b.objective[1] <= a.objective[1]);
        assert_eq!(
            b.iterations,
            b.starts.iter().map(|s| s.iterations).sum::<usize>()
        );
        assert_eq!(
            b,
            optimize_chain(&start, &c, &three).unwrap(),
            "deterministic"
        );
        assert!(b.sum_peak_torque[1] <= b.torque_budget * (1.0 + 1e-9));
    }

    #[test]
    fn the_ur5_gains_within_its_own_torque_and_the_model_holds() {
        let start = chain_preset("ur5").unwrap();
        let c = ScalingConstraints::default();
        let r = optimize_chain(&start, &c, &quick()).unwrap();
        assert_eq!(
            r,
            optimize_chain(&start, &c, &quick()).unwrap(),
            "deterministic"
        );
        assert!(r.objective[1] < r.objective[0], "{:?}", r.objective);
        assert!(r.sum_peak_torque[1] <= r.torque_budget * (1.0 + 1e-9));
        assert!((r.torque_budget - r.sum_peak_torque[0]).abs() < 1e-9);
        for ((j, g), (f, s)) in r
            .design
            .joints
            .iter()
            .zip(&start.joints)
            .zip(r.torque_factors.iter().zip(&r.length_scales))
        {
            assert!((0.5 - 1e-12..=2.0 + 1e-12).contains(f));
            assert!((0.8 - 1e-12..=1.25 + 1e-12).contains(s));
            assert!((j.actuator.peak_torque - f * g.actuator.peak_torque).abs() < 1e-9);
            // Eq. 36 and the structural scaling.
            let want =
                g.link.mass * s * s + 0.01 * (j.actuator.peak_torque - g.actuator.peak_torque);
            assert!(
                (j.link.mass - want).abs() < 1e-9,
                "{} vs {want}",
                j.link.mass
            );
        }
        // The reach is kept: Σ |offset| over the links is the given one.
        let reach = |d: &JointsDesign| -> f64 {
            let n = d.joints.len();
            (0..n)
                .map(|i| {
                    let o = if i + 1 < n {
                        d.joints[i + 1].origin.xyz
                    } else {
                        d.tool.xyz
                    };
                    o.iter().map(|v| v * v).sum::<f64>().sqrt()
                })
                .sum()
        };
        assert!((reach(&r.design) - reach(&start)).abs() < 1e-9 * reach(&start));
        // The report's figures are the summary of the written design.
        let chain = SerialChain::try_new(&r.design).unwrap();
        let s = box_summary(
            chain.workspace().joint_ranges(),
            256,
            quick().seed,
            |q, tables| crate::workspace::chain::chain_sample_in(&chain, q, tables),
        )
        .unwrap();
        assert_eq!(s, r.after);
    }

    #[test]
    fn bad_constraints_are_named() {
        let start = chain_preset("ur5").unwrap();
        for (c, field) in [
            (
                ScalingConstraints {
                    torque_factor_bounds: [1.5, 2.0],
                    ..ScalingConstraints::default()
                },
                "constraints.torque_factor_bounds",
            ),
            (
                ScalingConstraints {
                    torque_budget: Some(1.0),
                    ..ScalingConstraints::default()
                },
                "constraints.torque_budget",
            ),
            (
                ScalingConstraints {
                    actuator_mass_per_torque: -1.0,
                    ..ScalingConstraints::default()
                },
                "constraints.actuator_mass_per_torque",
            ),
        ] {
            let e = optimize_chain(&start, &c, &quick()).unwrap_err();
            assert_eq!(e.field(), field, "{e}");
        }
    }
}
