//! Spatial vectors in the root frame (Featherstone, *Rigid Body Dynamics Algorithms*, ch. 2),
//! with glam's `DVec3` and `DMat3` as their 3-D parts.
//!
//! Every spatial quantity here is expressed in the root frame with its reference point at the
//! root's origin (Plücker coordinates): a motion vector is (ω, v_O), v_O the velocity of the
//! body point that is at the origin at this instant; a force vector is (n_O, f), n_O the moment
//! about the origin. Expressing everything at one fixed point makes a joint's motion
//! subspace S_i constant along the chain, so the recursions below need no transforms.

use glam::{DMat3, DVec3};

/// A spatial motion vector (ω, v_O): rad/s and m/s (or their rates, or a joint axis).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Angular part ω (rad/s).
    pub angular: DVec3,
    /// Linear part v_O, the velocity of the body point at the origin (m/s).
    pub linear: DVec3,
}

/// A spatial force vector (n_O, f): moment about the origin (N·m) and force (N).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    /// Moment about the origin n_O (N·m).
    pub moment: DVec3,
    /// Force f (N).
    pub force: DVec3,
}

impl Motion {
    /// The motion subspace of a revolute joint with unit axis `axis` through `point`
    /// (root frame): (z, p × z).
    #[must_use]
    pub fn revolute(axis: DVec3, point: DVec3) -> Self {
        Self {
            angular: axis,
            linear: point.cross(axis),
        }
    }

    /// The motion subspace of a prismatic joint along the unit axis `axis`: (0, z).
    #[must_use]
    pub fn prismatic(axis: DVec3) -> Self {
        Self {
            angular: DVec3::ZERO,
            linear: axis,
        }
    }

    /// The spatial cross product of two motions, self × other:
    /// (ω₁ × ω₂, ω₁ × v₂ + v₁ × ω₂).
    #[must_use]
    #[inline]
    pub fn cross(self, other: Self) -> Self {
        Self {
            angular: self.angular.cross(other.angular),
            linear: self.angular.cross(other.linear) + self.linear.cross(other.angular),
        }
    }

    /// The velocity (or acceleration part) of the point `point` of a body moving with this
    /// twist: v_O + ω × p (m/s).
    #[must_use]
    #[inline]
    pub fn at_point(self, point: DVec3) -> DVec3 {
        self.linear + self.angular.cross(point)
    }

    /// self · scale.
    #[must_use]
    #[inline]
    pub fn scaled(self, scale: f64) -> Self {
        Self {
            angular: self.angular * scale,
            linear: self.linear * scale,
        }
    }
}

impl Force {
    /// The power pairing f · m = n_O · ω + f · v_O (W for a velocity, N·m for a joint axis).
    #[must_use]
    #[inline]
    pub fn dot(self, m: Motion) -> f64 {
        // Two partial sums over alternate entries of the six (moment then force, as stored),
        // so that the compiler pairs the products in two-wide vector registers.
        let (n, f, w, v) = (self.moment, self.force, m.angular, m.linear);
        let even = n.x * w.x + n.z * w.z + f.y * v.y;
        let odd = n.y * w.y + f.x * v.x + f.z * v.z;
        even + odd
    }
}

/// The spatial inertia of a body or of a composite of bodies, about the root's origin:
/// mass M (kg), first moment h = Σ m c (kg·m) and rotational inertia about the origin
/// I_O = Σ (I_c + m (|c|² 1 − c cᵀ)) (kg·m²). Ten numbers, the same as Featherstone's
/// 6 × 6 matrix [[I_O, h×], [h×ᵀ, M 1]], and they add for a composite body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass M (kg).
    pub mass: f64,
    /// First moment of mass about the origin, h = M c (kg·m).
    pub first_moment: DVec3,
    /// Rotational inertia about the origin, I_O (kg·m²).
    pub rotational: DMat3,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::ZERO
    }
}

impl Inertia {
    /// No mass.
    pub const ZERO: Self = Self {
        mass: 0.0,
        first_moment: DVec3::ZERO,
        rotational: DMat3::ZERO,
    };

    /// A body of mass `mass` (kg) with centre of mass `com` and rotational inertia
    /// `about_com` about it (both in the root frame).
    #[must_use]
    pub fn of_body(mass: f64, com: DVec3, about_com: DMat3) -> Self {
        // Parallel axes: I_O = I_c + m (|c|² 1 − c cᵀ).
        let cc = DMat3::from_cols(com * com.x, com * com.y, com * com.z);
        Self {
            mass,
            first_moment: com * mass,
            rotational: about_com
                + (DMat3::from_diagonal(DVec3::splat(com.length_squared())) - cc) * mass,
        }
    }

