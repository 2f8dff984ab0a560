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

/// First index of a range (for `fixed_view::<3, 3>(r, c)` calls).
#[inline]
pub const fn at(r: Range<usize>) -> usize {
    r.start
}
