//! State layout, named once. Every matrix in the crate indexes through these
//! ranges; no bare numbers in matrix code.
use std::ops::Range;

/// Attitude error phi (rad, n axes).
pub const PHI: Range<usize> = 0..3;
/// Velocity error dv (m/s, n axes).
pub const VEL: Range<usize> = 3..6;
/// Position error [dlat, dlon, dh] (rad, rad, m).
pub const POS: Range<usize> = 6..9;
/// Gyro bias eps (rad/s, b axes).
pub const BG: Range<usize> = 9..12;
/// Accelerometer bias nabla (m/s^2, b axes).
pub const BA: Range<usize> = 12..15;
/// Number of SINS error states.
pub const N_SINS: usize = 15;
/// The SINS states with dynamics (PHI, VEL, POS): the bias rows of F are
/// zero (random constants plus random walk, eq. (F.1)), so only these rows
/// of `Phi - I` are non-zero.
pub const N_DYN: usize = 9;

/// First index of a range (for `fixed_view::<3, 3>(r, c)` calls).
#[inline]
pub const fn at(r: Range<usize>) -> usize {
    r.start
}

// --- LDV calibration states (random constants), docs/ldv-filter.md ---
/// LDV pitch misalignment phi_x (rad).
pub const MIS_X: usize = 15;
/// LDV heading misalignment phi_z (rad).
pub const MIS_Z: usize = 16;
/// LDV scale-factor error dk.
pub const DK: usize = 17;
/// Lever arm O_g -> O_b in m axes (m). In the traditional model these three
/// slots hold its 3-D lever arm O_b -> O_m instead.
pub const L_BG: Range<usize> = 18..21;
/// Lever arm O_g -> O_m, right component (m).
pub const L_MG_X: usize = 21;
/// Lever arm O_g -> O_m, up component (m).
pub const L_MG_Z: usize = 22;
/// Optional tyre-slip state: slip angle per lateral acceleration (rad per m/s^2).
pub const SLIP: usize = 23;
/// Optional suspension state: body pitch against the road per forward
/// acceleration (rad per m/s^2).
pub const PITCH_C: usize = 24;
/// Car state: slip gain on the lateral acceleration through the first
/// low-pass of [`crate::ldv_meas::SLIP_BASIS_S`] (rad per m/s^2), eq. (L.3a).
pub const SLIP_MID: usize = 25;
/// Car state: roll axis below O_g (m), eq. (L.3a).
pub const ROLL_AXIS: usize = 26;
/// Car state: pitch centre ahead of O_g (m), eq. (L.3a).
pub const PITCH_CTR: usize = 27;
/// Car state: pitch gain on the forward acceleration through the 0.05 s
/// low-pass (rad per m/s^2), eq. (L.3a).
pub const PITCH_MID: usize = 28;
/// Car state: slip gain on the lateral acceleration through the second
/// low-pass of [`crate::ldv_meas::SLIP_BASIS_S`] (rad per m/s^2), eq. (L.3a).
pub const SLIP_SLOW: usize = 29;
/// Car state: pitch gain on the forward acceleration through the 0.2 s
/// low-pass (rad per m/s^2), eq. (L.3a).
pub const PITCH_SLOW: usize = 30;
/// Car state: body roll per lateral acceleration (rad per m/s^2), through
/// which the slip velocity is seen, eq. (L.3a).
pub const ROLL_GAIN: usize = 31;
/// Car state: roll axis to the right of O_g (m), eq. (L.3a).
pub const ROLL_AXIS_Y: usize = 32;
/// Car states: slip gains on the lateral acceleration through the low-passes
/// over the distances [`crate::ldv_meas::SLIP_RELAX_M`] rolled (rad per
/// m/s^2): the lag of a tyre's relaxation length, shorter the faster the
/// car, eq. (L.3a).
pub const SLIP_DIST: Range<usize> = 33..35;
/// Car state: pitch centre below O_g (m), a consider state, eq. (L.3f):
/// pitching about it moves O_g forward, which the road's turning carries
/// sideways.
pub const PITCH_DEPTH: usize = 35;
/// The five slip gains of (L.3a) in [`crate::slip_prior`] order: the direct
/// term, the two time lags, the two lags over distance; their prior is
/// tied to one physical lag, eq. (L.3d).
pub const SLIP_GAINS: [usize; 5] = [
    SLIP,
    SLIP_MID,
    SLIP_SLOW,
    SLIP_DIST.start,
    SLIP_DIST.start + 1,
];
/// Time state: delay of an LDV reading's window centre behind its stamp at
/// the start of navigation (s), eq. (L.17).
pub const DELAY: usize = 36;
/// Time state: rate of that delay, the IMU-to-LDV clock rate (s/s), eq. (L.17).
pub const CLOCK_RATE: usize = 37;
/// The time states.
pub const TIME: Range<usize> = 36..38;
/// IMU states, eq. (L.21)-(L.22): vertical gyro scale factor, yaw rate into
/// the right and forward gyros, right accelerometer scale factor, forward
/// specific force into the right accelerometer
/// ([`crate::imu_scale::ImuScale`] order).
pub const IMU_SF: Range<usize> = 38..43;
/// Number of IMU states.
pub const N_IMU_SF: usize = 5;
/// Total number of states of the calibration filter: the paper's 23 plus the
/// thirteen car states, the two time states and the five IMU states (an option
/// that is off keeps zero variance and no H entries, so the filter is then
/// the paper's 23-state one).
pub const N: usize = 43;
/// The car states (slip, pitch compliance, slip mid, roll axis, pitch
/// centre, pitch mid, slip slow, pitch slow, roll gain, roll axis right,
/// the two slips over distance, pitch centre depth),
/// [`crate::calib::LdvCalibration::car_array`] order.
pub const CAR: Range<usize> = 23..36;
/// Number of car states.
pub const N_CAR: usize = 13;
/// The 8 calibration states of the paper, in its order.
pub const CAL: Range<usize> = 15..23;
/// Number of paper calibration states.
pub const N_CAL: usize = 8;
