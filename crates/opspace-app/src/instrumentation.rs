//! Frame-time measurement: eframe's CPU time per frame, the app's update time and the
//! core's share of it, kept for the overlay and for scripted measurements.

use std::collections::VecDeque;

use opspace::Design;
use serde::Serialize;

/// How many recent frames the overlay and the snapshot keep.
pub const HISTORY: usize = 120;

fn push_bounded(history: &mut VecDeque<f32>, value: f32) {
    if history.len() == HISTORY {
        history.pop_front();
    }
    history.push_back(value);
}

/// The frame figures a script reads: the last values and histories, and how many frames
/// and updates there were in all, so that it can pick out the frames of a gesture.
#[derive(Debug, Clone, Default, Serialize)]
pub struct FrameStats {
    /// eframe's CPU time of the last measured frame (ms).
    frame_cpu_ms: Option<f32>,
    /// Time of this app's own update in the last frame (ms).
    ui_ms: f32,
    /// How many frame CPU times were read.
    frames_measured: u64,
    /// CPU time of the last [`HISTORY`] whole frames (ms).
    #[serde(rename = "frame_cpu_ms_history")]
    frame_ms: VecDeque<f32>,
    /// How many updates ran.
    updates: u64,
    /// This app's update time of the last [`HISTORY`] frames (ms).
    ui_ms_history: VecDeque<f32>,
    /// Of each update, the time in the core's computations (ms).
    compute_ms_history: VecDeque<f32>,
    /// The main thread's CPU time (not wall time) from one update's start to the next's:
    /// the frame's paint, its events and its update, without the time the thread was off
    /// the core (ms; native only, `cpu-time`'s thread clock).
    thread_cpu_ms_history: VecDeque<f32>,
}

/// The frame statistics and the overlay that shows them.
#[derive(Debug, Default)]
pub struct Instrumentation {
    /// Show the overlay.
    pub show_overlay: bool,
    /// The last frame CPU time read from eframe (s).
    last_cpu: Option<f32>,
    /// Of this frame's update, the time in the core's computations (ms).
    compute_ms: f32,
    stats: FrameStats,
    /// The main thread's CPU clock at the last update's start (native).
    #[cfg(not(target_arch = "wasm32"))]
    thread_clock: Option<cpu_time::ThreadTime>,
}

/// What the explorer shows, for scripted tests (`window.opspace_state()`, the native smoke
/// test's file). Kept as values each frame where a script may ask; serialised only when
/// it asks.
#[derive(Debug, Clone, Serialize)]
pub struct Snapshot {
    /// A chain in the `joints` form on display, if one is.
    pub chain: Option<JointsSnapshot>,
    /// The planar design on display, if one is.
    pub design: Option<Design>,
    /// The configuration (rad).
    pub q: Vec<f64>,
    /// Why the edited design is not the one shown.
    pub design_error: Option<String>,
    /// Why the last import failed.
    pub import_error: Option<String>,
    /// r0 and rv at q (m/s²).
    pub iso_accel_zero: Option<f64>,
    /// See `iso_accel_zero`.
    pub iso_accel_max_speed: Option<f64>,
    /// ā0 and āv of the summary on show (m/s²).
    pub mean_iso_accel_zero: Option<f64>,
    /// See `mean_iso_accel_zero`.
    pub mean_iso_accel_max_speed: Option<f64>,
    /// The frame figures.
    #[serde(flatten)]
    pub frames: FrameStats,
    /// The session's revision (counts changes of the design shown) and whether a field
    /// gesture (a drag) is under way.
    pub revision: u64,
    /// See `revision`.
    pub in_gesture: bool,
    /// Where the optimizer's Run button is (points).
    pub run_button: Option<[f32; 2]>,
    /// Where the gravity slider is (points).
    pub gravity_slider: Option<[f32; 2]>,
    /// Where the "Copy share link" button is (points; the browser only).
    pub share_button: Option<[f32; 2]>,
    /// The optimizer's run and sweep (the arm's study).
    pub optimizer: Option<crate::panels::optimize::OptimizeSnapshot>,
    /// The arm view's Export menu: its button, and while open each item's (points).
    pub export: serde_json::Value,
    /// How far the capability map is.
    pub capability: crate::panels::capability::CapabilitySnapshot,
}

