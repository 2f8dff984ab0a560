//! Degraded modes and bad input at the engine: an LDV outage gives
//! inertial-only navigation with a flag and an alarm, an IMU outage gives
//! no output and an alarm, short IMU gaps are bridged and flagged, a long
//! one restarts the navigation (keeping the calibration), and NaN or
//! implausible samples are counted and never reach the filter.
use fusiond::config::FusionConfig;
use fusiond::engine::{Fusion, Out};
use ldvnav_types::{alarms, nav_flags, ImuSample, LdvSample};
use nav_sim::{drives, simulate, Recording, SimConfig};

mod common;

fn imu_msg(rec: &Recording, k: usize) -> ImuSample {
    common::imu_msg(rec, k, 1_000_000)
}

fn ldv_msg(rec: &Recording, k: usize) -> LdvSample {
    common::ldv_msg(rec, k, 1_000_000)
}

/// Feed IMU k in `imu` and the LDV readings up to its time, arrival = sample time.
struct Feed<'a> {
    rec: &'a Recording,
    f: Fusion,
    next_ldv: usize,
    out: Vec<Out>,
}

impl Feed<'_> {
    fn imu(&mut self, k: usize, with_ldv: bool, corrupt: Option<fn(&mut ImuSample)>) {
        let mut s = imu_msg(self.rec, k);
        if let Some(c) = corrupt {
            c(&mut s);
        }
        let now = s.device_t_us * 1000;
        self.f.push_imu(&s, now);
        while self.next_ldv < self.rec.ldv.len()
            && self.rec.ldv[self.next_ldv].t_s <= self.rec.imu[k].t_s
        {
            if with_ldv {
                self.f.push_ldv(&ldv_msg(self.rec, self.next_ldv), now);
            }
            self.next_ldv += 1;
        }
        self.f.tick(now);
        while let Some(o) = self.f.pop_output() {
            self.out.push(o);
        }
    }
}

fn navs(out: &[Out]) -> Vec<ldvnav_types::NavStateMsg> {
    out.iter()
        .filter_map(|o| if let Out::Nav(n) = o { Some(*n) } else { None })
        .collect()
}

#[test]
fn outages_gaps_and_bad_samples() {
    let rec = simulate(&drives::short_drive(30.0, 30.0), &SimConfig::paper(4));
    let cfg = FusionConfig::at_site(28.2, 112.9, 50.0, 25.0);
    let mut feed = Feed {
        rec: &rec,
        f: Fusion::new(&cfg, None).unwrap(),
        next_ldv: 0,
        out: Vec::new(),
    };
    let k_nav = 200 * 40; // 10 s into the drive after the 30 s stand
    for k in 0..k_nav {
        feed.imu(k, true, None);
    }
    let st = feed.f.state().expect("navigating");
    assert_eq!(st.phase, nav_core::Phase::Navigating);
    let n = navs(&feed.out);
    assert!(n.last().unwrap().flags & nav_flags::LDV_AIDED != 0);
    assert_eq!(feed.f.alarms(), 0);

    // NaN, saturated and flagged-invalid IMU samples: counted, not used
    // (each leaves a one-sample gap, bridged).
    let before = feed.f.counters.invalid;
    feed.imu(k_nav, true, Some(|s| s.d_theta_rad[0] = f64::NAN));
    feed.imu(k_nav + 1, true, Some(|s| s.d_v_mps[2] = 5.0)); // 1000 m/s^2
    feed.imu(k_nav + 2, true, Some(|s| s.flags = 0));
    assert_eq!(feed.f.counters.invalid - before, 3);
    feed.out.clear();
    feed.imu(k_nav + 3, true, None);
    let n = navs(&feed.out);
    assert!(
        n.last().unwrap().flags & nav_flags::AFTER_IMU_GAP != 0,
        "gap not flagged"
    );
    assert_eq!(feed.f.counters.bridged, 1);
    let p = feed.f.state().unwrap();
    let cov_ok = p.cal_sigma.iter().all(|s| s.is_finite());
    assert!(cov_ok && p.nav.pos.lat_rad.is_finite());

    // LDV outage of 2 s (the beam lost the road): inertial only, flagged.
    feed.out.clear();
    for k in k_nav + 4..k_nav + 404 {
        feed.imu(k, false, None);
    }
    assert!(feed.f.alarms() & alarms::LDV_LOST != 0);
    let n = navs(&feed.out);
    assert!(
        n.len() >= 390,
        "navigation stopped during the LDV outage: {}",
        n.len()
    );
    assert!(n.last().unwrap().flags & nav_flags::INERTIAL_ONLY != 0);
    // No velocity from the outage: only readings from before it that the
    // navigator still held (their window needs 20 ms of IMU after them).
    let outage_us = n[0].t_nav_us;
    assert!(feed.out.iter().all(|o| match o {
        Out::Velocity(v) => v.t_nav_us <= outage_us,
        _ => true,
    }));
    // Back: aided again.
    feed.out.clear();
    for k in k_nav + 404..k_nav + 600 {
        feed.imu(k, true, None);
    }
    assert_eq!(feed.f.alarms() & alarms::LDV_LOST, 0);
    assert!(navs(&feed.out).last().unwrap().flags & nav_flags::LDV_AIDED != 0);

    // IMU outage: alarm, no output.
    feed.out.clear();
    let t_last = imu_msg(&rec, k_nav + 599).device_t_us * 1000;
    feed.f.tick(t_last + 300_000_000);
    assert!(feed.f.alarms() & alarms::IMU_LOST != 0);
    assert!(feed.f.pop_output().is_none());

    // The IMU returns 1 s later: too long to bridge, navigation restarts
    // (waits for the next stop) and keeps the calibration learnt so far.
    let resets = feed.f.counters.resets;
    let before = feed.f.filter_counters();
    assert!(before.updates > 0);
    for k in k_nav + 800..k_nav + 900 {
        feed.imu(k, true, None);
    }
    assert_eq!(feed.f.counters.resets, resets + 1);
    // The counters published in the status stay monotonic over the restart.
    let after = feed.f.filter_counters();
    assert!(after.updates >= before.updates && after.late >= before.late);
    assert!(
        feed.f.state().is_none(),
        "navigating after a 1 s IMU gap while driving"
    );
    assert_eq!(feed.f.alarms() & alarms::IMU_LOST, 0);
}
