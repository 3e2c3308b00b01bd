//! Design optimization (paper sections 5 and 6): find link lengths, centre-of-mass
//! offsets and actuator sizes that maximise the end-effector's available isotropic
//! acceleration, or minimise the global cost of eq. 27.
//!
//! # Method
//! A generalised pattern search (GPS) in the box-normalised design variables, polled
//! along ±e_k and, for the peak torques, along e_i − e_j (the directions that trade
//! torque between joints along an active budget). Poll points are projected onto the
//! box and the torque budget; other constraints (the length of the last link for
//! n > 2) act as an extreme barrier. The step halves after a failed poll and the run
//! stops when it falls below `min_step`. Pattern search needs no gradient, so the kinks
//! of the cost (the min() of eqs. 17, 23 and of the inscribed radius) do not stall it,
//! and it only ever moves to a strictly better feasible point: the result is never
//! worse than where it started. Each poll is one [`Optimizer::step`], so a UI can run
//! a few per frame. Multi-start from deterministic pseudo-random points (seeded).

mod constraints;
pub mod drives;
pub mod scaling;

pub use constraints::{Constraints, StructureModel};

use crate::error::{DesignError, Num};
use crate::model::planar::Design;
use crate::workspace::{summary, Space, Summary};
use crate::Arm;

/// Refuses a design with a motor-and-gear actuator in a study that scales peak torques
/// under a torque budget: such a joint's torque follows from its drive.
///
/// # Errors
/// [`DesignError::Invalid`] naming the first such joint's actuator.
pub(crate) fn refuse_drives(d: &crate::model::AnyDesign) -> Result<(), DesignError> {
    match d.first_drive() {
        Some(i) => Err(DesignError::Invalid {
            field: d.actuator_field(i),
            reason: "this joint's torque follows from its motor and gear, and the torque-budget \
                     study scales peak torques: choose drives with a mass budget (--mass-budget) \
                     instead, or give the actuator by its limits"
                .to_owned(),
        }),
        None => Ok(()),
    }
}

/// What the optimizer minimises.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Objective {
    /// The global cost of eq. 27 (joint-space grid; s²/m).
    PaperCost,
    /// −(ā0 + wv·āv): maximise the workspace averages of the isotropic accelerations
    /// (m/s²), over a Cartesian grid for two-link arms and a joint grid otherwise.
    IsoAccel {
        /// Weight of āv against ā0.
        weight_max_speed: f64,
    },
}

impl Objective {
    /// [`Objective::IsoAccel`] with equal weights.
    #[must_use]
    pub fn default_iso_accel() -> Self {
        Self::IsoAccel {
            weight_max_speed: 1.0,
        }
    }

    /// A short name for reports.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::PaperCost => "paper-cost",
            Self::IsoAccel { .. } => "iso-accel",
        }
    }
}

/// Options of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeOptions {
    /// What to minimise.
    pub objective: Objective,
    /// Grid cells per axis of the finest polls: where the objective has converged
    /// ([`OptimizeOptions::for_objective`] says how that was checked).
    pub resolution: usize,
    /// Grid cells per axis of the first polls. The resolution doubles every second
    /// halving of the step, up to `resolution`: large steps compare designs that differ
    /// a lot, small ones need the fine grid.
    pub coarse_resolution: usize,
    /// Grid cells per axis for the before/after report.
    pub report_resolution: usize,
    /// Seed of the multi-start points.
    pub seed: u64,
    /// Extra starts after the given design.
    pub restarts: usize,
    /// Limit on polls over all starts.
    pub max_iterations: usize,
    /// First step, as a fraction of each variable's range.
    pub initial_step: f64,
    /// A run ends when its step falls below this.
    pub min_step: f64,
}

impl OptimizeOptions {
    /// The options for `objective`, at resolutions where it has converged. ā0 + āv on the
    /// Cartesian grid is within 0.1 % of its 512² value from 64² on (Figs. 5 and 6). Eq. 27's
    /// global cost is not smooth: a cell whose joint saturates at speed costs the κ clamp
    /// (about 500 times a typical cell), so the estimate moves with how the grid meets the
    /// saturated region's edge, by 3 % between 256² and 1024² and by a factor 2 between 40²
    /// and 256² for the Fig. 6 design; it polls up to 256² (about 1 ms a design).
    #[must_use]
    pub fn for_objective(objective: Objective) -> Self {
        match objective {
            Objective::PaperCost => Self {
                objective,
                resolution: 256,
                coarse_resolution: 64,
                ..Self::default()
            },
            Objective::IsoAccel { .. } => Self {
                objective,
                ..Self::default()
            },
        }
    }
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        Self {
            objective: Objective::default_iso_accel(),
            resolution: 64,
            coarse_resolution: 32,
            report_resolution: 256,
            seed: 1,
            restarts: 1,
            max_iterations: 400,
            initial_step: 0.125,
            min_step: 2e-3,
        }
    }
}

/// One design's figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// The objective value (lower is better), on the objective's own sampling at the
    /// report resolution.
    pub objective: f64,
    /// The objective at twice the polls' finest resolution: how far the value the
    /// optimizer compared designs by is from a finer grid's.
    pub objective_check: f64,
    /// Workspace averages and global cost on the tool's one sampling
    /// ([`Space::default_for`], [`Report::space`]) at the report resolution, whatever
    /// the objective: the figures the explorer's summary and `map --summary` show.
    pub summary: Summary,
    /// The same figures on the objective's own sampling (the joint grid for eq. 27) at
    /// the report resolution, with the share of the cost the κ clamp makes there.
    pub objective_summary: Summary,
}

/// One start of a multi-start run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartReport {
    /// Polls it made.
    pub iterations: usize,
    /// Objective evaluations it made.
    pub evaluations: usize,
    /// Its best objective, at the polls' finest resolution (infinite where it found no
    /// feasible point).
    pub best: f64,
}

