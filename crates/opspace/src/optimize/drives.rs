//! The drive study: per joint a motor from a catalogue and a gear ratio, with (for a
//! planar arm) the link lengths, maximising ā0 + wv·āv under a mass budget
//! Σ (m_motor + m_gear) ≤ M, for every arm through one code path.
//!
//! # Method
//! The choice is mixed: a motor and a gear family per joint are categorical, a ratio is
//! one of the family's listed ratios or a number in its range, a length is continuous.
//! The study is a coordinate search that only ever moves to a strictly better design
//! within the budget, so the result is never worse than its start:
//!
//! - one step tries one (motor, gear family) pair at one joint: every listed ratio the
//!   joint's operating speed allows (ω_nl/N above q̇̄), or, for a range, a golden-section
//!   search over log N; the best pair of a joint's round is kept if it beats the joint's
//!   drive;
//! - for a planar arm with `lengths`, each round ends with a pattern search step that moves
//!   length between neighbouring links (the reach kept; each link scaled as a uniform beam:
//!   mass and centre of mass ∝ l, inertia about it ∝ l³), the step halving when no move
//!   helps;
//! - the run ends after a round that changed nothing (and whose length step is below
//!   `min_length_step`), or after `max_rounds`.
//!
//! Each design is judged by the box summary of the joint space (the same randomised
//! quasi-Monte Carlo samples for every design of a run, so that comparisons are not noise),
//! for planar and spatial arms alike. The first design is every joint's lightest drive
//! whose ratio lets it reach its operating speed (the start's own drives where it has them
//! and they fit the budget).

use crate::error::{DesignError, Num};
use crate::model::actuator::{ActuatorSpec, Drive, Placement};
use crate::model::catalogue::{Catalogue, GearFamily};
use crate::model::document::AnyDesign;
use crate::model::planar_chain::{as_links, chain_of};
use crate::model::SerialChain;
use crate::optimize::{Outcome, StartReport, Study};
use crate::workspace::chain::chain_summary;
use crate::workspace::sampling::BoxSummary;
use crate::Arm;

/// What the drive study may choose from and must respect.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveConstraints {
    /// The motors and gears to choose from.
    pub catalogue: Catalogue,
    /// The most the drives may weigh together, Σ (m_motor + m_gear) (kg).
    pub mass_budget: f64,
    /// Which link carries each chosen drive's mass.
    pub placement: Placement,
    /// Also move length between a planar arm's links (the reach kept).
    pub lengths: bool,
    /// Each link's length within these factors of its start's.
    pub length_bounds: [f64; 2],
}

impl DriveConstraints {
    /// The built-in catalogue under `mass_budget` (kg), drives on the link before each
    /// joint, lengths free within a factor 0.5–1.5 for planar arms.
    #[must_use]
    pub fn new(mass_budget: f64) -> Self {
        Self {
            catalogue: Catalogue::builtin(),
            mass_budget,
            placement: Placement::Before,
            lengths: true,
            length_bounds: [0.5, 1.5],
        }
    }
}

/// How the drive study searches.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveOptions {
    /// wv: the weight of āv against ā0.
    pub weight_max_speed: f64,
    /// Samples of the joint box per design compared.
    pub samples: usize,
    /// Samples for the before/after report.
    pub report_samples: usize,
    /// Seed of the samples.
    pub seed: u64,
    /// Most rounds over the joints.
    pub max_rounds: usize,
    /// Evaluations of a golden-section search over a ratio range.
    pub ratio_evaluations: usize,
    /// First length step, as a share of the reach.
    pub length_step: f64,
    /// A run ends when the length step falls below this (share of the reach).
    pub min_length_step: f64,
}

impl Default for DriveOptions {
    fn default() -> Self {
        Self {
            weight_max_speed: 1.0,
            samples: 2048,
            report_samples: 16_384,
            seed: 1,
            max_rounds: 6,
            ratio_evaluations: 8,
            length_step: 0.1,
            min_length_step: 0.01,
        }
    }
}

