//! What the engine tells its shell: state, counters, alarms (read-only
//! views of `Fusion`, apart from the NIS mean that resets on reading).
use super::Fusion;
use crate::timeguard::GuardCounters;
use ldvnav_types::alarms;
use nav_core::calib::LdvModelKind;
use nav_core::ldv_filter::LdvCounters;
use nav_core::navigator::NavigatorState;
use nav_core::Phase;

impl Fusion {
    /// The navigator's state (None while waiting for the vehicle to stand still).
    pub fn state(&self) -> Option<NavigatorState> {
        self.nav.as_ref().map(|n| n.state())
    }

    /// The filter's counters since start-up, over navigation restarts
    /// (monotonic, as subscribers computing rates expect).
    pub fn filter_counters(&self) -> LdvCounters {
        match &self.nav {
            Some(n) => add_counters(&self.carried, &n.state().counters),
            None => self.carried,
        }
    }

    /// Timestamp guard counters (IMU, LDV).
    pub fn guard_counters(&self) -> (GuardCounters, GuardCounters) {
        (self.imu_guard.counters, self.ldv_guard.counters)
    }

    /// The full error-state covariance while a filter runs, as of its last
    /// completed propagation (reading it changes nothing: `Navigator::covariance`).
    pub fn covariance(&self) -> Option<&nav_core::ldv_filter::PMat> {
        self.nav.as_ref().and_then(|n| n.covariance())
    }

    /// Phase for the status message.
    pub fn phase(&self) -> Option<Phase> {
        self.nav.as_ref().map(|n| n.phase())
    }

    /// The filter's model.
    pub fn model(&self) -> LdvModelKind {
        self.model
    }

    /// Merger counters.
    pub fn merge_counters(&self) -> crate::reorder::MergeCounters {
        self.merger.counters
    }

    /// Alarms active now (the input-dropped and clock bits are judged over
    /// a report period: [`Fusion::report`]).
    pub fn alarms(&self) -> u32 {
        let mut a = 0;
        if self.imu_lost {
            a |= alarms::IMU_LOST;
        }
        if self.ldv_lost {
            a |= alarms::LDV_LOST;
        }
        if self.save_failed {
            a |= alarms::CALIBRATION_SAVE_FAILED;
        }
        if self
            .nav
            .as_ref()
            .is_some_and(|n| n.state().row_noise.model_mismatch())
        {
            a |= alarms::MODEL_MISMATCH;
        }
        if self.nav.as_ref().is_some_and(|n| n.state().gate.locked_out) {
            a |= alarms::GATE_LOCKOUT;
        }
        a
    }

    /// Mean NIS of the updates since the last call (NaN if none).
    pub fn take_mean_nis(&mut self) -> f64 {
        let m = if self.nis_n == 0 {
            f64::NAN
        } else {
            self.nis_sum / self.nis_n as f64
        };
        self.nis_sum = 0.0;
        self.nis_n = 0;
        m
    }

    /// True once the filter has started from a loaded calibration.
    pub fn from_file(&self) -> bool {
        self.from_file
    }
}

/// Sum of two sets of filter counters.
pub(super) fn add_counters(a: &LdvCounters, b: &LdvCounters) -> LdvCounters {
    LdvCounters {
        updates: a.updates + b.updates,
        rejected: a.rejected + b.rejected,
        screened: a.screened + b.screened,
        slow: a.slow + b.slow,
        zupts: a.zupts + b.zupts,
        lockouts: a.lockouts + b.lockouts,
        late: a.late + b.late,
        invalid: a.invalid + b.invalid,
    }
}
