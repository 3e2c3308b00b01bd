//! A view's Export menu: the view as a figure for a report, drawn by `opspace-figures`
//! exactly as `opspace figure` draws it: SVG, PNG at a chosen width and, for a map, CSV.
//! Natively the file is written to the export folder (`OPSPACE_EXPORT_DIR`, else the
//! working directory; editable in the menu) under the design's and the view's name; in
//! the browser it downloads.

/// A figure's file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Vector lines and text.
    Svg,
    /// Pixels, at the menu's width.
    Png,
    /// A map's cells and every figure.
    Csv,
}

impl Format {
    fn extension(self) -> &'static str {
        match self {
            Self::Svg => "svg",
            Self::Png => "png",
            Self::Csv => "csv",
        }
    }
}

/// One thing a view exports: its name in the menu and the file (`arm`, `heatmap`), and
/// whether it is a map (CSV offered).
#[derive(Debug, Clone, Copy)]
pub struct Item {
    /// The menu's name and the file name's suffix.
    pub name: &'static str,
    /// A map: CSV too.
    pub map: bool,
}

/// What an arm view (planar or 3-D) exports: the view, and the polytopes on their own.
pub const ARM_VIEW_ITEMS: [Item; 2] = [
    Item {
        name: "arm view",
        map: false,
    },
    Item {
        name: "polytopes",
        map: false,
    },
];

/// What was asked for: the item (its index) and the format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Choice {
    /// Index into the items.
    pub item: usize,
    /// The format.
    pub format: Format,
}

/// The menu's settings and what the last export did.
#[derive(Debug, Clone)]
pub struct Export {
    /// Where files are written (native).
    pub folder: String,
    /// A PNG's width (pixels).
    pub width: u32,
    /// What the last export wrote, or why it failed.
    pub status: Option<Result<String, String>>,
    /// Where the menu's button and, while it is open, each item's button were drawn
    /// (points), for scripted tests.
    pub menu_button: Option<egui::Pos2>,
    /// See [`Export::menu_button`].
    pub item_buttons: Vec<(String, egui::Pos2)>,
}

impl Default for Export {
    fn default() -> Self {
        Self {
            folder: std::env::var("OPSPACE_EXPORT_DIR").unwrap_or_else(|_| ".".to_owned()),
            width: 1600,
            status: None,
            menu_button: None,
            item_buttons: Vec::new(),
        }
    }
}

/// `name` as a file name's stem: lower-case letters and digits, dashes between.
#[must_use]
pub fn slug(name: &str) -> String {
    let mut slug = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            slug.push(c.to_ascii_lowercase());
        } else if !slug.ends_with('-') && !slug.is_empty() {
            slug.push('-');
        }
    }
    let slug = slug.trim_end_matches('-');
    if slug.is_empty() {
        "design".to_owned()
    } else {
        slug.to_owned()
    }
}

impl Export {
    /// The menu `title` offering `items`; the choice made this frame.
    pub fn ui(&mut self, ui: &mut egui::Ui, title: &str, items: &[Item]) -> Option<Choice> {
        let mut choice = None;
        let mut buttons = Vec::new();
        {
            let menu = ui.menu_button(title, |ui| {
                for (i, item) in items.iter().enumerate() {
                    ui.horizontal(|ui| {
                        ui.label(item.name);
                        let mut formats = vec![Format::Svg, Format::Png];
                        if item.map {
                            formats.push(Format::Csv);
                        }
                        for format in formats {
                            let label =
                                format!("{} {}", item.name, format.extension().to_uppercase());
                            let button = ui.button(&label);
                            buttons.push((label, button.rect.center()));
                            if button.clicked() {
                                choice = Some(Choice { item: i, format });
                            }
                        }
                    });
                }
                ui.horizontal(|ui| {
                    let label = ui.label("PNG width (px)");
                    ui.add(
                        egui::DragValue::new(&mut self.width)
                            .range(64..=opspace_figures::MAX_PNG_SIDE),
                    )
                    .labelled_by(label.id);
                });
                #[cfg(not(target_arch = "wasm32"))]
                ui.horizontal(|ui| {
                    let label = ui.label("folder");
                    ui.add(egui::TextEdit::singleline(&mut self.folder).desired_width(160.0))
                        .labelled_by(label.id);
                });
                if choice.is_some() {
                    ui.close();
                }
            });
            self.menu_button = Some(menu.response.rect.center());
            self.item_buttons = buttons;
            // Below the menu and wrapped: a long path never runs into the next column.
            let (colour, text) = match &self.status {
                Some(Ok(done)) => (crate::draw::palette::DONE, done.clone()),
                Some(Err(e)) => (crate::draw::palette::ERROR, format!("Error: {e}")),
                None => return choice,
            };
            ui.add(egui::Label::new(egui::RichText::new(text).color(colour)).wrap());
        }
        choice
    }

    /// Writes or downloads `stem.EXT`: `make` gives the SVG (or for CSV the table), a PNG
    /// is rasterised from the SVG. The outcome goes to the status line.
    pub fn deliver(
        &mut self,
        stem: &str,
        format: Format,
        make: impl FnOnce() -> Result<String, String>,
    ) {
        let name = format!("{stem}.{}", format.extension());
        self.status = Some(make().and_then(|text| self.save(&name, format, &text)));
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn save(&self, name: &str, format: Format, text: &str) -> Result<String, String> {
        let bytes = match format {
            Format::Png => opspace_figures::png(text, self.width).map_err(|e| e.to_string())?,
            _ => text.as_bytes().to_vec(),
        };
        let path = std::path::Path::new(&self.folder).join(name);
        std::fs::write(&path, bytes)
            .map(|()| format!("wrote {}", path.display()))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))
    }

    #[cfg(target_arch = "wasm32")]
    fn save(&self, name: &str, format: Format, text: &str) -> Result<String, String> {
        match format {
            // The browser rasterises the SVG (no rasteriser in the wasm), then downloads.
            Format::Png => crate::web::download_png_of_svg(name, text, self.width)?,
            Format::Svg => crate::web::download_bytes(name, "image/svg+xml", text.as_bytes()),
            Format::Csv => crate::web::download_bytes(name, "text/csv", text.as_bytes()),
        }
        Ok(format!("downloaded {name}"))
    }
}
