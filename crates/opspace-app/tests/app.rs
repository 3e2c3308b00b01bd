//! egui_kittest tests of the real explorer: no GPU, no display.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

mod common;
use common::harness;

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use opspace_app::ExplorerApp;

#[test]
fn opens_on_the_paper_design_with_its_reference_numbers() {
    let h = harness();
    let app = h.state();
    assert!(app.design().unwrap().name.contains("Fig. 5"));
    let a = app.analysis().unwrap();
    assert!((a.iso_accel_zero.radius - 40.87983827957162).abs() < 1e-9);
    // The metrics panel shows them.
    h.get_by_label("40.88");
    h.get_by_label("20.07");
}

#[test]
fn moving_a_slider_changes_the_displayed_metrics() {
    let mut h = harness();
    let before = h.state().analysis().unwrap().iso_accel_zero.radius;
    // r0 = 40.88 at the home configuration is set by joint 1's margin (joint 2's facet
    // is at 78.9 m/s²), so joint 1's torque moves it. (Joint 2's once seemed to: only
    // through a rounding term of 1e-15 that the polytope now takes as the exact 0.)
    h.get_by_role_and_label(Role::Slider, "link 1 peak torque (N·m)")
        .set_value_accesskit(400.0);
    h.run_steps(3);
    let app = h.state();
    assert_eq!(app.design().unwrap().links[0].actuator.peak_torque, 400.0);
    let after = app.analysis().unwrap().iso_accel_zero.radius;
    assert!(after < before, "{after} vs {before}");
    h.get_by_label(&format!("{after:.2}"));
}

#[test]
fn presets_show_their_published_workspace_averages() {
    let mut h = harness();
    for (name, a0, av) in [
        ("khatib-burdick-1986-initial", 38.3, 19.0),
        ("khatib-burdick-1986-optimized", 59.7, 35.1),
    ] {
        h.get_by_label("Presets").click();
        h.run_steps(2);
        h.get_by_label(name).click();
        h.run_steps(3);
        let s = h.state().summary().unwrap();
        assert!(
            (s.mean_iso_accel_zero - a0).abs() < 0.15 * a0,
            "{name}: {}",
            s.mean_iso_accel_zero
        );
        assert!(
            (s.mean_iso_accel_max_speed - av).abs() < 0.15 * av,
            "{name}: {}",
            s.mean_iso_accel_max_speed
        );
        h.get_by_label(&format!("{:.2}", s.mean_iso_accel_zero));
    }
}

