//! Gate lock-out watch, eq. (L.20) of `docs/ldv-filter.md`. A filter whose
//! state went wrong with a collapsed sigma rejects most readings at its
//! gate and so never comes back (the cascade of a late LDV: dk takes up the
//! delay at a pull-away, then gates its own correction). The NIS gate may
//! reject 0.1 % of the readings of a consistent filter; the watch counts the
//! rejected fraction over blocks of update attempts and declares a lock-out
//! when a block rejects more than [`LOCKOUT_FRACTION`].
//!
//! What it does then is the filter's ([`crate::ldv_filter::LdvFilter`]):
//! it gives the states that a cascade corrupts their prior variance back,
//! dk at least what the block's forward residuals ask for (a prior can be
//! the wrong thing to go back to: a bad saved calibration).

/// Update attempts per block: 2 s of updates at 100 Hz ([`GateWatch::new`]
/// takes the block for another update rate).
pub const BLOCK: u32 = 200;
/// Rejected fraction of a block that is a lock-out.
pub const LOCKOUT_FRACTION: f64 = 0.3;
/// Velocity sigma added on recovery, m/s per axis.
pub const RECOVERY_VEL_SIGMA_MPS: f64 = 0.05;

/// Counts over the current block; the verdict of the last complete one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GateWatch {
    /// Update attempts per block.
    block: u32,
    attempts: u32,
    rejected: u32,
    /// Sum over the block of the forward residual relative to the reading.
    rel_sum: f64,
    /// Mean relative forward residual of the last complete block: how far
    /// off a scale would have to be to explain it (sets the recovery).
    pub last_rel_residual: f64,
    /// Rejected fraction of the last complete block.
    pub last_fraction: f64,
    /// The last complete block was a lock-out (an alarm until a block passes).
    pub locked_out: bool,
}

impl Default for GateWatch {
    fn default() -> Self {
        Self::new(BLOCK)
    }
}

impl GateWatch {
    /// A watch over blocks of `block` update attempts (at least 1).
    pub fn new(block: u32) -> Self {
        Self {
            block: block.max(1),
            attempts: 0,
            rejected: 0,
            rel_sum: 0.0,
            last_rel_residual: 0.0,
            last_fraction: 0.0,
            locked_out: false,
        }
    }

    /// Note the forward residual of the attempt about to be pushed, relative
    /// to the reading (`|r_fwd| / |y|`).
    pub fn note_residual(&mut self, rel: f64) {
        if rel.is_finite() {
            self.rel_sum += rel;
        }
    }

    /// Count one update attempt; true when it completes a block that is a
    /// lock-out (recover now).
    pub fn push(&mut self, rejected: bool) -> bool {
        self.attempts += 1;
        self.rejected += u32::from(rejected);
        if self.attempts < self.block {
            return false;
        }
        self.last_fraction = f64::from(self.rejected) / f64::from(self.attempts);
        self.last_rel_residual = self.rel_sum / f64::from(self.attempts);
        self.locked_out = self.last_fraction > LOCKOUT_FRACTION;
        self.attempts = 0;
        self.rejected = 0;
        self.rel_sum = 0.0;
        self.locked_out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_block_mostly_rejected_is_a_lockout_and_a_good_one_clears_it() {
        let mut w = GateWatch::default();
        let hits: Vec<bool> = (0..BLOCK).map(|i| w.push(i % 2 == 0)).collect();
        assert_eq!(hits.iter().filter(|&&h| h).count(), 1);
        assert!(hits[BLOCK as usize - 1] && w.locked_out);
        assert!((w.last_fraction - 0.5).abs() < 1e-12);
        for i in 0..BLOCK {
            assert!(!w.push(i % 100 == 0));
        }
        assert!(!w.locked_out && w.last_fraction == 0.01);
        assert_eq!(w.last_rel_residual, 0.0);
    }
}
