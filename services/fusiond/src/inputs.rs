//! What may enter the engine (docs/services.md, "Input checks"): the
//! samples on the navigation time base, and the rules a sample must pass
//! before it can touch any state.
use crate::reorder::Timed;
use ldvnav_types::{imu_flags, ldv_flags, ImuSample, LdvSample};

/// An IMU sample on the navigation time base.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuIn {
    /// Navigation time, µs.
    pub t_us: i64,
    /// The sample.
    pub s: ImuSample,
}

/// An LDV reading on the navigation time base.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LdvIn {
    /// Navigation time, µs.
    pub t_us: i64,
    /// The sample.
    pub s: LdvSample,
}

impl Timed for ImuIn {
    fn t_us(&self) -> i64 {
        self.t_us
    }
}
impl Timed for LdvIn {
    fn t_us(&self) -> i64 {
        self.t_us
    }
}

/// Largest plausible rate (rad/s) and specific force (m/s^2) of a car's IMU.
const MAX_RATE: f64 = 10.0;
const MAX_FORCE: f64 = 200.0;

/// The IMU rule: valid, no device fault, `0 < dt <= 0.1 s`, finite, and
/// rate and specific force within what a car's IMU can see.
pub fn imu_ok(s: &ImuSample) -> bool {
    let fin = |a: &[f64; 3]| a.iter().all(|x| x.is_finite());
    let norm = |a: &[f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    s.flags & imu_flags::VALID != 0
        && s.flags & imu_flags::DEVICE_FAULT == 0
        && s.dt_s.is_finite()
        && s.dt_s > 0.0
        && s.dt_s <= 0.1
        && fin(&s.d_theta_rad)
        && fin(&s.d_v_mps)
        && norm(&s.d_theta_rad) <= MAX_RATE * s.dt_s
        && norm(&s.d_v_mps) <= MAX_FORCE * s.dt_s
}

/// The LDV rule: valid, finite, below 100 m/s. A valid reading with a low
/// Doppler signal is a standstill reading when it is below `min_speed_mps`;
/// at speed it means the beam lost the road and it is refused.
pub fn ldv_ok(s: &LdvSample, min_speed_mps: f64) -> bool {
    let low = s.flags & ldv_flags::LOW_SIGNAL != 0 && s.speed_mps.abs() >= min_speed_mps;
    s.flags & ldv_flags::VALID != 0 && !low && nav_core::navigator::plausible_ldv_speed(s.speed_mps)
}
