//! The invariants behind the fuzz targets (a reliability finding): whatever bytes a design or
//! constraints file holds, parsing, validation and every evaluation behind them end in a
//! result or a typed one-line error naming a field; never a panic, a hang, a NaN or an
//! answer on which the two evaluation paths disagree.
//!
//! Each public function is one target: `fuzz/fuzz_targets/` hands it libFuzzer's bytes
//! (`scripts/fuzz.sh`), and `tests/corpus.rs` replays the committed corpus and
//! regression cases through it on stable Rust. A broken invariant panics, which libFuzzer
//! reports as a crash and the replay as a failed test.

use arbitrary::{Arbitrary, Unstructured};
use opspace::analysis::chain::analyze_chain;
use opspace::dynamics::kinematics::Elbow;
use opspace::model::urdf::import;
use opspace::model::{AnyDesign, JointsDesign, SerialChain, ToolTask};
use opspace::optimize::{Constraints, OptimizeOptions, Optimizer, FEASIBLE};
use opspace::workspace::chain::{chain_map, chain_summary};
use opspace::{
    analyze, map, preset, summary, Analysis, Arm, Design, DesignError, MapRequest, Sample, Space,
    PRESET_NAMES,
};

/// The values every numeric field is tried at: the reliability review's extremes (denormals, 1e-160,
/// 1e15, 1e305 to the largest f64, infinities, NaN) and the ordinary values around the
/// model's limits.
pub const EXTREMES: [f64; 28] = [
    0.0,
    -0.0,
    5e-324,
    1e-320,
    1e-160,
    1e-16,
    1e-14,
    1e-12,
    1e-9,
    1e-6,
    1e-4,
    0.5,
    1.0,
    std::f64::consts::TAU,
    1e3,
    1e4,
    1e6,
    1e7,
    1e12,
    1e15,
    1e100,
    1e300,
    1e305,
    1e306,
    f64::MAX,
    f64::INFINITY,
    f64::NAN,
    -1.0,
];

/// Target `design_json`: the bytes as a design file.
pub fn design_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Design::from_json(text) {
        Ok(design) => check_design(&design, data),
        Err(e) => check_error(&e),
    }
}

/// One structural or numeric edit of a preset.
#[derive(Debug, Arbitrary)]
enum Edit {
    /// Field `field` (modulo the number of fields) set to `EXTREMES[value]`, negated when
    /// `negate`.
    Extreme { field: u8, value: u8, negate: bool },
    /// Field `field` set to any f64.
    Any { field: u8, value: f64 },
    /// Toggle the orientation task.
    Orientation,
    /// Append a copy of link `link`.
    AddLink { link: u8 },
    /// Remove link `link`.
    RemoveLink { link: u8 },
}

/// Target `design_fields`: a preset with edits (extreme values in every numeric field,
/// links added and removed), checked both as a struct (NaN and infinities included) and
/// through its JSON text.
pub fn design_fields(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let Ok(which) = u.arbitrary::<u8>() else {
        return;
    };
    let name = PRESET_NAMES[usize::from(which) % PRESET_NAMES.len()];
    let Some(mut design) = preset(name) else {
        return;
    };
    let Ok(edits) = u.arbitrary::<Vec<Edit>>() else {
        return;
    };
    for edit in edits.iter().take(16) {
        apply(&mut design, edit);
    }
    match Arm::try_new(&design) {
        Ok(_) => check_design(&design, data),
        Err(e) => check_error(&e),
    }
    design_json(design.to_json().as_bytes());
}

fn apply(d: &mut Design, edit: &Edit) {
    match *edit {
        Edit::Extreme {
            field,
            value,
            negate,
        } => {
            let v = EXTREMES[usize::from(value) % EXTREMES.len()];
            set_field(d, field, if negate { -v } else { v });
        }
        Edit::Any { field, value } => set_field(d, field, value),
        Edit::Orientation => d.task.orientation = !d.task.orientation,
        Edit::AddLink { link } => {
            if let Some(l) = d
                .links
                .get(usize::from(link) % d.links.len().max(1))
                .cloned()
            {
                d.links.push(l);
                if let Some(ws) = &mut d.workspace {
                    if !ws.joint_ranges.is_empty() {
                        ws.joint_ranges.push([-1.0, 1.0]);
                    }
                }
            }
        }
        Edit::RemoveLink { link } => {
            if !d.links.is_empty() {
                let i = usize::from(link) % d.links.len();
                d.links.remove(i);
                if let Some(ws) = &mut d.workspace {
                    if i < ws.joint_ranges.len() {
                        ws.joint_ranges.remove(i);
                    }
                }
            }
        }
    }
}

