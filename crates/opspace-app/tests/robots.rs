//! egui_kittest tests of the explorer on spatial arms: no GPU, no display.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use opspace::analysis::chain::analyze_chain;
use opspace::model::presets::chain_preset_home;
use opspace::model::{chain_preset, SerialChain};
use opspace_app::session::Edit;
use opspace_app::ExplorerApp;

fn panda() -> Harness<'static, ExplorerApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        // Frames 1/20 s apart, so that two clicks a frame apart are a double-click.
        .with_step_dt(0.05)
        .build_eframe(|cc| ExplorerApp::new(cc));
    h.run_steps(2);
    h.get_by_label("Presets").click();
    h.run_steps(2);
    h.get_by_label("franka-panda").click();
    h.run_steps(3);
    h
}

/// The vertices of everything the last frame drew (tessellated).
fn drawn_vertices(h: &Harness<'static, ExplorerApp>) -> usize {
    let out = h.output();
    h.ctx
        .tessellate(out.shapes.clone(), out.pixels_per_point)
        .iter()
        .map(|p| match &p.primitive {
            egui::epaint::Primitive::Mesh(m) => m.vertices.len(),
            egui::epaint::Primitive::Callback(_) => 0,
        })
        .sum()
}

/// A pointer drag from `a` to `b` in three moves.
fn drag(h: &mut Harness<'static, ExplorerApp>, a: egui::Pos2, b: egui::Pos2) {
    h.hover_at(a);
    h.run_steps(1);
    h.drag_at(a);
    h.run_steps(1);
    for f in [0.3, 0.6, 1.0] {
        h.hover_at(a + f * (b - a));
        h.run_steps(1);
    }
    h.drop_at(b);
    h.run_steps(2);
}

/// Where the analysis of the shown configuration puts the tool (m).
fn tool_point(h: &Harness<'static, ExplorerApp>) -> glam::DVec3 {
    h.state()
        .session()
        .placed()
        .analysis()
        .unwrap()
        .placement
        .tool_in_base
}

fn r0(h: &Harness<'static, ExplorerApp>) -> f64 {
    h.state()
        .session()
        .placed()
        .analysis()
        .unwrap()
        .iso_accel_zero
        .radius
}

#[test]
fn the_panda_preset_opens_in_3d_with_the_cores_r0_at_home() {
    let h = panda();
    let s = h.state().session();
    assert_eq!(s.chain().dof(), 7);
    assert_eq!(s.tip(), Some("panda_hand_tcp"));
    let home = chain_preset_home("franka-panda").unwrap();
    assert_eq!(s.q(), home.as_slice());
    let chain = SerialChain::try_new(&chain_preset("franka-panda").unwrap()).unwrap();
    let want = analyze_chain(&chain, &home, &[])
        .unwrap()
        .iso_accel_zero
        .radius;
    assert!(
        (r0(&h) - want).abs() <= 1e-12 * want,
        "{} vs {want}",
        r0(&h)
    );
    // The metrics panel shows it, and the view draws the polytopes.
    h.get_by_label(&format!("{want:.2}"));
    assert!(!s.placed().drawn().zero.is_empty() && !s.placed().drawn().max_speed.is_empty());
    let snapshot: serde_json::Value = serde_json::from_str(&h.state().snapshot()).unwrap();
    assert_eq!(snapshot["chain"]["joints"], 7);
    assert_eq!(snapshot["chain"]["tip"], "panda_hand_tcp");
}

