//! The explorer's panels and views. Each owns its settings and caches, draws from the
//! session read-only, and returns the [`Edit`](crate::session::Edit)s the user asked for.

pub mod arm_view;
pub mod chain_optimize;
pub mod chain_view;
pub mod configuration;
pub mod design;
pub mod export;
pub mod fields;
pub mod file;
pub mod heatmap;
pub mod joints_fields;
pub mod metrics;
pub mod optimize;
pub mod robot;
pub mod summary;
pub mod workspace_view;

pub use arm_view::ArmView;
pub use chain_view::ChainView;
pub use configuration::ConfigurationPanel;
pub use design::DesignPanel;
pub use file::{FileError, FilePanel};
pub use heatmap::{HeatmapPanel, HeatmapSettings};
pub use optimize::OptimizePanel;
pub use robot::RobotPanel;
pub use summary::SummaryPanel;
pub use workspace_view::WorkspaceView;
