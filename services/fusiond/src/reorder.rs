//! Time ordering of the two input streams (docs/services.md, "Input order").
//!
//! The navigator needs IMU epochs strictly in time order and an LDV reading
//! at `t_l` after the first IMU epoch `t_k >= t_l` (it interpolates the SINS
//! to `t_l` between `t_k-1` and `t_k`). Samples arrive over two links with
//! different latency, so the merger holds them briefly:
//! - IMU epoch `t_k` is released once no LDV reading with time `<= t_k-1`
//!   can still come (those must be processed before `t_k`; the ones in
//!   `(t_k-1, t_k]` come after it): the newest LDV time seen plus the
//!   smallest LDV interval is past `t_k-1`; or the LDV stream is down; or the epoch has waited the
//!   reorder window since it *arrived* (reception time, so the bound holds
//!   in a live system and in an accelerated replay alike).
//! - LDV reading `t_l` is released right after the IMU epoch covering it.
//! - A sample older than what was already released is *late*: counted and
//!   dropped, never inserted into history. A sample with the time of one
//!   already held is a *duplicate*: counted and dropped.
//!
//! Both queues have fixed capacity (allocated once); when full the oldest
//! entry is released early (IMU) or dropped (LDV), counted as overflow.
use std::collections::VecDeque;

/// Something with a time, µs on the navigation time base.
pub trait Timed: Copy {
    /// Time, µs.
    fn t_us(&self) -> i64;
}

/// Merger settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MergeConfig {
    /// Longest an IMU epoch waits for the LDV, ns of reception time.
    pub window_ns: u64,
    /// Smallest interval between two LDV readings, µs (half the period is safe).
    pub ldv_min_interval_us: i64,
    /// IMU queue capacity.
    pub imu_capacity: usize,
    /// LDV queue capacity.
    pub ldv_capacity: usize,
    /// A reading older than the last released interval still goes to the
    /// navigator when it is at most this much older, µs: the realistic
    /// model takes a reading at the time it describes from its history of
    /// epochs (docs/ldv-filter.md (L.17)), so a late LDV clock is its
    /// business, not the merger's. 0: the paper model's rule (dropped).
    pub ldv_late_horizon_us: i64,
}

/// Counters of the merger.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MergeCounters {
    /// IMU samples older than the last released epoch.
    pub imu_late: u64,
    /// LDV readings older than the IMU interval they would need.
    pub ldv_late: u64,
    /// Samples whose time equals one already held or released.
    pub duplicates: u64,
    /// IMU epochs released early or LDV readings dropped because a queue was full.
    pub overflow: u64,
}

/// One released input, in processing order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Released<I, L> {
    /// An IMU epoch.
    Imu(I),
    /// An LDV reading (its covering IMU epoch was released before it).
    Ldv(L),
}

/// The merger.
#[derive(Debug)]
pub struct Merger<I: Timed, L: Timed> {
    cfg: MergeConfig,
    imu: VecDeque<Held<I>>,
    ldv: VecDeque<L>,
    newest_ldv_us: Option<i64>,
    /// Times of the last two released IMU epochs (previous, last).
    released_imu: (Option<i64>, Option<i64>),
    ldv_down: bool,
    /// Counters.
    pub counters: MergeCounters,
}

/// An IMU epoch with its arrival time.
#[derive(Debug, Clone, Copy)]
struct Held<I> {
    x: I,
    arrival_ns: u64,
}

impl<I: Timed> Timed for Held<I> {
    fn t_us(&self) -> i64 {
        self.x.t_us()
    }
}

/// Insert `x` keeping `q` sorted by time; false if its time is already there.
fn insert_sorted<T: Timed>(q: &mut VecDeque<T>, x: T) -> bool {
    let t = x.t_us();
    // Almost always appended at the back: search from there.
    let mut i = q.len();
    while i > 0 && q[i - 1].t_us() > t {
        i -= 1;
    }
    if i > 0 && q[i - 1].t_us() == t {
        return false;
    }
    q.insert(i, x);
    true
}

