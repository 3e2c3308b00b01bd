//! Where in space an arm is strong: a Cartesian capability map. The tool positions of the
//! summaries' quasi-random configurations of the joint box ([`BoxSequence`]) are binned into
//! voxels; each voxel keeps how many configurations reach it (its reachability) and, for
//! each figure of [`CAPABILITY_FIGURES`], the best, the mean and the worst over them. A
//! redundant arm reaches a point in a continuum of configurations: the best is what a
//! planner could choose, the worst what an unlucky one gets. The configuration of the best
//! r0 is kept too (by its index in the sequence), so that a viewer can move the arm there.
//!
//! # Determinism and merging
//! The configurations are taken in blocks of [`BLOCK`] in sequence order; a block's samples
//! are folded per voxel in order, and the blocks' partial statistics are added to the map
//! in block order, whatever the number of threads. Count, minimum, maximum and the best
//! configuration merge exactly; the mean's sum is a sum of block sums, so the map of two
//! halves merged equals the whole to rounding (the tests hold it to 1e-12 relative).
//!
//! Memory is O(voxels): [`MAX_VOXELS`] voxels of about 160 bytes at most.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::analysis::figure::{Figure, Sample};
use crate::analysis::kernel::chain_figures_and_tool;
use crate::dynamics::chain::Kinematics;
use crate::dynamics::chain::ProductTables;
use crate::dynamics::kinematics::Elbow;
use crate::error::DesignError;
use crate::model::chain::SerialChain;
use crate::model::document::AnyDesign;
use crate::model::planar::Arm;
use crate::workspace::sampling::{BoxSequence, MAX_SAMPLES};
use crate::workspace::TwoLinkPoints;

/// The figures a capability map keeps per voxel, in its files' order.
pub const CAPABILITY_FIGURES: [Figure; 6] = [
    Figure::IsoAccelZero,
    Figure::IsoAccelMaxSpeed,
    Figure::IsoForce,
    Figure::NormEZero,
    Figure::CondEZero,
    Figure::LocalCost,
];

/// How many figures a voxel keeps.
const F: usize = CAPABILITY_FIGURES.len();

/// The largest number of voxels of one map (about 170 MB at the cap).
pub const MAX_VOXELS: usize = 1 << 20;

/// Configurations per block: the unit of work of a thread and of the sums' order.
pub const BLOCK: usize = 4096;

/// The approach directions of the orientation index: a Fibonacci sphere of this many
/// points, a voxel keeping which of them the tool's z axis came nearest to (Zacharias'
/// reachability index: the share reached).
pub const DIRECTIONS: usize = 64;

/// The unit vectors of the Fibonacci sphere of [`DIRECTIONS`] points (z from near +1 to
/// near −1, the golden angle between neighbours).
#[must_use]
pub fn approach_directions() -> [DVec3; DIRECTIONS] {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    std::array::from_fn(|k| {
        let z = 1.0 - (2.0 * k as f64 + 1.0) / DIRECTIONS as f64;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let phi = golden * k as f64;
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

/// The approach direction nearest to `axis` (the largest dot product; the first of
/// equals).
#[must_use]
pub fn nearest_direction(directions: &[DVec3; DIRECTIONS], axis: DVec3) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for (k, d) in directions.iter().enumerate() {
        let c = d.dot(axis);
        if c > best.1 {
            best = (k, c);
        }
    }
    best.0
}

/// How fine the grid is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Resolution {
    /// The voxel edge (m).
    Edge(f64),
    /// Cells along the longest side of the bounding box.
    Cells(usize),
}

/// A grid of cubic voxels: `dims` of them from the corner `min` (m, base frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VoxelGrid {
    /// The corner with the smallest coordinates (m).
    pub min: [f64; 3],
    /// The voxel edge (m).
    pub edge: f64,
    /// Voxels along x, y and z.
    pub dims: [usize; 3],
}

impl VoxelGrid {
    /// The grid of voxels of `resolution` around the box `[lo, hi]` (m), centred on it.
    ///
    /// # Errors
    /// [`DesignError::OutOfRange`] for a voxel edge or a cell count out of range (field
    /// `voxel` or `cells`), [`DesignError::Invalid`] for more than [`MAX_VOXELS`] voxels.
    pub fn around(lo: DVec3, hi: DVec3, resolution: Resolution) -> Result<Self, DesignError> {
        let extent = hi - lo;
        let edge = match resolution {
            Resolution::Edge(e) => {
                crate::error::within(|| "voxel".into(), e, crate::error::Bounds::new(1e-4, 1e3))?
            }
            Resolution::Cells(c) => {
                if c == 0 || c > 1024 {
                    return Err(DesignError::OutOfRange {
                        field: "cells".into(),
                        value: c as f64,
                        min: 1.0,
                        max: 1024.0,
                    });
                }
                (extent.max_element() / c as f64).max(1e-4)
            }
        };
        let dims = extent
            .to_array()
            .map(|x| ((x / edge).ceil() as usize).max(1));
        let total = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
        if total.is_none_or(|t| t > MAX_VOXELS) {
            return Err(DesignError::Invalid {
                field: "voxel".into(),
                reason: format!(
                    "{} × {} × {} voxels of {edge} m: a map holds at most {MAX_VOXELS}; give a larger voxel",
                    dims[0], dims[1], dims[2]
                ),
            });
        }
        let centre = (lo + hi) * 0.5;
        let size = DVec3::new(dims[0] as f64, dims[1] as f64, dims[2] as f64) * edge;
        Ok(Self {
            min: (centre - size * 0.5).to_array(),
            edge,
            dims,
        })
    }

