//! OpSpace Explorer's figures for a report, one function per view: SVG documents (vector
//! lines and text, axes with units, legends) that hold the drawn geometry in the units
//! `opspace eval` prints (a polytope's `points` are its accelerations in m/s², read back
//! by the tests), PNG at a chosen size from the same SVG ([`png`], rasterised by resvg with
//! egui's embedded font so that a PNG reads the same on every machine), and the maps as
//! CSV ([`map_csv`]). The CLI's `opspace figure` and the explorer's Export buttons both
//! call these, so a figure from either is the same drawing.
//!
//! The views: for a planar arm the arm ([`arm_view`]), the polytopes on their own axes
//! ([`polytopes_view`]), the workspace with D_a0 across it ([`workspace_view`], the paper's
//! Figs. 5 and 6 side by side), and a heatmap of any map figure ([`heatmap_view`]); for a
//! spatial arm the arm and the polytopes in an orthographic projection
//! ([`chain_arm_view`], [`chain_polytopes_view`]) and the heatmap of a joint map.

mod capability;
mod heatmap;
mod payload;
mod planar;
mod spatial;
mod svg;

pub use capability::{capability_slice_csv, capability_slice_view};
pub use heatmap::{heatmap_or_map, heatmap_view, map_csv, planar_axes, values_view, Grid, Shading};
pub use payload::{payload_csv, payload_view};
pub use planar::{arm_view, polytopes_view, workspace_view, ArmOptions};
pub use spatial::{
    chain_arm_view, chain_polytopes_view, joint_unit, principal_ellipses, Reference, ViewDirection,
};

/// What a figure could not be made of.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The core refused the design or configuration.
    #[error(transparent)]
    Design(#[from] opspace::DesignError),
    /// The SVG could not be rasterised, or the size is out of range.
    #[cfg_attr(not(feature = "png"), allow(dead_code))]
    #[error("png: {0}")]
    Png(String),
}

/// The largest PNG side (pixels).
pub const MAX_PNG_SIDE: u32 = 8192;

/// A perceptual blue–green–yellow colour ramp for t in [0, 1] (the explorer's heatmaps).
#[must_use]
pub fn colormap(t: f64) -> [u8; 3] {
    const STOPS: [[f32; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) } as f32 * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f32;
    let c = |k: usize| (STOPS[i][k] + f * (STOPS[i + 1][k] - STOPS[i][k])) as u8;
    [c(0), c(1), c(2)]
}

/// DejaVu Sans ExtraLight cut down to the accelerations' letters (assets/fonts/README.md).
#[cfg(feature = "png")]
const ACCENTS: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans-ExtraLight-accents.ttf");

/// The SVG `svg` as a PNG `width` pixels wide (the height in proportion). Feature `png`.
///
/// # Errors
/// [`FigureError::Png`] for a width of 0 or above [`MAX_PNG_SIDE`], or an SVG resvg
/// cannot read.
#[cfg(feature = "png")]
pub fn png(svg: &str, width: u32) -> Result<Vec<u8>, FigureError> {
    if width == 0 || width > MAX_PNG_SIDE {
        return Err(FigureError::Png(format!(
            "width {width}: give 1 to {MAX_PNG_SIDE} pixels"
        )));
    }
    let mut options = resvg::usvg::Options::default();
    {
        let fonts = options.fontdb_mut();
        fonts.load_font_data(epaint_default_fonts::UBUNTU_LIGHT.to_vec());
        fonts.load_font_data(epaint_default_fonts::HACK_REGULAR.to_vec());
        // ẍ and the combining diaeresis of z̈, which Ubuntu Light lacks (assets/fonts).
        fonts.load_font_data(ACCENTS.to_vec());
        fonts.set_sans_serif_family("Ubuntu");
        fonts.set_monospace_family("Hack");
    }
    options.font_family = "Ubuntu".to_owned();
    let tree = resvg::usvg::Tree::from_str(svg, &options)
        .map_err(|e| FigureError::Png(format!("the SVG: {e}")))?;
    let size = tree.size();
    let scale = f64::from(width) / f64::from(size.width());
    let height = (f64::from(size.height()) * scale).round().max(1.0);
    if height > f64::from(MAX_PNG_SIDE) {
        return Err(FigureError::Png(format!(
            "width {width} makes the height {height} pixels, above {MAX_PNG_SIDE}"
        )));
    }
    let mut pixmap = resvg::tiny_skia::Pixmap::new(width, height as u32)
        .ok_or_else(|| FigureError::Png(format!("no {width} × {height} image")))?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale as f32, scale as f32),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| FigureError::Png(e.to_string()))
}

/// The figure named on a command line: a [`opspace::Figure::name`] (`iso_accel_zero`) or
/// its short form (`r0`, `rv`, `cost`, `weight`, `iso_force`).
#[must_use]
pub fn figure_named(name: &str) -> Option<opspace::Figure> {
    use opspace::Figure;
    match name {
        "r0" => Some(Figure::IsoAccelZero),
        "rv" => Some(Figure::IsoAccelMaxSpeed),
        "cost" => Some(Figure::LocalCost),
        _ => Figure::from_name(name),
    }
}

/// Whether a map of `figure` is coloured by its logarithm (condition numbers and the
/// cost span decades), as the explorer's heatmap colours it.
#[must_use]
pub fn log_scaled(figure: opspace::Figure) -> bool {
    use opspace::Figure;
    matches!(
        figure,
        Figure::CondEZero | Figure::CondEMaxSpeed | Figure::LocalCost
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "png")]
    #[test]
    fn png_is_the_requested_width_and_refuses_a_bad_size() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100" viewBox="0 0 200 100"><rect width="100%" height="100%" fill="white"/><text x="10" y="50" font-family="sans-serif">r0 = 1 m/s²</text></svg>"#;
        let bytes = png(svg, 400).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        // IHDR: width and height, big-endian, at bytes 16..24.
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((w, h), (400, 200));
        // The text was drawn: some pixel is not white.
        let with_text = png(svg, 200).unwrap();
        let blank = png(&svg.replace("r0 = 1 m/s²", ""), 200).unwrap();
        assert_ne!(with_text, blank, "the embedded font drew the text");
        assert!(png(svg, 0).is_err());
        assert!(png(svg, MAX_PNG_SIDE + 1).is_err());
        assert!(png("<svg", 100).is_err());
    }

    #[cfg(feature = "png")]
    #[test]
    fn the_accelerations_letters_are_drawn_not_boxes() {
        // Found (issue 24): ẍ and z̈ drew as the font's empty box, the glyph it draws for a
        // character it lacks (U+E000, a private-use character, draws that box).
        let drawn = |text: &str| {
            let svg = format!(
                r#"<svg xmlns="http://www.w3.org/2000/svg" width="60" height="40"><rect width="100%" height="100%" fill="white"/><text x="10" y="30" font-family="sans-serif" font-size="20">{text}</text></svg>"#
            );
            png(&svg, 60).unwrap()
        };
        assert_ne!(drawn("\u{1e8d}"), drawn("\u{e000}"), "ẍ");
        assert_ne!(drawn("z\u{308}"), drawn("z\u{e000}"), "z̈");
        assert_ne!(drawn("z\u{308}"), drawn("z"), "z̈ has its dots");
        assert_ne!(drawn("\u{ff}"), drawn("\u{e000}"), "ÿ");
    }

    #[test]
    fn the_ramp_runs_from_purple_to_yellow() {
        assert_eq!(colormap(0.0), [68, 1, 84]);
        assert_eq!(colormap(1.0), [253, 231, 37]);
        assert_eq!(colormap(f64::NAN), colormap(0.0));
    }
}
