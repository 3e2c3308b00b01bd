//! `opspace optimize --sweep-budget LOW:HIGH:COUNT --out DIR`: the torque–acceleration
//! trade-off. Each budget's best design goes to `DIR/budget-B.json`, the table to
//! `DIR/sweep.json` and `DIR/sweep.csv`, with any `--mark` designs evaluated the same way
//! beside the curve.

use std::path::Path;

use opspace::model::{AnyDesign, JointsDesign, SerialChain};
use opspace::optimize::scaling::{ScalingConstraints, ScalingOptimizer, ScalingOptions};
use opspace::optimize::{self, BudgetSweep, Constraints, OptimizeOptions, Report};
use opspace::workspace::chain::chain_summary;
use opspace::workspace::sampling::BoxSummary;
use opspace::{summary, Arm, Design, Space};
use serde_json::{json, Value};

use crate::render::number;
use crate::{csv_number, fail, read_design, Failure, OptimizeCmd};

/// One row of the table: a design's torque, averages and global cost.
struct Row {
    name: String,
    budget: Option<f64>,
    sum_peak_torque: f64,
    mean_iso_accel_zero: f64,
    mean_iso_accel_max_speed: f64,
    /// Eq. 27 on the 256² joint grid, and the share the κ clamp makes of it.
    global_cost: Option<f64>,
    clamped_cost_share: Option<f64>,
    file: Option<String>,
    iterations: Option<usize>,
}

/// The table's grid (cells per axis).
const GRID: usize = 256;

/// ā0, āv on the report's sampling and the global cost on the joint grid.
fn figures(design: &Design, space: Space) -> Result<[Option<f64>; 4], Failure> {
    let arm = Arm::try_new(design)?;
    let s = summary(&arm, space, [GRID, GRID])?;
    let j = summary(&arm, Space::Joint, [GRID, GRID])?;
    Ok([
        Some(s.mean_iso_accel_zero),
        Some(s.mean_iso_accel_max_speed),
        j.global_cost,
        j.clamped_cost_share,
    ])
}

/// `LOW:HIGH:COUNT` of option `flag`; `example` goes into the error.
pub(crate) fn parse_range(
    flag: &str,
    text: &str,
    example: &str,
) -> Result<(f64, f64, usize), Failure> {
    let bad = || {
        fail(format!(
            "{flag}: expected LOW:HIGH:COUNT such as {example}, got {text:?}"
        ))
    };
    let parts: Vec<&str> = text.split(':').collect();
    let [lo, hi, n] = parts.as_slice() else {
        return Err(bad());
    };
    let lo: f64 = lo.trim().parse().map_err(|_| bad())?;
    let hi: f64 = hi.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    Ok((lo, hi, n))
}

