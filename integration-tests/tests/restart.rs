//! Restart: fusiond is stopped mid-drive (SIGTERM: it saves its calibration)
//! and started again. The new process loads the file as its prior (values
//! and covariance), waits for the vehicle to stand still, aligns again and
//! carries on; the loggerd and deadreckond processes keep running throughout
//! and no sensor sample is lost.
// Parameters are compared across parallel arrays (estimate, sigma, truth) by index.
#![allow(clippy::needless_range_loop)]
mod common;
use ldvnav::report::read_logs;
use ldvnav_log::Record;
use ldvnav_types::calibration_flags;
use nav_sim::profile::ProfileBuilder;
use std::time::{Duration, Instant};

#[test]
fn fusiond_restart_resumes_from_the_saved_calibration() {
    let profile = ProfileBuilder::new(30f64.to_radians())
        .stand(40.0)
        .accelerate(10.0, 10.0)
        .turn(10.0, 90.0)
        .turn(10.0, -90.0)
        .turn(10.0, 180.0)
        .accelerate(10.0, -10.0)
        .stand(45.0)
        .accelerate(10.0, 10.0)
        .turn(10.0, -90.0)
        .turn(10.0, 90.0)
        .accelerate(10.0, -10.0)
        .stand(5.0)
        .build();
    let dir = tempfile::tempdir().unwrap();
    let mut sys = common::system(dir.path(), "r");
    let d = common::prepare(dir.path(), &profile, 3, 30.0);
    let speed = 10.0;
    let t0 = Instant::now();
    common::start(&mut sys, &d, speed);
    // Stop fusiond in the middle of the first manoeuvres (drive time ~80 s).
    std::thread::sleep(
        Duration::from_secs_f64(80.0 / speed) - t0.elapsed().min(Duration::from_secs(1)),
    );
    assert!(sys
        .stop("fusiond", Duration::from_secs(20))
        .unwrap()
        .success());
    let first_out = sys.stdout("fusiond");
    let saved = nav_io::store::load(&d.calibration).expect("saved at shutdown");
    println!(
        "first fusiond: {first_out}saved generation {} after {} updates",
        saved.generation, saved.updates
    );
    assert!(
        saved.updates > 1000,
        "too few updates before the stop: {}",
        saved.updates
    );
    sys.spawn(
        "fusiond",
        "fusiond",
        &["--config", &d.config.to_string_lossy()],
        true,
    )
    .unwrap();
    common::finish(&mut sys, Duration::from_secs(120));

    let log = read_logs(&d.log_dir).unwrap();
    let cals: Vec<_> = log
        .records
        .iter()
        .filter_map(|r| {
            if let Record::Calibration(c) = r {
                Some(*c)
            } else {
                None
            }
        })
        .collect();
    let second = cals
        .iter()
        .position(|c| c.flags & calibration_flags::FROM_FILE != 0)
        .expect("the restarted fusiond published a calibration from the file");
    let c = &cals[second];
    println!("first message after the restart: {:?}", c.values);
    assert!(c.saved_generation >= saved.generation);
    for i in 0..8 {
        let s_file = saved.covariance[i][i].sqrt();
        // It started from the file's estimate and covariance plus the
        // between-drives process noise (docs/ldv-filter.md, (L.16)), not
        // the 1 m / 1 deg defaults.
        let q = nav_core::ldv_filter::BETWEEN_DRIVES_SIGMA[i];
        let s_prior = (s_file * s_file + q * q).sqrt();
        assert!(
            c.sigma[i] <= s_prior * 1.0001,
            "param {i}: sigma {} > prior {s_prior} (file {s_file} with (L.16))",
            c.sigma[i]
        );
        assert!(
            (c.values[i] - saved.values[i]).abs() <= 3.0 * s_prior,
            "param {i}: {} vs file {} (prior sigma {s_prior})",
            c.values[i],
            saved.values[i]
        );
    }
    let last = cals.last().unwrap();
    let truth = common::truth(&d.rec);
    for i in 0..8 {
        let e = (last.values[i] - truth[i]) / last.sigma[i];
        assert!(
            e.abs() < 3.0,
            "parameter {i} off by {e:.2} sigma at the end"
        );
    }
    // Nothing lost by the processes that kept running.
    let lost: u64 = log
        .records
        .iter()
        .map(|r| {
            if let Record::Lost { count, .. } = r {
                *count
            } else {
                0
            }
        })
        .sum();
    let imu = log
        .records
        .iter()
        .filter(|r| matches!(r, Record::Imu(_)))
        .count();
    let which: Vec<String> = log
        .records
        .iter()
        .filter_map(|r| match r {
            Record::Lost { service, count } => Some(format!(
                "{} {count}",
                ldvnav_log::SERVICES[usize::from(*service)]
            )),
            _ => None,
        })
        .collect();
    assert_eq!(
        (lost, imu),
        (0, d.rec.imu.len()),
        "loggerd lost: {which:?}; its exit line: {}",
        sys.stdout("loggerd").trim()
    );
    assert!(
        sys.stdout("fusiond").contains("calibration saved"),
        "fusiond's exit line: {}; its log ends:\n{}",
        sys.stdout("fusiond").trim(),
        sys.stderr_tail("fusiond", 10)
    );
}
