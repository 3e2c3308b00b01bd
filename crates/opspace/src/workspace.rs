//! Workspace maps and averages: the figures of one configuration over a joint-space
//! grid or a Cartesian grid, the workspace averages ā0 and āv (section 6) and the
//! global cost of eq. 27.
//!
//! # The weight w(q) of eq. 27
//! w(q) = S(ι(q)/ι₀) · Π_i S((q_i − q_i,min)/δ) · S((q_i,max − q_i)/δ), where
//! S(t) = 3t² − 2t³ on [0, 1] (0 below, 1 above) is the C¹ smoothstep, ι(q) = σ_min/σ_max
//! of WJ is the kinematic isotropy (0 at a singularity), ι₀ is
//! `workspace.singularity_margin` and δ is `workspace.edge_margin` (rad). Periodic
//! ranges (a full turn) have no edge factor.
//!
//! # The global cost
//! `global_cost` = Σ_k C(q_k) w(q_k) / Σ_k w(q_k) over the midpoints q_k of a uniform
//! joint-space grid: the midpoint rule for eq. 27's ∫ C w dq, divided by ∫ w dq so that it
//! reads in the units of C (s²/m) whatever the box size.

use serde::Serialize;

use crate::analysis::{analyze, Sample};
use crate::design::{Arm, JointRange};
use crate::error::DesignError;
use crate::kinematics::{forward, inverse_two_link_with_trig, Elbow};
use crate::two_link::TwoLink;

/// The C¹ smoothstep S(t) = 3t² − 2t³ clamped to [0, 1].
#[must_use]
pub fn smoothstep(t: f64) -> f64 {
    if t <= 0.0 {
        0.0
    } else if t >= 1.0 {
        1.0
    } else {
        t * t * (3.0 - 2.0 * t)
    }
}

/// The joint-range part of w(q): Π_i S((q_i − min_i)/δ) S((max_i − q_i)/δ).
#[must_use]
pub fn edge_weight(arm: &Arm, q: &[f64]) -> f64 {
    let delta = arm.edge_margin();
    arm.joint_ranges()
        .iter()
        .zip(q)
        .map(|(r, &qi)| range_weight(r, qi, delta))
        .product()
}

fn range_weight(r: &JointRange, q: f64, delta: f64) -> f64 {
    if r.is_periodic() {
        return 1.0;
    }
    if q < r.min || q > r.max {
        return 0.0;
    }
    if delta == 0.0 {
        return 1.0;
    }
    smoothstep((q - r.min) / delta) * smoothstep((r.max - q) / delta)
}

/// w(q) of eq. 27, given the kinematic isotropy ι(q) at q.
#[must_use]
pub fn relaxation_weight(arm: &Arm, q: &[f64], kinematic_isotropy: f64) -> f64 {
    edge_weight(arm, q) * smoothstep(kinematic_isotropy / arm.singularity_margin())
}

/// Where a map samples the arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Space {
    /// A grid over two joints of the workspace box, the others held fixed.
    Joint,
    /// A grid over the tool's (x, y) square of side 2·reach (n = 2 only).
    Cartesian,
}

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
                field: format!("grid.{axis}"),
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

/// The figures of one configuration, on the two-link fast path where it applies.
///
/// # Errors
/// As [`analyze`].
pub fn sample(arm: &Arm, q: &[f64]) -> Result<Sample, DesignError> {
    if let (Some(tl), [q1, q2]) = (TwoLink::new(arm), q) {
        arm.check_joint_vector("q", q)?;
        return tl.sample_at([*q1, *q2], edge_weight(arm, q));
    }
    analyze(arm, q, &[]).map(|a| Sample::from(&a))
}

/// Computes a map.
///
/// # Errors
/// [`DesignError::OutOfRange`] for a resolution of 0 or above [`MAX_RESOLUTION`], or a joint
/// axis that does not exist; [`DesignError::Unsupported`] for a Cartesian map with n ≠ 2;
/// [`DesignError::Length`] for a `base_q` of the wrong length; the errors of [`analyze`].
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

