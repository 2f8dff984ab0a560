//! Several LDV readings per update (ten in the realistic model), eq. (L.15b)
//! of `docs/ldv-filter.md`: a moving reading's measurement (residual,
//! Jacobian, configured noise) is held and summed with the next ones, and
//! the update takes their mean. Over 0.1 s the mean is a boxcar on both the
//! lever arms' regressor (the gyro rate) and the residual, so the IMU
//! case's vibration (5-60 Hz), which is in both, no longer biases the lever
//! arms (an error in variables); the body's own motion below 2 Hz passes.
//! Held readings whose next one does not come in time are fused as they
//! are, with the variance of their number. Pure, fixed-size, no allocation.
use crate::ldv_meas::HMat;
use crate::types::{Mat3, Vec3};

/// Longest interval between the window centres of two readings fused
/// together, s (a 100 Hz LDV's readings are 10 ms apart, a 50 Hz one's 20).
pub(crate) const MAX_PAIR_GAP_S: f64 = 0.025;

/// Longest a held reading waits for its partner, in IMU time from when it
/// was measured, s: its residual and Jacobian describe the error state of
/// then, which moves by `G` of (L.11'') meanwhile (over 40 ms, `f dt` is
/// 0.4 m/s per rad of tilt: 4e-5 m/s for a 0.006 deg tilt error, against
/// rows of several mm/s).
pub(crate) const MAX_HOLD_S: f64 = 0.04;

/// One moving reading's measurement (n axes), as the update takes it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Reading {
    /// IMU-clock time of its window centre, s (L.17).
    pub(crate) tau_s: f64,
    /// Its LDV time stamp, s.
    pub(crate) t_s: f64,
    /// Residual `Z` of (L.5).
    pub(crate) z: Vec3,
    /// Jacobian of (L.6)-(L.8), (L.19).
    pub(crate) h: HMat,
    /// `c_nm` of (L.1) at the reading.
    pub(crate) c_nm: Mat3,
    /// The reading, m/s.
    pub(crate) y_mps: f64,
    /// The LDV row's configured variance of this reading, (m/s)^2.
    pub(crate) var_fwd: f64,
}

/// Moving readings waiting for the rest of their update (L.15b): the sums
/// of their measurements.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Held {
    z: Vec3,
    h: HMat,
    c_nm: Mat3,
    y_sum: f64,
    var_fwd_sum: f64,
    n: u32,
    /// Readings of a full update.
    per: u32,
    last_tau_s: f64,
    last_t_s: f64,
    /// IMU time of the epoch the first reading was measured at, s.
    first_at_s: f64,
    /// IMU time of the epoch the last reading was measured at, s.
    last_at_s: f64,
}

impl Held {
    /// Start an update of `per_update` readings with `r`, measured at IMU
    /// time `at_s`.
    pub(crate) fn start(r: &Reading, at_s: f64, per_update: u32) -> Self {
        Self {
            z: r.z,
            h: r.h,
            c_nm: r.c_nm,
            y_sum: r.y_mps,
            var_fwd_sum: r.var_fwd,
            n: 1,
            per: per_update.max(1),
            last_tau_s: r.tau_s,
            last_t_s: r.t_s,
            first_at_s: at_s,
            last_at_s: at_s,
        }
    }

    /// Add `r` (a reading that [`Held::joined_by`] accepts), measured at
    /// IMU time `at_s`. The rows' axes are those of the middle reading of
    /// a full update (`per/2 + 1`, counted from 1: of a pair, the second).
    pub(crate) fn add(&mut self, r: &Reading, at_s: f64) {
        self.z += r.z;
        self.h += r.h;
        self.y_sum += r.y_mps;
        self.var_fwd_sum += r.var_fwd;
        self.n += 1;
        if self.n == self.per / 2 + 1 {
            self.c_nm = r.c_nm;
        }
        self.last_tau_s = r.tau_s;
        self.last_t_s = r.t_s;
        self.last_at_s = at_s;
    }

