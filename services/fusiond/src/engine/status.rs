//! The 1 s status report and the alarms judged over its period
//! (`INPUT_DROPPED`, `CLOCK_MISMATCH`), from the engine's counters and the
//! subscribers' sequence counters the shell passes in. Here, not in the
//! process's loop, so that tests reach every alarm.
use super::Fusion;
use ldvnav_types::{alarms, FusionStatus, SCHEMA_VERSION};

/// One input stream's sequence counters, as the subscriber counted them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StreamCounts {
    /// Samples received.
    pub received: u64,
    /// Gaps in the sequence numbers.
    pub lost: u64,
    /// Duplicates dropped.
    pub duplicates: u64,
    /// Publisher restarts (numbers went back).
    pub restarts: u64,
}

/// What the previous report counted (differences over the period).
#[derive(Debug, Clone, Copy, Default)]
pub struct ReportMemory {
    received: (u64, u64),
    dropped: u64,
    ldv_late: u64,
    ldv_received: u64,
}

impl Fusion {
    /// The status message for a report period of `period_s` ending at
    /// `t_ns`. `INPUT_DROPPED`: an input was refused since the last report
    /// (invalid, late, duplicate, overflow); `CLOCK_MISMATCH`: more than half
    /// of the period's LDV readings came too late to use (the LDV's clock or
    /// latency is off, docs/services.md "Time base"). `extra_alarms` are the
    /// shell's own (a calibration file set aside). The NIS mean restarts.
    pub fn report(
        &mut self,
        imu: StreamCounts,
        ldv: StreamCounts,
        period_s: f64,
        t_ns: u64,
        extra_alarms: u32,
    ) -> FusionStatus {
        let c = self.counters;
        let m = self.merge_counters();
        let counters = self.filter_counters();
        let mem = self.report_memory;
        let dropped = c.invalid
            + m.imu_late
            + m.ldv_late
            + m.duplicates
            + m.overflow
            + imu.duplicates
            + ldv.duplicates;
        let mut a = self.alarms() | extra_alarms;
        if dropped > mem.dropped {
            a |= alarms::INPUT_DROPPED;
        }
        let ldv_late = m.ldv_late + counters.late;
        let late = ldv_late.saturating_sub(mem.ldv_late);
        let got = ldv.received.saturating_sub(mem.ldv_received);
        if got > 0 && 2 * late > got {
            a |= alarms::CLOCK_MISMATCH;
        }
        let rate = |now: u64, before: u64| (now.saturating_sub(before)) as f64 / period_s;
        let st = self.state();
        let status = FusionStatus {
            schema: SCHEMA_VERSION,
            alarms: a,
            t_ns,
            phase: crate::msgs::phase_code(self.phase()),
            imu_rate_hz: rate(imu.received, mem.received.0),
            ldv_rate_hz: rate(ldv.received, mem.received.1),
            imu_received: imu.received,
            ldv_received: ldv.received,
            imu_lost: imu.lost,
            ldv_lost: ldv.lost,
            duplicates: m.duplicates + imu.duplicates + ldv.duplicates,
            late: m.imu_late + m.ldv_late + counters.late,
            invalid: c.invalid + counters.invalid,
            imu_gaps_bridged: c.bridged,
            updates: counters.updates,
            gated: counters.rejected,
            last_nis: st.map_or(f64::NAN, |s| s.last_nis),
            mean_nis: self.take_mean_nis(),
            publisher_restarts: imu.restarts + ldv.restarts,
            ..Default::default()
        };
        self.report_memory = ReportMemory {
            received: (imu.received, ldv.received),
            dropped,
            ldv_late,
            ldv_received: ldv.received,
        };
        status
    }
}
