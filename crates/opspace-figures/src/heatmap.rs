//! Heatmaps of a map figure, and maps as CSV.

use std::fmt::Write as _;

use opspace::{Figure, Sample};

use crate::svg::{colour_bar, hex, num, Doc, Frame};

/// A map as the figures read it: cell centres along x and y, cell (ix, iy) at
/// `cells[iy * x.len() + ix]` (`None` where there is none), and the axes' names and units.
/// The cells are the samples of a map, or one value each (a capability slice).
#[derive(Debug, Clone, Copy)]
pub struct Grid<'a, T = Sample> {
    /// Cell centres along x.
    pub x: &'a [f64],
    /// Cell centres along y.
    pub y: &'a [f64],
    /// The cells, row by row.
    pub cells: &'a [Option<T>],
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

impl<T> Grid<'_, T> {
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

    fn cell(&self, ix: usize, iy: usize) -> Option<&T> {
        self.cells.get(iy * self.x.len() + ix)?.as_ref()
    }
}

/// A heatmap of `figure` over `grid`, titled `title`: the cells (equal colours along a row
/// merged into one rectangle), axes with units, and a colour bar whose ends are the map's
/// minimum and maximum.
#[must_use]
pub fn heatmap_view(grid: &Grid<'_>, figure: Figure, title: &str) -> String {
    let values: Vec<Option<f64>> = (0..grid.cells.len())
        .map(|i| {
            grid.cells[i]
                .as_ref()
                .map(|s| figure.plotted(s))
                .filter(|v| v.is_finite())
        })
        .collect();
    let mut bar = figure.label();
    if crate::log_scaled(figure) {
        bar.push_str(", log scale");
    }
    values_view(
        &Grid {
            x: grid.x,
            y: grid.y,
            cells: &values,
            names: grid.names,
            units: grid.units,
        },
        &Shading {
            name: figure.name(),
            bar: &bar,
            log: crate::log_scaled(figure),
            marker: None,
            values_attribute: false,
            attributes: "",
            caption: None,
        },
        title,
    )
}

/// How [`values_view`] colours and labels the cells.
#[derive(Debug, Clone, Copy)]
pub struct Shading<'a> {
    /// The value's name in the SVG's `data-figure`.
    pub name: &'a str,
    /// The colour bar's label, with its unit.
    pub bar: &'a str,
    /// Colour by the logarithm.
    pub log: bool,
    /// A point to mark on the axes (in their units) and its label: the robot's base.
    pub marker: Option<([f64; 2], &'a str)>,
    /// Write every cell's value in the cells group's `data-values` (row by row, `nan`
    /// where empty), so that a reader gets the numbers back.
    pub values_attribute: bool,
    /// More attributes of the cells group (` data-at="0.3"`), for a reader.
    pub attributes: &'a str,
    /// A line under the axes (how the map was made).
    pub caption: Option<&'a str>,
}

/// A heatmap of `cells`: the cells (equal colours along a row merged into one rectangle),
/// axes with units, and a colour bar whose ends are the values' minimum and maximum.
#[must_use]
pub fn values_view(cells: &Grid<'_, f64>, shading: &Shading<'_>, title: &str) -> String {
    let (nx, ny) = (cells.x.len(), cells.y.len());
    let [hx, hy] = cells.half_cells();
    let (x0, x1) = (
        cells.x.first().map_or(-1.0, |v| v - hx),
        cells.x.last().map_or(1.0, |v| v + hx),
    );
    let (y0, y1) = (
        cells.y.first().map_or(-1.0, |v| v - hy),
        cells.y.last().map_or(1.0, |v| v + hy),
    );
    let coloured = |k: usize| -> Option<f64> {
        let v = (*cells.cells.get(k)?)?;
        let v = if shading.log { v.max(1e-300).ln() } else { v };
        v.is_finite().then_some(v)
    };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..cells.cells.len() {
        if let Some(v) = coloured(k) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    let side = 480.0;
    // Equal scales on both axes where their units agree (a Cartesian map), else square.
    let (w, h) = if cells.units[0] == cells.units[1] {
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
    let values = if shading.values_attribute {
        let all: Vec<String> = cells
            .cells
            .iter()
            .map(|v| v.map_or_else(|| "nan".to_owned(), |v| format!("{v}")))
            .collect();
        format!(r#" data-values="{}""#, all.join(" "))
    } else {
        String::new()
    };
    doc.line(format!(
        r#"<g id="cells" data-figure="{}" data-cells="{nx}x{ny}"{values}{} shape-rendering="crispEdges">"#,
        shading.name, shading.attributes
    ));
    let (cw, ch) = (
        frame.width / nx.max(1) as f64,
        frame.height / ny.max(1) as f64,
    );
    let colour = |k: usize| coloured(k).map(|v| hex(crate::colormap((v - lo) / span)));
    for iy in 0..ny {
        let mut ix = 0;
        while ix < nx {
            let c = colour(iy * nx + ix);
            let mut end = ix + 1;
            while end < nx && colour(iy * nx + end) == c {
                end += 1;
            }
            if let Some(c) = c {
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
    if let Some(([px, py], label)) = shading.marker {
        if (x0..=x1).contains(&px) && (y0..=y1).contains(&py) {
            let sx = frame.left + (px - x0) / (x1 - x0) * w;
            let sy = frame.top + h - (py - y0) / (y1 - y0) * h;
            doc.line(format!(
                r##"<g id="marker" data-point="{px} {py}"><circle cx="{}" cy="{}" r="5" fill="none" stroke="#000" stroke-width="2"/><circle cx="{}" cy="{}" r="2" fill="#fff"/></g>"##,
                num(sx),
                num(sy),
                num(sx),
                num(sy)
            ));
            doc.text(sx + 8.0, sy - 8.0, "start", label);
        }
    }
    let label = |k: usize| {
        if cells.units[k].is_empty() {
            cells.names[k].to_owned()
        } else {
            format!("{} ({})", cells.names[k], cells.units[k])
        }
    };
    frame.axes(&mut doc, &label(0), &label(1));
    if let Some(caption) = shading.caption {
        doc.text(
            frame.left + w / 2.0,
            frame.top + h + 56.0,
            "middle",
            caption,
        );
    }
    colour_bar(
        &mut doc,
        (frame.left + w + 16.0, frame.top, h),
        (lo, hi),
        shading.log,
        shading.bar,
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
                if let Some(v) = cell.and_then(|c| f.defined(c)) {
                    s.push_str(&csv_number(v));
                }
            }
            s.push('\n');
        }
    }
    s
}
