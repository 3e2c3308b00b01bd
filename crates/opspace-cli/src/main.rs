//! `opspace`: the command-line front end of OpSpace Explorer. JSON in, JSON out.
//!
//! Every command prints one JSON document (or CSV) on stdout; any error prints one line
//! `error: <field or argument>: <what is wrong>` on stderr and exits with status 2. A write
//! to a closed pipe (`opspace map … | head`) ends the program quietly with status 0.

use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::error::{ContextKind, ContextValue, ErrorKind};
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand, ValueEnum};
use opspace::dynamics::kinematics::Elbow;
use opspace::model::{all_preset_names, AnyDesign};
use opspace::optimize::{self, Constraints, Objective, OptimizeOptions};
use opspace::{
    analyze, summary, Arm, Design, DesignError, Figure, MapRequest, MapRows, Sample, Space,
};
use render::number;
use serde_json::{json, Value};

mod capability;
mod drives;
mod figure;
mod sweep;
use sweep::sweep_command;
mod progress;
mod render;
mod spatial;

use spatial::ModelArgs;

#[derive(Parser)]
#[command(
    name = "opspace",
    version,
    about = "Operational-space dynamic performance of robot arms, planar or from a URDF (Khatib & Burdick 1986)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum SpaceArg {
    Joint,
    Cartesian,
}

#[derive(Clone, Copy, ValueEnum)]
enum FormatArg {
    Json,
    Csv,
}

/// `eval`'s output.
#[derive(Clone, Copy, ValueEnum)]
enum EvalFormat {
    /// Every quantity, as JSON.
    Json,
    /// The figures a designer reads, with their units, as a short table.
    Text,
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum ElbowArg {
    Positive,
    Negative,
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum ObjectiveArg {
    PaperCost,
    IsoAccel,
}

#[derive(Subcommand)]
enum Command {
    /// List the built-in designs (planar arms, then spatial robots).
    Presets,
    /// Print a built-in design as JSON.
    Preset {
        /// One of the names `opspace presets` lists.
        name: String,
    },
    /// Write a URDF's chain as the project's design JSON (notes on stderr say which tip,
    /// and which joints and links were locked and lumped).
    Import {
        /// The URDF file.
        urdf: String,
        #[command(flatten)]
        model: ModelArgs,
    },
    /// Analyse one configuration.
    Eval {
        /// A design file, a URDF, or `preset:NAME`.
        design: String,
        /// Joint angles (rad; m for prismatic joints), comma-separated, one per joint; or
        /// `home` (the design's home configuration) or `mid` (the middle of each joint's range).
        #[arg(long, allow_hyphen_values = true)]
        q: String,
        /// Joint velocities for `jdot_qdot` (rad/s), comma-separated; zero if absent.
        #[arg(long, allow_hyphen_values = true)]
        qd: Option<String>,
        /// `json` (every quantity) or `text` (the figures a designer reads, with units).
        #[arg(long, value_enum, default_value = "json")]
        format: EvalFormat,
        #[command(flatten)]
        model: ModelArgs,
    },
    /// A view as a figure for a report, for a planar or a spatial arm: SVG (vector lines and
    /// text, axes with units, legends), PNG at --width pixels, or for a heatmap its map as
    /// CSV, the format from --out's extension.
    Figure {
        /// A design file, a URDF, or `preset:NAME`.
        design: String,
        /// The view: `arm` (the arm and its polytopes at --q), `capability` (a slice of the
        /// capability map, --slice z=0.3, coloured by --figure's --stat), `payload` (r0, rv
        /// and the isotropic force at --q against the payload's mass, --masses), `polytopes` (the
        /// acceleration and force polytopes on their own axes, at --q), `workspace` (D_a0
        /// over the workspace of planar designs, Figs. 5 and 6; --q picks the elbow) or
        /// `heatmap` (--figure over two joints, or for a planar arm over x, y).
        #[arg(long, default_value = "arm")]
        view: String,
        /// Joint angles (rad), comma-separated, one per joint (the heatmap's other joints);
        /// or `home` or `mid` (the middle of each joint's range).
        #[arg(long, allow_hyphen_values = true)]
        q: Option<String>,
        /// More designs drawn beside the first on the same scale (workspace view):
        /// `--beside preset:khatib-burdick-1986-optimized` gives the paper's Figs. 5 and 6.
        #[arg(long)]
        beside: Vec<String>,
        /// The heatmap's figure: r0, rv, cost, or a map figure's name (iso_force, …).
        #[arg(long, default_value = "r0")]
        figure: String,
        /// The heatmap's cells as NXxNY.
        #[arg(long, default_value = "128x128", allow_hyphen_values = true)]
        grid: String,
        /// The planar heatmap's space: joint or cartesian.
        #[arg(long, default_value = "joint")]
        space: String,
        /// The heatmap's two joints (numbered from 1), comma-separated.
        #[arg(long, default_value = "1,2", allow_hyphen_values = true)]
        joints: String,
        /// Draw the dynamic manipulability ellipsoids beside the polytopes.
        #[arg(long)]
        ellipsoids: bool,
        /// A PNG's width in pixels (the height in proportion).
        #[arg(long, default_value_t = 1280)]
        width: u32,
        /// A spatial arm's view: the turn about the vertical (degrees).
        #[arg(long, default_value_t = 51.6, allow_hyphen_values = true)]
        yaw: f64,
        /// A spatial arm's view: the elevation (degrees).
        #[arg(long, default_value_t = 25.8, allow_hyphen_values = true)]
        pitch: f64,
        /// Where to write it: F.svg, F.png or F.csv.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        slice: figure::SliceArgs,
        #[command(flatten)]
        payload_view: figure::PayloadArgs,
        #[command(flatten)]
        model: ModelArgs,
    },
    /// A workspace map, or its averages with --summary.
    Map {
        /// A design file, a URDF, or `preset:NAME`.
        design: String,
        /// Cells as NXxNY, for example 128x128. Default: 128x128 for a map, 256x256 (the
        /// reproduction's grid, docs/reproduction.md) for --summary.
        #[arg(long, allow_hyphen_values = true)]
        grid: Option<String>,
        /// Joint-space grid over the workspace box, or Cartesian grid (n = 2). Default: the
        /// joint grid for a map; for --summary the tool's one sampling of the averages
        /// (Cartesian for a two-link arm, joint otherwise), as the explorer and optimize use.
        #[arg(long, value_enum)]
        space: Option<SpaceArg>,
        /// Print only the workspace averages and the global cost.
        #[arg(long)]
        summary: bool,
        /// Output format of the map.
        #[arg(long, value_enum, default_value = "json")]
        format: FormatArg,
        /// Elbow of a Cartesian map (a summary uses both).
        #[arg(long, value_enum, default_value = "positive")]
        elbow: ElbowArg,
        /// The two joints of a joint-space map (numbered from 1), for example 1,2.
        #[arg(
            long,
            alias = "joints",
            default_value = "1,2",
            allow_hyphen_values = true
        )]
        axes: String,
        /// The other joints' angles for a joint-space map (rad), comma-separated; a spatial
        /// arm's default is its home configuration.
        #[arg(long, alias = "at", allow_hyphen_values = true)]
        base_q: Option<String>,
        /// Configurations of a spatial arm's summary (randomised Halton over the joint box).
        #[arg(long)]
        samples: Option<usize>,
        /// Seed of a spatial arm's summary.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[command(flatten)]
        model: ModelArgs,
    },
    /// Where in space the arm is strong: a Cartesian capability map. The tool positions of
    /// --samples configurations of the joint box (the summaries' quasi-random sequence) are
    /// binned into voxels; each reached voxel is a row with its centre x, y, z (m), how
    /// many configurations reach it, the best, mean and worst of r0, rv, the isotropic
    /// force, ‖E0‖, κ(E0) and the local cost over them, and the configuration of the best
    /// r0 (best_q1 … best_qn, joints numbered from 1). Written to --out as CSV or JSON.
    Capability {
        /// A design file, a URDF, or `preset:NAME`.
        design: String,
        /// The voxel edge (m); default 0.05.
        #[arg(long, conflicts_with = "cells", allow_negative_numbers = true)]
        voxel: Option<f64>,
        /// Voxels along the longest side of the tool's bounding box, instead of --voxel.
        #[arg(long)]
        cells: Option<usize>,
        /// Configurations of the joint box.
        #[arg(long, default_value_t = 1 << 18)]
        samples: usize,
        /// Seed of the sequence's rotations (one seed, one map).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// The map's file: `.csv` or `.json`.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        model: ModelArgs,
    },
    /// Optimize a design (paper section 5 and 6) and write it to --out.
    Optimize(OptimizeCmd),
}

