//! Rigid bodies as a design writes them: an inertia tensor, a payload, the bounds of their
//! numbers and their checks, and the sum of bodies fixed together. Below both forms of the
//! design (the planar links and the chain's), which share them.

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

use crate::error::{within, Bounds, DesignError, FieldPath, Num};

/// The inertia tensor about the centre of mass, in the link frame (kg·m²).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct InertiaSpec {
    pub ixx: f64,
    #[serde(default)]
    pub ixy: f64,
    #[serde(default)]
    pub ixz: f64,
    pub iyy: f64,
    #[serde(default)]
    pub iyz: f64,
    pub izz: f64,
}

impl InertiaSpec {
    /// The inertia of a body whose principal axes are the frame's: the moments `ixx`, `iyy`,
    /// `izz` (kg·m²) and no products.
    #[must_use]
    pub fn principal(ixx: f64, iyy: f64, izz: f64) -> Self {
        Self {
            ixx,
            iyy,
            izz,
            ..Self::default()
        }
    }

    /// The symmetric 3 × 3 matrix.
    #[must_use]
    pub fn matrix(&self) -> DMat3 {
        DMat3::from_cols_array(&[
            self.ixx, self.ixy, self.ixz, self.ixy, self.iyy, self.iyz, self.ixz, self.iyz,
            self.izz,
        ])
    }

    /// Every entry times `k` (a body of the same shape, `k` times as dense).
    #[must_use]
    pub fn scaled(&self, k: f64) -> Self {
        Self {
            ixx: self.ixx * k,
            ixy: self.ixy * k,
            ixz: self.ixz * k,
            iyy: self.iyy * k,
            iyz: self.iyz * k,
            izz: self.izz * k,
        }
    }

    /// From a symmetric matrix (its upper triangle).
    #[must_use]
    pub fn from_matrix(m: DMat3) -> Self {
        Self {
            ixx: m.x_axis.x,
            ixy: m.y_axis.x,
            ixz: m.z_axis.x,
            iyy: m.y_axis.y,
            iyz: m.z_axis.y,
            izz: m.z_axis.z,
        }
    }
}

/// A link's inertial data in its own frame: mass (kg), centre of mass (m), inertia about it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lump {
    mass: f64,
    first_moment: DVec3,
    /// Σ (R I Rᵀ + m (|c|² 1 − c cᵀ)): the inertia about the frame's origin.
    about_origin: DMat3,
}

impl Lump {
    pub(crate) const ZERO: Self = Self {
        mass: 0.0,
        first_moment: DVec3::ZERO,
        about_origin: DMat3::ZERO,
    };

    pub(crate) fn add(&mut self, mass: f64, com: DVec3, about_com: DMat3) {
        let cc = DMat3::from_cols(com * com.x, com * com.y, com * com.z);
        self.mass += mass;
        self.first_moment += com * mass;
        self.about_origin +=
            about_com + (DMat3::from_diagonal(DVec3::splat(com.length_squared())) - cc) * mass;
    }

    pub(crate) fn body(&self, name: &str) -> BodySpec {
        let com = if self.mass > 0.0 {
            self.first_moment / self.mass
        } else {
            DVec3::ZERO
        };
        let cc = DMat3::from_cols(com * com.x, com * com.y, com * com.z);
        let about_com = self.about_origin
            - (DMat3::from_diagonal(DVec3::splat(com.length_squared())) - cc) * self.mass;
        BodySpec {
            name: name.to_owned(),
            mass: self.mass,
            com: com.to_array(),
            inertia: InertiaSpec::from_matrix(about_com),
        }
    }
}

/// A payload: a rigid body fixed to the tool frame, what the tool holds. The dynamics
/// add it to the last link (it enters A, b and g); the figures stay at the tool point.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadSpec {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the tool frame (m); default the tool point.
    #[serde(default)]
    pub com: [f64; 3],
    /// Inertia about the centre of mass in the tool frame (kg·m²); default none (a point
    /// mass).
    #[serde(default)]
    pub inertia: InertiaSpec,
}

/// A rigid transform as URDF writes it: translation (m), then roll, pitch, yaw (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameSpec {
    /// Translation (m).
    #[serde(default)]
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw about the fixed x, y, z axes (rad).
    #[serde(default)]
    pub rpy: [f64; 3],
}

