//! Exact rigid-body kinematics of the car and its sensors. Derivation in
//! `docs/simulator.md` (T.1)-(T.9).
//!
//! The carrier centre O_g moves with `v_g_m = [0, v, 0]` (the NHC holds
//! exactly there unless [`VehicleDynamics`] says otherwise) and attitude `c_nm` from the profile (n = ENU at O_g). Its
//! geodetic position is integrated with RK4 on a sub-grid. The IMU at
//! `O_b = O_g + l_bg` and the LDV at `O_m = O_g + l_mg` follow as rigid-body
//! points; everything is carried through ECEF so no small-angle or
//! flat-Earth shortcut enters the truth.
use crate::profile::Profile;
use nav_core::earth;
use nav_core::rotation::c_nb_from_euler;
use nav_core::{Geodetic, Mat3, Vec3};

/// Mounting of the sensors on the car (m axes).
#[derive(Debug, Clone, Copy)]
pub struct Mounting {
    /// O_g to O_b in m axes, m.
    pub l_bg_m: Vec3,
    /// O_g to O_m in m axes, m.
    pub l_mg_m: Vec3,
    /// b to m rotation (IMU mounting relative to the car / LDV frame).
    pub c_mb: Mat3,
}

/// Ideal IMU outputs and the truth of O_b at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Node {
    /// Angular rate of b relative to i, b axes, rad/s.
    pub w_ib_b: Vec3,
    /// Specific force at O_b, b axes, m/s^2.
    pub f_b: Vec3,
    /// Position of O_b.
    pub pos_b: Geodetic,
    /// Ground velocity of O_b in n axes at O_b, m/s.
    pub v_b_n: Vec3,
    /// Attitude of b relative to n at O_b.
    pub c_nb: Mat3,
    /// Angular rate of m relative to e, m axes, rad/s.
    pub w_em_m: Vec3,
}

/// Departures of a real car from the NHC at O_g (all zero = perfect NHC).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VehicleDynamics {
    /// Rear-axle slip angle per lateral acceleration, rad per m/s^2: lateral
    /// velocity at O_g = k v^2 w_z (outward in a turn).
    pub slip_rad_per_mps2: f64,
    /// Body pitch against the road per forward acceleration, rad per m/s^2
    /// (nose up when accelerating).
    pub pitch_rad_per_mps2: f64,
    /// Heave (vertical bounce of the body) amplitude while moving, m.
    pub heave_amp_m: f64,
    /// Heave frequency, Hz.
    pub heave_freq_hz: f64,
}

/// Body kinematics as pure functions of time: the road frame r follows the
/// profile and obeys the NHC exactly; the body m is pitched against it by
/// `theta_s = c_p a_fwd` and O_g slips sideways and heaves, eq. (T.1).
#[derive(Debug, Clone, Copy)]
pub struct Body {
    /// m to n.
    pub c_nm: Mat3,
    /// Rate of m relative to n, m axes.
    pub w_nm_m: Vec3,
    /// Velocity of O_g relative to e, m axes.
    pub v_m: Vec3,
    /// Forward speed along the road, m/s.
    pub speed_mps: f64,
}

/// Eq. (T.1).
pub fn body(profile: &Profile, dyn_: &VehicleDynamics, t: f64) -> Body {
    let k = profile.eval(t);
    let c_nr = c_nb_from_euler(&k.euler);
    let w_nr_r = Profile::w_nm_m(&k);
    let th = dyn_.pitch_rad_per_mps2 * k.accel_mps2;
    let th_dot = dyn_.pitch_rad_per_mps2 * k.jerk_mps3;
    let rx = nav_core::rotation::rot_x(th);
    let c_nm = c_nr * rx;
    let w_nm_m = rx.transpose() * w_nr_r + Vec3::new(th_dot, 0.0, 0.0);
    let v = k.speed_mps;
    let slip = dyn_.slip_rad_per_mps2 * v * v * w_nr_r[2];
    let heave = if dyn_.heave_amp_m > 0.0 {
        let w = std::f64::consts::TAU * dyn_.heave_freq_hz;
        // Fades in with speed so the car is still at rest.
        dyn_.heave_amp_m * w * (w * t).cos() * (v / (v + 1.0))
    } else {
        0.0
    };
    let v_m = rx.transpose() * Vec3::new(slip, v, 0.0) + Vec3::new(0.0, 0.0, heave);
    Body {
        c_nm,
        w_nm_m,
        v_m,
        speed_mps: v,
    }
}

/// 5-point central difference of a vector function of time (error ~1e-12 relative).
fn d_dt(f: impl Fn(f64) -> Vec3, t: f64) -> Vec3 {
    let h = 2e-4;
    (f(t - 2.0 * h) - 8.0 * f(t - h) + 8.0 * f(t + h) - f(t + 2.0 * h)) / (12.0 * h)
}

/// Time derivative of `[lat, lon, h]` of O_g, for the RK4 integration, eq. (T.2).
pub fn pos_g_rate(profile: &Profile, dyn_: &VehicleDynamics, t: f64, pos_g: &Geodetic) -> Vec3 {
    let b = body(profile, dyn_, t);
    earth::pos_rate(pos_g, &(b.c_nm * b.v_m))
}

