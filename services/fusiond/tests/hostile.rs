//! Hostile timestamps and values at the engine (docs/services.md, "Hostile
//! timestamps"): forward glitches, steps back, duplicates, a stopped clock,
//! gaps of 10 ms to 10 s, a clock reset, LDV readings out of order against
//! the IMU, NaN/infinite/saturated values, LDV dropouts and outlier bursts.
//! Each is detected, counted and handled by its documented rule; after
//! *every* step of every test the filter covariance is symmetric and
//! positive semi-definite.
use fusiond::config::FusionConfig;
use fusiond::engine::Fusion;
use ldvnav_types::{alarms, ldv_flags, ImuSample, LdvSample};
use nav_core::Phase;
use nav_sim::{drives, simulate, Recording, SimConfig};
use std::sync::OnceLock;

mod common;

const T0_US: u64 = 1_000_000;
/// 10 s into the drive after the 30 s stand: navigating, LDV-aided.
const K_NAV: usize = 200 * 40;

fn rec() -> &'static Recording {
    static R: OnceLock<Recording> = OnceLock::new();
    R.get_or_init(|| simulate(&drives::short_drive(30.0, 30.0), &SimConfig::paper(4)))
}

struct Run {
    f: Fusion,
    next_ldv: usize,
    steps: u64,
}

impl Run {
    /// An engine navigating at K_NAV.
    fn navigating() -> Self {
        let cfg = FusionConfig::at_site(28.2, 112.9, 50.0, 25.0);
        let mut r = Run {
            f: Fusion::new(&cfg, None).unwrap(),
            next_ldv: 0,
            steps: 0,
        };
        for k in 0..K_NAV {
            r.epoch(k, |_| {});
        }
        assert_eq!(r.f.phase(), Some(Phase::Navigating));
        r
    }

    /// P symmetric and PSD, now.
    fn check_p(&mut self) {
        self.steps += 1;
        let Some(p) = self.f.covariance() else {
            return;
        };
        let scale = p.amax();
        assert!(scale.is_finite(), "step {}: P not finite", self.steps);
        let asym = (p - p.transpose()).amax();
        assert!(
            asym <= 1e-12 * scale,
            "step {}: asymmetry {asym:e}",
            self.steps
        );
        let min = p.symmetric_eigenvalues().min();
        assert!(
            min >= -1e-9 * scale,
            "step {}: eigenvalue {min:e}",
            self.steps
        );
    }

    fn push_imu(&mut self, s: &ImuSample, now_ns: u64) {
        self.f.push_imu(s, now_ns);
        self.check_p();
        while self.f.pop_output().is_some() {}
    }

    fn push_ldv(&mut self, s: &LdvSample, now_ns: u64) {
        self.f.push_ldv(s, now_ns);
        self.check_p();
        while self.f.pop_output().is_some() {}
    }

    /// IMU epoch k (changed by `edit`), then the LDV readings up to its time.
    fn epoch(&mut self, k: usize, edit: impl Fn(&mut ImuSample)) {
        let mut s = common::imu_msg(rec(), k, T0_US);
        let now = s.device_t_us * 1000;
        edit(&mut s);
        self.push_imu(&s, now);
        self.ldv_until(k, now, |_| {});
        self.f.tick(now);
        self.check_p();
    }

    fn ldv_until(&mut self, k: usize, now: u64, edit: impl Fn(&mut LdvSample)) {
        let r = rec();
        while self.next_ldv < r.ldv.len() && r.ldv[self.next_ldv].t_s <= r.imu[k].t_s {
            let mut l = common::ldv_msg(r, self.next_ldv, T0_US);
            edit(&mut l);
            self.push_ldv(&l, now);
            self.next_ldv += 1;
        }
    }
}

