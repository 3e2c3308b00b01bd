//! The capability map's slice: where in space the arm is strong. One plane of the map
//! (across x, y or z, at an offset), coloured by a figure's best, mean or worst over the
//! configurations that reach each voxel, with metres on both axes; hovering a cell says
//! its value, its count and its best configuration, a click moves the arm there. The map
//! is built on the workers ([`crate::workers`]) while the designer works (the tool's
//! bounding box first, then the configurations; a quick map first when many are asked
//! for), a pinned reference's on the same grid, and it says how far it is.

use std::collections::BTreeMap;

use egui::{Color32, TextureHandle, TextureOptions};
use egui_plot::{PlotImage, PlotPoint, PlotPoints, Points};
use glam::DVec3;
use opspace::model::{AnyDesign, SerialChain};
use opspace::workspace::capability::{
    CapabilityMap, Resolution, Statistic, VoxelGrid, BLOCK, CAPABILITY_FIGURES,
};
use opspace::workspace::task::{MapReply, MapTask, Outcome};
use opspace::{DesignError, Figure};
use serde::Serialize;
use web_time::Instant;

use crate::draw::{colour_bar_ui, fmt, values_image, view_plot};
use crate::session::{Edit, Session};
use crate::workers::Pool;

/// The sample sizes a designer picks from: quick, fine, and the million.
pub const SAMPLE_CHOICES: [usize; 3] = [1 << 16, 1 << 18, 1 << 20];
/// The configurations of the quick map shown first when more are asked for.
pub const PREVIEW: usize = 1 << 16;
/// Milliseconds of map work a frame when the main thread builds the map itself (no
/// worker started).
pub const REFINE_BUDGET_MS: f64 = 2.0;
/// Configurations a task: the bounds pass is forward kinematics only, the fill a whole
/// analysis each; on the main thread a frame's budget holds only a few.
const BOUNDS_STEP: [usize; 2] = [1024, 1 << 16];
const FILL_STEP: [usize; 2] = [64, BLOCK];
/// The seed of the explorer's sequence (the CLI's default too, so that the two agree).
const SEED: u64 = 1;
const AXES: [&str; 3] = ["x", "y", "z"];

/// What the slice shows; kept with the session.
#[derive(Debug, Clone, PartialEq)]
pub struct CapabilitySettings {
    /// The axis the slice is cut across (0 x, 1 y, 2 z).
    pub axis: usize,
    /// Where along it (m), unless the slice follows the tool.
    pub offset: f64,
    /// The slice passes through the tool point.
    pub through_tool: bool,
    /// The figure that colours the cells.
    pub figure: Figure,
    /// Its statistic over a voxel's configurations.
    pub statistic: Statistic,
    /// The voxel edge (m).
    pub voxel: f64,
    /// Configurations of the joint box the map takes.
    pub samples: usize,
    /// The slice is drawn in the 3-D view too (a spatial arm's).
    pub in_space: bool,
    /// With a reference pinned: this design's map, the reference's, or their difference.
    pub show: Show,
}

/// Which map the slice shows when a reference is pinned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Show {
    /// This design's.
    This,
    /// The pinned reference's, on this design's grid and colour scale.
    Reference,
    /// This design's less the reference's, where both reach.
    Difference,
}

impl Show {
    fn name(self) -> &'static str {
        match self {
            Self::This => "this design",
            Self::Reference => "the reference",
            Self::Difference => "this − reference",
        }
    }
}

impl Default for CapabilitySettings {
    fn default() -> Self {
        Self {
            axis: 2,
            offset: 0.3,
            through_tool: true,
            figure: Figure::IsoAccelZero,
            statistic: Statistic::Best,
            voxel: 0.08,
            samples: SAMPLE_CHOICES[2],
            in_space: true,
            show: Show::This,
        }
    }
}

/// How far a map is.
enum Phase {
    /// The tool's bounding box over the first `done` configurations answered.
    Bounds { lo: DVec3, hi: DVec3, done: usize },
    /// The map, filled in order with its first `map.samples` configurations; the parts
    /// that came early wait in `parts` by their first configuration.
    Filling {
        map: Box<CapabilityMap>,
        parts: BTreeMap<usize, Vec<u8>>,
    },
    /// A two-link arm's closed form, or the whole sample: nothing left to do.
    Done(Box<CapabilityMap>),
    /// An answer was an error (said by the panel): nothing more is sent, and the same
    /// design is not tried again.
    Failed,
}