#[test]
fn an_orbit_drag_turns_the_camera_and_leaves_the_design() {
    let mut h = panda();
    let before = h.state().camera().unwrap();
    let design = h.state().session().design().joints().unwrap().clone();
    let q = h.state().session().q().to_vec();
    let (a, b) = (egui::pos2(900.0, 420.0), egui::pos2(1010.0, 470.0));
    drag(&mut h, a, b);
    let after = h.state().camera().unwrap();
    assert!(
        (after.yaw - before.yaw).abs() > 0.3,
        "{before:?} → {after:?}"
    );
    assert!((after.pitch - before.pitch).abs() > 0.1);
    let s = h.state().session();
    assert_eq!(s.design().joints().unwrap(), &design);
    assert_eq!(s.q(), q.as_slice());
    // A double-click puts the camera back.
    h.hover_at(a);
    h.run_steps(1);
    for pressed in [true, false, true, false] {
        h.event(egui::Event::PointerButton {
            pos: a,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        h.run_steps(1);
    }
    h.run_steps(1);
    assert_eq!(h.state().camera().unwrap(), before);
}

#[test]
fn a_joint_slider_moves_the_arm_and_changes_the_metrics() {
    let mut h = panda();
    let before = r0(&h);
    h.get_by_role_and_label(Role::Slider, "joint 2 panda_joint2 (rad)")
        .set_value_accesskit(0.4);
    h.run_steps(3);
    let s = h.state().session();
    assert!((s.q()[1] - 0.4).abs() < 1e-9, "{:?}", s.q());
    let after = r0(&h);
    assert!(
        (after - before).abs() > 1e-3 * before,
        "{after} vs {before}"
    );
    h.get_by_label(&format!("{after:.2}"));
}

#[test]
fn a_broken_urdf_is_refused_in_one_line_and_the_panda_stays() {
    let mut h = panda();
    let design = h.state().session().design().joints().unwrap().clone();
    let broken = r#"<robot name="broken"><link name="a"/>
        <joint name="elbow" type="revolute"><parent link="a"/><child link="nowhere"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
        </robot>"#;
    h.state_mut().import_urdf(broken, "broken.urdf");
    h.run_steps(2);
    let why = h.state().robot_error().unwrap().to_owned();
    assert!(why.starts_with("broken.urdf: "), "{why}");
    assert!(!why.contains('\n'), "{why}");
    assert_eq!(
        h.state().session().design().joints().unwrap(),
        &design,
        "the last valid design stays"
    );
    h.get_by_label_contains(&why);
}

#[test]
fn another_tip_link_changes_n_and_the_metrics() {
    let mut h = panda();
    let before = r0(&h);
    h.state_mut()
        .apply_edit(Edit::Tip("panda_link5".to_owned()));
    h.run_steps(3);
    let s = h.state().session();
    assert_eq!(s.chain().dof(), 5);
    assert_eq!(s.tip(), Some("panda_link5"));
    assert_eq!(s.q().len(), 5);
    assert!((r0(&h) - before).abs() > 1e-3 * before);
    // An unknown tip is refused and changes nothing.
    h.state_mut()
        .apply_edit(Edit::Tip("no_such_link".to_owned()));
    h.run_steps(2);
    assert_eq!(h.state().session().chain().dof(), 5);
    assert!(h.state().robot_error().unwrap().contains("no_such_link"));
    // The planar presets are still there: the paper's arm comes back.
    h.get_by_label("Presets").click();
    h.run_steps(2);
    h.get_by_label("khatib-burdick-1986-initial").click();
    h.run_steps(3);
    assert!(h.state().session().design().joints().is_none());
    assert!(h.state().design().unwrap().name.contains("Fig. 5"));
}

#[test]
fn every_robot_and_the_pose_task_draw_without_panicking() {
    let mut h = panda();
    for name in opspace::model::CHAIN_PRESET_NAMES {
        h.state_mut().open_preset_named(name);
        h.run_steps(2);
        assert_eq!(
            h.state().session().design().joints().unwrap().name,
            chain_preset(name).unwrap().name
        );
        h.state_mut()
            .apply_edit(Edit::Task(opspace::model::ToolTask::pose()));
        h.run_steps(2);
        let s = h.state().session();
        assert_eq!(s.chain().task_dim(), 6);
        assert!(
            s.placed().drawn().projected && !s.placed().drawn().zero.is_empty(),
            "{name}"
        );
        h.get_by_label_contains("translational part");
    }
}

#[test]
fn a_dropped_urdf_or_chain_design_is_the_design_shown() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .build_eframe(|cc| ExplorerApp::new(cc));
    h.run_steps(2);
    // What a file dropped on the window goes through.
    h.state_mut().import(opspace::model::presets::UR5_URDF);
    h.run_steps(2);
    let s = h.state().session();
    assert_eq!(s.chain().dof(), 6);
    assert!(s.tip().is_some());
    // A chain design file (the `joints` form) too.
    let puma = chain_preset("puma-560").unwrap();
    h.state_mut().import(&puma.to_json());
    h.run_steps(2);
    assert_eq!(h.state().session().design().joints().unwrap(), &puma);
    // A broken one keeps the PUMA and says why.
    h.state_mut().import("<robot name=\"x\"><link name=\"a\"/>");
    h.run_steps(2);
    assert_eq!(h.state().session().design().joints().unwrap(), &puma);
    assert!(h.state().robot_error().unwrap().contains("urdf"));
}

#[test]
fn the_design_panel_edits_torques_masses_and_lengths_with_undo_and_reset() {
    let mut h = panda();
    let loaded = h.state().session().design().joints().unwrap().clone();
    let before = r0(&h);
    // Joint 1's peak torque limits r0 at home? Whichever joint it is, halving them all
    // lowers it: take joint 2's, the shoulder's.
    h.get_by_label("joint 2 panda_joint2").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "joint 2 peak torque (N·m)")
        .set_value_accesskit(20.0);
    h.run_steps(3);
    let s = h.state().session();
    assert_eq!(
        s.design().joints().unwrap().joints[1].actuator.peak_torque,
        20.0
    );
    assert_eq!(
        s.design().joints().unwrap().joints[1]
            .actuator
            .torque_at_max_speed,
        20.0
    );
    assert!(s.can_undo());
    let weaker = r0(&h);
    assert!(weaker < before, "{weaker} vs {before}");
    // A length scale stretches the joint's origin offset.
    h.get_by_role_and_label(Role::Slider, "joint 2 mass and inertia scale (×)")
        .set_value_accesskit(2.0);
    h.run_steps(3);
    let s = h.state().session();
    let link = &s.design().joints().unwrap().joints[1].link;
    assert!((link.mass - 2.0 * loaded.joints[1].link.mass).abs() < 1e-12);
    assert!((link.inertia.ixx - 2.0 * loaded.joints[1].link.inertia.ixx).abs() < 1e-12);
    // A value the core refuses is said, and the last valid design stays.
    let valid = s.design().joints().unwrap().clone();
    h.get_by_role_and_label(Role::Slider, "joint 2 link mass (kg)")
        .set_value_accesskit(-1.0);
    h.run_steps(3);
    let s = h.state().session();
    assert_eq!(s.design().joints().unwrap(), &valid);
    let why = s.error().unwrap().to_string();
    assert!(why.contains("mass"), "{why}");
    // Said below the refused field, with the core's path to it.
    let field = h
        .get_by_role_and_label(Role::Slider, "joint 2 link mass (kg)")
        .rect();
    let message = h
        .get_by_label_contains("! joints[1] (panda_joint2).link (panda_link2).mass")
        .rect();
    assert!(
        message.min.y >= field.max.y - 1.0 && message.min.y - field.max.y < 30.0,
        "{field:?} then {message:?}"
    );
    // Undo goes back a step, Reset to the URDF's values.
    h.get_by_label("Undo").click();
    h.run_steps(3);
    let s = h.state().session();
    assert_eq!(
        s.design().joints().unwrap().joints[1].link.mass,
        loaded.joints[1].link.mass
    );
    assert_eq!(
        s.design().joints().unwrap().joints[1].actuator.peak_torque,
        20.0
    );
    // Ctrl+Z and Ctrl+Shift+Z act on the spatial arm too.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(3);
    assert_eq!(
        h.state().session().design().joints().unwrap().joints[1]
            .actuator
            .peak_torque,
        loaded.joints[1].actuator.peak_torque
    );
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.run_steps(3);
    assert_eq!(
        h.state().session().design().joints().unwrap().joints[1]
            .actuator
            .peak_torque,
        20.0
    );
    h.get_by_label("Reset to the loaded values").click();
    h.run_steps(3);
    assert_eq!(h.state().session().design().joints().unwrap(), &loaded);
    assert!((r0(&h) - before).abs() <= 1e-12 * before);
}

