//! Every view parses as XML and holds the drawn geometry in the core's units: the tests
//! read it back and compare it with the core's own numbers (and the ellipses with an SVD
//! of their own).
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use opspace::analysis::chain::analyze_chain;
use opspace::analysis::chain::drawn_polytopes;
use opspace::model::{chain_preset, SerialChain};
use opspace::{analyze, preset, Arm, Figure, MapRequest};
use opspace_figures::{ArmOptions, Grid, ViewDirection};

fn by_id<'a>(doc: &'a roxmltree::Document<'a>, id: &str) -> roxmltree::Node<'a, 'a> {
    doc.descendants()
        .find(|n| n.attribute("id") == Some(id))
        .unwrap_or_else(|| panic!("no #{id}"))
}

fn list(text: &str) -> Vec<Vec<f64>> {
    text.split_whitespace()
        .map(|p| p.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

fn attr(n: roxmltree::Node<'_, '_>, name: &str) -> f64 {
    n.attribute(name).unwrap().parse().unwrap()
}

fn same_points(drawn: &[Vec<f64>], want: &[Vec<f64>], tol: f64) {
    assert_eq!(drawn.len(), want.len(), "{drawn:?} vs {want:?}");
    for w in want {
        assert!(
            drawn
                .iter()
                .any(|d| d.iter().zip(w).all(|(a, b)| (a - b).abs() <= tol)),
            "{w:?} not drawn in {drawn:?}"
        );
    }
}

#[test]
fn the_planar_polytopes_view_holds_the_polytopes_the_ellipses_and_the_force_polytope() {
    let arm = Arm::try_new(&preset("khatib-burdick-1986-initial").unwrap()).unwrap();
    let q = [0.3, 1.2];
    let svg = opspace_figures::polytopes_view(&arm, "fig 5", &q, ArmOptions { ellipsoids: true })
        .unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let a = analyze(&arm, &q, &[]).unwrap();
    same_points(
        &list(by_id(&doc, "polytope-zero").attribute("points").unwrap()),
        &a.polytope_zero(),
        1e-12,
    );
    same_points(
        &list(
            by_id(&doc, "polytope-max-speed")
                .attribute("points")
                .unwrap(),
        ),
        &a.polytope_max_speed(),
        1e-12,
    );
    assert!((attr(by_id(&doc, "r0"), "r") - a.iso_accel_zero.radius).abs() < 1e-12);
    // The ellipse of E0: its semi-axes are E0's singular values (an SVD of our own).
    let svd = a.e_zero.clone().svd(false, false);
    let mut sv: Vec<f64> = svd.singular_values.iter().copied().collect();
    sv.sort_by(|x, y| y.total_cmp(x));
    let e = by_id(&doc, "ellipse-zero");
    assert!((attr(e, "rx") - sv[0]).abs() < 1e-9 * sv[0]);
    assert!((attr(e, "ry") - sv[1]).abs() < 1e-9 * sv[0]);
    // The force polytope: the core's vertices, and the closed form's radius for n = m:
    // min_i (Γ̄_i − |g_i|)/‖J_i‖.
    let force = list(by_id(&doc, "force-polytope").attribute("points").unwrap());
    assert_eq!(force.len(), 4);
    let j = &a.model.jacobian;
    let want = (0..2)
        .map(|i| {
            let l = arm.links()[i].limits_zero;
            (l.max - a.gravity_torque[i].abs()) / j.column(i).norm()
        })
        .fold(f64::INFINITY, f64::min);
    let iso = attr(by_id(&doc, "iso-force"), "r");
    assert!((iso - want).abs() < 1e-9 * want, "{iso} vs {want}");
    // Every vertex holds: Jᵀ F + g within the limits, two of them at a limit.
    for f in &force {
        let t = j.transpose() * opspace::nalgebra::DVector::from_column_slice(f);
        let mut active = 0;
        for i in 0..2 {
            let l = arm.links()[i].limits_zero;
            let v = t[i] + a.gravity_torque[i];
            assert!(v <= l.max + 1e-6 && v >= l.min - 1e-6, "{f:?}");
            if (v - l.max).abs() < 1e-6 || (v - l.min).abs() < 1e-6 {
                active += 1;
            }
        }
        assert_eq!(active, 2, "{f:?} is a vertex");
    }
    assert!(svg.contains("F_x (N)") && svg.contains("ẍ (m/s²)"));
}

#[test]
fn the_heatmap_spans_its_maps_range_and_the_csv_holds_every_cell() {
    let arm = Arm::try_new(&preset("khatib-burdick-1986-optimized").unwrap()).unwrap();
    let map = opspace::workspace::map(&arm, &MapRequest::joint(24, 16)).unwrap();
    let grid = Grid {
        x: &map.x,
        y: &map.y,
        cells: &map.samples,
        names: ["q1", "q2"],
        units: ["rad", "rad"],
    };
    for figure in [Figure::IsoForce, Figure::LocalCost] {
        let svg = opspace_figures::heatmap_view(&grid, figure, "map");
        let doc = roxmltree::Document::parse(&svg).expect("XML");
        let values: Vec<f64> = map
            .samples
            .iter()
            .flatten()
            .map(|s| figure.plotted(s))
            .collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let bar = by_id(&doc, "colour-bar");
        let (blo, bhi) = (attr(bar, "data-min"), attr(bar, "data-max"));
        let (lo, hi) = if opspace_figures::log_scaled(figure) {
            (lo.ln(), hi.ln())
        } else {
            (lo, hi)
        };
        assert!(
            (blo - lo).abs() < 1e-12 * lo.abs().max(1.0),
            "{blo} vs {lo}"
        );
        assert!(
            (bhi - hi).abs() < 1e-12 * hi.abs().max(1.0),
            "{bhi} vs {hi}"
        );
        let cells = by_id(&doc, "cells");
        assert_eq!(cells.attribute("data-figure"), Some(figure.name()));
        // Runs of equal colour merged: at least one rectangle a row, at most one a cell.
        let rects = cells.children().filter(|n| n.has_tag_name("rect")).count();
        assert!((16..=24 * 16).contains(&rects), "{rects}");
    }
    let csv = opspace_figures::map_csv(&grid);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..4], ["ix", "iy", "q1", "q2"]);
    let force_column = header.iter().position(|h| *h == "iso_force").unwrap();
    let mut rows = 0;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let (ix, iy): (usize, usize) = (f[0].parse().unwrap(), f[1].parse().unwrap());
        let s = map.samples[iy * 24 + ix].unwrap();
        assert_eq!(f[2].parse::<f64>().unwrap(), map.x[ix]);
        assert_eq!(f[force_column].parse::<f64>().unwrap(), s.iso_force);
        rows += 1;
    }
    assert_eq!(rows, 24 * 16);
}