/// What a joint's drive gives it, for reports.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveChoice {
    /// The motor's name.
    pub motor: String,
    /// The gear's name.
    pub gear: String,
    /// N.
    pub ratio: f64,
    /// Γ̄0 (N·m).
    pub peak_torque: f64,
    /// Γ̄v (N·m).
    pub torque_at_max_speed: f64,
    /// ω_nl/N (rad/s).
    pub top_speed: f64,
    /// N² (J_rotor + J_gear) (kg·m²).
    pub armature: f64,
    /// m_motor + m_gear (kg).
    pub mass: f64,
}

/// Each joint's drive, `None` for an actuator known by its limits.
///
/// # Errors
/// The drive's own errors ([`Drive::output`]).
pub fn choices(design: &AnyDesign) -> Result<Vec<Option<DriveChoice>>, DesignError> {
    design
        .actuators()
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let Some(d) = &a.drive else { return Ok(None) };
            let o = d.output(&design.actuator_field(i), a.max_speed)?;
            Ok(Some(DriveChoice {
                motor: d.motor.name.clone(),
                gear: d.gear.name.clone(),
                ratio: d.gear.ratio,
                peak_torque: o.peak_torque,
                torque_at_max_speed: o.torque_at_max_speed,
                top_speed: o.top_speed,
                armature: o.armature,
                mass: o.mass,
            }))
        })
        .collect()
}

/// The outcome of a drive study.
#[derive(Debug, Clone)]
pub struct DriveReport {
    /// The design found.
    pub design: AnyDesign,
    /// The start's summary (its given actuators) and the result's, on `report_samples`.
    pub before: BoxSummary,
    /// See `before`.
    pub after: BoxSummary,
    /// The first design the search judged (every joint driven) and its summary.
    pub first: AnyDesign,
    /// See `first`.
    pub first_summary: BoxSummary,
    /// Each joint's drive in the result.
    pub choices: Vec<DriveChoice>,
    /// Σ drive mass of the result (kg).
    pub drive_mass: f64,
    /// The budget (kg).
    pub mass_budget: f64,
    /// Steps (one (motor, gear) pair at one joint, or one length move) and evaluations.
    pub steps: usize,
    /// See `steps`.
    pub evaluations: usize,
    /// The objective −(ā0 + wv āv) after each step (m/s²; lower is better).
    pub history: Vec<f64>,
    /// The run as one start, for the common report.
    pub starts: Vec<StartReport>,
    /// Whether it ended because nothing helped (not the round limit).
    pub converged: bool,
}

/// The chain of any design, its errors named as the design names its fields.
fn chain_of_any(d: &AnyDesign) -> Result<SerialChain, DesignError> {
    match d {
        AnyDesign::Planar(p) => chain_of(&Arm::try_new(p)?).map_err(as_links),
        AnyDesign::Chain(c) => SerialChain::try_new(c),
    }
}

/// Where the search is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Trying pair `pair` (motor-major) at `joint`.
    Drives {
        joint: usize,
        pair: usize,
    },
    /// Trying the length moves.
    Lengths,
    Done,
}

/// The drive study, a step at a time.
#[derive(Debug, Clone)]
pub struct DriveOptimizer {
    start: AnyDesign,
    first: AnyDesign,
    first_summary: BoxSummary,
    constraints: DriveConstraints,
    options: DriveOptions,
    current: AnyDesign,
    current_cost: f64,
    /// The best candidate of the joint's round so far.
    candidate: Option<(AnyDesign, f64)>,
    phase: Phase,
    changed_in_round: bool,
    rounds: usize,
    length_step: f64,
    steps: usize,
    evaluations: usize,
    history: Vec<f64>,
    converged: bool,
}