    /// How many voxels.
    #[must_use]
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// Whether the grid has no voxel (never, for a grid made by [`VoxelGrid::around`]).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The voxel (ix, iy, iz) holding `p`, `None` outside.
    #[must_use]
    pub fn cell_of(&self, p: DVec3) -> Option<[usize; 3]> {
        let mut cell = [0; 3];
        for a in 0..3 {
            let u = ((p[a] - self.min[a]) / self.edge).floor();
            if !(u >= 0.0 && u < self.dims[a] as f64) {
                return None;
            }
            cell[a] = u as usize;
        }
        Some(cell)
    }

    /// The index of voxel (ix, iy, iz): x fastest, then y, then z.
    #[must_use]
    pub fn index(&self, [ix, iy, iz]: [usize; 3]) -> usize {
        (iz * self.dims[1] + iy) * self.dims[0] + ix
    }

    /// The centre of voxel (ix, iy, iz) (m).
    #[must_use]
    pub fn centre(&self, cell: [usize; 3]) -> [f64; 3] {
        std::array::from_fn(|a| self.min[a] + (cell[a] as f64 + 0.5) * self.edge)
    }

    /// Where the grid starts and ends along `axis` (0 x, 1 y, 2 z; m).
    #[must_use]
    pub fn extent(&self, axis: usize) -> (f64, f64) {
        let lo = self.min[axis];
        (lo, lo + self.dims[axis] as f64 * self.edge)
    }

    /// The voxel of index `i`.
    #[must_use]
    pub fn cell(&self, i: usize) -> [usize; 3] {
        let [nx, ny, _] = self.dims;
        [i % nx, (i / nx) % ny, i / (nx * ny)]
    }
}

/// One figure over the configurations that reach a voxel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stat {
    /// The smallest value.
    pub min: f64,
    /// The largest value.
    pub max: f64,
    /// The sum, for the mean.
    pub sum: f64,
}

impl Stat {
    const EMPTY: Self = Self {
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
        sum: 0.0,
    };

    fn add(&mut self, v: f64) {
        self.min = self.min.min(v);
        self.max = self.max.max(v);
        self.sum += v;
    }

    fn merge(&mut self, o: &Self) {
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
        self.sum += o.sum;
    }
}

/// What a voxel holds.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Voxel {
    count: u32,
    stats: [Stat; F],
    /// The sequence index of the configuration with the best r0 (the first of equals).
    best: usize,
    /// Bit k: some configuration's tool z axis was nearest to approach direction k.
    directions: u64,
}

impl Voxel {
    const EMPTY: Self = Self {
        count: 0,
        stats: [Stat::EMPTY; F],
        best: usize::MAX,
        directions: 0,
    };

    fn add(&mut self, index: usize, values: &[f64; F], direction: usize) {
        self.directions |= 1 << direction;
        if self.count == 0 || values[0] > self.stats[0].max {
            self.best = index;
        }
        self.count += 1;
        for (s, &v) in self.stats.iter_mut().zip(values) {
            s.add(v);
        }
    }

    fn merge(&mut self, o: &Self) {
        if o.count == 0 {
            return;
        }
        let better = self.count == 0
            || o.stats[0].max > self.stats[0].max
            || (o.stats[0].max == self.stats[0].max && o.best < self.best);
        if better {
            self.best = o.best;
        }
        self.directions |= o.directions;
        self.count += o.count;
        for (s, t) in self.stats.iter_mut().zip(&o.stats) {
            s.merge(t);
        }
    }
}

/// What a map reports of one figure in one voxel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Statistic {
    /// The best over the configurations that reach the voxel.
    Best,
    /// Their mean.
    Mean,
    /// The worst.
    Worst,
    /// How many reach it.
    Count,
    /// The share of the [`DIRECTIONS`] approach directions of the tool reached in it (0 to
    /// 1): the orientation index.
    Orientation,
}

impl Statistic {
    /// Every statistic, in the order menus list them.
    pub const ALL: [Self; 5] = [
        Self::Best,
        Self::Mean,
        Self::Worst,
        Self::Count,
        Self::Orientation,
    ];

    /// The name on the command line and in files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Best => "best",
            Self::Mean => "mean",
            Self::Worst => "worst",
            Self::Count => "count",
            Self::Orientation => "orientation",
        }
    }

    /// The statistic named `name`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// A capability map: the grid and, per voxel, the count and each figure's statistics.
#[derive(Debug, Clone)]
pub struct CapabilityMap {
    /// The voxels.
    pub grid: VoxelGrid,
    /// Configurations taken.
    pub samples: usize,
    /// Configurations the analysis refused (a numerically singular mass matrix): counted in
    /// no voxel.
    pub refused: usize,
    /// Where the configurations come from.
    source: Source,
    dof: usize,
    voxels: Vec<Voxel>,
}

/// Where a map's configurations come from, and so how its best configurations are found
/// again.
#[derive(Debug, Clone)]
enum Source {
    /// The joint box's sequence: a voxel's best is an index in it.
    Sequence(BoxSequence),
    /// A two-link arm's closed form at each voxel centre, both elbows: a voxel's best is
    /// its elbow (0 positive, 1 negative).
    TwoLink(Box<Arm>),
}

const ELBOWS: [Elbow; 2] = [Elbow::Positive, Elbow::Negative];

/// A plane of voxels across a map: the voxels whose centres lie at one offset along one
/// axis, as a 2-D grid over the other two axes (in order: y, z across x; x, z across y;
/// x, y across z).
#[derive(Debug, Clone, PartialEq)]
pub struct Slice {
    /// The axis across which the slice is cut (0 x, 1 y, 2 z).
    pub axis: usize,
    /// The two axes the slice spans, in order.
    pub axes: [usize; 2],
    /// Where the slice's voxel centres lie along `axis` (m): the nearest to the asked offset.
    pub at: f64,
    /// Voxel centres along the first axis (m).
    pub x: Vec<f64>,
    /// Voxel centres along the second axis (m).
    pub y: Vec<f64>,
    /// The voxel index of cell (ix, iy), at `voxels[iy * x.len() + ix]`.
    pub voxels: Vec<usize>,
}

