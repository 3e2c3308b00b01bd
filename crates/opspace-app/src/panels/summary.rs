//! The workspace summary: ā0, āv, the global cost and Σ peak torque of the design and of
//! the pinned reference, refined progressively within a per-frame budget.

use opspace::workspace::cartesian_summary_by_joint_quadrature;
use opspace::{summary, Arm, CartesianSummary, Design, DesignError, Space, Summary};
use web_time::Instant;

use crate::draw::{fmt, pct};
use crate::session::{Edit, Session};

/// The explorer's grid for a two-link arm's summary: the README's reproduction sampling
/// (a Cartesian grid, both elbows) at a lower resolution.
const SUMMARY_GRID: [usize; 2] = [128, 128];

/// Time per frame spent refining summaries (s): the rest of the frame stays the UI's.
const REFINE_BUDGET: f64 = 0.0015;

/// A workspace summary as the explorer shows it. Two links: at once the joint-grid
/// quadrature of the Cartesian average (about 10× cheaper; averages within 0.2 %, the
/// global cost within 8 %), then,
/// unless a slider is held, the [`SUMMARY_GRID`] Cartesian summary, a few rows per frame
/// within [`REFINE_BUDGET`], which replaces it when complete (so no frame pays the whole
/// grid, 3.5 ms natively, more in the browser). Other arms: a 24² joint grid for one or two
/// joints, as many quasi-random samples of the whole joint box for more.
struct ShownSummary {
    value: Summary,
    /// The value is the final one (not the quadrature's).
    exact: bool,
    refining: Option<CartesianSummary>,
}

impl ShownSummary {
    fn new(arm: &Arm, refine: bool) -> Result<Self, DesignError> {
        if arm.is_two_link() {
            let mut shown = Self {
                value: cartesian_summary_by_joint_quadrature(arm, [96, 96])?,
                exact: false,
                refining: None,
            };
            if refine {
                shown.refine(arm);
            }
            Ok(shown)
        } else {
            Ok(Self {
                value: summary(arm, Space::Joint, [24, 24])?,
                exact: true,
                refining: None,
            })
        }
    }

    /// Starts the Cartesian refinement, unless done or under way.
    fn refine(&mut self, arm: &Arm) {
        if !self.exact && self.refining.is_none() {
            self.refining = match CartesianSummary::new(arm, SUMMARY_GRID) {
                Ok(job) => Some(job),
                Err(e) => {
                    log::warn!("summary: no Cartesian refinement: {e}");
                    None
                }
            };
        }
    }

    /// Refines until `deadline` (s after `t0`); returns whether more remains.
    fn advance(&mut self, t0: Instant, deadline: f64) -> bool {
        let Some(job) = self.refining.as_mut() else {
            return false;
        };
        loop {
            match job.advance(4) {
                Ok(true) => {
                    if let Some(v) = job.summary() {
                        self.value = v;
                        self.exact = true;
                    }
                    self.refining = None;
                    return false;
                }
                // The quadrature's figures stay; the grid failed where the quadrature did not.
                Err(e) => {
                    log::warn!("summary: Cartesian refinement failed, quadrature kept: {e}");
                    self.refining = None;
                    return false;
                }
                Ok(false) if t0.elapsed().as_secs_f64() >= deadline => return true,
                Ok(false) => {}
            }
        }
    }

    /// How the figures were computed: one line, always there, so that nothing below it
    /// moves when the refinement completes.
    fn note(&self, two_link: bool, many_joints: bool) -> String {
        if many_joints {
            // More than two joints: the whole joint box, quasi-random (`workspace::summary`).
            return format!(
                "{} quasi-random samples of the joint box",
                self.value.samples
            );
        }
        match (&self.refining, self.exact, two_link) {
            (Some(job), _, _) => format!(
                "joint-grid quadrature; {}² Cartesian grid {:.0} % done",
                SUMMARY_GRID[0],
                100.0 * job.progress()
            ),
            (None, false, _) => "joint-grid quadrature (a slider is held)".to_owned(),
            (None, true, true) => format!("{}² Cartesian grid, both elbows", SUMMARY_GRID[0]),
            (None, true, false) => "24² joint grid".to_owned(),
        }
    }
}

/// The summaries on show and what they were computed for.
struct Cached {
    revision: u64,
    own: ShownSummary,
    reference_design: Option<Design>,
    reference: Option<ShownSummary>,
}

/// The summary panel and its cache.
#[derive(Default)]
pub struct SummaryPanel {
    cached: Option<Cached>,
}

/// A reference's summary, `None` (logged) where the core refuses it.
fn reference_summary(reference: Option<&Design>) -> Option<ShownSummary> {
    let result = Arm::try_new(reference?).and_then(|arm| ShownSummary::new(&arm, true));
    match result {
        Ok(s) => Some(s),
        Err(e) => {
            log::warn!("no summary of the reference: {e}");
            None
        }
    }
}