/// The outcome of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The best design found (the start itself if nothing better was).
    pub design: Design,
    /// Polls made.
    pub iterations: usize,
    /// Objective evaluations made.
    pub evaluations: usize,
    /// [`Objective::name`].
    pub objective_name: &'static str,
    /// The sampling of the summaries in `before` and `after`, and its cells per axis.
    pub space: Space,
    /// See [`Report::space`].
    pub resolution: usize,
    /// The objective's own sampling, and the cells per axis of its finest polls and of
    /// the check ([`Evaluation::objective_check`]).
    pub objective_space: Space,
    /// See [`Report::objective_space`].
    pub poll_resolution: usize,
    /// See [`Report::objective_space`].
    pub check_resolution: usize,
    /// The start, as given.
    pub before: Evaluation,
    /// The result.
    pub after: Evaluation,
    /// [`Constraints::violation`] of the result (0 when feasible).
    pub constraint_violation: f64,
    /// Whether every start ran to `min_step` (rather than hitting `max_iterations`).
    pub converged: bool,
    /// The objective of the start in progress after each poll, at that poll's
    /// resolution (it steps where the resolution doubles or a new start begins).
    pub history: Vec<f64>,
    /// Each start: the given design first, then the seeded ones.
    pub starts: Vec<StartReport>,
}

/// A small deterministic generator (SplitMix64): the multi-start needs a few
/// reproducible numbers on native and wasm alike, not a dependency.
#[derive(Debug, Clone)]
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Var {
    Length(usize),
    Com(usize),
    Torque(usize),
    /// A link's mass as a multiple of its structural bound.
    Mass(usize),
    /// A link's inertia as a multiple of its structural bound.
    Inertia(usize),
}

/// The design study: variables, bounds and the map from variables to a design.
#[derive(Debug, Clone)]
struct Problem {
    start: Design,
    constraints: Constraints,
    vars: Vec<Var>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    objective: Objective,
    space: Space,
}

impl Problem {
    fn new(start: &Design, c: &Constraints, opts: &OptimizeOptions) -> Result<Self, DesignError> {
        refuse_drives(&start.clone().into())?;
        c.validate(start)?;
        Arm::try_new(start)?;
        let max = crate::workspace::MAX_RESOLUTION / 2;
        for (field, value, min) in [
            ("resolution", opts.resolution, opts.coarse_resolution.max(4)),
            ("coarse_resolution", opts.coarse_resolution, 4),
            ("report_resolution", opts.report_resolution, 4),
        ] {
            if !(min..=max).contains(&value) {
                return Err(DesignError::OutOfRange {
                    field: field.into(),
                    value: value as f64,
                    min: min as f64,
                    max: max as f64,
                });
            }
        }
        if let Objective::IsoAccel { weight_max_speed } = opts.objective {
            crate::error::non_negative(|| "objective.weight_max_speed".into(), weight_max_speed)?;
        }
        let n = start.links.len();
        let (mut vars, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new());
        let [l_lo, l_hi] = c.length_bounds;
        if c.free_lengths && n > 1 {
            // l_n = S − Σ others must stay in [l_lo, l_hi]: tighten each free length.
            let rest = (n - 2) as f64;
            let min = l_lo.max(c.length_sum - l_hi - rest * l_hi);
            let max = l_hi.min(c.length_sum - l_lo - rest * l_lo);
            for i in 0..n - 1 {
                vars.push(Var::Length(i));
                lo.push(min);
                hi.push(max);
            }
        }
        if c.free_com {
            for i in 0..n {
                vars.push(Var::Com(i));
                lo.push(c.com_bounds[0]);
                hi.push(c.com_bounds[1]);
            }
        }
        if c.free_torques {
            for i in 0..n {
                vars.push(Var::Torque(i));
                lo.push(c.torque_bounds[0]);
                hi.push(c.torque_bounds[1]);
            }
        }
        for (free, var) in [
            (c.free_masses, Var::Mass as fn(usize) -> Var),
            (c.free_inertias, Var::Inertia as fn(usize) -> Var),
        ] {
            if free {
                for i in 0..n {
                    vars.push(var(i));
                    lo.push(1.0);
                    hi.push(c.mass_factor_max);
                }
            }
        }
        let arm = Arm::try_new(start)?;
        let space = match opts.objective {
            Objective::IsoAccel { .. }
                if crate::analysis::two_link::TwoLink::new(&arm).is_some() =>
            {
                Space::Cartesian
            }
            _ => Space::Joint,
        };
        Ok(Self {
            start: start.clone(),
            constraints: c.clone(),
            vars,
            lo,
            hi,
            objective: opts.objective,
            space,
        })
    }

    fn dim(&self) -> usize {
        self.vars.len()
    }