/// The map of one design at one voxel size.
struct Job {
    key: (u64, u64, u64, usize),
    /// Its tasks' job number (the answers to an older job's tasks are dropped).
    id: u64,
    design: String,
    chain: SerialChain,
    samples: usize,
    phase: Phase,
    /// The first configuration of the phase not yet sent.
    sent: usize,
    started: Instant,
    /// When the grid was known, the first part in the map, and the last (ms after the
    /// start).
    grid_ms: Option<f64>,
    first_ms: Option<f64>,
    done_ms: Option<f64>,
}

impl Job {
    /// The job done at once: `map` is the two-link closed form.
    fn closed_form(&mut self, map: CapabilityMap) {
        self.samples = map.samples;
        self.phase = Phase::Done(Box::new(map));
        self.grid_ms = Some(0.0);
        self.first_ms = Some(0.0);
        self.done_ms = Some(self.started.elapsed().as_secs_f64() * 1000.0);
    }

    /// The next task of the phase, `None` when all are sent.
    fn next_task(&mut self, step: [usize; 2]) -> Option<MapTask> {
        let (grid, step) = match &self.phase {
            Phase::Done(_) | Phase::Failed => return None,
            Phase::Bounds { .. } => (None, step[0]),
            Phase::Filling { map, .. } => (Some(map.grid), step[1]),
        };
        if self.sent >= self.samples {
            return None;
        }
        let end = (self.sent + step).min(self.samples);
        let task = MapTask {
            job: self.id,
            design: self.design.clone(),
            seed: SEED,
            start: self.sent,
            end,
            grid,
        };
        self.sent = end;
        Some(task)
    }

    /// Takes an answer to one of its tasks.
    fn receive(&mut self, reply: MapReply, voxel: f64) -> Result<(), DesignError> {
        let failed = |reason: String| DesignError::Unsupported {
            field: "capability map".into(),
            reason,
        };
        let outcome = reply.outcome.map_err(failed)?;
        match (&mut self.phase, outcome) {
            (Phase::Bounds { lo, hi, done }, Outcome::Bounds { lo: a, hi: b }) => {
                (*lo, *hi, *done) = (lo.min(a), hi.max(b), *done + (reply.end - reply.start));
                if *done == self.samples {
                    let grid = VoxelGrid::around(*lo, *hi, Resolution::Edge(voxel))?;
                    let map = CapabilityMap::empty(&self.chain, grid, SEED);
                    self.phase = Phase::Filling {
                        map: Box::new(map),
                        parts: BTreeMap::new(),
                    };
                    self.sent = 0;
                    self.grid_ms = Some(self.started.elapsed().as_secs_f64() * 1000.0);
                }
            }
            (Phase::Filling { map, parts }, Outcome::Part(part)) => {
                parts.insert(reply.start, part);
                while let Some(part) = parts.remove(&map.samples) {
                    map.absorb(&part)?;
                    let ms = self.started.elapsed().as_secs_f64() * 1000.0;
                    self.first_ms.get_or_insert(ms);
                }
            }
            _ => return Err(failed("an answer of another phase".to_owned())),
        }
        let complete =
            matches!(&self.phase, Phase::Filling { map, .. } if map.samples == self.samples);
        if complete {
            self.done_ms = Some(self.started.elapsed().as_secs_f64() * 1000.0);
            let empty = Phase::Bounds {
                lo: DVec3::ZERO,
                hi: DVec3::ZERO,
                done: 0,
            };
            if let Phase::Filling { map, .. } = std::mem::replace(&mut self.phase, empty) {
                self.phase = Phase::Done(map);
            }
        }
        Ok(())
    }
}

/// What a drawn slice is of: the design's revision, the configurations in the map, the
/// axis, the plane and the voxel edge (bits), the figure, the statistic and the cells.
type DrawnKey = (
    u64,
    usize,
    usize,
    [u64; 2],
    Figure,
    Statistic,
    usize,
    (Show, usize),
);

