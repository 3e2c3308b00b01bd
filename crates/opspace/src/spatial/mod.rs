//! Serial chains in 3-D: the model of real robots (URDF import), their kinematics and
//! dynamics, and the paper's analysis for any task of the tool's six coordinates.
//!
//! | Module | What | Paper |
//! |---|---|---|
//! | [`algebra`] | spatial motion and force vectors, spatial inertia (glam) | — |
//! | [`model`] | the `joints` design form and the validated [`SerialChain`] | — |
//! | [`dynamics`] | forward kinematics, A (CRBA), g, b (RNEA), J, J̇q̇, the velocity products | eqs. 2, 10, 11 |
//! | [`analysis`] | Λ, E, B̃, C̃, γ0, γv, E0, Ev, the radii, ‖E‖, κ for any m ≤ 6 | eqs. 3–26 |
//! | [`planar`] | a planar design written as a chain | section 6 |
//! | [`urdf`] | URDF import (urdf-rs) | — |
//! | [`ik`] | the tool point's inverse kinematics (damped least squares) | — |

pub mod algebra;
pub mod analysis;
pub mod dynamics;
pub mod figures;
pub mod ik;
pub mod model;
pub mod planar;
pub mod urdf;

pub use analysis::analyze_chain;
pub use model::{Coordinate, JointKind, JointsDesign, SerialChain, ToolTask};
pub mod presets;
pub use presets::{chain_preset, CHAIN_PRESET_NAMES};
pub mod document;
pub use document::{all_preset_names, any_preset_home, AnyDesign};
pub mod workspace;