fn joint_map(
    arm: &Arm,
    req: &MapRequest,
    reuse: &mut Vec<Option<Sample>>,
) -> Result<Map, DesignError> {
    let n = arm.dof();
    let [nx, ny] = req.resolution;
    let mut base = if req.base_q.is_empty() {
        vec![0.0; n]
    } else {
        arm.check_joint_vector("base_q", &req.base_q)?;
        req.base_q.clone()
    };
    let ax = req.axes[0];
    let ay = if n == 1 { 0 } else { req.axes[1] };
    for (name, &a) in [("axes[0]", &ax), ("axes[1]", &ay)] {
        if a >= n {
            return Err(DesignError::OutOfRange {
                field: name.to_owned(),
                value: a as f64,
                min: 0.0,
                max: (n - 1) as f64,
            });
        }
    }
    if n > 1 && ax == ay {
        return Err(DesignError::Unsupported {
            field: "axes".to_owned(),
            reason: "the two map axes must be different joints".to_owned(),
        });
    }
    let ranges = arm.joint_ranges();
    let x = midpoints(ranges[ax].min, ranges[ax].max, nx);
    let y = if n == 1 {
        vec![base[0]]
    } else {
        midpoints(ranges[ay].min, ranges[ay].max, ny)
    };
    let ny = y.len();
    let fast = TwoLink::new(arm).filter(|_| ax == 0 && ay == 1);
    // Per-column trigonometry and edge weights, shared by every row.
    let x_trig: Vec<(f64, f64, f64)> = x
        .iter()
        .map(|&q1| {
            let (s1, c1) = q1.sin_cos();
            (c1, s1, range_weight(&ranges[ax], q1, arm.edge_margin()))
        })
        .collect();
    let samples: Vec<Option<Sample>> = if let Some(tl) = &fast {
        // The fast path cannot fail. Per-row constants first, then every cell is written
        // once, straight into the reused storage.
        let columns: Vec<(crate::two_link::Column, f64)> = y
            .iter()
            .map(|&q2| {
                let (s2, c2) = q2.sin_cos();
                (
                    tl.column(c2, s2),
                    range_weight(&ranges[1], q2, arm.edge_margin()),
                )
            })
            .collect();
        for (col, _) in &columns {
            col.check()?;
        }
        let mut out = std::mem::take(reuse);
        if out.len() == nx * ny || parallel() {
            // Overwrite in place, row by row: no allocation when the size is unchanged.
            out.resize(nx * ny, None);
            fill_rows(&mut out, nx, |iy, row| {
                let (col, wy) = &columns[iy];
                tl.fill_row(col, &x_trig, *wy, row);
            });
        } else {
            // Fresh storage on one thread: append, so each cell is written once.
            out.clear();
            out.reserve_exact(nx * ny);
            for (col, wy) in &columns {
                tl.row_with(col, &x_trig, *wy, |s| out.push(Some(s)));
            }
        }
        out
    } else {
        let rows_out: Result<Vec<Vec<Sample>>, DesignError> = rows(ny, |iy| {
            let mut q = base.clone();
            x.iter()
                .map(|&qx| {
                    q[ax] = qx;
                    if n > 1 {
                        q[ay] = y[iy];
                    }
                    analyze(arm, &q, &[]).map(|a| Sample::from(&a))
                })
                .collect()
        })
        .into_iter()
        .collect();
        rows_out?.into_iter().flatten().map(Some).collect()
    };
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

fn require_two_link(arm: &Arm) -> Result<(TwoLink, f64, f64), DesignError> {
    let tl = TwoLink::new(arm).ok_or_else(|| DesignError::Unsupported {
        field: "space".to_owned(),
        reason: "Cartesian sampling needs a two-link arm with an (x, y) task".to_owned(),
    })?;
    Ok((tl, arm.links()[0].length, arm.links()[1].length))
}

fn inside_box(arm: &Arm, q: &[f64]) -> bool {
    arm.joint_ranges()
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
    let q = sol.q;
    inside_box(arm, &q).then(|| {
        let col = tl.column(sol.c2_s2.0, sol.c2_s2.1);
        let (c1, s1) = sol.c1_s1;
        let sample = col
            .check()
            .map(|()| tl.sample(&col, c1, s1, edge_weight(arm, &q)));
        (sample, q)
    })
}

fn cartesian_map(arm: &Arm, req: &MapRequest) -> Result<Map, DesignError> {
    let (tl, l1, l2) = require_two_link(arm)?;
    let reach = l1 + l2;
    let [nx, ny] = req.resolution;
    let x = midpoints(-reach, reach, nx);
    let y = midpoints(-reach, reach, ny);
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
    /// Number of configurations averaged.
    pub samples: usize,
}

/// Running sums of [`summarize`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Sums {
    n: usize,
    r0: f64,
    rv: f64,
    cw: f64,
    w: f64,
}

impl Sums {
    fn add(&mut self, s: &Sample) {
        self.n += 1;
        self.r0 += s.iso_accel_zero;
        self.rv += s.iso_accel_max_speed;
        if s.weight > 0.0 {
            self.cw += s.local_cost * s.weight;
            self.w += s.weight;
        }
    }

    fn summary(&self) -> Summary {
        let count = self.n.max(1) as f64;
        Summary {
            mean_iso_accel_zero: self.r0 / count,
            mean_iso_accel_max_speed: self.rv / count,
            global_cost: (self.w > 0.0).then(|| self.cw / self.w),
            samples: self.n,
        }
    }
}

/// Summarises samples: plain means of r0 and rv, w-weighted mean of C.
#[must_use]
pub fn summarize<'a>(samples: impl IntoIterator<Item = &'a Sample>) -> Summary {
    let mut sums = Sums::default();
    for s in samples {
        sums.add(s);
    }
    sums.summary()
}

/// [`summary`]`(arm, Space::Cartesian, resolution)` computed a few grid rows at a time, so
/// that an interactive caller can spread it over frames. The cells, and the order their
/// samples are summed in, are the same: the result is identical, bit for bit.
#[derive(Debug, Clone)]
pub struct CartesianSummary {
    arm: Arm,
    x: Vec<f64>,
    y: Vec<f64>,
    /// Rows done: the positive elbow's `0..ny`, then the negative elbow's.
    row: usize,
    sums: Sums,
}

