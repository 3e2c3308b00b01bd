//! `opspace figure`: a view as a figure for a report, drawn by `opspace-figures` (the
//! explorer's Export buttons call the same functions): SVG, PNG at a chosen width, or for
//! a heatmap the map as CSV, the format from the extension of `--out`.

use std::path::Path;

use opspace::dynamics::kinematics::Elbow;
use opspace::model::{AnyDesign, SerialChain};
use opspace::{Arm, Design, MapRequest};
use opspace_figures::{ArmOptions, Grid, ViewDirection};

use crate::spatial::ModelArgs;
use crate::{argument_error, fail, parse_axes, parse_grid, Failure};

/// What `opspace figure` was asked for.
pub struct FigureArgs<'a> {
    /// The design argument.
    pub design: &'a str,
    /// arm, polytopes, workspace or heatmap.
    pub view: &'a str,
    /// `--q`.
    pub q: Option<&'a str>,
    /// `--beside`.
    pub beside: &'a [String],
    /// `--figure` (heatmap).
    pub figure: &'a str,
    /// `--grid`.
    pub grid: &'a str,
    /// `--space` (planar heatmap).
    pub space: &'a str,
    /// `--joints` (heatmap).
    pub joints: &'a str,
    /// `--ellipsoids`.
    pub ellipsoids: bool,
    /// `--width` (PNG, pixels).
    pub width: u32,
    /// `--yaw`, `--pitch` (spatial views, degrees).
    pub yaw: f64,
    /// As above.
    pub pitch: f64,
    /// `--out`.
    pub out: &'a Path,
    /// The capability view's options.
    pub slice: &'a SliceArgs,
    /// The payload view's options.
    pub payload: &'a PayloadArgs,
    /// The model arguments.
    pub model: &'a ModelArgs,
}

