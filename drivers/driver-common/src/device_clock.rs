//! The sensors' 32-bit µs device clocks, unwrapped to 64 bits: a stamp
//! below the previous one is taken as a wrap (every 71.6 min), which is the
//! only way such a clock goes back. Both drivers use this one rule.

/// Unwraps one device's 32-bit µs clock.
#[derive(Debug, Clone, Copy, Default)]
pub struct DeviceClock {
    epoch_us: u64,
    last_us: Option<u32>,
}

impl DeviceClock {
    /// The 64-bit time of the 32-bit stamp `t_us` (stamps in arrival order).
    pub fn unwrap(&mut self, t_us: u32) -> u64 {
        if self.last_us.is_some_and(|last| t_us < last) {
            self.epoch_us += 1 << 32;
        }
        self.last_us = Some(t_us);
        self.epoch_us + u64::from(t_us)
    }
}

#[cfg(test)]
mod tests {
    use super::DeviceClock;

    #[test]
    fn wraps_once_per_turn_and_stays_monotonic() {
        let mut c = DeviceClock::default();
        assert_eq!(c.unwrap(10), 10);
        assert_eq!(c.unwrap(u32::MAX - 5), u64::from(u32::MAX) - 5);
        assert_eq!(c.unwrap(3), (1u64 << 32) + 3);
        assert_eq!(
            c.unwrap(3),
            (1u64 << 32) + 3,
            "a repeated stamp is not a wrap"
        );
        assert_eq!(c.unwrap(5000), (1u64 << 32) + 5000);
    }
}
