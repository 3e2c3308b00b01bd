//! The command line's spatial side: loading a design of either form or a URDF, and `eval`,
//! `import` and `map` for serial chains.

use std::io::{self, Write};

use clap::{Args, ValueEnum};
use opspace::analysis::chain::analyze_chain;
use opspace::error::FieldPath;
use opspace::model::urdf::{import_with_actuators, Actuators};
use opspace::model::{
    AnyDesign, FrameSpec, InertiaSpec, JointsDesign, PayloadSpec, ReadOptions, SerialChain,
    ToolTask,
};
use opspace::workspace::chain::{chain_map, chain_summary, DEFAULT_SAMPLES};
use opspace::{DesignError, Figure};
use serde_json::{json, Value};

use crate::render::{number, vector};
use crate::{
    argument_error, csv_number, fail, parse_list, pretty, read_input, say, stdout_error, Failure,
};

/// The task of a spatial arm on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum TaskArg {
    /// x, y, z (m = 3).
    Position,
    /// x, y, z, rx, ry, rz (m = 6).
    Pose,
}

/// How a URDF or a spatial design is read: the arguments every command that takes a
/// design also takes.
#[derive(Args, Clone, Default)]
pub struct ModelArgs {
    /// A URDF's tip link (default: its deepest leaf).
    #[arg(long)]
    pub tip: Option<String>,
    /// The task of a spatial arm (default: the design's, position for a URDF).
    #[arg(long, value_enum)]
    pub task: Option<TaskArg>,
    /// The angular weight w of eq. 20 (m/rad) for a task with angular coordinates.
    #[arg(long, allow_negative_numbers = true)]
    pub angular_weight: Option<f64>,
    /// A JSON file of actuators by joint name, `{"JOINT": {"peak_torque": …,
    /// "torque_at_max_speed": …, "max_speed": …}}`, replacing a URDF's effort and velocity
    /// limits (and allowing joints without them).
    #[arg(long)]
    pub actuators: Option<String>,
    /// A payload of this mass (kg) held at the tool point, replacing the design's.
    #[arg(
        long,
        allow_negative_numbers = true,
        help_heading = "Payload and tool point"
    )]
    pub payload: Option<f64>,
    /// The payload's centre of mass in the tool frame, x,y,z (m; default the tool point;
    /// a planar arm's x runs along its last link, and z moves nothing).
    #[arg(
        long,
        allow_negative_numbers = true,
        help_heading = "Payload and tool point"
    )]
    pub payload_com: Option<String>,
    /// The payload's inertia about its centre of mass in the tool frame (kg·m²):
    /// ixx,iyy,izz[,ixy,ixz,iyz] (default none, a point mass); izz alone for a planar arm.
    #[arg(
        long,
        allow_negative_numbers = true,
        help_heading = "Payload and tool point"
    )]
    pub payload_inertia: Option<String>,
    /// The tool centre point moved from the design's tool frame (a URDF: its tip link):
    /// x,y,z (m) and optionally roll,pitch,yaw (rad, about the fixed x, y, z axes).
    #[arg(
        long,
        allow_negative_numbers = true,
        help_heading = "Payload and tool point"
    )]
    pub tcp: Option<String>,
}

/// The payload the options give, if any.
fn payload_option(m: &ModelArgs, planar: bool) -> Result<Option<PayloadSpec>, Failure> {
    let Some(mass) = m.payload else {
        if let Some(name) = [
            m.payload_com.as_ref().map(|_| "--payload-com"),
            m.payload_inertia.as_ref().map(|_| "--payload-inertia"),
        ]
        .into_iter()
        .flatten()
        .next()
        {
            return Err(fail(format!(
                "{name}: give the payload's mass with --payload MASS (kg)"
            )));
        }
        return Ok(None);
    };
    let com = match &m.payload_com {
        Some(text) => {
            let v = parse_list("--payload-com", text)?;
            <[f64; 3]>::try_from(v.as_slice()).map_err(|_| {
                fail(format!(
                    "--payload-com: x,y,z (m, three numbers), got {} numbers",
                    v.len()
                ))
            })?
        }
        None => [0.0; 3],
    };
    let inertia = match &m.payload_inertia {
        Some(text) => {
            let v = parse_list("--payload-inertia", text)?;
            match (v.as_slice(), planar) {
                (&[izz], true) => InertiaSpec::principal(0.0, 0.0, izz),
                (&[ixx, iyy, izz], _) => InertiaSpec::principal(ixx, iyy, izz),
                (&[ixx, iyy, izz, ixy, ixz, iyz], _) => InertiaSpec {
                    ixx,
                    ixy,
                    ixz,
                    iyy,
                    iyz,
                    izz,
                },
                _ => {
                    return Err(fail(format!(
                        "--payload-inertia: ixx,iyy,izz or ixx,iyy,izz,ixy,ixz,iyz (kg·m²){}, got {} numbers",
                        if planar { ", or izz alone" } else { "" },
                        v.len()
                    )))
                }
            }
        }
        None => InertiaSpec::default(),
    };
    Ok(Some(PayloadSpec { mass, com, inertia }))
}