/// What the snapshot says of the map (the browser test's seam).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CapabilitySnapshot {
    /// The workers building it (0: the main thread).
    pub workers: usize,
    /// Configurations in the map, and how many it takes.
    pub samples: usize,
    /// See `samples`.
    pub target: usize,
    /// Voxels reached.
    pub reached: usize,
    /// ms from the start of the map to its grid (the tool's reach over every
    /// configuration), its first part and its last.
    pub grid_ms: Option<f64>,
    /// See `grid_ms`.
    pub first_ms: Option<f64>,
    /// See `first_ms`.
    pub done_ms: Option<f64>,
    /// Why there is no map.
    pub error: Option<String>,
    /// The voxel the tool is in: its centre (m), its count and its best r0 (m/s²).
    pub tool_voxel: Option<([f64; 3], u32, Option<f64>)>,
}

/// The capability panel.
#[derive(Default)]
pub struct CapabilityPanel {
    /// What it shows.
    pub settings: CapabilitySettings,
    /// The maps under way: a quick one of [`PREVIEW`] configurations first when more are
    /// asked for, shown until the full one has as many (its grid waits for the tool's
    /// reach over all of them).
    stages: Vec<Job>,
    /// The pinned reference's map, on the grid of this design's full map.
    reference: Option<Job>,
    jobs: u64,
    pool: Option<Pool>,
    error: Option<DesignError>,
    texture: Option<TextureHandle>,
    /// The key of what the texture shows.
    drawn: Option<DrawnKey>,
    /// The slice's cells on screen (points), for the tests.
    pub rect: Option<egui::Rect>,
}

impl CapabilityPanel {
    /// Advances the map of the session's design: sends its next tasks to the workers and
    /// takes their answers (with no worker, answers them for `budget_ms`); returns whether
    /// a frame must follow for more (a worker's answer asks for its own).
    pub fn refresh(&mut self, ctx: &egui::Context, session: &Session, budget_ms: f64) -> bool {
        let mut pool = self.pool.take().unwrap_or_else(|| Pool::start(ctx));
        let more = self.advance(&mut pool, session, budget_ms);
        self.pool = Some(pool);
        more
    }

    fn advance(&mut self, pool: &mut Pool, session: &Session, budget_ms: f64) -> bool {
        let key = (
            session.arm_id(),
            session.revision(),
            self.settings.voxel.to_bits(),
            self.settings.samples,
        );
        if pool.lost() || self.stages.first().is_none_or(|j| j.key != key) {
            self.error = None;
            self.stages.clear();
            self.drawn = None;
            let mut sizes = vec![self.settings.samples];
            if self.settings.samples > PREVIEW {
                sizes.insert(0, PREVIEW);
            }
            for samples in sizes {
                self.jobs += 1;
                match start(session, key, self.jobs, samples, self.settings.voxel) {
                    Ok(job) => {
                        let closed = matches!(job.phase, Phase::Done(_));
                        self.stages.push(job);
                        if closed {
                            break;
                        }
                    }
                    Err(e) => {
                        self.error = Some(e);
                        self.stages.clear();
                        break;
                    }
                }
            }
        }
        self.follow_reference(session);
        let t0 = Instant::now();
        let step = if pool.workers() == 0 { 0 } else { 1 };
        loop {
            while pool.room() > 0 {
                // The stages in turn: the full map's tasks once the preview's are all out,
                // then the reference's.
                let task = self
                    .stages
                    .iter_mut()
                    .chain(self.reference.iter_mut())
                    .find_map(|j| j.next_task([BOUNDS_STEP[step], FILL_STEP[step]]));
                match task {
                    Some(task) => pool.send(task),
                    None => break,
                }
            }
            let left = budget_ms - t0.elapsed().as_secs_f64() * 1000.0;
            for reply in pool.take(left) {
                let id = reply.job;
                let Some(job) = self
                    .stages
                    .iter_mut()
                    .chain(self.reference.iter_mut())
                    .find(|j| j.id == id)
                else {
                    continue;
                };
                if let Err(e) = job.receive(reply, self.settings.voxel) {
                    self.error = Some(e);
                    job.phase = Phase::Failed;
                }
            }
            self.follow_reference(session);
            let is_done = |j: &Job| matches!(j.phase, Phase::Done(_) | Phase::Failed);
            let done = self.stages.last().is_none_or(is_done)
                && (session.reference().is_none() || self.reference.as_ref().is_some_and(is_done));
            if done || pool.workers() > 0 || t0.elapsed().as_secs_f64() * 1000.0 >= budget_ms {
                // With workers, their answers ask for the frames; a frame is owed only
                // when nothing is under way to ask for one.
                return !done && (pool.workers() == 0 || pool.in_flight() == 0);
            }
        }
    }

