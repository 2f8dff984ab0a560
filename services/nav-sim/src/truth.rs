//! Exact rigid-body kinematics of the car and its sensors. Derivation in
//! `docs/simulator.md` (T.1)-(T.9).
//!
//! The carrier centre O_g moves with `v_g_m = [0, v, 0]` (the NHC holds
//! exactly there unless [`VehicleDynamics`] says otherwise) and attitude `c_nm` from the profile (n = ENU at O_g). Its
//! geodetic position is integrated with RK4 on a sub-grid. The IMU at
//! `O_b = O_g + l_bg` and the LDV at `O_m = O_g + l_mg` follow as rigid-body
//! points; everything is carried through ECEF so no small-angle or
//! flat-Earth shortcut enters the truth.
pub use crate::car::VehicleDynamics;
use crate::car::{self, Response};
use crate::profile::Profile;
use nav_core::earth;
use nav_core::rotation::{c_nb_from_euler, rot_x, rot_y};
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

/// A drive's motion: the profile (road frame r, NHC exact), the car's
/// departures from it and their response table.
#[derive(Debug, Clone)]
pub struct Motion<'a> {
    /// The road frame's profile.
    pub profile: &'a Profile,
    /// The car.
    pub car: VehicleDynamics,
    /// The car's lagged and noisy responses on the IMU grid.
    pub resp: Response,
}

impl<'a> Motion<'a> {
    /// The motion of `car` over `profile`, its responses on a grid of `dt`.
    pub fn new(profile: &'a Profile, car: &VehicleDynamics, dt: f64) -> Self {
        Self {
            profile,
            car: *car,
            resp: Response::new(profile, car, dt),
        }
    }
}

/// Body kinematics as pure functions of time: the road frame r follows the
/// profile and obeys the NHC exactly; the body m is rolled and pitched
/// against it, O_g displaced, slipping and heaving, eq. (T.1), (T.15).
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

/// Eq. (T.1), (T.15): `c_rm = Ry(camber + roll) Rx(pitch)`, O_g displaced
/// from the road point by `r` (rotations about the ground line, the roll axis
/// and the pitch centre, heave, lateral noise), `v_r = [v beta, v, 0] + r' +
/// w_nr x r`, `v_m = c_mr v_r`.
pub fn body(m: &Motion, t: f64) -> Body {
    let k = m.profile.eval(t);
    let d = &m.car;
    let c_nr = c_nb_from_euler(&k.euler);
    let w_nr_r = Profile::w_nm_m(&k);
    let v = k.speed_mps;
    let ch = m.resp.eval(t);
    let (beta, (roll, roll_d), (pitch, pitch_d)) = (ch[car::SLIP].0, ch[car::ROLL], ch[car::PITCH]);
    let (camber, camber_d) = ch[car::CAMBER];
    let ry = rot_y(camber + roll);
    let rx = rot_x(pitch);
    let c_rm = ry * rx;
    let w_rm_m =
        rx.transpose() * Vec3::new(0.0, camber_d + roll_d, 0.0) + Vec3::new(pitch_d, 0.0, 0.0);
    let w_nm_m = c_rm.transpose() * w_nr_r + w_rm_m;
    let (ryc, ryr) = (rot_y(camber), rot_y(roll));
    let g = Vec3::new(0.0, 0.0, d.road.ground_below_m);
    let a = Vec3::new(-d.roll_axis_right_m, 0.0, d.roll_axis_below_m);
    let p = Vec3::new(0.0, -d.pitch_centre_fwd_m, d.pitch_centre_below_m);
    let (ex, ey) = (Vec3::x(), Vec3::y());
    let r = (ryc - Mat3::identity()) * g
        + (ryr - Mat3::identity()) * a
        + (rx - Mat3::identity()) * p
        + Vec3::new(ch[car::LATERAL].0, 0.0, ch[car::HEAVE].0);
    let r_dot = ryc * ey.cross(&g) * camber_d
        + ryr * ey.cross(&a) * roll_d
        + rx * ex.cross(&p) * pitch_d
        + Vec3::new(ch[car::LATERAL].1, 0.0, ch[car::HEAVE].1);
    let v_r = Vec3::new(v * beta, v, 0.0) + r_dot + w_nr_r.cross(&r);
    let heave = if d.heave_amp_m > 0.0 {
        let w = std::f64::consts::TAU * d.heave_freq_hz;
        // Fades in with speed so the car is still at rest.
        d.heave_amp_m * w * (w * t).cos() * (v / (v + 1.0))
    } else {
        0.0
    };
    Body {
        c_nm: c_nr * c_rm,
        w_nm_m,
        v_m: c_rm.transpose() * v_r + Vec3::new(0.0, 0.0, heave),
        speed_mps: v,
    }
}

/// 5-point central differences of the body's `v_m` and `w_nm_m` (error
/// ~1e-12 relative): `(dv_m/dt, dw_nm_m/dt)`.
fn d_dt_body(m: &Motion, t: f64) -> (Vec3, Vec3) {
    let h = 2e-4;
    let [a, b, c, d] = [-2.0, -1.0, 1.0, 2.0].map(|k| body(m, t + k * h));
    let f = |x: Vec3, y: Vec3, z: Vec3, w: Vec3| (x - 8.0 * y + 8.0 * z - w) / (12.0 * h);
    (
        f(a.v_m, b.v_m, c.v_m, d.v_m),
        f(a.w_nm_m, b.w_nm_m, c.w_nm_m, d.w_nm_m),
    )
}

/// Time derivative of `[lat, lon, h]` of O_g, for the RK4 integration, eq. (T.2).
pub fn pos_g_rate(m: &Motion, t: f64, pos_g: &Geodetic) -> Vec3 {
    let b = body(m, t);
    earth::pos_rate(pos_g, &(b.c_nm * b.v_m))
}

/// The full kinematics at time `t` with O_g at `pos_g`, eq. (T.3)-(T.9).
pub fn node(m: &Motion, mount: &Mounting, t: f64, pos_g: &Geodetic) -> Node {
    let b = body(m, t);
    let (c_nm, v_m, w_nm_m) = (b.c_nm, b.v_m, b.w_nm_m);
    let (dv_m, dw_nm_m) = d_dt_body(m, t);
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
pub fn v_om_m(m: &Motion, mount: &Mounting, t: f64, pos_g: &Geodetic) -> Vec3 {
    let b = body(m, t);
    let w_en_m = b.c_nm.transpose() * earth::w_en_n(pos_g, &(b.c_nm * b.v_m));
    let w_em_m = b.w_nm_m + w_en_m;
    b.v_m + w_em_m.cross(&mount.l_mg_m)
}

/// One RK4 step of O_g's geodetic position, eq. (T.2).
pub fn rk4_step(m: &Motion, t: f64, h: f64, p: &Geodetic) -> Geodetic {
    let x = p.as_vec();
    let f = |tt: f64, xx: &Vec3| pos_g_rate(m, tt, &Geodetic::from_vec(xx));
    let k1 = f(t, &x);
    let k2 = f(t + 0.5 * h, &(x + 0.5 * h * k1));
    let k3 = f(t + 0.5 * h, &(x + 0.5 * h * k2));
    let k4 = f(t + h, &(x + h * k3));
    Geodetic::from_vec(&(x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)))
}
