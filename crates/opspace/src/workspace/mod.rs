//! Workspace maps and averages: the figures of one configuration over a joint-space
//! grid or a Cartesian grid, the workspace averages ā0 and āv (section 6) and the
//! global cost of eq. 27.
//!
//! The weight w(q) of eq. 27 is in [`crate::analysis::weights`].
//!
//! # The global cost
//! `global_cost` = Σ_k C(q_k) w(q_k) / Σ_k w(q_k) over the midpoints q_k of a uniform
//! joint-space grid: the midpoint rule for eq. 27's ∫ C w dq, divided by ∫ w dq so that it
//! reads in the units of C (s²/m) whatever the box size.

pub mod capability;
pub mod chain;
pub mod sampling;
pub mod task;

use serde::Serialize;

use crate::analysis::figure::Sample;
use crate::analysis::kernel::{chain_figures, chain_figures_in};
use crate::analysis::two_link::TwoLink;
use crate::analysis::weights::{edge_weight, range_weight};
use crate::dynamics::chain::ProductTables;
use crate::dynamics::kinematics::{
    arm_elbow, forward, inverse_tool_two_link, inverse_two_link_with_trig, Elbow,
};
use crate::error::DesignError;
use crate::model::chain::SerialChain;
use crate::model::planar::Arm;
use crate::model::planar_chain::chain_of;
use crate::workspace::sampling::Sums;

/// Where a map samples the arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Space {
    /// A grid over two joints of the workspace box, the others held fixed.
    Joint,
    /// A grid over the tool's (x, y) square of side 2·reach (n = 2 only).
    Cartesian,
}

impl Space {
    /// The sampling every workspace average of the tool uses unless asked otherwise (the
    /// explorer's summary, the optimizer's report, `opspace map --summary`): for a planar
    /// two-link arm with an (x, y) task the Cartesian grid of the tool's plane, both
    /// elbows (the reproduction's sampling, `docs/reproduction.md`); the joint grid over
    /// the workspace box for every other arm.
    #[must_use]
    pub fn default_for(arm: &Arm) -> Self {
        if arm.is_two_link() {
            Self::Cartesian
        } else {
            Self::Joint
        }
    }

    /// Its name in files and output (`joint`, `cartesian`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Joint => "joint",
            Self::Cartesian => "cartesian",
        }
    }
}

/// The seed of the quasi-random summaries of arms of more than two joints: fixed, so that
/// a design's figures are the same in every run, the explorer and the optimizer.
pub const BOX_SEED: u64 = 1;

/// Most samples of one quasi-random summary (a 4096 × 4096 grid's worth).
pub const MAX_BOX_SAMPLES: usize = 1 << 24;

/// What to map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapRequest {
    /// Joint or Cartesian grid.
    pub space: Space,
    /// Cells along x and y.
    pub resolution: [usize; 2],
    /// For joint maps: the two joints on the x and y axes (0-based).
    pub axes: [usize; 2],
    /// For joint maps: the values of the other joints (rad); empty means 0.
    pub base_q: Vec<f64>,
    /// For Cartesian maps: which two-link solution each cell shows.
    pub elbow: Elbow,
}

impl MapRequest {
    /// A joint-space map over joints 0 and 1.
    #[must_use]
    pub fn joint(nx: usize, ny: usize) -> Self {
        Self {
            space: Space::Joint,
            resolution: [nx, ny],
            axes: [0, 1],
            base_q: Vec::new(),
            elbow: Elbow::Positive,
        }
    }

    /// A Cartesian map with the given elbow.
    #[must_use]
    pub fn cartesian(nx: usize, ny: usize, elbow: Elbow) -> Self {
        Self {
            space: Space::Cartesian,
            resolution: [nx, ny],
            axes: [0, 1],
            base_q: Vec::new(),
            elbow,
        }
    }
}

/// A grid of samples. Cell (ix, iy) is `samples[iy * nx + ix]`, at `x[ix]`, `y[iy]`.
/// The default is an empty map, storage for [`map_into`].
#[derive(Debug, Clone, PartialEq)]
pub struct Map {
    /// How it was sampled.
    pub space: Space,
    /// Cell centres along x: joint angle (rad) or tool x (m).
    pub x: Vec<f64>,
    /// Cell centres along y: joint angle (rad) or tool y (m).
    pub y: Vec<f64>,
    /// One sample per cell; `None` where the point is out of reach or outside the box.
    pub samples: Vec<Option<Sample>>,
    /// Joint maps: the configuration the axes vary (rad) and the two joints on x and y.
    base_q: Vec<f64>,
    axes: [usize; 2],
    /// Cartesian maps: the two-link solution of each cell (rad).
    cartesian_q: Vec<[f64; 2]>,
}

impl Default for Map {
    fn default() -> Self {
        Self {
            space: Space::Joint,
            x: Vec::new(),
            y: Vec::new(),
            samples: Vec::new(),
            base_q: Vec::new(),
            axes: [0, 1],
            cartesian_q: Vec::new(),
        }
    }
}

impl Map {
    /// A map over joints `axes` from its parts: the cell centres `x` and `y`, one sample
    /// per cell (row by row, x fastest) and the configuration the other joints hold
    /// (`base_q`, one value per joint). What a map refined level by level is, once a level
    /// is complete.
    #[must_use]
    pub fn over_joints(
        base_q: Vec<f64>,
        axes: [usize; 2],
        x: Vec<f64>,
        y: Vec<f64>,
        samples: Vec<Option<Sample>>,
    ) -> Self {
        Self {
            space: Space::Joint,
            x,
            y,
            samples,
            base_q,
            axes,
            cartesian_q: Vec::new(),
        }
    }

    /// The configuration of cell `k` (rad), or `None` where the cell has no sample.
    #[must_use]
    pub fn configuration(&self, k: usize) -> Option<Vec<f64>> {
        self.samples.get(k)?.as_ref()?;
        match self.space {
            Space::Joint => {
                let nx = self.x.len();
                let mut q = self.base_q.clone();
                q[self.axes[0]] = self.x[k % nx];
                if q.len() > 1 {
                    q[self.axes[1]] = self.y[k / nx];
                }
                Some(q)
            }
            Space::Cartesian => self.cartesian_q.get(k).map(|q| q.to_vec()),
        }
    }
}

/// Largest cell count of one map axis.
pub const MAX_RESOLUTION: usize = 4096;

fn midpoints(min: f64, max: f64, n: usize) -> Vec<f64> {
    let step = (max - min) / n as f64;
    (0..n).map(|k| min + (k as f64 + 0.5) * step).collect()
}

fn check_resolution(res: [usize; 2]) -> Result<(), DesignError> {
    for (axis, &r) in ["x", "y"].iter().zip(&res) {
        if r == 0 || r > MAX_RESOLUTION {
            return Err(DesignError::OutOfRange {
                field: format!("grid.{axis}").into(),
                value: r as f64,
                min: 1.0,
                max: MAX_RESOLUTION as f64,
            });
        }
    }
    Ok(())
}

