//! A capability map's work in pieces, for workers that share no memory with the caller:
//! threads natively, Web Workers in the browser (each its own copy of the core). A task is
//! text (JSON: the design document, the seed, a range of the joint box's sequence and, for
//! binning, the grid); its reply is bytes (the tool's bounding box over the range, or the
//! part of the map the range fills, [`CapabilityMap::to_part`]), which the caller adds to
//! its map with [`CapabilityMap::absorb`] in range order, so that the map is one for a seed
//! whatever the number of workers and the order their replies arrive in.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::error::DesignError;
use crate::model::chain::SerialChain;
use crate::model::document::AnyDesign;
use crate::workspace::capability::{tool_bounds_of, CapabilityMap, VoxelGrid, MAX_VOXELS};
use crate::workspace::sampling::MAX_SAMPLES;

/// One piece of a map's work.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapTask {
    /// Which map it is for (a worker keeps the arm of the last job it saw).
    pub job: u64,
    /// The design document (JSON), as a file holds it.
    pub design: String,
    /// The seed of the joint box's sequence.
    pub seed: u64,
    /// The first configuration of the sequence taken.
    pub start: usize,
    /// One past the last.
    pub end: usize,
    /// The grid to bin into; none asks for the tool's bounding box over the range.
    pub grid: Option<VoxelGrid>,
}

impl MapTask {
    /// The task as the text a worker reads.
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// What a task found.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The tool's bounding box over the range (m, base frame).
    Bounds {
        /// The smallest coordinates.
        lo: DVec3,
        /// The largest.
        hi: DVec3,
    },
    /// The part of the map the range fills, for [`CapabilityMap::absorb`].
    Part(Vec<u8>),
}

/// A worker's answer to a task.
#[derive(Debug, Clone, PartialEq)]
pub struct MapReply {
    /// The task's job.
    pub job: u64,
    /// The task's range.
    pub start: usize,
    /// See `start`.
    pub end: usize,
    /// What it found, or why it could not (a design the worker cannot analyse).
    pub outcome: Result<Outcome, String>,
}

/// The bytes a reply starts with.
const REPLY_MAGIC: &[u8; 8] = b"OSREPLY1";
/// The header: the magic, the job, the range and the kind (0 bounds, 1 part, 2 an error).
const REPLY_HEADER: usize = 8 + 3 * 8 + 1;

impl MapReply {
    /// The reply as bytes (what a Web Worker transfers back).
    #[must_use]
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(REPLY_HEADER + 48);
        out.extend_from_slice(REPLY_MAGIC);
        for n in [self.job, self.start as u64, self.end as u64] {
            out.extend_from_slice(&n.to_le_bytes());
        }
        match &self.outcome {
            Ok(Outcome::Bounds { lo, hi }) => {
                out.push(0);
                for x in lo.to_array().iter().chain(&hi.to_array()) {
                    out.extend_from_slice(&x.to_le_bytes());
                }
            }
            Ok(Outcome::Part(part)) => {
                out.push(1);
                out.extend_from_slice(part);
            }
            Err(why) => {
                out.push(2);
                out.extend_from_slice(why.as_bytes());
            }
        }
        out
    }

    /// The reply `bytes` hold.
    ///
    /// # Errors
    /// [`DesignError::Invalid`] (field `reply`) for bytes that are not a reply.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, DesignError> {
        let bad = || DesignError::Invalid {
            field: "reply".into(),
            reason: "not a reply of a capability map's worker".to_owned(),
        };
        if bytes.len() < REPLY_HEADER || &bytes[..8] != REPLY_MAGIC {
            return Err(bad());
        }
        let word = |at: usize| -> u64 {
            let mut w = [0; 8];
            w.copy_from_slice(&bytes[at..at + 8]);
            u64::from_le_bytes(w)
        };
        let size = |at: usize| usize::try_from(word(at)).map_err(|_| bad());
        let body = &bytes[REPLY_HEADER..];
        let outcome = match bytes[REPLY_HEADER - 1] {
            0 if body.len() == 48 => {
                let x: [f64; 6] =
                    std::array::from_fn(|k| f64::from_bits(word(REPLY_HEADER + 8 * k)));
                Ok(Outcome::Bounds {
                    lo: DVec3::new(x[0], x[1], x[2]),
                    hi: DVec3::new(x[3], x[4], x[5]),
                })
            }
            1 => Ok(Outcome::Part(body.to_vec())),
            2 => Err(String::from_utf8_lossy(body).into_owned()),
            _ => return Err(bad()),
        };
        Ok(Self {
            job: word(8),
            start: size(16)?,
            end: size(24)?,
            outcome,
        })
    }
}

