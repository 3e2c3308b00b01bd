//! The Export menus: each view written as the figures crate draws it, into the
//! folder `OPSPACE_EXPORT_DIR` names, and read back against the session's numbers.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use opspace_app::ExplorerApp;

/// The export folder of this file's tests, and an app writing there; each test's files
/// are told apart by their design's name.
fn app_exporting_to() -> (Harness<'static, ExplorerApp>, std::path::PathBuf) {
    // One folder for the file: the tests run at once, and the variable is the process's.
    let dir = std::env::temp_dir().join(format!("opspace-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::env::set_var("OPSPACE_EXPORT_DIR", &dir);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .build_eframe(|cc| ExplorerApp::new(cc));
    h.run_steps(3);
    (h, dir)
}

fn export(h: &mut Harness<'static, ExplorerApp>, menu: &str, item: &str) {
    h.get_by_label(menu).click();
    h.run_steps(2);
    h.get_by_label(item).click();
    h.run_steps(2);
}

fn file_ending(dir: &std::path::Path, suffix: &str) -> std::path::PathBuf {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.display().to_string().ends_with(suffix))
        .unwrap_or_else(|| panic!("no *{suffix} in {}", dir.display()))
}

fn points_of(svg: &str, id: &str) -> Vec<[f64; 2]> {
    let at = svg.find(&format!("id=\"{id}\"")).unwrap();
    let rest = &svg[at..];
    let start = rest.find("points=\"").unwrap() + 8;
    let end = start + rest[start..].find('"').unwrap();
    rest[start..end]
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            [x.parse().unwrap(), y.parse().unwrap()]
        })
        .collect()
}

#[test]
fn the_planar_views_export_their_geometry_and_the_heatmap_its_map() {
    let (mut h, dir) = app_exporting_to();
    export(&mut h, "Export arm view…", "arm view SVG");
    let svg = std::fs::read_to_string(file_ending(&dir, "fig-5-arm-view.svg")).unwrap();
    let want = h.state().analysis().unwrap().polytope_zero();
    let drawn = points_of(&svg, "polytope-zero");
    assert_eq!(drawn.len(), want.len());
    for w in &want {
        assert!(
            drawn
                .iter()
                .any(|d| (d[0] - w[0]).abs() < 1e-12 && (d[1] - w[1]).abs() < 1e-12),
            "{w:?} not in {drawn:?}"
        );
    }
    // The status line says where it went.
    h.get_by_label_contains("wrote ");
    export(&mut h, "Export arm view…", "polytopes PNG");
    let png = std::fs::read(file_ending(&dir, "fig-5-polytopes.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 1600);
    export(&mut h, "Export heatmap…", "heatmap CSV");
    let csv =
        std::fs::read_to_string(file_ending(&dir, "fig-5-heatmap-iso_accel_zero.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("ix,iy,q1,q2,") && header.contains("iso_force"));
    // One row per cell of the panel's map (its resolution squared).
    let cells = csv.lines().count() - 1;
    let side = (cells as f64).sqrt().round() as usize;
    assert!(side >= 16 && side * side == cells, "{cells}");
    export(&mut h, "Export workspace view…", "workspace view SVG");
    let svg = std::fs::read_to_string(file_ending(&dir, "fig-5-workspace.svg")).unwrap();
    let s = h.state().session();
    let cells = opspace::workspace::overview_configurations(s.arm().unwrap(), 7, s.q());
    assert_eq!(svg.matches("class=\"r0\"").count(), cells.len());
}

#[test]
fn the_3d_view_and_the_chain_heatmap_export_too() {
    let (mut h, dir) = app_exporting_to();
    h.get_by_label("Presets").click();
    h.run_steps(2);
    h.get_by_label("franka-panda").click();
    h.run_steps(3);
    // With a reference pinned the arm view writes it as the view draws it.
    h.get_by_label("Pin as reference").click();
    h.run_steps(3);
    export(&mut h, "Export 3-D view…", "arm view SVG");
    let svg = std::fs::read_to_string(file_ending(&dir, "panda-arm-view.svg")).unwrap();
    let s = h.state().session();
    assert_eq!(
        points_of(&svg, "reference-arm").len(),
        s.chain().dof() + 2,
        "the reference's arm: base, joints, tool"
    );
    assert_eq!(
        svg.matches("<polygon points=").count(),
        s.reference().unwrap().placed().drawn().zero.len(),
        "its D_a0 outlined, a polygon per face"
    );
    export(&mut h, "Export 3-D view…", "polytopes SVG");
    let svg = std::fs::read_to_string(file_ending(&dir, "panda-polytopes.svg")).unwrap();
    let faces = svg.matches("data-set=\"zero\"").count();
    let s = h.state().session();
    assert_eq!(faces, s.placed().drawn().zero.len());
    let iso = s.placed().analysis().unwrap().iso_force;
    assert!(svg.contains(&format!("data-radius=\"{iso}\"")), "{iso}");
    // The heatmap refines over frames; its finest complete level is what is written.
    h.run_steps(20);
    export(&mut h, "Export heatmap…", "heatmap CSV");
    let csv =
        std::fs::read_to_string(file_ending(&dir, "panda-heatmap-iso_accel_zero.csv")).unwrap();
    assert!(csv.lines().next().unwrap().starts_with("ix,iy,q2,q3,"));
    assert!(csv.lines().count() > 64);
}