    /// The normalised variables of `d`, clamped into the box and onto the budget.
    fn encode(&self, d: &Design) -> Vec<f64> {
        let u: Vec<f64> = self
            .vars
            .iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(v, (&lo, &hi))| {
                let l = |i: usize| &d.links[i];
                let c = &self.constraints;
                let x = match *v {
                    Var::Length(i) => l(i).length,
                    Var::Com(i) => l(i).com[0] / l(i).length,
                    Var::Torque(i) => l(i).actuator.peak_torque,
                    Var::Mass(i) => {
                        l(i).mass / c.mass_bound(l(i).length, l(i).actuator.peak_torque)
                    }
                    Var::Inertia(i) => {
                        l(i).inertia
                            / c.inertia_bound(l(i).length, l(i).com[0], l(i).actuator.peak_torque)
                    }
                };
                if hi > lo {
                    ((x - lo) / (hi - lo)).clamp(0.0, 1.0)
                } else {
                    0.0
                }
            })
            .collect();
        self.project(u)
    }

    fn value(&self, u: &[f64], k: usize) -> f64 {
        self.lo[k] + u[k] * (self.hi[k] - self.lo[k])
    }

    /// Projects onto the box and, if set, onto Σ Γ̄0 ≤ budget (Euclidean in N·m).
    fn project(&self, mut u: Vec<f64>) -> Vec<f64> {
        for x in &mut u {
            *x = x.clamp(0.0, 1.0);
        }
        let Some(budget) = self.constraints.torque_budget else {
            return u;
        };
        let torque_vars: Vec<usize> = (0..self.dim())
            .filter(|&k| matches!(self.vars[k], Var::Torque(_)))
            .collect();
        if torque_vars.is_empty() {
            return u;
        }
        let fixed: f64 = self
            .start
            .links
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.vars.contains(&Var::Torque(*i)))
            .map(|(_, l)| l.actuator.peak_torque)
            .sum();
        let mut values: Vec<f64> = torque_vars.iter().map(|&k| self.value(&u, k)).collect();
        let lo: Vec<f64> = torque_vars.iter().map(|&k| self.lo[k]).collect();
        let hi: Vec<f64> = torque_vars.iter().map(|&k| self.hi[k]).collect();
        project_onto_budget(&mut values, &lo, &hi, fixed, budget);
        for (&k, g) in torque_vars.iter().zip(values) {
            u[k] = if self.hi[k] > self.lo[k] {
                (g - self.lo[k]) / (self.hi[k] - self.lo[k])
            } else {
                0.0
            };
        }
        u
    }

    /// The design for normalised variables `u`, masses and inertias derived at their
    /// bounds; `None` where the last link's length leaves its bounds.
    fn decode(&self, u: &[f64]) -> Option<Design> {
        let c = &self.constraints;
        let mut d = self.start.clone();
        let n = d.links.len();
        for (k, v) in self.vars.iter().enumerate() {
            let x = self.value(u, k);
            if let Var::Length(i) = *v {
                d.links[i].length = x;
            }
        }
        if c.free_lengths {
            if n == 1 {
                d.links[0].length = c.length_sum;
            } else {
                let others: f64 = d.links[..n - 1].iter().map(|l| l.length).sum();
                let last = c.length_sum - others;
                if last < c.length_bounds[0] - 1e-12 || last > c.length_bounds[1] + 1e-12 {
                    return None;
                }
                d.links[n - 1].length = last;
            }
        }
        for (k, v) in self.vars.iter().enumerate() {
            let x = self.value(u, k);
            match *v {
                Var::Com(i) => d.links[i].com[0] = x * d.links[i].length,
                Var::Torque(i) => d.links[i].actuator.peak_torque = x,
                Var::Length(_) | Var::Mass(_) | Var::Inertia(_) => {}
            }
        }
        for l in &mut d.links {
            let peak = l.actuator.peak_torque;
            l.mass = c.mass_bound(l.length, peak);
            l.inertia = c.inertia_bound(l.length, l.com[0], peak);
            l.actuator.torque_at_max_speed = c.torque_ratio_at_max_speed * peak;
            l.actuator.max_speed = c.max_speed;
        }
        // Free masses and inertias: multiples of the bounds just derived.
        for (k, v) in self.vars.iter().enumerate() {
            let x = self.value(u, k);
            match *v {
                Var::Mass(i) => d.links[i].mass *= x,
                Var::Inertia(i) => d.links[i].inertia *= x,
                _ => {}
            }
        }
        Some(d)
    }

    fn evaluate_design(
        &self,
        d: &Design,
        resolution: usize,
    ) -> Result<(f64, Summary), DesignError> {
        let arm = Arm::try_new(d)?;
        let s = summary(&arm, self.space, [resolution, resolution])?;
        let value = match self.objective {
            Objective::PaperCost => {
                let joint = if self.space == Space::Joint {
                    s
                } else {
                    summary(&arm, Space::Joint, [resolution, resolution])?
                };
                joint.global_cost.ok_or_else(|| DesignError::Unsupported {
                    field: "workspace".into(),
                    reason: "w(q) is 0 everywhere: the global cost is undefined".to_owned(),
                })?
            }
            Objective::IsoAccel { weight_max_speed } => {
                -(s.mean_iso_accel_zero + weight_max_speed * s.mean_iso_accel_max_speed)
            }
        };
        if !value.is_finite() {
            return Err(DesignError::NotFinite {
                field: "objective".into(),
                value,
            });
        }
        Ok((value, s))
    }
}

/// A run in progress: create with [`Optimizer::new`], call [`Optimizer::step`] until it
/// returns `false`, then [`Optimizer::finish`].
#[derive(Debug, Clone)]
pub struct Optimizer {
    problem: Problem,
    options: OptimizeOptions,
    rng: SplitMix64,
    directions: Vec<Vec<f64>>,
    /// The current start's point, its value at `resolution`, the step, and how often the
    /// step has halved (which sets the resolution).
    current: Vec<f64>,
    current_value: f64,
    step: f64,
    halvings: u32,
    resolution: usize,
    starts_left: usize,
    /// The best point of the finished starts and its value at the finest resolution.
    best: Option<(Vec<f64>, f64)>,
    iterations: usize,
    evaluations: usize,
    /// The current start's polls and evaluations so far.
    start_iterations: usize,
    start_evaluations: usize,
    starts: Vec<StartReport>,
    history: Vec<f64>,
    hit_limit: bool,
    done: bool,
}

impl Optimizer {
    /// Prepares a run from `start` under `constraints`.
    ///
    /// # Errors
    /// The errors of [`Constraints::validate`] (infeasible or malformed constraints) and of
    /// evaluating the start (an invalid design, or a non-finite objective).
    pub fn new(
        start: &Design,
        constraints: &Constraints,
        options: &OptimizeOptions,
    ) -> Result<Self, DesignError> {
        let problem = Problem::new(start, constraints, options)?;
        let d = problem.dim();
        let torques: Vec<usize> = (0..d)
            .filter(|&k| matches!(problem.vars[k], Var::Torque(_)))
            .collect();
        let directions = poll_directions(d, &torques);
        let u0 = problem.encode(start);
        let d0 = problem.decode(&u0).ok_or_else(|| DesignError::Infeasible {
            field: "constraints.length_bounds".into(),
            reason: "the start's lengths cannot be brought inside the bounds".to_owned(),
        })?;
        let resolution = options.coarse_resolution.min(options.resolution);
        let (v0, _) = problem.evaluate_design(&d0, resolution)?;
        Ok(Self {
            problem,
            options: options.clone(),
            rng: SplitMix64(options.seed),
            directions,
            current: u0,
            current_value: v0,
            step: options.initial_step,
            halvings: 0,
            resolution,
            starts_left: options.restarts,
            best: None,
            iterations: 0,
            evaluations: 1,
            start_iterations: 0,
            start_evaluations: 1,
            starts: Vec::new(),
            history: vec![v0],
            hit_limit: false,
            done: d == 0,
        })
    }

