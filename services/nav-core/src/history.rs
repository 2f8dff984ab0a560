//! The last SINS epochs, so that an LDV reading is compared with the INS at
//! the time it describes and over the window it averages, eq. (L.17)-(L.18)
//! of `docs/ldv-filter.md`. Fixed storage, allocated once at start-up.
//!
//! Closed-loop feedback corrects the current state only; an epoch already
//! stored is corrected on the way out by the feedback applied since it was
//! stored (running sums, so a correction costs O(1), not one per entry).
use crate::small_rotation::{quat_exp, slerp};
use crate::types::{NavState, Vec3};
use nalgebra::UnitQuaternion;

/// Epochs kept: 0.64 s at 200 Hz, the reach of the delay an LDV reading
/// may have against the IMU clock (see [`crate::ldv_time`]).
pub const HISTORY_LEN: usize = 128;

#[derive(Debug, Clone, Copy)]
struct Entry {
    t_s: f64,
    v_n: Vec3,
    q_nb: UnitQuaternion<f64>,
    /// Bias-corrected rate over the interval ending here, b axes.
    w_ib_b: Vec3,
    /// Integral of `v_n` from the first epoch (exact for a velocity linear
    /// over each interval).
    int_v: Vec3,
    /// Sum of the bias-corrected angle increments from the first epoch.
    int_w: Vec3,
    /// Feedback sums (velocity, attitude, gyro bias) when stored.
    fb: [Vec3; 3],
}

/// The INS over a window `[t - h, t + h]` (or at `t` when `h = 0`).
#[derive(Debug, Clone, Copy)]
pub struct InsWindow {
    /// Mean velocity of O_b, n axes.
    pub v_n: Vec3,
    /// Attitude at the centre.
    pub q_nb: UnitQuaternion<f64>,
    /// Mean bias-corrected body rate, b axes.
    pub w_ib_b: Vec3,
    /// Acceleration of O_b (difference of the two half-window means), n axes.
    pub acc_n: Vec3,
    /// Angular acceleration (likewise), b axes.
    pub w_dot_b: Vec3,
}

/// Ring of the last [`HISTORY_LEN`] epochs.
#[derive(Debug, Clone)]
pub struct History {
    buf: Vec<Entry>,
    head: usize,
    len: usize,
    fb: [Vec3; 3],
}

impl History {
    /// Start with the state at the end of the alignment.
    pub fn new(s: &NavState) -> Self {
        let mut h = Self::allocated();
        h.restart(s);
        h
    }

    /// The storage, allocated (at start-up), holding nothing yet.
    pub fn allocated() -> Self {
        let e = Entry {
            t_s: 0.0,
            v_n: Vec3::zeros(),
            q_nb: UnitQuaternion::identity(),
            w_ib_b: Vec3::zeros(),
            int_v: Vec3::zeros(),
            int_w: Vec3::zeros(),
            fb: [Vec3::zeros(); 3],
        };
        Self {
            buf: vec![e; HISTORY_LEN],
            head: 0,
            len: 0,
            fb: [Vec3::zeros(); 3],
        }
    }

    /// No storage (allocates nothing): a placeholder to move out of.
    pub fn none() -> Self {
        Self {
            buf: Vec::new(),
            head: 0,
            len: 0,
            fb: [Vec3::zeros(); 3],
        }
    }

    /// Forget everything and start again with `s` (no allocation).
    pub fn restart(&mut self, s: &NavState) {
        assert_eq!(self.buf.len(), HISTORY_LEN, "history without storage");
        self.head = 0;
        self.len = 1;
        self.fb = [Vec3::zeros(); 3];
        self.buf[0] = Entry {
            t_s: s.t_s,
            v_n: s.v_n,
            q_nb: s.q_nb,
            w_ib_b: Vec3::zeros(),
            int_v: Vec3::zeros(),
            int_w: Vec3::zeros(),
            fb: [Vec3::zeros(); 3],
        };
    }

    fn at(&self, i: usize) -> &Entry {
        // i = 0 is the oldest.
        &self.buf[(self.head + HISTORY_LEN + 1 - self.len + i) % HISTORY_LEN]
    }

