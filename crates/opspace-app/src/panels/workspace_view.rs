//! The workspace view: D_a0 and its inscribed circle at a k × k overview of the
//! workspace (Figs. 2, 5, 6).

use egui::Stroke;
use opspace::kinematics::Elbow;
use opspace::workspace::overview_configurations;
use opspace::{analyze, DesignError};

use crate::draw::{palette, planar, plot_circle, plot_outline, view_plot, Outline};
use crate::session::Session;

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

/// The workspace view and its cache of analyses (made once per design, not per frame).
#[derive(Default)]
pub struct WorkspaceView {
    cache: Option<(OverviewKey, Vec<WorkspaceCell>)>,
}

impl WorkspaceView {
    /// Brings the overview up to date with the session; returns whether it computed.
    pub fn refresh(&mut self, session: &Session) -> bool {
        let arm = session.arm();
        let key = if arm.dof() == 2 {
            OverviewKey::Elbow(session.revision(), Elbow::of(session.q()))
        } else {
            OverviewKey::About(session.revision(), session.q().to_vec())
        };
        if self.cache.as_ref().is_some_and(|(k, _)| *k == key) {
            return false;
        }
        let configs = overview_configurations(arm, OVERVIEW_CELLS, session.q());
        let mut refused: Option<DesignError> = None;
        let cells = configs
            .iter()
            .filter_map(|q| match analyze(arm, q, &[]) {
                Ok(a) => Some(a),
                Err(e) => {
                    refused.get_or_insert(e);
                    None
                }
            })
            .map(|a| WorkspaceCell {
                tool: a.chain.tool_in_base(),
                polytope: planar(arm, a.polytope_zero()),
                radius: a.iso_accel_zero.radius,
            })
            .collect();
        if let Some(e) = refused {
            log::warn!("workspace view: cells left out where the core refused them: {e}");
        }
        self.cache = Some((key, cells));
        true
    }

    /// Draws the overview as last refreshed.
    pub fn ui(&self, ui: &mut egui::Ui, session: &Session) {
        let cells: &[WorkspaceCell] = self.cache.as_ref().map_or(&[], |(_, c)| c);
        let reach = session.arm().reach();
        let k = OVERVIEW_CELLS;
        let biggest = cells
            .iter()
            .flat_map(|c| &c.polytope)
            .map(|p| p[0].hypot(p[1]))
            .fold(1e-9, f64::max);
        let scale = 0.9 * reach / k as f64 / biggest;
        ui.label(format!(
            "D_a0 and r0 over the workspace (Figs. 2, 5, 6): 1 m = {:.0} m/s²",
            1.0 / scale
        ));
        let dark = ui.visuals().dark_mode;
        view_plot("workspace", ui, 420.0, true)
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
                    // r0 in the colour of its set, as in the arm view; drawn thicker.
                    plot_circle(plot, "r0", t, c.radius * scale, tol, palette::ZERO);
                }
            });
    }
}