#[test]
fn malformed_import_shows_the_error_and_keeps_the_design() {
    let mut h = harness();
    let before = h.state().design().unwrap().clone();
    h.state_mut()
        .set_import_text(r#"{"gravity": 9.81, "links": [{"length": -1}]}"#);
    h.get_by_label("Import").click();
    h.run_steps(3);
    let app = h.state();
    assert_eq!(app.design().unwrap(), &before);
    let err = app.import_error().unwrap();
    assert!(err.contains("links[0]"), "{err}");
    h.get_by_label_contains("import failed, design kept");
}

#[test]
fn the_explorer_refuses_what_eval_and_map_refuse_and_keeps_the_design() {
    // A reliability finding: a point mass on its own joint (inertia 1e-14, centre of mass at the joint)
    // gave r0 = 0 on one path and 44.42 on the other; an extreme value overflowed.
    let mut h = harness();
    let before = h.state().design().unwrap().clone();
    let mut point = before.clone();
    point.links[1].com = [0.0, 0.0];
    point.links[1].inertia = 1e-14;
    // Pasted as a user would (a long pretty-printed file), then the Import button.
    h.state_mut().set_import_text(&point.to_json());
    h.run_steps(2);
    h.get_by_label("Import").click();
    h.run_steps(3);
    assert_eq!(h.state().design().unwrap(), &before);
    let err = h.state().import_error().unwrap();
    assert!(err.contains("links[1].inertia"), "{err}");
    h.get_by_role_and_label(Role::Slider, "link 2 peak torque (N·m)")
        .set_value_accesskit(1e15);
    h.run_steps(3);
    let err = h.state().design_error().unwrap_or_default();
    assert!(err.contains("links[1].actuator.peak_torque"), "{err}");
    assert!(err.contains("1e15") && err.contains("[0, 1e7]"), "{err}");
    assert_eq!(
        h.state().design().unwrap(),
        &before,
        "the last valid design survives"
    );
    assert!(h.state().analysis().unwrap().iso_accel_zero.radius > 0.0);
}

/// Types `text` into the field labelled `label` one character at a time, each in its
/// own frame, without pressing Enter.
fn type_into(h: &mut Harness<'static, ExplorerApp>, label: &str, text: &str) {
    h.get_by_role_and_label(Role::TextInput, label).focus();
    h.run_steps(2);
    for c in text.chars() {
        h.get_by_role_and_label(Role::TextInput, label)
            .type_text(&c.to_string());
        h.run_steps(1);
    }
}

#[test]
fn a_typed_value_applies_on_enter_as_one_undo_step() {
    // A usability finding: each keystroke was applied at once ("0.55" gave 0.00 and an error).
    let mut h = harness();
    let start = h.state().design().unwrap().clone();
    type_into(&mut h, "link 1 length (m)", "0.55");
    // Nothing applied while typing, and no error for the partial text.
    assert_eq!(h.state().design().unwrap(), &start);
    assert!(h.state().design_error().is_none());
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    assert_eq!(h.state().design().unwrap().links[0].length, 0.55);
    h.get_by_label("Undo").click();
    h.run_steps(3);
    assert_eq!(
        h.state().design().unwrap(),
        &start,
        "one undo step for the typed value"
    );
    assert!(!h.state().session().can_undo());
    // Escape reverts a typed value.
    type_into(&mut h, "link 1 length (m)", "0.7");
    h.key_press(egui::Key::Escape);
    h.run_steps(3);
    assert_eq!(h.state().design().unwrap(), &start);
}

#[test]
fn a_refused_typed_value_keeps_the_layout_and_the_focus() {
    let mut h = harness();
    let start = h.state().design().unwrap().clone();
    let rect = |h: &Harness<'static, ExplorerApp>, label: &str| {
        h.get_by_role_and_label(Role::Slider, label).rect()
    };
    // The fields above the refused one and the refused one itself stay where they are;
    // its message is written below it.
    let before = [rect(&h, "gravity (m/s²)"), rect(&h, "link 1 length (m)")];
    // Not a number: the error in its kept place, the focus kept.
    type_into(&mut h, "link 1 length (m)", "0.5x");
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    assert_eq!(h.state().design().unwrap(), &start);
    h.get_by_label_contains("is not a number");
    assert!(h
        .get_by_role_and_label(Role::TextInput, "link 1 length (m)")
        .is_focused());
    // A number the core refuses: the same.
    type_into(&mut h, "link 1 torque at max speed (N·m)", "900");
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    assert_eq!(
        h.state().design().unwrap(),
        &start,
        "the last valid design survives"
    );
    let err = h.state().design_error().unwrap_or_default();
    assert!(
        err.contains("links[0].actuator.torque_at_max_speed"),
        "{err}"
    );
    assert!(h
        .get_by_role_and_label(Role::TextInput, "link 1 torque at max speed (N·m)")
        .is_focused());
    let after = [rect(&h, "gravity (m/s²)"), rect(&h, "link 1 length (m)")];
    assert_eq!(before, after, "an error moved the fields above it");
    // The message, whole, right below the refused field, and only there.
    let field = rect(&h, "link 1 torque at max speed (N·m)");
    let message = h
        .get_by_label_contains("! Link 1 torque at max speed")
        .rect();
    assert!(
        message.min.y >= field.max.y - 1.0 && message.min.y - field.max.y < 30.0,
        "{field:?} then {message:?}"
    );
}

#[test]
fn a_slider_drag_with_pauses_is_one_undo_step_and_ctrl_z_undoes_it() {
    // A usability finding: every pause in a slow drag started a new undo step.
    let mut h = harness();
    let start = h.state().design().unwrap().clone();
    let r = h
        .get_by_role_and_label(Role::Slider, "link 2 peak torque (N·m)")
        .rect();
    let at = |f: f32| egui::pos2(r.left() + f * r.width(), r.center().y);
    h.hover_at(at(0.2));
    h.run_steps(1);
    h.drag_at(at(0.2));
    h.run_steps(2);
    for f in [0.25, 0.3, 0.35] {
        h.hover_at(at(f));
        h.run_steps(1);
        // A pause: frames with the button held and the pointer still.
        h.run_steps(4);
    }
    h.drop_at(at(0.35));
    h.run_steps(3);
    assert_ne!(
        h.state().design().unwrap(),
        &start,
        "the drag moved the torque"
    );
    assert!(h.state().session().can_undo());
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(3);
    assert_eq!(
        h.state().design().unwrap(),
        &start,
        "one Ctrl+Z undoes the whole drag"
    );
    assert!(!h.state().session().can_undo());
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.run_steps(3);
    assert_ne!(
        h.state().design().unwrap(),
        &start,
        "Ctrl+Shift+Z redoes it"
    );
    // `?` opens the list of shortcuts.
    h.event(egui::Event::Text("?".to_owned()));
    h.run_steps(2);
    assert!(h.state().help_shown());
    h.get_by_label("Keyboard shortcuts");
}

#[test]
fn invalid_slider_value_is_reported_next_to_the_field_and_undo_restores() {
    let mut h = harness();
    let original = h.state().design().unwrap().clone();
    h.get_by_role_and_label(Role::Slider, "link 1 torque at max speed (N·m)")
        .set_value_accesskit(900.0);
    h.run_steps(3);
    assert!(h
        .state()
        .design_error()
        .unwrap_or_default()
        .contains("links[0].actuator.torque_at_max_speed"));
    assert_eq!(
        h.state().design().unwrap(),
        &original,
        "the last valid design survives"
    );
    h.get_by_role_and_label(Role::Slider, "link 1 torque at max speed (N·m)")
        .set_value_accesskit(300.0);
    h.run_steps(3);
    assert_eq!(
        h.state().design().unwrap().links[0]
            .actuator
            .torque_at_max_speed,
        300.0
    );
    h.get_by_label("Undo").click();
    h.run_steps(3);
    assert_eq!(h.state().design().unwrap(), &original);
}