/// The tool-point offset the options give, if any.
fn tcp_option(m: &ModelArgs) -> Result<Option<FrameSpec>, Failure> {
    let Some(text) = &m.tcp else {
        return Ok(None);
    };
    let v = parse_list("--tcp", text)?;
    match *v.as_slice() {
        [x, y, z] => Ok(Some(FrameSpec {
            xyz: [x, y, z],
            rpy: [0.0; 3],
        })),
        [x, y, z, roll, pitch, yaw] => Ok(Some(FrameSpec {
            xyz: [x, y, z],
            rpy: [roll, pitch, yaw],
        })),
        _ => Err(fail(format!(
            "--tcp: x,y,z (m) or x,y,z,roll,pitch,yaw (m, rad), got {} numbers",
            v.len()
        ))),
    }
}

/// An error about the payload as the option that set it names it.
fn payload_option_error(e: DesignError) -> DesignError {
    let field = e.field();
    let renamed = if field == "payload.mass" {
        Some("--payload")
    } else if field.starts_with(&FieldPath::from("payload").key("com")) {
        Some("--payload-com")
    } else if field.starts_with(&FieldPath::from("payload").key("inertia")) {
        Some("--payload-inertia")
    } else if field.starts_with(&FieldPath::from("tool")) {
        Some("--tcp")
    } else {
        None
    };
    match renamed {
        Some(name) => e.with_field(name),
        None => e,
    }
}

/// The `--actuators` file, or none.
fn actuators(m: &ModelArgs) -> Result<Actuators, Failure> {
    let Some(path) = &m.actuators else {
        return Ok(Actuators::new());
    };
    let text = read_input("--actuators", path)?;
    let mut de = serde_json::Deserializer::from_str(&text);
    let value: Actuators = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        fail(format!(
            "--actuators: {}: {} (in {path})",
            e.path(),
            e.inner().to_string().replace('\n', " ")
        ))
    })?;
    de.end()
        .map_err(|e| fail(format!("--actuators: {e} (in {path})")))?;
    Ok(value)
}

fn task_spec(t: TaskArg) -> ToolTask {
    match t {
        TaskArg::Position => ToolTask::position(),
        TaskArg::Pose => ToolTask::pose(),
    }
}

