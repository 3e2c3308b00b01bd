//! The workspace summary of a spatial arm: ā0, āv and the global cost over the whole joint
//! box by randomised quasi-Monte Carlo, with the sample count and standard error, refined
//! over frames within a budget; the first samples' tool positions and figures for the 3-D
//! view's point cloud; a pinned reference to compare with.

use glam::DVec3;
use opspace::figure::Sample;
use opspace::spatial::dynamics::Kinematics;
use opspace::spatial::figures::chain_figures;
use opspace::spatial::workspace::{BoxSampler, BoxSummary};
use opspace::Figure;
use web_time::Instant;

use crate::chain_session::{ChainEdit, ChainSession};

/// Time a frame may spend refining (ms).
pub const REFINE_BUDGET_MS: f64 = 2.0;
/// The summary stops refining at this many configurations.
pub const TARGET_SAMPLES: usize = 1 << 16;
/// Samples kept for the point cloud.
pub const CLOUD_POINTS: usize = 2048;
/// The seed of the summary's rotations (the CLI's default, so the figures match
/// `opspace map --summary --samples N`).
pub const SEED: u64 = 1;

/// One sample of the cloud: the tool's position (m) and the figures there.
pub type CloudPoint = (DVec3, Sample);

/// The summary panel of a spatial arm.
#[derive(Debug)]
pub struct ChainSummaryPanel {
    /// (robot, design revision) the sampler is for.
    key: Option<(u64, u64)>,
    sampler: Option<BoxSampler>,
    cloud: Vec<CloudPoint>,
    error: Option<String>,
    /// The pinned design's sampler (the session's reference revision it is for).
    reference: Option<(u64, BoxSampler)>,
    /// Draw the cloud in the 3-D view.
    pub show_cloud: bool,
    /// The figure the cloud is coloured by.
    pub cloud_figure: Figure,
    /// Where the Pin (or Unpin) button is (points), for the browser test.
    pub pin_button: Option<egui::Pos2>,
}

impl Default for ChainSummaryPanel {
    fn default() -> Self {
        Self {
            key: None,
            sampler: None,
            cloud: Vec::new(),
            error: None,
            reference: None,
            show_cloud: true,
            cloud_figure: Figure::IsoAccelZero,
            pin_button: None,
        }
    }
}

impl ChainSummaryPanel {
    /// Refines the summary of `session`'s design (robot `robot`) for about `budget_ms`
    /// (at least one round), then its pinned reference's; returns whether refinement
    /// remains.
    pub fn refresh(&mut self, robot: u64, session: &ChainSession, budget_ms: f64) -> bool {
        let key = (robot, session.revision());
        if self.key != Some(key) {
            self.key = Some(key);
            self.sampler = Some(BoxSampler::new(session.chain().joint_ranges(), SEED));
            self.cloud.clear();
            self.error = None;
        }
        self.follow_reference(session);
        let Some(sampler) = self.sampler.as_mut() else {
            return false;
        };
        if self.error.is_some() {
            return false;
        }
        let start = Instant::now();
        let within = || start.elapsed().as_secs_f64() * 1000.0 < budget_ms;
        if sampler.count() < TARGET_SAMPLES {
            let chain = session.chain();
            let cloud = &mut self.cloud;
            let result = sampler.step(within, |q| {
                let s = chain_figures(chain, q)?;
                if cloud.len() < CLOUD_POINTS {
                    cloud.push((Kinematics::of(chain, q).tool_in_base, s));
                }
                Ok(s)
            });
            if let Err(e) = result {
                self.error = Some(e.to_string());
                return false;
            }
            return true;
        }
        // The design shown is done: the reference's turn.
        let (Some(pinned), Some((_, sampler))) = (session.reference(), self.reference.as_mut())
        else {
            return false;
        };
        if sampler.count() >= TARGET_SAMPLES {
            return false;
        }
        let chain = pinned.placed().chain();
        if let Err(e) = sampler.step(within, |q| chain_figures(chain, q)) {
            self.error = Some(format!("the reference: {e}"));
            return false;
        }
        sampler.count() < TARGET_SAMPLES
    }