#[test]
fn a_forward_glitch_is_dropped_and_navigation_goes_on() {
    let mut r = Run::navigating();
    let resets = r.f.counters.resets;
    r.epoch(K_NAV, |s| s.device_t_us += 3_600_000_000);
    for k in K_NAV + 1..K_NAV + 400 {
        r.epoch(k, |_| {});
    }
    assert_eq!(r.f.guard_counters().0.glitches, 1);
    assert_eq!(
        r.f.counters.resets, resets,
        "the glitch restarted the navigation"
    );
    assert_eq!(
        r.f.counters.bridged, 1,
        "the dropped sample's gap is bridged"
    );
    assert_eq!(r.f.phase(), Some(Phase::Navigating));
    assert_eq!(r.f.merge_counters().imu_late, 0);
}

#[test]
fn steps_back_and_duplicates_are_dropped() {
    let mut r = Run::navigating();
    let s = common::imu_msg(rec(), K_NAV - 1, T0_US);
    // The same epoch again (a duplicate) and one a second old (late).
    r.push_imu(&s, s.t_ns);
    let mut old = s;
    old.device_t_us -= 1_000_000;
    r.push_imu(&old, s.t_ns);
    for k in K_NAV..K_NAV + 200 {
        r.epoch(k, |_| {});
    }
    let m = r.f.merge_counters();
    assert_eq!((m.duplicates, m.imu_late), (1, 1));
    assert_eq!(r.f.counters.bridged, 0);
    assert_eq!(r.f.phase(), Some(Phase::Navigating));
}

#[test]
fn a_stopped_clock_raises_imu_lost_then_the_navigation_restarts() {
    let mut r = Run::navigating();
    let frozen = common::imu_msg(rec(), K_NAV, T0_US).device_t_us;
    for k in K_NAV..K_NAV + 200 {
        r.epoch(k, |s| s.device_t_us = frozen);
    }
    // Samples keep arriving but none is usable: the stream counts as lost.
    assert!(r.f.alarms() & alarms::IMU_LOST != 0);
    assert_eq!(r.f.merge_counters().duplicates, 199);
    let resets = r.f.counters.resets;
    for k in K_NAV + 200..K_NAV + 400 {
        r.epoch(k, |_| {});
    }
    // The clock runs again 1 s later: too long to bridge, restart (keeping the calibration).
    assert_eq!(r.f.counters.resets, resets + 1);
    assert_eq!(r.f.alarms() & alarms::IMU_LOST, 0);
}

#[test]
fn gaps_from_10_ms_to_10_s() {
    let mut r = Run::navigating();
    let mut k = K_NAV;
    // 10, 20 and 40 ms: bridged at constant rate.
    for gap in [2, 4, 8] {
        k += gap; // epochs k-gap+1 .. k-1 never arrive
        r.epoch(k, |_| {});
        for _ in 0..100 {
            k += 1;
            r.epoch(k, |_| {});
        }
    }
    assert_eq!(r.f.counters.bridged, 3);
    assert_eq!(r.f.phase(), Some(Phase::Navigating));
    // 100 ms, then (from the next stop) 10 s: navigation restarts each time.
    let resets = r.f.counters.resets;
    for gap in [20, 2000] {
        k += gap;
        for _ in 0..100 {
            r.epoch(k, |_| {});
            k += 1;
        }
    }
    assert_eq!(r.f.counters.resets, resets + 2);
    assert_eq!(
        r.f.guard_counters().0.glitches,
        0,
        "a real gap taken for a glitch"
    );
    assert_eq!(r.f.merge_counters().imu_late, 0);
}

#[test]
fn a_clock_reset_restarts_on_the_new_time_base() {
    let mut r = Run::navigating();
    let back = common::imu_msg(rec(), K_NAV, T0_US).device_t_us - 5_000;
    for k in K_NAV..K_NAV + 400 {
        r.epoch(k, |s| s.device_t_us -= back);
    }
    let (g, _) = r.f.guard_counters();
    assert_eq!(g.clock_resets, 1);
    // Only the samples before the reset was recognised were dropped.
    assert!(r.f.merge_counters().imu_late < 20);
    assert!(r.f.counters.resets >= 1);
    assert_eq!(r.f.alarms() & alarms::IMU_LOST, 0);
}

