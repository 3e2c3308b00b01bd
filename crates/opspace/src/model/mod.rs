//! What a user writes and the validated models the algorithms use: the planar design and
//! the serial chain, the planar design written as a chain, URDF import, the built-in
//! robots and the one design document of both forms.
//!
//! | Module | What |
//! |---|---|
//! | [`actuator`] | a joint's actuator: the paper's limits, or a motor and a gear and what follows |
//! | [`catalogue`] | motors and gears as data sheets give them, the built-in catalogue and the user's |
//! | [`body`] | rigid bodies as a design writes them: inertia tensors, the payload, their checks |
//! | [`planar`] | the planar design file ([`Design`]) and the validated planar [`Arm`] |
//! | [`chain`] | the chain's `joints` form ([`JointsDesign`]) and the validated [`SerialChain`] |
//! | [`planar_chain`] | a planar design written as a chain in the plane |
//! | [`xml`] | a linear screen of the URDF's text before the parser: depth, size, nesting |
//! | [`urdf`] | URDF import (urdf-rs) |
//! | [`presets`] | the Franka Panda, the UR5 and the PUMA 560 |
//! | [`document`] | one design file in either form ([`AnyDesign`]) |

pub mod actuator;
pub mod body;
pub mod catalogue;
pub mod chain;
pub mod document;
pub mod planar;
pub mod planar_chain;
pub mod presets;
pub mod urdf;
pub mod xml;

pub use chain::{
    Coordinate, FrameSpec, InertiaSpec, JointKind, JointsDesign, PayloadSpec, SerialChain, ToolTask,
};
pub use document::{all_preset_names, any_preset_home, is_urdf, AnyDesign, ReadOptions};
pub use planar::{Arm, Design, Workspace};
pub use presets::{chain_preset, CHAIN_PRESET_NAMES};
