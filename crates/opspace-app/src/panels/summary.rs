//! The workspace summary of every arm: ā0, āv, the global cost, Σ peak torque and the share
//! of the cost the κ clamp makes, of the design shown and of its pinned reference, with the
//! change in per cent, refined over frames within a budget.
//!
//! What is averaged depends on the arm, as the paper and the core define it: a planar
//! two-link arm's averages are the paper's, over the tool's Cartesian workspace (at once
//! the joint-grid quadrature of the same integral, about 10× cheaper, averages within
//! 0.2 %, then, once the design holds still, the 128² Cartesian grid of both elbows, a few
//! rows per frame); every other arm's are over its whole joint box by randomised
//! quasi-Monte Carlo, with their standard errors and the first samples kept for the 3-D
//! view's point cloud.

use glam::DVec3;
use opspace::analysis::figure::Sample;
use opspace::analysis::kernel::chain_figures_in;
use opspace::dynamics::chain::Kinematics;
use opspace::dynamics::chain::ProductTables;
use opspace::model::SerialChain;
use opspace::workspace::cartesian_summary_by_joint_quadrature;
use opspace::workspace::chain::{BoxSampler, BoxSummary};
use opspace::{Arm, CartesianSummary, DesignError, Figure, Summary};
use web_time::Instant;

use crate::draw::{fmt, pct};

/// Time a frame may spend refining (ms), the reference's included.
pub const REFINE_BUDGET_MS: f64 = 2.0;
/// The joint-box summary stops refining at this many configurations.
pub const TARGET_SAMPLES: usize = 1 << 16;
/// Samples kept for the point cloud.
pub const CLOUD_POINTS: usize = 2048;
/// The seed of the joint box's rotations (the CLI's default, so the figures match
/// `opspace map --summary --samples N`).
pub const SEED: u64 = 1;
/// The two-link Cartesian grid (cells per axis): the README's reproduction sampling at a
/// lower resolution.
const SUMMARY_GRID: [usize; 2] = [128, 128];

/// One sample of the cloud: the tool's position (m) and the figures there.
pub type CloudPoint = (DVec3, Sample);

/// What the panel summarises: a design's chain and, for a planar arm, the arm (whose
/// two-link averages are the paper's Cartesian ones).
#[derive(Clone, Copy)]
pub struct Subject<'a> {
    /// Changes whenever the design does (the arm's and the design's revisions).
    pub key: (u64, u64),
    /// The chain (every arm's; a planar one's in the plane).
    pub chain: &'a SerialChain,
    /// The planar arm, for a planar design.
    pub planar: Option<&'a Arm>,
    /// Σ Γ̄0 (N·m).
    pub sum_peak_torque: f64,
}

/// The pinned reference as the panel compares with it.
#[derive(Clone, Copy)]
pub struct Reference<'a> {
    /// The reference's design.
    pub subject: Subject<'a>,
    /// Its name.
    pub name: &'a str,
    /// It is the design shown (its summary takes over the shown one's so far).
    pub same_design: bool,
}

/// A pin or an unpin the user asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PinRequest {
    /// Pin the design shown.
    Pin,
    /// Unpin.
    Unpin,
}

/// A summary as far as it is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shown {
    /// A planar two-link arm's Cartesian averages.
    Cartesian(Summary),
    /// The joint box's averages, with their standard errors.
    Box(BoxSummary),
}

impl Shown {
    /// The averages, whichever way computed.
    #[must_use]
    pub fn summary(&self) -> Summary {
        match self {
            Self::Cartesian(s) => *s,
            Self::Box(b) => Summary {
                mean_iso_accel_zero: b.mean_iso_accel_zero,
                mean_iso_accel_max_speed: b.mean_iso_accel_max_speed,
                global_cost: b.global_cost,
                clamped_share: b.clamped_share,
                clamped_cost_share: b.clamped_cost_share,
                samples: b.samples,
            },
        }
    }

    /// The standard errors of ā0, āv and the global cost, where sampled.
    #[must_use]
    pub fn standard_error(&self) -> Option<[f64; 3]> {
        match self {
            Self::Cartesian(_) => None,
            Self::Box(b) => Some(b.standard_error),
        }
    }
}

/// The two-link Cartesian summary: the quadrature at once, the grid a few rows at a time.
#[derive(Debug)]
struct Cartesian {
    value: Summary,
    /// The value is the grid's (not the quadrature's).
    exact: bool,
    refining: Option<CartesianSummary>,
}

/// The work of one design's summary.
#[derive(Debug)]
enum Job {
    Cartesian(Box<Cartesian>),
    Box(Box<BoxSampler>),
}

