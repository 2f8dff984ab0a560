//! Rotations: elementary matrices, Euler angles (PSINS convention), skew
//! matrices and rotation vectors.
//!
//! `c_nb = Rz(yaw) * Rx(pitch) * Ry(roll)` (docs/conventions.md, eq. (C.1)).
use crate::types::{Mat3, Vec3};
use nalgebra::UnitQuaternion;

/// Euler angles of a frame relative to n (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Euler {
    /// Roll about the forward axis, right side down positive.
    pub roll: f64,
    /// Pitch about the right axis, nose up positive.
    pub pitch: f64,
    /// Yaw about Up, counter-clockwise positive, 0 = North (heading = -yaw).
    pub yaw: f64,
}

impl Euler {
    /// From degrees.
    pub fn from_deg(roll: f64, pitch: f64, yaw: f64) -> Self {
        Self {
            roll: roll.to_radians(),
            pitch: pitch.to_radians(),
            yaw: yaw.to_radians(),
        }
    }
}

/// Skew-symmetric matrix: `skew(a) * b == a.cross(&b)`.
#[inline]
pub fn skew(a: &Vec3) -> Mat3 {
    Mat3::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

/// The vector of a skew-symmetric matrix (inverse of [`skew`] on its antisymmetric part).
#[inline]
pub fn vee(m: &Mat3) -> Vec3 {
    Vec3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// Active rotation about x by `a` rad.
#[inline]
pub fn rot_x(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Active rotation about y by `a` rad.
#[inline]
pub fn rot_y(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Active rotation about z by `a` rad.
#[inline]
pub fn rot_z(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `c_nb` from Euler angles, eq. (C.1).
pub fn c_nb_from_euler(e: &Euler) -> Mat3 {
    rot_z(e.yaw) * rot_x(e.pitch) * rot_y(e.roll)
}

/// Euler angles from `c_nb`, the inverse of eq. (C.1):
/// pitch = asin(C32), roll = atan2(-C31, C33), yaw = atan2(-C12, C22).
pub fn euler_from_c_nb(c: &Mat3) -> Euler {
    Euler {
        pitch: c[(2, 1)].clamp(-1.0, 1.0).asin(),
        roll: (-c[(2, 0)]).atan2(c[(2, 2)]),
        yaw: (-c[(0, 1)]).atan2(c[(1, 1)]),
    }
}

/// Quaternion `q_nb` from Euler angles.
pub fn q_nb_from_euler(e: &Euler) -> UnitQuaternion<f64> {
    UnitQuaternion::from_matrix(&c_nb_from_euler(e))
}

/// LDV mounting misalignment as an exact rotation, eq. (C.2):
/// `c_mb = Rz(phi_z) * Rx(phi_x)` maps b axes to m axes. To first order
/// `c_bm = c_mb^T = I - [phi x]` with `phi = (phi_x, 0, phi_z)`, which is the
/// paper's `C_m^b` (its eq. (12) signs follow from it; see docs/filter.md).
pub fn c_mb_from_misalignment(phi_x: f64, phi_z: f64) -> Mat3 {
    rot_z(phi_z) * rot_x(phi_x)
}

/// Rotation matrix of a rotation vector (Rodrigues), `exp([r x])`.
pub fn rotvec_to_mat(r: &Vec3) -> Mat3 {
    UnitQuaternion::from_scaled_axis(*r)
        .to_rotation_matrix()
        .into_inner()
}

/// Rotation vector of a rotation matrix, `log(c)` (angle below pi).
pub fn mat_to_rotvec(c: &Mat3) -> Vec3 {
    UnitQuaternion::from_matrix(c).scaled_axis()
}

/// Wrap an angle to (-pi, pi].
pub fn wrap_pi(a: f64) -> f64 {
    let mut x = a % std::f64::consts::TAU;
    if x > std::f64::consts::PI {
        x -= std::f64::consts::TAU;
    } else if x <= -std::f64::consts::PI {
        x += std::f64::consts::TAU;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn yaw_zero_points_north_and_ccw_positive() {
        // Forward axis (b y) with yaw 0 points North.
        let c = c_nb_from_euler(&Euler::default());
        assert!((c * Vec3::y() - Vec3::y()).norm() < 1e-15);
        // Yaw +90 deg (CCW from above): forward points West.
        let c = c_nb_from_euler(&Euler::from_deg(0.0, 0.0, 90.0));
        assert!((c * Vec3::y() - Vec3::new(-1.0, 0.0, 0.0)).norm() < 1e-15);
        // Pitch up: forward gains an Up component.
        let c = c_nb_from_euler(&Euler::from_deg(0.0, 10.0, 0.0));
        assert!((c * Vec3::y()).z > 0.17);
        // Roll positive = right side down: the right axis gains a Down component.
        let c = c_nb_from_euler(&Euler::from_deg(10.0, 0.0, 0.0));
        assert!((c * Vec3::x()).z < -0.17);
    }

    proptest! {
        #[test]
        fn euler_round_trip(r in -3.1f64..3.1, p in -1.5f64..1.5, y in -3.1f64..3.1) {
            let e = Euler { roll: r, pitch: p, yaw: y };
            let back = euler_from_c_nb(&c_nb_from_euler(&e));
            prop_assert!((back.roll - r).abs() < 1e-9);
            prop_assert!((back.pitch - p).abs() < 1e-9);
            prop_assert!((back.yaw - y).abs() < 1e-9);
        }

        #[test]
        fn skew_is_cross(a in prop::array::uniform3(-10.0f64..10.0), b in prop::array::uniform3(-10.0f64..10.0)) {
            let a = Vec3::from(a);
            let b = Vec3::from(b);
            prop_assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-12);
            prop_assert!((vee(&skew(&a)) - a).norm() < 1e-15);
        }

        #[test]
        fn rotvec_round_trip(r in prop::array::uniform3(-1.0f64..1.0)) {
            let r = Vec3::from(r);
            prop_assert!((mat_to_rotvec(&rotvec_to_mat(&r)) - r).norm() < 1e-12);
        }
    }
}
