//! The values of `docs/paper.md` (Fig. 5 design at q = (0.3, 1.2) rad),
//! which were cross-checked there against independent dynamics and capacity libraries.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use nalgebra::DMatrix;
use opspace::{analyze, preset, Arm};
use serde_json::Value;

const FIXTURE: &str = include_str!("fixtures/reference-fig5.json");

/// Asserts |got − want| ≤ tol·max(1, |want|) and prints both and the difference.
macro_rules! assert_close {
    ($got:expr, $want:expr, $tol:expr, $what:expr) => {{
        let (g, w): (f64, f64) = ($got, $want);
        let d = (g - w).abs();
        assert!(
            d <= $tol * w.abs().max(1.0),
            "{}: got {g}, want {w}, diff {d:e}",
            $what
        );
    }};
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn check_matrix(got: &DMatrix<f64>, want: &Value, tol: f64, what: &str) {
    let want = matrix(want);
    assert_eq!(got.nrows(), want.len(), "{what} rows");
    for (r, row) in want.iter().enumerate() {
        assert_eq!(got.ncols(), row.len(), "{what} cols");
        for (c, w) in row.iter().enumerate() {
            assert_close!(got[(r, c)], *w, tol, format!("{what}[{r},{c}]"));
        }
    }
}

fn check_vertices(got: &[Vec<f64>], want: &Value, tol: f64, what: &str) {
    let want = matrix(want);
    assert_eq!(got.len(), want.len(), "{what}: vertex count");
    for w in &want {
        assert!(
            got.iter()
                .any(|p| (p[0] - w[0]).abs() < tol && (p[1] - w[1]).abs() < tol),
            "{what}: {w:?} not among {got:?}"
        );
    }
}

#[test]
fn fig5_reference_values() {
    let r: Value = serde_json::from_str(FIXTURE).unwrap();
    let arm = Arm::try_new(&preset("khatib-burdick-1986-initial").unwrap()).unwrap();
    let q = vector(&r["q"]);
    let a = analyze(&arm, &q, &[]).unwrap();
    // The fixture prints 13 to 16 significant digits: relative 1e-12 unless stated.
    check_matrix(&a.model.mass_matrix, &r["mass_matrix"], 1e-13, "A");
    check_matrix(&a.model.jacobian, &r["jacobian"], 1e-13, "J");
    for (i, w) in vector(&r["gravity_torque"]).iter().enumerate() {
        assert_close!(a.gravity_torque[i], *w, 1e-13, format!("g[{i}]"));
    }
    check_matrix(a.model.lambda.as_ref().unwrap(), &r["lambda"], 1e-12, "Λ");
    for (i, w) in vector(&r["gamma_zero"]).iter().enumerate() {
        assert_close!(a.gamma_zero.gamma[i], *w, 1e-13, format!("γ0[{i}]"));
    }
    check_matrix(&a.e_zero, &r["e_zero"], 1e-12, "E0");
    // Vertices are printed to 6 decimals.
    check_vertices(&a.polytope_zero(), &r["polytope_zero"], 2e-6, "D_a0");
    let biased = a.polytope_gravity_biased();
    check_vertices(
        &biased,
        &r["polytope_gravity_biased"],
        2e-6,
        "gravity-biased",
    );
    assert_close!(
        a.iso_accel_zero.radius,
        r["iso_accel_zero"].as_f64().unwrap(),
        1e-12,
        "r0"
    );
    assert_close!(
        a.transmission_zero.norm,
        r["norm_e_zero"].as_f64().unwrap(),
        1e-12,
        "‖E0‖"
    );
    assert_close!(
        a.transmission_zero.condition,
        r["cond_e_zero"].as_f64().unwrap(),
        1e-12,
        "κ(E0)"
    );

    let cc = a.coriolis_centrifugal.as_ref().unwrap();
    // B̃ and C̃ come from an implementation whose last digits differ at ~1e-9.
    check_matrix(&cc.coriolis, &r["b_tilde_coriolis"], 1e-9, "B̃");
    check_matrix(&cc.centrifugal, &r["c_tilde_centrifugal"], 1e-9, "C̃");
    let gv = a.gamma_max_speed.as_ref().unwrap();
    for (i, w) in vector(&r["gamma_max_speed"]).iter().enumerate() {
        assert_close!(gv.gamma[i], *w, 1e-10, format!("γv[{i}]"));
    }
    check_matrix(
        a.e_max_speed.as_ref().unwrap(),
        &r["e_max_speed"],
        1e-10,
        "Ev",
    );
    let tv = a.transmission_max_speed.unwrap();
    assert_close!(
        a.iso_accel_max_speed.radius,
        r["iso_accel_max_speed"].as_f64().unwrap(),
        1e-10,
        "rv"
    );
    assert_close!(
        tv.norm,
        r["norm_e_max_speed"].as_f64().unwrap(),
        1e-10,
        "‖Ev‖"
    );
    assert_close!(
        tv.condition,
        r["cond_e_max_speed"].as_f64().unwrap(),
        1e-10,
        "κ(Ev)"
    );
}

#[test]
fn gravity_biased_polytope_is_counter_clockwise_in_print_order() {
    let r: Value = serde_json::from_str(FIXTURE).unwrap();
    let arm = Arm::try_new(&preset("khatib-burdick-1986-initial").unwrap()).unwrap();
    let a = analyze(&arm, &[0.3, 1.2], &[]).unwrap();
    let got = a.polytope_gravity_biased();
    let want = matrix(&r["polytope_gravity_biased"]);
    // Same cyclic order: find the start, then walk.
    let start = got
        .iter()
        .position(|p| (p[0] - want[0][0]).abs() < 2e-6 && (p[1] - want[0][1]).abs() < 2e-6)
        .unwrap();
    for (k, w) in want.iter().enumerate() {
        let p = &got[(start + k) % got.len()];
        assert!(
            (p[0] - w[0]).abs() < 2e-6 && (p[1] - w[1]).abs() < 2e-6,
            "vertex {k}"
        );
    }
}