/// Which link carries a drive's mass.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub(crate) enum PlacementArg {
    /// The link before the joint (the base for the first).
    Before,
    /// The link the joint moves.
    After,
}

impl PlacementArg {
    /// The core's placement.
    pub(crate) fn core(self) -> opspace::model::actuator::Placement {
        match self {
            Self::Before => opspace::model::actuator::Placement::Before,
            Self::After => opspace::model::actuator::Placement::After,
        }
    }
}

/// What `opspace optimize` was asked for.
#[derive(clap::Args)]
pub(crate) struct OptimizeCmd {
    /// The starting design file, or `preset:NAME`.
    pub(crate) design: String,
    #[command(flatten)]
    pub(crate) model: ModelArgs,
    /// Where to write the optimized design.
    #[arg(long)]
    pub(crate) out: PathBuf,
    /// `paper` (fitted structural model), `paper-eq35` (eq. 35 literally) or a constraints file.
    #[arg(long, default_value = "paper")]
    pub(crate) constraints: String,
    /// The objective.
    #[arg(long, value_enum, default_value = "iso-accel")]
    pub(crate) objective: ObjectiveArg,
    /// Upper bound on the sum of peak torques (N·m).
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) torque_budget: Option<f64>,
    /// Seed of the multi-start.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub(crate) seed: u64,
    /// Iteration limit.
    #[arg(long, default_value_t = 400, allow_negative_numbers = true)]
    pub(crate) max_iterations: usize,
    /// Extra starts from seeded points after the given design.
    #[arg(long, default_value_t = 1)]
    pub(crate) restarts: usize,
    /// Free the link masses between the structural bound and --mass-factor-max times it.
    #[arg(long)]
    pub(crate) free_masses: bool,
    /// Free the link inertias likewise.
    #[arg(long)]
    pub(crate) free_inertias: bool,
    /// The upper end of a free mass or inertia, as a multiple of its structural bound.
    #[arg(long)]
    pub(crate) mass_factor_max: Option<f64>,
    /// The torque–acceleration trade-off: optimize at each of COUNT budgets from LOW to
    /// HIGH N·m (`500:1200:15`); --out is then a folder, receiving each design and the
    /// table sweep.json and sweep.csv.
    #[arg(long, value_name = "LOW:HIGH:COUNT", allow_hyphen_values = true)]
    pub(crate) sweep_budget: Option<String>,
    /// Designs to place on the sweep's table beside the curve (for example
    /// `preset:khatib-burdick-1986-optimized`, the paper's Fig. 6).
    #[arg(long)]
    pub(crate) mark: Vec<String>,
    #[command(flatten)]
    pub(crate) drives: drives::DriveCmd,
}

/// A failure to report: the message names the field or argument.
enum Failure {
    /// One line for stderr, without the `error: ` prefix.
    Message(String),
    /// Stdout is a closed pipe: stop quietly.
    ClosedPipe,
}

impl From<DesignError> for Failure {
    fn from(e: DesignError) -> Self {
        Self::Message(e.to_string())
    }
}

fn fail(msg: impl Into<String>) -> Failure {
    Failure::Message(msg.into())
}

/// A write error on stdout: quiet for a closed pipe, an error line otherwise (a full
/// disk, a file-size limit).
fn stdout_error(e: &io::Error) -> Failure {
    if e.kind() == io::ErrorKind::BrokenPipe {
        Failure::ClosedPipe
    } else {
        fail(format!("stdout: cannot write the output: {e}"))
    }
}

/// Largest design or constraints file read (bytes): a design is a few kilobytes.
const MAX_INPUT_BYTES: u64 = 16 << 20;

/// The text of an input file, refused past [`MAX_INPUT_BYTES`] (`/dev/zero` is not read
/// until memory runs out).
fn read_input(arg: &str, path: &str) -> Result<String, Failure> {
    let file =
        std::fs::File::open(path).map_err(|e| fail(format!("{arg}: cannot read {path}: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| fail(format!("{arg}: cannot read {path}: {e}")))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(fail(format!(
            "{arg}: {path} is larger than {} MiB, too large for a design study file",
            MAX_INPUT_BYTES >> 20
        )));
    }
    String::from_utf8(bytes).map_err(|e| fail(format!("{arg}: {path} is not UTF-8 text ({e})")))
}

