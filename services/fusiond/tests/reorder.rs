//! The merger releases inputs in the order the navigator needs, whatever
//! the arrival order within the window, and counts what it drops.
use fusiond::reorder::{MergeConfig, Merger, Released, Timed};

#[derive(Debug, Clone, Copy, PartialEq)]
struct S(i64);
impl Timed for S {
    fn t_us(&self) -> i64 {
        self.0
    }
}

fn cfg() -> MergeConfig {
    MergeConfig {
        ldv_late_horizon_us: 0,
        window_ns: 50_000_000,
        ldv_min_interval_us: 5_000,
        imu_capacity: 64,
        ldv_capacity: 32,
    }
}

fn drain(m: &mut Merger<S, S>, now_ns: u64, out: &mut Vec<(char, i64)>) {
    while let Some(r) = m.pop(now_ns) {
        out.push(match r {
            Released::Imu(s) => ('i', s.0),
            Released::Ldv(s) => ('l', s.0),
        });
    }
}

/// Check the navigator's rule on a released sequence: IMU strictly
/// increasing; each LDV after the first IMU epoch at or after it and
/// before the next one.
fn check_order(out: &[(char, i64)]) {
    let mut last_imu: Option<i64> = None;
    let mut prev_imu: Option<i64> = None;
    for &(k, t) in out {
        match k {
            'i' => {
                assert!(last_imu.is_none_or(|l| t > l), "IMU {t} after {last_imu:?}");
                prev_imu = last_imu;
                last_imu = Some(t);
            }
            _ => {
                let l = last_imu.expect("LDV before any IMU");
                assert!(t <= l, "LDV {t} released before its epoch (last {l})");
                assert!(
                    prev_imu.is_none_or(|p| t > p),
                    "LDV {t} too late (prev {prev_imu:?})"
                );
            }
        }
    }
}

#[test]
fn ldv_arriving_late_within_the_window_is_still_used_in_order() {
    let mut m = Merger::new(cfg());
    let mut out = Vec::new();
    // IMU every 5 ms arrives promptly; LDV (every 10 ms, 2.3 ms off the IMU
    // grid) arrives 12 ms late.
    let mut ldv_due: Vec<(i64, i64)> = (0..100)
        .map(|k| (k * 10_000 + 2_300, k * 10_000 + 14_300))
        .collect();
    for k in 0..200 {
        let t = k * 5_000;
        while let Some(&(tl, arr)) = ldv_due.first() {
            if arr > t {
                break;
            }
            m.push_ldv(S(tl));
            ldv_due.remove(0);
            drain(&mut m, arr as u64 * 1000, &mut out);
        }
        m.push_imu(S(t), t as u64 * 1000);
        drain(&mut m, t as u64 * 1000, &mut out);
    }
    check_order(&out);
    let used = out.iter().filter(|x| x.0 == 'l').count();
    assert!(used >= 98, "only {used} LDV readings released");
    assert_eq!(m.counters.ldv_late, 0);
}

#[test]
fn late_and_duplicate_samples_are_counted_and_dropped() {
    let mut m = Merger::new(cfg());
    let mut out = Vec::new();
    m.set_ldv_down(true);
    for t in [0, 5_000, 10_000] {
        m.push_imu(S(t), 0);
    }
    drain(&mut m, 0, &mut out);
    m.push_imu(S(5_000), 0); // older than released: late
    m.push_imu(S(10_000), 0); // same as released: duplicate
    m.push_ldv(S(1_000)); // before the previous epoch (5000): late
    m.push_imu(S(15_000), 0);
    m.push_imu(S(15_000), 0); // held or released: a duplicate either way
    drain(&mut m, 0, &mut out);
    check_order(&out);
    assert_eq!(out.iter().filter(|x| x.0 == 'i').count(), 4);
    assert_eq!(m.counters.imu_late, 1);
    assert_eq!(m.counters.duplicates, 2);
    assert_eq!(m.counters.ldv_late, 1);
}

#[test]
fn imu_waits_at_most_the_window_when_the_ldv_stalls() {
    let mut m = Merger::new(cfg());
    let mut out = Vec::new();
    m.push_ldv(S(0));
    for k in 0..30 {
        let now = k as u64 * 5_000_000;
        m.push_imu(S(k * 5_000), now);
        drain(&mut m, now, &mut out);
    }
    // The last arrived at 145 ms: everything that arrived by 95 ms has waited 50 ms.
    let released: Vec<i64> = out.iter().filter(|x| x.0 == 'i').map(|x| x.1).collect();
    assert_eq!(released.last(), Some(&95_000));
    check_order(&out);
}

proptest::proptest! {
    /// Any arrival order within a bounded jitter yields a valid processing order.
    #[test]
    fn shuffled_arrivals_give_a_valid_order(jit in proptest::collection::vec(0i64..20_000, 300)) {
        let mut events: Vec<(i64, char, i64)> = Vec::new();
        for k in 0..200 {
            let t = k * 5_000;
            events.push((t + jit[k as usize] / 4, 'i', t));
        }
        for k in 0..100 {
            let t = k * 10_000 + 2_300;
            events.push((t + jit[200 + k as usize], 'l', t));
        }
        events.sort();
        let mut m = Merger::new(cfg());
        let mut out = Vec::new();
        for (arr, k, t) in events {
            let now = arr as u64 * 1000;
            if k == 'i' { m.push_imu(S(t), now) } else { m.push_ldv(S(t)) }
            drain(&mut m, now, &mut out);
        }
        check_order(&out);
        let c = m.counters;
        let ldv_used = out.iter().filter(|x| x.0 == 'l').count() as u64;
        let (hi, hl) = m.held();
        proptest::prop_assert_eq!(ldv_used + c.ldv_late + hl as u64, 100);
        let imu_used = out.iter().filter(|x| x.0 == 'i').count() as u64;
        proptest::prop_assert_eq!(imu_used + c.imu_late + hi as u64, 200);
    }
}
