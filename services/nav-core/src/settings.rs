//! What a user sets about the navigator, and the one builder of its
//! configuration: fusiond's TOML, `ldvnav calibrate`'s flags and the
//! simulation harnesses all fill a [`NavSettings`] and call
//! [`NavSettings::navigator`], so an option means the same everywhere.
use crate::navigator::NavigatorConfig;
use crate::preset::FilterModel;
use crate::spec::SensorSpec;
use crate::{Geodetic, InsConfig, NavError};

/// The coarse (analytic) part of a static alignment of `static_s`: a
/// fifteenth of it, 1 to 60 s (docs/alignment.md (A.1)).
pub fn coarse_s_for(static_s: f64) -> f64 {
    (static_s / 15.0).clamp(1.0, 60.0)
}

/// What measures the forward speed (docs/ldv-filter.md, "A wheel odometer
/// instead of the LDV"): the same measurement model, another noise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpeedSensor {
    /// A laser Doppler velocimeter (the paper's).
    #[default]
    Ldv,
    /// The car's wheel speeds (the mean of the rear wheels, or its vehicle
    /// speed signal): tyre radius 1-3 % off, slip, coarser and slower.
    WheelOdometer,
}

/// Noise of a wheel odometer's speed, (L.24): 1 % of the speed (tyre
/// deformation, slip, load) and 3 cm/s at least (resolution, wheel-speed
/// sensor teeth), and its scale factor's prior sigma, 3 % (tyre wear,
/// pressure, load: 1-3 % on passenger cars).
pub const ODOMETER_SIGMA_FRAC: f64 = 0.01;
/// See [`ODOMETER_SIGMA_FRAC`], m/s.
pub const ODOMETER_SIGMA_FLOOR_MPS: f64 = 0.03;
/// See [`ODOMETER_SIGMA_FRAC`].
pub const ODOMETER_SCALE_SIGMA: f64 = 0.03;

impl std::str::FromStr for SpeedSensor {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "ldv" => Ok(Self::Ldv),
            "wheel_odometer" => Ok(Self::WheelOdometer),
            other => Err(format!("'{other}': ldv or wheel_odometer")),
        }
    }
}

/// The navigator's settings, in SI units and plain types.
#[derive(Debug, Clone, PartialEq)]
pub struct NavSettings {
    /// Where the vehicle stands for its static alignment.
    pub site: Geodetic,
    /// Static alignment length, s.
    pub static_s: f64,
    /// The filter model.
    pub model: FilterModel,
    /// With the paper model: estimate the tyre-slip coefficient.
    pub slip_state: bool,
    /// With the paper model: estimate the suspension pitch compliance.
    pub pitch_state: bool,
    /// The paper's small-angle misalignment `I - [phi x]` instead of the exact rotation.
    pub small_angle: bool,
    /// Lateral NHC noise, m/s (None: the model's).
    pub nhc_sigma_lat_mps: Option<f64>,
    /// Vertical NHC noise, m/s (None: the model's).
    pub nhc_sigma_up_mps: Option<f64>,
    /// NIS gate, 3 dof (None: the model's).
    pub gate_nis: Option<f64>,
    /// No LDV update below this speed, m/s (None: the model's).
    pub min_speed_mps: Option<f64>,
    /// The sensors' data sheet.
    pub spec: SensorSpec,
    /// What measures the forward speed.
    pub speed_sensor: SpeedSensor,
}

impl NavSettings {
    /// The defaults of `model` at `site` with a static alignment of `static_s`.
    pub fn new(site: Geodetic, static_s: f64, model: FilterModel) -> Self {
        Self {
            site,
            static_s,
            model,
            slip_state: false,
            pitch_state: false,
            small_angle: false,
            nhc_sigma_lat_mps: None,
            nhc_sigma_up_mps: None,
            gate_nis: None,
            min_speed_mps: None,
            spec: SensorSpec::default(),
            speed_sensor: SpeedSensor::Ldv,
        }
    }

    /// The navigator configuration; an error names the field.
    pub fn navigator(&self) -> Result<NavigatorConfig, NavError> {
        let mut ins = InsConfig::new(self.site);
        ins.static_s = self.static_s;
        ins.coarse_s = coarse_s_for(self.static_s);
        ins.validate()?;
        let mut ldv = self.model.config();
        if self.model == FilterModel::Paper {
            ldv.meas.slip_state = self.slip_state;
            ldv.meas.pitch_state = self.pitch_state;
        }
        ldv.meas.exact_rotation = !self.small_angle;
        if let Some(s) = self.nhc_sigma_lat_mps {
            ldv.nhc_sigma_lat_mps = s;
        }
        if let Some(s) = self.nhc_sigma_up_mps {
            ldv.nhc_sigma_up_mps = s;
        }
        if let Some(g) = self.gate_nis {
            ldv.gate_nis = g;
        }
        if let Some(v) = self.min_speed_mps {
            ldv.min_speed_mps = v;
        }
        self.spec.apply(&mut ldv)?;
        if self.speed_sensor == SpeedSensor::WheelOdometer {
            // (L.24): the odometer's noise and scale prior; the row noise
            // of (L.10) then measures what this car's wheels give.
            ldv.ldv_sigma_frac = ODOMETER_SIGMA_FRAC;
            ldv.ldv_sigma_floor_mps = ODOMETER_SIGMA_FLOOR_MPS;
            ldv.prior_sigma.dk = ldv.prior_sigma.dk.max(ODOMETER_SCALE_SIGMA);
        }
        Ok(NavigatorConfig { ins, ldv })
    }
}
