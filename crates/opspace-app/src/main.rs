//! Native entry.
fn main() -> eframe::Result {
    eframe::run_native("OpSpace Explorer", eframe::NativeOptions::default(), Box::new(|_cc| Ok(Box::new(opspace_app::ExplorerApp::default()))))
}