/// The budgets' file names, `budget-B.json`, with as few decimals as keep them distinct
/// (at most 6; budgets closer than that are numbered instead).
pub(crate) fn budget_files(budgets: &[f64]) -> Vec<String> {
    let name = |b: f64, decimals: usize| {
        let s = format!("{b:.decimals$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        };
        format!("budget-{s}.json")
    };
    for decimals in 1..=6 {
        let names: Vec<String> = budgets.iter().map(|&b| name(b, decimals)).collect();
        let distinct: std::collections::HashSet<&String> = names.iter().collect();
        if distinct.len() == names.len() {
            return names;
        }
    }
    budgets
        .iter()
        .enumerate()
        .map(|(i, &b)| {
            format!(
                "budget-{:03}-{}",
                i + 1,
                name(b, 6).trim_start_matches("budget-")
            )
        })
        .collect()
}

/// Runs the sweep and writes the folder; the printed summary.
pub fn sweep_command(
    c: &OptimizeCmd,
    start: &Design,
    cons: &Constraints,
    options: &OptimizeOptions,
    text: &str,
) -> Result<Value, Failure> {
    let (budgets, dir) = range_and_folder("--sweep-budget", text, "500:1200:15", &c.out)?;
    // Every budget is checked before any run, and the folder made.
    for &b in &budgets {
        Constraints {
            torque_budget: Some(b),
            ..cons.clone()
        }
        .validate(start)
        .map_err(|e| fail(format!("--sweep-budget: {} N·m: {}", number(b), e.detail())))?;
    }
    let marks: Vec<Design> = c
        .mark
        .iter()
        .map(|m| read_design(m, &c.model))
        .collect::<Result<_, _>>()?;
    std::fs::create_dir_all(dir)
        .map_err(|e| fail(format!("--out: cannot create {}: {e}", dir.display())))?;
    let t0 = std::time::Instant::now();
    let mut sweep = optimize::Sweep::new(start, cons, options, &budgets)?;
    let bar = crate::progress::bar(budgets.len() as u64, "torque sweep", "budgets");
    while sweep.step()? {
        bar.set_position(sweep.points().len() as u64);
    }
    bar.finish_and_clear();
    let reports: Vec<Report> = sweep.into_points();
    let seconds = t0.elapsed().as_secs_f64();
    let space = Space::default_for(&Arm::try_new(start)?);
    let mut rows = Vec::new();
    for ((b, r), file) in budgets.iter().zip(&reports).zip(budget_files(&budgets)) {
        write(&dir.join(&file), &(r.design.to_json() + "\n"))?;
        // The report has the averages on this sampling and grid already, and the joint
        // grid's cost where the objective is eq. 27.
        let joint = if r.objective_space == Space::Joint && r.resolution == GRID {
            r.after.objective_summary
        } else {
            summary(&Arm::try_new(&r.design)?, Space::Joint, [GRID, GRID])?
        };
        let averages = if r.space == space && r.resolution == GRID {
            r.after.summary
        } else {
            summary(&Arm::try_new(&r.design)?, space, [GRID, GRID])?
        };
        rows.push(Row {
            name: r.design.name.clone(),
            budget: Some(*b),
            sum_peak_torque: r.design.sum_peak_torque(),
            mean_iso_accel_zero: averages.mean_iso_accel_zero,
            mean_iso_accel_max_speed: averages.mean_iso_accel_max_speed,
            global_cost: joint.global_cost,
            clamped_cost_share: joint.clamped_cost_share,
            file: Some(file),
            iterations: Some(r.iterations),
        });
    }
    for d in &marks {
        let [a0, av, cost, share] = figures(d, space)?;
        rows.push(Row {
            name: d.name.clone(),
            budget: None,
            sum_peak_torque: d.sum_peak_torque(),
            mean_iso_accel_zero: a0.unwrap_or(f64::NAN),
            mean_iso_accel_max_speed: av.unwrap_or(f64::NAN),
            global_cost: cost,
            clamped_cost_share: share,
            file: None,
            iterations: None,
        });
    }
    let about = json!({
        "objective": options.objective.name(),
        "averages_space": space,
        "averages_grid": [256, 256],
        "global_cost_space": "joint",
        "global_cost_grid": [256, 256],
    });
    write_table(dir, &rows, about, seconds)
}

/// A spatial arm's sweep (`BudgetSweep<ScalingOptimizer>`, each budget its own study from
/// `start`), written as the planar one is: each budget's design, `sweep.json` and
/// `sweep.csv`, with the `--mark` robots beside the curve. The averages are the report's:
/// the whole joint box on `options.report_samples` randomised Halton samples.
pub fn sweep_chain_command(
    c: &OptimizeCmd,
    start: &JointsDesign,
    cons: &ScalingConstraints,
    options: &ScalingOptions,
    text: &str,
) -> Result<Value, Failure> {
    let (budgets, dir) = range_and_folder("--sweep-budget", text, "500:1200:15", &c.out)?;
    // Every budget is checked before any run (the sweep's own check), then the folder made.
    let mut sweep = BudgetSweep::<ScalingOptimizer>::new(start, cons, options, &budgets)
        .map_err(|e| fail(format!("--sweep-budget: {}", e.detail())))?;
    let marks: Vec<JointsDesign> = c
        .mark
        .iter()
        .map(|m| match crate::spatial::load(m, &c.model)? {
            AnyDesign::Chain(d) => Ok(d),
            AnyDesign::Planar(_) => Err(fail(format!(
                "--mark: {m} is a planar design; a spatial arm's sweep marks spatial arms"
            ))),
        })
        .collect::<Result<_, _>>()?;
    std::fs::create_dir_all(dir)
        .map_err(|e| fail(format!("--out: cannot create {}: {e}", dir.display())))?;
    let t0 = std::time::Instant::now();
    let bar = crate::progress::bar(budgets.len() as u64, "torque sweep", "budgets");
    while sweep.step()? {
        bar.set_position(sweep.points().len() as u64);
    }
    bar.finish_and_clear();
    let seconds = t0.elapsed().as_secs_f64();
    let row = |name: &str, s: &BoxSummary, sum: f64| Row {
        name: name.to_owned(),
        budget: None,
        sum_peak_torque: sum,
        mean_iso_accel_zero: s.mean_iso_accel_zero,
        mean_iso_accel_max_speed: s.mean_iso_accel_max_speed,
        global_cost: s.global_cost,
        clamped_cost_share: s.clamped_cost_share,
        file: None,
        iterations: None,
    };
    let mut rows = Vec::new();
    for ((b, r), file) in budgets
        .iter()
        .zip(sweep.points())
        .zip(budget_files(&budgets))
    {
        write(&dir.join(&file), &(r.design.to_json() + "\n"))?;
        rows.push(Row {
            budget: Some(*b),
            file: Some(file),
            iterations: Some(r.iterations),
            ..row(&r.design.name, &r.after, r.sum_peak_torque[1])
        });
    }
    for d in &marks {
        let chain = SerialChain::try_new(d)?;
        let s = chain_summary(&chain, options.report_samples, options.seed)?;
        rows.push(row(&d.name, &s, chain.sum_peak_torque()));
    }
    let about = json!({
        "objective": "iso-accel",
        "averages_space": "joint box, randomised Halton",
        "averages_samples": options.report_samples,
        "global_cost_space": "joint box, randomised Halton",
        "global_cost_samples": options.report_samples,
    });
    write_table(dir, &rows, about, seconds)
}

/// The budgets option `flag` asks for (`LOW:HIGH:COUNT`, `example` in its error), and
/// `--out` as the sweep's folder (refused where it is a file).
pub(crate) fn range_and_folder<'a>(
    flag: &str,
    text: &str,
    example: &str,
    dir: &'a Path,
) -> Result<(Vec<f64>, &'a Path), Failure> {
    let (lo, hi, n) = parse_range(flag, text, example)?;
    let budgets = optimize::budgets(lo, hi, n).map_err(|e| fail(e.with_field(flag).to_string()))?;
    if dir.is_file() {
        return Err(fail(format!(
            "--out: {} is a file; a sweep writes a folder",
            dir.display()
        )));
    }
    Ok((budgets, dir))
}