    /// Starts the reference's map once this design's full map has its grid (and again when
    /// either changes); drops it when no reference is pinned.
    fn follow_reference(&mut self, session: &Session) {
        let Some(pinned) = session.reference() else {
            self.reference = None;
            return;
        };
        let Some(full) = self.stages.last() else {
            self.reference = None;
            return;
        };
        let Some(grid) = map_of(Some(full)).map(|m| m.grid) else {
            return;
        };
        let key = (
            session.reference_revision(),
            full.id,
            self.settings.voxel.to_bits(),
            self.settings.samples,
        );
        if self.reference.as_ref().is_some_and(|r| r.key == key) {
            return;
        }
        self.jobs += 1;
        let design = pinned.design();
        let chain = pinned.placed().chain().clone();
        let mut job = Job {
            key,
            id: self.jobs,
            design: design.to_json(),
            samples: self.settings.samples,
            phase: Phase::Filling {
                map: Box::new(CapabilityMap::empty(&chain, grid, SEED)),
                parts: BTreeMap::new(),
            },
            chain,
            sent: 0,
            started: Instant::now(),
            grid_ms: Some(0.0),
            first_ms: None,
            done_ms: None,
        };
        // A two-link reference by its closed form at this design's voxel centres.
        let resolution = Resolution::Edge(self.settings.voxel);
        if let Some(map) = CapabilityMap::closed_form(design, Some(grid), resolution) {
            match map {
                Ok(map) => job.closed_form(map),
                Err(e) => {
                    self.error = Some(e);
                    job.phase = Phase::Failed;
                }
            }
        }
        self.reference = Some(job);
    }

    /// The reference's map so far, when it is on the grid of the map shown.
    #[must_use]
    pub fn reference_map(&self) -> Option<&CapabilityMap> {
        let r = map_of(self.reference.as_ref())?;
        (Some(r.grid) == self.map().map(|m| m.grid)).then_some(r)
    }

    /// What the snapshot says of the map.
    #[must_use]
    pub fn snapshot(&self, session: &Session) -> CapabilitySnapshot {
        let map = self.map();
        let tool_voxel = map.zip(tool_point(session)).and_then(|(m, p)| {
            let cell = m.grid.cell_of(p)?;
            let i = m.grid.index(cell);
            Some((
                m.grid.centre(cell),
                m.count(i),
                m.value(i, Figure::IsoAccelZero, Statistic::Best),
            ))
        });
        let (first, last) = (self.stages.first(), self.stages.last());
        CapabilitySnapshot {
            workers: self.pool.as_ref().map_or(0, Pool::workers),
            samples: map.map_or(0, |m| m.samples),
            target: last.map_or(0, |j| j.samples),
            reached: map.map_or(0, CapabilityMap::reached),
            grid_ms: first.and_then(|j| j.grid_ms),
            first_ms: first.and_then(|j| j.first_ms),
            done_ms: last.and_then(|j| j.done_ms),
            error: self.error.as_ref().map(ToString::to_string),
            tool_voxel,
        }
    }

    /// The map so far, `None` while its bounds are found.
    #[must_use]
    pub fn map(&self) -> Option<&CapabilityMap> {
        map_of(shown(&self.stages))
    }

    /// Whether the map has all its configurations.
    #[must_use]
    pub fn is_done(&self) -> bool {
        matches!(self.stages.last().map(|j| &j.phase), Some(Phase::Done(_)))
    }

    /// The voxel of the shown slice's cell (ix, iy), for the tests.
    #[must_use]
    pub fn voxel_at(&self, session: &Session, ix: usize, iy: usize) -> Option<usize> {
        let slice = slice_of(self.map()?, &self.settings, tool_point(session))?;
        slice.voxels.get(iy * slice.x.len() + ix).copied()
    }