impl SummaryPanel {
    /// The design's figures as last refreshed.
    #[must_use]
    pub fn value(&self) -> Option<Summary> {
        self.cached.as_ref().map(|c| c.own.value)
    }

    /// Brings the summaries up to date with the session: recomputed when the design or
    /// the reference changes, then refined within [`REFINE_BUDGET`] unless `live` (a
    /// slider held, an optimizer showing a new iterate each frame: refining a design the
    /// next frame replaces would only spend the frame). Returns whether refinement
    /// remains (the caller asks for another frame).
    pub fn refresh(&mut self, session: &Session, live: bool) -> bool {
        let reference = session.reference();
        if self
            .cached
            .as_ref()
            .is_none_or(|c| c.revision != session.revision())
        {
            let own = match ShownSummary::new(session.arm(), !live) {
                Ok(own) => own,
                Err(e) => {
                    log::warn!("no summary of the design: {e}");
                    self.cached = None;
                    return false;
                }
            };
            let reference_shown = match self.cached.take() {
                Some(c) if c.reference_design.as_ref() == reference => c.reference,
                _ => reference_summary(reference),
            };
            self.cached = Some(Cached {
                revision: session.revision(),
                own,
                reference_design: reference.cloned(),
                reference: reference_shown,
            });
        }
        let Some(c) = self.cached.as_mut() else {
            return false;
        };
        if c.reference_design.as_ref() != reference {
            c.reference = reference_summary(reference);
            c.reference_design = reference.cloned();
        }
        if !live {
            c.own.refine(session.arm());
        }
        let t0 = Instant::now();
        let own = c.own.advance(t0, REFINE_BUDGET);
        let reference = c
            .reference
            .as_mut()
            .is_some_and(|r| r.advance(t0, REFINE_BUDGET));
        own || reference
    }

    /// Draws the figures as last refreshed, with the reference's and the change; returns
    /// a pin or unpin.
    pub fn ui(&self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        let Some(s) = self.cached.as_ref() else {
            ui.label("no summary for this design");
            return None;
        };
        let (own, reference) = (s.own.value, s.reference.as_ref().map(|r| r.value));
        let arm = session.arm();
        let two_link = arm.is_two_link();
        let note = match &s.reference {
            Some(r) if r.refining.is_some() => r.note(two_link, arm.dof() > 2),
            _ => s.own.note(two_link, arm.dof() > 2),
        };
        let torque = session.design().sum_peak_torque();
        let ref_torque = session.reference().map(Design::sum_peak_torque);
        egui::Grid::new("summary").striped(true).show(ui, |ui| {
            ui.label("");
            ui.label("this design");
            if reference.is_some() {
                ui.label("reference");
                ui.label("change");
            }
            ui.end_row();
            let row = |ui: &mut egui::Ui, k: &str, v: f64, r: Option<f64>| {
                ui.label(k);
                ui.label(fmt(v));
                if let Some(r) = r {
                    ui.label(fmt(r));
                    ui.label(pct(v, r));
                }
                ui.end_row();
            };
            row(
                ui,
                "ā0 (m/s²)",
                own.mean_iso_accel_zero,
                reference.map(|r| r.mean_iso_accel_zero),
            );
            row(
                ui,
                "āv (m/s²)",
                own.mean_iso_accel_max_speed,
                reference.map(|r| r.mean_iso_accel_max_speed),
            );
            row(
                ui,
                "global cost (s²/m)",
                own.global_cost.unwrap_or(f64::NAN),
                reference.and_then(|r| r.global_cost),
            );
            row(
                ui,
                "Σ peak torque (N·m)",
                torque,
                ref_torque.filter(|_| reference.is_some()),
            );
            // Where a joint saturates at speed, eq. 28's κ is the clamp's: how much of the
            // weighted workspace that is, and how much of the global cost it makes.
            let percent = |v: Option<f64>| v.map_or(f64::NAN, |v| 100.0 * v);
            row(
                ui,
                "κ clamped: share of the workspace (%)",
                percent(own.clamped_share),
                reference.map(|r| percent(r.clamped_share)),
            );
            row(
                ui,
                "κ clamped: share of the cost (%)",
                percent(own.clamped_cost_share),
                reference.map(|r| percent(r.clamped_cost_share)),
            );
        });
        ui.label(egui::RichText::new(note).small().weak());
        let mut edit = None;
        ui.horizontal(|ui| {
            if ui.button("Pin as reference").clicked() {
                edit = Some(Edit::Pin(Some(session.design().clone())));
            }
            if session.reference().is_some() && ui.button("Unpin").clicked() {
                edit = Some(Edit::Pin(None));
            }
        });
        edit
    }
}