/// Writes `sweep.json` (`about`, the points and the marks) and `sweep.csv`; what the
/// command prints.
fn write_table(dir: &Path, rows: &[Row], mut about: Value, seconds: f64) -> Result<Value, Failure> {
    let json_row = |r: &Row| {
        json!({
            "name": r.name,
            "budget": r.budget.map(number),
            "sum_peak_torque": number(r.sum_peak_torque),
            "mean_iso_accel_zero": number(r.mean_iso_accel_zero),
            "mean_iso_accel_max_speed": number(r.mean_iso_accel_max_speed),
            "global_cost": r.global_cost.map(number),
            "clamped_cost_share": r.clamped_cost_share.map(number),
            "file": r.file,
            "iterations": r.iterations,
        })
    };
    let (curve, marked): (Vec<&Row>, Vec<&Row>) = rows.iter().partition(|r| r.budget.is_some());
    let objective = about["objective"].clone();
    about["points"] = curve.iter().map(|r| json_row(r)).collect();
    about["marks"] = marked.iter().map(|r| json_row(r)).collect();
    about["seconds"] = json!(seconds);
    let table = about;
    write(
        &dir.join("sweep.json"),
        &(serde_json::to_string_pretty(&table).unwrap_or_default() + "\n"),
    )?;
    let mut csv = String::from(
        "kind,name,budget,sum_peak_torque,mean_iso_accel_zero,mean_iso_accel_max_speed,global_cost,clamped_cost_share,file\n",
    );
    for r in rows {
        let opt = |v: Option<f64>| v.map(csv_number).unwrap_or_default();
        csv.push_str(&format!(
            "{},\"{}\",{},{},{},{},{},{},{}\n",
            if r.budget.is_some() { "point" } else { "mark" },
            r.name.replace('"', "\"\""),
            opt(r.budget),
            csv_number(r.sum_peak_torque),
            csv_number(r.mean_iso_accel_zero),
            csv_number(r.mean_iso_accel_max_speed),
            opt(r.global_cost),
            opt(r.clamped_cost_share),
            r.file.clone().unwrap_or_default()
        ));
    }
    write(&dir.join("sweep.csv"), &csv)?;
    Ok(json!({
        "out": dir.display().to_string(),
        "budgets": curve.len(),
        "objective": objective,
        "table": ["sweep.json", "sweep.csv"],
        "points": curve.iter().map(|r| json_row(r)).collect::<Vec<_>>(),
        "marks": marked.iter().map(|r| json_row(r)).collect::<Vec<_>>(),
        "seconds": seconds,
    }))
}

/// Writes `text` to `path` as every `--out` is written ([`crate::Destination`]): the old
/// file or the whole new one, never a part.
fn write(path: &Path, text: &str) -> Result<(), Failure> {
    crate::Destination::claim(path)?.commit(text)
}