/// The options of the capability view (`--view capability`).
#[derive(Debug, Clone, clap::Args)]
pub struct SliceArgs {
    /// The capability view's plane: x=, y= or z= an offset in metres (default z=0.3).
    #[arg(long, allow_hyphen_values = true)]
    pub slice: Option<String>,
    /// The capability view's statistic over the configurations that reach a voxel: best,
    /// mean, worst, count, or orientation (the share of 64 approach directions of the tool
    /// reached in it).
    #[arg(long, default_value = "best")]
    pub stat: String,
    /// Configurations of the capability map.
    #[arg(long, default_value_t = 1 << 18)]
    pub samples: usize,
    /// The capability map's voxel edge (m).
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    pub voxel: f64,
    /// The capability map's seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// The options of the payload view (`--view payload`).
#[derive(Debug, Clone, clap::Args)]
pub struct PayloadArgs {
    /// The payload view's masses: FROM:TO:COUNT in kg (COUNT masses evenly spaced).
    #[arg(long, default_value = "0:10:21", allow_hyphen_values = true)]
    pub masses: String,
    /// The payload view: mark the largest payload that keeps r0 at or above this (m/s²).
    #[arg(long, allow_negative_numbers = true)]
    pub keep_r0: Option<f64>,
}

/// `--masses 0:10:21`: the masses (kg).
fn parse_masses(text: &str) -> Result<Vec<f64>, Failure> {
    let bad = |why: &str| {
        fail(format!(
            "--masses: {text:?}: {why}; give FROM:TO:COUNT in kg, for example 0:10:21"
        ))
    };
    let parts: Vec<&str> = text.split(':').collect();
    let [from, to, count] = parts.as_slice() else {
        return Err(bad("three fields"));
    };
    let number = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    let (Some(from), Some(to)) = (number(from), number(to)) else {
        return Err(bad("FROM and TO are numbers"));
    };
    let count: usize = count
        .trim()
        .parse()
        .ok()
        .filter(|c| (2..=1000).contains(c))
        .ok_or_else(|| bad("COUNT is 2 to 1000"))?;
    if !(0.0 <= from && from < to) {
        return Err(bad("0 ≤ FROM < TO"));
    }
    Ok((0..count)
        .map(|k| from + (to - from) * k as f64 / (count - 1) as f64)
        .collect())
}

/// The payload view: r0, rv and the isotropic force at `--q` (default the home
/// configuration) against the payload's mass, drawn or as CSV.
fn payload_view(a: &FigureArgs<'_>, format: Format) -> Result<Vec<u8>, Failure> {
    use opspace::analysis::payload::{largest_payload, payload_curve};
    let masses = parse_masses(&a.payload.masses)?;
    let design = crate::spatial::load(a.design, a.model)?;
    let chain = design.chain().map_err(|e| fail(e.to_string()))?;
    let (q, at) = match a.q {
        Some(text) => (
            crate::configuration(text, a.design, &chain)?,
            format!("q = ({text})"),
        ),
        None => (
            crate::home_of(a.design, &chain),
            "the home configuration".to_owned(),
        ),
    };
    let curve = payload_curve(&design, &q, &masses).map_err(|e| argument_error(&e))?;
    if format == Format::Csv {
        return Ok(opspace_figures::payload_csv(&curve).into_bytes());
    }
    let keep = match a.payload.keep_r0 {
        Some(r0) => Some((
            r0,
            largest_payload(&design, &q, r0)
                .map_err(|e| argument_error(&e.with_field("--keep-r0")))?,
        )),
        None => None,
    };
    let svg = opspace_figures::payload_view(&curve, design.name(), &at, keep);
    match format {
        Format::Png => {
            opspace_figures::png(&svg, a.width).map_err(|e| fail(format!("--width: {e}")))
        }
        _ => Ok(svg.into_bytes()),
    }
}

/// `--slice x=0.2`: the axis (0, 1, 2) and the offset (m).
fn parse_slice(text: &str) -> Result<(usize, f64), Failure> {
    let bad = || {
        fail(format!(
            "--slice: {text:?}: give the plane as x=, y= or z= and an offset in metres, for example z=0.3"
        ))
    };
    let (axis, offset) = text.split_once('=').ok_or_else(bad)?;
    let axis = ["x", "y", "z"]
        .iter()
        .position(|a| *a == axis.trim())
        .ok_or_else(bad)?;
    let offset: f64 = offset.trim().parse().map_err(|_| bad())?;
    if !offset.is_finite() {
        return Err(bad());
    }
    Ok((axis, offset))
}

/// The capability view: the map of the design, its slice, drawn or as CSV.
fn capability_view(
    a: &FigureArgs<'_>,
    figure: opspace::Figure,
    format: Format,
) -> Result<Vec<u8>, Failure> {
    use opspace::workspace::capability::{
        CapabilityMap, CapabilityRequest, Resolution, Statistic, CAPABILITY_FIGURES,
    };
    if !CAPABILITY_FIGURES.contains(&figure) {
        let names: Vec<&str> = CAPABILITY_FIGURES.iter().map(|f| f.name()).collect();
        return Err(fail(format!(
            "--figure: {:?}: a capability map keeps r0, rv, cost or {}",
            a.figure,
            names.join(", ")
        )));
    }
    let statistic = Statistic::from_name(&a.slice.stat).ok_or_else(|| {
        fail(format!(
            "--stat: {:?}: best, mean, worst, count or orientation",
            a.slice.stat
        ))
    })?;
    let (axis, offset) = parse_slice(a.slice.slice.as_deref().unwrap_or("z=0.3"))?;
    let design = crate::spatial::load(a.design, a.model)?;
    let request = CapabilityRequest {
        resolution: Resolution::Edge(a.slice.voxel),
        samples: a.slice.samples,
        seed: a.slice.seed,
    };
    let map =
        CapabilityMap::of_design(&design, &request).map_err(crate::capability::option_error)?;
    let slice = map.slice(axis, offset).map_err(|e| fail(e.to_string()))?;
    if format == Format::Csv {
        return Ok(opspace_figures::capability_slice_csv(&map, &slice, figure).into_bytes());
    }
    let svg =
        opspace_figures::capability_slice_view(&map, &slice, figure, statistic, design.name());
    match format {
        Format::Png => {
            opspace_figures::png(&svg, a.width).map_err(|e| fail(format!("--width: {e}")))
        }
        _ => Ok(svg.into_bytes()),
    }
}

/// Why a spatial arm has no workspace view.
const WORKSPACE_IS_PLANAR: &str = "--view: workspace draws planar designs (Figs. 5 and 6); \
     for a spatial arm use arm, polytopes or heatmap";

/// The written format.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Format {
    Svg,
    Png,
    Csv,
}

