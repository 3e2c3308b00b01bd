//! egui_kittest tests of the capability map's slice: what it shows is the core's map, a
//! hover says a cell's value, a click moves the arm to the cell's best configuration.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use opspace::dynamics::kinematics::forward;
use opspace::model::AnyDesign;
use opspace::workspace::capability::{CapabilityMap, CapabilityRequest, Resolution, Statistic};
use opspace::{Arm, Figure};
use opspace_app::ExplorerApp;

/// The paper's arm, on a window tall enough that the slice is on screen.
fn paper() -> Harness<'static, ExplorerApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 2600.0))
        .with_step_dt(0.05)
        .build_eframe(|cc| ExplorerApp::new(cc));
    h.run_steps(4);
    h
}

/// Where the slice's cell (ix, iy) of an nx × ny slice is drawn (points).
fn cell_on_screen(
    h: &Harness<'_, ExplorerApp>,
    [ix, iy]: [usize; 2],
    [nx, ny]: [usize; 2],
) -> egui::Pos2 {
    let rect = h.state().capability().rect.unwrap();
    rect.left_bottom()
        + egui::vec2(
            (ix as f32 + 0.5) / nx as f32 * rect.width(),
            -(iy as f32 + 0.5) / ny as f32 * rect.height(),
        )
}