impl FrameSpec {
    /// This frame followed by `o` (given in this frame): where `o` is in this frame's
    /// parent.
    #[must_use]
    pub fn then(&self, o: &Self) -> Self {
        let r = crate::algebra::rotation_from_rpy(self.rpy);
        let xyz = DVec3::from_array(self.xyz) + r * DVec3::from_array(o.xyz);
        Self {
            xyz: xyz.to_array(),
            rpy: crate::algebra::rpy_from_rotation(r * crate::algebra::rotation_from_rpy(o.rpy)),
        }
    }
}

/// Largest |xyz| of a frame offset or centre of mass (m) and |rpy| (rad).
pub const OFFSET: Bounds = Bounds::new(-1e3, 1e3);

/// A link's mass (kg): 0 is allowed on a chain (a link that only carries others).
pub const CHAIN_MASS: Bounds = Bounds::new(0.0, 1e6);

/// Each entry of an inertia tensor (kg·m²).
pub const INERTIA_ENTRY: Bounds = Bounds::new(-1e9, 1e9);

/// Relative slack of the positive-semi-definite and triangle-inequality tests on an
/// inertia tensor: URDFs print inertias to 6–9 digits, so a lamina's izz = ixx + iyy is
/// off by rounding.
pub const INERTIA_SLACK: f64 = 1e-6;

/// Checks that an inertia tensor about the centre of mass is physical: symmetric by
/// construction, positive semi-definite and obeying the triangle inequalities
/// (each principal moment at most the sum of the other two), within [`INERTIA_SLACK`].
pub(crate) fn check_inertia(
    field: &dyn Fn() -> FieldPath,
    i: &InertiaSpec,
) -> Result<DMat3, DesignError> {
    for (name, v) in [
        ("ixx", i.ixx),
        ("ixy", i.ixy),
        ("ixz", i.ixz),
        ("iyy", i.iyy),
        ("iyz", i.iyz),
        ("izz", i.izz),
    ] {
        within(|| field().key(name), v, INERTIA_ENTRY)?;
    }
    let m = i.matrix();
    let na = nalgebra::Matrix3::from_fn(|r, c| m.col(c)[r]);
    let eig = na.symmetric_eigenvalues();
    let scale = eig.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let slack = INERTIA_SLACK * scale;
    let (e0, e1, e2) = (eig[0], eig[1], eig[2]);
    if [e0, e1, e2].iter().any(|&e| e < -slack) {
        return Err(DesignError::Invalid {
            field: field(),
            reason: format!(
                "the inertia tensor is not positive semi-definite (principal moments {}, {}, {} kg·m²)",
                Num(e0),
                Num(e1),
                Num(e2)
            ),
        });
    }
    for (a, b, c) in [(e0, e1, e2), (e1, e2, e0), (e2, e0, e1)] {
        if a > b + c + slack {
            return Err(DesignError::Invalid {
                field: field(),
                reason: format!(
                    "the principal moments {}, {}, {} kg·m² break the triangle inequality \
                     (each must be at most the sum of the other two): no rigid body has them",
                    Num(e0),
                    Num(e1),
                    Num(e2)
                ),
            });
        }
    }
    Ok(m)
}

/// The payload's numbers checked: a mass, a centre of mass and an inertia tensor a body
/// can have (fields `payload.mass`, `payload.com[k]`, `payload.inertia.ixx`, …).
pub(crate) fn check_payload(p: &PayloadSpec) -> Result<PayloadSpec, DesignError> {
    let field = |name: &str| FieldPath::from("payload").key(name);
    within(|| field("mass"), p.mass, CHAIN_MASS)?;
    for (k, &x) in p.com.iter().enumerate() {
        within(|| field("com").index(k), x, OFFSET)?;
    }
    check_inertia(&|| field("inertia"), &p.inertia)?;
    Ok(*p)
}

/// The link a joint moves, with everything fixed to it (lumped links included).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// The link's name (the URDF's).
    #[serde(default)]
    pub name: String,
    /// Mass (kg); 0 for a link that carries nothing.
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    #[serde(default)]
    pub com: [f64; 3],
    /// Inertia about the centre of mass in the link frame (kg·m²).
    #[serde(default)]
    pub inertia: InertiaSpec,
}
