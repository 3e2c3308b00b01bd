//! Invariants that hold for every design and configuration (proptest).
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use nalgebra::DMatrix;
use opspace::analysis::polytope::{inscribed_ball, support, zonotope_vertices_2d};
use opspace::{analyze, preset, Arm, Design, Sample};
use proptest::prelude::*;

fn design(l1: f64, l2: f64, m1: f64, m2: f64, t1: f64, t2: f64, gravity: f64) -> Design {
    let mut d = preset("khatib-burdick-1986-initial").unwrap();
    d.gravity = gravity;
    d.workspace = None;
    for (link, (l, m, t)) in d.links.iter_mut().zip([(l1, m1, t1), (l2, m2, t2)]) {
        link.length = l;
        link.mass = m;
        link.com[0] = 0.5 * l;
        link.inertia = m * l * l / 12.0;
        link.actuator.peak_torque = t;
        link.actuator.torque_at_max_speed = 0.7 * t;
    }
    d
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The inscribed ball lies inside the polytope (every vertex direction reaches at
    /// least r) and touches it: h(u*) = r along the reported direction.
    #[test]
    fn inscribed_ball_lies_inside_and_touches(entries in prop::collection::vec(-50.0f64..50.0, 6)) {
        let m = DMatrix::from_row_slice(2, 3, &entries);
        let ball = inscribed_ball(&m);
        for k in 0..72 {
            let a = k as f64 * std::f64::consts::TAU / 72.0;
            prop_assert!(support(&m, &[a.cos(), a.sin()]) >= ball.radius - 1e-9);
        }
        if ball.radius > 0.0 {
            prop_assert!((support(&m, &ball.direction) - ball.radius).abs() < 1e-9);
        }
        // Each edge of the ordered polygon is at least r from the origin.
        let v = zonotope_vertices_2d(&m, [0.0, 0.0]);
        if v.len() > 2 {
            for i in 0..v.len() {
                let (p, q) = (v[i], v[(i + 1) % v.len()]);
                let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                let dist = (p[0] * dy - p[1] * dx).abs() / dx.hypot(dy);
                prop_assert!(dist >= ball.radius - 1e-9 * (1.0 + ball.radius));
                // Counter-clockwise: the origin is on the left of every edge.
                prop_assert!(p[0] * dy - p[1] * dx >= -1e-9);
            }
        }
    }

    /// For n = m the support-function radius equals min_i 1/‖row_i(E⁻¹)‖.
    #[test]
    fn square_radius_equals_inverse_row_norm_form(entries in prop::collection::vec(-50.0f64..50.0, 4)) {
        let m = DMatrix::from_row_slice(2, 2, &entries);
        prop_assume!(m.determinant().abs() > 1e-3);
        let inv = m.clone().try_inverse().unwrap();
        let want = (0..2).map(|i| 1.0 / inv.row(i).norm()).fold(f64::INFINITY, f64::min);
        prop_assert!((inscribed_ball(&m).radius - want).abs() < 1e-9 * want.max(1.0));
    }

    /// With gravity 0, scaling every torque limit by s scales r0 by s (rv is not linear:
    /// the velocity terms do not scale).
    #[test]
    fn torque_scaling_scales_r0(l1 in 0.2f64..1.0, l2 in 0.2f64..1.0, q1 in -3.0f64..3.0, q2 in 0.1f64..3.0, s in 0.1f64..10.0) {
        let d = design(l1, l2, 5.0, 3.0, 200.0, 80.0, 0.0);
        let mut scaled = d.clone();
        for l in &mut scaled.links {
            l.actuator.peak_torque *= s;
            l.actuator.torque_at_max_speed *= s;
        }
        let r = analyze(&Arm::try_new(&d).unwrap(), &[q1, q2], &[]).unwrap().iso_accel_zero.radius;
        let rs = analyze(&Arm::try_new(&scaled).unwrap(), &[q1, q2], &[]).unwrap().iso_accel_zero.radius;
        prop_assert!((rs - s * r).abs() <= 1e-9 * rs.max(1.0));
    }

    /// Radius 0 at the stretched-out singularity q2 = 0, whatever the design.
    #[test]
    fn singular_configuration_has_zero_radius(l1 in 0.2f64..1.0, l2 in 0.2f64..1.0, m1 in 1.0f64..20.0, q1 in -3.0f64..3.0) {
        let d = design(l1, l2, m1, 3.0, 500.0, 200.0, 9.81);
        let a = analyze(&Arm::try_new(&d).unwrap(), &[q1, 0.0], &[]).unwrap();
        prop_assert_eq!(a.iso_accel_zero.radius, 0.0);
        prop_assert_eq!(a.iso_accel_max_speed.radius, 0.0);
    }

    /// Available torque never exceeds the limits, rv ≤ r0 needs γv ≤ γ0, and an arm
    /// whose actuators cannot hold it names the saturated joint.
    #[test]
    fn available_torques_are_bounded(q1 in -3.0f64..3.0, q2 in 0.05f64..3.1, t1 in 1.0f64..600.0) {
        let d = design(0.5, 0.5, 12.5, 9.5, t1, 200.0, 9.81);
        let a = analyze(&Arm::try_new(&d).unwrap(), &[q1, q2], &[]).unwrap();
        prop_assert!(a.gamma_zero.gamma[0] <= t1 + 1e-12);
        for (i, g) in a.gamma_zero.gamma.iter().enumerate() {
            prop_assert!(*g >= 0.0);
            prop_assert_eq!(*g == 0.0, a.gamma_zero.saturated.contains(&i));
        }
        if a.gravity_torque[0].abs() >= t1 {
            prop_assert!(a.gamma_zero.saturated.contains(&0));
            prop_assert_eq!(a.iso_accel_zero.radius, 0.0);
        }
    }
}

fn any_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -5.0f64..5.0,
        2 => 0.0f64..1000.0,
        1 => Just(0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(-1e300),
        1 => Just(1e-300),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// No panic on user data: any numbers in any field either fail validation with an
    /// error naming a field, or give an arm whose analysis and map cell are finite.
    #[test]
    fn any_design_is_rejected_cleanly_or_analysed_finitely(
        values in prop::collection::vec(any_number(), 18),
        q in prop::collection::vec(-7.0f64..7.0, 2),
    ) {
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        d.gravity = values[0];
        for (k, link) in d.links.iter_mut().enumerate() {
            let v = &values[1 + 8 * k..9 + 8 * k];
            link.length = v[0];
            link.mass = v[1];
            link.com = [v[2], v[3]];
            link.inertia = v[4];
            link.actuator.peak_torque = v[5];
            link.actuator.torque_at_max_speed = v[6];
            link.actuator.max_speed = v[7];
        }
        d.task.angular_weight = values[17];
        match Arm::try_new(&d) {
            Err(e) => prop_assert!(!e.field().is_empty()),
            Ok(arm) => {
                if let Ok(a) = analyze(&arm, &q, &[]) {
                    prop_assert!(a.iso_accel_zero.radius.is_finite() && a.iso_accel_zero.radius >= 0.0);
                    prop_assert!(a.iso_accel_max_speed.radius.is_finite() && a.iso_accel_max_speed.radius >= 0.0);
                    prop_assert!(!a.local_cost.is_nan());
                }
                let s = opspace::workspace::sample(&arm, &q);
                if let Ok(s) = s {
                    prop_assert!(s.iso_accel_zero.is_finite() && !s.local_cost.is_nan());
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Designs of wildly different scales across the whole supported range (lengths from
    /// 0.1 mm to 1 km, masses from milligrams to 1000 tonnes, torques up to 1e7 N·m) are
    /// either refused at validation, naming the field, or give finite, non-negative
    /// figures everywhere; and the closed form (maps) and the general path (eval) agree on
    /// the same configuration, on the answer (to 1e-6) or on the refusal (a reliability finding).
    #[test]
    fn designs_across_the_limits_give_finite_figures_and_one_answer(
        length in prop::collection::vec(-4.0f64..3.0, 2),
        mass in prop::collection::vec(-6.0f64..6.0, 2),
        inertia in prop::collection::vec(-20.0f64..9.0, 2),
        com in prop::collection::vec(-0.5f64..1.5, 2),
        torque in prop::collection::vec(-6.0f64..7.0, 2),
        speed in prop::collection::vec(-6.0f64..4.0, 2),
        gravity in 0.0f64..1000.0,
        ratio in 0.0f64..1.0,
        q in prop::collection::vec(-7.0f64..7.0, 2),
    ) {
        let p = |e: f64| 10f64.powf(e);
        let mut d = preset("khatib-burdick-1986-initial").unwrap();
        d.workspace = None;
        d.gravity = gravity;
        for (k, link) in d.links.iter_mut().enumerate() {
            link.length = p(length[k]);
            link.mass = p(mass[k]);
            link.com = [(com[k] * link.length).min(1e3), 0.0];
            link.inertia = p(inertia[k]);
            link.actuator.peak_torque = p(torque[k]);
            link.actuator.torque_at_max_speed = ratio * link.actuator.peak_torque;
            link.actuator.max_speed = p(speed[k]);
        }
        let arm = match Arm::try_new(&d) {
            Ok(arm) => arm,
            Err(e) => {
                // Only the radius-of-gyration floor can refuse these numbers.
                prop_assert!(e.link_field().is_some_and(|(_, f)| f == "inertia"), "{e}");
                return Ok(());
            }
        };
        let general = analyze(&arm, &q, &[]);
        let closed = opspace::workspace::sample(&arm, &q);
        match (&general, &closed) {
            (Ok(a), Ok(s)) => {
                for r in [a.iso_accel_zero.radius, a.iso_accel_max_speed.radius] {
                    prop_assert!(r.is_finite() && r >= 0.0, "radius {r}");
                }
                prop_assert!(a.local_cost.is_finite());
                for v in [s.iso_accel_zero, s.iso_accel_max_speed, s.norm_e_zero, s.norm_e_max_speed] {
                    prop_assert!(v.is_finite() && v >= 0.0, "{s:?}");
                }
                prop_assert!(s.local_cost.is_finite() && !s.cond_e_zero.is_nan(), "{s:?}");
                let g = Sample::from(a);
                // At the conditioning limit A⁻¹ keeps about 6 digits, relative to ‖E0‖.
                let close = |x: f64, y: f64| {
                    (x.is_infinite() && y.is_infinite())
                        || (x - y).abs() <= 1e-6 * (x.abs().max(y.abs()) + s.norm_e_zero)
                };
                prop_assert!(close(g.iso_accel_zero, s.iso_accel_zero), "r0 {} vs {}", g.iso_accel_zero, s.iso_accel_zero);
                prop_assert!(close(g.norm_e_zero, s.norm_e_zero), "{g:?} vs {s:?}");
            }
            (Err(a), Err(b)) => prop_assert_eq!(a, b),
            _ => prop_assert!(false, "the paths disagree: general {general:?} vs closed form {closed:?}"),
        }
    }
}

/// A unit vector from raw entries (`None` when too short to normalise).
fn unit(v: &[f64]) -> Option<Vec<f64>> {
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    (n > 1e-3).then(|| v.iter().map(|x| x / n).collect())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    /// For m = 3 and 6 (n from m to 8): the ball lies in the zonotope (no sampled
    /// direction's support is below r), touches it where reported (h(u*) = r), and r scales
    /// with M, ignores the order of the generators and a rotation of the task space.
    #[test]
    fn inscribed_ball_for_m_3_and_6_lies_inside_touches_and_scales(
        six in proptest::bool::ANY,
        extra in 0usize..=2,
        entries in prop::collection::vec(-10.0f64..10.0, 48),
        directions in prop::collection::vec(-1.0f64..1.0, 6 * 40),
        scale in 0.01f64..100.0,
        angle in -3.0f64..3.0,
    ) {
        let m = if six { 6 } else { 3 };
        let n = m + extra;
        let gens = DMatrix::from_fn(m, n, |r, c| entries[(r * 8 + c) % 48]);
        let ball = inscribed_ball(&gens);
        let tol = 1e-9 * (1.0 + gens.abs().max() * n as f64);
        for d in directions.chunks(6) {
            if let Some(u) = unit(&d[..m]) {
                prop_assert!(support(&gens, &u) >= ball.radius - tol);
            }
        }
        prop_assert!((support(&gens, &ball.direction) - ball.radius).abs() <= tol);
        let scaled = inscribed_ball(&(&gens * scale)).radius;
        prop_assert!((scaled - scale * ball.radius).abs() <= 1e-9 * scale * (1.0 + ball.radius));
        let mut reversed = gens.clone();
        for c in 0..n {
            reversed.set_column(c, &gens.column(n - 1 - c));
        }
        prop_assert!((inscribed_ball(&reversed).radius - ball.radius).abs() <= tol);
        // A rotation of the first three task coordinates about their z axis.
        let mut rotation = DMatrix::<f64>::identity(m, m);
        let (s, c) = angle.sin_cos();
        rotation[(0, 0)] = c;
        rotation[(0, 1)] = -s;
        rotation[(1, 0)] = s;
        rotation[(1, 1)] = c;
        let turned = inscribed_ball(&(&rotation * &gens)).radius;
        prop_assert!((turned - ball.radius).abs() <= tol, "{turned} vs {}", ball.radius);
    }

    /// A singular task has radius 0 at every configuration: a planar 3R arm written as a
    /// chain, asked for x, y and z (it cannot move along z); with x and y only it has r > 0
    /// wherever it is not stretched.
    #[test]
    fn a_planar_chain_asked_for_z_has_zero_radius(q in prop::collection::vec(-3.0f64..3.0, 3)) {
        use opspace::model::chain::Coordinate;
        use opspace::model::planar_chain::chain_design_of;
        use opspace::analysis::chain::analyze_chain;
        use opspace::model::SerialChain;
        let arm = Arm::try_new(&preset("planar-3r-orientation").unwrap()).unwrap();
        let mut d = chain_design_of(&arm, "3R");
        d.task.coordinates = vec![Coordinate::X, Coordinate::Y, Coordinate::Z];
        let chain = SerialChain::try_new(&d).unwrap();
        let a = analyze_chain(&chain, &q, &[]).unwrap();
        prop_assert_eq!(a.iso_accel_zero.radius, 0.0);
        prop_assert!(a.model.lambda.is_none());
        d.task.coordinates = vec![Coordinate::X, Coordinate::Y];
        let planar = analyze_chain(&SerialChain::try_new(&d).unwrap(), &q, &[]).unwrap();
        prop_assume!(planar.model.kinematic_isotropy > 1e-3);
        prop_assert!(planar.iso_accel_zero.radius > 0.0);
    }
}
