//! OpSpace Explorer.
mod app;
pub use app::ExplorerApp;
