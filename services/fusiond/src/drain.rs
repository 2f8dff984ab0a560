//! Draining the two input queues in the order the drivers read the samples.
//!
//! After a stall (the process descheduled, a slow disk, a debugger) both
//! iceoryx2 queues hold a backlog. Drained one whole queue after the other,
//! the IMU's backlog runs the released time past the LDV readings of the same
//! interval, which then arrive behind the merger's horizon and are dropped
//! (513 LDV updates, 0.35 %, after one 300 ms stall at 50x). Here the two
//! heads are compared by their reception stamps `t_ns` (both drivers stamp
//! with the same CLOCK_MONOTONIC when they read a sample) and the older goes
//! first, so the engine sees the backlog as it would have without the stall.
use crate::engine::{Fusion, Out};
use ldvnav_types::{ImuSample, LdvSample};

/// What one drain passed to the engine.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Drained {
    /// IMU samples.
    pub imu: u64,
    /// LDV readings.
    pub ldv: u64,
}

/// Feed everything `next_imu` and `next_ldv` hold to `engine` in reception
/// order and hand each output to `publish`. `now_ns` is the reception time
/// the engine records (the drain's, not the samples': it judges the links by
/// when fusiond heard from them). Stops at the first error of a source or of
/// `publish` (the daemon then exits).
pub fn drain_in_time_order<E>(
    engine: &mut Fusion,
    mut next_imu: impl FnMut() -> Result<Option<ImuSample>, E>,
    mut next_ldv: impl FnMut() -> Result<Option<LdvSample>, E>,
    now_ns: u64,
    mut publish: impl FnMut(Out) -> Result<(), E>,
) -> Result<Drained, E> {
    let mut n = Drained::default();
    let (mut imu, mut ldv) = (next_imu()?, next_ldv()?);
    loop {
        let imu_first = match (&imu, &ldv) {
            (None, None) => return Ok(n),
            (Some(i), Some(l)) => i.t_ns <= l.t_ns,
            (Some(_), None) => true,
            (None, Some(_)) => false,
        };
        if imu_first {
            if let Some(s) = imu.take() {
                engine.push_imu(&s, now_ns);
                n.imu += 1;
            }
            imu = next_imu()?;
        } else {
            if let Some(s) = ldv.take() {
                engine.push_ldv(&s, now_ns);
                n.ldv += 1;
            }
            ldv = next_ldv()?;
        }
        while let Some(o) = engine.pop_output() {
            publish(o)?;
        }
    }
}
