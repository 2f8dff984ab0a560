//! LDV/NHC aiding of the navigating SINS (one file per aid source, as PX4
//! keeps them): the INS at the reading's time and over its window
//! (L.15), (L.17)-(L.19), the smoothed
//! acceleration rates of the car states (L.3b), the measurement (L.1)-(L.9),
//! the colour-aware row noise (L.10)-(L.10d), the gated update of one or
//! two readings (L.15b) or a ZUPT,
//! and the closed-loop feedback (L.14).
use crate::align::feedback;
use crate::earth;
use crate::history::History;
use crate::idx;
use crate::ldv_filter::{LdvFilter, LdvOutcome, XVec};
use crate::ldv_meas::{
    accel_of_og_m, measure_with, misalignment, set_time_columns, slip_relax_taus, MeasInput,
    PITCH_BASIS_S, PITCH_INPUT_S, PITCH_RESID_MAX_AGE_S, PITCH_RESID_MAX_RAD,
    PITCH_RESID_SPEED_MPS, SLIP_BASIS_S, SLIP_RELAX_INPUT_S,
};
use crate::ldv_pair::{Group, Held, Reading};
use crate::ldv_screen::Screen;
pub(crate) use crate::low_pass::LowPasses;
use crate::mech::Strapdown;
use crate::navigator::{CompensatedVelocity, LdvSample};
use crate::stationary::StationaryDetector;
use crate::types::Vec3;

/// The navigating state: SINS, filter, and what the LDV aiding keeps.
#[derive(Clone)]
pub(crate) struct Aided {
    pub(crate) sd: Strapdown,
    pub(crate) filt: LdvFilter,
    pub(crate) bias_g_b: Vec3,
    pub(crate) bias_a_b: Vec3,
    /// The last SINS epochs (L.17)-(L.18).
    pub(crate) hist: History,
    pub(crate) det: StationaryDetector<100>,
    pub(crate) last_nis: f64,
    pub(crate) velocity: CompensatedVelocity,
    pub(crate) lat_lp: LowPasses<2>,
    /// The lateral acceleration's input low-pass of the slip basis over
    /// distance (L.3a).
    pub(crate) lat_in: LowPasses<1>,
    /// The slip basis's low-passes over distance (L.3a).
    pub(crate) lat_dist: LowPasses<2>,
    pub(crate) fwd_lp: LowPasses<3>,
    /// The forward acceleration's input low-pass of the pitch basis (L.3b).
    pub(crate) fwd_in: LowPasses<1>,
    /// A moving reading waiting for its partner (L.15b).
    pub(crate) held: Option<Held>,
    /// The body's pitch against the road beyond the pitch basis, from the
    /// last reading's vertical residual, rad, and that reading's time (L.3f).
    pub(crate) pitch_resid: (f64, f64),
    /// The outlier screen of readings fused in groups (L.15c).
    pub(crate) screen: Screen,
}

/// Whether a reading can be used now.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Readiness {
    /// The history covers its window.
    Ready,
    /// Its window reaches past the latest epoch: wait.
    Wait,
    /// Its window starts before the oldest epoch kept: drop (counted late).
    Late,
}

impl Aided {
    /// Half the INS window and the IMU-clock time of a reading's window centre (L.17).
    fn tau(&self, l: &LdvSample) -> (f64, f64) {
        (
            0.5 * self.filt.cfg.timing.ins_window_s,
            self.filt.clock.tau(l.t_s),
        )
    }

    /// Whether the history covers the window of reading `l`.
    pub(crate) fn readiness(&self, l: &LdvSample) -> Readiness {
        let (h, tau) = self.tau(l);
        let (t0, t1) = self.hist.span();
        if tau - h < t0 {
            Readiness::Late
        } else if tau + h > t1 {
            Readiness::Wait
        } else {
            Readiness::Ready
        }
    }