#[test]
fn a_length_scale_stretches_the_joints_offset_and_moves_the_tool() {
    let mut h = panda();
    let loaded = h.state().session().design().joints().unwrap().clone();
    let tool = h.state().session().placed().kinematics().tool_in_base;
    h.get_by_label("joint 4 panda_joint4").click();
    h.run_steps(2);
    let offset = glam::DVec3::from_array(loaded.joints[3].origin.xyz).length();
    h.get_by_role_and_label(
        Role::Slider,
        &format!("joint 4 length scale (× {offset:.3} m)"),
    )
    .set_value_accesskit(1.5);
    h.run_steps(3);
    let s = h.state().session();
    let xyz = s.design().joints().unwrap().joints[3].origin.xyz;
    for k in 0..3 {
        assert!((xyz[k] - 1.5 * loaded.joints[3].origin.xyz[k]).abs() < 1e-12);
    }
    // Half the 8 cm offset more: the tool moves by about 4 cm.
    assert!((s.placed().kinematics().tool_in_base - tool).length() > 0.03);
}

#[test]
fn the_summary_refines_over_frames_to_the_cores_figures_and_compares_with_a_pin() {
    let mut h = panda();
    h.run_steps(4);
    let first = h.state().box_summary().unwrap();
    h.run_steps(20);
    let later = h.state().box_summary().unwrap();
    assert!(later.samples > first.samples, "{first:?} → {later:?}");
    assert!(later.standard_error[0] > 0.0);
    // The same numbers as the core's summary of as many samples (the CLI's seed).
    let chain = SerialChain::try_new(&chain_preset("franka-panda").unwrap()).unwrap();
    let core = opspace::workspace::chain::chain_summary(&chain, later.samples, 1).unwrap();
    assert_eq!(later, core);
    h.get_by_label(&format!(
        "{:.2} ± {:.2}",
        later.mean_iso_accel_zero, later.standard_error[0]
    ));
    // Pin it, weaken the shoulder: the change is shown in per cent.
    h.get_by_label("Pin as reference").click();
    h.run_steps(2);
    h.get_by_label("joint 2 panda_joint2").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "joint 2 peak torque (N·m)")
        .set_value_accesskit(20.0);
    h.run_steps(10);
    let weaker = h.state().box_summary().unwrap();
    assert!(weaker.mean_iso_accel_zero < later.mean_iso_accel_zero);
    let pinned = h.state().summary_panel().reference().unwrap().summary();
    assert!(pinned.samples >= later.samples);
    let pinned = pinned.mean_iso_accel_zero;
    let change = 100.0 * (weaker.mean_iso_accel_zero - pinned) / pinned;
    // āv's change may round to the same text as ā0's (two labels then): at least one.
    let label = format!("{change:+.1} %");
    assert!(
        h.query_all_by_label_contains(&label).count() >= 1,
        "no {label}"
    );
}