    /// The resolution after `halvings` halvings of the step: the coarse one doubled every
    /// second halving, up to the finest.
    fn resolution_after(&self, halvings: u32) -> usize {
        let o = &self.options;
        o.coarse_resolution
            .checked_shl(halvings / 2)
            .map_or(o.resolution, |r| r.min(o.resolution))
    }

    /// The objective of normalised point `u` at `resolution` (infinite where `u` is not a
    /// design), counted.
    fn value_of(&mut self, u: &[f64], resolution: usize) -> Result<f64, DesignError> {
        let Some(design) = self.problem.decode(u) else {
            return Ok(f64::INFINITY);
        };
        self.evaluations += 1;
        self.start_evaluations += 1;
        Ok(self.problem.evaluate_design(&design, resolution)?.0)
    }

    /// Ends the current start: its point at the finest resolution against the best.
    fn end_start(&mut self) -> Result<(), DesignError> {
        let finest = self.options.resolution;
        let value = if self.resolution == finest {
            self.current_value
        } else {
            let u = self.current.clone();
            self.value_of(&u, finest)?
        };
        self.starts.push(StartReport {
            iterations: self.start_iterations,
            evaluations: self.start_evaluations,
            best: value,
        });
        if self.best.as_ref().is_none_or(|b| value < b.1) {
            self.best = Some((self.current.clone(), value));
        }
        Ok(())
    }

    /// One poll. Returns `Ok(true)` while there is more to do.
    ///
    /// # Errors
    /// A design on the way evaluates to a non-finite objective or is rejected by the core.
    pub fn step(&mut self) -> Result<bool, DesignError> {
        if self.done {
            return Ok(false);
        }
        if self.iterations >= self.options.max_iterations {
            self.hit_limit = true;
            self.done = true;
            self.end_start()?;
            return Ok(false);
        }
        self.iterations += 1;
        self.start_iterations += 1;
        let mut best_here: Option<(Vec<f64>, f64)> = None;
        let directions = std::mem::take(&mut self.directions);
        for dir in &directions {
            let trial: Vec<f64> = self
                .current
                .iter()
                .zip(dir)
                .map(|(x, d)| x + self.step * d)
                .collect();
            let trial = self.problem.project(trial);
            if trial == self.current {
                continue;
            }
            let v = self.value_of(&trial, self.resolution);
            let v = match v {
                Ok(v) => v,
                Err(e) => {
                    self.directions = directions;
                    return Err(e);
                }
            };
            if v < best_here.as_ref().map_or(self.current_value, |b| b.1) {
                best_here = Some((trial, v));
            }
        }
        self.directions = directions;
        match best_here {
            Some((u, v)) => {
                self.current = u;
                self.current_value = v;
            }
            None => {
                self.step *= 0.5;
                self.halvings += 1;
                let r = self.resolution_after(self.halvings);
                if r != self.resolution {
                    // Finer from here on: the current point's value on the finer grid.
                    self.resolution = r;
                    let u = self.current.clone();
                    self.current_value = self.value_of(&u, r)?;
                }
            }
        }
        self.history.push(self.current_value);
        if self.step < self.options.min_step {
            self.end_start()?;
            if self.starts_left == 0 {
                self.done = true;
                return Ok(false);
            }
            self.starts_left -= 1;
            let u: Vec<f64> = (0..self.problem.dim())
                .map(|_| self.rng.next_f64())
                .collect();
            self.current = self.problem.project(u);
            self.step = self.options.initial_step;
            self.halvings = 0;
            self.resolution = self.resolution_after(0);
            self.start_iterations = 0;
            self.start_evaluations = 0;
            let u = self.current.clone();
            self.current_value = self.value_of(&u, self.resolution)?;
        }
        Ok(true)
    }

    /// The objective of the start in progress after each poll so far.
    #[must_use]
    pub fn history(&self) -> &[f64] {
        &self.history
    }

    /// Polls made so far.
    #[must_use]
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The grid cells per axis of the polls now.
    #[must_use]
    pub fn resolution(&self) -> usize {
        self.resolution
    }

    /// A rough progress fraction in [0, 1] (iterations against the limit, or 1 when done).
    #[must_use]
    pub fn progress(&self) -> f64 {
        if self.done {
            1.0
        } else {
            (self.iterations as f64 / self.options.max_iterations as f64).min(1.0)
        }
    }

    /// Whether the run has ended.
    #[must_use]
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// The best design so far: the best finished start's, or while the first start runs
    /// its current point.
    #[must_use]
    pub fn best_design(&self) -> Design {
        let u = self.best.as_ref().map_or(&self.current, |b| &b.0);
        self.problem
            .decode(u)
            .unwrap_or_else(|| self.problem.start.clone())
    }

    /// The evaluation of `design`: the objective at `report` and `check` cells per axis,
    /// the summaries at `report`.
    fn evaluation(
        &self,
        design: &Design,
        report: usize,
        check: usize,
    ) -> Result<Evaluation, DesignError> {
        let p = &self.problem;
        let (objective, objective_summary) = p.evaluate_design(design, report)?;
        let (objective_check, _) = p.evaluate_design(design, check)?;
        let arm = Arm::try_new(design)?;
        let joint_for_cost = match p.objective {
            Objective::PaperCost => Space::Joint,
            Objective::IsoAccel { .. } => p.space,
        };
        let objective_summary = if joint_for_cost == p.space {
            objective_summary
        } else {
            summary(&arm, joint_for_cost, [report, report])?
        };
        // The report's figures on the one sampling, whatever the objective optimized.
        let space = Space::default_for(&Arm::try_new(&p.start)?);
        Ok(Evaluation {
            objective,
            objective_check,
            summary: summary(&arm, space, [report, report])?,
            objective_summary,
        })
    }

