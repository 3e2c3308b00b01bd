#![doc = include_str!("../README.md")]

pub mod analysis;
pub mod available_torque;
pub mod design;
pub mod dynamics;
pub mod error;
pub mod kinematics;
pub mod operational;
pub mod optimize;
pub mod polytope;
pub mod transmission;
pub mod two_link;
pub mod workspace;

pub use analysis::{analyze, Analysis, Sample};
pub use design::{preset, Arm, Design, PRESET_NAMES};
pub use error::DesignError;
pub use nalgebra;
pub use workspace::{map, summary, CartesianSummary, Map, MapRequest, Space, Summary};
