//! OpSpace Explorer: an eframe/egui app over the `opspace` core, native and in the
//! browser. `main.rs` holds only the entry points.

mod app;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use app::{apply_style, ExplorerApp, Metric, State};

use std::cell::RefCell;

thread_local! {
    static SNAPSHOT: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Records the JSON snapshot the app published this frame.
pub(crate) fn publish_snapshot(json: String) {
    SNAPSHOT.with(|s| *s.borrow_mut() = json);
}

/// The current design and metrics as JSON (empty before the first frame). In the browser
/// this is `window.opspace_state()`, the seam the end-to-end test reads.
#[must_use]
pub fn state_snapshot() -> String {
    SNAPSHOT.with(|s| s.borrow().clone())
}
