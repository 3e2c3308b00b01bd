//! Drawing helpers: the colour ramp, closed outlines, circles, hulls, number formats.

use super::*;

/// A perceptual blue–green–yellow colour ramp for t in [0, 1].
pub(super) fn colormap(t: f64) -> Color32 {
    const STOPS: [[f32; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = t.clamp(0.0, 1.0) as f32 * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f32;
    let c = |k: usize| (STOPS[i][k] + f * (STOPS[i + 1][k] - STOPS[i][k])) as u8;
    Color32::from_rgb(c(0), c(1), c(2))
}

pub(super) fn closed(points: &[Vec<f64>], center: [f64; 2], scale: f64) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = points
        .iter()
        .map(|p| [center[0] + scale * p[0], center[1] + scale * p[1]])
        .collect();
    if let Some(&first) = out.first() {
        out.push(first);
    }
    out
}

pub(super) fn circle(center: [f64; 2], r: f64, segments: usize) -> Vec<[f64; 2]> {
    (0..=segments)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / segments as f64;
            [center[0] + r * a.cos(), center[1] + r * a.sin()]
        })
        .collect()
}

/// Convex hull (counter-clockwise) of projected 3-D vertices, for drawing m = 3 polytopes.
pub(super) fn hull(points: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut p: Vec<[f64; 2]> = points.iter().map(|v| [v[0], v[1]]).collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p.iter().map(|v| v.to_vec()).collect();
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut h: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h.iter().map(|v| v.to_vec()).collect()
}

pub(super) fn planar(arm: &Arm, vertices: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    if arm.task_dim() == 3 {
        hull(&vertices)
    } else {
        vertices
    }
}

pub(super) fn fmt(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2}")
    } else {
        "inf".to_owned()
    }
}

pub(super) fn pct(new: f64, old: f64) -> String {
    if old.abs() > 0.0 {
        format!("{:+.1} %", 100.0 * (new / old - 1.0))
    } else {
        "-".to_owned()
    }
}