#[test]
fn dragging_the_tool_moves_the_arm_by_inverse_kinematics_and_not_the_camera() {
    let mut h = panda();
    let camera = h.state().camera().unwrap();
    let start = h.state().tool_on_screen().unwrap();
    let tool = h.state().session().placed().kinematics().tool_in_base;
    h.hover_at(start);
    h.run_steps(1);
    h.drag_at(start);
    h.run_steps(1);
    for k in 1..=6 {
        h.hover_at(start + egui::vec2(6.0 * k as f32, 0.0));
        h.run_steps(1);
    }
    h.drop_at(start + egui::vec2(36.0, 0.0));
    h.run_steps(2);
    assert_eq!(h.state().camera().unwrap(), camera, "the camera stays");
    let moved = h.state().session().placed().kinematics().tool_in_base;
    assert!((moved - tool).length() > 0.01, "{tool} → {moved}");
    // The tool follows the pointer: it is drawn to the right of where it was.
    let now = h.state().tool_on_screen().unwrap();
    assert!(
        now.x - start.x > 20.0 && (now.y - start.y).abs() < 10.0,
        "{start:?} → {now:?}"
    );
}

#[test]
fn the_heatmap_refines_to_the_cores_map_and_a_click_moves_the_arm_there() {
    let mut h = panda();
    // Coarse first, then finer over frames, to 128 × 128.
    let mut seen = Vec::new();
    for _ in 0..3000 {
        if let Some((cells, refining)) = h.state().heatmap().resolution() {
            if seen.last() != Some(&cells) {
                seen.push(cells);
            }
            if !refining {
                break;
            }
        }
        h.run_steps(1);
    }
    assert_eq!(seen.last(), Some(&128), "{seen:?}");
    assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
    let cells = 128;
    // The same cells as the core's map over joints 2 and 3 with the others held.
    let chain = SerialChain::try_new(&chain_preset("franka-panda").unwrap()).unwrap();
    let q = h.state().session().q().to_vec();
    let map =
        opspace::workspace::chain::chain_map(&chain, [1, 2], Some(&q), [cells, cells]).unwrap();
    for (ix, iy) in [(0, 0), (cells / 2, cells / 3), (cells - 1, cells - 1)] {
        let want = map.samples[iy * cells + ix].map(|s| s.iso_accel_zero);
        assert_eq!(h.state().heatmap().cell(ix, iy), want, "cell {ix},{iy}");
    }
    h.get_by_label("Heatmap");
    h.get_by_label_contains(&format!("{cells} × {cells} cells"));
    // A click moves joints 2 and 3 to the cell's centre.
    let rect = h.state().heatmap().rect.unwrap();
    let at = rect.left_bottom() + egui::vec2(0.25 * rect.width(), -0.75 * rect.height());
    h.hover_at(at);
    h.run_steps(1);
    h.drag_at(at);
    h.run_steps(1);
    h.drop_at(at);
    h.run_steps(2);
    let moved = h.state().session().q().to_vec();
    let ranges = chain.workspace().joint_ranges();
    let frac = |j: usize| (moved[j] - ranges[j].min) / (ranges[j].max - ranges[j].min);
    assert!((frac(1) - 0.25).abs() < 0.05, "{moved:?}");
    assert!((frac(2) - 0.75).abs() < 0.05, "{moved:?}");
    assert_eq!(moved[0], q[0]);
}

#[test]
fn the_ellipsoids_and_the_isotropic_force_are_shown_beside_the_polytopes() {
    let mut h = panda();
    let a = h.state().session().placed().analysis().unwrap().clone();
    let sigma = opspace::analysis::measures::manipulability_ellipsoid(&a.e_zero)
        .unwrap()
        .smallest();
    h.get_by_label(&format!("{sigma:.2}"));
    h.get_by_label(&format!("{:.2}", a.iso_accel_zero.radius / sigma));
    let before = drawn_vertices(&h);
    h.get_by_label("manipulability ellipsoids (what the paper argues against)")
        .click();
    h.run_steps(2);
    // Six principal ellipses of 48 segments each.
    let after = drawn_vertices(&h);
    assert!(after > before + 500, "{before} → {after}");
}

#[test]
fn the_force_polytope_is_drawn_in_3d_on_a_toggle() {
    let mut h = panda();
    let before = drawn_vertices(&h);
    h.get_by_label("force polytope (eq. 16)").click();
    h.run_steps(2);
    assert!(drawn_vertices(&h) > before + 40, "edges drawn");
    let s = h.state().session();
    let a = s.placed().analysis().unwrap();
    let limits: Vec<_> = s.chain().joints().iter().map(|j| j.limits_zero).collect();
    let f =
        opspace::analysis::measures::force_polytope(&a.model.jacobian, &a.gravity_torque, &limits);
    assert!(f.edges.len() >= 12, "{} edges", f.edges.len());
    assert!(h.query_all_by_label(&format!("{:.2}", f.iso_force)).count() >= 1);
}

