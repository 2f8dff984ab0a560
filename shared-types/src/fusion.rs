//! Messages published by the services (fusiond, deadreckond). Times:
//! `t_ns` is the publication time on CLOCK_MONOTONIC; `t_nav_us` is the
//! navigation time base (the sensors' synchronised device clock, µs) of the
//! sample the message describes; `source_seq`/`source_t_ns` identify the
//! input sample it was computed from (latency and loss accounting).
use iceoryx2::prelude::ZeroCopySend;

/// Bits of [`VelocityMsg::flags`].
pub mod velocity_flags {
    /// Computed with the current calibration from a valid LDV reading.
    pub const VALID: u32 = 1 << 0;
    /// Every observable calibration parameter has converged.
    pub const CALIBRATED: u32 = 1 << 1;
    /// The reading was used in an LDV/NHC update.
    pub const UPDATED: u32 = 1 << 2;
    /// The reading failed the innovation gate (an outlier): do not trust it.
    pub const GATED: u32 = 1 << 3;
    /// Vehicle at rest: a zero-velocity update was applied.
    pub const ZUPT: u32 = 1 << 4;
    /// Below the minimum speed for an update.
    pub const LOW_SPEED: u32 = 1 << 5;
    /// Held for the next readings: ten are fused in one update
    /// (docs/ldv-filter.md (L.15b)), and the tenth's flags say how it went;
    /// if the next does not come in 40 ms the held ones are fused as they
    /// are (counted in the status's updates or gated only).
    pub const HELD: u32 = 1 << 6;
}

/// Compensated LDV velocity, one per LDV reading used (`ldvnav/velocity`).
#[derive(
    Debug, Clone, Copy, PartialEq, Default, ZeroCopySend, serde::Serialize, serde::Deserialize,
)]
#[type_name("ldvnav::VelocityMsg.v1")]
#[repr(C)]
pub struct VelocityMsg {
    /// `SCHEMA_VERSION`.
    pub schema: u32,
    /// [`velocity_flags`].
    pub flags: u32,
    /// Per-publisher sequence number.
    pub seq: u64,
    /// Publication time, CLOCK_MONOTONIC, ns.
    pub t_ns: u64,
    /// Navigation time of the LDV reading, µs.
    pub t_nav_us: u64,
    /// `seq` of the `LdvSample` this came from.
    pub source_seq: u64,
    /// `t_ns` of that `LdvSample`.
    pub source_t_ns: u64,
    /// The raw reading, m/s.
    pub reading_mps: f64,
    /// Forward speed of the carrier centre O_g, m/s.
    pub speed_g_mps: f64,
    /// 1-sigma of the forward speed from the reading's noise model, m/s.
    pub sigma_speed_mps: f64,
    /// LDV-derived velocity of O_b (the IMU), m axes, m/s.
    pub v_b_m_mps: [f64; 3],
    /// LDV-derived velocity of O_b, n axes (East-North-Up), m/s.
    pub v_b_n_mps: [f64; 3],
    /// 1-sigma of the filter's velocity of O_b, n axes, m/s.
    pub sigma_v_n_mps: [f64; 3],
}

/// Bits of [`NavStateMsg::flags`].
pub mod nav_flags {
    /// Alignment finished: the state below is a navigation solution.
    pub const ALIGNED: u32 = 1 << 0;
    /// LDV/NHC aiding is active.
    pub const LDV_AIDED: u32 = 1 << 1;
    /// Degraded: no LDV for longer than the timeout, inertial only (errors grow).
    pub const INERTIAL_ONLY: u32 = 1 << 2;
    /// IMU samples were lost just before this epoch and bridged (see docs/services.md).
    pub const AFTER_IMU_GAP: u32 = 1 << 3;
}

/// Alignment phase, as in [`NavStateMsg::phase`] and [`FusionStatus::phase`].
pub mod phase {
    /// Waiting for the first IMU sample.
    pub const WAITING: u32 = 0;
    /// Coarse (analytic) alignment.
    pub const COARSE: u32 = 1;
    /// Fine (zero-velocity) alignment.
    pub const FINE: u32 = 2;
    /// Navigating.
    pub const NAVIGATING: u32 = 3;
}

