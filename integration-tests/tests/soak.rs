//! Soak: a long simulated drive replayed through every process at 20x real
//! time. Zero messages lost on any service (by sequence number, and against
//! the simulated counts); every process's memory stable (RSS sampled each
//! second: no growth after warm-up); the calibration fusiond published equal
//! to an offline run of the navigator on the same CSV files.
//!
//! CI runs a 5-minute drive (15 s of replay). The long variant, one hour of
//! driving (3 minutes of replay): `LDVNAV_SOAK_DRIVE_S=3600 cargo test
//! --profile ci -p integration-tests --test soak -- --nocapture`.
// Parameters are compared across parallel arrays (estimate, sigma, truth) by index.
#![allow(clippy::needless_range_loop)]
mod common;
use ldvnav::report::read_logs;
use ldvnav_log::Record;
use nav_core::navigator::{LdvSample, Navigator};
use nav_sim::profile::{Profile, ProfileBuilder};
use std::time::{Duration, Instant};

const SPEED: f64 = 20.0;
const PROCS: [&str; 5] = [
    "loggerd",
    "fusiond",
    "deadreckond",
    "imu-can-driver",
    "ldv-serial-driver",
];

/// A 60 s stand, then laps of manoeuvres with short stops until `drive_s`.
fn soak_profile(drive_s: f64) -> Profile {
    let mut b = ProfileBuilder::new(10f64.to_radians()).stand(60.0);
    let mut t = 60.0;
    while t < drive_s - 100.0 {
        b = b
            .accelerate(10.0, 12.0)
            .turn(12.0, 90.0)
            .cruise(20.0)
            .turn(12.0, -90.0)
            .hill(15.0, 2.0)
            .turn(15.0, 180.0)
            .accelerate(10.0, -12.0)
            .stand(6.0);
        t += 100.0;
    }
    b.stand(drive_s - t).build()
}

#[test]
fn long_drive_at_20x_loses_nothing_and_holds_memory_steady() {
    let drive_s: f64 = std::env::var("LDVNAV_SOAK_DRIVE_S")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300.0);
    let dir = tempfile::tempdir().unwrap();
    let mut sys = common::system(dir.path(), "s");
    let d = common::prepare(dir.path(), &soak_profile(drive_s), 5, 55.0);
    println!(
        "soak: {drive_s} s drive ({} IMU, {} LDV samples) at {SPEED}x",
        d.rec.imu.len(),
        d.rec.ldv.len()
    );
    let r = common::start(&mut sys, &d, SPEED);
    // RSS of every process once per second until the drive has played.
    let mut rss: Vec<[u64; 5]> = Vec::new();
    let t0 = Instant::now();
    while r.drive_time_s() < drive_s {
        let mut row = [0; 5];
        for (i, p) in PROCS.iter().enumerate() {
            row[i] = sys.rss_kb(p).unwrap_or(0);
        }
        rss.push(row);
        std::thread::sleep(Duration::from_secs(1));
    }
    println!("replay took {:.1} s", t0.elapsed().as_secs_f64());
    common::finish(&mut sys, Duration::from_secs(60));

    // Memory: after the first quarter (warm-up: queues, pages of the shared
    // memory touched), no process grows by more than 1 MB.
    let warm = rss.len() / 4;
    for (i, p) in PROCS.iter().enumerate() {
        let col: Vec<u64> = rss.iter().map(|r| r[i]).filter(|&v| v > 0).collect();
        let after_warm = col
            .get(warm.min(col.len().saturating_sub(1)))
            .copied()
            .unwrap_or(0);
        let peak = col.iter().skip(warm).copied().max().unwrap_or(0);
        println!(
            "  {p:<18} RSS at start {:>6} kB, after warm-up {after_warm:>6} kB, peak after {peak:>6} kB, at the end {:>6} kB ({} samples)",
            col.first().copied().unwrap_or(0),
            col.last().copied().unwrap_or(0),
            col.len()
        );
        assert!(col.len() >= 3, "{p}: too few RSS samples");
        assert!(
            peak <= after_warm + 1024,
            "{p}: RSS grew from {after_warm} to {peak} kB after warm-up"
        );
    }

    // Nothing lost.
    let log = read_logs(&d.log_dir).unwrap();
    assert_eq!((log.truncated, log.corrupt), (0, 0));
    let mut n = [0u64; 8];
    let mut lost = 0;
    for rec in &log.records {
        match rec {
            Record::Lost { count, .. } => lost += count,
            rec => n[rec.service().unwrap()] += 1,
        }
    }
    println!("  records per service {n:?}, lost {lost}");
    assert_eq!(lost, 0);
    assert_eq!(n[0], d.rec.imu.len() as u64);
    assert_eq!(n[1], d.rec.ldv.len() as u64);
    let status = log
        .records
        .iter()
        .rev()
        .find_map(|r| match r {
            Record::FusionStatus(s) => Some(*s),
            _ => None,
        })
        .unwrap();
    assert_eq!((status.imu_lost, status.ldv_lost), (0, 0));

    // The calibration against an offline run over the same CSV files.
    let cal = log
        .records
        .iter()
        .rev()
        .find_map(|r| match r {
            Record::Calibration(c) => Some(*c),
            _ => None,
        })
        .unwrap();
    let cfg =
        fusiond::config::FusionConfig::from_toml(&std::fs::read_to_string(&d.config).unwrap())
            .unwrap();
    let mut nav = Navigator::new(cfg.navigator().unwrap()).unwrap();
    let imu = nav_io::read_imu_csv(&dir.path().join("imu.csv")).unwrap();
    let ldv = nav_io::read_ldv_csv(&dir.path().join("ldv.csv")).unwrap();
    let mut j = 0;
    for s in &imu {
        nav.push_imu(s).unwrap();
        while j < ldv.len() && ldv[j].t_s <= s.t_s {
            let _ = nav.push_ldv(&LdvSample {
                t_s: ldv[j].t_s,
                speed_mps: ldv[j].speed_mps,
            });
            j += 1;
        }
    }
    let off = nav.state();
    let offv = off.cal.as_array();
    let truth = common::truth(&d.rec);
    for i in 0..8 {
        let dd = (cal.values[i] - offv[i]) / off.cal_sigma[i];
        println!(
            "  param {i}: online {:+.6e} offline {:+.6e} ({dd:+.3} sigma apart; truth {:+.6e})",
            cal.values[i], offv[i], truth[i]
        );
        // fusiond aligns from the first stationary second, the offline run
        // from t = 0: the two differ by far less than a tenth of a sigma.
        assert!(
            dd.abs() < 0.1,
            "param {i}: online and offline {dd:.3} sigma apart"
        );
    }
}
