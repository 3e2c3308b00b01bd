//! `opspace optimize DESIGN --mass-budget KG [--catalogue FILE]`: a motor and a gear ratio
//! per joint from a catalogue (and a planar arm's link lengths) under a mass budget, and
//! `--sweep-mass LOW:HIGH:COUNT --out DIR`, the trade-off by budget. Planar and spatial
//! arms alike, through the core's one drive study.

use std::path::Path;

use opspace::model::catalogue::Catalogue;
use opspace::model::AnyDesign;
use opspace::optimize::drives::{
    DriveChoice, DriveConstraints, DriveOptimizer, DriveOptions, DriveReport,
};
use opspace::optimize::BudgetSweep;
use opspace::workspace::sampling::BoxSummary;
use serde_json::{json, Value};

use crate::render::number;
use crate::{csv_number, fail, read_input, Failure, OptimizeCmd};

/// What the drive study was asked for beside the common options.
#[derive(clap::Args)]
pub(crate) struct DriveCmd {
    /// Choose a motor and a gear ratio per joint from the catalogue (with a planar
    /// arm's link lengths), maximising ā0 + āv, the drives weighing at most this
    /// together, Σ (motor + gear) mass (kg). Each joint keeps its operating speed
    /// (`max_speed`).
    #[arg(long, value_name = "KG")]
    pub(crate) mass_budget: Option<f64>,
    /// The trade-off by mass: the drive study at each of COUNT budgets from LOW to HIGH
    /// kg (`2:8:7`); --out is then a folder, receiving each design (mass-B.json) and
    /// the table sweep.json and sweep.csv.
    #[arg(long, value_name = "LOW:HIGH:COUNT", allow_hyphen_values = true)]
    pub(crate) sweep_mass: Option<String>,
    /// The motors and gears to choose from (a JSON file of the form of
    /// assets/actuators/catalogue.json); default the built-in catalogue.
    #[arg(long, value_name = "FILE")]
    pub(crate) catalogue: Option<String>,
    /// With --mass-budget or --sweep-mass: keep a planar arm's link lengths (by
    /// default the study moves length between neighbouring links, the reach kept).
    #[arg(long)]
    pub(crate) keep_lengths: bool,
    /// Which link carries a chosen drive's mass: `before` the joint (its parent, the
    /// default) or `after` it (the link it moves).
    #[arg(long, value_enum, default_value = "before")]
    pub(crate) placement: crate::PlacementArg,
}

fn choice_json(c: &DriveChoice) -> Value {
    json!({
        "motor": c.motor,
        "gear": c.gear,
        "ratio": number(c.ratio),
        "peak_torque": number(c.peak_torque),
        "torque_at_max_speed": number(c.torque_at_max_speed),
        "top_speed": number(c.top_speed),
        "armature": number(c.armature),
        "mass": number(c.mass),
    })
}

fn summary_json(s: &BoxSummary) -> Value {
    json!({
        "mean_iso_accel_zero": number(s.mean_iso_accel_zero),
        "mean_iso_accel_max_speed": number(s.mean_iso_accel_max_speed),
        "standard_error": s.standard_error.map(number),
        "global_cost": s.global_cost.map(number),
        "samples": s.samples,
    })
}

/// The drive study's constraints and options from the command line; refuses the options
/// of the torque studies.
fn setup(c: &OptimizeCmd) -> Result<(DriveConstraints, DriveOptions), Failure> {
    let d = &c.drives;
    for (given, name) in [
        (c.torque_budget.is_some(), "--torque-budget"),
        (c.sweep_budget.is_some(), "--sweep-budget"),
        (c.free_masses, "--free-masses"),
        (c.free_inertias, "--free-inertias"),
        (c.mass_factor_max.is_some(), "--mass-factor-max"),
        (c.constraints != "paper", "--constraints"),
        (
            matches!(c.objective, crate::ObjectiveArg::PaperCost),
            "--objective paper-cost",
        ),
    ] {
        if given {
            return Err(fail(format!(
                "{name}: belongs to the torque-budget study; --mass-budget and --sweep-mass choose motors and gears (ā0 + āv under a mass budget)"
            )));
        }
    }
    let catalogue = match d.catalogue.as_deref() {
        None => Catalogue::builtin(),
        Some(file) => {
            let text = read_input("--catalogue", file)?;
            Catalogue::from_json(&text)
                .map_err(|e| fail(format!("--catalogue: {e} (in {file})")))?
        }
    };
    let mut cons = DriveConstraints::new(d.mass_budget.unwrap_or(f64::NAN));
    cons.catalogue = catalogue;
    cons.lengths = !d.keep_lengths;
    cons.placement = d.placement.core();
    let options = DriveOptions {
        seed: c.seed,
        max_rounds: c.max_iterations.clamp(1, 50),
        ..DriveOptions::default()
    };
    Ok((cons, options))
}

