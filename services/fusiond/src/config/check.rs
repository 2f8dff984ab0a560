//! Reading, checking and converting fusiond's configuration file: every
//! check names its field (in the file's own units and names).
use super::*;

fn bad(field: &str, reason: impl Into<String>) -> FusionError {
    FusionError::Config {
        field: field.into(),
        reason: reason.into(),
    }
}

fn positive(field: &str, x: f64) -> Result<(), FusionError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(bad(field, format!("must be finite and > 0, got {x}")))
    }
}

impl FusionConfig {
    /// The file's text (every field written out; `from_toml` reads it back equal).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("every field of the configuration is representable in TOML")
    }

    /// Parse TOML text; errors name the field.
    pub fn from_toml(text: &str) -> Result<Self, FusionError> {
        let c: Self = toml::from_str(text).map_err(|e| bad("file", e.message().to_string()))?;
        c.validate()?;
        Ok(c)
    }

    /// Check every value.
    pub fn validate(&self) -> Result<(), FusionError> {
        let s = &self.site;
        if !(s.lat_deg.is_finite() && s.lat_deg.abs() <= 86.0) {
            return Err(bad("site.lat_deg", "must be within +/-86 deg"));
        }
        if !(s.lon_deg.is_finite() && s.lon_deg.abs() <= 180.0) {
            return Err(bad("site.lon_deg", "must be within +/-180 deg"));
        }
        if !(s.h_m.is_finite() && s.h_m.abs() < 10_000.0) {
            return Err(bad("site.h_m", "must be within +/-10 km"));
        }
        positive("site.static_s", s.static_s)?;
        let f = &self.filter;
        model_kind(&f.model)?;
        if let Some(x) = f.nhc_sigma_lat_mps {
            positive("filter.nhc_sigma_lat_mps", x)?;
        }
        if let Some(x) = f.nhc_sigma_up_mps {
            positive("filter.nhc_sigma_up_mps", x)?;
        }
        positive("filter.gate_nis", f.gate_nis)?;
        positive("filter.min_speed_mps", f.min_speed_mps)?;
        let t = &self.timing;
        if !(t.reorder_window_ms.is_finite() && (0.0..=1000.0).contains(&t.reorder_window_ms)) {
            return Err(bad("timing.reorder_window_ms", "must be in [0, 1000]"));
        }
        positive("timing.ldv_min_interval_ms", t.ldv_min_interval_ms)?;
        positive("timing.imu_interval_ms", t.imu_interval_ms)?;
        positive("timing.imu_timeout_ms", t.imu_timeout_ms)?;
        positive("timing.ldv_timeout_ms", t.ldv_timeout_ms)?;
        if !(t.max_bridge_ms.is_finite() && t.max_bridge_ms >= 0.0 && t.max_bridge_ms < 100.0) {
            return Err(bad(
                "timing.max_bridge_ms",
                "must be in [0, 100) (the navigator's largest interval)",
            ));
        }
        if !(t.max_gap_at_rest_ms.is_finite() && (0.0..=60_000.0).contains(&t.max_gap_at_rest_ms)) {
            return Err(bad("timing.max_gap_at_rest_ms", "must be in [0, 60000]"));
        }
        if self.output.nav_divisor == 0 {
            return Err(bad("output.nav_divisor", "must be >= 1"));
        }
        positive("calibration.save_period_s", self.calibration.save_period_s)?;
        self.navigator()?;
        Ok(())
    }

    /// The navigator's configuration.
    pub fn navigator(&self) -> Result<NavigatorConfig, FusionError> {
        self.settings()?.navigator().map_err(|e| match e {
            nav_core::NavError::Config { field, reason } if field.contains('.') => {
                bad(toml_name(field), reason)
            }
            nav_core::NavError::Config { field, reason } => {
                let section = if field.starts_with("ldv_") || field.starts_with("clock") {
                    "ldv."
                } else {
                    "imu."
                };
                let name = field.strip_prefix("ldv_").unwrap_or(field);
                bad(&format!("{section}{name}"), reason)
            }
            other => FusionError::from(other),
        })
    }

    /// The navigator's settings this file gives (`nav_core::settings`, the
    /// one builder every tool uses).
    pub fn settings(&self) -> Result<NavSettings, FusionError> {
        let (s, f) = (&self.site, &self.filter);
        Ok(NavSettings {
            site: Geodetic::from_deg(s.lat_deg, s.lon_deg, s.h_m),
            static_s: s.static_s,
            model: filter_model(&f.model)?,
            slip_state: f.slip_state,
            pitch_state: f.pitch_state,
            small_angle: f.small_angle,
            nhc_sigma_lat_mps: f.nhc_sigma_lat_mps,
            nhc_sigma_up_mps: f.nhc_sigma_up_mps,
            gate_nis: Some(f.gate_nis),
            min_speed_mps: Some(f.min_speed_mps),
            spec: self.sensor_spec(),
            speed_sensor: self.speed_sensor()?,
        })
    }
}

impl FusionConfig {
    /// The `[speed] sensor` named in the file.
    pub fn speed_sensor(&self) -> Result<SpeedSensor, FusionError> {
        self.speed
            .sensor
            .parse()
            .map_err(|e: String| bad("speed.sensor", e))
    }
}

/// The file's name of a nav-core field checked after the units are
/// converted (the data sheets' sections).
fn toml_name(field: &str) -> &str {
    match field {
        "ldv.timing.window_s" => "ldv.window_ms",
        "ldv.timing.latency_s" => "ldv.latency_ms",
        "ldv.timing.delay_sigma_s" => "ldv.delay_sigma_ms",
        "ldv.timing.rate_sigma" => "ldv.clock_rate_sigma_ppm",
        "imu.gyro_scale_sigma" => "imu.gyro_scale_ppm",
        "imu.gyro_nonorth_sigma_rad" => "imu.gyro_nonorth_arcsec",
        "imu.accel_scale_sigma" => "imu.accel_scale_ppm",
        "imu.accel_nonorth_sigma_rad" => "imu.accel_nonorth_arcsec",
        other => other,
    }
}

/// The model named in the file (nav-core's one parser).
pub fn filter_model(name: &str) -> Result<FilterModel, FusionError> {
    name.parse::<FilterModel>()
        .map_err(|e| bad("filter.model", e))
}

/// The measurement model of the model named in the file.
pub fn model_kind(name: &str) -> Result<LdvModelKind, FusionError> {
    filter_model(name).map(|m| m.config().meas.model)
}