/// Reads `arg` (`preset:NAME`, a design file of either form or a URDF) with the model
/// arguments applied.
pub fn load(arg: &str, m: &ModelArgs) -> Result<AnyDesign, Failure> {
    let given = actuators(m)?;
    let mut from_urdf = false;
    let mut note = None;
    let design = if let Some(name) = arg.strip_prefix("preset:") {
        if m.tip.is_some() {
            return Err(fail(format!(
                "--tip: applies to a URDF, and {arg} is a built-in design with its own tool frame (--tcp moves it)"
            )));
        }
        AnyDesign::preset(name)
            .ok_or_else(|| crate::unknown_preset(name))?
            .with_task(m.task.map(task_spec), m.angular_weight)
            .map_err(|e| fail(task_option(e).to_string()))?
    } else {
        let text = read_input("design", arg)?;
        let options = ReadOptions {
            tip: m.tip.as_deref(),
            task: m.task.map(task_spec),
            angular_weight: m.angular_weight,
            actuators: Some(&given),
        };
        let (design, got) = AnyDesign::read(arg, &text, &options)
            .map_err(|e| fail(in_file(&task_option(e), arg, m)))?;
        if let Some(got) = got {
            from_urdf = true;
            if got.default_tip {
                // Said once the design is accepted whole: a refusal is one line.
                note = Some(format!(
                    "note: tip link {:?} (the deepest leaf; --tip chooses another), {} joints",
                    got.tip,
                    got.design.joints.len()
                ));
            }
        }
        design
    };
    let planar = matches!(design, AnyDesign::Planar(_));
    let payload = payload_option(m, planar)?;
    let tcp = tcp_option(m)?;
    match design {
        AnyDesign::Chain(mut d) => {
            if !from_urdf {
                set_actuators(&mut d, &given, m)?;
            }
            if let Some(tcp) = tcp {
                d.tool = d.tool.then(&tcp);
            }
            if payload.is_some() {
                d.payload = payload;
            }
            SerialChain::try_new(&d).map_err(|e| {
                let e = angular_weight_option(e);
                fail(if m.payload.is_some() || m.tcp.is_some() {
                    payload_option_error(e).to_string()
                } else {
                    e.to_string()
                })
            })?;
            if let Some(note) = note {
                say(&note);
            }
            Ok(AnyDesign::Chain(d))
        }
        AnyDesign::Planar(mut d) => {
            if m.actuators.is_some() {
                return Err(fail(
                    "--actuators: applies to a spatial arm's named joints; a planar design gives each link's actuator in its file (\"links\"[i].actuator)",
                ));
            }
            if let Some(tcp) = tcp {
                // In the plane: the design's tool frame (the end of the last link by
                // default) followed by the option's; `Arm::try_new` refuses z, roll, pitch.
                d.tool = Some(d.tool.unwrap_or_default().then(&tcp));
            }
            if payload.is_some() {
                d.payload = payload;
            }
            if m.angular_weight.is_some() || m.payload.is_some() || m.tcp.is_some() {
                opspace::Arm::try_new(&d).map_err(|e| {
                    fail(payload_option_error(angular_weight_option(e)).to_string())
                })?;
            }
            Ok(AnyDesign::Planar(d))
        }
    }
}

/// The actuators of `--actuators` set on a chain design's joints by name.
fn set_actuators(d: &mut JointsDesign, given: &Actuators, m: &ModelArgs) -> Result<(), Failure> {
    for (name, actuator) in given {
        let Some(joint) = d.joints.iter_mut().find(|j| &j.name == name) else {
            let names: Vec<&str> = d.joints.iter().map(|j| j.name.as_str()).collect();
            return Err(fail(format!(
                "--actuators: {name}: names no joint of the chain (its joints are {}) (in {})",
                names.join(", "),
                m.actuators.as_deref().unwrap_or_default()
            )));
        };
        joint.actuator = actuator.clone();
    }
    if !given.is_empty() {
        SerialChain::try_new(d).map_err(|e| fail(in_file(&e, "", m)))?;
    }
    Ok(())
}

/// A design error with the file it comes from: the `--actuators` file for an actuator it
/// gave, else `file`.
fn in_file(e: &DesignError, file: &str, m: &ModelArgs) -> String {
    // The actuators file's own entries, or a joint's actuator that it gave.
    let from_actuators = e.field().first_key() == Some("actuators")
        || e.field()
            .steps()
            .iter()
            .any(|s| matches!(s, opspace::error::Step::Key { key, .. } if key == "actuator"));
    match &m.actuators {
        Some(path) if from_actuators => {
            format!("{e} (in {path})")
        }
        _ if file.is_empty() => e.to_string(),
        _ => format!("{e} (in {file})"),
    }
}

/// A refused `--task` (a planar design's) named as the option.
fn task_option(e: DesignError) -> DesignError {
    if e.field() == "task" {
        e.with_field("--task")
    } else {
        e
    }
}

/// An error about the task's angular weight as the option that set it names it.
fn angular_weight_option(e: DesignError) -> DesignError {
    if e.field() == "task.angular_weight" {
        e.with_field("--angular-weight")
    } else {
        e
    }
}

