//! `opspace capability`: the Cartesian capability map of a design, as CSV or JSON.

use std::fmt::Write as _;
use std::path::Path;

use opspace::model::AnyDesign;
use opspace::workspace::capability::{
    CapabilityMap, CapabilityRequest, Resolution, Statistic, BLOCK, CAPABILITY_FIGURES,
};
use opspace::{DesignError, Figure};
use std::time::Instant;

use crate::spatial::{load, ModelArgs};
use crate::{fail, Failure};

/// What `opspace capability` was asked.
pub(crate) struct CapabilityArgs<'a> {
    pub design: &'a str,
    pub voxel: Option<f64>,
    pub cells: Option<usize>,
    pub samples: usize,
    pub seed: u64,
    pub out: &'a Path,
    pub model: &'a ModelArgs,
}

/// A core error about the request, named as the option that set it.
pub(crate) fn option_error(e: DesignError) -> Failure {
    let field = e.field();
    let option = ["voxel", "cells", "samples"]
        .into_iter()
        .find(|name| field == *name)
        .map(|name| format!("--{name}"));
    match option {
        Some(option) => fail(e.with_field(option.as_str()).to_string()),
        None => fail(e.to_string()),
    }
}

/// Builds the map and writes it to `--out` (CSV or JSON by its extension) atomically.
pub(crate) fn capability_command(a: &CapabilityArgs<'_>) -> Result<(), Failure> {
    let json = match a.out.extension().and_then(|e| e.to_str()) {
        Some("csv") => false,
        Some("json") => true,
        _ => {
            return Err(fail(format!(
                "--out: {} must end in .csv or .json",
                a.out.display()
            )))
        }
    };
    let design = load(a.design, a.model)?;
    let resolution = match (a.voxel, a.cells) {
        (_, Some(c)) => Resolution::Cells(c),
        (v, None) => Resolution::Edge(v.unwrap_or(0.05)),
    };
    let request = CapabilityRequest {
        resolution,
        samples: a.samples,
        seed: a.seed,
    };
    let destination = crate::Destination::claim(a.out)?;
    let started = Instant::now();
    let map = match &design {
        // A planar arm's map is quick (a two-link arm's is its closed form per voxel).
        AnyDesign::Planar(_) => {
            CapabilityMap::of_design(&design, &request).map_err(option_error)?
        }
        AnyDesign::Chain(_) => sampled(&design, &request)?,
    };
    let grid = map.grid;
    let how = if map.is_closed_form() {
        "the two-link closed form, both elbows at each voxel centre:"
    } else {
        "reached by"
    };
    crate::say(&format!(
        "note: {} of {} voxels of {} m {how} {} configurations ({} refused) in {:.1} s",
        map.reached(),
        grid.len(),
        grid.edge,
        map.samples,
        map.refused,
        started.elapsed().as_secs_f64()
    ));
    let text = if json { to_json(&map) } else { to_csv(&map) };
    destination.commit(text)
}

/// A chain's map by sampling, a few blocks at a time, saying how far it is on stderr when
/// that is a terminal.
fn sampled(design: &AnyDesign, request: &CapabilityRequest) -> Result<CapabilityMap, Failure> {
    let chain = design.chain().map_err(|e| fail(e.to_string()))?;
    let mut map = CapabilityMap::plan(&chain, request).map_err(option_error)?;
    let samples = request.samples;
    let bar = crate::progress::bar(samples as u64, "capability map", "configurations");
    // Whole blocks a step, so that the sums run in the map's one order.
    let step = 16 * BLOCK;
    let mut done = 0;
    while done < samples {
        let end = (done + step).min(samples);
        map.fill(&chain, done..end)
            .map_err(|e| fail(e.to_string()))?;
        done = end;
        bar.set_position(done as u64);
    }
    bar.finish_and_clear();
    Ok(map)
}

/// The columns of a row: the voxel's centre, its count, its orientation index (the share
/// of the 64 approach directions of the tool reached), each figure's best, mean and
/// worst, and the best configuration (joints numbered from 1).
fn header(map: &CapabilityMap) -> Vec<String> {
    let mut h: Vec<String> = ["x", "y", "z", "count", "orientation_index"]
        .map(str::to_owned)
        .to_vec();
    for f in CAPABILITY_FIGURES {
        for s in [Statistic::Best, Statistic::Mean, Statistic::Worst] {
            h.push(format!("{}_{}", s.name(), f.name()));
        }
    }
    h.extend((1..=map.dof()).map(|j| format!("best_q{j}")));
    h
}

/// The row of voxel `i` when some configuration reaches it: the voxel's centre, its count,
/// its orientation index, each figure's best, mean and worst, the best configuration.
fn row(map: &CapabilityMap, i: usize) -> Option<Vec<f64>> {
    let q = map.best_q(i)?;
    let mut row = map.grid.centre(map.grid.cell(i)).to_vec();
    row.push(f64::from(map.count(i)));
    row.push(
        map.value(i, Figure::IsoAccelZero, Statistic::Orientation)
            .unwrap_or(f64::NAN),
    );
    for f in CAPABILITY_FIGURES {
        for s in [Statistic::Best, Statistic::Mean, Statistic::Worst] {
            row.push(map.value(i, f, s).unwrap_or(f64::NAN));
        }
    }
    row.extend(q);
    Some(row)
}

/// One row per voxel some configuration reaches, in voxel order (x fastest).
fn rows(map: &CapabilityMap) -> impl Iterator<Item = Vec<f64>> + '_ {
    (0..map.grid.len()).filter_map(move |i| row(map, i))
}

fn to_csv(map: &CapabilityMap) -> String {
    use rayon::prelude::*;
    // Formatting a 10⁶ map's numbers is a tenth of its time: voxels in chunks on every
    // core, joined in voxel order.
    let chunk = 1024;
    let parts: Vec<String> = (0..map.grid.len().div_ceil(chunk))
        .into_par_iter()
        .map(|c| {
            let mut out = String::new();
            for i in c * chunk..((c + 1) * chunk).min(map.grid.len()) {
                let Some(row) = row(map, i) else { continue };
                for (k, v) in row.iter().enumerate() {
                    if k > 0 {
                        out.push(',');
                    }
                    let _ = write!(out, "{v}");
                }
                out.push('\n');
            }
            out
        })
        .collect();
    let mut out = header(map).join(",");
    out.push('\n');
    for p in parts {
        out.push_str(&p);
    }
    out
}

fn to_json(map: &CapabilityMap) -> String {
    let rows: Vec<Vec<f64>> = rows(map).collect();
    let value = serde_json::json!({
        "grid": map.grid,
        "samples": map.samples,
        "refused": map.refused,
        "columns": header(map),
        "rows": rows,
    });
    let mut text = value.to_string();
    text.push('\n');
    text
}
