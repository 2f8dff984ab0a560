//! The squat's input of the realistic model, eq. (L.3b): the acceleration of
//! O_g from the IMU's, `accel_of_og_m`, against the second derivative of a
//! rigid body's positions: O_g on a circle, the body turning with the path
//! at a constant rate, rolled by a fixed angle, the IMU at a lever arm.
use nav_core::ldv_meas::accel_of_og_m;
use nav_core::rotation::{rot_y, rot_z};
use nav_core::{Mat3, Vec3};

#[test]
fn og_acceleration_is_the_imu_acceleration_less_the_centripetal_part() {
    let (radius_m, w_rad_s) = (40.0, 0.3);
    let l_bg_m = Vec3::new(0.3, 1.2, -0.4);
    for roll in [0.0f64, 0.04] {
        // m to n (ENU, level): the path's heading, then the roll about the
        // forward axis; the body rate in m axes is constant.
        let c_nm = |t: f64| -> Mat3 { rot_z(w_rad_s * t) * rot_y(roll) };
        let w_em_m = rot_y(roll).transpose() * Vec3::new(0.0, 0.0, w_rad_s);
        let p_g = |t: f64| radius_m * Vec3::new((w_rad_s * t).cos(), (w_rad_s * t).sin(), 0.0);
        let p_b = |t: f64| p_g(t) + c_nm(t) * l_bg_m;
        let (t, h) = (2.0, 1e-3);
        let acc = |p: &dyn Fn(f64) -> Vec3| (p(t + h) - 2.0 * p(t) + p(t - h)) / (h * h);
        let c_mn = c_nm(t).transpose();
        let (a_b_m, a_g_m) = (c_mn * acc(&p_b), c_mn * acc(&p_g));
        let got = accel_of_og_m(&a_b_m, &w_em_m, &l_bg_m);
        assert!((got - a_g_m).norm() < 1e-5, "roll {roll}: {got} vs {a_g_m}");
        // The IMU's own forward acceleration differs from O_g's by
        // `-w_z^2 l_y` in the turn: what (L.3b) takes out.
        assert!(
            (a_b_m - a_g_m).norm() > 0.05,
            "the case must exercise the lever arm"
        );
    }
}
