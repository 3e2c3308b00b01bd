//! The heatmap of every arm: one figure over a pair of joints (the others held at the
//! configuration shown) or, for a two-link planar arm, over the tool's plane. A two-link
//! arm's map is the paper's closed form, whole in one frame; any other arm's refines
//! progressively, 8 × 8 cells at once, then 16², 32², 64² and up to the cells per axis
//! asked (at most 128), each level computed within a per-frame budget and shown once
//! complete. Hover shows the value, a click moves the arm there.

use egui::{Color32, TextureHandle, TextureOptions};
use egui_plot::{PlotImage, PlotPoint, PlotPoints, Points};
use opspace::dynamics::chain::ProductTables;
use opspace::workspace::chain::{cell_centres, chain_sample_in};
use opspace::workspace::map_into;
use opspace::{Arm, Design, DesignError, Figure, Map, MapRequest, Space};
use opspace_figures::Grid;
use web_time::Instant;

use crate::draw::{fmt, view_plot};
use crate::panels::export::{slug, Export, Format, Item};
use crate::session::{Edit, Session};

/// The figures a heatmap offers (the others are in the CLI's maps).
pub const HEATMAP_FIGURES: [Figure; 6] = [
    Figure::IsoAccelZero,
    Figure::IsoAccelMaxSpeed,
    Figure::NormEZero,
    Figure::CondEZero,
    Figure::LocalCost,
    Figure::IsoForce,
];

/// Time a frame may spend refining a map off the two-link fast path (ms).
pub const REFINE_BUDGET_MS: f64 = 1.5;
/// The levels a map off the fast path refines through (cells per axis), coarse to fine.
pub const LEVELS: [usize; 5] = [8, 16, 32, 64, 128];

/// A level of a refining map: its cell centres and the samples so far.
#[derive(Debug, Clone)]
struct Level {
    cells: usize,
    x: Vec<f64>,
    y: Vec<f64>,
    samples: Vec<Option<opspace::analysis::figure::Sample>>,
}

/// What a heatmap shows: persisted with the session.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatmapSettings {
    /// The figure.
    pub figure: Figure,
    /// Over joints or over the tool's plane.
    pub space: Space,
    /// Cells per axis.
    pub resolution: usize,
    /// The two joints of a joint-space heatmap.
    pub axes: [usize; 2],
    /// A logarithmic colour scale for the heavy-tailed figures (κ and the local cost),
    /// which a linear one leaves nearly one colour.
    pub log_colour: bool,
    /// With a reference pinned, one colour range for both designs, so that the same
    /// colour is the same value when switching between them.
    pub lock_to_reference: bool,
}

/// Whether `figure` is heavy-tailed and positive: κ (≥ 1) and the local cost (> 0).
#[must_use]
pub fn log_scaled(figure: Figure) -> bool {
    matches!(
        figure,
        Figure::CondEZero | Figure::CondEMaxSpeed | Figure::LocalCost
    )
}

impl Default for HeatmapSettings {
    fn default() -> Self {
        Self {
            figure: Figure::IsoAccelZero,
            space: Space::Joint,
            resolution: 128,
            axes: [0, 1],
            log_colour: true,
            lock_to_reference: true,
        }
    }
}

/// What the cached map was computed for.
#[derive(Debug, Clone, PartialEq)]
struct Key {
    revision: u64,
    figure: Figure,
    space: Space,
    resolution: usize,
    axes: [usize; 2],
    base: Vec<f64>,
    /// The colours are of ln(value).
    log: bool,
    /// The colour range includes the pinned reference's.
    locked: bool,
}

impl Key {
    /// What the map's cells depend on: the key without its colours.
    fn grid(&self) -> Self {
        Self {
            figure: Figure::IsoAccelZero,
            log: false,
            locked: false,
            ..self.clone()
        }
    }
}