/// `opspace import`: the design JSON of a URDF.
pub fn import_command(urdf: &str, m: &ModelArgs) -> Result<String, Failure> {
    let text = read_input("urdf", urdf)?;
    let mut task = m.task.map_or_else(ToolTask::position, task_spec);
    if let Some(w) = m.angular_weight {
        task.angular_weight = w;
    }
    let got = import_with_actuators(&text, m.tip.as_deref(), task, &actuators(m)?)
        .map_err(|e| fail(in_file(&angular_weight_option(e), urdf, m)))?;
    let how = if got.default_tip {
        " (the deepest leaf; --tip chooses another)"
    } else {
        ""
    };
    say(&format!(
        "note: tip link {:?}{how}, {} joints",
        got.tip,
        got.design.joints.len()
    ));
    for (joint, value) in &got.locked {
        say(&format!(
            "note: joint {joint} is off the chain: locked at {value}"
        ));
    }
    for (link, into) in &got.lumped {
        say(&format!("note: link {link} is lumped into {into}"));
    }
    Ok(got.design.to_json())
}

/// `opspace eval` on a chain: the planar keys with the chain's shapes, and the task's
/// coordinates.
pub fn eval_chain(
    design: &JointsDesign,
    design_arg: &str,
    q: &str,
    qd: Option<&str>,
) -> Result<Value, Failure> {
    let chain = SerialChain::try_new(design)?;
    let q = crate::configuration(q, design_arg, &chain)?;
    let qd = qd
        .map(|t| parse_list("--qd", t))
        .transpose()?
        .unwrap_or_default();
    let a = analyze_chain(&chain, &q, &qd).map_err(|e| argument_error(&e))?;
    let r = a.placement.tool_rotation;
    let names: Vec<Value> = chain
        .coordinates()
        .iter()
        .map(|c| serde_json::to_value(c).unwrap_or(Value::Null))
        .collect();
    let mut out = crate::render::analysis_keys(&a, &design.name, &json!(design.payload));
    let extra = json!({
        "joints": chain.joints().iter().map(|j| j.name.clone()).collect::<Vec<_>>(),
        "coordinates": names,
        "tool_in_base": a.placement.tool_in_base.to_array(),
        "tool_rotation": [r.row(0).to_array(), r.row(1).to_array(), r.row(2).to_array()],
        // For drawing (m = 3): each face of D_a0 as its vertices, counter-clockwise from outside.
        "polytope_zero_faces": a
            .polytope_zero_faces()
            .iter()
            .map(|f| f.iter().map(|p| vector(p.iter())).collect::<Vec<_>>())
            .collect::<Vec<_>>(),
    });
    if let (Value::Object(o), Value::Object(e)) = (&mut out, extra) {
        o.extend(e);
    }
    Ok(out)
}

/// What `opspace map` does with a chain.
pub struct JointMapArgs<'a> {
    pub grid: Option<&'a str>,
    pub summary: bool,
    pub csv: bool,
    pub joints: &'a str,
    pub at: Option<&'a str>,
    pub samples: Option<usize>,
    pub seed: u64,
}

/// Cells of a chain map kept in memory at most (a chain map is computed whole).
const MAX_CHAIN_CELLS: usize = 1 << 20;