#[test]
fn the_spatial_views_carry_the_cores_polytopes_and_force_polytope() {
    let chain = SerialChain::try_new(&chain_preset("franka-panda").unwrap()).unwrap();
    let q = chain.home().to_vec();
    let view = ViewDirection::default();
    let svg = opspace_figures::chain_polytopes_view(
        &chain,
        "panda",
        &q,
        view,
        ArmOptions { ellipsoids: true },
    )
    .unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let a = analyze_chain(&chain, &q, &[]).unwrap();
    let drawn = drawn_polytopes(&chain, &a);
    let faces: Vec<Vec<Vec<f64>>> = doc
        .descendants()
        .filter(|n| n.attribute("data-set") == Some("zero"))
        .map(|n| list(n.attribute("data-points").unwrap()))
        .collect();
    assert_eq!(faces.len(), drawn.zero.len());
    for want in &drawn.zero {
        let want: Vec<Vec<f64>> = want.iter().map(|p| p.to_vec()).collect();
        assert!(
            faces.iter().any(|f| f == &want),
            "a face of D_a0 is missing"
        );
    }
    // The force polytope's vertices and radius are the core's.
    let limits: Vec<_> = chain.joints().iter().map(|j| j.limits_zero).collect();
    let force =
        opspace::analysis::measures::force_polytope(&a.model.jacobian, &a.gravity_torque, &limits);
    same_points(
        &list(
            by_id(&doc, "force-polytope")
                .attribute("data-vertices")
                .unwrap(),
        ),
        &force.vertices,
        1e-12,
    );
    let iso = attr(by_id(&doc, "iso-force"), "data-radius");
    assert!(
        (iso - a.iso_force).abs() < 1e-12 * iso,
        "{iso} vs {}",
        a.iso_force
    );
    assert!(doc
        .descendants()
        .any(|n| n.attribute("id") == Some("ellipsoids")));
    // The arm view: the base, every joint origin and the tool.
    let svg =
        opspace_figures::chain_arm_view(&chain, "panda", &q, view, ArmOptions::default(), None)
            .unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let arm = list(by_id(&doc, "arm").attribute("points").unwrap());
    assert_eq!(arm.len(), chain.dof() + 2);
    assert!(by_id(&doc, "scale-length")
        .attribute("data-length")
        .is_some());
    assert!(!svg.contains("reference-arm"));
    // With a reference (the same robot with a longer forearm): its arm dashed, and its
    // D_a0 outlined, a polygon per face, on the design's scale.
    let mut longer = chain_preset("franka-panda").unwrap();
    longer.joints[4].origin.xyz[2] += 0.15;
    longer.name = "longer".to_owned();
    let other = opspace::model::SerialChain::try_new(&longer).unwrap();
    let reference = opspace_figures::Reference {
        chain: &other,
        q: &q,
        name: "longer",
    };
    let svg = opspace_figures::chain_arm_view(
        &chain,
        "panda",
        &q,
        view,
        ArmOptions::default(),
        Some(reference),
    )
    .unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let ghost = list(by_id(&doc, "reference-arm").attribute("points").unwrap());
    assert_eq!(ghost.len(), other.dof() + 2);
    assert_ne!(ghost, list(by_id(&doc, "arm").attribute("points").unwrap()));
    let ra = analyze_chain(&other, &q, &[]).unwrap();
    let faces = by_id(&doc, "reference-polytope")
        .children()
        .filter(|n| n.has_tag_name("polygon"))
        .count();
    assert_eq!(
        faces,
        opspace::analysis::chain::drawn_polytopes(&other, &ra)
            .zero
            .len()
    );
    assert!(svg.contains("the reference longer (dashed)"));
}

