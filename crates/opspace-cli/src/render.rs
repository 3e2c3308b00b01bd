//! JSON renderings of numbers, vectors and matrices: non-finite values become `null`
//! (JSON has no NaN or infinity), matrices become arrays of rows.

use serde_json::Value;

/// A number, or `null` when it is not finite (an infinite κ at a singularity).
pub fn number(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number)
}

/// A vector as a JSON array.
pub fn vector<'a>(v: impl Iterator<Item = &'a f64>) -> Value {
    Value::Array(v.map(|x| number(*x)).collect())
}

/// A matrix as an array of rows.
pub fn matrix(m: &opspace::nalgebra::DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|r| Value::Array((0..m.ncols()).map(|c| number(m[(r, c)])).collect()))
            .collect(),
    )
}

/// An ellipsoid as `{ "semi_axes": [...], "axes": [[...], ...] }`, `null` for none.
fn ellipsoid(e: Option<opspace::analysis::measures::Ellipsoid>) -> Value {
    e.map_or(Value::Null, |e| {
        serde_json::json!({
            "semi_axes": vector(e.semi_axes.iter()),
            "axes": e.axes.iter().map(|a| vector(a.iter())).collect::<Vec<_>>(),
        })
    })
}

/// `eval`'s keys for every arm, planar and spatial: the analysis at `a.q`, the ellipsoid
/// measures and the force polytope, under `design`'s name and `payload`. The caller adds
/// what differs (the tool's place as a 2- or 3-vector, a chain's joint names and faces).
pub fn analysis_keys(
    a: &opspace::analysis::Analysis<opspace::dynamics::chain::Kinematics>,
    design: &str,
    payload: &Value,
) -> Value {
    let gamma_v = a.gamma_max_speed.as_ref();
    let tv = a.transmission_max_speed;
    let rows = |m: &[Vec<f64>]| m.iter().map(|p| vector(p.iter())).collect::<Vec<_>>();
    let mut out = serde_json::json!({
        "design": design,
        "payload": payload,
        "q": a.q,
        "qd": a.qd,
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
        "polytope_zero": rows(&a.polytope_zero()),
        "polytope_max_speed": rows(&a.polytope_max_speed()),
        "polytope_gravity_biased": rows(&a.polytope_gravity_biased()),
    });
    add_measures(
        &mut out,
        &a.measures(),
        [a.iso_accel_zero.radius, a.iso_accel_max_speed.radius],
    );
    out
}

/// Adds the ellipsoid measures, σ_min beside r (`radii`: r0, rv), and the force polytope to
/// `out` (an object).
fn add_measures(
    out: &mut Value,
    measures: &opspace::analysis::measures::Measures,
    radii: [f64; 2],
) {
    let ratio = |r: f64, s: Option<f64>| s.filter(|s| *s > 0.0).map(|s| number(r / s));
    let (s0, sv) = (measures.sigma_min_zero(), measures.sigma_min_max_speed());
    let force = &measures.force;
    let extra = serde_json::json!({
        "manipulability_ellipsoid_zero": ellipsoid(measures.manipulability_zero.clone()),
        "manipulability_ellipsoid_max_speed": ellipsoid(measures.manipulability_max_speed.clone()),
        // Shape only: the ellipsoid xᵀ Λ x = 1 (semi-axes 1/√λ_i).
        "inertia_ellipsoid": ellipsoid(measures.inertia.clone()),
        "sigma_min_zero": s0.map(number),
        "sigma_min_max_speed": sv.map(number),
        // r / σ_min lies in [1, √n]: how far the ellipsoid misjudges the polytope's radius.
        "iso_accel_zero_over_sigma_min": ratio(radii[0], s0),
        "iso_accel_max_speed_over_sigma_min": ratio(radii[1], sv),
        "force_polytope": force.vertices.iter().map(|v| vector(v.iter())).collect::<Vec<_>>(),
        "iso_force": number(force.iso_force),
        "iso_force_direction": vector(force.direction.iter()),
    });
    if let (Value::Object(o), Value::Object(e)) = (out, extra) {
        o.extend(e);
    }
}

