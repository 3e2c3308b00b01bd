//! The explorer's panels and views. Each owns its settings and caches, draws from the
//! session read-only, and returns the [`Edit`](crate::session::Edit)s the user asked for.

pub mod arm_view;
pub mod capability;
pub mod configuration;
pub mod design;
pub mod drive;
pub mod export;
pub mod fields;
pub mod file;
pub mod heatmap;
pub mod joints_fields;
pub mod metrics;
pub mod optimize;
pub mod payload;
pub mod plane_view;
pub mod robot;
pub mod scaling;
pub mod space_view;
pub mod summary;
pub mod workspace_view;

pub use arm_view::ArmView;
pub use capability::CapabilityPanel;
pub use configuration::ConfigurationPanel;
pub use design::DesignPanel;
pub use file::{FileError, FilePanel};
pub use heatmap::{HeatmapPanel, HeatmapSettings};
pub use optimize::OptimizePanel;
pub use plane_view::PlaneView;
pub use robot::RobotPanel;
pub use space_view::SpaceView;
pub use summary::SummaryPanel;
pub use workspace_view::WorkspaceView;