    /// Draws the controls and the slice; returns the configuration of a clicked cell.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) -> Option<Edit> {
        ui.label(self.status());
        let Self {
            settings: s,
            stages,
            reference,
            error,
            texture,
            drawn,
            rect,
            ..
        } = self;
        ui.horizontal_wrapped(|ui| {
            egui::ComboBox::from_label("figure")
                .selected_text(s.figure.label())
                .show_ui(ui, |ui| {
                    for f in CAPABILITY_FIGURES {
                        ui.selectable_value(&mut s.figure, f, f.label());
                    }
                });
            egui::ComboBox::from_label("statistic")
                .selected_text(s.statistic.name())
                .show_ui(ui, |ui| {
                    for st in Statistic::ALL {
                        ui.selectable_value(&mut s.statistic, st, st.name());
                    }
                });
            egui::ComboBox::from_label("plane")
                .selected_text(format!("across {}", AXES[s.axis]))
                .show_ui(ui, |ui| {
                    for (a, name) in AXES.iter().enumerate() {
                        ui.selectable_value(&mut s.axis, a, format!("across {name}"));
                    }
                });
            ui.checkbox(&mut s.through_tool, "through the tool");
            if session.planar().is_none() {
                ui.checkbox(&mut s.in_space, "in the 3-D view");
            }
            if session.reference().is_some() {
                egui::ComboBox::from_label("show")
                    .selected_text(s.show.name())
                    .show_ui(ui, |ui| {
                        for show in [Show::This, Show::Reference, Show::Difference] {
                            ui.selectable_value(&mut s.show, show, show.name());
                        }
                    });
            }
            egui::ComboBox::from_label("configurations")
                .selected_text(s.samples.to_string())
                .show_ui(ui, |ui| {
                    for n in SAMPLE_CHOICES {
                        ui.selectable_value(&mut s.samples, n, n.to_string());
                    }
                });
        });
        // A coarser voxel gathers more configurations each: fewer empty cells in the
        // explorer's sample, a blurrier map.
        ui.add(
            egui::Slider::new(&mut s.voxel, 0.02..=0.25)
                .text("voxel (m)")
                .fixed_decimals(2),
        );
        let tool = tool_point(session);
        let job = shown(stages);
        if let Some(map) = map_of(job) {
            let (lo, hi) = map.grid.extent(s.axis);
            if s.through_tool {
                if let Some(t) = tool {
                    s.offset = t[s.axis].clamp(lo, hi);
                }
            }
            let slider = egui::Slider::new(&mut s.offset, lo..=hi)
                .text(format!("{} (m)", AXES[s.axis]))
                .fixed_decimals(3);
            // Moved by the designer (not by the slider's own rounding): the plane stays.
            let moved = ui.add(slider);
            if moved.dragged() || moved.clicked() {
                s.through_tool = false;
            }
        }
        if let Some(e) = error {
            ui.colored_label(crate::draw::palette::ERROR, format!("Error: {e}"));
        }
        let map = map_of(job)?;
        let theirs = map_of(reference.as_ref()).filter(|r| r.grid == map.grid);
        if session.reference().is_some() && theirs.is_none() {
            ui.label("the reference's map starts once this design's grid is known");
        }
        let slice = slice_of(map, s, tool)?;
        // Out of view, or only its top edge in view (below the fold of the scrolled column):
        // the space, not the plot, so that a frame of a drag elsewhere pays nothing for it.
        let size = egui::vec2(
            ui.available_width(),
            360.0 + 2.0 * ui.spacing().interact_size.y,
        );
        let area = egui::Rect::from_min_size(ui.cursor().min, size);
        if ui.clip_rect().intersect(area).height() < 60.0 {
            ui.allocate_space(size);
            return None;
        }
        let s = s.clone();
        let (values, (lo, hi)) = slice_values(map, theirs, &slice, &s);
        let (nx, ny) = (slice.x.len(), slice.y.len());
        let key = (
            job.map_or(0, |j| j.key.1),
            map.samples,
            slice.axis,
            [slice.at.to_bits(), map.grid.edge.to_bits()],
            s.figure,
            s.statistic,
            nx * ny,
            (s.show, theirs.map_or(0, |r| r.samples)),
        );
        if *drawn != Some(key) || texture.is_none() {
            let image = values_image(&values, nx, ny, (lo, hi));
            match texture {
                Some(t) => t.set(image, TextureOptions::NEAREST),
                None => {
                    *texture = Some(ui.ctx().load_texture(
                        "capability",
                        image,
                        TextureOptions::NEAREST,
                    ));
                }
            }
            *drawn = Some(key);
        }
        let label = label_of(&s, theirs.is_some());
        colour_bar_ui(ui, &label, lo, hi);
        let edge = map.grid.edge;
        let (x0, y0) = (slice.x[0] - 0.5 * edge, slice.y[0] - 0.5 * edge);
        let size = egui::vec2((nx as f64 * edge) as f32, (ny as f64 * edge) as f32);
        let center = PlotPoint::new(x0 + 0.5 * nx as f64 * edge, y0 + 0.5 * ny as f64 * edge);
        let names = slice.axes.map(|a| format!("{} (m)", AXES[a]));
        let texture = texture.as_ref().map(TextureHandle::id);
        let marker = tool.map(|t| [t[slice.axes[0]], t[slice.axes[1]]]);
        // A height of its own: at the bottom of the scrolled column the space left in view
        // is no measure of it.
        let resp = view_plot("capability", ui, 360.0, false)
            .height(360.0)
            .x_axis_label(names[0].clone())
            .y_axis_label(names[1].clone())
            .show(ui, |plot| {
                if let Some(t) = texture {
                    plot.image(PlotImage::new("slice", t, center, size));
                }
                plot.points(
                    Points::new("base", PlotPoints::from(vec![[0.0, 0.0]]))
                        .radius(4.0)
                        .color(Color32::GRAY),
                );
                if let Some(m) = marker {
                    plot.points(
                        Points::new("tool", PlotPoints::from(vec![m]))
                            .radius(5.0)
                            .color(Color32::RED),
                    );
                }
            });
        let corner = |x: f64, y: f64| resp.transform.position_from_point(&PlotPoint::new(x, y));
        *rect = Some(egui::Rect::from_two_pos(
            corner(x0, y0),
            corner(x0 + nx as f64 * edge, y0 + ny as f64 * edge),
        ));
        let pos = resp.response.hover_pos()?;
        let p = resp.transform.value_from_position(pos);
        let (ix, iy) = (((p.x - x0) / edge).floor(), ((p.y - y0) / edge).floor());
        if !(ix >= 0.0 && iy >= 0.0 && (ix as usize) < nx && (iy as usize) < ny) {
            return None;
        }
        let voxel = slice.voxels[iy as usize * nx + ix as usize];
        let place = format!(
            "{}, {} = ({}, {}) m",
            AXES[slice.axes[0]],
            AXES[slice.axes[1]],
            fmt(slice.x[ix as usize]),
            fmt(slice.y[iy as usize])
        );
        let against = theirs.map_or_else(String::new, |r| {
            let stat = |m: &CapabilityMap| m.value(voxel, s.figure, s.statistic);
            match (stat(map), stat(r)) {
                (Some(a), Some(b)) => format!(
                    "; this design {}, the reference {}, this − reference {}",
                    fmt(a),
                    fmt(b),
                    fmt(a - b)
                ),
                (Some(_), None) => "; the reference does not reach it".to_owned(),
                (None, Some(b)) => format!("; the reference {}", fmt(b)),
                (None, None) => String::new(),
            }
        });
        let value = cell_value(map, theirs, voxel, &s).map_or_else(|| "none".to_owned(), fmt);
        let text = match map.best_q(voxel) {
            None => format!("no configuration of the sample reaches {place}{against}"),
            Some(q) => {
                let list: Vec<String> = q.iter().map(|v| fmt(*v)).collect();
                format!(
                    "{label} = {value} at {place}; {} configurations; best r0 at q = ({}) (click to go there){against}",
                    map.count(voxel),
                    list.join(", ")
                )
            }
        };
        resp.response.clone().on_hover_text_at_pointer(text);
        if resp.response.clicked() {
            return map.best_q(voxel).map(Edit::SetQ);
        }
        None
    }

    /// How far the map is, in a designer's words.
    fn status(&self) -> String {
        let (Some(job), Some(last)) = (shown(&self.stages), self.stages.last()) else {
            return "no map".to_owned();
        };
        let workers = match self.pool.as_ref().map_or(0, Pool::workers) {
            0 => "on the main thread".to_owned(),
            1 => "on 1 worker".to_owned(),
            n => format!("on {n} workers"),
        };
        match &job.phase {
            Phase::Failed => "no map: its workers failed (below)".to_owned(),
            Phase::Bounds { done, .. } => format!(
                "finding the tool's reach: {} % ({workers})",
                100 * done / job.samples
            ),
            Phase::Filling { map: m, .. } | Phase::Done(m) => {
                let how = if m.is_closed_form() {
                    "the closed form at every voxel centre, both elbows".to_owned()
                } else if let Some(ms) = last.done_ms {
                    format!(
                        "{} configurations of the joint box in {} s",
                        m.samples,
                        fmt(ms / 1000.0)
                    )
                } else {
                    format!(
                        "{} of {} configurations, refining {workers}",
                        m.samples, last.samples
                    )
                };
                format!(
                    "{} voxels of {} m reached; {how}",
                    m.reached(),
                    fmt(m.grid.edge)
                )
            }
        }
    }
}

