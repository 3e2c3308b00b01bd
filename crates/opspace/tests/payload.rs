//! A payload at the tool point: what it does to the figures, against derivations that do
//! not go through the chain's merge of the payload into the last link.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use opspace::analysis::chain::analyze_chain;
use opspace::model::{chain_preset, InertiaSpec, PayloadSpec, SerialChain};

fn point_mass(mass: f64) -> PayloadSpec {
    PayloadSpec {
        mass,
        com: [0.0; 3],
        inertia: InertiaSpec::default(),
    }
}

const PANDA_Q: [f64; 7] = [0.3, -0.6, 0.2, -2.1, 0.4, 1.9, 0.7];

#[test]
fn a_point_mass_at_the_tool_adds_j_transpose_m_g_to_the_gravity_torque() {
    for (name, q) in [
        ("franka-panda", PANDA_Q.to_vec()),
        ("ur5", vec![0.3, -1.0, 1.3, -1.2, 1.5, 0.4]),
    ] {
        let bare = chain_preset(name).unwrap();
        let mut held = bare.clone();
        held.payload = Some(point_mass(3.0));
        let a = analyze_chain(&SerialChain::try_new(&bare).unwrap(), &q, &[]).unwrap();
        let b = analyze_chain(&SerialChain::try_new(&held).unwrap(), &q, &[]).unwrap();
        // J of the tool point (its linear rows), from the chain without the payload.
        let j = opspace::dynamics::chain::jacobian(&a.placement);
        for i in 0..q.len() {
            let want = a.gravity_torque[i] + j[(2, i)] * 9.81 * 3.0;
            assert!(
                (b.gravity_torque[i] - want).abs() <= 1e-9 * want.abs().max(1.0),
                "{name} joint {}: {} vs {want}",
                i + 1,
                b.gravity_torque[i]
            );
        }
    }
}

#[test]
fn r0_falls_as_the_payload_grows_and_zero_changes_nothing() {
    let bare = chain_preset("franka-panda").unwrap();
    let r0 = |mass: Option<f64>| {
        let mut d = bare.clone();
        d.payload = mass.map(point_mass);
        let chain = SerialChain::try_new(&d).unwrap();
        opspace::analysis::kernel::chain_figures(&chain, &PANDA_Q)
            .unwrap()
            .iso_accel_zero
    };
    // No payload and a zero one: the same bits.
    assert_eq!(r0(None).to_bits(), r0(Some(0.0)).to_bits());
    let mut last = r0(None);
    for mass in [0.5, 1.0, 2.0, 3.0] {
        let now = r0(Some(mass));
        assert!(now < last, "{mass} kg: r0 {now} is not below {last}");
        last = now;
    }
    // The planar arm too, through its two-link fast path.
    let mut last = f64::INFINITY;
    for mass in [0.0, 1.0, 5.0, 10.0] {
        let mut d = opspace::preset("khatib-burdick-1986-initial").unwrap();
        d.payload = Some(point_mass(mass));
        let arm = opspace::Arm::try_new(&d).unwrap();
        let now = opspace::workspace::sample(&arm, &[0.3, 1.2])
            .unwrap()
            .iso_accel_zero;
        assert!(
            now < last,
            "planar, {mass} kg: r0 {now} is not below {last}"
        );
        last = now;
    }
}

#[test]
fn a_bad_payload_is_refused_naming_its_field() {
    let mut d = chain_preset("ur5").unwrap();
    d.payload = Some(point_mass(-1.0));
    let e = SerialChain::try_new(&d).unwrap_err();
    assert_eq!(e.field(), "payload.mass", "{e}");
    d.payload = Some(PayloadSpec {
        mass: 1.0,
        com: [0.0; 3],
        inertia: InertiaSpec::principal(1.0, 0.1, 0.1),
    });
    let e = SerialChain::try_new(&d).unwrap_err();
    assert_eq!(e.field(), "payload.inertia", "{e}");
    let mut p = opspace::preset("khatib-burdick-1986-initial").unwrap();
    p.payload = Some(PayloadSpec {
        com: [f64::NAN, 0.0, 0.0],
        ..point_mass(1.0)
    });
    let e = opspace::Arm::try_new(&p).unwrap_err();
    assert_eq!(e.field(), "payload.com[0]", "{e}");
}

#[test]
fn a_design_with_a_payload_reads_back_as_written() {
    let mut d = chain_preset("franka-panda").unwrap();
    d.payload = Some(PayloadSpec {
        mass: 2.5,
        com: [0.0, 0.01, 0.05],
        inertia: InertiaSpec::principal(0.004, 0.004, 0.002),
    });
    let back = opspace::model::JointsDesign::from_json(&d.to_json()).unwrap();
    assert_eq!(back, d);
    let mut p = opspace::preset("khatib-burdick-1986-initial").unwrap();
    p.payload = Some(point_mass(4.0));
    let back = opspace::Design::from_json(&p.to_json()).unwrap();
    assert_eq!(back, p);
    // A planar payload needs only its mass.
    let text = p
        .to_json()
        .replace("\"payload\"", "\"payload\": {\"mass\": 4.0}, \"ignored\"");
    assert!(
        opspace::Design::from_json(&text).is_err(),
        "unknown fields stay errors"
    );
    let mut v: serde_json::Value = serde_json::from_str(&p.to_json()).unwrap();
    v["payload"] = serde_json::json!({ "mass": 4.0 });
    assert_eq!(
        opspace::Design::from_json(&v.to_string()).unwrap().payload,
        Some(point_mass(4.0))
    );
}
