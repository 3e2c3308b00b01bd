//! Where a drag frame's CPU time goes, without a GPU: drags the gravity slider of the
//! real app in a 1440 × 900 egui_kittest harness and times egui's run (the app's update
//! and layout) and tessellation per frame; prints the mesh sizes.
//! Run: `cargo run --release -p opspace-app --example frame_cost`; `-- --by-clip` adds
//! the triangles per shape kind and the fill per clip rectangle, `-- --repaints` how many
//! frames egui runs after one pointer move, and why. `FRAMES=N` sets the frame count.
#![allow(clippy::unwrap_used, clippy::print_stdout)]

use egui::{Event, PointerButton, Pos2};
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use opspace_app::ExplorerApp;
use std::time::Instant;

fn main() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .build_eframe(|cc| ExplorerApp::new(cc));
    h.run_steps(3);
    let slider = h
        .get_by_role_and_label(egui::accesskit::Role::Slider, "gravity (m/s²)")
        .rect();
    // The handle of gravity 9.81 on a 0..=20 slider.
    let start = Pos2::new(
        slider.left() + slider.width() * 9.81 / 20.0,
        slider.center().y,
    );
    h.event(Event::PointerMoved(start));
    h.step();
    h.event(Event::PointerButton {
        pos: start,
        button: PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    h.step();
    let frames: usize = std::env::var("FRAMES")
        .ok()
        .and_then(|f| f.parse().ok())
        .unwrap_or(60);
    let (mut run, mut tess) = (Vec::new(), Vec::new());
    let (mut vertices, mut indices, mut meshes, mut fill) = (0, 0, 0, 0.0);
    let mut last = h.state().design().unwrap().gravity;
    let mut changes = 0;
    let (mut run_changed, mut run_same) = (Vec::new(), Vec::new());
    for k in 1..=frames {
        h.event(Event::PointerMoved(Pos2::new(
            start.x + (k % 30) as f32,
            start.y,
        )));
        let t0 = Instant::now();
        h.step();
        run.push(t0.elapsed().as_secs_f64() * 1e3);
        let changed = h.state().design().unwrap().gravity != last;
        changes += usize::from(changed);
        if changed {
            run_changed.push(*run.last().unwrap());
        } else {
            run_same.push(*run.last().unwrap());
        }
        last = h.state().design().unwrap().gravity;
        let shapes = h.output().shapes.clone();
        let ppp = h.output().pixels_per_point;
        let t1 = Instant::now();
        let prims = h.ctx.tessellate(shapes, ppp);
        tess.push(t1.elapsed().as_secs_f64() * 1e3);
        meshes = prims.len();
        (vertices, indices) = prims.iter().fold((0, 0), |(v, i), p| match &p.primitive {
            egui::epaint::Primitive::Mesh(m) => (v + m.vertices.len(), i + m.indices.len()),
            egui::epaint::Primitive::Callback(_) => (v, i),
        });
        fill = prims
            .iter()
            .map(|p| match &p.primitive {
                egui::epaint::Primitive::Mesh(m) => area(m),
                egui::epaint::Primitive::Callback(_) => 0.0,
            })
            .sum();
    }
    let t = Instant::now();
    let mut bytes = 0;
    for _ in 0..100 {
        bytes += h.state().snapshot().len();
    }
    println!(
        "snapshot: {:.3} ms each ({} bytes)",
        t.elapsed().as_secs_f64() * 1e3 / 100.0,
        bytes / 100
    );
    let stats = |xs: &[f64]| {
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let worst = xs.iter().copied().fold(0.0, f64::max);
        format!("mean {mean:.2} ms, worst {worst:.2} ms")
    };
    println!(
        "{frames} drag frames ({changes} changed the design): run {}; tessellate {}",
        stats(&run),
        stats(&tess)
    );
    println!(
        "run when the design changed: {}; when it did not: {}",
        stats(&run_changed),
        stats(&run_same)
    );
    println!(
        "last frame: {meshes} meshes, {vertices} vertices, {indices} indices, \
         {:.2} screens of triangle area (fill)",
        fill / (1440.0 * 900.0)
    );
    if std::env::args().any(|a| a == "--repaints") {
        // After one pointer move of the drag, how many frames follow, and why.
        for k in 0..3 {
            h.event(Event::PointerMoved(Pos2::new(
                start.x + 5.0 + k as f32,
                start.y,
            )));
            h.step();
            let mut extra = 0;
            while h.ctx.has_requested_repaint() && extra < 10 {
                println!("  repaint requested: {:?}", h.ctx.repaint_causes());
                h.step();
                extra += 1;
            }
            println!("move {k}: {extra} more frames");
        }
    }
    if std::env::args().any(|a| a == "--by-clip") {
        let ppp = h.output().pixels_per_point;
        let mut by: Vec<(String, usize, usize, f64)> = Vec::new();
        for cs in &h.output().shapes {
            let key = format!("{:?}", cs.clip_rect);
            let prims = h.ctx.tessellate(vec![cs.clone()], ppp);
            let (v, a) = prims.iter().fold((0, 0.0), |(v, a), p| match &p.primitive {
                egui::epaint::Primitive::Mesh(m) => (v + m.vertices.len(), a + area(m)),
                egui::epaint::Primitive::Callback(_) => (v, a),
            });
            match by.iter_mut().find(|e| e.0 == key) {
                Some(e) => {
                    e.1 += v;
                    e.2 += 1;
                    e.3 += a;
                }
                None => by.push((key, v, 1, a)),
            }
        }
        let mut kinds: Vec<(&str, usize, usize)> = Vec::new();
        for cs in &h.output().shapes {
            let mut flat = Vec::new();
            flatten(&cs.shape, &mut flat);
            for shape in flat {
                let kind = match &shape {
                    egui::Shape::Text(_) => "text",
                    egui::Shape::Path(_) => "path",
                    egui::Shape::LineSegment { .. } => "line segment",
                    egui::Shape::Rect(_) => "rect",
                    egui::Shape::Circle(_) => "circle",
                    egui::Shape::Mesh(_) => "mesh",
                    _ => "other",
                };
                let prims = h.ctx.tessellate(
                    vec![egui::epaint::ClippedShape {
                        shape,
                        ..cs.clone()
                    }],
                    ppp,
                );
                let t: usize = prims
                    .iter()
                    .map(|p| match &p.primitive {
                        egui::epaint::Primitive::Mesh(m) => m.indices.len() / 3,
                        egui::epaint::Primitive::Callback(_) => 0,
                    })
                    .sum();
                match kinds.iter_mut().find(|e| e.0 == kind) {
                    Some(e) => {
                        e.1 += t;
                        e.2 += 1;
                    }
                    None => kinds.push((kind, t, 1)),
                }
            }
        }
        for (k, t, n) in &kinds {
            println!("{t:>7} triangles from {n:>5} {k} shapes");
        }
        by.sort_by(|a, b| b.3.total_cmp(&a.3));
        for (k, v, n, a) in by.iter().take(12) {
            println!("{a:>10.0} px² {v:>7} vertices in {n:>5} shapes, clip {k}");
        }
    }
}

/// Total area of a mesh's triangles (px², points at 1 px per point), overlaps counted
/// each time: what the rasteriser fills.
fn area(m: &egui::Mesh) -> f64 {
    m.indices
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [0, 1, 2].map(|k| m.vertices[t[k] as usize].pos);
            f64::from(((b - a).x * (c - a).y - (b - a).y * (c - a).x).abs()) / 2.0
        })
        .sum()
}

fn flatten(shape: &egui::Shape, out: &mut Vec<egui::Shape>) {
    match shape {
        egui::Shape::Vec(v) => v.iter().for_each(|s| flatten(s, out)),
        s => out.push(s.clone()),
    }
}