/// Runs `f` for every row index, in parallel on native builds with the `parallel` feature.
fn rows<T: Send>(ny: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    {
        use rayon::prelude::*;
        (0..ny).into_par_iter().map(f).collect()
    }
    #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
    {
        (0..ny).map(f).collect()
    }
}

/// Whether maps run on several threads (native builds with the `parallel` feature and
/// more than one rayon thread).
fn parallel() -> bool {
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    {
        rayon::current_num_threads() > 1
    }
    #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
    {
        false
    }
}

/// Runs `f(iy, row)` for every row of `out` (rows of `nx` cells), in parallel when
/// [`parallel`] says so.
fn fill_rows<T: Send>(out: &mut [T], nx: usize, f: impl Fn(usize, &mut [T]) + Sync + Send) {
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    if parallel() {
        use rayon::prelude::*;
        // Several rows per task: one row is too little work to be worth a steal.
        out.par_chunks_mut(nx)
            .with_min_len(8)
            .enumerate()
            .for_each(|(iy, row)| f(iy, row));
        return;
    }
    for (iy, row) in out.chunks_mut(nx).enumerate() {
        f(iy, row);
    }
}

/// The figures of one configuration, on the two-link fast path where it applies, else on
/// the one general kernel of every arm: the arm's chain in the plane
/// ([`crate::model::planar_chain::chain_of`]) and [`chain_figures`]. Many configurations of one
/// arm are cheaper through [`general_kernel`], which builds the chain once.
///
/// # Errors
/// As [`crate::analyze`].
pub fn sample(arm: &Arm, q: &[f64]) -> Result<Sample, DesignError> {
    if let (Some(tl), [q1, q2]) = (TwoLink::new(arm), q) {
        arm.check_joint_vector("q", q, crate::model::planar::limits::ANGLE)?;
        return tl.sample_at([*q1, *q2], edge_weight(arm.workspace(), q));
    }
    chain_figures(&general_kernel(arm)?, q).map_err(crate::model::planar_chain::as_links)
}

/// The chain the general kernel analyses a planar arm as: the same numbers as the planar
/// closed forms (to 1e-12 relative, a test of `analysis::planar`), one code path with the
/// spatial arms'.
///
/// # Errors
/// Those of [`chain_of`] (none for a valid arm).
pub fn general_kernel(arm: &Arm) -> Result<SerialChain, DesignError> {
    chain_of(arm)
}

/// Computes a map.
///
/// # Errors
/// [`DesignError::OutOfRange`] for a resolution of 0 or above [`MAX_RESOLUTION`], or a joint
/// axis that does not exist; [`DesignError::Unsupported`] for a Cartesian map with n ≠ 2;
/// [`DesignError::Length`] for a `base_q` of the wrong length; the errors of [`crate::analyze`].
pub fn map(arm: &Arm, req: &MapRequest) -> Result<Map, DesignError> {
    check_resolution(req.resolution)?;
    match req.space {
        Space::Joint => joint_map(arm, req, &mut Vec::new()),
        Space::Cartesian => cartesian_map(arm, req),
    }
}

/// [`map`], reusing the sample storage of `previous` (a live heatmap redraws into the
/// same memory every frame). On error `previous` is left as it was.
///
/// # Errors
/// As [`map`].
pub fn map_into(arm: &Arm, req: &MapRequest, previous: &mut Map) -> Result<(), DesignError> {
    check_resolution(req.resolution)?;
    let next = match req.space {
        Space::Joint => {
            let mut storage = std::mem::take(&mut previous.samples);
            let result = joint_map(arm, req, &mut storage);
            if result.is_err() {
                previous.samples = storage;
            }
            result?
        }
        Space::Cartesian => cartesian_map(arm, req)?,
    };
    *previous = next;
    Ok(())
}

/// A joint-space grid, validated: the two joints it turns, their cell centres, the
/// configuration it turns them about, and the per-column constants shared by every row.
struct JointGrid<'a> {
    arm: &'a Arm,
    base: Vec<f64>,
    ax: usize,
    ay: usize,
    x: Vec<f64>,
    y: Vec<f64>,
    /// Per column: cos q_x, sin q_x and the q_x part of the edge weight.
    x_trig: Vec<(f64, f64, f64)>,
    /// The two-link kernel, where the grid turns joints 0 and 1 of a planar 2R arm.
    fast: Option<TwoLink>,
    /// The general kernel's chain, everywhere else.
    general: Option<Box<SerialChain>>,
}

impl<'a> JointGrid<'a> {
    fn new(arm: &'a Arm, req: &MapRequest) -> Result<Self, DesignError> {
        check_resolution(req.resolution)?;
        let n = arm.dof();
        let [nx, ny] = req.resolution;
        let base = if req.base_q.is_empty() {
            vec![0.0; n]
        } else {
            arm.check_joint_vector("base_q", &req.base_q, crate::model::planar::limits::ANGLE)?;
            req.base_q.clone()
        };
        let ax = req.axes[0];
        let ay = if n == 1 { 0 } else { req.axes[1] };
        for (name, &a) in [("axes[0]", &ax), ("axes[1]", &ay)] {
            if a >= n {
                return Err(DesignError::OutOfRange {
                    field: name.into(),
                    value: a as f64,
                    min: 0.0,
                    max: (n - 1) as f64,
                });
            }
        }
        if n > 1 && ax == ay {
            return Err(DesignError::Unsupported {
                field: "axes".into(),
                reason: "the two map axes must be different joints".to_owned(),
            });
        }
        let ranges = arm.workspace().joint_ranges();
        let x = midpoints(ranges[ax].min, ranges[ax].max, nx);
        let y = if n == 1 {
            vec![base[0]]
        } else {
            midpoints(ranges[ay].min, ranges[ay].max, ny)
        };
        let x_trig = x
            .iter()
            .map(|&q1| {
                let (s1, c1) = q1.sin_cos();
                (
                    c1,
                    s1,
                    range_weight(&ranges[ax], q1, arm.workspace().edge_margin()),
                )
            })
            .collect();
        let fast = TwoLink::new(arm).filter(|_| ax == 0 && ay == 1);
        let general = match fast {
            Some(_) => None,
            None => Some(Box::new(general_kernel(arm)?)),
        };
        Ok(Self {
            arm,
            fast,
            general,
            base,
            ax,
            ay,
            x,
            y,
            x_trig,
        })
    }

    /// The two-link kernel's constants of row `iy`, and the q2 part of its edge weight.
    fn column(&self, tl: &TwoLink, iy: usize) -> (crate::analysis::two_link::Column, f64) {
        let q2 = self.y[iy];
        let range = &self.arm.workspace().joint_ranges()[1];
        (
            tl.column_at(q2),
            range_weight(range, q2, self.arm.workspace().edge_margin()),
        )
    }

