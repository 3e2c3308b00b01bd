//! `opspace`: the command-line front end of OpSpace Explorer. JSON in, JSON out.
//!
//! Every command prints one JSON document on stdout; any error prints one line
//! `error: …` naming the field or argument on stderr and exits with status 2.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use opspace::kinematics::Elbow;
use opspace::optimize::{self, Constraints, Objective, OptimizeOptions};
use opspace::{
    analyze, map, preset, summary, Arm, Design, DesignError, Figure, MapRequest, Space,
    PRESET_NAMES,
};
use render::{matrix, number, vector};
use serde_json::{json, Value};

mod render;

#[derive(Parser)]
#[command(
    name = "opspace",
    version,
    about = "Operational-space dynamic performance of planar robot arms (Khatib & Burdick 1986)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum SpaceArg {
    Joint,
    Cartesian,
}

#[derive(Clone, Copy, ValueEnum)]
enum FormatArg {
    Json,
    Csv,
}

#[derive(Clone, Copy, ValueEnum)]
enum ElbowArg {
    Positive,
    Negative,
}

#[derive(Clone, Copy, ValueEnum)]
enum ObjectiveArg {
    PaperCost,
    IsoAccel,
}

#[derive(Subcommand)]
enum Command {
    /// List the built-in designs.
    Presets,
    /// Print a built-in design as JSON.
    Preset {
        /// One of the names `opspace presets` lists.
        name: String,
    },
    /// Analyse one configuration.
    Eval {
        /// A design file, or `preset:NAME`.
        design: String,
        /// Joint angles (rad), comma-separated, one per joint.
        #[arg(long, allow_hyphen_values = true)]
        q: String,
        /// Joint velocities for `jdot_qdot` (rad/s), comma-separated; zero if absent.
        #[arg(long, allow_hyphen_values = true)]
        qd: Option<String>,
    },
    /// A workspace map, or its averages with --summary.
    Map {
        /// A design file, or `preset:NAME`.
        design: String,
        /// Cells as NXxNY, for example 128x128.
        #[arg(long, default_value = "128x128")]
        grid: String,
        /// Joint-space grid over the workspace box, or Cartesian grid (n = 2).
        #[arg(long, value_enum, default_value = "joint")]
        space: SpaceArg,
        /// Print only the workspace averages and the global cost.
        #[arg(long)]
        summary: bool,
        /// Output format of the map.
        #[arg(long, value_enum, default_value = "json")]
        format: FormatArg,
        /// Elbow of a Cartesian map (a summary uses both).
        #[arg(long, value_enum, default_value = "positive")]
        elbow: ElbowArg,
        /// The two joints of a joint-space map, for example 0,1.
        #[arg(long, default_value = "0,1")]
        axes: String,
        /// The other joints' angles for a joint-space map (rad), comma-separated.
        #[arg(long, allow_hyphen_values = true)]
        base_q: Option<String>,
    },
    /// Optimize a design (paper section 5 and 6) and write it to --out.
    Optimize {
        /// The starting design file, or `preset:NAME`.
        design: String,
        /// Where to write the optimized design.
        #[arg(long)]
        out: PathBuf,
        /// `paper` (fitted structural model), `paper-eq35` (eq. 35 literally) or a constraints file.
        #[arg(long, default_value = "paper")]
        constraints: String,
        /// The objective.
        #[arg(long, value_enum, default_value = "iso-accel")]
        objective: ObjectiveArg,
        /// Upper bound on the sum of peak torques (N·m).
        #[arg(long)]
        torque_budget: Option<f64>,
        /// Seed of the multi-start.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Iteration limit.
        #[arg(long, default_value_t = 400)]
        max_iterations: usize,
    },
}

/// A failure to report: the message names the field or argument.
struct Failure(String);

impl From<DesignError> for Failure {
    fn from(e: DesignError) -> Self {
        Self(e.to_string())
    }
}

