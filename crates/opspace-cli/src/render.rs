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
