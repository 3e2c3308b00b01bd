//! Heatmaps of a map figure, and maps as CSV.

use std::fmt::Write as _;

use opspace::{Figure, Sample};

use crate::svg::{colour_bar, hex, num, Doc, Frame};

/// A map as the figures read it: cell centres along x and y, cell (ix, iy) at
/// `samples[iy * x.len() + ix]` (`None` where there is no sample), and the axes' names and
/// units.
#[derive(Debug, Clone, Copy)]
pub struct Grid<'a> {
    /// Cell centres along x.
    pub x: &'a [f64],
    /// Cell centres along y.
    pub y: &'a [f64],
    /// The cells, row by row.
    pub samples: &'a [Option<Sample>],
    /// The axes' names in a CSV header and on the axes (`q1`, `x`).
    pub names: [&'a str; 2],
    /// Their units (`rad`, `m`).
    pub units: [&'a str; 2],
}

/// The axes of a planar map: their names (`q1`, `q2`, or `x`, `y`) and their unit.
#[must_use]
pub fn planar_axes(space: opspace::Space, axes: [usize; 2]) -> ([String; 2], &'static str) {
    match space {
        opspace::Space::Joint => (
            [format!("q{}", axes[0] + 1), format!("q{}", axes[1] + 1)],
            "rad",
        ),
        opspace::Space::Cartesian => (["x".to_owned(), "y".to_owned()], "m"),
    }
}

/// The heatmap of `figure` over `grid` titled for the design `name`, or with `csv` the
/// map itself ([`map_csv`]): what a heatmap's export writes.
#[must_use]
pub fn heatmap_or_map(grid: &Grid<'_>, figure: Figure, name: &str, csv: bool) -> String {
    if csv {
        return map_csv(grid);
    }
    let title = format!(
        "{name}: {} over {} and {} ({} × {} cells)",
        figure.label(),
        grid.names[0],
        grid.names[1],
        grid.x.len(),
        grid.y.len()
    );
    heatmap_view(grid, figure, &title)
}

impl Grid<'_> {
    /// The half-width of a cell along each axis (1 for a single cell).
    fn half_cells(&self) -> [f64; 2] {
        let half = |c: &[f64]| {
            if c.len() > 1 {
                0.5 * (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64
            } else {
                0.5
            }
        };
        [half(self.x), half(self.y)]
    }

    fn cell(&self, ix: usize, iy: usize) -> Option<&Sample> {
        self.samples.get(iy * self.x.len() + ix)?.as_ref()
    }
}

/// The value as the heatmap colours it: [`Figure::plotted`], its logarithm when
/// [`crate::log_scaled`], `None` where not finite.
fn coloured(figure: Figure, s: &Sample) -> Option<f64> {
    let v = figure.plotted(s);
    let v = if crate::log_scaled(figure) {
        v.max(1e-300).ln()
    } else {
        v
    };
    v.is_finite().then_some(v)
}

/// A heatmap of `figure` over `grid`, titled `title`: the cells (equal colours along a row
/// merged into one rectangle), axes with units, and a colour bar whose ends are the map's
/// minimum and maximum.
#[must_use]
pub fn heatmap_view(grid: &Grid<'_>, figure: Figure, title: &str) -> String {
    let (nx, ny) = (grid.x.len(), grid.y.len());
    let [hx, hy] = grid.half_cells();
    let (x0, x1) = (
        grid.x.first().map_or(-1.0, |v| v - hx),
        grid.x.last().map_or(1.0, |v| v + hx),
    );
    let (y0, y1) = (
        grid.y.first().map_or(-1.0, |v| v - hy),
        grid.y.last().map_or(1.0, |v| v + hy),
    );
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in grid.samples.iter().flatten() {
        if let Some(v) = coloured(figure, s) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    let side = 480.0;
    // Equal scales on both axes where their units agree (a Cartesian map), else square.
    let (w, h) = if grid.units[0] == grid.units[1] {
        let aspect = (y1 - y0) / (x1 - x0);
        if aspect > 1.0 {
            (side / aspect, side)
        } else {
            (side, side * aspect)
        }
    } else {
        (side, side)
    };
    let frame = Frame {
        left: 72.0,
        top: 40.0,
        width: w,
        height: h,
        x: (x0, x1),
        y: (y0, y1),
    };
    let mut doc = Doc::new(frame.left + w + 140.0, frame.top + h + 64.0, title);
    doc.text(frame.left + w / 2.0, 24.0, "middle", title);
    let span = (hi - lo).max(1e-300);
    doc.line(format!(
        r#"<g id="cells" data-figure="{}" data-cells="{nx}x{ny}" shape-rendering="crispEdges">"#,
        figure.name()
    ));
    let (cw, ch) = (
        frame.width / nx.max(1) as f64,
        frame.height / ny.max(1) as f64,
    );
    for iy in 0..ny {
        let mut ix = 0;
        while ix < nx {
            let colour = grid
                .cell(ix, iy)
                .and_then(|s| coloured(figure, s))
                .map(|v| hex(crate::colormap((v - lo) / span)));
            let mut end = ix + 1;
            while end < nx
                && grid
                    .cell(end, iy)
                    .and_then(|s| coloured(figure, s))
                    .map(|v| hex(crate::colormap((v - lo) / span)))
                    == colour
            {
                end += 1;
            }
            if let Some(c) = colour {
                // A hair wider than the cells, so that no seam shows between rectangles.
                doc.line(format!(
                    r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{c}"/>"#,
                    num(frame.left + ix as f64 * cw),
                    num(frame.top + frame.height - (iy + 1) as f64 * ch),
                    num((end - ix) as f64 * cw + 0.3),
                    num(ch + 0.3)
                ));
            }
            ix = end;
        }
    }
    doc.line("</g>");
    let label = |k: usize| {
        if grid.units[k].is_empty() {
            grid.names[k].to_owned()
        } else {
            format!("{} ({})", grid.names[k], grid.units[k])
        }
    };
    frame.axes(&mut doc, &label(0), &label(1));
    let mut bar = figure.label();
    if crate::log_scaled(figure) {
        bar.push_str(", log scale");
    }
    colour_bar(
        &mut doc,
        (frame.left + w + 16.0, frame.top, h),
        (lo, hi),
        crate::log_scaled(figure),
        &bar,
    );
    doc.finish()
}

/// A number as CSV holds it: shortest round-trip form, empty where not finite... except
/// infinity, written `inf` (a rank-deficient κ).
fn csv_number(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else if v.is_nan() {
        String::new()
    } else if v > 0.0 {
        "inf".to_owned()
    } else {
        "-inf".to_owned()
    }
}

/// The map as CSV: a header `ix,iy,NAME_X,NAME_Y,` then every [`Figure::ALL`] name, and a
/// row per cell (empty fields where the cell has no sample).
#[must_use]
pub fn map_csv(grid: &Grid<'_>) -> String {
    let mut s = format!("ix,iy,{},{}", grid.names[0], grid.names[1]);
    for f in Figure::ALL {
        s.push(',');
        s.push_str(f.name());
    }
    s.push('\n');
    for (iy, y) in grid.y.iter().enumerate() {
        for (ix, x) in grid.x.iter().enumerate() {
            // Writing to a String cannot fail.
            write!(s, "{ix},{iy},{},{}", csv_number(*x), csv_number(*y)).ok();
            let cell = grid.cell(ix, iy);
            for f in Figure::ALL {
                s.push(',');
                if let Some(c) = cell {
                    s.push_str(&csv_number(f.of(c)));
                }
            }
            s.push('\n');
        }
    }
    s
}