/// One design's summary, refined over frames.
#[derive(Debug)]
struct Refining {
    key: (u64, u64),
    job: Job,
    cloud: Vec<CloudPoint>,
    error: Option<DesignError>,
}

impl Refining {
    fn new(subject: Subject<'_>) -> Self {
        let two_link = subject.planar.filter(|arm| arm.is_two_link());
        let (job, error) =
            match two_link.map(|arm| cartesian_summary_by_joint_quadrature(arm, [96, 96])) {
                Some(Ok(value)) => (
                    Job::Cartesian(Box::new(Cartesian {
                        value,
                        exact: false,
                        refining: None,
                    })),
                    None,
                ),
                // The design's own error: said, and nothing sampled.
                Some(Err(e)) => (
                    Job::Box(Box::new(BoxSampler::new(
                        subject.chain.workspace().joint_ranges(),
                        SEED,
                    ))),
                    Some(e),
                ),
                None => (
                    Job::Box(Box::new(BoxSampler::new(
                        subject.chain.workspace().joint_ranges(),
                        SEED,
                    ))),
                    None,
                ),
            };
        Self {
            key: subject.key,
            job,
            cloud: Vec::new(),
            error,
        }
    }

    fn value(&self) -> Option<Shown> {
        match &self.job {
            Job::Cartesian(c) => Some(Shown::Cartesian(c.value)),
            Job::Box(s) => s.summary().map(Shown::Box),
        }
    }

    /// Refines while `within` says so (at least one round); `live` holds a two-link grid
    /// back (the design will change again). Returns whether more remains.
    fn advance(
        &mut self,
        subject: Subject<'_>,
        live: bool,
        keep_cloud: bool,
        within: &dyn Fn() -> bool,
    ) -> bool {
        if self.error.is_some() {
            return false;
        }
        match &mut self.job {
            Job::Cartesian(c) => {
                if !live && !c.exact && c.refining.is_none() {
                    if let Some(arm) = subject.planar {
                        c.refining = CartesianSummary::new(arm, SUMMARY_GRID)
                            .map_err(|e| log::warn!("summary: no Cartesian refinement: {e}"))
                            .ok();
                    }
                }
                let Some(job) = c.refining.as_mut() else {
                    return false;
                };
                loop {
                    match job.advance(4) {
                        Ok(true) => {
                            if let Some(v) = job.summary() {
                                c.value = v;
                                c.exact = true;
                            }
                            c.refining = None;
                            return false;
                        }
                        // The quadrature's figures stay; the grid failed where it did not.
                        Err(e) => {
                            log::warn!(
                                "summary: Cartesian refinement failed, quadrature kept: {e}"
                            );
                            c.refining = None;
                            return false;
                        }
                        Ok(false) if !within() => return true,
                        Ok(false) => {}
                    }
                }
            }
            Job::Box(sampler) => {
                if sampler.count() >= TARGET_SAMPLES {
                    return false;
                }
                let chain = subject.chain;
                let cloud = &mut self.cloud;
                let mut tables = ProductTables::default();
                let result = sampler.step(within, |q| {
                    let s = chain_figures_in(chain, q, &mut tables)?;
                    if keep_cloud && cloud.len() < CLOUD_POINTS {
                        cloud.push((Kinematics::of(chain, q).tool_in_base, s));
                    }
                    Ok::<_, DesignError>(s)
                });
                if let Err(e) = result {
                    self.error = Some(e);
                    return false;
                }
                sampler.count() < TARGET_SAMPLES
            }
        }
    }

    /// More remains to refine.
    fn is_refining(&self) -> bool {
        match &self.job {
            Job::Cartesian(c) => c.refining.is_some(),
            Job::Box(s) => self.error.is_none() && s.count() < TARGET_SAMPLES,
        }
    }

    /// How the figures were computed: one line, always there, so that nothing below it
    /// moves when the refinement completes.
    fn note(&self) -> String {
        match &self.job {
            Job::Cartesian(c) => match (&c.refining, c.exact) {
                (Some(job), _) => format!(
                    "joint-grid quadrature; {}² Cartesian grid {:.0} % done",
                    SUMMARY_GRID[0],
                    100.0 * job.progress()
                ),
                (None, false) => "joint-grid quadrature (a slider is held)".to_owned(),
                (None, true) => format!("{}² Cartesian grid, both elbows", SUMMARY_GRID[0]),
            },
            Job::Box(s) => format!(
                "{} configurations of the joint box (quasi-random, 8 replicates; ± one standard \
                 error){}",
                s.count(),
                if s.count() >= TARGET_SAMPLES {
                    ""
                } else {
                    ", refining"
                }
            ),
        }
    }
}