/// `eval --format text`: the figures a designer reads, with their units, from `eval`'s
/// JSON (so that both forms say the same, for every arm). A figure `eval` leaves null (at
/// a singular configuration) reads "undefined (singular)".
#[must_use]
pub fn text_report(v: &Value) -> String {
    let num = |key: &str, digits: usize| match v[key].as_f64() {
        Some(x) => format!("{x:.digits$}"),
        None => "undefined (singular)".to_owned(),
    };
    let list = |key: &str, digits: usize| {
        v[key].as_array().map_or_else(String::new, |a| {
            a.iter()
                .map(|x| {
                    x.as_f64()
                        .map_or_else(|| "-".to_owned(), |x| format!("{x:.digits$}"))
                })
                .collect::<Vec<_>>()
                .join(", ")
        })
    };
    let joints = |key: &str| match v[key].as_array() {
        None => "all (singular)".to_owned(),
        Some(a) if a.is_empty() => "none".to_owned(),
        Some(a) => a
            .iter()
            .filter_map(Value::as_u64)
            .map(|i| (i + 1).to_string())
            .collect::<Vec<_>>()
            .join(", "),
    };
    let rows = [
        (
            "design",
            v["design"].as_str().unwrap_or_default().to_owned(),
        ),
        ("q (rad)", list("q", 4)),
        ("tool point (m)", list("tool_in_base", 4)),
        ("r0, zero velocity (m/s²)", num("iso_accel_zero", 3)),
        (
            "rv, maximum velocities (m/s²)",
            num("iso_accel_max_speed", 3),
        ),
        ("isotropic force (N)", num("iso_force", 2)),
        ("σ_min(E0) (m/s²)", num("sigma_min_zero", 3)),
        ("‖E0‖ (m/s²)", num("norm_e_zero", 3)),
        ("κ(E0)", num("cond_e_zero", 2)),
        ("local cost C (s²/m)", num("local_cost", 5)),
        ("available torque γ0 (N·m)", list("gamma_zero", 2)),
        ("saturated at zero velocity", joints("saturated_zero")),
        (
            "saturated at maximum velocities",
            joints("saturated_max_speed"),
        ),
        (
            "singular",
            if v["singular"].as_bool().unwrap_or(false) {
                "yes"
            } else {
                "no"
            }
            .to_owned(),
        ),
    ];
    let width = rows
        .iter()
        .map(|(k, _)| k.chars().count())
        .max()
        .unwrap_or(0);
    rows.iter()
        .map(|(k, val)| format!("{k:<width$}  {val}"))
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// The figures of a design before and after a study.
pub struct Outcome {
    /// ā0 before and after (m/s²).
    pub mean_iso_accel_zero: [f64; 2],
    /// āv before and after (m/s²).
    pub mean_iso_accel_max_speed: [f64; 2],
    /// The global cost before and after (s²/m), where defined.
    pub global_cost: [Option<f64>; 2],
    /// Σ Γ̄0 before and after (N·m).
    pub sum_peak_torque: [f64; 2],
    /// Whether the search converged.
    pub converged: bool,
}

/// An optimizer's report in a designer's words: what changed, by how much, at what torque,
/// and whether the search finished.
#[must_use]
pub fn in_words(o: &Outcome, out: &str) -> String {
    let change = |[a, b]: [f64; 2], unit: &str| {
        let pct = if a.abs() > 0.0 {
            format!(" ({:+.0} %)", 100.0 * (b - a) / a)
        } else {
            String::new()
        };
        format!("{a:.1} → {b:.1} {unit}{pct}")
    };
    let cost = match o.global_cost {
        [Some(a), Some(b)] => format!(", global cost {a:.3} → {b:.3} s²/m"),
        _ => String::new(),
    };
    format!(
        "ā0 {}, āv {}{cost}, Σ Γ̄0 {:.0} → {:.0} N·m; {}; the design is in {out}",
        change(o.mean_iso_accel_zero, "m/s²"),
        change(o.mean_iso_accel_max_speed, "m/s²"),
        o.sum_peak_torque[0],
        o.sum_peak_torque[1],
        if o.converged {
            "the search converged"
        } else {
            "the search stopped at its iteration limit (--max-iterations), not converged"
        }
    )
}
