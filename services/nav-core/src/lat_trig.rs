//! Sine and cosine of a latitude, shared by everything one epoch evaluates
//! at nearby latitudes (radii, gravity, Earth and transport rates): libm
//! once per epoch, then the angle-addition formulas with series for the
//! small differences, exact to double rounding (tested), so results change
//! only in the last bits.
use crate::small_rotation::sinc_cos_series;

/// Below this `|d|` (rad) the series of `sin d`, `cos d` are used
/// ([`sinc_cos_series`]: first dropped terms below 1e-20).
const SERIES_MAX_RAD: f64 = 1e-2;

/// `sin` and `cos` of a latitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatTrig {
    /// Latitude, rad.
    pub lat_rad: f64,
    /// `sin(lat)`.
    pub sin: f64,
    /// `cos(lat)`.
    pub cos: f64,
}

impl LatTrig {
    /// From libm.
    #[inline]
    pub fn new(lat_rad: f64) -> Self {
        let (sin, cos) = lat_rad.sin_cos();
        Self { lat_rad, sin, cos }
    }

    /// At `lat_rad`, from this one by the angle-addition formulas when the
    /// two are close (one epoch apart: ~1e-7 rad), else from libm.
    #[inline]
    pub fn at(&self, lat_rad: f64) -> Self {
        let d = lat_rad - self.lat_rad;
        if d.abs() > SERIES_MAX_RAD {
            return Self::new(lat_rad);
        }
        let (sinc, cd) = sinc_cos_series(d * d);
        let sd = d * sinc;
        Self {
            lat_rad,
            sin: self.sin * cd + self.cos * sd,
            cos: self.cos * cd - self.sin * sd,
        }
    }

    /// `tan(lat)`.
    #[inline]
    pub fn tan(&self) -> f64 {
        self.sin / self.cos
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn shifted_trig_equals_libm(lat in -1.55f64..1.55, d in -2e-2f64..2e-2) {
            let t = LatTrig::new(lat).at(lat + d);
            let (s, c) = (lat + d).sin_cos();
            prop_assert!((t.sin - s).abs() <= 4.0 * f64::EPSILON, "{} vs {}", t.sin, s);
            prop_assert!((t.cos - c).abs() <= 4.0 * f64::EPSILON, "{} vs {}", t.cos, c);
        }
    }

    #[test]
    fn large_arguments_fall_back_to_libm() {
        assert_eq!(LatTrig::new(0.1).at(0.5), LatTrig::new(0.5));
    }
}
