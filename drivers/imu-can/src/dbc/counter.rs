//! A device's rolling counter in a DBC signal (docs/protocols/dbc-imu.md):
//! the same value again is a duplicate, a jump of k is k - 1 lost samples,
//! modulo the signal's width (a 4-bit counter wraps 15 -> 0 without a gap).

/// What one counter value says.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CounterStep {
    /// The next value (or the first).
    Next,
    /// The same value again: drop the sample.
    Duplicate,
    /// This many samples were lost before this one.
    Gap(u64),
}

/// The last value of a `bits`-wide counter.
#[derive(Debug, Clone, Copy, Default)]
pub struct RollingCounter {
    last: Option<u64>,
}

impl RollingCounter {
    /// Judge value `n` of a `bits`-wide counter (a duplicate leaves the state as it was).
    pub fn step(&mut self, n: u64, bits: u16) -> CounterStep {
        let modulo = if bits >= 64 { u64::MAX } else { 1u64 << bits };
        let step = self.last.map(|last| n.wrapping_sub(last) % modulo.max(1));
        match step {
            Some(0) => return CounterStep::Duplicate,
            _ => self.last = Some(n),
        }
        match step {
            Some(s) if s > 1 => CounterStep::Gap(s - 1),
            _ => CounterStep::Next,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_gaps_and_the_wrap() {
        let mut c = RollingCounter::default();
        let got: Vec<CounterStep> = [14u64, 15, 0, 0, 3].iter().map(|&n| c.step(n, 4)).collect();
        use CounterStep::*;
        assert_eq!(got, [Next, Next, Next, Duplicate, Gap(2)]);
    }
}