/// Navigation state of O_b (`ldvnav/nav`), at the IMU rate or a configured divisor of it.
#[derive(
    Debug, Clone, Copy, PartialEq, Default, ZeroCopySend, serde::Serialize, serde::Deserialize,
)]
#[type_name("ldvnav::NavStateMsg.v1")]
#[repr(C)]
pub struct NavStateMsg {
    /// `SCHEMA_VERSION`.
    pub schema: u32,
    /// [`nav_flags`].
    pub flags: u32,
    /// Per-publisher sequence number.
    pub seq: u64,
    /// Publication time, CLOCK_MONOTONIC, ns.
    pub t_ns: u64,
    /// Navigation time of the IMU epoch, µs.
    pub t_nav_us: u64,
    /// `seq` of the `ImuSample` of this epoch.
    pub source_seq: u64,
    /// `t_ns` of that `ImuSample`.
    pub source_t_ns: u64,
    /// [`phase`].
    pub phase: u32,
    /// Padding, zero.
    pub reserved: u32,
    /// Latitude, rad (WGS-84).
    pub lat_rad: f64,
    /// Longitude, rad.
    pub lon_rad: f64,
    /// Ellipsoidal height, m.
    pub h_m: f64,
    /// Velocity of O_b, East-North-Up, m/s.
    pub v_n_mps: [f64; 3],
    /// Roll, pitch, yaw of b, rad (docs/conventions.md: yaw counter-clockwise about Up
    /// from North, so the true heading is -yaw).
    pub euler_rad: [f64; 3],
    /// 1-sigma of the position error, East-North-Up, m.
    pub sigma_pos_m: [f64; 3],
    /// 1-sigma of the velocity error, East-North-Up, m/s.
    pub sigma_v_mps: [f64; 3],
    /// 1-sigma of the attitude error angles (East, North, Up tilt), rad.
    pub sigma_att_rad: [f64; 3],
    /// Gyro bias estimate, rad/s, b axes.
    pub bias_g_radps: [f64; 3],
    /// Accelerometer bias estimate, m/s², b axes.
    pub bias_a_mps2: [f64; 3],
}

/// Bits of [`CalibrationMsg::flags`].
pub mod calibration_flags {
    /// The estimate started from a calibration file loaded at start-up.
    pub const FROM_FILE: u32 = 1 << 0;
    /// Every observable parameter has converged (see `converged_mask`).
    pub const CONVERGED: u32 = 1 << 1;
    /// The last periodic save failed (see the fusiond log).
    pub const SAVE_FAILED: u32 = 1 << 2;
    /// The carrier-centre model (else the traditional O_b-referenced one).
    pub const CARRIER_CENTRE: u32 = 1 << 3;
    /// The paper's small-angle misalignment `I - [phi x]` (else the exact rotation).
    pub const SMALL_ANGLE: u32 = 1 << 4;
    /// The tyre-slip state is estimated (`slip_rad_per_mps2`).
    pub const SLIP_STATE: u32 = 1 << 5;
    /// The suspension pitch-compliance state is estimated (`pitch_c_rad_per_mps2`).
    pub const PITCH_STATE: u32 = 1 << 6;
    /// The car states of the realistic model are estimated.
    pub const CAR_STATES: u32 = 1 << 7;
}

/// LDV calibration state (`ldvnav/calibration`), at 1 Hz and whenever a
/// parameter moves by more than a tenth of its sigma. Parameter order (SI):
/// phi_x, phi_z (rad), dk (-), l_bg_m x, y, z (m), l_mg_m x, z (m).
#[derive(
    Debug, Clone, Copy, PartialEq, Default, ZeroCopySend, serde::Serialize, serde::Deserialize,
)]
#[type_name("ldvnav::CalibrationMsg.v1")]
#[repr(C)]
pub struct CalibrationMsg {
    /// `SCHEMA_VERSION`.
    pub schema: u32,
    /// [`calibration_flags`].
    pub flags: u32,
    /// Per-publisher sequence number.
    pub seq: u64,
    /// Publication time, CLOCK_MONOTONIC, ns.
    pub t_ns: u64,
    /// Navigation time of the estimate, µs.
    pub t_nav_us: u64,
    /// Estimates, in the order above.
    pub values: [f64; 8],
    /// 1-sigma, same order.
    pub sigma: [f64; 8],
    /// Bit i set when parameter i has converged.
    pub converged_mask: u32,
    /// Padding, zero.
    pub reserved: u32,
    /// Tyre-slip coefficient, rad/(m/s²) (0 when the state is off).
    pub slip_rad_per_mps2: f64,
    /// Suspension pitch compliance, rad/(m/s²) (0 when the state is off).
    pub pitch_c_rad_per_mps2: f64,
    /// LDV/NHC updates applied since start.
    pub updates: u64,
    /// Readings rejected by the innovation gate.
    pub rejected: u64,
    /// Zero-velocity updates.
    pub zupts: u64,
    /// Generation number of the last successful save (0: none yet).
    pub saved_generation: u64,
}