#[test]
fn the_arm_view_draws_ellipses_only_when_asked() {
    let arm = Arm::try_new(&preset("khatib-burdick-1986-initial").unwrap()).unwrap();
    let q = [0.3, 1.2];
    let plain = opspace_figures::arm_view(&arm, "a", &q, ArmOptions::default(), None).unwrap();
    let with =
        opspace_figures::arm_view(&arm, "a", &q, ArmOptions { ellipsoids: true }, None).unwrap();
    assert!(!plain.contains("ellipse-zero") && with.contains("ellipse-zero"));
    assert!(roxmltree::Document::parse(&with).is_ok());
    assert!(!plain.contains("reference-zero"));
    // A configuration the core refuses is its error, not a drawing.
    assert!(opspace_figures::arm_view(&arm, "a", &[0.3], ArmOptions::default(), None).is_err());
    // With the paper's optimum as the reference: its D_a0 at the same q, in m/s² inside
    // the accelerations group (the core's vertices), on the shared scale.
    let optimum = Arm::try_new(&preset("khatib-burdick-1986-optimized").unwrap()).unwrap();
    let svg =
        opspace_figures::arm_view(&arm, "a", &q, ArmOptions::default(), Some(&optimum)).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let drawn = list(by_id(&doc, "reference-zero").attribute("points").unwrap());
    let want = analyze(&optimum, &q, &[]).unwrap().polytope_zero();
    assert_eq!(drawn.len(), want.len());
    for (d, w) in drawn.iter().zip(&want) {
        assert!(
            (d[0] - w[0]).abs() < 1e-9 && (d[1] - w[1]).abs() < 1e-9,
            "{d:?} vs {w:?}"
        );
    }
    assert!(svg.contains("the reference's D_a0 (dotted)"));
}

#[test]
fn the_arm_views_world_axes_and_scale_bars_keep_clear_of_each_other_and_the_legend() {
    // Found (issue 24): the world axes crossed the legend and the scale bars, and the
    // PUMA's two scale bars overlapped.
    for robot in ["franka-panda", "ur5", "puma-560"] {
        let chain = SerialChain::try_new(&chain_preset(robot).unwrap()).unwrap();
        let q = chain.home().to_vec();
        let svg = opspace_figures::chain_arm_view(
            &chain,
            robot,
            &q,
            ViewDirection::default(),
            ArmOptions::default(),
            None,
        )
        .unwrap();
        let doc = roxmltree::Document::parse(&svg).expect("XML");
        let bar = |id: &str| {
            let line = by_id(&doc, id)
                .children()
                .find(|n| n.has_tag_name("line"))
                .unwrap();
            (attr(line, "x1"), attr(line, "x2"), attr(line, "y1"))
        };
        let (length, acceleration) = (bar("scale-length"), bar("scale-acceleration"));
        assert!(
            acceleration.0 > length.1,
            "{robot}: the bars overlap: {length:?} {acceleration:?}"
        );
        // Every world axis and its label ends above the bars' labels (12 px above them).
        for line in by_id(&doc, "triad")
            .children()
            .filter(|n| n.has_tag_name("line"))
        {
            for y in [attr(line, "y1"), attr(line, "y2")] {
                assert!(
                    y < length.2 - 18.0,
                    "{robot}: a world axis reaches y = {y}, the bars are at {}",
                    length.2
                );
            }
        }
    }
}