    /// Use an LDV sample whose window the history covers ([`Aided::readiness`]).
    pub(crate) fn use_ldv(&mut self, l: &LdvSample) -> LdvOutcome {
        let (h, tau) = self.tau(l);
        // (L.15b) a held reading this one cannot join is fused alone first,
        // so that this reading's measurement sees its feedback.
        if let Some(p) = self.held {
            let moving = l.speed_mps.abs() >= self.filt.cfg.min_speed_mps;
            if !(moving && p.joined_by(tau)) {
                self.fuse_held_alone();
            }
        }
        let Some(win) = self.hist.window(tau, h) else {
            self.filt.counters.late += 1;
            return LdvOutcome::Late;
        };
        let a = self;
        let cur = *a.sd.state();
        // (L.17)-(L.18): the INS at the reading's time, over its window.
        let v_n = win.v_n;
        let c_nb = win.q_nb.to_rotation_matrix().into_inner();
        let w_ib_b = win.w_ib_b;
        let w_ie_n = earth::w_ie_n(cur.pos.lat_rad);
        let w_eb_b = w_ib_b - c_nb.transpose() * w_ie_n;
        // The settings used below (not the whole configuration: it holds a
        // prior covariance and would be copied per reading).
        let c = &a.filt.cfg;
        let (meas, frac, floor, min_speed, zupt_sigma) = (
            c.meas,
            c.ldv_sigma_frac,
            c.ldv_sigma_floor_mps,
            c.min_speed_mps,
            c.zupt_sigma_mps,
        );
        a.det.push_speed(l.speed_mps);
        // The compensated velocity of every reading (also those not used in
        // an update), with the calibration before this reading's update.
        // Acceleration of O_b over the window (n axes).
        let acc_n = win.acc_n;
        let mis = misalignment(a.filt.cal.phi_x, a.filt.cal.phi_z, meas.exact_rotation);
        let c_nm = c_nb * mis[0];
        // (L.3b) the lateral acceleration (reading times the yaw rate, m
        // axes) and the forward acceleration of the SINS through their
        // bases; a_lat = v w_z with v the forward speed of O_g, eq. (L.2).
        // In the realistic model the forward acceleration is O_g's, the
        // car's: the squat follows the car, not the IMU's place on it. Of the
        // lever arm's part `w' x l + w x (w x l)` only the centripetal one is
        // taken out (exact from the gyros; in every turn `-w_z^2 l_y`, one
        // sign, which the pitch gains fitted as a dive and phi_x then
        // absorbed). Taking out `w' x l` too, with `w'` from gyro
        // differences, made the tier worse: its noise is what the pitch
        // gains then fit.
        let w_em_m = mis[3] * w_eb_b;
        let cal = &a.filt.cal;
        let acc_b_m = c_nm.transpose() * acc_n;
        let accel_fwd_raw = if meas.car_states {
            accel_of_og_m(&acc_b_m, &w_em_m, &cal.l_bg_m)[1]
        } else {
            acc_b_m[1]
        };
        let v_g_fwd =
            l.speed_mps / (1.0 + cal.dk) - (w_em_m[2] * cal.l_mg_x - w_em_m[0] * cal.l_mg_z);
        let a_lat = v_g_fwd * w_em_m[2];
        let [a1, a2] = a.lat_lp.push(tau, a_lat, &SLIP_BASIS_S);
        let a_in = a.lat_in.push(tau, a_lat, &[SLIP_RELAX_INPUT_S])[0];
        let [b1, b2] = a.lat_dist.push(tau, a_in, &slip_relax_taus(v_g_fwd));
        let accel_lat_lp_mps2 = [a1, a2, b1, b2];
        // (L.3b) the realistic model's pitch input first passes a low-pass of
        // PITCH_INPUT_S: what the IMU measures at 1-2 Hz is mostly the
        // body's own pitch oscillation about its pitch centre (road), whose
        // vertical velocity `-v theta` is in phase with it; fitted as squat
        // it biased phi_x by +0.8 sigma on average (errors in variables).
        let accel_fwd_in = if meas.car_states {
            a.fwd_in.push(tau, accel_fwd_raw, &[PITCH_INPUT_S])[0]
        } else {
            accel_fwd_raw
        };
        let [f0, f1, f2] = a.fwd_lp.push(tau, accel_fwd_in, &PITCH_BASIS_S);
        let (accel_fwd_mps2, accel_fwd_lp_mps2) = (f0, [f1, f2]);
        // (L.3f) the last reading's, if it is recent.
        let (t_pr, pr) = a.pitch_resid;
        let pitch_resid_rad = if (tau - t_pr).abs() < PITCH_RESID_MAX_AGE_S {
            pr
        } else {
            0.0
        };
        let inp = MeasInput {
            c_nb,
            v_n,
            w_eb_b,
            w_ie_n,
            reading_mps: l.speed_mps,
            accel_fwd_mps2,
            accel_lat_lp_mps2,
            accel_fwd_lp_mps2,
            pitch_resid_rad,
        };
        let mut m = measure_with(&inp, &a.filt.cal, &meas, &mis);
        if meas.car_states {
            // (L.3f) the vertical residual over the speed is pitch the basis
            // does not explain (the road's, mostly), for the next reading.
            let r_up_m = (m.c_nm.transpose() * m.z)[2];
            let v_e = m.speed_g_mps.hypot(PITCH_RESID_SPEED_MPS);
            a.pitch_resid = (
                tau,
                (-r_up_m / v_e).clamp(-PITCH_RESID_MAX_RAD, PITCH_RESID_MAX_RAD),
            );
        }
        // (L.9a) The reading's noise must not enter the dk column or the
        // weight: both would correlate with the residual (errors in
        // variables: a bias of order noise^2 in dk, amplified along the
        // weakly observed dk + forward accelerometer scale). Both are taken
        // at the reading the SINS predicts, `y + sf r_fwd`; the residual
        // stays the reading's. (The other columns' use of the reading,
        // through the car states, was measured to matter less: taking the
        // whole H at the prediction left the Monte-Carlo unchanged.)
        let sf = 1.0 + a.filt.cal.dk;
        let y = l.speed_mps;
        let y_pred = y + sf * (m.c_nm.transpose() * m.z)[1];
        if a.filt.cfg.beyond_paper() && y.abs() > 1e-3 {
            let col = m.h.column(idx::DK) * (y_pred / y);
            m.h.set_column(idx::DK, &col);
        }
        if a.filt.cfg.timing.estimate {
            // (L.19) the delay and clock-rate columns.
            let w_dot_m = mis[3] * win.w_dot_b;
            set_time_columns(&mut m, &acc_n, &w_dot_m, l.t_s - a.filt.clock.t_ref_s);
        }
        let sig_fwd = (frac * y_pred.abs() + floor) / sf;
        a.velocity = CompensatedVelocity {
            t_s: tau,
            speed_g_mps: m.speed_g_mps,
            v_b_m: m.v_b_m,
            v_b_n: m.c_nm * m.v_b_m,
            sigma_speed_mps: sig_fwd,
        };
        let (dx, outcome) = if l.speed_mps.abs() < min_speed {
            a.screen.reset();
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
            if a.filt.cfg.readings_per_update > 1 {
                // (L.15c) an outlier is left out alone, not diluted into
                // its group's mean.
                let r_fwd_m = (m.c_nm.transpose() * m.z)[1];
                let h_fwd_m = (m.c_nm.column(1).transpose() * m.h).transpose();
                if let Some(nis) = a.screen.check(tau, r_fwd_m, &h_fwd_m, sig_fwd) {
                    a.filt.counters.rejected += 1;
                    a.filt.counters.screened += 1;
                    return LdvOutcome::Gated { nis };
                }
            }
            let one = Reading {
                tau_s: tau,
                t_s: l.t_s,
                z: m.z,
                h: m.h,
                c_nm: m.c_nm,
                y_mps: y,
                var_fwd: sig_fwd * sig_fwd,
            };
            // (L.15b) the next of an update's readings (held readings this
            // one could not join were fused above).
            let held = match a.held.take() {
                Some(mut p) => {
                    p.add(&one, cur.t_s);
                    p
                }
                None => Held::start(&one, cur.t_s, a.filt.cfg.readings_per_update),
            };
            if held.is_full() {
                a.fuse(&a.group(&held))
            } else {
                a.held = Some(held);
                (None, LdvOutcome::Held)
            }
        };
        if let Some(dx) = dx {
            a.feedback_sins(&dx);
        }
        outcome
    }