fn budget_error(flag: &str) -> impl Fn(opspace::DesignError) -> Failure + '_ {
    move |e| {
        if e.field() == "constraints.mass_budget" {
            fail(e.with_field(flag).to_string())
        } else {
            e.into()
        }
    }
}

/// Runs the study (or the sweep) and writes `--out`; what the command prints.
pub(crate) fn drives_command(c: &OptimizeCmd, start: &AnyDesign) -> Result<Value, Failure> {
    let d = &c.drives;
    let (cons, options) = setup(c)?;
    if let Some(text) = d.sweep_mass.as_deref() {
        if d.mass_budget.is_some() {
            return Err(fail(
                "--mass-budget: give one budget or --sweep-mass, not both",
            ));
        }
        return sweep_mass(c, start, &cons, &options, text);
    }
    if !c.mark.is_empty() {
        return Err(fail("--mark: goes with --sweep-mass"));
    }
    let destination = crate::Destination::claim(&c.out)?;
    let t0 = std::time::Instant::now();
    let mut run =
        DriveOptimizer::new(start, &cons, &options).map_err(budget_error("--mass-budget"))?;
    let bar = crate::progress::bar(1000, &format!("choosing drives for {}", start.name()), "‰");
    while run.step()? {
        bar.set_position((1000.0 * run.progress()) as u64);
    }
    bar.finish_and_clear();
    let r = run.finish()?;
    let seconds = t0.elapsed().as_secs_f64();
    destination.commit(r.design.to_json() + "\n")?;
    Ok(report_json(&r, &c.out, seconds))
}

fn report_json(r: &DriveReport, out: &Path, seconds: f64) -> Value {
    let pct = |a: f64, b: f64| {
        if a.abs() > 0.0 {
            format!(" ({:+.0} %)", 100.0 * (b - a) / a)
        } else {
            String::new()
        }
    };
    let (b, a) = (&r.before, &r.after);
    let words = format!(
        "ā0 {:.1} → {:.1} m/s²{}, āv {:.1} → {:.1} m/s²{} against the given actuators; drives {:.2} kg of a {:.2} kg budget: {}; {}; the design is in {}",
        b.mean_iso_accel_zero,
        a.mean_iso_accel_zero,
        pct(b.mean_iso_accel_zero, a.mean_iso_accel_zero),
        b.mean_iso_accel_max_speed,
        a.mean_iso_accel_max_speed,
        pct(b.mean_iso_accel_max_speed, a.mean_iso_accel_max_speed),
        r.drive_mass,
        r.mass_budget,
        r.choices
            .iter()
            .map(|c| format!("{} + {} at {}:1", c.motor, c.gear, number(c.ratio)))
            .collect::<Vec<_>>()
            .join("; "),
        if r.converged {
            "the search converged"
        } else {
            "the search stopped at its round limit (--max-iterations), not converged"
        },
        out.display()
    );
    json!({
        "in_words": words,
        "out": out.display().to_string(),
        "study": "drives",
        "objective": "iso-accel",
        "mass_budget": number(r.mass_budget),
        "drive_mass": number(r.drive_mass),
        "drives": r.choices.iter().map(choice_json).collect::<Vec<_>>(),
        "before": summary_json(&r.before),
        "lightest_drives": summary_json(&r.first_summary),
        "after": summary_json(&r.after),
        "averages_space": "joint box, randomised Halton",
        "steps": r.steps,
        "evaluations": r.evaluations,
        "converged": r.converged,
        "seconds": seconds,
    })
}

