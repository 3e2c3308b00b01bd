//! Kinematics and dynamics, eq. 2: A(q) q̈ + b(q, q̇) + g(q) = Γ, for planar arms (closed
//! forms specialised to the plane) and for serial chains (the recursive algorithms).
//!
//! | Module | What | Paper |
//! |---|---|---|
//! | [`kinematics`] | planar forward kinematics, J, J̇q̇, two-link inverse kinematics | eqs. 10, 29 |
//! | [`planar`] | a planar arm's A, b, g | eq. 2 |
//! | [`chain`] | a chain's frames, A (CRBA), g, b (RNEA), J, J̇q̇, the velocity products | eqs. 2, 10, 11 |
//! | [`ik`] | the tool point's inverse kinematics (damped least squares) | — |

pub mod chain;
pub mod ik;
pub mod kinematics;
pub mod planar;