/// A planar design for the commands that have no spatial form yet (`optimize`).
fn read_design(arg: &str, model: &ModelArgs) -> Result<Design, Failure> {
    match spatial::load(arg, model)? {
        AnyDesign::Planar(d) => Ok(d),
        AnyDesign::Chain(_) => Err(fail(format!(
            "design: {arg} is a spatial arm; optimizing a spatial arm's design is not supported yet \
             (eval and map are)"
        ))),
    }
}

fn unknown_preset(name: &str) -> Failure {
    fail(format!(
        "preset: unknown name {name:?}; known: {}",
        all_preset_names().join(", ")
    ))
}

fn parse_list(arg: &str, text: &str) -> Result<Vec<f64>, Failure> {
    text.split(',')
        .map(|s| {
            let s = s.trim();
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| fail(format!("{arg}: {s:?} is not a finite number")))
        })
        .collect()
}

fn parse_grid(text: &str) -> Result<[usize; 2], Failure> {
    let bad = || {
        fail(format!(
            "--grid: expected NXxNY such as 128x128, got {text:?}"
        ))
    };
    let (a, b) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    Ok([
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    ])
}

/// `--q` as a user gives it: joint values (rad; m for prismatic joints), comma-separated,
/// or `home` (the design's home: a preset's, a chain design's `home`, each joint's 0
/// clamped into its range otherwise) or `mid` (the middle of each joint's range).
pub(crate) fn configuration(
    text: &str,
    design_arg: &str,
    chain: &opspace::model::SerialChain,
) -> Result<Vec<f64>, Failure> {
    match text.trim() {
        "home" => Ok(home_of(design_arg, chain)),
        "mid" => Ok(chain
            .workspace()
            .joint_ranges()
            .iter()
            .map(|r| 0.5 * (r.min + r.max))
            .collect()),
        _ => parse_list("--q", text),
    }
}

/// The home configuration of the design `design_arg` names (a preset's own, else the
/// chain's).
pub(crate) fn home_of(design_arg: &str, chain: &opspace::model::SerialChain) -> Vec<f64> {
    design_arg
        .strip_prefix("preset:")
        .and_then(opspace::model::any_preset_home)
        .unwrap_or_else(|| chain.home().to_vec())
}

/// `alias` if the command line used it (`--alias V` or `--alias=V`), else `name`: a
/// message names an option as the user typed it.
pub(crate) fn as_typed(name: &'static str, alias: &'static str) -> &'static str {
    let used = std::env::args_os().any(|a| {
        a.to_str().is_some_and(|a| {
            a == alias || a.strip_prefix(alias).is_some_and(|r| r.starts_with('='))
        })
    });
    if used {
        alias
    } else {
        name
    }
}

/// The option that gives a joint-space map's two joints (`--axes`, or its alias and the
/// figure's `--joints`).
pub(crate) fn axes_option() -> &'static str {
    as_typed("--axes", "--joints")
}

/// Two joints as the user numbers them (from 1), as the core's indices (from 0).
fn parse_axes(text: &str) -> Result<[usize; 2], Failure> {
    let bad = || {
        fail(format!(
            "{}: expected two joint numbers (counted from 1) such as 1,2, got {text:?}",
            axes_option()
        ))
    };
    let (a, b) = text.split_once(',').ok_or_else(bad)?;
    let number = |t: &str| match t.trim().parse::<usize>() {
        Ok(k) if k >= 1 => Ok(k - 1),
        _ => Err(bad()),
    };
    Ok([number(a)?, number(b)?])
}

fn eval(design_arg: &str, q: &str, qd: Option<&str>, model: &ModelArgs) -> Result<Value, Failure> {
    let design = match spatial::load(design_arg, model)? {
        AnyDesign::Planar(d) => d,
        AnyDesign::Chain(c) => return spatial::eval_chain(&c, design_arg, q, qd),
    };
    let arm = Arm::try_new(&design)?;
    let q = configuration(
        q,
        design_arg,
        &opspace::model::planar_chain::chain_of(&arm)?,
    )?;
    let qd = qd
        .map(|t| parse_list("--qd", t))
        .transpose()?
        .unwrap_or_default();
    let a = analyze(&arm, &q, &qd).map_err(|e| argument_error(&e))?;
    let mut out = render::analysis_keys(&a, &design.name, &json!(design.payload));
    out["tool_in_base"] = json!(a.placement.tool_in_plane());
    Ok(out)
}

/// A core error about a command-line value, named as the argument (`q[1]` becomes
/// `--q[1]`, `base_q` `--base-q`, `grid` `--grid`); other errors as they are.
fn argument_error(e: &DesignError) -> Failure {
    let field = e.field();
    for (name, arg) in [
        ("base_q", as_typed("--base-q", "--at")),
        ("qd", "--qd"),
        ("q", "--q"),
        ("grid", "--grid"),
        ("axes", axes_option()),
    ] {
        if let Some(rest) = field.strip_prefix(&name.into()) {
            let detail = e.detail();
            return match rest.steps().first() {
                None => fail(format!("{arg}: {detail}")),
                Some(opspace::error::Step::Key { .. }) => fail(format!("{arg} ({rest}): {detail}")),
                Some(_) => fail(format!("{arg}{rest}: {detail}")),
            };
        }
    }
    fail(e.to_string())
}

/// Grids up to this many cells are computed once and kept (80 bytes a cell, 84 MB at the
/// cap); larger JSON maps are computed again for each figure, so that memory stays that of
/// one block of rows however large the grid.
const KEEP_CELLS: usize = 1 << 20;

/// Rows computed and written at a time.
const BLOCK_ROWS: usize = 64;

/// A number as a JSON value: `null` where it is undefined (an infinite κ at a singularity).
fn json_number(v: f64) -> String {
    serde_json::Number::from_f64(v).map_or_else(|| "null".to_owned(), |n| n.to_string())
}

/// Writes a number with serde_json's digits (the shortest that read back exactly), or
/// `undefined` (`null` in JSON, nothing in CSV) where it is absent or not finite.
fn put_number(w: &mut impl Write, v: Option<f64>, undefined: &[u8]) -> io::Result<()> {
    match v.filter(|v| v.is_finite()) {
        Some(v) => serde_json::to_writer(w, &v).map_err(io::Error::from),
        None => w.write_all(undefined),
    }
}