pub(crate) fn format_of(path: &Path) -> Result<Format, Failure> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("svg") => Ok(Format::Svg),
        Some("png") => Ok(Format::Png),
        Some("csv") => Ok(Format::Csv),
        Some(other) => Err(fail(format!(
            "--out: .{other}: name the file F.svg, F.png or (a heatmap's map) F.csv"
        ))),
        None => Err(fail("--out: name the file F.svg, F.png or F.csv")),
    }
}

/// A planar design's (name, arm, q): `--q` or the preset's home (0.5 rad each otherwise).
fn planar(design: Design, arg: &str, q: Option<&str>) -> Result<(String, Arm, Vec<f64>), Failure> {
    let arm = Arm::try_new(&design)?;
    let q = match q {
        Some(text) => {
            crate::configuration(text, arg, &opspace::model::planar_chain::chain_of(&arm)?)?
        }
        None => arg
            .strip_prefix("preset:")
            .and_then(opspace::preset_home)
            .unwrap_or_else(|| vec![0.5; arm.dof()]),
    };
    Ok((design.name, arm, q))
}

/// How a heatmap's CSV is written as `opspace map --format csv` writes it: the space, the
/// elbow of a Cartesian map (the sign of q2) and the other joints (`--q`, or what the
/// heatmap takes without it: a planar preset's home, 0.5 rad each otherwise; a chain's home).
///
/// # Errors
/// A one-line message naming the argument at fault.
pub(crate) fn heatmap_map_options(
    design: &str,
    space: &str,
    q: Option<&str>,
    model: &crate::spatial::ModelArgs,
) -> Result<(crate::SpaceArg, crate::ElbowArg, Option<String>), Failure> {
    let space = match space {
        "joint" => crate::SpaceArg::Joint,
        "cartesian" => crate::SpaceArg::Cartesian,
        other => return Err(fail(format!("--space: {other:?}: joint or cartesian"))),
    };
    let q = match crate::spatial::load(design, model)? {
        AnyDesign::Planar(d) => Some(planar(d, design, q)?.2),
        AnyDesign::Chain(c) => {
            let chain = SerialChain::try_new(&c)?;
            q.map(|t| crate::configuration(t, design, &chain))
                .transpose()?
        }
    };
    let elbow = if q.as_ref().and_then(|q| q.get(1)).is_some_and(|v| *v < 0.0) {
        crate::ElbowArg::Negative
    } else {
        crate::ElbowArg::Positive
    };
    let text = q.map(|q| q.iter().map(f64::to_string).collect::<Vec<_>>().join(","));
    Ok((space, elbow, text))
}