#[test]
fn the_spatial_optimizer_sizes_the_actuators_and_applies_as_one_undo_step() {
    // Tall enough that the left panel's optimize section is on screen without scrolling.
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 2400.0))
        .build_eframe(|cc| ExplorerApp::new(cc));
    h.run_steps(2);
    h.get_by_label("Presets").click();
    h.run_steps(2);
    h.get_by_label("ur5").click();
    h.run_steps(3);
    let before = h.state().session().design().joints().unwrap().clone();
    // Torques only, for a short run; two starts.
    h.get_by_label("link lengths").click();
    h.run_steps(1);
    h.get_by_role_and_label(Role::SpinButton, "starts")
        .set_value_accesskit(2.0);
    h.run_steps(1);
    h.get_by_label("Optimize").click();
    h.run_steps(2);
    h.state_mut().run_optimizer_to_end();
    let r = h.state().scaling_report().cloned().unwrap();
    h.run_steps(2);
    assert_eq!(r.starts.len(), 2, "{:?}", r.starts);
    h.get_by_label_contains("Starts: start 1: ");
    let gain = |s: &opspace::workspace::sampling::BoxSummary| {
        s.mean_iso_accel_zero + s.mean_iso_accel_max_speed
    };
    assert!(gain(&r.after) > gain(&r.before), "{:?}", r.objective);
    assert!(
        r.sum_peak_torque[1]
            <= before
                .joints
                .iter()
                .map(|j| j.actuator.peak_torque)
                .sum::<f64>()
                * (1.0 + 1e-9)
    );
    assert!(r.length_scales.iter().all(|s| *s == 1.0), "lengths held");
    h.get_by_label_contains(&format!(
        "ā0 {:.2} -> {:.2}",
        r.before.mean_iso_accel_zero, r.after.mean_iso_accel_zero
    ));
    h.get_by_label("Apply").click();
    h.run_steps(3);
    let s = h.state().session();
    assert_eq!(s.design().joints().unwrap(), &r.design);
    h.get_by_label("Undo").click();
    h.run_steps(3);
    assert_eq!(h.state().session().design().joints().unwrap(), &before);
}

const UR5_URDF: &str = include_str!("../../../assets/robots/ur5/ur5_robot.urdf");

/// An explorer on the UR5 as a user uploads it, with the shoulder's peak torque edited.
fn edited_ur5() -> ExplorerApp {
    let mut app = ExplorerApp::default();
    app.import_urdf(UR5_URDF, "ur5_robot.urdf");
    let s = app.session();
    assert_eq!(s.chain().dof(), 6);
    let mut design = s.design().joints().unwrap().clone();
    design.joints[1].actuator.peak_torque = 77.0;
    design.joints[1].actuator.torque_at_max_speed = 77.0;
    app.apply_edit(Edit::fields(design.clone()));
    app.apply_edit(Edit::EndGesture);
    assert_eq!(app.session().design().joints().unwrap(), &design);
    let q = vec![0.1, -1.0, 1.2, -0.4, 0.3, 0.2];
    app.apply_edit(Edit::SetQ(q));
    app
}

/// The state as eframe stores it: through JSON.
fn kept(app: &ExplorerApp) -> opspace_app::State {
    let json = serde_json::to_string(&app.state()).unwrap();
    serde_json::from_str(&json).unwrap()
}

#[test]
fn an_uploaded_ur5_with_its_edits_and_its_reference_survives_a_restart() {
    let mut app = edited_ur5();
    let start = app.session().design().joints().unwrap().clone();
    app.apply_edit(Edit::pin(start.clone()));
    let mut weaker = start.clone();
    weaker.joints[2].actuator.peak_torque = 40.0;
    weaker.joints[2].actuator.torque_at_max_speed = 40.0;
    app.apply_edit(Edit::fields(weaker.clone()));
    app.apply_edit(Edit::EndGesture);
    let before = app.session();
    let (q, tip, links) = (
        before.q().to_vec(),
        before.tip().map(str::to_owned),
        before.links().to_vec(),
    );
    let back = ExplorerApp::with_state(kept(&app));
    let s = back.session();
    assert_eq!(s.design().joints().unwrap(), &weaker, "with its edits");
    assert_eq!(s.q(), q.as_slice(), "at its configuration");
    assert_eq!(s.tip().map(str::to_owned), tip);
    assert_eq!(
        s.links(),
        links.as_slice(),
        "its tip links can still be picked"
    );
    assert!(matches!(
        s.source(),
        opspace_app::session::Source::Urdf { label, .. } if label == "ur5_robot.urdf"
    ));
    assert_eq!(
        s.reference().unwrap().design().joints(),
        Some(&start),
        "and its reference"
    );
    // The same numbers as before the restart, bit for bit.
    assert_eq!(
        s.placed().analysis().unwrap().iso_accel_zero.radius,
        before.placed().analysis().unwrap().iso_accel_zero.radius
    );
    // Reset still returns to the URDF's values.
    let mut back = back;
    back.apply_edit(Edit::Reset);
    assert_eq!(
        back.session().design().joints().unwrap().joints[1]
            .actuator
            .peak_torque,
        opspace::model::urdf::import(UR5_URDF, None, Default::default())
            .unwrap()
            .design
            .joints[1]
            .actuator
            .peak_torque
    );
}

