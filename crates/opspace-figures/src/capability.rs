//! A slice of a capability map: one figure's statistic per voxel over a plane, in metres.

use std::fmt::Write as _;

use opspace::workspace::capability::{CapabilityMap, Slice, Statistic};
use opspace::Figure;

use crate::heatmap::{values_view, Grid, Shading};

const AXES: [&str; 3] = ["x", "y", "z"];

/// The slice's values of `figure`'s `statistic`, cell by cell (`None` where no
/// configuration reaches the voxel).
fn values(
    map: &CapabilityMap,
    slice: &Slice,
    figure: Figure,
    statistic: Statistic,
) -> Vec<Option<f64>> {
    slice
        .voxels
        .iter()
        .map(|&v| map.value(v, figure, statistic))
        .collect()
}

/// What the colour bar says: `best r0 (m/s²)`, `configurations reaching the voxel`.
fn bar_label(figure: Figure, statistic: Statistic) -> String {
    match statistic {
        Statistic::Count => "configurations reaching the voxel".to_owned(),
        Statistic::Orientation => "orientation index (share of 64 approach directions)".to_owned(),
        s => format!("{} {}", s.name(), figure.label()),
    }
}

/// The slice as SVG: cells coloured by `figure`'s `statistic` (their values in the cells
/// group's `data-values`, row by row), metres on both axes with ticks, a colour bar with
/// its unit, and the robot's base marked where the plane holds it.
#[must_use]
pub fn capability_slice_view(
    map: &CapabilityMap,
    slice: &Slice,
    figure: Figure,
    statistic: Statistic,
    name: &str,
) -> String {
    let values = values(map, slice, figure, statistic);
    let bar = bar_label(figure, statistic);
    let title = format!("{name}: {bar} at {} = {:.3} m", AXES[slice.axis], slice.at);
    let caption = format!(
        "{} configurations of the joint box, {} m voxels; white: reached by none",
        map.samples, map.grid.edge
    );
    let attributes = format!(
        r#" data-axis="{}" data-at="{}" data-x="{} {}" data-y="{} {}""#,
        AXES[slice.axis],
        slice.at,
        slice.x.first().copied().unwrap_or(0.0),
        map.grid.edge,
        slice.y.first().copied().unwrap_or(0.0),
        map.grid.edge
    );
    // The base is the origin; it lies in the slice's plane when the plane is within half
    // a voxel of it.
    let marker = (slice.at.abs() <= 0.5 * map.grid.edge).then_some(([0.0, 0.0], "base"));
    values_view(
        &Grid {
            x: &slice.x,
            y: &slice.y,
            cells: &values,
            names: [AXES[slice.axes[0]], AXES[slice.axes[1]]],
            units: ["m", "m"],
        },
        &Shading {
            name: figure.name(),
            bar: &bar,
            log: !matches!(statistic, Statistic::Count | Statistic::Orientation)
                && crate::log_scaled(figure),
            marker,
            values_attribute: true,
            attributes: &attributes,
            caption: Some(&caption),
        },
        &title,
    )
}

/// The slice as CSV: the two axes' voxel centres (m), the count, and `figure`'s best, mean
/// and worst, one row per reached voxel of the plane.
#[must_use]
pub fn capability_slice_csv(map: &CapabilityMap, slice: &Slice, figure: Figure) -> String {
    let [a, b] = slice.axes.map(|k| AXES[k]);
    let f = figure.name();
    let mut s = format!("{a},{b},count,best_{f},mean_{f},worst_{f}\n");
    for (k, &v) in slice.voxels.iter().enumerate() {
        if map.count(v) == 0 {
            continue;
        }
        let (ix, iy) = (k % slice.x.len(), k / slice.x.len());
        let stat = |st| map.value(v, figure, st).unwrap_or(f64::NAN);
        // Writing to a String cannot fail.
        writeln!(
            s,
            "{},{},{},{},{},{}",
            slice.x[ix],
            slice.y[iy],
            map.count(v),
            stat(Statistic::Best),
            stat(Statistic::Mean),
            stat(Statistic::Worst)
        )
        .ok();
    }
    s
}