#[test]
fn optimizer_runs_in_steps_and_applies_a_better_design() {
    let mut h = harness();
    let before = h.state().summary().unwrap();
    h.get_by_label("paper's global cost (eq. 27)").click();
    h.run_steps(1);
    h.get_by_label("Optimize").click();
    h.run_steps(2);
    h.state_mut().run_optimizer_to_end();
    h.run_steps(2);
    // A usability finding: the result line's ā0 is the summary's, on the same sampling (it was the
    // joint grid's 32.07 beside the summary's 38.43 for the paper-cost objective).
    h.get_by_label_contains(&format!("ā0 {:.2} -> ", before.mean_iso_accel_zero));
    h.get_by_label_contains("128² cartesian grid, as the summary");
    h.get_by_label("Apply").click();
    h.run_steps(3);
    let after = h.state().summary().unwrap();
    assert!(after.mean_iso_accel_zero > before.mean_iso_accel_zero);
    assert!(h.state().design().unwrap().sum_peak_torque() <= 742.0 + 1e-6);
    assert!(
        h.state().session().reference().is_some(),
        "the start is pinned for comparison"
    );
}

#[test]
fn a_stored_session_with_an_invalid_design_falls_back_and_says_why() {
    let mut design = opspace::preset("khatib-burdick-1986-initial").unwrap();
    design.links[0].mass = -3.0;
    // The session as kept: the design's JSON (a kept design is checked on restore).
    let mut state = opspace_app::State::on(design.clone(), vec![0.3, 1.2]);
    state.session.as_mut().unwrap().design = serde_json::to_string(&design).unwrap();
    let app = ExplorerApp::with_state(state);
    assert!(app.design().unwrap().name.contains("Fig. 5"));
    assert!(app
        .design_error()
        .unwrap_or_default()
        .contains("links[0].mass"));
    // And a valid stored session comes back as it was.
    let optimized = opspace::preset("khatib-burdick-1986-optimized").unwrap();
    let state = opspace_app::State::on(optimized.clone(), Vec::new());
    let json = serde_json::to_string(&state).unwrap();
    let back: opspace_app::State = serde_json::from_str(&json).unwrap();
    assert_eq!(ExplorerApp::with_state(back).design(), Some(&optimized));
    // An older version's state (a planar design at the top level) still comes back.
    let old = serde_json::json!({ "design": optimized, "q": [0.2, 1.0] }).to_string();
    let back: opspace_app::State = serde_json::from_str(&old).unwrap();
    let app = ExplorerApp::with_state(back);
    assert_eq!(app.design(), Some(&optimized));
    assert_eq!(app.session().q(), &[0.2, 1.0]);
}

#[test]
fn switching_the_heatmap_to_cartesian_space_and_another_metric_keeps_the_numbers() {
    let mut h = harness();
    h.get_by_label("Cartesian").click();
    h.run_steps(3);
    assert_eq!(
        h.state().heatmap_settings().space,
        opspace::Space::Cartesian
    );
    h.state_mut().heatmap_settings_mut().figure = opspace::Figure::LocalCost;
    h.run_steps(3);
    // The configuration's metrics are unchanged by what the heatmap shows.
    h.get_by_label("40.88");
}

#[test]
fn a_finished_run_is_pinned_beside_its_start_and_discard_restores_both() {
    let mut h = harness();
    let start = h.state().design().unwrap().clone();
    h.get_by_label("Optimize").click();
    h.run_steps(2);
    h.state_mut().run_optimizer_to_end();
    h.run_steps(3);
    assert_eq!(
        h.state().session().planar_reference(),
        Some(&start),
        "start pinned as reference"
    );
    assert_ne!(
        h.state().design().unwrap(),
        &start,
        "the result is on display"
    );
    // The summary shows both, with the change (and the metrics a reference column).
    assert!(h.query_all_by_label("reference").count() >= 1);
    h.get_by_label("Discard").click();
    h.run_steps(3);
    assert_eq!(h.state().design().unwrap(), &start);
    assert!(h.state().session().reference().is_none());
}

#[test]
fn every_link_count_from_one_to_eight_draws_without_panicking() {
    let mut h = harness();
    for _ in 0..6 {
        h.get_by_label("Add link").click();
        h.run_steps(2);
    }
    assert_eq!(h.state().design().unwrap().links.len(), 8);
    assert!(h.state().analysis().is_some());
    h.state_mut().heatmap_settings_mut().space = opspace::Space::Cartesian; // ignored for n ≠ 2
    h.run_steps(2);
    for n in (1..8).rev() {
        // Links 1 and 2 are the ones expanded by default.
        h.get_by_label("Remove link 2").click();
        h.run_steps(2);
        assert_eq!(h.state().design().unwrap().links.len(), n);
        let a = h.state().analysis().unwrap();
        assert!(a.iso_accel_zero.radius.is_finite());
    }
    // One link cannot span the plane: its polytope is a segment, radius 0.
    assert_eq!(h.state().analysis().unwrap().iso_accel_zero.radius, 0.0);
}

