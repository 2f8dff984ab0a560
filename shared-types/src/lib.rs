//! Message types shared by every ldv-nav process over iceoryx2 shared memory.
//! All are `#[repr(C)]`, `ZeroCopySend`, carry a schema version, a
//! per-publisher sequence number (so every subscriber can count losses) and
//! explicit units in their field names. Layouts are documented in
//! `docs/messages.md`; changing one means bumping [`SCHEMA_VERSION`].
#![forbid(unsafe_code)]
use iceoryx2::prelude::ZeroCopySend;

mod fusion;
pub use fusion::*;

/// Version of every layout in this crate.
pub const SCHEMA_VERSION: u32 = 1;

/// Service names, in one place.
pub mod service {
    /// IMU samples from the CAN driver.
    pub const IMU: &str = "ldvnav/imu";
    /// LDV samples from the serial driver.
    pub const LDV: &str = "ldvnav/ldv";
    /// Driver status at 1 Hz.
    pub const DRIVER_STATUS: &str = "ldvnav/driver-status";
    /// Event service a subscriber waits on for new IMU samples.
    pub const IMU_EVENT: &str = "ldvnav/imu/event";
    /// Event service a subscriber waits on for new LDV samples.
    pub const LDV_EVENT: &str = "ldvnav/ldv/event";
    /// Event service of [`DRIVER_STATUS`].
    pub const DRIVER_STATUS_EVENT: &str = "ldvnav/driver-status/event";
    /// Compensated velocity from fusiond, at the LDV rate.
    pub const VELOCITY: &str = "ldvnav/velocity";
    /// Event service of [`VELOCITY`].
    pub const VELOCITY_EVENT: &str = "ldvnav/velocity/event";
    /// Navigation state from fusiond.
    pub const NAV: &str = "ldvnav/nav";
    /// Event service of [`NAV`].
    pub const NAV_EVENT: &str = "ldvnav/nav/event";
    /// Calibration state from fusiond.
    pub const CALIBRATION: &str = "ldvnav/calibration";
    /// Event service of [`CALIBRATION`].
    pub const CALIBRATION_EVENT: &str = "ldvnav/calibration/event";
    /// fusiond status at 1 Hz.
    pub const STATUS: &str = "ldvnav/status";
    /// Event service of [`STATUS`].
    pub const STATUS_EVENT: &str = "ldvnav/status/event";
    /// Dead-reckoned position from deadreckond.
    pub const DR: &str = "ldvnav/dr";
    /// Event service of [`DR`].
    pub const DR_EVENT: &str = "ldvnav/dr/event";
}

/// Validity bits of [`ImuSample::flags`].
pub mod imu_flags {
    /// The sample passed its integrity check.
    pub const VALID: u32 = 1 << 0;
    /// The device reports a sensor fault.
    pub const DEVICE_FAULT: u32 = 1 << 1;
    /// Samples were lost before this one (device counter jumped).
    pub const AFTER_GAP: u32 = 1 << 2;
    /// Coarse automotive source (J1939), unfit for calibration.
    pub const COARSE: u32 = 1 << 3;
}

/// Validity bits of [`LdvSample::flags`].
pub mod ldv_flags {
    /// The sample passed its CRC and the device says the reading is valid.
    pub const VALID: u32 = 1 << 0;
    /// The device reports a weak Doppler signal (beam lost the road).
    pub const LOW_SIGNAL: u32 = 1 << 1;
    /// Samples were lost before this one (device counter jumped).
    pub const AFTER_GAP: u32 = 1 << 2;
    /// The speed is a wheel odometer's (the car's wheel speeds from its
    /// CAN), not an LDV's: fusiond takes it only when configured for one
    /// (`[speed] sensor = "wheel_odometer"`) and then uses the odometer's
    /// noise (docs/ldv-filter.md, "A wheel odometer instead of the LDV").
    pub const WHEEL_ODOMETER: u32 = 1 << 3;
}

/// One IMU epoch: increments over the device's sample interval, b axes R-F-U.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, serde::Serialize, serde::Deserialize)]
#[type_name("ldvnav::ImuSample.v1")]
#[repr(C)]
pub struct ImuSample {
    /// [`SCHEMA_VERSION`].
    pub schema: u32,
    /// Validity bits, [`imu_flags`].
    pub flags: u32,
    /// Per-publisher sequence number, +1 per published sample.
    pub seq: u64,
    /// Reception time, CLOCK_MONOTONIC, ns.
    pub t_ns: u64,
    /// Device time of the sample, us (the device's own clock).
    pub device_t_us: u64,
    /// Device sample counter.
    pub device_counter: u32,
    /// Padding, zero.
    pub reserved: u32,
    /// Sample interval, s.
    pub dt_s: f64,
    /// Angle increments, rad.
    pub d_theta_rad: [f64; 3],
    /// Velocity increments, m/s.
    pub d_v_mps: [f64; 3],
}

/// One LDV reading.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, serde::Serialize, serde::Deserialize)]
#[type_name("ldvnav::LdvSample.v1")]
#[repr(C)]
pub struct LdvSample {
    /// [`SCHEMA_VERSION`].
    pub schema: u32,
    /// Validity bits, [`ldv_flags`].
    pub flags: u32,
    /// Per-publisher sequence number.
    pub seq: u64,
    /// Reception time, CLOCK_MONOTONIC, ns.
    pub t_ns: u64,
    /// Device time of the measurement, us.
    pub device_t_us: u64,
    /// Device frame counter.
    pub device_counter: u32,
    /// Device status byte.
    pub device_status: u32,
    /// Forward speed reading, m/s.
    pub speed_mps: f64,
}

/// Which driver a status message comes from.
pub mod driver_kind {
    /// The CAN IMU driver.
    pub const IMU_CAN: u32 = 1;
    /// The serial LDV driver.
    pub const LDV_SERIAL: u32 = 2;
    /// The CAN wheel-speed driver (speed from the car's DBC).
    pub const CAN_SPEED: u32 = 3;
}

/// Driver health, published at 1 Hz. Counters are totals since start.
#[derive(
    Debug, Clone, Copy, PartialEq, Default, ZeroCopySend, serde::Serialize, serde::Deserialize,
)]
#[type_name("ldvnav::DriverStatus.v1")]
#[repr(C)]
pub struct DriverStatus {
    /// [`SCHEMA_VERSION`].
    pub schema: u32,
    /// [`driver_kind`].
    pub driver: u32,
    /// Per-publisher sequence number.
    pub seq: u64,
    /// Time of the report, CLOCK_MONOTONIC, ns.
    pub t_ns: u64,
    /// Samples published.
    pub published: u64,
    /// Frames (CAN) or bytes (serial) received.
    pub received: u64,
    /// Integrity failures (CRC) dropped.
    pub crc_errors: u64,
    /// Incomplete or malformed frames dropped.
    pub malformed: u64,
    /// Resynchronisations (serial) or reassembly restarts (CAN).
    pub resyncs: u64,
    /// Device counter gaps (lost samples).
    pub counter_gaps: u64,
    /// Duplicated samples dropped.
    pub duplicates: u64,
    /// Bus/port errors reported by the OS (error frames, bus-off, I/O errors).
    pub link_errors: u64,
    /// 1 while the link is up.
    pub link_up: u32,
    /// Padding, zero.
    pub reserved: u32,
}
