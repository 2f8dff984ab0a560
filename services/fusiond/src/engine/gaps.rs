//! IMU gaps (docs/services.md, "Gaps"): up to `timing.max_bridge_ms`
//! bridged at constant rate; during a static alignment, with the vehicle
//! seen at rest through the gap (the detector, and LDV readings covering
//! it), up to `timing.max_gap_at_rest_ms` only the samples are lost; any
//! other gap restarts the navigation.
use super::{Fusion, ImuIn};
use ldvnav_types::nav_flags;
use nav_core::{ImuIncrement, Phase};

impl Fusion {
    /// Judge the gap before `x` (if any), scaling `inc` when it is
    /// bridged or restarting the navigation; returns the epoch's flags.
    pub(super) fn handle_gap(&mut self, x: &ImuIn, inc: &mut ImuIncrement) -> u32 {
        let Some(last) = self.last_pushed_us else {
            return 0;
        };
        let dt_s = x.s.dt_s;
        let gap_s = (x.t_us - last) as f64 * 1e-6;
        if gap_s <= 1.5 * dt_s {
            return 0;
        }
        if gap_s <= self.cfg.timing.max_bridge_ms * 1e-3 {
            // Constant rate over the gap.
            let k = gap_s / dt_s;
            inc.dt_s = gap_s;
            inc.d_theta_b *= k;
            inc.d_v_b *= k;
            self.counters.bridged += 1;
            nav_flags::AFTER_IMU_GAP
        } else if gap_s <= self.cfg.timing.max_gap_at_rest_ms * 1e-3
            && self.at_rest_through(last, x.t_us)
        {
            // At rest the alignment averages specific force and Earth rate:
            // a gap only means fewer samples. The sample keeps its own
            // interval.
            tracing::warn!(
                gap_s,
                "IMU gap during the static alignment: samples lost, alignment goes on"
            );
            self.counters.gaps_at_rest += 1;
            nav_flags::AFTER_IMU_GAP
        } else {
            tracing::warn!(gap_s, "IMU gap too long to bridge: navigation restarts");
            self.counters.resets += 1;
            self.reset();
            0
        }
    }

    /// A static alignment is under way and the vehicle is seen at rest
    /// through the IMU gap (from_us, to_us]: by the detector, and by LDV
    /// readings that cover the gap, every one of them at rest.
    fn at_rest_through(&self, from_us: i64, to_us: i64) -> bool {
        self.nav
            .as_ref()
            .is_some_and(|n| n.phase() != Phase::Navigating)
            && self.det.is_stationary()
            && self.witness.saw_rest_through(from_us, to_us)
    }
}

/// Fastest LDV speed that still counts as at rest before the alignment, m/s.
pub(super) const REST_SPEED_MPS: f64 = 0.05;

/// Longest stretch of an IMU gap without an LDV reading that still counts
/// as watched, µs (10 LDV intervals at 100 Hz).
const WITNESS_STEP_US: i64 = 100_000;

/// The LDV readings received since the last IMU epoch: their device-time
/// span, the longest step between them and the fastest speed.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct LdvWitness {
    first_us: Option<i64>,
    last_us: i64,
    max_step_us: i64,
    peak_mps: f64,
}

impl LdvWitness {
    pub(super) fn push(&mut self, t_us: i64, speed_mps: f64) {
        match self.first_us {
            None => {
                self.first_us = Some(t_us);
                self.last_us = t_us;
            }
            Some(f) => {
                // Out of order, a reading only narrows a step it falls in;
                // counting it as none is on the safe side.
                self.max_step_us = self.max_step_us.max(t_us - self.last_us);
                self.first_us = Some(f.min(t_us));
                self.last_us = self.last_us.max(t_us);
            }
        }
        self.peak_mps = self.peak_mps.max(speed_mps.abs());
    }

    /// Readings all at rest, from within WITNESS_STEP_US of `from_us` to
    /// within it of `to_us`, no step between them longer than that.
    fn saw_rest_through(&self, from_us: i64, to_us: i64) -> bool {
        self.first_us
            .is_some_and(|f| f - from_us <= WITNESS_STEP_US)
            && to_us - self.last_us <= WITNESS_STEP_US
            && self.max_step_us <= WITNESS_STEP_US
            && self.peak_mps <= REST_SPEED_MPS
    }
}