impl CartesianSummary {
    /// Starts the summary of `arm` over a `resolution` Cartesian grid.
    ///
    /// # Errors
    /// As [`summary`]: a two-link arm with an (x, y) task, a resolution in range.
    pub fn new(arm: &Arm, resolution: [usize; 2]) -> Result<Self, DesignError> {
        check_resolution(resolution)?;
        let (_, l1, l2) = require_two_link(arm)?;
        let reach = l1 + l2;
        Ok(Self {
            arm: arm.clone(),
            x: midpoints(-reach, reach, resolution[0]),
            y: midpoints(-reach, reach, resolution[1]),
            row: 0,
            sums: Sums::default(),
        })
    }

    /// Computes up to `rows` more grid rows; returns whether the summary is complete.
    ///
    /// # Errors
    /// As [`summary`].
    pub fn advance(&mut self, rows: usize) -> Result<bool, DesignError> {
        let (tl, l1, l2) = require_two_link(&self.arm)?;
        let ny = self.y.len();
        let end = self.row.saturating_add(rows).min(2 * ny);
        for row in self.row..end {
            let (elbow, py) = if row < ny {
                (Elbow::Positive, self.y[row])
            } else {
                (Elbow::Negative, self.y[row - ny])
            };
            for &px in &self.x {
                if let Some((sample, _)) = cartesian_cell(&self.arm, &tl, l1, l2, [px, py], elbow) {
                    self.sums.add(&sample?);
                }
            }
        }
        self.row = end;
        Ok(self.is_complete())
    }

    /// Whether every row is done.
    #[must_use]
    pub fn is_complete(&self) -> bool {
        self.row == 2 * self.y.len()
    }

    /// The fraction of rows done, in [0, 1].
    #[must_use]
    pub fn progress(&self) -> f64 {
        self.row as f64 / (2 * self.y.len()).max(1) as f64
    }

    /// The summary, once complete.
    #[must_use]
    pub fn summary(&self) -> Option<Summary> {
        self.is_complete().then(|| self.sums.summary())
    }
}

/// The workspace summary over a joint grid (every configuration of the box) or a
/// Cartesian grid (every reachable grid point, both elbows where they lie in the box).
///
/// # Errors
/// As [`map`].
pub fn summary(arm: &Arm, space: Space, resolution: [usize; 2]) -> Result<Summary, DesignError> {
    match space {
        Space::Joint => {
            let m = map(arm, &MapRequest::joint(resolution[0], resolution[1]))?;
            Ok(summarize(m.samples.iter().flatten()))
        }
        Space::Cartesian => {
            check_resolution(resolution)?;
            let mut all = Vec::new();
            for elbow in [Elbow::Positive, Elbow::Negative] {
                let m = cartesian_map(
                    arm,
                    &MapRequest::cartesian(resolution[0], resolution[1], elbow),
                )?;
                all.extend(m.samples.into_iter().flatten());
            }
            Ok(summarize(all.iter()))
        }
    }
}

/// The averages of [`summary`]`(arm, Space::Cartesian, …)` by a change of variables:
/// over each elbow branch dA = l1 l2 |sin q2| dq1 dq2, so the area averages of r0, rv and
/// of C w are the |sin q2|-weighted means over a joint grid of the box. It is the same
/// integral as the Cartesian grid's (they differ by discretisation only) at the joint
/// kernel's speed: the explorer shows it while a slider is being dragged.
///
/// # Errors
/// As [`map`]; [`DesignError::Unsupported`] unless the arm has two links and an (x, y) task.
pub fn cartesian_summary_by_joint_quadrature(
    arm: &Arm,
    resolution: [usize; 2],
) -> Result<Summary, DesignError> {
    require_two_link(arm)?;
    let m = map(arm, &MapRequest::joint(resolution[0], resolution[1]))?;
    let nx = m.x.len();
    let (mut area, mut r0, mut rv, mut cw, mut w) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, s) in m.samples.iter().enumerate() {
        let Some(s) = s else { continue };
        let da = m.y[k / nx].sin().abs();
        area += da;
        r0 += s.iso_accel_zero * da;
        rv += s.iso_accel_max_speed * da;
        if s.weight > 0.0 {
            cw += s.local_cost * s.weight * da;
            w += s.weight * da;
        }
    }
    let area = if area > 0.0 { area } else { 1.0 };
    Ok(Summary {
        mean_iso_accel_zero: r0 / area,
        mean_iso_accel_max_speed: rv / area,
        global_cost: (w > 0.0).then(|| cw / w),
        samples: m.samples.len(),
    })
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
    use crate::design::preset;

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
        three.task = crate::design::TaskSpec::default();
        let three = Arm::try_new(&three).unwrap();
        assert!(CartesianSummary::new(&three, [8, 8]).is_err());
        assert!(CartesianSummary::new(&arm("khatib-burdick-1986-initial"), [0, 8]).is_err());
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
    fn weight_is_zero_at_singularity_and_edges() {
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        d.workspace = Some(crate::design::WorkspaceSpec {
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