/// A slice of the map as the 3-D view draws it: each reached cell a square in the plane,
/// coloured as in the 2-D slice, and the plane's outline.
pub struct SpatialSlice {
    /// The cells' corners (m, base frame) and colours.
    pub cells: Vec<([DVec3; 4], Color32)>,
    /// The plane's corners.
    pub outline: [DVec3; 4],
    /// What colours the cells, and its range.
    pub label: String,
    /// See `label`.
    pub range: (f64, f64),
    /// The axis the plane is cut across (0 x, 1 y, 2 z), and where (m).
    pub axis: usize,
    /// See `axis`.
    pub at: f64,
}

impl CapabilityPanel {
    /// Moves the slice's plane by `metres` along its axis (a Shift-drag in the 3-D view):
    /// it no longer follows the tool. The panel clamps it to the map when drawn.
    pub fn move_plane(&mut self, session: &Session, metres: f64) {
        let s = &mut self.settings;
        if s.through_tool {
            if let Some(t) = tool_point(session) {
                s.offset = t[s.axis];
            }
            s.through_tool = false;
        }
        s.offset += metres;
        if let Some(m) = map_of(shown(&self.stages)) {
            let (lo, hi) = m.grid.extent(s.axis);
            s.offset = s.offset.clamp(lo, hi);
        }
    }