#[test]
fn the_slice_is_the_cores_map_and_a_click_moves_the_tool_into_the_voxel() {
    let mut h = paper();
    for _ in 0..40 {
        if h.state().capability().is_done() {
            break;
        }
        h.run_steps(1);
    }
    assert!(h.state().capability().is_done());
    h.get_by_label("Capability map: where the arm is strong");
    h.get_by_label_contains("the closed form at every voxel centre, both elbows");
    let design = h.state().design().unwrap().clone();
    let arm = Arm::try_new(&design).unwrap();
    let want = CapabilityMap::of_design(
        &AnyDesign::Planar(design),
        &CapabilityRequest {
            resolution: Resolution::Edge(0.08),
            samples: 1,
            seed: 1,
        },
    )
    .unwrap();
    let shown = h.state().capability().map().unwrap();
    assert_eq!(shown.grid, want.grid);
    let grid = want.grid;
    let [nx, ny, _] = grid.dims;
    // A reached cell away from where the tool is now.
    let tool = forward(&arm, h.state().session().q()).tool_in_base();
    let (ix, iy) = (0..ny)
        .flat_map(|iy| (0..nx).map(move |ix| (ix, iy)))
        .filter(|&(ix, iy)| want.count(grid.index([ix, iy, 0])) > 0)
        .max_by(|a, b| {
            let d = |&(ix, iy): &(usize, usize)| {
                let c = grid.centre([ix, iy, 0]);
                (c[0] - tool[0]).hypot(c[1] - tool[1])
            };
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    let voxel = grid.index([ix, iy, 0]);
    assert_eq!(
        h.state().capability().voxel_at(h.state().session(), ix, iy),
        Some(voxel)
    );
    for f in [Figure::IsoAccelZero, Figure::LocalCost] {
        for s in [Statistic::Best, Statistic::Mean, Statistic::Worst] {
            assert_eq!(shown.value(voxel, f, s), want.value(voxel, f, s));
        }
    }
    let value = want
        .value(voxel, Figure::IsoAccelZero, Statistic::Best)
        .unwrap();
    // Hover the cell's centre: the tooltip says its value and count.
    let at = cell_on_screen(&h, [ix, iy], [nx, ny]);
    h.hover_at(at);
    h.run_steps(2);
    h.get_by_label_contains(&format!(
        "best r0 (m/s²) = {value:.2} at x, y = ({:.2}, {:.2}) m; {} configurations",
        grid.centre([ix, iy, 0])[0],
        grid.centre([ix, iy, 0])[1],
        want.count(voxel)
    ));
    // A click moves the arm to the cell's best configuration: the tool at its centre.
    h.drag_at(at);
    h.run_steps(1);
    h.drop_at(at);
    h.run_steps(2);
    let q = h.state().session().q().to_vec();
    assert_eq!(Some(q.clone()), want.best_q(voxel));
    let moved = forward(&arm, &q).tool_in_base();
    let c = grid.centre([ix, iy, 0]);
    assert!((moved[0] - c[0]).abs() < 1e-9 && (moved[1] - c[1]).abs() < 1e-9);
}

#[test]
fn a_robots_map_finds_its_reach_then_refines_and_says_so() {
    let mut h = paper();
    h.get_by_label("Presets").click();
    h.run_steps(2);
    h.get_by_label("franka-panda").click();
    h.run_steps(2);
    h.get_by_label_contains("finding the tool's reach");
    // The workers' parts arrive between frames: the count the map shows only grows.
    let mut seen: Vec<usize> = Vec::new();
    for _ in 0..2000 {
        if let Some(m) = h.state().capability().map() {
            if seen.last() != Some(&m.samples) {
                seen.push(m.samples);
            }
            if seen.len() > 3 {
                break;
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.run_steps(1);
    }
    assert!(seen.len() > 3, "the map never started filling: {seen:?}");
    assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
    assert!(h.state().capability().snapshot(h.state().session()).workers >= 1);
    h.get_by_label_contains("configurations, refining");
    // The tool's voxel is in the grid; the slice passes through the tool.
    assert!(h.state().capability().settings.through_tool);
    let m = h.state().capability().map().unwrap();
    let a = h.state().session().analysis().unwrap();
    assert!(m.grid.cell_of(a.placement.tool_in_base).is_some());
}

/// With a reference pinned, the slice shows the reference's map on this design's grid
/// (the core's closed form at the same voxel centres) and, asked, their difference: the
/// hover says both values and the difference.
#[test]
fn a_pinned_reference_has_its_map_on_the_same_grid_and_the_difference_is_shown() {
    let mut h = paper();
    let optimum = AnyDesign::preset("khatib-burdick-1986-optimized").unwrap();
    h.state_mut()
        .apply_edit(opspace_app::session::Edit::Pin(Some(Box::new(
            optimum.clone(),
        ))));
    h.state_mut().capability_settings_mut().show =
        opspace_app::panels::capability::Show::Difference;
    for _ in 0..40 {
        if h.state().capability().reference_map().is_some() {
            break;
        }
        h.run_steps(1);
    }
    h.run_steps(2);
    let own = h.state().capability().map().unwrap().clone();
    let theirs = h.state().capability().reference_map().unwrap();
    let AnyDesign::Planar(d) = &optimum else {
        panic!("the optimum is planar");
    };
    let want = CapabilityMap::two_link(&Arm::try_new(d).unwrap(), own.grid).unwrap();
    assert_eq!(theirs.grid, own.grid);
    let grid = own.grid;
    let [nx, ny, _] = grid.dims;
    let both: Vec<(usize, usize)> = (0..ny)
        .flat_map(|iy| (0..nx).map(move |ix| (ix, iy)))
        .filter(|&(ix, iy)| {
            let v = grid.index([ix, iy, 0]);
            own.count(v) > 0 && want.count(v) > 0
        })
        .collect();
    assert!(both.len() > 20, "the two arms share reached cells");
    for &(ix, iy) in &both {
        let v = grid.index([ix, iy, 0]);
        for f in [Figure::IsoAccelZero, Figure::IsoAccelMaxSpeed] {
            assert_eq!(
                theirs.value(v, f, Statistic::Best),
                want.value(v, f, Statistic::Best)
            );
        }
    }
    h.get_by_label_contains("best r0 (m/s²), this − reference");
    // Hover a cell both reach: the tooltip gives this design's value, the reference's and
    // their difference.
    let (ix, iy) = both[both.len() / 2];
    let v = grid.index([ix, iy, 0]);
    let (a, b) = (
        own.value(v, Figure::IsoAccelZero, Statistic::Best).unwrap(),
        want.value(v, Figure::IsoAccelZero, Statistic::Best)
            .unwrap(),
    );
    let at = cell_on_screen(&h, [ix, iy], [nx, ny]);
    h.hover_at(at);
    h.run_steps(2);
    h.get_by_label_contains(&format!(
        "this design {a:.2}, the reference {b:.2}, this − reference {:.2}",
        a - b
    ));
}

/// A Shift-drag in the 3-D view moves the capability slice's plane along its axis (up the
/// screen: up in z), and the plane stops following the tool.
#[test]
fn a_shift_drag_in_the_3d_view_moves_the_slice() {
    let mut h = paper();
    h.state_mut()
        .apply_edit(opspace_app::session::Edit::Preset("franka-panda"));
    h.state_mut().capability_settings_mut().samples = 1 << 16;
    let panda_done = |h: &Harness<'_, ExplorerApp>| {
        let c = h.state().capability();
        c.is_done() && c.map().is_some_and(|m| m.dof() == 7)
    };
    for _ in 0..2000 {
        if panda_done(&h) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.run_steps(1);
    }
    assert!(panda_done(&h));
    h.run_steps(2);
    h.get_by_label_contains("Shift-drag to move the capability slice");
    let s = h.state().capability().settings.clone();
    assert!(s.through_tool && s.axis == 2);
    let tool_z = h
        .state()
        .session()
        .analysis()
        .unwrap()
        .placement
        .tool_in_base
        .z;
    let start = h.state().tool_on_screen().unwrap() + egui::vec2(-150.0, 60.0);
    let camera = h.state().camera().unwrap();
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::SHIFT));
    h.drag_at(start);
    h.run_steps(1);
    for k in 1..=6 {
        h.hover_at(start - egui::vec2(0.0, 10.0 * k as f32));
        h.run_steps(1);
    }
    h.drop_at(start - egui::vec2(0.0, 60.0));
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    h.run_steps(2);
    let moved = h.state().capability().settings.clone();
    assert!(!moved.through_tool, "the plane stopped following the tool");
    assert!(
        moved.offset > tool_z + 0.02,
        "the plane moved up: {} from {tool_z}",
        moved.offset
    );
    // The camera did not turn meanwhile.
    assert_eq!(h.state().camera(), Some(camera));
}