fn read_design(arg: &str) -> Result<Design, Failure> {
    if let Some(name) = arg.strip_prefix("preset:") {
        return preset(name).ok_or_else(|| unknown_preset(name));
    }
    let text = std::fs::read_to_string(arg)
        .map_err(|e| Failure(format!("design: cannot read {arg}: {e}")))?;
    Design::from_json(&text).map_err(|e| Failure(format!("{arg}: {e}")))
}

fn unknown_preset(name: &str) -> Failure {
    Failure(format!(
        "preset: unknown name {name:?}; known: {}",
        PRESET_NAMES.join(", ")
    ))
}

fn parse_list(arg: &str, text: &str) -> Result<Vec<f64>, Failure> {
    text.split(',')
        .map(|s| {
            let s = s.trim();
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| Failure(format!("{arg}: {s:?} is not a finite number")))
        })
        .collect()
}

fn parse_grid(text: &str) -> Result<[usize; 2], Failure> {
    let bad = || {
        Failure(format!(
            "--grid: expected NXxNY such as 128x128, got {text:?}"
        ))
    };
    let (a, b) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    Ok([
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    ])
}

fn parse_axes(text: &str) -> Result<[usize; 2], Failure> {
    let bad = || {
        Failure(format!(
            "--axes: expected two joint indices such as 0,1, got {text:?}"
        ))
    };
    let (a, b) = text.split_once(',').ok_or_else(bad)?;
    Ok([
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    ])
}

fn eval(design: &str, q: &str, qd: Option<&str>) -> Result<Value, Failure> {
    let design = read_design(design)?;
    let arm = Arm::try_new(&design)?;
    let q = parse_list("--q", q)?;
    let qd = qd
        .map(|t| parse_list("--qd", t))
        .transpose()?
        .unwrap_or_default();
    let a = analyze(&arm, &q, &qd).map_err(|e| match e {
        DesignError::Length {
            expected,
            found,
            field,
        } => Failure(format!(
            "--{field}: expected {expected} values (one per joint), got {found}"
        )),
        other => other.into(),
    })?;
    let gamma_v = a.gamma_max_speed.as_ref();
    let tv = a.transmission_max_speed;
    Ok(json!({
        "design": design.name,
        "q": a.q,
        "qd": a.qd,
        "tool_in_base": a.chain.tool_in_base(),
        "singular": a.model.lambda.is_none(),
        "kinematic_isotropy": number(a.model.kinematic_isotropy),
        "jacobian": matrix(&a.model.jacobian),
        "mass_matrix": matrix(&a.model.mass_matrix),
        "gravity_torque": vector(a.gravity_torque.iter()),
        "lambda": a.model.lambda.as_ref().map(matrix),
        "jdot_qdot": vector(a.jdot_qdot.iter()),
        "b_tilde_coriolis": a.coriolis_centrifugal.as_ref().map(|c| matrix(&c.coriolis)),
        "c_tilde_centrifugal": a.coriolis_centrifugal.as_ref().map(|c| matrix(&c.centrifugal)),
        "gamma_zero": vector(a.gamma_zero.gamma.iter()),
        "saturated_zero": a.gamma_zero.saturated,
        "gamma_max_speed": gamma_v.map(|g| vector(g.gamma.iter())),
        "saturated_max_speed": gamma_v.map(|g| g.saturated.clone()),
        "e": matrix(&a.model.e),
        "e_zero": matrix(&a.e_zero),
        "e_max_speed": a.e_max_speed.as_ref().map(matrix),
        "iso_accel_zero": number(a.iso_accel_zero.radius),
        "iso_accel_zero_direction": vector(a.iso_accel_zero.direction.iter()),
        "iso_accel_max_speed": number(a.iso_accel_max_speed.radius),
        "iso_accel_max_speed_direction": vector(a.iso_accel_max_speed.direction.iter()),
        "norm_e_zero": number(a.transmission_zero.norm),
        "cond_e_zero": number(a.transmission_zero.condition),
        "norm_e_max_speed": tv.map(|t| number(t.norm)),
        "cond_e_max_speed": tv.map(|t| number(t.condition)),
        "local_cost": number(a.local_cost),
        "weight": number(a.weight),
        "polytope_zero": a.polytope_zero().iter().map(|p| vector(p.iter())).collect::<Vec<_>>(),
        "polytope_max_speed": a.polytope_max_speed().iter().map(|p| vector(p.iter())).collect::<Vec<_>>(),
        "polytope_gravity_biased": a.polytope_gravity_biased(&arm).iter().map(|p| vector(p.iter())).collect::<Vec<_>>(),
    }))
}