/// A number as a CSV field: the same digits as JSON, and an empty field where JSON has
/// `null`.
fn csv_number(v: f64) -> String {
    serde_json::Number::from_f64(v).map_or_else(String::new, |n| n.to_string())
}

/// Rows of map cells, `None` out of reach.
type Rows = [Vec<Option<Sample>>];

/// What receives each block of rows: the index of its first row, and the rows.
type BlockSink<'a> = dyn FnMut(usize, &Rows) -> Result<(), Failure> + 'a;

/// Hands `f` the map's rows a block at a time: from `kept` when the grid was computed
/// whole, otherwise computed now.
fn for_each_block(
    stream: &MapRows<'_>,
    kept: Option<&Rows>,
    f: &mut BlockSink<'_>,
) -> Result<(), Failure> {
    let ny = stream.y().len();
    for y0 in (0..ny).step_by(BLOCK_ROWS) {
        let range = y0..(y0 + BLOCK_ROWS).min(ny);
        let computed;
        let rows: &Rows = match kept {
            Some(all) => &all[range],
            None => {
                computed = stream.rows(range).map_err(|e| argument_error(&e))?;
                &computed
            }
        };
        f(y0, rows)?;
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn map_command(
    out: &mut dyn Write,
    design: &str,
    grid: Option<&str>,
    space: Option<SpaceArg>,
    summary_only: bool,
    format: FormatArg,
    elbow: ElbowArg,
    axes: &str,
    base_q: Option<&str>,
    spatial: (Option<usize>, u64, &ModelArgs),
) -> Result<(), Failure> {
    let (samples, seed, model) = spatial;
    let design = match spatial::load(design, model)? {
        AnyDesign::Planar(d) => d,
        AnyDesign::Chain(c) => {
            if matches!(space, Some(SpaceArg::Cartesian)) {
                return Err(fail(
                    "--space: a spatial arm's maps are over its joints (--joints i,j)",
                ));
            }
            let args = spatial::JointMapArgs {
                grid,
                summary: summary_only,
                csv: matches!(format, FormatArg::Csv),
                joints: axes,
                at: base_q,
                samples,
                seed,
            };
            return spatial::map_chain(out, &c, &args);
        }
    };
    let arm = Arm::try_new(&design)?;
    let resolution = parse_grid(grid.unwrap_or(if summary_only { "256x256" } else { "128x128" }))?;
    // A map is over the joints unless asked; averages on the tool's one sampling.
    let space = match space {
        Some(SpaceArg::Cartesian) => Space::Cartesian,
        None if summary_only => Space::default_for(&arm),
        Some(SpaceArg::Joint) | None => Space::Joint,
    };
    if summary_only {
        let s = summary(&arm, space, resolution).map_err(|e| argument_error(&e))?;
        let space_name = space.name();
        let text = match format {
            FormatArg::Json => pretty(&json!({
                "mean_iso_accel_zero": number(s.mean_iso_accel_zero),
                "mean_iso_accel_max_speed": number(s.mean_iso_accel_max_speed),
                "global_cost": s.global_cost.map(number),
                "clamped_share": s.clamped_share.map(number),
                "clamped_cost_share": s.clamped_cost_share.map(number),
                "samples": s.samples,
                "space": space,
                "grid": resolution,
                "sampling": if space == Space::Joint && arm.dof() > 2 {
                    "the whole joint box, randomised Halton (as many samples as the grid has cells)"
                } else {
                    "grid"
                },
            })),
            FormatArg::Csv => format!(
                "mean_iso_accel_zero,mean_iso_accel_max_speed,global_cost,samples,space,nx,ny,clamped_share,clamped_cost_share\n\
                 {},{},{},{},{space_name},{},{},{},{}",
                csv_number(s.mean_iso_accel_zero),
                csv_number(s.mean_iso_accel_max_speed),
                s.global_cost.map(csv_number).unwrap_or_default(),
                s.samples,
                resolution[0],
                resolution[1],
                s.clamped_share.map(csv_number).unwrap_or_default(),
                s.clamped_cost_share.map(csv_number).unwrap_or_default()
            ),
        };
        return writeln!(out, "{text}").map_err(|e| stdout_error(&e));
    }
    let req = MapRequest {
        space,
        resolution,
        axes: parse_axes(axes)?,
        base_q: base_q
            .map(|t| parse_list(as_typed("--base-q", "--at"), t))
            .transpose()?
            .unwrap_or_default(),
        elbow: match elbow {
            ElbowArg::Positive => Elbow::Positive,
            ElbowArg::Negative => Elbow::Negative,
        },
    };
    let stream = MapRows::new(&arm, &req).map_err(|e| argument_error(&e))?;
    let (nx, ny) = (stream.x().len(), stream.y().len());
    // A grid that fits is computed before anything is written, so that a failing
    // configuration leaves no partial output. Under a memory cap too small for it (the
    // probe's allocation fails instead of aborting) the map streams instead.
    let fits = nx * ny <= KEEP_CELLS && {
        let mut probe: Vec<Option<Sample>> = Vec::new();
        probe.try_reserve_exact(2 * nx * ny).is_ok()
    };
    let kept = if fits {
        Some(stream.rows(0..ny).map_err(|e| argument_error(&e))?)
    } else {
        None
    };
    // A map too large to keep is long to compute: say that it runs.
    let _spinner =
        (nx * ny > KEEP_CELLS).then(|| progress::spinner(&format!("map of {nx}×{ny} cells")));
    let mut w = io::BufWriter::with_capacity(1 << 16, out);
    let io = |e: io::Error| stdout_error(&e);
    let each_block = |f: &mut BlockSink<'_>| for_each_block(&stream, kept.as_deref(), f);
    match format {
        FormatArg::Json => {
            let joint = space == Space::Joint;
            let axis = |k: usize, cartesian: &str| {
                if joint {
                    format!("q{}", req.axes[k] + 1)
                } else {
                    cartesian.to_owned()
                }
            };
            let list = |v: &[f64]| {
                v.iter()
                    .map(|x| json_number(*x))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            write!(
                w,
                "{{\n  \"space\": \"{}\",\n  \"x\": [{}],\n  \"y\": [{}],\n  \"x_axis\": \"{}\",\n  \
                 \"y_axis\": \"{}\",\n  \"units\": {{\"x\": \"{}\", \"iso_accel\": \"m/s^2\", \
                 \"norm\": \"m/s^2\", \"cond\": \"1\", \"local_cost\": \"s^2/m\"}},\n  \"metrics\": {{",
                if joint { "joint" } else { "cartesian" },
                list(stream.x()),
                list(stream.y()),
                axis(0, "x"),
                axis(1, "y"),
                if joint { "rad" } else { "m" },
            )
            .map_err(io)?;
            for (k, figure) in Figure::ALL.iter().enumerate() {
                let sep = if k == 0 { "" } else { "," };
                write!(w, "{sep}\n    \"{}\": [", figure.name()).map_err(io)?;
                each_block(&mut |y0, rows| {
                    for (j, row) in rows.iter().enumerate() {
                        let sep = if y0 + j == 0 { "" } else { "," };
                        write!(w, "{sep}\n      [").map_err(io)?;
                        for (i, cell) in row.iter().enumerate() {
                            if i > 0 {
                                w.write_all(b", ").map_err(io)?;
                            }
                            put_number(&mut w, cell.and_then(|s| figure.defined(&s)), b"null")
                                .map_err(io)?;
                        }
                        write!(w, "]").map_err(io)?;
                    }
                    Ok(())
                })?;
                write!(w, "\n    ]").map_err(io)?;
            }
            writeln!(w, "\n  }}\n}}").map_err(io)?;
        }
        FormatArg::Csv => {
            // The axes as the figures name them: q1, q2 (joints from 1), or x, y.
            let mut header = if space == Space::Joint {
                format!("ix,iy,q{},q{}", req.axes[0] + 1, req.axes[1] + 1)
            } else {
                "ix,iy,x,y".to_owned()
            };
            for figure in Figure::ALL {
                header.push(',');
                header.push_str(figure.name());
            }
            writeln!(w, "{header}").map_err(io)?;
            let (x, y) = (stream.x(), stream.y());
            each_block(&mut |y0, rows| {
                for (j, row) in rows.iter().enumerate() {
                    let iy = y0 + j;
                    for (ix, cell) in row.iter().enumerate() {
                        let mut line =
                            format!("{ix},{iy},{},{}", csv_number(x[ix]), csv_number(y[iy]));
                        for figure in Figure::ALL {
                            line.push(',');
                            if let Some(v) = cell.and_then(|s| figure.defined(&s)) {
                                line.push_str(&csv_number(v));
                            }
                        }
                        writeln!(w, "{line}").map_err(io)?;
                    }
                }
                Ok(())
            })?;
        }
    }
    w.flush().map_err(io)
}

/// A file's destination, claimed before the work: a temporary file created exclusively
/// (a name no other process can guess, never a link followed) in the same folder, so that
/// an unwritable destination fails before any work and the final rename is atomic
/// (`optimize`'s `--out` may name its input). A destination that is not a regular file (a
/// device such as /dev/null, a FIFO, a socket, a symbolic link) or is read-only is
/// refused: the rename would replace it. The temporary file goes when the destination is
/// dropped, and on Ctrl-C or SIGTERM.
pub(crate) struct Destination {
    path: PathBuf,
    temp: PathBuf,
    file: Option<std::fs::File>,
}

/// The temporary files of the destinations claimed and not yet committed, for the
/// Ctrl-C handler.
static PENDING: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// Removes the pending temporary files on Ctrl-C and SIGTERM, then exits with 130.
fn clean_up_on_interrupt() {
    let installed = ctrlc::set_handler(|| {
        if let Ok(p) = PENDING.lock() {
            for t in p.iter() {
                // Best effort: the process is ending.
                let _ = std::fs::remove_file(t);
            }
        }
        std::process::exit(130);
    });
    if let Err(e) = installed {
        say(&format!(
            "warning: temporary files may stay after Ctrl-C: {e}"
        ));
    }
    // A write past `ulimit -f` raises SIGXFSZ, whose default ends the process with the
    // temporary file in place; caught, the write fails with EFBIG and is said.
    #[cfg(unix)]
    {
        let caught = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        if let Err(e) = signal_hook::flag::register(signal_hook::consts::SIGXFSZ, caught) {
            say(&format!(
                "warning: a write past the file-size limit ends the run: {e}"
            ));
        }
    }
}

/// A name for a temporary file beside `name` that no other process can guess: the
/// process id and 64 bits from the standard library's per-process random keys.
fn unguessable(name: &std::ffi::OsStr, attempt: u32) -> String {
    use std::hash::{BuildHasher, Hasher};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u32(attempt);
    h.write_u128(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos()),
    );
    format!(
        ".{}.{}.{:016x}.tmp",
        name.to_string_lossy(),
        std::process::id(),
        h.finish()
    )
}

impl Destination {
    pub(crate) fn claim(path: &Path) -> Result<Self, Failure> {
        let shown = path.display();
        if let Ok(m) = std::fs::symlink_metadata(path) {
            let t = m.file_type();
            if t.is_dir() {
                return Err(fail(format!("--out: {shown} is a folder, not a file")));
            }
            if t.is_symlink() {
                let target = std::fs::read_link(path)
                    .map_or_else(|_| "its target".to_owned(), |t| t.display().to_string());
                return Err(fail(format!(
                    "--out: {shown} is a symbolic link: name the file itself ({target})"
                )));
            }
            if !t.is_file() {
                return Err(fail(format!(
                    "--out: {shown} is not a regular file (a device, a FIFO or a socket): \
                     writing would replace it; name a file"
                )));
            }
            if m.permissions().readonly() {
                return Err(fail(format!(
                    "--out: {shown} is read-only: make it writable, or name another file"
                )));
            }
        }
        let name = path
            .file_name()
            .ok_or_else(|| fail(format!("--out: {shown} does not name a file")))?;
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut last = None;
        for attempt in 0..16 {
            let temp = folder.join(unguessable(name, attempt));
            // create_new: O_CREAT | O_EXCL, which fails on anything already there, a
            // planted link included.
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&temp)
            {
                Ok(file) => {
                    if let Ok(mut p) = PENDING.lock() {
                        p.push(temp.clone());
                    }
                    return Ok(Self {
                        path: path.to_path_buf(),
                        temp,
                        file: Some(file),
                    });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
                Err(e) => {
                    return Err(fail(format!(
                        "--out: cannot write in {}: {e}",
                        folder.display()
                    )))
                }
            }
        }
        Err(fail(format!(
            "--out: cannot create a temporary file in {}: {}",
            folder.display(),
            last.map_or_else(String::new, |e| e.to_string())
        )))
    }

    /// Writes `text` to the temporary file through the handle `claim` opened, syncs it
    /// and renames it over the destination: the destination holds the old file or the
    /// whole new one, never a part.
    pub(crate) fn commit(self, text: impl AsRef<[u8]>) -> Result<(), Failure> {
        self.commit_with(|w| w.write_all(text.as_ref()).map_err(|e| fail(e.to_string())))
            .map(|_| ())
    }

    /// [`Self::commit`] of what `write` writes, streamed (a large CSV is never whole in
    /// memory); the bytes written. A write error is reported as the destination's, whatever
    /// `write` made of it.
    pub(crate) fn commit_with(
        mut self,
        write: impl FnOnce(&mut dyn Write) -> Result<(), Failure>,
    ) -> Result<u64, Failure> {
        let shown = self.path.display().to_string();
        let cannot = |e: &dyn std::fmt::Display| {
            fail(format!(
                "--out: cannot write {shown}: {e} (nothing was changed)"
            ))
        };
        let file = self.file.take().ok_or_else(|| cannot(&"written already"))?;
        let mut w = Recorded {
            inner: io::BufWriter::with_capacity(1 << 16, file),
            error: None,
        };
        let produced = write(&mut w);
        if let Some(e) = w.error.take() {
            return Err(cannot(&e));
        }
        produced?;
        let result = (|| {
            let f = w
                .inner
                .into_inner()
                .map_err(io::IntoInnerError::into_error)?;
            f.sync_all()?;
            let bytes = f.metadata()?.len();
            drop(f);
            std::fs::rename(&self.temp, &self.path)?;
            Ok::<u64, io::Error>(bytes)
        })();
        result.map_err(|e| cannot(&e))
    }
}

/// A writer that keeps its first error, so that the caller can name the file it failed on.
struct Recorded<W> {
    inner: W,
    error: Option<io::Error>,
}

impl<W: Write> Recorded<W> {
    fn keep<T>(&mut self, r: io::Result<T>) -> io::Result<T> {
        r.map_err(|e| {
            let copy = io::Error::new(e.kind(), e.to_string());
            self.error.get_or_insert(e);
            copy
        })
    }
}

impl<W: Write> Write for Recorded<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let r = self.inner.write(buf);
        self.keep(r)
    }
    fn flush(&mut self) -> io::Result<()> {
        let r = self.inner.flush();
        self.keep(r)
    }
}

