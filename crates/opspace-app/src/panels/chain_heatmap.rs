//! The heatmap of a spatial arm over a chosen pair of joints, the others at the shown
//! configuration. It refines progressively: 8 × 8 cells at once, then 16², 32², 64² and
//! 128², each computed within a per-frame budget and shown once complete, saying its
//! resolution. Hover shows the value; a click moves the arm there.

use opspace::figure::Sample;
use opspace::spatial::workspace::{cell_centres, chain_sample};
use opspace::Figure;
use opspace_figures::Grid;
use web_time::Instant;

use crate::panels::export::{slug, Export, Format, Item};
use crate::session::{Edit, Session};

/// Time a frame may spend refining the map (ms).
pub const REFINE_BUDGET_MS: f64 = 1.5;
/// The resolutions, coarse to fine (cells per axis).
pub const LEVELS: [usize; 5] = [8, 16, 32, 64, 128];

/// A level being computed or done.
#[derive(Debug, Clone)]
struct Level {
    cells: usize,
    x: Vec<f64>,
    y: Vec<f64>,
    samples: Vec<Option<Sample>>,
}

/// The heatmap panel of a spatial arm.
pub struct ChainHeatmapPanel {
    /// The two joints (0-based).
    pub joints: [usize; 2],
    /// The figure coloured.
    pub figure: Figure,
    /// (robot, design revision, joints, the configuration the others hold).
    key: Option<(u64, [usize; 2], Vec<u64>)>,
    /// The finest complete level, and the one being computed.
    shown: Option<Level>,
    next: Option<Level>,
    /// The map's texture (kept and overwritten: creating one per level costs the driver),
    /// and the (figure, level number) it shows.
    texture: Option<(egui::TextureHandle, Figure, u64)>,
    /// Counts the levels shown.
    generation: u64,
    /// Where the map was drawn (points), for the tests.
    pub rect: Option<egui::Rect>,
    /// The Export menu: the finest complete level as a figure, its map as CSV.
    pub export: Export,
}

/// What the heatmap exports.
pub const EXPORT_ITEMS: [Item; 1] = [Item {
    name: "heatmap",
    map: true,
}];

impl Default for ChainHeatmapPanel {
    fn default() -> Self {
        Self {
            joints: [1, 2],
            figure: Figure::IsoAccelZero,
            key: None,
            shown: None,
            next: None,
            texture: None,
            generation: 0,
            rect: None,
            export: Export::default(),
        }
    }
}

