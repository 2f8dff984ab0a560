//! The navigator's inputs, configuration and snapshot types
//! ([`crate::navigator`]).
use crate::calib::LdvCalibration;
use crate::gate_watch::GateWatch;
use crate::imu_scale::ImuScale;
use crate::ins::{InsConfig, Phase};
use crate::ldv_filter::{Cov8, LdvCounters, LdvFilterConfig, LdvOutcome};
use crate::ldv_time::ClockEstimate;
use crate::rotation::Euler;
use crate::row_noise::RowNoiseReport;
use crate::types::{NavState, Vec3};

/// The one plausibility rule for an LDV reading: finite and below this
/// speed, m/s (360 km/h), in fusiond's input checks, the navigator and
/// deadreckond's fallback alike.
pub const MAX_LDV_SPEED_MPS: f64 = 100.0;

/// Whether `speed_mps` is a plausible LDV reading ([`MAX_LDV_SPEED_MPS`]).
pub fn plausible_ldv_speed(speed_mps: f64) -> bool {
    speed_mps.is_finite() && speed_mps.abs() < MAX_LDV_SPEED_MPS
}

/// One LDV reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LdvSample {
    /// Sample time, s (same clock as the IMU).
    pub t_s: f64,
    /// Forward speed reading, m/s.
    pub speed_mps: f64,
}

/// Configuration.
#[derive(Debug, Clone, Copy)]
pub struct NavigatorConfig {
    /// Alignment and inertial settings.
    pub ins: InsConfig,
    /// LDV aiding and calibration.
    pub ldv: LdvFilterConfig,
}

/// Latest compensated velocity (the LDV reading turned into velocities with the calibration).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CompensatedVelocity {
    /// Time, s.
    pub t_s: f64,
    /// Forward speed of O_g, m/s.
    pub speed_g_mps: f64,
    /// LDV-derived velocity of O_b in m axes.
    pub v_b_m: Vec3,
    /// LDV-derived velocity of O_b in n axes.
    pub v_b_n: Vec3,
    /// 1-sigma of the forward speed from the reading's noise model, m/s.
    pub sigma_speed_mps: f64,
}

/// Snapshot of the navigator.
#[derive(Debug, Clone, Copy)]
pub struct NavigatorState {
    /// Phase.
    pub phase: Phase,
    /// Navigation state of O_b.
    pub nav: NavState,
    /// Euler angles of b.
    pub euler: Euler,
    /// Gyro bias estimate, rad/s.
    pub bias_g_b: Vec3,
    /// Accelerometer bias estimate, m/s^2.
    pub bias_a_b: Vec3,
    /// Calibration estimate.
    pub cal: LdvCalibration,
    /// 1-sigma of the 8 calibration states.
    pub cal_sigma: [f64; 8],
    /// 1-sigma of the car states (`idx::CAR` order: slip, pitch
    /// compliance, slip mid, roll axis, pitch centre, pitch lag, slip slow;
    /// 0 when off).
    pub car_sigma: [f64; crate::idx::N_CAR],
    /// Covariance of the 8 calibration states.
    pub cal_cov: Cov8,
    /// Converged flags.
    pub converged: [bool; 8],
    /// Counters.
    pub counters: LdvCounters,
    /// NIS of the last LDV update attempt.
    pub last_nis: f64,
    /// Latest compensated velocity.
    pub velocity: CompensatedVelocity,
    /// The LDV/NHC rows' measured noise (L.10a)-(L.10d).
    pub row_noise: RowNoiseReport,
    /// Estimated LDV delay and IMU-to-LDV clock rate (L.17).
    pub clock: ClockEstimate,
    /// Their 1-sigma (0 when not estimated).
    pub clock_sigma: [f64; 2],
    /// Gate lock-out watch (L.20).
    pub gate: GateWatch,
    /// Estimated IMU scale factors and non-orthogonality (L.21).
    pub imu_scale: ImuScale,
    /// Their 1-sigma (0 when not estimated).
    pub imu_scale_sigma: [f64; crate::idx::N_IMU_SF],
    /// Which of them are consider parameters (L.21a): never updated, so
    /// the value stays the prior's and the sigma is the data sheet's.
    pub imu_consider: [bool; crate::idx::N_IMU_SF],
    /// Which car states are consider states, not estimated (L.3e).
    pub car_consider: [bool; crate::idx::N_CAR],
}

/// A queued reading used during [`crate::navigator::Navigator::push_imu`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Processed {
    /// The reading.
    pub sample: LdvSample,
    /// What happened to it.
    pub outcome: LdvOutcome,
    /// Its compensated velocity.
    pub velocity: CompensatedVelocity,
}
