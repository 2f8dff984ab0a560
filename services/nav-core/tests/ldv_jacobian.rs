//! Every column of the LDV/NHC measurement Jacobian against central finite
//! differences of the nonlinear measurement function, for both models, exact
//! and small-angle misalignment, with and without the car states.
use nalgebra::SVector;
use nav_core::calib::{LdvCalibration, LdvModelKind};
use nav_core::idx::{self, at};
use nav_core::ldv_meas::{measure, misalignment, MeasInput, MeasOptions};
use nav_core::rotation::{c_nb_from_euler, rotvec_to_mat, Euler};
use nav_core::{earth, Vec3};

mod common;

type X = SVector<f64, { idx::N }>;

struct Truth {
    c_nb: nav_core::Mat3,
    w_eb_b: Vec3,
    w_ie_n: Vec3,
    cal: LdvCalibration,
    v_n: Vec3,
    y: f64,
}

fn truth(opt: &MeasOptions) -> Truth {
    let cal = LdvCalibration {
        slip: if opt.slip_state {
            0.2f64.to_radians()
        } else {
            0.0
        },
        pitch_c: if opt.pitch_state {
            0.3f64.to_radians()
        } else {
            0.0
        },
        slip_mid: if opt.car_states { 1.2e-3 } else { 0.0 },
        slip_slow: if opt.car_states { -4e-4 } else { 0.0 },
        pitch_mid: if opt.car_states { 4e-4 } else { 0.0 },
        pitch_slow: if opt.car_states { -2e-4 } else { 0.0 },
        roll_axis: if opt.car_states { 0.3 } else { 0.0 },
        pitch_centre: if opt.car_states { 1.1 } else { 0.0 },
        roll_gain: if opt.car_states { 0.01 } else { 0.0 },
        roll_axis_right: if opt.car_states { 0.02 } else { 0.0 },
        pitch_centre_below: if opt.car_states { 0.25 } else { 0.0 },
        slip_dist: if opt.car_states {
            [7e-4, -5e-4]
        } else {
            [0.0; 2]
        },
        ..common::jacobian_cal()
    };
    let c_nb = c_nb_from_euler(&Euler::from_deg(1.5, -2.0, 35.0));
    let w_ie_n = earth::w_ie_n(28.2f64.to_radians());
    let w_eb_b = Vec3::new(0.03, -0.05, 0.28);
    // A consistent truth: choose the reading, then the SINS velocity the model implies.
    let y = 12.3;
    let m = measure(
        &MeasInput {
            c_nb,
            v_n: Vec3::zeros(),
            w_eb_b,
            w_ie_n,
            reading_mps: y,
            accel_fwd_mps2: 0.8,
            accel_lat_lp_mps2: [-1.3, 0.7, 0.4, -0.9],
            accel_fwd_lp_mps2: [0.5, 0.2],
            pitch_resid_rad: 3e-3,
        },
        &cal,
        opt,
    );
    Truth {
        c_nb,
        w_eb_b,
        w_ie_n,
        cal,
        v_n: -m.z,
        y,
    }
}

/// Z for an error state dx: computed = truth perturbed as the error states define.
fn z_of(t: &Truth, dx: &X, opt: &MeasOptions) -> Vec3 {
    let phi: Vec3 = dx.fixed_rows::<3>(at(idx::PHI)).into_owned();
    let c_nb = rotvec_to_mat(&-phi) * t.c_nb;
    let eps: Vec3 = dx.fixed_rows::<3>(at(idx::BG)).into_owned();
    // Computed w_eb = (true w_ib + eps) - computed c_bn w_ie.
    let w_eb_b = t.w_eb_b + t.c_nb.transpose() * t.w_ie_n + eps - c_nb.transpose() * t.w_ie_n;
    let mut cal = t.cal;
    cal.phi_x -= dx[idx::MIS_X];
    cal.phi_z -= dx[idx::MIS_Z];
    cal.dk -= dx[idx::DK];
    cal.l_bg_m -= dx.fixed_rows::<3>(at(idx::L_BG));
    cal.l_mg_x -= dx[idx::L_MG_X];
    cal.l_mg_z -= dx[idx::L_MG_Z];
    cal.slip -= dx[idx::SLIP];
    cal.pitch_c -= dx[idx::PITCH_C];
    cal.slip_mid -= dx[idx::SLIP_MID];
    cal.slip_slow -= dx[idx::SLIP_SLOW];
    cal.roll_axis -= dx[idx::ROLL_AXIS];
    cal.pitch_centre -= dx[idx::PITCH_CTR];
    cal.roll_gain -= dx[idx::ROLL_GAIN];
    cal.roll_axis_right -= dx[idx::ROLL_AXIS_Y];
    cal.pitch_centre_below -= dx[idx::PITCH_DEPTH];
    for (k, i) in idx::SLIP_DIST.enumerate() {
        cal.slip_dist[k] -= dx[i];
    }
    cal.pitch_mid -= dx[idx::PITCH_MID];
    cal.pitch_slow -= dx[idx::PITCH_SLOW];
    let v_n = t.v_n + dx.fixed_rows::<3>(at(idx::VEL));
    measure(
        &MeasInput {
            c_nb,
            v_n,
            w_eb_b,
            w_ie_n: t.w_ie_n,
            reading_mps: t.y,
            accel_fwd_mps2: 0.8,
            accel_lat_lp_mps2: [-1.3, 0.7, 0.4, -0.9],
            accel_fwd_lp_mps2: [0.5, 0.2],
            pitch_resid_rad: 3e-3,
        },
        &cal,
        opt,
    )
    .z
}