#[allow(clippy::too_many_arguments)]
fn map_command(
    design: &str,
    grid: &str,
    space: SpaceArg,
    summary_only: bool,
    format: FormatArg,
    elbow: ElbowArg,
    axes: &str,
    base_q: Option<&str>,
) -> Result<String, Failure> {
    let arm = Arm::try_new(&read_design(design)?)?;
    let resolution = parse_grid(grid)?;
    let space = match space {
        SpaceArg::Joint => Space::Joint,
        SpaceArg::Cartesian => Space::Cartesian,
    };
    if summary_only {
        let s = summary(&arm, space, resolution)?;
        return Ok(pretty(&json!({
            "mean_iso_accel_zero": s.mean_iso_accel_zero,
            "mean_iso_accel_max_speed": s.mean_iso_accel_max_speed,
            "global_cost": s.global_cost,
            "samples": s.samples,
            "space": space,
            "grid": resolution,
        })));
    }
    let req = MapRequest {
        space,
        resolution,
        axes: parse_axes(axes)?,
        base_q: base_q
            .map(|t| parse_list("--base-q", t))
            .transpose()?
            .unwrap_or_default(),
        elbow: match elbow {
            ElbowArg::Positive => Elbow::Positive,
            ElbowArg::Negative => Elbow::Negative,
        },
    };
    let m = map(&arm, &req).map_err(|e| {
        let arg = match e.field() {
            f if f.starts_with("grid") => "--grid: ",
            f if f.starts_with("axes") => "--axes: ",
            "base_q" => "--base-q: ",
            _ => "",
        };
        Failure(format!("{arg}{e}"))
    })?;
    let nx = m.x.len();
    Ok(match format {
        FormatArg::Json => {
            let mut metrics = serde_json::Map::new();
            for figure in Figure::ALL {
                let rows: Vec<Value> = m
                    .samples
                    .chunks(nx)
                    .map(|row| {
                        Value::Array(
                            row.iter()
                                .map(|s| s.map_or(Value::Null, |s| number(figure.of(&s))))
                                .collect(),
                        )
                    })
                    .collect();
                metrics.insert(figure.name().to_owned(), Value::Array(rows));
            }
            pretty(&json!({
                "space": m.space,
                "x": m.x,
                "y": m.y,
                "x_axis": if m.space == Space::Joint { format!("q{}", req.axes[0] + 1) } else { "x".to_owned() },
                "y_axis": if m.space == Space::Joint { format!("q{}", req.axes[1] + 1) } else { "y".to_owned() },
                "units": {"x": if m.space == Space::Joint { "rad" } else { "m" }, "iso_accel": "m/s^2", "norm": "m/s^2", "cond": "1", "local_cost": "s^2/m"},
                "metrics": metrics,
            }))
        }
        FormatArg::Csv => {
            let mut out = String::from("ix,iy,x,y");
            for figure in Figure::ALL {
                out.push(',');
                out.push_str(figure.name());
            }
            out.push('\n');
            for (k, s) in m.samples.iter().enumerate() {
                let (ix, iy) = (k % nx, k / nx);
                out.push_str(&format!("{ix},{iy},{},{}", m.x[ix], m.y[iy]));
                let figures = s.map(|s| s.figures());
                for j in 0..Figure::ALL.len() {
                    out.push(',');
                    if let Some(f) = figures {
                        out.push_str(&f[j].to_string());
                    }
                }
                out.push('\n');
            }
            out
        }
    })
}

