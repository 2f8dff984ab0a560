//! Stationary detector over a sliding window of IMU epochs, with an optional
//! speed gate. Test statistics (S.1): the standard deviation of |f| and the
//! largest |w| over the window. An IMU-only test cannot tell a perfectly
//! smooth constant-velocity run from standing still; on a real car vibration
//! separates them, and where a speed sensor is available the gate does.
use crate::types::ImuIncrement;

/// Detector thresholds.
#[derive(Debug, Clone, Copy)]
pub struct StationaryConfig {
    /// Maximum standard deviation of |f| over the window, m/s^2.
    pub accel_std_max: f64,
    /// Maximum |w_ib_b| of any epoch in the window, rad/s.
    pub gyro_max: f64,
    /// Maximum |speed| when a speed is supplied, m/s.
    pub speed_max: f64,
}

impl Default for StationaryConfig {
    fn default() -> Self {
        Self {
            accel_std_max: 0.02,
            gyro_max: 0.2f64.to_radians(),
            speed_max: 0.05,
        }
    }
}

/// Sliding-window detector; `W` epochs, fixed storage.
#[derive(Debug, Clone)]
pub struct StationaryDetector<const W: usize> {
    cfg: StationaryConfig,
    f_norm: [f64; W],
    w_norm: [f64; W],
    head: usize,
    len: usize,
    speed: Option<f64>,
}

impl<const W: usize> StationaryDetector<W> {
    /// New detector.
    pub fn new(cfg: StationaryConfig) -> Self {
        Self {
            cfg,
            f_norm: [0.0; W],
            w_norm: [0.0; W],
            head: 0,
            len: 0,
            speed: None,
        }
    }

    /// Add an IMU epoch.
    pub fn push_imu(&mut self, inc: &ImuIncrement) {
        self.f_norm[self.head] = inc.d_v_b.norm() / inc.dt_s;
        self.w_norm[self.head] = inc.d_theta_b.norm() / inc.dt_s;
        self.head = (self.head + 1) % W;
        self.len = (self.len + 1).min(W);
    }

    /// Latest speed from another sensor (m/s).
    pub fn push_speed(&mut self, speed_mps: f64) {
        self.speed = Some(speed_mps);
    }

    /// Whether the window is full and every test passes.
    pub fn is_stationary(&self) -> bool {
        if self.len < W {
            return false;
        }
        let n = W as f64;
        let mean = self.f_norm.iter().sum::<f64>() / n;
        let var = self.f_norm.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let wmax = self.w_norm.iter().fold(0.0f64, |a, &b| a.max(b));
        let speed_ok = self.speed.is_none_or(|s| s.abs() <= self.cfg.speed_max);
        var.sqrt() <= self.cfg.accel_std_max && wmax <= self.cfg.gyro_max && speed_ok
    }
}