fn infeasible(reason: String) -> DesignError {
    DesignError::Infeasible {
        field: "constraints.mass_budget".into(),
        reason,
    }
}

impl DriveOptimizer {
    /// Prepares a run: checks the budget and the catalogue against the start, and drives
    /// every joint with its lightest drive that reaches the joint's operating speed.
    ///
    /// # Errors
    /// The start's own errors; [`DesignError::Infeasible`] (`constraints.mass_budget`)
    /// for a budget that is not a positive number or below the lightest drives' mass, or
    /// a joint no catalogue drive reaches the operating speed of; a bad option.
    pub fn new(
        start: &AnyDesign,
        constraints: &DriveConstraints,
        options: &DriveOptions,
    ) -> Result<Self, DesignError> {
        chain_of_any(start)?;
        let c = constraints;
        if !(c.mass_budget.is_finite() && c.mass_budget > 0.0) {
            return Err(infeasible(format!(
                "{} kg: the budget must be a positive mass",
                Num(c.mass_budget)
            )));
        }
        let [lo, hi] = c.length_bounds;
        if !(lo > 0.0 && lo <= 1.0 && (1.0..=10.0).contains(&hi)) {
            return Err(DesignError::Invalid {
                field: "constraints.length_bounds".into(),
                reason: format!("[{lo}, {hi}]: need 0 < low ≤ 1 ≤ high ≤ 10"),
            });
        }
        if options.samples < crate::workspace::sampling::REPLICATES
            || options.report_samples < crate::workspace::sampling::REPLICATES
        {
            return Err(DesignError::Invalid {
                field: "samples".into(),
                reason: format!(
                    "need at least {} samples (one per replicate)",
                    crate::workspace::sampling::REPLICATES
                ),
            });
        }
        let mut first = start.clone();
        let keep = start.first_drive().is_some()
            && start.actuators().iter().all(|a| a.drive.is_some())
            && start.drive_mass() <= c.mass_budget;
        if !keep {
            for i in 0..start.dof() {
                let speed = start.actuators()[i].max_speed;
                let lightest =
                    lightest_drive(&c.catalogue, speed, c.placement).ok_or_else(|| {
                        infeasible(format!(
                        "no motor and gear of the catalogue reach {}'s operating speed of {} rad/s",
                        start.actuator_field(i),
                        Num(speed)
                    ))
                    })?;
                if let Some(a) = first.actuator_mut(i) {
                    *a = ActuatorSpec::driven(lightest, speed);
                }
            }
            let least = first.drive_mass();
            if least > c.mass_budget {
                return Err(infeasible(format!(
                    "{} kg: the lightest drives of the catalogue weigh {} kg together",
                    Num(c.mass_budget),
                    Num(least)
                )));
            }
        }
        let first_summary = evaluate_summary(&first, options.samples, options.seed)?;
        let cost = objective(&first_summary, options.weight_max_speed);
        Ok(Self {
            start: start.clone(),
            first: first.clone(),
            first_summary,
            constraints: c.clone(),
            options: options.clone(),
            current: first,
            current_cost: cost,
            candidate: None,
            phase: Phase::Drives { joint: 0, pair: 0 },
            changed_in_round: false,
            rounds: 0,
            length_step: options.length_step,
            steps: 0,
            evaluations: 1,
            history: vec![cost],
            converged: false,
        })
    }

    fn pairs(&self) -> usize {
        self.constraints.catalogue.motors.len() * self.constraints.catalogue.gears.len()
    }

    fn cost_of(&mut self, d: &AnyDesign) -> f64 {
        self.evaluations += 1;
        // A design the core refuses (A singular somewhere, say) is no candidate.
        evaluate_summary(d, self.options.samples, self.options.seed).map_or(f64::INFINITY, |s| {
            objective(&s, self.options.weight_max_speed)
        })
    }