/// The summary panel: the shown design's summary and the reference's, and the cloud.
#[derive(Debug)]
pub struct SummaryPanel {
    own: Option<Refining>,
    reference: Option<Refining>,
    /// Draw the cloud in the 3-D view.
    pub show_cloud: bool,
    /// The figure the cloud is coloured by.
    pub cloud_figure: Figure,
    /// Where the Pin (or Unpin) button is (points), for the browser test.
    pub pin_button: Option<egui::Pos2>,
}

impl Default for SummaryPanel {
    fn default() -> Self {
        Self {
            own: None,
            reference: None,
            show_cloud: false,
            cloud_figure: Figure::IsoAccelZero,
            pin_button: None,
        }
    }
}

impl SummaryPanel {
    /// Brings the summaries up to date with `own` and `reference` (started again when
    /// their keys change), then refines them for about `budget_ms` (at least one round),
    /// the shown design's first. `live` (a slider held, an optimizer showing a new iterate
    /// each frame) holds a two-link grid back: the next frame's design replaces it. Returns
    /// whether refinement remains (the caller asks for another frame).
    pub fn refresh(
        &mut self,
        own: Subject<'_>,
        reference: Option<Reference<'_>>,
        live: bool,
        budget_ms: f64,
    ) -> bool {
        if self.own.as_ref().is_none_or(|r| r.key != own.key) {
            self.own = Some(Refining::new(own));
        }
        match reference {
            None => self.reference = None,
            Some(r)
                if self
                    .reference
                    .as_ref()
                    .is_none_or(|x| x.key != r.subject.key) =>
            {
                // A pin of the design shown takes over its summary so far.
                let taken = match (&self.own, r.same_design) {
                    (Some(o), true) => match &o.job {
                        Job::Box(s) => Some(Refining {
                            key: r.subject.key,
                            job: Job::Box(s.clone()),
                            cloud: Vec::new(),
                            error: o.error.clone(),
                        }),
                        Job::Cartesian(_) => None,
                    },
                    _ => None,
                };
                self.reference = Some(taken.unwrap_or_else(|| Refining::new(r.subject)));
            }
            Some(_) => {}
        }
        let start = Instant::now();
        let within = || start.elapsed().as_secs_f64() * 1000.0 < budget_ms;
        let keep_cloud = own.planar.is_none();
        let Some(o) = self.own.as_mut() else {
            return false;
        };
        let mut more = o.advance(own, live, keep_cloud, &within);
        if let (Some(r), Some(reference)) = (self.reference.as_mut(), reference) {
            if !more || within() {
                more |= r.advance(reference.subject, live, false, &within);
            } else {
                more = true;
            }
        }
        more
    }

    /// The shown design's summary so far.
    #[must_use]
    pub fn value(&self) -> Option<Shown> {
        self.own.as_ref().and_then(Refining::value)
    }

    /// The pinned reference's summary so far.
    #[must_use]
    pub fn reference(&self) -> Option<Shown> {
        self.reference.as_ref().and_then(Refining::value)
    }

    /// The cloud's samples, if it is shown.
    #[must_use]
    pub fn cloud(&self) -> Option<(&[CloudPoint], Figure)> {
        let cloud = self.own.as_ref().map_or(&[][..], |r| r.cloud.as_slice());
        self.show_cloud.then_some((cloud, self.cloud_figure))
    }