/// Every vertex egui would send to the GPU this frame, as (x, y).
fn tessellated_positions(h: &Harness<'static, ExplorerApp>) -> Vec<(f32, f32)> {
    let out = h.output();
    h.ctx
        .tessellate(out.shapes.clone(), out.pixels_per_point)
        .iter()
        .flat_map(|p| match &p.primitive {
            egui::epaint::Primitive::Mesh(m) => {
                m.vertices.iter().map(|v| (v.pos.x, v.pos.y)).collect()
            }
            egui::epaint::Primitive::Callback(_) => Vec::new(),
        })
        .collect()
}

#[test]
fn singular_configurations_are_drawn_as_such_without_nan_geometry() {
    let mut h = harness();
    // The arm stretched out (q2 = 0): the polytopes flatten to segments and r0 = 0. The
    // workspace view's grid also holds the base (q2 = π) and near-singular cells.
    h.state_mut().set_q(&[0.3, 0.0]);
    h.run_steps(3);
    let a = h.state().analysis().unwrap();
    assert_eq!(a.iso_accel_zero.radius, 0.0);
    h.get_by_label_contains("singular configuration");
    let positions = tessellated_positions(&h);
    assert!(
        positions.len() > 1000,
        "the frame drew {} vertices",
        positions.len()
    );
    let bad = positions
        .iter()
        .filter(|(x, y)| !x.is_finite() || !y.is_finite())
        .count();
    assert_eq!(
        bad,
        0,
        "{bad} of {} vertices are not finite",
        positions.len()
    );
}

#[test]
fn after_an_edit_the_summary_is_refined_to_the_cartesian_grid_over_frames() {
    let mut h = harness();
    h.get_by_role_and_label(Role::Slider, "link 2 peak torque (N·m)")
        .set_value_accesskit(150.0);
    h.step();
    let arm = opspace::Arm::try_new(h.state().design().unwrap()).unwrap();
    assert_eq!(
        h.state().design().unwrap().links[1].actuator.peak_torque,
        150.0
    );
    // The summary panel is drawn before the design panel: the frame after the edit's
    // shows the new design's quadrature...
    h.step();
    let quadrature =
        opspace::workspace::cartesian_summary_by_joint_quadrature(&arm, [96, 96]).unwrap();
    assert_eq!(h.state().summary(), Some(quadrature));
    // ...and the following frames refine it, at least 4 of the 256 rows each, to exactly
    // the Cartesian grid's figures.
    let grid = opspace::summary(&arm, opspace::Space::Cartesian, [128, 128]).unwrap();
    let mut frames = 0;
    while h.state().summary() != Some(grid) {
        assert!(frames < 64, "not refined after {frames} frames");
        h.step();
        frames += 1;
    }
    let relative = (quadrature.mean_iso_accel_zero / grid.mean_iso_accel_zero - 1.0).abs();
    // Two discretisations of one integral (96² joint, 128² Cartesian): within 0.5 %.
    assert!(relative < 5e-3, "{relative}");
    h.step();
    h.get_by_label("128² Cartesian grid, both elbows");
    h.get_by_label(&format!("{:.2}", grid.mean_iso_accel_zero));
}

#[test]
fn the_workspace_box_is_editable_and_survives_adding_and_removing_a_link() {
    // A usability finding: Add link then Remove link reset the box to [−π, π] (āv moved by 12 %).
    let mut h = harness();
    let start = h.state().design().unwrap().clone();
    let ranges = |h: &Harness<'static, ExplorerApp>| {
        h.state()
            .design()
            .unwrap()
            .workspace
            .as_ref()
            .map(|w| w.joint_ranges.clone())
            .unwrap_or_default()
    };
    let box0 = ranges(&h);
    assert_eq!(box0.len(), 2);
    h.get_by_label("Add link").click();
    h.run_steps(3);
    let grown = ranges(&h);
    assert_eq!(&grown[..2], &box0[..], "the first two ranges kept");
    assert_eq!(grown[2], [-std::f64::consts::PI, std::f64::consts::PI]);
    h.get_by_label("Link 3").click();
    h.run_steps(2);
    h.get_by_label("Remove link 3").click();
    h.run_steps(3);
    assert_eq!(
        h.state().design().unwrap(),
        &start,
        "the box came back with the design"
    );
    // The box is shown and editable like every field.
    h.get_by_label("Workspace box").click();
    h.run_steps(2);
    type_into(&mut h, "q2 max (rad)", "2.5");
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    assert_eq!(ranges(&h)[1], [0.0, 2.5]);
    // A configuration outside the box is said to be.
    h.state_mut()
        .apply(opspace_app::session::Edit::SetQ(vec![0.3, -0.5]))
        .unwrap();
    h.run_steps(2);
    h.get_by_label_contains("outside the workspace box: joint 2 outside");
}