impl Drop for Destination {
    fn drop(&mut self) {
        self.file = None;
        if let Ok(mut p) = PENDING.lock() {
            p.retain(|t| t != &self.temp);
        }
        // After a commit the temporary file is gone; after a failure it must not stay.
        if self.temp.exists() {
            if let Err(e) = std::fs::remove_file(&self.temp) {
                say(&format!(
                    "warning: --out: cannot remove {}: {e}",
                    self.temp.display()
                ));
            }
        }
    }
}

/// Refuses an `--out` that is the file `input` names (a figure written over the design
/// it was drawn from).
pub(crate) fn refuse_overwriting(out: &Path, input: &str, what: &str) -> Result<(), Failure> {
    let same = match (std::fs::canonicalize(out), std::fs::canonicalize(input)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if same {
        return Err(fail(format!(
            "--out: {} is the {what} ({input}): writing would replace it; name another file",
            out.display()
        )));
    }
    Ok(())
}

fn optimize_command(c: &OptimizeCmd) -> Result<Value, Failure> {
    if c.drives.mass_budget.is_some() || c.drives.sweep_mass.is_some() {
        return drives::drives_command(c, &spatial::load(&c.design, &c.model)?);
    }
    for (given, name) in [
        (c.drives.catalogue.is_some(), "--catalogue"),
        (c.drives.keep_lengths, "--keep-lengths"),
        (
            matches!(c.drives.placement, PlacementArg::After),
            "--placement",
        ),
    ] {
        if given {
            return Err(fail(format!(
                "{name}: goes with --mass-budget or --sweep-mass (the drive study)"
            )));
        }
    }
    if let AnyDesign::Chain(d) = spatial::load(&c.design, &c.model)? {
        return spatial::optimize_chain_command(c, &d);
    }
    let start = read_design(&c.design, &c.model)?;
    let mut cons = match c.constraints.as_str() {
        "paper" => Constraints::paper(&start)?,
        "paper-eq35" => Constraints::paper_eq35(&start)?,
        file => {
            let text = read_input("--constraints", file)?;
            Constraints::from_json(&text, &start).map_err(|e| fail(format!("{e} (in {file})")))?
        }
    };
    cons.free_masses |= c.free_masses;
    cons.free_inertias |= c.free_inertias;
    if let Some(f) = c.mass_factor_max {
        cons.mass_factor_max = f;
    }
    cons.validate(&start).map_err(|e| {
        if e.field() == "constraints.mass_factor_max" {
            fail(e.with_field("--mass-factor-max").to_string())
        } else {
            e.into()
        }
    })?;
    let budget_error = |e: DesignError| -> Failure {
        if e.field() == "constraints.torque_budget" {
            fail(e.with_field("--torque-budget").to_string())
        } else {
            e.into()
        }
    };
    if let Some(b) = c.torque_budget {
        if !(b.is_finite() && b > 0.0) {
            return Err(fail(format!(
                "--torque-budget: must be a positive number, got {b}"
            )));
        }
        cons.torque_budget = Some(b);
        cons.validate(&start).map_err(budget_error)?;
    }
    let options = OptimizeOptions {
        seed: c.seed,
        max_iterations: c.max_iterations,
        restarts: c.restarts,
        ..OptimizeOptions::for_objective(match c.objective {
            ObjectiveArg::PaperCost => Objective::PaperCost,
            ObjectiveArg::IsoAccel => Objective::default_iso_accel(),
        })
    };
    if let Some(text) = c.sweep_budget.as_deref() {
        return sweep_command(c, &start, &cons, &options, text);
    }
    let out = &c.out;
    // Everything that can be checked is checked before the run.
    let destination = Destination::claim(out)?;
    let t0 = std::time::Instant::now();
    let spinner = progress::spinner(&format!("optimizing {}", start.name));
    let report = optimize::optimize(&start, &cons, &options);
    spinner.finish_and_clear();
    let report = report?;
    let seconds = t0.elapsed().as_secs_f64();
    destination.commit(&(report.design.to_json() + "\n"))?;
    let words = render::in_words(
        &render::Outcome {
            mean_iso_accel_zero: [
                report.before.summary.mean_iso_accel_zero,
                report.after.summary.mean_iso_accel_zero,
            ],
            mean_iso_accel_max_speed: [
                report.before.summary.mean_iso_accel_max_speed,
                report.after.summary.mean_iso_accel_max_speed,
            ],
            global_cost: [
                report.before.summary.global_cost,
                report.after.summary.global_cost,
            ],
            sum_peak_torque: [start.sum_peak_torque(), report.design.sum_peak_torque()],
            converged: report.converged,
        },
        &out.display().to_string(),
    );
    Ok(json!({
        "in_words": words,
        "out": out.display().to_string(),
        "iterations": report.iterations,
        "evaluations": report.evaluations,
        "objective": report.objective_name,
        "cost_before": number(report.before.objective),
        "cost_after": number(report.after.objective),
        "global_cost_before": report.before.summary.global_cost.map(number),
        "global_cost_after": report.after.summary.global_cost.map(number),
        "mean_iso_accel_zero_before": number(report.before.summary.mean_iso_accel_zero),
        "mean_iso_accel_zero_after": number(report.after.summary.mean_iso_accel_zero),
        "mean_iso_accel_max_speed_before": number(report.before.summary.mean_iso_accel_max_speed),
        "mean_iso_accel_max_speed_after": number(report.after.summary.mean_iso_accel_max_speed),
        "summary_space": report.space,
        "summary_grid": [report.resolution, report.resolution],
        "objective_space": report.objective_space,
        "objective_grid": [report.resolution, report.resolution],
        "poll_grid": [report.poll_resolution, report.poll_resolution],
        "cost_check_grid": [report.check_resolution, report.check_resolution],
        "cost_check_before": number(report.before.objective_check),
        "cost_check_after": number(report.after.objective_check),
        "objective_global_cost_before": report.before.objective_summary.global_cost.map(number),
        "objective_global_cost_after": report.after.objective_summary.global_cost.map(number),
        "clamped_share_before": report.before.objective_summary.clamped_share.map(number),
        "clamped_share_after": report.after.objective_summary.clamped_share.map(number),
        "clamped_cost_share_before": report.before.objective_summary.clamped_cost_share.map(number),
        "clamped_cost_share_after": report.after.objective_summary.clamped_cost_share.map(number),
        "starts": report.starts.iter().map(|s| json!({
            "iterations": s.iterations,
            "evaluations": s.evaluations,
            "best": number(s.best),
        })).collect::<Vec<_>>(),
        "sum_peak_torque": number(report.design.sum_peak_torque()),
        "constraint_violation": number(report.constraint_violation),
        "converged": report.converged,
        "seconds": seconds,
    }))
}

fn pretty(v: &Value) -> String {
    serde_json::to_string_pretty(v).unwrap_or_default()
}

/// Writes one document and its newline.
fn emit(out: &mut dyn Write, text: &str) -> Result<(), Failure> {
    writeln!(out, "{}", text.trim_end())
        .and_then(|()| out.flush())
        .map_err(|e| stdout_error(&e))
}

fn run(cli: Cli, out: &mut dyn Write) -> Result<(), Failure> {
    match cli.command {
        Command::Presets => emit(out, &pretty(&json!(all_preset_names()))),
        Command::Preset { name } => {
            let d = AnyDesign::preset(&name).ok_or_else(|| unknown_preset(&name))?;
            emit(out, &d.to_json())
        }
        Command::Import { urdf, model } => emit(out, &spatial::import_command(&urdf, &model)?),
        Command::Eval {
            design,
            q,
            qd,
            format,
            model,
        } => {
            let v = eval(&design, &q, qd.as_deref(), &model)?;
            match format {
                EvalFormat::Json => emit(out, &pretty(&v)),
                EvalFormat::Text => emit(out, &render::text_report(&v)),
            }
        }
        Command::Capability {
            design,
            voxel,
            cells,
            samples,
            seed,
            out: path,
            model,
        } => capability::capability_command(&capability::CapabilityArgs {
            design: &design,
            voxel,
            cells,
            samples,
            seed,
            out: &path,
            model: &model,
        }),
        Command::Figure {
            design,
            view,
            q,
            beside,
            figure,
            grid,
            space,
            joints,
            ellipsoids,
            width,
            yaw,
            pitch,
            out: path,
            slice,
            payload_view,
            model,
        } => {
            if view == "heatmap" && figure::format_of(&path)? == figure::Format::Csv {
                // The heatmap's map, streamed as `map --format csv` writes it.
                refuse_overwriting(&path, &design, "design")?;
                let destination = Destination::claim(&path)?;
                let (space, elbow, q) =
                    figure::heatmap_map_options(&design, &space, q.as_deref(), &model)?;
                let bytes = destination.commit_with(|w| {
                    map_command(
                        w,
                        &design,
                        Some(&grid),
                        Some(space),
                        false,
                        FormatArg::Csv,
                        elbow,
                        &joints,
                        q.as_deref(),
                        (None, 1, &model),
                    )
                })?;
                return emit(
                    out,
                    &pretty(
                        &json!({ "written": path.display().to_string(), "view": view, "bytes": bytes }),
                    ),
                );
            }
            let bytes = figure::figure_command(&figure::FigureArgs {
                design: &design,
                view: &view,
                q: q.as_deref(),
                beside: &beside,
                figure: &figure,
                grid: &grid,
                space: &space,
                joints: &joints,
                ellipsoids,
                width,
                yaw,
                pitch,
                out: &path,
                slice: &slice,
                payload: &payload_view,
                model: &model,
            })?;
            refuse_overwriting(&path, &design, "design")?;
            let destination = Destination::claim(&path)?;
            destination.commit(&bytes)?;
            emit(
                out,
                &pretty(
                    &json!({ "written": path.display().to_string(), "view": view, "bytes": bytes.len() }),
                ),
            )
        }
        Command::Map {
            design,
            grid,
            space,
            summary,
            format,
            elbow,
            axes,
            base_q,
            samples,
            seed,
            model,
        } => map_command(
            out,
            &design,
            grid.as_deref(),
            space,
            summary,
            format,
            elbow,
            &axes,
            base_q.as_deref(),
            (samples, seed, &model),
        ),
        Command::Optimize(c) => {
            let v = optimize_command(&c)?;
            emit(out, &pretty(&v))
        }
    }
}

/// A context value of a clap error as text.
fn context(e: &clap::Error, kind: ContextKind) -> Option<String> {
    match e.get(kind)? {
        ContextValue::String(s) => Some(s.clone()),
        ContextValue::Strings(v) => Some(v.join(", ")),
        ContextValue::StyledStr(s) => Some(s.to_string()),
        ContextValue::StyledStrs(v) => Some(
            v.iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", "),
        ),
        ContextValue::Number(n) => Some(n.to_string()),
        ContextValue::Bool(b) => Some(b.to_string()),
        _ => None,
    }
}