    /// Hands the samples of row `iy` to `emit`, in column order.
    fn visit_row(&self, iy: usize, mut emit: impl FnMut(Sample)) -> Result<(), DesignError> {
        if let Some(tl) = &self.fast {
            let (col, wy) = self.column(tl, iy);
            col.check()?;
            tl.row_with(&col, &self.x_trig, wy, emit);
            return Ok(());
        }
        let Some(chain) = &self.general else {
            return Ok(());
        };
        let mut q = self.base.clone();
        let mut tables = ProductTables::default();
        for &qx in &self.x {
            q[self.ax] = qx;
            if q.len() > 1 {
                q[self.ay] = self.y[iy];
            }
            emit(
                chain_figures_in(chain, &q, &mut tables)
                    .map_err(crate::model::planar_chain::as_links)?,
            );
        }
        Ok(())
    }
}

fn joint_map(
    arm: &Arm,
    req: &MapRequest,
    reuse: &mut Vec<Option<Sample>>,
) -> Result<Map, DesignError> {
    let grid = JointGrid::new(arm, req)?;
    let (nx, ny) = (grid.x.len(), grid.y.len());
    let samples: Vec<Option<Sample>> = if let Some(tl) = &grid.fast {
        // The fast path cannot fail once its rows are checked. Per-row constants first,
        // then every cell is written once, straight into the reused storage.
        let columns: Vec<(crate::analysis::two_link::Column, f64)> =
            (0..ny).map(|iy| grid.column(tl, iy)).collect();
        for (col, _) in &columns {
            col.check()?;
        }
        let mut out = std::mem::take(reuse);
        if out.len() == nx * ny || parallel() {
            // Overwrite in place, row by row: no allocation when the size is unchanged.
            out.resize(nx * ny, None);
            fill_rows(&mut out, nx, |iy, row| {
                let (col, wy) = &columns[iy];
                tl.fill_row(col, &grid.x_trig, *wy, row);
            });
        } else {
            // Fresh storage on one thread: append, so each cell is written once.
            out.clear();
            out.reserve_exact(nx * ny);
            for (col, wy) in &columns {
                tl.row_with(col, &grid.x_trig, *wy, |s| out.push(Some(s)));
            }
        }
        out
    } else {
        let rows_out: Result<Vec<Vec<Sample>>, DesignError> = rows(ny, |iy| {
            let mut row = Vec::with_capacity(nx);
            grid.visit_row(iy, |s| row.push(s)).map(|()| row)
        })
        .into_iter()
        .collect();
        rows_out?.into_iter().flatten().map(Some).collect()
    };
    let JointGrid {
        mut base,
        ax,
        ay,
        x,
        y,
        ..
    } = grid;
    base[ax] = x[0];
    Ok(Map {
        space: Space::Joint,
        x,
        y,
        samples,
        base_q: base,
        axes: [ax, ay],
        cartesian_q: Vec::new(),
    })
}

/// A map handed out a block of rows at a time, for output that streams: memory in
/// proportion to the rows asked for, not to the grid. Row `iy` holds what [`map`] gives
/// for it, bit for bit (the same kernels in the same order).
pub struct MapRows<'a> {
    grid: RowSource<'a>,
    elbow: Elbow,
}

enum RowSource<'a> {
    Joint(JointGrid<'a>),
    Cartesian(&'a Arm, CartesianGrid),
}

impl<'a> MapRows<'a> {
    /// Validates the request as [`map`] does.
    ///
    /// # Errors
    /// As [`map`], for everything but a configuration that fails.
    pub fn new(arm: &'a Arm, req: &MapRequest) -> Result<Self, DesignError> {
        check_resolution(req.resolution)?;
        let grid = match req.space {
            Space::Joint => RowSource::Joint(JointGrid::new(arm, req)?),
            Space::Cartesian => RowSource::Cartesian(arm, CartesianGrid::new(arm, req.resolution)?),
        };
        Ok(Self {
            grid,
            elbow: req.elbow,
        })
    }

    /// The cell centres along x (rad, or m for a Cartesian map).
    #[must_use]
    pub fn x(&self) -> &[f64] {
        match &self.grid {
            RowSource::Joint(g) => &g.x,
            RowSource::Cartesian(_, g) => &g.x,
        }
    }

    /// The cell centres along y.
    #[must_use]
    pub fn y(&self) -> &[f64] {
        match &self.grid {
            RowSource::Joint(g) => &g.y,
            RowSource::Cartesian(_, g) => &g.y,
        }
    }

    /// The rows `range` (in parallel on native builds), each `x().len()` cells long;
    /// `None` for a cell out of reach or outside the box.
    ///
    /// # Errors
    /// The first row's error, as [`map`].
    pub fn rows(
        &self,
        range: std::ops::Range<usize>,
    ) -> Result<Vec<Vec<Option<Sample>>>, DesignError> {
        let start = range.start;
        rows(range.len(), |k| self.row(start + k))
            .into_iter()
            .collect()
    }

    fn row(&self, iy: usize) -> Result<Vec<Option<Sample>>, DesignError> {
        let mut out = Vec::with_capacity(self.x().len());
        match &self.grid {
            RowSource::Joint(g) => g.visit_row(iy, |s| out.push(Some(s)))?,
            RowSource::Cartesian(arm, g) => {
                for &px in &g.x {
                    let cell = cartesian_cell(arm, &g.tl, g.l1, g.l2, [px, g.y[iy]], self.elbow);
                    out.push(match cell {
                        Some((s, _)) => Some(s?),
                        None => None,
                    });
                }
            }
        }
        Ok(out)
    }
}

fn require_two_link(arm: &Arm) -> Result<(TwoLink, f64, f64), DesignError> {
    let tl = TwoLink::new(arm).ok_or_else(|| DesignError::Unsupported {
        field: "space".into(),
        reason: "Cartesian sampling needs a two-link arm with an (x, y) task".to_owned(),
    })?;
    // Link 2 as the segment to the tool point (its length; the closed form's q2 is that
    // segment's angle).
    Ok((tl, arm.links()[0].length, arm.last_segment().0))
}

fn inside_box(arm: &Arm, q: &[f64]) -> bool {
    arm.workspace()
        .joint_ranges()
        .iter()
        .zip(q)
        .all(|(r, &v)| r.is_periodic() || (v >= r.min && v <= r.max))
}

/// The configuration that puts the tool at `p` with `elbow`, and its sample: `None` where
/// `p` is out of reach or the configuration is outside the box.
fn cartesian_cell(
    arm: &Arm,
    tl: &TwoLink,
    l1: f64,
    l2: f64,
    p: [f64; 2],
    elbow: Elbow,
) -> Option<(Result<Sample, DesignError>, [f64; 2])> {
    let sol = inverse_two_link_with_trig(l1, l2, p, elbow)?;
    let q = [sol.q[0], tl.joint_angle(sol.q[1])];
    inside_box(arm, &q).then(|| {
        let col = tl.column(sol.c2_s2.0, sol.c2_s2.1);
        let (c1, s1) = sol.c1_s1;
        let sample = col
            .check()
            .map(|()| tl.sample(&col, c1, s1, edge_weight(arm.workspace(), &q)));
        (sample, q)
    })
}

/// The two-link closed form at tool points: what a Cartesian map computes per cell, for
/// the capability map's fast path.
pub(crate) struct TwoLinkPoints {
    tl: TwoLink,
    l1: f64,
    l2: f64,
}

impl TwoLinkPoints {
    /// The closed form of a two-link arm.
    ///
    /// # Errors
    /// [`DesignError::Unsupported`] unless the arm has two links and an (x, y) task.
    pub(crate) fn new(arm: &Arm) -> Result<Self, DesignError> {
        let (tl, l1, l2) = require_two_link(arm)?;
        Ok(Self { tl, l1, l2 })
    }

    /// The sample and the configuration of the tool point `p` (m) on `elbow`; `None` out
    /// of reach or outside the joint box.
    pub(crate) fn at(
        &self,
        arm: &Arm,
        p: [f64; 2],
        elbow: Elbow,
    ) -> Option<(Result<Sample, DesignError>, [f64; 2])> {
        cartesian_cell(arm, &self.tl, self.l1, self.l2, p, elbow)
    }
}

fn cartesian_map(arm: &Arm, req: &MapRequest) -> Result<Map, DesignError> {
    let CartesianGrid { tl, l1, l2, x, y } = CartesianGrid::new(arm, req.resolution)?;
    let (nx, ny) = (x.len(), y.len());
    let per_row = rows(ny, |iy| {
        x.iter()
            .map(|&px| cartesian_cell(arm, &tl, l1, l2, [px, y[iy]], req.elbow))
            .collect::<Vec<_>>()
    });
    let mut samples = Vec::with_capacity(nx * ny);
    let mut cartesian_q = Vec::with_capacity(nx * ny);
    for cell in per_row.into_iter().flatten() {
        match cell {
            Some((s, q)) => {
                samples.push(Some(s?));
                cartesian_q.push(q);
            }
            None => {
                samples.push(None);
                cartesian_q.push([0.0; 2]);
            }
        }
    }
    Ok(Map {
        space: Space::Cartesian,
        x,
        y,
        samples,
        base_q: Vec::new(),
        axes: [0, 1],
        cartesian_q,
    })
}

/// Workspace averages and the global cost.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    /// ā0: mean of r0 over the samples (m/s²).
    pub mean_iso_accel_zero: f64,
    /// āv: mean of rv over the samples (m/s²).
    pub mean_iso_accel_max_speed: f64,
    /// Σ C w / Σ w (s²/m); `None` when every sample has w = 0.
    pub global_cost: Option<f64>,
    /// The clamped share of the weighted workspace: Σ w over the samples whose cost is
    /// the κ clamp's ([`Sample::cost_clamped`]) over Σ w; `None` with the global cost.
    pub clamped_share: Option<f64>,
    /// The share of Σ C w those samples make: how much of the global cost is the clamp's.
    pub clamped_cost_share: Option<f64>,
    /// Number of configurations averaged.
    pub samples: usize,
}

