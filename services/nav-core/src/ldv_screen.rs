//! The LDV outlier screen of the realistic model, eq. (L.15c) of
//! `docs/ldv-filter.md`: an update takes the mean of ten readings (L.15b),
//! and one outlier in ten is diluted tenfold there, so that the NIS gate
//! throws the other nine away with it or, if it is small enough, lets it
//! in. Each moving reading's forward residual is therefore compared with
//! the last reading accepted before it: over 10-25 ms the car's forward
//! residual does not jump, an outlier does. A reading whose jump exceeds
//! [`SCREEN_SIGMAS`] times what two readings' noise gives (at the bound of
//! (L.10g), twice the data sheet) is left out alone. Pure, fixed-size.
use crate::idx;
use nalgebra::SVector;

/// Threshold of the jump, in sigmas of the difference of two readings'
/// noise at twice their data sheet's (the LDV row's bound (L.10g)).
pub(crate) const SCREEN_SIGMAS: f64 = 6.0;
/// A run of this many readings left out in a row is a new level, not an
/// outlier: the next reading is accepted whatever its jump (a wrong state
/// must reach the NIS gate and the lock-out watch (L.20)).
pub(crate) const SCREEN_MAX_RUN: u32 = 3;
/// After this long without an accepted reading the screen starts again, s.
pub(crate) const SCREEN_MAX_GAP_S: f64 = 0.1;

/// The screen's reference: the last accepted reading's forward residual,
/// kept as the error state of now sees it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Screen {
    /// Forward residual (m axes) of the reference, m/s.
    r_ref: f64,
    /// Its Jacobian row, for the feedback.
    h_ref: SVector<f64, { idx::N }>,
    /// Its configured noise, m/s.
    sigma_ref: f64,
    /// Its IMU-clock time, s; `None`: no reference.
    t_ref: Option<f64>,
    /// Readings left out in a row.
    run: u32,
}

impl Default for Screen {
    fn default() -> Self {
        Self {
            r_ref: 0.0,
            h_ref: SVector::zeros(),
            sigma_ref: 0.0,
            t_ref: None,
            run: 0,
        }
    }
}

impl Screen {
    /// The reading at `t_s` with forward residual `r_fwd` (m axes), its
    /// Jacobian row `h_fwd` and configured noise `sigma`: `None` if it is
    /// accepted (and becomes the reference), else its normalised squared
    /// jump.
    pub(crate) fn check(
        &mut self,
        t_s: f64,
        r_fwd: f64,
        h_fwd: &SVector<f64, { idx::N }>,
        sigma: f64,
    ) -> Option<f64> {
        let fresh = self
            .t_ref
            .is_some_and(|t| (t_s - t).abs() <= SCREEN_MAX_GAP_S);
        if fresh && self.run < SCREEN_MAX_RUN {
            let s = 2.0 * sigma.hypot(self.sigma_ref);
            let q = (r_fwd - self.r_ref) / s;
            if q.abs() > SCREEN_SIGMAS {
                self.run += 1;
                return Some(q * q);
            }
        }
        *self = Self {
            r_ref: r_fwd,
            h_ref: *h_fwd,
            sigma_ref: sigma,
            t_ref: Some(t_s),
            run: 0,
        };
        None
    }

    /// After the feedback `dx`, the reference's residual is `r - h dx`.
    pub(crate) fn feedback(&mut self, dx: &SVector<f64, { idx::N }>) {
        if self.t_ref.is_some() {
            self.r_ref -= self.h_ref.dot(dx);
        }
    }

    /// No reference (a stop, a reading too slow to use).
    pub(crate) fn reset(&mut self) {
        self.t_ref = None;
        self.run = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn h() -> SVector<f64, { idx::N }> {
        let mut h = SVector::zeros();
        h[idx::DK] = -10.0;
        h
    }

    #[test]
    fn an_isolated_outlier_is_left_out_and_the_next_reading_passes() {
        let mut s = Screen::default();
        assert_eq!(
            s.check(0.00, 0.010, &h(), 0.012),
            None,
            "the first is the reference"
        );
        assert_eq!(s.check(0.01, 0.012, &h(), 0.012), None);
        // 0.5 m/s against a jump sigma of 2 * hypot(12, 12) mm/s = 34 mm/s.
        let q = s.check(0.02, 0.512, &h(), 0.012).expect("an outlier");
        assert!(
            (q.sqrt() - 0.5 / (2.0 * 0.012f64.hypot(0.012))).abs() < 1e-9,
            "{q}"
        );
        assert_eq!(
            s.check(0.03, 0.011, &h(), 0.012),
            None,
            "compared with the last accepted"
        );
    }

    #[test]
    fn a_new_level_is_accepted_after_a_run() {
        let mut s = Screen::default();
        assert_eq!(s.check(0.00, 0.0, &h(), 0.01), None);
        for k in 1..=SCREEN_MAX_RUN {
            assert!(s.check(0.01 * f64::from(k), 1.0, &h(), 0.01).is_some());
        }
        assert_eq!(
            s.check(0.04, 1.0, &h(), 0.01),
            None,
            "a level, not an outlier"
        );
        assert_eq!(s.check(0.05, 1.001, &h(), 0.01), None);
    }

    #[test]
    fn the_reference_follows_the_feedback_and_restarts_after_a_gap() {
        let mut s = Screen::default();
        assert_eq!(s.check(0.00, 0.30, &h(), 0.01), None);
        // A dk correction of -0.03 takes 0.3 m/s out of the residual.
        let mut dx = SVector::zeros();
        dx[idx::DK] = -0.03;
        s.feedback(&dx);
        assert_eq!(s.check(0.01, 0.0, &h(), 0.01), None);
        assert!(s.check(0.02, 0.3, &h(), 0.01).is_some());
        // After a gap anything starts again.
        assert_eq!(s.check(0.5, 0.3, &h(), 0.01), None);
        s.reset();
        assert_eq!(s.check(0.51, 5.0, &h(), 0.01), None);
    }
}