/// A usage error as one line `<argument>: <what is wrong>` (clap's own text spans 3 to 12
/// lines with the usage and tips).
/// The command line's parser, with two rules for every option of every command: a value
/// may be a negative number (`--seed -1` is refused by `--seed`'s own check, not read as a
/// flag), and a real number must be finite (`--yaw nan` is refused by name).
fn command() -> clap::Command {
    Cli::command().mut_subcommands(|sub| {
        sub.mut_args(|a| {
            if a.get_long().is_none() || !a.get_action().takes_values() {
                return a;
            }
            let real =
                a.get_value_parser().type_id() == clap::builder::ValueParser::new(finite).type_id();
            let a = a.allow_negative_numbers(true);
            if real {
                a.value_parser(finite)
            } else {
                a
            }
        })
    })
}

/// A real number that is finite.
fn finite(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(format!("must be a finite number, got {v}")),
        Err(e) => Err(format!("not a number ({e})")),
    }
}

/// The commands, as `--help` lists them.
fn command_names() -> String {
    let cmd = Cli::command();
    let names: Vec<&str> = cmd
        .get_subcommands()
        .map(clap::Command::get_name)
        .filter(|n| *n != "help")
        .collect();
    names.join(", ")
}

fn usage_line(e: &clap::Error) -> String {
    // `--q <Q>` is shown as `--q`.
    let arg = context(e, ContextKind::InvalidArg)
        .map(|a| a.split(" <").next().unwrap_or(&a).to_owned())
        .or_else(|| context(e, ContextKind::InvalidSubcommand).map(|c| format!("command {c:?}")));
    let value = context(e, ContextKind::InvalidValue);
    let valid = context(e, ContextKind::ValidValue);
    let suggested = context(e, ContextKind::SuggestedArg)
        .or_else(|| context(e, ContextKind::SuggestedValue))
        .or_else(|| context(e, ContextKind::SuggestedSubcommand));
    // clap's first paragraph, on one line, as the fallback.
    let rendered = e.render().to_string();
    let first: Vec<&str> = rendered
        .lines()
        .take_while(|l| !l.trim().is_empty())
        .map(str::trim)
        .collect();
    let fallback = first.join(" ");
    let fallback = fallback
        .strip_prefix("error: ")
        .unwrap_or(&fallback)
        .to_owned();
    let hint = suggested
        .map(|s| format!(" (did you mean {s}?)"))
        .unwrap_or_default();
    let line = match (e.kind(), arg) {
        (ErrorKind::MissingRequiredArgument, Some(a)) => format!("{a}: required, but not given"),
        (ErrorKind::InvalidValue, Some(a)) if value.as_deref().is_none_or(str::is_empty) => {
            format!("{a}: needs a value")
        }
        (ErrorKind::InvalidValue, Some(a)) => format!(
            "{a}: invalid value {:?}{}",
            value.unwrap_or_default(),
            valid
                .map(|v| format!("; expected one of: {v}"))
                .unwrap_or_default()
        ),
        (ErrorKind::ValueValidation, Some(a)) => {
            let why = std::error::Error::source(e)
                .map(|s| format!(": {s}"))
                .unwrap_or_default();
            format!("{a}: invalid value {:?}{why}", value.unwrap_or_default())
        }
        (ErrorKind::ArgumentConflict, Some(a)) if fallback.contains("multiple times") => {
            format!("{a}: given more than once")
        }
        (ErrorKind::ArgumentConflict, Some(a)) => format!("{a}: {fallback}"),
        (ErrorKind::UnknownArgument, Some(a)) => format!("{a}: unexpected argument{hint}"),
        (ErrorKind::InvalidSubcommand, Some(a)) => {
            format!(
                "{a}: unknown command{hint}; the commands are {}",
                command_names()
            )
        }
        (
            ErrorKind::TooManyValues | ErrorKind::TooFewValues | ErrorKind::WrongNumberOfValues,
            Some(a),
        ) => {
            format!("{a}: {fallback}")
        }
        (_, Some(a)) if !fallback.contains(&a) => format!("{a}: {fallback}"),
        _ => fallback,
    };
    line
}

