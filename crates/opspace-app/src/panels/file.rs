//! The file panel: open and save (native dialogs or a typed path), download, upload and
//! share link (browser), and a box to paste a design into.

use opspace::model::AnyDesign;
use opspace::DesignError;

use crate::draw::palette::ERROR as ERROR_COLOUR;

/// A file name for `design` ("Khatib & Burdick 1986, initial design (Fig. 5)" gives
/// `khatib-burdick-1986-initial-design-fig-5.json`).
#[must_use]
pub fn file_name(design: &AnyDesign) -> String {
    format!("{}.json", crate::panels::export::slug(design.name()))
}
use crate::session::{Edit, Session};

/// Why a load, an import or a save failed.
#[derive(Debug, Clone, PartialEq)]
pub enum FileError {
    /// The text is not a valid design (or the core refused a robot or an edit).
    Design(DesignError),
    /// The core refused what came from a named input (a URDF file, a link).
    In {
        /// The input as the user knows it ("ur5.urdf", "the link").
        source: String,
        /// What the core said, naming the field.
        error: DesignError,
    },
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
            Self::In { source, error } => write!(f, "{source}: {error}"),
            Self::Io { path, message } => write!(f, "{path}: {message}"),
        }
    }
}

/// The file panel: the paste box, the typed path, the last error and the last success.
#[derive(Debug)]
pub struct FilePanel {
    /// Text of the import box.
    pub import_text: String,
    /// Why the last import, load or save failed.
    pub error: Option<FileError>,
    /// What the last action that worked did ("saved design.json"); an error clears it,
    /// the next success replaces it, and another arm shown by other means than this panel
    /// (a preset, an undo) clears it.
    pub done: Option<String>,
    /// The last import gave a design to open: the next change of the arm shown is its own.
    pub opened: bool,
    /// Where the "Copy share link" button is (points), for the browser test.
    pub share_button: Option<egui::Pos2>,
    /// The centre of the open (native) or upload (browser) button, for the tests.
    pub file_button: Option<egui::Pos2>,
    /// The centre of the folder upload button (browser), for the tests.
    pub folder_button: Option<egui::Pos2>,
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    path: String,
}

impl Default for FilePanel {
    fn default() -> Self {
        Self {
            import_text: String::new(),
            error: None,
            done: None,
            opened: false,
            share_button: None,
            file_button: None,
            folder_button: None,
            path: "design.json".into(),
        }
    }
}

impl FilePanel {
    /// Records a success: the status line says it, and an old error goes.
    pub fn succeeded(&mut self, what: String) {
        self.error = None;
        self.done = Some(what);
    }

    /// Records a failure: the status line says it.
    pub fn failed(&mut self, e: FileError) {
        self.done = None;
        self.error = Some(e);
    }