    /// One step. Returns `Ok(true)` while there is more.
    ///
    /// # Errors
    /// None today (a candidate the core refuses is skipped); kept for the [`Study`] shape.
    pub fn step(&mut self) -> Result<bool, DesignError> {
        match self.phase {
            Phase::Done => return Ok(false),
            Phase::Drives { joint, pair } => {
                self.try_pair(joint, pair);
                let next = pair + 1;
                self.phase = if next < self.pairs() {
                    Phase::Drives { joint, pair: next }
                } else {
                    if let Some((d, cost)) = self.candidate.take() {
                        if cost < self.current_cost {
                            self.current = d;
                            self.current_cost = cost;
                            self.changed_in_round = true;
                        }
                    }
                    if joint + 1 < self.current.dof() {
                        Phase::Drives {
                            joint: joint + 1,
                            pair: 0,
                        }
                    } else if self.constraints.lengths && self.current.planar().is_some() {
                        Phase::Lengths
                    } else {
                        self.end_round()
                    }
                };
            }
            Phase::Lengths => {
                self.try_lengths();
                self.phase = self.end_round();
            }
        }
        self.steps += 1;
        self.history.push(self.current_cost);
        Ok(self.phase != Phase::Done)
    }

    fn end_round(&mut self) -> Phase {
        self.rounds += 1;
        let lengths_settled = !(self.constraints.lengths && self.current.planar().is_some())
            || self.length_step < self.options.min_length_step;
        if !self.changed_in_round && lengths_settled {
            self.converged = true;
            return Phase::Done;
        }
        if self.rounds >= self.options.max_rounds {
            return Phase::Done;
        }
        self.changed_in_round = false;
        Phase::Drives { joint: 0, pair: 0 }
    }

    /// Tries motor × gear pair `pair` at `joint`, every ratio it allows.
    fn try_pair(&mut self, joint: usize, pair: usize) {
        let gears = self.constraints.catalogue.gears.len();
        let motor = self.constraints.catalogue.motors[pair / gears].clone();
        let family = self.constraints.catalogue.gears[pair % gears].clone();
        let speed = self.current.actuators()[joint].max_speed;
        let others = self.current.drive_mass() - self.current.actuators()[joint].mass();
        if others + motor.mass + family.mass > self.constraints.mass_budget * (1.0 + 1e-12) {
            return;
        }
        let top_ratio = motor.no_load_speed / speed;
        let placement = self.constraints.placement;
        let current = self.current.clone();
        let design_at = |ratio: f64| {
            let drive = Drive {
                motor: motor.clone(),
                gear: family.at(ratio),
                placement,
            };
            let mut d = current.clone();
            if let Some(a) = d.actuator_mut(joint) {
                *a = ActuatorSpec::driven(drive, speed);
            }
            d
        };
        let mut tried: Vec<(AnyDesign, f64)> = Vec::new();
        if family.is_continuous() {
            let [lo, hi] = family.ratio_bounds();
            // Strictly below the ratio at which the joint's speed is the top speed.
            let hi = hi.min(top_ratio * (1.0 - 1e-6));
            if hi < lo {
                return;
            }
            let (mut a, mut b) = (lo.ln(), hi.ln());
            let phi = 0.5 * (5f64.sqrt() - 1.0);
            let mut x1 = b - phi * (b - a);
            let mut x2 = a + phi * (b - a);
            let d1 = design_at(x1.exp());
            let mut f1 = self.cost_of(&d1);
            tried.push((d1, f1));
            let d2 = design_at(x2.exp());
            let mut f2 = self.cost_of(&d2);
            tried.push((d2, f2));
            for _ in 2..self.options.ratio_evaluations {
                if f1 <= f2 {
                    b = x2;
                    x2 = x1;
                    f2 = f1;
                    x1 = b - phi * (b - a);
                    let d = design_at(x1.exp());
                    f1 = self.cost_of(&d);
                    tried.push((d, f1));
                } else {
                    a = x1;
                    x1 = x2;
                    f1 = f2;
                    x2 = a + phi * (b - a);
                    let d = design_at(x2.exp());
                    f2 = self.cost_of(&d);
                    tried.push((d, f2));
                }
            }
        } else {
            for r in family.ratios.iter().filter(|r| r.ratio < top_ratio) {
                let d = design_at(r.ratio);
                let f = self.cost_of(&d);
                tried.push((d, f));
            }
        }
        for (d, f) in tried {
            let better = self.candidate.as_ref().is_none_or(|(_, c)| f < *c);
            if f.is_finite() && better {
                self.candidate = Some((d, f));
            }
        }
    }

