//! A stalled fusiond loses no LDV update: after the stall both queues hold a
//! backlog, drained in the order the drivers read the samples
//! (`fusiond::drain`). Replayed at the demo's 50x, where one queue drained
//! whole after the other lost readings behind the merger's horizon.
use fusiond::config::FusionConfig;
use fusiond::drain::drain_in_time_order;
use fusiond::engine::Fusion;
use ldvnav_types::{ImuSample, LdvSample};
use nav_sim::{drives, simulate, SimConfig};
use std::collections::VecDeque;
use std::convert::Infallible;

mod common;

const T0_US: u64 = 5_000_000;

#[derive(Clone, Copy, PartialEq)]
enum Drain {
    /// Both queues by reception time (what fusiond does).
    InTimeOrder,
    /// The whole IMU queue, then the whole LDV queue (what it did).
    ImuThenLdv,
}

/// What the engine made of the drive.
#[derive(Debug, PartialEq)]
struct Outcome {
    updates: u64,
    ldv_late: u64,
    overflow: u64,
}

/// Replay at `speed` (reception stamps compressed like a driver's replay);
/// the daemon wakes for every sample except during `stall` = (start, length)
/// in wall seconds, after which it drains the backlog at once.
fn replay(
    imu: &[ImuSample],
    ldv: &[LdvSample],
    speed: f64,
    stall: Option<(f64, f64)>,
    how: Drain,
) -> Outcome {
    let wall = |t_ns: u64| T0_US * 1000 + ((t_ns - T0_US * 1000) as f64 / speed) as u64;
    let mut ev: Vec<(u64, Option<ImuSample>, Option<LdvSample>)> = imu
        .iter()
        .map(|s| {
            (
                wall(s.t_ns),
                Some(ImuSample {
                    t_ns: wall(s.t_ns),
                    ..*s
                }),
                None,
            )
        })
        .chain(ldv.iter().map(|s| {
            (
                wall(s.t_ns) + 200_000,
                None,
                Some(LdvSample {
                    t_ns: wall(s.t_ns) + 200_000,
                    ..*s
                }),
            )
        }))
        .collect();
    ev.sort_by_key(|e| e.0);
    let cfg = FusionConfig::at_site(28.2, 112.9, 50.0, 55.0);
    let mut f = Fusion::new(&cfg, None).unwrap();
    let (mut qi, mut ql) = (VecDeque::new(), VecDeque::new());
    let stall_ns = stall.map(|(a, d)| {
        let a = T0_US * 1000 + (a * 1e9) as u64;
        (a, a + (d * 1e9) as u64)
    });
    for (t, i, l) in ev {
        qi.extend(i);
        ql.extend(l);
        if stall_ns.is_some_and(|(a, b)| t >= a && t < b) {
            continue;
        }
        match how {
            Drain::InTimeOrder => {
                drain_in_time_order::<Infallible>(
                    &mut f,
                    || Ok(qi.pop_front()),
                    || Ok(ql.pop_front()),
                    t,
                    |_| Ok(()),
                )
                .unwrap();
            }
            Drain::ImuThenLdv => {
                while let Some(s) = qi.pop_front() {
                    f.push_imu(&s, t);
                    while f.pop_output().is_some() {}
                }
                while let Some(s) = ql.pop_front() {
                    f.push_ldv(&s, t);
                    while f.pop_output().is_some() {}
                }
            }
        }
        f.tick(t);
        while f.pop_output().is_some() {}
    }
    let m = f.merge_counters();
    Outcome {
        updates: f.filter_counters().updates,
        ldv_late: m.ldv_late,
        overflow: m.overflow,
    }
}

#[test]
fn no_update_is_lost_after_a_300_ms_or_a_1_s_stall() {
    let rec = simulate(&drives::short_drive(60.0, 30.0), &SimConfig::paper(4));
    let (imu, ldv) = common::samples(&rec, T0_US);
    let speed = 50.0;
    let base = replay(&imu, &ldv, speed, None, Drain::InTimeOrder);
    assert!(base.updates > 10_000, "{base:?}");
    assert_eq!((base.ldv_late, base.overflow), (0, 0), "{base:?}");
    // While moving: 2.4 s of wall time is 120 s into the drive.
    for stall_s in [0.3, 1.0] {
        let ordered = replay(&imu, &ldv, speed, Some((2.4, stall_s)), Drain::InTimeOrder);
        let whole = replay(&imu, &ldv, speed, Some((2.4, stall_s)), Drain::ImuThenLdv);
        println!("stall {stall_s} s at {speed}x: no stall {base:?}; in time order {ordered:?}; IMU queue then LDV queue {whole:?}");
        assert_eq!(ordered, base, "stall of {stall_s} s");
        // The test can tell: the old drain loses readings here.
        assert!(
            whole.updates < base.updates && whole.ldv_late > 0,
            "{whole:?}"
        );
    }
}
