//! Replay pacing shared by both drivers: when a recorded record is due.
//!
//! A recording plays at `speed` times its recorded pace. Without an origin,
//! its first record plays at once. With a common **origin** (a
//! CLOCK_MONOTONIC instant given to every driver of one replay), the
//! recording's *zero* plays at the origin, so two drivers replaying files of
//! the same drive stay aligned with each other, and a driver restarted in the
//! middle of a replay resumes where the others are instead of starting the
//! file again: records whose time has already passed when it starts are
//! skipped (counted), as a restarted driver on live hardware misses the
//! samples of its downtime.
//!
//! The recording's zero is its first record's time rounded down to the whole
//! second: the encoders put the simulator's t = 0 on a whole second (the
//! candump log's `--t0-s`, the capture's 0), so the IMU log and the LDV
//! capture of one simulated drive share it. Two *live* recordings share it
//! only if they were started in the same second of the same clock.
use std::time::Duration;

/// Records due within this long are handed out at once: the five classic
/// CAN frames of one IMU sample (20 µs apart) cost one wake-up, not five.
/// Replay timing is then exact to 0.5 ms.
pub const COALESCE_NS: u64 = 500_000;

/// What to do with the next record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Due {
    /// Hand it out now.
    Now,
    /// Wait this long, then ask again.
    In(Duration),
    /// Its time passed before this replay started (origin in the past): drop it.
    Skip,
}

/// Pace of one replay. Times: `t_rec_ns` on the recording's clock, `now_ns`
/// CLOCK_MONOTONIC; both passed in, so the pacer is testable without a clock.
#[derive(Debug, Clone)]
pub struct ReplayPace {
    speed: f64,
    origin_ns: Option<u64>,
    /// Monotonic time at which the recording's zero plays.
    base_ns: Option<u64>,
    zero_rec_ns: Option<u64>,
    started: bool,
    skipped: u64,
}

impl ReplayPace {
    /// `speed` times the recorded pace (0: as fast as possible, origin
    /// ignored); `origin_ns`: the common CLOCK_MONOTONIC origin, if any.
    pub fn new(speed: f64, origin_ns: Option<u64>) -> Self {
        Self {
            speed,
            origin_ns,
            base_ns: None,
            zero_rec_ns: None,
            started: false,
            skipped: 0,
        }
    }

    /// Records dropped because their time had passed at start-up.
    pub fn skipped(&self) -> u64 {
        self.skipped
    }

    /// When the record of recording time `t_rec_ns` is due, at `now_ns`.
    pub fn due(&mut self, t_rec_ns: u64, now_ns: u64) -> Due {
        if self.speed <= 0.0 {
            return Due::Now;
        }
        let zero = *self.zero_rec_ns.get_or_insert(match self.origin_ns {
            Some(_) => t_rec_ns - t_rec_ns % 1_000_000_000,
            None => t_rec_ns,
        });
        let base = *self.base_ns.get_or_insert(self.origin_ns.unwrap_or(now_ns));
        let due_ns = base + (t_rec_ns.saturating_sub(zero) as f64 / self.speed) as u64;
        if !self.started && self.origin_ns.is_some() && due_ns < now_ns {
            self.skipped += 1;
            return Due::Skip;
        }
        self.started = true;
        if due_ns > now_ns + COALESCE_NS {
            Due::In(Duration::from_nanos(due_ns - now_ns))
        } else {
            Due::Now
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: u64 = 1_000_000_000;

    #[test]
    fn without_origin_the_first_record_plays_at_once() {
        let mut p = ReplayPace::new(2.0, None);
        assert_eq!(p.due(1_700_000_000 * S + 5_000_000, 100), Due::Now);
        // One recorded second later plays half a second later.
        assert_eq!(
            p.due(1_700_000_001 * S + 5_000_000, 100),
            Due::In(Duration::from_millis(500))
        );
    }

    #[test]
    fn two_recordings_of_one_drive_align_on_the_origin() {
        // IMU log on Unix time (zero 1.7e9 s), LDV capture from 0: the same
        // drive time plays at the same instant.
        let origin = 50 * S;
        let mut imu = ReplayPace::new(10.0, Some(origin));
        let mut ldv = ReplayPace::new(10.0, Some(origin));
        let now = 40 * S;
        // The first records (IMU at 5 ms, LDV at 10 ms plus wire time) set the zero.
        assert!(matches!(
            imu.due(1_700_000_000 * S + 5_000_000, now),
            Due::In(_)
        ));
        assert!(matches!(ldv.due(10_370_000, now), Due::In(_)));
        let a = imu.due(1_700_000_000 * S + 3 * S, now);
        let b = ldv.due(3 * S + 370_000, now);
        let (Due::In(a), Due::In(b)) = (a, b) else {
            panic!("{a:?} {b:?}")
        };
        assert_eq!(a, Duration::from_millis(10_300));
        assert_eq!(b.as_nanos() - a.as_nanos(), 37_000);
    }

    #[test]
    fn a_restart_after_the_origin_skips_the_past_then_paces() {
        let origin = 10 * S;
        let mut p = ReplayPace::new(1.0, Some(origin));
        let now = 12 * S + 500_000_000; // 2.5 s into the replay
        for k in 0..250 {
            assert_eq!(p.due(k * 10_000_000, now), Due::Skip, "record {k}");
        }
        assert_eq!(p.due(2_500_000_000, now), Due::Now);
        // Once started, a late record is sent late, never skipped.
        assert_eq!(p.due(2_510_000_000, now + 50_000_000), Due::Now);
        assert_eq!(p.skipped(), 250);
    }

    #[test]
    fn speed_zero_is_as_fast_as_possible() {
        let mut p = ReplayPace::new(0.0, Some(100 * S));
        assert_eq!(p.due(5 * S, 0), Due::Now);
        assert_eq!(p.skipped(), 0);
    }
}