/// The summary of running sums.
fn summary_of_sums(sums: &Sums) -> Summary {
    let area = if sums.area > 0.0 { sums.area } else { 1.0 };
    Summary {
        mean_iso_accel_zero: sums.r0 / area,
        mean_iso_accel_max_speed: sums.rv / area,
        global_cost: (sums.w > 0.0).then(|| sums.cw / sums.w),
        clamped_share: (sums.w > 0.0).then(|| sums.w_clamped / sums.w),
        clamped_cost_share: (sums.cw > 0.0).then(|| sums.cw_clamped / sums.cw),
        samples: sums.n,
    }
}

/// Summarises samples: plain means of r0 and rv, w-weighted mean of C.
#[must_use]
pub fn summarize<'a>(samples: impl IntoIterator<Item = &'a Sample>) -> Summary {
    let mut sums = Sums::default();
    for s in samples {
        sums.add(s);
    }
    summary_of_sums(&sums)
}

/// Grid rows per block of a streaming summary. Each block is summed row by row, cell by
/// cell, and the blocks' sums are added in row order: the same operations in the same
/// order whatever the thread count or the step size of [`CartesianSummary`], so every way
/// of computing a summary gives it bit for bit. The only storage is one [`Sums`] per
/// block (48 bytes × rows / 8, 24 kB at 4096 rows), not one sample per cell.
const BLOCK_ROWS: usize = 8;

/// Sums `rows` grid rows in blocks of [`BLOCK_ROWS`], the blocks in parallel where
/// [`parallel`] says so; `row(r, sums)` adds row `r`'s cells to `sums`.
fn reduce_rows(
    rows: usize,
    row: impl Fn(usize, &mut Sums) -> Result<(), DesignError> + Sync + Send,
) -> Result<Sums, DesignError> {
    let block = |b: usize| -> Result<Sums, DesignError> {
        let mut sums = Sums::default();
        for r in b * BLOCK_ROWS..((b + 1) * BLOCK_ROWS).min(rows) {
            row(r, &mut sums)?;
        }
        Ok(sums)
    };
    let blocks = rows.div_ceil(BLOCK_ROWS);
    let mut total = Sums::default();
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    if parallel() {
        use rayon::prelude::*;
        let sums: Result<Vec<Sums>, DesignError> = (0..blocks).into_par_iter().map(block).collect();
        for s in &sums? {
            total.merge(s);
        }
        return Ok(total);
    }
    for b in 0..blocks {
        total.merge(&block(b)?);
    }
    Ok(total)
}

/// The Cartesian grid of a summary: cell centres of the tool's square and the two-link
/// kernel. Row `r` of the summary is the positive elbow's grid row `r` for `r < ny`, then
/// the negative elbow's.
#[derive(Debug, Clone)]
struct CartesianGrid {
    tl: TwoLink,
    l1: f64,
    l2: f64,
    x: Vec<f64>,
    y: Vec<f64>,
}

impl CartesianGrid {
    fn new(arm: &Arm, resolution: [usize; 2]) -> Result<Self, DesignError> {
        check_resolution(resolution)?;
        let (tl, l1, l2) = require_two_link(arm)?;
        let reach = l1 + l2;
        Ok(Self {
            tl,
            l1,
            l2,
            x: midpoints(-reach, reach, resolution[0]),
            y: midpoints(-reach, reach, resolution[1]),
        })
    }

    /// Rows of the summary: both elbows.
    fn rows(&self) -> usize {
        2 * self.y.len()
    }

    /// Adds summary row `r`'s reachable cells inside the box to `sums`.
    fn add_row(&self, arm: &Arm, r: usize, sums: &mut Sums) -> Result<(), DesignError> {
        let ny = self.y.len();
        let (elbow, py) = if r < ny {
            (Elbow::Positive, self.y[r])
        } else {
            (Elbow::Negative, self.y[r - ny])
        };
        for &px in &self.x {
            if let Some((sample, _)) =
                cartesian_cell(arm, &self.tl, self.l1, self.l2, [px, py], elbow)
            {
                sums.add(&sample?);
            }
        }
        Ok(())
    }
}

