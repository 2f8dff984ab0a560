//! Configuration, outcomes and counters of the calibration filter
//! ([`crate::ldv_filter`]), and the between-drives noise (L.16).
use crate::calib::{CalibrationSigma, LdvCalibration, LdvModelKind};
use crate::error_model::ImuNoise;
use crate::imu_scale::ImuSpec;
use crate::ldv_filter::Cov8;
use crate::ldv_meas::MeasOptions;
use crate::ldv_time::LdvTiming;
use crate::row_noise::RowNoiseConfig;

/// The lateral and vertical NHC rows' configured noise with the measured row
/// noise on, m/s: their noise before this car is measured (the start of
/// (L.10e)); the lateral row's measurement may go down to a sixth of it,
/// the vertical row's stays above it (L.10c). The paper's model, without
/// the measurement, uses 20 mm/s.
pub const NHC_SIGMA_MPS: f64 = 0.012;

/// Configuration of the LDV/NHC aiding and calibration.
/// Most moving LDV readings in one update (L.15b).
pub const MAX_READINGS_PER_UPDATE: u32 = 32;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LdvFilterConfig {
    /// Measurement model options.
    pub meas: MeasOptions,
    /// The LDV's timing and the clock states (L.17)-(L.19).
    pub timing: LdvTiming,
    /// The IMU's scale factors and non-orthogonality (L.21)-(L.22).
    pub imu: ImuSpec,
    /// LDV row noise as a fraction of speed (1 sigma).
    pub ldv_sigma_frac: f64,
    /// LDV row noise floor, m/s.
    pub ldv_sigma_floor_mps: f64,
    /// Lateral NHC row noise, m/s.
    pub nhc_sigma_lat_mps: f64,
    /// Vertical NHC row noise, m/s.
    pub nhc_sigma_up_mps: f64,
    /// Colour-aware row noise measured from the residuals (L.10a)-(L.10g);
    /// the sigmas above are then the rows' noise at the start (L.10e), and
    /// the measured noise stays above `row_noise.min_sigma_ratio` times
    /// them (L.10c).
    pub row_noise: RowNoiseConfig,
    /// NIS gate (chi-square, 3 dof); 16.27 = 99.9 %.
    pub gate_nis: f64,
    /// Moving LDV readings per update, eq. (L.15b): 10 = each update the
    /// mean of ten consecutive readings (10 Hz at a 100 Hz LDV, the
    /// realistic model), 1 = every reading alone (the paper). The row sigmas above are per reading. At
    /// most [`MAX_READINGS_PER_UPDATE`].
    pub readings_per_update: u32,
    /// No LDV/NHC update below this speed, m/s.
    pub min_speed_mps: f64,
    /// Zero-velocity update noise when stationary, m/s.
    pub zupt_sigma_mps: f64,
    /// Prior calibration (also the value used where a state is off).
    pub prior: LdvCalibration,
    /// Prior 1-sigma.
    pub prior_sigma: CalibrationSigma,
    /// Carry the roll axis's depth below O_g as a consider (Schmidt) state,
    /// eq. (L.3e): not estimated, its prior's variance in the others'.
    pub roll_axis_consider: bool,
    /// Full prior covariance of the 8 calibration states (a saved
    /// calibration); when set it replaces their `prior_sigma` diagonal.
    pub prior_cov: Option<Cov8>,
    /// IMU noise for the process model.
    pub noise: ImuNoise,
    /// A parameter is reported converged when its sigma is below this
    /// (state order of [`crate::idx::CAL`]).
    pub converged_sigma: [f64; 8],
}

impl LdvFilterConfig {
    /// The paper's 23-state filter: carrier-centre model, no car states,
    /// white row noise as configured (`--model paper`).
    pub fn paper() -> Self {
        let mut c = Self::default();
        c.meas.slip_state = false;
        c.meas.pitch_state = false;
        c.meas.car_states = false;
        c.timing = LdvTiming::at_stamp();
        c.imu = ImuSpec::off();
        c.noise = ImuNoise::navigation_grade();
        c.row_noise.enabled = false;
        c.readings_per_update = 1;
        c.nhc_sigma_lat_mps = 0.02;
        c.nhc_sigma_up_mps = 0.02;
        c.prior.roll_axis = 0.0;
        c.prior.pitch_centre_below = 0.0;
        c
    }

    /// Whether any car state (beyond the paper's 23) is in use.
    pub fn any_car_state(&self) -> bool {
        let m = &self.meas;
        m.model == LdvModelKind::CarrierCentre && (m.slip_state || m.pitch_state || m.car_states)
    }

