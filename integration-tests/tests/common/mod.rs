//! Shared set-up of the whole-system tests: a simulated drive written as CSV,
//! encoded into the wire formats by the drivers' own encoders, and a system
//! of real processes under an iceoryx2 prefix of its own.
#![allow(dead_code)]
use ldvnav::pipeline::{Bins, System};
use ldvnav::replay::DriveReplay;
use nav_sim::profile::Profile;
use nav_sim::{simulate, Recording, SimConfig};
use std::path::{Path, PathBuf};
use std::time::Duration;

pub struct Drive {
    pub rec: Recording,
    pub candump: PathBuf,
    pub capture: PathBuf,
    pub config: PathBuf,
    pub calibration: PathBuf,
    pub log_dir: PathBuf,
}

fn s(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

/// Simulate `profile`, write and encode it, write fusiond's configuration.
pub fn prepare(dir: &Path, profile: &Profile, seed: u64, static_s: f64) -> Drive {
    let cfg = SimConfig::paper(seed);
    let rec = simulate(profile, &cfg);
    let (candump, capture) = ldvnav::replay::encode_recording(dir, &rec).unwrap();
    let calibration = dir.join("calibration.json");
    let config = dir.join("fusiond.toml");
    let (lat, lon) = (
        cfg.start.lat_rad.to_degrees(),
        cfg.start.lon_rad.to_degrees(),
    );
    let mut fc = fusiond::config::FusionConfig::at_site(lat, lon, cfg.start.h_m, static_s);
    fc.calibration.path = calibration.clone();
    fc.calibration.save_period_s = 5.0;
    std::fs::write(&config, fc.to_toml()).unwrap();
    Drive {
        rec,
        candump,
        capture,
        config,
        calibration,
        log_dir: dir.join("log"),
    }
}

/// A system in `dir` with a prefix unique to this test run.
pub fn system(dir: &Path, tag: &str) -> System {
    let bins = Bins::locate().expect("process binaries");
    System::new(
        bins,
        &dir.join("processes"),
        &format!("ldvit{}{tag}_", std::process::id()),
    )
    .unwrap()
}

/// Start loggerd, fusiond, deadreckond (each READY), then both drivers at
/// `speed` on a common replay origin (returned, for restarting a driver).
pub fn start(sys: &mut System, d: &Drive, speed: f64) -> DriveReplay {
    start_with(sys, d, speed, 200)
}

/// [`start`] with `between` run after the services are READY and before
/// the drivers start (an app that must see the drive from its start).
pub fn start_services_then(
    sys: &mut System,
    d: &Drive,
    speed: f64,
    between: impl FnOnce(&mut System),
) -> DriveReplay {
    start_inner(sys, d, speed, 200, between)
}

/// [`start`] with the logger's fsync period.
pub fn start_with(sys: &mut System, d: &Drive, speed: f64, fsync_ms: u64) -> DriveReplay {
    start_inner(sys, d, speed, fsync_ms, |_| {})
}

fn start_inner(
    sys: &mut System,
    d: &Drive,
    speed: f64,
    fsync_ms: u64,
    between: impl FnOnce(&mut System),
) -> DriveReplay {
    start_replay(sys, d, speed, fsync_ms, between, |_| {})
}

/// [`start_services_then`] with the replay adjusted by `tweak` before the
/// drivers start (another IMU log and its driver's arguments).
pub fn start_replay(
    sys: &mut System,
    d: &Drive,
    speed: f64,
    fsync_ms: u64,
    between: impl FnOnce(&mut System),
    tweak: impl FnOnce(&mut DriveReplay),
) -> DriveReplay {
    // Subscriber buffers for half a second of wall time at this pace, as
    // the demo's: a logger fsync must not cost samples (400 = 0.1 s at 20x).
    let buffer = ldvnav::replay::replay_buffer(speed, 200.0);
    sys.set_env("LDVNAV_IPC_BUFFER", &buffer.to_string());
    sys.spawn(
        "loggerd",
        "loggerd",
        &["--dir", &s(&d.log_dir), "--fsync-ms", &fsync_ms.to_string()],
        true,
    )
    .unwrap();
    sys.spawn("fusiond", "fusiond", &["--config", &s(&d.config)], true)
        .unwrap();
    sys.spawn::<&str>("deadreckond", "deadreckond", &[], true)
        .unwrap();
    between(sys);
    let mut r = DriveReplay::new(
        d.candump.clone(),
        d.capture.clone(),
        speed,
        Duration::from_millis(500),
    );
    tweak(&mut r);
    r.spawn(sys).unwrap();
    r
}

/// Wait for the drivers to finish, then stop the services cleanly.
pub fn finish(sys: &mut System, timeout: Duration) {
    finish_drivers(sys, &["imu-can-driver", "ldv-serial-driver"], timeout)
}

/// [`finish`] for the drivers named.
pub fn finish_drivers(sys: &mut System, drivers: &[&str], timeout: Duration) {
    for &n in drivers {
        let st = sys.wait(n, timeout).unwrap();
        assert!(
            st.success(),
            "{n}: {st}; its log ends:\n{}",
            sys.stderr_tail(n, 20)
        );
    }
    std::thread::sleep(Duration::from_millis(500));
    for n in ["deadreckond", "fusiond", "loggerd"] {
        let st = sys.stop(n, Duration::from_secs(20)).unwrap();
        assert!(
            st.success(),
            "{n} exited with {st}; its log ends:\n{}",
            sys.stderr_tail(n, 20)
        );
    }
}

/// The simulator's true calibration in message order.
pub fn truth(rec: &Recording) -> [f64; 8] {
    rec.config.true_calibration()
}

/// The last record of a log that `pick` takes; panics naming `what` if none.
fn last_record<T>(
    log: &ldvnav::report::Logs,
    what: &str,
    pick: impl Fn(&ldvnav_log::Record) -> Option<T>,
) -> T {
    log.records
        .iter()
        .rev()
        .find_map(pick)
        .unwrap_or_else(|| panic!("no {what} in the log"))
}

/// The last fusiond status of a log.
pub fn last_status(log: &ldvnav::report::Logs) -> ldvnav_types::FusionStatus {
    last_record(log, "fusiond status", |r| match r {
        ldvnav_log::Record::FusionStatus(s) => Some(*s),
        _ => None,
    })
}

/// The last calibration message of a log.
pub fn last_calibration(log: &ldvnav::report::Logs) -> ldvnav_types::CalibrationMsg {
    last_record(log, "calibration message", |r| match r {
        ldvnav_log::Record::Calibration(c) => Some(*c),
        _ => None,
    })
}

/// A Python that imports `module`: `LDVNAV_PYTHON`, else `target/pyvenv`
/// (made by `scripts/test.sh`); None without one (the caller says SKIPPED).
pub fn python_with(module: &str) -> Option<PathBuf> {
    let p = std::env::var_os("LDVNAV_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../target/pyvenv/bin/python"
            ))
        });
    let ok = std::process::Command::new(&p)
        .args(["-c", &format!("import {module}")])
        .output()
        .is_ok_and(|o| o.status.success());
    ok.then_some(p)
}
