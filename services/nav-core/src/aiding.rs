//! LDV/NHC aiding of the navigating SINS (one file per aid source, as PX4
//! keeps them): interpolation to the reading's time (L.15), the smoothed
//! acceleration rates of the car states (L.3b), the measurement (L.1)-(L.9),
//! the colour-aware row noise (L.10)-(L.10d), the gated update or a ZUPT,
//! and the closed-loop feedback (L.14).
use crate::align::feedback;
use crate::earth;
use crate::idx;
use crate::ldv_filter::{LdvFilter, LdvOutcome, XVec};
use crate::ldv_meas::{measure_with, misalignment, MeasInput, PITCH_BASIS_S, SLIP_BASIS_S};
use crate::mech::Strapdown;
use crate::navigator::{CompensatedVelocity, LdvSample};
use crate::small_rotation::slerp;
use crate::stationary::StationaryDetector;
use crate::types::{Mat3, NavState, Vec3};

/// First-order low-passes of one signal with the time constants `taus`,
/// eq. (L.3b): `x_j' = (x - x_j) / tau_j`, exact over each step; they start
/// at the signal (and restart there after a gap of 0.5 s or more).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LowPasses<const K: usize> {
    x: [f64; K],
    last_t: Option<f64>,
}

impl<const K: usize> LowPasses<K> {
    /// Not started.
    pub(crate) fn new() -> Self {
        Self {
            x: [0.0; K],
            last_t: None,
        }
    }

    /// Take `x` at `t`; the filtered values.
    pub(crate) fn push(&mut self, t: f64, x: f64, taus: &[f64; K]) -> [f64; K] {
        match self.last_t {
            Some(t0) if t > t0 && t - t0 < 0.5 => {
                let dt = t - t0;
                for (xj, tau) in self.x.iter_mut().zip(taus) {
                    *xj += (1.0 - (-dt / tau).exp()) * (x - *xj);
                }
            }
            _ => self.x = [x; K],
        }
        self.last_t = Some(t);
        self.x
    }
}

/// The navigating state: SINS, filter, and what the LDV aiding keeps.
#[derive(Clone)]
pub(crate) struct Aided {
    pub(crate) sd: Strapdown,
    pub(crate) filt: LdvFilter,
    pub(crate) bias_g_b: Vec3,
    pub(crate) bias_a_b: Vec3,
    pub(crate) prev: NavState,
    pub(crate) dt_s: f64,
    pub(crate) w_prev_b: Vec3,
    pub(crate) w_cur_b: Vec3,
    pub(crate) v_prev_n: Vec3,
    pub(crate) det: StationaryDetector<100>,
    pub(crate) last_nis: f64,
    pub(crate) velocity: CompensatedVelocity,
    pub(crate) lat_lp: LowPasses<2>,
    pub(crate) fwd_lp: LowPasses<3>,
}