/// Sets the numeric field `index` (modulo their number) of `d` to `v`.
fn set_field(d: &mut Design, index: u8, v: f64) {
    let mut fields: Vec<&mut f64> = vec![&mut d.gravity, &mut d.task.angular_weight];
    for l in &mut d.links {
        fields.push(&mut l.length);
        fields.push(&mut l.mass);
        let [rx, ry] = &mut l.com;
        fields.push(rx);
        fields.push(ry);
        fields.push(&mut l.inertia);
        fields.push(&mut l.actuator.peak_torque);
        fields.push(&mut l.actuator.torque_at_max_speed);
        fields.push(&mut l.actuator.max_speed);
    }
    if let Some(ws) = &mut d.workspace {
        fields.push(&mut ws.edge_margin);
        fields.push(&mut ws.singularity_margin);
        for r in &mut ws.joint_ranges {
            let [lo, hi] = r;
            fields.push(lo);
            fields.push(hi);
        }
    }
    if let Some(c) = &mut d.cost {
        fields.push(&mut c.alpha_zero);
        fields.push(&mut c.alpha_max_speed);
        fields.push(&mut c.weight_max_speed);
    }
    let k = usize::from(index) % fields.len();
    *fields[k] = v;
}

/// Target `constraints_json`: the bytes as a constraints file for a preset, and, when
/// accepted, a short optimization whose result must meet them.
pub fn constraints_json(data: &[u8]) {
    let Some((&which, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let name = PRESET_NAMES[usize::from(which) % 2];
    let Some(start) = preset(name) else {
        return;
    };
    let constraints = match Constraints::from_json(text, &start) {
        Ok(c) => c,
        Err(e) => return check_error(&e),
    };
    let options = OptimizeOptions {
        resolution: 4,
        coarse_resolution: 4,
        report_resolution: 4,
        restarts: 0,
        max_iterations: 4,
        ..OptimizeOptions::default()
    };
    let mut run = match Optimizer::new(&start, &constraints, &options) {
        Ok(run) => run,
        Err(e) => return check_error(&e),
    };
    for _ in 0..=options.max_iterations {
        match run.step() {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return check_error(&e),
        }
    }
    match run.finish() {
        Ok(report) => {
            assert!(
                report.constraint_violation <= FEASIBLE,
                "a result breaking its constraints by {}",
                report.constraint_violation
            );
            assert!(constraints.violation(&report.design) <= FEASIBLE);
            if let Err(e) = Arm::try_new(&report.design) {
                panic!("the optimizer returned an invalid design: {e}");
            }
        }
        Err(e) => check_error(&e),
    }
}

/// Target `urdf`: the bytes as a URDF, imported with the default tip, then, when
/// accepted, everything behind the chain.
pub fn urdf(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match import(text, None, ToolTask::position()) {
        Ok(got) => {
            assert!(!got.tip.is_empty());
            check_chain_design(&got.design, data);
        }
        Err(e) => check_error(&e),
    }
}

/// Target `chain_json`: the bytes as a design file of either form.
pub fn chain_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match AnyDesign::from_json(text) {
        Ok(AnyDesign::Chain(d)) => check_chain_design(&d, data),
        Ok(AnyDesign::Planar(d)) => check_design(&d, data),
        Err(e) => check_error(&e),
    }
}

/// The model behind a parsed `design`, which must pass validation and read back from its
/// own JSON unchanged: for planar designs and chains alike.
fn validated<D: PartialEq + std::fmt::Debug, M>(
    design: &D,
    validate: impl Fn(&D) -> Result<M, DesignError>,
    to_json: impl Fn(&D) -> String,
    from_json: impl Fn(&str) -> Result<D, DesignError>,
) -> M {
    let model = match validate(design) {
        Ok(m) => m,
        Err(e) => panic!("accepted by the parser, refused by validation: {e}"),
    };
    match from_json(&to_json(design)) {
        Ok(back) => assert_eq!(&back, design, "the design does not round-trip"),
        Err(e) => panic!("a valid design does not read back: {e}"),
    }
    model
}

/// The middle of each joint's range in the workspace box.
fn mid_range(workspace: &opspace::model::Workspace) -> Vec<f64> {
    workspace
        .joint_ranges()
        .iter()
        .map(|r| 0.5 * (r.min + r.max))
        .collect()
}

/// Everything behind a valid chain: it round-trips through JSON; at a handful of
/// configurations (home, mid-range, two steered by the input) the analysis of the position
/// and pose tasks answers with finite figures or refuses a singular A(q) by name; a small
/// summary and map are finite.
fn check_chain_design(design: &JointsDesign, salt: &[u8]) {
    let chain = validated(design, SerialChain::try_new, JointsDesign::to_json, |t| {
        JointsDesign::from_json(t)
    });
    let n = chain.dof();
    let byte = |k: usize| f64::from(salt.get(k % salt.len().max(1)).copied().unwrap_or(0)) / 255.0;
    let mut configurations = vec![chain.home().to_vec()];
    configurations.push(mid_range(chain.workspace()));
    for k in 0..2 {
        configurations.push(
            chain
                .workspace()
                .joint_ranges()
                .iter()
                .enumerate()
                .map(|(i, r)| r.min + byte(5 * k + 3 * i) * (r.max - r.min))
                .collect(),
        );
    }
    let qd: Vec<f64> = (0..n).map(|i| (byte(11 + i) - 0.5) * 4.0).collect();
    let mut pose = design.clone();
    pose.task = ToolTask::pose();
    let pose = SerialChain::try_new(&pose).ok();
    for q in &configurations {
        for c in std::iter::once(&chain).chain(pose.as_ref()) {
            match analyze_chain(c, q, &qd) {
                Ok(a) => {
                    let s = Sample::from(&a);
                    check_sample(&s);
                    assert!(finite(a.gravity_torque.as_slice()) && finite(a.jdot_qdot.as_slice()));
                    if a.e_zero.nrows() == 3 {
                        for f in a.polytope_zero_faces() {
                            assert!(f.iter().all(|p| finite(p)), "a face vertex not finite");
                        }
                    }
                }
                Err(e) => {
                    check_error(&e);
                    assert!(
                        matches!(e, DesignError::Unsupported { .. }),
                        "a chain's evaluation refused for another reason than a singular A(q): {e}"
                    );
                }
            }
        }
    }
    match chain_summary(&chain, 16, 1) {
        Ok(s) => {
            assert!(s.mean_iso_accel_zero.is_finite() && s.mean_iso_accel_max_speed.is_finite());
            assert!(s.standard_error.iter().all(|v| v.is_finite()));
        }
        Err(e) => check_error(&e),
    }
    if n >= 2 {
        match chain_map(&chain, [0, 1], None, [3, 2]) {
            Ok(m) => {
                for s in m.samples.iter().flatten() {
                    check_sample(s);
                }
            }
            Err(e) => check_error(&e),
        }
    }
}

/// An error a user sees: one line naming a field, and never an overflow (the design
/// limits are meant to make that unreachable).
fn check_error(e: &DesignError) {
    let msg = e.to_string();
    assert!(
        !msg.contains('\n') && !msg.contains('\r'),
        "a message of many lines: {msg:?}"
    );
    assert!(!e.field().is_empty(), "an error naming no field: {msg}");
    assert!(
        !matches!(e, DesignError::Overflow { .. }),
        "a validated design overflowed: {msg}"
    );
}

/// Everything behind a valid design: it round-trips through JSON; at a handful of
/// configurations both evaluation paths answer (finite figures) or refuse alike; the
/// summaries and maps are finite.
fn check_design(design: &Design, salt: &[u8]) {
    let arm = validated(design, Arm::try_new, Design::to_json, |t| {
        Design::from_json(t)
    });
    let n = arm.dof();
    let mut configurations = vec![vec![0.0; n]];
    configurations.push(mid_range(arm.workspace()));
    // Two more from the input's bytes, so that the fuzzer steers them.
    for k in 0..2 {
        configurations.push(
            (0..n)
                .map(|i| {
                    let b = salt.get((7 * k + 3 * i) % salt.len().max(1)).copied();
                    (f64::from(b.unwrap_or(0)) / 255.0 - 0.5) * 7.0
                })
                .collect(),
        );
    }
    for q in &configurations {
        check_configuration(&arm, q);
    }
    let axes = [0, usize::from(n > 1)];
    let joint = MapRequest {
        axes,
        ..MapRequest::joint(5, 4)
    };
    check_map(&arm, &joint);
    check_summary(summary(&arm, Space::Joint, [5, 4]));
    if arm.is_two_link() {
        check_map(&arm, &MapRequest::cartesian(6, 6, Elbow::Negative));
        check_summary(summary(&arm, Space::Cartesian, [6, 6]));
    }
}

fn check_configuration(arm: &Arm, q: &[f64]) {
    let general = analyze(arm, q, &[]);
    match &general {
        Ok(a) => check_analysis(a),
        Err(e) => {
            check_error(e);
            assert!(
                matches!(e, DesignError::Unsupported { .. }),
                "an evaluation refused for another reason than a singular A(q): {e}"
            );
        }
    }
    if !arm.is_two_link() {
        return;
    }
    let closed = opspace::workspace::sample(arm, q);
    match (&general, &closed) {
        (Ok(a), Ok(s)) => {
            check_sample(s);
            let g = Sample::from(a);
            // At the conditioning limit A⁻¹ keeps 6 digits, relative to ‖E0‖.
            let close = |x: f64, y: f64| {
                (x.is_infinite() && y.is_infinite())
                    || (x - y).abs() <= 1e-6 * (x.abs().max(y.abs()) + s.norm_e_zero)
            };
            assert!(
                close(g.iso_accel_zero, s.iso_accel_zero)
                    && close(g.iso_accel_max_speed, s.iso_accel_max_speed)
                    && close(g.norm_e_zero, s.norm_e_zero),
                "eval and map disagree at {q:?}: {g:?} vs {s:?}"
            );
        }
        (Err(a), Err(b)) => assert_eq!(a, b, "eval and map refuse differently"),
        _ => panic!("eval and map disagree at {q:?}: {general:?} vs {closed:?}"),
    }
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn check_analysis(a: &Analysis<opspace::dynamics::chain::Kinematics>) {
    for r in [a.iso_accel_zero.radius, a.iso_accel_max_speed.radius] {
        assert!(r.is_finite() && r >= 0.0, "radius {r}");
    }
    assert!(finite(a.model.e.as_slice()) && finite(a.e_zero.as_slice()));
    assert!(finite(a.gravity_torque.as_slice()) && finite(a.jdot_qdot.as_slice()));
    assert!(a.transmission_zero.norm.is_finite() && !a.transmission_zero.condition.is_nan());
    assert!(a.local_cost.is_finite() && (0.0..=1.0).contains(&a.weight));
    if let Some(l) = &a.model.lambda {
        assert!(finite(l.as_slice()), "Λ {l}");
    }
    for p in a
        .polytope_zero()
        .iter()
        .chain(&a.polytope_max_speed())
        .chain(&a.polytope_gravity_biased())
    {
        assert!(finite(p), "vertex {p:?}");
    }
    check_sample(&Sample::from(a));
}

fn check_sample(s: &Sample) {
    for v in [
        s.iso_accel_zero,
        s.iso_accel_max_speed,
        s.norm_e_zero,
        s.norm_e_max_speed,
        s.local_cost,
        s.weight,
    ] {
        assert!(v.is_finite() && v >= 0.0, "{s:?}");
    }
    assert!(
        !s.cond_e_zero.is_nan() && !s.cond_e_max_speed.is_nan(),
        "{s:?}"
    );
}

fn check_map(arm: &Arm, req: &MapRequest) {
    match map(arm, req) {
        Ok(m) => m.samples.iter().flatten().for_each(check_sample),
        Err(e) => check_error(&e),
    }
}

fn check_summary(s: Result<opspace::Summary, DesignError>) {
    match s {
        Ok(s) => {
            assert!(
                s.mean_iso_accel_zero.is_finite() && s.mean_iso_accel_max_speed.is_finite(),
                "{s:?}"
            );
            assert!(s.global_cost.is_none_or(f64::is_finite), "{s:?}");
        }
        Err(e) => check_error(&e),
    }
}