/// [`summary`]`(arm, Space::Cartesian, resolution)` computed a few grid rows at a time, so
/// that an interactive caller can spread it over frames. The cells, and the order their
/// samples are summed in, are the same: the result is identical, bit for bit.
#[derive(Debug, Clone)]
pub struct CartesianSummary {
    arm: Arm,
    grid: CartesianGrid,
    /// Rows done: the positive elbow's `0..ny`, then the negative elbow's.
    row: usize,
    /// The sums of the finished blocks, and of the block under way.
    total: Sums,
    block: Sums,
}

impl CartesianSummary {
    /// Starts the summary of `arm` over a `resolution` Cartesian grid.
    ///
    /// # Errors
    /// As [`summary`]: a two-link arm with an (x, y) task, a resolution in range.
    pub fn new(arm: &Arm, resolution: [usize; 2]) -> Result<Self, DesignError> {
        Ok(Self {
            grid: CartesianGrid::new(arm, resolution)?,
            arm: arm.clone(),
            row: 0,
            total: Sums::default(),
            block: Sums::default(),
        })
    }

    /// Computes up to `rows` more grid rows; returns whether the summary is complete.
    ///
    /// # Errors
    /// As [`summary`].
    pub fn advance(&mut self, rows: usize) -> Result<bool, DesignError> {
        let all = self.grid.rows();
        let end = self.row.saturating_add(rows).min(all);
        for r in self.row..end {
            self.grid.add_row(&self.arm, r, &mut self.block)?;
            // The block ends as `reduce_rows`'s blocks do.
            if (r + 1) % BLOCK_ROWS == 0 || r + 1 == all {
                self.total.merge(&self.block);
                self.block = Sums::default();
            }
            self.row = r + 1;
        }
        Ok(self.is_complete())
    }

    /// Whether every row is done.
    #[must_use]
    pub fn is_complete(&self) -> bool {
        self.row == self.grid.rows()
    }

    /// The fraction of rows done, in [0, 1].
    #[must_use]
    pub fn progress(&self) -> f64 {
        self.row as f64 / self.grid.rows().max(1) as f64
    }

    /// The summary, once complete.
    #[must_use]
    pub fn summary(&self) -> Option<Summary> {
        self.is_complete().then(|| summary_of_sums(&self.total))
    }
}

/// The workspace summary over a joint grid (every configuration of the box) or a
/// Cartesian grid (every reachable grid point, both elbows where they lie in the box).
/// It reduces as it goes, in blocks of grid rows (in parallel on native builds): its
/// memory does not grow with the grid, and no sample is stored. For an arm of more than
/// two joints `Space::Joint` covers the whole joint box by randomised quasi-Monte Carlo
/// ([`crate::workspace::sampling`], seed [`BOX_SEED`]) with nx·ny samples (rounded up to a multiple
/// of 8), not a grid over two joints with the others at 0.
///
/// # Errors
/// As [`map`]; [`DesignError::Invalid`] naming `grid` for more than [`MAX_BOX_SAMPLES`].
pub fn summary(arm: &Arm, space: Space, resolution: [usize; 2]) -> Result<Summary, DesignError> {
    match space {
        Space::Joint if arm.dof() > 2 => {
            // A grid over two joints would hold the others at 0: the whole box instead, by
            // randomised quasi-Monte Carlo with as many samples as the grid has cells.
            let [nx, ny] = resolution;
            let cells = nx
                .checked_mul(ny)
                .filter(|&c| c > 0 && c <= MAX_BOX_SAMPLES)
                .ok_or_else(|| DesignError::Invalid {
                    field: "grid".into(),
                    reason: format!("{nx}x{ny}: a summary takes 1 to {MAX_BOX_SAMPLES} samples"),
                })?;
            let chain = general_kernel(arm)?;
            let s = crate::workspace::sampling::box_summary(
                arm.workspace().joint_ranges(),
                cells,
                BOX_SEED,
                |q, tables| {
                    chain_figures_in(&chain, q, tables)
                        .map_err(crate::model::planar_chain::as_links)
                },
            )?;
            Ok(Summary {
                mean_iso_accel_zero: s.mean_iso_accel_zero,
                mean_iso_accel_max_speed: s.mean_iso_accel_max_speed,
                global_cost: s.global_cost,
                clamped_share: s.clamped_share,
                clamped_cost_share: s.clamped_cost_share,
                samples: s.samples,
            })
        }
        Space::Joint => {
            let grid = JointGrid::new(arm, &MapRequest::joint(resolution[0], resolution[1]))?;
            let sums = reduce_rows(grid.y.len(), |iy, sums| {
                grid.visit_row(iy, |s| sums.add(&s))
            })?;
            Ok(summary_of_sums(&sums))
        }
        Space::Cartesian => {
            let grid = CartesianGrid::new(arm, resolution)?;
            Ok(summary_of_sums(&reduce_rows(grid.rows(), |r, sums| {
                grid.add_row(arm, r, sums)
            })?))
        }
    }
}

/// The averages of [`summary`]`(arm, Space::Cartesian, …)` by a change of variables:
/// over each elbow branch dA = l1 l2 |sin q2| dq1 dq2, so the area averages of r0, rv and
/// of C w are the |sin q2|-weighted means over a joint grid of the box. It is the same
/// integral as the Cartesian grid's (they differ by discretisation only) at the joint
/// kernel's speed: the explorer shows it while a slider is being dragged. Streamed as
/// [`summary`] is.
///
/// # Errors
/// As [`map`]; [`DesignError::Unsupported`] unless the arm has two links and an (x, y) task.
pub fn cartesian_summary_by_joint_quadrature(
    arm: &Arm,
    resolution: [usize; 2],
) -> Result<Summary, DesignError> {
    require_two_link(arm)?;
    let grid = JointGrid::new(arm, &MapRequest::joint(resolution[0], resolution[1]))?;
    let sums = reduce_rows(grid.y.len(), |iy, sums| {
        let da = grid.y[iy].sin().abs();
        grid.visit_row(iy, |s| sums.add_weighted(&s, da))
    })?;
    Ok(summary_of_sums(&sums))
}

/// The configurations of a k × k overview of the workspace (the explorer's polytopes over
/// the workspace, Figs. 2, 5, 6), inside the workspace box only. Two links: the cell
/// centres of the tool's square of side 2·reach, each reached on the elbow of `q`, or on
/// the other where that one leaves the box (cells out of reach or out of the box left out).
/// More links: q1 and q2 over their ranges, the other joints as in `q`. One joint: a ring
/// of k angles over its range. Rows run along y (or q2), cells along x (or q1).
#[must_use]
pub fn overview_configurations(arm: &Arm, k: usize, q: &[f64]) -> Vec<Vec<f64>> {
    let reach = arm.reach();
    let links = arm.links();
    let elbow = arm_elbow(arm, q);
    let centre = |i: usize, min: f64, span: f64| min + (i as f64 + 0.5) * span / k as f64;
    let mut configs = Vec::new();
    for iy in 0..k {
        for ix in 0..k {
            if links.len() == 2 {
                let p = [
                    centre(ix, -reach, 2.0 * reach),
                    centre(iy, -reach, 2.0 * reach),
                ];
                let other = match elbow {
                    Elbow::Positive => Elbow::Negative,
                    Elbow::Negative => Elbow::Positive,
                };
                let inside = [elbow, other]
                    .into_iter()
                    .find_map(|e| inverse_tool_two_link(arm, p, e).filter(|q| inside_box(arm, q)));
                if let Some(q) = inside {
                    configs.push(q.to_vec());
                }
                continue;
            }
            let mut c = q.to_vec();
            c.resize(links.len(), 0.0);
            let ranges = arm.workspace().joint_ranges();
            let over = |i, r: &crate::model::planar::JointRange| centre(i, r.min, r.max - r.min);
            c[0] = over(ix, &ranges[0]);
            if let Some(q2) = c.get_mut(1) {
                *q2 = over(iy, &ranges[1]);
            } else if iy > 0 {
                continue;
            }
            configs.push(c);
        }
    }
    configs
}

