//! Two LDV readings per update, eq. (L.15b) of `docs/ldv-filter.md`: a
//! moving reading's measurement (residual, Jacobian, configured noise) is held
//! until the next one, and the update takes their mean. The NHC rows'
//! noise is correlated over 50 ms or more and the INS windows of two
//! readings 10 ms apart overlap, so the pair carries nearly the
//! information of its two readings, for half the covariance work. A
//! reading whose partner does not come in time is fused alone, with the
//! variance of one reading. Pure, fixed-size, no allocation.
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

/// A reading waiting for its partner.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Held {
    pub(crate) reading: Reading,
    /// IMU time of the epoch it was measured at, s.
    pub(crate) at_s: f64,
}

impl Held {
    /// Whether reading `tau_s` (IMU-clock window centre) is its partner.
    pub(crate) fn pairs_with(&self, tau_s: f64) -> bool {
        let d = tau_s - self.reading.tau_s;
        d > 0.0 && d <= MAX_PAIR_GAP_S
    }

    /// Whether it has waited too long at IMU time `t_s`.
    pub(crate) fn stale_at(&self, t_s: f64) -> bool {
        t_s - self.at_s > MAX_HOLD_S
    }
}

/// One update's measurement: the mean of `k` readings, eq. (L.15b).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Group {
    pub(crate) z: Vec3,
    pub(crate) h: HMat,
    /// `c_nm` of the last reading (the rows' axes).
    pub(crate) c_nm: Mat3,
    /// Mean reading, m/s.
    pub(crate) y_mps: f64,
    /// Time stamp of the last reading, s.
    pub(crate) t_s: f64,
    /// Per-row configured variance of an update of `per_update` readings
    /// (m axes: lateral, forward, vertical), (m/s)^2: the start of the
    /// measured row noise and the base of its bounds (L.10c).
    pub(crate) var_c: [f64; 3],
    /// Factor on that variance for this group: `per_update / k` (a lone
    /// reading of a pair has the variance of one reading).
    pub(crate) scale: f64,
    /// Readings in it.
    pub(crate) readings: u64,
    /// Whether it is a full update, whose residuals feed the row-noise
    /// statistics (a lone one would mix two kinds of update in them).
    pub(crate) full: bool,
}

impl Group {
    /// The group of `first` and, if any, `second`, for updates of
    /// `per_update` readings with the NHC rows' per-reading variances
    /// `var_lat`, `var_up`. The mean of `k` readings is `z = H x + mean n`
    /// with `H` their mean (the error state is the same for both to the
    /// 10 ms between them); a row's variance per update is `1/per_update`
    /// of a reading's (the same noise density, (L.15b)).
    pub(crate) fn of(
        first: &Reading,
        second: Option<&Reading>,
        per_update: u32,
        var_lat: f64,
        var_up: f64,
    ) -> Self {
        let per = f64::from(per_update.max(1));
        let (z, h, c_nm, y, t, var_fwd_sum, k) = match second {
            None => (
                first.z,
                first.h,
                first.c_nm,
                first.y_mps,
                first.t_s,
                first.var_fwd,
                1.0,
            ),
            Some(s) => (
                (first.z + s.z) * 0.5,
                (first.h + s.h) * 0.5,
                s.c_nm,
                0.5 * (first.y_mps + s.y_mps),
                s.t_s,
                first.var_fwd + s.var_fwd,
                2.0,
            ),
        };
        Self {
            z,
            h,
            c_nm,
            y_mps: y,
            t_s: t,
            // The LDV row's independent reading noise: sum / (k per).
            var_c: [var_lat / per, var_fwd_sum / (k * per), var_up / per],
            scale: per / k,
            readings: k as u64,
            full: (k - per).abs() < 0.5,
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
            c_nm: Mat3::identity(),
            y_mps: 10.0 + z,
            var_fwd,
        }
    }

    #[test]
    fn a_pair_is_the_mean_with_the_variance_of_one_update() {
        let (a, b) = (reading(1.0, 1.0, 4e-6), reading(1.01, 3.0, 6e-6));
        let g = Group::of(&a, Some(&b), 2, 1.44e-4, 1.0e-4);
        assert_eq!(g.z, Vec3::new(2.0, 4.0, -2.0));
        assert_eq!(g.h, HMat::from_element(2.0));
        assert_eq!((g.y_mps, g.t_s, g.readings, g.full), (12.0, 1.014, 2, true));
        // NHC: half a reading's variance; LDV: the variance of a mean of two
        // independent readings.
        assert_eq!([g.var_c[0], g.var_c[2]], [0.72e-4, 0.5e-4]);
        assert!((g.var_c[1] - 2.5e-6).abs() < 1e-18);
        assert_eq!(g.scale, 1.0);
    }

    #[test]
    fn a_lone_reading_keeps_the_variance_of_one_reading() {
        let a = reading(1.0, 1.0, 4e-6);
        let g = Group::of(&a, None, 2, 1.44e-4, 1.0e-4);
        assert!(!g.full && g.readings == 1);
        let var: Vec<f64> = g.var_c.iter().map(|f| f * g.scale).collect();
        assert_eq!(var, [1.44e-4, 4e-6, 1.0e-4]);
        // One reading per update: the reading as it is.
        let g1 = Group::of(&a, None, 1, 1.44e-4, 1.0e-4);
        assert!(g1.full && g1.scale == 1.0 && g1.var_c == [1.44e-4, 4e-6, 1.0e-4]);
    }

    #[test]
    fn partners_are_consecutive_and_close_and_a_held_reading_goes_stale() {
        let h = Held {
            reading: reading(1.0, 1.0, 4e-6),
            at_s: 1.03,
        };
        assert!(h.pairs_with(1.01) && h.pairs_with(1.02));
        assert!(!h.pairs_with(1.0) && !h.pairs_with(0.99) && !h.pairs_with(1.03));
        assert!(!h.stale_at(1.06) && h.stale_at(1.071));
    }
}
