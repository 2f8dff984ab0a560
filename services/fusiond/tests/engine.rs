//! The engine on a simulated drive: it waits for the vehicle to stand, aligns,
//! calibrates (estimates inside 3 sigma of the simulator's truth), publishes
//! one velocity message per used reading, and gives byte-identical output
//! whether the LDV arrives promptly or 12 ms late with jittered IMU arrivals.
// Parameters are compared across parallel arrays (estimate, sigma, truth) by index.
#![allow(clippy::needless_range_loop)]
use fusiond::config::FusionConfig;
use fusiond::engine::{Fusion, Out};
use ldvnav_types::{ImuSample, LdvSample};
use nav_sim::{drives, simulate, SimConfig};

mod common;

const T0_US: u64 = 5_000_000;

fn config(static_s: f64) -> FusionConfig {
    FusionConfig::at_site(28.2, 112.9, 50.0, static_s)
}

/// Feed with arrival time = sample time + latency (IMU jitter by index).
fn run(cfg: &FusionConfig, imu: &[ImuSample], ldv: &[LdvSample], ldv_lat_us: u64) -> Vec<Out> {
    run_engine(cfg, imu, ldv, ldv_lat_us).1
}

/// [`run`], keeping the engine.
fn run_engine(
    cfg: &FusionConfig,
    imu: &[ImuSample],
    ldv: &[LdvSample],
    ldv_lat_us: u64,
) -> (Fusion, Vec<Out>) {
    let mut ev: Vec<(u64, bool, usize)> = imu
        .iter()
        .enumerate()
        .map(|(k, s)| (s.device_t_us + 300 + (k as u64 * 7919) % 1500, true, k))
        .chain(
            ldv.iter()
                .enumerate()
                .map(|(k, s)| (s.device_t_us + ldv_lat_us, false, k)),
        )
        .collect();
    ev.sort();
    let mut f = Fusion::new(cfg, None).unwrap();
    let mut out = Vec::new();
    for (arr, is_imu, k) in ev {
        if is_imu {
            f.push_imu(&imu[k], arr * 1000);
        } else {
            f.push_ldv(&ldv[k], arr * 1000);
        }
        while let Some(o) = f.pop_output() {
            out.push(o);
        }
    }
    assert_eq!(f.merge_counters().ldv_late, 0, "{:?}", f.merge_counters());
    assert_eq!(f.counters.align_restarts, 0);
    (f, out)
}

#[test]
fn engine_calibrates_and_is_independent_of_arrival_order() {
    let rec = simulate(&drives::short_drive(60.0, 30.0), &SimConfig::paper(2));
    let (imu, ldv) = common::samples(&rec, T0_US);
    let cfg = config(55.0);
    let prompt = run(&cfg, &imu, &ldv, 200);
    let late = run(&cfg, &imu, &ldv, 12_000);
    // Compared as text: shortest round-trip floats, and NaN (no sigma yet) equals NaN.
    let txt = |o: &Out| format!("{o:?}");
    if let Some(i) = (0..prompt.len().min(late.len())).find(|&i| txt(&prompt[i]) != txt(&late[i])) {
        panic!("outputs differ at {i}: {:?}\nvs {:?}", prompt[i], late[i]);
    }
    assert_eq!(prompt.len(), late.len());

    let navs = prompt.iter().filter(|o| matches!(o, Out::Nav(_))).count();
    let vels: Vec<_> = prompt
        .iter()
        .filter_map(|o| {
            if let Out::Velocity(v) = o {
                Some(*v)
            } else {
                None
            }
        })
        .collect();
    let cal = prompt
        .iter()
        .rev()
        .find_map(|o| {
            if let Out::Calibration(c) = o {
                Some(*c)
            } else {
                None
            }
        })
        .expect("calibration published");
    // Navigation starts after the 0.5 s stationarity window: every later epoch is published.
    assert!(
        navs as f64 >= imu.len() as f64 - 0.6 * 200.0,
        "{navs} of {}",
        imu.len()
    );
    // One velocity message per LDV reading after the alignment.
    let after = ldv
        .iter()
        .filter(|l| l.device_t_us - T0_US > 56_000_000)
        .count();
    assert!(
        vels.len() >= after && vels.len() <= after + 200,
        "{} vs {after}",
        vels.len()
    );
    let truth = rec.config.true_calibration();
    for i in 0..8 {
        let e = (cal.values[i] - truth[i]) / cal.sigma[i];
        println!(
            "param {i}: {:+.6} true {:+.6} sigma {:.2e} ({e:+.2} sigma)",
            cal.values[i], truth[i], cal.sigma[i]
        );
        assert!(e.abs() < 3.0, "parameter {i} off by {e:.2} sigma");
    }
    println!(
        "{navs} nav, {} velocity, updates {}",
        vels.len(),
        cal.updates
    );
}

/// Issue 15 item 2: fusiond takes time as the offline tool does. The LDV's
/// clock 150 ms behind the IMU's (beyond the 50 ms reorder window that used
/// to drop such readings as late): the merger hands them to the navigator,
/// which estimates the delay (-150 ms: the reading's window centre is 150
/// ms later on the IMU clock than its stamp says) and uses them.
#[test]
fn an_ldv_clock_behind_the_imu_is_estimated_not_dropped() {
    let rec = simulate(&drives::short_drive(60.0, 30.0), &SimConfig::paper(2));
    let (imu, mut ldv) = common::samples(&rec, T0_US);
    for l in &mut ldv {
        l.device_t_us -= 150_000;
        l.t_ns -= 150_000_000;
    }
    let mut cfg = FusionConfig::at_site(28.2, 112.9, 50.0, 55.0);
    cfg.ldv.delay_sigma_ms = 200.0;
    // Arrival 2 ms after the true time: 152 ms after the LDV's own stamp.
    let (f, out) = run_engine(&cfg, &imu, &ldv, 152_000);
    let vels = out.iter().filter(|o| matches!(o, Out::Velocity(_))).count();
    let st = f.state().expect("navigating");
    let after = ldv
        .iter()
        .filter(|l| l.device_t_us + 150_000 - T0_US > 56_000_000)
        .count();
    println!(
        "velocity messages {vels} of {after} readings after the alignment; merger late {}; delay {:.2} +- {:.2} ms",
        f.merge_counters().ldv_late,
        st.clock.delay_s * 1e3,
        st.clock_sigma[0] * 1e3
    );
    assert!(vels as f64 >= 0.95 * after as f64, "{vels} of {after}");
    let err = st.clock.delay_s + 0.150;
    assert!(
        err.abs() < 3.0 * st.clock_sigma[0] && err.abs() < 0.002,
        "delay error {err} s"
    );
}