#[test]
fn the_name_is_editable_and_errors_and_successes_are_said_in_the_panels_words() {
    let mut h = harness();
    // The name, typed and applied on Enter, is the download's file name.
    h.get_by_role_and_label(Role::TextInput, "design name")
        .focus();
    h.run_steps(2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.get_by_role_and_label(Role::TextInput, "design name")
        .type_text("My arm, v2");
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    assert_eq!(h.state().design().unwrap().name, "My arm, v2");
    assert_eq!(
        opspace_app::panels::file::file_name(h.state().session().design()),
        "my-arm-v2.json"
    );
    // An error names the link as the panel does, the file's path beside it.
    type_into(&mut h, "link 2 mass (kg)", "-1");
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    h.get_by_label_contains("Link 2 mass: -1 is outside");
    // A save says it worked, and a later failure replaces the message.
    let dir = std::env::temp_dir().join(format!("opspace-app-status-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("saved.json");
    h.get_by_role_and_label(Role::TextInput, "path").focus();
    h.run_steps(1);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.get_by_role_and_label(Role::TextInput, "path")
        .type_text(&path.display().to_string());
    h.run_steps(1);
    h.get_by_label("Save").click();
    h.run_steps(3);
    assert!(h
        .state()
        .file_status()
        .unwrap_or_default()
        .starts_with("saved"));
    h.get_by_label_contains("saved");
    let saved = opspace::Design::from_json(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(saved.name, "My arm, v2");
    h.state_mut().import("{ not json");
    h.run_steps(2);
    assert!(
        h.state().file_status().is_none(),
        "the error replaced the success"
    );
    assert!(h.state().import_error().is_some());
    // "opened …" stays while its design is shown, and goes with another arm.
    let paper = opspace::model::planar::preset("khatib-burdick-1986-optimized").unwrap();
    h.state_mut().import(&paper.to_json());
    h.run_steps(3);
    assert!(h
        .state()
        .file_status()
        .unwrap_or_default()
        .starts_with("opened"));
    h.state_mut().open_preset_named("ur5");
    h.run_steps(3);
    assert_eq!(h.state().file_status(), None, "it spoke of the arm before");
}

#[test]
fn a_pinned_reference_shares_the_polytope_scale_and_is_drawn_as_an_outline() {
    // A usability finding: the polytope scale reset for every design, so the initial and optimized
    // polytopes looked the same size.
    let mut h = harness();
    let biggest = |d: &opspace::Design, q: &[f64], gravity_biased: bool| {
        let arm = opspace::Arm::try_new(d).unwrap();
        let a = opspace::analyze(&arm, q, &[]).unwrap();
        let mut pts = a.polytope_zero();
        if gravity_biased {
            pts.extend(a.polytope_gravity_biased());
        }
        pts.iter().map(|p| p[0].hypot(p[1])).fold(1e-9, f64::max)
    };
    // A strong reference (1400 N·m at joint 1, 600 at joint 2), then back to Fig. 5.
    for (label, v) in [
        ("link 1 peak torque (N·m)", 1400.0),
        ("link 2 peak torque (N·m)", 600.0),
    ] {
        h.get_by_role_and_label(Role::Slider, label)
            .set_value_accesskit(v);
        h.run_steps(3);
    }
    let reference = h.state().design().unwrap().clone();
    let q = h.state().session().q().to_vec();
    h.get_by_label("Pin as reference").click();
    h.run_steps(2);
    for (label, v) in [
        ("link 1 peak torque (N·m)", 500.0),
        ("link 2 peak torque (N·m)", 200.0),
    ] {
        h.get_by_role_and_label(Role::Slider, label)
            .set_value_accesskit(v);
        h.run_steps(3);
    }
    let current = h.state().design().unwrap().clone();
    assert_eq!(current.links[0].actuator.peak_torque, 500.0);
    assert_eq!(reference.links[0].actuator.peak_torque, 1400.0);
    let shared = biggest(&current, &q, true).max(biggest(&reference, &q, false));
    let reach: f64 = current.links.iter().map(|l| l.length).sum();
    h.get_by_label_contains(&format!(
        "1 m on the plot = {:.1} m/s² (scale shared with the reference)",
        shared / (0.6 * reach)
    ));
    h.get_by_label("reference D_a0 (dotted)");
    // Without the reference the scale is the current design's own.
    assert!(
        biggest(&current, &q, true) < shared,
        "the test needs the reference to be larger"
    );
}

#[test]
fn the_structural_model_switch_moves_mass_and_inertia_with_a_length() {
    // A usability finding: lengthening a link kept its mass and inertia; the paper's structural model
    // lived only inside the optimizer. On for the paper's design, off by a click.
    let mut h = harness();
    let model = opspace::optimize::Constraints::default();
    type_into(&mut h, "link 1 length (m)", "0.6");
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    let l = h.state().design().unwrap().links[0].clone();
    assert_eq!(l.length, 0.6);
    assert!(
        (l.mass - model.mass_bound(0.6, 500.0)).abs() < 1e-12,
        "{}",
        l.mass
    );
    assert!((l.inertia - model.inertia_bound(0.6, 0.25, 500.0)).abs() < 1e-12);
    assert!((l.actuator.torque_at_max_speed - 350.0).abs() < 1e-9);
    h.get_by_label("follow the structural model").click();
    h.run_steps(2);
    type_into(&mut h, "link 1 length (m)", "0.5");
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    let off = &h.state().design().unwrap().links[0];
    assert_eq!(off.length, 0.5);
    assert_eq!(off.mass, l.mass, "off: the mass stays");
}

#[test]
fn kappa_and_cost_maps_take_a_log_colour_scale_that_can_be_turned_off() {
    // A usability finding: a linear colour scale left κ and cost maps one colour.
    let mut h = harness();
    h.state_mut().heatmap_settings_mut().figure = opspace::Figure::CondEZero;
    h.run_steps(3);
    h.get_by_label_contains("κ(E0) (log scale)");
    h.get_by_label("log colour scale").click();
    h.run_steps(3);
    assert!(!h.state().heatmap_settings().log_colour);
    assert!(h.query_by_label_contains("(log scale)").is_none());
    // r0 is never log-scaled, and has no such switch.
    h.state_mut().heatmap_settings_mut().figure = opspace::Figure::IsoAccelZero;
    h.run_steps(3);
    assert!(h.query_by_label("log colour scale").is_none());
}

/// Pins the paper's optimized design as the reference, then opens the initial one.
fn pin_the_optimized_design_and_open_the_initial(h: &mut Harness<'static, ExplorerApp>) {
    h.state_mut()
        .apply(opspace_app::session::Edit::Preset(
            "khatib-burdick-1986-optimized",
        ))
        .unwrap();
    h.run_steps(2);
    h.get_by_label("Pin as reference").click();
    h.run_steps(2);
    h.state_mut()
        .apply(opspace_app::session::Edit::Preset(
            "khatib-burdick-1986-initial",
        ))
        .unwrap();
}

#[test]
fn the_heatmap_colours_are_shared_with_a_pinned_reference() {
    // A usability finding: the colour range reset for every design.
    let mut h = harness();
    let range = |name: &str| {
        let arm = opspace::Arm::try_new(&opspace::preset(name).unwrap()).unwrap();
        let m = opspace::map(&arm, &opspace::MapRequest::joint(128, 128)).unwrap();
        m.samples
            .iter()
            .flatten()
            .map(|s| s.iso_accel_zero)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    };
    let (lo_i, hi_i) = range("khatib-burdick-1986-initial");
    let (lo_o, hi_o) = range("khatib-burdick-1986-optimized");
    assert!(
        hi_o > hi_i,
        "the test needs the optimized design's r0 to reach higher"
    );
    pin_the_optimized_design_and_open_the_initial(&mut h);
    h.run_steps(3);
    // The legend's ends span both designs.
    h.get_by_label(&format!("{:.2}", hi_o.max(hi_i)));
    h.get_by_label_contains(&format!("r0 (m/s²) {:.2}", lo_i.min(lo_o)));
    h.get_by_label("colours shared with the reference").click();
    h.run_steps(3);
    h.get_by_label(&format!("{hi_i:.2}"));
}

#[test]
fn the_workspace_view_draws_the_reference_side_by_side_on_one_scale() {
    // A usability finding: a side-by-side mode, initial / optimized, as the paper's Figs. 5 and 6.
    let mut h = harness();
    pin_the_optimized_design_and_open_the_initial(&mut h);
    h.run_steps(2);
    // The label's m/s² per metre: the largest vertex over the cells, 7 cells across.
    let biggest = |name: &str| {
        let arm = opspace::Arm::try_new(&opspace::preset(name).unwrap()).unwrap();
        opspace::workspace::overview_configurations(&arm, 7, &[0.3, 1.2])
            .iter()
            .flat_map(|q| opspace::analyze(&arm, q, &[]).unwrap().polytope_zero())
            .map(|p| p[0].hypot(p[1]))
            .fold(1e-9, f64::max)
    };
    let per_metre = |b: f64| b * 7.0 / 0.9;
    let alone = per_metre(biggest("khatib-burdick-1986-initial"));
    let both = per_metre(
        biggest("khatib-burdick-1986-initial").max(biggest("khatib-burdick-1986-optimized")),
    );
    assert!(
        both > alone + 1.0,
        "the test needs the reference's polytopes to be larger"
    );
    h.get_by_label_contains(&format!("1 m = {alone:.0} m/s²"));
    h.get_by_label("side by side with the reference (Figs. 5 and 6)")
        .click();
    h.run_steps(3);
    h.get_by_label("D_a0 of this design");
    h.get_by_label("D_a0 of the reference");
    h.get_by_label_contains(&format!("1 m = {both:.0} m/s²"));
}

#[test]
fn the_planar_view_shows_sigma_min_beside_r0_and_draws_the_ellipses_on_a_toggle() {
    let mut h = harness();
    let a = h.state().analysis().unwrap().clone();
    let sigma = opspace::analysis::measures::manipulability_ellipsoid(&a.e_zero)
        .unwrap()
        .smallest();
    // r0 = 40.88 and σ_min = 40.23 at the paper's home: close, as the figures say.
    assert!((sigma - 40.2286).abs() < 1e-3, "{sigma}");
    h.get_by_label("40.23");
    let before = tessellated_positions(&h).len();
    h.get_by_label("manipulability ellipses (dashed)").click();
    h.run_steps(2);
    // Two dashed ellipses of 64 segments each: hundreds of vertices more.
    let after = tessellated_positions(&h).len();
    assert!(after > before + 200, "{before} → {after}");
}

#[test]
fn the_force_polygon_is_drawn_on_a_toggle_with_the_cores_isotropic_force() {
    let mut h = harness();
    let a = h.state().analysis().unwrap().clone();
    let limits: Vec<_> = h
        .state()
        .session()
        .arm()
        .unwrap()
        .links()
        .iter()
        .map(|l| l.limits_zero)
        .collect();
    let f =
        opspace::analysis::measures::force_polytope(&a.model.jacobian, &a.gravity_torque, &limits);
    assert!(f.vertices.len() >= 4 && f.iso_force > 0.0);
    let before = tessellated_positions(&h).len();
    h.get_by_label("force polygon (eq. 16)").click();
    h.run_steps(2);
    assert!(tessellated_positions(&h).len() > before);
    h.get_by_label_contains(&format!("isotropic force {:.1} N", f.iso_force));
    // The metrics say it too, in the configuration's list of map figures (the heatmap's
    // iso force), with the same value.
    assert!(h.query_all_by_label(&format!("{:.2}", f.iso_force)).count() >= 1);
}

#[test]
fn the_trade_off_sweep_draws_its_curve_and_a_point_loads_its_design() {
    let mut h = harness();
    for (label, value) in [
        ("Σ peak torque from (N·m)", 600.0),
        ("to", 800.0),
        ("budgets", 3.0),
    ] {
        h.get_by_role_and_label(Role::SpinButton, label)
            .set_value_accesskit(value);
        h.run_steps(1);
    }
    h.get_by_label("Sweep").click();
    h.run_steps(2);
    h.state_mut().run_optimizer_to_end();
    h.run_steps(2);
    let points = h.state().sweep_points();
    assert_eq!(points.len(), 3);
    for (p, budget) in points.iter().zip([600.0, 700.0, 800.0]) {
        assert!(p[0] <= budget * (1.0 + 1e-9), "{p:?}");
    }
    assert!(points.windows(2).all(|w| w[1][1] > w[0][1]), "{points:?}");
    h.get_by_label_contains("3 of 3 budgets");
    let before = h.state().design().unwrap().clone();
    h.state_mut().pick_sweep_point(1);
    h.run_steps(2);
    assert!((h.state().design().unwrap().sum_peak_torque() - points[1][0]).abs() < 1e-9);
    h.get_by_label("Undo").click();
    h.run_steps(2);
    assert_eq!(
        h.state().design().unwrap(),
        &before,
        "loading a point is one undo step"
    );
}

#[test]
fn the_summary_says_how_much_of_the_cost_the_kappa_clamp_makes() {
    // From the design study: most of eq. 27's cost comes from where a joint saturates at speed.
    let mut h = harness();
    h.run_steps(5);
    let s = h.state().summary().unwrap();
    let (area, cost) = (s.clamped_share.unwrap(), s.clamped_cost_share.unwrap());
    assert!(cost > 0.5 && area < 0.05, "{area} {cost}");
    h.get_by_label("κ clamped, of the cost (%)");
    h.get_by_label(&format!("{:.2}", 100.0 * cost));
    h.get_by_label(&format!("{:.2}", 100.0 * area));
}

#[test]
fn a_run_never_replaces_the_users_pinned_reference() {
    // Pin the paper's optimum, edit the start, run, Apply: the optimum stays pinned.
    let mut h = harness();
    pin_the_optimized_design_and_open_the_initial(&mut h);
    h.run_steps(2);
    let pinned = opspace::preset("khatib-burdick-1986-optimized").unwrap();
    let start = h.state().design().unwrap().clone();
    h.state_mut().start_run();
    h.state_mut().run_optimizer_to_end();
    h.run_steps(2);
    assert_eq!(
        h.state().session().planar_reference(),
        Some(&pinned),
        "after the run"
    );
    let result = h.state().design().unwrap().clone();
    assert_ne!(result, start);
    h.state_mut().apply_run();
    h.run_steps(2);
    assert_eq!(h.state().design().unwrap(), &result);
    assert_eq!(
        h.state().session().planar_reference(),
        Some(&pinned),
        "after Apply"
    );
    h.state_mut()
        .apply(opspace_app::session::Edit::Undo)
        .unwrap();
    assert_eq!(
        h.state().design().unwrap(),
        &start,
        "undo returns to the start"
    );
}

#[test]
fn a_planar_arm_off_two_links_takes_the_refining_heatmap_of_every_arm() {
    // The planar 3R arm has no closed form: its heatmap refines level by level as a
    // robot's does, to the chain kernel's map over the same joints with the others held.
    let mut h = harness();
    h.state_mut()
        .apply(opspace_app::session::Edit::Preset("planar-3r-orientation"))
        .unwrap();
    let mut seen = Vec::new();
    for _ in 0..3000 {
        h.run_steps(1);
        if let Some((cells, refining)) = h.state().heatmap().resolution() {
            if seen.last() != Some(&cells) {
                seen.push(cells);
            }
            if !refining {
                break;
            }
        }
    }
    // Coarse to fine, ending at 128² (a fast build may finish two levels in one frame).
    assert_eq!(seen.last(), Some(&128), "{seen:?}");
    assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
    assert!(seen[0] <= 16, "{seen:?}");
    let s = h.state().session();
    let q = s.q().to_vec();
    let map =
        opspace::workspace::chain::chain_map(s.chain(), [0, 1], Some(&q), [128, 128]).unwrap();
    for (ix, iy) in [(0, 0), (40, 90), (127, 127)] {
        let want = map.samples[iy * 128 + ix].map(|s| s.iso_accel_zero);
        assert_eq!(h.state().heatmap().cell(ix, iy), want, "cell {ix},{iy}");
    }
    h.get_by_label_contains("128 × 128 cells");
}

/// A planar arm's payload: its mass, centre of mass (x, y) and izz are fields; the
/// two-link arm's r0 follows the core's for the design holding it.
#[test]
fn a_planar_payload_is_a_field_of_the_design() {
    let mut h = harness();
    let bare = h.state().analysis().unwrap().iso_accel_zero.radius;
    h.get_by_label("Payload and tool point").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "payload mass (kg)")
        .set_value_accesskit(5.0);
    h.run_steps(3);
    let design = h.state().design().unwrap().clone();
    assert_eq!(design.payload.unwrap().mass, 5.0);
    let arm = opspace::Arm::try_new(&design).unwrap();
    let q = h.state().session().q().to_vec();
    let want = opspace::analyze(&arm, &q, &[])
        .unwrap()
        .iso_accel_zero
        .radius;
    let now = h.state().analysis().unwrap().iso_accel_zero.radius;
    assert!((now - want).abs() <= 1e-12 * want, "{now} vs {want}");
    assert!(now < bare);
    // The tool point 0.1 m beyond the last link's end: the analysis is there, as the
    // core's for the design with that tool, and the payload moves with it.
    let tool_before = h.state().analysis().unwrap().placement.tool_in_plane();
    h.get_by_label("tool point from the last link's end, in its frame");
    assert!(
        h.query_by_label("tool point z (m)").is_none(),
        "in the plane only"
    );
    h.get_by_role_and_label(Role::Slider, "tool point x (m)")
        .set_value_accesskit(0.1);
    h.run_steps(3);
    let design = h.state().design().unwrap().clone();
    assert_eq!(design.tool.unwrap().xyz, [0.1, 0.0, 0.0]);
    let q = h.state().session().q().to_vec();
    let theta: f64 = q.iter().sum();
    let tool = h.state().analysis().unwrap().placement.tool_in_plane();
    assert!((tool[0] - tool_before[0] - 0.1 * theta.cos()).abs() < 1e-12);
    assert!((tool[1] - tool_before[1] - 0.1 * theta.sin()).abs() < 1e-12);
    let arm = opspace::Arm::try_new(&design).unwrap();
    let want = opspace::analyze(&arm, &q, &[]).unwrap();
    let now = h.state().analysis().unwrap();
    assert_eq!(now.iso_accel_zero.radius, want.iso_accel_zero.radius);
    // Undo takes the tool point back to the link's end (no "tool" in the file).
    h.get_by_label("Undo").click();
    h.run_steps(3);
    assert!(h.state().design().unwrap().tool.is_none());
}

/// At 1440 × 900 and 1280 × 800, on the paper's arm and on the Panda, no text of the central
/// panel runs into the right-hand panel, where it would be cut off (a row wider than its
/// column once widened the planar heatmap's column past the window's edge).
#[test]
fn the_central_views_stay_left_of_the_right_panel() {
    for (size, preset) in [
        ([1440.0, 900.0], None),
        ([1280.0, 800.0], None),
        ([1440.0, 900.0], Some("franka-panda")),
        ([1280.0, 800.0], Some("franka-panda")),
    ] {
        let mut h = Harness::builder()
            .with_size(egui::Vec2::from(size))
            .build_eframe(|cc| ExplorerApp::new(cc));
        if let Some(name) = preset {
            h.state_mut().open_preset_named(name);
        }
        h.run_steps(5);
        let border = h.get_by_label("Workspace summary").rect().left();
        let mut checked = 0;
        for node in h.query_all_by_role(Role::Label) {
            let r = node.rect();
            if r.left() < border - 1.0 {
                checked += 1;
                assert!(
                    r.right() <= border + 1.0,
                    "{size:?} {preset:?}: {node:?} at {r:?} runs past the right panel's edge \
                     {border}"
                );
            }
        }
        assert!(
            checked > 20,
            "only {checked} labels left of the right panel"
        );
    }
}

/// An arm with no weight anywhere (two joints for the three rows of a position task: every
/// configuration singular) has no global cost and no κ-clamped shares: the summary says
/// so in words, not as a number.
#[test]
fn a_summary_without_weight_says_so_in_every_weighted_row() {
    let mut h = harness();
    let mut d = opspace::model::chain_preset("ur5").unwrap();
    d.joints.truncate(2);
    d.home = None;
    h.state_mut().import(&d.to_json());
    h.run_steps(8);
    let said = h.query_all_by_label("no weight anywhere").count();
    assert_eq!(said, 3, "the global cost and both κ-clamped shares");
}