#[test]
fn a_kept_panda_keeps_its_tip_and_a_kept_robot_this_version_refuses_is_said() {
    let mut app = ExplorerApp::default();
    app.open_preset_named("franka-panda");
    app.apply_edit(Edit::Tip("panda_link8".to_owned()));
    let dof = app.session().chain().dof();
    let back = ExplorerApp::with_state(kept(&app));
    let s = back.session();
    assert_eq!(s.tip(), Some("panda_link8"));
    assert_eq!(s.chain().dof(), dof);
    assert!(matches!(
        s.source(),
        opspace_app::session::Source::Preset("franka-panda")
    ));
    // A kept robot with a negative mass: the planar design underneath is shown, and why.
    let mut state = kept(&app);
    let robot = state.session.as_mut().unwrap();
    robot.design = robot
        .design
        .replacen("\"mass\":", "\"mass\": -1.0, \"_was\":", 1);
    let refused = ExplorerApp::with_state(state);
    assert!(refused.session().design().joints().is_none());
    let why = refused.design_error().unwrap();
    assert!(why.starts_with("stored design rejected"), "{why}");
    assert!(why.contains("mass"), "{why}");
}

#[test]
fn the_pinned_reference_is_drawn_in_3d_and_compared_in_the_metrics() {
    let mut h = panda();
    let start = h.state().session().design().joints().unwrap().clone();
    h.get_by_label("Pin as reference").click();
    h.run_steps(3);
    let snap = h.state().snapshot_values().chain.unwrap();
    assert_eq!(snap.reference.as_deref(), Some(start.name.as_str()));
    let drawn = snap.reference_drawn.unwrap();
    assert_eq!(drawn.links, 8, "base, 7 joints and the tool");
    assert!(drawn.polytope_edges >= 12, "{drawn:?}");
    // The same design at the same configuration: the ghost's tool is the tool.
    let tool = h.state().tool_on_screen().unwrap();
    assert!((tool.x - drawn.tool[0]).abs() < 1e-3 && (tool.y - drawn.tool[1]).abs() < 1e-3);
    assert!(h.query_all_by_label("reference").count() >= 1);
    // A longer forearm moves the tool away from the ghost's, and the metrics compare.
    let mut longer = start.clone();
    longer.joints[4].origin.xyz[2] += 0.15;
    h.state_mut().apply_edit(Edit::fields(longer));
    h.state_mut().apply_edit(Edit::EndGesture);
    h.run_steps(3);
    let drawn = h
        .state()
        .snapshot_values()
        .chain
        .unwrap()
        .reference_drawn
        .unwrap();
    let tool = h.state().tool_on_screen().unwrap();
    assert!((tool.x - drawn.tool[0]).hypot(tool.y - drawn.tool[1]) > 2.0);
    let s = h.state().session();
    let r = s
        .reference()
        .unwrap()
        .placed()
        .analysis()
        .unwrap()
        .iso_accel_zero
        .radius;
    let chain = SerialChain::try_new(&start).unwrap();
    let want = analyze_chain(&chain, s.q(), &[])
        .unwrap()
        .iso_accel_zero
        .radius;
    assert_eq!(r, want, "the reference's r0 at the shown configuration");
    // In the metrics' reference column (another figure may round to the same text).
    let text = format!("{want:.2}");
    assert!(h.query_all_by_label(&text).count() >= 1, "no {text}");
}

#[test]
fn the_spatial_optimizer_pins_its_start_only_when_nothing_is_pinned() {
    let mut app = ExplorerApp::default();
    app.open_preset_named("ur5");
    let start = app.session().design().joints().unwrap().clone();
    let mut mine = start.clone();
    mine.name = "my reference".to_owned();
    mine.joints[0].actuator.peak_torque = 300.0;
    mine.joints[0].actuator.torque_at_max_speed = 300.0;
    for pinned in [None, Some(mine)] {
        app.apply_edit(Edit::Pin(pinned.clone().map(|d| Box::new(d.into()))));
        app.scaling_settings_mut().free_lengths = false;
        app.start_run();
        app.run_optimizer_to_end();
        let report = app.scaling_report().cloned().unwrap();
        app.apply_run();
        let s = app.session();
        assert_eq!(s.design().joints().unwrap(), &report.design);
        let want = pinned.as_ref().unwrap_or(&start);
        assert_eq!(
            s.reference().unwrap().design().joints(),
            Some(want),
            "{pinned:?}"
        );
        app.apply_edit(Edit::Undo);
        assert_eq!(app.session().design().joints().unwrap(), &start);
    }
}

#[test]
fn the_spatial_trade_off_sweeps_budgets_and_a_point_loads_as_one_undo_step() {
    let mut app = ExplorerApp::default();
    app.open_preset_named("ur5");
    let start = app.session().design().joints().unwrap().clone();
    let own: f64 = start.joints.iter().map(|j| j.actuator.peak_torque).sum();
    app.scaling_settings_mut().free_lengths = false;
    app.scaling_settings_mut().sweep_count = 3;
    app.start_sweep();
    app.run_optimizer_to_end();
    let points = app.sweep_points();
    assert_eq!(points.len(), 3);
    // The budgets run from 0.6 to 1.4 times the robot's own Σ, each kept.
    for (p, b) in points.iter().zip([0.6 * own, own, 1.4 * own]) {
        assert!(p[0] <= b * (1.0 + 1e-9), "{p:?} over {b}");
    }
    assert!(
        points[2][1] > points[0][1],
        "more torque, more ā0: {points:?}"
    );
    app.pick_sweep_point(2);
    let s = app.session();
    let sum: f64 = s
        .design()
        .joints()
        .unwrap()
        .joints
        .iter()
        .map(|j| j.actuator.peak_torque)
        .sum();
    assert!((sum - points[2][0]).abs() < 1e-9);
    app.apply_edit(Edit::Undo);
    assert_eq!(app.session().design().joints().unwrap(), &start);
}