    /// Ends the run and reports (before/after at the report resolution).
    ///
    /// # Errors
    /// As [`Optimizer::step`].
    pub fn finish(mut self) -> Result<Report, DesignError> {
        if !self.done || self.starts.is_empty() {
            // Stopped early (a cancelled run), or nothing to poll: the start in progress
            // counts as it is.
            self.end_start()?;
        }
        let p = &self.problem;
        let r = self.options.report_resolution;
        let check = 2 * self.options.resolution;
        let before = self.evaluation(&p.start, r, check)?;
        let mut design = self.best_design();
        let mut after = self.evaluation(&design, r, check)?;
        if after.objective > before.objective && p.constraints.violation(&p.start) <= FEASIBLE {
            // The start as given beats every derived design, and meets the constraints:
            // keep it. (An infeasible start is never kept, however well it scores.)
            design = p.start.clone();
            after = before;
        }
        let space = Space::default_for(&Arm::try_new(&p.start)?);
        let (violation, broken) = p.constraints.worst_violation(&design);
        if violation > FEASIBLE {
            return Err(DesignError::Infeasible {
                field: broken.into(),
                reason: format!(
                    "the best design found breaks it by {} (relative): no feasible design \
                     was reached",
                    crate::error::Num(violation)
                ),
            });
        }
        design.name = if design == p.start {
            p.start.name.clone()
        } else {
            format!("{} (optimized, {})", p.start.name, p.objective.name())
        };
        Ok(Report {
            constraint_violation: violation,
            design,
            iterations: self.iterations,
            evaluations: self.evaluations,
            objective_name: p.objective.name(),
            space,
            resolution: r,
            objective_space: p.space,
            poll_resolution: self.options.resolution,
            check_resolution: check,
            before,
            after,
            converged: !self.hit_limit,
            history: self.history,
            starts: self.starts,
        })
    }
}

/// Largest relative constraint violation a result may have (rounding of the projection).
pub const FEASIBLE: f64 = 1e-9;

/// Runs an optimization to the end.
///
/// # Errors
/// As [`Optimizer::new`] and [`Optimizer::step`].
pub fn optimize(
    start: &Design,
    constraints: &Constraints,
    options: &OptimizeOptions,
) -> Result<Report, DesignError> {
    let mut opt = Optimizer::new(start, constraints, options)?;
    while opt.step()? {}
    opt.finish()
}

/// The pattern search's poll directions in `dim` variables: ±e_k, and e_i − e_j both ways
/// for each pair of the `torques` (moving torque between joints along an active budget).
pub(crate) fn poll_directions(dim: usize, torques: &[usize]) -> Vec<Vec<f64>> {
    let mut directions = Vec::new();
    for k in 0..dim {
        for s in [1.0, -1.0] {
            let mut v = vec![0.0; dim];
            v[k] = s;
            directions.push(v);
        }
    }
    for (a, &i) in torques.iter().enumerate() {
        for &j in &torques[a + 1..] {
            for s in [1.0, -1.0] {
                let mut v = vec![0.0; dim];
                v[i] = s;
                v[j] = -s;
                directions.push(v);
            }
        }
    }
    directions
}

/// Projects torques `values` (each within `lo`..`hi`) onto Σ values + `fixed` ≤ `budget`:
/// Γ_i ← clamp(Γ_i − λ) with the shift λ found by bisection (the Euclidean projection onto
/// the budget's half-space within the box). Unchanged when the sum is within the budget.
pub(crate) fn project_onto_budget(
    values: &mut [f64],
    lo: &[f64],
    hi: &[f64],
    fixed: f64,
    budget: f64,
) {
    let total = |shift: f64| -> f64 {
        values
            .iter()
            .zip(lo.iter().zip(hi))
            .map(|(v, (&l, &h))| (v - shift).clamp(l, h))
            .sum::<f64>()
            + fixed
    };
    if total(0.0) <= budget {
        return;
    }
    let (mut a, mut b) = (0.0, hi.iter().copied().fold(0.0, f64::max));
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if total(m) > budget {
            a = m;
        } else {
            b = m;
        }
    }
    for (v, (&l, &h)) in values.iter_mut().zip(lo.iter().zip(hi)) {
        *v = (*v - b).clamp(l, h);
    }
}

/// `count` torque budgets evenly from `low` to `high` (N·m), both included.
///
/// # Errors
/// [`DesignError::Invalid`] naming `sweep_budget` for a count of 0 or above 1000, or a
/// range that is not positive, finite and increasing (a count of 1 takes `low`).
pub fn budgets(low: f64, high: f64, count: usize) -> Result<Vec<f64>, DesignError> {
    let bad = |reason: String| DesignError::Invalid {
        field: "sweep_budget".into(),
        reason,
    };
    if !(1..=1000).contains(&count) {
        return Err(bad(format!("{count} budgets: give 1 to 1000")));
    }
    if !(low.is_finite() && high.is_finite() && low > 0.0 && (high > low || count == 1)) {
        return Err(bad(format!(
            "{} to {} N·m: need 0 < low < high, finite",
            Num(low),
            Num(high)
        )));
    }
    // A budget is a sum of peak torques, each at most the actuator's limit.
    let most = crate::model::planar::MAX_JOINTS as f64 * crate::model::planar::limits::TORQUE.max;
    if high.max(low) > most {
        return Err(bad(format!(
            "{} N·m is more than {} N·m, {} joints at the largest peak torque a design may give",
            Num(high.max(low)),
            Num(most),
            crate::model::planar::MAX_JOINTS
        )));
    }
    Ok((0..count)
        .map(|k| {
            if count == 1 {
                low
            } else {
                low + (high - low) * k as f64 / (count - 1) as f64
            }
        })
        .collect())
}

/// The torque–acceleration trade-off: the best design at each torque budget. Each budget
/// is run from `start` with `options` and, after the first, also from the best design of
/// the budget before (feasible under a larger budget too; a quarter of the first step, no
/// restarts); the better result at the report resolution is kept. A local search from one
/// start can end in a worse basin at a larger budget (eq. 27's cost did, at 1100 N·m); the
/// second start makes the curve monotone where the budgets increase.
///
/// # Errors
/// The first budget the constraints cannot meet ([`Constraints::validate`], naming
/// `constraints.torque_budget`), and the errors of [`optimize`].
pub fn sweep_budgets(
    start: &Design,
    constraints: &Constraints,
    options: &OptimizeOptions,
    budgets: &[f64],
) -> Result<Vec<Report>, DesignError> {
    let mut sweep = Sweep::new(start, constraints, options, budgets)?;
    while sweep.step()? {}
    Ok(sweep.into_points())
}