    /// The update's measurement from the held readings with the
    /// configured NHC rows, eq. (L.15b).
    fn group(&self, held: &Held) -> Group {
        let c = &self.filt.cfg;
        Group::of(
            held,
            c.nhc_sigma_lat_mps * c.nhc_sigma_lat_mps,
            c.nhc_sigma_up_mps * c.nhc_sigma_up_mps,
        )
    }

    /// Fuse the held readings as they are (L.15b): the rest of their update
    /// did not come in time. Its outcome is in the counters only (they were
    /// reported `Held`).
    pub(crate) fn fuse_held_alone(&mut self) {
        let Some(p) = self.held.take() else { return };
        if let (Some(dx), _) = self.fuse(&self.group(&p)) {
            self.feedback_sins(&dx);
        }
    }

    /// At IMU time `t_s`: a held reading that has waited too long is fused alone.
    pub(crate) fn fuse_stale_held(&mut self, t_s: f64) {
        if self.held.is_some_and(|p| p.stale_at(t_s)) {
            self.fuse_held_alone();
        }
    }

    /// Closed-loop feedback of the SINS states (A.4), also recorded for the
    /// epochs of the history.
    fn feedback_sins(&mut self, dx: &XVec) {
        let dx15 = dx.fixed_rows::<{ idx::N_SINS }>(0).into_owned();
        let s = feedback(self.sd.state(), &dx15);
        self.sd.set_state(s);
        let dbg: Vec3 = dx.fixed_rows::<3>(idx::at(idx::BG)).into_owned();
        self.hist.feedback(
            &dx.fixed_rows::<3>(idx::at(idx::PHI)).into_owned(),
            &dx.fixed_rows::<3>(idx::at(idx::VEL)).into_owned(),
            &dbg,
        );
        self.bias_g_b += dbg;
        self.bias_a_b += dx.fixed_rows::<3>(idx::at(idx::BA));
        self.screen.feedback(dx);
    }
}

#[path = "aiding_fuse.rs"]
mod fuse;