/// A map and the texture drawn from it.
struct Cached {
    key: Key,
    map: Map,
    texture: Option<TextureHandle>,
    range: (f64, f64),
    /// The workspace box's edges in the tool plane (Cartesian maps; empty otherwise).
    outline: Vec<Vec<[f64; 2]>>,
}

/// What the heatmap exports.
pub const EXPORT_ITEMS: [Item; 1] = [Item {
    name: "heatmap",
    map: true,
}];

/// The heatmap panel: its settings, the map and texture of the last refresh, and the
/// figure per cell reused from frame to frame.
#[derive(Default)]
pub struct HeatmapPanel {
    /// What it shows.
    pub settings: HeatmapSettings,
    cached: Option<Cached>,
    values: Vec<f64>,
    /// Why the last map failed, and what for (not retried until that changes).
    error: Option<(Key, DesignError)>,
    /// The Export menu: the heatmap as a figure, its map as CSV.
    pub export: Export,
    /// The pinned reference's range of the figure on the same grid, and what it was
    /// computed for (the reference design and the key without the revision).
    reference_range: Option<(Design, Key, (f64, f64))>,
    /// Off the fast path: what the refining map is for (the key without its colours), the
    /// finest complete level shown and the level being computed.
    refining: Option<(Key, Option<Level>)>,
    /// Where the map's cells were drawn (points), for the tests.
    pub rect: Option<egui::Rect>,
}

impl HeatmapPanel {
    /// A panel with `settings` and no map yet.
    #[must_use]
    pub fn with(settings: HeatmapSettings) -> Self {
        Self {
            settings,
            ..Self::default()
        }
    }

    /// The request the settings make for the session's arm: off the two-link fast path,
    /// joint space, at most the finest level's cells per axis, and the colours never locked
    /// to the reference's (it would need the reference's whole map in one frame).
    fn key(&self, session: &Session) -> Key {
        let fast = fast_path(session);
        let n = session.chain().dof();
        let s = &self.settings;
        let axes = if n < 2 {
            [0, 0]
        } else if s.axes[0] < n && s.axes[1] < n && s.axes[0] != s.axes[1] {
            s.axes
        } else {
            [0, 1]
        };
        // The configuration the other joints hold: a move along the two axes (a click on
        // the map) needs no new map.
        let mut base = session.q().to_vec();
        for &a in &axes {
            if let Some(v) = base.get_mut(a) {
                *v = 0.0;
            }
        }
        Key {
            revision: session.revision(),
            figure: s.figure,
            space: if fast { s.space } else { Space::Joint },
            resolution: if fast {
                s.resolution
            } else {
                s.resolution.clamp(LEVELS[0], LEVELS[LEVELS.len() - 1])
            },
            axes,
            base: if n > 2 || !fast { base } else { Vec::new() },
            log: s.log_colour && log_scaled(s.figure),
            locked: fast && s.lock_to_reference && session.reference().is_some(),
        }
    }

