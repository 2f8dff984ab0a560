//! ENU strapdown mechanisation at the IMU rate from increments, with
//! one-plus-previous-sample ("two-sample") coning and sculling compensation,
//! after Savage (1998) and Shin (2001) as used by KF-GINS, rewritten for an
//! ENU navigation frame. Equations: `docs/earth-and-mechanisation.md` (M.1)-(M.8).
use crate::earth;
use crate::lat_trig::LatTrig;
use crate::rotation::skew;
use crate::small_rotation::quat_exp;
use crate::types::{Geodetic, ImuIncrement, Mat3, NavState, Vec3};
use nalgebra::UnitQuaternion;

/// The strapdown integrator. Holds the state and the previous epoch's
/// increments and velocity (needed by the compensation terms and the
/// mid-interval extrapolation). No allocation.
#[derive(Debug, Clone)]
pub struct Strapdown {
    state: NavState,
    prev: Option<ImuIncrement>,
    v_prev_n: Vec3,
}

impl Strapdown {
    /// Start from a known state.
    pub fn new(state: NavState) -> Self {
        Self {
            state,
            prev: None,
            v_prev_n: state.v_n,
        }
    }

    /// Current state.
    pub fn state(&self) -> &NavState {
        &self.state
    }

    /// Replace the state (closed-loop feedback). The compensation history is kept.
    pub fn set_state(&mut self, s: NavState) {
        // Keep the extrapolation consistent with the corrected velocity.
        self.v_prev_n += s.v_n - self.state.v_n;
        self.state = s;
    }

    /// Forget the previous epoch (after a data gap the coning/sculling terms
    /// and the velocity extrapolation would use stale values).
    pub fn reset_history(&mut self) {
        self.prev = None;
        self.v_prev_n = self.state.v_n;
    }

    /// Advance by one IMU epoch whose increments have already been corrected
    /// for sensor errors. The caller validates the sample (finite, dt > 0).
    /// Returns the sine and cosine of the latitude at the epoch's start and
    /// the radii there, for the error model of the same epoch
    /// ([`crate::error_model::f_top_t`]).
    pub fn update(&mut self, inc: &ImuIncrement) -> (LatTrig, earth::Radii) {
        let dt = inc.dt_s;
        let dth = inc.d_theta_b;
        let dv = inc.d_v_b;
        // Without a previous sample the cross terms vanish (prev = current).
        let (dth_p, dv_p) = match &self.prev {
            Some(p) => (p.d_theta_b, p.d_v_b),
            None => (dth, dv),
        };
        let s0 = self.state;
        let c_nb0 = s0.c_nb();
        // sin/cos of the start latitude, carried to the nearby latitudes
        // below (exact to rounding, crate::lat_trig).
        let t0 = LatTrig::new(s0.pos.lat_rad);

        // --- velocity, eq. (M.1)-(M.4) ---
        // Mid-interval extrapolation of velocity and position, eq. (M.1).
        let v_mid = 1.5 * s0.v_n - 0.5 * self.v_prev_n;
        let r0 = earth::radii_t(&t0);
        let (pos_mid, _) = advance_r(&s0.pos, &t0, &r0, &v_mid, 0.5 * dt);
        let t_mid = t0.at(pos_mid.lat_rad);
        let w_ie = earth::w_ie_n_t(&t_mid);
        let w_en = earth::w_en_n_t(&pos_mid, &t_mid, &v_mid);
        let zeta = (w_ie + w_en) * dt;
        // Rotation and sculling compensated specific-force increment, eq. (M.2).
        let dv_f_b = dv + 0.5 * dth.cross(&dv) + (dth_p.cross(&dv) + dv_p.cross(&dth)) / 12.0;
        // n-frame rotation over the interval, eq. (M.3).
        let dv_f_n = (Mat3::identity() - 0.5 * skew(&zeta)) * c_nb0 * dv_f_b;
        // Gravity and Coriolis, eq. (M.4).
        let dv_gcor = (earth::g_n_t(&pos_mid, &t_mid) - (2.0 * w_ie + w_en).cross(&v_mid)) * dt;
        let v1 = s0.v_n + dv_f_n + dv_gcor;

        // --- position, eq. (M.5): mean velocity over the interval ---
        let v_avg = 0.5 * (s0.v_n + v1);
        let (pos1, mid) = advance_r(&s0.pos, &t0, &r0, &v_avg, dt);

        // --- attitude, eq. (M.6)-(M.8) ---
        // n-frame rotation with the updated mid-interval velocity and position, eq. (M.7).
        // The mid-point of the interval is the one `advance_r` used (the
        // same latitude and height arithmetic), so its trig and radii are reused.
        let zeta2 =
            (earth::w_ie_n_t(&mid.t) + earth::w_en_n_r(&mid.r, mid.h_m, &mid.t, &v_avg)) * dt;
        let q1 = attitude_step(&s0.q_nb, &dth, &dth_p, &zeta2);

        self.v_prev_n = s0.v_n;
        self.prev = Some(*inc);
        self.state = NavState {
            t_s: inc.t_s,
            q_nb: q1,
            v_n: v1,
            pos: pos1,
        };
        (t0, r0)
    }
}

