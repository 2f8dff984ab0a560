//! Stationary detector over a sliding window of IMU epochs, with an optional
//! speed gate. Test statistics (S.1): the standard deviation of |f| and the
//! largest |w| over the window. An IMU-only test cannot tell a perfectly
//! smooth constant-velocity run from standing still; on a real car vibration
//! separates them, and where a speed sensor is available the gate does.
//!
//! An idling engine shakes the IMU case by 0.05-0.15 m/s^2: far above a
//! fixed threshold on the spread of |f| that a quiet IMU needs. So the
//! accelerometer threshold is learnt (S.2): every full window in which the
//! speed sensor has read zero throughout and the gyros are quiet is a
//! window at rest; the threshold is [`REST_FACTOR`] times the median spread
//! of those windows (never below the configured one, never above
//! [`ACCEL_STD_CAP`]). Sways of people boarding fail the gyro test and are
//! not learnt.
use crate::types::ImuIncrement;

/// Learnt threshold over the median spread at rest (S.2).
pub const REST_FACTOR: f64 = 3.0;
/// The learnt accelerometer threshold never exceeds this, m/s^2.
pub const ACCEL_STD_CAP: f64 = 0.5;
/// Bins of the histogram of the spread at rest: 8 per decade from 1e-4.
const BINS: usize = 40;
const BINS_PER_DECADE: f64 = 8.0;
const BIN_LO: f64 = 1e-4;

/// Detector thresholds.
#[derive(Debug, Clone, Copy)]
pub struct StationaryConfig {
    /// Maximum standard deviation of |f| over the window, m/s^2 (the floor
    /// of the learnt threshold).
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
    /// Latest speed, and IMU epochs since a speed above the gate.
    speed: Option<f64>,
    slow_epochs: usize,
    /// Histogram of the spread of |f| in windows at rest (S.2).
    rest_hist: [u32; BINS],
    rest_windows: u32,
    accel_threshold: f64,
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
            slow_epochs: 0,
            rest_hist: [0; BINS],
            rest_windows: 0,
            accel_threshold: cfg.accel_std_max,
        }
    }

    /// Add an IMU epoch.
    pub fn push_imu(&mut self, inc: &ImuIncrement) {
        self.f_norm[self.head] = inc.d_v_b.norm() / inc.dt_s;
        self.w_norm[self.head] = inc.d_theta_b.norm() / inc.dt_s;
        self.head = (self.head + 1) % W;
        self.len = (self.len + 1).min(W);
        if self.speed.is_some() {
            self.slow_epochs += 1;
        }
        // A fresh window at rest every W epochs: learn from it.
        if self.head == 0 && self.len == W && self.slow_epochs >= W {
            let (std, wmax) = self.stats();
            if wmax <= self.cfg.gyro_max {
                self.learn(std);
            }
        }
    }

    /// Latest speed from another sensor (m/s).
    pub fn push_speed(&mut self, speed_mps: f64) {
        self.speed = Some(speed_mps);
        if speed_mps.abs() > self.cfg.speed_max {
            self.slow_epochs = 0;
        }
    }

    fn stats(&self) -> (f64, f64) {
        let n = W as f64;
        let mean = self.f_norm.iter().sum::<f64>() / n;
        let var = self.f_norm.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let wmax = self.w_norm.iter().fold(0.0f64, |a, &b| a.max(b));
        (var.sqrt(), wmax)
    }

    /// Fold a window's spread at rest into the histogram; new threshold.
    fn learn(&mut self, std: f64) {
        let b = ((std / BIN_LO).max(1.0).log10() * BINS_PER_DECADE) as usize;
        self.rest_hist[b.min(BINS - 1)] += 1;
        self.rest_windows += 1;
        // Median bin, its upper edge.
        let half = self.rest_windows.div_ceil(2);
        let mut acc = 0;
        let median_bin = self
            .rest_hist
            .iter()
            .position(|&c| {
                acc += c;
                acc >= half
            })
            .unwrap_or(0);
        let median = BIN_LO * 10f64.powf((median_bin + 1) as f64 / BINS_PER_DECADE);
        self.accel_threshold = (REST_FACTOR * median).clamp(self.cfg.accel_std_max, ACCEL_STD_CAP);
    }

    /// The accelerometer threshold in use, m/s^2 (S.2).
    pub fn accel_threshold(&self) -> f64 {
        self.accel_threshold
    }

    /// Windows at rest learnt from.
    pub fn rest_windows(&self) -> u32 {
        self.rest_windows
    }

    /// Whether the window is full and every test passes; with a speed
    /// sensor, its readings have stayed under the gate for the whole window.
    pub fn is_stationary(&self) -> bool {
        if self.len < W {
            return false;
        }
        let (std, wmax) = self.stats();
        let speed_ok = self
            .speed
            .is_none_or(|s| s.abs() <= self.cfg.speed_max && self.slow_epochs >= W);
        std <= self.accel_threshold && wmax <= self.cfg.gyro_max && speed_ok
    }
}