    /// The slice for the 3-D view, when it is to be drawn there and there is a map.
    #[must_use]
    pub fn spatial_slice(&self, session: &Session) -> Option<SpatialSlice> {
        let s = &self.settings;
        if !s.in_space {
            return None;
        }
        let map = self.map()?;
        let slice = slice_of(map, s, tool_point(session))?;
        let (values, (lo, hi)) = slice_values(map, self.reference_map(), &slice, s);
        let h = 0.5 * map.grid.edge;
        let at = |u: f64, v: f64| {
            let mut p = DVec3::ZERO;
            p[slice.axis] = slice.at;
            p[slice.axes[0]] = u;
            p[slice.axes[1]] = v;
            p
        };
        let nx = slice.x.len();
        let cells = values
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite())
            .map(|(i, v)| {
                let (u, w) = (slice.x[i % nx], slice.y[i / nx]);
                let corners = [
                    at(u - h, w - h),
                    at(u + h, w - h),
                    at(u + h, w + h),
                    at(u - h, w + h),
                ];
                let t = (v - lo) / (hi - lo);
                (corners, crate::draw::colormap(t).gamma_multiply(0.8))
            })
            .collect();
        let (u0, u1) = (slice.x[0] - h, slice.x[nx - 1] + h);
        let (w0, w1) = (slice.y[0] - h, slice.y[slice.y.len() - 1] + h);
        Some(SpatialSlice {
            cells,
            outline: [at(u0, w0), at(u1, w0), at(u1, w1), at(u0, w1)],
            label: format!(
                "capability slice {} = {} m: {}",
                AXES[slice.axis],
                fmt(slice.at),
                label_of(s, self.reference_map().is_some())
            ),
            range: (lo, hi),
            axis: slice.axis,
            at: slice.at,
        })
    }
}

/// What colours the slice (`against`: a reference's map is on its grid).
fn label_of(s: &CapabilitySettings, against: bool) -> String {
    let what = match s.statistic {
        Statistic::Count => "configurations reaching the voxel".to_owned(),
        Statistic::Orientation => "orientation index (share of 64 approach directions)".to_owned(),
        st => format!("{} {}", st.name(), s.figure.label()),
    };
    match (against, s.show) {
        (true, Show::Reference) => format!("the reference's {what}"),
        (true, Show::Difference) => format!("{what}, this − reference"),
        _ => what,
    }
}