/// A request for a capability map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapabilityRequest {
    /// How fine.
    pub resolution: Resolution,
    /// How many configurations of the joint box (rounded up to whole blocks of [`BLOCK`]
    /// only by the caller's choice; exactly this many are taken).
    pub samples: usize,
    /// The seed of the sequence's rotations.
    pub seed: u64,
}

/// The bounding box (m) of the tool positions of configurations `range` of the joint box's
/// sequence seeded by `seed`: what [`CapabilityMap::plan`] puts its grid around, for a
/// caller that plans a range at a time (the explorer, within a frame's budget).
#[must_use]
pub fn tool_bounds_of(
    chain: &SerialChain,
    seed: u64,
    range: std::ops::Range<usize>,
) -> (DVec3, DVec3) {
    tool_bounds(
        chain,
        &BoxSequence::new(chain.workspace().joint_ranges(), seed),
        range,
    )
}

/// The bounding box (m) of the tool positions of configurations `range` of `sequence`.
fn tool_bounds(
    chain: &SerialChain,
    sequence: &BoxSequence,
    range: std::ops::Range<usize>,
) -> (DVec3, DVec3) {
    let mut q = vec![0.0; chain.dof()];
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    let mut cursor = sequence.cursor();
    for s in range {
        cursor.configuration(s, &mut q);
        let p = Kinematics::tool_point(chain, &q);
        lo = lo.min(p);
        hi = hi.max(p);
    }
    (lo, hi)
}

/// The voxels block `b` of `sequence` reaches and their statistics, in voxel order; the
/// number of configurations refused.
fn block(
    chain: &SerialChain,
    grid: &VoxelGrid,
    sequence: &BoxSequence,
    b: usize,
    range: &std::ops::Range<usize>,
) -> Result<(Vec<(usize, Voxel)>, usize), DesignError> {
    let mut q = vec![0.0; chain.dof()];
    let mut hits: Vec<(usize, usize, [f64; F], usize)> = Vec::with_capacity(BLOCK);
    let directions = approach_directions();
    let mut tables = ProductTables::default();
    let mut refused = 0;
    let mut cursor = sequence.cursor();
    for s in (b * BLOCK).max(range.start)..((b + 1) * BLOCK).min(range.end) {
        cursor.configuration(s, &mut q);
        let (sample, p, z) = match chain_figures_and_tool(chain, &q, &mut tables) {
            Ok(x) => x,
            // A numerically singular A(q): a configuration the analysis refuses.
            Err(DesignError::Unsupported { .. }) => {
                refused += 1;
                continue;
            }
            Err(e) => return Err(e),
        };
        if let Some(cell) = grid.cell_of(p) {
            let d = nearest_direction(&directions, z);
            hits.push((grid.index(cell), s, values(&sample), d));
        }
    }
    // By voxel, and within one by sequence index: the fold's order is the sequence's.
    hits.sort_by_key(|&(v, s, _, _)| (v, s));
    let mut out: Vec<(usize, Voxel)> = Vec::new();
    for (v, s, values, d) in hits {
        match out.last_mut() {
            Some((last, voxel)) if *last == v => voxel.add(s, &values, d),
            _ => {
                let mut voxel = Voxel::EMPTY;
                voxel.add(s, &values, d);
                out.push((v, voxel));
            }
        }
    }
    Ok((out, refused))
}

/// The kept figures of a sample, as maps plot them (κ capped, so that a rank-deficient
/// configuration has a number).
fn values(s: &Sample) -> [f64; F] {
    CAPABILITY_FIGURES.map(|f| f.plotted(s))
}

impl CapabilityMap {
    /// The map of a design: a two-link planar arm's by its closed form
    /// ([`CapabilityMap::closed_form`], over the square of its reach), any other arm's by
    /// sampling ([`CapabilityMap::build`]).
    ///
    /// # Errors
    /// As those two.
    pub fn of_design(design: &AnyDesign, request: &CapabilityRequest) -> Result<Self, DesignError> {
        match Self::closed_form(design, None, request.resolution) {
            Some(map) => map,
            None => Self::build(&design.chain()?, request),
        }
    }

    /// A two-link planar arm's map by its closed form ([`CapabilityMap::two_link`]) on
    /// `grid`, or without one on the square of its reach at `resolution`; `None` for any
    /// other arm (whose map is sampled) and for a planar design that is not valid.
    ///
    /// # Errors
    /// Inside the `Some`: those of [`VoxelGrid::around`].
    pub fn closed_form(
        design: &AnyDesign,
        grid: Option<VoxelGrid>,
        resolution: Resolution,
    ) -> Option<Result<Self, DesignError>> {
        let AnyDesign::Planar(d) = design else {
            return None;
        };
        let arm = Arm::try_new(d).ok()?;
        if !arm.is_two_link() || arm.has_orientation() {
            return None;
        }
        let r = arm.reach();
        let grid = match grid {
            Some(g) => Ok(g),
            None => VoxelGrid::around(DVec3::new(-r, -r, 0.0), DVec3::new(r, r, 0.0), resolution),
        };
        Some(grid.and_then(|g| Self::two_link(&arm, g)))
    }