    /// Whether it holds a full update's readings.
    pub(crate) fn is_full(&self) -> bool {
        self.n >= self.per
    }

    /// Whether reading `tau_s` (IMU-clock window centre) is the next one.
    pub(crate) fn joined_by(&self, tau_s: f64) -> bool {
        let d = tau_s - self.last_tau_s;
        d > 0.0 && d <= MAX_PAIR_GAP_S
    }

    /// Whether it has waited too long at IMU time `t_s`: the next reading
    /// did not come within [`MAX_HOLD_S`] of the last, or the first was
    /// measured longer ago than a full update's readings may span beyond
    /// a pair's (`(per - 2)` gaps of [`MAX_PAIR_GAP_S`]) plus that.
    pub(crate) fn stale_at(&self, t_s: f64) -> bool {
        let span_s = f64::from(self.per.saturating_sub(2)) * MAX_PAIR_GAP_S;
        t_s - self.last_at_s > MAX_HOLD_S || t_s - self.first_at_s > span_s + MAX_HOLD_S
    }
}

/// One update's measurement: the mean of `k` readings, eq. (L.15b).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Group {
    pub(crate) z: Vec3,
    pub(crate) h: HMat,
    /// `c_nm` of the middle reading (the rows' axes).
    pub(crate) c_nm: Mat3,
    /// Mean reading, m/s.
    pub(crate) y_mps: f64,
    /// Time stamp of the last reading, s.
    pub(crate) t_s: f64,
    /// Per-row configured variance of an update of `per_update` readings
    /// (m axes: lateral, forward, vertical), (m/s)^2: the start of the
    /// measured row noise and the base of its bounds (L.10c).
    pub(crate) var_c: [f64; 3],
    /// Factor on that variance for this group: `per_update / k` (a group
    /// cut short has the variance of its `k` readings).
    pub(crate) scale: f64,
    /// Readings in it.
    pub(crate) readings: u64,
    /// Whether it is a full update, whose residuals feed the row-noise
    /// statistics (a short one would mix two kinds of update in them).
    pub(crate) full: bool,
}

