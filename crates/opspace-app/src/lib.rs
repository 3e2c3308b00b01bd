//! OpSpace Explorer: an eframe/egui app over the `opspace` core, native and in the
//! browser. `main.rs` holds only the entry points.
//!
//! The shape: a [`session::Session`] (the design, its arm, q, the reference, undo) that
//! changes only through [`session::Session::apply`], and one struct per panel
//! ([`panels`]) that owns its settings and caches and returns [`session::Edit`]s.

mod app;
mod draw;
pub mod gl_meshes;
pub mod history;
pub mod instrumentation;
pub mod link;
pub mod meshes;
pub mod panels;
pub mod placed;
pub mod session;
#[cfg(target_arch = "wasm32")]
pub mod web;
pub mod workers;

pub use app::{apply_style, ExplorerApp, State};

#[cfg(target_arch = "wasm32")]
use std::cell::RefCell;

#[cfg(target_arch = "wasm32")]
thread_local! {
    static SNAPSHOT: RefCell<Option<instrumentation::Snapshot>> = const { RefCell::new(None) };
}

/// Records the figures the app shows this frame (as values: serialised only when asked).
#[cfg(target_arch = "wasm32")]
pub(crate) fn publish_snapshot(snapshot: instrumentation::Snapshot) {
    SNAPSHOT.with(|s| *s.borrow_mut() = Some(snapshot));
}

/// The current design and metrics as JSON (empty before the first frame). In the browser
/// this is `window.opspace_state()`, the seam the end-to-end test reads.
#[cfg(target_arch = "wasm32")]
#[must_use]
pub fn state_snapshot() -> String {
    SNAPSHOT.with(|s| {
        s.borrow().as_ref().map_or_else(String::new, |v| {
            serde_json::to_string(v).unwrap_or_else(|e| {
                log::error!("snapshot not serialisable: {e}");
                String::new()
            })
        })
    })
}