#[test]
fn a_preset_given_at_start_opens_with_nothing_to_undo() {
    // `--preset` and `#preset=` open instead of the kept session: no undo step back to an
    // arm the user did not see this time.
    let mut app = ExplorerApp::default();
    app.start_on_preset("franka-panda");
    assert_eq!(app.session().chain().dof(), 7);
    assert!(!app.session().can_undo());
    app.start_on_preset("nope");
    assert!(
        app.robot_error().unwrap().contains("nope"),
        "{:?}",
        app.robot_error()
    );
    assert_eq!(
        app.session().chain().dof(),
        7,
        "an unknown name keeps the session"
    );
}

#[test]
fn a_wheel_turned_up_over_the_3d_view_brings_the_camera_closer() {
    let mut h = panda();
    let before = h.state().camera().unwrap().distance;
    let at = h.state().tool_on_screen().unwrap() + egui::vec2(0.0, 60.0);
    h.hover_at(at);
    h.run_steps(1);
    h.event(egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(0.0, 120.0),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Wheel,
        modifiers: egui::Modifiers::NONE,
    });
    h.run_steps(10);
    let after = h.state().camera().unwrap().distance;
    assert!(
        after < before,
        "a scroll up brings the camera closer: {before} -> {after}"
    );
}

/// The payload and the tool point are fields of the design like any other: a payload
/// lowers r0 to the core's figure for the design holding it, and undo takes it off; the
/// largest payload for an r0 is the core's; a moved tool point moves the tool.
#[test]
fn a_payload_and_a_tool_point_are_edited_in_the_design_panel() {
    let mut h = panda();
    let bare = r0(&h);
    let tool_before = tool_point(&h);
    h.get_by_label("Payload and tool point").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "payload mass (kg)")
        .set_value_accesskit(3.0);
    h.run_steps(3);
    let design = h.state().session().design().clone();
    assert_eq!(design.joints().unwrap().payload.unwrap().mass, 3.0);
    let q = h.state().session().q().to_vec();
    let want = analyze_chain(&design.chain().unwrap(), &q, &[])
        .unwrap()
        .iso_accel_zero
        .radius;
    assert_eq!(r0(&h), want);
    assert!(want < bare, "{want} vs {bare}");
    // The largest payload that keeps r0 ≥ 5 m/s², as the core finds it.
    h.get_by_label("largest payload that keeps r0 ≥").click();
    h.run_steps(3);
    let opspace::analysis::payload::LargestPayload::Mass(m) =
        opspace::analysis::payload::largest_payload(&design, &q, 5.0).unwrap()
    else {
        panic!("a mass")
    };
    h.get_by_label(&format!("largest payload: {m:.3} kg"));
    h.get_by_label("Undo").click();
    h.run_steps(3);
    assert!(h
        .state()
        .session()
        .design()
        .joints()
        .unwrap()
        .payload
        .is_none());
    assert_eq!(r0(&h), bare);
    // The tool point 10 cm further along the last link's z.
    h.get_by_role_and_label(Role::Slider, "tool point z (m)")
        .set_value_accesskit(h.state().session().design().joints().unwrap().tool.xyz[2] + 0.1);
    h.run_steps(3);
    let moved = tool_point(&h);
    assert!(
        (moved - tool_before).length() > 0.09,
        "{moved} vs {tool_before}"
    );
}