impl Aided {
    /// Use an LDV sample with `prev.t_s < t_l <= current t_s`.
    pub(crate) fn use_ldv(&mut self, l: &LdvSample) -> LdvOutcome {
        let a = self;
        let cur = *a.sd.state();
        let span = (cur.t_s - a.prev.t_s).max(1e-9);
        let alpha = ((l.t_s - a.prev.t_s) / span).clamp(0.0, 1.0);
        // (L.15) interpolation to the LDV time.
        let v_n = a.prev.v_n + alpha * (cur.v_n - a.prev.v_n);
        let q = slerp(&a.prev.q_nb, &cur.q_nb, alpha);
        let c_nb = q.to_rotation_matrix().into_inner();
        let t_mid = cur.t_s - 0.5 * a.dt_s;
        let w_ib_b = a.w_cur_b + (a.w_cur_b - a.w_prev_b) * ((l.t_s - t_mid) / a.dt_s);
        let w_ie_n = earth::w_ie_n(cur.pos.lat_rad);
        let w_eb_b = w_ib_b - c_nb.transpose() * w_ie_n;
        // The settings used below (not the whole configuration: it holds a
        // prior covariance and would be copied per reading).
        let c = &a.filt.cfg;
        let (meas, frac, floor, nhc_lat, nhc_up, min_speed, zupt_sigma) = (
            c.meas,
            c.ldv_sigma_frac,
            c.ldv_sigma_floor_mps,
            c.nhc_sigma_lat_mps,
            c.nhc_sigma_up_mps,
            c.min_speed_mps,
            c.zupt_sigma_mps,
        );
        a.det.push_speed(l.speed_mps);
        // The compensated velocity of every reading (also those not used in
        // an update), with the calibration before this reading's update.
        // Forward acceleration of the car over the last IMU interval (m axes).
        let acc_n = (cur.v_n - a.v_prev_n) / a.dt_s;
        let mis = misalignment(a.filt.cal.phi_x, a.filt.cal.phi_z, meas.exact_rotation);
        let c_nm = c_nb * mis[0];
        // (L.3b) the lateral acceleration (reading times the yaw rate, m
        // axes) and the forward acceleration of the SINS through their
        // bases; a_lat = v w_z with v the forward speed of O_g, eq. (L.2).
        // (Taking the lever arm's rotational part `w' x l + w x (w x l)` out
        // of the forward one, with w' from gyro differences, made the tier
        // worse: its noise is what the pitch gains then fit.)
        let w_em_m = mis[3] * w_eb_b;
        let cal = &a.filt.cal;
        let accel_fwd_raw = (c_nm.transpose() * acc_n)[1];
        let v_g_fwd =
            l.speed_mps / (1.0 + cal.dk) - (w_em_m[2] * cal.l_mg_x - w_em_m[0] * cal.l_mg_z);
        let accel_lat_lp_mps2 = a.lat_lp.push(l.t_s, v_g_fwd * w_em_m[2], &SLIP_BASIS_S);
        let [f0, f1, f2] = a.fwd_lp.push(l.t_s, accel_fwd_raw, &PITCH_BASIS_S);
        let (accel_fwd_mps2, accel_fwd_lp_mps2) = (f0, [f1, f2]);
        let m = measure_with(
            &MeasInput {
                c_nb,
                v_n,
                w_eb_b,
                w_ie_n,
                reading_mps: l.speed_mps,
                accel_fwd_mps2,
                accel_lat_lp_mps2,
                accel_fwd_lp_mps2,
            },
            &a.filt.cal,
            &meas,
            &mis,
        );
        let sig_fwd = (frac * l.speed_mps.abs() + floor) / (1.0 + a.filt.cal.dk);
        a.velocity = CompensatedVelocity {
            t_s: l.t_s,
            speed_g_mps: m.speed_g_mps,
            v_b_m: m.v_b_m,
            v_b_n: m.c_nm * m.v_b_m,
            sigma_speed_mps: sig_fwd,
        };
        let (dx, outcome) = if l.speed_mps.abs() < min_speed {
            if a.det.is_stationary() {
                // (L.15a) zero-velocity update against the reading, not
                // against zero: a car that the detector calls stationary
                // still creeps at up to the speed gate as it stops and
                // starts, and asserting zero there biased dk by +0.2-0.5
                // sigma at every stop (docs/ldv-filter.md). At rest the
                // rates vanish, so the reading is the forward velocity.
                let v_ldv_n = m.c_nm * Vec3::new(0.0, l.speed_mps / (1.0 + a.filt.cal.dk), 0.0);
                (
                    a.filt
                        .zupt(&(v_n - v_ldv_n), zupt_sigma + frac * l.speed_mps.abs()),
                    LdvOutcome::Zupt,
                )
            } else {
                a.filt.counters.slow += 1;
                (None, LdvOutcome::Slow)
            }
        } else {
            // (L.10c): each row's white variance times its correlation factor.
            let nz = &a.filt.noise;
            let var_m = [
                nz.variance(0, nhc_lat * nhc_lat),
                nz.variance(1, sig_fwd * sig_fwd),
                nz.variance(2, nhc_up * nhc_up),
            ];
            let r = m.c_nm * Mat3::from_diagonal(&Vec3::from(var_m)) * m.c_nm.transpose();
            let (dx, out, s) = a.filt.update(&m.z, &m.h, &r);
            if let LdvOutcome::Updated { nis } | LdvOutcome::Gated { nis } = out {
                a.last_nis = nis;
            }
            if let Some(s) = s {
                // (L.10d): the rows' residuals and the state part of their
                // variance, in m axes, feed the noise statistics.
                let ct = m.c_nm.transpose();
                let r_m = ct * m.z;
                let s_m = ct * s * m.c_nm;
                let hph: [f64; 3] = std::array::from_fn(|i| s_m[(i, i)] - var_m[i]);
                let sd: [f64; 3] = std::array::from_fn(|i| s_m[(i, i)]);
                a.filt.noise.push(l.t_s, &r_m.into(), &hph, &sd);
            }
            (dx, out)
        };
        if let Some(dx) = dx {
            a.feedback_sins(&dx);
        }
        outcome
    }

    /// Closed-loop feedback of the SINS states (A.4), also applied to the
    /// previous epoch kept for interpolation.
    fn feedback_sins(&mut self, dx: &XVec) {
        let dx15 = dx.fixed_rows::<{ idx::N_SINS }>(0).into_owned();
        let s = feedback(self.sd.state(), &dx15);
        self.sd.set_state(s);
        self.prev = feedback(&self.prev, &dx15);
        self.bias_g_b += dx.fixed_rows::<3>(idx::at(idx::BG));
        self.bias_a_b += dx.fixed_rows::<3>(idx::at(idx::BA));
        self.w_cur_b -= dx.fixed_rows::<3>(idx::at(idx::BG));
        self.w_prev_b -= dx.fixed_rows::<3>(idx::at(idx::BG));
    }
}