    /// One pattern-search step over a planar arm's lengths: move `step` of the reach from
    /// one link to a neighbour (each pair, both ways), keep the best if it helps, else
    /// halve the step.
    fn try_lengths(&mut self) {
        let Some(p) = self.current.planar().cloned() else {
            return;
        };
        let Some(s) = self.start.planar().cloned() else {
            return;
        };
        let reach: f64 = p.links.iter().map(|l| l.length).sum();
        let delta = self.length_step * reach;
        let [lo, hi] = self.constraints.length_bounds;
        let mut best: Option<(AnyDesign, f64)> = None;
        for k in 0..p.links.len().saturating_sub(1) {
            for sign in [1.0, -1.0] {
                let mut d = p.clone();
                let (a, b) = (
                    d.links[k].length + sign * delta,
                    d.links[k + 1].length - sign * delta,
                );
                let ok = |x: f64, i: usize| {
                    let l0 = s.links[i].length;
                    x >= lo * l0 && x <= hi * l0
                };
                if !(ok(a, k) && ok(b, k + 1)) {
                    continue;
                }
                scale_link(&mut d.links[k], a);
                scale_link(&mut d.links[k + 1], b);
                let any = AnyDesign::Planar(d);
                let f = self.cost_of(&any);
                if f.is_finite() && best.as_ref().is_none_or(|(_, c)| f < *c) {
                    best = Some((any, f));
                }
            }
        }
        match best {
            Some((d, f)) if f < self.current_cost => {
                self.current = d;
                self.current_cost = f;
                self.changed_in_round = true;
            }
            _ => self.length_step *= 0.5,
        }
    }

    /// The share of the search done, in [0, 1] (by rounds and the joint reached).
    #[must_use]
    pub fn progress(&self) -> f64 {
        if self.phase == Phase::Done {
            return 1.0;
        }
        let n = self.current.dof().max(1);
        let within = match self.phase {
            Phase::Drives { joint, pair } => {
                (joint as f64 + pair as f64 / self.pairs().max(1) as f64) / n as f64
            }
            _ => 1.0,
        };
        ((self.rounds as f64 + within) / self.options.max_rounds.max(1) as f64).min(1.0)
    }

    /// The best design so far.
    #[must_use]
    pub fn best_design(&self) -> AnyDesign {
        self.current.clone()
    }

    /// The objective after each step.
    #[must_use]
    pub fn history(&self) -> &[f64] {
        &self.history
    }

    /// Runs to the end and reports, the start and the result summarised on
    /// `report_samples`.
    ///
    /// # Errors
    /// The core's errors for the designs reported.
    pub fn finish(mut self) -> Result<DriveReport, DesignError> {
        while self.step()? {}
        let o = &self.options;
        let before = evaluate_summary(&self.start, o.report_samples, o.seed)?;
        let after = evaluate_summary(&self.current, o.report_samples, o.seed)?;
        let choices = choices(&self.current)?.into_iter().flatten().collect();
        Ok(DriveReport {
            drive_mass: self.current.drive_mass(),
            mass_budget: self.constraints.mass_budget,
            design: self.current,
            before,
            after,
            first: self.first,
            first_summary: self.first_summary,
            choices,
            steps: self.steps,
            evaluations: self.evaluations,
            starts: vec![StartReport {
                iterations: self.steps,
                evaluations: self.evaluations,
                best: self.current_cost,
            }],
            history: self.history,
            converged: self.converged,
        })
    }
}