/// The edges of a two-link arm's workspace box in the tool's plane (m): each edge of the
/// joint box (q1 or q2 at one end of its range, the other joint across its range) mapped
/// by the forward kinematics, `samples` points each. A joint whose range is a full turn has
/// no edge. Empty unless the arm is a two-link arm.
#[must_use]
pub fn box_outline(arm: &Arm, samples: usize) -> Vec<Vec<[f64; 2]>> {
    if arm.dof() != 2 || samples < 2 {
        return Vec::new();
    }
    let r = arm.workspace().joint_ranges();
    let along = |range: &crate::model::planar::JointRange, k: usize| {
        range.min + (range.max - range.min) * k as f64 / (samples - 1) as f64
    };
    let mut edges = Vec::new();
    for (fixed, moving) in [(0, 1), (1, 0)] {
        if r[fixed].is_periodic() {
            continue;
        }
        for end in [r[fixed].min, r[fixed].max] {
            let edge = (0..samples)
                .map(|k| {
                    let mut q = [0.0; 2];
                    q[fixed] = end;
                    q[moving] = along(&r[moving], k);
                    forward(arm, &q).tool_in_base()
                })
                .collect();
            edges.push(edge);
        }
    }
    edges
}

/// The tool position of every cell's configuration (m), for drawing polytopes over the
/// workspace (Figs. 2, 5, 6): `None` where the cell has no configuration.
#[must_use]
pub fn tool_points(arm: &Arm, m: &Map) -> Vec<Option<[f64; 2]>> {
    (0..m.samples.len())
        .map(|k| m.configuration(k).map(|q| forward(arm, &q).tool_in_base()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::analyze_closed_form as analyze;

    #[test]
    fn streamed_rows_are_the_map_bit_for_bit() {
        let two = Arm::try_new(&preset("khatib-burdick-1986-initial").unwrap()).unwrap();
        let three = Arm::try_new(&preset("planar-3r-orientation").unwrap()).unwrap();
        let mut base = MapRequest::joint(9, 7);
        base.base_q = vec![0.1, 0.7, -0.4];
        base.axes = [1, 2];
        for (arm, req) in [
            (&two, MapRequest::joint(13, 11)),
            (&two, MapRequest::cartesian(12, 10, Elbow::Negative)),
            (&three, base),
        ] {
            let m = map(arm, &req).unwrap();
            let stream = MapRows::new(arm, &req).unwrap();
            assert_eq!(stream.x(), &m.x[..]);
            assert_eq!(stream.y(), &m.y[..]);
            let ny = m.y.len();
            let mut rows = stream.rows(0..ny / 2).unwrap();
            rows.extend(stream.rows(ny / 2..ny).unwrap());
            let flat: Vec<Option<Sample>> = rows.into_iter().flatten().collect();
            assert_eq!(flat, m.samples);
        }
    }
    use crate::model::planar::preset;

    fn arm(name: &str) -> Arm {
        Arm::try_new(&preset(name).unwrap()).unwrap()
    }

    #[test]
    fn fast_joint_map_equals_general_path_cell_by_cell() {
        let a = arm("khatib-burdick-1986-optimized");
        let m = map(&a, &MapRequest::joint(9, 7)).unwrap();
        for (k, s) in m.samples.iter().enumerate() {
            let q = m.configuration(k).unwrap();
            let general = Sample::from(&analyze(&a, &q, &[]).unwrap());
            let s = s.unwrap();
            assert!((s.iso_accel_zero - general.iso_accel_zero).abs() < 1e-10);
            assert!((s.iso_accel_max_speed - general.iso_accel_max_speed).abs() < 1e-10);
            assert!((s.local_cost - general.local_cost).abs() < 1e-10);
            assert!((s.iso_force - general.iso_force).abs() < 1e-10 * general.iso_force.max(1.0));
        }
    }

    /// The general kernel (the arm's chain, [`chain_figures`]) against the planar closed
    /// forms ([`analyze`]), every figure of every cell of a 3R map and of a 2R map off the
    /// fast path (joints 2 and 1), to 1e-10 relative (1e-8 for κ, which is a quotient of
    /// singular values near a singularity).
    #[test]
    fn general_kernel_map_equals_the_planar_closed_forms_cell_by_cell() {
        let rel = |a: f64, b: f64, tol: f64| {
            (a == b) || (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
        };
        for (name, axes) in [
            ("planar-3r-orientation", [0, 1]),
            ("planar-3r-orientation", [2, 1]),
            ("khatib-burdick-1986-initial", [1, 0]),
        ] {
            let a = arm(name);
            let mut req = MapRequest::joint(7, 5);
            req.axes = axes;
            req.base_q = vec![0.4; a.dof()];
            let m = map(&a, &req).unwrap();
            let mut compared = 0;
            for (k, s) in m.samples.iter().enumerate() {
                let q = m.configuration(k).unwrap();
                let general = analyze(&a, &q, &[]).map(|x| Sample::from(&x));
                let (Some(s), Ok(g)) = (s, &general) else {
                    assert_eq!(s.is_some(), general.is_ok(), "{name} {q:?}");
                    continue;
                };
                for (what, x, y, tol) in [
                    ("r0", s.iso_accel_zero, g.iso_accel_zero, 1e-10),
                    ("rv", s.iso_accel_max_speed, g.iso_accel_max_speed, 1e-10),
                    ("|E0|", s.norm_e_zero, g.norm_e_zero, 1e-10),
                    ("k(E0)", s.cond_e_zero, g.cond_e_zero, 1e-8),
                    ("cost", s.local_cost, g.local_cost, 1e-8),
                    ("w", s.weight, g.weight, 1e-10),
                    ("iso force", s.iso_force, g.iso_force, 1e-10),
                ] {
                    assert!(rel(x, y, tol), "{name} {q:?} {what}: {x} vs {y}");
                }
                assert_eq!(s.saturated_zero, g.saturated_zero, "{name} {q:?}");
                compared += 1;
            }
            assert!(compared > 30, "{name}: {compared} cells compared");
        }
    }
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    #[test]
    fn one_thread_and_many_threads_give_the_same_map() {
        let a = arm("khatib-burdick-1986-initial");
        let req = MapRequest::joint(37, 23);
        let many = map(&a, &req).unwrap();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let one = pool.install(|| map(&a, &req)).unwrap();
        assert_eq!(one, many);
        // Reused storage, both ways round.
        let mut reused = one.clone();
        map_into(&a, &MapRequest::joint(37, 23), &mut reused).unwrap();
        assert_eq!(reused, many);
        pool.install(|| map_into(&a, &MapRequest::joint(37, 23), &mut reused))
            .unwrap();
        assert_eq!(reused, many);
    }

    #[test]
    fn cartesian_cells_hold_their_point() {
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        d.workspace = None; // the full turn of both joints: every reachable point
        let a = Arm::try_new(&d).unwrap();
        let m = map(&a, &MapRequest::cartesian(12, 12, Elbow::Negative)).unwrap();
        let pts = tool_points(&a, &m);
        for (iy, y) in m.y.iter().enumerate() {
            for (ix, x) in m.x.iter().enumerate() {
                let k = iy * 12 + ix;
                let r = x.hypot(*y);
                assert_eq!(m.samples[k].is_some(), r <= 1.0, "({x}, {y})");
                if let Some(p) = pts[k] {
                    assert!((p[0] - x).abs() < 1e-9 && (p[1] - y).abs() < 1e-9);
                    let q = m.configuration(k).unwrap();
                    assert!(q[1] <= 0.0);
                    // The trig-free kernel agrees with the general path at that configuration.
                    let fast = m.samples[k].unwrap();
                    let general = Sample::from(&analyze(&a, &q, &[]).unwrap());
                    for (f, g) in [
                        (fast.iso_accel_zero, general.iso_accel_zero),
                        (fast.iso_accel_max_speed, general.iso_accel_max_speed),
                        (fast.local_cost, general.local_cost),
                        (fast.iso_force, general.iso_force),
                    ] {
                        assert!((f - g).abs() <= 1e-9 * g.abs().max(1.0), "{f} vs {g}");
                    }
                }
            }
        }
    }

    #[test]
    fn cartesian_summary_in_steps_is_the_summary_bit_for_bit() {
        for name in [
            "khatib-burdick-1986-initial",
            "khatib-burdick-1986-optimized",
        ] {
            let a = arm(name);
            let whole = summary(&a, Space::Cartesian, [64, 48]).unwrap();
            for rows in [1, 7, 48, 1000] {
                let mut job = CartesianSummary::new(&a, [64, 48]).unwrap();
                let mut steps = 0;
                assert_eq!(job.summary(), None);
                while !job.advance(rows).unwrap() {
                    steps += 1;
                    assert!(job.progress() < 1.0);
                }
                assert_eq!(
                    steps,
                    96_usize.div_ceil(rows) - 1,
                    "{name}, {rows} rows a step"
                );
                assert_eq!(job.summary(), Some(whole), "{name}, {rows} rows a step");
                assert_eq!(job.progress(), 1.0);
                // Done is done: further steps change nothing.
                assert!(job.advance(5).unwrap());
                assert_eq!(job.summary(), Some(whole));
            }
        }
        let mut three = crate::preset("planar-3r-orientation").unwrap();
        three.task = crate::model::planar::TaskSpec::default();
        let three = Arm::try_new(&three).unwrap();
        assert!(CartesianSummary::new(&three, [8, 8]).is_err());
        assert!(CartesianSummary::new(&arm("khatib-burdick-1986-initial"), [0, 8]).is_err());
    }

    #[test]
    fn streaming_summaries_equal_the_summary_of_the_materialised_map() {
        // The reduction adds the same samples in another grouping (blocks of rows), so
        // the sums agree to rounding (1e-12 relative asserted); the count exactly.
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(1e-300);
        for name in [
            "khatib-burdick-1986-initial",
            "khatib-burdick-1986-optimized",
        ] {
            let a = arm(name);
            let streamed = summary(&a, Space::Joint, [37, 29]).unwrap();
            let m = map(&a, &MapRequest::joint(37, 29)).unwrap();
            let whole = summarize(m.samples.iter().flatten());
            assert_eq!(streamed.samples, whole.samples, "{name}");
            assert!(rel(streamed.mean_iso_accel_zero, whole.mean_iso_accel_zero) < 1e-12);
            assert!(
                rel(
                    streamed.mean_iso_accel_max_speed,
                    whole.mean_iso_accel_max_speed
                ) < 1e-12
            );
            match (streamed.global_cost, whole.global_cost) {
                (Some(s), Some(w)) => assert!(rel(s, w) < 1e-12, "{name}: {s} vs {w}"),
                (s, w) => assert_eq!(s, w, "{name}"),
            }
        }
        // Cartesian: against the samples of the two elbows' maps.
        let a = arm("khatib-burdick-1986-initial");
        let streamed = summary(&a, Space::Cartesian, [40, 40]).unwrap();
        let mut all = Vec::new();
        for elbow in [Elbow::Positive, Elbow::Negative] {
            let m = map(&a, &MapRequest::cartesian(40, 40, elbow)).unwrap();
            all.extend(m.samples.into_iter().flatten());
        }
        let whole = summarize(all.iter());
        assert_eq!(streamed.samples, whole.samples);
        assert!(rel(streamed.mean_iso_accel_zero, whole.mean_iso_accel_zero) < 1e-12);
        assert!(rel(streamed.global_cost.unwrap(), whole.global_cost.unwrap()) < 1e-12);
    }

    #[test]
    fn a_summary_of_three_joints_covers_the_whole_box() {
        // A finding of the spatial review: the 3R arm's figures sampled q1 and q2 with q3 at 0. Now the box, by
        // quasi-random sampling: against a plain 16³ midpoint grid of the same box, with
        // the third joint's range moved off 0 (the old sampling would have left the box).
        let mut d = crate::preset("planar-3r-orientation").unwrap();
        let mut ws = d.workspace.clone().unwrap_or_default();
        ws.joint_ranges = vec![[-1.2, 1.2], [0.3, 2.0], [0.8, 2.2]];
        d.workspace = Some(ws);
        let a = Arm::try_new(&d).unwrap();
        let s = summary(&a, Space::Joint, [64, 64]).unwrap();
        assert_eq!(s.samples, 4096);
        let k = 16;
        let (mut r0, mut rv, mut count) = (0.0, 0.0, 0.0);
        let r = a.workspace().joint_ranges();
        let mid =
            |j: usize, i: usize| r[j].min + (i as f64 + 0.5) * (r[j].max - r[j].min) / k as f64;
        for i in 0..k {
            for j in 0..k {
                for l in 0..k {
                    let smp = sample(&a, &[mid(0, i), mid(1, j), mid(2, l)]).unwrap();
                    r0 += smp.iso_accel_zero;
                    rv += smp.iso_accel_max_speed;
                    count += 1.0;
                }
            }
        }
        let (r0, rv) = (r0 / count, rv / count);
        assert!(
            (s.mean_iso_accel_zero - r0).abs() < 0.01 * r0,
            "{} vs {r0}",
            s.mean_iso_accel_zero
        );
        assert!(
            (s.mean_iso_accel_max_speed - rv).abs() < 0.02 * rv,
            "{} vs {rv}",
            s.mean_iso_accel_max_speed
        );
        // It is the sampling module's estimate, reproducible run to run.
        let direct =
            crate::workspace::sampling::box_summary(r, 4096, BOX_SEED, |q, _| sample(&a, q))
                .unwrap();
        assert_eq!(direct.mean_iso_accel_zero, s.mean_iso_accel_zero);
        assert_eq!(summary(&a, Space::Joint, [64, 64]).unwrap(), s);
    }

    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    #[test]
    fn one_thread_and_many_threads_give_the_same_summary_bit_for_bit() {
        let a = arm("khatib-burdick-1986-initial");
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        for space in [Space::Joint, Space::Cartesian] {
            let many = summary(&a, space, [61, 45]).unwrap();
            let one = pool.install(|| summary(&a, space, [61, 45])).unwrap();
            assert_eq!(one, many, "{space:?}");
        }
        let many = cartesian_summary_by_joint_quadrature(&a, [33, 50]).unwrap();
        let one = pool
            .install(|| cartesian_summary_by_joint_quadrature(&a, [33, 50]))
            .unwrap();
        assert_eq!(one, many);
    }

    #[test]
    fn joint_quadrature_agrees_with_the_cartesian_grid() {
        for name in [
            "khatib-burdick-1986-initial",
            "khatib-burdick-1986-optimized",
        ] {
            let a = arm(name);
            let grid = summary(&a, Space::Cartesian, [256, 256]).unwrap();
            let quad = cartesian_summary_by_joint_quadrature(&a, [128, 128]).unwrap();
            let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
            // Two discretisations of one integral: the averages agree to 0.01 % here (1e-3
            // asserted); the cost's integrand is steep where w(q) rises from the singular
            // band, so there they differ by a few per cent (5 % asserted).
            assert!(
                rel(quad.mean_iso_accel_zero, grid.mean_iso_accel_zero) < 1e-3,
                "{name}"
            );
            assert!(
                rel(quad.mean_iso_accel_max_speed, grid.mean_iso_accel_max_speed) < 1e-3,
                "{name}"
            );
            assert!(
                rel(quad.global_cost.unwrap(), grid.global_cost.unwrap()) < 0.05,
                "{name}"
            );
        }
    }

    #[test]
    fn the_box_outline_is_the_image_of_the_box_edges() {
        // The paper's box: q1 in [−π/2, π/2], q2 in [0, π], unit links of 0.5 m.
        let a = arm("khatib-burdick-1986-initial");
        let edges = box_outline(&a, 33);
        assert_eq!(edges.len(), 4);
        // q1 = −π/2, q2 = 0: the arm straight down, the tool at (0, −1).
        let p = edges[0][0];
        assert!(p[0].abs() < 1e-12 && (p[1] + 1.0).abs() < 1e-12, "{p:?}");
        // Corners meet: the end of a q1 edge is the start or end of a q2 edge.
        for e in &edges[..2] {
            for corner in [e[0], e[32]] {
                assert!(edges[2..].iter().any(|f| [f[0], f[32]]
                    .iter()
                    .any(|c| (c[0] - corner[0]).hypot(c[1] - corner[1]) < 1e-12)));
            }
        }
        let mut full = preset("khatib-burdick-1986-initial").unwrap();
        full.workspace = None;
        assert!(
            box_outline(&Arm::try_new(&full).unwrap(), 33).is_empty(),
            "full turns have no edge"
        );
    }

    #[test]
    fn overview_configurations_cover_the_reachable_square_or_a_full_turn() {
        // A usability finding: the overview drew polytopes outside the workspace box. With the
        // paper's box (q2 in [0, π]) a negative elbow is outside: the cells take the
        // positive one, and every configuration is inside the box.
        let paper = arm("khatib-burdick-1986-initial");
        let boxed = overview_configurations(&paper, 7, &[0.3, -1.2]);
        assert!(!boxed.is_empty());
        assert!(boxed.iter().all(|q| inside_box(&paper, q)), "{boxed:?}");
        let mut full = preset("khatib-burdick-1986-initial").unwrap();
        full.workspace = None;
        let a = Arm::try_new(&full).unwrap();
        let configs = overview_configurations(&a, 7, &[0.3, -1.2]);
        // Cell centres (±1/7, ±3/7, ±5/7, 0 and ±6/7 ...) inside the unit disc: 37 of 49.
        let inside = (0..49)
            .filter(|k| {
                let c = |i: usize| -1.0 + (i as f64 + 0.5) * 2.0 / 7.0;
                c(k % 7).hypot(c(k / 7)) <= 1.0
            })
            .count();
        assert_eq!(configs.len(), inside);
        for q in &configs {
            assert!(q[1] <= 0.0, "the elbow of the given q");
            let t = forward(&a, q).tool_in_base();
            let on_grid = |v: f64| {
                ((v + 1.0) * 3.5 - 0.5).fract().abs() < 1e-9
                    || ((v + 1.0) * 3.5 - 0.5).fract().abs() > 1.0 - 1e-9
            };
            assert!(on_grid(t[0]) && on_grid(t[1]), "{t:?}");
        }
        let three = arm("planar-3r-orientation");
        let configs = overview_configurations(&three, 5, &[0.0, 0.0, -0.6]);
        assert_eq!(configs.len(), 25);
        assert!(configs.iter().all(|q| q[2] == -0.6));
        assert!(
            (configs[6][0] - (-std::f64::consts::PI + 1.5 * std::f64::consts::TAU / 5.0)).abs()
                < 1e-12
        );
        let mut one = preset("khatib-burdick-1986-initial").unwrap();
        one.links.truncate(1);
        one.workspace = None;
        let one = Arm::try_new(&one).unwrap();
        assert_eq!(overview_configurations(&one, 7, &[0.0]).len(), 7);
    }

    #[test]
    fn weight_is_zero_at_singularity_and_edges() {
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        d.workspace = Some(crate::model::planar::WorkspaceSpec {
            joint_ranges: vec![[-1.0, 1.0], [-2.0, 2.0]],
            ..Default::default()
        });
        let a = Arm::try_new(&d).unwrap();
        assert_eq!(sample(&a, &[0.2, 0.0]).unwrap().weight, 0.0);
        assert_eq!(sample(&a, &[-1.0, 1.0]).unwrap().weight, 0.0);
        assert!((sample(&a, &[0.0, 1.5]).unwrap().weight - 1.0).abs() < 1e-15);
        let mid = sample(&a, &[0.95, 1.5]).unwrap().weight;
        assert!(mid > 0.0 && mid < 1.0);
    }

    #[test]
    fn bad_requests_are_errors() {
        let a = arm("planar-3r-orientation");
        assert!(map(&a, &MapRequest::joint(0, 4)).is_err());
        assert!(map(&a, &MapRequest::cartesian(4, 4, Elbow::Positive)).is_err());
        let mut r = MapRequest::joint(4, 4);
        r.axes = [1, 1];
        assert!(map(&a, &r).is_err());
        r.axes = [0, 5];
        assert!(map(&a, &r).is_err());
    }
}