/// A worker: answers tasks, keeping the arm of the last job it saw.
#[derive(Debug, Default)]
pub struct MapWorker {
    arm: Option<(u64, Result<SerialChain, String>)>,
}

impl MapWorker {
    /// The reply to the task `request` (JSON, [`MapTask::to_json`]), as bytes; text that
    /// is not a task gets an error reply of job 0.
    pub fn answer(&mut self, request: &str) -> Vec<u8> {
        match serde_json::from_str::<MapTask>(request) {
            Ok(task) => self.run(&task),
            Err(e) => MapReply {
                job: 0,
                start: 0,
                end: 0,
                outcome: Err(format!("not a task of a capability map: {e}")),
            },
        }
        .to_bytes()
    }

    /// The reply to `task`.
    pub fn run(&mut self, task: &MapTask) -> MapReply {
        let outcome = self.outcome(task);
        MapReply {
            job: task.job,
            start: task.start,
            end: task.end,
            outcome,
        }
    }

    fn outcome(&mut self, task: &MapTask) -> Result<Outcome, String> {
        if task.start > task.end || task.end > MAX_SAMPLES {
            return Err(format!(
                "configurations {}..{} of a sequence of at most {MAX_SAMPLES}",
                task.start, task.end
            ));
        }
        if self.arm.as_ref().is_none_or(|(job, _)| *job != task.job) {
            let chain = AnyDesign::from_json(&task.design)
                .and_then(|d| d.chain())
                .map_err(|e| e.to_string());
            self.arm = Some((task.job, chain));
        }
        let chain = match &self.arm {
            Some((_, Ok(chain))) => chain,
            Some((_, Err(why))) => return Err(why.clone()),
            None => return Err("no arm".to_owned()),
        };
        let Some(grid) = task.grid else {
            let (lo, hi) = tool_bounds_of(chain, task.seed, task.start..task.end);
            return Ok(Outcome::Bounds { lo, hi });
        };
        let sound = grid.edge.is_finite()
            && grid.edge > 0.0
            && grid.min.iter().all(|x| x.is_finite())
            && !grid.is_empty()
            && grid
                .dims
                .iter()
                .try_fold(1usize, |a, &d| a.checked_mul(d))
                .is_some_and(|n| n <= MAX_VOXELS);
        if !sound {
            return Err("a grid of no voxels, or of more than a map holds".to_owned());
        }
        CapabilityMap::part_of(chain, grid, task.seed, task.start..task.end)
            .map(Outcome::Part)
            .map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workspace::capability::{
        CapabilityRequest, Resolution, Statistic, BLOCK, CAPABILITY_FIGURES,
    };

    fn panda() -> (String, SerialChain) {
        let design = AnyDesign::preset("franka-panda").unwrap();
        let chain = design.chain().unwrap();
        (design.to_json(), chain)
    }

    /// The map of three workers' parts, added in range order whatever order they came
    /// in, equals the map built at once: counts, extremes and best configurations exactly,
    /// the means to rounding (each part's sums are one sum).
    #[test]
    fn parts_from_workers_make_the_whole_map() {
        let (design, chain) = panda();
        let samples = 3 * BLOCK + 100;
        let request = CapabilityRequest {
            resolution: Resolution::Cells(10),
            samples,
            seed: 5,
        };
        let whole = CapabilityMap::build(&chain, &request).unwrap();
        let mut workers: Vec<MapWorker> = (0..3).map(|_| MapWorker::default()).collect();
        let task = |start: usize, end: usize, grid| MapTask {
            job: 7,
            design: design.clone(),
            seed: 5,
            start,
            end,
            grid,
        };
        // The bounds, in pieces, are the plan's.
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for (k, range) in [(0, 5000), (5000, samples)].into_iter().enumerate() {
            let bytes = workers[k].answer(&task(range.0, range.1, None).to_json());
            let reply = MapReply::from_bytes(&bytes).unwrap();
            assert_eq!((reply.job, reply.start, reply.end), (7, range.0, range.1));
            let Ok(Outcome::Bounds { lo: a, hi: b }) = reply.outcome else {
                panic!("bounds expected");
            };
            (lo, hi) = (lo.min(a), hi.max(b));
        }
        let grid = VoxelGrid::around(lo, hi, Resolution::Cells(10)).unwrap();
        assert_eq!(grid, whole.grid);
        let ranges = [(0, BLOCK), (BLOCK, 2 * BLOCK), (2 * BLOCK, samples)];
        let mut replies: Vec<MapReply> = ranges
            .iter()
            .enumerate()
            .map(|(k, &(a, b))| {
                MapReply::from_bytes(&workers[k].answer(&task(a, b, Some(grid)).to_json())).unwrap()
            })
            .collect();
        replies.reverse();
        replies.sort_by_key(|r| r.start);
        let mut map = CapabilityMap::empty(&chain, grid, 5);
        for r in &replies {
            let Ok(Outcome::Part(part)) = &r.outcome else {
                panic!("a part expected");
            };
            map.absorb(part).unwrap();
        }
        assert_eq!((map.samples, map.refused), (whole.samples, whole.refused));
        assert!(whole.reached() > 50);
        for i in 0..grid.len() {
            assert_eq!(map.count(i), whole.count(i));
            assert_eq!(map.best_q(i), whole.best_q(i));
            for f in CAPABILITY_FIGURES {
                for s in [Statistic::Best, Statistic::Worst, Statistic::Orientation] {
                    assert_eq!(map.value(i, f, s), whole.value(i, f, s));
                }
                if let (Some(a), Some(b)) = (
                    map.value(i, f, Statistic::Mean),
                    whole.value(i, f, Statistic::Mean),
                ) {
                    assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} {b}");
                }
            }
        }
    }

