//! Sensor error models: IMU (constant bias, angle/velocity random walk),
//! 1D-LDV (scale factor, exact misalignment, noise), GNSS-like reference.
use nav_core::earth::G0;
use nav_core::Vec3;

/// IMU errors added to the exact increments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuErrors {
    /// Constant gyro bias, rad/s, b axes.
    pub gyro_bias_b: Vec3,
    /// Constant accelerometer bias, m/s^2, b axes.
    pub accel_bias_b: Vec3,
    /// Angle random walk, rad/sqrt(s).
    pub arw: f64,
    /// Velocity random walk, (m/s)/sqrt(s).
    pub vrw: f64,
}

impl ImuErrors {
    /// No errors at all.
    pub fn none() -> Self {
        Self {
            gyro_bias_b: Vec3::zeros(),
            accel_bias_b: Vec3::zeros(),
            arw: 0.0,
            vrw: 0.0,
        }
    }

    /// The paper's navigation-grade IMU: gyro bias 0.03 deg/h and accelerometer
    /// bias 5e-5 g on every axis (signs mixed), ARW 0.002 deg/sqrt(h),
    /// VRW 5 ug/sqrt(Hz).
    pub fn navigation_grade() -> Self {
        let eps = 0.03f64.to_radians() / 3600.0;
        let nab = 5e-5 * G0;
        Self {
            gyro_bias_b: Vec3::new(eps, -eps, eps),
            accel_bias_b: Vec3::new(-nab, nab, nab),
            arw: 0.002f64.to_radians() / 60.0,
            vrw: 5e-6 * G0,
        }
    }
}

impl ImuErrors {
    /// Navigation-grade noise with biases drawn per axis from N(0, spec^2)
    /// (0.03 deg/h, 5e-5 g) with their own seed: for Monte-Carlo runs.
    pub fn navigation_grade_random(seed: u64) -> Self {
        use rand::SeedableRng;
        use rand_distr::{Distribution, StandardNormal};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x4249_4153);
        let mut g = || -> f64 { StandardNormal.sample(&mut rng) };
        let eps = 0.03f64.to_radians() / 3600.0;
        let nab = 5e-5 * G0;
        Self {
            gyro_bias_b: Vec3::new(g(), g(), g()) * eps,
            accel_bias_b: Vec3::new(g(), g(), g()) * nab,
            ..Self::navigation_grade()
        }
    }
}

/// 1D-LDV error model and timing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LdvModel {
    /// Scale-factor error: reading = (1 + dk) * forward speed of O_m.
    pub dk: f64,
    /// Pitch misalignment of m relative to b, rad.
    pub phi_x: f64,
    /// Heading misalignment of m relative to b, rad.
    pub phi_z: f64,
    /// White noise, fraction of speed (1 sigma).
    pub noise_frac: f64,
    /// Output rate, Hz.
    pub rate_hz: f64,
    /// Offset of the LDV sample times from the IMU grid, s.
    pub t_offset_s: f64,
}

impl LdvModel {
    /// The paper's values: dk = -3e-4, phi = (0.324, -0.832) deg, 0.1 % noise, 100 Hz.
    pub fn paper() -> Self {
        Self {
            dk: -3e-4,
            phi_x: 0.324f64.to_radians(),
            phi_z: (-0.832f64).to_radians(),
            noise_frac: 1e-3,
            rate_hz: 100.0,
            t_offset_s: 0.0,
        }
    }
}

/// GNSS-like position reference of O_b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceModel {
    /// Rate, Hz.
    pub rate_hz: f64,
    /// Horizontal noise per axis, m (1 sigma).
    pub sigma_h_m: f64,
    /// Vertical noise, m (1 sigma).
    pub sigma_v_m: f64,
}

impl Default for ReferenceModel {
    fn default() -> Self {
        Self {
            rate_hz: 10.0,
            sigma_h_m: 0.02,
            sigma_v_m: 0.04,
        }
    }
}

/// LDV faults: periodic dropouts (the beam loses the road) and outliers.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LdvFaults {
    /// Time of the first dropout, s.
    pub first_dropout_s: f64,
    /// Period of dropouts, s (0 = none).
    pub dropout_every_s: f64,
    /// Length of each dropout, s.
    pub dropout_len_s: f64,
    /// Probability of an outlier per reading while moving.
    pub outlier_prob: f64,
    /// Outlier size, m/s (added with a random sign).
    pub outlier_mps: f64,
}