/// `opspace map` on a chain: the summary over the joint box, or a map over two joints.
pub fn map_chain(
    out: &mut dyn Write,
    design: &JointsDesign,
    a: &JointMapArgs<'_>,
) -> Result<(), Failure> {
    let chain = SerialChain::try_new(design)?;
    if a.summary {
        let n = a.samples.unwrap_or(DEFAULT_SAMPLES);
        let s = chain_summary(&chain, n, a.seed).map_err(|e| {
            if e.field() == "samples" {
                fail(e.with_field("--samples").to_string())
            } else {
                argument_error(&e)
            }
        })?;
        let text = if a.csv {
            format!(
                "mean_iso_accel_zero,mean_iso_accel_max_speed,global_cost,se_iso_accel_zero,se_iso_accel_max_speed,se_global_cost,samples,seed,clamped_share,clamped_cost_share\n{},{},{},{},{},{},{},{},{},{}",
                csv_number(s.mean_iso_accel_zero),
                csv_number(s.mean_iso_accel_max_speed),
                s.global_cost.map(csv_number).unwrap_or_default(),
                csv_number(s.standard_error[0]),
                csv_number(s.standard_error[1]),
                csv_number(s.standard_error[2]),
                s.samples,
                s.seed,
                s.clamped_share.map(csv_number).unwrap_or_default(),
                s.clamped_cost_share.map(csv_number).unwrap_or_default()
            )
        } else {
            pretty(&json!({
                "mean_iso_accel_zero": number(s.mean_iso_accel_zero),
                "mean_iso_accel_max_speed": number(s.mean_iso_accel_max_speed),
                "global_cost": s.global_cost.map(number),
                "clamped_share": s.clamped_share.map(number),
                "clamped_cost_share": s.clamped_cost_share.map(number),
                "standard_error": {
                    "mean_iso_accel_zero": number(s.standard_error[0]),
                    "mean_iso_accel_max_speed": number(s.standard_error[1]),
                    "global_cost": number(s.standard_error[2]),
                },
                "samples": s.samples,
                "seed": s.seed,
                "space": "joint box, randomised Halton",
            }))
        };
        return writeln!(out, "{text}").map_err(|e| stdout_error(&e));
    }
    let grid = crate::parse_grid(a.grid.unwrap_or("64x64"))?;
    if grid[0].saturating_mul(grid[1]) > MAX_CHAIN_CELLS {
        return Err(fail(format!(
            "--grid: {}x{} is more than {MAX_CHAIN_CELLS} cells, the most a spatial map computes at once",
            grid[0], grid[1]
        )));
    }
    let joints = crate::parse_axes(a.joints)?;
    let at_option = crate::as_typed("--base-q", "--at");
    let at = a.at.map(|t| parse_list(at_option, t)).transpose()?;
    let m = chain_map(&chain, joints, at.as_deref(), grid).map_err(|e| {
        let field = e.field();
        if field == "joints" {
            fail(e.with_field(crate::axes_option()).to_string())
        } else if field == "grid" {
            fail(e.with_field("--grid").to_string())
        } else if field.first_key() == Some("at") {
            let option = field.clone().with_first_key(at_option);
            fail(e.with_field(option).to_string())
        } else {
            argument_error(&e)
        }
    })?;
    let mut w = io::BufWriter::new(out);
    let io = |e: io::Error| stdout_error(&e);
    let nx = m.x.len();
    if a.csv {
        let mut header = format!("ix,iy,q{},q{}", m.joints[0] + 1, m.joints[1] + 1);
        for f in Figure::ALL {
            header.push(',');
            header.push_str(f.name());
        }
        writeln!(w, "{header}").map_err(io)?;
        for (k, cell) in m.samples.iter().enumerate() {
            let (ix, iy) = (k % nx, k / nx);
            let mut line = format!("{ix},{iy},{},{}", csv_number(m.x[ix]), csv_number(m.y[iy]));
            for f in Figure::ALL {
                line.push(',');
                if let Some(v) = cell.and_then(|s| f.defined(&s)) {
                    line.push_str(&csv_number(v));
                }
            }
            writeln!(w, "{line}").map_err(io)?;
        }
    } else {
        let mut metrics = serde_json::Map::new();
        for f in Figure::ALL {
            let rows: Vec<Value> = m
                .samples
                .chunks(nx)
                .map(|row| {
                    Value::Array(
                        row.iter()
                            .map(|c| c.and_then(|s| f.defined(&s)).map_or(Value::Null, number))
                            .collect(),
                    )
                })
                .collect();
            metrics.insert(f.name().to_owned(), Value::Array(rows));
        }
        let names = chain.joints();
        let v = json!({
            "space": "joint",
            "joints": m.joints.map(|j| j + 1),
            "x_axis": names[m.joints[0]].name,
            "y_axis": names[m.joints[1]].name,
            "at": m.at,
            "x": m.x,
            "y": m.y,
            "units": {"x": "rad", "iso_accel": "m/s^2", "norm": "m/s^2", "cond": "1", "local_cost": "s^2/m"},
            "metrics": metrics,
        });
        writeln!(w, "{}", serde_json::to_string(&v).unwrap_or_default()).map_err(io)?;
    }
    w.flush().map_err(io)
}