    /// The map of a two-link planar arm on `grid` by its closed form: at each voxel centre
    /// (its z ignored) both elbows, each counted where it reaches the point inside the joint
    /// box, as the Cartesian map (Figs. 5, 6) computes them. A configuration reaches a
    /// voxel only at its centre here: the count is how many of the two elbows do.
    ///
    /// # Errors
    /// [`DesignError::Unsupported`] for an arm that is not two links with an (x, y) task.
    pub fn two_link(arm: &Arm, grid: VoxelGrid) -> Result<Self, DesignError> {
        let points = TwoLinkPoints::new(arm)?;
        // A planar arm's tool z axis is the plane's normal: one approach direction.
        let up = nearest_direction(&approach_directions(), DVec3::Z);
        let mut voxels = vec![Voxel::EMPTY; grid.len()];
        let mut refused = 0;
        for (i, voxel) in voxels.iter_mut().enumerate() {
            let c = grid.centre(grid.cell(i));
            for (e, &elbow) in ELBOWS.iter().enumerate() {
                match points.at(arm, [c[0], c[1]], elbow) {
                    Some((Ok(sample), _)) => voxel.add(e, &values(&sample), up),
                    Some((Err(_), _)) => refused += 1,
                    None => {}
                }
            }
        }
        Ok(Self {
            grid,
            samples: 2 * grid.len(),
            refused,
            source: Source::TwoLink(Box::new(arm.clone())),
            dof: 2,
            voxels,
        })
    }

    /// An empty map on `grid` for configurations of `chain`'s joint box seeded by `seed`.
    #[must_use]
    pub fn empty(chain: &SerialChain, grid: VoxelGrid, seed: u64) -> Self {
        Self {
            grid,
            samples: 0,
            refused: 0,
            source: Source::Sequence(BoxSequence::new(chain.workspace().joint_ranges(), seed)),
            dof: chain.dof(),
            voxels: vec![Voxel::EMPTY; grid.len()],
        }
    }

    /// The map of `request` over `chain`'s joint box: the grid around the tool positions
    /// of all its configurations, then every configuration's figures binned (on every core
    /// natively, in blocks of [`BLOCK`]).
    ///
    /// # Errors
    /// [`DesignError::Invalid`] for no samples or more than [`MAX_SAMPLES`] (field
    /// `samples`); the errors of [`VoxelGrid::around`]; an analysis error other than a
    /// refused configuration.
    pub fn build(chain: &SerialChain, request: &CapabilityRequest) -> Result<Self, DesignError> {
        let mut map = Self::plan(chain, request)?;
        map.fill(chain, 0..request.samples)?;
        Ok(map)
    }

