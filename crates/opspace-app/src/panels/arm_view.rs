//! The arm view of every arm: in the plane for a planar arm ([`PlaneView`]: the paper's
//! figures, on axes in metres, the tool dragged in the plane), in 3-D for a chain
//! ([`SpaceView`]: turned and zoomed, the tool dragged in the plane facing the camera).
//! Both draw the arm, D_a0 and D_av at the tool with their inscribed balls, the
//! gravity-biased set, the force polytope and the ellipsoids on request, and the pinned
//! reference on the same acceleration scale; both export what they draw.

use crate::panels::space_view::Overlays;
use crate::panels::{PlaneView, SpaceView};
use crate::session::{Edit, Session};

/// The arm view: the plane's and the space's drawing, the one the arm needs shown.
#[derive(Default)]
pub struct ArmView {
    /// A planar arm's drawing.
    pub plane: PlaneView,
    /// A chain's drawing (its camera is the arm's: [`ArmView::reframe`]).
    pub space: SpaceView,
}

impl ArmView {
    /// Draws the arm shown, with its heading; returns the configuration a drag of the tool
    /// asks for. The overlays `more` are drawn in 3-D only.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session, more: Overlays<'_>) -> Option<Edit> {
        if session.planar().is_some() {
            ui.heading("Arm and acceleration polytopes");
            self.plane.ui(ui, session)
        } else {
            ui.heading("Arm and acceleration polytopes (3-D)");
            // One text whether or not a capability slice is drawn: a line that wrapped only
            // once the map's first grid arrived moved the view under the pointer.
            ui.label(
                "drag to turn, drag the tool to move the arm, scroll to zoom, double-click \
                 to reset the view, Shift-drag to move the capability slice",
            );
            self.space.ui(ui, session, more)
        }
    }

    /// Another arm is shown: the 3-D camera frames it afresh.
    pub fn reframe(&mut self) {
        self.space.reset();
    }
}