#[test]
fn ldv_readings_out_of_order_against_the_imu_are_used() {
    let mut r = Run::navigating();
    let updates = r.f.filter_counters().updates;
    // Each LDV reading arrives 30 ms after the IMU epoch that covers it
    // (within the 50 ms ordering window).
    let rr = rec();
    for k in K_NAV..K_NAV + 2000 {
        let s = common::imu_msg(rr, k, T0_US);
        r.push_imu(&s, s.device_t_us * 1000);
        if k >= 6 {
            r.ldv_until(k - 6, s.device_t_us * 1000, |_| {});
        }
        r.f.tick(s.device_t_us * 1000);
        r.check_p();
    }
    let m = r.f.merge_counters();
    assert_eq!(m.ldv_late, 0);
    assert!(r.f.filter_counters().updates >= updates + 900);
}

#[test]
fn nan_infinite_and_saturated_values_never_reach_the_filter() {
    let mut r = Run::navigating();
    let invalid = r.f.counters.invalid;
    let edits: [fn(&mut ImuSample); 4] = [
        |s| s.d_theta_rad[1] = f64::NAN,
        |s| s.d_v_mps[0] = f64::INFINITY,
        // Saturated CAN fields: i32::MAX LSBs (1e-10 rad, 1e-8 m/s).
        |s| s.d_theta_rad = [0.2147483647; 3],
        |s| s.dt_s = f64::NEG_INFINITY,
    ];
    let mut k = K_NAV;
    for e in edits {
        r.epoch(k, e);
        k += 1;
        r.epoch(k, |_| {});
        k += 1;
    }
    let rr = rec();
    for speed in [f64::NAN, f64::INFINITY, 1e308] {
        let mut l = common::ldv_msg(rr, r.next_ldv, T0_US);
        l.speed_mps = speed;
        r.push_ldv(&l, l.t_ns);
    }
    assert_eq!(r.f.counters.invalid - invalid, 7);
    assert_eq!(r.f.phase(), Some(Phase::Navigating));
    let st = r.f.state().unwrap();
    assert!(st.cal.as_array().iter().all(|x| x.is_finite()));
}

#[test]
fn ldv_dropouts_and_outlier_bursts_do_not_move_the_calibration() {
    let mut r = Run::navigating();
    // Let the calibration settle for 60 s of driving first.
    let mut k = K_NAV;
    while k < K_NAV + 200 * 60 {
        r.epoch(k, |_| {});
        k += 1;
    }
    let before = r.f.state().unwrap();
    let (invalid, rejected) = (r.f.counters.invalid, r.f.filter_counters().rejected);
    // 3 s of dropout (low Doppler signal at speed: refused), then 0.5 s of
    // readings 30 % high (the beam on a moving surface): gated. Then 0.2 s
    // of good readings, so that the outliers still held for their update
    // (ten readings per update, (L.15b)) are fused too.
    let rr = rec();
    for (n, edit) in [
        (
            600,
            (|l: &mut LdvSample| l.flags |= ldv_flags::LOW_SIGNAL) as fn(&mut LdvSample),
        ),
        (100, |l: &mut LdvSample| l.speed_mps *= 1.3),
        (40, |_: &mut LdvSample| {}),
    ] {
        for _ in 0..n {
            let s = common::imu_msg(rr, k, T0_US);
            let now = s.device_t_us * 1000;
            r.push_imu(&s, now);
            r.ldv_until(k, now, edit);
            r.f.tick(now);
            r.check_p();
            k += 1;
        }
    }
    let after = r.f.state().unwrap();
    let dropped = r.f.counters.invalid - invalid;
    let gated = r.f.filter_counters().rejected - rejected;
    println!("dropout readings refused {dropped}, outliers gated {gated}");
    assert!(dropped >= 290, "{dropped}");
    assert!(gated >= 45, "{gated} of 50 outliers gated");
    let (b, a) = (before.cal.as_array(), after.cal.as_array());
    for i in 0..8 {
        let moved = (a[i] - b[i]).abs() / before.cal_sigma[i];
        assert!(moved <= 1.0, "parameter {i} moved {moved:.2} sigma");
    }
}
