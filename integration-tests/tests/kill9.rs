//! Crashes: every process of the system is killed with SIGKILL in turn in
//! the middle of a replayed drive and started again (the drivers on the
//! replay's common origin, so they resume where the drive is, as a driver on
//! live hardware would). Checked: the others keep running and say what is
//! missing (fusiond's alarms and restart counters, deadreckond's stale flag,
//! the logger's loss records); the restarted process reconnects by itself
//! and its dead node's stale iceoryx2 resources are cleaned without touching
//! the live ones; fusiond resumes from the calibration it had saved; the
//! logger's file is readable up to the crash and misses at most its fsync
//! period; at the end the calibration agrees with the truth.
// Parameters are compared across parallel arrays (estimate, sigma, truth) by index.
#![allow(clippy::needless_range_loop)]
mod common;
use ldvnav_ipc::{census, IpcSettings};
use ldvnav_log::Record;
use ldvnav_types::{alarms, calibration_flags, dr_flags, nav_flags};
use nav_sim::profile::ProfileBuilder;
use nix::sys::signal::Signal;
use std::time::Duration;

/// Drive time (s) of each kill and the restart after it.
const FUSIOND: (f64, f64) = (95.0, 100.0);
// Outages of the sensors last 2 s of wall time at 10x: longer than
// fusiond's stream timeouts (0.5 s LDV, 0.2 s IMU) and its 1 Hz status.
const LDV: (f64, f64) = (168.0, 188.0);
const DEADRECKOND: (f64, f64) = (192.0, 194.0);
const LOGGERD: (f64, f64) = (198.0, 200.0);
const IMU: (f64, f64) = (236.0, 256.0);
/// deadreckond stopped (SIGSTOP) and continued: a stalled subscriber.
const STALL: (f64, f64) = (203.0, 223.0);
const FSYNC_MS: u64 = 200;
const SPEED: f64 = 10.0;

fn records<T: Copy>(recs: &[Record], f: impl Fn(&Record) -> Option<T>) -> Vec<T> {
    recs.iter().filter_map(f).collect()
}