/// The mass sweep: each budget's design to `DIR/mass-B.json`, the table to
/// `DIR/sweep.json` and `DIR/sweep.csv`.
fn sweep_mass(
    c: &OptimizeCmd,
    start: &AnyDesign,
    cons: &DriveConstraints,
    options: &DriveOptions,
    text: &str,
) -> Result<Value, Failure> {
    let (budgets, dir) = crate::sweep::range_and_folder("--sweep-mass", text, "2:8:7", &c.out)?;
    let mut sweep = BudgetSweep::<DriveOptimizer>::new(start, cons, options, &budgets)
        .map_err(|e| fail(format!("--sweep-mass: {}", e.detail())))?;
    let marks: Vec<AnyDesign> = c
        .mark
        .iter()
        .map(|m| crate::spatial::load(m, &c.model))
        .collect::<Result<_, _>>()?;
    std::fs::create_dir_all(dir)
        .map_err(|e| fail(format!("--out: cannot create {}: {e}", dir.display())))?;
    let t0 = std::time::Instant::now();
    let bar = crate::progress::bar(budgets.len() as u64, "mass sweep", "budgets");
    while sweep.step()? {
        bar.set_position(sweep.points().len() as u64);
    }
    bar.finish_and_clear();
    let seconds = t0.elapsed().as_secs_f64();
    let files: Vec<String> = crate::sweep::budget_files(&budgets)
        .into_iter()
        .map(|f| f.replacen("budget-", "mass-", 1))
        .collect();
    let mut points = Vec::new();
    let mut csv = String::from(
        "kind,name,mass_budget,drive_mass,sum_peak_torque,mean_iso_accel_zero,mean_iso_accel_max_speed,motors,gears,ratios,file\n",
    );
    for ((b, r), file) in budgets.iter().zip(sweep.points()).zip(&files) {
        crate::Destination::claim(&dir.join(file))?.commit(r.design.to_json() + "\n")?;
        let join = |f: &dyn Fn(&DriveChoice) -> String| {
            r.choices.iter().map(f).collect::<Vec<_>>().join(";")
        };
        csv.push_str(&format!(
            "point,\"{}\",{},{},{},{},{},\"{}\",\"{}\",{},{}\n",
            r.design.name().replace('"', "\"\""),
            csv_number(*b),
            csv_number(r.drive_mass),
            csv_number(r.design.sum_peak_torque()),
            csv_number(r.after.mean_iso_accel_zero),
            csv_number(r.after.mean_iso_accel_max_speed),
            join(&|c| c.motor.clone()),
            join(&|c| c.gear.clone()),
            join(&|c| csv_number(c.ratio)),
            file
        ));
        points.push(json!({
            "mass_budget": number(*b),
            "drive_mass": number(r.drive_mass),
            "sum_peak_torque": number(r.design.sum_peak_torque()),
            "after": summary_json(&r.after),
            "drives": r.choices.iter().map(choice_json).collect::<Vec<_>>(),
            "file": file,
        }));
    }
    let mut marked = Vec::new();
    for m in &marks {
        let s =
            opspace::optimize::drives::evaluate_summary(m, options.report_samples, options.seed)?;
        let drives: Vec<DriveChoice> = opspace::optimize::drives::choices(m)?
            .into_iter()
            .flatten()
            .collect();
        let join =
            |f: &dyn Fn(&DriveChoice) -> String| drives.iter().map(f).collect::<Vec<_>>().join(";");
        csv.push_str(&format!(
            "mark,\"{}\",,{},{},{},{},\"{}\",\"{}\",{},\n",
            m.name().replace('"', "\"\""),
            csv_number(m.drive_mass()),
            csv_number(m.sum_peak_torque()),
            csv_number(s.mean_iso_accel_zero),
            csv_number(s.mean_iso_accel_max_speed),
            join(&|c| c.motor.clone()),
            join(&|c| c.gear.clone()),
            join(&|c| csv_number(c.ratio)),
        ));
        marked.push(json!({
            "name": m.name(),
            "drive_mass": number(m.drive_mass()),
            "sum_peak_torque": number(m.sum_peak_torque()),
            "summary": summary_json(&s),
            "drives": drives.iter().map(choice_json).collect::<Vec<_>>(),
        }));
    }
    let before = sweep
        .points()
        .first()
        .map_or(Value::Null, |r| summary_json(&r.before));
    let table = json!({
        "study": "drives",
        "objective": "iso-accel",
        "averages_space": "joint box, randomised Halton",
        "averages_samples": options.report_samples,
        "start": start.name(),
        "start_summary": before,
        "points": points,
        "marks": marked,
        "seconds": seconds,
    });
    crate::Destination::claim(&dir.join("sweep.json"))?
        .commit(serde_json::to_string_pretty(&table).unwrap_or_default() + "\n")?;
    crate::Destination::claim(&dir.join("sweep.csv"))?.commit(csv)?;
    Ok(json!({
        "out": dir.display().to_string(),
        "budgets": budgets.len(),
        "table": ["sweep.json", "sweep.csv"],
        "points": table["points"],
        "marks": table["marks"],
        "seconds": seconds,
    }))
}