    /// The empty map of `request`: the grid around the tool positions of all its
    /// configurations (forward kinematics only), ready for [`CapabilityMap::fill`] a range at
    /// a time (a caller that reports progress fills it in ranges of whole blocks).
    ///
    /// # Errors
    /// As [`CapabilityMap::build`], but for the analysis errors.
    pub fn plan(chain: &SerialChain, request: &CapabilityRequest) -> Result<Self, DesignError> {
        let samples = request.samples;
        if samples == 0 || samples > MAX_SAMPLES {
            return Err(DesignError::Invalid {
                field: "samples".into(),
                reason: format!("must be between 1 and {MAX_SAMPLES}, got {samples}"),
            });
        }
        let sequence = BoxSequence::new(chain.workspace().joint_ranges(), request.seed);
        let blocks = samples.div_ceil(BLOCK);
        let bounds =
            |b: usize| tool_bounds(chain, &sequence, b * BLOCK..((b + 1) * BLOCK).min(samples));
        #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
        let all: Vec<(DVec3, DVec3)> = {
            use rayon::prelude::*;
            (0..blocks).into_par_iter().map(bounds).collect()
        };
        #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
        let all: Vec<(DVec3, DVec3)> = (0..blocks).map(bounds).collect();
        let (lo, hi) = all.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), (a, b)| (lo.min(*a), hi.max(*b)),
        );
        let grid = VoxelGrid::around(lo, hi, request.resolution)?;
        Ok(Self::empty(chain, grid, request.seed))
    }

    /// Bins configurations `range` of the sequence into the map, in blocks of [`BLOCK`]
    /// (configurations outside the grid are counted as taken and binned nowhere). Ranges
    /// that start and end on whole blocks give the sums of [`CapabilityMap::build`] bit for
    /// bit; others the same counts, extremes and best configurations, and the means to
    /// rounding.
    ///
    /// # Errors
    /// An analysis error other than a refused configuration; the map is then unchanged.
    pub fn fill(
        &mut self,
        chain: &SerialChain,
        range: std::ops::Range<usize>,
    ) -> Result<(), DesignError> {
        let first = range.start / BLOCK;
        let blocks = range.end.div_ceil(BLOCK).saturating_sub(first);
        let grid = self.grid;
        let Source::Sequence(sequence) = &self.source else {
            return Err(DesignError::Unsupported {
                field: "samples".into(),
                reason: "a two-link arm's map is its closed form at every voxel, not sampled"
                    .to_owned(),
            });
        };
        let one = |b: usize| block(chain, &grid, sequence, first + b, &range);
        #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
        let parts: Vec<_> = {
            use rayon::prelude::*;
            (0..blocks)
                .into_par_iter()
                .map(one)
                .collect::<Result<_, _>>()?
        };
        #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
        let parts: Vec<_> = (0..blocks).map(one).collect::<Result<_, _>>()?;
        for (voxels, refused) in parts {
            for (v, voxel) in voxels {
                self.voxels[v].merge(&voxel);
            }
            self.refused += refused;
        }
        self.samples += range.len();
        Ok(())
    }

    /// Adds `other`, a map of other configurations on the same grid and sequence.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] (field `grid`) for maps on different grids.
    pub fn merge(&mut self, other: &Self) -> Result<(), DesignError> {
        if other.grid != self.grid || other.dof != self.dof {
            return Err(DesignError::Invalid {
                field: "grid".into(),
                reason: "maps on different grids or of different arms do not merge".to_owned(),
            });
        }
        for (a, b) in self.voxels.iter_mut().zip(&other.voxels) {
            a.merge(b);
        }
        self.samples += other.samples;
        self.refused += other.refused;
        Ok(())
    }

    /// How many configurations reach voxel `i`.
    #[must_use]
    pub fn count(&self, i: usize) -> u32 {
        self.voxels.get(i).map_or(0, |v| v.count)
    }

    /// `statistic` of `figure` in voxel `i`; `None` where no configuration reaches it or
    /// the map keeps no such figure. The count is a number of configurations.
    #[must_use]
    pub fn value(&self, i: usize, figure: Figure, statistic: Statistic) -> Option<f64> {
        let v = self.voxels.get(i).filter(|v| v.count > 0)?;
        match statistic {
            Statistic::Count => return Some(f64::from(v.count)),
            Statistic::Orientation => {
                return Some(f64::from(v.directions.count_ones()) / DIRECTIONS as f64)
            }
            _ => {}
        }
        let s = v.stats[CAPABILITY_FIGURES.iter().position(|&f| f == figure)?];
        let (best, worst) = if figure.higher_is_better() {
            (s.max, s.min)
        } else {
            (s.min, s.max)
        };
        Some(match statistic {
            Statistic::Best => best,
            Statistic::Worst => worst,
            _ => s.sum / f64::from(v.count),
        })
    }

    /// The configuration of the best r0 in voxel `i` (rad or m), `None` where none reaches it.
    #[must_use]
    pub fn best_q(&self, i: usize) -> Option<Vec<f64>> {
        let v = self.voxels.get(i).filter(|v| v.count > 0)?;
        match &self.source {
            Source::Sequence(sequence) => {
                let mut q = vec![0.0; self.dof];
                sequence.configuration(v.best, &mut q);
                Some(q)
            }
            Source::TwoLink(arm) => {
                let c = self.grid.centre(self.grid.cell(i));
                let points = TwoLinkPoints::new(arm).ok()?;
                points
                    .at(arm, [c[0], c[1]], ELBOWS[v.best])
                    .map(|(_, q)| q.to_vec())
            }
        }
    }

    /// Whether the map is a two-link arm's closed form at each voxel centre (both elbows),
    /// not a sample of the joint box.
    #[must_use]
    pub fn is_closed_form(&self) -> bool {
        matches!(self.source, Source::TwoLink(_))
    }

    /// The joints of the arm the map is of.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The slice of voxels across `axis` (0 x, 1 y, 2 z) nearest to `offset` (m, clamped
    /// to the grid).
    ///
    /// # Errors
    /// [`DesignError::Invalid`] (field `slice`) for an axis other than 0, 1 or 2 or an
    /// offset that is not finite.
    pub fn slice(&self, axis: usize, offset: f64) -> Result<Slice, DesignError> {
        if axis > 2 || !offset.is_finite() {
            return Err(DesignError::Invalid {
                field: "slice".into(),
                reason: "give x=, y= or z= and a finite offset in metres".to_owned(),
            });
        }
        let g = &self.grid;
        let axes = match axis {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        };
        let k = ((offset - g.min[axis]) / g.edge - 0.5)
            .round()
            .clamp(0.0, (g.dims[axis] - 1) as f64) as usize;
        let centres = |a: usize| -> Vec<f64> {
            (0..g.dims[a])
                .map(|i| g.min[a] + (i as f64 + 0.5) * g.edge)
                .collect()
        };
        let (x, y) = (centres(axes[0]), centres(axes[1]));
        let mut voxels = Vec::with_capacity(x.len() * y.len());
        for iy in 0..y.len() {
            for ix in 0..x.len() {
                let mut cell = [0; 3];
                cell[axis] = k;
                cell[axes[0]] = ix;
                cell[axes[1]] = iy;
                voxels.push(g.index(cell));
            }
        }
        Ok(Slice {
            axis,
            axes,
            at: g.min[axis] + (k as f64 + 0.5) * g.edge,
            x,
            y,
            voxels,
        })
    }

    /// The number of voxels some configuration reaches.
    #[must_use]
    pub fn reached(&self) -> usize {
        self.voxels.iter().filter(|v| v.count > 0).count()
    }
    /// The map as a part, in bytes: its configurations and the voxels they reach with
    /// their statistics (not the empty ones). What a worker sends back, for
    /// [`CapabilityMap::absorb`] on the map it is a part of; little-endian, its grid and its
    /// arm's joint count first.
    #[must_use]
    pub fn to_part(&self) -> Vec<u8> {
        let reached = self.voxels.iter().enumerate().filter(|(_, v)| v.count > 0);
        encode_part(
            &self.grid,
            [self.dof, self.samples, self.refused, self.reached()],
            reached,
        )
    }

    /// The part that configurations `range` of `chain`'s joint box sequence seeded by
    /// `seed` fill on `grid`, as [`CapabilityMap::to_part`] would give it of a map filled
    /// with them ([`CapabilityMap::empty`], [`CapabilityMap::fill`]), bit for bit, but
    /// without a map of the whole grid: memory for the voxels the range reaches only. What
    /// a worker sends back.
    ///
    /// # Errors
    /// As [`CapabilityMap::fill`].
    pub fn part_of(
        chain: &SerialChain,
        grid: VoxelGrid,
        seed: u64,
        range: std::ops::Range<usize>,
    ) -> Result<Vec<u8>, DesignError> {
        let sequence = BoxSequence::new(chain.workspace().joint_ranges(), seed);
        let mut voxels: std::collections::BTreeMap<usize, Voxel> = Default::default();
        let mut refused = 0;
        let first = range.start / BLOCK;
        for b in first..range.end.div_ceil(BLOCK) {
            let (part, r) = block(chain, &grid, &sequence, b, &range)?;
            for (v, voxel) in part {
                voxels.entry(v).or_insert(Voxel::EMPTY).merge(&voxel);
            }
            refused += r;
        }
        Ok(encode_part(
            &grid,
            [chain.dof(), range.len(), refused, voxels.len()],
            voxels.iter().map(|(i, v)| (*i, v)),
        ))
    }

    /// Adds a part made by [`CapabilityMap::to_part`] of a map of other configurations on
    /// the same grid and arm, as [`CapabilityMap::merge`] adds the map itself.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] (field `part`) for bytes that are not such a part (cut short,
    /// another grid or arm, a voxel off the grid or twice); the map is then unchanged.
    pub fn absorb(&mut self, bytes: &[u8]) -> Result<(), DesignError> {
        let bad = |reason: &str| DesignError::Invalid {
            field: "part".into(),
            reason: reason.to_owned(),
        };
        if bytes.len() < PART_HEADER || &bytes[..PART_MAGIC.len()] != PART_MAGIC {
            return Err(bad("not a part of a capability map"));
        }
        let word = |k: usize| -> [u8; 8] {
            let at = PART_MAGIC.len() + 8 * k;
            let mut w = [0; 8];
            w.copy_from_slice(&bytes[at..at + 8]);
            w
        };
        let float = |k: usize| f64::from_le_bytes(word(k));
        let int = |k: usize| usize::try_from(u64::from_le_bytes(word(k))).unwrap_or(usize::MAX);
        let grid = VoxelGrid {
            min: [float(0), float(1), float(2)],
            edge: float(3),
            dims: [int(4), int(5), int(6)],
        };
        if grid != self.grid || int(7) != self.dof {
            return Err(bad("a part of a map on another grid or of another arm"));
        }
        if matches!(self.source, Source::TwoLink(_)) {
            return Err(bad("a two-link arm's closed form takes no parts"));
        }
        let (samples, refused, n) = (int(8), int(9), int(10));
        if Some(bytes.len()) != n.checked_mul(PART_VOXEL).map(|b| b + PART_HEADER) {
            return Err(bad("a part cut short or too long for its voxels"));
        }
        let mut voxels = Vec::with_capacity(n);
        for k in 0..n {
            let base = 11 + k * (PART_VOXEL / 8);
            let (i, best, count) = (int(base), int(base + 1), int(base + 2));
            let directions = u64::from_le_bytes(word(base + 3));
            let stats: [Stat; F] = std::array::from_fn(|f| Stat {
                min: float(base + 4 + 3 * f),
                max: float(base + 5 + 3 * f),
                sum: float(base + 6 + 3 * f),
            });
            let after_last = voxels.last().is_none_or(|&(last, _)| i > last);
            if i >= self.voxels.len() || !after_last {
                return Err(bad("a voxel off the grid or given twice"));
            }
            let Ok(count) = u32::try_from(count) else {
                return Err(bad("a voxel's count out of range"));
            };
            if count == 0 {
                return Err(bad("a part lists only reached voxels"));
            }
            voxels.push((
                i,
                Voxel {
                    count,
                    stats,
                    best,
                    directions,
                },
            ));
        }
        for (i, v) in &voxels {
            self.voxels[*i].merge(v);
        }
        self.samples += samples;
        self.refused += refused;
        Ok(())
    }
}