    /// A new pin gets a sampler of its own; one of the design shown takes over its
    /// samples so far.
    fn follow_reference(&mut self, session: &ChainSession) {
        let pin = session.reference_revision();
        if self.reference.as_ref().map(|(k, _)| *k) == Some(pin) {
            return;
        }
        self.reference = session.reference().map(|r| {
            let sampler = match &self.sampler {
                Some(s) if r.design() == session.chain_design() => s.clone(),
                _ => BoxSampler::new(r.placed().chain().joint_ranges(), SEED),
            };
            (pin, sampler)
        });
    }

    /// The summary so far.
    #[must_use]
    pub fn value(&self) -> Option<BoxSummary> {
        self.sampler.as_ref().and_then(BoxSampler::summary)
    }

    /// The cloud's samples, if it is shown.
    #[must_use]
    pub fn cloud(&self) -> Option<(&[CloudPoint], Figure)> {
        self.show_cloud
            .then_some((self.cloud.as_slice(), self.cloud_figure))
    }

    /// The pinned reference's summary so far.
    #[must_use]
    pub fn reference(&self) -> Option<BoxSummary> {
        self.reference.as_ref().and_then(|(_, s)| s.summary())
    }

    /// Draws the panel; returns a pin or an unpin the user asked for.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &ChainSession) -> Option<ChainEdit> {
        let mut edit = None;
        if let Some(e) = &self.error {
            ui.colored_label(crate::panels::design::ERROR_COLOUR, e);
        }
        let Some(s) = self.value() else {
            ui.label("sampling the joint box…");
            return edit;
        };
        let reference = session.reference().and(self.reference());
        let reference = reference.as_ref();
        let change = |own: f64, other: Option<f64>| match other {
            Some(o) if o != 0.0 => format!("{:+.1} %", 100.0 * (own - o) / o.abs()),
            _ => String::new(),
        };
        egui::Grid::new("chain summary")
            .num_columns(3)
            .show(ui, |ui| {
                let units = if session.chain().task_dim() > 3 {
                    "weighted m/s²"
                } else {
                    "m/s²"
                };
                let rows = [
                    (
                        format!("ā0 ({units})"),
                        s.mean_iso_accel_zero,
                        s.standard_error[0],
                        reference.map(|r| r.mean_iso_accel_zero),
                    ),
                    (
                        format!("āv ({units})"),
                        s.mean_iso_accel_max_speed,
                        s.standard_error[1],
                        reference.map(|r| r.mean_iso_accel_max_speed),
                    ),
                ];
                for (name, v, e, r) in rows {
                    ui.label(name);
                    ui.label(format!("{v:.2} ± {e:.2}"));
                    ui.label(change(v, r));
                    ui.end_row();
                }
                ui.label("global cost (s²/m)");
                match s.global_cost {
                    Some(c) => ui.label(format!("{c:.4} ± {:.4}", s.standard_error[2])),
                    None => ui.label("no weight anywhere"),
                };
                ui.label(
                    match (s.global_cost, reference.and_then(|r| r.global_cost)) {
                        (Some(c), Some(r)) => change(c, Some(r)),
                        _ => String::new(),
                    },
                );
                ui.end_row();
            });
        if let (Some(area), Some(cost)) = (s.clamped_share, s.clamped_cost_share) {
            ui.label(format!(
                "κ clamped (a joint saturated at speed): {:.1} % of the weighted box, {:.0} % of \
                 the global cost",
                100.0 * area,
                100.0 * cost
            ));
        }
        let done = s.samples >= TARGET_SAMPLES;
        ui.label(format!(
            "{} configurations of the joint box (quasi-random, 8 replicates; ± one standard \
             error){}",
            s.samples,
            if done { "" } else { ", refining" }
        ));
        let pin_button = &mut self.pin_button;
        ui.horizontal_wrapped(|ui| match session.reference() {
            Some(r) => {
                let samples = reference.map_or(0, |r| r.samples);
                ui.label(format!(
                    "reference: {} ({samples} configurations)",
                    r.design().name
                ));
                let unpin = ui.button("Unpin");
                *pin_button = Some(unpin.rect.center());
                if unpin.clicked() {
                    edit = Some(ChainEdit::Pin(None));
                }
            }
            None => {
                let pin = ui.button("Pin as reference");
                *pin_button = Some(pin.rect.center());
                if pin.clicked() {
                    edit = Some(ChainEdit::Pin(Some(Box::new(
                        session.chain_design().clone(),
                    ))));
                }
            }
        });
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
        edit
    }
}