    /// Append the epoch `s` reached with the bias-corrected angle increment `d_theta_b`.
    pub fn push(&mut self, s: &NavState, d_theta_b: &Vec3) {
        let last = *self.at(self.len - 1);
        let dt = s.t_s - last.t_s;
        let e = Entry {
            t_s: s.t_s,
            v_n: s.v_n,
            q_nb: s.q_nb,
            w_ib_b: if dt > 0.0 {
                d_theta_b / dt
            } else {
                last.w_ib_b
            },
            int_v: last.int_v + (last.v_n + s.v_n) * (0.5 * dt),
            int_w: last.int_w + d_theta_b,
            fb: self.fb,
        };
        self.head = (self.head + 1) % HISTORY_LEN;
        self.buf[self.head] = e;
        self.len = (self.len + 1).min(HISTORY_LEN);
    }

    /// Record a closed-loop correction: `q <- exp(phi) q`, `v <- v - dv`,
    /// gyro bias `+= dbg` (A.4).
    pub fn feedback(&mut self, phi: &Vec3, dv: &Vec3, dbg: &Vec3) {
        self.fb[0] += dv;
        self.fb[1] += phi;
        self.fb[2] += dbg;
    }

    /// Oldest and newest epoch times.
    pub fn span(&self) -> (f64, f64) {
        (self.at(0).t_s, self.at(self.len - 1).t_s)
    }

    /// Index `k >= 1` of the interval `(t_{k-1}, t_k]` holding `t`
    /// (the first one for `t` at the oldest epoch). `None` outside.
    fn interval(&self, t: f64) -> Option<usize> {
        let (t0, t1) = self.span();
        if self.len < 2 || t < t0 || t > t1 {
            return None;
        }
        (1..self.len)
            .rev()
            .find(|&k| self.at(k - 1).t_s < t)
            .or(Some(1))
    }

    /// `int_v`, `int_w` and `v` at time `t` inside interval `k`.
    fn integrals(&self, k: usize, t: f64) -> (Vec3, Vec3, Vec3) {
        let (a, b) = (self.at(k - 1), self.at(k));
        let dt = b.t_s - a.t_s;
        let s = t - a.t_s;
        let alpha = if dt > 0.0 { s / dt } else { 1.0 };
        let v = a.v_n + (b.v_n - a.v_n) * alpha;
        let int_v = a.int_v + a.v_n * s + (b.v_n - a.v_n) * (0.5 * s * alpha);
        (int_v, a.int_w + b.w_ib_b * s, v)
    }

