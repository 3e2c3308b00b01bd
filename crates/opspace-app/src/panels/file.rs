//! The file panel: open and save (native dialogs or a typed path), download, upload and
//! share link (browser), and a box to paste a design into.

use opspace::{Design, DesignError};

use crate::panels::design::ERROR_COLOUR;
use crate::session::{Edit, Session};

/// Why a load, an import or a save failed.
#[derive(Debug, Clone, PartialEq)]
pub enum FileError {
    /// The text is not a valid design.
    Design(DesignError),
    /// The file could not be read or written.
    Io {
        /// The path as the user gave it.
        path: String,
        /// What the system said.
        message: String,
    },
}

impl std::fmt::Display for FileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Design(e) => write!(f, "{e}"),
            Self::Io { path, message } => write!(f, "{path}: {message}"),
        }
    }
}

/// The file panel: the paste box, the typed path and the last error.
#[derive(Debug)]
pub struct FilePanel {
    /// Text of the import box.
    pub import_text: String,
    /// Why the last import, load or save failed.
    pub error: Option<FileError>,
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    path: String,
}

impl Default for FilePanel {
    fn default() -> Self {
        Self {
            import_text: String::new(),
            error: None,
            path: "design.json".to_owned(),
        }
    }
}

impl FilePanel {
    /// The design in `text`, as an edit, or `None` with the error kept.
    pub fn import(&mut self, text: &str) -> Option<Edit> {
        match Design::from_json(text) {
            Ok(d) => {
                self.error = None;
                Some(Edit::Replace(d))
            }
            Err(e) => {
                self.error = Some(FileError::Design(e));
                None
            }
        }
    }

    /// Draws the panel; returns the design to load, if one was chosen.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        #[cfg(not(target_arch = "wasm32"))]
        let mut edit = self.native_ui(ui, session);
        #[cfg(target_arch = "wasm32")]
        let mut edit = self.web_ui(ui, session);
        let label = ui.label("Paste a design (JSON) here, or drop a file on the window (native):");
        ui.add(
            egui::TextEdit::multiline(&mut self.import_text)
                .desired_rows(3)
                .desired_width(f32::INFINITY),
        )
        .labelled_by(label.id);
        if ui.button("Import").clicked() {
            let text = self.import_text.clone();
            edit = self.import(&text).or(edit);
        }
        if let Some(e) = &self.error {
            ui.colored_label(
                ERROR_COLOUR,
                format!("Error: import failed, design kept: {e}"),
            );
        }
        edit
    }

    /// Download, upload and the share link.
    #[cfg(target_arch = "wasm32")]
    fn web_ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        ui.horizontal(|ui| {
            if ui.button("Download JSON").clicked() {
                crate::web::download("design.json", &session.design().to_json());
            }
            if ui.button("Upload JSON").clicked() {
                crate::web::upload();
            }
            if ui.button("Copy share link").clicked() {
                let link = crate::web::share_link(&session.design().to_json());
                ui.ctx().copy_text(link);
            }
        });
        let text = crate::web::take_upload()?;
        self.import(&text)
    }

    /// Open/save dialogs, and a typed path for scripted use.
    #[cfg(not(target_arch = "wasm32"))]
    fn native_ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        let mut load: Option<std::path::PathBuf> = None;
        let mut save: Option<std::path::PathBuf> = None;
        ui.horizontal(|ui| {
            if ui.button("Open…").clicked() {
                load = rfd::FileDialog::new()
                    .add_filter("design", &["json"])
                    .pick_file();
            }
            if ui.button("Save as…").clicked() {
                save = rfd::FileDialog::new()
                    .add_filter("design", &["json"])
                    .set_file_name("design.json")
                    .save_file();
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("path");
            ui.add(egui::TextEdit::singleline(&mut self.path).desired_width(140.0))
                .labelled_by(label.id);
            if ui.button("Save").clicked() {
                save = Some(self.path.clone().into());
            }
            if ui.button("Load").clicked() {
                load = Some(self.path.clone().into());
            }
        });
        let io = |path: &std::path::Path, e: std::io::Error| FileError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        if let Some(path) = save {
            self.path = path.display().to_string();
            self.error = std::fs::write(&path, session.design().to_json())
                .err()
                .map(|e| io(&path, e));
        }
        let path = load?;
        self.path = path.display().to_string();
        match std::fs::read_to_string(&path) {
            Ok(text) => self.import(&text),
            Err(e) => {
                self.error = Some(io(&path, e));
                None
            }
        }
    }
}
