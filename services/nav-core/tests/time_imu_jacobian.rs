//! The columns that `ldv_jacobian.rs` cannot reach through `measure`:
//! the delay and clock-rate columns (L.19), against central differences of
//! the residual in the time it is evaluated at (the SINS taken from the
//! epoch history over the INS window, the reading held), and the IMU
//! states' coupling (L.22), against one strapdown epoch run with and without
//! the IMU error.
use nav_core::calib::LdvCalibration;
use nav_core::history::{History, InsWindow};
use nav_core::idx;
use nav_core::imu_scale::ImuScale;
use nav_core::ldv_filter::LdvFilterConfig;
use nav_core::ldv_meas::{measure, misalignment, set_time_columns, MeasInput};
use nav_core::mech::Strapdown;
use nav_core::rotation::{c_nb_from_euler, mat_to_rotvec, Euler};
use nav_core::small_rotation::quat_exp;
use nav_core::{Geodetic, ImuIncrement, Mat3, NavState, Vec3};

mod common;

/// A car speeding up along a curve whose yaw rate grows linearly:
/// `v_n = (0.3 + 0.5 t, 8 + 2 t, 0.05)`, yaw rate `0.2 + 0.1 t`.
fn history() -> History {
    let dt = 0.005;
    let yaw = |t: f64| 0.2 * t + 0.05 * t * t;
    let state = |t: f64| NavState {
        t_s: t,
        q_nb: quat_exp(&Vec3::new(0.0, 0.0, yaw(t))),
        v_n: Vec3::new(0.3 + 0.5 * t, 8.0 + 2.0 * t, 0.05),
        pos: Geodetic::from_deg(28.2, 112.9, 50.0),
    };
    let mut h = History::new(&state(0.0));
    for k in 1..=100 {
        let t = k as f64 * dt;
        h.push(&state(t), &Vec3::new(0.0, 0.0, yaw(t) - yaw(t - dt)));
    }
    h
}

/// The measurement's input from a window of the epoch history (no Earth
/// rate, no car-state accelerations: the time columns only).
fn meas_input(w: &InsWindow, y: f64) -> MeasInput {
    MeasInput {
        c_nb: w.q_nb.to_rotation_matrix().into_inner(),
        v_n: w.v_n,
        w_eb_b: w.w_ib_b,
        w_ie_n: Vec3::zeros(),
        reading_mps: y,
        accel_fwd_mps2: 0.0,
        accel_lat_lp_mps2: [0.0; 4],
        accel_fwd_lp_mps2: [0.0; 2],
        pitch_resid_rad: 0.0,
    }
}

fn residual(h: &History, tau: f64, half: f64, y: f64, cal: &LdvCalibration) -> (Vec3, Mat3) {
    let w = h.window(tau, half).unwrap();
    let m = measure(&meas_input(&w, y), cal, &LdvFilterConfig::default().meas);
    (m.z, m.c_nm)
}

#[test]
fn delay_and_clock_rate_columns_match_finite_differences() {
    let h = history();
    let cal = common::jacobian_cal();
    let opt = LdvFilterConfig::default().meas;
    let (tau, half, y, dt_ref) = (0.25, 0.02, 9.0, 120.0);
    // Analytic columns at tau.
    let w = h.window(tau, half).unwrap();
    let mut m = measure(&meas_input(&w, y), &cal, &opt);
    let mis = misalignment(cal.phi_x, cal.phi_z, opt.exact_rotation);
    set_time_columns(&mut m, &w.acc_n, &(mis[3] * w.w_dot_b), dt_ref);
    // Numerical: the forward row (m axes) of dZ/dtau, the reading held.
    let eps = 1e-3;
    let (zp, _) = residual(&h, tau + eps, half, y, &cal);
    let (zm, _) = residual(&h, tau - eps, half, y, &cal);
    let dz_m = m.c_nm.transpose() * (zp - zm) / (2.0 * eps);
    let num = m.c_nm.column(1) * dz_m[1];
    let col = m.h.column(idx::DELAY).into_owned();
    let err = (col - num).norm() / num.norm();
    println!("delay column {col:?} vs numerical {num:?}: relative {err:.1e}");
    assert!(num.norm() > 1.0, "the drive must accelerate: {num:?}");
    assert!(err < 1e-4, "delay column off by {err:.1e}");
    let rate = m.h.column(idx::CLOCK_RATE).into_owned();
    assert!((rate - col * dt_ref).norm() <= 1e-12 * rate.norm());
    // The lateral and vertical rows do not move with the reading's time:
    // the column has no component there.
    let c_m = m.c_nm.transpose() * col;
    assert!(c_m[0].abs() < 1e-12 && c_m[2].abs() < 1e-12);
}