/// The value the slice shows of voxel `v`: this design's, the reference's or their
/// difference, as `s.show` says (this design's without a reference).
fn cell_value(
    map: &CapabilityMap,
    reference: Option<&CapabilityMap>,
    v: usize,
    s: &CapabilitySettings,
) -> Option<f64> {
    let own = map.value(v, s.figure, s.statistic);
    match (s.show, reference) {
        (Show::Reference, Some(r)) => r.value(v, s.figure, s.statistic),
        (Show::Difference, Some(r)) => Some(own? - r.value(v, s.figure, s.statistic)?),
        _ => own,
    }
}

/// The values of `slice`'s cells (NaN where none reaches) and their range.
///
/// With a reference, this design's slice and the reference's share one colour scale: the
/// range is over both.
fn slice_values(
    map: &CapabilityMap,
    reference: Option<&CapabilityMap>,
    slice: &opspace::workspace::capability::Slice,
    s: &CapabilitySettings,
) -> (Vec<f64>, (f64, f64)) {
    let values: Vec<f64> = slice
        .voxels
        .iter()
        .map(|&v| cell_value(map, reference, v, s).unwrap_or(f64::NAN))
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut include = |v: f64| {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    };
    values.iter().for_each(|v| include(*v));
    if let (Some(r), true) = (reference, s.show != Show::Difference) {
        for &v in &slice.voxels {
            for m in [map, r] {
                include(m.value(v, s.figure, s.statistic).unwrap_or(f64::NAN));
            }
        }
    }
    let range = if lo.is_finite() {
        (lo, hi.max(lo + 1e-12))
    } else {
        (0.0, 1.0)
    };
    (values, range)
}

/// The stage to show: the last once it has as many configurations as the one before (or
/// all of its own), else the one before.
fn shown(stages: &[Job]) -> Option<&Job> {
    let last = stages.last()?;
    let count = |j: &Job| map_of(Some(j)).map_or(0, |m| m.samples);
    match stages.iter().rev().nth(1) {
        Some(before) if count(last) < count(before) && !matches!(last.phase, Phase::Done(_)) => {
            Some(before)
        }
        _ => Some(last),
    }
}

/// The map of `job` so far, `None` while its bounds are found.
fn map_of(job: Option<&Job>) -> Option<&CapabilityMap> {
    match &job?.phase {
        Phase::Filling { map: m, .. } | Phase::Done(m) => Some(m),
        Phase::Bounds { .. } | Phase::Failed => None,
    }
}

/// The slice `settings` ask of `map` for the tool at `tool` (m).
fn slice_of(
    map: &CapabilityMap,
    settings: &CapabilitySettings,
    tool: Option<DVec3>,
) -> Option<opspace::workspace::capability::Slice> {
    let offset = match (settings.through_tool, tool) {
        (true, Some(t)) => t[settings.axis],
        _ => settings.offset,
    };
    map.slice(settings.axis, offset).ok()
}

/// The tool point of the session's configuration (m, base frame).
fn tool_point(session: &Session) -> Option<DVec3> {
    session.analysis().map(|a| a.placement.tool_in_base)
}

/// A new map of the session's design: a two-link arm's closed form at once, any other
/// arm's bounds first.
fn start(
    session: &Session,
    key: (u64, u64, u64, usize),
    id: u64,
    samples: usize,
    voxel: f64,
) -> Result<Job, DesignError> {
    let design: &AnyDesign = session.design();
    let mut job = Job {
        key,
        id,
        design: design.to_json(),
        chain: session.chain().clone(),
        samples,
        phase: Phase::Bounds {
            lo: DVec3::splat(f64::INFINITY),
            hi: DVec3::splat(f64::NEG_INFINITY),
            done: 0,
        },
        sent: 0,
        started: Instant::now(),
        grid_ms: None,
        first_ms: None,
        done_ms: None,
    };
    if let Some(map) = CapabilityMap::closed_form(design, None, Resolution::Edge(voxel)) {
        job.closed_form(map?);
    }
    Ok(job)
}