impl Group {
    /// The mean of the held readings, for updates of `per_update` readings
    /// (the held's) with the NHC rows' per-reading variances `var_lat`, `var_up`. The
    /// mean of `k` readings is `z = H x + mean n` with `H` their mean (the
    /// error state is the same for all of them to the update's span); a
    /// row's variance per update is `1/per_update` of a reading's (the same
    /// noise density, (L.15b)).
    pub(crate) fn of(held: &Held, var_lat: f64, var_up: f64) -> Self {
        let per = f64::from(held.per);
        let k = f64::from(held.n.max(1));
        Self {
            z: held.z / k,
            h: held.h / k,
            c_nm: held.c_nm,
            y_mps: held.y_sum / k,
            t_s: held.last_t_s,
            // The LDV row's independent reading noise: sum / (k per).
            var_c: [var_lat / per, held.var_fwd_sum / (k * per), var_up / per],
            scale: per / k,
            readings: held.n as u64,
            full: held.is_full(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(tau_s: f64, z: f64, var_fwd: f64) -> Reading {
        Reading {
            tau_s,
            t_s: tau_s + 0.004,
            z: Vec3::new(z, 2.0 * z, -z),
            h: HMat::from_element(z),
            c_nm: Mat3::identity() * z,
            y_mps: 10.0 + z,
            var_fwd,
        }
    }

    #[test]
    fn a_pair_is_the_mean_with_the_variance_of_one_update() {
        let (a, b) = (reading(1.0, 1.0, 4e-6), reading(1.01, 3.0, 6e-6));
        let mut held = Held::start(&a, 1.03, 2);
        assert!(!held.is_full() && held.joined_by(1.01));
        held.add(&b, 1.04);
        assert!(held.is_full());
        let g = Group::of(&held, 1.44e-4, 1.0e-4);
        assert_eq!(g.z, Vec3::new(2.0, 4.0, -2.0));
        assert_eq!(g.h, HMat::from_element(2.0));
        // The rows' axes of a pair: the second reading's.
        assert_eq!(g.c_nm, b.c_nm);
        assert_eq!((g.y_mps, g.t_s, g.readings, g.full), (12.0, 1.014, 2, true));
        // NHC: half a reading's variance; LDV: the variance of a mean of two
        // independent readings.
        assert_eq!([g.var_c[0], g.var_c[2]], [0.72e-4, 0.5e-4]);
        assert!((g.var_c[1] - 2.5e-6).abs() < 1e-18);
        assert_eq!(g.scale, 1.0);
    }

    #[test]
    fn ten_readings_are_their_mean_with_a_tenth_of_a_readings_variance() {
        let mut held = Held::start(&reading(1.0, 0.0, 4e-6), 1.03, 10);
        for k in 1..10 {
            let tau = 1.0 + 0.01 * f64::from(k);
            assert!(held.joined_by(tau) && !held.is_full() && !held.stale_at(tau + 0.03));
            held.add(&reading(tau, f64::from(k), 4e-6), tau + 0.03);
        }
        assert!(held.is_full());
        let g = Group::of(&held, 1.44e-4, 1.0e-4);
        assert_eq!(g.z, Vec3::new(4.5, 9.0, -4.5));
        assert_eq!(g.h, HMat::from_element(4.5));
        // The middle reading's axes: the sixth (counted from 1).
        assert_eq!(g.c_nm, Mat3::identity() * 5.0);
        assert_eq!((g.readings, g.full, g.scale), (10, true, 1.0));
        assert!((g.var_c[0] - 1.44e-5).abs() < 1e-18 && (g.var_c[1] - 4e-7).abs() < 1e-20);
    }

    #[test]
    fn a_group_cut_short_keeps_the_variance_of_its_readings() {
        let a = reading(1.0, 1.0, 4e-6);
        let g = Group::of(&Held::start(&a, 1.03, 2), 1.44e-4, 1.0e-4);
        assert!(!g.full && g.readings == 1);
        let var: Vec<f64> = g.var_c.iter().map(|f| f * g.scale).collect();
        assert_eq!(var, [1.44e-4, 4e-6, 1.0e-4]);
        // One reading per update: the reading as it is.
        let g1 = Group::of(&Held::start(&a, 1.03, 1), 1.44e-4, 1.0e-4);
        assert!(g1.full && g1.scale == 1.0 && g1.var_c == [1.44e-4, 4e-6, 1.0e-4]);
        // Four of ten: each row's variance that of a mean of four readings.
        let mut h = Held::start(&a, 1.03, 10);
        for k in 1..4 {
            h.add(&reading(1.0 + 0.01 * f64::from(k), 1.0, 4e-6), 1.03);
        }
        let g4 = Group::of(&h, 1.44e-4, 1.0e-4);
        assert!(!g4.full && g4.readings == 4 && g4.scale == 2.5);
        assert!((g4.var_c[0] * g4.scale - 0.36e-4).abs() < 1e-18);
        assert!((g4.var_c[1] * g4.scale - 1e-6).abs() < 1e-18);
    }

    #[test]
    fn the_next_reading_is_consecutive_and_close_and_a_held_group_goes_stale() {
        let h = Held::start(&reading(1.0, 1.0, 4e-6), 1.03, 2);
        assert!(h.joined_by(1.01) && h.joined_by(1.02));
        assert!(!h.joined_by(1.0) && !h.joined_by(0.99) && !h.joined_by(1.03));
        assert!(!h.stale_at(1.06) && h.stale_at(1.071));
        // Ten per update: stale 40 ms after the last reading, or once the
        // first is older than eight more gaps of 25 ms plus that.
        let mut t = Held::start(&reading(1.0, 1.0, 4e-6), 1.03, 10);
        assert!(t.stale_at(1.071));
        for k in 1..9 {
            t.add(
                &reading(1.0 + 0.02 * f64::from(k), 1.0, 4e-6),
                1.03 + 0.02 * f64::from(k),
            );
        }
        assert!(!t.stale_at(1.2) && t.stale_at(1.251));
    }
}
