/// The explorer.
#[derive(Default)]
pub struct ExplorerApp {}

impl eframe::App for ExplorerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        ui.label("hello");
    }
}