    /// Draws the summaries as last refreshed, with the reference's and the change; returns
    /// a pin or an unpin.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        own: Subject<'_>,
        reference: Option<Reference<'_>>,
        units: &str,
    ) -> Option<PinRequest> {
        let mut request = None;
        for e in [&self.own, &self.reference]
            .into_iter()
            .flatten()
            .filter_map(|r| r.error.as_ref())
        {
            ui.colored_label(crate::draw::palette::ERROR, e.to_string());
        }
        let Some(shown) = self.value() else {
            ui.label("sampling the joint box…");
            return request;
        };
        let mine = shown.summary();
        let theirs = reference.and(self.reference()).map(|r| r.summary());
        let se = shown.standard_error();
        // The reference's columns are there from the pin on (its figures once sampled), so
        // that the panel keeps its width while they come.
        let compared = reference.is_some();
        egui::Grid::new("summary").striped(true).show(ui, |ui| {
            ui.label("");
            ui.label("this design");
            if compared {
                ui.label("reference (change)");
            }
            ui.end_row();
            // The reference and the change in one column: the panel stays narrow enough
            // to show both beside the view.
            // `digits` writes the reference as the design's own figure is written.
            let row = |ui: &mut egui::Ui,
                       k: &str,
                       v: String,
                       own: f64,
                       r: Option<f64>,
                       digits: fn(f64) -> String| {
                ui.label(k);
                ui.label(v);
                match r {
                    Some(r) => {
                        ui.label(format!("{} ({})", digits(r), pct(own, r)));
                    }
                    None if compared => {
                        ui.label("…");
                    }
                    None => {}
                }
                ui.end_row();
            };
            let with_error = |v: f64, e: Option<f64>| match e {
                Some(e) => format!("{} ± {}", fmt(v), fmt(e)),
                None => fmt(v),
            };
            let a0 = mine.mean_iso_accel_zero;
            let av = mine.mean_iso_accel_max_speed;
            row(
                ui,
                &format!("ā0 ({units})"),
                with_error(a0, se.map(|e| e[0])),
                a0,
                theirs.map(|r| r.mean_iso_accel_zero),
                fmt,
            );
            row(
                ui,
                &format!("āv ({units})"),
                with_error(av, se.map(|e| e[1])),
                av,
                theirs.map(|r| r.mean_iso_accel_max_speed),
                fmt,
            );
            let cost = mine.global_cost.unwrap_or(f64::NAN);
            let cost_text = match (mine.global_cost, se) {
                (None, _) => "no weight anywhere".to_owned(),
                (Some(c), Some(e)) => format!("{c:.4} ± {:.4}", e[2]),
                (Some(c), None) => format!("{c:.4}"),
            };
            row(
                ui,
                "global cost (s²/m)",
                cost_text,
                cost,
                theirs.and_then(|r| r.global_cost),
                |c| format!("{c:.4}"),
            );
            row(
                ui,
                "Σ peak torque (N·m)",
                fmt(own.sum_peak_torque),
                own.sum_peak_torque,
                reference.map(|r| r.subject.sum_peak_torque),
                fmt,
            );
            // Where a joint saturates at speed, eq. 28's κ is the clamp's: how much of the
            // weighted workspace that is, and how much of the global cost it makes.
            // Without weight anywhere there is no share to give, as there is no cost.
            let percent = |v: Option<f64>| v.map_or(f64::NAN, |v| 100.0 * v);
            let share_text = |v: Option<f64>| {
                v.map_or_else(|| "no weight anywhere".to_owned(), |v| fmt(100.0 * v))
            };
            let area = percent(mine.clamped_share);
            row(
                ui,
                "κ clamped, of the workspace (%)",
                share_text(mine.clamped_share),
                area,
                theirs.map(|r| percent(r.clamped_share)),
                fmt,
            );
            let share = percent(mine.clamped_cost_share);
            row(
                ui,
                "κ clamped, of the cost (%)",
                share_text(mine.clamped_cost_share),
                share,
                theirs.map(|r| percent(r.clamped_cost_share)),
                fmt,
            );
        });
        // The note of the summary still refining (the reference's once the design's is
        // done): one line, always there.
        let note = match (&self.own, &self.reference) {
            (Some(o), Some(r)) if !o.is_refining() && r.is_refining() => {
                format!("the reference: {}", r.note())
            }
            (Some(o), _) => o.note(),
            _ => String::new(),
        };
        ui.label(egui::RichText::new(note).small().weak());
        let pin_button = &mut self.pin_button;
        ui.horizontal_wrapped(|ui| match reference {
            Some(r) => {
                ui.label(format!("reference: {}", r.name));
                let unpin = ui.button("Unpin");
                *pin_button = Some(unpin.rect.center());
                if unpin.clicked() {
                    request = Some(PinRequest::Unpin);
                }
                if ui.button("Pin this design instead").clicked() {
                    request = Some(PinRequest::Pin);
                }
            }
            None => {
                let pin = ui.button("Pin as reference");
                *pin_button = Some(pin.rect.center());
                if pin.clicked() {
                    request = Some(PinRequest::Pin);
                }
            }
        });
        if own.planar.is_none() {
            ui.horizontal(|ui| {
                ui.checkbox(&mut self.show_cloud, "samples in the view, coloured by");
                egui::ComboBox::from_id_salt("cloud figure")
                    .selected_text(self.cloud_figure.label())
                    .show_ui(ui, |ui| {
                        for f in Figure::ALL {
                            ui.selectable_value(&mut self.cloud_figure, f, f.label());
                        }
                    });
            });
        }
        request
    }
}