    /// The design in `text` (either form of the design file, or a URDF by its leading
    /// `<`; `label` names it), as an edit, or `None` with the error kept.
    pub fn import(&mut self, text: &str, label: &str) -> Option<Edit> {
        if opspace::model::is_urdf(label, text) {
            self.done = None;
            self.opened = true;
            return Some(Edit::Urdf {
                text: text.to_owned(),
                label: label.to_owned(),
            });
        }
        match AnyDesign::from_json(text) {
            Ok(d) => {
                self.succeeded(format!("opened {:?}", d.name()));
                self.opened = true;
                Some(Edit::Open(Box::new(d)))
            }
            Err(e) => {
                self.failed(FileError::Design(e));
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
        // A pasted design is dozens of lines: the box scrolls inside a fixed height, so the
        // Import button below it stays in place.
        egui::ScrollArea::vertical()
            .id_salt("import box")
            .max_height(80.0)
            .show(ui, |ui| {
                ui.add(
                    egui::TextEdit::multiline(&mut self.import_text)
                        .desired_rows(3)
                        .desired_width(f32::INFINITY),
                )
                .labelled_by(label.id);
            });
        if ui.button("Import").clicked() {
            let text = self.import_text.clone();
            edit = self.import(&text, "the import box").or(edit);
        }
        // The status line: the last error, or what the last action did.
        if let Some(e) = &self.error {
            ui.colored_label(
                ERROR_COLOUR,
                format!("Error: import failed, design kept: {e}"),
            );
        } else if let Some(done) = &self.done {
            ui.colored_label(crate::draw::palette::DONE, done);
        }
        edit
    }

    /// Download, upload and the share link.
    #[cfg(target_arch = "wasm32")]
    fn web_ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        ui.horizontal(|ui| {
            if ui.button("Download JSON").clicked() {
                let name = file_name(session.design());
                crate::web::download(&name, &session.design().to_json());
                self.succeeded(format!("downloaded {name}"));
            }
            let upload = ui.button("Upload JSON or URDF");
            self.file_button = Some(upload.rect.center());
            if upload.clicked() {
                crate::web::upload(ui.ctx(), false);
            }
            let folder = ui
                .button("Upload a robot's folder")
                .on_hover_text("its URDF and its meshes, found by their paths in the folder");
            self.folder_button = Some(folder.rect.center());
            if folder.clicked() {
                crate::web::upload(ui.ctx(), true);
            }
            let share = ui.button("Copy share link");
            self.share_button = Some(share.rect.center());
            if share.clicked() {
                let done = crate::web::copy_share_link(ui.ctx(), &session.design().to_json());
                self.succeeded(done);
            }
        });
        match crate::web::take_upload()? {
            Ok((text, source, note)) => {
                let edit = self.import(&text, &source);
                if let Some(note) = note {
                    self.done = Some(note);
                }
                edit
            }
            Err(message) => {
                self.failed(FileError::Io {
                    path: "upload".to_owned(),
                    message,
                });
                None
            }
        }
    }

    /// Open/save dialogs, and a typed path for scripted use.
    ///
    /// (See [`no_dialog_hint`] for what it says when no dialog comes back.)
    #[cfg(not(target_arch = "wasm32"))]
    fn native_ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        let mut load: Option<std::path::PathBuf> = None;
        let mut save: Option<std::path::PathBuf> = None;
        ui.horizontal(|ui| {
            // Without a desktop portal no dialog opens and nothing comes back (rfd keeps
            // its reason to stderr): say why where it can be told, and what to do instead
            // (a cancelled dialog reads the same, and the hint does no harm).
            let nothing = no_dialog_hint(std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some());
            let open = ui.button("Open…");
            self.file_button = Some(open.rect.center());
            if open.clicked() {
                load = rfd::FileDialog::new()
                    .add_filter("design or URDF", &["json", "urdf", "xml"])
                    .pick_file();
                if load.is_none() {
                    self.error = None;
                    self.done = Some(nothing.to_owned());
                }
            }
            if ui.button("Save as…").clicked() {
                save = rfd::FileDialog::new()
                    .add_filter("design", &["json"])
                    .set_file_name(file_name(session.design()))
                    .save_file();
                if save.is_none() {
                    self.error = None;
                    self.done = Some(nothing.to_owned());
                }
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
            match std::fs::write(&path, session.design().to_json() + "\n") {
                Ok(()) => self.succeeded(format!("saved {}", path.display())),
                Err(e) => self.failed(io(&path, e)),
            }
        }
        let path = load?;
        self.path = path.display().to_string();
        match std::fs::read_to_string(&path) {
            Ok(text) => {
                let edit = self.import(&text, &path.display().to_string());
                if edit.is_some() {
                    self.succeeded(format!("loaded {}", path.display()));
                }
                edit
            }
            Err(e) => {
                self.failed(io(&path, e));
                None
            }
        }
    }
}

/// What the panel says when the Open or Save dialog gives no file: with no D-Bus session
/// bus (`session_bus` false) the desktop portal the dialog needs cannot be reached, so no
/// dialog opened; otherwise it was cancelled or could not start.
#[cfg(not(target_arch = "wasm32"))]
fn no_dialog_hint(session_bus: bool) -> &'static str {
    if session_bus {
        "no file chosen: if no dialog opened (no desktop portal or zenity), type a path \
         below and press Load or Save"
    } else {
        "no file dialog: this session has no D-Bus session bus (DBUS_SESSION_BUS_ADDRESS \
         is unset), which the desktop's file dialog needs; type a path below and press Load \
         or Save"
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod dialog_tests {
    use super::no_dialog_hint;

    #[test]
    fn a_missing_dialog_is_explained_with_what_to_do() {
        assert!(no_dialog_hint(false).contains("DBUS_SESSION_BUS_ADDRESS is unset"));
        for hint in [no_dialog_hint(false), no_dialog_hint(true)] {
            assert!(hint.contains("type a path below"), "{hint}");
        }
    }
}