/// What a test needs of a spatial arm on display.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointsSnapshot {
    /// The design's name.
    pub name: String,
    /// n.
    pub joints: usize,
    /// m, the task's coordinates.
    pub task_dim: usize,
    /// The tip link of a URDF's chain.
    pub tip: Option<String>,
    /// How many of the URDF's mesh triangles the 3-D view drew (front faces), 0 when the
    /// links are drawn as lines.
    pub mesh_triangles: usize,
    /// The configuration.
    pub q: Vec<f64>,
    /// r0 and rv at q.
    pub iso_accel_zero: Option<f64>,
    /// See `iso_accel_zero`.
    pub iso_accel_max_speed: Option<f64>,
    /// Why the last robot import or edit was refused.
    pub error: Option<String>,
    /// What the robot panel's last action that worked did ("link copied").
    pub status: Option<String>,
    /// Where joint 1's slider is (points).
    pub joint_slider: Option<[f32; 2]>,
    /// Where the robot panel's open or upload button is (points).
    pub file_button: Option<[f32; 2]>,
    /// Where the folder upload button is (points; the browser's).
    pub folder_button: Option<[f32; 2]>,
    /// The workspace summary so far (its `samples` say how far it has refined).
    pub summary: Option<opspace::workspace::chain::BoxSummary>,
    /// Where the design panel's gravity slider is (points).
    pub gravity_slider: Option<[f32; 2]>,
    /// The design's gravity (m/s², root frame).
    pub gravity: [f64; 3],
    /// The pinned reference's name.
    pub reference: Option<String>,
    /// The pinned reference's r0 where it is placed (what tells one pinned design of a
    /// name from another).
    pub reference_iso_accel_zero: Option<f64>,
    /// What the 3-D view drew of the reference.
    pub reference_drawn: Option<crate::panels::space_view::ReferenceDrawn>,
    /// Can undo / can redo.
    pub history: [bool; 2],
    /// Where the summary's Pin (or Unpin) button is (points).
    pub pin_button: Option<[f32; 2]>,
    /// The optimize panel's run and sweep, and where its buttons are.
    pub optimizer: crate::panels::optimize::OptimizeSnapshot,
}

impl Instrumentation {
    /// Starts a frame: reads eframe's CPU time of the previous one. The browser reports
    /// it only for frames painted from an animation frame, so a value seen again is the
    /// same frame's.
    pub fn begin_frame(&mut self, cpu_usage: Option<f32>) {
        self.compute_ms = 0.0;
        #[cfg(not(target_arch = "wasm32"))]
        {
            if let Some(since) = self.thread_clock.take() {
                if let Ok(d) = since.try_elapsed() {
                    push_bounded(
                        &mut self.stats.thread_cpu_ms_history,
                        d.as_secs_f32() * 1000.0,
                    );
                }
            }
            self.thread_clock = cpu_time::ThreadTime::try_now().ok();
        }
        if let Some(cpu) = cpu_usage {
            if self.last_cpu != Some(cpu) {
                self.last_cpu = Some(cpu);
                self.stats.frames_measured += 1;
                self.stats.frame_cpu_ms = Some(cpu * 1000.0);
                push_bounded(&mut self.stats.frame_ms, cpu * 1000.0);
            }
        }
    }

    /// Adds time spent in the core this frame (ms).
    pub fn add_compute_ms(&mut self, ms: f32) {
        self.compute_ms += ms;
    }

    /// Ends a frame whose update took `ui_ms` (ms).
    pub fn end_frame(&mut self, ui_ms: f32) {
        let s = &mut self.stats;
        s.ui_ms = ui_ms;
        s.updates += 1;
        push_bounded(&mut s.ui_ms_history, ui_ms);
        push_bounded(&mut s.compute_ms_history, self.compute_ms);
    }

    /// The frame figures so far.
    #[must_use]
    pub fn stats(&self) -> &FrameStats {
        &self.stats
    }

    /// The overlay in the bottom right corner: update time and frame CPU (mean, worst).
    pub fn overlay_ui(&self, ctx: &egui::Context) {
        if !self.show_overlay {
            return;
        }
        let frames = &self.stats.frame_ms;
        let n = frames.len().max(1) as f32;
        let mean = frames.iter().sum::<f32>() / n;
        let worst = frames.iter().copied().fold(0.0, f32::max);
        egui::Area::new(egui::Id::unique("frame-time"))
            .anchor(egui::Align2::RIGHT_BOTTOM, egui::vec2(-8.0, -8.0))
            .show(ctx, |ui| {
                ui.label(
                    egui::RichText::new(format!(
                        "update {:.1} ms · frame CPU {:.1} ms (worst {:.1})",
                        self.stats.ui_ms, mean, worst
                    ))
                    .monospace()
                    .small(),
                );
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histories_are_bounded_and_a_repeated_cpu_time_is_one_frame() {
        let mut i = Instrumentation::default();
        for k in 0..(HISTORY + 10) {
            i.begin_frame(Some(k as f32 / 1000.0));
            i.begin_frame(Some(k as f32 / 1000.0));
            i.add_compute_ms(0.5);
            i.end_frame(1.0);
        }
        let s = i.stats();
        assert_eq!(s.frames_measured, (HISTORY + 10) as u64);
        assert_eq!(s.frame_ms.len(), HISTORY);
        assert_eq!(s.ui_ms_history.len(), HISTORY);
        assert_eq!(s.compute_ms_history.back(), Some(&0.5));
        assert_eq!(s.updates, (HISTORY + 10) as u64);
    }
}