/// A design study that runs in steps, as a torque sweep drives it: the planar study
/// ([`Optimizer`]) and a spatial arm's ([`scaling::ScalingOptimizer`]).
pub trait Study: Sized {
    /// The quantity a budget bounds, as a plot's axis names it (the first of
    /// [`Outcome::point`]).
    const BUDGET_AXIS: &'static str = "Σ peak torque (N·m)";
    /// Its unit.
    const BUDGET_UNIT: &'static str = "N·m";
    /// The design it varies.
    type Design: Clone;
    /// What it holds fixed and bounds, the torque budget among them.
    type Constraints: Clone;
    /// How it searches.
    type Options: Clone;
    /// What it finds.
    type Report;
    /// Prepares a run from `start`.
    ///
    /// # Errors
    /// Constraints no design can meet, or a start the core refuses.
    fn prepare(
        start: &Self::Design,
        constraints: &Self::Constraints,
        options: &Self::Options,
    ) -> Result<Self, DesignError>;
    /// One step; `Ok(true)` while there is more.
    ///
    /// # Errors
    /// The core's errors for a design on the way.
    fn advance(&mut self) -> Result<bool, DesignError>;
    /// Ends the run.
    ///
    /// # Errors
    /// The core's errors for the designs reported.
    fn conclude(self) -> Result<Self::Report, DesignError>;
    /// `constraints` with the torque budget `budget` (N·m).
    fn with_budget(constraints: &Self::Constraints, budget: f64) -> Self::Constraints;
    /// Refuses, before any work, constraints no design can meet.
    ///
    /// # Errors
    /// The constraint that cannot be met, by name.
    fn check(
        start: &Self::Design,
        constraints: &Self::Constraints,
        options: &Self::Options,
    ) -> Result<(), DesignError>;
    /// A second run for a budget from the result of the budget before, where the study
    /// can take one: its start and options.
    fn warm(
        previous: &Self::Report,
        start: &Self::Design,
        constraints: &Self::Constraints,
        options: &Self::Options,
    ) -> Option<(Self::Design, Self::Options)>;
    /// Of a budget's run from the start (`cold`) and its warm run, the one kept.
    fn better(cold: Self::Report, warm: Self::Report) -> Self::Report;
    /// The best design so far (what a display shows while the run goes on).
    fn best(&self) -> Self::Design;
    /// The share of the search done, in [0, 1].
    fn progress(&self) -> f64;
    /// The objective after each step so far (lower is better).
    fn history(&self) -> &[f64];
    /// What every study's report says: its design, its steps and objective history, its
    /// starts, and Σ Γ̄0, ā0 and āv of the result.
    fn outcome(report: &Self::Report) -> Outcome<'_, Self::Design>;
}

/// What every study's report says, whatever the study.
#[derive(Debug, Clone, Copy)]
pub struct Outcome<'a, D> {
    /// The design found.
    pub design: &'a D,
    /// Steps the search took.
    pub steps: usize,
    /// The objective after each step.
    pub history: &'a [f64],
    /// Each start's steps and best objective.
    pub starts: &'a [StartReport],
    /// The budget's quantity ([`Study::BUDGET_AXIS`]: Σ Γ̄0 in N·m for the torque
    /// studies, Σ drive mass in kg for the drive study), ā0 and āv (m/s²) of the design
    /// found.
    pub point: [f64; 3],
}

impl Study for Optimizer {
    type Design = Design;
    type Constraints = Constraints;
    type Options = OptimizeOptions;
    type Report = Report;

    fn prepare(start: &Design, c: &Constraints, o: &OptimizeOptions) -> Result<Self, DesignError> {
        Self::new(start, c, o)
    }

    fn advance(&mut self) -> Result<bool, DesignError> {
        self.step()
    }

    fn conclude(self) -> Result<Report, DesignError> {
        self.finish()
    }

    fn with_budget(c: &Constraints, budget: f64) -> Constraints {
        Constraints {
            torque_budget: Some(budget),
            ..c.clone()
        }
    }

    fn check(start: &Design, c: &Constraints, _: &OptimizeOptions) -> Result<(), DesignError> {
        c.validate(start)
    }

    fn warm(
        previous: &Report,
        start: &Design,
        c: &Constraints,
        o: &OptimizeOptions,
    ) -> Option<(Design, OptimizeOptions)> {
        let mut from = Some(previous.design.clone()).filter(|d| c.violation(d) <= FEASIBLE)?;
        from.name.clone_from(&start.name);
        // Near an optimum already: smaller first steps, no restarts (the cold run made
        // them).
        let near = OptimizeOptions {
            initial_step: 0.25 * o.initial_step,
            restarts: 0,
            ..o.clone()
        };
        Some((from, near))
    }

    fn best(&self) -> Design {
        self.best_design()
    }

    fn progress(&self) -> f64 {
        Optimizer::progress(self)
    }

    fn history(&self) -> &[f64] {
        Optimizer::history(self)
    }

    fn outcome(r: &Report) -> Outcome<'_, Design> {
        Outcome {
            design: &r.design,
            steps: r.iterations,
            history: &r.history,
            starts: &r.starts,
            point: [
                r.design.sum_peak_torque(),
                r.after.summary.mean_iso_accel_zero,
                r.after.summary.mean_iso_accel_max_speed,
            ],
        }
    }

    fn better(cold: Report, warm: Report) -> Report {
        if cold.after.objective <= warm.after.objective {
            cold
        } else {
            // Reported against the given start, as the cold run was.
            Report {
                before: cold.before,
                ..warm
            }
        }
    }
}

/// The planar study's torque sweep.
pub type Sweep = BudgetSweep<Optimizer>;

