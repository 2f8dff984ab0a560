//! Reading the LDV calibration filter's state: sigmas, covariances, the
//! converged flags. Reading changes nothing (docs/ldv-filter.md; the
//! covariance is the last completed propagation's, (L.11p)). Part of
//! [`super::LdvFilter`].
use super::{Cov8, LdvFilter, PMat};
use crate::calib::LdvModelKind;
use crate::idx::{self, at};

impl LdvFilter {
    /// Which IMU states are consider parameters (K.2s), (L.21a) (none when
    /// the IMU states are off).
    pub fn imu_consider(&self) -> [bool; idx::N_IMU_SF] {
        std::array::from_fn(|k| self.cfg.imu.estimate && self.kf.consider[idx::IMU_SF.start + k])
    }

    /// Which car states are consider (Schmidt) states, not estimated
    /// ([`idx::CAR`] order; the roll axis's depth, eq. (L.3e)).
    pub fn car_consider(&self) -> [bool; idx::N_CAR] {
        std::array::from_fn(|k| self.kf.consider[idx::CAR.start + k])
    }

    /// 1-sigma of the IMU states ([`idx::IMU_SF`] order; 0 when not estimated).
    pub fn sigma_imu(&self) -> [f64; idx::N_IMU_SF] {
        std::array::from_fn(|k| {
            let i = idx::IMU_SF.start + k;
            self.kf.p[(i, i)].max(0.0).sqrt()
        })
    }

    /// 1-sigma of the delay and the clock rate (0 when not estimated).
    pub fn sigma_time(&self) -> [f64; 2] {
        let p = &self.kf.p;
        [
            p[(idx::DELAY, idx::DELAY)].max(0.0).sqrt(),
            p[(idx::CLOCK_RATE, idx::CLOCK_RATE)].max(0.0).sqrt(),
        ]
    }

    /// Full covariance as of the last completed propagation. Reading it
    /// changes nothing: epochs that wait to be propagated together (L.11p)
    /// are not in it yet, so it may be up to [`super::MAX_EPOCHS_AT_ONCE`] - 1 IMU
    /// epochs old. [`flush`] propagates them now.
    ///
    /// [`flush`]: LdvFilter::flush
    pub fn covariance(&self) -> &PMat {
        &self.kf.p
    }

    /// Covariance of the 8 calibration states, with the forward
    /// accelerometer's scale factor considered in dk's (L.23).
    pub fn cov8(&self) -> Cov8 {
        let mut c = self
            .kf
            .p
            .fixed_view::<8, 8>(at(idx::CAL), at(idx::CAL))
            .into_owned();
        let k = idx::DK - idx::CAL.start;
        c[(k, k)] += self.cfg.imu.dk_consider_var();
        c
    }

    /// 1-sigma of the 8 calibration states.
    pub fn sigma8(&self) -> [f64; 8] {
        let c = self.cov8();
        std::array::from_fn(|i| c[(i, i)].max(0.0).sqrt())
    }

    /// 1-sigma of the car states ([`idx::CAR`] order; 0 for a state not in use).
    pub fn sigma_car(&self) -> [f64; idx::N_CAR] {
        std::array::from_fn(|i| {
            let k = idx::CAR.start + i;
            self.kf.p[(k, k)].max(0.0).sqrt()
        })
    }

    /// Whether calibration state `i` (0..8, [`idx::CAL`] order) is part of the model.
    pub fn in_model(&self, i: usize) -> bool {
        !(self.cfg.meas.model == LdvModelKind::Traditional && i >= 6)
    }

    /// Converged flags (sigma below the configured threshold; never for a
    /// state the model does not have).
    pub fn converged8(&self) -> [bool; 8] {
        let s = self.sigma8();
        std::array::from_fn(|i| self.in_model(i) && s[i] < self.cfg.converged_sigma[i])
    }
}