/// `opspace optimize` on a spatial arm: actuator sizing and link-length scales under a
/// torque budget (default: the design's own Σ), maximising ā0 + āv over the joint box.
pub fn optimize_chain_command(
    c: &crate::OptimizeCmd,
    start: &JointsDesign,
) -> Result<Value, Failure> {
    use opspace::optimize::scaling::{optimize_chain, ScalingConstraints, ScalingOptions};
    if c.free_masses || c.free_inertias {
        return Err(fail(
            "--free-masses and --free-inertias: planar designs only; a spatial arm's study sizes the actuators and scales the links",
        ));
    }
    if matches!(c.objective, crate::ObjectiveArg::PaperCost) {
        return Err(fail(
            "--objective: a spatial arm's study maximises ā0 + āv (iso-accel); eq. 27's cost is for planar designs",
        ));
    }
    let mut cons = match c.constraints.as_str() {
        "paper" => ScalingConstraints::default(),
        "paper-eq35" => {
            return Err(fail(
                "--constraints: paper-eq35 is the paper's structural model of a planar arm's links; a spatial arm's study takes paper (its default bounds) or a constraints file",
            ))
        }
        file => {
            let text = read_input("--constraints", file)?;
            ScalingConstraints::from_json(&text).map_err(|e| fail(format!("{e} (in {file})")))?
        }
    };
    if let Some(b) = c.torque_budget {
        cons.torque_budget = Some(b);
    }
    let options = ScalingOptions {
        seed: c.seed,
        max_iterations: c.max_iterations,
        restarts: c.restarts,
        ..ScalingOptions::default()
    };
    if let Some(text) = c.sweep_budget.as_deref() {
        return crate::sweep::sweep_chain_command(c, start, &cons, &options, text);
    }
    if !c.mark.is_empty() {
        return Err(fail("--mark: goes with --sweep-budget"));
    }
    let destination = crate::Destination::claim(&c.out)?;
    let t0 = std::time::Instant::now();
    let spinner = crate::progress::spinner(&format!("optimizing {}", start.name));
    let r = optimize_chain(start, &cons, &options);
    spinner.finish_and_clear();
    let r = r.map_err(|e| {
        if e.field() == "constraints.torque_budget" && c.torque_budget.is_some() {
            fail(e.with_field("--torque-budget").to_string())
        } else {
            argument_error(&e)
        }
    })?;
    let seconds = t0.elapsed().as_secs_f64();
    destination.commit(r.design.to_json() + "\n")?;
    let s = |b: &opspace::workspace::sampling::BoxSummary| {
        json!({
            "mean_iso_accel_zero": number(b.mean_iso_accel_zero),
            "mean_iso_accel_max_speed": number(b.mean_iso_accel_max_speed),
            "global_cost": b.global_cost.map(number),
            "standard_error": {
                "mean_iso_accel_zero": number(b.standard_error[0]),
                "mean_iso_accel_max_speed": number(b.standard_error[1]),
            },
            "samples": b.samples,
        })
    };
    let words = crate::render::in_words(
        &crate::render::Outcome {
            mean_iso_accel_zero: [r.before.mean_iso_accel_zero, r.after.mean_iso_accel_zero],
            mean_iso_accel_max_speed: [
                r.before.mean_iso_accel_max_speed,
                r.after.mean_iso_accel_max_speed,
            ],
            global_cost: [r.before.global_cost, r.after.global_cost],
            sum_peak_torque: r.sum_peak_torque,
            converged: r.converged,
        },
        &c.out.display().to_string(),
    );
    Ok(json!({
        "in_words": words,
        "out": c.out.display().to_string(),
        "objective": "iso-accel",
        "before": s(&r.before),
        "after": s(&r.after),
        "cost_before": number(r.objective[0]),
        "cost_after": number(r.objective[1]),
        "poll_samples": options.samples,
        "sum_peak_torque_before": number(r.sum_peak_torque[0]),
        "sum_peak_torque_after": number(r.sum_peak_torque[1]),
        "torque_budget": number(r.torque_budget),
        "torque_factors": r.torque_factors.iter().map(|v| number(*v)).collect::<Vec<_>>(),
        "length_scales": r.length_scales.iter().map(|v| number(*v)).collect::<Vec<_>>(),
        "iterations": r.iterations,
        "evaluations": r.evaluations,
        "converged": r.converged,
        "starts": r.starts.iter().map(|s| json!({
            "iterations": s.iterations,
            "evaluations": s.evaluations,
            "best": number(s.best),
        })).collect::<Vec<_>>(),
        "seconds": seconds,
    }))
}
