//! The sensors' data sheets in their own units, as the CLI and fusiond's
//! TOML take them (`docs/services.md`, `[imu]` and `[ldv]`), and what they
//! set in the filter: the IMU states' priors (L.21), the bias drift's
//! random walk (F.7a), the LDV's window and latency and the clock priors
//! (L.17)-(L.18). Defaults: the paper's class of sensors.
use crate::error::NavError;
use crate::ldv_filter::LdvFilterConfig;

const ARCSEC: f64 = std::f64::consts::PI / 180.0 / 3600.0;
const DEG_H: f64 = std::f64::consts::PI / 180.0 / 3600.0;

/// Data-sheet values (1 sigma unless said).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorSpec {
    /// Gyro scale factor, ppm.
    pub gyro_scale_ppm: f64,
    /// Gyro non-orthogonality, arcsec.
    pub gyro_nonorth_arcsec: f64,
    /// Accelerometer scale factor, ppm.
    pub accel_scale_ppm: f64,
    /// Accelerometer non-orthogonality, arcsec.
    pub accel_nonorth_arcsec: f64,
    /// Gyro bias instability (Gauss-Markov sigma), deg/h.
    pub gyro_bias_drift_deg_h: f64,
    /// Accelerometer bias instability, micro-g.
    pub accel_bias_drift_ug: f64,
    /// Bias correlation time, s.
    pub bias_drift_tau_s: f64,
    /// LDV averaging window, ms.
    pub ldv_window_ms: f64,
    /// LDV latency from its window's end to its stamp, ms.
    pub ldv_latency_ms: f64,
    /// Prior sigma of the delay about latency + window / 2, ms.
    pub ldv_delay_sigma_ms: f64,
    /// Prior sigma of the IMU-to-LDV clock rate, ppm.
    pub clock_rate_sigma_ppm: f64,
}

impl Default for SensorSpec {
    fn default() -> Self {
        let d = LdvFilterConfig::default();
        let (g, a, tau) = crate::error_model::NAV_GRADE_DRIFT;
        Self {
            gyro_scale_ppm: d.imu.gyro_scale_sigma * 1e6,
            gyro_nonorth_arcsec: d.imu.gyro_nonorth_sigma_rad / ARCSEC,
            accel_scale_ppm: d.imu.accel_scale_sigma * 1e6,
            accel_nonorth_arcsec: d.imu.accel_nonorth_sigma_rad / ARCSEC,
            gyro_bias_drift_deg_h: g / DEG_H,
            accel_bias_drift_ug: a / crate::earth::G0 * 1e6,
            bias_drift_tau_s: tau,
            ldv_window_ms: d.timing.window_s * 1e3,
            ldv_latency_ms: d.timing.latency_s * 1e3,
            ldv_delay_sigma_ms: d.timing.delay_sigma_s * 1e3,
            clock_rate_sigma_ppm: d.timing.rate_sigma * 1e6,
        }
    }
}

impl SensorSpec {
    /// The data sheet of sensors whose biases do not drift (random
    /// constants): the simulator's ideal IMU.
    pub fn no_drift() -> Self {
        Self {
            gyro_bias_drift_deg_h: 0.0,
            accel_bias_drift_ug: 0.0,
            ..Self::default()
        }
    }

    /// Set the filter's IMU and LDV-timing model from the data sheets (the
    /// realistic model; the paper's has neither and is left as it is).
    /// A bad value is an error naming its field (`field_prefix` + name).
    pub fn apply(&self, cfg: &mut LdvFilterConfig) -> Result<(), NavError> {
        let fields: [(&'static str, f64); 11] = [
            ("gyro_scale_ppm", self.gyro_scale_ppm),
            ("gyro_nonorth_arcsec", self.gyro_nonorth_arcsec),
            ("accel_scale_ppm", self.accel_scale_ppm),
            ("accel_nonorth_arcsec", self.accel_nonorth_arcsec),
            ("gyro_bias_drift_deg_h", self.gyro_bias_drift_deg_h),
            ("accel_bias_drift_ug", self.accel_bias_drift_ug),
            ("bias_drift_tau_s", self.bias_drift_tau_s),
            ("ldv_window_ms", self.ldv_window_ms),
            ("ldv_latency_ms", self.ldv_latency_ms),
            ("ldv_delay_sigma_ms", self.ldv_delay_sigma_ms),
            ("clock_rate_sigma_ppm", self.clock_rate_sigma_ppm),
        ];
        for (field, x) in fields {
            if !(x.is_finite() && x >= 0.0) {
                return Err(NavError::Config {
                    field,
                    reason: format!("must be finite and >= 0, got {x}"),
                });
            }
        }
        if self.bias_drift_tau_s <= 0.0 {
            return Err(NavError::Config {
                field: "bias_drift_tau_s",
                reason: "must be > 0".into(),
            });
        }
        if cfg.imu.estimate {
            cfg.imu.gyro_scale_sigma = self.gyro_scale_ppm * 1e-6;
            cfg.imu.gyro_nonorth_sigma_rad = self.gyro_nonorth_arcsec * ARCSEC;
            cfg.imu.accel_scale_sigma = self.accel_scale_ppm * 1e-6;
            cfg.imu.accel_nonorth_sigma_rad = self.accel_nonorth_arcsec * ARCSEC;
            // On top of the random constants' small random walk (F.7).
            let base = crate::error_model::ImuNoise::navigation_grade();
            cfg.noise = crate::error_model::ImuNoise {
                gyro_bias_rw: base.gyro_bias_rw,
                accel_bias_rw: base.accel_bias_rw,
                ..cfg.noise
            }
            .with_bias_drift(
                self.gyro_bias_drift_deg_h * DEG_H,
                self.accel_bias_drift_ug * 1e-6 * crate::earth::G0,
                self.bias_drift_tau_s,
            );
        }
        if cfg.timing.estimate {
            cfg.timing.window_s = self.ldv_window_ms * 1e-3;
            cfg.timing.latency_s = self.ldv_latency_ms * 1e-3;
            cfg.timing.delay_sigma_s = self.ldv_delay_sigma_ms * 1e-3;
            cfg.timing.rate_sigma = self.clock_rate_sigma_ppm * 1e-6;
        }
        cfg.imu
            .check()
            .and_then(|()| cfg.timing.check())
            .map_err(|(field, reason)| NavError::Config { field, reason })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_round_trip_and_a_bad_value_is_named() {
        let mut c = LdvFilterConfig::default();
        let before = c;
        SensorSpec::default().apply(&mut c).unwrap();
        assert!((c.imu.gyro_scale_sigma - before.imu.gyro_scale_sigma).abs() < 1e-18);
        assert!((c.noise.accel_bias_rw - before.noise.accel_bias_rw).abs() < 1e-12);
        let bad = SensorSpec {
            ldv_latency_ms: f64::NAN,
            ..SensorSpec::default()
        };
        let e = bad.apply(&mut c).unwrap_err().to_string();
        assert!(e.contains("ldv_latency_ms"), "{e}");
        let mut paper = LdvFilterConfig::paper();
        SensorSpec::default().apply(&mut paper).unwrap();
        assert_eq!(paper, LdvFilterConfig::paper());
    }
}
