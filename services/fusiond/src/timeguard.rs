//! Timestamp guard of one input stream (docs/services.md, "Hostile
//! timestamps"), in front of the merger.
//!
//! The merger already drops what is older than what it released (late) or
//! equal to something held (duplicate), and the engine bridges or restarts
//! on real gaps. Two clock faults would still do lasting harm, and this
//! guard catches them:
//! - **A forward glitch**: one sample stamped far ahead (a corrupted but
//!   CRC-valid time, a counter hiccup). Passed on, it would restart the
//!   navigation and make every following, correctly stamped sample "late"
//!   until the clock caught up with the glitch. Rule: a step forward of more
//!   than `max_step_us` is *held* until the next sample: if that one
//!   continues from the held time, the jump was real (a gap: both are passed
//!   on); if it continues from before the jump, the held sample was a glitch
//!   (dropped, counted); if it jumps again, the held one is dropped and the
//!   new one held.
//! - **A clock reset** (the device restarted its time): every sample is
//!   behind the released time and would be dropped as late forever. Rule:
//!   `reset_after` consecutive samples behind the last one passed, each
//!   continuing from the previous one, mean the clock was reset: the guard
//!   says so (the engine restarts the navigation on the new time base,
//!   keeping the calibration) and passes the sample.
//!
//! Pure: times in, verdicts out; no clock read.
use crate::reorder::Timed;

/// Counters of one guard.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GuardCounters {
    /// Samples dropped as forward glitches.
    pub glitches: u64,
    /// Clock resets recognised.
    pub clock_resets: u64,
}

/// What to do with what was offered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Guarded<T> {
    /// Pass this sample on.
    Pass(T),
    /// A jump confirmed: pass the held sample, then this one.
    Confirmed(T, T),
    /// The clock was reset: restart on the new time base, then pass this.
    ClockReset(T),
    /// Held (a possible glitch); nothing to pass now.
    Held,
}

/// Guard of one stream.
#[derive(Debug, Clone)]
pub struct TimeGuard<T: Timed> {
    max_step_us: i64,
    reset_after: u32,
    last_us: Option<i64>,
    suspect: Option<T>,
    back_run: u32,
    back_last_us: Option<i64>,
    /// Counters.
    pub counters: GuardCounters,
}

impl<T: Timed> TimeGuard<T> {
    /// A guard holding steps longer than `max_step_us`, recognising a clock
    /// reset after `reset_after` consecutive samples behind.
    pub fn new(max_step_us: i64, reset_after: u32) -> Self {
        Self {
            max_step_us,
            reset_after,
            last_us: None,
            suspect: None,
            back_run: 0,
            back_last_us: None,
            counters: GuardCounters::default(),
        }
    }

    /// Forget the time base (after a restart on a new one).
    pub fn clear(&mut self) {
        self.last_us = None;
        self.suspect = None;
        self.back_run = 0;
        self.back_last_us = None;
    }

    fn follows(&self, t: i64, from: i64) -> bool {
        t > from && t - from <= self.max_step_us
    }

    /// Offer a sample.
    pub fn push(&mut self, x: T) -> Guarded<T> {
        let t = x.t_us();
        let Some(last) = self.last_us else {
            self.last_us = Some(t);
            return Guarded::Pass(x);
        };
        if let Some(s) = self.suspect.take() {
            if self.follows(t, s.t_us()) {
                self.last_us = Some(t);
                return Guarded::Confirmed(s, x);
            }
            self.counters.glitches += 1;
            if !self.follows(t, last) && t > last {
                // Another jump: hold this one instead.
                self.suspect = Some(x);
                return Guarded::Held;
            }
        }
        if t > last + self.max_step_us {
            self.suspect = Some(x);
            return Guarded::Held;
        }
        if t <= last {
            // Behind: the merger drops it as late or duplicate, unless a run
            // of them shows the clock was reset.
            let continues = self.back_last_us.is_some_and(|b| self.follows(t, b));
            self.back_run = if continues { self.back_run + 1 } else { 1 };
            self.back_last_us = Some(t);
            if self.back_run >= self.reset_after {
                self.counters.clock_resets += 1;
                self.clear();
                self.last_us = Some(t);
                return Guarded::ClockReset(x);
            }
            return Guarded::Pass(x);
        }
        self.back_run = 0;
        self.back_last_us = None;
        self.last_us = Some(t);
        Guarded::Pass(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Copy, PartialEq)]
    struct S(i64);
    impl Timed for S {
        fn t_us(&self) -> i64 {
            self.0
        }
    }

    fn feed(g: &mut TimeGuard<S>, ts: &[i64]) -> Vec<Guarded<S>> {
        ts.iter().map(|&t| g.push(S(t))).collect()
    }

    #[test]
    fn a_single_forward_glitch_is_dropped() {
        let mut g = TimeGuard::new(50_000, 20);
        let out = feed(&mut g, &[0, 5_000, 3_600_000_000, 10_000, 15_000]);
        assert_eq!(out[2], Guarded::Held);
        assert_eq!(out[3], Guarded::Pass(S(10_000)));
        assert_eq!(out[4], Guarded::Pass(S(15_000)));
        assert_eq!(g.counters.glitches, 1);
    }

    #[test]
    fn a_real_gap_is_confirmed_by_the_next_sample() {
        let mut g = TimeGuard::new(50_000, 20);
        let out = feed(&mut g, &[0, 5_000, 10_005_000, 10_010_000, 10_015_000]);
        assert_eq!(out[2], Guarded::Held);
        assert_eq!(out[3], Guarded::Confirmed(S(10_005_000), S(10_010_000)));
        assert_eq!(out[4], Guarded::Pass(S(10_015_000)));
        assert_eq!(g.counters.glitches, 0);
    }

    #[test]
    fn a_clock_reset_is_recognised_after_a_run_behind() {
        let mut g = TimeGuard::new(50_000, 4);
        let mut ts: Vec<i64> = (0..10).map(|k| 1_000_000 + k * 5_000).collect();
        ts.extend((0..6).map(|k| k * 5_000));
        let out = feed(&mut g, &ts);
        // Three behind pass on (the merger counts them late), the fourth resets.
        assert!(out[10..13].iter().all(|o| matches!(o, Guarded::Pass(_))));
        assert_eq!(out[13], Guarded::ClockReset(S(15_000)));
        assert_eq!(out[14], Guarded::Pass(S(20_000)));
        assert_eq!(g.counters.clock_resets, 1);
    }

    #[test]
    fn single_steps_back_and_duplicates_are_left_to_the_merger() {
        let mut g = TimeGuard::new(50_000, 4);
        let out = feed(&mut g, &[0, 5_000, 5_000, 2_000, 10_000, 10_000, 15_000]);
        assert!(out.iter().all(|o| matches!(o, Guarded::Pass(_))));
        assert_eq!(g.counters, GuardCounters::default());
    }
}
