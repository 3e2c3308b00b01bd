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

/// Adds the ellipsoid measures, σ_min beside r (`radii`: r0, rv), and the force polytope to
/// `out` (an object), for `eval` of planar and spatial arms alike.
pub fn add_measures(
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
