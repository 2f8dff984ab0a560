//! fusiond's TOML configuration (docs/services.md lists every field). Unknown
//! fields are errors; every check names its field.
use crate::FusionError;
use nav_core::calib::LdvModelKind;
use nav_core::ldv_filter::LdvFilterConfig;
use nav_core::navigator::NavigatorConfig;
use nav_core::preset::FilterModel;
use nav_core::settings::NavSettings;
use nav_core::settings::SpeedSensor;
use nav_core::spec::SensorSpec;
use nav_core::Geodetic;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

mod check;
pub use check::{filter_model, model_kind};

/// Where the vehicle stands for its static alignment.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Site {
    /// Latitude, deg.
    pub lat_deg: f64,
    /// Longitude, deg.
    pub lon_deg: f64,
    /// Ellipsoidal height, m.
    pub h_m: f64,
    /// Static alignment length, s.
    #[serde(default = "d_static")]
    pub static_s: f64,
}

/// Filter settings.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Filter {
    /// "realistic" (default), "paper" (alias "carrier-centre") or "traditional".
    pub model: String,
    /// With the paper model: estimate the tyre-slip coefficient.
    pub slip_state: bool,
    /// With the paper model: estimate the suspension pitch compliance.
    pub pitch_state: bool,
    /// The paper's small-angle misalignment `I - [phi x]` instead of the exact rotation.
    pub small_angle: bool,
    /// Lateral NHC noise, m/s (the realistic model's start: the measured
    /// noise stays above a sixth of it); default the model's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nhc_sigma_lat_mps: Option<f64>,
    /// Vertical NHC noise, m/s (the realistic model's start and the floor
    /// of its measured noise); default the model's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nhc_sigma_up_mps: Option<f64>,
    /// NIS gate (3 dof).
    pub gate_nis: f64,
    /// No update below this speed, m/s.
    pub min_speed_mps: f64,
}

/// Input timing (docs/services.md, "Input order" and "Gaps").
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Timing {
    /// Longest an IMU epoch waits for a late LDV reading, ms.
    pub reorder_window_ms: f64,
    /// Smallest interval between LDV readings, ms.
    pub ldv_min_interval_ms: f64,
    /// Nominal IMU interval, ms.
    pub imu_interval_ms: f64,
    /// No IMU sample for this long (reception time): IMU lost, ms.
    pub imu_timeout_ms: f64,
    /// No LDV reading for this long: LDV lost, inertial only, ms.
    pub ldv_timeout_ms: f64,
    /// IMU gaps up to this long are bridged at constant rate; longer ones restart the alignment, ms.
    pub max_bridge_ms: f64,
    /// During a static alignment, with the vehicle still seen at rest, IMU
    /// gaps up to this long only cost their samples (docs/services.md,
    /// "Gaps"); 0: such gaps restart the alignment like any other, ms.
    pub max_gap_at_rest_ms: f64,
    /// Added to the LDV's device time to put it on the IMU's, µs.
    pub ldv_clock_offset_us: i64,
}

/// Outputs.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Output {
    /// Publish the navigation state every Nth IMU epoch.
    pub nav_divisor: u32,
}

/// The IMU's data sheet (1 sigma), for the realistic model's IMU states
/// and bias drift (docs/services.md, `[imu]`).
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ImuSection {
    /// Gyro scale factor, ppm.
    pub gyro_scale_ppm: f64,
    /// Gyro non-orthogonality, arcsec.
    pub gyro_nonorth_arcsec: f64,
    /// Accelerometer scale factor, ppm.
    pub accel_scale_ppm: f64,
    /// Accelerometer non-orthogonality, arcsec.
    pub accel_nonorth_arcsec: f64,
    /// Gyro bias instability, deg/h.
    pub gyro_bias_drift_deg_h: f64,
    /// Accelerometer bias instability, micro-g.
    pub accel_bias_drift_ug: f64,
    /// Bias correlation time, s.
    pub bias_drift_tau_s: f64,
}

/// The LDV's timing (docs/services.md, `[ldv]`).
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct LdvSection {
    /// Averaging window, ms.
    pub window_ms: f64,
    /// Latency from the window's end to the stamp, ms.
    pub latency_ms: f64,
    /// Prior sigma of the delay, ms.
    pub delay_sigma_ms: f64,
    /// Prior sigma of the IMU-to-LDV clock rate, ppm.
    pub clock_rate_sigma_ppm: f64,
}

impl Default for ImuSection {
    fn default() -> Self {
        let d = SensorSpec::default();
        Self {
            gyro_scale_ppm: d.gyro_scale_ppm,
            gyro_nonorth_arcsec: d.gyro_nonorth_arcsec,
            accel_scale_ppm: d.accel_scale_ppm,
            accel_nonorth_arcsec: d.accel_nonorth_arcsec,
            gyro_bias_drift_deg_h: d.gyro_bias_drift_deg_h,
            accel_bias_drift_ug: d.accel_bias_drift_ug,
            bias_drift_tau_s: d.bias_drift_tau_s,
        }
    }
}