    /// The momentum of the body moving with `m`: f = M v_O + ω × h, n_O = I_O ω + h × v_O.
    #[must_use]
    #[inline]
    pub fn apply(&self, m: Motion) -> Force {
        Force {
            moment: self.rotational * m.angular + self.first_moment.cross(m.linear),
            force: m.linear * self.mass + m.angular.cross(self.first_moment),
        }
    }
}

impl std::ops::Add for Inertia {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            mass: self.mass + o.mass,
            first_moment: self.first_moment + o.first_moment,
            rotational: self.rotational + o.rotational,
        }
    }
}

impl std::ops::AddAssign for Inertia {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

/// A rotation from URDF roll, pitch and yaw (rad): R = Rz(yaw) · Ry(pitch) · Rx(roll), the
/// convention of the URDF specification (fixed axes x, y, z in that order).
#[must_use]
pub fn rotation_from_rpy(rpy: [f64; 3]) -> DMat3 {
    DMat3::from_rotation_z(rpy[2]) * DMat3::from_rotation_y(rpy[1]) * DMat3::from_rotation_x(rpy[0])
}

/// Roll, pitch, yaw of a rotation (the inverse of [`rotation_from_rpy`]).
#[must_use]
pub fn rpy_from_rotation(r: DMat3) -> [f64; 3] {
    // R = Rz(y) Ry(p) Rx(r): R[2][0] = −sin p, R[2][1] = cos p sin r, R[2][2] = cos p cos r,
    // R[1][0] = sin y cos p, R[0][0] = cos y cos p (row, column).
    let m = |row: usize, col: usize| r.col(col)[row];
    let pitch = (-m(2, 0)).clamp(-1.0, 1.0).asin();
    if m(2, 0).abs() < 1.0 - 1e-12 {
        [m(2, 1).atan2(m(2, 2)), pitch, m(1, 0).atan2(m(0, 0))]
    } else {
        // Gimbal lock: roll and yaw turn about the same axis; put it all in yaw.
        [0.0, pitch, (-m(0, 1)).atan2(m(1, 1))]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-12
    }

    #[test]
    fn momentum_of_a_point_mass_is_m_v_and_its_moment() {
        // A 2 kg point at c moving with the twist (ω, v_O): its velocity is v_O + ω × c.
        let c = DVec3::new(0.3, -0.2, 0.5);
        let body = Inertia::of_body(2.0, c, DMat3::ZERO);
        let m = Motion {
            angular: DVec3::new(0.1, 0.7, -0.4),
            linear: DVec3::new(1.0, 2.0, -1.5),
        };
        let vc = m.at_point(c);
        let f = body.apply(m);
        assert!(close(f.force, vc * 2.0));
        assert!(close(f.moment, c.cross(vc * 2.0)));
        // Kinetic energy ½ m·I m equals ½ m |v_c|².
        assert!((0.5 * f.dot(m) - 0.5 * 2.0 * vc.length_squared()).abs() < 1e-12);
    }

    #[test]
    fn cross_product_is_the_derivative_of_a_moving_axis() {
        // An axis S carried by a body turning with twist v changes at the rate v × S.
        let v = Motion::revolute(DVec3::Z, DVec3::new(0.2, 0.1, 0.0));
        let s = Motion::revolute(DVec3::X, DVec3::new(1.0, 0.5, 0.3));
        let dt = 1e-7;
        let rot = DMat3::from_axis_angle(DVec3::Z, dt);
        let turn = |p: DVec3| rot * (p - DVec3::new(0.2, 0.1, 0.0)) + DVec3::new(0.2, 0.1, 0.0);
        let moved = Motion::revolute(rot * DVec3::X, turn(DVec3::new(1.0, 0.5, 0.3)));
        let rate = v.cross(s);
        assert!(((moved.angular - s.angular) / dt - rate.angular).length() < 1e-6);
        assert!(((moved.linear - s.linear) / dt - rate.linear).length() < 1e-6);
    }

    #[test]
    fn rpy_follows_the_urdf_convention() {
        // Yaw alone turns x into y; roll alone turns y into z.
        assert!(close(
            rotation_from_rpy([0.0, 0.0, std::f64::consts::FRAC_PI_2]) * DVec3::X,
            DVec3::Y
        ));
        assert!(close(
            rotation_from_rpy([std::f64::consts::FRAC_PI_2, 0.0, 0.0]) * DVec3::Y,
            DVec3::Z
        ));
        // Fixed axes x then y then z: R = Rz Ry Rx.
        let (r, p, y) = (0.3, -0.7, 1.1);
        let want =
            DMat3::from_rotation_z(y) * DMat3::from_rotation_y(p) * DMat3::from_rotation_x(r);
        assert!((rotation_from_rpy([r, p, y]) - want).abs_diff_eq(DMat3::ZERO, 1e-15));
    }
}
