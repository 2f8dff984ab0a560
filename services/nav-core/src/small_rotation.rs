//! Quaternions of the small rotations of one IMU epoch (attitude update,
//! feedback, interpolation to an LDV time) from series instead of libm
//! trigonometry. Exact to double rounding in the range used (tested against
//! nalgebra's closed forms); larger rotations fall back to them.
use crate::types::Vec3;
use nalgebra::{Quaternion, UnitQuaternion};

/// Largest rotation angle (rad) evaluated by series: the first dropped terms
/// are below 1e-20 (a ten-thousandth of the rounding unit).
const SERIES_MAX_RAD: f64 = 1e-2;

/// `(sin(a)/a, cos(a))` from their series in `a2 = a^2`, by multiplications
/// only (the reciprocals are constants), to the `a^8` terms: for
/// `|a| <= SERIES_MAX_RAD` the first dropped terms are below 1e-20.
#[inline]
pub(crate) fn sinc_cos_series(a2: f64) -> (f64, f64) {
    const R: [f64; 8] = [
        1.0 / 6.0,
        1.0 / 20.0,
        1.0 / 42.0,
        1.0 / 72.0,
        1.0 / 2.0,
        1.0 / 12.0,
        1.0 / 30.0,
        1.0 / 56.0,
    ];
    let sinc = 1.0 - a2 * R[0] * (1.0 - a2 * R[1] * (1.0 - a2 * R[2] * (1.0 - a2 * R[3])));
    let cos = 1.0 - a2 * R[4] * (1.0 - a2 * R[5] * (1.0 - a2 * R[6] * (1.0 - a2 * R[7])));
    (sinc, cos)
}

/// `exp` of a rotation vector as a unit quaternion, `[cos(t/2), sin(t/2) r/t]`
/// with `t = |r|`; up to [`SERIES_MAX_RAD`] from the series in `x = t^2/4`,
/// without sqrt or trigonometry.
#[inline]
pub fn quat_exp(r: &Vec3) -> UnitQuaternion<f64> {
    let t2 = r.norm_squared();
    if t2 > SERIES_MAX_RAD * SERIES_MAX_RAD {
        return UnitQuaternion::from_scaled_axis(*r);
    }
    // Half angle u = t/2, u^2 = t^2/4: w = cos(u), sin(u)/t = sinc(u)/2.
    let (sinc, w) = sinc_cos_series(0.25 * t2);
    let s = 0.5 * sinc;
    UnitQuaternion::new_unchecked(Quaternion::new(w, s * r[0], s * r[1], s * r[2]))
}

/// `(sin a, cos a)`; up to [`SERIES_MAX_RAD`] (a mounting misalignment)
/// from their series (first dropped terms below 3e-21), else libm.
#[inline]
pub fn sin_cos_small(a: f64) -> (f64, f64) {
    if a.abs() > SERIES_MAX_RAD {
        return a.sin_cos();
    }
    let (sinc, cos) = sinc_cos_series(a * a);
    (a * sinc, cos)
}