/// Bits of [`FusionStatus::alarms`].
pub mod alarms {
    /// No IMU sample for longer than the timeout: no navigation output.
    pub const IMU_LOST: u32 = 1 << 0;
    /// No LDV reading for longer than the timeout: inertial only.
    pub const LDV_LOST: u32 = 1 << 1;
    /// The calibration file was unreadable and was set aside; started from defaults.
    pub const CALIBRATION_FILE_BAD: u32 = 1 << 2;
    /// Saving the calibration failed.
    pub const CALIBRATION_SAVE_FAILED: u32 = 1 << 3;
    /// Most LDV readings of the last report period came too late to be used:
    /// the LDV clock offset or its latency exceeds the reorder window.
    pub const CLOCK_MISMATCH: u32 = 1 << 4;
    /// Samples were dropped in the last second (late, duplicate, invalid or overflow).
    pub const INPUT_DROPPED: u32 = 1 << 5;
    /// The car violates the filter's model more than it assumes: a
    /// measurement row's mean normalised residual is above 3
    /// (docs/ldv-filter.md, "Diagnostics"); the calibration's sigmas are
    /// then not to be trusted.
    pub const MODEL_MISMATCH: u32 = 1 << 6;
    /// The NIS gate rejected most readings of a 2 s block (a state gone
    /// wrong with a collapsed sigma); the filter reopened dk, the delay and
    /// the clock rate to recover (docs/ldv-filter.md, (L.20)). Active while
    /// the last block was a lock-out.
    pub const GATE_LOCKOUT: u32 = 1 << 7;
}

/// Health of fusiond (`ldvnav/status`), at 1 Hz. Counters are totals since start.
#[derive(
    Debug, Clone, Copy, PartialEq, Default, ZeroCopySend, serde::Serialize, serde::Deserialize,
)]
#[type_name("ldvnav::FusionStatus.v1")]
#[repr(C)]
pub struct FusionStatus {
    /// `SCHEMA_VERSION`.
    pub schema: u32,
    /// [`alarms`] active now.
    pub alarms: u32,
    /// Per-publisher sequence number.
    pub seq: u64,
    /// Publication time, CLOCK_MONOTONIC, ns.
    pub t_ns: u64,
    /// [`phase`].
    pub phase: u32,
    /// Padding, zero.
    pub reserved: u32,
    /// IMU samples per second of reception time over the last report period.
    pub imu_rate_hz: f64,
    /// LDV readings per second over the last report period.
    pub ldv_rate_hz: f64,
    /// IMU samples received.
    pub imu_received: u64,
    /// LDV readings received.
    pub ldv_received: u64,
    /// IMU samples lost upstream (gaps in the publisher's sequence numbers).
    pub imu_lost: u64,
    /// LDV readings lost upstream.
    pub ldv_lost: u64,
    /// Duplicated samples dropped (both sensors).
    pub duplicates: u64,
    /// Samples older than the reorder window allows, dropped (both sensors).
    pub late: u64,
    /// Samples rejected as invalid (flags, NaN, implausible values).
    pub invalid: u64,
    /// IMU gaps bridged (device time jumped by more than 1.5 intervals).
    pub imu_gaps_bridged: u64,
    /// LDV/NHC updates applied.
    pub updates: u64,
    /// Readings rejected by the innovation gate.
    pub gated: u64,
    /// NIS of the last update attempt (3 degrees of freedom).
    pub last_nis: f64,
    /// Mean NIS of the updates in the last report period (expected 3).
    pub mean_nis: f64,
    /// Publisher restarts seen (sequence numbers started again).
    pub publisher_restarts: u64,
}

/// Dead-reckoned position (`ldvnav/dr`): gyro attitude plus compensated LDV speed.
#[derive(
    Debug, Clone, Copy, PartialEq, Default, ZeroCopySend, serde::Serialize, serde::Deserialize,
)]
#[type_name("ldvnav::DrMsg.v1")]
#[repr(C)]
pub struct DrMsg {
    /// `SCHEMA_VERSION`.
    pub schema: u32,
    /// [`dr_flags`].
    pub flags: u32,
    /// Per-publisher sequence number.
    pub seq: u64,
    /// Publication time, CLOCK_MONOTONIC, ns.
    pub t_ns: u64,
    /// Navigation time of the IMU epoch, µs.
    pub t_nav_us: u64,
    /// Latitude, rad.
    pub lat_rad: f64,
    /// Longitude, rad.
    pub lon_rad: f64,
    /// Height, m.
    pub h_m: f64,
    /// Velocity, East-North-Up, m/s.
    pub v_n_mps: [f64; 3],
    /// Roll, pitch, yaw, rad (docs/conventions.md).
    pub euler_rad: [f64; 3],
    /// Horizontal distance travelled since initialisation, m.
    pub distance_m: f64,
    /// Calibration updates behind the compensation in use.
    pub calibration_updates: u64,
}

/// Bits of [`DrMsg::flags`].
pub mod dr_flags {
    /// Initialised from fusiond's aligned state.
    pub const INITIALISED: u32 = 1 << 0;
    /// No compensated velocity from fusiond for longer than the timeout.
    pub const VELOCITY_STALE: u32 = 1 << 1;
    /// fusiond's velocity stale: the raw `ldvnav/ldv` readings are used,
    /// compensated with the last calibration fusiond published.
    pub const RAW_LDV: u32 = 1 << 2;
}