/// [`sweep_budgets`] a step at a time, for a display that runs it over frames, for any
/// [`Study`].
#[derive(Debug, Clone)]
pub struct BudgetSweep<S: Study> {
    start: S::Design,
    constraints: S::Constraints,
    options: S::Options,
    budgets: Vec<f64>,
    points: Vec<S::Report>,
    /// The run in progress: its study, whether it is the warm one, and the cold run's
    /// report while the warm one runs.
    run: Option<(S, bool)>,
    cold: Option<S::Report>,
}

impl<S: Study> BudgetSweep<S> {
    /// Prepares the sweep; every budget is checked first.
    ///
    /// # Errors
    /// The first budget the constraints cannot meet, named `constraints.torque_budget`.
    pub fn new(
        start: &S::Design,
        constraints: &S::Constraints,
        options: &S::Options,
        budgets: &[f64],
    ) -> Result<Self, DesignError> {
        for &b in budgets {
            S::check(start, &S::with_budget(constraints, b), options)?;
        }
        Ok(Self {
            start: start.clone(),
            constraints: constraints.clone(),
            options: options.clone(),
            budgets: budgets.to_vec(),
            points: Vec::new(),
            run: None,
            cold: None,
        })
    }

    /// One step (or the setting up of a run). Returns `Ok(true)` while there is more.
    ///
    /// # Errors
    /// As the study's own.
    pub fn step(&mut self) -> Result<bool, DesignError> {
        let k = self.points.len();
        if k >= self.budgets.len() {
            return Ok(false);
        }
        let c = S::with_budget(&self.constraints, self.budgets[k]);
        let Some((run, _)) = self.run.as_mut() else {
            self.run = Some((S::prepare(&self.start, &c, &self.options)?, false));
            return Ok(true);
        };
        if run.advance()? {
            return Ok(true);
        }
        let Some((run, warm)) = self.run.take() else {
            return Ok(true);
        };
        let report = run.conclude()?;
        if warm {
            let best = match self.cold.take() {
                Some(cold) => S::better(cold, report),
                None => report,
            };
            self.points.push(best);
        } else {
            let previous = self
                .points
                .last()
                .and_then(|r| S::warm(r, &self.start, &c, &self.options));
            match previous {
                Some((from, near)) => {
                    self.cold = Some(report);
                    self.run = Some((S::prepare(&from, &c, &near)?, true));
                }
                None => self.points.push(report),
            }
        }
        Ok(self.points.len() < self.budgets.len())
    }

    /// The budgets.
    #[must_use]
    pub fn budgets(&self) -> &[f64] {
        &self.budgets
    }

    /// The finished points, one per budget so far.
    #[must_use]
    pub fn points(&self) -> &[S::Report] {
        &self.points
    }