    /// The INS over `[t - h, t + h]`, corrected by the feedback since; `None`
    /// when the history does not cover the window. With `h = 0` it is the
    /// state at `t` (velocity linear, attitude slerped, the rate linear
    /// between interval midpoints, the acceleration of the interval).
    pub fn window(&self, t: f64, h: f64) -> Option<InsWindow> {
        let k = self.interval(t)?;
        let (a, b) = (self.at(k - 1), self.at(k));
        let dt = (b.t_s - a.t_s).max(1e-9);
        let alpha = ((t - a.t_s) / dt).clamp(0.0, 1.0);
        // Feedback applied since an epoch was stored.
        let since = |e: &Entry| {
            [
                self.fb[0] - e.fb[0],
                self.fb[1] - e.fb[1],
                self.fb[2] - e.fb[2],
            ]
        };
        let (da, db) = (since(a), since(b));
        if h > 0.0 {
            let (ka, kb) = (self.interval(t - h)?, self.interval(t + h)?);
            let (va, wa, _) = self.integrals(ka, t - h);
            let (vc, wc, _) = self.integrals(k, t);
            let (vb, wb, _) = self.integrals(kb, t + h);
            let (v1, v2) = ((vc - va) / h, (vb - vc) / h);
            let (w1, w2) = ((wc - wa) / h, (wb - wc) / h);
            // One correction for the whole window (the feedback within it is
            // what a few updates add: negligible against the window means).
            return Some(InsWindow {
                v_n: (v1 + v2) * 0.5 - db[0],
                q_nb: quat_exp(&db[1]) * slerp(&a.q_nb, &b.q_nb, alpha),
                w_ib_b: (w1 + w2) * 0.5 - db[2],
                acc_n: (v2 - v1) / h,
                w_dot_b: (w2 - w1) / h,
            });
        }
        // At a point, each epoch with its own correction (as the state at
        // the interval's start and end are).
        let (va, vb) = (a.v_n - da[0], b.v_n - db[0]);
        let q = slerp(
            &(quat_exp(&da[1]) * a.q_nb),
            &(quat_exp(&db[1]) * b.q_nb),
            alpha,
        );
        // Rates are interval means: linear between the midpoints.
        let mid = b.t_s - 0.5 * dt;
        let (w0, w1) = if k >= 2 {
            (a.w_ib_b, b.w_ib_b)
        } else {
            (b.w_ib_b, b.w_ib_b)
        };
        let w = b.w_ib_b + (w1 - w0) * ((t - mid) / dt) - db[2];
        Some(InsWindow {
            v_n: va + (vb - va) * alpha,
            q_nb: q,
            w_ib_b: w,
            acc_n: (vb - va) / dt,
            w_dot_b: (w1 - w0) / dt,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::types::Geodetic;

    fn state(t: f64, v: Vec3) -> NavState {
        NavState {
            t_s: t,
            q_nb: UnitQuaternion::identity(),
            v_n: v,
            pos: Geodetic::from_deg(0.0, 0.0, 0.0),
        }
    }

    #[test]
    fn window_means_of_a_quadratic_velocity_and_a_linear_rate() {
        // v = (t^2, 2t, 0), rate = (0, 0, 0.1 + 0.2 t): window means are
        // exact for the rate (piecewise constant integrated exactly) and
        // within the piecewise-linear error for v.
        let dt = 0.005;
        let mut h = History::new(&state(0.0, Vec3::zeros()));
        for k in 1..=100 {
            let t = k as f64 * dt;
            let tm = t - 0.5 * dt;
            h.push(
                &state(t, Vec3::new(t * t, 2.0 * t, 0.0)),
                &Vec3::new(0.0, 0.0, (0.1 + 0.2 * tm) * dt),
            );
        }
        let (t, hw) = (0.3, 0.02);
        let w = h.window(t, hw).unwrap();
        let mean_v0 = ((t + hw).powi(3) - (t - hw).powi(3)) / (3.0 * 2.0 * hw);
        assert!((w.v_n[0] - mean_v0).abs() < 1e-5, "{}", w.v_n[0] - mean_v0);
        assert!((w.v_n[1] - 2.0 * t).abs() < 1e-12);
        assert!((w.w_ib_b[2] - (0.1 + 0.2 * t)).abs() < 1e-12);
        assert!((w.acc_n[1] - 2.0).abs() < 1e-9);
        assert!((w.w_dot_b[2] - 0.2).abs() < 1e-9);
        // At a point: linear velocity, the rate between midpoints.
        let p = h.window(0.3012, 0.0).unwrap();
        assert!((p.v_n[1] - 2.0 * 0.3012).abs() < 1e-12);
        assert!((p.w_ib_b[2] - (0.1 + 0.2 * 0.3012)).abs() < 1e-12);
        // Outside the history.
        assert!(h.window(0.49, 0.02).is_none());
        assert!(h.window(-0.1, 0.0).is_none());
    }

    #[test]
    fn feedback_corrects_stored_epochs_and_old_ones_fall_out() {
        let dt = 0.005;
        let mut h = History::new(&state(0.0, Vec3::zeros()));
        for k in 1..=10 {
            h.push(
                &state(k as f64 * dt, Vec3::new(1.0, 0.0, 0.0)),
                &Vec3::zeros(),
            );
        }
        h.feedback(&Vec3::zeros(), &Vec3::new(0.25, 0.0, 0.0), &Vec3::zeros());
        let w = h.window(0.03, 0.0).unwrap();
        assert!((w.v_n[0] - 0.75).abs() < 1e-12);
        for k in 11..=(HISTORY_LEN + 20) {
            h.push(
                &state(k as f64 * dt, Vec3::new(0.75, 0.0, 0.0)),
                &Vec3::zeros(),
            );
        }
        let (t0, t1) = h.span();
        assert!((t1 - t0 - (HISTORY_LEN - 1) as f64 * dt).abs() < 1e-9);
        assert!((h.window(t1 - 0.01, 0.0).unwrap().v_n[0] - 0.75).abs() < 1e-12);
    }
}