#[test]
fn every_process_killed_and_restarted_mid_drive() {
    // Stands where fusiond must (re)align: start, after its own crash, after the IMU's.
    let profile = ProfileBuilder::new(20f64.to_radians())
        .stand(40.0)
        .accelerate(8.0, 10.0)
        .turn(10.0, 90.0)
        .turn(10.0, -90.0)
        .turn(10.0, 180.0)
        .accelerate(8.0, -10.0) // ~86 s
        .stand(50.0) // fusiond killed at 95, back at 100, aligns 100..136
        .accelerate(8.0, 10.0)
        .turn(10.0, -90.0)
        .turn(10.0, 90.0) // ~164 s
        .cruise(60.0) // LDV, deadreckond, loggerd killed here
        .accelerate(8.0, -10.0) // ~232 s
        .stand(62.0) // IMU driver killed at 236, back at 256, aligns 256..286
        .accelerate(8.0, 10.0)
        .turn(10.0, 90.0)
        .accelerate(8.0, -10.0)
        .stand(5.0)
        .build();
    let drive_end_s = profile.duration_s();
    let dir = tempfile::tempdir().unwrap();
    let mut sys = common::system(dir.path(), "k");
    let d = common::prepare(dir.path(), &profile, 4, 30.0);
    // Save every wall-clock second (10 s of drive), so the crash finds a recent file.
    let conf = std::fs::read_to_string(&d.config).unwrap();
    std::fs::write(
        &d.config,
        conf.replace("save_period_s = 5.0", "save_period_s = 1.0"),
    )
    .unwrap();
    let r = common::start_with(&mut sys, &d, SPEED, FSYNC_MS);
    let ipc = IpcSettings {
        node_name: "kill9-test".into(),
        prefix: sys.prefix().to_string(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    };
    let mut kill_ns = Vec::new();
    let mut step = |sys: &mut ldvnav::pipeline::System, name: &str, (kill, back): (f64, f64)| {
        std::thread::sleep(r.until(kill));
        let before = census(&ipc).unwrap();
        sys.kill9(name).unwrap();
        kill_ns.push((name.to_string(), ldvnav_ipc::monotonic_ns()));
        let dead = census(&ipc).unwrap();
        std::thread::sleep(r.until(back));
        match name {
            "imu-can-driver" => r.spawn_imu(sys).unwrap(),
            "ldv-serial-driver" => r.spawn_ldv(sys).unwrap(),
            "loggerd" => sys
                .spawn(
                    "loggerd",
                    "loggerd",
                    &[
                        "--dir",
                        &d.log_dir.to_string_lossy(),
                        "--fsync-ms",
                        &FSYNC_MS.to_string(),
                    ],
                    true,
                )
                .unwrap(),
            "deadreckond" => sys
                .spawn::<&str>("deadreckond", "deadreckond", &[], true)
                .unwrap(),
            n => sys
                .spawn(n, n, &["--config", &d.config.to_string_lossy()], true)
                .unwrap(),
        }
        // Drivers report READY only through their first poll; give them a moment.
        std::thread::sleep(Duration::from_millis(300));
        let after = census(&ipc).unwrap();
        println!(
            "{name}: killed at drive {kill} s, restarted at {back} s; nodes alive/dead before {}/{}, after the kill {}/{}, after the restart {}/{}",
            before.alive.len(),
            before.dead,
            dead.alive.len(),
            dead.dead,
            after.alive.len(),
            after.dead
        );
        assert_eq!(before.dead, 0, "{name}: stale nodes before the kill");
        assert_eq!(dead.dead, 1, "{name}: the killed node shows as dead");
        assert_eq!(dead.alive.len(), before.alive.len() - 1);
        // The restarted process removed its predecessor's stale node; the live ones are untouched.
        assert_eq!(after.dead, 0, "{name}: stale node left after the restart");
        assert_eq!(after.alive, before.alive, "{name}: live nodes changed");
    };
    step(&mut sys, "fusiond", FUSIOND);
    let saved_at_restart = nav_io::store::load(&d.calibration).expect("a whole saved file");
    step(&mut sys, "ldv-serial-driver", LDV);
    step(&mut sys, "deadreckond", DEADRECKOND);
    step(&mut sys, "loggerd", LOGGERD);
    std::thread::sleep(r.until(STALL.0));
    sys.signal("deadreckond", Signal::SIGSTOP).unwrap();
    std::thread::sleep(r.until(STALL.1));
    sys.signal("deadreckond", Signal::SIGCONT).unwrap();
    step(&mut sys, "imu-can-driver", IMU);
    common::finish(&mut sys, Duration::from_secs(120));

    // The logger: two files (one per loggerd run), the first readable up to the crash.
    let mut files: Vec<_> = std::fs::read_dir(&d.log_dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ldvlog"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 2, "{files:?}");
    let first = ldvnav_log::read_log(std::fs::File::open(&files[0]).unwrap()).unwrap();
    let second = ldvnav_log::read_log(std::fs::File::open(&files[1]).unwrap()).unwrap();
    assert_eq!(
        (first.corrupt, second.corrupt, second.truncated),
        (0, 0, false)
    );
    let logger_kill_ns = kill_ns.iter().find(|k| k.0 == "loggerd").unwrap().1;
    let last_imu_ns = records(&first.records, |r| match r {
        Record::Imu(s) => Some(s.t_ns),
        _ => None,
    })
    .into_iter()
    .max()
    .unwrap();
    let missed_ms = (logger_kill_ns as f64 - last_imu_ns as f64) * 1e-6;
    println!(
        "loggerd: first file {} records (cut inside a record: {}), last IMU sample {missed_ms:.0} ms before the kill",
        first.records.len(),
        first.truncated
    );
    // At most the fsync period, plus one wake-up of a loaded 2-core machine.
    assert!(
        missed_ms < FSYNC_MS as f64 + 100.0,
        "the crash lost {missed_ms:.0} ms"
    );
    let recs: Vec<Record> = first.records.into_iter().chain(second.records).collect();

    // fusiond: after its crash it started from the file it had saved.
    let cals = records(&recs, |r| match r {
        Record::Calibration(c) => Some(*c),
        _ => None,
    });
    let from_file = cals
        .iter()
        .find(|c| c.flags & calibration_flags::FROM_FILE != 0)
        .expect("the restarted fusiond published the saved calibration");
    assert_eq!(from_file.saved_generation, saved_at_restart.generation);
    for i in 0..8 {
        assert_eq!(from_file.values[i], saved_at_restart.values[i], "param {i}");
    }
    println!(
        "fusiond: restarted from generation {} ({} updates before the crash)",
        saved_at_restart.generation, saved_at_restart.updates
    );

    // fusiond's status said what was missing and saw the drivers restart.
    let status = records(&recs, |r| match r {
        Record::FusionStatus(s) => Some(*s),
        _ => None,
    });
    let in_window = |t_ns: u64, (a, b): (f64, f64)| {
        let s = r.drive_time_at(t_ns);
        s > a + 1.0 && s < b
    };
    // While the LDV was down fusiond navigated inertially and said so.
    let nav_in_ldv_outage = records(&recs, |r| match r {
        Record::Nav(m) if in_window(m.t_ns, LDV) => Some(m.flags),
        _ => None,
    });
    assert!(!nav_in_ldv_outage.is_empty());
    assert!(
        nav_in_ldv_outage
            .iter()
            .any(|f| f & nav_flags::INERTIAL_ONLY != 0),
        "no INERTIAL_ONLY navigation while the LDV was down"
    );
    for (alarm, window, what) in [
        (alarms::LDV_LOST, LDV, "LDV_LOST"),
        (alarms::IMU_LOST, IMU, "IMU_LOST"),
    ] {
        assert!(
            status
                .iter()
                .any(|s| in_window(s.t_ns, window) && s.alarms & alarm != 0),
            "no {what} alarm while the driver was down"
        );
    }
    // The last status while the drivers still played (after the replay ends
    // both streams are rightly reported lost until the services stop).
    let last = status
        .iter()
        .rev()
        .find(|s| r.drive_time_at(s.t_ns) < drive_end_s - 2.0)
        .unwrap();
    println!("fusiond's last status: {last:?}");
    assert!(
        last.publisher_restarts >= 2,
        "driver restarts seen: {}",
        last.publisher_restarts
    );
    assert_eq!(last.alarms & (alarms::IMU_LOST | alarms::LDV_LOST), 0);

    // After the IMU's return fusiond aligned again at rest and navigated on.
    let nav_last = recs
        .iter()
        .rev()
        .find_map(|r| match r {
            Record::Nav(m) => Some(*m),
            _ => None,
        })
        .unwrap();
    assert_eq!(nav_last.phase, ldvnav_types::phase::NAVIGATING);

    // deadreckond flagged its velocity stale while fusiond was down, and carried on.
    let dr = records(&recs, |r| match r {
        Record::Dr(m) => Some(*m),
        _ => None,
    });
    assert!(dr
        .iter()
        .any(|m| in_window(m.t_ns, FUSIOND) && m.flags & dr_flags::VELOCITY_STALE != 0));
    let dr_last = dr.last().unwrap();
    assert!(
        r.drive_time_at(dr_last.t_ns) > IMU.1,
        "deadreckond stopped early"
    );

    // The stalled deadreckond lost samples from its full buffer (counted),
    // and blocked nobody: every IMU sample of the stall reached the logger.
    let dr_out = sys.stdout("deadreckond");
    println!("{dr_out}");
    let imu_lost: u64 = dr_out
        .split("IMU lost ")
        .nth(1)
        .and_then(|t| t.split(',').next())
        .and_then(|n| n.parse().ok())
        .expect("deadreckond's summary");
    assert!(
        imu_lost > 1000,
        "the stalled subscriber lost only {imu_lost}"
    );
    let logged_in_stall = recs
        .iter()
        .filter(|r| matches!(r, Record::Imu(s) if (STALL.0 * 1e6..STALL.1 * 1e6).contains(&(s.device_t_us as f64))))
        .count();
    assert_eq!(logged_in_stall as f64, (STALL.1 - STALL.0) * 200.0);
    assert_eq!(last.imu_lost, 0, "fusiond lost IMU samples");

    // The calibration at the end agrees with the truth.
    let c = cals.last().unwrap();
    let truth = common::truth(&d.rec);
    for i in 0..8 {
        let e = (c.values[i] - truth[i]) / c.sigma[i];
        assert!(e.abs() < 3.0, "parameter {i} off by {e:.2} sigma");
    }
}