    /// The pinned reference's range of the figure (scaled as the colours are) on the grid
    /// of `req`, computed once per reference and grid; `None` where it has no map.
    fn reference_range(
        &mut self,
        session: &Session,
        key: &Key,
        req: &MapRequest,
    ) -> Option<(f64, f64)> {
        let reference = session.planar_reference()?;
        let grid_key = Key {
            revision: 0,
            ..key.clone()
        };
        if let Some((d, k, range)) = &self.reference_range {
            if d == reference && *k == grid_key {
                return Some(*range);
            }
        }
        let arm = session.reference_arm()?;
        if arm.dof() != session.chain().dof() {
            return None;
        }
        let m = opspace::map(arm, req).ok()?;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in m.samples.iter().flatten() {
            let v = key.figure.plotted(s);
            let v = if key.log {
                v.max(f64::MIN_POSITIVE).ln()
            } else {
                v
            };
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        let range = lo.is_finite().then_some((lo, hi))?;
        self.reference_range = Some((reference.clone(), grid_key, range));
        Some(range)
    }

    /// Brings the map and its texture up to date with the session and the settings,
    /// refining a map off the fast path for about `budget_ms`; returns whether refinement
    /// remains.
    pub fn refresh(&mut self, ctx: &egui::Context, session: &Session, budget_ms: f64) -> bool {
        let key = self.key(session);
        let refining = self
            .refining
            .as_ref()
            .is_some_and(|(_, next)| next.is_some());
        let current = self.cached.as_ref().is_some_and(|h| h.key == key)
            || self.error.as_ref().is_some_and(|(k, _)| *k == key);
        if current && !refining {
            return false;
        }
        let Some(arm) = session.arm().filter(|_| fast_path(session)) else {
            return self.refine(ctx, session, key, budget_ms);
        };
        let req = MapRequest {
            space: key.space,
            resolution: [key.resolution, key.resolution],
            axes: key.axes,
            base_q: key.base.clone(),
            elbow: opspace::dynamics::kinematics::arm_elbow(arm, session.q()),
        };
        // Redraw into last frame's storage: a dragged slider recomputes the map every frame.
        let mut previous = self.cached.take();
        let mut m = match previous.as_mut() {
            Some(h) => std::mem::take(&mut h.map),
            None => Map::default(),
        };
        if let Err(e) = map_into(arm, &req, &mut m) {
            self.error = Some((key, e));
            return false;
        }
        self.refining = None;
        self.colour(
            ctx,
            session,
            key,
            m,
            previous.and_then(|h| h.texture),
            Some(&req),
        );
        false
    }

    /// Off the fast path: refines the map of `key` level by level within `budget_ms`,
    /// colouring each level once complete (and the shown level again when only its colours
    /// changed); returns whether refinement remains.
    fn refine(&mut self, ctx: &egui::Context, session: &Session, key: Key, budget_ms: f64) -> bool {
        let chain = session.chain();
        if chain.dof() < 2 {
            self.cached = None;
            self.refining = None;
            return false;
        }
        let grid = key.grid();
        let level = |cells: usize| Level {
            cells,
            x: cell_centres(chain, key.axes[0], cells),
            y: cell_centres(chain, key.axes[1], cells),
            samples: Vec::with_capacity(cells * cells),
        };
        if self.refining.as_ref().is_none_or(|(k, _)| *k != grid) {
            // The old map stays on screen until the new coarse one is done.
            self.refining = Some((grid.clone(), Some(level(LEVELS[0]))));
        }
        let start = Instant::now();
        let q = session.q();
        let mut done = None;
        let mut more = false;
        if let Some((_, next)) = self.refining.as_mut() {
            let mut at = q.to_vec();
            let [a, b] = key.axes;
            let mut tables = ProductTables::default();
            while let Some(l) = next.as_mut() {
                let n = l.cells * l.cells;
                while l.samples.len() < n {
                    let k = l.samples.len();
                    at[a] = l.x[k % l.cells];
                    at[b] = l.y[k / l.cells];
                    l.samples
                        .push(chain_sample_in(chain, &at, &mut tables).ok());
                    if k % 16 == 15 && start.elapsed().as_secs_f64() * 1000.0 > budget_ms {
                        break;
                    }
                }
                if l.samples.len() < n {
                    more = true;
                    break;
                }
                let cells = l.cells;
                done = next.take();
                *next = LEVELS
                    .iter()
                    .find(|&&c| c > cells && c <= key.resolution)
                    .map(|&c| level(c));
                more = next.is_some();
                if start.elapsed().as_secs_f64() * 1000.0 > budget_ms {
                    break;
                }
            }
        }
        let previous = self.cached.take();
        match done {
            Some(l) => {
                let m = Map::over_joints(q.to_vec(), key.axes, l.x, l.y, l.samples);
                self.colour(ctx, session, key, m, previous.and_then(|h| h.texture), None);
            }
            // No new level: the shown one again, coloured anew only if its colours changed.
            None => match previous {
                Some(h) if h.key != key && h.key.grid() == grid => {
                    self.colour(ctx, session, key, h.map, h.texture, None);
                }
                other => self.cached = other,
            },
        }
        more
    }

    /// Colours `m` for `key` into the texture (reusing `texture`), with the workspace
    /// box's outline on the tool's plane, and keeps it as the map on display.
    fn colour(
        &mut self,
        ctx: &egui::Context,
        session: &Session,
        key: Key,
        m: Map,
        texture: Option<TextureHandle>,
        req: Option<&MapRequest>,
    ) {
        self.error = None;
        // One pass over the samples (80 bytes each) into a reused vector of the figure
        // (NaN where there is none) with its range, then the colours from that vector (a
        // 256-entry ramp, as the legend's).
        let figure = key.figure;
        let reference = match req {
            Some(req) if key.locked => self.reference_range(session, &key, req),
            _ => None,
        };
        // On a log scale the colours are of ln(value) (κ ≥ 1 and the cost > 0).
        let scaled = |v: f64| {
            if key.log {
                v.max(f64::MIN_POSITIVE).ln()
            } else {
                v
            }
        };
        let values = &mut self.values;
        values.clear();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        values.extend(m.samples.iter().map(|s| {
            match s
                .as_ref()
                .map(|s| scaled(figure.plotted(s)))
                .filter(|v| v.is_finite())
            {
                Some(v) => {
                    lo = lo.min(v);
                    hi = hi.max(v);
                    v
                }
                None => f64::NAN,
            }
        }));
        if let Some((rlo, rhi)) = reference {
            lo = lo.min(rlo);
            hi = hi.max(rhi);
        }
        let (lo, hi) = if lo.is_finite() {
            (lo, hi.max(lo + 1e-12))
        } else {
            (0.0, 1.0)
        };
        let (nx, ny) = (m.x.len(), m.y.len());
        let image = crate::draw::values_image(values, nx, ny, (lo, hi));
        let texture = match texture {
            // Same size: overwrite the texels in place (glTexSubImage2D) rather than
            // reallocate the texture every frame of a drag.
            Some(mut t) if t.size() == [nx, ny] => {
                t.set_partial([0, 0], image, TextureOptions::NEAREST);
                t
            }
            Some(mut t) => {
                t.set(image, TextureOptions::NEAREST);
                t
            }
            None => ctx.load_texture("heatmap", image, TextureOptions::NEAREST),
        };
        // The box's edges change with the design, not per frame: made with the map.
        let outline = match session.arm() {
            Some(arm) if key.space == Space::Cartesian => opspace::workspace::box_outline(arm, 64),
            _ => Vec::new(),
        };
        self.cached = Some(Cached {
            key,
            map: m,
            texture: Some(texture),
            range: (lo, hi),
            outline,
        });
    }

    /// The resolution on display (cells per axis) and whether a finer one is coming.
    #[must_use]
    pub fn resolution(&self) -> Option<(usize, bool)> {
        let h = self.cached.as_ref()?;
        let refining = self.refining.as_ref().is_some_and(|(_, n)| n.is_some());
        Some((h.map.x.len(), refining))
    }

    /// The figure of the shown cell (ix, iy), `None` where there is none.
    #[must_use]
    pub fn cell(&self, ix: usize, iy: usize) -> Option<f64> {
        let h = self.cached.as_ref()?;
        let s = h.map.samples.get(iy * h.map.x.len() + ix)?.as_ref()?;
        Some(h.key.figure.of(s))
    }

    /// Draws the controls and the map as last refreshed; returns the configuration of a
    /// clicked cell. A changed control takes effect at the next refresh.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        let chain = session.chain();
        let n = chain.dof();
        let fast = fast_path(session);
        let s = &mut self.settings;
        // Wrapped, so the controls never widen the column beyond the window.
        ui.horizontal_wrapped(|ui| {
            egui::ComboBox::from_label("metric")
                .selected_text(s.figure.label())
                .show_ui(ui, |ui| {
                    for f in HEATMAP_FIGURES {
                        ui.selectable_value(&mut s.figure, f, f.label());
                    }
                });
            if fast {
                ui.selectable_value(&mut s.space, Space::Joint, "joint space");
                ui.selectable_value(&mut s.space, Space::Cartesian, "Cartesian");
            } else {
                for (name, axis) in ["x: joint", "y: joint"].iter().zip(0..2) {
                    egui::ComboBox::from_id_salt(("heatmap joint", axis))
                        .selected_text(format!("{name} {}", s.axes[axis] + 1))
                        .show_ui(ui, |ui| {
                            let other = s.axes[1 - axis];
                            for j in (0..n).filter(|&j| j != other) {
                                let label = format!("joint {}", j + 1);
                                ui.selectable_value(&mut s.axes[axis], j, label);
                            }
                        });
                }
            }
        });
        // On its own row: a slider does not wrap, and an overflowing row would widen the
        // column (and every plot laid out after it) past the visible area.
        ui.horizontal(|ui| {
            if log_scaled(s.figure) {
                ui.checkbox(&mut s.log_colour, "log colour scale");
            }
            if fast && session.reference().is_some() {
                ui.checkbox(
                    &mut s.lock_to_reference,
                    "colours shared with the reference",
                );
            }
        });
        // The slider and its words apart, so that in a narrow column the words go below it
        // whole rather than widen it.
        ui.horizontal_wrapped(|ui| {
            let slider = ui.add(egui::Slider::new(&mut s.resolution, 16..=256));
            let words =
                ui.add(egui::Label::new("cells per axis").wrap_mode(egui::TextWrapMode::Extend));
            slider.labelled_by(words.id);
            // Off the fast path (each cell a full analysis) the map refines up to 128: say
            // what is drawn.
            if let Some(h) = &self.cached {
                let drawn = h.map.x.len();
                let refining = self.refining.as_ref().is_some_and(|(_, n)| n.is_some());
                if drawn != s.resolution || !fast {
                    let more = if refining { ", refining" } else { "" };
                    ui.label(format!("({drawn} × {drawn} cells{more})"));
                }
            }
        });
        if let Some((_, e)) = &self.error {
            ui.colored_label(crate::draw::palette::ERROR, format!("Error: {e}"));
        }
        let choice = self.export.ui(ui, "Export heatmap…", &EXPORT_ITEMS);
        let Some(h) = &self.cached else {
            ui.label("no map for this selection");
            return None;
        };
        let (names, units) = match h.map.space {
            Space::Joint => (
                h.key.axes.map(|j| format!("q{}", j + 1)),
                h.key.axes.map(|j| opspace_figures::joint_unit(chain, j)),
            ),
            Space::Cartesian => (["x".to_owned(), "y".to_owned()], ["m", "m"]),
        };
        if let Some(c) = choice {
            let grid = Grid {
                x: &h.map.x,
                y: &h.map.y,
                cells: &h.map.samples,
                names: [&names[0], &names[1]],
                units,
            };
            let name = session.design().name();
            let figure = h.key.figure;
            let stem = format!("{}-heatmap-{}", slug(name), figure.name());
            let csv = c.format == Format::Csv;
            self.export.deliver(&stem, c.format, || {
                Ok(opspace_figures::heatmap_or_map(&grid, figure, name, csv))
            });
        }
        let figure = h.key.figure;
        let (x0, x1) = (h.map.x[0], h.map.x[h.map.x.len() - 1]);
        let (y0, y1) = (h.map.y[0], h.map.y[h.map.y.len() - 1]);
        let step = |a: f64, b: f64, n: usize| if n > 1 { (b - a) / (n - 1) as f64 } else { 1.0 };
        let dx = step(x0, x1, h.map.x.len());
        let dy = step(y0, y1, h.map.y.len());
        let size = egui::vec2((x1 - x0 + dx) as f32, (y1 - y0 + dy) as f32);
        let center = PlotPoint::new(0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let (lo, hi) = if h.key.log {
            (h.range.0.exp(), h.range.1.exp())
        } else {
            h.range
        };
        let scale = if h.key.log { " (log scale)" } else { "" };
        crate::draw::colour_bar_ui(ui, &format!("{}{scale}", figure.label()), lo, hi);
        let q = session.q();
        let axes = h.key.axes;
        let marker = if h.map.space == Space::Joint {
            [q[axes[0]], q.get(axes[1]).copied().unwrap_or(0.0)]
        } else {
            session
                .analysis()
                .map_or([0.0, 0.0], |a| a.placement.tool_in_plane())
        };
        let texture = h.texture.as_ref().map(|t| t.id());

        let joint = h.map.space == Space::Joint;
        // On the tool's plane, the workspace box's edges (the joint heatmap's axes are it).
        let edge_colour = if ui.visuals().dark_mode {
            Color32::WHITE
        } else {
            Color32::BLACK
        };
        let label = |k: usize| format!("{} ({})", names[k], units[k]);
        let resp = view_plot("heatmap", ui, 360.0, false)
            .x_axis_label(label(0))
            .y_axis_label(label(1))
            .show(ui, |plot| {
                if let Some(t) = texture {
                    plot.image(PlotImage::new("map", t, center, size));
                }
                for edge in &h.outline {
                    plot.line(
                        egui_plot::Line::new("workspace box", PlotPoints::from(edge.clone()))
                            .style(egui_plot::LineStyle::dashed_dense())
                            .color(edge_colour),
                    );
                }
                plot.points(
                    Points::new("arm", PlotPoints::from(vec![marker]))
                        .radius(5.0)
                        .color(Color32::RED),
                );
            });
        let nx = h.map.x.len();
        let corner = |x: f64, y: f64| resp.transform.position_from_point(&PlotPoint::new(x, y));
        self.rect = Some(egui::Rect::from_two_pos(
            corner(x0 - 0.5 * dx, y0 - 0.5 * dy),
            corner(x1 + 0.5 * dx, y1 + 0.5 * dy),
        ));
        let cell_at = |p: PlotPoint| -> Option<usize> {
            let ix = ((p.x - x0 + 0.5 * dx) / dx).floor();
            let iy = ((p.y - y0 + 0.5 * dy) / dy).floor();
            (ix >= 0.0 && iy >= 0.0 && (ix as usize) < nx && (iy as usize) < h.map.y.len())
                .then(|| iy as usize * nx + ix as usize)
        };
        let pos = resp.response.hover_pos()?;
        let k = cell_at(resp.transform.value_from_position(pos))?;
        let none = if joint {
            "refused (singular)"
        } else {
            "out of reach"
        };
        let text = h.map.samples[k].map_or(none.to_owned(), |s| fmt(figure.plotted(&s)));
        // Where: the cell's configuration, and for a Cartesian cell its tool position.
        let (ix, iy) = (k % nx, k / nx);
        let q = h.map.configuration(k).map_or_else(String::new, |q| {
            let list: Vec<String> = q.iter().map(|v| fmt(*v)).collect();
            format!("q = ({})", list.join(", "))
        });
        let place = if joint {
            q
        } else {
            format!("x, y = ({}, {}) m; {q}", fmt(h.map.x[ix]), fmt(h.map.y[iy]))
        };
        resp.response
            .clone()
            .on_hover_text_at_pointer(format!("{} = {text} at {place}", figure.label()));
        if resp.response.clicked() {
            return h.map.configuration(k).map(Edit::SetQ);
        }
        None
    }
}

/// Whether the session's arm takes the two-link closed form (eqs. 29–33): whole maps in one
/// frame, and the tool's plane.
fn fast_path(session: &Session) -> bool {
    session.arm().is_some_and(Arm::is_two_link)
}