/// Attitude update, eq. (M.6)-(M.8): body rotation vector with coning
/// compensation `phi_b = dth + dth_prev x dth / 12`, n-frame rotation `-zeta`,
/// `q_nb(k) = exp(-zeta) q_nb(k-1) exp(phi_b)`, renormalised.
pub fn attitude_step(
    q_nb: &UnitQuaternion<f64>,
    dth: &Vec3,
    dth_prev: &Vec3,
    zeta: &Vec3,
) -> UnitQuaternion<f64> {
    let phi_b = dth + dth_prev.cross(dth) / 12.0;
    let mut q = quat_exp(&-zeta) * q_nb * quat_exp(&phi_b);
    q.renormalize();
    q
}

/// Advance a position by a constant velocity over `dt` with the radii at the
/// mid-point (second-order accurate), eq. (M.5).
pub fn advance(pos: &Geodetic, v_n: &Vec3, dt: f64) -> Geodetic {
    advance_t(pos, &LatTrig::new(pos.lat_rad), v_n, dt)
}

/// The mid-point of an [`advance_r`] step: latitude trig, radii, height.
#[derive(Debug, Clone, Copy)]
pub struct MidPoint {
    /// Trig of the mid latitude `(lat0 + lat1) / 2`.
    pub t: LatTrig,
    /// Radii there.
    pub r: earth::Radii,
    /// Mid height `(h0 + h1) / 2`, m.
    pub h_m: f64,
}

/// [`advance`] with `t` the [`LatTrig`] of `pos.lat_rad`.
pub fn advance_t(pos: &Geodetic, t: &LatTrig, v_n: &Vec3, dt: f64) -> Geodetic {
    advance_r(pos, t, &earth::radii_t(t), v_n, dt).0
}

/// [`advance`] with `t` and `r0` the [`LatTrig`] and radii of `pos.lat_rad`;
/// also returns the step's mid-point.
pub fn advance_r(
    pos: &Geodetic,
    t: &LatTrig,
    r0: &earth::Radii,
    v_n: &Vec3,
    dt: f64,
) -> (Geodetic, MidPoint) {
    let h1 = pos.h_m + v_n[2] * dt;
    let h_mid = 0.5 * (pos.h_m + h1);
    let lat_mid = pos.lat_rad + 0.5 * v_n[1] * dt / (r0.rm + h_mid);
    let r = earth::radii_t(&t.at(lat_mid));
    let lat1 = pos.lat_rad + v_n[1] * dt / (r.rm + h_mid);
    let lat_m = 0.5 * (pos.lat_rad + lat1);
    let t_m = t.at(lat_m);
    let r_m = earth::radii_t(&t_m);
    let lon1 = pos.lon_rad + v_n[0] * dt / ((r_m.rn + h_mid) * t_m.cos);
    (
        Geodetic {
            lat_rad: lat1,
            lon_rad: lon1,
            h_m: h1,
        },
        MidPoint {
            t: t_m,
            r: r_m,
            h_m: h_mid,
        },
    )
}