/// A robot loaded is framed: the UR5's arm and polytopes lie inside the 3-D view (its
/// polytope used to run off the bottom); an orbit is kept through a design edit and an
/// optimizer's Apply, and a double-click frames the arm again.
#[test]
fn a_loaded_robot_is_framed_and_edits_and_apply_keep_the_camera() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 2400.0))
        .build_eframe(|cc| ExplorerApp::new(cc));
    h.run_steps(2);
    for robot in ["ur5", "franka-panda", "puma-560"] {
        h.get_by_label("Presets").click();
        h.run_steps(2);
        h.get_by_label(robot).click();
        h.run_steps(3);
        let [view, drawn] = h.state().drawn_bounds().unwrap();
        assert!(
            view.contains_rect(drawn),
            "{robot}: drawn {drawn:?} outside the view {view:?}"
        );
        // Framed, not lost in it: the drawing spans a good part of the view.
        assert!(
            drawn.height() > 0.4 * view.height() || drawn.width() > 0.4 * view.width(),
            "{robot}: {drawn:?} in {view:?}"
        );
    }
    h.get_by_label("Presets").click();
    h.run_steps(2);
    h.get_by_label("ur5").click();
    h.run_steps(3);
    let framed = h.state().camera().unwrap();
    let [view, _] = h.state().drawn_bounds().unwrap();
    drag(
        &mut h,
        view.center(),
        view.center() + egui::vec2(110.0, 50.0),
    );
    let turned = h.state().camera().unwrap();
    assert!(
        (turned.yaw - framed.yaw).abs() > 0.3,
        "{framed:?} → {turned:?}"
    );
    // A design edit that changes the reach keeps it.
    h.get_by_label("joint 2 shoulder_lift_joint").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "joint 2 length scale (× 0.136 m)")
        .set_value_accesskit(1.5);
    h.run_steps(3);
    assert_eq!(
        h.state().camera().unwrap(),
        turned,
        "an edit kept the orbit"
    );
    // So does an optimizer's Apply (torques only, one start).
    h.get_by_label("link lengths").click();
    h.run_steps(1);
    h.get_by_label("Optimize").click();
    h.run_steps(2);
    h.state_mut().run_optimizer_to_end();
    h.run_steps(2);
    h.get_by_label("Apply").click();
    h.run_steps(3);
    assert_eq!(h.state().camera().unwrap(), turned, "Apply kept the orbit");
}

/// The arm is drawn over the translucent polytopes, the capability slice and the samples,
/// so that they never hide it: its links come after the polytopes' mesh in what the frame
/// paints.
#[test]
fn the_arm_is_drawn_over_the_polytopes() {
    let mut h = panda();
    h.run_steps(2);
    // With its meshes, the arm is opaque under the translucent polytopes; as lines, the
    // lines are drawn over them.
    h.get_by_label("links as lines").click();
    h.run_steps(2);
    let out = h.output();
    let mut mesh_at = None;
    let mut last_link = None;
    for (i, c) in out.shapes.iter().enumerate() {
        match &c.shape {
            egui::Shape::Mesh(m) if m.vertices.len() > 30 && mesh_at.is_none() => {
                mesh_at = Some(i);
            }
            egui::Shape::LineSegment { stroke, .. }
                if stroke.color == opspace_app::panels::space_view::ARM_COLOUR
                    && stroke.width == 5.0 =>
            {
                last_link = Some(i);
            }
            _ => {}
        }
    }
    let (mesh_at, last_link) = (mesh_at.unwrap(), last_link.unwrap());
    assert!(
        last_link > mesh_at,
        "links at {last_link}, polytopes at {mesh_at}"
    );
}

/// The presets are drawn with their built-in meshes, a toggle draws the links as lines; a
/// URDF opened from a folder finds its `package://` meshes above it, and one whose mesh is
/// nowhere is drawn as lines and says which file.
#[test]
fn the_urdfs_meshes_are_drawn_and_found_from_its_folder() {
    let mut h = panda();
    h.run_steps(2);
    let drawn = h.state().mesh_triangles();
    // Front faces of the 2 396 triangles: about half.
    assert!((600..2396).contains(&drawn), "{drawn}");
    h.get_by_label("links as lines").click();
    h.run_steps(2);
    assert_eq!(h.state().mesh_triangles(), 0);
    h.get_by_label("links as lines").click();
    h.run_steps(2);
    assert_eq!(h.state().mesh_triangles(), drawn);
    // A two-joint robot in its package folder, tests/fixtures/test_arm/urdf/arm.urdf naming
    // package://test_arm/meshes/link.stl: found above the URDF's folder.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/test_arm/urdf/arm.urdf");
    let text = std::fs::read_to_string(&path).unwrap();
    h.state_mut().open_text(&text, &path.display().to_string());
    h.run_steps(3);
    assert_eq!(h.state().session().chain().dof(), 2);
    // The wrist mesh's 447 triangles and the box's 12: about half of them face the eye.
    let drawn = h.state().mesh_triangles();
    assert!((150..459).contains(&drawn), "{drawn}");
    // Framed with its meshes (the box reaches above the last joint).
    let [view, box_drawn] = h.state().drawn_bounds().unwrap();
    assert!(view.contains_rect(box_drawn), "{box_drawn:?} in {view:?}");
    // The same robot naming a mesh that is nowhere: its link as a line, the file named.
    let root = std::env::temp_dir().join(format!("opspace-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&root).unwrap();
    let gone = root.join("arm.urdf");
    std::fs::write(&gone, text.replace("meshes/link.stl", "meshes/gone.stl")).unwrap();
    let text = std::fs::read_to_string(&gone).unwrap();
    h.state_mut().open_text(&text, &gone.display().to_string());
    h.run_steps(3);
    h.get_by_label_contains("package://test_arm/meshes/gone.stl");
    assert!(h.state().mesh_triangles() <= 12, "only the box is drawn");
    let links = h
        .output()
        .shapes
        .iter()
        .filter(|c| {
            matches!(&c.shape, egui::Shape::LineSegment { stroke, .. }
                if stroke.color == opspace_app::panels::space_view::ARM_COLOUR && stroke.width == 5.0)
        })
        .count();
    assert!(links >= 1, "the link without its mesh is drawn as a line");
}