/// The full kinematics at time `t` with O_g at `pos_g`, eq. (T.3)-(T.9).
pub fn node(
    profile: &Profile,
    dyn_: &VehicleDynamics,
    mount: &Mounting,
    t: f64,
    pos_g: &Geodetic,
) -> Node {
    let b = body(profile, dyn_, t);
    let (c_nm, v_m, w_nm_m) = (b.c_nm, b.v_m, b.w_nm_m);
    let dv_m = d_dt(|x| body(profile, dyn_, x).v_m, t);
    let dw_nm_m = d_dt(|x| body(profile, dyn_, x).w_nm_m, t);
    let c_en_g = earth::c_en(pos_g);
    let c_em = c_en_g * c_nm;

    // O_g: velocity and acceleration relative to e, in e axes (T.3).
    let v_g_n = c_nm * v_m;
    let w_en_n = earth::w_en_n(pos_g, &v_g_n);
    let dv_g_n = c_nm * (w_nm_m.cross(&v_m) + dv_m);
    let a_g_e = c_en_g * (w_en_n.cross(&v_g_n) + dv_g_n);

    // Rate of m relative to e and its derivative (T.4)-(T.5). The latitude
    // derivatives of RM and RN in d/dt w_en are dropped (< 1e-13 rad/s^2).
    let r = earth::radii(pos_g.lat_rad);
    let (rmh, rnh) = (r.rm + pos_g.h_m, r.rn + pos_g.h_m);
    let tl = pos_g.lat_rad.tan();
    let lat_dot = v_g_n[1] / rmh;
    let h_dot = v_g_n[2];
    let dw_en_n = Vec3::new(
        -dv_g_n[1] / rmh + v_g_n[1] * h_dot / (rmh * rmh),
        dv_g_n[0] / rnh - v_g_n[0] * h_dot / (rnh * rnh),
        (dv_g_n[0] * tl + v_g_n[0] * lat_dot / pos_g.lat_rad.cos().powi(2)) / rnh
            - v_g_n[0] * tl * h_dot / (rnh * rnh),
    );
    let w_en_m = c_nm.transpose() * w_en_n;
    let w_em_m = w_nm_m + w_en_m;
    let dw_em_m = dw_nm_m - w_nm_m.cross(&w_en_m) + c_nm.transpose() * dw_en_n;

    // O_b as a rigid-body point (T.6).
    let l = mount.l_bg_m;
    let r_b_e = earth::to_ecef(pos_g) + c_em * l;
    let v_b_e = c_en_g * v_g_n + c_em * w_em_m.cross(&l);
    let a_b_e = a_g_e + c_em * (w_em_m.cross(&w_em_m.cross(&l)) + dw_em_m.cross(&l));
    let pos_b = earth::from_ecef(&r_b_e);
    let c_en_b = earth::c_en(&pos_b);

    // Specific force and angular rate in b (T.7)-(T.8).
    let w_ie_e = Vec3::new(0.0, 0.0, earth::W_IE);
    let g_e = c_en_b * earth::g_n(&pos_b);
    let c_be = mount.c_mb.transpose() * c_em.transpose();
    let f_b = c_be * (a_b_e + 2.0 * w_ie_e.cross(&v_b_e) - g_e);
    let w_ib_b = mount.c_mb.transpose() * (w_em_m + c_em.transpose() * w_ie_e);

    // Truth of O_b in its own n frame (T.9).
    let c_nb = c_en_b.transpose() * c_em * mount.c_mb;
    Node {
        w_ib_b,
        f_b,
        pos_b,
        v_b_n: c_en_b.transpose() * v_b_e,
        c_nb,
        w_em_m,
    }
}

/// Velocity of the LDV centre O_m relative to e, in m axes, eq. (T.10):
/// `v_Om_m = v_g_m + w_em_m x l_mg_m`.
pub fn v_om_m(
    profile: &Profile,
    dyn_: &VehicleDynamics,
    mount: &Mounting,
    t: f64,
    pos_g: &Geodetic,
) -> Vec3 {
    let b = body(profile, dyn_, t);
    let w_en_m = b.c_nm.transpose() * earth::w_en_n(pos_g, &(b.c_nm * b.v_m));
    let w_em_m = b.w_nm_m + w_en_m;
    b.v_m + w_em_m.cross(&mount.l_mg_m)
}

/// One RK4 step of O_g's geodetic position, eq. (T.2).
pub fn rk4_step(
    profile: &Profile,
    dyn_: &VehicleDynamics,
    t: f64,
    h: f64,
    p: &Geodetic,
) -> Geodetic {
    let x = p.as_vec();
    let f = |tt: f64, xx: &Vec3| pos_g_rate(profile, dyn_, tt, &Geodetic::from_vec(xx));
    let k1 = f(t, &x);
    let k2 = f(t + 0.5 * h, &(x + 0.5 * h * k1));
    let k3 = f(t + 0.5 * h, &(x + 0.5 * h * k2));
    let k4 = f(t + h, &(x + h * k3));
    Geodetic::from_vec(&(x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)))
}