    /// A worker's part, made without a map of the whole grid, is the part of a map filled
    /// with the same configurations, bit for bit (a range across blocks, and one within).
    #[test]
    fn a_part_without_the_whole_grid_is_the_filled_maps_part() {
        let (_, chain) = panda();
        let grid = CapabilityMap::plan(
            &chain,
            &CapabilityRequest {
                resolution: Resolution::Cells(9),
                samples: 3 * BLOCK,
                seed: 2,
            },
        )
        .unwrap()
        .grid;
        for range in [100..2 * BLOCK + 50, BLOCK..2 * BLOCK, 7..70] {
            let mut map = CapabilityMap::empty(&chain, grid, 2);
            map.fill(&chain, range.clone()).unwrap();
            let part = CapabilityMap::part_of(&chain, grid, 2, range.clone()).unwrap();
            assert_eq!(part, map.to_part(), "{range:?}");
        }
    }

    /// Bytes that are not a part, or a part of another map, change nothing.
    #[test]
    fn a_bad_part_is_refused_and_leaves_the_map() {
        let (design, chain) = panda();
        let request = CapabilityRequest {
            resolution: Resolution::Cells(8),
            samples: 500,
            seed: 1,
        };
        let whole = CapabilityMap::build(&chain, &request).unwrap();
        let part = whole.to_part();
        let mut map = CapabilityMap::empty(&chain, whole.grid, 1);
        for cut in [0, 7, 50, part.len() - 1] {
            let e = map.absorb(&part[..cut]).unwrap_err();
            assert!(e.to_string().contains("part"), "{e}");
        }
        let mut twice = part.clone();
        // The count of voxels listed says one more than there is.
        let n_at = 8 + 8 * 10;
        let n = u64::from_le_bytes(twice[n_at..n_at + 8].try_into().unwrap());
        twice[n_at..n_at + 8].copy_from_slice(&(n + 1).to_le_bytes());
        assert!(map.absorb(&twice).is_err());
        let other = CapabilityMap::empty(
            &chain,
            VoxelGrid {
                edge: whole.grid.edge * 2.0,
                ..whole.grid
            },
            1,
        );
        assert!(map.clone().absorb(&other.to_part()).is_err());
        assert_eq!(map.samples, 0);
        assert_eq!(map.reached(), 0);
        map.absorb(&part).unwrap();
        assert_eq!(map.reached(), whole.reached());
        // A task the worker cannot do is an error reply, not a panic.
        let mut worker = MapWorker::default();
        for text in [
            "{",
            r#"{"job":1,"design":"{}","seed":0,"start":0,"end":5,"grid":null}"#,
        ] {
            let reply = MapReply::from_bytes(&worker.answer(text)).unwrap();
            assert!(reply.outcome.is_err(), "{text}");
        }
        let bad_range = MapTask {
            job: 2,
            design,
            seed: 0,
            start: 9,
            end: 3,
            grid: None,
        };
        assert!(worker.run(&bad_range).outcome.is_err());
        assert!(MapReply::from_bytes(b"OSREPLY1").is_err());
    }
}