fn optimize_command(
    design: &str,
    out: &Path,
    constraints: &str,
    objective: ObjectiveArg,
    torque_budget: Option<f64>,
    seed: u64,
    max_iterations: usize,
) -> Result<Value, Failure> {
    let start = read_design(design)?;
    let mut cons = match constraints {
        "paper" => Constraints::paper(&start)?,
        "paper-eq35" => Constraints::paper_eq35(&start)?,
        file => {
            let text = std::fs::read_to_string(file)
                .map_err(|e| Failure(format!("--constraints: cannot read {file}: {e}")))?;
            Constraints::from_json(&text, &start).map_err(|e| Failure(format!("{file}: {e}")))?
        }
    };
    if let Some(b) = torque_budget {
        if !(b.is_finite() && b > 0.0) {
            return Err(Failure(format!(
                "--torque-budget must be a positive number, got {b}"
            )));
        }
        cons.torque_budget = Some(b);
    }
    let options = OptimizeOptions {
        objective: match objective {
            ObjectiveArg::PaperCost => Objective::PaperCost,
            ObjectiveArg::IsoAccel => Objective::default_iso_accel(),
        },
        seed,
        max_iterations,
        ..OptimizeOptions::default()
    };
    let t0 = std::time::Instant::now();
    let report = optimize::optimize(&start, &cons, &options)?;
    let seconds = t0.elapsed().as_secs_f64();
    std::fs::write(out, report.design.to_json() + "\n")
        .map_err(|e| Failure(format!("--out: cannot write {}: {e}", out.display())))?;
    Ok(json!({
        "out": out.display().to_string(),
        "iterations": report.iterations,
        "evaluations": report.evaluations,
        "objective": report.objective_name,
        "cost_before": report.before.objective,
        "cost_after": report.after.objective,
        "global_cost_before": report.before.summary.global_cost,
        "global_cost_after": report.after.summary.global_cost,
        "mean_iso_accel_zero_before": report.before.summary.mean_iso_accel_zero,
        "mean_iso_accel_zero_after": report.after.summary.mean_iso_accel_zero,
        "mean_iso_accel_max_speed_before": report.before.summary.mean_iso_accel_max_speed,
        "mean_iso_accel_max_speed_after": report.after.summary.mean_iso_accel_max_speed,
        "sum_peak_torque": report.design.sum_peak_torque(),
        "constraint_violation": report.constraint_violation,
        "converged": report.converged,
        "seconds": seconds,
    }))
}

fn pretty(v: &Value) -> String {
    serde_json::to_string_pretty(v).unwrap_or_default()
}

fn run(cli: Cli) -> Result<String, Failure> {
    match cli.command {
        Command::Presets => Ok(pretty(&json!(PRESET_NAMES))),
        Command::Preset { name } => preset(&name)
            .map(|d| d.to_json())
            .ok_or_else(|| unknown_preset(&name)),
        Command::Eval { design, q, qd } => eval(&design, &q, qd.as_deref()).map(|v| pretty(&v)),
        Command::Map {
            design,
            grid,
            space,
            summary,
            format,
            elbow,
            axes,
            base_q,
        } => map_command(
            &design,
            &grid,
            space,
            summary,
            format,
            elbow,
            &axes,
            base_q.as_deref(),
        ),
        Command::Optimize {
            design,
            out,
            constraints,
            objective,
            torque_budget,
            seed,
            max_iterations,
        } => optimize_command(
            &design,
            &out,
            &constraints,
            objective,
            torque_budget,
            seed,
            max_iterations,
        )
        .map(|v| pretty(&v)),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(text) => {
            use std::io::Write;
            let mut stdout = std::io::stdout().lock();
            // A closed pipe (`opspace … | head`) is not an error worth a panic.
            let _ = writeln!(stdout, "{}", text.trim_end());
            ExitCode::SUCCESS
        }
        Err(Failure(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
    }
}