    /// Whether any state beyond the paper's 23 (car or time) is in use.
    pub fn beyond_paper(&self) -> bool {
        self.any_car_state() || self.timing.estimate || self.imu.estimate
    }
}

impl Default for LdvFilterConfig {
    fn default() -> Self {
        // Converged = 1 sigma below half the accuracy target (0.005 deg,
        // 3e-5, 5 mm): 2 sigma inside it.
        let phi = (0.005f64 / 2.0).to_radians();
        let lev = 0.005 / 2.0;
        Self {
            meas: MeasOptions {
                model: LdvModelKind::CarrierCentre,
                exact_rotation: true,
                slip_state: true,
                pitch_state: true,
                car_states: true,
            },
            timing: LdvTiming::default(),
            imu: ImuSpec::default(),
            ldv_sigma_frac: 1e-3,
            ldv_sigma_floor_mps: 2e-3,
            nhc_sigma_lat_mps: NHC_SIGMA_MPS,
            nhc_sigma_up_mps: NHC_SIGMA_MPS,
            row_noise: RowNoiseConfig::default(),
            gate_nis: 16.27,
            readings_per_update: 10,
            min_speed_mps: 0.5,
            zupt_sigma_mps: 2e-3,
            prior: LdvCalibration {
                roll_axis: crate::calib::ROLL_AXIS_PRIOR.0,
                pitch_centre_below: crate::calib::PITCH_CENTRE_BELOW_PRIOR.0,
                ..LdvCalibration::default()
            },
            prior_sigma: CalibrationSigma::default(),
            roll_axis_consider: true,
            prior_cov: None,
            noise: {
                let (g, a, tau) = crate::error_model::NAV_GRADE_DRIFT;
                ImuNoise::navigation_grade().with_bias_drift(g, a, tau)
            },
            converged_sigma: [phi, phi, 1.5e-5, lev, lev, lev, lev, lev],
        }
    }
}

/// Process noise between drives, 1 sigma per drive of the 8 calibration
/// states ([`crate::idx::CAL`] order), eq. (L.16): what a saved calibration's
/// covariance gains before it becomes the next drive's prior, so that sigma
/// cannot shrink forever over many drives and a sensor that moved (a
/// remount, a knock, temperature) is found again. Mounting repeatability of
/// a bolted bracket: 0.002 deg, LDV scale 1e-5 (temperature), 2 mm.
pub const BETWEEN_DRIVES_SIGMA: [f64; 8] = [
    0.002 * std::f64::consts::PI / 180.0,
    0.002 * std::f64::consts::PI / 180.0,
    1e-5,
    0.002,
    0.002,
    0.002,
    0.002,
    0.002,
];

/// A saved calibration's covariance as the next drive's prior, eq. (L.16):
/// `P_prior = P_saved + diag(BETWEEN_DRIVES_SIGMA^2)`.
pub fn between_drives(saved: &Cov8) -> Cov8 {
    let mut p = *saved;
    for (i, s) in BETWEEN_DRIVES_SIGMA.iter().enumerate() {
        p[(i, i)] += s * s;
    }
    p
}

/// What happened to one LDV sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LdvOutcome {
    /// Used in an LDV/NHC update.
    Updated {
        /// Its NIS.
        nis: f64,
    },
    /// Rejected by the NIS gate (or left out by the outlier screen, its NIS
    /// the jump's normalised square, (L.15c)).
    Gated {
        /// Its NIS.
        nis: f64,
    },
    /// Below the minimum speed and not stationary: not used.
    Slow,
    /// Used in a zero-velocity update.
    Zupt,
    /// Queued until the IMU epochs covering its window arrive.
    Queued,
    /// Its window starts before the oldest INS epoch kept: dropped (counted late).
    Late,
    /// Received during alignment: not used.
    Aligning,
    /// Held for the next readings: an update's readings are fused together,
    /// eq. (L.15b) (or those held as they are, if the next does not come in
    /// time).
    Held,
}

/// Counters, reported by the services.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LdvCounters {
    /// Readings used in LDV/NHC updates applied (two per update when
    /// readings are fused in pairs, (L.15b)).
    pub updates: u64,
    /// Readings rejected by the gate or left out by the outlier screen (L.15c).
    pub rejected: u64,
    /// Of those, the readings left out by the outlier screen (L.15c).
    pub screened: u64,
    /// Too slow to use.
    pub slow: u64,
    /// Zero-velocity updates.
    pub zupts: u64,
    /// Older than the previous IMU epoch (late): dropped.
    pub late: u64,
    /// Invalid (non-finite or implausible).
    pub invalid: u64,
    /// Gate lock-outs detected and recovered from (L.20).
    pub lockouts: u64,
}