/// `phi` of the convention `c_computed = (I - [phi x]) c_true`.
fn phi_between(c_comp: &Mat3, c_true: &Mat3) -> Vec3 {
    -mat_to_rotvec(&(c_comp * c_true.transpose()))
}

#[test]
fn imu_state_coupling_matches_one_strapdown_epoch() {
    let c_nb = c_nb_from_euler(&Euler::from_deg(2.0, -1.5, 40.0));
    let start = NavState {
        t_s: 0.0,
        q_nb: nalgebra::UnitQuaternion::from_matrix(&c_nb),
        v_n: Vec3::new(3.0, 9.0, 0.1),
        pos: Geodetic::from_deg(28.2, 112.9, 50.0),
    };
    let dt = 0.005;
    // A turning, accelerating, braking-sideways epoch.
    let inc = ImuIncrement {
        t_s: dt,
        dt_s: dt,
        d_theta_b: Vec3::new(0.0004, -0.0003, 0.0025),
        d_v_b: Vec3::new(0.012, 0.009, 9.79 * dt),
    };
    // Two epochs from the same start, the first clean (so the two-sample
    // terms see the same history), the second with `second`.
    let run = |second: &ImuIncrement| {
        let mut sd = Strapdown::new(start);
        sd.update(&ImuIncrement { t_s: dt, ..inc });
        sd.update(&ImuIncrement {
            t_s: 2.0 * dt,
            ..*second
        });
        *sd.state()
    };
    let clean = run(&inc);
    // The coupling at the attitude the second epoch starts from (as the
    // navigator takes it: the state before the update).
    let mut sd = Strapdown::new(start);
    sd.update(&ImuIncrement { t_s: dt, ..inc });
    let b = ImuScale::coupling(&sd.state().c_nb(), &inc);
    for k in 0..idx::N_IMU_SF {
        // A residual error delta in state k: the IMU reads the truth with
        // it (`correct` with -delta applies it, to first order).
        let delta = 1e-3;
        let mut e = ImuScale::default();
        e.x[k] = -delta;
        let bad = run(&e.correct(&inc));
        let phi = phi_between(&bad.c_nb(), &clean.c_nb());
        let dv = bad.v_n - clean.v_n;
        let num: Vec<f64> = phi.iter().chain(dv.iter()).map(|x| x / delta).collect();
        let ana: Vec<f64> = (0..6).map(|r| b[(r, k)]).collect();
        let scale = ana.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let off =
            |r: std::ops::Range<usize>| r.map(|i| (num[i] - ana[i]).abs()).fold(0.0, f64::max);
        // A gyro error also turns this epoch's velocity increment by half
        // its angle ((M.2)'s rotation term): a second-order term, at most
        // |dtheta| |dv| per unit error, that (L.22) leaves to the next
        // epochs' `phi x f` of the transition.
        let second = inc.d_theta_b.norm() * inc.d_v_b.norm();
        println!(
            "IMU state {k}: coupling column max {scale:.2e}; attitude off {:.1e}, velocity off {:.1e} (second-order bound {second:.1e})",
            off(0..3),
            off(3..6)
        );
        assert!(scale > 0.0, "state {k} has no coupling in this epoch");
        // The rotation vector's own Jacobian (and the coning term) differ
        // from the identity by O(|dtheta|): the same second order.
        let th = inc.d_theta_b.norm();
        assert!(
            off(0..3) < (1e-3 + 2.0 * th) * scale,
            "IMU state {k}: attitude coupling off"
        );
        assert!(
            off(3..6) < 1e-3 * scale + second,
            "IMU state {k}: velocity coupling off"
        );
    }
}