/// Spherical interpolation `q0 (q0^-1 q1)^alpha` along the shorter arc.
/// For the rotation between two IMU epochs (up to [`SERIES_MAX_RAD`]) the
/// logarithm comes from the series of `asin(x)/x` and the power from
/// [`quat_exp`]: unlike nalgebra's `slerp`, whose `sqrt(1 - cos^2)` and
/// `acos` near 1 lose digits at such small angles (measured: norm errors
/// 1.4e-9 at 1e-4 rad, against 3e-16 here), this stays unit to rounding.
pub fn slerp(
    q0: &UnitQuaternion<f64>,
    q1: &UnitQuaternion<f64>,
    alpha: f64,
) -> UnitQuaternion<f64> {
    let mut d = q0.inverse() * q1;
    if d.w < 0.0 {
        d = UnitQuaternion::new_unchecked(-d.into_inner());
    }
    let v = d.imag();
    // |v| = sin(theta/2); w >= 0 so theta/2 = asin(|v|).
    let s2 = v.norm_squared();
    if s2 > 0.25 * SERIES_MAX_RAD * SERIES_MAX_RAD {
        return q0.slerp(q1, alpha);
    }
    // theta / |v| = 2 asin(x)/x, x = |v|: 2 (1 + x^2/6 + 3x^4/40 + 5x^6/112 + 35x^8/1152).
    const C: [f64; 4] = [1.0 / 6.0, 9.0 / 20.0, 25.0 / 42.0, 49.0 / 72.0];
    let f = 2.0 * (1.0 + s2 * C[0] * (1.0 + s2 * C[1] * (1.0 + s2 * C[2] * (1.0 + s2 * C[3]))));
    q0 * quat_exp(&(v * (alpha * f)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, tol: f64) -> bool {
        (a.coords - b.coords).norm() <= tol || (a.coords + b.coords).norm() <= tol
    }

    proptest! {
        #[test]
        fn small_rotation_quaternion_equals_closed_form(
            x in -6e-3f64..6e-3, y in -6e-3f64..6e-3, z in -6e-3f64..6e-3,
        ) {
            let r = Vec3::new(x, y, z);
            let a = quat_exp(&r);
            prop_assert!(close(&a, &UnitQuaternion::from_scaled_axis(r), 4.0 * f64::EPSILON));
            prop_assert!((a.norm() - 1.0).abs() <= 2.0 * f64::EPSILON);
        }

        #[test]
        fn slerp_equals_interpolated_rotation_vector(
            e in prop::array::uniform3(-3.0f64..3.0),
            d in prop::array::uniform3(-5e-3f64..5e-3),
            alpha in 0.0f64..1.0,
        ) {
            let q0 = UnitQuaternion::from_euler_angles(e[0], e[1] / 2.0, e[2]);
            let r = Vec3::new(d[0], d[1], d[2]);
            let q1 = q0 * UnitQuaternion::from_scaled_axis(r);
            let s = slerp(&q0, &q1, alpha);
            // Reference: the rotation vector between them, scaled (atan2-based log).
            let want = q0 * UnitQuaternion::from_scaled_axis((q0.inverse() * q1).scaled_axis() * alpha);
            prop_assert!(close(&s, &want, 8.0 * f64::EPSILON), "{s:?} vs {want:?}");
            prop_assert!((s.norm() - 1.0).abs() <= 4.0 * f64::EPSILON);
            prop_assert!(close(&slerp(&q0, &q1, 0.0), &q0, 4.0 * f64::EPSILON));
            prop_assert!(close(&slerp(&q0, &q1, 1.0), &q1, 8.0 * f64::EPSILON));
        }
    }

    proptest! {
        #[test]
        fn small_sin_cos_equals_libm(a in -2e-2f64..2e-2) {
            let (s, c) = sin_cos_small(a);
            prop_assert!((s - a.sin()).abs() <= 2.0 * f64::EPSILON * a.abs().max(1e-300));
            prop_assert!((c - a.cos()).abs() <= 2.0 * f64::EPSILON);
        }
    }

    #[test]
    fn large_rotations_fall_back_to_nalgebra() {
        let r = Vec3::new(0.3, -0.2, 0.1);
        assert_eq!(quat_exp(&r), UnitQuaternion::from_scaled_axis(r));
        assert_eq!(quat_exp(&Vec3::zeros()), UnitQuaternion::identity());
        let q0 = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
        let q1 = UnitQuaternion::from_euler_angles(0.4, -0.2, 1.3);
        assert_eq!(slerp(&q0, &q1, 0.3), q0.slerp(&q1, 0.3));
        // The same rotation with the opposite sign interpolates the short way.
        let q1n = UnitQuaternion::new_unchecked(
            -(q0 * quat_exp(&Vec3::new(1e-3, 0.0, 0.0))).into_inner(),
        );
        assert!(close(
            &slerp(&q0, &q1n, 0.5),
            &(q0 * quat_exp(&Vec3::new(5e-4, 0.0, 0.0))),
            4.0 * f64::EPSILON
        ));
    }
}
