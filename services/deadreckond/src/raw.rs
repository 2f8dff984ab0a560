//! The raw-LDV fallback: while fusiond's velocity is stale (fusiond stopped,
//! restarting, hung) the raw `ldvnav/ldv` readings stand in for it,
//! compensated with the last calibration fusiond published, in reception
//! order among the IMU epochs (docs/services.md, "deadreckond").
use super::{DrService, RAW};
use ldvnav_types::{ldv_flags, LdvSample};

impl DrService {
    /// Without the raw-LDV fallback: the last good reading is held while
    /// fusiond's velocity is stale (the comparison of the fallback's test).
    pub fn without_raw_fallback(mut self) -> Self {
        self.fallback_enabled = false;
        self
    }

    /// A raw reading of the LDV driver (`ldvnav/ldv`). Used only while
    /// fusiond's velocity is stale, in reception order among the IMU epochs.
    pub fn push_raw_ldv(&mut self, l: &LdvSample) {
        let ok = l.flags & ldv_flags::VALID != 0
            && l.flags & ldv_flags::LOW_SIGNAL == 0
            && nav_core::navigator::plausible_ldv_speed(l.speed_mps);
        if !ok || !self.fallback_enabled {
            return;
        }
        if self.raw.iter().all(Option::is_some) {
            // Full: the oldest goes (applied if the fallback is on).
            self.apply_raw_up_to(self.oldest_raw_t().unwrap_or(0));
        }
        if let Some(slot) = self.raw.iter_mut().find(|r| r.is_none()) {
            *slot = Some((l.t_ns, l.speed_mps));
        }
    }

    fn oldest_raw_t(&self) -> Option<u64> {
        self.raw.iter().flatten().map(|r| r.0).min()
    }

    /// Take the raw readings received up to `t_ns`, oldest first; applied
    /// while on the fallback, dropped otherwise.
    pub(crate) fn apply_raw_up_to(&mut self, t_ns: u64) {
        loop {
            let next = (0..RAW)
                .filter(|&i| self.raw[i].is_some_and(|r| r.0 <= t_ns))
                .min_by_key(|&i| self.raw[i].map_or(u64::MAX, |r| r.0));
            let Some((_, speed)) = next.and_then(|i| self.raw[i].take()) else {
                return;
            };
            if self.on_raw {
                if let Some(dr) = self.dr.as_mut() {
                    dr.push_ldv(speed);
                    self.raw_used += 1;
                }
            }
        }
    }
}