impl ChainHeatmapPanel {
    /// Refines the map for about `budget_ms`; returns whether refinement remains.
    pub fn refresh(&mut self, session: &Session, budget_ms: f64) -> bool {
        let chain = session.chain();
        let n = chain.dof();
        if n < 2 {
            self.shown = None;
            self.next = None;
            return false;
        }
        if self.joints[0] >= n || self.joints[1] >= n || self.joints[0] == self.joints[1] {
            self.joints = [0, 1];
        }
        let q = session.q();
        let others: Vec<u64> = q
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.joints.contains(i))
            .map(|(_, v)| v.to_bits())
            .collect();
        let key = (session.revision(), self.joints, others);
        if self.key.as_ref() != Some(&key) {
            self.key = Some(key);
            self.next = Some(self.level(session, LEVELS[0]));
            // The old map stays on screen until the new coarse one is done.
        }
        let start = Instant::now();
        while let Some(level) = self.next.as_mut() {
            let mut q = q.to_vec();
            let [a, b] = self.joints;
            while level.samples.len() < level.cells * level.cells {
                let k = level.samples.len();
                q[a] = level.x[k % level.cells];
                q[b] = level.y[k / level.cells];
                level.samples.push(chain_sample(chain, &q).ok());
                if k % 16 == 15 && start.elapsed().as_secs_f64() * 1000.0 > budget_ms {
                    return true;
                }
            }
            let done = level.cells;
            self.shown = self.next.take();
            self.generation += 1;
            if let Some(&finer) = LEVELS.iter().find(|&&c| c > done) {
                self.next = Some(self.level(session, finer));
            }
            if start.elapsed().as_secs_f64() * 1000.0 > budget_ms {
                return self.next.is_some();
            }
        }
        false
    }

    fn level(&self, session: &Session, cells: usize) -> Level {
        let chain = session.chain();
        Level {
            cells,
            x: cell_centres(chain, self.joints[0], cells),
            y: cell_centres(chain, self.joints[1], cells),
            samples: Vec::with_capacity(cells * cells),
        }
    }

    /// The resolution on display (cells per axis) and whether it is still refining.
    #[must_use]
    pub fn resolution(&self) -> Option<(usize, bool)> {
        self.shown.as_ref().map(|l| (l.cells, self.next.is_some()))
    }

    /// The figure of the shown cell (ix, iy), `None` where refused.
    #[must_use]
    pub fn cell(&self, ix: usize, iy: usize) -> Option<f64> {
        let l = self.shown.as_ref()?;
        let s = l.samples.get(iy * l.cells + ix)?.as_ref()?;
        Some(self.figure.of(s))
    }

    /// Draws the map; a click returns the configuration there.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        let chain = session.chain();
        let n = chain.dof();
        if n < 2 {
            ui.label("a heatmap needs two joints");
            return None;
        }
        ui.horizontal(|ui| {
            for (slot, name) in [(0, "x: joint"), (1, "y: joint")] {
                egui::ComboBox::from_id_salt(("heatmap joint", slot))
                    .selected_text(format!("{name} {}", self.joints[slot] + 1))
                    .show_ui(ui, |ui| {
                        for j in 0..n {
                            if j != self.joints[1 - slot] {
                                ui.selectable_value(
                                    &mut self.joints[slot],
                                    j,
                                    format!("joint {}", j + 1),
                                );
                            }
                        }
                    });
            }
            egui::ComboBox::from_id_salt("heatmap figure")
                .selected_text(self.figure.label())
                .show_ui(ui, |ui| {
                    for f in Figure::ALL {
                        ui.selectable_value(&mut self.figure, f, f.label());
                    }
                });
        });
        let choice = self.export.ui(ui, "Export heatmap…", &EXPORT_ITEMS);
        let Some(level) = &self.shown else {
            ui.label("computing…");
            return None;
        };
        if let Some(c) = choice {
            let names = [
                format!("q{}", self.joints[0] + 1),
                format!("q{}", self.joints[1] + 1),
            ];
            let grid = Grid {
                x: &level.x,
                y: &level.y,
                samples: &level.samples,
                names: [&names[0], &names[1]],
                units: self.joints.map(|j| opspace_figures::joint_unit(chain, j)),
            };
            let name = session.design().name();
            let figure = self.figure;
            let stem = format!("{}-heatmap-{}", slug(name), figure.name());
            let csv = c.format == Format::Csv;
            self.export.deliver(&stem, c.format, || {
                Ok(opspace_figures::heatmap_or_map(&grid, figure, name, csv))
            });
        }
        let cells = level.cells;
        let values: Vec<f64> = level
            .samples
            .iter()
            .map(|s| s.as_ref().map_or(f64::NAN, |s| self.figure.plotted(s)))
            .collect();
        let (lo, hi) = values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let span = if hi > lo { hi - lo } else { 1.0 };
        let fresh = self
            .texture
            .as_ref()
            .is_none_or(|(_, f, g)| *f != self.figure || *g != self.generation);
        if fresh {
            let ramp = crate::draw::colour_ramp();
            let mut image = egui::ColorImage::filled([cells, cells], egui::Color32::GRAY);
            for iy in 0..cells {
                for ix in 0..cells {
                    let v = values[iy * cells + ix];
                    if v.is_finite() {
                        // Row 0 of the image is the top: the largest y.
                        let t = ((v - lo) / span).clamp(0.0, 1.0);
                        image[(ix, cells - 1 - iy)] = ramp[(t * 255.0).round() as usize];
                    }
                }
            }
            let handle = match self.texture.take() {
                Some((mut handle, _, _)) => {
                    handle.set(image, egui::TextureOptions::NEAREST);
                    handle
                }
                None => {
                    ui.ctx()
                        .load_texture("chain heatmap", image, egui::TextureOptions::NEAREST)
                }
            };
            self.texture = Some((handle, self.figure, self.generation));
        }
        let size = ui.available_width().clamp(160.0, 360.0);
        let (rect, response) = ui.allocate_exact_size(egui::vec2(size, size), egui::Sense::click());
        self.rect = Some(rect);
        if let Some((tex, _, _)) = &self.texture {
            ui.painter().image(
                tex.id(),
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                egui::Color32::WHITE,
            );
        }
        let [a, b] = self.joints;
        // The current configuration's cross.
        let ranges = chain.joint_ranges();
        let to_screen = |qa: f64, qb: f64| {
            let u = (qa - ranges[a].min) / (ranges[a].max - ranges[a].min);
            let v = (qb - ranges[b].min) / (ranges[b].max - ranges[b].min);
            egui::pos2(
                rect.left() + (u as f32) * rect.width(),
                rect.bottom() - (v as f32) * rect.height(),
            )
        };
        let here = to_screen(session.q()[a], session.q()[b]);
        let mark = egui::Stroke::new(1.5, egui::Color32::WHITE);
        ui.painter().line_segment(
            [here - egui::vec2(6.0, 0.0), here + egui::vec2(6.0, 0.0)],
            mark,
        );
        ui.painter().line_segment(
            [here - egui::vec2(0.0, 6.0), here + egui::vec2(0.0, 6.0)],
            mark,
        );
        let mut edit = None;
        let cell_at = |p: egui::Pos2| {
            let u = (p.x - rect.left()) / rect.width();
            let v = (rect.bottom() - p.y) / rect.height();
            ((0.0..1.0).contains(&u) && (0.0..1.0).contains(&v)).then(|| {
                (
                    ((u * cells as f32) as usize).min(cells - 1),
                    ((v * cells as f32) as usize).min(cells - 1),
                )
            })
        };
        if let Some((ix, iy)) = response.hover_pos().and_then(cell_at) {
            let value = level.samples[iy * cells + ix].as_ref().map_or_else(
                || "refused (singular)".to_owned(),
                |s| crate::draw::fmt(self.figure.of(s)),
            );
            let text = format!(
                "joint {} = {:.3}, joint {} = {:.3}: {} = {value}",
                a + 1,
                level.x[ix],
                b + 1,
                level.y[iy],
                self.figure.label(),
            );
            response.clone().on_hover_text(text);
            if response.clicked() {
                let mut q = session.q().to_vec();
                q[a] = level.x[ix];
                q[b] = level.y[iy];
                edit = Some(Edit::SetQ(q));
            }
        }
        let refining = self.next.is_some();
        ui.label(format!(
            "{cells} × {cells} cells{}; {}: {} … {}",
            if refining { ", refining" } else { "" },
            self.figure.label(),
            crate::draw::fmt(lo),
            crate::draw::fmt(hi)
        ));
        edit
    }
}