/// One line on stderr. (`eprintln!` panics when stderr is closed; then the exit status is
/// all that is left to say it.)
fn say(line: &str) {
    if writeln!(io::stderr(), "{line}").is_err() {
        // Nowhere to report: the status (2) still tells the caller.
    }
}

/// A panic (a bug: user data gets an error line, never a panic) is said in one line, with
/// where it happened and no backtrace whatever RUST_BACKTRACE says, and ends the run with
/// status 101 as a panic does.
fn one_line_panics() {
    std::panic::set_hook(Box::new(|info| {
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic".to_owned());
        let place = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        say(&format!(
            "error: internal error{place}: {} (a bug: please report it with the command line)",
            one_line(&what)
        ));
    }));
}

fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn main() -> ExitCode {
    one_line_panics();
    clean_up_on_interrupt();
    let cli = match command()
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m))
    {
        Ok(cli) => cli,
        Err(e) => {
            return match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                    // Help and version are output, not errors.
                    match e.print() {
                        Ok(()) => ExitCode::SUCCESS,
                        Err(_) => ExitCode::from(2),
                    }
                }
                ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                    say(&format!(
                        "error: command: none given; the commands are {} (opspace --help describes them)",
                        command_names()
                    ));
                    ExitCode::from(2)
                }
                _ => {
                    say(&format!("error: {}", usage_line(&e)));
                    ExitCode::from(2)
                }
            };
        }
    };
    let stdout = io::stdout();
    let mut out = stdout.lock();
    match run(cli, &mut out) {
        // A closed pipe ends the program as quietly as finishing does.
        Ok(()) | Err(Failure::ClosedPipe) => ExitCode::SUCCESS,
        Err(Failure::Message(msg)) => {
            say(&format!("error: {msg}"));
            ExitCode::from(2)
        }
    }
}