/// Scales a planar link to `length` as a uniform beam: mass and centre of mass in
/// proportion, the inertia about the centre of mass as the cube.
fn scale_link(link: &mut crate::model::planar::LinkSpec, length: f64) {
    let s = length / link.length;
    link.length = length;
    link.mass *= s;
    link.com = [link.com[0] * s, link.com[1] * s];
    link.inertia *= s * s * s;
}

/// The lightest motor and gear pair of `catalogue` (and its largest ratio the operating
/// speed allows) that moves a joint at `speed` (rad/s).
fn lightest_drive(catalogue: &Catalogue, speed: f64, placement: Placement) -> Option<Drive> {
    let mut best: Option<(f64, Drive)> = None;
    for m in &catalogue.motors {
        for g in &catalogue.gears {
            let Some(ratio) = largest_ratio(g, m.no_load_speed / speed) else {
                continue;
            };
            let mass = m.mass + g.mass;
            if best.as_ref().is_none_or(|(b, _)| mass < *b) {
                best = Some((
                    mass,
                    Drive {
                        motor: m.clone(),
                        gear: g.at(ratio),
                        placement,
                    },
                ));
            }
        }
    }
    best.map(|(_, d)| d)
}

/// The largest ratio of `g` strictly below `top` (the ratio at which the operating speed
/// is the top speed), if any; for a range, halfway (in log) to it, where the torque left
/// at speed is still large.
fn largest_ratio(g: &GearFamily, top: f64) -> Option<f64> {
    if g.is_continuous() {
        let [lo, hi] = g.ratio_bounds();
        let hi = hi.min(top * (1.0 - 1e-6));
        (hi >= lo).then(|| (lo * hi).sqrt())
    } else {
        g.ratios.iter().map(|r| r.ratio).rfind(|&r| r < top)
    }
}

/// The box summary of any design.
///
/// # Errors
/// The core's errors for the design.
pub fn evaluate_summary(
    d: &AnyDesign,
    samples: usize,
    seed: u64,
) -> Result<BoxSummary, DesignError> {
    let chain = chain_of_any(d)?;
    chain_summary(&chain, samples, seed)
}

/// −(ā0 + wv āv) (m/s²).
fn objective(s: &BoxSummary, weight_max_speed: f64) -> f64 {
    -(s.mean_iso_accel_zero + weight_max_speed * s.mean_iso_accel_max_speed)
}

/// Runs the drive study to the end.
///
/// # Errors
/// As [`DriveOptimizer::new`] and [`DriveOptimizer::finish`].
pub fn optimize_drives(
    start: &AnyDesign,
    constraints: &DriveConstraints,
    options: &DriveOptions,
) -> Result<DriveReport, DesignError> {
    DriveOptimizer::new(start, constraints, options)?.finish()
}

impl Study for DriveOptimizer {
    type Design = AnyDesign;
    type Constraints = DriveConstraints;
    type Options = DriveOptions;
    type Report = DriveReport;
    const BUDGET_AXIS: &'static str = "Σ drive mass (kg)";
    const BUDGET_UNIT: &'static str = "kg";

    fn prepare(
        start: &AnyDesign,
        c: &DriveConstraints,
        o: &DriveOptions,
    ) -> Result<Self, DesignError> {
        Self::new(start, c, o)
    }

    fn advance(&mut self) -> Result<bool, DesignError> {
        self.step()
    }

    fn conclude(self) -> Result<DriveReport, DesignError> {
        self.finish()
    }

    /// The budget here is a mass (kg).
    fn with_budget(c: &DriveConstraints, budget: f64) -> DriveConstraints {
        DriveConstraints {
            mass_budget: budget,
            ..c.clone()
        }
    }