impl<I: Timed, L: Timed> Merger<I, L> {
    /// New merger; the queues are allocated here, once.
    pub fn new(cfg: MergeConfig) -> Self {
        Self {
            imu: VecDeque::with_capacity(cfg.imu_capacity + 1),
            ldv: VecDeque::with_capacity(cfg.ldv_capacity + 1),
            cfg,
            newest_ldv_us: None,
            released_imu: (None, None),
            ldv_down: false,
            counters: MergeCounters::default(),
        }
    }

    /// Mark the LDV stream down (IMU epochs stop waiting for it) or up.
    pub fn set_ldv_down(&mut self, down: bool) {
        self.ldv_down = down;
    }

    /// Forget everything held (navigator reset); counters are kept.
    pub fn clear(&mut self) {
        self.imu.clear();
        self.ldv.clear();
        self.released_imu = (None, None);
    }

    /// Offer an IMU epoch that arrived at `now_ns`.
    pub fn push_imu(&mut self, s: I, now_ns: u64) {
        let t = s.t_us();
        if self.released_imu.1.is_some_and(|r| t <= r) {
            if self.released_imu.1 == Some(t) {
                self.counters.duplicates += 1;
            } else {
                self.counters.imu_late += 1;
            }
            return;
        }
        if !insert_sorted(
            &mut self.imu,
            Held {
                x: s,
                arrival_ns: now_ns,
            },
        ) {
            self.counters.duplicates += 1;
        }
    }

    /// Offer an LDV reading.
    pub fn push_ldv(&mut self, s: L) {
        let t = s.t_us();
        // It needs the interval (prev, last] or a later one, or one the
        // navigator still holds.
        if self
            .released_imu
            .0
            .is_some_and(|p| t <= p - self.cfg.ldv_late_horizon_us)
        {
            self.counters.ldv_late += 1;
            return;
        }
        if !insert_sorted(&mut self.ldv, s) {
            self.counters.duplicates += 1;
            return;
        }
        if self.ldv.len() > self.cfg.ldv_capacity {
            self.ldv.pop_front();
            self.counters.overflow += 1;
        }
        self.newest_ldv_us = Some(self.newest_ldv_us.map_or(t, |n| n.max(t)));
    }

    /// The next input to process at `now_ns`, if its turn has come.
    pub fn pop(&mut self, now_ns: u64) -> Option<Released<I, L>> {
        // An LDV reading covered by the last released epoch goes first.
        if let (Some(l), Some(last)) = (self.ldv.front(), self.released_imu.1) {
            if l.t_us() <= last {
                let l = self.ldv.pop_front()?;
                if self
                    .released_imu
                    .0
                    .is_some_and(|p| l.t_us() <= p - self.cfg.ldv_late_horizon_us)
                {
                    self.counters.ldv_late += 1;
                    return self.pop(now_ns);
                }
                return Some(Released::Ldv(l));
            }
        }
        let head = *self.imu.front()?;
        let t = head.t_us();
        let full = self.imu.len() > self.cfg.imu_capacity;
        // Epoch t may go once every LDV reading that belongs *before* it has
        // arrived: those up to the previous epoch (readings in (prev, t] are
        // processed after t, so they may still come).
        let need = self.released_imu.1.unwrap_or(t);
        let ldv_past = self
            .newest_ldv_us
            .is_some_and(|n| n + self.cfg.ldv_min_interval_us > need);
        let waited = now_ns.saturating_sub(head.arrival_ns) >= self.cfg.window_ns;
        if self.ldv_down || ldv_past || waited || full {
            if full && !(self.ldv_down || ldv_past || waited) {
                self.counters.overflow += 1;
            }
            self.imu.pop_front();
            self.released_imu = (self.released_imu.1, Some(t));
            return Some(Released::Imu(head.x));
        }
        None
    }

    /// Samples held now (IMU, LDV).
    pub fn held(&self) -> (usize, usize) {
        (self.imu.len(), self.ldv.len())
    }
}