    /// The finished points.
    #[must_use]
    pub fn into_points(self) -> Vec<S::Report> {
        self.points
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::planar::preset;

    fn quick() -> OptimizeOptions {
        OptimizeOptions {
            resolution: 16,
            coarse_resolution: 8,
            report_resolution: 32,
            restarts: 0,
            max_iterations: 60,
            min_step: 1e-2,
            ..OptimizeOptions::default()
        }
    }

    #[test]
    fn result_is_feasible_better_and_deterministic() {
        let start = preset("khatib-burdick-1986-initial").unwrap();
        let c = Constraints {
            torque_budget: Some(742.0),
            ..Constraints::default()
        };
        let a = optimize(&start, &c, &quick()).unwrap();
        let b = optimize(&start, &c, &quick()).unwrap();
        assert_eq!(a.design, b.design, "same seed, same result");
        assert!(a.after.objective <= a.before.objective);
        assert!(a.constraint_violation <= 1e-9, "{}", a.constraint_violation);
        assert!(a.design.sum_peak_torque() <= 742.0 + 1e-6);
        let total: f64 = a.design.links.iter().map(|l| l.length).sum();
        assert!((total - 1.0).abs() < 1e-12);
        // One history entry per poll and the start; one report per start, each feasible.
        assert_eq!(a.history.len(), a.iterations + 1);
        assert_eq!(a.starts.len(), quick().restarts + 1);
        assert!(a
            .starts
            .iter()
            .all(|s| s.best.is_finite() && s.iterations > 0));
        assert_eq!(
            a.starts.iter().map(|s| s.iterations).sum::<usize>(),
            a.iterations
        );
    }

    #[test]
    fn the_report_uses_one_sampling_whatever_the_objective() {
        // A usability finding: global_cost_before was 0.936 or 0.214 for the same design depending on
        // the objective (joint grid for one, Cartesian for the other).
        let start = preset("khatib-burdick-1986-initial").unwrap();
        let arm = Arm::try_new(&start).unwrap();
        let want = summary(&arm, Space::Cartesian, [32, 32]).unwrap();
        for objective in [Objective::PaperCost, Objective::default_iso_accel()] {
            let opts = OptimizeOptions {
                objective,
                max_iterations: 2,
                ..quick()
            };
            let r = optimize(&start, &Constraints::default(), &opts).unwrap();
            assert_eq!(r.space, Space::Cartesian);
            assert_eq!(r.resolution, 32);
            assert_eq!(r.before.summary, want, "{}", objective.name());
        }
    }

    #[test]
    fn paper_cost_objective_runs_and_does_not_worsen() {
        let start = preset("khatib-burdick-1986-initial").unwrap();
        let opts = OptimizeOptions {
            objective: Objective::PaperCost,
            ..quick()
        };
        let r = optimize(&start, &Constraints::default(), &opts).unwrap();
        assert!(r.after.objective <= r.before.objective);
    }

    #[test]
    fn projection_meets_the_budget() {
        let start = preset("khatib-burdick-1986-initial").unwrap();
        let c = Constraints {
            torque_budget: Some(300.0),
            ..Constraints::default()
        };
        let p = Problem::new(&start, &c, &quick()).unwrap();
        let d = p.decode(&p.encode(&start)).unwrap();
        assert!(
            (d.sum_peak_torque() - 300.0).abs() < 1e-6,
            "{}",
            d.sum_peak_torque()
        );
    }

    #[test]
    fn an_infeasible_start_is_never_kept_however_well_it_scores() {
        // A reliability finding: with a budget of 300 N·m the start (Σ 700 N·m) scored better than every
        // feasible design and was written back with constraint_violation 1.33.
        let start = preset("khatib-burdick-1986-initial").unwrap();
        for c in [
            Constraints {
                torque_budget: Some(300.0),
                ..Constraints::default()
            },
            Constraints {
                torque_budget: Some(40.0),
                ..Constraints::default()
            },
            Constraints {
                torque_bounds: [100.0, 100.0],
                ..Constraints::default()
            },
            Constraints {
                length_bounds: [0.5, 0.5],
                ..Constraints::default()
            },
        ] {
            let r = optimize(&start, &c, &quick()).unwrap();
            assert!(
                r.constraint_violation <= FEASIBLE,
                "{c:?}: {}",
                r.constraint_violation
            );
            assert!(c.violation(&r.design) <= FEASIBLE);
            assert_ne!(r.design, start);
            if let Some(b) = c.torque_budget {
                assert!(r.design.sum_peak_torque() <= b * (1.0 + 1e-9));
            }
        }
    }

    #[test]
    fn infeasible_constraints_are_refused_before_any_work_naming_the_constraint() {
        let start = preset("khatib-burdick-1986-initial").unwrap();
        let fixed_over_budget = Constraints {
            torque_budget: Some(300.0),
            free_torques: false,
            ..Constraints::default()
        };
        let e = Optimizer::new(&start, &fixed_over_budget, &quick()).unwrap_err();
        assert_eq!(e.field(), "constraints.torque_budget", "{e}");
        assert!(e.to_string().contains("700"), "{e}");
        let below_bounds = Constraints {
            torque_budget: Some(30.0),
            ..Constraints::default()
        };
        let e = Optimizer::new(&start, &below_bounds, &quick()).unwrap_err();
        assert_eq!(e.field(), "constraints.torque_budget", "{e}");
        let fixed_out_of_bounds = Constraints {
            torque_bounds: [20.0, 300.0],
            free_torques: false,
            ..Constraints::default()
        };
        let e = Optimizer::new(&start, &fixed_out_of_bounds, &quick()).unwrap_err();
        assert_eq!(e.field(), "constraints.torque_bounds", "{e}");
        let beyond_the_model = Constraints {
            torque_bounds: [20.0, 1e9],
            ..Constraints::default()
        };
        let e = Optimizer::new(&start, &beyond_the_model, &quick()).unwrap_err();
        assert_eq!(e.field(), "constraints.torque_bounds", "{e}");
    }

    #[test]
    fn bad_inputs_are_errors_not_loops() {
        let start = preset("khatib-burdick-1986-initial").unwrap();
        let c = Constraints {
            length_sum: 5.0,
            ..Constraints::default()
        };
        assert!(matches!(
            optimize(&start, &c, &quick()),
            Err(DesignError::Infeasible { .. })
        ));
        let mut nan = start.clone();
        nan.links[0].mass = f64::NAN;
        assert!(matches!(
            optimize(&nan, &Constraints::default(), &quick()),
            Err(DesignError::NotFinite { .. })
        ));
    }

    #[test]
    fn free_masses_and_inertias_stay_within_their_bounds_and_never_lose() {
        let start = preset("khatib-burdick-1986-initial").unwrap();
        let fixed = Constraints {
            torque_budget: Some(742.0),
            ..Constraints::default()
        };
        let free = Constraints {
            free_masses: true,
            free_inertias: true,
            mass_factor_max: 1.5,
            ..fixed.clone()
        };
        let a = optimize(&start, &fixed, &quick()).unwrap();
        let b = optimize(&start, &free, &quick()).unwrap();
        assert_eq!(
            b,
            optimize(&start, &free, &quick()).unwrap(),
            "deterministic"
        );
        for l in &b.design.links {
            let m = free.mass_bound(l.length, l.actuator.peak_torque);
            let i = free.inertia_bound(l.length, l.com[0], l.actuator.peak_torque);
            assert!(l.mass >= m * (1.0 - 1e-12) && l.mass <= 1.5 * m * (1.0 + 1e-12));
            assert!(l.inertia >= i * (1.0 - 1e-12) && l.inertia <= 1.5 * i * (1.0 + 1e-12));
        }
        assert!(free.violation(&b.design) <= FEASIBLE);
        assert!(b.after.objective <= b.before.objective);
        // What the study finds: extra mass and inertia only load the actuators, so the free
        // run ends with every link at its structural bound, where the fixed one is.
        assert_eq!(b.after.objective, a.after.objective);
        assert_eq!(b.design, a.design);
        let bad = Constraints {
            mass_factor_max: 0.5,
            ..free
        };
        let e = Optimizer::new(&start, &bad, &quick()).unwrap_err();
        assert_eq!(e.field(), "constraints.mass_factor_max");
    }

    #[test]
    fn the_sweep_gives_one_feasible_design_per_budget_better_with_more_torque() {
        let start = preset("khatib-burdick-1986-initial").unwrap();
        let b = budgets(500.0, 1100.0, 3).unwrap();
        assert_eq!(b, vec![500.0, 800.0, 1100.0]);
        let points = sweep_budgets(&start, &Constraints::default(), &quick(), &b).unwrap();
        assert_eq!(points.len(), 3);
        for (r, budget) in points.iter().zip(&b) {
            assert!(r.design.sum_peak_torque() <= budget * (1.0 + 1e-9));
        }
        // More torque, more acceleration (iso-accel: the objective is −(ā0 + āv)).
        assert!(points
            .windows(2)
            .all(|w| w[1].after.objective < w[0].after.objective));
        // Eq. 27's cost never rises with the budget either.
        let opts = OptimizeOptions {
            objective: Objective::PaperCost,
            ..quick()
        };
        let b = budgets(900.0, 1200.0, 4).unwrap();
        let points = sweep_budgets(&start, &Constraints::default(), &opts, &b).unwrap();
        assert!(points
            .windows(2)
            .all(|w| w[1].after.objective <= w[0].after.objective));
        assert!(budgets(500.0, 400.0, 3).is_err());
        assert!(budgets(500.0, 900.0, 0).is_err());
        let e = sweep_budgets(&start, &Constraints::default(), &quick(), &[10.0]).unwrap_err();
        assert_eq!(e.field(), "constraints.torque_budget");
    }
}