/// A part's bytes: the header (the grid; the joints, the configurations, the refused ones
/// and the voxels listed, in `counts`), then each listed voxel.
fn encode_part<'a>(
    grid: &VoxelGrid,
    counts: [usize; 4],
    voxels: impl Iterator<Item = (usize, &'a Voxel)>,
) -> Vec<u8> {
    let mut out = Vec::with_capacity(PART_HEADER + counts[3] * PART_VOXEL);
    out.extend_from_slice(PART_MAGIC);
    for x in grid.min.iter().chain([&grid.edge]) {
        out.extend_from_slice(&x.to_le_bytes());
    }
    for n in grid.dims.iter().chain(&counts) {
        out.extend_from_slice(&(*n as u64).to_le_bytes());
    }
    for (i, v) in voxels {
        out.extend_from_slice(&(i as u64).to_le_bytes());
        out.extend_from_slice(&(v.best as u64).to_le_bytes());
        out.extend_from_slice(&u64::from(v.count).to_le_bytes());
        out.extend_from_slice(&v.directions.to_le_bytes());
        for s in &v.stats {
            for x in [s.min, s.max, s.sum] {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
    }
    out
}

/// The bytes a part starts with ("opspace capability map part", version 2).
const PART_MAGIC: &[u8; 8] = b"OSCMAP02";
/// The header: the magic, the grid (4 floats, 3 counts), the joints, the configurations,
/// the refused ones and the voxels listed.
const PART_HEADER: usize = 8 + 8 * 11;
/// A listed voxel: its index, best configuration, count and approach directions, and each
/// figure's three sums.
const PART_VOXEL: usize = 8 * (4 + 3 * F);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::kernel::chain_figures;
    use crate::model::{chain_preset, ToolTask};

    fn panda() -> SerialChain {
        let mut d = chain_preset("franka-panda").unwrap();
        d.task = ToolTask::position();
        SerialChain::try_new(&d).unwrap()
    }

    /// Every voxel's count, best, mean and worst equal those of a plain loop that bins
    /// each configuration by its own forward kinematics and analysis.
    #[test]
    fn the_panda_map_equals_binning_by_a_plain_loop() {
        let chain = panda();
        let request = CapabilityRequest {
            resolution: Resolution::Edge(0.1),
            samples: 2000,
            seed: 7,
        };
        let map = CapabilityMap::build(&chain, &request).unwrap();
        let sequence = BoxSequence::new(chain.workspace().joint_ranges(), 7);
        let mut q = vec![0.0; 7];
        let mut bins: std::collections::BTreeMap<usize, Vec<(usize, Sample)>> = Default::default();
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for s in 0..2000 {
            sequence.configuration(s, &mut q);
            let p = Kinematics::of(&chain, &q).tool_in_base;
            lo = lo.min(p);
            hi = hi.max(p);
        }
        assert_eq!(
            map.grid,
            VoxelGrid::around(lo, hi, Resolution::Edge(0.1)).unwrap()
        );
        let directions = approach_directions();
        let mut reached_directions: std::collections::BTreeMap<
            usize,
            std::collections::BTreeSet<usize>,
        > = Default::default();
        for s in 0..2000 {
            sequence.configuration(s, &mut q);
            let p = Kinematics::of(&chain, &q).tool_in_base;
            let cell = map
                .grid
                .cell_of(p)
                .expect("every tool point is in the grid");
            bins.entry(map.grid.index(cell))
                .or_default()
                .push((s, chain_figures(&chain, &q).unwrap()));
            // The approach direction by the smallest angle (not the largest dot product).
            let z = Kinematics::of(&chain, &q).tool_rotation.z_axis;
            let nearest = directions
                .iter()
                .enumerate()
                .min_by(|a, b| a.1.angle_between(z).total_cmp(&b.1.angle_between(z)))
                .unwrap()
                .0;
            reached_directions
                .entry(map.grid.index(cell))
                .or_default()
                .insert(nearest);
        }
        for (&i, reached) in &reached_directions {
            assert_eq!(
                map.value(i, Figure::IsoAccelZero, Statistic::Orientation),
                Some(reached.len() as f64 / DIRECTIONS as f64)
            );
        }
        assert_eq!(map.reached(), bins.len());
        assert_eq!(map.samples, 2000);
        for (&i, hits) in &bins {
            assert_eq!(map.count(i) as usize, hits.len());
            for f in CAPABILITY_FIGURES {
                let vals: Vec<f64> = hits.iter().map(|(_, s)| f.plotted(s)).collect();
                let max = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let min = vals.iter().copied().fold(f64::INFINITY, f64::min);
                let mean = vals.iter().sum::<f64>() / vals.len() as f64;
                let (best, worst) = if f.higher_is_better() {
                    (max, min)
                } else {
                    (min, max)
                };
                assert_eq!(map.value(i, f, Statistic::Best), Some(best), "{f:?}");
                assert_eq!(map.value(i, f, Statistic::Worst), Some(worst), "{f:?}");
                let got = map.value(i, f, Statistic::Mean).unwrap();
                assert!(
                    (got - mean).abs() <= 1e-12 * mean.abs().max(1.0),
                    "{f:?}: {got} {mean}"
                );
            }
            // The best configuration is the first of those with the best r0, and its tool
            // lies in the voxel.
            let r0 = |s: &Sample| Figure::IsoAccelZero.plotted(s);
            let best = hits
                .iter()
                .fold(&hits[0], |b, h| if r0(&h.1) > r0(&b.1) { h } else { b });
            sequence.configuration(best.0, &mut q);
            assert_eq!(map.best_q(i), Some(q.clone()));
            let p = Kinematics::of(&chain, &q).tool_in_base;
            assert_eq!(map.grid.cell_of(p).map(|c| map.grid.index(c)), Some(i));
        }
        let empty = (0..map.grid.len()).find(|i| !bins.contains_key(i)).unwrap();
        assert_eq!(
            map.value(empty, Figure::IsoAccelZero, Statistic::Best),
            None
        );
        assert_eq!(map.best_q(empty), None);
    }

    /// The approach directions are unit vectors spread over the sphere: each is its own
    /// nearest, no two are closer than 0.3 rad (their spacing is about √(4π/64) = 0.44
    /// rad), and directions from all over the sphere reach every one of them.
    #[test]
    fn the_approach_directions_cover_the_sphere() {
        let d = approach_directions();
        for (k, a) in d.iter().enumerate() {
            assert!((a.length() - 1.0).abs() < 1e-12);
            assert_eq!(nearest_direction(&d, *a), k);
            for b in &d[k + 1..] {
                assert!(a.angle_between(*b) > 0.3, "{a} {b}");
            }
        }
        let mut seen = [false; DIRECTIONS];
        let sequence = BoxSequence::new(
            &[
                crate::model::planar::JointRange {
                    min: -1.0,
                    max: 1.0,
                },
                crate::model::planar::JointRange {
                    min: 0.0,
                    max: std::f64::consts::TAU,
                },
            ],
            3,
        );
        let mut u = [0.0; 2];
        for s in 0..20_000 {
            sequence.configuration(s, &mut u);
            let r = (1.0 - u[0] * u[0]).sqrt();
            let v = DVec3::new(r * u[1].cos(), r * u[1].sin(), u[0]);
            seen[nearest_direction(&d, v)] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn two_halves_merged_are_the_whole_and_a_seed_gives_one_map() {
        let chain = panda();
        let request = CapabilityRequest {
            resolution: Resolution::Cells(12),
            samples: 3 * BLOCK,
            seed: 3,
        };
        let whole = CapabilityMap::build(&chain, &request).unwrap();
        let again = CapabilityMap::build(&chain, &request).unwrap();
        let mut first = CapabilityMap::empty(&chain, whole.grid, 3);
        first.fill(&chain, 0..BLOCK).unwrap();
        let mut second = CapabilityMap::empty(&chain, whole.grid, 3);
        second.fill(&chain, BLOCK..3 * BLOCK).unwrap();
        first.merge(&second).unwrap();
        assert_eq!(first.samples, whole.samples);
        for i in 0..whole.grid.len() {
            assert_eq!(whole.count(i), again.count(i));
            assert_eq!(whole.count(i), first.count(i));
            assert_eq!(whole.best_q(i), first.best_q(i));
            for f in CAPABILITY_FIGURES {
                for s in [Statistic::Best, Statistic::Worst, Statistic::Orientation] {
                    assert_eq!(whole.value(i, f, s), first.value(i, f, s));
                }
                let (a, b) = (
                    whole.value(i, f, Statistic::Mean),
                    first.value(i, f, Statistic::Mean),
                );
                assert_eq!(
                    a.map(f64::to_bits),
                    again.value(i, f, Statistic::Mean).map(f64::to_bits)
                );
                if let (Some(a), Some(b)) = (a, b) {
                    assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0));
                }
            }
        }
        let other = CapabilityMap::empty(
            &chain,
            VoxelGrid {
                edge: 1.0,
                ..whole.grid
            },
            3,
        );
        assert!(first.merge(&other).is_err());
    }

    #[test]
    fn a_slice_holds_the_voxels_of_one_plane() {
        let chain = panda();
        let request = CapabilityRequest {
            resolution: Resolution::Edge(0.1),
            samples: 1000,
            seed: 1,
        };
        let map = CapabilityMap::build(&chain, &request).unwrap();
        let s = map.slice(2, 0.3).unwrap();
        assert_eq!(s.axes, [0, 1]);
        assert!((s.at - 0.3).abs() <= 0.05 + 1e-12);
        assert_eq!(s.voxels.len(), s.x.len() * s.y.len());
        for (k, &v) in s.voxels.iter().enumerate() {
            let c = map.grid.centre(map.grid.cell(v));
            assert_eq!(c[2], s.at);
            assert_eq!([c[0], c[1]], [s.x[k % s.x.len()], s.y[k / s.x.len()]]);
        }
        // Far outside, the nearest plane of the grid.
        let top = map.slice(2, 1e9).unwrap();
        assert_eq!(
            top.at,
            map.grid.min[2] + (map.grid.dims[2] as f64 - 0.5) * map.grid.edge
        );
        assert!(map.slice(3, 0.0).is_err());
        assert!(map.slice(0, f64::NAN).is_err());
    }

    /// A two-link arm's map over the plane is the paper's Cartesian map: per cell the best,
    /// mean and worst of its two elbows' samples, counted exactly where a cell is
    /// reachable inside the joint box; its best configuration puts the tool at the cell.
    #[test]
    fn a_two_link_map_is_the_cartesian_map_of_both_elbows() {
        use crate::dynamics::kinematics::forward;
        use crate::workspace::{map, MapRequest};
        let mut design = crate::preset("khatib-burdick-1986-initial").unwrap();
        // A joint box that leaves some points reachable by one elbow only.
        design.workspace.as_mut().unwrap().joint_ranges = vec![[-3.0, 3.0], [-2.0, 2.5]];
        let arm = Arm::try_new(&design).unwrap();
        let n = 40;
        let maps = ELBOWS.map(|e| map(&arm, &MapRequest::cartesian(n, n, e)).unwrap());
        let (x, y) = (&maps[0].x, &maps[0].y);
        let h = 0.5 * (x[1] - x[0]);
        let grid = VoxelGrid {
            min: [x[0] - h, y[0] - h, -h],
            edge: 2.0 * h,
            dims: [n, n, 1],
        };
        let cap = CapabilityMap::two_link(&arm, grid).unwrap();
        let (mut one, mut none) = (0, 0);
        for iy in 0..n {
            for ix in 0..n {
                let i = grid.index([ix, iy, 0]);
                let c = grid.centre([ix, iy, 0]);
                assert!((c[0] - x[ix]).abs() < 1e-12 && (c[1] - y[iy]).abs() < 1e-12);
                let samples: Vec<&Sample> = maps
                    .iter()
                    .filter_map(|m| m.samples[iy * n + ix].as_ref())
                    .collect();
                assert_eq!(cap.count(i) as usize, samples.len(), "cell {ix},{iy}");
                match samples.len() {
                    0 => none += 1,
                    1 => one += 1,
                    _ => {}
                }
                if samples.is_empty() {
                    assert_eq!(cap.best_q(i), None);
                    continue;
                }
                for f in CAPABILITY_FIGURES {
                    let v: Vec<f64> = samples.iter().map(|s| f.plotted(s)).collect();
                    let (max, min) = (
                        v.iter().copied().fold(f64::MIN, f64::max),
                        v.iter().copied().fold(f64::MAX, f64::min),
                    );
                    let (best, worst) = if f.higher_is_better() {
                        (max, min)
                    } else {
                        (min, max)
                    };
                    let mean = v.iter().sum::<f64>() / v.len() as f64;
                    // The two grids place a cell centre by two formulas, an ulp apart; rv
                    // near a saturating joint moves 1e-12 with it.
                    let close = |a: Option<f64>, b: f64| {
                        let a = a.unwrap();
                        assert!(
                            (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                            "{f:?} cell {ix},{iy}: {a} {b}"
                        );
                    };
                    close(cap.value(i, f, Statistic::Best), best);
                    close(cap.value(i, f, Statistic::Worst), worst);
                    close(cap.value(i, f, Statistic::Mean), mean);
                }
                let q = cap.best_q(i).unwrap();
                let tool = forward(&arm, &q).tool_in_base();
                assert!((tool[0] - c[0]).abs() < 1e-9 && (tool[1] - c[1]).abs() < 1e-9);
            }
        }
        // The test sees all three cases.
        assert!(one > 0 && none > 0 && cap.reached() > one);
        // The design's own map takes this path.
        let of = CapabilityMap::of_design(
            &AnyDesign::Planar(design),
            &CapabilityRequest {
                resolution: Resolution::Cells(n),
                samples: 1,
                seed: 1,
            },
        )
        .unwrap();
        assert_eq!(of.grid.dims[2], 1);
        assert_eq!(of.samples, 2 * of.grid.len());
    }

    #[test]
    fn bad_requests_name_their_field() {
        let chain = panda();
        let ask = |resolution, samples| {
            CapabilityMap::build(
                &chain,
                &CapabilityRequest {
                    resolution,
                    samples,
                    seed: 1,
                },
            )
            .unwrap_err()
            .field()
            .to_string()
        };
        assert_eq!(ask(Resolution::Edge(0.05), 0), "samples");
        assert_eq!(ask(Resolution::Edge(-1.0), 10), "voxel");
        assert_eq!(ask(Resolution::Edge(f64::NAN), 10), "voxel");
        assert_eq!(ask(Resolution::Edge(1e-4), 1000), "voxel");
        assert_eq!(ask(Resolution::Cells(0), 10), "cells");
    }
}