fn check(opt: MeasOptions) {
    let t = truth(&opt);
    assert!(
        z_of(&t, &X::zeros(), &opt).norm() < 1e-12,
        "truth not consistent"
    );
    let m = measure(
        &MeasInput {
            c_nb: t.c_nb,
            v_n: t.v_n,
            w_eb_b: t.w_eb_b,
            w_ie_n: t.w_ie_n,
            reading_mps: t.y,
            accel_fwd_mps2: 0.8,
            accel_lat_lp_mps2: [-1.3, 0.7, 0.4, -0.9],
            accel_fwd_lp_mps2: [0.5, 0.2],
            pitch_resid_rad: 3e-3,
        },
        &t.cal,
        &opt,
    );
    for j in 0..idx::N {
        let h = match j {
            _ if idx::POS.contains(&j) => 1e-7,
            _ if idx::BG.contains(&j) => 1e-6,
            _ => 1e-6,
        };
        let mut e = X::zeros();
        e[j] = h;
        let fd = (z_of(&t, &e, &opt) - z_of(&t, &-e, &opt)) / (2.0 * h);
        let an: Vec3 = m.h.column(j).into_owned();
        let scale = fd.norm().max(an.norm()).max(1e-9);
        let rel = (fd - an).norm() / scale;
        assert!(
            rel < 1e-6,
            "{opt:?}: column {j}: analytic {an:?} vs FD {fd:?} (rel {rel:.2e})"
        );
    }
}

#[test]
fn jacobian_carrier_centre_exact() {
    check(MeasOptions {
        model: LdvModelKind::CarrierCentre,
        exact_rotation: true,
        slip_state: false,
        pitch_state: false,
        car_states: false,
    });
}

#[test]
fn jacobian_carrier_centre_exact_with_slip() {
    check(MeasOptions {
        model: LdvModelKind::CarrierCentre,
        exact_rotation: true,
        slip_state: true,
        pitch_state: false,
        car_states: false,
    });
}

#[test]
fn jacobian_carrier_centre_exact_with_slip_and_pitch() {
    check(MeasOptions {
        model: LdvModelKind::CarrierCentre,
        exact_rotation: true,
        slip_state: true,
        pitch_state: true,
        car_states: false,
    });
}

#[test]
fn jacobian_carrier_centre_exact_with_all_car_states() {
    check(MeasOptions {
        model: LdvModelKind::CarrierCentre,
        exact_rotation: true,
        slip_state: true,
        pitch_state: true,
        car_states: true,
    });
}

#[test]
fn jacobian_carrier_centre_small_angle() {
    check(MeasOptions {
        model: LdvModelKind::CarrierCentre,
        exact_rotation: false,
        slip_state: false,
        pitch_state: false,
        car_states: false,
    });
}

#[test]
fn jacobian_traditional() {
    check(MeasOptions {
        model: LdvModelKind::Traditional,
        exact_rotation: true,
        slip_state: false,
        pitch_state: false,
        car_states: false,
    });
}

#[test]
fn exact_misalignment_is_a_rotation_and_small_angle_is_not() {
    let (px, pz) = (0.324f64.to_radians(), (-0.832f64).to_radians());
    let [c_bm, ..] = misalignment(px, pz, true);
    assert!((c_bm.transpose() * c_bm - nav_core::Mat3::identity()).norm() < 1e-15);
    // The small-angle form stretches the beam axis by (phi_x^2 + phi_z^2)/2: a dk bias.
    let [c_small, ..] = misalignment(px, pz, false);
    let stretch = (c_small * Vec3::y()).norm() - 1.0;
    let expect = 0.5 * (px * px + pz * pz);
    assert!((stretch - expect).abs() < 1e-8, "{stretch} vs {expect}");
    println!("small-angle misalignment stretches the beam by {stretch:.3e} (= a dk bias)");
    // First order they agree: c_bm = I - [phi x].
    assert!((c_bm - c_small).norm() < 2.0 * expect);
}
