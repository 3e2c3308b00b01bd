//! The workspace view: D_a0 and its inscribed circle at a k × k overview of the
//! workspace (Figs. 2, 5, 6).

use egui::Stroke;
use opspace::analysis::chain::analyze_chain;
use opspace::dynamics::kinematics::Elbow;
use opspace::model::planar_chain::chain_of;
use opspace::workspace::overview_configurations;
use opspace::{Arm, Design, DesignError};

use crate::draw::{palette, planar, plot_circle, plot_outline, view_plot, Outline};
use crate::panels::export::{slug, Export, Item};
use crate::session::Session;

/// What the workspace view exports.
pub const EXPORT_ITEMS: [Item; 1] = [Item {
    name: "workspace view",
    map: false,
}];

/// Cells per side of the overview.
const OVERVIEW_CELLS: usize = 7;

/// One polytope of the view: where, its outline (m/s²) and r0 (m/s²).
struct WorkspaceCell {
    tool: [f64; 2],
    polytope: Vec<Vec<f64>>,
    radius: f64,
}

/// What the overview depends on: the design's revision, and the elbow (two links) or
/// the configuration the grid turns about (more links).
#[derive(Debug, Clone, PartialEq)]
enum OverviewKey {
    Elbow(u64, Elbow),
    About(u64, Vec<f64>),
}

/// The workspace view and its caches of analyses (made once per design, not per frame):
/// the design's, and the pinned reference's for the side-by-side mode (Figs. 5 and 6).
#[derive(Default)]
pub struct WorkspaceView {
    cache: Option<(OverviewKey, Vec<WorkspaceCell>)>,
    reference: Option<(Design, OverviewKey, Vec<WorkspaceCell>)>,
    /// The Export menu: the overview as a figure (beside the reference when shown so).
    pub export: Export,
    /// Draw the pinned reference beside the design, on one scale.
    pub side_by_side: bool,
}

/// The overview's cells for `arm` about `q`.
fn overview_cells(arm: &Arm, q: &[f64]) -> Vec<WorkspaceCell> {
    let configs = overview_configurations(arm, OVERVIEW_CELLS, q);
    let mut refused: Option<DesignError> = None;
    // One chain for all the cells: building it is most of a cell's work.
    let chain = match chain_of(arm) {
        Ok(chain) => chain,
        Err(e) => {
            log::warn!("workspace view: no chain for the arm: {e}");
            return Vec::new();
        }
    };
    let cells = configs
        .iter()
        .filter_map(|q| match analyze_chain(&chain, q, &[]) {
            Ok(a) => Some(a),
            Err(e) => {
                refused.get_or_insert(e);
                None
            }
        })
        .map(|a| WorkspaceCell {
            tool: a.placement.tool_in_plane(),
            polytope: planar(a.polytope_zero()),
            radius: a.iso_accel_zero.radius,
        })
        .collect();
    if let Some(e) = refused {
        log::warn!("workspace view: cells left out where the core refused them: {e}");
    }
    cells
}

impl WorkspaceView {
    /// Brings the overview up to date with the session; returns whether it computed.
    pub fn refresh(&mut self, session: &Session) -> bool {
        let Some(arm) = session.arm() else {
            return false;
        };
        let key = if arm.dof() == 2 {
            OverviewKey::Elbow(
                session.revision(),
                opspace::dynamics::kinematics::arm_elbow(arm, session.q()),
            )
        } else {
            OverviewKey::About(session.revision(), session.q().to_vec())
        };
        let mut computed = false;
        if self.cache.as_ref().is_none_or(|(k, _)| *k != key) {
            self.cache = Some((key.clone(), overview_cells(arm, session.q())));
            computed = true;
        }
        // The reference at the same elbow or configuration, when it is to be drawn.
        let wanted = session
            .planar_reference()
            .zip(session.reference_arm())
            .filter(|(_, a)| self.side_by_side && a.dof() == arm.dof());
        match wanted {
            Some((d, reference_arm)) => {
                let stale = self
                    .reference
                    .as_ref()
                    .is_none_or(|(rd, k, _)| rd != d || *k != key);
                if stale {
                    let cells = overview_cells(reference_arm, session.q());
                    self.reference = Some((d.clone(), key, cells));
                    computed = true;
                }
            }
            None => self.reference = None,
        }
        computed
    }

    /// Draws the overview as last refreshed (beside the reference's in side-by-side mode).
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) {
        let (Some(design), Some(arm)) = (session.planar(), session.arm()) else {
            return;
        };
        if session.reference().is_some() {
            ui.checkbox(
                &mut self.side_by_side,
                "side by side with the reference (Figs. 5 and 6)",
            );
        }
        let cells: &[WorkspaceCell] = self.cache.as_ref().map_or(&[], |(_, c)| c);
        let reference: &[WorkspaceCell] = match (&self.reference, self.side_by_side) {
            (Some((_, _, c)), true) => c,
            _ => &[],
        };
        let reach = arm.reach();
        let k = OVERVIEW_CELLS;
        // One scale for both, so that the larger polytopes look larger.
        let biggest = cells
            .iter()
            .chain(reference)
            .flat_map(|c| &c.polytope)
            .map(|p| p[0].hypot(p[1]))
            .fold(1e-9, f64::max);
        let scale = 0.9 * reach / k as f64 / biggest;
        ui.label(format!(
            "D_a0 and r0 over the workspace (Figs. 2, 5, 6): 1 m = {:.0} m/s²",
            1.0 / scale
        ));
        if let Some(c) = self.export.ui(ui, "Export workspace view…", &EXPORT_ITEMS) {
            let mut designs = vec![(design.name.clone(), arm.clone(), session.q().to_vec())];
            let beside = session
                .planar_reference()
                .zip(session.reference_arm())
                .filter(|_| !reference.is_empty());
            let stem = format!("{}-workspace", slug(&design.name));
            self.export.deliver(&stem, c.format, || {
                if let Some((r, arm)) = beside {
                    designs.push((r.name.clone(), arm.clone(), session.q().to_vec()));
                }
                opspace_figures::workspace_view(&designs).map_err(|e| e.to_string())
            });
        }
        if reference.is_empty() {
            overview_plot(ui, "workspace", cells, reach, scale);
            return;
        }
        let column = (ui.available_width() - ui.spacing().item_spacing.x) / 2.0;
        ui.horizontal_top(|ui| {
            for (id, title, set) in [
                ("workspace", "D_a0 of this design", cells),
                ("workspace reference", "D_a0 of the reference", reference),
            ] {
                ui.vertical(|ui| {
                    ui.set_width(column);
                    ui.label(title);
                    overview_plot(ui, id, set, reach, scale);
                });
            }
        });
    }
}

/// One overview plot: D_a0 and r0 at every cell, at `scale` (m on the plot per m/s²).
fn overview_plot(ui: &mut egui::Ui, id: &str, cells: &[WorkspaceCell], reach: f64, scale: f64) {
    let dark = ui.visuals().dark_mode;
    view_plot(id, ui, 420.0, true)
        .include_x(-reach * 1.1)
        .include_x(reach * 1.1)
        .include_y(-reach * 1.1)
        .include_y(reach * 1.1)
        .show(ui, |plot| {
            let tol = 1e-4 * reach;
            for c in cells {
                let t = c.tool;
                plot_outline(
                    plot,
                    "D_a0",
                    Outline::new(&c.polytope, t, scale, tol),
                    palette::fill(palette::ZERO, dark),
                    Stroke::new(1.0, palette::ZERO),
                );
                plot_circle(plot, "r0", t, c.radius * scale, tol, palette::ZERO);
            }
        });
}