    fn check(start: &AnyDesign, c: &DriveConstraints, o: &DriveOptions) -> Result<(), DesignError> {
        // Cheap enough: one summary of the lightest drives.
        Self::new(
            start,
            c,
            &DriveOptions {
                samples: crate::workspace::sampling::REPLICATES,
                ..o.clone()
            },
        )
        .map(|_| ())
    }

    fn warm(
        previous: &DriveReport,
        start: &AnyDesign,
        c: &DriveConstraints,
        o: &DriveOptions,
    ) -> Option<(AnyDesign, DriveOptions)> {
        // The previous budget's result, if it fits this budget, is a start as good.
        (previous.drive_mass <= c.mass_budget).then(|| {
            let mut d = previous.design.clone();
            d.name_mut().clone_from(&start.name().to_owned());
            (d, o.clone())
        })
    }

    fn better(cold: DriveReport, warm: DriveReport) -> DriveReport {
        let score =
            |r: &DriveReport| r.after.mean_iso_accel_zero + r.after.mean_iso_accel_max_speed;
        if score(&cold) >= score(&warm) {
            cold
        } else {
            DriveReport {
                before: cold.before,
                ..warm
            }
        }
    }

    fn best(&self) -> AnyDesign {
        self.best_design()
    }

    fn progress(&self) -> f64 {
        DriveOptimizer::progress(self)
    }

    fn history(&self) -> &[f64] {
        DriveOptimizer::history(self)
    }

    fn outcome(r: &DriveReport) -> Outcome<'_, AnyDesign> {
        Outcome {
            design: &r.design,
            steps: r.steps,
            history: &r.history,
            starts: &r.starts,
            point: [
                r.drive_mass,
                r.after.mean_iso_accel_zero,
                r.after.mean_iso_accel_max_speed,
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quick() -> DriveOptions {
        DriveOptions {
            samples: 256,
            report_samples: 1024,
            max_rounds: 3,
            ..DriveOptions::default()
        }
    }

    /// The result is within the budget, never worse than the first design on the search's
    /// own samples, every joint driven by a catalogue motor at a ratio it is sold in; a
    /// larger budget does at least as well.
    #[test]
    fn the_paper_arm_under_a_mass_budget() {
        let start = AnyDesign::preset("khatib-burdick-1986-initial").unwrap();
        let o = quick();
        let small = optimize_drives(&start, &DriveConstraints::new(3.0), &o).unwrap();
        assert!(small.drive_mass <= 3.0 + 1e-12, "{}", small.drive_mass);
        let first = objective(&small.first_summary, 1.0);
        assert!(small.history.last().copied().unwrap() <= first);
        let cat = Catalogue::builtin();
        for c in &small.choices {
            assert!(cat.motor(&c.motor).is_some(), "{}", c.motor);
            let g = cat.gear(&c.gear).unwrap();
            assert!(g.is_continuous() || g.ratios.iter().any(|r| r.ratio == c.ratio));
            assert!(c.top_speed > 2.0);
        }
        let large = optimize_drives(&start, &DriveConstraints::new(8.0), &o).unwrap();
        let score = |r: &DriveReport| {
            evaluate_summary(&r.design, 1024, 7)
                .map(|s| s.mean_iso_accel_zero + s.mean_iso_accel_max_speed)
                .unwrap()
        };
        assert!(
            score(&large) >= 0.97 * score(&small),
            "{} vs {}",
            score(&large),
            score(&small)
        );
    }

    #[test]
    fn a_budget_below_the_lightest_drives_is_refused_with_their_mass() {
        let start = AnyDesign::preset("franka-panda").unwrap();
        let e = DriveOptimizer::new(&start, &DriveConstraints::new(0.1), &quick()).unwrap_err();
        assert_eq!(e.field().to_string(), "constraints.mass_budget");
        assert!(e.to_string().contains("lightest drives"), "{e}");
    }
}