/// The figure's bytes.
///
/// # Errors
/// A one-line message naming the argument at fault.
pub fn figure_command(a: &FigureArgs<'_>) -> Result<Vec<u8>, Failure> {
    let format = format_of(a.out)?;
    if !matches!(
        a.view,
        "arm" | "polytopes" | "workspace" | "heatmap" | "capability" | "payload"
    ) {
        return Err(fail(format!(
            "--view: {:?}: arm, polytopes, workspace, heatmap, capability or payload",
            a.view
        )));
    }
    if a.view == "payload" {
        return payload_view(a, format);
    }
    if format == Format::Csv && !matches!(a.view, "heatmap" | "capability") {
        return Err(fail(format!(
            "--out: .csv is the map of a heatmap (--view heatmap); the {} view is SVG or PNG",
            a.view
        )));
    }
    if !a.beside.is_empty() && a.view != "workspace" {
        return Err(fail("--beside: only for the workspace view"));
    }
    let options = ArmOptions {
        ellipsoids: a.ellipsoids,
    };
    let view = ViewDirection {
        yaw: a.yaw.to_radians(),
        pitch: a.pitch.to_radians(),
    };
    let figure = opspace_figures::figure_named(a.figure).ok_or_else(|| {
        let names: Vec<&str> = opspace::Figure::ALL.iter().map(|f| f.name()).collect();
        fail(format!(
            "--figure: {:?}: r0, rv, cost or one of {}",
            a.figure,
            names.join(", ")
        ))
    })?;
    if a.view == "capability" {
        return capability_view(a, figure, format);
    }
    let svg = match crate::spatial::load(a.design, a.model)? {
        AnyDesign::Planar(design) => {
            let (name, arm, q) = planar(design, a.design, a.q)?;
            match a.view {
                "arm" | "polytopes" => {
                    if a.q.is_none() {
                        return Err(fail(format!("--q: required for the {} view", a.view)));
                    }
                    if a.view == "arm" {
                        opspace_figures::arm_view(&arm, &name, &q, options, None)
                    } else {
                        opspace_figures::polytopes_view(&arm, &name, &q, options)
                    }
                    .map_err(figure_error)?
                }
                "workspace" => {
                    let mut designs = vec![(name, arm, q)];
                    for other in a.beside {
                        match crate::spatial::load(other, a.model)? {
                            AnyDesign::Planar(d) => designs.push(planar(d, other, a.q)?),
                            AnyDesign::Chain(_) => {
                                return Err(fail(format!(
                                    "--beside: {other} is a spatial arm; the workspace view compares planar designs"
                                )))
                            }
                        }
                    }
                    opspace_figures::workspace_view(&designs).map_err(figure_error)?
                }
                _ => {
                    let [nx, ny] = parse_grid(a.grid)?;
                    let mut req = match a.space {
                        "joint" => MapRequest::joint(nx, ny),
                        "cartesian" => MapRequest::cartesian(
                            nx,
                            ny,
                            if q.get(1).is_some_and(|v| *v < 0.0) {
                                Elbow::Negative
                            } else {
                                Elbow::Positive
                            },
                        ),
                        other => {
                            return Err(fail(format!("--space: {other:?}: joint or cartesian")))
                        }
                    };
                    req.axes = parse_axes(a.joints)?;
                    req.base_q.clone_from(&q);
                    let map =
                        opspace::workspace::map(&arm, &req).map_err(|e| argument_error(&e))?;
                    let (names, unit) = opspace_figures::planar_axes(req.space, req.axes);
                    let grid = Grid {
                        x: &map.x,
                        y: &map.y,
                        cells: &map.samples,
                        names: [&names[0], &names[1]],
                        units: [unit, unit],
                    };
                    // (A heatmap's CSV is streamed by the caller, as `map` writes it.)
                    opspace_figures::heatmap_or_map(&grid, figure, &name, false)
                }
            }
        }
        AnyDesign::Chain(design) => {
            let chain = SerialChain::try_new(&design)?;
            let q = match a.q {
                Some(text) => crate::configuration(text, a.design, &chain)?,
                None => crate::home_of(a.design, &chain),
            };
            let name = design.name.clone();
            match a.view {
                "arm" => opspace_figures::chain_arm_view(&chain, &name, &q, view, options, None)
                    .map_err(figure_error)?,
                "polytopes" => {
                    opspace_figures::chain_polytopes_view(&chain, &name, &q, view, options)
                        .map_err(figure_error)?
                }
                "workspace" => return Err(fail(WORKSPACE_IS_PLANAR)),
                _ => {
                    if a.space != "joint" {
                        return Err(fail("--space: a spatial arm's heatmap is over two joints"));
                    }
                    let joints = parse_axes(a.joints)?;
                    let grid = parse_grid(a.grid)?;
                    let map = opspace::workspace::chain::chain_map(&chain, joints, Some(&q), grid)
                        .map_err(|e| argument_error(&e))?;
                    let names = [format!("q{}", joints[0] + 1), format!("q{}", joints[1] + 1)];
                    let units = joints.map(|j| opspace_figures::joint_unit(&chain, j));
                    let grid = Grid {
                        x: &map.x,
                        y: &map.y,
                        cells: &map.samples,
                        names: [&names[0], &names[1]],
                        units,
                    };
                    // (A heatmap's CSV is streamed by the caller, as `map` writes it.)
                    opspace_figures::heatmap_or_map(&grid, figure, &name, false)
                }
            }
        }
    };
    match format {
        Format::Png => {
            opspace_figures::png(&svg, a.width).map_err(|e| fail(format!("--width: {e}")))
        }
        _ => Ok(svg.into_bytes()),
    }
}

fn figure_error(e: opspace_figures::FigureError) -> Failure {
    match e {
        opspace_figures::FigureError::Design(d) => argument_error(&d),
        other => fail(other.to_string()),
    }
}