impl Default for LdvSection {
    fn default() -> Self {
        let d = SensorSpec::default();
        Self {
            window_ms: d.ldv_window_ms,
            latency_ms: d.ldv_latency_ms,
            delay_sigma_ms: d.ldv_delay_sigma_ms,
            clock_rate_sigma_ppm: d.clock_rate_sigma_ppm,
        }
    }
}

impl FusionConfig {
    /// The data sheets as nav-core takes them.
    pub fn sensor_spec(&self) -> SensorSpec {
        let (i, l) = (&self.imu, &self.ldv);
        SensorSpec {
            gyro_scale_ppm: i.gyro_scale_ppm,
            gyro_nonorth_arcsec: i.gyro_nonorth_arcsec,
            accel_scale_ppm: i.accel_scale_ppm,
            accel_nonorth_arcsec: i.accel_nonorth_arcsec,
            gyro_bias_drift_deg_h: i.gyro_bias_drift_deg_h,
            accel_bias_drift_ug: i.accel_bias_drift_ug,
            bias_drift_tau_s: i.bias_drift_tau_s,
            ldv_window_ms: l.window_ms,
            ldv_latency_ms: l.latency_ms,
            ldv_delay_sigma_ms: l.delay_sigma_ms,
            clock_rate_sigma_ppm: l.clock_rate_sigma_ppm,
        }
    }
}

/// Calibration persistence.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Persistence {
    /// Calibration file (loaded as the prior, saved periodically and at exit); empty: none.
    pub path: PathBuf,
    /// Save period, s.
    pub save_period_s: f64,
}

/// The whole file.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FusionConfig {
    /// Static start site.
    pub site: Site,
    /// Filter.
    #[serde(default)]
    pub filter: Filter,
    /// Timing.
    #[serde(default)]
    pub timing: Timing,
    /// Outputs.
    #[serde(default)]
    pub output: Output,
    /// Persistence.
    #[serde(default)]
    pub calibration: Persistence,
    /// IMU data sheet.
    #[serde(default)]
    pub imu: ImuSection,
    /// LDV timing.
    #[serde(default)]
    pub ldv: LdvSection,
    /// What measures the speed.
    #[serde(default)]
    pub speed: SpeedSection,
}

/// What measures the forward speed (docs/services.md, `[speed]`).
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SpeedSection {
    /// `ldv` (the default) or `wheel_odometer` (the car's wheel speeds,
    /// `can-speed-driver`): readings of the other kind are rejected as
    /// invalid, and the odometer gets its own noise (docs/ldv-filter.md (L.24)).
    pub sensor: String,
}

impl Default for SpeedSection {
    fn default() -> Self {
        Self {
            sensor: "ldv".into(),
        }
    }
}

fn d_static() -> f64 {
    900.0
}

impl Default for Filter {
    fn default() -> Self {
        let d = LdvFilterConfig::default();
        Self {
            model: "realistic".into(),
            slip_state: false,
            pitch_state: false,
            small_angle: false,
            nhc_sigma_lat_mps: None,
            nhc_sigma_up_mps: None,
            gate_nis: d.gate_nis,
            min_speed_mps: d.min_speed_mps,
        }
    }
}

impl Default for Timing {
    fn default() -> Self {
        Self {
            reorder_window_ms: 50.0,
            ldv_min_interval_ms: 8.0,
            imu_interval_ms: 5.0,
            imu_timeout_ms: 200.0,
            ldv_timeout_ms: 500.0,
            max_bridge_ms: 50.0,
            max_gap_at_rest_ms: 5000.0,
            ldv_clock_offset_us: 0,
        }
    }
}

impl Default for Output {
    fn default() -> Self {
        Self { nav_divisor: 1 }
    }
}

impl Default for Persistence {
    fn default() -> Self {
        Self {
            path: PathBuf::new(),
            save_period_s: 60.0,
        }
    }
}

impl FusionConfig {
    /// Every default, at the site (lat, lon deg, h m) with a static
    /// alignment of `static_s`: what tests and tools start from instead of
    /// formatting TOML by hand.
    pub fn at_site(lat_deg: f64, lon_deg: f64, h_m: f64, static_s: f64) -> Self {
        Self {
            site: Site {
                lat_deg,
                lon_deg,
                h_m,
                static_s,
            },
            filter: Filter::default(),
            timing: Timing::default(),
            output: Output::default(),
            calibration: Persistence::default(),
            imu: ImuSection::default(),
            ldv: LdvSection::default(),
            speed: SpeedSection::default(),
        }
    }
}
