//! Time of an LDV reading on the IMU clock, eq. (L.17)-(L.19) of
//! `docs/ldv-filter.md`: the LDV averages over a window and reports late,
//! and its clock and the IMU's crystal run at rates a few tens of ppm apart.
//! A reading stamped `t_l` (LDV clock) describes the INS over the window
//! centred at `tau = t_l - d(t_l)` (IMU clock), with
//! `d(t) = delay + rate (t - t_ref)`; `delay` and `rate` are filter states
//! ([`crate::idx::DELAY`], [`crate::idx::CLOCK_RATE`]).

/// What the LDV's data sheet and the installation say about time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LdvTiming {
    /// Estimate the delay and the clock rate (states [`crate::idx::TIME`]);
    /// off: the reading is taken at its stamp (the paper's model).
    pub estimate: bool,
    /// The LDV's averaging window, s.
    pub window_s: f64,
    /// The LDV's nominal latency from the end of its window to its stamp, s.
    pub latency_s: f64,
    /// Prior 1-sigma of the delay about `latency_s + window_s / 2`, s.
    pub delay_sigma_s: f64,
    /// Prior 1-sigma of the IMU-to-LDV clock rate (1 = 1e6 ppm).
    pub rate_sigma: f64,
    /// Width of the window the INS is averaged over, s: the body rate the
    /// lever arm sees, without the IMU case's vibration (L.18).
    pub ins_window_s: f64,
}

impl LdvTiming {
    /// The paper's model: the reading at its stamp, no states, no window.
    pub fn at_stamp() -> Self {
        Self {
            estimate: false,
            window_s: 0.0,
            latency_s: 0.0,
            delay_sigma_s: 0.0,
            rate_sigma: 0.0,
            ins_window_s: 0.0,
        }
    }

    /// Prior mean of the delay: the latency plus half the window (a window
    /// mean is the value at the window's centre to second order, (L.18)).
    pub fn delay_prior_s(&self) -> f64 {
        self.latency_s + 0.5 * self.window_s
    }

    /// Check the fields; the name of the first bad one.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        let nonneg = |f: &'static str, x: f64, max: f64| {
            if x.is_finite() && (0.0..=max).contains(&x) {
                Ok(())
            } else {
                Err((f, format!("must be in [0, {max}], got {x}")))
            }
        };
        nonneg("ldv.timing.window_s", self.window_s, 0.2)?;
        nonneg("ldv.timing.latency_s", self.latency_s, 0.2)?;
        nonneg("ldv.timing.delay_sigma_s", self.delay_sigma_s, 0.2)?;
        nonneg("ldv.timing.rate_sigma", self.rate_sigma, 1e-3)?;
        nonneg("ldv.timing.ins_window_s", self.ins_window_s, 0.1)?;
        if self.estimate && (self.delay_sigma_s == 0.0 || self.rate_sigma == 0.0) {
            return Err((
                "ldv.timing.delay_sigma_s",
                "estimated delay and rate need sigmas > 0".into(),
            ));
        }
        Ok(())
    }
}

impl Default for LdvTiming {
    /// For an LDV with no data-sheet timing: the delay 0 +- 20 ms, the
    /// clocks +- 100 ppm (two crystals of +- 50 ppm), the INS over 40 ms.
    fn default() -> Self {
        Self {
            estimate: true,
            window_s: 0.0,
            latency_s: 0.0,
            delay_sigma_s: 0.02,
            rate_sigma: 100e-6,
            ins_window_s: 0.04,
        }
    }
}

/// The estimated clock relation, (L.17).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ClockEstimate {
    /// Delay at `t_ref_s`, s.
    pub delay_s: f64,
    /// Rate of the delay, s/s (IMU-to-LDV clock rate).
    pub rate: f64,
    /// Reference time (the start of navigation), s.
    pub t_ref_s: f64,
}

impl ClockEstimate {
    /// The delay at LDV time `t_l`.
    pub fn delay_at(&self, t_l: f64) -> f64 {
        self.delay_s + self.rate * (t_l - self.t_ref_s)
    }

    /// IMU-clock time of the centre of the window of a reading stamped `t_l`.
    pub fn tau(&self, t_l: f64) -> f64 {
        t_l - self.delay_at(t_l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delay_grows_with_the_rate_and_a_bad_field_is_named() {
        let c = ClockEstimate {
            delay_s: 0.009,
            rate: 30e-6,
            t_ref_s: 100.0,
        };
        assert!((c.tau(1100.0) - (1100.0 - 0.009 - 0.03)).abs() < 1e-12);
        let t = LdvTiming {
            window_s: 0.01,
            latency_s: 0.004,
            ..LdvTiming::default()
        };
        assert!((t.delay_prior_s() - 0.009).abs() < 1e-15);
        assert!(t.check().is_ok());
        let bad = LdvTiming {
            latency_s: -1.0,
            ..t
        };
        assert_eq!(bad.check().unwrap_err().0, "ldv.timing.latency_s");
        assert!(LdvTiming::at_stamp().check().is_ok());
    }
}
