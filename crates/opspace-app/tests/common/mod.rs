//! What the explorer's test files share: the real app in a harness of the smoke test's
//! window size.

use egui_kittest::Harness;
use opspace_app::ExplorerApp;

/// The explorer as it opens (a fresh session: the paper's initial design), three frames
/// in.
pub fn harness() -> Harness<'static, ExplorerApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .build_eframe(|cc| ExplorerApp::new(cc));
    h.run_steps(3);
    h
}
